//! Braking performance: the ideal proportioning curve, lock-up, braking efficiency and stopping
//! distance (Gillespie ch. 3).
//!
//! Loads while braking (moments about the front contact, drag at the CG height, brake forces
//! F_xf, F_xr and rolling resistance R_x positive rearward):
//!
//! ```text
//! W_f = [W c cos θ + h (F_xf + F_xr + R_x)]/L,   W_r = W cos θ − W_f
//! M d = F_xf + F_xr + R_x + W sin θ + D_A                       (d: deceleration)
//! ```
//!
//! **Ideal proportioning** (level ground, no drag or rolling resistance, Gillespie eq. 3-14 to
//! 3-16): both axles at the same friction utilisation, F_xf = d W_f, F_xr = d W_r with
//! W_f = W (c + h d)/L, so F_xf = W d (c + h d)/L, F_xr = W d (b − h d)/L (d in g).
//!
//! **Lock-up**: with the installed proportioning, the pedal is raised until the front axle
//! (F_xf = μ W_f) or the rear axle (F_xr = μ W_r) reaches its friction limit; the deceleration
//! there is the most the vehicle gives without locking a wheel. Braking efficiency is that over
//! the deceleration with both axles at μ (η_b = d/μ on level ground without rolling resistance,
//! Gillespie "Braking efficiency"). With ABS each axle is held at its limit: d = the all-axle
//! value. A fixed front share of 1 (or 0) is the lecture's front-brakes-only (rear-only) limit.
//!
//! **Stopping distance** (Gillespie eq. 3-5 to 3-7): with a brake force F_b constant and drag
//! C V², X = M/(2C) ln(1 + C V₀²/F₀), F₀ = F_b + R_x + W sin θ; vdyn integrates
//! X = ∫ M V dV/(F₀(V) + C V²) (exact quadrature, so the speed-dependent rolling resistance is
//! included), after the reaction distance V₀ t_r. The wheels' rotating inertia is neglected, as
//! in Gillespie.

use super::tractive::Binding;
use super::{Brakes, Chassis, PerformanceError, RoadLoad, check_surface};
use serde::Serialize;

/// Which axle reaches its friction limit first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Axle {
    /// The front wheels lock first (stable, loses steering).
    Front,
    /// The rear wheels lock first (unstable: the vehicle tends to spin).
    Rear,
    /// Both at once (the installed share is ideal for this μ).
    Both,
    /// Neither: ABS holds both at their limits.
    Neither,
}

/// One point of a proportioning diagram.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BrakeCurvePoint {
    /// Deceleration [g].
    pub decel_g: f64,
    /// Front brake force [N].
    pub front_n: f64,
    /// Rear brake force [N].
    pub rear_n: f64,
}

/// The ideal and the installed proportioning on level ground, for decelerations 0..`max_g` [g]
/// in `points` steps: (ideal, installed).
pub fn brake_curves(
    chassis: &Chassis,
    brakes: &Brakes,
    max_g: f64,
    points: usize,
) -> (Vec<BrakeCurvePoint>, Vec<BrakeCurvePoint>) {
    let w = chassis.weight();
    let (b, c, h, l) =
        (chassis.cg_to_front_axle, chassis.cg_to_rear_axle, chassis.cg_height, chassis.wheelbase());
    let n = points.max(2);
    let ideal = (0..n)
        .map(|i| {
            let d = max_g * i as f64 / (n - 1) as f64;
            BrakeCurvePoint { decel_g: d, front_n: w * d * (c + h * d) / l, rear_n: w * d * (b - h * d) / l }
        })
        .collect();
    // Installed: total brake force W d split by the valve characteristic; the pedal parameter
    // that gives total W d is found by bisection (the split is monotone in the pedal).
    let installed = (0..n)
        .map(|i| {
            let d = max_g * i as f64 / (n - 1) as f64;
            let total = w * d;
            let (mut lo, mut hi) = (0.0, 2.0 * total + 1.0);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                let (f, r) = brakes.split(mid, chassis.mass);
                if f + r < total {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let (f, r) = brakes.split(0.5 * (lo + hi), chassis.mass);
            BrakeCurvePoint { decel_g: d, front_n: f, rear_n: r }
        })
        .collect();
    (ideal, installed)
}

/// The lock-up point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Lockup {
    /// Deceleration at the first lock-up (or with ABS) [g].
    pub decel_g: f64,
    /// The same [m/s²].
    pub decel_mps2: f64,
    /// Which axle locks first.
    pub first_lock: Axle,
    /// Front brake force there [N].
    pub front_brake_n: f64,
    /// Rear brake force there [N].
    pub rear_brake_n: f64,
    /// Front axle load there [N].
    pub front_axle_n: f64,
    /// Rear axle load there [N].
    pub rear_axle_n: f64,
    /// The deceleration with both axles at μ (tipping-capped) [g].
    pub all_axle_decel_g: f64,
    /// Braking efficiency: decel_g over all_axle_decel_g [-]; `None` when the latter is ≤ 0.
    pub efficiency: Option<f64>,
    /// `traction`, or `tipping` when the rear axle unloads first.
    pub limited_by: Binding,
}

