//! Elementary functions over lanes: sine, cosine, arctangent and the two-argument arctangent of
//! `N` arguments at once, `[f64; N] -> [f64; N]`, for models evaluated for many vehicles in
//! structure-of-arrays form ([`W`] lanes at a time).
//!
//! Every kernel is a branch-free function of one lane mapped over the array: choices are selects
//! (bit masks formed from comparisons), table look-ups are by an index computed in integer
//! arithmetic, so that LLVM turns the same code into vector instructions (eight `f64` in one
//! AVX-512 register, four in AVX2) and a lane's result never depends on its neighbours. The
//! arithmetic is plain IEEE multiplies, adds and divisions, without fused multiply-adds, so the
//! results are the same bits whichever instruction set the loop is compiled for.
//!
//! # sin and cos
//!
//! The scalar kernel of [`crate::math::sin_cos`] (Cody–Waite reduction by π/2 in three parts,
//! Taylor polynomials to r¹⁷ and r¹⁶ on |r| ≤ π/4), bit for bit: within 2 ulp of the platform's
//! `sin` and `cos` up to |x| = [`SIN_COS_FAST_MAX`]. An array with an argument beyond that range
//! takes one test for the whole array and a call of the platform's `sin_cos` for that lane only;
//! NaN and ±∞ give NaN. An array whose every |x| ≤ 0.78 (quadrant 0, where the reduction leaves x
//! as it is) skips the reduction and the quadrant's swaps: the same bits, fewer instructions.
//!
//! # atan and atan2
//!
//! One kernel serves both, atan x being atan2(x, 1) (the same bits). With a = |y|, b = |x|:
//!
//! 1. t = min(a, b)/max(a, b) ∈ [0, 1]; the angle of (b, a) is atan t, or π/2 − atan t when
//!    a > b, and the angle of (x, y) is that, or π minus it when x is negative (−0 included),
//!    with the sign of y.
//! 2. t = c + (t − c): with k the nearest integer to 16t and c = k/16 (c = 0 for k = 0 and 1),
//!    atan t = atan c + atan s, s = (t − c)/(1 + tc), |s| ≤ 1/32 (|s| < 3/32 for c = 0). The
//!    difference t − c is exact (Sterbenz: c/2 ≤ t ≤ 2c for k ≥ 2).
//! 3. atan s by its Taylor series to s¹⁵: the first omitted term bounds the truncation error by
//!    |s|¹⁷/17 < 2·10⁻¹⁸ |s|, far below half an ulp.
//! 4. The base angle (atan c, π/2 − atan c, π − atan c or π/2 + atan c) comes from a table of
//!    68 angles as pairs hi + lo (`tools/lanes_atan_table.py`, 60-digit arithmetic), and the
//!    result is hi + (lo ± atan s).
//!
//! The error bound, before the final rounding: s carries at most 2.5·2⁻⁵³ relative error (the
//! product and the sum in 1 + tc, the division), and |s| ≤ |result|/3 wherever c ≠ 0, so it
//! contributes under 1.2·2⁻⁵³ relative to the result; the polynomial's rounding about as much
//! again relative to atan s; the table's pair is exact to 2⁻¹⁰⁶. Together about 1.5 ulp of the
//! result against the exact value, the platform's `atan`/`atan2` within 1 ulp of it, and the tests
//! below measure the distance to the platform. Method: the classical table-driven reduction
//! (Muller, *Elementary Functions*, 3rd ed., 2016, Ch. 6 and 11; Gal's accurate tables), with the
//! step sizes and the series length chosen here for the bound above.
//!
//! [`atan`] of an array whose every |x| < 3/32 (so c = 0 in every lane: s = |x| and base angle 0,
//! each step exact) evaluates step 3 alone, the same bits without the two divisions and the table
//! look-ups: the slip angles and slips of ordinary driving and the PAC2002 combined-slip weights
//! at their small shifts take this path. An array whose every |x| ≤ 1 swaps no lane's arguments,
//! so t = |x| exactly and step 1's division is left out: one division instead of two.
//!
//! The special values follow C99 Annex F as the platform's `atan2` does: atan2(±0, +0) = ±0,
//! atan2(±0, −0) = ±π, atan2(y, ±0) = ±π/2 for y ≠ 0, atan2(±∞, ±∞) = ±π/4 or ±3π/4,
//! atan2(y, +∞) = ±0 and atan2(y, −∞) = ±π for finite y, atan(±∞) = ±π/2; NaN in either argument
//! gives NaN.
//!
//! # Slices and runtime dispatch
//!
//! [`sin_cos_slice`], [`atan_slice`] and [`atan2_slice`] run the kernels over slices, [`W`] lanes
//! at a time, the last partial batch padded (no scalar tail, so an argument's result does not
//! depend on the slice's length or its position in it). Each is compiled three times by the
//! `multiversion` crate, for x86-64-v4 (AVX-512), x86-64-v3 (AVX2 and FMA) and the baseline
//! x86-64, and the first call picks the best level the CPU has. vdyn itself stays safe Rust
//! (`unsafe_code` is forbidden in the workspace): the calls of the feature-specific clones, which
//! are `unsafe`, are in `multiversion`'s expansion after its feature checks. Without fused
//! multiply-adds in the kernels the three levels give the same bits (tested in every build; in an
//! optimised one, `cargo test --release`, the clones are the vectorised code).

