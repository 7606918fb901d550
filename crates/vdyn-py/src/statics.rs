//! Quasi-static analyses: `vdyn.loads` and `vdyn.limits` (the library's [`vdyn::statics`]),
//! returning `vdyn.Result`s with the fields of `vdyn loads --json` and `vdyn limits --json`.

use crate::errors;
use crate::sim::to_python_via_json;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyString;
use vdyn::UnitContext;
use vdyn::statics::{
    AxleLoadCase, Grade, LimitCase, LimitLoads, StaticsError, WheelLoadCase, axle_loads, limits as limits_of,
    wheel_loads,
};
use vdyn::units::{Dimension, parse_quantity};

/// `value` (an SI number or a string with a unit of `dim`, `g` read with `units`), or an error
/// naming the argument `what`, the value and what was expected.
pub fn quantity_in(
    value: &Bound<'_, PyAny>,
    dim: Dimension,
    what: &str,
    units: &UnitContext,
) -> PyResult<f64> {
    if let Ok(text) = value.cast::<PyString>() {
        let text = text.to_cow()?;
        return parse_quantity(&text, dim, units)
            .map_err(|e| errors::new(errors::Kind::Unit, format!("{what}: {e}")));
    }
    let v = value.extract::<f64>().map_err(|_| {
        let shown = value.repr().map_or_else(|_| "?".to_string(), |r| r.to_string());
        errors::input_error(format!("{what}: {shown} is not a number or a string with a unit"))
    })?;
    if !v.is_finite() {
        return Err(errors::input_error(format!("{what}: {v} is not finite, expected a number")));
    }
    Ok(v)
}

/// An optional quantity.
pub fn optional(
    value: Option<&Bound<'_, PyAny>>,
    dim: Dimension,
    what: &str,
    units: &UnitContext,
) -> PyResult<Option<f64>> {
    value.filter(|v| !v.is_none()).map(|v| quantity_in(v, dim, what, units)).transpose()
}

/// The unit context of a `gravity` argument (default standard gravity).
pub fn gravity_units(gravity: Option<&Bound<'_, PyAny>>) -> PyResult<UnitContext> {
    let default = UnitContext::default();
    let Some(g) = optional(gravity, Dimension::Acceleration, "gravity", &default)? else {
        return Ok(default);
    };
    UnitContext::new(g).map_err(|e| errors::input_error(format!("gravity: {e}")))
}

/// A grade within ±90°, as the command-line tool's `--grade`.
fn grade_of(value: Option<&Bound<'_, PyAny>>, small_angle: bool, units: &UnitContext) -> PyResult<Grade> {
    let angle = optional(value, Dimension::Angle, "grade", units)?.unwrap_or(0.0);
    if angle.abs() >= std::f64::consts::FRAC_PI_2 {
        return Err(errors::input_error(format!(
            "grade: {angle} rad ({} deg) is outside -90 deg..90 deg (a number is in radians; write \"6%\" or \"3deg\")",
            angle.to_degrees()
        )));
    }
    Ok(if small_angle { Grade::small_angle(angle) } else { Grade::exact(angle) })
}

/// A library result as a `vdyn.Result` (a dict with attribute access, nested too).
pub fn result<'py, T: serde::Serialize>(
    py: Python<'py>,
    value: &T,
    what: &str,
) -> PyResult<Bound<'py, PyAny>> {
    static WRAP: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
    let obj = to_python_via_json(py, value, what)?;
    let wrap =
        WRAP.get_or_try_init(py, || Ok::<_, PyErr>(py.import("vdyn._result")?.getattr("wrap")?.unbind()))?;
    wrap.bind(py).call1((obj,))
}

fn from_statics(what: &str, e: StaticsError) -> PyErr {
    errors::input_error(format!("{what}: {e}"))
}

/// The vehicle quantities an analysis reads: the vehicle's (a `Vehicle` or a preset name), each
/// replaced by the argument of the same name when given.
pub struct Basics {
    pub name: String,
    pub mass: Option<f64>,
    pub cg_height: Option<f64>,
    pub cg_to_front_axle: f64,
    pub cg_to_rear_axle: f64,
    /// The vehicle, when one was given.
    pub vehicle: Option<vdyn::Vehicle>,
}

