//! End-to-end tests of `vdyn sweep`: grids, Monte Carlo determinism across thread counts, shards
//! that merge into the unsharded output, closed-form final states, and the error paths.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "tests fail loudly on broken fixtures")]

use crate::util::{fails_with, json, repo, scratch, text, vdyn};

/// `vdyn sweep args…` must fail with a one-line message naming every needle.
fn fails(args: &[&str], needles: &[&str]) {
    fails_with(&[&["sweep"], args].concat(), needles);
}

/// `vdyn sweep args…`, which must succeed: its standard output.
fn sweep(args: &[&str]) -> String {
    text(&[&["sweep"], args].concat())
}

/// Straight-line kinematic single-track runs: no steering, constant speed.
const KS: [&str; 10] = [
    "--model",
    "ks",
    "--vehicle",
    "bmw-320i",
    "--init",
    "0,0,0,20,0,0,0",
    "--input",
    "0,0",
    "--duration",
    "2",
];

fn column(csv: &str, name: &str) -> Vec<String> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let j =
        header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no column {name} in {header:?}"));
    lines.map(|l| l.split(',').nth(j).unwrap().to_string()).collect()
}

#[test]
fn grid_covers_the_bounds_and_final_states_follow_the_closed_form() {
    let mut args = KS.to_vec();
    args.extend(["--vary", "init.v=10m/s..30m/s", "--vary", "init.yaw=0deg..90deg", "--runs", "3"]);
    let csv = sweep(&args);
    assert_eq!(csv.lines().count(), 1 + 9);
    let v: Vec<f64> = column(&csv, "init.v").iter().map(|s| s.parse().unwrap()).collect();
    assert_eq!(v, [10.0, 10.0, 10.0, 20.0, 20.0, 20.0, 30.0, 30.0, 30.0]);
    let yaw: Vec<f64> = column(&csv, "init.yaw").iter().map(|s| s.parse().unwrap()).collect();
    let x: Vec<f64> = column(&csv, "final.x").iter().map(|s| s.parse().unwrap()).collect();
    let y: Vec<f64> = column(&csv, "final.y").iter().map(|s| s.parse().unwrap()).collect();
    for i in 0..9 {
        // Straight line at constant speed: (x, y) = v T (cos ψ, sin ψ).
        assert!(
            (x[i] - v[i] * 2.0 * yaw[i].cos()).abs() < 1e-9,
            "run {i}: {} vs {}",
            x[i],
            v[i] * 2.0 * yaw[i].cos()
        );
        assert!((y[i] - v[i] * 2.0 * yaw[i].sin()).abs() < 1e-9);
    }
    assert!(column(&csv, "status").iter().all(|s| s == "ok"));
}

#[test]
fn vehicle_parameters_and_inputs_vary_by_name() {
    // A constant acceleration a for T = 2 s: final speed v0 + a T (below the power limit).
    let mut args = KS.to_vec();
    args.extend(["--vary", "input.accel=0..2m/s^2", "--vary", "vehicle.mass=1t..2t", "--runs", "2"]);
    let csv = sweep(&args);
    let a: Vec<f64> = column(&csv, "input.accel").iter().map(|s| s.parse().unwrap()).collect();
    let v: Vec<f64> = column(&csv, "final.v").iter().map(|s| s.parse().unwrap()).collect();
    let m: Vec<f64> = column(&csv, "vehicle.mass").iter().map(|s| s.parse().unwrap()).collect();
    assert_eq!(m, [1000.0, 2000.0, 1000.0, 2000.0]);
    for i in 0..4 {
        assert!((v[i] - (20.0 + 2.0 * a[i])).abs() < 1e-9);
    }
}

