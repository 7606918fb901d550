//! Scenario files: a TOML description of one run (vehicle, model, integrator, duration and stop
//! events, initial state, inputs or maneuver or driver and course, recording).
//!
//! Every key is checked (`deny_unknown_fields`): a misspelt key is an error naming the key and its
//! line. Quantities are numbers (SI) or strings with units (`"60 km/h"`, `"90 deg"`, `"1 ms"`).
//! Axes are the models' (CommonRoad): x east, y north, yaw counter-clockwise, steer left positive.
//!
//! ```toml
//! vehicle = "bmw-320i"            # preset name or path to a vehicle TOML file
//! model = "st"                    # see `vdyn models`
//! duration = "6 s"
//! low_speed = "physical"          # physical | commonroad (CommonRoad 3.0.2's low-speed switches,
//!                                 #   the longitudinal input as the acceleration itself)
//! gear = "forward"                # forward | reverse: where a positive longitudinal demand drives
//!
//! [road]
//! grade = "0 %"                   # rise along the heading, positive uphill ("6 %", "3 deg")
//!
//! [integrator]                    # optional; defaults rk4, 1 ms
//! method = "rk4"                  # euler | rk4 | dopri5
//! step = "1 ms"                   # fixed step (dopri5: output step)
//! rtol = 1e-6                     # dopri5 only
//! atol = 1e-8
//! arithmetic = "fast"             # fast | parity (st, mb: CommonRoad's rounding, bit for bit)
//!
//! [record]
//! every = 10                      # one row every 10 steps
//!
//! [stop]                          # optional stop events
//! speed_zero = true
//! cone_hit = false
//! wheel_lift = false              # mb only: a normal load reaches zero
//!
//! [initial]                       # named values of the 7-value init form (all default 0) ...
//! v = "60 km/h"                   # x, y, steer, v, yaw, yaw_rate, slip
//! # init = [0, 0, 0, 16.7, 0, 0, 0]   # ... or the 7-value form itself
//! # state = [...]                 # ... or the model's full state vector
//!
//! [steering]                      # open-loop steering maneuver
//! maneuver = "sine-with-dwell"    # constant | step | ramp | sine | sine-with-dwell | swept-sine | table
//! source = "steering-wheel"       # or road-wheel (default)
//! ratio = 15.0                    # steering ratio (else the vehicle's)
//! amplitude = "90 deg"
//! start = "1 s"
//!
//! [longitudinal]                  # open-loop drive/brake demand (commonroad: acceleration), same maneuvers
//! maneuver = "constant"
//! value = "0 m/s^2"
//!
//! # or closed loop:
//! # [driver]
//! # speed = "60 km/h"
//! # [course]
//! # type = "iso3888-2"            # iso3888-1 | iso3888-2 | circle | polyline
//!
//! # or raw inputs held constant:
//! # inputs = [0.0, 0.0]
//! # or raw inputs one row per integrator step (euler, rk4), row k held from k·step to (k+1)·step,
//! # the zero-order hold of an FMI Co-Simulation master at its communication step:
//! # held_inputs = [[0.0, 0.0], [0.01, 0.0], ...]
//! ```

use crate::Vehicle;
use crate::models::{Arithmetic, Gear, LowSpeed, ModelError, ModelOptions};
use crate::sim::course::{Course, Footprint, Iso3888, Path};
use crate::sim::driver::PurePursuit;
use crate::sim::maneuver::{Signal, SteerSource};
use crate::sim::run::{Control, Method, RunSpec, SolverSettings, StopEvents};
use crate::units::{Dimension, UnitContext, parse_quantity};
use serde::Deserialize;

/// Errors in scenario files.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// TOML syntax, unknown keys, wrong types: `origin:line:column: message`, with "did you
    /// mean" for a mistyped key.
    #[error("{message}")]
    Parse {
        /// File name.
        origin: String,
        /// The whole message, starting with the origin, line and column.
        message: String,
    },
    /// The scenario file could not be read.
    #[error("cannot read scenario `{origin}`: {message}")]
    Io {
        /// File name.
        origin: String,
        /// The operating system's reason.
        message: String,
    },
    /// The scenario's vehicle could not be loaded (unknown preset, unreadable or invalid file).
    #[error("{origin}{}: `vehicle`: {source}", position(.at))]
    Vehicle {
        /// File name of the scenario.
        origin: String,
        /// The line and column (1-based) of the `vehicle` value, when the scenario came from a file.
        at: Option<(usize, usize)>,
        /// Why the vehicle could not be loaded.
        source: crate::VehicleError,
    },
    /// A value is out of range or inconsistent: `origin:line:column: `key`: message`, the
    /// position being the key's value (or the nearest table that holds the key).
    #[error("{origin}{}: `{key}`: {message}", position(.at))]
    Invalid {
        /// File name.
        origin: String,
        /// The line and column (1-based) of the key's value in the file, when known.
        at: Option<(usize, usize)>,
        /// The key (dotted path).
        key: String,
        /// What is wrong.
        message: String,
    },
}

/// `:line:column`, or nothing.
fn position(at: &Option<(usize, usize)>) -> String {
    at.map_or(String::new(), |(line, column)| format!(":{line}:{column}"))
}

