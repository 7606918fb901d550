//! The lane engine against the scalar engine (the models' own derivative in the scalar RK4 and
//! Euler steps), at every dispatch level this CPU has.

use super::*;
use crate::Vehicle;
use crate::batch::{Batch, Stepping};
use crate::integrate::{euler_step, rk4_step};
use crate::models::kst::KinematicSingleTrackTrailer;
use crate::models::longitudinal::Grade;
use crate::models::{Gear, LowSpeed, ks::KinematicSingleTrack, st::SingleTrack};
use proptest::prelude::*;

/// The levels this CPU can run (all three on an AVX-512 machine).
fn levels() -> Vec<Level> {
    Level::ALL.into_iter().filter(|l| l.available()).collect()
}

/// The scalar engine: `substeps` steps of `h` of one vehicle, stopping at the first state out of
/// the domain (kept at the last one in it); whether it stayed in the domain.
fn scalar<M: StateDomain>(
    m: &M,
    x: &mut M::State,
    u: &M::Input,
    h: f64,
    substeps: usize,
    method: FixedStep,
) -> bool {
    let mut rhs = |_t: f64, y: &M::State| m.derivative(y, u);
    for _ in 0..substeps {
        let next = match method {
            FixedStep::Rk4 => rk4_step(&mut rhs, 0.0, x, h),
            FixedStep::Euler => euler_step(&mut rhs, 0.0, x, h),
        };
        if !m.in_domain(&next) {
            return false;
        }
        *x = next;
    }
    true
}

/// |a − b| ≤ 1e-12 · max(‖b‖∞, 1) component by component: the state's scale is its largest
/// component, or 1 (SI: m, rad, m/s). A step's rounding differences grow with the coupled
/// state, not with each component alone: a run beyond the step's stability limit (CommonRoad's
/// switch at 0.1 m/s, whose fastest mode is about −4000 1/s, at a 10 ms step) blows up to yaw
/// rates of 10⁸ rad/s while a position stays at 10⁻³ m, and the 1-ulp differences of the
/// derivatives (checked below) reach that position as 10⁻¹⁰ m.
fn close(a: &[f64], b: &[f64]) -> Result<(), String> {
    let scale = b.iter().fold(1.0_f64, |s, v| s.max(v.abs()));
    for (j, (a, b)) in a.iter().zip(b).enumerate() {
        let within = (a - b).abs() <= 1e-12 * scale;
        if !within {
            return Err(format!(
                "component {j}: lanes {a:e}, scalar {b:e} (difference {:e}, scale {scale:e})",
                a - b
            ));
        }
    }
    Ok(())
}

/// A case: per-row models, states and inputs, stepped by both engines at every level.
fn check_rows<L: LaneModel<NX, NU>, const NX: usize, const NU: usize>(
    models: &[L::Scalar],
    x0: &[[f64; NX]],
    u: &[[f64; NU]],
    h: f64,
    substeps: usize,
    method: FixedStep,
    exact: bool,
) -> Result<(), TestCaseError> {
    let n = x0.len();
    let mut want = x0.to_vec();
    let want_done: Vec<bool> =
        (0..n).map(|i| !scalar(&models[i], &mut want[i], &u[i], h, substeps, method)).collect();
    let flat_u: Vec<f64> = u.iter().flatten().copied().collect();
    let mut first_level: Option<Vec<[f64; NX]>> = None;
    for level in levels() {
        let (mut got, mut done) = (x0.to_vec(), vec![false; n]);
        let rows = LaneRows {
            models,
            first: 0,
            states: &mut got,
            done: &mut done,
            u: &flat_u,
            h,
            substeps,
            method,
            level,
        };
        prop_assert!(step_rows::<L, NX, NU>(rows), "the lane engine refused the rows");
        for i in 0..n {
            prop_assert_eq!(done[i], want_done[i], "row {} done at {}", i, level);
            if exact {
                let same = got[i].iter().zip(&want[i]).all(|(a, b)| a.to_bits() == b.to_bits());
                prop_assert!(
                    same,
                    "row {} of {} at {}: lanes {:?}, scalar {:?}",
                    i,
                    n,
                    level,
                    got[i],
                    want[i]
                );
            }
            if let Err(e) = close(&got[i], &want[i]) {
                return Err(TestCaseError::fail(format!(
                    "row {i} of {n} at {level}, x0 {:?}, u {:?}: {e}",
                    x0[i], u[i]
                )));
            }
        }
        // Every level gives the same bits.
        match &first_level {
            None => first_level = Some(got),
            Some(bits) => {
                let same =
                    bits.iter().flatten().zip(got.iter().flatten()).all(|(a, b)| a.to_bits() == b.to_bits());
                prop_assert!(same, "{} differs from {} in its bits", level, levels()[0]);
            }
        }
    }
    Ok(())
}

