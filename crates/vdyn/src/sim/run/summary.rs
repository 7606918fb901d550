//! The summary of a run: peaks, final values, gains, path errors, cones and warnings.

use super::Method;
use crate::models::{Arithmetic, StandardOutputs};
use crate::sim::course::{Course, Path};
use crate::sim::loads::WheelLoads;
use serde::Serialize;
use std::f64::consts::FRAC_PI_2;

/// Why a run ended (JSON and CSV: `duration`, `speed_zero`, `wheel_lift`, `cone_hit`,
/// `numerical_fault`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum StopReason {
    /// The run reached its duration.
    Duration,
    /// The speed fell to zero (the stop event `speed_zero`).
    SpeedZero,
    /// A tyre's normal load fell to zero (the stop event `wheel_lift`).
    WheelLift,
    /// The vehicle's footprint touched a cone (the stop event `cone_hit`).
    ConeHit,
    /// The state became non-finite or the integrator gave up; the rows before it are kept.
    NumericalFault,
}

impl StopReason {
    /// The name in the JSON summary and the sweep CSV.
    pub fn name(self) -> &'static str {
        match self {
            StopReason::Duration => "duration",
            StopReason::SpeedZero => "speed_zero",
            StopReason::WheelLift => "wheel_lift",
            StopReason::ConeHit => "cone_hit",
            StopReason::NumericalFault => "numerical_fault",
        }
    }
}

impl StopReason {
    /// Every reason, in declaration order.
    pub const ALL: [StopReason; 5] = [
        StopReason::Duration,
        StopReason::SpeedZero,
        StopReason::WheelLift,
        StopReason::ConeHit,
        StopReason::NumericalFault,
    ];
}

/// A name that is not a [`StopReason`]'s.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`{0}` is not a stop reason (duration, speed_zero, wheel_lift, cone_hit, numerical_fault)")]
pub struct UnknownStopReason(pub String);

impl std::str::FromStr for StopReason {
    type Err = UnknownStopReason;
    /// The reason named as the JSON summary and the sweep CSV name it ([`StopReason::name`]).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        StopReason::ALL
            .into_iter()
            .find(|r| r.name() == s.trim())
            .ok_or_else(|| UnknownStopReason(s.to_string()))
    }
}

