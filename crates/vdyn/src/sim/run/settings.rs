//! What a run is: the integrator settings, the stop events, the control and the duration.

pub use crate::integrate::Method;
use crate::models::{Arithmetic, Gear, LowSpeed, ModelOptions};
use crate::sim::course::{Course, Footprint};
use crate::sim::driver::PurePursuit;
use crate::sim::maneuver::Signal;

/// The most steps a fixed-step (Euler, RK4) run may take: duration / step.
pub const MAX_FIXED_STEPS: f64 = 1.0e7;

/// The most rows a run may record: duration / (step × record_every).
pub const MAX_ROWS: f64 = 2.0e6;

/// The settings of a run's integration: the method, its step and tolerances, the recording
/// interval, and the model options the engine applies where it builds the model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverSettings {
    /// Method.
    pub method: Method,
    /// Fixed step (Euler, RK4) or recording interval base (DOPRI5) [s].
    pub step: f64,
    /// Record every N steps (default 1).
    pub record_every: usize,
    /// Relative tolerance (DOPRI5).
    pub rtol: f64,
    /// Absolute tolerance (DOPRI5).
    pub atol: f64,
    /// How `st`, `std` and `mb` evaluate their right-hand sides (default fast; parity is CommonRoad's
    /// rounding, bit for bit). Applied where the model is built from its kind
    /// ([`crate::sim::job::run_kind`]); [`simulate`](super::simulate) runs the model it is given as it is.
    pub arithmetic: Arithmetic,
    /// Standstill and low speed of the CommonRoad-family models (default physical), applied
    /// with the arithmetic.
    pub low_speed: LowSpeed,
    /// The direction a positive longitudinal demand drives in (default forward).
    pub gear: Gear,
    /// Road grade θ [rad], positive facing uphill (default level).
    pub grade: f64,
}

impl SolverSettings {
    /// The model options these settings name (see [`crate::models::ModelOptions`]).
    pub fn model_options(&self) -> ModelOptions {
        ModelOptions {
            arithmetic: self.arithmetic,
            low_speed: self.low_speed,
            gear: self.gear,
            grade: self.grade,
        }
    }
}

impl Default for SolverSettings {
    fn default() -> Self {
        Self {
            method: Method::Rk4,
            step: 0.001,
            record_every: 1,
            rtol: 1e-6,
            atol: 1e-8,
            arithmetic: Arithmetic::Fast,
            low_speed: LowSpeed::default(),
            gear: Gear::default(),
            grade: 0.0,
        }
    }
}

/// Events that end a run before its duration.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StopEvents {
    /// Stop when the speed falls to zero (braking to rest).
    pub speed_zero: bool,
    /// Stop at the first cone hit.
    pub cone_hit: bool,
    /// Stop when a wheel lifts (its normal load reaches zero; models with wheel loads only).
    pub wheel_lift: bool,
}

/// What drives the model.
#[derive(Debug, Clone, PartialEq)]
pub enum Control {
    /// The model's raw input vector, held constant.
    Raw(Vec<f64>),
    /// The model's raw input vectors, one per step of a fixed-step run: row k is held over
    /// step k, from t_k to t_(k+1) (a zero-order hold at the integrator step, as an FMI
    /// Co-Simulation master holds its inputs over each communication step). Needs a fixed-step
    /// method (Euler, RK4), no stop events, and at least as many rows as steps; rows beyond the
    /// last step are not used.
    Held(Vec<Vec<f64>>),
    /// Open-loop signals: road-wheel steering angle [rad] and longitudinal acceleration [m/s²].
    OpenLoop {
        /// Road-wheel angle signal; `None` keeps the initial angle.
        steer: Option<Signal>,
        /// Acceleration signal; `None` is zero.
        accel: Option<Signal>,
    },
    /// The path-following driver on a course.
    Driver {
        /// The driver.
        driver: PurePursuit,
        /// The course (its cones are marked as the run goes).
        course: Box<Course>,
    },
}

/// A complete run description (no I/O).
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpec {
    /// Integration and recording.
    pub solver: SolverSettings,
    /// End time [s].
    pub duration: f64,
    /// Stop events.
    pub stop: StopEvents,
    /// Inputs.
    pub control: Control,
    /// Body footprint for cone hits (needed with a course that has cones).
    pub footprint: Option<Footprint>,
}
