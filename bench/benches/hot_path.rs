//! Benchmarks of the hot path: each model's right-hand side and RK4 step, RK4 runs of 10 s at
//! 1 ms, a bare hand-written loop of the single-track equations as the no-abstraction baseline,
//! and a sweep of 64 runs on one thread (`bench/sweep-scaling.sh` measures the thread scaling).
//!
//! The 10 s runs are timed twice: in wall time (`rk4_10s_at_1ms`) and in the benchmark thread's
//! CPU time (`rk4_10s_at_1ms_cpu`), which the other work of a shared machine does not inflate.
//!
//! `sweep_overhead_cpu` times 200 runs of 2 s through the sweep (`vdyn::sweep::run` on a
//! one-thread pool, as `vdyn sweep --threads 1`) against the same runs through `simulate`, in the
//! CPU time of all the process's threads: their difference over 200 is the sweep's cost per run.
//!
//! `batch_st_4096_cpu` steps a batch of 4096 `st` vehicles on the scalar engine and on the lane
//! engine at each dispatch level, in CPU time.
//!
//! Run: `cargo bench -p vdyn-bench --bench hot_path` (or `-- rk4_10s_at_1ms_cpu` for one group).
//! Report ratios against the baseline measured in the same run (the machine is shared):
//! `docs/performance.md` records them.

#![allow(clippy::expect_used, reason = "a benchmark on the built-in presets fails loudly if they break")]

use criterion::measurement::{Measurement, ValueFormatter};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use vdyn::Vehicle;
use vdyn::integrate::{FixedStep, RightHandSide, integrate_fixed, rk4_step};
use vdyn::models::VehicleModel;
use vdyn::models::{
    ks::KinematicSingleTrack, kst::KinematicSingleTrackTrailer, mb::MultiBody, pm::PointMass,
};
use vdyn::models::{rigid6::RigidBody6, st::SingleTrack, std_drift::SingleTrackDrift};
use vdyn::sim::job::Prepared;
use vdyn::sim::job::run_kind;
use vdyn::sim::run::{
    Control, Method, Rows, RunSpec, SolverSettings, StopEvents, simulate, simulate_keeping,
};
use vdyn::sim::scenario::Initial;
use vdyn::sweep::{Sampling, Sweep, SweepOptions, SweepPlan, Target, Variation, VarySpec};

const G: f64 = 9.81;
const STEP: f64 = 0.001;
const DURATION: f64 = 10.0;
/// Steering rate [rad/s] and acceleration [m/s²]: a gentle ramp into a turn.
const INPUT: [f64; 2] = [0.05, 0.5];
const CORE: [f64; 7] = [0.0, 0.0, 0.0, 15.0, 0.0, 0.0, 0.0];

fn bmw() -> Vehicle {
    Vehicle::preset("bmw-320i").expect("preset")
}

/// The single-track right-hand side written out by hand, parameters as plain numbers, CommonRoad's
/// input constraints inlined (valid above the 0.1 m/s switch to the kinematic model, which this
/// run never reaches): the baseline with no trait, no generic integrator and no bounds checks.
#[derive(Clone, Copy)]
struct BareSt {
    mu: f64,
    csf: f64,
    csr: f64,
    lf: f64,
    lr: f64,
    h: f64,
    m: f64,
    iz: f64,
    steer_min: f64,
    steer_max: f64,
    rate_min: f64,
    rate_max: f64,
    a_max: f64,
    v_min: f64,
    v_max: f64,
    v_switch: f64,
}

impl BareSt {
    fn of(v: &Vehicle) -> BareSt {
        let t = v.tire.as_ref().expect("tire");
        let mb = v.multibody.as_ref().expect("multibody");
        BareSt {
            mu: t.p_dy1,
            csf: -t.p_ky1 / t.p_dy1,
            csr: -t.p_ky1 / t.p_dy1,
            lf: v.cg_to_front_axle,
            lr: v.cg_to_rear_axle,
            h: mb.sprung_cg_height,
            m: v.mass.expect("mass"),
            iz: v.yaw_inertia.expect("yaw inertia"),
            steer_min: v.steering.min_angle,
            steer_max: v.steering.max_angle,
            rate_min: v.steering.min_rate,
            rate_max: v.steering.max_rate,
            a_max: v.longitudinal.max_accel,
            v_min: v.longitudinal.min_speed,
            v_max: v.longitudinal.max_speed,
            v_switch: v.longitudinal.switch_speed,
        }
    }