#[allow(clippy::too_many_arguments, reason = "the analyses' vehicle arguments, each optional")]
pub fn basics(
    vehicle: Option<&Bound<'_, PyAny>>,
    mass: Option<&Bound<'_, PyAny>>,
    cg_height: Option<&Bound<'_, PyAny>>,
    cg_to_front_axle: Option<&Bound<'_, PyAny>>,
    cg_to_rear_axle: Option<&Bound<'_, PyAny>>,
    units: &UnitContext,
) -> PyResult<Basics> {
    let v = vehicle.filter(|v| !v.is_none()).map(crate::vehicle::resolve).transpose()?;
    let positive = |value, dim, what: &str| -> PyResult<Option<f64>> {
        let x = optional(value, dim, what, units)?;
        if let Some(x) = x
            && x <= 0.0
        {
            return Err(errors::input_error(format!("{what}: {x} must be positive")));
        }
        Ok(x)
    };
    let mass = positive(mass, Dimension::Mass, "mass")?.or(v.as_ref().and_then(|v| v.mass));
    let a = positive(cg_to_front_axle, Dimension::Length, "cg_to_front_axle")?;
    let b = positive(cg_to_rear_axle, Dimension::Length, "cg_to_rear_axle")?;
    let h = optional(cg_height, Dimension::Length, "cg_height", units)?;
    if let Some(h) = h
        && h < 0.0
    {
        return Err(errors::input_error(format!(
            "cg_height: {h} m is below the ground, expected a height ≥ 0"
        )));
    }
    let (a, b) = match (a, b, &v) {
        (Some(a), Some(b), _) => (a, b),
        (a, b, Some(v)) => (a.unwrap_or(v.cg_to_front_axle), b.unwrap_or(v.cg_to_rear_axle)),
        _ => {
            return Err(errors::input_error(
                "vehicle: the CG position is not fixed: give a vehicle, or both cg_to_front_axle and cg_to_rear_axle"
                    .to_string(),
            ));
        }
    };
    Ok(Basics {
        name: v.as_ref().map_or_else(|| "custom".to_string(), |v| v.name.clone()),
        mass,
        cg_height: h.or(v.as_ref().and_then(|v| v.cg_height)),
        cg_to_front_axle: a,
        cg_to_rear_axle: b,
        vehicle: v,
    })
}

impl Basics {
    fn require_mass(&self) -> PyResult<f64> {
        self.mass.ok_or_else(|| {
            errors::input_error(format!(
                "mass: vehicle `{}` has no mass, give mass= (or add `mass` to its vehicle file)",
                self.name
            ))
        })
    }
}

/// The keyword arguments `loads` and `limits` share: the vehicle and its CG, the grade, the drag
/// and hitch loads, and gravity, as Python passed them.
struct Shared<'a, 'py> {
    vehicle: Option<&'a Bound<'py, PyAny>>,
    mass: Option<&'a Bound<'py, PyAny>>,
    cg_height: Option<&'a Bound<'py, PyAny>>,
    cg_to_front_axle: Option<&'a Bound<'py, PyAny>>,
    cg_to_rear_axle: Option<&'a Bound<'py, PyAny>>,
    grade: Option<&'a Bound<'py, PyAny>>,
    small_angle: bool,
    drag: Option<&'a Bound<'py, PyAny>>,
    drag_height: Option<&'a Bound<'py, PyAny>>,
    hitch_x: Option<&'a Bound<'py, PyAny>>,
    hitch_z: Option<&'a Bound<'py, PyAny>>,
    hitch_height: Option<&'a Bound<'py, PyAny>>,
    hitch_behind_rear: Option<&'a Bound<'py, PyAny>>,
    gravity: Option<&'a Bound<'py, PyAny>>,
}

