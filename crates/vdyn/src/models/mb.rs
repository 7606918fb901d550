//! `mb`: the multi-body model (29 states): sprung mass with roll, pitch and heave, front and
//! rear unsprung masses with their own roll, heave and lateral motion, four wheel spins, and the
//! lateral compliance of the roll-axis pin joints; reference point at the CG.
//!
//! Source: Althoff & Würsching, "CommonRoad: Vehicle Models", 2020, Sec. 7 (multi-body model,
//! after the DOT vehicle dynamics model), Tables 6–7, and `vehicle_dynamics_mb` of the Python
//! package 3.0.2.
//!
//! Axes as [`super::ks`] for the planar states; CommonRoad's roll, pitch and heave signs (z
//! positions are deflections from the static equilibrium, positive down as in CommonRoad's
//! `g − ΣF_z/m` heave equations). Tires: CommonRoad's PAC2002 combined slip ([`crate::tire::pac2002`]) by
//! default, or any [`crate::tire::TireModel`] ([`MultiBody::with_tires`]), with camber from roll
//! and roll steer (CommonRoad's per-wheel camber, passed as the tire's γ), normal loads from the
//! vertical tire deflection.
//!
//! # Standstill and low speed
//!
//! [`LowSpeed::CommonRoad`]: for |v_x| < 0.1 m/s the slip ratios and slip angles are zero and
//! the planar states (the first six derivatives) follow the kinematic single-track model about
//! the CG. CommonRoad's Python raises `ZeroDivisionError` when a wheel's longitudinal speed is
//! clipped to zero while |v_x| ≥ 0.1 m/s (reversing, or a fast yaw at low speed); vdyn sets that
//! wheel's slip ratio to zero instead, and a slip angle whose denominator is exactly zero to
//! ±π/2 (0 if its numerator is zero too). Wheel spin rates below zero are held at zero (their
//! derivative is zero), as in CommonRoad. Negative normal loads (a lifted wheel) are not
//! clipped, as in CommonRoad. This is the mode in which a launch at full lock is trapped near
//! 0.1 m/s and a braked car reverses and spins.
//!
//! [`LowSpeed::Physical`] (the default): u₂ is a drive/brake demand ([`super::longitudinal`]).
//! Below 2 m/s and in reverse, the rolling vehicle of `std` (`RollingTrack` in `std`,
//! with the four wheels' inertia) drives v_x; the yaw rate, the lateral velocities of the sprung
//! and unsprung masses and the wheel speeds follow their rolling values (b ψ̇, v_y ± … , each
//! wheel's longitudinal speed over R_w) and relax onto them; the tires supply the forces of that
//! motion (m(a_x + g sin θ), m a_y and I_z ψ̈ split over the axles by statics), which the
//! suspension, the roll axes and the heave equations carry as in the dynamic model. From 2 to
//! 6 m/s the tire forces and the planar derivatives blend into the dynamic ones (smoothstep);
//! above, CommonRoad's equations with the grade (−g sin θ along body x, g cos θ in the heave
//! equations and the static spring forces) and each wheel's brake torque through the
//! stick–slip law. Forward on level ground with rolling wheels this is CommonRoad's derivative
//! to rounding. `init` is CommonRoad's `init_mb` (level-ground deflections) in both modes.
//!
//! # Wheel names and the roll sign (CommonRoad's model is a mirror image)
//!
//! CommonRoad took the multi-body equations from an SAE source (y right) and reads the planar
//! states in its own axes (y left, yaw counter-clockwise) without renaming the wheels. Its
//! equations put the wheels it calls *left* (`LF`, `LR`) at y = −T/2, i.e. on the **right** in
//! CommonRoad's axes: their wheel speed is u = v_x + (T/2) ψ̇ (the outer, faster wheel in a left
//! turn), and a forward force on them yaws the car clockwise, (F_x,LF − F_x,RF)·T/2 in ΣN.
//! Consistently, its roll angles (`roll`, `roll_front`, `roll_rear`) are positive with the
//! **left side down** (the negative of ISO 8855 roll in these axes): F_z,LF = K_zt (z_uf − (T_f/2)
//! sin φ_uf + …) unloads CommonRoad's `LF` wheel for φ > 0, and a leftward lateral force below
//! the centre of gravity gives a negative roll moment (−F_RAF · h in ΣL). So in a left turn the
//! body rolls outwards with a *negative* roll angle, and CommonRoad's `F_z_LF` is the load of
//! the outer, right front wheel.
//!
//! vdyn keeps the state order and the derivative exactly as CommonRoad (parity), and names the
//! wheels by where they are in the model's axes: [`MultiBody::normal_loads`] returns [left
//! front, right front, left rear, right rear] = CommonRoad's [F_z_RF, F_z_LF, F_z_RR, F_z_LR],
//! and the wheel-spin states 23–26 (CommonRoad's ω_LF, ω_RF, ω_LR, ω_RR) are named `omega_rf`,
//! `omega_lf`, `omega_rr`, `omega_lr`.
//!
//! # Domain
//!
//! The suspension equations divide by cos φ and assume small roll; with negative normal loads
//! fed to the tire formula the model has no lift-off or rollover mechanics. Beyond wheel lift the
//! state can grow without bound and overflow: the run engine then stops with an error naming
//! the time and the state ([`crate::sim::SimError`]). CommonRoad's Python does the same or raises
//! `ZeroDivisionError` (see `vdyn simulate` with `sine-with-dwell.toml` and `model = "mb"`).
//!
//! Arithmetic: by default ([`Arithmetic::Fast`]) the four tires are evaluated together, lane by
//! lane ([`TireModel::forces_xy_lanes`]; for CommonRoad's PAC2002
//! [`crate::tire::pac2002::forces_lanes`], with cos(atan x) as 1/√(1 + x²) in the combined-slip
//! weights), and so are the arctangents of the four slip angles and the body slip angle and the
//! sines and cosines of the eight angles the equations take ([`crate::lanes`]): one vector kernel
//! call for several arguments instead of one `libm` call each, within 2 ulp of the platform's
//! values and 10⁻¹² of CommonRoad's derivative. [`Arithmetic::Parity`] calls the platform's
//! functions one by one in CommonRoad's order, bit for bit.

use super::constraints::InputLimits;
use super::ks::{INPUT_ROLES, INPUTS, RELAX_TIME, STEER, X, Y, YAW, YAW_RATE, ks_cog, ks_cog_beta_yaw};
use super::longitudinal::{Demand, Grade, handover_weight};
use super::st::G;
use super::std_drift::{LOW_SPEED_BAND, RollingTrack, WHEEL_STICK_TIME};
use super::{
    Arithmetic, Channel, Gear, LowSpeed, ModelError, ModelInfo, ModelOptions, StandardOutputs, VehicleModel,
    WithTires, need, need_group,
};
use crate::Vehicle;
use crate::math::{Elementary, LaneWise, Platform};
use crate::tire::{AnyTire, CommonRoadPac2002, TireModel};

const fn s(name: &'static str, unit: &'static str, description: &'static str) -> Channel {
    Channel { name, unit, description }
}

