//! `vdyn animate`: a recorded run as one self-contained HTML page that plays it top-down.
//!
//! Axes as the run (CommonRoad earth frame): x east, y north, drawn with y up; yaw, steer and
//! hitch angles counter-clockwise (left) positive.

use crate::args::{Edge, load_vehicle};
use crate::output::{Table, fmt_num, print, print_json};
use anyhow::{Context, Result, bail};
use clap::Args;
use serde::Serialize;
use std::path::{Path, PathBuf};
use vdyn::Vehicle;
use vdyn_viz::{Course, PlayerOptions, Run, Trajectory, VehicleShape, render_player};

/// The long help of `vdyn animate` (set on the subcommand in `main.rs`).
pub const LONG_ABOUT: &str = "Write a recorded run as one self-contained HTML page that plays it in a \
top-down view: the vehicle body to scale with its wheels turning with the steer angle, the trailer \
on its hitch, the CG path and the wheel tracks, the course (cones, lane boundaries, reference \
path), a grid with a metre scale, and a camera that follows the vehicle or shows the whole path. \
Controls: play/pause, speed 0.25x to 4x, a time slider, and a readout of time, speed, yaw rate, \
lateral acceleration and steer angle. Open the page with `?t=SECONDS` (or `#t=SECONDS`) to show one \
moment, paused; add `camera=whole` to start with the whole path in view. The page loads nothing from the network and works from disk.

The run is the run file that `vdyn simulate -o` writes (or `vdyn simulate --animate FILE.html` \
does both at once): its metadata line names the vehicle, with every parameter, and the course, so \
both are drawn without flags. --vehicle and --course, when given, win over the file's metadata. \
A plain CSV works too. Columns are looked up by name, first match wins: time `t`; CG position `cg_x`, \
`cg_y` (else `x`, `y`, which for the kinematic models is the rear axle: a warning says so); \
heading `heading` (else `yaw`); `speed` (else `v`); yaw rate `yaw_rate_out` (else `yaw_rate`); \
`lat_accel`; front steer angle `steer_angle` (else `steer`); and, for a trailer, `hitch_angle_out` \
(else `hitch_angle`). A missing column is an error that names it. SI units, radians; axes x east, \
y north, angles counter-clockwise.";

/// Arguments of `vdyn animate`.
#[derive(Debug, Args)]
pub struct AnimateArgs {
    /// The run CSV.
    run: PathBuf,
    /// The HTML file to write.
    #[arg(short, long, value_name = "FILE.html")]
    output: PathBuf,
    /// Vehicle preset or TOML file whose body, wheels and trailer are drawn; wins over the run
    /// file's metadata. Default: the vehicle in the run file's metadata, else a plain CSV's
    /// `# vehicle:` comment, else `semi-trailer-truck` when the run has a hitch angle, else
    /// `bmw-320i`.
    #[arg(long, value_name = "PRESET|FILE")]
    vehicle: Option<String>,
    /// Course JSON (cones, lane boundaries, reference path), as `vdyn simulate --course-out`
    /// writes it; wins over the run file's metadata. Default: the course in the metadata, if any.
    #[arg(long, value_name = "FILE.json")]
    course: Option<PathBuf>,
    /// Display rate the run is decimated to, frames per second (1 to 240; `50` or `50Hz`).
    #[arg(long, default_value = "50", allow_hyphen_values = true)]
    fps: String,
    /// Page title. Default: the run's file name.
    #[arg(long)]
    title: Option<String>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// The gravity constant.
    #[command(flatten)]
    pub gravity: crate::args::GravityArg,
}

/// What `vdyn animate` reports.
#[derive(Debug, Serialize)]
pub struct AnimateReport {
    /// The HTML file written.
    pub output: String,
    /// The vehicle drawn.
    pub vehicle: String,
    /// Where the vehicle came from: `--vehicle`, `run metadata`, `# vehicle: comment`, `default`,
    /// or `the run` (the simulation's own, `vdyn simulate --animate`).
    pub vehicle_from: &'static str,
    /// Where the course came from: `--course`, `run metadata`, `the run` or `none`.
    pub course_from: &'static str,
    /// Samples in the run.
    pub samples: usize,
    /// Samples embedded in the page (decimated to the display rate).
    pub frames: usize,
    /// Display rate [frames/s].
    pub fps: f64,
    /// Run duration [s].
    pub duration_s: f64,
    /// Size of the page [bytes].
    pub size_bytes: usize,
    /// Things the user should know (fallback columns, trailer not drawn).
    pub warnings: Vec<String>,
}

/// Reads a run file (or a plain CSV).
pub fn read_run(path: &Path) -> Result<Run> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read run `{}`", path.display()))?;
    Ok(Run::from_csv(&text, &path.display().to_string())?)
}

/// The run a simulation recorded, for the renderers.
pub fn run_of(rec: &vdyn::sim::Recorded, origin: &str) -> Result<Run> {
    Ok(Run::from_rows(origin, &rec.columns, &rec.units, &rec.rows)?)
}

/// The course a simulation drove, for the renderers (converted directly, no JSON in between;
/// never fails, a `Result` for its callers' `?`).
pub fn course_of(rec: &vdyn::sim::Recorded) -> Result<Option<Course>> {
    Ok(rec.course.as_ref().map(Course::from))
}

/// The run file of a simulated run: its rows with the metadata that reproduces it (the vehicle,
/// the integrator settings and the gravity it ran with).
pub fn run_file_text(
    rec: &vdyn::sim::Recorded,
    vehicle: &Vehicle,
    solver: &vdyn::sim::SolverSettings,
    gravity: f64,
) -> Result<String> {
    let meta = vdyn::sim::RunMetadata::of_run(rec, vehicle, solver, gravity);
    Ok(vdyn::sim::run_file::write_recorded(rec, &meta)?)
}