/// Defines the `#[pyfunction]` `NAME` whose keyword arguments are its own (`name: Type` or
/// `name: Type = default`) and then the [`Shared`] ones, and which calls
/// `IMPL(py, shared, own arguments…)`: the one place the shared keywords and their defaults are
/// written.
macro_rules! with_shared_keywords {
    (
        $(#[$attr:meta])*
        pub fn $name:ident($($own:ident: $ty:ty $(= $default:expr)?),* $(,)?) => $imp:ident;
    ) => {
        $(#[$attr])*
        #[pyfunction]
        #[pyo3(signature = (
            vehicle = None, *, $($own $(= $default)?,)* mass = None, cg_height = None,
            cg_to_front_axle = None, cg_to_rear_axle = None, grade = None, small_angle = false,
            drag = None, drag_height = None, hitch_x = None, hitch_z = None, hitch_height = None,
            hitch_behind_rear = None, gravity = None
        ))]
        #[allow(clippy::too_many_arguments, reason = "Python's keyword arguments, one parameter each")]
        pub fn $name<'py>(
            py: Python<'py>,
            vehicle: Option<&Bound<'py, PyAny>>,
            $($own: $ty,)*
            mass: Option<&Bound<'py, PyAny>>,
            cg_height: Option<&Bound<'py, PyAny>>,
            cg_to_front_axle: Option<&Bound<'py, PyAny>>,
            cg_to_rear_axle: Option<&Bound<'py, PyAny>>,
            grade: Option<&Bound<'py, PyAny>>,
            small_angle: bool,
            drag: Option<&Bound<'py, PyAny>>,
            drag_height: Option<&Bound<'py, PyAny>>,
            hitch_x: Option<&Bound<'py, PyAny>>,
            hitch_z: Option<&Bound<'py, PyAny>>,
            hitch_height: Option<&Bound<'py, PyAny>>,
            hitch_behind_rear: Option<&Bound<'py, PyAny>>,
            gravity: Option<&Bound<'py, PyAny>>,
        ) -> PyResult<Bound<'py, PyAny>> {
            let shared = Shared {
                vehicle,
                mass,
                cg_height,
                cg_to_front_axle,
                cg_to_rear_axle,
                grade,
                small_angle,
                drag,
                drag_height,
                hitch_x,
                hitch_z,
                hitch_height,
                hitch_behind_rear,
                gravity,
            };
            $imp(py, shared, $($own),*)
        }
    };
}

with_shared_keywords! {
/// Axle loads of a two-axle vehicle (Gillespie eq. 2-3, 2-4), or static loads on three or more
/// wheels: the fields of `vdyn loads --json`.
///
/// Two axles: `vehicle` (a `Vehicle` or a preset name; `mass`, `cg_height`, `cg_to_front_axle`
/// b, `cg_to_rear_axle` c replace its values, or give all of them without a vehicle); `grade`
/// θ uphill positive (`"6%"` is rise/run, `"3deg"`; a number is radians), `small_angle` for
/// sin θ ≈ θ, cos θ ≈ 1; `ax` forward positive, braking negative (`"-0.5g"`); `drag` D_A
/// rearward positive at `drag_height` h_a; `hitch_x` R_hx rearward positive at `hitch_height`
/// h_h, `hitch_z` R_hz downward positive `hitch_behind_rear` d_h behind the rear axle.
/// Fields: `front_axle_n`, `rear_axle_n`, `static_front_axle_n` (W c/L),
/// `static_rear_axle_n` (W b/L), `load_transfer_to_front_n`, `load_transfer_to_rear_n`,
/// `front_fraction`, `tractive_force_n`, `weight_n`, `lift_off` (axles needing a negative load).
///
/// Wheels: `wheels=[(x, y), ...]` contact positions from the CG [m] (SAE: x forward, y right),
/// three or more, with `mass` or a vehicle's mass, on the `grade` with `ax`, a lateral
/// acceleration `ay` (+ right) and `drag` at `drag_height` (then `cg_height` is needed; no hitch
/// loads). Four or more assume a rigid body on equal-stiffness supports. Fields: those of
/// `vdyn loads --wheel ... --json`: `wheel_loads_n` (in the order given),
/// `statically_determinate`, `law`, `lift_off` (indices, 0-based), `tips`, `resultant_x_m`,
/// `resultant_y_m`, `tip_accel_g`, `tip_lateral_accel_g`, `tip_grade_deg`, ...
    pub fn loads(
        ax: Option<&Bound<'py, PyAny>> = None,
        ay: Option<&Bound<'py, PyAny>> = None,
        wheels: Option<&Bound<'py, PyAny>> = None,
    ) => loads_with;
}

