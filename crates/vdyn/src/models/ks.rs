//! `ks`: the kinematic single-track model, reference point at the rear axle.
//!
//! Source: Althoff & Würsching, "CommonRoad: Vehicle Models", 2020, Sec. 3 (kinematic
//! single-track model), and `vehicle_dynamics_ks` of the Python package 3.0.2.
//!
//! Axes: earth x east, y north (ISO 8855 earth axes); yaw ψ counter-clockwise from x; steering
//! angle δ positive to the left. The states x, y, v are those of the **rear axle** (see
//! [`super::convert`] for the shift to the CG).
//!
//! Equations (no tire slip, the rear axle moves along the heading):
//! ẋ = v cos ψ, ẏ = v sin ψ, δ̇ = u₁, v̇ = a, ψ̇ = v tan δ / L, with u₁ after
//! [`InputLimits`]. Valid at every speed, forward and reverse.
//!
//! The longitudinal law a:
//! - [`LowSpeed::Physical`] (the default): u₂ is a drive/brake demand
//!   ([`super::longitudinal`]): a = u₂ driving in the selected gear, a brake of capacity |u₂|
//!   against the motion through Karnopp's stick–slip law, and −g sin θ on a grade θ. A brake
//!   stops the vehicle and holds it; reversing needs the reverse gear. The model has no tires,
//!   so the brake's capacity is limited by a_max only. Above the stick band
//!   (|v| ≥ 2|u₂|τ ≈ 0.16 m/s for 8 m/s²) and on level ground this is CommonRoad's a = u₂ bit for
//!   bit; the model has no other low-speed band: it is kinematic at every speed.
//! - [`LowSpeed::CommonRoad`]: a = u₂ after CommonRoad's acceleration constraints (a negative
//!   u₂ reverses the vehicle once it stops, down to v_min).

use super::constraints::InputLimits;
use super::longitudinal::{Demand, Grade, stick_slip};
use super::{
    Channel, Gear, InputRole, LowSpeed, ModelError, ModelInfo, ModelOptions, StandardOutputs, VehicleModel,
};
use crate::Vehicle;
use crate::math::pow2;

pub(crate) const X: Channel =
    Channel { name: "x", unit: "m", description: "earth x (east) of the reference point" };
pub(crate) const Y: Channel =
    Channel { name: "y", unit: "m", description: "earth y (north) of the reference point" };
pub(crate) const STEER: Channel =
    Channel { name: "steer", unit: "rad", description: "front road-wheel steering angle δ, positive left" };
pub(crate) const YAW: Channel =
    Channel { name: "yaw", unit: "rad", description: "yaw angle ψ from earth x, counter-clockwise" };
pub(crate) const YAW_RATE: Channel =
    Channel { name: "yaw_rate", unit: "rad/s", description: "yaw rate ψ̇, positive counter-clockwise" };
pub(crate) const SLIP: Channel = Channel {
    name: "slip",
    unit: "rad",
    description: "CG slip angle β of the velocity from body x, positive left",
};
pub(crate) const INPUTS: [Channel; 2] = [
    Channel { name: "steer_rate", unit: "rad/s", description: "steering angle velocity v_δ, positive left" },
    Channel {
        name: "accel",
        unit: "m/s^2",
        description: "longitudinal demand: positive drives in the selected gear, negative brakes (CommonRoad low speed: the acceleration, positive forward)",
    },
];

/// The roles of [`INPUTS`]: steering rate, longitudinal demand.
pub(crate) const INPUT_ROLES: [InputRole; 2] = [InputRole::SteerRate, InputRole::LongitudinalAccel];

/// The description of `ks`.
pub static INFO: ModelInfo = ModelInfo {
    name: "ks",
    title: "kinematic single-track (CommonRoad KS)",
    states: &[
        X,
        Y,
        STEER,
        Channel { name: "v", unit: "m/s", description: "speed of the rear axle along the heading" },
        YAW,
    ],
    inputs: &INPUTS,
    input_roles: &INPUT_ROLES,
    reference_point: "rear axle",
    source: "Althoff & Würsching, CommonRoad: Vehicle Models, 2020, Sec. 3; vehicle_dynamics_ks, commonroad-vehicle-models 3.0.2",
    standstill: "accel is a drive/brake demand: positive drives in the gear (reverse gear: backwards), negative brakes to rest and holds (Karnopp stick-slip), on a grade too; kinematic at every speed; low_speed = commonroad: the acceleration itself",
};

