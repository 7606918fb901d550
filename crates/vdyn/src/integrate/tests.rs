//! Integrator tests against ODEs with exact solutions: measured convergence orders, tolerance
//! control, dense output and event location.

use super::*;

/// Harmonic oscillator ẍ = −x, x(0) = 1, ẋ(0) = 0: x = cos t, ẋ = −sin t.
fn oscillator(_t: f64, y: &[f64; 2]) -> [f64; 2] {
    [y[1], -y[0]]
}

/// Non-autonomous, nonlinear: ẏ = −2 t y², y(0) = 1: y = 1/(1 + t²).
fn riccati(t: f64, y: &[f64; 1]) -> [f64; 1] {
    [-2.0 * t * y[0] * y[0]]
}

fn exact_osc(t: f64) -> [f64; 2] {
    [t.cos(), -t.sin()]
}

fn err2(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

/// Observed order log2(e(h)/e(h/2)) for the fixed-step methods on the oscillator to t = 2.
fn fixed_order(method: FixedStep, h: f64) -> f64 {
    let e = |h: f64| {
        let y = integrate_fixed(&mut oscillator, 0.0, [1.0, 0.0], 2.0, h, method);
        err2(&y, &exact_osc(2.0))
    };
    (e(h) / e(h / 2.0)).log2()
}

fn dopri_fixed(h: f64, t_end: f64) -> Dopri5<[f64; 1]> {
    // Huge tolerances and max_step = h turn the controller off: every step has length h.
    let s = Dopri5Settings { rtol: 1e10, atol: 1e10, max_step: h, first_step: Some(h), ..Default::default() };
    let mut d = Dopri5::new(&mut riccati, 0.0, [1.0], s).unwrap();
    d.advance_to(&mut riccati, t_end).unwrap();
    d
}

#[test]
fn euler_converges_with_order_one() {
    let p = fixed_order(FixedStep::Euler, 0.01);
    assert!((p - 1.0).abs() < 0.05, "observed order {p}");
}

#[test]
fn rk4_converges_with_order_four() {
    let p = fixed_order(FixedStep::Rk4, 0.05);
    assert!((p - 4.0).abs() < 0.1, "observed order {p}");
}

#[test]
fn dopri5_converges_with_order_five() {
    let exact = 1.0 / (1.0 + 4.0);
    let e = |h: f64| (dopri_fixed(h, 2.0).y()[0] - exact).abs();
    let p = (e(0.025) / e(0.0125)).log2();
    assert!((p - 5.0).abs() < 0.25, "observed order {p}");
}

#[test]
fn dopri5_dense_output_is_fourth_order_accurate_inside_a_step() {
    // The continuous extension has local error O(h^5): halving h divides it by ~32.
    let e = |h: f64| {
        let d = dopri_fixed(h, 1.0 + h);
        let t = d.t_prev() + 0.37 * h;
        (d.dense(t)[0] - 1.0 / (1.0 + t * t)).abs()
    };
    let p = (e(0.1) / e(0.05)).log2();
    assert!(p > 4.5, "observed local order {p}");
}

#[test]
fn dopri5_meets_tight_tolerance_against_exact_solution() {
    let s = Dopri5Settings { rtol: 1e-9, atol: 1e-12, ..Default::default() };
    let mut d = Dopri5::new(&mut oscillator, 0.0, [1.0, 0.0], s).unwrap();
    let y = d.advance_to(&mut oscillator, 20.0).unwrap();
    assert!(err2(&y, &exact_osc(20.0)) < 1e-6, "{y:?}");
    assert_eq!(d.t(), 20.0, "lands exactly on the end time");
    // Dense output between internal steps agrees with the exact solution as well.
    let s = Dopri5Settings { rtol: 1e-8, atol: 1e-10, ..Default::default() };
    let mut d = Dopri5::new(&mut oscillator, 0.0, [1.0, 0.0], s).unwrap();
    let mut worst: f64 = 0.0;
    while d.t() < 10.0 {
        d.step(&mut oscillator, 10.0).unwrap();
        let tm = 0.5 * (d.t_prev() + d.t());
        worst = worst.max(err2(&d.dense(tm), &exact_osc(tm)));
    }
    assert!(worst < 1e-6, "dense error {worst}");
}

#[test]
fn dopri5_work_falls_with_looser_tolerance() {
    let steps = |rtol: f64| {
        let s = Dopri5Settings { rtol, atol: rtol * 1e-3, ..Default::default() };
        let mut d = Dopri5::new(&mut oscillator, 0.0, [1.0, 0.0], s).unwrap();
        d.advance_to(&mut oscillator, 10.0).unwrap();
        (d.accepted, err2(d.y(), &exact_osc(10.0)))
    };
    let (n_tight, e_tight) = steps(1e-10);
    let (n_loose, e_loose) = steps(1e-4);
    assert!(n_tight > 3 * n_loose, "{n_tight} vs {n_loose}");
    assert!(e_tight < e_loose);
    assert!(e_loose < 1e-2);
}

#[test]
fn dopri5_reports_blow_up() {
    // ẏ = y², y(0) = 1 blows up at t = 1.
    let mut f = |_t: f64, y: &[f64; 1]| [y[0] * y[0]];
    let mut d = Dopri5::new(&mut f, 0.0, [1.0], Dopri5Settings::default()).unwrap();
    assert!(d.advance_to(&mut f, 2.0).is_err());
    assert!(d.t() < 1.001, "stopped at {}", d.t());
}

#[test]
fn invalid_settings_are_errors() {
    let s = Dopri5Settings { rtol: -1.0, ..Default::default() };
    assert!(matches!(
        Dopri5::new(&mut oscillator, 0.0, [1.0, 0.0], s),
        Err(IntegrateError::InvalidSetting { name: "rtol", .. })
    ));
}

#[test]
fn event_location_finds_half_life() {
    // ẏ = −y, event y = 1/2 at t = ln 2.
    let mut f = |_t: f64, y: &[f64; 1]| [-y[0]];
    let s = Dopri5Settings { rtol: 1e-8, atol: 1e-10, ..Default::default() };
    let mut d = Dopri5::new(&mut f, 0.0, [1.0], s).unwrap();
    let g = |_t: f64, y: &[f64; 1]| y[0] - 0.5;
    let mut found = None;
    while d.t() < 5.0 {
        let (t0, y0) = (d.t(), *d.y());
        d.step(&mut f, 5.0).unwrap();
        let (g0, g1) = (g(t0, &y0), g(d.t(), d.y()));
        if g0 > 0.0 && g1 <= 0.0 {
            found = Some(locate_event(|t| d.dense(t), g, (t0, g0), (d.t(), g1), 1e-12));
            break;
        }
    }
    let t = found.unwrap();
    assert!((t - std::f64::consts::LN_2).abs() < 1e-8, "{t}");
}

#[test]
fn hermite_reproduces_cubics_exactly() {
    // y = t³ − 2t, ẏ = 3t² − 2 on [0.5, 1.5].
    let y = |t: f64| [t * t * t - 2.0 * t];
    let d = |t: f64| [3.0 * t * t - 2.0];
    let v = hermite(0.5, &y(0.5), &d(0.5), 1.5, &y(1.5), &d(1.5), 1.1);
    assert!((v[0] - y(1.1)[0]).abs() < 1e-14);
}

#[test]
fn fixed_steps_land_on_end_time() {
    assert_eq!(fixed_step_count(1.0, 0.1), 10);
    assert_eq!(fixed_step_count(1.05, 0.1), 11);
    assert_eq!(fixed_step_count(0.0, 0.1), 0);
}

/// Drives any stepper to its stop time, with the largest error of its interpolant against the
/// exact oscillator at the middle of every step.
fn drive(stepper: &mut impl Stepper<[f64; 2]>) -> f64 {
    let mut worst: f64 = 0.0;
    while !stepper.done() {
        stepper.step(&mut oscillator).unwrap();
        let tm = 0.5 * (stepper.t_prev() + stepper.t());
        worst = worst.max(err2(&stepper.interpolate(tm), &exact_osc(tm)));
        assert_eq!(stepper.interpolate(stepper.t()), *stepper.y(), "exact at the step's end");
    }
    worst
}

#[test]
fn the_fixed_stepper_steps_as_integrate_fixed_does_bit_for_bit() {
    for method in [FixedStep::Euler, FixedStep::Rk4] {
        // 2.05 / 0.1: twenty steps of 0.1 and a last one of 0.05.
        let mut s = FixedStepper::new(&mut oscillator, method, 0.0, [1.0, 0.0], 2.05, 0.1);
        drive(&mut s);
        let plain = integrate_fixed(&mut oscillator, 0.0, [1.0, 0.0], 2.05, 0.1, method);
        assert_eq!((s.t(), *s.y(), s.steps()), (2.05, plain, 21), "{method}");
    }
}

#[test]
fn the_fixed_steppers_interpolant_converges_with_order_four() {
    // RK4's global error and the cubic Hermite interpolant's are both O(h⁴) at mid-step.
    let e = |h: f64| drive(&mut FixedStepper::new(&mut oscillator, FixedStep::Rk4, 0.0, [1.0, 0.0], 2.0, h));
    let p = (e(0.1) / e(0.05)).log2();
    assert!((p - 4.0).abs() < 0.3, "observed order {p}");
}

#[test]
fn dopri5_as_a_stepper_stops_at_its_stop_time_as_advance_to_does() {
    let s = Dopri5Settings { rtol: 1e-8, atol: 1e-10, ..Default::default() };
    let mut stepper = Dopri5::new(&mut oscillator, 0.0, [1.0, 0.0], s).unwrap().until(7.5);
    let worst = drive(&mut stepper);
    assert!(worst < 1e-6, "dense error {worst}");
    let mut d = Dopri5::new(&mut oscillator, 0.0, [1.0, 0.0], s).unwrap();
    let y = d.advance_to(&mut oscillator, 7.5).unwrap();
    assert_eq!((stepper.t(), *stepper.y(), stepper.steps()), (7.5, y, d.accepted));
    // The step limit holds through the trait as in advance_to.
    let few = Dopri5Settings { max_steps: 3, ..s };
    let mut stepper = Dopri5::new(&mut oscillator, 0.0, [1.0, 0.0], few).unwrap().until(7.5);
    let err = (0..10).find_map(|_| Stepper::step(&mut stepper, &mut oscillator).err());
    assert!(matches!(err, Some(IntegrateError::TooManySteps { max_steps: 3, .. })), "{err:?}");
}

#[test]
fn methods_read_back_their_names() {
    for m in Method::ALL {
        assert_eq!(m.to_string().parse::<Method>(), Ok(m));
        assert_eq!(serde_json::to_string(&m).unwrap(), format!("\"{m}\""));
        if let Some(fixed) = m.fixed() {
            assert_eq!(Method::from(fixed), m);
            assert_eq!(fixed.to_string().parse::<FixedStep>(), Ok(fixed));
        }
    }
    assert!(matches!("dopri5".parse::<FixedStep>(), Err(IntegrateError::UnknownMethod { .. })));
}
