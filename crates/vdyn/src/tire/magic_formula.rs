//! The Magic Formula tire model, steady state: MF 5.2/PAC2002, MF 6.1 and MF 6.2, read from a
//! `.tir` property file.
//!
//! Forces F_x, F_y, moments M_x, M_y, M_z with combined slip, camber, inflation pressure (MF 6.x)
//! and the scaling coefficients (`L…`), in ISO-W axes ([`super`]). Turn slip is not evaluated
//! (φ_t = 0, all ζ = 1), nor relaxation or the low-speed model (VXLOW is read and reported only):
//! these are steady-state forces at a given load.
//!
//! # Sources and choices
//!
//! - MF 6.1: H. B. Pacejka, *Tire and Vehicle Dynamics*, 3rd ed., 2012, Sec. 4.3.2, eqs.
//!   (4.E1)–(4.E78), with the appendix's MF 6.1 overturning and rolling moments; where the book
//!   and TNO's implementation differ, vdyn follows TNO, as documented by MFeval (M. Furlan
//!   Tassara's MATLAB solver, checked against TNO's) and I. Besselink et al., "An improved Magic
//!   Formula/Swift tyre model that can handle inflation pressure changes", VSD 48 (2010), App.:
//!   - B_t: (1 + q_Bz4 γ + q_Bz5 |γ|) (the paper's A58; the book has q_Bz5|γ*| + q_Bz6 γ*², and
//!     no file has QBZ6);
//!   - D_t: (1 + q_Dz3 γ + q_Dz4 γ²) (A60; the book has q_Dz3 |γ*|);
//!   - the equivalent slip angles α_t,eq, α_r,eq = atan(√(tan²α + (K_xκ/K'_yα)² κ²))·sgn α (A54,
//!     A55; the book adds the squares of the angles themselves);
//!   - the moment arm s uses F_z0 (not F'_z0) and γ (A56);
//!   - M_y = −R_0 F_z0 λ_My (…)(F_z/F_z0)^q_sy7 (p/p_0)^q_sy8 (A48; the book's F_z in front is
//!     an error, it would raise the load exponent to 1 + q_sy7);
//!   - M_x in TNO's form (MF-Tyre equation manual, Besselink's eq. 49), with q_sx12…q_sx14;
//!   - the degressive friction factor A_μ = 1 (λ'_μ = λ*_μ), the value that matches TNO (the
//!     book suggests 10);
//!   - the trail term of M_z uses F'_y = G_yκ F_y0(γ = 0) (TNO; camber thrust has no trail).
//!
//!   vdyn does not take two undocumented details of MFeval: the factor λ_Fz0 on the trail t and the
//!   cos α* (of the tangent) in D_r; it keeps the book's cos α'. With λ_Fz0 = 1 (every shipped file)
//!   the first makes no difference.
//! - MF 6.2: the same force and moment equations as 6.1. The keys MF 6.2 adds (TNO's 6.2 release,
//!   as MFeval implements it: Q_CAM1…3, Q_FYS1…3, Q_FCY2 in `[VERTICAL]`, the `[CONTACT_PATCH]`
//!   keys) belong to the vertical and loaded-radius model, which gives F_z from the wheel's
//!   position; vdyn takes F_z as an input, so they do not change the forces here and are read,
//!   not used. A 6.2 key whose definition vdyn does not know is reported as an unknown key.
//! - MF 5.2 / PAC2002 (FITTYP 5, 6, 21): Pacejka, 2nd ed., 2006, Sec. 4.3.2 and the MF-Tyre 5.2
//!   / ADAMS PAC2002 manuals: α and γ used directly (no tan α, sin γ), camber scaled by λ_γx,
//!   λ_γy, λ_γz, K_y = p_Ky1 F'_z0 sin(2 atan(F_z/(p_Ky2 F'_z0)))(1 − p_Ky3|γ_y|) λ_Ky, the camber
//!   shifts p_Hy3 γ_y and (p_Vy3 + p_Vy4 dfz) γ_y, M_x = R_0 F_z (q_sx1 λ_VMx − q_sx2 γ + q_sx3
//!   F_y/F_z0) λ_Mx, M_y = −R_0 F_z (q_sy1 + q_sy2 F_x/F_z0 + q_sy3 |V_x/V_0| + q_sy4 (V_x/V_0)⁴)
//!   λ_My, and M_z = −t (F_y − S_Vyκ) + M_zr + s F_x.
//!
//! Divisions where a denominator can vanish (B = K/(C D) at zero load or friction, S_Vy/K_yα)
//! give 0 instead of the ε-regularised quotient of TNO: the factor in front is zero there too.
//!
//! # Operating range
//!
//! The `*_RANGE` limits clamp the inputs as TNO's solver does, and each evaluation reports what it
//! clamped ([`super::Clamped`]): κ, α, γ and the pressure to their limits; F_z above FZMAX to
//! FZMAX; 0 < F_z < FZMIN is evaluated at FZMIN and every force and moment scaled by F_z/FZMIN
//! (as I. Besselink's MF5ss does), so that they vanish with the load; F_z ≤ 0 gives zero.
//!
//! # TYRESIDE
//!
//! A file describes a tire mounted on the side it names (`LEFT` when absent or `UNKNOWN`). The
//! same tire on the other side is mirrored ([`super::TireModel::mirrored`]): F_y, M_x and M_z
//! change sign and are evaluated at −α, −γ.
#![warn(clippy::indexing_slicing)]

use super::tir::{TirFile, TirUnits, TirWarning, TireError};
use super::{Clamped, TireForces, TireInput, TireModel};
use crate::models::Arithmetic;
use std::f64::consts::FRAC_2_PI;

/// The Magic Formula version a file is evaluated with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum MfVersion {
    /// MF 5.2 / PAC2002 equations (FITTYP 5, 6 or 21; `PAC2002`, `MF_05`).
    Mf52,
    /// MF 6.1 (FITTYP 61).
    Mf61,
    /// MF 6.2 (FITTYP 62).
    Mf62,
}

crate::suggest::named_choices!(MfVersion, "mf_version", { Mf52 => "5.2", Mf61 => "6.1", Mf62 => "6.2" });

impl MfVersion {
    /// `5.2`, `6.1` or `6.2`.
    pub fn label(self) -> &'static str {
        match self {
            MfVersion::Mf52 => "5.2",
            MfVersion::Mf61 => "6.1",
            MfVersion::Mf62 => "6.2",
        }
    }
}

/// The side of the vehicle a tire (or a file's data) is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum TireSide {
    /// Left.
    Left,
    /// Right.
    Right,
}

crate::suggest::named_choices!(TireSide, "side", { Left => "left", Right => "right" });

macro_rules! coefficients {
    ($( $section:literal { $( $field:ident $key:literal = $default:expr ),* $(,)? } )*) => {
        /// The Magic Formula coefficients and scaling factors of a property file, dimensionless,
        /// named as the file's keys in lower case. Absent keys take TNO's defaults: 1 for the
        /// scaling factors (`l…`, except λ_μV = 0), 2 for p_Ky4, 0 otherwise.
        #[derive(Debug, Clone, PartialEq)]
        #[allow(missing_docs)]
        pub struct Coefficients { $( $( pub $field: f64, )* )* }

        impl Default for Coefficients {
            fn default() -> Self {
                Coefficients { $( $( $field: $default, )* )* }
            }
        }

        impl Coefficients {
            /// Every coefficient: (section, key, value), in file order.
            pub fn entries(&self) -> Vec<(&'static str, &'static str, f64)> {
                vec![ $( $( ($section, $key, self.$field), )* )* ]
            }

            /// Reads the coefficients; returns them and the keys that were absent.
            fn read(file: &TirFile) -> Result<(Coefficients, Vec<&'static str>), TireError> {
                let mut c = Coefficients::default();
                let mut missing = Vec::new();
                $( $(
                    match file.number($section, $key)? {
                        Some(v) => c.$field = v,
                        None => missing.push($key),
                    }
                )* )*
                Ok((c, missing))
            }
        }
    };
}

