//! `std`: the single-track drift model, with combined-slip tires and the front and rear wheel
//! spin as states; reference point at the CG. The tires are CommonRoad's PAC2002 (the presets),
//! or the vehicle's `[tires]` ([`SingleTrackDrift::build`](crate::models::std_drift::SingleTrackDrift::build), [`crate::tire::spec`]): a tire of one
//! wheel then counts twice on its axle, at half the axle load.
//!
//! Source: Althoff & Würsching, "CommonRoad: Vehicle Models", 2020, Sec. 6 (single-track drift
//! model), and `vehicle_dynamics_std` of the Python package 3.0.2 (last update 2 Feb 2021).
//!
//! Axes as [`crate::models::ks`]; tire signs as [`crate::tire`]. Normal loads with longitudinal load
//! transfer F_zf = m (−u₂ h_s + g l_r)/L, F_zr = m (u₂ h_s + g l_f)/L; wheel longitudinal speeds
//! u_wf = max(0, v cos β cos δ + (v sin β + l_f ψ̇) sin δ), u_wr = max(0, v cos β); slips
//! s = 1 − R_w ω / max(u_w, 0.1); slip angles α_f = atan((v sin β + ψ̇ l_f)/(v cos β)) − δ,
//! α_r = atan((v sin β − ψ̇ l_r)/(v cos β)) (zero for v ≤ 0.1 m/s). The drive and brake torques
//! T = m R_w u₂ split by `drive_split_front` and `brake_split_front`.
//!
//! # Standstill and low speed
//!
//! [`LowSpeed::CommonRoad`]: the dynamic right-hand side is blended with the kinematic one about
//! the CG by w = ½ (tanh((v − 0.2)/0.05) + 1); below 0.1 m/s the slip angles and β̇ of the
//! dynamic part are zero, and the kinematic wheel speeds relax to rolling with a time constant
//! of 0.02 s. A negative wheel speed has zero dynamic spin acceleration and counts as zero in the
//! kinematic part. Reversing runs on the kinematic part (w ≈ 0 for v < 0). There is no division
//! by zero at any speed. u₂ is the acceleration; the wheel torques are m R_w u₂.
//!
//! [`LowSpeed::Physical`] (the default): u₂ is a drive/brake demand ([`crate::models::longitudinal`]),
//! the drive torque m R_w u₂ split by `drive_split_front`, the brake's capacity m R_w |u₂| split
//! by `brake_split_front`.
//! - Below 2 m/s, and in reverse at every speed: the rolling single track (`RollingTrack`):
//!   the rear-axle speed v_r = v cos β obeys Newton's law with the kinetic-energy mass of the
//!   turning body and the spinning wheels, the brake through the stick–slip law (the vehicle
//!   stops and stays, on a grade too), and β, ψ̇ and the wheel speeds follow the rolling values
//!   β_k, v_r tan δ/L, v_r/(R_w cos δ), v_r/R_w with their exact rates and relax onto them in
//!   0.02 s.
//! - From 2 to 6 m/s ([`LOW_SPEED_BAND`](crate::models::std_drift::LOW_SPEED_BAND)): the smoothstep blend of that and the dynamic model.
//! - Above: CommonRoad's equations, with the grade's −g sin θ along the heading (and its
//!   component across the velocity in β̇), g cos θ in the normal loads, the load transfer of the
//!   drive less the brake, and each wheel's brake torque through the stick–slip law with
//!   `WHEEL_STICK_TIME`: a wheel that the brake can hold against its tire locks and stays
//!   locked, and a brake never spins a wheel backwards (CommonRoad instead zeroes the spin
//!   acceleration of a wheel below zero). Forward on level ground with rolling wheels this is
//!   CommonRoad's derivative to rounding.
//!
//! The band keeps the dynamic equations away from the speeds where the wheel-spin mode on the
//! tire's slip stiffness is stiff (λ ≈ −R_w² C_κ/(I_w u), about −9000/u 1/s for the BMW).
//!
//! # Arithmetic
//!
//! By default ([`Arithmetic::Fast`]) the two axle tires are evaluated together, lane by lane
//! ([`TireModel::forces_xy_lanes`](crate::tire::TireModel::forces_xy_lanes); CommonRoad's PAC2002 through
//! [`crate::tire::pac2002::forces_lanes`]), and so are the two slip angles' arctangents and the
//! sines and cosines of β, δ, δ − β and β + ψ ([`crate::lanes`]): within 2 ulp of the platform's
//! functions and 10⁻¹² of CommonRoad's derivative. [`Arithmetic::Parity`] calls the platform's
//! functions one by one, CommonRoad's package bit for bit. [`DriftVariant::Published2020`](crate::models::std_drift::DriftVariant::Published2020) is
//! always evaluated in the parity arithmetic.

use super::constraints::InputLimits;
use super::ks::{
    INPUT_ROLES, INPUTS, KinematicCg, RELAX_TIME, SLIP, STEER, X, Y, YAW, YAW_RATE, ks_cog, ks_cog_beta_yaw,
};
use super::longitudinal::{Demand, Grade, handover_weight, stick_slip};
use super::st::{G, cg_outputs};
use super::{
    Arithmetic, Channel, Gear, LowSpeed, ModelError, ModelInfo, ModelOptions, StandardOutputs, VehicleModel,
    WithTires, need, need_group,
};
use crate::Vehicle;
use crate::math::{Elementary, LaneWise, Platform};
use crate::tire::{AnyTire, CommonRoadPac2002, TireModel};

