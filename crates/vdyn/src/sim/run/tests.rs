//! Engine tests on a small kinematic single-track model whose motions have closed forms.

use super::*;
use crate::models::{Channel, InputRole, ModelInfo, StandardOutputs, VehicleModel};
use crate::sim::course::{Course, Path};
use crate::sim::driver::PurePursuit;
use crate::sim::maneuver::Signal;

/// Kinematic single-track at the rear axle (CommonRoad KS, Althoff & Würsching 2020 §4):
/// ẋ = v cos ψ, ẏ = v sin ψ, δ̇ = u₀, v̇ = u₁, ψ̇ = v tan δ / L.
struct Kinematic {
    l: f64,
    b: f64,
}

static INFO: ModelInfo = ModelInfo {
    name: "test-ks",
    title: "test kinematic single track",
    states: &[
        Channel { name: "x", unit: "m", description: "" },
        Channel { name: "y", unit: "m", description: "" },
        Channel { name: "steer", unit: "rad", description: "" },
        Channel { name: "v", unit: "m/s", description: "" },
        Channel { name: "yaw", unit: "rad", description: "" },
    ],
    inputs: &[
        Channel { name: "steer_rate", unit: "rad/s", description: "" },
        Channel { name: "accel", unit: "m/s^2", description: "" },
    ],
    input_roles: &[InputRole::SteerRate, InputRole::LongitudinalAccel],
    reference_point: "rear axle",
    source: "test",
    standstill: "",
};

impl VehicleModel for Kinematic {
    type State = [f64; 5];
    type Input = [f64; 2];
    fn info(&self) -> &'static ModelInfo {
        &INFO
    }
    fn derivative(&self, x: &[f64; 5], u: &[f64; 2]) -> [f64; 5] {
        [x[3] * x[4].cos(), x[3] * x[4].sin(), u[0], u[1], x[3] * x[2].tan() / self.l]
    }
    fn outputs(&self, x: &[f64; 5], u: &[f64; 2]) -> StandardOutputs {
        let r = x[3] * x[2].tan() / self.l;
        StandardOutputs {
            cg_x: x[0] + self.b * x[4].cos(),
            cg_y: x[1] + self.b * x[4].sin(),
            yaw: x[4],
            speed: x[3],
            yaw_rate: r,
            long_accel: u[1],
            lat_accel: x[3] * r,
            steer: x[2],
            slip_angle: 0.0,
            hitch_angle: None,
        }
    }
}

impl WheelLoads for Kinematic {}

const M: Kinematic = Kinematic { l: 2.5, b: 1.3 };

fn spec(control: Control, duration: f64, method: Method) -> RunSpec {
    RunSpec {
        solver: SolverSettings {
            method,
            step: 0.001,
            record_every: 10,
            rtol: 1e-9,
            atol: 1e-11,
            ..SolverSettings::default()
        },
        duration,
        stop: StopEvents::default(),
        control,
        footprint: None,
    }
}

#[test]
fn constant_steer_traces_the_exact_circle_with_every_integrator() {
    // δ = atan(L/R) at constant v: the rear axle runs on a circle of radius R.
    let (r, v) = (20.0, 10.0);
    let d = (M.l / r).atan();
    for (method, tol) in [(Method::Rk4, 1e-9), (Method::Dopri5, 1e-6), (Method::Euler, 0.5)] {
        let run =
            simulate(&M, [0.0, 0.0, d, v, 0.0], &spec(Control::Raw(vec![0.0, 0.0]), 3.05, method), 9.81)
                .unwrap();
        let last = run.rows.last().unwrap();
        let phi = v * 3.05 / r;
        assert_eq!(last[0], 3.05, "last row at the end time");
        assert!((last[1] - r * phi.sin()).abs() < tol, "{method:?} x {}", last[1]);
        assert!((last[2] - r * (1.0 - phi.cos())).abs() < tol, "{method:?} y {}", last[2]);
        let yr = run.column("yaw_rate_out").unwrap();
        assert!((last[yr] - v / r).abs() < 1e-12);
    }
}

