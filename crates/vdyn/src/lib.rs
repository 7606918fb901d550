//! # vdyn — vehicle dynamics
//!
//! The physics library behind the `vdyn` command-line tool: reference frames and Euler angles,
//! point motion in moving frames, vehicle parameters, quasi-static analysis ([`statics`]: axle and
//! wheel loads, traction/braking/tipping limits, friction, rolling wheels), and (in later modules)
//! wheel kinematics, vehicle models and simulation.
//!
//! Conventions, everywhere unless a module says otherwise:
//! - SI units and radians inside; units are parsed at the edges by [`units`].
//! - SAE J670 axes: x forward, y right, z down (see [`frames`]); ISO 8855 on request.
//! - Euler angles are the intrinsic sequence yaw, then pitch, then roll ([`frames::EulerZyx`]).
//!
//! Sources: T. D. Gillespie, *Fundamentals of Vehicle Dynamics*, SAE 1992; D. C. Karnopp and
//! D. L. Margolis, *Engineering Applications of Dynamics*; the ME5670 lecture 1–2 notes;
//! M. Althoff and G. Würsching, *CommonRoad: Vehicle Models*, 2020.
//!
//! # Robustness
//!
//! No input can make the library panic: every constructor and parser returns a `thiserror` error
//! with context fields instead. `clippy::unwrap_used` and `clippy::expect_used` are on for the whole
//! workspace. `clippy::indexing_slicing` is on in the modules that handle text and user data
//! ([`units`], [`suggest`], [`vehicle`], [`quantity_serde`], [`frames`], [`statics`], [`kinematics`]).
//! It is not on crate-wide: the model right-hand sides index fixed-length state vectors whose length
//! is checked once at the boundary (`to_array` in [`models`], which turns a wrong length into
//! `ModelError`), and writing `x.get(3)` for every state component there would hide the equations
//! without making them safer.
#![deny(missing_docs)]

pub mod batch;
pub mod frames;
pub mod integrate;
pub mod kinematics;
pub mod lane_engine;
pub mod lanes;
pub mod math;
pub mod models;
pub mod performance;
pub mod quantity_serde;
pub mod sim;
pub mod statics;
pub mod suggest;
pub mod sweep;
pub mod tire;
pub mod units;
pub mod vehicle;

pub use frames::{Convention, EulerRates, EulerZyx};
/// Re-exported so that users and the CLI name the same vector types.
pub use nalgebra;
pub use units::{DEFAULT_GRAVITY, Dimension, Quantity, UnitContext, UnitError};
pub use vehicle::{Vehicle, VehicleError};
