//! Velocity of each wheel centre of a two-axle, four-wheel vehicle, and each wheel's
//! no-side-slip constraint (Karnopp & Margolis P1.11, the lecture's "kinematic constraints").
//!
//! # Frames and signs
//!
//! Everything here is planar and written in the axes of one [`Convention`], chosen by the caller:
//!
//! - **SAE J670** (default): body x forward, y **right**; the yaw rate r and every angle (heading
//!   ψ, steer δ, slip α) are positive **clockwise seen from above** (about z down). A positive
//!   steer turns the wheel to the right.
//! - **ISO 8855**: body x forward, y **left**; r and every angle positive **counter-clockwise**
//!   (about z up). A positive steer turns the wheel to the left.
//!
//! In both the formulas are the same right-handed planar algebra (ω × r = r·(−y, x)); the only
//! difference is where the left wheels are: at y = −t/2 in SAE, at y = +t/2 in ISO. The same
//! physical motion therefore has v_y, r, δ, ψ, lateral velocities and slip angles of opposite
//! sign in the two conventions, and x components equal.
//!
//! # Equations
//!
//! A wheel centre at (x_w, y_w) from the CG (body axes), steered by δ, on a body moving with CG
//! velocity (v_x, v_y) and yaw rate r (Karnopp & Margolis eq. 1.18, v_P = v_O + Ω × R):
//!
//! - body-axis velocity: (v_x − r·y_w, v_y + r·x_w)
//! - wheel axes (longitudinal along the wheel plane, lateral across it):
//!   v_long = v_wx cos δ + v_wy sin δ, v_lat = −v_wx sin δ + v_wy cos δ
//! - no-side-slip constraint: v_lat = (v_y + x_w·r)·cos δ − (v_x − y_w·r)·sin δ = 0
//! - slip angle: α = atan2(v_lat, v_long), the angle from the wheel's heading to its velocity,
//!   positive in the convention's angle sense (undefined at standstill).
//!
//! With the CG velocity given in earth axes (V_X, V_Y) and heading ψ, (v_x, v_y) = R(−ψ)(V_X, V_Y)
//! and the constraint becomes the lecture's second form:
//! V_Y cos(ψ + δ) − V_X sin(ψ + δ) + r·(x_w cos δ + y_w sin δ) = 0.
//!
//! The lecture writes P1.11 in y-**left** axes (ISO-like: front right wheel at y = −w/2, so it
//! gets v_x + (w/2)ω). With a = [`AxleGeometry::cg_to_front_axle`], b = `cg_to_rear_axle`:
//!
//! | wheel | ISO (lecture) body | SAE body |
//! |---|---|---|
//! | front right | (v_y + aω) cos δ − (v_x + (w/2)ω) sin δ = 0 | (v_y + ar) cos δ − (v_x − (w/2)r) sin δ = 0 |
//! | front left | (v_y + aω) cos δ − (v_x − (w/2)ω) sin δ = 0 | (v_y + ar) cos δ − (v_x + (w/2)r) sin δ = 0 |
//! | rear (both) | v_y − bω = 0 | v_y − br = 0 |
//!
//! Earth form: the sign of the (w/2)·ω·sin δ term flips between conventions in the same way
//! (lecture, ISO: front right −(w/2)ω sin δ, front left +(w/2)ω sin δ; SAE the opposite).

use super::KinematicsError;
use crate::frames::Convention;
use serde::Serialize;

/// Longitudinal and lateral geometry of a two-axle, four-wheel vehicle [m].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AxleGeometry {
    /// Distance from the CG forward to the front axle a [m] (≥ 0).
    pub cg_to_front_axle: f64,
    /// Distance from the CG back to the rear axle b [m] (≥ 0).
    pub cg_to_rear_axle: f64,
    /// Front track width t_f [m] (> 0).
    pub track_front: f64,
    /// Rear track width t_r [m] (> 0).
    pub track_rear: f64,
}

impl AxleGeometry {
    /// Validated geometry: axle distances finite and ≥ 0, wheelbase and tracks > 0.
    pub fn new(
        cg_to_front_axle: f64,
        cg_to_rear_axle: f64,
        track_front: f64,
        track_rear: f64,
    ) -> Result<Self, KinematicsError> {
        super::non_negative("cg_to_front_axle", cg_to_front_axle)?;
        super::non_negative("cg_to_rear_axle", cg_to_rear_axle)?;
        super::positive("wheelbase", cg_to_front_axle + cg_to_rear_axle)?;
        super::positive("track_front", track_front)?;
        super::positive("track_rear", track_rear)?;
        Ok(AxleGeometry { cg_to_front_axle, cg_to_rear_axle, track_front, track_rear })
    }