/// Where each key of a TOML text is: its dotted path (`steering.amplitude`) and the 1-based line
/// and column of its value (of the `[table]` header for a table). Keys inside arrays are not
/// indexed. Text that does not parse has no positions (its syntax error has its own).
fn key_positions(text: &str) -> std::collections::BTreeMap<String, (usize, usize)> {
    fn walk(
        text: &str,
        prefix: &str,
        table: &toml::de::DeTable<'_>,
        out: &mut std::collections::BTreeMap<String, (usize, usize)>,
    ) {
        for (key, value) in table {
            let path = if prefix.is_empty() {
                key.get_ref().to_string()
            } else {
                format!("{prefix}.{}", key.get_ref())
            };
            let start = match value.get_ref() {
                toml::de::DeValue::Table(_) => key.span().start,
                _ => value.span().start,
            };
            out.insert(path.clone(), crate::suggest::line_column(text, start));
            if let toml::de::DeValue::Table(inner) = value.get_ref() {
                walk(text, &path, inner, out);
            }
        }
    }
    let mut out = std::collections::BTreeMap::new();
    if let Ok(root) = toml::de::DeTable::parse(text) {
        walk(text, "", root.get_ref(), &mut out);
    }
    out
}

/// A quantity as written: a number (SI) or a string with a unit; its dimension is fixed later.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Raw {
    /// A number, SI.
    Num(f64),
    /// Text with a unit.
    Text(String),
}

impl Raw {
    /// The SI value, reading the text's units (`g` with `units`' gravity).
    fn si(&self, dim: Dimension, units: &UnitContext) -> Result<f64, String> {
        match self {
            Raw::Num(x) if x.is_finite() => Ok(*x),
            Raw::Num(x) => Err(format!("`{x}` is not finite")),
            Raw::Text(t) => parse_quantity(t, dim, units).map_err(|e| e.to_string()),
        }
    }
}

/// The integrator table.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct IntegratorSpec {
    /// `euler`, `rk4` (default) or `dopri5`.
    pub method: Option<String>,
    /// Step [s] (default 1 ms).
    pub step: Option<Raw>,
    /// Relative tolerance (dopri5).
    pub rtol: Option<f64>,
    /// Absolute tolerance (dopri5).
    pub atol: Option<f64>,
    /// `fast` (default) or `parity` (CommonRoad's rounding; `st`, `std` and `mb`).
    pub arithmetic: Option<String>,
}

/// The record table.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct RecordSpec {
    /// One row every N steps (default 1: every step).
    pub every: Option<usize>,
}

/// The stop table.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct StopSpec {
    /// Stop when the speed reaches zero.
    #[serde(default)]
    pub speed_zero: bool,
    /// Stop at the first cone hit.
    #[serde(default)]
    pub cone_hit: bool,
    /// Stop when a wheel lifts off (models with wheel loads: `mb`).
    #[serde(default)]
    pub wheel_lift: bool,
}

/// The initial state: named values of the 7-value init form, the form itself, or a full state.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct InitialSpec {
    /// Earth x of the reference point.
    pub x: Option<Raw>,
    /// Earth y of the reference point.
    pub y: Option<Raw>,
    /// Road-wheel steering angle.
    pub steer: Option<Raw>,
    /// Speed (also accepted as `speed`).
    #[serde(alias = "speed")]
    pub v: Option<Raw>,
    /// Yaw angle.
    pub yaw: Option<Raw>,
    /// Yaw rate.
    pub yaw_rate: Option<Raw>,
    /// CG slip angle.
    pub slip: Option<Raw>,
    /// The 7-value init form [x, y, steer, v, yaw, yaw_rate, slip] (SI).
    pub init: Option<Vec<f64>>,
    /// The model's full state vector (SI).
    pub state: Option<Vec<f64>>,
}

/// A maneuver table (`[steering]` or `[longitudinal]`); amplitudes take the table's dimension.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ManeuverSpec {
    /// `constant`, `step`, `ramp`, `sine`, `sine-with-dwell`, `swept-sine`, `table`.
    pub maneuver: String,
    /// Steering only: `steering-wheel` or `road-wheel` (default).
    pub source: Option<SteerSource>,
    /// Steering only: steering ratio (steering-wheel angle / road-wheel angle).
    pub ratio: Option<f64>,
    /// Constant value.
    pub value: Option<Raw>,
    /// Amplitude (step, sine, sine-with-dwell, swept-sine).
    pub amplitude: Option<Raw>,
    /// Start time (default 0).
    pub start: Option<Raw>,
    /// Step rise time (default 0.1 s).
    pub rise_time: Option<Raw>,
    /// Ramp rate (per second).
    pub rate: Option<Raw>,
    /// Ramp magnitude cap.
    pub max: Option<Raw>,
    /// Sine frequency (sine-with-dwell default 0.7 Hz).
    pub frequency: Option<Raw>,
    /// Sine cycles.
    pub cycles: Option<f64>,
    /// Dwell (default 0.5 s).
    pub dwell: Option<Raw>,
    /// Swept sine start frequency.
    pub f_start: Option<Raw>,
    /// Swept sine end frequency.
    pub f_end: Option<Raw>,
    /// Swept sine duration.
    pub sweep_time: Option<Raw>,
    /// Table times.
    pub times: Option<Vec<Raw>>,
    /// Table values.
    pub values: Option<Vec<Raw>>,
}

/// The driver table.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct DriverSpec {
    /// Target speed (default: the initial speed).
    pub speed: Option<Raw>,
    /// Look-ahead time (default 0.5 s).
    pub lookahead_time: Option<Raw>,
    /// Minimum look-ahead (default 4 m).
    pub lookahead_min: Option<Raw>,
    /// Speed gain [1/s] (default 1).
    pub speed_gain: Option<f64>,
}

/// The course table.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CourseSpec {
    /// `iso3888-1`, `iso3888-2`, `circle`, `polyline`.
    #[serde(rename = "type")]
    pub kind: String,
    /// Circle radius.
    pub radius: Option<Raw>,
    /// Circle direction `left` (default) or `right`.
    pub direction: Option<String>,
    /// Polyline points [[x, y], ...] in metres.
    pub points: Option<Vec<[f64; 2]>>,
    /// Straight road after an ISO course (default 30 m).
    pub run_out: Option<Raw>,
    /// Vehicle width for an ISO course (default the vehicle's body width).
    pub width: Option<Raw>,
}

