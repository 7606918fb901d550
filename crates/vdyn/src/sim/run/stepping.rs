//! Stepping: the model as the integrators' right-hand side, the plain fixed-step loop, and the
//! loop of any [`Stepper`] with output times, stop events and cone checks.

use super::StopReason;
use super::control::Inputs;
use super::errors::{SimError, non_finite};
use super::settings::StopEvents;
use crate::integrate::{FixedGrid, FixedStep, RightHandSide, Stepper, locate_event};
use crate::models::{StateVector, VehicleModel};
use crate::sim::course::{Course, Footprint};
use crate::sim::loads::WheelLoads;
use std::ops::ControlFlow;

/// The model under its inputs as the integrators' right-hand side, inlined into every stage.
pub(super) struct ModelRhs<'a, M: VehicleModel> {
    pub(super) model: &'a M,
    pub(super) inputs: &'a Inputs<'a>,
    /// Constant raw inputs, unpacked once.
    pub(super) held: Option<M::Input>,
}

impl<M: VehicleModel> RightHandSide<M::State> for ModelRhs<'_, M> {
    #[inline(always)]
    fn eval(&mut self, t: f64, x: &M::State) -> M::State {
        match &self.held {
            Some(u) => self.model.derivative(x, u),
            None => self.model.derivative(x, &self.inputs.signals_at(self.model, t, x)),
        }
    }
}

/// A model under constant inputs: the right-hand side of a run with raw control.
pub(super) struct HeldRhs<'a, M: VehicleModel> {
    pub(super) model: &'a M,
    pub(super) input: M::Input,
}

impl<M: VehicleModel> RightHandSide<M::State> for HeldRhs<'_, M> {
    #[inline(always)]
    fn eval(&mut self, _t: f64, x: &M::State) -> M::State {
        self.model.derivative(x, &self.input)
    }
}

/// A model under held inputs that change from step to step ([`super::Control::Held`]): the
/// current step's row, set between steps by the loop.
pub(super) struct RowRhs<'a, M: VehicleModel> {
    pub(super) model: &'a M,
    pub(super) input: &'a std::cell::Cell<M::Input>,
}

impl<M: VehicleModel> RightHandSide<M::State> for RowRhs<'_, M> {
    #[inline(always)]
    fn eval(&mut self, _t: f64, x: &M::State) -> M::State {
        self.model.derivative(x, &self.input.get())
    }
}

/// Where a plain fixed-step run met a non-finite state: the step (t₀, x₀) → (t₁, x₁), the
/// number of finite steps before it, and the first time a normal load reached zero.
pub(super) struct Fault<S> {
    pub(super) t0: f64,
    pub(super) x0: S,
    pub(super) t1: f64,
    pub(super) x1: S,
    pub(super) steps: usize,
    pub(super) lift_time: Option<f64>,
}

/// The fixed-step loop of a run without stop events or cones, kept in a function of its own so
/// that the state lives in registers (the [`Stepper`](crate::integrate::Stepper) loop keeps the
/// previous step and both end slopes for event location): [`FixedGrid::run`] with a finiteness
/// check and the wheel-lift watch after every step; `record` sees every `record_every`-th state
/// and the last; `next_step(i)` runs before step `i` > 0 (held inputs change there). Returns the
/// number of steps.
#[inline(never)]
#[allow(clippy::too_many_arguments)]
pub(super) fn plain_fixed_steps<S: StateVector>(
    f: &mut impl RightHandSide<S>,
    x0: S,
    grid: FixedGrid,
    method: FixedStep,
    record_every: usize,
    min_load: impl Fn(&S) -> f64,
    mut record: impl FnMut(f64, &S),
    mut next_step: impl FnMut(usize),
) -> Result<usize, Box<Fault<S>>> {
    let mut lift_time = None;
    let mut record_countdown = record_every;
    let done = grid.run(f, x0, method, |i, t1, x1, t, x| {
        if x1.as_ref().iter().any(|v| !v.is_finite()) {
            return ControlFlow::Break(Box::new(Fault { t0: t, x0: *x, t1, x1: *x1, steps: i, lift_time }));
        }
        if lift_time.is_none() && min_load(x1) <= 0.0 {
            lift_time = Some(t1);
        }
        record_countdown -= 1;
        if record_countdown == 0 || i + 1 == grid.n {
            record(t1, x1);
            record_countdown = record_every;
        }
        next_step(i + 1);
        ControlFlow::Continue(())
    });
    done.map(|(_, n)| n)
}

/// The smallest tyre normal load [N] (the event function of `wheel_lift`); 1 for models without
/// wheel loads.
pub(super) fn min_load<M: WheelLoads>(model: &M, x: &M::State) -> f64 {
    model.wheel_loads(x).map_or(1.0, |f| f.iter().copied().fold(f64::INFINITY, f64::min))
}

/// What the [`run_stepper`] loop watches: the stop events and the cones.
pub(super) struct Watch<'a, M> {
    pub(super) model: &'a M,
    pub(super) stop: StopEvents,
    pub(super) footprint: Option<Footprint>,
    pub(super) has_cones: bool,
}

/// The output times of a run after t = 0, `k` = 1, 2, …; the last is the stop time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Outputs {
    /// The end of every `every`-th step of a fixed-step grid, and of its last step (the state
    /// itself, no interpolation).
    Steps {
        /// Record every this many steps.
        every: usize,
        /// The grid.
        grid: FixedGrid,
    },
    /// k · `dt` until `t_end` (a time within 10⁻⁹ dt of `t_end` is `t_end`), on the interpolant.
    Uniform {
        /// Interval [s].
        dt: f64,
        /// The stop time [s].
        t_end: f64,
    },
}

