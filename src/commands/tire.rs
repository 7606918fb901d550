//! `vdyn tire`: a tire alone — forces and moments at an operating point, sweeps of slip angle and
//! slip ratio, the tire's curves as a picture, and `vdyn tire check` against a vehicle.
//!
//! Axes: ISO-W (TYDEX W), as `.tir` files assume (x forward, y left, z up; α > 0 gives F_y < 0);
//! `--convention sae` reads α and reports F_y, F_z, M_y, M_z in SAE J670 tire axes instead.

use crate::args::{Edge, load_vehicle};
use crate::output::{Table, fmt_num, print, print_json_warned};
use anyhow::{Context, Result, anyhow, bail};
use clap::{Args, Subcommand, ValueEnum};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use vdyn::tire::magic_formula::TireSide;
use vdyn::tire::pac2002::{self, CommonRoadPac2002, Pac2002Variant};
use vdyn::tire::{
    AnyTire, Brush, Dugoff, Fiala, LinearTire, MagicFormula, TirFile, TireForces, TireInput, TireModel,
};
use vdyn::units::Dimension;

/// The long help of `vdyn tire`.
pub const LONG_ABOUT: &str = "Evaluate a tire alone: steady-state forces F_x, F_y and moments M_x, M_y, M_z \
at one operating point, or over sweeps of slip angle and slip ratio (both together: combined slip), \
as a table, CSV or JSON, and its curves as a picture (F_y(α) and M_z(α) at several loads, F_x(κ), the \
combined-slip envelope F_x–F_y).

The tire is a Magic Formula property file (--tir FILE: MF 5.2/PAC2002, 6.1, 6.2, with its [UNITS], \
ranges and TYRESIDE) or a model with parameters (--model fiala|dugoff|brush|linear|pac2002).

Axes and signs: ISO-W (TYDEX W), the axes .tir files assume: x forward, y left, z up. Slip angle α \
> 0 when the contact point moves to the left (it gives F_y < 0); slip ratio κ = (Ω R_e − V_x)/V_x, \
> 0 when driving (F_x > 0), −1 locked; camber γ > 0 with the top of the wheel to the right. \
--convention sae uses SAE J670 tire axes (y right, z down): α, F_y, F_z, M_y and M_z change sign.

Inputs outside a file's *_RANGE limits are clamped as TNO's solver does; every clamped point says so \
(column `clamped`, and a warning).

`vdyn tire check FILE --vehicle NAME` compares a tire with a vehicle: nominal load against the \
static wheel loads, rolling radius against the vehicle's, and the load range the vehicle will need.";

/// Arguments of `vdyn tire`.
#[derive(Debug, Args)]
pub struct TireArgs {
    #[command(subcommand)]
    action: Option<TireAction>,
    #[command(flatten)]
    model: TireModelArgs,
    /// Normal load F_z, or a comma list of loads (e.g. `2kN,4kN,6kN`). Default: the tire's
    /// nominal load (FNOMIN), else 4 kN; plots default to 0.5, 1 and 1.5 times it.
    #[arg(long, allow_hyphen_values = true)]
    load: Option<String>,
    /// Camber (inclination) angle γ (default 0).
    #[arg(long, allow_hyphen_values = true, default_value = "0")]
    camber: String,
    /// Inflation pressure (e.g. `2.2bar`; MF 6.x only). Default: the file's INFLPRES (or NOMPRES).
    #[arg(long, allow_hyphen_values = true)]
    pressure: Option<String>,
    /// Forward speed V_x (rolling resistance, speed-dependent friction). Default: the file's LONGVL.
    #[arg(long, allow_hyphen_values = true)]
    speed: Option<String>,
    /// Slip angle α, or a sweep `FROM..TO` (e.g. `-15deg..15deg`). Default 0.
    #[arg(long, allow_hyphen_values = true)]
    slip_angle: Option<String>,
    /// Slip ratio κ, or a sweep `FROM..TO` (e.g. `-0.3..0.3`; `%` works). Default 0.
    #[arg(long, allow_hyphen_values = true)]
    slip_ratio: Option<String>,
    /// Points per sweep (ends included).
    #[arg(long, default_value_t = 31)]
    points: usize,
    /// The side the tire is mounted on; a file's data are mirrored for the other side (TYRESIDE).
    #[arg(long, value_enum, default_value_t = SideArg::Left)]
    side: SideArg,
    /// Axes of inputs and outputs: ISO-W (the .tir files' own) or SAE J670 tire axes.
    #[arg(long, value_enum, default_value_t = TireConvention::Iso)]
    convention: TireConvention,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// Write every evaluated point as CSV (SI units; `-` for standard output).
    #[arg(long, value_name = "FILE|-")]
    csv: Option<String>,
    /// Draw the tire's curves: F_y(α), F_x(κ), M_z(α) at the loads, and the combined-slip
    /// envelope, over the sweep ranges (default α −15°..15°, κ −0.3..0.3). `.svg` or `.png`.
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    plot: Option<PathBuf>,
    /// Picture size in pixels, `WIDTHxHEIGHT`.
    #[arg(long, default_value = "1300x950")]
    size: String,
}

