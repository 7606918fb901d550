//! `vdyn.kinematics`: wheel-centre velocities, no-side-slip constraints and trailers (the
//! library's [`vdyn::kinematics::report`]), with the fields of `vdyn kinematics --json`.

use crate::errors;
use crate::statics::{basics, optional, quantity_in, result};
use pyo3::prelude::*;
use pyo3::types::PyString;
use vdyn::UnitContext;
use vdyn::frames::Convention;
use vdyn::kinematics::report::{BodyAcceleration, KinematicsCase, report};
use vdyn::kinematics::trailer::{HitchState, TrailerGeometry};
use vdyn::kinematics::wheels::{AxleGeometry, PlanarMotion, SteerAngles};
use vdyn::units::Dimension;

/// A quantity, or a sequence of them, as a list (`None` when not given).
fn list(
    value: Option<&Bound<'_, PyAny>>,
    dim: Dimension,
    what: &str,
    units: &UnitContext,
) -> PyResult<Option<Vec<f64>>> {
    let Some(v) = value.filter(|v| !v.is_none()) else { return Ok(None) };
    if v.is_instance_of::<PyString>() || v.extract::<f64>().is_ok() {
        return Ok(Some(vec![quantity_in(v, dim, what, units)?]));
    }
    let items = v.try_iter().map_err(|_| {
        let shown = v.repr().map_or_else(|_| "?".to_string(), |r| r.to_string());
        errors::input_error(format!("{what}: {shown} is not a quantity or a sequence of quantities"))
    })?;
    let mut out = Vec::new();
    for (i, item) in items.enumerate() {
        out.push(quantity_in(&item?, dim, &format!("{what}[{i}]"), units)?);
    }
    Ok(Some(out))
}

/// One value for both sides, or (left, right).
fn pair(value: Option<&Bound<'_, PyAny>>, what: &str, units: &UnitContext) -> PyResult<[f64; 2]> {
    match list(value, Dimension::Angle, what, units)?.as_deref() {
        None => Ok([0.0, 0.0]),
        Some([x]) => Ok([*x, *x]),
        Some([l, r]) => Ok([*l, *r]),
        Some(v) => Err(errors::input_error(format!(
            "{what}: {} values, expected one (both sides) or two (left, right)",
            v.len()
        ))),
    }
}

/// A trailer chain's list: one value per trailer, one for all, or the default for each.
fn chain(
    given: Option<Vec<f64>>,
    what: &str,
    count: usize,
    default: impl Fn(usize) -> f64,
) -> PyResult<Vec<f64>> {
    match given {
        None => Ok((0..count).map(default).collect()),
        Some(v) if v.len() == count => Ok(v),
        Some(v) if v.len() == 1 && count > 1 => Ok(vec![v[0]; count]),
        Some(v) => Err(errors::input_error(format!(
            "{what}: {} values for {count} trailer(s); give one per trailer",
            v.len()
        ))),
    }
}

