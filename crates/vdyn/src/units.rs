//! Quantities with units: a small table-driven parser for the edges (CLI flags, TOML files).
//!
//! Every number a user types may carry a unit: `1500kg`, `1500 kg`, `3300lbf`, `14.7kN`, `36in`,
//! `10deg`, `6%`, `0.3g`, `2.5m/s^2`, `100km/h`, `60mph`. The parser turns the text into an SI
//! value (radians for angles) after checking that the unit has the dimension the caller expects.
//! A bare number is taken as already SI.
//!
//! Two units need care:
//! - `g` is the tool's one gravity constant ([`UnitContext::gravity`], 9.81 m/s² by default, the
//!   value CommonRoad's models use), so that an answer given in g is an exact ratio. It is an
//!   acceleration, never a gram.
//! - `%` as an angle is a grade, rise over run: `6%` is the angle whose tangent is 0.06. As a
//!   dimensionless ratio, `%` is one hundredth.
//!
//! The pound-force is exactly 4.4482216152605 N (the international avoirdupois pound times the
//! standard gravity 9.80665 m/s², not the tool's `g`).
#![warn(clippy::indexing_slicing)]

use std::fmt;

/// Exact newtons in one pound-force (lbf).
pub const NEWTONS_PER_LBF: f64 = 4.448_221_615_260_5;
/// Exact kilograms in one pound-mass (lb, lbm).
pub const KG_PER_LB: f64 = 0.453_592_37;
/// Exact metres in one inch.
pub const METRES_PER_INCH: f64 = 0.0254;
/// Exact metres in one foot.
pub const METRES_PER_FOOT: f64 = 0.3048;
/// Exact metres in one statute mile.
pub const METRES_PER_MILE: f64 = 1609.344;
/// The gravity constant of the tool [m/s²]: the value of `g` unless a [`UnitContext`] says
/// otherwise, and the g of CommonRoad's vehicle models (so that their parity holds). The one
/// gravity constant of the crate: nothing else writes 9.81.
pub const DEFAULT_GRAVITY: f64 = 9.81;

/// The physical dimension a quantity is expected to have.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Dimension {
    /// A pure number or ratio (`0.8`, `80%`).
    Dimensionless,
    /// Length [m].
    Length,
    /// Mass [kg].
    Mass,
    /// Force [N].
    Force,
    /// Plane angle [rad]; `%` is a grade (rise over run).
    Angle,
    /// Time [s].
    Time,
    /// Speed [m/s].
    Velocity,
    /// Acceleration [m/s²]; `g` is the tool's gravity constant.
    Acceleration,
    /// Angular velocity [rad/s].
    AngularVelocity,
    /// Angular acceleration [rad/s²].
    AngularAcceleration,
    /// Torque or moment [N·m].
    Torque,
    /// Moment of inertia [kg·m²].
    Inertia,
    /// Linear spring rate [N/m].
    Stiffness,
    /// Linear damping rate [N·s/m].
    Damping,
    /// Rotational spring rate [N·m/rad].
    RotationalStiffness,
    /// Cornering (or slip) stiffness [N/rad].
    CorneringStiffness,
    /// Compliance [m/N].
    Compliance,
    /// Jerk [m/s³].
    Jerk,
    /// Frequency [Hz = 1/s].
    Frequency,
    /// Curvature [1/m].
    Curvature,
    /// Angle per length [rad/m] (for example a roll-steer coefficient).
    AnglePerLength,
    /// Pressure [Pa] (a tire's inflation pressure).
    Pressure,
    /// Power [W].
    Power,
    /// Area [m²].
    Area,
    /// Mass density [kg/m³].
    Density,
}

