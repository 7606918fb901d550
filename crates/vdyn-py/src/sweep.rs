//! `vdyn.sweep`: a sweep plan (a sweep file, its TOML text or a dict of its keys) run by the
//! library's [`vdyn::sweep::run`] on a thread pool of its own, with the GIL released, and the
//! summary as a table of numpy arrays (`vdyn.SweepResult`).

use crate::errors;
use crate::sim::{PyScenario, from_job};
use crate::vehicle;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyList, PyString};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;
use vdyn::sweep::{
    DEFAULT_RUNS, DEFAULT_SEED, METRICS, Sweep, SweepError, SweepFile, SweepObserver, SweepOptions,
    SweepResult, VarySpec,
};

/// How often the calling thread looks for a pending Python signal (Ctrl-C) while a sweep runs.
const SIGNAL_POLL: Duration = Duration::from_millis(20);

/// The origin of a plan given as text or a dict, in error messages.
const PLAN: &str = "sweep plan";

/// Stops the sweep once the calling thread has seen a signal: the members not started yet are
/// skipped, those running finish.
struct Observer {
    stop: AtomicBool,
}

impl SweepObserver for Observer {
    fn stop_requested(&self) -> bool {
        self.stop.load(Ordering::SeqCst)
    }

    /// The result is the summary alone.
    fn needs_rows(&self) -> bool {
        false
    }
}

fn plan_error(e: SweepError) -> PyErr {
    match e {
        SweepError::Base(j) => from_job(j),
        SweepError::Variation { name, message } => {
            errors::new(errors::Kind::Scenario, format!("vary `{name}`: {message}"))
        }
        SweepError::BadRuns { runs, why } => {
            errors::new(errors::Kind::Scenario, format!("runs = {runs}: {why}"))
        }
        e @ (SweepError::BadVary { .. }
        | SweepError::BadTarget { .. }
        | SweepError::Duplicate { .. }
        | SweepError::BadBounds { .. }) => errors::new(errors::Kind::Scenario, format!("vary {e}")),
        e => errors::new(errors::Kind::Scenario, e.to_string()),
    }
}

/// The plan's file and, when the plan names its scenario as a `vdyn.Scenario` or a dict of
/// scenario keys rather than a path, that scenario.
fn read_plan(py: Python<'_>, plan: &Bound<'_, PyAny>) -> PyResult<(SweepFile, Option<PyScenario>)> {
    if let Ok(d) = plan.cast::<PyDict>() {
        let d = d.copy()?;
        let mut scenario = None;
        if let Some(s) = d.get_item("scenario")?
            && !s.is_instance_of::<PyString>()
            && (s.is_instance_of::<PyScenario>() || s.is_instance_of::<PyDict>())
        {
            scenario = Some(PyScenario::resolve(py, Some(&s), None, "sweep plan scenario")?);
            // The file's required key; the scenario above is used instead.
            d.set_item("scenario", "")?;
        } else if let Some(s) = d.get_item("scenario")?
            && !s.is_instance_of::<PyString>()
            && let Ok(path) = s.extract::<PathBuf>()
        {
            // A path object (`pathlib.Path`), as its text.
            d.set_item("scenario", path.display().to_string())?;
        }
        // `vary` entries may be written as for `vdyn sweep --vary`: "NAME=LO..HI".
        if let Some(vary) = d.get_item("vary")?
            && let Ok(list) = vary.cast::<PyList>()
        {
            let entries = PyList::empty(py);
            for entry in list.iter() {
                match entry.cast::<PyString>() {
                    Ok(text) => {
                        let spec = VarySpec::parse(&text.to_cow()?).map_err(plan_error)?;
                        let table = PyDict::new(py);
                        table.set_item("name", spec.name)?;
                        table.set_item("lo", spec.lo)?;
                        table.set_item("hi", spec.hi)?;
                        entries.append(table)?;
                    }
                    Err(_) => entries.append(entry)?,
                }
            }
            d.set_item("vary", entries)?;
        }
        let value = vehicle::from_python(d.as_any(), "", PLAN, errors::Kind::Scenario)?;
        let text = toml::to_string(&value)
            .map_err(|e| errors::new(errors::Kind::Scenario, format!("{PLAN}: {e}")))?;
        let file = SweepFile::from_toml(&text, PLAN, Path::new("."))
            .map_err(|e| errors::new(errors::Kind::Scenario, without_position(&e.to_string())))?;
        return Ok((file, scenario));
    }
    if let Ok(text) = plan.cast::<PyString>() {
        let text = text.to_cow()?;
        if !Path::new(text.as_ref()).is_file() && text.contains('=') {
            let file = SweepFile::from_toml(&text, "sweep text", Path::new(".")).map_err(plan_error)?;
            return Ok((file, None));
        }
    }
    let path: PathBuf = plan.extract().map_err(|_| {
        let shown = plan.repr().map_or_else(|_| "?".to_string(), |r| r.to_string());
        errors::input_error(format!(
            "plan: {shown} is not a sweep file's path, its TOML text or a dict of its keys"
        ))
    })?;
    Ok((SweepFile::load(&path).map_err(plan_error)?, None))
}

