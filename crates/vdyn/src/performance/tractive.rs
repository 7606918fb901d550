//! Tractive effort, the traction limit with load transfer, top speed, gradeability and the power
//! needed at constant speed (Gillespie ch. 2 "Power-limited acceleration", "Traction-limited
//! acceleration"; ch. 4 "Total road loads").
//!
//! # Traction limit (Gillespie eq. 2-19 to 2-22, generalised to a torque split and a grade)
//!
//! Moments about the front contact with drag at the CG height give W_r = A + k F with
//! A = W cos θ (b − f_r h)/L, k = h/L and F the total tractive force; W_f = W cos θ − W_r. With a
//! front share s of F:
//!
//! ```text
//! rear axle at μ:   (1 − s) F = μ W_r  ⇒  F = μ A / (1 − s − μ k)      (if 1 − s > μ k)
//! front axle at μ:  s F = μ W_f        ⇒  F = μ (W cos θ − A)/(s + μ k)
//! ideal AWD:        F = μ W cos θ
//! front lifts off:  W_f = 0            ⇒  F = (W cos θ − A)/k
//! ```
//!
//! RWD (s = 0), level, f_r = 0: a/g = μ b/(L − μ h), the lecture's limit; FWD (s = 1):
//! μ c/(L + μ h). The smallest applicable force binds.

use super::{Car, Chassis, DriveLayout, PerformanceError, check_surface};
use serde::Serialize;

/// What limits the tractive force.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Binding {
    /// The engine at full load through the gears.
    Power,
    /// Tire–road friction on the driven axle(s).
    Traction,
    /// The front axle unloads (a wheelie) before friction or power limit.
    Tipping,
    /// No drive torque: a gear change.
    Shift,
    /// The engine is at its maximum speed in top gear.
    RevLimit,
}

/// The traction limit at one operating point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TractionLimit {
    /// Maximum total tractive force at the ground [N].
    pub force_n: f64,
    /// Traction or tipping.
    pub limited_by: Binding,
    /// Front axle load there [N].
    pub front_axle_n: f64,
    /// Rear axle load there [N].
    pub rear_axle_n: f64,
}

/// The maximum tractive force the tires can transmit (see the module docs) for friction `mu`,
/// rolling resistance coefficient `f_r` and grade `theta` [rad].
pub fn traction_limit(chassis: &Chassis, drive: DriveLayout, mu: f64, f_r: f64, theta: f64) -> TractionLimit {
    let wc = chassis.weight() * theta.cos();
    let l = chassis.wheelbase();
    let h = chassis.cg_height;
    let a = wc * (chassis.cg_to_front_axle - f_r * chassis.cg_height) / l;
    let k = h / l;
    let rear_limit = |s: f64| {
        let den = 1.0 - s - mu * k;
        if den > 0.0 { mu * a / den } else { f64::INFINITY }
    };
    let front_limit = |s: f64| {
        let den = s + mu * k;
        if den > 0.0 { mu * (wc - a) / den } else { f64::INFINITY }
    };
    let friction = match drive {
        DriveLayout::Rwd => rear_limit(0.0),
        DriveLayout::Fwd => front_limit(1.0),
        DriveLayout::Awd { front_share: Some(s) } => rear_limit(s).min(front_limit(s)),
        DriveLayout::Awd { front_share: None } => mu * wc,
    };
    let tip = if k > 0.0 { (wc - a) / k } else { f64::INFINITY };
    let (force, by) = if tip < friction { (tip, Binding::Tipping) } else { (friction, Binding::Traction) };
    let force = force.max(0.0);
    let rear = a + k * force;
    TractionLimit { force_n: force, limited_by: by, front_axle_n: wc - rear, rear_axle_n: rear }
}