    /// CommonRoad's constraint cases for the steering rate and the acceleration, in CommonRoad's
    /// order (power limit from a known 1/v).
    #[inline(always)]
    fn inputs(&self, x: &[f64; 7], u: &[f64; 2], inv_v: f64) -> (f64, f64) {
        let rate = if (x[2] <= self.steer_min && u[0] <= 0.0) || (x[2] >= self.steer_max && u[0] >= 0.0) {
            0.0
        } else if u[0] <= self.rate_min {
            self.rate_min
        } else if u[0] >= self.rate_max {
            self.rate_max
        } else {
            u[0]
        };
        let pos = if x[3] > self.v_switch { self.a_max * self.v_switch * inv_v } else { self.a_max };
        let acc = if (x[3] <= self.v_min && u[1] <= 0.0) || (x[3] >= self.v_max && u[1] >= 0.0) {
            0.0
        } else if u[1] <= -self.a_max {
            -self.a_max
        } else if u[1] >= pos {
            pos
        } else {
            u[1]
        };
        (rate, acc)
    }

    /// CommonRoad's published expressions with the platform's `sin` and `cos`.
    #[inline(always)]
    fn f_published(&self, x: &[f64; 7], u: &[f64; 2]) -> [f64; 7] {
        let (rate, acc) = self.inputs(x, u, 1.0 / x[3]);
        let (mu, m, i, lf, lr, h, csf, csr) =
            (self.mu, self.m, self.iz, self.lf, self.lr, self.h, self.csf, self.csr);
        let front = G * lr - acc * h;
        let rear = G * lf + acc * h;
        let l = lf + lr;
        let dd_psi = -mu * m / (x[3] * i * l) * (lf * lf * csf * front + lr * lr * csr * rear) * x[5]
            + mu * m / (i * l) * (lr * csr * rear - lf * csf * front) * x[6]
            + mu * m / (i * l) * lf * csf * front * x[2];
        let d_beta = (mu / (x[3] * x[3] * l) * (csr * rear * lr - csf * front * lf) - 1.0) * x[5]
            - mu / (x[3] * l) * (csr * rear + csf * front) * x[6]
            + mu / (x[3] * l) * (csf * front) * x[2];
        [x[3] * (x[6] + x[4]).cos(), x[3] * (x[6] + x[4]).sin(), rate, acc, x[5], dd_psi, d_beta]
    }

    /// The same equations as vdyn's `st` evaluates them (one 1/v, parameter groups, the
    /// `vdyn::math` sine and cosine), written out by hand.
    #[inline(always)]
    fn f_regrouped(&self, x: &[f64; 7], u: &[f64; 2]) -> [f64; 7] {
        let inv_v = 1.0 / x[3];
        let (rate, acc) = self.inputs(x, u, inv_v);
        let (lf, lr) = (self.lf, self.lr);
        let yaw_gain = self.mu * self.m / (self.iz * (lf + lr));
        let slip_gain = self.mu / (lf + lr);
        let front = self.csf * (G * lr - acc * self.h);
        let rear = self.csr * (G * lf + acc * self.h);
        let balance = lr * rear - lf * front;
        let dd_psi = yaw_gain
            * (balance * x[6] + lf * front * x[2] - (lf * lf * front + lr * lr * rear) * x[5] * inv_v);
        let d_beta = (slip_gain * balance * inv_v * inv_v - 1.0) * x[5]
            - slip_gain * ((rear + front) * x[6] - front * x[2]) * inv_v;
        let (sin, cos) = vdyn::math::sin_cos(x[4] + x[6]);
        [x[3] * cos, x[3] * sin, rate, acc, x[5], dd_psi, d_beta]
    }
}

