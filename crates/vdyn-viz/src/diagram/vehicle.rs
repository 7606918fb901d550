//! The two-axle vehicle from the side (Gillespie fig. 2-1): the free-body diagram of `vdyn loads`
//! and of `vdyn limits` at its limits, from the library's cases and results
//! (`vdyn::statics::{axle_loads, limits}`).
//!
//! Drawn facing right, on the ground at its grade (uphill positive: the front is higher). Every
//! force is an arrow at its point of application to one force scale: the weight W at the CG, the
//! axle loads W_f and W_r at the contacts (from below the ground), the total ground force F_x
//! along the ground (forces along the ground line have the same moment about any point of it, so
//! it is drawn once, under the CG), the inertia force (W/g)·a_x at the CG against the
//! acceleration (d'Alembert, as Gillespie draws it), the drag D_A at h_a, the hitch loads R_hx
//! and R_hz at the hitch. Lengths b, c, L, h, h_a, h_h, d_h are dimension lines to one length
//! scale. An axle that lifts off is drawn off the ground, with no load arrow.

use super::canvas::{BLUE, Figure, GREY, INK, ORANGE, P, PALE, RED, Scene, Shape, nice, num, v, with_unit};
use vdyn::statics::{AxleLoadCase, AxleLoads, Limit, LimitCase, LimitedBy, Limits};

/// What the side view draws, in SI (the signs of `vdyn::statics::axle_loads`).
#[derive(Debug, Clone, PartialEq)]
struct Side {
    weight: f64,
    gravity: f64,
    b: f64,
    c: f64,
    h: f64,
    grade: f64,
    accel: f64,
    drag: f64,
    drag_height: f64,
    hitch_x: f64,
    hitch_z: f64,
    hitch_height: f64,
    hitch_behind_rear: f64,
    front: Option<f64>,
    rear: Option<f64>,
    /// Ground forces along +x at the front and rear axle, or their total (drawn once).
    ground: Ground,
    lifts: Vec<&'static str>,
}

#[derive(Debug, Clone, PartialEq)]
enum Ground {
    Total(f64),
    PerAxle(f64, f64),
}

/// World (x forward, z up from the ground under the CG, metres) to the page.
#[derive(Debug, Clone, Copy)]
struct Tilt {
    k: f64,
    cos: f64,
    sin: f64,
    origin: P,
}

impl Tilt {
    fn p(&self, x: f64, z: f64) -> P {
        v::add(self.origin, [self.k * (x * self.cos - z * self.sin), -self.k * (x * self.sin + z * self.cos)])
    }
    /// A unit direction of the vehicle's axes on the page.
    fn d(&self, x: f64, z: f64) -> P {
        v::unit([x * self.cos - z * self.sin, -(x * self.sin + z * self.cos)])
    }
}

