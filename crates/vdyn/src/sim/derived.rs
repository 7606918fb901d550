//! Derived results from runs: the understeer gradient from a steady-state circle sweep
//! (ISO 4138 constant radius), the characteristic or critical speed, and steady-state gains.
//!
//! # Conventions
//!
//! Model axes (CommonRoad): steer left positive, left turns have positive yaw rate and lateral
//! acceleration. SI inside; the gradient is also given in deg/g, as Gillespie tabulates it.
//!
//! # Equations (Gillespie, *Fundamentals of Vehicle Dynamics*, ch. 6)
//!
//! - Steady-state cornering (eq. 6-15): δ = L/R + K a_y/g, with K the understeer gradient
//!   [rad per g]; for the linear single-track K = W_f/C_αf − W_r/C_αr (eq. 6-16), W axle loads,
//!   C_α cornering stiffnesses.
//! - Characteristic speed (K > 0, eq. 6-17): v_char = √(g L / K); critical speed (K < 0, eq.
//!   6-18): v_crit = √(−g L / K).
//! - Yaw-rate gain (eq. 6-19): r/δ = (v/L) / (1 + K v²/(g L)); lateral-acceleration gain
//!   (eq. 6-20): a_y/δ = (v²/L) / (1 + K v²/(g L)).
//!
//! The sweep drives the model with the pure-pursuit driver around a circle of radius R at each
//! speed until it settles, then fits δ − L/R against a_y by least squares (R = v/r, the radius
//! actually driven): the slope is K/g. Only the points that held the circle (driven radius within
//! [`CIRCLE_HOLD_TOLERANCE`] of R) enter the fit: past the grip limit the car runs wide and its
//! steer angle no longer says anything about eq. 6-15. The others are reported as
//! [`CircleNote`]s, as is a speed the vehicle did not reach (its top speed, or the driver's
//! acceleration within the settle time).

use crate::sim::course::{Course, Path};
use crate::sim::driver::PurePursuit;
use crate::sim::loads::WheelLoads;
use crate::sim::run::{Control, Method, RunSpec, SimError, SolverSettings, StopEvents, simulate};
use serde::Serialize;

/// One steady-state point of a circle sweep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CirclePoint {
    /// The speed asked for [m/s].
    pub requested_speed_mps: f64,
    /// Speed reached at the end of the settle time [m/s].
    pub speed_mps: f64,
    /// Road-wheel steering angle at steady state [rad].
    pub steer_rad: f64,
    /// Lateral acceleration at steady state, v·r [m/s²].
    pub lat_accel_mps2: f64,
    /// Yaw rate at steady state [rad/s].
    pub yaw_rate_radps: f64,
    /// Radius actually driven, v/|r| [m].
    pub driven_radius_m: f64,
    /// Whether the point held the circle and entered the fit.
    pub held: bool,
}

/// A driven radius within this fraction of the asked radius counts as holding the circle.
pub const CIRCLE_HOLD_TOLERANCE: f64 = 0.05;

/// A settled speed below this fraction of the asked speed counts as not reached.
pub const SPEED_REACHED_TOLERANCE: f64 = 0.98;

/// Something a circle sweep found about one of its points (each with `Display`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum CircleNote {
    /// The vehicle did not hold the circle at this speed: the point is left out of the fit.
    NotHeld {
        /// Speed reached [m/s].
        speed_mps: f64,
        /// Radius driven [m].
        driven_radius_m: f64,
        /// Radius asked [m].
        radius_m: f64,
    },
    /// The vehicle settled below the speed asked (its top speed, or too short a settle time).
    SpeedNotReached {
        /// Speed asked [m/s].
        requested_mps: f64,
        /// Speed reached [m/s].
        reached_mps: f64,
    },
}

impl std::fmt::Display for CircleNote {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            CircleNote::NotHeld { speed_mps, driven_radius_m, radius_m } => write!(
                f,
                "at {speed_mps:.2} m/s the vehicle did not hold the circle (radius driven {driven_radius_m:.1} m, asked {radius_m:.1} m): past its grip limit, or too short a settle time; the point is left out of the fit"
            ),
            CircleNote::SpeedNotReached { requested_mps, reached_mps } => write!(
                f,
                "the speed {requested_mps:.2} m/s was not reached: the vehicle settled at {reached_mps:.2} m/s (its top speed, or too short a settle time)"
            ),
        }
    }
}

