//! The edge of the tool: every command-line quantity becomes a typed, validated value here, once.
//!
//! A quantity option is declared with its dimension as its type, and clap parses it with the
//! value parser of that type, so a subcommand's `run` receives quantities, never strings:
//!
//! ```ignore
//! #[derive(clap::Args)]
//! struct MyArgs {
//!     /// Total mass.
//!     #[arg(long, value_parser = Mass::positive())]   // `--mass: `-5kg` must be positive (a mass > 0)`
//!     mass: Mass,
//!     /// Road grade, uphill positive.
//!     #[arg(long, default_value = "0", value_parser = Angle::checked(within_quarter_turn))]
//!     grade: Angle,
//!     /// Braking or accelerating, `-0.5g` or `-4.9m/s^2`.
//!     #[arg(long, default_value = "0")]                // no parser named: any acceleration
//!     ax: Acceleration,
//!     /// Wheel contacts `x,y`, repeated.
//!     #[arg(long = "wheel", action = clap::ArgAction::Append)]
//!     wheels: Vec<Vector<dim::Length, 2>>,
//!     #[command(flatten)]
//!     gravity: GravityArg,                               // only where gravity is used
//! }
//! // in run():
//! let units = a.gravity.units();
//! let m = a.mass.si();                  // kg
//! let ax = a.ax.si_with(&units)?;       // m/s²: `g` is known only now
//! let [x, y] = a.wheels[0].si();        // m
//! ```
//!
//! - Types: [`Q<D>`] for one value of dimension `D` (aliases [`Mass`], [`Length`], [`Angle`], …),
//!   [`Vector<D, N>`] for `x,y,z`, [`List<D>`] for a comma list of any length, [`AnyVector3`] for a
//!   vector whose components may be of any one dimension. Each keeps the option's name and the text
//!   as typed, so later checks can name both ([`Q::option`], [`Q::text`]).
//! - Rules: `Q::<D>::positive()`, or `checked(f)` with a function of your own;
//!   without `value_parser = …` any value of the dimension is accepted. Errors are one line,
//!   `--option: message`, and exit with status 1 (see `main`).
//! - The unit `g`: an acceleration keeps its dependence on g until [`Q::si_with`] is given the
//!   subcommand's [`UnitContext`] ([`GravityArg::units`]); every other dimension is SI at once
//!   ([`Q::si`]). Subcommands without [`GravityArg`] use `UnitContext::default()` (9.81 m/s²).
//! - A leading minus is a value, not a flag, for every option of these types (`--ax -0.3g`):
//!   [`accept_negative_values`] sets that on the whole command tree, so no option needs
//!   `allow_hyphen_values`.
//! - Vehicles: [`VehicleArgs`] (preset or file plus overrides) and [`read_vehicle`].
//!
//! [`Edge`] and [`load_vehicle`] are the string-based helpers of the subcommands not yet moved to
//! these types; they are transitional and go when the last of them has switched.

use anyhow::{Result, anyhow, bail};
use clap::Args;
use clap::builder::TypedValueParser;
use std::any::TypeId;
use std::ffi::OsStr;
use std::marker::PhantomData;
use vdyn::units::{Dimension, Quantity, UnitContext, parse_quantity};
use vdyn::vehicle::Vehicle;

/// The dimensions of command-line quantities, as types.
pub mod dim {
    use vdyn::units::Dimension;