coefficients! {
    "SCALING_COEFFICIENTS" {
        lfzo "LFZO" = 1.0, lcx "LCX" = 1.0, lmux "LMUX" = 1.0, lex "LEX" = 1.0, lkx "LKX" = 1.0,
        lhx "LHX" = 1.0, lvx "LVX" = 1.0, lcy "LCY" = 1.0, lmuy "LMUY" = 1.0, ley "LEY" = 1.0,
        lky "LKY" = 1.0, lkyc "LKYC" = 1.0, lkzc "LKZC" = 1.0, lhy "LHY" = 1.0, lvy "LVY" = 1.0,
        ltr "LTR" = 1.0, lres "LRES" = 1.0, lxal "LXAL" = 1.0, lyka "LYKA" = 1.0, lvyka "LVYKA" = 1.0,
        ls "LS" = 1.0, lmx "LMX" = 1.0, lvmx "LVMX" = 1.0, lmy "LMY" = 1.0, lgax "LGAX" = 1.0,
        lgay "LGAY" = 1.0, lgaz "LGAZ" = 1.0, lmuv "LMUV" = 0.0,
    }
    "LONGITUDINAL_COEFFICIENTS" {
        pcx1 "PCX1" = 0.0, pdx1 "PDX1" = 0.0, pdx2 "PDX2" = 0.0, pdx3 "PDX3" = 0.0, pex1 "PEX1" = 0.0,
        pex2 "PEX2" = 0.0, pex3 "PEX3" = 0.0, pex4 "PEX4" = 0.0, pkx1 "PKX1" = 0.0, pkx2 "PKX2" = 0.0,
        pkx3 "PKX3" = 0.0, phx1 "PHX1" = 0.0, phx2 "PHX2" = 0.0, pvx1 "PVX1" = 0.0, pvx2 "PVX2" = 0.0,
        ppx1 "PPX1" = 0.0, ppx2 "PPX2" = 0.0, ppx3 "PPX3" = 0.0, ppx4 "PPX4" = 0.0, rbx1 "RBX1" = 0.0,
        rbx2 "RBX2" = 0.0, rbx3 "RBX3" = 0.0, rcx1 "RCX1" = 0.0, rex1 "REX1" = 0.0, rex2 "REX2" = 0.0,
        rhx1 "RHX1" = 0.0,
    }
    "OVERTURNING_COEFFICIENTS" {
        qsx1 "QSX1" = 0.0, qsx2 "QSX2" = 0.0, qsx3 "QSX3" = 0.0, qsx4 "QSX4" = 0.0, qsx5 "QSX5" = 0.0,
        qsx6 "QSX6" = 0.0, qsx7 "QSX7" = 0.0, qsx8 "QSX8" = 0.0, qsx9 "QSX9" = 0.0, qsx10 "QSX10" = 0.0,
        qsx11 "QSX11" = 0.0, qsx12 "QSX12" = 0.0, qsx13 "QSX13" = 0.0, qsx14 "QSX14" = 0.0,
        ppmx1 "PPMX1" = 0.0,
    }
    "LATERAL_COEFFICIENTS" {
        pcy1 "PCY1" = 0.0, pdy1 "PDY1" = 0.0, pdy2 "PDY2" = 0.0, pdy3 "PDY3" = 0.0, pey1 "PEY1" = 0.0,
        pey2 "PEY2" = 0.0, pey3 "PEY3" = 0.0, pey4 "PEY4" = 0.0, pey5 "PEY5" = 0.0, pky1 "PKY1" = 0.0,
        pky2 "PKY2" = 0.0, pky3 "PKY3" = 0.0, pky4 "PKY4" = 2.0, pky5 "PKY5" = 0.0, pky6 "PKY6" = 0.0,
        pky7 "PKY7" = 0.0, phy1 "PHY1" = 0.0, phy2 "PHY2" = 0.0, phy3 "PHY3" = 0.0, pvy1 "PVY1" = 0.0,
        pvy2 "PVY2" = 0.0, pvy3 "PVY3" = 0.0, pvy4 "PVY4" = 0.0, ppy1 "PPY1" = 0.0, ppy2 "PPY2" = 0.0,
        ppy3 "PPY3" = 0.0, ppy4 "PPY4" = 0.0, ppy5 "PPY5" = 0.0, rby1 "RBY1" = 0.0, rby2 "RBY2" = 0.0,
        rby3 "RBY3" = 0.0, rby4 "RBY4" = 0.0, rcy1 "RCY1" = 0.0, rey1 "REY1" = 0.0, rey2 "REY2" = 0.0,
        rhy1 "RHY1" = 0.0, rhy2 "RHY2" = 0.0, rvy1 "RVY1" = 0.0, rvy2 "RVY2" = 0.0, rvy3 "RVY3" = 0.0,
        rvy4 "RVY4" = 0.0, rvy5 "RVY5" = 0.0, rvy6 "RVY6" = 0.0,
    }
    "ROLLING_COEFFICIENTS" {
        qsy1 "QSY1" = 0.0, qsy2 "QSY2" = 0.0, qsy3 "QSY3" = 0.0, qsy4 "QSY4" = 0.0, qsy5 "QSY5" = 0.0,
        qsy6 "QSY6" = 0.0, qsy7 "QSY7" = 0.0, qsy8 "QSY8" = 0.0,
    }
    "ALIGNING_COEFFICIENTS" {
        qbz1 "QBZ1" = 0.0, qbz2 "QBZ2" = 0.0, qbz3 "QBZ3" = 0.0, qbz4 "QBZ4" = 0.0, qbz5 "QBZ5" = 0.0,
        qbz9 "QBZ9" = 0.0, qbz10 "QBZ10" = 0.0, qcz1 "QCZ1" = 0.0, qdz1 "QDZ1" = 0.0, qdz2 "QDZ2" = 0.0,
        qdz3 "QDZ3" = 0.0, qdz4 "QDZ4" = 0.0, qdz6 "QDZ6" = 0.0, qdz7 "QDZ7" = 0.0, qdz8 "QDZ8" = 0.0,
        qdz9 "QDZ9" = 0.0, qdz10 "QDZ10" = 0.0, qdz11 "QDZ11" = 0.0, qez1 "QEZ1" = 0.0, qez2 "QEZ2" = 0.0,
        qez3 "QEZ3" = 0.0, qez4 "QEZ4" = 0.0, qez5 "QEZ5" = 0.0, qhz1 "QHZ1" = 0.0, qhz2 "QHZ2" = 0.0,
        qhz3 "QHZ3" = 0.0, qhz4 "QHZ4" = 0.0, ssz1 "SSZ1" = 0.0, ssz2 "SSZ2" = 0.0, ssz3 "SSZ3" = 0.0,
        ssz4 "SSZ4" = 0.0, ppz1 "PPZ1" = 0.0, ppz2 "PPZ2" = 0.0,
    }
}

/// Coefficients without which the equations divide by zero or the tire has no force.
const REQUIRED: &[&str] = &["PCX1", "PDX1", "PKX1", "PCY1", "PDY1", "PKY1", "PKY2"];
/// Keys of MF 6.x only (an MF 5.2 file lacks them and is not told so).
const MF6_ONLY: &[&str] = &[
    "PPX1", "PPX2", "PPX3", "PPX4", "PPY1", "PPY2", "PPY3", "PPY4", "PPY5", "PPZ1", "PPZ2", "PPMX1", "PKY4",
    "PKY5", "PKY6", "PKY7", "PEY5", "RBX3", "RBY4", "QSX4", "QSX5", "QSX6", "QSX7", "QSX8", "QSX9", "QSX10",
    "QSX11", "QSX12", "QSX13", "QSX14", "QSY5", "QSY6", "QSY7", "QSY8", "QDZ10", "QDZ11", "LKYC", "LKZC",
];
/// Keys of MF 5.2 only.
const MF52_ONLY: &[&str] = &["PHY3", "LGAX", "LGAY", "LGAZ"];
/// Scaling factors that keep their default silently when absent.
const QUIET_DEFAULTS: &[&str] = &["LMUV"];

