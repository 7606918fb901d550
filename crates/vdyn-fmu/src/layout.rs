//! What an FMU carries and exposes: its configuration (`resources/vdyn-fmu.toml` beside
//! `resources/vehicle.toml`) and its variables with their value references.
//!
//! Value references (FMI 2.0 §2.2.7), all of type Real:
//!
//! | range | variables | causality |
//! |---|---|---|
//! | 1 + i | the model's states, in model order | output (continuous) |
//! | 1001 + i | their time derivatives `der(<state>)` | local (continuous) |
//! | 2001 + i | the model's inputs | input (continuous) |
//! | 3001 + i | the standard outputs ([`OUTPUTS`]) | output (continuous) |
//! | 4001 + i | the initial condition, CommonRoad's core state ([`vdyn::sim::CORE_NAMES`]) `init.<name>` | parameter (fixed) |
//! | 5001 + i | the vehicle's parameters ([`crate::params`]) | parameter (fixed) |

use crate::params::{Parameter, parameters};
use serde::{Deserialize, Serialize};
use vdyn::Vehicle;
use vdyn::models::{Arithmetic, LowSpeed, ModelKind, StandardOutputs};

/// The file in `resources/` that names the model and the solver.
pub const CONFIG_FILE: &str = "vdyn-fmu.toml";
/// The file in `resources/` that holds the vehicle (SI numbers, as `vdyn vehicles --show` prints).
pub const VEHICLE_FILE: &str = "vehicle.toml";
/// The shared library's file name inside `binaries/linux64/` (the `modelIdentifier` plus `.so`).
pub const MODEL_IDENTIFIER: &str = "vdyn_fmu";

/// The integrator a Co-Simulation FMU steps with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CsMethod {
    /// Explicit Euler with a fixed step.
    Euler,
    /// Classical Runge–Kutta of order 4 with a fixed step.
    Rk4,
    /// Dormand–Prince 5(4) with error control (vdyn's `Dopri5`), restarted at every
    /// communication point.
    Dopri5,
}

impl CsMethod {
    /// The names, for help texts and errors.
    pub const NAMES: &'static str = "euler, rk4, dopri5";

    /// The method named `euler`, `rk4` or `dopri5`.
    pub fn parse(name: &str) -> Option<Self> {
        match name {
            "euler" => Some(Self::Euler),
            "rk4" => Some(Self::Rk4),
            "dopri5" => Some(Self::Dopri5),
            _ => None,
        }
    }

    /// The name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Euler => "euler",
            Self::Rk4 => "rk4",
            Self::Dopri5 => "dopri5",
        }
    }
}

/// The FMU's configuration, `resources/vdyn-fmu.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// The model's name (`st`, `mb`, …; see `vdyn models`).
    pub model: String,
    /// `physical` or `commonroad` (see [`vdyn::models::LowSpeed`]).
    pub low_speed: String,
    /// `fast` or `parity` (see [`vdyn::models::Arithmetic`]).
    pub arithmetic: String,
    /// The Co-Simulation integrator.
    pub method: CsMethod,
    /// The largest internal step of the fixed-step methods [s]; 0: one step per communication
    /// step (the step is the host's communication step).
    pub max_step: f64,
    /// Relative tolerance of `dopri5`.
    pub rtol: f64,
    /// Absolute tolerance of `dopri5`.
    pub atol: f64,
    /// The `guid` of the FMU's modelDescription.xml, which the host passes to
    /// `fmi2Instantiate`: a different one means the description and the resources disagree.
    /// Empty: not checked.
    #[serde(default)]
    pub guid: String,
    /// Whether the FMU offers Model Exchange (`fmi2Instantiate` refuses the interfaces the
    /// FMU does not offer).
    #[serde(default = "yes")]
    pub model_exchange: bool,
    /// Whether the FMU offers Co-Simulation.
    #[serde(default = "yes")]
    pub co_simulation: bool,
}

fn yes() -> bool {
    true
}

