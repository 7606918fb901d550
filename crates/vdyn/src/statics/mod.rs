//! Quasi-static analysis: a rigid body on wheel contacts (ME5670 lecture 1–2; Gillespie ch. 1–2).
//!
//! Every analysis here is a case of one problem: a rigid body on contacts in the x–z plane with
//!
//! ```text
//! ΣFx = M·ax,   ΣFz = M·az = 0,   ΣTy = Iyy·αy = 0       (lecture, "Equilibrium condition")
//! ```
//!
//! known external loads and a law at each contact (free-rolling, driven or braked at the friction
//! limit, kinetic sliding, lifted off). [`planar`] solves it; [`mod@axle_loads`], [`mod@limits`] express
//! the lecture's analyses as cases of it and keep Gillespie's closed forms beside them as oracles.
//! A rolling wheel adds its spin equation J·θ̈ = ΣT ([`wheel`]); a block on a floor is the
//! one-contact case with no rotation ([`friction`]). Loads on three or more wheels in 3-D (on a
//! grade, with longitudinal and lateral acceleration and drag) are in [`mod@wheel_loads`].
//!
//! Sign conventions (SAE J670): x forward, z down, pitch moment Ty positive nose-up. Positions
//! are measured from the CG. Grade θ is positive uphill (the vehicle faces up the slope); the
//! analysis axes are aligned with the road surface. A normal load N is positive when the ground
//! pushes up; a tangential contact force F is positive forward (+x).
//!
//! ```
//! use vdyn::statics::{AxleLoadCase, LimitCase, axle_loads, limits};
//!
//! // 1500 kg, front axle 1.2 m ahead of the CG, rear axle 1.5 m behind, CG 0.55 m high.
//! let mut case = AxleLoadCase::at_rest(1500.0, 9.81, 1.2, 1.5, 0.55);
//! case.accel = -0.5 * 9.81; // braking at 0.5 g
//! let r = axle_loads(&case)?;
//! let w = 1500.0 * 9.81;
//! assert!((r.front_axle_n.unwrap() - w * (1.5 + 0.5 * 0.55) / 2.7).abs() < 1e-9);
//!
//! // Rear-wheel drive on μ = 0.8: a/g = μ b / (L − μ h) (Gillespie §2).
//! let l = limits(&LimitCase::level(1500.0, 9.81, 1.2, 1.5, 0.55, 0.8))?;
//! assert!((l.max_accel_rwd_g - 0.8 * 1.2 / (2.7 - 0.8 * 0.55)).abs() < 1e-12);
//! # Ok::<(), vdyn::statics::StaticsError>(())
//! ```
//!
//! Impossible results are never printed as numbers: a normal load that would be negative is
//! reported as lift-off and, where no quasi-static answer exists (two axles, three contacts, or
//! the resultant outside the support polygon), the loads are `None` and the body tips; a friction
//! demand above μs is reported as slip.
#![warn(clippy::indexing_slicing)]

pub mod axle_loads;
pub mod friction;
pub mod limits;
pub mod planar;
pub mod wheel;
pub mod wheel_loads;

pub use axle_loads::{AxleLoadCase, AxleLoads, axle_loads};
pub use friction::{BlockState, FrictionBlock, FrictionResult, SlideDirection, pull_block};
pub use limits::{Limit, LimitCase, LimitLoads, LimitedBy, Limits, limits};
pub use planar::{Contact, ContactLaw, Grade, PlanarProblem, PlanarSolution, PointLoad};
pub use wheel::{RollingBody, Shape, WheelSolution, WheelWarning, roll};
pub use wheel_loads::{LoadLaw, WheelLoadCase, WheelLoads, support_polygon, tipping_edge, wheel_loads};

/// Why a quasi-static problem could not be solved.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StaticsError {
    /// The problem has the wrong number of unknowns for its equations.
    #[error("the problem is not statically determinate: {unknowns} unknowns for {equations} equations")]
    NotDeterminate {
        /// Number of unknowns.
        unknowns: usize,
        /// Number of equations.
        equations: usize,
    },
    /// The equations are singular (for example a CG on the ground cannot tip).
    #[error("the equilibrium equations are singular: {reason}")]
    Singular {
        /// Which configuration caused it.
        reason: &'static str,
    },
    /// An input is out of its physical range.
    #[error("`{name}` = {value} is invalid: expected {expected}")]
    Invalid {
        /// The input's name.
        name: &'static str,
        /// The offending value (SI).
        value: f64,
        /// What was expected.
        expected: &'static str,
    },
}

/// Checks a value is finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, StaticsError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(StaticsError::Invalid { name, value, expected: "a finite value > 0" })
    }
}

/// Checks a value is finite and not negative.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64, StaticsError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(StaticsError::Invalid { name, value, expected: "a finite value ≥ 0" })
    }
}
