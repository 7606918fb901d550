//! `stn`: the single-track model with nonlinear tires from any tire model, longitudinal load
//! transfer and the tire's own combined-slip law; the same 7 states and 2 inputs as `st`.
//!
//! vdyn's own model (not CommonRoad's): `st`'s states [x, y, δ, v, ψ, ψ̇, β] and inputs
//! [steering rate, longitudinal acceleration], CommonRoad's axes ([`super::ks`]: x east, y north,
//! yaw and β positive counter-clockwise, δ positive left), reference point the CG; tire forces
//! in ISO-W wheel axes ([`crate::tire`]: x forward along the wheel, y left; α > 0 gives F_y < 0).
//!
//! # Equations
//!
//! With a the tires' longitudinal force per unit mass (the demand's drive less the brake force
//! actually supplied, see below), g_n = g cos θ the gravity normal to the road, L = l_f + l_r,
//! h = `cg_height`:
//!
//! - axle loads with longitudinal load transfer (Gillespie, *Fundamentals of Vehicle Dynamics*,
//!   eq. 2-3 and 2-4 with the grade): F_zf = m (g_n l_r − a h)/L, F_zr = m (g_n l_f + a h)/L
//!   (an axle load ≤ 0 gives no tire force);
//! - slip angles (those of CommonRoad's `std`, Althoff & Würsching 2020, Sec. 6):
//!   α_f = atan((v sin β + ψ̇ l_f)/(v cos β)) − δ, α_r = atan((v sin β − ψ̇ l_r)/(v cos β));
//! - longitudinal forces: the tires supply F_x = m a, shared in proportion to the axle loads
//!   (the same friction use on both axles); each axle's slip ratio κ solves
//!   F_x(κ, α, F_z) = its share (bracketing, then regula falsi with the Illinois modification),
//!   so that the lateral force F_y(κ, α, F_z) follows from the tire's own combined-slip law. A
//!   share beyond the tire's grip takes the κ of the peak of F_x (golden-section search), where
//!   the lateral force is that of a saturated tire;
//! - each axle's tire stands for [`crate::tire::spec::AxleTires::tires_per_axle`] tires: two for
//!   a tire of one wheel (F_axle = 2 F(F_z/2)), one for CommonRoad's PAC2002 (the presets);
//! - the body (the planar equations of CommonRoad's `std`, Althoff & Würsching 2020, Sec. 6):
//!   ψ̈ = (F_yf cos δ l_f − F_yr l_r + F_xf sin δ l_f)/I_z,
//!   β̇ = −ψ̇ + (F_yf cos(δ − β) + F_yr cos β − F_xr sin β + F_xf sin(δ − β))/(m v),
//!   v̇ = the demand's acceleration, as in `st` (the speed along the path follows the input; the
//!   tires' longitudinal forces act on yaw and side slip).
//!
//! With a linear tire F_y = −C α whose C is proportional to the axle load (C = μ C_S F_z, `st`'s
//! tire) and a = 0 these are `st`'s equations to first order in the angles: α_f ≈ β + l_f ψ̇/v
//! − δ, cos δ ≈ 1 (`tests` check the derivatives against `st`'s closed form).
//!
//! # Standstill and low speed
//!
//! [`LowSpeed::Physical`] (the default), as `st`'s: u₂ is a drive/brake demand
//! ([`super::longitudinal`]), v̇ the drive in the selected gear, the stick–slip brake and
//! −g sin θ on a grade θ; a brake stops the car and holds it. Below 0.5 m/s, and in reverse at
//! every speed, β and ψ̇ follow the kinematic single track about the CG and relax onto it
//! ([`super::ks`]); from 0.5 to 1 m/s ψ̈ and β̇ blend (smoothstep) into the dynamic ones above.
//! No equation divides by a speed below 0.5 m/s.
//!
//! [`LowSpeed::CommonRoad`]: as `st`'s CommonRoad switch: the kinematic model about the CG for
//! |v| < 0.1 m/s, the dynamic equations with u₂ = v̇ = a otherwise; reversing (v ≤ −0.1 m/s) is
//! evaluated with the kinematic model too, since the slip angles above assume forward rolling.