impl Dimension {
    /// The SI unit the tool uses inside for this dimension.
    pub fn si_unit(self) -> &'static str {
        match self {
            Dimension::Dimensionless => "1",
            Dimension::Length => "m",
            Dimension::Mass => "kg",
            Dimension::Force => "N",
            Dimension::Angle => "rad",
            Dimension::Time => "s",
            Dimension::Velocity => "m/s",
            Dimension::Acceleration => "m/s^2",
            Dimension::AngularVelocity => "rad/s",
            Dimension::AngularAcceleration => "rad/s^2",
            Dimension::Torque => "N*m",
            Dimension::Inertia => "kg*m^2",
            Dimension::Stiffness => "N/m",
            Dimension::Damping => "N*s/m",
            Dimension::RotationalStiffness => "N*m/rad",
            Dimension::CorneringStiffness => "N/rad",
            Dimension::Compliance => "m/N",
            Dimension::Jerk => "m/s^3",
            Dimension::Frequency => "Hz",
            Dimension::Curvature => "1/m",
            Dimension::AnglePerLength => "rad/m",
            Dimension::Pressure => "Pa",
            Dimension::Power => "W",
            Dimension::Area => "m^2",
            Dimension::Density => "kg/m^3",
        }
    }

    /// The dimension of a quantity whose SI unit is written `unit`, as the models' signal tables
    /// write it (`m/s`, `rad/s^2`, `N·m`); `None` for a unit without a dimension here (such as
    /// the rigid body's momenta `kg·m/s`), whose values are taken as bare SI numbers.
    ///
    /// ```
    /// use vdyn::units::Dimension;
    /// assert_eq!(Dimension::of_si_unit("m/s"), Some(Dimension::Velocity));
    /// assert_eq!(Dimension::of_si_unit("N·m"), Some(Dimension::Torque));
    /// assert_eq!(Dimension::of_si_unit("kg·m/s"), None);
    /// ```
    pub fn of_si_unit(unit: &str) -> Option<Dimension> {
        Some(match unit {
            "m" => Dimension::Length,
            "kg" => Dimension::Mass,
            "N" => Dimension::Force,
            "rad" => Dimension::Angle,
            "s" => Dimension::Time,
            "m/s" => Dimension::Velocity,
            "m/s^2" | "m/s²" => Dimension::Acceleration,
            "rad/s" => Dimension::AngularVelocity,
            "rad/s^2" | "rad/s²" => Dimension::AngularAcceleration,
            "N·m" | "N*m" => Dimension::Torque,
            "-" | "1" => Dimension::Dimensionless,
            _ => return None,
        })
    }

    /// A human name for the dimension ("a mass", "an angle"), used in error messages.
    pub fn described(self) -> &'static str {
        match self {
            Dimension::Dimensionless => "a dimensionless number",
            Dimension::Length => "a length",
            Dimension::Mass => "a mass",
            Dimension::Force => "a force",
            Dimension::Angle => "an angle",
            Dimension::Time => "a time",
            Dimension::Velocity => "a speed",
            Dimension::Acceleration => "an acceleration",
            Dimension::AngularVelocity => "an angular velocity",
            Dimension::AngularAcceleration => "an angular acceleration",
            Dimension::Torque => "a torque",
            Dimension::Inertia => "a moment of inertia",
            Dimension::Stiffness => "a spring rate",
            Dimension::Damping => "a damping rate",
            Dimension::RotationalStiffness => "a rotational spring rate",
            Dimension::CorneringStiffness => "a cornering stiffness",
            Dimension::Compliance => "a compliance",
            Dimension::Jerk => "a jerk",
            Dimension::Frequency => "a frequency",
            Dimension::Curvature => "a curvature",
            Dimension::AnglePerLength => "an angle per length",
            Dimension::Pressure => "a pressure",
            Dimension::Power => "a power",
            Dimension::Area => "an area",
            Dimension::Density => "a density",
        }
    }

    /// Every dimension, in a fixed order (used to name the dimension of a misplaced unit).
    pub const ALL: [Dimension; 25] = [
        Dimension::Dimensionless,
        Dimension::Length,
        Dimension::Mass,
        Dimension::Force,
        Dimension::Angle,
        Dimension::Time,
        Dimension::Velocity,
        Dimension::Acceleration,
        Dimension::AngularVelocity,
        Dimension::AngularAcceleration,
        Dimension::Torque,
        Dimension::Inertia,
        Dimension::Stiffness,
        Dimension::Damping,
        Dimension::RotationalStiffness,
        Dimension::CorneringStiffness,
        Dimension::Compliance,
        Dimension::Jerk,
        Dimension::Frequency,
        Dimension::Curvature,
        Dimension::AnglePerLength,
        Dimension::Pressure,
        Dimension::Power,
        Dimension::Area,
        Dimension::Density,
    ];
}

impl fmt::Display for Dimension {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.described())
    }
}

/// How a unit converts to SI.
#[derive(Debug, Clone, Copy)]
enum Scale {
    /// Multiply by this factor.
    Factor(f64),
    /// Multiply by the gravity constant of the [`UnitContext`] (the unit `g`).
    Gravity,
    /// A grade in percent: the angle is `atan(value / 100)`.
    GradePercent,
}

