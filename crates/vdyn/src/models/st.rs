//! `st`: the single-track (bicycle) model with linear tires and load transfer, reference point at
//! the CG; the kinematic single-track model about the CG below 0.1 m/s.
//!
//! Source: Althoff & Würsching, "CommonRoad: Vehicle Models", 2020, Sec. 5 (single-track model),
//! and `vehicle_dynamics_st` of the Python package 3.0.2 (last revision 17 Nov 2020).
//!
//! Axes as [`super::ks`]; the slip angle β of the CG velocity is positive to the left.
//!
//! Parameters as CommonRoad derives them: friction μ = `tire.p_dy1`, cornering stiffness per
//! unit load C_S = −`tire.p_ky1`/`tire.p_dy1` [1/rad] front and rear, l_f = a, l_r = b, the height
//! h = `multibody.sprung_cg_height` (CommonRoad's `h_s`, not `cg_height`), m, I_z, g = 9.81 m/s².
//!
//! For |v| ≥ 0.1 m/s:
//! ψ̈ = −μm/(v I_z L)·(l_f² C_S (g l_r − u₂h) + l_r² C_S (g l_f + u₂h))·ψ̇
//!     + μm/(I_z L)·(l_r C_S (g l_f + u₂h) − l_f C_S (g l_r − u₂h))·β
//!     + μm/(I_z L)·l_f C_S (g l_r − u₂h)·δ,
//! β̇ = (μ/(v² L)·(C_S (g l_f + u₂h) l_r − C_S (g l_r − u₂h) l_f) − 1)·ψ̇
//!     − μ/(v L)·(C_S (g l_f + u₂h) + C_S (g l_r − u₂h))·β + μ/(v L)·C_S (g l_r − u₂h)·δ.
//!
//! # Standstill and low speed
//!
//! [`LowSpeed::CommonRoad`]: for |v| < 0.1 m/s the first five derivatives are those of the
//! kinematic model about the CG and ψ̈, β̇ those of its kinematics (`ks_cog_beta_yaw`); the
//! switch is discontinuous, exactly as in CommonRoad; there is no division by zero at v = 0,
//! and reversing (v ≤ −0.1 m/s) uses the dynamic equations with v < 0, as CommonRoad does (whose
//! linear tires then push along the lateral sliding instead of against it: the reversing car
//! spins). u₂ is the acceleration v̇ itself.
//!
//! [`LowSpeed::Physical`] (the default), vdyn's, on the same seven states:
//! - **Longitudinal**: u₂ is a drive/brake demand ([`super::longitudinal`]): v̇ is the drive in
//!   the selected gear, the stick–slip brake and −g sin θ on a grade θ; the load transfer uses
//!   the tires' longitudinal force per unit mass (drive less the brake force actually supplied),
//!   and the normal loads g cos θ. A brake stops the car and holds it, never reverses it.
//! - **Kinematic band** (|v| ≤ 0.5 m/s): β and ψ̇ follow the kinematic single track's
//!   β_k = atan(l_r tan δ/L) and r_k = v cos β_k tan δ/L with their exact rates, and relax onto
//!   them with a 0.02 s time constant (a state that starts off them, such as a core state at
//!   full lock with β = 0, is on them long before the hand-over). A parked car that steers
//!   does not move (v = 0 gives r_k = 0 and ẋ = ẏ = 0); through v = 0 the yaw rate is the
//!   kinematic one, proportional to v.
//! - **Hand-over** (0.5 to 1 m/s, [`LOW_SPEED_BAND`]): ψ̈ and β̇ are the smoothstep blend of
//!   the dynamic and the relaxed kinematic ones; every other derivative is the same in both,
//!   so no state and not the reference point jumps.
//! - **Dynamic** (|v| ≥ 1 m/s): CommonRoad's equations. Reversing, the linear tire forces are
//!   CommonRoad's times sgn v: a tire's lateral force opposes its lateral sliding velocity
//!   v_y,w whatever the rolling direction, F_y = −C v_y,w/|v_x,w|, where CommonRoad's
//!   v_y,w/v_x,w flips sign with v. Forward on level ground with the same demand the derivative
//!   is CommonRoad's bit for bit (checked on CommonRoad's own cases in the tests).
//!
//! The band edges keep the dynamic equations away from the speeds where their 1/v tire terms
//! make them stiff (at 0.1 m/s, CommonRoad's switch, the fastest mode is about −4000 1/s, at the
//! edge of RK4's stability at 1 ms; at 1 m/s about −400 1/s).
//!
//! Arithmetic: by default ([`Arithmetic::Fast`]) the dynamic equations are evaluated regrouped
//! around one reciprocal 1/v with [`crate::math::sin_cos`] (`SingleTrack::dynamic_fast`);
//! [`Arithmetic::Parity`] evaluates the expressions above as CommonRoad writes them, bit for bit.
//! The physical low-speed band and reversing are evaluated in the published form in either.