pub use crate::math::SIN_COS_FAST_MAX;
use crate::math::{sin_cos_kernel, sin_cos_reduced};

/// The batch width of the slice functions: eight `f64`, one AVX-512 register, two AVX2 ones.
pub const W: usize = 8;

/// 1.5·2⁵² (as in [`crate::math`]): adding it rounds to an integer held in the low bits.
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;

/// `a` where `m`, else `b`: a bit-mask blend, which vectorises as a select.
#[inline(always)]
fn select(m: bool, a: f64, b: f64) -> f64 {
    let mask = 0u64.wrapping_sub(u64::from(m));
    f64::from_bits((a.to_bits() & mask) | (b.to_bits() & !mask))
}

/// (sin x, cos x) lane by lane; see the module docs.
#[inline(always)]
pub fn sin_cos<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    let (mut sin, mut cos) = ([0.0; N], [0.0; N]);
    // One test for the array: with every argument in the first quadrant's reduction (k = 0) the
    // reduced argument is x itself and no quadrant swaps, so the polynomials alone give the full
    // reduction's bits (the combined-slip weights at their small shifts, small angles).
    if x.iter().fold(true, |all, &x| all & (x.abs() <= SIN_COS_NO_REDUCTION)) {
        for ((s, c), &x) in sin.iter_mut().zip(cos.iter_mut()).zip(x.iter()) {
            (*s, *c) = sin_cos_kernel(x);
        }
        return (sin, cos);
    }
    for ((s, c), &x) in sin.iter_mut().zip(cos.iter_mut()).zip(x.iter()) {
        (*s, *c) = sin_cos_reduced(x);
    }
    // One test for the array (no short circuit: a vector compare); the platform's function only
    // for a finite argument beyond the reduction's range.
    let beyond = |x: f64| (x.abs() > SIN_COS_FAST_MAX) & x.is_finite();
    if x.iter().fold(false, |any, &x| any | beyond(x)) {
        platform_sin_cos_beyond(&x, &mut sin, &mut cos);
    }
    (sin, cos)
}

/// The platform's sine and cosine of the lanes beyond the reduction's range: rare, so kept out
/// of line (inlined into every caller it would multiply the vectorised code it sits in).
#[cold]
#[inline(never)]
fn platform_sin_cos_beyond<const N: usize>(x: &[f64; N], sin: &mut [f64; N], cos: &mut [f64; N]) {
    for ((s, c), &x) in sin.iter_mut().zip(cos.iter_mut()).zip(x.iter()) {
        if (x.abs() > SIN_COS_FAST_MAX) & x.is_finite() {
            (*s, *c) = x.sin_cos();
        }
    }
}

/// sin x lane by lane.
#[inline(always)]
pub fn sin<const N: usize>(x: [f64; N]) -> [f64; N] {
    sin_cos(x).0
}

/// cos x lane by lane.
#[inline(always)]
pub fn cos<const N: usize>(x: [f64; N]) -> [f64; N] {
    sin_cos(x).1
}

/// atan x lane by lane (= atan2(x, 1)); see the module docs.
#[inline(always)]
pub fn atan<const N: usize>(x: [f64; N]) -> [f64; N] {
    let mut out = [0.0; N];
    // Tests for the whole array, false for NaN (which takes the full kernel). With every
    // |x| < 3/32 the table's step is c = 0 in every lane, the reduction the identity and the
    // series alone gives the full kernel's bits, without its two divisions and table look-ups
    // (slip angles and slips of ordinary driving, the combined-slip weights at their small
    // shifts); with every |x| ≤ 1 no lane swaps its arguments, and the first division is by 1.
    if x.iter().fold(true, |all, &x| all & (x.abs() < ATAN_SERIES_MAX)) {
        for (o, &x) in out.iter_mut().zip(x.iter()) {
            *o = atan_series(x);
        }
    } else if x.iter().fold(true, |all, &x| all & (x.abs() <= 1.0)) {
        for (o, &x) in out.iter_mut().zip(x.iter()) {
            *o = atan_unit(x);
        }
    } else {
        for (o, &x) in out.iter_mut().zip(x.iter()) {
            *o = atan2_one(x, 1.0);
        }
    }
    out
}

/// atan2(y, x) lane by lane: the angle of the point (x, y) in (−π, π]; see the module docs.
#[inline(always)]
pub fn atan2<const N: usize>(y: [f64; N], x: [f64; N]) -> [f64; N] {
    let mut out = [0.0; N];
    for ((o, &y), &x) in out.iter_mut().zip(y.iter()).zip(x.iter()) {
        *o = atan2_one(y, x);
    }
    out
}

/// The slices given to a slice function have different lengths.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("{function}: {input} arguments but an output slice of {output} values")]
pub struct LengthMismatch {
    /// The slice function.
    pub function: &'static str,
    /// The number of arguments.
    pub input: usize,
    /// The length of the first output (or second argument) slice that differs.
    pub output: usize,
}

fn check(function: &'static str, input: usize, others: &[usize]) -> Result<(), LengthMismatch> {
    match others.iter().find(|&&n| n != input) {
        Some(&output) => Err(LengthMismatch { function, input, output }),
        None => Ok(()),
    }
}

/// The last, partial batch padded with zeros: every argument goes through the same lane code.
#[inline(always)]
fn pad(tail: &[f64]) -> [f64; W] {
    let mut lane = [0.0; W];
    lane.iter_mut().zip(tail).for_each(|(l, &t)| *l = t);
    lane
}

