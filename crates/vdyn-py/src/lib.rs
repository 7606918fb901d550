//! The compiled core of the `vdyn` Python package (`vdyn._vdyn`).
//!
//! The binding parses Python values, calls the `vdyn` library and converts the results; the
//! physics, the batch loop and every check live in the library. Its (private) modules:
//! `commonroad` (the drop-in for `commonroad-vehicle-models`), `vehicle` (`vdyn.Vehicle`),
//! `batch` (`vdyn.Batch`), `sim` (`vdyn.simulate`, `vdyn.Run`, `vdyn.Scenario`), `sweep`
//! (`vdyn.sweep`), `statics` (`vdyn.loads`,
//! `vdyn.limits`, `vdyn.wheel`), `frames` (`vdyn.transform`), `kinematics`
//! (`vdyn.kinematics`), `convert` (vectors with units, numpy arrays), `errors`.

use pyo3::prelude::*;

mod batch;
mod commonroad;
mod convert;
mod errors;
mod frames;
mod kinematics;
mod sim;
mod statics;
mod sweep;
mod vehicle;

use convert::{array1, vector_with_units};
use pyo3::types::{PyDict, PyList};
use vdyn::models::{AnyModel, Arithmetic, Channel, ModelKind};

/// The model named `name`, or a `ModelError` listing the models.
fn model_kind(name: &str) -> PyResult<ModelKind> {
    ModelKind::from_name(name).map_err(errors::from_model)
}

/// `fast` or `parity`, or an error naming the option.
fn arithmetic(name: &str) -> PyResult<Arithmetic> {
    Arithmetic::parse(name).ok_or_else(|| {
        errors::input_error(format!(
            "arithmetic: `{name}` is not known, expected one of {}",
            Arithmetic::NAMES
        ))
    })
}

/// A model built for `vehicle`: CommonRoad's behaviour (parity arithmetic, CommonRoad's low-speed
/// switches) when `commonroad`, else the model's defaults (vdyn's physical standstill and low
/// speed) with `arithmetic`.
fn build_model(
    kind: ModelKind,
    vehicle: &vdyn::Vehicle,
    arith: Arithmetic,
    commonroad: bool,
) -> PyResult<AnyModel> {
    if commonroad {
        return AnyModel::commonroad(kind, vehicle).map_err(errors::from_model);
    }
    let mut model = AnyModel::new(kind, vehicle).map_err(errors::from_model)?;
    model.configure(&vdyn::models::ModelOptions { arithmetic: arith, ..Default::default() });
    Ok(model)
}

fn signals<'py>(py: Python<'py>, signals: &[Channel]) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    for s in signals {
        let d = PyDict::new(py);
        d.set_item("name", s.name)?;
        d.set_item("unit", s.unit)?;
        d.set_item("description", s.description)?;
        list.append(d)?;
    }
    Ok(list)
}

