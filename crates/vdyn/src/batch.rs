//! Batched stepping: many vehicles of one model advanced together by fixed steps, the vectorised
//! environment step of reinforcement learning and the rollout of sampling MPC.
//!
//! [`Batch<M>`] is generic over the model, so each model's loop is monomorphised and the model
//! inlines into the integrator's stages; [`AnyBatch`] picks the model at run time (for bindings)
//! and costs one `match` per call of [`AnyBatch::step`], not per vehicle.
//!
//! # Semantics
//!
//! - States and inputs are row-major `n × nx` and `n × nu` slices in model order (see
//!   [`crate::models`] for each model's axes and units; SI throughout).
//! - [`Batch::step`] advances every vehicle by `dt` [s] in `substeps` equal steps of RK4 or
//!   explicit Euler, with the vehicle's input held constant over `dt`.
//! - A vehicle whose state becomes non-finite or leaves its model's domain
//!   ([`StateDomain::in_domain`]) is *done*: it keeps its last state that was in the domain and is
//!   not stepped again until [`Batch::reset`] gives it a new one.
//! - Vehicles share one model, or each has its own ([`Batch::per_vehicle`]: per-vehicle
//!   parameters, e.g. a mass per environment for domain randomisation).
//! - Large batches are stepped on several threads (rayon); every vehicle's result is the same
//!   whatever the thread count, since vehicles do not interact.
//! - `st`, `ks`, `kst`, and `std` and `mb` with CommonRoad's tire, in the fast arithmetic are
//!   stepped by the lane engine
//!   ([`crate::lane_engine`]: eight vehicles at a time with the CPU's vector instructions,
//!   within 10⁻¹² of the state's largest component of the scalar engine, the same bits at every
//!   dispatch level, lane position and thread count); the other models, and the parity
//!   arithmetic, by the scalar engine. [`Batch::set_engine`] or `VDYN_SIMD` chooses.
//!
//! ```
//! use vdyn::batch::{Batch, Stepping};
//! use vdyn::models::{VehicleModel, ks::KinematicSingleTrack};
//! let model = KinematicSingleTrack::new(&vdyn::Vehicle::preset("bmw-320i").unwrap()).unwrap();
//! let mut batch = Batch::new(model, 2).unwrap();
//! batch.reset(&[0.0, 0.0, 0.0, 10.0, 0.0, /* second vehicle */ 0.0, 0.0, 0.0, 20.0, 0.0], None).unwrap();
//! batch.step(&[0.0, 0.0, 0.0, 0.0], 0.1, &Stepping::default()).unwrap();
//! let mut x = [0.0; 10];
//! batch.write_states(&mut x).unwrap();
//! assert!((x[0] - 1.0).abs() < 1e-12 && (x[5] - 2.0).abs() < 1e-12); // straight at 10 and 20 m/s
//! ```

use crate::integrate::{euler_step, rk4_step};
use crate::lane_engine::{self, Engine, EngineError, LaneRows};
use crate::models::{
    AnyModel, ModelError, StateVector, VehicleModel, ks::KinematicSingleTrack,
    kst::KinematicSingleTrackTrailer, mb::MultiBody, pm::PointMass, rigid6::RigidBody6, st::SingleTrack,
    std_drift::SingleTrackDrift, stn::SingleTrackNonlinear,
};
use crate::tire::AnyTire;
use rayon::prelude::*;
use std::f64::consts::FRAC_PI_2;

/// Errors of batched stepping: wrong shapes and invalid settings (the caller's input).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BatchError {
    /// An array has the wrong number of values.
    #[error("`{name}` has {got} values, expected {expected} ({rows} vehicles × {per_row} {what})")]
    Shape {
        /// The argument (`x0`, `u`, `mask`, `out`).
        name: &'static str,
        /// Values given.
        got: usize,
        /// Values expected.
        expected: usize,
        /// Vehicles in the batch.
        rows: usize,
        /// Values per vehicle.
        per_row: usize,
        /// What a row holds (`states of st`).
        what: String,
    },
    /// A setting is out of range.
    #[error("`{name}` = {value} is invalid: expected {expected}")]
    Invalid {
        /// The setting.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What was expected.
        expected: &'static str,
    },
    /// Per-vehicle models of different kinds, or an empty list.
    #[error("{0}")]
    Models(String),
    /// A model could not be built.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// `VDYN_SIMD` names no engine this CPU can run.
    #[error(transparent)]
    Engine(#[from] EngineError),
}

pub use crate::integrate::FixedStep;

