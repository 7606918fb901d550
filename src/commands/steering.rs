//! `vdyn steering`: Ackermann steering geometry of a steady low-speed turn, four-wheel steering,
//! and trailer off-tracking.

use super::sink::Sink;
use crate::args::{Length, Ratio};
use crate::commands::transform::ConventionArg;
use crate::output::Table;
use anyhow::{Result, anyhow, bail};
use clap::Args;
use serde::Serialize;
use vdyn::frames::Convention;
use vdyn::kinematics::steering::{TurnCase, ackermann_turn, steady_trailer};

/// The long help of `vdyn steering` (set on the subcommand in `main.rs`, where the variant's
/// doc comment would otherwise replace it).
pub const LONG_ABOUT: &str = "Steering geometry of a steady low-speed turn in which every wheel rolls \
without side slip: each wheel's plane is perpendicular to the line from the turn centre to it \
(Gillespie ch. 6).

Front steer only: the turn centre lies on the rear axle line, --radius R from the centreline; \
inner δ_i = atan(L/(R − t/2)), outer δ_o = atan(L/(R + t/2)), so cot δ_o − cot δ_i = t/L \
(Ackermann; t/(L − x_c) with four-wheel steering); the bicycle angle is atan(L/R).

Four-wheel steering (--rear-steer-ratio k = δ_r/δ_f, k < 1; negative = opposite phase): \
tan δ_f − tan(k δ_f) = L/R, and the turn centre moves to x_c = −R tan δ_r from the rear axle \
(ahead of it for k < 0).

With --trailer-length the trailer's steady state: the hitch runs on a circle of radius R_h, the \
trailer axle on R_t = sqrt(R_h² − l_t²); off-tracking = tractor axle path radius − R_t \
(positive: the trailer cuts inside).

AXES AND SIGNS: body axes at the rear axle centre. SAE (default): y right, steer positive to \
the right, so R > 0 is a right turn. ISO (--convention iso): y left, R > 0 is a left turn. \
The inner wheels are on the turn centre's side. Every steer angle is signed in this \
sense, the inner and outer front angles δ_i, δ_o included (all negative for R < 0); no output is \
a negative zero. Hitch angle γ = trailer heading − tractor \
heading, in the same angle sense.";

