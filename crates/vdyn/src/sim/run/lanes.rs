//! Runs on the lane engine: many runs of one model, [`W`] at a time, each with the result
//! [`simulate_keeping`] gives it with [`Rows::Last`] (the summary and the last row).
//!
//! A run goes on the lane engine when it is the plain fixed-step loop:
//! RK4 or Euler, raw inputs (`Control::Raw`) or open-loop signals (`Control::OpenLoop`, onto a
//! model's steering rate and acceleration), no stop events, a model with a lane form and its
//! summary's channels ([`LaneRecord`]: `st`, `ks`, `kst`, and `std` and `mb` with CommonRoad's
//! tire; `kst`'s jack-knife and `mb`'s wheel-lift warnings are tallied lane by lane too), a step
//! within the stability limit at the initial state, finite numbers, and the checks of
//! [`simulate`] passed. Every other run, and every run whose state or recorded outputs become
//! non-finite on the lane engine, runs on the scalar engine, which is the reference (and whose
//! errors, partial rows and warnings are the ones a user sees).
//!
//! The lane engine's numbers agree with the scalar engine's within 10⁻¹² of the state's scale
//! (the right-hand sides in lanes agree with the scalar ones; the lateral acceleration's sine
//! and cosine are the lane kernels', within 2 ulp of the platform's); they do not depend on the
//! other runs of the group, on the thread or on the shard, because each lane is computed alone
//! and a run's engine depends on the run alone.

use super::control::{Inputs, Role};
use super::{Recorded, Rows, RunSpec, SimError, StopReason, simulate_keeping};
use super::{checked_roles, columns, recording::Layout, row_at, summary::Tally};
use crate::integrate::{FixedGrid, FixedStep};
use crate::lane_engine::{GroupInputs, GroupJob, LaneRecord, LaneSignals, Level, V, W};
use crate::sim::Control;
use crate::sim::loads::WheelLoads;

/// One run: its model, initial state and spec.
#[derive(Debug, Clone)]
pub struct LaneRun<M, const NX: usize> {
    /// The model, configured.
    pub model: M,
    /// The initial state.
    pub x0: [f64; NX],
    /// What to run.
    pub spec: RunSpec,
}