/// [`loads`] with its shared keywords gathered in `k`.
fn loads_with<'py>(
    py: Python<'py>,
    k: Shared<'_, 'py>,
    ax: Option<&Bound<'py, PyAny>>,
    ay: Option<&Bound<'py, PyAny>>,
    wheels: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let units = gravity_units(k.gravity)?;
    let given = |v: Option<&Bound<'py, PyAny>>| v.is_some_and(|v| !v.is_none());
    if let Some(w) = wheels.filter(|w| !w.is_none()) {
        let hitch = [
            ("hitch_x", given(k.hitch_x)),
            ("hitch_z", given(k.hitch_z)),
            ("hitch_height", given(k.hitch_height)),
            ("hitch_behind_rear", given(k.hitch_behind_rear)),
        ];
        if let Some((name, _)) = hitch.iter().find(|(_, g)| *g) {
            return Err(errors::input_error(format!(
                "{name}: hitch loads do not apply with wheels= (the two-axle loads take them)"
            )));
        }
        let mut positions = Vec::new();
        for (i, item) in w.try_iter().map_err(|_| wheels_error(w))?.enumerate() {
            let item = item?;
            if item.is_instance_of::<PyString>() || item.len().ok() != Some(2) {
                return Err(wheels_error(w));
            }
            let x = quantity_in(&item.get_item(0)?, Dimension::Length, &format!("wheels[{i}] x"), &units)?;
            let y = quantity_in(&item.get_item(1)?, Dimension::Length, &format!("wheels[{i}] y"), &units)?;
            positions.push((x, y));
        }
        if positions.len() < 3 {
            return Err(errors::input_error(format!(
                "wheels: give three or more wheel positions (got {}); for two axles omit wheels",
                positions.len()
            )));
        }
        let v = k.vehicle.filter(|v| !v.is_none()).map(crate::vehicle::resolve).transpose()?;
        let m = match (optional(k.mass, Dimension::Mass, "mass", &units)?, v.as_ref().and_then(|v| v.mass)) {
            (Some(m), _) | (None, Some(m)) => m,
            (None, None) => {
                return Err(errors::input_error(
                    "mass: give mass= (or a vehicle that has `mass`)".to_string(),
                ));
            }
        };
        let height = optional(k.cg_height, Dimension::Length, "cg_height", &units)?
            .or_else(|| v.as_ref().and_then(|v| v.cg_height));
        let grade = grade_of(k.grade, k.small_angle, &units)?;
        let accel = optional(ax, Dimension::Acceleration, "ax", &units)?.unwrap_or(0.0);
        let lateral_accel = optional(ay, Dimension::Acceleration, "ay", &units)?.unwrap_or(0.0);
        let drag = optional(k.drag, Dimension::Force, "drag", &units)?.unwrap_or(0.0);
        let needs_h = accel != 0.0 || lateral_accel != 0.0 || grade.angle != 0.0 || drag != 0.0;
        let cg_height = match height {
            Some(h) => h,
            None if !needs_h => 0.0,
            None => {
                return Err(errors::input_error(
                    "cg_height: give cg_height= (or a vehicle that has `cg_height`); needed with grade, ax, ay or drag"
                        .to_string(),
                ));
            }
        };
        let drag_height = match optional(k.drag_height, Dimension::Length, "drag_height", &units)? {
            Some(l) => l,
            None if drag != 0.0 => {
                return Err(errors::input_error("drag_height: required when drag is non-zero".to_string()));
            }
            None => 0.0,
        };
        let case = WheelLoadCase {
            mass: m,
            gravity: units.gravity,
            positions,
            cg_height,
            grade,
            accel,
            lateral_accel,
            drag,
            drag_height,
        };
        let r = wheel_loads(&case).map_err(|e| from_statics("loads", e))?;
        return result(py, &r, "loads");
    }
    if given(ay) {
        return Err(errors::input_error(
            "ay: a lateral acceleration needs the track: give the wheel positions with wheels=[(x, y), ...]"
                .to_string(),
        ));
    }
    let v = basics(k.vehicle, k.mass, k.cg_height, k.cg_to_front_axle, k.cg_to_rear_axle, &units)?;
    let m = v.require_mass()?;
    let grade = grade_of(k.grade, k.small_angle, &units)?;
    let accel = optional(ax, Dimension::Acceleration, "ax", &units)?.unwrap_or(0.0);
    let force = |value, what| optional(value, Dimension::Force, what, &units).map(|f| f.unwrap_or(0.0));
    let (drag, hitch_x, hitch_z) =
        (force(k.drag, "drag")?, force(k.hitch_x, "hitch_x")?, force(k.hitch_z, "hitch_z")?);
    let needs_h = accel != 0.0 || grade.angle != 0.0 || drag != 0.0 || hitch_x != 0.0;
    let h = match v.cg_height {
        Some(h) => h,
        None if !needs_h => 0.0,
        None => {
            return Err(errors::input_error(format!(
                "cg_height: vehicle `{}` has none, give cg_height= (needed for grade, acceleration, drag or hitch loads)",
                v.name
            )));
        }
    };
    let length = |value, what, needed| located(value, what, needed, &units);
    let case = AxleLoadCase {
        mass: m,
        gravity: units.gravity,
        cg_to_front_axle: v.cg_to_front_axle,
        cg_to_rear_axle: v.cg_to_rear_axle,
        cg_height: h,
        grade,
        accel,
        drag,
        drag_height: length(k.drag_height, "drag_height", drag != 0.0)?,
        hitch_x,
        hitch_z,
        hitch_height: length(k.hitch_height, "hitch_height", hitch_x != 0.0)?,
        hitch_behind_rear: length(k.hitch_behind_rear, "hitch_behind_rear", hitch_z != 0.0)?,
    };
    let r = axle_loads(&case).map_err(|e| from_statics("loads", e))?;
    result(py, &r, "loads")
}

