//! Elementary functions for the models' hot paths: sine and cosine of one argument together,
//! the identity cos(atan x) = 1/√(1 + x²), and the choice between them and the platform's
//! functions that a model body is compiled for (the crate-private trait `Elementary`).
//!
//! Why our own [`sin_cos`]: in `st` glibc's `sincos` saves and restores the floating-point
//! environment on every call, which stalls the tight RK4 dependency chain; this version has no
//! branches on the argument, inlines, and overlaps with the surrounding arithmetic (a 10 s `st`
//! run with the platform's `sincos` in its place measured 4 % slower on a Xeon). Called in
//! isolation it is no faster than the platform's; `std` and `mb` evaluate theirs lane-wise
//! (the crate-private `LaneWise`: [`crate::lanes`] over all the model's angles at once, and
//! CommonRoad's tire for all wheels at once, [`crate::tire::pac2002::forces_lanes`]). It agrees
//! with the platform's values to within 2 units in the last place, relative, near the zeros of
//! sine and cosine too (the tests below measure a worst case of 1.04 ulp over dense grids), far
//! inside the 10⁻¹² of the CommonRoad parity tests.
//!
//! Method (textbook; Muller, *Elementary Functions*, 3rd ed., 2016, Ch. 11 for the reduction):
//! x = k·π/2 + r with k the nearest integer to 2x/π (found with the 1.5·2⁵² rounding constant),
//! r by a three-part Cody–Waite subtraction of k·π/2 (the first two parts have 33 significant
//! bits, so k·P₁ and k·P₂ are exact for |k| < 2²⁰); then the Taylor polynomials of sin r (to r¹⁷)
//! and cos r (to r¹⁶) on |r| ≤ π/4, whose truncation errors are below 10⁻¹⁹, evaluated by
//! Estrin's scheme; the quadrant k mod 4 swaps and negates them. Arguments beyond
//! [`SIN_COS_FAST_MAX`] and non-finite ones go to the platform's `sin_cos`.

use std::f64::consts::FRAC_2_PI;

/// π/2 = P₁ + P₂ + P₃: P₁ and P₂ are its first two 33-bit pieces, P₃ the rest, rounded.
const PIO2_1: f64 = 1.570_796_326_734_125_6;
const PIO2_2: f64 = 6.077_100_506_303_966e-11;
const PIO2_3: f64 = 2.022_266_248_795_950_6e-21;
/// 1.5·2⁵²: adding and subtracting it rounds |v| < 2⁵¹ to the nearest integer, and the low bits
/// of the sum are that integer (two's complement).
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;

/// The largest |x| that [`sin_cos`] reduces itself (k < 2²⁰ keeps k·P₁ and k·P₂ exact); beyond,
/// it calls the platform's `sin_cos`.
pub const SIN_COS_FAST_MAX: f64 = 1.0e6;

// Taylor coefficients of sin r = r + r³ S₁ + r⁵ S₂ + … and cos r = 1 − r²/2 + r⁴ C₂ + ….
const S1: f64 = -1.0 / 6.0;
const S2: f64 = 1.0 / 120.0;
const S3: f64 = -1.0 / 5_040.0;
const S4: f64 = 1.0 / 362_880.0;
const S5: f64 = -1.0 / 39_916_800.0;
const S6: f64 = 1.0 / 6_227_020_800.0;
const S7: f64 = -1.0 / 1_307_674_368_000.0;
const S8: f64 = 1.0 / 355_687_428_096_000.0;
const C2: f64 = 1.0 / 24.0;
const C3: f64 = -1.0 / 720.0;
const C4: f64 = 1.0 / 40_320.0;
const C5: f64 = -1.0 / 3_628_800.0;
const C6: f64 = 1.0 / 479_001_600.0;
const C7: f64 = -1.0 / 87_178_291_200.0;
const C8: f64 = 1.0 / 20_922_789_888_000.0;

