//! Vehicle parameters, read from TOML vehicle files, and the built-in presets.
//!
//! Names explain themselves (`cg_to_front_axle`, never Gillespie's `b` or CommonRoad's `a`, which
//! contradict each other). Every value is SI inside; in a file it may be a plain number (SI) or a
//! string with a unit (`"36 in"`). Unknown keys are errors that name the key and its line.
//!
//! The four presets are the CommonRoad vehicles 1–4 (Althoff & Würsching, "CommonRoad: Vehicle
//! Models", 2020; parameter files of the `commonroad-vehicle-models` 3.0.2 package, BSD licence),
//! embedded from `data/vehicles/`. CommonRoad's symbol for each field is given in its doc comment.
//!
//! Geometry follows SAE J670: x forward, y right, z down; lengths along x are measured from the CG.
#![warn(clippy::indexing_slicing)]

use crate::quantity_serde as q;
use crate::units::{Dimension, Quantity, UnitContext};
use serde::{Deserialize, Serialize};

/// Errors about vehicles: unknown presets, unreadable files, missing or impossible parameters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum VehicleError {
    /// The preset name is not built in.
    #[error(
        "unknown vehicle preset `{name}`{} (presets: {known}; or give a path to a .toml file)",
        crate::suggest::hint_among(name, known)
    )]
    UnknownPreset {
        /// The name given.
        name: String,
        /// The presets available.
        known: String,
    },
    /// The TOML could not be parsed or has unknown keys.
    #[error("{message}")]
    Parse {
        /// The file name or preset.
        origin: String,
        /// The whole message, starting with the origin (and line and column where known).
        message: String,
    },
    /// A parameter is out of its physical range.
    #[error("vehicle `{vehicle}`: `{key}` = {value} is invalid: expected {expected}")]
    Invalid {
        /// The vehicle's name.
        vehicle: String,
        /// The parameter's key.
        key: &'static str,
        /// The offending value (SI).
        value: f64,
        /// What was expected.
        expected: &'static str,
    },
    /// A computation needs a parameter the vehicle does not have.
    #[error("vehicle `{vehicle}` has no `{key}`, which {needed_for} needs ({hint})")]
    Missing {
        /// The vehicle's name.
        vehicle: String,
        /// The missing key (as written in the file).
        key: &'static str,
        /// What needs it.
        needed_for: &'static str,
        /// How to give it.
        hint: &'static str,
    },
    /// A vehicle file could not be read.
    #[error("cannot read `{path}`: {message}")]
    Io {
        /// The path as given.
        path: String,
        /// The operating system's reason.
        message: String,
    },
}

/// Body dimensions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// Overall length [m] (CommonRoad `l`).
    #[serde(deserialize_with = "q::length")]
    pub length: f64,
    /// Overall width [m] (CommonRoad `w`).
    #[serde(deserialize_with = "q::length")]
    pub width: f64,
    /// Distance from the CG forward to the front of the body [m]. Absent: the body is centred on
    /// the midpoint of the wheelbase.
    #[serde(default, deserialize_with = "q::opt_length", skip_serializing_if = "Option::is_none")]
    pub cg_to_front: Option<f64>,
}

/// Steering limits (CommonRoad `steering`). Angles are road-wheel angles, positive to the left in
/// CommonRoad's (ISO) sense; the limits are symmetric for the presets.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SteeringLimits {
    /// Minimum steering angle [rad] (`steering.min`).
    #[serde(deserialize_with = "q::angle")]
    pub min_angle: f64,
    /// Maximum steering angle [rad] (`steering.max`).
    #[serde(deserialize_with = "q::angle")]
    pub max_angle: f64,
    /// Minimum steering rate [rad/s] (`steering.v_min`).
    #[serde(deserialize_with = "q::angular_velocity")]
    pub min_rate: f64,
    /// Maximum steering rate [rad/s] (`steering.v_max`).
    #[serde(deserialize_with = "q::angular_velocity")]
    pub max_rate: f64,
    /// Maximum curvature rate [1/(m·s)] (`steering.kappa_dot_max`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_curvature_rate: Option<f64>,
    /// Maximum curvature rate of change [1/(m·s²)] (`steering.kappa_dot_dot_max`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_curvature_rate_rate: Option<f64>,
    /// Steering ratio, steering-wheel angle over road-wheel angle [-]. Absent: 16.
    #[serde(default, deserialize_with = "q::opt_dimensionless", skip_serializing_if = "Option::is_none")]
    pub steering_ratio: Option<f64>,
}

/// Longitudinal limits (CommonRoad `longitudinal`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LongitudinalLimits {
    /// Maximum absolute acceleration [m/s²] (`a_max`).
    #[serde(deserialize_with = "q::acceleration")]
    pub max_accel: f64,
    /// Maximum speed [m/s] (`v_max`).
    #[serde(deserialize_with = "q::velocity")]
    pub max_speed: f64,
    /// Minimum speed (negative: reversing) [m/s] (`v_min`).
    #[serde(deserialize_with = "q::velocity")]
    pub min_speed: f64,
    /// Switching speed [m/s] above which the acceleration is power-limited (`v_switch`).
    #[serde(deserialize_with = "q::velocity")]
    pub switch_speed: f64,
    /// Maximum longitudinal jerk [m/s³] (`j_max`).
    #[serde(default, deserialize_with = "q::opt_jerk", skip_serializing_if = "Option::is_none")]
    pub max_jerk: Option<f64>,
    /// Maximum rate of change of jerk [m/s⁴] (`j_dot_max`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_jerk_rate: Option<f64>,
}