/// The configuration, checked: the model kind and options parsed.
#[derive(Debug, Clone, PartialEq)]
pub struct Checked {
    /// The model.
    pub kind: ModelKind,
    /// The low-speed formulation.
    pub low_speed: LowSpeed,
    /// The arithmetic.
    pub arithmetic: Arithmetic,
    /// The configuration as written.
    pub config: Config,
}

impl Config {
    /// The defaults for `model`: RK4 with one step per communication step, the physical
    /// low-speed formulation, the fast arithmetic, DOPRI5 tolerances 1e-6 / 1e-8.
    pub fn new(model: &str) -> Self {
        Config {
            model: model.to_string(),
            low_speed: "physical".into(),
            arithmetic: "fast".into(),
            method: CsMethod::Rk4,
            max_step: 0.0,
            rtol: 1e-6,
            atol: 1e-8,
            guid: String::new(),
            model_exchange: true,
            co_simulation: true,
        }
    }

    /// Parses and checks the model name, the options and the solver numbers.
    ///
    /// # Errors
    ///
    /// A one-line message naming the key, the value and what was expected.
    pub fn check(&self) -> Result<Checked, String> {
        let kind = ModelKind::from_name(&self.model).map_err(|e| format!("`model`: {e}"))?;
        let low_speed: LowSpeed = self.low_speed.parse().map_err(|e| format!("`low_speed`: {e}"))?;
        let arithmetic: Arithmetic = self.arithmetic.parse().map_err(|e| format!("`arithmetic`: {e}"))?;
        if !(self.max_step >= 0.0 && self.max_step.is_finite()) {
            return Err(format!(
                "`max_step` = {} is invalid: expected 0 or a positive time [s]",
                self.max_step
            ));
        }
        for (key, v) in [("rtol", self.rtol), ("atol", self.atol)] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(format!("`{key}` = {v} is invalid: expected a positive number"));
            }
        }
        Ok(Checked { kind, low_speed, arithmetic, config: self.clone() })
    }

    /// The configuration from the text of `resources/vdyn-fmu.toml`.
    ///
    /// # Errors
    ///
    /// The TOML error, or the error of [`Config::check`].
    pub fn from_toml(text: &str) -> Result<Checked, String> {
        let c: Config = toml::from_str(text).map_err(|e| format!("{CONFIG_FILE}: {}", e.message()))?;
        c.check().map_err(|e| format!("{CONFIG_FILE}: {e}"))
    }

    /// The configuration as TOML text.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }
}

/// The standard outputs of every model (the run file's derived columns), with their unit and
/// description; [`output_value`] reads one from [`StandardOutputs`].
pub const OUTPUTS: &[(&str, &str, &str)] = &[
    ("cg_x", "m", "Earth x (east) of the centre of gravity"),
    ("cg_y", "m", "Earth y (north) of the centre of gravity"),
    ("heading", "rad", "Yaw angle of the body, counter-clockwise from x"),
    ("speed", "m/s", "Speed of the CG, negative when reversing"),
    ("yaw_rate_out", "rad/s", "Yaw rate, counter-clockwise"),
    ("long_accel", "m/s^2", "Acceleration of the CG along body x"),
    ("lat_accel", "m/s^2", "Acceleration of the CG along body y (left)"),
    ("steer_angle", "rad", "Front road-wheel steering angle, positive left"),
    ("slip_angle_cg", "rad", "Sideslip angle of the CG velocity, positive left"),
];

/// The `i`-th standard output of [`OUTPUTS`].
pub fn output_value(o: &StandardOutputs, i: usize) -> f64 {
    match i {
        0 => o.cg_x,
        1 => o.cg_y,
        2 => o.yaw,
        3 => o.speed,
        4 => o.yaw_rate,
        5 => o.long_accel,
        6 => o.lat_accel,
        7 => o.steer,
        _ => o.slip_angle,
    }
}