#[derive(Debug, Subcommand)]
enum TireAction {
    /// Check a tire against a vehicle: nominal load, rolling radius, load range.
    Check {
        /// The tire property file (.tir).
        file: PathBuf,
        /// Vehicle preset or TOML file.
        #[arg(long)]
        vehicle: String,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
        /// The gravity constant of the static wheel loads m g l/(2L).
        #[command(flatten)]
        gravity: crate::args::GravityArg,
    },
}

/// `--side` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum SideArg {
    /// Left-hand side of the vehicle.
    Left,
    /// Right-hand side of the vehicle.
    Right,
}

/// `--convention` values of `vdyn tire`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum TireConvention {
    /// ISO-W (TYDEX W): x forward, y left, z up.
    Iso,
    /// SAE J670 tire axes: x forward, y right, z down.
    Sae,
}

/// `--model` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ModelArg {
    /// Fiala's brush law in side slip, a friction circle for combined slip.
    Fiala,
    /// Dugoff's model with its own combined-slip law.
    Dugoff,
    /// The brush model with a parabolic pressure distribution (theoretical slip).
    Brush,
    /// Forces proportional to slip, no saturation.
    Linear,
    /// PAC2002 with a vehicle's CommonRoad coefficients (`[tire]`).
    Pac2002,
}

/// The options that choose and parameterise a tire model.
#[derive(Debug, Clone, Args, Default)]
pub struct TireModelArgs {
    /// Magic Formula property file (.tir).
    #[arg(long, value_name = "FILE.tir", conflicts_with = "model")]
    tir: Option<PathBuf>,
    /// A tire model with parameters instead of a file.
    #[arg(long, value_enum)]
    model: Option<ModelArg>,
    /// Cornering stiffness C_α (fiala, dugoff, brush, linear; e.g. `80kN/rad`, `1400N/deg`).
    #[arg(long, allow_hyphen_values = true)]
    cornering_stiffness: Option<String>,
    /// Longitudinal slip stiffness C_κ, force per unit slip ratio (e.g. `100kN`). Default: C_α per radian.
    #[arg(long, allow_hyphen_values = true)]
    slip_stiffness: Option<String>,
    /// Friction coefficient μ (fiala, dugoff, brush). Default 1.
    #[arg(long, allow_hyphen_values = true)]
    mu: Option<String>,
    /// Contact half-length a, for the aligning moment (fiala, brush). Default 0.07 m.
    #[arg(long, allow_hyphen_values = true)]
    half_length: Option<String>,
    /// Dugoff's friction decay with sliding speed ε_r [s/m, a bare number] (default 0).
    #[arg(long, allow_hyphen_values = true)]
    friction_decay: Option<String>,
    /// Vehicle whose CommonRoad `[tire]` coefficients the pac2002 model uses (default bmw-320i).
    #[arg(long = "coefficients-of", value_name = "VEHICLE")]
    coefficients_of: Option<String>,
    /// PAC2002 equations: CommonRoad's (as in the std and mb models) or the standard ones.
    #[arg(long, value_name = "commonroad|standard", default_value = "commonroad")]
    pac2002_variant: String,
    /// Nominal load F_z0 for the standard PAC2002 variant (CommonRoad's set has none).
    #[arg(long, allow_hyphen_values = true)]
    nominal_load: Option<String>,
}

/// A tire built from the options, with what was noticed on the way.
pub struct BuiltTire {
    /// The model.
    pub tire: AnyTire,
    /// Where it came from (file name or model name with parameters).
    pub source: String,
    /// Warnings about the file or the parameters.
    pub warnings: Vec<String>,
}

/// Reads a `.tir` file into a Magic Formula tire; the error names the file.
pub fn read_tir(path: &Path) -> Result<MagicFormula> {
    let bytes = std::fs::read(path).with_context(|| format!("--tir: cannot read `{}`", path.display()))?;
    let file = TirFile::parse_bytes(&bytes, &path.display().to_string())?;
    Ok(MagicFormula::from_tir(&file)?)
}