impl std::fmt::Display for StopReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Something about a run its user should know: the run finished, but a number in it is outside
/// what the model or the vehicle is meant for. `Display` gives the sentence (naming quantities and
/// keys, never a front end's options); JSON holds the sentence.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Warning {
    /// The vehicle's footprint touched `count` cones.
    ConesHit {
        /// Cones hit.
        count: usize,
    },
    /// A tyre's normal load reached zero at `time` [s]: the rollover limit.
    WheelLift {
        /// The first recorded time with a normal load ≤ 0 [s].
        time: f64,
    },
    /// The hitch angle reached ±90° or more: the trailer is jackknifed.
    Jackknife {
        /// The hitch angle, trailer minus tractor heading [rad].
        angle: f64,
        /// When [s].
        time: f64,
    },
    /// The peak lateral acceleration exceeds 1.2 g, more than tyres on dry asphalt give.
    LateralAcceleration {
        /// The peak, in units of the run's gravity [1].
        peak_g: f64,
        /// The model's name (only std, stn and mb saturate their tyres).
        model: &'static str,
    },
    /// The fixed step is beyond the linear stability limit of a decaying mode at the initial
    /// state, and the run stayed bounded (a stiff mode held back by saturating tyres).
    StepBeyondStability(crate::sim::stability::UnstableStep),
    /// The initial state lies outside the vehicle's speed or steering range.
    InitialState(crate::models::constraints::StateLimitNote),
    /// The run stopped on a numerical fault (the rows before it are kept).
    NumericalFault {
        /// The fault in words ([`super::Diverged`]'s message).
        message: String,
    },
    /// A constant steering-rate input outside the vehicle's steering-rate limits, which the
    /// CommonRoad models clip inside their right-hand side (the recorded `u_` column holds the
    /// input as given).
    SteerRateClipped {
        /// The input [rad/s].
        value: f64,
        /// The vehicle's `steering.min_rate` [rad/s].
        min: f64,
        /// The vehicle's `steering.max_rate` [rad/s].
        max: f64,
    },
    /// A constant acceleration input beyond the vehicle's `longitudinal.max_accel`, clipped by
    /// the CommonRoad models (and above the switching speed limited further to a_max·v_S/v).
    AccelClipped {
        /// The input [m/s²].
        value: f64,
        /// The vehicle's `longitudinal.max_accel` [m/s²].
        max: f64,
        /// The vehicle's `longitudinal.switch_speed` v_S [m/s].
        switch_speed: f64,
    },
    /// `mb` with CommonRoad's low-speed formulation reversed: CommonRoad 3.0.2 does not define the
    /// model there, so the rows are vdyn's extrapolation of its equations.
    MbReversing,
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Warning::ConesHit { count } => write!(f, "{count} cone(s) hit: the vehicle left the course"),
            Warning::WheelLift { time } => write!(
                f,
                "a wheel lifted off (normal load ≤ 0) at t = {time:.3} s: the vehicle is at its rollover limit"
            ),
            Warning::Jackknife { angle, time } => write!(
                f,
                "the hitch angle reached {:.1} deg at t = {time:.3} s: past ±90 deg the trailer is jackknifed",
                angle.to_degrees()
            ),
            Warning::LateralAcceleration { peak_g, model } => {
                // A diverged run reaches absurd values: keep the number short.
                let g = if *peak_g < 1e6 { format!("{peak_g:.2}") } else { format!("{peak_g:.3e}") };
                // Only std, stn and mb saturate their tyres; the others have no limit to check.
                let advice = match *model {
                    "std" | "stn" | "mb" => "check the inputs and the tyre parameters".to_string(),
                    name => {
                        format!("`{name}` has no tyre friction limit; std, stn and mb saturate their tyres")
                    }
                };
                write!(
                    f,
                    "peak lateral acceleration {g} g exceeds what tyres on dry asphalt give (about 1.2 g): {advice}"
                )
            }
            Warning::StepBeyondStability(unstable) => write!(
                f,
                "{}; the run stayed bounded, but its rows may carry step-size noise",
                unstable
                    .to_string()
                    .replace(" is numerically unstable", " is beyond the linear stability limit")
            ),
            Warning::InitialState(note) => write!(f, "{note}"),
            Warning::NumericalFault { message } => f.write_str(message),
            Warning::SteerRateClipped { value, min, max } => write!(
                f,
                "input steer_rate {value} rad/s is outside the vehicle's {min}..{max} rad/s: the model clips it to the limit"
            ),
            Warning::AccelClipped { value, max, switch_speed } => write!(
                f,
                "input accel {value} m/s^2 exceeds the vehicle's ±{max} m/s^2: the model clips it (and above the \
                 switching speed {switch_speed} m/s limits it further to a_max·v_S/v)"
            ),
            Warning::MbReversing => f.write_str(
                "the mb model reverses in this run: CommonRoad 3.0.2 does not define mb when reversing (its \
                 Python raises there), so these rows are vdyn's extrapolation of its equations",
            ),
        }
    }
}

impl Serialize for Warning {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

/// Summary of a run. JSON keys end in their unit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// The model's name.
    pub model: &'static str,
    /// The integration method.
    pub integrator: Method,
    /// The arithmetic the model ran in: `fast` or `parity` (models with one arithmetic: `parity`).
    pub arithmetic: Arithmetic,
    /// Time of the last row [s].
    pub end_time_s: f64,
    /// Why the run ended.
    pub stop_reason: StopReason,
    /// Largest |lateral acceleration| [m/s²].
    pub peak_lat_accel_mps2: f64,
    /// Largest |lateral acceleration| [g, with the gravity given].
    pub peak_lat_accel_g: f64,
    /// Largest |yaw rate| [rad/s].
    pub peak_yaw_rate_radps: f64,
    /// Final yaw rate / final road-wheel angle [1/s]; `null` when |angle| < 1 mrad.
    pub yaw_rate_gain_per_s: Option<f64>,
    /// Final lateral acceleration / final road-wheel angle [m/s² per rad]; `null` when |angle| < 1 mrad.
    pub lat_accel_gain_mps2_per_rad: Option<f64>,
    /// Final speed [m/s].
    pub final_speed_mps: f64,
    /// Distance travelled by the CG [m].
    pub distance_m: f64,
    /// Cones hit (0 without a course).
    pub cones_hit: usize,
    /// Cones on the course.
    pub cones_total: usize,
    /// Largest |lateral distance| of the CG from the reference path [m] (driver runs).
    pub max_path_error_m: Option<f64>,
    /// RMS lateral distance of the CG from the reference path over the rows [m].
    pub rms_path_error_m: Option<f64>,
    /// Accepted integrator steps.
    pub steps: usize,
    /// Physically doubtful results, in words.
    pub warnings: Vec<Warning>,
}

