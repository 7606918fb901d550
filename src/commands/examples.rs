//! `vdyn examples`: every worked example and practice problem of the lecture (ME5670 lecture
//! 1–2) that has enough data, solved by vdyn's engine and compared with the book's answer.
//!
//! Where the lecture prints a number (the 0.510 g tipping example) vdyn is compared with it to
//! the printed precision. Where it gives only a closed form, the example supplies illustrative
//! numbers (stated in `inputs`) and compares with the closed form evaluated independently.

use super::friction::explain_block;
use super::statics_common::{Explain, emit, explain_planar};
use super::wheel::explain_wheel;
use crate::args::GravityArg;
use crate::output::{Table, fmt_num};
use anyhow::Result;
use clap::Args;
use serde::Serialize;
use vdyn::statics::{
    AxleLoadCase, Contact, ContactLaw, FrictionBlock, Grade, LimitCase, PlanarProblem, RollingBody,
    WheelLoadCase, axle_loads, limits, pull_block, roll, wheel_loads,
};

/// The worked solution of a planar problem.
fn planar_worked(p: &PlanarProblem) -> Explain {
    let mut e = Explain::default();
    match p.solve() {
        Ok(s) => explain_planar(&mut e, p, &s, &["f", "r"]),
        Err(err) => {
            e.line(err.to_string());
        }
    }
    e
}

/// A two-axle planar problem with the given contact laws and acceleration unknown
/// (`tip`: with a lumped tractive force).
#[allow(clippy::too_many_arguments, reason = "mirrors the problem's inputs")]
fn two_axle(
    m: f64,
    g: f64,
    b: f64,
    c: f64,
    h: f64,
    grade: Grade,
    front: ContactLaw,
    rear: ContactLaw,
) -> PlanarProblem {
    let tip = matches!(front, ContactLaw::LiftedOff) || matches!(rear, ContactLaw::LiftedOff);
    PlanarProblem {
        mass: m,
        gravity: g,
        grade,
        cg_height: h,
        contacts: vec![Contact { x: b, law: front }, Contact { x: -c, law: rear }],
        loads: vec![],
        accel: None,
        lumped_traction: tip,
    }
}

fn wheel_worked(b: &RollingBody, s: &vdyn::statics::WheelSolution) -> Explain {
    let mut e = Explain::default();
    explain_wheel(&mut e, b, s);
    e
}

/// The long `--help` text (set on the subcommand in `main`, where clap reads it).
pub const LONG_ABOUT: &str = "Every worked example and practice problem of the lecture with enough data, \
and four straight-line performance problems of Gillespie ch. 2-4 (constant-power acceleration, top \
speed, brake lock-up, stopping distance with drag), solved by vdyn: the inputs, vdyn's answer, the reference and whether they agree. The reference \
is labelled by `book_kind`: `printed` only where the lecture prints a number (the 0.510 g tipping \
example); `closed_form` where vdyn evaluates the lecture's (or the chapter's) formula with the stated illustrative \
inputs (the lecture prints no number: this checks the solver against the formula, not against the \
book); `assumed_geometry` for the mower. The lawn-mower problem's figure is \
missing from the notes, so its geometry is an assumption stated in its inputs.";

/// Arguments of `vdyn examples`.
#[derive(Debug, Args)]
pub struct ExamplesArgs {
    /// Print the explanation of every example (what the book does, which contact laws vdyn uses).
    #[arg(long)]
    explain: bool,
    /// Print JSON (a list `examples` of objects) instead of a table.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    gravity: GravityArg,
}

/// One example.
#[derive(Debug, Serialize)]
pub struct Example {
    /// Short identifier.
    pub id: &'static str,
    /// What is asked.
    pub title: &'static str,
    /// Where it is in the lecture (slide title).
    pub source: &'static str,
    /// The inputs, with units (illustrative where the lecture gives none).
    pub inputs: Vec<String>,
    /// The quantity compared.
    pub quantity: &'static str,
    /// Its unit.
    pub unit: &'static str,
    /// vdyn's answer (from the general solver).
    pub vdyn: f64,
    /// The book's answer: the printed value, or its closed form evaluated.
    pub book: f64,
    /// The book's answer as the book gives it.
    pub book_text: String,
    /// Where `book` comes from: `printed` (a number printed in the lecture), `closed_form` (vdyn
    /// evaluates the lecture's formula with the stated illustrative inputs — not an independent
    /// number) or `assumed_geometry` (the lecture's formula with geometry vdyn assumed because the
    /// figure is missing).
    pub book_kind: &'static str,
    /// Other outputs of vdyn for this example.
    pub details: Vec<(String, f64, &'static str)>,
    /// Whether vdyn agrees with the book (to the printed digits, or to 1e-9 relative).
    pub agree: bool,
    /// How vdyn solved it.
    pub method: &'static str,
    /// The worked solution (printed with `--explain`).
    #[serde(skip)]
    pub worked: Explain,
}

fn closed(vdyn: f64, book: f64) -> bool {
    (vdyn - book).abs() <= 1e-9 * book.abs().max(1e-12)
}

#[derive(Serialize)]
struct Report<'a> {
    examples: &'a [Example],
    all_agree: bool,
}

/// The three-wheeler worked as in the lecture: moments about the rear axle, the centreline and
/// the front wheel's transverse axis.
/// The loads of a case that stands (the examples never tip), as numbers.
struct Standing {
    front_axle_n: f64,
    rear_axle_n: f64,
    load_transfer_to_rear_n: f64,
}

