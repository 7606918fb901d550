//! Free-body diagrams of the rolling body (`vdyn wheel`) and the pulled block (`vdyn friction`),
//! from the library's inputs and results (`vdyn::statics`).
//!
//! Every force is an arrow at its point of application, its length the force times one force
//! scale (the bar labelled in N under the figure); the ground's reactions come from below the
//! ground with their tips at the contact; labels give magnitudes, arrows the sense. Lengths (the
//! wheel) are drawn to one length scale, with its own bar.

use super::canvas::{Anchor, BLUE, Figure, GREY, INK, ORANGE, P, PALE, RED, Scene, nice, num, v, with_unit};
use vdyn::statics::{BlockState, FrictionBlock, FrictionResult, RollingBody, SlideDirection, WheelSolution};

/// The longest force arrow [px].
const LONGEST: f64 = 150.0;

/// The scale bars: force (and length, if `px_per_m` is given), under the point `at`.
fn scale_bars(sc: &mut Scene, at: P, px_per_n: f64, max_force: f64, px_per_m: Option<f64>) {
    let f = nice(max_force / 2.0);
    sc.scale_bar("force", at, f * px_per_n, &with_unit(f, "N"), INK);
    if let Some(k) = px_per_m {
        let bar = nice(110.0 / k);
        sc.scale_bar("length", v::add(at, [0.0, 28.0]), bar * k, &format!("{} m", num(bar)), GREY);
    }
}

/// The free-body diagram of a rolling body on its incline (lecture "wheel being pulled in pure
/// roll", "wheel rolling down the incline"): weight W, normal load N and friction F at the
/// contact, the pull P at height H, the torque T, the radius r and the incline α; a slipping
/// contact gets a sliding arrow.
pub fn wheel_diagram(b: &RollingBody, s: &WheelSolution) -> Figure {
    let title = if s.rolls_without_slip {
        "Free-body diagram: the wheel rolls without slip"
    } else {
        "Free-body diagram: the wheel slides (kinetic friction)"
    };
    let mut sc = Scene::new(title);
    let a = b.incline;
    // Down the slope (+x) and the surface's normal, on screen (y down).
    let t = [a.cos(), a.sin()];
    let n = [a.sin(), -a.cos()];
    let k = 140.0 / b.radius;
    let rp = b.radius * k;
    let c = [0.0, 0.0];
    let o = v::add(c, v::mul(n, rp));
    let w = b.mass * b.gravity;
    let max = [w, s.normal_n.abs(), s.friction_n.abs(), b.pull.abs()].into_iter().fold(0.0, f64::max);
    // The weight stays inside the wheel, clear of the reactions at the contact.
    let px_per_n = LONGEST.min(0.8 * rp) / max.max(f64::MIN_POSITIVE);

    let g0 = v::sub(c, v::mul(t, 2.8 * rp));
    let g1 = v::add(c, v::mul(t, 2.8 * rp));
    sc.ground(g0, g1);
    let body = sc.group("", "");
    sc.push(body, super::canvas::Shape::Circle { c: o, r: rp }, Some(INK), Some(PALE), 2.0);
    sc.push(body, super::canvas::Shape::Circle { c: o, r: 5.0 }, Some(INK), Some(INK), 1.0);

    if a > 0.0 {
        let h = sc.group("", "");
        sc.line(h, g1, v::sub(g1, [1.2 * rp, 0.0]), GREY, 1.0, 5.0);
        sc.angle(
            "alpha",
            g1,
            0.75 * rp,
            std::f64::consts::PI,
            std::f64::consts::PI + a,
            &format!("α = {}°", num(a.to_degrees())),
        );
    }
    sc.dimension("r", c, o, -(rp + 26.0), &format!("r = {} m", num(b.radius)));
    let pull_at = v::add(c, v::mul(n, b.pull_height * k));
    if b.pull != 0.0 && (b.pull_height - b.radius).abs() > 1e-9 {
        sc.dimension("H", c, pull_at, -(rp + 64.0), &format!("H = {} m", num(b.pull_height)));
    }

    sc.arrow(
        "force",
        "W",
        o,
        v::add(o, [0.0, w * px_per_n]),
        INK,
        &format!("W = {}", with_unit(w, "N")),
        false,
    );
    sc.arrow(
        "force",
        "N",
        v::sub(c, v::mul(n, s.normal_n * px_per_n)),
        c,
        BLUE,
        &format!("N = {}", with_unit(s.normal_n, "N")),
        true,
    );
    if s.friction_n != 0.0 {
        let f = s.friction_n;
        // Drawn below the ground line, which would hide it, and below the head of N.
        let at = v::sub(c, v::mul(n, 15.0));
        sc.arrow(
            "force",
            "F",
            at,
            v::add(at, v::mul(t, f * px_per_n)),
            BLUE,
            &format!("F = {}", with_unit(f.abs(), "N")),
            false,
        );
    }
    if b.pull != 0.0 {
        sc.arrow(
            "force",
            "P",
            pull_at,
            v::add(pull_at, v::mul(t, b.pull * px_per_n)),
            RED,
            &format!("P = {}", with_unit(b.pull.abs(), "N")),
            false,
        );
    }
    if b.torque != 0.0 {
        // Rolling towards +x turns the wheel clockwise on the page (y down: the screen angle grows).
        let (from, to) = (-0.8 * std::f64::consts::PI, 0.25 * std::f64::consts::PI);
        let (from, to) = if b.torque > 0.0 { (from, to) } else { (to, from) };
        sc.moment("T", o, 0.55 * rp, from, to, RED, &format!("T = {} N·m", num(b.torque.abs())));
    }
    if !s.rolls_without_slip {
        // The contact point slides against the friction on the wheel.
        let dir = v::mul(t, -s.friction_n.signum());
        let start = v::sub(c, v::mul(n, 36.0));
        let words = if s.x_m > s.r_theta_m { "contact slides: x > Rθ" } else { "contact slides: x < Rθ" };
        sc.arrow("slip", "slip", start, v::add(start, v::mul(dir, 70.0)), ORANGE, words, false);
    }
    let bottom = [g0[0], g0[1].max(g1[1]) + 70.0];
    scale_bars(&mut sc, bottom, px_per_n, max, Some(k));
    sc.notes.push(format!(
        "Forces on the wheel, to scale (bar); +x along the slope, down it. ẍ = {} m/s², dω/dt = {} rad/s², μ needed {}",
        num(s.accel_mps2),
        num(s.angular_accel_radps2),
        num(s.required_mu)
    ));
    sc.finish()
}