impl TireModelArgs {
    /// Builds the tire the options describe.
    pub fn build(&self, edge: &Edge) -> Result<BuiltTire> {
        if let Some(path) = &self.tir {
            let t = read_tir(path)?;
            let warnings = t.warnings.iter().map(|w| format!("{}: {w}", path.display())).collect();
            return Ok(BuiltTire {
                source: path.display().to_string(),
                tire: AnyTire::MagicFormula(t),
                warnings,
            });
        }
        let Some(model) = self.model else {
            bail!(
                "give a tire: --tir FILE.tir, or --model fiala|dugoff|brush|linear|pac2002 with its parameters"
            );
        };
        // Parameters are checked at the edge, so that an error names the option.
        let opt = |name: &str, text: &Option<String>, dim: Dimension| -> Result<Option<f64>> {
            match text {
                None => Ok(None),
                Some(t) if name == "--half-length" || name == "--friction-decay" => {
                    Ok(Some(edge.non_negative(name, t, dim)?))
                }
                Some(t) => Ok(Some(edge.positive(name, t, dim)?)),
            }
        };
        let cornering = || -> Result<f64> {
            opt("--cornering-stiffness", &self.cornering_stiffness, Dimension::CorneringStiffness)?
                .ok_or_else(|| {
                    anyhow!("--model {}: give --cornering-stiffness (e.g. 80kN/rad)", model_name(model))
                })
        };
        let slip = |ca: f64| -> Result<f64> {
            Ok(opt("--slip-stiffness", &self.slip_stiffness, Dimension::Force)?.unwrap_or(ca))
        };
        let mu = || -> Result<f64> { Ok(opt("--mu", &self.mu, Dimension::Dimensionless)?.unwrap_or(1.0)) };
        let half = || -> Result<f64> {
            Ok(opt("--half-length", &self.half_length, Dimension::Length)?.unwrap_or(0.07))
        };
        let (tire, source) = match model {
            ModelArg::Fiala => {
                let ca = cornering()?;
                let t = Fiala::new(ca, slip(ca)?, mu()?, half()?)?;
                let s = format!(
                    "fiala: C_α {} N/rad, C_κ {} N, μ {}, a {} m",
                    fmt_num(t.cornering_stiffness),
                    fmt_num(t.slip_stiffness),
                    fmt_num(t.mu),
                    fmt_num(t.half_length)
                );
                (AnyTire::Fiala(t), s)
            }
            ModelArg::Brush => {
                let ca = cornering()?;
                let t = Brush::new(ca, slip(ca)?, mu()?, half()?)?;
                let s = format!(
                    "brush: C_α {} N/rad, C_κ {} N, μ {}, a {} m",
                    fmt_num(t.cornering_stiffness),
                    fmt_num(t.slip_stiffness),
                    fmt_num(t.mu),
                    fmt_num(t.half_length)
                );
                (AnyTire::Brush(t), s)
            }
            ModelArg::Dugoff => {
                let ca = cornering()?;
                let decay =
                    opt("--friction-decay", &self.friction_decay, Dimension::Dimensionless)?.unwrap_or(0.0);
                let t = Dugoff::new(ca, slip(ca)?, mu()?, decay)?;
                let s = format!(
                    "dugoff: C_α {} N/rad, C_κ {} N, μ {}, ε_r {} s/m",
                    fmt_num(t.cornering_stiffness),
                    fmt_num(t.slip_stiffness),
                    fmt_num(t.mu),
                    fmt_num(t.friction_decay)
                );
                (AnyTire::Dugoff(t), s)
            }
            ModelArg::Linear => {
                let ca = cornering()?;
                let t = LinearTire::new(ca, slip(ca)?)?;
                let s = format!(
                    "linear: C_α {} N/rad, C_κ {} N",
                    fmt_num(t.cornering_stiffness),
                    fmt_num(t.slip_stiffness)
                );
                (AnyTire::Linear(t), s)
            }
            ModelArg::Pac2002 => {
                let name = self.coefficients_of.as_deref().unwrap_or("bmw-320i");
                let vehicle =
                    vdyn::Vehicle::load(name, &edge.ctx).map_err(|e| anyhow!("--coefficients-of: {e}"))?;
                let Some(p) = vehicle.tire else {
                    bail!("--coefficients-of: vehicle `{name}` has no [tire] PAC2002 coefficients");
                };
                let variant = Pac2002Variant::parse(&self.pac2002_variant).ok_or_else(|| {
                    anyhow!(
                        "--pac2002-variant: `{}` is not one of {}{}",
                        self.pac2002_variant,
                        Pac2002Variant::NAMES,
                        vdyn::suggest::hint_among(&self.pac2002_variant, Pac2002Variant::NAMES)
                    )
                })?;
                match variant {
                    Pac2002Variant::CommonRoad => (
                        AnyTire::CommonRoad(CommonRoadPac2002::new(p)),
                        format!("pac2002 (CommonRoad's equations), coefficients of {name}"),
                    ),
                    Pac2002Variant::Standard => {
                        let fz0 = opt("--nominal-load", &self.nominal_load, Dimension::Force)?.ok_or_else(|| {
                            anyhow!("--pac2002-variant standard needs --nominal-load (F_z0; CommonRoad's coefficients have none)")
                        })?;
                        let r0 = vehicle.wheel_radius.unwrap_or(0.3);
                        let t = pac2002::standard_from_commonroad(&p, fz0, 1.0, r0)?;
                        (
                            AnyTire::MagicFormula(t),
                            format!(
                                "pac2002 (standard equations, F_z0 {} N, p_Ky2 = 1), coefficients of {name}",
                                fmt_num(fz0)
                            ),
                        )
                    }
                }
            }
        };
        Ok(BuiltTire { tire, source, warnings: Vec::new() })
    }
}

fn model_name(m: ModelArg) -> &'static str {
    match m {
        ModelArg::Fiala => "fiala",
        ModelArg::Dugoff => "dugoff",
        ModelArg::Brush => "brush",
        ModelArg::Linear => "linear",
        ModelArg::Pac2002 => "pac2002",
    }
}