/// The path-following driver for the kinematic test model, aiming at `target_speed` [m/s].
fn driver_for(target_speed: f64) -> PurePursuit {
    PurePursuit {
        wheelbase: M.l,
        cg_to_rear_axle: M.b,
        lookahead_time: 0.5,
        lookahead_min: 4.0,
        max_steer: 0.6,
        target_speed,
        speed_gain: 1.0,
        max_accel: 3.0,
        max_brake: 8.0,
    }
}

#[test]
fn the_plain_loop_and_the_event_loop_step_identically() {
    // A run without stop events takes the plain fixed-step loop; asking for an event that never
    // fires (speed zero while driving on) takes the general one. Same steps, same rows, same
    // summary, bit for bit, with raw, open-loop and closed-loop control (the driver keeps a
    // search hint between calls, so its calls must come in the same order too).
    let steer = Signal::Step { start: 0.1, amplitude: 0.05, rise_time: 0.2 };
    let driver = driver_for(6.0);
    let course = Course::path_only("circle", Path::circle(30.0, true, 4000).unwrap());
    for control in [
        Control::Raw(vec![0.01, 0.5]),
        Control::OpenLoop { steer: Some(steer), accel: None },
        Control::Driver { driver, course: Box::new(course) },
    ] {
        for method in [Method::Rk4, Method::Euler] {
            let plain = spec(control.clone(), 2.345, method);
            let mut watched = plain.clone();
            watched.stop.speed_zero = true;
            let x0 = [0.0, 0.0, 0.0, 5.0, 0.0];
            let (a, b) = (simulate(&M, x0, &plain, 9.81).unwrap(), simulate(&M, x0, &watched, 9.81).unwrap());
            assert_eq!(a.summary.stop_reason, StopReason::Duration);
            assert_eq!(b.summary.stop_reason, StopReason::Duration);
            assert_eq!(a.rows, b.rows, "{method:?} {control:?}");
            assert_eq!(a.summary, b.summary, "{method:?} {control:?}");
            assert_eq!(a.summary.steps, 2345);
            assert_eq!(a.rows.last().unwrap()[0], 2.345);
        }
    }
}

#[test]
fn recording_grid_starts_at_zero_and_ends_at_the_duration() {
    for method in [Method::Rk4, Method::Dopri5] {
        let run =
            simulate(&M, [0.0, 0.0, 0.0, 5.0, 0.0], &spec(Control::Raw(vec![0.0, 0.0]), 1.234, method), 9.81)
                .unwrap();
        let t: Vec<f64> = run.rows.iter().map(|r| r[0]).collect();
        assert_eq!(t[0], 0.0);
        assert_eq!(*t.last().unwrap(), 1.234);
        assert_eq!(t.len(), 125, "{method:?}: 0, 0.01, …, 1.23, 1.234");
        assert!(t.windows(2).all(|w| w[1] > w[0]));
        assert_eq!(run.columns[..6], ["t", "x", "y", "steer", "v", "yaw"]);
        assert_eq!(run.columns[6..8], ["u_steer_rate", "u_accel"]);
        assert_eq!(run.columns.len(), run.rows[0].len());
    }
}

#[test]
fn braking_to_rest_stops_at_the_closed_form_time_and_distance() {
    // v = v0 − a t: stops at t = v0/a after v0²/(2a).
    let (v0, a) = (20.0, 6.0);
    for method in [Method::Rk4, Method::Dopri5] {
        let mut s = spec(
            Control::OpenLoop { steer: None, accel: Some(Signal::Constant { value: -a }) },
            10.0,
            method,
        );
        s.stop.speed_zero = true;
        let run = simulate(&M, [0.0, 0.0, 0.0, v0, 0.0], &s, 9.81).unwrap();
        assert_eq!(run.summary.stop_reason, StopReason::SpeedZero);
        let last = run.rows.last().unwrap();
        assert!((last[0] - v0 / a).abs() < 1e-8, "{method:?} {}", last[0]);
        assert!((last[1] - v0 * v0 / (2.0 * a)).abs() < 1e-6, "{method:?} {}", last[1]);
    }
}

