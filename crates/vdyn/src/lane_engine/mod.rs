//! The lane engine: many vehicles of one model integrated [`W`] at a time in structure-of-arrays
//! form, with the widest vector instructions the CPU has, chosen at run time.
//!
//! # Layout
//!
//! A *group* is [`W`] vehicles. Its state is `[V; NX]`: component j of every vehicle of the group
//! in one [`V`] (`[f64; W]`), so that each operation of a model's right-hand side is one vector
//! instruction over the group (one AVX-512 register, two AVX2 or four SSE2 ones). Parameters sit
//! in lanes too (each model's `Params` holds a [`V`] per parameter), so the vehicles of a group
//! may differ in their parameters ([`crate::batch::Batch::per_vehicle`], a sweep over the mass)
//! at no cost against a shared set: a shared model is the same `Params` with every lane equal.
//! A group that is not full is padded with copies of its first vehicle; padding lanes are
//! computed and thrown away. There is no scalar tail.
//!
//! # Branches are masks
//!
//! Every branch of a model (CommonRoad's low-speed switch, vdyn's physical low-speed band, the
//! input limits, the stick–slip brake, the jack-knife stop) is evaluated for every lane and
//! chosen lane by lane with [`select`] on a [`Mask`]. Where one side of a branch is expensive and
//! rare (the low-speed band of `st`), it is evaluated only when some lane of the group needs it
//! — one test for the whole group — and then still chosen lane by lane. So a vehicle's numbers
//! never depend on the other vehicles of its group, on its position in the group, on the thread
//! that steps it or on the shard it falls in.
//!
//! # Agreement with the scalar engine
//!
//! The scalar engine (the models' [`crate::models::VehicleModel::derivative`] in
//! [`crate::integrate::rk4_step`] / [`crate::integrate::euler_step`]) is the reference. The lane
//! models evaluate the same expressions in the same order of operations as the scalar models'
//! [`crate::models::Arithmetic::Fast`] arithmetic, with [`crate::lanes`]' sine, cosine and
//! arctangent (the scalar `st` uses the same `sin_cos` kernel, so above its low-speed band the
//! two engines agree bit for bit; the scalar `std` and `mb` use the same kernels throughout, and
//! their lane forms hand the low-speed lanes to the scalar model, so they agree bit for bit
//! everywhere; elsewhere the platform's `libm` and the lane kernels differ by at most 2 ulp per
//! call, and the tests bound the difference of whole steps by 10⁻¹² · max(‖x‖∞, 1), the state's
//! largest component setting its scale). Models in [`crate::models::Arithmetic::Parity`] stay
//! on the scalar engine, as do the models without a lane form (`pm`, `stn`, `rigid6`), `mb`
//! and `std` with tires other than CommonRoad's PAC2002, `std` in CommonRoad's low-speed
//! formulation, and DOPRI5.
//!
//! # Dispatch
//!
//! The group loop ([`step_rows`]) is compiled three times by the `multiversion` crate: for
//! x86-64-v4 (AVX-512, with Ice Lake's extensions, as `multiversion` requires for AVX-512), for
//! x86-64-v3 (AVX2 and FMA) and for the baseline x86-64 (SSE2); [`Level::detect`] finds the best
//! level the CPU has, and the environment variable `VDYN_SIMD` forces one ([`Engine::from_env`]):
//! `avx512`, `avx2`, `baseline`, `off` (the scalar engine) or `auto`. No fused multiply-add is
//! used anywhere (Rust never contracts `a * b + c`), so every level gives the same bits.
//!
//! # What is compiled how
//!
//! Three choices keep the optimised build about as fast as the crate's without the engine (a
//! minute on two cores; inlining everything had made it over 13 CPU minutes) and the vector code
//! free of gathers:
//!
//! - Each level has one out-of-line copy of a model's right-hand side, compiled with that
//!   level's instructions, which every stage of RK4 and Euler calls; the integrator arithmetic
//!   and the model's own helpers inline into it or into the group loop.
//! - The rare branches (`st`'s low-speed band and CommonRoad's kinematic switch, the platform's
//!   sine beyond the reduction's range) are ordinary functions compiled once for the baseline:
//!   a group reaches them only when one of its vehicles is there, and they give the same bits.
//! - Loops over a group's state run lanes outer, components inner (`components`): with the
//!   components outer, LLVM vectorised the seven-component loop itself at AVX-512, with a
//!   gather and a scatter for every lane, and that clone ran slower than the SSE2 one.
//!
//! In a debug build the model functions stay calls (their many `[f64; W]` temporaries, all
//! inlined into one frame at opt-level 0, would take megabytes of stack).
//!
//! # Adding a model
//!
//! Implement [`LaneModel`] for a marker type (the parameters in lanes, the right-hand side over
//! [`V`], the domain as a mask) and override [`crate::batch::StateDomain::step_lanes`] for the
//! scalar model with a call of [`step_rows`]; `Batch` then uses it.