/// The description of `std`.
pub static INFO: ModelInfo = ModelInfo {
    name: "std",
    title: "single-track drift model with PAC2002 tires or the vehicle's [tires] (CommonRoad STD)",
    states: &[
        X,
        Y,
        STEER,
        Channel { name: "v", unit: "m/s", description: "speed of the CG (magnitude of its velocity)" },
        YAW,
        YAW_RATE,
        SLIP,
        Channel {
            name: "omega_front",
            unit: "rad/s",
            description: "front wheel spin rate, positive rolling forward",
        },
        Channel {
            name: "omega_rear",
            unit: "rad/s",
            description: "rear wheel spin rate, positive rolling forward",
        },
    ],
    inputs: &INPUTS,
    input_roles: &INPUT_ROLES,
    reference_point: "centre of gravity",
    source: "Althoff & Würsching, CommonRoad: Vehicle Models, 2020, Sec. 6; vehicle_dynamics_std, commonroad-vehicle-models 3.0.2",
    standstill: "accel is a drive/brake demand turned into wheel torques m R_w u2 (negative: brake torques that stop the car and hold it); rolling single track with spinning wheels below 2 m/s and in reverse, smooth hand-over to CommonRoad's equations by 6 m/s; low_speed = commonroad: CommonRoad's tanh blend",
};

/// Which published version of CommonRoad's drift model to evaluate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DriftVariant {
    /// `vehicle_dynamics_std` of the package 3.0.2 (last update 2 Feb 2021): load transfer with
    /// h_s, the tanh blend with the kinematic model. The default, and what `--model std` runs.
    #[default]
    Current,
    /// `vehicle_dynamics_std_old` of the same package (Oct 2020): static axle loads, a hard switch
    /// to the kinematic model below |v| = 0.1 m/s with kinematic wheel accelerations. CommonRoad's
    /// own unit test `test_std` still holds the reference derivative of this version (the 3.0.2
    /// package fails its own `test_std` by 0.019 m/s² in v̇); vdyn keeps it to reproduce that
    /// published reference.
    Published2020,
}

/// The single-track drift model, generic over its tire model `T`: CommonRoad's PAC2002 by
/// default (the presets), any [`TireModel`] otherwise ([`SingleTrackDrift::with_tires`]). One
/// tire stands for each axle, evaluated at the axle's load, CommonRoad's slip s as κ = −s, the
/// axle's slip angle and zero camber.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingleTrackDrift<T: TireModel = CommonRoadPac2002> {
    /// Which CommonRoad version to evaluate.
    pub variant: DriftVariant,
    /// CG to front axle l_f [m].
    pub lf: f64,
    /// CG to rear axle l_r [m].
    pub lr: f64,
    /// Mass m [kg].
    pub mass: f64,
    /// Yaw inertia I_z [kg·m²].
    pub yaw_inertia: f64,
    /// CG height used for load transfer h_s [m] (`multibody.sprung_cg_height`).
    pub h_s: f64,
    /// Wheel radius R_w [m].
    pub wheel_radius: f64,
    /// Wheel spin inertia I_y,w [kg·m²].
    pub wheel_inertia: f64,
    /// Front share of the brake torque T_sb [-].
    pub brake_split_front: f64,
    /// Front share of the drive torque T_se [-].
    pub drive_split_front: f64,
    /// The front axle's tire (as mounted on the left).
    pub tire_front: T,
    /// The rear axle's tire (as mounted on the left).
    pub tire_rear: T,
    /// How many tires each axle's tire stands for, [front, rear]: the axle's force is
    /// n·F(F_z/n). 1 for CommonRoad's PAC2002 (CommonRoad evaluates it at the axle load), 2 for
    /// a tire of one wheel (a property file, an inline model; see [`crate::tire::spec`]).
    pub tires_per_axle: [f64; 2],
    /// The longitudinal friction coefficient μ_x [-] that limits the brake of the rolling
    /// single track at low speed: the front tire's peak μ_x at its static load (CommonRoad's
    /// tire: p_dx1); unlimited for a tire without a friction limit.
    pub brake_friction: f64,
    /// Input limits.
    pub limits: InputLimits,
    /// How to evaluate the right-hand side ([`Arithmetic::Fast`] unless asked otherwise; the
    /// [`DriftVariant::Published2020`] equations always in [`Arithmetic::Parity`]).
    pub arithmetic: Arithmetic,
    /// Standstill and low speed (see the module docs).
    pub low_speed: LowSpeed,
    /// The direction a positive demand drives in ([`LowSpeed::Physical`]).
    pub gear: Gear,
    /// The road grade's gravity components ([`LowSpeed::Physical`]).
    pub grade: Grade,
}

impl SingleTrackDrift {
    /// Builds the model with CommonRoad's PAC2002 `[tire]` on both axles; needs mass, yaw
    /// inertia, wheel radius, `[multibody]` and `[tire]`.
    pub fn new(v: &Vehicle) -> Result<Self, ModelError> {
        let tire = CommonRoadPac2002::new(*need_group(v, &v.tire, "tire", "the std model")?);
        SingleTrackDrift::with_tires(v, tire, tire)
    }

    /// The model with the vehicle's tires: its `[tires]` (any tire model, through [`AnyTire`])
    /// if it has them, else CommonRoad's PAC2002 `[tire]` ([`SingleTrackDrift::new`]), so that
    /// the presets keep their monomorphised CommonRoad path.
    ///
    /// # Errors
    ///
    /// As [`SingleTrackDrift::new`], and [`crate::Vehicle::axle_tires`]'s.
    pub fn build(v: &Vehicle) -> Result<WithTires<SingleTrackDrift, SingleTrackDrift<AnyTire>>, ModelError> {
        match v.axle_tires()? {
            Some(t) => Ok(WithTires::Custom(
                SingleTrackDrift::with_tires(v, t.front.clone(), t.rear.clone())?
                    .with_tires_per_axle(t.tires_per_axle()),
            )),
            None => Ok(WithTires::CommonRoad(SingleTrackDrift::new(v)?)),
        }
    }
}

