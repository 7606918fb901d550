//! End-to-end tests of `vdyn simulate` and `vdyn demo`: the flag form, every shipped scenario,
//! the summary and course files, and error paths.

#![cfg(test)]

use crate::util::{fails_with, json, repo, text, vdyn};
use serde_json::Value;
use std::path::{Path, PathBuf};

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("vdyn-cli-simulate-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

struct Csv {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Csv {
    /// A run file's CSV part (the `#` lines hold the format version and the metadata).
    fn parse(text: &str) -> Csv {
        let mut lines = text.lines().filter(|l| !l.starts_with('#'));
        let header = lines.next().unwrap().split(',').map(String::from).collect::<Vec<_>>();
        let rows =
            lines.map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect::<Vec<_>>()).collect();
        Csv { header, rows }
    }
    fn col(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name} in {:?}", self.header))
    }
    fn last(&self, name: &str) -> f64 {
        self.rows.last().unwrap()[self.col(name)]
    }
    fn column(&self, name: &str) -> Vec<f64> {
        let i = self.col(name);
        self.rows.iter().map(|r| r[i]).collect()
    }
}

#[test]
fn flag_form_runs_straight_at_constant_speed() {
    let text = text(&[
        "simulate",
        "--model",
        "ks",
        "--vehicle",
        "bmw-320i",
        "--init",
        "0,0,0,72km/h,0,0,0",
        "--input",
        "0,0",
        "--duration",
        "2s",
        "--step",
        "10ms",
        "-o",
        "-",
    ]);
    let csv = Csv::parse(&text);
    assert_eq!(csv.header[..6], ["t", "x", "y", "steer", "v", "yaw"]);
    for c in [
        "cg_x",
        "cg_y",
        "heading",
        "speed",
        "yaw_rate_out",
        "lat_accel",
        "long_accel",
        "steer_angle",
        "slip_angle_cg",
    ] {
        csv.col(c);
    }
    assert_eq!(csv.rows.len(), 201, "one row per step: 0, 0.01, …, 2 s");
    assert_eq!(csv.rows[0][0], 0.0);
    assert_eq!(csv.last("t"), 2.0);
    // 20 m/s for 2 s along x.
    assert!((csv.last("x") - 40.0).abs() < 1e-9);
    assert!(csv.last("y").abs() < 1e-12);
}

#[test]
fn flag_form_integrators_agree_on_a_steady_turn() {
    // st with a constant 2° steer from its steady state: all three integrators give the same end.
    let end = |integrator: &str, step: &str| {
        let text = text(&[
            "simulate",
            "--model",
            "st",
            "--vehicle",
            "bmw-320i",
            "--init",
            "0,0,2deg,15,0,0,0",
            "--input",
            "0,0",
            "--duration",
            "3",
            "--integrator",
            integrator,
            "--step",
            step,
            "--record-every",
            "1",
            "-o",
            "-",
        ]);
        let c = Csv::parse(&text);
        (c.last("x"), c.last("y"), c.rows.len())
    };
    let (x4, y4, n4) = end("rk4", "1ms");
    let (x5, y5, n5) = end("dopri5", "1ms");
    let (xe, ye, _) = end("euler", "0.1ms");
    assert_eq!(n4, 3001);
    assert_eq!(n5, 3001);
    assert!((x4 - x5).abs() < 1e-5 && (y4 - y5).abs() < 1e-5, "{x4},{y4} vs {x5},{y5}");
    assert!((x4 - xe).abs() < 0.05 && (y4 - ye).abs() < 0.05, "{x4},{y4} vs euler {xe},{ye}");
}

#[test]
fn every_shipped_scenario_runs() {
    let dir = repo().join("examples/scenarios");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        n += 1;
        let csv = tmp(&format!("{}.csv", path.file_stem().unwrap().to_string_lossy()));
        let sum = tmp(&format!("{}.json", path.file_stem().unwrap().to_string_lossy()));
        text(&[
            "simulate",
            path.to_str().unwrap(),
            "-o",
            csv.to_str().unwrap(),
            "--summary",
            sum.to_str().unwrap(),
        ]);
        let c = Csv::parse(&std::fs::read_to_string(&csv).unwrap());
        assert!(c.rows.len() > 10, "{path:?}");
        assert_eq!(c.rows[0][0], 0.0);
        let s: Value = serde_json::from_str(&std::fs::read_to_string(&sum).unwrap()).unwrap();
        assert!(s["peak_lat_accel_mps2"].is_number(), "{s}");
    }
    assert!(n >= 6, "at least six shipped scenarios, found {n}");
}