/// Parameters of the multi-body model: sprung and unsprung masses, suspension, compliance
/// (CommonRoad Table 6; symbols in brackets are CommonRoad's and the ADAMS names after them).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MultibodyParameters {
    /// Sprung mass [kg] (`m_s`, SMASS).
    #[serde(deserialize_with = "q::mass")]
    pub sprung_mass: f64,
    /// Unsprung mass, front axle [kg] (`m_uf`, UMASSF).
    #[serde(deserialize_with = "q::mass")]
    pub unsprung_mass_front: f64,
    /// Unsprung mass, rear axle [kg] (`m_ur`, UMASSR).
    #[serde(deserialize_with = "q::mass")]
    pub unsprung_mass_rear: f64,
    /// Roll moment of inertia of the sprung mass [kg·m²] (`I_Phi_s`, IXS).
    #[serde(deserialize_with = "q::inertia")]
    pub sprung_roll_inertia: f64,
    /// Pitch moment of inertia of the sprung mass [kg·m²] (`I_y_s`, IYS).
    #[serde(deserialize_with = "q::inertia")]
    pub sprung_pitch_inertia: f64,
    /// Product of inertia xz of the sprung mass [kg·m²] (`I_xz_s`, IXZ).
    #[serde(deserialize_with = "q::inertia")]
    pub sprung_xz_inertia: f64,
    /// Suspension spring rate, front [N/m] (`K_sf`, KSF).
    #[serde(deserialize_with = "q::stiffness")]
    pub suspension_spring_front: f64,
    /// Suspension damping rate, front [N·s/m] (`K_sdf`, KSDF).
    #[serde(deserialize_with = "q::damping")]
    pub suspension_damping_front: f64,
    /// Suspension spring rate, rear [N/m] (`K_sr`, KSR).
    #[serde(deserialize_with = "q::stiffness")]
    pub suspension_spring_rear: f64,
    /// Suspension damping rate, rear [N·s/m] (`K_sdr`, KSDR).
    #[serde(deserialize_with = "q::damping")]
    pub suspension_damping_rear: f64,
    /// Lateral spring rate at the compliant pin joint between sprung and unsprung masses [N/m]
    /// (`K_ras`, KRAS).
    #[serde(deserialize_with = "q::stiffness")]
    pub roll_pin_lateral_stiffness: f64,
    /// Damping rate at the compliant pin joint [N·s/m] (`K_rad`, KRADP).
    #[serde(deserialize_with = "q::damping")]
    pub roll_pin_lateral_damping: f64,
    /// Auxiliary torsion roll stiffness per axle, front (normally negative) [N·m/rad] (`K_tsf`).
    #[serde(deserialize_with = "q::rotational_stiffness")]
    pub aux_roll_stiffness_front: f64,
    /// Auxiliary torsion roll stiffness per axle, rear (normally negative) [N·m/rad] (`K_tsr`).
    #[serde(deserialize_with = "q::rotational_stiffness")]
    pub aux_roll_stiffness_rear: f64,
    /// Vertical spring rate of a tire [N/m] (`K_zt`).
    #[serde(deserialize_with = "q::stiffness")]
    pub tire_vertical_stiffness: f64,
    /// Height of the roll axis above ground, front [m] (`h_raf`, HRAF).
    #[serde(deserialize_with = "q::length")]
    pub roll_axis_height_front: f64,
    /// Height of the roll axis above ground, rear [m] (`h_rar`, HRAR).
    #[serde(deserialize_with = "q::length")]
    pub roll_axis_height_rear: f64,
    /// Height of the sprung-mass CG above ground [m] (`h_s`, HS).
    #[serde(deserialize_with = "q::length")]
    pub sprung_cg_height: f64,
    /// Roll moment of inertia of the front unsprung mass [kg·m²] (`I_uf`, IXUF).
    #[serde(deserialize_with = "q::inertia")]
    pub unsprung_roll_inertia_front: f64,
    /// Roll moment of inertia of the rear unsprung mass [kg·m²] (`I_ur`, IXUR).
    #[serde(deserialize_with = "q::inertia")]
    pub unsprung_roll_inertia_rear: f64,
    /// Spin moment of inertia of one wheel [kg·m²] (`I_y_w`).
    #[serde(deserialize_with = "q::inertia")]
    pub wheel_spin_inertia: f64,
    /// Lateral compliance of tire, wheel and suspension, per tire [m/N] (`K_lt`, KLT).
    #[serde(deserialize_with = "q::compliance")]
    pub tire_lateral_compliance: f64,
    /// Share of the brake torque on the front axle [-] (`T_sb`).
    #[serde(deserialize_with = "q::dimensionless")]
    pub brake_split_front: f64,
    /// Share of the engine torque on the front axle [-] (`T_se`; 0 is rear-wheel drive).
    #[serde(deserialize_with = "q::dimensionless")]
    pub drive_split_front: f64,
    /// Roll-steer coefficient, front [rad/m] (`D_f`, DF).
    #[serde(deserialize_with = "q::angle_per_length")]
    pub roll_steer_front: f64,
    /// Roll-steer coefficient, rear [rad/m] (`D_r`, DR).
    #[serde(deserialize_with = "q::angle_per_length")]
    pub roll_steer_rear: f64,
    /// Second-order roll-steer coefficient, front [-] (`E_f`, EF; zero in all presets).
    #[serde(deserialize_with = "q::dimensionless")]
    pub roll_steer_quadratic_front: f64,
    /// Second-order roll-steer coefficient, rear [-] (`E_r`, ER; zero in all presets).
    #[serde(deserialize_with = "q::dimensionless")]
    pub roll_steer_quadratic_rear: f64,
}

