//! Absolute motion of a point described in a moving (translating and rotating) frame.
//!
//! Source: the lecture's "Absolute motion of a particle"; Karnopp & Margolis eq. 1.18 for the
//! rigid-body case. All vectors are components in the moving frame's axes (any right-handed axes,
//! SAE J670 by default); ω is the frame's angular velocity, r the point's position from the
//! frame's origin O.
//!
//! - v_P = v_O + ω × r + v_rel
//! - a_P = a_O + ω̇ × r + ω × (ω × r) + 2 ω × v_rel + a_rel
//!
//! For a point fixed in a rigid body (v_rel = a_rel = 0): v_P = v_O + Ω × R and
//! a_P = a_O + Ω̇ × R + Ω × (Ω × R).

use nalgebra::Vector3;
use serde::Serialize;

/// The motion of the frame and of the point relative to it; all [SI] in the moving axes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RelativeMotion {
    /// Angular velocity ω of the moving frame [rad/s].
    pub omega: Vector3<f64>,
    /// Angular acceleration ω̇ of the moving frame [rad/s²].
    pub omega_dot: Vector3<f64>,
    /// Position r of the point relative to the origin O [m].
    pub position: Vector3<f64>,
    /// Velocity of the point as seen in the moving frame [m/s].
    pub velocity_rel: Vector3<f64>,
    /// Acceleration of the point as seen in the moving frame [m/s²].
    pub accel_rel: Vector3<f64>,
    /// Velocity of the origin O [m/s].
    pub origin_velocity: Vector3<f64>,
    /// Acceleration of the origin O [m/s²].
    pub origin_accel: Vector3<f64>,
}

/// The absolute velocity and acceleration of the point, with each acceleration term by name.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RelativeMotionTerms {
    /// Absolute velocity v_P [m/s].
    pub velocity: [f64; 3],
    /// Absolute acceleration a_P [m/s²] (the sum of the five terms below).
    pub acceleration: [f64; 3],
    /// Transport velocity ω × r [m/s].
    pub transport_velocity: [f64; 3],
    /// Acceleration of the origin a_O [m/s²].
    pub origin_accel: [f64; 3],
    /// Tangential (Euler) term ω̇ × r [m/s²].
    pub tangential: [f64; 3],
    /// Centripetal term ω × (ω × r) [m/s²] (points towards the rotation axis).
    pub centripetal: [f64; 3],
    /// Coriolis term 2 ω × v_rel [m/s²].
    pub coriolis: [f64; 3],
    /// Relative acceleration a_rel [m/s²].
    pub relative: [f64; 3],
}

fn arr(v: Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// Absolute velocity and acceleration of a point moving in a moving frame (the lecture's
/// equations, each term reported).
pub fn relative_motion(m: &RelativeMotion) -> RelativeMotionTerms {
    let transport = m.omega.cross(&m.position);
    let tangential = m.omega_dot.cross(&m.position);
    let centripetal = m.omega.cross(&transport);
    let coriolis = 2.0 * m.omega.cross(&m.velocity_rel);
    let velocity = m.origin_velocity + transport + m.velocity_rel;
    let acceleration = m.origin_accel + tangential + centripetal + coriolis + m.accel_rel;
    RelativeMotionTerms {
        velocity: arr(velocity),
        acceleration: arr(acceleration),
        transport_velocity: arr(transport),
        origin_accel: arr(m.origin_accel),
        tangential: arr(tangential),
        centripetal: arr(centripetal),
        coriolis: arr(coriolis),
        relative: arr(m.accel_rel),
    }
}

/// A point fixed in a rigid body and the body's motion; all SI, components in the body's axes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BodyPoint {
    /// Velocity v_O of the body's reference point O [m/s].
    pub origin_velocity: Vector3<f64>,
    /// Acceleration a_O of O [m/s²].
    pub origin_accel: Vector3<f64>,
    /// Angular velocity Ω of the body [rad/s].
    pub omega: Vector3<f64>,
    /// Angular acceleration Ω̇ of the body [rad/s²].
    pub omega_dot: Vector3<f64>,
    /// Position R of the point from O [m].
    pub position: Vector3<f64>,
}