/// How a step is taken: method, substeps and threads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Stepping {
    /// The method.
    pub method: FixedStep,
    /// Equal substeps per step (≥ 1).
    pub substeps: usize,
    /// Worker threads: 0 lets the batch decide (all cores for large batches, one for small
    /// ones), 1 steps on the calling thread, k > 1 uses at most k.
    pub threads: usize,
}

impl Default for Stepping {
    fn default() -> Self {
        Stepping { method: FixedStep::Rk4, substeps: 1, threads: 0 }
    }
}

/// Below this many vehicles per worker a batch is stepped on one thread: the hand-off to the
/// thread pool (a few microseconds) would cost more than it saves.
pub const ROWS_PER_THREAD: usize = 256;

/// Where a model's state is meaningful. Outside it the state is finite but the model no longer
/// describes a vehicle, so a batch marks the vehicle done.
pub trait StateDomain: VehicleModel {
    /// Whether `x` is in the model's domain: every component finite, plus the model's own
    /// conditions (the default has none).
    fn in_domain(&self, x: &Self::State) -> bool {
        x.as_ref().iter().all(|v| v.is_finite())
    }

    /// Steps `rows` on the lane engine ([`crate::lane_engine`]) and returns true, or returns
    /// false with nothing stepped when the model has no lane form (the default) or these models
    /// cannot run lane-wise (e.g. the parity arithmetic); the caller then steps them one by one.
    /// A model with a lane form overrides this with a call of [`crate::lane_engine::step_rows`].
    fn step_lanes(rows: LaneRows<'_, Self>) -> bool
    where
        Self: Sized,
    {
        let _ = rows;
        false
    }

    /// Whether [`StateDomain::step_lanes`] steps rows of these models (one shared, or one per
    /// row): false by default; [`crate::lane_engine::supported`] for a model with a lane form.
    fn lanes_supported(models: &[Self]) -> bool
    where
        Self: Sized,
    {
        let _ = models;
        false
    }
}

impl StateDomain for PointMass {}

impl StateDomain for KinematicSingleTrack {
    fn step_lanes(rows: LaneRows<'_, Self>) -> bool {
        lane_engine::step_rows::<lane_engine::KsLanes, 5, 2>(rows)
    }

    fn lanes_supported(models: &[Self]) -> bool {
        lane_engine::supported::<lane_engine::KsLanes, 5, 2>(models)
    }
}

impl StateDomain for SingleTrack {
    fn step_lanes(rows: LaneRows<'_, Self>) -> bool {
        lane_engine::step_rows::<lane_engine::StLanes, 7, 2>(rows)
    }

    fn lanes_supported(models: &[Self]) -> bool {
        lane_engine::supported::<lane_engine::StLanes, 7, 2>(models)
    }
}

/// `std` with CommonRoad's PAC2002 tire, which has a lane form (vdyn's low-speed treatment).
impl StateDomain for SingleTrackDrift {
    fn step_lanes(rows: LaneRows<'_, Self>) -> bool {
        lane_engine::step_rows::<lane_engine::StdLanes, 9, 2>(rows)
    }

    fn lanes_supported(models: &[Self]) -> bool {
        lane_engine::supported::<lane_engine::StdLanes, 9, 2>(models)
    }
}

/// `std` with the vehicle's own tires, on the scalar engine.
impl StateDomain for SingleTrackDrift<AnyTire> {}
impl<T: crate::tire::TireModel> StateDomain for SingleTrackNonlinear<T> {}
impl StateDomain for RigidBody6 {}

/// `kst`: a hitch angle beyond ±90° is a jack-knifed trailer (CommonRoad stops the angle there).
impl StateDomain for KinematicSingleTrackTrailer {
    fn in_domain(&self, x: &[f64; 6]) -> bool {
        x.iter().all(|v| v.is_finite()) && x[5].abs() < FRAC_PI_2
    }

    fn step_lanes(rows: LaneRows<'_, Self>) -> bool {
        lane_engine::step_rows::<lane_engine::KstLanes, 6, 2>(rows)
    }

    fn lanes_supported(models: &[Self]) -> bool {
        lane_engine::supported::<lane_engine::KstLanes, 6, 2>(models)
    }
}

/// `mb`'s domain: finite, with roll and pitch of the sprung mass below 90° (the model has no
/// rollover mechanics).
fn mb_in_domain(x: &[f64; 29]) -> bool {
    x.iter().all(|v| v.is_finite()) && x[6].abs() < FRAC_PI_2 && x[8].abs() < FRAC_PI_2
}

/// `mb` with CommonRoad's PAC2002 tire, which has a lane form.
impl StateDomain for MultiBody {
    fn in_domain(&self, x: &[f64; 29]) -> bool {
        mb_in_domain(x)
    }