fn standing(r: vdyn::statics::AxleLoads) -> Standing {
    let n = |x: Option<f64>| x.unwrap_or(f64::NAN);
    Standing {
        front_axle_n: n(r.front_axle_n),
        rear_axle_n: n(r.rear_axle_n),
        load_transfer_to_rear_n: n(r.load_transfer_to_rear_n),
    }
}

fn three_worked(w: f64, l1: f64, l2: f64, d: f64, e: f64, n: &[f64]) -> Explain {
    let l = l1 + l2;
    let mut x = Explain::default();
    x.line(format!("W = {w} N, l1 = {l1} m, l2 = {l2} m, L = {l} m, d = {d} m, e = {e} m"));
    x.line(format!(
        "ΣT about R-R (rear axle) = 0: F_F L − W l2 = 0 ⇒ F_F = l2/L W = {l2}/{l} × {w} = {} N",
        crate::output::fmt_num(n[0])
    ));
    x.line(format!(
        "ΣT about C-C (centreline) = 0: W e + F_LR d − F_RR d = 0 ⇒ F_RR − F_LR = e/d W = {} N",
        crate::output::fmt_num(e / d * w)
    ));
    x.line(format!(
        "ΣT about F-F (front wheel) = 0: W l1 − (F_RR + F_LR) L = 0 ⇒ F_RR + F_LR = l1/L W = {} N",
        crate::output::fmt_num(l1 / l * w)
    ));
    x.line(format!(
        "⇒ F_RR = (e/d + l1/L) W/2 = {} N, F_LR = (l1/L − e/d) W/2 = {} N",
        crate::output::fmt_num(n[1]),
        crate::output::fmt_num(n[2])
    ));
    x.line("vdyn solves ΣFz, ΣTx, ΣTy for the three contacts as one 3×3 system; the numbers above are its output.");
    x
}

