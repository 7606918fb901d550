//! `vdyn sweep`: parameter grids and Monte Carlo runs on all cores, sharding, and merging shards.

use crate::args::Edge;
use crate::commands::simulate::{RunFlags, prepare_run};
use crate::output::print;
use anyhow::{Context, Result, anyhow, bail};
use clap::{Args, Subcommand};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use vdyn::sim::Recorded;
use vdyn::sweep::{
    DEFAULT_RUNS, DEFAULT_SEED, Sampling, Shard, Sweep, SweepError, SweepFile, SweepObserver, SweepOptions,
    VarySpec,
};

/// The long `--help` text.
pub const LONG_ABOUT: &str =
    "Run many variations of one simulation, in parallel, and write one summary row per run.

  vdyn sweep --model st --vehicle bmw-320i --init 0,0,0,20,0,0,0 --input 0.02,0 --duration 3 \\
             --vary init.v=10m/s..30m/s --vary vehicle.mass=1000kg..1400kg --runs 5 -o summary.csv

The run is given as for `vdyn simulate` (flag form, or `--scenario FILE.toml`), or by a sweep file
(`vdyn sweep SWEEP.toml`, see examples/sweeps/). Each --vary NAME=LO..HI varies one quantity:
  init.<state>       a component of the initial state, by the model's state name (see `vdyn models show`)
  input.<input>      a constant input, by the model's input name (flag form or raw scenario inputs)
  vehicle.<key>      a vehicle parameter by its key path in the vehicle file (vehicle.mass,
                     vehicle.multibody.sprung_mass, vehicle.tire.p_dy1)
LO and HI take units (10m/s, 1.2t); bare numbers are SI.

Sampling: `grid` (default) takes --runs evenly spaced values per variation, LO and HI included, and
forms the full grid (runs^k rows, the first variation varying slowest). `uniform` and `normal` draw
--runs Monte Carlo samples with --seed: uniform in [LO, HI], or normal with mean (LO+HI)/2 and
standard deviation (HI−LO)/4. A run's values depend only on the seed and its index, so the output is
byte-identical whatever --threads is, and shards merge into exactly the unsharded output.

Engine: `st`, `ks`, `kst`, `std` and `mb` runs with RK4 or Euler, constant inputs (--input) or
open-loop maneuvers, and no stop events go eight at a time in the CPU's vector registers, within
1e-12 of running them one at a time (`std` and `mb` with CommonRoad's tire: the same bits); the
environment variable VDYN_SIMD=avx512|avx2|baseline forces a level and VDYN_SIMD=off runs every
member one at a time (the reference). --keep-runs runs them one at a time too.

Sharding: --shard K/N runs the runs whose index i has i mod N = K−1 (1 ≤ K ≤ N); run the N shards
anywhere (a Slurm job array, a Kubernetes indexed Job, GNU parallel) and join them with
`vdyn sweep merge shard-*.csv -o summary.csv`.

Summary CSV: run (the index), the varied values (SI), status (`ok` or the error), then the final
state (final.<state>, SI: the units of `vdyn models show MODEL`, angles and rates in rad, rad/s),
then end_time_s, stop_reason, peak_lat_accel_mps2, peak_yaw_rate_radps,
final_speed_mps, distance_m, cones_hit, max_path_error_m, rms_path_error_m, steps. A run that fails
(a diverging state, an impossible parameter) keeps its row with the error as its status. A run
that finished with warnings (a wheel lift, a jack-knife, a lateral acceleration no tyre gives)
keeps `ok`; stderr names those runs and their warnings, and --json lists them in each row's
`warnings`.

Exit status: 0 when every run finished; 3 when the sweep finished but some runs failed (their rows
are written, with the error as the status, and stderr counts them); 1 for an error that stopped the
sweep. --json prints the counts and every row as JSON on stdout (the CSV then goes only to a file
given with -o).

Ctrl-C stops cleanly: runs not started are skipped, the rows finished so far are written, and the
exit code is non-zero. A progress bar (redrawn at most ten times a second) shows on a terminal and
stays off in a pipe.";

/// The sweep finished, and some of its runs failed (exit status 3, see `main`).
#[derive(Debug)]
pub struct SomeRunsFailed {
    /// How many runs failed.
    pub failed: usize,
    /// How many runs were written.
    pub written: usize,
    /// Where the rows went.
    pub output: String,
}

impl std::fmt::Display for SomeRunsFailed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} of {} runs failed; their rows in {} have `error: ...` as their status",
            self.failed, self.written, self.output
        )
    }
}