    /// A dimension as a type: what [`super::Q`] is parsed as.
    pub trait Dim: Clone + Send + Sync + 'static {
        /// The dimension.
        const DIMENSION: Dimension;
    }

    /// Dimensions no unit of which depends on the gravity constant (all but acceleration).
    pub trait GravityFree: Dim {}

    macro_rules! dims {
        ($($(#[$doc:meta])* $name:ident => $dimension:ident $(, $free:ident)?;)*) => {$(
            $(#[$doc])*
            #[derive(Debug, Clone, Copy)]
            pub struct $name;
            impl Dim for $name {
                const DIMENSION: Dimension = Dimension::$dimension;
            }
            $(impl $free for $name {})?
        )*
            /// Calls `$f!(Marker)` for every dimension marker (used to list the quantity types).
            macro_rules! for_each_dim {
                ($f:ident) => { $($f!($name);)* };
            }
            pub(crate) use for_each_dim;
        };
    }

    dims! {
        /// A pure number or ratio (`0.8`, `80%`).
        Ratio => Dimensionless, GravityFree;
        /// Length [m].
        Length => Length, GravityFree;
        /// Mass [kg].
        Mass => Mass, GravityFree;
        /// Force [N].
        Force => Force, GravityFree;
        /// Plane angle [rad]; `%` is a grade.
        Angle => Angle, GravityFree;
        /// Time [s].
        Time => Time, GravityFree;
        /// Speed [m/s].
        Velocity => Velocity, GravityFree;
        /// Acceleration [m/s²]; `g` is the subcommand's gravity constant.
        Acceleration => Acceleration;
        /// Angular velocity [rad/s].
        AngularVelocity => AngularVelocity, GravityFree;
        /// Angular acceleration [rad/s²].
        AngularAcceleration => AngularAcceleration, GravityFree;
        /// Torque [N·m].
        Torque => Torque, GravityFree;
        /// Moment of inertia [kg·m²].
        Inertia => Inertia, GravityFree;
        /// Frequency [Hz].
        Frequency => Frequency, GravityFree;
    }
}

use dim::{Dim, GravityFree};

/// A quantity option's value: parsed and checked against its dimension `D`, with the option's name
/// and the text as typed.
#[derive(Debug, Clone)]
pub struct Q<D> {
    quantity: Quantity,
    /// SI value with the default gravity (the value for every dimension but acceleration).
    si: f64,
    option: String,
    dim: PhantomData<fn() -> D>,
}

/// A mass option [kg].
pub type Mass = Q<dim::Mass>;
/// A length option [m].
pub type Length = Q<dim::Length>;
/// A force option [N].
pub type Force = Q<dim::Force>;
/// An angle option [rad].
pub type Angle = Q<dim::Angle>;
/// A time option [s].
pub type Time = Q<dim::Time>;
/// An acceleration option [m/s²], resolved with the gravity constant ([`Q::si_with`]).
pub type Acceleration = Q<dim::Acceleration>;
/// An angular-velocity option [rad/s].
pub type AngularVelocity = Q<dim::AngularVelocity>;
/// A torque option [N·m].
pub type Torque = Q<dim::Torque>;
/// A moment-of-inertia option [kg·m²].
pub type Inertia = Q<dim::Inertia>;
/// A dimensionless option (a coefficient, a ratio).
pub type Ratio = Q<dim::Ratio>;

impl<D: Dim> Q<D> {
    /// The option it was given to (`--mass`).
    pub fn option(&self) -> &str {
        &self.option
    }

    /// The value as typed.
    pub fn text(&self) -> &str {
        self.quantity.text()
    }

    /// The sign of the value (−1, 0, +1), the same whatever the gravity constant.
    pub fn sign(&self) -> f64 {
        self.quantity.sign()
    }

    /// Any value of the dimension.
    pub fn any() -> QuantityParser<D> {
        QuantityParser { rule: Rule::Any, dim: PhantomData }
    }

    /// A value > 0: `--mass: `-5kg` must be positive (a mass > 0)`.
    pub fn positive() -> QuantityParser<D> {
        QuantityParser { rule: Rule::Positive, dim: PhantomData }
    }

    /// A value that passes `check`, which returns the whole error message when it does not.
    pub fn checked(check: fn(&Q<D>) -> Result<(), String>) -> QuantityParser<D> {
        QuantityParser { rule: Rule::Check(check), dim: PhantomData }
    }

    fn parse(option: &str, text: &str) -> Result<Q<D>, String> {
        let quantity = Quantity::parse(text, D::DIMENSION).map_err(|e| format!("{option}: {e}"))?;
        let si = quantity.si(&UnitContext::default()).map_err(|e| format!("{option}: {e}"))?;
        Ok(Q { quantity, si, option: option.to_string(), dim: PhantomData })
    }
}

impl<D: GravityFree> Q<D> {
    /// The SI value.
    pub fn si(&self) -> f64 {
        self.si
    }
}

impl Q<dim::Acceleration> {
    /// The SI value [m/s²], with `g` worth `units.gravity`.
    pub fn si_with(&self, units: &UnitContext) -> Result<f64> {
        self.quantity.si(units).map_err(|e| anyhow!("{}: {e}", self.option))
    }
}

/// What a quantity option must satisfy beyond its dimension.
#[derive(Clone, Copy)]
enum Rule<D> {
    Any,
    Positive,
    Check(fn(&Q<D>) -> Result<(), String>),
}

/// The clap value parser of a quantity option (see the module docs).
#[derive(Clone)]
pub struct QuantityParser<D> {
    rule: Rule<D>,
    dim: PhantomData<fn() -> D>,
}

/// The option's name as the user writes it (`--mass`).
fn option_name(arg: Option<&clap::Arg>) -> String {
    match arg {
        Some(a) => match a.get_long() {
            Some(long) => format!("--{long}"),
            None => a.get_id().to_string(),
        },
        None => "value".to_string(),
    }
}

/// A one-line validation error (printed by `main` as `error: MESSAGE`, exit status 1).
fn invalid(message: String) -> clap::Error {
    clap::Error::raw(clap::error::ErrorKind::ValueValidation, message)
}

fn utf8<'a>(option: &str, value: &'a OsStr) -> Result<&'a str, clap::Error> {
    value.to_str().ok_or_else(|| invalid(format!("{option}: the value is not valid UTF-8")))
}

