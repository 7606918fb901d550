//! Diagrams to scale for the lecture's figures (ME5670 1–2; Gillespie ch. 1–2; Karnopp &
//! Margolis): free-body diagrams of the wheel, the pulled block and the two-axle vehicle (`loads`,
//! `limits`), the plan view of the loads on three or more wheels (`loads --wheel`), the
//! wheel-centre velocities
//! of `vdyn kinematics` with the instant centre, and the steering geometry of `vdyn steering`.
//!
//! Each function takes the library's inputs and result structs and returns a [`Figure`], which
//! is written as SVG ([`Figure::to_svg`]) or drawn into a PNG ([`Figure::to_png`]) from the same
//! shapes. Forces are drawn to one force scale [N per px], lengths to one length scale
//! [m per px], velocities to one velocity scale [m/s per px]; each figure carries a bar for each
//! scale it uses. The SVG names what each part is (see [`canvas`]), so that what is drawn can
//! be read back and checked against the numbers.

pub mod canvas;
pub mod plan;
pub mod statics;
pub mod vehicle;
pub mod wheels;

pub use canvas::Figure;
pub use plan::{SteeringTrailer, kinematics_diagram, steering_diagram};
pub use statics::{friction_diagram, wheel_diagram};
pub use vehicle::{limits_diagram, loads_diagram};
pub use wheels::wheel_loads_diagram;

#[cfg(test)]
mod tests {
    use super::canvas::{overlap, text_box};
    use super::*;
    use vdyn::Convention;
    use vdyn::kinematics::report::{KinematicsCase, report};
    use vdyn::kinematics::steering::{TurnCase, ackermann_turn, steady_trailer};
    use vdyn::kinematics::trailer::{HitchState, TrailerGeometry};
    use vdyn::kinematics::wheels::{AxleGeometry, PlanarMotion, SteerAngles};
    use vdyn::statics::{
        AxleLoadCase, FrictionBlock, Grade, LimitCase, LimitLoads, RollingBody, WheelLoadCase, axle_loads,
        limits, pull_block, roll, wheel_loads,
    };

