//! `vdyn loads`: dynamic axle loads (lecture "Computing Dynamic Axle Loads", Gillespie eq. 2-3,
//! 2-4), or static loads on each of three or more wheels.

use super::sink::Sink;
use super::statics_common::{Explain, explain_planar, q};
use crate::args::{
    Acceleration, Angle, Force, GravityArg, Length, Vector, VehicleArgs, dim, read_vehicle,
    within_quarter_turn,
};
use crate::output::{Table, fmt_num};
use anyhow::{Result, bail};
use clap::Args;
use vdyn::UnitContext;
use vdyn::statics::{AxleLoadCase, Grade, LoadLaw, WheelLoadCase, axle_loads, wheel_loads};

/// The long `--help` text (set on the subcommand in `main`, where clap reads it).
pub const LONG_ABOUT: &str = "Axle loads of a two-axle vehicle under arbitrary conditions (lecture \
\"Computing Dynamic Axle Loads\"; Gillespie eq. 2-3, 2-4), solved as the quasi-static rigid body \
on two contacts:

  W_f = (W c cos θ − R_hx h_h − R_hz d_h − (W/g) a_x h − D_A h_a − W h sin θ) / L
  W_r = (W b cos θ + R_hx h_h + R_hz (d_h + L) + (W/g) a_x h + D_A h_a + W h sin θ) / L

b = --cg-to-front (front axle to CG), c = --cg-to-rear, L = b + c, h = --cg-height.
Signs: grade θ uphill positive (`%` is rise/run, exact trig unless --small-angle); a_x forward \
positive, braking negative; drag D_A and hitch pull R_hx positive rearward; R_hz positive \
downward on the hitch, which is d_h behind the rear axle at height h_h.

With --wheel x,y three or more times (wheel contact positions from the CG, SAE axes: x forward, y \
right): the load on each wheel, in the order given, on the --grade with --ax, a lateral \
acceleration --ay (+ right, as turning right) and --drag at --drag-height, from the 3-D balance \
about the contact plane (h = CG height, from --cg-height or the vehicle):

  Σ N = W cos θ,   Σ N x = −h (W sin θ + m a_x) − h_a D_A,   Σ N y = −h m a_y