/// `[road]`: the road under the vehicle.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoadSpec {
    /// Grade along the vehicle's heading, positive uphill (`"6 %"`, `"3 deg"`; default level).
    pub grade: Option<Raw>,
}

/// A scenario file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Preset name or vehicle file path (relative to the scenario file).
    pub vehicle: String,
    /// Model name.
    pub model: String,
    /// Standstill and low speed: `physical` (default) or `commonroad`.
    pub low_speed: Option<String>,
    /// `forward` (default) or `reverse`: the direction a positive longitudinal demand drives in.
    pub gear: Option<String>,
    /// The road.
    pub road: Option<RoadSpec>,
    /// End time.
    pub duration: Raw,
    /// Integrator.
    #[serde(default)]
    pub integrator: IntegratorSpec,
    /// Recording.
    #[serde(default)]
    pub record: RecordSpec,
    /// Stop events.
    #[serde(default)]
    pub stop: StopSpec,
    /// Initial state.
    #[serde(default)]
    pub initial: InitialSpec,
    /// Raw model inputs held constant.
    pub inputs: Option<Vec<f64>>,
    /// Raw model inputs, one row per integrator step, row k held over step k (a zero-order
    /// hold at the fixed step, as an FMI Co-Simulation master holds its inputs over each
    /// communication step; see [`Control::Held`]).
    pub held_inputs: Option<Vec<Vec<f64>>>,
    /// Open-loop steering.
    pub steering: Option<ManeuverSpec>,
    /// Open-loop longitudinal acceleration.
    pub longitudinal: Option<ManeuverSpec>,
    /// Path-following driver.
    pub driver: Option<DriverSpec>,
    /// Course for the driver.
    pub course: Option<CourseSpec>,
    /// The unit context the file's values are read with (the value of `g`), from
    /// [`Scenario::from_toml`].
    #[serde(skip)]
    pub units: UnitContext,
    /// The name of the file in errors.
    #[serde(skip)]
    origin: String,
    /// The directory a relative vehicle path is resolved against ([`Scenario::load`]).
    #[serde(skip)]
    base: Option<std::path::PathBuf>,
    /// Where each key is in the text ([`Scenario::from_toml`]), for the positions of errors.
    #[serde(skip)]
    positions: std::collections::BTreeMap<String, (usize, usize)>,
}

/// The names of CommonRoad's 7-value core state ([`Initial::Core`]), in order; the keys of the
/// scenario's `[initial]` table and the `init.<name>` of a sweep.
pub const CORE_NAMES: [&str; 7] = ["x", "y", "steer", "v", "yaw", "yaw_rate", "slip"];

/// The dimensions of CommonRoad's 7-value core state, in the order of [`CORE_NAMES`]: positions
/// [m], steering angle [rad], speed [m/s], yaw angle [rad], yaw rate [rad/s], slip angle [rad].
pub const CORE_DIMENSIONS: [Dimension; 7] = [
    Dimension::Length,
    Dimension::Length,
    Dimension::Angle,
    Dimension::Velocity,
    Dimension::Angle,
    Dimension::AngularVelocity,
    Dimension::Angle,
];

/// The initial condition, before the model turns it into a state.
#[derive(Debug, Clone, PartialEq)]
pub enum Initial {
    /// CommonRoad's 7-value core state [x, y, steer, v, yaw, yaw_rate, slip], which each
    /// model's `init` completes to its own state.
    Core([f64; 7]),
    /// A full state vector.
    State(Vec<f64>),
}

impl Scenario {
    /// Parses scenario text; `origin` names the file in errors, `units` gives the value of the
    /// unit `g` in it.
    ///
    /// # Errors
    ///
    /// [`ScenarioError::Parse`] with `origin:line:column` for syntax, unknown keys and types.
    pub fn from_toml(text: &str, origin: &str, units: &UnitContext) -> Result<Self, ScenarioError> {
        let scenario: Scenario = toml::from_str(text).map_err(|e| ScenarioError::Parse {
            origin: origin.to_string(),
            message: one_line(&crate::suggest::describe_toml_error(origin, text, &e)),
        })?;
        Ok(Scenario { units: *units, origin: origin.to_string(), positions: key_positions(text), ..scenario })
    }

    /// The scenario without the positions of its keys: for a scenario built from text its user
    /// never saw (a front end's keyword arguments), whose errors then name the key alone.
    pub fn unlocated(mut self) -> Self {
        self.positions.clear();
        self
    }

    /// The line and column of `key`'s value in the scenario's text (a dotted path), or of the
    /// nearest table that holds it; `None` for a key the text does not have.
    pub fn position(&self, key: &str) -> Option<(usize, usize)> {
        let mut k = key;
        loop {
            if let Some(p) = self.positions.get(k) {
                return Some(*p);
            }
            k = &k[..k.rfind('.')?];
        }
    }

    /// `e` with the position of its key in this scenario's text, when it has none yet.
    pub fn locate(&self, e: ScenarioError) -> ScenarioError {
        match e {
            ScenarioError::Invalid { origin, at: None, key, message } => {
                let at = self.position(&key);
                ScenarioError::Invalid { origin, at, key, message }
            }
            ScenarioError::Vehicle { origin, at: None, source } => {
                ScenarioError::Vehicle { origin, at: self.position("vehicle"), source }
            }
            other => other,
        }
    }