/// PAC2002 (Magic Formula) tire coefficients, the subset CommonRoad's models use (CommonRoad
/// Table 7). The names are the standard's own coefficient names, which every tire engineer knows.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)] // each field is a Magic Formula coefficient named as in PAC2002
pub struct Pac2002Coefficients {
    pub p_cx1: f64,
    pub p_dx1: f64,
    pub p_dx3: f64,
    pub p_ex1: f64,
    pub p_kx1: f64,
    pub p_hx1: f64,
    pub p_vx1: f64,
    pub r_bx1: f64,
    pub r_bx2: f64,
    pub r_cx1: f64,
    pub r_ex1: f64,
    pub r_hx1: f64,
    pub p_cy1: f64,
    pub p_dy1: f64,
    pub p_dy3: f64,
    pub p_ey1: f64,
    pub p_ky1: f64,
    pub p_hy1: f64,
    pub p_hy3: f64,
    pub p_vy1: f64,
    pub p_vy3: f64,
    pub r_by1: f64,
    pub r_by2: f64,
    pub r_by3: f64,
    pub r_cy1: f64,
    pub r_ey1: f64,
    pub r_hy1: f64,
    pub r_vy1: f64,
    pub r_vy3: f64,
    pub r_vy4: f64,
    pub r_vy5: f64,
    pub r_vy6: f64,
}

impl Pac2002Coefficients {
    /// The coefficients' bit patterns, in declaration order (destructured, so that a new
    /// coefficient cannot be left out without a compile error).
    #[inline(always)]
    fn bits(&self) -> [u64; 32] {
        let Pac2002Coefficients {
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
            p_dy1,
            p_dy3,
            p_ey1,
            p_ky1,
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
            r_vy6,
        } = *self;
        [
            p_cx1.to_bits(),
            p_dx1.to_bits(),
            p_dx3.to_bits(),
            p_ex1.to_bits(),
            p_kx1.to_bits(),
            p_hx1.to_bits(),
            p_vx1.to_bits(),
            r_bx1.to_bits(),
            r_bx2.to_bits(),
            r_cx1.to_bits(),
            r_ex1.to_bits(),
            r_hx1.to_bits(),
            p_cy1.to_bits(),
            p_dy1.to_bits(),
            p_dy3.to_bits(),
            p_ey1.to_bits(),
            p_ky1.to_bits(),
            p_hy1.to_bits(),
            p_hy3.to_bits(),
            p_vy1.to_bits(),
            p_vy3.to_bits(),
            r_by1.to_bits(),
            r_by2.to_bits(),
            r_by3.to_bits(),
            r_cy1.to_bits(),
            r_ey1.to_bits(),
            r_hy1.to_bits(),
            r_vy1.to_bits(),
            r_vy3.to_bits(),
            r_vy4.to_bits(),
            r_vy5.to_bits(),
            r_vy6.to_bits(),
        ]
    }

    /// Whether every coefficient has the same bits as in `other` (unlike `==`, which takes 0
    /// and −0 as equal and NaN as unequal): the tire gives the same bits with either.
    #[inline(always)]
    pub fn same_bits(&self, other: &Pac2002Coefficients) -> bool {
        // Every word's difference folded together: vector XORs and ORs where the model calls it
        // (`mb` asks it of its four tires at every derivative), not a call of `memcmp`.
        let (a, b) = (self.bits(), other.bits());
        a.iter().zip(&b).fold(0, |any, (x, y)| any | (x ^ y)) == 0
    }
}

/// An on-axle trailer (CommonRoad `trailer`, used by the `kst` model).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrailerParameters {
    /// Trailer body length [m] (`trailer.l`).
    #[serde(deserialize_with = "q::length")]
    pub length: f64,
    /// Trailer body width [m] (`trailer.w`).
    #[serde(deserialize_with = "q::length")]
    pub width: f64,
    /// Hitch length [m] (CommonRoad `trailer.l_hitch`).
    #[serde(deserialize_with = "q::length")]
    pub hitch_length: f64,
    /// Total length of tractor and trailer [m] (`trailer.l_total`).
    #[serde(deserialize_with = "q::length")]
    pub total_length: f64,
    /// Trailer wheelbase: hitch to trailer axle [m] (`trailer.l_wb`).
    #[serde(deserialize_with = "q::length")]
    pub wheelbase: f64,
}

/// A vehicle: geometry, mass properties, limits, and optional model-specific parameter groups.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vehicle {
    /// Short name (the preset name for presets).
    pub name: String,
    /// One line saying what the vehicle is.
    #[serde(default)]
    pub description: String,
    /// Where the numbers come from.
    #[serde(default)]
    pub source: String,
    /// Total mass [kg] (CommonRoad `m`).
    #[serde(default, deserialize_with = "q::opt_mass", skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
    /// Height of the CG of the total mass above ground [m] (CommonRoad `h_cg`).
    #[serde(default, deserialize_with = "q::opt_length", skip_serializing_if = "Option::is_none")]
    pub cg_height: Option<f64>,
    /// Distance from the CG forward to the front axle [m] (CommonRoad `a`, Gillespie `b`).
    #[serde(deserialize_with = "q::length")]
    pub cg_to_front_axle: f64,
    /// Distance from the CG back to the rear axle [m] (CommonRoad `b`, Gillespie `c`).
    #[serde(deserialize_with = "q::length")]
    pub cg_to_rear_axle: f64,
    /// Track width, front [m] (CommonRoad `T_f`).
    #[serde(default, deserialize_with = "q::opt_length", skip_serializing_if = "Option::is_none")]
    pub track_front: Option<f64>,
    /// Track width, rear [m] (CommonRoad `T_r`).
    #[serde(default, deserialize_with = "q::opt_length", skip_serializing_if = "Option::is_none")]
    pub track_rear: Option<f64>,
    /// Effective (rolling) wheel radius [m] (CommonRoad `R_w`).
    #[serde(default, deserialize_with = "q::opt_length", skip_serializing_if = "Option::is_none")]
    pub wheel_radius: Option<f64>,
    /// Yaw moment of inertia about the CG [kg·m²] (CommonRoad `I_z`).
    #[serde(default, deserialize_with = "q::opt_inertia", skip_serializing_if = "Option::is_none")]
    pub yaw_inertia: Option<f64>,
    /// Body dimensions.
    pub body: Body,
    /// Steering limits.
    pub steering: SteeringLimits,
    /// Longitudinal limits.
    pub longitudinal: LongitudinalLimits,
    /// Multi-body model parameters (absent for the truck preset).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub multibody: Option<MultibodyParameters>,
    /// PAC2002 tire coefficients.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tire: Option<Pac2002Coefficients>,
    /// The tire of each axle (`[tires]`: a `.tir` file or a model with parameters, see
    /// [`crate::tire::spec`]); absent: `std`, `mb` and `stn` use CommonRoad's PAC2002 with the
    /// `[tire]` coefficients, as the presets do.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tires: Option<crate::tire::spec::TireSpecs>,
    /// The models of `[tires]`, built when the vehicle is parsed (inline models) or loaded from
    /// its file (property files, [`Vehicle::from_file`], [`Vehicle::load_tires`]).
    #[serde(skip)]
    pub tire_models: Option<crate::tire::spec::AxleTires>,
    /// On-axle trailer.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trailer: Option<TrailerParameters>,
    /// Engine, gears and driveline for the performance analyses (`vdyn performance`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub powertrain: Option<crate::performance::PowertrainSpec>,
    /// Aerodynamic drag and rolling resistance (`vdyn performance`, `vdyn braking`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub road_load: Option<crate::performance::RoadLoadSpec>,
    /// Installed brake proportioning (`vdyn braking`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub brakes: Option<crate::performance::BrakesSpec>,
}

