//! `vdyn performance`: tractive effort per gear with the road loads, top speed, gradeability,
//! power needed, and the acceleration run from rest (0–100 km/h, 0–400 m) — Gillespie ch. 2, 4.

use super::statics_common::{Explain, emit, q};
use crate::args::{Angle, within_quarter_turn};
use crate::args::{Edge, load_vehicle};
use crate::output::{Table, fmt_num};
use anyhow::{Context, Result, bail};
use clap::Args;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use vdyn::performance::{
    AccelerationRun, Binding, Car, GearGradeability, PowerNeeded, RunOptions, ShiftPolicy, TopSpeed,
    acceleration_run, gradeability, power_needed, top_speed, traction_limit, tractive_curves,
};
use vdyn::units::Dimension;
use vdyn_viz::charts::{Chart, Series, Style, render_charts};

/// The long `--help` text.
pub const LONG_ABOUT: &str = "Straight-line acceleration performance of a vehicle whose file has \
[powertrain] and [road_load] sections (Gillespie ch. 2 and 4): tractive effort per gear against \
speed with the road loads, top speed (where tractive effort meets road load, and in which gear), \
gradeability per gear, power needed at constant speed, and an acceleration run from rest — a time \
integration with a clutch-slip launch, upshifts at maximum power (or the file's shift_speed) with \
a torque-free shift time, the traction limit with the lecture's load transfer at every instant, \
and the effective mass of the rotating parts — giving the 0–100 km/h and 0–400 m times and which \
limit binds when.

Signs and units: speeds in km/h in the table (m/s in JSON keys ending _mps), grade uphill \
positive (`6%`, `3deg`), forces in N, powers in kW in the table and W in JSON. --plot writes the \
tractive-effort diagram (.svg or .png), --run-plot speed and gear against time, --run-out the \
run as a CSV run file that `vdyn plot` and `vdyn animate` read.";

/// Arguments of `vdyn performance`.
#[derive(Debug, Args)]
pub struct PerformanceArgs {
    /// Vehicle preset or TOML file with [powertrain] and [road_load] sections.
    #[arg(long, value_name = "PRESET|FILE")]
    vehicle: String,
    /// Tire–road friction coefficient μ for the traction limit.
    #[arg(long, default_value = "1.0", allow_hyphen_values = true)]
    mu: String,
    /// Road grade θ for the run and the top speed, uphill positive (`6%`, `-2deg`).
    #[arg(long, default_value = "0", allow_hyphen_values = true, value_parser = Angle::checked(within_quarter_turn))]
    grade: Angle,
    /// Upshift point: `max-power`, `rev-limit` or an engine speed (`6500rpm`); overrides the file.
    #[arg(long, value_name = "max-power|rev-limit|SPEED")]
    shift_speed: Option<String>,
    /// Time without drive torque per upshift (`0.3s`); overrides the file.
    #[arg(long, allow_hyphen_values = true)]
    shift_time: Option<String>,
    /// Engine speed held while the clutch slips at launch (`4000rpm`); overrides the file.
    #[arg(long, allow_hyphen_values = true)]
    launch_speed: Option<String>,
    /// Integration step of the run.
    #[arg(long, default_value = "1ms", allow_hyphen_values = true)]
    step: String,
    /// The run goes on to at least this speed (besides 100 km/h) ...
    #[arg(long, default_value = "100km/h", allow_hyphen_values = true)]
    to: String,
    /// ... and at least this distance (besides 400 m).
    #[arg(long, default_value = "400m", allow_hyphen_values = true)]
    distance: String,
    /// Longest run.
    #[arg(long, default_value = "120s", allow_hyphen_values = true)]
    max_time: String,
    /// Speeds for the power-needed table, comma-separated.
    #[arg(long, default_value = "50km/h,100km/h,130km/h", allow_hyphen_values = true)]
    speeds: String,
    /// Grades of the road-load curves on the tractive-effort plot, comma-separated.
    #[arg(long, default_value = "0%,10%,20%", allow_hyphen_values = true)]
    plot_grades: String,
    /// Write the tractive-effort diagram (tractive effort per gear and road loads against speed).
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    plot: Option<PathBuf>,
    /// Write speed, gear and engine speed against time of the run.
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    run_plot: Option<PathBuf>,
    /// Write the run as a CSV run file (for `vdyn plot` and `vdyn animate`).
    #[arg(long, value_name = "FILE.csv")]
    run_out: Option<PathBuf>,
    /// Interval of the rows in --run-out.
    #[arg(long, default_value = "10ms", allow_hyphen_values = true)]
    run_interval: String,
    /// Image size for the plots, `WIDTHxHEIGHT` in pixels.
    #[arg(long, default_value = "1100x750")]
    size: String,
    /// Print the equations with the numbers substituted.
    #[arg(long)]
    explain: bool,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// The gravity constant (weights, grade and braking forces; the unit `g` in inputs).
    #[command(flatten)]
    pub gravity: crate::args::GravityArg,
}

