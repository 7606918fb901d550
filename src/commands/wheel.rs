//! `vdyn wheel`: a wheel or rolling body, rolling without slip or sliding.

use super::limits::friction_coefficient;
use super::sink::Sink;
use super::statics_common::{Explain, q};
use crate::args::{
    Angle, Force, GravityArg, Inertia, Length, Mass, Ratio, Time, Torque, within_quarter_turn,
};
use crate::output::{Table, fmt_num};
use anyhow::{Result, bail};
use clap::{Args, ValueEnum};
use vdyn::UnitContext;
use vdyn::statics::{RollingBody, Shape, WheelSolution, roll};

/// Standard shapes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ShapeArg {
    /// Solid disk or cylinder, J = m R²/2.
    Disk,
    /// Thin ring, J = m R².
    Ring,
    /// Solid sphere, J = 2 m R²/5.
    Sphere,
    /// Thin spherical shell, J = 2 m R²/3.
    Shell,
}

/// The long `--help` text (set on the subcommand in `main`, where clap reads it).
pub const LONG_ABOUT: &str = "A wheel or rolling body on a rough surface or incline (lecture examples: \
wheel pulled at the rim, wheel rolling down an incline, sliding wheel x > Rθ, rolling resistance).

Axes: +x along the surface and down the slope; spin θ positive in the rolling sense (x = Rθ when \
rolling). Equations:  m ẍ = W sin α + P + F;  N = W cos α;  J θ̈ = P (H − R) − F R + T, with \
rolling ẍ = R θ̈ if |F| ≤ μs N, else sliding with F = ∓μk N opposing the slip.