#[test]
fn monte_carlo_is_byte_identical_across_thread_counts_and_shards_merge_exactly() {
    let mut args =
        vec!["--model", "st", "--vehicle", "bmw-320i", "--init", "0,0,0,20,0,0,0", "--input", "0.05,0"];
    args.extend(["--duration", "1", "--vary", "init.v=15..25", "--vary", "vehicle.mass=1000..1300"]);
    args.extend(["--sample", "normal", "--seed", "7", "--runs", "12"]);
    let mut one = args.clone();
    one.extend(["--threads", "1"]);
    let mut two = args.clone();
    two.extend(["--threads", "2"]);
    let a = sweep(&one);
    let b = sweep(&two);
    assert_eq!(a, b);
    assert_eq!(a.lines().count(), 13);
    let dir = scratch("sweep-shards");
    let mut files = Vec::new();
    for k in 1..=3 {
        let f = dir.join(format!("shard-{k}.csv"));
        let shard = format!("{k}/3");
        let mut s = args.clone();
        s.extend(["--shard", &shard, "-o", f.to_str().unwrap()]);
        sweep(&s);
        files.push(f);
    }
    let mut m = vec!["merge"];
    // Give them out of order: merge sorts by run index.
    m.extend([files[2].to_str().unwrap(), files[0].to_str().unwrap(), files[1].to_str().unwrap()]);
    m.extend(["--expect", "12"]);
    assert_eq!(sweep(&m), a);
    // The same shard twice is refused, and an incomplete set fails --expect.
    fails(&["merge", files[0].to_str().unwrap(), files[0].to_str().unwrap()], &["more than one shard"]);
    fails(&["merge", files[0].to_str().unwrap(), "--expect", "12"], &["--expect 12"]);
    // Without --expect, a missing middle shard is a warning on stderr (runs 1, 4, 7, 10 absent).
    let partial = vdyn()
        .args(["sweep", "merge", files[0].to_str().unwrap(), files[2].to_str().unwrap()])
        .output()
        .unwrap();
    assert!(partial.status.success());
    let warn = String::from_utf8_lossy(&partial.stderr);
    assert!(warn.contains("4 runs below the largest index are missing") && warn.contains("run 1"), "{warn}");
    // A different seed gives different samples.
    let mut other = args.clone();
    let seed_at = other.iter().position(|s| *s == "7").unwrap();
    other[seed_at] = "8";
    assert_ne!(sweep(&other), a);
}

#[test]
fn keep_runs_writes_each_run_and_sweep_files_work() {
    let dir = scratch("sweep-keep");
    let runs = dir.join("runs");
    let mut args = KS.to_vec();
    args.extend(["--vary", "init.v=10..20", "--runs", "2", "--keep-runs", runs.to_str().unwrap()]);
    sweep(&args);
    let first = std::fs::read_to_string(runs.join("run-000000.csv")).unwrap();
    assert!(first.starts_with("t,"));
    assert!(runs.join("run-000001.csv").exists());

    // Without --keep-runs the runs keep no table, only their last row: the summary is the same
    // byte for byte, and its final state is the last row of each kept run.
    let mut args = vec!["--model", "st", "--vehicle", "bmw-320i", "--init", "0,0,0,20,0,0,0"];
    args.extend(["--input", "0.05,0.5", "--duration", "1.5", "--vary", "init.v=10..20", "--runs", "3"]);
    let summary = sweep(&args);
    args.extend(["--keep-runs", runs.to_str().unwrap()]);
    assert_eq!(sweep(&args), summary);
    for (i, x) in column(&summary, "final.x").iter().enumerate() {
        let run = std::fs::read_to_string(runs.join(format!("run-{i:06}.csv"))).unwrap();
        assert_eq!(&column(&run, "x").last().unwrap().parse::<f64>().unwrap(), &x.parse::<f64>().unwrap());
    }

    let scenario = dir.join("straight.toml");
    let repo = env!("CARGO_MANIFEST_DIR");
    std::fs::copy(format!("{repo}/examples/scenarios/straight-line-braking.toml"), &scenario).unwrap();
    let file = dir.join("sweep.toml");
    std::fs::write(
        &file,
        "scenario = \"straight.toml\"\nruns = 3\n\n[[vary]]\nname = \"vehicle.mass\"\nlo = \"1000 kg\"\nhi = \"1400 kg\"\n",
    )
    .unwrap();
    let csv = sweep(&[file.to_str().unwrap()]);
    assert_eq!(column(&csv, "vehicle.mass"), ["1000", "1200", "1400"]);
    std::fs::write(&file, "scenario = \"straight.toml\"\nrunz = 3\nvary = []\n").unwrap();
    fails(&[file.to_str().unwrap()], &["sweep.toml:2:1", "did you mean `runs`"]);
}

