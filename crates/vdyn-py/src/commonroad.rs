//! `vdyn.commonroad`: the functions of the `commonroad-vehicle-models` 3.0.2 package
//! (`vehicle_dynamics_ks/kst/st/std/mb`, `init_*`, `parameters_vehicle1..4`) with its
//! signatures, evaluated by vdyn's CommonRoad models in their parity arithmetic and CommonRoad's
//! low-speed behaviour ([`vdyn::models::AnyModel::commonroad`]): the same numbers, bit for bit.
//!
//! A parameter object is either vdyn's own [`VehicleParameters`] (CommonRoad's attribute names,
//! read natively) or the package's (any object with CommonRoad's attributes). Users change
//! attributes between calls, so every call reads the parameters again; for a foreign object it
//! reads only the attributes the called function uses, from the instance `__dict__` where there
//! is one (one hash lookup each, with interned names), else with `getattr`.

use crate::errors;
use numpy::PyArrayMethods;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyList, PyString, PyTuple};
use std::sync::OnceLock;
use vdyn::Vehicle;
use vdyn::models::{AnyModel, ModelKind};

// Which functions read a parameter: one bit per function.
const KS: u8 = 1;
const KST: u8 = 2;
const ST: u8 = 4;
const STD: u8 = 8;
const MB: u8 = 16;
const INIT_STD: u8 = 32;
const INIT_MB: u8 = 64;
const LIMITS: u8 = KS | KST | ST | STD | MB;

/// One CommonRoad parameter: its attribute name, the functions that read it, and where it lives
/// in a [`Vehicle`].
struct Field {
    name: &'static str,
    needs: u8,
    get: fn(&Vehicle) -> Option<f64>,
    set: fn(&mut Vehicle, f64),
}

/// A parameter held directly in the vehicle (`plain!`), in an optional field (`opt!`), or in an
/// optional group (`group!`).
macro_rules! plain {
    ($name:literal, $needs:expr, $($path:ident).+) => {
        Field { name: $name, needs: $needs, get: |v| Some(v.$($path).+), set: |v, x| v.$($path).+ = x }
    };
}
macro_rules! opt {
    ($name:literal, $needs:expr, $($path:ident).+) => {
        Field { name: $name, needs: $needs, get: |v| v.$($path).+, set: |v, x| v.$($path).+ = Some(x) }
    };
}
macro_rules! group {
    ($name:expr, $needs:expr, $group:ident . $field:ident) => {
        Field {
            name: $name,
            needs: $needs,
            get: |v| v.$group.as_ref().map(|g| g.$field),
            set: |v, x| {
                if let Some(g) = v.$group.as_mut() {
                    g.$field = x
                }
            },
        }
    };
}

/// CommonRoad's top-level attributes (`VehicleParameters`), in the package's order.
static TOP: [Field; 38] = [
    plain!("l", 0, body.length),
    plain!("w", 0, body.width),
    opt!("m", ST | STD | MB, mass),
    group!("m_s", MB | INIT_MB, multibody.sprung_mass),
    group!("m_uf", MB | INIT_MB, multibody.unsprung_mass_front),
    group!("m_ur", MB | INIT_MB, multibody.unsprung_mass_rear),
    plain!("a", LIMITS | INIT_MB, cg_to_front_axle),
    plain!("b", LIMITS | INIT_MB, cg_to_rear_axle),
    group!("I_Phi_s", MB, multibody.sprung_roll_inertia),
    group!("I_y_s", MB, multibody.sprung_pitch_inertia),
    opt!("I_z", ST | STD | MB, yaw_inertia),
    group!("I_xz_s", MB, multibody.sprung_xz_inertia),
    group!("K_sf", MB, multibody.suspension_spring_front),
    group!("K_sdf", MB, multibody.suspension_damping_front),
    group!("K_sr", MB, multibody.suspension_spring_rear),
    group!("K_sdr", MB, multibody.suspension_damping_rear),
    opt!("T_f", MB, track_front),
    opt!("T_r", MB, track_rear),
    group!("K_ras", MB, multibody.roll_pin_lateral_stiffness),
    group!("K_tsf", MB, multibody.aux_roll_stiffness_front),
    group!("K_tsr", MB, multibody.aux_roll_stiffness_rear),
    group!("K_rad", MB, multibody.roll_pin_lateral_damping),
    group!("K_zt", MB | INIT_MB, multibody.tire_vertical_stiffness),
    opt!("h_cg", 0, cg_height),
    group!("h_raf", MB, multibody.roll_axis_height_front),
    group!("h_rar", MB, multibody.roll_axis_height_rear),
    group!("h_s", ST | STD | MB, multibody.sprung_cg_height),
    group!("I_uf", MB, multibody.unsprung_roll_inertia_front),
    group!("I_ur", MB, multibody.unsprung_roll_inertia_rear),
    group!("I_y_w", STD | MB, multibody.wheel_spin_inertia),
    group!("K_lt", MB, multibody.tire_lateral_compliance),
    opt!("R_w", STD | MB | INIT_STD | INIT_MB, wheel_radius),
    group!("T_sb", STD | MB, multibody.brake_split_front),
    group!("T_se", STD | MB, multibody.drive_split_front),
    group!("D_f", MB, multibody.roll_steer_front),
    group!("D_r", MB, multibody.roll_steer_rear),
    group!("E_f", MB, multibody.roll_steer_quadratic_front),
    group!("E_r", MB, multibody.roll_steer_quadratic_rear),
];