/// The kinematic single-track model (rear-axle reference).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KinematicSingleTrack {
    /// Wheelbase L [m].
    pub wheelbase: f64,
    /// CG to rear axle b [m] (for the outputs at the CG).
    pub cg_to_rear: f64,
    /// Input limits.
    pub limits: InputLimits,
    /// Standstill and low speed (see the module docs).
    pub low_speed: LowSpeed,
    /// The direction a positive demand drives in.
    pub gear: Gear,
    /// The road grade's gravity components.
    pub grade: Grade,
}

impl KinematicSingleTrack {
    /// Builds the model from a vehicle (needs only geometry and limits).
    pub fn new(v: &Vehicle) -> Result<Self, ModelError> {
        Ok(KinematicSingleTrack {
            wheelbase: v.wheelbase(),
            cg_to_rear: v.cg_to_rear_axle,
            limits: InputLimits::of(v),
            low_speed: LowSpeed::default(),
            gear: Gear::default(),
            grade: Grade::LEVEL,
        })
    }

    /// The same model with other options (see [`VehicleModel::configure`]).
    pub fn with_options(mut self, options: &ModelOptions) -> Self {
        self.configure(options);
        self
    }
}

impl VehicleModel for KinematicSingleTrack {
    type State = [f64; 5];
    type Input = [f64; 2];

    fn info(&self) -> &'static ModelInfo {
        &INFO
    }

    #[inline]
    fn derivative(&self, x: &[f64; 5], u: &[f64; 2]) -> [f64; 5] {
        let u = match self.low_speed {
            LowSpeed::CommonRoad => self.limits.apply(x[2], x[3], u),
            LowSpeed::Physical => [
                self.limits.steering_rate(x[2], u[0]),
                physical_accel(&self.limits, self.gear, &self.grade, x[3], u[1]),
            ],
        };
        [x[3] * x[4].cos(), x[3] * x[4].sin(), u[0], u[1], x[3] / self.wheelbase * x[2].tan()]
    }

    fn configure(&mut self, options: &ModelOptions) {
        self.low_speed = options.low_speed;
        self.gear = options.gear;
        self.grade = Grade::new(options.grade);
    }

    /// CG outputs from the rear-axle state: the CG velocity in body axes is (v, b ψ̇), so its
    /// acceleration is a_x = v̇ − b ψ̇², a_y = b ψ̈ + v ψ̇ with ψ̈ = (v̇ tan δ + v δ̇ / cos²δ) / L.
    /// The steering angle is state 3 (CommonRoad's x₃ = δ).
    fn steer_angle(&self, x: &[f64; 5]) -> f64 {
        x[2]
    }

    fn outputs(&self, x: &[f64; 5], u: &[f64; 2]) -> StandardOutputs {
        let f = self.derivative(x, u);
        rear_axle_outputs(x, &f, self.cg_to_rear, self.wheelbase)
    }

    /// CommonRoad `init_ks`: the first five values, unchanged (no reference-point shift).
    fn init(&self, core: &[f64; 7]) -> Option<[f64; 5]> {
        Some([core[0], core[1], core[2], core[3], core[4]])
    }
}

/// The physical longitudinal law of the kinematic models (module docs): the demand `u` resolved
/// in `gear` at speed `v`, the grade's pull, the brake through the stick–slip law [m/s²].
#[inline(always)]
pub(crate) fn physical_accel(limits: &InputLimits, gear: Gear, grade: &Grade, v: f64, u: f64) -> f64 {
    let d = Demand::resolve(limits, gear, v, u);
    stick_slip(v, d.drive - grade.along, d.brake, 1.0).0
}

