//! `vdyn simulate`: run a scenario file, or a model with constant inputs from flags, and write the
//! recorded run as CSV, a JSON summary and the course geometry.

use crate::args::{Edge, load_vehicle};
use crate::outfile;
use crate::output::{Table, print};
use anyhow::{Context, Result, anyhow, bail};
use clap::Args;
use std::path::{Path, PathBuf};
use vdyn::models::ModelKind;
use vdyn::sim::job::{JobError, Prepared, load_scenario, run_kind, run_warnings};
use vdyn::sim::{
    CORE_DIMENSIONS, Control, Initial, Method, Recorded, RunSpec, SimError, SolverSettings, StopEvents,
    Warning,
};
use vdyn::units::{Dimension, parse_any, parse_quantity};

/// The long `--help` text (set on the subcommand in `main.rs`).
pub const LONG_ABOUT: &str = "Run a vehicle model and record the run.

Either give a scenario file (TOML; see examples/scenarios/), or the flag form:
  vdyn simulate --model st --vehicle bmw-320i --init 0,0,0,20,0,0,0 --input 0,0 --duration 5 -o run.csv

Axes are CommonRoad's: x east, y north, yaw counter-clockwise from x, steering angle positive to the \
left. --init takes CommonRoad's 7-value core state x, y, steer, v, yaw, yaw_rate, slip (each may \
carry a unit, e.g. 60km/h); --state takes the model's full state in model order; --input the \
model's inputs in model order (CommonRoad models: steer_rate, accel), held constant. A scenario's \
held_inputs gives one row of inputs per step of euler or rk4, row k held over step k (as an FMI \
Co-Simulation host holds an FMU's inputs over each communication step; see vdyn fmu export).

CSV columns: t, the model's states in model order, the inputs as u_<name>, then cg_x, cg_y, \
heading, speed, yaw_rate_out, long_accel, lat_accel, steer_angle, slip_angle_cg (and \
hitch_angle_out for models with a trailer); SI units. The first row is at t = 0, the last exactly \
at the end time.";

/// Arguments of `vdyn simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Scenario file (TOML). Without it, give --model, --vehicle, --init or --state, --input, --duration.
    scenario: Option<PathBuf>,
    /// The run: model, vehicle, initial state, inputs, duration, integrator.
    #[command(flatten)]
    pub run: RunFlags,
    /// Write the run file to FILE (`-` for stdout): `# vdyn run 1`, a `# meta:` JSON line (model,
    /// vehicle, integrator, course, units), then the CSV.
    #[arg(short = 'o', long = "output", value_name = "FILE", allow_hyphen_values = true)]
    output: Option<PathBuf>,
    /// Write the JSON summary to FILE (`-` for stdout).
    #[arg(long, value_name = "FILE", allow_hyphen_values = true)]
    summary: Option<PathBuf>,
    /// Print the JSON summary on standard output instead of the table (the run itself goes to
    /// a file with -o FILE).
    #[arg(long)]
    json: bool,
    /// Write the course (cones with hit flags, lane boundaries, reference path) as JSON to FILE.
    #[arg(long, value_name = "FILE.json")]
    course_out: Option<PathBuf>,
    /// Also write the run as a self-contained HTML animation to FILE (see `vdyn animate`).
    #[arg(long, value_name = "FILE.html")]
    animate: Option<PathBuf>,
    /// The gravity constant.
    #[command(flatten)]
    pub gravity: crate::args::GravityArg,
}