#[test]
fn open_loop_steer_rate_input_tracks_the_maneuver() {
    let sig = Signal::fmvss126(0.2, 0.05);
    let s = spec(Control::OpenLoop { steer: Some(sig.clone()), accel: None }, 2.5, Method::Rk4);
    let run = simulate(&M, [0.0, 0.0, 0.0, 15.0, 0.0], &s, 9.81).unwrap();
    let ci = run.column("steer").unwrap();
    for r in &run.rows {
        assert!((r[ci] - sig.value(r[0])).abs() < 2e-3, "t {} steer {} vs {}", r[0], r[ci], sig.value(r[0]));
    }
}

#[test]
fn driver_on_a_circle_settles_at_yaw_rate_v_over_r() {
    let (r, v) = (30.0, 12.0);
    let driver = driver_for(v);
    let course = Course::path_only("circle", Path::circle(r, true, 4000).unwrap());
    let mut s = spec(Control::Driver { driver, course: Box::new(course) }, 20.0, Method::Dopri5);
    s.solver.rtol = 1e-6;
    s.solver.atol = 1e-8;
    let run = simulate(&M, [-M.b, 0.0, 0.0, v, 0.0], &s, 9.81).unwrap();
    let last = run.rows.last().unwrap();
    let yr = run.column("yaw_rate_out").unwrap();
    // The rear axle tracks the circle of radius R (pure pursuit aims from the rear axle); the yaw
    // rate of a rigid body on it is v_rear / R.
    assert!((last[yr] - v / r).abs() < 0.01 * v / r, "yaw rate {} vs {}", last[yr], v / r);
    // The CG then runs on radius √(R² + b²): its lateral distance from the path is about b²/(2R).
    assert!(run.summary.max_path_error_m.unwrap() < 0.2 + M.b * M.b / (2.0 * r));
}

#[test]
fn cone_hit_stops_the_run_with_the_body_over_a_cone() {
    // Steering left from the entry lane's centre: the body must reach the lane's left cones.
    use crate::sim::course::{Footprint, Iso3888};
    let course = Course::iso3888(Iso3888::Part2, 1.6, 0.0).unwrap();
    let fp = Footprint { length: 4.4, width: 1.6, centre_ahead: 0.0 };
    for method in [Method::Rk4, Method::Dopri5] {
        let driver = PurePursuit {
            wheelbase: M.l,
            cg_to_rear_axle: M.b,
            lookahead_time: 0.5,
            lookahead_min: 4.0,
            max_steer: 0.6,
            target_speed: 10.0,
            speed_gain: 1.0,
            max_accel: 3.0,
            max_brake: 8.0,
        };
        let mut s = spec(Control::Raw(vec![0.0, 0.0]), 5.0, method);
        s.control = Control::Driver { driver, course: Box::new(course.clone()) };
        // A driver aiming 1 m left of the course: the reference path shifted by +1 m.
        if let Control::Driver { course, .. } = &mut s.control {
            for p in &mut course.reference.points {
                p[1] += 1.0;
            }
        }
        s.stop.cone_hit = true;
        s.footprint = Some(fp);
        let run = simulate(&M, [-M.b, 1.0, 0.0, 10.0, 0.0], &s, 9.81).unwrap();
        assert_eq!(run.summary.stop_reason, StopReason::ConeHit, "{method:?}");
        assert!(run.summary.cones_hit >= 1);
        let last = run.rows.last().unwrap();
        assert!(last[0] < 5.0);
        // At the stop time the footprint touches a cone that is marked hit.
        let c = run.course.as_ref().unwrap();
        let (x, y, yaw) = (
            last[run.column("cg_x").unwrap()],
            last[run.column("cg_y").unwrap()],
            last[run.column("heading").unwrap()],
        );
        let mut probe = c.clone();
        for k in &mut probe.cones {
            k.hit = false;
        }
        assert!(probe.mark_hits(x, y, yaw, fp) >= 1, "{method:?}: no cone under the body at the stop");
    }
}