    /// Reads and parses a scenario file. A vehicle path in it is relative to the file's directory
    /// ([`Scenario::load_vehicle`]); `units` gives the value of the unit `g` in it.
    ///
    /// # Errors
    ///
    /// [`ScenarioError::Io`] when the file cannot be read; [`ScenarioError::Parse`] with
    /// `file:line:column` for syntax, unknown keys (with the nearest known key) and types.
    ///
    /// ```
    /// use vdyn::UnitContext;
    /// use vdyn::sim::Scenario;
    /// let dir = std::env::temp_dir().join(format!("vdyn-doc-load-{}", std::process::id()));
    /// std::fs::create_dir_all(&dir)?;
    /// let file = dir.join("step.toml");
    /// std::fs::write(&file, "vehicle = \"bmw-320i\"\nmodel = \"st\"\nduration = \"1 s\"\n")?;
    /// let scenario = Scenario::load(&file, &UnitContext::default())?;
    /// assert_eq!(scenario.model, "st");
    /// std::fs::write(&file, "vehicle = \"bmw-320i\"\nmodel = \"st\"\nduraton = \"1 s\"\n")?;
    /// let e = Scenario::load(&file, &UnitContext::default()).unwrap_err().to_string();
    /// assert!(e.contains("step.toml:3:1: unknown key `duraton`"), "{e}");
    /// # std::fs::remove_dir_all(&dir)?;
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn load(path: &std::path::Path, units: &UnitContext) -> Result<Self, ScenarioError> {
        let origin = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| ScenarioError::Io { origin: origin.clone(), message: e.to_string() })?;
        let scenario = Scenario::from_toml(&text, &origin, units)?;
        let base = path.parent().map(std::path::Path::to_path_buf);
        Ok(Scenario { base, ..scenario })
    }

    /// The file name used in errors (the path given to [`Scenario::load`], or the origin given
    /// to [`Scenario::from_toml`]).
    pub fn origin(&self) -> &str {
        &self.origin
    }

    /// Loads the scenario's vehicle: a preset by name, or a vehicle file. For a scenario from
    /// [`Scenario::load`], a relative path is resolved against the scenario file's directory
    /// first, then against the working directory.
    ///
    /// # Errors
    ///
    /// [`ScenarioError::Vehicle`] naming the scenario file and the key `vehicle`, with the
    /// vehicle's own error (unknown preset, unreadable file, bad value with its line).
    pub fn load_vehicle(&self) -> Result<Vehicle, ScenarioError> {
        let spec = &self.vehicle;
        let resolved = match &self.base {
            Some(base) if crate::vehicle::find_preset(spec).is_none() => {
                let candidate = base.join(spec);
                if candidate.exists() { candidate.display().to_string() } else { spec.clone() }
            }
            _ => spec.clone(),
        };
        Vehicle::load(&resolved, &self.units).map_err(|source| ScenarioError::Vehicle {
            origin: self.origin.clone(),
            at: self.position("vehicle"),
            source,
        })
    }

    /// The scenario with `dir` as the folder its vehicle path is relative to, as for a scenario
    /// loaded from a file in `dir` ([`Scenario::load`]); for scenarios built from text.
    pub fn with_base(mut self, dir: &std::path::Path) -> Self {
        self.base = Some(dir.to_path_buf());
        self
    }

    fn invalid(origin: &str, key: &str, message: impl Into<String>) -> ScenarioError {
        ScenarioError::Invalid {
            origin: origin.to_string(),
            at: None,
            key: key.to_string(),
            message: message.into(),
        }
    }

    /// The initial condition.
    ///
    /// # Errors
    ///
    /// [`ScenarioError::Invalid`] naming the key and its position in the file.
    pub fn initial(&self, origin: &str) -> Result<Initial, ScenarioError> {
        self.initial_unlocated(origin).map_err(|e| self.locate(e))
    }

    fn initial_unlocated(&self, origin: &str) -> Result<Initial, ScenarioError> {
        let i = &self.initial;
        if let Some(s) = &i.state {
            return Ok(Initial::State(s.clone()));
        }
        if let Some(v) = &i.init {
            let arr: [f64; 7] = v.as_slice().try_into().map_err(|_| {
                Self::invalid(
                    origin,
                    "initial.init",
                    format!("needs 7 values [x, y, steer, v, yaw, yaw_rate, slip], got {}", v.len()),
                )
            })?;
            return Ok(Initial::Core(arr));
        }
        let get = |key: &str, r: &Option<Raw>, dim| -> Result<f64, ScenarioError> {
            r.as_ref().map_or(Ok(0.0), |r| {
                r.si(dim, &self.units).map_err(|m| Self::invalid(origin, &format!("initial.{key}"), m))
            })
        };
        Ok(Initial::Core([
            get("x", &i.x, Dimension::Length)?,
            get("y", &i.y, Dimension::Length)?,
            get("steer", &i.steer, Dimension::Angle)?,
            get("v", &i.v, Dimension::Velocity)?,
            get("yaw", &i.yaw, Dimension::Angle)?,
            get("yaw_rate", &i.yaw_rate, Dimension::AngularVelocity)?,
            get("slip", &i.slip, Dimension::Angle)?,
        ]))
    }

    /// Builds the run description for `vehicle`; `initial_speed` [m/s] is the driver's default.
    ///
    /// # Errors
    ///
    /// [`ScenarioError::Invalid`] naming the key and its position in the file.
    pub fn run_spec(
        &self,
        vehicle: &Vehicle,
        initial_speed: f64,
        origin: &str,
    ) -> Result<RunSpec, ScenarioError> {
        self.run_spec_unlocated(vehicle, initial_speed, origin).map_err(|e| self.locate(e))
    }

    fn run_spec_unlocated(
        &self,
        vehicle: &Vehicle,
        initial_speed: f64,
        origin: &str,
    ) -> Result<RunSpec, ScenarioError> {
        let inv = |k: &str, m: String| Self::invalid(origin, k, m);
        let duration = self.duration.si(Dimension::Time, &self.units).map_err(|m| inv("duration", m))?;
        if duration <= 0.0 {
            return Err(inv("duration", format!("{duration} s must be positive")));
        }
        let method = match self.integrator.method.as_deref() {
            None => Method::Rk4,
            Some(m) => m.parse::<Method>().map_err(|_| {
                inv(
                    "integrator.method",
                    format!(
                        "`{m}` is not one of euler, rk4, dopri5{}",
                        crate::suggest::hint_among(m, "euler, rk4, dopri5")
                    ),
                )
            })?,
        };
        let step = match &self.integrator.step {
            Some(r) => r.si(Dimension::Time, &self.units).map_err(|m| inv("integrator.step", m))?,
            None => 0.001,
        };
        if step <= 0.0 {
            return Err(inv("integrator.step", format!("{step} s must be positive")));
        }
        let arithmetic = match self.integrator.arithmetic.as_deref() {
            None => Arithmetic::Fast,
            Some(a) => Arithmetic::parse(a).ok_or_else(|| {
                inv(
                    "integrator.arithmetic",
                    format!(
                        "`{a}` is not one of {}{}",
                        Arithmetic::NAMES,
                        crate::suggest::hint_among(a, Arithmetic::NAMES)
                    ),
                )
            })?,
        };
        let low_speed = match self.low_speed.as_deref() {
            None => LowSpeed::default(),
            Some(name) => name.parse().map_err(|_| {
                inv(
                    "low_speed",
                    format!(
                        "`{name}` is not one of {}{}",
                        LowSpeed::NAMES,
                        crate::suggest::hint_among(name, LowSpeed::NAMES)
                    ),
                )
            })?,
        };
        let gear = match self.gear.as_deref() {
            None => Gear::default(),
            Some(name) => name.parse().map_err(|_| {
                inv(
                    "gear",
                    format!(
                        "`{name}` is not one of {}{}",
                        Gear::NAMES,
                        crate::suggest::hint_among(name, Gear::NAMES)
                    ),
                )
            })?,
        };
        let grade = match self.road.as_ref().and_then(|r| r.grade.as_ref()) {
            Some(r) => r.si(Dimension::Angle, &self.units).map_err(|m| inv("road.grade", m))?,
            None => 0.0,
        };
        if let Err(e) = (ModelOptions { grade, ..ModelOptions::default() }).validate() {
            let message = match e {
                ModelError::InvalidOption { expected, .. } => format!("{grade} rad: expected {expected}"),
                other => other.to_string(),
            };
            return Err(inv("road.grade", message));
        }
        let d = SolverSettings::default();
        let solver = SolverSettings {
            method,
            step,
            record_every: self.record.every.unwrap_or(1),
            rtol: self.integrator.rtol.unwrap_or(d.rtol),
            atol: self.integrator.atol.unwrap_or(d.atol),
            arithmetic,
            low_speed,
            gear,
            grade,
        };
        if solver.record_every == 0 {
            return Err(inv("record.every", "must be at least 1".to_string()));
        }
        let open = self.steering.is_some() || self.longitudinal.is_some();
        let closed = self.driver.is_some() || self.course.is_some();
        let raw = self.inputs.is_some();
        let held = self.held_inputs.is_some();
        if [open, closed, raw, held].iter().filter(|b| **b).count() > 1 {
            return Err(inv(
                if held { "held_inputs" } else { "inputs" },
                "give only one of: `inputs`, `held_inputs`, open-loop `[steering]`/`[longitudinal]`, or `[driver]` with `[course]`".to_string(),
            ));
        }
        let control = if let Some(u) = &self.inputs {
            Control::Raw(u.clone())
        } else if let Some(rows) = &self.held_inputs {
            if method.fixed().is_none() {
                return Err(inv(
                    "held_inputs",
                    "held inputs (one row per step) need `integrator.method` euler or rk4".to_string(),
                ));
            }
            Control::Held(rows.clone())
        } else if closed {
            let (Some(dr), Some(c)) = (&self.driver, &self.course) else {
                return Err(inv(
                    "driver",
                    "a closed-loop run needs both `[driver]` and `[course]`".to_string(),
                ));
            };
            let course = build_course(c, vehicle, origin, &self.units)?;
            let q = |k: &str, r: &Option<Raw>, dim, default: f64| -> Result<f64, ScenarioError> {
                r.as_ref().map_or(Ok(default), |r| {
                    r.si(dim, &self.units).map_err(|m| inv(&format!("driver.{k}"), m))
                })
            };
            let driver = PurePursuit {
                wheelbase: vehicle.wheelbase(),
                cg_to_rear_axle: vehicle.cg_to_rear_axle,
                lookahead_time: q("lookahead_time", &dr.lookahead_time, Dimension::Time, 0.5)?,
                lookahead_min: q("lookahead_min", &dr.lookahead_min, Dimension::Length, 4.0)?,
                max_steer: vehicle.steering.max_angle.abs().min(vehicle.steering.min_angle.abs()),
                target_speed: q("speed", &dr.speed, Dimension::Velocity, initial_speed)?,
                speed_gain: dr.speed_gain.unwrap_or(1.0),
                max_accel: vehicle.longitudinal.max_accel.min(3.0),
                max_brake: vehicle.longitudinal.max_accel,
            };
            Control::Driver { driver, course: Box::new(course) }
        } else {
            let steer = self
                .steering
                .as_ref()
                .map(|m| {
                    let sig = build_signal(m, "steering", Dimension::Angle, Dimension::AngularVelocity, origin, &self.units)?;
                    let factor = match m.source.unwrap_or_default() {
                        SteerSource::RoadWheel => 1.0,
                        SteerSource::SteeringWheel => {
                            let ratio = m.ratio.or(vehicle.steering.steering_ratio).ok_or_else(|| {
                                inv("steering.ratio", "a steering-wheel angle needs a steering ratio (here or in the vehicle's [steering] steering_ratio)".to_string())
                            })?;
                            if ratio <= 0.0 {
                                return Err(inv("steering.ratio", format!("{ratio} must be positive")));
                            }
                            1.0 / ratio
                        }
                    };
                    Ok(scale(sig, factor))
                })
                .transpose()?;
            let accel = self
                .longitudinal
                .as_ref()
                .map(|m| {
                    build_signal(
                        m,
                        "longitudinal",
                        Dimension::Acceleration,
                        Dimension::Jerk,
                        origin,
                        &self.units,
                    )
                })
                .transpose()?;
            Control::OpenLoop { steer, accel }
        };
        let footprint = Some(Footprint::of(vehicle));
        Ok(RunSpec {
            solver,
            duration,
            stop: StopEvents {
                speed_zero: self.stop.speed_zero,
                cone_hit: self.stop.cone_hit,
                wheel_lift: self.stop.wheel_lift,
            },
            control,
            footprint,
        })
    }
}