impl<D: Dim> TypedValueParser for QuantityParser<D> {
    type Value = Q<D>;

    fn parse_ref(
        &self,
        _cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &OsStr,
    ) -> Result<Q<D>, clap::Error> {
        let option = option_name(arg);
        let q = Q::<D>::parse(&option, utf8(&option, value)?).map_err(invalid)?;
        let described = D::DIMENSION.described();
        match self.rule {
            Rule::Any => Ok(q),
            Rule::Positive if q.sign() > 0.0 => Ok(q),
            Rule::Positive => {
                Err(invalid(format!("{option}: `{}` must be positive ({described} > 0)", q.text())))
            }
            Rule::Check(check) => check(&q).map(|()| q).map_err(invalid),
        }
    }
}

impl<D: Dim> clap::builder::ValueParserFactory for Q<D> {
    type Parser = QuantityParser<D>;
    fn value_parser() -> QuantityParser<D> {
        Q::<D>::any()
    }
}

/// An angle strictly between −90° and 90° (a grade, an incline, a steer angle). The message names
/// the option, the value in radians and degrees, and that a bare number is in radians.
pub fn within_quarter_turn(q: &Angle) -> Result<(), String> {
    let angle = q.si();
    if angle.abs() < std::f64::consts::FRAC_PI_2 {
        return Ok(());
    }
    let (option, t) = (q.option(), q.text());
    let deg = crate::output::fmt_num(angle.to_degrees());
    Err(if t.parse::<f64>().is_ok() {
        format!(
            "{option}: {t} rad ({deg} deg) is outside -90 deg..90 deg (a bare number is in radians; write `{t}deg` or `{t}%`)"
        )
    } else {
        format!(
            "{option}: `{t}` = {} rad ({deg} deg) is outside -90 deg..90 deg (ends excluded; a bare number is in radians)",
            crate::output::fmt_num(angle)
        )
    })
}

/// A comma-separated vector of exactly `N` components of dimension `D` (`20m/s,0,0`).
#[derive(Debug, Clone)]
pub struct Vector<D, const N: usize> {
    items: Vec<Q<D>>,
}

impl<D: Dim, const N: usize> Vector<D, N> {
    fn parse(option: &str, text: &str) -> Result<Self, String> {
        let parts: Vec<&str> = text.split(',').collect();
        if parts.len() != N {
            let e = vdyn::UnitError::WrongLength {
                text: text.trim().to_string(),
                found: parts.len(),
                expected: N,
            };
            return Err(format!("{option}: {e}"));
        }
        Ok(Vector { items: parts.iter().map(|p| Q::<D>::parse(option, p)).collect::<Result<_, _>>()? })
    }
}

impl<D: GravityFree, const N: usize> Vector<D, N> {
    /// The SI components.
    pub fn si(&self) -> [f64; N] {
        let mut out = [0.0; N];
        for (slot, q) in out.iter_mut().zip(&self.items) {
            *slot = q.si();
        }
        out
    }
}

