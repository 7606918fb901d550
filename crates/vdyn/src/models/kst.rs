//! `kst`: the kinematic single-track model with one on-axle trailer, reference point at the
//! tractor's rear axle.
//!
//! Source: Althoff & Würsching, "CommonRoad: Vehicle Models", 2020, Sec. 4 (kinematic
//! single-track model with on-axle trailer), and `vehicle_dynamics_kst` of the Python package
//! 3.0.2.
//!
//! Axes as [`super::ks`]. The hitch angle α is the trailer heading minus the tractor heading,
//! positive counter-clockwise. The trailer is hitched on the tractor's rear axle (on-axle hitch);
//! its wheelbase l_wbt runs from the hitch to its axle.
//!
//! Equations: those of `ks`, and α̇ = −v (sin α / l_wbt + tan δ / L) while |α| ≤ π/2; outside
//! that range CommonRoad sets α̇ = 0 (the jack-knife stop), and so does vdyn.
//!
//! The longitudinal law is that of [`super::ks`]: a drive/brake demand with the stick–slip
//! brake and the grade in [`LowSpeed::Physical`] (the default), the acceleration itself in
//! [`LowSpeed::CommonRoad`]. The trailer adds no mass to it (the model is kinematic).

use super::constraints::InputLimits;
use super::ks::physical_accel;
use super::ks::{INPUT_ROLES, INPUTS, STEER, X, Y, YAW};
use super::longitudinal::Grade;
use super::{
    Channel, Gear, LowSpeed, ModelError, ModelInfo, ModelOptions, StandardOutputs, VehicleModel, need_group,
};
use crate::Vehicle;
use std::f64::consts::FRAC_PI_2;

/// The description of `kst`.
pub static INFO: ModelInfo = ModelInfo {
    name: "kst",
    title: "kinematic single-track with on-axle trailer (CommonRoad KST)",
    states: &[
        X,
        Y,
        STEER,
        Channel { name: "v", unit: "m/s", description: "speed of the tractor's rear axle along its heading" },
        YAW,
        Channel {
            name: "hitch_angle",
            unit: "rad",
            description: "trailer heading minus tractor heading α, positive counter-clockwise",
        },
    ],
    inputs: &INPUTS,
    input_roles: &INPUT_ROLES,
    reference_point: "tractor rear axle",
    source: "Althoff & Würsching, CommonRoad: Vehicle Models, 2020, Sec. 4; vehicle_dynamics_kst, commonroad-vehicle-models 3.0.2",
    standstill: "accel is a drive/brake demand as in ks (positive drives in the gear, negative brakes to rest and holds); kinematic at every speed; low_speed = commonroad: the acceleration itself",
};

/// The kinematic single-track model with an on-axle trailer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KinematicSingleTrackTrailer {
    /// Tractor wheelbase L [m].
    pub wheelbase: f64,
    /// CG to rear axle of the tractor b [m].
    pub cg_to_rear: f64,
    /// Trailer wheelbase l_wbt, hitch to trailer axle [m] (`trailer.wheelbase`).
    pub trailer_wheelbase: f64,
    /// Input limits.
    pub limits: InputLimits,
    /// Standstill and low speed (see [`super::ks`]).
    pub low_speed: LowSpeed,
    /// The direction a positive demand drives in.
    pub gear: Gear,
    /// The road grade's gravity components.
    pub grade: Grade,
}

impl KinematicSingleTrackTrailer {
    /// Builds the model; the vehicle needs a `[trailer]` section.
    pub fn new(v: &Vehicle) -> Result<Self, ModelError> {
        let t = need_group(v, &v.trailer, "trailer", "the kst model")?;
        Ok(KinematicSingleTrackTrailer {
            wheelbase: v.wheelbase(),
            cg_to_rear: v.cg_to_rear_axle,
            trailer_wheelbase: t.wheelbase,
            limits: InputLimits::of(v),
            low_speed: LowSpeed::default(),
            gear: Gear::default(),
            grade: Grade::LEVEL,
        })
    }
}

impl KinematicSingleTrackTrailer {
    /// CommonRoad `init_kst(init_state, alpha0)`: the first five core values unchanged, then the
    /// hitch angle α₀ [rad].
    pub fn init_with_hitch(&self, core: &[f64; 7], hitch_angle: f64) -> [f64; 6] {
        [core[0], core[1], core[2], core[3], core[4], hitch_angle]
    }
}

