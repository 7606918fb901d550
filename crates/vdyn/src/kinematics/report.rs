//! The wheel-kinematics report of `vdyn kinematics`: the velocity at every wheel centre, each
//! wheel's no-side-slip constraint (as an equation with the numbers substituted, its linear form
//! and its residual), and trailers on a hitch (Karnopp & Margolis P1.11).
//!
//! Axes: SAE J670 (x forward, y right; yaw rate, heading, steer, hitch and slip angles positive
//! clockwise seen from above) or ISO 8855 (y left; all of them counter-clockwise), as the case's
//! [`Convention`] says. Velocities [m/s], rates [rad/s], angles in the report [deg].

use crate::frames::Convention;
use crate::kinematics::trailer::{
    HitchState, TrailerGeometry, TrailerKinematics, trailer_chain, trailer_constraint_coefficients,
};
use crate::kinematics::wheels::{
    AxleGeometry, PlanarMotion, SteerAngles, WheelKinematics, constraint_coefficients, four_wheels, rotate,
};
use crate::units::format_number;
use serde::Serialize;

/// What the report describes: the vehicle's geometry and steer angles, its planar motion, and
/// the trailers in chain order.
#[derive(Debug, Clone, PartialEq)]
pub struct KinematicsCase {
    /// The vehicle's name, for the report.
    pub vehicle: String,
    /// The axes of every input and output.
    pub convention: Convention,
    /// Axle positions and tracks.
    pub geometry: AxleGeometry,
    /// Road-wheel angles.
    pub steer: SteerAngles,
    /// CG velocity in body axes and yaw rate.
    pub motion: PlanarMotion,
    /// Heading [rad], when known (earth-axis velocities are reported with it).
    pub heading: Option<f64>,
    /// Whether the velocity was given in earth axes (the constraints are then written in them).
    pub velocity_in_earth_axes: bool,
    /// Each trailer's geometry and hitch state, the first hitched to the vehicle.
    pub trailers: Vec<(TrailerGeometry, HitchState)>,
    /// The body's accelerations, when given: each wheel centre's acceleration is reported.
    pub acceleration: Option<BodyAcceleration>,
}

/// The body's planar accelerations (Karnopp & Margolis ch. 2), in the case's convention.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BodyAcceleration {
    /// Absolute acceleration of the CG A_o in body axes [m/s²] (a_x = u̇ − v r, a_y = v̇ + u r).
    pub cg: [f64; 2],
    /// Yaw acceleration ṙ [rad/s²].
    pub yaw_accel: f64,
}

/// Absolute acceleration of a point fixed in the body at `position` [m] from the CG, in body
/// axes [m/s²]: Karnopp & Margolis' A_p = A_o + ω̇ × r + ω × (ω × r) with ω = r ẑ, i.e.
/// A_p = (A_ox − ṙ y − r² x, A_oy + ṙ x − r² y). The same in SAE and ISO axes (both
/// right-handed; ẑ down or up with the yaw rate's sense).
pub fn point_acceleration(a: &BodyAcceleration, yaw_rate: f64, position: [f64; 2]) -> [f64; 2] {
    let (_, acc) = crate::kinematics::rigid_body_point(&crate::kinematics::BodyPoint {
        origin_velocity: nalgebra::Vector3::zeros(),
        origin_accel: nalgebra::Vector3::new(a.cg[0], a.cg[1], 0.0),
        omega: nalgebra::Vector3::new(0.0, 0.0, yaw_rate),
        omega_dot: nalgebra::Vector3::new(0.0, 0.0, a.yaw_accel),
        position: nalgebra::Vector3::new(position[0], position[1], 0.0),
    });
    [acc.x, acc.y]
}

/// One wheel: position, steer, velocities and its no-side-slip constraint's residual.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WheelReport {
    /// `front_left`, …, `trailer_left`, `trailer2_right`, ….
    pub name: String,
    /// Position from the CG (trailer wheels: from the trailer's axle centre) [m].
    pub position_m: [f64; 2],
    /// Road-wheel angle [deg].
    pub steer_deg: f64,
    /// Wheel-centre velocity in body axes (trailer wheels: trailer axes) [m/s].
    pub velocity_body: [f64; 2],
    /// Wheel-centre velocity in wheel axes (along, across the wheel plane) [m/s].
    pub velocity_wheel_mps: [f64; 2],
    /// Wheel-centre velocity in earth axes, when the heading is known [m/s].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub velocity_earth: Option<[f64; 2]>,
    /// Velocity across the wheel plane [m/s]: zero exactly when the constraint holds.
    pub lateral_velocity: f64,
    /// Slip angle atan2(v_lat, v_long) [deg]; `None` when the wheel centre is at rest.
    pub slip_angle_deg: Option<f64>,
    /// Whether |lateral velocity| is within 1e-9 of the motion's speed scale.
    pub constraint_holds: bool,
    /// Wheel-centre acceleration A_p in body axes, when the body's accelerations are given
    /// (tractor wheels only) [m/s²].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub acceleration_body_mps2: Option<[f64; 2]>,
    /// The same in earth axes, when the heading is known too [m/s²].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub acceleration_earth_mps2: Option<[f64; 2]>,
}