/// The description of `mb`.
pub static INFO: ModelInfo = ModelInfo {
    name: "mb",
    title: "multi-body model, 29 states, PAC2002 tires or the vehicle's [tires] (CommonRoad MB)",
    states: &[
        X,
        Y,
        STEER,
        s("vx", "m/s", "longitudinal velocity of the CG in body axes"),
        YAW,
        YAW_RATE,
        s("roll", "rad", "roll angle of the sprung mass, positive left side down (CommonRoad's sign)"),
        s("roll_rate", "rad/s", "roll rate of the sprung mass"),
        s("pitch", "rad", "pitch angle of the sprung mass"),
        s("pitch_rate", "rad/s", "pitch rate of the sprung mass"),
        s("vy", "m/s", "lateral velocity of the sprung mass in body axes, positive left"),
        s("z", "m", "heave of the sprung mass from equilibrium"),
        s("vz", "m/s", "heave velocity of the sprung mass"),
        s("roll_front", "rad", "roll angle of the front unsprung mass, positive left side down"),
        s("roll_rate_front", "rad/s", "roll rate of the front unsprung mass"),
        s("vy_front", "m/s", "lateral velocity of the front unsprung mass"),
        s("z_front", "m", "heave (tire deflection) of the front unsprung mass"),
        s("vz_front", "m/s", "heave velocity of the front unsprung mass"),
        s("roll_rear", "rad", "roll angle of the rear unsprung mass, positive left side down"),
        s("roll_rate_rear", "rad/s", "roll rate of the rear unsprung mass"),
        s("vy_rear", "m/s", "lateral velocity of the rear unsprung mass"),
        s("z_rear", "m", "heave (tire deflection) of the rear unsprung mass"),
        s("vz_rear", "m/s", "heave velocity of the rear unsprung mass"),
        s("omega_rf", "rad/s", "right front wheel spin rate (CommonRoad's omega_LF, see the module docs)"),
        s("omega_lf", "rad/s", "left front wheel spin rate (CommonRoad's omega_RF)"),
        s("omega_rr", "rad/s", "right rear wheel spin rate (CommonRoad's omega_LR)"),
        s("omega_lr", "rad/s", "left rear wheel spin rate (CommonRoad's omega_RR)"),
        s("delta_y_front", "m", "lateral compliance deflection at the front roll-axis pin"),
        s("delta_y_rear", "m", "lateral compliance deflection at the rear roll-axis pin"),
    ],
    inputs: &INPUTS,
    input_roles: &INPUT_ROLES,
    reference_point: "centre of gravity",
    source: "Althoff & Würsching, CommonRoad: Vehicle Models, 2020, Sec. 7; vehicle_dynamics_mb, commonroad-vehicle-models 3.0.2",
    standstill: "accel is a drive/brake demand turned into wheel torques m R_w u2 (negative: brake torques that stop the car and hold it); rolling vehicle below 2 m/s and in reverse, smooth hand-over to CommonRoad's equations by 6 m/s; low_speed = commonroad: CommonRoad's switch at 0.1 m/s",
};

/// The multi-body model's parameters (CommonRoad symbols in the field docs), generic over the
/// tire model `T`: CommonRoad's PAC2002 by default (the presets), any [`TireModel`] otherwise
/// ([`MultiBody::with_tires`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MultiBody<T: TireModel = CommonRoadPac2002> {
    /// Distance from the CG forward to the front axle [m] (CommonRoad `a`, Gillespie `b`); the
    /// vehicle's `cg_to_front_axle`.
    pub a: f64,
    /// Distance from the CG back to the rear axle [m] (CommonRoad `b`, Gillespie `c`); the
    /// vehicle's `cg_to_rear_axle`.
    pub b: f64,
    /// Total mass [kg] (CommonRoad `m`); the vehicle's `mass`.
    pub m: f64,
    /// Yaw moment of inertia about the CG [kg·m²] (CommonRoad `I_z`); the vehicle's `yaw_inertia`.
    pub i_z: f64,
    /// Effective (rolling) wheel radius [m] (CommonRoad `R_w`); the vehicle's `wheel_radius`.
    pub r_w: f64,
    /// Track width, front [m] (CommonRoad `T_f`); the vehicle's `track_front`.
    pub t_f: f64,
    /// Track width, rear [m] (CommonRoad `T_r`); the vehicle's `track_rear`.
    pub t_r: f64,
    /// Sprung mass [kg] (`m_s`, SMASS); the vehicle's `multibody.sprung_mass`.
    pub m_s: f64,
    /// Unsprung mass, front axle [kg] (`m_uf`, UMASSF); the vehicle's
    /// `multibody.unsprung_mass_front`.
    pub m_uf: f64,
    /// Unsprung mass, rear axle [kg] (`m_ur`, UMASSR); the vehicle's
    /// `multibody.unsprung_mass_rear`.
    pub m_ur: f64,
    /// Roll moment of inertia of the sprung mass [kg·m²] (`I_Phi_s`, IXS); the vehicle's
    /// `multibody.sprung_roll_inertia`.
    pub i_phi_s: f64,
    /// Pitch moment of inertia of the sprung mass [kg·m²] (`I_y_s`, IYS); the vehicle's
    /// `multibody.sprung_pitch_inertia`.
    pub i_y_s: f64,
    /// Product of inertia xz of the sprung mass [kg·m²] (`I_xz_s`, IXZ); the vehicle's
    /// `multibody.sprung_xz_inertia`.
    pub i_xz_s: f64,
    /// Suspension spring rate, front [N/m] (`K_sf`, KSF); the vehicle's
    /// `multibody.suspension_spring_front`.
    pub k_sf: f64,
    /// Suspension damping rate, front [N·s/m] (`K_sdf`, KSDF); the vehicle's
    /// `multibody.suspension_damping_front`.
    pub k_sdf: f64,
    /// Suspension spring rate, rear [N/m] (`K_sr`, KSR); the vehicle's
    /// `multibody.suspension_spring_rear`.
    pub k_sr: f64,
    /// Suspension damping rate, rear [N·s/m] (`K_sdr`, KSDR); the vehicle's
    /// `multibody.suspension_damping_rear`.
    pub k_sdr: f64,
    /// Lateral spring rate at the compliant pin joint between sprung and unsprung masses [N/m]
    /// (`K_ras`, KRAS); the vehicle's `multibody.roll_pin_lateral_stiffness`.
    pub k_ras: f64,
    /// Damping rate at the compliant pin joint [N·s/m] (`K_rad`, KRADP); the vehicle's
    /// `multibody.roll_pin_lateral_damping`.
    pub k_rad: f64,
    /// Auxiliary torsion roll stiffness per axle, front (normally negative) [N·m/rad] (`K_tsf`);
    /// the vehicle's `multibody.aux_roll_stiffness_front`.
    pub k_tsf: f64,
    /// Auxiliary torsion roll stiffness per axle, rear (normally negative) [N·m/rad] (`K_tsr`); the
    /// vehicle's `multibody.aux_roll_stiffness_rear`.
    pub k_tsr: f64,
    /// Vertical spring rate of a tire [N/m] (`K_zt`); the vehicle's
    /// `multibody.tire_vertical_stiffness`.
    pub k_zt: f64,
    /// Height of the roll axis above ground, front [m] (`h_raf`, HRAF); the vehicle's
    /// `multibody.roll_axis_height_front`.
    pub h_raf: f64,
    /// Height of the roll axis above ground, rear [m] (`h_rar`, HRAR); the vehicle's
    /// `multibody.roll_axis_height_rear`.
    pub h_rar: f64,
    /// Height of the sprung-mass CG above ground [m] (`h_s`, HS); the vehicle's
    /// `multibody.sprung_cg_height`.
    pub h_s: f64,
    /// Roll moment of inertia of the front unsprung mass [kg·m²] (`I_uf`, IXUF); the vehicle's
    /// `multibody.unsprung_roll_inertia_front`.
    pub i_uf: f64,
    /// Roll moment of inertia of the rear unsprung mass [kg·m²] (`I_ur`, IXUR); the vehicle's
    /// `multibody.unsprung_roll_inertia_rear`.
    pub i_ur: f64,
    /// Spin moment of inertia of one wheel [kg·m²] (`I_y_w`); the vehicle's
    /// `multibody.wheel_spin_inertia`.
    pub i_y_w: f64,
    /// Lateral compliance of tire, wheel and suspension, per tire [m/N] (`K_lt`, KLT); the
    /// vehicle's `multibody.tire_lateral_compliance`.
    pub k_lt: f64,
    /// Share of the brake torque on the front axle [-] (`T_sb`); the vehicle's
    /// `multibody.brake_split_front`.
    pub t_sb: f64,
    /// Share of the engine torque on the front axle [-] (`T_se`; 0 is rear-wheel drive); the
    /// vehicle's `multibody.drive_split_front`.
    pub t_se: f64,
    /// Roll-steer coefficient, front [rad/m] (`D_f`, DF); the vehicle's
    /// `multibody.roll_steer_front`.
    pub d_f: f64,
    /// Roll-steer coefficient, rear [rad/m] (`D_r`, DR); the vehicle's `multibody.roll_steer_rear`.
    pub d_r: f64,
    /// Second-order roll-steer coefficient, front [-] (`E_f`, EF; zero in all presets); the
    /// vehicle's `multibody.roll_steer_quadratic_front`.
    pub e_f: f64,
    /// Second-order roll-steer coefficient, rear [-] (`E_r`, ER; zero in all presets); the
    /// vehicle's `multibody.roll_steer_quadratic_rear`.
    pub e_r: f64,
    /// The tires [left front, right front, left rear, right rear], left and right where the
    /// wheels are in the model's axes (y left): the right ones carry the tire mirrored
    /// ([`TireModel::mirrored`]).
    pub tires: [T; 4],
    /// The longitudinal friction coefficient μ_x [-] that limits the brake of the rolling
    /// vehicle at low speed: the front tire's peak μ_x at its static load (CommonRoad's tire:
    /// p_dx1); unlimited for a tire without a friction limit.
    pub brake_friction: f64,
    /// The steering and longitudinal input limits (the vehicle's `[steering]` and
    /// `[longitudinal]`), applied as CommonRoad applies them.
    pub limits: InputLimits,
    /// How to evaluate the right-hand side ([`Arithmetic::Fast`] unless asked otherwise).
    pub arithmetic: Arithmetic,
    /// Standstill and low speed (see the module docs).
    pub low_speed: LowSpeed,
    /// The direction a positive demand drives in ([`LowSpeed::Physical`]).
    pub gear: Gear,
    /// The road grade's gravity components ([`LowSpeed::Physical`]).
    pub grade: Grade,
}

