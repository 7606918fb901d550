//! Batch throughput per core: 4096 `st` vehicles (BMW 320i, the initial state and inputs of
//! `bench/commonroad_st_rk4.py`) stepped by `vdyn::batch::Batch` with RK4 at 1 ms on one
//! thread, on the engine `VDYN_SIMD` names (the best level of this CPU by default, `off` for
//! the scalar engine).
//!
//! Run: `cargo run --release -p vdyn --example batch_rate [SECONDS]` (default 2 s of simulated
//! time per vehicle). Prints one line of JSON: the engine, the vehicle-steps per second of wall
//! time on the one thread (the best of three passes), and vehicle 0's final state, which
//! `bench/compare-peer.sh` reads beside the CommonRoad package's figure.

use std::time::Instant;
use vdyn::Vehicle;
use vdyn::batch::{Batch, Stepping};
use vdyn::integrate::FixedStep;
use vdyn::lane_engine::Engine;
use vdyn::models::VehicleModel;
use vdyn::models::st::SingleTrack;

const N: usize = 4096;
const STEP: f64 = 0.001;
/// Steps per call: ten 1 ms steps, so that the per-call costs are a small part.
const SUBSTEPS: usize = 10;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let seconds: f64 = match std::env::args().nth(1) {
        Some(text) => text.parse().map_err(|e| format!("SECONDS `{text}`: {e}"))?,
        None => 2.0,
    };
    if !(seconds.is_finite() && seconds >= 0.01) {
        return Err(format!("SECONDS `{seconds}`: expected at least 0.01").into());
    }
    let engine = Engine::from_env()?;
    let model = SingleTrack::new(&Vehicle::preset("bmw-320i")?)?;
    let x0 = model.init(&[0.0, 0.0, 0.0, 15.0, 0.0, 0.0, 0.0]).ok_or("st cannot start there")?;
    let states: Vec<f64> = (0..N).flat_map(|_| x0).collect();
    let u: Vec<f64> = (0..N).flat_map(|_| [0.05, 0.5]).collect();
    let calls = (seconds / (STEP * SUBSTEPS as f64)).round().max(1.0) as usize;
    let how = Stepping { method: FixedStep::Rk4, substeps: SUBSTEPS, threads: 1 };
    let mut batch = Batch::new(model, N)?;
    batch.set_engine(engine);
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        batch.reset(&states, None)?;
        let start = Instant::now();
        for _ in 0..calls {
            batch.step(&u, STEP * SUBSTEPS as f64, &how)?;
        }
        best = best.min(start.elapsed().as_secs_f64());
    }
    let mut out = vec![0.0; N * 7];
    batch.write_states(&mut out)?;
    let steps = (N * calls * SUBSTEPS) as f64;
    let first: Vec<String> = out.iter().take(7).map(|v| format!("{v:e}")).collect();
    println!(
        "{{\"engine\": \"{}\", \"vehicles\": {N}, \"steps_per_second\": {:.0}, \"final_state\": [{}]}}",
        engine.name(),
        steps / best,
        first.join(", ")
    );
    Ok(())
}
