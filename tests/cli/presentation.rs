//! How numbers, units and messages read: no negative zero, times with the digits of the step,
//! yaw rates in deg/s in tables and rad/s in files, one spelling of warnings, and a run without
//! `-o` says so.

#![cfg(test)]

use crate::util::{json, repo, text, vdyn};
use std::process::Output;

/// A token `-0`, `-0.0`, `-0.000` that is a negative zero (not `-0.5` or `-0e…`).
fn has_negative_zero(s: &str) -> bool {
    let b = s.as_bytes();
    (0..b.len()).any(|i| {
        if b[i] != b'-' || b.get(i + 1) != Some(&b'0') || (i > 0 && b[i - 1].is_ascii_alphanumeric()) {
            return false;
        }
        let mut j = i + 2;
        if b.get(j) == Some(&b'.') {
            j += 1;
            while b.get(j) == Some(&b'0') {
                j += 1;
            }
        }
        !b.get(j).is_some_and(|c| c.is_ascii_digit() || *c == b'.' || *c == b'e')
    })
}

#[test]
fn the_negative_zero_detector_can_fail() {
    assert!(has_negative_zero("[\n  -0.0,\n  1]"));
    assert!(has_negative_zero("x = -0 m"));
    assert!(has_negative_zero("-0.000 deg"));
    assert!(!has_negative_zero("-0.5 -0.05 -1e-7 0-100 km/h -0e0x"));
}

#[test]
fn no_negative_zero_in_json_or_tables() {
    // R_z(180°) maps (0, 0, -1) to (-1·0, …): the rotation gives -0 for x and y; ω × r with
    // ω = (0, 0, -1) and r = 0 does too, and so does the st derivative of a straight run.
    let cases: [&[&str]; 3] = [
        &["transform", "--yaw", "180deg", "--vector", "0,0,-1", "--from", "body", "--to", "earth"],
        &[
            "relative-motion",
            "--omega",
            "0,0,-1",
            "--position",
            "0,0,0",
            "--velocity-rel",
            "0,0,0",
            "--origin-velocity",
            "0,0,0",
        ],
        &[
            "derivative",
            "--model",
            "st",
            "--vehicle",
            "bmw-320i",
            "--init",
            "0,0,0,20,0,0,0",
            "--input",
            "0,0",
        ],
    ];
    for args in cases {
        let table = text(args);
        assert!(!has_negative_zero(&table), "{args:?}: {table}");
        let mut with_json = args.to_vec();
        with_json.push("--json");
        let v = json(&with_json);
        let text = serde_json::to_string(&v).unwrap();
        assert!(!has_negative_zero(&text), "{args:?}: {text}");
    }
    // The oracle of the first case: the vector itself, (0, 0, -1) with its zeros unsigned.
    let v = json(&[
        "transform",
        "--yaw",
        "180deg",
        "--vector",
        "0,0,-1",
        "--from",
        "body",
        "--to",
        "earth",
        "--json",
    ]);
    let text = serde_json::to_string(&v).unwrap();
    assert!(text.contains("-1.0"), "{text}");
}

fn run_csv(step: &str) -> String {
    text(&[
        "simulate",
        "--model",
        "st",
        "--vehicle",
        "bmw-320i",
        "--init",
        "0,0,0,20,0,0,0",
        "--input",
        "0,0",
        "--duration",
        "1s",
        "--step",
        step,
        "-o",
        "-",
    ])
}

#[test]
fn times_in_the_run_file_have_the_digits_of_the_step() {
    for (step, h, decimals) in [("0.1s", 0.1, 1), ("10ms", 0.01, 2), ("2.5ms", 0.0025, 4)] {
        let csv = run_csv(step);
        let times: Vec<&str> = csv
            .lines()
            .filter(|l| !l.starts_with('#'))
            .skip(1)
            .map(|l| l.split(',').next().unwrap())
            .collect();
        let n = (1.0_f64 / h).round() as usize;
        assert_eq!(times.len(), n + 1, "{step}");
        for (i, t) in times.iter().enumerate() {
            // The oracle: the grid i·h written with the step's decimals, trailing zeros dropped.
            let want = format!("{:.decimals$}", i as f64 * h);
            let want =
                if want.contains('.') { want.trim_end_matches('0').trim_end_matches('.') } else { &want };
            assert_eq!(*t, want, "{step}: row {i}");
        }
        assert!(!has_negative_zero(&csv), "{step}");
    }
}