impl MultiBody {
    /// Builds the model with CommonRoad's PAC2002 `[tire]` on every wheel; needs mass, yaw
    /// inertia, wheel radius, track widths, `[multibody]` and `[tire]`.
    pub fn new(v: &Vehicle) -> Result<Self, ModelError> {
        let tire = CommonRoadPac2002::new(*need_group(v, &v.tire, "tire", "the mb model")?);
        MultiBody::with_tires(v, tire, tire)
    }

    /// The model with the vehicle's tires: its `[tires]` (any tire model, through [`AnyTire`])
    /// if it has them, else CommonRoad's PAC2002 `[tire]` ([`MultiBody::new`]), so that the
    /// presets keep their monomorphised CommonRoad path.
    ///
    /// # Errors
    ///
    /// As [`MultiBody::new`], and [`crate::Vehicle::axle_tires`]'s.
    pub fn build(v: &Vehicle) -> Result<WithTires<MultiBody, MultiBody<AnyTire>>, ModelError> {
        match v.axle_tires()? {
            Some(t) => Ok(WithTires::Custom(MultiBody::with_tires(v, t.front.clone(), t.rear.clone())?)),
            None => Ok(WithTires::CommonRoad(MultiBody::new(v)?)),
        }
    }
}

impl<T: TireModel + Clone> MultiBody<T> {
    /// Builds the model with the tire `front` on the front wheels and `rear` on the rear ones,
    /// each as mounted on the left (the right wheels get it mirrored); the other parameters from
    /// the vehicle: mass, yaw inertia, wheel radius, track widths and `[multibody]`.
    pub fn with_tires(v: &Vehicle, front: T, rear: T) -> Result<Self, ModelError> {
        let what = "the mb model";
        let mb = need_group(v, &v.multibody, "multibody", what)?;
        let mass = need(v, v.mass, "mass", what)?;
        let static_front = 0.5 * mass * G * v.cg_to_rear_axle / v.wheelbase();
        let brake_friction = front.friction(static_front).map_or(f64::INFINITY, |(mu_x, _)| mu_x);
        let (front_right, rear_right) = (front.mirrored(), rear.mirrored());
        Ok(MultiBody {
            a: v.cg_to_front_axle,
            b: v.cg_to_rear_axle,
            m: mass,
            i_z: need(v, v.yaw_inertia, "yaw_inertia", what)?,
            r_w: need(v, v.wheel_radius, "wheel_radius", what)?,
            t_f: need(v, v.track_front, "track_front", what)?,
            t_r: need(v, v.track_rear, "track_rear", what)?,
            m_s: mb.sprung_mass,
            m_uf: mb.unsprung_mass_front,
            m_ur: mb.unsprung_mass_rear,
            i_phi_s: mb.sprung_roll_inertia,
            i_y_s: mb.sprung_pitch_inertia,
            i_xz_s: mb.sprung_xz_inertia,
            k_sf: mb.suspension_spring_front,
            k_sdf: mb.suspension_damping_front,
            k_sr: mb.suspension_spring_rear,
            k_sdr: mb.suspension_damping_rear,
            k_ras: mb.roll_pin_lateral_stiffness,
            k_rad: mb.roll_pin_lateral_damping,
            k_tsf: mb.aux_roll_stiffness_front,
            k_tsr: mb.aux_roll_stiffness_rear,
            k_zt: mb.tire_vertical_stiffness,
            h_raf: mb.roll_axis_height_front,
            h_rar: mb.roll_axis_height_rear,
            h_s: mb.sprung_cg_height,
            i_uf: mb.unsprung_roll_inertia_front,
            i_ur: mb.unsprung_roll_inertia_rear,
            i_y_w: mb.wheel_spin_inertia,
            k_lt: mb.tire_lateral_compliance,
            t_sb: mb.brake_split_front,
            t_se: mb.drive_split_front,
            d_f: mb.roll_steer_front,
            d_r: mb.roll_steer_rear,
            e_f: mb.roll_steer_quadratic_front,
            e_r: mb.roll_steer_quadratic_rear,
            tires: [front, front_right, rear, rear_right],
            brake_friction,
            limits: InputLimits::of(v),
            arithmetic: Arithmetic::Fast,
            low_speed: LowSpeed::default(),
            gear: Gear::default(),
            grade: Grade::LEVEL,
        })
    }

    /// The same model with another way of evaluating it.
    pub fn with_arithmetic(mut self, arithmetic: Arithmetic) -> Self {
        self.arithmetic = arithmetic;
        self
    }
}