impl<const N: usize> Vector<dim::Acceleration, N> {
    /// The SI components [m/s²], with `g` worth `units.gravity`.
    pub fn si_with(&self, units: &UnitContext) -> Result<[f64; N]> {
        let mut out = [0.0; N];
        for (slot, q) in out.iter_mut().zip(&self.items) {
            *slot = q.si_with(units)?;
        }
        Ok(out)
    }
}

/// The clap value parser of [`Vector`] and [`List`].
#[derive(Clone)]
pub struct ListParser<T>(fn(&str, &str) -> Result<T, String>);

impl<T: Clone + Send + Sync + 'static> TypedValueParser for ListParser<T> {
    type Value = T;

    fn parse_ref(
        &self,
        _cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &OsStr,
    ) -> Result<T, clap::Error> {
        let option = option_name(arg);
        (self.0)(&option, utf8(&option, value)?).map_err(invalid)
    }
}

impl<D: Dim, const N: usize> clap::builder::ValueParserFactory for Vector<D, N> {
    type Parser = ListParser<Vector<D, N>>;
    fn value_parser() -> Self::Parser {
        ListParser(Vector::<D, N>::parse)
    }
}

/// A comma-separated list of any length, one dimension for all (`1.52m,1.48m`).
#[derive(Debug, Clone)]
pub struct List<D> {
    items: Vec<Q<D>>,
}

impl<D: Dim> List<D> {
    fn parse(option: &str, text: &str) -> Result<Self, String> {
        Ok(List { items: text.split(',').map(|p| Q::<D>::parse(option, p)).collect::<Result<_, _>>()? })
    }

    /// The whole list as typed, for messages.
    pub fn text(&self) -> String {
        self.items.iter().map(Q::text).collect::<Vec<_>>().join(",")
    }
}

impl<D: GravityFree> List<D> {
    /// The SI entries.
    pub fn si(&self) -> Vec<f64> {
        self.items.iter().map(Q::si).collect()
    }
}

impl<D: Dim> clap::builder::ValueParserFactory for List<D> {
    type Parser = ListParser<List<D>>;
    fn value_parser() -> Self::Parser {
        ListParser(List::<D>::parse)
    }
}

/// A vector `x,y,z` whose components may carry the units of any one dimension (`20m/s,0,0`,
/// `1kN,0,0`); bare numbers are taken as that dimension's SI value.
#[derive(Debug, Clone)]
pub struct AnyVector3 {
    items: [Quantity; 3],
    /// The dimension of the components with a unit, if any has one.
    pub dimension: Option<Dimension>,
    option: String,
}

impl AnyVector3 {
    fn parse(option: &str, text: &str) -> Result<Self, String> {
        let parts: Vec<&str> = text.split(',').collect();
        let [x, y, z] = parts.as_slice() else {
            return Err(format!(
                "{option}: `{text}` has {}, expected 3 (x,y,z)",
                vdyn::suggest::count(parts.len(), "component")
            ));
        };
        let mut dimension = None;
        let mut parse = |part: &str| -> Result<Quantity, String> {
            let q = Quantity::parse_any(part).map_err(|e| format!("{option}: {e}"))?;
            let d = q.dimension();
            if d != Dimension::Dimensionless {
                match dimension {
                    Some(prev) if prev != d => {
                        return Err(format!(
                            "{option}: `{text}` mixes {prev} and {d}; give all components in one dimension"
                        ));
                    }
                    _ => dimension = Some(d),
                }
            }
            Ok(q)
        };
        let items = [parse(x)?, parse(y)?, parse(z)?];
        Ok(AnyVector3 { items, dimension, option: option.to_string() })
    }

    /// The SI components, with `g` worth `units.gravity`.
    pub fn si_with(&self, units: &UnitContext) -> Result<[f64; 3]> {
        let mut out = [0.0; 3];
        for (slot, q) in out.iter_mut().zip(&self.items) {
            *slot = q.si(units).map_err(|e| anyhow!("{}: {e}", self.option))?;
        }
        Ok(out)
    }
}

impl clap::builder::ValueParserFactory for AnyVector3 {
    type Parser = ListParser<AnyVector3>;
    fn value_parser() -> Self::Parser {
        ListParser(AnyVector3::parse)
    }
}