/// A built-in vehicle preset: its name and its TOML text (embedded at compile time).
#[derive(Debug, Clone, Copy)]
pub struct Preset {
    /// The preset's name, as given to `--vehicle`.
    pub name: &'static str,
    /// The preset's TOML text, with comments that cite the source.
    pub toml: &'static str,
}

/// The built-in presets: CommonRoad vehicles 1–4, then two production cars with powertrain,
/// road-load and brake data for the performance analyses.
pub const PRESETS: &[Preset] = &[
    Preset { name: "ford-escort", toml: include_str!("../../../data/vehicles/ford-escort.toml") },
    Preset { name: "bmw-320i", toml: include_str!("../../../data/vehicles/bmw-320i.toml") },
    Preset { name: "vw-vanagon", toml: include_str!("../../../data/vehicles/vw-vanagon.toml") },
    Preset {
        name: "semi-trailer-truck",
        toml: include_str!("../../../data/vehicles/semi-trailer-truck.toml"),
    },
    Preset { name: "toyota-gt86", toml: include_str!("../../../data/vehicles/toyota-gt86.toml") },
    Preset { name: "mazda-mx5-nd", toml: include_str!("../../../data/vehicles/mazda-mx5-nd.toml") },
];

/// The preset names, comma-separated.
pub fn preset_names() -> String {
    PRESETS.iter().map(|p| p.name).collect::<Vec<_>>().join(", ")
}

/// Finds a preset by name.
pub fn find_preset(name: &str) -> Option<&'static Preset> {
    PRESETS.iter().find(|p| p.name == name)
}

/// A `[tires]` error as a parse error of the vehicle text, with the line of the axle's key.
fn tire_error(origin: &str, text: &str, e: &crate::tire::spec::TireSpecError) -> VehicleError {
    VehicleError::Parse {
        origin: origin.to_string(),
        message: tire_error_in(origin, text, &format!("`{}`: {}", e.key, e.message)),
    }
}

/// `origin:line: message`, with the line of `[tires]` in `text` where there is one.
fn tire_error_in(origin: &str, text: &str, message: &str) -> String {
    let line = text.lines().position(|l| {
        let t = l.trim_start();
        t.starts_with("[tires") || t.starts_with("tires")
    });
    match line {
        Some(l) => format!("{origin}:{}: {message}", l + 1),
        None => format!("{origin}: {message}"),
    }
}

impl Vehicle {
    /// Loads a vehicle from a preset name or a vehicle TOML file path (read relative to the
    /// working directory), with `units` giving the value of `g` in the file. A name that is not a
    /// preset and does not look like a path (no `/`, `\\`, or `.toml` ending) is reported as an
    /// unknown preset, with the known names.
    ///
    /// # Errors
    ///
    /// [`VehicleError::UnknownPreset`], [`VehicleError::Io`] for an unreadable file, and the
    /// errors of [`Vehicle::from_toml`].
    ///
    /// ```
    /// use vdyn::{UnitContext, Vehicle};
    /// let car = Vehicle::load("bmw-320i", &UnitContext::default())?;
    /// assert_eq!(car.name, Vehicle::preset("bmw-320i")?.name);
    /// let e = Vehicle::load("no/such/car.toml", &UnitContext::default()).unwrap_err();
    /// assert!(e.to_string().starts_with("cannot read `no/such/car.toml`"));
    /// # Ok::<(), vdyn::VehicleError>(())
    /// ```
    pub fn load(spec: &str, units: &UnitContext) -> Result<Vehicle, VehicleError> {
        if find_preset(spec).is_some() {
            return Vehicle::preset(spec);
        }
        let looks_like_path = spec.ends_with(".toml") || spec.contains('/') || spec.contains('\\');
        if !looks_like_path {
            return Vehicle::preset(spec);
        }
        let text = std::fs::read_to_string(spec)
            .map_err(|e| VehicleError::Io { path: spec.to_string(), message: e.to_string() })?;
        // `[tires]` paths are relative to the vehicle file.
        Vehicle::from_toml_at(&text, std::path::Path::new(spec), units)
    }