/// ẏ = y² (Riccati): y(t) = y₀/(1 − y₀ t) is finite before t* = 1/y₀ and blows up there; the
/// second state, `calm`, stays constant.
struct Riccati;

static RICCATI: ModelInfo = ModelInfo {
    name: "test-riccati",
    title: "finite-time blow-up",
    states: &[
        Channel { name: "calm", unit: "m", description: "" },
        Channel { name: "wild", unit: "m/s", description: "" },
    ],
    inputs: &[Channel { name: "unused", unit: "-", description: "" }],
    input_roles: &[InputRole::Force],
    reference_point: "none",
    source: "test",
    standstill: "",
};

impl VehicleModel for Riccati {
    type State = [f64; 2];
    type Input = [f64; 1];
    fn info(&self) -> &'static ModelInfo {
        &RICCATI
    }
    fn derivative(&self, x: &[f64; 2], _u: &[f64; 1]) -> [f64; 2] {
        [0.0, x[1] * x[1]]
    }
    fn outputs(&self, x: &[f64; 2], _u: &[f64; 1]) -> StandardOutputs {
        StandardOutputs {
            cg_x: x[0],
            cg_y: 0.0,
            yaw: 0.0,
            speed: 1.0,
            yaw_rate: 0.0,
            long_accel: 0.0,
            lat_accel: 0.0,
            steer: 0.0,
            slip_angle: 0.0,
            hitch_angle: None,
        }
    }
}

impl WheelLoads for Riccati {}

#[test]
fn a_blow_up_stops_with_the_state_name_near_the_closed_form_time() {
    // y₀ = 2: blow-up at t* = 0.5 s. RK4 tracks the exact solution until shortly before t*; the
    // run must end with NonFinite naming `wild`, keep the finite rows before it, and write no
    // NaN rows.
    // Both fixed-step loops: without stop events (the plain loop) and with one that never fires.
    for (method, watch_speed) in [(Method::Rk4, false), (Method::Euler, false), (Method::Rk4, true)] {
        let mut s = spec(Control::Raw(vec![0.0]), 2.0, method);
        s.stop.speed_zero = watch_speed;
        let diverged = simulate(&Riccati, [1.0, 2.0], &s, 9.81).unwrap_err();
        let SimError::Diverged(d) = &diverged else {
            panic!("{method:?}: expected Diverged, got {diverged:?}")
        };
        // The kept rows: finite, before the fault, and (RK4, well before t*) on the closed form
        // y = y₀ / (1 − y₀ t).
        assert!(d.partial.rows.len() > 10);
        assert_eq!(d.partial.summary.stop_reason, StopReason::NumericalFault);
        for r in &d.partial.rows {
            assert!(r.iter().all(|v| v.is_finite()), "{r:?}");
            assert!(r[0] < d.time);
            if method == Method::Rk4 && r[0] <= 0.4 {
                let exact = 2.0 / (1.0 - 2.0 * r[0]);
                assert!((r[2] - exact).abs() < 1e-6 * exact, "t = {}: {} vs {exact}", r[0], r[2]);
            }
        }
        let err = d.fault.clone();
        match &err {
            SimError::NonFinite { model, time, state, count, total, last_time, lift_time, .. } => {
                assert_eq!((*model, *state, *count, *total), ("test-riccati", "wild", 1, 2), "{err}");
                assert!(*time > 0.45 && *time < 0.6, "{method:?}: blow-up at {time} s, t* = 0.5 s");
                assert!((*time - *last_time - 0.001).abs() < 1e-12);
                // Every finite step is counted, in either loop.
                assert_eq!(d.partial.summary.steps, (*last_time / 0.001).round() as usize, "{method:?}");
                assert_eq!(*lift_time, None);
            }
            other => panic!("{method:?}: expected NonFinite, got {other:?}"),
        }
        let text = err.to_string();
        assert!(text.contains("`wild`") && text.contains("wild = "), "{text}");
    }
}