/// The unit table: (dimension, spellings, scale). Spellings are compared after removing spaces,
/// so `N m`, `N*m` and `N·m` can all be listed once as `N*m` plus their variants.
const UNITS: &[(Dimension, &[&str], Scale)] = &[
    (Dimension::Dimensionless, &["%", "percent"], Scale::Factor(0.01)),
    (Dimension::Dimensionless, &["-", "1"], Scale::Factor(1.0)),
    (Dimension::Length, &["m"], Scale::Factor(1.0)),
    (Dimension::Length, &["mm"], Scale::Factor(1e-3)),
    (Dimension::Length, &["cm"], Scale::Factor(1e-2)),
    (Dimension::Length, &["km"], Scale::Factor(1e3)),
    (Dimension::Length, &["in", "inch", "\""], Scale::Factor(METRES_PER_INCH)),
    (Dimension::Length, &["ft", "foot", "feet", "'"], Scale::Factor(METRES_PER_FOOT)),
    (Dimension::Length, &["mi", "mile"], Scale::Factor(METRES_PER_MILE)),
    (Dimension::Mass, &["kg"], Scale::Factor(1.0)),
    (Dimension::Mass, &["t", "tonne"], Scale::Factor(1e3)),
    (Dimension::Mass, &["lb", "lbm"], Scale::Factor(KG_PER_LB)),
    (Dimension::Mass, &["slug"], Scale::Factor(NEWTONS_PER_LBF / METRES_PER_FOOT)),
    (Dimension::Force, &["N"], Scale::Factor(1.0)),
    (Dimension::Force, &["kN"], Scale::Factor(1e3)),
    (Dimension::Force, &["MN"], Scale::Factor(1e6)),
    (Dimension::Force, &["lbf"], Scale::Factor(NEWTONS_PER_LBF)),
    (Dimension::Force, &["kgf", "kp"], Scale::Factor(9.806_65)),
    (Dimension::Angle, &["rad"], Scale::Factor(1.0)),
    (Dimension::Angle, &["deg", "°", "degree", "degrees"], Scale::Factor(std::f64::consts::PI / 180.0)),
    (Dimension::Angle, &["mrad"], Scale::Factor(1e-3)),
    (Dimension::Angle, &["%"], Scale::GradePercent),
    (Dimension::Time, &["s", "sec"], Scale::Factor(1.0)),
    (Dimension::Time, &["ms"], Scale::Factor(1e-3)),
    (Dimension::Time, &["min"], Scale::Factor(60.0)),
    (Dimension::Time, &["h", "hr"], Scale::Factor(3600.0)),
    (Dimension::Velocity, &["m/s", "mps"], Scale::Factor(1.0)),
    (Dimension::Velocity, &["km/h", "kph", "kmh"], Scale::Factor(1.0 / 3.6)),
    (Dimension::Velocity, &["mph", "mi/h"], Scale::Factor(METRES_PER_MILE / 3600.0)),
    (Dimension::Velocity, &["ft/s", "fps"], Scale::Factor(METRES_PER_FOOT)),
    (Dimension::Acceleration, &["m/s^2", "m/s2", "m/s²", "mps2"], Scale::Factor(1.0)),
    (Dimension::Acceleration, &["ft/s^2", "ft/s2", "ft/s²"], Scale::Factor(METRES_PER_FOOT)),
    (Dimension::Acceleration, &["g"], Scale::Gravity),
    (Dimension::AngularVelocity, &["rad/s"], Scale::Factor(1.0)),
    (Dimension::AngularVelocity, &["deg/s", "°/s"], Scale::Factor(std::f64::consts::PI / 180.0)),
    (Dimension::AngularVelocity, &["rpm", "rev/min"], Scale::Factor(2.0 * std::f64::consts::PI / 60.0)),
    (Dimension::AngularAcceleration, &["rad/s^2", "rad/s2", "rad/s²"], Scale::Factor(1.0)),
    (
        Dimension::AngularAcceleration,
        &["deg/s^2", "deg/s2", "deg/s²"],
        Scale::Factor(std::f64::consts::PI / 180.0),
    ),
    (Dimension::Torque, &["N*m", "Nm", "N.m", "N·m"], Scale::Factor(1.0)),
    (Dimension::Torque, &["kN*m", "kNm", "kN.m", "kN·m"], Scale::Factor(1e3)),
    (
        Dimension::Torque,
        &["lbf*ft", "lbfft", "lbf.ft", "lbf·ft", "ft*lbf", "ftlbf", "ft·lbf", "lb*ft", "ft*lb"],
        Scale::Factor(NEWTONS_PER_LBF * METRES_PER_FOOT),
    ),
    (
        Dimension::Torque,
        &["lbf*in", "lbfin", "lbf.in", "lbf·in", "in*lbf", "inlbf", "in·lbf"],
        Scale::Factor(NEWTONS_PER_LBF * METRES_PER_INCH),
    ),
    (
        Dimension::Inertia,
        &["kg*m^2", "kgm^2", "kg*m2", "kgm2", "kg·m^2", "kg·m²", "kgm²", "kg*m²"],
        Scale::Factor(1.0),
    ),
    (
        Dimension::Inertia,
        &["lb*ft^2", "lbft^2", "lb·ft²"],
        Scale::Factor(KG_PER_LB * METRES_PER_FOOT * METRES_PER_FOOT),
    ),
    (Dimension::Stiffness, &["N/m"], Scale::Factor(1.0)),
    (Dimension::Stiffness, &["kN/m"], Scale::Factor(1e3)),
    (Dimension::Stiffness, &["N/mm"], Scale::Factor(1e3)),
    (Dimension::Stiffness, &["lbf/in"], Scale::Factor(NEWTONS_PER_LBF / METRES_PER_INCH)),
    (Dimension::Damping, &["N*s/m", "Ns/m", "N·s/m"], Scale::Factor(1.0)),
    (Dimension::Damping, &["kN*s/m", "kNs/m"], Scale::Factor(1e3)),
    (Dimension::RotationalStiffness, &["N*m/rad", "Nm/rad", "N·m/rad"], Scale::Factor(1.0)),
    (
        Dimension::RotationalStiffness,
        &["N*m/deg", "Nm/deg", "N·m/deg"],
        Scale::Factor(180.0 / std::f64::consts::PI),
    ),
    (Dimension::CorneringStiffness, &["N/rad"], Scale::Factor(1.0)),
    (Dimension::CorneringStiffness, &["N/deg"], Scale::Factor(180.0 / std::f64::consts::PI)),
    (Dimension::CorneringStiffness, &["kN/rad"], Scale::Factor(1e3)),
    (Dimension::Compliance, &["m/N"], Scale::Factor(1.0)),
    (Dimension::Compliance, &["mm/N"], Scale::Factor(1e-3)),
    (Dimension::Jerk, &["m/s^3", "m/s3", "m/s³"], Scale::Factor(1.0)),
    (Dimension::Frequency, &["Hz", "1/s"], Scale::Factor(1.0)),
    (Dimension::Curvature, &["1/m"], Scale::Factor(1.0)),
    (Dimension::Curvature, &["1/km"], Scale::Factor(1e-3)),
    (Dimension::AnglePerLength, &["rad/m"], Scale::Factor(1.0)),
    (Dimension::AnglePerLength, &["deg/m"], Scale::Factor(std::f64::consts::PI / 180.0)),
    (Dimension::Pressure, &["Pa"], Scale::Factor(1.0)),
    (Dimension::Pressure, &["kPa"], Scale::Factor(1e3)),
    (Dimension::Pressure, &["MPa"], Scale::Factor(1e6)),
    (Dimension::Pressure, &["bar"], Scale::Factor(1e5)),
    (Dimension::Pressure, &["mbar"], Scale::Factor(1e2)),
    (Dimension::Pressure, &["psi"], Scale::Factor(NEWTONS_PER_LBF / (METRES_PER_INCH * METRES_PER_INCH))),
    (Dimension::Power, &["W"], Scale::Factor(1.0)),
    (Dimension::Power, &["kW"], Scale::Factor(1e3)),
    // Mechanical horsepower (550 ft·lbf/s) and the metric horsepower (PS, 75 kgf·m/s).
    (Dimension::Power, &["hp", "bhp"], Scale::Factor(550.0 * NEWTONS_PER_LBF * METRES_PER_FOOT)),
    (Dimension::Power, &["PS", "cv"], Scale::Factor(75.0 * 9.806_65)),
    (Dimension::Area, &["m^2", "m2", "m²"], Scale::Factor(1.0)),
    (Dimension::Area, &["cm^2", "cm2", "cm²"], Scale::Factor(1e-4)),
    (Dimension::Area, &["ft^2", "ft2", "ft²"], Scale::Factor(METRES_PER_FOOT * METRES_PER_FOOT)),
    (Dimension::Density, &["kg/m^3", "kg/m3", "kg/m³"], Scale::Factor(1.0)),
    (
        Dimension::Density,
        &["slug/ft^3", "slug/ft3", "slug/ft³"],
        Scale::Factor(
            NEWTONS_PER_LBF / METRES_PER_FOOT / (METRES_PER_FOOT * METRES_PER_FOOT * METRES_PER_FOOT),
        ),
    ),
];