/// RK4 written out around one of the hand-written right-hand sides (`REGROUPED` picks which; both
/// are `#[inline(always)]` methods of the plain struct, no trait, no closure).
fn bare_loop<const REGROUPED: bool>(p: &BareSt, x0: [f64; 7], u: [f64; 2], n: usize, h: f64) -> [f64; 7] {
    let f = |x: &[f64; 7]| if REGROUPED { p.f_regrouped(x, &u) } else { p.f_published(x, &u) };
    let mut x = x0;
    for _ in 0..n {
        let k1 = f(&x);
        let mut y = x;
        for j in 0..7 {
            y[j] = x[j] + 0.5 * h * k1[j];
        }
        let k2 = f(&y);
        for j in 0..7 {
            y[j] = x[j] + 0.5 * h * k2[j];
        }
        let k3 = f(&y);
        for j in 0..7 {
            y[j] = x[j] + h * k3[j];
        }
        let k4 = f(&y);
        for j in 0..7 {
            x[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
    }
    x
}

/// The bare loop's hand-written RK4 around a model's own right-hand side: separates the cost of
/// the generic integrator from the cost of the model (and, for `mb`, whose equations are not
/// written out by hand here, is the bare loop the engine is measured against).
fn hand_rk4<const N: usize, M: VehicleModel<State = [f64; N], Input = [f64; 2]>>(
    m: &M,
    x0: [f64; N],
    u: [f64; 2],
    n: usize,
    h: f64,
) -> [f64; N] {
    let mut x = x0;
    for _ in 0..n {
        let k1 = m.derivative(&x, &u);
        let mut y = x;
        for j in 0..N {
            y[j] = x[j] + 0.5 * h * k1[j];
        }
        let k2 = m.derivative(&y, &u);
        for j in 0..N {
            y[j] = x[j] + 0.5 * h * k2[j];
        }
        let k3 = m.derivative(&y, &u);
        for j in 0..N {
            y[j] = x[j] + h * k3[j];
        }
        let k4 = m.derivative(&y, &u);
        for j in 0..N {
            x[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
    }
    x
}

/// A model under constant inputs, inlined into every stage.
struct Held<'a, M: VehicleModel>(&'a M, M::Input);

impl<M: VehicleModel> RightHandSide<M::State> for Held<'_, M> {
    #[inline(always)]
    fn eval(&mut self, _t: f64, x: &M::State) -> M::State {
        self.0.derivative(x, &self.1)
    }
}

fn run_model<M: VehicleModel>(model: &M, x0: M::State, u: M::Input) -> M::State {
    integrate_fixed(&mut Held(model, u), 0.0, x0, DURATION, STEP, FixedStep::Rk4)
}

fn input_of<M: VehicleModel>(values: &[f64]) -> M::Input {
    let mut u = <M::Input as vdyn::models::StateVector>::zeros();
    for (slot, v) in u.as_mut().iter_mut().zip(values) {
        *slot = *v;
    }
    u
}

/// The model's right-hand side and one RK4 step (four evaluations and the update) at 1 ms.
fn derivative_bench<M: VehicleModel>(c: &mut Criterion, name: &str, model: &M, u: &[f64]) {
    let x = model.init(&CORE).expect("init from the core state");
    let u = input_of::<M>(u);
    c.bench_function(&format!("derivative/{name}"), |b| {
        b.iter(|| model.derivative(black_box(&x), black_box(&u)))
    });
    c.bench_function(&format!("rk4_step/{name}"), |b| {
        b.iter(|| rk4_step(&mut Held(model, black_box(u)), 0.0, black_box(&x), STEP))
    });
}

/// vdyn's `sin_cos` against the platform's: a chain of 1,000 dependent calls (latency)
/// and 1,000 independent ones (throughput).
fn elementary(c: &mut Criterion) {
    let xs: Vec<f64> = (0..1000).map(|i| -3.0 + 6.0 * i as f64 / 1000.0).collect();
    let mut group = c.benchmark_group("elementary_1000_calls");
    group.bench_function("sin_cos_vdyn_independent", |b| {
        b.iter(|| {
            black_box(&xs)
                .iter()
                .map(|&x| {
                    let (s, c) = vdyn::math::sin_cos(x);
                    s + c
                })
                .sum::<f64>()
        })
    });
    group.bench_function("sin_cos_libm_independent", |b| {
        b.iter(|| {
            black_box(&xs)
                .iter()
                .map(|&x| {
                    let (s, c) = x.sin_cos();
                    s + c
                })
                .sum::<f64>()
        })
    });
    group.bench_function("sin_cos_vdyn_chain", |b| {
        b.iter(|| (0..1000).fold(black_box(0.3_f64), |x, _| vdyn::math::sin_cos(x).0 + 0.5))
    });
    group.bench_function("sin_cos_libm_chain", |b| {
        b.iter(|| (0..1000).fold(black_box(0.3_f64), |x, _| x.sin_cos().0 + 0.5))
    });
    group.finish();
}

fn derivatives(c: &mut Criterion) {
    let v = bmw();
    let truck = Vehicle::preset("semi-trailer-truck").expect("preset");
    derivative_bench(c, "pm", &PointMass::new(&v).expect("pm"), &[0.5, 0.1]);
    derivative_bench(c, "ks", &KinematicSingleTrack::new(&v).expect("ks"), &INPUT);
    derivative_bench(c, "kst", &KinematicSingleTrackTrailer::new(&truck).expect("kst"), &INPUT);
    derivative_bench(c, "st", &SingleTrack::new(&v).expect("st"), &INPUT);
    derivative_bench(c, "std", &SingleTrackDrift::new(&v).expect("std"), &INPUT);
    derivative_bench(c, "mb", &MultiBody::new(&v).expect("mb"), &INPUT);
    let parity = vdyn::models::Arithmetic::Parity;
    derivative_bench(c, "mb_parity", &MultiBody::new(&v).expect("mb").with_arithmetic(parity), &INPUT);
    derivative_bench(c, "st_parity", &SingleTrack::new(&v).expect("st").with_arithmetic(parity), &INPUT);
    derivative_bench(c, "rigid6", &RigidBody6::new(&v).expect("rigid6"), &[100.0, 0.0, 0.0, 0.0, 0.0, 10.0]);
}

/// The CPU time of the benchmark's thread [ns], from the first field of
/// `/proc/thread-self/schedstat` (time on a CPU): on a machine shared with other work it leaves
/// out the time the thread waited for a core, which wall time counts.
struct ThreadCpuTime;

fn thread_cpu_ns() -> u64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next().and_then(|v| v.parse().ok()))
        .expect("/proc/thread-self/schedstat (Linux)")
}

