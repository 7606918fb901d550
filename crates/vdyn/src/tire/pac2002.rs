//! The PAC2002 Magic Formula, the subset CommonRoad's `std` and `mb` models use: pure
//! longitudinal and lateral slip with camber, and the combined-slip weighting functions.
//!
//! Source: H. B. Pacejka, *Tire and Vehicle Dynamics*, 2nd ed., 2006, Sec. 4.3.2 (eqs. 4.E1–4.E67,
//! the PAC2002 formulation with the nominal load scaling left out); CommonRoad's
//! `utils/tire_model.py` (package 3.0.2), whose simplifications vdyn reproduces so that its
//! models match CommonRoad.
//!
//! # Two variants
//!
//! [`Pac2002Variant::CommonRoad`] (these functions, and [`CommonRoadPac2002`]; the presets'
//! default, so that `std` and `mb` match CommonRoad to 10⁻¹²) is not the standard PAC2002. It
//! differs from the standard equations ([`Pac2002Variant::Standard`]: the MF 5.2 equations of
//! [`super::MagicFormula`], see [`standard_from_commonroad`]) by exactly these terms:
//!
//! - the vertical shift S_Vx = p_vx1 F_z is added **inside** the sine of F_x0 instead of to it.
//!   S_Vx is a force, so inside the sine it acts as an angle of −0.035 rad at 4 kN for the
//!   presets: at 4 kN and zero slip CommonRoad's F_x0 is −55.8 N, the standard's +109.7 N (a
//!   difference of D_x·0.035 ≈ 165 N, not negligible);
//! - the slip stiffnesses are K_x = p_kx1 F_z and K_y = p_ky1 F_z: no load dependence through
//!   FNOMIN (the standard K_y = p_Ky1 F_z0 sin(2 atan(F_z/(p_Ky2 F_z0))) needs FNOMIN and
//!   p_Ky2, which CommonRoad's set does not have; with F_z0 = F_z and p_Ky2 = 1 they agree);
//! - the camber shifts are multiplied by sgn γ: S_Hy = sgn γ (p_hy1 + p_hy3 |γ|), S_Vy =
//!   sgn γ F_z (p_vy1 + p_vy3 |γ|), so a zero camber has no shift at all (the standard S_Hy =
//!   p_Hy1 + p_Hy3 γ, S_Vy = F_z (p_Vy1 + p_Vy3 γ)); for γ > 0 the two agree;
//! - no FNOMIN at all, so no load-dependent coefficients (p_*2 terms) and no scaling factors;
//! - the lateral combined-slip law is evaluated at CommonRoad's s = −κ (κ_s = s + S_Hyκ and
//!   S_Vyκ ∝ sin(r_vy5 atan(r_vy6 s))), where the standard has κ: the κ-induced side force has
//!   the opposite sign. (B_xα is even in the slip, so the longitudinal law is unaffected.)
//!
//! `tests/tire_reference.rs` checks each of these: the standard variant with F_z0 = F_z and
//! p_Ky2 = 1 reproduces CommonRoad's lateral force to 10⁻¹² for γ ≥ 0 (γ > 0 with camber) at
//! zero longitudinal slip, and its longitudinal force differs by exactly the S_Vx placement.
//!
//! Signs: see [`super`]. `sign(0) = 0`, so a zero camber has no lateral shift.
//!
//! Zero load: CommonRoad divides by D = μ F_z and raises `ZeroDivisionError` at F_z = 0; vdyn
//! returns zero force there instead. Negative loads (a lifted wheel in `mb`) are passed through
//! as CommonRoad does; a caller that wants physical forces must clip the load first.

use super::{Clamped, TireForces, TireInput, TireModel};
use crate::math::{Elementary, ElementaryExt, Identities, Platform};
use crate::models::Arithmetic;
use crate::vehicle::Pac2002Coefficients;

fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Pure longitudinal force F_x0 [N] at CommonRoad slip `s` (positive braking), camber `gamma`
/// [rad] and normal load `fz` [N]:
/// κ = −s + S_hx, D_x = p_dx1 (1 − p_dx3 γ²) F_z, B_x = p_kx1 F_z / (C_x D_x),
/// F_x0 = D_x sin(C_x atan(B_x κ − E_x (B_x κ − atan(B_x κ))) + S_vx).
/// Its peak magnitude is D_x; its slope dF_x0/dκ at κ_x = 0 is D_x C_x B_x cos S_vx = K_x cos S_vx.
pub fn longitudinal(s: f64, gamma: f64, fz: f64, p: &Pac2002Coefficients) -> f64 {
    longitudinal_in::<Platform>(s, gamma, fz, p)
}

/// [`longitudinal`] with the elementary functions `E`.
#[inline]
pub(crate) fn longitudinal_in<E: Elementary>(s: f64, gamma: f64, fz: f64, p: &Pac2002Coefficients) -> f64 {
    if fz == 0.0 {
        return 0.0;
    }
    let kappa = -s;
    let s_hx = p.p_hx1;
    let s_vx = fz * p.p_vx1;
    let kappa_x = kappa + s_hx;
    let mu_x = p.p_dx1 * (1.0 - p.p_dx3 * E::square(gamma));
    let c_x = p.p_cx1;
    let d_x = mu_x * fz;
    let e_x = p.p_ex1;
    let k_x = fz * p.p_kx1;
    let b_x = k_x / (c_x * d_x);
    d_x * (c_x * (b_x * kappa_x - e_x * (b_x * kappa_x - (b_x * kappa_x).atan_in::<E>())).atan_in::<E>()
        + s_vx)
        .sin_in::<E>()
}

/// Pure lateral force F_y0 [N] and the lateral friction coefficient μ_y [-] at slip angle
/// `alpha` [rad], camber `gamma` [rad] and normal load `fz` [N]:
/// α_y = α + S_hy, S_hy = sgn γ (p_hy1 + p_hy3 |γ|), S_vy = sgn γ F_z (p_vy1 + p_vy3 |γ|),
/// μ_y = p_dy1 (1 − p_dy3 γ²), D_y = μ_y F_z, B_y = p_ky1 F_z / (C_y D_y),
/// F_y0 = D_y sin(C_y atan(B_y α_y − E_y (B_y α_y − atan(B_y α_y)))) + S_vy.
pub fn lateral(alpha: f64, gamma: f64, fz: f64, p: &Pac2002Coefficients) -> (f64, f64) {
    lateral_in::<Platform>(alpha, gamma, fz, p)
}

/// [`lateral`] with the elementary functions `E`.
#[inline]
pub(crate) fn lateral_in<E: Elementary>(
    alpha: f64,
    gamma: f64,
    fz: f64,
    p: &Pac2002Coefficients,
) -> (f64, f64) {
    let s_hy = sign(gamma) * (p.p_hy1 + p.p_hy3 * gamma.abs());
    let s_vy = sign(gamma) * fz * (p.p_vy1 + p.p_vy3 * gamma.abs());
    let alpha_y = alpha + s_hy;
    let mu_y = p.p_dy1 * (1.0 - p.p_dy3 * E::square(gamma));
    if fz == 0.0 {
        return (0.0, mu_y);
    }
    let c_y = p.p_cy1;
    let d_y = mu_y * fz;
    let e_y = p.p_ey1;
    let k_y = fz * p.p_ky1;
    let b_y = k_y / (c_y * d_y);
    let fy = d_y
        * (c_y * (b_y * alpha_y - e_y * (b_y * alpha_y - (b_y * alpha_y).atan_in::<E>())).atan_in::<E>())
            .sin_in::<E>()
        + s_vy;
    (fy, mu_y)
}