static STEERING: [Field; 6] = [
    plain!("min", LIMITS, steering.min_angle),
    plain!("max", LIMITS, steering.max_angle),
    plain!("v_min", LIMITS, steering.min_rate),
    plain!("v_max", LIMITS, steering.max_rate),
    opt!("kappa_dot_max", 0, steering.max_curvature_rate),
    opt!("kappa_dot_dot_max", 0, steering.max_curvature_rate_rate),
];

static LONGITUDINAL: [Field; 6] = [
    plain!("v_min", LIMITS, longitudinal.min_speed),
    plain!("v_max", LIMITS, longitudinal.max_speed),
    plain!("v_switch", LIMITS, longitudinal.switch_speed),
    plain!("a_max", LIMITS, longitudinal.max_accel),
    opt!("j_max", 0, longitudinal.max_jerk),
    opt!("j_dot_max", 0, longitudinal.max_jerk_rate),
];

/// The PAC2002 coefficients; `std` and `mb` read them all, `st` only μ = p_dy1 and p_ky1.
macro_rules! tire_fields {
    ($($name:ident $(+ $extra:expr)?),*) => {
        [$(group!(stringify!($name), STD | MB $(| $extra)?, tire.$name)),*]
    };
}
static TIRE: [Field; 32] = tire_fields![
    p_cx1,
    p_dx1,
    p_dx3,
    p_ex1,
    p_kx1,
    p_hx1,
    p_vx1,
    r_bx1,
    r_bx2,
    r_cx1,
    r_ex1,
    r_hx1,
    p_cy1,
    p_dy1 + ST,
    p_dy3,
    p_ey1,
    p_ky1 + ST,
    p_hy1,
    p_hy3,
    p_vy1,
    p_vy3,
    r_by1,
    r_by2,
    r_by3,
    r_cy1,
    r_ey1,
    r_hy1,
    r_vy1,
    r_vy3,
    r_vy4,
    r_vy5,
    r_vy6
];

static TRAILER: [Field; 5] = [
    group!("l", 0, trailer.length),
    group!("w", 0, trailer.width),
    group!("l_hitch", 0, trailer.hitch_length),
    group!("l_total", 0, trailer.total_length),
    group!("l_wb", KST, trailer.wheelbase),
];

/// CommonRoad's nested parameter groups, by attribute name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Group {
    Steering,
    Longitudinal,
    Tire,
    Trailer,
}

const GROUPS: [Group; 4] = [Group::Steering, Group::Longitudinal, Group::Tire, Group::Trailer];

impl Group {
    fn name(self) -> &'static str {
        match self {
            Group::Steering => "steering",
            Group::Longitudinal => "longitudinal",
            Group::Tire => "tire",
            Group::Trailer => "trailer",
        }
    }
    fn class_name(self) -> &'static str {
        match self {
            Group::Steering => "SteeringParameters",
            Group::Longitudinal => "LongitudinalParameters",
            Group::Tire => "TireParameters",
            Group::Trailer => "TrailerParameters",
        }
    }
    fn fields(self) -> &'static [Field] {
        match self {
            Group::Steering => &STEERING,
            Group::Longitudinal => &LONGITUDINAL,
            Group::Tire => &TIRE,
            Group::Trailer => &TRAILER,
        }
    }
    fn index(self) -> usize {
        self as usize
    }
    fn needed_by(self, bit: u8) -> bool {
        self.fields().iter().any(|f| f.needs & bit != 0)
    }
}

/// Interned attribute names, built once: `TOP`'s, then each group's, then the group names.
struct Names {
    top: Vec<Py<PyString>>,
    groups: [Vec<Py<PyString>>; 4],
    group_names: [Py<PyString>; 4],
    dict: Py<PyString>,
}

fn names(py: Python<'_>) -> &Names {
    static NAMES: PyOnceLock<Names> = PyOnceLock::new();
    NAMES.get_or_init(py, || {
        let intern =
            |fields: &[Field]| fields.iter().map(|f| PyString::intern(py, f.name).unbind()).collect();
        Names {
            top: intern(&TOP),
            groups: GROUPS.map(|g| intern(g.fields())),
            group_names: GROUPS.map(|g| PyString::intern(py, g.name()).unbind()),
            dict: PyString::intern(py, "__dict__").unbind(),
        }
    })
}