#[inline(always)]
fn fill(out: &mut [f64], lane: &[f64; W]) {
    out.iter_mut().zip(lane).for_each(|(o, &v)| *o = v);
}

#[inline(always)]
fn sin_cos_batches(x: &[f64], sin: &mut [f64], cos: &mut [f64]) {
    let (xb, xt) = x.as_chunks::<W>();
    let (sb, st) = sin.as_chunks_mut::<W>();
    let (cb, ct) = cos.as_chunks_mut::<W>();
    for ((x, s), c) in xb.iter().zip(sb).zip(cb) {
        (*s, *c) = sin_cos(*x);
    }
    let (s, c) = sin_cos(pad(xt));
    fill(st, &s);
    fill(ct, &c);
}

#[inline(always)]
fn atan_batches(x: &[f64], out: &mut [f64]) {
    let (xb, xt) = x.as_chunks::<W>();
    let (ob, ot) = out.as_chunks_mut::<W>();
    for (x, o) in xb.iter().zip(ob) {
        *o = atan(*x);
    }
    fill(ot, &atan(pad(xt)));
}

#[inline(always)]
fn atan2_batches(y: &[f64], x: &[f64], out: &mut [f64]) {
    let (yb, yt) = y.as_chunks::<W>();
    let (xb, xt) = x.as_chunks::<W>();
    let (ob, ot) = out.as_chunks_mut::<W>();
    for ((y, x), o) in yb.iter().zip(xb).zip(ob) {
        *o = atan2(*y, *x);
    }
    fill(ot, &atan2(pad(yt), pad(xt)));
}

/// A slice function compiled for each dispatch level: `$best` chooses at run time between
/// x86-64-v4 (AVX-512; `multiversion` asks for Ice Lake's extensions too, so older AVX-512 CPUs
/// take v3), x86-64-v3 (AVX2) and the baseline; `$v3` (v3 or the baseline) and `$baseline` are
/// the lower levels, for the tests that compare the levels bit for bit.
macro_rules! dispatched {
    ($best:ident, $v3:ident, $baseline:ident, $batches:ident, ($($a:ident: $t:ty),*)) => {
        #[multiversion::multiversion(targets(
            "x86_64+avx+avx2+avx512bw+avx512cd+avx512dq+avx512f+avx512vl+bmi1+bmi2+fma+lzcnt+movbe+popcnt",
            "x86_64+avx+avx2+bmi1+bmi2+fma+lzcnt+movbe+popcnt",
        ))]
        fn $best($($a: $t),*) {
            $batches($($a),*)
        }
        #[cfg(test)]
        #[multiversion::multiversion(targets("x86_64+avx+avx2+bmi1+bmi2+fma+lzcnt+movbe+popcnt"))]
        fn $v3($($a: $t),*) {
            $batches($($a),*)
        }
        #[cfg(test)]
        fn $baseline($($a: $t),*) {
            $batches($($a),*)
        }
    };
}

dispatched!(sin_cos_best, sin_cos_v3, sin_cos_baseline, sin_cos_batches, (x: &[f64], sin: &mut [f64], cos: &mut [f64]));
dispatched!(atan_best, atan_v3, atan_baseline, atan_batches, (x: &[f64], out: &mut [f64]));
dispatched!(atan2_best, atan2_v3, atan2_baseline, atan2_batches, (y: &[f64], x: &[f64], out: &mut [f64]));

/// sin and cos of every argument, [`W`] at a time with the widest vector instructions the CPU
/// has (chosen once, at the first call). The results are the bits of [`sin_cos`] at every
/// dispatch level, whatever the slice's length or an argument's position in it.
///
/// # Errors
///
/// [`LengthMismatch`] when `sin` or `cos` is not as long as `x`.
///
/// ```
/// let x = [0.0, 1.0, -2.5];
/// let (mut s, mut c) = ([0.0; 3], [0.0; 3]);
/// vdyn::lanes::sin_cos_slice(&x, &mut s, &mut c)?;
/// assert!((s[1] - 1f64.sin()).abs() < 1e-15 && c[0] == 1.0);
/// # Ok::<(), vdyn::lanes::LengthMismatch>(())
/// ```
pub fn sin_cos_slice(x: &[f64], sin: &mut [f64], cos: &mut [f64]) -> Result<(), LengthMismatch> {
    check("sin_cos_slice", x.len(), &[sin.len(), cos.len()])?;
    sin_cos_best(x, sin, cos);
    Ok(())
}

/// atan of every argument, as [`sin_cos_slice`] dispatches.
///
/// # Errors
///
/// [`LengthMismatch`] when `out` is not as long as `x`.
pub fn atan_slice(x: &[f64], out: &mut [f64]) -> Result<(), LengthMismatch> {
    check("atan_slice", x.len(), &[out.len()])?;
    atan_best(x, out);
    Ok(())
}

/// atan2(y, x) of every pair, as [`sin_cos_slice`] dispatches.
///
/// # Errors
///
/// [`LengthMismatch`] when `x` or `out` is not as long as `y`.
pub fn atan2_slice(y: &[f64], x: &[f64], out: &mut [f64]) -> Result<(), LengthMismatch> {
    check("atan2_slice", y.len(), &[x.len(), out.len()])?;
    atan2_best(y, x, out);
    Ok(())
}

