//! Steering geometry of a steady low-speed turn: Ackermann angles, the turn centre, the radius
//! of each wheel's path, four-wheel steering, and trailer off-tracking.
//!
//! # Frames and signs
//!
//! Planar, body axes of the chosen [`Convention`] with the origin at the **rear axle centre**
//! (SAE: x forward, y right, angles positive clockwise seen from above; ISO: y left, angles
//! counter-clockwise). The signed turn radius R is the lateral offset of the turn centre from the
//! vehicle's centreline: R > 0 puts it on the +y side (a right turn in SAE, a left turn in ISO)
//! and gives positive steer angles and a positive yaw rate when driving forward. The inner wheels
//! are those on the turn centre's side.
//!
//! # Equations
//!
//! Every wheel rolls without side slip when its plane is perpendicular to the line from the turn
//! centre C = (x_c, R) to the wheel (Gillespie ch. 6, "Low-speed turning"):
//! tan δ_w = (x_w − x_c) / (R − y_w).
//!
//! - Front steer only (x_c = 0): δ_i = atan(L / (R − t/2)), δ_o = atan(L / (R + t/2)) for R > 0,
//!   so cot δ_o − cot δ_i = t / L (the Ackermann condition); the bicycle angle is atan(L/R).
//! - Four-wheel steering with δ_r = k·δ_f (bicycle angles, k < 1; k < 0 is opposite phase):
//!   tan δ_f − tan(k δ_f) = L / R, solved by bisection; the turn centre sits at
//!   x_c = −R tan δ_r from the rear axle, ahead of it for k < 0; the front wheels then obey
//!   cot δ_o − cot δ_i = t / (L − x_c).
//! - Radius of a wheel's path: |W − C|.
//! - Trailer in a steady turn: the hitch H moves on a circle of radius R_h = |H − C|; the trailer
//!   axle, l_t behind it and rolling without side slip, runs on the concentric circle of radius
//!   R_t = sqrt(R_h² − l_t²) (the trailer's axle line passes through C). Off-tracking is the
//!   tractor axle's path radius minus R_t.

use super::KinematicsError;
use super::wheels::{SteerAngles, Wheel, left_sign, rotate};
use crate::frames::Convention;
use serde::Serialize;

/// A steady turn's geometry.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TurnGeometry {
    /// Wheelbase L [m].
    pub wheelbase: f64,
    /// Track width t [m] (both axles).
    pub track: f64,
    /// Signed turn radius R [m] (lateral offset of the turn centre from the centreline).
    pub radius: f64,
    /// Rear steer ratio k = δ_r / δ_f [1] (0: front steer only).
    pub rear_steer_ratio: f64,
    /// Turn centre (x_c, R) from the rear axle centre [m].
    pub turn_centre: [f64; 2],
    /// Front bicycle (mean) steer angle δ_f [rad].
    pub front_steer: f64,
    /// Rear bicycle steer angle δ_r [rad].
    pub rear_steer: f64,
    /// Steer angle of each wheel for rolling without side slip [rad].
    pub steer: SteerAngles,
    /// Inner front wheel steer angle, magnitude [rad].
    pub inner_front_steer: f64,
    /// Outer front wheel steer angle, magnitude [rad].
    pub outer_front_steer: f64,
    /// Radius of each wheel centre's path [m], in the order front left, front right, rear left,
    /// rear right.
    pub wheel_radii: [f64; 4],
    /// Radius of the rear axle centre's path [m].
    pub rear_axle_radius: f64,
    /// Radius of the front axle centre's path [m].
    pub front_axle_radius: f64,
}

impl TurnGeometry {
    /// Wheel centre position from the rear axle centre [m].
    pub fn wheel_position(&self, wheel: Wheel, convention: Convention) -> [f64; 2] {
        let left = left_sign(convention) * self.track / 2.0;
        match wheel {
            Wheel::FrontLeft => [self.wheelbase, left],
            Wheel::FrontRight => [self.wheelbase, -left],
            Wheel::RearLeft => [0.0, left],
            Wheel::RearRight => [0.0, -left],
        }
    }