impl<T: TireModel> MultiBody<T> {
    /// The tire normal loads [left front, right front, left rear, right rear] [N] of a state,
    /// left and right in the model's axes (y left), from the vertical tire deflections
    /// (CommonRoad's F_z = K_zt · deflection). That is CommonRoad's [F_z_RF, F_z_LF, F_z_RR,
    /// F_z_LR]: CommonRoad's `L` wheels sit at y = −T/2 (see the module docs). In a left turn the
    /// right (outer) loads grow. A negative load means the wheel has lifted off; the model passes
    /// it to the tire formula as CommonRoad does.
    pub fn normal_loads(&self, x: &[f64; 29]) -> [f64; 4] {
        let p = self;
        // CommonRoad's F_z_LF … F_z_RR, in its order.
        let cr_lf = (x[16] + p.r_w * (x[13].cos() - 1.0) - 0.5 * p.t_f * x[13].sin()) * p.k_zt;
        let cr_rf = (x[16] + p.r_w * (x[13].cos() - 1.0) + 0.5 * p.t_f * x[13].sin()) * p.k_zt;
        let cr_lr = (x[21] + p.r_w * (x[18].cos() - 1.0) - 0.5 * p.t_r * x[18].sin()) * p.k_zt;
        let cr_rr = (x[21] + p.r_w * (x[18].cos() - 1.0) + 0.5 * p.t_r * x[18].sin()) * p.k_zt;
        [cr_rf, cr_lf, cr_rr, cr_lr]
    }
}

/// num/den, the argument of a slip angle's arctangent, with den = 0 defined (±∞, so ±π/2 for
/// the angle, or 0 for 0/0) where CommonRoad raises.
#[inline(always)]
fn ratio(num: f64, den: f64) -> f64 {
    if den == 0.0 && num == 0.0 { 0.0 } else { num / den }
}

/// Slip ratio 1 − R_w ω / u_w, zero where CommonRoad divides by a zero wheel speed.
fn slip_ratio(r_w: f64, omega: f64, u_w: f64) -> f64 {
    if u_w == 0.0 { 0.0 } else { 1.0 - r_w * omega / u_w }
}