impl<T: TireModel> SingleTrackDrift<T> {
    /// Builds the model with the tires `front` and `rear` (each as mounted on the left); the
    /// other parameters from the vehicle: mass, yaw inertia, wheel radius and `[multibody]`.
    pub fn with_tires(v: &Vehicle, front: T, rear: T) -> Result<Self, ModelError> {
        let mb = need_group(v, &v.multibody, "multibody", "the std model")?;
        let mass = need(v, v.mass, "mass", "the std model")?;
        let static_front = mass * G * v.cg_to_rear_axle / v.wheelbase();
        let brake_friction = front.friction(static_front).map_or(f64::INFINITY, |(mu_x, _)| mu_x);
        Ok(SingleTrackDrift {
            variant: DriftVariant::Current,
            lf: v.cg_to_front_axle,
            lr: v.cg_to_rear_axle,
            mass,
            yaw_inertia: need(v, v.yaw_inertia, "yaw_inertia", "the std model")?,
            h_s: mb.sprung_cg_height,
            wheel_radius: need(v, v.wheel_radius, "wheel_radius", "the std model")?,
            wheel_inertia: mb.wheel_spin_inertia,
            brake_split_front: mb.brake_split_front,
            drive_split_front: mb.drive_split_front,
            tire_front: front,
            tire_rear: rear,
            tires_per_axle: [1.0, 1.0],
            brake_friction,
            limits: InputLimits::of(v),
            arithmetic: Arithmetic::Fast,
            low_speed: LowSpeed::default(),
            gear: Gear::default(),
            grade: Grade::LEVEL,
        })
    }

    /// The same model with each axle's tire standing for `n` = [front, rear] tires (see
    /// [`SingleTrackDrift::tires_per_axle`]); the brake's friction limit follows.
    pub fn with_tires_per_axle(mut self, n: [f64; 2]) -> Self {
        self.tires_per_axle = n;
        let static_front = self.mass * G * self.lr / (self.lf + self.lr);
        self.brake_friction =
            self.tire_front.friction(static_front / n[0]).map_or(f64::INFINITY, |(mu_x, _)| mu_x);
        self
    }

    /// The same model with another way of evaluating it.
    pub fn with_arithmetic(mut self, arithmetic: Arithmetic) -> Self {
        self.arithmetic = arithmetic;
        self
    }

    /// (F_xf, F_yf, F_xr, F_yr) [N], wheel axes: the axle tires at CommonRoad's slips `s_f`,
    /// `s_r` (positive braking; the tire's κ = −s), slip angles `alpha_f`, `alpha_r` [rad] and
    /// axle loads `f_zf`, `f_zr` [N], zero camber, with the tire's combined-slip law, both axles
    /// at once ([`TireModel::forces_xy_lanes`]: CommonRoad's tire lane by lane in the fast
    /// arithmetic, the platform's functions tire by tire in the parity one, which reproduces
    /// the package bit for bit).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn tire_forces(
        &self,
        s_f: f64,
        s_r: f64,
        alpha_f: f64,
        alpha_r: f64,
        f_zf: f64,
        f_zr: f64,
        arithmetic: Arithmetic,
    ) -> (f64, f64, f64, f64) {
        // n·F(F_z/n): with n = 1 (CommonRoad's tire) the division and product are exact.
        let [nf, nr] = self.tires_per_axle;
        let ([f_xf, f_xr], [f_yf, f_yr]) = T::forces_xy_lanes(
            [&self.tire_front, &self.tire_rear],
            [f_zf / nf, f_zr / nr],
            [-s_f, -s_r],
            [alpha_f, alpha_r],
            [0.0, 0.0],
            arithmetic,
        );
        (nf * f_xf, nf * f_yf, nr * f_xr, nr * f_yr)
    }
}

/// Speed of the blend centre v_s, blend width v_b and minimum speed v_min = v_s/2 [m/s].
const V_S: f64 = 0.2;
const V_B: f64 = 0.05;
const V_MIN: f64 = V_S / 2.0;

impl<T: TireModel> SingleTrackDrift<T> {
    /// The same model evaluating another CommonRoad version.
    pub fn with_variant(mut self, variant: DriftVariant) -> Self {
        self.variant = variant;
        self
    }

