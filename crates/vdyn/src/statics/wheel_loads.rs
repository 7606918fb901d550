//! Quasi-static loads on N ≥ 3 wheel contacts of a rigid body in 3-D: on a grade, accelerating,
//! cornering and against aerodynamic drag.
//!
//! Axes are SAE body axes aligned with the road (x forward, y right, z down into the road), origin
//! at the CG, which is h above the contact plane; contacts are at (xᵢ, yᵢ). The forces on the body
//! are its weight (−W sin θ along x, W cos θ into the road; θ uphill positive, the vehicle facing up
//! the slope), D'Alembert's inertia force (−M a_x, −M a_y) at the CG (a_x + forward, a_y + right),
//! the drag D_A (+ rearward) at height h_a on the centreline, and at each contact a normal load Nᵢ
//! (+ up) and tangential forces in the contact plane. Taking moments about the axes through the
//! point of the contact plane below the CG, the tangential forces drop out and
//!
//! ```text
//! ΣFz:  Σ Nᵢ     = W cos θ                                   (= N_tot)
//! ΣTy:  Σ Nᵢ xᵢ  = −h (W sin θ + M a_x) − h_a D_A           (= N_tot X)
//! ΣTx:  Σ Nᵢ yᵢ  = −h M a_y                                  (= N_tot Y)
//! ```
//!
//! (X, Y) is the resultant: where the line of action of weight, inertia and drag meets the
//! contact plane (the CG itself on level ground at rest). The contact plane's tangential forces
//! the condition needs are ΣFx = M a_x + W sin θ + D_A and ΣFy = M a_y. For a two-axle layout the
//! first two equations are Gillespie's eqs. 2-3 and 2-4 without the hitch.
//!
//! - Three wheels (the lecture's three-wheeler): the three equations fix the three loads. With the
//!   front wheel at (l₁, −e), rear wheels at (−l₂, ±d − e) (CG offset e to the right of the
//!   centreline, half-track d, L = l₁ + l₂) they give F_F = (N_tot l₂ + N_tot X)/L and
//!   F_RR − F_LR = (N_tot Y + e N_tot)/d; at rest on level ground the lecture's F_F = W l₂/L,
//!   F_RR = (e/d + l₁/L) W/2, F_LR = (l₁/L − e/d) W/2.
//! - Four or more: statically indeterminate. We assume a rigid body on supports of equal
//!   stiffness, so each load is linear in position, Nᵢ = α + β xᵢ + γ yᵢ (the plane of a rigid
//!   body's deflection), and the three equations fix α, β, γ. For a symmetric rectangle (axles
//!   at x = b and −c, track t) this reproduces the two-axle loads split equally left and right,
//!   and the lateral transfer is γ = −M a_y h / t²: every left wheel gains M a_y h/(2t) and every
//!   right one loses it, so each axle carries N_left − N_right = M a_y h / t whatever b and c (the
//!   law shares the roll moment equally between the axles, as equal roll stiffness would). The
//!   same linear form is exact for three wheels, so one solve serves both.
//!
//! Lift-off and tipping. A contact can only push, Nᵢ ≥ 0.
//!
//! - Three wheels: a negative load means the resultant lies outside the support triangle. No
//!   quasi-static answer exists: every load is `None` and the body tips over.
//! - Four or more, equal-stiffness law with unilateral supports: a contact whose load would be
//!   negative carries zero (its support deflection α + β xᵢ + γ yᵢ ≤ 0, it has lifted off) and the
//!   loads are solved again on the rest, until every loaded contact pushes and every lifted one
//!   would not (an active set; each step drops the most negative load or restores a lifted contact
//!   that would push). An answer exists exactly when the resultant lies in the support polygon,
//!   the convex hull of the contacts: Σ Nᵢ (xᵢ, yᵢ) = N_tot (X, Y) with Nᵢ ≥ 0 and Σ Nᵢ = N_tot
//!   makes (X, Y) a convex combination of the loaded contacts. Outside it all loads are `None`
//!   and the body tips. A rectangle with the CG at 0.8 of the half-length and half-track from its
//!   centre, for example, stands on three wheels at rest.
//!
//! Where the body tips, the result says at which longitudinal acceleration, lateral acceleration
//! or grade the tipping begins, varying that one input from zero to its given value with the
//! others as given (when it is non-zero and the body stands with it at zero). The resultant is
//! linear in a_x and a_y, so those thresholds are where its straight path crosses an edge of the
//! convex hull; the grade's (not linear: tan θ and 1/cos θ) is found by bisection. On level ground a
//! rectangle tips sideways at |a_y|/g = (t/2)/h, backwards at a_x/g = c/h, and on a grade with
//! tan θ = c/h.

use super::StaticsError;
use super::planar::Grade;
use nalgebra::{Matrix3, Vector3};
use serde::Serialize;

/// The load law of a rigid body on wheel contacts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LoadLaw {
    /// Three contacts: the three equilibrium equations fix the loads.
    StaticallyDeterminate,
    /// Four or more contacts: rigid body on unilateral supports of equal stiffness, Nᵢ = α + β xᵢ
    /// + γ yᵢ on the loaded contacts, 0 on the lifted ones.
    EqualStiffness,
}

crate::suggest::named_choices!(LoadLaw, "law", {
    StaticallyDeterminate => "statically_determinate",
    EqualStiffness => "equal_stiffness",
});

