//! The longitudinal input as a drive/brake demand, the brake as stick–slip friction, the road
//! grade, and the weight that hands a dynamic model over to the kinematic one at low speed: the
//! pieces of [`super::LowSpeed::Physical`] that every CommonRoad-family model shares.
//!
//! # The demand
//!
//! The longitudinal input u₂ [m/s²] is a demand, not an acceleration. A positive demand drives
//! in the selected [`Gear`] (forward, or backwards in reverse) with the force m·u₂, limited as
//! CommonRoad limits its acceleration (at most a_max, a_max·v_S/|v| above the switching speed
//! v_S, none beyond the speed limit in the direction of drive). A negative demand brakes: it
//! gives a brake that can supply up to m·min(|u₂|, a_max) against the motion, and no more. A
//! brake never drives.
//!
//! # The brake: Karnopp's stick–slip friction, as a clipped velocity feedback
//!
//! A brake is dry friction. While the vehicle slides (rolls with the brake slipping) it opposes
//! the motion with its full capacity B; at rest it supplies whatever holds the vehicle, up to B
//! (static friction). Karnopp (1985, "Computer simulation of stick-slip friction in mechanical
//! dynamic systems", ASME J. Dyn. Syst. Meas. Control 107) showed how to compute this in an
//! ODE without switching the state vector: near zero velocity the friction force is the force
//! that keeps the body stuck, clipped at the friction limit. vdyn writes the stick condition
//! as a velocity feedback, so that one expression covers both phases and no dead band is needed:
//!
//! ```text
//! r·v̇ = F − clamp(F + r·v/τ, −B, B),
//! ```
//!
//! with F the other forces per unit mass (drive, −g sin θ, …), r the effective-mass ratio
//! (1, or (m + ΣI_w/R_w² + …)/m for models whose wheels spin) and τ = [`STICK_TIME`]. Sliding
//! (|F + r v/τ| ≥ B) it is Coulomb's law r v̇ = F − B sgn(·); stuck (|F| < B and v → 0) it
//! is v̇ = −v/τ: the speed decays to **exactly** zero and stays there, and v = 0 is an
//! equilibrium of every integrator (f(0) = 0), so there is no creep whatever the step. The
//! right-hand side is continuous (piecewise linear in v), and its only fast mode, −1/τ, lives
//! in the stick band |v| < 2Bτ/r (≤ 0.23 m/s): RK4 is stable there for steps below 2.7 τ and
//! explicit Euler below 2 τ (20 ms), so the 1 ms default has a margin of 20; DOPRI5 takes steps
//! of a few τ there. Above the band the brake is saturated, the law is Coulomb's, and the
//! model's derivative is CommonRoad's.
//!
//! # The grade
//!
//! A road grade θ (positive when the vehicle faces uphill) adds −g sin θ to the forces along the
//! heading and scales the normal loads by cos θ; see [`Grade`].
//!
//! # The hand-over weight
//!
//! [`handover_weight`] is the weight of a dynamic model in its low-speed band [v_lo, v_hi]: 0
//! below, 1 above, and the C¹ smoothstep 3s² − 2s³ between (s = (|v| − v_lo)/(v_hi − v_lo)),
//! so that the blend is exact on both sides and needs no tanh.

use super::Gear;
use super::constraints::InputLimits;

/// The relaxation time τ of the brake's stick phase [s] (see the module docs): long against
/// the 1 ms default step, short against a stop (the last 2Bτ ≈ 0.16 m/s of an 8 m/s² stop take
/// about 0.05 s instead of 0.02 s and shift the stopping point by Bτ²/2 ≈ 0.4 mm).
pub const STICK_TIME: f64 = 0.01;

/// CommonRoad's gravity constant [m/s²], which every model of the family uses: the crate's one
/// gravity constant, [`crate::units::DEFAULT_GRAVITY`], under its short name.
pub(crate) const G: f64 = crate::units::DEFAULT_GRAVITY;

/// A longitudinal demand resolved at a speed, per unit mass [m/s²].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Demand {
    /// Drive force per unit mass along body x [m/s²], signed by the gear (zero when braking).
    pub drive: f64,
    /// Brake capacity per unit mass [m/s²], ≥ 0 (zero when driving).
    pub brake: f64,
}

impl Demand {
    /// The demand `u` [m/s²] at the signed speed `v` [m/s] in `gear`: drive limits as
    /// CommonRoad's `acceleration_constraints` (a_max, the constant-power limit a_max·v_S/|v| above
    /// v_S, no drive beyond the speed limit in the direction of drive), brake capacity
    /// min(|u|, a_max).
    #[inline]
    pub fn resolve(limits: &InputLimits, gear: Gear, v: f64, u: f64) -> Demand {
        let speed = v * gear.sign();
        let power_limit = if speed > limits.switch_speed {
            limits.accel_max * limits.switch_speed / speed
        } else {
            limits.accel_max
        };
        Self::with_power_limit(limits, gear, speed, power_limit, u)
    }