/// Units and descriptions of the core state [`vdyn::sim::CORE_NAMES`].
const CORE: [(&str, &str); 7] = [
    ("m", "Initial earth x of the model's reference point"),
    ("m", "Initial earth y of the model's reference point"),
    ("rad", "Initial front road-wheel steering angle, positive left"),
    ("m/s", "Initial speed"),
    ("rad", "Initial yaw angle, counter-clockwise from x"),
    ("rad/s", "Initial yaw rate"),
    ("rad", "Initial sideslip angle of the CG, positive left"),
];

/// What a variable is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// State `i`.
    State(usize),
    /// Derivative of state `i`.
    Derivative(usize),
    /// Input `i`.
    Input(usize),
    /// Standard output `i` of [`OUTPUTS`].
    Output(usize),
    /// Component `i` of the initial core state.
    Init(usize),
    /// Vehicle parameter `i` of [`Layout::parameters`].
    Parameter(usize),
}

/// One FMU variable (all are Real).
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// The name (`yaw_rate`, `der(yaw_rate)`, `init.v`, `multibody.sprung_mass`).
    pub name: String,
    /// The value reference.
    pub vr: u32,
    /// What it is.
    pub role: Role,
    /// The unit as vdyn spells it (see [`crate::units::lookup`]).
    pub unit: &'static str,
    /// The description.
    pub description: String,
    /// The start value of inputs and parameters.
    pub start: Option<f64>,
}

/// Every variable of a model on a vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// The variables, in the order of modelDescription.xml.
    pub variables: Vec<Variable>,
    /// The vehicle parameters (the [`Role::Parameter`] variables, in this order).
    pub parameters: Vec<Parameter>,
    /// The number of states.
    pub n_states: usize,
    /// The number of inputs.
    pub n_inputs: usize,
}

/// First value reference of each block.
pub const VR_STATE: u32 = 1;
/// First value reference of the derivatives.
pub const VR_DERIVATIVE: u32 = 1001;
/// First value reference of the inputs.
pub const VR_INPUT: u32 = 2001;
/// First value reference of the standard outputs.
pub const VR_OUTPUT: u32 = 3001;
/// First value reference of the initial core state.
pub const VR_INIT: u32 = 4001;
/// First value reference of the vehicle parameters.
pub const VR_PARAMETER: u32 = 5001;

impl Layout {
    /// The variables of `kind` on `vehicle`.
    ///
    /// # Errors
    ///
    /// A vehicle parameter without a unit ([`parameters`]).
    pub fn new(kind: ModelKind, vehicle: &Vehicle) -> Result<Layout, String> {
        let info = kind.info();
        let mut variables = Vec::new();
        for (i, c) in info.states.iter().enumerate() {
            variables.push(Variable {
                name: c.name.to_string(),
                vr: VR_STATE + i as u32,
                role: Role::State(i),
                unit: c.unit,
                description: c.description.to_string(),
                start: None,
            });
        }
        for (i, c) in info.states.iter().enumerate() {
            let unit = derivative_unit(c.unit);
            variables.push(Variable {
                name: format!("der({})", c.name),
                vr: VR_DERIVATIVE + i as u32,
                role: Role::Derivative(i),
                unit,
                description: format!("Time derivative of {}", c.name),
                start: None,
            });
        }
        for (i, c) in info.inputs.iter().enumerate() {
            variables.push(Variable {
                name: c.name.to_string(),
                vr: VR_INPUT + i as u32,
                role: Role::Input(i),
                unit: c.unit,
                description: c.description.to_string(),
                start: Some(0.0),
            });
        }
        for (i, (name, unit, description)) in OUTPUTS.iter().enumerate() {
            variables.push(Variable {
                name: (*name).to_string(),
                vr: VR_OUTPUT + i as u32,
                role: Role::Output(i),
                unit,
                description: (*description).to_string(),
                start: None,
            });
        }
        for (i, name) in vdyn::sim::CORE_NAMES.iter().enumerate() {
            variables.push(Variable {
                name: format!("init.{name}"),
                vr: VR_INIT + i as u32,
                role: Role::Init(i),
                unit: CORE[i].0,
                description: CORE[i].1.to_string(),
                start: Some(0.0),
            });
        }
        let parameters = parameters(vehicle)?;
        for (i, p) in parameters.iter().enumerate() {
            variables.push(Variable {
                name: p.path.clone(),
                vr: VR_PARAMETER + i as u32,
                role: Role::Parameter(i),
                unit: p.unit,
                description: p.description.clone(),
                start: Some(p.value),
            });
        }
        Ok(Layout { variables, parameters, n_states: info.states.len(), n_inputs: info.inputs.len() })
    }

