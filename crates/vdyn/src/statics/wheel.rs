//! A wheel or other rolling body on a rough incline: rolling without slip, or sliding.
//!
//! Lecture "Examples: wheel being pulled in pure roll", "wheel rolling down the incline with
//! friction", "show that when the wheel rolls down the incline with sliding, x > Rθ", and
//! "Force analysis of rolling body".
//!
//! Axes: x along the surface, down the slope (+x); θ is the spin angle, positive in the sense that
//! rolls the body towards +x, so rolling without slip is x = Rθ. Forces on the body: weight W = m g
//! at the centre (W sin α along x, W cos α into the surface); a pull P parallel to the surface at
//! height H above the contact (H = 2R is the top of the rim, the lecture's "F"); a torque T about
//! the axle (+ in the rolling sense); the ground's normal load N and friction F (+ along +x) at the
//! contact. Equations (lecture's ṗx, ṗz, ḣy):
//!
//! ```text
//! m ẍ = W sin α + P + F
//! 0   = N − W cos α
//! J θ̈ = P (H − R) − F R + T
//! ```
//!
//! and one contact law: rolling, ẍ = R θ̈ (then F is whatever it must be, and it needs
//! μ ≥ |F|/N); or sliding, F = ∓μk N opposing the slip of the contact point (which from rest has
//! the sign of the friction rolling would have needed). Rolling holds while |F| ≤ μs N.
//!
//! Closed forms (tests): the disk pulled at the rim on level ground, F = +P/3 (forward, i.e. the
//! lecture's F_s = −F/3 with F_s drawn rearward) and ẍ = 4P/(3m); the disk on an incline,
//! ẍ = (2/3) g sin α, F = −(1/3) m g sin α, no slip while tan α ≤ 3 μs (the lecture writes μk in
//! this inequality; static friction is what holds a rolling contact). In general
//! ẍ = (W sin α + P H/R + T/R)/(m + J/R²) and, with P = T = 0, tan α_max = μs (J + m R²)/J.
//!
//! The no-slip inclines. Rolling needs F = m ẍ − W sin α − P; with ẍ above this is
//! F(α) = F₀ − κ W sin α, κ = (J/R²)/(m + J/R²), F₀ = m (P H/R + T/R)/(m + J/R²) − P (independent
//! of α), and N = W cos α. Rolling holds while |F₀ − κ W sin α| ≤ μs W cos α, that is
//!
//! ```text
//! κ W sin α − μs W cos α ≤ F₀      (F ≥ −μs N: friction up the slope holds; α ≤ α_max)
//! κ W sin α + μs W cos α ≥ F₀      (F ≤ +μs N: friction down the slope holds; α ≥ α_min)
//! ```
//!
//! With ρ = W √(κ² + μs²) and φ = atan(μs/κ): α_max = φ + asin(F₀/ρ) and α_min = asin(F₀/ρ) − φ
//! (clamped to 0°), for 0 ≤ α < 90° (the body faces down the slope). Without pull or torque F₀ = 0
//! and this is the lecture's tan α ≤ μs/κ; a drive or brake torque makes the set a band, which is
//! empty when the two edges cross. For a uniform disc (J = m R²/2, κ = 1/3, P = 0) F₀ = 2T/(3R):
//! |m g sin α/3 − 2T/(3R)| ≤ μs m g cos α.
//!
//! Rolling resistance (lecture "Force analysis of rolling body"): with the normal load's resultant
//! a distance a ahead of the contact, W a = P r cos θ ≈ P r, so P ≈ W a / r, and the resisting
//! torque is T = N a; a is the coefficient of rolling resistance, a length.

use super::StaticsError;
use nalgebra::{Matrix4, Vector4};
use serde::Serialize;

/// A standard shape, fixing J = k m R².
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Shape {
    /// Solid disk or cylinder, k = 1/2.
    Disk,
    /// Thin ring or hoop, k = 1.
    Ring,
    /// Solid sphere, k = 2/5.
    Sphere,
    /// Thin spherical shell, k = 2/3.
    Shell,
}

crate::suggest::named_choices!(Shape, "shape", { Disk => "disk", Ring => "ring", Sphere => "sphere", Shell => "shell" });