#[derive(Serialize)]
struct Report<'a> {
    vehicle: &'a str,
    mass_kg: f64,
    drive: &'static str,
    max_power_w: f64,
    max_power_speed_rpm: f64,
    max_torque_nm: f64,
    max_torque_speed_rpm: f64,
    shift_speed_rpm: f64,
    mu: f64,
    grade_deg: f64,
    top_speed: &'a TopSpeed,
    acceleration: &'a AccelerationRun,
    gradeability: &'a [GearGradeability],
    power_needed: &'a [PowerNeeded],
    mass_factor_per_gear: Vec<f64>,
}

fn rpm(w: f64) -> f64 {
    w * 30.0 / std::f64::consts::PI
}

fn parse_size(text: &str) -> Result<(u32, u32)> {
    let Some((w, h)) = text.trim().split_once(['x', 'X', '×']) else {
        bail!("--size: `{text}` is not WIDTHxHEIGHT in pixels (e.g. 1100x750)");
    };
    match (w.trim().parse::<u32>(), h.trim().parse::<u32>()) {
        (Ok(w), Ok(h)) => Ok((w, h)),
        _ => bail!("--size: `{text}` is not WIDTHxHEIGHT in whole pixels (e.g. 1100x750)"),
    }
}

/// Renders charts to a file whose extension says the format.
pub fn write_charts(
    option: &str,
    path: &Path,
    title: &str,
    charts: &[Chart],
    size: (u32, u32),
) -> Result<()> {
    let format = vdyn_viz::ImageFormat::from_path(&path.to_string_lossy()).with_context(|| {
        format!("{option}: `{}` has no .svg or .png extension; the format follows it", path.display())
    })?;
    let bytes = render_charts(title, charts, size.0, size.1, format)?;
    crate::outfile::write_path(option, path, &bytes)
}

fn binding_name(b: Binding) -> &'static str {
    match b {
        Binding::Power => "power",
        Binding::Traction => "traction",
        Binding::Tipping => "tipping (front axle unloads)",
        Binding::Shift => "shift",
        Binding::RevLimit => "rev limit",
    }
}

/// The run as a CSV run file: the columns `plot` and `animate` read (straight ahead along x),
/// then the performance columns.
fn run_csv(car: &Car, run: &AccelerationRun, interval: f64) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# vdyn performance run: acceleration from rest");
    let _ = writeln!(s, "# vehicle: {}", car.name);
    let _ = writeln!(s, "# limited_by codes: 0 power, 1 traction, 2 tipping, 3 shift, 4 rev limit");
    let _ = writeln!(s, "# axes: straight ahead along x (east); SI units unless the header says otherwise");
    s.push_str(
        "t,cg_x,cg_y,heading,speed,yaw_rate_out,long_accel,lat_accel,steer_angle,gear [-],engine_speed [rpm],tractive_force [N],limited_by [-]\n",
    );
    let mut next = 0.0;
    let last = run.samples.len().saturating_sub(1);
    for (i, p) in run.samples.iter().enumerate() {
        if p.t_s + 1e-12 < next && i != last {
            continue;
        }
        next = p.t_s + interval;
        let code = match p.limited_by {
            Binding::Power => 0,
            Binding::Traction => 1,
            Binding::Tipping => 2,
            Binding::Shift => 3,
            Binding::RevLimit => 4,
        };
        let _ = writeln!(
            s,
            "{},{},0,0,{},0,{},0,0,{},{},{},{}",
            vdyn::sim::run_file::format_time(p.t_s, run.step_s),
            p.distance_m,
            p.speed_mps,
            p.accel_mps2,
            p.gear,
            p.engine_speed_rpm,
            p.tractive_force_n,
            code
        );
    }
    s
}