#[test]
fn the_performance_run_has_the_digits_of_its_step() {
    let dir = crate::util::scratch("presentation-perf");
    let csv = dir.join("run.csv");
    text(&["performance", "--vehicle", "mazda-mx5-nd", "--step", "1ms", "--run-out", csv.to_str().unwrap()]);
    let body = std::fs::read_to_string(&csv).unwrap();
    let mut on_grid = 0;
    for line in body.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let written = line.split(',').next().unwrap();
        let t: f64 = written.parse().unwrap();
        // The oracle: a time within 1e-9 s of the 1 ms grid is that grid point, with 3 decimals
        // at most (shift events off the grid keep their full digits).
        let k = (t * 1000.0).round();
        if (t - k / 1000.0).abs() < 1e-9 {
            on_grid += 1;
            let want = format!("{:.3}", k / 1000.0);
            assert_eq!(written, want.trim_end_matches('0').trim_end_matches('.'), "{line}");
        }
    }
    assert!(on_grid > 100, "{on_grid} rows on the grid");
}

fn run(args: &[&str]) -> Output {
    let out = vdyn().args(args).output().unwrap();
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    out
}

#[test]
fn yaw_rate_is_deg_per_s_in_tables_and_rad_per_s_in_files() {
    let scenario = repo().join("examples/scenarios/step-steer.toml");
    let scenario = scenario.to_str().unwrap();
    let summary = json(&["simulate", scenario, "--json"]);
    let radps = summary["peak_yaw_rate_radps"].as_f64().unwrap();
    assert!(radps > 0.1, "{summary}");
    let table = String::from_utf8(run(&["simulate", scenario]).stdout).unwrap();
    let line = table.lines().find(|l| l.contains("peak yaw rate")).unwrap();
    assert!(line.trim_end().ends_with("deg/s"), "{line}");
    let shown: f64 = line.split_whitespace().rev().nth(1).unwrap().parse().unwrap();
    assert!((shown - radps.to_degrees()).abs() < 1e-3 * shown, "{shown} deg/s vs {radps} rad/s");
    // The demo says the same, in the same unit.
    let dir = crate::util::scratch("presentation-demo");
    let demo = text(&["demo", "--out-dir", dir.to_str().unwrap()]);
    assert!(demo.lines().any(|l| l.contains("peak yaw rate") && l.trim_end().ends_with("deg/s")), "{demo}");
    // understeer's table: r in deg/s, equal to v/R at the held points within the 5 % the fit allows.
    let u = text(&[
        "understeer",
        "--vehicle",
        "bmw-320i",
        "--model",
        "st",
        "--radius",
        "40m",
        "--speeds",
        "8m/s..12m/s",
        "--points",
        "2",
    ]);
    let row = u.lines().find(|l| l.contains("r = ")).unwrap();
    assert!(row.contains("deg/s (v/R = ") && !row.contains("rad/s"), "{row}");
}

#[test]
fn warnings_are_spelt_one_way() {
    // Steer rate beyond the vehicle's ±0.4 rad/s: a warning in the table, and on stderr when the
    // run goes to stdout.
    let args = [
        "simulate",
        "--model",
        "st",
        "--vehicle",
        "bmw-320i",
        "--init",
        "0,0,0,20,0,0,0",
        "--input",
        "0.5,0",
        "--duration",
        "0.2s",
    ];
    let table = String::from_utf8(run(&args).stdout).unwrap();
    assert!(table.contains("warning: input steer_rate 0.5 rad/s"), "{table}");
    let mut to_stdout = args.to_vec();
    to_stdout.extend(["-o", "-"]);
    let err = String::from_utf8(run(&to_stdout).stderr).unwrap();
    assert!(err.contains("warning: input steer_rate 0.5 rad/s"), "{err}");
    for out in [table, err] {
        assert!(!out.contains("WARNING") && !out.contains("Warning:"), "{out}");
    }
}

