//! `vdyn.simulate` and `vdyn.Run`: a scenario (a file, or its keys as keyword arguments) run by
//! the library's simulation engine ([`vdyn::sim::job`]), and the recorded run.

use crate::errors;
use crate::vehicle::{self, PyVehicle};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyDict;
use std::path::{Path, PathBuf};
use vdyn::Vehicle;
use vdyn::sim::job::{self, JobError};
use vdyn::sim::{Recorded, Scenario, SimError, SolverSettings};

/// The origin that names the keyword form in error messages.
const KEYWORDS: &str = "simulate keywords";

/// A recorded run: the time grid, the model's states, the inputs and the derived outputs, as
/// `vdyn simulate` writes them.
///
/// Columns (`run.columns`; `run.units` maps each to its SI unit): `t` [s], the model's states in
/// model order, its inputs as `u_<name>`, then `cg_x`, `cg_y` [m], `heading` [rad], `speed`
/// [m/s], `yaw_rate_out` [rad/s], `long_accel`, `lat_accel` [m/s^2], `steer_angle`,
/// `slip_angle_cg` [rad] (and `hitch_angle_out`, the tyre loads `fz_*` [N] or the Euler angles
/// for the models that have them). Axes are CommonRoad's: x east, y north, yaw counter-clockwise,
/// steering and slip positive to the left (rigid6's Euler angles: SAE, z down).
#[pyclass(module = "vdyn", name = "Run", frozen)]
pub struct PyRun {
    rec: Recorded,
    vehicle: Vehicle,
    solver: SolverSettings,
    gravity: f64,
    states: usize,
}

impl PyRun {
    fn column_values(&self, index: usize) -> Vec<f64> {
        self.rec.rows.iter().map(|r| r.get(index).copied().unwrap_or(f64::NAN)).collect()
    }
}

/// `value` as Python objects through JSON (`json.loads`, which keeps the keys in the order the
/// library declares them, as the command-line tool prints them).
pub fn to_python_via_json<'py, T: serde::Serialize>(
    py: Python<'py>,
    value: &T,
    what: &str,
) -> PyResult<Bound<'py, PyAny>> {
    static LOADS: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
    let text = serde_json::to_string(value).map_err(|e| errors::model_error(format!("{what}: {e}")))?;
    let loads =
        LOADS.get_or_try_init(py, || Ok::<_, PyErr>(py.import("json")?.getattr("loads")?.unbind()))?;
    loads.bind(py).call1((text,))
}