/// Tractive effort of one gear against speed, with the road loads at the same speeds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TractiveCurve {
    /// Gear number, 1 = first.
    pub gear: usize,
    /// Road speeds, idle to rev limit [m/s].
    pub speed_mps: Vec<f64>,
    /// Engine speeds [rpm].
    pub engine_speed_rpm: Vec<f64>,
    /// Full-load tractive effort at the ground, steady speed [N].
    pub tractive_force_n: Vec<f64>,
}

/// Tractive-effort curves for every gear, `points` speeds each (Gillespie's tractive-effort
/// diagram).
pub fn tractive_curves(car: &Car, points: usize) -> Vec<TractiveCurve> {
    let pt = &car.powertrain;
    let r = car.wheel_radius;
    let n = points.max(2);
    (0..pt.gears())
        .map(|g| {
            let (lo, hi) = pt.speed_range(g, r);
            let speed: Vec<f64> = (0..n).map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64).collect();
            let ratio = pt.overall_ratio(g);
            TractiveCurve {
                gear: g + 1,
                engine_speed_rpm: speed.iter().map(|v| v * ratio / r * 30.0 / std::f64::consts::PI).collect(),
                // Each gear's range ends exactly at the rev limit: hold the torque there rather than
                // let rounding put the last point past it (where the fuel cut gives zero).
                tractive_force_n: speed
                    .iter()
                    .map(|&v| pt.tractive_force(g, r, v.min(hi * (1.0 - 1e-12))))
                    .collect(),
                speed_mps: speed,
            }
        })
        .collect()
}

/// The top speed and where it is reached.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TopSpeed {
    /// Top speed [m/s].
    pub speed_mps: f64,
    /// Top speed [km/h].
    pub speed_kmh: f64,
    /// The gear it is reached in (1 = first).
    pub gear: usize,
    /// Engine speed there [rpm].
    pub engine_speed_rpm: f64,
    /// `power` when tractive effort meets road load (drag-limited); `rev_limit` when the engine
    /// reaches its maximum speed with force to spare; `traction` when friction caps it.
    pub limited_by: Binding,
    /// Total road load there [N].
    pub road_load_n: f64,
    /// Engine power used there [W].
    pub engine_power_w: f64,
}

fn net_force(car: &Car, gear: usize, v: f64, mu: f64, theta: f64) -> (f64, Binding) {
    let pt = &car.powertrain;
    let w = car.chassis.weight();
    let f_r = car.road_load.rolling.coefficient(v);
    let power = pt.tractive_force(gear, car.wheel_radius, v);
    let trac = traction_limit(&car.chassis, pt.drive, mu, f_r, theta);
    let (f, by) =
        if trac.force_n < power { (trac.force_n, trac.limited_by) } else { (power, Binding::Power) };
    (f - car.road_load.total(v, w, theta), by)
}

/// Top speed on grade `theta` [rad] and friction `mu`: in each gear, the highest speed between
/// idle and the rev limit at which the tractive force (the smaller of the engine's and the
/// traction limit) still covers the road load; the fastest gear wins.
///
/// # Errors
///
/// [`PerformanceError::Impossible`] when no gear can hold any speed on this grade.
pub fn top_speed(car: &Car, mu: f64, theta: f64) -> Result<TopSpeed, PerformanceError> {
    check_surface(mu, theta)?;
    let pt = &car.powertrain;
    let r = car.wheel_radius;
    let mut best: Option<TopSpeed> = None;
    const SCAN: usize = 2000;
    for g in 0..pt.gears() {
        let (lo, hi) = pt.speed_range(g, r);
        let at = |i: usize| lo + (hi - lo) * i as f64 / SCAN as f64;
        // The last scanned speed with a force surplus.
        let Some(last) = (0..=SCAN).rev().find(|&i| net_force(car, g, at(i), mu, theta).0 >= 0.0) else {
            continue;
        };
        let (v, by) = if last == SCAN {
            (hi, Binding::RevLimit)
        } else {
            let (mut a, mut b) = (at(last), at(last + 1));
            for _ in 0..100 {
                let m = 0.5 * (a + b);
                if net_force(car, g, m, mu, theta).0 >= 0.0 {
                    a = m;
                } else {
                    b = m;
                }
            }
            (a, net_force(car, g, a, mu, theta).1)
        };
        if best.as_ref().is_none_or(|b| v > b.speed_mps) {
            let omega = v * pt.overall_ratio(g) / r;
            let load = car.road_load.total(v, car.chassis.weight(), theta);
            best = Some(TopSpeed {
                speed_mps: v,
                speed_kmh: v * 3.6,
                gear: g + 1,
                engine_speed_rpm: omega * 30.0 / std::f64::consts::PI,
                limited_by: by,
                road_load_n: load,
                engine_power_w: load * v / pt.efficiency,
            });
        }
    }
    best.ok_or_else(|| {
        PerformanceError::Impossible(format!(
            "vehicle `{}` cannot hold any speed on a {:.1} % grade: the road load exceeds the tractive force in every gear",
            car.name,
            100.0 * theta.tan()
        ))
    })
}