#[test]
fn simulate_without_output_says_nothing_was_written() {
    let args = [
        "simulate",
        "--model",
        "st",
        "--vehicle",
        "bmw-320i",
        "--init",
        "0,0,0,20,0,0,0",
        "--input",
        "0,0",
        "--duration",
        "0.1s",
    ];
    let out = run(&args);
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("no run file written") && err.contains("-o FILE"), "{err}");
    let dir = crate::util::scratch("presentation-written");
    let file = dir.join("r.csv");
    let mut with_o = args.to_vec();
    with_o.extend(["-o", file.to_str().unwrap()]);
    let out = run(&with_o);
    assert!(String::from_utf8(out.stderr).unwrap().is_empty());
    assert!(String::from_utf8(out.stdout).unwrap().contains("run written to"));
    assert!(file.exists());
}

#[test]
fn one_value_is_one_value() {
    crate::util::fails_with(
        &[
            "simulate",
            "--model",
            "st",
            "--vehicle",
            "bmw-320i",
            "--init",
            "0,0,0,20,0,0,0",
            "--input",
            "0",
            "--duration",
            "1s",
        ],
        &["--input: `0` has 1 value, expected 2"],
    );
    crate::util::fails_with(
        &["kinematics", "--vehicle", "bmw-320i", "--velocity", "20", "--yaw-rate", "0.2"],
        &["--velocity: `20` has 1 component, expected 2"],
    );
    crate::util::fails_with(
        &["transform", "--yaw", "30deg", "--vector", "1,2", "--from", "body", "--to", "earth"],
        &["--vector: `1,2` has 2 components, expected 3"],
    );
}