/// Runs `vdyn performance`.
pub fn run(a: &PerformanceArgs, edge: &Edge) -> Result<()> {
    let mut vehicle = load_vehicle(&a.vehicle, edge)?;
    if let Some(p) = vehicle.powertrain.as_mut() {
        if let Some(text) = &a.shift_speed {
            p.shift_speed = Some(match text.trim() {
                "max-power" => ShiftPolicy::MaxPower,
                "rev-limit" => ShiftPolicy::RevLimit,
                other => ShiftPolicy::EngineSpeed(edge.positive(
                    "--shift-speed",
                    other,
                    Dimension::AngularVelocity,
                )?),
            });
        }
        if let Some(t) = &a.shift_time {
            p.shift_time = Some(edge.non_negative("--shift-time", t, Dimension::Time)?);
        }
        if let Some(t) = &a.launch_speed {
            p.launch_speed = Some(edge.positive("--launch-speed", t, Dimension::AngularVelocity)?);
        }
    }
    let g = edge.ctx.gravity;
    let car = Car::from_vehicle(&vehicle, g).map_err(|e| anyhow::anyhow!("--vehicle: {e}"))?;
    let mu = edge.quantity("--mu", &a.mu, Dimension::Dimensionless)?;
    if mu < 0.0 {
        bail!("--mu: `{}` must be ≥ 0", a.mu);
    }
    let theta = a.grade.si();
    let opts = RunOptions {
        mu,
        grade: theta,
        step: edge.positive("--step", &a.step, Dimension::Time)?,
        max_time: edge.positive("--max-time", &a.max_time, Dimension::Time)?,
        target_speed: edge.positive("--to", &a.to, Dimension::Velocity)?,
        target_distance: edge.positive("--distance", &a.distance, Dimension::Length)?,
    };
    if opts.step > 0.05 {
        bail!("--step: `{}` is too coarse for the run (at most 50 ms)", a.step);
    }
    let speeds = edge.list("--speeds", &a.speeds, Dimension::Velocity)?;
    if speeds.iter().any(|v| *v < 0.0) {
        bail!("--speeds: `{}` must be speeds ≥ 0", a.speeds);
    }
    let plot_grades = edge.list("--plot-grades", &a.plot_grades, Dimension::Angle)?;
    let interval = edge.positive("--run-interval", &a.run_interval, Dimension::Time)?;
    let size = parse_size(&a.size)?;
    let pt = &car.powertrain;
    let r = car.wheel_radius;
    let top = top_speed(&car, mu, theta)?;
    let run = acceleration_run(&car, &opts)?;
    let grades = gradeability(&car, mu, 400)?;
    let power = power_needed(&car, &speeds, theta);
    let m = car.chassis.mass;
    let mass_factor: Vec<f64> = (0..pt.gears()).map(|k| 1.0 + pt.rotating_mass(k, r, false) / m).collect();
    let report = Report {
        vehicle: &car.name,
        mass_kg: m,
        drive: pt.drive.name(),
        max_power_w: pt.engine_power(pt.max_power_speed()),
        max_power_speed_rpm: rpm(pt.max_power_speed()),
        max_torque_nm: pt.engine_torque(pt.max_torque_speed()),
        max_torque_speed_rpm: rpm(pt.max_torque_speed()),
        shift_speed_rpm: rpm(pt.shift_speed()),
        mu,
        grade_deg: theta.to_degrees(),
        top_speed: &top,
        acceleration: &run,
        gradeability: &grades,
        power_needed: &power,
        mass_factor_per_gear: mass_factor.clone(),
    };
    let mut warnings = Vec::new();
    if run.zero_to_100_kmh_s.is_none() {
        warnings.push(format!(
            "the run did not reach 100 km/h (it ended by {} at {} km/h)",
            run.ended_by.replace('_', " "),
            fmt_num(run.end_speed_mps * 3.6)
        ));
    }
    if run.zero_to_400_m_s.is_none() {
        warnings.push(format!("the run did not reach 400 m (it ended at {} m)", fmt_num(run.end_distance_m)));
    }
    if run.samples.iter().any(|s| s.limited_by == Binding::Tipping) {
        warnings.push(
            "the front axle unloads during the run (a wheelie): the acceleration is capped there".into(),
        );
    }
    let balance_scale = run.energy.engine_work_j.abs().max(1.0);
    let worst = run.energy.driveline_residual_j.abs().max(run.energy.body_residual_j.abs());
    if worst > 1e-4 * balance_scale {
        warnings.push(format!(
            "the energy balance closes only to {} J of {} J: use a smaller --step",
            fmt_num(worst),
            fmt_num(balance_scale)
        ));
    }

    let explain = a.explain.then(|| {
        let mut e = Explain::default();
        let w = car.chassis.weight();
        e.line(format!(
            "Vehicle `{}`: M = {}, W = M g = {}, r = {}, {} drive, η = {}",
            car.name,
            q(m, "kg"),
            q(w, "N"),
            q(r, "m"),
            pt.drive.name(),
            fmt_num(pt.efficiency)
        ));
        e.line("Tractive effort in gear k, full load, steady speed (Gillespie eq. 2-9, a = 0):");
        e.line("  F_k(V) = T_e(ω_e) N_k N_f η / r,  ω_e = N_k N_f V / r");
        e.line("Effective mass (eq. 2-11): M + M_r, M_r = [(I_e + I_t) N_tf² + I_d N_f² + I_w]/r²:");
        for (k, f) in mass_factor.iter().enumerate() {
            e.line(format!(
                "  gear {}: N_tf = {}, M_r = {}, mass factor (M + M_r)/M = {}",
                k + 1,
                fmt_num(pt.overall_ratio(k)),
                q(pt.rotating_mass(k, r, false), "kg"),
                fmt_num(*f)
            ));
        }
        let f0 = car.road_load.rolling.coefficient(0.0);
        let lim = traction_limit(&car.chassis, pt.drive, mu, f0, theta);
        e.line(format!(
            "Traction limit at rest (eq. 2-19 to 2-22 with the load transfer W_r = W cos θ (b − f_r h)/L + h F/L): \
             F_max = {} ({}), axle loads front {} / rear {}",
            q(lim.force_n, "N"),
            binding_name(lim.limited_by),
            q(lim.front_axle_n, "N"),
            q(lim.rear_axle_n, "N")
        ));
        e.line(format!(
            "Road load (ch. 4): R(V) = ½ ρ C_D A V² + f_r W cos θ + W sin θ, ½ ρ C_D A = {}, f_r(0) = {}",
            q(car.road_load.drag_factor(), "kg/m"),
            fmt_num(f0)
        ));
        e.line(format!(
            "Top speed: the highest V with min(F_k, F_max) ≥ R(V) over all gears: {} in gear {} at {} ({})",
            q(top.speed_kmh, "km/h"),
            top.gear,
            q(top.engine_speed_rpm, "rpm"),
            binding_name(top.limited_by)
        ));
        e.line(format!(
            "Run: launch with the clutch slipping at {} until the gearbox input reaches it ({}); \
             upshift at {}, {} without torque; a = min[(F_k − R)/(M + M_r), (F_max − R)/M] integrated with RK4, step {}",
            q(rpm(pt.launch_speed), "rpm"),
            q(run.launch_time_s, "s"),
            q(rpm(pt.shift_speed()), "rpm"),
            q(pt.shift_time, "s"),
            q(opts.step, "s")
        ));
        let en = &run.energy;
        e.line(format!(
            "Energy: engine {} = clutch {} + driveline {} + tires {} + rotating parts {} (residual {}); \
             tires {} = ½MV² {} + road loads {} (residual {})",
            q(en.engine_work_j, "J"),
            q(en.clutch_loss_j, "J"),
            q(en.driveline_loss_j, "J"),
            q(en.tractive_work_j, "J"),
            q(en.rotating_energy_gain_j, "J"),
            q(en.driveline_residual_j, "J"),
            q(en.tractive_work_j, "J"),
            q(en.kinetic_energy_j, "J"),
            q(en.road_load_work_j, "J"),
            q(en.body_residual_j, "J")
        ));
        e.blank();
        e
    });

    let mut t = Table::new(format!(
        "Acceleration performance — vehicle `{}`, μ = {}, grade {}",
        car.name,
        fmt_num(mu),
        q(theta.to_degrees(), "deg")
    ));
    t.num("mass", m, "kg");
    t.text("drive", pt.drive.name());
    t.text(
        "maximum power",
        format!("{} kW at {} rpm", fmt_num(report.max_power_w / 1e3), fmt_num(report.max_power_speed_rpm)),
    );
    t.text(
        "maximum torque",
        format!("{} N·m at {} rpm", fmt_num(report.max_torque_nm), fmt_num(report.max_torque_speed_rpm)),
    );
    t.heading("Top speed");
    t.num("top speed", top.speed_kmh, "km/h");
    t.text(
        "    in gear",
        format!(
            "{} at {} rpm, limited by {}",
            top.gear,
            fmt_num(top.engine_speed_rpm),
            binding_name(top.limited_by)
        ),
    );
    t.num("    engine power used there", top.engine_power_w / 1e3, "kW");
    t.heading("Acceleration from rest");
    match run.zero_to_100_kmh_s {
        Some(s) => t.num("0-100 km/h", s, "s"),
        None => t.text("0-100 km/h", "not reached"),
    };
    match (run.zero_to_400_m_s, run.speed_at_400_m_kmh) {
        (Some(s), Some(v)) => t.text("0-400 m", format!("{} s at {} km/h", fmt_num(s), fmt_num(v))),
        _ => t.text("0-400 m", "not reached"),
    };
    if (opts.target_speed - 100.0 / 3.6).abs() > 1e-9 {
        match run.time_to_target_s {
            Some(s) => t.num(format!("0-{} km/h", fmt_num(opts.target_speed * 3.6)), s, "s"),
            None => t.text(format!("0-{} km/h", fmt_num(opts.target_speed * 3.6)), "not reached"),
        };
    }
    t.num("clutch slipping (launch)", run.launch_time_s, "s");
    t.num("traction-limited", run.traction_limited_s, "s");
    t.num("power-limited", run.power_limited_s, "s");
    t.num("shifting (no torque)", run.shifting_s, "s");
    for s in &run.shifts {
        t.text(
            format!("    shift {}→{}", s.from_gear, s.to_gear),
            format!(
                "at {} s, {} km/h, {} rpm",
                fmt_num(s.time_s),
                fmt_num(s.speed_kmh),
                fmt_num(s.engine_speed_rpm)
            ),
        );
    }
    t.heading("Gradeability (steady speed)");
    for gr in &grades {
        t.text(
            format!("gear {}", gr.gear),
            format!(
                "{} % ({} deg) at {} km/h, limited by {}",
                fmt_num(gr.max_grade_percent),
                fmt_num(gr.max_grade_deg),
                fmt_num(gr.at_speed_mps * 3.6),
                binding_name(gr.limited_by)
            ),
        );
    }
    t.heading("Power needed at constant speed");
    for p in &power {
        t.text(
            format!("at {} km/h", fmt_num(p.speed_mps * 3.6)),
            format!(
                "{} kW at the wheels, {} kW at the engine (drag {} N, rolling {} N)",
                fmt_num(p.wheel_power_w / 1e3),
                fmt_num(p.engine_power_w / 1e3),
                fmt_num(p.drag_n),
                fmt_num(p.rolling_n)
            ),
        );
    }
    t.heading("Energy balance of the run");
    t.num("driveline residual", run.energy.driveline_residual_j, "J");
    t.num("body residual", run.energy.body_residual_j, "J");
    t.num("    of engine work", run.energy.engine_work_j, "J");

    let mut written = Vec::new();
    if let Some(path) = &a.plot {
        let curves = tractive_curves(&car, 200);
        let mut series: Vec<Series> = curves
            .iter()
            .map(|c| Series {
                name: format!("gear {}", c.gear),
                points: c.speed_mps.iter().zip(&c.tractive_force_n).map(|(v, f)| (v * 3.6, *f)).collect(),
                style: Style::Solid,
            })
            .collect();
        let vmax = curves.iter().flat_map(|c| c.speed_mps.iter()).copied().fold(0.0, f64::max);
        let w = car.chassis.weight();
        for &th in &plot_grades {
            let pts: Vec<(f64, f64)> = (0..=200)
                .map(|i| {
                    let v = vmax * i as f64 / 200.0;
                    (v * 3.6, car.road_load.total(v, w, th))
                })
                .collect();
            series.push(Series {
                name: format!("road load, {} % grade", fmt_num(100.0 * th.tan())),
                points: pts,
                style: Style::Reference,
            });
        }
        let lim = traction_limit(&car.chassis, pt.drive, mu, car.road_load.rolling.coefficient(0.0), 0.0);
        series.push(Series {
            name: format!("traction limit, μ = {}", fmt_num(mu)),
            points: vec![(0.0, lim.force_n), (vmax * 3.6, lim.force_n)],
            style: Style::Reference,
        });
        let fmax = curves.iter().flat_map(|c| c.tractive_force_n.iter()).copied().fold(0.0, f64::max);
        let chart = Chart {
            caption: format!("top speed {} km/h in gear {}", fmt_num(top.speed_kmh), top.gear),
            x_label: "road speed V [km/h]".into(),
            y_label: "tractive effort, road load [N]".into(),
            series,
            y_range: Some((0.0, 1.1 * fmax)),
            x_range: Some((0.0, vmax * 3.6 * 1.02)),
        };
        write_charts(
            "--plot",
            path,
            &format!("vdyn: tractive effort per gear — {}", car.name),
            &[chart],
            size,
        )?;
        written.push(path.display().to_string());
    }
    if let Some(path) = &a.run_plot {
        let pick = |f: &dyn Fn(&vdyn::performance::RunSample) -> f64| -> Vec<(f64, f64)> {
            run.samples.iter().step_by((run.samples.len() / 3000).max(1)).map(|s| (s.t_s, f(s))).collect()
        };
        let charts = [
            Chart {
                caption: match run.zero_to_100_kmh_s {
                    Some(t100) => format!("0-100 km/h in {} s", fmt_num(t100)),
                    None => "speed".into(),
                },
                x_label: "time t [s]".into(),
                y_label: "speed [km/h]".into(),
                series: vec![Series {
                    name: "speed".into(),
                    points: pick(&|s| s.speed_mps * 3.6),
                    style: Style::Solid,
                }],
                y_range: None,
                x_range: None,
            },
            Chart {
                caption: "gear (0 while shifting)".into(),
                x_label: "time t [s]".into(),
                y_label: "gear [-]".into(),
                series: vec![Series {
                    name: "gear".into(),
                    points: pick(&|s| {
                        if s.phase == vdyn::performance::Phase::Shift { 0.0 } else { s.gear as f64 }
                    }),
                    style: Style::Solid,
                }],
                y_range: Some((0.0, pt.gears() as f64 + 0.5)),
                x_range: None,
            },
            Chart {
                caption: "engine speed".into(),
                x_label: "time t [s]".into(),
                y_label: "engine speed [rpm]".into(),
                series: vec![Series {
                    name: "engine".into(),
                    points: pick(&|s| s.engine_speed_rpm),
                    style: Style::Solid,
                }],
                y_range: None,
                x_range: None,
            },
        ];
        write_charts(
            "--run-plot",
            path,
            &format!("vdyn: acceleration from rest — {}", car.name),
            &charts,
            size,
        )?;
        written.push(path.display().to_string());
    }
    if let Some(path) = &a.run_out {
        crate::outfile::write_path("--run-out", path, run_csv(&car, &run, interval))?;
        written.push(path.display().to_string());
    }
    for wfile in &written {
        t.text("wrote", wfile.clone());
    }
    t.warnings(&warnings);
    emit(a.json, &report, explain.as_ref(), t.render(), &warnings)
}