/// Lower and upper limits of an input, SI.
pub type Range = Option<(f64, f64)>;

/// The `*_RANGE` limits of a property file (SI; `None` where the file gives none).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct MfRanges {
    /// FZMIN, FZMAX [N].
    pub load: Range,
    /// KPUMIN, KPUMAX [-].
    pub slip_ratio: Range,
    /// ALPMIN, ALPMAX [rad].
    pub slip_angle: Range,
    /// CAMMIN, CAMMAX [rad].
    pub camber: Range,
    /// PRESMIN, PRESMAX [Pa].
    pub pressure: Range,
}

/// A Magic Formula tire from a property file.
#[derive(Debug, Clone, PartialEq)]
pub struct MagicFormula {
    /// The equations evaluated.
    pub version: MfVersion,
    /// The file the tire was read from.
    pub origin: String,
    /// The side the file's data is for (TYRESIDE; `LEFT` when absent or `UNKNOWN`).
    pub data_side: TireSide,
    /// True when the tire is used on the other side than `data_side` (mirrored).
    pub mirrored: bool,
    /// Combined slip (USE_MODE 4, the default) or uncombined forces (USE_MODE 3).
    pub combined: bool,
    /// Nominal load F_z0 [N] (FNOMIN).
    pub fnomin: f64,
    /// Unloaded radius R_0 [m] (UNLOADED_RADIUS).
    pub unloaded_radius: f64,
    /// Section width [m] (WIDTH), if given.
    pub width: Option<f64>,
    /// Reference speed V_0 [m/s] (LONGVL; 16.7 when absent).
    pub longvl: f64,
    /// Nominal pressure p_0 [Pa] (NOMPRES), if given; without it pressure has no effect.
    pub nompres: Option<f64>,
    /// Inflation pressure [Pa] (INFLPRES), the default operating pressure.
    pub inflpres: Option<f64>,
    /// Vertical stiffness at F_z0 [N/m] (VERTICAL_STIFFNESS), if given.
    pub vertical_stiffness: Option<f64>,
    /// BREFF, DREFF, FREFF [-]: the effective rolling radius coefficients.
    pub rolling_radius_coefficients: (f64, f64, f64),
    /// Q_RE0 [-] (1 when absent) and Q_V1 [-] (0 when absent).
    pub free_radius_coefficients: (f64, f64),
    /// The `*_RANGE` limits.
    pub ranges: MfRanges,
    /// The coefficients.
    pub c: Coefficients,
    /// What was noticed while reading (the file's warnings and the interpretation's).
    pub warnings: Vec<TirWarning>,
}

/// The pure lateral characteristic at one load, camber and pressure: the factors of
/// F_y0 = D sin(C atan(B α_y − E (B α_y − atan(B α_y)))) + S_V with α_y = α* + S_H.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LateralCurve {
    /// Stiffness factor B_y [1/rad].
    pub b: f64,
    /// Shape factor C_y [-].
    pub c: f64,
    /// Peak factor D_y = μ_y F_z [N].
    pub d: f64,
    /// Curvature factor E_y for α_y ≥ 0 [-] (it may depend on the sign of α_y).
    pub e_positive: f64,
    /// Curvature factor E_y for α_y < 0 [-].
    pub e_negative: f64,
    /// Horizontal shift S_Hy [rad, of α*].
    pub shift_h: f64,
    /// Vertical shift S_Vy [N].
    pub shift_v: f64,
    /// Cornering stiffness K_yα = B C D [N/rad of α*] (negative in ISO-W for a physical tire).
    pub stiffness: f64,
    /// Friction coefficient μ_y [-].
    pub mu: f64,
}

/// The pure longitudinal characteristic (as [`LateralCurve`], in κ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LongitudinalCurve {
    /// B_x [-].
    pub b: f64,
    /// C_x [-].
    pub c: f64,
    /// D_x = μ_x F_z [N].
    pub d: f64,
    /// E_x for κ_x ≥ 0.
    pub e_positive: f64,
    /// E_x for κ_x < 0.
    pub e_negative: f64,
    /// S_Hx [-].
    pub shift_h: f64,
    /// S_Vx [N].
    pub shift_v: f64,
    /// Slip stiffness K_xκ = B C D [N].
    pub stiffness: f64,
    /// μ_x [-].
    pub mu: f64,
}

/// sgn with sgn(0) = +1 (TNO's convention for the curvature factors).
#[inline]
fn sgn_pos(x: f64) -> f64 {
    if x >= 0.0 { 1.0 } else { -1.0 }
}

