//! The command line's one conversion layer (typed quantities, `--gravity` where gravity is used)
//! and the completed statics and kinematics (issue 13 items 1, 2, 7, 11–16).
//!
//! Oracles: closed forms evaluated here from the inputs (never vdyn's own output), an independent
//! re-solution of the equal-stiffness law with the unloaded contacts removed, the support-polygon
//! test, and the lecture's equations typed from the slides.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "tests fail loudly on broken fixtures")]

use crate::util::vdyn;
use serde_json::Value;

fn json(args: &[&str]) -> Value {
    let out = vdyn().args(args).arg("--json").output().expect("vdyn runs");
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

fn table(args: &[&str]) -> String {
    let out = vdyn().args(args).output().expect("vdyn runs");
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).expect("UTF-8")
}

/// Runs and asserts a one-line `error:` with every needle, and returns it with the exit code.
fn fails(args: &[&str], needles: &[&str]) -> (String, Option<i32>) {
    let out = vdyn().args(args).output().expect("vdyn runs");
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(!out.status.success(), "{args:?} should fail");
    assert!(err.starts_with("error: ") && err.trim_end().lines().count() == 1, "{args:?}: {err}");
    assert!(out.stdout.is_empty(), "{args:?}: an error and a result");
    for n in needles {
        assert!(err.contains(n), "{args:?}: `{n}` not in {err}");
    }
    (err, out.status.code())
}

fn f(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or_else(|| panic!("{key} missing or not a number in {v}"))
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1.0)
}

// ---- the conversion layer ----