use super::constraints::InputLimits;
use super::ks::{
    INPUT_ROLES, INPUTS, KinematicCg, SLIP, STEER, X, Y, YAW, YAW_RATE, ks_cog, ks_cog_beta_yaw,
};
use super::longitudinal::{Demand, Grade, handover_weight, stick_slip};
use super::st::{G, LOW_SPEED_BAND, cg_outputs};
use super::{
    Arithmetic, Channel, Gear, LowSpeed, ModelError, ModelInfo, ModelOptions, StandardOutputs, VehicleModel,
    WithTires, need, need_group,
};
use crate::Vehicle;
use crate::tire::{AnyTire, CommonRoadPac2002, TireModel};

/// The description of `stn`.
pub static INFO: ModelInfo = ModelInfo {
    name: "stn",
    title: "single-track with nonlinear tires from any tire model, load transfer and combined slip (vdyn)",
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
    source: "vdyn: CommonRoad's st states and inputs with std's planar equations (Althoff & Würsching, CommonRoad: Vehicle Models, 2020, Sec. 5-6), axle-load transfer (Gillespie eq. 2-3) and the tire model's combined-slip law; tires from the vehicle's [tires] (ISO-W axes) or CommonRoad's PAC2002",
    standstill: "accel is a drive/brake demand (positive drives in the gear, negative brakes to rest and holds, v' = demand); kinematic single track below 0.5 m/s and in reverse, smooth hand-over to the tire equations by 1 m/s; low_speed = commonroad: the kinematic model below 0.1 m/s",
};

/// The nonlinear single-track model, generic over its tire model `T` (CommonRoad's PAC2002 by
/// default, as the presets have it; any [`TireModel`] for a vehicle with `[tires]`).
#[derive(Debug, Clone, PartialEq)]
pub struct SingleTrackNonlinear<T: TireModel = CommonRoadPac2002> {
    /// CG to front axle l_f [m].
    pub lf: f64,
    /// CG to rear axle l_r [m].
    pub lr: f64,
    /// Mass m [kg].
    pub mass: f64,
    /// Yaw moment of inertia I_z [kg·m²].
    pub yaw_inertia: f64,
    /// CG height h for the load transfer [m] (`cg_height`).
    pub cg_height: f64,
    /// The front axle's tire (as mounted on the left).
    pub tire_front: T,
    /// The rear axle's tire (as mounted on the left).
    pub tire_rear: T,
    /// How many tires each axle's tire stands for, [front, rear] (module docs).
    pub tires_per_axle: [f64; 2],
    /// Input limits.
    pub limits: InputLimits,
    /// Standstill and low speed (see the module docs).
    pub low_speed: LowSpeed,
    /// The direction a positive demand drives in ([`LowSpeed::Physical`]).
    pub gear: Gear,
    /// The road grade's gravity components ([`LowSpeed::Physical`]).
    pub grade: Grade,
}

/// The forces on one axle, wheel axes (ISO-W: x forward along the wheel, y left), as the model
/// found them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxleForces {
    /// Normal load F_z [N] of the axle.
    pub fz: f64,
    /// Slip angle α [rad], positive with the contact point moving to the left.
    pub slip_angle: f64,
    /// Slip ratio κ [-] that gives the longitudinal force, positive driving.
    pub slip_ratio: f64,
    /// Longitudinal force F_x [N], positive forward.
    pub fx: f64,
    /// Lateral force F_y [N], positive to the left.
    pub fy: f64,
    /// The longitudinal force asked of the axle [N].
    pub fx_demand: f64,
}

impl SingleTrackNonlinear {
    /// The model with CommonRoad's PAC2002 `[tire]` on both axles (one tire standing for the
    /// axle, as in CommonRoad's `std`); needs mass, yaw inertia, `cg_height` and `[tire]`.
    ///
    /// # Errors
    ///
    /// [`ModelError::Vehicle`] naming a missing parameter.
    pub fn new(v: &Vehicle) -> Result<Self, ModelError> {
        let tire = CommonRoadPac2002::new(*need_group(v, &v.tire, "tire", "the stn model")?);
        SingleTrackNonlinear::with_tires(v, tire, tire)
    }

