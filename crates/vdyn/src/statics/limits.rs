//! Traction-, braking- and tipping-limited accelerations of a two-axle vehicle.
//!
//! Each limit is a [`PlanarProblem`] with the acceleration unknown and a contact law per axle:
//!
//! | limit | front | rear |
//! |---|---|---|
//! | rear-wheel drive | free | F = +μ N |
//! | front-wheel drive | F = +μ N | free |
//! | all-wheel drive | F = +μ N | F = +μ N |
//! | front brakes | F = −μ N | free |
//! | rear brakes | free | F = −μ N |
//! | all brakes | F = −μ N | F = −μ N |
//! | tip (decel) | free | lifted off |
//! | tip (accel) | lifted off | free |
//!
//! (the tip cases carry a lumped unknown tractive force). Closed forms the solver reproduces
//! (Gillespie §2 "Traction-limited acceleration", level ground, no drag; b = front axle to CG,
//! c = CG to rear axle, L = b + c):
//!
//! ```text
//! RWD:  a/g = μ b / (L − μ h)        W_r = W b/(L − μ h)   (lecture's 1-DOF reduction, l₁ = b)
//! FWD:  a/g = μ c / (L + μ h)
//! AWD:  a/g = μ cos θ − sin θ  (on a grade θ)
//! front brakes: d/g = μ c / (L − μ h);  rear brakes: d/g = μ b / (L + μ h);  all: d/g = μ
//! tipping forward (rear unloads):  d/g = (b cos θ + h sin θ)/h  (lecture: 0.510 g)
//! tipping backward (front unloads): a/g = (c cos θ − h sin θ)/h
//! ```
//!
//! External loads and rolling resistance ([`LimitCase::loads`]) enter the same equations, as in
//! `loads` (Gillespie eqs. 2-2, 2-3): aerodynamic drag D_A [N] at height h_a, a hitch load R_hx
//! (+ rearward) at height h_h and R_hz (+ downward) d_h behind the rear axle, and a rolling
//! resistance coefficient f_r acting on every free-rolling (neither driven nor braked) axle as
//! F = −f_r N (Gillespie §3; the driven and braked axles' μ N is the net ground force). With
//! drag and hitch loads the closed forms above gain their moments; the tip points are unchanged
//! by rolling resistance (a ground-level force does not move the loads when T is lumped).
//!
//! A friction limit that lies beyond the tipping point is capped there: the vehicle tips (one axle
//! unloads) before the friction limit is reached, and the result says `limited_by: tipping`.

use super::StaticsError;
use super::planar::{Contact, ContactLaw, Grade, PlanarProblem, PlanarSolution, PointLoad};
use serde::Serialize;

/// What limits an acceleration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LimitedBy {
    /// Tyre–road friction on the driven or braked axles.
    Traction,
    /// An axle unloads first: the vehicle tips about the other axle.
    Tipping,
}

crate::suggest::named_choices!(LimitedBy, "limited_by", { Traction => "traction", Tipping => "tipping" });

/// One limit and the axle loads there.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Limit {
    /// The limit in units of g: acceleration (+ forward) for drive limits, deceleration
    /// (+ rearward) for brake and forward-tip limits.
    pub value_g: f64,
    /// The longitudinal acceleration there [m/s²] (+ forward).
    pub accel_mps2: f64,
    /// Front axle load at the limit [N].
    pub front_axle_n: f64,
    /// Rear axle load at the limit [N].
    pub rear_axle_n: f64,
    /// Ground force along the ground at the front axle at the limit [N] (+ forward): friction
    /// μ W_f on a braked or driven axle at its friction limit, rolling resistance on a free one;
    /// at a tipping limit the whole ground force the motion needs, on the axle still loaded.
    pub front_ground_n: f64,
    /// Ground force along the ground at the rear axle at the limit [N] (+ forward).
    pub rear_ground_n: f64,
    /// Friction or tipping.
    pub limited_by: LimitedBy,
}