/// Draws the side view into `sc` with its origin at `origin`; returns the lowest page y used.
fn side(sc: &mut Scene, s: &Side, origin: P, px_per_n: f64, k: f64) -> f64 {
    let t = Tilt { k, cos: s.grade.cos(), sin: s.grade.sin(), origin };
    let (b, c, h) = (s.b, s.c, s.h);
    let l = b + c;
    let rw = (0.55 * h).min(0.32 * l / 2.7).max(0.05 * l);
    let (xr, xf) = (-c - 0.24 * l, b + 0.24 * l);
    let top = (1.45 * h).max(2.3 * rw);
    // Ground, with the grade's angle.
    let ext = if s.hitch_x != 0.0 || s.hitch_z != 0.0 { s.hitch_behind_rear + 0.4 * l } else { 0.0 };
    let g0 = t.p(xr - 0.3 * l - ext, 0.0);
    let g1 = t.p(xf + 0.35 * l, 0.0);
    sc.ground(g0, g1);
    if s.grade != 0.0 {
        let (from, to) = if s.grade > 0.0 { (g0, g1) } else { (g1, g0) };
        let hz = sc.group("", "");
        let reach = (0.3 * v::len(v::sub(to, from))).min(190.0);
        let dir = if s.grade > 0.0 { 1.0 } else { -1.0 };
        sc.line(hz, from, v::add(from, [dir * reach, 0.0]), GREY, 1.0, 5.0);
        let a0 = if s.grade > 0.0 { -s.grade } else { std::f64::consts::PI };
        let a1 = if s.grade > 0.0 { 0.0 } else { std::f64::consts::PI - s.grade };
        sc.angle(
            "theta",
            from,
            0.45 * reach,
            a0.min(a1),
            a0.max(a1),
            &format!("θ = {}°", num(s.grade.to_degrees().abs())),
        );
    }
    // Body: a lower box and a cabin.
    let body = sc.group("", "");
    let lower: Vec<P> =
        [(xr, 0.75 * rw), (xf, 0.75 * rw), (xf, 0.62 * top), (b * 0.55, top * 0.78), (xr, top * 0.78)]
            .iter()
            .map(|&(x, z)| t.p(x, z))
            .collect();
    sc.push(body, Shape::Poly { points: lower, closed: true }, Some(INK), Some(PALE), 1.8);
    let cabin: Vec<P> =
        [(-c * 0.75, top * 0.78), (b * 0.35, top * 0.78), (b * 0.05, top * 1.08), (-c * 0.6, top * 1.08)]
            .iter()
            .map(|&(x, z)| t.p(x, z))
            .collect();
    sc.push(body, Shape::Poly { points: cabin, closed: true }, Some(INK), Some(PALE), 1.6);
    // Wheels: an axle that lifts off is drawn off the ground.
    for (name, x) in [("front", b), ("rear", -c)] {
        let lift = if s.lifts.contains(&name) { 0.35 * rw } else { 0.0 };
        let g = sc.group("", "");
        sc.push(
            g,
            Shape::Circle { c: t.p(x, rw + lift), r: rw * k },
            Some(INK),
            Some(super::canvas::DARK),
            1.6,
        );
        sc.push(g, Shape::Circle { c: t.p(x, rw + lift), r: 0.35 * rw * k }, Some(INK), Some(PALE), 1.0);
        if lift > 0.0 {
            let m = sc.group("marker", &format!("lift-off-{name}"));
            sc.line(m, t.p(x, 0.0), t.p(x, lift), ORANGE, 1.2, 3.0);
            sc.label(
                m,
                t.p(x, 0.0),
                t.d(if name == "front" { 1.0 } else { -1.0 }, -0.6),
                format!("{name} lifts off"),
                ORANGE,
            );
        }
    }
    let cg = t.p(0.0, h);
    sc.marker("CG", cg, 6.0, INK, "", [0.0, 0.0]);

    // Forces.
    sc.arrow(
        "force",
        "W",
        cg,
        v::add(cg, [0.0, s.weight * px_per_n]),
        INK,
        &format!("W = {}", with_unit(s.weight, "N")),
        false,
    );
    let up = t.d(0.0, 1.0);
    for (sym, x, load, side) in [("W_f", b, s.front, 1.0), ("W_r", -c, s.rear, -1.0)] {
        if let Some(n) = load {
            let at = t.p(x, 0.0);
            let tail = v::sub(at, v::mul(up, n * px_per_n));
            let g = sc.arrow("force", sym, tail, at, BLUE, "", true);
            sc.label(
                g,
                v::mul(v::add(tail, at), 0.5),
                [side, 0.0],
                format!("{sym} = {}", with_unit(n, "N")),
                BLUE,
            );
        }
    }
    let fwd = t.d(1.0, 0.0);
    let below = v::mul(up, -15.0);
    let ground_forces: Vec<(&str, f64, f64)> = match s.ground {
        Ground::Total(f) => vec![("F_x", 0.0, f)],
        Ground::PerAxle(f, r) => vec![("F_xf", b, f), ("F_xr", -c, r)],
    };
    for (sym, x, f) in ground_forces {
        if f != 0.0 {
            let at = v::add(t.p(x, 0.0), below);
            sc.arrow(
                "force",
                sym,
                at,
                v::add(at, v::mul(fwd, f * px_per_n)),
                BLUE,
                &format!("{sym} = {}", with_unit(f.abs(), "N")),
                false,
            );
        }
    }
    let inertia = s.weight / s.gravity * s.accel;
    if inertia != 0.0 {
        sc.arrow(
            "force",
            "Ma",
            cg,
            v::add(cg, v::mul(fwd, -inertia * px_per_n)),
            GREY,
            &format!("(W/g)·a_x = {}", with_unit(inertia.abs(), "N")),
            false,
        );
    }
    if s.drag != 0.0 {
        // Pushing on the front at h_a (positive rearward).
        let at = t.p(xf, s.drag_height);
        sc.arrow(
            "force",
            "D_A",
            v::add(at, v::mul(fwd, s.drag * px_per_n)),
            at,
            RED,
            &format!("D_A = {}", with_unit(s.drag.abs(), "N")),
            true,
        );
        sc.dimension(
            "h_a",
            t.p(xf + 0.12 * l, 0.0),
            t.p(xf + 0.12 * l, s.drag_height),
            -(0.2 * l * k + 30.0),
            &format!("h_a = {} m", num(s.drag_height)),
        );
    }
    if s.hitch_x != 0.0 || s.hitch_z != 0.0 {
        let xh = -c - s.hitch_behind_rear;
        let hitch = t.p(xh, s.hitch_height);
        let bar = sc.group("", "");
        sc.line(bar, t.p(xr, s.hitch_height), hitch, INK, 2.4, 0.0);
        sc.marker("hitch", hitch, 4.0, INK, "", [0.0, 0.0]);
        if s.hitch_x != 0.0 {
            sc.arrow(
                "force",
                "R_hx",
                hitch,
                v::add(hitch, v::mul(fwd, -s.hitch_x * px_per_n)),
                RED,
                &format!("R_hx = {}", with_unit(s.hitch_x.abs(), "N")),
                false,
            );
        }
        if s.hitch_z != 0.0 {
            sc.arrow(
                "force",
                "R_hz",
                hitch,
                v::add(hitch, v::mul(up, -s.hitch_z * px_per_n)),
                RED,
                &format!("R_hz = {}", with_unit(s.hitch_z.abs(), "N")),
                false,
            );
        }
        let dh_off =
            [s.front, s.rear].iter().flatten().fold(0.0_f64, |m, n| m.max(n.abs())) * px_per_n + 24.0;
        sc.dimension(
            "d_h",
            t.p(-c, 0.0),
            t.p(xh, 0.0),
            -dh_off.max(0.5 * rw * k + 20.0),
            &format!("d_h = {} m", num(s.hitch_behind_rear)),
        );
        sc.dimension(
            "h_h",
            t.p(xh - 0.15 * l, 0.0),
            t.p(xh - 0.15 * l, s.hitch_height),
            30.0,
            &format!("h_h = {} m", num(s.hitch_height)),
        );
    }
    // Dimensions along the ground, under it and under the axle loads' arrows: b, c, then L.
    let longest = [s.front, s.rear].iter().flatten().fold(0.0_f64, |m, n| m.max(n.abs())) * px_per_n;
    let off = (0.5 * rw * k + 20.0).max(longest + 24.0);
    sc.dimension("c", t.p(-c, 0.0), t.p(0.0, 0.0), off, &format!("c = {} m", num(c)));
    sc.dimension("b", t.p(0.0, 0.0), t.p(b, 0.0), off, &format!("b = {} m", num(b)));
    sc.dimension("L", t.p(-c, 0.0), t.p(b, 0.0), off + 36.0, &format!("L = {} m", num(l)));
    // h beside the weight's line of action, between the CG and the ground.
    sc.dimension("h", t.p(0.0, 0.0), t.p(0.0, h), -0.2 * c * k, &format!("h = {} m", num(h)));
    [g0[1], g1[1], t.p(-c, 0.0)[1] + off + 56.0, t.p(b, 0.0)[1] + off + 56.0]
        .into_iter()
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Force scale [px/N]: the largest force `max` at most 130 px, and the weight `w` drawn from the
/// CG at height `h_px` ending above the ground.
fn force_scale(max: f64, w: f64, h_px: f64) -> f64 {
    (130.0 / max.max(f64::MIN_POSITIVE)).min(0.8 * h_px / w.max(f64::MIN_POSITIVE))
}

fn bars(sc: &mut Scene, at: P, px_per_n: f64, max: f64, k: f64) {
    let f = nice(max / 2.0);
    sc.scale_bar("force", at, f * px_per_n, &with_unit(f, "N"), INK);
    let m = nice(110.0 / k);
    sc.scale_bar("length", v::add(at, [0.0, 28.0]), m * k, &format!("{} m", num(m)), GREY);
}

/// The free-body diagram of `vdyn loads` on two axles (Gillespie fig. 2-1, eqs. 2-3 and 2-4).
pub fn loads_diagram(case: &AxleLoadCase, r: &AxleLoads) -> Figure {
    let title = if r.pitches_over {
        "Free-body diagram: the vehicle pitches over (no quasi-static answer)"
    } else {
        "Free-body diagram: axle loads"
    };
    let mut sc = Scene::new(title);
    let s = Side {
        weight: r.weight_n,
        gravity: case.gravity,
        b: case.cg_to_front_axle,
        c: case.cg_to_rear_axle,
        h: case.cg_height,
        grade: case.grade.angle,
        accel: case.accel,
        drag: case.drag,
        drag_height: case.drag_height,
        hitch_x: case.hitch_x,
        hitch_z: case.hitch_z,
        hitch_height: case.hitch_height,
        hitch_behind_rear: case.hitch_behind_rear,
        front: r.front_axle_n,
        rear: r.rear_axle_n,
        ground: Ground::Total(r.tractive_force_n),
        lifts: r.lift_off.clone(),
    };
    let max = [
        s.weight,
        s.front.unwrap_or(0.0).abs(),
        s.rear.unwrap_or(0.0).abs(),
        r.tractive_force_n.abs(),
        (s.weight / s.gravity * s.accel).abs(),
        s.drag.abs(),
        s.hitch_x.abs(),
        s.hitch_z.abs(),
    ]
    .into_iter()
    .fold(0.0, f64::max);
    let k = 700.0 / (1.5 * (s.b + s.c));
    let px_per_n = force_scale(max, s.weight, s.h * k * s.grade.cos());
    let low = side(&mut sc, &s, [0.0, 0.0], px_per_n, k);
    let left = -(s.c + 0.6 * (s.b + s.c) + s.hitch_behind_rear) * k;
    bars(&mut sc, [left, low + 30.0], px_per_n, max, k);
    sc.notes.push(format!(
        "Forces on the vehicle, to scale (bar); F_x = {} N is the ground's total force along it (+ forward), drawn under the CG.",
        num(r.tractive_force_n)
    ));
    if r.pitches_over {
        let at = match (r.lift_off_accel_g, r.lift_off_grade_deg) {
            (Some(g), _) => format!("; lift-off begins at a_x = {} g", num(g)),
            (None, Some(d)) => format!("; lift-off begins on a grade of {}°", num(d)),
            _ => String::new(),
        };
        sc.notes.push(format!(
            "The {} axle would need a negative load: it lifts off{at}.",
            r.lift_off.join(" and ")
        ));
    }
    sc.finish()
}

/// The limit `limits_diagram` draws, and its name.
fn braking_limit(r: &Limits) -> (&Limit, &'static str) {
    (&r.at_limits.max_decel_all_brakes, "braking on all wheels")
}

/// The free-body diagram of `vdyn limits` at the all-wheel braking limit (Gillespie ch. 2):
/// the axle loads and ground forces there (friction μ·W at each braked axle when friction limits
/// it); an axle the limit unloads (tipping) is drawn off the ground. `case` is the one
/// [`vdyn::statics::limits()`] solved and `r` its result.
pub fn limits_diagram(case: &LimitCase, r: &Limits) -> Figure {
    let LimitCase {
        mass,
        gravity,
        cg_to_front_axle: b,
        cg_to_rear_axle: c,
        cg_height: h,
        mu,
        grade,
        loads: ref extra,
    } = *case;
    let grade = grade.angle;
    let (lim, name) = braking_limit(r);
    let mut sc = Scene::new(format!("Free-body diagram at the limit: {name}, {} g", num(lim.value_g)));
    let tipping = lim.limited_by == LimitedBy::Tipping;
    let unloaded = lim.rear_axle_n <= 1e-9 * mass * gravity;
    let ground = Ground::PerAxle(lim.front_ground_n, lim.rear_ground_n);
    let s = Side {
        weight: mass * gravity,
        gravity,
        b,
        c,
        h,
        grade,
        accel: lim.accel_mps2,
        drag: extra.drag,
        drag_height: extra.drag_height,
        hitch_x: extra.hitch_x,
        hitch_z: extra.hitch_z,
        hitch_height: extra.hitch_height,
        hitch_behind_rear: extra.hitch_behind_rear,
        front: Some(lim.front_axle_n),
        rear: (!unloaded).then_some(lim.rear_axle_n),
        ground,
        lifts: if unloaded { vec!["rear"] } else { Vec::new() },
    };
    let max = [
        s.weight,
        lim.front_axle_n.abs(),
        lim.rear_axle_n.abs(),
        mass * lim.accel_mps2.abs(),
        extra.drag.abs(),
        extra.hitch_x.abs(),
        extra.hitch_z.abs(),
    ]
    .into_iter()
    .fold(0.0, f64::max);
    let k = 700.0 / (1.5 * (b + c));
    let px_per_n = force_scale(max, s.weight, h * k * grade.cos());
    let low = side(&mut sc, &s, [0.0, 0.0], px_per_n, k);
    let left = -(c + 0.6 * (b + c) + extra.hitch_behind_rear) * k;
    bars(&mut sc, [left, low + 30.0], px_per_n, max, k);
    sc.notes.push(format!(
        "Forces on the vehicle at the limit, to scale (bar); μ = {}: friction μ·W at each braked axle{}.",
        num(mu),
        if tipping { " (the rear axle has unloaded: the limit is tipping)" } else { "" }
    ));
    sc.notes.push(format!(
        "Other limits [g]: acceleration RWD {}, FWD {}, AWD {}; braking front {}, rear {}, all {}.",
        num(r.max_accel_rwd_g),
        num(r.max_accel_fwd_g),
        num(r.max_accel_awd_g),
        num(r.max_decel_front_brakes_g),
        num(r.max_decel_rear_brakes_g),
        num(r.max_decel_all_brakes_g)
    ));
    sc.finish()
}
