//! The multi-body model's tyre normal loads in a steady turn against Gillespie's lateral load
//! transfer (*Fundamentals of Vehicle Dynamics*, ch. 7, "lateral load transfer"; lecture
//! ME5670 on axle loads): in a turn at lateral acceleration a_y the outer wheels gain, the
//! inner lose, ΔF_z · t ≈ m a_y h (rigid body, equal tracks), and in steady state the loads
//! carry the whole weight, ΣF_z = m g.
//!
//! Axes as the model (CommonRoad): x forward, y left, steer left positive; so a positive steer
//! angle is a left turn, a_y > 0, and the right wheels are the outer ones. Loads are
//! [left front, right front, left rear, right rear].

#![cfg(test)]

use vdyn::Vehicle;
use vdyn::integrate::{FixedStep, integrate_fixed};
use vdyn::models::VehicleModel;
use vdyn::models::mb::MultiBody;

const G: f64 = 9.81;

/// Steady state after `t` s at constant road-wheel angle `steer` [rad] from 15 m/s (no drive).
fn steady(m: &MultiBody, steer: f64, t: f64) -> ([f64; 29], f64) {
    let x0 = m.init(&[0.0, 0.0, steer, 15.0, 0.0, 0.0, 0.0]).unwrap();
    let u = [0.0, 0.0];
    let x = integrate_fixed(&mut |_, x: &[f64; 29]| m.derivative(x, &u), 0.0, x0, t, 1e-3, FixedStep::Rk4);
    let a_y = m.outputs(&x, &u).lat_accel;
    (x, a_y)
}

#[test]
fn a_steady_left_turn_moves_load_to_the_right_wheels_as_gillespie_says() {
    let v = Vehicle::preset("bmw-320i").unwrap();
    let m = MultiBody::new(&v).unwrap();
    let mass = m.m_s + m.m_uf + m.m_ur;
    let (x, a_y) = steady(&m, 0.04, 6.0);
    let [fl, fr, rl, rr] = m.normal_loads(&x);
    assert!(a_y > 2.0, "a left turn: a_y = {a_y} m/s² > 0");
    // Quasi-static: the vertical motions have settled, so the loads carry the weight.
    let total = fl + fr + rl + rr;
    assert!((total - mass * G).abs() < 1e-3 * mass * G, "ΣF_z = {total} N vs m g = {} N", mass * G);
    // Outer (right) wheels gain on both axles.
    assert!(fr > fl && rr > rl, "left turn: right loads {fr}, {rr} must exceed left {fl}, {rl}");
    // Gillespie, rigid body: ΔF_z = m a_y h / t with ΔF_z the gain of the outer side (half the
    // right–left difference), h the CG height, t the track.
    let transfer = 0.5 * ((fr + rr) - (fl + rl));
    let track = 0.5 * (m.t_f + m.t_r);
    let rigid = mass * a_y * v.cg_height.unwrap() / track;
    assert!((transfer / rigid - 1.0).abs() < 0.2, "ΔF_z = {transfer} N vs m a_y h/t = {rigid} N");
    // With the body roll: the moment of the loads about the track centreline balances the
    // lateral inertia force at the CG height plus the weight of the sprung mass displaced by
    // roll, h_s sin|φ| outwards (roll centre on the ground, h_raf = h_rar = 0 for this car).
    assert_eq!((m.h_raf, m.h_rar), (0.0, 0.0));
    let h = (m.m_s * m.h_s + (m.m_uf + m.m_ur) * m.r_w) / mass;
    let roll = x[6];
    assert!(roll < 0.0, "the body rolls outwards, right side down: CommonRoad roll {roll} < 0");
    let moment = 0.5 * (fr - fl) * m.t_f + 0.5 * (rr - rl) * m.t_r;
    let want = mass * a_y * h + m.m_s * G * m.h_s * roll.abs().sin();
    assert!((moment / want - 1.0).abs() < 0.02, "load moment {moment} N m vs {want} N m");
}

#[test]
fn a_right_turn_mirrors_the_left_turn() {
    // Mirror symmetry: steer −δ gives the loads of +δ with left and right swapped, up to the
    // PAC2002 coefficients' own asymmetry (the offsets p_hy1, p_vy1 shift the lateral force
    // curve; measured: a_y differs by 5e-4 relative, the loads by 4e-4).
    let m = MultiBody::new(&Vehicle::preset("bmw-320i").unwrap()).unwrap();
    let (xl, ayl) = steady(&m, 0.03, 3.0);
    let (xr, ayr) = steady(&m, -0.03, 3.0);
    let (l, r) = (m.normal_loads(&xl), m.normal_loads(&xr));
    assert!(ayl > 0.0 && (ayl + ayr).abs() < 2e-3 * ayl, "a_y {ayl} vs {ayr}");
    for (a, b) in [(l[0], r[1]), (l[1], r[0]), (l[2], r[3]), (l[3], r[2])] {
        assert!((a - b).abs() < 2e-3 * a, "{l:?} vs mirrored {r:?}");
    }
    assert!(r[0] > r[1], "right turn: the left (outer) front gains");
}