/// The parser's first line (where) and last line (what), without the source excerpt.
fn one_line(msg: &str) -> String {
    let lines: Vec<&str> = msg.lines().map(str::trim).filter(|l| !l.is_empty()).collect();
    match (lines.first(), lines.last()) {
        (Some(a), Some(b)) if lines.len() > 1 => format!("{a}: {}", b.trim_start_matches('^').trim()),
        _ => msg.trim().to_string(),
    }
}

fn scale(sig: Signal, k: f64) -> Signal {
    match sig {
        Signal::Constant { value } => Signal::Constant { value: value * k },
        Signal::Step { start, amplitude, rise_time } => {
            Signal::Step { start, amplitude: amplitude * k, rise_time }
        }
        Signal::Ramp { start, rate, max } => Signal::Ramp { start, rate: rate * k, max: max.map(|m| m * k) },
        Signal::Sine { start, amplitude, frequency, cycles } => {
            Signal::Sine { start, amplitude: amplitude * k, frequency, cycles }
        }
        Signal::SineWithDwell { start, amplitude, frequency, dwell } => {
            Signal::SineWithDwell { start, amplitude: amplitude * k, frequency, dwell }
        }
        Signal::SweptSine { start, amplitude, f_start, f_end, duration } => {
            Signal::SweptSine { start, amplitude: amplitude * k, f_start, f_end, duration }
        }
        Signal::Table { times, values } => {
            Signal::Table { times, values: values.into_iter().map(|v| v * k).collect() }
        }
    }
}