/// All limits of a vehicle on a surface.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Limits {
    /// Rear-wheel-drive maximum acceleration [g].
    pub max_accel_rwd_g: f64,
    /// Front-wheel-drive maximum acceleration [g].
    pub max_accel_fwd_g: f64,
    /// All-wheel-drive maximum acceleration [g].
    pub max_accel_awd_g: f64,
    /// Maximum deceleration braking the front axle only [g].
    pub max_decel_front_brakes_g: f64,
    /// Maximum deceleration braking the rear axle only [g].
    pub max_decel_rear_brakes_g: f64,
    /// Maximum deceleration braking both axles [g].
    pub max_decel_all_brakes_g: f64,
    /// Deceleration at which the rear axle unloads (tipping about the front wheels) [g]; `None`
    /// when the CG is on the ground.
    pub tip_decel_g: Option<f64>,
    /// Acceleration at which the front axle unloads (tipping about the rear wheels) [g].
    pub tip_accel_g: Option<f64>,
    /// True when an axle is unloaded even at rest (a_x = 0) on this grade: the vehicle tips
    /// over on the slope by itself, and every limit above describes an impossible state of rest.
    pub tips_at_rest: bool,
    /// Each limit with its axle loads, keyed as the top-level values.
    pub at_limits: LimitDetails,
    /// The drag, hitch loads and rolling resistance used, when any is non-zero (absent from the
    /// JSON otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub external_loads: Option<LimitLoads>,
}

/// Each limit with its axle loads.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LimitDetails {
    /// See [`Limits::max_accel_rwd_g`].
    pub max_accel_rwd: Limit,
    /// See [`Limits::max_accel_fwd_g`].
    pub max_accel_fwd: Limit,
    /// See [`Limits::max_accel_awd_g`].
    pub max_accel_awd: Limit,
    /// See [`Limits::max_decel_front_brakes_g`].
    pub max_decel_front_brakes: Limit,
    /// See [`Limits::max_decel_rear_brakes_g`].
    pub max_decel_rear_brakes: Limit,
    /// See [`Limits::max_decel_all_brakes_g`].
    pub max_decel_all_brakes: Limit,
    /// See [`Limits::tip_decel_g`].
    pub tip_decel: Option<Limit>,
    /// See [`Limits::tip_accel_g`].
    pub tip_accel: Option<Limit>,
}

/// Drag, hitch loads and rolling resistance of a [`LimitCase`] (SI; the signs of `loads`).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct LimitLoads {
    /// Aerodynamic drag D_A [N] (+ rearward).
    pub drag: f64,
    /// Height h_a of the drag's line of action above the ground [m].
    pub drag_height: f64,
    /// Hitch longitudinal load R_hx [N] (+ rearward on the vehicle).
    pub hitch_x: f64,
    /// Hitch vertical load R_hz [N] (+ downward on the vehicle).
    pub hitch_z: f64,
    /// Hitch height h_h above the ground [m].
    pub hitch_height: f64,
    /// Hitch distance d_h behind the rear axle [m].
    pub hitch_behind_rear: f64,
    /// Rolling resistance coefficient f_r on the free-rolling axles [1].
    pub rolling_resistance: f64,
}

impl LimitLoads {
    /// The drag and hitch loads as point loads from the CG (`c` CG to rear axle, `h` CG height).
    pub fn point_loads(&self, c: f64, h: f64) -> Vec<PointLoad> {
        let mut loads = Vec::new();
        if self.drag != 0.0 {
            loads.push(PointLoad { x: 0.0, z: h - self.drag_height, fx: -self.drag, fz: 0.0 });
        }
        if self.hitch_x != 0.0 || self.hitch_z != 0.0 {
            loads.push(PointLoad {
                x: -c - self.hitch_behind_rear,
                z: h - self.hitch_height,
                fx: -self.hitch_x,
                fz: self.hitch_z,
            });
        }
        loads
    }

    /// The law of a free-rolling axle: F = −f_r N, or free when f_r = 0.
    pub fn free_law(&self) -> ContactLaw {
        if self.rolling_resistance > 0.0 {
            ContactLaw::Proportional { coefficient: -self.rolling_resistance }
        } else {
            ContactLaw::FreeRolling
        }
    }
}

