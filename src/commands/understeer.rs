//! `vdyn understeer`: the steady-state circular test (ISO 4138, constant radius) on any model:
//! understeer gradient, characteristic or critical speed, and the steady-state gains.

use crate::args::{Edge, load_vehicle};
use crate::output::{Table, print, print_json};
use anyhow::{Result, anyhow, bail};
use clap::Args;
use serde::Serialize;
use vdyn::models::{ModelKind, VehicleModel};
use vdyn::sim::PurePursuit;
use vdyn::sim::derived::{Understeer, circle_sweep, lat_accel_gain, yaw_rate_gain};
use vdyn::sim::loads::WheelLoads;
use vdyn::units::Dimension;

/// The long `--help` text (set on the subcommand in `main.rs`).
pub const LONG_ABOUT: &str =
    "Steady-state circular test at constant radius (ISO 4138): drive the model with the \
path-following driver around a circle of --radius at each speed until it settles, then fit the \
understeer gradient K from Gillespie eq. 6-15, δ = L/R + K·a_y/g (the steer angle's excess over \
the Ackermann angle against lateral acceleration).

Reports K in rad/g and deg/g (positive: understeer), the characteristic speed √(gL/K) for K > 0 \
or the critical speed √(−gL/K) for K < 0 (Gillespie eq. 6-17, 6-18), each steady-state point, and \
the linear yaw-rate and lateral-acceleration gains r/δ and a_y/δ at each speed (eq. 6-19, 6-20).

Model axes are CommonRoad's (left turns: positive steer, yaw rate and lateral acceleration).
Example: vdyn understeer --vehicle bmw-320i --model std --radius 40m --speeds 8m/s..16m/s --points 5";

/// Arguments of `vdyn understeer`.
#[derive(Debug, Args)]
pub struct UndersteerArgs {
    /// Vehicle preset name or vehicle TOML file.
    #[arg(long, value_name = "PRESET|FILE", default_value = "bmw-320i")]
    vehicle: String,
    /// Model name (ks, st, std, mb; any model with a steering state).
    #[arg(long, allow_hyphen_values = true, default_value = "st")]
    model: String,
    /// Circle radius R.
    #[arg(long, allow_hyphen_values = true, default_value = "40m")]
    radius: String,
    /// Speed range LO..HI (e.g. `8m/s..16m/s`, `30km/h..60km/h`).
    #[arg(long, allow_hyphen_values = true, default_value = "6m/s..14m/s")]
    speeds: String,
    /// Number of speeds in the range (at least 2).
    #[arg(long, default_value_t = 5)]
    points: usize,
    /// Simulated time per speed for the run to settle.
    #[arg(long, allow_hyphen_values = true, default_value = "20s")]
    settle: String,
    /// Arithmetic of st, std and mb: fast (default) or parity (CommonRoad's rounding, bit for bit).
    #[arg(long, default_value = "fast")]
    arithmetic: String,
    /// Standstill, gear, grade.
    #[command(flatten)]
    model_flags: crate::args::ModelFlags,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// The gravity constant.
    #[command(flatten)]
    pub gravity: crate::args::GravityArg,
}

#[derive(Serialize)]
struct Gains {
    speed_mps: f64,
    yaw_rate_gain_per_s: f64,
    lat_accel_gain_mps2_per_rad: f64,
}

#[derive(Serialize)]
struct Report<'a> {
    vehicle: &'a str,
    model: &'static str,
    #[serde(flatten)]
    understeer: &'a Understeer,
    linear_gains: Vec<Gains>,
    warnings: Vec<String>,
}

fn sweep<M: WheelLoads>(
    model: &M,
    driver: PurePursuit,
    radius: f64,
    speeds: &[f64],
    settle: f64,
    wheelbase: f64,
    gravity: f64,
) -> Result<Understeer> {
    // Each run starts at the circle's start, heading +x, at the target speed.
    let Some(fallback) = model.init(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]) else {
        bail!(
            "--model {}: the model has no initialisation from the core state; use ks, st, std or mb",
            model.info().name
        )
    };
    let init = |v: f64| model.init(&[0.0, 0.0, 0.0, v, 0.0, 0.0, 0.0]).unwrap_or(fallback);
    circle_sweep(model, init, driver, radius, speeds, settle, wheelbase, gravity).map_err(|e| match e {
        vdyn::sim::SimError::Invalid { name: "speeds", value, .. } if value < 2.0 => anyhow!(
            "--speeds: only {value} of the {} speeds held the circle of {radius} m (past the grip limit the car runs wide); a gradient needs two: lower the speeds or raise --settle",
            speeds.len()
        ),
        other => anyhow!("{other}"),
    })
}