use super::constraints::InputLimits;
use super::ks::{
    INPUT_ROLES, INPUTS, KinematicCg, SLIP, STEER, X, Y, YAW, YAW_RATE, ks_cog, ks_cog_beta_yaw,
};
use super::longitudinal::{Demand, Grade, handover_weight, stick_slip};
use super::{
    Arithmetic, Channel, Gear, LowSpeed, ModelError, ModelInfo, ModelOptions, StandardOutputs, VehicleModel,
    need, need_group,
};
use crate::Vehicle;

/// CommonRoad's gravity constant [m/s²]: the models' g, which is the tool's one gravity constant.
pub(crate) const G: f64 = crate::units::DEFAULT_GRAVITY;

/// The description of `st`.
pub static INFO: ModelInfo = ModelInfo {
    name: "st",
    title: "single-track with linear tires (CommonRoad ST)",
    states: &[
        X,
        Y,
        STEER,
        Channel { name: "v", unit: "m/s", description: "speed of the CG (magnitude of its velocity)" },
        YAW,
        YAW_RATE,
        SLIP,
    ],
    inputs: &INPUTS,
    input_roles: &INPUT_ROLES,
    reference_point: "centre of gravity",
    source: "Althoff & Würsching, CommonRoad: Vehicle Models, 2020, Sec. 5; vehicle_dynamics_st, commonroad-vehicle-models 3.0.2",
    standstill: "accel is a drive/brake demand (positive drives in the gear, negative brakes to rest and holds, v' = demand); kinematic single track below 0.5 m/s, smooth hand-over to CommonRoad's equations by 1 m/s; reverse-correct tire forces; low_speed = commonroad: CommonRoad's switch at 0.1 m/s",
};

/// The single-track model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingleTrack {
    /// Friction coefficient μ [-].
    pub mu: f64,
    /// Front cornering stiffness per unit normal load C_Sf [1/rad].
    pub c_sf: f64,
    /// Rear cornering stiffness per unit normal load C_Sr [1/rad].
    pub c_sr: f64,
    /// CG to front axle l_f [m].
    pub lf: f64,
    /// CG to rear axle l_r [m].
    pub lr: f64,
    /// CG height h [m] (CommonRoad `h_s`).
    pub h: f64,
    /// Mass m [kg].
    pub mass: f64,
    /// Yaw moment of inertia I_z [kg·m²].
    pub yaw_inertia: f64,
    /// Input limits.
    pub limits: InputLimits,
    /// Standstill and low speed (see the module docs).
    pub low_speed: LowSpeed,
    /// The direction a positive demand drives in ([`LowSpeed::Physical`]).
    pub gear: Gear,
    /// The road grade's gravity components ([`LowSpeed::Physical`]).
    pub grade: Grade,
    /// How to evaluate the right-hand side ([`Arithmetic::Fast`] unless asked otherwise).
    pub arithmetic: Arithmetic,
}

/// The low-speed band of the physical `st` [m/s]: kinematic below 0.5 m/s, dynamic above
/// 1 m/s, the smoothstep blend of the two between. At 1 m/s the dynamic model's fastest mode
/// is about −400 1/s (the tire terms scale with 1/v), well inside the stability region of RK4
/// and explicit Euler at the 1 ms default step.
pub const LOW_SPEED_BAND: (f64, f64) = (0.5, 1.0);

impl SingleTrack {
    /// The same model with another low-speed treatment.
    pub fn with_low_speed(mut self, low_speed: LowSpeed) -> Self {
        self.low_speed = low_speed;
        self
    }