/// Runs `runs` as [`simulate_keeping`] with [`Rows::Last`] would, in order: those that qualify
/// (see the module docs) in groups of [`W`] on the lane engine at `level`, the others on the
/// scalar engine. `gravity` [m/s²] is for the summary in g.
///
/// # Errors
///
/// Each run's own, as [`simulate_keeping`] gives it.
///
/// ```
/// use vdyn::Vehicle;
/// use vdyn::lane_engine::{Level, StLanes};
/// use vdyn::models::st::SingleTrack;
/// use vdyn::sim::{Control, LaneRun, Rows, RunSpec, SolverSettings, StopEvents, simulate_keeping, simulate_lanes};
/// let model = SingleTrack::new(&Vehicle::preset("bmw-320i")?)?;
/// let run = |v: f64| LaneRun {
///     model,
///     x0: [0.0, 0.0, 0.0, v, 0.0, 0.0, 0.0],
///     spec: RunSpec {
///         solver: SolverSettings::default(),
///         duration: 1.0,
///         stop: StopEvents::default(),
///         control: Control::Raw(vec![0.05, 0.0]),
///         footprint: None,
///     },
/// };
/// let runs: Vec<_> = (0..10).map(|k| run(10.0 + k as f64)).collect();
/// let lanes = simulate_lanes::<StLanes, 7, 2>(&runs, Level::Baseline, 9.81);
/// let scalar = simulate_keeping(&model, runs[3].x0, &runs[3].spec, 9.81, Rows::Last)?;
/// let lane = lanes[3].as_ref().unwrap();
/// let peak = |r: &vdyn::sim::Recorded| r.summary.peak_lat_accel_mps2;
/// assert!((peak(lane) - peak(&scalar)).abs() <= 1e-12 * peak(&scalar));
/// assert_eq!(lane.rows.len(), 1);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn simulate_lanes<L, const NX: usize, const NU: usize>(
    runs: &[LaneRun<L::Scalar, NX>],
    level: Level,
    gravity: f64,
) -> Vec<Result<Recorded, SimError>>
where
    L: LaneRecord<NX, NU>,
    L::Scalar: WheelLoads + Copy,
{
    let scalar = |r: &LaneRun<L::Scalar, NX>| simulate_keeping(&r.model, r.x0, &r.spec, gravity, Rows::Last);
    let mut out: Vec<Option<Result<Recorded, SimError>>> = runs.iter().map(|_| None).collect();
    // Groups of runs that share a grid and the model's code paths, in order.
    let mut groups: Vec<(Key, Vec<Member<NU>>)> = Vec::new();
    for (i, r) in runs.iter().enumerate() {
        let ready = L::compatible(&r.model, &r.model).then(|| lane_ready::<L::Scalar, NX, NU>(r)).flatten();
        let Some((key, u)) = ready else {
            out[i] = Some(scalar(r));
            continue;
        };
        let open = groups.iter_mut().find(|(k, members)| {
            *k == key
                && members.len() < W
                && members.first().is_some_and(|&(j, _)| L::compatible(&runs[j].model, &r.model))
        });
        match open {
            Some((_, members)) => members.push((i, u)),
            None => groups.push((key, vec![(i, u)])),
        }
    }
    for (key, members) in &groups {
        let Some(&(first, _)) = members.first() else { continue };
        let lane = |k: usize| members[k.min(members.len() - 1)];
        let params = L::params(std::array::from_fn(|k| &runs[lane(k).0].model));
        let x0 = std::array::from_fn(|j| V(std::array::from_fn(|k| runs[lane(k).0].x0[j])));
        let u = std::array::from_fn(|j| V(std::array::from_fn(|k| lane(k).1[j])));
        let signals: [LaneSignals<'_>; W] = std::array::from_fn(|k| match &runs[lane(k).0].spec.control {
            Control::OpenLoop { steer, accel } => {
                LaneSignals { steer: steer.as_ref(), accel: accel.as_ref() }
            }
            _ => LaneSignals::default(),
        });
        let job = GroupJob {
            params: &params,
            x0,
            inputs: if key.open_loop { GroupInputs::OpenLoop(&signals) } else { GroupInputs::Constant(u) },
            grid: FixedGrid::new(0.0, key.duration, key.step),
            method: key.method,
            record_every: key.record_every,
        };
        let run = crate::lane_engine::run_group::<L, NX, NU>(job, level);
        let model = &runs[first].model;
        let (names, units) = columns(model);
        let layout = Layout::of(model);
        for (k, &(i, u)) in members.iter().enumerate() {
            let r = &runs[i];
            if run.faulted.lane(k) {
                out[i] = Some(scalar(r));
                continue;
            }
            let t = &run.tally;
            let tally = Tally::of_channels(
                t.peak_lat_accel.0[k],
                t.peak_yaw_rate.0[k],
                t.distance.0[k],
                t.last_time,
                [t.last.cg_x.0[k], t.last.cg_y.0[k]],
                t.last.yaw_rate.0[k],
                t.last.lat_accel.0[k],
                t.last.speed.0[k],
                t.last.steer.0[k],
                Some(t.lift_time.0[k]).filter(|t| !t.is_nan()),
                Some((t.jackknife_time.0[k], t.jackknife_angle.0[k])).filter(|(t, _)| !t.is_nan()),
            );
            let summary =
                tally.summary(&r.model, None, r.spec.solver.method, StopReason::Duration, run.steps, gravity);
            let x: [f64; NX] = std::array::from_fn(|j| run.x[j].0[k]);
            let u = match checked_roles(&r.model, &r.spec) {
                Ok(roles) if key.open_loop => scalar_inputs(r, roles, t.last_time, &x),
                _ => u,
            };
            let row = row_at(&r.model, t.last_time, &x, &u, layout);
            out[i] = Some(Ok(Recorded {
                columns: names.clone(),
                units: units.clone(),
                rows: vec![row],
                summary,
                course: None,
            }));
        }
    }
    out.into_iter().zip(runs).map(|(o, r)| o.unwrap_or_else(|| scalar(r))).collect()
}

/// A run of a group: its index among the runs and its constant inputs.
type Member<const NU: usize> = (usize, [f64; NU]);

