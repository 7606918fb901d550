//! Tire force models behind one trait: the Magic Formula (MF 5.2/PAC2002, 6.1, 6.2) from `.tir`
//! property files, CommonRoad's PAC2002 subset, Fiala, Dugoff, the brush model and a linear tire.
//!
//! # Axes and signs: ISO-W (TYDEX W)
//!
//! Every model takes its operating point and reports its forces in the ISO-W (TYDEX W) contact
//! axes that `.tir` files assume: origin at the contact point, x forward along the wheel
//! heading in the road plane, y to the left, z up. With that:
//!
//! - slip angle α: tan α = V_cy/|V_cx|, positive when the contact point moves to the left of the
//!   wheel heading; a positive α gives a negative (rightward) lateral force F_y;
//! - slip ratio κ = −V_sx/|V_cx| = (Ω R_e − V_cx)/|V_cx|: positive when driving (F_x > 0), −1 for
//!   a locked wheel;
//! - camber (inclination) γ: the rotation of the wheel plane about x, positive with the top of
//!   the wheel tilted to the right (−y); camber thrust is toward the side the top leans to;
//! - F_z is the normal load, positive when the road pushes the tire up; M_x, M_y, M_z are the
//!   overturning, rolling-resistance and aligning moments about the ISO-W axes (a forward-rolling
//!   tire has M_y < 0, a tire at small positive α has M_z > 0, aligning).
//!
//! These are also the signs of CommonRoad's models in their wheel axes (x forward, y left), with
//! CommonRoad's longitudinal slip s = 1 − R_w Ω/u = −κ. [`TireForces::to_sae`] and
//! [`TireInput::from_sae`] convert to and from SAE J670 tire axes (x forward, y right, z down):
//! the same physical state read in axes turned by π about x, so F_y, F_z, M_y, M_z and α change
//! sign, and F_x, M_x, κ and γ keep theirs.
//!
//! # The models
//!
//! | model | parameters | combined slip |
//! |---|---|---|
//! | [`MagicFormula`] | a `.tir` file (FITTYP 5/6/21, 61, 62) | the MF weighting functions G_xα, G_yκ |
//! | [`CommonRoadPac2002`] | CommonRoad's PAC2002 subset (`[tire]` of the presets) | CommonRoad's |
//! | [`Fiala`] | cornering and slip stiffness, μ, contact half-length | friction ellipse |
//! | [`Dugoff`] | cornering and slip stiffness, μ, friction decay with slip speed | Dugoff's λ |
//! | [`Brush`] | cornering and slip stiffness, μ, contact half-length | the brush's own (theoretical slip) |
//! | [`LinearTire`] | cornering and slip stiffness | none (no saturation) |
//!
//! [`AnyTire`] holds any of them, for code that picks a model at run time (the CLI, vehicle
//! files) without dynamic dispatch in the per-step path. A vehicle file names its tires in
//! `[tires]` ([`spec`]); the models `std`, `mb` and `stn` take them from the vehicle.

pub mod brush;
pub mod dugoff;
pub mod fiala;
pub mod linear;
pub mod magic_formula;
pub mod pac2002;
pub mod spec;
pub mod tir;

pub use brush::Brush;
pub use dugoff::Dugoff;
pub use fiala::Fiala;
pub use linear::LinearTire;
pub use magic_formula::{MagicFormula, MfVersion};
pub use pac2002::{CommonRoadPac2002, Pac2002Variant};
pub use tir::{TirFile, TireError};

use crate::models::Arithmetic;

/// A tire's operating point in ISO-W axes (see the module docs for the signs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TireInput {
    /// Normal load F_z [N], positive pressing the tire onto the road; ≤ 0 is a lifted wheel.
    pub fz: f64,
    /// Longitudinal slip ratio κ [-], positive driving.
    pub slip_ratio: f64,
    /// Slip angle α [rad], positive with the contact point moving to the left.
    pub slip_angle: f64,
    /// Camber (inclination) angle γ [rad], positive with the top of the wheel to the right.
    pub camber: f64,
    /// Forward speed of the wheel centre V_cx [m/s]; `None`: the model's reference speed (the
    /// file's LONGVL for the Magic Formula). Only rolling resistance and speed-dependent friction use it.
    pub speed: Option<f64>,
    /// Inflation pressure [Pa]; `None`: the file's INFLPRES (or NOMPRES). Only the MF 6.x uses it.
    pub pressure: Option<f64>,
}