    /// The same model with another way of evaluating it.
    pub fn with_arithmetic(mut self, arithmetic: Arithmetic) -> Self {
        self.arithmetic = arithmetic;
        self
    }

    /// The same model with other options (see [`VehicleModel::configure`]).
    pub fn with_options(mut self, options: &ModelOptions) -> Self {
        self.configure(options);
        self
    }

    /// Every case but the fast dynamic ones: CommonRoad's low speed and parity arithmetic, the
    /// physical low-speed band and reversing.
    #[inline(never)]
    fn derivative_general(&self, x: &[f64; 7], u: &[f64; 2]) -> [f64; 7] {
        match self.low_speed {
            LowSpeed::CommonRoad => {
                let u = self.limits.apply(x[2], x[3], u);
                if x[3].abs() < 0.1 { self.kinematic(x, &u) } else { self.dynamic(x, u[0], u[1], u[1], G) }
            }
            LowSpeed::Physical => self.physical(x, u),
        }
    }

    /// CommonRoad's kinematic model about the CG (below 0.1 m/s).
    fn kinematic(&self, x: &[f64; 7], u: &[f64; 2]) -> [f64; 7] {
        let lwb = self.lf + self.lr;
        let f = ks_cog(&self.limits, self.lr, lwb, x, u);
        let (d_beta, dd_psi) = ks_cog_beta_yaw(self.lr, lwb, x[2], x[3], x[6], u);
        [f[0], f[1], f[2], f[3], f[4], dd_psi, d_beta]
    }

    /// The dynamic equations as CommonRoad writes them, with steering rate `rate`, speed rate
    /// `accel`, the acceleration `load_accel` that transfers load (CommonRoad: both u₂) and the
    /// gravity normal to the road `g`.
    fn dynamic(&self, x: &[f64; 7], rate: f64, accel: f64, load_accel: f64, g: f64) -> [f64; 7] {
        let (mu, m, i, lf, lr, h) = (self.mu, self.mass, self.yaw_inertia, self.lf, self.lr, self.h);
        let (csf, csr) = (self.c_sf, self.c_sr);
        let v = x[3];
        let front = g * lr - load_accel * h;
        let rear = g * lf + load_accel * h;
        let dd_psi = -mu * m / (v * i * (lr + lf)) * (lf * lf * csf * front + lr * lr * csr * rear) * x[5]
            + mu * m / (i * (lr + lf)) * (lr * csr * rear - lf * csf * front) * x[6]
            + mu * m / (i * (lr + lf)) * lf * csf * front * x[2];
        let d_beta = (mu / (v * v * (lr + lf)) * (csr * rear * lr - csf * front * lf) - 1.0) * x[5]
            - mu / (v * (lr + lf)) * (csr * rear + csf * front) * x[6]
            + mu / (v * (lr + lf)) * (csf * front) * x[2];
        [x[3] * (x[6] + x[4]).cos(), x[3] * (x[6] + x[4]).sin(), rate, accel, x[5], dd_psi, d_beta]
    }

    /// The dynamic equations (|v| ≥ 0.1 m/s) in [`Arithmetic::Fast`]: the same equations as
    /// [`SingleTrack::dynamic`] regrouped around one reciprocal 1/v, with F = C_Sf (g l_r − a h)
    /// and R = C_Sr (g l_f + a h):
    /// ψ̈ = μm/(I_z L)·(−(l_f² F + l_r² R) ψ̇/v + (l_r R − l_f F) β + l_f F δ),
    /// β̇ = (μ/L·(l_r R − l_f F)/v² − 1) ψ̇ − μ/L·((R + F) β − F δ)/v,
    /// and CommonRoad's power limit a_max v_S/v taken as a_max v_S · (1/v). The parameter groups
    /// depend on the model alone, so the compiler hoists them out of an integration loop.
    #[inline(always)]
    fn dynamic_fast(&self, x: &[f64; 7], u: &[f64; 2]) -> [f64; 7] {
        let inv_v = 1.0 / x[3];
        let l = &self.limits;
        let rate = l.steering_rate(x[2], u[0]);
        let accel = l.acceleration_given_inverse_speed(x[3], inv_v, u[1]);
        self.dynamic_fast_core(x, inv_v, rate, accel, accel, G)
    }