    /// The model with the vehicle's `[tires]` if it has them (any tire model, through
    /// [`AnyTire`]), else CommonRoad's `[tire]` ([`SingleTrackNonlinear::new`]).
    ///
    /// # Errors
    ///
    /// As [`SingleTrackNonlinear::new`], and [`crate::Vehicle::axle_tires`]'s.
    pub fn build(
        v: &Vehicle,
    ) -> Result<WithTires<SingleTrackNonlinear, SingleTrackNonlinear<AnyTire>>, ModelError> {
        match v.axle_tires()? {
            Some(t) => {
                let mut m = SingleTrackNonlinear::with_tires(v, t.front.clone(), t.rear.clone())?;
                m.tires_per_axle = t.tires_per_axle();
                Ok(WithTires::Custom(m))
            }
            None => Ok(WithTires::CommonRoad(SingleTrackNonlinear::new(v)?)),
        }
    }
}

impl<T: TireModel> SingleTrackNonlinear<T> {
    /// The model with tires `front` and `rear` (each standing for its whole axle; set
    /// [`SingleTrackNonlinear::tires_per_axle`] for a tire of one wheel); mass, yaw inertia and
    /// CG height from the vehicle.
    ///
    /// # Errors
    ///
    /// [`ModelError::Vehicle`] naming a missing parameter.
    pub fn with_tires(v: &Vehicle, front: T, rear: T) -> Result<Self, ModelError> {
        let what = "the stn model";
        Ok(SingleTrackNonlinear {
            lf: v.cg_to_front_axle,
            lr: v.cg_to_rear_axle,
            mass: need(v, v.mass, "mass", what)?,
            yaw_inertia: need(v, v.yaw_inertia, "yaw_inertia", what)?,
            cg_height: need(v, v.cg_height, "cg_height", what)?,
            tire_front: front,
            tire_rear: rear,
            tires_per_axle: [1.0, 1.0],
            limits: InputLimits::of(v),
            low_speed: LowSpeed::default(),
            gear: Gear::default(),
            grade: Grade::LEVEL,
        })
    }

    /// The axle forces [front, rear] at state `x` (speed v > 0) with the tires' longitudinal
    /// force per unit mass `a` [m/s²] and the gravity normal to the road `g_n` [m/s²].
    pub fn axle_forces(&self, x: &[f64; 7], a: f64, g_n: f64) -> [AxleForces; 2] {
        let (lf, lr, m, h) = (self.lf, self.lr, self.mass, self.cg_height);
        let l = lf + lr;
        let (v, yaw_rate) = (x[3], x[5]);
        let (sin_b, cos_b) = x[6].sin_cos();
        let alpha_f = ((v * sin_b + yaw_rate * lf) / (v * cos_b)).atan() - x[2];
        let alpha_r = ((v * sin_b - yaw_rate * lr) / (v * cos_b)).atan();
        let fz_f = m * (g_n * lr - a * h) / l;
        let fz_r = m * (g_n * lf + a * h) / l;
        // The force m a shared in proportion to the (positive) axle loads.
        let carried = fz_f.max(0.0) + fz_r.max(0.0);
        let share = |fz: f64| if fz > 0.0 && carried > 0.0 { m * a * fz / carried } else { 0.0 };
        let [nf, nr] = self.tires_per_axle;
        [
            solve_axle(&self.tire_front, nf, fz_f, alpha_f, share(fz_f)),
            solve_axle(&self.tire_rear, nr, fz_r, alpha_r, share(fz_r)),
        ]
    }

    /// ψ̈ and β̇ of the tire equations (module docs) at speed v > 0.
    fn dynamic(&self, x: &[f64; 7], a: f64, g_n: f64) -> (f64, f64) {
        let [f, r] = self.axle_forces(x, a, g_n);
        let (delta, v, beta) = (x[2], x[3], x[6]);
        let dd_psi =
            (f.fy * delta.cos() * self.lf - r.fy * self.lr + f.fx * delta.sin() * self.lf) / self.yaw_inertia;
        let d_beta = -x[5]
            + (f.fy * (delta - beta).cos() + r.fy * beta.cos() - r.fx * beta.sin()
                + f.fx * (delta - beta).sin())
                / (self.mass * v);
        (dd_psi, d_beta)
    }