/// The flags that define a run (the flag form of `vdyn simulate`, shared with `vdyn sweep`); with a
/// scenario file, the integrator flags override the file.
#[derive(Debug, Clone, Args, Default)]
pub struct RunFlags {
    /// Model name (pm, ks, kst, st, stn, std, mb, rigid6).
    #[arg(long)]
    pub model: Option<String>,
    /// Vehicle preset name or vehicle TOML file (flag form).
    #[arg(long, value_name = "PRESET|FILE")]
    pub vehicle: Option<String>,
    /// CommonRoad 7-value initial state x,y,steer,v,yaw,yaw_rate,slip (units allowed).
    #[arg(long, allow_hyphen_values = true, conflicts_with = "state")]
    pub init: Option<String>,
    /// The model's full initial state, comma-separated in model order.
    #[arg(long, allow_hyphen_values = true)]
    pub state: Option<String>,
    /// The model's inputs, comma-separated in model order, held constant.
    #[arg(long, allow_hyphen_values = true)]
    pub input: Option<String>,
    /// End time (e.g. `5s`).
    #[arg(long, allow_hyphen_values = true)]
    pub duration: Option<String>,
    /// Integration step (fixed-step methods) or output step (dopri5); default 1 ms.
    #[arg(long, allow_hyphen_values = true)]
    pub step: Option<String>,
    /// Integrator: rk4 (default), dopri5 or euler.
    #[arg(long)]
    pub integrator: Option<String>,
    /// Arithmetic of st, std and mb: fast (default) or parity (CommonRoad's rounding, bit for bit).
    #[arg(long)]
    pub arithmetic: Option<String>,
    /// Record one row every N steps (default 1: every step).
    #[arg(long)]
    pub record_every: Option<usize>,
    /// Relative tolerance of dopri5.
    #[arg(long)]
    pub rtol: Option<f64>,
    /// Absolute tolerance of dopri5.
    #[arg(long)]
    pub atol: Option<f64>,
    /// Standstill, gear, grade.
    #[command(flatten)]
    pub model_flags: crate::args::ModelFlags,
}

/// Parses a comma-separated list whose components have the given dimensions (`None`: any unit).
fn parse_components(option: &str, text: &str, dims: &[Option<Dimension>], edge: &Edge) -> Result<Vec<f64>> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != dims.len() {
        bail!(
            "{option}: `{text}` has {}, expected {}",
            vdyn::suggest::count(parts.len(), "value"),
            dims.len()
        );
    }
    parts
        .iter()
        .zip(dims)
        .enumerate()
        .map(|(i, (p, dim))| {
            let v = match dim {
                Some(d) => parse_quantity(p, *d, &edge.ctx),
                None => parse_any(p, &edge.ctx).map(|(v, _)| v),
            };
            v.map_err(|e| anyhow!("{option}: value {} `{p}`: {e}", i + 1))
        })
        .collect()
}

fn flag_form(a: &RunFlags, edge: &Edge) -> Result<(vdyn::Vehicle, Prepared)> {
    let model =
        a.model.as_deref().ok_or_else(|| anyhow!("give a scenario file, or --model with the flag form"))?;
    let kind = ModelKind::from_name(model).map_err(|e| anyhow!("--model: {e}"))?;
    let vspec = a.vehicle.as_deref().ok_or_else(|| anyhow!("--vehicle is required with --model"))?;
    let vehicle = load_vehicle(vspec, edge)?;
    let info = kind.info();
    let initial = match (&a.init, &a.state) {
        (Some(t), None) => {
            let v = parse_components("--init", t, &CORE_DIMENSIONS.map(Some), edge)?;
            let mut core = [0.0; 7];
            core.copy_from_slice(&v);
            Initial::Core(core)
        }
        (None, Some(t)) => {
            let dims: Vec<_> = info.states.iter().map(|s| s.dimension()).collect();
            Initial::State(parse_components("--state", t, &dims, edge).map_err(|e| {
                anyhow!(
                    "{e} (model `{}` states: {})",
                    info.name,
                    info.states.iter().map(|s| s.name).collect::<Vec<_>>().join(", ")
                )
            })?)
        }
        _ => bail!("give --init x,y,steer,v,yaw,yaw_rate,slip or --state (the model's full state)"),
    };
    let input_dims: Vec<_> = info.input_roles.iter().map(|r| Some(r.dimension())).collect();
    let inputs = match &a.input {
        Some(t) => parse_components("--input", t, &input_dims, edge).map_err(|e| {
            anyhow!(
                "{e} (model `{}` inputs: {})",
                info.name,
                info.inputs.iter().map(|s| s.name).collect::<Vec<_>>().join(", ")
            )
        })?,
        None => vec![0.0; info.inputs.len()],
    };
    let duration = edge.positive(
        "--duration",
        a.duration.as_deref().ok_or_else(|| anyhow!("--duration is required with --model"))?,
        Dimension::Time,
    )?;
    let spec = RunSpec {
        solver: SolverSettings::default(),
        duration,
        stop: StopEvents::default(),
        control: Control::Raw(inputs),
        footprint: None,
    };
    Ok((vehicle, Prepared { kind, initial, spec }))
}

/// Loads a scenario file (its vehicle path relative to the file) and prepares its run.
pub fn file_form(path: &Path, edge: &Edge) -> Result<(vdyn::Vehicle, Prepared)> {
    load_scenario(path, &edge.ctx).map_err(|e| anyhow!("{e}"))
}