/// The types whose options take a leading minus as part of the value.
fn quantity_types() -> Vec<TypeId> {
    let mut ids = vec![TypeId::of::<AnyVector3>()];
    macro_rules! push {
        ($d:ident) => {
            ids.push(TypeId::of::<Q<dim::$d>>());
            ids.push(TypeId::of::<List<dim::$d>>());
            ids.push(TypeId::of::<Vector<dim::$d, 2>>());
            ids.push(TypeId::of::<Vector<dim::$d, 3>>());
        };
    }
    dim::for_each_dim!(push);
    ids
}

/// Lets every quantity option of `cmd` and its subcommands take a value that starts with a minus
/// (`--ax -0.3g`, `--wheel -0.8,0.55`), so that no option has to say `allow_hyphen_values`.
pub fn accept_negative_values(cmd: clap::Command) -> clap::Command {
    fn walk(cmd: clap::Command, ids: &[TypeId]) -> clap::Command {
        cmd.mut_args(|a| {
            let quantity = ids.iter().any(|id| a.get_value_parser().type_id() == *id);
            if quantity { a.allow_hyphen_values(true) } else { a }
        })
        .mut_subcommands(|c| walk(c, ids))
    }
    walk(cmd, &quantity_types())
}

/// The gravity constant of a subcommand that uses one (`--gravity`); only such subcommands
/// flatten this in.
#[derive(Debug, Clone, Args)]
pub struct GravityArg {
    /// Gravity constant g: the weight↔mass conversion and the value of the unit `g` in inputs and
    /// vehicle files.
    #[arg(long, value_name = "ACCEL", default_value = "9.81m/s^2", value_parser = Acceleration::positive())]
    gravity: Acceleration,
}

impl GravityArg {
    /// The unit context of the subcommand (its own `g` units are the default's: `--gravity 1g` is
    /// 9.81 m/s²).
    pub fn units(&self) -> UnitContext {
        UnitContext { gravity: self.gravity.si }
    }

    /// The transitional string-based helpers with this gravity.
    pub fn edge(&self) -> Edge {
        Edge { ctx: self.units() }
    }
}

/// Reads a vehicle from a preset name or a TOML file path, with `units` for `g` in the file.
pub fn read_vehicle(spec: &str, units: &UnitContext) -> Result<Vehicle> {
    Vehicle::load(spec, units).map_err(|e| match e {
        vdyn::VehicleError::Io { path, message } => anyhow!("--vehicle: cannot read `{path}`: {message}"),
        e @ vdyn::VehicleError::UnknownPreset { .. } => anyhow!("--vehicle: {e}"),
        e => e.into(),
    })
}

/// Transitional: [`read_vehicle`] with the gravity of an [`Edge`].
pub fn load_vehicle(spec: &str, edge: &Edge) -> Result<Vehicle> {
    read_vehicle(spec, &edge.ctx)
}

/// Transitional string-based conversion, for the subcommands that still take quantities as
/// strings: the typed options above replace it.
#[derive(Debug, Clone, Copy)]
pub struct Edge {
    /// The unit context (gravity constant).
    pub ctx: UnitContext,
}

impl Edge {
    /// A quantity option that must be given.
    pub fn quantity(&self, option: &str, text: &str, dim: Dimension) -> Result<f64> {
        parse_quantity(text, dim, &self.ctx).map_err(|e| anyhow!("{option}: {e}"))
    }

    /// A quantity that must be strictly positive.
    pub fn positive(&self, option: &str, text: &str, dim: Dimension) -> Result<f64> {
        let v = self.quantity(option, text, dim)?;
        if v <= 0.0 {
            bail!("{option}: `{text}` must be positive ({} > 0)", dim.described());
        }
        Ok(v)
    }

    /// An optional quantity option.
    pub fn opt(&self, option: &str, text: &Option<String>, dim: Dimension) -> Result<Option<f64>> {
        text.as_deref().map(|t| self.quantity(option, t, dim)).transpose()
    }

    /// A quantity that must not be negative.
    pub fn non_negative(&self, option: &str, text: &str, dim: Dimension) -> Result<f64> {
        let v = self.quantity(option, text, dim)?;
        if v < 0.0 {
            bail!("{option}: `{text}` must not be negative ({} ≥ 0)", dim.described());
        }
        Ok(v)
    }

