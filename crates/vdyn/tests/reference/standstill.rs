//! Standstill and low speed in the physical formulation (`LowSpeed::Physical`, the default), for
//! every model where the question arises: braking to rest and holding on grades, launching at
//! half a radian of steer, passing through v = 0, steering a parked car, reversing in gear.
//!
//! Oracles: the stopping distance v₀²/(2d) of a constant deceleration d (d = |a| ± g sin θ, and
//! for the models whose wheels spin d = m(|a| ± g sin θ)/(m + ΣI_w/R_w²), the brake torque
//! also spinning the wheels down); the kinematic yaw rate v tan δ / L as the bound near v = 0;
//! the kinetic-energy mass of a vehicle turning at constant steer for the launch of `std` and
//! `mb`; rest as an equilibrium. Each run goes through the engine (`vdyn::sim::simulate`) with
//! RK4, explicit Euler (1 ms) and DOPRI5.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use vdyn::Vehicle;
use vdyn::models::{Gear, ModelKind, ModelOptions, VehicleModel};
use vdyn::sim::{Control, Method, Recorded, RunSpec, SolverSettings, StopEvents, WheelLoads, simulate};
use vdyn::with_model;

const G: f64 = 9.81;

fn vehicle_for(kind: ModelKind) -> Vehicle {
    Vehicle::preset(if kind == ModelKind::Kst { "semi-trailer-truck" } else { "bmw-320i" }).unwrap()
}

fn spec(u: [f64; 2], method: Method, duration: f64) -> RunSpec {
    RunSpec {
        solver: SolverSettings {
            method,
            step: 0.001,
            record_every: 5,
            rtol: 1e-7,
            atol: 1e-9,
            ..SolverSettings::default()
        },
        duration,
        stop: StopEvents::default(),
        control: Control::Raw(u.to_vec()),
        footprint: None,
    }
}

fn run_one<M: WheelLoads>(model: &M, core: &[f64; 7], spec: &RunSpec) -> Recorded {
    let x0 = model.init(core).unwrap();
    simulate(model, x0, spec, G).unwrap()
}

/// Runs `kind` from the CommonRoad core state with options `options`.
fn run(kind: ModelKind, options: &ModelOptions, core: [f64; 7], spec: &RunSpec) -> Recorded {
    with_model!(kind, &vehicle_for(kind), |mut model| {
        model.configure(options);
        run_one(&model, &core, spec)
    })
    .unwrap()
}

fn col(r: &Recorded, name: &str) -> Vec<f64> {
    let i = r.column(name).unwrap_or_else(|| panic!("no column {name}: {:?}", r.columns));
    r.rows.iter().map(|row| row[i]).collect()
}

/// Wheel spin inertia over R_w² summed over the model's wheels [kg], and the mass [kg].
fn wheel_mass(kind: ModelKind) -> (f64, f64) {
    let v = vehicle_for(kind);
    let m = v.mass.unwrap_or(0.0);
    let wheels = match kind {
        ModelKind::Std => 2.0,
        ModelKind::Mb => 4.0,
        _ => return (0.0, m),
    };
    let mb = v.multibody.as_ref().unwrap();
    (wheels * mb.wheel_spin_inertia / v.wheel_radius.unwrap().powi(2), m)
}

/// The models to check (`VDYN_MODELS=st,std` narrows them while debugging).
fn kinds(all: &[ModelKind]) -> Vec<ModelKind> {
    match std::env::var("VDYN_MODELS") {
        Ok(list) => all.iter().copied().filter(|k| list.split(',').any(|n| n == k.name())).collect(),
        Err(_) => all.to_vec(),
    }
}

const BRAKING: [ModelKind; 7] = [
    ModelKind::Pm,
    ModelKind::Ks,
    ModelKind::Kst,
    ModelKind::St,
    ModelKind::Stn,
    ModelKind::Std,
    ModelKind::Mb,
];