/// The summary's peaks, distance and final values recomputed from the recorded table, by column
/// name: the oracle of the summary tallied while recording.
fn summary_from_rows(run: &Recorded) -> [f64; 5] {
    let col = |name: &str| run.column(name).unwrap();
    let (x, y, ay, r, v) = (col("cg_x"), col("cg_y"), col("lat_accel"), col("yaw_rate_out"), col("speed"));
    let peak = |i: usize| run.rows.iter().map(|row| row[i].abs()).fold(0.0, f64::max);
    let distance = run.rows.windows(2).map(|w| (w[1][x] - w[0][x]).hypot(w[1][y] - w[0][y])).sum::<f64>();
    let last = run.rows.last().unwrap();
    [peak(ay), peak(r), distance, last[0], last[v]]
}

#[test]
fn the_summary_tallied_while_recording_is_the_summary_of_the_rows() {
    // A driver run on a circle (path errors) with every integrator, and open-loop steering.
    let course = Course::path_only("circle", Path::circle(30.0, true, 4000).unwrap());
    let steer = Signal::Step { start: 0.1, amplitude: 0.05, rise_time: 0.2 };
    for method in [Method::Euler, Method::Rk4, Method::Dopri5] {
        for control in [
            Control::Driver { driver: driver_for(8.0), course: Box::new(course.clone()) },
            Control::OpenLoop { steer: Some(steer.clone()), accel: None },
        ] {
            let run = simulate(&M, [-M.b, 0.0, 0.0, 8.0, 0.0], &spec(control, 4.0, method), 9.81).unwrap();
            let [ay, r, distance, t, v] = summary_from_rows(&run);
            let s = &run.summary;
            assert_eq!(
                [s.peak_lat_accel_mps2, s.peak_yaw_rate_radps, s.end_time_s, s.final_speed_mps],
                [ay, r, t, v]
            );
            assert!(
                (distance - s.distance_m).abs() < 1e-12 * distance,
                "{method}: {distance} vs {}",
                s.distance_m
            );
            // At 8 m/s for 4 s the CG travels about 32 m: the distance is the path's, not zero.
            assert!((distance - 32.0).abs() < 0.5, "{method}: {distance}");
            let steer_col = run.column("steer_angle").unwrap();
            let last = run.rows.last().unwrap();
            assert_eq!(
                run.summary.yaw_rate_gain_per_s,
                Some(last[run.column("yaw_rate_out").unwrap()] / last[steer_col])
            );
            if run.course.is_some() {
                let (max, rms) =
                    (run.summary.max_path_error_m.unwrap(), run.summary.rms_path_error_m.unwrap());
                assert!(max >= rms && rms > 0.0, "{method}: max {max}, rms {rms}");
            }
        }
    }
    // A run that stops on a numerical fault: the summary is of the rows it keeps.
    let diverged = simulate(&Riccati, [1.0, 2.0], &spec(Control::Raw(vec![0.0]), 2.0, Method::Rk4), 9.81);
    let Err(SimError::Diverged(d)) = diverged else { panic!("expected Diverged") };
    let last = d.partial.rows.last().unwrap();
    assert_eq!(d.partial.summary.end_time_s, last[0]);
    assert_eq!(d.partial.summary.final_speed_mps, last[d.partial.column("speed").unwrap()]);
}