impl Measurement for ThreadCpuTime {
    type Intermediate = u64;
    type Value = u64;
    fn start(&self) -> u64 {
        thread_cpu_ns()
    }
    fn end(&self, start: u64) -> u64 {
        thread_cpu_ns().saturating_sub(start)
    }
    fn add(&self, a: &u64, b: &u64) -> u64 {
        a + b
    }
    fn zero(&self) -> u64 {
        0
    }
    fn to_f64(&self, v: &u64) -> f64 {
        *v as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        &CpuNanos
    }
}

/// Formats CPU nanoseconds in ms.
struct CpuNanos;

impl ValueFormatter for CpuNanos {
    fn scale_values(&self, _typical: f64, values: &mut [f64]) -> &'static str {
        values.iter_mut().for_each(|v| *v /= 1e6);
        "ms (CPU)"
    }
    fn scale_throughputs(&self, _typical: f64, _throughput: &Throughput, values: &mut [f64]) -> &'static str {
        values.iter_mut().for_each(|v| *v /= 1e6);
        "ms (CPU)"
    }
    fn scale_for_machines(&self, _values: &mut [f64]) -> &'static str {
        "ns"
    }
}

/// The 10 s runs in wall time (`rk4_10s_at_1ms`) and in the thread's CPU time
/// (`rk4_10s_at_1ms_cpu`, for a shared machine).
fn runs(c: &mut Criterion) {
    runs_measured(c, "rk4_10s_at_1ms");
}

fn runs_cpu(c: &mut Criterion<ThreadCpuTime>) {
    runs_measured(c, "rk4_10s_at_1ms_cpu");
}