mod drift;
mod ks;
mod mb;
mod record;
mod st;
mod vector;

pub use drift::{StdLanes, StdParams};
pub use ks::{KsLanes, KstLanes};
pub use mb::{MbLanes, MbParams};
pub use record::{Channels, GroupInputs, GroupJob, GroupRun, GroupTally, LaneRecord, LaneSignals};
pub use st::StLanes;
pub use vector::{Mask, V, finite, select};
use vector::{flat, part};

use crate::batch::StateDomain;
use crate::integrate::FixedStep;

/// Vehicles per group: eight `f64`, one AVX-512 register.
pub const W: usize = crate::lanes::W;

/// A model in lane form: parameters, right-hand side and domain over groups of [`W`] vehicles,
/// with `NX` states and `NU` inputs.
pub trait LaneModel<const NX: usize, const NU: usize> {
    /// The scalar model whose vehicles this steps.
    type Scalar: StateDomain<State = [f64; NX], Input = [f64; NU]>;
    /// The parameters of a group, one lane per vehicle.
    type Params: Copy;

    /// Whether `model` can be stepped lane-wise in a group with `first` (the same options that
    /// select code paths: arithmetic, low-speed treatment). False sends the whole call to the
    /// scalar engine.
    fn compatible(first: &Self::Scalar, model: &Self::Scalar) -> bool;

    /// The parameters of a group of `W` vehicles.
    fn params(models: [&Self::Scalar; W]) -> Self::Params;

    /// The right-hand side ẋ = f(x, u) of every lane.
    fn derivative(p: &Self::Params, x: &[V; NX], u: &[V; NU]) -> [V; NX];

    /// Which lanes are in the model's domain (as [`StateDomain::in_domain`]).
    fn in_domain(p: &Self::Params, x: &[V; NX]) -> Mask;
}

/// The lanes of `slow` of a right-hand side `f` from each lane's scalar model, one vehicle at a
/// time: the rare branches of `std` and `mb` (their low-speed bands), which those lane forms
/// hand to the scalar models. Compiled once, out of line, as the engine's other rare branches.
#[inline(never)]
fn scalar_lanes<M, const NX: usize, const NU: usize>(
    models: &[M; W],
    slow: Mask,
    x: &[V; NX],
    u: &[V; NU],
    f: &mut [V; NX],
) where
    M: crate::models::VehicleModel<State = [f64; NX], Input = [f64; NU]>,
{
    for (k, model) in models.iter().enumerate() {
        if slow.lane(k) {
            let xk = std::array::from_fn(|j| x[j].0[k]);
            let uk = std::array::from_fn(|j| u[j].0[k]);
            for (out, value) in f.iter_mut().zip(model.derivative(&xk, &uk)) {
                out.0[k] = value;
            }
        }
    }
}

/// A dispatch level: the instruction set the group loop is compiled for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Level {
    /// x86-64-v4: AVX-512 (F, BW, CD, DQ, VL and Ice Lake's extensions), eight lanes a register.
    Avx512,
    /// x86-64-v3: AVX2 and FMA, four lanes a register.
    Avx2,
    /// The baseline of the target (SSE2 on x86-64), two lanes a register.
    Baseline,
}

impl Level {
    /// Every level, best first.
    pub const ALL: [Level; 3] = [Level::Avx512, Level::Avx2, Level::Baseline];