/// What turning a parsed quantity into SI needs beyond its text: the value of the unit `g`.
///
/// Every file reader and every front end takes one explicitly (`Vehicle::from_toml(text, origin,
/// &ctx)`); nothing reads a gravity constant from ambient state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitContext {
    /// Gravity constant [m/s²]: the value of the unit `g` and the weight↔mass conversion.
    pub gravity: f64,
}

impl Default for UnitContext {
    fn default() -> Self {
        UnitContext { gravity: DEFAULT_GRAVITY }
    }
}

impl UnitContext {
    /// A context with gravity constant `gravity` [m/s²].
    ///
    /// # Errors
    ///
    /// [`UnitError::InvalidGravity`] unless `gravity` is finite and positive.
    ///
    /// ```
    /// use vdyn::units::{Dimension, Quantity, UnitContext};
    /// let moon = UnitContext::new(1.62)?;
    /// assert_eq!(Quantity::parse("2 g", Dimension::Acceleration)?.si(&moon)?, 3.24);
    /// assert!(UnitContext::new(0.0).is_err());
    /// # Ok::<(), vdyn::UnitError>(())
    /// ```
    pub fn new(gravity: f64) -> Result<Self, UnitError> {
        if gravity.is_finite() && gravity > 0.0 {
            Ok(UnitContext { gravity })
        } else {
            Err(UnitError::InvalidGravity { value: gravity })
        }
    }
}