/// The length [m] that locates a drag or hitch load (its height, or its distance behind the rear
/// axle): required when `needed` (the load is non-zero), 0 when not given otherwise.
fn located(value: Option<&Bound<'_, PyAny>>, what: &str, needed: bool, units: &UnitContext) -> PyResult<f64> {
    match optional(value, Dimension::Length, what, units)? {
        Some(l) => Ok(l),
        None if needed => {
            Err(errors::input_error(format!("{what}: required when the load it locates is non-zero")))
        }
        None => Ok(0.0),
    }
}

fn wheels_error(w: &Bound<'_, PyAny>) -> PyErr {
    let shown = w.repr().map_or_else(|_| "?".to_string(), |r| r.to_string());
    errors::input_error(format!("wheels: {shown} is not a sequence of (x, y) positions"))
}

with_shared_keywords! {
/// Traction, braking and tipping limits for friction coefficient `mu` (Gillespie §2): the fields
/// of `vdyn limits --json`.
///
/// `vehicle` as for `loads` (it needs a mass and a CG height); `grade` uphill positive (the
/// vehicle faces up the slope). Fields, in g: `max_accel_rwd_g`, `max_accel_fwd_g`,
/// `max_accel_awd_g` (forward), `max_decel_front_brakes_g`, `max_decel_rear_brakes_g`,
/// `max_decel_all_brakes_g` (rearward), `tip_decel_g` (the rear axle unloads),
/// `tip_accel_g` (the front axle unloads), `tips_at_rest`, and `at_limits` with each limit's
/// `value_g`, `accel_mps2`, `front_axle_n`, `rear_axle_n`, `front_ground_n`,
/// `rear_ground_n` (the ground force along the ground at each axle, + forward) and `limited_by` (`traction` or
/// `tipping`). Drag, hitch loads and rolling resistance as `vdyn limits` takes them: `drag` D_A
/// (+ rearward) at `drag_height`, `hitch_x`, `hitch_z`, `hitch_height`, `hitch_behind_rear` as
/// for `loads`, `rolling_resistance` f_r on the free-rolling axles, or `speed` V for the
/// vehicle's [road_load] drag ½ ρ C_D A V² and f_r at V; with any of them `external_loads` gives
/// the values used (SI).
    pub fn limits(
        mu: &Bound<'py, PyAny>,
        rolling_resistance: Option<&Bound<'py, PyAny>> = None,
        speed: Option<&Bound<'py, PyAny>> = None,
    ) => limits_with;
}