fn runs_measured<T: Measurement>(c: &mut Criterion<T>, name: &str) {
    let v = bmw();
    let n = (DURATION / STEP).round() as usize;
    let mut group = c.benchmark_group(name);
    group.sample_size(20);
    let bare = BareSt::of(&v);
    group.bench_function("st_bare_loop_baseline", |b| {
        b.iter(|| bare_loop::<true>(black_box(&bare), CORE, black_box(INPUT), n, STEP))
    });
    group.bench_function("st_bare_loop_published_expressions_libm", |b| {
        b.iter(|| bare_loop::<false>(black_box(&bare), CORE, black_box(INPUT), n, STEP))
    });
    let st = SingleTrack::new(&v).expect("st");
    let x0 = st.init(&CORE).expect("init");
    group.bench_function("st", |b| b.iter(|| run_model(black_box(&st), x0, black_box(INPUT))));
    let st_parity = st.with_arithmetic(vdyn::models::Arithmetic::Parity);
    group.bench_function("st_parity", |b| b.iter(|| run_model(black_box(&st_parity), x0, black_box(INPUT))));
    group.bench_function("st_model_in_hand_written_rk4", |b| {
        b.iter(|| hand_rk4(black_box(&st), x0, black_box(INPUT), n, STEP))
    });
    // The whole simulation engine (input handling, finiteness checks, recording every 100 steps).
    let spec = RunSpec {
        solver: SolverSettings {
            method: Method::Rk4,
            step: STEP,
            record_every: 100,
            ..SolverSettings::default()
        },
        duration: DURATION,
        stop: StopEvents::default(),
        control: Control::Raw(INPUT.to_vec()),
        footprint: None,
    };
    group.bench_function("st_simulate_engine", |b| {
        b.iter(|| simulate(black_box(&st), x0, &spec, G).expect("run").rows.len())
    });
    let mb = MultiBody::new(&v).expect("mb");
    let x0 = mb.init(&CORE).expect("init");
    group.bench_function("mb_model_in_hand_written_rk4", |b| {
        b.iter(|| hand_rk4(black_box(&mb), x0, black_box(INPUT), n, STEP))
    });
    group.bench_function("mb", |b| b.iter(|| run_model(black_box(&mb), x0, black_box(INPUT))));
    group.bench_function("mb_simulate_engine", |b| {
        b.iter(|| simulate(black_box(&mb), x0, &spec, G).expect("run").rows.len())
    });
    let mb_parity = mb.with_arithmetic(vdyn::models::Arithmetic::Parity);
    group.bench_function("mb_parity", |b| b.iter(|| run_model(black_box(&mb_parity), x0, black_box(INPUT))));
    // `std` with its default options (the tire works on non-zero slips through most of the run).
    let std = SingleTrackDrift::new(&v).expect("std");
    let x0 = std.init(&CORE).expect("init");
    group.bench_function("std", |b| b.iter(|| run_model(black_box(&std), x0, black_box(INPUT))));
    group.finish();
}

/// A grid sweep of 64 runs (8 initial speeds × 8 masses) of `st` for 10 s, RK4 at 1 ms, one row
/// every 100 steps, run after run on one thread as `vdyn sweep --threads 1` does.
fn sweep(c: &mut Criterion) {
    let v = bmw();
    let variation =
        |name: &str, target: Target, lo: f64, hi: f64| Variation { name: name.into(), target, lo, hi };
    let plan = SweepPlan::new(
        vec![
            variation("init.v", Target::Init("v".into()), 10.0, 30.0),
            variation("vehicle.mass", Target::Vehicle("mass".into()), 1000.0, 1400.0),
        ],
        Sampling::Grid,
        8,
        0,
    )
    .expect("plan");
    let spec = RunSpec {
        solver: SolverSettings {
            method: Method::Rk4,
            step: STEP,
            record_every: 100,
            ..SolverSettings::default()
        },
        duration: DURATION,
        stop: StopEvents::default(),
        control: Control::Raw(INPUT.to_vec()),
        footprint: None,
    };
    let mut group = c.benchmark_group("sweep");
    group.sample_size(10);
    group.bench_function("st_64_runs_of_10s_one_thread", |b| {
        b.iter(|| {
            (0..plan.len())
                .map(|i| {
                    let values = plan.values(i);
                    let vehicle = v.with_parameter("mass", values[1]).expect("mass");
                    let initial = Initial::Core([0.0, 0.0, 0.0, values[0], 0.0, 0.0, 0.0]);
                    let run =
                        run_kind(vdyn::models::ModelKind::St, &vehicle, &initial, &spec, G).expect("run");
                    run.rows.len()
                })
                .sum::<usize>()
        })
    });
    group.finish();
}

