//! End-to-end tests of the quasi-static subcommands: loads, limits, wheel, friction, examples.
//!
//! Oracles are closed forms written out here independently of the library (Gillespie eq. 2-3/2-4,
//! §2 traction limits; the lecture's wheel and friction results), on inputs other than the
//! lecture's.
#![allow(clippy::unwrap_used, clippy::expect_used, reason = "tests may panic on failure")]

use crate::util::{fails_with, json, text, vdyn};
use proptest::prelude::*;
use serde_json::Value;

const G: f64 = 9.81;
const LBF: f64 = 4.448_221_615_260_5;

fn f(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or_else(|| panic!("{key} missing or not a number in {v}"))
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-6 * b.abs().max(1e-9)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    #[test]
    fn loads_agree_with_gillespie_2_3_2_4(
        m in 500.0..30000.0f64, b in 0.5..3.0f64, c in 0.5..3.0f64, h in 0.2..1.5f64,
        deg in -15.0..15.0f64, ax in -6.0..4.0f64, drag in 0.0..2000.0f64, ha in 0.2..2.0f64,
        rhx in 0.0..3000.0f64, rhz in -1000.0..2000.0f64, hh in 0.2..1.0f64, dh in 0.2..1.5f64,
    ) {
        let v = json(&["loads", "--mass", &format!("{m}kg"), "--cg-to-front", &format!("{b}m"),
            "--cg-to-rear", &format!("{c}m"), "--cg-height", &format!("{h}m"), &format!("--grade={deg}deg"),
            &format!("--ax={ax}m/s^2"), "--drag", &format!("{drag}N"), "--drag-height", &format!("{ha}m"),
            "--hitch-x", &format!("{rhx}N"), "--hitch-z", &format!("{rhz}N"), "--hitch-height", &format!("{hh}m"),
            "--hitch-behind-rear", &format!("{dh}m"), "--json"]);
        let w = m * G;
        let l = b + c;
        let th = deg.to_radians();
        let wf = (w * c * th.cos() - rhx * hh - rhz * dh - m * ax * h - drag * ha - w * h * th.sin()) / l;
        let wr = (w * b * th.cos() + rhx * hh + rhz * (dh + l) + m * ax * h + drag * ha + w * h * th.sin()) / l;
        if wf < -1e-6 * w || wr < -1e-6 * w {
            // A negative closed-form load: no quasi-static answer, no numbers, the axle named.
            prop_assert!(v["front_axle_n"].is_null() && v["rear_axle_n"].is_null(), "{v}");
            prop_assert_eq!(&v["lift_off"][0], if wf < 0.0 { "front" } else { "rear" });
        } else if wf > 1e-6 * w && wr > 1e-6 * w {
            prop_assert!(close(f(&v, "front_axle_n"), wf), "{} vs {wf}", f(&v, "front_axle_n"));
            prop_assert!(close(f(&v, "rear_axle_n"), wr));
        }
    }

    #[test]
    fn limits_agree_with_closed_forms(b in 0.8..2.0f64, c in 0.8..2.0f64, h in 0.3..0.7f64, mu in 0.2..1.0f64) {
        let v = json(&["limits", "--mass", "1400kg", "--cg-to-front", &format!("{b}"), "--cg-to-rear", &format!("{c}"),
            "--cg-height", &format!("{h}"), "--mu", &format!("{mu}"), "--json"]);
        let l = b + c;
        prop_assert!(close(f(&v, "max_accel_rwd_g"), (mu * b / (l - mu * h)).min(c / h)));
        prop_assert!(close(f(&v, "max_accel_fwd_g"), mu * c / (l + mu * h)));
        prop_assert!(close(f(&v, "max_accel_awd_g"), mu.min(c / h)));
        prop_assert!(close(f(&v, "max_decel_front_brakes_g"), (mu * c / (l - mu * h)).min(b / h)));
        prop_assert!(close(f(&v, "max_decel_rear_brakes_g"), mu * b / (l + mu * h)));
        prop_assert!(close(f(&v, "max_decel_all_brakes_g"), mu.min(b / h)));
        prop_assert!(close(f(&v, "tip_decel_g"), b / h));
        prop_assert!(close(f(&v, "tip_accel_g"), c / h));
    }
}

#[test]
fn static_loads_in_lbf_and_inches_equal_newtons_and_metres() {
    let a =
        json(&["loads", "--weight", "3300lbf", "--wheelbase", "108in", "--cg-to-front", "45in", "--json"]);
    let w = 3300.0 * LBF;
    let b = json(&[
        "loads",
        "--weight",
        &format!("{w}N"),
        "--wheelbase",
        "2.7432m",
        "--cg-to-front",
        "1.143m",
        "--json",
    ]);
    assert!(close(f(&a, "front_axle_n"), f(&b, "front_axle_n")));
    assert!(close(f(&a, "front_axle_n"), w * 63.0 / 108.0));
    assert!(close(f(&a, "rear_axle_n"), w * 45.0 / 108.0));
    assert!(close(f(&a, "static_front_axle_n"), w * 63.0 / 108.0));
}

#[test]
fn tipping_example_with_both_negative_value_spellings() {
    for grade in [["--grade", "-10deg"], ["--grade=-10deg", "--json"]] {
        let mut args = vec![
            "limits",
            "--mass",
            "1000kg",
            "--wheelbase",
            "60in",
            "--cg-to-front",
            "25in",
            "--cg-height",
            "36in",
            "--mu",
            "1",
        ];
        args.extend_from_slice(&grade);
        if !args.contains(&"--json") {
            args.push("--json");
        }
        let v = json(&args);
        let want = (25.0 * 10f64.to_radians().cos() - 36.0 * 10f64.to_radians().sin()) / 36.0;
        assert!(close(f(&v, "tip_decel_g"), want));
        assert_eq!(v["at_limits"]["max_decel_all_brakes"]["limited_by"], "tipping");
        assert!(close(f(&v, "max_decel_all_brakes_g"), want));
    }
}

#[test]
fn braking_beyond_the_rear_lift_off_is_flagged() {
    // Rear unloads at a_x = −g b/h = −2 g.
    let args =
        ["loads", "--mass", "1000kg", "--cg-to-front", "1m", "--cg-to-rear", "1.5m", "--cg-height", "0.5m"];
    let v = json(&[&args[..], &["--ax=-2g", "--json"]].concat());
    assert_eq!(v["lift_off"].as_array().map(Vec::len), Some(0));
    assert_eq!(f(&v, "rear_axle_n"), 0.0);
    let v = json(&[&args[..], &["--ax=-2.01g", "--json"]].concat());
    assert_eq!(v["lift_off"][0], "rear");
    let t = text(&[&args[..], &["--ax=-2.01g"]].concat());
    assert!(t.contains("LIFT-OFF"), "{t}");
}