/// A value or a sweep `FROM..TO`.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Sweep {
    Value(f64),
    Range(f64, f64),
}

fn parse_sweep(edge: &Edge, option: &str, text: &str, dim: Dimension) -> Result<Sweep> {
    // `..` separates the ends; a leading `.5` or `-.5` cannot hold `..`.
    match text.split_once("..") {
        Some((a, b)) => {
            let lo = edge.quantity(option, a.trim(), dim)?;
            let hi = edge.quantity(option, b.trim(), dim)?;
            if lo.is_nan() || hi.is_nan() || lo >= hi {
                bail!("{option}: `{text}` is not a sweep FROM..TO with FROM < TO");
            }
            Ok(Sweep::Range(lo, hi))
        }
        None => Ok(Sweep::Value(edge.quantity(option, text, dim)?)),
    }
}

fn grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64).collect()
}

/// One evaluated operating point (SI, in the chosen convention).
#[derive(Debug, Clone, Serialize)]
struct Point {
    load_n: f64,
    slip_ratio: f64,
    slip_angle_rad: f64,
    camber_rad: f64,
    fx_n: f64,
    fy_n: f64,
    fz_n: f64,
    mx_nm: f64,
    my_nm: f64,
    mz_nm: f64,
    /// The inputs clamped to the file's ranges (empty: none).
    clamped: Vec<&'static str>,
}

/// Per-load characteristics, for the summary.
#[derive(Debug, Clone, Serialize)]
struct LoadSummary {
    load_n: f64,
    /// Peak μ_x; absent for a tire without a friction limit (linear).
    friction_x: Option<f64>,
    friction_y: Option<f64>,
    cornering_stiffness_n_per_rad: f64,
}

#[derive(Debug, Serialize)]
struct TireReport {
    model: &'static str,
    source: String,
    convention: &'static str,
    axes: &'static str,
    side: &'static str,
    nominal_load_n: Option<f64>,
    unloaded_radius_m: Option<f64>,
    loads: Vec<LoadSummary>,
    points: Vec<Point>,
}

const AXES_ISO: &str = "ISO-W (TYDEX W): x forward, y left, z up; α > 0 gives F_y < 0, κ > 0 driving";
const AXES_SAE: &str = "SAE J670 tire axes: x forward, y right, z down; α > 0 gives F_y < 0, κ > 0 driving";

/// Everything the evaluation needs, resolved from the options.
struct Setup {
    tire: AnyTire,
    sae: bool,
    camber: f64,
    pressure: Option<f64>,
    speed: Option<f64>,
}

impl Setup {
    /// Evaluates at (load, κ, α) given in the chosen convention; the result in it too.
    fn eval(&self, fz: f64, kappa: f64, alpha: f64) -> (TireForces, Point) {
        let mut input = TireInput::new(fz, kappa, alpha).with_camber(self.camber);
        input.pressure = self.pressure;
        input.speed = self.speed;
        if self.sae {
            input = input.from_sae();
        }
        let mut f = self.tire.evaluate(&input);
        if self.sae {
            f = f.to_sae();
        }
        // `+ 0.0` turns −0 (a sign change of a zero moment) into 0 for printing.
        let p = Point {
            load_n: fz,
            slip_ratio: kappa,
            slip_angle_rad: alpha,
            camber_rad: self.camber,
            fx_n: f.fx + 0.0,
            fy_n: f.fy + 0.0,
            fz_n: f.fz + 0.0,
            mx_nm: f.mx + 0.0,
            my_nm: f.my + 0.0,
            mz_nm: f.mz + 0.0,
            clamped: f.clamped.names(),
        };
        (f, p)
    }
}

