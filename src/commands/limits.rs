//! `vdyn limits`: traction-, braking- and tipping-limited accelerations.

use super::sink::Sink;
use super::statics_common::{Explain, explain_planar, q};
use crate::args::{Angle, Force, GravityArg, Length, Q, Ratio, VehicleArgs, dim, within_quarter_turn};
use crate::output::{Table, fmt_num};
use anyhow::{Result, bail};
use clap::Args;
use vdyn::statics::{
    Contact, ContactLaw, Grade, Limit, LimitCase, LimitLoads, LimitedBy, PlanarProblem, limits,
};

/// The long `--help` text (set on the subcommand in `main`, where clap reads it).
pub const LONG_ABOUT: &str = "Maximum acceleration (rear-, front-, all-wheel drive) and deceleration \
(front, rear, all brakes) limited by tyre–road friction μ with load transfer, and the \
accelerations at which an axle unloads (tipping). Each limit solves the quasi-static rigid body \
on two contacts with the driven or braked axles at F = ±μN (Gillespie §2, level-ground closed \
forms: RWD a/g = μb/(L − μh), FWD μc/(L + μh), front brakes μc/(L − μh), rear brakes μb/(L + μh)).

tip_decel_g: the deceleration at which the rear axle unloads (tipping forward about the front \
wheels; the lecture's 0.510 g example); tip_accel_g: the acceleration at which the front axle \
unloads. A friction limit beyond the tipping point is capped there and says `limited by tipping`.

Drag, hitch loads and rolling resistance are taken as `loads` takes them (Gillespie eq. 2-2): \
--drag D_A (+ rearward) at --drag-height h_a, --hitch-x R_hx (+ rearward) at --hitch-height h_h, \
--hitch-z R_hz (+ downward) --hitch-behind-rear d_h behind the rear axle (or --speed V: D_A = ½ ρ C_D A V² \
from the vehicle's [road_load], with its f_r at V); --rolling-resistance f_r \
acts on every free-rolling (neither driven nor braked) axle as F = −f_r N. They enter every limit's \
equations; the closed forms above hold only without them.

Signs: grade uphill positive (the vehicle faces up the slope); accelerations in g are forward, \
decelerations in g rearward; b = --cg-to-front (front axle to CG), c = --cg-to-rear.

--diagram FILE.svg|FILE.png: a free-body diagram for every limit above, all to one force and one \
length scale, under a panel with the dimensions and the weight resolved on the grade: the axle \
loads at the limit, μ·W on the driven or braked axles only, f_r·W on the free ones, the inertia \
force, drag and hitch loads; an unloaded axle is drawn off the ground.";

/// Arguments of `vdyn limits`.
#[derive(Debug, Args)]
pub struct LimitsArgs {
    #[command(flatten)]
    vehicle: VehicleArgs,
    /// Tyre–road friction coefficient μ.
    #[arg(long, value_parser = Ratio::checked(friction_coefficient))]
    mu: Ratio,
    /// Road grade θ, uphill positive (`6%`, `-10deg`).
    #[arg(long, default_value = "0", value_parser = Angle::checked(within_quarter_turn))]
    grade: Angle,
    /// Use the small-angle approximation sin θ ≈ θ, cos θ ≈ 1.
    #[arg(long)]
    small_angle: bool,
    /// Aerodynamic drag D_A at the speed of interest (+ rearward).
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
    /// Rolling resistance coefficient f_r on the free-rolling axles (e.g. `0.015`; default 0,
    /// or the vehicle's [road_load] f_r at --speed).
    #[arg(long, value_parser = Ratio::checked(friction_coefficient))]
    rolling_resistance: Option<Ratio>,
    /// Road speed V: the drag is the vehicle's [road_load] D_A = ½ ρ C_D A V² (Gillespie eq.
    /// 4-2), and f_r its rolling resistance at V unless --rolling-resistance is given.
    #[arg(long, conflicts_with = "drag", value_parser = Q::<dim::Velocity>::checked(non_negative_speed))]
    speed: Option<Q<dim::Velocity>>,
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

/// A road speed ≥ 0.
fn non_negative_speed(q: &Q<dim::Velocity>) -> Result<(), String> {
    if q.si() < 0.0 {
        Err(format!("{}: `{}` must be ≥ 0 (a road speed)", q.option(), q.text()))
    } else {
        Ok(())
    }
}

/// A friction coefficient ≥ 0 (`--mu: `-0.2` must be ≥ 0`).
pub fn friction_coefficient(q: &Ratio) -> Result<(), String> {
    if q.si() < 0.0 { Err(format!("{}: `{}` must be ≥ 0", q.option(), q.text())) } else { Ok(()) }
}

/// Runs `vdyn limits`.
pub fn run(a: &LimitsArgs) -> Result<()> {
    evaluate(a, &mut Sink::Terminal)
}

/// Computes `vdyn limits`, its table or JSON and its diagram going to `sink`.
pub fn evaluate(a: &LimitsArgs, sink: &mut Sink) -> Result<()> {
    let units = a.gravity.units();
    let v = a.vehicle.resolve(&units)?;
    let mass = v.require_mass()?;
    let h = v.require_cg_height()?;
    let mu = a.mu.si();
    let angle = a.grade.si();
    let grade = if a.small_angle { Grade::small_angle(angle) } else { Grade::exact(angle) };
    let g = units.gravity;
    let (b, c) = (v.cg_to_front_axle, v.cg_to_rear_axle);
    let len = |opt: &str, given: &Option<Length>, needed: bool| -> Result<f64> {
        match given {
            Some(l) => Ok(l.si()),
            None if needed => bail!("{opt}: required when the load it locates is non-zero"),
            None => Ok(0.0),
        }
    };
    let road = match &a.speed {
        None => None,
        Some(speed) => {
            let spec = v.vehicle.as_ref().and_then(|veh| veh.road_load.as_ref()).ok_or_else(|| {
                anyhow::anyhow!(
                    "--speed {}: vehicle `{}` has no [road_load] section (drag_coefficient, frontal_area); give --drag instead",
                    speed.text(),
                    v.name
                )
            })?;
            let rl = spec.build().map_err(|e| anyhow::anyhow!("--speed: vehicle `{}`: {e}", v.name))?;
            Some((rl.drag(speed.si()), rl.rolling.coefficient(speed.si())))
        }
    };
    let drag = road.map_or(a.drag.si(), |(d, _)| d);
    let rolling_resistance = match (&a.rolling_resistance, road) {
        (Some(f), _) => f.si(),
        (None, Some((_, f))) => f,
        (None, None) => 0.0,
    };
    let (hitch_x, hitch_z) = (a.hitch_x.si(), a.hitch_z.si());
    let extra = LimitLoads {
        drag,
        drag_height: len("--drag-height", &a.drag_height, drag != 0.0)?,
        hitch_x,
        hitch_z,
        hitch_height: len("--hitch-height", &a.hitch_height, hitch_x != 0.0)?,
        hitch_behind_rear: len("--hitch-behind-rear", &a.hitch_behind_rear, hitch_z != 0.0)?,
        rolling_resistance,
    };
    let case = LimitCase { grade, loads: extra, ..LimitCase::level(mass, g, b, c, h, mu) };
    let r = limits(&case)?;
    sink.diagram(&a.diagram, || vdyn_viz::diagram::limits_diagram(&case, &r))?;
    let d = &r.at_limits;
    let plain = r.external_loads.is_none();
    let cases: Vec<(&str, &str, Option<&Limit>, ContactLaw, ContactLaw)> = {
        use ContactLaw::{FreeRolling as T, LiftedOff as O};
        let f = extra.free_law();
        let dr = ContactLaw::Proportional { coefficient: mu };
        let br = ContactLaw::Proportional { coefficient: -mu };
        vec![
            ("max_accel_rwd", "max acceleration, rear-wheel drive", Some(&d.max_accel_rwd), f, dr),
            ("max_accel_fwd", "max acceleration, front-wheel drive", Some(&d.max_accel_fwd), dr, f),
            ("max_accel_awd", "max acceleration, all-wheel drive", Some(&d.max_accel_awd), dr, dr),
            (
                "max_decel_front_brakes",
                "max deceleration, front brakes",
                Some(&d.max_decel_front_brakes),
                br,
                f,
            ),
            ("max_decel_rear_brakes", "max deceleration, rear brakes", Some(&d.max_decel_rear_brakes), f, br),
            ("max_decel_all_brakes", "max deceleration, all brakes", Some(&d.max_decel_all_brakes), br, br),
            ("tip_decel", "tipping forward (rear axle unloads)", d.tip_decel.as_ref(), T, O),
            ("tip_accel", "tipping backward (front axle unloads)", d.tip_accel.as_ref(), O, T),
        ]
    };
    let explain = a.explain.then(|| {
        let mut e = Explain::default();
        e.line(format!(
            "Vehicle `{}`: b = {} (front axle to CG), c = {}, h = {}, μ = {}",
            v.name,
            q(b, "m"),
            q(c, "m"),
            q(h, "m"),
            fmt_num(mu)
        ));
        for (key, label, lim, f, rr) in &cases {
            e.blank();
            e.line(format!("— {label} ({key})"));
            let tip = matches!(f, ContactLaw::LiftedOff) || matches!(rr, ContactLaw::LiftedOff);
            let p = PlanarProblem {
                mass,
                gravity: g,
                grade,
                cg_height: h,
                contacts: vec![Contact { x: b, law: *f }, Contact { x: -c, law: *rr }],
                loads: extra.point_loads(c, h),
                accel: None,
                lumped_traction: tip,
            };
            match p.solve() {
                Ok(s) => explain_planar(&mut e, &p, &s, &["f", "r"]),
                Err(err) => {
                    e.line(format!("  {err}"));
                }
            }
            let (sn, cs) = (grade.sin, grade.cos);
            let l_ = b + c;
            let (form, value) = match *key {
                "max_accel_rwd" => ("a/g = μ b cos θ/(L − μh) − sin θ", mu * b * cs / (l_ - mu * h) - sn),
                "max_accel_fwd" => ("a/g = μ c cos θ/(L + μh) − sin θ", mu * c * cs / (l_ + mu * h) - sn),
                "max_accel_awd" => ("a/g = μ cos θ − sin θ", mu * cs - sn),
                "max_decel_front_brakes" => ("d/g = μ c cos θ/(L − μh) + sin θ", mu * c * cs / (l_ - mu * h) + sn),
                "max_decel_rear_brakes" => ("d/g = μ b cos θ/(L + μh) + sin θ", mu * b * cs / (l_ + mu * h) + sn),
                "max_decel_all_brakes" => ("d/g = μ cos θ + sin θ", mu * cs + sn),
                "tip_decel" => ("d/g = (b cos θ + h sin θ)/h (lecture: mg(b cos θ − h sin |θ|) = m a h downhill)", (b * cs + h * sn) / h),
                _ => ("a/g = (c cos θ − h sin θ)/h", (c * cs - h * sn) / h),
            };
            if plain {
                e.line(format!(
                    "  Closed form (Gillespie §2, eliminating the loads): {form} = {}{}",
                    fmt_num(value),
                    if tip { "" } else { " (valid while no axle lifts off)" }
                ));
            } else {
                e.line("  (drag, hitch loads and rolling resistance enter the equations above; the level-road closed form does not apply)");
            }
            if let Some(l) = lim {
                if l.limited_by == LimitedBy::Tipping && !tip {
                    e.line("  An axle load came out negative (or the solve is singular): the vehicle tips before the");
                    e.line("  friction limit is reached, so the limit is the tipping point:");
                }
                e.line(format!(
                    "  ⇒ {} = {} g (aₓ = {}), limited by {}",
                    key,
                    fmt_num(l.value_g),
                    q(l.accel_mps2, "m/s²"),
                    if l.limited_by == LimitedBy::Tipping { "tipping" } else { "traction" }
                ));
            }
        }
        e
    });
    let mut t = Table::new(format!(
        "Traction, braking and tipping limits — vehicle `{}`, μ = {}, grade {}",
        v.name,
        fmt_num(mu),
        q(angle.to_degrees(), "deg")
    ));
    if !plain {
        t.text(
            "drag, hitch, rolling resistance",
            format!(
                "D_A {} N at {} m; R_hx {} N at {} m; R_hz {} N, {} m behind the rear axle; f_r {}",
                fmt_num(extra.drag),
                fmt_num(extra.drag_height),
                fmt_num(extra.hitch_x),
                fmt_num(extra.hitch_height),
                fmt_num(extra.hitch_z),
                fmt_num(extra.hitch_behind_rear),
                fmt_num(extra.rolling_resistance)
            ),
        );
    }
    for (key, label, lim, _, _) in &cases {
        match lim {
            Some(l) => {
                let by = if l.limited_by == LimitedBy::Tipping && !key.starts_with("tip") {
                    " (LIMITED BY TIPPING)"
                } else {
                    ""
                };
                t.num(format!("{label}{by}"), l.value_g, "g");
                t.text(
                    "    axle loads front / rear",
                    format!("{} / {} N", fmt_num(l.front_axle_n), fmt_num(l.rear_axle_n)),
                );
            }
            None => {
                t.text(*label, "never (CG on the ground)");
            }
        }
    }
    let mut warnings = Vec::new();
    for (key, lim) in [
        ("rear-wheel-drive", &d.max_accel_rwd),
        ("front-wheel-drive", &d.max_accel_fwd),
        ("all-wheel-drive", &d.max_accel_awd),
    ] {
        if lim.value_g < 0.0 {
            warnings.push(format!(
                "{key} cannot hold the vehicle on this grade: the driven wheels slide and it rolls back at {} g",
                fmt_num(lim.value_g)
            ));
        }
    }
    for (key, label, lim, _, _) in &cases {
        if let Some(l) = lim
            && l.limited_by == LimitedBy::Tipping
            && !key.starts_with("tip")
        {
            warnings.push(format!(
                "{label}: an axle lifts off before the friction limit; the limit shown ({} g) is the tipping point",
                fmt_num(l.value_g)
            ));
        }
    }
    if r.tips_at_rest {
        warnings.push(
            "IMPOSSIBLE: on this grade an axle is unloaded even at rest — the vehicle tips over on the slope by itself"
                .to_string(),
        );
    }
    t.warnings(&warnings);
    sink.emit(a.json, &r, explain.as_ref(), t.render(), &warnings)
}