#[test]
fn loads_past_lift_off_print_no_load_and_the_limit() {
    // Gillespie eq. 2-3/2-4 on level ground: W_f,r = W c/L ∓ W (h/L)(a_x/g) with b = 1.2 m ahead,
    // c = 1.5 m behind, h = 0.6 m. The rear unloads at a_x = −g b/h = −2 g; at −2.5 g the vehicle
    // pitches over and no axle load exists.
    let (w, b, c, h) = (15000.0, 1.2, 1.5, 0.6);
    let l = b + c;
    let args = [
        "loads",
        "--weight",
        "15000N",
        "--wheelbase",
        "2.7m",
        "--cg-to-front",
        "1.2m",
        "--cg-height",
        "0.6m",
    ];
    let v = json(&[&args[..], &["--ax=-2.5g", "--json"]].concat());
    assert!(w * b / l + w * h / l * -2.5 < 0.0);
    assert_eq!(v["lift_off"], serde_json::json!(["rear"]));
    for k in ["front_axle_n", "rear_axle_n", "front_fraction", "load_transfer_to_rear_n"] {
        assert!(v[k].is_null(), "{k}: {v}");
    }
    assert_eq!(v["pitches_over"], true);
    assert!(close(f(&v, "lift_off_accel_g"), -b / h));
    assert!(close(f(&v, "lift_off_accel_mps2"), -G * b / h));
    assert!(close(f(&v, "static_rear_axle_n"), w * b / l));
    let t = text(&[&args[..], &["--ax=-2.5g"]].concat());
    assert!(t.contains("lifts off") && t.contains("pitches over") && !t.contains("-1666"), "{t}");
    // Below the limit the numbers are Gillespie's.
    let v = json(&[&args[..], &["--ax=-1.5g", "--json"]].concat());
    assert!(close(f(&v, "rear_axle_n"), w * b / l - w * h / l * 1.5));
    assert!(close(f(&v, "front_fraction"), (c + h * 1.5) / l));
    // A 1000 % grade at rest: W_f = W (c cos θ − h sin θ)/L < 0 beyond tan θ = c/h.
    let v = json(&[&args[..], &["--grade", "1000%", "--json"]].concat());
    assert_eq!(v["lift_off"], serde_json::json!(["front"]));
    assert!(v["front_axle_n"].is_null() && v["rear_axle_n"].is_null(), "{v}");
    assert!((f(&v, "lift_off_grade_deg") - (c / h).atan().to_degrees()).abs() < 1e-6);
    let v = json(&[&args[..], &["--grade=-1000%", "--json"]].concat());
    assert_eq!(v["lift_off"], serde_json::json!(["rear"]));
    assert!((f(&v, "lift_off_grade_deg") + (b / h).atan().to_degrees()).abs() < 1e-6);
}