/// Combined-slip longitudinal force F_x [N] from the pure force `f0x` at slip `s` and slip angle
/// `alpha`: F_x = G_xα F_x0 with
/// G_xα = cos(C_xα atan(B_xα α_s − E_xα (B_xα α_s − atan(B_xα α_s)))) / (the same at α_s = S_hxα),
/// α_s = α + S_hxα, B_xα = r_bx1 cos(atan(r_bx2 s)), C_xα = r_cx1, E_xα = r_ex1, S_hxα = r_hx1.
/// (CommonRoad passes its slip s where the standard has κ; B_xα is even in it.)
pub fn longitudinal_combined(s: f64, alpha: f64, f0x: f64, p: &Pac2002Coefficients) -> f64 {
    longitudinal_combined_in::<Platform>(s, alpha, f0x, p)
}

/// [`longitudinal_combined`] with the elementary functions `E`.
#[inline]
pub(crate) fn longitudinal_combined_in<E: Elementary>(
    s: f64,
    alpha: f64,
    f0x: f64,
    p: &Pac2002Coefficients,
) -> f64 {
    let s_hxa = p.r_hx1;
    let alpha_s = alpha + s_hxa;
    let b = p.r_bx1 * (p.r_bx2 * s).cos_atan_in::<E>();
    let c = p.r_cx1;
    let e = p.r_ex1;
    let d =
        f0x / (c * (b * s_hxa - e * (b * s_hxa - (b * s_hxa).atan_in::<E>())).atan_in::<E>()).cos_in::<E>();
    d * (c * (b * alpha_s - e * (b * alpha_s - (b * alpha_s).atan_in::<E>())).atan_in::<E>()).cos_in::<E>()
}

/// Combined-slip lateral force F_y [N] from the pure force `f0y`:
/// F_y = G_yκ F_y0 + S_vyκ with G_yκ = cos(C_yκ atan(B_yκ κ_s − E_yκ(…))) / (the same at κ_s = S_hyκ),
/// κ_s = s + S_hyκ, B_yκ = r_by1 cos(atan(r_by2 (α − r_by3))), C_yκ = r_cy1, E_yκ = r_ey1,
/// S_hyκ = r_hy1, S_vyκ = μ_y F_z (r_vy1 + r_vy3 γ) cos(atan(r_vy4 α)) sin(r_vy5 atan(r_vy6 s)).
#[allow(clippy::too_many_arguments)]
pub fn lateral_combined(
    s: f64,
    alpha: f64,
    gamma: f64,
    mu_y: f64,
    fz: f64,
    f0y: f64,
    p: &Pac2002Coefficients,
) -> f64 {
    lateral_combined_in::<Platform>(s, alpha, gamma, mu_y, fz, f0y, p)
}

/// [`lateral_combined`] with the elementary functions `E`.
#[allow(clippy::too_many_arguments)]
#[inline]
pub(crate) fn lateral_combined_in<E: Elementary>(
    s: f64,
    alpha: f64,
    gamma: f64,
    mu_y: f64,
    fz: f64,
    f0y: f64,
    p: &Pac2002Coefficients,
) -> f64 {
    let s_hyk = p.r_hy1;
    let kappa_s = s + s_hyk;
    let b = p.r_by1 * (p.r_by2 * (alpha - p.r_by3)).cos_atan_in::<E>();
    let c = p.r_cy1;
    let e = p.r_ey1;
    let d =
        f0y / (c * (b * s_hyk - e * (b * s_hyk - (b * s_hyk).atan_in::<E>())).atan_in::<E>()).cos_in::<E>();
    let d_vyk = mu_y * fz * (p.r_vy1 + p.r_vy3 * gamma) * (p.r_vy4 * alpha).cos_atan_in::<E>();
    let s_vyk = d_vyk * (p.r_vy5 * (p.r_vy6 * s).atan_in::<E>()).sin_in::<E>();
    d * (c * (b * kappa_s - e * (b * kappa_s - (b * kappa_s).atan_in::<E>())).atan_in::<E>()).cos_in::<E>()
        + s_vyk
}

