//! Top views: the wheel-centre velocities of `vdyn kinematics` with the instant centre, and the
//! steady-turn steering geometry of `vdyn steering` (`vdyn::kinematics`).
//!
//! Drawn in the body axes of the command's convention, seen from above with x to the right:
//! SAE J670's y (right of the driver) points down the page, ISO 8855's y (left) up it. Lengths
//! are to one length scale, velocities to one velocity scale, each with its bar.

use super::canvas::{BLUE, DARK, Figure, GREEN, GREY, INK, ORANGE, P, PALE, RED, Scene, Shape, nice, num, v};
use vdyn::frames::Convention;
use vdyn::kinematics::report::{KinematicsCase, KinematicsReport};
use vdyn::kinematics::steering::{SteadyTrailer, TurnGeometry};
use vdyn::kinematics::wheels::{Wheel, rotate};

/// Convention axes [m] to the page [px].
#[derive(Debug, Clone, Copy)]
struct Map {
    /// px per m.
    k: f64,
    /// +1: y down the page (SAE); −1: y up it (ISO).
    sigma: f64,
}

impl Map {
    fn new(k: f64, convention: Convention) -> Self {
        Map { k, sigma: if convention == Convention::Sae { 1.0 } else { -1.0 } }
    }
    /// A point.
    fn p(&self, q: [f64; 2]) -> P {
        [q[0] * self.k, self.sigma * q[1] * self.k]
    }
    /// A direction (unit length kept).
    fn d(&self, q: [f64; 2]) -> P {
        [q[0], self.sigma * q[1]]
    }
}

/// A rigid frame in the drawing: its origin and angle in the first body's axes.
#[derive(Debug, Clone, Copy)]
struct Frame {
    origin: [f64; 2],
    angle: f64,
}

impl Frame {
    fn point(&self, q: [f64; 2]) -> [f64; 2] {
        let r = rotate(q, self.angle);
        [self.origin[0] + r[0], self.origin[1] + r[1]]
    }
}

/// A wheel drawn as a rectangle 0.6 m × 0.2 m at `c` with heading `angle` (convention axes).
fn wheel(sc: &mut Scene, m: &Map, f: &Frame, c: [f64; 2], angle: f64) {
    let g = sc.group("", "");
    let (hl, hw) = (0.3, 0.1);
    let pts: Vec<P> = [[hl, hw], [hl, -hw], [-hl, -hw], [-hl, hw]]
        .iter()
        .map(|q| {
            let r = rotate(*q, angle);
            m.p(f.point([c[0] + r[0], c[1] + r[1]]))
        })
        .collect();
    sc.push(g, Shape::Poly { points: pts, closed: true }, Some(INK), Some(DARK), 1.4);
}

/// A body outline: a rectangle from x0 to x1, half width hw (in frame `f`).
fn outline(sc: &mut Scene, m: &Map, f: &Frame, x0: f64, x1: f64, hw: f64) {
    let g = sc.group("", "");
    let pts: Vec<P> = [[x1, hw], [x1, -hw], [x0, -hw], [x0, hw]].iter().map(|q| m.p(f.point(*q))).collect();
    sc.push(g, Shape::Poly { points: pts, closed: true }, Some(INK), Some(PALE), 1.6);
}

/// The axes' note.
fn axes_note(convention: Convention) -> &'static str {
    match convention {
        Convention::Sae => {
            "SAE J670 body axes seen from above: x forward (right), y right of the driver (down the page); angles clockwise"
        }
        Convention::Iso => {
            "ISO 8855 body axes seen from above: x forward (right), y left of the driver (up the page); angles counter-clockwise"
        }
    }
}

/// A small x–y axis cross at `at` (page), labelled.
fn axis_cross(sc: &mut Scene, m: &Map, at: P) {
    let g = sc.group("axes", "");
    for (d, name) in [([1.0, 0.0], "x"), ([0.0, 1.0], "y")] {
        let tip = v::add(at, v::mul(m.d(d), 34.0));
        sc.line(g, at, tip, GREY, 1.2, 0.0);
        sc.text(g, v::add(tip, v::mul(m.d(d), 9.0)), name, 13.0, super::canvas::Anchor::Middle, GREY);
    }
}

