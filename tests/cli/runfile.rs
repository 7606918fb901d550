//! The run file end to end: `vdyn simulate -o` writes it, `vdyn animate` and `vdyn plot` take the
//! vehicle and the course from its metadata, flags win, and the library reads back the very
//! numbers the simulation computed.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::util::{fails_with, json, text};
use crate::viz_support::{COURSE_JSON, scratch};
use serde_json::Value;
use std::path::{Path, PathBuf};

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The run data the player page embeds.
fn embedded_data(page: &Path) -> Value {
    let page = std::fs::read_to_string(page).unwrap();
    let open = r#"<script type="application/json" id="run-data">"#;
    let start = page.find(open).unwrap() + open.len();
    let end = start + page[start..].find("</script>").unwrap();
    serde_json::from_str(&page[start..end]).unwrap()
}

/// The truck with its trailer (`kst`) in a steady turn, 3 s, written by `vdyn simulate -o`.
fn truck_run(dir: &Path) -> PathBuf {
    let csv = dir.join("truck.csv");
    text(&[
        "simulate",
        "--model",
        "kst",
        "--vehicle",
        "semi-trailer-truck",
        "--state",
        "0,0,0.1,8,0,0",
        "--input",
        "0,0",
        "--duration",
        "3",
        "--step",
        "10ms",
        "-o",
        s(&csv),
    ]);
    csv
}

#[test]
fn simulate_writes_a_run_file_the_library_reads_back_bit_for_bit() {
    let dir = scratch("runfile-bits");
    let csv = dir.join("st.csv");
    let args = ["--model", "st", "--vehicle", "bmw-320i", "--init", "0,0,0,20,0,0,0", "--input", "0.05,0.5"];
    text(&[&["simulate"][..], &args, &["--duration", "1", "--step", "5ms", "-o", s(&csv)]].concat());
    let text = std::fs::read_to_string(&csv).unwrap();
    let file = vdyn::sim::run_file::read(&text, "st.csv").unwrap();
    let meta = file.metadata.as_ref().expect("simulate writes the metadata line");
    assert_eq!(file.version, Some(1));
    assert_eq!(
        (meta.model.as_str(), meta.integrator.as_str(), meta.arithmetic.as_str()),
        ("st", "rk4", "fast")
    );
    assert_eq!(meta.step_s, 0.005);
    assert_eq!(meta.vdyn_version, env!("CARGO_PKG_VERSION"));
    assert_eq!(meta.gravity_mps2, Some(9.81));
    assert_eq!(meta.vehicle, vdyn::Vehicle::preset("bmw-320i").unwrap(), "the full parameter set");
    assert!(meta.course.is_none(), "a flag-form run has no course");
    // The same run in-process: the file holds its numbers to the bit.
    let vehicle = vdyn::Vehicle::preset("bmw-320i").unwrap();
    let spec = vdyn::sim::RunSpec {
        solver: vdyn::sim::SolverSettings { step: 0.005, ..Default::default() },
        duration: 1.0,
        stop: Default::default(),
        control: vdyn::sim::Control::Raw(vec![0.05, 0.5]),
        footprint: None,
    };
    let initial = vdyn::sim::Initial::Core([0.0, 0.0, 0.0, 20.0, 0.0, 0.0, 0.0]);
    let rec = vdyn::sim::job::run_kind(vdyn::models::ModelKind::St, &vehicle, &initial, &spec, 9.81).unwrap();
    assert_eq!(file.columns, rec.columns);
    assert_eq!(file.rows.len(), rec.rows.len());
    for (a, b) in file.rows.iter().zip(&rec.rows) {
        // t carries the digits of the step (within 1e-9 of a step), every other value its bits.
        assert!((a[0] - b[0]).abs() <= 1e-9 * 0.005, "t {} vs {}", a[0], b[0]);
        assert!(a[1..].iter().zip(&b[1..]).all(|(x, y)| x.to_bits() == y.to_bits()), "{a:?} vs {b:?}");
    }
    let units: Vec<Option<String>> = rec.units.iter().map(|u| Some(u.to_string())).collect();
    assert_eq!(file.units, units);
}