/// Builds all examples. `g` is the tool's gravity constant.
pub fn all(g: f64) -> Result<Vec<Example>> {
    let mut out = Vec::new();
    let (m, b, c, h) = (1500.0, 1.2, 1.5, 0.55);
    let w = m * g;
    let l = b + c;
    let car = || {
        vec![
            format!("m = {m} kg"),
            format!("b (front axle to CG) = {b} m"),
            format!("c (CG to rear axle) = {c} m"),
            format!("h = {h} m"),
        ]
    };

    // 1. Static loads on level ground.
    let r = standing(axle_loads(&AxleLoadCase::at_rest(m, g, b, c, h))?);
    out.push(Example {
        id: "static-loads",
        title: "Static axle loads on level ground",
        source: "Axle Load under Different Conditions, 1 (W_fs = W c/L, W_rs = W b/L)",
        inputs: car(),
        quantity: "front_axle_n",
        unit: "N",
        vdyn: r.front_axle_n,
        book: w * c / l,
        book_text: "W_fs = W c/L".into(),
        book_kind: "closed_form",
        details: vec![
            ("rear_axle_n".into(), r.rear_axle_n, "N"),
            ("closed form rear W b/L".into(), w * b / l, "N"),
        ],
        agree: closed(r.front_axle_n, w * c / l) && closed(r.rear_axle_n, w * b / l),
        method: "planar solver: two free-rolling contacts, a_x = 0",
        worked: planar_worked(&AxleLoadCase::at_rest(m, g, b, c, h).problem()),
    });

    // 2. Loads on a grade, small-angle form.
    let theta = 0.06f64.atan();
    let mut case = AxleLoadCase::at_rest(m, g, b, c, h);
    case.grade = Grade::small_angle(theta);
    let r = standing(axle_loads(&case)?);
    let book = w * (c / l - h / l * theta);
    out.push(Example {
        id: "grade-loads",
        title: "Axle loads on a 6 % grade (small-angle approximation)",
        source: "Axle Load under Different Conditions, 2 (W_f = W (c/L − h/L Θ))",
        inputs: [car(), vec!["grade 6 % (Θ = atan 0.06), --small-angle".into()]].concat(),
        quantity: "front_axle_n",
        unit: "N",
        vdyn: r.front_axle_n,
        book,
        book_text: "W_f = W_fs − W (h/L) Θ".into(),
        book_kind: "closed_form",
        details: vec![
            ("rear_axle_n".into(), r.rear_axle_n, "N"),
            ("load transfer to rear".into(), r.load_transfer_to_rear_n, "N"),
        ],
        agree: closed(r.front_axle_n, book) && closed(r.rear_axle_n, w * (b / l + h / l * theta)),
        method: "planar solver with sin Θ ≈ Θ, cos Θ ≈ 1",
        worked: planar_worked(&case.problem()),
    });

    // 3. The 1-DOF reduction: RWD at the friction limit.
    let mu = 0.8;
    let lim = limits(&LimitCase::level(m, g, b, c, h, mu))?;
    let rwd = lim.at_limits.max_accel_rwd;
    let book = (c - mu * h) / (l - mu * h) * w;
    out.push(Example {
        id: "one-dof-reduction",
        title: "6-DOF reduced to 1-DOF: normal loads with the rear wheels at μ",
        source: "Equation of Motion, Solution (W_f = (l2 − μh)/(L − μh) W, W_r = l1/(L − μh) W)",
        inputs: [car(), vec![format!("μ = {mu}"), "l1 = b, l2 = c".into()]].concat(),
        quantity: "front_axle_n",
        unit: "N",
        vdyn: rwd.front_axle_n,
        book,
        book_text: "W_f = (l2 − μh)/(L − μh) W".into(),
        book_kind: "closed_form",
        details: vec![
            ("rear_axle_n".into(), rwd.rear_axle_n, "N"),
            ("closed form W_r = l1/(L − μh) W".into(), b / (l - mu * h) * w, "N"),
            ("a_x".into(), rwd.accel_mps2, "m/s^2"),
        ],
        agree: closed(rwd.front_axle_n, book) && closed(rwd.rear_axle_n, b / (l - mu * h) * w),
        method: "planar solver: front free-rolling, rear F = μN, a_x unknown",
        worked: planar_worked(&two_axle(
            m,
            g,
            b,
            c,
            h,
            Grade::level(),
            ContactLaw::FreeRolling,
            ContactLaw::Proportional { coefficient: mu },
        )),
    });

    // 4. Three-wheeler.
    let (w3, l1, l2, d, e) = (3000.0, 1.0, 0.8, 0.6, 0.05);
    let r = wheel_loads(&WheelLoadCase::at_rest(w3 / g, g, vec![(l1, -e), (-l2, d - e), (-l2, -d - e)]))?;
    let loads: Vec<f64> = r.wheel_loads_n.iter().map(|n| n.unwrap_or(f64::NAN)).collect();
    let ll = l1 + l2;
    let frr = (e / d + l1 / ll) * w3 / 2.0;
    out.push(Example {
        id: "three-wheeler",
        title: "Static weight distribution of a three-wheeled vehicle",
        source: "Example: three-wheeled vehicle (F_F = l2/L W, F_RR = (e/d + l1/L) W/2, F_LR = (l1/L − e/d) W/2)",
        inputs: vec![
            format!("W = {w3} N"),
            format!("l1 (front wheel to CG) = {l1} m"),
            format!("l2 (CG to rear axle) = {l2} m"),
            format!("d (half rear track) = {d} m"),
            format!("e (CG right of centreline) = {e} m"),
        ],
        quantity: "F_RR (rear right)",
        unit: "N",
        vdyn: loads[1],
        book: frr,
        book_text: "F_RR = (e/d + l1/L) W/2".into(),
        book_kind: "closed_form",
        details: vec![
            ("F_F".into(), loads[0], "N"),
            ("F_LR".into(), loads[2], "N"),
            ("closed form F_F = l2/L W".into(), l2 / ll * w3, "N"),
        ],
        agree: closed(loads[1], frr)
            && closed(loads[0], l2 / ll * w3)
            && closed(loads[2], (l1 / ll - e / d) * w3 / 2.0),
        method: "3-D static loads on three contacts (determinate)",
        worked: three_worked(w3, l1, l2, d, e, &loads),
    });

    // 5. Tipping at 0.510 g.
    let inch = 0.0254;
    let lim = limits(
        &LimitCase::level(1000.0, g, 25.0 * inch, 40.0 * inch, 36.0 * inch, 1.0)
            .on_grade(Grade::exact(-10f64.to_radians())),
    )?;
    let tip = lim.tip_decel_g.unwrap_or(f64::NAN);
    out.push(Example {
        id: "tipping-0.510g",
        title: "Deceleration that tips the vehicle about the front wheel A (10° downhill)",
        source: "Example: tipping about the front wheel; mg(25 cos 10° − 36 sin 10°) = ma (36)",
        inputs: vec![
            "front wheel A to CG = 25 in (along the road)".into(),
            "CG height = 36 in".into(),
            "grade −10° (facing downhill)".into(),
            "rear axle position: not needed (40 in assumed)".into(),
        ],
        quantity: "tip_decel_g",
        unit: "g",
        vdyn: tip,
        book: 0.510,
        book_text: "a = 0.510 g".into(),
        book_kind: "printed",
        details: vec![(
            "closed form (25 cos 10° − 36 sin 10°)/36".into(),
            (25.0 * 10f64.to_radians().cos() - 36.0 * 10f64.to_radians().sin()) / 36.0,
            "g",
        )],
        agree: (tip - 0.510).abs() < 5e-4,
        method: "planar solver: rear contact lifted off, a_x and traction unknown",
        worked: planar_worked(&two_axle(
            1000.0,
            g,
            25.0 * inch,
            40.0 * inch,
            36.0 * inch,
            Grade::exact(-10f64.to_radians()),
            ContactLaw::FreeRolling,
            ContactLaw::LiftedOff,
        )),
    });

    // 6. Wheel pulled at the rim.
    let (mw, rw, f) = (10.0, 0.3, 30.0);
    let disk = |incline: f64, pull: f64, ph: f64, mu_s: Option<f64>, mu_k: Option<f64>| RollingBody {
        mass: mw,
        gravity: g,
        radius: rw,
        inertia: 0.5 * mw * rw * rw,
        incline,
        pull,
        pull_height: ph,
        torque: 0.0,
        mu_s,
        mu_k,
        rolling_resistance_length: None,
        time: 1.0,
    };
    let s = roll(&disk(0.0, f, 2.0 * rw, None, None))?;
    out.push(Example {
        id: "wheel-pulled-at-rim",
        title: "Homogeneous wheel pulled at the top of the rim: static friction",
        source: "Example: wheel being pulled in pure roll (F_s = −F/3)",
        inputs: vec![
            format!("m = {mw} kg"),
            format!("R = {rw} m"),
            "disk J = m R²/2".into(),
            format!("F = {f} N at H = 2R"),
        ],
        quantity: "friction_n",
        unit: "N",
        vdyn: s.friction_n,
        book: f / 3.0,
        book_text: "F_s = −F/3 with F_s drawn rearward: F/3 forward".into(),
        book_kind: "closed_form",
        details: vec![
            ("accel_mps2".into(), s.accel_mps2, "m/s^2"),
            ("closed form ẍ = 4F/(3m)".into(), 4.0 * f / (3.0 * mw), "m/s^2"),
        ],
        agree: closed(s.friction_n, f / 3.0) && closed(s.accel_mps2, 4.0 * f / (3.0 * mw)),
        method: "wheel solver: rolling constraint ẍ = Rθ̈",
        worked: wheel_worked(&disk(0.0, f, 2.0 * rw, None, None), &s),
    });

    // 7. Wheel rolling down an incline.
    let alpha = 20f64.to_radians();
    let s = roll(&disk(alpha, 0.0, 0.0, Some(0.5), Some(0.4)))?;
    let book = 2.0 / 3.0 * g * alpha.sin();
    out.push(Example {
        id: "wheel-down-incline",
        title: "Homogeneous wheel rolling down an incline without slip",
        source: "Example: wheel rolling down the incline with friction (ẍ = 2/3 g sin α)",
        inputs: vec![
            format!("m = {mw} kg"),
            format!("R = {rw} m"),
            "disk".into(),
            "α = 20°".into(),
            "μs = 0.5".into(),
        ],
        quantity: "accel_mps2",
        unit: "m/s^2",
        vdyn: s.accel_mps2,
        book,
        book_text: "ẍ = (2/3) g sin α".into(),
        book_kind: "closed_form",
        details: vec![
            ("friction_n".into(), s.friction_n, "N"),
            ("closed form F = −(1/3) m g sin α".into(), -mw * g * alpha.sin() / 3.0, "N"),
        ],
        agree: s.rolls_without_slip
            && closed(s.accel_mps2, book)
            && closed(s.friction_n, -mw * g * alpha.sin() / 3.0),
        method: "wheel solver: rolling constraint, checked against μs",
        worked: wheel_worked(&disk(alpha, 0.0, 0.0, Some(0.5), Some(0.4)), &s),
    });

    // 8. No-slip condition tan α < 3μ.
    let mu_s = 0.25;
    let s = roll(&disk(0.0, 0.0, 0.0, Some(mu_s), None))?;
    let book = (3.0 * mu_s).atan().to_degrees();
    let v = s.max_incline_no_slip_deg.unwrap_or(f64::NAN);
    out.push(Example {
        id: "no-slip-incline",
        title: "Steepest incline a disk rolls down without slip",
        source: "Example: wheel rolling down the incline ((1/3) tan α < μ)",
        inputs: vec!["disk".into(), format!("μs = {mu_s}")],
        quantity: "max_incline_no_slip_deg",
        unit: "deg",
        vdyn: v,
        book,
        book_text: "tan α = 3 μ".into(),
        book_kind: "closed_form",
        details: vec![],
        agree: closed(v, book),
        method: "wheel solver: required μ = |F|/N of the rolling solution",
        worked: wheel_worked(&disk(0.0, 0.0, 0.0, Some(mu_s), None), &s),
    });

    // 9. Sliding wheel: x > Rθ.
    let alpha = 45f64.to_radians();
    let mu_k = 0.2;
    let s = roll(&disk(alpha, 0.0, 0.0, Some(mu_k), Some(mu_k)))?;
    let book = 0.5 * g * (alpha.sin() - 3.0 * mu_k * alpha.cos());
    out.push(Example {
        id: "sliding-wheel",
        title: "Wheel rolling down an incline with sliding: show x > Rθ",
        source: "Practice problem: when the wheel slides, x > Rθ",
        inputs: vec![
            "disk".into(),
            "α = 45°".into(),
            format!("μs = μk = {mu_k}"),
            "t = 1 s from rest".into(),
        ],
        quantity: "x − Rθ at t = 1 s",
        unit: "m",
        vdyn: s.x_m - s.r_theta_m,
        book,
        book_text: "x − Rθ = (g/2)(sin α − 3 μk cos α) t² > 0".into(),
        book_kind: "closed_form",
        details: vec![("x_m".into(), s.x_m, "m"), ("r_theta_m".into(), s.r_theta_m, "m")],
        agree: !s.rolls_without_slip && s.x_m > s.r_theta_m && closed(s.x_m - s.r_theta_m, book),
        method: "wheel solver: slip detected, kinetic law F = −μk N",
        worked: wheel_worked(&disk(alpha, 0.0, 0.0, Some(mu_k), Some(mu_k)), &s),
    });

    // 10. Rolling resistance.
    let (wr, a_rr, r_rr) = (5000.0, 0.001, 0.3);
    let mut rb = disk(0.0, 0.0, 0.0, None, None);
    rb.mass = wr / g;
    rb.inertia = 0.5 * rb.mass * r_rr * r_rr;
    rb.radius = r_rr;
    rb.rolling_resistance_length = Some(a_rr);
    let s = roll(&rb)?;
    let p = s.rolling_resistance_force_n.unwrap_or(f64::NAN);
    out.push(Example {
        id: "rolling-resistance",
        title: "Force and torque of rolling resistance",
        source: "Force Analysis of Rolling Body (P ≈ W a/r, T = N a)",
        inputs: vec![format!("W = {wr} N"), format!("a = {a_rr} m"), format!("r = {r_rr} m")],
        quantity: "rolling_resistance_force_n",
        unit: "N",
        vdyn: p,
        book: wr * a_rr / r_rr,
        book_text: "P ≈ W a / r".into(),
        book_kind: "closed_form",
        details: vec![(
            "rolling_resistance_torque_nm".into(),
            s.rolling_resistance_torque_nm.unwrap_or(f64::NAN),
            "N·m",
        )],
        agree: closed(p, wr * a_rr / r_rr)
            && s.rolling_resistance_torque_nm.is_some_and(|t| closed(t, wr * a_rr)),
        method: "N from the wheel solver, then the lecture's moment balance",
        worked: wheel_worked(&rb, &s),
    });

    // 11. Maximum acceleration reactions.
    let mu = 0.9;
    let lim = limits(&LimitCase::level(m, g, b, c, h, mu))?;
    let rwd = lim.at_limits.max_accel_rwd;
    let nr = b / (l - mu * h) * w;
    out.push(Example {
        id: "max-accel-reactions",
        title: "Normal forces N_f, N_r of a rear-drive car in maximum acceleration",
        source: "Example: reaction forces for two-axle vehicle in maximum acceleration",
        inputs: [car(), vec![format!("μ = {mu} (rear driving wheels)")]].concat(),
        quantity: "N_r",
        unit: "N",
        vdyn: rwd.rear_axle_n,
        book: nr,
        book_text: "N_r = m g b/(L − μ h), N_f = m g (c − μ h)/(L − μ h), a = μ N_r / m".into(),
        book_kind: "closed_form",
        details: vec![
            ("N_f".into(), rwd.front_axle_n, "N"),
            ("max_accel_rwd_g".into(), lim.max_accel_rwd_g, "g"),
        ],
        agree: closed(rwd.rear_axle_n, nr)
            && closed(rwd.front_axle_n, w * (c - mu * h) / (l - mu * h))
            && closed(lim.max_accel_rwd_g, mu * b / (l - mu * h)),
        method: "planar solver: rear F = μN, front free, a_x unknown",
        worked: planar_worked(&two_axle(
            m,
            g,
            b,
            c,
            h,
            Grade::level(),
            ContactLaw::FreeRolling,
            ContactLaw::Proportional { coefficient: mu },
        )),
    });

    // 12. The mower.
    let (mm, mb, mc, mh, mk) = (50.0, 0.6, 0.25, 0.3, 0.5);
    let lim = limits(&LimitCase::level(mm, g, mb, mc, mh, mk))?;
    let a = lim.at_limits.max_accel_rwd.accel_mps2;
    let book = mk * g * mb / (mb + mc - mk * mh);
    out.push(Example {
        id: "mower",
        title: "Rear-wheel-drive mower spinning its rear tyres: forward acceleration",
        source: "Example: acceleration of powered mower for a given friction (μs = 0.7, μk = 0.5, 50 kg, P = 0)",
        inputs: vec![
            "m = 50 kg, P = 0".into(),
            "μs = 0.7, μk = 0.5: the tyres spin, so kinetic friction μk acts at the rear".into(),
            format!("ASSUMED geometry (figure missing): front axle {mb} m ahead of G, rear axle {mc} m behind G, G {mh} m high"),
        ],
        quantity: "accel_mps2",
        unit: "m/s^2",
        vdyn: a,
        book,
        book_text: "a = μk g b/(L − μk h) (figure missing: no printed value)".into(),
        book_kind: "assumed_geometry",
        details: vec![
            ("front_axle_n".into(), lim.at_limits.max_accel_rwd.front_axle_n, "N"),
            ("rear_axle_n".into(), lim.at_limits.max_accel_rwd.rear_axle_n, "N"),
        ],
        agree: closed(a, book),
        method: "planar solver: rear F = μk N (sliding), front free-rolling",
        worked: planar_worked(&two_axle(mm, g, mb, mc, mh, Grade::level(), ContactLaw::FreeRolling, ContactLaw::Proportional { coefficient: mk })),
    });

    // 13. Block pulled on a rough floor.
    let blk = FrictionBlock::level(100.0, g, 50.0, 0.4, 0.3);
    let r = pull_block(&blk)?;
    let (accel, friction) = (r.accel_mps2.unwrap_or(f64::NAN), r.friction_n.unwrap_or(f64::NAN));
    let book = (50.0 - 0.3 * 100.0) / (100.0 / g);
    out.push(Example {
        id: "block-friction",
        title: "Block pulled beyond the limiting static friction",
        source: "Sliding and Rolling Friction / Friction in a Nutshell",
        inputs: vec!["W = 100 N".into(), "P = 50 N".into(), "μs = 0.4, μk = 0.3".into()],
        quantity: "accel_mps2",
        unit: "m/s^2",
        vdyn: accel,
        book,
        book_text: "P > μs W: sliding, a = (P − μk W)/m".into(),
        book_kind: "closed_form",
        details: vec![("friction_n".into(), friction, "N")],
        agree: closed(accel, book) && closed(friction, -30.0),
        method: "Coulomb friction: static / impending / sliding",
        worked: {
            let mut e = Explain::default();
            explain_block(&mut e, &blk, &r);
            e
        },
    });

    out.extend(performance_examples(g)?);
    Ok(out)
}

