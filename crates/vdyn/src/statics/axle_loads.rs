//! Dynamic axle loads of a two-axle vehicle under arbitrary conditions.
//!
//! Lecture "Computing Dynamic Axle Loads" (Gillespie eq. 2-1 ff.). Taking moments about the rear
//! contact A (and, for the rear axle, about the front contact B), with b = front axle to CG,
//! c = CG to rear axle, L = b + c, h = CG height:
//!
//! ```text
//! W_f = (W c cos θ − R_hx h_h − R_hz d_h − (W/g) a_x h − D_A h_a − W h sin θ) / L      (Gillespie 2-3)
//! W_r = (W b cos θ + R_hx h_h + R_hz (d_h + L) + (W/g) a_x h + D_A h_a + W h sin θ) / L (Gillespie 2-4)
//! ```
//!
//! The lecture prints W_r with `D_a` and `/ l`: typos; the form above is derived (the two sum to
//! W cos θ + R_hz, as ΣFz requires). Signs: θ uphill positive; a_x forward positive (braking
//! negative); D_A and R_hx positive rearward (drag, a trailer's pull); R_hz positive downward on
//! the hitch, which is d_h behind the rear axle at height h_h; D_A acts at height h_a.
//!
//! Special cases: static on level ground W_fs = W c/L, W_rs = W b/L; on a grade with the
//! small-angle approximation W_f = W_fs − W (h/L) θ (lecture "Loads on Grades").
//!
//! [`axle_loads`] does not evaluate these formulas: it builds the [`PlanarProblem`] (two
//! free-rolling contacts, a lumped unknown tractive force, the prescribed a_x) and solves it; the
//! formulas are its tests.

use super::StaticsError;
use super::planar::{Contact, ContactLaw, Grade, PlanarProblem, PointLoad};
use serde::Serialize;

/// The conditions of an axle-load analysis (SI).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AxleLoadCase {
    /// Mass M [kg].
    pub mass: f64,
    /// Gravity constant g [m/s²].
    pub gravity: f64,
    /// Front axle to CG, b [m].
    pub cg_to_front_axle: f64,
    /// CG to rear axle, c [m].
    pub cg_to_rear_axle: f64,
    /// CG height h [m].
    pub cg_height: f64,
    /// Grade.
    pub grade: Grade,
    /// Longitudinal acceleration a_x [m/s²] (+ forward, − braking).
    pub accel: f64,
    /// Aerodynamic drag D_A [N] (+ rearward).
    pub drag: f64,
    /// Height of the drag's line of action h_a [m].
    pub drag_height: f64,
    /// Hitch longitudinal load R_hx [N] (+ rearward on the vehicle).
    pub hitch_x: f64,
    /// Hitch vertical load R_hz [N] (+ downward on the vehicle).
    pub hitch_z: f64,
    /// Hitch height h_h [m].
    pub hitch_height: f64,
    /// Hitch distance behind the rear axle d_h [m].
    pub hitch_behind_rear: f64,
}

impl AxleLoadCase {
    /// A vehicle at rest on level ground with no external loads.
    pub fn at_rest(
        mass: f64,
        gravity: f64,
        cg_to_front_axle: f64,
        cg_to_rear_axle: f64,
        cg_height: f64,
    ) -> Self {
        AxleLoadCase {
            mass,
            gravity,
            cg_to_front_axle,
            cg_to_rear_axle,
            cg_height,
            grade: Grade::level(),
            accel: 0.0,
            drag: 0.0,
            drag_height: 0.0,
            hitch_x: 0.0,
            hitch_z: 0.0,
            hitch_height: 0.0,
            hitch_behind_rear: 0.0,
        }
    }

    /// Wheelbase L = b + c [m].
    pub fn wheelbase(&self) -> f64 {
        self.cg_to_front_axle + self.cg_to_rear_axle
    }

