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
//! # Lanes
//!
//! [`forces_lanes`] evaluates the tire for `N` operating points at once (`[f64; N]` per input,
//! coefficients shared or per lane, [`LaneCoefficients`]), with vdyn's lane-wise elementary
//! functions: the fast arithmetic of `mb` (four wheels) and `std` (two axles), and the tire a
//! batch of vehicles can evaluate lane by lane. It matches the scalar fast tire to a few ulp of
//! the peak force (tested), and a lane's bits do not depend on `N` or the lane's position.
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

/// Where the lane-wise tire ([`forces_lanes`]) takes its coefficients from: one set shared by
/// every lane (`&Pac2002Coefficients`: the same tire on every wheel, or one vehicle type in a
/// batch), one set per lane (`[&Pac2002Coefficients; N]`: different tires front and rear, or
/// different vehicles in a batch), or the sets already in lanes (`&Pac2002Lanes<N>`, built
/// once for many calls). A shared set is read once and broadcast; per-lane sets are gathered,
/// one load per lane and coefficient; sets in lanes are plain vector loads.
pub trait LaneCoefficients<const N: usize>: Copy {
    /// The coefficient that `field` picks from a set (or `lanes` from sets in lanes), in each
    /// lane.
    fn lane(
        self,
        field: impl Fn(&Pac2002Coefficients) -> f64,
        lanes: impl Fn(&Pac2002Lanes<N>) -> &[f64; N],
    ) -> [f64; N];
}

impl<const N: usize> LaneCoefficients<N> for &Pac2002Coefficients {
    #[inline(always)]
    fn lane(
        self,
        field: impl Fn(&Pac2002Coefficients) -> f64,
        _: impl Fn(&Pac2002Lanes<N>) -> &[f64; N],
    ) -> [f64; N] {
        [field(self); N]
    }
}

impl<const N: usize> LaneCoefficients<N> for [&Pac2002Coefficients; N] {
    #[inline(always)]
    fn lane(
        self,
        field: impl Fn(&Pac2002Coefficients) -> f64,
        _: impl Fn(&Pac2002Lanes<N>) -> &[f64; N],
    ) -> [f64; N] {
        self.map(field)
    }
}

impl<const N: usize> LaneCoefficients<N> for &Pac2002Lanes<N> {
    #[inline(always)]
    fn lane(
        self,
        _: impl Fn(&Pac2002Coefficients) -> f64,
        lanes: impl Fn(&Pac2002Lanes<N>) -> &[f64; N],
    ) -> [f64; N] {
        *lanes(self)
    }
}

/// Declares [`Pac2002Lanes`] with one array per coefficient of [`Pac2002Coefficients`].
macro_rules! coefficient_lanes {
    ($($field:ident),* $(,)?) => {
        /// `N` sets of CommonRoad's PAC2002 coefficients in lanes: each coefficient as an array
        /// with lane `i` from set `i` (structure of arrays), for [`forces_lanes`].
        #[derive(Debug, Clone, Copy, PartialEq)]
        #[allow(missing_docs)] // each field is a Magic Formula coefficient named as in PAC2002
        pub struct Pac2002Lanes<const N: usize> {
            $(pub $field: [f64; N],)*
        }

        impl<const N: usize> Pac2002Lanes<N> {
            /// The sets `sets` in lanes, lane `i` from `sets[i]`.
            pub fn of(sets: [&Pac2002Coefficients; N]) -> Pac2002Lanes<N> {
                // Every coefficient, named (a new one cannot be left out).
                let Pac2002Coefficients { $($field: _,)* } = *sets[0];
                Pac2002Lanes { $($field: sets.map(|c| c.$field),)* }
            }
        }
    };
}

coefficient_lanes!(
    p_cx1, p_dx1, p_dx3, p_ex1, p_kx1, p_hx1, p_vx1, r_bx1, r_bx2, r_cx1, r_ex1, r_hx1, p_cy1, p_dy1, p_dy3,
    p_ey1, p_ky1, p_hy1, p_hy3, p_vy1, p_vy3, r_by1, r_by2, r_by3, r_cy1, r_ey1, r_hy1, r_vy1, r_vy3, r_vy4,
    r_vy5, r_vy6,
);

/// `f` applied lane by lane to one array.
#[inline(always)]
fn each<const N: usize>(a: [f64; N], f: impl Fn(f64) -> f64) -> [f64; N] {
    a.map(f)
}