impl std::error::Error for SomeRunsFailed {}

/// Arguments of `vdyn sweep`.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    action: Option<SweepAction>,
    /// Sweep file (TOML) with the scenario, the variations and the sampling.
    sweep_file: Option<PathBuf>,
    /// Scenario file to vary (instead of the flag form).
    #[arg(long, value_name = "FILE.toml")]
    scenario: Option<PathBuf>,
    /// The run to vary (flag form, as `vdyn simulate`).
    #[command(flatten)]
    run: RunFlags,
    /// A variation NAME=LO..HI (repeatable): init.<state>, input.<input> or vehicle.<key>.
    #[arg(long = "vary", value_name = "NAME=LO..HI", allow_hyphen_values = true)]
    vary: Vec<String>,
    /// Grid: values per variation; Monte Carlo: runs in all [default: 5, or the sweep file's].
    #[arg(long)]
    runs: Option<usize>,
    /// How runs are placed [default: grid, or the sweep file's].
    #[arg(long, value_parser = sampling_parser())]
    sample: Option<Sampling>,
    /// Seed of the Monte Carlo draws [default: 1, or the sweep file's].
    #[arg(long)]
    seed: Option<u64>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Run only shard K of N (`K/N`, 1-based).
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// Summary CSV (`-` for stdout, the default; with --json, only a file given here).
    #[arg(short = 'o', long = "output", value_name = "FILE", allow_hyphen_values = true)]
    output: Option<PathBuf>,
    /// Also write each run's CSV into DIR (run-000042.csv).
    #[arg(long, value_name = "DIR")]
    keep_runs: Option<PathBuf>,
    /// Print the counts and every row as JSON on stdout (the CSV goes only to a file given with -o).
    #[arg(long)]
    json: bool,
    /// The gravity constant.
    #[command(flatten)]
    pub gravity: crate::args::GravityArg,
}

#[derive(Debug, Subcommand)]
enum SweepAction {
    /// Join shard outputs (summary CSVs with the same columns) into one, in run order.
    Merge {
        /// The shard CSVs.
        #[arg(required = true)]
        inputs: Vec<PathBuf>,
        /// The merged CSV (`-` for stdout).
        #[arg(short = 'o', long = "output", default_value = "-", allow_hyphen_values = true)]
        output: PathBuf,
        /// Fail unless exactly this many runs are present (0..N−1 each once).
        #[arg(long)]
        expect: Option<usize>,
    },
}

/// `--sample`: the library's [`Sampling`], with its names and descriptions as clap's possible
/// values.
fn sampling_parser() -> impl clap::builder::TypedValueParser<Value = Sampling> {
    use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
    PossibleValuesParser::new(Sampling::ALL.map(|s| PossibleValue::new(s.name()).help(s.description())))
        .map(|name| name.parse::<Sampling>().unwrap_or_default())
}

/// The sweep's side of the command line: stops on Ctrl-C, writes each run with --keep-runs,
/// and advances the progress bar.
struct Observer<'a> {
    stop: &'a AtomicBool,
    keep: Option<&'a Path>,
    progress: &'a indicatif::ProgressBar,
    /// Runs done so far.
    done: AtomicU64,
    /// The time origin of the throttle's clock.
    started: Instant,
    throttle: Throttle,
}

/// At most one redraw per `interval`: thousands of short runs would otherwise redraw the bar
/// thousands of times a second. The clock is passed in, so that the rule is tested without waiting.
#[derive(Debug)]
struct Throttle {
    interval: Duration,
    /// The time of the last redraw since the clock's origin; `None` before the first.
    last: Mutex<Option<Duration>>,
}

impl Throttle {
    /// Ten redraws a second at most.
    const PROGRESS: Duration = Duration::from_millis(100);

    fn new(interval: Duration) -> Throttle {
        Throttle { interval, last: Mutex::new(None) }
    }

    /// True when a redraw is due at `now` (the first call, or `interval` after the last redraw),
    /// which then counts as the last redraw.
    fn due(&self, now: Duration) -> bool {
        let Ok(mut last) = self.last.lock() else { return false };
        match *last {
            Some(t) if now.saturating_sub(t) < self.interval => false,
            _ => {
                *last = Some(now);
                true
            }
        }
    }
}

