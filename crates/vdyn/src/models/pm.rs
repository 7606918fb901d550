//! `pm`: the point-mass model with a friction-circle limit on the acceleration.
//!
//! Source: Althoff & Würsching, "CommonRoad: Vehicle Models", 2020, Sec. 2 (point-mass model:
//! states position and velocity, inputs the accelerations in earth axes, bounded by
//! √(a_x² + a_y²) ≤ a_max). The Python package 3.0.2 has no point-mass function, so there is no
//! number-for-number reference; vdyn clips an input outside the circle to the circle along the
//! same direction.
//!
//! Axes: earth x east, y north (as the other CommonRoad models). The reference point is the CG.
//! Equations: ẋ = v_x, ẏ = v_y, v̇ = a, with a the input after the friction-circle limit.
//!
//! # Braking and holding ([`LowSpeed::Physical`], the default)
//!
//! A point mass has no heading, so the input stays an acceleration in earth axes, and its
//! component **against the velocity** is a brake: a moving point mass splits the limited input
//! into a_t e (e = v/|v|) and the rest; if a_t < 0, |a_t| is a brake capacity B and the rest
//! drives. The brake acts through the vector form of Karnopp's stick–slip law
//! ([`super::longitudinal`]): v̇ = F − clampₙ(F + v/τ, B), where F is the driving part plus the
//! grade's pull and clampₙ limits the vector's magnitude to B. Braking therefore stops the
//! point mass and holds it (on a grade too, while g sin θ < B); it never drives it backwards.
//! In the stick phase the speed decays with τ = [`STICK_TIME`] until it is below 1 nm/s,
//! where it is frozen (Karnopp's dead band, which keeps the direction that tells the brake from
//! a drive). A point mass at exact rest has no direction of travel: an input there drives. The
//! grade θ is the road's rise along earth x (the point mass is meant to start along x, as
//! CommonRoad's core state with ψ = 0): gravity adds (−g sin θ, 0) to F.
//! [`LowSpeed::CommonRoad`] is the plain v̇ = a.
//!
//! Above the stick band on level ground the two agree bit for bit (a brake saturates at B and
//! the law is v̇ = a).

use super::longitudinal::{Grade, STICK_TIME};
use super::{
    Channel, InputRole, LowSpeed, ModelError, ModelInfo, ModelOptions, StandardOutputs, VehicleModel,
};
use crate::Vehicle;

/// Karnopp's dead band of the point mass's brake [m/s] (module docs).
const DEAD_BAND: f64 = 1e-9;

/// The description of `pm`.
pub static INFO: ModelInfo = ModelInfo {
    name: "pm",
    title: "point mass with friction-circle acceleration limit (CommonRoad PM)",
    states: &[
        Channel { name: "x", unit: "m", description: "earth x (east) of the CG" },
        Channel { name: "y", unit: "m", description: "earth y (north) of the CG" },
        Channel { name: "vx", unit: "m/s", description: "earth-x velocity" },
        Channel { name: "vy", unit: "m/s", description: "earth-y velocity" },
    ],
    inputs: &[
        Channel { name: "ax", unit: "m/s^2", description: "earth-x acceleration" },
        Channel { name: "ay", unit: "m/s^2", description: "earth-y acceleration" },
    ],
    input_roles: &[InputRole::EarthAccel, InputRole::EarthAccel],
    reference_point: "centre of gravity",
    source: "Althoff & Würsching, CommonRoad: Vehicle Models, 2020, Sec. 2",
    standstill: "accel input in earth axes; its component against the velocity brakes: stops and holds (Karnopp stick-slip), never reverses; at exact rest an input drives; grade along earth x",
};

/// The point-mass model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointMass {
    /// Radius of the acceleration circle a_max [m/s²] (`longitudinal.max_accel`).
    pub accel_max: f64,
    /// Standstill (see the module docs).
    pub low_speed: LowSpeed,
    /// The road grade's gravity components (along earth x).
    pub grade: Grade,
}

