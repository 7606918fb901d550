//! The two-axle vehicle from the side (Gillespie fig. 2-1): the free-body diagram of `vdyn loads`
//! and of `vdyn limits` at each of its limits, from the library's cases and results
//! (`vdyn::statics::{axle_loads, limits}`).
//!
//! Drawn facing right, on the ground at its grade (uphill positive: the front is higher). Every
//! force is an arrow at its point of application to one force scale: the weight W with its head
//! at the CG, resolved on a grade into W sin θ along the road and W cos θ into it (thin arrows
//! closing the triangle on W), the axle loads W_f and W_r at the contacts (from below the
//! ground), the ground forces along the ground under the contacts (`loads`: their total F_x,
//! drawn once under the CG, since forces along the ground line have the same moment about any of
//! its points; `limits`: F_xf, F_xr = ±μ W on the driven or braked axles and the rolling
//! resistance R_xf, R_xr = −f_r W on the free ones), the inertia force (W/g)·a_x at the CG
//! against the acceleration (d'Alembert, as Gillespie draws it), the drag D_A at h_a, the hitch
//! loads R_hx and R_hz at the hitch. Lengths b, c, L, h, h_a, h_h, d_h are dimension lines to one
//! length scale. An axle that lifts off is drawn off the ground, with no load arrow.
//!
//! `vdyn limits` reports every limit at once, so its figure has one panel per limit (drive on
//! the left, brakes on the right, the tipping points last), all to the same force and length
//! scales; each panel's parts carry its key (`max_accel_rwd`, …) as `data-panel`.

use super::canvas::{
    Anchor, BLUE, Figure, GREY, INK, ORANGE, P, PALE, RED, Scene, Shape, nice, num, v, with_unit,
};
use vdyn::statics::{AxleLoadCase, AxleLoads, Limit, LimitCase, LimitedBy, Limits};

/// What the side view draws, in SI (the signs of `vdyn::statics::axle_loads`).
#[derive(Debug, Clone, PartialEq)]
struct Side {
    weight: f64,
    gravity: f64,
    b: f64,
    c: f64,
    h: f64,
    /// Grade angle θ [rad] (uphill +).
    grade: f64,
    /// The sin θ and cos θ the library used (exact or small-angle) [-].
    grade_sin: f64,
    grade_cos: f64,
    accel: f64,
    drag: f64,
    drag_height: f64,
    hitch_x: f64,
    hitch_z: f64,
    hitch_height: f64,
    hitch_behind_rear: f64,
    front: Option<f64>,
    rear: Option<f64>,
    /// Ground forces along +x.
    ground: Ground,
    lifts: Vec<&'static str>,
    /// Whether to draw the dimension lines.
    dimensions: bool,
    /// Whether to draw the forces other than the weight.
    forces: bool,
    /// Whether to resolve the weight on the grade.
    resolve_weight: bool,
}

#[derive(Debug, Clone, PartialEq)]
enum Ground {
    /// Their total, drawn once under the CG.
    Total(f64),
    /// One force at each axle that has one.
    Axles(Vec<AxleForce>),
}