    /// A comma-separated list of any length.
    pub fn list(&self, option: &str, text: &str, dim: Dimension) -> Result<Vec<f64>> {
        vdyn::units::parse_list(text, dim, &self.ctx).map_err(|e| anyhow!("{option}: {e}"))
    }
}

/// The arithmetic named by option `option` (`fast` or `parity`).
pub fn arithmetic(option: &str, name: &str) -> Result<vdyn::models::Arithmetic> {
    use vdyn::models::Arithmetic;
    Arithmetic::parse(name).ok_or_else(|| {
        anyhow!(
            "{option}: `{name}` is not one of {}{}",
            Arithmetic::NAMES,
            vdyn::suggest::hint_among(name, Arithmetic::NAMES)
        )
    })
}

/// Standstill, gear and road grade of the CommonRoad-family models (`simulate`, `sweep`,
/// `derivative`, `understeer`).
#[derive(Debug, Clone, Default, clap::Args)]
pub struct ModelFlags {
    /// Standstill and low speed: `physical` (default: the longitudinal input is a drive/brake
    /// demand, a brake stops the vehicle and holds it, smooth launch and hand-over) or
    /// `commonroad` (CommonRoad 3.0.2's low-speed switches; the input is the acceleration, so a
    /// negative one reverses the vehicle once it stops). `--low-speed commonroad --arithmetic
    /// parity` is the CommonRoad package bit for bit.
    #[arg(long, value_name = "physical|commonroad")]
    pub low_speed: Option<String>,
    /// Gear: `forward` (default) or `reverse`, where a positive longitudinal demand drives
    /// backwards (physical low speed only).
    #[arg(long, value_name = "forward|reverse")]
    pub gear: Option<String>,
    /// Road grade along the vehicle's heading, positive facing uphill: `6%` (rise over run),
    /// `3deg`, `0.05rad` (default level; physical low speed only).
    #[arg(long, allow_hyphen_values = true)]
    pub grade: Option<String>,
}

impl ModelFlags {
    /// Applies the flags given to `options`; every value is checked.
    pub fn apply(&self, edge: &Edge, options: &mut vdyn::models::ModelOptions) -> Result<()> {
        if let Some(name) = &self.low_speed {
            options.low_speed = name.parse().map_err(|e| anyhow!("--low-speed: {e}"))?;
        }
        if let Some(name) = &self.gear {
            options.gear = name.parse().map_err(|e| anyhow!("--gear: {e}"))?;
        }
        if let Some(text) = &self.grade {
            options.grade = edge.quantity("--grade", text, vdyn::units::Dimension::Angle)?;
        }
        options.validate().map_err(|e| anyhow!("--grade: {e}"))
    }
}

/// A CG height ≥ 0 (the message says it is below the ground).
fn on_or_above_ground(q: &Length) -> Result<(), String> {
    if q.si() < 0.0 {
        return Err(format!(
            "{}: {} m is below the ground; expected a height ≥ 0",
            q.option(),
            crate::output::fmt_num(q.si())
        ));
    }
    Ok(())
}

/// The vehicle options shared by the quasi-static and kinematic subcommands.
#[derive(Debug, Clone, Args, Default)]
pub struct VehicleArgs {
    /// Vehicle preset name (see `vdyn vehicles`) or path to a vehicle TOML file. The flags below
    /// override its values.
    #[arg(long, value_name = "PRESET|FILE")]
    pub vehicle: Option<String>,
    /// Total mass (e.g. `1500kg`, `3300lb`).
    #[arg(long, conflicts_with = "weight", value_parser = Mass::positive())]
    pub mass: Option<Mass>,
    /// Total weight W = m g (e.g. `14.7kN`, `3300lbf`); converted to mass with the gravity constant.
    #[arg(long, value_parser = Force::positive())]
    pub weight: Option<Force>,
    /// Wheelbase L (e.g. `2.7m`, `106in`).
    #[arg(long, value_parser = Length::positive())]
    pub wheelbase: Option<Length>,
    /// Distance from the front axle back to the CG, along x (Gillespie's b, CommonRoad's a).
    #[arg(long, value_parser = Length::positive())]
    pub cg_to_front: Option<Length>,
    /// Distance from the CG back to the rear axle, along x (Gillespie's c, CommonRoad's b).
    #[arg(long, value_parser = Length::positive())]
    pub cg_to_rear: Option<Length>,
    /// Height of the CG above the ground h.
    #[arg(long, value_parser = Length::checked(on_or_above_ground))]
    pub cg_height: Option<Length>,
}