/// The summary's channels, accumulated row by row while the run records: peaks, the distance,
/// the path errors, the first wheel lift and jackknife, and the last row's values, each from the
/// typed outputs ([`StandardOutputs`]) and normal loads of the recorded state.
///
/// The first row with a non-finite value keeps a copy of the tally before it: a run that stops
/// on a numerical fault drops the rows from there on, and its summary is of the rows it keeps.
#[derive(Debug, Clone, Default)]
pub(super) struct Tally {
    /// Largest |lateral acceleration| [m/s²].
    peak_lat_accel: f64,
    /// Largest |yaw rate| [rad/s].
    peak_yaw_rate: f64,
    /// Σ of the CG's straight segments between consecutive rows [m].
    distance: f64,
    /// The CG of the last row [m].
    last_cg: Option<[f64; 2]>,
    /// The last row: t [s], yaw rate [rad/s], lateral acceleration [m/s²], speed [m/s], front
    /// road-wheel angle [rad].
    last: Option<Finals>,
    /// Path errors against the reference path (driver runs).
    path: Option<PathErrors>,
    /// The first recorded time with a normal load ≤ 0 [s].
    lift_time: Option<f64>,
    /// The first recorded (time [s], hitch angle [rad]) with |hitch angle| ≥ 90°.
    jackknife: Option<(f64, f64)>,
    /// The tally before the first row with a non-finite value.
    before_non_finite: Option<Box<Tally>>,
}

#[derive(Debug, Clone, Copy)]
struct Finals {
    time: f64,
    yaw_rate: f64,
    lat_accel: f64,
    speed: f64,
    steer: f64,
}

/// The lateral distances of the recorded CG from the reference path: the largest, and Σ e² over
/// the rows for the RMS.
#[derive(Debug, Clone, Copy, Default)]
struct PathErrors {
    hint: usize,
    max: f64,
    sum_sq: f64,
    rows: usize,
}

impl Tally {
    /// A tally for a run whose path errors are measured against `reference` (driver runs).
    pub(super) fn new(reference: Option<&Path>) -> Tally {
        Tally { path: reference.map(|_| PathErrors::default()), ..Tally::default() }
    }

    /// The tally of a run without a reference path whose rows were tallied elsewhere (the lane
    /// engine, [`crate::lane_engine::GroupTally`]): the peaks [m/s², rad/s], the distance [m],
    /// the last row's time [s], CG [m], yaw rate [rad/s], lateral acceleration [m/s²], speed
    /// [m/s] and road-wheel angle [rad], the first time a wheel lifted off [s], and the first
    /// jack-knife's time [s] and hitch angle [rad].
    #[allow(clippy::too_many_arguments, reason = "the tally's channels, one argument each")]
    pub(super) fn of_channels(
        peak_lat_accel: f64,
        peak_yaw_rate: f64,
        distance: f64,
        time: f64,
        cg: [f64; 2],
        yaw_rate: f64,
        lat_accel: f64,
        speed: f64,
        steer: f64,
        lift_time: Option<f64>,
        jackknife: Option<(f64, f64)>,
    ) -> Tally {
        Tally {
            lift_time,
            jackknife,
            peak_lat_accel,
            peak_yaw_rate,
            distance,
            last_cg: Some(cg),
            last: Some(Finals { time, yaw_rate, lat_accel, speed, steer }),
            ..Tally::default()
        }
    }