/// Runs `vdyn tire`.
pub fn run(a: &TireArgs) -> Result<()> {
    if let Some(TireAction::Check { file, vehicle, json, gravity }) = &a.action {
        return check(file, vehicle, *json, &gravity.edge());
    }
    // A tire alone has no gravity: loads are forces (`kgf` is the standard kilogram-force).
    let edge = &Edge { ctx: vdyn::UnitContext::default() };
    let built = a.model.build(edge)?;
    let mut warnings = built.warnings.clone();
    let side = match a.side {
        SideArg::Left => TireSide::Left,
        SideArg::Right => TireSide::Right,
    };
    let tire = match &built.tire {
        AnyTire::MagicFormula(t) => AnyTire::MagicFormula(t.for_side(side).without_warnings()),
        other => other.clone(),
    };
    if a.points < 2 || a.points > 2001 {
        bail!("--points: {} is outside 2..2001", a.points);
    }
    let camber = edge.quantity("--camber", &a.camber, Dimension::Angle)?;
    let pressure = edge.opt("--pressure", &a.pressure, Dimension::Pressure)?;
    if let Some(p) = pressure {
        if p.is_nan() || p <= 0.0 {
            bail!("--pressure: `{}` must be positive (a pressure > 0)", a.pressure.as_deref().unwrap_or(""));
        }
        let used = matches!(&tire, AnyTire::MagicFormula(t) if t.version != vdyn::tire::MfVersion::Mf52 && t.nompres.is_some());
        if !used {
            warnings.push(format!(
                "--pressure has no effect on this tire ({}): only MF 6.x files with NOMPRES model inflation pressure",
                tire.name()
            ));
        }
    }
    let speed = edge.opt("--speed", &a.speed, Dimension::Velocity)?;
    if let Some(v) = speed
        && v < 0.0
    {
        bail!("--speed: {v} m/s is negative; vdyn tire evaluates a tire rolling forward (V_x ≥ 0)");
    }
    let nominal = tire.nominal_load();
    let loads = match &a.load {
        Some(t) => {
            let v = edge.list("--load", t, Dimension::Force)?;
            if v.is_empty() || v.iter().any(|l| l.is_nan() || *l <= 0.0) {
                bail!("--load: `{t}` must be one or more positive loads (e.g. 4kN or 2kN,4kN,6kN)");
            }
            v
        }
        None => vec![nominal.unwrap_or(4000.0)],
    };
    let sae = a.convention == TireConvention::Sae;
    let setup = Setup { tire, sae, camber, pressure, speed };
    let sweep_alpha = a
        .slip_angle
        .as_deref()
        .map(|t| parse_sweep(edge, "--slip-angle", t, Dimension::Angle))
        .transpose()?;
    let sweep_kappa = a
        .slip_ratio
        .as_deref()
        .map(|t| parse_sweep(edge, "--slip-ratio", t, Dimension::Dimensionless))
        .transpose()?;
    if let Some(Sweep::Value(a) | Sweep::Range(a, _)) = sweep_alpha
        && a.abs() >= std::f64::consts::FRAC_PI_2
    {
        bail!("--slip-angle: {a} rad is not inside (−90°, 90°)");
    }
    let values = |s: Option<Sweep>| match s {
        None => vec![0.0],
        Some(Sweep::Value(v)) => vec![v],
        Some(Sweep::Range(lo, hi)) => grid(lo, hi, a.points),
    };
    let (alphas, kappas) = (values(sweep_alpha), values(sweep_kappa));
    let mut points = Vec::new();
    let mut clamped_count = 0usize;
    let mut clamp_kinds: Vec<&'static str> = Vec::new();
    for &fz in &loads {
        for &k in &kappas {
            for &al in &alphas {
                let (f, p) = setup.eval(fz, k, al);
                if !f.clamped.is_empty() {
                    clamped_count += 1;
                    for n in f.clamped.names() {
                        if !clamp_kinds.contains(&n) {
                            clamp_kinds.push(n);
                        }
                    }
                }
                points.push(p);
            }
        }
    }
    if clamped_count > 0 {
        warnings.push(format!(
            "{clamped_count} of {} points were clamped to the file's ranges ({}), as TNO's solver does: those forces are the range limit's",
            points.len(),
            clamp_kinds.join("; ")
        ));
    }
    let loads_summary: Vec<LoadSummary> = loads
        .iter()
        .map(|&fz| {
            let mu = setup.tire.friction(fz);
            LoadSummary {
                load_n: fz,
                friction_x: mu.map(|m| m.0),
                friction_y: mu.map(|m| m.1),
                cornering_stiffness_n_per_rad: setup.tire.cornering_stiffness(fz),
            }
        })
        .collect();
    let report = TireReport {
        model: setup.tire.name(),
        source: built.source.clone(),
        convention: if sae { "sae" } else { "iso-w" },
        axes: if sae { AXES_SAE } else { AXES_ISO },
        side: match side {
            TireSide::Left => "left",
            TireSide::Right => "right",
        },
        nominal_load_n: nominal,
        unloaded_radius_m: setup.tire.unloaded_radius(),
        loads: loads_summary,
        points,
    };
    if let Some(target) = &a.csv {
        let mut text = String::from(
            "load_n,slip_ratio,slip_angle_rad,camber_rad,fx_n,fy_n,fz_n,mx_nm,my_nm,mz_nm,clamped\n",
        );
        for p in &report.points {
            let _ = writeln!(
                text,
                "{},{},{},{},{},{},{},{},{},{},{}",
                p.load_n,
                p.slip_ratio,
                p.slip_angle_rad,
                p.camber_rad,
                p.fx_n,
                p.fy_n,
                p.fz_n,
                p.mx_nm,
                p.my_nm,
                p.mz_nm,
                p.clamped.join(";")
            );
        }
        crate::outfile::write_text("--csv", target, text)?;
    }
    if let Some(path) = &a.plot {
        let plot_loads = match &a.load {
            Some(_) => loads.clone(),
            None => {
                let n = nominal.unwrap_or(4000.0);
                vec![0.5 * n, n, 1.5 * n]
            }
        };
        let (a_lo, a_hi) = match sweep_alpha {
            Some(Sweep::Range(lo, hi)) => (lo, hi),
            _ => (-15f64.to_radians(), 15f64.to_radians()),
        };
        let (k_lo, k_hi) = match sweep_kappa {
            Some(Sweep::Range(lo, hi)) => (lo, hi),
            _ => (-0.3, 0.3),
        };
        let title = format!("vdyn tire: {}", built.source);
        let page = curves_page(&setup, &title, &plot_loads, (a_lo, a_hi), (k_lo, k_hi), &a.size)?;
        let format = vdyn_viz::ImageFormat::from_path(&path.to_string_lossy()).with_context(|| {
            format!("--plot: `{}` has no .svg or .png extension; the format follows it", path.display())
        })?;
        let bytes = vdyn_viz::render_charts(&page, format)?;
        crate::outfile::write_path("--plot", path, &bytes)?;
    }
    if a.csv.as_deref().is_some_and(crate::outfile::is_stdout) {
        return Ok(());
    }
    if a.json {
        return print_json_warned(&report, &warnings);
    }
    print(&render_table(&report, &warnings, sweep_alpha.is_some() || sweep_kappa.is_some()))
}