/// `f` applied lane by lane to two arrays.
#[inline(always)]
fn each2<const N: usize>(a: [f64; N], b: [f64; N], f: impl Fn(f64, f64) -> f64) -> [f64; N] {
    std::array::from_fn(|i| f(a[i], b[i]))
}

/// `f` applied lane by lane to three arrays.
#[inline(always)]
fn each3<const N: usize>(
    a: [f64; N],
    b: [f64; N],
    c: [f64; N],
    f: impl Fn(f64, f64, f64) -> f64,
) -> [f64; N] {
    std::array::from_fn(|i| f(a[i], b[i], c[i]))
}

/// The Magic Formula's inner argument B x − E (B x − atan(B x)) from `bx` = B x and its
/// arctangent `atan_bx`, lane by lane.
#[inline(always)]
fn inner<const N: usize>(bx: [f64; N], atan_bx: [f64; N], e: [f64; N]) -> [f64; N] {
    each3(bx, atan_bx, e, |bx, a, e| bx - e * (bx - a))
}

/// CommonRoad's PAC2002 tire ([`CommonRoadPac2002`]) of `N` tires at once, lane by lane: lane
/// `i` is the tire with the coefficients `p` give it ([`LaneCoefficients`]: one shared set, or
/// one per lane) at normal load `fz[i]` [N], slip ratio `kappa[i]` [-] (ISO-W, positive driving;
/// CommonRoad's s = −κ), slip angle `alpha[i]` [rad] and camber `gamma[i]` [rad]; it returns
/// (F_x, F_y) [N], ISO-W, with CommonRoad's combined slip. The equations are those of
/// [`longitudinal`], [`lateral`], [`longitudinal_combined`] and [`lateral_combined`] (Pacejka,
/// *Tire and Vehicle Dynamics*, 2nd ed., 2006, Sec. 4.3.2, as CommonRoad 3.0.2's `tire_model.py`
/// simplifies them):
///
/// - F_x0 = D_x sin(C_x atan(B_x κ_x − E_x (B_x κ_x − atan(B_x κ_x))) + S_vx),
/// - F_y0 = D_y sin(C_y atan(B_y α_y − E_y (B_y α_y − atan(B_y α_y)))) + S_vy,
/// - F_x = G_xα F_x0, F_y = G_yκ F_y0 + S_vyκ,
///
/// in the fast arithmetic ([`crate::models::Arithmetic::Fast`]): cos(atan x) as 1/√(1 + x²) in
/// the combined-slip weights B_xα and B_yκ and in S_vyκ, squares as products, and the 13
/// arctangents and 7 sines and cosines of each tire as [`crate::lanes::atan`] and
/// [`crate::lanes::sin_cos`] over the `N` lanes instead of the platform's functions (within
/// 2 ulp of them). Otherwise the operations are those of the scalar fast tire
/// ([`TireModel::forces_xy`] with [`crate::models::Arithmetic::Fast`]) in the same order, so
/// that the two differ by the elementary functions' last bits only (the tests bound the
/// difference). A lane's result depends on its own inputs and coefficients only, never on its
/// neighbours or its position, and it is the same bits at every dispatch level (no fused
/// multiply-adds). Zero load gives zero force, as [`longitudinal`] and [`lateral`]; the parity
/// arithmetic has no lane-wise form (it calls the platform's functions, tire by tire).
///
/// `N` is any lane count: 4 for the wheels of `mb`, 2 for the axles of `std`, or a batch of
/// vehicles (8 lanes fill an AVX-512 register; the baseline x86-64 holds 2 per SSE2 register).
/// Allocation-free; inline it into a loop compiled for the target (`multiversion`) to get its
/// vector instructions.
///
/// ```
/// use vdyn::tire::pac2002::forces_lanes;
/// use vdyn::tire::{CommonRoadPac2002, TireModel};
/// use vdyn::models::Arithmetic;
/// let p = vdyn::Vehicle::preset("bmw-320i")?.tire.expect("a [tire]");
/// let (fx, fy) = forces_lanes(&p, [4000.0, 3500.0], [0.05, -0.02], [0.03, -0.08], [0.0, 0.01]);
/// let one = CommonRoadPac2002::new(p.clone()).forces_xy(3500.0, -0.02, -0.08, 0.01, Arithmetic::Fast);
/// assert!((fx[1] - one.0).abs() < 1e-9 && (fy[1] - one.1).abs() < 1e-9);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[inline(always)]
pub fn forces_lanes<const N: usize, C: LaneCoefficients<N>>(
    p: C,
    fz: [f64; N],
    kappa: [f64; N],
    alpha: [f64; N],
    gamma: [f64; N],
) -> ([f64; N], [f64; N]) {
    use crate::lanes;
    macro_rules! c {
        ($field:ident) => {
            p.lane(|c| c.$field, |l| &l.$field)
        };
    }
    let s = each(kappa, |k| -k);
    let zero_load = fz.map(|fz| fz == 0.0);

    // Pure longitudinal slip (`longitudinal_in`).
    let kappa_x = each2(kappa, c!(p_hx1), |k, h| k + h);
    let s_vx = each2(fz, c!(p_vx1), |fz, v| fz * v);
    let mu_x = each3(c!(p_dx1), c!(p_dx3), gamma, |d1, d3, g| d1 * (1.0 - d3 * (g * g)));
    let c_x = c!(p_cx1);
    let d_x = each2(mu_x, fz, |m, fz| m * fz);
    let k_x = each2(fz, c!(p_kx1), |fz, k| fz * k);
    let b_x = each3(k_x, c_x, d_x, |k, c, d| k / (c * d));
    let bk_x = each2(b_x, kappa_x, |b, k| b * k);

    // Pure lateral slip (`lateral_in`).
    let sgn = gamma.map(|g| {
        if g > 0.0 {
            1.0
        } else if g < 0.0 {
            -1.0
        } else {
            0.0
        }
    });
    let h3 = each2(c!(p_hy3), gamma, |h3, g| h3 * g.abs());
    let s_hy = each3(sgn, c!(p_hy1), h3, |s, h1, h3| s * (h1 + h3));
    let vy = each3(c!(p_vy1), c!(p_vy3), gamma, |v1, v3, g| v1 + v3 * g.abs());
    let s_vy = each3(sgn, fz, vy, |s, fz, v| s * fz * v);
    let alpha_y = each2(alpha, s_hy, |a, h| a + h);
    let mu_y = each3(c!(p_dy1), c!(p_dy3), gamma, |d1, d3, g| d1 * (1.0 - d3 * (g * g)));
    let c_y = c!(p_cy1);
    let d_y = each2(mu_y, fz, |m, fz| m * fz);
    let k_y = each2(fz, c!(p_ky1), |fz, k| fz * k);
    let b_y = each3(k_y, c_y, d_y, |k, c, d| k / (c * d));
    let ba_y = each2(b_y, alpha_y, |b, a| b * a);

    // Combined slip, longitudinal (`longitudinal_combined_in`).
    let s_hxa = c!(r_hx1);
    let alpha_s = each2(alpha, s_hxa, |a, h| a + h);
    let b_xa = each3(c!(r_bx1), c!(r_bx2), s, |b1, b2, s| b1 * crate::math::cos_atan(b2 * s));
    let b0_xa = each2(b_xa, s_hxa, |b, h| b * h);
    let ba_xa = each2(b_xa, alpha_s, |b, a| b * a);

    // Combined slip, lateral (`lateral_combined_in`).
    let s_hyk = c!(r_hy1);
    let kappa_s = each2(s, s_hyk, |s, h| s + h);
    let shifted_alpha = each2(alpha, c!(r_by3), |a, b3| a - b3);
    let b_yk = each3(c!(r_by1), c!(r_by2), shifted_alpha, |b1, b2, a| b1 * crate::math::cos_atan(b2 * a));
    let b0_yk = each2(b_yk, s_hyk, |b, h| b * h);
    let bk_yk = each2(b_yk, kappa_s, |b, k| b * k);
    let vy6_s = each2(c!(r_vy6), s, |v, s| v * s);

    // The seven inner arctangents, then the six outer ones, two arrays at a time: `pair!(f; a, b)`
    // is the lane-wise function `f` of the arrays `a` and `b` of `N` lanes, as one array of `2N`
    // where that fills a register the two would half fill: four and four (the wheels of `mb`) as
    // eight, one AVX-512 register, and two and two (the axles of `std`) as four, one AVX2 one,
    // with the per-call work (the range test of the sines) once. A lane's bits do not depend on
    // its position or its neighbours, so this changes no result; `N` is a constant and the
    // choice folds away. (A macro, not a function taking `f`: `f` must inline into the caller,
    // which is compiled for the dispatch level; called through a function pointer it would be
    // the baseline x86-64 code.)
    macro_rules! pair {
        ($f:path; $a:expr, $b:expr) => {{
            let (a, b): ([f64; N], [f64; N]) = ($a, $b);
            macro_rules! joined {
                ($m:literal) => {{
                    let mut x = [0.0; $m];
                    x[..N].copy_from_slice(&a);
                    x[N..].copy_from_slice(&b);
                    let y = $f(x);
                    (std::array::from_fn(|i| y[i]), std::array::from_fn(|i| y[N + i]))
                }};
            }
            match N {
                4 => joined!(8),
                2 => joined!(4),
                _ => ($f(a), $f(b)),
            }
        }};
    }
    //
    // The weights' normalising terms at the shifts (B S_Hxα, B S_Hyκ: 0.067 and 6·10⁻⁵ for
    // CommonRoad's tire) go together, so that their calls find every argument small and take the
    // kernels' short paths (`lanes::atan`, `lanes::sin_cos`).
    let (a_x, a_y) = pair!(lanes::atan; bk_x, ba_y);
    let (a0_xa, a0_yk) = pair!(lanes::atan; b0_xa, b0_yk);
    let (a_xa, a_yk) = pair!(lanes::atan; ba_xa, bk_yk);
    let a_vy6 = lanes::atan(vy6_s);
    let (e_x, e_y, e_xa, e_yk) = (c!(p_ex1), c!(p_ey1), c!(r_ex1), c!(r_ey1));
    let (c_xa, c_yk) = (c!(r_cx1), c!(r_cy1));
    let (o_x, o_y) = pair!(lanes::atan; inner(bk_x, a_x, e_x), inner(ba_y, a_y, e_y));
    let (o0_xa, o0_yk) = pair!(lanes::atan; inner(b0_xa, a0_xa, e_xa), inner(b0_yk, a0_yk, e_yk));
    let (o_xa, o_yk) = pair!(lanes::atan; inner(ba_xa, a_xa, e_xa), inner(bk_yk, a_yk, e_yk));

    // The sines and cosines, two arrays at a time.
    let (sin_x, sin_y) =
        pair!(lanes::sin; each3(c_x, o_x, s_vx, |c, o, v| c * o + v), each2(c_y, o_y, |c, o| c * o));
    let (cos0_xa, cos0_yk) =
        pair!(lanes::cos; each2(c_xa, o0_xa, |c, o| c * o), each2(c_yk, o0_yk, |c, o| c * o));
    let (cos_xa, cos_yk) =
        pair!(lanes::cos; each2(c_xa, o_xa, |c, o| c * o), each2(c_yk, o_yk, |c, o| c * o));
    let sin_vy = lanes::sin(each2(c!(r_vy5), a_vy6, |v, a| v * a));

    // The forces; a zero load has none.
    let f0x: [f64; N] = std::array::from_fn(|i| if zero_load[i] { 0.0 } else { d_x[i] * sin_x[i] });
    let f0y: [f64; N] = std::array::from_fn(|i| if zero_load[i] { 0.0 } else { d_y[i] * sin_y[i] + s_vy[i] });
    let fx = each3(f0x, cos0_xa, cos_xa, |f, c0, c| f / c0 * c);
    let (r_vy1, r_vy3, r_vy4) = (c!(r_vy1), c!(r_vy3), c!(r_vy4));
    let fy = std::array::from_fn(|i| {
        let d_vyk =
            mu_y[i] * fz[i] * (r_vy1[i] + r_vy3[i] * gamma[i]) * crate::math::cos_atan(r_vy4[i] * alpha[i]);
        f0y[i] / cos0_yk[i] * cos_yk[i] + d_vyk * sin_vy[i]
    });
    (fx, fy)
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
#[derive(Debug, Clone, Copy, PartialEq)]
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

    /// The fast arithmetic lane by lane ([`forces_lanes`], each lane with its own tire's
    /// coefficients); the parity arithmetic tire by tire with the platform's functions.
    #[inline(always)]
    fn forces_xy_lanes<const N: usize>(
        tires: [&Self; N],
        fz: [f64; N],
        kappa: [f64; N],
        alpha: [f64; N],
        gamma: [f64; N],
        arithmetic: Arithmetic,
    ) -> ([f64; N], [f64; N]) {
        match arithmetic {
            // The same tire on the four wheels of `mb` (CommonRoad's vehicles): one set of
            // coefficients, broadcast, instead of one gathered per lane; the same bits either
            // way. (For the two axles of `std` the test measured slower than the gathers.)
            Arithmetic::Fast
                if N == 4 && tires.iter().all(|t| t.coefficients.same_bits(&tires[0].coefficients)) =>
            {
                forces_lanes(&tires[0].coefficients, fz, kappa, alpha, gamma)
            }
            Arithmetic::Fast => forces_lanes(tires.map(|t| &t.coefficients), fz, kappa, alpha, gamma),
            Arithmetic::Parity => {
                let (mut fx, mut fy) = ([0.0; N], [0.0; N]);
                for i in 0..N {
                    (fx[i], fy[i]) = tires[i].forces_in::<Platform>(fz[i], kappa[i], alpha[i], gamma[i]);
                }
                (fx, fy)
            }
        }
    }

    /// CommonRoad uses the same tire on every wheel: no mirroring.
    fn mirrored(&self) -> Self {
        *self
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

    /// The distance of the lane-wise force `lane` from the scalar fast tire's `scalar`, in units
    /// of the last place of the tire's peak force μ |F_z| (the scale of every term of the
    /// formula, so that a force near a zero crossing is judged on that scale, not on its own).
    fn ulps_of_peak(lane: f64, scalar: f64, fz: f64, p: &Pac2002Coefficients) -> f64 {
        let peak = p.p_dx1.abs().max(p.p_dy1.abs()) * fz.abs();
        (lane - scalar).abs() / (f64::EPSILON * peak.max(f64::MIN_POSITIVE))
    }

    /// The bound of the lane-wise tire against the scalar one, in ulp of the peak force: what
    /// the elementary functions' last bits (lane-wise within 2 ulp of the platform's) can move
    /// through the formula; the worst measured over the large sample below is 2.8 ulp.
    const LANE_ULPS_OF_PEAK: f64 = 8.0;

    fn scalar_fast(p: &Pac2002Coefficients, fz: f64, kappa: f64, alpha: f64, gamma: f64) -> (f64, f64) {
        CommonRoadPac2002::new(*p).forces_xy(fz, kappa, alpha, gamma, Arithmetic::Fast)
    }

    proptest::proptest! {
        /// Four tires lane by lane against the scalar fast tire, each wheel on its own: loads
        /// from lifted (negative) to three times the static load, slip ratios from locked to
        /// spinning, slip angles to ±1 rad, camber to ±0.15 rad.
        #[test]
        fn lane_tire_matches_the_scalar_tire_per_wheel(
            fz in proptest::array::uniform4(-2000.0..12_000.0_f64),
            kappa in proptest::array::uniform4(-1.0..1.0_f64),
            alpha in proptest::array::uniform4(-1.0..1.0_f64),
            gamma in proptest::array::uniform4(-0.15..0.15_f64),
        ) {
            let p = tire();
            let (fx, fy) = forces_lanes(&p, fz, kappa, alpha, gamma);
            for i in 0..4 {
                let (sx, sy) = scalar_fast(&p, fz[i], kappa[i], alpha[i], gamma[i]);
                let (ex, ey) = (ulps_of_peak(fx[i], sx, fz[i], &p), ulps_of_peak(fy[i], sy, fz[i], &p));
                proptest::prop_assert!(
                    ex <= LANE_ULPS_OF_PEAK && ey <= LANE_ULPS_OF_PEAK,
                    "wheel {}: F_x {} vs {} ({} ulp), F_y {} vs {} ({} ulp)", i, fx[i], sx, ex, fy[i], sy, ey
                );
            }
        }
    }

    /// A seeded sample much larger than proptest's, for the worst case the bound is set from;
    /// it also covers zero load (no force, as the scalar tire) and zero camber (no shift).
    #[test]
    fn lane_tire_worst_case_over_a_large_sample() {
        let p = tire();
        let mut state = 0x2545_F491_4F6C_DD1D_u64;
        let mut unit = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut worst = 0.0_f64;
        for n in 0..50_000 {
            let fz: [f64; 4] = std::array::from_fn(|_| -2000.0 + 14_000.0 * unit());
            let kappa: [f64; 4] = std::array::from_fn(|_| 2.0 * unit() - 1.0);
            let alpha: [f64; 4] = std::array::from_fn(|_| 2.0 * unit() - 1.0);
            let mut gamma: [f64; 4] = std::array::from_fn(|_| 0.3 * unit() - 0.15);
            let mut fz = fz;
            if n % 7 == 0 {
                fz[n % 4] = 0.0;
                gamma[(n + 1) % 4] = 0.0;
            }
            let (fx, fy) = forces_lanes(&p, fz, kappa, alpha, gamma);
            for i in 0..4 {
                let (sx, sy) = scalar_fast(&p, fz[i], kappa[i], alpha[i], gamma[i]);
                if fz[i] == 0.0 {
                    assert!(fx[i] == 0.0 && fy[i] == 0.0 && sx == 0.0 && sy == 0.0, "{fx:?} {fy:?}");
                    continue;
                }
                let e = ulps_of_peak(fx[i], sx, fz[i], &p).max(ulps_of_peak(fy[i], sy, fz[i], &p));
                assert!(e <= LANE_ULPS_OF_PEAK, "{:?}: {e} ulp", (fz[i], kappa[i], alpha[i], gamma[i]));
                worst = worst.max(e);
            }
        }
        eprintln!("lane-wise PAC2002 against the scalar fast tire: worst {worst} ulp of the peak force");
    }

    /// A lane's forces do not depend on the lane count, the lane's position, its neighbours or
    /// whether the coefficients are shared or per lane: the same bits in every arrangement.
    #[test]
    fn lane_tire_bits_do_not_depend_on_the_arrangement() {
        let p = tire();
        let mut q = tire();
        q.p_dy1 *= 0.8;
        q.p_kx1 *= 1.2;
        q.r_vy5 = 2.0;
        let points = [
            (4000.0, 0.05, 0.03, 0.01),
            (3000.0, -0.2, -0.3, -0.05),
            (0.0, 0.1, 0.1, 0.0),
            (-500.0, 0.9, 0.7, 0.1),
        ];
        let one = |c: &Pac2002Coefficients, (fz, k, a, g): (f64, f64, f64, f64)| {
            let (fx, fy) = forces_lanes(c, [fz], [k], [a], [g]);
            (fx[0].to_bits(), fy[0].to_bits())
        };
        let fz = points.map(|p| p.0);
        let kappa = points.map(|p| p.1);
        let alpha = points.map(|p| p.2);
        let gamma = points.map(|p| p.3);
        let (fx, fy) = forces_lanes([&p, &q, &p, &q], fz, kappa, alpha, gamma);
        for i in 0..4 {
            let c = if i % 2 == 0 { &p } else { &q };
            assert_eq!((fx[i].to_bits(), fy[i].to_bits()), one(c, points[i]), "lane {i}");
            // Eight lanes, the point in every position among other points.
            for pos in 0..8 {
                let pick = |j: usize| points[if j == pos { i } else { (j + 1) % 4 }];
                let (fx8, fy8) = forces_lanes(
                    c,
                    std::array::from_fn::<_, 8, _>(|j| pick(j).0),
                    std::array::from_fn(|j| pick(j).1),
                    std::array::from_fn(|j| pick(j).2),
                    std::array::from_fn(|j| pick(j).3),
                );
                assert_eq!((fx8[pos].to_bits(), fy8[pos].to_bits()), one(c, points[i]), "lane {i} at {pos}");
            }
        }
        // The trait's lane method: the fast arithmetic lane-wise, the parity one tire by tire
        // with the platform's functions, bit for bit.
        let tires = [CommonRoadPac2002::new(p), CommonRoadPac2002::new(q)];
        let refs = [&tires[0], &tires[1], &tires[0], &tires[1]];
        let fast = CommonRoadPac2002::forces_xy_lanes(refs, fz, kappa, alpha, gamma, Arithmetic::Fast);
        assert_eq!(fast, (fx, fy));
        let parity = CommonRoadPac2002::forces_xy_lanes(refs, fz, kappa, alpha, gamma, Arithmetic::Parity);
        for i in 0..4 {
            let want = refs[i].forces_xy(fz[i], kappa[i], alpha[i], gamma[i], Arithmetic::Parity);
            assert_eq!((parity.0[i].to_bits(), parity.1[i].to_bits()), (want.0.to_bits(), want.1.to_bits()));
        }
    }
}