    /// `vehicle_dynamics_std_old` (see [`DriftVariant::Published2020`]).
    fn derivative_2020(&self, x0: &[f64; 9], u: &[f64; 2]) -> [f64; 9] {
        let mut x = *x0;
        let (lf, lr, m, i, rw) = (self.lf, self.lr, self.mass, self.yaw_inertia, self.wheel_radius);
        let lwb = lf + lr;
        let u = self.limits.apply(x[2], x[3], u);
        if x[3].abs() < 0.1 {
            let f = ks_cog(&self.limits, lr, lwb, &x, &u);
            let (d_beta, dd_psi) = ks_cog_beta_yaw(lr, lwb, x[2], x[3], x[6], &u);
            let d_omega_f = 1.0 / (x[2].cos() * rw)
                * (u[1] * x[6].cos() - x[3] * x[6].sin() * d_beta + x[3] * x[6].cos() * x[2].tan() * u[0]);
            let d_omega_r = 1.0 / rw * (u[1] * x[6].cos() - x[3] * x[6].sin() * d_beta);
            return [f[0], f[1], f[2], f[3], f[4], dd_psi, d_beta, d_omega_f, d_omega_r];
        }
        let alpha_f = ((x[3] * x[6].sin() + x[5] * lf) / (x[3] * x[6].cos())).atan() - x[2];
        let alpha_r = ((x[3] * x[6].sin() - x[5] * lr) / (x[3] * x[6].cos())).atan();
        let f_zf = m * G * lr / (lr + lf);
        let f_zr = m * G * lf / (lr + lf);
        let u_wf = (x[3] * x[6].cos() * x[2].cos() + (x[3] * x[6].sin() + lf * x[5]) * x[2].sin()).max(0.0);
        let u_wr = (x[3] * x[6].cos()).max(0.0);
        let s_f = if u_wf > 0.0 { 1.0 - rw * x[7] / u_wf } else { 0.0 };
        let s_r = if u_wr > 0.0 { 1.0 - rw * x[8] / u_wr } else { 0.0 };
        let (f_xf, f_yf, f_xr, f_yr) =
            self.tire_forces(s_f, s_r, alpha_f, alpha_r, f_zf, f_zr, Arithmetic::Parity);
        let (t_b, t_e) = if u[1] > 0.0 { (0.0, m * rw * u[1]) } else { (m * rw * u[1], 0.0) };
        let d_v = 1.0 / m
            * (-f_yf * (x[2] - x[6]).sin()
                + f_yr * x[6].sin()
                + f_xr * x[6].cos()
                + f_xf * (x[2] - x[6]).cos());
        let dd_psi = 1.0 / i * (f_yf * x[2].cos() * lf - f_yr * lr + f_xf * x[2].sin() * lf);
        let d_beta = -x[5]
            + 1.0 / (m * x[3])
                * (f_yf * (x[2] - x[6]).cos() + f_yr * x[6].cos() - f_xr * x[6].sin()
                    + f_xf * (x[2] - x[6]).sin());
        let (tsb, tse, iw) = (self.brake_split_front, self.drive_split_front, self.wheel_inertia);
        let d_omega_f = if x[7] >= 0.0 { 1.0 / iw * (-rw * f_xf + tsb * t_b + tse * t_e) } else { 0.0 };
        x[7] = x[7].max(0.0);
        let d_omega_r =
            if x[8] >= 0.0 { 1.0 / iw * (-rw * f_xr + (1.0 - tsb) * t_b + (1.0 - tse) * t_e) } else { 0.0 };
        [
            x[3] * (x[6] + x[4]).cos(),
            x[3] * (x[6] + x[4]).sin(),
            u[0],
            d_v,
            x[5],
            dd_psi,
            d_beta,
            d_omega_f,
            d_omega_r,
        ]
    }
}

/// The low-speed band of the physical `std` and `mb` [m/s]: kinematic below 2 m/s, dynamic
/// above 6 m/s, the smoothstep blend between. The dynamic models' fastest mode is the wheel
/// spin on the tire's slip stiffness, λ ≈ −R_w² C_κ/(I_w u): about −9000/u 1/s for the BMW's
/// `std` axle (−5000/u for an `mb` wheel), so that CommonRoad's own equations leave the stability
/// region of explicit Euler at 1 ms below about 4.5 m/s, and of RK4 below about 3.3 m/s. With
/// the weight w(u) of the band, w·λ stays inside both at every speed.
pub const LOW_SPEED_BAND: (f64, f64) = (2.0, 6.0);

/// The relaxation time of the wheel brake's stick phase [s] (Karnopp's law on each wheel, see
/// [`super::longitudinal`]): a wheel locks, and stays locked, when the brake can hold it against
/// the tire.
pub(crate) const WHEEL_STICK_TIME: f64 = 0.002;

/// The kinematic (rolling) single track with spinning wheels, for the low-speed band of `std`
/// and `mb`: the rear-axle speed v_r obeys
/// (m(1 + (l_r k)²) + I_z k² + (I_r + I_f/cos²δ)/R_w²) v̇_r
///   = F_drive,r + F_drive,f/cos δ − (I_z + m l_r²) k k̇ v_r − I_f v_r sin δ δ̇/(R_w² cos³δ)
///     − m g sin θ − brake,
/// with k = tan δ/L, derived from Newton's laws for the single track whose axles roll without
/// lateral slip, the rear wheels spinning at v_r/R_w and the front ones at v_r/(R_w cos δ) (the
/// kinetic-energy mass on the left; the ½ṁ v_r terms of a changing steering angle on the
/// right). The brake acts through the stick–slip law, its capacity the demand's
/// (T_sb/cos δ + 1 − T_sb)·|u₂|, at most the tire's μ_x g cos θ.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RollingTrack {
    /// Mass m [kg].
    pub mass: f64,
    /// Yaw inertia I_z [kg m²].
    pub yaw_inertia: f64,
    /// CG to rear axle l_r [m].
    pub lr: f64,
    /// Wheelbase L [m].
    pub lwb: f64,
    /// Wheel radius R_w [m].
    pub wheel_radius: f64,
    /// Spin inertia of all front wheels I_f [kg m²].
    pub front_inertia: f64,
    /// Spin inertia of all rear wheels I_r [kg m²].
    pub rear_inertia: f64,
    /// Front share of the brake T_sb [-].
    pub brake_split_front: f64,
    /// Front share of the drive T_se [-].
    pub drive_split_front: f64,
    /// Longitudinal friction coefficient μ_x [-] (PAC2002 p_dx1).
    pub mu: f64,
}

