//! Throughput of the lane-wise elementary functions (`vdyn::lanes`) over a 4096-element slice
//! against a loop of the platform's `libm` calls, side by side in one run.
//!
//! Run: `cargo run --release -p vdyn --example lanes_throughput`. Each figure is the fastest of
//! many repetitions (the two loops interleaved, so that a shared machine's load hits both alike);
//! `docs/performance.md` records the ratios.

use std::hint::black_box;
use std::time::{Duration, Instant};
use vdyn::lanes;

const N: usize = 4096;
const ROUNDS: usize = 400;

/// The fastest of `ROUNDS` timings of `f`, per element.
fn best(times: &mut Duration, f: &mut impl FnMut()) {
    let start = Instant::now();
    f();
    *times = (*times).min(start.elapsed());
}

fn compare(name: &str, mut platform: impl FnMut(), mut lanes: impl FnMut()) {
    let (mut t_platform, mut t_lanes) = (Duration::MAX, Duration::MAX);
    for _ in 0..ROUNDS {
        best(&mut t_platform, &mut platform);
        best(&mut t_lanes, &mut lanes);
    }
    let per = |t: Duration| t.as_secs_f64() * 1e9 / N as f64;
    println!(
        "{name:8} libm {:6.2} ns/element   lanes {:6.2} ns/element   ratio {:5.2}x",
        per(t_platform),
        per(t_lanes),
        per(t_platform) / per(t_lanes)
    );
}

fn main() -> Result<(), lanes::LengthMismatch> {
    // A seeded sample: angles in [−10, 10] rad, slopes and slip ratios in [−5, 5], points in
    // every quadrant.
    let mut s = 0x9E37_79B9_7F4A_7C15_u64;
    let mut unit = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let angle: Vec<f64> = (0..N).map(|_| 20.0 * unit()).collect();
    let slope: Vec<f64> = (0..N).map(|_| 10.0 * unit()).collect();
    let y: Vec<f64> = (0..N).map(|_| 10.0 * unit()).collect();
    let (mut a, mut b) = (vec![0.0; N], vec![0.0; N]);
    // Errors are checked once here, so that the timed closures cannot fail.
    lanes::sin_cos_slice(&angle, &mut a, &mut b)?;
    lanes::atan2_slice(&y, &slope, &mut a)?;
    let (mut sin, mut cos, mut out) = (vec![0.0; N], vec![0.0; N], vec![0.0; N]);

    compare(
        "sin_cos",
        || {
            for ((s, c), &x) in sin.iter_mut().zip(cos.iter_mut()).zip(black_box(&angle)) {
                (*s, *c) = x.sin_cos();
            }
            black_box((&sin, &cos));
        },
        || {
            let _ = lanes::sin_cos_slice(black_box(&angle), &mut a, &mut b);
            black_box((&a, &b));
        },
    );
    compare(
        "atan",
        || {
            for (o, &x) in out.iter_mut().zip(black_box(&slope)) {
                *o = x.atan();
            }
            black_box(&out);
        },
        || {
            let _ = lanes::atan_slice(black_box(&slope), &mut a);
            black_box(&a);
        },
    );
    let mut out2 = vec![0.0; N];
    compare(
        "atan2",
        || {
            for ((o, &y), &x) in out2.iter_mut().zip(black_box(&y)).zip(&slope) {
                *o = y.atan2(x);
            }
            black_box(&out2);
        },
        || {
            let _ = lanes::atan2_slice(black_box(&y), &slope, &mut b);
            black_box(&b);
        },
    );
    Ok(())
}