/// Standard outputs of a rear-axle kinematic state `[x, y, δ, v, ψ, …]` and its derivative.
pub(crate) fn rear_axle_outputs(x: &[f64], f: &[f64], b: f64, l: f64) -> StandardOutputs {
    let cg = super::convert::rear_axle_to_cg(&[x[0], x[1], x[2], x[3], x[4]], b, l);
    let yaw_rate = f[4];
    let yaw_accel = (f[3] * x[2].tan() + x[3] * f[2] / x[2].cos().powi(2)) / l;
    StandardOutputs {
        cg_x: cg[0],
        cg_y: cg[1],
        yaw: x[4],
        speed: cg[3],
        yaw_rate,
        long_accel: f[3] - b * yaw_rate * yaw_rate,
        lat_accel: b * yaw_accel + x[3] * yaw_rate,
        steer: x[2],
        slip_angle: super::convert::kinematic_slip_angle(x[2], b, l),
        hitch_angle: None,
    }
}

/// The kinematic single-track right-hand side about the **CG** (CommonRoad
/// `vehicle_dynamics_ks_cog`), used by `st`, `std` and `mb` at low speed: with
/// β = atan(b tan δ / L), ẋ = v cos(β + ψ), ẏ = v sin(β + ψ), δ̇ = u₁, v̇ = u₂,
/// ψ̇ = v cos β tan δ / L. The constraints are applied again, as CommonRoad does (they are
/// idempotent).
pub(crate) fn ks_cog(limits: &InputLimits, b: f64, lwb: f64, x: &[f64], u: &[f64; 2]) -> [f64; 5] {
    let u = limits.apply(x[2], x[3], u);
    let beta = (x[2].tan() * b / lwb).atan();
    [x[3] * (beta + x[4]).cos(), x[3] * (beta + x[4]).sin(), u[0], u[1], x[3] * beta.cos() * x[2].tan() / lwb]
}

/// The slip-angle rate and yaw acceleration of the kinematic model about the CG, as CommonRoad's
/// `st`, `std` and `mb` use below their switching speed:
/// β̇ = b u₁ / (L cos²δ (1 + (tan²δ · b/L)²)) and
/// ψ̈ = (u₂ cos β tan δ − v sin β β̇ tan δ + v cos β u₁ / cos²δ) / L.
///
/// (CommonRoad writes `(tan²δ · b/L)²` where the derivative of atan(b tan δ / L) has
/// `(tan δ · b/L)²`; reproduced as published.)
pub(crate) fn ks_cog_beta_yaw(b: f64, lwb: f64, steer: f64, v: f64, beta: f64, u: &[f64; 2]) -> (f64, f64) {
    // CommonRoad writes `** 2`: the platform's pow, bit for bit (see `math::pow2`).
    let c2 = pow2(steer.cos());
    let t = steer.tan();
    let d_beta = (b * u[0]) / (lwb * c2 * (1.0 + pow2(pow2(t) * b / lwb)));
    let dd_psi =
        1.0 / lwb * (u[1] * beta.cos() * t - v * beta.sin() * d_beta * t + v * beta.cos() * u[0] / c2);
    (d_beta, dd_psi)
}

/// The relaxation time [s] with which the physical low-speed band pulls a dynamic model's slip
/// angle, yaw rate, lateral velocities and wheel speeds onto their kinematic values (on top of
/// following the kinematic values' exact rates): a state that starts inconsistent, such as
/// CommonRoad's core state at full lock with β = 0, is consistent within 0.1 s, long before the
/// hand-over to the dynamic model. CommonRoad's `std` relaxes its wheel speeds with the same
/// 0.02 s.
pub(crate) const RELAX_TIME: f64 = 0.02;

/// The kinematic single track about the CG with exact derivatives (rolling without lateral
/// slip): CG slip angle β_k = atan(l_r tan δ / L) and its rate
/// β̇_k = l_r δ̇ / (L cos²δ (1 + (l_r tan δ / L)²)); yaw rate r_k = v cos β_k tan δ / L and its
/// rate ṙ_k = (v̇ cos β_k tan δ − v sin β_k β̇_k tan δ + v cos β_k δ̇ / cos²δ) / L, for the CG
/// speed v (signed) and its rate v̇. (CommonRoad's `ks_cog_beta_yaw` has (tan²δ · l_r/L)² where
/// the derivative of the arctangent has (tan δ · l_r/L)²; the physical formulation uses the
/// derivative.)
#[derive(Debug, Clone, Copy)]
pub(crate) struct KinematicCg {
    /// β_k [rad].
    pub beta: f64,
    /// β̇_k [rad/s].
    pub beta_rate: f64,
    /// r_k [rad/s].
    pub yaw_rate: f64,
    /// ṙ_k [rad/s²].
    pub yaw_accel: f64,
}