    /// Adds the row recorded at `t` with the outputs `o` and the normal loads `loads`; `finite`
    /// says whether every value of the whole recorded row is finite.
    pub(super) fn add(
        &mut self,
        t: f64,
        o: &StandardOutputs,
        loads: Option<[f64; 4]>,
        finite: bool,
        reference: Option<&Path>,
    ) {
        if self.before_non_finite.is_none() && !finite {
            self.before_non_finite = Some(Box::new(self.clone()));
        }
        self.peak_lat_accel = self.peak_lat_accel.max(o.lat_accel.abs());
        self.peak_yaw_rate = self.peak_yaw_rate.max(o.yaw_rate.abs());
        if let Some([x, y]) = self.last_cg {
            self.distance += ((o.cg_x - x).powi(2) + (o.cg_y - y).powi(2)).sqrt();
        }
        self.last_cg = Some([o.cg_x, o.cg_y]);
        self.last = Some(Finals {
            time: t,
            yaw_rate: o.yaw_rate,
            lat_accel: o.lat_accel,
            speed: o.speed,
            steer: o.steer,
        });
        if let (Some(p), Some(reference)) = (self.path.as_mut(), reference) {
            let (projection, hint) = reference.project_near([o.cg_x, o.cg_y], p.hint, 20.0);
            p.hint = hint;
            p.max = p.max.max(projection.lateral.abs());
            p.sum_sq += projection.lateral * projection.lateral;
            p.rows += 1;
        }
        if self.lift_time.is_none() && loads.is_some_and(|f| f.iter().any(|f| *f <= 0.0)) {
            self.lift_time = Some(t);
        }
        if self.jackknife.is_none() {
            self.jackknife = o.hitch_angle.filter(|a| a.abs() >= FRAC_PI_2).map(|a| (t, a));
        }
    }

    /// The tally of the rows a faulted run keeps: those before the first non-finite one.
    pub(super) fn up_to_non_finite(self) -> Tally {
        match self.before_non_finite {
            Some(before) => *before,
            None => self,
        }
    }

    /// The summary of the rows tallied, with the course after the run.
    pub(super) fn summary<M: WheelLoads>(
        &self,
        model: &M,
        course: Option<&Course>,
        method: Method,
        stop_reason: StopReason,
        steps: usize,
        gravity: f64,
    ) -> Summary {
        // A run without a finite row (a fault at t = 0) has no final values: they read zero.
        let last =
            self.last.unwrap_or(Finals { time: 0.0, yaw_rate: 0.0, lat_accel: 0.0, speed: 0.0, steer: 0.0 });
        // Below 0.05° the ratio is noise (e.g. after a lane change), so it is left out.
        let gain = |num: f64| if last.steer.abs() > 1e-3 { Some(num / last.steer) } else { None };
        let (max_err, rms_err) = match self.path {
            Some(p) => (Some(p.max), Some((p.sum_sq / p.rows.max(1) as f64).sqrt())),
            None => (None, None),
        };
        let cones_hit = course.map_or(0, Course::cones_hit);
        let mut warnings = Vec::new();
        if cones_hit > 0 {
            warnings.push(Warning::ConesHit { count: cones_hit });
        }
        if let Some(time) = self.lift_time {
            warnings.push(Warning::WheelLift { time });
        }
        if let Some((time, angle)) = self.jackknife {
            warnings.push(Warning::Jackknife { angle, time });
        }
        let peak_ay = self.peak_lat_accel;
        if peak_ay > 1.2 * gravity {
            warnings
                .push(Warning::LateralAcceleration { peak_g: peak_ay / gravity, model: model.info().name });
        }
        Summary {
            model: model.info().name,
            integrator: method,
            arithmetic: model.arithmetic(),
            end_time_s: last.time,
            stop_reason,
            peak_lat_accel_mps2: peak_ay,
            peak_lat_accel_g: peak_ay / gravity,
            peak_yaw_rate_radps: self.peak_yaw_rate,
            yaw_rate_gain_per_s: gain(last.yaw_rate),
            lat_accel_gain_mps2_per_rad: gain(last.lat_accel),
            final_speed_mps: last.speed,
            distance_m: self.distance,
            cones_hit,
            cones_total: course.map_or(0, |c| c.cones.len()),
            max_path_error_m: max_err,
            rms_path_error_m: rms_err,
            steps,
            warnings,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stop_reasons_read_back_their_names() {
        for r in StopReason::ALL {
            assert_eq!(r.to_string().parse::<StopReason>(), Ok(r));
            assert_eq!(serde_json::to_string(&r).unwrap(), format!("\"{r}\""));
        }
        assert!("stopped".parse::<StopReason>().is_err());
    }
}