// Taylor coefficients of atan s = s + s z (A1 + z A2 + …), z = s².
const A1: f64 = -1.0 / 3.0;
const A2: f64 = 1.0 / 5.0;
const A3: f64 = -1.0 / 7.0;
const A4: f64 = 1.0 / 9.0;
const A5: f64 = -1.0 / 11.0;
const A6: f64 = 1.0 / 13.0;
const A7: f64 = -1.0 / 15.0;

/// The largest |x| whose sine and cosine [`sin_cos`] takes without a reduction: below it the
/// quadrant k = round(x · 2/π) is 0 (|x · 2/π| ≤ 0.78 · 0.64 < 1/2, whatever the rounding of the
/// product), so the reduced argument is x exactly.
const SIN_COS_NO_REDUCTION: f64 = 0.78;

/// The bound below which [`atan`] takes the series alone: 16 |x| < 1.5 rounds to k = 0 or 1, the
/// table entries whose step is c = 0 (an exact comparison: 16 x is exact).
const ATAN_SERIES_MAX: f64 = 0.09375;

/// [`atan2_one`]`(x, 1)` for |x| < [`ATAN_SERIES_MAX`]: t = |x|/1 = |x|, c = 0, s = (t − 0)/(1 + t·0)
/// = t, base angle 0 + (0 + atan s) = atan s, each step exact, so the same bits.
#[inline(always)]
fn atan_series(x: f64) -> f64 {
    atan_poly(x.abs()).copysign(x)
}

/// [`atan2_one`]`(x, 1)` for |x| ≤ 1: no swap, so t = |x|/1 = |x| exactly and the rest is the
/// same; one division instead of two.
#[inline(always)]
fn atan_unit(x: f64) -> f64 {
    atan_reduced(x.abs(), 0, 0, x)
}

/// atan s for |s| < 3/32 by its Taylor series to s¹⁵ (step 3 of the module docs).
#[inline(always)]
fn atan_poly(s: f64) -> f64 {
    let z = s * s;
    let (z2, z4) = (z * z, (z * z) * (z * z));
    let p = (A1 + z * A2) + z2 * (A3 + z * A4) + z4 * ((A5 + z * A6) + z2 * A7);
    s + s * z * p
}

/// The branch-free atan2 of one lane.
#[inline(always)]
fn atan2_one(y: f64, x: f64) -> f64 {
    let (a, b) = (y.abs(), x.abs());
    let swap = a > b;
    let (num, den) = (select(swap, b, a), select(swap, a, b));
    let t = num / den;
    // 0/0 and ∞/∞ (NaN in either argument keeps t NaN).
    let t = select((den == 0.0) & (num == 0.0), 0.0, t);
    let t = select((num == f64::INFINITY) & (den == f64::INFINITY), 1.0, t);
    atan_reduced(t, u64::from(swap), x.to_bits() >> 63, y)
}

/// Steps 2–4 of the module docs: the angle for t = min/max ∈ [0, 1], whether the arguments were
/// swapped (`swap_bit`) and x negative (`negx`), with the sign of `y`.
#[inline(always)]
fn atan_reduced(t: f64, swap_bit: u64, negx: u64, y: f64) -> f64 {
    let shifted = t * 16.0 + ROUND_MAGIC;
    let k = shifted.to_bits() & 31;
    let c = select(k < 2, 0.0, (shifted - ROUND_MAGIC) * (1.0 / 16.0));
    let s = (t - c) / (1.0 + t * c);
    let atan_s = atan_poly(s);
    // The base angles π/2 − atan c and π − atan c subtract atan s.
    let atan_s = f64::from_bits(atan_s.to_bits() ^ ((swap_bit ^ negx) << 63));
    let i = ((k | swap_bit << 5 | negx << 6) & 127) as usize;
    (BASE_HI[i] + (BASE_LO[i] + atan_s)).copysign(y)
}

