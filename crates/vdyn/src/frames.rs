//! Reference frames: SAE J670 vehicle and earth axes, ISO 8855 axes, and ZYX Euler angles.
//!
//! # Conventions
//!
//! - **SAE J670 vehicle axes** (the lecture's, vdyn's default): origin at the CG, moving with the
//!   vehicle; x forward, y to the right, z down. Roll rate p about x, pitch rate q about y, yaw
//!   rate r about z; a positive yaw rate turns the nose to the right.
//! - **SAE earth axes**: fixed to the ground; X forward (the initial direction of travel), Y to the
//!   right, Z down. Heading ψ is the angle from X to the vehicle's x axis (positive clockwise seen
//!   from above), course ν the angle from X to the CG velocity, and sideslip β = ν − ψ.
//! - **ISO 8855 axes**: x forward, y to the left, z up. A vector changes sign in y and z; yaw,
//!   pitch (about y) and their rates change sign too, roll does not.
//!
//! # Euler angles
//!
//! The vehicle attitude is the intrinsic sequence the lecture insists on: starting from the earth
//! axes, rotate first about z by the yaw ψ, then about the new y by the pitch θ, then about the
//! newest x by the roll φ, which lines the axes up with the vehicle. The rotation that takes
//! body-axis components to earth-axis components is therefore
//! R = Rz(ψ)·Ry(θ)·Rx(φ), and earth→body is its transpose.
//!
//! Body rates follow from the Euler rates by
//! [p, q, r]ᵀ = [φ̇ − ψ̇ sin θ, θ̇ cos φ + ψ̇ sin φ cos θ, −θ̇ sin φ + ψ̇ cos φ cos θ]ᵀ,
//! whose inverse has 1/cos θ in it: at pitch ±90° (gimbal lock) yaw and roll rates are not
//! defined, and [`euler_rates_from_body_rates`] returns [`FrameError::GimbalLock`].
#![warn(clippy::indexing_slicing)]

use nalgebra::{Matrix3, Rotation3, Vector3};
use serde::{Deserialize, Serialize};

/// Pitch angles closer to ±90° than this (in cos θ) count as gimbal lock.
pub const GIMBAL_LOCK_COS_PITCH: f64 = 1e-9;

/// Errors of the frame transforms.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FrameError {
    /// The pitch is at (or numerically at) ±90°, where yaw and roll rates are undefined.
    #[error(
        "pitch {pitch_deg:.6} deg is at gimbal lock (±90 deg): Euler yaw and roll rates are undefined there"
    )]
    GimbalLock {
        /// The pitch angle [deg].
        pitch_deg: f64,
    },
}

/// The three ZYX Euler angles of the vehicle axes relative to the earth axes [rad].
///
/// Intrinsic sequence: yaw ψ about z, then pitch θ about the new y, then roll φ about the newest x.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct EulerZyx {
    /// Yaw (heading) ψ [rad], positive nose right (SAE).
    pub yaw: f64,
    /// Pitch θ [rad], positive nose up (SAE: about the right-pointing y axis).
    pub pitch: f64,
    /// Roll φ [rad], positive right side down (SAE).
    pub roll: f64,
}

/// Euler angle rates [rad/s], named, in the order roll, pitch, yaw rate.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct EulerRates {
    /// Roll angle rate φ̇ [rad/s].
    pub roll_rate: f64,
    /// Pitch angle rate θ̇ [rad/s].
    pub pitch_rate: f64,
    /// Yaw angle rate ψ̇ [rad/s].
    pub yaw_rate: f64,
}