    /// [`Demand::resolve`] with the power limit computed from a known reciprocal `inv_v` = 1/v
    /// (the fast arithmetic of `st`, as [`InputLimits::acceleration_given_inverse_speed`]).
    #[inline(always)]
    pub fn resolve_given_inverse_speed(
        limits: &InputLimits,
        gear: Gear,
        v: f64,
        inv_v: f64,
        u: f64,
    ) -> Demand {
        let speed = v * gear.sign();
        let power_limit = if speed > limits.switch_speed {
            limits.accel_max * limits.switch_speed * (inv_v * gear.sign())
        } else {
            limits.accel_max
        };
        Self::with_power_limit(limits, gear, speed, power_limit, u)
    }

    #[inline(always)]
    fn with_power_limit(limits: &InputLimits, gear: Gear, speed: f64, power_limit: f64, u: f64) -> Demand {
        let top = match gear {
            Gear::Forward => limits.speed_max,
            Gear::Reverse => -limits.speed_min,
        };
        let drive = if u > 0.0 && speed < top { u.min(power_limit) } else { 0.0 };
        let brake = if u < 0.0 { (-u).min(limits.accel_max) } else { 0.0 };
        Demand { drive: drive * gear.sign(), brake }
    }
}

/// The road grade's gravity components per unit mass [m/s²].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grade {
    /// g·sin θ: gravity's pull against the heading (positive uphill).
    pub along: f64,
    /// g·cos θ: gravity's component normal to the road.
    pub normal: f64,
}

impl Grade {
    /// The components for a grade θ [rad]. At θ = 0 they are exactly (0, g), so a level road
    /// gives CommonRoad's numbers bit for bit.
    pub fn new(grade: f64) -> Grade {
        if grade == 0.0 { Grade::LEVEL } else { Grade { along: G * grade.sin(), normal: G * grade.cos() } }
    }

    /// A level road.
    pub const LEVEL: Grade = Grade { along: 0.0, normal: G };
}

/// One step of the stick–slip law (module docs): the acceleration v̇ [m/s²] of a body with
/// signed speed `v` [m/s], other forces per unit mass `other` [m/s²] (positive forward), brake
/// capacity `brake` ≥ 0 [m/s²] and effective-mass ratio `ratio` ≥ 1; and the brake force per
/// unit mass actually supplied (positive against forward motion), ±`brake` while sliding, the
/// holding force while stuck.
///
/// ```
/// use vdyn::models::longitudinal::stick_slip;
/// // Sliding forward at 10 m/s with a 8 m/s² brake: Coulomb, −8 m/s².
/// assert_eq!(stick_slip(10.0, 0.0, 8.0, 1.0).0, -8.0);
/// // At rest on a slope that pulls back with 1 m/s²: the brake holds with 1 m/s², v̇ = 0.
/// assert_eq!(stick_slip(0.0, -1.0, 8.0, 1.0), (0.0, -1.0));
/// // A slope steeper than the brake: it slides down, braked.
/// assert_eq!(stick_slip(0.0, -9.0, 8.0, 1.0).0, -1.0);
/// ```
#[inline(always)]
pub fn stick_slip(v: f64, other: f64, brake: f64, ratio: f64) -> (f64, f64) {
    let applied = (other + ratio * v * (1.0 / STICK_TIME)).clamp(-brake, brake);
    ((other - applied) / ratio, applied)
}