/// The velocity diagram of `vdyn kinematics`: the body from above, the velocity of every wheel
/// centre and of the CG to one velocity scale with each wheel's slip angle, the wheels' axle
/// lines (perpendicular to their planes) and the instant centre of the body, or a note when the
/// axle lines do not meet in it (side slip) or it is at infinity (no yaw rate); trailers on
/// their hitches.
pub fn kinematics_diagram(case: &KinematicsCase, rep: &KinematicsReport) -> Figure {
    let mut sc = Scene::new(format!("Wheel-centre velocities: {}", rep.vehicle));
    let g = &case.geometry;
    let (a, b) = (g.cg_to_front_axle, g.cg_to_rear_axle);
    let wb = a + b;
    // Each trailer's frame in the tractor's CG axes.
    let mut frames = Vec::new();
    let mut towing = Frame { origin: [0.0, 0.0], angle: 0.0 };
    let mut towing_back = 0.0;
    for (tg, h) in &case.trailers {
        let hitch = towing.point([-(towing_back + tg.hitch_behind), 0.0]);
        let f = Frame { origin: hitch, angle: towing.angle + h.angle };
        frames.push((f, *tg));
        towing = f;
        towing_back = tg.length;
    }
    let ic = case.motion.instant_centre();
    let mut extent = wb * 1.5;
    let mut xs = vec![a + 0.25 * wb, -b - 0.25 * wb];
    let mut ys = vec![g.track_front.max(g.track_rear)];
    for (f, tg) in &frames {
        let p = f.point([-tg.length - 0.6, 0.0]);
        xs.push(p[0]);
        ys.push(p[1].abs() + tg.track);
    }
    let x_span =
        xs.iter().fold(f64::NEG_INFINITY, |m, x| m.max(*x)) - xs.iter().fold(f64::INFINITY, |m, x| m.min(*x));
    extent = extent.max(x_span);
    let ic_drawn = ic.filter(|c| c[0].hypot(c[1]) <= 5.0 * extent);
    let span = match ic_drawn {
        Some(c) => extent.max(c[0].hypot(c[1]) + 0.5 * extent),
        None => extent,
    };
    let k = (760.0 / span).clamp(4.0, 140.0);
    let m = Map::new(k, case.convention);
    let tractor = Frame { origin: [0.0, 0.0], angle: 0.0 };

    let hw = 0.5 * g.track_front.max(g.track_rear) + 0.15;
    outline(&mut sc, &m, &tractor, -b - 0.22 * wb, a + 0.22 * wb, hw);
    for (f, tg) in &frames {
        let back = -tg.length - 0.5;
        outline(&mut sc, &m, f, back, -0.35_f64.min(0.3 * tg.length).max(back + 0.3), 0.5 * tg.track + 0.15);
        let bar = sc.group("", "");
        sc.line(
            bar,
            m.p(f.point([0.0, 0.0])),
            m.p(f.point([-0.35_f64.min(0.3 * tg.length), 0.0])),
            INK,
            2.0,
            0.0,
        );
    }

    // Every wheel: its frame, position, heading.
    struct W {
        name: String,
        frame: Frame,
        pos: [f64; 2],
        steer: f64,
        vel: [f64; 2],
        slip: Option<f64>,
        holds: bool,
    }
    let mut wheels = Vec::new();
    for (i, w) in rep.wheels.iter().enumerate() {
        let frame = if i < 4 { tractor } else { frames.get((i - 4) / 2).map_or(tractor, |f| f.0) };
        wheels.push(W {
            name: w.name.clone(),
            frame,
            pos: w.position_m,
            steer: w.steer_deg.to_radians(),
            vel: rotate(w.velocity_body, frame.angle),
            slip: w.slip_angle_deg,
            holds: w.constraint_holds,
        });
    }
    let speeds = wheels
        .iter()
        .map(|w| w.vel[0].hypot(w.vel[1]))
        .chain(std::iter::once(rep.cg_velocity_body_mps[0].hypot(rep.cg_velocity_body_mps[1])));
    let vmax = speeds.fold(0.0, f64::max);
    // At rest nothing is drawn to the velocity scale.
    let px_per_mps = if vmax > 0.0 { (0.55 * wb * k).max(60.0) / vmax } else { 1.0 };

    // Axle lines first (under the wheels), to the instant centre when it is drawn.
    for w in &wheels {
        let c = w.frame.point(w.pos);
        let heading = rotate([1.0, 0.0], w.frame.angle + w.steer);
        let across = [-heading[1], heading[0]];
        let g = sc.group("axle-line", &w.name);
        match ic_drawn {
            Some(icp) if w.holds => {
                let beyond = [icp[0] + (icp[0] - c[0]) * 0.08, icp[1] + (icp[1] - c[1]) * 0.08];
                sc.line(g, m.p(c), m.p(beyond), GREY, 1.0, 6.0);
            }
            // Side slip: long enough to show that they miss the instant centre.
            Some(icp) => {
                let d = (icp[0] - c[0]) * across[0] + (icp[1] - c[1]) * across[1];
                let end = [c[0] + across[0] * 1.1 * d, c[1] + across[1] * 1.1 * d];
                sc.line(g, m.p(c), m.p(end), GREY, 1.0, 6.0);
            }
            None => {
                let l = 1.1 * hw.max(0.25 * extent);
                let (p0, p1) = (
                    [c[0] - across[0] * l, c[1] - across[1] * l],
                    [c[0] + across[0] * l, c[1] + across[1] * l],
                );
                sc.line(g, m.p(p0), m.p(p1), GREY, 1.0, 6.0);
            }
        }
    }
    for w in &wheels {
        wheel(&mut sc, &m, &w.frame, w.pos, w.steer);
    }
    for (f, _) in &frames {
        sc.marker("hitch", m.p(f.origin), 5.0, INK, "hitch", m.d([-0.3, 1.0]));
    }
    sc.marker("CG", [0.0, 0.0], 6.0, INK, "", [0.0, 0.0]);
    let cgv = rep.cg_velocity_body_mps;
    let beta = rep.sideslip_deg.map_or(String::new(), |bd| format!(", β = {}°", num(bd)));
    if cgv[0].hypot(cgv[1]) > 0.0 {
        sc.arrow(
            "velocity",
            "CG",
            [0.0, 0.0],
            v::mul(m.d(cgv), px_per_mps),
            GREEN,
            &format!("v_G = {} m/s{beta}", num(cgv[0].hypot(cgv[1]))),
            false,
        );
    }
    for w in &wheels {
        let c = m.p(w.frame.point(w.pos));
        let speed = w.vel[0].hypot(w.vel[1]);
        let slip = w.slip.map_or(String::new(), |s| format!(", α = {}°", num(s)));
        let colour = if w.holds { GREEN } else { ORANGE };
        // The wheel's heading, dashed, as long as its velocity arrow: the slip angle α lies
        // between the two.
        let heading = m.d(rotate([1.0, 0.0], w.frame.angle + w.steer));
        let hg = sc.group("heading", &w.name);
        sc.line(hg, c, v::add(c, v::mul(heading, speed * px_per_mps)), GREY, 1.0, 4.0);
        if speed > 0.0 {
            sc.arrow(
                "velocity",
                &w.name,
                c,
                v::add(c, v::mul(m.d(w.vel), px_per_mps)),
                colour,
                &format!("v = {} m/s{slip}", num(speed)),
                false,
            );
        } else {
            let g = sc.group("velocity", &w.name);
            sc.label(g, c, [0.0, -1.0], "at rest", colour);
        }
    }
    let slipping: Vec<&str> = wheels.iter().filter(|w| !w.holds).map(|w| w.name.as_str()).collect();
    match (ic, ic_drawn) {
        (Some(_), Some(c)) => {
            let r = c[0].hypot(c[1]);
            let text = format!("instant centre, {} m from the CG", num(r));
            sc.marker(
                "instant-centre",
                m.p(c),
                6.0,
                RED,
                &text,
                m.d([c[0] / r.max(1e-9), c[1] / r.max(1e-9)]),
            );
            sc.notes.push(format!(
                "Instant centre at x = {} m, y = {} m from the CG (the body point at rest: −v_y/r, v_x/r).",
                num(c[0]),
                num(c[1])
            ));
        }
        (Some(c), None) => sc.notes.push(format!(
            "Instant centre at x = {} m, y = {} m from the CG: beyond the figure.",
            num(c[0]),
            num(c[1])
        )),
        (None, _) => {
            sc.notes.push("r = 0: the body translates; the instant centre is at infinity.".to_string())
        }
    }
    if slipping.is_empty() {
        sc.notes.push(
            "Every wheel rolls without side slip: its axle line passes through the instant centre."
                .to_string(),
        );
    } else {
        sc.notes.push(format!(
            "The axle lines do not meet in one point: side slip (α ≠ 0) at {}.",
            slipping.join(", ")
        ));
    }
    // Scale bars under the drawing.
    let low = wheels
        .iter()
        .map(|w| m.p(w.frame.point(w.pos))[1])
        .chain(ic_drawn.map(|c| m.p(c)[1]))
        .fold(hw * k, f64::max);
    let left = xs.iter().fold(f64::INFINITY, |a, x| a.min(*x)) * k;
    if vmax > 0.0 {
        let bar_v = nice(0.4 * vmax);
        sc.scale_bar(
            "velocity",
            [left, low + 70.0],
            bar_v * px_per_mps,
            &format!("{} m/s", num(bar_v)),
            GREEN,
        );
    }
    let bar_l = nice(110.0 / k);
    sc.scale_bar("length", [left, low + 98.0], bar_l * k, &format!("{} m", num(bar_l)), GREY);
    axis_cross(&mut sc, &m, [left + 200.0, low + 60.0]);
    sc.notes.push(axes_note(case.convention).to_string());
    sc.finish()
}