impl SweepObserver for Observer<'_> {
    fn stop_requested(&self) -> bool {
        self.stop.load(Ordering::SeqCst)
    }

    /// Only --keep-runs writes the rows.
    fn needs_rows(&self) -> bool {
        self.keep.is_some()
    }

    fn finished(&self, index: usize, run: &Recorded) -> Result<(), String> {
        match self.keep {
            Some(dir) => {
                let path = dir.join(format!("run-{index:06}.csv"));
                crate::outfile::write_path("--keep-runs", &path, run.to_csv()).map_err(|e| format!("{e:#}"))
            }
            None => Ok(()),
        }
    }

    fn done(&self, _index: usize) {
        let n = self.done.fetch_add(1, Ordering::SeqCst) + 1;
        if self.throttle.due(self.started.elapsed()) {
            self.progress.set_position(n);
        }
    }
}

/// The library's error with the option it came from.
fn with_flag(e: SweepError) -> anyhow::Error {
    match e {
        SweepError::Variation { name, message } => anyhow!("--vary {name}: {message}"),
        SweepError::BadRuns { runs, why } => anyhow!("--runs {runs}: {why}"),
        SweepError::BadShard { text } => {
            anyhow!("--shard `{text}`: expected K/N with 1 <= K <= N, e.g. `3/8`")
        }
        e @ (SweepError::BadVary { .. }
        | SweepError::BadTarget { .. }
        | SweepError::Duplicate { .. }
        | SweepError::BadBounds { .. }) => anyhow!("--vary {e}"),
        e => anyhow!("{e}"),
    }
}

