//! Simulation: open-loop maneuvers, courses and the path-following driver, the run engine and
//! its recorder, scenario files, and derived steady-state results.
//!
//! Axes are the models' (CommonRoad): x east, y north, yaw counter-clockwise from x, steering
//! angle positive to the left. SI units throughout.
//!
//! - [`maneuver`]: constant, table, step (ISO 7401), ramp, sine, sine with dwell (FMVSS 126),
//!   swept sine.
//! - [`course`]: polyline and circle paths, ISO 3888-1/-2 lane changes with cones.
//! - [`driver`]: pure pursuit with a speed controller.
//! - [`run`]: [`simulate`] integrates any model and records the CSV columns listed there; its
//!   stages are files of their own (settings, control, stepping, recording, summary, errors).
//! - [`run_file`]: the run file (`# vdyn run 1`, a `# meta:` JSON line, then CSV): [`run_file::write`]
//!   and [`run_file::read`], with the [`RunMetadata`] that reproduces the run.
//! - [`scenario`]: the TOML scenario format; [`job`]: scenario → run without I/O (for sweeps).
//! - [`derived`]: understeer gradient, characteristic/critical speed, steady-state gains.
//! - [`loads`]: tyre normal loads for the wheel-lift event.
//!
//! ```
//! use vdyn::Vehicle;
//! use vdyn::sim::{Scenario, job};
//!
//! let text = r#"
//! vehicle = "bmw-320i"
//! model = "st"
//! duration = "1 s"
//! [initial]
//! v = "20 m/s"
//! [steering]
//! maneuver = "step"
//! amplitude = "1 deg"
//! "#;
//! let scenario = Scenario::from_toml(text, "inline", &vdyn::UnitContext::default()).unwrap();
//! let vehicle = Vehicle::preset(&scenario.vehicle).unwrap();
//! let run = job::run_scenario(&scenario, &vehicle, "inline", 9.81).unwrap();
//! assert_eq!(run.rows.last().unwrap()[0], 1.0);
//! let r = run.column("yaw_rate_out").unwrap();
//! assert!(run.rows.last().unwrap()[r] > 0.0); // steer left: yaw counter-clockwise
//! ```

pub mod course;
pub mod derived;
pub mod driver;
pub mod job;
pub mod loads;
pub mod maneuver;
pub mod run;
pub mod run_file;
pub mod scenario;
pub mod stability;

pub use course::{Course, Footprint, Iso3888, Path, RacingLine, UnknownIso3888};
pub use driver::PurePursuit;
pub use loads::WheelLoads;
pub use maneuver::Signal;
pub use run::{
    Control, LaneRun, Method, Recorded, Rows, RunSpec, SimError, SolverSettings, StopEvents, StopReason,
    Summary, Warning, simulate, simulate_keeping, simulate_lanes,
};
pub use run_file::{RunFile, RunFileError, RunMetadata};
pub use scenario::{CORE_DIMENSIONS, CORE_NAMES, Initial, Scenario, ScenarioError};