    /// [`LowSpeed::Physical`] (module docs).
    fn physical(&self, x: &[f64; 7], u: &[f64; 2]) -> [f64; 7] {
        let (steer, v, yaw_rate, slip) = (x[2], x[3], x[5], x[6]);
        let rate = self.limits.steering_rate(steer, u[0]);
        let d = Demand::resolve(&self.limits, self.gear, v, u[1]);
        let (accel, applied) = stick_slip(v, d.drive - self.grade.along, d.brake, 1.0);
        let w = if v > 0.0 { handover_weight(v, LOW_SPEED_BAND.0, LOW_SPEED_BAND.1) } else { 0.0 };
        let kin = KinematicCg::new(self.lr, self.lf + self.lr, steer, rate, v, accel);
        let (d_beta_k, dd_psi_k) = kin.relaxed(slip, yaw_rate);
        let mut f =
            [v * (slip + x[4]).cos(), v * (slip + x[4]).sin(), rate, accel, yaw_rate, dd_psi_k, d_beta_k];
        if w > 0.0 {
            let (dd_psi, d_beta) = self.dynamic(x, d.drive - applied, self.grade.normal);
            f[5] = w * dd_psi + (1.0 - w) * dd_psi_k;
            f[6] = w * d_beta + (1.0 - w) * d_beta_k;
        }
        f
    }

    /// [`LowSpeed::CommonRoad`] (module docs).
    fn commonroad(&self, x: &[f64; 7], u: &[f64; 2]) -> [f64; 7] {
        let u = self.limits.apply(x[2], x[3], u);
        if x[3] < 0.1 {
            let lwb = self.lf + self.lr;
            let f = ks_cog(&self.limits, self.lr, lwb, x, &u);
            let (d_beta, dd_psi) = ks_cog_beta_yaw(self.lr, lwb, x[2], x[3], x[6], &u);
            return [f[0], f[1], f[2], f[3], f[4], dd_psi, d_beta];
        }
        let (dd_psi, d_beta) = self.dynamic(x, u[1], G);
        [x[3] * (x[6] + x[4]).cos(), x[3] * (x[6] + x[4]).sin(), u[0], u[1], x[5], dd_psi, d_beta]
    }
}

/// The forces of one axle whose tire stands for `n` tires, at load `fz` [N] and slip angle
/// `alpha` [rad], when it must give the longitudinal force `demand` [N]: F = n·F_tire(F_z/n),
/// with κ by bracketing outward from 0 (steps doubling from 0.01, κ within [−1, 1]: a locked
/// wheel, or one spinning at twice the rolling speed), then regula falsi (Illinois) to
/// |F_x − demand| ≤ 10⁻⁹ F_z. Past the peak of F_x the peak itself, by golden-section search.
/// No allocation; at most about 100 evaluations of the tire.
fn solve_axle<T: TireModel>(tire: &T, n: f64, fz: f64, alpha: f64, demand: f64) -> AxleForces {
    let out = |kappa: f64, (fx, fy): (f64, f64)| AxleForces {
        fz,
        slip_angle: alpha,
        slip_ratio: kappa,
        fx,
        fy,
        fx_demand: demand,
    };
    if fz.is_nan() || fz <= 0.0 {
        return out(0.0, (0.0, 0.0));
    }
    let f = |k: f64| {
        let (fx, fy) = tire.forces_xy(fz / n, k, alpha, 0.0, Arithmetic::Parity);
        (n * fx, n * fy)
    };
    let tol = 1e-9 * fz;
    let (mut k0, mut f0) = (0.0, f(0.0));
    if (f0.0 - demand).abs() <= tol {
        return out(k0, f0);
    }
    let dir = if demand > f0.0 { 1.0 } else { -1.0 };
    let mut step = 0.01;
    let mut k_before = k0;
    let (k1, f1) = loop {
        let k1 = (k0 + dir * step).clamp(-1.0, 1.0);
        let f1 = f(k1);
        if (f1.0 - demand) * dir >= 0.0 {
            break (k1, f1);
        }
        if (f1.0 - f0.0) * dir <= 0.0 || !f1.0.is_finite() {
            // Past the peak of F_x (the force no longer grows): the peak lies in [k_before, k1].
            return peak(&f, dir, k_before, k1, out);
        }
        if k1 == dir {
            // The end of the range, still short of the demand: as far as the tire goes.
            return out(k1, f1);
        }
        k_before = k0;
        (k0, f0) = (k1, f1);
        step *= 2.0;
    };
    // Regula falsi on [k0, k1], where g(k) = F_x(k) − demand changes sign.
    let (mut a, mut ga, mut fa) = (k0, f0.0 - demand, f0);
    let (mut b, mut gb, mut fb) = (k1, f1.0 - demand, f1);
    let mut side = 0i8;
    for _ in 0..60 {
        let k = (a * gb - b * ga) / (gb - ga);
        let fk = f(k);
        let gk = fk.0 - demand;
        if gk.abs() <= tol || (b - a).abs() <= 1e-13 {
            return out(k, fk);
        }
        if gk * gb > 0.0 {
            (b, gb, fb) = (k, gk, fk);
            if side == -1 {
                ga *= 0.5;
            }
            side = -1;
        } else {
            (a, ga, fa) = (k, gk, fk);
            if side == 1 {
                gb *= 0.5;
            }
            side = 1;
        }
    }
    if ga.abs() < gb.abs() { out(a, fa) } else { out(b, fb) }
}