/// One trailer: hitch velocities, hitch angle and rate, and the kinematic trailer equation's
/// rate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrailerReport {
    /// Hitch velocity in the towing body's axes [m/s].
    pub hitch_velocity_towing_mps: [f64; 2],
    /// Hitch velocity in the trailer's axes [m/s].
    pub hitch_velocity_trailer_mps: [f64; 2],
    /// Hitch velocity in earth axes, when the heading is known [m/s].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hitch_velocity_earth_mps: Option<[f64; 2]>,
    /// Hitch angle γ = trailer heading − towing heading [deg].
    pub hitch_angle_deg: f64,
    /// Hitch angle rate γ̇ as given [rad/s].
    pub hitch_angle_rate_radps: f64,
    /// The γ̇ at which the trailer wheels do not slip sideways [rad/s].
    pub hitch_angle_rate_no_slip: f64,
    /// Trailer yaw rate [rad/s].
    pub yaw_rate_radps: f64,
    /// Trailer heading, when the tractor's is known [deg].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub heading_deg: Option<f64>,
}

/// One no-side-slip constraint, written out.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConstraintReport {
    /// The wheel (or the trailer's wheel pair).
    pub name: String,
    /// The lecture-form equation with the numbers substituted.
    pub equation: String,
    /// The equation as a linear form in the velocity, yaw rate (and hitch rate).
    pub linear_form: String,
    /// Its residual for the given motion: the lateral velocity [m/s].
    pub residual_mps: f64,
}

/// The report of `vdyn kinematics --json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KinematicsReport {
    /// The vehicle's name.
    pub vehicle: String,
    /// `sae` or `iso`.
    pub convention: &'static str,
    /// `body` or `earth`: the axes the velocity was given in.
    pub velocity_frame: &'static str,
    /// CG to front axle a [m].
    pub cg_to_front_axle_m: f64,
    /// CG to rear axle b [m].
    pub cg_to_rear_axle_m: f64,
    /// Front track [m].
    pub track_front_m: f64,
    /// Rear track [m].
    pub track_rear_m: f64,
    /// CG velocity in body axes [m/s].
    pub cg_velocity_body_mps: [f64; 2],
    /// CG velocity in earth axes, when the heading is known [m/s].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cg_velocity_earth_mps: Option<[f64; 2]>,
    /// Yaw rate r [rad/s].
    pub yaw_rate_radps: f64,
    /// Heading ψ [deg], when known.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub heading_deg: Option<f64>,
    /// Vehicle sideslip β = atan2(v_y, v_x) [deg]: the angle from the body x axis to the CG
    /// velocity, in the convention's sense (SAE clockwise, ISO counter-clockwise); the lecture's
    /// β = ν − ψ. `None` when the CG is at rest.
    pub sideslip_deg: Option<f64>,
    /// Course angle ν = atan2(V_Y, V_X) = ψ + β (wrapped to (−180°, 180°]) [deg]: the direction of
    /// the CG velocity from the earth X axis (lecture "Vehicle kinematics"). `None` without a
    /// heading or when the CG is at rest.
    pub course_deg: Option<f64>,
    /// The four wheels, then each trailer's two.
    pub wheels: Vec<WheelReport>,
    /// The first trailer's no-slip hitch angle rate [rad/s].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hitch_angle_rate_no_slip: Option<f64>,
    /// The trailers, in chain order.
    pub trailers: Vec<TrailerReport>,
    /// Each wheel's (and trailer's) constraint.
    pub constraints: Vec<ConstraintReport>,
    /// What is doubtful about the answer, in words.
    pub warnings: Vec<String>,
}

/// `+ 1.2·r` / `− 1.2·r`, or nothing for a zero coefficient.
fn term(coef: f64, symbol: &str) -> String {
    if coef == 0.0 {
        return String::new();
    }
    let sign = if coef < 0.0 { '−' } else { '+' };
    let mag = coef.abs();
    if (mag - 1.0).abs() < 1e-15 {
        format!(" {sign} {symbol}")
    } else {
        format!(" {sign} {}·{symbol}", format_number(mag))
    }
}

