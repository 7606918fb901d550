//! `vdyn kinematics`: velocity at every wheel centre, each wheel's no-side-slip constraint, and
//! trailers on a hitch (Karnopp & Margolis P1.11 and the lecture's trailer practice problem).

use super::sink::Sink;
use crate::args::{Angle, AngularVelocity, List, Q, Vector, VehicleArgs, dim};
use crate::commands::transform::ConventionArg;
use crate::output::{Table, fmt_num};
use anyhow::{Result, anyhow, bail};
use clap::{Args, ValueEnum};
use vdyn::UnitContext;
use vdyn::frames::Convention;
use vdyn::kinematics::report::{BodyAcceleration, KinematicsCase, KinematicsReport, report};
use vdyn::kinematics::trailer::{HitchState, TrailerGeometry};
use vdyn::kinematics::wheels::{AxleGeometry, PlanarMotion, SteerAngles};

/// The frame `--velocity` is given in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum VelocityFrame {
    /// Body-fixed axes at the CG (v_x forward, v_y lateral).
    Body,
    /// Earth-fixed axes (V_X, V_Y); needs --heading.
    Earth,
}

/// The long help of `vdyn kinematics` (set on the subcommand in `main.rs`, where the variant's
/// doc comment would otherwise replace it).
pub const LONG_ABOUT: &str = "Velocity of each wheel centre of a two-axle vehicle (and of a trailer on a \
hitch), in body, wheel and earth axes, with each wheel's slip angle and lateral velocity: the \
velocity across the wheel plane, zero exactly when the wheel's no-side-slip kinematic constraint \
holds (Karnopp & Margolis P1.11; v_P = v_O + Ω × R).

AXES AND SIGNS. SAE J670 (default): x forward, y RIGHT; yaw rate r, heading ψ, steer δ, hitch \
angle γ and slip angle α are positive CLOCKWISE seen from above (nose right, wheel steered \
right). ISO 8855 (--convention iso): x forward, y LEFT; all of them positive COUNTER-CLOCKWISE. \
Changing convention flips the sign of every y component, rate and angle; x components stay. \
The slip angle is atan2(v_lat, v_long), the angle from the wheel's heading to its velocity (near ±180° for a wheel \
rolling backwards).