    fn step_lanes(rows: LaneRows<'_, Self>) -> bool {
        lane_engine::step_rows::<lane_engine::MbLanes, 29, 2>(rows)
    }

    fn lanes_supported(models: &[Self]) -> bool {
        lane_engine::supported::<lane_engine::MbLanes, 29, 2>(models)
    }
}

/// `mb` with the vehicle's own tires, on the scalar engine.
impl StateDomain for MultiBody<AnyTire> {
    fn in_domain(&self, x: &[f64; 29]) -> bool {
        mb_in_domain(x)
    }
}

/// Many vehicles of one model.
#[derive(Debug, Clone)]
pub struct Batch<M: StateDomain> {
    /// One shared model, or one per vehicle.
    models: Vec<M>,
    states: Vec<M::State>,
    done: Vec<bool>,
    /// The engine of the models that have a lane form.
    engine: Engine,
}

impl<M: StateDomain + Clone> Batch<M> {
    /// `n` vehicles sharing `model`, all at the zero state (reset them before stepping).
    pub fn new(model: M, n: usize) -> Result<Self, BatchError> {
        if n == 0 {
            return Err(BatchError::Invalid { name: "n", value: 0.0, expected: "at least one vehicle" });
        }
        Ok(Batch {
            models: vec![model],
            states: vec![M::State::zeros(); n],
            done: vec![false; n],
            engine: Engine::from_env()?,
        })
    }
}

impl<M: StateDomain> Batch<M> {
    /// One vehicle per model (per-vehicle parameters).
    pub fn per_vehicle(models: Vec<M>) -> Result<Self, BatchError> {
        let n = models.len();
        if n == 0 {
            return Err(BatchError::Models("per-vehicle models: the list is empty".to_string()));
        }
        Ok(Batch {
            models,
            states: vec![M::State::zeros(); n],
            done: vec![false; n],
            engine: Engine::from_env()?,
        })
    }

    /// The engine that steps the batch: the lane engine at the best level of the CPU, or what
    /// `VDYN_SIMD` chose when the batch was built ([`Engine::from_env`]). Models without a lane
    /// form, and those in the parity arithmetic, are stepped by the scalar engine whatever it says.
    pub fn engine(&self) -> Engine {
        self.engine
    }

    /// Chooses the engine (to compare them, or to force a dispatch level). Every vehicle's
    /// numbers agree between the engines within 10⁻¹² of the state's largest component (bit for bit between the dispatch
    /// levels of the lane engine); see [`crate::lane_engine`].
    pub fn set_engine(&mut self, engine: Engine) {
        self.engine = engine;
    }

    /// Number of vehicles.
    pub fn len(&self) -> usize {
        self.states.len()
    }

    /// Always false: a batch has at least one vehicle.
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    fn shape(&self, name: &'static str, got: usize, per_row: usize, what: &str) -> Result<(), BatchError> {
        let rows = self.len();
        if got == rows * per_row {
            Ok(())
        } else {
            let model = self.models.first().map_or("", |m| m.info().name);
            Err(BatchError::Shape {
                name,
                got,
                expected: rows * per_row,
                rows,
                per_row,
                what: format!("{what} of {model}"),
            })
        }
    }

    /// Sets the states from `x0` (`n × nx`), every vehicle or only those where `mask` is true,
    /// and clears their done flags. A row that is not in the domain is set and flagged done.
    pub fn reset(&mut self, x0: &[f64], mask: Option<&[bool]>) -> Result<(), BatchError> {
        let nx = M::State::LEN;
        self.shape("x0", x0.len(), nx, "states")?;
        if let Some(mask) = mask {
            self.shape("mask", mask.len(), 1, "flags")?;
        }
        let shared = self.models.len() == 1;
        for (i, (row, (state, done))) in
            x0.chunks_exact(nx).zip(self.states.iter_mut().zip(self.done.iter_mut())).enumerate()
        {
            if mask.is_some_and(|m| !m.get(i).copied().unwrap_or(false)) {
                continue;
            }
            state.as_mut().copy_from_slice(row);
            let model = if shared { self.models.first() } else { self.models.get(i) };
            *done = !model.is_some_and(|m| m.in_domain(state));
        }
        Ok(())
    }