fn scenario(name: &str) -> String {
    repo().join("examples/scenarios").join(name).to_string_lossy().into_owned()
}

fn summary_of(name: &str, csv: &Path) -> Value {
    let text = text(&["simulate", &scenario(name), "-o", csv.to_str().unwrap(), "--summary", "-"]);
    serde_json::from_str(&text).unwrap()
}

#[test]
fn braking_stops_at_the_closed_form_time_and_distance() {
    // The brake stops the car at v₀/a and holds it there: the run goes on to its duration, the
    // speed reaches zero at the closed-form time (within the stick phase's 0.05 s) and the car
    // stands at the closed-form distance v₀²/(2a).
    let csv = tmp("braking.csv");
    let s = summary_of("straight-line-braking.toml", &csv);
    assert_eq!(s["stop_reason"], "duration");
    let v0: f64 = 100.0 / 3.6;
    let c = Csv::parse(&std::fs::read_to_string(&csv).unwrap());
    let (t, v) = (c.column("t"), c.column("speed"));
    let stop = v.iter().position(|s| s.abs() < 1e-3).expect("the car stops");
    assert!(t[stop] >= v0 / 8.0 - 2e-3 && t[stop] < v0 / 8.0 + 0.06, "stop time {}", t[stop]);
    assert!(v[stop..].iter().all(|s| s.abs() < 1e-3) && v.iter().all(|s| *s > -1e-3), "the car stays");
    assert!((c.last("x") - v0 * v0 / 16.0).abs() < 0.05, "stopping distance {}", c.last("x"));
}

#[test]
fn steady_state_circle_yaw_rate_is_v_over_r() {
    let csv = tmp("circle.csv");
    let s = summary_of("steady-state-circle.toml", &csv);
    let c = Csv::parse(&std::fs::read_to_string(&csv).unwrap());
    let v = c.last("speed");
    let r = c.last("yaw_rate_out");
    assert!((v - 40.0 / 3.6).abs() < 0.01, "speed {v}");
    // The CG runs at radius √(R² + l_r²) ≈ R when the rear axle follows R = 40 m.
    assert!((r - v / 40.0).abs() < 0.01 * v / 40.0, "yaw rate {r} vs {}", v / 40.0);
    assert!(s["max_path_error_m"].as_f64().unwrap() < 0.5, "{s}");
}

#[test]
fn demo_drives_through_the_lane_change_without_hitting_cones() {
    let dir = tmp("demo");
    let text = text(&["demo", "--out-dir", dir.to_str().unwrap()]);
    assert!(text.contains("cones hit"), "{text}");
    let csv = Csv::parse(&std::fs::read_to_string(dir.join("lane-change.csv")).unwrap());
    for c in ["t", "cg_x", "cg_y", "heading", "speed", "lat_accel", "steer_angle"] {
        csv.col(c);
    }
    let course: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("lane-change-course.json")).unwrap()).unwrap();
    let cones = course["cones"].as_array().unwrap();
    assert!(cones.len() > 20);
    let hit = cones.iter().filter(|c| c["hit"] == true).count();
    assert_eq!(hit, 0, "cones hit: {hit}\n{text}");
    // The car passes the whole course (61 m) at about 60 km/h.
    assert!(csv.last("cg_x") > 61.0);
    assert!((csv.last("speed") - 60.0 / 3.6).abs() < 1.0);
}

#[test]
fn course_out_writes_cones_boundaries_and_reference() {
    let course = tmp("course.json");
    let csv = tmp("lc.csv");
    text(&[
        "simulate",
        &scenario("iso3888-2-lane-change.toml"),
        "-o",
        csv.to_str().unwrap(),
        "--course-out",
        course.to_str().unwrap(),
    ]);
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&course).unwrap()).unwrap();
    assert_eq!(v["name"], "iso3888-2");
    assert!(v["cones"][0]["x"].is_number() && v["cones"][0]["hit"].is_boolean());
    assert_eq!(v["boundaries"].as_array().unwrap().len(), 6);
    assert!(v["reference"]["points"].as_array().unwrap().len() > 100);
}