fn bmw() -> Vehicle {
    Vehicle::preset("bmw-320i").unwrap()
}

fn truck() -> Vehicle {
    Vehicle::preset("semi-trailer-truck").unwrap()
}

/// Speeds through every regime: reverse, CommonRoad's switch at 0.1 m/s, the physical band
/// 0.5–1 m/s, the switching speed, up to the top speed.
fn speed() -> impl Strategy<Value = f64> {
    prop_oneof![
        -20.0f64..45.0,
        -1.2f64..1.2,
        0.09f64..0.11,
        prop::sample::select(vec![0.0, 0.1, -0.1, 0.5, 1.0, -1.0, 7.319, 50.8, -13.9]),
    ]
}

fn method() -> impl Strategy<Value = FixedStep> {
    prop::sample::select(vec![FixedStep::Rk4, FixedStep::Euler])
}

fn options() -> impl Strategy<Value = (LowSpeed, Gear, f64)> {
    (
        prop::sample::select(vec![LowSpeed::Physical, LowSpeed::CommonRoad]),
        prop::sample::select(vec![Gear::Forward, Gear::Reverse]),
        prop::sample::select(vec![0.0, 0.08, -0.05]),
    )
}

/// A row: state, input and a mass factor (per-vehicle parameters).
type StRow = ([f64; 7], [f64; 2], f64);

fn st_row() -> impl Strategy<Value = StRow> {
    (
        (-50.0f64..50.0, -50.0f64..50.0, -1.2f64..1.2, speed(), -10.0f64..10.0, -2.0f64..2.0, -0.4f64..0.4),
        (-1.0f64..1.0, -15.0f64..15.0),
        0.6f64..1.6,
    )
        .prop_map(|((x, y, d, v, p, r, b), (u1, u2), m)| ([x, y, d, v, p, r, b], [u1, u2], m))
}

fn kst_row() -> impl Strategy<Value = ([f64; 6], [f64; 2], f64)> {
    (
        (-50.0f64..50.0, -50.0f64..50.0, -0.8f64..0.8, speed(), -10.0f64..10.0, -1.6f64..1.6),
        (-1.0f64..1.0, -15.0f64..15.0),
        0.7f64..1.4,
    )
        .prop_map(|((x, y, d, v, p, a), (u1, u2), l)| ([x, y, d, v, p, a], [u1, u2], l))
}

/// An `mb` row: the core state [x, y, δ, v, ψ, ψ̇, β] through the model's `init`, then roll,
/// pitch, their rates, vertical offsets and wheel-speed factors; the input; a mass factor.
type MbRow = ([f64; 7], [f64; 4], f64, [f64; 2], f64);

