//! `vdyn.Batch`: the library's [`vdyn::batch::AnyBatch`] with numpy arrays in and out; the loop
//! over vehicles runs in the library, monomorphised per model, with the GIL released.

use crate::convert::{float_array, quantity};
use crate::{build_model, errors, model_kind, vehicle};
use numpy::{PyArray1, PyArray2, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyList;
use vdyn::batch::{AnyBatch, FixedStep, Stepping};
use vdyn::models::{AnyModel, ModelKind};
use vdyn::units::Dimension;

/// `n` vehicles of one model stepped together: the vectorised environment step of RL and the
/// rollout of sampling MPC.
///
/// `Batch(model, vehicle, n)`: `model` a name (`"st"`, `vdyn.models()` lists them), `vehicle` a
/// `Vehicle` or preset name, or a list of `n` vehicles (per-vehicle parameters). States and
/// inputs are float64 arrays of shape (n, nx) and (n, nu) in model order, SI (for the CommonRoad
/// models: earth x east, y north, yaw counter-clockwise, steering positive left).
///
/// Keywords: `method` `"rk4"` (default) or `"euler"`; `arithmetic` `"fast"` (default) or
/// `"parity"`; `commonroad=True` for all of CommonRoad's behaviour (parity arithmetic and its
/// low-speed switches); `threads` (None: all cores when n is large, 1: the calling thread).
///
/// `st`, `ks`, `kst`, and `std` and `mb` with CommonRoad's tire, in the fast arithmetic step eight
/// vehicles at a time on the library's lane engine, with the CPU's widest vector instructions;
/// the environment variable `VDYN_SIMD` (`avx512`, `avx2`, `baseline`, or `off` for one vehicle
/// at a time) picks the level, read when the batch is made.
///
/// A vehicle whose state becomes non-finite or leaves the model's domain (a jack-knifed trailer
/// in `kst`, roll or pitch beyond 90° in `mb`) is frozen at its last good state and flagged in
/// `done` until `reset` gives it a new state.
#[pyclass(module = "vdyn", name = "Batch")]
pub struct PyBatch {
    inner: AnyBatch,
    kind: ModelKind,
    n: usize,
    method: FixedStep,
    threads: usize,
}

fn shape_error(what: &str, got: &[usize], n: usize, per_row: usize, kind: ModelKind, values: &str) -> PyErr {
    errors::input_error(format!(
        "{what}: expected an array of shape ({n}, {per_row}) ({values} of {kind}), got shape {got:?}"
    ))
}

impl PyBatch {
    fn nx(&self) -> usize {
        self.kind.info().states.len()
    }
    fn nu(&self) -> usize {
        self.kind.info().inputs.len()
    }
}

#[pymethods]
impl PyBatch {
    #[new]
    #[pyo3(signature = (model, vehicle, n, *, method = "rk4", arithmetic = "fast", commonroad = false, threads = None))]
    fn new(
        model: &str,
        vehicle: &Bound<'_, PyAny>,
        n: usize,
        method: &str,
        arithmetic: &str,
        commonroad: bool,
        threads: Option<usize>,
    ) -> PyResult<Self> {
        let kind = model_kind(model)?;
        let arith = crate::arithmetic(arithmetic)?;
        let method = FixedStep::parse(method).ok_or_else(|| {
            errors::input_error(format!("method: `{method}` is not known, expected rk4 or euler"))
        })?;
        let inner = if let Ok(list) = vehicle.cast::<PyList>() {
            if list.len() != n {
                return Err(errors::input_error(format!(
                    "vehicle: a list of {} vehicles for n = {n}; give one vehicle per row",
                    list.len()
                )));
            }
            let mut models: Vec<AnyModel> = Vec::with_capacity(n);
            for item in list.iter() {
                models.push(build_model(kind, &vehicle::resolve(&item)?, arith, commonroad)?);
            }
            AnyBatch::per_vehicle(models).map_err(errors::from_batch)?
        } else {
            let model = build_model(kind, &vehicle::resolve(vehicle)?, arith, commonroad)?;
            AnyBatch::new(&model, n).map_err(errors::from_batch)?
        };
        if threads == Some(0) {
            return Err(errors::input_error(
                "threads: 0 is invalid, expected None (automatic) or ≥ 1".to_string(),
            ));
        }
        Ok(PyBatch { inner, kind, n, method, threads: threads.unwrap_or(0) })
    }

    /// Sets the states from `x0` (shape (n, nx); a single state of shape (nx,) is used for every
    /// vehicle) and clears their `done` flags. With `mask` (n booleans), only those rows.
    #[pyo3(signature = (x0, mask = None))]
    fn reset(&mut self, x0: &Bound<'_, PyAny>, mask: Option<&Bound<'_, PyAny>>) -> PyResult<()> {
        let (n, nx, kind) = (self.n, self.nx(), self.kind);
        let x0 = float_array(x0, "x0")?;
        let x0 = x0.cast::<PyArrayDyn<f64>>()?;
        let view = x0.try_readonly()?;
        let values = view.as_slice().map_err(|e| errors::input_error(format!("x0: {e}")))?;
        let shape = x0.shape().to_vec();
        let broadcast: Vec<f64>;
        let rows: &[f64] = match shape.as_slice() {
            [r, c] if *r == n && *c == nx => values,
            [c] if *c == nx => {
                broadcast = values.repeat(n);
                &broadcast
            }
            _ => return Err(shape_error("x0", &shape, n, nx, kind, "states")),
        };
        let mask: Option<Vec<bool>> = match mask {
            None => None,
            Some(m) => {
                let flags: Vec<bool> = m
                    .try_iter()?
                    .map(|b| b.and_then(|b| b.is_truthy()))
                    .collect::<PyResult<_>>()
                    .map_err(|_| errors::input_error(format!("mask: expected {n} booleans")))?;
                if flags.len() != n {
                    return Err(errors::input_error(format!(
                        "mask: expected {n} booleans, got {}",
                        flags.len()
                    )));
                }
                Some(flags)
            }
        };
        self.inner.reset(rows, mask.as_deref()).map_err(errors::from_batch)
    }

    /// Advances every vehicle that is not done by `dt` (seconds, or a string such as `"1ms"`) in
    /// `substeps` equal steps, with its input row of `u` (shape (n, nu)) held over the step.
    /// Returns the new states as a new (n, nx) array, or writes them into `out` (a C-contiguous
    /// float64 array of that shape) and returns `out`, allocating nothing.
    #[pyo3(signature = (u, dt, substeps = 1, out = None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        u: &Bound<'py, PyAny>,
        dt: &Bound<'py, PyAny>,
        substeps: usize,
        out: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (n, nx, nu, kind) = (self.n, self.nx(), self.nu(), self.kind);
        let dt = quantity(dt, Some(Dimension::Time), "dt")?;
        let u = float_array(u, "u")?;
        let u = u.cast::<PyArrayDyn<f64>>()?;
        let shape = u.shape();
        let ok = matches!(shape, [r, c] if *r == n && *c == nu)
            || (nu * n == shape.iter().product::<usize>() && shape.len() == 1 && n == 1);
        if !ok {
            return Err(shape_error("u", shape, n, nu, kind, "inputs"));
        }
        // `out` is checked before stepping, so that a bad `out` leaves the batch as it was;
        // without one, the states go into a new array.
        let out = match out {
            Some(out) => {
                let array = out.cast_into::<PyArray2<f64>>().map_err(|_| {
                    errors::input_error(format!("out: expected a float64 array of shape ({n}, {nx})"))
                })?;
                if array.shape() != [n, nx] || !array.is_c_contiguous() {
                    return Err(errors::input_error(format!(
                        "out: expected a C-contiguous float64 array of shape ({n}, {nx}), got shape {:?}",
                        array.shape()
                    )));
                }
                array
            }
            None => PyArray2::zeros(py, [n, nx], false),
        };
        let how = Stepping { method: self.method, substeps, threads: self.threads };
        let view = u.try_readonly()?;
        let values = view.as_slice().map_err(|e| errors::input_error(format!("u: {e}")))?;
        let inner = &mut self.inner;
        match out.try_readwrite() {
            // The step and the copy of the states into `out` with the GIL released once.
            Ok(mut rw) => {
                let states = rw.as_slice_mut().map_err(|e| errors::input_error(format!("out: {e}")))?;
                py.detach(|| inner.step(values, dt, &how).and_then(|()| inner.write_states(states)))
                    .map_err(errors::from_batch)?;
            }
            // `out` shares memory with `u`: its states are written once `u` has been read.
            Err(_) => {
                py.detach(|| inner.step(values, dt, &how)).map_err(errors::from_batch)?;
                drop(view);
                let mut rw = out.try_readwrite()?;
                let states = rw.as_slice_mut().map_err(|e| errors::input_error(format!("out: {e}")))?;
                inner.write_states(states).map_err(errors::from_batch)?;
            }
        }
        Ok(out.into_any())
    }

    /// The states, a new (n, nx) float64 array.
    #[getter]
    fn states<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let states = PyArray2::zeros(py, [self.n, self.nx()], false);
        {
            let mut rw = states.try_readwrite()?;
            let values = rw.as_slice_mut().map_err(|e| errors::input_error(format!("states: {e}")))?;
            self.inner.write_states(values).map_err(errors::from_batch)?;
        }
        Ok(states.into_any())
    }

    /// Which vehicles are done (left the model's domain since their last reset), a new bool array.
    #[getter]
    fn done<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        PyArray1::from_slice(py, self.inner.done())
    }

    /// Number of vehicles.
    fn __len__(&self) -> usize {
        self.n
    }

    /// The model's name.
    #[getter]
    fn model(&self) -> &'static str {
        self.kind.name()
    }

    /// The state names, in model order.
    #[getter]
    fn state_names(&self) -> Vec<&'static str> {
        self.kind.info().states.iter().map(|s| s.name).collect()
    }

    /// The input names, in model order.
    #[getter]
    fn input_names(&self) -> Vec<&'static str> {
        self.kind.info().inputs.iter().map(|s| s.name).collect()
    }

    fn __repr__(&self) -> String {
        format!("Batch(model={:?}, n={})", self.kind.name(), self.n)
    }
}