impl<T: TireModel> MultiBody<T> {
    #[allow(clippy::too_many_lines)]
    #[inline(always)]
    /// The right-hand side with the elementary functions `E`.
    fn derivative_in<E: Elementary>(&self, x: &[f64; 29], u: &[f64; 2]) -> [f64; 29] {
        let p = self;
        let phys = p.low_speed == LowSpeed::Physical;
        let (u, d) = if phys {
            ([p.limits.steering_rate(x[2], u[0]), 0.0], Demand::resolve(&p.limits, p.gear, x[3], u[1]))
        } else {
            (p.limits.apply(x[2], x[3], u), Demand::default())
        };
        // The dynamic model's weight: CommonRoad's switch, or the physical hand-over (forward only).
        let w = if phys {
            if x[3] > 0.0 { handover_weight(x[3], LOW_SPEED_BAND.0, LOW_SPEED_BAND.1) } else { 0.0 }
        } else if x[3].abs() < 0.1 {
            0.0
        } else {
            1.0
        };
        let low = w == 0.0;
        let grade = if phys { p.grade } else { Grade::LEVEL };
        // The arctangents of the four slip angles and the body slip angle, at once.
        let nf = x[10] + p.a * x[5] - x[14] * (p.r_w - x[16]);
        let nr = x[10] - p.b * x[5] - x[19] * (p.r_w - x[21]);
        let atans = E::atan_lanes([
            ratio(nf, x[3] + 0.5 * p.t_f * x[5]),
            ratio(nf, x[3] - 0.5 * p.t_f * x[5]),
            ratio(nr, x[3] + 0.5 * p.t_r * x[5]),
            ratio(nr, x[3] - 0.5 * p.t_r * x[5]),
            x[10] / x[3],
            0.0,
        ]);
        let beta = if low { 0.0 } else { atans[4] };
        let vel = (E::square(x[3]) + E::square(x[10])).sqrt();
        // The sines and cosines of every angle the equations take them of, at once.
        let (sines, cosines) =
            E::sin_cos_lanes([x[13], x[18], x[2], x[6], x[6] - x[13], x[6] - x[18], beta + x[4], x[4]]);
        let [s_uf, s_ur, sd, sr, s_dpf, s_dpr, s_course, s_yaw] = sines;
        let [c_uf, c_ur, cd, cr, c_dpf, c_dpr, c_course, c_yaw] = cosines;

        // Vertical tire forces.
        let f_z_lf = (x[16] + p.r_w * (c_uf - 1.0) - 0.5 * p.t_f * s_uf) * p.k_zt;
        let f_z_rf = (x[16] + p.r_w * (c_uf - 1.0) + 0.5 * p.t_f * s_uf) * p.k_zt;
        let f_z_lr = (x[21] + p.r_w * (c_ur - 1.0) - 0.5 * p.t_r * s_ur) * p.k_zt;
        let f_z_rr = (x[21] + p.r_w * (c_ur - 1.0) + 0.5 * p.t_r * s_ur) * p.k_zt;

        // Wheel longitudinal speeds, clipped at zero.
        let u_w_lf = ((x[3] + 0.5 * p.t_f * x[5]) * cd + (x[10] + p.a * x[5]) * sd).max(0.0);
        let u_w_rf = ((x[3] - 0.5 * p.t_f * x[5]) * cd + (x[10] + p.a * x[5]) * sd).max(0.0);
        let u_w_lr = (x[3] + 0.5 * p.t_r * x[5]).max(0.0);
        let u_w_rr = (x[3] - 0.5 * p.t_r * x[5]).max(0.0);

        let (s_lf, s_rf, s_lr, s_rr) = if low {
            (0.0, 0.0, 0.0, 0.0)
        } else {
            (
                slip_ratio(p.r_w, x[23], u_w_lf),
                slip_ratio(p.r_w, x[24], u_w_rf),
                slip_ratio(p.r_w, x[25], u_w_lr),
                slip_ratio(p.r_w, x[26], u_w_rr),
            )
        };
        let (alpha_lf, alpha_rf, alpha_lr, alpha_rr) =
            if low { (0.0, 0.0, 0.0, 0.0) } else { (atans[0] - x[2], atans[1] - x[2], atans[2], atans[3]) };

        // Suspension deflections and their rates.
        let zf = (p.h_s - p.r_w + x[16] - x[11]) / cr - p.h_s + p.r_w + p.a * x[8];
        let zr = (p.h_s - p.r_w + x[21] - x[11]) / cr - p.h_s + p.r_w - p.b * x[8];
        let z_slf = zf + 0.5 * (x[6] - x[13]) * p.t_f;
        let z_srf = zf - 0.5 * (x[6] - x[13]) * p.t_f;
        let z_slr = zr + 0.5 * (x[6] - x[18]) * p.t_r;
        let z_srr = zr - 0.5 * (x[6] - x[18]) * p.t_r;
        let dz_slf = x[17] - x[12] + p.a * x[9] + 0.5 * (x[7] - x[14]) * p.t_f;
        let dz_srf = x[17] - x[12] + p.a * x[9] - 0.5 * (x[7] - x[14]) * p.t_f;
        let dz_slr = x[22] - x[12] - p.b * x[9] + 0.5 * (x[7] - x[19]) * p.t_r;
        let dz_srr = x[22] - x[12] - p.b * x[9] - 0.5 * (x[7] - x[19]) * p.t_r;

        // Camber from roll and roll steer.
        let gamma_lf = x[6] + p.d_f * z_slf + p.e_f * E::square(z_slf);
        let gamma_rf = x[6] - p.d_f * z_srf - p.e_f * E::square(z_srf);
        let gamma_lr = x[6] + p.d_r * z_slr + p.e_r * E::square(z_slr);
        let gamma_rr = x[6] - p.d_r * z_srr - p.e_r * E::square(z_srr);

        // Tire forces.
        // κ = −s: CommonRoad's slip is positive braking, the tire's positive driving. CommonRoad's
        // `LF`/`LR` wheels are the right ones (module docs).
        // The four tires at once (lane by lane for CommonRoad's tire in the fast arithmetic).
        let [t_left_f, t_right_f, t_left_r, t_right_r] = &p.tires;
        let ([f_x_lf, f_x_rf, f_x_lr, f_x_rr], [f_y_lf, f_y_rf, f_y_lr, f_y_rr]) = T::forces_xy_lanes(
            [t_right_f, t_left_f, t_right_r, t_left_r],
            [f_z_lf, f_z_rf, f_z_lr, f_z_rr],
            [-s_lf, -s_rf, -s_lr, -s_rr],
            [alpha_lf, alpha_rf, alpha_lr, alpha_rr],
            [gamma_lf, gamma_rf, gamma_lr, gamma_rr],
            E::ARITHMETIC,
        );

        // In the physical low-speed band the tires supply the forces of the rolling vehicle
        // (blended in with the weight w), which the suspension and the roll axes then carry.
        let band = (phys && w < 1.0).then(|| p.rolling_band(x, u[0], &d));
        let mix =
            |dynamic: f64, rolling: f64| if w > 0.0 { w * dynamic + (1.0 - w) * rolling } else { rolling };
        let [f_x_lf, f_x_rf, f_x_lr, f_x_rr, f_y_lf, f_y_rf, f_y_lr, f_y_rr] = match &band {
            Some(b) => [
                mix(f_x_lf, b.fx[0]),
                mix(f_x_rf, b.fx[1]),
                mix(f_x_lr, b.fx[2]),
                mix(f_x_rr, b.fx[3]),
                mix(f_y_lf, b.fy[0]),
                mix(f_y_rf, b.fy[1]),
                mix(f_y_lr, b.fy[2]),
                mix(f_y_rr, b.fy[3]),
            ],
            None => [f_x_lf, f_x_rf, f_x_lr, f_x_rr, f_y_lf, f_y_rf, f_y_lr, f_y_rr],
        };

        // Compliant joint equations.
        let delta_z_f = p.h_s - p.r_w + x[16] - x[11];
        let delta_z_r = p.h_s - p.r_w + x[21] - x[11];
        let dot_delta_phi_f = x[7] - x[14];
        let dot_delta_phi_r = x[7] - x[19];
        let dot_delta_z_f = x[17] - x[12];
        let dot_delta_z_r = x[22] - x[12];
        let dot_delta_y_f = x[10] + p.a * x[5] - x[15];
        let dot_delta_y_r = x[10] - p.b * x[5] - x[20];
        let delta_f = delta_z_f * sr - x[27] * cr - (p.h_raf - p.r_w) * s_dpf;
        let delta_r = delta_z_r * sr - x[28] * cr - (p.h_rar - p.r_w) * s_dpr;
        let dot_delta_f = (delta_z_f * cr + x[27] * sr) * x[7] + dot_delta_z_f * sr
            - dot_delta_y_f * cr
            - (p.h_raf - p.r_w) * c_dpf * dot_delta_phi_f;
        let dot_delta_r = (delta_z_r * cr + x[28] * sr) * x[7] + dot_delta_z_r * sr
            - dot_delta_y_r * cr
            - (p.h_rar - p.r_w) * c_dpr * dot_delta_phi_r;
        let f_raf = delta_f * p.k_ras + dot_delta_f * p.k_rad;
        let f_rar = delta_r * p.k_ras + dot_delta_r * p.k_rad;

        // Suspension forces.
        let static_f = p.m_s * grade.normal * p.b / (2.0 * (p.a + p.b));
        let static_r = p.m_s * grade.normal * p.a / (2.0 * (p.a + p.b));
        let f_slf = static_f - z_slf * p.k_sf - dz_slf * p.k_sdf + (x[6] - x[13]) * p.k_tsf / p.t_f;
        let f_srf = static_f - z_srf * p.k_sf - dz_srf * p.k_sdf - (x[6] - x[13]) * p.k_tsf / p.t_f;
        let f_slr = static_r - z_slr * p.k_sr - dz_slr * p.k_sdr + (x[6] - x[18]) * p.k_tsr / p.t_r;
        let f_srr = static_r - z_srr * p.k_sr - dz_srr * p.k_sdr - (x[6] - x[18]) * p.k_tsr / p.t_r;

        // Sums of forces and moments.
        let sum_x = f_x_lr + f_x_rr + (f_x_lf + f_x_rf) * cd - (f_y_lf + f_y_rf) * sd;
        let sum_n = (f_y_lf + f_y_rf) * p.a * cd
            + (f_x_lf + f_x_rf) * p.a * sd
            + (f_y_rf - f_y_lf) * 0.5 * p.t_f * sd
            + (f_x_lf - f_x_rf) * 0.5 * p.t_f * cd
            + (f_x_lr - f_x_rr) * 0.5 * p.t_r
            - (f_y_lr + f_y_rr) * p.b;
        let sum_y_s = (f_raf + f_rar) * cr + (f_slf + f_slr + f_srf + f_srr) * sr;
        let sum_l = 0.5 * f_slf * p.t_f + 0.5 * f_slr * p.t_r
            - 0.5 * f_srf * p.t_f
            - 0.5 * f_srr * p.t_r
            - f_raf / cr * (p.h_s - x[11] - p.r_w + x[16] - (p.h_raf - p.r_w) * c_uf)
            - f_rar / cr * (p.h_s - x[11] - p.r_w + x[21] - (p.h_rar - p.r_w) * c_ur);
        let sum_z_s = (f_slf + f_slr + f_srf + f_srr) * cr - (f_raf + f_rar) * sr;
        let sum_m_s = p.a * (f_slf + f_srf) - p.b * (f_slr + f_srr)
            + ((f_x_lf + f_x_rf) * cd - (f_y_lf + f_y_rf) * sd + f_x_lr + f_x_rr) * (p.h_s - x[11]);
        let sum_l_uf = 0.5 * f_srf * p.t_f - 0.5 * f_slf * p.t_f - f_raf * (p.h_raf - p.r_w)
            + f_z_lf * (p.r_w * s_uf + 0.5 * p.t_f * c_uf - p.k_lt * f_y_lf)
            - f_z_rf * (-p.r_w * s_uf + 0.5 * p.t_f * c_uf + p.k_lt * f_y_rf)
            - ((f_y_lf + f_y_rf) * cd + (f_x_lf + f_x_rf) * sd) * (p.r_w - x[16]);
        let sum_l_ur = 0.5 * f_srr * p.t_r - 0.5 * f_slr * p.t_r - f_rar * (p.h_rar - p.r_w)
            + f_z_lr * (p.r_w * s_ur + 0.5 * p.t_r * c_ur - p.k_lt * f_y_lr)
            - f_z_rr * (-p.r_w * s_ur + 0.5 * p.t_r * c_ur + p.k_lt * f_y_rr)
            - (f_y_lr + f_y_rr) * (p.r_w - x[21]);
        let sum_z_uf = f_z_lf + f_z_rf + f_raf * sr - (f_slf + f_srf) * cr;
        let sum_z_ur = f_z_lr + f_z_rr + f_rar * sr - (f_slr + f_srr) * cr;
        let sum_y_uf = (f_y_lf + f_y_rf) * cd + (f_x_lf + f_x_rf) * sd - f_raf * cr - (f_slf + f_srf) * sr;
        let sum_y_ur = (f_y_lr + f_y_rr) - f_rar * cr - (f_slr + f_srr) * sr;

        let mut f = [0.0; 29];
        if phys {
            f[0] = c_course * vel;
            f[1] = s_course * vel;
            f[2] = u[0];
            f[3] = 1.0 / p.m * sum_x + x[5] * x[10] - grade.along;
            f[4] = x[5];
            f[5] = 1.0 / (p.i_z - p.i_xz_s * p.i_xz_s / p.i_phi_s) * (sum_n + p.i_xz_s / p.i_phi_s * sum_l);
        } else if low {
            let lwb = p.a + p.b;
            let ks = ks_cog(&p.limits, p.b, lwb, x, &u);
            let (_, dd_psi) = ks_cog_beta_yaw(p.b, lwb, x[2], x[3], x[6], &u);
            f[..5].copy_from_slice(&ks);
            f[5] = dd_psi;
        } else {
            f[0] = c_course * vel;
            f[1] = s_course * vel;
            f[2] = u[0];
            f[3] = 1.0 / p.m * sum_x + x[5] * x[10];
            f[4] = x[5];
            f[5] = 1.0 / (p.i_z - E::square(p.i_xz_s) / p.i_phi_s) * (sum_n + p.i_xz_s / p.i_phi_s * sum_l);
        }
        f[6] = x[7];
        f[7] = 1.0 / (p.i_phi_s - E::square(p.i_xz_s) / p.i_z) * (p.i_xz_s / p.i_z * sum_n + sum_l);
        f[8] = x[9];
        f[9] = 1.0 / p.i_y_s * sum_m_s;
        f[10] = 1.0 / p.m_s * sum_y_s - x[5] * x[3];
        f[11] = x[12];
        f[12] = grade.normal - 1.0 / p.m_s * sum_z_s;
        f[13] = x[14];
        f[14] = 1.0 / p.i_uf * sum_l_uf;
        f[15] = 1.0 / p.m_uf * sum_y_uf - x[5] * x[3];
        f[16] = x[17];
        f[17] = grade.normal - 1.0 / p.m_uf * sum_z_uf;
        f[18] = x[19];
        f[19] = 1.0 / p.i_ur * sum_l_ur;
        f[20] = 1.0 / p.m_ur * sum_y_ur - x[5] * x[3];
        f[21] = x[22];
        f[22] = grade.normal - 1.0 / p.m_ur * sum_z_ur;

        // Wheel spins: drive and brake torques T = m R_w u₂, split front/rear then left/right.
        if phys {
            // The brake torque on each wheel through the stick–slip law: a wheel locks, and a
            // brake never spins it backwards.
            let (t_e, t_b) = (p.m * p.r_w * d.drive, p.m * p.r_w * d.brake);
            let wheel = |omega: f64, f_x: f64, drive_share: f64, brake_share: f64| {
                let other = -p.r_w * f_x + drive_share * t_e;
                let cap = brake_share * t_b;
                let applied = (other + p.i_y_w * omega * (1.0 / WHEEL_STICK_TIME)).clamp(-cap, cap);
                (other - applied) / p.i_y_w
            };
            let (front, rear) = (0.5 * p.t_se, 0.5 * (1.0 - p.t_se));
            let (front_b, rear_b) = (0.5 * p.t_sb, 0.5 * (1.0 - p.t_sb));
            f[23] = wheel(x[23], f_x_lf, front, front_b);
            f[24] = wheel(x[24], f_x_rf, front, front_b);
            f[25] = wheel(x[25], f_x_lr, rear, rear_b);
            f[26] = wheel(x[26], f_x_rr, rear, rear_b);
            f[27] = dot_delta_y_f;
            f[28] = dot_delta_y_r;
            if let Some(b) = &band {
                // Body axes to earth, as CommonRoad's cos(β + ψ)·|v| for v_x > 0, at any v_x.
                let (sy, cy) = (s_yaw, c_yaw);
                f[0] = mix(f[0], x[3] * cy - x[10] * sy);
                f[1] = mix(f[1], x[3] * sy + x[10] * cy);
                for (k, rolling) in [
                    (3, b.accel),
                    (5, b.yaw_accel),
                    (10, b.vy_rate),
                    (15, b.vy_front_rate),
                    (20, b.vy_rear_rate),
                ] {
                    f[k] = mix(f[k], rolling);
                }
                for k in 0..4 {
                    f[23 + k] = mix(f[23 + k], b.omega_rates[k]);
                }
            }
            return f;
        }
        let (t_b, t_e) = if u[1] > 0.0 { (0.0, p.m * p.r_w * u[1]) } else { (p.m * p.r_w * u[1], 0.0) };
        f[23] = 1.0 / p.i_y_w * (-p.r_w * f_x_lf + 0.5 * p.t_sb * t_b + 0.5 * p.t_se * t_e);
        f[24] = 1.0 / p.i_y_w * (-p.r_w * f_x_rf + 0.5 * p.t_sb * t_b + 0.5 * p.t_se * t_e);
        f[25] = 1.0 / p.i_y_w * (-p.r_w * f_x_lr + 0.5 * (1.0 - p.t_sb) * t_b + 0.5 * (1.0 - p.t_se) * t_e);
        f[26] = 1.0 / p.i_y_w * (-p.r_w * f_x_rr + 0.5 * (1.0 - p.t_sb) * t_b + 0.5 * (1.0 - p.t_se) * t_e);
        for k in 23..27 {
            if x[k] < 0.0 {
                f[k] = 0.0;
            }
        }
        f[27] = dot_delta_y_f;
        f[28] = dot_delta_y_r;
        f
    }
}