/// Why a quantity could not be parsed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum UnitError {
    /// Nothing was given.
    #[error("empty value, expected {expected} (for example `1.5 {si}`)", si = expected.si_unit())]
    Empty {
        /// The dimension the caller expected.
        expected: Dimension,
    },
    /// The text does not start with a number.
    #[error("`{text}` is not a number with a unit, expected {expected} (for example `1.5 {si}`)", si = expected.si_unit())]
    NotANumber {
        /// The offending text.
        text: String,
        /// The dimension the caller expected.
        expected: Dimension,
    },
    /// The number is NaN or infinite.
    #[error("`{text}` is not a finite number, expected {expected}")]
    NotFinite {
        /// The offending text.
        text: String,
        /// The dimension the caller expected.
        expected: Dimension,
    },
    /// The unit is in the table, but of another dimension.
    #[error("`{text}`: `{unit}` is {found}, expected {expected} (units: {known})")]
    WrongDimension {
        /// The offending text.
        text: String,
        /// The unit as written.
        unit: String,
        /// The dimension the unit has.
        found: Dimension,
        /// The dimension the caller expected.
        expected: Dimension,
        /// The units accepted for the expected dimension.
        known: String,
    },
    /// The unit is not in the table at all.
    #[error("`{text}`: unknown unit `{unit}` for {expected} (units: {known})")]
    UnknownUnit {
        /// The offending text.
        text: String,
        /// The unit as written.
        unit: String,
        /// The dimension the caller expected.
        expected: Dimension,
        /// The units accepted for the expected dimension.
        known: String,
    },
    /// A gravity constant that is not a positive, finite acceleration.
    #[error("gravity {value} m/s^2 is not a positive, finite acceleration")]
    InvalidGravity {
        /// The value given [m/s²].
        value: f64,
    },
    /// A list had the wrong number of components.
    #[error("`{text}` has {}, expected {expected} separated by commas", crate::suggest::count(*.found, "component"))]
    WrongLength {
        /// The offending text.
        text: String,
        /// Components found.
        found: usize,
        /// Components expected.
        expected: usize,
    },
}

/// The units accepted for a dimension, as a comma-separated list for messages and `--help`.
pub fn units_for(dimension: Dimension) -> String {
    let mut names: Vec<&str> = Vec::new();
    for (dim, spellings, _) in UNITS {
        if *dim == dimension
            && let Some(first) = spellings.first()
            && !names.contains(first)
        {
            names.push(first);
        }
    }
    names.join(", ")
}

/// Splits `text` into its numeric prefix and the rest (the unit, spaces removed).
fn split_number(text: &str) -> (&str, String) {
    let bytes = text.as_bytes();
    let mut end = 0;
    let mut seen_digit = false;
    let mut seen_exp = false;
    let mut i = 0;
    while let Some(&c) = bytes.get(i) {
        let accept = match c {
            b'0'..=b'9' => {
                seen_digit = true;
                true
            }
            b'+' | b'-' => i == 0 || matches!(i.checked_sub(1).and_then(|j| bytes.get(j)), Some(b'e' | b'E')),
            b'.' => true,
            // An exponent only when digits follow it (so `2e` is not eaten; no unit starts with e).
            b'e' | b'E' if seen_digit && !seen_exp => {
                let next = bytes.get(i + 1).copied();
                let next2 = bytes.get(i + 2).copied();
                let digit_follows = matches!(next, Some(b'0'..=b'9'))
                    || (matches!(next, Some(b'+' | b'-')) && matches!(next2, Some(b'0'..=b'9')));
                if digit_follows {
                    seen_exp = true;
                }
                digit_follows
            }
            _ => false,
        };
        if !accept {
            break;
        }
        i += 1;
        end = i;
    }
    let (number, unit) = text.split_at(end);
    (number, unit.chars().filter(|c| !c.is_whitespace()).collect())
}

/// A quantity as written, checked against its dimension but not yet in SI: the unit `g` stays a
/// multiple of the gravity constant until [`Quantity::si`] is given the [`UnitContext`].
///
/// This is what the edges (command-line flags, files) keep between reading a value and knowing
/// the gravity constant of the computation that uses it.
///
/// ```
/// use vdyn::units::{Dimension, Quantity, UnitContext};
/// let braking = Quantity::parse("-0.3g", Dimension::Acceleration)?;
/// assert!(braking.depends_on_gravity());
/// assert_eq!(braking.si(&UnitContext::new(10.0)?)?, -3.0);
/// let mass = Quantity::parse("1.5 t", Dimension::Mass)?;
/// assert_eq!(mass.si(&UnitContext::default())?, 1500.0);
/// # Ok::<(), vdyn::UnitError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Quantity {
    /// The text as written (trimmed).
    text: String,
    /// The dimension it was checked against.
    dimension: Dimension,
    /// The SI value, or the number of g when `in_gravities`.
    value: f64,
    /// Whether `value` counts multiples of the gravity constant (the unit `g`).
    in_gravities: bool,
}