/// `Batch::step` of 4096 `st` vehicles (speeds 10–30 m/s, or 0–2 m/s through the low-speed band),
/// RK4 at 1 ms, 10 substeps a call, one thread, in CPU time: the scalar engine against the lane
/// engine at each dispatch level this CPU has, with one shared model and with a model per
/// vehicle (masses 1000–1600 kg). Each iteration resets the states, so that every one steps the
/// same vehicles.
fn batch_cpu(c: &mut Criterion<ThreadCpuTime>) {
    use vdyn::batch::{Batch, Stepping};
    use vdyn::lane_engine::{Engine, Level};
    let v = bmw();
    let st = SingleTrack::new(&v).expect("st");
    let n = 4096;
    let substeps = 10;
    let x0 = |lo: f64, hi: f64| -> Vec<f64> {
        (0..n)
            .flat_map(|i| {
                let s = i as f64 / (n - 1) as f64;
                [0.0, 0.0, 0.02 * (s - 0.5), lo + (hi - lo) * s, 0.0, 0.0, 0.0]
            })
            .collect()
    };
    let u: Vec<f64> = (0..n).flat_map(|i| [0.05 * ((i % 5) as f64 - 2.0), 0.5]).collect();
    let per_vehicle: Vec<SingleTrack> =
        (0..n).map(|i| SingleTrack { mass: 1000.0 + 600.0 * (i as f64 / n as f64), ..st }).collect();
    let mut engines = vec![("scalar", Engine::Scalar)];
    engines.extend(Level::ALL.into_iter().filter(|l| l.available()).map(|l| (l.name(), Engine::Lanes(l))));
    // In this optimised build (the vectorised clones), before timing: every level gives the
    // same bits, and agrees with the scalar engine within 1e-12.
    for (lo, hi) in [(10.0, 30.0), (0.0, 2.0)] {
        let x0 = x0(lo, hi);
        let states = |engine: Engine| {
            let mut b = Batch::per_vehicle(per_vehicle.clone()).expect("batch");
            b.set_engine(engine);
            b.reset(&x0, None).expect("reset");
            for _ in 0..20 {
                b.step(&u, 0.01, &Stepping { method: FixedStep::Rk4, substeps, threads: 1 }).expect("step");
            }
            let mut out = vec![0.0; x0.len()];
            b.write_states(&mut out).expect("states");
            out
        };
        let reference = states(Engine::Scalar);
        let base = states(Engine::Lanes(Level::Baseline));
        for (&(name, engine), _) in engines.iter().zip(0..) {
            let got = states(engine);
            if engine != Engine::Scalar {
                assert!(got.iter().zip(&base).all(|(a, b)| a.to_bits() == b.to_bits()), "{name}: other bits");
            }
            let worst =
                got.iter().zip(&reference).map(|(a, b)| (a - b).abs() / b.abs().max(1.0)).fold(0.0, f64::max);
            assert!(worst <= 1e-12, "{name}: {worst:e} from the scalar engine");
            eprintln!("batch_st_4096: {name}, speeds {lo}..{hi} m/s: worst difference from scalar {worst:e}");
        }
    }
    let mut group = c.benchmark_group("batch_st_4096_cpu");
    group.sample_size(20);
    group.throughput(Throughput::Elements((n * substeps) as u64));
    let how = Stepping { method: FixedStep::Rk4, substeps, threads: 1 };
    for (speeds, lo, hi) in [("", 10.0, 30.0), ("_low_speed", 0.0, 2.0)] {
        let x0 = x0(lo, hi);
        for (name, engine) in &engines {
            for (params, models) in [("shared", vec![st]), ("per_vehicle", per_vehicle.clone())] {
                if speeds == "_low_speed" && params == "per_vehicle" {
                    continue;
                }
                let mut batch = Batch::per_vehicle(models).expect("batch");
                if batch.len() == 1 {
                    batch = Batch::new(st, n).expect("batch");
                }
                batch.set_engine(*engine);
                group.bench_function(format!("{name}_{params}{speeds}"), |b| {
                    b.iter(|| {
                        batch.reset(&x0, None).expect("reset");
                        batch.step(black_box(&u), 0.01, &how).expect("step");
                        batch.done().len()
                    })
                });
            }
        }
    }
    group.finish();

    batch_bits_and_rate(
        c,
        "batch_std_1024_cpu",
        vdyn::models::std_drift::SingleTrackDrift::new(&v).expect("std"),
        1024,
        &engines,
    );
    batch_bits_and_rate(
        c,
        "batch_mb_256_cpu",
        vdyn::models::mb::MultiBody::new(&v).expect("mb"),
        256,
        &engines,
    );
}