/// The vehicle quantities a quasi-static or kinematic analysis needs, after presets and flags.
#[derive(Debug, Clone)]
pub struct VehicleBasics {
    /// Name for reports (`custom` when only flags were given).
    pub name: String,
    /// Total mass [kg], if known.
    pub mass: Option<f64>,
    /// CG height [m], if known.
    pub cg_height: Option<f64>,
    /// Front axle to CG [m].
    pub cg_to_front_axle: f64,
    /// CG to rear axle [m].
    pub cg_to_rear_axle: f64,
    /// The full vehicle when a preset or file was given.
    pub vehicle: Option<Vehicle>,
}

impl VehicleBasics {
    /// Wheelbase [m].
    pub fn wheelbase(&self) -> f64 {
        self.cg_to_front_axle + self.cg_to_rear_axle
    }

    /// The mass or an error naming the options and the vehicle-file key that give it.
    pub fn require_mass(&self) -> Result<f64> {
        self.mass.ok_or_else(|| match self.vehicle {
            Some(_) => anyhow!(
                "no mass for vehicle `{}`: give --mass or --weight, or add `mass` to its vehicle file",
                self.name
            ),
            None => anyhow!("no mass: give --mass or --weight (or a --vehicle whose file has `mass`)"),
        })
    }

    /// The CG height or an error naming the option and the vehicle-file key that give it.
    pub fn require_cg_height(&self) -> Result<f64> {
        self.cg_height.ok_or_else(|| match self.vehicle {
            Some(_) => anyhow!(
                "no CG height for vehicle `{}`: give --cg-height, or add `cg_height` to its vehicle file",
                self.name
            ),
            None => anyhow!("no CG height: give --cg-height (or a --vehicle whose file has `cg_height`)"),
        })
    }
}

impl VehicleArgs {
    /// The mass from --mass or --weight (with the gravity of `units`), if either is given.
    pub fn mass_flag(&self, units: &UnitContext) -> Option<f64> {
        match (&self.mass, &self.weight) {
            (Some(m), _) => Some(m.si()),
            (None, Some(w)) => Some(w.si() / units.gravity),
            (None, None) => None,
        }
    }

