//! Dry (Coulomb) friction: a block pulled on a rough floor or on an incline, the pull at an angle.
//!
//! Lecture "Sliding and Rolling Friction" / "Friction in a nutshell", with the incline and the
//! inclined pull of the same free-body diagram. Axes: +x along the floor, up the slope on an
//! incline θ (0 ≤ θ < 90°); +z normal to the floor, away from it. The pull P is signed along x
//! and tilted by φ away from the floor (φ above the horizontal, or above the slope on an incline;
//! φ < 0 presses the block into the floor). With weight W:
//!
//! - ΣFz = 0: N = W cos θ − |P| sin φ [N]. N ≤ 0 means the pull lifts the block off the floor:
//!   no contact, no friction, no quasi-static answer (flagged, no load reported). It begins at
//!   |P| = W cos θ / sin φ (φ > 0).
//! - The drive along the slope T = P cos φ − W sin θ [N] (+ up the slope).
//! - While |T| < μs N the block stays (static, F = −T); at |T| = μs N slip is impending
//!   (F = −T, the limiting static friction); beyond it the block slides in the sense of T with
//!   kinetic friction F = −sgn(T) μk N and accelerates at a = (T + F)/m, m = W/g [m/s²].
//!
//! Forces in N, accelerations in m/s², angles in radians.

use super::StaticsError;
use serde::Serialize;

/// The block and its pull (SI).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FrictionBlock {
    /// Weight W [N].
    pub weight: f64,
    /// Gravity g [m/s²] (for the mass W/g).
    pub gravity: f64,
    /// Pull P [N] (+ along +x, up the slope on an incline).
    pub pull: f64,
    /// Static coefficient μs.
    pub mu_s: f64,
    /// Kinetic coefficient μk (≤ μs expected).
    pub mu_k: f64,
    /// Angle φ of the pull away from the floor [rad], in (−π/2, π/2): above the horizontal on
    /// level ground, above the slope on an incline; negative presses the block down.
    pub pull_angle: f64,
    /// Incline θ [rad], in [0, π/2); +x points up the slope.
    pub incline: f64,
}

impl FrictionBlock {
    /// A block pulled horizontally on level ground.
    pub fn level(weight: f64, gravity: f64, pull: f64, mu_s: f64, mu_k: f64) -> Self {
        Self { weight, gravity, pull, mu_s, mu_k, pull_angle: 0.0, incline: 0.0 }
    }
}

/// Static, impending, sliding, or lifted off the floor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BlockState {
    /// Friction holds the block: |T| < μs N.
    Static,
    /// |T| = μs N: the limiting static friction.
    Impending,
    /// |T| > μs N: kinetic friction.
    Sliding,
    /// N ≤ 0: the pull lifts the block off the floor.
    LiftsOff,
}

/// The sense in which the block slides or is about to slip.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum SlideDirection {
    /// Along +x on level ground.
    #[serde(rename = "+x")]
    PlusX,
    /// Along −x on level ground.
    #[serde(rename = "-x")]
    MinusX,
    /// Up the slope (+x on an incline).
    #[serde(rename = "up_slope")]
    UpSlope,
    /// Down the slope (−x on an incline).
    #[serde(rename = "down_slope")]
    DownSlope,
}

/// The result for a [`FrictionBlock`]. The loads are `None` when the block lifts off.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FrictionResult {
    /// Static, impending, sliding or lifts off.
    pub state: BlockState,
    /// Sense of the slide (sliding) or of the impending slip; `None` otherwise.
    pub direction: Option<SlideDirection>,
    /// Friction force [N] (+ along +x; opposes the drive T).
    pub friction_n: Option<f64>,
    /// Normal load N = W cos θ − |P| sin φ [N].
    pub normal_n: Option<f64>,
    /// Acceleration along the floor [m/s²] (+ along +x).
    pub accel_mps2: Option<f64>,
    /// The limiting static friction μs N [N].
    pub max_static_friction_n: Option<f64>,
    /// The drive along the floor T = P cos φ − W sin θ [N] (+ along +x).
    pub drive_n: f64,
    /// The pull |P| = W cos θ / sin φ at which the block lifts off (φ > 0 only) [N].
    pub lift_off_pull_n: Option<f64>,
}