    /// Advances every vehicle that is not done by `dt` [s] with its input row of `u` (`n × nu`).
    pub fn step(&mut self, u: &[f64], dt: f64, how: &Stepping) -> Result<(), BatchError> {
        let nu = M::Input::LEN;
        self.shape("u", u.len(), nu, "inputs")?;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(BatchError::Invalid {
                name: "dt",
                value: dt,
                expected: "a positive step in seconds",
            });
        }
        if how.substeps == 0 {
            return Err(BatchError::Invalid { name: "substeps", value: 0.0, expected: "at least 1" });
        }
        let h = dt / how.substeps as f64;
        let threads = match how.threads {
            0 => rayon::current_num_threads().min(self.len() / ROWS_PER_THREAD).max(1),
            k => k.min(self.len()),
        };
        let shared = self.models.len() == 1;
        let models = &self.models;
        let (method, substeps) = (how.method, how.substeps);
        if let Engine::Lanes(level) = self.engine
            && M::lanes_supported(models)
        {
            self.step_lanes(u, h, substeps, method, level, threads);
            return Ok(());
        }
        // Every row is independent: its model, state, done flag and input. Rows are taken in
        // pairs, whose RK4 stages are interleaved (two independent dependency chains for the
        // out-of-order core); a row on its own, or beside one that is done, is stepped alone.
        // Either way a row's arithmetic is the same, operation for operation.
        let step_rows = |first: usize, states: &mut [M::State], done: &mut [bool], u: &[f64]| {
            let model = |k: usize| if shared { models.first() } else { models.get(first + k) };
            let mut rows = states.chunks_mut(2).zip(done.chunks_mut(2)).zip(u.chunks(2 * nu));
            let mut k = 0;
            for ((states, done), u) in &mut rows {
                match (states, done) {
                    ([sa, sb], [da, db]) if !*da && !*db => {
                        if let (Some(ma), Some(mb)) = (model(k), model(k + 1)) {
                            let (ua, ub) = u.split_at(nu);
                            let (a, b) = advance_pair(ma, mb, sa, sb, ua, ub, h, substeps, method);
                            (*da, *db) = (!a, !b);
                        }
                    }
                    (states, done) => {
                        for (j, ((state, done), u)) in
                            states.iter_mut().zip(done.iter_mut()).zip(u.chunks_exact(nu)).enumerate()
                        {
                            if let Some(m) = model(k + j)
                                && !*done
                            {
                                *done = !advance(m, state, u, h, substeps, method);
                            }
                        }
                    }
                }
                k += 2;
            }
        };
        if threads <= 1 {
            step_rows(0, &mut self.states, &mut self.done, u);
        } else {
            // A few chunks per thread even out vehicles that cost more (the low-speed branch).
            let rows = self.len().div_ceil(threads * 4).max(1);
            self.states
                .par_chunks_mut(rows)
                .zip(self.done.par_chunks_mut(rows))
                .zip(u.par_chunks(rows * nu))
                .enumerate()
                .with_max_len(1)
                .for_each(|(c, ((states, done), u))| step_rows(c * rows, states, done, u));
        }
        Ok(())
    }

    /// [`Batch::step`] on the lane engine: chunks of whole groups on the threads (a row's numbers
    /// do not depend on its group, so neither on the chunking).
    fn step_lanes(
        &mut self,
        u: &[f64],
        h: f64,
        substeps: usize,
        method: FixedStep,
        level: lane_engine::Level,
        threads: usize,
    ) {
        let nu = M::Input::LEN;
        let models = &self.models;
        let step = |first: usize, states: &mut [M::State], done: &mut [bool], u: &[f64]| {
            M::step_lanes(LaneRows { models, first, states, done, u, h, substeps, method, level })
        };
        if threads <= 1 {
            step(0, &mut self.states, &mut self.done, u);
        } else {
            let rows = self.len().div_ceil(threads * 4).next_multiple_of(lane_engine::W);
            self.states
                .par_chunks_mut(rows)
                .zip(self.done.par_chunks_mut(rows))
                .zip(u.par_chunks(rows * nu))
                .enumerate()
                .with_max_len(1)
                .for_each(|(c, ((states, done), u))| {
                    step(c * rows, states, done, u);
                });
        }
    }

    /// Copies the states into `out` (`n × nx`).
    pub fn write_states(&self, out: &mut [f64]) -> Result<(), BatchError> {
        let nx = M::State::LEN;
        self.shape("out", out.len(), nx, "states")?;
        for (row, state) in out.chunks_exact_mut(nx).zip(&self.states) {
            row.copy_from_slice(state.as_ref());
        }
        Ok(())
    }

    /// The done flags, one per vehicle.
    pub fn done(&self) -> &[bool] {
        &self.done
    }
}

/// One vehicle through `substeps` steps of `h`; false (and the state left at its last state in
/// the domain) when a step leaves the domain.
#[inline(always)]
fn advance<M: StateDomain>(
    model: &M,
    state: &mut M::State,
    u: &[f64],
    h: f64,
    substeps: usize,
    method: FixedStep,
) -> bool {
    let mut input = M::Input::zeros();
    input.as_mut().copy_from_slice(u);
    let mut rhs = |_t: f64, x: &M::State| model.derivative(x, &input);
    for _ in 0..substeps {
        let next = match method {
            FixedStep::Rk4 => rk4_step(&mut rhs, 0.0, state, h),
            FixedStep::Euler => euler_step(&mut rhs, 0.0, state, h),
        };
        if !model.in_domain(&next) {
            return false;
        }
        *state = next;
    }
    true
}