fn build_signal(
    m: &ManeuverSpec,
    table: &str,
    dim: Dimension,
    rate_dim: Dimension,
    origin: &str,
    units: &UnitContext,
) -> Result<Signal, ScenarioError> {
    let key = |k: &str| format!("{table}.{k}");
    let inv = |k: &str, msg: String| Scenario::invalid(origin, &key(k), msg);
    let need = |k: &str, r: &Option<Raw>, d: Dimension| -> Result<f64, ScenarioError> {
        match r {
            Some(r) => r.si(d, units).map_err(|msg| inv(k, msg)),
            None => Err(inv(k, format!("maneuver `{}` needs `{k}`", m.maneuver))),
        }
    };
    let or = |k: &str, r: &Option<Raw>, d: Dimension, default: f64| -> Result<f64, ScenarioError> {
        match r {
            Some(r) => r.si(d, units).map_err(|msg| inv(k, msg)),
            None => Ok(default),
        }
    };
    let start = or("start", &m.start, Dimension::Time, 0.0)?;
    let sig = match m.maneuver.as_str() {
        "constant" => Signal::Constant { value: need("value", &m.value, dim)? },
        "step" => Signal::Step {
            start,
            amplitude: need("amplitude", &m.amplitude, dim)?,
            rise_time: or("rise_time", &m.rise_time, Dimension::Time, 0.1)?,
        },
        "ramp" => Signal::Ramp {
            start,
            rate: need("rate", &m.rate, rate_dim)?,
            max: m.max.as_ref().map(|r| r.si(dim, units).map_err(|msg| inv("max", msg))).transpose()?,
        },
        "sine" => Signal::Sine {
            start,
            amplitude: need("amplitude", &m.amplitude, dim)?,
            frequency: need("frequency", &m.frequency, Dimension::Frequency)?,
            cycles: m.cycles,
        },
        "sine-with-dwell" => Signal::SineWithDwell {
            start,
            amplitude: need("amplitude", &m.amplitude, dim)?,
            frequency: or("frequency", &m.frequency, Dimension::Frequency, 0.7)?,
            dwell: or("dwell", &m.dwell, Dimension::Time, 0.5)?,
        },
        "swept-sine" => Signal::SweptSine {
            start,
            amplitude: need("amplitude", &m.amplitude, dim)?,
            f_start: need("f_start", &m.f_start, Dimension::Frequency)?,
            f_end: need("f_end", &m.f_end, Dimension::Frequency)?,
            duration: need("sweep_time", &m.sweep_time, Dimension::Time)?,
        },
        "table" => {
            let (Some(t), Some(v)) = (&m.times, &m.values) else {
                return Err(inv("times", "a table needs `times` and `values`".to_string()));
            };
            let times = t
                .iter()
                .map(|r| r.si(Dimension::Time, units).map_err(|msg| inv("times", msg)))
                .collect::<Result<_, _>>()?;
            let values = v
                .iter()
                .map(|r| r.si(dim, units).map_err(|msg| inv("values", msg)))
                .collect::<Result<_, _>>()?;
            Signal::Table { times, values }
        }
        other => {
            return Err(inv(
                "maneuver",
                format!(
                    "`{other}` is not one of constant, step, ramp, sine, sine-with-dwell, swept-sine, table{}",
                    crate::suggest::hint_among(
                        other,
                        "constant, step, ramp, sine, sine-with-dwell, swept-sine, table"
                    )
                ),
            ));
        }
    };
    sig.validate().map_err(|msg| inv("maneuver", msg))?;
    Ok(sig)
}