/// The weight of the dynamic model at speed |`v`| in the band [`lo`, `hi`] [m/s]: 0 at and
/// below `lo`, 1 at and above `hi`, 3s² − 2s³ between (continuous with its first derivative).
#[inline(always)]
pub fn handover_weight(v: f64, lo: f64, hi: f64) -> f64 {
    let s = ((v.abs() - lo) / (hi - lo)).clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Vehicle;

    fn limits() -> InputLimits {
        InputLimits::of(&Vehicle::preset("bmw-320i").unwrap())
    }

    #[test]
    fn forward_demand_is_commonroads_acceleration_when_moving_forward() {
        // Driving and braking forward, the demand's net acceleration is CommonRoad's clipped
        // acceleration bit for bit, on both sides of the switching speed and at the speed limit.
        let l = limits();
        for v in [0.5, 5.0, 7.319, 12.0, 30.0, 50.8, 51.0] {
            for u in [-20.0, -11.5, -8.0, -0.3, 0.0, 0.7, 5.0, 11.5, 30.0] {
                let d = Demand::resolve(&l, Gear::Forward, v, u);
                assert_eq!(d.drive - d.brake, l.acceleration(v, u), "v {v} u {u}");
                let inv = Demand::resolve_given_inverse_speed(&l, Gear::Forward, v, 1.0 / v, u);
                assert_eq!(inv.drive - inv.brake, l.acceleration_given_inverse_speed(v, 1.0 / v, u));
            }
        }
    }

    #[test]
    fn reverse_gear_drives_backwards_and_brakes_never_drive() {
        let l = limits(); // v_min −13.9 m/s
        let d = Demand::resolve(&l, Gear::Reverse, -1.0, 2.0);
        assert_eq!((d.drive, d.brake), (-2.0, 0.0));
        // No reverse drive beyond the reverse speed limit; the power limit by |v|.
        assert_eq!(Demand::resolve(&l, Gear::Reverse, -13.9, 2.0).drive, 0.0);
        let p = Demand::resolve(&l, Gear::Reverse, -1.5 * 7.319, 20.0).drive;
        assert!((p + 11.5 / 1.5).abs() < 1e-12, "{p}");
        for gear in [Gear::Forward, Gear::Reverse] {
            let b = Demand::resolve(&l, gear, 3.0, -30.0);
            assert_eq!((b.drive, b.brake), (0.0, 11.5));
        }
    }

    #[test]
    fn stick_slip_holds_exactly_and_slides_as_coulomb() {
        // Equilibrium at v = 0 for any holding force below the capacity: no creep.
        for other in [-7.9, -1.0, 0.0, 3.0] {
            assert_eq!(stick_slip(0.0, other, 8.0, 1.03).0, 0.0);
        }
        // In the stick band the speed relaxes with the time constant τ.
        let (a, _) = stick_slip(0.01, -1.0, 8.0, 1.0);
        assert!((a + 0.01 / STICK_TIME).abs() < 1e-12);
        // The effective mass divides the net force when sliding.
        let (a, f) = stick_slip(5.0, 0.5, 8.0, 1.05);
        assert!((a - (0.5 - 8.0) / 1.05).abs() < 1e-15 && f == 8.0);
        // Without a brake it is Newton's law.
        assert_eq!(stick_slip(-3.0, -0.98, 0.0, 1.0).0, -0.98);
        // Continuous in v at the band's edge.
        let edge = 8.0 * STICK_TIME;
        let (lo, hi) = (stick_slip(edge - 1e-12, 0.0, 8.0, 1.0).0, stick_slip(edge + 1e-12, 0.0, 8.0, 1.0).0);
        assert!((lo - hi).abs() < 1e-9);
    }

    #[test]
    fn a_stop_under_rk4_ends_at_rest_at_the_coulomb_distance() {
        // v̇ = stick_slip(v, −g sin θ, B): from 20 m/s with B = 8 m/s² on a 10 % uphill grade
        // the stopping distance is v₀²/(2(B + g sin θ)) (closed form) within a millimetre, and
        // the speed is zero to 1e-12 after 0.5 s at rest.
        let grade = Grade::new(0.1f64.atan());
        let f = |v: f64| stick_slip(v, -grade.along, 8.0, 1.0).0;
        let (mut x, mut v, h) = (0.0, 20.0, 1e-3);
        for _ in 0..3000 {
            let k1 = f(v);
            let k2 = f(v + 0.5 * h * k1);
            let k3 = f(v + 0.5 * h * k2);
            let k4 = f(v + h * k3);
            x += h / 6.0 * (v + 2.0 * (v + 0.5 * h * k1) + 2.0 * (v + 0.5 * h * k2) + (v + h * k3));
            v += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        }
        let want = 400.0 / (2.0 * (8.0 + grade.along));
        assert!((x - want).abs() < 1e-3, "{x} vs {want}");
        assert!(v.abs() < 1e-12, "{v}");
    }

    #[test]
    fn handover_weight_is_exact_outside_the_band() {
        assert_eq!(handover_weight(0.0, 1.0, 2.0), 0.0);
        assert_eq!(handover_weight(-1.0, 1.0, 2.0), 0.0);
        assert_eq!(handover_weight(2.0, 1.0, 2.0), 1.0);
        assert_eq!(handover_weight(-30.0, 1.0, 2.0), 1.0);
        assert_eq!(handover_weight(1.5, 1.0, 2.0), 0.5);
        assert_eq!(Grade::new(0.0), Grade::LEVEL);
    }
}