impl Shape {
    /// k = J / (m R²).
    pub fn inertia_factor(self) -> f64 {
        match self {
            Shape::Disk => 0.5,
            Shape::Ring => 1.0,
            Shape::Sphere => 0.4,
            Shape::Shell => 2.0 / 3.0,
        }
    }
}

/// The rolling body and its loads (SI).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RollingBody {
    /// Mass m [kg].
    pub mass: f64,
    /// Gravity g [m/s²].
    pub gravity: f64,
    /// Rolling radius R [m].
    pub radius: f64,
    /// Spin inertia about the axle J [kg·m²].
    pub inertia: f64,
    /// Incline α [rad] (the body rolls down; +x is down the slope).
    pub incline: f64,
    /// Pull P parallel to the surface [N] (+ along +x).
    pub pull: f64,
    /// Height of the pull above the contact H [m] (R: at the axle; 2R: top of the rim).
    pub pull_height: f64,
    /// Torque about the axle [N·m] (+ in the rolling sense).
    pub torque: f64,
    /// Static friction coefficient μs, if known. Without it μk serves as the slip threshold (the
    /// lecture's condition (1/3) tan α < μk); without either, rolling is assumed.
    pub mu_s: Option<f64>,
    /// Kinetic friction coefficient μk (defaults to μs).
    pub mu_k: Option<f64>,
    /// Coefficient of rolling resistance a [m], if given.
    pub rolling_resistance_length: Option<f64>,
    /// Time from rest at which x and Rθ are reported [s].
    pub time: f64,
}

/// The motion of a [`RollingBody`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WheelSolution {
    /// Whether the body rolls without slip (false: it slides, with kinetic friction).
    pub rolls_without_slip: bool,
    /// Acceleration of the centre along +x, ẍ [m/s²].
    pub accel_mps2: f64,
    /// Angular acceleration θ̈ [rad/s²] (+ in the rolling sense).
    pub angular_accel_radps2: f64,
    /// R θ̈ [m/s²]: equals ẍ when rolling; less than ẍ when sliding forward.
    pub r_angular_accel_mps2: f64,
    /// Friction at the contact [N] (+ along +x).
    pub friction_n: f64,
    /// Normal load [N].
    pub normal_n: f64,
    /// Friction coefficient rolling without slip needs, |F_roll|/N [-].
    pub required_mu: f64,
    /// Gentlest incline [deg] in [0°, 90°) on which this body (with these pull and torque) rolls
    /// without slip for μs (0 when it rolls on level ground); `None` without μs, or when no incline
    /// lets it roll without slip (see the module docs for the band).
    pub min_incline_no_slip_deg: Option<f64>,
    /// Steepest incline [deg] in [0°, 90°) on which this body (with these pull and torque) still
    /// rolls without slip for μs; `None` without μs, or when no incline lets it roll without slip.
    pub max_incline_no_slip_deg: Option<f64>,
    /// Distance the centre travels from rest in `time_s`, x = ẍ t²/2 [m].
    pub x_m: f64,
    /// Arc rolled off in `time_s`, R θ = R θ̈ t²/2 [m]; x > Rθ shows skidding, x < Rθ wheelspin.
    pub r_theta_m: f64,
    /// The time used for x and Rθ [s].
    pub time_s: f64,
    /// The friction the rolling solution would need [N] (+ along +x).
    pub rolling_friction_n: f64,
    /// Force to keep the body rolling against rolling resistance, P ≈ N a / r [N].
    pub rolling_resistance_force_n: Option<f64>,
    /// Rolling-resistance torque T = N a [N·m].
    pub rolling_resistance_torque_nm: Option<f64>,
    /// What is doubtful about this answer (written as their messages in JSON).
    pub warnings: Vec<WheelWarning>,
}

/// Something doubtful about a [`WheelSolution`], though the numbers are still given.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum WheelWarning {
    /// The rolling-resistance length a is more than 0.1 of the radius R: P ≈ N a / r assumes
    /// a ≪ r and is only approximate.
    RollingResistanceNotSmall {
        /// The rolling-resistance length a [m].
        length_m: f64,
        /// The radius R [m].
        radius_m: f64,
    },
}