impl TireInput {
    /// An operating point with load `fz` [N], slip ratio `kappa` [-] and slip angle `alpha`
    /// [rad], no camber, reference speed and pressure.
    pub fn new(fz: f64, kappa: f64, alpha: f64) -> TireInput {
        TireInput { fz, slip_ratio: kappa, slip_angle: alpha, camber: 0.0, speed: None, pressure: None }
    }

    /// The same point with camber `gamma` [rad].
    pub fn with_camber(mut self, gamma: f64) -> TireInput {
        self.camber = gamma;
        self
    }

    /// An operating point given in SAE J670 tire axes (α positive to the right): α changes sign.
    pub fn from_sae(mut self) -> TireInput {
        self.slip_angle = -self.slip_angle;
        self
    }
}

/// Which inputs a model clamped to the ranges of its property file (`*_RANGE` sections), as
/// TNO's solver does. A bit set: test with the associated constants.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub struct Clamped(pub u8);

impl Clamped {
    /// F_z above FZMAX: evaluated at FZMAX.
    pub const LOAD_HIGH: u8 = 1;
    /// 0 < F_z < FZMIN: evaluated at FZMIN and scaled by F_z/FZMIN.
    pub const LOAD_LOW: u8 = 2;
    /// κ outside [KPUMIN, KPUMAX].
    pub const SLIP_RATIO: u8 = 4;
    /// α outside [ALPMIN, ALPMAX].
    pub const SLIP_ANGLE: u8 = 8;
    /// γ outside [CAMMIN, CAMMAX].
    pub const CAMBER: u8 = 16;
    /// Pressure outside [PRESMIN, PRESMAX].
    pub const PRESSURE: u8 = 32;

    /// True if nothing was clamped.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// True if `flag` is set.
    pub fn has(self, flag: u8) -> bool {
        self.0 & flag != 0
    }

    /// The names of the clamped inputs (`load`, `slip_ratio`, …), for messages.
    pub fn names(self) -> Vec<&'static str> {
        [
            (Self::LOAD_HIGH, "load above FZMAX"),
            (Self::LOAD_LOW, "load below FZMIN"),
            (Self::SLIP_RATIO, "slip_ratio outside KPUMIN..KPUMAX"),
            (Self::SLIP_ANGLE, "slip_angle outside ALPMIN..ALPMAX"),
            (Self::CAMBER, "camber outside CAMMIN..CAMMAX"),
            (Self::PRESSURE, "pressure outside PRESMIN..PRESMAX"),
        ]
        .into_iter()
        .filter(|(f, _)| self.has(*f))
        .map(|(_, n)| n)
        .collect()
    }
}

/// Steady-state tire forces and moments at the contact point, ISO-W axes, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TireForces {
    /// Longitudinal force F_x [N], positive forward (driving).
    pub fx: f64,
    /// Lateral force F_y [N], positive to the left.
    pub fy: f64,
    /// Normal load F_z [N], positive up (as given; 0 for a lifted wheel).
    pub fz: f64,
    /// Overturning moment M_x [N·m].
    pub mx: f64,
    /// Rolling-resistance moment M_y [N·m] (negative when rolling forward).
    pub my: f64,
    /// Aligning moment M_z [N·m].
    pub mz: f64,
    /// The inputs clamped to the file's ranges for this evaluation.
    pub clamped: Clamped,
}

impl TireForces {
    /// The same forces in SAE J670 tire axes (x forward, y right, z down): F_y, F_z, M_y and M_z
    /// change sign.
    pub fn to_sae(self) -> TireForces {
        TireForces { fy: -self.fy, fz: -self.fz, my: -self.my, mz: -self.mz, ..self }
    }
}

/// A steady-state tire model in ISO-W axes.
///
/// `evaluate` gives all forces and moments with the model's combined-slip law; `forces_xy` is
/// the hot path of the vehicle models (F_x and F_y only, no allocation) and defaults to it.
pub trait TireModel: Send + Sync + std::fmt::Debug {
    /// Short name (`magic-formula-6.1`, `fiala`, …).
    fn name(&self) -> &'static str;

    /// Forces and moments at an operating point.
    fn evaluate(&self, input: &TireInput) -> TireForces;