    /// The name, as `VDYN_SIMD` takes it.
    pub fn name(self) -> &'static str {
        match self {
            Level::Avx512 => "avx512",
            Level::Avx2 => "avx2",
            Level::Baseline => "baseline",
        }
    }

    /// Whether this CPU can run the level (the features `multiversion` checks for it).
    pub fn available(self) -> bool {
        #[cfg(target_arch = "x86_64")]
        {
            use std::arch::is_x86_feature_detected as has;
            let v3 = has!("avx") && has!("avx2") && has!("bmi1") && has!("bmi2") && has!("fma");
            let v3 = v3 && has!("lzcnt") && has!("movbe") && has!("popcnt");
            match self {
                Level::Baseline => true,
                Level::Avx2 => v3,
                Level::Avx512 => {
                    v3 && has!("avx512f")
                        && has!("avx512bw")
                        && has!("avx512cd")
                        && has!("avx512dq")
                        && has!("avx512vl")
                        && has!("avx512bitalg")
                        && has!("avx512ifma")
                        && has!("avx512vbmi")
                        && has!("avx512vbmi2")
                        && has!("avx512vnni")
                        && has!("avx512vpopcntdq")
                        && has!("gfni")
                        && has!("vaes")
                        && has!("vpclmulqdq")
                }
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            self == Level::Baseline
        }
    }

    /// The best level this CPU has.
    pub fn detect() -> Level {
        Level::ALL.into_iter().find(|l| l.available()).unwrap_or(Level::Baseline)
    }
}

impl std::fmt::Display for Level {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Which engine steps the vehicles that the lane engine can run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Engine {
    /// The scalar engine, one vehicle at a time (the reference).
    Scalar,
    /// The lane engine at a dispatch level.
    Lanes(Level),
}

/// A `VDYN_SIMD` value that is not a level, or a level the CPU lacks.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum EngineError {
    /// Not one of the names.
    #[error("VDYN_SIMD=`{value}`: expected auto, avx512, avx2, baseline or off")]
    Unknown {
        /// The value given.
        value: String,
    },
    /// A level this CPU cannot run.
    #[error("VDYN_SIMD={level}: this CPU lacks the instructions of that level (it has {best})")]
    Unavailable {
        /// The level asked for.
        level: Level,
        /// The best level the CPU has.
        best: Level,
    },
}

impl Engine {
    /// The lane engine at the best level of this CPU.
    pub fn detect() -> Engine {
        Engine::Lanes(Level::detect())
    }

    /// The engine a `VDYN_SIMD` value names: `auto` (or empty) the best level, `avx512`, `avx2`
    /// or `baseline` that level, `off` the scalar engine.
    ///
    /// # Errors
    ///
    /// [`EngineError`] for another value or a level the CPU lacks.
    ///
    /// ```
    /// use vdyn::lane_engine::{Engine, Level};
    /// assert_eq!(Engine::parse("baseline"), Ok(Engine::Lanes(Level::Baseline)));
    /// assert_eq!(Engine::parse("off"), Ok(Engine::Scalar));
    /// assert!(Engine::parse("sse9").unwrap_err().to_string().contains("expected auto"));
    /// ```
    pub fn parse(value: &str) -> Result<Engine, EngineError> {
        let level = match value.trim() {
            "" | "auto" => return Ok(Engine::detect()),
            "off" => return Ok(Engine::Scalar),
            "avx512" => Level::Avx512,
            "avx2" => Level::Avx2,
            "baseline" => Level::Baseline,
            other => return Err(EngineError::Unknown { value: other.to_string() }),
        };
        if level.available() {
            Ok(Engine::Lanes(level))
        } else {
            Err(EngineError::Unavailable { level, best: Level::detect() })
        }
    }

    /// The engine `VDYN_SIMD` names ([`Engine::parse`]); unset, the best level of this CPU.
    ///
    /// # Errors
    ///
    /// As [`Engine::parse`].
    pub fn from_env() -> Result<Engine, EngineError> {
        match std::env::var("VDYN_SIMD") {
            Ok(value) => Engine::parse(&value),
            Err(_) => Ok(Engine::detect()),
        }
    }

    /// The name: a level's, or `off` for the scalar engine.
    pub fn name(self) -> &'static str {
        match self {
            Engine::Scalar => "off",
            Engine::Lanes(level) => level.name(),
        }
    }
}

/// y + c k, lane by lane and component by component (the scalar integrator's `axpy`).
#[inline(always)]
fn add_scaled<const NX: usize>(y: &[V; NX], c: f64, k: &[V; NX]) -> [V; NX] {
    components(|j, lane| y[j].0[lane] + c * k[j].0[lane])
}

/// The group state whose component j in lane `lane` is `f(j, lane)`.
///
/// The loop over the lanes is the outer one on purpose: the inner loop over the NX components
/// is unrolled, and the lane loop vectorises over contiguous memory. With the components
/// outer, LLVM vectorised the component loop itself at AVX-512 (seven of eight lanes masked),
/// with a gather and a scatter for every lane, and the AVX-512 clone ran slower than SSE2.
#[inline(always)]
fn components<const NX: usize>(f: impl Fn(usize, usize) -> f64) -> [V; NX] {
    let mut out = [V::splat(0.0); NX];
    for lane in 0..W {
        for (j, o) in out.iter_mut().enumerate() {
            o.0[lane] = f(j, lane);
        }
    }
    out
}