    /// Every figure the commands draw, for a few typical cases.
    fn figures() -> Vec<(String, Figure)> {
        let mut out = Vec::new();
        for (incline, pull, torque, mu) in
            [(0.0, 30.0, 0.0, None), (0.35, 30.0, 2.0, Some(0.4)), (0.785, 0.0, 0.0, Some(0.2))]
        {
            let b = RollingBody {
                mass: 10.0,
                gravity: 9.81,
                radius: 0.3,
                inertia: 0.45,
                incline,
                pull,
                pull_height: 0.6,
                torque,
                mu_s: mu,
                mu_k: None,
                rolling_resistance_length: None,
                time: 1.0,
            };
            out.push((format!("wheel {incline}"), wheel_diagram(&b, &roll(&b).unwrap())));
        }
        for (pull, angle, incline) in
            [(50.0, 0.0, 0.0), (40.0, 0.52, 0.17), (300.0, 0.7, 0.0), (-30.0, 0.2, 0.3)]
        {
            let b = FrictionBlock {
                weight: 100.0,
                gravity: 9.81,
                pull,
                mu_s: 0.4,
                mu_k: 0.3,
                pull_angle: angle,
                incline,
            };
            out.push((format!("friction {pull}"), friction_diagram(&b, &pull_block(&b).unwrap())));
        }
        let geometry = AxleGeometry::new(1.16, 1.42, 1.39, 1.36).unwrap();
        for (convention, trailers) in [(Convention::Sae, vec![]), (Convention::Iso, vec![(8.0, 0.17)])] {
            let case = KinematicsCase {
                vehicle: "car".into(),
                convention,
                geometry,
                steer: SteerAngles::parallel(0.3, 0.0),
                motion: PlanarMotion { velocity: [5.0, 0.6], yaw_rate: 0.4 },
                heading: None,
                velocity_in_earth_axes: false,
                trailers: trailers
                    .iter()
                    .map(|&(l, g)| {
                        (TrailerGeometry::new(2.0, l, 2.0).unwrap(), HitchState { angle: g, angle_rate: 0.0 })
                    })
                    .collect(),
                acceleration: None,
            };
            out.push((format!("kinematics {convention:?}"), kinematics_diagram(&case, &report(&case))));
        }
        for (radius, k, trailer) in [(12.0, 0.0, false), (-9.0, -0.3, true), (30.0, 0.0, true)] {
            let turn = ackermann_turn(&TurnCase {
                rear_steer_ratio: k,
                ..TurnCase::front_steer(Convention::Sae, 2.7, 1.5, radius)
            })
            .unwrap();
            let tr = trailer.then(|| SteeringTrailer {
                hitch_behind_rear_axle: 0.5,
                length: 6.0,
                track: 1.8,
                steady: steady_trailer(&turn, 0.5, 6.0, 1.8).unwrap(),
            });
            out.push((format!("steering {radius}"), steering_diagram(Convention::Sae, &turn, tr.as_ref())));
        }
        for (grade, accel, drag, hitch) in
            [(0.06, -3.0, 0.0, 0.0), (0.0, 3.0, 800.0, 2000.0), (-0.1, 0.0, 300.0, 0.0)]
        {
            let case = AxleLoadCase {
                mass: 1500.0,
                gravity: 9.81,
                cg_to_front_axle: 1.2,
                cg_to_rear_axle: 1.5,
                cg_height: 0.55,
                grade: Grade::exact(grade),
                accel,
                drag,
                drag_height: 0.6,
                hitch_x: hitch,
                hitch_z: hitch / 4.0,
                hitch_height: 0.5,
                hitch_behind_rear: 1.0,
            };
            out.push((format!("loads {grade}"), loads_diagram(&case, &axle_loads(&case).unwrap())));
        }
        for (mu, grade, extra) in
            [(0.9, 0.0, false), (0.9, -0.09, false), (0.9, 0.06, true), (0.3, 0.1, true)]
        {
            let mut case = LimitCase::level(1500.0, 9.81, 1.2, 1.5, 0.55, mu).on_grade(Grade::exact(grade));
            if extra {
                case.loads = LimitLoads {
                    drag: 800.0,
                    drag_height: 0.6,
                    hitch_x: 2000.0,
                    hitch_z: 500.0,
                    hitch_height: 0.5,
                    hitch_behind_rear: 1.0,
                    rolling_resistance: 0.015,
                };
            }
            let r = limits(&case).unwrap();
            out.push((format!("limits {mu} {grade} {extra}"), limits_diagram(&case, &r)));
        }
        let rectangle = vec![(1.2, -0.75), (1.2, 0.75), (-1.5, -0.75), (-1.5, 0.75)];
        let three = vec![(1.0, -0.05), (-0.8, 0.55), (-0.8, -0.65)];
        let corner = vec![(0.2, 0.1), (0.2, -1.9), (-3.8, 0.1), (-3.8, -1.9)];
        let five = vec![(1.2, -0.75), (1.2, 0.75), (-1.5, -0.75), (-1.5, 0.75), (0.3, 0.9)];
        for (positions, ax, ay, grade, drag) in [
            (rectangle.clone(), 2.0, 4.0, 0.0, 0.0),
            (rectangle, 0.0, 20.0, 0.0, 0.0),
            (three.clone(), 0.0, 0.0, 0.0, 0.0),
            (three, 3.0, -2.0, 0.1, 400.0),
            (corner, 0.0, 0.0, 0.0, 0.0),
            (five, 4.0, 5.0, -0.05, 300.0),
        ] {
            let case = WheelLoadCase {
                cg_height: 0.5,
                accel: ax,
                lateral_accel: ay,
                grade: Grade::exact(grade),
                drag,
                drag_height: 0.6,
                ..WheelLoadCase::at_rest(1000.0, 9.81, positions)
            };
            let r = wheel_loads(&case).unwrap();
            out.push((format!("wheels {ax} {ay} {grade}"), wheel_loads_diagram(&case, &r)));
        }
        out
    }

    #[test]
    fn no_two_labels_of_any_figure_overlap() {
        for (name, f) in figures() {
            let boxes: Vec<([f64; 4], String)> = f
                .groups
                .iter()
                .flat_map(|g| g.items.iter())
                .filter_map(|it| match &it.shape {
                    canvas::Shape::Text { text, .. } => text_box(it).map(|b| (b, text.clone())),
                    _ => None,
                })
                .collect();
            for (i, (a, ta)) in boxes.iter().enumerate() {
                for (b, tb) in &boxes[i + 1..] {
                    assert!(!overlap(a, b), "{name}: `{ta}` overlaps `{tb}`");
                }
            }
            // Everything on the canvas.
            for (b, t) in &boxes {
                assert!(
                    b[0] >= 0.0 && b[1] >= 0.0 && b[2] <= f64::from(f.width) && b[3] <= f64::from(f.height),
                    "{name}: `{t}` off the canvas"
                );
            }
        }
    }
}