    /// Velocity [m/s] of a body point at `position` (from the rear axle centre) when the vehicle
    /// turns about the turn centre at yaw rate `yaw_rate` [rad/s]: ω × (P − C).
    pub fn point_velocity(&self, position: [f64; 2], yaw_rate: f64) -> [f64; 2] {
        [-yaw_rate * (position[1] - self.turn_centre[1]), yaw_rate * (position[0] - self.turn_centre[0])]
    }
}

/// Solves tan u − tan(k u) = c for u in (0, π/(2·max(1,|k|))), k < 1, c > 0 (monotonic).
fn bicycle_front_angle(k: f64, c: f64) -> f64 {
    let upper = std::f64::consts::FRAC_PI_2 / k.abs().max(1.0);
    let (mut lo, mut hi) = (0.0_f64, upper);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid.tan() - (k * mid).tan() < c {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-16 {
            break;
        }
    }
    0.5 * (lo + hi)
}

/// The inputs of a steady low-speed turn (SI; the signs of the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TurnCase {
    /// The axes of the angles and positions.
    pub convention: Convention,
    /// Wheelbase L [m] (> 0).
    pub wheelbase: f64,
    /// Track t [m] (> 0), the same front and rear.
    pub track: f64,
    /// Signed turn radius R [m] from the centreline (|R| > t/2; R > 0 on the +y side).
    pub radius: f64,
    /// Rear steer ratio k = δ_r/δ_f (< 1; 0 for front steer only, < 0 opposite phase).
    pub rear_steer_ratio: f64,
}

impl TurnCase {
    /// A front-steer turn (k = 0).
    pub fn front_steer(convention: Convention, wheelbase: f64, track: f64, radius: f64) -> Self {
        TurnCase { convention, wheelbase, track, radius, rear_steer_ratio: 0.0 }
    }
}

/// The steady-turn geometry of a case (see the module docs for the equations).
///
/// ```
/// use vdyn::Convention;
/// use vdyn::kinematics::steering::{TurnCase, ackermann_turn};
///
/// // L = 2.7 m, t = 1.5 m, a 12 m right turn (SAE): cot δ_o − cot δ_i = t/L (Ackermann).
/// let g = ackermann_turn(&TurnCase::front_steer(Convention::Sae, 2.7, 1.5, 12.0))?;
/// let cot = |a: f64| 1.0 / a.tan();
/// assert!((cot(g.outer_front_steer) - cot(g.inner_front_steer) - 1.5 / 2.7).abs() < 1e-12);
/// assert!((g.inner_front_steer - (2.7f64 / (12.0 - 0.75)).atan()).abs() < 1e-12);
/// # Ok::<(), vdyn::kinematics::KinematicsError>(())
/// ```
///
/// # Errors
///
/// [`KinematicsError`] for a wheelbase or track that is not positive, a radius within the half
/// track, or a rear steer ratio of 1 or more (or not finite).
pub fn ackermann_turn(case: &TurnCase) -> Result<TurnGeometry, KinematicsError> {
    let TurnCase { convention, wheelbase, track, radius, rear_steer_ratio } = *case;
    super::positive("wheelbase", wheelbase)?;
    super::positive("track", track)?;
    if !radius.is_finite() || radius.abs() <= track / 2.0 {
        return Err(KinematicsError::RadiusInsideTrack { radius, half_track: track / 2.0 });
    }
    if !rear_steer_ratio.is_finite() || rear_steer_ratio >= 1.0 {
        return Err(KinematicsError::RearSteerRatio { ratio: rear_steer_ratio });
    }
    let s = radius.signum();
    let front_steer = s * bicycle_front_angle(rear_steer_ratio, wheelbase / radius.abs());
    let rear_steer = rear_steer_ratio * front_steer;
    // `+ 0.0` turns −0 into 0 for front steer only.
    let x_c = -radius * rear_steer.tan() + 0.0;
    let mut geometry = TurnGeometry {
        wheelbase,
        track,
        radius,
        rear_steer_ratio,
        turn_centre: [x_c, radius],
        front_steer,
        rear_steer,
        steer: SteerAngles::default(),
        inner_front_steer: 0.0,
        outer_front_steer: 0.0,
        wheel_radii: [0.0; 4],
        rear_axle_radius: x_c.hypot(radius),
        front_axle_radius: (wheelbase - x_c).hypot(radius),
    };
    let mut angles = [0.0; 4];
    let mut radii = [0.0; 4];
    for ((wheel, angle), wheel_radius) in Wheel::ALL.iter().zip(&mut angles).zip(&mut radii) {
        let p = geometry.wheel_position(*wheel, convention);
        *angle = ((p[0] - x_c) / (radius - p[1])).atan();
        *wheel_radius = (p[0] - x_c).hypot(p[1] - radius);
    }
    geometry.wheel_radii = radii;
    geometry.steer = SteerAngles {
        front_left: angles[0],
        front_right: angles[1],
        rear_left: angles[2],
        rear_right: angles[3],
    };
    // The inner side is the turn centre's side: y has the sign of R.
    let left_is_inner = left_sign(convention) * s > 0.0;
    let (inner, outer) = if left_is_inner { (angles[0], angles[1]) } else { (angles[1], angles[0]) };
    geometry.inner_front_steer = inner.abs();
    geometry.outer_front_steer = outer.abs();
    Ok(geometry)
}

