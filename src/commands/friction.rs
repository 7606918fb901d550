//! `vdyn friction`: a block pulled on a rough floor or incline (Coulomb friction).

use super::sink::Sink;
use super::statics_common::{Explain, q};
use crate::args::{Angle, Force, GravityArg, Mass, Ratio, within_quarter_turn};
use crate::output::{Table, fmt_num};
use anyhow::{Result, bail};
use clap::Args;
use vdyn::statics::{BlockState, FrictionBlock, FrictionResult, SlideDirection, pull_block};

/// The long `--help` text (set on the subcommand in `main`, where clap reads it).
pub const LONG_ABOUT: &str = "A block of weight W pulled by P on a rough floor or incline (lecture \
\"Sliding and Rolling Friction\"). +x runs along the floor, up the slope on an incline θ; the pull \
is signed along x and tilted by φ (--pull-angle) away from the floor: above the horizontal, or above \
the slope on an incline (negative presses the block down). N = W cos θ − |P| sin φ and the drive \
T = P cos φ − W sin θ: static while |T| < μs N (F = −T), impending at |T| = μs N, sliding beyond (up \
or down the slope, in the sense of T) with F = −sgn(T) μk N and a = (T + F)/m. When N ≤ 0 the pull \
lifts the block off the floor: that is flagged and no load is printed. Friction is signed along +x.";

/// Arguments of `vdyn friction`.
#[derive(Debug, Args)]
pub struct FrictionArgs {
    /// Weight W (or a mass with --mass).
    #[arg(long, conflicts_with = "mass", value_parser = Force::positive())]
    weight: Option<Force>,
    /// Mass m.
    #[arg(long, value_parser = Mass::positive())]
    mass: Option<Mass>,
    /// Pull P (+ along +x, up the slope on an incline).
    #[arg(long)]
    pull: Force,
    /// Angle φ of the pull above the horizontal (above the slope on an incline; negative pushes
    /// the block into the floor), e.g. `30deg`.
    #[arg(long, default_value = "0", value_parser = Angle::checked(within_quarter_turn))]
    pull_angle: Angle,
    /// Incline θ, 0 ≤ θ < 90° (`10deg`, `6%`); +x points up the slope.
    #[arg(long, default_value = "0", value_parser = Angle::checked(incline_range))]
    incline: Angle,
    /// Static friction coefficient μs.
    #[arg(long)]
    mu_s: Ratio,
    /// Kinetic friction coefficient μk (default μs).
    #[arg(long)]
    mu_k: Option<Ratio>,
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

/// An incline in [0°, 90°): the message names the option, the value and the range.
fn incline_range(q: &Angle) -> Result<(), String> {
    let a = q.si();
    if (0.0..std::f64::consts::FRAC_PI_2).contains(&a) {
        return Ok(());
    }
    Err(format!(
        "{}: `{}` = {} deg is outside 0 deg..90 deg (90 excluded; +x points up the slope, so give the pull's sign, not a negative incline)",
        q.option(),
        q.text(),
        fmt_num(a.to_degrees())
    ))
}

/// The sense of a slide in words.
fn sense(d: SlideDirection) -> &'static str {
    match d {
        SlideDirection::PlusX => "+x",
        SlideDirection::MinusX => "-x",
        SlideDirection::UpSlope => "up the slope",
        SlideDirection::DownSlope => "down the slope",
    }
}

/// The worked solution of a block.
pub fn explain_block(e: &mut Explain, b: &FrictionBlock, r: &FrictionResult) {
    e.line(format!(
        "W = {}, m = W/g = {}, P = {} at φ = {}, incline θ = {}",
        q(b.weight, "N"),
        q(b.weight / b.gravity, "kg"),
        q(b.pull, "N"),
        q(b.pull_angle.to_degrees(), "deg"),
        q(b.incline.to_degrees(), "deg")
    ));
    match r.normal_n {
        Some(n) => e.line(format!("ΣFz = 0: N = W cos θ - |P| sin φ = {}", q(n, "N"))),
        None => e.line(format!(
            "ΣFz = 0: N = W cos θ - |P| sin φ, with W cos θ = {} and |P| sin φ = {}: N ≤ 0",
            q(b.weight * b.incline.cos(), "N"),
            q(b.pull.abs() * b.pull_angle.sin(), "N")
        )),
    };
    e.line(format!("Drive along the floor T = P cos φ - W sin θ = {}", q(r.drive_n, "N")));
    let (Some(n), Some(fs), Some(f), Some(a)) =
        (r.normal_n, r.max_static_friction_n, r.friction_n, r.accel_mps2)
    else {
        e.line(format!(
            "N ≤ 0: the pull lifts the block off the floor (from |P| = W cos θ / sin φ = {}); no contact, no friction",
            r.lift_off_pull_n.map_or_else(|| "-".to_string(), |p| q(p, "N"))
        ));
        return;
    };
    e.line(format!(
        "Limiting static friction F_s = μs N = {} × {} = {}",
        fmt_num(b.mu_s),
        q(n, "N"),
        q(fs, "N")
    ));
    match r.state {
        BlockState::Static => e.line(format!(
            "|P| = {}, |T| = {} < F_s: static equilibrium, ΣFx = 0 ⇒ F = -T = {}, a = 0",
            q(b.pull.abs(), "N"),
            q(r.drive_n.abs(), "N"),
            q(f, "N")
        )),
        BlockState::Impending => e.line(format!(
            "|P| = {}, |T| = F_s = {}: slip impending, F = -T = {}, a = 0",
            q(b.pull.abs(), "N"),
            q(r.drive_n.abs(), "N"),
            q(f, "N")
        )),
        _ => e.line(format!(
            "|P| = {}, |T| = {} > F_s: it slides {}; F = -sgn(T) μk N = {}; ΣFx = m a ⇒ a = (T + F)/m = {}",
            q(b.pull.abs(), "N"),
            q(r.drive_n.abs(), "N"),
            r.direction.map_or("", sense),
            q(f, "N"),
            q(a, "m/s²")
        )),
    };
}