/// [`limits`] with its shared keywords gathered in `k`.
fn limits_with<'py>(
    py: Python<'py>,
    k: Shared<'_, 'py>,
    mu: &Bound<'py, PyAny>,
    rolling_resistance: Option<&Bound<'py, PyAny>>,
    speed: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let units = gravity_units(k.gravity)?;
    let v = basics(k.vehicle, k.mass, k.cg_height, k.cg_to_front_axle, k.cg_to_rear_axle, &units)?;
    let m = v.require_mass()?;
    let h = v.cg_height.ok_or_else(|| {
        errors::input_error(format!(
            "cg_height: vehicle `{}` has none, give cg_height= (or add `cg_height` to its vehicle file)",
            v.name
        ))
    })?;
    let mu = quantity_in(mu, Dimension::Dimensionless, "mu", &units)?;
    if mu < 0.0 {
        return Err(errors::input_error(format!("mu: {mu} must be ≥ 0")));
    }
    let grade = grade_of(k.grade, k.small_angle, &units)?;
    let given = |v: Option<&Bound<'py, PyAny>>| v.is_some_and(|v| !v.is_none());
    if given(speed) && given(k.drag) {
        return Err(errors::input_error(
            "speed: give speed= (the drag from the vehicle's [road_load]) or drag=, not both".to_string(),
        ));
    }
    // At a speed, the drag D_A = ½ ρ C_D A V² and f_r at V from the vehicle's [road_load].
    let road = match optional(speed, Dimension::Velocity, "speed", &units)? {
        None => None,
        Some(sp) if sp < 0.0 => {
            return Err(errors::input_error(format!("speed: {sp} m/s must be ≥ 0 (a road speed)")));
        }
        Some(sp) => {
            let spec = v.vehicle.as_ref().and_then(|veh| veh.road_load.as_ref()).ok_or_else(|| {
                errors::input_error(format!(
                    "speed: vehicle `{}` has no [road_load] section (drag_coefficient, frontal_area); give drag= instead",
                    v.name
                ))
            })?;
            let rl =
                spec.build().map_err(|e| errors::input_error(format!("speed: vehicle `{}`: {e}", v.name)))?;
            Some((rl.drag(sp), rl.rolling.coefficient(sp)))
        }
    };
    let force = |value, what| optional(value, Dimension::Force, what, &units).map(|f| f.unwrap_or(0.0));
    let drag = match road {
        Some((d, _)) => d,
        None => force(k.drag, "drag")?,
    };
    let (hitch_x, hitch_z) = (force(k.hitch_x, "hitch_x")?, force(k.hitch_z, "hitch_z")?);
    let length = |value, what, needed| located(value, what, needed, &units);
    let rolling_resistance =
        match (optional(rolling_resistance, Dimension::Dimensionless, "rolling_resistance", &units)?, road) {
            (Some(f), _) if f < 0.0 => {
                return Err(errors::input_error(format!("rolling_resistance: {f} must be ≥ 0")));
            }
            (Some(f), _) => f,
            (None, Some((_, f))) => f,
            (None, None) => 0.0,
        };
    let loads = LimitLoads {
        drag,
        drag_height: length(k.drag_height, "drag_height", drag != 0.0)?,
        hitch_x,
        hitch_z,
        hitch_height: length(k.hitch_height, "hitch_height", hitch_x != 0.0)?,
        hitch_behind_rear: length(k.hitch_behind_rear, "hitch_behind_rear", hitch_z != 0.0)?,
        rolling_resistance,
    };
    let case = LimitCase {
        grade,
        loads,
        ..LimitCase::level(m, units.gravity, v.cg_to_front_axle, v.cg_to_rear_axle, h, mu)
    };
    let r = limits_of(&case).map_err(|e| from_statics("limits", e))?;
    result(py, &r, "limits")
}