fn degrees_text(x: f64) -> String {
    format!("{}°", format_number(x.to_degrees()))
}

/// `x + c` written with a proper sign.
fn plus_angle(symbol: &str, angle: f64) -> String {
    if angle == 0.0 {
        symbol.to_string()
    } else if angle < 0.0 {
        format!("{symbol} − {}", degrees_text(-angle))
    } else {
        format!("{symbol} + {}", degrees_text(angle))
    }
}

/// The lecture-form equation of a tractor wheel's constraint with numbers substituted.
fn wheel_equation(position: [f64; 2], steer: f64, earth: bool) -> String {
    let [x, y] = position;
    if earth {
        let mut s = format!("V_Y·cos({a}) − V_X·sin({a})", a = plus_angle("ψ", steer));
        if steer == 0.0 {
            s.push_str(&term(x, "r"));
        } else {
            s.push_str(&term(x, &format!("r·cos({})", degrees_text(steer))));
            s.push_str(&term(y, &format!("r·sin({})", degrees_text(steer))));
        }
        s.push_str(" = 0");
        s
    } else {
        let lat = format!("v_y{}", term(x, "r"));
        if steer == 0.0 {
            return format!("{lat} = 0");
        }
        let lon = format!("v_x{}", term(-y, "r"));
        format!("({lat})·cos({d}) − ({lon})·sin({d}) = 0", d = degrees_text(steer))
    }
}

fn trailer_equation(index: usize, g: &TrailerGeometry, gamma: f64, earth: bool) -> String {
    if index > 0 {
        // Towed by the previous trailer: its axle-centre velocity (u_x, u_y) and yaw rate r_p.
        return format!(
            "(u_y{h})·cos({c}) − u_x·sin({c}) − {l}·(r_p + γ̇) = 0   [u, r_p: the towing trailer's axle velocity and yaw rate]",
            h = term(-g.hitch_behind, "r_p"),
            c = degrees_text(gamma),
            l = format_number(g.length),
        );
    }
    if earth {
        format!(
            "V_Y·cos({a}) − V_X·sin({a}){h} − {l}·(r + γ̇) = 0",
            a = plus_angle("ψ", gamma),
            h = term(-g.hitch_behind, &format!("r·cos({})", degrees_text(gamma))),
            l = format_number(g.length),
        )
    } else {
        format!(
            "(v_y{h})·cos({c}) − v_x·sin({c}) − {l}·(r + γ̇) = 0",
            h = term(-g.hitch_behind, "r"),
            c = degrees_text(gamma),
            l = format_number(g.length),
        )
    }
}

fn linear_form(coefs: &[(f64, &str)]) -> String {
    let mut s = String::new();
    for (c, sym) in coefs {
        s.push_str(&term(*c, sym));
    }
    let s = s.trim_start();
    let s = if let Some(rest) = s.strip_prefix("+ ") {
        rest.to_string()
    } else if let Some(rest) = s.strip_prefix("− ") {
        format!("−{rest}")
    } else {
        s.to_string()
    };
    if s.is_empty() { "0 = 0".to_string() } else { format!("{s} = 0") }
}

fn wheel_out(w: &WheelKinematics, scale: f64) -> WheelReport {
    WheelReport {
        name: w.name.clone(),
        position_m: w.position,
        steer_deg: w.steer.to_degrees(),
        velocity_body: w.velocity_body,
        velocity_wheel_mps: w.velocity_wheel,
        velocity_earth: w.velocity_earth,
        lateral_velocity: w.lateral_velocity,
        slip_angle_deg: w.slip_angle.map(f64::to_degrees),
        constraint_holds: w.lateral_velocity.abs() <= 1e-9 * scale.max(1.0),
        acceleration_body_mps2: None,
        acceleration_earth_mps2: None,
    }
}