    /// Wheelbase L = a + b [m].
    pub fn wheelbase(&self) -> f64 {
        self.cg_to_front_axle + self.cg_to_rear_axle
    }

    /// Position (x, y) [m] of a wheel centre from the CG in the axes of `convention`.
    pub fn wheel_position(&self, wheel: Wheel, convention: Convention) -> [f64; 2] {
        let left = left_sign(convention);
        match wheel {
            Wheel::FrontLeft => [self.cg_to_front_axle, left * self.track_front / 2.0],
            Wheel::FrontRight => [self.cg_to_front_axle, -left * self.track_front / 2.0],
            Wheel::RearLeft => [-self.cg_to_rear_axle, left * self.track_rear / 2.0],
            Wheel::RearRight => [-self.cg_to_rear_axle, -left * self.track_rear / 2.0],
        }
    }
}

/// The sign of y on the vehicle's left side: −1 in SAE (y right), +1 in ISO (y left).
pub fn left_sign(convention: Convention) -> f64 {
    match convention {
        Convention::Sae => -1.0,
        Convention::Iso => 1.0,
    }
}

/// One of the four wheels of a two-axle vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Wheel {
    /// Front axle, left side.
    FrontLeft,
    /// Front axle, right side.
    FrontRight,
    /// Rear axle, left side.
    RearLeft,
    /// Rear axle, right side.
    RearRight,
}

impl Wheel {
    /// The four wheels in report order.
    pub const ALL: [Wheel; 4] = [Wheel::FrontLeft, Wheel::FrontRight, Wheel::RearLeft, Wheel::RearRight];

    /// The snake_case name used in reports (`front_left`, …).
    pub fn name(self) -> &'static str {
        match self {
            Wheel::FrontLeft => "front_left",
            Wheel::FrontRight => "front_right",
            Wheel::RearLeft => "rear_left",
            Wheel::RearRight => "rear_right",
        }
    }
}

/// Steer angle of each wheel [rad], positive in the convention's angle sense (SAE: to the right).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct SteerAngles {
    /// Front left δ_fl [rad].
    pub front_left: f64,
    /// Front right δ_fr [rad].
    pub front_right: f64,
    /// Rear left δ_rl [rad] (four-wheel steering; 0 otherwise).
    pub rear_left: f64,
    /// Rear right δ_rr [rad].
    pub rear_right: f64,
}

impl SteerAngles {
    /// Parallel steer: both front wheels at `front`, both rear wheels at `rear` [rad].
    pub fn parallel(front: f64, rear: f64) -> Self {
        SteerAngles { front_left: front, front_right: front, rear_left: rear, rear_right: rear }
    }

    /// The steer angle of one wheel [rad].
    pub fn of(&self, wheel: Wheel) -> f64 {
        match wheel {
            Wheel::FrontLeft => self.front_left,
            Wheel::FrontRight => self.front_right,
            Wheel::RearLeft => self.rear_left,
            Wheel::RearRight => self.rear_right,
        }
    }
}

/// Planar motion of a rigid body at a reference point, in the body's own axes.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct PlanarMotion {
    /// Velocity of the reference point (v_x, v_y) [m/s], body axes of the chosen convention.
    pub velocity: [f64; 2],
    /// Yaw rate r [rad/s], positive in the convention's angle sense.
    pub yaw_rate: f64,
}

impl PlanarMotion {
    /// Motion from the reference point's velocity in earth axes (V_X, V_Y) [m/s] and the heading ψ
    /// [rad]: (v_x, v_y) = R(−ψ)·(V_X, V_Y).
    pub fn from_earth(velocity_earth: [f64; 2], yaw_rate: f64, heading: f64) -> Self {
        PlanarMotion { velocity: rotate(velocity_earth, -heading), yaw_rate }
    }

    /// Velocity [m/s] (body axes) of the body point at `position` [m] from the reference point:
    /// v + r·(−y, x).
    pub fn point_velocity(&self, position: [f64; 2]) -> [f64; 2] {
        [self.velocity[0] - self.yaw_rate * position[1], self.velocity[1] + self.yaw_rate * position[0]]
    }