/// Lock-up deceleration for friction `mu` on grade `theta` [rad] (downhill negative) with
/// rolling resistance coefficient `f_r` and no drag (see the module docs).
pub fn lockup(
    chassis: &Chassis,
    brakes: &Brakes,
    mu: f64,
    theta: f64,
    f_r: f64,
) -> Result<Lockup, PerformanceError> {
    check_surface(mu, theta)?;
    let m = chassis.mass;
    let g = chassis.gravity;
    let w = chassis.weight();
    let wc = w * theta.cos();
    let rolling = f_r * wc;
    let loads = |brake: f64| chassis.axle_loads(theta, -(brake + rolling));
    // Both axles at μ, capped where the rear axle unloads: F_b + R = W b cos θ / h.
    let tip_force = if chassis.cg_height > 0.0 {
        wc * chassis.cg_to_front_axle / chassis.cg_height - rolling
    } else {
        f64::INFINITY
    };
    let (all_force, all_by) = if mu * wc <= tip_force {
        (mu * wc, Binding::Traction)
    } else {
        (tip_force.max(0.0), Binding::Tipping)
    };
    let decel_of = |brake: f64| (brake + rolling + w * theta.sin()) / m;
    let all_decel = decel_of(all_force);
    let finish = |front: f64, rear: f64, first: Axle, by: Binding| {
        let (wf, wr) = loads(front + rear);
        let d = decel_of(front + rear);
        Lockup {
            decel_g: d / g,
            decel_mps2: d,
            first_lock: first,
            front_brake_n: front,
            rear_brake_n: rear,
            front_axle_n: wf,
            rear_axle_n: wr,
            all_axle_decel_g: all_decel / g,
            efficiency: (all_decel > 0.0).then(|| d / all_decel),
            limited_by: by,
        }
    };
    if brakes.abs {
        let (wf, wr) = loads(all_force);
        let (front, rear) = if all_by == Binding::Traction { (mu * wf, mu * wr) } else { (all_force, 0.0) };
        return Ok(finish(front, rear, Axle::Neither, all_by));
    }
    // Utilisation of each axle at pedal p (F_x/(μ N)); the pedal where the larger reaches 1.
    let state = |p: f64| {
        let (f, r) = brakes.split(p, m);
        let (wf, wr) = loads(f + r);
        let uf = if f > 0.0 { f / (mu * wf.max(0.0)) } else { 0.0 };
        let ur = if r > 0.0 { r / (mu * wr.max(0.0)) } else { 0.0 };
        (f, r, uf, ur, wr)
    };
    let over = |p: f64| {
        let (_, _, uf, ur, wr) = state(p);
        uf >= 1.0 || ur >= 1.0 || wr <= 0.0
    };
    if mu == 0.0 {
        return Ok(finish(0.0, 0.0, Axle::Both, Binding::Traction));
    }
    let mut hi = w.max(1.0);
    let mut guard = 0;
    while !over(hi) {
        hi *= 2.0;
        guard += 1;
        if guard > 200 {
            return Err(PerformanceError::Impossible("no lock-up found for this proportioning".into()));
        }
    }
    let mut lo = 0.0;
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if over(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
        if hi - lo <= 1e-13 * hi {
            break;
        }
    }
    let (f, r, uf, ur, wr) = state(hi);
    let (first, by) = if wr <= 1e-9 * w && uf < 1.0 - 1e-9 {
        (Axle::Neither, Binding::Tipping)
    } else if (uf - ur).abs() < 1e-6 {
        (Axle::Both, Binding::Traction)
    } else if uf > ur {
        (Axle::Front, Binding::Traction)
    } else {
        (Axle::Rear, Binding::Traction)
    };
    Ok(finish(f, r, first, by))
}