/// A message about the dict's TOML form without its `line:column` (text the caller never saw).
fn without_position(message: &str) -> String {
    let Some(rest) = message.strip_prefix(&format!("{PLAN}:")) else { return message.to_string() };
    let mut parts = rest.splitn(3, ':');
    match (parts.next(), parts.next(), parts.next()) {
        (Some(l), Some(c), Some(tail))
            if l.trim().chars().all(|ch| ch.is_ascii_digit())
                && c.trim().chars().all(|ch| ch.is_ascii_digit()) =>
        {
            format!("{PLAN}:{tail}")
        }
        _ => message.to_string(),
    }
}

/// The summary as columns: `run` (int64), numbers (float64, NaN where a failed run has none),
/// `status` and `stop_reason` (str).
fn columns<'py>(py: Python<'py>, result: &SweepResult, states: usize) -> PyResult<Bound<'py, PyDict>> {
    let members = &result.members;
    let vary = result.columns.len() - 2 - states - METRICS.len();
    let data = PyDict::new(py);
    let names = &result.columns;
    let float = |f: &dyn Fn(&vdyn::sweep::MemberResult) -> Option<f64>| {
        PyArray1::from_vec(py, members.iter().map(|m| f(m).unwrap_or(f64::NAN)).collect())
    };
    data.set_item(&names[0], PyArray1::from_vec(py, members.iter().map(|m| m.index as i64).collect()))?;
    for j in 0..vary {
        data.set_item(&names[1 + j], float(&|m| m.values.get(j).copied()))?;
    }
    let status: Vec<String> = members
        .iter()
        .map(|m| match &m.outcome {
            Ok(run) => run.note.clone().unwrap_or_else(|| "ok".to_string()),
            Err(e) => format!("error: {e}"),
        })
        .collect();
    data.set_item(&names[1 + vary], status)?;
    for j in 0..states {
        let f = |m: &vdyn::sweep::MemberResult| {
            m.outcome.as_ref().ok().and_then(|r| r.final_state.as_ref()).and_then(|x| x.get(j).copied())
        };
        data.set_item(&names[2 + vary + j], float(&f))?;
    }
    let metric = |m: &vdyn::sweep::MemberResult, k: usize| -> Option<f64> {
        let s = &m.outcome.as_ref().ok()?.summary;
        match k {
            0 => Some(s.end_time_s),
            2 => Some(s.peak_lat_accel_mps2),
            3 => Some(s.peak_yaw_rate_radps),
            4 => Some(s.final_speed_mps),
            5 => Some(s.distance_m),
            6 => Some(s.cones_hit as f64),
            7 => s.max_path_error_m,
            8 => s.rms_path_error_m,
            9 => Some(s.steps as f64),
            _ => None,
        }
    };
    for (k, name) in METRICS.iter().enumerate() {
        if *name == "stop_reason" {
            let reasons: Vec<String> = members
                .iter()
                .map(|m| {
                    m.outcome.as_ref().map_or_else(|_| String::new(), |r| r.summary.stop_reason.to_string())
                })
                .collect();
            data.set_item(*name, reasons)?;
        } else {
            data.set_item(*name, float(&|m| metric(m, k)))?;
        }
    }
    Ok(data)
}