/// The conditions of a wheel-load analysis (SI; the signs of the module docs).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WheelLoadCase {
    /// Mass M [kg].
    pub mass: f64,
    /// Gravity constant g [m/s²].
    pub gravity: f64,
    /// Wheel contact positions (x, y) from the CG [m] (SAE: x forward, y right).
    pub positions: Vec<(f64, f64)>,
    /// CG height h above the contact plane [m] (only used with a grade, acceleration or drag).
    pub cg_height: f64,
    /// Grade (uphill +).
    pub grade: Grade,
    /// Longitudinal acceleration a_x [m/s²] (+ forward, − braking).
    pub accel: f64,
    /// Lateral acceleration a_y [m/s²] (+ right, SAE; turning right is a_y > 0).
    pub lateral_accel: f64,
    /// Aerodynamic drag D_A [N] (+ rearward).
    pub drag: f64,
    /// Height of the drag's line of action h_a above the ground [m].
    pub drag_height: f64,
}

impl WheelLoadCase {
    /// The body at rest on level ground with no external loads.
    pub fn at_rest(mass: f64, gravity: f64, positions: Vec<(f64, f64)>) -> Self {
        WheelLoadCase {
            mass,
            gravity,
            positions,
            cg_height: 0.0,
            grade: Grade::level(),
            accel: 0.0,
            lateral_accel: 0.0,
            drag: 0.0,
            drag_height: 0.0,
        }
    }

    /// Weight W = M g [N].
    pub fn weight(&self) -> f64 {
        self.mass * self.gravity
    }

    /// The right-hand sides of the three equations: (N_tot, Σ Nᵢ xᵢ, Σ Nᵢ yᵢ) [N, N·m, N·m].
    pub fn moments(&self) -> (f64, f64, f64) {
        let w = self.weight();
        let h = self.cg_height;
        let total = w * self.grade.cos;
        let sum_nx = -h * (w * self.grade.sin + self.mass * self.accel) - self.drag_height * self.drag;
        let sum_ny = -h * self.mass * self.lateral_accel;
        (total, sum_nx, sum_ny)
    }

    /// The resultant (X, Y) [m]: where weight, inertia and drag meet the contact plane.
    pub fn resultant(&self) -> (f64, f64) {
        let (total, sum_nx, sum_ny) = self.moments();
        (sum_nx / total, sum_ny / total)
    }
}

/// Loads on each wheel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WheelLoads {
    /// Normal load on each wheel [N], in the order given; 0 on a lifted wheel of four or more, all
    /// `None` when the body tips (no quasi-static answer).
    pub wheel_loads_n: Vec<Option<f64>>,
    /// Whether the loads are statically determinate (exactly three wheels).
    pub statically_determinate: bool,
    /// The law the loads follow.
    pub law: LoadLaw,
    /// Indices (0-based, in the order given) of wheels that lift off: with four or more those
    /// carrying zero; when the body tips, those that would need a negative load.
    pub lift_off: Vec<usize>,
    /// True when the resultant lies outside the support polygon of the contacts: the body tips
    /// over.
    pub tips: bool,
    /// Weight W [N].
    pub weight_n: f64,
    /// Total normal load N_tot = W cos θ [N].
    pub total_normal_n: f64,
    /// Longitudinal force the contacts must supply, ΣFx = M a_x + W sin θ + D_A [N] (+ forward).
    pub tractive_force_n: f64,
    /// Lateral force the contacts must supply, ΣFy = M a_y [N] (+ right).
    pub lateral_force_n: f64,
    /// Resultant's x, X = Σ Nᵢ xᵢ / N_tot [m] from the CG (+ forward).
    pub resultant_x_m: f64,
    /// Resultant's y, Y = Σ Nᵢ yᵢ / N_tot [m] from the CG (+ right).
    pub resultant_y_m: f64,
    /// The longitudinal acceleration a_x [m/s²] at which tipping begins, the other conditions as
    /// given (`None` unless the body tips, a_x ≠ 0 and it stands at a_x = 0). A rectangle on level
    /// ground tips backwards at a_x = g c/h.
    pub tip_accel_mps2: Option<f64>,
    /// [`WheelLoads::tip_accel_mps2`] in g [-].
    pub tip_accel_g: Option<f64>,
    /// The lateral acceleration a_y [m/s²] at which tipping begins, the other conditions as given
    /// (`None` unless the body tips, a_y ≠ 0 and it stands at a_y = 0). A rectangle of track t on
    /// level ground tips at |a_y| = g (t/2)/h.
    pub tip_lateral_accel_mps2: Option<f64>,
    /// [`WheelLoads::tip_lateral_accel_mps2`] in g [-].
    pub tip_lateral_accel_g: Option<f64>,
    /// The grade θ [deg] (uphill +) at which tipping begins, the other conditions as given (`None`
    /// unless the body tips, θ ≠ 0 and it stands on level ground). At rest a rectangle tips
    /// backwards at tan θ = c/h.
    pub tip_grade_deg: Option<f64>,
}

/// Least-squares plane Nᵢ = α + β xᵢ + γ yᵢ on the contacts `active` under ΣFz, ΣTy, ΣTx (the
/// equal-stiffness law; exact for three). `None` when the active contacts are collinear.
fn plane(rhs: Vector3<f64>, positions: &[(f64, f64)], active: &[bool]) -> Option<Vector3<f64>> {
    let mut a = Matrix3::<f64>::zeros();
    for (&(x, y), _) in positions.iter().zip(active).filter(|(_, on)| **on) {
        let phi = Vector3::new(1.0, x, y);
        a += phi * phi.transpose();
    }
    let scale = a.abs().max().max(1e-300);
    let lu = a.lu();
    if lu.determinant().abs() < 1e-12 * scale.powi(3) {
        return None;
    }
    lu.solve(&rhs)
}