/// Braking efficiency against μ: the lock-up for each μ of `mus` on grade `theta`.
pub fn braking_efficiency(
    chassis: &Chassis,
    brakes: &Brakes,
    mus: &[f64],
    theta: f64,
    f_r: f64,
) -> Result<Vec<(f64, Lockup)>, PerformanceError> {
    mus.iter().map(|&mu| lockup(chassis, brakes, mu, theta, f_r).map(|l| (mu, l))).collect()
}

/// A stop from speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StoppingDistance {
    /// Initial speed [m/s].
    pub initial_speed_mps: f64,
    /// Reaction time [s].
    pub reaction_time_s: f64,
    /// Distance covered during the reaction time, V₀ t_r [m].
    pub reaction_distance_m: f64,
    /// Distance with the brakes applied [m].
    pub braking_distance_m: f64,
    /// Total [m].
    pub total_distance_m: f64,
    /// Time with the brakes applied [s].
    pub braking_time_s: f64,
    /// Total time to standstill [s].
    pub total_time_s: f64,
    /// Mean deceleration while braking, V₀/t_b [g].
    pub mean_decel_g: f64,
    /// Deceleration from the brakes at lock-up (or ABS) at standstill [g].
    pub lockup_decel_g: f64,
    /// Whether aerodynamic drag was included.
    pub with_drag: bool,
}

/// Stopping distance from `v0` [m/s] with reaction time `reaction` [s], braking at the lock-up
/// limit (or with ABS) for `mu` on grade `theta`; drag and speed-dependent rolling resistance
/// from `road_load` when given.
///
/// # Errors
///
/// [`PerformanceError::Impossible`] when the brakes cannot stop the vehicle on this grade.
pub fn stopping_distance(
    chassis: &Chassis,
    brakes: &Brakes,
    road_load: Option<&RoadLoad>,
    mu: f64,
    theta: f64,
    v0: f64,
    reaction: f64,
) -> Result<StoppingDistance, PerformanceError> {
    check_surface(mu, theta)?;
    if !(v0.is_finite() && v0 > 0.0) {
        return Err(PerformanceError::Invalid { key: "speed", value: v0, expected: "a speed > 0" });
    }
    if !(reaction.is_finite() && reaction >= 0.0) {
        return Err(PerformanceError::Invalid {
            key: "reaction_time",
            value: reaction,
            expected: "a time ≥ 0",
        });
    }
    let m = chassis.mass;
    let f_of = |v: f64| road_load.map_or(0.0, |r| r.rolling.coefficient(v));
    // Decelerating force at speed v: brakes at lock-up (with the rolling resistance there), rolling
    // resistance, grade and drag.
    let force = |v: f64| -> Result<f64, PerformanceError> {
        let l = lockup(chassis, brakes, mu, theta, f_of(v))?;
        Ok(m * l.decel_mps2 + road_load.map_or(0.0, |r| r.drag(v)))
    };
    let n = 400;
    let dv = v0 / n as f64;
    let (mut dist, mut time) = (0.0, 0.0);
    for i in 0..=n {
        let v = i as f64 * dv;
        let f = force(v)?;
        if f <= 0.0 {
            return Err(PerformanceError::Impossible(format!(
                "the brakes cannot stop the vehicle on this grade: at {:.1} km/h the decelerating force is {:.0} N",
                v * 3.6,
                f
            )));
        }
        let weight = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        dist += weight * m * v / f;
        time += weight * m / f;
    }
    dist *= dv / 3.0;
    time *= dv / 3.0;
    let lock = lockup(chassis, brakes, mu, theta, f_of(0.0))?;
    Ok(StoppingDistance {
        initial_speed_mps: v0,
        reaction_time_s: reaction,
        reaction_distance_m: v0 * reaction,
        braking_distance_m: dist,
        total_distance_m: dist + v0 * reaction,
        braking_time_s: time,
        total_time_s: time + reaction,
        mean_decel_g: v0 / time / chassis.gravity,
        lockup_decel_g: lock.decel_g,
        with_drag: road_load.is_some_and(|r| r.drag_factor() > 0.0),
    })
}