/// The vehicle every call starts from: every CommonRoad parameter NaN (a parameter the called
/// function does not read stays NaN, and a model that read it would say so in its output),
/// every parameter group present.
fn template() -> PyResult<&'static Vehicle> {
    static TEMPLATE: OnceLock<Option<Vehicle>> = OnceLock::new();
    let template = TEMPLATE.get_or_init(|| {
        // Only the presets' shape is used: every group present, every value replaced.
        let mut v = Vehicle::preset("bmw-320i").ok()?;
        v.trailer = Vehicle::preset("semi-trailer-truck").ok().and_then(|t| t.trailer);
        v.name = String::new();
        v.description = String::new();
        v.source = String::new();
        v.body.cg_to_front = None;
        v.steering.steering_ratio = None;
        for f in TOP.iter().chain(GROUPS.iter().flat_map(|g| g.fields())) {
            (f.set)(&mut v, f64::NAN);
        }
        Some(v)
    });
    template.as_ref().ok_or_else(|| errors::parameter_error("the built-in presets did not load".to_string()))
}

/// A parameter that the function reads is `None`.
fn missing(function: &str, group: Option<Group>, name: &str) -> PyErr {
    let path = match group {
        Some(g) => format!("{}.{name}", g.name()),
        None => name.to_string(),
    };
    errors::parameter_error(format!("{function}: parameter `{path}` is None, expected a number"))
}

fn number(value: &Bound<'_, PyAny>, function: &str, group: Option<Group>, name: &str) -> PyResult<f64> {
    if value.is_none() {
        return Err(missing(function, group, name));
    }
    value.extract::<f64>().map_err(|_| {
        let path = group.map_or(name.to_string(), |g| format!("{}.{name}", g.name()));
        errors::parameter_error(format!(
            "{function}: parameter `{path}` = {} is not a number",
            value.repr().map_or_else(|_| "?".to_string(), |r| r.to_string())
        ))
    })
}

/// Reads attributes from an object: from its instance `__dict__` when the name is there (a
/// dataclass instance, as the package's parameters are), else with `getattr`.
struct Reader<'py> {
    object: Bound<'py, PyAny>,
    dict: Option<Bound<'py, PyDict>>,
}