    /// The physical model above its low-speed band, forward, in [`Arithmetic::Fast`]: the
    /// demand resolved with the same reciprocal, then [`SingleTrack::dynamic_fast`]'s equations.
    /// On level ground this is `dynamic_fast` bit for bit.
    #[inline(always)]
    fn physical_fast(&self, x: &[f64; 7], u: &[f64; 2]) -> [f64; 7] {
        let inv_v = 1.0 / x[3];
        let l = &self.limits;
        let rate = l.steering_rate(x[2], u[0]);
        let d = Demand::resolve_given_inverse_speed(l, self.gear, x[3], inv_v, u[1]);
        let (accel, applied) = stick_slip(x[3], d.drive - self.grade.along, d.brake, 1.0);
        self.dynamic_fast_core(x, inv_v, rate, accel, d.drive - applied, self.grade.normal)
    }

    #[inline(always)]
    fn dynamic_fast_core(
        &self,
        x: &[f64; 7],
        inv_v: f64,
        rate: f64,
        accel: f64,
        load: f64,
        g: f64,
    ) -> [f64; 7] {
        let (steer, v, yaw, yaw_rate, slip) = (x[2], x[3], x[4], x[5], x[6]);
        let (lf, lr) = (self.lf, self.lr);
        let yaw_gain = self.mu * self.mass / (self.yaw_inertia * (lf + lr));
        let slip_gain = self.mu / (lf + lr);
        let front = self.c_sf * (g * lr - load * self.h);
        let rear = self.c_sr * (g * lf + load * self.h);
        let balance = lr * rear - lf * front;
        let dd_psi = yaw_gain
            * (balance * slip + lf * front * steer - (lf * lf * front + lr * lr * rear) * yaw_rate * inv_v);
        let d_beta = (slip_gain * balance * inv_v * inv_v - 1.0) * yaw_rate
            - slip_gain * ((rear + front) * slip - front * steer) * inv_v;
        let (sin, cos) = crate::math::sin_cos(yaw + slip);
        [v * cos, v * sin, rate, accel, yaw_rate, dd_psi, d_beta]
    }

    /// [`LowSpeed::Physical`] at any speed (module docs): the demand through the stick–slip
    /// brake, the grade, and the dynamic tire terms blended with the relaxed kinematic ones.
    fn physical(&self, x: &[f64; 7], u: &[f64; 2]) -> [f64; 7] {
        let (steer, v, yaw_rate, slip) = (x[2], x[3], x[5], x[6]);
        let rate = self.limits.steering_rate(steer, u[0]);
        let d = Demand::resolve(&self.limits, self.gear, v, u[1]);
        let (accel, applied) = stick_slip(v, d.drive - self.grade.along, d.brake, 1.0);
        let w = handover_weight(v, LOW_SPEED_BAND.0, LOW_SPEED_BAND.1);
        let kin = KinematicCg::new(self.lr, self.lf + self.lr, steer, rate, v, accel);
        let (d_beta_k, dd_psi_k) = kin.relaxed(slip, yaw_rate);
        let mut f =
            [v * (slip + x[4]).cos(), v * (slip + x[4]).sin(), rate, accel, yaw_rate, dd_psi_k, d_beta_k];
        if w > 0.0 {
            // Reversing, the tires' lateral forces oppose the lateral sliding whatever the
            // direction of rolling: they are CommonRoad's times sgn v (module docs).
            let dyn_f = self.dynamic(x, rate, accel, d.drive - applied, self.grade.normal);
            let (dd_psi, d_beta) =
                if v > 0.0 { (dyn_f[5], dyn_f[6]) } else { (-dyn_f[5], -(dyn_f[6] + yaw_rate) - yaw_rate) };
            f[5] = w * dd_psi + (1.0 - w) * dd_psi_k;
            f[6] = w * d_beta + (1.0 - w) * d_beta_k;
        }
        f
    }