/// Velocity of each wheel centre of a two-axle vehicle (and of trailers on a hitch), each
/// wheel's slip angle and its no-side-slip constraint (Karnopp & Margolis P1.11; v_P = v_O + Ω ×
/// R): the fields of `vdyn kinematics --json`.
///
/// Axes: `convention="sae"` (J670: x forward, y right; yaw rate, heading, steer, hitch and slip
/// angles positive clockwise seen from above) or `"iso"` (8855: y left; counter-clockwise).
/// `vehicle` (a `Vehicle` or preset; `cg_to_front_axle` a and `cg_to_rear_axle` b replace its
/// values); `track` [m] one value or (front, rear) (default the vehicle's); `steer`,
/// `rear_steer` road-wheel angles, one or (left, right); `yaw_rate` r [rad/s]; `velocity`
/// (v_x, v_y) of the CG [m/s] in `velocity_frame` axes (`"body"`, or `"earth"` with
/// `heading`); trailers: `trailer_length` l_t (hitch to axle), `hitch_behind_cg`,
/// `trailer_track`, `hitch_angle` γ, `hitch_angle_rate` γ̇, each one value or one per trailer
/// (a chain; default: the vehicle's own trailer). Fields: `vehicle`, `convention`,
/// `velocity_frame`, `cg_to_front_axle_m`, `cg_to_rear_axle_m`, `track_front_m`,
/// `track_rear_m`, `cg_velocity_body_mps`, `cg_velocity_earth_mps`, `yaw_rate_radps`,
/// `heading_deg`, `wheels` (each `name`, `position_m`, `steer_deg`, `velocity_body`,
/// `velocity_wheel_mps`, `velocity_earth`, `lateral_velocity`, `slip_angle_deg`,
/// `constraint_holds`), `hitch_angle_rate_no_slip`, `trailers`, `constraints` (each `name`,
/// `equation`, `linear_form`, `residual_mps`), `warnings`. With `accel` (a_x, a_y), the CG's
/// absolute acceleration A_o in body axes [m/s², `"0.3g"`], and/or `yaw_accel` ṙ [rad/s²], each
/// wheel gets `acceleration_body_mps2` (and `acceleration_earth_mps2` with a heading):
/// A_p = A_o + ω̇ × r + ω × (ω × r).
#[pyfunction]
#[pyo3(signature = (
    vehicle = None, *, cg_to_front_axle = None, cg_to_rear_axle = None, track = None, steer = None,
    rear_steer = None, yaw_rate = None, velocity = None, velocity_frame = "body", heading = None,
    convention = "sae", trailer_length = None, hitch_behind_cg = None, trailer_track = None,
    hitch_angle = None, hitch_angle_rate = None, accel = None, yaw_accel = None
))]
#[allow(clippy::too_many_arguments, reason = "the keyword arguments of vdyn kinematics' options")]
pub fn kinematics<'py>(
    py: Python<'py>,
    vehicle: Option<&Bound<'py, PyAny>>,
    cg_to_front_axle: Option<&Bound<'py, PyAny>>,
    cg_to_rear_axle: Option<&Bound<'py, PyAny>>,
    track: Option<&Bound<'py, PyAny>>,
    steer: Option<&Bound<'py, PyAny>>,
    rear_steer: Option<&Bound<'py, PyAny>>,
    yaw_rate: Option<&Bound<'py, PyAny>>,
    velocity: Option<&Bound<'py, PyAny>>,
    velocity_frame: &str,
    heading: Option<&Bound<'py, PyAny>>,
    convention: &str,
    trailer_length: Option<&Bound<'py, PyAny>>,
    hitch_behind_cg: Option<&Bound<'py, PyAny>>,
    trailer_track: Option<&Bound<'py, PyAny>>,
    hitch_angle: Option<&Bound<'py, PyAny>>,
    hitch_angle_rate: Option<&Bound<'py, PyAny>>,
    accel: Option<&Bound<'py, PyAny>>,
    yaw_accel: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    // No gravity enters the kinematics.
    let units = UnitContext::default();
    let convention = match convention {
        "sae" => Convention::Sae,
        "iso" => Convention::Iso,
        other => {
            return Err(errors::input_error(format!(
                "convention: `{other}` is not known, expected sae or iso"
            )));
        }
    };
    let earth = match velocity_frame {
        "body" => false,
        "earth" => true,
        other => {
            return Err(errors::input_error(format!(
                "velocity_frame: `{other}` is not known, expected body or earth"
            )));
        }
    };
    let b = basics(vehicle, None, None, cg_to_front_axle, cg_to_rear_axle, &units)?;
    let v = b.vehicle.as_ref();
    let (track_front, track_rear) = match list(track, Dimension::Length, "track", &units)?.as_deref() {
        Some(t) => {
            let (f, r) = match t {
                [x] => (*x, *x),
                [f, r] => (*f, *r),
                _ => {
                    return Err(errors::input_error(format!(
                        "track: {} values, expected one or two (front, rear)",
                        t.len()
                    )));
                }
            };
            if f <= 0.0 || r <= 0.0 {
                return Err(errors::input_error(format!("track: ({f}, {r}) m must be positive")));
            }
            (f, r)
        }
        None => match (v.and_then(|v| v.track_front), v.and_then(|v| v.track_rear)) {
            (Some(f), Some(r)) => (f, r),
            (Some(f), None) => (f, f),
            (None, Some(r)) => (r, r),
            (None, None) => {
                return Err(errors::input_error(format!(
                    "track: vehicle `{}` has no track width, give track= (e.g. 1.5 or (1.52, 1.48))",
                    b.name
                )));
            }
        },
    };
    let geometry = AxleGeometry::new(b.cg_to_front_axle, b.cg_to_rear_axle, track_front, track_rear)
        .map_err(|e| errors::input_error(format!("vehicle geometry: {e}")))?;
    let [fl, fr] = pair(steer, "steer", &units)?;
    let [rl, rr] = pair(rear_steer, "rear_steer", &units)?;
    for (name, d) in [("steer", fl), ("steer", fr), ("rear_steer", rl), ("rear_steer", rr)] {
        if d.abs() >= std::f64::consts::FRAC_PI_2 {
            return Err(errors::input_error(format!(
                "{name}: {} deg is not a steer angle; expected |δ| < 90 deg",
                d.to_degrees()
            )));
        }
    }
    let steer = SteerAngles { front_left: fl, front_right: fr, rear_left: rl, rear_right: rr };
    let yaw_rate = optional(yaw_rate, Dimension::AngularVelocity, "yaw_rate", &units)?.unwrap_or(0.0);
    let velocity = match list(velocity, Dimension::Velocity, "velocity", &units)?.as_deref() {
        None => [0.0, 0.0],
        Some([x, y]) => [*x, *y],
        Some(other) => {
            return Err(errors::input_error(format!(
                "velocity: {} values, expected two (v_x, v_y)",
                other.len()
            )));
        }
    };
    let heading = optional(heading, Dimension::Angle, "heading", &units)?;
    let motion = match (earth, heading) {
        (false, _) => PlanarMotion { velocity, yaw_rate },
        (true, Some(h)) => PlanarMotion::from_earth(velocity, yaw_rate, h),
        (true, None) => {
            return Err(errors::input_error(
                "heading: velocity_frame=\"earth\" needs the heading to find the body axes".to_string(),
            ));
        }
    };
    let vehicle_trailer = v.and_then(|v| v.trailer.clone());
    let lengths = match (list(trailer_length, Dimension::Length, "trailer_length", &units)?, &vehicle_trailer)
    {
        (Some(t), _) => t,
        (None, Some(t)) => vec![t.wheelbase],
        (None, None) => {
            let given = |x: Option<&Bound<'py, PyAny>>| x.is_some_and(|x| !x.is_none());
            for (name, g) in [
                ("hitch_behind_cg", given(hitch_behind_cg)),
                ("trailer_track", given(trailer_track)),
                ("hitch_angle", given(hitch_angle)),
                ("hitch_angle_rate", given(hitch_angle_rate)),
            ] {
                if g {
                    return Err(errors::input_error(format!(
                        "{name}: describes a trailer, but there is none: give trailer_length too"
                    )));
                }
            }
            Vec::new()
        }
    };
    let n = lengths.len();
    let a_to_rear = b.cg_to_rear_axle;
    let hitches = chain(
        list(hitch_behind_cg, Dimension::Length, "hitch_behind_cg", &units)?,
        "hitch_behind_cg",
        n,
        |i| {
            if i == 0 { a_to_rear } else { 0.0 }
        },
    )?;
    let tracks =
        chain(list(trailer_track, Dimension::Length, "trailer_track", &units)?, "trailer_track", n, |_| {
            track_rear
        })?;
    let angles =
        chain(list(hitch_angle, Dimension::Angle, "hitch_angle", &units)?, "hitch_angle", n, |_| 0.0)?;
    let rates = chain(
        list(hitch_angle_rate, Dimension::AngularVelocity, "hitch_angle_rate", &units)?,
        "hitch_angle_rate",
        n,
        |_| 0.0,
    )?;
    let mut trailers = Vec::with_capacity(n);
    for (i, (((l, h), t), (angle, rate))) in
        lengths.iter().zip(&hitches).zip(&tracks).zip(angles.iter().zip(&rates)).enumerate()
    {
        let g = TrailerGeometry::new(*h, *l, *t).map_err(|e| {
            errors::input_error(format!(
                "trailer_length/trailer_track/hitch_behind_cg (trailer {}): {e}",
                i + 1
            ))
        })?;
        trailers.push((g, HitchState { angle: *angle, angle_rate: *rate }));
    }
    let cg_accel = match list(accel, Dimension::Acceleration, "accel", &units)?.as_deref() {
        None => None,
        Some([x, y]) => Some([*x, *y]),
        Some(other) => {
            return Err(errors::input_error(format!(
                "accel: {} values, expected two (a_x, a_y) of the CG in body axes",
                other.len()
            )));
        }
    };
    let yaw_accel = optional(yaw_accel, Dimension::AngularAcceleration, "yaw_accel", &units)?;
    let acceleration = match (cg_accel, yaw_accel) {
        (None, None) => None,
        (cg, r_dot) => {
            Some(BodyAcceleration { cg: cg.unwrap_or([0.0, 0.0]), yaw_accel: r_dot.unwrap_or(0.0) })
        }
    };
    let r = report(&KinematicsCase {
        vehicle: b.name.clone(),
        convention,
        geometry,
        steer,
        motion,
        heading,
        velocity_in_earth_axes: earth,
        trailers,
        acceleration,
    });
    result(py, &r, "kinematics")
}