/// Whether `point` lies in the convex hull of `points` (on its edge counts): no gap between the
/// directions from it to consecutive points exceeds half a turn.
fn in_support_polygon(points: &[(f64, f64)], point: (f64, f64), tol: f64) -> bool {
    let rel: Vec<(f64, f64)> = points.iter().map(|&(x, y)| (x - point.0, y - point.1)).collect();
    if rel.iter().any(|&(x, y)| x.hypot(y) <= tol) {
        return true;
    }
    let mut ang: Vec<f64> = rel.iter().map(|&(x, y)| y.atan2(x)).collect();
    ang.sort_by(f64::total_cmp);
    let (Some(&first), Some(&last)) = (ang.first(), ang.last()) else { return false };
    let mut gap = first + std::f64::consts::TAU - last;
    for w in ang.windows(2) {
        if let [a, b] = w {
            gap = gap.max(b - a);
        }
    }
    gap <= std::f64::consts::PI + 1e-12
}

/// Whether the body of `case` stands: its resultant lies in the support polygon.
fn stands(case: &WheelLoadCase) -> bool {
    let size = case.positions.iter().map(|&(x, y)| x.hypot(y)).fold(0.0, f64::max);
    in_support_polygon(&case.positions, case.resultant(), 1e-12 * size)
}