/// Pulls the block (see the module docs for the equations).
///
/// ```
/// use vdyn::statics::{BlockState, FrictionBlock, pull_block};
///
/// // 100 N block, μs = 0.4, μk = 0.3: a 30 N pull is held, a 50 N pull slides it at
/// // a = (P − μk W)/m.
/// let held = pull_block(&FrictionBlock::level(100.0, 9.81, 30.0, 0.4, 0.3))?;
/// assert_eq!(held.state, BlockState::Static);
/// assert!((held.friction_n.unwrap() + 30.0).abs() < 1e-12);
/// let slides = pull_block(&FrictionBlock::level(100.0, 9.81, 50.0, 0.4, 0.3))?;
/// assert_eq!(slides.state, BlockState::Sliding);
/// assert!((slides.accel_mps2.unwrap() - (50.0 - 30.0) / (100.0 / 9.81)).abs() < 1e-12);
/// # Ok::<(), vdyn::statics::StaticsError>(())
/// ```
///
/// # Errors
///
/// [`StaticsError::Invalid`] for a weight or gravity that is not positive, a negative μs or μk,
/// a pull that is not finite, a pull angle outside (−90°, 90°) or an incline outside [0°, 90°).
pub fn pull_block(b: &FrictionBlock) -> Result<FrictionResult, StaticsError> {
    super::positive("weight", b.weight)?;
    super::positive("gravity", b.gravity)?;
    super::non_negative("mu_s", b.mu_s)?;
    super::non_negative("mu_k", b.mu_k)?;
    if !b.pull.is_finite() {
        return Err(StaticsError::Invalid { name: "pull", value: b.pull, expected: "a finite force" });
    }
    if !(b.pull_angle.is_finite() && b.pull_angle.abs() < std::f64::consts::FRAC_PI_2) {
        return Err(StaticsError::Invalid {
            name: "pull_angle",
            value: b.pull_angle,
            expected: "an angle strictly between -90 deg and 90 deg",
        });
    }
    if !(b.incline.is_finite() && (0.0..std::f64::consts::FRAC_PI_2).contains(&b.incline)) {
        return Err(StaticsError::Invalid {
            name: "incline",
            value: b.incline,
            expected: "an angle from 0 deg up to (not including) 90 deg",
        });
    }
    let (sin_phi, cos_phi) = b.pull_angle.sin_cos();
    let (sin_th, cos_th) = b.incline.sin_cos();
    let lift_off_pull_n = (sin_phi > 0.0).then(|| b.weight * cos_th / sin_phi);
    let n = b.weight * cos_th - b.pull.abs() * sin_phi;
    let drive = b.pull * cos_phi - b.weight * sin_th;
    let scale = b.weight.max(b.pull.abs());
    if n <= 1e-12 * scale {
        return Ok(FrictionResult {
            state: BlockState::LiftsOff,
            direction: None,
            friction_n: None,
            normal_n: None,
            accel_mps2: None,
            max_static_friction_n: None,
            drive_n: drive,
            lift_off_pull_n,
        });
    }
    let fs = b.mu_s * n;
    let t = drive.abs();
    let tol = 1e-12 * scale;
    let s = if drive >= 0.0 { 1.0 } else { -1.0 };
    let sense = match (b.incline > 0.0, s > 0.0) {
        (false, true) => SlideDirection::PlusX,
        (false, false) => SlideDirection::MinusX,
        (true, true) => SlideDirection::UpSlope,
        (true, false) => SlideDirection::DownSlope,
    };
    let (state, direction, friction, accel) = if (t - fs).abs() <= tol {
        (BlockState::Impending, (t > 0.0).then_some(sense), -drive, 0.0)
    } else if t < fs {
        (BlockState::Static, None, -drive, 0.0)
    } else {
        let fk = b.mu_k * n;
        (BlockState::Sliding, Some(sense), -s * fk, s * (t - fk) / (b.weight / b.gravity))
    };
    Ok(FrictionResult {
        state,
        direction,
        friction_n: Some(friction),
        normal_n: Some(n),
        accel_mps2: Some(accel),
        max_static_friction_n: Some(fs),
        drive_n: drive,
        lift_off_pull_n,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn coulomb_law(w in 1.0..1e4f64, frac in 0.0..3.0f64, mu_s in 0.05..1.5f64, kin in 0.1..1.0f64) {
            let p = frac * mu_s * w;
            let r = pull_block(&FrictionBlock::level(w, 9.81, p, mu_s, kin * mu_s)).unwrap();
            if frac < 1.0 - 1e-9 {
                prop_assert_eq!(r.state, BlockState::Static);
                prop_assert!((r.friction_n.unwrap() + p).abs() < 1e-9 * w);
            } else if frac > 1.0 + 1e-9 {
                prop_assert_eq!(r.state, BlockState::Sliding);
                let a = r.accel_mps2.unwrap();
                prop_assert!((a - (p - kin * mu_s * w) * 9.81 / w).abs() < 1e-9 * a.abs().max(1.0));
            }
        }

        /// On an incline with an inclined pull: N, the drive and the acceleration against the
        /// closed forms written out here.
        #[test]
        fn incline_and_pull_angle(
            w in 1.0..1e4f64, p in -2.0..2.0f64, phi in -1.4..1.4f64, th in 0.0..1.4f64,
            mu_s in 0.0..1.5f64, kin in 0.0..1.0f64,
        ) {
            let (p, mu_k) = (p * w, kin * mu_s);
            let b = FrictionBlock { weight: w, gravity: 9.81, pull: p, mu_s, mu_k, pull_angle: phi, incline: th };
            let r = pull_block(&b).unwrap();
            let n = w * th.cos() - p.abs() * phi.sin();
            let t = p * phi.cos() - w * th.sin();
            prop_assert!((r.drive_n - t).abs() < 1e-9 * w);
            if n < -1e-9 * w {
                prop_assert_eq!(r.state, BlockState::LiftsOff);
                prop_assert!(r.normal_n.is_none() && r.friction_n.is_none() && r.accel_mps2.is_none());
            } else if n > 1e-9 * w {
                prop_assert!((r.normal_n.unwrap() - n).abs() < 1e-9 * w);
                if t.abs() < mu_s * n - 1e-9 * w {
                    prop_assert_eq!(r.state, BlockState::Static);
                    prop_assert!((r.friction_n.unwrap() + t).abs() < 1e-9 * w);
                } else if t.abs() > mu_s * n + 1e-9 * w {
                    prop_assert_eq!(r.state, BlockState::Sliding);
                    let a = (t - t.signum() * mu_k * n) * 9.81 / w;
                    prop_assert!((r.accel_mps2.unwrap() - a).abs() < 1e-9 * a.abs().max(1.0));
                }
            }
        }
    }

    fn block(pull: f64) -> FrictionBlock {
        FrictionBlock::level(100.0, 9.81, pull, 0.4, 0.3)
    }

    #[test]
    fn three_states_at_and_around_the_threshold() {
        assert_eq!(pull_block(&block(39.0)).unwrap().state, BlockState::Static);
        assert_eq!(pull_block(&block(40.0)).unwrap().state, BlockState::Impending);
        let s = pull_block(&block(41.0)).unwrap();
        assert_eq!(s.state, BlockState::Sliding);
        assert_eq!(s.direction, Some(SlideDirection::PlusX));
        assert!((s.friction_n.unwrap() + 30.0).abs() < 1e-12);
        assert!((s.accel_mps2.unwrap() - 11.0 / (100.0 / 9.81)).abs() < 1e-12);
        assert_eq!(pull_block(&block(-41.0)).unwrap().direction, Some(SlideDirection::MinusX));
    }

    #[test]
    fn pull_at_thirty_degrees_lightens_the_block() {
        // W = 100 N, P = 40 N at 30°: N = 100 − 40 · 0.5 = 80 N, T = 40 cos 30° = 34.64 N > 0.4 · 80.
        let b = FrictionBlock { pull_angle: 30f64.to_radians(), ..block(40.0) };
        let r = pull_block(&b).unwrap();
        assert!((r.normal_n.unwrap() - 80.0).abs() < 1e-9);
        assert_eq!(r.state, BlockState::Sliding);
        let a = (40.0 * 30f64.to_radians().cos() - 0.3 * 80.0) / (100.0 / 9.81);
        assert!((r.accel_mps2.unwrap() - a).abs() < 1e-9);
        assert!((r.lift_off_pull_n.unwrap() - 200.0).abs() < 1e-9);
        // Pushed down at 30° with the same force: N = 120 N, μs N = 48 N > 34.64 N holds it.
        let r = pull_block(&FrictionBlock { pull_angle: -30f64.to_radians(), ..block(40.0) }).unwrap();
        assert!((r.normal_n.unwrap() - 120.0).abs() < 1e-9);
        assert_eq!(r.state, BlockState::Static);
        assert!(r.lift_off_pull_n.is_none());
    }

    #[test]
    fn incline_holds_slides_down_and_up() {
        let th = 20f64.to_radians();
        let on = |pull: f64| pull_block(&FrictionBlock { incline: th, ..block(pull) }).unwrap();
        // No pull: tan 20° = 0.364 < 0.4 holds; F = +W sin θ up the slope.
        let r = on(0.0);
        assert_eq!(r.state, BlockState::Static);
        assert!((r.friction_n.unwrap() - 100.0 * th.sin()).abs() < 1e-9);
        // Pulled down the slope: slides down with kinetic friction up the slope.
        let r = on(-10.0);
        assert_eq!((r.state, r.direction), (BlockState::Sliding, Some(SlideDirection::DownSlope)));
        let a = (-10.0 - 100.0 * th.sin() + 0.3 * 100.0 * th.cos()) / (100.0 / 9.81);
        assert!((r.accel_mps2.unwrap() - a).abs() < 1e-9);
        // Pulled up hard: slides up.
        let r = on(80.0);
        assert_eq!((r.state, r.direction), (BlockState::Sliding, Some(SlideDirection::UpSlope)));
        // Exactly W (sin θ + μs cos θ) up the slope: impending, up.
        let r = on(100.0 * (th.sin() + 0.4 * th.cos()));
        assert_eq!((r.state, r.direction), (BlockState::Impending, Some(SlideDirection::UpSlope)));
    }

    #[test]
    fn lift_off_reports_no_load() {
        // 60° pull of 120 N on 100 N: N = 100 − 120 sin 60° < 0.
        let r = pull_block(&FrictionBlock { pull_angle: 60f64.to_radians(), ..block(120.0) }).unwrap();
        assert_eq!(r.state, BlockState::LiftsOff);
        assert_eq!(r.normal_n, None);
        assert!((r.lift_off_pull_n.unwrap() - 100.0 / 60f64.to_radians().sin()).abs() < 1e-9);
        // At exactly the lift-off pull N = 0: lifted off, not a zero-friction slide.
        let p = 100.0 / 45f64.to_radians().sin();
        let r = pull_block(&FrictionBlock { pull_angle: 45f64.to_radians(), ..block(p) }).unwrap();
        assert_eq!(r.state, BlockState::LiftsOff);
    }

    #[test]
    fn bad_angles_are_named() {
        let e = pull_block(&FrictionBlock { incline: -0.1, ..block(1.0) }).unwrap_err();
        assert!(e.to_string().contains("incline"), "{e}");
        let e = pull_block(&FrictionBlock { pull_angle: 2.0, ..block(1.0) }).unwrap_err();
        assert!(e.to_string().contains("pull_angle"), "{e}");
    }
}