/// A ground force along the road at one axle, drawn under its contact.
#[derive(Debug, Clone, PartialEq)]
struct AxleForce {
    /// `F_xf`, `R_xr`, ...
    symbol: &'static str,
    /// At the front axle (else at the rear).
    front: bool,
    /// The force along +x [N].
    value: f64,
    /// Its label, e.g. `F_xf = μ·W_f = 9.704 kN`.
    text: String,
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

/// A thin arrow for a component of a force (a resolved weight), from `tail` to `tip`.
fn component(sc: &mut Scene, symbol: &str, tail: P, tip: P, text: &str, side: P) {
    let g = sc.group("component", symbol);
    let d = v::unit(v::sub(tip, tail));
    sc.line(g, tail, tip, GREY, 1.4, 0.0);
    let base = v::sub(tip, v::mul(d, 8.0));
    let w = v::mul(v::perp(d), 3.0);
    sc.push(
        g,
        Shape::Poly { points: vec![tip, v::add(base, w), v::sub(base, w)], closed: true },
        None,
        Some(GREY),
        0.0,
    );
    sc.label(g, v::mul(v::add(tail, tip), 0.5), side, text, GREY);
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

    // Forces. The weight comes down onto the CG (its head there), so that it never reaches the
    // ground whatever the scale.
    let up = t.d(0.0, 1.0);
    let fwd = t.d(1.0, 0.0);
    let w_tail = v::sub(cg, [0.0, s.weight * px_per_n]);
    sc.arrow("force", "W", w_tail, cg, INK, &format!("W = {}", with_unit(s.weight, "N")), true);
    if s.grade != 0.0 && s.resolve_weight {
        // W = W cos θ into the road + W sin θ down the slope: the triangle on W.
        let (ws, wc) = (s.weight * s.grade_sin, s.weight * s.grade_cos);
        let knee = v::add(cg, v::mul(up, wc * px_per_n));
        let start = v::add(knee, v::mul(fwd, ws * px_per_n));
        let away = v::mul(fwd, s.grade.signum());
        component(sc, "W_sin", start, knee, &format!("W sin θ = {}", with_unit(ws.abs(), "N")), up);
        component(sc, "W_cos", knee, cg, &format!("W cos θ = {}", with_unit(wc, "N")), away);
    }
    for (sym, x, load, side) in [("W_f", b, s.front, 1.0), ("W_r", -c, s.rear, -1.0)] {
        if let Some(n) = load.filter(|_| s.forces) {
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
    let below = v::mul(up, -15.0);
    let ground_forces: Vec<(&str, f64, f64, String)> = match &s.ground {
        Ground::Total(f) => vec![("F_x", 0.0, *f, format!("F_x = {}", with_unit(f.abs(), "N")))],
        Ground::Axles(list) => {
            list.iter().map(|a| (a.symbol, if a.front { b } else { -c }, a.value, a.text.clone())).collect()
        }
    };
    for (sym, x, f, text) in ground_forces {
        if f != 0.0 && s.forces {
            let at = v::add(t.p(x, 0.0), below);
            sc.arrow("force", sym, at, v::add(at, v::mul(fwd, f * px_per_n)), BLUE, &text, false);
        }
    }
    let inertia = s.weight / s.gravity * s.accel;
    if inertia != 0.0 && s.forces {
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
        if s.forces {
            sc.arrow(
                "force",
                "D_A",
                v::add(at, v::mul(fwd, s.drag * px_per_n)),
                at,
                RED,
                &format!("D_A = {}", with_unit(s.drag.abs(), "N")),
                true,
            );
        }
        if s.dimensions {
            sc.dimension(
                "h_a",
                t.p(xf + 0.12 * l, 0.0),
                t.p(xf + 0.12 * l, s.drag_height),
                -(0.2 * l * k + 30.0),
                &format!("h_a = {} m", num(s.drag_height)),
            );
        }
    }
    if s.hitch_x != 0.0 || s.hitch_z != 0.0 {
        let xh = -c - s.hitch_behind_rear;
        let hitch = t.p(xh, s.hitch_height);
        let bar = sc.group("", "");
        sc.line(bar, t.p(xr, s.hitch_height), hitch, INK, 2.4, 0.0);
        sc.marker("hitch", hitch, 4.0, INK, "", [0.0, 0.0]);
        if s.hitch_x != 0.0 && s.forces {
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
        if s.hitch_z != 0.0 && s.forces {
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
        if s.dimensions {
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
    }
    // Dimensions along the ground, under it and under the axle loads' arrows: b, c, then L.
    let longest = [s.front, s.rear].iter().flatten().fold(0.0_f64, |m, n| m.max(n.abs())) * px_per_n;
    let off = (0.5 * rw * k + 20.0).max(longest + 24.0);
    if s.dimensions {
        sc.dimension("c", t.p(-c, 0.0), t.p(0.0, 0.0), off, &format!("c = {} m", num(c)));
        sc.dimension("b", t.p(0.0, 0.0), t.p(b, 0.0), off, &format!("b = {} m", num(b)));
        sc.dimension("L", t.p(-c, 0.0), t.p(b, 0.0), off + 36.0, &format!("L = {} m", num(l)));
        // h beside the weight's line of action, between the CG and the ground.
        sc.dimension("h", t.p(0.0, 0.0), t.p(0.0, h), -0.2 * c * k, &format!("h = {} m", num(h)));
    }
    let under = if s.dimensions { off + 56.0 } else { longest + 10.0 };
    [g0[1], g1[1], t.p(-c, 0.0)[1] + under, t.p(b, 0.0)[1] + under]
        .into_iter()
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The longest force arrow of the limits' panels [px].
const LONGEST: f64 = 200.0;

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
        grade_sin: case.grade.sin,
        grade_cos: case.grade.cos,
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
        dimensions: true,
        forces: true,
        resolve_weight: true,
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
    let px_per_n = 130.0 / max.max(f64::MIN_POSITIVE);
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

/// How a limit uses the axles.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Use {
    /// The axles marked true drive at F = +μ N.
    Drive(bool, bool),
    /// The axles marked true brake at F = −μ N.
    Brake(bool, bool),
    /// A tipping point: one axle unloaded, the ground force the motion needs on the other.
    Tip,
}

/// One panel of [`limits_diagram`]: the key of the limit in the result, its name, how it uses
/// the axles, and the limit (`None`: it does not exist).
struct Panel<'a> {
    key: &'static str,
    name: &'static str,
    uses: Use,
    limit: Option<&'a Limit>,
}

/// The panels of [`limits_diagram`] in reading order, two to a row: drive beside braking on the
/// same axles, then the two tipping points.
fn panels(r: &Limits) -> [Panel<'_>; 8] {
    let d = &r.at_limits;
    let p = |key, name, uses, limit| Panel { key, name, uses, limit };
    [
        p("max_accel_rwd", "rear-wheel drive", Use::Drive(false, true), Some(&d.max_accel_rwd)),
        p("max_decel_rear_brakes", "rear brakes", Use::Brake(false, true), Some(&d.max_decel_rear_brakes)),
        p("max_accel_fwd", "front-wheel drive", Use::Drive(true, false), Some(&d.max_accel_fwd)),
        p("max_decel_front_brakes", "front brakes", Use::Brake(true, false), Some(&d.max_decel_front_brakes)),
        p("max_accel_awd", "all-wheel drive", Use::Drive(true, true), Some(&d.max_accel_awd)),
        p("max_decel_all_brakes", "all brakes", Use::Brake(true, true), Some(&d.max_decel_all_brakes)),
        p("tip_accel", "tipping backward", Use::Tip, d.tip_accel.as_ref()),
        p("tip_decel", "tipping forward", Use::Tip, d.tip_decel.as_ref()),
    ]
}

/// The ground forces of one limit: μ·W on the driven or braked axles, f_r·W on the free ones, or
/// at a tipping limit the whole ground force on the axle still loaded.
fn limit_ground(uses: Use, lim: &Limit, rolling_resistance: f64) -> Vec<AxleForce> {
    let tipping = uses == Use::Tip || lim.limited_by == LimitedBy::Tipping;
    let (front_worked, rear_worked) = match uses {
        Use::Drive(f, r) | Use::Brake(f, r) => (f, r),
        Use::Tip => (false, false),
    };
    let mut out = Vec::new();
    for (front, value, worked) in
        [(true, lim.front_ground_n, front_worked), (false, lim.rear_ground_n, rear_worked)]
    {
        if value == 0.0 {
            continue;
        }
        let load = if front { "W_f" } else { "W_r" };
        let (symbol, text) = if tipping {
            let s = if front { "F_xf" } else { "F_xr" };
            (s, format!("{s} = {}", with_unit(value.abs(), "N")))
        } else if worked {
            let s = if front { "F_xf" } else { "F_xr" };
            (s, format!("{s} = μ·{load} = {}", with_unit(value.abs(), "N")))
        } else if rolling_resistance > 0.0 {
            let s = if front { "R_xf" } else { "R_xr" };
            (s, format!("{s} = f_r·{load} = {}", with_unit(value.abs(), "N")))
        } else {
            let s = if front { "F_xf" } else { "F_xr" };
            (s, format!("{s} = {}", with_unit(value.abs(), "N")))
        };
        out.push(AxleForce { symbol, front, value, text });
    }
    out
}

/// The free-body diagrams of `vdyn limits` (Gillespie ch. 2), one panel per limit the command
/// reports, all to one force scale and one length scale: the axle loads and ground forces at the
/// limit (friction μ·W at each driven or braked axle when friction limits it, rolling resistance
/// f_r·W at a free one), the inertia force of the limit's acceleration, drag and hitch loads; an
/// axle the limit unloads (tipping) is drawn off the ground. A first panel gives the dimension
/// lines and the weight resolved on the grade. `case` is the one [`vdyn::statics::limits()`] solved and `r` its result.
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
    let w = mass * gravity;
    let list = panels(r);
    let grounds: Vec<Vec<AxleForce>> = list
        .iter()
        .map(|p| p.limit.map_or_else(Vec::new, |l| limit_ground(p.uses, l, extra.rolling_resistance)))
        .collect();
    // One force scale for every panel: the largest force of any of them at `LONGEST`.
    let max = list
        .iter()
        .zip(&grounds)
        .filter_map(|(p, g)| p.limit.map(|l| (l, g)))
        .flat_map(|(l, g)| {
            [l.front_axle_n.abs(), l.rear_axle_n.abs(), (mass * l.accel_mps2).abs()]
                .into_iter()
                .chain(g.iter().map(|a| a.value.abs()))
        })
        .chain([w, extra.drag.abs(), extra.hitch_x.abs(), extra.hitch_z.abs()])
        .filter(|x| x.is_finite())
        .fold(0.0, f64::max);
    let px_per_n = LONGEST / max.max(f64::MIN_POSITIVE);
    let k = 360.0 / (b + c);
    let side_of = |accel: f64, front: Option<f64>, rear: Option<f64>, ground, lifts| Side {
        weight: w,
        gravity,
        b,
        c,
        h,
        grade: grade.angle,
        grade_sin: grade.sin,
        grade_cos: grade.cos,
        accel,
        drag: extra.drag,
        drag_height: extra.drag_height,
        hitch_x: extra.hitch_x,
        hitch_z: extra.hitch_z,
        hitch_height: extra.hitch_height,
        hitch_behind_rear: extra.hitch_behind_rear,
        front,
        rear,
        ground,
        lifts,
        dimensions: false,
        forces: true,
        resolve_weight: false,
    };
    // The geometry once, with the weight resolved on the grade; then each limit's forces. Each
    // panel is drawn and its labels placed on its own, then set in a grid.
    let mut geometry = Scene::new("");
    geometry.panel = "geometry".to_string();
    let s = Side {
        dimensions: true,
        forces: false,
        resolve_weight: true,
        ..side_of(0.0, None, None, Ground::Axles(Vec::new()), Vec::new())
    };
    side(&mut geometry, &s, [0.0, 0.0], px_per_n, k);
    let geometry_caption = if grade.angle == 0.0 {
        "the vehicle: dimensions and weight".to_string()
    } else {
        format!(
            "the vehicle on the grade: dimensions and weight, resolved (θ = {}°)",
            num(grade.angle.to_degrees())
        )
    };
    let ext = geometry.settle().unwrap_or([0.0, 0.0, 1.0, 1.0]);
    let mut drawn: Vec<(Scene, [f64; 4], String)> = vec![(geometry, ext, geometry_caption)];
    for (p, ground) in list.iter().zip(grounds) {
        let mut sc = Scene::new("");
        sc.panel = p.key.to_string();
        let caption = match p.limit {
            None => {
                let g = sc.group("", "");
                sc.text(g, [0.0, 0.0], "never: the CG is on the ground", 14.0, Anchor::Start, GREY);
                format!("{}: none", p.name)
            }
            Some(lim) => {
                let unloaded = |n: f64| n <= 1e-9 * w;
                let mut lifts = Vec::new();
                if unloaded(lim.front_axle_n) {
                    lifts.push("front");
                }
                if unloaded(lim.rear_axle_n) {
                    lifts.push("rear");
                }
                let s = side_of(
                    lim.accel_mps2,
                    (!unloaded(lim.front_axle_n)).then_some(lim.front_axle_n),
                    (!unloaded(lim.rear_axle_n)).then_some(lim.rear_axle_n),
                    Ground::Axles(ground),
                    lifts,
                );
                side(&mut sc, &s, [0.0, 0.0], px_per_n, k);
                let what = match p.uses {
                    Use::Drive(..) => "max acceleration",
                    Use::Brake(..) => "max deceleration",
                    Use::Tip if p.key == "tip_decel" => "deceleration (rear axle unloads)",
                    Use::Tip => "acceleration (front axle unloads)",
                };
                let by = match (p.uses, lim.limited_by) {
                    (Use::Tip, _) => "",
                    (Use::Drive(..), _) if lim.value_g < 0.0 => ": the driven wheels slide, it rolls back",
                    (_, LimitedBy::Tipping) => ", limited by tipping",
                    (_, LimitedBy::Traction) => ", limited by traction",
                };
                format!("{}: {what} {} g{by}", p.name, num(lim.value_g))
            }
        };
        let ext = sc.settle().unwrap_or([0.0, 0.0, 1.0, 1.0]);
        drawn.push((sc, ext, caption));
    }
    let (gap, caption_h) = (40.0, 30.0);
    let wide = |e: &[f64; 4], cap: &str| (e[2] - e[0]).max(crate::typeset::text_width(15.0, cap) + 4.0);
    // The limits two to a row, under the geometry.
    let mut col_w = [0.0_f64; 2];
    let mut row_h = vec![0.0_f64; (drawn.len() - 1).div_ceil(2)];
    for (i, (_, e, cap)) in drawn.iter().enumerate().skip(1) {
        col_w[(i - 1) % 2] = col_w[(i - 1) % 2].max(wide(e, cap));
        row_h[(i - 1) / 2] = row_h[(i - 1) / 2].max(e[3] - e[1] + caption_h);
    }
    let total_w = col_w[0] + gap + col_w[1];
    let mut cells: Vec<(P, f64)> = Vec::new();
    let first = &drawn[0];
    cells.push(([0.5 * (total_w - wide(&first.1, &first.2)), 0.0], wide(&first.1, &first.2)));
    let mut y = first.1[3] - first.1[1] + caption_h + gap;
    for rh in &row_h {
        cells.push(([0.0, y], col_w[0]));
        cells.push(([col_w[0] + gap, y], col_w[1]));
        y += rh + gap;
    }
    let mut out = Scene::new(format!(
        "Free-body diagrams at the traction, braking and tipping limits (μ = {})",
        num(mu)
    ));
    for ((sc, e, cap), (at, cw)) in drawn.into_iter().zip(cells) {
        out.panel = sc.panel.clone();
        let g = out.group("caption", &sc.panel);
        out.text(g, [at[0], at[1] + 10.0], cap, 15.0, Anchor::Start, INK);
        // Centred in its cell, under its caption.
        let dx = at[0] + 0.5 * (cw - (e[2] - e[0])) - e[0];
        let dy = at[1] + caption_h - e[1];
        out.absorb(sc, [dx, dy]);
    }
    let bottom = y;
    out.panel.clear();
    bars(&mut out, [0.0, bottom], px_per_n, max, k);
    out.notes.push(format!(
        "Forces on the vehicle at each limit, all to one scale (bar); μ = {}: friction μ·W at each driven or braked axle{}.",
        num(mu),
        if extra.rolling_resistance > 0.0 {
            format!(", rolling resistance f_r·W = {}·W at each free-rolling one", num(extra.rolling_resistance))
        } else {
            String::new()
        }
    ));
    out.notes.push(
        "At a tipping point one axle is unloaded and the other carries the whole ground force the motion needs; the dimensions are those of the first panel."
            .to_string(),
    );
    if r.tips_at_rest {
        out.notes.push(
            "On this grade an axle is unloaded even at rest: the vehicle tips over by itself, and every limit describes an impossible state."
                .to_string(),
        );
    }
    out.finish()
}