#[test]
fn times_in_a_fault_message_read_as_written() {
    // mb on a 70 ms Euler step rolls over and blows up; 13 steps of 0.07 s add up to
    // 0.9100000000000001 in floating point. Every time in the message is a grid time i·0.07,
    // written as such.
    let out = vdyn()
        .args([
            "simulate",
            "--model",
            "mb",
            "--vehicle",
            "bmw-320i",
            "--init",
            "0,0,0,30,0,0,0",
            "--input",
            "0.4,0",
            "--duration",
            "20s",
            "--step",
            "70ms",
            "--integrator",
            "euler",
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8(out.stderr).unwrap();
    let times: Vec<&str> = err.split("t = ").skip(1).map(|s| s.split(' ').next().unwrap()).collect();
    assert!(times.len() >= 4, "{err}");
    for t in times {
        let v: f64 = t.parse().unwrap();
        // The lift-off time is located between steps (3 decimals); the others are on the grid.
        let on_grid = ((v / 0.07).round() * 0.07 - v).abs() < 1e-9;
        assert!(t.len() <= 5, "`{t}` in: {err}");
        assert!(on_grid || t.len() == 5, "`{t}` in: {err}");
    }
}

#[test]
fn models_show_lines_its_descriptions_up() {
    for model in ["st", "mb", "rigid6"] {
        let t = text(&["models", "show", model]);
        // Every state and input row: `  N name  [unit]  description`; the descriptions start
        // in one column.
        let starts: Vec<usize> = t
            .lines()
            .filter(|l| l.contains("] "))
            .filter(|l| l.trim_start().split(' ').next().is_some_and(|n| n.parse::<usize>().is_ok()))
            .map(|l| {
                // In characters: units such as kg·m/s are wider in bytes.
                let close = l.find("] ").unwrap();
                l[..=close].chars().count() + l[close + 1..].chars().take_while(|c| *c == ' ').count()
            })
            .collect();
        assert!(starts.len() >= 4, "{t}");
        assert!(starts.iter().all(|s| *s == starts[0]), "{model}: {starts:?}\n{t}");
    }
}

#[test]
fn the_sweep_summary_writes_numbers_as_the_run_file_does() {
    // Straight ahead with the heading a hair short of π: final y = v·t·sin(ψ0), some 1e-14 m,
    // written as 3.2e-14, not with fourteen zeros; the straight run's zero steer and slip as 0.
    let csv = text(&[
        "sweep",
        "--model",
        "st",
        "--vehicle",
        "bmw-320i",
        "--init",
        "0,0,0,20,3.14159265358979,0,0",
        "--input",
        "0,0",
        "--duration",
        "1s",
        "--vary",
        "init.v=10m/s..30m/s",
        "--runs",
        "2",
        "-o",
        "-",
    ]);
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for (line, v) in lines.zip([10.0, 30.0]) {
        let fields: Vec<&str> = line.split(',').collect();
        assert!(fields.iter().all(|f| f.len() < 24 && !has_negative_zero(f)), "{line}");
        let y: f64 = fields[col("final.y")].parse().unwrap();
        // The heading as typed, parsed as the CLI parses it (not π itself: its sine is the point).
        let heading: f64 = "3.14159265358979".parse().unwrap();
        let want = v * 1.0 * heading.sin();
        assert!((y - want).abs() < 1e-3 * want.abs(), "{y} vs {want}");
        assert!(fields[col("final.y")].contains('e'), "{line}");
    }
}

#[test]
fn sweep_and_merge_say_what_they_wrote() {
    let dir = crate::util::scratch("presentation-sweep");
    let base = [
        "sweep",
        "--model",
        "st",
        "--vehicle",
        "bmw-320i",
        "--init",
        "0,0,0,20,0,0,0",
        "--input",
        "0,0",
        "--duration",
        "0.1s",
        "--vary",
        "init.v=10m/s..30m/s",
        "--runs",
        "3",
    ];
    let mut shards = Vec::new();
    for (k, threads, word) in [(1, "1", "1 thread "), (2, "2", "2 threads ")] {
        let out = dir.join(format!("shard-{k}.csv"));
        let mut args = base.to_vec();
        let shard = format!("{k}/2");
        args.extend(["--shard", &shard, "--threads", threads, "-o", out.to_str().unwrap()]);
        let err = String::from_utf8(run(&args).stderr).unwrap();
        // Runs 0 and 2 in shard 1, run 1 in shard 2 (index mod 2).
        let runs = if k == 1 { "2 runs" } else { "1 run" };
        let want = format!("vdyn sweep: {runs} (shard {k}/2 of 3) on {word}written to {}", out.display());
        assert!(err.contains(&want), "{err}");
        shards.push(out);
    }
    let merged = dir.join("summary.csv");
    let err = String::from_utf8(
        run(&[
            "sweep",
            "merge",
            shards[0].to_str().unwrap(),
            shards[1].to_str().unwrap(),
            "-o",
            merged.to_str().unwrap(),
        ])
        .stderr,
    )
    .unwrap();
    let rows = std::fs::read_to_string(&merged).unwrap().lines().count() - 1;
    assert_eq!(rows, 3);
    assert!(
        err.contains(&format!("vdyn sweep merge: 3 runs from 2 files written to {}", merged.display())),
        "{err}"
    );
    // One shard, one run: singular.
    let one = dir.join("one.csv");
    let err = String::from_utf8(
        run(&["sweep", "merge", shards[1].to_str().unwrap(), "-o", one.to_str().unwrap()]).stderr,
    )
    .unwrap();
    assert!(
        err.contains(&format!("vdyn sweep merge: 1 run from 1 file written to {}", one.display())),
        "{err}"
    );
    assert!(err.contains("warning: 1 run below the largest index is missing (the first is run 0)"), "{err}");
}

#[test]
fn an_unknown_preset_is_named_with_its_option() {
    crate::util::fails_with(&["loads", "--vehicle", "bmw-3"], &["--vehicle: unknown vehicle preset `bmw-3`"]);
    crate::util::fails_with(
        &["tire", "--model", "pac2002", "--coefficients-of", "nope"],
        &["--coefficients-of: unknown vehicle preset `nope`"],
    );
    // A positional name is not an option.
    crate::util::fails_with(&["vehicles", "show", "nope"], &["error: unknown vehicle preset `nope`"]);
}
