//! The run engine and the recorder: integrate any
//! [`VehicleModel`](crate::models::VehicleModel) under open-loop inputs or the path-following
//! driver, record a fixed output grid, stop on events, summarise.
//!
//! # Conventions
//!
//! Model axes (CommonRoad): x east, y north, yaw counter-clockwise, steer left positive. Time
//! [s] from 0. Everything SI.
//!
//! # Recorded columns (stable; the CSV header)
//!
//! `t`, then the model's state names in model order (e.g. `x, y, steer, v, yaw, yaw_rate, slip`
//! for `st`), then the model's inputs as `u_<name>` (e.g. `u_steer_rate, u_accel`), then the
//! derived outputs from [`StandardOutputs`](crate::models::StandardOutputs), always in this order
//! and under these names:
//!
//! | column | meaning | unit |
//! |---|---|---|
//! | `cg_x`, `cg_y` | earth position of the CG | m |
//! | `heading` | yaw angle of the body, counter-clockwise from x | rad |
//! | `speed` | CG speed | m/s |
//! | `yaw_rate_out` | yaw rate, counter-clockwise | rad/s |
//! | `long_accel` | CG acceleration along body x | m/s² |
//! | `lat_accel` | CG acceleration along body y (left) | m/s² |
//! | `steer_angle` | front road-wheel angle, left positive | rad |
//! | `slip_angle_cg` | CG sideslip angle, left positive | rad |
//! | `hitch_angle_out` | trailer minus tractor heading (only for models with a trailer) | rad |
//! | `fz_fl`, `fz_fr`, `fz_rl`, `fz_rr` | tyre normal loads, left and right in the model axes (y left; for `mb` CommonRoad's F_z_RF, F_z_LF, F_z_RR, F_z_LR, see [`crate::models::mb`]); only for models that have them | N |
//! | `euler_yaw`, `euler_pitch`, `euler_roll` | ZYX Euler angles of the body (yaw, then pitch, then roll) in `rigid6`'s SAE axes (z down, yaw clockwise seen from above), only for `rigid6` | rad |
//!
//! Rows: the first at t = 0, then every `record_every` steps of `step` (fixed-step methods) or
//! every `step · record_every` seconds on the dense output (DOPRI5), the last exactly at the end
//! time (the duration, or the time a stop event was located).
//!
//! # Inputs
//!
//! Open-loop signals and the driver command a road-wheel angle and a longitudinal acceleration;
//! they reach the model through the roles its metadata declares
//! ([`ModelInfo::input_roles`](crate::models::ModelInfo::input_roles)): a
//! [`SteerRate`](crate::models::InputRole::SteerRate) input [rad/s] (CommonRoad) gets
//! δ̇ = δ̇_ref + k_δ (δ_ref − δ) with k_δ = [`STEER_TRACKING_GAIN`], i.e. the reference's own rate
//! plus a first-order correction; a [`SteerAngle`](crate::models::InputRole::SteerAngle) input
//! [rad] gets δ_ref; a [`LongitudinalAccel`](crate::models::InputRole::LongitudinalAccel) input
//! gets the acceleration. An input of any other role makes open-loop and driver runs an error
//! (give the raw inputs instead).
//!
//! # Stages
//!
//! `settings` (what a run is: [`RunSpec`], [`SolverSettings`], [`StopEvents`], [`Control`]),
//! `control` (the model's inputs from raw values, signals or the driver), `stepping` (the model as
//! the integrators' right-hand side; the plain fixed-step loop of runs without events, and one loop
//! for any [`Stepper`](crate::integrate::Stepper) — [`FixedStepper`] or [`Dopri5`] — that records
//! the output times on the stepper's interpolant, locates stop events on it and sweeps the
//! footprint over the cones), `recording` (columns, rows, [`Recorded`]), `summary` ([`Summary`]
//! tallied from the typed outputs as each row is recorded, [`StopReason`]), `errors` ([`SimError`],
//! [`Diverged`]); [`simulate`] here runs them in order.

mod control;
mod errors;
mod lanes;
mod recording;
mod settings;
mod stepping;
mod summary;

pub use control::STEER_TRACKING_GAIN;
pub use errors::{Diverged, SimError};
pub use lanes::{LaneRun, simulate_lanes};
pub use recording::{Recorded, Rows, columns};
pub use settings::{Control, MAX_FIXED_STEPS, MAX_ROWS, Method, RunSpec, SolverSettings, StopEvents};
pub use summary::{StopReason, Summary, UnknownStopReason, Warning};