/// A car for the performance problems: flat torque `torque` from 1000 to `max_rpm`, no rotating
/// inertia unless given, launch at `launch_rpm`, no shift time.
#[allow(clippy::too_many_arguments, reason = "the problem's data, each named at the call")]
fn performance_car(
    g: f64,
    mass: f64,
    torque: &[(f64, f64)],
    gears: &[f64],
    final_drive: f64,
    efficiency: f64,
    radius: f64,
    road: (f64, f64, f64),
    launch_rpm: f64,
) -> Result<vdyn::performance::Car> {
    use vdyn::performance::{Car, Chassis, PowertrainSpec, RoadLoadSpec, ShiftPolicy, TorquePoint};
    let rpm = std::f64::consts::PI / 30.0;
    let curve: Vec<TorquePoint> =
        torque.iter().map(|&(n, t)| TorquePoint { speed: n * rpm, torque: t }).collect();
    let max = curve.last().map_or(0.0, |p| p.speed);
    let spec = PowertrainSpec {
        drive: "awd".into(),
        awd_front_share: None,
        engine_idle_speed: curve.first().map_or(0.0, |p| p.speed),
        engine_max_speed: max,
        torque_curve: curve,
        launch_speed: Some(launch_rpm * rpm),
        shift_speed: Some(ShiftPolicy::RevLimit),
        shift_time: Some(0.0),
        gear_ratios: gears.to_vec(),
        final_drive,
        driveline_efficiency: efficiency,
        engine_inertia: None,
        gearbox_inertias: None,
        driveshaft_inertia: None,
        wheel_inertia: None,
    };
    let (cd, area, f_r) = road;
    let rl = RoadLoadSpec {
        drag_coefficient: cd,
        frontal_area: area,
        air_density: Some(1.225),
        rolling_resistance: Some(f_r),
        rolling_f0: None,
        rolling_fs: None,
    };
    let chassis = Chassis { mass, gravity: g, cg_to_front_axle: 1.2, cg_to_rear_axle: 1.5, cg_height: 0.55 };
    Ok(Car::new("example".into(), chassis, radius, spec.build()?, rl.build()?, None)?)
}