impl KinematicCg {
    #[inline(always)]
    pub(crate) fn new(lr: f64, lwb: f64, steer: f64, steer_rate: f64, v: f64, v_dot: f64) -> Self {
        let t = steer.tan();
        let c2 = steer.cos().powi(2);
        let q = t * lr / lwb;
        let beta = q.atan();
        let beta_rate = lr * steer_rate / (lwb * c2 * (1.0 + q * q));
        let (sb, cb) = beta.sin_cos();
        let yaw_rate = v * cb * t / lwb;
        let yaw_accel = (v_dot * cb * t - v * sb * beta_rate * t + v * cb * steer_rate / c2) / lwb;
        KinematicCg { beta, beta_rate, yaw_rate, yaw_accel }
    }

    /// The slip-angle rate and yaw acceleration that follow the kinematic values and relax the
    /// states `beta`, `yaw_rate` onto them with [`RELAX_TIME`].
    #[inline(always)]
    pub(crate) fn relaxed(&self, beta: f64, yaw_rate: f64) -> (f64, f64) {
        (
            self.beta_rate + (self.beta - beta) * (1.0 / RELAX_TIME),
            self.yaw_accel + (self.yaw_rate - yaw_rate) * (1.0 / RELAX_TIME),
        )
    }
}

#[cfg(test)]
#[allow(clippy::excessive_precision, reason = "reference values keep the digits CommonRoad publishes")]
mod tests {
    use super::*;

    /// CommonRoad 3.0.2 `unit_tests/test_derivatives.py::test_ks` (vehicle 2, u = [0.15, 0.63 g]).
    #[test]
    fn commonroad_reference_derivative() {
        let m = KinematicSingleTrack::new(&Vehicle::preset("bmw-320i").unwrap()).unwrap();
        let x = [
            3.9579422297936526,
            0.0391650102771405,
            0.0378491427211811,
            16.3546957860883566,
            0.0294717351052816,
        ];
        let gt = [
            16.3475935934250209,
            0.4819314886013121,
            0.1500000000000000,
            5.1464424102339752,
            0.2401426578627629,
        ];
        let f = m.derivative(&x, &[0.15, 0.63 * 9.81]);
        super::super::tests_support::assert_rel(&f, &gt, 1e-12);
    }

    #[test]
    fn cg_acceleration_on_a_steady_circle_is_centripetal() {
        // Steady circle (δ̇ = v̇ = 0): the CG runs on radius ρ = sqrt(R² + b²) at speed ω ρ, so its
        // acceleration points to the centre with magnitude ω² ρ; in body axes (−ω² b, ω² R).
        let m = KinematicSingleTrack::new(&Vehicle::preset("bmw-320i").unwrap()).unwrap();
        let (d, v) = (0.1_f64, 8.0);
        let o = m.outputs(&[0.0, 0.0, d, v, 0.3], &[0.0, 0.0]);
        let r = m.wheelbase / d.tan();
        let w = v / r;
        assert!((o.long_accel + w * w * m.cg_to_rear).abs() < 1e-12, "{o:?}");
        assert!((o.lat_accel - w * w * r).abs() < 1e-12, "{o:?}");
        assert!((o.speed - w * (r * r + m.cg_to_rear * m.cg_to_rear).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn circle_radius_is_wheelbase_over_tan_steer() {
        // Closed form: R = L / tan δ, so ψ̇ = v / R.
        let m = KinematicSingleTrack::new(&Vehicle::preset("ford-escort").unwrap()).unwrap();
        let (d, v) = (0.2_f64, 5.0);
        let f = m.derivative(&[0.0, 0.0, d, v, 0.0], &[0.0, 0.0]);
        assert!((f[4] - v / (m.wheelbase / d.tan())).abs() < 1e-12);
    }
}