/// Runs `vdyn sweep`.
pub fn run(a: &SweepArgs, edge: &Edge) -> Result<()> {
    if let Some(SweepAction::Merge { inputs, output, expect }) = &a.action {
        return merge(inputs, output, *expect);
    }
    let mut from_file = None;
    let (scenario, vary, runs, sampling, seed) = match &a.sweep_file {
        Some(path) => {
            let file = SweepFile::load(path).map_err(with_flag)?;
            from_file = Some((path.clone(), file.clone()));
            (
                Some(file.scenario),
                file.vary,
                a.runs.or(file.runs).unwrap_or(DEFAULT_RUNS),
                a.sample.or(file.sample).unwrap_or_default(),
                a.seed.or(file.seed).unwrap_or(DEFAULT_SEED),
            )
        }
        None => (
            a.scenario.clone(),
            a.vary
                .iter()
                .map(|text| VarySpec::parse(text))
                .collect::<Result<Vec<_>, _>>()
                .map_err(with_flag)?,
            a.runs.unwrap_or(DEFAULT_RUNS),
            a.sample.unwrap_or_default(),
            a.seed.unwrap_or(DEFAULT_SEED),
        ),
    };
    if vary.is_empty() {
        bail!("nothing to vary: give --vary NAME=LO..HI (or a [[vary]] table in the sweep file)");
    }
    let (vehicle, prepared) = prepare_run(scenario.as_deref(), &a.run, edge)?;
    let sweep = Sweep::new(vehicle, prepared, &vary, sampling, runs, seed, &edge.ctx).map_err(|e| {
        // A variation of a sweep file is named by its place in the file, not as a --vary flag.
        let name = match &e {
            SweepError::Variation { name, .. }
            | SweepError::BadTarget { name }
            | SweepError::Duplicate { name } => Some(name.clone()),
            _ => None,
        };
        match (&from_file, name) {
            (Some((path, file)), Some(name)) => {
                let at = file.vary_position(&name).map_or(String::new(), |(l, c)| format!(":{l}:{c}"));
                let message = match e {
                    SweepError::Variation { message, .. } => message,
                    other => {
                        let text = other.to_string();
                        text.strip_prefix(&format!("`{name}`: ")).map_or(text.clone(), str::to_string)
                    }
                };
                anyhow!("{}{at}: [[vary]] name = `{name}`: {message}", path.display())
            }
            _ => with_flag(e),
        }
    })?;
    let shard = a.shard.as_deref().map(Shard::parse).transpose().map_err(with_flag)?.unwrap_or(Shard::ALL);
    // With --json the JSON is stdout's; the CSV goes only to a file named with -o.
    if a.json && a.output.as_deref().is_some_and(|o| o.as_os_str() == "-") {
        bail!("--json: -o - also writes to standard output; give -o a file, or leave out -o");
    }
    let output = a.output.clone().unwrap_or_else(|| PathBuf::from("-"));
    // A missing output directory fails now, not after the whole sweep has run.
    crate::outfile::check_path("--output", &output)?;
    if let Some(dir) = &a.keep_runs {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("--keep-runs: cannot create `{}`", dir.display()))?;
    }
    // `VDYN_SIMD` picks the lane engine's level (or `off`), as for batches; a bad value fails now.
    let engine = vdyn::lane_engine::Engine::from_env()?;
    let threads = match a.threads {
        Some(0) => bail!("--threads: 0 must be at least 1"),
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| anyhow!("--threads {threads}: {e}"))?;

    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = Arc::clone(&stop);
        // A second handler cannot be installed in one process (tests call `run` once per process).
        let _ = ctrlc::set_handler(move || stop.store(true, Ordering::SeqCst));
    }
    let planned = sweep.plan().shard_indices(shard).count();
    let progress = progress_bar(planned as u64);
    let observer = Observer {
        stop: &stop,
        keep: a.keep_runs.as_deref(),
        progress: &progress,
        done: AtomicU64::new(0),
        started: Instant::now(),
        throttle: Throttle::new(Throttle::PROGRESS),
    };
    let result = pool.install(|| vdyn::sweep::run(&sweep, &SweepOptions { shard, engine }, &observer));
    progress.finish_and_clear();

    let to_stdout = output.as_os_str() == "-";
    if !(a.json && to_stdout) {
        crate::outfile::write_path("--output", &output, result.to_csv())?;
    }
    let written = result.members.len();
    let failed = result.members.iter().filter(|m| m.outcome.is_err()).count();
    if a.json {
        let rows: Vec<serde_json::Value> = result
            .members
            .iter()
            .map(|m| {
                let (status, final_state) = match &m.outcome {
                    Ok(run) => {
                        (run.note.clone().unwrap_or_else(|| "ok".to_string()), run.final_state.clone())
                    }
                    Err(e) => (format!("error: {e}"), None),
                };
                let warnings = m.warnings();
                serde_json::json!({
                    "run": m.index,
                    "values": m.values,
                    "status": status,
                    "final_state": final_state,
                    "warnings": warnings,
                })
            })
            .collect();
        crate::output::print_json(&serde_json::json!({
            "columns": result.columns,
            "planned": result.planned,
            "total": result.total,
            "written": written,
            "failed": failed,
            "interrupted": result.interrupted(),
            "rows": rows,
        }))?;
    }
    if result.interrupted() {
        bail!(
            "interrupted: {written} of {} runs finished and written to `{}`",
            result.planned,
            output.display()
        );
    }
    if !to_stdout {
        eprintln!(
            "vdyn sweep: {} (shard {}/{} of {}) on {} written to {}",
            vdyn::suggest::count(written, "run"),
            shard.index,
            shard.count,
            result.total,
            vdyn::suggest::count(threads, "thread"),
            output.display()
        );
    }
    // Physically doubtful results (a wheel lift, a jack-knife, an impossible lateral
    // acceleration, an unstable step) are not in the summary's columns: say which runs have them.
    let warned: Vec<(usize, Vec<String>)> =
        result.members.iter().map(|m| (m.index, m.warnings())).filter(|(_, w)| !w.is_empty()).collect();
    if !warned.is_empty() {
        eprintln!(
            "vdyn sweep: {} of {written} finished with warnings (`vdyn simulate` one to see its rows):",
            vdyn::suggest::count(warned.len(), "run")
        );
        const SHOWN: usize = 5;
        for (index, warnings) in warned.iter().take(SHOWN) {
            eprintln!("  run {index}: {}", warnings.join("; "));
        }
        if warned.len() > SHOWN {
            eprintln!("  and {} more", warned.len() - SHOWN);
        }
    }
    if failed > 0 {
        let output = if to_stdout { "the output".to_string() } else { format!("`{}`", output.display()) };
        return Err(SomeRunsFailed { failed, written, output }.into());
    }
    Ok(())
}