/// Resolves a run from a scenario file or the flag form, then applies the integrator overrides.
pub fn prepare_run(scenario: Option<&Path>, a: &RunFlags, edge: &Edge) -> Result<(vdyn::Vehicle, Prepared)> {
    let (vehicle, mut p) = match scenario {
        Some(path) => {
            let flag_form_only = [
                ("--model", a.model.is_some()),
                ("--vehicle", a.vehicle.is_some()),
                ("--init", a.init.is_some()),
                ("--state", a.state.is_some()),
                ("--input", a.input.is_some()),
                ("--duration", a.duration.is_some()),
            ];
            if let Some((flag, _)) = flag_form_only.iter().find(|(_, given)| *given) {
                bail!(
                    "{flag} belongs to the flag form; with a scenario file set it in the file (`{}`)",
                    path.display()
                );
            }
            file_form(path, edge)?
        }
        None => flag_form(a, edge)?,
    };
    // Flags override the file's integrator settings.
    if let Some(s) = &a.step {
        p.spec.solver.step = edge.positive("--step", s, Dimension::Time)?;
    }
    if let Some(m) = &a.integrator {
        p.spec.solver.method = m
            .parse::<Method>()
            .map_err(|_| anyhow!("--integrator: `{m}` is not one of rk4, dopri5, euler"))?;
    }
    if let Some(name) = &a.arithmetic {
        p.spec.solver.arithmetic = crate::args::arithmetic("--arithmetic", name)?;
    }
    let mut options = p.spec.solver.model_options();
    a.model_flags.apply(edge, &mut options)?;
    (p.spec.solver.low_speed, p.spec.solver.gear, p.spec.solver.grade) =
        (options.low_speed, options.gear, options.grade);
    if let Some(n) = a.record_every {
        if n == 0 {
            bail!("--record-every: 0 must be a whole number ≥ 1");
        }
        p.spec.solver.record_every = n;
    }
    for (name, v, slot) in
        [("--rtol", a.rtol, &mut p.spec.solver.rtol), ("--atol", a.atol, &mut p.spec.solver.atol)]
    {
        if let Some(v) = v {
            if !(v > 0.0 && v.is_finite()) {
                bail!("{name}: {v} must be a positive number");
            }
            *slot = v;
        }
    }
    Ok((vehicle, p))
}