impl Outputs {
    /// The `k`-th output time (k ≥ 1).
    fn time(self, k: usize) -> f64 {
        match self {
            Outputs::Steps { every, grid } => grid.end_of((k * every).saturating_sub(1)),
            Outputs::Uniform { dt, t_end } => {
                let t = k as f64 * dt;
                if t < t_end - 1e-9 * dt { t } else { t_end }
            }
        }
    }

    /// The interval between output times [s], the scale of "just before an event".
    fn interval(self) -> f64 {
        match self {
            Outputs::Steps { every, grid } => every as f64 * grid.h,
            Outputs::Uniform { dt, .. } => dt,
        }
    }

    /// The stop time [s].
    fn end(self) -> f64 {
        match self {
            Outputs::Steps { grid, .. } => grid.t_end,
            Outputs::Uniform { t_end, .. } => t_end,
        }
    }
}

/// Sub-sampling interval of the cone check inside a step [s].
const CONE_DT: f64 = 0.005;

/// Runs `stepper` to its stop time or a stop event: after each step, the events (speed reaching
/// zero first, then a wheel lifting) are located on the step's interpolant by
/// [`locate_event`], the footprint is checked against the cones every [`CONE_DT`] on it, and
/// every output time up to the step's end is recorded from it. A stop event ends the run with
/// the output times before it and the event itself as the last row. Returns why the run ended;
/// `steps` holds the accepted steps also on an error.
///
/// # Errors
///
/// [`SimError::NonFinite`] for a non-finite state (naming it), or the stepper's own
/// [`SimError::Integrate`].
pub(super) fn run_stepper<M: WheelLoads, St: Stepper<M::State>>(
    mut stepper: St,
    f: &mut impl RightHandSide<M::State>,
    watch: &Watch<'_, M>,
    outputs: Outputs,
    course: &mut Option<Course>,
    record: &mut impl FnMut(f64, &M::State),
    steps: &mut usize,
) -> Result<StopReason, SimError> {
    let model = watch.model;
    let speed = |x: &M::State| model.outputs(x, &M::Input::zeros()).speed;
    let min_load = |x: &M::State| min_load(model, x);
    let mut check_cones = |x: &M::State| -> bool {
        match (course.as_mut(), watch.footprint) {
            (Some(c), Some(fp)) if !c.cones.is_empty() => {
                let o = model.outputs(x, &M::Input::zeros());
                c.mark_hits(o.cg_x, o.cg_y, o.yaw, fp) > 0
            }
            _ => false,
        }
    };
    let mut k_next = 1usize;
    let mut recorded_end = false;
    // Records the output times before `limit` (`inclusive`: up to and including it).
    let mut record_until = |stepper: &St, limit: f64, inclusive: bool, k_next: &mut usize| {
        let tol = 1e-9 * outputs.interval();
        while !recorded_end {
            let tr = outputs.time(*k_next);
            if if inclusive { tr > limit } else { tr >= limit - tol } {
                break;
            }
            record(tr, &stepper.interpolate(tr));
            recorded_end = tr >= outputs.end();
            *k_next += 1;
        }
    };
    let mut lift_time = None;
    while !stepper.done() {
        let stepped = stepper.step(f);
        *steps = stepper.steps();
        stepped?;
        let (t0, t1) = (stepper.t_prev(), stepper.t());
        let (x0, x1) = (*stepper.y_prev(), *stepper.y());
        if x1.as_ref().iter().any(|v| !v.is_finite()) {
            *steps -= 1;
            return Err(non_finite(model, t1, &x1, t0, &x0, lift_time));
        }
        if lift_time.is_none() && min_load(&x1) <= 0.0 {
            lift_time = Some(t1);
        }
        let interp = |tt: f64| stepper.interpolate(tt);
        let mut event = None;
        if watch.stop.speed_zero {
            let (g0, g1) = (speed(&x0), speed(&x1));
            if g0 > 0.0 && g1 <= 0.0 {
                let te = locate_event(interp, |_, y| speed(y), (t0, g0), (t1, g1), 1e-9);
                event = Some((te, StopReason::SpeedZero));
            }
        }
        if watch.stop.wheel_lift && event.is_none() {
            let (g0, g1) = (min_load(&x0), min_load(&x1));
            if g0 > 0.0 && g1 <= 0.0 {
                let te = locate_event(interp, |_, y| min_load(y), (t0, g0), (t1, g1), 1e-9);
                event = Some((te, StopReason::WheelLift));
            }
        }
        if event.is_none() && watch.has_cones {
            let sub = (((t1 - t0) / CONE_DT).ceil() as usize).max(1);
            let mut hit_at = None;
            for k in 1..=sub {
                let tt = t0 + (t1 - t0) * k as f64 / sub as f64;
                if check_cones(&interp(tt)) && hit_at.is_none() {
                    hit_at = Some(tt);
                }
            }
            if let (true, Some(th)) = (watch.stop.cone_hit, hit_at) {
                event = Some((th, StopReason::ConeHit));
            }
        }
        if let Some((te, reason)) = event {
            // The output times before the event, then the event itself as the last row.
            record_until(&stepper, te, false, &mut k_next);
            record(te, &interp(te));
            return Ok(reason);
        }
        record_until(&stepper, t1, true, &mut k_next);
    }
    Ok(StopReason::Duration)
}