    /// Builds the model; needs mass, yaw inertia, `multibody.sprung_cg_height` and `[tire]`.
    pub fn new(v: &Vehicle) -> Result<Self, ModelError> {
        let tire = need_group(v, &v.tire, "tire", "the st model (μ = p_dy1, C_S = −p_ky1/p_dy1)")?;
        let mb = need_group(v, &v.multibody, "multibody", "the st model (sprung_cg_height, CommonRoad h_s)")?;
        Ok(SingleTrack {
            mu: tire.p_dy1,
            c_sf: -tire.p_ky1 / tire.p_dy1,
            c_sr: -tire.p_ky1 / tire.p_dy1,
            lf: v.cg_to_front_axle,
            lr: v.cg_to_rear_axle,
            h: mb.sprung_cg_height,
            mass: need(v, v.mass, "mass", "the st model")?,
            yaw_inertia: need(v, v.yaw_inertia, "yaw_inertia", "the st model")?,
            limits: InputLimits::of(v),
            low_speed: LowSpeed::default(),
            gear: Gear::default(),
            grade: Grade::LEVEL,
            arithmetic: Arithmetic::Fast,
        })
    }
}

impl VehicleModel for SingleTrack {
    type State = [f64; 7];
    type Input = [f64; 2];

    fn info(&self) -> &'static ModelInfo {
        &INFO
    }

    #[inline(always)]
    fn derivative(&self, x: &[f64; 7], u: &[f64; 2]) -> [f64; 7] {
        // The fast dynamic equations inline into the integration loop; the rest stays out of it.
        if self.arithmetic == Arithmetic::Fast {
            match self.low_speed {
                LowSpeed::Physical if x[3] >= LOW_SPEED_BAND.1 => return self.physical_fast(x, u),
                LowSpeed::CommonRoad if x[3].abs() >= 0.1 => return self.dynamic_fast(x, u),
                _ => {}
            }
        }
        self.derivative_general(x, u)
    }

    /// The steering angle is state 3 (CommonRoad's x₃ = δ).
    fn steer_angle(&self, x: &[f64; 7]) -> f64 {
        x[2]
    }

    fn outputs(&self, x: &[f64; 7], u: &[f64; 2]) -> StandardOutputs {
        let f = self.derivative(x, u);
        cg_outputs(x, &f)
    }

    /// CommonRoad `init_st`: the core state itself.
    fn init(&self, core: &[f64; 7]) -> Option<[f64; 7]> {
        Some(*core)
    }

    fn configure(&mut self, options: &ModelOptions) {
        self.arithmetic = options.arithmetic;
        self.low_speed = options.low_speed;
        self.gear = options.gear;
        self.grade = Grade::new(options.grade);
    }

    /// The arithmetic of the dynamic equations above the low-speed band (inside it, and in
    /// reverse, the published expressions are evaluated whatever was asked for).
    fn arithmetic(&self) -> Arithmetic {
        self.arithmetic
    }
}

/// Standard outputs of a CG-referenced planar state `[x, y, δ, v, ψ, ψ̇, β, …]` and its
/// derivative: body-axis accelerations a_x = v̇ cos β − v (ψ̇ + β̇) sin β,
/// a_y = v̇ sin β + v (ψ̇ + β̇) cos β.
pub(crate) fn cg_outputs(x: &[f64], f: &[f64]) -> StandardOutputs {
    let (v, beta) = (x[3], x[6]);
    let course_rate = x[5] + f[6];
    StandardOutputs {
        cg_x: x[0],
        cg_y: x[1],
        yaw: x[4],
        speed: v,
        yaw_rate: x[5],
        long_accel: f[3] * beta.cos() - v * course_rate * beta.sin(),
        lat_accel: f[3] * beta.sin() + v * course_rate * beta.cos(),
        steer: x[2],
        slip_angle: beta,
        hitch_angle: None,
    }
}

#[cfg(test)]
#[allow(clippy::excessive_precision, reason = "reference values keep the digits CommonRoad publishes")]
mod tests {
    use super::*;

    fn bmw() -> SingleTrack {
        SingleTrack::new(&Vehicle::preset("bmw-320i").unwrap()).unwrap()
    }