use control::{Inputs, roles};
use errors::non_finite;
use recording::{Layout, row, row_is_finite};
use stepping::{HeldRhs, ModelRhs, Outputs, RowRhs, Watch, min_load, plain_fixed_steps, run_stepper};
use summary::Tally;

use crate::integrate::{Dopri5, Dopri5Settings, FixedGrid, FixedStepper, IntegrateError};
use crate::models::StateVector;
use crate::sim::loads::WheelLoads;

/// Runs `model` from `x0` as `spec` says, with `gravity` [m/s²] for the summary in g.
///
/// The model runs in the arithmetic it was built with; `spec.solver.arithmetic` is applied where
/// a model is built from its kind ([`crate::sim::job::run_kind`]).
///
/// Pure: no I/O, so sweeps can call it in parallel. Generic over the model: the model's
/// right-hand side inlines into the integrator's stages, and the step loop allocates nothing
/// (rows are allocated as they are recorded).
///
/// # Errors
///
/// - [`SimError::Invalid`]: a duration, step or `record_every` that is not positive, or so small
///   that the run would exceed [`MAX_FIXED_STEPS`] steps or [`MAX_ROWS`] rows;
/// - [`SimError::Control`]: raw inputs of the wrong count, or a maneuver or driver for a model
///   with an input none of them can drive (see [Inputs](self#inputs));
/// - [`SimError::Diverged`]: a numerical fault (a non-finite state, a step size underflow, too
///   many steps), with the rows recorded before it and their summary;
/// - [`SimError::Integrate`]: invalid integrator settings (tolerances).
///
/// ```
/// use vdyn::Vehicle;
/// use vdyn::models::{VehicleModel, ks::KinematicSingleTrack};
/// use vdyn::sim::{Control, RunSpec, SolverSettings, StopEvents, StopReason, simulate};
/// let model = KinematicSingleTrack::new(&Vehicle::preset("bmw-320i")?)?;
/// let x0 = model.init(&[0.0, 0.0, 0.0, 10.0, 0.0, 0.0, 0.0]).unwrap();
/// let spec = RunSpec {
///     solver: SolverSettings::default(), // RK4, 1 ms
///     duration: 2.0,
///     stop: StopEvents::default(),
///     control: Control::Raw(vec![0.0, 0.0]), // no steering rate, no longitudinal demand
///     footprint: None,
/// };
/// let run = simulate(&model, x0, &spec, 9.81)?;
/// assert_eq!(run.summary.stop_reason, StopReason::Duration);
/// assert!((run.summary.distance_m - 20.0).abs() < 1e-9); // straight on at 10 m/s
/// let bad = RunSpec { duration: -1.0, ..spec };
/// assert!(simulate(&model, x0, &bad, 9.81).unwrap_err().to_string().contains("duration"));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn simulate<M: WheelLoads>(
    model: &M,
    x0: M::State,
    spec: &RunSpec,
    gravity: f64,
) -> Result<Recorded, SimError> {
    simulate_keeping(model, x0, spec, gravity, Rows::All)
}