#[test]
fn braking_stops_at_the_closed_form_distance_and_holds_on_grades() {
    let (v0, a) = (20.0, 8.0);
    for kind in kinds(&BRAKING) {
        let (wheels, m) = wheel_mass(kind);
        for grade in [0.0, 0.1f64.atan(), -(0.1f64.atan())] {
            let methods: &[Method] =
                if grade == 0.0 { &[Method::Rk4, Method::Euler, Method::Dopri5] } else { &[Method::Rk4] };
            for &method in methods {
                let options = ModelOptions::default().with_grade(grade);
                // pm's input is in earth axes: braking along −x against the +x velocity.
                let u = if kind == ModelKind::Pm { [-a, 0.0] } else { [0.0, -a] };
                let r = run(kind, &options, [0.0, 0.0, 0.0, v0, 0.0, 0.0, 0.0], &spec(u, method, 8.5));
                let (t, x, v, yaw) = (col(&r, "t"), col(&r, "cg_x"), col(&r, "speed"), col(&r, "heading"));
                let d = m.max(1.0) * (a + G * grade.sin()) / (m.max(1.0) + wheels);
                let want = v0 * v0 / (2.0 * d);
                let stop =
                    v.iter().position(|s| s.abs() < 1e-3).unwrap_or_else(|| panic!("{kind} never stops"));
                let label = format!("{kind} grade {grade:.4} {method:?}");
                assert!(t[stop] < 3.3, "{label}: stopped at {} s", t[stop]);
                assert!(*t.last().unwrap() - t[stop] >= 5.0, "{label}");
                let travelled = x.last().unwrap() - x[0];
                assert!(
                    (travelled - want).abs() < 0.01 * want,
                    "{label}: {travelled} m, closed form {want} m"
                );
                for i in stop..t.len() {
                    assert!(v[i].abs() < 1e-3, "{label}: |v| = {} at {} s", v[i], t[i]);
                }
                assert!(v.iter().all(|s| *s > -1e-3), "{label}: reverses");
                let turn = yaw[stop..].iter().map(|y| (y - yaw[stop]).abs()).fold(0.0, f64::max);
                assert!(turn < 0.1f64.to_radians(), "{label}: heading changed by {turn} rad");
            }
        }
    }
}

#[test]
fn launch_at_half_a_radian_moves_off_at_once_and_follows_the_longitudinal_law() {
    let (steer, a) = (0.5f64, 2.0);
    for kind in
        kinds(&[ModelKind::Ks, ModelKind::Kst, ModelKind::St, ModelKind::Stn, ModelKind::Std, ModelKind::Mb])
    {
        let vehicle = vehicle_for(kind);
        let (l, lr) = (vehicle.wheelbase(), vehicle.cg_to_rear_axle);
        let mu_g = vehicle.tire.as_ref().map_or(vehicle.longitudinal.max_accel, |t| t.p_dy1 * G);
        for method in [Method::Rk4, Method::Euler, Method::Dopri5] {
            let r = run(
                kind,
                &ModelOptions::default(),
                [0.0, 0.0, steer, 0.0, 0.0, 0.0, 0.0],
                &spec([0.0, a], method, 1.5),
            );
            let (t, v, yaw_rate, a_y) =
                (col(&r, "t"), col(&r, "speed"), col(&r, "yaw_rate_out"), col(&r, "lat_accel"));
            let label = format!("{kind} {method:?}");
            let at = |time: f64| t.iter().position(|s| *s >= time - 1e-9).unwrap();
            assert!(v[at(0.2)] > 0.05, "{label}: v = {} at 0.2 s", v[at(0.2)]);
            for i in 1..v.len() {
                assert!(v[i] >= v[i - 1] - 1e-12, "{label}: slows at {} s", t[i]);
                assert!(a_y[i].abs() <= 1.05 * mu_g, "{label}: a_y = {} at {} s", a_y[i], t[i]);
                let bound = 1.2 * v[i].abs() * steer.tan() / l;
                assert!(
                    yaw_rate[i].abs() <= bound + 1e-12,
                    "{label}: r = {} > {bound} at {} s",
                    yaw_rate[i],
                    t[i]
                );
            }
            // The speed law: v̇ = a, or for the wheeled models the rear-axle speed with the
            // kinetic-energy mass of the turning vehicle and the wheels.
            let rear: Vec<f64> = match kind {
                ModelKind::Std => v.iter().zip(col(&r, "slip")).map(|(s, b)| s * b.cos()).collect(),
                ModelKind::Mb => col(&r, "vx"),
                _ => v.clone(),
            };
            let rate = match kind {
                ModelKind::Std | ModelKind::Mb => {
                    let (wheels, m) = wheel_mass(kind);
                    let iz = vehicle.yaw_inertia.unwrap();
                    let k = steer.tan() / l;
                    let m_eq = m * (1.0 + (lr * k).powi(2)) + iz * k * k;
                    m * a / (m_eq + wheels)
                }
                _ => a,
            };
            for i in at(0.3)..t.len() {
                let want = rate * t[i];
                assert!(
                    (rear[i] - want).abs() <= 0.05 * want,
                    "{label}: {} m/s at {} s, law {want}",
                    rear[i],
                    t[i]
                );
            }
        }
    }
}