#[cfg(test)]
mod tests {
    use super::super::RollingResistance;
    use super::*;
    use crate::statics::{Grade, LimitCase, limits};
    use proptest::prelude::*;

    fn chassis(b: f64, c: f64, h: f64) -> Chassis {
        Chassis { mass: 1400.0, gravity: 9.81, cg_to_front_axle: b, cg_to_rear_axle: c, cg_height: h }
    }

    proptest! {
        /// Front-only, rear-only and ABS braking are the lecture's `limits` braking cases, on
        /// grades and with tipping.
        #[test]
        fn special_cases_are_the_lecture_limits(b in 0.5..2.0f64, c in 0.6..2.0f64, h in 0.3..0.9f64,
                                                mu in 0.05..1.2f64, theta in -0.2..0.2f64) {
            let ch = chassis(b, c, h);
            let lim = limits(&LimitCase::level(1400.0, 9.81, b, c, h, mu).on_grade(Grade::exact(theta))).unwrap();
            let front = lockup(&ch, &Brakes::new(1.0, None, None, false).unwrap(), mu, theta, 0.0).unwrap();
            prop_assert!((front.decel_g - lim.max_decel_front_brakes_g).abs() < 1e-9, "{} {}", front.decel_g, lim.max_decel_front_brakes_g);
            let rear = lockup(&ch, &Brakes::new(0.0, None, None, false).unwrap(), mu, theta, 0.0).unwrap();
            prop_assert!((rear.decel_g - lim.max_decel_rear_brakes_g).abs() < 1e-9);
            let abs = lockup(&ch, &Brakes::new(0.6, None, None, true).unwrap(), mu, theta, 0.0).unwrap();
            prop_assert!((abs.decel_g - lim.max_decel_all_brakes_g).abs() < 1e-9);
        }

        /// A fixed share s: front lock at d = μ c/(s L − μ h) or rear lock at
        /// d = μ b/((1 − s) L + μ h), whichever is smaller (level ground); the ideal share
        /// (c + μ h)/L locks both at d = μ.
        #[test]
        fn fixed_ratio_closed_form(s in 0.05..0.95f64, mu in 0.1..1.1f64) {
            let (b, c, h) = (1.2, 1.5, 0.55);
            let ch = chassis(b, c, h);
            let l = b + c;
            let lk = lockup(&ch, &Brakes::new(s, None, None, false).unwrap(), mu, 0.0, 0.0).unwrap();
            let front = if s * l > mu * h { mu * c / (s * l - mu * h) } else { f64::INFINITY };
            let rear = mu * b / ((1.0 - s) * l + mu * h);
            let want = front.min(rear).min(b / h);
            prop_assert!((lk.decel_g - want).abs() < 1e-9, "{} vs {}", lk.decel_g, want);
            prop_assert_eq!(lk.first_lock == Axle::Front, front < rear - 1e-6 && front < b / h);
            let ideal = (c + mu * h) / l;
            let best = lockup(&ch, &Brakes::new(ideal, None, None, false).unwrap(), mu, 0.0, 0.0).unwrap();
            prop_assert!((best.decel_g - mu).abs() < 1e-9 || mu > b / h);
            prop_assert!(lk.efficiency.unwrap() <= 1.0 + 1e-12);
        }
    }