/// Runs `vdyn friction`.
pub fn run(a: &FrictionArgs) -> Result<()> {
    evaluate(a, &mut Sink::Terminal)
}

/// Computes `vdyn friction`, its table or JSON and its diagram going to `sink`.
pub fn evaluate(a: &FrictionArgs, sink: &mut Sink) -> Result<()> {
    let g = a.gravity.units().gravity;
    let weight = match (&a.weight, &a.mass) {
        (Some(w), _) => w.si(),
        (None, Some(m)) => m.si() * g,
        (None, None) => bail!("give --weight or --mass"),
    };
    let mu_s = a.mu_s.si();
    let mu_k = a.mu_k.as_ref().map_or(mu_s, Ratio::si);
    if mu_s < 0.0 || mu_k < 0.0 {
        bail!("--mu-s/--mu-k: friction coefficients must be ≥ 0");
    }
    if mu_k > mu_s {
        bail!("--mu-k: {mu_k} exceeds --mu-s {mu_s}; kinetic friction should not exceed static friction");
    }
    let b = FrictionBlock {
        weight,
        gravity: g,
        pull: a.pull.si(),
        mu_s,
        mu_k,
        pull_angle: a.pull_angle.si(),
        incline: a.incline.si(),
    };
    let r = pull_block(&b)?;
    sink.diagram(&a.diagram, || vdyn_viz::diagram::friction_diagram(&b, &r))?;
    let explain = a.explain.then(|| {
        let mut e = Explain::default();
        explain_block(&mut e, &b, &r);
        e
    });
    let state = match (r.state, r.direction) {
        (BlockState::Static, _) => "static".to_string(),
        (BlockState::Impending, Some(d)) => format!("impending ({})", sense(d)),
        (BlockState::Impending, None) => "impending".to_string(),
        (BlockState::Sliding, d) => format!("sliding ({})", d.map_or("", sense)),
        (BlockState::LiftsOff, _) => "lifts off the floor".to_string(),
    };
    let title = if b.incline > 0.0 { "Block on a rough incline" } else { "Block on a rough floor" };
    let mut t = Table::new(title);
    t.text("state", &state);
    match (r.friction_n, r.normal_n, r.accel_mps2, r.max_static_friction_n) {
        (Some(f), Some(n), Some(acc), Some(fs)) => {
            t.num("friction F (+ along +x)", f, "N")
                .num("normal load N", n, "N")
                .num("acceleration (+ along +x)", acc, "m/s^2")
                .num("limiting static friction μs N", fs, "N");
        }
        _ => {
            t.text("normal load N", "lifts off (N ≤ 0)");
        }
    }
    t.num("drive along the floor T", r.drive_n, "N");
    if let Some(p) = r.lift_off_pull_n {
        t.num("pull that lifts it off", p, "N");
    }
    let mut warnings = Vec::new();
    match r.state {
        BlockState::Sliding => warnings.push(format!(
            "SLIDING {}: the drive {} N exceeds the friction available μs N = {} N; the block accelerates at {} m/s²",
            r.direction.map_or("", sense),
            fmt_num(r.drive_n.abs()),
            fmt_num(r.max_static_friction_n.unwrap_or(0.0)),
            fmt_num(r.accel_mps2.unwrap_or(0.0))
        )),
        BlockState::LiftsOff => warnings.push(format!(
            "LIFT-OFF: the pull's normal part |P| sin φ = {} N exceeds W cos θ = {} N; the block leaves the floor (no normal load, no friction)",
            fmt_num(b.pull.abs() * b.pull_angle.sin()),
            fmt_num(b.weight * b.incline.cos())
        )),
        _ => {}
    }
    t.warnings(&warnings);
    sink.emit(a.json, &r, explain.as_ref(), t.render(), &warnings)
}