/// [`simulate`], keeping the recorded rows `keep` says: with [`Rows::Last`] the run records as
/// [`Rows::All`] does — the same output times, each row's outputs tallied into the summary —
/// but builds no rows, and [`Recorded::rows`] holds the last row alone (none when a fault came
/// before the first finite row). The summary, the course and every error are those of
/// [`simulate`], bit for bit; only the table is shorter.
///
/// # Errors
///
/// Those of [`simulate`]; a [`Diverged`] run's partial rows are the last kept row alone.
///
/// ```
/// use vdyn::Vehicle;
/// use vdyn::models::{VehicleModel, st::SingleTrack};
/// use vdyn::sim::{Control, Rows, RunSpec, SolverSettings, StopEvents, simulate, simulate_keeping};
/// let model = SingleTrack::new(&Vehicle::preset("bmw-320i")?)?;
/// let x0 = model.init(&[0.0, 0.0, 0.0, 15.0, 0.0, 0.0, 0.0]).unwrap();
/// let spec = RunSpec {
///     solver: SolverSettings::default(),
///     duration: 1.0,
///     stop: StopEvents::default(),
///     control: Control::Raw(vec![0.05, 0.5]),
///     footprint: None,
/// };
/// let (all, last) = (simulate(&model, x0, &spec, 9.81)?, simulate_keeping(&model, x0, &spec, 9.81, Rows::Last)?);
/// assert_eq!((all.rows.len(), last.rows.len()), (1001, 1));
/// assert_eq!(last.rows[0], all.rows[1000]);
/// assert_eq!(last.summary, all.summary);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn simulate_keeping<M: WheelLoads>(
    model: &M,
    x0: M::State,
    spec: &RunSpec,
    gravity: f64,
    keep: Rows,
) -> Result<Recorded, SimError> {
    let s = spec.solver;
    let info = model.info();
    let roles = checked_roles(model, spec)?;
    let mut course = match &spec.control {
        Control::Driver { course, .. } => Some((**course).clone()),
        _ => None,
    };
    let inputs = Inputs { control: &spec.control, roles, hint: std::cell::Cell::new(0), step: s.step };
    let u0 = inputs.at(model, 0.0, &x0);
    let held = matches!(spec.control, Control::Raw(_)).then_some(u0);
    // A fixed step beyond the linear stability limit of a decaying mode at the initial state:
    // a run that then reaches absurd magnitudes blew up for numerical reasons and fails with the
    // step to try; one that stays bounded (a stiff mode held back by saturating tyres, such as
    // std's wheel spin) keeps its rows with a warning.
    let unstable = s
        .method
        .fixed()
        .and_then(|fixed| crate::sim::stability::fixed_step_stability(model, &x0, &u0, fixed, s.step));
    let mut f = ModelRhs { model, inputs: &inputs, held };
    let (columns, units) = columns(model);
    let layout = Layout::of(model);
    let mut rows = Vec::new();
    // The reference path of the path errors: the course's, which the run does not change.
    let reference = match &spec.control {
        Control::Driver { course, .. } => Some(&course.reference),
        _ => None,
    };
    let mut tally = Tally::new(reference);
    // With `Rows::Last`: the last output (t, x, u), and once an output has a non-finite value,
    // the one before the first such (the row a faulted run ends with); their rows are built at
    // the end.
    let mut last: Output<M> = None;
    let mut before_non_finite: Option<Output<M>> = None;
    // One row and its summary channels per output time.
    let mut record = |t: f64, x: &M::State| {
        let u = inputs.at(model, t, x);
        let o = model.outputs(x, &u);
        let loads = model.wheel_loads(x);
        match keep {
            Rows::All => {
                let r = row(model, t, x, &u, &o, loads, layout);
                tally.add(t, &o, loads, r.iter().all(|v| v.is_finite()), reference);
                rows.push(r);
            }
            Rows::Last => {
                let finite = row_is_finite(model, t, x, &u, &o, loads, layout);
                tally.add(t, &o, loads, finite, reference);
                if !finite && before_non_finite.is_none() {
                    before_non_finite = Some(last);
                }
                last = Some((t, *x, u));
            }
        }
    };
    record(0.0, &x0);

    let min_load = |x: &M::State| min_load(model, x);
    let has_cones = spec.footprint.is_some() && course.as_ref().is_some_and(|c| !c.cones.is_empty());
    let t_end = spec.duration;
    let mut stop_reason = StopReason::Duration;
    let mut steps = 0usize;

    // The integration; a numerical fault leaves the rows recorded so far in `rows`.
    let outcome = (|| -> Result<(), SimError> {
        let mut rec = |t: f64, x: &M::State| record(t, x);
        let watch = Watch { model, stop: spec.stop, footprint: spec.footprint, has_cones };
        match s.method.fixed() {
            // Without stop events or cones: the plain loop, state in registers.
            Some(fixed) if !(spec.stop.speed_zero || spec.stop.wheel_lift || has_cones) => {
                let grid = FixedGrid::new(0.0, t_end, s.step);
                let done = match (held, &spec.control) {
                    (Some(input), _) => {
                        let mut f = HeldRhs { model, input };
                        plain_fixed_steps(&mut f, x0, grid, fixed, s.record_every, min_load, rec, |_| {})
                    }
                    // Row k held over step k: the row changes between steps, never within one.
                    (None, Control::Held(rows)) => {
                        let input = std::cell::Cell::new(control::held_row::<M>(rows, 0));
                        let mut f = RowRhs { model, input: &input };
                        let next = |k: usize| input.set(control::held_row::<M>(rows, k));
                        plain_fixed_steps(&mut f, x0, grid, fixed, s.record_every, min_load, rec, next)
                    }
                    (None, _) => {
                        plain_fixed_steps(&mut f, x0, grid, fixed, s.record_every, min_load, rec, |_| {})
                    }
                };
                match done {
                    Ok(n) => steps = n,
                    Err(e) => {
                        steps = e.steps;
                        return Err(non_finite(model, e.t1, &e.x1, e.t0, &e.x0, e.lift_time));
                    }
                }
            }
            // With stop events or cones: the stepper's interpolant (cubic Hermite) locates events
            // and sweeps the footprint between steps; the rows are the step ends.
            Some(fixed) => {
                let stepper = FixedStepper::new(&mut f, fixed, 0.0, x0, t_end, s.step);
                let outputs = Outputs::Steps { every: s.record_every, grid: *stepper.grid() };
                let run = run_stepper(stepper, &mut f, &watch, outputs, &mut course, &mut rec, &mut steps);
                stop_reason = run?;
            }
            // DOPRI5: rows on the uniform grid of step × record_every, on the dense output.
            None => {
                let settings =
                    Dopri5Settings { rtol: s.rtol, atol: s.atol, max_step: 0.05, ..Default::default() };
                let stepper = Dopri5::new(&mut f, 0.0, x0, settings)?.until(t_end);
                let outputs = Outputs::Uniform { dt: s.step * s.record_every as f64, t_end };
                let run = run_stepper(stepper, &mut f, &watch, outputs, &mut course, &mut rec, &mut steps);
                stop_reason = run?;
            }
        }
        Ok(())
    })();
    if let Err(error) = outcome {
        let (message, time) = match &error {
            SimError::NonFinite { time, .. } => (error.to_string(), *time),
            SimError::Integrate(IntegrateError::NonFinite { time, component }) => (
                format!(
                    "model `{}`: the state `{}` became non-finite (try a smaller step or another integrator)",
                    info.name,
                    info.states.get(*component).map_or("?", |s| s.name)
                ),
                *time,
            ),
            SimError::Integrate(IntegrateError::StepSizeTooSmall { time, step, .. }) => (
                format!(
                    "model `{}`: the step size fell to {step:e} s (underflow): the equations are stiff or singular here",
                    info.name
                ),
                *time,
            ),
            SimError::Integrate(e @ IntegrateError::TooManySteps { time, .. }) => {
                (format!("model `{}`: {e}", info.name), *time)
            }
            _ => return Err(error),
        };
        // Just before the fault the outputs (accelerations) may already have overflowed while the
        // state was still finite: the kept rows end at the last row that is finite throughout.
        if let Some(k) = rows.iter().position(|r| r.iter().any(|v| !v.is_finite())) {
            rows.truncate(k);
        }
        if keep == Rows::Last {
            let kept = before_non_finite.unwrap_or(last);
            rows.extend(kept.map(|(t, x, u)| row_at(model, t, &x, &u, layout)));
        }
        let summary = tally.up_to_non_finite().summary(
            model,
            course.as_ref(),
            s.method,
            StopReason::NumericalFault,
            steps,
            gravity,
        );
        return Err(SimError::Diverged(Box::new(Diverged {
            message,
            fault: error,
            time,
            partial: Recorded { columns, units, rows, summary, course },
        })));
    }
    let mut summary = tally.summary(model, course.as_ref(), s.method, stop_reason, steps, gravity);
    if let Some(unstable) = unstable {
        if summary.peak_lat_accel_g > BLOWN_UP_LAT_ACCEL_G || summary.peak_yaw_rate_radps > BLOWN_UP_YAW_RATE
        {
            return Err(SimError::Unstable(unstable));
        }
        summary.warnings.push(Warning::StepBeyondStability(unstable));
    }
    rows.extend(last.map(|(t, x, u)| row_at(model, t, &x, &u, layout)));
    Ok(Recorded { columns, units, rows, summary, course })
}