/// `n` vehicles of `model` at 10–30 m/s stepped by `Batch` with RK4 at 1 ms, 10 substeps a
/// call, one thread, on each engine, after checking that the lanes give the scalar engine's
/// bits (the models with CommonRoad's tire, `std` and `mb`).
fn batch_bits_and_rate<M>(
    c: &mut Criterion<ThreadCpuTime>,
    group_name: &str,
    model: M,
    n: usize,
    engines: &[(&str, vdyn::lane_engine::Engine)],
) where
    M: vdyn::batch::StateDomain<Input = [f64; 2]> + Clone,
    M::State: AsRef<[f64]>,
{
    use vdyn::batch::{Batch, Stepping};
    use vdyn::lane_engine::Engine;
    let substeps = 10;
    let how = Stepping { method: FixedStep::Rk4, substeps, threads: 1 };
    let x0: Vec<f64> = (0..n)
        .flat_map(|i| {
            let speed = 10.0 + 20.0 * i as f64 / (n - 1) as f64;
            model.init(&[0.0, 0.0, 0.0, speed, 0.0, 0.0, 0.0]).expect("init").as_ref().to_vec()
        })
        .collect();
    let u: Vec<f64> = (0..n).flat_map(|i| [0.05 * ((i % 5) as f64 - 2.0), 0.5]).collect();
    let states = |engine: Engine| {
        let mut b = Batch::new(model.clone(), n).expect("batch");
        b.set_engine(engine);
        b.reset(&x0, None).expect("reset");
        b.step(&u, 0.01, &how).expect("step");
        let mut out = vec![0.0; x0.len()];
        b.write_states(&mut out).expect("states");
        out
    };
    let reference = states(Engine::Scalar);
    for &(name, engine) in engines {
        let same = states(engine).iter().zip(&reference).all(|(a, b)| a.to_bits() == b.to_bits());
        assert!(same, "{group_name}, {name}: other bits than the scalar engine's");
    }
    let mut group = c.benchmark_group(group_name);
    group.sample_size(20);
    group.throughput(Throughput::Elements((n * substeps) as u64));
    for (name, engine) in engines {
        let mut batch = Batch::new(model.clone(), n).expect("batch");
        batch.set_engine(*engine);
        group.bench_function(*name, |b| {
            b.iter(|| {
                batch.reset(&x0, None).expect("reset");
                batch.step(black_box(&u), 0.01, &how).expect("step");
                batch.done().len()
            })
        });
    }
    group.finish();
}

/// The CPU time of every thread of the process [ns]: the sum of the first fields of
/// `/proc/self/task/*/schedstat`, so that work handed to a thread pool counts (a thread that has
/// ended by the second reading drops out: the pools here live as long as the measurement).
struct ProcessCpuTime;

fn process_cpu_ns() -> u64 {
    std::fs::read_dir("/proc/self/task")
        .expect("/proc/self/task (Linux)")
        .filter_map(|task| std::fs::read_to_string(task.ok()?.path().join("schedstat")).ok())
        .filter_map(|s| s.split_whitespace().next().and_then(|v| v.parse::<u64>().ok()))
        .sum()
}

impl Measurement for ProcessCpuTime {
    type Intermediate = u64;
    type Value = u64;
    fn start(&self) -> u64 {
        process_cpu_ns()
    }
    fn end(&self, start: u64) -> u64 {
        process_cpu_ns().saturating_sub(start)
    }
    fn add(&self, a: &u64, b: &u64) -> u64 {
        a + b
    }
    fn zero(&self) -> u64 {
        0
    }
    fn to_f64(&self, v: &u64) -> f64 {
        *v as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        &CpuNanos
    }
}