/// (sin r, cos r) for |r| ≤ π/4 (a little beyond is harmless).
#[inline(always)]
pub(crate) fn sin_cos_kernel(r: f64) -> (f64, f64) {
    let z = r * r;
    // Estrin's scheme: three levels of independent products instead of a chain of seven.
    let (z2, z4) = (z * z, z * z * (z * z));
    let ps = (S1 + z * S2) + z2 * (S3 + z * S4) + z4 * ((S5 + z * S6) + z2 * (S7 + z * S8));
    // |r z ps| < |r|, so the sum has the sign of r; copysign keeps sin(−0) = −0.
    let sin = (r + r * z * ps).copysign(r);
    let pc = (C2 + z * C3) + z2 * (C4 + z * C5) + z4 * ((C6 + z * C7) + z2 * C8);
    // cos r = w + ((1 − w) − r²/2) + r⁴ P(r²) with w = 1 − r²/2: the middle term recovers the
    // rounding error of w.
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    let cos = w + (((1.0 - w) - hz) + z2 * pc);
    (sin, cos)
}

/// (sin x, cos x) for |x| ≤ [`SIN_COS_FAST_MAX`], without a fallback: the vectorisable core of
/// [`sin_cos`] and of the lane-wise [`crate::lanes::sin_cos`].
#[inline(always)]
pub(crate) fn sin_cos_reduced(x: f64) -> (f64, f64) {
    let shifted = x * FRAC_2_PI + ROUND_MAGIC;
    let k = shifted - ROUND_MAGIC;
    let quadrant = shifted.to_bits() & 3;
    let r = ((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
    let (s, c) = sin_cos_kernel(r);
    // Quadrants 1 and 3 swap sine and cosine; sin is negated in quadrants 2 and 3, cos in 1 and 2.
    let swap = quadrant & 1 == 1;
    let (s, c) = (if swap { c } else { s }, if swap { s } else { c });
    let sin_sign = (quadrant >> 1) << 63;
    let cos_sign = ((quadrant + 1) >> 1 & 1) << 63;
    (f64::from_bits(s.to_bits() ^ sin_sign), f64::from_bits(c.to_bits() ^ cos_sign))
}

/// (sin x, cos x), within a few ulp of the platform's correctly rounded values (see the module
/// docs for the method). NaN and ±∞ give NaN, as `f64::sin_cos` does.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() <= SIN_COS_FAST_MAX { sin_cos_reduced(x) } else { x.sin_cos() }
}

/// cos(atan x) = 1/√(1 + x²), exactly as an identity; one square root instead of two
/// transcendental functions (the PAC2002 combined-slip weights use it).
#[inline(always)]
pub fn cos_atan(x: f64) -> f64 {
    1.0 / (1.0 + x * x).sqrt()
}

/// The elementary functions a model evaluates, chosen per [`crate::models::Arithmetic`]: a model
/// body written once against this trait is compiled for each implementation. The defaults are the
/// platform's `libm`, composed as written; an implementation overrides what it does otherwise.
pub(crate) trait Elementary {
    /// The [`crate::models::Arithmetic`] this implementation stands for, so that a model body
    /// compiled for it can ask a tire ([`crate::tire::TireModel::forces_xy`]) for the same one.
    const ARITHMETIC: crate::models::Arithmetic;
    /// atan x.
    #[inline(always)]
    fn atan(x: f64) -> f64 {
        x.atan()
    }
    /// sin x.
    #[inline(always)]
    fn sin(x: f64) -> f64 {
        x.sin()
    }
    /// cos x.
    #[inline(always)]
    fn cos(x: f64) -> f64 {
        x.cos()
    }
    /// cos(atan x).
    #[inline(always)]
    fn cos_atan(x: f64) -> f64 {
        x.atan().cos()
    }
    /// x², as Python's `x ** 2`: the platform's `pow(x, 2)` (see [`pow2`]).
    #[inline(always)]
    fn square(x: f64) -> f64 {
        pow2(x)
    }
    /// atan of `N` arguments: [`Elementary::atan`] of each by default.
    #[inline(always)]
    fn atan_lanes<const N: usize>(x: [f64; N]) -> [f64; N] {
        x.map(Self::atan)
    }
    /// (sin, cos) of `N` arguments: [`Elementary::sin`] and [`Elementary::cos`] of each by
    /// default.
    #[inline(always)]
    fn sin_cos_lanes<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
        (x.map(Self::sin), x.map(Self::cos))
    }
}