    #[test]
    fn ideal_curve_eliminated_form() {
        // Eliminating d: F_xr = W d − F_xf with d = [−c + √(c² + 4 h L F_xf/W)]/(2h).
        let ch = chassis(1.2, 1.5, 0.55);
        let (ideal, installed) =
            brake_curves(&ch, &Brakes::new(0.65, Some(0.4 * 9.81), Some(0.3), false).unwrap(), 1.0, 21);
        let w = ch.weight();
        for p in &ideal {
            let d = (-1.5 + (1.5f64.powi(2) + 4.0 * 0.55 * 2.7 * p.front_n / w).sqrt()) / (2.0 * 0.55);
            assert!((p.rear_n - (w * d - p.front_n)).abs() < 1e-6 * w, "{p:?}");
            assert!((p.front_n + p.rear_n - w * p.decel_g).abs() < 1e-9 * w);
        }
        // Installed: the total is W d; below the knee at the fixed ratio, above it bent.
        for p in &installed {
            assert!((p.front_n + p.rear_n - w * p.decel_g).abs() < 1e-6 * w);
            if p.decel_g < 0.4 {
                assert!((p.rear_n / (p.front_n + p.rear_n) - 0.35).abs() < 1e-9);
            }
        }
        let last = installed.last().unwrap();
        assert!(last.rear_n / w < 0.35);
    }

    #[test]
    fn stopping_distance_closed_forms() {
        let ch = chassis(1.2, 1.5, 0.55);
        let brakes = Brakes::new(0.6, None, None, true).unwrap();
        let v0 = 100.0 / 3.6;
        // No drag, level, ABS: X = V² / (2 μ g), plus the reaction distance.
        let s = stopping_distance(&ch, &brakes, None, 0.8, 0.0, v0, 1.0).unwrap();
        assert!((s.braking_distance_m - v0 * v0 / (2.0 * 0.8 * 9.81)).abs() < 1e-9);
        assert!((s.total_distance_m - s.braking_distance_m - v0).abs() < 1e-12);
        assert!((s.braking_time_s - v0 / (0.8 * 9.81)).abs() < 1e-9);
        // Drag and constant rolling resistance: X = M/(2C) ln(1 + C V₀²/F₀),
        // t = M/√(C F₀) atan(V₀ √(C/F₀)) (Gillespie eq. 3-7).
        let rl = RoadLoad {
            drag_coefficient: 0.35,
            frontal_area_m2: 2.2,
            air_density_kg_m3: 1.225,
            rolling: RollingResistance::Constant { coefficient: 0.015 },
        };
        let theta = -0.05;
        let s = stopping_distance(&ch, &brakes, Some(&rl), 0.8, theta, v0, 0.0).unwrap();
        let l = lockup(&ch, &brakes, 0.8, theta, 0.015).unwrap();
        let f0 = ch.mass * l.decel_mps2;
        let c = rl.drag_factor();
        let x = ch.mass / (2.0 * c) * (1.0 + c * v0 * v0 / f0).ln();
        let t = ch.mass / (c * f0).sqrt() * (v0 * (c / f0).sqrt()).atan();
        assert!((s.braking_distance_m - x).abs() < 1e-8 * x, "{} vs {x}", s.braking_distance_m);
        assert!((s.braking_time_s - t).abs() < 1e-8 * t);
        // A grade the brakes cannot hold.
        let e = stopping_distance(&ch, &brakes, None, 0.1, -0.5, v0, 1.0).unwrap_err();
        assert!(e.to_string().contains("cannot stop"), "{e}");
    }
}