#[test]
fn held_inputs_change_between_steps_never_within_one() {
    // δ' = u₀ and v' = u₁ with each row held over its step: steer and speed are the exact sums
    // Σ u h (RK4 integrates a constant rate exactly), which a row that changed within a step (at
    // RK4's stage t + h) would miss by u's jump times h/6 at every switch.
    let h = 0.001;
    let n = 500;
    let rows: Vec<Vec<f64>> =
        (0..n).map(|k| vec![if k % 7 < 3 { 0.2 } else { -0.1 }, if k < 250 { 1.0 } else { -0.5 }]).collect();
    let mut s = spec(Control::Held(rows.clone()), n as f64 * h, Method::Rk4);
    s.solver.record_every = 1;
    let run = simulate(&M, [0.0, 0.0, 0.0, 10.0, 0.0], &s, 9.81).unwrap();
    assert_eq!(run.rows.len(), n + 1);
    let (mut steer, mut v) = (0.0, 10.0);
    let (us, ua) = (run.column("u_steer_rate").unwrap(), run.column("u_accel").unwrap());
    for (k, row) in rows.iter().enumerate() {
        // The row recorded at t_k is the one held from t_k.
        assert_eq!((run.rows[k][us], run.rows[k][ua]), (row[0], row[1]), "row {k}");
        steer += row[0] * h;
        v += row[1] * h;
        assert!((run.rows[k + 1][3] - steer).abs() < 1e-13, "steer at step {k}");
        assert!((run.rows[k + 1][4] - v).abs() < 1e-12, "speed at step {k}");
    }
    // Rows that are all the same are the constant raw input, bit for bit.
    let same = spec(Control::Held(vec![vec![0.01, 0.5]; 2000]), 1.0, Method::Rk4);
    let raw = spec(Control::Raw(vec![0.01, 0.5]), 1.0, Method::Rk4);
    let x0 = [0.0, 0.0, 0.0, 5.0, 0.0];
    assert_eq!(simulate(&M, x0, &same, 9.81).unwrap().rows, simulate(&M, x0, &raw, 9.81).unwrap().rows);
}

#[test]
fn held_inputs_need_a_fixed_step_and_a_row_per_step() {
    let x0 = [0.0, 0.0, 0.0, 5.0, 0.0];
    let err = |s: RunSpec| simulate(&M, x0, &s, 9.81).unwrap_err().to_string();
    let e = err(spec(Control::Held(vec![vec![0.0, 0.0]; 2000]), 1.0, Method::Dopri5));
    assert!(e.contains("fixed-step method"), "{e}");
    let e = err(spec(Control::Held(vec![vec![0.0, 0.0]; 999]), 1.0, Method::Rk4));
    assert!(e.contains("999 rows for a run of 1000 steps"), "{e}");
    let e = err(spec(Control::Held(vec![vec![0.0]; 1000]), 1.0, Method::Euler));
    assert!(e.contains("row 0 has 1 values, expected 2 (steer_rate, accel)"), "{e}");
    let mut s = spec(Control::Held(vec![vec![0.0, 0.0]; 1000]), 1.0, Method::Rk4);
    s.stop.speed_zero = true;
    assert!(err(s).contains("stop events"));
}

/// [`Riccati`] whose lateral acceleration is `wild`²: it overflows a step or more before the
/// state does, so a run ends with rows whose outputs are non-finite while the state is finite.
struct LoudRiccati;

impl VehicleModel for LoudRiccati {
    type State = [f64; 2];
    type Input = [f64; 1];
    fn info(&self) -> &'static ModelInfo {
        &RICCATI
    }
    fn derivative(&self, x: &[f64; 2], u: &[f64; 1]) -> [f64; 2] {
        Riccati.derivative(x, u)
    }
    fn outputs(&self, x: &[f64; 2], u: &[f64; 1]) -> StandardOutputs {
        StandardOutputs { lat_accel: x[1] * x[1], ..Riccati.outputs(x, u) }
    }
}

impl WheelLoads for LoudRiccati {}