#[test]
fn errors_name_the_culprit() {
    let mut a = KS.to_vec();
    a.extend(["--vary", "init.vv=1..2"]);
    fails(&a, &["init.vv", "did you mean `v`"]);
    let mut a = KS.to_vec();
    a.extend(["--vary", "vehicle.mass=1N..2N"]);
    fails(&a, &["vehicle.mass", "expected a mass"]);
    let mut a = KS.to_vec();
    a.extend(["--vary", "init.v"]);
    fails(&a, &["NAME=LO..HI"]);
    let mut a = KS.to_vec();
    a.extend(["--vary", "init.v=1..2", "--shard", "4/3"]);
    fails(&a, &["--shard", "K/N"]);
    let mut a = KS.to_vec();
    a.extend(["--vary", "init.v=1..2", "--runs", "0"]);
    fails(&a, &["--runs"]);
    fails(&KS, &["nothing to vary"]);
    let mut a = KS.to_vec();
    a.extend(["--vary", "init.v=1..2", "--threads", "0"]);
    fails(&a, &["--threads"]);
}

#[test]
fn every_shipped_sweep_file_runs() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/sweeps");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let csv = sweep(&[path.to_str().unwrap()]);
            assert!(csv.lines().count() > 1, "{}", path.display());
            assert!(column(&csv, "status").iter().all(|s| s == "ok"), "{}: {csv}", path.display());
            n += 1;
        }
    }
    assert!(n >= 1);
}

#[test]
fn plain_number_parameters_vary_and_flags_override_the_sweep_file() {
    // Tire coefficients are plain numbers in the vehicle file (no unit).
    let mut args = KS.to_vec();
    args.extend(["--vary", "vehicle.tire.p_dy1=0.8..1.1", "--runs", "2"]);
    assert_eq!(column(&sweep(&args), "vehicle.tire.p_dy1"), ["0.8", "1.1"]);
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples/sweeps/step-steer-speed-and-mass.toml");
    let csv = sweep(&[file.to_str().unwrap(), "--runs", "2"]);
    assert_eq!(csv.lines().count(), 1 + 4, "--runs 2 overrides the file's runs = 5");
}

/// A sweep in which some runs fail finishes, writes every row, counts the failures on stderr and
/// exits 3 (the issue: it exited 0 saying "runs written"). Normal draws of vehicle.mass with mean
/// 1010 kg and standard deviation 500 kg (LO..HI = 10..2010 kg) give a few impossible masses
/// (≤ 0 kg, about 2 % of 200 runs): exactly those runs fail, the others run.
#[test]
fn some_failed_runs_are_counted_and_exit_with_status_3() {
    let dir = scratch("sweep-failed");
    let out_csv = dir.join("summary.csv");
    let mut args = vec!["sweep"];
    args.extend(KS);
    args.extend([
        "--vary",
        "vehicle.mass=10kg..2010kg",
        "--sample",
        "normal",
        "--seed",
        "7",
        "--runs",
        "200",
    ]);
    args.extend(["-o", out_csv.to_str().unwrap(), "--json"]);
    let out = vdyn().args(&args).output().unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 200);
    let impossible = rows.iter().filter(|r| r["values"][0].as_f64().unwrap() <= 0.0).count();
    assert!(impossible > 0, "seed 7 should draw some masses ≤ 0: {v}");
    for r in rows {
        let ok = r["values"][0].as_f64().unwrap() > 0.0;
        assert_eq!(r["status"] == "ok", ok, "{r}");
        if ok {
            // ks at 20 m/s, no steering, for 2 s: x = 40 m whatever the mass.
            assert!((r["final_state"][0].as_f64().unwrap() - 40.0).abs() < 1e-9, "{r}");
        }
    }
    assert_eq!((v["written"].as_u64(), v["failed"].as_u64()), (Some(200), Some(impossible as u64)));
    assert_eq!(out.status.code(), Some(3), "{}", String::from_utf8_lossy(&out.stderr));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(&format!("{impossible} of 200 runs failed")), "{err}");
    // The CSV file holds the same rows, the failed ones with `error: ...` as their status.
    let csv = std::fs::read_to_string(&out_csv).unwrap();
    let status = column(&csv, "status");
    assert_eq!(status.len(), 200);
    assert_eq!(status.iter().filter(|s| s.starts_with("error: ")).count(), impossible, "{status:?}");
}

