//! Kinematics: motion of points in moving frames, wheel velocities and their constraints,
//! trailers, and steering geometry.
//!
//! Frames and signs are those of [`crate::frames`]: SAE J670 (x forward, y right, z down) unless
//! a function takes a [`crate::Convention`]; the planar modules ([`wheels`], [`trailer`],
//! [`steering`]) work in the axes of the convention they are given and state their signs at the
//! top.
#![warn(clippy::indexing_slicing)]

mod point_motion;
pub mod report;
pub mod steering;
pub mod trailer;
pub mod wheels;

pub use point_motion::{BodyPoint, RelativeMotion, RelativeMotionTerms, relative_motion, rigid_body_point};

/// Errors of the wheel, trailer and steering kinematics.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum KinematicsError {
    /// A length or ratio that must be positive (and finite) is not.
    #[error("{name} = {value} must be a positive, finite number")]
    NotPositive {
        /// The quantity's name.
        name: &'static str,
        /// The value given [SI].
        value: f64,
    },
    /// A length that must be zero or positive (and finite) is not.
    #[error("{name} = {value} must be zero or positive and finite")]
    Negative {
        /// The quantity's name.
        name: &'static str,
        /// The value given [SI].
        value: f64,
    },
    /// The turn radius puts the turn centre inside the inner wheel track (or is zero).
    #[error(
        "turn radius {radius} m is not outside the inner wheels (half track {half_track} m): expected |radius| > half track"
    )]
    RadiusInsideTrack {
        /// The turn radius [m].
        radius: f64,
        /// Half the track width [m].
        half_track: f64,
    },
    /// The rear steer ratio has no turn centre (parallel steer) or is out of range.
    #[error(
        "rear steer ratio {ratio} has no finite turn centre on this side: expected a ratio below 1 (negative = opposite phase)"
    )]
    RearSteerRatio {
        /// δ_rear / δ_front [1].
        ratio: f64,
    },
    /// In a steady turn the hitch circle is not larger than the trailer: no steady trailer path.
    #[error(
        "the hitch moves on a circle of radius {hitch_radius} m, not larger than the trailer length {trailer_length} m: no steady-state trailer path (the trailer would jackknife)"
    )]
    NoSteadyTrailerPath {
        /// Radius of the hitch point's path [m].
        hitch_radius: f64,
        /// Hitch to trailer axle [m].
        trailer_length: f64,
    },
}

pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, KinematicsError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(KinematicsError::NotPositive { name, value })
    }
}

pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64, KinematicsError> {
    if value.is_finite() && value >= 0.0 { Ok(value) } else { Err(KinematicsError::Negative { name, value }) }
}