/// Runs `spec` keeping every row and keeping the last only, and checks that the second is the
/// first with its table cut to the last row: the same summary (compared through `Debug` as well,
/// which tells −0 from 0 and prints every digit), the same course, the same error. Returns the
/// full run's outcome.
fn check_last_row_run<M: WheelLoads>(
    model: &M,
    x0: M::State,
    spec: &RunSpec,
    what: &str,
) -> Result<Recorded, SimError> {
    let all = simulate(model, x0, spec, 9.81);
    let last = simulate_keeping(model, x0, spec, 9.81, Rows::Last);
    let cut = |r: &Recorded| Recorded { rows: r.rows.last().cloned().into_iter().collect(), ..r.clone() };
    match (&all, &last) {
        (Ok(a), Ok(b)) => {
            assert_eq!(b, &cut(a), "{what}");
            assert_eq!(format!("{:?}", a.summary), format!("{:?}", b.summary), "{what}");
            assert_eq!(b.rows.len(), 1, "{what}");
        }
        (Err(SimError::Diverged(a)), Err(SimError::Diverged(b))) => {
            assert_eq!((&a.message, a.time, &a.fault), (&b.message, b.time, &b.fault), "{what}");
            assert_eq!(b.partial, cut(&a.partial), "{what}");
            assert_eq!(format!("{:?}", a.partial.summary), format!("{:?}", b.partial.summary), "{what}");
        }
        (a, b) => assert_eq!(a.as_ref().err(), b.as_ref().err(), "{what}"),
    }
    all
}

#[test]
fn a_run_keeping_its_last_row_has_the_summary_of_the_full_run() {
    use crate::sim::course::{Footprint, Iso3888};
    let circle = Course::path_only("circle", Path::circle(30.0, true, 400).unwrap());
    let iso = Course::iso3888(Iso3888::Part2, 1.6, 0.0).unwrap();
    let footprint = Footprint { length: 4.4, width: 1.6, centre_ahead: 0.0 };
    let steer = Signal::Step { start: 0.1, amplitude: 0.05, rise_time: 0.2 };
    let brake = Control::OpenLoop { steer: None, accel: Some(Signal::Constant { value: -6.0 }) };
    let mut reasons = Vec::new();
    // Rows at every step and at every 7th (DOPRI5: every 1 and 7 ms on its dense output).
    for (method, record_every) in
        [(Method::Euler, 1), (Method::Rk4, 7), (Method::Dopri5, 1), (Method::Dopri5, 7)]
    {
        let mut cases = vec![
            ("raw", spec(Control::Raw(vec![0.01, 0.5]), 2.345, method)),
            ("open loop", spec(Control::OpenLoop { steer: Some(steer.clone()), accel: None }, 2.0, method)),
            (
                "driver on a circle",
                spec(
                    Control::Driver { driver: driver_for(8.0), course: Box::new(circle.clone()) },
                    1.5,
                    method,
                ),
            ),
        ];
        // Braking to rest: the speed-zero event ends the run between output times.
        let mut s = spec(brake.clone(), 10.0, method);
        s.stop.speed_zero = true;
        cases.push(("braking to rest", s));
        // The lane change aimed 1 m left: cones hit, with and without the cone-hit stop.
        let mut s =
            spec(Control::Driver { driver: driver_for(10.0), course: Box::new(iso.clone()) }, 3.0, method);
        if let Control::Driver { course, .. } = &mut s.control {
            course.reference.points.iter_mut().for_each(|p| p[1] += 1.0);
        }
        s.footprint = Some(footprint);
        cases.push(("cones counted", s.clone()));
        s.stop.cone_hit = true;
        cases.push(("cone-hit stop", s));
        for (what, mut s) in cases {
            s.solver.record_every = record_every;
            let x0 = [-M.b, if what.starts_with("cone") { 1.0 } else { 0.0 }, 0.0, 8.0, 0.0];
            let what = format!("{what}, {method}, every {record_every}");
            let run = check_last_row_run(&M, x0, &s, &what).unwrap();
            reasons.push(run.summary.stop_reason);
            if what.starts_with("cone") {
                assert!(run.summary.cones_hit > 0, "{what}");
            }
        }
    }
    for r in [StopReason::Duration, StopReason::SpeedZero, StopReason::ConeHit] {
        assert!(reasons.contains(&r), "no run stopped by {r}");
    }
    // Faults: in the plain loop and the event loop, and with outputs that overflow before the
    // state does (the kept rows then end before the last finite state).
    let mut outputs_overflowed = false;
    for (method, watch_speed) in [(Method::Euler, false), (Method::Rk4, false), (Method::Rk4, true)] {
        let mut s = spec(Control::Raw(vec![0.0]), 2.0, method);
        s.stop.speed_zero = watch_speed;
        s.solver.record_every = 1;
        let what = format!("riccati, {method}, speed watch {watch_speed}");
        assert!(matches!(check_last_row_run(&Riccati, [1.0, 2.0], &s, &what), Err(SimError::Diverged(_))));
        let Err(SimError::Diverged(d)) = check_last_row_run(&LoudRiccati, [1.0, 2.0], &s, &what) else {
            panic!("{what}: expected Diverged")
        };
        let SimError::NonFinite { last_time, .. } = d.fault else { panic!("{what}: {:?}", d.fault) };
        outputs_overflowed |= d.partial.rows.last().unwrap()[0] < last_time;
    }
    assert!(outputs_overflowed, "no run had a finite state with non-finite outputs");
}