/// The worked problems of straight-line performance (Gillespie ch. 2-4): each solved by the
/// general machinery (the time integration, the top-speed search, the lock-up search) and
/// compared with the chapter's closed form for the same data.
fn performance_examples(g: f64) -> Result<Vec<Example>> {
    use vdyn::performance::{
        Brakes, Chassis, RunOptions, acceleration_run, lockup, stopping_distance, top_speed,
    };
    let mut out = Vec::new();
    let within = |a: f64, b: f64, rel: f64| (a - b).abs() <= rel * b.abs();

    // 14. Constant-power acceleration.
    let (m, p_w, eta, r) = (1500.0, 90_000.0, 1.0, 0.3);
    let table: Vec<(f64, f64)> = (0..=60)
        .map(|i| {
            let n = 1000.0 + 100.0 * i as f64;
            (n, p_w / (n * std::f64::consts::PI / 30.0))
        })
        .collect();
    let car = performance_car(g, m, &table, &[3.0, 1.8, 1.2], 4.0, eta, r, (0.0, 1.0, 0.0), 3000.0)?;
    let run = acceleration_run(&car, &RunOptions { mu: 10.0, step: 1e-3, ..RunOptions::default() })?;
    let pt = &car.powertrain;
    let n1 = pt.overall_ratio(0);
    let f_l = pt.engine_torque(pt.launch_speed) * n1 * eta / r;
    let v_l = pt.launch_speed * r / n1;
    let v100 = 100.0 / 3.6;
    let book = m * v_l / f_l + m * (v100 * v100 - v_l * v_l) / (2.0 * eta * p_w);
    let got = run.zero_to_100_kmh_s.unwrap_or(f64::NAN);
    out.push(Example {
        id: "constant-power-0-100",
        title: "0-100 km/h of a constant-power car after a clutch launch",
        source: "Gillespie ch. 2, Power-limited acceleration: M dV/dt = η P/V (eq. 2-9 with constant power, no road loads, no rotating inertia)",
        inputs: vec![
            format!("M = {m} kg, P = {} kW at every engine speed 1000-7000 rpm, η = {eta}, r = {r} m", p_w / 1e3),
            "gears 3.0, 1.8, 1.2 × final drive 4.0, shifts at 7000 rpm, no shift time".into(),
            "launch: clutch slips at 3000 rpm (constant force F_L = T(3000 rpm) N₁ η/r)".into(),
        ],
        quantity: "zero_to_100_kmh_s",
        unit: "s",
        vdyn: got,
        book,
        book_text: "t = M V_L/F_L + M (V² − V_L²)/(2 η P), V_L = ω_L r/N₁ (the table's chords lie within 0.3 % of P/ω)".into(),
        book_kind: "closed_form",
        details: vec![("launch_time_s".into(), run.launch_time_s, "s"), ("shifts".into(), run.shifts.len() as f64, "")],
        agree: within(got, book, 3e-3),
        method: "acceleration run: RK4 time integration of the launch, gears and shifts (1 ms steps)",
        worked: {
            let mut e = Explain::default();
            e.line(format!("Launch: F_L = {} N until V_L = {} m/s (t_L = M V_L/F_L = {} s)", fmt_num(f_l), fmt_num(v_l), fmt_num(m * v_l / f_l)));
            e.line(format!("Then M V dV/dt = η P ⇒ t = t_L + M (V² − V_L²)/(2 η P) = {} s", fmt_num(book)));
            e
        },
    });

    // 15. Top speed where tractive effort meets road load.
    let (m, t_e, n_top, eta, r) = (1400.0, 250.0, 3.0, 0.9, 0.31);
    let (cd, area, f_r) = (0.30, 2.2, 0.015);
    let car = performance_car(
        g,
        m,
        &[(1000.0, t_e), (7000.0, t_e)],
        &[3.5, 2.0, 1.3, n_top / 3.8],
        3.8,
        eta,
        r,
        (cd, area, f_r),
        3000.0,
    )?;
    let top = top_speed(&car, 1.0, 0.0)?;
    let f = t_e * n_top * eta / r;
    let c = 0.5 * 1.225 * cd * area;
    let book = ((f - f_r * m * g) / c).sqrt();
    out.push(Example {
        id: "top-speed",
        title: "Top speed: tractive effort in top gear meets the road load",
        source: "Gillespie ch. 2 (tractive effort F = T N_tf η/r) and ch. 4 (road load D_A + R_x = ½ρC_D A V² + f_r W)",
        inputs: vec![
            format!("M = {m} kg, flat engine torque {t_e} N·m from 1000 to 7000 rpm, η = {eta}, r = {r} m"),
            format!("top gear overall ratio N_tf = {n_top}; C_D = {cd}, A = {area} m², ρ = 1.225 kg/m³, f_r = {f_r}"),
        ],
        quantity: "top_speed_mps",
        unit: "m/s",
        vdyn: top.speed_mps,
        book,
        book_text: "T N_tf η/r = ½ρC_D A V² + f_r W ⇒ V = √((T N_tf η/r − f_r W)/(½ρC_D A))".into(),
        book_kind: "closed_form",
        details: vec![("top_speed_kmh".into(), top.speed_kmh, "km/h"), ("gear".into(), top.gear as f64, ""), ("engine_speed_rpm".into(), top.engine_speed_rpm, "rpm")],
        agree: top.gear == 4 && within(top.speed_mps, book, 1e-9),
        method: "top-speed search over every gear's speed range (scan, then bisection)",
        worked: {
            let mut e = Explain::default();
            e.line(format!("F = {t_e} × {n_top} × {eta}/{r} = {} N; f_r W = {} N; ½ρC_D A = {} kg/m", fmt_num(f), fmt_num(f_r * m * g), fmt_num(c)));
            e.line(format!("V = √(({} − {})/{}) = {} m/s = {} km/h", fmt_num(f), fmt_num(f_r * m * g), fmt_num(c), fmt_num(book), fmt_num(book * 3.6)));
            e
        },
    });

    // 16. Lock-up with a fixed proportioning.
    let (m, b, c, h, s, mu) = (1500.0, 1.2, 1.5, 0.55, 0.80, 0.8);
    let l = b + c;
    let chassis = Chassis { mass: m, gravity: g, cg_to_front_axle: b, cg_to_rear_axle: c, cg_height: h };
    let brakes = Brakes::new(s, None, None, false)?;
    let lk = lockup(&chassis, &brakes, mu, 0.0, 0.0)?;
    let front = mu * c / (s * l - mu * h);
    let rear = mu * b / ((1.0 - s) * l + mu * h);
    let book = front.min(rear);
    out.push(Example {
        id: "brake-lockup",
        title: "Which axle locks first with a fixed brake proportioning, and at what deceleration",
        source: "Gillespie ch. 3, Brake proportioning and Braking efficiency (loads eq. 3-9, 3-10; level, no drag)",
        inputs: vec![
            format!("M = {m} kg, b = {b} m, c = {c} m, h = {h} m, μ = {mu}"),
            format!("front share of the brake force s = {s} (no valve, no ABS)"),
        ],
        quantity: "decel_g",
        unit: "g",
        vdyn: lk.decel_g,
        book,
        book_text: "front locks at d = μc/(sL − μh), rear at d = μb/((1 − s)L + μh); the smaller".into(),
        book_kind: "closed_form",
        details: vec![
            ("front lock decel".into(), front, "g"),
            ("rear lock decel".into(), rear, "g"),
            ("efficiency".into(), lk.efficiency.unwrap_or(f64::NAN), ""),
            ("ideal front share (c + μh)/L".into(), (c + mu * h) / l, ""),
        ],
        agree: within(lk.decel_g, book, 1e-9) && (lk.first_lock == vdyn::performance::Axle::Front) == (front < rear),
        method: "lock-up search: the pedal raised until one axle's force reaches μ times its load",
        worked: {
            let mut e = Explain::default();
            e.line(format!("front: s d W = μ W (c + h d)/L ⇒ d = μc/(sL − μh) = {}", fmt_num(front)));
            e.line(format!("rear: (1 − s) d W = μ W (b − h d)/L ⇒ d = μb/((1 − s)L + μh) = {}", fmt_num(rear)));
            e.line(format!("⇒ the {} axle locks first at {} g; efficiency d/μ = {}", if front < rear { "front" } else { "rear" }, fmt_num(book), fmt_num(book / mu)));
            e
        },
    });

    // 17. Stopping distance with aerodynamic drag.
    let v0 = 120.0 / 3.6;
    let abs = Brakes::new(0.7, None, None, true)?;
    let rl = vdyn::performance::RoadLoad {
        drag_coefficient: 0.35,
        frontal_area_m2: 2.3,
        air_density_kg_m3: 1.225,
        rolling: vdyn::performance::RollingResistance::Constant { coefficient: 0.015 },
    };
    let mu = 0.7;
    let stop = stopping_distance(&chassis, &abs, Some(&rl), mu, 0.0, v0, 0.0)?;
    let f0 = (mu + 0.015) * m * g;
    let ca = rl.drag_factor();
    let book = m / (2.0 * ca) * (1.0 + ca * v0 * v0 / f0).ln();
    out.push(Example {
        id: "stopping-distance-drag",
        title: "Stopping distance from 120 km/h with ABS, rolling resistance and aerodynamic drag",
        source: "Gillespie ch. 3, Basic equations: X = M/(2C_aero) ln(1 + C_aero V₀²/F_xb) (eq. 3-7)",
        inputs: vec![
            format!("M = {m} kg, μ = {mu} with ABS (both axles at μ), f_r = 0.015, level"),
            "C_D = 0.35, A = 2.3 m², ρ = 1.225 kg/m³; V₀ = 120 km/h; no reaction time".into(),
        ],
        quantity: "braking_distance_m",
        unit: "m",
        vdyn: stop.braking_distance_m,
        book,
        book_text: "X = M/(2C) ln(1 + C V₀²/F₀), C = ½ρC_D A, F₀ = (μ + f_r) W".into(),
        book_kind: "closed_form",
        details: vec![
            ("without drag V₀²/(2(μ + f_r)g)".into(), v0 * v0 / (2.0 * (mu + 0.015) * g), "m"),
            ("braking_time_s".into(), stop.braking_time_s, "s"),
        ],
        agree: within(stop.braking_distance_m, book, 1e-8),
        method: "Simpson quadrature of X = ∫ M V dV/F(V) with the brake force from the lock-up analysis",
        worked: {
            let mut e = Explain::default();
            e.line(format!(
                "C = {} kg/m, F₀ = {} N ⇒ X = {}/(2·{}) ln(1 + {}·{}²/{}) = {} m",
                fmt_num(ca),
                fmt_num(f0),
                m,
                fmt_num(ca),
                fmt_num(ca),
                fmt_num(v0),
                fmt_num(f0),
                fmt_num(book)
            ));
            e
        },
    });
    Ok(out)
}