    /// The planar problem this case is: free-rolling front and rear contacts, a lumped tractive
    /// force, the prescribed acceleration, drag and hitch loads as point loads.
    pub fn problem(&self) -> PlanarProblem {
        let h = self.cg_height;
        let mut loads = Vec::new();
        if self.drag != 0.0 {
            loads.push(PointLoad { x: 0.0, z: h - self.drag_height, fx: -self.drag, fz: 0.0 });
        }
        if self.hitch_x != 0.0 || self.hitch_z != 0.0 {
            loads.push(PointLoad {
                x: -self.cg_to_rear_axle - self.hitch_behind_rear,
                z: h - self.hitch_height,
                fx: -self.hitch_x,
                fz: self.hitch_z,
            });
        }
        PlanarProblem {
            mass: self.mass,
            gravity: self.gravity,
            grade: self.grade,
            cg_height: h,
            contacts: vec![
                Contact { x: self.cg_to_front_axle, law: ContactLaw::FreeRolling },
                Contact { x: -self.cg_to_rear_axle, law: ContactLaw::FreeRolling },
            ],
            loads,
            accel: Some(self.accel),
            lumped_traction: true,
        }
    }
}

/// Axle loads and their parts.
///
/// Two axles are statically determinate: when eq. 2-3 or 2-4 gives a negative load no quasi-static
/// answer exists (the body pitches over about the other axle), so the loads and the values made
/// from them are `None` and [`AxleLoads::pitches_over`] is set; the static split, the tractive
/// force the condition needs (ΣFx, independent of the loads) and the acceleration or grade at which
/// the lift-off begins are kept.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AxleLoads {
    /// Front axle normal load W_f [N] (Gillespie eq. 2-3); `None` when the vehicle pitches over.
    pub front_axle_n: Option<f64>,
    /// Rear axle normal load W_r [N] (Gillespie eq. 2-4); `None` when the vehicle pitches over.
    pub rear_axle_n: Option<f64>,
    /// Static front load on level ground W_fs = W c/L [N].
    pub static_front_axle_n: f64,
    /// Static rear load on level ground W_rs = W b/L [N].
    pub static_rear_axle_n: f64,
    /// Load transferred to the front axle, W_f − W_fs [N] (negative: to the rear).
    pub load_transfer_to_front_n: Option<f64>,
    /// Load transferred to the rear axle, W_r − W_rs [N].
    pub load_transfer_to_rear_n: Option<f64>,
    /// Front share W_f / (W_f + W_r) [-].
    pub front_fraction: Option<f64>,
    /// Total tractive force at the ground the condition needs [N] (+ driving, − braking).
    pub tractive_force_n: f64,
    /// Weight W [N].
    pub weight_n: f64,
    /// Axles that would need a negative load (`front`, `rear`): the vehicle lifts off there.
    pub lift_off: Vec<&'static str>,
    /// True when an axle would need a negative load: the vehicle pitches over (no quasi-static
    /// answer exists).
    pub pitches_over: bool,
    /// The longitudinal acceleration a_x [m/s²] at which the lifting axle's load reaches zero, the
    /// other conditions as given (`None` without lift-off, or when the acceleration is not what
    /// unloads it). The loads are linear in a_x, so with N₀ the load at a_x = 0 and N the load at
    /// the given a_x, a_lift = a_x N₀ / (N₀ − N); on level ground without external loads this is
    /// −g b/h for the rear axle and g c/h for the front.
    pub lift_off_accel_mps2: Option<f64>,
    /// [`AxleLoads::lift_off_accel_mps2`] in g [-].
    pub lift_off_accel_g: Option<f64>,
    /// The grade θ [deg] (uphill +) at which the lifting axle's load reaches zero, the other
    /// conditions as given (`None` without lift-off, or when the grade is not what unloads it).
    /// At rest on a grade with no external loads this is atan(c/h) uphill for the front axle and
    /// −atan(b/h) for the rear (exact trigonometry).
    pub lift_off_grade_deg: Option<f64>,
}