/// x² as CommonRoad's Python code computes `x ** 2`: the platform's `pow(x, 2.0)`. glibc's `pow`
/// is accurate to 0.52 ulp, not correctly rounded, so it differs from x·x by one ulp for about
/// 1 argument in 1300 (0.08 % of uniform random x in [−2, 2]; for example cos 0.509634788314054).
/// Parity needs the call itself: the exponent goes through [`std::hint::black_box`] because the
/// compiler would otherwise replace `pow(x, 2.0)` by x·x.
#[inline]
pub(crate) fn pow2(x: f64) -> f64 {
    x.powf(std::hint::black_box(2.0))
}

/// The platform's `libm`, composed as written (parity with CommonRoad).
pub(crate) struct Platform;

impl Elementary for Platform {
    const ARITHMETIC: crate::models::Arithmetic = crate::models::Arithmetic::Parity;
}

/// The platform's `atan`, `sin` and `cos` with the identity cos(atan x) = 1/√(1 + x²): in `mb`
/// that is faster than this module's [`sin_cos`], which pays off only where the platform's
/// `sincos` sits in a tight dependency chain (`st`).
pub(crate) struct Identities;

impl Elementary for Identities {
    const ARITHMETIC: crate::models::Arithmetic = crate::models::Arithmetic::Fast;
    #[inline(always)]
    fn cos_atan(x: f64) -> f64 {
        cos_atan(x)
    }
    #[inline(always)]
    fn square(x: f64) -> f64 {
        x * x
    }
}

/// [`Identities`] with vdyn's own elementary functions, lane-wise where a model evaluates several
/// at once ([`crate::lanes::atan`], [`crate::lanes::sin_cos`]; a single argument takes the same
/// kernels), so that a model's independent arctangents, sines and cosines share vector
/// instructions: the fast arithmetic of `mb` and `std`, within 2 ulp of the platform's
/// functions.
pub(crate) struct LaneWise;

impl Elementary for LaneWise {
    const ARITHMETIC: crate::models::Arithmetic = crate::models::Arithmetic::Fast;
    #[inline(always)]
    fn atan(x: f64) -> f64 {
        crate::lanes::atan([x])[0]
    }
    #[inline(always)]
    fn sin(x: f64) -> f64 {
        sin_cos(x).0
    }
    #[inline(always)]
    fn cos(x: f64) -> f64 {
        sin_cos(x).1
    }
    #[inline(always)]
    fn cos_atan(x: f64) -> f64 {
        cos_atan(x)
    }
    #[inline(always)]
    fn square(x: f64) -> f64 {
        x * x
    }
    #[inline(always)]
    fn atan_lanes<const N: usize>(x: [f64; N]) -> [f64; N] {
        crate::lanes::atan(x)
    }
    #[inline(always)]
    fn sin_cos_lanes<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
        crate::lanes::sin_cos(x)
    }
}

/// Method syntax for [`Elementary`] on `f64`, so that a model body reads like the published
/// expressions: `x.atan_in::<E>()`.
pub(crate) trait ElementaryExt {
    /// atan.
    fn atan_in<E: Elementary>(self) -> f64;
    /// sin.
    fn sin_in<E: Elementary>(self) -> f64;
    /// cos.
    fn cos_in<E: Elementary>(self) -> f64;
    /// cos ∘ atan.
    fn cos_atan_in<E: Elementary>(self) -> f64;
}