#[pymethods]
impl PyRun {
    /// Time of each row [s], from 0 to the end time.
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.column_values(0))
    }

    /// The model's states, one row per recorded time, columns in model order (`vdyn.models()`
    /// lists them with their units), as a float64 array of shape (rows, states).
    #[getter]
    fn states<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let rows: Vec<Vec<f64>> =
            self.rec.rows.iter().map(|r| r.get(1..1 + self.states).unwrap_or_default().to_vec()).collect();
        if rows.is_empty() {
            return Ok(PyArray2::zeros(py, [0, self.states], false));
        }
        PyArray2::from_vec2(py, &rows).map_err(|e| errors::model_error(format!("run.states: {e}")))
    }

    /// The column names, in the run file's order.
    #[getter]
    fn columns(&self) -> Vec<String> {
        self.rec.columns.clone()
    }

    /// Each column's SI unit, by column name (in column order).
    #[getter]
    fn units<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (c, u) in self.rec.columns.iter().zip(&self.rec.units) {
            d.set_item(c, u)?;
        }
        Ok(d)
    }

    /// The run's summary, with the keys of `vdyn simulate --summary` (model, integrator,
    /// arithmetic, end_time_s, stop_reason, peak_lat_accel_mps2, ..., warnings).
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python_via_json(py, &self.rec.summary, "run.summary")
    }

    /// The vehicle the run used.
    #[getter]
    fn vehicle(&self) -> PyVehicle {
        PyVehicle { inner: self.vehicle.clone() }
    }

    /// The course with each cone's hit flag (driver runs), as `vdyn simulate --course-out`
    /// writes it; `None` without a course.
    #[getter]
    fn course<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        let Some(course) = &self.rec.course else { return Ok(None) };
        Ok(Some(to_python_via_json(py, course, "run.course")?))
    }

    /// The column called `name` as a float64 array (`run["speed"]`); a `ColumnError` (also a
    /// `KeyError`) lists the columns when there is none of that name.
    fn __getitem__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        match self.rec.column(name) {
            Some(i) => Ok(PyArray1::from_vec(py, self.column_values(i))),
            None => Err(errors::new(
                errors::Kind::Column,
                format!("run[{name:?}]: no such column, expected one of {}", self.rec.columns.join(", ")),
            )),
        }
    }

    fn __contains__(&self, name: &str) -> bool {
        self.rec.column(name).is_some()
    }

    /// The number of rows.
    fn __len__(&self) -> usize {
        self.rec.rows.len()
    }

    fn __repr__(&self) -> String {
        let s = &self.rec.summary;
        format!(
            "<vdyn.Run model={} vehicle={:?} rows={} end_time={} s stop_reason={}>",
            s.model,
            self.vehicle.name,
            self.rec.rows.len(),
            s.end_time_s,
            s.stop_reason
        )
    }

    /// The run as a `pandas.DataFrame`, one column per run column (needs pandas).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pandas = py.import("pandas").map_err(|_| {
            pyo3::exceptions::PyImportError::new_err(
                "run.to_pandas(): pandas is not installed (pip install pandas); run[name] and run.columns \
                 give the same columns as numpy arrays",
            )
        })?;
        let data = PyDict::new(py);
        for (i, c) in self.rec.columns.iter().enumerate() {
            data.set_item(c, PyArray1::from_vec(py, self.column_values(i)))?;
        }
        pandas.getattr("DataFrame")?.call1((data,))
    }

    /// Writes the run file of `vdyn simulate -o`: `# vdyn run 1`, a `# meta:` JSON line (model,
    /// vehicle, integrator, course, units), then the CSV. With `path=None`, returns the text.
    #[pyo3(signature = (path = None))]
    fn to_csv(&self, path: Option<PathBuf>) -> PyResult<Option<String>> {
        let meta = vdyn::sim::RunMetadata::of_run(&self.rec, &self.vehicle, &self.solver, self.gravity);
        let text = vdyn::sim::run_file::write_recorded(&self.rec, &meta)
            .map_err(|e| errors::input_error(format!("run.to_csv: {e}")))?;
        match path {
            None => Ok(Some(text)),
            Some(p) => {
                std::fs::write(&p, text).map_err(|e| {
                    errors::input_error(format!("run.to_csv: cannot write `{}`: {e}", p.display()))
                })?;
                Ok(None)
            }
        }
    }
}

/// A message from the keyword form's TOML text without its `line:column`, which refer to text
/// the caller never saw.
fn without_position(message: &str) -> String {
    let Some(rest) = message.strip_prefix(&format!("{KEYWORDS}:")) else { return message.to_string() };
    let mut parts = rest.splitn(3, ':');
    match (parts.next(), parts.next(), parts.next()) {
        (Some(l), Some(c), Some(tail))
            if l.trim().chars().all(|ch| ch.is_ascii_digit())
                && c.trim().chars().all(|ch| ch.is_ascii_digit()) =>
        {
            format!("{KEYWORDS}:{tail}")
        }
        _ => message.to_string(),
    }
}

/// Keys merged into `base`: tables key by key, any other value replaced.
fn merge(base: &mut toml::Table, keys: toml::Table) {
    for (k, v) in keys {
        match (base.get_mut(&k), v) {
            (Some(toml::Value::Table(b)), toml::Value::Table(t)) => merge(b, t),
            (_, v) => {
                base.insert(k, v);
            }
        }
    }
}

