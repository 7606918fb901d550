//! [`V`], `[f64; W]` with lane-wise arithmetic, and [`Mask`], its comparisons: plain loops over
//! arrays that LLVM turns into vector instructions at each dispatch level.

use super::W;
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// One `f64` per lane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct V(pub [f64; W]);

/// One flag per lane, as all-ones or all-zero 64-bit words (so that [`select`] is a bit blend).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Mask(pub [u64; W]);

macro_rules! binary {
    ($trait:ident, $f:ident, $op:tt) => {
        impl $trait for V {
            type Output = V;
            #[inline(always)]
            fn $f(self, rhs: V) -> V {
                let mut out = self.0;
                for (o, r) in out.iter_mut().zip(rhs.0) {
                    *o $op r;
                }
                V(out)
            }
        }
    };
}

binary!(Add, add, +=);
binary!(Sub, sub, -=);
binary!(Mul, mul, *=);
binary!(Div, div, /=);

/// A constant and a lane vector: the constant in every lane, then the lane-wise operation (the
/// same bits as the scalar expression, so that a model's equations read as the scalar ones).
macro_rules! mixed {
    ($trait:ident, $f:ident) => {
        impl $trait<f64> for V {
            type Output = V;
            #[inline(always)]
            fn $f(self, rhs: f64) -> V {
                self.$f(V::splat(rhs))
            }
        }
        impl $trait<V> for f64 {
            type Output = V;
            #[inline(always)]
            fn $f(self, rhs: V) -> V {
                V::splat(self).$f(rhs)
            }
        }
    };
}

mixed!(Add, add);
mixed!(Sub, sub);
mixed!(Mul, mul);
mixed!(Div, div);

impl Neg for V {
    type Output = V;
    #[inline(always)]
    fn neg(self) -> V {
        self.map(|x| -x)
    }
}

