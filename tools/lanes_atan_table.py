#!/usr/bin/env python3
"""Prints the base-angle table of vdyn's lane-wise arctangent (crates/vdyn/src/lanes.rs).

Entry k | swap << 5 | negx << 6 holds, as a pair of doubles hi + lo (hi the nearest double, lo the
nearest double to the rest), the angle that the kernel adds its reduced arctangent to:

    swap = 0, negx = 0:  atan(c)          swap = 1, negx = 0:  pi/2 - atan(c)
    swap = 0, negx = 1:  pi - atan(c)     swap = 1, negx = 1:  pi/2 + atan(c)

with c = k/16 for k = 2..16 and c = 0 for k = 0 and 1; the other entries are zero. Computed in
60-digit arithmetic (mpmath).
"""
import mpmath

mpmath.mp.dps = 60


def split(v):
    hi = float(v)
    lo = float(v - mpmath.mpf(hi))
    return hi, lo


his, los = [0.0] * 128, [0.0] * 128
for k in range(17):
    c = mpmath.mpf(0) if k < 2 else mpmath.mpf(k) / 16
    a = mpmath.atan(c)
    for swap in (0, 1):
        for negx in (0, 1):
            v = [[a, mpmath.pi / 2 - a], [mpmath.pi - a, mpmath.pi / 2 + a]][negx][swap]
            his[k | swap << 5 | negx << 6], los[k | swap << 5 | negx << 6] = split(v)

for name, vals in (("BASE_HI", his), ("BASE_LO", los)):
    print(f"const {name}: [f64; 128] = [")
    print(", ".join(repr(v) for v in vals) + ",")
    print("];")