/// The steepest grade one gear can climb at steady speed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GearGradeability {
    /// Gear number, 1 = first.
    pub gear: usize,
    /// Steepest grade, rise over run [%].
    pub max_grade_percent: f64,
    /// The same as an angle [deg].
    pub max_grade_deg: f64,
    /// The road speed at which it is reached [m/s].
    pub at_speed_mps: f64,
    /// `power` or `traction` (or `tipping`).
    pub limited_by: Binding,
}

/// Gradeability per gear: the steepest grade on which each gear holds a steady speed
/// (a = 0: F = W sin θ + f_r W cos θ + D_A), searched over the gear's speed range, with the
/// traction limit on that grade (Gillespie ch. 2, "Gradeability").
pub fn gradeability(car: &Car, mu: f64, points: usize) -> Result<Vec<GearGradeability>, PerformanceError> {
    check_surface(mu, 0.0)?;
    let pt = &car.powertrain;
    let r = car.wheel_radius;
    let n = points.max(2);
    let mut out = Vec::with_capacity(pt.gears());
    for g in 0..pt.gears() {
        let (lo, hi) = pt.speed_range(g, r);
        let mut best = (f64::NEG_INFINITY, lo, Binding::Power);
        for i in 0..n {
            let v = lo + (hi - lo) * i as f64 / (n - 1) as f64;
            // Net force decreases with θ (load rises, traction falls with cos θ): bisect.
            let (mut a, mut b) = (-1.5, 1.5);
            if net_force(car, g, v, mu, a).0 < 0.0 {
                continue;
            }
            for _ in 0..80 {
                let m = 0.5 * (a + b);
                if net_force(car, g, v, mu, m).0 >= 0.0 {
                    a = m;
                } else {
                    b = m;
                }
            }
            if a > best.0 {
                best = (a, v, net_force(car, g, v, mu, a).1);
            }
        }
        if best.0.is_finite() {
            out.push(GearGradeability {
                gear: g + 1,
                max_grade_percent: 100.0 * best.0.tan(),
                max_grade_deg: best.0.to_degrees(),
                at_speed_mps: best.1,
                limited_by: best.2,
            });
        }
    }
    Ok(out)
}

/// Power needed at a constant speed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PowerNeeded {
    /// Road speed [m/s].
    pub speed_mps: f64,
    /// Aerodynamic drag [N].
    pub drag_n: f64,
    /// Rolling resistance [N].
    pub rolling_n: f64,
    /// Grade resistance W sin θ [N].
    pub grade_n: f64,
    /// Power at the wheels (D_A + R_x + W sin θ)·V [W].
    pub wheel_power_w: f64,
    /// Power at the engine, wheel power over the driveline efficiency [W].
    pub engine_power_w: f64,
}