/// The value of one input between 0 and `given` at which the body begins to tip, bisecting on
/// `stands` (the resultant moves continuously with each input); `None` unless it stands at 0.
fn tipping_begins(given: f64, at: impl Fn(f64) -> WheelLoadCase) -> Option<f64> {
    if given == 0.0 || !stands(&at(0.0)) || stands(&at(given)) {
        return None;
    }
    let (mut lo, mut hi) = (0.0, given);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if stands(&at(mid)) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

/// The convex hull of `points`, counter-clockwise (Andrew's monotone chain; collinear points
/// dropped).
fn hull(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut p = points.to_vec();
    p.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let cross =
        |o: (f64, f64), a: (f64, f64), b: (f64, f64)| (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0);
    let chain = |pts: &mut dyn Iterator<Item = (f64, f64)>| {
        let mut out: Vec<(f64, f64)> = Vec::new();
        for q in pts {
            while let [.., a, b] = out[..] {
                if cross(a, b, q) > 0.0 {
                    break;
                }
                out.pop();
            }
            out.push(q);
        }
        out.pop();
        out
    };
    let mut lower = chain(&mut p.iter().copied());
    let upper = chain(&mut p.iter().rev().copied());
    lower.extend(upper);
    lower
}

/// The support polygon of wheel contacts at `positions` (x, y) [m] (SAE: x forward, y right):
/// their convex hull, its vertices in the sense that turns from +x towards +y; points on an edge
/// are dropped.
pub fn support_polygon(positions: &[(f64, f64)]) -> Vec<(f64, f64)> {
    hull(positions)
}

/// The edge of the support polygon (two contacts' positions [m]) about which a body whose
/// resultant lies at `resultant` tips: the edge through which the straight path from the foot of
/// the CG (0, 0) to the resultant leaves the polygon when the foot is inside it, else the edge
/// the resultant lies farthest beyond. `None` while the resultant lies in the polygon.
pub fn tipping_edge(positions: &[(f64, f64)], resultant: (f64, f64)) -> Option<[(f64, f64); 2]> {
    let size = positions.iter().map(|&(x, y)| x.hypot(y)).fold(0.0, f64::max);
    if in_support_polygon(positions, resultant, 1e-12 * size) {
        return None;
    }
    let h = hull(positions);
    let edges = || (0..h.len()).filter_map(|i| Some((*h.get(i)?, *h.get((i + 1) % h.len())?)));
    let beyond = |(a, b): ((f64, f64), (f64, f64)), p: (f64, f64)| {
        let n = (b.1 - a.1, a.0 - b.0);
        (n.0 * (p.0 - a.0) + n.1 * (p.1 - a.1)) / n.0.hypot(n.1).max(f64::MIN_POSITIVE)
    };
    let foot_inside = in_support_polygon(positions, (0.0, 0.0), 1e-12 * size);
    if foot_inside {
        // The path leaves through the edge of the smallest exit parameter t.
        let d = resultant;
        let mut best: Option<(f64, [(f64, f64); 2])> = None;
        for (a, b) in edges() {
            let n = (b.1 - a.1, a.0 - b.0);
            let out = n.0 * d.0 + n.1 * d.1;
            if out > 0.0 {
                let t = -(n.0 * -a.0 + n.1 * -a.1) / out;
                if best.is_none_or(|(bt, _)| t < bt) {
                    best = Some((t, [a, b]));
                }
            }
        }
        return best.map(|(_, e)| e);
    }
    edges().map(|e| (beyond(e, resultant), [e.0, e.1])).max_by(|x, y| x.0.total_cmp(&y.0)).map(|(_, e)| e)
}

/// The fraction t ∈ [0, 1] of the way from `from` (inside the convex hull of `points`) to `to`
/// at which the straight path first leaves the hull: each edge A→B of the counter-clockwise hull,
/// with outward normal n, keeps n·(P − A) ≤ 0, so the path leaves at the smallest
/// t = −n·(from − A) / n·(to − from) over the edges it heads out through. `None` if it stays in.
fn leaves_hull(points: &[(f64, f64)], from: (f64, f64), to: (f64, f64)) -> Option<f64> {
    let h = hull(points);
    let d = (to.0 - from.0, to.1 - from.1);
    let mut first: Option<f64> = None;
    for (i, &a) in h.iter().enumerate() {
        let Some(&b) = h.get((i + 1) % h.len()) else { continue };
        let n = (b.1 - a.1, a.0 - b.0);
        let out = n.0 * d.0 + n.1 * d.1;
        if out > 0.0 {
            let t = -(n.0 * (from.0 - a.0) + n.1 * (from.1 - a.1)) / out;
            first = Some(first.map_or(t, |f| f.min(t)));
        }
    }
    first.filter(|t| (0.0..=1.0).contains(t))
}

/// [`tipping_begins`] for an input the resultant is linear in (a_x, a_y): the exact crossing of
/// the support polygon's edge, from the resultants at 0 and at `given`.
fn tipping_begins_linear(given: f64, at: impl Fn(f64) -> WheelLoadCase) -> Option<f64> {
    if given == 0.0 || !stands(&at(0.0)) || stands(&at(given)) {
        return None;
    }
    let (start, end) = (at(0.0), at(given));
    match leaves_hull(&start.positions, start.resultant(), end.resultant()) {
        Some(t) => Some(t * given),
        None => tipping_begins(given, at),
    }
}

/// Checks the inputs of a case.
fn check(case: &WheelLoadCase) -> Result<(), StaticsError> {
    super::positive("mass", case.mass)?;
    super::positive("gravity", case.gravity)?;
    super::non_negative("cg_height", case.cg_height)?;
    super::non_negative("drag_height", case.drag_height)?;
    for (name, v) in [
        ("accel", case.accel),
        ("lateral_accel", case.lateral_accel),
        ("drag", case.drag),
        ("grade", case.grade.angle),
    ] {
        if !v.is_finite() {
            return Err(StaticsError::Invalid { name, value: v, expected: "a finite value" });
        }
    }
    if case.grade.cos.is_nan() || case.grade.cos <= 0.0 {
        return Err(StaticsError::Invalid {
            name: "grade",
            value: case.grade.angle,
            expected: "a grade within a quarter turn (cos θ > 0)",
        });
    }
    for &(x, y) in &case.positions {
        if !(x.is_finite() && y.is_finite()) {
            let value = if x.is_finite() { y } else { x };
            return Err(StaticsError::Invalid { name: "positions", value, expected: "finite positions" });
        }
    }
    Ok(())
}

/// Loads on three or more wheels under a grade, longitudinal and lateral acceleration and drag
/// (see the module docs for the equations, the equal-stiffness law and lift-off).
///
/// ```
/// use vdyn::statics::{WheelLoadCase, wheel_loads};
///
/// // A 1000 kg rectangle, axles 1.2 m ahead of and 1.5 m behind the CG, track 1.5 m, CG 0.5 m
/// // high, turning right at 0.4 g: each axle moves M a_y h / t to its left wheel.
/// let (m, g, h, t) = (1000.0, 9.81, 0.5, 1.5);
/// let at = |x: f64, y: f64| (x, y);
/// let mut case = WheelLoadCase::at_rest(m, g, vec![at(1.2, -0.75), at(1.2, 0.75), at(-1.5, -0.75), at(-1.5, 0.75)]);
/// case.cg_height = h;
/// case.lateral_accel = 0.4 * g;
/// let r = wheel_loads(&case)?;
/// let n: Vec<f64> = r.wheel_loads_n.iter().map(|n| n.unwrap()).collect();
/// assert!((n[0] - n[1] - m * 0.4 * g * h / t).abs() < 1e-9);
/// // It would tip at a_y = g (t/2)/h = 1.5 g.
/// case.lateral_accel = 2.0 * g;
/// let r = wheel_loads(&case)?;
/// assert!(r.tips && (r.tip_lateral_accel_g.unwrap() - 0.75 / 0.5).abs() < 1e-9);
/// # Ok::<(), vdyn::statics::StaticsError>(())
/// ```
///
/// # Errors
///
/// [`StaticsError::NotDeterminate`] for fewer than three wheels, [`StaticsError::Singular`] when
/// the contacts are collinear, and [`StaticsError::Invalid`] for a mass or gravity that is not
/// positive, a negative CG or drag height, a grade of a quarter turn or more, or a value that is
/// not finite.
pub fn wheel_loads(case: &WheelLoadCase) -> Result<WheelLoads, StaticsError> {
    check(case)?;
    let positions = &case.positions;
    let n = positions.len();
    if n < 3 {
        return Err(StaticsError::NotDeterminate { unknowns: n, equations: 3 });
    }
    let (total, sum_nx, sum_ny) = case.moments();
    let rhs = Vector3::new(total, sum_nx, sum_ny);
    let mut active = vec![true; n];
    let Some(first) = plane(rhs, positions, &active) else {
        return Err(StaticsError::Singular {
            reason: "the wheel contacts are collinear: the body tips over",
        });
    };
    let w = case.weight();
    let tol = 1e-9 * w;
    let load = |c: &Vector3<f64>, (x, y): (f64, f64)| c.x + c.y * x + c.z * y;
    let negative = |c: &Vector3<f64>| -> Vec<usize> {
        positions.iter().enumerate().filter(|(_, p)| load(c, **p) < -tol).map(|(i, _)| i).collect()
    };
    let law = if n == 3 { LoadLaw::StaticallyDeterminate } else { LoadLaw::EqualStiffness };
    // `+ 0.0` turns a −0 (level ground at rest) into 0.
    let (resultant_x_m, resultant_y_m) = case.resultant();
    let (resultant_x_m, resultant_y_m) = (resultant_x_m + 0.0, resultant_y_m + 0.0);
    let tidy = |v: f64| if v.abs() <= 1e-12 * w { 0.0 } else { v };
    let mut out = WheelLoads {
        wheel_loads_n: vec![None; n],
        statically_determinate: n == 3,
        law,
        lift_off: Vec::new(),
        tips: true,
        weight_n: w,
        total_normal_n: total,
        tractive_force_n: tidy(case.mass * case.accel + w * case.grade.sin + case.drag),
        lateral_force_n: tidy(case.mass * case.lateral_accel),
        resultant_x_m,
        resultant_y_m,
        tip_accel_mps2: None,
        tip_accel_g: None,
        tip_lateral_accel_mps2: None,
        tip_lateral_accel_g: None,
        tip_grade_deg: None,
    };
    let tipped = |mut out: WheelLoads| {
        out.lift_off = negative(&first);
        let ax = tipping_begins_linear(case.accel, |accel| WheelLoadCase { accel, ..case.clone() });
        let ay = tipping_begins_linear(case.lateral_accel, |lateral_accel| WheelLoadCase {
            lateral_accel,
            ..case.clone()
        });
        // The grade keeps its trigonometry (exact or the small-angle approximation).
        let small = case.grade.cos == 1.0 && case.grade.sin == case.grade.angle && case.grade.angle != 0.0;
        let grade = tipping_begins(case.grade.angle, |angle| WheelLoadCase {
            grade: if small { Grade::small_angle(angle) } else { Grade::exact(angle) },
            ..case.clone()
        });
        out.tip_accel_mps2 = ax;
        out.tip_accel_g = ax.map(|a| a / case.gravity);
        out.tip_lateral_accel_mps2 = ay;
        out.tip_lateral_accel_g = ay.map(|a| a / case.gravity);
        out.tip_grade_deg = grade.map(f64::to_degrees);
        Ok(out)
    };
    if !stands(case) || (n == 3 && !negative(&first).is_empty()) {
        return tipped(out);
    }
    let mut coef = first;
    let mut settled = false;
    for _ in 0..4 * n * n {
        // (index, load on the current plane, loaded?)
        let state: Vec<(usize, f64, bool)> =
            positions.iter().zip(&active).enumerate().map(|(i, (&p, &on))| (i, load(&coef, p), on)).collect();
        // The most negative loaded contact lifts; else the lifted contact that would push most returns.
        let drop = state.iter().filter(|s| s.2 && s.1 < -tol).min_by(|a, b| a.1.total_cmp(&b.1));
        let back = state.iter().filter(|s| !s.2 && s.1 > tol).max_by(|a, b| a.1.total_cmp(&b.1));
        let Some(&(i, _, on)) = drop.or(back) else {
            settled = true;
            break;
        };
        if let Some(slot) = active.get_mut(i) {
            *slot = !on;
        }
        match plane(rhs, positions, &active) {
            Some(c) => coef = c,
            None => break,
        }
    }
    if !settled {
        return tipped(out);
    }
    out.wheel_loads_n = positions
        .iter()
        .zip(&active)
        .map(|(&p, &on)| {
            let v = if on { load(&coef, p) } else { 0.0 };
            Some(if v.abs() <= tol { 0.0 } else { v })
        })
        .collect();
    out.lift_off = active.iter().enumerate().filter(|(_, on)| !**on).map(|(i, _)| i).collect();
    out.tips = false;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::statics::{AxleLoadCase, axle_loads};
    use proptest::prelude::*;

    const G: f64 = 9.81;

    fn case(mass: f64, positions: &[(f64, f64)]) -> WheelLoadCase {
        WheelLoadCase::at_rest(mass, G, positions.to_vec())
    }

    fn loads(r: &WheelLoads) -> Vec<f64> {
        r.wheel_loads_n.iter().map(|n| n.unwrap()).collect()
    }

    /// A rectangle: front axle b ahead of the CG, rear axle c behind, track t; FL, FR, RL, RR.
    fn rectangle(b: f64, c: f64, t: f64) -> Vec<(f64, f64)> {
        vec![(b, -t / 2.0), (b, t / 2.0), (-c, -t / 2.0), (-c, t / 2.0)]
    }

    proptest! {
        #[test]
        fn three_wheeler_matches_the_lecture(l1 in 0.3..3.0f64, l2 in 0.3..3.0f64, d in 0.3..1.0f64, e in -0.2..0.2f64, m in 10.0..1e4f64) {
            let w = m * G;
            let r = wheel_loads(&case(m, &[(l1, -e), (-l2, d - e), (-l2, -d - e)])).unwrap();
            let l = l1 + l2;
            let ff = l2 / l * w;
            let frr = (e / d + l1 / l) * w / 2.0;
            let flr = (l1 / l - e / d) * w / 2.0;
            // A negative closed-form load: the CG is outside the triangle, no answer, the body tips.
            if [ff, frr, flr].iter().any(|&n| n < -1e-9 * w) {
                prop_assert!(r.tips && r.wheel_loads_n.iter().all(Option::is_none));
            } else {
                prop_assert!(!r.tips);
                for (got, want) in r.wheel_loads_n.iter().zip([ff, frr, flr]) {
                    prop_assert!((got.unwrap() - want).abs() <= 1e-9 * w);
                }
            }
        }

        /// The three-wheeler accelerating, cornering, on a grade and against drag. Moments about
        /// the rear axle line and about the x axis through the contact plane, written out by hand:
        /// F_F L = W l₂ cos θ − W h sin θ − M a_x h − D h_a,
        /// (F_RR − F_LR) d = e W cos θ − M a_y h, F_RR + F_LR = W cos θ − F_F.
        #[test]
        fn three_wheeler_with_acceleration_grade_and_drag(
            l1 in 0.5..2.0f64, l2 in 0.5..2.0f64, d in 0.5..1.0f64, e in -0.1..0.1f64, h in 0.2..0.8f64,
            ax in -3.0..3.0f64, ay in -2.0..2.0f64, th in -0.15..0.15f64, drag in 0.0..500.0f64, ha in 0.2..1.2f64,
        ) {
            let m = 800.0;
            let w = m * G;
            let mut c = case(m, &[(l1, -e), (-l2, d - e), (-l2, -d - e)]);
            c.cg_height = h;
            c.accel = ax;
            c.lateral_accel = ay;
            c.grade = Grade::exact(th);
            c.drag = drag;
            c.drag_height = ha;
            let r = wheel_loads(&c).unwrap();
            let l = l1 + l2;
            let ff = (w * l2 * th.cos() - w * h * th.sin() - m * ax * h - drag * ha) / l;
            let rear = w * th.cos() - ff;
            let diff = (e * w * th.cos() - m * ay * h) / d;
            let want = [ff, (rear + diff) / 2.0, (rear - diff) / 2.0];
            if want.iter().any(|&n| n < -1e-9 * w) {
                prop_assert!(r.tips && r.wheel_loads_n.iter().all(Option::is_none));
            } else if want.iter().all(|&n| n > 1e-6 * w) {
                prop_assert!(!r.tips);
                for (got, want) in loads(&r).iter().zip(want) {
                    prop_assert!((got - want).abs() <= 1e-9 * w, "{got} vs {want}");
                }
            }
            prop_assert!((r.tractive_force_n - (m * ax + w * th.sin() + drag)).abs() < 1e-9 * w);
            prop_assert!((r.lateral_force_n - m * ay).abs() < 1e-9 * w);
        }

        /// A symmetric rectangle carries the two-axle loads (Gillespie eqs. 2-3, 2-4 by
        /// `axle_loads`) half on each side, moved by M a_y h/(2t) from each right wheel to the
        /// left one of its axle.
        #[test]
        fn symmetric_rectangle_is_two_axles_split_left_and_right(
            b in 0.8..2.0f64, c in 0.8..2.0f64, t in 1.2..1.8f64, h in 0.3..0.7f64,
            ax in -3.0..3.0f64, ay in -3.0..3.0f64, th in -0.15..0.15f64, drag in 0.0..800.0f64, ha in 0.3..1.2f64,
        ) {
            let m = 1400.0;
            let mut wc = case(m, &rectangle(b, c, t));
            wc.cg_height = h;
            wc.accel = ax;
            wc.lateral_accel = ay;
            wc.grade = Grade::exact(th);
            wc.drag = drag;
            wc.drag_height = ha;
            let mut ac = AxleLoadCase::at_rest(m, G, b, c, h);
            ac.accel = ax;
            ac.grade = Grade::exact(th);
            ac.drag = drag;
            ac.drag_height = ha;
            let axles = axle_loads(&ac).unwrap();
            let (Some(wf), Some(wr)) = (axles.front_axle_n, axles.rear_axle_n) else { return Ok(()) };
            let dn = m * ay * h / (2.0 * t);
            let want = [wf / 2.0 + dn, wf / 2.0 - dn, wr / 2.0 + dn, wr / 2.0 - dn];
            // Inside the plane law's range only: past it a corner lifts (tested below).
            prop_assume!(want.iter().all(|&n| n > 1e-6 * m * G));
            let r = wheel_loads(&wc).unwrap();
            prop_assert!(!r.tips && r.lift_off.is_empty());
            for (got, want) in loads(&r).iter().zip(want) {
                prop_assert!((got - want).abs() <= 1e-9 * m * G, "{got} vs {want}");
            }
            prop_assert!((r.tractive_force_n - axles.tractive_force_n).abs() < 1e-9 * m * G);
        }

        /// Whatever the layout and the conditions, the loads are non-negative and balance the body
        /// in 3-D: the sum of moments r × F of weight, inertia, drag and the normal loads about
        /// the contact point below the CG has no x or y part, and ΣFz = 0 (cross products, not the
        /// module's hand-derived sums).
        #[test]
        fn loads_balance_the_body_in_three_dimensions(
            pts in proptest::collection::vec((-2.0..2.0f64, -1.0..1.0f64), 3..8), h in 0.0..1.0f64,
            ax in -4.0..4.0f64, ay in -4.0..4.0f64, th in -0.3..0.3f64, drag in -300.0..300.0f64, ha in 0.0..1.5f64,
        ) {
            let m = 500.0;
            let w = m * G;
            let mut c = case(m, &pts);
            c.cg_height = h;
            c.accel = ax;
            c.lateral_accel = ay;
            c.grade = Grade::exact(th);
            c.drag = drag;
            c.drag_height = ha;
            let Ok(r) = wheel_loads(&c) else { return Ok(()) };
            if r.tips {
                prop_assert!(r.wheel_loads_n.iter().all(Option::is_none));
                return Ok(());
            }
            let n = loads(&r);
            prop_assert!(n.iter().all(|&x| x >= 0.0), "{n:?}");
            // SAE axes from the contact point below the CG (z down): the CG is at (0, 0, −h).
            let cg = Vector3::new(0.0, 0.0, -h);
            let body = Vector3::new(-w * th.sin() - m * ax, -m * ay, w * th.cos());
            let mut moment = cg.cross(&body) + Vector3::new(0.0, 0.0, -ha).cross(&Vector3::new(-drag, 0.0, 0.0));
            let mut fz = body.z;
            for (&(x, y), &ni) in pts.iter().zip(&n) {
                moment += Vector3::new(x, y, 0.0).cross(&Vector3::new(0.0, 0.0, -ni));
                fz -= ni;
            }
            prop_assert!(fz.abs() < 1e-7 * w);
            prop_assert!(moment.x.abs() < 1e-7 * w && moment.y.abs() < 1e-7 * w, "{moment:?}");
        }
    }

    proptest! {
        #[test]
        fn many_wheels_at_rest_are_linear_in_position(
            pts in proptest::collection::vec((-2.0..2.0f64, -1.0..1.0f64), 4..8), m in 10.0..1e3f64,
        ) {
            let w = m * G;
            let Ok(r) = wheel_loads(&case(m, &pts)) else { return Ok(()) };
            if r.tips || !r.lift_off.is_empty() { return Ok(()) }
            let n = loads(&r);
            // Linear in position: the loads of three non-collinear wheels fix the rest.
            let fit = |i: usize, j: usize, k: usize| -> Option<nalgebra::Vector3<f64>> {
                let a = nalgebra::Matrix3::new(1.0, pts[i].0, pts[i].1, 1.0, pts[j].0, pts[j].1, 1.0, pts[k].0, pts[k].1);
                if a.determinant().abs() < 1e-3 { return None; }
                a.lu().solve(&nalgebra::Vector3::new(n[i], n[j], n[k]))
            };
            if let Some(c) = fit(0, 1, 2) {
                for (p, ni) in pts.iter().zip(&n) {
                    prop_assert!((c[0] + c[1] * p.0 + c[2] * p.1 - ni).abs() < 1e-6 * w);
                }
            }
        }

        /// Tipping thresholds of a rectangle against the closed forms: sideways at
        /// |a_y|/g = (t/2)/h, backwards at a_x/g = c/h, forwards at −b/h, on a grade at
        /// tan θ = c/h uphill and −b/h downhill.
        #[test]
        fn rectangle_tips_at_the_closed_form_thresholds(
            b in 0.8..2.0f64, c in 0.8..2.0f64, t in 1.2..1.8f64, h in 0.3..1.5f64, over in 1.01..3.0f64, sign in prop::bool::ANY,
        ) {
            let s = if sign { 1.0 } else { -1.0 };
            let mut base = case(1000.0, &rectangle(b, c, t));
            base.cg_height = h;
            let tipped = |c: &WheelLoadCase| {
                let r = wheel_loads(c).unwrap();
                prop_assert!(r.tips && r.wheel_loads_n.iter().all(Option::is_none));
                Ok(r)
            };
            let ay = s * over * G * t / 2.0 / h;
            let r = tipped(&WheelLoadCase { lateral_accel: ay, ..base.clone() })?;
            prop_assert!((r.tip_lateral_accel_g.unwrap() - s * t / 2.0 / h).abs() < 1e-12);
            prop_assert!(r.tip_accel_g.is_none() && r.tip_grade_deg.is_none());
            // Only wheels on the inside of the turn (right for a_y > 0) would need a negative load.
            let inner = if sign { [1, 3] } else { [0, 2] };
            prop_assert!(!r.lift_off.is_empty() && r.lift_off.iter().all(|i| inner.contains(i)), "{:?}", r.lift_off);
            let lim = if sign { c / h } else { -b / h };
            let r = tipped(&WheelLoadCase { accel: over * lim * G, ..base.clone() })?;
            prop_assert!((r.tip_accel_g.unwrap() - lim).abs() < 1e-12);
            prop_assert!((r.tip_accel_mps2.unwrap() - lim * G).abs() < 1e-8);
            let angle = lim.atan();
            let r = tipped(&WheelLoadCase { grade: Grade::exact((over * angle).clamp(-1.5, 1.5)), ..base.clone() })?;
            prop_assert!((r.tip_grade_deg.unwrap() - angle.to_degrees()).abs() < 1e-9);
            // Just inside each threshold the body stands.
            let inside = |c: WheelLoadCase| !wheel_loads(&c).unwrap().tips;
            let near = [
                WheelLoadCase { lateral_accel: ay / over * 0.999, ..base.clone() },
                WheelLoadCase { accel: 0.999 * lim * G, ..base.clone() },
                WheelLoadCase { grade: Grade::exact(0.999 * angle), ..base.clone() },
            ];
            for c in near {
                prop_assert!(inside(c));
            }
        }
    }

    #[test]
    fn cornering_and_braking_lift_one_corner_before_the_body_tips() {
        // Rectangle b = c = 1.5 m, t = 1.5 m, h = 1 m, braking at 0.6 g and turning right at 0.6 g:
        // the resultant is at (0.6, −0.6) m, inside the polygon. The plane law gives the rear right
        // wheel N_tot (1/4 − X/6 + Y/3) = −0.05 N_tot, so it lifts and the body stands on the other
        // three, whose loads are then statically determinate: the resultant's barycentric
        // coordinates in the triangle FL, FR, RL.
        let m = 1000.0;
        let pts = rectangle(1.5, 1.5, 1.5);
        let mut c = case(m, &pts);
        c.cg_height = 1.0;
        c.accel = -0.6 * G;
        c.lateral_accel = 0.6 * G;
        let r = wheel_loads(&c).unwrap();
        assert!(!r.tips);
        assert_eq!(r.lift_off, vec![3]);
        let (px, py) = (r.resultant_x_m, r.resultant_y_m);
        assert!((px - 0.6).abs() < 1e-12 && (py + 0.6).abs() < 1e-12);
        let (a, b, cc) = (pts[0], pts[1], pts[2]);
        let det = (b.0 - a.0) * (cc.1 - a.1) - (cc.0 - a.0) * (b.1 - a.1);
        let lb = ((px - a.0) * (cc.1 - a.1) - (cc.0 - a.0) * (py - a.1)) / det;
        let lc = ((b.0 - a.0) * (py - a.1) - (px - a.0) * (b.1 - a.1)) / det;
        let w = m * G;
        let want = [w * (1.0 - lb - lc), w * lb, w * lc, 0.0];
        for (got, want) in loads(&r).iter().zip(want) {
            assert!((got - want).abs() < 1e-9 * w, "{:?} vs {want}", r.wheel_loads_n);
        }
    }

    #[test]
    fn three_wheels_with_the_cg_outside_tip_and_give_no_loads() {
        let r = wheel_loads(&case(100.0, &[(1.0, 0.0), (-1.0, 0.5), (-1.0, -0.5)])).unwrap();
        assert!(r.lift_off.is_empty() && !r.tips);
        let r = wheel_loads(&case(100.0, &[(1.0, -0.6), (-1.0, -0.1), (-1.0, -1.1)])).unwrap();
        assert!(r.tips);
        assert_eq!(r.wheel_loads_n, vec![None; 3]);
        assert_eq!(r.law, LoadLaw::StaticallyDeterminate);
        // The CG (origin) beyond the edge from (1, −0.6) to (−1, −0.1): the far rear wheel lifts.
        assert_eq!(r.lift_off, vec![2]);
        // At rest there is no input whose growth tipped it.
        assert!(r.tip_accel_g.is_none() && r.tip_lateral_accel_g.is_none() && r.tip_grade_deg.is_none());
    }

    #[test]
    fn four_wheels_past_the_plane_law_stand_on_three() {
        // A 2 m square centred at (−0.8, −0.8) from the CG: pitch and roll offsets each 0.8 of the
        // half-size. The plane law gives the far corner W/4 (1 − 0.8 − 0.8) < 0, so it lifts and
        // the other three carry the weight, statically determinate: the CG's barycentric
        // coordinates in the triangle A (0.2, 0.2), B (0.2, −1.8), C (−1.8, 0.2).
        let m = 100.0;
        let w = m * G;
        let pts = [(0.2, 0.2), (0.2, -1.8), (-1.8, 0.2), (-1.8, -1.8)];
        let r = wheel_loads(&case(m, &pts)).unwrap();
        assert!(!r.tips);
        assert_eq!(r.law, LoadLaw::EqualStiffness);
        assert_eq!(r.lift_off, vec![3]);
        let [a, b, c, _] = pts;
        let det = (b.0 - a.0) * (c.1 - a.1) - (c.0 - a.0) * (b.1 - a.1);
        let nb = ((0.0 - a.0) * (c.1 - a.1) - (c.0 - a.0) * (0.0 - a.1)) / det;
        let nc = ((b.0 - a.0) * (0.0 - a.1) - (0.0 - a.0) * (b.1 - a.1)) / det;
        let want = [w * (1.0 - nb - nc), w * nb, w * nc, 0.0];
        for (got, want) in loads(&r).iter().zip(want) {
            assert!((got - want).abs() < 1e-9 * w, "{:?} vs {want}", r.wheel_loads_n);
        }
        // The far corner's support deflection on the three-wheel plane is not positive.
        // D = B + C − A, so the plane through the three loads gives D the value N_B + N_C − N_A.
        assert!(want[1] + want[2] - want[0] <= 0.0);
    }

    #[test]
    fn four_wheels_with_the_cg_outside_the_support_polygon_tip() {
        // The CG 0.1 m beyond the front axle of a rectangle: outside its support polygon.
        let pts = [(-0.1, -0.75), (-0.1, 0.75), (-2.6, -0.75), (-2.6, 0.75)];
        let r = wheel_loads(&case(100.0, &pts)).unwrap();
        assert!(r.tips);
        assert_eq!(r.wheel_loads_n, vec![None; 4]);
    }

    #[test]
    fn the_support_polygon_is_the_convex_hull_and_a_path_leaves_it_at_its_edge() {
        // A square with a point inside and one on an edge: the hull is the four corners.
        let pts = [(1.0, 1.0), (-1.0, 1.0), (0.2, 0.1), (-1.0, -1.0), (1.0, -1.0), (1.0, 0.0)];
        let mut h = hull(&pts);
        h.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        assert_eq!(h, vec![(-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)]);
        // From the centre towards (3, 0.5): the edge x = 1 is a third of the way.
        assert_eq!(leaves_hull(&pts, (0.0, 0.0), (3.0, 0.5)), Some(1.0 / 3.0));
        assert_eq!(leaves_hull(&pts, (0.0, 0.0), (0.5, 0.5)), None);
    }

    #[test]
    fn a_body_tips_about_the_edge_its_resultant_crosses() {
        // Rectangle b = 1.2, c = 1.5, t = 1.5: sideways to the right (y > 0.75) about the right
        // wheels, forwards past x = 1.2 about the front ones.
        let pts = rectangle(1.2, 1.5, 1.5);
        let sorted = |e: [(f64, f64); 2]| {
            let mut e = e.to_vec();
            e.sort_by(|a, b| a.0.total_cmp(&b.0));
            e
        };
        assert_eq!(tipping_edge(&pts, (0.2, 0.3)), None);
        assert_eq!(sorted(tipping_edge(&pts, (0.1, 0.9)).unwrap()), vec![(-1.5, 0.75), (1.2, 0.75)]);
        assert_eq!(sorted(tipping_edge(&pts, (1.5, 0.1)).unwrap()), vec![(1.2, -0.75), (1.2, 0.75)]);
        // Past the corner along the diagonal the path crosses the side edge first.
        assert_eq!(sorted(tipping_edge(&pts, (1.3, 1.0)).unwrap()), vec![(-1.5, 0.75), (1.2, 0.75)]);
        assert_eq!(support_polygon(&pts).len(), 4);
    }

    #[test]
    fn bad_inputs_are_named() {
        let pts = rectangle(1.0, 1.0, 1.5);
        let err = |c: WheelLoadCase| wheel_loads(&c).unwrap_err();
        assert!(matches!(err(case(-1.0, &pts)), StaticsError::Invalid { name: "mass", .. }));
        let mut c = case(1.0, &pts);
        c.cg_height = -0.1;
        assert!(matches!(err(c.clone()), StaticsError::Invalid { name: "cg_height", .. }));
        c.cg_height = 0.5;
        c.lateral_accel = f64::NAN;
        assert!(matches!(err(c), StaticsError::Invalid { name: "lateral_accel", .. }));
        assert!(matches!(err(case(1.0, &pts[..2])), StaticsError::NotDeterminate { unknowns: 2, .. }));
        let line = [(1.0, 0.0), (0.0, 0.0), (-1.0, 0.0)];
        assert!(matches!(err(case(1.0, &line)), StaticsError::Singular { .. }));
    }
}
