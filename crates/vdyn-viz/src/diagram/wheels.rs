//! The plan view of `vdyn loads --wheel`: three or more wheel contacts seen from above, from the
//! library's case and result (`vdyn::statics::wheel_loads`).
//!
//! Drawn in SAE axes (x forward to the right of the page, y right down the page), the CG's foot
//! at the origin, to one length scale: the support polygon (the contacts' convex hull), each
//! wheel's normal load as a circle about its contact whose area is the load times one area
//! scale (the key circle under the figure), the CG and the resultant, the point where the line
//! of action of weight, inertia and drag meets the ground plane. A wheel that lifts off is a
//! cross with no circle; when the resultant leaves the polygon no loads exist, the body tips,
//! and the edge it tips about is drawn. Under the plan, a side and a rear elevation to the same
//! length scale and one force scale show where the resultant comes from: the weight (tilted by
//! the grade in the side view), the inertia force −M a at the CG, the drag at h_a, and their
//! resultant's line of action meeting the ground at X and Y.

use super::canvas::{BLUE, Figure, GREY, INK, ORANGE, P, PALE, RED, Scene, Shape, nice, num, v, with_unit};
use vdyn::statics::{LoadLaw, WheelLoadCase, WheelLoads, support_polygon, tipping_edge};

/// The largest load circle's radius at most [px].
const BIGGEST: f64 = 60.0;