impl<'py> Reader<'py> {
    fn new(object: Bound<'py, PyAny>, names: &Names) -> Self {
        let dict =
            object.getattr(names.dict.bind(object.py())).ok().and_then(|d| d.cast_into::<PyDict>().ok());
        Reader { object, dict }
    }
    fn get(&self, name: &Bound<'py, PyString>) -> PyResult<Bound<'py, PyAny>> {
        if let Some(dict) = &self.dict
            && let Some(value) = dict.get_item(name)?
        {
            return Ok(value);
        }
        self.object.getattr(name)
    }
}

/// The vehicle described by a parameter object, as far as the function `bit` reads it.
fn vehicle_from(p: &Bound<'_, PyAny>, bit: u8, function: &str) -> PyResult<Vehicle> {
    if let Ok(native) = p.cast::<VehicleParameters>() {
        return native_vehicle(&native.borrow(), p.py(), bit, function);
    }
    let mut v = template()?.clone();
    read_foreign(&mut v, p, bit, function)?;
    Ok(v)
}

/// The vehicle described by vdyn's own parameter object, as far as the function `bit` reads it.
fn native_vehicle(native: &VehicleParameters, py: Python<'_>, bit: u8, function: &str) -> PyResult<Vehicle> {
    let mut v = template()?.clone();
    apply(&mut v, &TOP, &native.top, bit, function, None)?;
    for g in GROUPS {
        if g.needed_by(bit) {
            let group = native.groups[g.index()].bind(py).borrow();
            apply(&mut v, g.fields(), &group.values, bit, function, Some(g))?;
        }
    }
    Ok(v)
}

/// Reads the parameters the function `bit` uses from a foreign object into `v`.
fn read_foreign(v: &mut Vehicle, p: &Bound<'_, PyAny>, bit: u8, function: &str) -> PyResult<()> {
    let py = p.py();
    let names = names(py);
    let reader = Reader::new(p.clone(), names);
    read(v, &TOP, &names.top, &reader, bit, function, None)?;
    for g in GROUPS {
        if g.needed_by(bit) {
            let sub = Reader::new(reader.get(names.group_names[g.index()].bind(py))?, names);
            read(v, g.fields(), &names.groups[g.index()], &sub, bit, function, Some(g))?;
        }
    }
    Ok(())
}

fn apply(
    v: &mut Vehicle,
    fields: &[Field],
    values: &[Option<f64>],
    bit: u8,
    function: &str,
    group: Option<Group>,
) -> PyResult<()> {
    for (f, value) in fields.iter().zip(values) {
        if f.needs & bit != 0 {
            match value {
                Some(x) => (f.set)(v, *x),
                None => return Err(missing(function, group, f.name)),
            }
        }
    }
    Ok(())
}

fn read(
    v: &mut Vehicle,
    fields: &[Field],
    names: &[Py<PyString>],
    reader: &Reader<'_>,
    bit: u8,
    function: &str,
    group: Option<Group>,
) -> PyResult<()> {
    for (f, name) in fields.iter().zip(names) {
        if f.needs & bit != 0 {
            let value = reader.get(name.bind(reader.object.py()))?;
            (f.set)(v, number(&value, function, group, f.name)?);
        }
    }
    Ok(())
}

/// Reads `n` numbers from a list, tuple, 1-D array or other sequence into `out`. Like the
/// package, a longer sequence is accepted and only its first `n` values are read.
fn read_vector(
    obj: &Bound<'_, PyAny>,
    n: usize,
    out: &mut [f64],
    function: &str,
    what: &str,
    signals: &[vdyn::models::Channel],
) -> PyResult<()> {
    // The names are joined only for the message.
    let too_short = |len: usize| {
        let names = signal_names(signals);
        errors::model_error(format!("{function}: `{what}` has {len} values, expected {n} ({names})"))
    };
    let Some(out) = out.get_mut(..n) else { return Err(too_short(0)) };
    if let Ok(list) = obj.cast::<PyList>() {
        if list.len() < n {
            return Err(too_short(list.len()));
        }
        for (i, o) in out.iter_mut().enumerate() {
            *o = list.get_item(i)?.extract::<f64>()?;
        }
    } else if let Ok(tuple) = obj.cast::<PyTuple>() {
        if tuple.len() < n {
            return Err(too_short(tuple.len()));
        }
        for (i, o) in out.iter_mut().enumerate() {
            *o = tuple.get_item(i)?.extract::<f64>()?;
        }
    } else if let Ok(array) = obj.cast::<numpy::PyArray1<f64>>()
        && let Ok(view) = array.try_readonly()
        && let Ok(slice) = view.as_slice()
    {
        let values = slice.get(..n).ok_or_else(|| too_short(slice.len()))?;
        out.copy_from_slice(values);
    } else {
        let len = obj.len()?;
        if len < n {
            return Err(too_short(len));
        }
        for (i, o) in out.iter_mut().enumerate() {
            *o = obj.get_item(i)?.extract::<f64>()?;
        }
    }
    Ok(())
}

fn signal_names(signals: &[vdyn::models::Channel]) -> String {
    signals.iter().map(|s| s.name).collect::<Vec<_>>().join(", ")
}

/// One CommonRoad right-hand side: parameters read, model built with CommonRoad's behaviour,
/// f(x, u) returned as a list of floats (the package's return type).
fn dynamics<'py>(
    kind: ModelKind,
    bit: u8,
    function: &str,
    x: &Bound<'py, PyAny>,
    u: &Bound<'py, PyAny>,
    p: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyList>> {
    let info = kind.info();
    let (nx, nu) = (info.states.len(), info.inputs.len());
    let mut xs = [0.0; 32];
    let mut us = [0.0; 8];
    read_vector(x, nx, &mut xs, function, "x", info.states)?;
    read_vector(u, nu, &mut us, function, "u_init", info.inputs)?;
    let mut f = [0.0; 32];
    let (xs, us, f) = (&xs[..nx], &us[..nu], &mut f[..nx]);
    with_model(kind, bit, function, p, |model| model.derivative_into(xs, us, f).map_err(errors::from_model))?;
    PyList::new(x.py(), f.iter())
}

/// The slot of a right-hand side's model in the caches.
fn slot(bit: u8) -> usize {
    match bit {
        KS => 0,
        KST => 1,
        ST => 2,
        STD => 3,
        _ => 4,
    }
}

/// A model built from a `VehicleParameters` object, with the versions of the object and its
/// groups it was built from.
struct Cached {
    versions: [u64; 5],
    model: AnyModel,
}

thread_local! {
    /// Per right-hand side, a vehicle that only that function's parameters are ever written
    /// into (the others stay NaN, as in [`template`]), so that a call reading a foreign
    /// parameter object copies no vehicle.
    static SCRATCH: std::cell::RefCell<[Option<Vehicle>; 5]> = const { std::cell::RefCell::new([None, None, None, None, None]) };
}

/// Calls `f` with the CommonRoad model of `kind` for the parameters `p`, as far as the function
/// `bit` reads them. vdyn's own `VehicleParameters` keep the model built for their current
/// values (rebuilt when an attribute of the object or of one of its groups has been set since);
/// a foreign object is read again on every call, into a vehicle kept for the function.
fn with_model<T>(
    kind: ModelKind,
    bit: u8,
    function: &str,
    p: &Bound<'_, PyAny>,
    f: impl FnOnce(&AnyModel) -> PyResult<T>,
) -> PyResult<T> {
    let py = p.py();
    if let Ok(native) = p.cast::<VehicleParameters>() {
        if let Ok(mut params) = native.try_borrow_mut() {
            let mut versions = [params.version, 0, 0, 0, 0];
            for g in GROUPS {
                versions[1 + g.index()] = params.groups[g.index()].bind(py).borrow().version;
            }
            let i = slot(bit);
            if !matches!(&params.cache[i], Some(c) if c.versions == versions) {
                let vehicle = native_vehicle(&params, py, bit, function)?;
                let model = AnyModel::commonroad(kind, &vehicle).map_err(errors::from_model)?;
                params.cache[i] = Some(Cached { versions, model });
            }
            if let Some(c) = &params.cache[i] {
                return f(&c.model);
            }
        }
        let vehicle = vehicle_from(p, bit, function)?;
        return f(&AnyModel::commonroad(kind, &vehicle).map_err(errors::from_model)?);
    }
    // A foreign object: its attributes into the function's own vehicle, in place (a fresh copy
    // of the template when that is in use, by a call made from inside an attribute read).
    let model = SCRATCH.with(|s| match s.try_borrow_mut() {
        Ok(mut slots) => {
            let vehicle = match &mut slots[slot(bit)] {
                Some(v) => v,
                empty => empty.insert(template()?.clone()),
            };
            read_foreign(vehicle, p, bit, function)?;
            AnyModel::commonroad(kind, vehicle).map_err(errors::from_model)
        }
        Err(_) => {
            let mut vehicle = template()?.clone();
            read_foreign(&mut vehicle, p, bit, function)?;
            AnyModel::commonroad(kind, &vehicle).map_err(errors::from_model)
        }
    })?;
    f(&model)
}

/// The single-track model's right-hand side (CommonRoad `vehicle_dynamics_st`): reference
/// point the CG; x = [x, y, δ, v, ψ, ψ̇, β] (m, m, rad, m/s, rad, rad/s, rad; earth x east, y
/// north, angles positive counter-clockwise/left), u = [steering rate rad/s, acceleration m/s²].
#[pyfunction]
#[pyo3(signature = (x, uInit, p))]
#[allow(non_snake_case)]
pub fn vehicle_dynamics_st<'py>(
    x: &Bound<'py, PyAny>,
    uInit: &Bound<'py, PyAny>,
    p: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyList>> {
    dynamics(ModelKind::St, ST, "vehicle_dynamics_st", x, uInit, p)
}

/// The kinematic single-track model (CommonRoad `vehicle_dynamics_ks`): reference point the rear
/// axle; x = [x, y, δ, v, ψ], u = [steering rate rad/s, acceleration m/s²].
#[pyfunction]
pub fn vehicle_dynamics_ks<'py>(
    x: &Bound<'py, PyAny>,
    u_init: &Bound<'py, PyAny>,
    p: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyList>> {
    dynamics(ModelKind::Ks, KS, "vehicle_dynamics_ks", x, u_init, p)
}

/// The kinematic single-track model with an on-axle trailer (CommonRoad `vehicle_dynamics_kst`):
/// x = [x, y, δ, v, ψ, hitch angle α (trailer heading minus tractor heading, rad)].
#[pyfunction]
pub fn vehicle_dynamics_kst<'py>(
    x: &Bound<'py, PyAny>,
    u_init: &Bound<'py, PyAny>,
    p: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyList>> {
    dynamics(ModelKind::Kst, KST, "vehicle_dynamics_kst", x, u_init, p)
}

/// The single-track drift model with PAC2002 tires (CommonRoad `vehicle_dynamics_std`, the 3.0.2
/// version): x = [x, y, δ, v, ψ, ψ̇, β, ω_f, ω_r] (wheel spin rates rad/s).
#[pyfunction]
pub fn vehicle_dynamics_std<'py>(
    x: &Bound<'py, PyAny>,
    u_init: &Bound<'py, PyAny>,
    p: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyList>> {
    dynamics(ModelKind::Std, STD, "vehicle_dynamics_std", x, u_init, p)
}

/// The multi-body model (CommonRoad `vehicle_dynamics_mb`), 29 states in CommonRoad's order.
#[pyfunction]
#[pyo3(signature = (x, uInit, p))]
#[allow(non_snake_case)]
pub fn vehicle_dynamics_mb<'py>(
    x: &Bound<'py, PyAny>,
    uInit: &Bound<'py, PyAny>,
    p: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyList>> {
    dynamics(ModelKind::Mb, MB, "vehicle_dynamics_mb", x, uInit, p)
}

fn core_state(init_state: &Bound<'_, PyAny>, n: usize, function: &str) -> PyResult<[f64; 7]> {
    let mut core = [0.0; 7];
    read_vector(init_state, n, &mut core, function, "init_state", &crate::convert::CORE)?;
    Ok(core)
}

fn init_with(
    kind: ModelKind,
    bit: u8,
    function: &str,
    init_state: &Bound<'_, PyAny>,
    p: Option<&Bound<'_, PyAny>>,
) -> PyResult<Vec<f64>> {
    let core = core_state(init_state, 7, function)?;
    let vehicle = match p {
        Some(p) => vehicle_from(p, bit, function)?,
        None => template()?.clone(),
    };
    let model = AnyModel::commonroad(kind, &vehicle).map_err(errors::from_model)?;
    model.init(&core).map_err(errors::from_model)
}

/// CommonRoad `init_ks(init_state)`: [x, y, δ, v, ψ] from the first five core values (copied
/// as they are: the reference point is not moved from the CG to the rear axle).
#[pyfunction]
pub fn init_ks(init_state: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let core = core_state(init_state, 5, "init_ks")?;
    Ok(core[..5].to_vec())
}

/// CommonRoad `init_kst(init_state, alpha0)`: the first five core values, then the hitch angle
/// α₀ [rad].
#[pyfunction]
pub fn init_kst(init_state: &Bound<'_, PyAny>, alpha0: f64) -> PyResult<Vec<f64>> {
    let core = core_state(init_state, 5, "init_kst")?;
    let mut x = core[..5].to_vec();
    x.push(alpha0);
    Ok(x)
}

/// CommonRoad `init_std(init_state, p)`: the seven core values, then the front and rear wheel
/// spin rates of free rolling, v cos β cos δ / R_w and v cos β / R_w [rad/s].
#[pyfunction]
pub fn init_std(init_state: &Bound<'_, PyAny>, p: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    init_with(ModelKind::Std, INIT_STD, "init_std", init_state, Some(p))
}

/// CommonRoad `init_mb(init_state, p)`: the 29-state multi-body initial state (static
/// suspension deflections, free-rolling wheels).
#[pyfunction]
pub fn init_mb(init_state: &Bound<'_, PyAny>, p: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    init_with(ModelKind::Mb, INIT_MB, "init_mb", init_state, Some(p))
}

/// A group of CommonRoad parameters (`p.steering`, `p.longitudinal`, `p.tire`, `p.trailer`):
/// attributes named as in the package, SI values or None. Shared with the parameter object that
/// holds it, so `p.steering.max = 0.9` changes what the next call reads.
#[pyclass(module = "vdyn.commonroad", name = "ParameterGroup")]
pub struct ParameterGroup {
    group: Group,
    values: Vec<Option<f64>>,
    /// Counts the attributes set, so that a model cached from these values can tell.
    version: u64,
}

fn field_index(fields: &[Field], name: &str) -> Option<usize> {
    fields.iter().position(|f| f.name == name)
}

fn set_value(slot: &mut Option<f64>, value: &Bound<'_, PyAny>, path: &str) -> PyResult<()> {
    *slot =
        if value.is_none() {
            None
        } else {
            Some(value.extract::<f64>().map_err(|_| {
                errors::parameter_error(format!("parameter `{path}`: expected a number or None"))
            })?)
        };
    Ok(())
}

fn repr_fields(fields: &[Field], values: &[Option<f64>]) -> String {
    fields
        .iter()
        .zip(values)
        .map(|(f, v)| match v {
            Some(x) => format!("{}={x:?}", f.name),
            None => format!("{}=None", f.name),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

#[pymethods]
impl ParameterGroup {
    fn __getattr__(&self, name: &str) -> PyResult<Option<f64>> {
        match field_index(self.group.fields(), name) {
            Some(i) => Ok(self.values.get(i).copied().flatten()),
            None => Err(pyo3::exceptions::PyAttributeError::new_err(format!(
                "'{}' has no parameter '{name}'",
                self.group.class_name()
            ))),
        }
    }

    fn __setattr__(&mut self, name: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let path = format!("{}.{name}", self.group.name());
        self.version += 1;
        match field_index(self.group.fields(), name).and_then(|i| self.values.get_mut(i)) {
            Some(slot) => set_value(slot, value, &path),
            None => Err(pyo3::exceptions::PyAttributeError::new_err(format!(
                "'{}' has no parameter '{name}'",
                self.group.class_name()
            ))),
        }
    }

    fn __dir__(&self) -> Vec<&'static str> {
        self.group.fields().iter().map(|f| f.name).collect()
    }

    fn __repr__(&self) -> String {
        format!("{}({})", self.group.class_name(), repr_fields(self.group.fields(), &self.values))
    }
}

/// CommonRoad's vehicle parameters (`VehicleParameters` of the package), attribute for
/// attribute: `a`, `b`, `m`, `I_z`, `h_s`, …, and the groups `steering`, `longitudinal`, `tire`,
/// `trailer`. SI units as in the package (m, kg, kg·m², N/m, rad, …). `VehicleParameters()` has
/// every value None, like the package's; `parameters_vehicle1()`..`4()` fill them.
#[pyclass(module = "vdyn.commonroad", name = "VehicleParameters")]
pub struct VehicleParameters {
    top: Vec<Option<f64>>,
    groups: [Py<ParameterGroup>; 4],
    /// Counts the attributes set (a group replaced too).
    version: u64,
    /// Per right-hand side (ks, kst, st, std, mb), the model built from these values.
    cache: [Option<Cached>; 5],
}

impl VehicleParameters {
    fn from_vehicle(py: Python<'_>, v: Option<&Vehicle>) -> PyResult<Self> {
        let values = |fields: &[Field]| fields.iter().map(|f| v.and_then(|v| (f.get)(v))).collect::<Vec<_>>();
        let mut groups = Vec::with_capacity(4);
        for g in GROUPS {
            groups.push(Py::new(py, ParameterGroup { group: g, values: values(g.fields()), version: 0 })?);
        }
        let groups: [Py<ParameterGroup>; 4] =
            groups.try_into().map_err(|_| errors::parameter_error("internal: four groups".to_string()))?;
        Ok(VehicleParameters { top: values(&TOP), groups, version: 0, cache: Default::default() })
    }
}

#[pymethods]
impl VehicleParameters {
    #[new]
    fn new(py: Python<'_>) -> PyResult<Self> {
        VehicleParameters::from_vehicle(py, None)
    }

    fn __getattr__(&self, py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
        if let Some(g) = GROUPS.iter().find(|g| g.name() == name) {
            return Ok(self.groups[g.index()].clone_ref(py).into_any());
        }
        match field_index(&TOP, name) {
            Some(i) => Ok(self.top.get(i).copied().flatten().into_pyobject(py)?.unbind()),
            None => Err(pyo3::exceptions::PyAttributeError::new_err(format!(
                "'VehicleParameters' has no parameter '{name}'"
            ))),
        }
    }

    fn __setattr__(&mut self, name: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        self.version += 1;
        if let Some(g) = GROUPS.iter().find(|g| g.name() == name) {
            let group = value.cast::<ParameterGroup>().map_err(|_| {
                errors::parameter_error(format!("parameter group `{name}`: expected a {}", g.class_name()))
            })?;
            if group.borrow().group != *g {
                return Err(errors::parameter_error(format!(
                    "parameter group `{name}`: expected a {}, got a {}",
                    g.class_name(),
                    group.borrow().group.class_name()
                )));
            }
            self.groups[g.index()] = group.clone().unbind();
            return Ok(());
        }
        match field_index(&TOP, name).and_then(|i| self.top.get_mut(i)) {
            Some(slot) => set_value(slot, value, name),
            None => Err(pyo3::exceptions::PyAttributeError::new_err(format!(
                "'VehicleParameters' has no parameter '{name}'"
            ))),
        }
    }

    fn __dir__(&self) -> Vec<&'static str> {
        TOP.iter().map(|f| f.name).chain(GROUPS.iter().map(|g| g.name())).collect()
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let groups: Vec<String> = GROUPS
            .iter()
            .map(|g| format!("{}={}", g.name(), self.groups[g.index()].bind(py).borrow().__repr__()))
            .collect();
        format!("VehicleParameters({}, {})", repr_fields(&TOP, &self.top), groups.join(", "))
    }
}

fn preset_parameters(py: Python<'_>, preset: &str) -> PyResult<VehicleParameters> {
    let v = Vehicle::preset(preset).map_err(errors::from_vehicle)?;
    VehicleParameters::from_vehicle(py, Some(&v))
}

/// CommonRoad vehicle 1 (Ford Escort), vdyn preset `ford-escort`.
#[pyfunction]
pub fn parameters_vehicle1(py: Python<'_>) -> PyResult<VehicleParameters> {
    preset_parameters(py, "ford-escort")
}

/// CommonRoad vehicle 2 (BMW 320i), vdyn preset `bmw-320i`.
#[pyfunction]
pub fn parameters_vehicle2(py: Python<'_>) -> PyResult<VehicleParameters> {
    preset_parameters(py, "bmw-320i")
}

/// CommonRoad vehicle 3 (VW Vanagon), vdyn preset `vw-vanagon`.
#[pyfunction]
pub fn parameters_vehicle3(py: Python<'_>) -> PyResult<VehicleParameters> {
    preset_parameters(py, "vw-vanagon")
}

/// CommonRoad vehicle 4 (semi-trailer truck), vdyn preset `semi-trailer-truck`.
#[pyfunction]
pub fn parameters_vehicle4(py: Python<'_>) -> PyResult<VehicleParameters> {
    preset_parameters(py, "semi-trailer-truck")
}

/// A vdyn [`Vehicle`] from CommonRoad parameters: every parameter the object holds (a None is
/// an absent optional value; a group with a None in it, such as the trailer of a car, is absent),
/// for `vdyn.Vehicle.from_commonroad`. The caller validates the result.
pub fn vehicle_from_parameters(p: &Bound<'_, PyAny>) -> PyResult<Vehicle> {
    let py = p.py();
    let mut v = template()?.clone();
    let lenient =
        |v: &mut Vehicle, fields: &[Field], value: &dyn Fn(usize, &Field) -> PyResult<Option<f64>>| {
            for (i, f) in fields.iter().enumerate() {
                if let Some(x) = value(i, f)? {
                    (f.set)(v, x);
                }
            }
            Ok::<(), PyErr>(())
        };
    if let Ok(native) = p.cast::<VehicleParameters>() {
        let native = native.borrow();
        lenient(&mut v, &TOP, &|i, _| Ok(native.top.get(i).copied().flatten()))?;
        for g in GROUPS {
            let group = native.groups[g.index()].bind(py).borrow();
            lenient(&mut v, g.fields(), &|i, _| Ok(group.values.get(i).copied().flatten()))?;
        }
    } else {
        let names = names(py);
        let reader = Reader::new(p.clone(), names);
        let read_optional = |r: &Reader<'_>, name: &Py<PyString>, group: Option<Group>, field: &Field| {
            let value = r.get(name.bind(py))?;
            if value.is_none() {
                Ok(None)
            } else {
                number(&value, "Vehicle.from_commonroad", group, field.name).map(Some)
            }
        };
        lenient(&mut v, &TOP, &|i, f| read_optional(&reader, &names.top[i], None, f))?;
        for g in GROUPS {
            let sub = Reader::new(reader.get(names.group_names[g.index()].bind(py))?, names);
            let group_names = &names.groups[g.index()];
            lenient(&mut v, g.fields(), &|i, f| read_optional(&sub, &group_names[i], Some(g), f))?;
        }
    }
    // What stayed NaN was None: an absent optional value, or an absent group.
    for value in [
        &mut v.mass,
        &mut v.cg_height,
        &mut v.track_front,
        &mut v.track_rear,
        &mut v.wheel_radius,
        &mut v.yaw_inertia,
        &mut v.steering.max_curvature_rate,
        &mut v.steering.max_curvature_rate_rate,
        &mut v.longitudinal.max_jerk,
        &mut v.longitudinal.max_jerk_rate,
    ] {
        if value.is_some_and(f64::is_nan) {
            *value = None;
        }
    }
    if v.multibody.as_ref().is_some_and(has_nan) {
        v.multibody = None;
    }
    if v.tire.as_ref().is_some_and(has_nan) {
        v.tire = None;
    }
    if v.trailer.as_ref().is_some_and(has_nan) {
        v.trailer = None;
    }
    Ok(v)
}

/// Whether a parameter group holds a NaN (a value that was not given).
fn has_nan<T: serde::Serialize>(group: &T) -> bool {
    match toml::Value::try_from(group) {
        Ok(toml::Value::Table(t)) => t.values().any(|v| v.as_float().is_some_and(f64::is_nan)),
        _ => true,
    }
}

/// Registers the submodule's functions and classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<VehicleParameters>()?;
    m.add_class::<ParameterGroup>()?;
    m.add_function(wrap_pyfunction!(vehicle_dynamics_ks, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle_dynamics_kst, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle_dynamics_st, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle_dynamics_std, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle_dynamics_mb, m)?)?;
    m.add_function(wrap_pyfunction!(init_ks, m)?)?;
    m.add_function(wrap_pyfunction!(init_kst, m)?)?;
    m.add_function(wrap_pyfunction!(init_std, m)?)?;
    m.add_function(wrap_pyfunction!(init_mb, m)?)?;
    m.add_function(wrap_pyfunction!(parameters_vehicle1, m)?)?;
    m.add_function(wrap_pyfunction!(parameters_vehicle2, m)?)?;
    m.add_function(wrap_pyfunction!(parameters_vehicle3, m)?)?;
    m.add_function(wrap_pyfunction!(parameters_vehicle4, m)?)?;
    Ok(())
}