#[test]
fn unknown_scenario_keys_are_errors_with_line_and_key() {
    let bad = tmp("bad.toml");
    std::fs::write(
        &bad,
        "vehicle = \"bmw-320i\"\nmodel = \"st\"\nduration = \"1 s\"\n[initial]\nspeeed = 3\n",
    )
    .unwrap();
    fails_with(
        &["simulate", bad.to_str().unwrap()],
        &["bad.toml:5:1:", "unknown key `speeed`, did you mean `speed`?"],
    );
    std::fs::write(&bad, "vehicle = \"bmw-320i\"\nmodel = \"bicycle\"\nduration = \"1 s\"\n").unwrap();
    fails_with(&["simulate", bad.to_str().unwrap()], &["model", "bicycle"]);
    std::fs::write(&bad, "vehicle = \"bmw-320i\"\nmodel = \"st\"\nduration = \"1 kg\"\n").unwrap();
    fails_with(&["simulate", bad.to_str().unwrap()], &["duration", "kg"]);
}

#[test]
fn bad_flags_are_one_line_errors() {
    let base =
        ["simulate", "--model", "st", "--vehicle", "bmw-320i", "--init", "0,0,0,10,0,0,0", "--duration", "1"];
    let with =
        |extra: &[&'static str]| -> Vec<&str> { base.iter().copied().chain(extra.iter().copied()).collect() };
    fails_with(&with(&["--integrator", "leapfrog"]), &["--integrator", "leapfrog"]);
    fails_with(&with(&["--input", "0,0,0"]), &["--input", "3 values", "expected 2"]);
    fails_with(&with(&["--input", "0,1kg"]), &["--input", "kg"]);
    fails_with(&["simulate", "--model", "st", "--vehicle", "bmw-320i", "--duration", "1"], &["--init"]);
    fails_with(
        &["simulate", "--model", "nope", "--vehicle", "bmw-320i", "--duration", "1"],
        &["--model", "nope"],
    );
    fails_with(&["simulate"], &["scenario"]);
    fails_with(&with(&["--input", "0,0", "--course-out", "/tmp/c.json"]), &["--course-out", "no course"]);
}

#[test]
fn wheel_lift_event_stops_where_a_normal_load_reaches_zero() {
    let text = std::fs::read_to_string(repo().join("examples/scenarios/sine-with-dwell.toml")).unwrap();
    let text = text.replace("model = \"std\"", "model = \"mb\"") + "\n[stop]\nwheel_lift = true\n";
    let path = tmp("lift.toml");
    std::fs::write(&path, text).unwrap();
    let csv = tmp("lift.csv");
    let s = json(&[
        "simulate",
        path.to_str().unwrap(),
        "--step",
        "0.5ms",
        "-o",
        csv.to_str().unwrap(),
        "--summary",
        "-",
    ]);
    assert_eq!(s["stop_reason"], "wheel_lift", "{s}");
    assert!(s["warnings"].as_array().unwrap().iter().any(|w| w.as_str().unwrap().contains("lifted")));
    let c = Csv::parse(&std::fs::read_to_string(&csv).unwrap());
    let last = c.rows.last().unwrap();
    let loads: Vec<f64> = ["fz_fl", "fz_fr", "fz_rl", "fz_rr"].iter().map(|n| last[c.col(n)]).collect();
    let min = loads.iter().copied().fold(f64::INFINITY, f64::min);
    // Located to 1e-9 s: the smallest load is zero to within a fraction of a newton.
    assert!(min.abs() < 1e-3, "{loads:?}");
    assert_eq!(c.last("t"), s["end_time_s"].as_f64().unwrap());
}

#[test]
fn scenario_vehicle_paths_are_relative_to_the_scenario_file() {
    let dir = tmp("relative");
    std::fs::create_dir_all(&dir).unwrap();
    let car = std::fs::read_to_string(repo().join("data/vehicles/bmw-320i.toml")).unwrap();
    // A renamed copy: the name in the report shows that the file, not the preset, was read.
    let car = car.replace("name = \"bmw-320i\"", "name = \"my-car\"");
    std::fs::write(dir.join("my-car.toml"), car).unwrap();
    let scen =
        "vehicle = \"my-car.toml\"\nmodel = \"ks\"\nduration = \"1 s\"\n[initial]\nspeed = \"36 km/h\"\n";
    std::fs::write(dir.join("run.toml"), scen).unwrap();
    let out = text(&["simulate", dir.join("run.toml").to_str().unwrap()]);
    assert!(out.contains("my-car"), "{out}");
    assert!(out.contains("distance travelled"), "{out}");
}

#[test]
fn mb_blow_up_after_wheel_lift_is_a_one_line_error_naming_time_and_state() {
    // CommonRoad's mb (bmw-320i) in the sine with dwell: a wheel lifts near 0.87 s, the body
    // rolls over (|roll| > 1 rad by 2.63 s) and the state overflows; CommonRoad's own Python,
    // integrated the same way, raises ZeroDivisionError a few ms earlier. vdyn must stop with
    // an error and keep the rows up to the fault, none of them NaN.
    let text = std::fs::read_to_string(repo().join("examples/scenarios/sine-with-dwell.toml")).unwrap();
    let path = tmp("blowup.toml");
    std::fs::write(&path, text.replace("model = \"std\"", "model = \"mb\"")).unwrap();
    let csv = tmp("blowup.csv");
    fails_with(
        &["simulate", path.to_str().unwrap(), "--step", "2ms", "-o", csv.to_str().unwrap()],
        &[
            "model `mb`",
            "non-finite at t = 2.",
            "first non-finite state `",
            "after a wheel lifted off at t = 0.8",
        ],
    );
    let file = std::fs::read_to_string(&csv).unwrap();
    let kept: String = file.lines().filter(|l| !l.starts_with('#')).collect();
    assert!(file.lines().count() > 100, "the rows before the fault are kept");
    assert!(!kept.to_lowercase().contains("nan") && !kept.contains("inf"), "no NaN rows");
}

#[test]
fn clipped_constant_inputs_and_mb_reversing_are_warned_about() {
    let st = ["simulate", "--model", "st", "--vehicle", "bmw-320i", "--init", "0,0,0,20,0,0,0"];
    let v = json(&[&st[..], &["--input", "2,30", "--duration", "0.2", "--summary", "-"]].concat());
    let w: Vec<&str> = v["warnings"].as_array().unwrap().iter().map(|w| w.as_str().unwrap()).collect();
    // bmw-320i: steering rate limit ±0.4 rad/s, a_max 11.5 m/s² (CommonRoad vehicle 2).
    assert!(w.iter().any(|w| w.contains("steer_rate 2 rad/s") && w.contains("-0.4..0.4")), "{w:?}");
    assert!(w.iter().any(|w| w.contains("accel 30") && w.contains("11.5")), "{w:?}");
    let v = json(&[&st[..], &["--input", "0.1,1", "--duration", "0.2", "--summary", "-"]].concat());
    assert!(v["warnings"].as_array().unwrap().iter().all(|w| !w.as_str().unwrap().contains("clips")));
    // CommonRoad's mb is undefined in reverse, and the run says so; the physical default
    // defines it and says nothing.
    let reversing = |mode: &str| {
        let v = json(&[
            "simulate",
            "--model",
            "mb",
            "--vehicle",
            "bmw-320i",
            "--init",
            "0,0,0,-3,0,0,0",
            "--input",
            "0,0",
            "--duration",
            "0.2",
            "--low-speed",
            mode,
            "--summary",
            "-",
        ]);
        v["warnings"].as_array().unwrap().iter().any(|w| w.as_str().unwrap().contains("reverses"))
    };
    assert!(reversing("commonroad"));
    assert!(!reversing("physical"));
}

#[test]
fn rigid6_records_its_zyx_euler_angles() {
    // A constant yaw torque T_z on the body at rest: yaw ψ(t) = T_z t² / (2 I_zz) exactly (the
    // spin axis stays the body z axis; gravity moves the body but does not turn it).
    let out = vdyn()
        .args(["simulate", "--model", "rigid6", "--vehicle", "bmw-320i", "--init", "0,0,0,0,0,0,0"])
        .args(["--input", "0,0,0,0,0,500", "--duration", "2", "-o", "-"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap_or_else(|| panic!("no {n}"));
    let (iy, ip, ir) = (col("euler_yaw"), col("euler_pitch"), col("euler_roll"));
    let last: Vec<f64> = text.lines().last().unwrap().split(',').map(|v| v.parse().unwrap()).collect();
    let izz = 1791.5995300122856; // bmw-320i yaw_inertia (CommonRoad I_z)
    let want = 500.0 * 2.0 * 2.0 / (2.0 * izz);
    assert!((last[iy] - want).abs() < 1e-9 * want, "yaw {} vs {want}", last[iy]);
    assert!(last[ip].abs() < 1e-12 && last[ir].abs() < 1e-12);
}

#[test]
fn arithmetic_flag_and_key_choose_the_models_rounding() {
    // The library's parity run is CommonRoad's arithmetic (crates/vdyn/tests/reference/commonroad_parity.rs);
    // the CLI must write exactly its rows with --arithmetic parity, and the fast default must
    // differ from them in rounding only.
    use vdyn::models::{Arithmetic, ModelKind};
    use vdyn::sim::job::run_kind;
    use vdyn::sim::{Control, Initial, RunSpec, SolverSettings, StopEvents};
    let flags = |arithmetic: Option<&str>| {
        let csv = tmp(&format!("arith-{}.csv", arithmetic.unwrap_or("default")));
        let mut args =
            vec!["simulate", "--model", "mb", "--vehicle", "bmw-320i", "--init", "0,0,0.02,15,0,0,0"];
        args.extend(["--input", "0.05,0.5", "--duration", "0.5", "--record-every", "100", "-o"]);
        args.push(csv.to_str().unwrap());
        if let Some(a) = arithmetic {
            args.extend(["--arithmetic", a]);
        }
        args.extend(["--summary", "-"]);
        let summary = json(&args);
        (
            summary["arithmetic"].as_str().unwrap().to_string(),
            Csv::parse(&std::fs::read_to_string(&csv).unwrap()),
        )
    };
    let library = |arithmetic: Arithmetic| {
        let spec = RunSpec {
            solver: SolverSettings { record_every: 100, arithmetic, ..SolverSettings::default() },
            duration: 0.5,
            stop: StopEvents::default(),
            control: Control::Raw(vec![0.05, 0.5]),
            footprint: None,
        };
        let vehicle = vdyn::Vehicle::preset("bmw-320i").unwrap();
        let initial = Initial::Core([0.0, 0.0, 0.02, 15.0, 0.0, 0.0, 0.0]);
        run_kind(ModelKind::Mb, &vehicle, &initial, &spec, 9.81).unwrap().rows
    };
    let (name, parity) = flags(Some("parity"));
    assert_eq!(name, "parity");
    assert_eq!(parity.rows, library(Arithmetic::Parity));
    let (name, fast) = flags(None);
    assert_eq!(name, "fast");
    assert_eq!(fast.rows, library(Arithmetic::Fast));
    assert_ne!(fast.rows, parity.rows);

    // A scenario file's key, and the flag over it.
    let file = tmp("arith.toml");
    std::fs::write(
        &file,
        "vehicle = \"bmw-320i\"\nmodel = \"st\"\nduration = \"0.1 s\"\ninputs = [0.0, 0.0]\n\
         [initial]\nv = \"15 m/s\"\n[integrator]\narithmetic = \"parity\"\n",
    )
    .unwrap();
    let out = tmp("arith-file.csv");
    let run = |extra: &[&str]| -> Value {
        let mut args =
            vec!["simulate", file.to_str().unwrap(), "-o", out.to_str().unwrap(), "--summary", "-"];
        args.extend(extra);
        json(&args)
    };
    assert_eq!(run(&[])["arithmetic"], "parity");
    assert_eq!(run(&["--arithmetic", "fast"])["arithmetic"], "fast");
    // Models with one arithmetic say so.
    let ks = json(&[
        "simulate",
        "--model",
        "ks",
        "--vehicle",
        "bmw-320i",
        "--init",
        "0,0,0,10,0,0,0",
        "--duration",
        "0.1",
        "-o",
        out.to_str().unwrap(),
        "--summary",
        "-",
    ]);
    assert_eq!(ks["arithmetic"], "parity");
    fails_with(
        &["simulate", file.to_str().unwrap(), "-o", out.to_str().unwrap(), "--arithmetic", "exact"],
        &["--arithmetic", "`exact`", "fast, parity"],
    );
}

/// `--json` on `simulate`, `demo` and `vehicles show` (the README promises JSON from every
/// subcommand): the summary is the one `--summary -` writes; `--json` with `-o -` is an error
/// (both want stdout); the demo's static loads are W c/L and W b/L of the vehicle it prints.
#[test]
fn simulate_demo_and_vehicles_show_print_json() {
    let run = [
        "simulate",
        "--model",
        "st",
        "--vehicle",
        "bmw-320i",
        "--init",
        "0,0,0.3,30,0,0,0",
        "--duration",
        "2s",
    ];
    let with_json = json(&[&run[..], &["--json"]].concat());
    let with_summary = json(&[&run[..], &["--summary", "-"]].concat());
    assert_eq!(with_json, with_summary);
    // Zero acceleration input: the speed stays 30 m/s (st: v̇ = u₂).
    assert_eq!(with_json["final_speed_mps"], 30.0);
    // st's linear tyres have no friction limit: the 10 g warning says so and points to std, stn, mb.
    let warnings = with_json["warnings"].to_string();
    assert!(warnings.contains("`st` has no tyre friction limit; std, stn and mb saturate"), "{warnings}");
    fails_with(&[&run[..], &["--json", "-o", "-"]].concat(), &["--json", "-o -", "standard output"]);

    let vehicle = json(&["vehicles", "show", "bmw-320i", "--json"]);
    // CommonRoad vehicle 2's parameters, typed from its parameter set: l_f = 1.1561957064 m,
    // l_r = 1.4227170936 m.
    assert_eq!(vehicle["vehicle"]["cg_to_front_axle"], 1.1561957064);
    assert_eq!(vehicle["vehicle"]["cg_to_rear_axle"], 1.4227170936);
    let mass = vehicle["vehicle"]["mass"].as_f64().unwrap();

    let dir = tmp("demo-json");
    let demo = json(&["demo", "--json", "--out-dir", dir.to_str().unwrap()]);
    let loads = &demo["static_loads"];
    let (lf, lr) = (1.1561957064, 1.4227170936);
    let w = mass * 9.81;
    let close = |key: &str, want: f64| {
        let got = loads[key].as_f64().unwrap();
        assert!((got - want).abs() <= 1e-9 * want, "{key}: {got} vs {want}");
    };
    close("front_axle_n", w * lr / (lf + lr));
    close("rear_axle_n", w * lf / (lf + lr));
    assert!(demo["summary"]["cones_total"].as_u64().unwrap() > 0);
    for f in demo["files"].as_array().unwrap() {
        assert!(Path::new(f.as_str().unwrap()).is_file(), "{f}");
    }
}

/// A fixed step beyond the stability limit blows the run up (issue: st, Euler, 0.5 s at 60 km/h
/// reached a slip angle of 2e5 rad and exited 0): it fails, naming --step and the largest stable
/// step. Oracle: the linear single track's two lateral modes at 60 km/h, from the bicycle-model
/// matrix with CommonRoad vehicle 2's parameters (cornering stiffness C = μ C_S F_z per axle),
/// and Euler's bound h ≤ 2 |Re λ|/|λ|² for the faster one.
#[test]
fn an_unstable_fixed_step_fails_with_the_step_to_try() {
    let (m, lf, lr, iz, g, v) =
        (1093.2952334674046_f64, 1.1561957064, 1.4227170936, 1791.5995300122856, 9.81, 60.0 / 3.6);
    let (mu, cs) = (1.0489_f64, 21.92 / 1.0489);
    let l = lf + lr;
    let (cf, cr) = (mu * cs * m * g * lr / l, mu * cs * m * g * lf / l);
    let a11 = -(cf + cr) / (m * v);
    let a12 = -1.0 + (cr * lr - cf * lf) / (m * v * v);
    let a21 = (cr * lr - cf * lf) / iz;
    let a22 = -(cf * lf * lf + cr * lr * lr) / (iz * v);
    let (tr, det) = (a11 + a22, a11 * a22 - a12 * a21);
    let disc = tr * tr / 4.0 - det;
    assert!(disc >= 0.0, "two real modes at this speed");
    let fast = tr / 2.0 - disc.sqrt();
    let h_max = 2.0 / fast.abs();

    let args = ["simulate", "--model", "st", "--vehicle", "bmw-320i", "--init", "0,0,0,60km/h,0,0,0"];
    let run = [&args[..], &["--input", "0.02,0", "--duration", "5s", "--integrator", "euler"]].concat();
    let out = vdyn().args(&run).args(["--step", "0.5s"]).output().unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.starts_with("error: --step: the euler step of 0.5 s is numerically unstable"), "{err}");
    let at_most: f64 =
        err.split("at most ").nth(1).and_then(|t| t.split(' ').next()).unwrap().parse().unwrap();
    assert!((at_most - h_max).abs() < 1e-3 * h_max, "{at_most} vs the bicycle model's {h_max}");
    // Just inside the bound the same run is fine.
    let ok = vdyn().args(&run).args(["--step", &format!("{}", 0.9 * h_max), "--json"]).output().unwrap();
    assert!(ok.status.success(), "{}", String::from_utf8_lossy(&ok.stderr));
    // A step longer than the run is an error too.
    fails_with(&[&run[..], &["--step", "6s"]].concat(), &["step", "no longer than the run's duration"]);
}

/// An initial state beyond the vehicle's limits is run, and said (issue: 1000 km/h against
/// the bmw-320i's v_max = 50.8 m/s was accepted silently); a state within them is not flagged.
/// The limits are CommonRoad vehicle 2's: v in −13.9..50.8 m/s, δ in −1.066..1.066 rad.
#[test]
fn an_initial_state_beyond_the_vehicles_limits_is_reported() {
    let run = |init: &str| {
        json(&[
            "simulate",
            "--model",
            "st",
            "--vehicle",
            "bmw-320i",
            "--init",
            init,
            "--duration",
            "0.1s",
            "--json",
        ])
    };
    let fast = run("0,0,0,1000km/h,0,0,0")["warnings"].to_string();
    assert!(
        fast.contains("initial speed 277.7778 m/s is outside the vehicle's range -13.9000..50.8000 m/s"),
        "{fast}"
    );
    let locked = run("0,0,1.2,10,0,0,0")["warnings"].to_string();
    assert!(
        locked
            .contains("initial steering angle 1.2000 rad is outside the vehicle's range -1.0660..1.0660 rad"),
        "{locked}"
    );
    let fine = run("0,0,0.1,10,0,0,0")["warnings"].to_string();
    assert!(!fine.contains("initial"), "{fine}");
}

#[test]
fn scenario_mistakes_name_their_file_line_and_column() {
    let dir = crate::util::scratch("simulate-positions");
    let base = "vehicle = \"bmw-320i\"\nmodel = \"st\"\nduration = \"1 s\"\n";
    // (the file's text, the text the error points at, what the message says)
    let cases = [
        (
            format!("{base}inputs = [0]\n"),
            "[0]",
            "`inputs`: model `st`: expects 2 inputs (steer_rate, accel), got 1",
        ),
        (base.replace("\"st\"", "\"stt\"") + "inputs = [0, 0]\n", "\"stt\"", "`model`: unknown model `stt`"),
        (
            format!("{base}[steering]\nmaneuver = \"stepp\"\n"),
            "\"stepp\"",
            "`steering.maneuver`: `stepp` is not one of",
        ),
        (format!("{base}inputs = [0, 0]\n[initial]\nv = \"3 kg\"\n"), "\"3 kg\"", "`initial.v`: `3 kg`"),
        (
            base.replace("\"bmw-320i\"", "\"bmw-32i\"") + "inputs = [0, 0]\n",
            "\"bmw-32i\"",
            "`vehicle`: unknown vehicle preset",
        ),
        (format!("{base}inputz = [0, 0]\n"), "inputz", "unknown key `inputz`, did you mean `inputs`?"),
    ];
    for (i, (text, at, says)) in cases.iter().enumerate() {
        let file = dir.join(format!("case-{i}.toml"));
        std::fs::write(&file, text).unwrap();
        // The oracle of the position: where the offending text is, found by searching the file.
        let (n, line) = text.lines().enumerate().find(|(_, l)| l.contains(at)).unwrap();
        let position = format!("{}:{}:{}:", file.display(), n + 1, line.find(at).unwrap() + 1);
        fails_with(&["simulate".as_ref(), file.as_os_str()], &[&position, says]);
    }
}