THE LECTURE'S EQUATIONS (a = CG to front axle, b = CG to rear axle, w = track, r = the lecture's \
ω). The lecture writes them in y-LEFT axes, i.e. the ISO form:

  body form, ISO (the lecture's):
    front right  (v_y + a r) cos δ − (v_x + (w/2) r) sin δ = 0
    front left   (v_y + a r) cos δ − (v_x − (w/2) r) sin δ = 0
    rear right   v_y − b r = 0
    rear left    v_y − b r = 0   (rear rows: the same in both conventions)
  body form, SAE (the (w/2) r term flips sign):
    front right  (v_y + a r) cos δ − (v_x − (w/2) r) sin δ = 0
    front left   (v_y + a r) cos δ − (v_x + (w/2) r) sin δ = 0
    rear         v_y − b r = 0
  earth form (--velocity-frame earth, V_X, V_Y earth axes, θ = heading ψ), ISO (the lecture's):
    front right  V_Y cos(ψ+δ) + a r cos δ − V_X sin(ψ+δ) − (w/2) r sin δ = 0
    front left   V_Y cos(ψ+δ) + a r cos δ − V_X sin(ψ+δ) + (w/2) r sin δ = 0
    rear         V_Y cos ψ − b r − V_X sin ψ = 0   (both conventions)
  earth form, SAE (the (w/2) r sin δ term flips sign):
    front right  V_Y cos(ψ+δ) + a r cos δ − V_X sin(ψ+δ) + (w/2) r sin δ = 0
    front left   V_Y cos(ψ+δ) + a r cos δ − V_X sin(ψ+δ) − (w/2) r sin δ = 0

With rear steer δ_r the rear rows take the front rows' form with −b for a and δ_r for δ.

TRAILER. The hitch is --hitch-behind-cg behind the tractor CG; the trailer axle --trailer-length \
l_t behind the hitch; γ = trailer heading − tractor heading. Both trailer wheels have the lateral \
velocity (v_y − h r) cos γ − v_x sin γ − l_t (r + γ̇); it vanishes when γ̇ = \
hitch_angle_rate_no_slip = [(v_y − h r) cos γ − v_x sin γ]/l_t − r, the kinematic trailer \
equation. Comma lists in the trailer options give a chain: trailer i+1 is hitched its \
--hitch-behind-cg entry behind trailer i's axle centre. Trailer wheel velocities are in trailer \
axes.

WHEEL-CENTRE ACCELERATIONS. With --accel (the CG's absolute acceleration A_o in body axes) and/or \
--yaw-accel ṙ, each wheel centre's acceleration is A_p = A_o + ω̇ × r + ω × (ω × r) (Karnopp & \
Margolis, a point fixed in the body; ω = r about z): A_p = (A_ox − ṙ y − r² x, A_oy + ṙ x − r² y) in \
body axes, and in earth axes with --heading.

SIDESLIP AND COURSE. The vehicle sideslip β = atan2(v_y, v_x) and, with --heading, the course \
angle ν = ψ + β (the direction of the CG velocity from earth X) are reported; β = ν − ψ.

--constraints prints each constraint with the geometry and angles substituted, in the chosen \
convention and frame, and its residual (the lateral velocity) for the given motion.";

/// Arguments of `vdyn kinematics`.
#[derive(Debug, Args)]
pub struct KinematicsArgs {
    #[command(flatten)]
    vehicle: VehicleArgs,
    /// Track width, one value for both axles or `front,rear` (default: the vehicle's).
    #[arg(long)]
    track: Option<List<dim::Length>>,
    /// Front steer angle δ, one value for both front wheels or `left,right` (e.g. `5deg`).
    #[arg(long, default_value = "0")]
    steer: List<dim::Angle>,
    /// Rear steer angle δ_r (four-wheel steering), one value or `left,right`.
    #[arg(long, default_value = "0")]
    rear_steer: List<dim::Angle>,
    /// Yaw rate r (e.g. `0.2rad/s`, `10deg/s`).
    #[arg(long, default_value = "0")]
    yaw_rate: AngularVelocity,
    /// CG velocity `vx,vy` (e.g. `20m/s,0.5m/s`, `72km/h,0`), in the axes of --velocity-frame.
    #[arg(long, default_value = "0,0")]
    velocity: Vector<dim::Velocity, 2>,
    /// Axes of --velocity: body (v_x, v_y) or earth (V_X, V_Y, needs --heading).
    #[arg(long, value_enum, default_value = "body")]
    velocity_frame: VelocityFrame,
    /// Heading ψ of the tractor (angle from earth X to body x); gives earth-axis velocities.
    #[arg(long)]
    heading: Option<Angle>,
    /// Axis convention of all inputs and outputs.
    #[arg(long, value_enum, default_value = "sae")]
    convention: ConventionArg,
    /// Hitch distance behind the tractor CG (default: on the rear axle, the CG-to-rear distance);
    /// a comma list for a chain, later entries behind the previous trailer's axle (default 0).
    #[arg(long)]
    hitch_behind_cg: Option<List<dim::Length>>,
    /// Hitch to trailer axle l_t; gives a trailer (default: the vehicle's trailer wheelbase, if
    /// it has a trailer). A comma list for a chain.
    #[arg(long)]
    trailer_length: Option<List<dim::Length>>,
    /// Trailer track width (default: the tractor's rear track); a comma list for a chain.
    #[arg(long)]
    trailer_track: Option<List<dim::Length>>,
    /// Hitch angle γ = trailer heading − tractor heading (default 0); a comma list for a chain.
    #[arg(long)]
    hitch_angle: Option<List<dim::Angle>>,
    /// Hitch angle rate γ̇ (default 0); a comma list for a chain.
    #[arg(long)]
    hitch_angle_rate: Option<List<dim::AngularVelocity>>,
    /// Absolute CG acceleration `ax,ay` in body axes (A_o; e.g. `-2m/s^2,0.3g`): gives each
    /// wheel centre's acceleration A_p = A_o + ω̇ × r + ω × (ω × r).
    #[arg(long)]
    accel: Option<Vector<dim::Acceleration, 2>>,
    /// Yaw acceleration ṙ (e.g. `0.5rad/s^2`); gives the wheel-centre accelerations too.
    #[arg(long)]
    yaw_accel: Option<Q<dim::AngularAcceleration>>,
    /// Print each wheel's constraint as an equation.
    #[arg(long)]
    constraints: bool,
    #[command(flatten)]
    diagram: super::diagram::DiagramArg,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

/// A list option with one or two entries: one applies to both sides.
fn pair<D: dim::GravityFree>(option: &str, list: &List<D>) -> Result<[f64; 2]> {
    match list.si().as_slice() {
        [x] => Ok([*x, *x]),
        [l, r] => Ok([*l, *r]),
        v => bail!(
            "{option}: `{}` has {} values, expected one (both sides) or two (left,right)",
            list.text(),
            v.len()
        ),
    }
}

/// A comma list for a trailer chain, or its default for each trailer.
fn chain_list<D: dim::GravityFree>(
    option: &str,
    given: &Option<List<D>>,
    count: usize,
    default: impl Fn(usize) -> Result<f64>,
) -> Result<Vec<f64>> {
    match given {
        None => (0..count).map(default).collect(),
        Some(list) => {
            let v = list.si();
            if v.len() == count {
                Ok(v)
            } else if v.len() == 1 && count > 1 {
                Ok(vec![v[0]; count])
            } else {
                bail!(
                    "{option}: `{}` has {} values for {count} trailer(s); give one per trailer",
                    list.text(),
                    v.len()
                )
            }
        }
    }
}

/// Runs `vdyn kinematics`.
pub fn run(a: &KinematicsArgs) -> Result<()> {
    evaluate(a, &mut Sink::Terminal)
}

/// Computes `vdyn kinematics`, its table or JSON and its diagram going to `sink`.
pub fn evaluate(a: &KinematicsArgs, sink: &mut Sink) -> Result<()> {
    let convention: Convention = a.convention.into();
    // No gravity enters the kinematics (a vehicle file's `g` is the default 9.81 m/s²).
    let basics = a.vehicle.resolve(&UnitContext::default())?;
    let (track_front, track_rear) = match &a.track {
        Some(t) => {
            let (f, r) = match t.si().as_slice() {
                [x] => (*x, *x),
                [f, r] => (*f, *r),
                v => {
                    bail!("--track: `{}` has {} values, expected one or two (front,rear)", t.text(), v.len())
                }
            };
            if f <= 0.0 || r <= 0.0 {
                bail!("--track: `{}` must be positive (a length > 0)", t.text());
            }
            (f, r)
        }
        None => {
            let v = basics.vehicle.as_ref();
            match (v.and_then(|v| v.track_front), v.and_then(|v| v.track_rear)) {
                (Some(f), Some(r)) => (f, r),
                (Some(f), None) => (f, f),
                (None, Some(r)) => (r, r),
                (None, None) => bail!(
                    "no track width for vehicle `{}`: give --track (e.g. `--track 1.5m` or `--track 1.52m,1.48m`)",
                    basics.name
                ),
            }
        }
    };
    let geometry =
        AxleGeometry::new(basics.cg_to_front_axle, basics.cg_to_rear_axle, track_front, track_rear)
            .map_err(|e| anyhow!("vehicle geometry: {e}"))?;
    let [fl, fr] = pair("--steer", &a.steer)?;
    let [rl, rr] = pair("--rear-steer", &a.rear_steer)?;
    let steer = SteerAngles { front_left: fl, front_right: fr, rear_left: rl, rear_right: rr };
    for (name, d) in [("--steer", fl), ("--steer", fr), ("--rear-steer", rl), ("--rear-steer", rr)] {
        if d.abs() >= std::f64::consts::FRAC_PI_2 {
            bail!("{name}: {} deg is not a steer angle; expected |δ| < 90 deg", fmt_num(d.to_degrees()));
        }
    }
    let yaw_rate = a.yaw_rate.si();
    let velocity = a.velocity.si();
    let heading = a.heading.as_ref().map(Angle::si);
    let earth = a.velocity_frame == VelocityFrame::Earth;
    let motion = match (a.velocity_frame, heading) {
        (VelocityFrame::Body, _) => PlanarMotion { velocity, yaw_rate },
        (VelocityFrame::Earth, Some(h)) => PlanarMotion::from_earth(velocity, yaw_rate, h),
        (VelocityFrame::Earth, None) => {
            bail!(
                "--velocity-frame earth: the velocity is in earth axes, so --heading is needed to find the body axes"
            )
        }
    };

    // Trailers: from the flags, else the vehicle's own trailer.
    let vehicle_trailer = basics.vehicle.as_ref().and_then(|v| v.trailer.clone());
    let lengths: Vec<f64> = match (&a.trailer_length, &vehicle_trailer) {
        (Some(t), _) => t.si(),
        (None, Some(t)) => vec![t.wheelbase],
        (None, None) => {
            for (opt, given) in [
                ("--hitch-behind-cg", a.hitch_behind_cg.is_some()),
                ("--trailer-track", a.trailer_track.is_some()),
                ("--hitch-angle", a.hitch_angle.is_some()),
                ("--hitch-angle-rate", a.hitch_angle_rate.is_some()),
            ] {
                if given {
                    bail!("{opt} describes a trailer, but there is none: give --trailer-length too");
                }
            }
            Vec::new()
        }
    };
    let n = lengths.len();
    let hitches = chain_list("--hitch-behind-cg", &a.hitch_behind_cg, n, |i| {
        Ok(if i == 0 { basics.cg_to_rear_axle } else { 0.0 })
    })?;
    let tracks = chain_list("--trailer-track", &a.trailer_track, n, |_| Ok(track_rear))?;
    let angles = chain_list("--hitch-angle", &a.hitch_angle, n, |_| Ok(0.0))?;
    let rates = chain_list("--hitch-angle-rate", &a.hitch_angle_rate, n, |_| Ok(0.0))?;
    let mut chain = Vec::with_capacity(n);
    for i in 0..n {
        let g = TrailerGeometry::new(hitches[i], lengths[i], tracks[i]).map_err(|e| {
            anyhow!("--trailer-length/--trailer-track/--hitch-behind-cg (trailer {}): {e}", i + 1)
        })?;
        chain.push((g, HitchState { angle: angles[i], angle_rate: rates[i] }));
    }

    let acceleration = match (&a.accel, &a.yaw_accel) {
        (None, None) => None,
        (accel, yaw_accel) => Some(BodyAcceleration {
            cg: accel.as_ref().map_or(Ok([0.0, 0.0]), |v| v.si_with(&UnitContext::default()))?,
            yaw_accel: yaw_accel.as_ref().map_or(0.0, |q| q.si()),
        }),
    };
    let case = KinematicsCase {
        vehicle: basics.name.clone(),
        convention,
        geometry,
        steer,
        motion,
        heading,
        velocity_in_earth_axes: earth,
        trailers: chain,
        acceleration,
    };
    let report = report(&case);
    crate::finite::ensure_finite(&report)?;
    sink.diagram(&a.diagram, || vdyn_viz::diagram::kinematics_diagram(&case, &report))?;
    if a.json {
        return sink.json(&report);
    }
    sink.text(&render(&report, a.constraints))
}

fn render(r: &KinematicsReport, constraints: bool) -> String {
    let axes = match r.convention {
        "sae" => "SAE J670 axes: x forward, y right; r, angles positive clockwise seen from above",
        _ => "ISO 8855 axes: x forward, y left; r, angles positive counter-clockwise seen from above",
    };
    let mut t = Table::new(format!("Wheel kinematics: {} ({})", r.vehicle, axes));
    t.num("CG to front axle a", r.cg_to_front_axle_m, "m")
        .num("CG to rear axle b", r.cg_to_rear_axle_m, "m")
        .vec("track front, rear", &[r.track_front_m, r.track_rear_m], "m")
        .vec("CG velocity, body axes", &r.cg_velocity_body_mps, "m/s");
    if let Some(v) = r.cg_velocity_earth_mps {
        t.vec("CG velocity, earth axes", &v, "m/s");
    }
    t.num("yaw rate r", r.yaw_rate_radps, "rad/s");
    if let Some(h) = r.heading_deg {
        t.num("heading ψ", h, "deg");
    }
    match r.sideslip_deg {
        Some(b) => t.num("vehicle sideslip β = atan2(v_y, v_x)", b, "deg"),
        None => t.text("vehicle sideslip β", "undefined (the CG is at rest)"),
    };
    if let Some(nu) = r.course_deg {
        t.num("course angle ν = ψ + β", nu, "deg");
    }
    for w in &r.wheels {
        let axes = if w.name.starts_with("trailer") { "trailer axes" } else { "body axes" };
        t.heading(format!(
            "{} (position {} m from {})",
            w.name,
            fmt_pos(&w.position_m),
            if w.name.starts_with("trailer") { "the hitch" } else { "the CG" }
        ));
        t.num("steer δ", w.steer_deg, "deg").vec(format!("velocity, {axes}"), &w.velocity_body, "m/s").vec(
            "velocity, wheel axes [long, lat]",
            &w.velocity_wheel_mps,
            "m/s",
        );
        if let Some(v) = w.velocity_earth {
            t.vec("velocity, earth axes", &v, "m/s");
        }
        t.num("lateral velocity", w.lateral_velocity, "m/s");
        match w.slip_angle_deg {
            Some(s) => t.num("slip angle α", s, "deg"),
            None => t.text("slip angle α", "undefined (at rest)"),
        };
        t.text(
            "no-side-slip constraint",
            if w.constraint_holds { "holds" } else { "violated (the wheel must slip sideways)" },
        );
        if let Some(acc) = w.acceleration_body_mps2 {
            t.vec("acceleration A_p, body axes", &acc, "m/s^2");
        }
        if let Some(acc) = w.acceleration_earth_mps2 {
            t.vec("acceleration A_p, earth axes", &acc, "m/s^2");
        }
    }
    for (i, tr) in r.trailers.iter().enumerate() {
        t.heading(format!("trailer {} hitch", i + 1));
        t.vec("hitch velocity, towing body axes", &tr.hitch_velocity_towing_mps, "m/s").vec(
            "hitch velocity, trailer axes",
            &tr.hitch_velocity_trailer_mps,
            "m/s",
        );
        if let Some(v) = tr.hitch_velocity_earth_mps {
            t.vec("hitch velocity, earth axes", &v, "m/s");
        }
        t.num("hitch angle γ", tr.hitch_angle_deg, "deg")
            .num("hitch angle rate γ̇", tr.hitch_angle_rate_radps, "rad/s")
            .num("γ̇ for no trailer side slip", tr.hitch_angle_rate_no_slip, "rad/s")
            .num("trailer yaw rate r + γ̇", tr.yaw_rate_radps, "rad/s");
    }
    if constraints {
        t.heading(format!(
            "No-side-slip constraints ({}; r = yaw rate, the lecture's ω; residual = lateral velocity)",
            match (r.velocity_frame, r.heading_deg) {
                ("earth", Some(h)) =>
                    format!("earth: V_X, V_Y in earth axes, heading ψ = {} deg", fmt_num(h)),
                _ => "body: v_x, v_y in body axes".to_string(),
            }
        ));
        for c in &r.constraints {
            t.text(c.name.clone(), c.equation.clone());
            t.text("", format!("i.e. {}   residual {} m/s", c.linear_form, fmt_num(c.residual_mps)));
        }
    }
    for w in &r.warnings {
        t.note(format!("warning: {w}"));
    }
    t.render()
}

fn fmt_pos(p: &[f64; 2]) -> String {
    format!("[{}, {}]", fmt_num(p[0]), fmt_num(p[1]))
}