#[test]
fn gravity_is_an_option_of_the_subcommands_that_use_it_and_only_those() {
    for sub in [
        "loads",
        "limits",
        "wheel",
        "friction",
        "examples",
        "simulate",
        "sweep",
        "understeer",
        "derivative",
        "demo",
        "animate",
        "performance",
        "braking",
    ] {
        let help = table(&[sub, "--help"]);
        assert!(help.contains("--gravity"), "{sub} --help lacks --gravity");
    }
    for sub in
        ["transform", "relative-motion", "vehicles", "kinematics", "steering", "models", "plot", "tire"]
    {
        let help = table(&[sub, "--help"]);
        assert!(!help.contains("--gravity"), "{sub} offers --gravity, which it does not use");
    }
    // A tire alone has no gravity; checking it against a vehicle's static wheel loads m g l/(2L) has.
    assert!(table(&["tire", "check", "--help"]).contains("--gravity"));
    assert!(!table(&["sweep", "merge", "--help"]).contains("--gravity"));
    let tir = crate::util::repo().join("data/tires/chrono_335_65R22_5_G275MSA_40psi.tir");
    let front = |g: &str| {
        let v = json(&["tire", "check", tir.to_str().unwrap(), "--vehicle", "bmw-320i", "--gravity", g]);
        v["static_load_front_n"].as_f64().unwrap()
    };
    // The static load is proportional to g.
    let (a, b) = (front("9.81"), front("12"));
    assert!((b / a - 12.0 / 9.81).abs() < 1e-12, "{a} N at 9.81, {b} N at 12");
    // Given where it is not used, it is a usage error naming it (status 2).
    let out = vdyn()
        .args(["steering", "--gravity", "10", "--wheelbase", "2.5", "--track", "1.5", "--radius", "10"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--gravity"));
}

#[test]
fn the_unit_g_is_the_gravity_of_the_subcommand() {
    // m = 100 kg, a_x = 1 g with g = 10 m/s²: the load transfer is m a h / L = 100·10·0.5/2 = 250 N,
    // from the front axle W c/L = 500 N: 250 N. The same 1 g is 9.81 m/s² without --gravity.
    let base = [
        "loads",
        "--mass",
        "100kg",
        "--wheelbase",
        "2m",
        "--cg-to-front",
        "1m",
        "--cg-height",
        "0.5m",
        "--ax",
        "1g",
    ];
    let v = json(&[&base[..], &["--gravity", "10m/s^2"]].concat());
    assert!(close(f(&v, "front_axle_n"), 500.0 - 250.0, 1e-12), "{v}");
    let v = json(&base);
    assert!(close(f(&v, "front_axle_n"), 100.0 * 9.81 * (0.5 - 0.25), 1e-12), "{v}");
    // `--gravity 1g` is the default g (its own g cannot depend on itself).
    let v = json(&[&base[..], &["--gravity", "1g"]].concat());
    assert!(close(f(&v, "front_axle_n"), 100.0 * 9.81 * 0.25, 1e-12), "{v}");
}

#[test]
fn a_vehicle_file_in_g_is_read_with_the_subcommands_gravity() {
    let dir = std::env::temp_dir().join(format!("vdyn-edge-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let preset = table(&["vehicles", "show", "bmw-320i"]);
    // The car's mass given as a weight would be circular; the file's acceleration limit in g is not.
    let text = preset.replacen("max_accel = ", "max_accel = \"1 g\"\n# was ", 1);
    assert_ne!(text, preset);
    let path = dir.join("g.toml");
    std::fs::write(&path, &text).unwrap();
    let p = path.to_string_lossy().to_string();
    let shown = table(&["vehicles", "show", &p]);
    assert!(shown.contains("max_accel = 9.81"), "{shown}");
    // loads reads it with its own --gravity (the file is accepted; a `g` for a mass is refused).
    json(&["loads", "--vehicle", &p, "--gravity", "10"]);
    let bad = preset.replacen("mass = ", "mass = \"2 g\"\n# was ", 1);
    std::fs::write(&path, &bad).unwrap();
    fails(
        &["loads", "--vehicle", &p, "--gravity", "10"],
        &["g.toml:", "is an acceleration, expected a mass"],
    );
}

#[test]
fn quantity_options_take_a_leading_minus_and_flags_stay_flags() {
    let v = json(&["loads", "--vehicle", "bmw-320i", "--ax", "-0.3g", "--grade", "-6%"]);
    assert!(f(&v, "front_axle_n") > f(&v, "static_front_axle_n"));
    let v = json(&["kinematics", "--vehicle", "bmw-320i", "--velocity", "-5,0", "--yaw-rate", "-0.1"]);
    assert_eq!(v["cg_velocity_body_mps"][0], -5.0);
    // A value that is a flag is named as not a number (the flag is not silently swallowed).
    let (err, code) =
        fails(&["loads", "--vehicle", "bmw-320i", "--ax", "--json"], &["--ax", "`--json`", "not a number"]);
    assert_eq!(code, Some(1), "{err}");
}

#[test]
fn bad_values_are_one_line_errors_with_status_1_in_the_old_words() {
    for (args, needles) in [
        (
            &["loads", "--vehicle", "bmw-320i", "--mass", "-5kg"][..],
            &["--mass: `-5kg` must be positive (a mass > 0)"][..],
        ),
        (
            &["wheel", "--radius", "0.3m", "--mass", "2kg", "--time", "-1s"],
            &["--time must be > 0 (got `-1s`)"],
        ),
        (&["limits", "--vehicle", "bmw-320i", "--mu", "-0.1"], &["--mu: `-0.1` must be ≥ 0"]),
        (
            &["loads", "--vehicle", "bmw-320i", "--cg-height", "-1m"],
            &["--cg-height: -1 m is below the ground"],
        ),
        (
            &["steering", "--wheelbase", "2.5furlong", "--track", "1.5", "--radius", "10"],
            &["--wheelbase", "unknown unit `furlong`"],
        ),
        (&["relative-motion", "--accel-rel", "1g,0"], &["--accel-rel", "2 components, expected 3"]),
        (&["transform", "--vector", "1m,2s,0"], &["--vector", "mixes a length and a time"]),
    ] {
        let (err, code) = fails(args, needles);
        assert_eq!(code, Some(1), "{args:?}: {err}");
    }
}