impl ElementaryExt for f64 {
    #[inline(always)]
    fn atan_in<E: Elementary>(self) -> f64 {
        E::atan(self)
    }
    #[inline(always)]
    fn sin_in<E: Elementary>(self) -> f64 {
        E::sin(self)
    }
    #[inline(always)]
    fn cos_in<E: Elementary>(self) -> f64 {
        E::cos(self)
    }
    #[inline(always)]
    fn cos_atan_in<E: Elementary>(self) -> f64 {
        E::cos_atan(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units in the last place between two finite values of the same sign region.
    fn ulps(a: f64, b: f64) -> f64 {
        if a == b {
            return 0.0;
        }
        let scale = f64::EPSILON * a.abs().max(b.abs()).max(f64::MIN_POSITIVE);
        (a - b).abs() / scale
    }

    fn grid() -> Vec<f64> {
        let mut xs = Vec::new();
        // Dense near zero and on every scale up to 10⁶, both signs.
        for e in -300..=60 {
            let base = 10f64.powf(e as f64 / 10.0);
            for m in 0..40 {
                let x = base * (1.0 + m as f64 / 40.0);
                xs.push(x);
                xs.push(-x);
            }
        }
        // Uniform on [−10, 10] and around the quadrant boundaries.
        for i in 0..=200_000 {
            xs.push(-10.0 + 20.0 * i as f64 / 200_000.0);
        }
        for k in -40..=40 {
            let b = k as f64 * std::f64::consts::FRAC_PI_4;
            for d in [-1e-9, -1e-13, 0.0, 1e-13, 1e-9] {
                xs.push(b + d);
            }
        }
        // A deterministic pseudo-random spread up to the fast limit.
        let mut s = 0x9E37_79B9_7F4A_7C15_u64;
        for _ in 0..100_000 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            xs.push(((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2.0 * SIN_COS_FAST_MAX);
        }
        xs
    }

    #[test]
    fn sin_cos_within_two_ulp_of_the_platform() {
        let (mut worst_s, mut worst_c) = (0.0_f64, 0.0_f64);
        // The grid, and the doubles nearest to the zeros k·π/2 of sine and cosine, where a
        // reduction loses its relative accuracy first.
        let mut xs = grid();
        for k in (1..=600_000).step_by(7) {
            let x = k as f64 * std::f64::consts::FRAC_PI_2;
            xs.extend([x, -x, x.next_up(), x.next_down()]);
        }
        for x in xs {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            // Relative to each value, zeros of sine and cosine included: the three-part
            // reduction keeps r accurate to far below its own ulp there.
            let (es, ec) = (ulps(s, s0), ulps(c, c0));
            assert!(
                es <= 2.0 && ec <= 2.0,
                "x = {x:e}: sin {s:e} vs {s0:e} ({es} ulp), cos {c:e} vs {c0:e} ({ec} ulp)"
            );
            worst_s = worst_s.max(es);
            worst_c = worst_c.max(ec);
        }
        eprintln!("sin_cos: worst {worst_s} ulp (sin), {worst_c} ulp (cos)");
        // Small arguments are exact: sin x = x, cos x = 1 below 2⁻²⁷.
        assert_eq!(sin_cos(1e-10), (1e-10, 1.0));
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert_eq!(sin_cos(-0.0).0.to_bits(), (-0.0_f64).to_bits());
    }

    #[test]
    fn sin_cos_beyond_the_fast_range_and_non_finite() {
        for x in [1.5e6, -3.0e9, 1e300, f64::MAX] {
            assert_eq!(sin_cos(x), x.sin_cos());
        }
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let (s, c) = sin_cos(x);
            assert!(s.is_nan() && c.is_nan());
        }
    }

    #[test]
    fn cos_atan_is_the_composition() {
        for x in grid().into_iter().filter(|x| x.abs() < 1e150) {
            let (a, b) = (cos_atan(x), x.atan().cos());
            // The composition in floating point is itself off by up to |x| ulp: the rounding of
            // atan x, amplified by tan(atan x) = x in the relative error of the cosine. (A bound
            // that means something: beyond |x| = 10⁸ it would pass anything within 1 %.)
            if x.abs() < 1e8 {
                assert!(
                    (a - b).abs() <= (4.0 + 2.0 * x.abs()) * f64::EPSILON * b,
                    "x = {x:e}: {a:e} vs {b:e}"
                );
            }
            // And the identity itself: cos² (1 + x²) = 1.
            assert!((a * a * (1.0 + x * x) - 1.0).abs() <= 4.0 * f64::EPSILON, "x = {x:e}");
        }
    }
}