/// |K| below this [rad/g] (0.006 deg/g, far below the 1–6 deg/g of road cars) counts as neutral
/// steer: within the resolution of a driven sweep, no characteristic or critical speed exists.
pub const NEUTRAL_STEER_TOLERANCE: f64 = 1e-4;

/// The result of a circle sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Understeer {
    /// Circle radius [m].
    pub radius_m: f64,
    /// The points, held or not (see [`CirclePoint::held`]).
    pub points: Vec<CirclePoint>,
    /// Number of points that held the circle and entered the fit.
    pub points_fitted: usize,
    /// What the sweep found about its points (left out of the fit, speed not reached).
    pub notes: Vec<CircleNote>,
    /// Understeer gradient K [rad/g] (positive = understeer), fitted to the held points.
    pub gradient_rad_per_g: f64,
    /// Understeer gradient K [deg/g].
    pub gradient_deg_per_g: f64,
    /// Intercept of the fit of δ − L/R against a_y [rad]; zero for a model that obeys eq. 6-15.
    pub intercept_rad: f64,
    /// Characteristic speed √(g L/K) for K > 0 [m/s].
    pub characteristic_speed_mps: Option<f64>,
    /// Critical speed √(−g L/K) for K < 0 [m/s].
    pub critical_speed_mps: Option<f64>,
}

/// Closed-form understeer gradient of the linear single-track, K = W_f/C_αf − W_r/C_αr [rad/g]
/// (Gillespie eq. 6-16), from axle loads W [N] and cornering stiffnesses C_α [N/rad].
pub fn linear_understeer_gradient(
    front_load: f64,
    front_stiffness: f64,
    rear_load: f64,
    rear_stiffness: f64,
) -> f64 {
    front_load / front_stiffness - rear_load / rear_stiffness
}