/// The rear-axle speed rate of [`RollingTrack`] and the rates of the kinematic yaw rate.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Rolling {
    /// v̇_r [m/s²].
    pub accel: f64,
    /// k = tan δ / L [1/m].
    pub curvature: f64,
    /// k̇ [1/(m s)].
    pub curvature_rate: f64,
}

impl RollingTrack {
    #[inline]
    pub(crate) fn accel(&self, steer: f64, rate: f64, vr: f64, d: &Demand, grade: &Grade) -> Rolling {
        let (s, c) = steer.sin_cos();
        let k = s / c / self.lwb;
        let k_dot = rate / (self.lwb * c * c);
        let (m, lr, rw) = (self.mass, self.lr, self.wheel_radius);
        let ratio = (m * (1.0 + lr * lr * k * k)
            + self.yaw_inertia * k * k
            + (self.rear_inertia + self.front_inertia / (c * c)) / (rw * rw))
            / m;
        let (tse, tsb) = (self.drive_split_front, self.brake_split_front);
        let drive = d.drive * (tse / c + 1.0 - tse);
        let brake = (d.brake * (tsb / c + 1.0 - tsb)).min(self.mu * grade.normal);
        let other = drive
            - (self.yaw_inertia + m * lr * lr) * k * k_dot * vr / m
            - self.front_inertia * vr * s * rate / (m * rw * rw * c * c * c)
            - grade.along;
        Rolling { accel: stick_slip(vr, other, brake, ratio).0, curvature: k, curvature_rate: k_dot }
    }
}

impl<T: TireModel> SingleTrackDrift<T> {
    fn rolling(&self) -> RollingTrack {
        RollingTrack {
            mass: self.mass,
            yaw_inertia: self.yaw_inertia,
            lr: self.lr,
            lwb: self.lf + self.lr,
            wheel_radius: self.wheel_radius,
            front_inertia: self.wheel_inertia,
            rear_inertia: self.wheel_inertia,
            brake_split_front: self.brake_split_front,
            drive_split_front: self.drive_split_front,
            mu: self.brake_friction,
        }
    }

    /// [`LowSpeed::Physical`] (module docs), with the elementary functions `E`.
    #[inline(always)]
    fn derivative_physical<E: Elementary>(&self, x: &[f64; 9], u: &[f64; 2]) -> [f64; 9] {
        let (lf, lr, rw) = (self.lf, self.lr, self.wheel_radius);
        let lwb = lf + lr;
        let (steer, v, yaw_rate, beta) = (x[2], x[3], x[5], x[6]);
        let rate = self.limits.steering_rate(steer, u[0]);
        let d = Demand::resolve(&self.limits, self.gear, v, u[1]);
        let w = if v > 0.0 { handover_weight(v, LOW_SPEED_BAND.0, LOW_SPEED_BAND.1) } else { 0.0 };
        if w == 1.0 {
            // Above the band the blend below is the dynamic model itself (weight 1 on it, 0 on
            // the rolling one, whose rows for x, y, δ and ψ are the dynamic model's): skip the
            // rolling single track.
            return self.dynamic_physical::<E>(x, rate, &d);
        }

        // The rolling single track, on v_r = v cos β, relaxing β, ψ̇, ω onto it.
        let (sb, cb) = beta.sin_cos();
        let vr = v * cb;
        let roll = self.rolling().accel(steer, rate, vr, &d, &self.grade);
        let kin = KinematicCg::new(lr, lwb, steer, rate, v, 0.0);
        let relax = 1.0 / RELAX_TIME;
        let d_beta_k = kin.beta_rate + (kin.beta - beta) * relax;
        let d_v_k = roll.accel / cb + v * sb / cb * d_beta_k;
        let (k, k_dot) = (roll.curvature, roll.curvature_rate);
        let dd_psi_k = roll.accel * k + vr * k_dot + (vr * k - yaw_rate) * relax;
        let (ss, cs) = steer.sin_cos();
        let d_omega_f_k =
            roll.accel / (rw * cs) + vr * ss * rate / (rw * cs * cs) + (vr / (rw * cs) - x[7]) * relax;
        let d_omega_r_k = roll.accel / rw + (vr / rw - x[8]) * relax;
        let mut f = [
            v * (beta + x[4]).cos(),
            v * (beta + x[4]).sin(),
            rate,
            d_v_k,
            yaw_rate,
            dd_psi_k,
            d_beta_k,
            d_omega_f_k,
            d_omega_r_k,
        ];
        if w > 0.0 {
            let dy = self.dynamic_physical::<E>(x, rate, &d);
            for k in [3, 5, 6, 7, 8] {
                f[k] = w * dy[k] + (1.0 - w) * f[k];
            }
        }
        f
    }