/// Two vehicles through `substeps` steps of `h`, their RK4 stages interleaved; each result as
/// [`advance`] gives it for the vehicle alone, bit for bit (the same operations in the same
/// order as [`rk4_step`]). Explicit Euler has no stages to interleave and steps each alone.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn advance_pair<M: StateDomain>(
    ma: &M,
    mb: &M,
    sa: &mut M::State,
    sb: &mut M::State,
    ua: &[f64],
    ub: &[f64],
    h: f64,
    substeps: usize,
    method: FixedStep,
) -> (bool, bool) {
    if !matches!(method, FixedStep::Rk4) {
        return (advance(ma, sa, ua, h, substeps, method), advance(mb, sb, ub, h, substeps, method));
    }
    let (mut ia, mut ib) = (M::Input::zeros(), M::Input::zeros());
    ia.as_mut().copy_from_slice(ua);
    ib.as_mut().copy_from_slice(ub);
    for done in 0..substeps {
        let (na, nb) = rk4_pair(ma, mb, sa, sb, &ia, &ib, h);
        let (oka, okb) = (ma.in_domain(&na), mb.in_domain(&nb));
        if oka {
            *sa = na;
        }
        if okb {
            *sb = nb;
        }
        if !(oka && okb) {
            // The other one goes on alone.
            let rest = substeps - done - 1;
            return (
                oka && advance(ma, sa, ua, h, rest, method),
                okb && advance(mb, sb, ub, h, rest, method),
            );
        }
    }
    (true, true)
}

/// y + c k, component by component (the integrator's `axpy` with one term).
#[inline(always)]
fn add_scaled<S: StateVector>(y: &S, c: f64, k: &S) -> S {
    let mut out = *y;
    for (o, ki) in out.as_mut().iter_mut().zip(k.as_ref()) {
        *o += c * ki;
    }
    out
}

/// One classic RK4 step of two vehicles, stage by stage; each is [`rk4_step`] of its own.
#[inline(always)]
fn rk4_pair<M: VehicleModel>(
    ma: &M,
    mb: &M,
    ya: &M::State,
    yb: &M::State,
    ua: &M::Input,
    ub: &M::Input,
    h: f64,
) -> (M::State, M::State) {
    let half = 0.5 * h;
    let (k1a, k1b) = (ma.derivative(ya, ua), mb.derivative(yb, ub));
    let (k2a, k2b) =
        (ma.derivative(&add_scaled(ya, half, &k1a), ua), mb.derivative(&add_scaled(yb, half, &k1b), ub));
    let (k3a, k3b) =
        (ma.derivative(&add_scaled(ya, half, &k2a), ua), mb.derivative(&add_scaled(yb, half, &k2b), ub));
    let (k4a, k4b) =
        (ma.derivative(&add_scaled(ya, h, &k3a), ua), mb.derivative(&add_scaled(yb, h, &k3b), ub));
    let sixth = h / 6.0;
    let combine = |y: &M::State, k1: &M::State, k2: &M::State, k3: &M::State, k4: &M::State| {
        let mut out = *y;
        for (i, o) in out.as_mut().iter_mut().enumerate() {
            let (a, b, c, d) = (k1.as_ref()[i], k2.as_ref()[i], k3.as_ref()[i], k4.as_ref()[i]);
            *o += sixth * (a + 2.0 * b + 2.0 * c + d);
        }
        out
    };
    (combine(ya, &k1a, &k2a, &k3a, &k4a), combine(yb, &k1b, &k2b, &k3b, &k4b))
}

/// A [`Batch`] of a model chosen at run time.
#[derive(Debug, Clone)]
#[non_exhaustive]
#[allow(missing_docs)] // one variant per model, named as `ModelKind`
pub enum AnyBatch {
    Pm(Batch<PointMass>),
    Ks(Batch<KinematicSingleTrack>),
    Kst(Batch<KinematicSingleTrackTrailer>),
    St(Batch<SingleTrack>),
    Std(Batch<SingleTrackDrift>),
    StdTires(Batch<SingleTrackDrift<AnyTire>>),
    Stn(Batch<SingleTrackNonlinear>),
    StnTires(Batch<SingleTrackNonlinear<AnyTire>>),
    Mb(Batch<MultiBody>),
    MbTires(Batch<MultiBody<AnyTire>>),
    Rigid6(Batch<RigidBody6>),
}

