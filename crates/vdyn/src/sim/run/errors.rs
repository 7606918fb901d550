//! Errors of a run: invalid settings, control that does not fit the model, numerical faults
//! (with the rows recorded before them).

use super::Recorded;
use crate::integrate::IntegrateError;
use crate::models::{StateVector, VehicleModel};

/// Errors of a run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// The integrator failed.
    #[error(transparent)]
    Integrate(#[from] IntegrateError),
    /// The control does not fit the model.
    #[error("model `{model}`: {message}")]
    Control {
        /// The model's name.
        model: &'static str,
        /// What is wrong.
        message: String,
    },
    /// The state became NaN or infinite: the model left its domain (e.g. `mb` after a wheel
    /// lifted off and the body rolled over) or the step is too large for a stiff model.
    #[error(
        "model `{model}`: the state became non-finite at t = {t1} s (first non-finite state `{state}`, {count} of {total} states){}; the last finite state, at t = {t0} s, had {largest}{}",
        lift_time.map_or(String::new(), |t| format!(", after a wheel lifted off at t = {t:.3} s")),
        if lift_time.is_some() { " (the model has no lift-off or rollover mechanics; its state grew without bound)" } else { " (try a smaller step, or check the inputs)" },
        // Times as a reader writes them (0.6, not 0.6000000000000001).
        t1 = crate::units::format_number(*time),
        t0 = crate::units::format_number(*last_time)
    )]
    NonFinite {
        /// The model's name.
        model: &'static str,
        /// Time of the step that produced the non-finite state [s].
        time: f64,
        /// Name of the first non-finite state (model order).
        state: &'static str,
        /// How many states are non-finite.
        count: usize,
        /// Number of states of the model.
        total: usize,
        /// Time of the last finite state [s].
        last_time: f64,
        /// The last finite state's largest-magnitude component, as `name = value unit`.
        largest: String,
        /// Time the smallest tyre normal load first reached zero, for models with loads [s].
        lift_time: Option<f64>,
    },
    /// The integration failed part-way (a non-finite state, a step-size underflow, too many
    /// steps): the error names the time and the state, and carries the rows recorded up to then.
    /// [`simulate`](super::simulate) returns this for every numerical fault; the other fault variants appear
    /// only inside its message.
    #[error("{0}")]
    Diverged(Box<Diverged>),
    /// The fixed step makes a decaying mode of the model grow (see [`crate::sim::stability`]).
    #[error("{0}")]
    Unstable(crate::sim::stability::UnstableStep),
    /// A setting is out of range.
    #[error("`{name}` = {value} is invalid: expected {expected}")]
    Invalid {
        /// The setting.
        name: &'static str,
        /// The value.
        value: f64,
        /// What was expected.
        expected: &'static str,
    },
}

/// A run that stopped on a numerical fault, with what was recorded before it.
#[derive(Debug, Clone, PartialEq)]
pub struct Diverged {
    /// The fault in words: the model, the state that blew up, and why.
    pub message: String,
    /// The fault as the engine reported it (`NonFinite`, or an integrator error).
    pub fault: SimError,
    /// Time of the fault [s].
    pub time: f64,
    /// The rows recorded up to the fault (all finite; the summary's `stop_reason` is
    /// `numerical_fault`).
    pub partial: Recorded,
}

impl std::fmt::Display for Diverged {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let rows = self.partial.rows.len();
        let last = self.partial.rows.last().and_then(|r| r.first()).copied().unwrap_or(0.0);
        write!(
            f,
            "the run stopped at t = {} s: {}; the {rows} rows up to t = {} s were kept",
            crate::units::format_number(self.time),
            self.message,
            crate::units::format_number(last)
        )
    }
}

/// The error for a non-finite state `x1` at `t1` after the finite state `x0` at `t0`: names the
/// first non-finite state and the largest component of the last finite state.
pub(super) fn non_finite<M: VehicleModel>(
    model: &M,
    t1: f64,
    x1: &M::State,
    t0: f64,
    x0: &M::State,
    lift_time: Option<f64>,
) -> SimError {
    let info = model.info();
    let name = |i: usize| info.states.get(i).map_or("?", |s| s.name);
    let bad: Vec<usize> = (0..M::State::LEN).filter(|&i| !x1.as_ref()[i].is_finite()).collect();
    let big = (0..M::State::LEN)
        .max_by(|&a, &b| x0.as_ref()[a].abs().total_cmp(&x0.as_ref()[b].abs()))
        .unwrap_or(0);
    let unit = info.states.get(big).map_or("", |s| s.unit);
    SimError::NonFinite {
        model: info.name,
        time: t1,
        state: name(bad.first().copied().unwrap_or(0)),
        count: bad.len(),
        total: M::State::LEN,
        last_time: t0,
        largest: format!("{} = {:.4e} {unit}", name(big), x0.as_ref()[big]),
        lift_time,
    }
}