Three wheels are statically determinate (the lecture's three-wheeler). Four or more are not: vdyn \
ASSUMES a rigid body on supports of equal stiffness, so the loads are linear in position \
(N = α + β x + γ y); for a symmetric rectangle this reproduces the two-axle loads split left and \
right, with m a_y h / t moved to the outer wheels, half on each axle (t = track). The resultant \
(resultant_x_m, resultant_y_m) is where the line of action of weight, inertia and drag meets the \
ground. Hitch loads do not apply with --wheel.

Lift-off: the ground can only push. For two axles and for three wheels a load that would be \
negative means no quasi-static answer exists: the loads are not printed (JSON null, table \
\"lifts off\"), the vehicle pitches or tips over, and for two axles the acceleration \
(lift_off_accel_g) or grade (lift_off_grade_deg) at which the lift-off begins is given. For four \
or more wheels (equal-stiffness law, stated as `law`) a wheel whose load would be negative carries \
zero and the loads are solved again on the rest; only when the resultant leaves the support \
polygon of the wheels are all loads null and the body tips (`tips`), and the longitudinal or \
lateral acceleration (tip_accel_g, tip_lateral_accel_g) or grade (tip_grade_deg) at which the \
tipping begins is given.

--diagram FILE.svg|FILE.png: for two axles the free-body diagram from the side (W resolved on the \
grade, W_f, W_r, F_x, (W/g)·a_x, D_A, R_hx, R_hz, the dimensions); with --wheel the contacts seen \
from above with the support polygon, each load as a circle whose area is to scale, the CG, the \
resultant, lifted wheels, and the tipping edge when the body tips.";

/// Arguments of `vdyn loads`.
#[derive(Debug, Args)]
pub struct LoadsArgs {
    #[command(flatten)]
    vehicle: VehicleArgs,
    /// Road grade θ, uphill positive (`6%` = rise/run 0.06, `-10deg`).
    #[arg(long, default_value = "0", value_parser = Angle::checked(within_quarter_turn))]
    grade: Angle,
    /// Use the lecture's small-angle approximation sin θ ≈ θ, cos θ ≈ 1.
    #[arg(long)]
    small_angle: bool,
    /// Longitudinal acceleration a_x (+ forward, − braking), e.g. `-0.5g`.
    #[arg(long, default_value = "0")]
    ax: Acceleration,
    /// Lateral acceleration a_y (SAE: + right, as turning right), e.g. `0.4g`; with --wheel only.
    #[arg(long, default_value = "0")]
    ay: Acceleration,
    /// Aerodynamic drag D_A (+ rearward).
    #[arg(long, default_value = "0")]
    drag: Force,
    /// Height h_a of the drag's line of action above the ground.
    #[arg(long)]
    drag_height: Option<Length>,
    /// Hitch longitudinal load R_hx (+ rearward on the vehicle, as a towed trailer pulls).
    #[arg(long, default_value = "0")]
    hitch_x: Force,
    /// Hitch vertical load R_hz (+ downward on the vehicle).
    #[arg(long, default_value = "0")]
    hitch_z: Force,
    /// Hitch height h_h above the ground.
    #[arg(long)]
    hitch_height: Option<Length>,
    /// Hitch distance d_h behind the rear axle.
    #[arg(long)]
    hitch_behind_rear: Option<Length>,
    /// A wheel contact `x,y` from the CG (SAE: x forward, y right); three or more times. Four or
    /// more: loads assume a rigid body on equal-stiffness supports.
    #[arg(long = "wheel", value_name = "X,Y", action = clap::ArgAction::Append)]
    wheels: Vec<Vector<dim::Length, 2>>,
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

/// The mass and CG height from the flags or the vehicle, without needing the axle geometry.
fn mass_and_height(v: &VehicleArgs, units: &UnitContext) -> Result<(f64, Option<f64>)> {
    let vehicle = v.vehicle.as_deref().map(|spec| read_vehicle(spec, units)).transpose()?;
    let height = v.cg_height.as_ref().map(Length::si).or_else(|| vehicle.as_ref().and_then(|v| v.cg_height));
    match v.mass_flag(units).or_else(|| vehicle.as_ref().and_then(|v| v.mass)) {
        Some(m) => Ok((m, height)),
        None => bail!("no mass: give --mass or --weight (or a --vehicle whose file has `mass`)"),
    }
}

/// Refuses the hitch options with --wheel: the wheel loads take no trailer, so a hitch load given
/// with them would be silently ignored.
fn reject_hitch_options(a: &LoadsArgs) -> Result<()> {
    let why = "hitch loads do not apply with --wheel (the two-axle `loads` takes them)";
    for (opt, text, sign) in
        [("--hitch-x", a.hitch_x.text(), a.hitch_x.sign()), ("--hitch-z", a.hitch_z.text(), a.hitch_z.sign())]
    {
        if sign != 0.0 {
            bail!("{opt} `{text}`: {why}");
        }
    }
    if let Some(len) = [&a.hitch_height, &a.hitch_behind_rear].into_iter().flatten().next() {
        bail!("{} `{}`: {why}", len.option(), len.text());
    }
    Ok(())
}

fn run_wheels(a: &LoadsArgs, units: &UnitContext, sink: &mut Sink) -> Result<()> {
    reject_hitch_options(a)?;
    if a.wheels.len() < 3 {
        bail!(
            "--wheel: give three or more wheel positions (got {}); for two axles omit --wheel",
            a.wheels.len()
        );
    }
    let (mass, height) = mass_and_height(&a.vehicle, units)?;
    let w = mass * units.gravity;
    let angle = a.grade.si();
    let grade = if a.small_angle { Grade::small_angle(angle) } else { Grade::exact(angle) };
    let accel = a.ax.si_with(units)?;
    let lateral_accel = a.ay.si_with(units)?;
    let drag = a.drag.si();
    let needs_h = accel != 0.0 || lateral_accel != 0.0 || angle != 0.0 || drag != 0.0;
    let cg_height = match height {
        Some(h) => h,
        None if !needs_h => 0.0,
        None => bail!(
            "no CG height: give --cg-height (or a --vehicle whose file has `cg_height`); needed with --grade, --ax, --ay or --drag"
        ),
    };
    let drag_height = match &a.drag_height {
        Some(l) => l.si(),
        None if drag != 0.0 => bail!("--drag-height: required when --drag is non-zero"),
        None => 0.0,
    };
    let positions: Vec<(f64, f64)> = a.wheels.iter().map(|v| v.si()).map(|[x, y]| (x, y)).collect();
    let case = WheelLoadCase {
        mass,
        gravity: units.gravity,
        positions,
        cg_height,
        grade,
        accel,
        lateral_accel,
        drag,
        drag_height,
    };
    let r = wheel_loads(&case)?;
    sink.diagram(&a.diagram, || vdyn_viz::diagram::wheel_loads_diagram(&case, &r))?;
    let pos = &case.positions;
    let (total, sum_nx, sum_ny) = case.moments();
    let explain = a.explain.then(|| {
        let mut e = Explain::default();
        e.line(format!("W = m g = {} × {} = {}", q(mass, "kg"), q(units.gravity, "m/s²"), q(w, "N")));
        e.line("Equilibrium about the contact plane below the CG (SAE: x forward, y right, z down; h = CG height):");
        e.line("  ΣFz = 0:  Σ Nᵢ = W cos θ");
        e.line("  ΣTy = 0:  Σ Nᵢ xᵢ = −h (W sin θ + m aₓ) − h_a D_A");
        e.line("  ΣTx = 0:  Σ Nᵢ yᵢ = −h m a_y");
        e.line(format!(
            "  Σ Nᵢ = {} × {} = {}",
            q(w, "N"),
            fmt_num(grade.cos),
            q(total, "N")
        ));
        e.line(format!(
            "  Σ Nᵢ xᵢ = −{} × ({} × {} + {} × {}) − {} × {} = {}",
            q(cg_height, "m"),
            q(w, "N"),
            fmt_num(grade.sin),
            q(mass, "kg"),
            q(accel, "m/s²"),
            q(drag_height, "m"),
            q(drag, "N"),
            q(sum_nx, "N·m")
        ));
        e.line(format!(
            "  Σ Nᵢ yᵢ = −{} × {} × {} = {}",
            q(cg_height, "m"),
            q(mass, "kg"),
            q(lateral_accel, "m/s²"),
            q(sum_ny, "N·m")
        ));
        e.line(format!(
            "Resultant in the contact plane: X = {}, Y = {} (the body stands while it lies in the support polygon)",
            q(r.resultant_x_m, "m"),
            q(r.resultant_y_m, "m")
        ));
        if pos.len() == 3 {
            e.line("Three wheels: three equations, three unknowns (statically determinate; the lecture's three-wheeler).");
        } else {
            e.line(format!(
                "{} wheels: statically indeterminate. Assumption: rigid body on equal-stiffness supports, Nᵢ = α + β xᵢ + γ yᵢ.",
                pos.len()
            ));
        }
        for (i, ((x, y), n)) in pos.iter().zip(&r.wheel_loads_n).enumerate() {
            let n = n.map_or("lifts off (no quasi-static load: the body tips)".to_string(), |n| q(n, "N"));
            e.line(format!("  wheel {}: x = {}, y = {} → N = {n}", i + 1, q(*x, "m"), q(*y, "m")));
        }
        if !r.tips {
            let n: Vec<f64> = r.wheel_loads_n.iter().map(|n| n.unwrap_or(0.0)).collect();
            let sum: f64 = n.iter().sum();
            let mx: f64 = n.iter().zip(pos).map(|(n, p)| n * p.0).sum();
            let my: f64 = n.iter().zip(pos).map(|(n, p)| n * p.1).sum();
            let tidy = |v: f64| if v.abs() < 1e-9 * w { 0.0 } else { v };
            e.line(format!("Check: Σ N = {}, Σ N x = {}, Σ N y = {}", q(sum, "N"), q(tidy(mx), "N·m"), q(tidy(my), "N·m")));
        }
        e
    });
    let mut t = Table::new(format!(
        "Wheel loads ({} wheels, {})",
        pos.len(),
        match r.law {
            LoadLaw::StaticallyDeterminate => "statically determinate",
            _ => "equal-stiffness law, unilateral supports",
        }
    ));
    for (i, ((x, y), n)) in pos.iter().zip(&r.wheel_loads_n).enumerate() {
        let label = format!("wheel {} at ({}, {}) m", i + 1, fmt_num(*x), fmt_num(*y));
        match n {
            Some(n) if r.lift_off.contains(&i) => t.num(format!("{label} (lifted off)"), *n, "N"),
            Some(n) => t.num(label, *n, "N"),
            None => t.text(label, "lifts off"),
        };
    }
    if !r.tips {
        t.num("total", r.wheel_loads_n.iter().flatten().sum::<f64>(), "N");
    }
    t.text(
        "law",
        match r.law {
            LoadLaw::StaticallyDeterminate => "statically determinate (three contacts)".to_string(),
            _ => "rigid body on equal-stiffness supports (N = α + β x + γ y on the loaded wheels, 0 on lifted ones)"
                .to_string(),
        },
    );
    t.text("resultant (X, Y)", format!("({}, {}) m", fmt_num(r.resultant_x_m), fmt_num(r.resultant_y_m)));
    if let (Some(a), Some(ag)) = (r.tip_accel_mps2, r.tip_accel_g) {
        t.text("tipping begins at a_x", format!("{} m/s² ({} g)", fmt_num(a), fmt_num(ag)));
    }
    if let (Some(a), Some(ag)) = (r.tip_lateral_accel_mps2, r.tip_lateral_accel_g) {
        t.text("tipping begins at a_y", format!("{} m/s² ({} g)", fmt_num(a), fmt_num(ag)));
    }
    if let Some(deg) = r.tip_grade_deg {
        t.text("tipping begins at grade", format!("{} deg", fmt_num(deg)));
    }
    t.num("tractive force needed", r.tractive_force_n, "N")
        .num("lateral force needed", r.lateral_force_n, "N")
        .num("weight W", r.weight_n, "N");
    let list = |v: &[usize]| v.iter().map(|i| (i + 1).to_string()).collect::<Vec<_>>().join(", ");
    let warnings: Vec<String> = if r.tips {
        let mut begins = Vec::new();
        if let (Some(a), Some(ag)) = (r.tip_accel_mps2, r.tip_accel_g) {
            begins.push(format!("a_x = {} m/s² ({} g)", fmt_num(a), fmt_num(ag)));
        }
        if let (Some(a), Some(ag)) = (r.tip_lateral_accel_mps2, r.tip_lateral_accel_g) {
            begins.push(format!("a_y = {} m/s² ({} g)", fmt_num(a), fmt_num(ag)));
        }
        if let Some(deg) = r.tip_grade_deg {
            begins.push(format!("a grade of {} deg", fmt_num(deg)));
        }
        let begins = if begins.is_empty() {
            String::new()
        } else {
            format!("; tipping begins at {} (each with the other conditions as given)", begins.join(", at "))
        };
        vec![format!(
            "LIFT-OFF: the resultant of weight, inertia and drag meets the ground at ({}, {}) m, outside the support polygon of the wheels ({} {} would need a negative load): the body tips over, no quasi-static loads exist{begins}",
            fmt_num(r.resultant_x_m),
            fmt_num(r.resultant_y_m),
            if r.lift_off.len() == 1 { "wheel" } else { "wheels" },
            list(&r.lift_off)
        )]
    } else if !r.lift_off.is_empty() {
        vec![format!(
            "LIFT-OFF: wheel {} carries no load (the equal-stiffness law would need a negative one); the loads are solved again on the other wheels, whose support polygon still holds the resultant",
            list(&r.lift_off)
        )]
    } else {
        Vec::new()
    };
    t.warnings(&warnings);
    sink.emit(a.json, &r, explain.as_ref(), t.render(), &warnings)
}

/// Runs `vdyn loads`.
pub fn run(a: &LoadsArgs) -> Result<()> {
    evaluate(a, &mut Sink::Terminal)
}

/// Computes `vdyn loads`, its table or JSON and its diagram going to `sink`.
pub fn evaluate(a: &LoadsArgs, sink: &mut Sink) -> Result<()> {
    let units = a.gravity.units();
    if !a.wheels.is_empty() {
        return run_wheels(a, &units, sink);
    }
    if a.ay.sign() != 0.0 {
        bail!(
            "--ay `{}`: a lateral acceleration needs the track: give the wheel positions with --wheel x,y (three or more)",
            a.ay.text()
        );
    }
    let v = a.vehicle.resolve(&units)?;
    let mass = v.require_mass()?;
    let angle = a.grade.si();
    let grade = if a.small_angle { Grade::small_angle(angle) } else { Grade::exact(angle) };
    let accel = a.ax.si_with(&units)?;
    let drag = a.drag.si();
    let hitch_x = a.hitch_x.si();
    let hitch_z = a.hitch_z.si();
    let needs_h = accel != 0.0 || angle != 0.0 || drag != 0.0 || hitch_x != 0.0;
    let cg_height = match v.cg_height {
        Some(h) => h,
        None if !needs_h => 0.0,
        None => bail!(
            "no CG height for vehicle `{}`: give --cg-height, or add `cg_height` to its vehicle file (needed for grade, acceleration, drag or hitch loads)",
            v.name
        ),
    };
    let len = |opt: &str, given: &Option<Length>, needed: bool| -> Result<f64> {
        match given {
            Some(l) => Ok(l.si()),
            None if needed => bail!("{opt}: required when the load it locates is non-zero"),
            None => Ok(0.0),
        }
    };
    let case = AxleLoadCase {
        mass,
        gravity: units.gravity,
        cg_to_front_axle: v.cg_to_front_axle,
        cg_to_rear_axle: v.cg_to_rear_axle,
        cg_height,
        grade,
        accel,
        drag,
        drag_height: len("--drag-height", &a.drag_height, drag != 0.0)?,
        hitch_x,
        hitch_z,
        hitch_height: len("--hitch-height", &a.hitch_height, hitch_x != 0.0)?,
        hitch_behind_rear: len("--hitch-behind-rear", &a.hitch_behind_rear, hitch_z != 0.0)?,
    };
    let r = axle_loads(&case)?;
    sink.diagram(&a.diagram, || vdyn_viz::diagram::loads_diagram(&case, &r))?;
    let explain = a.explain.then(|| {
        let mut e = Explain::default();
        let p = case.problem();
        let s = p.solve();
        e.line(format!(
            "Vehicle `{}`: b = {} (front axle to CG), c = {} (CG to rear axle), L = {}",
            v.name,
            q(case.cg_to_front_axle, "m"),
            q(case.cg_to_rear_axle, "m"),
            q(case.wheelbase(), "m")
        ));
        if drag != 0.0 {
            e.line(format!(
                "Drag D_A = {} rearward at h_a = {}: fx = −D_A at z = h − h_a",
                q(drag, "N"),
                q(case.drag_height, "m")
            ));
        }
        if hitch_x != 0.0 || hitch_z != 0.0 {
            e.line(format!(
                "Hitch R_hx = {} rearward, R_hz = {} down, at h_h = {}, d_h = {} behind the rear axle: x = −(c + d_h), z = h − h_h",
                q(hitch_x, "N"),
                q(hitch_z, "N"),
                q(case.hitch_height, "m"),
                q(case.hitch_behind_rear, "m")
            ));
        }
        if let Ok(s) = &s {
            explain_planar(&mut e, &p, s, &["f", "r"]);
        }
        let w = r.weight_n;
        let l = case.wheelbase();
        let (wf, wr) = match &s {
            Ok(s) => (s.normal_loads.first().copied().unwrap_or(f64::NAN), s.normal_loads.get(1).copied().unwrap_or(f64::NAN)),
            Err(_) => (f64::NAN, f64::NAN),
        };
        e.line("Closed form (Gillespie eq. 2-3, moments about the rear contact):");
        e.line("  W_f = (W c cos θ − R_hx h_h − R_hz d_h − (W/g) aₓ h − D_A h_a − W h sin θ) / L");
        e.line(format!(
            "      = ({} × {} × {} − {} × {} − {} × {} − {} × {} × {} − {} × {} − {} × {} × {}) / {}",
            q(w, "N"),
            q(case.cg_to_rear_axle, "m"),
            fmt_num(grade.cos),
            q(hitch_x, "N"),
            q(case.hitch_height, "m"),
            q(hitch_z, "N"),
            q(case.hitch_behind_rear, "m"),
            q(mass, "kg"),
            q(accel, "m/s²"),
            q(cg_height, "m"),
            q(drag, "N"),
            q(case.drag_height, "m"),
            q(w, "N"),
            q(cg_height, "m"),
            fmt_num(grade.sin),
            q(l, "m")
        ));
        e.line(format!("      = {}", q(wf, "N")));
        e.line(
            "  W_r = W cos θ + R_hz − W_f (ΣFz; Gillespie eq. 2-4 — the lecture's `D_a`, `/ l` are typos)",
        );
        e.line(format!(
            "      = {} × {} + {} − {} = {}",
            q(w, "N"),
            fmt_num(grade.cos),
            q(hitch_z, "N"),
            q(wf, "N"),
            q(wr, "N")
        ));
        if r.pitches_over {
            e.line("A negative axle load is impossible (the ground can only push): the vehicle pitches over, no quasi-static loads exist.");
        }
        e.line(format!(
            "Static split W_fs = W c/L = {}, W_rs = W b/L = {}; transfer to the rear {}",
            q(r.static_front_axle_n, "N"),
            q(r.static_rear_axle_n, "N"),
            r.load_transfer_to_rear_n.map_or("none (the vehicle pitches over)".to_string(), |x| q(x, "N"))
        ));
        e
    });
    let mut t = Table::new(format!("Axle loads — vehicle `{}`", v.name));
    let load = |t: &mut Table, label: &str, axle: &str, value: Option<f64>| {
        match value {
            Some(n) => t.num(label, n, "N"),
            None if r.lift_off.contains(&axle) => t.text(label, "lifts off"),
            None => t.text(label, "none (the vehicle pitches over)"),
        };
    };
    load(&mut t, "front axle W_f", "front", r.front_axle_n);
    load(&mut t, "rear axle W_r", "rear", r.rear_axle_n);
    match r.front_fraction {
        Some(x) => t.num("front share", 100.0 * x, "%"),
        None => t.text("front share", "none (the vehicle pitches over)"),
    };
    t.num("static front W_fs", r.static_front_axle_n, "N").num("static rear W_rs", r.static_rear_axle_n, "N");
    match r.load_transfer_to_rear_n {
        Some(x) => t.num("load transfer to rear", x, "N"),
        None => t.text("load transfer to rear", "none (the vehicle pitches over)"),
    };
    if let (Some(a), Some(ag)) = (r.lift_off_accel_mps2, r.lift_off_accel_g) {
        t.text("lift-off begins at a_x", format!("{} m/s² ({} g)", fmt_num(a), fmt_num(ag)));
    }
    if let Some(deg) = r.lift_off_grade_deg {
        t.text("lift-off begins at grade", format!("{} deg", fmt_num(deg)));
    }
    t.num("tractive force needed", r.tractive_force_n, "N").num("weight W", r.weight_n, "N");
    let warnings = lift_off_warnings(&r);
    t.warnings(&warnings);
    sink.emit(a.json, &r, explain.as_ref(), t.render(), &warnings)
}

/// One warning per axle that lifts off: which axle, that the vehicle pitches over, and the
/// acceleration or grade at which the lift-off begins (from the library's result).
fn lift_off_warnings(r: &vdyn::statics::AxleLoads) -> Vec<String> {
    r.lift_off
        .iter()
        .map(|&axle| {
            let mut begins = Vec::new();
            if let (Some(a), Some(ag)) = (r.lift_off_accel_mps2, r.lift_off_accel_g) {
                begins.push(format!(
                    "it lifts off {} a_x = {} m/s² ({} g)",
                    if a > 0.0 { "above" } else { "below" },
                    fmt_num(a),
                    fmt_num(ag)
                ));
            }
            if let Some(deg) = r.lift_off_grade_deg {
                begins.push(format!(
                    "it lifts off on a grade {} {} deg",
                    if deg > 0.0 { "steeper uphill than" } else { "steeper downhill than" },
                    fmt_num(deg)
                ));
            }
            if begins.is_empty() {
                begins.push(
                    "it is unloaded even on level ground at a_x = 0 (the drag or hitch loads alone tip the vehicle)"
                        .to_string(),
                );
            }
            let begins = if begins.is_empty() { String::new() } else { format!("; {}", begins.join("; ")) };
            format!(
                "LIFT-OFF: the {axle} axle would need a negative load{begins}; the vehicle pitches over {} and no quasi-static axle loads exist",
                if axle == "front" { "backwards about the rear axle" } else { "forwards about the front axle" }
            )
        })
        .collect()
}
