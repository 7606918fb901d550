//! Python values to SI vectors and back: sequences of numbers or unit strings, numpy arrays.

use crate::errors;
use numpy::{PyArray1, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyString;
use vdyn::UnitContext;
use vdyn::models::Channel;
use vdyn::units::{Dimension, parse_quantity};

/// CommonRoad's core state, for unit parsing.
pub const CORE: [Channel; 7] = [
    Channel { name: "x", unit: "m", description: "" },
    Channel { name: "y", unit: "m", description: "" },
    Channel { name: "steer", unit: "rad", description: "" },
    Channel { name: "v", unit: "m/s", description: "" },
    Channel { name: "yaw", unit: "rad", description: "" },
    Channel { name: "yaw_rate", unit: "rad/s", description: "" },
    Channel { name: "slip", unit: "rad", description: "" },
];

/// A number, or a string with a unit of `dimension` (SI result). `what` names the value in errors.
pub fn quantity(value: &Bound<'_, PyAny>, dimension: Option<Dimension>, what: &str) -> PyResult<f64> {
    if let Ok(text) = value.cast::<PyString>() {
        let text = text.to_cow()?;
        let dim = dimension.unwrap_or(Dimension::Dimensionless);
        return parse_quantity(&text, dim, &UnitContext::default())
            .map_err(|e| errors::new(errors::Kind::Unit, format!("{what}: {e}")));
    }
    value.extract::<f64>().map_err(|_| {
        let shown = value.repr().map_or_else(|_| "?".to_string(), |r| r.to_string());
        errors::input_error(format!("{what}: {shown} is not a number or a string with a unit"))
    })
}

/// A vector in the order of `signals`, each component a number or a string in its unit.
pub fn vector_with_units(
    obj: &Bound<'_, PyAny>,
    signals: &[Channel],
    what: &str,
    model: &str,
) -> PyResult<Vec<f64>> {
    let names = || signals.iter().map(|s| s.name).collect::<Vec<_>>().join(", ");
    if let Ok(array) = obj.cast::<PyArray1<f64>>() {
        let values = array.to_vec().map_err(|e| errors::input_error(format!("{what}: {e}")))?;
        if values.len() != signals.len() {
            return Err(errors::model_error(format!(
                "{what}: model `{model}` takes {} values ({}), got {}",
                signals.len(),
                names(),
                values.len()
            )));
        }
        return Ok(values);
    }
    if obj.is_instance_of::<PyString>() {
        return Err(errors::input_error(format!(
            "{what}: expected a sequence of {} values ({}), got a string",
            signals.len(),
            names()
        )));
    }
    let len = obj.len().map_err(|_| {
        errors::input_error(format!("{what}: expected a sequence of {} values ({})", signals.len(), names()))
    })?;
    if len != signals.len() {
        return Err(errors::model_error(format!(
            "{what}: model `{model}` takes {} values ({}), got {len}",
            signals.len(),
            names()
        )));
    }
    signals
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let item = obj.get_item(i)?;
            quantity(&item, Dimension::of_si_unit(s.unit), &format!("{what} component `{}`", s.name))
        })
        .collect()
}

/// A 1-D float64 array owning `values`.
pub fn array1(py: Python<'_>, values: Vec<f64>) -> Bound<'_, PyArray1<f64>> {
    PyArray1::from_vec(py, values)
}

/// `obj` as a C-contiguous float64 numpy array (converted with `numpy.ascontiguousarray` when it
/// is not one already; a float64 array that is one is used as it is, without a copy).
pub fn float_array<'py>(obj: &Bound<'py, PyAny>, what: &str) -> PyResult<Bound<'py, PyAny>> {
    if let Ok(a) = obj.cast::<numpy::PyArrayDyn<f64>>()
        && a.is_c_contiguous()
    {
        return Ok(obj.clone());
    }
    static ASCONTIGUOUS: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
    let py = obj.py();
    let f = ASCONTIGUOUS
        .get_or_try_init(py, || Ok::<_, PyErr>(py.import("numpy")?.getattr("ascontiguousarray")?.unbind()))?;
    let kwargs = pyo3::types::PyDict::new(py);
    kwargs.set_item("dtype", "float64")?;
    f.bind(py)
        .call((obj,), Some(&kwargs))
        .map_err(|e| errors::input_error(format!("{what}: cannot be read as an array of floats ({e})")))
}

/// The dimension called `name` (for `vdyn.quantity`).
pub fn dimension_named(name: &str) -> PyResult<Dimension> {
    const NAMES: [(&str, Dimension); 11] = [
        ("length", Dimension::Length),
        ("mass", Dimension::Mass),
        ("force", Dimension::Force),
        ("angle", Dimension::Angle),
        ("time", Dimension::Time),
        ("velocity", Dimension::Velocity),
        ("acceleration", Dimension::Acceleration),
        ("angular_velocity", Dimension::AngularVelocity),
        ("angular_acceleration", Dimension::AngularAcceleration),
        ("torque", Dimension::Torque),
        ("dimensionless", Dimension::Dimensionless),
    ];
    NAMES.iter().find(|(n, _)| *n == name).map(|(_, d)| *d).ok_or_else(|| {
        let known: Vec<&str> = NAMES.iter().map(|(n, _)| *n).collect();
        errors::input_error(format!("dimension: `{name}` is not known, expected one of {}", known.join(", ")))
    })
}