    /// The variable with value reference `vr`.
    pub fn find(&self, vr: u32) -> Option<&Variable> {
        let role = match vr {
            VR_STATE..VR_DERIVATIVE => Role::State((vr - VR_STATE) as usize),
            VR_DERIVATIVE..VR_INPUT => Role::Derivative((vr - VR_DERIVATIVE) as usize),
            VR_INPUT..VR_OUTPUT => Role::Input((vr - VR_INPUT) as usize),
            VR_OUTPUT..VR_INIT => Role::Output((vr - VR_OUTPUT) as usize),
            VR_INIT..VR_PARAMETER => Role::Init((vr - VR_INIT) as usize),
            _ => Role::Parameter(vr.checked_sub(VR_PARAMETER)? as usize),
        };
        self.variables.iter().find(|v| v.role == role)
    }
}

/// The unit of the time derivative of a quantity in `unit`.
fn derivative_unit(unit: &str) -> &'static str {
    match unit {
        "m" => "m/s",
        "rad" => "rad/s",
        "m/s" => "m/s^2",
        "rad/s" => "rad/s^2",
        "m/s^2" => "m/s^3",
        "kg·m/s" => "N",
        "kg·m²/s" => "N m",
        "-" | "1" => "1/s",
        _ => "1",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_value_references_are_unique_for_every_model() {
        let vehicles = ["bmw-320i", "semi-trailer-truck"];
        for kind in ModelKind::ALL {
            for v in vehicles {
                let vehicle = Vehicle::preset(v).unwrap();
                let l = Layout::new(kind, &vehicle).unwrap();
                let mut names: Vec<_> = l.variables.iter().map(|v| v.name.as_str()).collect();
                let mut vrs: Vec<_> = l.variables.iter().map(|v| v.vr).collect();
                names.sort_unstable();
                vrs.sort_unstable();
                let n = names.len();
                names.dedup();
                vrs.dedup();
                assert_eq!((names.len(), vrs.len()), (n, n), "{kind} on {v}");
                for var in &l.variables {
                    assert_eq!(l.find(var.vr), Some(var), "{kind}: {}", var.name);
                    assert!(crate::units::lookup(var.unit).is_some(), "{kind}: {} [{}]", var.name, var.unit);
                }
                assert_eq!(l.find(VR_INPUT + l.n_inputs as u32), None);
                assert_eq!(l.find(0), None);
            }
        }
    }

    #[test]
    fn derivative_units_are_the_state_units_per_second() {
        for kind in ModelKind::ALL {
            for c in kind.info().states {
                let (s, d) = (
                    crate::units::lookup(c.unit).unwrap(),
                    crate::units::lookup(derivative_unit(c.unit)).unwrap(),
                );
                assert_eq!(
                    (d.kg, d.m, d.s, d.rad),
                    (s.kg, s.m, s.s - 1, s.rad),
                    "{kind}: {} [{}]",
                    c.name,
                    c.unit
                );
            }
        }
    }

    #[test]
    fn the_configuration_round_trips_and_its_errors_name_the_key() {
        let c = Config::new("mb");
        assert_eq!(Config::from_toml(&c.to_toml()).unwrap().config, c);
        let bad = c.to_toml().replace("\"mb\"", "\"mbb\"");
        let e = Config::from_toml(&bad).unwrap_err();
        assert!(e.contains("`model`") && e.contains("mbb"), "{e}");
        let e = Config { rtol: -1.0, ..c }.check().unwrap_err();
        assert_eq!(e, "`rtol` = -1 is invalid: expected a positive number");
    }
}