    /// CommonRoad's dynamic equations (v > 0) with the demand's drive torque, the brake torque
    /// on each wheel through the stick–slip law (a wheel locks, never spins backwards under the
    /// brake), the grade's pull along the heading and its normal component in the loads.
    #[inline(always)]
    fn dynamic_physical<E: Elementary>(&self, x: &[f64; 9], rate: f64, d: &Demand) -> [f64; 9] {
        let (lf, lr, m, i, rw) = (self.lf, self.lr, self.mass, self.yaw_inertia, self.wheel_radius);
        let g = &self.grade;
        // The tires' longitudinal force per unit mass while the wheels roll: drive less brake.
        let load = d.drive - d.brake;
        let trig = Trig::of::<E>(x);
        let [alpha_f, alpha_r] = slip_angles::<E>(x, &trig, lf, lr);
        let f_zf = m * (-load * self.h_s + g.normal * lr) / (lr + lf);
        let f_zr = m * (load * self.h_s + g.normal * lf) / (lr + lf);
        let u_wf = (x[3] * trig.cos_beta * trig.cos_steer
            + (x[3] * trig.sin_beta + lf * x[5]) * trig.sin_steer)
            .max(0.0);
        let u_wr = (x[3] * trig.cos_beta).max(0.0);
        let s_f = 1.0 - rw * x[7] / u_wf.max(V_MIN);
        let s_r = 1.0 - rw * x[8] / u_wr.max(V_MIN);
        let (f_xf, f_yf, f_xr, f_yr) =
            self.tire_forces(s_f, s_r, alpha_f, alpha_r, f_zf, f_zr, E::ARITHMETIC);
        let d_v = 1.0 / m
            * (-f_yf * trig.sin_diff + f_yr * trig.sin_beta + f_xr * trig.cos_beta + f_xf * trig.cos_diff)
            - g.along * trig.cos_beta;
        let dd_psi = 1.0 / i * (f_yf * trig.cos_steer * lf - f_yr * lr + f_xf * trig.sin_steer * lf);
        let d_beta = -x[5]
            + 1.0 / (m * x[3])
                * (f_yf * trig.cos_diff + f_yr * trig.cos_beta - f_xr * trig.sin_beta + f_xf * trig.sin_diff)
            + g.along * trig.sin_beta / x[3];
        let (tsb, tse, iw) = (self.brake_split_front, self.drive_split_front, self.wheel_inertia);
        let (t_e, t_b) = (m * rw * d.drive, m * rw * d.brake);
        let wheel = |omega: f64, f_x: f64, drive_share: f64, brake_share: f64| {
            let other = -rw * f_x + drive_share * t_e;
            let applied =
                (other + iw * omega * (1.0 / WHEEL_STICK_TIME)).clamp(-brake_share * t_b, brake_share * t_b);
            (other - applied) / iw
        };
        [
            x[3] * trig.cos_course,
            x[3] * trig.sin_course,
            rate,
            d_v,
            x[5],
            dd_psi,
            d_beta,
            wheel(x[7], f_xf, tse, tsb),
            wheel(x[8], f_xr, 1.0 - tse, 1.0 - tsb),
        ]
    }
}

impl<T: TireModel> SingleTrackDrift<T> {
    /// [`LowSpeed::CommonRoad`]: `vehicle_dynamics_std` as published (module docs), with the
    /// elementary functions `E`.
    #[inline(always)]
    fn derivative_commonroad<E: Elementary>(&self, x0: &[f64; 9], u: &[f64; 2]) -> [f64; 9] {
        let mut x = *x0;
        let (lf, lr, m, i, rw) = (self.lf, self.lr, self.mass, self.yaw_inertia, self.wheel_radius);
        let lwb = lf + lr;
        let u = self.limits.apply(x[2], x[3], u);
        let trig = Trig::of::<E>(&x);
        let [alpha_f, alpha_r] = if x[3] > V_MIN { slip_angles::<E>(&x, &trig, lf, lr) } else { [0.0, 0.0] };
        let f_zf = m * (-u[1] * self.h_s + G * lr) / (lr + lf);
        let f_zr = m * (u[1] * self.h_s + G * lf) / (lr + lf);
        let u_wf = (x[3] * trig.cos_beta * trig.cos_steer
            + (x[3] * trig.sin_beta + lf * x[5]) * trig.sin_steer)
            .max(0.0);
        let u_wr = (x[3] * trig.cos_beta).max(0.0);
        let s_f = 1.0 - rw * x[7] / u_wf.max(V_MIN);
        let s_r = 1.0 - rw * x[8] / u_wr.max(V_MIN);
        let (f_xf, f_yf, f_xr, f_yr) =
            self.tire_forces(s_f, s_r, alpha_f, alpha_r, f_zf, f_zr, E::ARITHMETIC);
        let (t_b, t_e) = if u[1] > 0.0 { (0.0, m * rw * u[1]) } else { (m * rw * u[1], 0.0) };

        let d_v = 1.0 / m
            * (-f_yf * trig.sin_diff + f_yr * trig.sin_beta + f_xr * trig.cos_beta + f_xf * trig.cos_diff);
        let dd_psi = 1.0 / i * (f_yf * trig.cos_steer * lf - f_yr * lr + f_xf * trig.sin_steer * lf);
        let d_beta = if x[3] > V_MIN {
            -x[5]
                + 1.0 / (m * x[3])
                    * (f_yf * trig.cos_diff + f_yr * trig.cos_beta - f_xr * trig.sin_beta
                        + f_xf * trig.sin_diff)
        } else {
            0.0
        };
        let (tsb, tse, iw) = (self.brake_split_front, self.drive_split_front, self.wheel_inertia);
        let d_omega_f = if x[7] >= 0.0 { 1.0 / iw * (-rw * f_xf + tsb * t_b + tse * t_e) } else { 0.0 };
        x[7] = x[7].max(0.0);
        let d_omega_r =
            if x[8] >= 0.0 { 1.0 / iw * (-rw * f_xr + (1.0 - tsb) * t_b + (1.0 - tse) * t_e) } else { 0.0 };
        x[8] = x[8].max(0.0);

        let f_ks = ks_cog(&self.limits, lr, lwb, &x, &u);
        let (d_beta_ks, dd_psi_ks) = ks_cog_beta_yaw(lr, lwb, x[2], x[3], x[6], &u);
        let d_omega_f_ks = (1.0 / 0.02) * (u_wf / rw - x[7]);
        let d_omega_r_ks = (1.0 / 0.02) * (u_wr / rw - x[8]);
        let w_std = 0.5 * (((x[3] - V_S) / V_B).tanh() + 1.0);
        let w_ks = 1.0 - w_std;
        [
            x[3] * trig.cos_course,
            x[3] * trig.sin_course,
            u[0],
            w_std * d_v + w_ks * f_ks[3],
            w_std * x[5] + w_ks * f_ks[4],
            w_std * dd_psi + w_ks * dd_psi_ks,
            w_std * d_beta + w_ks * d_beta_ks,
            w_std * d_omega_f + w_ks * d_omega_f_ks,
            w_std * d_omega_r + w_ks * d_omega_r_ks,
        ]
    }
}