/// One classic RK4 step of a group, with the operations of [`crate::integrate::rk4_step`] in
/// its order: k₁ = f(y), k₂ = f(y + (h/2) k₁), k₃ = f(y + (h/2) k₂), k₄ = f(y + h k₃),
/// y₁ = y + (h/6)(k₁ + 2k₂ + 2k₃ + k₄).
#[cfg_attr(not(debug_assertions), inline(always))]
pub fn rk4_group<P, const NX: usize, const NU: usize>(
    f: impl Fn(&P, &[V; NX], &[V; NU]) -> [V; NX],
    p: &P,
    y: &[V; NX],
    u: &[V; NU],
    h: f64,
) -> [V; NX] {
    let half = 0.5 * h;
    let k1 = f(p, y, u);
    let k2 = f(p, &add_scaled(y, half, &k1), u);
    let k3 = f(p, &add_scaled(y, half, &k2), u);
    let k4 = f(p, &add_scaled(y, h, &k3), u);
    let sixth = h / 6.0;
    components(|j, l| y[j].0[l] + sixth * (k1[j].0[l] + 2.0 * k2[j].0[l] + 2.0 * k3[j].0[l] + k4[j].0[l]))
}

/// One explicit Euler step of a group: y₁ = y + h f(y), as [`crate::integrate::euler_step`].
#[cfg_attr(not(debug_assertions), inline(always))]
pub fn euler_group<P, const NX: usize, const NU: usize>(
    f: impl Fn(&P, &[V; NX], &[V; NU]) -> [V; NX],
    p: &P,
    y: &[V; NX],
    u: &[V; NU],
    h: f64,
) -> [V; NX] {
    add_scaled(y, h, &f(p, y, u))
}

/// `substeps` steps of `h` [s] of the lanes in `active`; a lane whose next state is outside the
/// domain keeps its state and leaves `active` (as a done vehicle of a batch).
#[cfg_attr(not(debug_assertions), inline(always))]
#[allow(clippy::too_many_arguments, reason = "the batch's step settings, one argument each")]
pub fn advance_group<L: LaneModel<NX, NU>, const NX: usize, const NU: usize>(
    p: &L::Params,
    x: &mut [V; NX],
    u: &[V; NU],
    active: &mut Mask,
    h: f64,
    substeps: usize,
    method: FixedStep,
    f: impl Fn(&L::Params, &[V; NX], &[V; NU]) -> [V; NX] + Copy,
) {
    for _ in 0..substeps {
        if !active.any() {
            return;
        }
        let next = match method {
            FixedStep::Rk4 => rk4_group(f, p, x, u, h),
            FixedStep::Euler => euler_group(f, p, x, u, h),
        };
        let ok = *active & L::in_domain(p, &next);
        let kept = *x;
        *x = components(|j, l| {
            let m = ok.0[l];
            f64::from_bits((next[j].0[l].to_bits() & m) | (kept[j].0[l].to_bits() & !m))
        });
        *active = ok;
    }
}

/// The rows of a batch handed to the lane engine: their models (one shared, or one per row),
/// states, done flags and inputs, and how to step them.
#[derive(Debug)]
pub struct LaneRows<'a, M: StateDomain> {
    /// One model shared by every row, or one per row of the whole batch.
    pub models: &'a [M],
    /// The index in the batch of the first row here (to find its model when per row).
    pub first: usize,
    /// The rows' states.
    pub states: &'a mut [M::State],
    /// The rows' done flags: a done row is not stepped; a row that leaves the domain is set done.
    pub done: &'a mut [bool],
    /// The rows' inputs, row-major (`states.len() × nu`).
    pub u: &'a [f64],
    /// The step [s].
    pub h: f64,
    /// Steps per call.
    pub substeps: usize,
    /// The method.
    pub method: FixedStep,
    /// The dispatch level.
    pub level: Level,
}

/// Whether every model of `models` can run lane-wise beside the first.
pub fn supported<L: LaneModel<NX, NU>, const NX: usize, const NU: usize>(models: &[L::Scalar]) -> bool {
    match models.first() {
        Some(first) => models.iter().all(|m| L::compatible(first, m)),
        None => false,
    }
}