/// The kinematic core state at signed CG speed `v` and steer `steer`: slip angle and yaw rate
/// of rolling without lateral slip.
fn kinematic_core(kind: ModelKind, steer: f64, v: f64) -> [f64; 7] {
    let vehicle = vehicle_for(kind);
    let (l, lr) = (vehicle.wheelbase(), vehicle.cg_to_rear_axle);
    let beta = (lr * steer.tan() / l).atan();
    [0.0, 0.0, steer, v, 0.0, v * beta.cos() * steer.tan() / l, beta]
}

#[test]
fn through_zero_the_yaw_rate_stays_kinematic() {
    let steer = 0.3f64;
    for kind in
        kinds(&[ModelKind::Ks, ModelKind::Kst, ModelKind::St, ModelKind::Stn, ModelKind::Std, ModelKind::Mb])
    {
        let l = vehicle_for(kind).wheelbase();
        for method in [Method::Rk4, Method::Euler, Method::Dopri5] {
            // Rolling backwards at 1 m/s, driving forward at 1 m/s²: through zero to +1 m/s.
            let r = run(
                kind,
                &ModelOptions::default(),
                kinematic_core(kind, steer, -1.0),
                &spec([0.0, 1.0], method, 2.2),
            );
            let (t, v, yaw_rate) = (col(&r, "t"), col(&r, "speed"), col(&r, "yaw_rate_out"));
            let label = format!("{kind} {method:?}");
            assert!(v[0] < -0.9 && *v.last().unwrap() > 0.9, "{label}: {} to {}", v[0], v.last().unwrap());
            for i in 0..t.len() {
                let bound = 1.2 * v[i].abs() * steer.tan() / l;
                assert!(
                    yaw_rate[i].abs() <= bound + 1e-9,
                    "{label}: r = {} > {bound} at {} s",
                    yaw_rate[i],
                    t[i]
                );
            }
        }
    }
}

#[test]
fn a_parked_car_that_steers_does_not_move() {
    for kind in
        kinds(&[ModelKind::Ks, ModelKind::Kst, ModelKind::St, ModelKind::Stn, ModelKind::Std, ModelKind::Mb])
    {
        for grade in [0.0, 0.1f64.atan()] {
            // Steering from straight towards 0.8 rad at 0.4 rad/s with the brake on (on the grade) or
            // off (level).
            let brake = if grade == 0.0 { 0.0 } else { -3.0 };
            let options = ModelOptions::default().with_grade(grade);
            let r = run(kind, &options, [0.0; 7], &spec([0.4, brake], Method::Rk4, 2.0));
            let (x, y, yaw, v) = (col(&r, "cg_x"), col(&r, "cg_y"), col(&r, "heading"), col(&r, "speed"));
            let label = format!("{kind} grade {grade}");
            assert!(col(&r, "steer_angle").last().unwrap() > &0.5, "{label}");
            for i in 0..x.len() {
                let moved = (x[i] - x[0]).hypot(y[i] - y[0]);
                assert!(
                    moved < 1e-6 && (yaw[i] - yaw[0]).abs() < 1e-6 && v[i].abs() < 1e-6,
                    "{label}: moved {moved} m, v {}",
                    v[i]
                );
            }
        }
    }
}

#[test]
fn reverse_gear_drives_backwards_and_a_brake_stops_it() {
    for kind in
        kinds(&[ModelKind::Ks, ModelKind::Kst, ModelKind::St, ModelKind::Stn, ModelKind::Std, ModelKind::Mb])
    {
        let reverse = ModelOptions::default().with_gear(Gear::Reverse);
        let r = run(kind, &reverse, [0.0, 0.0, 0.2, 0.0, 0.0, 0.0, 0.0], &spec([0.0, 1.0], Method::Rk4, 2.0));
        let v = col(&r, "speed");
        assert!(*v.last().unwrap() < -1.5 && v.iter().all(|s| *s <= 1e-9), "{kind}: {}", v.last().unwrap());
        // Forward gear: the same demand drives forward.
        let f = run(
            kind,
            &ModelOptions::default(),
            [0.0, 0.0, 0.2, 0.0, 0.0, 0.0, 0.0],
            &spec([0.0, 1.0], Method::Rk4, 2.0),
        );
        assert!(*col(&f, "speed").last().unwrap() > 1.5, "{kind}");
        // Braking from −3 m/s in reverse: stops and stays.
        let b = run(kind, &reverse, kinematic_core(kind, 0.0, -3.0), &spec([0.0, -6.0], Method::Rk4, 2.0));
        let v = col(&b, "speed");
        assert!(v.iter().all(|s| *s < 1e-3) && v.last().unwrap().abs() < 1e-3, "{kind}: {v:?}");
    }
}