/// What a group shares: the grid, the method, and whether its inputs are open-loop signals.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Key {
    duration: f64,
    step: f64,
    record_every: usize,
    method: FixedStep,
    open_loop: bool,
}

/// The group key and the constant inputs of a run that can go on the lane engine (the module
/// docs list the conditions), or `None`.
fn lane_ready<M, const NX: usize, const NU: usize>(r: &LaneRun<M, NX>) -> Option<(Key, [f64; NU])>
where
    M: WheelLoads<State = [f64; NX], Input = [f64; NU]>,
{
    let roles = checked_roles(&r.model, &r.spec).ok()?;
    let s = r.spec.solver;
    let method = s.method.fixed()?;
    let open_loop = match &r.spec.control {
        Control::Raw(_) => false,
        // Signals onto the inputs [steering rate, acceleration] (`GroupInputs::OpenLoop`).
        Control::OpenLoop { .. } => {
            if NU != 2 || roles != [Role::SteerRate(0), Role::Accel(1)] {
                return None;
            }
            true
        }
        Control::Held(_) | Control::Driver { .. } => return None,
    };
    let stop = r.spec.stop;
    if stop.speed_zero || stop.wheel_lift || stop.cone_hit {
        return None;
    }
    let u = scalar_inputs(r, roles, 0.0, &r.x0);
    if u.iter().chain(&r.x0).any(|v| !v.is_finite()) {
        return None;
    }
    if crate::sim::stability::fixed_step_stability(&r.model, &r.x0, &u, method, s.step).is_some() {
        return None;
    }
    Some((
        Key { duration: r.spec.duration, step: s.step, record_every: s.record_every, method, open_loop },
        u,
    ))
}