    /// The instant centre of the motion [m] from the reference point, body axes: the one body
    /// point at rest, (−v_y/r, v_x/r) (v + r·(−y, x) = 0). `None` for a yaw rate of zero, when
    /// the body translates and the centre is at infinity. Every wheel that rolls without side
    /// slip has its axle line (perpendicular to its plane) through this point.
    pub fn instant_centre(&self) -> Option<[f64; 2]> {
        let r = self.yaw_rate;
        (r != 0.0 && r.is_finite()).then(|| [-self.velocity[1] / r, self.velocity[0] / r])
    }
}

/// Rotates a planar vector by `angle` [rad] in the right-handed sense of its axes.
pub fn rotate(v: [f64; 2], angle: f64) -> [f64; 2] {
    let (s, c) = angle.sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}

/// Velocity and constraint of one wheel centre.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WheelKinematics {
    /// Report name (`front_left`, …, `trailer_left`, `trailer_right`).
    pub name: String,
    /// Position of the wheel centre [m] from the body's reference point (tractor: CG; trailer:
    /// hitch), in the body's axes.
    pub position: [f64; 2],
    /// Steer angle δ [rad] relative to the body's x axis.
    pub steer: f64,
    /// Velocity of the wheel centre in the body's axes [m/s].
    pub velocity_body: [f64; 2],
    /// Velocity in the wheel's own axes: [longitudinal, lateral] [m/s].
    pub velocity_wheel: [f64; 2],
    /// Velocity in earth axes [m/s], when the body's heading is known.
    pub velocity_earth: Option<[f64; 2]>,
    /// Lateral velocity (across the wheel plane) [m/s]; zero exactly when the no-side-slip
    /// constraint holds.
    pub lateral_velocity: f64,
    /// Slip angle α = atan2(v_lat, v_long) [rad]; `None` at standstill.
    pub slip_angle: Option<f64>,
}

/// Kinematics of a wheel fixed at `position` on a body with `motion`, steered by `steer`; the
/// earth velocity is given when the body's `heading` [rad] is.
pub fn wheel_on_body(
    name: &str,
    motion: &PlanarMotion,
    position: [f64; 2],
    steer: f64,
    heading: Option<f64>,
) -> WheelKinematics {
    let velocity_body = motion.point_velocity(position);
    let velocity_wheel = rotate(velocity_body, -steer);
    let speed = velocity_wheel[0].hypot(velocity_wheel[1]);
    let scale =
        motion.velocity[0].hypot(motion.velocity[1]) + motion.yaw_rate.abs() * position[0].hypot(position[1]);
    let slip_angle =
        if speed > 1e-12 * scale.max(1.0) { Some(velocity_wheel[1].atan2(velocity_wheel[0])) } else { None };
    WheelKinematics {
        name: name.to_string(),
        position,
        steer,
        velocity_body,
        velocity_wheel,
        velocity_earth: heading.map(|h| rotate(velocity_body, h)),
        lateral_velocity: velocity_wheel[1],
        slip_angle,
    }
}

/// The four wheels of a two-axle vehicle: velocities, lateral velocities (the P1.11 constraints)
/// and slip angles, in the axes of `convention`. `motion` is the CG motion in body axes; pass the
/// heading ψ [rad] to get earth-axis velocities too.
///
/// ```
/// use vdyn::Convention;
/// use vdyn::kinematics::wheels::{AxleGeometry, PlanarMotion, SteerAngles, four_wheels};
/// // Kinematic turn: r = v tan δ / L, v_y = b r, so the rear wheels roll without side slip.
/// let g = AxleGeometry::new(1.2, 1.5, 1.5, 1.5).unwrap();
/// let (v, delta) = (10.0, 0.1_f64);
/// let r = v * delta.tan() / g.wheelbase();
/// let motion = PlanarMotion { velocity: [v, 1.5 * r], yaw_rate: r };
/// let w = four_wheels(Convention::Sae, &g, &SteerAngles::parallel(delta, 0.0), &motion, None);
/// assert_eq!(w[2].name, "rear_left");
/// assert!(w[2].lateral_velocity.abs() < 1e-12 && w[3].lateral_velocity.abs() < 1e-12);
/// ```
pub fn four_wheels(
    convention: Convention,
    geometry: &AxleGeometry,
    steer: &SteerAngles,
    motion: &PlanarMotion,
    heading: Option<f64>,
) -> Vec<WheelKinematics> {
    Wheel::ALL
        .iter()
        .map(|&w| {
            wheel_on_body(w.name(), motion, geometry.wheel_position(w, convention), steer.of(w), heading)
        })
        .collect()
}