/// Drives `model` around a circle of `radius` at each speed and fits the understeer gradient to
/// the points that held the circle.
///
/// `init(v)` gives the model's initial state for speed v at the circle's start (the origin,
/// heading +x); `driver` is the template whose target speed is replaced per point; `settle` is
/// the run time per point [s].
///
/// # Errors
///
/// [`SimError::Invalid`] for fewer than two speeds or a radius that is not positive; a run's
/// own error; and [`SimError::Invalid`] naming `speeds` when fewer than two points held the
/// circle (no gradient can be fitted: lower the speeds, or settle longer).
#[allow(clippy::too_many_arguments)]
pub fn circle_sweep<M: WheelLoads>(
    model: &M,
    init: impl Fn(f64) -> M::State,
    driver: PurePursuit,
    radius: f64,
    speeds: &[f64],
    settle: f64,
    wheelbase: f64,
    gravity: f64,
) -> Result<Understeer, SimError> {
    if speeds.len() < 2 {
        return Err(SimError::Invalid {
            name: "speeds",
            value: speeds.len() as f64,
            expected: "at least two speeds",
        });
    }
    let segs = ((2.0 * std::f64::consts::PI * radius / 0.2).ceil() as usize).clamp(64, 100_000);
    let path = Path::circle(radius, true, segs).map_err(|_| SimError::Invalid {
        name: "radius",
        value: radius,
        expected: "a positive radius",
    })?;
    let course = Course::path_only("circle", path);
    let mut points = Vec::with_capacity(speeds.len());
    for &v in speeds {
        let spec = RunSpec {
            solver: SolverSettings {
                method: Method::Rk4,
                step: 0.005,
                record_every: 20,
                ..SolverSettings::default()
            },
            duration: settle,
            stop: StopEvents::default(),
            control: Control::Driver {
                driver: PurePursuit { target_speed: v, ..driver },
                course: Box::new(course.clone()),
            },
            footprint: None,
        };
        let run = simulate(model, init(v), &spec, gravity)?;
        let last = run.rows.last().cloned().unwrap_or_default();
        let get = |n: &str| run.column(n).map_or(f64::NAN, |i| last[i]);
        // At steady state the lateral acceleration is the centripetal v·r (Gillespie's V²/R);
        // taking it from the speed and yaw rate keeps the fit free of the small residual
        // oscillations that some models' instantaneous accelerations carry.
        let (speed, yaw_rate) = (get("speed"), get("yaw_rate_out"));
        let driven = speed.abs() / yaw_rate.abs().max(1e-12);
        let held = (driven - radius).abs() <= CIRCLE_HOLD_TOLERANCE * radius;
        points.push(CirclePoint {
            requested_speed_mps: v,
            speed_mps: speed,
            steer_rad: get("steer_angle"),
            lat_accel_mps2: speed * yaw_rate,
            yaw_rate_radps: yaw_rate,
            driven_radius_m: driven,
            held,
        });
    }
    let mut notes = Vec::new();
    for p in &points {
        if p.speed_mps < SPEED_REACHED_TOLERANCE * p.requested_speed_mps {
            notes.push(CircleNote::SpeedNotReached {
                requested_mps: p.requested_speed_mps,
                reached_mps: p.speed_mps,
            });
        }
        if !p.held {
            notes.push(CircleNote::NotHeld {
                speed_mps: p.speed_mps,
                driven_radius_m: p.driven_radius_m,
                radius_m: radius,
            });
        }
    }
    let fitted: Vec<&CirclePoint> = points.iter().filter(|p| p.held).collect();
    if fitted.len() < 2 {
        return Err(SimError::Invalid {
            name: "speeds",
            value: fitted.len() as f64,
            expected: "at least two speeds at which the vehicle holds the circle (a gradient needs two points; lower the speeds, or settle longer)",
        });
    }
    // Least squares on δ − L/R_i = c + (K/g) a_y, with R_i = v/r the radius each point actually
    // ran (the driver holds the circle only to within its tracking error).
    let n = fitted.len() as f64;
    let excess = |p: &CirclePoint| p.steer_rad - wheelbase * p.yaw_rate_radps / p.speed_mps;
    let (mx, my) = (
        fitted.iter().map(|p| p.lat_accel_mps2).sum::<f64>() / n,
        fitted.iter().map(|p| excess(p)).sum::<f64>() / n,
    );
    let sxx: f64 = fitted.iter().map(|p| (p.lat_accel_mps2 - mx).powi(2)).sum();
    let sxy: f64 = fitted.iter().map(|p| (p.lat_accel_mps2 - mx) * (excess(p) - my)).sum();
    let slope = sxy / sxx;
    let k = slope * gravity;
    let (char_v, crit_v) = if k > NEUTRAL_STEER_TOLERANCE {
        (Some((gravity * wheelbase / k).sqrt()), None)
    } else if k < -NEUTRAL_STEER_TOLERANCE {
        (None, Some((-gravity * wheelbase / k).sqrt()))
    } else {
        (None, None)
    };
    Ok(Understeer {
        radius_m: radius,
        points_fitted: fitted.len(),
        points,
        notes,
        gradient_rad_per_g: k,
        gradient_deg_per_g: k.to_degrees(),
        intercept_rad: my - slope * mx,
        characteristic_speed_mps: char_v,
        critical_speed_mps: crit_v,
    })
}

/// Steady-state yaw-rate gain r/δ of the linear single-track [1/s] (Gillespie eq. 6-19), with K in
/// rad/g.
pub fn yaw_rate_gain(speed: f64, wheelbase: f64, k: f64, gravity: f64) -> f64 {
    (speed / wheelbase) / (1.0 + k * speed * speed / (gravity * wheelbase))
}

/// Steady-state lateral-acceleration gain a_y/δ of the linear single-track [m/s² per rad]
/// (Gillespie eq. 6-20), with K in rad/g.
pub fn lat_accel_gain(speed: f64, wheelbase: f64, k: f64, gravity: f64) -> f64 {
    (speed * speed / wheelbase) / (1.0 + k * speed * speed / (gravity * wheelbase))
}