impl Quantity {
    /// Parses `text` as a quantity of `expected` dimension.
    ///
    /// A bare number is SI. Spaces between number and unit are optional. The words `nan`, `inf`
    /// and `infinity` are rejected as [`UnitError::NotFinite`].
    ///
    /// # Errors
    ///
    /// [`UnitError`] naming the text: empty, not a number, not finite, a unit of another
    /// dimension or an unknown unit (both listing the units accepted).
    pub fn parse(text: &str, expected: Dimension) -> Result<Quantity, UnitError> {
        let trimmed = text.trim();
        if trimmed.is_empty() {
            return Err(UnitError::Empty { expected });
        }
        let not_finite = || UnitError::NotFinite { text: trimmed.to_string(), expected };
        let lower = trimmed.to_ascii_lowercase();
        let unsigned = lower.trim_start_matches(['+', '-']);
        if unsigned.starts_with("nan") || unsigned.starts_with("inf") {
            return Err(not_finite());
        }
        let (number_text, unit) = split_number(trimmed);
        let value: f64 =
            number_text.parse().map_err(|_| UnitError::NotANumber { text: trimmed.to_string(), expected })?;
        if !value.is_finite() {
            return Err(not_finite());
        }
        let quantity = |value: f64, in_gravities: bool| Quantity {
            text: trimmed.to_string(),
            dimension: expected,
            value,
            in_gravities,
        };
        if unit.is_empty() {
            return Ok(quantity(value, false));
        }
        let mut other_dimension = None;
        for (dim, spellings, scale) in UNITS {
            if spellings.iter().any(|s| *s == unit) {
                if *dim == expected {
                    let (si, in_gravities) = match scale {
                        Scale::Factor(f) => (value * f, false),
                        Scale::Gravity => (value, true),
                        Scale::GradePercent => ((value / 100.0).atan(), false),
                    };
                    if !si.is_finite() {
                        return Err(not_finite());
                    }
                    return Ok(quantity(si, in_gravities));
                }
                other_dimension.get_or_insert(*dim);
            }
        }
        let known = units_for(expected);
        match other_dimension {
            Some(found) => {
                Err(UnitError::WrongDimension { text: trimmed.to_string(), unit, found, expected, known })
            }
            None => Err(UnitError::UnknownUnit { text: trimmed.to_string(), unit, expected, known }),
        }
    }

    /// The SI value, with the unit `g` worth `ctx.gravity`.
    ///
    /// # Errors
    ///
    /// [`UnitError::NotFinite`] when a multiple of g overflows (`1e308 g`).
    pub fn si(&self, ctx: &UnitContext) -> Result<f64, UnitError> {
        if !self.in_gravities {
            return Ok(self.value);
        }
        let si = self.value * ctx.gravity;
        if si.is_finite() {
            Ok(si)
        } else {
            Err(UnitError::NotFinite { text: self.text.clone(), expected: self.dimension })
        }
    }

    /// Whether the value is written in the unit `g`, so that it follows the gravity constant.
    pub fn depends_on_gravity(&self) -> bool {
        self.in_gravities
    }

    /// The sign of the value (−1, 0 or +1), which no positive gravity constant changes.
    pub fn sign(&self) -> f64 {
        if self.value == 0.0 { 0.0 } else { self.value.signum() }
    }

    /// The text as written (trimmed).
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The dimension the text was checked against.
    pub fn dimension(&self) -> Dimension {
        self.dimension
    }
}

/// Parses `text` as a quantity of `expected` dimension and returns its SI value: [`Quantity::parse`]
/// then [`Quantity::si`] with `ctx`.
///
/// # Errors
///
/// As [`Quantity::parse`] and [`Quantity::si`].
///
/// ```
/// use vdyn::units::{Dimension, UnitContext, parse_quantity};
/// let ctx = UnitContext::default();
/// assert_eq!(parse_quantity("36 in", Dimension::Length, &ctx)?, 0.9144);
/// assert!(parse_quantity("36 kg", Dimension::Length, &ctx).is_err());
/// # Ok::<(), vdyn::UnitError>(())
/// ```
pub fn parse_quantity(text: &str, expected: Dimension, ctx: &UnitContext) -> Result<f64, UnitError> {
    Quantity::parse(text, expected)?.si(ctx)
}

/// The dimension a text's unit names (a bare number is [`Dimension::Dimensionless`]; `%` is a
/// ratio, not a grade; an unknown unit is also reported as dimensionless, and then fails to
/// parse as one).
fn dimension_of(text: &str) -> Dimension {
    let (_, unit) = split_number(text.trim());
    UNITS
        .iter()
        .find(|(_, spellings, _)| spellings.iter().any(|s| *s == unit))
        .map_or(Dimension::Dimensionless, |(d, _, _)| *d)
}

impl Quantity {
    /// Parses a quantity of whatever dimension its unit has (a bare number is
    /// [`Dimension::Dimensionless`]; `%` is a ratio, not a grade). For inputs such as a vector to
    /// rotate, which may be a velocity, a force or a length.
    ///
    /// # Errors
    ///
    /// As [`Quantity::parse`]; an unknown unit is [`UnitError::UnknownUnit`].
    pub fn parse_any(text: &str) -> Result<Quantity, UnitError> {
        Quantity::parse(text, dimension_of(text))
    }
}