/// Which PAC2002 equations to evaluate (see the module docs for the differences).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Pac2002Variant {
    /// CommonRoad 3.0.2's `tire_model.py` (the presets' default).
    #[default]
    CommonRoad,
    /// The standard PAC2002 / MF 5.2 equations.
    Standard,
}

crate::suggest::named_choices!(Pac2002Variant, "variant", { CommonRoad => "commonroad", Standard => "standard" });

impl Pac2002Variant {
    /// The names, for help texts and errors.
    pub const NAMES: &'static str = "commonroad, standard";

    /// The variant named `commonroad` or `standard`.
    pub fn parse(name: &str) -> Option<Pac2002Variant> {
        match name {
            "commonroad" => Some(Pac2002Variant::CommonRoad),
            "standard" => Some(Pac2002Variant::Standard),
            _ => None,
        }
    }
}

/// CommonRoad's PAC2002 tire as a [`TireModel`]: F_x and F_y with CommonRoad's combined slip
/// (moments are zero: CommonRoad has none). κ = −s (module docs of [`super`]).
#[derive(Debug, Clone, PartialEq)]
pub struct CommonRoadPac2002 {
    /// The coefficients.
    pub coefficients: Pac2002Coefficients,
}

impl CommonRoadPac2002 {
    /// The tire with these coefficients.
    pub fn new(coefficients: Pac2002Coefficients) -> CommonRoadPac2002 {
        CommonRoadPac2002 { coefficients }
    }

    /// (F_x, F_y) with the elementary functions `E`, in CommonRoad's order of operations.
    #[inline(always)]
    fn forces_in<E: Elementary>(&self, fz: f64, kappa: f64, alpha: f64, gamma: f64) -> (f64, f64) {
        let p = &self.coefficients;
        let s = -kappa;
        let f0x = longitudinal_in::<E>(s, gamma, fz, p);
        let (f0y, mu_y) = lateral_in::<E>(alpha, gamma, fz, p);
        let fx = longitudinal_combined_in::<E>(s, alpha, f0x, p);
        let fy = lateral_combined_in::<E>(s, alpha, gamma, mu_y, fz, f0y, p);
        (fx, fy)
    }
}

impl TireModel for CommonRoadPac2002 {
    fn name(&self) -> &'static str {
        "pac2002-commonroad"
    }

    fn evaluate(&self, input: &TireInput) -> TireForces {
        let (fx, fy) = self.forces_in::<Platform>(input.fz, input.slip_ratio, input.slip_angle, input.camber);
        TireForces { fx, fy, fz: input.fz, clamped: Clamped::default(), ..TireForces::default() }
    }

    #[inline(always)]
    fn forces_xy(&self, fz: f64, kappa: f64, alpha: f64, gamma: f64, arithmetic: Arithmetic) -> (f64, f64) {
        match arithmetic {
            Arithmetic::Fast => self.forces_in::<Identities>(fz, kappa, alpha, gamma),
            Arithmetic::Parity => self.forces_in::<Platform>(fz, kappa, alpha, gamma),
        }
    }

    /// CommonRoad uses the same tire on every wheel: no mirroring.
    fn mirrored(&self) -> Self {
        self.clone()
    }

    fn friction(&self, fz: f64) -> Option<(f64, f64)> {
        let _ = fz;
        Some((self.coefficients.p_dx1.abs(), self.coefficients.p_dy1.abs()))
    }

    /// −p_ky1 F_z (CommonRoad's K_y); the slope of F_y at α = 0 with γ = 0.
    fn cornering_stiffness(&self, fz: f64) -> f64 {
        -self.coefficients.p_ky1 * fz
    }
}