/// The fast right-hand side ([`Arithmetic::Fast`]) of either low-speed formulation, compiled for
/// x86-64-v4, x86-64-v3 and the baseline and dispatched at run time as `mb`'s
/// ([`crate::models::mb`]): with AVX2 the four angles' sines and cosines fill one register. The
/// same bits at every level (`fast_derivative_bits_are_the_same_at_every_dispatch_level`).
#[multiversion::multiversion(targets(
    "x86_64+avx+avx2+avx512bw+avx512cd+avx512dq+avx512f+avx512vl+bmi1+bmi2+fma+lzcnt+movbe+popcnt",
    "x86_64+avx+avx2+bmi1+bmi2+fma+lzcnt+movbe+popcnt",
))]
fn derivative_fast<T: TireModel>(model: &SingleTrackDrift<T>, x: &[f64; 9], u: &[f64; 2]) -> [f64; 9] {
    match model.low_speed {
        LowSpeed::Physical => model.derivative_physical::<LaneWise>(x, u),
        LowSpeed::CommonRoad => model.derivative_commonroad::<LaneWise>(x, u),
    }
}

/// [`derivative_fast`] at x86-64-v3 only, for the test that compares the levels.
#[cfg(test)]
#[multiversion::multiversion(targets("x86_64+avx+avx2+bmi1+bmi2+fma+lzcnt+movbe+popcnt"))]
fn derivative_fast_v3<T: TireModel>(model: &SingleTrackDrift<T>, x: &[f64; 9], u: &[f64; 2]) -> [f64; 9] {
    match model.low_speed {
        LowSpeed::Physical => model.derivative_physical::<LaneWise>(x, u),
        LowSpeed::CommonRoad => model.derivative_commonroad::<LaneWise>(x, u),
    }
}

/// The sines and cosines `std`'s dynamic equations take: of the slip angle β, the steering
/// angle δ, δ − β and the course angle β + ψ.
struct Trig {
    sin_beta: f64,
    cos_beta: f64,
    sin_steer: f64,
    cos_steer: f64,
    sin_diff: f64,
    cos_diff: f64,
    sin_course: f64,
    cos_course: f64,
}

impl Trig {
    /// The four angles' sines and cosines at once, with `E`.
    #[inline(always)]
    fn of<E: Elementary>(x: &[f64; 9]) -> Trig {
        let ([sin_beta, sin_steer, sin_diff, sin_course], [cos_beta, cos_steer, cos_diff, cos_course]) =
            E::sin_cos_lanes([x[6], x[2], x[2] - x[6], x[6] + x[4]]);
        Trig { sin_beta, cos_beta, sin_steer, cos_steer, sin_diff, cos_diff, sin_course, cos_course }
    }
}

/// The slip angles [α_f, α_r] [rad]: α_f = atan((v sin β + ψ̇ l_f)/(v cos β)) − δ,
/// α_r = atan((v sin β − ψ̇ l_r)/(v cos β)), both arctangents at once, with `E`.
#[inline(always)]
fn slip_angles<E: Elementary>(x: &[f64; 9], t: &Trig, lf: f64, lr: f64) -> [f64; 2] {
    let [a_f, a_r] = E::atan_lanes([
        (x[3] * t.sin_beta + x[5] * lf) / (x[3] * t.cos_beta),
        (x[3] * t.sin_beta - x[5] * lr) / (x[3] * t.cos_beta),
    ]);
    [a_f - x[2], a_r]
}

impl<T: TireModel> VehicleModel for SingleTrackDrift<T> {
    type State = [f64; 9];
    type Input = [f64; 2];

    fn info(&self) -> &'static ModelInfo {
        &INFO
    }

    #[inline]
    fn derivative(&self, x0: &[f64; 9], u: &[f64; 2]) -> [f64; 9] {
        if self.variant == DriftVariant::Published2020 {
            return self.derivative_2020(x0, u);
        }
        match (self.low_speed, self.arithmetic) {
            (_, Arithmetic::Fast) => derivative_fast(self, x0, u),
            (LowSpeed::Physical, Arithmetic::Parity) => self.derivative_physical::<Platform>(x0, u),
            (LowSpeed::CommonRoad, Arithmetic::Parity) => self.derivative_commonroad::<Platform>(x0, u),
        }
    }

    fn configure(&mut self, options: &ModelOptions) {
        self.arithmetic = options.arithmetic;
        self.low_speed = options.low_speed;
        self.gear = options.gear;
        self.grade = Grade::new(options.grade);
    }

    fn arithmetic(&self) -> Arithmetic {
        self.arithmetic
    }

    /// The steering angle is state 3 (CommonRoad's x₃ = δ).
    fn steer_angle(&self, x: &[f64; 9]) -> f64 {
        x[2]
    }

    fn outputs(&self, x: &[f64; 9], u: &[f64; 2]) -> StandardOutputs {
        let f = self.derivative(x, u);
        cg_outputs(x, &f)
    }

    /// CommonRoad `init_std`: the core state, then the rolling wheel speeds
    /// ω_f = v cos β cos δ / R_w and ω_r = v cos β / R_w.
    fn init(&self, c: &[f64; 7]) -> Option<[f64; 9]> {
        let rw = self.wheel_radius;
        Some([
            c[0],
            c[1],
            c[2],
            c[3],
            c[4],
            c[5],
            c[6],
            c[3] * c[6].cos() * c[2].cos() / rw,
            c[3] * c[6].cos() / rw,
        ])
    }
}