/// sgn with sgn(0) = 0.
#[inline]
fn sgn0(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// a/b, or 0 when b = 0 (where the factor multiplying the quotient vanishes too).
#[inline]
fn quotient(a: f64, b: f64) -> f64 {
    if b == 0.0 { 0.0 } else { a / b }
}

/// The Magic Formula itself: D sin(C atan(B x − E (B x − atan(B x)))).
#[inline]
fn magic(b: f64, c: f64, d: f64, e: f64, x: f64) -> f64 {
    let bx = b * x;
    d * (c * (bx - e * (bx - bx.atan())).atan()).sin()
}

/// The combined-slip weighting cos(C atan(B x − E (B x − atan(B x)))).
#[inline]
fn weight(b: f64, c: f64, e: f64, x: f64) -> f64 {
    let bx = b * x;
    (c * (bx - e * (bx - bx.atan())).atan()).cos()
}

/// The operating point after clamping and mirroring, with the derived quantities every
/// equation uses.
#[derive(Debug, Clone, Copy)]
struct Point {
    fz: f64,
    kappa: f64,
    /// α as given (after mirroring).
    alpha: f64,
    /// γ as given (after mirroring).
    gamma: f64,
    /// α*: tan α for MF 6.x, α for MF 5.2.
    alpha_star: f64,
    /// γ*: sin γ for MF 6.x, γ for MF 5.2.
    gamma_star: f64,
    /// V_cx [m/s].
    vx: f64,
    /// F'_z0 = λ_Fz0 F_z0.
    fz0p: f64,
    /// dfz = (F_z − F'_z0)/F'_z0.
    dfz: f64,
    /// dp = (p − p_0)/p_0 (0 without NOMPRES).
    dpi: f64,
    /// p/p_0 (1 without NOMPRES).
    p_ratio: f64,
    /// λ*_μx, λ*_μy: friction scaling with the slip-speed decay λ_μV.
    lmux_star: f64,
    lmuy_star: f64,
}

/// The lateral quantities the aligning moment needs.
#[derive(Debug, Clone, Copy)]
struct LateralState {
    fy0: f64,
    mu: f64,
    by: f64,
    cy: f64,
    kya: f64,
    shy: f64,
    svy: f64,
}

impl MagicFormula {
    /// Builds the tire from a parsed property file: version from FITTYP (or
    /// PROPERTY_FILE_FORMAT), `[UNITS]` applied, ranges and coefficients read and checked.
    /// Warnings (the file's and the interpretation's) are kept in [`MagicFormula::warnings`].
    pub fn from_tir(file: &TirFile) -> Result<MagicFormula, TireError> {
        let units = file.units()?;
        let mut warnings = file.warnings.clone();
        let err = |section: &str, key: &str, message: String| TireError::File {
            origin: file.origin.clone(),
            line: file.line_of(section, key),
            key: Some(key.to_string()),
            message,
        };
        let version = read_version(file, &mut warnings)?;
        let si = |section: &str, key: &str| file.si(&units, section, key);
        let fnomin = si("VERTICAL", "FNOMIN")?.ok_or_else(|| {
            err("VERTICAL", "FNOMIN", "the nominal load FNOMIN in [VERTICAL] is required".into())
        })?;
        if fnomin.is_nan() || fnomin <= 0.0 {
            return Err(err("VERTICAL", "FNOMIN", format!("FNOMIN = {fnomin} N must be positive")));
        }
        let r0 = si("DIMENSION", "UNLOADED_RADIUS")?.ok_or_else(|| {
            err(
                "DIMENSION",
                "UNLOADED_RADIUS",
                "the unloaded radius UNLOADED_RADIUS in [DIMENSION] is required".into(),
            )
        })?;
        if r0.is_nan() || r0 <= 0.0 {
            return Err(err(
                "DIMENSION",
                "UNLOADED_RADIUS",
                format!("UNLOADED_RADIUS = {r0} m must be positive"),
            ));
        }
        let positive_or_none = |section: &str, key: &str, what: &str| -> Result<Option<f64>, TireError> {
            match si(section, key)? {
                Some(v) if v > 0.0 => Ok(Some(v)),
                Some(v) => Err(err(section, key, format!("{what} = {v} must be positive"))),
                None => Ok(None),
            }
        };
        let longvl = positive_or_none("MODEL", "LONGVL", "LONGVL [m/s]")?.unwrap_or(16.7);
        let nompres = positive_or_none("OPERATING_CONDITIONS", "NOMPRES", "NOMPRES [Pa]")?;
        let inflpres = positive_or_none("OPERATING_CONDITIONS", "INFLPRES", "INFLPRES [Pa]")?;
        let vertical_stiffness =
            positive_or_none("VERTICAL", "VERTICAL_STIFFNESS", "VERTICAL_STIFFNESS [N/m]")?;
        let width = positive_or_none("DIMENSION", "WIDTH", "WIDTH [m]")?;
        let num = |section: &str, key: &str, default: f64| -> Result<f64, TireError> {
            Ok(file.number(section, key)?.unwrap_or(default))
        };
        let rolling =
            (num("VERTICAL", "BREFF", 0.0)?, num("VERTICAL", "DREFF", 0.0)?, num("VERTICAL", "FREFF", 0.0)?);
        let free = (num("VERTICAL", "Q_RE0", 1.0)?, num("VERTICAL", "Q_V1", 0.0)?);
        let range = |section: &str, lo: &str, hi: &str| -> Result<Range, TireError> {
            match (si(section, lo)?, si(section, hi)?) {
                (Some(a), Some(b)) if a < b => Ok(Some((a, b))),
                (Some(a), Some(b)) => Err(err(section, hi, format!("{hi} = {b} is not above {lo} = {a}"))),
                (None, None) => Ok(None),
                (Some(_), None) => Err(err(section, lo, format!("{lo} is given without {hi}"))),
                (None, Some(_)) => Err(err(section, hi, format!("{hi} is given without {lo}"))),
            }
        };
        let ranges = MfRanges {
            load: range("VERTICAL_FORCE_RANGE", "FZMIN", "FZMAX")?,
            slip_ratio: range("LONG_SLIP_RANGE", "KPUMIN", "KPUMAX")?,
            slip_angle: range("SLIP_ANGLE_RANGE", "ALPMIN", "ALPMAX")?,
            camber: range("INCLINATION_ANGLE_RANGE", "CAMMIN", "CAMMAX")?,
            pressure: range("INFLATION_PRESSURE_RANGE", "PRESMIN", "PRESMAX")?,
        };
        if let Some((lo, _)) = ranges.load
            && lo < 0.0
        {
            return Err(err("VERTICAL_FORCE_RANGE", "FZMIN", format!("FZMIN = {lo} N must not be negative")));
        }
        let (c, missing) = Coefficients::read(file)?;
        if let Some(key) = missing.iter().find(|k| REQUIRED.contains(k)) {
            let section =
                if key.contains('X') { "LONGITUDINAL_COEFFICIENTS" } else { "LATERAL_COEFFICIENTS" };
            return Err(TireError::File {
                origin: file.origin.clone(),
                line: None,
                key: Some((*key).to_string()),
                message: format!("the coefficient {key} in [{section}] is required"),
            });
        }
        let not_for_version = |k: &&str| match version {
            MfVersion::Mf52 => MF6_ONLY.contains(k),
            _ => MF52_ONLY.contains(k),
        };
        let defaulted: Vec<&str> =
            missing.iter().copied().filter(|k| !not_for_version(k) && !QUIET_DEFAULTS.contains(k)).collect();
        if !defaulted.is_empty() {
            warnings.push(TirWarning {
                line: None,
                key: None,
                message: format!(
                    "not in the file, taken as TNO's defaults (1 for scaling factors, 2 for PKY4, 0 otherwise): {}",
                    defaulted.join(", ")
                ),
            });
        }
        if c.pky2 == 0.0 || c.pcx1 == 0.0 || c.pcy1 == 0.0 {
            let key = if c.pcx1 == 0.0 {
                "PCX1"
            } else if c.pcy1 == 0.0 {
                "PCY1"
            } else {
                "PKY2"
            };
            let section = if key == "PCX1" { "LONGITUDINAL_COEFFICIENTS" } else { "LATERAL_COEFFICIENTS" };
            return Err(err(
                section,
                key,
                format!("{key} = 0 makes the Magic Formula undefined (it divides by it)"),
            ));
        }
        let data_side = match file.text("MODEL", "TYRESIDE").map(|s| s.trim().to_ascii_uppercase()) {
            None => TireSide::Left,
            Some(s) if s == "LEFT" || s == "UNKNOWN" || s == "SYMMETRIC" || s.is_empty() => TireSide::Left,
            Some(s) if s == "RIGHT" => TireSide::Right,
            Some(s) => {
                warnings.push(TirWarning {
                    line: file.line_of("MODEL", "TYRESIDE"),
                    key: Some("TYRESIDE".into()),
                    message: format!(
                        "`{s}` is not LEFT, RIGHT or UNKNOWN; the data are taken as a left tire's"
                    ),
                });
                TireSide::Left
            }
        };
        let mut combined = true;
        let mut mirrored = false;
        if let Some(mode) = file.number("MODEL", "USE_MODE")? {
            let line = file.line_of("MODEL", "USE_MODE");
            if mode < 0.0 {
                mirrored = true;
                warnings.push(TirWarning {
                    line,
                    key: Some("USE_MODE".into()),
                    message: "a negative USE_MODE asks for mirrored characteristics: the tire is mirrored"
                        .into(),
                });
            }
            let digit = (mode.abs() as i64) % 10;
            match digit {
                3 => combined = false,
                4 => {}
                _ => warnings.push(TirWarning {
                    line,
                    key: Some("USE_MODE".into()),
                    message: format!(
                        "USE_MODE = {mode} selects a subset of the forces; vdyn evaluates all of them with combined slip"
                    ),
                }),
            }
        }
        if file.text("MODEL", "FE_METHOD").is_some_and(|s| s.trim().eq_ignore_ascii_case("YES")) {
            warnings.push(TirWarning {
                line: file.line_of("MODEL", "FE_METHOD"),
                key: Some("FE_METHOD".into()),
                message: "the file asks for the friction-ellipse method for combined slip; vdyn uses the Magic Formula weighting functions G_xα, G_yκ".into(),
            });
        }
        if file.section("TURNSLIP_COEFFICIENTS").is_some() {
            warnings.push(TirWarning {
                line: file.section("TURNSLIP_COEFFICIENTS").map(|s| s.line),
                key: None,
                message:
                    "[TURNSLIP_COEFFICIENTS] is read, not used: vdyn evaluates steady state without turn slip"
                        .into(),
            });
        }
        let tire = MagicFormula {
            version,
            origin: file.origin.clone(),
            data_side,
            mirrored,
            combined,
            fnomin,
            unloaded_radius: r0,
            width,
            longvl,
            nompres,
            inflpres,
            vertical_stiffness,
            rolling_radius_coefficients: rolling,
            free_radius_coefficients: free,
            ranges,
            c,
            warnings,
        };
        Ok(tire)
    }

    /// Reads and builds a tire from the text of a property file.
    pub fn from_tir_text(text: &str, origin: &str) -> Result<MagicFormula, TireError> {
        MagicFormula::from_tir(&TirFile::parse(text, origin)?)
    }

    /// The tire for a wheel on `side`: mirrored if the file's data are for the other side.
    pub fn for_side(&self, side: TireSide) -> MagicFormula {
        let mut t = self.clone();
        t.mirrored = side != self.data_side;
        t
    }

    /// The same tire with all warnings dropped (for copies held by vehicle models).
    pub fn without_warnings(mut self) -> MagicFormula {
        self.warnings.clear();
        self
    }

    /// The file's units (for tests that restate a tire in other units).
    pub fn si_units() -> TirUnits {
        TirUnits::SI
    }

    /// The effective rolling radius R_e [m] at load `fz` [N] and forward speed `vx` [m/s]:
    /// R_Ω − (F_z0/C_z)(D_reff atan(B_reff F_z/F_z0) + F_reff F_z/F_z0), R_Ω = R_0 (Q_RE0 + Q_V1
    /// (V_x/V_0)²) (Pacejka 3rd ed. eq. 4.E? of the MF-Swift effective radius, with the wheel's
    /// peripheral speed ≈ V_x). `None` without VERTICAL_STIFFNESS.
    pub fn effective_rolling_radius(&self, fz: f64, vx: f64) -> Option<f64> {
        let cz = self.vertical_stiffness?;
        let (b, d, f) = self.rolling_radius_coefficients;
        let (q_re0, q_v1) = self.free_radius_coefficients;
        let r_omega = self.unloaded_radius * (q_re0 + q_v1 * (vx / self.longvl).powi(2));
        let rho = fz / self.fnomin;
        Some(r_omega - self.fnomin / cz * (d * (b * rho).atan() + f * rho))
    }

    /// Clamps the inputs to the ranges, mirrors, and forms the derived quantities. Returns the
    /// point, the load scale factor (F_z/FZMIN below FZMIN, else 1) and the clamp flags; `None`
    /// for F_z ≤ 0 (or NaN).
    fn point(&self, input: &TireInput) -> Option<(Point, f64, Clamped)> {
        if input.fz.is_nan() || input.fz <= 0.0 {
            return None;
        }
        let mut flags = 0u8;
        let mut clamp = |v: f64, r: Range, flag: u8| match r {
            Some((lo, _)) if v < lo => {
                flags |= flag;
                lo
            }
            Some((_, hi)) if v > hi => {
                flags |= flag;
                hi
            }
            _ => v,
        };
        let kappa = clamp(input.slip_ratio, self.ranges.slip_ratio, Clamped::SLIP_RATIO);
        let mut alpha = clamp(input.slip_angle, self.ranges.slip_angle, Clamped::SLIP_ANGLE);
        let mut gamma = clamp(input.camber, self.ranges.camber, Clamped::CAMBER);
        let pressure = input.pressure.or(self.inflpres).or(self.nompres);
        let pressure = pressure.map(|p| clamp(p, self.ranges.pressure, Clamped::PRESSURE));
        let (mut fz, mut scale) = (input.fz, 1.0);
        if let Some((lo, hi)) = self.ranges.load {
            if fz > hi {
                fz = hi;
                flags |= Clamped::LOAD_HIGH;
            } else if fz < lo {
                scale = fz / lo;
                fz = lo;
                flags |= Clamped::LOAD_LOW;
            }
        }
        if self.mirrored {
            alpha = -alpha;
            gamma = -gamma;
        }
        let c = &self.c;
        let six = self.version != MfVersion::Mf52;
        let (alpha_star, gamma_star) = if six { (alpha.tan(), gamma.sin()) } else { (alpha, gamma) };
        let vx = input.speed.unwrap_or(self.longvl);
        let fz0p = c.lfzo * self.fnomin;
        let (dpi, p_ratio) = match (pressure, self.nompres) {
            (Some(p), Some(p0)) if six => ((p - p0) / p0, p / p0),
            _ => (0.0, 1.0),
        };
        // Slip speed |V_s| = |V_cx| √(κ² + tan²α) for the friction decay λ*_μ = λ_μ/(1 + λ_μV V_s/V_0).
        let decay = if c.lmuv == 0.0 {
            1.0
        } else {
            1.0 + c.lmuv * vx.abs() * (kappa * kappa + alpha.tan().powi(2)).sqrt() / self.longvl
        };
        let point = Point {
            fz,
            kappa,
            alpha,
            gamma,
            alpha_star,
            gamma_star,
            vx,
            fz0p,
            dfz: (fz - fz0p) / fz0p,
            dpi,
            p_ratio,
            lmux_star: c.lmux / decay,
            lmuy_star: c.lmuy / decay,
        };
        Some((point, scale, Clamped(flags)))
    }

    /// The pure longitudinal characteristic at the point's load, camber and pressure.
    fn longitudinal_curve(&self, p: &Point) -> LongitudinalCurve {
        let c = &self.c;
        let (fz, dfz, dpi) = (p.fz, p.dfz, p.dpi);
        let (mu, kxk) = match self.version {
            MfVersion::Mf52 => {
                let gx = p.gamma * c.lgax;
                (
                    (c.pdx1 + c.pdx2 * dfz) * (1.0 - c.pdx3 * gx * gx) * p.lmux_star,
                    fz * (c.pkx1 + c.pkx2 * dfz) * (c.pkx3 * dfz).exp() * c.lkx,
                )
            }
            _ => (
                // (4.E13), (4.E15)
                (c.pdx1 + c.pdx2 * dfz)
                    * (1.0 + c.ppx3 * dpi + c.ppx4 * dpi * dpi)
                    * (1.0 - c.pdx3 * p.gamma * p.gamma)
                    * p.lmux_star,
                fz * (c.pkx1 + c.pkx2 * dfz)
                    * (c.pkx3 * dfz).exp()
                    * (1.0 + c.ppx1 * dpi + c.ppx2 * dpi * dpi)
                    * c.lkx,
            ),
        };
        let cx = c.pcx1 * c.lcx;
        let d = mu * fz;
        let e_base = (c.pex1 + c.pex2 * dfz + c.pex3 * dfz * dfz) * c.lex;
        LongitudinalCurve {
            b: quotient(kxk, cx * d),
            c: cx,
            d,
            e_positive: (e_base * (1.0 - c.pex4)).min(1.0),
            e_negative: (e_base * (1.0 + c.pex4)).min(1.0),
            shift_h: (c.phx1 + c.phx2 * dfz) * c.lhx,
            // λ'_μx = λ*_μx (A_μ = 1).
            shift_v: fz * (c.pvx1 + c.pvx2 * dfz) * c.lvx * p.lmux_star,
            stiffness: kxk,
            mu,
        }
    }

    /// The pure lateral characteristic at the point's load, camber (γ* given) and pressure.
    fn lateral_curve_at(&self, p: &Point, gamma_star: f64) -> LateralCurve {
        let c = &self.c;
        let (fz, dfz, dpi, fz0p) = (p.fz, p.dfz, p.dpi, p.fz0p);
        let g = gamma_star;
        let cy = c.pcy1 * c.lcy;
        let (mu, kya, shy, svy, e_base, e_cam) = match self.version {
            MfVersion::Mf52 => {
                let gy = g * c.lgay;
                let kya = c.pky1
                    * fz0p
                    * (2.0 * (fz / (c.pky2 * fz0p)).atan()).sin()
                    * (1.0 - c.pky3 * gy.abs())
                    * c.lky;
                (
                    (c.pdy1 + c.pdy2 * dfz) * (1.0 - c.pdy3 * gy * gy) * p.lmuy_star,
                    kya,
                    (c.phy1 + c.phy2 * dfz) * c.lhy + c.phy3 * gy,
                    fz * ((c.pvy1 + c.pvy2 * dfz) * c.lvy + (c.pvy3 + c.pvy4 * dfz) * gy) * p.lmuy_star,
                    (c.pey1 + c.pey2 * dfz) * c.ley,
                    (c.pey3 + c.pey4 * gy, 0.0),
                )
            }
            _ => {
                // (4.E25)
                let kya = c.pky1
                    * fz0p
                    * (1.0 + c.ppy1 * dpi)
                    * (1.0 - c.pky3 * g.abs())
                    * (c.pky4 * ((fz / fz0p) / ((c.pky2 + c.pky5 * g * g) * (1.0 + c.ppy2 * dpi))).atan())
                        .sin()
                    * c.lky;
                // (4.E28), (4.E30), (4.E27), (4.E29)
                let svyg = fz * (c.pvy3 + c.pvy4 * dfz) * g * c.lkyc * p.lmuy_star;
                let kyg0 = fz * (c.pky6 + c.pky7 * dfz) * (1.0 + c.ppy5 * dpi) * c.lkyc;
                let shy = (c.phy1 + c.phy2 * dfz) * c.lhy + quotient(kyg0 * g - svyg, kya);
                let svy = fz * (c.pvy1 + c.pvy2 * dfz) * c.lvy * p.lmuy_star + svyg;
                (
                    (c.pdy1 + c.pdy2 * dfz)
                        * (1.0 + c.ppy3 * dpi + c.ppy4 * dpi * dpi)
                        * (1.0 - c.pdy3 * g * g)
                        * p.lmuy_star,
                    kya,
                    shy,
                    svy,
                    (c.pey1 + c.pey2 * dfz) * c.ley,
                    (c.pey3 + c.pey4 * g, c.pey5 * g * g),
                )
            }
        };
        let d = mu * fz;
        let (e_sign, e_even) = e_cam;
        LateralCurve {
            b: quotient(kya, cy * d),
            c: cy,
            d,
            e_positive: (e_base * (1.0 + e_even - e_sign)).min(1.0),
            e_negative: (e_base * (1.0 + e_even + e_sign)).min(1.0),
            shift_h: shy,
            shift_v: svy,
            stiffness: kya,
            mu,
        }
    }

    /// The pure lateral characteristic F_y0(α*) at load `fz` [N] and camber `gamma` [rad], at the
    /// nominal pressure, with the file's scaling factors (no clamping, no mirroring): for tests
    /// and plots of the curve's factors.
    pub fn lateral_curve(&self, fz: f64, gamma: f64) -> LateralCurve {
        let input = TireInput::new(fz, 0.0, 0.0).with_camber(gamma);
        let mut me = self.clone();
        me.ranges = MfRanges::default();
        me.mirrored = false;
        match me.point(&input) {
            Some((p, _, _)) => me.lateral_curve_at(&p, p.gamma_star),
            None => LateralCurve {
                b: 0.0,
                c: 0.0,
                d: 0.0,
                e_positive: 0.0,
                e_negative: 0.0,
                shift_h: 0.0,
                shift_v: 0.0,
                stiffness: 0.0,
                mu: 0.0,
            },
        }
    }

    /// The pure longitudinal characteristic F_x0(κ) at load `fz` [N] and camber `gamma` [rad]
    /// (as [`MagicFormula::lateral_curve`]).
    pub fn longitudinal_curve_at(&self, fz: f64, gamma: f64) -> Option<LongitudinalCurve> {
        let input = TireInput::new(fz, 0.0, 0.0).with_camber(gamma);
        let mut me = self.clone();
        me.ranges = MfRanges::default();
        me.mirrored = false;
        me.point(&input).map(|(p, _, _)| me.longitudinal_curve(&p))
    }

    /// F_x0 and the slip stiffness K_xκ.
    fn fx0(&self, p: &Point) -> (f64, f64) {
        let k = self.longitudinal_curve(p);
        let kx = p.kappa + k.shift_h;
        let e = if kx >= 0.0 { k.e_positive } else { k.e_negative };
        (magic(k.b, k.c, k.d, e, kx) + k.shift_v, k.stiffness)
    }

    /// F_y0 and the quantities the aligning moment needs, at camber γ*.
    fn fy0(&self, p: &Point, gamma_star: f64) -> LateralState {
        let l = self.lateral_curve_at(p, gamma_star);
        let ay = p.alpha_star + l.shift_h;
        let e = if ay >= 0.0 { l.e_positive } else { l.e_negative };
        LateralState {
            fy0: magic(l.b, l.c, l.d, e, ay) + l.shift_v,
            mu: l.mu,
            by: l.b,
            cy: l.c,
            kya: l.stiffness,
            shy: l.shift_h,
            svy: l.shift_v,
        }
    }

    /// G_xα (4.E50)–(4.E57).
    fn weight_x(&self, p: &Point) -> f64 {
        let c = &self.c;
        let rbx3 = if self.version == MfVersion::Mf52 { 0.0 } else { c.rbx3 };
        let b = (c.rbx1 + rbx3 * p.gamma_star * p.gamma_star) * (c.rbx2 * p.kappa).atan().cos() * c.lxal;
        let e = (c.rex1 + c.rex2 * p.dfz).min(1.0);
        let shxa = c.rhx1;
        quotient(weight(b, c.rcx1, e, p.alpha_star + shxa), weight(b, c.rcx1, e, shxa))
    }

    /// G_yκ and S_Vyκ (4.E58)–(4.E67).
    fn weight_y(&self, p: &Point, mu_y: f64) -> (f64, f64) {
        let c = &self.c;
        let (rby4, gamma) = match self.version {
            MfVersion::Mf52 => (0.0, p.gamma * c.lgay),
            _ => (c.rby4, p.gamma_star),
        };
        let dvyk =
            mu_y * p.fz * (c.rvy1 + c.rvy2 * p.dfz + c.rvy3 * gamma) * (c.rvy4 * p.alpha_star).atan().cos();
        let svyk = dvyk * (c.rvy5 * (c.rvy6 * p.kappa).atan()).sin() * c.lvyka;
        let shyk = c.rhy1 + c.rhy2 * p.dfz;
        let b = (c.rby1 + rby4 * p.gamma_star * p.gamma_star)
            * (c.rby2 * (p.alpha_star - c.rby3)).atan().cos()
            * c.lyka;
        let e = (c.rey1 + c.rey2 * p.dfz).min(1.0);
        let g = quotient(weight(b, c.rcy1, e, p.kappa + shyk), weight(b, c.rcy1, e, shyk));
        (g, svyk)
    }

    /// (F_x, F_y) at a clamped point, with or without combined slip.
    fn forces_at(&self, p: &Point) -> (f64, f64, LateralState, f64, f64) {
        let (fx0, _) = self.fx0(p);
        let lat = self.fy0(p, p.gamma_star);
        if !self.combined {
            return (fx0, lat.fy0, lat, 1.0, 0.0);
        }
        let fx = self.weight_x(p) * fx0;
        let (gyk, svyk) = self.weight_y(p, lat.mu);
        (fx, gyk * lat.fy0 + svyk, lat, gyk, svyk)
    }

    /// The aligning moment M_z [N·m].
    fn mz(&self, p: &Point, fx: f64, fy: f64, lat: &LateralState, gyk: f64, svyk: f64) -> f64 {
        let c = &self.c;
        let (fz, dfz, dpi) = (p.fz, p.dfz, p.dpi);
        let six = self.version != MfVersion::Mf52;
        let (_, kxk) = self.fx0(p);
        let gz = if six { p.gamma_star } else { p.gamma * c.lgaz };
        let gamma_t = if six { p.gamma } else { gz };
        let sht = c.qhz1 + c.qhz2 * dfz + (c.qhz3 + c.qhz4 * dfz) * gz;
        let alpha_t = p.alpha_star + sht;
        let alpha_r = p.alpha_star + lat.shy + quotient(lat.svy, lat.kya);
        let bt = (c.qbz1 + c.qbz2 * dfz + c.qbz3 * dfz * dfz)
            * (1.0 + c.qbz4 * gamma_t + c.qbz5 * gamma_t.abs())
            * c.lky
            / p.lmuy_star;
        let ct = c.qcz1;
        let sgn_vx = sgn0(p.vx);
        let dt = fz
            * (self.unloaded_radius / p.fz0p)
            * (c.qdz1 + c.qdz2 * dfz)
            * (1.0 + c.qdz3 * gamma_t + c.qdz4 * gamma_t * gamma_t)
            * if six { 1.0 - c.ppz1 * dpi } else { 1.0 }
            * c.ltr
            * if six { sgn_vx } else { 1.0 };
        let et = ((c.qez1 + c.qez2 * dfz + c.qez3 * dfz * dfz)
            * (1.0 + (c.qez4 + c.qez5 * gz) * FRAC_2_PI * (bt * ct * alpha_t).atan()))
        .min(1.0);
        let cos_alpha = p.alpha.cos();
        let br = c.qbz9 * c.lky / p.lmuy_star + c.qbz10 * lat.by * lat.cy;
        let dr = if six {
            fz * self.unloaded_radius
                * ((c.qdz6 + c.qdz7 * dfz) * c.lres
                    + ((c.qdz8 + c.qdz9 * dfz) * (1.0 + c.ppz2 * dpi) + (c.qdz10 + c.qdz11 * dfz) * gz.abs())
                        * gz
                        * c.lkzc)
                * p.lmuy_star
                * sgn_vx
                * cos_alpha
        } else {
            fz * ((c.qdz6 + c.qdz7 * dfz) * c.lres + (c.qdz8 + c.qdz9 * dfz) * gz)
                * self.unloaded_radius
                * p.lmuy_star
        };
        // Equivalent slip angles (A54, A55): the longitudinal slip seen as a slip angle.
        let (at_eq, ar_eq) = if self.combined {
            let r = quotient(kxk, lat.kya) * p.kappa;
            let eq = |a: f64| (a.tan().powi(2) + r * r).sqrt().atan() * sgn_pos(a);
            (eq(alpha_t), eq(alpha_r))
        } else {
            (alpha_t, alpha_r)
        };
        // Pneumatic trail t = D_t cos(C_t atan(B_t α_t,eq − E_t(…))) cos α' (4.E73).
        let bx = bt * at_eq;
        let t = dt * (ct * (bx - et * (bx - bx.atan())).atan()).cos() * cos_alpha;
        let mzr = dr * (br * ar_eq).atan().cos();
        let fy_trail = if six {
            // F'_y = G_yκ F_y0(γ = 0): no trail for camber thrust.
            let lat0 = self.fy0(p, 0.0);
            gyk * lat0.fy0
        } else {
            fy - svyk
        };
        if !self.combined {
            return -t * fy_trail + mzr;
        }
        let gamma_s = if six { p.gamma } else { p.gamma * c.lgaz };
        let s = self.unloaded_radius
            * (c.ssz1 + c.ssz2 * (fy / self.fnomin) + (c.ssz3 + c.ssz4 * dfz) * gamma_s)
            * c.ls;
        -t * fy_trail + mzr + s * fx
    }

    /// The overturning moment M_x [N·m].
    fn mx(&self, p: &Point, fy: f64) -> f64 {
        let c = &self.c;
        let (fz, r0, fz0, g) = (p.fz, self.unloaded_radius, self.fnomin, p.gamma);
        match self.version {
            MfVersion::Mf52 => r0 * fz * (c.qsx1 * c.lvmx - c.qsx2 * g + c.qsx3 * fy / fz0) * c.lmx,
            _ => {
                r0 * fz
                    * c.lmx
                    * (c.qsx1 * c.lvmx - c.qsx2 * g * (1.0 + c.ppmx1 * p.dpi)
                        + c.qsx3 * fy / fz0
                        + c.qsx4
                            * (c.qsx5 * (c.qsx6 * fz / fz0).powi(2).atan()).cos()
                            * (c.qsx7 * g + c.qsx8 * (c.qsx9 * fy / fz0).atan()).sin()
                        + c.qsx10 * (c.qsx11 * fz / fz0).atan() * g)
                    + r0 * c.lmx * (fy * (c.qsx13 + c.qsx14 * g.abs()) - fz * c.qsx12 * g * g.abs())
            }
        }
    }

    /// The rolling-resistance moment M_y [N·m].
    fn my(&self, p: &Point, fx: f64) -> f64 {
        let c = &self.c;
        let (fz, r0, fz0) = (p.fz, self.unloaded_radius, self.fnomin);
        let v = p.vx / self.longvl;
        let speed_terms = c.qsy1 + c.qsy2 * fx / fz0 + c.qsy3 * v.abs() + c.qsy4 * v.powi(4);
        let sgn_vx = sgn0(p.vx);
        match self.version {
            MfVersion::Mf52 => -r0 * fz * speed_terms * c.lmy * sgn_vx,
            _ => {
                -r0 * fz0
                    * c.lmy
                    * (speed_terms + (c.qsy5 + c.qsy6 * fz / fz0) * p.gamma * p.gamma)
                    * ((fz / fz0).powf(c.qsy7) * p.p_ratio.powf(c.qsy8))
                    * sgn_vx
            }
        }
    }
}

/// The Magic Formula version of a file: FITTYP wins over PROPERTY_FILE_FORMAT, with one warning
/// where they disagree.
fn read_version(file: &TirFile, warnings: &mut Vec<TirWarning>) -> Result<MfVersion, TireError> {
    let fittyp_line = file.line_of("MODEL", "FITTYP");
    let fittyp = file.number("MODEL", "FITTYP")?;
    let format = file.text("MODEL", "PROPERTY_FILE_FORMAT").map(|s| s.trim().to_ascii_uppercase());
    let from_fittyp = match fittyp {
        None => None,
        Some(f) if f == 5.0 || f == 6.0 || f == 21.0 => Some((MfVersion::Mf52, f)),
        Some(f) if f == 61.0 => Some((MfVersion::Mf61, f)),
        Some(f) if f == 62.0 => Some((MfVersion::Mf62, f)),
        Some(f) => {
            return Err(TireError::File {
                origin: file.origin.clone(),
                line: fittyp_line,
                key: Some("FITTYP".into()),
                message: format!(
                    "FITTYP = {f} is not a Magic Formula version vdyn evaluates (5, 6, 21: MF 5.x/5.2/PAC2002; 61: MF 6.1; 62: MF 6.2)"
                ),
            });
        }
    };
    // The FITTYP values each format name stands for.
    let from_format: Option<(MfVersion, &[f64])> = match format.as_deref() {
        None => None,
        Some("PAC2002" | "PAC2002_MC") => Some((MfVersion::Mf52, &[6.0, 21.0])),
        Some("MF_05" | "MF-TYRE" | "MF_TYRE" | "MF52" | "MF_52") => Some((MfVersion::Mf52, &[5.0, 6.0])),
        Some("MF_61" | "MF61" | "MF_6.1") => Some((MfVersion::Mf61, &[61.0])),
        Some("MF_62" | "MF62" | "MF_6.2") => Some((MfVersion::Mf62, &[62.0])),
        Some(_) => None,
    };
    match (from_fittyp, from_format, format) {
        (Some((v, f)), Some((_, fits)), Some(name)) => {
            if !fits.contains(&f) {
                warnings.push(TirWarning {
                    line: fittyp_line,
                    key: Some("FITTYP".into()),
                    message: format!(
                        "PROPERTY_FILE_FORMAT = '{name}' disagrees with FITTYP = {f}; FITTYP wins: the MF {} equations are used",
                        v.label()
                    ),
                });
            }
            Ok(v)
        }
        (Some((v, f)), None, Some(name)) => {
            warnings.push(TirWarning {
                line: file.line_of("MODEL", "PROPERTY_FILE_FORMAT"),
                key: Some("PROPERTY_FILE_FORMAT".into()),
                message: format!("'{name}' is not a format vdyn knows; FITTYP = {f} decides: MF {}", v.label()),
            });
            Ok(v)
        }
        (Some((v, _)), _, None) => Ok(v),
        (None, Some((v, _)), _) => Ok(v),
        (None, None, Some(name)) => Err(TireError::File {
            origin: file.origin.clone(),
            line: file.line_of("MODEL", "PROPERTY_FILE_FORMAT"),
            key: Some("PROPERTY_FILE_FORMAT".into()),
            message: format!(
                "'{name}' is not a Magic Formula format vdyn evaluates (PAC2002, MF_05) and there is no FITTYP"
            ),
        }),
        (None, None, None) => Err(TireError::File {
            origin: file.origin.clone(),
            line: None,
            key: Some("FITTYP".into()),
            message: "the Magic Formula version is not given: add FITTYP (5, 6, 21, 61 or 62) or PROPERTY_FILE_FORMAT to [MODEL]"
                .into(),
        }),
    }
}

impl TireModel for MagicFormula {
    fn name(&self) -> &'static str {
        match self.version {
            MfVersion::Mf52 => "magic-formula-5.2",
            MfVersion::Mf61 => "magic-formula-6.1",
            MfVersion::Mf62 => "magic-formula-6.2",
        }
    }

    fn evaluate(&self, input: &TireInput) -> TireForces {
        let Some((p, scale, clamped)) = self.point(input) else {
            return TireForces { fz: input.fz.max(0.0), ..TireForces::default() };
        };
        let (fx, fy, lat, gyk, svyk) = self.forces_at(&p);
        let mz = self.mz(&p, fx, fy, &lat, gyk, svyk);
        let mx = self.mx(&p, fy);
        let my = self.my(&p, fx);
        let m = if self.mirrored { -1.0 } else { 1.0 };
        TireForces {
            fx: fx * scale,
            fy: m * fy * scale,
            fz: input.fz,
            mx: m * mx * scale,
            my: my * scale,
            mz: m * mz * scale,
            clamped,
        }
    }

    #[inline]
    fn forces_xy(&self, fz: f64, kappa: f64, alpha: f64, gamma: f64, _arithmetic: Arithmetic) -> (f64, f64) {
        let input = TireInput::new(fz, kappa, alpha).with_camber(gamma);
        let Some((p, scale, _)) = self.point(&input) else { return (0.0, 0.0) };
        let (fx, fy, ..) = self.forces_at(&p);
        let m = if self.mirrored { -1.0 } else { 1.0 };
        (fx * scale, m * fy * scale)
    }

    fn mirrored(&self) -> Self {
        let mut t = self.clone();
        t.mirrored = !t.mirrored;
        t
    }

    fn nominal_load(&self) -> Option<f64> {
        Some(self.fnomin)
    }

    fn unloaded_radius(&self) -> Option<f64> {
        Some(self.unloaded_radius)
    }

    fn friction(&self, fz: f64) -> Option<(f64, f64)> {
        let mux = self.longitudinal_curve_at(fz, 0.0).map_or(0.0, |k| k.mu);
        Some((mux.abs(), self.lateral_curve(fz, 0.0).mu.abs()))
    }

    fn cornering_stiffness(&self, fz: f64) -> f64 {
        // dF_y/dα at α = 0 from K_yα and the curve's slope there; K_yα itself is the slope at
        // α_y = 0 (α* = −S_Hy), so evaluate numerically at α = 0 for the general case.
        let h = 1e-6;
        let f = |a: f64| {
            let mut me = self.clone();
            me.ranges = MfRanges::default();
            me.evaluate(&TireInput::new(fz, 0.0, a)).fy
        };
        -(f(h) - f(-h)) / (2.0 * h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shipped(name: &str) -> MagicFormula {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/tires").join(name);
        let bytes = std::fs::read(&path).unwrap();
        MagicFormula::from_tir(&TirFile::parse_bytes(&bytes, name).unwrap()).unwrap()
    }

    #[test]
    fn versions_of_the_shipped_files() {
        assert_eq!(shipped("externdata_sample.tir").version, MfVersion::Mf61);
        assert_eq!(shipped("chrono_mf_185_80R14.tir").version, MfVersion::Mf52);
        assert_eq!(shipped("chrono_Polaris_Pac02Tire.tir").version, MfVersion::Mf52);
        let t40 = shipped("chrono_335_65R22_5_G275MSA_40psi.tir");
        assert_eq!(t40.version, MfVersion::Mf52);
        assert!(!t40.warnings.iter().any(|w| w.message.contains("disagrees")));
        // 'PAC2002' with FITTYP 5: one warning, FITTYP wins.
        let t60 = shipped("chrono_335_65R22_5_G275MSA_60psi.tir");
        let n = t60.warnings.iter().filter(|w| w.message.contains("disagrees with FITTYP = 5")).count();
        assert_eq!(n, 1, "{:?}", t60.warnings);
        assert!(t60.warnings.iter().any(|w| w.message.contains("friction-ellipse")));
    }

    #[test]
    fn peak_factor_is_mu_times_load_at_nominal_load() {
        // Pacejka (4.E22): D_y = μ_y F_z; at F_z = F_z0, dfz = 0 and zero camber and pressure
        // deviation, μ_y = p_Dy1 λ_μy. ExternData sample: p_Dy1 = 0.8785, F_z0 = 4000 N.
        let t = shipped("externdata_sample.tir");
        let l = t.lateral_curve(4000.0, 0.0);
        assert!((l.d - 0.8785 * 4000.0).abs() < 1e-9, "{}", l.d);
        assert!((l.stiffness - l.b * l.c * l.d).abs() < 1e-9 * l.stiffness.abs());
    }

    #[test]
    fn zero_and_negative_loads_give_no_force() {
        let t = shipped("externdata_sample.tir");
        for fz in [0.0, -100.0, f64::NAN] {
            let f = t.evaluate(&TireInput::new(fz, 0.1, 0.1));
            assert_eq!((f.fx, f.fy, f.mz, f.mx, f.my), (0.0, 0.0, 0.0, 0.0, 0.0));
        }
    }

    #[test]
    fn errors_name_the_missing_or_broken_key() {
        let text = std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/tires/externdata_sample.tir"),
        )
        .unwrap();
        let no_pky1 = text.replace("PKY1                     = -15.324", "");
        let e = MagicFormula::from_tir_text(&no_pky1, "x.tir").unwrap_err().to_string();
        assert_eq!(e, "x.tir: `PKY1`: the coefficient PKY1 in [LATERAL_COEFFICIENTS] is required");
        let no_fnomin = text.replace("FNOMIN                   = 4000", "");
        let e = MagicFormula::from_tir_text(&no_fnomin, "x.tir").unwrap_err().to_string();
        assert!(e.contains("FNOMIN") && e.contains("required"), "{e}");
        let bad_fittyp = text.replace("FITTYP                   = 61", "FITTYP = 7");
        let e = MagicFormula::from_tir_text(&bad_fittyp, "x.tir").unwrap_err().to_string();
        assert!(e.starts_with("x.tir:18: `FITTYP`: FITTYP = 7 is not"), "{e}");
        let bad_range = text.replace("ALPMAX                   =  0.5", "ALPMAX = -0.6");
        let e = MagicFormula::from_tir_text(&bad_range, "x.tir").unwrap_err().to_string();
        assert!(e.contains("`ALPMAX`: ALPMAX = -0.6 is not above ALPMIN = -0.5"), "{e}");
    }
}