/// The fast right-hand side ([`Arithmetic::Fast`]), compiled for x86-64-v4 (AVX-512; with Ice
/// Lake's extensions, as [`crate::lanes`] asks), x86-64-v3 (AVX2) and the baseline x86-64, the
/// best level the CPU has chosen at each call (a cached feature test): with AVX2 the four
/// wheels' lanes fill one register instead of two, and the eight angles' sines and cosines one
/// AVX-512 register. The lane-wise functions use no fused multiply-adds, so every level gives
/// the same bits (`fast_derivative_bits_are_the_same_at_every_dispatch_level`).
#[multiversion::multiversion(targets(
    "x86_64+avx+avx2+avx512bw+avx512cd+avx512dq+avx512f+avx512vl+bmi1+bmi2+fma+lzcnt+movbe+popcnt",
    "x86_64+avx+avx2+bmi1+bmi2+fma+lzcnt+movbe+popcnt",
))]
fn derivative_fast<T: TireModel>(model: &MultiBody<T>, x: &[f64; 29], u: &[f64; 2]) -> [f64; 29] {
    model.derivative_in::<LaneWise>(x, u)
}

/// [`derivative_fast`] at x86-64-v3 only, for the test that compares the levels.
#[cfg(test)]
#[multiversion::multiversion(targets("x86_64+avx+avx2+bmi1+bmi2+fma+lzcnt+movbe+popcnt"))]
fn derivative_fast_v3<T: TireModel>(model: &MultiBody<T>, x: &[f64; 29], u: &[f64; 2]) -> [f64; 29] {
    model.derivative_in::<LaneWise>(x, u)
}

/// The rolling vehicle of the physical low-speed band (see [`MultiBody::rolling_band`]).
#[derive(Debug, Clone, Copy)]
struct RollingBand {
    /// Tire longitudinal forces in wheel axes [N], CommonRoad's wheel order (LF, RF, LR, RR).
    fx: [f64; 4],
    /// Tire lateral forces in wheel axes [N], the same order.
    fy: [f64; 4],
    /// v̇_x [m/s²].
    accel: f64,
    /// ψ̈ [rad/s²].
    yaw_accel: f64,
    /// v̇_y of the sprung mass [m/s²].
    vy_rate: f64,
    /// v̇_y of the front unsprung mass [m/s²].
    vy_front_rate: f64,
    /// v̇_y of the rear unsprung mass [m/s²].
    vy_rear_rate: f64,
    /// Wheel spin accelerations [rad/s²], the same order.
    omega_rates: [f64; 4],
}

