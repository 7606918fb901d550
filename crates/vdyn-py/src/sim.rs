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
/// the caller never saw; `prefix` is the keyword form's origin.
fn without_position(message: &str, prefix: &str) -> String {
    let Some(rest) = message.strip_prefix(&format!("{prefix}:")) else { return message.to_string() };
    let mut parts = rest.splitn(3, ':');
    match (parts.next(), parts.next(), parts.next()) {
        (Some(l), Some(c), Some(tail))
            if l.trim().chars().all(|ch| ch.is_ascii_digit())
                && c.trim().chars().all(|ch| ch.is_ascii_digit()) =>
        {
            format!("{prefix}:{tail}")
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

pub(crate) fn from_job(e: JobError) -> PyErr {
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

fn scenario_error(e: impl std::fmt::Display) -> PyErr {
    errors::new(errors::Kind::Scenario, e.to_string())
}

/// A scenario: a scenario file's keys, parsed and checked by the library ([`Scenario`]), with
/// the keys kept as TOML so that keyword arguments can be merged over them, and a `vdyn.Vehicle`
/// given in place of the `vehicle` key.
///
/// `Scenario.load(path)` reads a scenario file (see examples/scenarios/),
/// `Scenario.from_toml(text, base=None)` parses its text, and `Scenario(source=None, /, **keys)`
/// takes what `vdyn.simulate` takes: a path, a dict of scenario keys or a `Scenario`, with keyword
/// arguments merged over it (`vehicle`, `model`, `duration`, `initial`, `steering`, ...;
/// quantities as SI numbers or strings with units). A relative vehicle path is relative to the
/// file's folder (`load`), to `base` (`from_toml`), or to the working directory (keywords).
/// `vdyn.simulate(scenario)` runs it; `vdyn.sweep({"scenario": scenario, ...})` varies it.
#[pyclass(module = "vdyn", name = "Scenario", frozen)]
#[derive(Clone)]
pub struct PyScenario {
    inner: Scenario,
    table: toml::Table,
    vehicle: Option<Vehicle>,
    origin: String,
    dir: PathBuf,
    /// Whether the keys came from a file or text whose name keyword errors then give.
    named: bool,
}

impl PyScenario {
    /// The scenario's vehicle: the `vdyn.Vehicle` given, or the preset or file it names.
    pub(crate) fn load_vehicle(&self) -> PyResult<Vehicle> {
        match &self.vehicle {
            Some(v) => Ok(v.clone()),
            None => scenario_vehicle(&self.inner, &self.dir, &self.origin),
        }
    }

    /// The scenario, its vehicle and the library's prepared run (`vdyn::sim::job::prepare`).
    pub(crate) fn prepare(&self) -> PyResult<(Vehicle, job::Prepared)> {
        let vehicle = self.load_vehicle()?;
        let p = job::prepare(&self.inner, &vehicle, &self.origin).map_err(from_job)?;
        Ok((vehicle, p))
    }

    fn from_file(path: &Path, units: &vdyn::UnitContext) -> PyResult<PyScenario> {
        let inner = Scenario::load(path, units).map_err(scenario_error)?;
        // The keys as TOML too, for keyword arguments merged over them (the library read the
        // file and checked it above).
        let text = std::fs::read_to_string(path).map_err(|e| {
            errors::new(errors::Kind::Scenario, format!("cannot read scenario `{}`: {e}", path.display()))
        })?;
        let table = toml::from_str(&text).map_err(|e| scenario_error(format!("{}: {e}", path.display())))?;
        Ok(PyScenario {
            origin: inner.origin().to_string(),
            inner,
            table,
            vehicle: None,
            dir: path.parent().unwrap_or(Path::new(".")).to_path_buf(),
            named: true,
        })
    }

    /// What `vdyn.simulate` and `vdyn.Scenario` take: a path, a dict of keys or a `Scenario`,
    /// with keyword arguments merged over it; `prefix` names the keywords in errors.
    pub(crate) fn resolve(
        py: Python<'_>,
        source: Option<&Bound<'_, PyAny>>,
        keys: Option<&Bound<'_, PyDict>>,
        prefix: &str,
    ) -> PyResult<PyScenario> {
        let keys = keys.filter(|k| !k.is_empty());
        let base = match source {
            None => None,
            Some(s) if s.is_instance_of::<PyScenario>() => Some(s.cast::<PyScenario>()?.get().clone()),
            Some(s) if s.is_instance_of::<PyDict>() => {
                let merged = s.cast::<PyDict>()?.copy()?;
                if let Some(k) = keys {
                    merged.update(k.as_mapping())?;
                }
                return with_keys(None, &merged, prefix);
            }
            Some(s) => {
                let path: PathBuf = s.extract().map_err(|_| {
                    let shown = s.repr().map_or_else(|_| "?".to_string(), |r| r.to_string());
                    scenario_error(format!(
                        "scenario: {shown} is not a path to a scenario file, a dict of scenario keys or a \
                         vdyn.Scenario"
                    ))
                })?;
                Some(PyScenario::from_file(&path, &vdyn::UnitContext::default())?)
            }
        };
        match (base, keys) {
            (Some(b), None) => Ok(b),
            (b, Some(k)) => with_keys(b.as_ref(), k, prefix),
            (None, None) => with_keys(None, &PyDict::new(py), prefix),
        }
    }
}

/// `keys` (a dict, its `vehicle` possibly a `vdyn.Vehicle`) merged over the keys of `base` (if
/// any) and parsed by the library; `prefix` names the keywords in errors (`simulate keywords`).
fn with_keys(base: Option<&PyScenario>, keys: &Bound<'_, PyDict>, prefix: &str) -> PyResult<PyScenario> {
    let keys = keys.copy()?;
    let mut vehicle = base.and_then(|b| b.vehicle.clone());
    if let Some(v) = keys.get_item("vehicle")? {
        match v.cast::<PyVehicle>() {
            Ok(v) => {
                vehicle = Some(v.get().inner.clone());
                keys.set_item("vehicle", v.get().inner.name.clone())?;
            }
            Err(_) => vehicle = None,
        }
    }
    let mut table = base.map(|b| b.table.clone()).unwrap_or_default();
    if let toml::Value::Table(t) = vehicle::from_python(keys.as_any(), "", prefix, errors::Kind::Scenario)? {
        merge(&mut table, t);
    }
    let missing: Vec<String> = ["vehicle", "model", "duration"]
        .into_iter()
        .filter(|k| !table.contains_key(*k))
        .map(|k| format!("`{k}`"))
        .collect();
    if !missing.is_empty() {
        return Err(scenario_error(format!(
            "{prefix}: missing {} (give a scenario file, or the keys vehicle=, model=, duration=, ...)",
            missing.join(", ")
        )));
    }
    let text = toml::to_string(&table).map_err(|e| scenario_error(format!("{prefix}: {e}")))?;
    let origin = match base {
        Some(b) if b.named => format!("{} with {prefix}", b.origin),
        _ => prefix.to_string(),
    };
    let dir = base.map_or_else(|| PathBuf::from("."), |b| b.dir.clone());
    let inner = Scenario::from_toml(&text, &origin, &vdyn::UnitContext::default())
        .map_err(|e| scenario_error(without_position(&e.to_string(), &origin)))?
        .unlocated()
        .with_base(&dir);
    Ok(PyScenario { inner, table, vehicle, origin, dir, named: base.is_some_and(|b| b.named) })
}

/// The origin of `Scenario(**keys)` in error messages.
const SCENARIO_KEYWORDS: &str = "Scenario keywords";

#[pymethods]
impl PyScenario {
    #[new]
    #[pyo3(signature = (source = None, /, **keys))]
    fn new(
        py: Python<'_>,
        source: Option<&Bound<'_, PyAny>>,
        keys: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PyScenario> {
        PyScenario::resolve(py, source, keys, SCENARIO_KEYWORDS)
    }

    /// Reads and checks a scenario file (`Scenario.load("examples/scenarios/step-steer.toml")`);
    /// a relative vehicle path in it is relative to the file's folder. A `ScenarioError` names
    /// the file, line and column of a syntax error, an unknown key (with the nearest known key)
    /// or a wrong type.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<PyScenario> {
        PyScenario::from_file(&path, &vdyn::UnitContext::default())
    }

    /// Parses scenario text (a scenario file's TOML). A relative vehicle path in it is relative
    /// to `base` (a folder) when given, else to the working directory. Errors name the text as
    /// `scenario text` with its line and column.
    #[staticmethod]
    #[pyo3(signature = (text, base = None))]
    fn from_toml(text: &str, base: Option<PathBuf>) -> PyResult<PyScenario> {
        const ORIGIN: &str = "scenario text";
        let units = vdyn::UnitContext::default();
        let dir = base.unwrap_or_else(|| PathBuf::from("."));
        let inner = Scenario::from_toml(text, ORIGIN, &units).map_err(scenario_error)?.with_base(&dir);
        let table = toml::from_str(text).map_err(|e| scenario_error(format!("{ORIGIN}: {e}")))?;
        Ok(PyScenario { inner, table, vehicle: None, origin: ORIGIN.to_string(), dir, named: true })
    }

    /// A new scenario with `keys` merged over this one's (tables key by key, other values
    /// replaced): `s.replace(duration="2 s", initial={"v": "80km/h"})`.
    #[pyo3(signature = (**keys))]
    fn replace(&self, keys: Option<&Bound<'_, PyDict>>) -> PyResult<PyScenario> {
        match keys {
            Some(k) if !k.is_empty() => with_keys(Some(self), k, SCENARIO_KEYWORDS),
            _ => Ok(self.clone()),
        }
    }

    /// The model's name (`"st"`; `vdyn.models()` lists them).
    #[getter]
    fn model(&self) -> &str {
        &self.inner.model
    }

    /// The vehicle: the `vdyn.Vehicle` given, or the preset or vehicle file the scenario names
    /// (loaded, with its path resolved as `vdyn simulate` resolves it).
    #[getter]
    fn vehicle(&self) -> PyResult<PyVehicle> {
        Ok(PyVehicle { inner: self.load_vehicle()? })
    }

    /// The scenario's free-text description (`""` when it has none).
    #[getter]
    fn description(&self) -> &str {
        &self.inner.description
    }

    /// What errors name the scenario by: its file, `scenario text`, or the keywords.
    #[getter]
    fn origin(&self) -> &str {
        &self.origin
    }

    /// The scenario's keys as a dict, as written (quantities as given: numbers in SI or strings
    /// with units).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vehicle::to_python(py, &toml::Value::Table(self.table.clone()))
    }

    /// The scenario's keys as scenario-file TOML (`Scenario.from_toml` reads it back).
    fn to_toml(&self) -> PyResult<String> {
        toml::to_string(&self.table).map_err(|e| scenario_error(format!("{}: {e}", self.origin)))
    }

    fn __repr__(&self) -> String {
        format!(
            "<vdyn.Scenario model={:?} vehicle={:?} origin={:?}>",
            self.inner.model,
            self.vehicle.as_ref().map_or(self.inner.vehicle.as_str(), |v| v.name.as_str()),
            self.origin
        )
    }
}

/// The origin that names the keyword form in error messages.
const KEYWORDS: &str = "simulate keywords";

/// Runs a scenario with vdyn's simulation engine and returns the recorded run.
///
/// `scenario` is a `vdyn.Scenario`, a scenario file (a path; see examples/scenarios/), a dict
/// with a scenario's keys, or omitted; keyword arguments are scenario keys too (`vehicle`,
/// `model`, `duration`, `initial`, `steering`, `longitudinal`, `integrator`, `record`, `stop`,
/// `driver`, `course`, `inputs`, ...; tables as dicts), merged over the scenario's keys.
/// Quantities are SI numbers or strings with units (`"60km/h"`, `"2deg"`, `"4 s"`). `vehicle`
/// may also be a `vdyn.Vehicle`. A file's relative vehicle path is relative to the file; the
/// keyword form's to the working directory.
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
    let scenario = PyScenario::resolve(py, scenario, keys, KEYWORDS)?;
    let (vehicle, p) = scenario.prepare()?;
    let gravity = scenario.inner.units.gravity;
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