/// Runs `vdyn examples`.
pub fn run(a: &ExamplesArgs) -> Result<()> {
    let ex = all(a.gravity.units().gravity)?;
    let all_agree = ex.iter().all(|e| e.agree);
    let explain = a.explain.then(|| {
        let mut e = super::statics_common::Explain::default();
        for x in &ex {
            e.line(format!("{} — {}", x.id, x.title));
            e.line(format!("  source: {}", x.source));
            e.line(format!("  inputs: {}", x.inputs.join("; ")));
            e.line(format!("  vdyn method: {}", x.method));
            e.line(format!("  reference ({}): {}", x.book_kind, x.book_text));
            for l in x.worked.lines() {
                e.line(format!("  {l}"));
            }
            e.line(format!(
                "  ⇒ vdyn {} = {} {}, {} {} {}: {}",
                x.quantity,
                fmt_num(x.vdyn),
                x.unit,
                if x.book_kind == "printed" { "book" } else { "closed form" },
                fmt_num(x.book),
                x.unit,
                if x.agree { "agree" } else { "DISAGREE" }
            ));
            e.blank();
        }
        e
    });
    let mut t = Table::new(format!(
        "Worked examples of the lecture and of Gillespie ch. 2-4 ({} of them; all agree: {})",
        ex.len(),
        if all_agree { "yes" } else { "NO" }
    ));
    for x in &ex {
        t.heading(format!("{} — {}", x.id, x.title));
        t.note(format!("source: {}", x.source));
        for i in &x.inputs {
            t.note(format!("input:  {i}"));
        }
        t.num(format!("vdyn {}", x.quantity), x.vdyn, x.unit);
        // The straight-line performance problems come from Gillespie's chapters, not the lecture.
        let formula =
            if x.source.starts_with("Gillespie") { "Gillespie's formula" } else { "lecture's formula" };
        let (value_label, text_label) = match x.book_kind {
            "printed" => ("book (printed)", "book's answer"),
            "assumed_geometry" => ("closed form (assumed geometry)", formula),
            _ => ("closed form", formula),
        };
        t.num(value_label, x.book, x.unit);
        t.text(text_label, &x.book_text);
        for (k, v, u) in &x.details {
            t.num(format!("  {k}"), *v, u);
        }
        t.text("agree", if x.agree { "yes" } else { "NO" });
    }
    let warnings: Vec<String> = ex
        .iter()
        .filter(|x| !x.agree)
        .map(|x| {
            format!(
                "{}: vdyn's {} = {} {} disagrees with the book's {} {}",
                x.id,
                x.quantity,
                fmt_num(x.vdyn),
                x.unit,
                fmt_num(x.book),
                x.unit
            )
        })
        .collect();
    t.warnings(&warnings);
    emit(a.json, &Report { examples: &ex, all_agree }, explain.as_ref(), t.render(), &warnings)
}