macro_rules! each_batch {
    ($self:expr, |$b:ident| $body:expr) => {
        match $self {
            AnyBatch::Pm($b) => $body,
            AnyBatch::Ks($b) => $body,
            AnyBatch::Kst($b) => $body,
            AnyBatch::St($b) => $body,
            AnyBatch::Std($b) => $body,
            AnyBatch::StdTires($b) => $body,
            AnyBatch::Stn($b) => $body,
            AnyBatch::StnTires($b) => $body,
            AnyBatch::Mb($b) => $body,
            AnyBatch::MbTires($b) => $body,
            AnyBatch::Rigid6($b) => $body,
        }
    };
}

impl AnyBatch {
    /// `n` vehicles sharing `model`.
    pub fn new(model: &AnyModel, n: usize) -> Result<Self, BatchError> {
        Ok(match model {
            AnyModel::Pm(m) => AnyBatch::Pm(Batch::new(*m, n)?),
            AnyModel::Ks(m) => AnyBatch::Ks(Batch::new(*m, n)?),
            AnyModel::Kst(m) => AnyBatch::Kst(Batch::new(*m, n)?),
            AnyModel::St(m) => AnyBatch::St(Batch::new(*m, n)?),
            AnyModel::Std(m) => AnyBatch::Std(Batch::new(**m, n)?),
            AnyModel::StdTires(m) => AnyBatch::StdTires(Batch::new((**m).clone(), n)?),
            AnyModel::Stn(m) => AnyBatch::Stn(Batch::new((**m).clone(), n)?),
            AnyModel::StnTires(m) => AnyBatch::StnTires(Batch::new((**m).clone(), n)?),
            AnyModel::Mb(m) => AnyBatch::Mb(Batch::new(**m, n)?),
            AnyModel::MbTires(m) => AnyBatch::MbTires(Batch::new((**m).clone(), n)?),
            AnyModel::Rigid6(m) => AnyBatch::Rigid6(Batch::new(**m, n)?),
        })
    }

    /// One vehicle per model; every model must be of the same kind.
    pub fn per_vehicle(models: Vec<AnyModel>) -> Result<Self, BatchError> {
        let kind = models
            .first()
            .map(AnyModel::kind)
            .ok_or_else(|| BatchError::Models("per-vehicle models: the list is empty".to_string()))?;
        macro_rules! collect {
            ($variant:ident, |$m:ident| $unwrap:expr) => {{
                let mut out = Vec::with_capacity(models.len());
                for (i, any) in models.into_iter().enumerate() {
                    match any {
                        AnyModel::$variant($m) => out.push($unwrap),
                        other => {
                            return Err(BatchError::Models(format!(
                                "per-vehicle models: vehicle {i} has model `{}`, vehicle 0 has `{kind}`",
                                other.kind()
                            )));
                        }
                    }
                }
                AnyBatch::$variant(Batch::per_vehicle(out)?)
            }};
        }
        // The first vehicle's variant decides (CommonRoad's tires or a vehicle's own): a batch
        // steps one concrete model type.
        Ok(match models.first() {
            Some(AnyModel::Pm(_)) => collect!(Pm, |m| m),
            Some(AnyModel::Ks(_)) => collect!(Ks, |m| m),
            Some(AnyModel::Kst(_)) => collect!(Kst, |m| m),
            Some(AnyModel::St(_)) => collect!(St, |m| m),
            Some(AnyModel::Std(_)) => collect!(Std, |m| *m),
            Some(AnyModel::StdTires(_)) => collect!(StdTires, |m| *m),
            Some(AnyModel::Stn(_)) => collect!(Stn, |m| *m),
            Some(AnyModel::StnTires(_)) => collect!(StnTires, |m| *m),
            Some(AnyModel::Mb(_)) => collect!(Mb, |m| *m),
            Some(AnyModel::MbTires(_)) => collect!(MbTires, |m| *m),
            Some(AnyModel::Rigid6(_)) | None => collect!(Rigid6, |m| *m),
        })
    }

    /// Number of vehicles.
    pub fn len(&self) -> usize {
        each_batch!(self, |b| b.len())
    }

    /// Always false: a batch has at least one vehicle.
    pub fn is_empty(&self) -> bool {
        each_batch!(self, |b| b.is_empty())
    }

    /// See [`Batch::reset`].
    pub fn reset(&mut self, x0: &[f64], mask: Option<&[bool]>) -> Result<(), BatchError> {
        each_batch!(self, |b| b.reset(x0, mask))
    }