/// The free-body diagram of the pulled block (lecture "Sliding and Rolling Friction"): weight W,
/// normal load N and friction F at the floor, the pull P at its angle φ from the floor, the
/// incline θ; a sliding block gets a sliding arrow, a block the pull lifts is drawn off the floor
/// with no contact forces.
pub fn friction_diagram(b: &FrictionBlock, r: &FrictionResult) -> Figure {
    let title = match r.state {
        BlockState::Static => "Free-body diagram: the block is held by static friction",
        BlockState::Impending => "Free-body diagram: slip of the block is impending",
        BlockState::Sliding => "Free-body diagram: the block slides (kinetic friction)",
        BlockState::LiftsOff => "Free-body diagram: the pull lifts the block off the floor",
    };
    let mut sc = Scene::new(title);
    let th = b.incline;
    // Up the slope (+x) and the floor's normal, on screen (y down).
    let t = [th.cos(), -th.sin()];
    let n = [-th.sin(), -th.cos()];
    let normal = r.normal_n.unwrap_or(0.0);
    let friction = r.friction_n.unwrap_or(0.0);
    let max = [b.weight, normal.abs(), friction.abs(), b.pull.abs()].into_iter().fold(0.0, f64::max);
    let px_per_n = 120.0 / max.max(f64::MIN_POSITIVE);
    // Tall enough that the weight, drawn from the centre, ends inside the block, clear of the
    // reactions at the floor.
    let bh = (2.0 * (b.weight * px_per_n + 14.0) * th.cos()).max(100.0);
    let bw = (1.3 * bh).max(170.0);
    let lifted = r.state == BlockState::LiftsOff;
    let c = [0.0, 0.0];
    let base = if lifted { v::add(c, v::mul(n, 34.0)) } else { c };
    let gc = v::add(base, v::mul(n, bh / 2.0));
    let corners = [
        v::sub(base, v::mul(t, bw / 2.0)),
        v::add(base, v::mul(t, bw / 2.0)),
        v::add(v::add(base, v::mul(t, bw / 2.0)), v::mul(n, bh)),
        v::add(v::sub(base, v::mul(t, bw / 2.0)), v::mul(n, bh)),
    ];

    let g0 = v::sub(c, v::mul(t, 1.5 * bw));
    let g1 = v::add(c, v::mul(t, 1.5 * bw));
    sc.ground(g0, g1);
    let body = sc.group("", "");
    sc.push(
        body,
        super::canvas::Shape::Poly { points: corners.to_vec(), closed: true },
        Some(INK),
        Some(PALE),
        2.0,
    );
    sc.push(body, super::canvas::Shape::Circle { c: gc, r: 4.0 }, Some(INK), Some(INK), 1.0);
    if th > 0.0 {
        let h = sc.group("", "");
        sc.line(h, g0, v::add(g0, [0.9 * bw, 0.0]), GREY, 1.0, 5.0);
        sc.angle("theta", g0, 0.6 * bw, -th, 0.0, &format!("θ = {}°", num(th.to_degrees())));
    }

    sc.arrow(
        "force",
        "W",
        gc,
        v::add(gc, [0.0, b.weight * px_per_n]),
        INK,
        &format!("W = {}", with_unit(b.weight, "N")),
        false,
    );
    if let (Some(nn), Some(f)) = (r.normal_n, r.friction_n) {
        sc.arrow(
            "force",
            "N",
            v::sub(c, v::mul(n, nn * px_per_n)),
            c,
            BLUE,
            &format!("N = {}", with_unit(nn, "N")),
            true,
        );
        if f != 0.0 {
            // Drawn below the floor line, which would hide it, and below the head of N.
            let at = v::sub(c, v::mul(n, 15.0));
            sc.arrow(
                "force",
                "F",
                at,
                v::add(at, v::mul(t, f * px_per_n)),
                BLUE,
                &format!("F = {}", with_unit(f.abs(), "N")),
                false,
            );
        }
    } else {
        let g = sc.group("marker", "lift-off");
        sc.line(g, v::add(c, v::mul(t, -bw / 2.0)), v::add(base, v::mul(t, -bw / 2.0)), ORANGE, 1.2, 4.0);
        sc.label(g, v::add(c, v::mul(n, 17.0)), v::mul(t, 1.0), "lifts off: N = 0, no friction", ORANGE);
    }
    if b.pull != 0.0 {
        let sense = b.pull.signum();
        let at = v::add(gc, v::mul(t, sense * bw / 2.0));
        let phi = b.pull_angle;
        let dir = v::add(v::mul(t, sense * phi.cos()), v::mul(n, phi.sin()));
        sc.arrow(
            "force",
            "P",
            at,
            v::add(at, v::mul(dir, b.pull.abs() * px_per_n)),
            RED,
            &format!("P = {}", with_unit(b.pull.abs(), "N")),
            false,
        );
        if phi != 0.0 {
            let h = sc.group("", "");
            sc.line(h, at, v::add(at, v::mul(t, sense * 80.0)), GREY, 1.0, 4.0);
            let a0 = (sense * t[1]).atan2(sense * t[0]);
            let a1 = dir[1].atan2(dir[0]);
            sc.angle("phi", at, 62.0, a0, a1, &format!("φ = {}°", num(phi.to_degrees())));
        }
    }
    if let (BlockState::Sliding | BlockState::Impending, Some(d)) = (r.state, r.direction) {
        let sense = if matches!(d, SlideDirection::PlusX | SlideDirection::UpSlope) { 1.0 } else { -1.0 };
        let start = v::add(v::add(base, v::mul(n, bh + 26.0)), v::mul(t, -sense * 45.0));
        let words = match (r.state, r.accel_mps2) {
            (BlockState::Sliding, Some(acc)) => format!("slides, a = {} m/s²", num(acc.abs())),
            _ => "slip impending".to_string(),
        };
        sc.arrow("slip", "slip", start, v::add(start, v::mul(t, sense * 90.0)), ORANGE, &words, false);
    }
    let y = [g0[1], g1[1]].into_iter().fold(f64::NEG_INFINITY, f64::max) + 60.0;
    scale_bars(&mut sc, [g0[0].min(g1[0]), y], px_per_n, max, None);
    let g = sc.group("", "");
    sc.text(g, [g0[0].min(g1[0]), y + 28.0], "block not to a length scale", 12.0, Anchor::Start, GREY);
    sc.notes.push(format!(
        "Forces on the block, to scale (bar); +x along the floor{}. Drive along the floor T = P cos φ − W sin θ = {} N",
        if th > 0.0 { ", up the slope" } else { "" },
        num(r.drive_n)
    ));
    sc.finish()
}