/// A wheel or rolling body on a rough surface or incline, rolling without slip or sliding: the
/// fields of `vdyn wheel --json`.
///
/// Axes: +x along the surface and down the slope; spin θ positive in the rolling sense (x = Rθ
/// when rolling). `mass` [kg] or `weight` [N]; `radius` R [m]; the spin inertia J from `shape`
/// (`"disk"`, the default, `"ring"`, `"sphere"`, `"shell"`), `inertia` [kg·m²] or
/// `gyration_radius` k [m] (J = m k²); `incline` α (down the slope is +x); `force` P [N] parallel
/// to the surface, signed (+ along +x, − pulls up the slope), at `force_height` H above the
/// contact (default R, the axle; 2R is the top of the rim); `torque` T [N·m] in the rolling sense; `mu_s`, `mu_k` (without them rolling is
/// assumed and `required_mu` says what it needs); `rolling_resistance_length` a [m] (P ≈ N a/r,
/// T = N a; a < R); `time` [s, default 1 s] for `x_m` and `r_theta_m`. Fields:
/// `rolls_without_slip`, `accel_mps2`, `angular_accel_radps2`, `r_angular_accel_mps2`,
/// `friction_n` (+ along +x), `normal_n`, `required_mu`, `min_incline_no_slip_deg` and
/// `max_incline_no_slip_deg` (the band of no-slip inclines), `x_m`,
/// `r_theta_m`, `time_s`, `rolling_friction_n`, `rolling_resistance_force_n`,
/// `rolling_resistance_torque_nm`, `warnings`.
#[pyfunction]
#[pyo3(signature = (
    *, radius, mass = None, weight = None, shape = None, inertia = None, gyration_radius = None,
    incline = None, force = None, force_height = None, torque = None, mu_s = None, mu_k = None,
    rolling_resistance_length = None, time = None, gravity = None
))]
#[allow(clippy::too_many_arguments, reason = "the keyword arguments of vdyn wheel's options")]
pub fn wheel<'py>(
    py: Python<'py>,
    radius: &Bound<'py, PyAny>,
    mass: Option<&Bound<'py, PyAny>>,
    weight: Option<&Bound<'py, PyAny>>,
    shape: Option<&str>,
    inertia: Option<&Bound<'py, PyAny>>,
    gyration_radius: Option<&Bound<'py, PyAny>>,
    incline: Option<&Bound<'py, PyAny>>,
    force: Option<&Bound<'py, PyAny>>,
    force_height: Option<&Bound<'py, PyAny>>,
    torque: Option<&Bound<'py, PyAny>>,
    mu_s: Option<&Bound<'py, PyAny>>,
    mu_k: Option<&Bound<'py, PyAny>>,
    rolling_resistance_length: Option<&Bound<'py, PyAny>>,
    time: Option<&Bound<'py, PyAny>>,
    gravity: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    use vdyn::statics::{RollingBody, Shape, roll};
    let units = gravity_units(gravity)?;
    let g = units.gravity;
    let opt = |v, dim, what: &str| optional(v, dim, what, &units);
    let mass = match (opt(mass, Dimension::Mass, "mass")?, opt(weight, Dimension::Force, "weight")?) {
        (Some(_), Some(_)) => {
            return Err(errors::input_error("weight: give mass or weight, not both".to_string()));
        }
        (Some(m), None) => m,
        (None, Some(w)) => w / g,
        (None, None) => return Err(errors::input_error("mass: give mass= or weight=".to_string())),
    };
    let radius = quantity_in(radius, Dimension::Length, "radius", &units)?;
    let j = opt(inertia, Dimension::Inertia, "inertia")?;
    let k = opt(gyration_radius, Dimension::Length, "gyration_radius")?;
    let given = [("shape", shape.is_some()), ("inertia", j.is_some()), ("gyration_radius", k.is_some())];
    let named: Vec<&str> = given.iter().filter(|(_, g)| *g).map(|(n, _)| *n).collect();
    if named.len() > 1 {
        return Err(errors::input_error(format!(
            "{}: give one of shape, inertia, gyration_radius",
            named.join(", ")
        )));
    }
    let inertia = match (j, k, shape) {
        (Some(j), _, _) => j,
        (_, Some(k), _) => mass * k * k,
        (_, _, s) => {
            let shape = match s.unwrap_or("disk") {
                "disk" => Shape::Disk,
                "ring" => Shape::Ring,
                "sphere" => Shape::Sphere,
                "shell" => Shape::Shell,
                other => {
                    return Err(errors::input_error(format!(
                        "shape: `{other}` is not known, expected one of disk, ring, sphere, shell"
                    )));
                }
            };
            shape.inertia_factor() * mass * radius * radius
        }
    };
    let mu = |v, what: &str| -> PyResult<Option<f64>> {
        let x = opt(v, Dimension::Dimensionless, what)?;
        if let Some(x) = x
            && x < 0.0
        {
            return Err(errors::input_error(format!("{what}: {x} must be ≥ 0")));
        }
        Ok(x)
    };
    let (mu_s, mu_k) = (mu(mu_s, "mu_s")?, mu(mu_k, "mu_k")?);
    if let (Some(s), Some(k)) = (mu_s, mu_k)
        && k > s
    {
        return Err(errors::input_error(format!(
            "mu_k: {k} exceeds mu_s {s}; kinetic friction should not exceed static friction"
        )));
    }
    let time = opt(time, Dimension::Time, "time")?.unwrap_or(1.0);
    if time <= 0.0 {
        return Err(errors::input_error(format!("time: {time} s must be > 0")));
    }
    let body = RollingBody {
        mass,
        gravity: g,
        radius,
        inertia,
        incline: opt(incline, Dimension::Angle, "incline")?.unwrap_or(0.0),
        pull: opt(force, Dimension::Force, "force")?.unwrap_or(0.0),
        pull_height: opt(force_height, Dimension::Length, "force_height")?.unwrap_or(radius),
        torque: opt(torque, Dimension::Torque, "torque")?.unwrap_or(0.0),
        mu_s,
        mu_k,
        rolling_resistance_length: opt(
            rolling_resistance_length,
            Dimension::Length,
            "rolling_resistance_length",
        )?,
        time,
    };
    let s = roll(&body).map_err(|e| from_statics("wheel", e))?;
    result(py, &s, "wheel")
}