macro_rules! compare {
    ($(#[$doc:meta] $f:ident $op:tt),*) => {
        $(
            #[$doc]
            #[inline(always)]
            pub fn $f(self, rhs: V) -> Mask {
                let mut out = [0u64; W];
                for ((o, a), b) in out.iter_mut().zip(self.0).zip(rhs.0) {
                    *o = 0u64.wrapping_sub(u64::from(a $op b));
                }
                Mask(out)
            }
        )*
    };
}

impl V {
    /// Every lane `x`.
    #[inline(always)]
    pub fn splat(x: f64) -> V {
        V([x; W])
    }

    /// `f` of every lane.
    #[inline(always)]
    pub fn map(self, f: impl Fn(f64) -> f64) -> V {
        let mut out = self.0;
        for o in out.iter_mut() {
            *o = f(*o);
        }
        V(out)
    }

    /// |x| of every lane.
    #[inline(always)]
    pub fn abs(self) -> V {
        self.map(f64::abs)
    }

    /// √x of every lane (correctly rounded, as [`f64::sqrt`]).
    #[inline(always)]
    pub fn sqrt(self) -> V {
        self.map(f64::sqrt)
    }

    /// The lane-wise [`f64::min`] (a NaN operand gives the other).
    #[inline(always)]
    pub fn min(self, rhs: V) -> V {
        let mut out = self.0;
        for (o, r) in out.iter_mut().zip(rhs.0) {
            *o = o.min(r);
        }
        V(out)
    }

    /// The lane-wise [`f64::max`] (a NaN operand gives the other).
    #[inline(always)]
    pub fn max(self, rhs: V) -> V {
        let mut out = self.0;
        for (o, r) in out.iter_mut().zip(rhs.0) {
            *o = o.max(r);
        }
        V(out)
    }

    /// x clamped to [lo, hi] as [`f64::clamp`] does (below lo gives lo, then above hi gives hi;
    /// NaN stays NaN), without its panic when lo > hi.
    #[inline(always)]
    pub fn clamp(self, lo: V, hi: V) -> V {
        let x = select(self.lt(lo), lo, self);
        select(x.gt(hi), hi, x)
    }

    /// (sin x, cos x) of every lane ([`crate::lanes::sin_cos`]).
    #[inline(always)]
    pub fn sin_cos(self) -> (V, V) {
        let (s, c) = crate::lanes::sin_cos(self.0);
        (V(s), V(c))
    }

    /// atan x of every lane ([`crate::lanes::atan`]).
    #[inline(always)]
    pub fn atan(self) -> V {
        V(crate::lanes::atan(self.0))
    }

    /// tan x = sin x / cos x of every lane.
    #[inline(always)]
    pub fn tan(self) -> V {
        let (s, c) = self.sin_cos();
        s / c
    }

    compare!(
        /// x < y lane by lane.
        lt <,
        /// x ≤ y lane by lane.
        le <=,
        /// x > y lane by lane.
        gt >,
        /// x ≥ y lane by lane.
        ge >=,
        /// x = y lane by lane (−0 = +0; NaN equals nothing).
        equal ==
    );
}

/// `a` in the lanes of `m`, `b` in the others.
#[inline(always)]
pub fn select(m: Mask, a: V, b: V) -> V {
    let mut out = [0.0; W];
    for (((o, m), a), b) in out.iter_mut().zip(m.0).zip(a.0).zip(b.0) {
        *o = f64::from_bits((a.to_bits() & m) | (b.to_bits() & !m));
    }
    V(out)
}

impl Mask {
    /// No lane.
    #[inline(always)]
    pub fn none() -> Mask {
        Mask([0; W])
    }

    /// Every lane.
    #[inline(always)]
    pub fn all() -> Mask {
        Mask([u64::MAX; W])
    }

    /// Whether any lane is set (one reduction over the group, no short circuit).
    #[inline(always)]
    pub fn any(self) -> bool {
        self.0.iter().fold(0, |a, &m| a | m) != 0
    }

    /// Whether lane `k` is set (false beyond the last lane).
    #[inline(always)]
    pub fn lane(self, k: usize) -> bool {
        self.0.get(k).is_some_and(|&m| m != 0)
    }

    /// Sets or clears lane `k` (nothing beyond the last lane).
    #[inline(always)]
    pub fn set(&mut self, k: usize, on: bool) {
        if let Some(m) = self.0.get_mut(k) {
            *m = 0u64.wrapping_sub(u64::from(on));
        }
    }
}

impl BitAnd for Mask {
    type Output = Mask;
    #[inline(always)]
    fn bitand(self, rhs: Mask) -> Mask {
        let mut out = self.0;
        for (o, r) in out.iter_mut().zip(rhs.0) {
            *o &= r;
        }
        Mask(out)
    }
}

impl BitOr for Mask {
    type Output = Mask;
    #[inline(always)]
    fn bitor(self, rhs: Mask) -> Mask {
        let mut out = self.0;
        for (o, r) in out.iter_mut().zip(rhs.0) {
            *o |= r;
        }
        Mask(out)
    }
}

impl Not for Mask {
    type Output = Mask;
    #[inline(always)]
    fn not(self) -> Mask {
        Mask(self.0.map(|m| !m))
    }
}

/// The lanes whose every component is finite.
#[inline(always)]
pub fn finite<const N: usize>(x: &[V; N]) -> Mask {
    // Lanes outer, components inner, as in the engine's `components`, so that the lane loop vectorises.
    let mut out = Mask::none();
    for (lane, o) in out.0.iter_mut().enumerate() {
        let all = x.iter().fold(true, |all, c| all & (c.0[lane].abs() < f64::INFINITY));
        *o = 0u64.wrapping_sub(u64::from(all));
    }
    out
}

/// `K` lane vectors as one array of `N` = K·W values, vector by vector: the layout in which one
/// call of a [`crate::lanes`] kernel evaluates several vectors (the tires of several wheels, the
/// sines of several angles).
#[inline(always)]
pub(super) fn flat<const K: usize, const N: usize>(v: [V; K]) -> [f64; N] {
    std::array::from_fn(|i| v[i / W].0[i % W])
}

/// Vector `j` of an array laid out by [`flat`].
#[inline(always)]
pub(super) fn part<const N: usize>(y: &[f64; N], j: usize) -> V {
    V(std::array::from_fn(|k| y[j * W + k]))
}