/// Every model: a list of dicts with `name`, `title`, `states` and `inputs` (each a list of
/// dicts with `name`, `unit` (SI) and `description`, in model order), `reference_point` and
/// `source`, as `vdyn models show NAME` prints them.
#[pyfunction]
fn models(py: Python<'_>) -> PyResult<Bound<'_, PyList>> {
    let list = PyList::empty(py);
    for kind in ModelKind::ALL {
        let info = kind.info();
        let d = PyDict::new(py);
        d.set_item("name", info.name)?;
        d.set_item("title", info.title)?;
        d.set_item("states", signals(py, info.states)?)?;
        d.set_item("inputs", signals(py, info.inputs)?)?;
        d.set_item("reference_point", info.reference_point)?;
        d.set_item("source", info.source)?;
        list.append(d)?;
    }
    Ok(list)
}

/// The right-hand side f(x, u) of `model` (`"st"`, …) for `vehicle` (a `Vehicle` or a preset
/// name), as a float64 array in model order (units: each state's unit per second).
///
/// `x` and `u` are sequences in model order (`vdyn.models()` lists them) of SI numbers or
/// strings with units (`"72km/h"`, `"2deg"`), or float arrays. `arithmetic` is `"fast"` (the
/// default) or `"parity"` (CommonRoad's rounding, bit for bit); `commonroad=True` selects all of
/// CommonRoad's behaviour (parity and its low-speed switches).
#[pyfunction]
#[pyo3(signature = (model, x, u, vehicle, *, arithmetic = "fast", commonroad = false))]
fn derivative<'py>(
    py: Python<'py>,
    model: &str,
    x: &Bound<'py, PyAny>,
    u: &Bound<'py, PyAny>,
    vehicle: &Bound<'py, PyAny>,
    arithmetic: &str,
    commonroad: bool,
) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
    let kind = model_kind(model)?;
    let vehicle = vehicle::resolve(vehicle)?;
    let model = build_model(kind, &vehicle, self::arithmetic(arithmetic)?, commonroad)?;
    let info = kind.info();
    let xs = vector_with_units(x, info.states, "x", info.name)?;
    let us = vector_with_units(u, info.inputs, "u", info.name)?;
    let f = model.derivative(&xs, &us).map_err(errors::from_model)?;
    Ok(array1(py, f))
}

/// The state of `model` from CommonRoad's 7-value core state `[x, y, steer, v, yaw, yaw_rate,
/// slip]` (SI numbers or strings with units), built by the model's CommonRoad init function
/// (`init_ks`, `init_kst` with hitch angle 0, `init_st`, `init_std`, `init_mb`).
#[pyfunction]
#[pyo3(signature = (model, core, vehicle))]
fn initial_state<'py>(
    py: Python<'py>,
    model: &str,
    core: &Bound<'py, PyAny>,
    vehicle: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
    let kind = model_kind(model)?;
    let vehicle = vehicle::resolve(vehicle)?;
    let model = AnyModel::new(kind, &vehicle).map_err(errors::from_model)?;
    let values = vector_with_units(core, &convert::CORE, "core", kind.name())?;
    let mut c = [0.0; 7];
    c.copy_from_slice(&values);
    Ok(array1(py, model.init(&c).map_err(errors::from_model)?))
}

/// Parses a quantity with a unit into SI: `vdyn.quantity("60km/h", "velocity")` is 16.67 (m/s).
/// `dimension` is one of `length`, `mass`, `force`, `angle`, `time`, `velocity`,
/// `acceleration`, `angular_velocity`, `angular_acceleration`, `torque`, `dimensionless`.
#[pyfunction]
fn quantity(text: &str, dimension: &str) -> PyResult<f64> {
    let dim = convert::dimension_named(dimension)?;
    vdyn::units::parse_quantity(text, dim, &vdyn::UnitContext::default()).map_err(errors::from_unit)
}

#[pymodule]
fn _vdyn(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<vehicle::PyVehicle>()?;
    m.add_class::<batch::PyBatch>()?;
    m.add_function(wrap_pyfunction!(models, m)?)?;
    m.add_function(wrap_pyfunction!(derivative, m)?)?;
    m.add_function(wrap_pyfunction!(initial_state, m)?)?;
    m.add_function(wrap_pyfunction!(quantity, m)?)?;
    m.add_class::<sim::PyRun>()?;
    m.add_function(wrap_pyfunction!(sim::simulate, m)?)?;
    m.add_class::<sim::PyScenario>()?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(statics::loads, m)?)?;
    m.add_function(wrap_pyfunction!(statics::limits, m)?)?;
    m.add_function(wrap_pyfunction!(statics::wheel, m)?)?;
    m.add_function(wrap_pyfunction!(statics::friction, m)?)?;
    m.add_function(wrap_pyfunction!(frames::transform, m)?)?;
    m.add_function(wrap_pyfunction!(kinematics::kinematics, m)?)?;
    let cr = PyModule::new(m.py(), "commonroad")?;
    commonroad::register(&cr)?;
    m.add_submodule(&cr)?;
    Ok(())
}