/// Runs `vdyn understeer`.
pub fn run(a: &UndersteerArgs, edge: &Edge) -> Result<()> {
    let vehicle = load_vehicle(&a.vehicle, edge)?;
    let kind = ModelKind::from_name(&a.model).map_err(|e| anyhow!("--model: {e}"))?;
    if matches!(kind, ModelKind::Pm | ModelKind::Rigid6 | ModelKind::Kst) {
        bail!(
            "--model {}: the circular test needs a steered model without a trailer (ks, st, std or mb)",
            kind.name()
        );
    }
    let radius = edge.positive("--radius", &a.radius, Dimension::Length)?;
    let (lo_text, hi_text) = a
        .speeds
        .split_once("..")
        .ok_or_else(|| anyhow!("--speeds: `{}` is not LO..HI (e.g. `8m/s..16m/s`)", a.speeds))?;
    let lo = edge.positive("--speeds", lo_text, Dimension::Velocity)?;
    let hi = edge.positive("--speeds", hi_text, Dimension::Velocity)?;
    if hi <= lo {
        bail!("--speeds: `{}` must go from a lower to a higher speed", a.speeds);
    }
    if a.points < 2 {
        bail!("--points: {} must be at least 2 (a gradient needs two speeds)", a.points);
    }
    let settle = edge.positive("--settle", &a.settle, Dimension::Time)?;
    let speeds: Vec<f64> = (0..a.points).map(|i| lo + (hi - lo) * i as f64 / (a.points - 1) as f64).collect();
    let driver = PurePursuit {
        wheelbase: vehicle.wheelbase(),
        cg_to_rear_axle: vehicle.cg_to_rear_axle,
        lookahead_time: 0.5,
        lookahead_min: 4.0,
        max_steer: vehicle.steering.max_angle.abs().min(vehicle.steering.min_angle.abs()),
        target_speed: lo,
        speed_gain: 1.0,
        max_accel: vehicle.longitudinal.max_accel.min(3.0),
        max_brake: vehicle.longitudinal.max_accel,
    };
    let g = edge.ctx.gravity;
    let l = vehicle.wheelbase();
    let arithmetic = crate::args::arithmetic("--arithmetic", &a.arithmetic)?;
    let mut options = vdyn::models::ModelOptions::default().with_arithmetic(arithmetic);
    a.model_flags.apply(edge, &mut options)?;
    let result = vdyn::with_model!(kind, &vehicle, |mut model| {
        model.configure(&options);
        sweep(&model, driver, radius, &speeds, settle, l, g)
    })
    .map_err(|e| anyhow!("--model {}: {e}", kind.name()))??;
    let max_speed = vehicle.longitudinal.max_speed;
    let warnings: Vec<String> = result
        .notes
        .iter()
        .map(|n| match *n {
            vdyn::sim::derived::CircleNote::SpeedNotReached { requested_mps, reached_mps } if requested_mps > max_speed => {
                format!(
                    "the speed {requested_mps:.2} m/s is above the vehicle's max_speed {max_speed:.2} m/s: capped, the run settled at {reached_mps:.2} m/s"
                )
            }
            _ => n.to_string().replace("too short a settle time", "too short a --settle time"),
        })
        .collect();
    let linear_gains = speeds
        .iter()
        .map(|&v| Gains {
            speed_mps: v,
            yaw_rate_gain_per_s: yaw_rate_gain(v, l, result.gradient_rad_per_g, g),
            lat_accel_gain_mps2_per_rad: lat_accel_gain(v, l, result.gradient_rad_per_g, g),
        })
        .collect();
    let report =
        Report { vehicle: &vehicle.name, model: kind.name(), understeer: &result, linear_gains, warnings };
    crate::finite::ensure_finite(&report)?;
    if a.json {
        return print_json(&report);
    }
    let mut t = Table::new(format!(
        "Steady-state circle (ISO 4138), R = {radius} m: model {} on {}",
        kind.name(),
        vehicle.name
    ));
    t.note("δ = L/R + K·a_y/g (Gillespie eq. 6-15); K > 0 understeer, K < 0 oversteer");
    for p in &result.points {
        t.text(
            format!("v = {:.3} m/s", p.speed_mps),
            format!(
                "δ = {:.4} deg, a_y = {:.4} m/s^2, r = {:.3} deg/s (v/R = {:.3} deg/s){}",
                p.steer_rad.to_degrees(),
                p.lat_accel_mps2,
                p.yaw_rate_radps.to_degrees(),
                (p.speed_mps / radius).to_degrees(),
                if p.held { "" } else { "  not held: left out of the fit" }
            ),
        );
    }
    t.text(
        "points fitted",
        format!(
            "{} of {} (those that held the circle within 5 %)",
            result.points_fitted,
            result.points.len()
        ),
    );
    t.num("understeer gradient K", result.gradient_rad_per_g, "rad/g").num(
        "understeer gradient K",
        result.gradient_deg_per_g,
        "deg/g",
    );
    match (result.characteristic_speed_mps, result.critical_speed_mps) {
        (Some(v), _) => {
            t.num("characteristic speed √(gL/K)", v, "m/s");
        }
        (_, Some(v)) => {
            t.num("critical speed √(−gL/K)", v, "m/s");
        }
        _ => {
            t.note("neutral steer (K ≈ 0): no characteristic or critical speed");
        }
    }
    t.warnings(&report.warnings);
    print(&t.render())
}