/// The standard PAC2002 (MF 5.2) tire with CommonRoad's coefficients, the nominal load `fnomin`
/// [N], p_Ky2 `p_ky2` [-] and the unloaded radius `unloaded_radius` [m] that CommonRoad's set
/// lacks; every other coefficient zero, every scaling factor one, no ranges, combined slip.
pub fn standard_from_commonroad(
    p: &Pac2002Coefficients,
    fnomin: f64,
    p_ky2: f64,
    unloaded_radius: f64,
) -> Result<super::MagicFormula, super::TireError> {
    super::positive("pac2002", "fnomin", fnomin)?;
    super::positive("pac2002", "unloaded_radius", unloaded_radius)?;
    if !(p_ky2.is_finite() && p_ky2 != 0.0) {
        return Err(super::TireError::Invalid {
            model: "pac2002",
            key: "p_ky2",
            value: p_ky2,
            expected: "a finite value ≠ 0",
        });
    }
    let c = super::magic_formula::Coefficients {
        pcx1: p.p_cx1,
        pdx1: p.p_dx1,
        pdx3: p.p_dx3,
        pex1: p.p_ex1,
        pkx1: p.p_kx1,
        phx1: p.p_hx1,
        pvx1: p.p_vx1,
        rbx1: p.r_bx1,
        rbx2: p.r_bx2,
        rcx1: p.r_cx1,
        rex1: p.r_ex1,
        rhx1: p.r_hx1,
        pcy1: p.p_cy1,
        pdy1: p.p_dy1,
        pdy3: p.p_dy3,
        pey1: p.p_ey1,
        pky1: p.p_ky1,
        pky2: p_ky2,
        phy1: p.p_hy1,
        phy3: p.p_hy3,
        pvy1: p.p_vy1,
        pvy3: p.p_vy3,
        rby1: p.r_by1,
        rby2: p.r_by2,
        rby3: p.r_by3,
        rcy1: p.r_cy1,
        rey1: p.r_ey1,
        rhy1: p.r_hy1,
        rvy1: p.r_vy1,
        rvy3: p.r_vy3,
        rvy4: p.r_vy4,
        rvy5: p.r_vy5,
        rvy6: p.r_vy6,
        ..super::magic_formula::Coefficients::default()
    };
    Ok(super::MagicFormula {
        version: super::MfVersion::Mf52,
        origin: "CommonRoad PAC2002 coefficients (standard equations)".into(),
        data_side: super::magic_formula::TireSide::Left,
        mirrored: false,
        combined: true,
        fnomin,
        unloaded_radius,
        width: None,
        longvl: 16.7,
        nompres: None,
        inflpres: None,
        vertical_stiffness: None,
        rolling_radius_coefficients: (0.0, 0.0, 0.0),
        free_radius_coefficients: (1.0, 0.0),
        ranges: super::magic_formula::MfRanges::default(),
        c,
        warnings: Vec::new(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tire() -> Pac2002Coefficients {
        crate::Vehicle::preset("bmw-320i").unwrap().tire.unwrap()
    }

    fn peak(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
        (0..=200_000).map(|i| f(lo + (hi - lo) * i as f64 / 200_000.0).abs()).fold(0.0, f64::max)
    }

    #[test]
    fn lateral_peak_and_cornering_stiffness() {
        let p = tire();
        let fz = 4000.0;
        // Hand-computed: peak D_y = p_dy1 F_z = 1.0489 · 4000 = 4195.6 N (C_y = 1.3507 > 1, so the
        // sine reaches 1); slope at α = 0 is B_y C_y D_y = p_ky1 F_z = −21.92 · 4000 = −87 680 N/rad.
        let pk = peak(|a| lateral(a, 0.0, fz, &p).0, 0.0, 0.6);
        assert!((pk - 4195.6).abs() < 1e-3, "{pk}");
        let h = 1e-6;
        let slope = (lateral(h, 0.0, fz, &p).0 - lateral(-h, 0.0, fz, &p).0) / (2.0 * h);
        assert!((slope + 87_680.0).abs() < 1e-3, "{slope}");
        assert_eq!(lateral(0.0, 0.0, fz, &p).0, 0.0);
        // Odd in α without camber.
        assert_eq!(lateral(0.1, 0.0, fz, &p).0, -lateral(-0.1, 0.0, fz, &p).0);
        // μ_y = p_dy1 (1 − p_dy3 γ²): at γ = 0.1, 1.0489 (1 + 0.028821) = 1.079130...
        assert!((lateral(0.0, 0.1, fz, &p).1 - 1.0489 * (1.0 + 2.8821 * 0.01)).abs() < 1e-15);
    }

    #[test]
    fn longitudinal_peak_and_slip_stiffness() {
        let p = tire();
        let fz = 4000.0;
        // Hand-computed: peak |F_x0| = p_dx1 F_z = 1.1739 · 4000 = 4695.6 N; slope dF/dκ at
        // κ_x = 0 (s = p_hx1) is D_x C_x B_x cos S_vx = p_kx1 F_z cos(p_vx1 F_z)
        // = 22.303 · 4000 · cos(−0.0352392) = 89 156.66 N (per unit κ = −s).
        let pk = peak(|s| longitudinal(s, 0.0, fz, &p), -1.0, 1.0);
        assert!((pk - 4695.6).abs() < 1e-3, "{pk}");
        let (h, s0) = (1e-7, p.p_hx1);
        let slope = -(longitudinal(s0 + h, 0.0, fz, &p) - longitudinal(s0 - h, 0.0, fz, &p)) / (2.0 * h);
        let want = 22.303 * 4000.0 * (-8.8098e-06_f64 * 4000.0).cos();
        assert!((slope - want).abs() < 1e-2, "{slope} vs {want}");
        // Braking slip (s > 0) gives a braking (negative) force.
        assert!(longitudinal(0.1, 0.0, fz, &p) < 0.0 && longitudinal(-0.1, 0.0, fz, &p) > 0.0);
        assert_eq!(longitudinal(0.3, 0.0, 0.0, &p), 0.0);
    }

    #[test]
    fn combined_slip_reduces_to_pure_and_weakens_with_the_other_slip() {
        let p = tire();
        let fz = 4000.0;
        let f0x = longitudinal(-0.05, 0.0, fz, &p);
        // At α = 0 the weighting is 1 by construction (α_s = S_hxα in numerator and denominator).
        assert!((longitudinal_combined(-0.05, 0.0, f0x, &p) - f0x).abs() < 1e-9 * f0x.abs());
        // Hand-computed G_xα at α = 0.1, s = −0.05: B = 13.276 cos(atan(0.6889)) = 10.9330…,
        // G = cos(1.2568 atan(B·0.1050722 − 0.65225(…))) / cos(1.2568 atan(B·0.0050722 − …)).
        let b = 13.276 * (-13.778_f64 * -0.05).atan().cos();
        let w = |a: f64| (1.2568 * (b * a - 0.65225 * (b * a - (b * a).atan())).atan()).cos();
        let g = w(0.1 + 0.0050722) / w(0.0050722);
        assert!((longitudinal_combined(-0.05, 0.1, f0x, &p) - g * f0x).abs() < 1e-9 * f0x.abs());
        assert!(g > 0.0 && g < 1.0, "{g}");
        // Lateral: at s = −S_hyκ the weighting is cos(C atan(0))/… = 1/cos(…at S_hyκ) ≈ 1 and
        // the shift S_vyκ vanishes (sin of atan(r_vy6 s) small); with s = 0.2 the force drops.
        let (f0y, mu_y) = lateral(0.05, 0.0, fz, &p);
        let fy_small = lateral_combined(0.0, 0.05, 0.0, mu_y, fz, f0y, &p);
        assert!((fy_small - f0y).abs() < 0.01 * f0y.abs(), "{fy_small} vs {f0y}");
        let fy_slip = lateral_combined(0.2, 0.05, 0.0, mu_y, fz, f0y, &p);
        assert!(fy_slip.abs() < 0.6 * f0y.abs(), "{fy_slip} vs {f0y}");
    }
}