fn progress_bar(len: u64) -> indicatif::ProgressBar {
    if !std::io::stderr().is_terminal() || len < 2 {
        return indicatif::ProgressBar::hidden();
    }
    // The observer's throttle sets the position at most ten times a second; the draw target
    // holds to the same rate.
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(len),
        indicatif::ProgressDrawTarget::stderr_with_hz(10),
    );
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {elapsed} elapsed, ETA {eta}")
    {
        bar.set_style(style);
    }
    bar
}

/// Joins shard outputs: same header, rows sorted by run index, no index twice.
fn merge(inputs: &[PathBuf], output: &Path, expect: Option<usize>) -> Result<()> {
    let mut header: Option<String> = None;
    let mut rows: Vec<(usize, String)> = Vec::new();
    for path in inputs {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read shard `{}`", path.display()))?;
        let mut lines = text.lines();
        let h = lines.next().ok_or_else(|| anyhow!("`{}` is empty", path.display()))?;
        if !h.starts_with("run,") {
            bail!("`{}` is not a vdyn sweep summary (its header does not start with `run,`)", path.display());
        }
        match &header {
            None => header = Some(h.to_string()),
            Some(first) if first != h => {
                bail!(
                    "`{}` has other columns than the first shard; shards of one sweep share a header",
                    path.display()
                )
            }
            Some(_) => {}
        }
        for (n, line) in lines.enumerate().filter(|(_, l)| !l.is_empty()) {
            let index: usize = line.split(',').next().and_then(|f| f.parse().ok()).ok_or_else(|| {
                anyhow!("`{}` line {}: the first field is not a run index", path.display(), n + 2)
            })?;
            rows.push((index, line.to_string()));
        }
    }
    rows.sort_by_key(|(i, _)| *i);
    if let Some(w) = rows.windows(2).find(|w| w[0].0 == w[1].0) {
        bail!("run {} appears in more than one shard: were the same shards given twice?", w[0].0);
    }
    if let Some(n) = expect {
        let complete = rows.len() == n && rows.iter().enumerate().all(|(k, (i, _))| k == *i);
        if !complete {
            bail!(
                "--expect {n}: the shards hold {} runs, not runs 0..{} each once",
                rows.len(),
                n.saturating_sub(1)
            );
        }
    }
    // Without --expect the total is unknown, but a gap below the largest index is a missing shard.
    let missing = rows.last().map_or(0, |(last, _)| last + 1) - rows.len();
    if expect.is_none() && missing > 0 {
        let first_gap = rows.iter().enumerate().find(|(k, (i, _))| k != i).map_or(0, |(k, _)| k);
        eprintln!(
            "warning: {} below the largest index {} missing (the first is run {first_gap}): \
             is a shard missing? (--expect N makes this an error)",
            vdyn::suggest::count(missing, "run"),
            if missing == 1 { "is" } else { "are" }
        );
    }
    let runs = rows.len();
    let mut text = header.unwrap_or_default() + "\n";
    for (_, line) in rows {
        text.push_str(&line);
        text.push('\n');
    }
    if output.as_os_str() == "-" {
        return print(&text);
    }
    crate::outfile::write_path("--output", output, &text)?;
    eprintln!(
        "vdyn sweep merge: {} from {} written to {}",
        vdyn::suggest::count(runs, "run"),
        vdyn::suggest::count(inputs.len(), "file"),
        output.display()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_progress_bar_is_redrawn_at_most_ten_times_a_second() {
        let throttle = Throttle::new(Throttle::PROGRESS);
        // 10 000 runs finishing 1 ms apart over 10 s: a redraw at 0, then one per 100 ms.
        let draws: Vec<u64> = (0..10_000u64).filter(|&i| throttle.due(Duration::from_millis(i))).collect();
        assert_eq!(draws.len(), 100, "{draws:?}");
        assert!(draws.iter().enumerate().all(|(k, &i)| i == 100 * k as u64), "{draws:?}");
        // Runs slower than the interval each redraw.
        let slow = Throttle::new(Throttle::PROGRESS);
        assert!((0..20u64).all(|i| slow.due(Duration::from_millis(250 * i))));
        // A clock that stands still (or runs back) never redraws twice.
        let still = Throttle::new(Throttle::PROGRESS);
        assert!(still.due(Duration::from_secs(5)));
        assert!(!still.due(Duration::from_secs(5)));
        assert!(!still.due(Duration::from_secs(4)));
        assert!(still.due(Duration::from_millis(5100)));
    }
}