/// A trailer in a steady turn, as `vdyn steering` takes it.
#[derive(Debug, Clone, PartialEq)]
pub struct SteeringTrailer {
    /// Hitch behind the tractor's rear axle centre [m] (negative: ahead of it).
    pub hitch_behind_rear_axle: f64,
    /// Hitch to trailer axle l_t [m].
    pub length: f64,
    /// Trailer track [m].
    pub track: f64,
    /// The steady state the library computed.
    pub steady: SteadyTrailer,
}

/// Points on the circle about `c` of radius `r` [m] from angle `a0` to `a1` [rad] (convention
/// axes), on the page.
fn arc(m: &Map, c: [f64; 2], r: f64, a0: f64, a1: f64) -> Vec<P> {
    (0..=60)
        .map(|i| {
            let t = a0 + (a1 - a0) * f64::from(i) / 60.0;
            m.p([c[0] + r * t.cos(), c[1] + r * t.sin()])
        })
        .collect()
}

/// The steering diagram of `vdyn steering`: the vehicle from above at the rear axle centre,
/// each wheel steered for rolling without side slip, the lines from the turn centre to every
/// wheel (perpendicular to it), the turn radius R, both front angles δ_i and δ_o (and the rear
/// angles with four-wheel steering); with a trailer, its steady position, the paths of the
/// tractor's rear axle centre and of the trailer axle, and the off-tracking between them.
pub fn steering_diagram(
    convention: Convention,
    turn: &TurnGeometry,
    trailer: Option<&SteeringTrailer>,
) -> Figure {
    let mut sc = Scene::new("Steady-turn steering geometry (Ackermann)");
    let (l, t) = (turn.wheelbase, turn.track);
    let c = turn.turn_centre;
    // A turn centre far from the vehicle is not drawn: the vehicle would shrink to a dot.
    let far = c[0].hypot(c[1]) > 15.0 * l;
    let mut span = if far { 6.0 * l } else { (1.5 * l).max(c[0].hypot(c[1]) + 0.6 * l) };
    if let Some(tr) = trailer {
        span =
            span.max(if far { 0.0 } else { c[0].hypot(c[1]) } + tr.length + tr.hitch_behind_rear_axle.abs());
    }
    // The end of a ray from a wheel towards the turn centre: the centre itself, or 4 L towards it.
    let toward_c = |p: [f64; 2]| {
        if far {
            let (dx, dy) = (c[0] - p[0], c[1] - p[1]);
            let n = dx.hypot(dy);
            [p[0] + 4.0 * l * dx / n, p[1] + 4.0 * l * dy / n]
        } else {
            c
        }
    };
    let k = (820.0 / span).clamp(3.0, 140.0);
    let m = Map::new(k, convention);
    let body = Frame { origin: [0.0, 0.0], angle: 0.0 };
    let hw = 0.5 * t + 0.15;
    outline(&mut sc, &m, &body, -0.22 * l, 1.22 * l, hw);
    let tf =
        trailer.map(|tr| Frame { origin: [-tr.hitch_behind_rear_axle, 0.0], angle: tr.steady.hitch_angle });
    if let (Some(tr), Some(f)) = (trailer, tf) {
        let front = (-0.3_f64).max(-0.3 * tr.length);
        outline(&mut sc, &m, &f, -tr.length - 0.5, front, 0.5 * tr.track + 0.15);
        let g = sc.group("", "");
        sc.line(g, m.p(f.origin), m.p(f.point([front, 0.0])), INK, 2.0, 0.0);
    }
    // Paths about the turn centre: the tractor's rear axle centre and the trailer axle.
    let toward = (-c[1]).atan2(-c[0]);
    if let (Some(tr), Some(f), false) = (trailer, tf, far) {
        let axle = f.point([-tr.length, 0.0]);
        let mut trail = (axle[1] - c[1]).atan2(axle[0] - c[0]);
        // The same turn as `toward`, within half a turn of it.
        while trail - toward > std::f64::consts::PI {
            trail -= std::f64::consts::TAU;
        }
        while toward - trail > std::f64::consts::PI {
            trail += std::f64::consts::TAU;
        }
        let (lo, hi) = (toward.min(trail) - 0.3, toward.max(trail) + 0.3);
        for (name, r, colour) in [
            ("rear-axle-path", turn.rear_axle_radius, BLUE),
            ("trailer-axle-path", tr.steady.axle_radius, ORANGE),
        ] {
            let g = sc.group("path", name);
            sc.push(g, Shape::Poly { points: arc(&m, c, r, lo, hi), closed: false }, Some(colour), None, 1.4);
        }
    }
    let wheels = [Wheel::FrontLeft, Wheel::FrontRight, Wheel::RearLeft, Wheel::RearRight];
    for w in wheels {
        let p = turn.wheel_position(w, convention);
        let g = sc.group("ray", w.name());
        sc.line(g, m.p(toward_c(p)), m.p(p), GREY, 1.0, 6.0);
    }
    if let (Some(tr), Some(f)) = (trailer, tf) {
        let g = sc.group("ray", "trailer");
        let axle = f.point([-tr.length, 0.0]);
        sc.line(g, m.p(toward_c(axle)), m.p(axle), GREY, 1.0, 6.0);
        for side in [1.0, -1.0] {
            wheel(&mut sc, &m, &f, [-tr.length, side * 0.5 * tr.track], 0.0);
        }
        sc.marker("hitch", m.p(f.origin), 5.0, INK, "hitch", m.d([-0.3, -1.0]));
    }
    for w in wheels {
        wheel(&mut sc, &m, &body, turn.wheel_position(w, convention), turn.steer.of(w));
    }
    // Turn radius R: from the turn centre to the centreline, along the line x = x_c.
    if far {
        sc.notes.push(format!(
            "The turn centre, R = {} m from the centreline, is beyond the figure: the rays point to it.",
            num(turn.radius.abs())
        ));
    }
    let foot = [c[0], 0.0];
    let gr = sc.group("", "");
    sc.line(gr, m.p(foot), m.p([c[0] - 0.3, 0.0]), GREY, 0.8, 0.0);
    let side = if c[0] < 0.5 * l { -1.0 } else { 1.0 };
    let dim_off = side * (0.35 * l * k).max(30.0) * if (m.sigma * c[1]) > 0.0 { 1.0 } else { -1.0 };
    if !far {
        sc.dimension("R", m.p(foot), m.p(c), dim_off, &format!("R = {} m", num(turn.radius.abs())));
        sc.marker("turn-centre", m.p(c), 6.0, RED, "turn centre", m.d([0.0, c[1].signum()]));
    }
    // Front angles, measured from the body's x axis at each front wheel.
    let inner_is_left = (turn.wheel_position(Wheel::FrontLeft, convention)[1] - c[1]).abs()
        < (turn.wheel_position(Wheel::FrontRight, convention)[1] - c[1]).abs();
    let mut angles = vec![
        (Wheel::FrontLeft, if inner_is_left { "δ_i" } else { "δ_o" }),
        (Wheel::FrontRight, if inner_is_left { "δ_o" } else { "δ_i" }),
    ];
    if turn.rear_steer_ratio != 0.0 {
        angles.push((Wheel::RearLeft, "δ_rl"));
        angles.push((Wheel::RearRight, "δ_rr"));
    }
    for (w, sym) in angles {
        let p = m.p(turn.wheel_position(w, convention));
        let d = turn.steer.of(w);
        let g = sc.group("", "");
        let radius = (0.45 * l * k).clamp(34.0, 90.0);
        sc.line(g, p, v::add(p, [radius + 14.0, 0.0]), GREY, 0.8, 3.0);
        let a1 = m.sigma * d;
        sc.angle(
            sym,
            p,
            radius,
            0.0_f64.min(a1),
            0.0_f64.max(a1),
            &format!("{sym} = {}°", num(d.to_degrees().abs())),
        );
    }
    if let (Some(tr), true) = (trailer, far) {
        sc.notes.push(format!(
            "Off-tracking of the trailer axle inside the tractor's rear axle centre: {} m (hitch angle γ = {}°).",
            num(tr.steady.off_tracking_rear),
            num(tr.steady.hitch_angle.to_degrees())
        ));
    }
    if let (Some(tr), false) = (trailer, far) {
        // Off-tracking along the trailer's axle line, which passes through the turn centre: from
        // the trailer axle centre out to the path of the tractor's rear axle centre.
        let axle = tf.map_or([0.0, 0.0], |f| f.point([-tr.length, 0.0]));
        let u = {
            let d = [axle[0] - c[0], axle[1] - c[1]];
            let n = d[0].hypot(d[1]);
            [d[0] / n, d[1] / n]
        };
        let at = |r: f64| [c[0] + u[0] * r, c[1] + u[1] * r];
        let (r0, r1) = (turn.rear_axle_radius, tr.steady.axle_radius);
        let (a, b) = (m.p(at(r1)), m.p(at(r0)));
        let off = 14.0;
        sc.dimension(
            "off-tracking",
            a,
            b,
            off,
            &format!("off-tracking = {} m", num(tr.steady.off_tracking_rear)),
        );
        sc.notes.push(format!(
            "Paths about the turn centre: the tractor's rear axle centre (blue, {} m) and the trailer axle (orange, {} m); hitch angle γ = {}°.",
            num(r0),
            num(r1),
            num(tr.steady.hitch_angle.to_degrees())
        ));
    }
    let reach = if far { [0.0, 4.0 * l * c[1].signum()] } else { c };
    let low = [reach[1] * m.sigma * k, hw * k, -hw * k].into_iter().fold(f64::NEG_INFINITY, f64::max);
    let left =
        [reach[0] * k, -0.22 * l * k, trailer.map_or(0.0, |tr| -(tr.length + tr.hitch_behind_rear_axle) * k)]
            .into_iter()
            .fold(f64::INFINITY, f64::min);
    let bar = nice(110.0 / k);
    sc.scale_bar("length", [left, low + 60.0], bar * k, &format!("{} m", num(bar)), GREY);
    axis_cross(&mut sc, &m, [left + bar * k + 110.0, low + 50.0]);
    sc.notes.push(format!(
        "L = {} m, t = {} m; each wheel's plane is perpendicular to the line to the turn centre (x_c = {} m, R = {} m from the rear axle centre).",
        num(l),
        num(t),
        num(c[0]),
        num(c[1])
    ));
    sc.notes.push(axes_note(convention).to_string());
    sc.finish()
}
