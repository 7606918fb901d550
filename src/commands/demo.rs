//! `vdyn demo`: the `bmw-320i` through the ISO 3888-2 lane change at 60 km/h with the `st` model
//! and the path-following driver; writes the run and the course for the animation.

use crate::args::{Edge, VehicleArgs};
use crate::output::{Table, print};
use anyhow::{Context, Result, anyhow};
use clap::Args;
use std::path::PathBuf;
use vdyn::sim::Scenario;
use vdyn::sim::job::{prepare, run_kind};

/// The demo scenario, shipped as `examples/scenarios/iso3888-2-lane-change.toml`.
const SCENARIO: &str = include_str!("../../examples/scenarios/iso3888-2-lane-change.toml");

/// Arguments of `vdyn demo`.
#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Folder for the demo's outputs (created inside the working directory if missing).
    #[arg(long, default_value = "demo")]
    out_dir: PathBuf,
    /// Print the run's summary, the static axle loads and the files written as JSON instead of
    /// the report.
    #[arg(long)]
    json: bool,
    /// The gravity constant.
    #[command(flatten)]
    pub gravity: crate::args::GravityArg,
}

/// Runs `vdyn demo`.
pub fn run(a: &DemoArgs, edge: &Edge) -> Result<()> {
    let basics =
        VehicleArgs { vehicle: Some("bmw-320i".to_string()), ..VehicleArgs::default() }.resolve(&edge.ctx)?;
    let Some(v) = &basics.vehicle else { anyhow::bail!("the demo vehicle did not load") };
    let g = edge.ctx.gravity;
    let m = basics.require_mass()?;
    let l = basics.wheelbase();
    let w = m * g;
    // Static axle loads on level ground (lecture: W_fs = W c/L, W_rs = W b/L).
    let front = w * v.cg_to_rear_axle / l;
    let rear = w * v.cg_to_front_axle / l;

    let origin = "iso3888-2-lane-change.toml";
    let scenario = Scenario::from_toml(SCENARIO, origin, &edge.ctx)?;
    let p = prepare(&scenario, v, origin).map_err(|e| anyhow!("{e}"))?;
    let rec = run_kind(p.kind, v, &p.initial, &p.spec, g).map_err(|e| anyhow!("{e}"))?;
    let s = &rec.summary;

    let mut t = Table::new(format!("vdyn demo: {} ({})", v.name, v.description));
    t.heading("ISO 3888-2 double lane change, st model, pure-pursuit driver")
        .note("axes: x east along the course, y north (the lane change goes left), yaw counter-clockwise")
        .num("entry speed", 60.0, "km/h")
        .num("vehicle width W", v.body.width, "m")
        .num("simulated time", s.end_time_s, "s")
        .num("peak lateral acceleration", s.peak_lat_accel_mps2, "m/s^2")
        .num("peak lateral acceleration", s.peak_lat_accel_g, "g")
        .num("peak yaw rate", s.peak_yaw_rate_radps.to_degrees(), "deg/s")
        .num("final speed", s.final_speed_mps * 3.6, "km/h")
        .text("cones hit", format!("{} of {}", s.cones_hit, s.cones_total));
    if let (Some(mx), Some(rms)) = (s.max_path_error_m, s.rms_path_error_m) {
        t.num("max distance from the reference line", mx, "m").num(
            "RMS distance from the reference line",
            rms,
            "m",
        );
    }
    let warnings: Vec<String> = s.warnings.iter().map(ToString::to_string).collect();
    t.warnings(&warnings);
    t.heading("Static axle loads on level ground")
        .num("mass", m, "kg")
        .num("weight W = m g", w, "N")
        .num("wheelbase L", l, "m")
        .num("front axle load W_fs = W c/L", front, "N")
        .num("rear axle load W_rs = W b/L", rear, "N")
        .num("front share", 100.0 * front / w, "%");
    let report = t.render();
    std::fs::create_dir_all(&a.out_dir)
        .with_context(|| format!("cannot create `{}`", a.out_dir.display()))?;
    let csv = a.out_dir.join("lane-change.csv");
    crate::outfile::write_path("--out-dir", &csv, rec.to_csv())?;
    let course = a.out_dir.join("lane-change-course.json");
    if let Some(c) = &rec.course {
        crate::outfile::write_path("--out-dir", &course, crate::output::json_text(c)?)?;
    }
    // The animation and the plot, beside the CSV.
    let run = crate::commands::animate::run_of(&rec, &csv.display().to_string())?;
    let drawn_course = crate::commands::animate::course_of(&rec)?;
    let html = a.out_dir.join("lane-change.html");
    let title = "vdyn demo: bmw-320i, ISO 3888-2 lane change at 60 km/h (st model)";
    crate::commands::animate::write_player(&run, v, drawn_course.as_ref(), 50.0, title, &html, g)?;
    let svg = a.out_dir.join("lane-change.svg");
    let plot = vdyn_viz::PlotOptions { title: title.to_string(), ..vdyn_viz::PlotOptions::default() };
    crate::commands::plot::write_plot(&run, drawn_course.as_ref(), &plot, &svg)?;
    let path = a.out_dir.join("bmw-320i-report.txt");
    crate::outfile::write_path("--out-dir", &path, &report)?;
    if a.json {
        crate::finite::ensure_finite(s)?;
        let files = [&csv, &course, &path, &html, &svg].map(|p| p.display().to_string());
        return crate::output::print_json(&serde_json::json!({
            "vehicle": v.name,
            "summary": s,
            "static_loads": {
                "mass_kg": m,
                "weight_n": w,
                "wheelbase_m": l,
                "front_axle_n": front,
                "rear_axle_n": rear,
                "front_fraction": front / w,
            },
            "files": files,
            "warnings": s.warnings,
        }));
    }
    print(&report)?;
    print(&format!(
        "\nwrote {}\nwrote {}\nwrote {}\nwrote {}  (open it in a browser)\nwrote {}\n",
        csv.display(),
        course.display(),
        path.display(),
        html.display(),
        svg.display()
    ))
}