/// The coefficients of a wheel's no-side-slip constraint, linear in the motion:
/// c_x·v_x + c_y·v_y + c_r·r = 0 (body form) or c_x·V_X + c_y·V_Y + c_r·r = 0 (earth form).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ConstraintCoefficients {
    /// Coefficient of the x velocity (−sin δ, or −sin(ψ + δ) in earth form) [1].
    pub vx: f64,
    /// Coefficient of the y velocity (cos δ, or cos(ψ + δ)) [1].
    pub vy: f64,
    /// Coefficient of the yaw rate (x_w cos δ + y_w sin δ) [m].
    pub yaw_rate: f64,
}

/// The no-side-slip constraint of a wheel at `position` steered by `steer` (body form), or, with
/// a heading ψ, in terms of the earth-axis CG velocity (the lecture's second form).
pub fn constraint_coefficients(
    position: [f64; 2],
    steer: f64,
    heading: Option<f64>,
) -> ConstraintCoefficients {
    let theta = steer + heading.unwrap_or(0.0);
    let (s, c) = steer.sin_cos();
    ConstraintCoefficients { vx: -theta.sin(), vy: theta.cos(), yaw_rate: position[0] * c + position[1] * s }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frames::rot_z;
    use crate::kinematics::{BodyPoint, rigid_body_point};
    use nalgebra::Vector3;
    use proptest::prelude::*;

    const TOL: f64 = 1e-9;

    fn geometry() -> AxleGeometry {
        AxleGeometry::new(1.2, 1.5, 1.5, 1.5).unwrap()
    }

    /// The lecture's body-form equations (y-left axes = ISO), typed from the slide.
    fn lecture_body(vx: f64, vy: f64, w: f64, a: f64, b: f64, half: f64, d: f64) -> [f64; 4] {
        [
            (vy + a * w) * d.cos() - (vx - half * w) * d.sin(), // front left
            (vy + a * w) * d.cos() - (vx + half * w) * d.sin(), // front right
            vy - b * w,                                         // rear left
            vy - b * w,                                         // rear right
        ]
    }

    /// The lecture's earth-form equations (y-left axes = ISO), typed from the slide.
    #[allow(clippy::too_many_arguments, reason = "the slide's symbols, one argument each")]
    fn lecture_earth(vx: f64, vy: f64, w: f64, a: f64, b: f64, half: f64, d: f64, th: f64) -> [f64; 4] {
        [
            vy * (th + d).cos() + a * w * d.cos() - vx * (th + d).sin() + half * w * d.sin(),
            vy * (th + d).cos() + a * w * d.cos() - vx * (th + d).sin() - half * w * d.sin(),
            vy * th.cos() - b * w - vx * th.sin(),
            vy * th.cos() - b * w - vx * th.sin(),
        ]
    }

    fn lateral(convention: Convention, v: [f64; 2], r: f64, d: f64, heading: Option<f64>) -> [f64; 4] {
        let motion = match heading {
            Some(h) => PlanarMotion::from_earth(v, r, h),
            None => PlanarMotion { velocity: v, yaw_rate: r },
        };
        let w = four_wheels(convention, &geometry(), &SteerAngles::parallel(d, 0.0), &motion, heading);
        [w[0].lateral_velocity, w[1].lateral_velocity, w[2].lateral_velocity, w[3].lateral_velocity]
    }

    #[test]
    fn the_instant_centre_is_at_rest_and_on_every_rolling_wheels_axle_line() {
        // Kinematic turn (v_y = b r, r = v tan δ / L): the centre is beside the rear axle at
        // v_x / r, and a front wheel steered by δ has its axle line through it.
        let g = AxleGeometry::new(1.2, 1.5, 1.5, 1.5).unwrap();
        let (v, delta) = (10.0, 0.2_f64);
        let r = v * delta.tan() / g.wheelbase();
        let motion = PlanarMotion { velocity: [v, 1.5 * r], yaw_rate: r };
        let c = motion.instant_centre().unwrap();
        assert!((c[0] + 1.5).abs() < 1e-12 && (c[1] - v / r).abs() < 1e-9, "{c:?}");
        let at_rest = motion.point_velocity(c);
        assert!(at_rest[0].abs() < 1e-12 && at_rest[1].abs() < 1e-12);
        // Front axle at x = 1.2: the line from it to C is perpendicular to the wheel's heading.
        let to_c = [c[0] - 1.2, c[1]];
        let heading = [delta.cos(), delta.sin()];
        assert!((to_c[0] * heading[0] + to_c[1] * heading[1]).abs() < 1e-9);
        assert_eq!(PlanarMotion { velocity: [v, 0.0], yaw_rate: 0.0 }.instant_centre(), None);
    }

    #[test]
    fn lecture_body_equations_iso() {
        let (vx, vy, r, d) = (20.0, 0.7, 0.3, 0.08);
        let got = lateral(Convention::Iso, [vx, vy], r, d, None);
        let want = lecture_body(vx, vy, r, 1.2, 1.5, 0.75, d);
        for i in 0..4 {
            assert!((got[i] - want[i]).abs() < TOL, "{i}: {got:?} vs {want:?}");
        }
    }

    #[test]
    fn lecture_body_equations_sae_mirror_the_half_track_sign() {
        // SAE: y right, so the lecture's left and right rows swap (the (w/2)·r term flips sign).
        let (vx, vy, r, d) = (20.0, 0.7, 0.3, 0.08);
        let got = lateral(Convention::Sae, [vx, vy], r, d, None);
        let lec = lecture_body(vx, vy, r, 1.2, 1.5, 0.75, d);
        let want = [lec[1], lec[0], lec[2], lec[3]];
        for i in 0..4 {
            assert!((got[i] - want[i]).abs() < TOL, "{i}: {got:?} vs {want:?}");
        }
    }

    #[test]
    fn lecture_earth_equations_both_conventions() {
        let (vx, vy, r, d, th) = (12.0, -3.0, 0.4, -0.1, 0.9);
        let iso = lateral(Convention::Iso, [vx, vy], r, d, Some(th));
        let want = lecture_earth(vx, vy, r, 1.2, 1.5, 0.75, d, th);
        let sae = lateral(Convention::Sae, [vx, vy], r, d, Some(th));
        for i in 0..4 {
            assert!((iso[i] - want[i]).abs() < TOL, "iso {i}: {iso:?} vs {want:?}");
        }
        let want_sae = [want[1], want[0], want[2], want[3]];
        for i in 0..4 {
            assert!((sae[i] - want_sae[i]).abs() < TOL, "sae {i}: {sae:?} vs {want_sae:?}");
        }
    }

    #[test]
    fn constraint_coefficients_reproduce_lateral_velocity() {
        let g = geometry();
        let (v, r, d, h) = ([9.0, 1.0], -0.2, 0.2, 0.5);
        let motion = PlanarMotion::from_earth(v, r, h);
        for wheel in Wheel::ALL {
            let p = g.wheel_position(wheel, Convention::Sae);
            let c = constraint_coefficients(p, d, Some(h));
            let lat = wheel_on_body("w", &motion, p, d, Some(h)).lateral_velocity;
            assert!((c.vx * v[0] + c.vy * v[1] + c.yaw_rate * r - lat).abs() < TOL);
        }
    }

    #[test]
    fn standstill_has_no_slip_angle() {
        let w = four_wheels(
            Convention::Sae,
            &geometry(),
            &SteerAngles::default(),
            &PlanarMotion::default(),
            None,
        );
        assert!(w.iter().all(|k| k.slip_angle.is_none()));
    }

    #[test]
    fn bad_geometry_is_refused() {
        assert!(AxleGeometry::new(1.0, 1.0, 0.0, 1.5).is_err());
        assert!(AxleGeometry::new(-0.1, 1.0, 1.5, 1.5).is_err());
        assert!(AxleGeometry::new(0.0, 0.0, 1.5, 1.5).is_err());
        assert!(AxleGeometry::new(f64::NAN, 1.0, 1.5, 1.5).is_err());
    }

    proptest! {
        /// Independent oracle: the foundation's 3-D rigid-body point motion in SAE axes, rotated to
        /// earth axes with the frames module.
        #[test]
        fn matches_3d_point_motion(vx in -40.0..40.0f64, vy in -5.0..5.0f64, r in -1.0..1.0f64,
                                   d in -0.6..0.6f64, dr in -0.2..0.2f64, h in -3.2..3.2f64) {
            let g = AxleGeometry::new(1.1, 1.6, 1.52, 1.48).unwrap();
            let steer = SteerAngles { front_left: d, front_right: d * 0.9, rear_left: dr, rear_right: dr };
            let motion = PlanarMotion { velocity: [vx, vy], yaw_rate: r };
            let w = four_wheels(Convention::Sae, &g, &steer, &motion, Some(h));
            let pos = [[1.1, -0.76], [1.1, 0.76], [-1.6, -0.74], [-1.6, 0.74]];
            let steers = [d, d * 0.9, dr, dr];
            for i in 0..4 {
                let z = Vector3::zeros();
                let (v, _) = rigid_body_point(&BodyPoint { origin_velocity: Vector3::new(vx, vy, 0.0), origin_accel: z,
                    omega: Vector3::new(0.0, 0.0, r), omega_dot: z, position: Vector3::new(pos[i][0], pos[i][1], 0.0) });
                let wheel_axes = rot_z(steers[i]).transpose() * v;
                let earth = rot_z(h) * v;
                prop_assert!((w[i].velocity_body[0] - v.x).abs() < TOL && (w[i].velocity_body[1] - v.y).abs() < TOL);
                prop_assert!((w[i].lateral_velocity - wheel_axes.y).abs() < TOL);
                prop_assert!((w[i].velocity_wheel[0] - wheel_axes.x).abs() < TOL);
                let e = w[i].velocity_earth.unwrap();
                prop_assert!((e[0] - earth.x).abs() < TOL && (e[1] - earth.y).abs() < TOL);
            }
        }

        /// Lateral velocities do not depend on the frame the CG velocity is given in.
        #[test]
        fn lateral_velocity_is_frame_independent(vx in -40.0..40.0f64, vy in -5.0..5.0f64,
                r in -1.0..1.0f64, d in -0.6..0.6f64, h in -7.0..7.0f64, iso in proptest::bool::ANY) {
            let conv = if iso { Convention::Iso } else { Convention::Sae };
            let body = lateral(conv, [vx, vy], r, d, None);
            let earth_v = rotate([vx, vy], h);
            let earth = lateral(conv, earth_v, r, d, Some(h));
            for i in 0..4 {
                prop_assert!((body[i] - earth[i]).abs() < TOL, "{i}: {body:?} vs {earth:?}");
            }
        }

        /// On the kinematic bicycle's turn circle (r = v_x tan δ / L, v_y = b r) the rear wheels
        /// roll without side slip, and so does the front axle centre steered by δ.
        #[test]
        fn kinematic_bicycle_turn_has_no_rear_side_slip(vx in -30.0..30.0f64, d in -0.6..0.6f64,
                iso in proptest::bool::ANY) {
            let conv = if iso { Convention::Iso } else { Convention::Sae };
            let g = geometry();
            let r = vx * d.tan() / g.wheelbase();
            let motion = PlanarMotion { velocity: [vx, g.cg_to_rear_axle * r], yaw_rate: r };
            let w = four_wheels(conv, &g, &SteerAngles::parallel(d, 0.0), &motion, None);
            prop_assert!(w[2].lateral_velocity.abs() < TOL && w[3].lateral_velocity.abs() < TOL);
            let front_centre = wheel_on_body("f", &motion, [g.cg_to_front_axle, 0.0], d, None);
            prop_assert!(front_centre.lateral_velocity.abs() < TOL);
        }

        /// SAE and ISO describe the same motion as mirror images: y, r, δ, ψ change sign; so do
        /// lateral velocities and slip angles; x components do not.
        #[test]
        fn sae_and_iso_are_mirrored(vx in 0.5..40.0f64, vy in -5.0..5.0f64, r in -1.0..1.0f64,
                                    d in -0.6..0.6f64, dr in -0.2..0.2f64, h in -3.0..3.0f64) {
            let g = geometry();
            let sae = four_wheels(Convention::Sae, &g, &SteerAngles::parallel(d, dr),
                &PlanarMotion { velocity: [vx, vy], yaw_rate: r }, Some(h));
            let iso = four_wheels(Convention::Iso, &g, &SteerAngles::parallel(-d, -dr),
                &PlanarMotion { velocity: [vx, -vy], yaw_rate: -r }, Some(-h));
            for (s, i) in sae.iter().zip(&iso) {
                prop_assert_eq!(&s.name, &i.name);
                prop_assert!((s.velocity_body[0] - i.velocity_body[0]).abs() < TOL);
                prop_assert!((s.velocity_body[1] + i.velocity_body[1]).abs() < TOL);
                prop_assert!((s.lateral_velocity + i.lateral_velocity).abs() < TOL);
                let (es, ei) = (s.velocity_earth.unwrap(), i.velocity_earth.unwrap());
                prop_assert!((es[0] - ei[0]).abs() < TOL && (es[1] + ei[1]).abs() < TOL);
                if let (Some(a), Some(b)) = (s.slip_angle, i.slip_angle) {
                    prop_assert!((a + b).abs() < TOL);
                }
            }
        }
    }
}