/// Solves the axle loads of a case (see the module docs for the equations).
///
/// ```
/// use vdyn::statics::{AxleLoadCase, Grade, axle_loads};
///
/// // 1500 kg, b = 1.2 m, c = 1.5 m, h = 0.55 m, up a 6 % grade against 500 N of drag at 0.6 m.
/// let mut case = AxleLoadCase::at_rest(1500.0, 9.81, 1.2, 1.5, 0.55);
/// case.grade = Grade::exact(0.06f64.atan());
/// case.drag = 500.0;
/// case.drag_height = 0.6;
/// let r = axle_loads(&case)?;
/// // Gillespie eq. 2-3: W_f = (W c cos θ − D_A h_a − W h sin θ) / L.
/// let (w, th) = (1500.0 * 9.81, 0.06f64.atan());
/// let wf = (w * 1.5 * th.cos() - 500.0 * 0.6 - w * 0.55 * th.sin()) / 2.7;
/// assert!((r.front_axle_n.unwrap() - wf).abs() < 1e-9);
/// assert!((r.front_axle_n.unwrap() + r.rear_axle_n.unwrap() - w * th.cos()).abs() < 1e-9);
/// # Ok::<(), vdyn::statics::StaticsError>(())
/// ```
///
/// # Errors
///
/// [`StaticsError::Invalid`] for a negative b or c, a wheelbase that is not positive, or a mass,
/// gravity or CG height out of range (from the planar solve).
pub fn axle_loads(case: &AxleLoadCase) -> Result<AxleLoads, StaticsError> {
    super::positive("wheelbase", case.wheelbase())?;
    super::non_negative("cg_to_front_axle", case.cg_to_front_axle)?;
    super::non_negative("cg_to_rear_axle", case.cg_to_rear_axle)?;
    let (wf, wr, traction, lifted) = raw_loads(case)?;
    let w = case.mass * case.gravity;
    let l = case.wheelbase();
    let wfs = w * case.cg_to_rear_axle / l;
    let wrs = w * case.cg_to_front_axle / l;
    let names = ["front", "rear"];
    let lift_off: Vec<&'static str> = lifted.iter().filter_map(|i| names.get(*i).copied()).collect();
    let pitches_over = !lift_off.is_empty();
    let (mut accel_lim, mut grade_lim) = (None, None);
    if let Some(&axle) = lifted.first() {
        let pick = |(f, r): (f64, f64)| if axle == 0 { f } else { r };
        let load = pick((wf, wr));
        // Linear in a_x: the zero crossing from the loads at a_x = 0 and at the given a_x.
        if case.accel != 0.0 {
            let (f0, r0, _, _) = raw_loads(&AxleLoadCase { accel: 0.0, ..case.clone() })?;
            let l0 = pick((f0, r0));
            if l0 > 0.0 {
                accel_lim = Some(case.accel * l0 / (l0 - load));
            }
        }
        // Not linear in θ (exact trigonometry): bisect between level ground and the given grade.
        if case.grade.angle != 0.0 {
            let small = case.grade.cos == 1.0 && case.grade.sin == case.grade.angle;
            let at = |angle: f64| -> Result<f64, StaticsError> {
                let grade = if small { Grade::small_angle(angle) } else { Grade::exact(angle) };
                let (f, r, _, _) = raw_loads(&AxleLoadCase { grade, ..case.clone() })?;
                Ok(pick((f, r)))
            };
            let (mut lo, mut hi) = (0.0, case.grade.angle);
            if at(lo)? > 0.0 {
                for _ in 0..200 {
                    let mid = 0.5 * (lo + hi);
                    if at(mid)? > 0.0 {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                grade_lim = Some((0.5 * (lo + hi)).to_degrees());
            }
        }
    }
    let standing = |x: f64| (!pitches_over).then_some(x);
    // The transfer is a difference of two solved loads: its round-off (1e-13 N at rest) is no
    // transfer.
    let transfer = |x: f64| if x.abs() <= 1e-12 * w.abs() { 0.0 } else { x };
    Ok(AxleLoads {
        front_axle_n: standing(wf),
        rear_axle_n: standing(wr),
        static_front_axle_n: wfs,
        static_rear_axle_n: wrs,
        load_transfer_to_front_n: standing(transfer(wf - wfs)),
        load_transfer_to_rear_n: standing(transfer(wr - wrs)),
        front_fraction: standing(wf / (wf + wr)),
        tractive_force_n: traction,
        weight_n: w,
        lift_off,
        pitches_over,
        lift_off_accel_mps2: accel_lim,
        lift_off_accel_g: accel_lim.map(|a| a / case.gravity),
        lift_off_grade_deg: grade_lim,
    })
}

/// The planar solution's front and rear loads (negative where the vehicle would lift off), the
/// tractive force and the lifted axles.
fn raw_loads(case: &AxleLoadCase) -> Result<(f64, f64, f64, Vec<usize>), StaticsError> {
    let s = case.problem().solve()?;
    let &[wf, wr] = s.normal_loads.as_slice() else {
        return Err(StaticsError::Singular { reason: "the two-axle problem did not give two axle loads" });
    };
    Ok((wf, wr, s.lumped_traction, s.lift_off))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Gillespie eq. 2-3 and 2-4, evaluated directly (the oracle).
    fn gillespie(c: &AxleLoadCase) -> (f64, f64) {
        let w = c.mass * c.gravity;
        let (b, cc, h, l) = (c.cg_to_front_axle, c.cg_to_rear_axle, c.cg_height, c.wheelbase());
        let (s, co) = (c.grade.sin, c.grade.cos);
        let wf = (w * cc * co
            - c.hitch_x * c.hitch_height
            - c.hitch_z * c.hitch_behind_rear
            - w / c.gravity * c.accel * h
            - c.drag * c.drag_height
            - w * h * s)
            / l;
        let wr = (w * b * co
            + c.hitch_x * c.hitch_height
            + c.hitch_z * (c.hitch_behind_rear + l)
            + w / c.gravity * c.accel * h
            + c.drag * c.drag_height
            + w * h * s)
            / l;
        (wf, wr)
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(1.0)
    }

    proptest! {
        #[test]
        fn solver_reproduces_gillespie_2_3_and_2_4(
            mass in 200.0..40000.0f64, b in 0.3..4.0f64, c in 0.3..4.0f64, h in 0.0..2.0f64,
            grade in -0.4..0.4f64, ax in -9.0..6.0f64, drag in 0.0..3000.0f64, ha in 0.0..2.0f64,
            rhx in -5000.0..5000.0f64, rhz in -3000.0..3000.0f64, hh in 0.0..1.5f64, dh in 0.0..2.0f64,
            small in proptest::bool::ANY,
        ) {
            let case = AxleLoadCase {
                mass, gravity: 9.81, cg_to_front_axle: b, cg_to_rear_axle: c, cg_height: h,
                grade: if small { Grade::small_angle(grade) } else { Grade::exact(grade) },
                accel: ax, drag, drag_height: ha, hitch_x: rhx, hitch_z: rhz, hitch_height: hh,
                hitch_behind_rear: dh,
            };
            let r = axle_loads(&case).unwrap();
            let (wf, wr) = gillespie(&case);
            let w = mass * 9.81;
            match (r.front_axle_n, r.rear_axle_n) {
                (Some(f), Some(rr)) => {
                    prop_assert!(wf >= -1e-9 * w && wr >= -1e-9 * w);
                    prop_assert!((f - wf).abs() <= 1e-9 * w, "{} vs {}", f, wf);
                    prop_assert!((rr - wr).abs() <= 1e-9 * w);
                }
                _ => prop_assert!(r.pitches_over && (wf < 0.0 || wr < 0.0), "{wf} {wr}"),
            }
        }
    }

    #[test]
    fn static_and_small_angle_grade_closed_forms() {
        let mut case = AxleLoadCase::at_rest(1500.0, 9.81, 1.2, 1.5, 0.55);
        let w = 1500.0 * 9.81;
        let r = axle_loads(&case).unwrap();
        assert!(rel(r.front_axle_n.unwrap(), w * 1.5 / 2.7) < 1e-12);
        assert!(rel(r.rear_axle_n.unwrap(), w * 1.2 / 2.7) < 1e-12);
        case.grade = Grade::small_angle(0.06);
        let r = axle_loads(&case).unwrap();
        assert!(rel(r.front_axle_n.unwrap(), w * (1.5 / 2.7 - 0.55 / 2.7 * 0.06)) < 1e-12);
        assert!(rel(r.rear_axle_n.unwrap(), w * (1.2 / 2.7 + 0.55 / 2.7 * 0.06)) < 1e-12);
    }

    #[test]
    fn lift_off_exactly_at_threshold_is_not_flagged_and_beyond_is() {
        // Rear unloads when a_x = −g b/h (level ground).
        let mut case = AxleLoadCase::at_rest(1000.0, 9.81, 1.0, 1.5, 0.5);
        case.accel = -9.81 * 1.0 / 0.5;
        let r = axle_loads(&case).unwrap();
        assert!(r.lift_off.is_empty());
        assert_eq!(r.rear_axle_n, Some(0.0));
        assert!(!r.pitches_over);
        case.accel *= 1.0 + 1e-6;
        let r = axle_loads(&case).unwrap();
        assert_eq!(r.lift_off, vec!["rear"]);
        assert!(r.pitches_over);
    }

    #[test]
    fn braking_past_the_rear_lift_off_gives_no_loads_and_the_lift_off_acceleration() {
        // 15000 N, b = 1.2 m, c = 1.5 m, h = 0.6 m, a_x = −2.5 g. Level ground, no external loads:
        // W_r = W b/L + W (h/L)(a_x/g) < 0 beyond a_x = −g b/h = −2 g (Gillespie eq. 2-4).
        let (w, g, b, c, h) = (15000.0, 9.81, 1.2, 1.5, 0.6);
        let l = b + c;
        let mut case = AxleLoadCase::at_rest(w / g, g, b, c, h);
        case.accel = -2.5 * g;
        let wr_closed = w * b / l + w * h / l * case.accel / g;
        assert!(wr_closed < 0.0);
        let r = axle_loads(&case).unwrap();
        assert_eq!(r.lift_off, vec!["rear"]);
        assert!(r.pitches_over);
        assert_eq!((r.front_axle_n, r.rear_axle_n, r.front_fraction), (None, None, None));
        assert_eq!((r.load_transfer_to_front_n, r.load_transfer_to_rear_n), (None, None));
        assert!(rel(r.lift_off_accel_mps2.unwrap(), -g * b / h) < 1e-12);
        assert!(rel(r.lift_off_accel_g.unwrap(), -b / h) < 1e-12);
        assert_eq!(r.lift_off_grade_deg, None);
        assert!(rel(r.static_rear_axle_n, w * b / l) < 1e-12);
        // Accelerating past the front lift-off, a_x = g c/h.
        case.accel = 3.0 * g;
        let r = axle_loads(&case).unwrap();
        assert_eq!(r.lift_off, vec!["front"]);
        assert!(rel(r.lift_off_accel_mps2.unwrap(), g * c / h) < 1e-12);
    }

    #[test]
    fn a_grade_past_the_tipping_angle_gives_no_loads_and_the_tipping_grade() {
        // At rest, W_f = W (c cos θ − h sin θ)/L vanishes at tan θ = c/h (uphill), and W_r =
        // W (b cos θ + h sin θ)/L at tan θ = −b/h (downhill).
        let (m, g, b, c, h) = (1500.0, 9.81, 1.2, 1.5, 0.6);
        let mut case = AxleLoadCase::at_rest(m, g, b, c, h);
        case.grade = Grade::exact(10.0f64.atan()); // 1000 %
        let r = axle_loads(&case).unwrap();
        assert_eq!(r.lift_off, vec!["front"]);
        assert_eq!((r.front_axle_n, r.rear_axle_n), (None, None));
        assert!((r.lift_off_grade_deg.unwrap() - (c / h).atan().to_degrees()).abs() < 1e-6);
        assert_eq!(r.lift_off_accel_mps2, None);
        case.grade = Grade::exact(-(10.0f64.atan()));
        let r = axle_loads(&case).unwrap();
        assert_eq!(r.lift_off, vec!["rear"]);
        assert!((r.lift_off_grade_deg.unwrap() + (b / h).atan().to_degrees()).abs() < 1e-6);
        // Below the tipping angle the loads are Gillespie's.
        case.grade = Grade::exact(0.9 * (c / h).atan());
        let r = axle_loads(&case).unwrap();
        let (s, co) = (case.grade.sin, case.grade.cos);
        assert!(rel(r.front_axle_n.unwrap(), m * g * (c * co - h * s) / (b + c)) < 1e-12);
        assert_eq!(r.lift_off_grade_deg, None);
    }
}