/// The vehicle a scenario names: a preset, or a vehicle file relative to `dir` (the library
/// resolves it, as for `vdyn simulate`).
fn scenario_vehicle(scenario: &Scenario, dir: &Path, origin: &str) -> PyResult<Vehicle> {
    scenario.clone().with_base(dir).load_vehicle().map_err(|e| match e {
        vdyn::sim::ScenarioError::Vehicle { source, .. } => {
            errors::new(errors::Kind::Vehicle, format!("{origin}: `vehicle`: {source}"))
        }
        other => errors::new(errors::Kind::Scenario, other.to_string()),
    })
}

fn from_job(e: JobError) -> PyErr {
    match e {
        JobError::Scenario(s) => errors::new(errors::Kind::Scenario, s.to_string()),
        JobError::Model(m) => errors::from_model(m),
        // The control does not fit the model (the input's length or names).
        JobError::Sim(e @ SimError::Control { .. }) => errors::model_error(e.to_string()),
        // A setting out of range (a step that would take too many steps).
        JobError::Sim(e @ SimError::Invalid { .. }) => errors::new(errors::Kind::Scenario, e.to_string()),
        other => errors::new(errors::Kind::Simulation, other.to_string()),
    }
}

/// Runs a scenario with vdyn's simulation engine and returns the recorded run.
///
/// `scenario` is a scenario file (a path; see examples/scenarios/), a dict with a scenario's
/// keys, or omitted; keyword arguments are scenario keys too (`vehicle`, `model`, `duration`,
/// `initial`, `steering`, `longitudinal`, `integrator`, `record`, `stop`, `driver`, `course`,
/// `inputs`, ...; tables as dicts), merged over the file's keys. Quantities are SI numbers or
/// strings with units (`"60km/h"`, `"2deg"`, `"4 s"`). `vehicle` may also be a `vdyn.Vehicle`.
/// A file's relative vehicle path is relative to the file; the keyword form's to the working
/// directory.
///
/// The run is `vdyn simulate`'s for the same scenario, bit for bit. Errors: `ScenarioError` for
/// an unknown or invalid key (named in the message), `VehicleError`, `ModelError`, and
/// `SimulationError` when the run fails part-way (its `partial` holds the rows up to the fault).
#[pyfunction]
#[pyo3(signature = (scenario = None, /, **keys))]
pub fn simulate(
    py: Python<'_>,
    scenario: Option<&Bound<'_, PyAny>>,
    keys: Option<&Bound<'_, PyDict>>,
) -> PyResult<PyRun> {
    let units = vdyn::UnitContext::default();
    let mut given_vehicle: Option<Vehicle> = None;
    let mut table = toml::Table::new();
    let mut file: Option<(PathBuf, String)> = None;
    let mut merged = false;
    let mut add = |table: &mut toml::Table, d: &Bound<'_, PyDict>| -> PyResult<()> {
        let d = d.copy()?;
        if let Some(v) = d.get_item("vehicle")?
            && let Ok(v) = v.cast::<PyVehicle>()
        {
            given_vehicle = Some(v.get().inner.clone());
            d.set_item("vehicle", v.get().inner.name.clone())?;
        }
        let value = vehicle::from_python(d.as_any(), "", KEYWORDS, errors::Kind::Scenario)?;
        if let toml::Value::Table(t) = value {
            merge(table, t);
        }
        Ok(())
    };
    match scenario {
        None => {}
        Some(s) if s.is_instance_of::<PyDict>() => {
            add(&mut table, s.cast::<PyDict>()?)?;
            merged = true;
        }
        Some(s) => {
            let path: PathBuf = s.extract().map_err(|_| {
                let shown = s.repr().map_or_else(|_| "?".to_string(), |r| r.to_string());
                errors::new(
                    errors::Kind::Scenario,
                    format!("scenario: {shown} is not a path to a scenario file or a dict of scenario keys"),
                )
            })?;
            let shown = path.display().to_string();
            let text = std::fs::read_to_string(&path).map_err(|e| {
                errors::new(errors::Kind::Scenario, format!("cannot read scenario `{shown}`: {e}"))
            })?;
            file = Some((path, text));
        }
    }
    if let Some(k) = keys
        && !k.is_empty()
    {
        if let Some((path, text)) = &file {
            let shown = path.display().to_string();
            // Parse the file through the library first, so that its own errors name its lines.
            Scenario::from_toml(text, &shown, &units)
                .map_err(|e| errors::new(errors::Kind::Scenario, e.to_string()))?;
            table = toml::from_str(text)
                .map_err(|e| errors::new(errors::Kind::Scenario, format!("{shown}: {e}")))?;
        }
        add(&mut table, k)?;
        merged = true;
    }
    let (scenario, origin, dir) = match (&file, merged) {
        (Some((path, text)), false) => {
            let origin = path.display().to_string();
            let s = Scenario::from_toml(text, &origin, &units)
                .map_err(|e| errors::new(errors::Kind::Scenario, e.to_string()))?;
            (s, origin, path.parent().unwrap_or(Path::new(".")).to_path_buf())
        }
        (file, _) => {
            if !table.contains_key("vehicle")
                || !table.contains_key("model")
                || !table.contains_key("duration")
            {
                let missing: Vec<&str> = ["vehicle", "model", "duration"]
                    .into_iter()
                    .filter(|k| !table.contains_key(*k))
                    .collect();
                return Err(errors::new(
                    errors::Kind::Scenario,
                    format!(
                        "simulate: missing {} (give a scenario file, or the keys vehicle=, model=, duration=, ...)",
                        missing.iter().map(|k| format!("`{k}`")).collect::<Vec<_>>().join(", ")
                    ),
                ));
            }
            let text = toml::to_string(&table)
                .map_err(|e| errors::new(errors::Kind::Scenario, format!("{KEYWORDS}: {e}")))?;
            let s = Scenario::from_toml(&text, KEYWORDS, &units)
                .map_err(|e| errors::new(errors::Kind::Scenario, without_position(&e.to_string())))?;
            let dir = match file {
                Some((path, _)) => path.parent().unwrap_or(Path::new(".")).to_path_buf(),
                None => PathBuf::from("."),
            };
            let origin = match file {
                Some((path, _)) => format!("{} with {KEYWORDS}", path.display()),
                None => KEYWORDS.to_string(),
            };
            (s, origin, dir)
        }
    };
    let vehicle = match given_vehicle {
        Some(v) => v,
        None => scenario_vehicle(&scenario, &dir, &origin)?,
    };
    let gravity = units.gravity;
    let p = job::prepare(&scenario, &vehicle, &origin).map_err(from_job)?;
    let states = p.kind.info().states.len();
    let result = py.detach(|| job::run_kind(p.kind, &vehicle, &p.initial, &p.spec, gravity));
    // As `vdyn simulate`: a numerical fault keeps the rows recorded up to it, with the fault as
    // the summary's first warning.
    let (mut rec, fault) = match result {
        Ok(rec) => (rec, None),
        Err(JobError::Sim(SimError::Diverged(d))) => {
            let message = d.to_string();
            (d.partial, Some(message))
        }
        Err(e) => return Err(from_job(e)),
    };
    if let Some(m) = &fault {
        rec.summary.warnings.push(vdyn::sim::Warning::NumericalFault { message: m.clone() });
    }
    rec.summary.warnings.extend(job::run_warnings(p.kind, &vehicle, &p.spec, &rec));
    let run = PyRun { rec, vehicle, solver: p.spec.solver, gravity, states };
    match fault {
        None => Ok(run),
        Some(message) => {
            let err = errors::new(errors::Kind::Simulation, message);
            err.value(py).setattr("partial", Bound::new(py, run)?)?;
            Err(err)
        }
    }
}