#[test]
fn animate_draws_the_runs_own_vehicle_without_flags() {
    let dir = scratch("runfile-truck");
    let csv = truck_run(&dir);
    let html = dir.join("truck.html");
    let report = json(&["animate", s(&csv), "-o", s(&html), "--json"]);
    assert_eq!(report["vehicle"], "semi-trailer-truck");
    assert_eq!(report["vehicle_from"], "run metadata");
    assert_eq!(report["warnings"].as_array().unwrap().len(), 0, "{report}");
    let shape = &embedded_data(&html)["vehicle"];
    let truck = vdyn::Vehicle::preset("semi-trailer-truck").unwrap();
    assert_eq!(shape["length"].as_f64().unwrap(), truck.body.length);
    let trailer = truck.trailer.as_ref().unwrap();
    assert_eq!(shape["trailer"]["length"].as_f64().unwrap(), trailer.length, "the trailer is drawn");
    // --vehicle wins over the metadata, and the user is told the run had another vehicle.
    let report = json(&["animate", s(&csv), "-o", s(&html), "--vehicle", "vw-vanagon", "--json"]);
    assert_eq!(
        (report["vehicle"].as_str(), report["vehicle_from"].as_str()),
        (Some("vw-vanagon"), Some("--vehicle"))
    );
    let w: Vec<&str> = report["warnings"].as_array().unwrap().iter().map(|w| w.as_str().unwrap()).collect();
    assert!(w.iter().any(|w| w.contains("recorded with vehicle `semi-trailer-truck`")), "{w:?}");
    // The table says where the vehicle came from.
    let out = text(&["animate", s(&csv), "-o", s(&html)]);
    assert!(out.contains("semi-trailer-truck (from run metadata)"), "{out}");
}

#[test]
fn animate_draws_an_edited_vehicle_from_its_parameters_not_its_name() {
    // A car file that calls itself bmw-320i but is 6 m long: the metadata carries every parameter,
    // so the page draws 6 m, which no preset has.
    let dir = scratch("runfile-edited");
    let toml = vdyn::vehicle::find_preset("bmw-320i").unwrap().toml.replace("length = 4.508", "length = 6.0");
    assert!(toml.contains("length = 6.0"));
    let car = dir.join("long-car.toml");
    std::fs::write(&car, toml).unwrap();
    let csv = dir.join("long.csv");
    text(&[
        "simulate",
        "--model",
        "ks",
        "--vehicle",
        s(&car),
        "--init",
        "0,0,0.05,10,0,0,0",
        "--input",
        "0,0",
        "--duration",
        "2",
        "-o",
        s(&csv),
    ]);
    let html = dir.join("long.html");
    text(&["animate", s(&csv), "-o", s(&html)]);
    assert_eq!(embedded_data(&html)["vehicle"]["length"], 6.0);
}