impl VehicleModel for KinematicSingleTrackTrailer {
    type State = [f64; 6];
    type Input = [f64; 2];

    fn info(&self) -> &'static ModelInfo {
        &INFO
    }

    #[inline]
    fn derivative(&self, x: &[f64; 6], u: &[f64; 2]) -> [f64; 6] {
        let u = match self.low_speed {
            LowSpeed::CommonRoad => self.limits.apply(x[2], x[3], u),
            LowSpeed::Physical => [
                self.limits.steering_rate(x[2], u[0]),
                physical_accel(&self.limits, self.gear, &self.grade, x[3], u[1]),
            ],
        };
        let d_alpha = if (-FRAC_PI_2..=FRAC_PI_2).contains(&x[5]) {
            -x[3] * (x[5].sin() / self.trailer_wheelbase + x[2].tan() / self.wheelbase)
        } else {
            0.0
        };
        [x[3] * x[4].cos(), x[3] * x[4].sin(), u[0], u[1], x[3] / self.wheelbase * x[2].tan(), d_alpha]
    }

    fn configure(&mut self, options: &ModelOptions) {
        self.low_speed = options.low_speed;
        self.gear = options.gear;
        self.grade = Grade::new(options.grade);
    }

    /// The steering angle is state 3 (CommonRoad's x₃ = δ).
    fn steer_angle(&self, x: &[f64; 6]) -> f64 {
        x[2]
    }

    fn outputs(&self, x: &[f64; 6], u: &[f64; 2]) -> StandardOutputs {
        let f = self.derivative(x, u);
        StandardOutputs {
            hitch_angle: Some(x[5]),
            ..super::ks::rear_axle_outputs(x, &f, self.cg_to_rear, self.wheelbase)
        }
    }

    /// CommonRoad `init_kst` with the hitch angle α₀ = 0 (the 7-value core state has none): the
    /// first five values unchanged, then α₀.
    fn init(&self, core: &[f64; 7]) -> Option<[f64; 6]> {
        Some(self.init_with_hitch(core, 0.0))
    }
}

#[cfg(test)]
#[allow(clippy::excessive_precision, reason = "reference values keep the digits CommonRoad publishes")]
mod tests {
    use super::*;

    /// CommonRoad 3.0.2 `test_derivatives.py::test_kst` (vehicle 4, u = [0.15, 0.63 g]).
    #[test]
    fn commonroad_reference_derivative() {
        let m = KinematicSingleTrackTrailer::new(&Vehicle::preset("semi-trailer-truck").unwrap()).unwrap();
        let x = [
            3.9579422297936526,
            0.0391650102771405,
            0.0378491427211811,
            16.3546957860883566,
            0.0294717351052816,
            0.0294717351052816,
        ];
        let gt = [
            16.3475935934250209,
            0.4819314886013121,
            0.1500000000000000,
            5.501539201758522,
            0.1720297150523055,
            -0.23152742969444276,
        ];
        super::super::tests_support::assert_rel(&m.derivative(&x, &[0.15, 0.63 * 9.81]), &gt, 1e-12);
    }

    #[test]
    fn straight_towing_aligns_the_trailer() {
        // Driving straight ahead, α̇ = −v sin α / l_wbt: the hitch angle decays towards zero.
        let m = KinematicSingleTrackTrailer::new(&Vehicle::preset("semi-trailer-truck").unwrap()).unwrap();
        let f = m.derivative(&[0.0, 0.0, 0.0, 10.0, 0.0, 0.3], &[0.0, 0.0]);
        assert!(f[5] < 0.0 && (f[5] + 10.0 * 0.3_f64.sin() / 8.1).abs() < 1e-12);
        // Beyond the jack-knife stop the hitch angle freezes.
        assert_eq!(m.derivative(&[0.0, 0.0, 0.0, 10.0, 0.0, 2.0], &[0.0, 0.0])[5], 0.0);
    }

    #[test]
    fn needs_a_trailer() {
        let err =
            KinematicSingleTrackTrailer::new(&Vehicle::preset("bmw-320i").unwrap()).unwrap_err().to_string();
        assert!(err.contains("trailer") && err.contains("kst"), "{err}");
    }
}