// Generated by `tools/lanes_atan_table.py`: base angles, entry k | swap << 5 | negx << 6.
// The entries for c = 0 and c = 1 are the nearest doubles to π/4, π/2, π, as the constants are.
#[allow(clippy::approx_constant)]
const BASE_HI: [f64; 128] = [
    0.0,
    0.0,
    0.12435499454676144,
    0.18534794999569476,
    0.24497866312686414,
    0.3028848683749714,
    0.35877067027057225,
    0.4124104415973873,
    0.4636476090008061,
    0.5123894603107377,
    0.5585993153435624,
    0.6022873461349642,
    0.6435011087932844,
    0.6823165548747481,
    0.7188299996216245,
    0.7531512809621944,
    0.7853981633974483,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    1.5707963267948966,
    1.5707963267948966,
    1.446441332248135,
    1.3854483767992019,
    1.3258176636680326,
    1.2679114584199251,
    1.2120256565243244,
    1.1583858851975093,
    1.1071487177940904,
    1.0584068664841588,
    1.0121970114513341,
    0.9685089806599324,
    0.9272952180016122,
    0.8884797719201485,
    0.8519663271732721,
    0.8176450458327023,
    0.7853981633974483,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    3.141592653589793,
    3.141592653589793,
    3.017237659043032,
    2.9562447035940984,
    2.896613990462929,
    2.838707785214822,
    2.782821983319221,
    2.729182211992406,
    2.677945044588987,
    2.6292031932790554,
    2.5829933382462307,
    2.539305307454829,
    2.498091544796509,
    2.459276098715045,
    2.4227626539681686,
    2.388441372627599,
    2.356194490192345,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    1.5707963267948966,
    1.5707963267948966,
    1.695151321341658,
    1.7561442767905915,
    1.8157749899217608,
    1.873681195169868,
    1.9295669970654687,
    1.9832067683922838,
    2.0344439357957027,
    2.0831857871056343,
    2.129395642138459,
    2.173083672929861,
    2.214297435588181,
    2.2531128816696446,
    2.289626326416521,
    2.323947607757091,
    2.356194490192345,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
];
#[allow(clippy::approx_constant)]
const BASE_LO: [f64; 128] = [
    0.0,
    0.0,
    -3.1253241424539383e-18,
    4.180692268843079e-18,
    1.0698755618734451e-17,
    -1.1010827903001369e-17,
    -2.4623815582638635e-17,
    -1.587652227770689e-17,
    2.2698777452961687e-17,
    -2.5462781472855804e-17,
    -5.4556305485916264e-18,
    2.950430737228402e-17,
    1.5834785051444286e-17,
    6.943223671560008e-18,
    -2.1478388444456983e-17,
    -2.4256934659182068e-17,
    3.061616997868383e-17,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    6.123233995736766e-17,
    6.123233995736766e-17,
    9.211323971545052e-17,
    1.540496457266753e-18,
    -8.824429373951136e-17,
    7.224316786036903e-17,
    3.034500430874847e-17,
    2.1597711003816724e-17,
    9.40447137356638e-17,
    8.669512143022346e-17,
    6.668797050595929e-17,
    3.172803258508363e-17,
    4.5397554905923374e-17,
    5.428911628580765e-17,
    -2.831157406069101e-17,
    -2.553302784596593e-17,
    3.061616997868383e-17,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    1.2246467991473532e-16,
    1.2246467991473532e-16,
    -6.869902525221314e-17,
    6.277283641463441e-17,
    1.950326511428876e-16,
    -8.856909710729462e-17,
    9.157734426611613e-17,
    -1.3921455396384692e-16,
    1.5527705369303147e-16,
    1.4792746138759113e-16,
    1.2792031046332694e-16,
    2.0398267500496694e-16,
    -4.392407599224622e-18,
    1.155214562431753e-16,
    1.439430683591923e-16,
    3.569931211140173e-17,
    9.184850993605148e-17,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    6.123233995736766e-17,
    6.123233995736766e-17,
    3.0351440199284805e-17,
    -1.0112042146756275e-16,
    -1.133563127078463e-17,
    5.022151205436629e-17,
    9.211967560598685e-17,
    1.0086696891091859e-16,
    2.841996617907152e-17,
    3.5769558484511857e-17,
    5.577670940877603e-17,
    -2.0285655132863968e-17,
    1.880894274713276e-16,
    6.817556362892767e-17,
    3.975395151291068e-17,
    1.4799770776070126e-16,
    9.184850993605148e-17,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
];

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units in the last place, relative to the larger value (as in `math`'s tests).
    fn ulps(a: f64, b: f64) -> f64 {
        if a == b {
            return 0.0;
        }
        let scale = f64::EPSILON * a.abs().max(b.abs()).max(f64::MIN_POSITIVE);
        (a - b).abs() / scale
    }

    /// A seeded xorshift generator, for reproducible random samples.
    struct Rng(u64);

    impl Rng {
        fn next(&mut self) -> u64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            self.0
        }
        /// Uniform in [0, 1).
        fn unit(&mut self) -> f64 {
            (self.next() >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// Applies a lane function to many arguments, W at a time (the last batch padded).
    fn map(xs: &[f64], f: impl Fn([f64; W]) -> [f64; W]) -> Vec<f64> {
        let mut out = Vec::with_capacity(xs.len());
        for chunk in xs.chunks(W) {
            let mut lane = [0.0; W];
            lane.iter_mut().zip(chunk).for_each(|(l, &x)| *l = x);
            out.extend_from_slice(&f(lane)[..chunk.len()]);
        }
        out
    }

    /// The arguments of the vehicle models' sines and cosines: |x| ≤ 10⁴, dense near zero, on a
    /// uniform grid, next to the zeros k·π/2, and a seeded random sample.
    fn sin_cos_arguments() -> Vec<f64> {
        let mut xs = vec![0.0, -0.0, 1e-300, 5e-324];
        for e in -300..=40 {
            let base = 10f64.powf(e as f64 / 10.0);
            for m in 0..20 {
                let x = base * (1.0 + m as f64 / 20.0);
                xs.extend([x, -x]);
            }
        }
        for i in 0..=200_000 {
            xs.push(-1e4 + 2e4 * i as f64 / 200_000.0);
        }
        for k in 1..=6_366 {
            let x = k as f64 * std::f64::consts::FRAC_PI_2;
            xs.extend([x, -x, x.next_up(), x.next_down()]);
        }
        let mut rng = Rng(0x2545_F491_4F6C_DD1D);
        for _ in 0..200_000 {
            xs.push((rng.unit() - 0.5) * 2e4);
        }
        xs
    }

    #[test]
    fn lanes_sin_cos_within_two_ulp_of_the_platform() {
        let xs = sin_cos_arguments();
        let (sin_l, cos_l) = (map(&xs, sin), map(&xs, cos));
        let (mut worst_s, mut worst_c) = (0.0_f64, 0.0_f64);
        for ((&x, &s), &c) in xs.iter().zip(&sin_l).zip(&cos_l) {
            let (es, ec) = (ulps(s, x.sin()), ulps(c, x.cos()));
            assert!(es <= 2.0 && ec <= 2.0, "x = {x:e}: sin {es} ulp, cos {ec} ulp");
            // The scalar kernel's bits.
            assert_eq!((s, c), crate::math::sin_cos(x), "x = {x:e}");
            worst_s = worst_s.max(es);
            worst_c = worst_c.max(ec);
        }
        eprintln!("lanes sin_cos: worst {worst_s} ulp (sin), {worst_c} ulp (cos)");
        assert_eq!(sin([-0.0; W])[3].to_bits(), (-0.0_f64).to_bits());
    }

    #[test]
    fn lanes_sin_cos_beyond_the_range_and_non_finite() {
        let x = [1.5e6, -3.0e9, 1.0, f64::MAX, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 2.0];
        let (s, c) = sin_cos(x);
        for i in 0..4 {
            assert_eq!((s[i], c[i]), x[i].sin_cos(), "x = {:e}", x[i]);
        }
        assert_eq!((s[7], c[7]), crate::math::sin_cos(2.0));
        for i in 4..7 {
            assert!(s[i].is_nan() && c[i].is_nan(), "x = {}", x[i]);
        }
    }

    /// Every magnitude of the finite doubles, both signs, dense where the reduction switches.
    fn atan_arguments() -> Vec<f64> {
        let mut xs = vec![0.0, -0.0, 5e-324, -5e-324, f64::MIN_POSITIVE, f64::MAX, -f64::MAX];
        for e in -3070..=3080 {
            let x = 10f64.powf(e as f64 / 10.0);
            xs.extend([x, -x]);
        }
        for i in 0..=100_000 {
            xs.push(-20.0 + 40.0 * i as f64 / 100_000.0);
        }
        // The table's steps k/16 and the midpoints (2k + 1)/32 between them, and their
        // reciprocals (the arguments beyond 1).
        for j in 0..=32 {
            let t = j as f64 / 32.0;
            for x in [t, 1.0 / t] {
                let mut v = x;
                let mut w = x;
                for _ in 0..4 {
                    xs.extend([v, w, -v, -w]);
                    v = v.next_up();
                    w = w.next_down();
                }
            }
        }
        // Random finite doubles (random bits) and random values of moderate size.
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
        while xs.len() < 700_000 {
            let x = f64::from_bits(rng.next());
            if x.is_finite() {
                xs.push(x);
            }
            xs.push((rng.unit() - 0.5) * 200.0);
        }
        xs
    }

    /// The short paths give the full kernels' bits: the arctangent's series below 3/32 (the
    /// table's step c = 0) and its single division up to 1 (no swap), the sine and cosine
    /// polynomials without a reduction up to 0.78 (quadrant 0); argument by argument, and
    /// through the array functions, which take a path only when every lane qualifies.
    #[test]
    fn lanes_short_paths_give_the_full_kernels_bits() {
        let mut xs = vec![0.0, -0.0, 5e-324, -5e-324, f64::MIN_POSITIVE, 1e-300];
        for e in -3230..=-2 {
            let x = 10f64.powf(e as f64 / 10.0);
            xs.extend([x, -x]);
        }
        for bound in [ATAN_SERIES_MAX, SIN_COS_NO_REDUCTION] {
            let mut v = bound;
            for _ in 0..64 {
                v = v.next_down();
                xs.extend([v, -v]);
            }
        }
        let mut rng = Rng(0x2545_F491_4F6C_DD1D);
        xs.extend([1.0, -1.0, 1.0f64.next_down(), 0.5, -0.96875]);
        while xs.len() < 400_000 {
            xs.push(rng.unit() * 2.0 - 1.0);
            xs.push((rng.unit() - 0.5) * 2.0 * ATAN_SERIES_MAX);
            xs.push((rng.unit() - 0.5) * 2.0 * SIN_COS_NO_REDUCTION);
        }
        let mut series = 0;
        for &x in &xs {
            if x.abs() < ATAN_SERIES_MAX {
                assert_eq!(atan_series(x).to_bits(), atan2_one(x, 1.0).to_bits(), "atan {x:e}");
                series += 1;
            }
            if x.abs() <= 1.0 {
                assert_eq!(atan_unit(x).to_bits(), atan2_one(x, 1.0).to_bits(), "atan {x:e}");
            }
            if x.abs() <= SIN_COS_NO_REDUCTION {
                let ((s, c), (rs, rc)) = (sin_cos_kernel(x), sin_cos_reduced(x));
                assert_eq!((s.to_bits(), c.to_bits()), (rs.to_bits(), rc.to_bits()), "sin_cos {x:e}");
            }
        }
        assert!(series > 150_000, "{series} arguments below the series bound");
        let small = [0.01, -0.09, 0.0, -0.0, 1e-9, 0.05, -0.003, 0.093_749_999];
        let (mut unit, mut mixed) = (small, small);
        unit[3] = -1.0;
        mixed[7] = 1.5;
        for x in [small, unit, mixed] {
            let (a, (s, c)) = (atan(x), sin_cos(x));
            for i in 0..W {
                let (rs, rc) = sin_cos_reduced(x[i]);
                assert_eq!(a[i].to_bits(), atan2_one(x[i], 1.0).to_bits(), "atan {:e}", x[i]);
                assert_eq!((s[i].to_bits(), c[i].to_bits()), (rs.to_bits(), rc.to_bits()), "{:e}", x[i]);
            }
        }
    }

    #[test]
    fn lanes_atan_within_two_ulp_of_the_platform() {
        let xs = atan_arguments();
        let mut worst = 0.0_f64;
        for (&x, &a) in xs.iter().zip(&map(&xs, atan)) {
            let e = ulps(a, x.atan());
            assert!(e <= 2.0, "x = {x:e}: {a:e} against {:e} ({e} ulp)", x.atan());
            assert_eq!(a.is_sign_negative(), x.is_sign_negative(), "x = {x:e}");
            worst = worst.max(e);
        }
        eprintln!("lanes atan: worst {worst} ulp");
        let a = atan([f64::INFINITY, f64::NEG_INFINITY, f64::NAN, 1.0, -1.0, 0.0, -0.0, 1e-310]);
        assert_eq!(a[..2], [f64::INFINITY.atan(), f64::NEG_INFINITY.atan()]);
        assert!(a[2].is_nan());
        assert_eq!(a[3..5], [1f64.atan(), (-1f64).atan()]);
        assert_eq!(a[5].to_bits(), 0);
        assert_eq!(a[6].to_bits(), (-0.0_f64).to_bits());
        assert_eq!(a[7], 1e-310);
    }

    #[test]
    fn lanes_atan2_within_two_ulp_of_the_platform_in_every_quadrant() {
        let mut rng = Rng(0xD1B5_4A32_D192_ED03);
        let (mut ys, mut xs) = (Vec::new(), Vec::new());
        // Points on circles of every radius (all angles), and pairs of independent magnitudes
        // (ratios from underflow to overflow), each in all four quadrants.
        for i in 0..100_000 {
            let angle = (rng.unit() - 0.5) * 2.0 * std::f64::consts::PI;
            let r = 10f64.powf((rng.unit() - 0.5) * 600.0);
            ys.push(r * angle.sin());
            xs.push(r * angle.cos());
            let (y, x) = (10f64.powf((rng.unit() - 0.5) * 40.0), 10f64.powf((rng.unit() - 0.5) * 40.0));
            let (sy, sx) = (if i & 1 == 0 { 1.0 } else { -1.0 }, if i & 2 == 0 { 1.0 } else { -1.0 });
            ys.push(sy * y);
            xs.push(sx * x);
        }
        // Directions on a fine grid of angles, with the two axes and the diagonals.
        for i in 0..=20_000 {
            let angle = -std::f64::consts::PI + 2.0 * std::f64::consts::PI * i as f64 / 20_000.0;
            ys.push(angle.sin());
            xs.push(angle.cos());
        }
        let mut worst = 0.0_f64;
        for chunk in 0..ys.len() / W {
            let y: [f64; W] = std::array::from_fn(|i| ys[chunk * W + i]);
            let x: [f64; W] = std::array::from_fn(|i| xs[chunk * W + i]);
            let out = atan2(y, x);
            for i in 0..W {
                let expected = y[i].atan2(x[i]);
                let e = ulps(out[i], expected);
                assert!(
                    e <= 2.0,
                    "atan2({:e}, {:e}) = {:e} against {expected:e} ({e} ulp)",
                    y[i],
                    x[i],
                    out[i]
                );
                worst = worst.max(e);
            }
        }
        eprintln!("lanes atan2: worst {worst} ulp");
    }

    #[test]
    fn lanes_atan2_special_values_are_the_platforms() {
        let values = [0.0, -0.0, 1.0, -1.0, 3e-320, -2.5e300, f64::INFINITY, f64::NEG_INFINITY, f64::NAN];
        for &y in &values {
            for &x in &values {
                let out = atan2([y; W], [x; W])[5];
                let expected = y.atan2(x);
                if expected.is_nan() {
                    assert!(out.is_nan(), "atan2({y}, {x}) = {out}");
                } else {
                    assert_eq!(
                        out.to_bits(),
                        expected.to_bits(),
                        "atan2({y}, {x}) = {out} against {expected}"
                    );
                }
            }
        }
    }

    #[test]
    fn lanes_a_lanes_result_does_not_depend_on_its_neighbours() {
        let probes = [0.3, -7.25, 1e-8, 1234.5, -0.0, 40.0, f64::NAN, 2e6];
        let neighbours = [0.0, f64::NAN, f64::INFINITY, -1e9, 0.7];
        for &v in &probes {
            let (s0, c0) = sin_cos([v; W]);
            let (a0, b0) = (atan([v; W]), atan2([v; W], [-0.5; W]));
            for lane in 0..W {
                for &n in &neighbours {
                    let mut x = [n; W];
                    x[lane] = v;
                    let (s, c) = sin_cos(x);
                    let mut xx = [n; W];
                    xx[lane] = -0.5;
                    let (a, b) = (atan(x), atan2(x, xx));
                    for (got, want) in
                        [(s[lane], s0[0]), (c[lane], c0[0]), (a[lane], a0[0]), (b[lane], b0[0])]
                    {
                        assert_eq!(got.to_bits(), want.to_bits(), "v = {v}, lane {lane}, neighbours {n}");
                    }
                }
            }
        }
    }

    /// Arguments for the slice functions: ordinary values, the special ones, and some beyond
    /// the sine's reduction range.
    fn slice_arguments(n: usize) -> Vec<f64> {
        let mut rng = Rng(0xA076_1D64_78BD_642F);
        let special = [0.0, -0.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 3e7, -1e300, 5e-324];
        (0..n)
            .map(|i| match i % 17 {
                3 => special[(i / 17) % special.len()],
                5 => f64::from_bits(rng.next()),
                _ => (rng.unit() - 0.5) * 2e4,
            })
            .collect()
    }

    type SinCosFn = fn(&[f64], &mut [f64], &mut [f64]);
    type AtanFn = fn(&[f64], &mut [f64]);
    type Atan2Fn = fn(&[f64], &[f64], &mut [f64]);

    fn same_bits(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(a, b)| a.to_bits() == b.to_bits())
    }

    #[test]
    fn lanes_every_dispatch_level_gives_the_same_bits() {
        eprintln!(
            "CPU: avx512f {}, avx512vbmi2 {}, avx2 {}, fma {}",
            std::arch::is_x86_feature_detected!("avx512f"),
            std::arch::is_x86_feature_detected!("avx512vbmi2"),
            std::arch::is_x86_feature_detected!("avx2"),
            std::arch::is_x86_feature_detected!("fma"),
        );
        let n = 4096 + 5;
        let (x, y) = (slice_arguments(n), slice_arguments(n + 1)[1..].to_vec());
        let sin_cos_levels: [(&str, SinCosFn); 3] =
            [("dispatched", sin_cos_best), ("v3", sin_cos_v3), ("baseline", sin_cos_baseline)];
        let atan2_levels: [(&str, Atan2Fn); 3] =
            [("dispatched", atan2_best), ("v3", atan2_v3), ("baseline", atan2_baseline)];
        let atan_levels: [(&str, AtanFn); 3] =
            [("dispatched", atan_best), ("v3", atan_v3), ("baseline", atan_baseline)];
        // The lane functions one argument at a time: the reference bits.
        let one = |f: &dyn Fn([f64; W]) -> [f64; W], v: f64| f([v; W])[0];
        let want_s: Vec<f64> = x.iter().map(|&v| one(&sin, v)).collect();
        let want_c: Vec<f64> = x.iter().map(|&v| one(&cos, v)).collect();
        let want_a: Vec<f64> = x.iter().map(|&v| one(&atan, v)).collect();
        let want_a2: Vec<f64> = y.iter().zip(&x).map(|(&y, &x)| atan2([y; W], [x; W])[0]).collect();
        for (level, f) in sin_cos_levels {
            let (mut s, mut c) = (vec![0.0; n], vec![0.0; n]);
            f(&x, &mut s, &mut c);
            assert!(same_bits(&s, &want_s) && same_bits(&c, &want_c), "sin_cos, {level}");
        }
        for (level, f) in atan_levels {
            let mut a = vec![0.0; n];
            f(&x, &mut a);
            assert!(same_bits(&a, &want_a), "atan, {level}");
        }
        for (level, f) in atan2_levels {
            let mut a = vec![0.0; n];
            f(&y, &x, &mut a);
            assert!(same_bits(&a, &want_a2), "atan2, {level}");
        }
    }

    #[test]
    fn lanes_slice_results_do_not_depend_on_length_or_position() {
        let x = slice_arguments(3 * W + 3);
        let mut want = vec![0.0; x.len()];
        atan_slice(&x, &mut want).unwrap_or_default();
        let (mut want_s, mut want_c) = (vec![0.0; x.len()], vec![0.0; x.len()]);
        sin_cos_slice(&x, &mut want_s, &mut want_c).unwrap_or_default();
        // Every window of every length, so each argument sits at each lane position, in full
        // batches and in the padded last one.
        for start in 0..x.len() {
            for len in 0..=x.len() - start {
                let window = &x[start..start + len];
                let mut a = vec![0.0; len];
                atan_slice(window, &mut a).unwrap_or_default();
                assert!(same_bits(&a, &want[start..start + len]), "atan, [{start}; {len}]");
                let (mut s, mut c) = (vec![0.0; len], vec![0.0; len]);
                sin_cos_slice(window, &mut s, &mut c).unwrap_or_default();
                assert!(same_bits(&s, &want_s[start..start + len]), "sin, [{start}; {len}]");
                assert!(same_bits(&c, &want_c[start..start + len]), "cos, [{start}; {len}]");
            }
        }
    }

    #[test]
    fn lanes_slice_lengths_are_checked() {
        let (x, mut a, mut b) = ([1.0; 5], [0.0; 5], [0.0; 4]);
        let err = sin_cos_slice(&x, &mut a, &mut b);
        assert_eq!(err, Err(LengthMismatch { function: "sin_cos_slice", input: 5, output: 4 }));
        assert!(atan_slice(&x, &mut b).is_err());
        assert!(atan2_slice(&x, &b, &mut a).is_err());
        assert!(atan2_slice(&x, &x, &mut a).is_ok());
        assert_eq!(a[2], atan2([1.0; W], [1.0; W])[0]);
        assert!(atan_slice(&[], &mut []).is_ok());
    }
}