#[test]
fn plot_and_animate_take_the_course_from_the_run_file() {
    let dir = scratch("runfile-course");
    let scenario =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/scenarios/iso3888-2-lane-change.toml");
    let csv = dir.join("lc.csv");
    let course_json = dir.join("course.json");
    text(&["simulate", s(&scenario), "-o", s(&csv), "--course-out", s(&course_json)]);
    let course: Value = serde_json::from_str(&std::fs::read_to_string(&course_json).unwrap()).unwrap();
    let cones = course["cones"].as_array().unwrap();
    let hit = cones.iter().filter(|c| c["hit"] == true).count();
    assert!(cones.len() > 20);
    // The page embeds the run's course, hit flags included, without --course.
    let html = dir.join("lc.html");
    let report = json(&["animate", s(&csv), "-o", s(&html), "--json"]);
    assert_eq!(report["course_from"], "run metadata");
    let data = embedded_data(&html);
    assert_eq!(data["course"]["cones"].as_array().unwrap().len(), cones.len());
    let drawn_hit = data["course"]["cones"].as_array().unwrap().iter().filter(|c| c["hit"] == true).count();
    assert_eq!(drawn_hit, hit);
    assert_eq!(
        data["course"]["reference_path"].as_array().unwrap().len(),
        course["reference"]["points"].as_array().unwrap().len()
    );
    // The plot draws one marker per cone, beside the start and end markers and their legend.
    let with = dir.join("with.svg");
    let report = json(&["plot", s(&csv), "-o", s(&with), "--columns", "path", "--json"]);
    assert_eq!(report["course_from"], "run metadata");
    let plain = dir.join("plain.csv");
    let text = std::fs::read_to_string(&csv).unwrap();
    std::fs::write(&plain, text.lines().filter(|l| !l.starts_with('#')).collect::<Vec<_>>().join("\n"))
        .unwrap();
    let without = dir.join("without.svg");
    let report = json(&["plot", s(&plain), "-o", s(&without), "--columns", "path", "--json"]);
    assert_eq!(report["course_from"], "none", "a plain CSV has no course");
    let circles = |p: &Path| std::fs::read_to_string(p).unwrap().matches("<circle").count();
    // (The legend has one marker for the cones, and one for hit cones when there are any.)
    assert_eq!(circles(&with), circles(&without) + cones.len() + 1 + usize::from(hit > 0));
    let svg = std::fs::read_to_string(&with).unwrap();
    assert!(svg.contains("(model st on bmw-320i)"), "the title names the run's model and vehicle");
    // --course wins over the metadata: the four cones of the hand-written course.
    let other = dir.join("other.json");
    std::fs::write(&other, COURSE_JSON).unwrap();
    let report = json(&["animate", s(&csv), "-o", s(&html), "--course", s(&other), "--json"]);
    assert_eq!(report["course_from"], "--course");
    assert_eq!(embedded_data(&html)["course"]["cones"].as_array().unwrap().len(), 4);
}

#[test]
fn a_run_file_of_another_version_or_with_bad_metadata_is_a_clear_error() {
    let dir = scratch("runfile-version");
    let csv = truck_run(&dir);
    let text = std::fs::read_to_string(&csv).unwrap();
    let html = dir.join("x.html");
    let newer = dir.join("newer.csv");
    std::fs::write(&newer, text.replacen("# vdyn run 1", "# vdyn run 2", 1)).unwrap();
    fails_with(&["animate", s(&newer), "-o", s(&html)], &["newer.csv:1", "version `2`", "reads version 1"]);
    fails_with(&["plot", s(&newer), "-o", s(&dir.join("x.svg"))], &["newer.csv:1", "version `2`"]);
    let typo = dir.join("typo.csv");
    std::fs::write(&typo, text.replacen("\"integrator\"", "\"integrater\"", 1)).unwrap();
    fails_with(&["animate", s(&typo), "-o", s(&html)], &["typo.csv:2:", "unknown field `integrater`"]);
    assert!(!html.exists(), "nothing is written on failure");
}

#[test]
fn simulate_to_stdout_writes_the_run_file_too() {
    let out = text(&[
        "simulate",
        "--model",
        "pm",
        "--vehicle",
        "ford-escort",
        "--state",
        "0,0,10,0",
        "--input",
        "0,0",
        "--duration",
        "0.01",
        "--step",
        "5ms",
        "-o",
        "-",
    ]);
    let mut lines = out.lines();
    assert_eq!(lines.next(), Some("# vdyn run 1"));
    assert!(lines.next().unwrap().starts_with("# meta: {\"vdyn_version\":"));
    assert!(lines.next().unwrap().starts_with("t,"));
    let file = vdyn::sim::run_file::read(&out, "stdout").unwrap();
    assert_eq!(file.rows.len(), 3);
    assert_eq!(file.metadata.unwrap().vehicle.name, "ford-escort");
}