/// The κ in [`lo`, `hi`] (either order) where dir·F_x is largest, by golden-section search
/// (F_x is unimodal about its peak for every model here), to 10⁻⁶ in κ.
fn peak(
    f: &impl Fn(f64) -> (f64, f64),
    dir: f64,
    lo: f64,
    hi: f64,
    out: impl Fn(f64, (f64, f64)) -> AxleForces,
) -> AxleForces {
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (lo.min(hi), lo.max(hi));
    let mut c = b - r * (b - a);
    let mut d = a + r * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..40 {
        if b - a <= 1e-6 {
            break;
        }
        if dir * fc.0 >= dir * fd.0 {
            (b, d, fd) = (d, c, fc);
            c = b - r * (b - a);
            fc = f(c);
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + r * (b - a);
            fd = f(d);
        }
    }
    if dir * fc.0 >= dir * fd.0 { out(c, fc) } else { out(d, fd) }
}

impl<T: TireModel> VehicleModel for SingleTrackNonlinear<T> {
    type State = [f64; 7];
    type Input = [f64; 2];

    fn info(&self) -> &'static ModelInfo {
        &INFO
    }

    #[inline]
    fn derivative(&self, x: &[f64; 7], u: &[f64; 2]) -> [f64; 7] {
        match self.low_speed {
            LowSpeed::Physical => self.physical(x, u),
            LowSpeed::CommonRoad => self.commonroad(x, u),
        }
    }

    fn configure(&mut self, options: &ModelOptions) {
        self.low_speed = options.low_speed;
        self.gear = options.gear;
        self.grade = Grade::new(options.grade);
    }

    /// The steering angle is state 3, as in `st`.
    fn steer_angle(&self, x: &[f64; 7]) -> f64 {
        x[2]
    }

    fn outputs(&self, x: &[f64; 7], u: &[f64; 2]) -> StandardOutputs {
        let f = self.derivative(x, u);
        cg_outputs(x, &f)
    }

    /// The 7-value core state is the state (as CommonRoad's `init_st`).
    fn init(&self, core: &[f64; 7]) -> Option<[f64; 7]> {
        Some(*core)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::st::SingleTrack;
    use crate::tire::LinearTire;

    fn bmw() -> Vehicle {
        Vehicle::preset("bmw-320i").unwrap()
    }

    /// A small pseudo-random sequence in [−1, 1) (a linear congruential generator: the test's
    /// states need no statistical quality, only spread).
    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (*seed >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    /// With linear tires whose stiffness is `st`'s μ C_S F_z at the static axle loads and no
    /// longitudinal demand, stn's ψ̈ and β̇ are `st`'s closed-form ones to first order in the
    /// angles: over random states with angles ≤ 10⁻⁴ rad the difference is below 10⁻⁶ of the
    /// size of `st`'s terms (the neglected terms are of relative order angle²).
    #[test]
    fn reduces_to_st_for_linear_tires_at_small_angles() {
        let v = bmw();
        let st = SingleTrack::new(&v).unwrap().with_arithmetic(Arithmetic::Parity);
        let (m, l) = (st.mass, st.lf + st.lr);
        let cf = st.mu * st.c_sf * m * G * st.lr / l;
        let cr = st.mu * st.c_sr * m * G * st.lf / l;
        let front = LinearTire::new(cf, 1e5).unwrap();
        let rear = LinearTire::new(cr, 1e5).unwrap();
        let stn = SingleTrackNonlinear::with_tires(&v, front, rear).unwrap();
        let mut seed = 17;
        for _ in 0..200 {
            let speed = 3.0 + 30.0 * (lcg(&mut seed) + 1.0);
            let (delta, r, beta) = (1e-4 * lcg(&mut seed), 1e-4 * lcg(&mut seed), 1e-4 * lcg(&mut seed));
            let x = [0.0, 0.0, delta, speed, 0.3 * lcg(&mut seed), r, beta];
            let (a, b) = (st.derivative(&x, &[0.0, 0.0]), stn.derivative(&x, &[0.0, 0.0]));
            // The size of st's terms: its ψ̈ and β̇ with each angle alone, in absolute value.
            let part = |d: f64, r: f64, b: f64| st.derivative(&[0.0, 0.0, d, speed, x[4], r, b], &[0.0, 0.0]);
            let parts = [part(delta, 0.0, 0.0), part(0.0, r, 0.0), part(0.0, 0.0, beta)];
            for k in [5, 6] {
                let scale: f64 = parts.iter().map(|p| p[k].abs()).sum();
                assert!(
                    (a[k] - b[k]).abs() <= 1e-6 * scale,
                    "state {k} at {x:?}: st {} vs stn {}",
                    a[k],
                    b[k]
                );
            }
            for k in 0..5 {
                assert!(
                    (a[k] - b[k]).abs() <= 1e-15 * a[k].abs().max(1.0),
                    "state {k}: {} vs {}",
                    a[k],
                    b[k]
                );
            }
        }
    }

    /// Steady cornering with linear tires of unequal stiffness against the closed form of the
    /// linear single track (Gillespie, *Fundamentals of Vehicle Dynamics*, eq. 6-15 and 6-16):
    /// δ = L/R + K a_y/g with K = W_f/C_f − W_r/C_r, so the yaw rate r = v/R is
    /// v δ/(L + K v²/g) (the yaw-rate gain of eq. 6-19), W the static axle loads [N] and C the
    /// axle cornering stiffnesses [N/rad].
    #[test]
    fn steady_yaw_rate_follows_the_understeer_gradient() {
        let v = bmw();
        let (cf, cr) = (80_000.0, 120_000.0);
        // Each tire stands for its whole axle (the default of with_tires).
        let stn = SingleTrackNonlinear::with_tires(
            &v,
            LinearTire::new(cf, 1e5).unwrap(),
            LinearTire::new(cr, 1e5).unwrap(),
        )
        .unwrap();
        let (m, l) = (stn.mass, stn.lf + stn.lr);
        let (wf, wr) = (m * G * stn.lr / l, m * G * stn.lf / l);
        let k = wf / cf - wr / cr;
        assert!(k > 0.0, "an understeering setup: {k}");
        let delta = 0.2f64.to_radians();
        for speed in [10.0, 20.0, 30.0] {
            let (h, mut x) = (0.001, [0.0, 0.0, delta, speed, 0.0, 0.0, 0.0]);
            let u = [0.0, 0.0];
            let add =
                |x: &[f64; 7], d: &[f64; 7], s: f64| -> [f64; 7] { std::array::from_fn(|i| x[i] + s * d[i]) };
            for _ in 0..6000 {
                let k1 = stn.derivative(&x, &u);
                let k2 = stn.derivative(&add(&x, &k1, h / 2.0), &u);
                let k3 = stn.derivative(&add(&x, &k2, h / 2.0), &u);
                let k4 = stn.derivative(&add(&x, &k3, h), &u);
                x = std::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
            }
            let want = speed * delta / (l + k * speed * speed / G);
            // The closed form is linear in the angles (δ = 3.5 mrad): agreement to 10⁻⁴.
            assert!((x[5] - want).abs() < 1e-4 * want, "v = {speed}: r = {} vs {want}", x[5]);
        }
    }

    #[test]
    fn the_longitudinal_demand_is_met_and_weakens_the_lateral_force() {
        let stn = SingleTrackNonlinear::new(&bmw()).unwrap();
        let x = [0.0, 0.0, 0.03, 20.0, 0.0, 0.1, 0.01];
        let [f0, r0] = stn.axle_forces(&x, 0.0, G);
        let [f, r] = stn.axle_forces(&x, -5.0, G);
        // F_x = m a shared by load, met to the solver's tolerance.
        let total = f.fx + r.fx;
        assert!((total - stn.mass * -5.0).abs() < 1e-6 * stn.mass * G, "{total}");
        assert!((f.fx / r.fx - f.fz / r.fz).abs() < 1e-6);
        // Longitudinal load transfer loads the front when braking: F_zf = m (g l_r + 5 h)/L.
        let l = stn.lf + stn.lr;
        assert!((f.fz - stn.mass * (G * stn.lr + 5.0 * stn.cg_height) / l).abs() < 1e-9 * f.fz);
        assert!(f.fz > f0.fz && r.fz < r0.fz);
        // Braking slip is negative κ (ISO-W).
        assert!(f.slip_ratio < 0.0 && r.slip_ratio < 0.0);
        // Combined slip: the rear's lateral force falls with its braking slip (its load falls too).
        assert!(r.fy.abs() < r0.fy.abs(), "{} vs {}", r.fy, r0.fy);
        // A demand beyond the grip saturates at the peak instead of failing.
        let [fs, rs] = stn.axle_forces(&x, -12.0, G);
        assert!(fs.fx.abs() < fs.fx_demand.abs() && rs.fx.abs() < rs.fx_demand.abs());
        // At these small slip angles the saturated force is close to the peak μ_x F_z (p_dx1 = 1.1739).
        assert!(fs.fx.abs() > 0.9 * 1.1739 * fs.fz && fs.fx.abs() <= 1.1739 * fs.fz * 1.0001, "{fs:?}");
        assert!(fs.fx.is_finite() && rs.fy.is_finite());
    }

    #[test]
    fn lateral_force_saturates_where_st_keeps_growing() {
        let v = bmw();
        let stn = SingleTrackNonlinear::new(&v).unwrap();
        let m = v.mass.unwrap();
        // A large steer at speed: stn's total lateral force is bounded by μ m g (p_dy1 = 1.0489).
        let x = [0.0, 0.0, 0.3, 25.0, 0.0, 0.0, 0.0];
        let [f, r] = stn.axle_forces(&x, 0.0, G);
        assert!(f.fy.abs() + r.fy.abs() <= 1.0489 * m * G * 1.001);
        assert!(f.fy.abs() > 0.9 * 1.0489 * f.fz, "front at its peak: {}", f.fy / f.fz);
        // Steering left (α_f < 0) pushes the front to the left.
        assert!(f.slip_angle < 0.0 && f.fy > 0.0);
    }

    #[test]
    fn finite_at_rest_low_speed_and_reversing() {
        let mut stn = SingleTrackNonlinear::new(&bmw()).unwrap();
        for low in [LowSpeed::Physical, LowSpeed::CommonRoad] {
            stn.low_speed = low;
            for v in [0.0, 0.05, 0.1, 0.2, 0.5, 0.7, 1.0, 5.0, -0.5, -5.0] {
                let x = [0.0, 0.0, 0.1, v, 0.0, 0.0, 0.0];
                for u in [[0.1, -3.0], [0.0, 3.0], [-0.4, -20.0]] {
                    let f = stn.derivative(&x, &u);
                    assert!(f.iter().all(|c| c.is_finite()), "{low:?} v = {v}: {f:?}");
                }
            }
        }
    }
}