impl<T: TireModel> MultiBody<T> {
    /// The rolling single track of [`crate::models::std_drift::RollingTrack`] on v_x, with the
    /// four wheels' inertia; the yaw rate, the lateral velocities of the sprung and unsprung
    /// masses (b ψ̇, v_y + a ψ̇, v_y − b ψ̇) and the wheel speeds (each wheel's longitudinal speed
    /// over R_w) follow their kinematic values' rates and relax onto them; and the tire forces
    /// that make this motion: the body-axis force m(a_x + g sin θ) and m a_y and the yaw moment
    /// I_z ψ̈ split over the axles by statics (lateral l_f : l_r, longitudinal by the brake or
    /// drive split), then over the wheels equally.
    fn rolling_band(&self, x: &[f64; 29], rate: f64, d: &Demand) -> RollingBand {
        let p = self;
        let lwb = p.a + p.b;
        let track = RollingTrack {
            mass: p.m,
            yaw_inertia: p.i_z,
            lr: p.b,
            lwb,
            wheel_radius: p.r_w,
            front_inertia: 2.0 * p.i_y_w,
            rear_inertia: 2.0 * p.i_y_w,
            brake_split_front: p.t_sb,
            drive_split_front: p.t_se,
            mu: p.brake_friction,
        };
        let vx = x[3];
        let roll = track.accel(x[2], rate, vx, d, &p.grade);
        let (k, k_dot, ax) = (roll.curvature, roll.curvature_rate, roll.accel);
        let relax = 1.0 / RELAX_TIME;
        let (r_k, r_dot_k) = (vx * k, ax * k + vx * k_dot);
        let yaw_accel = r_dot_k + (r_k - x[5]) * relax;
        let vy_rate = p.b * r_dot_k + (p.b * r_k - x[10]) * relax;
        let vy_front_rate = vy_rate + p.a * yaw_accel + (x[10] + p.a * x[5] - x[15]) * relax;
        let vy_rear_rate = vy_rate - p.b * yaw_accel + (x[10] - p.b * x[5] - x[20]) * relax;
        // Wheel speeds: each wheel's longitudinal speed (CommonRoad's u_w, unclipped) over R_w.
        let (sd, cd) = x[2].sin_cos();
        let (r, vy) = (x[5], x[10]);
        let mut omega_rates = [0.0; 4];
        for (i, side) in [0.5, -0.5].into_iter().enumerate() {
            let (u_f, du_f) = (vx + side * p.t_f * r, ax + side * p.t_f * yaw_accel);
            let (l_f, dl_f) = (vy + p.a * r, vy_rate + p.a * yaw_accel);
            let front = u_f * cd + l_f * sd;
            let d_front = du_f * cd - u_f * sd * rate + dl_f * sd + l_f * cd * rate;
            omega_rates[i] = d_front / p.r_w + (front / p.r_w - x[23 + i]) * relax;
            let (u_r, du_r) = (vx + side * p.t_r * r, ax + side * p.t_r * yaw_accel);
            omega_rates[2 + i] = du_r / p.r_w + (u_r / p.r_w - x[25 + i]) * relax;
        }
        // The tire forces of this motion.
        let a_x = ax - r_k * p.b * r_k;
        let a_y = p.b * r_dot_k + r_k * vx;
        let (force_x, force_y, moment) = (p.m * (a_x + p.grade.along), p.m * a_y, p.i_z * r_dot_k);
        let front_y = (moment + p.b * force_y) / lwb;
        let rear_y = (p.a * force_y - moment) / lwb;
        let share = if d.brake > 0.0 { p.t_sb } else { p.t_se };
        let wheel_x = (force_x + front_y * sd / cd) / (1.0 - share + share / cd);
        let (front_x, rear_x) = (share * wheel_x, (1.0 - share) * wheel_x);
        let front_lat = (front_y - front_x * sd) / cd;
        RollingBand {
            fx: [0.5 * front_x, 0.5 * front_x, 0.5 * rear_x, 0.5 * rear_x],
            fy: [0.5 * front_lat, 0.5 * front_lat, 0.5 * rear_y, 0.5 * rear_y],
            accel: ax,
            yaw_accel,
            vy_rate,
            vy_front_rate,
            vy_rear_rate,
            omega_rates,
        }
    }
}

impl<T: TireModel> VehicleModel for MultiBody<T> {
    type State = [f64; 29];
    type Input = [f64; 2];

    fn info(&self) -> &'static ModelInfo {
        &INFO
    }

    #[inline]
    fn derivative(&self, x: &[f64; 29], u: &[f64; 2]) -> [f64; 29] {
        match self.arithmetic {
            Arithmetic::Fast => derivative_fast(self, x, u),
            Arithmetic::Parity => self.derivative_in::<Platform>(x, u),
        }
    }

    /// The steering angle is state 3 (CommonRoad's x₃ = δ).
    fn steer_angle(&self, x: &[f64; 29]) -> f64 {
        x[2]
    }

    fn outputs(&self, x: &[f64; 29], u: &[f64; 2]) -> StandardOutputs {
        let f = self.derivative(x, u);
        let beta = if x[3].abs() < 0.1 { 0.0 } else { (x[10] / x[3]).atan() };
        StandardOutputs {
            cg_x: x[0],
            cg_y: x[1],
            yaw: x[4],
            speed: x[3].signum() * (x[3] * x[3] + x[10] * x[10]).sqrt(),
            yaw_rate: x[5],
            long_accel: f[3] - x[5] * x[10],
            lat_accel: f[10] + x[5] * x[3],
            steer: x[2],
            slip_angle: beta,
            hitch_angle: None,
        }
    }

    /// CommonRoad `init_mb`: planar states from the core state, zero roll and pitch, unsprung
    /// masses at their static deflection F_z0 / (2 K_zt), wheels rolling at v_x / R_w.
    fn init(&self, c: &[f64; 7]) -> Option<[f64; 29]> {
        let p = self;
        let [sx, sy, delta, vel, psi, dpsi, beta] = *c;
        let f0_z_f = p.m_s * G * p.b / (p.a + p.b) + p.m_uf * G;
        let f0_z_r = p.m_s * G * p.a / (p.a + p.b) + p.m_ur * G;
        let vx = beta.cos() * vel;
        let vy = beta.sin() * vel;
        let mut x = [0.0; 29];
        x[0] = sx;
        x[1] = sy;
        x[2] = delta;
        x[3] = vx;
        x[4] = psi;
        x[5] = dpsi;
        x[10] = vy;
        x[15] = vy + p.a * dpsi;
        x[16] = f0_z_f / (2.0 * p.k_zt);
        x[20] = vy - p.b * dpsi;
        x[21] = f0_z_r / (2.0 * p.k_zt);
        x[23..27].fill(vx / p.r_w);
        Some(x)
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
}

#[cfg(test)]
#[allow(clippy::excessive_precision, reason = "reference values keep the digits CommonRoad publishes")]
mod tests {
    use super::*;

    fn bmw() -> MultiBody {
        MultiBody::new(&Vehicle::preset("bmw-320i").unwrap()).unwrap()
    }