/// Power needed to hold each speed of `speeds` [m/s] on grade `theta` [rad] (Gillespie ch. 4,
/// road-load horsepower).
pub fn power_needed(car: &Car, speeds: &[f64], theta: f64) -> Vec<PowerNeeded> {
    let w = car.chassis.weight();
    speeds
        .iter()
        .map(|&v| {
            let drag = car.road_load.drag(v);
            let rolling = car.road_load.rolling(v, w * theta.cos());
            let grade = w * theta.sin();
            let wheel = (drag + rolling + grade) * v;
            PowerNeeded {
                speed_mps: v,
                drag_n: drag,
                rolling_n: rolling,
                grade_n: grade,
                wheel_power_w: wheel,
                engine_power_w: wheel / car.powertrain.efficiency,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::super::test_car::car;
    use super::*;
    use crate::statics::{Grade, LimitCase, limits};
    use proptest::prelude::*;

    proptest! {
        /// With no rolling resistance the traction limit is the lecture's `limits` for RWD, FWD
        /// and ideal AWD, on level ground and on grades, tipping included.
        #[test]
        fn agrees_with_statics_limits(b in 0.6..2.0f64, c in 0.6..2.0f64, h in 0.2..0.9f64,
                                      mu in 0.05..1.3f64, theta in -0.25..0.25f64) {
            let ch = Chassis { mass: 1300.0, gravity: 9.81, cg_to_front_axle: b, cg_to_rear_axle: c, cg_height: h };
            let lim = limits(&LimitCase::level(1300.0, 9.81, b, c, h, mu).on_grade(Grade::exact(theta))).unwrap();
            let w = ch.weight();
            for (drive, want) in [
                (DriveLayout::Rwd, lim.max_accel_rwd_g),
                (DriveLayout::Fwd, lim.max_accel_fwd_g),
                (DriveLayout::Awd { front_share: None }, lim.max_accel_awd_g),
            ] {
                let t = traction_limit(&ch, drive, mu, 0.0, theta);
                let a_g = (t.force_n - w * theta.sin()) / w;
                prop_assert!((a_g - want).abs() < 1e-9, "{:?}: {} vs {}", drive, a_g, want);
            }
        }

        /// A fixed AWD split equal to the axle-load share at the limit uses both axles fully;
        /// any other split gives less.
        #[test]
        fn awd_split_is_best_at_the_load_share(mu in 0.2..1.2f64, s in 0.0..1.0f64) {
            let ch = Chassis { mass: 1500.0, gravity: 9.81, cg_to_front_axle: 1.2, cg_to_rear_axle: 1.5, cg_height: 0.55 };
            let ideal = traction_limit(&ch, DriveLayout::Awd { front_share: None }, mu, 0.0, 0.0);
            let split = traction_limit(&ch, DriveLayout::Awd { front_share: Some(s) }, mu, 0.0, 0.0);
            prop_assert!(split.force_n <= ideal.force_n * (1.0 + 1e-12));
            let best_s = ideal.front_axle_n / ch.weight();
            if ideal.limited_by == Binding::Traction {
                let best = traction_limit(&ch, DriveLayout::Awd { front_share: Some(best_s) }, mu, 0.0, 0.0);
                prop_assert!((best.force_n - ideal.force_n).abs() < 1e-6 * ideal.force_n);
            }
        }
    }

    #[test]
    fn gillespie_2_20_with_rolling_resistance() {
        // RWD: F_max = μ W (b − f_r h)/L / (1 − μ h/L) (Gillespie eq. 2-20).
        let ch = Chassis {
            mass: 1500.0,
            gravity: 9.81,
            cg_to_front_axle: 1.3,
            cg_to_rear_axle: 1.4,
            cg_height: 0.5,
        };
        let (mu, f) = (0.8, 0.015);
        let w = ch.weight();
        let l = 2.7;
        let t = traction_limit(&ch, DriveLayout::Rwd, mu, f, 0.0);
        let want = mu * w * (1.3 - f * 0.5) / l / (1.0 - mu * 0.5 / l);
        assert!((t.force_n - want).abs() < 1e-9 * want);
        // FWD: μ W (c + f_r h)/L / (1 + μ h/L) (eq. 2-21).
        let t = traction_limit(&ch, DriveLayout::Fwd, mu, f, 0.0);
        let want = mu * w * (1.4 + f * 0.5) / l / (1.0 + mu * 0.5 / l);
        assert!((t.force_n - want).abs() < 1e-9 * want);
    }

    #[test]
    fn top_speed_of_a_flat_torque_engine_is_the_closed_form() {
        // Flat torque T: in top gear F = T N η/r, and F = C V² + f W ⇒ V = √((F − f W)/C), as long
        // as that is below the rev limit.
        let mut c = car("rwd", None);
        c.powertrain.gear_ratios[3] = 0.6;
        let pt = &c.powertrain;
        let n = pt.overall_ratio(3);
        let f = 200.0 * n * 0.9 / 0.31;
        let w = c.chassis.weight();
        let want = ((f - 0.012 * w) / c.road_load.drag_factor()).sqrt();
        let top = top_speed(&c, 1.0, 0.0).unwrap();
        assert_eq!(top.gear, 4);
        assert_eq!(top.limited_by, Binding::Power);
        assert!((top.speed_mps - want).abs() < 1e-9 * want, "{} vs {want}", top.speed_mps);
        assert!(want < pt.speed_range(3, 0.31).1);
    }

    #[test]
    fn top_speed_is_rev_limited_when_the_engine_runs_out() {
        let mut c = car("rwd", None);
        c.road_load.drag_coefficient = 0.05;
        let top = top_speed(&c, 1.0, 0.0).unwrap();
        assert_eq!(top.limited_by, Binding::RevLimit);
        assert!((top.speed_mps - c.powertrain.speed_range(3, 0.31).1).abs() < 1e-12);
    }

    #[test]
    fn gradeability_of_a_flat_torque_engine() {
        // With flat torque and no drag at the optimum (lowest speed of the gear, where drag is
        // least): sin θ + f cos θ = (F − D)/W ⇒ θ = asin((F − D)/(W √(1 + f²))) − atan f.
        let c = car("awd", None);
        let gr = gradeability(&c, 2.0, 400).unwrap();
        let w = c.chassis.weight();
        let f: f64 = 0.012;
        for g in &gr {
            let gi = g.gear - 1;
            let v = c.powertrain.speed_range(gi, 0.31).0;
            let force = c.powertrain.tractive_force(gi, 0.31, v) - c.road_load.drag(v);
            let theta = (force / (w * (1.0 + f * f).sqrt())).asin() - f.atan();
            assert!(
                (g.max_grade_deg - theta.to_degrees()).abs() < 1e-6,
                "gear {}: {} vs {}",
                g.gear,
                g.max_grade_deg,
                theta.to_degrees()
            );
            assert_eq!(g.limited_by, Binding::Power);
        }
        // With μ = 0.3 first gear is traction-limited: μ W cos θ = W sin θ + f W cos θ at v→0.
        let gr = gradeability(&c, 0.3, 400).unwrap();
        assert_eq!(gr[0].limited_by, Binding::Traction);
        let v = gr[0].at_speed_mps;
        let d = c.road_load.drag(v) / w;
        // (μ − f) cos θ − sin θ = D/W ⇒ θ = atan(μ − f) − asin(D/(W √(1 + (μ − f)²))).
        let k = 0.3 - f;
        let want = k.atan() - (d / (1.0 + k * k).sqrt()).asin();
        assert!((gr[0].max_grade_deg - want.to_degrees()).abs() < 1e-6);
    }

    #[test]
    fn power_needed_adds_up() {
        let c = car("rwd", None);
        let p = power_needed(&c, &[30.0], 0.0);
        let want = (c.road_load.drag_factor() * 900.0 + 0.012 * c.chassis.weight()) * 30.0;
        assert!((p[0].wheel_power_w - want).abs() < 1e-9 * want);
        assert!((p[0].engine_power_w - want / 0.9).abs() < 1e-9 * want);
    }
}