    /// (F_x, F_y) [N] at load `fz` [N], slip ratio `kappa`, slip angle `alpha` [rad] and camber
    /// `gamma` [rad], with combined slip. `arithmetic` lets CommonRoad's tire reproduce the
    /// rounding of the model that calls it; every other model ignores it.
    #[inline]
    fn forces_xy(&self, fz: f64, kappa: f64, alpha: f64, gamma: f64, arithmetic: Arithmetic) -> (f64, f64) {
        let _ = arithmetic;
        let f = self.evaluate(&TireInput::new(fz, kappa, alpha).with_camber(gamma));
        (f.fx, f.fy)
    }

    /// (F_x, F_y) [N] of `N` tires at once: lane `i` is [`TireModel::forces_xy`] of `tires[i]`
    /// at `fz[i]`, `kappa[i]`, `alpha[i]` and `gamma[i]`. The vehicle models call this for all
    /// their wheels (`mb`: 4, `std`: 2). The default evaluates the tires one by one, with the
    /// same bits as `forces_xy`; CommonRoad's PAC2002 evaluates them lane by lane in the fast
    /// arithmetic ([`pac2002::forces_lanes`]), which changes the last bits of the elementary
    /// functions only.
    #[inline]
    fn forces_xy_lanes<const N: usize>(
        tires: [&Self; N],
        fz: [f64; N],
        kappa: [f64; N],
        alpha: [f64; N],
        gamma: [f64; N],
        arithmetic: Arithmetic,
    ) -> ([f64; N], [f64; N])
    where
        Self: Sized,
    {
        per_tire(tires, fz, kappa, alpha, gamma, arithmetic)
    }

    /// The tire as mounted on the other side of the vehicle: F_y(α, γ) → −F_y(−α, −γ), with M_x
    /// and M_z mirrored the same way. Symmetric models return themselves.
    fn mirrored(&self) -> Self
    where
        Self: Sized;

    /// The nominal (rated) load F_z0 [N], where the model has one.
    fn nominal_load(&self) -> Option<f64> {
        None
    }

    /// The unloaded radius R_0 [m], where the model has one.
    fn unloaded_radius(&self) -> Option<f64> {
        None
    }

    /// The peak friction coefficients (μ_x, μ_y) [-] at load `fz` [N], zero slip and camber;
    /// `None` for a model without a friction limit (the linear tire).
    fn friction(&self, fz: f64) -> Option<(f64, f64)>;

    /// The cornering stiffness C_α = −∂F_y/∂α at α = κ = 0 [N/rad] at load `fz` (positive for a
    /// physical tire), by a central difference unless the model knows it in closed form.
    fn cornering_stiffness(&self, fz: f64) -> f64 {
        let h = 1e-6;
        let f = |a: f64| self.evaluate(&TireInput::new(fz, 0.0, a)).fy;
        -(f(h) - f(-h)) / (2.0 * h)
    }
}

/// [`TireModel::forces_xy`] of each tire in turn: the default of [`TireModel::forces_xy_lanes`].
#[inline(always)]
fn per_tire<T: TireModel, const N: usize>(
    tires: [&T; N],
    fz: [f64; N],
    kappa: [f64; N],
    alpha: [f64; N],
    gamma: [f64; N],
    arithmetic: Arithmetic,
) -> ([f64; N], [f64; N]) {
    let (mut fx, mut fy) = ([0.0; N], [0.0; N]);
    for i in 0..N {
        (fx[i], fy[i]) = tires[i].forces_xy(fz[i], kappa[i], alpha[i], gamma[i], arithmetic);
    }
    (fx, fy)
}

/// Any tire model, for run-time choice without dynamic dispatch (a `match` per call).
#[derive(Debug, Clone, PartialEq)]
#[allow(
    clippy::large_enum_variant,
    reason = "built once per wheel; boxing would add a pointer chase per call"
)]
pub enum AnyTire {
    /// A Magic Formula tire from a property file.
    MagicFormula(MagicFormula),
    /// CommonRoad's PAC2002 subset.
    CommonRoad(CommonRoadPac2002),
    /// Fiala.
    Fiala(Fiala),
    /// Dugoff.
    Dugoff(Dugoff),
    /// The brush model.
    Brush(Brush),
    /// A linear tire.
    Linear(LinearTire),
}

macro_rules! each_tire {
    ($self:expr, $t:ident => $e:expr) => {
        match $self {
            AnyTire::MagicFormula($t) => $e,
            AnyTire::CommonRoad($t) => $e,
            AnyTire::Fiala($t) => $e,
            AnyTire::Dugoff($t) => $e,
            AnyTire::Brush($t) => $e,
            AnyTire::Linear($t) => $e,
        }
    };
}