fn mb_row() -> impl Strategy<Value = MbRow> {
    let mb_speed = prop_oneof![
        -15.0f64..45.0,
        -0.3f64..8.0,
        prop::sample::select(vec![0.0, 0.1, -0.1, 2.0, 6.0, 5.999, 30.0]),
    ];
    (
        (-50.0f64..50.0, -50.0f64..50.0, -0.5f64..0.5, mb_speed, -10.0f64..10.0, -1.0f64..1.0, -0.2f64..0.2),
        (-0.1f64..0.1, -0.05f64..0.05, -0.01f64..0.01, 0.8f64..1.2),
        -0.5f64..0.5,
        (-0.5f64..0.5, -10.0f64..6.0),
        0.7f64..1.4,
    )
        .prop_map(|((x, y, d, v, p, r, b), body, rate, (u1, u2), m)| {
            ([x, y, d, v, p, r, b], [body.0, body.1, body.2, body.3], rate, [u1, u2], m)
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// `mb`: random states in every speed regime (both low-speed treatments' branches, which
    /// the lane form hands to the scalar model lane by lane), rolled and pitched bodies, wheels
    /// slipping, saturating inputs, a mass per vehicle, and for some groups a tire per vehicle;
    /// every lane the scalar engine's bits.
    #[test]
    fn lanes_mb_is_the_scalar_engine_bit_for_bit(
        rows in prop::collection::vec(mb_row(), 1..12),
        (low_speed, gear, grade) in options(),
        tire_per_vehicle in any::<bool>(),
        h in prop::sample::select(vec![1e-3, 2e-3]),
        substeps in 1usize..3,
        method in method(),
    ) {
        use crate::models::{VehicleModel, mb::MultiBody};
        let options = crate::models::ModelOptions { low_speed, gear, grade, ..Default::default() };
        let mut base = MultiBody::new(&bmw()).unwrap();
        base.configure(&options);
        let models: Vec<MultiBody> = rows
            .iter()
            .map(|r| {
                let mut m = MultiBody { m: base.m * r.4, m_s: base.m_s * r.4, i_z: base.i_z * r.4, ..base };
                if tire_per_vehicle {
                    for t in &mut m.tires {
                        t.coefficients.p_dy1 *= r.4.sqrt();
                    }
                }
                m
            })
            .collect();
        let x0: Vec<[f64; 29]> = rows
            .iter()
            .zip(&models)
            .map(|(r, m)| {
                let mut x = m.init(&r.0).unwrap();
                let [roll, pitch, offset, spin] = r.1;
                (x[6], x[7], x[8], x[9]) = (roll, -2.0 * roll, pitch, 0.5 * pitch);
                (x[11], x[13], x[16], x[18]) = (offset, 0.3 * roll, x[16] + offset, -0.2 * roll);
                for (k, w) in x[23..27].iter_mut().enumerate() {
                    *w *= spin + 0.02 * k as f64;
                }
                (x[27], x[28]) = (0.1 * offset, -0.1 * offset);
                x[14] = r.2;
                x
            })
            .collect();
        let u: Vec<[f64; 2]> = rows.iter().map(|r| r.3).collect();
        check_rows::<MbLanes, 29, 2>(&models, &x0, &u, h, substeps, method, true)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// `std`: random states in every speed regime (the hand-over band and below go to the
    /// scalar model lane by lane), wheels slipping or locked, saturating inputs, a mass per
    /// vehicle and for some groups a tire per vehicle; every lane the scalar engine's bits.
    #[test]
    fn lanes_std_is_the_scalar_engine_bit_for_bit(
        rows in prop::collection::vec(mb_row(), 1..20),
        (_, gear, grade) in options(),
        tire_per_vehicle in any::<bool>(),
        h in prop::sample::select(vec![1e-3, 5e-3]),
        substeps in 1usize..4,
        method in method(),
    ) {
        use crate::models::{VehicleModel, std_drift::SingleTrackDrift};
        let options = crate::models::ModelOptions { gear, grade, ..Default::default() };
        let mut base = SingleTrackDrift::new(&bmw()).unwrap();
        base.configure(&options);
        let models: Vec<SingleTrackDrift> = rows
            .iter()
            .map(|r| {
                let mut m = SingleTrackDrift { mass: base.mass * r.4, yaw_inertia: base.yaw_inertia * r.4, ..base };
                if tire_per_vehicle {
                    m.tire_rear.coefficients.p_dy1 *= r.4.sqrt();
                }
                m
            })
            .collect();
        let x0: Vec<[f64; 9]> = rows
            .iter()
            .zip(&models)
            .map(|(r, m)| {
                let mut x = m.init(&r.0).unwrap();
                (x[7], x[8]) = (x[7] * r.1[3], x[8] * (2.0 - r.1[3]));
                x
            })
            .collect();
        let u: Vec<[f64; 2]> = rows.iter().map(|r| r.3).collect();
        check_rows::<StdLanes, 9, 2>(&models, &x0, &u, h, substeps, method, true)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// `st`: random states in every speed regime, saturating inputs, a mass per vehicle, both
    /// low-speed treatments, gear and grade, 1 to 19 rows (full and padded groups).
    #[test]
    fn lanes_st_agrees_with_the_scalar_engine(
        rows in prop::collection::vec(st_row(), 1..20),
        (low_speed, gear, grade) in options(),
        h in prop::sample::select(vec![1e-3, 5e-3, 1e-2]),
        substeps in 1usize..4,
        method in method(),
    ) {
        let options = crate::models::ModelOptions { low_speed, gear, grade, ..Default::default() };
        let base = SingleTrack::new(&bmw()).unwrap().with_options(&options);
        let models: Vec<SingleTrack> =
            rows.iter().map(|r| SingleTrack { mass: base.mass * r.2, yaw_inertia: base.yaw_inertia * r.2.sqrt(), ..base }).collect();
        let x0: Vec<[f64; 7]> = rows.iter().map(|r| r.0).collect();
        let u: Vec<[f64; 2]> = rows.iter().map(|r| r.1).collect();
        check_rows::<StLanes, 7, 2>(&models, &x0, &u, h, substeps, method, false)?;
    }

    /// `ks`: as for `st`, with the wheelbase varied per vehicle.
    #[test]
    fn lanes_ks_agrees_with_the_scalar_engine(
        rows in prop::collection::vec(kst_row(), 1..20),
        (low_speed, gear, grade) in options(),
        h in prop::sample::select(vec![1e-3, 1e-2]),
        substeps in 1usize..4,
        method in method(),
    ) {
        let options = crate::models::ModelOptions { low_speed, gear, grade, ..Default::default() };
        let base = KinematicSingleTrack::new(&bmw()).unwrap().with_options(&options);
        let models: Vec<_> = rows.iter().map(|r| KinematicSingleTrack { wheelbase: base.wheelbase * r.2, ..base }).collect();
        let x0: Vec<[f64; 5]> = rows.iter().map(|r| [r.0[0], r.0[1], r.0[2], r.0[3], r.0[4]]).collect();
        let u: Vec<[f64; 2]> = rows.iter().map(|r| r.1).collect();
        check_rows::<KsLanes, 5, 2>(&models, &x0, &u, h, substeps, method, false)?;
    }

    /// `kst`: as for `ks`, hitch angles on both sides of the jack-knife stop (out of the domain).
    #[test]
    fn lanes_kst_agrees_with_the_scalar_engine(
        rows in prop::collection::vec(kst_row(), 1..20),
        (low_speed, gear, grade) in options(),
        h in prop::sample::select(vec![1e-3, 1e-2, 0.1]),
        substeps in 1usize..4,
        method in method(),
    ) {
        let mut base = KinematicSingleTrackTrailer::new(&truck()).unwrap();
        (base.low_speed, base.gear, base.grade) = (low_speed, gear, Grade::new(grade));
        let models: Vec<_> = rows
            .iter()
            .map(|r| KinematicSingleTrackTrailer { trailer_wheelbase: base.trailer_wheelbase * r.2, ..base })
            .collect();
        let x0: Vec<[f64; 6]> = rows.iter().map(|r| r.0).collect();
        let u: Vec<[f64; 2]> = rows.iter().map(|r| r.1).collect();
        check_rows::<KstLanes, 6, 2>(&models, &x0, &u, h, substeps, method, false)?;
    }
}

/// Above its low-speed band the lane `st` is the scalar model bit for bit (the same operations
/// in the same order, the same sine and cosine kernel).
#[test]
fn lanes_st_is_the_scalar_model_bit_for_bit_above_the_band() {
    let model = SingleTrack::new(&bmw()).unwrap();
    let n = 37;
    let x0: Vec<[f64; 7]> = (0..n)
        .map(|i| [1.0, -2.0, 0.02 * (i % 9) as f64 - 0.08, 1.5 + 1.1 * i as f64, 0.1 * i as f64, 0.3, -0.02])
        .collect();
    let u: Vec<f64> =
        (0..n).flat_map(|i| [0.1 * ((i % 5) as f64 - 2.0), 3.0 * ((i % 7) as f64 - 3.0)]).collect();
    for level in levels() {
        for method in [FixedStep::Rk4, FixedStep::Euler] {
            let (mut got, mut done) = (x0.clone(), vec![false; n]);
            let rows = LaneRows {
                models: &[model],
                first: 0,
                states: &mut got,
                done: &mut done,
                u: &u,
                h: 1e-3,
                substeps: 10,
                method,
                level,
            };
            assert!(step_rows::<StLanes, 7, 2>(rows));
            for i in 0..n {
                let mut want = x0[i];
                assert!(scalar(&model, &mut want, &[u[2 * i], u[2 * i + 1]], 1e-3, 10, method));
                assert_eq!(got[i], want, "row {i}, {level}, {method:?}");
            }
        }
    }
}

/// A vehicle's numbers are the same bits at every lane position, beside any neighbours (done
/// ones, diverging ones, other parameters), on any thread count and at every level.
#[test]
fn lanes_a_vehicle_does_not_depend_on_its_neighbours_threads_or_level() {
    let vehicle = bmw();
    let base = SingleTrack::new(&vehicle).unwrap();
    let probe = ([0.0, 0.0, 0.05, 0.7, 0.2, 0.1, 0.01], [0.2, -3.0]);
    let neighbours = [
        ([5.0, 1.0, -0.3, 25.0, 1.0, -0.5, 0.1], [-0.4, 8.0]),
        ([0.0; 7], [0.0, 0.0]),
        ([0.0, 0.0, 0.0, 10.0, 0.0, 0.0, 0.0], [f64::NAN, 0.0]), // leaves the domain at once
        ([0.0, 0.0, 1.0, 0.09, 0.0, 3.0, 0.3], [1.0, -20.0]),
    ];
    let steps = 30;
    let run = |models: Vec<SingleTrack>, x0: &[f64], u: &[f64], engine: Engine, threads: usize| {
        let mut b = Batch::per_vehicle(models).unwrap();
        b.set_engine(engine);
        b.reset(x0, None).unwrap();
        for _ in 0..steps {
            b.step(u, 0.01, &Stepping { method: FixedStep::Rk4, substeps: 3, threads }).unwrap();
        }
        let mut out = vec![0.0; x0.len()];
        b.write_states(&mut out).unwrap();
        out
    };
    let alone = run(vec![base], &probe.0, &probe.1, Engine::Lanes(Level::Baseline), 1);
    let mut scalar_alone = probe.0;
    for _ in 0..steps {
        assert!(scalar(&base, &mut scalar_alone, &probe.1, 0.01 / 3.0, 3, FixedStep::Rk4));
    }
    close(&alone, &scalar_alone).unwrap();
    let n = 3 * W + 5;
    for position in [0, 1, W - 1, W, 2 * W + 3, n - 1] {
        let mut models = Vec::new();
        let (mut x0, mut u) = (Vec::new(), Vec::new());
        for i in 0..n {
            let (x, ui) = if i == position { probe } else { neighbours[i % neighbours.len()] };
            let mass = if i == position { base.mass } else { base.mass * (1.0 + 0.1 * (i % 3) as f64) };
            models.push(SingleTrack { mass, ..base });
            x0.extend(x);
            u.extend(ui);
        }
        for level in levels() {
            for threads in [1, 2, 3] {
                let out = run(models.clone(), &x0, &u, Engine::Lanes(level), threads);
                let got = &out[7 * position..7 * position + 7];
                assert!(
                    got.iter().zip(&alone).all(|(a, b)| a.to_bits() == b.to_bits()),
                    "position {position}, {level}, {threads} threads: {got:?} against {alone:?}"
                );
            }
        }
    }
}

#[test]
fn lanes_engine_names_parse_and_bad_ones_are_refused() {
    assert_eq!(Engine::parse("off"), Ok(Engine::Scalar));
    assert_eq!(Engine::parse(" auto "), Ok(Engine::detect()));
    assert_eq!(Engine::parse(""), Ok(Engine::detect()));
    for level in Level::ALL {
        let parsed = Engine::parse(level.name());
        if level.available() {
            assert_eq!(parsed, Ok(Engine::Lanes(level)));
        } else {
            assert!(parsed.unwrap_err().to_string().contains("lacks"));
        }
    }
    let err = Engine::parse("avx1024").unwrap_err().to_string();
    assert_eq!(err, "VDYN_SIMD=`avx1024`: expected auto, avx512, avx2, baseline or off");
    assert!(Level::Baseline.available());
}

/// The parity arithmetic has no lane form: the batch steps it with the scalar engine, bit for bit.
#[test]
fn lanes_parity_models_stay_on_the_scalar_engine() {
    let parity = SingleTrack::new(&bmw()).unwrap().with_arithmetic(crate::models::Arithmetic::Parity);
    let fast = SingleTrack::new(&bmw()).unwrap();
    assert!(!supported::<StLanes, 7, 2>(&[parity]));
    assert!(
        !supported::<StLanes, 7, 2>(&[fast, parity]),
        "one parity vehicle sends the batch to the scalar engine"
    );
    let x0 = [0.0, 0.0, 0.05, 12.0, 0.0, 0.1, 0.0];
    let mut b = Batch::new(parity, 1).unwrap();
    b.reset(&x0, None).unwrap();
    b.step(&[0.1, 1.0], 0.01, &Stepping::default()).unwrap();
    let mut got = [0.0; 7];
    b.write_states(&mut got).unwrap();
    let mut want = x0;
    assert!(scalar(&parity, &mut want, &[0.1, 1.0], 0.01, 1, FixedStep::Rk4));
    assert_eq!(got, want);
}

/// The right-hand sides themselves agree within a few ulp of the largest slope, in every
/// regime of `st` (derivatives, before any amplification by a step).
#[test]
fn lanes_st_derivatives_agree_within_ulps() {
    let vehicle = bmw();
    for low_speed in [LowSpeed::Physical, LowSpeed::CommonRoad] {
        let opts = crate::models::ModelOptions { low_speed, ..Default::default() };
        let m = SingleTrack::new(&vehicle).unwrap().with_options(&opts);
        let p = StLanes::params([&m; W]);
        for (k, v) in [-5.0, -0.7, 0.0, 0.05, 0.0928, 0.3, 0.75, 1.0, 7.0, 30.0].into_iter().enumerate() {
            let x = [1.0, 2.0, 0.5 - 0.1 * k as f64, v, 0.3, 1.5 - 0.3 * k as f64, 0.08];
            let u = [-0.3 + 0.07 * k as f64, 14.0 - 3.0 * k as f64];
            let xv: [V; 7] = std::array::from_fn(|j| V::splat(x[j]));
            let uv: [V; 2] = std::array::from_fn(|j| V::splat(u[j]));
            let lanes = StLanes::derivative(&p, &xv, &uv);
            let want = crate::models::VehicleModel::derivative(&m, &x, &u);
            let scale = want.iter().fold(0.0_f64, |s, f| s.max(f.abs()));
            for j in 0..7 {
                let d = (lanes[j].0[0] - want[j]).abs();
                assert!(
                    d <= 8.0 * f64::EPSILON * scale,
                    "{low_speed:?}, v {v}, f[{j}]: {} against {}",
                    lanes[j].0[0],
                    want[j]
                );
            }
        }
    }
}