/// The report of a case: wheel and trailer velocities, constraints and warnings.
pub fn report(case: &KinematicsCase) -> KinematicsReport {
    let convention = case.convention;
    let conv_name = match convention {
        Convention::Sae => "sae",
        Convention::Iso => "iso",
    };
    let (geometry, steer, motion, heading) = (&case.geometry, &case.steer, &case.motion, case.heading);
    let earth = case.velocity_in_earth_axes;
    let chain = &case.trailers;
    let lengths: Vec<f64> = chain.iter().map(|(g, _)| g.length).collect();
    let hitches: Vec<f64> = chain.iter().map(|(g, _)| g.hitch_behind).collect();
    let yaw_rate = motion.yaw_rate;
    let (track_front, track_rear) = (geometry.track_front, geometry.track_rear);
    let wheels = four_wheels(convention, geometry, steer, motion, heading);
    let trailers: Vec<TrailerKinematics> = trailer_chain(convention, motion, heading, chain);

    let speed_scale = motion.velocity[0].hypot(motion.velocity[1])
        + yaw_rate.abs() * (geometry.wheelbase() + lengths.iter().sum::<f64>() + hitches.iter().sum::<f64>());
    let mut warnings = Vec::new();
    let mut wheel_outs: Vec<WheelReport> = wheels.iter().map(|w| wheel_out(w, speed_scale)).collect();
    if let Some(acc) = &case.acceleration {
        for w in &mut wheel_outs {
            let ap = point_acceleration(acc, yaw_rate, w.position_m);
            w.acceleration_body_mps2 = Some(ap);
            w.acceleration_earth_mps2 = heading.map(|h| rotate(ap, h));
        }
    }
    wheel_outs.extend(trailers.iter().flat_map(|t| t.wheels.iter().map(|w| wheel_out(w, speed_scale))));
    for w in &wheel_outs {
        if w.slip_angle_deg.is_none() {
            warnings.push(format!("{}: the wheel centre is at rest, so its slip angle is undefined", w.name));
        }
    }
    for (i, (_, h)) in chain.iter().enumerate() {
        if h.angle.abs() >= std::f64::consts::FRAC_PI_2 {
            warnings.push(format!(
                "trailer {}: hitch angle {} deg is beyond ±90 deg: the trailer is jackknifed",
                i + 1,
                format_number(h.angle.to_degrees())
            ));
        }
    }

    let moving = motion.velocity[0].hypot(motion.velocity[1]) > 0.0;

    // Constraints, in the frame the velocity was given in.
    let constraint_heading = if earth { heading } else { None };
    let (sx, sy) = if earth { ("V_X", "V_Y") } else { ("v_x", "v_y") };
    let mut constraints = Vec::new();
    for w in &wheels {
        let c = constraint_coefficients(w.position, w.steer, constraint_heading);
        constraints.push(ConstraintReport {
            name: w.name.clone(),
            equation: wheel_equation(w.position, w.steer, earth),
            linear_form: linear_form(&[(c.vx, sx), (c.vy, sy), (c.yaw_rate, "r")]),
            residual_mps: w.lateral_velocity,
        });
    }
    for (i, (t, (g, h))) in trailers.iter().zip(chain).enumerate() {
        let name = if i == 0 { "trailer".to_string() } else { format!("trailer{}", i + 1) };
        let linear = if i == 0 {
            let c = trailer_constraint_coefficients(g, h.angle, constraint_heading);
            linear_form(&[(c[0], sx), (c[1], sy), (c[2], "r"), (c[3], "γ̇")])
        } else {
            let c = trailer_constraint_coefficients(g, h.angle, None);
            linear_form(&[(c[0], "u_x"), (c[1], "u_y"), (c[2], "r_p"), (c[3], "γ̇")])
        };
        constraints.push(ConstraintReport {
            name: format!("{name}_left, {name}_right"),
            equation: trailer_equation(i, g, h.angle, earth),
            linear_form: linear,
            residual_mps: t.wheels.first().map_or(f64::NAN, |w| w.lateral_velocity),
        });
    }

    KinematicsReport {
        vehicle: case.vehicle.clone(),
        convention: conv_name,
        velocity_frame: if earth { "earth" } else { "body" },
        cg_to_front_axle_m: geometry.cg_to_front_axle,
        cg_to_rear_axle_m: geometry.cg_to_rear_axle,
        track_front_m: track_front,
        track_rear_m: track_rear,
        cg_velocity_body_mps: motion.velocity,
        cg_velocity_earth_mps: heading.map(|h| rotate(motion.velocity, h)),
        yaw_rate_radps: yaw_rate,
        heading_deg: heading.map(f64::to_degrees),
        sideslip_deg: moving.then(|| motion.velocity[1].atan2(motion.velocity[0]).to_degrees()),
        course_deg: heading.filter(|_| moving).map(|h| {
            let v = rotate(motion.velocity, h);
            crate::frames::course_angle(v[0], v[1]).to_degrees()
        }),
        wheels: wheel_outs,
        hitch_angle_rate_no_slip: trailers.first().map(|t| t.hitch_angle_rate_no_slip),
        trailers: trailers
            .iter()
            .zip(chain)
            .map(|(t, (_, h))| TrailerReport {
                hitch_velocity_towing_mps: t.hitch_velocity_towing,
                hitch_velocity_trailer_mps: t.hitch_velocity,
                hitch_velocity_earth_mps: t.hitch_velocity_earth,
                hitch_angle_deg: h.angle.to_degrees(),
                hitch_angle_rate_radps: h.angle_rate,
                hitch_angle_rate_no_slip: t.hitch_angle_rate_no_slip,
                yaw_rate_radps: t.yaw_rate,
                heading_deg: t.heading.map(f64::to_degrees),
            })
            .collect(),
        constraints,
        warnings,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn case(velocity: [f64; 2], heading: Option<f64>, convention: Convention) -> KinematicsCase {
        KinematicsCase {
            vehicle: "test".into(),
            convention,
            geometry: AxleGeometry {
                cg_to_front_axle: 1.2,
                cg_to_rear_axle: 1.5,
                track_front: 1.5,
                track_rear: 1.5,
            },
            steer: SteerAngles::default(),
            motion: PlanarMotion { velocity, yaw_rate: 0.1 },
            heading,
            velocity_in_earth_axes: false,
            trailers: Vec::new(),
            acceleration: None,
        }
    }

    #[test]
    fn wheel_centre_acceleration_is_a_o_plus_tangential_plus_centripetal() {
        // A_p = (A_ox − ṙ y − r² x, A_oy + ṙ x − r² y), written out here for each wheel.
        let (r, rdot, ax, ay) = (0.1, 0.3, -2.0, 4.0);
        let mut c = case([20.0, 0.5], Some(0.4), Convention::Sae);
        c.acceleration = Some(BodyAcceleration { cg: [ax, ay], yaw_accel: rdot });
        let out = report(&c);
        for w in &out.wheels {
            let [x, y] = w.position_m;
            let want = [ax - rdot * y - r * r * x, ay + rdot * x - r * r * y];
            let got = w.acceleration_body_mps2.unwrap();
            assert!((got[0] - want[0]).abs() < 1e-12 && (got[1] - want[1]).abs() < 1e-12, "{}", w.name);
            let e = w.acceleration_earth_mps2.unwrap();
            let (s, co) = 0.4f64.sin_cos();
            assert!((e[0] - (co * want[0] - s * want[1])).abs() < 1e-12);
            assert!((e[1] - (s * want[0] + co * want[1])).abs() < 1e-12);
        }
        assert!(report(&case([20.0, 0.5], None, Convention::Sae)).wheels[0].acceleration_body_mps2.is_none());
    }

    #[test]
    fn sideslip_and_course_angle() {
        // β = atan2(v_y, v_x), ν = ψ + β (wrapped), written out here.
        let (vx, vy, psi) = (20.0, 1.5, 170f64.to_radians());
        let r = report(&case([vx, vy], Some(psi), Convention::Sae));
        let beta = vy.atan2(vx);
        assert!((r.sideslip_deg.unwrap() - beta.to_degrees()).abs() < 1e-9);
        let mut nu = (psi + beta).to_degrees();
        if nu > 180.0 {
            nu -= 360.0;
        }
        assert!((r.course_deg.unwrap() - nu).abs() < 1e-9, "{:?} vs {nu}", r.course_deg);
        // Without a heading: β only. At rest: neither.
        let r = report(&case([vx, vy], None, Convention::Iso));
        assert!(r.course_deg.is_none() && r.sideslip_deg.is_some());
        let r = report(&case([0.0, 0.0], Some(psi), Convention::Sae));
        assert!(r.course_deg.is_none() && r.sideslip_deg.is_none());
    }

    #[test]
    fn equations_read_like_the_lecture() {
        // SAE front right at (a, +w/2): (v_y + a r) cos δ − (v_x − (w/2) r) sin δ.
        assert_eq!(
            wheel_equation([1.2, 0.75], 5f64.to_radians(), false),
            "(v_y + 1.2·r)·cos(5°) − (v_x − 0.75·r)·sin(5°) = 0"
        );
        assert_eq!(wheel_equation([-1.5, 0.75], 0.0, false), "v_y − 1.5·r = 0");
        assert_eq!(wheel_equation([-1.5, -0.75], 0.0, true), "V_Y·cos(ψ) − V_X·sin(ψ) − 1.5·r = 0");
        assert_eq!(linear_form(&[(-1.0, "v_x"), (0.5, "r")]), "−v_x + 0.5·r = 0");
    }
}