fn build_course(
    c: &CourseSpec,
    vehicle: &Vehicle,
    origin: &str,
    units: &UnitContext,
) -> Result<Course, ScenarioError> {
    let inv = |k: &str, msg: String| Scenario::invalid(origin, &format!("course.{k}"), msg);
    let run_out = match &c.run_out {
        Some(r) => r.si(Dimension::Length, units).map_err(|m| inv("run_out", m))?,
        None => 30.0,
    };
    let width = match &c.width {
        Some(r) => r.si(Dimension::Length, units).map_err(|m| inv("width", m))?,
        None => vehicle.body.width,
    };
    match c.kind.as_str() {
        "iso3888-1" => Course::iso3888(Iso3888::Part1, width, run_out).map_err(|m| inv("width", m)),
        "iso3888-2" => Course::iso3888(Iso3888::Part2, width, run_out).map_err(|m| inv("width", m)),
        "circle" => {
            let r = c.radius.as_ref().ok_or_else(|| inv("radius", "a circle needs `radius`".to_string()))?;
            let r = r.si(Dimension::Length, units).map_err(|m| inv("radius", m))?;
            let left = match c.direction.as_deref() {
                None | Some("left") => true,
                Some("right") => false,
                Some(o) => return Err(inv("direction", format!("`{o}` is not left or right"))),
            };
            let segs = ((2.0 * std::f64::consts::PI * r / 0.25).ceil() as usize).clamp(64, 100_000);
            let p = Path::circle(r, left, segs).map_err(|m| inv("radius", m))?;
            Ok(Course::path_only("circle", p))
        }
        "polyline" => {
            let pts =
                c.points.clone().ok_or_else(|| inv("points", "a polyline needs `points`".to_string()))?;
            let p = Path::new(pts, false).map_err(|m| inv("points", m))?;
            Ok(Course::path_only("polyline", p))
        }
        o => Err(inv(
            "type",
            format!(
                "`{o}` is not one of iso3888-1, iso3888-2, circle, polyline{}",
                crate::suggest::hint_among(o, "iso3888-1, iso3888-2, circle, polyline")
            ),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"
vehicle = "bmw-320i"
model = "st"
duration = "3 s"
[initial]
v = "60 km/h"
[steering]
maneuver = "sine-with-dwell"
source = "steering-wheel"
ratio = 15.0
amplitude = "90 deg"
start = "0.5 s"
"#;

    #[test]
    fn a_good_file_builds_an_open_loop_run() {
        let s = Scenario::from_toml(GOOD, "good.toml", &UnitContext::default()).unwrap();
        let v = Vehicle::preset("bmw-320i").unwrap();
        let Initial::Core(init) = s.initial("good.toml").unwrap() else { panic!() };
        assert!((init[3] - 60.0 / 3.6).abs() < 1e-12);
        let spec = s.run_spec(&v, init[3], "good.toml").unwrap();
        let Control::OpenLoop { steer: Some(sig), .. } = spec.control else { panic!() };
        // 90° at the steering wheel over a ratio of 15 is 6° at the road wheel, left first.
        assert!((sig.value(0.5 + 1.0 / 2.8) - 6f64.to_radians()).abs() < 1e-12);
    }

    #[test]
    fn load_resolves_the_vehicle_against_the_file_and_names_the_key() {
        let dir = std::env::temp_dir().join(format!("vdyn-scenario-load-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("cars")).unwrap();
        std::fs::write(dir.join("cars/car.toml"), Vehicle::preset("bmw-320i").unwrap().to_toml()).unwrap();
        let file = dir.join("run.toml");
        std::fs::write(&file, GOOD.replace("\"bmw-320i\"", "\"cars/car.toml\"")).unwrap();
        let s = Scenario::load(&file, &UnitContext::default()).unwrap();
        assert_eq!(s.origin(), file.display().to_string());
        assert_eq!(s.load_vehicle().unwrap(), Vehicle::preset("bmw-320i").unwrap());
        std::fs::write(&file, GOOD.replace("\"bmw-320i\"", "\"cars/nope.toml\"")).unwrap();
        let e = Scenario::load(&file, &UnitContext::default()).unwrap().load_vehicle().unwrap_err();
        let e = e.to_string();
        assert!(
            e.starts_with(&format!("{}:2:11: `vehicle`: cannot read `cars/nope.toml`", file.display())),
            "{e}"
        );
        let missing = Scenario::load(&dir.join("absent.toml"), &UnitContext::default()).unwrap_err();
        assert!(missing.to_string().starts_with("cannot read scenario `"), "{missing}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn unknown_keys_name_the_key_and_line() {
        let bad = GOOD.replace("ratio = 15.0", "ratoi = 15.0");
        let e = Scenario::from_toml(&bad, "bad.toml", &UnitContext::default()).unwrap_err().to_string();
        assert!(e.starts_with("bad.toml:10:1: unknown key `ratoi`, did you mean `ratio`?"), "{e}");
    }

    #[test]
    fn bad_values_name_the_key() {
        let bad = GOOD.replace("\"90 deg\"", "\"90 kg\"");
        let s = Scenario::from_toml(&bad, "bad.toml", &UnitContext::default()).unwrap();
        let v = Vehicle::preset("bmw-320i").unwrap();
        let e = s.run_spec(&v, 0.0, "bad.toml").unwrap_err().to_string();
        assert!(e.contains("steering.amplitude"), "{e}");
    }

    /// The 1-based line and column of the first `needle` in `text`, found by searching the text.
    fn found(text: &str, needle: &str) -> String {
        let (n, line) = text.lines().enumerate().find(|(_, l)| l.contains(needle)).unwrap();
        format!(":{}:{}:", n + 1, line.find(needle).unwrap() + 1)
    }

    #[test]
    fn bad_values_carry_the_line_and_column_of_their_value() {
        let v = Vehicle::preset("bmw-320i").unwrap();
        let cases = [
            // (replace, by, the value the error points at, the key it names)
            ("\"90 deg\"", "\"90 kg\"", "\"90 kg\"", "`steering.amplitude`"),
            ("\"sine-with-dwell\"", "\"sine-with-dwel\"", "\"sine-with-dwel\"", "`steering.maneuver`"),
            ("\"60 km/h\"", "\"60 km\"", "\"60 km\"", "`initial.v`"),
            ("\"3 s\"", "\"-3 s\"", "\"-3 s\"", "`duration`"),
        ];
        for (from, to, at, key) in cases {
            let bad = GOOD.replace(from, to);
            let s = Scenario::from_toml(&bad, "bad.toml", &UnitContext::default()).unwrap();
            let e =
                s.initial("bad.toml").and_then(|_| s.run_spec(&v, 0.0, "bad.toml")).unwrap_err().to_string();
            let want = format!("bad.toml{} {key}", found(&bad, at));
            assert!(e.starts_with(&want), "{e} (expected it to start with {want})");
        }
        // A key the file does not have points at the table that should hold it.
        let no_ratio = GOOD.replace("ratio = 15.0\n", "");
        let s = Scenario::from_toml(&no_ratio, "r.toml", &UnitContext::default()).unwrap();
        // (the preset has no steering_ratio of its own)
        let e = s.run_spec(&Vehicle::preset("ford-escort").unwrap(), 0.0, "r.toml").unwrap_err().to_string();
        assert!(e.starts_with(&format!("r.toml{} `steering.ratio`", found(&no_ratio, "steering"))), "{e}");
        // Without positions (a front end's own text), the key alone.
        let bad = GOOD.replace("\"90 deg\"", "\"90 kg\"");
        let s = Scenario::from_toml(&bad, "keywords", &UnitContext::default()).unwrap().unlocated();
        let e = s.run_spec(&v, 0.0, "keywords").unwrap_err().to_string();
        assert!(e.starts_with("keywords: `steering.amplitude`"), "{e}");
    }

    #[test]
    fn held_inputs_are_one_row_per_fixed_step_and_exclusive() {
        let v = Vehicle::preset("bmw-320i").unwrap();
        let base = "vehicle = \"bmw-320i\"\nmodel = \"st\"\nduration = \"2 ms\"\nheld_inputs = [[0.1, 0], [0.2, 1]]\n";
        let spec = |text: &str| {
            let s = Scenario::from_toml(text, "h.toml", &UnitContext::default()).unwrap().unlocated();
            s.run_spec(&v, 0.0, "h.toml")
        };
        let Control::Held(rows) = spec(base).unwrap().control else { panic!("not held") };
        assert_eq!(rows, vec![vec![0.1, 0.0], vec![0.2, 1.0]]);
        let e = spec(&format!("{base}[integrator]\nmethod = \"dopri5\"\n")).unwrap_err().to_string();
        assert!(e.contains("`held_inputs`") && e.contains("euler or rk4"), "{e}");
        let e = spec(&format!("{base}inputs = [0, 0]\n")).unwrap_err().to_string();
        assert!(e.contains("`held_inputs`") && e.contains("give only one of"), "{e}");
    }

    #[test]
    fn a_model_its_inputs_and_its_state_are_checked_where_they_are_written() {
        let v = Vehicle::preset("bmw-320i").unwrap();
        let base = "vehicle = \"bmw-320i\"\nmodel = \"st\"\nduration = \"1 s\"\n";
        let prepare = |text: &str| {
            let s = Scenario::from_toml(text, "s.toml", &UnitContext::default()).unwrap();
            crate::sim::job::prepare(&s, &v, "s.toml").map(|_| ()).unwrap_err().to_string()
        };
        let text = format!("{base}inputs = [0]\n");
        let e = prepare(&text);
        assert_eq!(
            e,
            format!(
                "s.toml{} `inputs`: model `st`: expects 2 inputs (steer_rate, accel), got 1",
                found(&text, "[0]")
            )
        );
        let text = base.replace("\"st\"", "\"stt\"") + "inputs = [0, 0]\n";
        let e = prepare(&text);
        assert!(
            e.starts_with(&format!("s.toml{} `model`: unknown model `stt`", found(&text, "\"stt\""))),
            "{e}"
        );
        let text = format!("{base}[initial]\nstate = [1, 2, 3]\n");
        let e = prepare(&text);
        assert!(
            e.starts_with(&format!(
                "s.toml{} `initial.state`: model `st`: has 7 states",
                found(&text, "[1, 2, 3]")
            )),
            "{e}"
        );
        assert!(e.ends_with("got 3"), "{e}");
    }

    #[test]
    fn the_arithmetic_is_fast_unless_the_file_asks_for_parity() {
        let v = Vehicle::preset("bmw-320i").unwrap();
        let spec = |text: &str| {
            Scenario::from_toml(text, "a.toml", &UnitContext::default()).unwrap().run_spec(&v, 0.0, "a.toml")
        };
        assert_eq!(spec(GOOD).unwrap().solver.arithmetic, Arithmetic::Fast);
        let parity = format!("{GOOD}[integrator]\narithmetic = \"parity\"\n");
        assert_eq!(spec(&parity).unwrap().solver.arithmetic, Arithmetic::Parity);
        let e = spec(&parity.replace("parity", "exact")).unwrap_err().to_string();
        assert!(
            e.contains("integrator.arithmetic") && e.contains("`exact`") && e.contains("fast, parity"),
            "{e}"
        );
    }
}