/// The checks of [`simulate_keeping`] before anything runs: the duration, step and
/// `record_every`, the size bounds, the inputs; the roles of the model's inputs for signals and
/// the driver (none for raw and held inputs).
fn checked_roles<M: WheelLoads>(model: &M, spec: &RunSpec) -> Result<Vec<control::Role>, SimError> {
    let s = spec.solver;
    if !(spec.duration > 0.0 && spec.duration.is_finite()) {
        return Err(SimError::Invalid {
            name: "duration",
            value: spec.duration,
            expected: "a positive time",
        });
    }
    if !(s.step > 0.0 && s.step.is_finite()) {
        return Err(SimError::Invalid { name: "step", value: s.step, expected: "a positive time" });
    }
    if s.record_every == 0 {
        return Err(SimError::Invalid { name: "record_every", value: 0.0, expected: "a whole number ≥ 1" });
    }
    if s.method.fixed().is_some() && s.step > spec.duration {
        return Err(SimError::Invalid {
            name: "step",
            value: s.step,
            expected: "a step no longer than the run's duration",
        });
    }
    // Bounds that keep a mistyped step or duration from running for hours or filling memory.
    if s.method.fixed().is_some() && spec.duration / s.step > MAX_FIXED_STEPS {
        return Err(SimError::Invalid {
            name: "step",
            value: s.step,
            expected: "a step of at least duration / 10 000 000 (a fixed-step run is limited to 10 million steps)",
        });
    }
    if spec.duration / (s.step * s.record_every as f64) > MAX_ROWS {
        return Err(SimError::Invalid {
            name: "record_every",
            value: s.record_every as f64,
            expected: "enough to record at most 2 000 000 rows (duration / (step × record_every))",
        });
    }
    let info = model.info();
    let roles = match &spec.control {
        Control::Raw(v) => {
            if v.len() != M::Input::LEN {
                return Err(SimError::Control {
                    model: info.name,
                    message: format!(
                        "expects {} inputs ({}), got {}",
                        M::Input::LEN,
                        info.inputs.iter().map(|s| s.name).collect::<Vec<_>>().join(", "),
                        v.len()
                    ),
                });
            }
            Vec::new()
        }
        Control::Held(rows) => {
            let hold = |message: String| SimError::Control { model: info.name, message };
            let Some(_) = s.method.fixed() else {
                return Err(hold(
                    "held inputs (one row per step) need a fixed-step method (euler or rk4)".into(),
                ));
            };
            if spec.stop.speed_zero || spec.stop.wheel_lift || spec.stop.cone_hit {
                return Err(hold(
                    "held inputs (one row per step) cannot be combined with stop events".into(),
                ));
            }
            let n = FixedGrid::new(0.0, spec.duration, s.step).n;
            if rows.len() < n {
                return Err(hold(format!(
                    "held inputs: {} rows for a run of {n} steps of {} s (one row per step is needed)",
                    rows.len(),
                    s.step
                )));
            }
            if let Some((k, row)) = rows.iter().enumerate().find(|(_, r)| r.len() != M::Input::LEN) {
                return Err(hold(format!(
                    "held inputs: row {k} has {} values, expected {} ({})",
                    row.len(),
                    M::Input::LEN,
                    info.inputs.iter().map(|s| s.name).collect::<Vec<_>>().join(", ")
                )));
            }
            if let Some(k) = rows.iter().position(|r| r.iter().any(|v| !v.is_finite())) {
                return Err(hold(format!("held inputs: row {k} has a value that is not finite")));
            }
            Vec::new()
        }
        _ => roles(model)?,
    };
    Ok(roles)
}

/// An output time [s] with its state and input, if there was one.
type Output<M> =
    Option<(f64, <M as crate::models::VehicleModel>::State, <M as crate::models::VehicleModel>::Input)>;

/// The row recorded at (t, x) under the input `u`.
fn row_at<M: WheelLoads>(model: &M, t: f64, x: &M::State, u: &M::Input, layout: Layout) -> Vec<f64> {
    row(model, t, x, u, &model.outputs(x, u), model.wheel_loads(x), layout)
}

#[cfg(test)]
mod tests;

/// A peak lateral acceleration above this [g] is no vehicle's: with an unstable fixed step it
/// marks a run that blew up.
const BLOWN_UP_LAT_ACCEL_G: f64 = 50.0;

/// A peak yaw rate above this [rad/s] (8 turns a second) marks a run that blew up.
const BLOWN_UP_YAW_RATE: f64 = 50.0;