/// Reads a course JSON.
pub fn read_course(path: &Path) -> Result<Course> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("--course: cannot read `{}`", path.display()))?;
    Ok(Course::from_json(&text, &path.display().to_string())?)
}

/// The course to draw and where it came from: the option (which wins), else the run file's
/// metadata.
pub fn choose_course(option: Option<&Path>, run: &Run) -> Result<(Option<Course>, &'static str)> {
    if let Some(path) = option {
        return Ok((Some(read_course(path)?), "--course"));
    }
    Ok(match run.meta.as_ref().and_then(|m| m.course.as_ref()) {
        Some(c) => (Some(Course::from(c)), "run metadata"),
        None => (None, "none"),
    })
}

/// The vehicle to draw and where it came from: the option (which wins), else the run file's
/// metadata (the vehicle as it ran, every parameter), else a plain CSV's `# vehicle:` comment,
/// else a default by the run's columns.
fn choose_vehicle(
    spec: Option<&str>,
    run: &Run,
    has_hitch: bool,
    edge: &Edge,
) -> Result<(Vehicle, &'static str)> {
    if let Some(spec) = spec {
        return Ok((load_vehicle(spec, edge)?, "--vehicle"));
    }
    if let Some(meta) = &run.meta {
        return Ok((meta.vehicle.clone(), "run metadata"));
    }
    if let Some(name) = run.comments.get("vehicle") {
        let v = Vehicle::load(name, &edge.ctx)
            .map_err(anyhow::Error::from)
            .with_context(|| format!("the run's `# vehicle: {name}` comment"))?;
        return Ok((v, "# vehicle: comment"));
    }
    Ok((Vehicle::preset(if has_hitch { "semi-trailer-truck" } else { "bmw-320i" })?, "default"))
}

/// Renders and writes the player for a run, drawing `vehicle`; returns the report.
pub fn write_player(
    run: &Run,
    vehicle: &Vehicle,
    course: Option<&Course>,
    fps: f64,
    title: &str,
    output: &Path,
    gravity: f64,
) -> Result<AnimateReport> {
    let traj = Trajectory::from_run(run)?;
    let mut warnings = traj.notes.clone();
    match (&vehicle.trailer, &traj.hitch) {
        (None, Some(_)) => warnings.push(format!(
            "the run has a `hitch_angle` but vehicle `{}` has no trailer: the trailer is not drawn",
            vehicle.name
        )),
        (Some(_), None) => warnings.push(format!(
            "vehicle `{}` has a trailer but the run has no `hitch_angle` column: the trailer is not drawn",
            vehicle.name
        )),
        _ => {}
    }
    let shape = VehicleShape::from_vehicle(vehicle, traj.hitch.is_some());
    let options = PlayerOptions { title: title.to_string(), fps, gravity };
    let page = render_player(&traj, &shape, course, &options)?;
    crate::outfile::write_path("--output", output, &page)?;
    Ok(AnimateReport {
        output: output.display().to_string(),
        vehicle: vehicle.name.clone(),
        vehicle_from: "the run",
        course_from: if course.is_some() { "the run" } else { "none" },
        samples: traj.len(),
        frames: traj.decimation(fps).len(),
        fps,
        duration_s: traj.t[traj.len() - 1] - traj.t[0],
        size_bytes: page.len(),
        warnings,
    })
}

/// Renders the report as a table.
pub fn report_table(r: &AnimateReport) -> String {
    let mut t = Table::new(format!("vdyn animate: wrote {}", r.output));
    let from = |source: &str| format!(" (from {source})");
    t.text("vehicle", format!("{}{}", r.vehicle, from(r.vehicle_from)));
    if r.course_from != "none" {
        t.text("course", format!("drawn{}", from(r.course_from)));
    }
    t.num("duration", r.duration_s, "s")
        .num("samples in the run", r.samples as f64, "")
        .text("frames embedded", format!("{} at {} frames/s", r.frames, fmt_num(r.fps)))
        .num("page size", r.size_bytes as f64 / 1000.0, "kB");
    for w in &r.warnings {
        t.note(format!("warning: {w}"));
    }
    t.render()
}

/// Runs `vdyn animate`.
pub fn run(a: &AnimateArgs, edge: &Edge) -> Result<()> {
    let fps = edge.quantity("--fps", &a.fps, vdyn::Dimension::Frequency)?;
    if !(1.0..=240.0).contains(&fps) {
        bail!("--fps: `{}` is out of range, expected 1 to 240 frames per second", a.fps);
    }
    let run = read_run(&a.run)?;
    let (course, course_from) = choose_course(a.course.as_deref(), &run)?;
    let title = a.title.clone().unwrap_or_else(|| {
        format!(
            "vdyn: {}",
            a.run.file_name().map_or_else(|| a.run.display().to_string(), |f| f.to_string_lossy().into())
        )
    });
    let has_hitch = run.find("hitch angle", vdyn_viz::run::HITCH).is_ok();
    let (vehicle, vehicle_from) = choose_vehicle(a.vehicle.as_deref(), &run, has_hitch, edge)?;
    let mut report = write_player(&run, &vehicle, course.as_ref(), fps, &title, &a.output, edge.ctx.gravity)?;
    (report.vehicle_from, report.course_from) = (vehicle_from, course_from);
    if let Some(recorded) = run.meta.as_ref().map(|m| &m.vehicle)
        && vehicle_from == "--vehicle"
        && *recorded != vehicle
    {
        report.warnings.push(format!(
            "the run was recorded with vehicle `{}`; drawing `{}` as --vehicle says",
            recorded.name, vehicle.name
        ));
    }
    if a.json {
        return print_json(&report);
    }
    print(&report_table(&report))
}
