//! Cross-check of our integrators against an independent solver crate (`differential-equations`,
//! dev-only): DOP853 at rtol = atol = 1e-12 on the same model right-hand sides is the reference;
//! our DOPRI5 (rtol 1e-9) and RK4 (1 ms) must agree with it to 1e-6.

#![cfg(test)]

use differential_equations::prelude::*;
use vdyn::Vehicle;
use vdyn::models::st::SingleTrack;
use vdyn::models::std_drift::SingleTrackDrift;
use vdyn::models::{StateVector, VehicleModel};
use vdyn::sim::{Control, Method, RunSpec, SolverSettings, StopEvents, WheelLoads, simulate};

struct Rhs<'a, M: VehicleModel> {
    model: &'a M,
    u: M::Input,
}

impl<M: VehicleModel<State = [f64; N]>, const N: usize> ODE<f64, [f64; N]> for Rhs<'_, M> {
    fn diff(&self, _t: f64, y: &[f64; N], dydt: &mut [f64; N]) {
        *dydt = self.model.derivative(y, &self.u);
    }
}

fn reference<M: VehicleModel<State = [f64; N]>, const N: usize>(
    m: &M,
    x0: [f64; N],
    u: M::Input,
    t: f64,
) -> [f64; N] {
    let rhs = Rhs { model: m, u };
    let sol = IVP::ode(&rhs, 0.0, t, x0)
        .method(ExplicitRungeKutta::dop853().rtol(1e-12).atol(1e-12))
        .solve()
        .unwrap();
    let (_, y) = sol.last().unwrap();
    *y
}

fn ours<M: WheelLoads>(m: &M, x0: M::State, u: &[f64], t: f64, method: Method) -> Vec<f64> {
    let spec = RunSpec {
        solver: SolverSettings {
            method,
            step: 0.001,
            record_every: 100,
            rtol: 1e-9,
            atol: 1e-11,
            ..SolverSettings::default()
        },
        duration: t,
        stop: StopEvents::default(),
        control: Control::Raw(u.to_vec()),
        footprint: None,
    };
    let run = simulate(m, x0, &spec, 9.81).unwrap();
    run.rows.last().unwrap()[1..=M::State::LEN].to_vec()
}

fn check<M: WheelLoads<State = [f64; N], Input = [f64; 2]>, const N: usize>(
    m: &M,
    x0: [f64; N],
    u: [f64; 2],
    t: f64,
) {
    let r = reference(m, x0, u, t);
    for method in [Method::Dopri5, Method::Rk4] {
        let y = ours(m, x0, &u, t, method);
        for i in 0..N {
            assert!(
                (y[i] - r[i]).abs() < 1e-6,
                "{} {method:?} component {i}: {} vs reference {}",
                m.info().name,
                y[i],
                r[i]
            );
        }
    }
}

#[test]
fn st_turn_agrees_with_dop853() {
    let v = Vehicle::preset("bmw-320i").unwrap();
    let m = SingleTrack::new(&v).unwrap();
    check(&m, [0.0, 0.0, 0.0, 20.0, 0.0, 0.0, 0.0], [0.1, 0.5], 2.0);
}

#[test]
fn std_turn_with_saturating_tyres_agrees_with_dop853() {
    let v = Vehicle::preset("bmw-320i").unwrap();
    let m = SingleTrackDrift::new(&v).unwrap();
    let x0 = m.init(&[0.0, 0.0, 0.0, 20.0, 0.0, 0.0, 0.0]).unwrap();
    check(&m, x0, [0.15, 0.0], 2.0);
}