fn render_table(r: &TireReport, warnings: &[String], sweep: bool) -> String {
    let mut t = Table::new(format!("Tire: {} ({})", r.source, r.model));
    t.text("axes", r.axes).text("side", r.side);
    if let Some(n) = r.nominal_load_n {
        t.num("nominal load F_z0", n, "N");
    }
    if let Some(r0) = r.unloaded_radius_m {
        t.num("unloaded radius R_0", r0, "m");
    }
    for l in &r.loads {
        t.heading(format!("at F_z = {} N", fmt_num(l.load_n)));
        match (l.friction_x, l.friction_y) {
            (Some(x), Some(y)) => {
                t.num("peak friction μ_x", x, "").num("peak friction μ_y", y, "");
            }
            _ => {
                t.text("peak friction", "none: this tire does not saturate");
            }
        }
        t.num("cornering stiffness C_α", l.cornering_stiffness_n_per_rad, "N/rad");
    }
    let mut out = String::new();
    if !sweep && r.points.len() == r.loads.len() {
        for p in &r.points {
            t.heading(format!(
                "F_z = {} N, κ = {}, α = {} deg, γ = {} deg",
                fmt_num(p.load_n),
                fmt_num(p.slip_ratio),
                fmt_num(p.slip_angle_rad.to_degrees()),
                fmt_num(p.camber_rad.to_degrees())
            ));
            t.num("longitudinal force F_x", p.fx_n, "N")
                .num("lateral force F_y", p.fy_n, "N")
                .num("normal force F_z", p.fz_n, "N")
                .num("overturning moment M_x", p.mx_nm, "N·m")
                .num("rolling resistance moment M_y", p.my_nm, "N·m")
                .num("aligning moment M_z", p.mz_nm, "N·m");
            if !p.clamped.is_empty() {
                t.text("clamped", p.clamped.join("; "));
            }
        }
        t.warnings(warnings);
        out.push_str(&t.render());
        return out;
    }
    out.push_str(&t.render());
    out.push('\n');
    let header = [
        "F_z [N]",
        "κ [-]",
        "α [deg]",
        "F_x [N]",
        "F_y [N]",
        "M_x [N·m]",
        "M_y [N·m]",
        "M_z [N·m]",
        "clamped",
    ];
    let rows: Vec<[String; 9]> = r
        .points
        .iter()
        .map(|p| {
            [
                fmt_num(p.load_n),
                fmt_num(p.slip_ratio),
                fmt_num(p.slip_angle_rad.to_degrees()),
                fmt_num(p.fx_n),
                fmt_num(p.fy_n),
                fmt_num(p.mx_nm),
                fmt_num(p.my_nm),
                fmt_num(p.mz_nm),
                p.clamped.join("; "),
            ]
        })
        .collect();
    let mut widths = header.map(|h| h.chars().count());
    for row in &rows {
        for (w, c) in widths.iter_mut().zip(row) {
            *w = (*w).max(c.chars().count());
        }
    }
    let line = |cells: &[String]| {
        let mut s = String::from(" ");
        for (i, (c, w)) in cells.iter().zip(widths).enumerate() {
            if i == 8 {
                let _ = write!(s, "  {c}");
            } else {
                let _ = write!(s, " {c:>w$}");
            }
        }
        s.trim_end().to_string()
    };
    out.push_str(&line(&header.map(String::from)));
    out.push('\n');
    for row in &rows {
        out.push_str(&line(row));
        out.push('\n');
    }
    for w in warnings {
        let _ = writeln!(out, "warning: {w}");
    }
    out
}

fn parse_size(text: &str) -> Result<(u32, u32)> {
    let Some((w, h)) = text.trim().split_once(['x', 'X', '×']) else {
        bail!("--size: `{text}` is not WIDTHxHEIGHT in pixels (e.g. 1300x950)");
    };
    match (w.trim().parse::<u32>(), h.trim().parse::<u32>()) {
        (Ok(w), Ok(h)) => Ok((w, h)),
        _ => bail!("--size: `{text}` is not WIDTHxHEIGHT in whole pixels (e.g. 1300x950)"),
    }
}