/// The vehicle and surface of a limits analysis.
#[allow(clippy::too_many_arguments, reason = "private helper mirroring `limits`' inputs")]
fn problem(
    mass: f64,
    gravity: f64,
    b: f64,
    c: f64,
    h: f64,
    grade: Grade,
    front: ContactLaw,
    rear: ContactLaw,
    loads: Vec<PointLoad>,
) -> PlanarProblem {
    let tip = matches!(front, ContactLaw::LiftedOff) || matches!(rear, ContactLaw::LiftedOff);
    PlanarProblem {
        mass,
        gravity,
        grade,
        cg_height: h,
        contacts: vec![Contact { x: b, law: front }, Contact { x: -c, law: rear }],
        loads,
        accel: None,
        lumped_traction: tip,
    }
}

fn limit(s: &PlanarSolution, gravity: f64, decel: bool, by: LimitedBy) -> Limit {
    let g = if decel { -s.accel / gravity } else { s.accel / gravity };
    let (front, rear) = (
        s.tangential_forces.first().copied().unwrap_or(f64::NAN),
        s.tangential_forces.get(1).copied().unwrap_or(f64::NAN),
    );
    // A tipping limit lumps the ground force the motion needs: it acts at the axle still on the
    // ground (the other is unloaded).
    let front_carries =
        s.normal_loads.first().copied().unwrap_or(0.0) >= s.normal_loads.get(1).copied().unwrap_or(0.0);
    Limit {
        value_g: g,
        accel_mps2: s.accel,
        front_axle_n: s.normal_loads.first().copied().unwrap_or(f64::NAN),
        rear_axle_n: s.normal_loads.get(1).copied().unwrap_or(f64::NAN),
        front_ground_n: front + if front_carries { s.lumped_traction } else { 0.0 },
        rear_ground_n: rear + if front_carries { 0.0 } else { s.lumped_traction },
        limited_by: by,
    }
}

/// The vehicle, surface and external loads of a limits analysis (SI; the signs of `loads`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LimitCase {
    /// Mass M [kg].
    pub mass: f64,
    /// Gravity constant g [m/s²].
    pub gravity: f64,
    /// Front axle to CG, b [m].
    pub cg_to_front_axle: f64,
    /// CG to rear axle, c [m].
    pub cg_to_rear_axle: f64,
    /// CG height h [m].
    pub cg_height: f64,
    /// Tyre–road friction coefficient μ [-].
    pub mu: f64,
    /// Grade (uphill +).
    pub grade: Grade,
    /// Drag, hitch loads and rolling resistance (none by default).
    pub loads: LimitLoads,
}

impl LimitCase {
    /// A vehicle on level ground with friction coefficient `mu` and no external loads.
    pub fn level(
        mass: f64,
        gravity: f64,
        cg_to_front_axle: f64,
        cg_to_rear_axle: f64,
        cg_height: f64,
        mu: f64,
    ) -> Self {
        LimitCase {
            mass,
            gravity,
            cg_to_front_axle,
            cg_to_rear_axle,
            cg_height,
            mu,
            grade: Grade::level(),
            loads: LimitLoads::default(),
        }
    }

    /// The same case on `grade`.
    #[must_use]
    pub fn on_grade(self, grade: Grade) -> Self {
        LimitCase { grade, ..self }
    }

    /// Wheelbase L = b + c [m].
    pub fn wheelbase(&self) -> f64 {
        self.cg_to_front_axle + self.cg_to_rear_axle
    }
}

