//! Diagrams to scale for the lecture's figures (ME5670 1–2; Gillespie ch. 1–2; Karnopp &
//! Margolis): free-body diagrams of the wheel, the pulled block and the two-axle vehicle (`loads`,
//! `limits`), the wheel-centre velocities
//! of `vdyn kinematics` with the instant centre, and the steering geometry of `vdyn steering`.
//!
//! Each function takes the library's inputs and result structs and returns a [`Figure`], which
//! is written as SVG ([`Figure::to_svg`]) or drawn into a PNG ([`Figure::to_png`]) from the same
//! shapes. Forces are drawn to one force scale [N per px], lengths to one length scale
//! [m per px], velocities to one velocity scale [m/s per px]; each figure carries a bar for each
//! scale it uses. The SVG names what each part is (see [`canvas`]), so that what is drawn can
//! be read back and checked against the numbers.

pub mod canvas;
pub mod plan;
pub mod statics;
pub mod vehicle;

pub use canvas::Figure;
pub use plan::{SteeringTrailer, kinematics_diagram, steering_diagram};
pub use statics::{friction_diagram, wheel_diagram};
pub use vehicle::{limits_diagram, loads_diagram};