impl TireModel for AnyTire {
    fn name(&self) -> &'static str {
        each_tire!(self, t => t.name())
    }
    #[inline]
    fn evaluate(&self, input: &TireInput) -> TireForces {
        each_tire!(self, t => t.evaluate(input))
    }
    #[inline]
    fn forces_xy(&self, fz: f64, kappa: f64, alpha: f64, gamma: f64, arithmetic: Arithmetic) -> (f64, f64) {
        each_tire!(self, t => t.forces_xy(fz, kappa, alpha, gamma, arithmetic))
    }
    /// All of them CommonRoad's PAC2002: its lane-wise evaluation, the same bits as the
    /// monomorphised [`CommonRoadPac2002`]; otherwise tire by tire.
    #[inline]
    fn forces_xy_lanes<const N: usize>(
        tires: [&Self; N],
        fz: [f64; N],
        kappa: [f64; N],
        alpha: [f64; N],
        gamma: [f64; N],
        arithmetic: Arithmetic,
    ) -> ([f64; N], [f64; N]) {
        if N > 0
            && let AnyTire::CommonRoad(first) = tires[0]
        {
            let mut commonroad = [first; N];
            for (slot, tire) in commonroad.iter_mut().zip(tires) {
                match tire {
                    AnyTire::CommonRoad(t) => *slot = t,
                    _ => return per_tire(tires, fz, kappa, alpha, gamma, arithmetic),
                }
            }
            return CommonRoadPac2002::forces_xy_lanes(commonroad, fz, kappa, alpha, gamma, arithmetic);
        }
        per_tire(tires, fz, kappa, alpha, gamma, arithmetic)
    }
    fn mirrored(&self) -> Self {
        match self {
            AnyTire::MagicFormula(t) => AnyTire::MagicFormula(t.mirrored()),
            AnyTire::CommonRoad(t) => AnyTire::CommonRoad(t.mirrored()),
            AnyTire::Fiala(t) => AnyTire::Fiala(t.mirrored()),
            AnyTire::Dugoff(t) => AnyTire::Dugoff(t.mirrored()),
            AnyTire::Brush(t) => AnyTire::Brush(t.mirrored()),
            AnyTire::Linear(t) => AnyTire::Linear(t.mirrored()),
        }
    }
    fn nominal_load(&self) -> Option<f64> {
        each_tire!(self, t => t.nominal_load())
    }
    fn unloaded_radius(&self) -> Option<f64> {
        each_tire!(self, t => t.unloaded_radius())
    }
    fn friction(&self, fz: f64) -> Option<(f64, f64)> {
        each_tire!(self, t => t.friction(fz))
    }
    fn cornering_stiffness(&self, fz: f64) -> f64 {
        each_tire!(self, t => t.cornering_stiffness(fz))
    }
}

/// Checks a model parameter: finite and strictly positive.
pub(crate) fn positive(model: &'static str, key: &'static str, value: f64) -> Result<f64, TireError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(TireError::Invalid { model, key, value, expected: "a finite value > 0" })
    }
}

/// Checks a model parameter: finite and ≥ 0.
pub(crate) fn non_negative(model: &'static str, key: &'static str, value: f64) -> Result<f64, TireError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(TireError::Invalid { model, key, value, expected: "a finite value ≥ 0" })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sae_conversion_is_a_half_turn_about_x() {
        let f = TireForces { fx: 1.0, fy: 2.0, fz: 3.0, mx: 4.0, my: 5.0, mz: 6.0, clamped: Clamped(0) };
        let s = f.to_sae();
        assert_eq!((s.fx, s.fy, s.fz, s.mx, s.my, s.mz), (1.0, -2.0, -3.0, 4.0, -5.0, -6.0));
        assert_eq!(s.to_sae(), f);
        let i = TireInput::new(4000.0, 0.1, 0.05).with_camber(0.02).from_sae();
        assert_eq!((i.slip_ratio, i.slip_angle, i.camber), (0.1, -0.05, 0.02));
    }

    #[test]
    fn clamp_flags_name_the_inputs() {
        let c = Clamped(Clamped::LOAD_HIGH | Clamped::CAMBER);
        assert_eq!(c.names(), vec!["load above FZMAX", "camber outside CAMMIN..CAMMAX"]);
        assert!(Clamped::default().is_empty());
    }
}