    /// See [`Batch::step`].
    pub fn step(&mut self, u: &[f64], dt: f64, how: &Stepping) -> Result<(), BatchError> {
        each_batch!(self, |b| b.step(u, dt, how))
    }

    /// See [`Batch::write_states`].
    pub fn write_states(&self, out: &mut [f64]) -> Result<(), BatchError> {
        each_batch!(self, |b| b.write_states(out))
    }

    /// See [`Batch::done`].
    pub fn done(&self) -> &[bool] {
        each_batch!(self, |b| b.done())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Vehicle;
    use crate::models::ModelKind;

    fn bmw() -> Vehicle {
        Vehicle::preset("bmw-320i").unwrap()
    }

    /// Each vehicle of a batch follows exactly the trajectory of the scalar RK4 step repeated
    /// with the same step h, whatever the thread count, on the scalar engine; within 1e-12
    /// (relative, or absolute below 1) on the lane engine at every dispatch level.
    /// (`integrate_fixed` is not the oracle: its last step is t_end − t, which can differ from
    /// h by an ulp.)
    #[test]
    fn rows_match_the_scalar_integrator_on_any_thread_count() {
        let model = SingleTrack::new(&bmw()).unwrap();
        let n = 701; // odd: a row without a partner at the end of the batch
        let x0: Vec<f64> = (0..n)
            .flat_map(|i| {
                let v = 0.05 + 0.04 * i as f64; // through the low-speed switch up to 28 m/s
                [0.0, 0.0, 0.01 * (i % 7) as f64, v, 0.0, 0.0, 0.0]
            })
            .collect();
        let u: Vec<f64> = (0..n).flat_map(|i| [0.05 * ((i % 5) as f64 - 2.0), 0.5]).collect();
        let (dt, substeps, steps) = (0.01, 4, 20);
        let mut want = Vec::new();
        for (x, u) in x0.chunks(7).zip(u.chunks(2)) {
            let ui = [u[0], u[1]];
            let mut rhs = |_t: f64, y: &[f64; 7]| model.derivative(y, &ui);
            let x: [f64; 7] = x.try_into().unwrap();
            let h = dt / substeps as f64;
            let mut y: [f64; 7] = x;
            for _ in 0..substeps * steps {
                y = rk4_step(&mut rhs, 0.0, &y, h);
            }
            want.extend(y);
        }
        let engines = std::iter::once(Engine::Scalar)
            .chain(lane_engine::Level::ALL.into_iter().filter(|l| l.available()).map(Engine::Lanes));
        for engine in engines {
            for threads in [1, 2, 3, 0] {
                let mut b = Batch::new(model, n).unwrap();
                b.set_engine(engine);
                b.reset(&x0, None).unwrap();
                let how = Stepping { method: FixedStep::Rk4, substeps, threads };
                for _ in 0..steps {
                    b.step(&u, dt, &how).unwrap();
                }
                let mut got = vec![0.0; n * 7];
                b.write_states(&mut got).unwrap();
                if engine == Engine::Scalar {
                    assert_eq!(got, want, "threads = {threads}");
                } else {
                    for (i, (a, b)) in got.iter().zip(&want).enumerate() {
                        assert!(
                            (a - b).abs() <= 1e-12 * b.abs().max(1.0),
                            "{engine:?}, {threads} threads, [{i}]: {a} against {b}"
                        );
                    }
                }
                assert!(b.done().iter().all(|d| !d));
            }
        }
    }

    #[test]
    fn a_vehicle_that_leaves_its_domain_is_frozen_and_flagged_until_reset() {
        let model = SingleTrack::new(&bmw()).unwrap();
        let mut b = Batch::new(model, 2).unwrap();
        let good = [0.0, 0.0, 0.0, 10.0, 0.0, 0.0, 0.0];
        let x0: Vec<f64> = good.iter().chain(&good).copied().collect();
        b.reset(&x0, None).unwrap();
        // A NaN input drives vehicle 1 non-finite at once (an infinite one would be clipped to
        // the vehicle's limits first, as CommonRoad clips it).
        b.step(&[0.0, 0.0, f64::NAN, 0.0], 0.01, &Stepping::default()).unwrap();
        assert_eq!(b.done(), &[false, true]);
        let mut x = [0.0; 14];
        b.write_states(&mut x).unwrap();
        assert_eq!(&x[7..], &good, "frozen at its last finite state");
        b.step(&[0.0; 4], 0.01, &Stepping::default()).unwrap();
        b.write_states(&mut x).unwrap();
        assert_eq!(&x[7..], &good, "not stepped while done");
        assert!((x[0] - 0.2).abs() < 1e-12);
        // Resetting only vehicle 1 clears its flag and leaves vehicle 0 alone.
        b.reset(&[9.0; 14], Some(&[false, true])).unwrap();
        assert_eq!(b.done(), &[false, false]);
        b.write_states(&mut x).unwrap();
        assert!((x[0] - 0.2).abs() < 1e-12 && x[7..].iter().all(|&v| v == 9.0));
    }

    /// Two vehicles stepped side by side (their RK4 stages interleaved): when one leaves the
    /// domain part-way through the substeps, the other finishes them exactly as it would alone.
    #[test]
    fn a_partner_leaving_the_domain_mid_step_does_not_change_the_other_vehicle() {
        let model =
            KinematicSingleTrackTrailer::new(&Vehicle::preset("semi-trailer-truck").unwrap()).unwrap();
        // Vehicle 1 starts near the jack-knife limit and crosses it within the substeps.
        let x0 = [0.0, 0.0, 0.0, 10.0, 0.0, 0.0, 0.0, 0.0, 0.7, 10.0, 0.0, -1.45];
        let u = [0.0, 0.0, 0.4, 0.0];
        let (dt, substeps) = (1.0, 8);
        let mut b = Batch::new(model, 2).unwrap();
        b.reset(&x0, None).unwrap();
        b.step(&u, dt, &Stepping { method: FixedStep::Rk4, substeps, threads: 1 }).unwrap();
        assert_eq!(b.done(), &[false, true]);
        let mut alone = Batch::new(model, 1).unwrap();
        alone.reset(&x0[..6], None).unwrap();
        alone.step(&u[..2], dt, &Stepping { method: FixedStep::Rk4, substeps, threads: 1 }).unwrap();
        let (mut x, mut want) = ([0.0; 12], [0.0; 6]);
        b.write_states(&mut x).unwrap();
        alone.write_states(&mut want).unwrap();
        assert_eq!(&x[..6], &want);
        assert!(
            x[6..].iter().all(|v| v.is_finite()) && x[11].abs() < FRAC_PI_2,
            "its last state in the domain"
        );
        assert_ne!(&x[6..], &x0[6..], "it moved for the substeps before it left");
    }

    #[test]
    fn jackknife_and_rollover_are_out_of_domain() {
        let truck = Vehicle::preset("semi-trailer-truck").unwrap();
        let kst = KinematicSingleTrackTrailer::new(&truck).unwrap();
        assert!(kst.in_domain(&[0.0, 0.0, 0.0, 5.0, 0.0, 1.5]));
        assert!(!kst.in_domain(&[0.0, 0.0, 0.0, 5.0, 0.0, 1.6]));
        let mb = MultiBody::new(&bmw()).unwrap();
        let mut x = mb.init(&[0.0, 0.0, 0.0, 10.0, 0.0, 0.0, 0.0]).unwrap();
        assert!(mb.in_domain(&x));
        x[6] = 1.6;
        assert!(!mb.in_domain(&x));
        let mut b = Batch::new(kst, 1).unwrap();
        b.reset(&[0.0, 0.0, 0.0, 5.0, 0.0, 2.0], None).unwrap();
        assert_eq!(b.done(), &[true], "a reset outside the domain is flagged at once");
    }

    #[test]
    fn per_vehicle_parameters_and_bad_shapes() {
        let light = bmw().with_parameter("mass", 900.0).unwrap();
        let models = vec![
            AnyModel::new(ModelKind::St, &bmw()).unwrap(),
            AnyModel::new(ModelKind::St, &light).unwrap(),
        ];
        let mut b = AnyBatch::per_vehicle(models).unwrap();
        let x = [0.0, 0.0, 0.05, 15.0, 0.0, 0.0, 0.0];
        b.reset(&[x, x].concat(), None).unwrap();
        b.step(&[0.0, 0.0, 0.0, 0.0], 0.05, &Stepping::default()).unwrap();
        let mut out = [0.0; 14];
        b.write_states(&mut out).unwrap();
        assert_ne!(out[5], out[12], "the lighter car yaws differently");
        let err = b.step(&[0.0; 3], 0.01, &Stepping::default()).unwrap_err().to_string();
        assert_eq!(err, "`u` has 3 values, expected 4 (2 vehicles × 2 inputs of st)");
        let err = b.step(&[0.0; 4], -1.0, &Stepping::default()).unwrap_err().to_string();
        assert!(err.contains("`dt` = -1"), "{err}");
        let mixed = vec![
            AnyModel::new(ModelKind::St, &bmw()).unwrap(),
            AnyModel::new(ModelKind::Ks, &bmw()).unwrap(),
        ];
        let err = AnyBatch::per_vehicle(mixed).unwrap_err().to_string();
        assert!(err.contains("vehicle 1 has model `ks`"), "{err}");
    }
}