/// The four charts: F_y(α) and M_z(α) at each load, F_x(κ) at each load, and the combined-slip
/// envelope (F_x, F_y) at the middle load for a few slip angles with κ swept.
fn curves_page(
    s: &Setup,
    title: &str,
    loads: &[f64],
    (a_lo, a_hi): (f64, f64),
    (k_lo, k_hi): (f64, f64),
    size: &str,
) -> Result<vdyn_viz::ChartPage> {
    use vdyn_viz::{Chart, Curve};
    let (width, height) = parse_size(size)?;
    let n = 241;
    let label = |fz: f64| format!("F_z = {} kN", fmt_num(fz / 1000.0));
    let alphas = grid(a_lo, a_hi, n);
    let kappas = grid(k_lo, k_hi, n);
    let fy: Vec<Curve> = loads
        .iter()
        .map(|&fz| Curve {
            label: label(fz),
            points: alphas.iter().map(|&al| (al.to_degrees(), s.eval(fz, 0.0, al).1.fy_n)).collect(),
        })
        .collect();
    let mz: Vec<Curve> = loads
        .iter()
        .map(|&fz| Curve {
            label: label(fz),
            points: alphas.iter().map(|&al| (al.to_degrees(), s.eval(fz, 0.0, al).1.mz_nm)).collect(),
        })
        .collect();
    let fx: Vec<Curve> = loads
        .iter()
        .map(|&fz| Curve {
            label: label(fz),
            points: kappas.iter().map(|&k| (k, s.eval(fz, k, 0.0).1.fx_n)).collect(),
        })
        .collect();
    let mid = loads.get(loads.len() / 2).copied().unwrap_or(4000.0);
    let span = a_hi.abs().max(a_lo.abs());
    let env: Vec<Curve> = [0.0, 0.1, 0.25, 0.5, 1.0]
        .iter()
        .map(|&frac: &f64| {
            let al = frac * span;
            Curve {
                label: format!("α = {}°", fmt_num(al.to_degrees())),
                points: kappas
                    .iter()
                    .map(|&k| {
                        let p = s.eval(mid, k, al).1;
                        (p.fx_n, p.fy_n)
                    })
                    .collect(),
            }
        })
        .collect();
    let axes = if s.sae { "SAE J670 tire axes (y right, z down)" } else { "ISO-W axes (y left, z up)" };
    Ok(vdyn_viz::ChartPage {
        title: title.to_string(),
        subtitle: format!(
            "{axes}; camber {} deg; forces in N, moments in N·m",
            fmt_num(s.camber.to_degrees())
        ),
        charts: vec![
            Chart {
                caption: "lateral force, κ = 0".into(),
                x_label: "slip angle α [deg]".into(),
                y_label: "F_y [N]".into(),
                curves: fy,
                equal_scale: false,
            },
            Chart {
                caption: "longitudinal force, α = 0".into(),
                x_label: "slip ratio κ [-]".into(),
                y_label: "F_x [N]".into(),
                curves: fx,
                equal_scale: false,
            },
            Chart {
                caption: "aligning moment, κ = 0".into(),
                x_label: "slip angle α [deg]".into(),
                y_label: "M_z [N·m]".into(),
                curves: mz,
                equal_scale: false,
            },
            Chart {
                caption: format!(
                    "combined slip at F_z = {} kN, κ from {} to {}",
                    fmt_num(mid / 1000.0),
                    fmt_num(k_lo),
                    fmt_num(k_hi)
                ),
                x_label: "F_x [N]".into(),
                y_label: "F_y [N]".into(),
                curves: env,
                equal_scale: true,
            },
        ],
        width,
        height,
    })
}

#[derive(Debug, Serialize)]
struct CheckReport {
    tire: String,
    vehicle: String,
    nominal_load_n: f64,
    static_load_front_n: f64,
    static_load_rear_n: f64,
    load_ratio_front: f64,
    load_ratio_rear: f64,
    effective_rolling_radius_m: Option<f64>,
    vehicle_wheel_radius_m: Option<f64>,
    expected_load_min_n: Option<f64>,
    expected_load_max_n: Option<f64>,
    file_load_min_n: Option<f64>,
    file_load_max_n: Option<f64>,
}