The pull P (--force) acts parallel to the surface at height H (--force-height) above the contact \
(H = R: at the axle, the default; H = 2R: top of the rim): on level ground it is the horizontal \
pull; on an incline it acts along the slope, not horizontally. Friction is signed along +x. Without \
--mu-s rolling is assumed and the friction it needs is reported (required_mu). With \
--rolling-resistance-length a (the lecture's coefficient of rolling resistance, a length): \
P ≈ N a / r and T = N a; this holds only for a ≪ r, so a ≥ R is refused and a > 0.1 R is \
flagged in `warnings`.

With μs the inclines in [0°, 90°) on which the body rolls without slip are reported as a band, \
min_incline_no_slip_deg to max_incline_no_slip_deg: rolling needs |F₀ − κ W sin α| ≤ μs W cos α \
with κ = (J/R²)/(m + J/R²) and F₀ = m (P H/R + T/R)/(m + J/R²) − P, so a drive or brake torque \
lifts the lower edge off 0° (both are null when no incline lets it roll).";

/// Arguments of `vdyn wheel`.
#[derive(Debug, Args)]
pub struct WheelArgs {
    /// Mass m.
    #[arg(long, conflicts_with = "weight", value_parser = Mass::positive())]
    mass: Option<Mass>,
    /// Weight W = m g.
    #[arg(long, value_parser = Force::positive())]
    weight: Option<Force>,
    /// Rolling radius R.
    #[arg(long, value_parser = Length::positive())]
    radius: Length,
    /// Shape, fixing J (default disk unless --inertia or --gyration-radius).
    #[arg(long, value_enum, conflicts_with_all = ["inertia", "gyration_radius"])]
    shape: Option<ShapeArg>,
    /// Spin inertia J about the axle.
    #[arg(long, conflicts_with = "gyration_radius", value_parser = Inertia::positive())]
    inertia: Option<Inertia>,
    /// Radius of gyration k, J = m k².
    #[arg(long, value_parser = Length::positive())]
    gyration_radius: Option<Length>,
    /// Incline α (the body rolls down it; +x is down the slope).
    #[arg(long, default_value = "0", value_parser = Angle::checked(within_quarter_turn))]
    incline: Angle,
    /// Pull P parallel to the surface (+ along +x): on level ground the horizontal pull; on an
    /// incline it acts along the slope.
    #[arg(long, default_value = "0")]
    force: Force,
    /// Height H of the pull above the contact (default: R, the axle; 2R is the top of the rim).
    #[arg(long, value_parser = Length::checked(above_the_contact))]
    force_height: Option<Length>,
    /// Torque about the axle (+ in the rolling sense, e.g. a drive torque).
    #[arg(long, default_value = "0")]
    torque: Torque,
    /// Static friction coefficient μs (the slip threshold; default μk).
    #[arg(long, value_parser = Ratio::checked(friction_coefficient))]
    mu_s: Option<Ratio>,
    /// Kinetic friction coefficient μk (default μs); alone, it is also the slip threshold, as in the
    /// lecture's (1/3) tan α < μk.
    #[arg(long, value_parser = Ratio::checked(friction_coefficient))]
    mu_k: Option<Ratio>,
    /// Coefficient of rolling resistance a (a length).
    #[arg(long, value_parser = Length::checked(rolling_resistance_length))]
    rolling_resistance_length: Option<Length>,
    /// Time from rest at which x and Rθ are reported.
    #[arg(long, default_value = "1s", value_parser = Time::checked(positive_time))]
    time: Time,
    #[command(flatten)]
    gravity: GravityArg,
    /// Print the equations with the numbers substituted, step by step.
    #[arg(long)]
    explain: bool,
    #[command(flatten)]
    diagram: super::diagram::DiagramArg,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

/// A height of the pull ≥ 0 above the contact.
fn above_the_contact(q: &Length) -> Result<(), String> {
    if q.si() < 0.0 {
        return Err(format!("{}: {} m is below the contact; expected a height ≥ 0", q.option(), q.si()));
    }
    Ok(())
}

/// A rolling-resistance length ≥ 0 (its bound by the radius is checked with the radius).
fn rolling_resistance_length(q: &Length) -> Result<(), String> {
    if q.si() < 0.0 { Err(format!("{}: `{}` must be ≥ 0", q.option(), q.text())) } else { Ok(()) }
}

/// A time > 0 (`--time must be > 0 (got `-1s`)`).
fn positive_time(q: &Time) -> Result<(), String> {
    if q.si() > 0.0 { Ok(()) } else { Err(format!("{} must be > 0 (got `{}`)", q.option(), q.text())) }
}

/// Builds the rolling body from the arguments.
fn body(a: &WheelArgs, units: &UnitContext) -> Result<RollingBody> {
    let g = units.gravity;
    let mass = match (&a.mass, &a.weight) {
        (Some(m), _) => m.si(),
        (None, Some(w)) => w.si() / g,
        (None, None) => bail!("give --mass or --weight"),
    };
    let radius = a.radius.si();
    let inertia = match (&a.inertia, &a.gyration_radius, a.shape) {
        (Some(j), _, _) => j.si(),
        (_, Some(k), _) => mass * k.si() * k.si(),
        (_, _, s) => {
            let shape = match s.unwrap_or(ShapeArg::Disk) {
                ShapeArg::Disk => Shape::Disk,
                ShapeArg::Ring => Shape::Ring,
                ShapeArg::Sphere => Shape::Sphere,
                ShapeArg::Shell => Shape::Shell,
            };
            shape.inertia_factor() * mass * radius * radius
        }
    };
    let mu_s = a.mu_s.as_ref().map(Ratio::si);
    let mu_k = a.mu_k.as_ref().map(Ratio::si);
    if let (Some(s), Some(k)) = (mu_s, mu_k)
        && k > s
    {
        bail!("--mu-k: {k} exceeds --mu-s {s}; kinetic friction should not exceed static friction");
    }
    let rr = match &a.rolling_resistance_length {
        Some(l) if l.si() >= radius => bail!(
            "{}: `{}` ({} m) is not smaller than the radius {} m; P ≈ N a / r holds only for a ≪ r",
            l.option(),
            l.text(),
            fmt_num(l.si()),
            fmt_num(radius)
        ),
        Some(l) => Some(l.si()),
        None => None,
    };
    Ok(RollingBody {
        mass,
        gravity: g,
        radius,
        inertia,
        incline: a.incline.si(),
        pull: a.force.si(),
        pull_height: a.force_height.as_ref().map_or(radius, Length::si),
        torque: a.torque.si(),
        mu_s,
        mu_k,
        rolling_resistance_length: rr,
        time: a.time.si(),
    })
}

/// How the centre's travel x compares with the arc rolled off Rθ when the contact slips: the sign
/// of x − Rθ tells skidding (the centre outruns the spin) from wheelspin (the spin outruns it).
fn slip_words(s: &WheelSolution) -> &'static str {
    let d = s.x_m - s.r_theta_m;
    if d > 0.0 {
        "x > Rθ: skidding (the centre travels farther than the wheel rolls)"
    } else if d < 0.0 {
        "x < Rθ: wheelspin (the wheel spins faster than it rolls)"
    } else {
        "x = Rθ"
    }
}

/// The worked solution for a rolling body.
pub fn explain_wheel(e: &mut Explain, b: &RollingBody, s: &WheelSolution) {
    let w = b.mass * b.gravity;
    let r = b.radius;
    e.line(format!(
        "m = {}, W = m g = {}, R = {}, J = {} (J/(m R²) = {})",
        q(b.mass, "kg"),
        q(w, "N"),
        q(r, "m"),
        q(b.inertia, "kg·m²"),
        fmt_num(b.inertia / (b.mass * r * r))
    ));
    e.line(format!(
        "incline α = {}, pull P = {} at H = {} above the contact, torque T = {}",
        q(b.incline.to_degrees(), "deg"),
        q(b.pull, "N"),
        q(b.pull_height, "m"),
        q(b.torque, "N·m")
    ));
    e.line("Equations of motion (lecture: ṗx, ṗz, ḣy; +x down the slope, F friction along +x):");
    e.line(format!(
        "  m ẍ = W sin α + P + F:      {} · ẍ = {} + {} + F",
        q(b.mass, "kg"),
        q(w * b.incline.sin(), "N"),
        q(b.pull, "N")
    ));
    e.line(format!("  0 = N − W cos α:           N = {}", q(s.normal_n, "N")));
    e.line(format!(
        "  J θ̈ = P (H − R) − F R + T:  {} · θ̈ = {} − {} · F + {}",
        q(b.inertia, "kg·m²"),
        q(b.pull * (b.pull_height - r), "N·m"),
        q(r, "m"),
        q(b.torque, "N·m")
    ));
    e.line("Assume rolling without slip, ẍ = R θ̈ (x = Rθ):");
    e.line(format!(
        "  ẍ = (W sin α + P H/R + T/R) / (m + J/R²) = ({} + {} + {}) / {} = {}",
        q(w * b.incline.sin(), "N"),
        q(b.pull * b.pull_height / r, "N"),
        q(b.torque / r, "N"),
        q(b.mass + b.inertia / (r * r), "kg"),
        q(
            (w * b.incline.sin() + b.pull * b.pull_height / r + b.torque / r)
                / (b.mass + b.inertia / (r * r)),
            "m/s²"
        )
    ));
    e.line(format!(
        "  F = m ẍ − W sin α − P = {}; needs μ ≥ |F|/N = {}",
        q(s.rolling_friction_n, "N"),
        fmt_num(s.required_mu)
    ));
    match b.mu_s.or(b.mu_k) {
        None => {
            e.line("  No μs given: rolling assumed.");
        }
        Some(mu) if s.rolls_without_slip => {
            e.line(format!(
                "  |F|/N = {} ≤ μs = {}: the contact holds, it rolls.",
                fmt_num(s.required_mu),
                fmt_num(mu)
            ));
        }
        Some(mu) => {
            let mk = b.mu_k.unwrap_or(mu);
            e.line(format!(
                "  |F|/N = {} > μs = {}: it slides. Kinetic friction opposes the slip: F = {}μk N = {} (μk = {})",
                fmt_num(s.required_mu),
                fmt_num(mu),
                if s.friction_n < 0.0 { "−" } else { "+" },
                q(s.friction_n, "N"),
                fmt_num(mk)
            ));
            e.line(format!("  ẍ = (W sin α + P + F)/m = {}", q(s.accel_mps2, "m/s²")));
            e.line(format!("  θ̈ = (P (H − R) − F R + T)/J = {}", q(s.angular_accel_radps2, "rad/s²")));
            e.line(format!(
                "  after t = {}: x = {} vs Rθ = {} ({})",
                q(s.time_s, "s"),
                q(s.x_m, "m"),
                q(s.r_theta_m, "m"),
                slip_words(s)
            ));
        }
    }
    if let Some(mu) = b.mu_s.or(b.mu_k) {
        let band = match (s.min_incline_no_slip_deg, s.max_incline_no_slip_deg) {
            (Some(lo), Some(hi)) => format!("{} ≤ α ≤ {}", q(lo, "deg"), q(hi, "deg")),
            _ => "no incline in [0°, 90°)".to_string(),
        };
        if b.pull == 0.0 && b.torque == 0.0 {
            e.line(format!(
                "No-slip incline: tan α ≤ μs (J + m R²)/J = {} × {} ⇒ {band}",
                fmt_num(mu),
                fmt_num((b.inertia + b.mass * r * r) / b.inertia),
            ));
        } else {
            e.line(
                "No-slip inclines with this pull and torque: |F₀ − κ W sin α| ≤ μs W cos α, κ = (J/R²)/(m + J/R²), F₀ = m (P H/R + T/R)/(m + J/R²) − P",
            );
            e.line(format!("  ⇒ {band}"));
        }
    }
    if let (Some(a), Some(p), Some(t)) =
        (b.rolling_resistance_length, s.rolling_resistance_force_n, s.rolling_resistance_torque_nm)
    {
        e.line(format!(
            "Rolling resistance (W a = P r cos θ ≈ P r): P ≈ N a / r = {} × {} / {} = {}; T = N a = {}",
            q(s.normal_n, "N"),
            q(a, "m"),
            q(r, "m"),
            q(p, "N"),
            q(t, "N·m")
        ));
    }
}

/// Runs `vdyn wheel`.
pub fn run(a: &WheelArgs) -> Result<()> {
    evaluate(a, &mut Sink::Terminal)
}

/// Computes `vdyn wheel`, its table or JSON and its diagram going to `sink`.
pub fn evaluate(a: &WheelArgs, sink: &mut Sink) -> Result<()> {
    let b = body(a, &a.gravity.units())?;
    let s = roll(&b)?;
    sink.diagram(&a.diagram, || vdyn_viz::diagram::wheel_diagram(&b, &s))?;
    let explain = a.explain.then(|| {
        let mut e = Explain::default();
        explain_wheel(&mut e, &b, &s);
        e
    });
    let mut t = Table::new(if s.rolls_without_slip {
        "Rolling body — rolls without slip"
    } else {
        "Rolling body — SLIDES (kinetic friction)"
    });
    t.text("rolls without slip", if s.rolls_without_slip { "yes" } else { "no" })
        .num("centre acceleration", s.accel_mps2, "m/s^2")
        .num("angular acceleration", s.angular_accel_radps2, "rad/s^2")
        .num("R × angular acceleration", s.r_angular_accel_mps2, "m/s^2")
        .num("friction F (+ along +x)", s.friction_n, "N")
        .num("normal load N", s.normal_n, "N")
        .num("μ needed to roll", s.required_mu, "");
    match (s.min_incline_no_slip_deg, s.max_incline_no_slip_deg) {
        (Some(lo), Some(hi)) => {
            t.num("gentlest incline without slip", lo, "deg").num("steepest incline without slip", hi, "deg");
        }
        _ => {
            t.text(
                "inclines without slip",
                if b.mu_s.or(b.mu_k).is_some() {
                    "none (slips on every incline from 0° to 90°)"
                } else {
                    "give --mu-s"
                },
            );
        }
    }
    t.num(format!("x after {} s", fmt_num(s.time_s)), s.x_m, "m").num(
        format!("R θ after {} s", fmt_num(s.time_s)),
        s.r_theta_m,
        "m",
    );
    if let (Some(p), Some(tq)) = (s.rolling_resistance_force_n, s.rolling_resistance_torque_nm) {
        t.num("rolling resistance force P ≈ N a/r", p, "N").num(
            "rolling resistance torque T = N a",
            tq,
            "N·m",
        );
    }
    let mut warnings: Vec<String> = s.warnings.iter().map(ToString::to_string).collect();
    if !s.rolls_without_slip {
        warnings.push(format!(
            "SLIP: rolling needs μ = {}, more than μs allows; the kinetic (sliding) answer is shown: {}",
            fmt_num(s.required_mu),
            slip_words(&s)
        ));
    }
    t.warnings(&warnings);
    sink.emit(a.json, &s, explain.as_ref(), t.render(), &warnings)
}