/// Steps the rows lane-wise at `rows.level` (see the module docs); false, with nothing stepped,
/// when a model is not [`LaneModel::compatible`] with the first or the shapes do not fit.
pub fn step_rows<L: LaneModel<NX, NU>, const NX: usize, const NU: usize>(
    rows: LaneRows<'_, L::Scalar>,
) -> bool {
    let n = rows.states.len();
    let per_row = rows.models.len() != 1;
    if rows.done.len() != n
        || rows.u.len() != n * NU
        || (per_row && rows.models.len() < rows.first + n)
        || !supported::<L, NX, NU>(rows.models)
    {
        return false;
    }
    let LaneRows { models, first, states, done, u, h, substeps, method, level } = rows;
    let job = Job { models, first, states, done, u, h, substeps, method };
    match level {
        Level::Avx512 => groups_v4::<L, NX, NU>(job),
        Level::Avx2 => groups_v3::<L, NX, NU>(job),
        Level::Baseline => groups_baseline::<L, NX, NU>(job),
    }
    true
}

/// Runs a group of [`W`] vehicles under its inputs ([`GroupInputs`]) at `level`, recording the
/// summary's channels lane by lane (see [`LaneRecord`] and the `record` module's docs).
pub fn run_group<L: LaneRecord<NX, NU>, const NX: usize, const NU: usize>(
    job: GroupJob<'_, L::Params, NX, NU>,
    level: Level,
) -> GroupRun<NX> {
    match level {
        Level::Avx512 => runs_v4::<L, NX, NU>(job),
        Level::Avx2 => runs_v3::<L, NX, NU>(job),
        Level::Baseline => runs_baseline::<L, NX, NU>(job),
    }
}

