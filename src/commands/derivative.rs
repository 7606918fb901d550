//! `vdyn derivative`: the right-hand side f(x, u) of a vehicle model at one point.

use crate::args::{Edge, load_vehicle};
use crate::output::{Table, fmt_num, print, print_json};
use anyhow::{Result, bail};
use clap::Args;
use serde::Serialize;
use vdyn::models::constraints::InputLimits;
use vdyn::models::{Channel, ModelInfo, ModelKind, VehicleModel, derivative_dyn, init_dyn};
use vdyn::units::Dimension;
use vdyn::{Vehicle, with_model};

/// The long `--help` text (set on the subcommand in `main.rs`).
pub const LONG_ABOUT: &str = "Evaluate a model's right-hand side f(x, u) at one state and input.

The state is given in the model's order (`vdyn models show NAME` lists it), each component with an \
optional unit (`10m/s`, `5deg`); bare numbers are SI. Or give CommonRoad's 7-value core state with \
--init x,y,steer,v,yaw,yaw_rate,slip and the model's own init function builds the state (init_ks, \
init_kst with hitch angle 0, init_st, init_std, init_mb). Note: CommonRoad's init_ks keeps x, y and \
v as given, so a CG position handed to ks is taken as the rear-axle position.

Inputs are applied after CommonRoad's input constraints (steering stops and rate limits, \
acceleration limits with constant power above the switching speed); a clipped input is reported \
as a warning. Axes: CommonRoad models earth x east, y north, yaw counter-clockwise, steering \
positive left; rigid6 SAE (x forward, y right, z down).";