/// Parses a quantity of whatever dimension its unit has: returns the SI value and the dimension
/// ([`Quantity::parse_any`], then [`Quantity::si`] with `ctx`).
///
/// # Errors
///
/// As [`Quantity::parse_any`] and [`Quantity::si`].
pub fn parse_any(text: &str, ctx: &UnitContext) -> Result<(f64, Dimension), UnitError> {
    let q = Quantity::parse_any(text)?;
    Ok((q.si(ctx)?, q.dimension()))
}

/// Parses a comma-separated list of `N` quantities of one dimension (`"20m/s,0,0"`).
///
/// # Errors
///
/// [`UnitError::WrongLength`] for another number of components; a component's own error.
pub fn parse_vector<const N: usize>(
    text: &str,
    expected: Dimension,
    ctx: &UnitContext,
) -> Result<[f64; N], UnitError> {
    let parts: Vec<&str> = text.split(',').collect();
    if parts.len() != N {
        return Err(UnitError::WrongLength {
            text: text.trim().to_string(),
            found: parts.len(),
            expected: N,
        });
    }
    let mut out = [0.0; N];
    for (slot, part) in out.iter_mut().zip(parts) {
        *slot = parse_quantity(part, expected, ctx)?;
    }
    Ok(out)
}

/// Parses a comma-separated list of any length (`"0,0,0.1,20"`), one dimension for all.
///
/// # Errors
///
/// The first component's error.
pub fn parse_list(text: &str, expected: Dimension, ctx: &UnitContext) -> Result<Vec<f64>, UnitError> {
    text.split(',').map(|part| parse_quantity(part, expected, ctx)).collect()
}