level_clone! {
    /// [`run_group`] at the v4 level (AVX-512), or the baseline copy where the CPU lacks it.
    fn runs_v4<LaneRecord>(job: GroupJob<'_, L::Params, NX, NU>) -> GroupRun<NX>;
    "x86_64+avx+avx2+avx512bw+avx512cd+avx512dq+avx512f+avx512vl+bmi1+bmi2+fma+lzcnt+movbe+popcnt",
    "x86_64+avx512f", record::run, runs_baseline
}

level_clone! {
    /// [`run_group`] at the v3 level (AVX2), or the baseline copy where the CPU lacks it.
    fn runs_v3<LaneRecord>(job: GroupJob<'_, L::Params, NX, NU>) -> GroupRun<NX>;
    "x86_64+avx+avx2+bmi1+bmi2+fma+lzcnt+movbe+popcnt", "x86_64+avx2", record::run, runs_baseline
}

/// [`run_group`] at the target's baseline.
#[inline(never)]
fn runs_baseline<L: LaneRecord<NX, NU>, const NX: usize, const NU: usize>(
    job: GroupJob<'_, L::Params, NX, NU>,
) -> GroupRun<NX> {
    record::run::<L, NX, NU>(job, baseline_derivative::<L, NX, NU>)
}

/// The model's right-hand side at the baseline, out of line.
#[inline(never)]
fn baseline_derivative<L: LaneModel<NX, NU>, const NX: usize, const NU: usize>(
    p: &L::Params,
    x: &[V; NX],
    u: &[V; NU],
) -> [V; NX] {
    L::derivative(p, x, u)
}

/// The arguments of the group loop, checked by [`step_rows`].
struct Job<'a, M: StateDomain> {
    models: &'a [M],
    first: usize,
    states: &'a mut [M::State],
    done: &'a mut [bool],
    u: &'a [f64],
    h: f64,
    substeps: usize,
    method: FixedStep,
}

level_clone! {
    /// The group loop at the v4 level (AVX-512), or the baseline copy where the CPU lacks it.
    ///
    /// The model's right-hand side is one out-of-line copy per level (`level_derivative!`: a
    /// nested function that inherits the clone's target features), called by every stage of
    /// either method; inlined into each of RK4's four stages and Euler's one, it multiplied the
    /// optimiser's work.
    fn groups_v4<LaneModel>(job: Job<'_, L::Scalar>) -> ();
    "x86_64+avx+avx2+avx512bw+avx512cd+avx512dq+avx512f+avx512vl+bmi1+bmi2+fma+lzcnt+movbe+popcnt",
    "x86_64+avx512f", groups, groups_baseline
}

level_clone! {
    /// The group loop at the v3 level (AVX2), or the baseline copy where the CPU lacks it.
    fn groups_v3<LaneModel>(job: Job<'_, L::Scalar>) -> ();
    "x86_64+avx+avx2+bmi1+bmi2+fma+lzcnt+movbe+popcnt", "x86_64+avx2", groups, groups_baseline
}

/// Declares `$name`, a loop over groups compiled by `multiversion` for one target (`$targets`,
/// with the feature `$feature` that the clone tests for): `$run` with the model's right-hand
/// side as one out-of-line function of that level's instructions (`level_derivative!`), or
/// `$fallback` (the baseline copy) where the CPU lacks the level. The dispatchers of the group
/// loop and of the recorded runs are these, one per level.
macro_rules! level_clone {
    (
        $(#[$doc:meta])*
        fn $name:ident<$bound:ident>($job:ident: $job_ty:ty) -> $ret:ty;
        $targets:tt, $feature:tt, $($run:ident)::+, $fallback:ident
    ) => {
        $(#[$doc])*
        #[multiversion::multiversion(targets($targets), dispatcher = "direct")]
        fn $name<L: $bound<NX, NU>, const NX: usize, const NU: usize>($job: $job_ty) -> $ret {
            multiversion::target::match_target! {
                $feature => {
                    level_derivative!(derivative);
                    $($run)::+::<L, NX, NU>($job, |p, x, u| derivative::<L, NX, NU>(p, x, u))
                }
                _ => $fallback::<L, NX, NU>($job),
            }
        }
    };
}
use level_clone;

/// Declares `$name`, the model's right-hand side as one function compiled with the target
/// features of the multiversioned function it sits in, and kept out of line.
macro_rules! level_derivative {
    ($name:ident) => {
        #[multiversion::inherit_target]
        #[inline(never)]
        fn $name<L: LaneModel<NX, NU>, const NX: usize, const NU: usize>(
            p: &L::Params,
            x: &[V; NX],
            u: &[V; NU],
        ) -> [V; NX] {
            L::derivative(p, x, u)
        }
    };
}
use level_derivative;

/// The group loop at the target's baseline: one copy, shared by both dispatchers' fallbacks and
/// [`Level::Baseline`].
#[inline(never)]
fn groups_baseline<L: LaneModel<NX, NU>, const NX: usize, const NU: usize>(job: Job<'_, L::Scalar>) {
    groups::<L, NX, NU>(job, baseline_derivative::<L, NX, NU>)
}

/// The group loop: gathers each group of [`W`] rows into lanes (padding a short last group with
/// its first row), steps it with the right-hand side `f`, and writes back the rows that were
/// stepped.
#[cfg_attr(not(debug_assertions), inline(always))]
fn groups<L: LaneModel<NX, NU>, const NX: usize, const NU: usize>(
    job: Job<'_, L::Scalar>,
    f: impl Fn(&L::Params, &[V; NX], &[V; NU]) -> [V; NX] + Copy,
) {
    let Job { models, first, states, done, u, h, substeps, method } = job;
    let shared = (models.len() == 1).then(|| models.first()).flatten();
    let shared_params = shared.map(|m| L::params([m; W]));
    for (g, ((states, done), u)) in
        states.chunks_mut(W).zip(done.chunks_mut(W)).zip(u.chunks(W * NU)).enumerate()
    {
        let len = states.len();
        // By reference: a model's parameters in lanes may be kilobytes (`mb`'s carry its tires).
        let own;
        let params = match &shared_params {
            Some(p) => p,
            None => {
                let start = first + g * W;
                let Some(base) = models.get(start) else { return };
                own = L::params(std::array::from_fn(|k| models.get(start + k.min(len - 1)).unwrap_or(base)));
                &own
            }
        };
        let (mut x, mut uu) = ([V::splat(0.0); NX], [V::splat(0.0); NU]);
        let mut active = Mask::none();
        for k in 0..W {
            let r = k.min(len - 1);
            let (Some(s), Some(ur)) = (states.get(r), u.get(r * NU..(r + 1) * NU)) else { return };
            for j in 0..NX {
                x[j].0[k] = s[j];
            }
            for j in 0..NU {
                uu[j].0[k] = ur[j];
            }
            active.set(k, k < len && !done.get(r).copied().unwrap_or(true));
        }
        let was_active = active;
        advance_group::<L, NX, NU>(params, &mut x, &uu, &mut active, h, substeps, method, f);
        for (k, (s, d)) in states.iter_mut().zip(done.iter_mut()).enumerate() {
            if was_active.lane(k) {
                for j in 0..NX {
                    s[j] = x[j].0[k];
                }
                *d = !active.lane(k);
            }
        }
    }
}

#[cfg(test)]
mod tests;