#[test]
fn four_wheels_lift_one_and_stand_on_three_or_tip() {
    // Under the equal-stiffness law wheel 4 of this square would need W/4 (1 − 0.8 − 0.8) < 0: it
    // carries zero, and the other three share W as the CG's barycentric coordinates in their
    // triangle (0.8, 0.1, 0.1 W here).
    let four =
        ["loads", "--weight", "1000N", "--wheel", "0.2,0.2", "--wheel", "0.2,-1.8", "--wheel=-1.8,0.2"];
    let v = json(&[&four[..], &["--wheel=-1.8,-1.8", "--json"]].concat());
    let n: Vec<f64> = v["wheel_loads_n"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    for (got, want) in n.iter().zip([800.0, 100.0, 100.0, 0.0]) {
        assert!((got - want).abs() < 1e-6, "{n:?}");
    }
    assert_eq!(v["lift_off"], serde_json::json!([3]));
    assert_eq!(v["tips"], false);
    assert_eq!(v["law"], "equal_stiffness");
    // The CG 0.1 m ahead of the front pair: outside the support polygon, the body tips.
    let v = json(&[
        "loads",
        "--weight",
        "1000N",
        "--wheel=-0.1,-0.75",
        "--wheel=-0.1,0.75",
        "--wheel=-2.6,-0.75",
        "--wheel=-2.6,0.75",
        "--json",
    ]);
    assert!(v["wheel_loads_n"].as_array().unwrap().iter().all(|x| x.is_null()), "{v}");
    assert_eq!(v["tips"], true);
    let t = text(&[
        "loads",
        "--weight",
        "1000N",
        "--wheel=-0.1,-0.75",
        "--wheel=-0.1,0.75",
        "--wheel=-2.6,-0.75",
        "--wheel=-2.6,0.75",
    ]);
    assert!(t.contains("lifts off") && t.contains("tips over") && t.contains("equal-stiffness"), "{t}");
}

#[test]
fn wheel_loads_three_and_four_wheels() {
    let v = json(&[
        "loads",
        "--weight",
        "6000N",
        "--wheel",
        "1.2,0",
        "--wheel",
        "-0.9,0.7",
        "--wheel=-0.9,-0.7",
        "--json",
    ]);
    let n: Vec<f64> = v["wheel_loads_n"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert!(close(n[0], 6000.0 * 0.9 / 2.1));
    assert!(close(n[1], 6000.0 * 1.2 / 2.1 / 2.0));
    assert_eq!(v["statically_determinate"], true);
    let v = json(&[
        "loads",
        "--mass",
        "1000kg",
        "--wheel",
        "1.0,-0.75",
        "--wheel",
        "1.0,0.75",
        "--wheel=-1.5,-0.75",
        "--wheel=-1.5,0.75",
        "--json",
    ]);
    let n: Vec<f64> = v["wheel_loads_n"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert!(close(n[0], 1000.0 * G * 1.5 / 2.5 / 2.0));
    assert!(close(n[3], 1000.0 * G * 1.0 / 2.5 / 2.0));
    assert_eq!(v["statically_determinate"], false);
    let help = text(&["loads", "--help"]);
    assert!(help.contains("equal stiffness"), "{help}");
}

#[test]
fn wheel_rolls_slides_and_resists() {
    // Ring (J = m R²) down 30° with μs = 0.3: needs tan α / 2 = 0.2887 ≤ 0.3, rolls at g sin α / 2.
    let v = json(&[
        "wheel",
        "--mass",
        "4kg",
        "--radius",
        "0.25m",
        "--shape",
        "ring",
        "--incline",
        "30deg",
        "--mu-s",
        "0.3",
        "--json",
    ]);
    assert_eq!(v["rolls_without_slip"], true);
    assert!(close(f(&v, "accel_mps2"), G * 0.5 * 0.5));
    assert!(close(f(&v, "required_mu"), 30f64.to_radians().tan() / 2.0));
    assert!(close(f(&v, "max_incline_no_slip_deg"), 0.6f64.atan().to_degrees()));
    // Same with μs = 0.25: slides, x > Rθ, kinetic friction μk N up the slope.
    let v = json(&[
        "wheel",
        "--mass",
        "4kg",
        "--radius",
        "0.25m",
        "--shape",
        "ring",
        "--incline",
        "30deg",
        "--mu-s",
        "0.25",
        "--mu-k",
        "0.2",
        "--json",
    ]);
    assert_eq!(v["rolls_without_slip"], false);
    let n = 4.0 * G * 30f64.to_radians().cos();
    assert!(close(f(&v, "friction_n"), -0.2 * n));
    assert!(close(f(&v, "accel_mps2"), G * 30f64.to_radians().sin() - 0.2 * n / 4.0));
    assert!(f(&v, "x_m") > f(&v, "r_theta_m"));
    // Sphere pulled at its axle by 14 N on level ground: ẍ = P/(m + J/R²) = 14/(1.4 m), F = −(2/7) P.
    let v = json(&[
        "wheel", "--mass", "10kg", "--radius", "0.2m", "--shape", "sphere", "--force", "14N", "--json",
    ]);
    assert!(close(f(&v, "accel_mps2"), 1.0));
    assert!(close(f(&v, "friction_n"), -4.0));
    // Rolling resistance: P = W a/r, T = N a; gyration radius gives the inertia.
    let v = json(&[
        "wheel",
        "--weight",
        "2000N",
        "--radius",
        "12in",
        "--gyration-radius",
        "8in",
        "--rolling-resistance-length",
        "2mm",
        "--json",
    ]);
    assert!(close(f(&v, "rolling_resistance_force_n"), 2000.0 * 0.002 / 0.3048));
    assert!(close(f(&v, "rolling_resistance_torque_nm"), 4.0));
}

#[test]
fn friction_states() {
    let base = ["friction", "--weight", "200N", "--mu-s", "0.5", "--mu-k", "0.4", "--json"];
    let v = json(&[&base[..], &["--pull", "99N"]].concat());
    assert_eq!(v["state"], "static");
    assert!(close(f(&v, "friction_n"), -99.0));
    let v = json(&[&base[..], &["--pull", "100N"]].concat());
    assert_eq!(v["state"], "impending");
    let v = json(&[&base[..], &["--pull", "120N"]].concat());
    assert_eq!(v["state"], "sliding");
    assert!(close(f(&v, "accel_mps2"), 40.0 / (200.0 / G)));
}

/// A pull at an angle: N = W − P sin φ, T = P cos φ, sliding at (T − μk N)/m; pushed down it holds.
#[test]
fn friction_pull_at_an_angle() {
    let base = ["friction", "--weight", "200N", "--mu-s", "0.5", "--mu-k", "0.4", "--pull", "100N", "--json"];
    let phi = 25f64.to_radians();
    let v = json(&[&base[..], &["--pull-angle", "25deg"]].concat());
    let (n, t) = (200.0 - 100.0 * phi.sin(), 100.0 * phi.cos());
    assert!(t > 0.5 * n, "the closed form slides");
    assert_eq!(v["state"], "sliding");
    assert_eq!(v["direction"], "+x");
    assert!(close(f(&v, "normal_n"), n));
    assert!(close(f(&v, "drive_n"), t));
    assert!(close(f(&v, "friction_n"), -0.4 * n));
    assert!(close(f(&v, "accel_mps2"), (t - 0.4 * n) / (200.0 / G)));
    assert!(close(f(&v, "lift_off_pull_n"), 200.0 / phi.sin()));
    let v = json(&[&base[..], &["--pull-angle=-25deg"]].concat());
    assert_eq!(v["state"], "static");
    assert!(close(f(&v, "normal_n"), 200.0 + 100.0 * phi.sin()));
    assert!(close(f(&v, "friction_n"), -t));
    assert!(v["lift_off_pull_n"].is_null());
}

/// A block on an incline, in degrees and in percent: held, impending up, sliding up and down.
#[test]
fn friction_block_on_an_incline() {
    let base = ["friction", "--mass", "10kg", "--mu-s", "0.3", "--mu-k", "0.2", "--json"];
    let w = 10.0 * G;
    // 6 % (tan θ = 0.06 < μs): held with no pull, F = W sin θ up the slope.
    let th = 0.06f64.atan();
    let v = json(&[&base[..], &["--incline", "6%", "--pull", "0N"]].concat());
    assert_eq!(v["state"], "static");
    assert!(close(f(&v, "friction_n"), w * th.sin()));
    assert!(close(f(&v, "normal_n"), w * th.cos()));
    // 30° (tan θ > μs): slides down unpulled, a = −g (sin θ − μk cos θ).
    let th = 30f64.to_radians();
    let v = json(&[&base[..], &["--incline", "30deg", "--pull", "0N"]].concat());
    assert_eq!(v["state"], "sliding");
    assert_eq!(v["direction"], "down_slope");
    assert!(close(f(&v, "accel_mps2"), -G * (th.sin() - 0.2 * th.cos())));
    assert!(close(f(&v, "friction_n"), 0.2 * w * th.cos()));
    // Pulled up at 10° above the slope, hard: slides up.
    let phi = 10f64.to_radians();
    let p = 100.0;
    let v = json(&[&base[..], &["--incline", "30deg", "--pull", "100N", "--pull-angle", "10deg"]].concat());
    let (n, t) = (w * th.cos() - p * phi.sin(), p * phi.cos() - w * th.sin());
    assert!(t > 0.3 * n, "the closed form slides up");
    assert_eq!(v["state"], "sliding");
    assert_eq!(v["direction"], "up_slope");
    assert!(close(f(&v, "normal_n"), n));
    assert!(close(f(&v, "accel_mps2"), (t - 0.2 * n) / 10.0));
    // Exactly W (sin θ + μs cos θ) along the slope: impending, up.
    let p = w * (th.sin() + 0.3 * th.cos());
    let v = json(&[&base[..], &["--incline", "30deg", "--pull", &format!("{p}N")]].concat());
    assert_eq!(v["state"], "impending");
    assert_eq!(v["direction"], "up_slope");
    assert!(close(f(&v, "friction_n"), -0.3 * w * th.cos()));
}

/// N = W cos θ − |P| sin φ ≤ 0: lift-off is flagged and no load is printed.
#[test]
fn friction_lift_off_prints_no_negative_load() {
    let args = ["friction", "--weight", "100N", "--pull", "120N", "--pull-angle", "60deg", "--mu-s", "0.4"];
    assert!(100.0 - 120.0 * 60f64.to_radians().sin() < 0.0);
    let v = json(&[&args[..], &["--json"]].concat());
    assert_eq!(v["state"], "lifts_off");
    for key in ["normal_n", "friction_n", "accel_mps2", "max_static_friction_n"] {
        assert!(v[key].is_null(), "{key}: {v}");
    }
    assert!(close(f(&v, "lift_off_pull_n"), 100.0 / 60f64.to_radians().sin()));
    let t = text(&[&args[..], &["--explain"]].concat());
    assert!(t.contains("lifts off"), "{t}");
    assert!(t.contains("warning: LIFT-OFF"), "{t}");
    let normal = t.lines().find(|l| l.contains("normal load")).expect("the normal load row");
    assert!(!normal.contains('-'), "{normal}");
}

#[test]
fn friction_bad_angles_name_the_option() {
    let base = ["friction", "--weight", "100N", "--pull", "10N", "--mu-s", "0.4"];
    fails_with(&[&base[..], &["--incline=-5deg"]].concat(), &["--incline", "-5deg", "0 deg..90 deg"]);
    fails_with(&[&base[..], &["--incline", "90deg"]].concat(), &["--incline", "90deg"]);
    fails_with(
        &[&base[..], &["--pull-angle", "95deg"]].concat(),
        &["--pull-angle", "95deg", "-90 deg..90 deg"],
    );
    fails_with(&[&base[..], &["--pull-angle", "steep"]].concat(), &["--pull-angle", "steep"]);
}

/// `limits` with drag, a hitch load and rolling resistance, against Gillespie eq. 2-2 solved by
/// hand: W_f L = W c − M a h − D h_a − R_hx h_h − R_hz d_h, W_r = W + R_hz − W_f, and
/// M a = μ W_r − f_r W_f − D − R_hx (rear drive), M a = μ W_f − f_r W_r − D − R_hx (front drive).
#[test]
fn limits_take_drag_hitch_and_rolling_resistance() {
    let (m, l, b, h, mu) = (1500.0, 2.7, 1.2, 0.55, 0.6);
    let (d, ha, rx, hh, rz, dh, fr) = (400.0, 0.6, 1500.0, 0.5, 600.0, 1.0, 0.015);
    let (w, c) = (m * G, l - b);
    let v = json(&[
        "limits",
        "--mass",
        "1500kg",
        "--wheelbase",
        "2.7m",
        "--cg-to-front",
        "1.2m",
        "--cg-height",
        "0.55m",
        "--mu",
        "0.6",
        "--drag",
        "400N",
        "--drag-height",
        "0.6m",
        "--hitch-x",
        "1.5kN",
        "--hitch-height",
        "0.5m",
        "--hitch-z",
        "600N",
        "--hitch-behind-rear",
        "1m",
        "--rolling-resistance",
        "0.015",
        "--json",
    ]);
    let k = w * c - d * ha - rx * hh - rz * dh;
    let total = w + rz;
    let rwd = (mu * total - (mu + fr) * k / l - d - rx) / (m * (1.0 - (mu + fr) * h / l));
    let fwd = ((mu + fr) * k / l - fr * total - d - rx) / (m * (1.0 + (mu + fr) * h / l));
    let at = &v["at_limits"];
    assert_eq!(at["max_accel_rwd"]["limited_by"], "traction");
    assert!(close(f(&at["max_accel_rwd"], "accel_mps2"), rwd), "{v}");
    assert!(close(f(&at["max_accel_rwd"], "front_axle_n"), (k - m * rwd * h) / l));
    assert!(close(f(&at["max_accel_fwd"], "accel_mps2"), fwd), "{v}");
    assert!(close(f(&v, "max_decel_all_brakes_g"), (mu * total + d + rx) / (m * G)));
    assert!(close(f(&v, "tip_accel_g"), k / (m * h) / G));
    // Without them the level-road closed form holds: RWD a/g = μ b/(L − μ h).
    let v = json(&[
        "limits",
        "--mass",
        "1500kg",
        "--wheelbase",
        "2.7m",
        "--cg-to-front",
        "1.2m",
        "--cg-height",
        "0.55m",
        "--mu",
        "0.6",
        "--json",
    ]);
    assert!(close(f(&v, "max_accel_rwd_g"), mu * b / (l - mu * h)));
    let t = text(&[
        "limits",
        "--vehicle",
        "bmw-320i",
        "--mu",
        "0.9",
        "--drag",
        "300N",
        "--drag-height",
        "0.5m",
        "--explain",
    ]);
    assert!(t.contains("closed form does not apply") && t.contains("D_A 300 N"), "{t}");
    fails_with(
        &["limits", "--vehicle", "bmw-320i", "--mu", "0.9", "--drag", "300N"],
        &["--drag-height", "required"],
    );
    fails_with(
        &["limits", "--vehicle", "bmw-320i", "--mu", "0.9", "--hitch-z", "3kN"],
        &["--hitch-behind-rear"],
    );
    fails_with(
        &["limits", "--vehicle", "bmw-320i", "--mu", "0.9", "--rolling-resistance=-0.01"],
        &["--rolling-resistance", "-0.01", "≥ 0"],
    );
    fails_with(&["limits", "--vehicle", "bmw-320i", "--mu", "0.9", "--drag", "3m"], &["--drag", "3m"]);
}

/// `limits --speed`: the drag is ½ ρ C_D A V² from the vehicle's [road_load] (mazda-mx5-nd:
/// C_D 0.38, A 1.82 m², ρ 1.225 kg/m³, f_r 0.015), the same limits as that drag given directly.
#[test]
fn limits_drag_at_speed() {
    let v_mps = 120.0 / 3.6;
    let drag = 0.5 * 1.225 * 0.38 * 1.82 * v_mps * v_mps;
    let base = ["limits", "--vehicle", "mazda-mx5-nd", "--mu", "0.9", "--drag-height", "0.5m", "--json"];
    let at = json(&[&base[..], &["--speed", "120km/h"]].concat());
    assert!(close(f(&at["external_loads"], "drag"), drag), "{at}");
    assert!(close(f(&at["external_loads"], "rolling_resistance"), 0.015));
    let given =
        json(&[&base[..], &["--drag", &format!("{drag}N"), "--rolling-resistance", "0.015"]].concat());
    for key in ["max_accel_rwd_g", "max_accel_fwd_g", "max_decel_front_brakes_g", "tip_accel_g"] {
        assert!(close(f(&at, key), f(&given, key)), "{key}");
    }
    assert!(
        json(&["limits", "--vehicle", "mazda-mx5-nd", "--mu", "0.9", "--json"])
            .get("external_loads")
            .is_none()
    );
    fails_with(
        &["limits", "--vehicle", "bmw-320i", "--mu", "0.9", "--speed", "30m/s"],
        &["--speed", "road_load"],
    );
    fails_with(
        &["limits", "--vehicle", "mazda-mx5-nd", "--mu", "0.9", "--speed=-3m/s"],
        &["--speed", "-3m/s", "≥ 0"],
    );
}

/// vdyn's answer to each lecture example against a value held here, computed by hand (python)
/// from the lecture's formula with the example's inputs — not the `agree` flag the command
/// computes itself. g = 9.81 m/s²; the car: m = 1500 kg, b = 1.2 m, c = 1.5 m, h = 0.55 m,
/// W = m g = 14715 N, L = 2.7 m.
const EXAMPLES_EXPECTED: [(&str, &str, f64); 17] = [
    // W_fs = W c/L = 14715 × 1.5/2.7
    ("static-loads", "closed_form", 8174.999999999999),
    // W_f = W (c/L − h/L Θ), Θ = atan 0.06 (small-angle)
    ("grade-loads", "closed_form", 7995.365355024178),
    // W_f = (l2 − μh)/(L − μh) W, μ = 0.8
    ("one-dof-reduction", "closed_form", 6901.725663716814),
    // F_RR = (e/d + l1/L) W/2, W = 3000 N, l1 = 1, l2 = 0.8, d = 0.6, e = 0.05 m
    ("three-wheeler", "closed_form", 958.3333333333334),
    // (25 cos 10° − 36 sin 10°)/36 g; the lecture prints 0.510 g
    ("tipping-0.510g", "printed", 0.5102460952582142),
    // F_s = F/3 forward, F = 30 N at the rim
    ("wheel-pulled-at-rim", "closed_form", 10.0),
    // ẍ = (2/3) g sin 20°
    ("wheel-down-incline", "closed_form", 2.2368117373498735),
    // α = atan(3 μ), μ = 0.25, in degrees
    ("no-slip-incline", "closed_form", 36.86989764584402),
    // x − Rθ = (g/2)(sin 45° − 3 × 0.2 × cos 45°) × (1 s)²
    ("sliding-wheel", "closed_form", 1.3873435046880054),
    // P ≈ W a/r = 5000 × 0.001/0.3
    ("rolling-resistance", "closed_form", 16.666666666666668),
    // N_r = W b/(L − μ h), μ = 0.9
    ("max-accel-reactions", "closed_form", 8008.163265306122),
    // a = μk g b/(L − μk h), ASSUMED b = 0.6, c = 0.25, h = 0.3 m, μk = 0.5
    ("mower", "assumed_geometry", 4.204285714285715),
    // a = (P − μk W)/(W/g), P = 50 N, W = 100 N, μk = 0.3
    ("block-friction", "closed_form", 1.9620000000000002),
    // Gillespie ch. 2: t = M V_L/F_L + M (V² − V_L²)/(2P), P = 90 kW, M = 1500 kg, r = 0.3 m,
    // launch at 3000 rpm in first (N₁ = 3.0 × 4.0): vdyn integrates a 61-point torque table of
    // P/ω, whose chords sit above P/ω, so it is held to 1e-3 (see PERFORMANCE_TOLERANCE).
    ("constant-power-0-100", "closed_form", 6.944083048153446),
    // V = √((T N η/r − f_r m g)/(½ρC_D A)), T = 250 N·m, N = 3, η = 0.9, r = 0.31 m, m = 1400 kg
    ("top-speed", "closed_form", 69.8334329727793),
    // min(μc/(sL − μh), μb/((1 − s)L + μh)), s = 0.8, μ = 0.8, b = 1.2, c = 1.5, h = 0.55 m
    ("brake-lockup", "closed_form", 0.6976744186046512),
    // X = M/(2C) ln(1 + C V₀²/F₀), C = ½·1.225·0.35·2.3, F₀ = 0.715 m g, V₀ = 120 km/h
    ("stopping-distance-drag", "closed_form", 77.21174452571861),
];

/// The relative tolerance of the one example that vdyn integrates in time over a tabulated
/// engine map (every other example is held to 1e-9).
const PERFORMANCE_TOLERANCE: (&str, f64) = ("constant-power-0-100", 1e-3);

#[test]
fn examples_match_values_computed_outside_vdyn() {
    let v = json(&["examples", "--json"]);
    let ex = v["examples"].as_array().expect("a list");
    assert_eq!(ex.len(), EXAMPLES_EXPECTED.len(), "an example without an expected value here");
    for (id, kind, want) in EXAMPLES_EXPECTED {
        let e = ex.iter().find(|e| e["id"] == id).unwrap_or_else(|| panic!("example {id} missing"));
        assert_eq!(e["book_kind"], kind, "{id}");
        let got = f(e, "vdyn");
        let tol = if id == PERFORMANCE_TOLERANCE.0 { PERFORMANCE_TOLERANCE.1 } else { 1e-9 };
        assert!((got - want).abs() <= tol * want.abs(), "{id}: vdyn {got}, expected {want}");
    }
    // The only printed number, to the lecture's three digits.
    let tip = ex.iter().find(|e| e["id"] == "tipping-0.510g").expect("tipping example");
    assert!((f(tip, "vdyn") - 0.510).abs() < 5e-4);
}

#[test]
fn examples_table_says_closed_form_where_the_book_prints_no_number() {
    let out = text(&["examples"]);
    // Twelve references are formulas, one (the 0.510 g tipping example) is printed: only that one
    // row may be labelled as the book's.
    let labels: Vec<&str> = out.lines().map(str::trim_start).collect();
    let book: Vec<&&str> = labels.iter().filter(|l| l.starts_with("book")).collect();
    assert_eq!(book.len(), 2, "{book:?}");
    assert!(book[0].starts_with("book (printed)") && book[0].contains("0.51 g"), "{book:?}");
    assert!(book[1].starts_with("book's answer") && book[1].contains("0.510 g"), "{book:?}");
    // The reference row follows each `vdyn …` row.
    let refs: Vec<&str> = labels.windows(2).filter(|w| w[0].starts_with("vdyn ")).map(|w| w[1]).collect();
    assert_eq!(refs.len(), 17, "{out}");
    assert_eq!(refs.iter().filter(|l| l.starts_with("closed form")).count(), 16, "{refs:?}");
    assert_eq!(labels.iter().filter(|l| l.starts_with("closed form (assumed geometry)")).count(), 1);
    assert_eq!(labels.iter().filter(|l| l.starts_with("lecture's formula")).count(), 12);
    assert_eq!(labels.iter().filter(|l| l.starts_with("Gillespie's formula")).count(), 4);
}

#[test]
fn every_subcommand_explains_itself() {
    let cases: [&[&str]; 5] = [
        &["loads", "--vehicle", "bmw-320i", "--grade", "5%", "--explain"],
        &["limits", "--vehicle", "bmw-320i", "--mu", "0.8", "--explain"],
        &[
            "wheel",
            "--mass",
            "10kg",
            "--radius",
            "0.3m",
            "--force",
            "30N",
            "--force-height",
            "0.6m",
            "--explain",
        ],
        &["friction", "--weight", "100N", "--pull", "50N", "--mu-s", "0.4", "--explain"],
        &["examples", "--explain"],
    ];
    for args in cases {
        let t = text(args);
        assert!(t.contains("Worked solution"), "{args:?}: {t}");
    }
    let t = text(&["loads", "--vehicle", "bmw-320i", "--grade", "5%", "--explain"]);
    assert!(t.contains("ΣFx") && t.contains("ΣTy") && t.contains("Gillespie eq. 2-3"), "{t}");
    let v = json(&["friction", "--weight", "100N", "--pull", "50N", "--mu-s", "0.4", "--explain", "--json"]);
    assert!(v["explanation"].as_array().is_some_and(|a| !a.is_empty()));
}

#[test]
fn gravity_flag_changes_weight_and_g_units() {
    let v = json(&[
        "loads",
        "--gravity",
        "10m/s^2",
        "--mass",
        "100kg",
        "--wheelbase",
        "2m",
        "--cg-to-front",
        "1m",
        "--json",
    ]);
    assert!(close(f(&v, "front_axle_n"), 500.0));
    let v =
        json(&["friction", "--gravity", "10", "--mass", "10kg", "--pull", "60N", "--mu-s", "0.5", "--json"]);
    assert!(close(f(&v, "accel_mps2"), 1.0));
}

#[test]
fn bad_inputs_fail_in_one_line() {
    fails_with(&["loads", "--wheelbase", "2.5m", "--cg-to-front", "1m"], &["mass"]);
    fails_with(
        &["loads", "--mass", "1000kg", "--wheelbase", "2.5m", "--cg-to-front", "1m", "--ax", "0.3g"],
        &["--cg-height"],
    );
    fails_with(&["loads", "--mass", "1000kg", "--wheel", "1,0", "--wheel", "-1,0"], &["--wheel", "three"]);
    fails_with(
        &["loads", "--mass", "1000kg", "--wheel", "1,0", "--wheel", "-1,0", "--wheel", "0,0"],
        &["collinear"],
    );
    fails_with(&["limits", "--vehicle", "bmw-320i", "--mu=-0.5"], &["--mu"]);
    fails_with(&["wheel", "--mass", "1kg", "--radius", "-1m"], &["--radius"]);
    fails_with(&["wheel", "--mass", "1kg", "--radius", "1m", "--mu-s", "0.2", "--mu-k", "0.5"], &["--mu-k"]);
    fails_with(&["friction", "--weight", "10kg", "--pull", "1N", "--mu-s", "0.3"], &["--weight"]);
}

#[test]
fn limits_and_wheel_in_imperial_units_equal_si() {
    let a = json(&[
        "limits",
        "--weight",
        "3000lbf",
        "--wheelbase",
        "100in",
        "--cg-to-front",
        "40in",
        "--cg-height",
        "20in",
        "--mu",
        "0.7",
        "--json",
    ]);
    let m = 3000.0 * LBF / G;
    let b = json(&[
        "limits",
        "--mass",
        &format!("{m}kg"),
        "--wheelbase",
        "2.54m",
        "--cg-to-front",
        "1.016m",
        "--cg-height",
        "0.508m",
        "--mu",
        "0.7",
        "--json",
    ]);
    for k in ["max_accel_rwd_g", "max_decel_front_brakes_g", "tip_decel_g"] {
        assert!(close(f(&a, k), f(&b, k)), "{k}");
    }
    assert!(close(
        f(&a["at_limits"]["max_accel_rwd"], "rear_axle_n"),
        f(&b["at_limits"]["max_accel_rwd"], "rear_axle_n")
    ));
    let a = json(&[
        "wheel",
        "--weight",
        "50lbf",
        "--radius",
        "10in",
        "--force",
        "5lbf",
        "--force-height",
        "20in",
        "--json",
    ]);
    let b = json(&[
        "wheel",
        "--weight",
        &format!("{}N", 50.0 * LBF),
        "--radius",
        "0.254m",
        "--force",
        &format!("{}N", 5.0 * LBF),
        "--force-height",
        "0.508m",
        "--json",
    ]);
    assert!(close(f(&a, "friction_n"), f(&b, "friction_n")));
    assert!(close(f(&a, "friction_n"), 5.0 * LBF / 3.0));
}

#[test]
fn wheel_slip_boundary_exactly_at_tan_alpha_equals_three_mu() {
    // A 75 % incline is exactly tan α = 0.75 = 3 × 0.25.
    let base = ["wheel", "--mass", "2kg", "--radius", "0.1m", "--mu-s", "0.25", "--json"];
    let v = json(&[&base[..], &["--incline", "75%"]].concat());
    assert_eq!(v["rolls_without_slip"], true);
    assert!(close(f(&v, "required_mu"), 0.25));
    let v = json(&[&base[..], &["--incline", "75.01%"]].concat());
    assert_eq!(v["rolls_without_slip"], false);
}

#[test]
fn driven_wheel_that_spins_has_forward_kinetic_friction() {
    // Disk, 20 kg, R = 0.3 m, drive torque 60 N·m on level ground: rolling would need
    // F = 2T/(3R) = 133.3 N > μs N = 0.5 × 196.2 N, so it spins: F = +μk N, ẍ = μk g.
    let v = json(&[
        "wheel", "--mass", "20kg", "--radius", "0.3m", "--torque", "60N*m", "--mu-s", "0.5", "--mu-k", "0.4",
        "--json",
    ]);
    assert_eq!(v["rolls_without_slip"], false);
    assert!(close(f(&v, "friction_n"), 0.4 * 20.0 * G));
    assert!(close(f(&v, "accel_mps2"), 0.4 * G));
    let j = 0.5 * 20.0 * 0.09;
    assert!(close(f(&v, "angular_accel_radps2"), (60.0 - 0.4 * 20.0 * G * 0.3) / j));
    assert!(f(&v, "r_theta_m") > f(&v, "x_m"), "wheelspin: Rθ > x");
}

#[test]
fn negative_values_with_a_space_and_wheel_lift_off() {
    let v = json(&[
        "loads",
        "--mass",
        "1000kg",
        "--cg-to-front",
        "1m",
        "--cg-to-rear",
        "1.5m",
        "--cg-height",
        "0.5m",
        "--ax",
        "-0.3g",
        "--json",
    ]);
    assert!(close(f(&v, "front_axle_n"), (1000.0 * G * 1.5 + 1000.0 * 0.3 * G * 0.5) / 2.5));
    // CG outside the triangle of three wheels: flagged.
    let v = json(&[
        "loads", "--weight", "1000N", "--wheel", "1,-0.6", "--wheel", "-1,-0.1", "--wheel", "-1,-1.1",
        "--json",
    ]);
    assert_eq!(v["lift_off"].as_array().map(Vec::len), Some(1));
    let t = text(&[
        "loads", "--weight", "1000N", "--wheel", "1,-0.6", "--wheel", "-1,-0.1", "--wheel", "-1,-1.1",
    ]);
    assert!(t.contains("LIFT-OFF"), "{t}");
}

#[test]
fn loads_with_wheels_refuses_the_hitch_and_two_axles_refuse_ay() {
    let wheels =
        ["loads", "--vehicle", "bmw-320i", "--wheel", "1,0", "--wheel", "-1,0.5", "--wheel", "-1,-0.5"];
    let why = "hitch loads do not apply with --wheel";
    for (extra, opt) in [
        (&["--hitch-x", "500N"][..], "--hitch-x"),
        (&["--hitch-z", "500N"][..], "--hitch-z"),
        (&["--hitch-height", "0.4m"][..], "--hitch-height"),
        (&["--hitch-behind-rear", "0.4m"][..], "--hitch-behind-rear"),
    ] {
        fails_with(&[&wheels[..], extra].concat(), &[opt, why]);
    }
    // Explicit zeros are harmless: the level static loads, W/2 ahead and W/4 on each rear wheel.
    let v = json(&[&wheels[..], &["--grade", "0deg", "--ax", "0g", "--hitch-x", "0N", "--json"]].concat());
    let n = v["wheel_loads_n"].as_array().unwrap();
    assert!(close(n[0].as_f64().unwrap(), 2.0 * n[1].as_f64().unwrap()));
    // A lateral acceleration needs the track, which two axles do not have.
    fails_with(&["loads", "--vehicle", "bmw-320i", "--ay", "0.3g"], &["--ay", "0.3g", "--wheel"]);
    // The CG height is needed once anything moves the resultant; the drag needs its height.
    let bare = ["loads", "--mass", "900kg", "--wheel", "1,0", "--wheel", "-1,0.5", "--wheel", "-1,-0.5"];
    for extra in [
        &["--ay", "0.2g"][..],
        &["--ax", "1m/s^2"],
        &["--grade", "3deg"],
        &["--drag", "100N", "--drag-height", "1m"],
    ] {
        fails_with(&[&bare[..], extra].concat(), &["--cg-height", "cg_height"]);
    }
    fails_with(
        &[&bare[..], &["--cg-height", "0.5m", "--drag", "100N"]].concat(),
        &["--drag-height", "required"],
    );
    fails_with(&[&bare[..], &["--cg-height", "0.5m", "--ay", "3kg"]].concat(), &["--ay", "3kg"]);
    fails_with(&["loads", "--wheel", "1,0", "--wheel", "-1,0.5", "--wheel", "-1,-0.5"], &["mass", "--mass"]);
}

#[test]
fn a_vehicle_without_mass_is_told_which_flag_or_key_supplies_it() {
    // The semi-trailer truck preset has no mass: each subcommand names its own flags and the file key.
    for cmd in [
        &["limits", "--vehicle", "semi-trailer-truck", "--mu", "0.8"][..],
        &["loads", "--vehicle", "semi-trailer-truck"],
    ] {
        fails_with(cmd, &["semi-trailer-truck", "--mass", "--weight", "`mass`"]);
    }
    fails_with(
        &["limits", "--mass", "1t", "--wheelbase", "2.5m", "--cg-to-front", "1m", "--mu", "0.8"],
        &["--cg-height", "`cg_height`"],
    );
    // `tire check` has no --mass: the library's message names the key alone.
    let tir = std::fs::read_dir(crate::util::repo().join("data/tires"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.extension().is_some_and(|x| x == "tir"))
        .unwrap();
    let out =
        vdyn().args(["tire", "check"]).arg(&tir).args(["--vehicle", "semi-trailer-truck"]).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("`mass`") && !err.contains("--mass"), "{err}");
}

/// The loads of `vdyn loads --wheel ...` as numbers (a null, a tipped body, panics).
fn wheel_numbers(v: &Value) -> Vec<f64> {
    v["wheel_loads_n"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(8))]

    /// A symmetric rectangle on a grade, accelerating, against drag and cornering: Gillespie's
    /// eqs. 2-3/2-4 (written out here) split left and right, and the equal-stiffness plane moves
    /// m a_y h/(2t) from each right wheel to the left wheel of its axle (so each axle carries
    /// N_left − N_right = m a_y h/t). The two-axle `loads` gives the same axle sums.
    #[test]
    fn rectangle_is_the_two_axle_loads_split_with_lateral_transfer(
        b in 0.9..1.6f64, c in 1.0..1.8f64, t in 1.3..1.7f64, h in 0.3..0.6f64, deg in -6.0..6.0f64,
        axg in -0.3..0.3f64, ayg in -0.3..0.3f64, drag in 0.0..600.0f64, ha in 0.4..1.0f64,
    ) {
        let m = 1300.0;
        let w = m * G;
        let (b_, c_, t_, h_, deg_, ax_, ay_, d_, ha_) = (
            format!("{b}m"), format!("{c}m"), format!("{t}m"), format!("{h}m"), format!("{deg}deg"),
            format!("{axg}g"), format!("{ayg}g"), format!("{drag}N"), format!("{ha}m"),
        );
        let common = ["loads", "--mass", "1300kg", "--cg-height", &h_, "--grade", &deg_, "--ax", &ax_,
            "--drag", &d_, "--drag-height", &ha_];
        let (fl, fr, rl, rr) = (
            format!("--wheel={b},{}", -t / 2.0), format!("--wheel={b},{}", t / 2.0),
            format!("--wheel={},{}", -c, -t / 2.0), format!("--wheel={},{}", -c, t / 2.0),
        );
        let v = json(&[&common[..], &[&fl, &fr, &rl, &rr, "--ay", &ay_, "--json"]].concat());
        let th = deg.to_radians();
        let l = b + c;
        let wf = (w * c * th.cos() - m * axg * G * h - drag * ha - w * h * th.sin()) / l;
        let wr = w * th.cos() - wf;
        let dn = m * ayg * G * h / (2.0 * t);
        let n = wheel_numbers(&v);
        for (got, want) in n.iter().zip([wf / 2.0 + dn, wf / 2.0 - dn, wr / 2.0 + dn, wr / 2.0 - dn]) {
            prop_assert!(close(*got, want), "{n:?}: {got} vs {want}");
        }
        prop_assert_eq!(&v["law"], "equal_stiffness");
        prop_assert!(close(f(&v, "lateral_force_n"), m * ayg * G));
        // Against the two-axle subcommand's own output for the same case.
        let two = json(&[&common[..], &["--cg-to-front", &b_, "--cg-to-rear", &c_, "--json"]].concat());
        prop_assert!(close(n[0] + n[1], f(&two, "front_axle_n")) && close(n[2] + n[3], f(&two, "rear_axle_n")));
        prop_assert!(close(f(&v, "tractive_force_n"), f(&two, "tractive_force_n")));
        let _ = t_;
    }

    /// The lecture's three-wheeler (front wheel at (l₁, −e), rear at (−l₂, ±d − e)) accelerating
    /// and cornering on level ground: F_F = (W l₂ − m a_x h)/L, F_RR − F_LR = (e W − m a_y h)/d.
    #[test]
    fn three_wheeler_accelerating_and_cornering(
        l1 in 0.8..1.4f64, l2 in 0.6..1.0f64, d in 0.5..0.7f64, e in -0.05..0.05f64, h in 0.3..0.6f64,
        axg in -0.2..0.2f64, ayg in -0.15..0.15f64,
    ) {
        let m = 400.0;
        let w = m * G;
        let args = [
            "loads".to_string(), "--mass".into(), "400kg".into(), format!("--cg-height={h}m"),
            format!("--ax={axg}g"), format!("--ay={ayg}g"), format!("--wheel={l1},{}", -e),
            format!("--wheel={},{}", -l2, d - e), format!("--wheel={},{}", -l2, -d - e), "--json".into(),
        ];
        let v = json(&args);
        let l = l1 + l2;
        let ff = (w * l2 - m * axg * G * h) / l;
        let diff = (e * w - m * ayg * G * h) / d;
        let want = [ff, (w - ff + diff) / 2.0, (w - ff - diff) / 2.0];
        let n = wheel_numbers(&v);
        for (got, want) in n.iter().zip(want) {
            prop_assert!(close(*got, want), "{n:?} vs {want}");
        }
        prop_assert_eq!(&v["statically_determinate"], true);
    }
}

#[test]
fn wheel_loads_tip_at_the_closed_form_thresholds() {
    // Rectangle b = 1.2 m, c = 1.5 m, t = 1.5 m, h = 0.6 m: sideways at |a_y|/g = (t/2)/h = 1.25,
    // backwards at a_x/g = c/h = 2.5, forwards at −b/h = −2, uphill at atan(c/h).
    let base = [
        "loads",
        "--mass",
        "1000kg",
        "--cg-height",
        "60cm",
        "--wheel",
        "1.2,-0.75",
        "--wheel",
        "1.2,0.75",
        "--wheel=-1.5,-0.75",
        "--wheel=-1.5,0.75",
    ];
    let tipped = |extra: &[&str]| {
        let v = json(&[&base[..], extra, &["--json"]].concat());
        assert_eq!(v["tips"], true, "{v}");
        assert!(v["wheel_loads_n"].as_array().unwrap().iter().all(Value::is_null), "{v}");
        v
    };
    let v = tipped(&["--ay", "1.3g"]);
    assert!((f(&v, "tip_lateral_accel_g") - 1.25).abs() < 1e-9, "{v}");
    assert!((f(&v, "tip_lateral_accel_mps2") - 1.25 * G).abs() < 1e-8);
    // The plane law would pull the lighter rear axle's inner (right) wheel.
    assert_eq!(v["lift_off"], serde_json::json!([3]), "{v}");
    assert!(v["tip_accel_g"].is_null() && v["tip_grade_deg"].is_null());
    let v = tipped(&["--ay=-14m/s^2"]);
    assert!((f(&v, "tip_lateral_accel_g") + 1.25).abs() < 1e-9, "{v}");
    let v = tipped(&["--ax", "2.6g"]);
    assert!((f(&v, "tip_accel_g") - 2.5).abs() < 1e-9, "{v}");
    let v = tipped(&["--ax=-2.1g"]);
    assert!((f(&v, "tip_accel_g") + 2.0).abs() < 1e-9, "{v}");
    let v = tipped(&["--grade", "70deg"]);
    assert!((f(&v, "tip_grade_deg") - (1.5f64 / 0.6).atan().to_degrees()).abs() < 1e-9, "{v}");
    // Just inside the lateral threshold it stands; the inner (right) wheels, all at y = t/2, carry
    // what ΣTx leaves them: W/2 − m a_y h/t = (W/2)(1 − (a_y/g)/1.25).
    let v = json(&[&base[..], &["--ay", "1.24g", "--json"]].concat());
    assert_eq!(v["tips"], false);
    let n = wheel_numbers(&v);
    let w = 1000.0 * G;
    assert!(close(n[1] + n[3], w / 2.0 * (1.0 - 1.24 / 1.25)), "{n:?}");
    // The table says where it tips and names the unit.
    let t = text(&[&base[..], &["--ay", "1.3g"]].concat());
    assert!(t.contains("lifts off") && t.contains("tipping begins at a_y") && t.contains("1.25 g"), "{t}");
    assert!(t.contains("outside the support polygon"), "{t}");
}

#[test]
fn wheel_loads_take_units_and_explain() {
    let wheels =
        ["--wheel", "45in,-29in", "--wheel", "45in,29in", "--wheel=-63in,-29in", "--wheel=-63in,29in"];
    let imperial = json(
        &[
            &[
                "loads",
                "--weight",
                "3300lbf",
                "--cg-height",
                "21in",
                "--ay",
                "0.4g",
                "--ax=-8ft/s^2",
                "--json",
            ][..],
            &wheels[..],
        ]
        .concat(),
    );
    let si = json(&[
        "loads",
        "--mass",
        &format!("{}kg", 3300.0 * LBF / G),
        "--cg-height",
        "0.5334m",
        "--ay",
        "3.924m/s^2",
        "--ax=-2.4384m/s^2",
        "--wheel",
        "1.143,-0.7366",
        "--wheel",
        "1.143,0.7366",
        "--wheel=-1.6002,-0.7366",
        "--wheel=-1.6002,0.7366",
        "--json",
    ]);
    for (a, b) in wheel_numbers(&imperial).iter().zip(wheel_numbers(&si)) {
        assert!(close(*a, b), "{a} vs {b}");
    }
    let t = text(
        &[
            &["loads", "--weight", "3300lbf", "--cg-height", "21in", "--ay", "0.4g", "--explain"][..],
            &wheels[..],
        ]
        .concat(),
    );
    assert!(t.contains("Σ Nᵢ yᵢ = −h m a_y") && t.contains("Resultant"), "{t}");
}

#[test]
fn wheel_slip_note_follows_the_sign_of_x_minus_r_theta() {
    // Pulled at the top of the rim with little friction: the rim outruns the centre, x < Rθ.
    let spin = [
        "wheel",
        "--weight",
        "100",
        "--radius",
        "0.3",
        "--force",
        "30",
        "--force-height",
        "0.6",
        "--mu-s",
        "0.05",
    ];
    let v = json(&[&spin[..], &["--json"]].concat());
    assert!(f(&v, "x_m") < f(&v, "r_theta_m"), "{v}");
    for extra in [&[][..], &["--explain"][..]] {
        let out = text(&[&spin[..], extra].concat());
        assert!(out.contains("x < Rθ: wheelspin"), "{out}");
        assert!(!out.contains("x > Rθ"), "{out}");
    }
    // Down a steep slope with little friction: the centre outruns the spin, x > Rθ.
    let skid = ["wheel", "--mass", "4kg", "--radius", "0.25m", "--incline", "45deg", "--mu-s", "0.1"];
    for extra in [&[][..], &["--explain"][..]] {
        let out = text(&[&skid[..], extra].concat());
        assert!(out.contains("x > Rθ: skidding"), "{out}");
        assert!(!out.contains("x < Rθ"), "{out}");
    }
}

#[test]
fn wheel_rolling_resistance_length_and_time_are_checked() {
    let base = ["wheel", "--weight", "2000N", "--radius", "0.3m"];
    fails_with(
        &[&base[..], &["--rolling-resistance-length", "-1mm"]].concat(),
        &["--rolling-resistance-length", "must be ≥ 0"],
    );
    fails_with(
        &[&base[..], &["--rolling-resistance-length", "0.3m"]].concat(),
        &["--rolling-resistance-length", "not smaller than the radius"],
    );
    // 0.05 m > 0.1 R = 0.03 m: answered, but flagged.
    let v = json(&[&base[..], &["--rolling-resistance-length", "5cm", "--json"]].concat());
    let w = v["warnings"].as_array().unwrap();
    assert_eq!(w.len(), 1, "{v}");
    assert!(w[0].as_str().unwrap().contains("a ≪ r"), "{v}");
    let out = text(&[&base[..], &["--rolling-resistance-length", "5cm"]].concat());
    assert!(out.contains("warning:"), "{out}");
    // 2 mm ≪ 0.3 m: clean.
    let v = json(&[&base[..], &["--rolling-resistance-length", "2mm", "--json"]].concat());
    assert_eq!(v["warnings"].as_array().unwrap().len(), 0, "{v}");
    fails_with(&[&base[..], &["--time", "-1"]].concat(), &["--time must be > 0", "-1"]);
    fails_with(&[&base[..], &["--time", "0s"]].concat(), &["--time must be > 0"]);
}

#[test]
fn angle_range_errors_share_one_wording() {
    let bare = "--grade: -10 rad (-572.958 deg) is outside -90 deg..90 deg (a bare number is in radians; write `-10deg` or `-10%`)";
    fails_with(&["loads", "--vehicle", "bmw-320i", "--grade", "-10"], &[bare]);
    fails_with(&["limits", "--vehicle", "bmw-320i", "--mu", "0.8", "--grade", "-10"], &[bare]);
    fails_with(
        &["wheel", "--mass", "1kg", "--radius", "0.3m", "--incline", "90deg"],
        &["--incline: `90deg`", "(90 deg) is outside -90 deg..90 deg", "a bare number is in radians"],
    );
    let out =
        vdyn().args(["wheel", "--mass", "1kg", "--radius", "0.3m", "--incline", "90deg"]).output().unwrap();
    assert!(!String::from_utf8_lossy(&out.stderr).contains("`incline`"));
}

#[test]
fn wheel_help_says_how_the_pull_acts_on_an_incline() {
    let help = text(&["wheel", "--help"]).split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(help.contains("on level ground it is the horizontal"), "{help}");
    assert!(help.contains("on an incline it acts along the slope"), "{help}");
}

#[test]
fn friction_explain_uses_one_minus_sign() {
    for pull in ["50N", "100N", "150N"] {
        let out = text(&[
            "friction",
            "--weight",
            "200N",
            "--pull",
            pull,
            "--mu-s",
            "0.5",
            "--mu-k",
            "0.4",
            "--explain",
        ]);
        let line = out.lines().find(|l| l.contains("|P|")).expect("the friction line");
        assert!(line.contains('-'), "{line}");
        assert!(!line.contains('−'), "mixed minus signs: {line}");
    }
}

#[test]
fn wheel_with_a_drive_torque_reports_the_no_slip_band() {
    // Uniform disc, m = 5 kg, R = 0.2 m, T = 4 N·m in the rolling sense (down the slope), μs = 0.2.
    // m ẍ = m g sin α + F, (m R²/2) ẍ/R = T − F R ⇒ F = 2T/(3R) − m g sin α/3; no slip while
    // |F| ≤ μs m g cos α. The edges solve A sin α ∓ D cos α = C (A = m g/3, D = μs m g,
    // C = 2T/(3R)): α = asin(C/√(A² + D²)) ∓ atan(D/A), about 13.4° and 75.3°.
    let (m, r, t, mu) = (5.0, 0.2, 4.0, 0.2);
    let (a, d, c) = (m * G / 3.0, mu * m * G, 2.0 * t / (3.0 * r));
    let (s, delta) = ((c / a.hypot(d)).asin(), (d / a).atan());
    let (lo, hi) = ((s - delta).to_degrees(), (s + delta).to_degrees());
    let args =
        ["wheel", "--mass", "5kg", "--radius", "0.2m", "--mu-s", "0.2", "--incline", "40deg", "--json"];
    let v = json(&[&args[..], &["--torque", "4"]].concat());
    assert!((f(&v, "min_incline_no_slip_deg") - lo).abs() < 1e-6, "{v}");
    assert!((f(&v, "max_incline_no_slip_deg") - hi).abs() < 1e-6, "{v}");
    assert!((lo - 13.4).abs() < 0.05 && (hi - 75.3).abs() < 0.05);
    // The same wheel just outside and inside the band.
    for (deg, rolls) in [(13.0, false), (14.0, true), (75.0, true), (75.5, false)] {
        let incline = format!("{deg}deg");
        let v = json(&[
            "wheel",
            "--mass",
            "5kg",
            "--radius",
            "0.2m",
            "--mu-s",
            "0.2",
            "--torque",
            "4",
            "--incline",
            &incline,
            "--json",
        ]);
        assert_eq!(v["rolls_without_slip"], rolls, "{deg}: {v}");
    }
    // Reversed: F = −2T/(3R) − m g sin α/3 exceeds μs m g cos α on every incline in [0°, 90°).
    let v = json(&[&args[..], &["--torque=-4"]].concat());
    assert!(v["min_incline_no_slip_deg"].is_null() && v["max_incline_no_slip_deg"].is_null(), "{v}");
    let t = text(&["wheel", "--mass", "5kg", "--radius", "0.2m", "--mu-s", "0.2", "--torque", "4"]);
    assert!(
        t.contains("gentlest incline without slip") && t.contains("steepest incline without slip"),
        "{t}"
    );
}

/// At rest the load transfer is exactly zero, not the round-off of two solved loads (issue 13,
/// item 16: `load transfer to rear 9.09495e-13 N`).
#[test]
fn at_rest_the_load_transfer_is_zero() {
    let v = json(&[
        "loads",
        "--weight",
        "15000N",
        "--wheelbase",
        "2.7m",
        "--cg-to-front",
        "1.2m",
        "--cg-height",
        "0.6m",
        "--json",
    ]);
    assert_eq!(v["load_transfer_to_front_n"], 0.0);
    assert_eq!(v["load_transfer_to_rear_n"], 0.0);
    // W c/L with c = 2.7 − 1.2 = 1.5 m.
    assert!((v["front_axle_n"].as_f64().unwrap() - 15000.0 * 1.5 / 2.7).abs() < 1e-9);
}