/// The side and rear elevations, on one ground line below `top` [px] (the side view under the plan,
/// sharing its x; the rear view right of `right`): the CG at its height h, the weight coming down
/// onto it (its component in the view's plane), the inertia force −M a at it, the drag at h_a,
/// and the line of action of their resultant down to the ground at X (side) and Y (rear), each
/// with its dimension. Returns the lowest page y used, the force scale [px/N] and the largest
/// force drawn [N].
fn elevations(
    sc: &mut Scene,
    case: &WheelLoadCase,
    r: &WheelLoads,
    k: f64,
    top: f64,
    right: f64,
) -> (f64, f64, f64) {
    let (h, m, w) = (case.cg_height, case.mass, r.weight_n);
    let (sin, cos) = (case.grade.sin, case.grade.cos);
    let max = [w, (m * case.accel).abs(), (m * case.lateral_accel).abs(), case.drag.abs()]
        .into_iter()
        .fold(0.0, f64::max);
    let px_per_n = 110.0 / max.max(f64::MIN_POSITIVE);
    let ground = top + 30.0 + w * px_per_n + h * k;
    let xs: Vec<f64> = case.positions.iter().map(|p| p.0).collect();
    let ys: Vec<f64> = case.positions.iter().map(|p| p.1).collect();
    let span = |v: &[f64], extra: f64| {
        let lo = v.iter().copied().fold(extra.min(0.0), f64::min);
        let hi = v.iter().copied().fold(extra.max(0.0), f64::max);
        (lo, hi)
    };
    let (x_lo, x_hi) = span(&xs, r.resultant_x_m);
    let (y_lo, y_hi) = span(&ys, r.resultant_y_m);
    // Clear of the side view's drag label, which stands beyond its front.
    let gap = if case.drag != 0.0 { 300.0 } else { 140.0 };
    let rear_origin = right.max(k * x_hi + 50.0) + gap - k * y_lo;
    // (view, page x of the CG's foot, in-plane force (along, up) of weight, inertia and drag on
    // the body [N] (what the contacts balance: the library's ΣFx, ΣFy and N_tot), resultant's
    // distance along the ground [m], contacts along the view, its extent)
    let down = -r.total_normal_n;
    let views = [
        ("side", 0.0, (-r.tractive_force_n, down), r.resultant_x_m, xs, (x_lo, x_hi)),
        ("rear", rear_origin, (-r.lateral_force_n, down), r.resultant_y_m, ys, (y_lo, y_hi)),
    ];
    for (view, ox, (fa, fz), res, contacts, (lo, hi)) in views {
        sc.panel = view.to_string();
        let p = |along: f64, z: f64| -> P { [ox + k * along, ground - k * z] };
        sc.ground(v::add(p(lo, 0.0), [-50.0, 0.0]), v::add(p(hi, 0.0), [50.0, 0.0]));
        let caption = if view == "side" {
            "from the right side (x forward, z up)"
        } else {
            "from behind (y right, z up)"
        };
        let g = sc.group("caption", view);
        sc.text(
            g,
            v::add(p(lo, 0.0), [-50.0, -(h * k + w * px_per_n + 20.0)]),
            caption,
            14.0,
            super::canvas::Anchor::Start,
            GREY,
        );
        let dots = sc.group("", "");
        for c in contacts {
            sc.push(dots, Shape::Circle { c: p(c, 0.0), r: 3.5 }, None, Some(INK), 0.0);
        }
        let cg = p(0.0, h);
        sc.marker("CG", cg, 5.0, INK, "", [0.0, 0.0]);
        // The weight (its component in this plane) down onto the CG.
        let (wa, wz) = if view == "side" { (-w * sin, -w * cos) } else { (0.0, -w * cos) };
        let wdir = [wa, -wz];
        let w_tail = v::sub(cg, v::mul(wdir, px_per_n));
        let w_text = if view == "rear" && case.grade.angle != 0.0 {
            format!("W cos θ = {}", with_unit(w * cos, "N"))
        } else {
            format!("W = {}", with_unit(w, "N"))
        };
        sc.arrow("force", "W", w_tail, cg, INK, &w_text, true);
        let (inertia, symbol, name) = if view == "side" {
            (-m * case.accel, "Ma", "(W/g)·a_x")
        } else {
            (-m * case.lateral_accel, "Ma_y", "(W/g)·a_y")
        };
        if inertia != 0.0 {
            sc.arrow(
                "force",
                symbol,
                cg,
                v::add(cg, [inertia * px_per_n, 0.0]),
                GREY,
                &format!("{name} = {}", with_unit(inertia.abs(), "N")),
                false,
            );
        }
        if view == "side" && case.drag != 0.0 {
            // At the front, rearward (its line, not its point, is what counts).
            let at = p(hi, case.drag_height);
            sc.arrow(
                "force",
                "D_A",
                v::add(at, [case.drag * px_per_n, 0.0]),
                at,
                RED,
                &format!("D_A = {} at h_a = {} m", with_unit(case.drag.abs(), "N"), num(case.drag_height)),
                true,
            );
        }
        // The line of action of the resultant of weight, inertia and drag, from the ground up to
        // the CG's height (through the CG itself when there is no drag).
        if fz < 0.0 {
            let foot = p(res, 0.0);
            let at_h = p(res + h * fa / fz, h);
            let g = sc.group("line-of-action", view);
            sc.line(g, foot, v::add(at_h, v::mul(v::sub(at_h, foot), 0.25)), RED, 1.2, 5.0);
            sc.marker("resultant", foot, 6.0, RED, "", [0.0, 0.0]);
        }
        let sym = if view == "side" { "X" } else { "Y" };
        if (res * k).abs() > 1.0 {
            sc.dimension(
                sym,
                p(0.0, 0.0),
                p(res, 0.0),
                if res > 0.0 { 26.0 } else { -26.0 },
                &format!("{sym} = {} m", num(res)),
            );
        } else {
            let g = sc.group("", "");
            sc.label(g, p(0.0, 0.0), [0.0, 1.0], format!("{sym} = 0 m (resultant under the CG)"), RED);
        }
        if h > 0.0 {
            sc.dimension("h", p(lo, 0.0), p(lo, h), -40.0, &format!("h = {} m", num(h)));
        }
    }
    sc.panel.clear();
    (ground + 70.0, px_per_n, max)
}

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

    // The elevations under the plan, then the axes, the length bar and the load key.
    let plan_low =
        case.positions.iter().map(|&p| at(p)[1]).chain([shift[1]]).fold(0.0, f64::max) + BIGGEST + 40.0;
    let left = case.positions.iter().map(|&p| at(p)[0]).chain([shift[0]]).fold(0.0, f64::min) - BIGGEST;
    let right = case.positions.iter().map(|&p| at(p)[0]).chain([shift[0]]).fold(0.0, f64::max) + BIGGEST;
    let (low, px_per_n, max_force) = elevations(&mut sc, case, r, k, plan_low, right);
    let axes = [left, low];
    let ax = sc.group("", "");
    sc.line(ax, axes, v::add(axes, [40.0, 0.0]), GREY, 1.4, 0.0);
    sc.line(ax, axes, v::add(axes, [0.0, 40.0]), GREY, 1.4, 0.0);
    sc.label(ax, v::add(axes, [40.0, 0.0]), [1.0, 0.0], "x forward", GREY);
    sc.label(ax, v::add(axes, [0.0, 40.0]), [0.0, 1.0], "y right", GREY);
    let bar_at = v::add(axes, [150.0, 10.0]);
    let m = nice(110.0 / k);
    sc.scale_bar("length", bar_at, m * k, &format!("{} m", num(m)), GREY);
    let f = nice(max_force / 2.0);
    sc.scale_bar("force", v::add(bar_at, [0.0, 30.0]), f * px_per_n, &with_unit(f, "N"), INK);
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
