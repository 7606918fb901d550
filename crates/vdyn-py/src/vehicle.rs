//! `vdyn.Vehicle`: vehicle parameters (the library's [`vdyn::Vehicle`]), immutable; `replace`
//! returns a changed copy.

use crate::errors;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use vdyn::Vehicle;

/// Vehicle parameters: geometry, mass properties, limits and the model-specific groups, SI inside.
///
/// Build one with `Vehicle.preset("bmw-320i")` (`Vehicle.presets()` lists them),
/// `Vehicle.from_toml(path)` (a vehicle file, as `vdyn vehicles show` prints), `Vehicle.from_dict`
/// (the same keys as a dict; values SI numbers or strings with units) or
/// `Vehicle.from_commonroad(p)` (a CommonRoad parameter object). Geometry follows SAE J670:
/// x forward, y right, z down; lengths along x are measured from the CG.
#[pyclass(module = "vdyn", name = "Vehicle", frozen)]
pub struct PyVehicle {
    pub inner: Vehicle,
}

/// A `Vehicle`, or a preset name, as the library's vehicle.
pub fn resolve(obj: &Bound<'_, PyAny>) -> PyResult<Vehicle> {
    if let Ok(v) = obj.cast::<PyVehicle>() {
        return Ok(v.get().inner.clone());
    }
    if let Ok(name) = obj.cast::<PyString>() {
        return Vehicle::preset(&name.to_cow()?).map_err(errors::from_vehicle);
    }
    Err(errors::new(
        errors::Kind::Vehicle,
        format!(
            "vehicle: expected a vdyn.Vehicle or a preset name ({}), got {}",
            vdyn::vehicle::preset_names(),
            obj.get_type().name().map_or_else(|_| "?".to_string(), |n| n.to_string())
        ),
    ))
}

pub fn to_python<'py>(py: Python<'py>, value: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        toml::Value::String(s) => PyString::new(py, s).into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(f) => PyFloat::new(py, *f).into_any(),
        toml::Value::Boolean(b) => PyBool::new(py, *b).to_owned().into_any(),
        toml::Value::Datetime(d) => PyString::new(py, &d.to_string()).into_any(),
        toml::Value::Array(a) => {
            let list = PyList::empty(py);
            for v in a {
                list.append(to_python(py, v)?)?;
            }
            list.into_any()
        }
        toml::Value::Table(t) => {
            let dict = PyDict::new(py);
            for (k, v) in t {
                dict.set_item(k, to_python(py, v)?)?;
            }
            dict.into_any()
        }
    })
}

/// A Python value (dicts, lists, strings, numbers, booleans) as TOML; `what` and the key `path`
/// name it in errors, which are of `kind`.
pub fn from_python(
    value: &Bound<'_, PyAny>,
    path: &str,
    what: &str,
    kind: errors::Kind,
) -> PyResult<toml::Value> {
    if let Ok(b) = value.cast::<PyBool>() {
        return Ok(toml::Value::Boolean(b.is_true()));
    }
    if value.is_instance_of::<PyInt>() {
        return Ok(toml::Value::Integer(value.extract::<i64>()?));
    }
    if let Ok(f) = value.cast::<PyFloat>() {
        return Ok(toml::Value::Float(f.value()));
    }
    if let Ok(s) = value.cast::<PyString>() {
        return Ok(toml::Value::String(s.to_cow()?.into_owned()));
    }
    if let Ok(d) = value.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (k, v) in d.iter() {
            let key: String =
                k.extract().map_err(|_| errors::new(kind, format!("{what}{path}: keys must be strings")))?;
            let sub = from_python(&v, &format!("{path}.{key}"), what, kind)?;
            table.insert(key, sub);
        }
        return Ok(toml::Value::Table(table));
    }
    if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        let mut out = Vec::new();
        for (i, item) in value.try_iter()?.enumerate() {
            out.push(from_python(&item?, &format!("{path}[{i}]"), what, kind)?);
        }
        return Ok(toml::Value::Array(out));
    }
    if let Ok(f) = value.extract::<f64>() {
        return Ok(toml::Value::Float(f));
    }
    // Other sequences (numpy arrays): their items.
    if let Ok(items) = value.try_iter() {
        let mut out = Vec::new();
        for (i, item) in items.enumerate() {
            out.push(from_python(&item?, &format!("{path}[{i}]"), what, kind)?);
        }
        return Ok(toml::Value::Array(out));
    }
    Err(errors::new(kind, format!("{what}{path}: expected a number, string, list or dict")))
}