#[cfg(test)]
#[allow(clippy::excessive_precision, reason = "reference values keep the digits CommonRoad publishes")]
mod tests {
    use super::*;

    fn bmw() -> SingleTrackDrift {
        SingleTrackDrift::new(&Vehicle::preset("bmw-320i").unwrap()).unwrap()
    }

    /// CommonRoad 3.0.2 `test_derivatives.py::test_std` (vehicle 2, u = [0.15, 0.63 g]): the
    /// published reference, which belongs to `vehicle_dynamics_std_old` (see
    /// [`DriftVariant::Published2020`]); the current version's value at the same point follows.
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
            53.6551710641082451,
            56.7917911784219598,
        ];
        let gt = [
            15.72135120308624,
            0.09255279797193551,
            0.15,
            11.359186518121511,
            0.0529001056654038,
            0.5870894694428362,
            -0.007910389538735838,
            -1403.4833546513996,
            72.25313872307531,
        ];
        let u = [0.15, 0.63 * 9.81];
        let old = bmw().with_variant(DriftVariant::Published2020);
        super::super::tests_support::assert_rel(&old.derivative(&x, &u), &gt, 1e-12);
        // vehicle_dynamics_std of the 3.0.2 package at the same point (computed with the package).
        let current = [
            15.72135120308624,
            0.09255279797193551,
            0.15,
            11.340113304616798,
            0.0529001056654038,
            0.466681022626497,
            -0.02037000180254231,
            -1072.4665253469798,
            -253.94486828306555,
        ];
        super::super::tests_support::assert_rel(&bmw().derivative(&x, &u), &current, 1e-12);
    }

    /// The fast arithmetic (both axles' tires, both slip angles and the four angles' sines and
    /// cosines lane by lane) against the parity one, in both low-speed formulations, along a
    /// run into a turn under braking: the same derivative to 10⁻¹² of its largest component,
    /// but not the same bits (the lane-wise functions are in use).
    #[test]
    fn fast_and_parity_arithmetic_agree() {
        for low_speed in [LowSpeed::Physical, LowSpeed::CommonRoad] {
            let mut fast = bmw();
            fast.configure(&ModelOptions::default().with_low_speed(low_speed));
            let parity = fast.with_arithmetic(Arithmetic::Parity);
            assert_eq!((fast.arithmetic(), parity.arithmetic()), (Arithmetic::Fast, Arithmetic::Parity));
            let mut x = fast.init(&[0.0, 0.0, 0.0, 25.0, 0.0, 0.0, 0.0]).unwrap();
            let u = [0.2, -4.0];
            let mut differ = false;
            for step in 0..3_000 {
                let (a, b) = (fast.derivative(&x, &u), parity.derivative(&x, &u));
                if step % 100 == 0 {
                    let scale = b.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
                    for (i, (a, b)) in a.iter().zip(&b).enumerate() {
                        assert!(
                            (a - b).abs() <= 1e-12 * scale,
                            "{low_speed:?}, step {step}, {i}: {a} vs {b}"
                        );
                    }
                    differ |= a != b;
                }
                for (x, f) in x.iter_mut().zip(b) {
                    *x += 1e-3 * f;
                }
            }
            assert!(differ, "{low_speed:?}");
            assert!(x[5].abs() > 0.1 && x[3] > 3.0, "{low_speed:?}: {x:?}");
        }
    }

    /// The dispatched fast derivative, the AVX2 clone and the baseline x86-64 code give the
    /// same bits, in both low-speed formulations, along a run into a turn under braking.
    #[test]
    fn fast_derivative_bits_are_the_same_at_every_dispatch_level() {
        for low_speed in [LowSpeed::Physical, LowSpeed::CommonRoad] {
            let mut m = bmw();
            m.configure(&ModelOptions::default().with_low_speed(low_speed));
            let mut x = m.init(&[0.0, 0.0, 0.0, 25.0, 0.0, 0.0, 0.0]).unwrap();
            let u = [0.2, -4.0];
            for step in 0..3_000 {
                let best = m.derivative(&x, &u);
                if step % 100 == 0 {
                    let baseline = match low_speed {
                        LowSpeed::Physical => m.derivative_physical::<LaneWise>(&x, &u),
                        LowSpeed::CommonRoad => m.derivative_commonroad::<LaneWise>(&x, &u),
                    };
                    for (level, f) in [("baseline", baseline), ("v3", derivative_fast_v3(&m, &x, &u))] {
                        assert!(
                            best.iter().zip(&f).all(|(a, b)| a.to_bits() == b.to_bits()),
                            "{low_speed:?}, {level}, step {step}"
                        );
                    }
                }
                for (x, f) in x.iter_mut().zip(best) {
                    *x += 1e-3 * f;
                }
            }
        }
    }

    #[test]
    fn finite_at_rest_and_reversing() {
        let m = bmw();
        for v in [0.0, 0.05, 0.1, 0.2, -0.5, -5.0] {
            let x = m.init(&[0.0, 0.0, 0.1, v, 0.0, 0.0, 0.0]).unwrap();
            let f = m.derivative(&x, &[0.1, -3.0]);
            assert!(f.iter().all(|c| c.is_finite()), "v = {v}: {f:?}");
        }
    }
}