impl std::fmt::Display for WheelWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            WheelWarning::RollingResistanceNotSmall { length_m, radius_m } => write!(
                f,
                "rolling-resistance length a = {length_m} m is more than 0.1 R (R = {radius_m} m): P ≈ N a / r assumes a ≪ r and is only approximate here"
            ),
        }
    }
}

impl Serialize for WheelWarning {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

/// Above this ratio a / R the rolling-resistance result is flagged: P ≈ N a / r drops cos θ of the
/// lecture's W a = P r cos θ, with sin θ = a / r, so it holds only for a ≪ r (at a = 0.1 r the
/// error in P is 0.5 %).
pub const ROLLING_RESISTANCE_SMALL_RATIO: f64 = 0.1;

/// Solves the 4×4 system (ẍ, θ̈, F, N) with the rolling law or with F = `sliding` · N.
fn solve(b: &RollingBody, sliding: Option<f64>) -> Result<(f64, f64, f64, f64), StaticsError> {
    let (r, m, j) = (b.radius, b.mass, b.inertia);
    let w = m * b.gravity;
    let law = match sliding {
        None => [1.0, -r, 0.0, 0.0],
        Some(k) => [0.0, 0.0, 1.0, -k],
    };
    #[rustfmt::skip]
    let a = Matrix4::new(
        m,   0.0, -1.0, 0.0,
        0.0, 0.0, 0.0,  1.0,
        0.0, j,   r,    0.0,
        law[0], law[1], law[2], law[3],
    );
    let rhs = Vector4::new(
        w * b.incline.sin() + b.pull,
        w * b.incline.cos(),
        b.pull * (b.pull_height - r) + b.torque,
        0.0,
    );
    let x =
        a.lu().solve(&rhs).ok_or(StaticsError::Singular { reason: "the wheel equations are singular" })?;
    Ok((x.x, x.y, x.z, x.w))
}

/// Rolls or slides the body (see the module docs).
///
/// ```
/// use vdyn::statics::{RollingBody, Shape, roll};
///
/// // A uniform disc (J = m R²/2) down a 20° incline with μs = 0.5 rolls: ẍ = (2/3) g sin α.
/// let (m, r, alpha) = (10.0, 0.3, 20f64.to_radians());
/// let body = RollingBody {
///     mass: m,
///     gravity: 9.81,
///     radius: r,
///     inertia: Shape::Disk.inertia_factor() * m * r * r,
///     incline: alpha,
///     pull: 0.0,
///     pull_height: r,
///     torque: 0.0,
///     mu_s: Some(0.5),
///     mu_k: Some(0.4),
///     rolling_resistance_length: None,
///     time: 1.0,
/// };
/// let s = roll(&body)?;
/// assert!(s.rolls_without_slip);
/// assert!((s.accel_mps2 - 2.0 / 3.0 * 9.81 * alpha.sin()).abs() < 1e-12);
/// # Ok::<(), vdyn::statics::StaticsError>(())
/// ```
///
/// # Errors
///
/// [`StaticsError::Invalid`] for a mass, radius or inertia that is not positive, a negative pull
/// height or friction coefficient, an incline outside (−90°, 90°), or another input out of its
/// range; [`StaticsError::Singular`] when the equations of motion are singular.
pub fn roll(b: &RollingBody) -> Result<WheelSolution, StaticsError> {
    super::positive("mass", b.mass)?;
    super::positive("radius", b.radius)?;
    super::positive("inertia", b.inertia)?;
    super::non_negative("pull_height", b.pull_height)?;
    if !(b.incline.is_finite() && b.incline.abs() < std::f64::consts::FRAC_PI_2) {
        return Err(StaticsError::Invalid {
            name: "incline",
            value: b.incline,
            expected: "an angle between −90° and 90°",
        });
    }
    if let Some(mu) = b.mu_s {
        super::non_negative("mu_s", mu)?;
    }
    if let Some(mu) = b.mu_k {
        super::non_negative("mu_k", mu)?;
    }
    let mut warnings = Vec::new();
    if let Some(len) = b.rolling_resistance_length {
        super::non_negative("rolling_resistance_length", len)?;
        if len >= b.radius {
            return Err(StaticsError::Invalid {
                name: "rolling_resistance_length",
                value: len,
                expected: "a length smaller than the radius (P ≈ N a / r holds only for a ≪ r)",
            });
        }
        if len > ROLLING_RESISTANCE_SMALL_RATIO * b.radius {
            warnings.push(WheelWarning::RollingResistanceNotSmall { length_m: len, radius_m: b.radius });
        }
    }
    if !(b.time.is_finite() && b.time > 0.0) {
        return Err(StaticsError::Invalid { name: "time", value: b.time, expected: "a time > 0" });
    }
    let (a_roll, al_roll, f_roll, n) = solve(b, None)?;
    let mu_s = b.mu_s.or(b.mu_k);
    let req = if n > 0.0 { f_roll.abs() / n } else { f64::INFINITY };
    // At exactly μs = required μ the contact holds (impending slip); round-off is not slip.
    let rolls = match mu_s {
        None => true,
        Some(mu) => req <= mu * (1.0 + 1e-12) + 1e-15,
    };
    let (a, al, f) = if rolls {
        (a_roll, al_roll, f_roll)
    } else {
        let mu_k = b.mu_k.or(mu_s).unwrap_or(0.0);
        let (a, al, f, _) = solve(b, Some(f_roll.signum() * mu_k))?;
        (a, al, f)
    };
    let band = match mu_s {
        None => None,
        Some(mu) => no_slip_band(b, mu),
    };
    let t = b.time;
    Ok(WheelSolution {
        rolls_without_slip: rolls,
        accel_mps2: a,
        angular_accel_radps2: al,
        r_angular_accel_mps2: b.radius * al,
        friction_n: f,
        normal_n: n,
        required_mu: req,
        min_incline_no_slip_deg: band.map(|(lo, _)| lo.to_degrees()),
        max_incline_no_slip_deg: band.map(|(_, hi)| hi.to_degrees()),
        x_m: 0.5 * a * t * t,
        r_theta_m: 0.5 * b.radius * al * t * t,
        time_s: t,
        rolling_friction_n: f_roll,
        rolling_resistance_force_n: b.rolling_resistance_length.map(|len| n * len / b.radius),
        rolling_resistance_torque_nm: b.rolling_resistance_length.map(|len| n * len),
        warnings,
    })
}

/// The inclines [rad] in [0, π/2) on which the body rolls without slip for `mu`, as (α_min,
/// α_max), or `None` when there are none (closed form in the module docs).
fn no_slip_band(b: &RollingBody, mu: f64) -> Option<(f64, f64)> {
    let (m, r) = (b.mass, b.radius);
    let w = m * b.gravity;
    let jr = b.inertia / (r * r);
    let kappa = jr / (m + jr);
    let f0 = m * (b.pull * b.pull_height / r + b.torque / r) / (m + jr) - b.pull;
    let rho = w * kappa.hypot(mu);
    let phi = mu.atan2(kappa);
    let half = std::f64::consts::FRAC_PI_2;
    // Both constraints are sinusoids in α; s = F₀/ρ. Beyond ±1 one holds everywhere or nowhere.
    let ratio = f0 / rho;
    let (hi, lo) = if ratio >= 1.0 {
        (half, f64::INFINITY) // κ W sin α + μ W cos α ≤ ρ < F₀: friction down the slope never suffices
    } else if ratio <= -1.0 {
        (f64::NEG_INFINITY, 0.0)
    } else {
        // F ≥ −μN holds for α ≤ φ + asin s; F ≤ μN for asin s − φ ≤ α ≤ π − asin s − φ.
        let s = ratio.asin();
        ((phi + s).min(std::f64::consts::PI - s - phi), (s - phi).max(0.0))
    };
    let hi = hi.min(half);
    (lo <= hi && hi >= 0.0).then_some((lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn rolling_and_sliding_closed_forms(
            m in 0.5..100.0f64, r in 0.05..1.0f64, k in 0.2..1.0f64, deg in -40.0..40.0f64,
            p in -50.0..50.0f64, hfac in 0.0..2.0f64, t in -20.0..20.0f64, mu_s in 0.05..1.0f64, kin in 0.3..1.0f64,
        ) {
            let g = 9.81;
            let j = k * m * r * r;
            let al = deg.to_radians();
            let h = hfac * r;
            let body = RollingBody {
                mass: m, gravity: g, radius: r, inertia: j, incline: al, pull: p, pull_height: h, torque: t,
                mu_s: Some(mu_s), mu_k: Some(kin * mu_s), rolling_resistance_length: None, time: 1.0,
            };
            let s = roll(&body).unwrap();
            let w = m * g;
            // Rolling: ẍ = (W sin α + P H/R + T/R)/(m + J/R²), F = m ẍ − W sin α − P.
            let a_roll = (w * al.sin() + p * h / r + t / r) / (m + j / (r * r));
            let f_roll = m * a_roll - w * al.sin() - p;
            let n = w * al.cos();
            prop_assert!((s.rolling_friction_n - f_roll).abs() <= 1e-9 * (w + p.abs() + t.abs() / r));
            if f_roll.abs() < mu_s * n * (1.0 - 1e-9) {
                prop_assert!(s.rolls_without_slip);
                prop_assert!((s.accel_mps2 - a_roll).abs() <= 1e-9 * a_roll.abs().max(1.0));
            } else if f_roll.abs() > mu_s * n * (1.0 + 1e-9) {
                prop_assert!(!s.rolls_without_slip);
                let f = f_roll.signum() * kin * mu_s * n;
                let a = (w * al.sin() + p + f) / m;
                let alpha = (p * (h - r) - f * r + t) / j;
                prop_assert!((s.friction_n - f).abs() <= 1e-9 * w);
                prop_assert!((s.accel_mps2 - a).abs() <= 1e-9 * a.abs().max(1.0));
                prop_assert!((s.angular_accel_radps2 - alpha).abs() <= 1e-9 * alpha.abs().max(1.0));
                // Kinetic friction opposes the slip velocity of the contact, ẋ − R θ̇.
                prop_assert!(f * (a - r * alpha) <= 1e-9 * w);
            }
        }
    }

    fn disk(incline: f64, pull: f64, h: f64, mu: Option<f64>) -> RollingBody {
        RollingBody {
            mass: 10.0,
            gravity: 9.81,
            radius: 0.3,
            inertia: 0.5 * 10.0 * 0.09,
            incline,
            pull,
            pull_height: h,
            torque: 0.0,
            mu_s: mu,
            mu_k: mu.map(|m| m * 0.8),
            rolling_resistance_length: None,
            time: 1.0,
        }
    }

    #[test]
    fn disk_pulled_at_the_rim_friction_is_a_third_forward() {
        let s = roll(&disk(0.0, 30.0, 0.6, None)).unwrap();
        assert!((s.friction_n - 10.0).abs() < 1e-12);
        assert!((s.accel_mps2 - 4.0 * 30.0 / 30.0).abs() < 1e-12);
    }

    #[test]
    fn disk_down_an_incline_two_thirds_g_sin() {
        let alpha = 0.3f64;
        let s = roll(&disk(alpha, 0.0, 0.0, Some(0.5))).unwrap();
        assert!(s.rolls_without_slip);
        assert!((s.accel_mps2 - 2.0 / 3.0 * 9.81 * alpha.sin()).abs() < 1e-12);
        assert!((s.friction_n + 10.0 * 9.81 * alpha.sin() / 3.0).abs() < 1e-12);
        assert!((s.max_incline_no_slip_deg.unwrap() - (1.5f64).atan().to_degrees()).abs() < 1e-12);
    }

    #[test]
    fn slip_boundary_exactly_at_tan_alpha_equals_three_mu() {
        let mu: f64 = 0.2;
        let alpha = (3.0f64 * mu).atan();
        assert!(roll(&disk(alpha, 0.0, 0.0, Some(mu))).unwrap().rolls_without_slip);
        let s = roll(&disk(alpha * (1.0 + 1e-6), 0.0, 0.0, Some(mu))).unwrap();
        assert!(!s.rolls_without_slip);
        // Sliding: x > Rθ, kinetic friction μk N up the slope.
        assert!(s.x_m > s.r_theta_m);
        assert!((s.friction_n + 0.16 * s.normal_n).abs() < 1e-9);
    }

    #[test]
    fn mu_k_alone_is_the_slip_threshold_as_in_the_lecture() {
        // tan 0.5 = 0.546 < 3 × 0.2 rolls; tan 0.6 = 0.684 > 0.6 slips.
        let mut b = disk(0.5, 0.0, 0.0, None);
        b.mu_k = Some(0.2);
        assert!(roll(&b).unwrap().rolls_without_slip);
        b.incline = 0.6;
        let s = roll(&b).unwrap();
        assert!(!s.rolls_without_slip);
        assert!((s.max_incline_no_slip_deg.unwrap() - 0.6f64.atan().to_degrees()).abs() < 1e-12);
    }

    #[test]
    fn numeric_max_incline_agrees_with_closed_form_when_pull_is_tiny() {
        let mut b = disk(0.0, 1e-9, 0.3, Some(0.3));
        let s = roll(&b).unwrap();
        assert!((s.max_incline_no_slip_deg.unwrap() - (0.9f64).atan().to_degrees()).abs() < 1e-6);
        b.pull = 0.0;
        assert!(
            (roll(&b).unwrap().max_incline_no_slip_deg.unwrap() - (0.9f64).atan().to_degrees()).abs() < 1e-12
        );
    }

    #[test]
    fn rolling_resistance_length_must_be_small_against_the_radius() {
        // R = 0.3 m: a < 0 and a ≥ R are refused; 0.03 < a < 0.3 is flagged; a ≤ 0.03 is clean.
        let mut b = disk(0.0, 0.0, 0.0, None);
        for bad in [-0.001, 0.3, 0.5] {
            b.rolling_resistance_length = Some(bad);
            assert!(matches!(roll(&b), Err(StaticsError::Invalid { name: "rolling_resistance_length", .. })));
        }
        b.rolling_resistance_length = Some(0.05);
        let s = roll(&b).unwrap();
        assert_eq!(s.warnings.len(), 1, "{:?}", s.warnings);
        assert_eq!(s.warnings[0], WheelWarning::RollingResistanceNotSmall { length_m: 0.05, radius_m: 0.3 });
        assert!(s.warnings[0].to_string().contains("a ≪ r"));
        b.rolling_resistance_length = Some(0.03);
        assert!(roll(&b).unwrap().warnings.is_empty());
        b.rolling_resistance_length = Some(0.0);
        assert!(roll(&b).unwrap().warnings.is_empty());
    }

    #[test]
    fn time_must_be_positive() {
        let mut b = disk(0.0, 0.0, 0.0, None);
        for bad in [-1.0, 0.0, f64::NAN] {
            b.time = bad;
            assert!(matches!(roll(&b), Err(StaticsError::Invalid { name: "time", .. })));
        }
    }

    /// Uniform disc, torque T in the rolling sense, no pull, derived here: m ẍ = m g sin α + F,
    /// (m R²/2) θ̈ = T − F R, ẍ = R θ̈ ⇒ ẍ = (2/3)(g sin α + T/(m R)) and the friction rolling needs
    /// F = 2T/(3R) − m g sin α/3. No slip while |m g sin α/3 − 2T/(3R)| ≤ μ m g cos α.
    fn disc_rolls(m: f64, g: f64, r: f64, t: f64, mu: f64, alpha: f64) -> bool {
        (m * g * alpha.sin() / 3.0 - 2.0 * t / (3.0 * r)).abs() <= mu * m * g * alpha.cos()
    }

    /// The band edges of [`disc_rolls`]: with A = m g/3, D = μ m g, C = 2T/(3R), the edges solve
    /// A sin α ∓ D cos α = C, i.e. sin(α ∓ δ) = C/√(A² + D²), δ = atan(D/A).
    fn disc_band(m: f64, g: f64, r: f64, t: f64, mu: f64) -> (f64, f64) {
        let (a, d, c) = (m * g / 3.0, mu * m * g, 2.0 * t / (3.0 * r));
        let (delta, s) = ((d / a).atan(), (c / a.hypot(d)).asin());
        ((s - delta).max(0.0), (s + delta).min(std::f64::consts::PI - s - delta))
    }

    fn driven_disc(m: f64, r: f64, t: f64, mu: f64, alpha: f64) -> RollingBody {
        RollingBody {
            mass: m,
            gravity: 9.81,
            radius: r,
            inertia: 0.5 * m * r * r,
            incline: alpha,
            pull: 0.0,
            pull_height: 0.0,
            torque: t,
            mu_s: Some(mu),
            mu_k: None,
            rolling_resistance_length: None,
            time: 1.0,
        }
    }

    #[test]
    fn a_driven_disc_rolls_without_slip_on_a_band_of_inclines() {
        // 5 kg, R = 0.2 m, T = 4 N·m down the slope, μs = 0.2: about 13.4° to 75.3°.
        let (m, g, r, t, mu) = (5.0, 9.81, 0.2, 4.0, 0.2);
        let (lo, hi) = disc_band(m, g, r, t, mu);
        let s = roll(&driven_disc(m, r, t, mu, 40f64.to_radians())).unwrap();
        assert!(s.rolls_without_slip);
        assert!((s.min_incline_no_slip_deg.unwrap() - lo.to_degrees()).abs() < 1e-9);
        assert!((s.max_incline_no_slip_deg.unwrap() - hi.to_degrees()).abs() < 1e-9);
        assert!((lo.to_degrees() - 13.4).abs() < 0.05 && (hi.to_degrees() - 75.3).abs() < 0.05);
        // Just inside and outside the edges, by the closed-form condition and by `roll`.
        for (alpha, inside) in [(lo - 1e-4, false), (lo + 1e-4, true), (hi - 1e-4, true), (hi + 1e-4, false)]
        {
            assert_eq!(disc_rolls(m, g, r, t, mu, alpha), inside);
            assert_eq!(roll(&driven_disc(m, r, t, mu, alpha)).unwrap().rolls_without_slip, inside, "{alpha}");
        }
        // Reversed, the torque needs F = −2T/(3R) − m g sin α/3, beyond μ m g cos α at every α in
        // [0°, 90°): no incline.
        assert!((0..900).all(|i| !disc_rolls(m, g, r, -t, mu, (f64::from(i) * 0.1).to_radians())));
        let s = roll(&driven_disc(m, r, -t, mu, 40f64.to_radians())).unwrap();
        assert_eq!((s.min_incline_no_slip_deg, s.max_incline_no_slip_deg), (None, None));
        // No torque: from level ground up to tan α = 3 μs.
        let s = roll(&driven_disc(m, r, 0.0, mu, 0.1)).unwrap();
        assert_eq!(s.min_incline_no_slip_deg, Some(0.0));
        assert!((s.max_incline_no_slip_deg.unwrap() - (3.0 * mu).atan().to_degrees()).abs() < 1e-12);
    }

    proptest! {
        #[test]
        fn the_no_slip_band_of_a_driven_disc_matches_the_closed_form(
            m in 0.5..50.0f64, r in 0.05..1.0f64, t in -20.0..20.0f64, mu in 0.05..1.5f64,
        ) {
            let g = 9.81;
            let s = roll(&driven_disc(m, r, t, mu, 0.2)).unwrap();
            // The band by the closed-form condition on a fine scan of [0°, 90°).
            let inside: Vec<f64> = (0..9000)
                .map(|i| (f64::from(i) * 0.01).to_radians())
                .filter(|&a| disc_rolls(m, g, r, t, mu, a))
                .collect();
            match (inside.first(), inside.last(), s.min_incline_no_slip_deg, s.max_incline_no_slip_deg) {
                (None, None, None, None) => {}
                (Some(&a), Some(&b), Some(lo), Some(hi)) => {
                    prop_assert!((a.to_degrees() - lo).abs() <= 0.011, "{} vs {lo}", a.to_degrees());
                    prop_assert!((b.to_degrees() - hi).abs() <= 0.011, "{} vs {hi}", b.to_degrees());
                    let (clo, chi) = disc_band(m, g, r, t, mu);
                    prop_assert!((clo.to_degrees() - lo).abs() < 1e-9 && (chi.to_degrees() - hi).abs() < 1e-9);
                }
                // A band narrower than the scan's step can fall between its points.
                (None, None, Some(lo), Some(hi)) => prop_assert!(hi - lo < 0.02, "{lo} {hi}"),
                other => prop_assert!(false, "{other:?}"),
            }
        }
    }
}