    /// Resolves the preset or file and applies the flag overrides; `units` gives the gravity
    /// (weight → mass, `g` in a vehicle file).
    ///
    /// Longitudinal geometry: any two of `--wheelbase`, `--cg-to-front`, `--cg-to-rear` fix it;
    /// with a vehicle given, one flag alone replaces that value and keeps the front-axle-to-CG
    /// distance (or, for `--cg-to-front`, the CG-to-rear distance); all three must agree.
    pub fn resolve(&self, units: &UnitContext) -> Result<VehicleBasics> {
        let vehicle = self.vehicle.as_deref().map(|v| read_vehicle(v, units)).transpose()?;
        let wheelbase = self.wheelbase.as_ref().map(Q::si);
        let a_flag = self.cg_to_front.as_ref().map(Q::si);
        let b_flag = self.cg_to_rear.as_ref().map(Q::si);
        let base = vehicle.as_ref().map(|v| (v.cg_to_front_axle, v.cg_to_rear_axle));
        let (a, b) = match (wheelbase, a_flag, b_flag) {
            (Some(l), Some(a), Some(b)) => {
                if (a + b - l).abs() > 1e-9 * l {
                    bail!(
                        "--wheelbase {l} m disagrees with --cg-to-front {a} m + --cg-to-rear {b} m = {} m",
                        a + b
                    );
                }
                (a, b)
            }
            (Some(l), Some(a), None) => (a, l - a),
            (Some(l), None, Some(b)) => (l - b, b),
            (None, Some(a), Some(b)) => (a, b),
            (l, a, b) => match base {
                Some((a0, b0)) => match (l, a, b) {
                    (Some(l), None, None) => (a0, l - a0),
                    (None, Some(a), None) => (a, b0),
                    (None, None, Some(b)) => (a0, b),
                    _ => (a0, b0),
                },
                None => bail!(
                    "the longitudinal CG position is not fixed: give --vehicle, or two of --wheelbase, --cg-to-front, --cg-to-rear"
                ),
            },
        };
        if a < 0.0 || b < 0.0 {
            bail!(
                "the CG lies outside the wheelbase (front axle to CG {a} m, CG to rear axle {b} m): check --wheelbase, --cg-to-front and --cg-to-rear"
            );
        }
        let mass = self.mass_flag(units).or_else(|| vehicle.as_ref().and_then(|v| v.mass));
        let cg_height =
            self.cg_height.as_ref().map(Q::si).or_else(|| vehicle.as_ref().and_then(|v| v.cg_height));
        Ok(VehicleBasics {
            name: vehicle.as_ref().map_or_else(|| "custom".to_string(), |v| v.name.clone()),
            mass,
            cg_height,
            cg_to_front_axle: a,
            cg_to_rear_axle: b,
            vehicle,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Debug, Parser)]
    struct Probe {
        #[arg(long, value_parser = Mass::positive())]
        mass: Option<Mass>,
        #[arg(long, default_value = "0")]
        ax: Acceleration,
        #[arg(long, default_value = "0", value_parser = Angle::checked(within_quarter_turn))]
        grade: Angle,
        #[arg(long = "wheel", action = clap::ArgAction::Append)]
        wheels: Vec<Vector<dim::Length, 2>>,
        #[arg(long)]
        track: Option<List<dim::Length>>,
        #[command(flatten)]
        gravity: GravityArg,
    }

    fn probe(args: &[&str]) -> Result<Probe, String> {
        let cmd = accept_negative_values(<Probe as clap::CommandFactory>::command());
        let m = cmd
            .try_get_matches_from(std::iter::once("probe").chain(args.iter().copied()))
            .map_err(|e| e.to_string())?;
        <Probe as clap::FromArgMatches>::from_arg_matches(&m).map_err(|e| e.to_string())
    }

    #[test]
    fn options_arrive_typed_in_si_with_g_resolved_by_the_subcommands_gravity() {
        let p =
            probe(&["--mass", "3300lb", "--ax", "-0.5g", "--wheel", "-0.8,55cm", "--gravity", "10"]).unwrap();
        assert!((p.mass.as_ref().unwrap().si() - 3300.0 * 0.453_592_37).abs() < 1e-9);
        assert_eq!(p.ax.si_with(&p.gravity.units()).unwrap(), -5.0);
        assert_eq!(p.ax.si_with(&UnitContext::default()).unwrap(), -0.5 * vdyn::DEFAULT_GRAVITY);
        assert_eq!(p.wheels[0].si(), [-0.8, 0.55]);
        assert_eq!(p.gravity.units().gravity, 10.0);
        let d = probe(&[]).unwrap();
        assert_eq!(
            d.gravity.units(),
            UnitContext::default(),
            "the default --gravity is the crate's constant"
        );
    }

    #[test]
    fn errors_name_the_option_and_the_value_in_todays_words() {
        let err = probe(&["--mass", "-5kg"]).unwrap_err();
        assert!(err.contains("--mass: `-5kg` must be positive (a mass > 0)"), "{err}");
        let err = probe(&["--mass", "1500N"]).unwrap_err();
        assert!(err.contains("--mass: `1500N`: `N` is a force, expected a mass"), "{err}");
        let err = probe(&["--grade", "-10"]).unwrap_err();
        assert!(err.contains("--grade: -10 rad (-572.958 deg) is outside -90 deg..90 deg"), "{err}");
        let err = probe(&["--wheel", "1,2,3"]).unwrap_err();
        assert!(err.contains("--wheel: `1,2,3` has 3 components, expected 2"), "{err}");
        let err = probe(&["--gravity", "0"]).unwrap_err();
        assert!(err.contains("--gravity: `0` must be positive (an acceleration > 0)"), "{err}");
        let err = probe(&["--ax", "1e307g", "--gravity", "1e10"]).map(|p| p.ax.si_with(&p.gravity.units()));
        assert!(
            matches!(err, Ok(Err(ref e)) if e.to_string().contains("--ax: `1e307g` is not a finite")),
            "{err:?}"
        );
        assert!(probe(&["--track", "1.5m,-1"]).is_ok_and(|p| p.track.unwrap().si() == vec![1.5, -1.0]));
    }
}