    /// CommonRoad 3.0.2 `test_derivatives.py::test_st` (vehicle 2, u = [0.15, 0.63 g]).
    #[test]
    fn commonroad_reference_derivative() {
        let x = [
            2.0233348142065677,
            0.0041907137716636,
            0.0197545248559617,
            15.7216236334290116,
            0.0025857914776859,
            0.0529001056654038,
            0.0033012170610298,
        ];
        let gt = [
            15.7213512030862397,
            0.0925527979719355,
            0.1500000000000000,
            5.3536773276413925,
            0.0529001056654038,
            0.6435589397748606,
            0.0313297971641291,
        ];
        super::super::tests_support::assert_rel(&bmw().derivative(&x, &[0.15, 0.63 * 9.81]), &gt, 1e-12);
    }

    #[test]
    fn standstill_is_finite_and_kinematic() {
        let f = bmw().derivative(&[0.0; 7], &[0.1, 2.0]);
        assert!(f.iter().all(|v| v.is_finite()));
        assert_eq!(f[3], 2.0);
        // Steady straight driving with no steer and no accel stays steady.
        let f = bmw().derivative(&[0.0, 0.0, 0.0, 20.0, 0.0, 0.0, 0.0], &[0.0, 0.0]);
        assert_eq!(&f[2..], &[0.0; 5]);
    }

    #[test]
    fn physical_is_continuous_where_commonroad_jumps() {
        let x = |v: f64| [0.0, 0.0, 0.1, v, 0.0, 0.05, 0.02];
        let u = [0.0, 0.5];
        let jump = |m: &SingleTrack, at: f64| {
            let (fa, fb) = (m.derivative(&x(at - 1e-9), &u), m.derivative(&x(at + 1e-9), &u));
            fa.iter().zip(&fb).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max)
        };
        let commonroad = bmw().with_low_speed(LowSpeed::CommonRoad);
        assert!(jump(&commonroad, 0.1) > 0.1, "CommonRoad's switch jumps");
        let physical = bmw();
        for at in [0.1, LOW_SPEED_BAND.0, LOW_SPEED_BAND.1, -LOW_SPEED_BAND.0, -LOW_SPEED_BAND.1] {
            assert!(jump(&physical, at) < 1e-6, "at {at}: {}", jump(&physical, at));
        }
        for v in [0.0, -0.05, -3.0, 0.15, -20.0] {
            assert!(physical.derivative(&x(v), &u).iter().all(|c| c.is_finite()));
        }
    }

    #[test]
    fn physical_is_commonroad_above_the_band_in_both_arithmetics() {
        // Forward, level, above 1 m/s, with drive, brake, saturated and power-limited demands.
        for arithmetic in [Arithmetic::Fast, Arithmetic::Parity] {
            let physical = bmw().with_arithmetic(arithmetic);
            let commonroad = physical.with_low_speed(LowSpeed::CommonRoad);
            for v in [1.0, 3.0, 7.319, 15.0, 40.0] {
                for a in [-20.0, -8.0, 0.0, 2.0, 30.0] {
                    let (x, u) = ([1.0, 2.0, 0.05, v, 0.3, 0.2, -0.01], [0.1, a]);
                    assert_eq!(
                        physical.derivative(&x, &u),
                        commonroad.derivative(&x, &u),
                        "{arithmetic:?} v {v} a {a}"
                    );
                }
            }
        }
    }

    #[test]
    fn reversing_physical_is_stable_and_commonroads_is_not() {
        // The linearised slip-angle equation at a steady reverse speed: ∂β̇/∂β < 0 (stable) for
        // the physical tires, > 0 for CommonRoad's, whose lateral forces push along the sliding.
        let x = |b: f64| [0.0, 0.0, 0.0, -3.0, 0.0, 0.0, b];
        let slope = |m: &SingleTrack| {
            (m.derivative(&x(1e-4), &[0.0, 0.0])[6] - m.derivative(&x(0.0), &[0.0, 0.0])[6]) / 1e-4
        };
        assert!(slope(&bmw()) < -10.0, "{}", slope(&bmw()));
        assert!(slope(&bmw().with_low_speed(LowSpeed::CommonRoad)) > 10.0);
    }

    #[test]
    fn needs_tire_and_multibody_data() {
        let err = SingleTrack::new(&Vehicle::preset("semi-trailer-truck").unwrap()).unwrap_err().to_string();
        assert!(err.contains("semi-trailer-truck") && err.contains("multibody"), "{err}");
    }
}