/// The run's inputs at (t, x) as the scalar engine computes them.
fn scalar_inputs<M, const NX: usize, const NU: usize>(
    r: &LaneRun<M, NX>,
    roles: Vec<Role>,
    t: f64,
    x: &[f64; NX],
) -> [f64; NU]
where
    M: WheelLoads<State = [f64; NX], Input = [f64; NU]>,
{
    let inputs =
        Inputs { control: &r.spec.control, roles, hint: std::cell::Cell::new(0), step: r.spec.solver.step };
    inputs.at(&r.model, t, x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Vehicle;
    use crate::integrate::Method;
    use crate::lane_engine::StLanes;
    use crate::models::Arithmetic;
    use crate::models::st::SingleTrack;
    use crate::sim::{SolverSettings, StopEvents};

    fn st() -> SingleTrack {
        SingleTrack::new(&Vehicle::preset("bmw-320i").unwrap()).unwrap()
    }

    fn spec(method: Method, record_every: usize, duration: f64, u: [f64; 2]) -> RunSpec {
        RunSpec {
            solver: SolverSettings { method, record_every, ..SolverSettings::default() },
            duration,
            stop: StopEvents::default(),
            control: Control::Raw(u.to_vec()),
            footprint: None,
        }
    }

    /// Runs through every regime of `st`: reverse, the low-speed band, cruising, braking to a
    /// stop, and a last step shortened to land on the end time.
    fn runs() -> Vec<LaneRun<SingleTrack, 7>> {
        let mut out = Vec::new();
        for (k, &v) in [-3.0, 0.0, 0.3, 0.8, 5.0, 15.0, 25.0, 40.0, 12.0, 2.0, 30.0].iter().enumerate() {
            let (method, every) = if k % 3 == 0 { (Method::Euler, 7) } else { (Method::Rk4, 1 + k % 2) };
            let u = [0.04 * (k as f64 - 5.0) / 5.0, if k % 4 == 1 { -6.0 } else { 0.5 }];
            let x0 = [1.0, -2.0, 0.01 * k as f64, v, 0.3, 0.05, 0.01];
            out.push(LaneRun { model: st(), x0, spec: spec(method, every, 1.0005, u) });
        }
        out
    }

    fn scalar(r: &LaneRun<SingleTrack, 7>) -> Result<Recorded, SimError> {
        simulate_keeping(&r.model, r.x0, &r.spec, 9.81, Rows::Last)
    }

    fn levels() -> Vec<Level> {
        Level::ALL.into_iter().filter(|l| l.available()).collect()
    }

    /// Two results of one run agree: the same shape, stop reason, steps and warnings, and
    /// every number within 1e-12 of its scale (1 or its magnitude).
    fn assert_close(a: &Recorded, b: &Recorded) {
        let (sa, sb) = (&a.summary, &b.summary);
        assert_eq!((sa.stop_reason, sa.steps, sa.end_time_s), (sb.stop_reason, sb.steps, sb.end_time_s));
        assert_eq!(sa.warnings, sb.warnings);
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-12 * x.abs().max(y.abs()).max(1.0);
        for (x, y) in [
            (sa.peak_lat_accel_mps2, sb.peak_lat_accel_mps2),
            (sa.peak_lat_accel_g, sb.peak_lat_accel_g),
            (sa.peak_yaw_rate_radps, sb.peak_yaw_rate_radps),
            (sa.final_speed_mps, sb.final_speed_mps),
            (sa.distance_m, sb.distance_m),
        ] {
            assert!(close(x, y), "{x} against {y}");
        }
        assert_eq!(sa.yaw_rate_gain_per_s.is_some(), sb.yaw_rate_gain_per_s.is_some());
        assert_eq!(a.columns, b.columns);
        assert_eq!(a.rows.len(), 1);
        assert_eq!(b.rows.len(), 1);
        for (x, y) in a.rows[0].iter().zip(&b.rows[0]) {
            assert!(close(*x, *y), "row: {x} against {y}");
        }
    }

    #[test]
    fn lane_runs_agree_with_the_scalar_engine_in_every_regime_at_every_level() {
        let runs = runs();
        // Every one of them goes on the lane engine (none falls back before it starts).
        assert!(runs.iter().all(|r| lane_ready::<SingleTrack, 7, 2>(r).is_some()));
        for level in levels() {
            let lanes = simulate_lanes::<StLanes, 7, 2>(&runs, level, 9.81);
            assert_eq!(lanes.len(), runs.len());
            for (r, got) in runs.iter().zip(&lanes) {
                let want = scalar(r).unwrap();
                assert_close(got.as_ref().unwrap(), &want);
            }
        }
    }

    #[test]
    fn ks_lane_runs_agree_with_the_scalar_engine_at_every_level() {
        use crate::lane_engine::KsLanes;
        use crate::models::ks::KinematicSingleTrack;
        let ks = KinematicSingleTrack::new(&Vehicle::preset("bmw-320i").unwrap()).unwrap();
        let runs: Vec<LaneRun<KinematicSingleTrack, 5>> = [-3.0, 0.0, 0.3, 5.0, 15.0, 30.0, 22.0, 9.0, 1.0]
            .iter()
            .enumerate()
            .map(|(k, &v)| {
                let (method, every) = if k % 3 == 0 { (Method::Euler, 3) } else { (Method::Rk4, 1) };
                let u = [0.05 * (k as f64 - 4.0) / 4.0, if k % 4 == 1 { -6.0 } else { 0.8 }];
                let x0 = [2.0, 1.0, 0.03 * (k as f64 - 4.0), v, -0.4];
                LaneRun { model: ks, x0, spec: spec(method, every, 1.0005, u) }
            })
            .collect();
        assert!(runs.iter().all(|r| lane_ready::<KinematicSingleTrack, 5, 2>(r).is_some()));
        for level in levels() {
            let lanes = simulate_lanes::<KsLanes, 5, 2>(&runs, level, 9.81);
            for (r, got) in runs.iter().zip(&lanes) {
                let want = simulate_keeping(&r.model, r.x0, &r.spec, 9.81, Rows::Last).unwrap();
                assert_close(got.as_ref().unwrap(), &want);
            }
        }
    }

    /// `mb` on the lane engine is the scalar engine's run exactly: its dynamic equations are the
    /// scalar model's bit for bit, and its low-speed lanes the scalar model's own; so are the
    /// summary (peaks, distance, the wheel-lift warning) and the last row.
    #[test]
    fn mb_lane_runs_are_the_scalar_engines_at_every_level() {
        use crate::lane_engine::MbLanes;
        use crate::models::mb::MultiBody;
        use crate::models::{LowSpeed, VehicleModel};
        let base = MultiBody::new(&Vehicle::preset("bmw-320i").unwrap()).unwrap();
        let runs: Vec<LaneRun<MultiBody, 29>> = [0.0, 3.0, 8.0, 15.0, 25.0, 35.0, -2.0, 12.0, 20.0, 40.0]
            .iter()
            .enumerate()
            .map(|(k, &v)| {
                let mut model = base;
                if k % 2 == 1 {
                    model.low_speed = LowSpeed::CommonRoad;
                }
                let (method, every) = if k % 4 == 0 { (Method::Euler, 5) } else { (Method::Rk4, 1 + k % 3) };
                let u = [0.15 * (k as f64 - 5.0) / 5.0, if k % 3 == 1 { -5.0 } else { 1.0 }];
                let mut x0 = model.init(&[1.0, -2.0, 0.01 * k as f64, v, 0.2, 0.0, 0.0]).unwrap();
                if k == 9 {
                    // The front unsprung mass lifted: both front loads start ≤ 0.
                    x0[16] = -0.01;
                }
                LaneRun { model, x0, spec: spec(method, every, 0.1005, u) }
            })
            .collect();
        assert!(runs.iter().all(|r| lane_ready::<MultiBody, 29, 2>(r).is_some()));
        // The lanes do carry the runs (none is handed back as faulted).
        let r = &runs[3];
        let Control::Raw(raw) = &r.spec.control else { unreachable!("raw inputs") };
        let job = GroupJob {
            params: &<MbLanes as crate::lane_engine::LaneModel<29, 2>>::params([&r.model; W]),
            x0: r.x0.map(V::splat),
            inputs: GroupInputs::Constant([V::splat(raw[0]), V::splat(raw[1])]),
            grid: FixedGrid::new(0.0, r.spec.duration, r.spec.solver.step),
            method: FixedStep::Rk4,
            record_every: 1,
        };
        assert!(!crate::lane_engine::run_group::<MbLanes, 29, 2>(job, levels()[0]).faulted.any());
        let lifted = simulate_keeping(&runs[9].model, runs[9].x0, &runs[9].spec, 9.81, Rows::Last).unwrap();
        assert!(
            lifted.summary.warnings.iter().any(|w| matches!(w, crate::sim::Warning::WheelLift { .. })),
            "{:?}",
            lifted.summary.warnings
        );
        for level in levels() {
            let lanes = simulate_lanes::<MbLanes, 29, 2>(&runs, level, 9.81);
            for (r, got) in runs.iter().zip(&lanes) {
                let want = simulate_keeping(&r.model, r.x0, &r.spec, 9.81, Rows::Last).unwrap();
                let got = got.as_ref().unwrap();
                assert_eq!(format!("{:?}", got.summary), format!("{:?}", want.summary), "{level}");
                assert!(got.rows[0].iter().zip(&want.rows[0]).all(|(a, b)| a.to_bits() == b.to_bits()));
            }
        }
    }

    /// `kst` on the lane engine: the truck-trailer's runs agree with the scalar engine's, and a
    /// trailer that jack-knifes (past 90° of hitch angle) gives the same warning at the same
    /// recorded time with its angle within 1e-12.
    #[test]
    fn kst_lane_runs_and_their_jackknife_warnings_agree_with_the_scalar_engine() {
        use crate::lane_engine::KstLanes;
        use crate::models::kst::KinematicSingleTrackTrailer;
        use crate::sim::Warning;
        let kst = KinematicSingleTrackTrailer::new(&Vehicle::preset("semi-trailer-truck").unwrap()).unwrap();
        // (speed, hitch angle, steering rate): forward, and reversing into a jack-knife.
        let cases =
            [(10.0, 0.0, 0.02), (20.0, 0.3, -0.05), (-5.0, 1.3, 0.0), (-3.0, 0.2, 0.05), (0.3, 1.6, 0.0)];
        let runs: Vec<LaneRun<KinematicSingleTrackTrailer, 6>> = cases
            .iter()
            .enumerate()
            .map(|(k, &(v, hitch, rate))| {
                let method = if k % 2 == 0 { Method::Rk4 } else { Method::Euler };
                let x0 = [0.0, 0.0, 0.05, v, 0.2, hitch];
                LaneRun { model: kst, x0, spec: spec(method, 1 + k % 3, 2.0005, [rate, 0.0]) }
            })
            .collect();
        assert!(runs.iter().all(|r| lane_ready::<KinematicSingleTrackTrailer, 6, 2>(r).is_some()));
        // The lanes carry the jack-knifing run to its end (it is not handed back as faulted).
        let r = &runs[2];
        let job = GroupJob {
            params: &<KstLanes as crate::lane_engine::LaneModel<6, 2>>::params([&r.model; W]),
            x0: r.x0.map(V::splat),
            inputs: GroupInputs::Constant([V::splat(0.0); 2]),
            grid: FixedGrid::new(0.0, r.spec.duration, r.spec.solver.step),
            method: FixedStep::Rk4,
            record_every: 1,
        };
        let run = crate::lane_engine::run_group::<KstLanes, 6, 2>(job, levels()[0]);
        assert!(!run.faulted.any() && run.tally.jackknife_time.0[0] > 0.0, "{:?}", run.tally.jackknife_time);
        let jackknife = |r: &Recorded| {
            r.summary.warnings.iter().find_map(|w| match w {
                Warning::Jackknife { angle, time } => Some((*time, *angle)),
                _ => None,
            })
        };
        for level in levels() {
            let lanes = simulate_lanes::<KstLanes, 6, 2>(&runs, level, 9.81);
            for (k, (r, got)) in runs.iter().zip(&lanes).enumerate() {
                let want = simulate_keeping(&r.model, r.x0, &r.spec, 9.81, Rows::Last).unwrap();
                let got = got.as_ref().unwrap();
                let (a, b) = (jackknife(got), jackknife(&want));
                assert_eq!(b.is_some(), k == 2 || k == 4, "case {k}: {b:?}");
                assert_eq!(a.map(|j| j.0), b.map(|j| j.0), "case {k}");
                if let (Some(a), Some(b)) = (a, b) {
                    assert!((a.1 - b.1).abs() <= 1e-12, "case {k}: {} against {}", a.1, b.1);
                }
                let mut got = got.clone();
                got.summary.warnings = want.summary.warnings.clone();
                assert_close(&got, &want);
            }
        }
    }

    /// Open-loop signals (a step steer, a sine steer, a braking ramp; a different one in each
    /// lane) on the lane engine: `st` within 1e-12 of the scalar engine, `mb` its bits.
    #[test]
    fn open_loop_lane_runs_agree_with_the_scalar_engine() {
        use crate::lane_engine::MbLanes;
        use crate::models::VehicleModel;
        use crate::models::mb::MultiBody;
        use crate::sim::Signal;
        let signal = |k: usize| match k % 3 {
            0 => Signal::Step { start: 0.1, amplitude: 0.01 * (k as f64 + 1.0), rise_time: 0.05 },
            1 => Signal::Sine { amplitude: 0.02, frequency: 0.5 + 0.1 * k as f64, start: 0.0, cycles: None },
            _ => Signal::Constant { value: 0.015 },
        };
        let control = |k: usize| Control::OpenLoop {
            steer: (k % 4 != 3).then(|| signal(k)),
            accel: k.is_multiple_of(2).then_some(Signal::Constant { value: -1.5 }),
        };
        let mut st_runs = runs();
        for (k, r) in st_runs.iter_mut().enumerate() {
            r.spec.control = control(k);
        }
        let mb = MultiBody::new(&Vehicle::preset("bmw-320i").unwrap()).unwrap();
        let mb_runs: Vec<LaneRun<MultiBody, 29>> = (0..9)
            .map(|k| {
                let x0 = mb.init(&[0.0, 0.0, 0.0, 8.0 + 3.0 * k as f64, 0.0, 0.0, 0.0]).unwrap();
                let mut s = spec(Method::Rk4, 1 + k % 2, 0.2505, [0.0, 0.0]);
                s.control = control(k);
                LaneRun { model: mb, x0, spec: s }
            })
            .collect();
        assert!(st_runs.iter().all(|r| lane_ready::<SingleTrack, 7, 2>(r).is_some()));
        assert!(mb_runs.iter().all(|r| lane_ready::<MultiBody, 29, 2>(r).is_some()));
        for level in levels() {
            let lanes = simulate_lanes::<StLanes, 7, 2>(&st_runs, level, 9.81);
            for (r, got) in st_runs.iter().zip(&lanes) {
                assert_close(got.as_ref().unwrap(), &scalar(r).unwrap());
            }
            let lanes = simulate_lanes::<MbLanes, 29, 2>(&mb_runs, level, 9.81);
            for (r, got) in mb_runs.iter().zip(&lanes) {
                let want = simulate_keeping(&r.model, r.x0, &r.spec, 9.81, Rows::Last).unwrap();
                let got = got.as_ref().unwrap();
                assert_eq!(format!("{:?}", got.summary), format!("{:?}", want.summary), "{level}");
                assert!(got.rows[0].iter().zip(&want.rows[0]).all(|(a, b)| a.to_bits() == b.to_bits()));
            }
        }
    }

    #[test]
    fn a_lane_run_does_not_depend_on_its_group_or_the_level() {
        let runs = runs();
        let levels = levels();
        let first = simulate_lanes::<StLanes, 7, 2>(&runs, levels[0], 9.81);
        // Each run alone, and the runs in reverse order (other neighbours, other lanes).
        let reversed: Vec<_> = runs.iter().rev().cloned().collect();
        let back = simulate_lanes::<StLanes, 7, 2>(&reversed, levels[0], 9.81);
        for (i, r) in runs.iter().enumerate() {
            let alone = simulate_lanes::<StLanes, 7, 2>(std::slice::from_ref(r), levels[0], 9.81);
            let a = first[i].as_ref().unwrap();
            for other in [&alone[0], &back[runs.len() - 1 - i]] {
                let b = other.as_ref().unwrap();
                assert_eq!(format!("{:?}", a.summary), format!("{:?}", b.summary));
                assert!(a.rows[0].iter().zip(&b.rows[0]).all(|(x, y)| x.to_bits() == y.to_bits()));
            }
        }
        for &level in &levels[1..] {
            let other = simulate_lanes::<StLanes, 7, 2>(&runs, level, 9.81);
            for (a, b) in first.iter().zip(&other) {
                let (a, b) = (a.as_ref().unwrap(), b.as_ref().unwrap());
                assert_eq!(format!("{:?}", a.summary), format!("{:?}", b.summary), "{level}");
            }
        }
    }

    #[test]
    fn runs_the_lane_engine_cannot_take_give_the_scalar_engines_result_exactly() {
        let base = runs().swap_remove(5);
        let mut parity = base.clone();
        parity.model.arithmetic = Arithmetic::Parity;
        let mut stopping = base.clone();
        stopping.spec.stop.speed_zero = true;
        let mut adaptive = base.clone();
        adaptive.spec.solver.method = Method::Dopri5;
        let mut bad = base.clone();
        bad.spec.duration = -1.0;
        // A step far beyond the stability limit: the scalar engine's warning or error.
        let mut coarse = base.clone();
        coarse.spec.solver.step = 0.2;
        let mut non_finite = base.clone();
        non_finite.x0[3] = f64::NAN;
        let runs = vec![parity, stopping, adaptive, bad, coarse, non_finite, base];
        for level in levels() {
            let lanes = simulate_lanes::<StLanes, 7, 2>(&runs, level, 9.81);
            for (r, got) in runs.iter().zip(&lanes).take(6) {
                let want = scalar(r);
                assert_eq!(format!("{got:?}"), format!("{want:?}"));
            }
        }
        assert!(scalar(&runs[3]).unwrap_err().to_string().contains("duration"));
    }

    #[test]
    fn a_run_that_blows_up_on_the_lane_engine_is_the_scalar_engines_error() {
        // The largest position and a speed that moves it beyond: x overflows in the first step.
        let mut r = runs().swap_remove(5);
        r.x0[0] = f64::MAX;
        r.x0[3] = 1e300;
        r.x0[4] = 0.0;
        let want = scalar(&r);
        assert!(want.is_err(), "{want:?}");
        for level in levels() {
            let got = simulate_lanes::<StLanes, 7, 2>(std::slice::from_ref(&r), level, 9.81);
            assert_eq!(format!("{:?}", got[0]), format!("{want:?}"));
        }
    }
}