/// 200 runs of `st` for 2 s (RK4 at 1 ms, initial speeds 10 to 30 m/s), through the sweep on a
/// one-thread pool (on the scalar engine, `off`, and on the lane engine at each level) and
/// through `simulate` run after run, recording every step and every 100th.
fn sweep_overhead(c: &mut Criterion<ProcessCpuTime>) {
    use vdyn::lane_engine::{Engine, Level};
    let v = bmw();
    let st = SingleTrack::new(&v).expect("st");
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().expect("pool");
    let mut group = c.benchmark_group("sweep_overhead_cpu");
    group.sample_size(10);
    for every in [1, 100] {
        let spec = RunSpec {
            solver: SolverSettings {
                method: Method::Rk4,
                step: STEP,
                record_every: every,
                ..SolverSettings::default()
            },
            duration: 2.0,
            stop: StopEvents::default(),
            control: Control::Raw(INPUT.to_vec()),
            footprint: None,
        };
        let prepared =
            Prepared { kind: vdyn::models::ModelKind::St, initial: Initial::Core(CORE), spec: spec.clone() };
        let vary = [VarySpec::parse("init.v=10..30").expect("vary")];
        let units = vdyn::UnitContext::default();
        let sweep = Sweep::new(v.clone(), prepared, &vary, Sampling::Grid, 200, 1, &units).expect("sweep");
        let speeds: Vec<f64> = (0..200).map(|i| sweep.plan().values(i)[0]).collect();
        let x0 = |speed: f64| st.init(&[0.0, 0.0, 0.0, speed, 0.0, 0.0, 0.0]).expect("init");
        group.bench_function(format!("st_200_runs_of_2s_simulate_every_{every}"), |b| {
            b.iter(|| {
                speeds.iter().map(|&s| simulate(&st, x0(s), &spec, G).expect("run").rows.len()).sum::<usize>()
            })
        });
        group.bench_function(format!("st_200_runs_of_2s_simulate_last_row_every_{every}"), |b| {
            b.iter(|| {
                speeds
                    .iter()
                    .map(|&s| simulate_keeping(&st, x0(s), &spec, G, Rows::Last).expect("run").rows.len())
                    .sum::<usize>()
            })
        });
        // The sweep on the scalar engine and on the lane engine at each level this CPU has.
        let mut engines = vec![Engine::Scalar];
        engines.extend(Level::ALL.into_iter().filter(|l| l.available()).map(Engine::Lanes));
        for engine in engines {
            let options = SweepOptions { engine, ..SweepOptions::default() };
            group.bench_function(format!("st_200_runs_of_2s_sweep_every_{every}_{}", engine.name()), |b| {
                b.iter(|| pool.install(|| vdyn::sweep::run(&sweep, &options, &())).members.len())
            });
        }
    }
    // `std` (100 runs) and `mb` (40 runs) of 2 s, recording every step and every 100th, on
    // each engine.
    for (kind, name, runs, every) in [
        (vdyn::models::ModelKind::Std, "std_100", 100, 1),
        (vdyn::models::ModelKind::Std, "std_100", 100, 100),
        (vdyn::models::ModelKind::Mb, "mb_40", 40, 1),
        (vdyn::models::ModelKind::Mb, "mb_40", 40, 100),
    ] {
        let spec = RunSpec {
            solver: SolverSettings {
                method: Method::Rk4,
                step: STEP,
                record_every: every,
                ..SolverSettings::default()
            },
            duration: 2.0,
            stop: StopEvents::default(),
            control: Control::Raw(INPUT.to_vec()),
            footprint: None,
        };
        let prepared = Prepared { kind, initial: Initial::Core(CORE), spec: spec.clone() };
        let vary = [VarySpec::parse("init.v=10..30").expect("vary")];
        let units = vdyn::UnitContext::default();
        let sweep = Sweep::new(v.clone(), prepared, &vary, Sampling::Grid, runs, 1, &units).expect("sweep");
        let mut engines = vec![Engine::Scalar];
        engines.extend(Level::ALL.into_iter().filter(|l| l.available()).map(Engine::Lanes));
        for engine in engines {
            let options = SweepOptions { engine, ..SweepOptions::default() };
            group.bench_function(format!("{name}_runs_of_2s_sweep_every_{every}_{}", engine.name()), |b| {
                b.iter(|| pool.install(|| vdyn::sweep::run(&sweep, &options, &())).members.len())
            });
        }
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(3));
    targets = elementary, derivatives, runs, sweep
}
criterion_group! {
    name = cpu;
    config = Criterion::default().with_measurement(ThreadCpuTime)
        .warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(3));
    targets = runs_cpu, batch_cpu
}
criterion_group! {
    name = process_cpu;
    config = Criterion::default().with_measurement(ProcessCpuTime)
        .warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(3));
    targets = sweep_overhead
}
criterion_main!(benches, cpu, process_cpu);