    /// CommonRoad 3.0.2 `test_derivatives.py::test_mb` (vehicle 2, u = [0.15, 0.63 g]). CommonRoad
    /// checks these to 7 places; vdyn reproduces them to 1e-12 relative.
    #[test]
    fn commonroad_reference_derivative() {
        let x = [
            10.8808433066274794,
            0.5371850187869442,
            0.0980442671005920,
            18.0711398687457745,
            0.1649995631003776,
            0.6158755000936103,
            -0.1198403612262477,
            -0.2762672756169581,
            0.0131909920269115,
            -0.0718483683742141,
            -0.3428324595054725,
            0.0103233373083297,
            -0.0399590564140291,
            -0.0246468320579360,
            -0.0551575051990853,
            0.5798277643297529,
            0.0172059354801703,
            0.0067890113155477,
            -0.0184269459410162,
            -0.0408207136116175,
            -1.0064484829203018,
            0.0166808347900582,
            -0.0049188492004049,
            53.6551710641082451,
            50.7045242506744316,
            56.7917911784219598,
            200.7079633169796296,
            -0.0939969123691911,
            -0.0881514621614376,
        ];
        let gt = [
            17.8820162482414098,
            2.6300428035858809,
            0.1500000000000000,
            2.7009396644636450,
            0.6158755000936103,
            1.3132879472301846,
            -0.2762672756169581,
            -0.1360581472638375,
            -0.0718483683742141,
            0.4909514227532223,
            -2.6454134031927374,
            -0.0399590564140291,
            0.0486778649724968,
            -0.0551575051990853,
            0.0354501802049087,
            -1.1130397141873534,
            0.0067890113155477,
            -0.0886810139593130,
            -0.0408207136116175,
            0.0427680029698811,
            -4.3436374104751501,
            -0.0049188492004049,
            0.1142109377736169,
            10.0527321757776047,
            0.0436512393438736,
            -154.12795711273924,
            422.12780928288305,
            -0.2105876149500405,
            -0.2126005780977984,
        ];
        super::super::tests_support::assert_rel(&bmw().derivative(&x, &[0.15, 0.63 * 9.81]), &gt, 1e-12);
    }

    #[test]
    fn standstill_from_init_mb_matches_commonroad() {
        // init_mb at rest is not an exact equilibrium (the suspension starts deflected); the
        // derivative there, computed with the 3.0.2 package, exercises the low-speed branch.
        let mut m = bmw();
        m.configure(&ModelOptions::default().with_low_speed(LowSpeed::CommonRoad));
        let x = m.init(&[0.0; 7]).unwrap();
        let f = m.derivative(&x, &[0.0, 0.0]);
        let mut want = [0.0; 29];
        want[7] = 1.0970178565521361e-15;
        want[9] = -0.12056061503218124;
        want[12] = 1.562074910425567;
        want[17] = -14.171551502066992;
        want[22] = -9.475744533649879;
        want[23] = 1.680164545074033;
        want[24] = 1.680164545074033;
        want[25] = -1.0970240094913604;
        want[26] = -1.0970240094913604;
        super::super::tests_support::assert_rel(&f, &want, 1e-12);
    }

    #[test]
    fn static_normal_loads_carry_the_weight() {
        // init_mb's static tire deflection F0_z/(2 K_zt) per wheel: the four loads add up to the
        // total weight (m_s + m_uf + m_ur) g, split b : a between the axles for the sprung mass.
        let m = bmw();
        let loads = m.normal_loads(&m.init(&[0.0; 7]).unwrap());
        let total = (m.m_s + m.m_uf + m.m_ur) * 9.81;
        assert!((loads.iter().sum::<f64>() - total).abs() < 1e-9 * total);
        let front = m.m_s * 9.81 * m.b / (m.a + m.b) + m.m_uf * 9.81;
        assert!((loads[0] + loads[1] - front).abs() < 1e-9 * front && (loads[0] - loads[1]).abs() < 1e-9);
    }

    /// CommonRoad's tire through the trait's default lane method: each wheel on its own, with
    /// the scalar fast tire.
    #[derive(Debug, Clone, PartialEq)]
    struct OneByOne(CommonRoadPac2002);

    impl TireModel for OneByOne {
        fn name(&self) -> &'static str {
            "one-by-one"
        }
        fn evaluate(&self, input: &crate::tire::TireInput) -> crate::tire::TireForces {
            self.0.evaluate(input)
        }
        fn forces_xy(
            &self,
            fz: f64,
            kappa: f64,
            alpha: f64,
            gamma: f64,
            arithmetic: Arithmetic,
        ) -> (f64, f64) {
            self.0.forces_xy(fz, kappa, alpha, gamma, arithmetic)
        }
        fn mirrored(&self) -> Self {
            self.clone()
        }
        fn friction(&self, fz: f64) -> Option<(f64, f64)> {
            self.0.friction(fz)
        }
    }

    /// The four tires lane by lane against the same tires one by one, in the fast arithmetic on
    /// the states of a 5 s run into a turn under drive, every 0.5 s, to large slips:
    /// the derivatives agree to 10⁻¹³ relative (on the scale of the largest component), and in
    /// the parity arithmetic bit for bit.
    #[test]
    fn lane_tires_agree_with_the_tires_one_by_one() {
        let v = Vehicle::preset("bmw-320i").unwrap();
        let lanes = bmw();
        let tire = CommonRoadPac2002::new(v.tire.unwrap());
        let one = MultiBody::with_tires(&v, OneByOne(tire), OneByOne(tire)).unwrap();
        let u = [0.3, 2.0];
        let mut x = lanes.init(&[0.0, 0.0, 0.0, 20.0, 0.0, 0.0, 0.0]).unwrap();
        let h = 1e-3;
        for step in 0..5_000 {
            if step % 500 == 0 {
                let (a, b) = (lanes.derivative(&x, &u), one.derivative(&x, &u));
                let scale = b.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
                for (i, (a, b)) in a.iter().zip(&b).enumerate() {
                    assert!(
                        (a - b).abs() <= 1e-13 * scale,
                        "t = {} s, component {i}: {a} vs {b}",
                        step as f64 * h
                    );
                }
                let pa = lanes.with_arithmetic(Arithmetic::Parity).derivative(&x, &u);
                let pb = one.clone().with_arithmetic(Arithmetic::Parity).derivative(&x, &u);
                assert!(
                    pa.iter().zip(&pb).all(|(a, b)| a.to_bits() == b.to_bits()),
                    "t = {}",
                    step as f64 * h
                );
            }
            // Euler steps along the run are enough to reach turning, slipping states.
            let f = lanes.derivative(&x, &u);
            for (x, f) in x.iter_mut().zip(f) {
                *x += h * f;
            }
        }
        // Turning, and a driven wheel spinning far above rolling: large slips by the end.
        assert!(x[5].abs() > 0.2 && x[23..27].iter().any(|w| w * lanes.r_w > 2.0 * x[3]), "{x:?}");
    }

    /// The dispatched fast derivative (AVX-512 or AVX2 where the CPU has them), the AVX2 clone
    /// and the baseline x86-64 code give the same bits, along a slipping run.
    #[test]
    fn fast_derivative_bits_are_the_same_at_every_dispatch_level() {
        let m = bmw();
        let u = [0.3, 2.0];
        let mut x = m.init(&[0.0, 0.0, 0.0, 20.0, 0.0, 0.0, 0.0]).unwrap();
        for step in 0..3_000 {
            let best = m.derivative(&x, &u);
            if step % 100 == 0 {
                let baseline = m.derivative_in::<LaneWise>(&x, &u);
                let v3 = derivative_fast_v3(&m, &x, &u);
                for (level, f) in [("baseline", baseline), ("v3", v3)] {
                    assert!(
                        best.iter().zip(&f).all(|(a, b)| a.to_bits() == b.to_bits()),
                        "{level}, step {step}"
                    );
                }
            }
            for (x, f) in x.iter_mut().zip(best) {
                *x += 1e-3 * f;
            }
        }
    }

    #[test]
    fn reversing_is_finite() {
        let m = bmw();
        let x = m.init(&[0.0, 0.0, 0.1, -3.0, 0.0, 0.2, 0.0]).unwrap();
        assert!(m.derivative(&x, &[0.1, -2.0]).iter().all(|c| c.is_finite()));
    }
}