/// Computes every limit of a case (see the module docs for the laws and closed forms).
///
/// ```
/// use vdyn::statics::{Grade, LimitCase, LimitLoads, limits};
///
/// // 1500 kg, b = 1.2 m, c = 1.5 m, h = 0.55 m on μ = 0.8.
/// let case = LimitCase::level(1500.0, 9.81, 1.2, 1.5, 0.55, 0.8);
/// let r = limits(&case)?;
/// // Front-wheel drive: a/g = μ c / (L + μ h) (Gillespie §2); tipping back at c/h.
/// assert!((r.max_accel_fwd_g - 0.8 * 1.5 / (2.7 + 0.8 * 0.55)).abs() < 1e-12);
/// assert!((r.tip_accel_g.unwrap() - 1.5 / 0.55).abs() < 1e-12);
/// // All brakes up a 10 % grade against 400 N of drag at 0.6 m: d/g = μ cos θ + sin θ + D/W.
/// let theta = 0.1f64.atan();
/// let loads = LimitLoads { drag: 400.0, drag_height: 0.6, ..LimitLoads::default() };
/// let r = limits(&LimitCase { loads, ..case.on_grade(Grade::exact(theta)) })?;
/// let want = 0.8 * theta.cos() + theta.sin() + 400.0 / (1500.0 * 9.81);
/// assert!((r.max_decel_all_brakes_g - want).abs() < 1e-12);
/// # Ok::<(), vdyn::statics::StaticsError>(())
/// ```
///
/// # Errors
///
/// [`StaticsError::Invalid`] for a negative μ, rolling resistance, b or c, a wheelbase that is
/// not positive, or drag and hitch values that are not finite; [`StaticsError::Singular`] when a
/// friction limit falls on the tipping singularity with the CG on the ground.
pub fn limits(case: &LimitCase) -> Result<Limits, StaticsError> {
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
    super::non_negative("mu", mu)?;
    super::non_negative("rolling_resistance", extra.rolling_resistance)?;
    for (name, v) in [
        ("drag", extra.drag),
        ("drag_height", extra.drag_height),
        ("hitch_x", extra.hitch_x),
        ("hitch_z", extra.hitch_z),
        ("hitch_height", extra.hitch_height),
        ("hitch_behind_rear", extra.hitch_behind_rear),
    ] {
        if !v.is_finite() {
            return Err(StaticsError::Invalid { name, value: v, expected: "a finite value" });
        }
    }
    super::non_negative("cg_to_front_axle", b)?;
    super::non_negative("cg_to_rear_axle", c)?;
    super::positive("wheelbase", b + c)?;
    use ContactLaw::{FreeRolling as Free, LiftedOff as Off};
    let p = |f, r| problem(mass, gravity, b, c, h, grade, f, r, extra.point_loads(c, h));
    let roll = extra.free_law();
    let drive = ContactLaw::Proportional { coefficient: mu };
    let brake = ContactLaw::Proportional { coefficient: -mu };
    let tip_solution = |f, r| -> Result<Option<PlanarSolution>, StaticsError> {
        match p(f, r).solve() {
            Ok(s) => Ok(Some(s)),
            Err(StaticsError::Singular { .. }) => Ok(None),
            Err(e) => Err(e),
        }
    };
    let tip_decel = tip_solution(Free, Off)?;
    let tip_accel = tip_solution(Off, Free)?;
    // A friction limit with a lifted-off axle is replaced by the tip point: drive limits unload
    // the front axle (tip about the rear wheels), brake limits the rear axle. Past L = μh the
    // linear solution passes through a singularity and is meaningless, so it is tipping too.
    let capped = |f, r, decel: bool| -> Result<Limit, StaticsError> {
        let tip = if decel { &tip_decel } else { &tip_accel };
        let s = match p(f, r).solve() {
            Ok(s) => Some(s),
            Err(StaticsError::Singular { .. }) => None,
            Err(e) => return Err(e),
        };
        match (s, tip) {
            (Some(s), _) if s.is_physical() => Ok(limit(&s, gravity, decel, LimitedBy::Traction)),
            (_, Some(t)) => Ok(limit(t, gravity, decel, LimitedBy::Tipping)),
            (Some(s), None) => Ok(limit(&s, gravity, decel, LimitedBy::Tipping)),
            (None, None) => Err(StaticsError::Singular {
                reason: "friction limit at the tipping singularity with the CG on the ground",
            }),
        }
    };
    let d = LimitDetails {
        max_accel_rwd: capped(roll, drive, false)?,
        max_accel_fwd: capped(drive, roll, false)?,
        max_accel_awd: capped(drive, drive, false)?,
        max_decel_front_brakes: capped(brake, roll, true)?,
        max_decel_rear_brakes: capped(roll, brake, true)?,
        max_decel_all_brakes: capped(brake, brake, true)?,
        tip_decel: tip_decel.as_ref().map(|s| limit(s, gravity, true, LimitedBy::Tipping)),
        tip_accel: tip_accel.as_ref().map(|s| limit(s, gravity, false, LimitedBy::Tipping)),
    };
    Ok(Limits {
        max_accel_rwd_g: d.max_accel_rwd.value_g,
        max_accel_fwd_g: d.max_accel_fwd.value_g,
        max_accel_awd_g: d.max_accel_awd.value_g,
        max_decel_front_brakes_g: d.max_decel_front_brakes.value_g,
        max_decel_rear_brakes_g: d.max_decel_rear_brakes.value_g,
        max_decel_all_brakes_g: d.max_decel_all_brakes.value_g,
        tip_decel_g: d.tip_decel.map(|l| l.value_g),
        tip_accel_g: d.tip_accel.map(|l| l.value_g),
        tips_at_rest: d.tip_accel.is_some_and(|l| l.value_g < 0.0)
            || d.tip_decel.is_some_and(|l| l.value_g < 0.0),
        at_limits: d,
        external_loads: (*extra != LimitLoads::default()).then_some(*extra),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn closed_forms_on_level_ground(b in 0.5..2.5f64, c in 0.5..2.5f64, h in 0.2..0.8f64, mu in 0.05..1.2f64) {
            let l = b + c;
            let r = limits(&LimitCase::level(1200.0, 9.81, b, c, h, mu)).unwrap();
            let tipd = b / h;
            let tipa = c / h;
            prop_assert!((r.tip_decel_g.unwrap() - tipd).abs() < 1e-9);
            prop_assert!((r.tip_accel_g.unwrap() - tipa).abs() < 1e-9);
            // RWD: μ b/(L − μh) unless that is beyond tipping (or L ≤ μh).
            let rwd = if l > mu * h { (mu * b / (l - mu * h)).min(tipa) } else { tipa };
            prop_assert!((r.max_accel_rwd_g - rwd).abs() < 1e-9 * rwd.max(1.0), "{} {}", r.max_accel_rwd_g, rwd);
            prop_assert!((r.max_accel_fwd_g - (mu * c / (l + mu * h)).min(tipa)).abs() < 1e-9);
            prop_assert!((r.max_accel_awd_g - mu.min(tipa)).abs() < 1e-9);
            let fb = if l > mu * h { (mu * c / (l - mu * h)).min(tipd) } else { tipd };
            prop_assert!((r.max_decel_front_brakes_g - fb).abs() < 1e-9 * fb.max(1.0));
            prop_assert!((r.max_decel_rear_brakes_g - (mu * b / (l + mu * h)).min(tipd)).abs() < 1e-9);
            prop_assert!((r.max_decel_all_brakes_g - mu.min(tipd)).abs() < 1e-9);
        }

        #[test]
        fn all_wheel_on_a_grade(theta in -0.3..0.3f64, mu in 0.1..1.0f64) {
            let r = limits(&LimitCase::level(1000.0, 9.81, 1.2, 1.4, 0.5, mu).on_grade(Grade::exact(theta))).unwrap();
            let want = (mu * theta.cos() - theta.sin()).min(r.tip_accel_g.unwrap());
            prop_assert!((r.max_accel_awd_g - want).abs() < 1e-9);
        }
    }

    proptest! {
        #[test]
        fn closed_forms_on_a_grade(b in 0.8..2.0f64, c in 0.8..2.0f64, h in 0.3..0.7f64, mu in 0.1..0.9f64, th in -0.2..0.2f64) {
            let r = limits(&LimitCase::level(900.0, 9.81, b, c, h, mu).on_grade(Grade::exact(th))).unwrap();
            let (s, cs, l) = (th.sin(), th.cos(), b + c);
            let tipa = (c * cs - h * s) / h;
            let tipd = (b * cs + h * s) / h;
            prop_assert!((r.tip_accel_g.unwrap() - tipa).abs() < 1e-9);
            prop_assert!((r.tip_decel_g.unwrap() - tipd).abs() < 1e-9);
            prop_assert!((r.max_accel_rwd_g - (mu * b * cs / (l - mu * h) - s).min(tipa)).abs() < 1e-9);
            prop_assert!((r.max_accel_fwd_g - (mu * c * cs / (l + mu * h) - s).min(tipa)).abs() < 1e-9);
            prop_assert!((r.max_decel_front_brakes_g - (mu * c * cs / (l - mu * h) + s).min(tipd)).abs() < 1e-9);
            prop_assert!((r.max_decel_rear_brakes_g - (mu * b * cs / (l + mu * h) + s).min(tipd)).abs() < 1e-9);
            prop_assert!((r.max_decel_all_brakes_g - (mu * cs + s).min(tipd)).abs() < 1e-9);
        }
    }

    proptest! {
        /// Drag, hitch loads and rolling resistance against the closed forms derived here from
        /// ΣFx = M a, ΣM about the rear contact (level ground, W = M g, L = b + c):
        /// W_f L = W c − M a h − D h_a − R_hx h_h − R_hz d_h, W_r = W + R_hz − W_f.
        /// RWD: M a = μ W_r − f_r W_f − D − R_hx; FWD: M a = μ W_f − f_r W_r − D − R_hx.
        #[test]
        fn drag_hitch_and_rolling_resistance(
            d in 0.0..2000.0f64, ha in 0.2..1.0f64, rx in -2000.0..2000.0f64, rz in -500.0..1500.0f64,
            hh in 0.2..0.8f64, dh in 0.3..1.5f64, fr in 0.0..0.03f64, mu in 0.3..1.0f64,
        ) {
            let (m, g, b, c, h) = (1500.0, 9.81, 1.2, 1.5, 0.55);
            let (w, l) = (m * g, b + c);
            let x = LimitLoads { drag: d, drag_height: ha, hitch_x: rx, hitch_z: rz, hitch_height: hh, hitch_behind_rear: dh, rolling_resistance: fr };
            let r = limits(&LimitCase { loads: x, ..LimitCase::level(m, g, b, c, h, mu) }).unwrap();
            // W_f = (K − M a h)/L with K = W c − D h_a − R_hx h_h − R_hz d_h.
            let k = w * c - d * ha - rx * hh - rz * dh;
            let total = w + rz;
            // RWD: M a = μ (total − W_f) − f_r W_f − D − R_hx, W_f = (k − M a h)/L.
            // ⇒ M a [1 − (μ + f_r) h / L] = μ total − (μ + f_r) k / L − D − R_hx.
            let rwd = (mu * total - (mu + fr) * k / l - d - rx) / (m * (1.0 - (mu + fr) * h / l));
            let l_rwd = r.at_limits.max_accel_rwd;
            if l_rwd.limited_by == LimitedBy::Traction {
                prop_assert!((l_rwd.accel_mps2 - rwd).abs() < 1e-9 * rwd.abs().max(1.0), "{} vs {rwd}", l_rwd.accel_mps2);
                prop_assert!((l_rwd.front_axle_n - (k - m * rwd * h) / l).abs() < 1e-6);
            }
            // FWD: M a = μ W_f − f_r (total − W_f) − D − R_hx ⇒ M a [1 + (μ + f_r) h/L] = (μ + f_r) k/L − f_r total − D − R_hx.
            let fwd = ((mu + fr) * k / l - fr * total - d - rx) / (m * (1.0 + (mu + fr) * h / l));
            let l_fwd = r.at_limits.max_accel_fwd;
            if l_fwd.limited_by == LimitedBy::Traction {
                prop_assert!((l_fwd.accel_mps2 - fwd).abs() < 1e-9 * fwd.abs().max(1.0), "{} vs {fwd}", l_fwd.accel_mps2);
            }
            // All brakes: M a = −μ total − D − R_hx (no free axle, no rolling resistance).
            let all = (-mu * total - d - rx) / m;
            let l_all = r.at_limits.max_decel_all_brakes;
            if l_all.limited_by == LimitedBy::Traction {
                prop_assert!((l_all.accel_mps2 - all).abs() < 1e-9 * all.abs().max(1.0));
            }
            // Tipping backward: W_f = 0 ⇒ M a h = K.
            prop_assert!((r.at_limits.tip_accel.unwrap().accel_mps2 - k / (m * h)).abs() < 1e-9);
        }
    }

    #[test]
    fn ground_forces_at_the_braking_limit_are_mu_times_the_axle_loads() {
        // Level, no external loads: all-wheel braking at μ g with F = −μ W on each axle, and the
        // two sum to M a_x (ΣFx).
        let (m, g, mu) = (1200.0, 9.81, 0.8);
        let r = limits(&LimitCase::level(m, g, 1.2, 1.4, 0.5, mu)).unwrap();
        let l = r.at_limits.max_decel_all_brakes;
        assert!((l.front_ground_n + mu * l.front_axle_n).abs() < 1e-9);
        assert!((l.rear_ground_n + mu * l.rear_axle_n).abs() < 1e-9);
        assert!((l.front_ground_n + l.rear_ground_n - m * l.accel_mps2).abs() < 1e-9);
        // Tipping: braking beyond b/h = 0.5 < μ unloads the rear; the front takes all of M a_x.
        let t = limits(&LimitCase::level(m, g, 0.5, 2.0, 1.0, mu)).unwrap().at_limits.max_decel_all_brakes;
        assert_eq!(t.limited_by, LimitedBy::Tipping);
        assert!((t.front_ground_n - m * t.accel_mps2).abs() < 1e-9 && t.rear_ground_n == 0.0);
        // Rear-wheel drive: the free front axle carries no ground force.
        let d = r.at_limits.max_accel_rwd;
        assert!(d.front_ground_n.abs() < 1e-9 && (d.rear_ground_n - mu * d.rear_axle_n).abs() < 1e-9);
    }

    #[test]
    fn a_grade_steeper_than_the_tip_angle_tips_at_rest() {
        // Tips backward at rest once tan θ > c/h.
        let r = limits(
            &LimitCase::level(1000.0, 9.81, 1.0, 1.0, 1.0, 0.8).on_grade(Grade::exact(0.99f64.atan())),
        )
        .unwrap();
        assert!(!r.tips_at_rest);
        let r = limits(
            &LimitCase::level(1000.0, 9.81, 1.0, 1.0, 1.0, 0.8).on_grade(Grade::exact(1.01f64.atan())),
        )
        .unwrap();
        assert!(r.tips_at_rest);
    }

    #[test]
    fn lecture_tipping_example_0_510_g() {
        let inch = 0.0254;
        let r = limits(
            &LimitCase::level(1000.0, 9.81, 25.0 * inch, 40.0 * inch, 36.0 * inch, 0.8)
                .on_grade(Grade::exact(-10f64.to_radians())),
        )
        .unwrap();
        let want = (25.0 * 10f64.to_radians().cos() - 36.0 * 10f64.to_radians().sin()) / 36.0;
        assert!((r.tip_decel_g.unwrap() - want).abs() < 1e-12);
        assert!((want - 0.510).abs() < 5e-4);
    }

    #[test]
    fn braking_beyond_tipping_is_capped_and_says_so() {
        // b/h = 0.5 < μ = 0.9: all-wheel braking would tip first.
        let r = limits(&LimitCase::level(1000.0, 9.81, 0.5, 2.0, 1.0, 0.9)).unwrap();
        assert_eq!(r.at_limits.max_decel_all_brakes.limited_by, LimitedBy::Tipping);
        assert!((r.max_decel_all_brakes_g - 0.5).abs() < 1e-12);
        assert_eq!(r.at_limits.max_decel_all_brakes.rear_axle_n, 0.0);
        // Exactly at the threshold μ = b/h: traction, with the rear axle just unloaded.
        let r = limits(&LimitCase::level(1000.0, 9.81, 0.5, 2.0, 1.0, 0.5)).unwrap();
        assert_eq!(r.at_limits.max_decel_all_brakes.limited_by, LimitedBy::Traction);
        assert_eq!(r.at_limits.max_decel_all_brakes.rear_axle_n, 0.0);
    }
}