/// Runs `vdyn simulate`.
pub fn run(a: &SimulateArgs, edge: &Edge) -> Result<()> {
    for (option, target) in [("-o", &a.output), ("--summary", &a.summary)] {
        if a.json && target.as_ref().is_some_and(|t| t.as_os_str() == "-") {
            bail!(
                "--json: {option} - also writes to standard output; give {option} a file, or leave out --json"
            );
        }
    }
    let (vehicle, p) = prepare_run(a.scenario.as_deref(), &a.run, edge)?;
    // Output targets are checked before the run, so a missing directory fails at once.
    for (option, target) in [
        ("--output", &a.output),
        ("--summary", &a.summary),
        ("--course-out", &a.course_out),
        ("--animate", &a.animate),
    ] {
        if let Some(t) = target {
            outfile::check_path(option, t)?;
        }
    }
    // A numerical fault keeps the rows recorded up to it: they are written like a finished run,
    // and then the fault is the error (exit code 1).
    let (mut rec, fault) = match run_kind(p.kind, &vehicle, &p.initial, &p.spec, edge.ctx.gravity) {
        Ok(rec) => (rec, None),
        Err(JobError::Sim(SimError::Diverged(d))) => {
            let message = d.to_string();
            (d.partial, Some(message))
        }
        Err(JobError::Sim(e @ SimError::Unstable(_))) => {
            let key = if a.scenario.is_some() { "integrator.step" } else { "--step" };
            bail!("{key}: {e}")
        }
        Err(e) => bail!("{e}"),
    };
    if let Some(m) = &fault {
        rec.summary.warnings.push(Warning::NumericalFault { message: m.clone() });
    }
    let warnings = run_warnings(p.kind, &vehicle, &p.spec, &rec);
    rec.summary.warnings.extend(warnings);
    let mut stdout_used = false;
    if let Some(o) = &a.output {
        let text = crate::commands::animate::run_file_text(&rec, &vehicle, &p.spec.solver, edge.ctx.gravity)?;
        outfile::write_path("--output", o, text)?;
        stdout_used |= o.as_os_str() == "-";
    }
    if let Some(s) = &a.summary {
        crate::finite::ensure_finite(&rec.summary)?;
        let text = crate::output::json_text(&rec.summary)?;
        outfile::write_path("--summary", s, text)?;
        stdout_used |= s.as_os_str() == "-";
    }
    if let Some(message) = fault {
        let kept: Vec<String> = [&a.output, &a.summary]
            .into_iter()
            .flatten()
            .filter(|p| p.as_os_str() != "-")
            .map(|p| format!("`{}`", p.display()))
            .collect();
        if kept.is_empty() {
            bail!("{message}");
        }
        bail!("{message}; written to {}", kept.join(" and "));
    }
    if let Some(c) = &a.course_out {
        let Some(course) = &rec.course else {
            bail!("--course-out: this run has no course (give a [course] in the scenario)")
        };
        let text = crate::output::json_text(course)?;
        outfile::write_path("--course-out", c, text)?;
    }
    let animation = match &a.animate {
        Some(html) => {
            let run = crate::commands::animate::run_of(&rec, "the simulated run")?;
            let course = crate::commands::animate::course_of(&rec)?;
            let title = format!("vdyn simulate: model {} on {}", rec.summary.model, vehicle.name);
            let report = crate::commands::animate::write_player(
                &run,
                &vehicle,
                course.as_ref(),
                50.0,
                &title,
                html,
                edge.ctx.gravity,
            )
            .context("--animate")?;
            Some(report)
        }
        None => None,
    };
    // After the table or the JSON, so that it is the last thing a terminal shows.
    let not_written = || {
        if a.output.is_none() {
            eprintln!("{NOT_WRITTEN}");
        }
    };
    if a.json {
        crate::finite::ensure_finite(&rec.summary)?;
        crate::output::print_json(&rec.summary)?;
        not_written();
        return Ok(());
    }
    if stdout_used {
        // The table is not printed when the run or the summary go to standard output: its
        // warnings go to standard error.
        for w in &rec.summary.warnings {
            eprintln!("warning: {w}");
        }
    } else {
        print(&summary_table(&rec, &vehicle.name, a).render())?;
        if let Some(r) = &animation {
            print(&crate::commands::animate::report_table(r))?;
        }
    }
    not_written();
    Ok(())
}

/// The human summary.
pub fn summary_table(rec: &Recorded, vehicle: &str, a: &SimulateArgs) -> Table {
    let s = &rec.summary;
    let mut t = Table::new(format!("vdyn simulate: model {} on {vehicle}", s.model));
    t.note("axes: x east, y north, yaw counter-clockwise, steer left positive (CommonRoad)");
    t.text("integrator", format!("{:?}", s.integrator).to_lowercase())
        .text("arithmetic", s.arithmetic.name())
        .num("end time", s.end_time_s, "s")
        .text("stopped by", s.stop_reason.name())
        .num("rows recorded", rec.rows.len() as f64, "")
        .num("integrator steps", s.steps as f64, "")
        .num("peak lateral acceleration", s.peak_lat_accel_mps2, "m/s^2")
        .num("peak lateral acceleration", s.peak_lat_accel_g, "g")
        .num("peak yaw rate", s.peak_yaw_rate_radps.to_degrees(), "deg/s")
        .num("final speed", s.final_speed_mps, "m/s")
        .num("distance travelled", s.distance_m, "m");
    if let Some(g) = s.yaw_rate_gain_per_s {
        t.num("yaw-rate gain r/δ (final)", g, "1/s");
    }
    if let Some(g) = s.lat_accel_gain_mps2_per_rad {
        t.num("lateral-acceleration gain a_y/δ (final)", g, "m/s^2/rad");
    }
    if s.cones_total > 0 {
        t.text("cones hit", format!("{} of {}", s.cones_hit, s.cones_total));
    }
    if let (Some(m), Some(r)) = (s.max_path_error_m, s.rms_path_error_m) {
        t.num("max path error", m, "m").num("RMS path error", r, "m");
    }
    let warnings: Vec<String> = s.warnings.iter().map(ToString::to_string).collect();
    t.warnings(&warnings);
    if let Some(o) = &a.output {
        t.note(format!("run written to {}", o.display()));
    }
    t
}

/// The line on standard error for a run without `-o`: its rows were not kept.
pub const NOT_WRITTEN: &str =
    "vdyn simulate: no run file written (give -o FILE to write the run, or -o - for standard output)";
