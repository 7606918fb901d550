//! The plan view of `vdyn loads --wheel`: three or more wheel contacts seen from above, from the
//! library's case and result (`vdyn::statics::wheel_loads`).
//!
//! Drawn in SAE axes (x forward to the right of the page, y right down the page), the CG's foot
//! at the origin, to one length scale: the support polygon (the contacts' convex hull), each
//! wheel's normal load as a circle about its contact whose area is the load times one area
//! scale (the key circle under the figure), the CG and the resultant, the point where the line
//! of action of weight, inertia and drag meets the ground plane. A wheel that lifts off is a
//! cross with no circle; when the resultant leaves the polygon no loads exist, the body tips,
//! and the edge it tips about is drawn.

use super::canvas::{BLUE, Figure, GREY, INK, ORANGE, P, PALE, RED, Scene, Shape, nice, num, v, with_unit};
use vdyn::statics::{LoadLaw, WheelLoadCase, WheelLoads, support_polygon, tipping_edge};

/// The largest load circle's radius at most [px].
const BIGGEST: f64 = 60.0;

/// The plan view of the wheel loads of `case` (`r` its [`vdyn::statics::wheel_loads()`]).
pub fn wheel_loads_diagram(case: &WheelLoadCase, r: &WheelLoads) -> Figure {
    let n = case.positions.len();
    let title = if r.tips {
        format!("Wheel loads on {n} contacts: the resultant is outside the support polygon, the body tips")
    } else {
        format!(
            "Wheel loads on {n} contacts ({}), seen from above",
            match r.law {
                LoadLaw::StaticallyDeterminate => "statically determinate",
                _ => "equal-stiffness law",
            }
        )
    };
    let mut sc = Scene::new(title);
    let res = (r.resultant_x_m, r.resultant_y_m);
    // The length scale: the contacts, the CG and the resultant in about 460 px.
    let pts: Vec<(f64, f64)> = case.positions.iter().copied().chain([(0.0, 0.0), res]).collect();
    let (lo_x, hi_x) =
        pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.0), b.max(p.0)));
    let (lo_y, hi_y) =
        pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.1), b.max(p.1)));
    let k = 460.0 / (hi_x - lo_x).max(hi_y - lo_y).max(1e-3);
    let at = |(x, y): (f64, f64)| -> P { [k * x, k * y] };

    // The support polygon under everything.
    let hull = support_polygon(&case.positions);
    let poly = sc.group("polygon", "support");
    sc.push(
        poly,
        Shape::Poly { points: hull.iter().map(|&p| at(p)).collect(), closed: true },
        Some(GREY),
        Some(PALE),
        1.4,
    );
    let centre = hull.iter().fold([0.0, 0.0], |s, &p| v::add(s, at(p)));
    let centre = v::mul(centre, 1.0 / hull.len().max(1) as f64);

    // The area scale: the largest circle at most BIGGEST px and clear of its neighbours.
    let nearest = case
        .positions
        .iter()
        .enumerate()
        .flat_map(|(i, a)| case.positions.iter().skip(i + 1).map(move |b| (a.0 - b.0).hypot(a.1 - b.1)))
        .fold(f64::INFINITY, f64::min);
    let biggest = (0.3 * nearest * k).clamp(12.0, BIGGEST);
    let max_load = r.wheel_loads_n.iter().flatten().fold(0.0_f64, |m, &x| m.max(x));
    let px2_per_n = if max_load > 0.0 { std::f64::consts::PI * biggest * biggest / max_load } else { 0.0 };
    let radius = |load: f64| (load * px2_per_n / std::f64::consts::PI).sqrt();

    if let Some([a, b]) = r.tips.then(|| tipping_edge(&case.positions, res)).flatten() {
        let g = sc.group("edge", "tipping");
        sc.line(g, at(a), at(b), ORANGE, 4.0, 0.0);
        let mid = v::mul(v::add(at(a), at(b)), 0.5);
        sc.label(g, mid, v::sub(mid, centre), "tipping edge", ORANGE);
    }
    for (i, (&p, load)) in case.positions.iter().zip(&r.wheel_loads_n).enumerate() {
        let c = at(p);
        let out = v::sub(c, centre);
        let name = (i + 1).to_string();
        let lifted = r.lift_off.contains(&i);
        match load {
            Some(load) if !lifted => {
                let g = sc.group("load", &name);
                let rr = radius(*load);
                sc.push(g, Shape::Circle { c, r: rr.max(0.5) }, Some(BLUE), None, 2.2);
                sc.push(g, Shape::Circle { c, r: 3.0 }, None, Some(INK), 0.0);
                sc.label(
                    g,
                    v::add(c, v::mul(v::unit(out), rr)),
                    out,
                    format!("N{name} = {}", with_unit(*load, "N")),
                    BLUE,
                );
            }
            _ => {
                // Lifted (no load), or no loads at all because the body tips.
                let g = sc.group(if load.is_some() { "load" } else { "contact" }, &name);
                let colour = if lifted { ORANGE } else { INK };
                sc.line(g, v::add(c, [-7.0, -7.0]), v::add(c, [7.0, 7.0]), colour, 2.0, 0.0);
                sc.line(g, v::add(c, [-7.0, 7.0]), v::add(c, [7.0, -7.0]), colour, 2.0, 0.0);
                let text = match (load, lifted) {
                    (Some(_), _) => format!("wheel {name} lifted off: N{name} = 0 N"),
                    (None, true) => format!("wheel {name} lifts off"),
                    (None, false) => format!("wheel {name}"),
                };
                sc.label(g, c, out, text, colour);
            }
        }
    }
    // The resultant as a ring round its point, so that the CG drawn over it stays visible where
    // the two coincide.
    let shift = at(res);
    let apart = v::len(shift) > 2.0;
    if apart {
        let g = sc.group("", "");
        sc.line(g, [0.0, 0.0], shift, RED, 1.2, 0.0);
    }
    let inside = if r.tips { "outside the polygon" } else { "inside the polygon" };
    sc.marker(
        "resultant",
        shift,
        9.0,
        RED,
        &format!("resultant ({}, {}) m, {inside}", num(r.resultant_x_m), num(r.resultant_y_m)),
        if apart { shift } else { [1.0, 1.0] },
    );
    let cg = sc.marker("CG", [0.0, 0.0], 5.0, INK, "", [0.0, 0.0]);
    sc.label(cg, [0.0, 0.0], if apart { v::mul(shift, -1.0) } else { [-1.0, -1.0] }, "CG", INK);

    // Axes, the length bar and the load key under the figure.
    let low = case.positions.iter().map(|&p| at(p)[1]).chain([shift[1]]).fold(0.0, f64::max) + BIGGEST + 40.0;
    let left = case.positions.iter().map(|&p| at(p)[0]).chain([shift[0]]).fold(0.0, f64::min) - BIGGEST;
    let axes = [left, low];
    let ax = sc.group("", "");
    sc.line(ax, axes, v::add(axes, [40.0, 0.0]), GREY, 1.4, 0.0);
    sc.line(ax, axes, v::add(axes, [0.0, 40.0]), GREY, 1.4, 0.0);
    sc.label(ax, v::add(axes, [40.0, 0.0]), [1.0, 0.0], "x forward", GREY);
    sc.label(ax, v::add(axes, [0.0, 40.0]), [0.0, 1.0], "y right", GREY);
    let bar_at = v::add(axes, [150.0, 10.0]);
    let m = nice(110.0 / k);
    sc.scale_bar("length", bar_at, m * k, &format!("{} m", num(m)), GREY);
    if max_load > 0.0 {
        let key = nice(max_load / 2.0);
        let rk = radius(key);
        let g = sc.group("scale", "load");
        let c = v::add(bar_at, [m * k + 120.0 + rk, 0.0]);
        sc.push(g, Shape::Circle { c, r: rk }, Some(BLUE), None, 2.2);
        sc.text(
            g,
            v::add(c, [rk + 8.0, 0.0]),
            format!("{} (circle area ∝ load)", with_unit(key, "N")),
            14.0,
            super::canvas::Anchor::Start,
            INK,
        );
    }
    let g = case.gravity;
    let mut conditions = vec![format!("W = {}", with_unit(r.weight_n, "N"))];
    if case.accel != 0.0 {
        conditions.push(format!("a_x = {} g", num(case.accel / g)));
    }
    if case.lateral_accel != 0.0 {
        conditions.push(format!("a_y = {} g", num(case.lateral_accel / g)));
    }
    if case.grade.angle != 0.0 {
        conditions.push(format!("grade θ = {}°", num(case.grade.angle.to_degrees())));
    }
    if case.drag != 0.0 {
        conditions.push(format!("D_A = {} at h_a = {} m", with_unit(case.drag, "N"), num(case.drag_height)));
    }
    if case.cg_height != 0.0 {
        conditions.push(format!("CG height h = {} m", num(case.cg_height)));
    }
    sc.notes.push(format!(
        "Seen from above, SAE axes (x forward, y right), to scale (bars); N1, N2, … in the order of the wheels given; {}.",
        conditions.join(", ")
    ));
    sc.notes.push(
        "The resultant is where the line of action of weight, inertia (−M a) and drag meets the ground; the body stands while it is inside the support polygon."
            .to_string(),
    );
    let mut thresholds = Vec::new();
    if let Some(a) = r.tip_accel_g {
        thresholds.push(format!("a_x = {} g", num(a)));
    }
    if let Some(a) = r.tip_lateral_accel_g {
        thresholds.push(format!("a_y = {} g", num(a)));
    }
    if let Some(d) = r.tip_grade_deg {
        thresholds.push(format!("a grade of {}°", num(d)));
    }
    if !thresholds.is_empty() {
        sc.notes.push(format!(
            "Tipping begins at {} (each with the other conditions as given).",
            thresholds.join(", at ")
        ));
    }
    sc.finish()
}