/// Arguments of `vdyn derivative`.
#[derive(Debug, Args)]
pub struct DerivativeArgs {
    /// Model name: pm, ks, kst, st, stn, std, mb, rigid6 (`vdyn models` lists them).
    #[arg(long)]
    model: String,
    /// Vehicle preset name (see `vdyn vehicles`) or path to a vehicle TOML file.
    #[arg(long, value_name = "PRESET|FILE")]
    vehicle: String,
    /// The state, comma-separated in the model's order (units allowed per component).
    #[arg(long, allow_hyphen_values = true, required_unless_present = "init", conflicts_with = "init")]
    state: Option<String>,
    /// CommonRoad's core state `x,y,steer,v,yaw,yaw_rate,slip`, turned into the model's state by
    /// its init function.
    #[arg(long, allow_hyphen_values = true, value_name = "x,y,steer,v,yaw,yaw_rate,slip")]
    init: Option<String>,
    /// The input, comma-separated in the model's order (CommonRoad models: steer_rate,accel).
    #[arg(long, allow_hyphen_values = true)]
    input: String,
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

const CORE: [Channel; 7] = [
    Channel { name: "x", unit: "m", description: "" },
    Channel { name: "y", unit: "m", description: "" },
    Channel { name: "steer", unit: "rad", description: "" },
    Channel { name: "v", unit: "m/s", description: "" },
    Channel { name: "yaw", unit: "rad", description: "" },
    Channel { name: "yaw_rate", unit: "rad/s", description: "" },
    Channel { name: "slip", unit: "rad", description: "" },
];

fn dimension(unit: &str) -> Dimension {
    match unit {
        "m" => Dimension::Length,
        "m/s" => Dimension::Velocity,
        "m/s^2" => Dimension::Acceleration,
        "rad" => Dimension::Angle,
        "rad/s" => Dimension::AngularVelocity,
        "rad/s^2" => Dimension::AngularAcceleration,
        "N" => Dimension::Force,
        "N·m" => Dimension::Torque,
        _ => Dimension::Dimensionless,
    }
}

/// The unit of the time derivative of a quantity in `unit`.
fn rate_unit(unit: &str) -> String {
    match unit {
        "m" => "m/s".into(),
        "m/s" => "m/s^2".into(),
        "rad" => "rad/s".into(),
        "rad/s" => "rad/s^2".into(),
        "kg·m/s" => "N".into(),
        "kg·m²/s" => "N·m".into(),
        "-" => "1/s".into(),
        u => format!("{u}/s"),
    }
}

fn names(s: &[Channel]) -> String {
    s.iter().map(|s| s.name).collect::<Vec<_>>().join(", ")
}

/// Parses a comma-separated vector whose components have the units of `signals`.
fn parse_signals(
    edge: &Edge,
    option: &str,
    text: &str,
    model: &str,
    signals: &[Channel],
) -> Result<Vec<f64>> {
    let parts: Vec<&str> = text.split(',').collect();
    if parts.len() != signals.len() {
        bail!(
            "{option}: model `{model}` expects {} values ({}), got {}",
            signals.len(),
            names(signals),
            parts.len()
        );
    }
    parts
        .iter()
        .zip(signals)
        .map(|(p, s)| edge.quantity(&format!("{option} component `{}`", s.name), p, dimension(s.unit)))
        .collect()
}

#[derive(Serialize)]
struct Output {
    model: &'static str,
    vehicle: String,
    state_names: Vec<&'static str>,
    state: Vec<f64>,
    input: Vec<f64>,
    derivative_units: Vec<String>,
    derivative: Vec<f64>,
    warnings: Vec<String>,
}

/// Warnings: clipped inputs and CommonRoad's low-speed switches.
fn warnings(kind: ModelKind, v: &Vehicle, x: &[f64], u: &[f64]) -> Vec<String> {
    let mut w = Vec::new();
    let commonroad = matches!(
        kind,
        ModelKind::Ks | ModelKind::Kst | ModelKind::St | ModelKind::Stn | ModelKind::Std | ModelKind::Mb
    );
    if commonroad && x.len() > 3 && u.len() == 2 {
        let l = InputLimits::of(v);
        let applied = l.apply(x[2], x[3], &[u[0], u[1]]);
        if applied[0] != u[0] {
            w.push(format!(
                "steer_rate {} rad/s limited to {} rad/s (steering stops [{}, {}] rad, rates [{}, {}] rad/s)",
                fmt_num(u[0]),
                fmt_num(applied[0]),
                fmt_num(l.steer_min),
                fmt_num(l.steer_max),
                fmt_num(l.steer_rate_min),
                fmt_num(l.steer_rate_max)
            ));
        }
        if applied[1] != u[1] {
            w.push(format!(
                "accel {} m/s^2 limited to {} m/s^2 (a_max {} m/s^2, constant power above {} m/s, speeds [{}, {}] m/s)",
                fmt_num(u[1]),
                fmt_num(applied[1]),
                fmt_num(l.accel_max),
                fmt_num(l.switch_speed),
                fmt_num(l.speed_min),
                fmt_num(l.speed_max)
            ));
        }
        if x[2] < l.steer_min || x[2] > l.steer_max {
            w.push(format!("steer {} rad is beyond the steering stops", fmt_num(x[2])));
        }
        if x[3] < l.speed_min || x[3] > l.speed_max {
            w.push(format!(
                "v = {} m/s leaves the model's domain: the vehicle's speed range is [{}, {}] m/s",
                fmt_num(x[3]),
                fmt_num(l.speed_min),
                fmt_num(l.speed_max)
            ));
        }
    }
    match kind {
        ModelKind::St | ModelKind::Mb if x[3].abs() < 0.1 => w.push(format!(
            "|v| = {} m/s < 0.1 m/s: the planar states follow the kinematic single-track model (CommonRoad's switch)",
            fmt_num(x[3].abs())
        )),
        ModelKind::Std if x[3] < 0.35 => w.push(format!(
            "v = {} m/s: blended with the kinematic model, weight of the dynamic model {} (CommonRoad's tanh blend at 0.2 m/s)",
            fmt_num(x[3]),
            fmt_num(0.5 * (((x[3] - 0.2) / 0.05).tanh() + 1.0))
        )),
        ModelKind::Kst if x[5].abs() > std::f64::consts::FRAC_PI_2 => {
            w.push("hitch angle beyond ±90°: held (jack-knife stop, as CommonRoad)".to_string());
        }
        _ => {}
    }
    if kind == ModelKind::Mb
        && x.len() == 29
        && let Ok(m) = vdyn::models::mb::MultiBody::new(v)
    {
        let mut xs = [0.0; 29];
        xs.copy_from_slice(x);
        for (name, fz) in
            ["left front", "right front", "left rear", "right rear"].iter().zip(m.normal_loads(&xs))
        {
            if fz < 0.0 {
                w.push(format!(
                    "{name} tire normal load {} N is negative: the wheel has lifted off (the tire formula is used as CommonRoad does)",
                    fmt_num(fz)
                ));
            }
        }
    }
    w
}

/// Runs `vdyn derivative`.
pub fn run(a: &DerivativeArgs, edge: &Edge) -> Result<()> {
    let kind = ModelKind::from_name(&a.model).map_err(|e| anyhow::anyhow!("--model: {e}"))?;
    let info: &ModelInfo = kind.info();
    let vehicle = load_vehicle(&a.vehicle, edge)?;
    let u = parse_signals(edge, "--input", &a.input, info.name, info.inputs)?;
    let x = match (&a.state, &a.init) {
        (Some(s), _) => parse_signals(edge, "--state", s, info.name, info.states)?,
        (None, Some(i)) => {
            let c = parse_signals(edge, "--init", i, info.name, &CORE)?;
            let core = [c[0], c[1], c[2], c[3], c[4], c[5], c[6]];
            with_model!(kind, &vehicle, |model| init_dyn(&model, &core))??
        }
        (None, None) => bail!("give --state or --init"),
    };
    let arithmetic = crate::args::arithmetic("--arithmetic", &a.arithmetic)?;
    let mut options = vdyn::models::ModelOptions::default().with_arithmetic(arithmetic);
    a.model_flags.apply(edge, &mut options)?;
    let f = with_model!(kind, &vehicle, |mut model| {
        model.configure(&options);
        derivative_dyn(&model, &x, &u)
    })??;
    if let Some(bad) = f.iter().position(|v| !v.is_finite()) {
        bail!(
            "the derivative of `{}` is not finite at this state ({} = {})",
            info.name,
            info.states[bad].name,
            f[bad]
        );
    }
    let out = Output {
        model: info.name,
        vehicle: vehicle.name.clone(),
        state_names: info.states.iter().map(|s| s.name).collect(),
        state: x.clone(),
        input: u.clone(),
        derivative_units: info.states.iter().map(|s| rate_unit(s.unit)).collect(),
        derivative: f.clone(),
        warnings: warnings(kind, &vehicle, &x, &u),
    };
    if a.json {
        return print_json(&out);
    }
    let mut t = Table::new(format!("{} on {}: f(x, u) ({})", info.name, vehicle.name, info.title));
    t.heading("State and its derivative");
    for (k, s) in info.states.iter().enumerate() {
        t.text(
            s.name,
            format!("{} {}  →  d/dt = {} {}", fmt_num(x[k]), s.unit, fmt_num(f[k]), rate_unit(s.unit)),
        );
    }
    t.heading("Input");
    for (k, s) in info.inputs.iter().enumerate() {
        t.num(s.name, u[k], s.unit);
    }
    for w in &out.warnings {
        t.note(format!("warning: {w}"));
    }
    print(&t.render())
}