/// A block pulled on a rough floor or incline (Coulomb friction): the fields of
/// `vdyn friction --json`.
///
/// Axes: +x along the floor, up the slope on an `incline` θ (0 ≤ θ < 90°); `pull` P [N] signed
/// along x, tilted by `pull_angle` φ away from the floor (above the horizontal, or above the
/// slope; negative presses the block down). `weight` W [N] or `mass` [kg]; `mu_s`, `mu_k`
/// (default μs). N = W cos θ − |P| sin φ, drive T = P cos φ − W sin θ; static while
/// |T| < μs N, impending at equality, sliding beyond with F = −sgn(T) μk N. Fields: `state`
/// (`static`, `impending`, `sliding`, `lifts_off`), `direction`, `friction_n`, `normal_n`,
/// `accel_mps2`, `max_static_friction_n` (`None` when the pull lifts the block), `drive_n`,
/// `lift_off_pull_n`.
#[pyfunction]
#[pyo3(signature = (*, pull, mu_s, weight = None, mass = None, mu_k = None, pull_angle = None, incline = None, gravity = None))]
#[allow(clippy::too_many_arguments, reason = "the keyword arguments of vdyn friction's options")]
pub fn friction<'py>(
    py: Python<'py>,
    pull: &Bound<'py, PyAny>,
    mu_s: &Bound<'py, PyAny>,
    weight: Option<&Bound<'py, PyAny>>,
    mass: Option<&Bound<'py, PyAny>>,
    mu_k: Option<&Bound<'py, PyAny>>,
    pull_angle: Option<&Bound<'py, PyAny>>,
    incline: Option<&Bound<'py, PyAny>>,
    gravity: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    use vdyn::statics::{FrictionBlock, pull_block};
    let units = gravity_units(gravity)?;
    let g = units.gravity;
    let opt = |v, dim, what: &str| optional(v, dim, what, &units);
    let weight = match (opt(weight, Dimension::Force, "weight")?, opt(mass, Dimension::Mass, "mass")?) {
        (Some(_), Some(_)) => {
            return Err(errors::input_error("mass: give weight or mass, not both".to_string()));
        }
        (Some(w), None) => w,
        (None, Some(m)) => m * g,
        (None, None) => return Err(errors::input_error("weight: give weight= or mass=".to_string())),
    };
    if weight <= 0.0 {
        return Err(errors::input_error(format!("weight: {weight} N must be positive")));
    }
    let mu_s = quantity_in(mu_s, Dimension::Dimensionless, "mu_s", &units)?;
    let mu_k = opt(mu_k, Dimension::Dimensionless, "mu_k")?.unwrap_or(mu_s);
    for (what, mu) in [("mu_s", mu_s), ("mu_k", mu_k)] {
        if mu < 0.0 {
            return Err(errors::input_error(format!("{what}: {mu} must be ≥ 0")));
        }
    }
    if mu_k > mu_s {
        return Err(errors::input_error(format!(
            "mu_k: {mu_k} exceeds mu_s {mu_s}; kinetic friction should not exceed static friction"
        )));
    }
    let pull_angle = opt(pull_angle, Dimension::Angle, "pull_angle")?.unwrap_or(0.0);
    if pull_angle.abs() >= std::f64::consts::FRAC_PI_2 {
        return Err(errors::input_error(format!(
            "pull_angle: {pull_angle} rad ({} deg) is outside -90 deg..90 deg (a number is in radians; write \"30deg\")",
            pull_angle.to_degrees()
        )));
    }
    let incline = opt(incline, Dimension::Angle, "incline")?.unwrap_or(0.0);
    if !(0.0..std::f64::consts::FRAC_PI_2).contains(&incline) {
        return Err(errors::input_error(format!(
            "incline: {incline} rad ({} deg) is outside 0 deg..90 deg (+x points up the slope, so give the pull's sign, not a negative incline)",
            incline.to_degrees()
        )));
    }
    let block = FrictionBlock {
        weight,
        gravity: g,
        pull: quantity_in(pull, Dimension::Force, "pull", &units)?,
        mu_s,
        mu_k,
        pull_angle,
        incline,
    };
    let r = pull_block(&block).map_err(|e| from_statics("friction", e))?;
    result(py, &r, "friction")
}