fn vehicle_dict<'py>(py: Python<'py>, v: &Vehicle) -> PyResult<Bound<'py, PyAny>> {
    let value = toml::Value::try_from(v).map_err(|e| errors::new(errors::Kind::Vehicle, e.to_string()))?;
    to_python(py, &value)
}

fn group<'py, T: serde::Serialize>(py: Python<'py>, g: &Option<T>) -> PyResult<Option<Bound<'py, PyAny>>> {
    match g {
        Some(g) => {
            let value =
                toml::Value::try_from(g).map_err(|e| errors::new(errors::Kind::Vehicle, e.to_string()))?;
            Ok(Some(to_python(py, &value)?))
        }
        None => Ok(None),
    }
}

#[pymethods]
impl PyVehicle {
    /// A built-in preset by name (CommonRoad vehicles 1-4: `ford-escort`, `bmw-320i`,
    /// `vw-vanagon`, `semi-trailer-truck`).
    #[staticmethod]
    fn preset(name: &str) -> PyResult<Self> {
        Ok(PyVehicle { inner: Vehicle::preset(name).map_err(errors::from_vehicle)? })
    }

    /// The names of the built-in presets.
    #[staticmethod]
    fn presets() -> Vec<&'static str> {
        vdyn::vehicle::PRESETS.iter().map(|p| p.name).collect()
    }

    /// A vehicle file (TOML, the keys of `vdyn vehicles show`; `[tires]` paths relative to the
    /// file); errors name the file, line and key.
    #[staticmethod]
    fn from_toml(path: std::path::PathBuf) -> PyResult<Self> {
        // The file's `[tires]` paths are relative to the file, as in the CLI.
        Ok(PyVehicle {
            inner: Vehicle::from_file(&path, &vdyn::UnitContext::default()).map_err(errors::from_vehicle)?,
        })
    }

    /// A vehicle from a dict with the keys of a vehicle file (nested dicts for `body`,
    /// `steering`, `longitudinal`, `multibody`, `tire`, `trailer`); values SI numbers or strings
    /// with units (`"1500 kg"`).
    #[staticmethod]
    fn from_dict(data: &Bound<'_, PyDict>) -> PyResult<Self> {
        let value = from_python(data.as_any(), "", "vehicle dict", errors::Kind::Vehicle)?;
        let text = toml::to_string(&value)
            .map_err(|e| errors::new(errors::Kind::Vehicle, format!("vehicle dict: {e}")))?;
        let vehicle =
            Vehicle::from_toml(&text, "vehicle dict", &vdyn::UnitContext::default()).map_err(|e| {
                // Line numbers refer to the dict's TOML form, which the caller never saw.
                let message = e.to_string();
                let message = strip_position(&message);
                errors::new(errors::Kind::Vehicle, message)
            })?;
        Ok(PyVehicle { inner: vehicle })
    }

    /// A vehicle from a CommonRoad parameter object (vdyn's `vdyn.commonroad.parameters_vehicleN()`
    /// or the package's), every parameter of the models as it holds them.
    #[staticmethod]
    fn from_commonroad(p: &Bound<'_, PyAny>) -> PyResult<Self> {
        let mut inner = crate::commonroad::vehicle_from_parameters(p)?;
        inner.name = "commonroad".to_string();
        inner.validate().map_err(errors::from_vehicle)?;
        Ok(PyVehicle { inner })
    }

    /// A copy with parameters replaced, by key path as in a vehicle file: `replace(mass=1500)`,
    /// `replace(mass="3300 lb")`, `replace({"multibody.sprung_mass": 900, "tire.p_dy1": 1.0})`.
    /// Numbers are SI; strings carry units. The result is validated.
    #[pyo3(signature = (changes = None, **kwargs))]
    fn replace(
        &self,
        changes: Option<&Bound<'_, PyDict>>,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let mut v = self.inner.clone();
        for dict in [changes, kwargs].into_iter().flatten() {
            for (k, value) in dict.iter() {
                let key: String = k.extract()?;
                v = if let Ok(s) = value.cast::<PyString>() {
                    v.with_parameter_text(&key, &s.to_cow()?, &vdyn::UnitContext::default())
                } else {
                    let x = value.extract::<f64>().map_err(|_| {
                        errors::new(
                            errors::Kind::Vehicle,
                            format!("replace: `{key}` must be a number (SI) or a string with a unit"),
                        )
                    })?;
                    v.with_parameter(&key, x)
                }
                .map_err(errors::from_vehicle)?;
            }
        }
        Ok(PyVehicle { inner: v })
    }

    /// Every parameter as a dict (SI numbers; the keys of a vehicle file).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vehicle_dict(py, &self.inner)
    }

    /// The vehicle as TOML text (SI numbers), readable by `Vehicle.from_toml` and `vdyn --vehicle`.
    fn to_toml(&self) -> String {
        self.inner.to_toml()
    }

    /// Short name (the preset name for presets).
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }
    /// One line saying what the vehicle is.
    #[getter]
    fn description(&self) -> &str {
        &self.inner.description
    }
    /// Where the numbers come from.
    #[getter]
    fn source(&self) -> &str {
        &self.inner.source
    }
    /// Total mass [kg] (CommonRoad `m`), or None.
    #[getter]
    fn mass(&self) -> Option<f64> {
        self.inner.mass
    }
    /// Height of the CG above ground [m] (CommonRoad `h_cg`), or None.
    #[getter]
    fn cg_height(&self) -> Option<f64> {
        self.inner.cg_height
    }
    /// Distance from the CG forward to the front axle [m] (CommonRoad `a`, Gillespie `b`).
    #[getter]
    fn cg_to_front_axle(&self) -> f64 {
        self.inner.cg_to_front_axle
    }
    /// Distance from the CG back to the rear axle [m] (CommonRoad `b`, Gillespie `c`).
    #[getter]
    fn cg_to_rear_axle(&self) -> f64 {
        self.inner.cg_to_rear_axle
    }
    /// Wheelbase, cg_to_front_axle + cg_to_rear_axle [m].
    #[getter]
    fn wheelbase(&self) -> f64 {
        self.inner.wheelbase()
    }
    /// Front track width [m] (CommonRoad `T_f`), or None.
    #[getter]
    fn track_front(&self) -> Option<f64> {
        self.inner.track_front
    }
    /// Rear track width [m] (CommonRoad `T_r`), or None.
    #[getter]
    fn track_rear(&self) -> Option<f64> {
        self.inner.track_rear
    }
    /// Effective rolling radius of the wheels [m] (CommonRoad `R_w`), or None.
    #[getter]
    fn wheel_radius(&self) -> Option<f64> {
        self.inner.wheel_radius
    }
    /// Yaw moment of inertia about the CG [kg·m²] (CommonRoad `I_z`), or None.
    #[getter]
    fn yaw_inertia(&self) -> Option<f64> {
        self.inner.yaw_inertia
    }
    /// Body dimensions, dict: `length`, `width` [m], `cg_to_front` [m] when given.
    #[getter]
    fn body<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        group(py, &Some(&self.inner.body))
    }
    /// Steering limits, dict: `min_angle`, `max_angle` [rad, road wheel, positive left],
    /// `min_rate`, `max_rate` [rad/s], `steering_ratio` [-] when given.
    #[getter]
    fn steering<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        group(py, &Some(&self.inner.steering))
    }
    /// Longitudinal limits, dict: `max_accel` [m/s²], `max_speed`, `min_speed`, `switch_speed`
    /// [m/s].
    #[getter]
    fn longitudinal<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        group(py, &Some(&self.inner.longitudinal))
    }
    /// Multi-body parameters (masses [kg], inertias [kg·m²], spring rates [N/m], damping
    /// [N·s/m], heights [m], …), dict, or None.
    #[getter]
    fn multibody<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        group(py, &self.inner.multibody)
    }
    /// PAC2002 tire coefficients (dimensionless, named as in the standard), dict, or None.
    #[getter]
    fn tire<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        group(py, &self.inner.tire)
    }
    /// On-axle trailer: `length`, `width`, `hitch_length`, `total_length`, `wheelbase` [m], dict,
    /// or None.
    #[getter]
    fn trailer<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        group(py, &self.inner.trailer)
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<PyVehicle>().is_ok_and(|o| o.get().inner == self.inner)
    }

    fn __repr__(&self) -> String {
        let name = if self.inner.name.is_empty() { "unnamed" } else { &self.inner.name };
        match self.inner.mass {
            Some(m) => format!("Vehicle({name:?}, mass={m} kg, wheelbase={} m)", self.inner.wheelbase()),
            None => format!("Vehicle({name:?}, wheelbase={} m)", self.inner.wheelbase()),
        }
    }
}

/// Drops a leading `origin:line:column: ` from a message about the dict's TOML form.
fn strip_position(message: &str) -> String {
    let Some(rest) = message.strip_prefix("vehicle dict:") else { return message.to_string() };
    let mut parts = rest.splitn(3, ':');
    match (parts.next(), parts.next(), parts.next()) {
        (Some(l), Some(c), Some(tail))
            if l.trim().chars().all(|ch| ch.is_ascii_digit())
                && c.trim().chars().all(|ch| ch.is_ascii_digit()) =>
        {
            format!("vehicle dict:{tail}")
        }
        _ => message.to_string(),
    }
}