/// Arguments of `vdyn steering`.
#[derive(Debug, Args)]
pub struct SteeringArgs {
    /// Wheelbase L (e.g. `2.7m`, `106in`).
    #[arg(long, value_parser = Length::positive())]
    wheelbase: Length,
    /// Track width t (both axles).
    #[arg(long, value_parser = Length::positive())]
    track: Length,
    /// Signed turn radius R: lateral offset of the turn centre from the centreline (positive on
    /// the +y side: right in SAE, left in ISO).
    #[arg(long)]
    radius: Length,
    /// Rear steer ratio k = δ_r/δ_f (four-wheel steering; 0 = front steer only; k < 1).
    #[arg(long, default_value = "0")]
    rear_steer_ratio: Ratio,
    /// Hitch distance behind the tractor's rear axle (negative: ahead of it, e.g. a fifth wheel).
    #[arg(long, default_value = "0")]
    hitch_behind_rear_axle: Length,
    /// Hitch to trailer axle l_t; gives the trailer's steady state and off-tracking.
    #[arg(long, value_parser = Length::positive())]
    trailer_length: Option<Length>,
    /// Trailer track width (default: --track).
    #[arg(long, value_parser = Length::positive())]
    trailer_track: Option<Length>,
    /// Axis convention of inputs and outputs.
    #[arg(long, value_enum, default_value = "sae")]
    convention: ConventionArg,
    #[command(flatten)]
    diagram: super::diagram::DiagramArg,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct SteadyTrailerOut {
    hitch_radius_m: f64,
    trailer_axle_radius_m: f64,
    trailer_wheel_radii_inner_outer_m: [f64; 2],
    hitch_angle_deg: f64,
    off_tracking_rear_axle_m: f64,
    off_tracking_front_axle_m: f64,
}

#[derive(Serialize)]
struct SteeringOut {
    convention: &'static str,
    wheelbase_m: f64,
    track_m: f64,
    radius_m: f64,
    rear_steer_ratio: f64,
    turn_centre_m: [f64; 2],
    front_steer_deg: f64,
    rear_steer_deg: f64,
    inner_front_steer_deg: f64,
    outer_front_steer_deg: f64,
    ackermann_cot_difference: f64,
    ackermann_cot_target: f64,
    steer_deg: SteerOut,
    wheel_radius_m: SteerOut,
    rear_axle_radius_m: f64,
    front_axle_radius_m: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    trailer: Option<SteadyTrailerOut>,
    warnings: Vec<String>,
}

#[derive(Serialize)]
struct SteerOut {
    front_left: f64,
    front_right: f64,
    rear_left: f64,
    rear_right: f64,
}

/// `x` with a negative zero made positive (a −0 in the output reads as a sign that is not there).
fn nz(x: f64) -> f64 {
    if x == 0.0 { 0.0 } else { x }
}

/// Runs `vdyn steering`.
pub fn run(a: &SteeringArgs) -> Result<()> {
    evaluate(a, &mut Sink::Terminal)
}

/// Computes `vdyn steering`, its table or JSON and its diagram going to `sink`.
pub fn evaluate(a: &SteeringArgs, sink: &mut Sink) -> Result<()> {
    let convention: Convention = a.convention.into();
    let wheelbase = a.wheelbase.si();
    let track = a.track.si();
    let radius = a.radius.si();
    let k = a.rear_steer_ratio.si();
    if radius.abs() <= track / 2.0 {
        bail!(
            "--radius: `{}` puts the turn centre within the track (half track {} m); expected |R| > t/2",
            a.radius.text(),
            track / 2.0
        );
    }
    if k >= 1.0 {
        bail!(
            "--rear-steer-ratio: `{}` has no turn centre on this side (k = 1 is parallel, crab steering); expected k < 1",
            a.rear_steer_ratio.text()
        );
    }
    let case = TurnCase { convention, wheelbase, track, radius, rear_steer_ratio: k };
    let turn = ackermann_turn(&case).map_err(|e| anyhow!("{e}"))?;
    let mut warnings = Vec::new();
    let mut drawn_trailer = None;
    let trailer = match &a.trailer_length {
        None => None,
        Some(l) => {
            let lt = l.si();
            let tt = a.trailer_track.as_ref().map_or(track, Length::si);
            let h = a.hitch_behind_rear_axle.si();
            let st = steady_trailer(&turn, h, lt, tt).map_err(|e| anyhow!("--trailer-length: {e}"))?;
            drawn_trailer = Some(vdyn_viz::diagram::SteeringTrailer {
                hitch_behind_rear_axle: h,
                length: lt,
                track: tt,
                steady: st.clone(),
            });
            if st.axle_radius < tt / 2.0 {
                warnings.push(format!(
                    "the trailer's inner wheel path radius {} m is inside its own half track: the turn centre lies between the trailer wheels",
                    crate::output::fmt_num(st.axle_radius)
                ));
            }
            Some(SteadyTrailerOut {
                hitch_radius_m: st.hitch_radius,
                trailer_axle_radius_m: st.axle_radius,
                trailer_wheel_radii_inner_outer_m: st.wheel_radii_inner_outer,
                hitch_angle_deg: nz(st.hitch_angle.to_degrees()),
                off_tracking_rear_axle_m: st.off_tracking_rear,
                off_tracking_front_axle_m: st.off_tracking_front,
            })
        }
    };
    if turn.inner_front_steer > 45f64.to_radians() {
        warnings.push(
            "the inner front wheel is steered beyond 45 deg: most steering systems cannot reach it".into(),
        );
    }
    // The library gives the inner and outer angles as magnitudes; report them with the turn's
    // sign, like every other steer angle (R > 0: positive).
    let side = radius.signum();
    let out = SteeringOut {
        convention: if convention == Convention::Sae { "sae" } else { "iso" },
        wheelbase_m: wheelbase,
        track_m: track,
        radius_m: radius,
        rear_steer_ratio: k,
        turn_centre_m: turn.turn_centre.map(nz),
        front_steer_deg: nz(turn.front_steer.to_degrees()),
        rear_steer_deg: nz(turn.rear_steer.to_degrees()),
        inner_front_steer_deg: nz(side * turn.inner_front_steer.to_degrees()),
        outer_front_steer_deg: nz(side * turn.outer_front_steer.to_degrees()),
        // From the magnitudes: cot δ_o − cot δ_i = t/(L − x_c) > 0 for either turn direction.
        ackermann_cot_difference: 1.0 / turn.outer_front_steer.tan() - 1.0 / turn.inner_front_steer.tan(),
        ackermann_cot_target: track / (wheelbase - turn.turn_centre[0]),
        steer_deg: SteerOut {
            front_left: nz(turn.steer.front_left.to_degrees()),
            front_right: nz(turn.steer.front_right.to_degrees()),
            rear_left: nz(turn.steer.rear_left.to_degrees()),
            rear_right: nz(turn.steer.rear_right.to_degrees()),
        },
        wheel_radius_m: SteerOut {
            front_left: nz(turn.wheel_radii[0]),
            front_right: nz(turn.wheel_radii[1]),
            rear_left: nz(turn.wheel_radii[2]),
            rear_right: nz(turn.wheel_radii[3]),
        },
        rear_axle_radius_m: turn.rear_axle_radius,
        front_axle_radius_m: turn.front_axle_radius,
        trailer,
        warnings,
    };
    crate::finite::ensure_finite(&out)?;
    sink.diagram(&a.diagram, || {
        vdyn_viz::diagram::steering_diagram(convention, &turn, drawn_trailer.as_ref())
    })?;
    if a.json {
        return sink.json(&out);
    }
    let axes = if convention == Convention::Sae {
        "SAE axes at the rear axle centre: y right, steer positive to the right"
    } else {
        "ISO axes at the rear axle centre: y left, steer positive to the left"
    };
    let mut t = Table::new(format!("Steady-turn steering geometry ({axes})"));
    t.num("wheelbase L", out.wheelbase_m, "m")
        .num("track t", out.track_m, "m")
        .num("turn radius R", out.radius_m, "m")
        .num("rear steer ratio k", out.rear_steer_ratio, "")
        .vec("turn centre (from rear axle centre)", &out.turn_centre_m, "m")
        .num("front bicycle steer δ_f", out.front_steer_deg, "deg")
        .num("rear bicycle steer δ_r", out.rear_steer_deg, "deg")
        .num("inner front steer δ_i", out.inner_front_steer_deg, "deg")
        .num("outer front steer δ_o", out.outer_front_steer_deg, "deg")
        .num("cot δ_o − cot δ_i", out.ackermann_cot_difference, "")
        .num("t / (L − x_c)  (t / L for front steer)", out.ackermann_cot_target, "");
    t.heading("Each wheel");
    for (name, d, r) in [
        ("front left", out.steer_deg.front_left, out.wheel_radius_m.front_left),
        ("front right", out.steer_deg.front_right, out.wheel_radius_m.front_right),
        ("rear left", out.steer_deg.rear_left, out.wheel_radius_m.rear_left),
        ("rear right", out.steer_deg.rear_right, out.wheel_radius_m.rear_right),
    ] {
        t.num(format!("{name} steer"), d, "deg").num(format!("{name} path radius"), r, "m");
    }
    t.num("rear axle centre path radius", out.rear_axle_radius_m, "m").num(
        "front axle centre path radius",
        out.front_axle_radius_m,
        "m",
    );
    if let Some(tr) = &out.trailer {
        t.heading("Trailer, steady state");
        t.num("hitch path radius R_h", tr.hitch_radius_m, "m")
            .num("trailer axle path radius R_t", tr.trailer_axle_radius_m, "m")
            .vec("trailer wheel path radii (inner, outer)", &tr.trailer_wheel_radii_inner_outer_m, "m")
            .num("hitch angle γ", tr.hitch_angle_deg, "deg")
            .num("off-tracking vs rear axle", tr.off_tracking_rear_axle_m, "m")
            .num("off-tracking vs front axle", tr.off_tracking_front_axle_m, "m");
    }
    for w in &out.warnings {
        t.note(format!("warning: {w}"));
    }
    sink.text(&t.render())
}