#[test]
fn real_models_keeping_their_last_row_have_the_summaries_of_their_full_runs() {
    // The shipped scenarios (driver, cones, maneuvers, DOPRI5, a trailer), `mb` in the sine with
    // dwell stopping where a wheel lifts and, without the stop, blowing up after it, and `rigid6`
    // (Euler angles in its rows).
    use crate::sim::job::{initial_state, load_scenario};
    use crate::sim::scenario::Initial;
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/scenarios");
    let units = crate::UnitContext::default();
    let mut stops = Vec::new();
    let mut cases = Vec::new();
    for name in ["iso3888-2-lane-change", "step-steer", "straight-line-braking", "tractor-semitrailer-turn"] {
        cases.push((name.to_string(), load_scenario(&dir.join(format!("{name}.toml")), &units).unwrap()));
    }
    let (vehicle, mut mb) = load_scenario(&dir.join("sine-with-dwell.toml"), &units).unwrap();
    mb.kind = crate::models::ModelKind::Mb;
    mb.spec.duration = 3.0;
    mb.spec.solver.step = 0.002;
    cases.push(("mb blowing up".to_string(), (vehicle.clone(), mb.clone())));
    mb.spec.stop.wheel_lift = true;
    mb.spec.solver.step = 0.001;
    cases.push(("mb lifting a wheel".to_string(), (vehicle.clone(), mb.clone())));
    let mut rigid6 = mb.clone();
    rigid6.kind = crate::models::ModelKind::Rigid6;
    rigid6.spec.duration = 0.5;
    rigid6.spec.control = Control::Raw(vec![500.0, 100.0, 0.0, 0.0, 0.0, 50.0]);
    rigid6.initial = Initial::Core([0.0, 0.0, 0.0, 10.0, 0.0, 0.1, 0.0]);
    cases.push(("rigid6".to_string(), (vehicle, rigid6)));
    for (what, (vehicle, p)) in &cases {
        crate::with_model!(p.kind, vehicle, |mut model| {
            model.configure(&p.spec.solver.model_options());
            let x0 = initial_state(&model, &p.initial).unwrap();
            let run = check_last_row_run(&model, x0, &p.spec, what);
            stops.push(match &run {
                Ok(r) => r.summary.stop_reason,
                Err(SimError::Diverged(d)) => d.partial.summary.stop_reason,
                Err(e) => panic!("{what}: {e}"),
            });
        })
        .unwrap();
    }
    assert!(stops.contains(&StopReason::WheelLift), "{stops:?}");
    assert!(stops.contains(&StopReason::NumericalFault), "{stops:?}");
}