/// `vdyn tire check FILE --vehicle NAME`.
fn check(file: &Path, vehicle_name: &str, json: bool, edge: &Edge) -> Result<()> {
    let tire = read_tir(file)?;
    let vehicle = load_vehicle(vehicle_name, edge)?;
    let mass = vehicle.require_mass("vdyn tire check (static wheel loads)")?;
    let g = edge.ctx.gravity;
    let (lf, lr, l) = (vehicle.cg_to_front_axle, vehicle.cg_to_rear_axle, vehicle.wheelbase());
    // Static wheel loads: each axle's share m g l_other/L over its two wheels.
    let (front, rear) = (0.5 * mass * g * lr / l, 0.5 * mass * g * lf / l);
    let fz0 = tire.fnomin;
    let mut warnings: Vec<String> =
        tire.warnings.iter().map(|w| format!("{}: {w}", file.display())).collect();
    for (axle, load) in [("front", front), ("rear", rear)] {
        let ratio = load / fz0;
        if !(0.5..=1.5).contains(&ratio) {
            warnings.push(format!(
                "the static {axle} wheel load {} N is {} × the tire's nominal load FNOMIN = {} N (outside 0.5–1.5): the tire was characterised for a different vehicle class",
                fmt_num(load),
                fmt_num(ratio),
                fmt_num(fz0)
            ));
        }
    }
    let re = tire.effective_rolling_radius(front.max(rear), tire.longvl);
    let radius_for_compare = re.unwrap_or(tire.unloaded_radius);
    if let Some(rw) = vehicle.wheel_radius {
        let diff = (radius_for_compare - rw) / rw;
        if diff.abs() > 0.05 {
            warnings.push(format!(
                "the tire's {} radius {} m differs from the vehicle's wheel_radius {} m by {} % (more than 5 %)",
                if re.is_some() { "effective rolling" } else { "unloaded" },
                fmt_num(radius_for_compare),
                fmt_num(rw),
                fmt_num(100.0 * diff)
            ));
        }
    }
    // Wheel loads when braking, or cornering, at the tire's friction limit (at most 1 g), one at a
    // time: longitudinal transfer m a h/(2L) per wheel from rear to front; lateral transfer of an
    // axle's load W_axle (a/g) h/T from its inner to its outer wheel (a rigid body, Gillespie
    // eq. 2-3 and its lateral counterpart).
    let expected = match (vehicle.cg_height, vehicle.mean_track()) {
        (Some(h), Some(track)) => {
            let (mux, muy) = tire.friction(front.max(rear)).unwrap_or((1.0, 1.0));
            let (ax, ay) = (g * mux.min(1.0), g * muy.min(1.0));
            let dlong = mass * ax * h / (2.0 * l);
            let lat = |wheel: f64| 2.0 * wheel * (ay / g) * h / track;
            let max = (front + dlong).max(front + lat(front)).max(rear + lat(rear));
            let min = (rear - dlong).min(front - lat(front)).min(rear - lat(rear)).max(0.0);
            Some((min, max))
        }
        _ => {
            warnings.push(
                "the vehicle has no cg_height or track: the load range in manoeuvres is not estimated".into(),
            );
            None
        }
    };
    if let (Some((lo, hi)), Some((fmin, fmax))) = (expected, tire.ranges.load) {
        if hi > fmax {
            warnings.push(format!(
                "braking or cornering at the friction limit loads a wheel to {} N, above the file's FZMAX = {} N: forces there are clamped to FZMAX's",
                fmt_num(hi),
                fmt_num(fmax)
            ));
        }
        if lo < fmin {
            warnings.push(format!(
                "braking or cornering at the friction limit unloads a wheel to {} N, below the file's FZMIN = {} N: forces there are scaled down from FZMIN's",
                fmt_num(lo),
                fmt_num(fmin)
            ));
        }
    }
    let report = CheckReport {
        tire: file.display().to_string(),
        vehicle: vehicle.name.clone(),
        nominal_load_n: fz0,
        static_load_front_n: front,
        static_load_rear_n: rear,
        load_ratio_front: front / fz0,
        load_ratio_rear: rear / fz0,
        effective_rolling_radius_m: re,
        vehicle_wheel_radius_m: vehicle.wheel_radius,
        expected_load_min_n: expected.map(|e| e.0),
        expected_load_max_n: expected.map(|e| e.1),
        file_load_min_n: tire.ranges.load.map(|r| r.0),
        file_load_max_n: tire.ranges.load.map(|r| r.1),
    };
    if json {
        return print_json_warned(&report, &warnings);
    }
    let mut t = Table::new(format!("Tire {} on vehicle {}", report.tire, report.vehicle));
    t.num("nominal load FNOMIN", fz0, "N")
        .num("static load per front wheel", front, "N")
        .num("  ratio to FNOMIN", front / fz0, "")
        .num("static load per rear wheel", rear, "N")
        .num("  ratio to FNOMIN", rear / fz0, "");
    match re {
        Some(r) => t.num("effective rolling radius at the heavier static load", r, "m"),
        None => {
            t.num("unloaded radius (no VERTICAL_STIFFNESS for the rolling radius)", tire.unloaded_radius, "m")
        }
    };
    if let Some(rw) = vehicle.wheel_radius {
        t.num("vehicle wheel_radius", rw, "m");
    }
    if let Some((lo, hi)) = expected {
        t.num("lightest wheel, braking or cornering at μ (≤ 1 g)", lo, "N").num(
            "heaviest wheel, braking or cornering at μ (≤ 1 g)",
            hi,
            "N",
        );
    }
    if let Some((lo, hi)) = tire.ranges.load {
        t.num("file's FZMIN", lo, "N").num("file's FZMAX", hi, "N");
    }
    if warnings.is_empty() {
        t.note("the tire fits the vehicle: nominal load, radius and load range agree");
    }
    t.warnings(&warnings);
    print(&t.render())
}