/// A trailer's steady state in a turn.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SteadyTrailer {
    /// Radius of the hitch point's path R_h [m].
    pub hitch_radius: f64,
    /// Radius of the trailer axle centre's path R_t = sqrt(R_h² − l_t²) [m].
    pub axle_radius: f64,
    /// Radii of the trailer's inner and outer wheel paths [m].
    pub wheel_radii_inner_outer: [f64; 2],
    /// Steady hitch angle γ = trailer heading − tractor heading [rad].
    pub hitch_angle: f64,
    /// Off-tracking relative to the tractor's rear axle centre: its path radius − R_t [m]
    /// (positive: the trailer axle runs inside).
    pub off_tracking_rear: f64,
    /// Off-tracking relative to the tractor's front axle centre [m].
    pub off_tracking_front: f64,
}

/// The steady state of a trailer hitched `hitch_behind_rear_axle` [m] behind the tractor's rear
/// axle centre (negative: ahead of it, e.g. a fifth wheel), with hitch-to-axle length
/// `trailer_length` [m] and track `trailer_track` [m].
pub fn steady_trailer(
    turn: &TurnGeometry,
    hitch_behind_rear_axle: f64,
    trailer_length: f64,
    trailer_track: f64,
) -> Result<SteadyTrailer, KinematicsError> {
    super::positive("trailer length", trailer_length)?;
    super::positive("trailer track", trailer_track)?;
    if !hitch_behind_rear_axle.is_finite() {
        return Err(KinematicsError::NotPositive {
            name: "hitch_behind_rear_axle",
            value: hitch_behind_rear_axle,
        });
    }
    let c = turn.turn_centre;
    let hitch = [-hitch_behind_rear_axle, 0.0];
    let to_centre = [c[0] - hitch[0], c[1] - hitch[1]];
    let hitch_radius = to_centre[0].hypot(to_centre[1]);
    if hitch_radius <= trailer_length {
        return Err(KinematicsError::NoSteadyTrailerPath { hitch_radius, trailer_length });
    }
    let axle_radius = (hitch_radius * hitch_radius - trailer_length * trailer_length).sqrt();
    // The hitch→axle direction makes the angle acos(l_t/R_h) with the hitch→centre direction,
    // turned away from the front (the trailing branch).
    let phi = (trailer_length / hitch_radius).acos() * turn.radius.signum();
    let d = [to_centre[0] / hitch_radius, to_centre[1] / hitch_radius];
    let back = rotate(d, phi);
    let hitch_angle = (-back[1]).atan2(-back[0]);
    let half = trailer_track / 2.0;
    Ok(SteadyTrailer {
        hitch_radius,
        axle_radius,
        wheel_radii_inner_outer: [(axle_radius - half).abs(), axle_radius + half],
        hitch_angle,
        off_tracking_rear: turn.rear_axle_radius - axle_radius,
        off_tracking_front: turn.front_axle_radius - axle_radius,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::trailer::{HitchState, TrailerGeometry, trailer_kinematics};
    use crate::kinematics::wheels::{PlanarMotion, wheel_on_body};
    use proptest::prelude::*;

    const TOL: f64 = 1e-9;

    fn conv(iso: bool) -> Convention {
        if iso { Convention::Iso } else { Convention::Sae }
    }

    #[test]
    fn ackermann_condition_holds_for_front_steer() {
        for (r, conv) in [(12.0, Convention::Sae), (-7.5, Convention::Sae), (30.0, Convention::Iso)] {
            let g = ackermann_turn(&TurnCase::front_steer(conv, 2.7, 1.5, r)).unwrap();
            let lhs = 1.0 / g.outer_front_steer.tan() - 1.0 / g.inner_front_steer.tan();
            assert!((lhs - 1.5 / 2.7).abs() < TOL, "{lhs}");
            assert!((g.front_steer - (2.7 / r).atan()).abs() < TOL);
            assert!(g.turn_centre[0].abs() < TOL && g.rear_steer == 0.0);
            // Rear wheel radii R ∓ t/2 and front wheel radii by Pythagoras.
            let mut rr = [g.wheel_radii[2], g.wheel_radii[3]];
            rr.sort_by(f64::total_cmp);
            assert!((rr[0] - (r.abs() - 0.75)).abs() < TOL && (rr[1] - (r.abs() + 0.75)).abs() < TOL);
            let mut fr = [g.wheel_radii[0], g.wheel_radii[1]];
            fr.sort_by(f64::total_cmp);
            assert!((fr[0] - (r.abs() - 0.75).hypot(2.7)).abs() < TOL);
        }
    }

    #[test]
    fn impossible_turns_are_refused() {
        assert!(matches!(
            ackermann_turn(&TurnCase::front_steer(Convention::Sae, 2.7, 1.5, 0.5)),
            Err(KinematicsError::RadiusInsideTrack { .. })
        ));
        assert!(matches!(
            ackermann_turn(&TurnCase {
                convention: Convention::Sae,
                wheelbase: 2.7,
                track: 1.5,
                radius: 10.0,
                rear_steer_ratio: 1.0
            }),
            Err(KinematicsError::RearSteerRatio { .. })
        ));
        let g = ackermann_turn(&TurnCase::front_steer(Convention::Sae, 3.6, 2.0, 6.0)).unwrap();
        assert!(matches!(
            steady_trailer(&g, 0.0, 8.0, 2.5),
            Err(KinematicsError::NoSteadyTrailerPath { .. })
        ));
    }

    /// Off-tracking against an independent computation: drive the tractor round its circle and
    /// integrate the trailer's no-side-slip hitch-angle equation (RK4) until it settles; the
    /// trailer axle's distance from the turn centre must be sqrt(R_h² − l_t²).
    #[test]
    fn off_tracking_matches_the_settled_trailer() {
        for (r, k, h, lt, conv) in [
            (15.0, 0.0, 1.0, 8.0, Convention::Sae),
            (-20.0, 0.0, -0.5, 10.0, Convention::Iso),
            (12.0, -0.4, 0.8, 6.0, Convention::Sae),
        ] {
            let turn = ackermann_turn(&TurnCase {
                convention: conv,
                wheelbase: 3.5,
                track: 2.0,
                radius: r,
                rear_steer_ratio: k,
            })
            .unwrap();
            let st = steady_trailer(&turn, h, lt, 2.4).unwrap();
            let closed = (st.hitch_radius.powi(2) - lt * lt).sqrt();
            assert!((st.axle_radius - closed).abs() < TOL);
            let speed = 5.0;
            let omega = speed / turn.rear_axle_radius * r.signum();
            let motion = PlanarMotion { velocity: turn.point_velocity([0.0, 0.0], omega), yaw_rate: omega };
            let geom = TrailerGeometry::new(h, lt, 2.4).unwrap();
            let rate = |g: f64| {
                trailer_kinematics(conv, &motion, None, &geom, &HitchState { angle: g, angle_rate: 0.0 }, "t")
                    .hitch_angle_rate_no_slip
            };
            let (mut gamma, dt) = (0.0_f64, 0.01);
            for _ in 0..40_000 {
                let k1 = rate(gamma);
                let k2 = rate(gamma + 0.5 * dt * k1);
                let k3 = rate(gamma + 0.5 * dt * k2);
                let k4 = rate(gamma + dt * k3);
                gamma += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            }
            let axle = rotate([-lt, 0.0], gamma);
            let axle = [-h + axle[0], axle[1]];
            let dist = (axle[0] - turn.turn_centre[0]).hypot(axle[1] - turn.turn_centre[1]);
            assert!((dist - st.axle_radius).abs() < 1e-9, "{dist} vs {}", st.axle_radius);
            assert!((gamma - st.hitch_angle).abs() < 1e-9, "{gamma} vs {}", st.hitch_angle);
        }
    }

    proptest! {
        /// On its kinematic turn circle, with Ackermann (or 4WS) steering, all four wheels roll
        /// without side slip.
        #[test]
        fn ackermann_wheels_have_no_lateral_velocity(r in 3.0..200.0f64, left in proptest::bool::ANY,
                k in -1.5..0.9f64, omega in -1.0..1.0f64, iso in proptest::bool::ANY) {
            let r = if left { -r } else { r };
            let g = ackermann_turn(&TurnCase { convention: conv(iso), wheelbase: 2.8, track: 1.6, radius: r, rear_steer_ratio: k }).unwrap();
            let motion = PlanarMotion { velocity: g.point_velocity([0.0, 0.0], omega), yaw_rate: omega };
            for w in Wheel::ALL {
                let p = g.wheel_position(w, conv(iso));
                let kin = wheel_on_body("w", &motion, p, g.steer.of(w), None);
                prop_assert!(kin.lateral_velocity.abs() < TOL, "{w:?}: {}", kin.lateral_velocity);
            }
            // The bicycle angles obey the rear steer ratio and the turn centre relation.
            prop_assert!((g.rear_steer - k * g.front_steer).abs() < TOL);
            prop_assert!((g.front_steer.tan() - g.rear_steer.tan() - 2.8 / r).abs() < 1e-9);
            // Generalised Ackermann condition with the turn centre off the rear axle line.
            let cot = 1.0 / g.outer_front_steer.tan() - 1.0 / g.inner_front_steer.tan();
            prop_assert!((cot - 1.6 / (2.8 - g.turn_centre[0])).abs() < 1e-9);
        }

        /// SAE and ISO mirror each other: the same physical right turn has opposite signs.
        #[test]
        fn sae_and_iso_turns_are_mirrored(r in 3.0..200.0f64, k in -1.5..0.9f64) {
            let s = ackermann_turn(&TurnCase { convention: Convention::Sae, wheelbase: 2.8, track: 1.6, radius: r, rear_steer_ratio: k }).unwrap();
            let i = ackermann_turn(&TurnCase { convention: Convention::Iso, wheelbase: 2.8, track: 1.6, radius: -r, rear_steer_ratio: k }).unwrap();
            prop_assert!((s.steer.front_left + i.steer.front_left).abs() < TOL);
            prop_assert!((s.steer.rear_right + i.steer.rear_right).abs() < TOL);
            prop_assert!((s.turn_centre[0] - i.turn_centre[0]).abs() < TOL);
            for n in 0..4 {
                prop_assert!((s.wheel_radii[n] - i.wheel_radii[n]).abs() < TOL);
            }
        }

        /// The steady hitch angle makes the trailer's no-slip hitch rate zero.
        #[test]
        fn steady_hitch_angle_is_an_equilibrium(r in 9.0..200.0f64, left in proptest::bool::ANY,
                h in -1.0..2.0f64, lt in 1.0..8.0f64, iso in proptest::bool::ANY) {
            let r = if left { -r } else { r };
            let turn = ackermann_turn(&TurnCase::front_steer(conv(iso), 3.0, 2.0, r)).unwrap();
            let st = steady_trailer(&turn, h, lt, 2.0).unwrap();
            let motion = PlanarMotion { velocity: turn.point_velocity([0.0, 0.0], 0.3), yaw_rate: 0.3 };
            let geom = TrailerGeometry::new(h, lt, 2.0).unwrap();
            let t = trailer_kinematics(conv(iso), &motion, None, &geom,
                &HitchState { angle: st.hitch_angle, angle_rate: 0.0 }, "t");
            prop_assert!(t.hitch_angle_rate_no_slip.abs() < TOL, "{}", t.hitch_angle_rate_no_slip);
        }
    }
}