/// Elementary rotation about x by `a` [rad] (a right-handed, active rotation).
pub fn rot_x(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// Elementary rotation about y by `a` [rad].
pub fn rot_y(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// Elementary rotation about z by `a` [rad].
pub fn rot_z(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

impl EulerZyx {
    /// Builds the angle set from yaw, pitch and roll [rad].
    pub fn new(yaw: f64, pitch: f64, roll: f64) -> Self {
        EulerZyx { yaw, pitch, roll }
    }

    /// The rotation matrix taking body-axis components to earth-axis components:
    /// R = Rz(ψ)·Ry(θ)·Rx(φ).
    pub fn body_to_earth(&self) -> Matrix3<f64> {
        rot_z(self.yaw) * rot_y(self.pitch) * rot_x(self.roll)
    }

    /// The rotation taking earth-axis components to body-axis components: Rᵀ.
    pub fn earth_to_body(&self) -> Matrix3<f64> {
        self.body_to_earth().transpose()
    }

    /// Recovers the angles from a body→earth rotation matrix. Pitch is in [−90°, 90°], yaw and
    /// roll in (−180°, 180°]. At gimbal lock the roll is set to zero and the yaw carries the
    /// combined angle.
    pub fn from_body_to_earth(r: &Matrix3<f64>) -> Self {
        let sin_pitch = (-r[(2, 0)]).clamp(-1.0, 1.0);
        let pitch = sin_pitch.asin();
        if pitch.cos() > GIMBAL_LOCK_COS_PITCH {
            EulerZyx { yaw: r[(1, 0)].atan2(r[(0, 0)]), pitch, roll: r[(2, 1)].atan2(r[(2, 2)]) }
        } else {
            // R = Rz(ψ)Ry(±90°)Rx(φ): only ψ ∓ φ is observable.
            EulerZyx { yaw: (-r[(0, 1)]).atan2(r[(1, 1)]), pitch, roll: 0.0 }
        }
    }

    /// The same rotation as nalgebra's `Rotation3` (whose `from_euler_angles(roll, pitch, yaw)`
    /// is also Rz·Ry·Rx; this wrapper keeps the names straight).
    pub fn to_rotation(&self) -> Rotation3<f64> {
        Rotation3::from_euler_angles(self.roll, self.pitch, self.yaw)
    }

    /// True when pitch is at ±90° within [`GIMBAL_LOCK_COS_PITCH`].
    pub fn is_gimbal_locked(&self) -> bool {
        self.pitch.cos().abs() <= GIMBAL_LOCK_COS_PITCH
    }
}

/// Transforms body-axis components of a vector to earth-axis components.
pub fn body_to_earth(angles: &EulerZyx, v_body: &Vector3<f64>) -> Vector3<f64> {
    angles.body_to_earth() * v_body
}

/// Transforms earth-axis components of a vector to body-axis components.
pub fn earth_to_body(angles: &EulerZyx, v_earth: &Vector3<f64>) -> Vector3<f64> {
    angles.earth_to_body() * v_earth
}

/// Body angular velocity (p, q, r) [rad/s] from the Euler angle rates.
///
/// ω_body = φ̇·x̂ + θ̇·Rx(φ)ᵀ·ŷ + ψ̇·(Ry(θ)Rx(φ))ᵀ·ẑ.
pub fn body_rates_from_euler_rates(angles: &EulerZyx, rates: &EulerRates) -> Vector3<f64> {
    let (sr, cr) = angles.roll.sin_cos();
    let (sp, cp) = angles.pitch.sin_cos();
    Vector3::new(
        rates.roll_rate - rates.yaw_rate * sp,
        rates.pitch_rate * cr + rates.yaw_rate * sr * cp,
        -rates.pitch_rate * sr + rates.yaw_rate * cr * cp,
    )
}

/// Euler angle rates from the body angular velocity (p, q, r) [rad/s].
///
/// φ̇ = p + (q sin φ + r cos φ) tan θ, θ̇ = q cos φ − r sin φ, ψ̇ = (q sin φ + r cos φ)/cos θ.
/// Errors at gimbal lock (|cos θ| ≤ [`GIMBAL_LOCK_COS_PITCH`]).
pub fn euler_rates_from_body_rates(
    angles: &EulerZyx,
    body_rates: &Vector3<f64>,
) -> Result<EulerRates, FrameError> {
    let (sr, cr) = angles.roll.sin_cos();
    let (sp, cp) = angles.pitch.sin_cos();
    if cp.abs() <= GIMBAL_LOCK_COS_PITCH {
        return Err(FrameError::GimbalLock { pitch_deg: angles.pitch.to_degrees() });
    }
    let (p, q, r) = (body_rates.x, body_rates.y, body_rates.z);
    let yaw_rate = (q * sr + r * cr) / cp;
    Ok(EulerRates { roll_rate: p + yaw_rate * sp, pitch_rate: q * cr - r * sr, yaw_rate })
}

/// The axis convention of inputs and outputs at the edge.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Convention {
    /// SAE J670: x forward, y right, z down (vdyn's inside convention).
    #[default]
    Sae,
    /// ISO 8855: x forward, y left, z up.
    Iso,
}

crate::suggest::named_choices!(Convention, "convention", { Sae => "sae", Iso => "iso" });

impl Convention {
    /// Converts a vector (position, velocity, force, or an angular vector such as ω) between SAE
    /// and ISO axes. The map is a rotation by 180° about x, so it is its own inverse and also maps
    /// angular vectors correctly: (x, y, z) ↦ (x, −y, −z).
    pub fn flip_vector(v: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(v.x, -v.y, -v.z)
    }

    /// Converts a vector given in `self` axes to SAE axes.
    pub fn to_sae(self, v: &Vector3<f64>) -> Vector3<f64> {
        match self {
            Convention::Sae => *v,
            Convention::Iso => Self::flip_vector(v),
        }
    }

    /// Converts a vector given in SAE axes to `self` axes.
    pub fn from_sae(self, v: &Vector3<f64>) -> Vector3<f64> {
        self.to_sae(v)
    }

    /// Converts ZYX Euler angles between SAE and ISO earth/vehicle axes: yaw and pitch change sign,
    /// roll is unchanged. Its own inverse.
    pub fn flip_euler(angles: &EulerZyx) -> EulerZyx {
        EulerZyx { yaw: -angles.yaw, pitch: -angles.pitch, roll: angles.roll }
    }

    /// A planar angle about the vertical axis (yaw, heading, steer, slip) in SAE sign from `self`.
    pub fn yaw_angle_to_sae(self, angle: f64) -> f64 {
        match self {
            Convention::Sae => angle,
            Convention::Iso => -angle,
        }
    }
}

/// The two frames a vector can be given in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Axes {
    /// The vehicle (body) axes.
    Body,
    /// The earth axes.
    Earth,
}

crate::suggest::named_choices!(Axes, "axes", { Body => "body", Earth => "earth" });

/// A vector given in `from` axes as components in `to` axes, with the Euler angles and the
/// vector both in `convention`'s axes (ISO inputs are mirrored to SAE, rotated, and mirrored
/// back). `from == to` returns the vector unchanged.
pub fn transform_vector(
    convention: Convention,
    angles: &EulerZyx,
    from: Axes,
    to: Axes,
    v: &Vector3<f64>,
) -> Vector3<f64> {
    let angles = match convention {
        Convention::Sae => *angles,
        Convention::Iso => Convention::flip_euler(angles),
    };
    let v_sae = convention.to_sae(v);
    let out = match (from, to) {
        (Axes::Body, Axes::Earth) => body_to_earth(&angles, &v_sae),
        (Axes::Earth, Axes::Body) => earth_to_body(&angles, &v_sae),
        _ => v_sae,
    };
    convention.from_sae(&out)
}

/// [`euler_rates_from_body_rates`] with the Euler angles, the body rates (p, q, r) and the
/// resulting Euler rates in `convention`'s axes (ISO: the pitch and yaw rates change sign).
///
/// # Errors
///
/// [`FrameError::GimbalLock`] at pitch ±90°.
pub fn euler_rates_in(
    convention: Convention,
    angles: &EulerZyx,
    body_rates: &Vector3<f64>,
) -> Result<EulerRates, FrameError> {
    let (angles, w) = match convention {
        Convention::Sae => (*angles, *body_rates),
        Convention::Iso => (Convention::flip_euler(angles), Convention::flip_vector(body_rates)),
    };
    let r = euler_rates_from_body_rates(&angles, &w)?;
    Ok(match convention {
        Convention::Sae => r,
        Convention::Iso => {
            EulerRates { roll_rate: r.roll_rate, pitch_rate: -r.pitch_rate, yaw_rate: -r.yaw_rate }
        }
    })
}

/// [`body_rates_from_euler_rates`] with the Euler angles, the Euler rates and the resulting body
/// rates (p, q, r) in `convention`'s axes (ISO: the pitch and yaw rates and q, r change sign):
/// p = φ̇ − ψ̇ sin θ, q = θ̇ cos φ + ψ̇ sin φ cos θ, r = −θ̇ sin φ + ψ̇ cos φ cos θ [rad/s] (the
/// lecture's kinematic relation of the ZYX angles, Karnopp & Margolis ch. 2). The inverse of
/// [`euler_rates_in`]; defined at every attitude, gimbal lock included.
pub fn body_rates_in(convention: Convention, angles: &EulerZyx, rates: &EulerRates) -> Vector3<f64> {
    match convention {
        Convention::Sae => body_rates_from_euler_rates(angles, rates),
        Convention::Iso => {
            let sae = EulerRates {
                roll_rate: rates.roll_rate,
                pitch_rate: -rates.pitch_rate,
                yaw_rate: -rates.yaw_rate,
            };
            Convention::flip_vector(&body_rates_from_euler_rates(&Convention::flip_euler(angles), &sae))
        }
    }
}

/// Course angle ν [rad] of a horizontal earth-axis velocity (X, Y components, SAE): the angle
/// from X to the velocity, positive towards +Y (to the right).
pub fn course_angle(v_earth_x: f64, v_earth_y: f64) -> f64 {
    v_earth_y.atan2(v_earth_x)
}

/// Sideslip angle β = ν − ψ [rad], wrapped to (−π, π].
pub fn sideslip_angle(course: f64, heading: f64) -> f64 {
    wrap_angle(course - heading)
}

/// Wraps an angle [rad] to (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    let mut w = a.rem_euclid(two_pi);
    if w > std::f64::consts::PI {
        w -= two_pi;
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    fn angle() -> impl Strategy<Value = f64> {
        -3.1f64..3.1
    }
    fn pitch_away_from_lock() -> impl Strategy<Value = f64> {
        -1.5f64..1.5
    }

    #[test]
    fn elementary_rotations_turn_axes_the_right_way() {
        // Yaw 90° (SAE, nose right): body x (forward) points along earth Y (right).
        let r = EulerZyx::new(90f64.to_radians(), 0.0, 0.0).body_to_earth();
        assert_relative_eq!(r * Vector3::x(), Vector3::y(), epsilon = 1e-15);
        // Pitch 90° nose up: body x points along earth −Z (up, since Z is down).
        let r = EulerZyx::new(0.0, 90f64.to_radians(), 0.0).body_to_earth();
        assert_relative_eq!(r * Vector3::x(), -Vector3::z(), epsilon = 1e-15);
        // Roll 90° right side down: body y (right) points along earth Z (down).
        let r = EulerZyx::new(0.0, 0.0, 90f64.to_radians()).body_to_earth();
        assert_relative_eq!(r * Vector3::y(), Vector3::z(), epsilon = 1e-15);
    }

    #[test]
    fn the_sequence_is_yaw_then_pitch_then_roll() {
        // Intrinsic z-y'-x'': the same as rotating the vector about the fixed axes x, then y, then z.
        let e = EulerZyx::new(0.3, -0.4, 1.1);
        let v = Vector3::new(0.2, -1.0, 0.7);
        let by_steps = rot_z(e.yaw) * (rot_y(e.pitch) * (rot_x(e.roll) * v));
        assert_relative_eq!(e.body_to_earth() * v, by_steps, epsilon = 1e-15);
        assert_relative_eq!(e.body_to_earth(), *e.to_rotation().matrix(), epsilon = 1e-14);
    }

    #[test]
    fn gimbal_lock_is_reported() {
        let e = EulerZyx::new(0.2, std::f64::consts::FRAC_PI_2, 0.1);
        assert!(e.is_gimbal_locked());
        let err = euler_rates_from_body_rates(&e, &Vector3::new(0.1, 0.2, 0.3));
        assert!(matches!(err, Err(FrameError::GimbalLock { .. })));
        // The matrix still round-trips as a rotation even though the angles are not unique.
        let back = EulerZyx::from_body_to_earth(&e.body_to_earth());
        assert_relative_eq!(back.body_to_earth(), e.body_to_earth(), epsilon = 1e-9);
    }

    #[test]
    fn sideslip_is_course_minus_heading() {
        let heading = 0.2;
        let beta = 0.05;
        let v_earth = rot_z(heading + beta) * Vector3::new(20.0, 0.0, 0.0);
        let course = course_angle(v_earth.x, v_earth.y);
        assert_relative_eq!(sideslip_angle(course, heading), beta, epsilon = 1e-14);
        assert_relative_eq!(wrap_angle(3.0 * std::f64::consts::PI), std::f64::consts::PI, epsilon = 1e-12);
    }

    proptest! {
        #[test]
        fn rotations_are_orthonormal_with_det_one(y in angle(), p in angle(), r in angle()) {
            let m = EulerZyx::new(y, p, r).body_to_earth();
            prop_assert!((m.transpose() * m - Matrix3::identity()).norm() < 1e-12);
            prop_assert!((m.determinant() - 1.0).abs() < 1e-12);
        }

        #[test]
        fn euler_matrix_euler_round_trips(y in angle(), p in pitch_away_from_lock(), r in angle()) {
            let e = EulerZyx::new(y, p, r);
            let back = EulerZyx::from_body_to_earth(&e.body_to_earth());
            prop_assert!((back.yaw - y).abs() < 1e-9);
            prop_assert!((back.pitch - p).abs() < 1e-9);
            prop_assert!((back.roll - r).abs() < 1e-9);
        }

        #[test]
        fn body_earth_body_is_identity(y in angle(), p in angle(), r in angle(),
                                       vx in -50f64..50.0, vy in -50f64..50.0, vz in -50f64..50.0) {
            let e = EulerZyx::new(y, p, r);
            let v = Vector3::new(vx, vy, vz);
            let back = earth_to_body(&e, &body_to_earth(&e, &v));
            prop_assert!((back - v).norm() < 1e-11);
        }

        #[test]
        fn sae_iso_round_trips_and_mirrors_rotations(y in angle(), p in angle(), r in angle(),
                                                     vx in -5f64..5.0, vy in -5f64..5.0, vz in -5f64..5.0) {
            let v = Vector3::new(vx, vy, vz);
            prop_assert_eq!(Convention::Iso.from_sae(&Convention::Iso.to_sae(&v)), v);
            let e = EulerZyx::new(y, p, r);
            prop_assert_eq!(Convention::flip_euler(&Convention::flip_euler(&e)), e);
            // The same physical rotation written in ISO axes: F·R_sae·F with F = diag(1,−1,−1).
            let f = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, -1.0));
            let iso = Convention::flip_euler(&e).body_to_earth();
            prop_assert!((f * e.body_to_earth() * f - iso).norm() < 1e-12);
        }

        #[test]
        fn euler_rate_mapping_inverts(y in angle(), p in pitch_away_from_lock(), r in angle(),
                                      a in -2f64..2.0, b in -2f64..2.0, c in -2f64..2.0) {
            let e = EulerZyx::new(y, p, r);
            let w = Vector3::new(a, b, c);
            let rates = euler_rates_from_body_rates(&e, &w).map_err(|e| TestCaseError::fail(e.to_string()))?;
            let back = body_rates_from_euler_rates(&e, &rates);
            prop_assert!((back - w).norm() < 1e-9 * (1.0 + w.norm()) / p.cos());
        }

        #[test]
        fn body_rates_in_inverts_euler_rates_in(y in angle(), p in pitch_away_from_lock(), r in angle(),
                                                 wx in -2.0..2.0f64, wy in -2.0..2.0f64, wz in -2.0..2.0f64) {
            let e = EulerZyx::new(y, p, r);
            let w = Vector3::new(wx, wy, wz);
            for c in [Convention::Sae, Convention::Iso] {
                let rates = euler_rates_in(c, &e, &w).map_err(|e| TestCaseError::fail(e.to_string()))?;
                prop_assert!((body_rates_in(c, &e, &rates) - w).norm() < 1e-9 * (1.0 + w.norm() / p.cos().abs()));
            }
        }

        #[test]
        fn euler_rates_agree_with_the_rotation_derivative(y in angle(), p in pitch_away_from_lock(), r in angle(),
                                                          a in -1f64..1.0, b in -1f64..1.0, c in -1f64..1.0) {
            // Independent oracle: Ṙ = R·[ω]× so ω_body = vee(Rᵀ Ṙ), with Ṙ by central differences.
            let e = EulerZyx::new(y, p, r);
            let rates = EulerRates { roll_rate: a, pitch_rate: b, yaw_rate: c };
            let h = 1e-6;
            let at = |t: f64| EulerZyx::new(y + c * t, p + b * t, r + a * t).body_to_earth();
            let rdot = (at(h) - at(-h)) / (2.0 * h);
            let skew = e.body_to_earth().transpose() * rdot;
            let w = Vector3::new(skew[(2, 1)], skew[(0, 2)], skew[(1, 0)]);
            prop_assert!((w - body_rates_from_euler_rates(&e, &rates)).norm() < 1e-7);
        }
    }
}