/// Velocity and acceleration of a point fixed in a rigid body (Karnopp & Margolis eq. 1.18):
/// returns (v_O + Ω × R, a_O + Ω̇ × R + Ω × (Ω × R)).
///
/// ```
/// use nalgebra::Vector3;
/// use vdyn::kinematics::{BodyPoint, rigid_body_point};
///
/// // Spinning at 2 rad/s about z: a point 0.5 m out on x moves at Ω × R = (0, 1, 0) m/s and
/// // accelerates towards the axis at Ω² R = 2 m/s².
/// let p = BodyPoint {
///     omega: Vector3::new(0.0, 0.0, 2.0),
///     position: Vector3::new(0.5, 0.0, 0.0),
///     ..BodyPoint::default()
/// };
/// let (v, a) = rigid_body_point(&p);
/// assert!((v - Vector3::new(0.0, 1.0, 0.0)).norm() < 1e-15);
/// assert!((a - Vector3::new(-2.0, 0.0, 0.0)).norm() < 1e-15);
/// ```
pub fn rigid_body_point(p: &BodyPoint) -> (Vector3<f64>, Vector3<f64>) {
    let transport = p.omega.cross(&p.position);
    (
        p.origin_velocity + transport,
        p.origin_accel + p.omega_dot.cross(&p.position) + p.omega.cross(&transport),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    #[test]
    fn point_on_a_turntable_has_centripetal_acceleration_w2r() {
        // ω = 2 rad/s about z, point fixed at 3 m on x: v = ω r ŷ, a = −ω² r x̂.
        let t = relative_motion(&RelativeMotion {
            omega: Vector3::new(0.0, 0.0, 2.0),
            position: Vector3::new(3.0, 0.0, 0.0),
            ..Default::default()
        });
        assert_eq!(t.velocity, [0.0, 6.0, 0.0]);
        assert_eq!(t.acceleration, [-12.0, 0.0, 0.0]);
        assert_eq!(t.centripetal, [-12.0, 0.0, 0.0]);
    }

    #[test]
    fn bead_sliding_out_along_a_spinning_rod() {
        // Classic hand-worked case: rod spinning at ω about z, bead at r moving out at u with
        // acceleration u̇. a = (u̇ − ω² r) x̂ + (r ω̇ + 2 ω u) ŷ.
        let (w, wd, r, u, ud) = (1.5, 0.5, 0.8, 2.0, 0.3);
        let t = relative_motion(&RelativeMotion {
            omega: Vector3::new(0.0, 0.0, w),
            omega_dot: Vector3::new(0.0, 0.0, wd),
            position: Vector3::new(r, 0.0, 0.0),
            velocity_rel: Vector3::new(u, 0.0, 0.0),
            accel_rel: Vector3::new(ud, 0.0, 0.0),
            ..Default::default()
        });
        assert_relative_eq!(t.acceleration[0], ud - w * w * r, epsilon = 1e-14);
        assert_relative_eq!(t.acceleration[1], r * wd + 2.0 * w * u, epsilon = 1e-14);
        assert_relative_eq!(t.coriolis[1], 2.0 * w * u, epsilon = 1e-14);
        assert_relative_eq!(t.velocity[1], w * r, epsilon = 1e-14);
    }

    #[test]
    fn lecture_p1_11_front_right_wheel_velocity() {
        // Karnopp & Margolis P1.11 in SAE axes (y right): the front right wheel at (a, w/2)
        // gets v_x − (w/2) r forward and v_y + a r lateral.
        let (vx, vy, r, a, half) = (20.0, 0.5, 0.3, 1.2, 0.8);
        let (v, _) = rigid_body_point(&BodyPoint {
            origin_velocity: Vector3::new(vx, vy, 0.0),
            omega: Vector3::new(0.0, 0.0, r),
            position: Vector3::new(a, half, 0.0),
            ..BodyPoint::default()
        });
        assert_relative_eq!(v, Vector3::new(vx - half * r, vy + a * r, 0.0), epsilon = 1e-14);
    }

    proptest! {
        #[test]
        fn velocity_matches_differentiating_the_position(
            w in proptest::array::uniform3(-2f64..2.0),
            r0 in proptest::array::uniform3(-3f64..3.0), u in proptest::array::uniform3(-3f64..3.0))
        {
            // Independent oracle: earth-frame position R(t)·r(t) with R(t) = exp([ω t]×),
            // r(t) = r0 + u t, differentiated by central differences at t = 0.
            let (w, r0, u) = (Vector3::from(w), Vector3::from(r0), Vector3::from(u));
            let pos = |t: f64| nalgebra::Rotation3::new(w * t) * (r0 + u * t);
            let h = 1e-4;
            let v_fd = (pos(h) - pos(-h)) / (2.0 * h);
            let t = relative_motion(&RelativeMotion { omega: w, position: r0, velocity_rel: u, ..Default::default() });
            prop_assert!((Vector3::from(t.velocity) - v_fd).norm() < 1e-6);
        }

        #[test]
        fn acceleration_matches_finite_differences_for_a_fixed_axis(
            axis in proptest::array::uniform3(-1f64..1.0), w in -2f64..2.0, wd in -1f64..1.0,
            r0 in proptest::array::uniform3(-3f64..3.0), u in proptest::array::uniform3(-3f64..3.0),
            ud in proptest::array::uniform3(-1f64..1.0))
        {
            let axis = Vector3::from(axis);
            prop_assume!(axis.norm() > 0.1);
            let n = axis.normalize();
            let (r0, u, ud) = (Vector3::from(r0), Vector3::from(u), Vector3::from(ud));
            // With a fixed axis, R(t) = exp(n (w t + ½ wd t²)) exactly.
            let pos = |t: f64| nalgebra::Rotation3::new(n * (w * t + 0.5 * wd * t * t)) * (r0 + u * t + 0.5 * ud * t * t);
            let h = 1e-3;
            let a_fd = (-pos(2.0 * h) + 16.0 * pos(h) - 30.0 * pos(0.0) + 16.0 * pos(-h) - pos(-2.0 * h)) / (12.0 * h * h);
            let t = relative_motion(&RelativeMotion { omega: n * w, omega_dot: n * wd, position: r0,
                velocity_rel: u, accel_rel: ud, ..Default::default() });
            prop_assert!((Vector3::from(t.acceleration) - a_fd).norm() < 1e-5, "{:?} vs {:?}", t.acceleration, a_fd);
        }
    }
}