#[test]
fn a_sweep_files_bad_variation_is_named_by_its_line_and_column() {
    let dir = crate::util::scratch("sweep-file-positions");
    let scenario = crate::util::repo().join("examples/scenarios/step-steer.toml");
    for (name, says) in [
        ("init.vv", "model `st` has no state `vv`, did you mean `v`?"),
        ("mass", "the name must start with `init.`, `input.` or `vehicle.`"),
    ] {
        let text = format!(
            "scenario = {:?}\nruns = 2\n\n[[vary]]\nname = \"init.v\"\nlo = \"60 km/h\"\nhi = \"120 km/h\"\n\n[[vary]]\nname = \"{name}\"\nlo = \"1\"\nhi = \"2\"\n",
            scenario.display().to_string()
        );
        let file = dir.join("sweep.toml");
        std::fs::write(&file, &text).unwrap();
        // The oracle: where `"name"` of the second table is, found by searching the text.
        let needle = format!("\"{name}\"");
        let (n, line) = text.lines().enumerate().find(|(_, l)| l.contains(&needle)).unwrap();
        let at = format!(
            "{}:{}:{}: [[vary]] name = `{name}`: {says}",
            file.display(),
            n + 1,
            line.find(&needle).unwrap() + 1
        );
        fails_with(&["sweep".as_ref(), file.as_os_str(), "-o".as_ref(), "-".as_ref()], &[&at]);
    }
}

#[test]
fn json_and_a_csv_on_stdout_is_an_error_and_json_alone_writes_no_csv() {
    let mut args = vec!["sweep"];
    args.extend(KS);
    args.extend(["--vary", "init.v=10m/s..20m/s", "--runs", "2", "--json"]);
    // Both would write to standard output.
    let mut both = args.clone();
    both.extend(["-o", "-"]);
    fails_with(&both, &["--json", "-o -", "standard output"]);
    // Without -o the JSON alone is stdout: it parses whole, with both runs (v = 10 and 20 m/s).
    let v = json(&args);
    let speeds: Vec<f64> =
        v["rows"].as_array().unwrap().iter().map(|r| r["values"][0].as_f64().unwrap()).collect();
    assert_eq!(speeds, [10.0, 20.0]);
}