    /// Parses a vehicle from TOML text; `origin` names the file or preset in errors, and `units`
    /// gives the value of the unit `g` in it.
    ///
    /// # Errors
    ///
    /// [`VehicleError::Parse`] with `origin:line:column` for TOML syntax, unknown keys (with the
    /// nearest known key), wrong types and dimensions; the same for a parameter out of its
    /// physical range ([`Vehicle::validate`]).
    ///
    /// ```
    /// use vdyn::{UnitContext, Vehicle};
    /// let mut text = Vehicle::preset("bmw-320i")?.to_toml();
    /// text = text.replacen("max_accel = ", "max_accel = \"1 g\"\n# was ", 1);
    /// let on_the_moon = Vehicle::from_toml(&text, "moon.toml", &UnitContext::new(1.62)?)?;
    /// assert_eq!(on_the_moon.longitudinal.max_accel, 1.62);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn from_toml(text: &str, origin: &str, units: &UnitContext) -> Result<Vehicle, VehicleError> {
        let vehicle: Vehicle = q::from_toml(text, units).map_err(|e| VehicleError::Parse {
            origin: origin.to_string(),
            message: crate::suggest::describe_toml_error(origin, text, &e),
        })?;
        let mut vehicle = vehicle;
        if let Some(specs) = &vehicle.tires {
            // Inline models now; property files when the vehicle is loaded from its file.
            vehicle.tire_models = specs
                .build(vehicle.tire.as_ref(), |_, _| Ok(None))
                .map_err(|e| tire_error(origin, text, &e))?;
        }
        vehicle.validate().map_err(|e| match &e {
            // Name the file, and the line of the offending key where it can be found.
            VehicleError::Invalid { key, .. } => {
                let leaf = key.rsplit('.').next().unwrap_or(key);
                let at = text.lines().enumerate().find_map(|(i, l)| {
                    let t = l.trim_start();
                    let rest = t.strip_prefix(leaf)?;
                    rest.trim_start().starts_with('=').then_some((i + 1, l.len() - t.len() + 1))
                });
                let message = match at {
                    Some((line, column)) => format!("{origin}:{line}:{column}: {e}"),
                    None => format!("{origin}: {e}"),
                };
                VehicleError::Parse { origin: origin.to_string(), message }
            }
            _ => e,
        })?;
        Ok(vehicle)
    }

    /// Reads a vehicle file: [`Vehicle::from_toml_at`] with the file's text.
    ///
    /// # Errors
    ///
    /// [`VehicleError::Parse`]: the file cannot be read, or the errors of
    /// [`Vehicle::from_toml_at`].
    pub fn from_file(path: &std::path::Path, units: &UnitContext) -> Result<Vehicle, VehicleError> {
        let text = std::fs::read_to_string(path).map_err(|e| VehicleError::Parse {
            origin: path.display().to_string(),
            message: format!("cannot read vehicle file `{}`: {e}", path.display()),
        })?;
        Vehicle::from_toml_at(&text, path, units)
    }

    /// Parses the text of the vehicle file at `path` ([`Vehicle::from_toml`] with the path as
    /// origin), then reads the property files its `[tires]` name, relative to the file's
    /// directory ([`Vehicle::load_tires`]).
    ///
    /// # Errors
    ///
    /// [`VehicleError::Parse`]: the errors of [`Vehicle::from_toml`], or a tire file that cannot
    /// be read or is broken, naming the key, the path and, for a broken file, its line and key.
    pub fn from_toml_at(
        text: &str,
        path: &std::path::Path,
        units: &UnitContext,
    ) -> Result<Vehicle, VehicleError> {
        let origin = path.display().to_string();
        let mut vehicle = Vehicle::from_toml(text, &origin, units)?;
        let base = path.parent().unwrap_or_else(|| std::path::Path::new(""));
        vehicle.load_tires(base).map_err(|e| match e {
            VehicleError::Parse { message, .. } => VehicleError::Parse {
                origin: origin.clone(),
                message: tire_error_in(&origin, text, &message),
            },
            other => other,
        })?;
        Ok(vehicle)
    }

    /// Builds the models of `[tires]`, reading the property files it names relative to the
    /// directory `base` (nothing to do without `[tires]`).
    ///
    /// # Errors
    ///
    /// [`VehicleError::Parse`] naming the key (`tires.front`), the file and what is wrong.
    pub fn load_tires(&mut self, base: &std::path::Path) -> Result<(), VehicleError> {
        if let Some(specs) = &self.tires {
            let tires = specs.load(self.tire.as_ref(), base).map_err(|e| VehicleError::Parse {
                origin: self.name.clone(),
                message: format!("`{}` = {}", e.key, e.message),
            })?;
            self.tire_models = Some(tires);
        }
        Ok(())
    }

    /// The tires of `[tires]`: `Ok(None)` without the section (the models then use CommonRoad's
    /// PAC2002 `[tire]`).
    ///
    /// # Errors
    ///
    /// [`VehicleError::Missing`] when the section names property files that were not read (a
    /// vehicle parsed from text: see [`Vehicle::load_tires`]).
    pub fn axle_tires(&self) -> Result<Option<&crate::tire::spec::AxleTires>, VehicleError> {
        match (&self.tires, &self.tire_models) {
            (None, _) => Ok(None),
            (Some(_), Some(t)) => Ok(Some(t)),
            (Some(_), None) => Err(VehicleError::Missing {
                vehicle: self.name.clone(),
                key: "tires",
                needed_for: "the model's tires",
                hint: "it names .tir files, which are read when the vehicle is loaded from its file",
            }),
        }
    }

    /// Loads a built-in preset by name (the presets are in SI; no value depends on gravity).
    ///
    /// # Errors
    ///
    /// [`VehicleError::UnknownPreset`], listing the presets and the nearest name.
    ///
    /// ```
    /// let car = vdyn::Vehicle::preset("bmw-320i")?;
    /// assert!((car.wheelbase() - 2.5789128).abs() < 1e-6);
    /// assert!(vdyn::Vehicle::preset("bmw-330i").is_err());
    /// # Ok::<(), vdyn::VehicleError>(())
    /// ```
    pub fn preset(name: &str) -> Result<Vehicle, VehicleError> {
        let preset = find_preset(name)
            .ok_or_else(|| VehicleError::UnknownPreset { name: name.to_string(), known: preset_names() })?;
        Vehicle::from_toml(preset.toml, &format!("preset {name}"), &UnitContext::default())
    }

    /// Wheelbase L = cg_to_front_axle + cg_to_rear_axle [m].
    pub fn wheelbase(&self) -> f64 {
        self.cg_to_front_axle + self.cg_to_rear_axle
    }

    /// The mean of the front and rear track widths [m], if either is given.
    pub fn mean_track(&self) -> Option<f64> {
        match (self.track_front, self.track_rear) {
            (Some(f), Some(r)) => Some(0.5 * (f + r)),
            (Some(t), None) | (None, Some(t)) => Some(t),
            (None, None) => None,
        }
    }

    /// The mass, or an error naming the quantity, its key and which computation needed it (no
    /// front end's option: the command-line tool and the binding add theirs).
    ///
    /// # Errors
    ///
    /// [`VehicleError::Missing`] when the vehicle has no `mass`.
    pub fn require_mass(&self, needed_for: &'static str) -> Result<f64, VehicleError> {
        self.mass.ok_or_else(|| VehicleError::Missing {
            vehicle: self.name.clone(),
            key: "mass",
            needed_for,
            hint: "add `mass` to the vehicle file",
        })
    }

    /// The CG height, or an error naming the quantity, its key and which computation needed it.
    ///
    /// # Errors
    ///
    /// [`VehicleError::Missing`] when the vehicle has no `cg_height`.
    pub fn require_cg_height(&self, needed_for: &'static str) -> Result<f64, VehicleError> {
        self.cg_height.ok_or_else(|| VehicleError::Missing {
            vehicle: self.name.clone(),
            key: "cg_height",
            needed_for,
            hint: "add `cg_height` to the vehicle file",
        })
    }

    /// Checks every parameter against its physical range.
    pub fn validate(&self) -> Result<(), VehicleError> {
        let invalid = |key: &'static str, value: f64, expected: &'static str| VehicleError::Invalid {
            vehicle: self.name.clone(),
            key,
            value,
            expected,
        };
        let positive = |key: &'static str, value: f64| -> Result<(), VehicleError> {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(invalid(key, value, "a positive value"))
            }
        };
        let non_negative = |key: &'static str, value: f64| -> Result<(), VehicleError> {
            if value.is_finite() && value >= 0.0 { Ok(()) } else { Err(invalid(key, value, "a value ≥ 0")) }
        };
        let finite = |key: &'static str, value: f64| -> Result<(), VehicleError> {
            if value.is_finite() { Ok(()) } else { Err(invalid(key, value, "a finite value")) }
        };
        if let Some(m) = self.mass {
            positive("mass", m)?;
        }
        if let Some(h) = self.cg_height {
            non_negative("cg_height", h)?;
        }
        finite("cg_to_front_axle", self.cg_to_front_axle)?;
        finite("cg_to_rear_axle", self.cg_to_rear_axle)?;
        positive("wheelbase (cg_to_front_axle + cg_to_rear_axle)", self.wheelbase())?;
        for (key, v) in [
            ("track_front", self.track_front),
            ("track_rear", self.track_rear),
            ("wheel_radius", self.wheel_radius),
            ("yaw_inertia", self.yaw_inertia),
        ] {
            if let Some(v) = v {
                positive(key, v)?;
            }
        }
        positive("body.length", self.body.length)?;
        positive("body.width", self.body.width)?;
        let s = &self.steering;
        if !(s.min_angle.is_finite() && s.max_angle.is_finite() && s.min_angle < s.max_angle) {
            return Err(invalid(
                "steering.max_angle",
                s.max_angle,
                "a finite angle above steering.min_angle",
            ));
        }
        if !(s.min_rate.is_finite() && s.max_rate.is_finite() && s.min_rate < s.max_rate) {
            return Err(invalid("steering.max_rate", s.max_rate, "a finite rate above steering.min_rate"));
        }
        if let Some(r) = s.steering_ratio {
            positive("steering.steering_ratio", r)?;
        }
        let l = &self.longitudinal;
        positive("longitudinal.max_accel", l.max_accel)?;
        positive("longitudinal.switch_speed", l.switch_speed)?;
        if !(l.min_speed.is_finite() && l.max_speed.is_finite() && l.min_speed < l.max_speed) {
            return Err(invalid(
                "longitudinal.max_speed",
                l.max_speed,
                "a finite speed above longitudinal.min_speed",
            ));
        }
        if let Some(mb) = &self.multibody {
            positive("multibody.sprung_mass", mb.sprung_mass)?;
            positive("multibody.unsprung_mass_front", mb.unsprung_mass_front)?;
            positive("multibody.unsprung_mass_rear", mb.unsprung_mass_rear)?;
            positive("multibody.sprung_roll_inertia", mb.sprung_roll_inertia)?;
            positive("multibody.sprung_pitch_inertia", mb.sprung_pitch_inertia)?;
            positive("multibody.wheel_spin_inertia", mb.wheel_spin_inertia)?;
            positive("multibody.tire_vertical_stiffness", mb.tire_vertical_stiffness)?;
        }
        if let Some(t) = &self.trailer {
            positive("trailer.length", t.length)?;
            positive("trailer.width", t.width)?;
            positive("trailer.wheelbase", t.wheelbase)?;
        }
        self.validate_performance_sections()?;
        Ok(())
    }

    /// Checks the optional `[powertrain]`, `[road_load]` and `[brakes]` sections.
    fn validate_performance_sections(&self) -> Result<(), VehicleError> {
        use crate::performance::PerformanceError;
        let invalid = |e: PerformanceError| match e {
            PerformanceError::Invalid { key, value, expected } => {
                VehicleError::Invalid { vehicle: self.name.clone(), key, value, expected }
            }
            other => VehicleError::Parse { origin: self.name.clone(), message: other.to_string() },
        };
        if let Some(p) = &self.powertrain {
            p.build().map_err(invalid)?;
        }
        if let Some(r) = &self.road_load {
            r.build().map_err(invalid)?;
        }
        if let Some(b) = &self.brakes {
            b.build().map_err(invalid)?;
        }
        Ok(())
    }

    /// A copy with one parameter replaced, by its key path in the vehicle file (`mass`,
    /// `multibody.sprung_mass`, `tire.p_dy1`) and an SI value; the result is validated. For
    /// sweeps over any parameter without a hand-written list of them.
    ///
    /// # Errors
    ///
    /// [`VehicleError::Parse`] for an unknown key (with the nearest one) or a group of
    /// parameters; [`VehicleError::Invalid`] for a value out of range.
    ///
    /// ```
    /// let heavy = vdyn::Vehicle::preset("bmw-320i")?.with_parameter("mass", 1500.0)?;
    /// assert_eq!(heavy.mass, Some(1500.0));
    /// # Ok::<(), vdyn::VehicleError>(())
    /// ```
    pub fn with_parameter(&self, path: &str, value: f64) -> Result<Vehicle, VehicleError> {
        self.with_parameter_value(path, toml::Value::Float(value))
    }

    /// As [`Vehicle::with_parameter`], with the value as written in a file (`"1.2 t"`), so that
    /// the field's own dimension check applies; `units` gives the value of the unit `g`.
    ///
    /// # Errors
    ///
    /// As [`Vehicle::with_parameter`], and a dimension error for a unit the key does not take.
    pub fn with_parameter_text(
        &self,
        path: &str,
        text: &str,
        units: &UnitContext,
    ) -> Result<Vehicle, VehicleError> {
        let as_written = self.with_parameter_value(path, toml::Value::String(text.to_string()))?;
        match Quantity::parse(text, Dimension::Acceleration) {
            // Written in g: the key took it as an acceleration above; now with this gravity.
            Ok(q) if q.depends_on_gravity() => {
                let si = q.si(units).map_err(|e| VehicleError::Parse {
                    origin: format!("vehicle `{}`, parameter `{path}`", self.name),
                    message: format!("vehicle `{}`, parameter `{path}`: {e}", self.name),
                })?;
                self.with_parameter(path, si)
            }
            _ => Ok(as_written),
        }
    }

    fn with_parameter_value(&self, path: &str, value: toml::Value) -> Result<Vehicle, VehicleError> {
        let origin = format!("vehicle `{}`, parameter `{path}`", self.name);
        let parse_err = |message: String| VehicleError::Parse {
            origin: origin.clone(),
            message: format!("{origin}: {message}"),
        };
        let mut root = toml::Value::try_from(self).map_err(|e| parse_err(e.to_string()))?;
        let mut slot = &mut root;
        let keys: Vec<&str> = path.split('.').collect();
        for (depth, key) in keys.iter().enumerate() {
            let table = slot.as_table_mut().ok_or_else(|| {
                parse_err(format!("`{}` is not a table", keys.get(..depth).unwrap_or_default().join(".")))
            })?;
            if !table.contains_key(*key) {
                let known: Vec<String> = table.keys().cloned().collect();
                let hint = crate::suggest::did_you_mean(key, known.iter().map(String::as_str))
                    .map(|k| format!(", did you mean `{k}`?"))
                    .unwrap_or_default();
                return Err(parse_err(format!(
                    "no parameter `{key}` here{hint} (known: {})",
                    known.join(", ")
                )));
            }
            slot = table.get_mut(*key).ok_or_else(|| parse_err(format!("no `{key}`")))?;
        }
        if slot.is_table() {
            return Err(parse_err("is a group of parameters, not one value".to_string()));
        }
        *slot = value;
        let mut vehicle: Vehicle =
            root.try_into().map_err(|e: toml::de::Error| parse_err(e.message().to_string()))?;
        // The tire models do not travel through TOML: inline ones are rebuilt (their parameters,
        // or the `[tire]` coefficients, may have changed), file ones kept.
        if let Some(specs) = &vehicle.tires {
            let old = self.tire_models.as_ref();
            vehicle.tire_models = specs
                .build(vehicle.tire.as_ref(), |key, _| {
                    Ok(old.map(|t| if key == "tires.front" { t.front.clone() } else { t.rear.clone() }))
                })
                .map_err(|e| parse_err(format!("`{}`: {}", e.key, e.message)))?;
        }
        vehicle.validate()?;
        Ok(vehicle)
    }

    /// The vehicle as TOML text (SI numbers).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_else(|e| format!("# could not serialise: {e}\n"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_parses_and_validates() {
        for p in PRESETS {
            let v = Vehicle::preset(p.name);
            assert!(v.is_ok(), "{}: {:?}", p.name, v.err());
        }
    }

    #[test]
    fn bmw_320i_carries_commonroad_vehicle_2() {
        // parameters_vehicle2.yaml of commonroad-vehicle-models 3.0.2.
        let v = Vehicle::preset("bmw-320i").unwrap();
        assert_eq!(v.mass, Some(1093.2952334674046));
        assert_eq!(v.cg_to_front_axle, 1.1561957064);
        assert_eq!(v.cg_to_rear_axle, 1.4227170936);
        assert_eq!(v.cg_height, Some(0.5748689544000001));
        assert_eq!(v.yaw_inertia, Some(1791.5995300122856));
        assert_eq!(v.steering.max_angle, 1.066);
        assert_eq!(v.longitudinal.switch_speed, 7.319);
        let mb = v.multibody.unwrap();
        assert_eq!(mb.suspension_spring_front, 24453.137879749014);
        assert_eq!(mb.roll_steer_rear, -0.905511811023622);
        assert_eq!(v.tire.unwrap().p_ky1, -21.92);
    }

    #[test]
    fn truck_has_its_trailer_and_no_mass() {
        let v = Vehicle::preset("semi-trailer-truck").unwrap();
        let t = v.trailer.as_ref().unwrap();
        assert_eq!((t.wheelbase, t.hitch_length, t.total_length), (8.1, 12.0, 16.5));
        assert!(v.mass.is_none());
        let err = v.require_mass("axle loads").unwrap_err().to_string();
        // The quantity and the file's key, never a command-line flag (front ends add their own).
        assert!(
            err.contains("semi-trailer-truck") && err.contains("`mass`") && err.contains("axle loads"),
            "{err}"
        );
        assert!(!err.contains("--"), "{err}");
    }

    #[test]
    fn unit_strings_in_files_and_unknown_keys() {
        let base = Vehicle::preset("ford-escort").unwrap().to_toml();
        let with_units = base.replacen("mass = ", "mass = \"3300 lb\"\n#", 1);
        let v = Vehicle::from_toml(&with_units, "test.toml", &UnitContext::default()).unwrap();
        assert!((v.mass.unwrap() - 3300.0 * 0.45359237).abs() < 1e-9);
        let typo = base.replacen("cg_height", "cg_hieght", 1);
        let err = Vehicle::from_toml(&typo, "typo.toml", &UnitContext::default()).unwrap_err().to_string();
        assert!(
            err.starts_with("typo.toml:5:1: unknown key `cg_hieght`, did you mean `cg_height`?"),
            "{err}"
        );
        let wrong_dim = base.replacen("mass = ", "mass = \"3300 lbf\"\n#", 1);
        let err =
            Vehicle::from_toml(&wrong_dim, "dim.toml", &UnitContext::default()).unwrap_err().to_string();
        assert!(err.contains("is a force, expected a mass"), "{err}");
        let negative = base.replacen("mass = ", "mass = -5\n#", 1);
        let err = Vehicle::from_toml(&negative, "neg.toml", &UnitContext::default()).unwrap_err().to_string();
        assert!(err.contains("`mass` = -5"), "{err}");
    }

    #[test]
    fn parameters_are_replaced_by_key_path_and_checked() {
        let v = Vehicle::preset("bmw-320i").unwrap();
        assert_eq!(v.with_parameter("mass", 1500.0).unwrap().mass, Some(1500.0));
        let mb = v.with_parameter("multibody.sprung_mass", 900.0).unwrap();
        assert_eq!(mb.multibody.unwrap().sprung_mass, 900.0);
        assert_eq!(
            v.with_parameter_text("cg_height", "20 in", &UnitContext::default()).unwrap().cg_height,
            Some(0.508)
        );
        let err = v.with_parameter("mas", 1.0).unwrap_err().to_string();
        assert!(err.contains("did you mean `mass`"), "{err}");
        assert!(v.with_parameter("mass", -1.0).unwrap_err().to_string().contains("`mass` = -1"));
        assert!(
            v.with_parameter_text("mass", "3 N", &UnitContext::default())
                .unwrap_err()
                .to_string()
                .contains("expected a mass")
        );
        assert!(v.with_parameter("tire", 1.0).is_err());
    }

    #[test]
    fn the_unit_g_in_a_file_follows_the_context_given_and_nothing_else() {
        let base = Vehicle::preset("ford-escort").unwrap().to_toml();
        let text = base.replacen("max_accel = ", "max_accel = \"0.5 g\"\n#", 1);
        let read = |g: f64| Vehicle::from_toml(&text, "g.toml", &UnitContext { gravity: g }).unwrap();
        // The same text on one thread, two contexts, two answers (no state kept between them).
        assert_eq!(read(10.0).longitudinal.max_accel, 5.0);
        assert_eq!(read(9.81).longitudinal.max_accel, 0.5 * 9.81);
        assert_eq!(read(2.0).longitudinal.max_accel, 1.0);
        // Everything else is read as with the default.
        let (a, b) = (read(10.0), read(9.81));
        assert_eq!(
            a.with_parameter("longitudinal.max_accel", 1.0),
            b.with_parameter("longitudinal.max_accel", 1.0)
        );
        // `g` where no acceleration belongs is the dimension error, with its line.
        let wrong = base.replacen("mass = ", "mass = \"2 g\"\n#", 1);
        let err =
            Vehicle::from_toml(&wrong, "w.toml", &UnitContext { gravity: 10.0 }).unwrap_err().to_string();
        assert!(err.starts_with("w.toml:") && err.contains("is an acceleration, expected a mass"), "{err}");
        // A free-text field that happens to read like a value in g stays text.
        let named = text.replacen("description = ", "description = \"3 g\"\n#", 1);
        let v = Vehicle::from_toml(&named, "n.toml", &UnitContext { gravity: 10.0 }).unwrap();
        assert_eq!((v.description.as_str(), v.longitudinal.max_accel), ("3 g", 5.0));
        // A sweep's parameter text in g, too.
        let v = Vehicle::preset("bmw-320i").unwrap();
        let swept = v.with_parameter_text("longitudinal.max_accel", "0.8g", &UnitContext { gravity: 10.0 });
        assert_eq!(swept.unwrap().longitudinal.max_accel, 8.0);
        assert!(v.with_parameter_text("mass", "1 g", &UnitContext { gravity: 10.0 }).is_err());
    }

    #[test]
    fn unknown_preset_lists_the_known_ones() {
        let err = Vehicle::preset("bmw-330i").unwrap_err().to_string();
        assert!(err.contains("bmw-330i") && err.contains("bmw-320i"), "{err}");
    }

    #[test]
    fn serialised_vehicles_parse_back_identically() {
        for p in PRESETS {
            let v = Vehicle::preset(p.name).unwrap();
            let back = Vehicle::from_toml(&v.to_toml(), "round-trip", &UnitContext::default()).unwrap();
            assert_eq!(back, v);
        }
    }
}