impl PointMass {
    /// Builds the model (needs only `longitudinal.max_accel`).
    pub fn new(v: &Vehicle) -> Result<Self, ModelError> {
        Ok(PointMass {
            accel_max: v.longitudinal.max_accel,
            low_speed: LowSpeed::default(),
            grade: Grade::LEVEL,
        })
    }

    /// The acceleration [m/s²] in earth axes at velocity (`vx`, `vy`) for the limited input `a`
    /// (module docs).
    #[inline]
    pub fn acceleration(&self, vx: f64, vy: f64, a: [f64; 2]) -> [f64; 2] {
        if self.low_speed == LowSpeed::CommonRoad {
            return a;
        }
        let speed = vx.hypot(vy);
        let (ex, ey) = if speed > 0.0 { (vx / speed, vy / speed) } else { (0.0, 0.0) };
        let along = a[0] * ex + a[1] * ey;
        let brake = (-along).max(0.0);
        // The driving part: the input less its braking component.
        let (fx, fy) = (a[0] + brake * ex - self.grade.along, a[1] + brake * ey);
        let gain = if speed > DEAD_BAND { 1.0 / STICK_TIME } else { 0.0 };
        let (hx, hy) = (fx + vx * gain, fy + vy * gain);
        let need = hx.hypot(hy);
        let scale = if need > brake { brake / need } else { 1.0 };
        [fx - hx * scale, fy - hy * scale]
    }

    /// The input after the friction-circle limit.
    pub fn limit(&self, u: &[f64; 2]) -> [f64; 2] {
        let a = u[0].hypot(u[1]);
        if a > self.accel_max { [u[0] * self.accel_max / a, u[1] * self.accel_max / a] } else { *u }
    }
}

impl VehicleModel for PointMass {
    type State = [f64; 4];
    type Input = [f64; 2];

    fn info(&self) -> &'static ModelInfo {
        &INFO
    }

    #[inline]
    fn derivative(&self, x: &[f64; 4], u: &[f64; 2]) -> [f64; 4] {
        let a = self.acceleration(x[2], x[3], self.limit(u));
        [x[2], x[3], a[0], a[1]]
    }

    fn configure(&mut self, options: &ModelOptions) {
        self.low_speed = options.low_speed;
        self.grade = Grade::new(options.grade);
    }

    /// The heading is the direction of the velocity (0 at rest); accelerations are resolved
    /// along and across it.
    fn outputs(&self, x: &[f64; 4], u: &[f64; 2]) -> StandardOutputs {
        let a = self.acceleration(x[2], x[3], self.limit(u));
        let speed = x[2].hypot(x[3]);
        let yaw = if speed > 0.0 { x[3].atan2(x[2]) } else { 0.0 };
        let (s, c) = yaw.sin_cos();
        let lat = -a[0] * s + a[1] * c;
        StandardOutputs {
            cg_x: x[0],
            cg_y: x[1],
            yaw,
            speed,
            yaw_rate: if speed > 0.0 { lat / speed } else { 0.0 },
            long_accel: a[0] * c + a[1] * s,
            lat_accel: lat,
            steer: 0.0,
            slip_angle: 0.0,
            hitch_angle: None,
        }
    }

    /// From `[x, y, δ, v, ψ, ψ̇, β]`: the velocity v along the course ψ + β.
    fn init(&self, core: &[f64; 7]) -> Option<[f64; 4]> {
        let course = core[4] + core[6];
        Some([core[0], core[1], core[3] * course.cos(), core[3] * course.sin()])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn friction_circle_clips_along_the_direction() {
        let m = PointMass::new(&Vehicle::preset("bmw-320i").unwrap()).unwrap(); // a_max 11.5
        let f = m.derivative(&[0.0, 0.0, 3.0, 4.0], &[30.0, 40.0]);
        assert_eq!(&f[..2], &[3.0, 4.0]);
        assert!((f[2] - 6.9).abs() < 1e-12 && (f[3] - 9.2).abs() < 1e-12);
        assert_eq!(m.derivative(&[0.0; 4], &[1.0, -2.0])[2..], [1.0, -2.0]);
    }
}