/// `vdyn sweep args…` with `VDYN_SIMD` set: its standard output.
fn sweep_at(simd: &str, args: &[&str]) -> String {
    let out = vdyn().env("VDYN_SIMD", simd).args([&["sweep"], args].concat()).output().unwrap();
    assert!(out.status.success(), "VDYN_SIMD={simd}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn st_kst_std_and_mb_members_on_the_lane_engine_agree_with_the_scalar_engine_and_a_bad_level_is_named() {
    // 12 members: a full group of eight and a short one, through braking and the low-speed band.
    let mut args = vec!["--model", "st", "--vehicle", "bmw-320i", "--init", "0,0,0,20,0,0,0"];
    args.extend(["--input", "0.05,-4", "--duration", "3", "--vary", "init.v=1..30", "--runs", "12"]);
    let agree = |args: &[&str]| {
        let scalar = sweep_at("off", args);
        let lanes = sweep_at("baseline", args);
        let header: Vec<&str> = scalar.lines().next().unwrap().split(',').collect();
        assert_eq!(lanes.lines().next().unwrap().split(',').collect::<Vec<_>>(), header);
        for (a, b) in scalar.lines().zip(lanes.lines()).skip(1) {
            for ((name, x), y) in header.iter().zip(a.split(',')).zip(b.split(',')) {
                match (x.parse::<f64>(), y.parse::<f64>()) {
                    (Ok(x), Ok(y)) => {
                        assert!((x - y).abs() <= 1e-12 * x.abs().max(1.0), "{name}: {x} against {y}")
                    }
                    _ => assert_eq!(x, y, "{name}"),
                }
            }
        }
        scalar
    };
    agree(&args);
    assert_eq!(sweep_at("auto", &args).lines().count(), 13);
    // The shipped ISO 7401 step steer (an open-loop maneuver) with a fixed step.
    let scenario = repo().join("examples/scenarios/step-steer.toml").to_string_lossy().into_owned();
    let step_steer = [
        "--scenario",
        &scenario,
        "--integrator",
        "rk4",
        "--step",
        "2ms",
        "--vary",
        "init.v=60km/h..120km/h",
        "--runs",
        "9",
    ];
    agree(&step_steer);
    // `kst` forward and reversing, the fastest reversing member into a jack-knife (its hitch
    // angle stops at 90°).
    let mut kst = vec!["--model", "kst", "--vehicle", "semi-trailer-truck", "--init", "0,0,0,-5,0,0,0"];
    kst.extend(["--input", "0.05,0", "--duration", "4", "--vary", "init.v=-6..6", "--runs", "9"]);
    let csv = agree(&kst);
    let column = csv.lines().next().unwrap().split(',').position(|c| c == "final.hitch_angle").unwrap();
    let hitch: Vec<f64> =
        csv.lines().skip(1).map(|l| l.split(',').nth(column).unwrap().parse().unwrap()).collect();
    assert!(hitch.iter().any(|a| a.abs() >= std::f64::consts::FRAC_PI_2), "{hitch:?}");
    // `mb` with CommonRoad's tire: the lane engine's summary is the scalar engine's, byte for
    // byte (the dynamic equations are the scalar model's bits, the low-speed lanes its own), across the dynamic speeds and the low-speed band (9 members: a group and one more).
    let mut mb = vec!["--model", "mb", "--vehicle", "bmw-320i", "--init", "0,0,0,20,0,0,0"];
    mb.extend(["--input", "0.1,-3", "--duration", "0.5", "--vary", "init.v=2..30", "--runs", "9"]);
    assert_eq!(sweep_at("baseline", &mb), sweep_at("off", &mb));
    // `std` likewise, through its hand-over band (2–6 m/s) and above.
    let mut std = vec!["--model", "std", "--vehicle", "bmw-320i", "--init", "0,0,0,20,0,0,0"];
    std.extend(["--input", "0.1,-3", "--duration", "1", "--vary", "init.v=1..30", "--runs", "11"]);
    assert_eq!(sweep_at("baseline", &std), sweep_at("off", &std));
    let out = vdyn().env("VDYN_SIMD", "sse9").args([&["sweep"], &args[..]].concat()).output().unwrap();
    assert_eq!(out.status.code(), Some(1), "{out:?}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("VDYN_SIMD=`sse9`") && err.contains("expected auto"), "{err}");
}

#[test]
fn runs_with_warnings_are_named_on_stderr_and_in_the_json() {
    // A truck reversing at 6 m/s jack-knifes within 4 s; driving forward it does not.
    let args = ["sweep", "--model", "kst", "--vehicle", "semi-trailer-truck", "--init", "0,0,0,-6,0,0,0"];
    let more = ["--input", "0.05,0", "--duration", "4", "--vary", "init.v=-6..6", "--runs", "3"];
    let out = vdyn().args(args).args(more).output().unwrap();
    assert!(out.status.success(), "{out:?}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("1 run of 3 finished with warnings"), "{err}");
    assert!(err.contains("run 0: the hitch angle reached") && err.contains("jackknifed"), "{err}");
    let v = json(&[&args[..], &more[..], &["--json"]].concat());
    let warnings: Vec<usize> = (0..3).map(|i| v["rows"][i]["warnings"].as_array().unwrap().len()).collect();
    assert_eq!(warnings, [1, 0, 0], "{v}");
}