/// Runs a sweep: many variations of one simulation, in parallel, one summary row per run, as
/// `vdyn sweep` runs it.
///
/// `plan` is a sweep file (a path; see examples/sweeps/), its TOML text, or a dict with its keys:
/// `scenario` (a scenario file's path relative to the sweep file, or here also a
/// `vdyn.Scenario` or a dict of scenario keys), `runs` (grid: values per variation; Monte Carlo:
/// runs; default 5), `sample` (`"grid"`, `"uniform"` or `"normal"`), `seed` (default 1), and
/// `vary`, a list of `{"name": "init.v", "lo": "60 km/h", "hi": "120 km/h"}` or of
/// `"init.v=60km/h..120km/h"` as for `vdyn sweep --vary` (`init.<state>`,
/// `input.<input>`, `vehicle.<key>`; bounds with units or SI numbers). In text and dicts a
/// relative scenario path is relative to the working directory. `threads`: worker threads
/// (None: all cores).
///
/// Returns a `vdyn.SweepResult`: a dict of numpy arrays by summary column (`run`, the
/// variations, `status`, `final.<state>`, `end_time_s`, `stop_reason`, `peak_lat_accel_mps2`,
/// ...; `units` gives each column's SI unit), with `to_pandas()` and `to_csv()` (`vdyn sweep`'s
/// summary CSV, byte for byte). A run that fails keeps its row with `error: ...` as its status
/// and NaN elsewhere; `failed` counts them and a `vdyn.SweepWarning` says how many. The runs that
/// finished with warnings (a wheel lift, a jack-knife, a lateral acceleration no tyre gives) are
/// in `warnings` (run index → the warnings in words), and a `vdyn.SweepWarning` says how many. The GIL is
/// released while the sweep runs; Ctrl-C (KeyboardInterrupt) stops it: runs not started are
/// skipped, and the exception propagates once the running ones finish.
#[pyfunction]
#[pyo3(signature = (plan, *, threads = None))]
pub fn sweep<'py>(
    py: Python<'py>,
    plan: &Bound<'py, PyAny>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyAny>> {
    let (file, scenario) = read_plan(py, plan)?;
    if file.vary.is_empty() {
        return Err(errors::new(
            errors::Kind::Scenario,
            "vary: nothing to vary, expected at least one {name, lo, hi} (a [[vary]] table)".to_string(),
        ));
    }
    let scenario = match scenario {
        Some(s) => s,
        None => PyScenario::resolve(py, Some(file.scenario.clone().into_pyobject(py)?.as_any()), None, PLAN)?,
    };
    let (vehicle, prepared) = scenario.prepare()?;
    let units = vdyn::UnitContext::default();
    let sweep = Sweep::new(
        vehicle,
        prepared,
        &file.vary,
        file.sample.unwrap_or_default(),
        file.runs.unwrap_or(DEFAULT_RUNS),
        file.seed.unwrap_or(DEFAULT_SEED),
        &units,
    )
    .map_err(plan_error)?;
    let threads = match threads {
        Some(0) => {
            return Err(errors::input_error(
                "threads: 0 is invalid, expected None (all cores) or ≥ 1".to_string(),
            ));
        }
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, std::num::NonZero::get),
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| errors::input_error(format!("threads = {threads}: {e}")))?;
    // `VDYN_SIMD` picks the lane engine's level (or `off`), as for `Batch`.
    let engine = vdyn::lane_engine::Engine::from_env().map_err(|e| errors::input_error(e.to_string()))?;
    let options = SweepOptions { engine, ..SweepOptions::default() };
    let observer = Observer { stop: AtomicBool::new(false) };
    let mut interrupt: Option<PyErr> = None;
    let result = py.detach(|| {
        std::thread::scope(|scope| {
            let (tx, rx) = std::sync::mpsc::channel();
            let (sweep, observer, pool, options) = (&sweep, &observer, &pool, &options);
            scope.spawn(move || {
                let result = pool.install(|| vdyn::sweep::run(sweep, options, observer));
                let _ = tx.send(result);
            });
            // Signal handlers run only in Python's main thread: this (calling) thread waits and
            // looks for them, taking the GIL briefly.
            loop {
                match rx.recv_timeout(SIGNAL_POLL) {
                    Ok(result) => return Some(result),
                    Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                        if interrupt.is_none()
                            && let Err(e) = Python::attach(|py| py.check_signals())
                        {
                            interrupt = Some(e);
                            observer.stop.store(true, Ordering::SeqCst);
                        }
                    }
                    Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => return None,
                }
            }
        })
    });
    if let Some(e) = interrupt {
        return Err(e);
    }
    let result = result
        .ok_or_else(|| errors::new(errors::Kind::Simulation, "sweep: a worker thread failed".into()))?;
    let states = sweep.columns().len() - 2 - sweep.plan().variations.len() - METRICS.len();
    let data = columns(py, &result, states)?;
    let units = PyDict::new(py);
    for (c, u) in result.columns.iter().zip(sweep.column_units()) {
        units.set_item(c, u)?;
    }
    let failed = result.members.iter().filter(|m| m.outcome.is_err()).count();
    let info = PyDict::new(py);
    info.set_item("columns", PyList::new(py, &result.columns)?)?;
    info.set_item("units", units)?;
    info.set_item("planned", result.planned)?;
    info.set_item("total", result.total)?;
    info.set_item("failed", failed)?;
    // The runs that finished with warnings (a wheel lift, a jack-knife, ...): index → texts.
    let warned = PyDict::new(py);
    for m in &result.members {
        let texts = m.warnings();
        if !texts.is_empty() {
            warned.set_item(m.index, texts)?;
        }
    }
    info.set_item("warnings", warned)?;
    info.set_item("threads", threads)?;
    info.set_item("csv", result.to_csv())?;
    static MAKE: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
    let make =
        MAKE.get_or_try_init(py, || Ok::<_, PyErr>(py.import("vdyn._sweep")?.getattr("_make")?.unbind()))?;
    make.bind(py).call1((data, info))
}