/// Formats a number for a table: up to 6 significant digits, no exponent for ordinary magnitudes.
pub fn format_number(x: f64) -> String {
    if x == 0.0 {
        return "0".to_string();
    }
    if !x.is_finite() {
        return format!("{x}");
    }
    let mag = x.abs().log10().floor() as i32;
    if !(-4..9).contains(&mag) {
        return format!("{x:.5e}");
    }
    let decimals = (5 - mag).max(0) as usize;
    let s = format!("{x:.decimals$}");
    if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn p(text: &str, dim: Dimension) -> f64 {
        match parse_quantity(text, dim, &UnitContext::default()) {
            Ok(v) => v,
            Err(e) => panic!("{text}: {e}"),
        }
    }

    #[test]
    fn every_listed_unit_of_the_issue() {
        use Dimension::*;
        assert_eq!(p("1500kg", Mass), 1500.0);
        assert_eq!(p("1500 kg", Mass), 1500.0);
        assert_relative_eq!(p("3300lbf", Force), 3300.0 * 4.448_221_615_260_5, max_relative = 1e-15);
        assert_relative_eq!(p("14.7kN", Force), 14_700.0, max_relative = 1e-15);
        assert_relative_eq!(p("36in", Length), 0.9144, max_relative = 1e-15);
        assert_eq!(p("2.7m", Length), 2.7);
        assert_relative_eq!(p("10deg", Angle), 10f64.to_radians(), max_relative = 1e-15);
        assert_eq!(p("0.2rad", Angle), 0.2);
        assert_relative_eq!(p("6%", Angle), 0.06f64.atan(), max_relative = 1e-15);
        assert_relative_eq!(p("0.3g", Acceleration), 0.3 * 9.81, max_relative = 1e-15);
        assert_eq!(p("2.5m/s^2", Acceleration), 2.5);
        assert_relative_eq!(p("100km/h", Velocity), 100.0 / 3.6, max_relative = 1e-15);
        assert_relative_eq!(p("60mph", Velocity), 26.8224, max_relative = 1e-14);
        assert_eq!(p("15m/s", Velocity), 15.0);
        assert_relative_eq!(p("3mm", Length), 0.003, max_relative = 1e-15);
    }

    #[test]
    fn bare_numbers_are_si_and_signs_and_exponents_parse() {
        use Dimension::*;
        assert_eq!(p("0.2", Angle), 0.2);
        assert_eq!(p("-10", Length), -10.0);
        assert_eq!(p("+1.5e3 N", Force), 1500.0);
        assert_eq!(p("2E-3m", Length), 0.002);
        assert_eq!(p("  7 ", Time), 7.0);
        assert_relative_eq!(p("-10deg", Angle), -(10f64.to_radians()), max_relative = 1e-15);
        assert_eq!(p(".5", Dimensionless), 0.5);
        assert_eq!(p("80%", Dimensionless), 0.8);
    }

    #[test]
    fn every_table_entry_parses_in_its_own_dimension() {
        let ctx = UnitContext::default();
        for (dim, spellings, _) in UNITS {
            for s in *spellings {
                let text = format!("2 {s}");
                let v = parse_quantity(&text, *dim, &ctx);
                assert!(v.is_ok(), "{text} as {dim:?}: {v:?}");
                assert!(v.is_ok_and(|x| x.is_finite() && x != 0.0));
            }
        }
    }

    #[test]
    fn gravity_follows_the_context() {
        let ctx = UnitContext { gravity: 9.80665 };
        assert_eq!(parse_quantity("1g", Dimension::Acceleration, &ctx), Ok(9.80665));
        // Parsed once, resolved with any gravity: only `g` follows it.
        let q = Quantity::parse("-0.5 g", Dimension::Acceleration).unwrap();
        assert!(q.depends_on_gravity() && q.sign() == -1.0);
        assert_eq!(q.si(&UnitContext { gravity: 10.0 }), Ok(-5.0));
        let q = Quantity::parse("2 ft/s^2", Dimension::Acceleration).unwrap();
        assert!(!q.depends_on_gravity());
        assert_eq!(q.si(&UnitContext { gravity: 10.0 }), q.si(&ctx));
        // A multiple of g that overflows is not finite, naming the text.
        let huge = Quantity::parse("1e308 g", Dimension::Acceleration).unwrap();
        assert!(matches!(huge.si(&ctx), Err(UnitError::NotFinite { ref text, .. }) if text == "1e308 g"));
        assert!(UnitContext::new(-9.81).is_err() && UnitContext::new(f64::NAN).is_err());
        assert_eq!(UnitContext::new(9.81), Ok(UnitContext::default()));
    }

    #[test]
    fn a_mass_where_a_force_belongs_is_named() {
        let err = parse_quantity("1500kg", Dimension::Force, &UnitContext::default()).unwrap_err();
        assert!(matches!(err, UnitError::WrongDimension { found: Dimension::Mass, .. }));
        let msg = err.to_string();
        assert!(msg.contains("`kg` is a mass, expected a force"), "{msg}");
        assert!(msg.contains("lbf"), "{msg}");
    }

    #[test]
    fn errors_for_unknown_units_nan_inf_empty_and_garbage() {
        let ctx = UnitContext::default();
        let d = Dimension::Length;
        assert!(
            matches!(parse_quantity("3 furlong", d, &ctx), Err(UnitError::UnknownUnit { ref unit, .. }) if unit == "furlong")
        );
        assert!(matches!(parse_quantity("NaN", d, &ctx), Err(UnitError::NotFinite { .. })));
        assert!(matches!(parse_quantity("-inf m", d, &ctx), Err(UnitError::NotFinite { .. })));
        assert!(matches!(parse_quantity("1e999", d, &ctx), Err(UnitError::NotFinite { .. })));
        assert!(matches!(parse_quantity("", d, &ctx), Err(UnitError::Empty { .. })));
        assert!(matches!(parse_quantity("m", d, &ctx), Err(UnitError::NotANumber { .. })));
        assert!(matches!(parse_quantity("1.2.3m", d, &ctx), Err(UnitError::NotANumber { .. })));
        assert!(matches!(parse_quantity("--1", d, &ctx), Err(UnitError::NotANumber { .. })));
    }

    #[test]
    fn vectors_parse_per_component_and_check_length() {
        let ctx = UnitContext::default();
        let v = parse_vector::<3>("1m, 20cm,3in", Dimension::Length, &ctx);
        assert_eq!(v.map(|a| a[1]), Ok(0.2));
        assert!(matches!(
            parse_vector::<3>("1,2", Dimension::Length, &ctx),
            Err(UnitError::WrongLength { found: 2, expected: 3, .. })
        ));
        assert_eq!(parse_list("1,2,3", Dimension::Dimensionless, &ctx).map(|v| v.len()), Ok(3));
    }

    #[test]
    fn any_dimension_is_recognised_from_its_unit() {
        let ctx = UnitContext::default();
        assert_eq!(parse_any("3 kN", &ctx), Ok((3000.0, Dimension::Force)));
        assert_eq!(parse_any("2", &ctx), Ok((2.0, Dimension::Dimensionless)));
        assert!(matches!(parse_any("2 parsec", &ctx), Err(UnitError::UnknownUnit { .. })));
    }

    #[test]
    fn unit_mixes_agree() {
        use Dimension::*;
        assert_relative_eq!(p("1 lbf*ft", Torque), p("12 lbf*in", Torque), max_relative = 1e-15);
        assert_relative_eq!(p("1 slug", Mass) * 1.0, NEWTONS_PER_LBF / METRES_PER_FOOT, max_relative = 1e-15);
        assert_relative_eq!(p("1 mph", Velocity), p("1.609344 km/h", Velocity), max_relative = 1e-15);
        assert_relative_eq!(p("180 deg", Angle), std::f64::consts::PI, max_relative = 1e-15);
    }

    proptest::proptest! {
        #[test]
        fn any_finite_number_round_trips_bare(x in -1e12f64..1e12) {
            let text = format!("{x:?}");
            proptest::prop_assert_eq!(parse_quantity(&text, Dimension::Length, &UnitContext::default()), Ok(x));
        }

        #[test]
        fn arbitrary_text_never_panics(s in "\\PC{0,16}") {
            let _ = parse_quantity(&s, Dimension::Force, &UnitContext::default());
        }
    }
}
