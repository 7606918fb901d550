//! `st` in lane form: [`crate::models::st`]'s equations over groups of vehicles.
//!
//! The same cases as [`SingleTrack`]'s derivative in [`Arithmetic::Fast`], each a mask:
//!
//! - [`LowSpeed::Physical`], v ≥ 1 m/s: the dynamic equations regrouped around 1/v
//!   (`SingleTrack::dynamic_fast_core`), ψ̈ = μm/(I_z L)·((l_r R − l_f F) β + l_f F δ −
//!   (l_f² F + l_r² R) ψ̇/v), β̇ = (μ/L·(l_r R − l_f F)/v² − 1) ψ̇ − μ/L·((R + F) β − F δ)/v with
//!   F = C_Sf (g l_r − a h), R = C_Sr (g l_f + a h), the demand resolved with the same reciprocal
//!   and Karnopp's stick–slip brake; bit for bit the scalar model's numbers.
//! - Physical, v < 1 m/s (evaluated only when a lane of the group is there): the relaxed
//!   kinematic single track, blended with CommonRoad's published dynamic equations (sign-corrected
//!   in reverse) by the smoothstep weight of the band 0.5–1 m/s.
//! - [`LowSpeed::CommonRoad`]: |v| ≥ 0.1 m/s the regrouped dynamic equations with CommonRoad's
//!   clipped acceleration; below, CommonRoad's kinematic model about the CG (`ks_cog`,
//!   `ks_cog_beta_yaw`), as published (with x² for Python's `x ** 2`).
//!
//! Sources: Althoff & Würsching, "CommonRoad: Vehicle Models", 2020, Sec. 5, and the module docs
//! of [`crate::models::st`] for vdyn's low-speed band.

use super::{LaneModel, Mask, V, W, finite, select};
use crate::models::longitudinal::STICK_TIME;
use crate::models::st::{LOW_SPEED_BAND, SingleTrack};
use crate::models::{Arithmetic, LowSpeed};

/// The relaxation time of the physical low-speed band [s] (as `models::ks::RELAX_TIME`).
const RELAX_TIME: f64 = 0.02;

/// CommonRoad's switching speed of `st` [m/s].
const COMMONROAD_SWITCH: f64 = 0.1;

/// The lane form of [`SingleTrack`].
#[derive(Debug, Clone, Copy)]
pub struct StLanes;

/// The input limits of a group (see [`crate::models::constraints::InputLimits`]).
#[derive(Debug, Clone, Copy)]
pub(super) struct Limits {
    pub steer_min: V,
    pub steer_max: V,
    pub rate_min: V,
    pub rate_max: V,
    pub accel_max: V,
    /// −a_max.
    pub neg_accel_max: V,
    /// a_max · v_S.
    pub accel_switch: V,
    pub speed_min: V,
    pub speed_max: V,
    pub switch_speed: V,
}

impl Limits {
    #[inline(always)]
    pub(super) fn of(l: [&crate::models::constraints::InputLimits; W]) -> Limits {
        Limits {
            steer_min: lanes(&l, |l| l.steer_min),
            steer_max: lanes(&l, |l| l.steer_max),
            rate_min: lanes(&l, |l| l.steer_rate_min),
            rate_max: lanes(&l, |l| l.steer_rate_max),
            accel_max: lanes(&l, |l| l.accel_max),
            neg_accel_max: lanes(&l, |l| -l.accel_max),
            accel_switch: lanes(&l, |l| l.accel_max * l.switch_speed),
            speed_min: lanes(&l, |l| l.speed_min),
            speed_max: lanes(&l, |l| l.speed_max),
            switch_speed: lanes(&l, |l| l.switch_speed),
        }
    }

    /// CommonRoad's `steering_constraints`: zero at a stop when the demand pushes further, else
    /// the rate clipped to [v_δ,min, v_δ,max].
    #[inline(always)]
    pub(super) fn steering_rate(&self, steer: V, rate: V) -> V {
        let zero = V::splat(0.0);
        let stop = (steer.le(self.steer_min) & rate.le(zero)) | (steer.ge(self.steer_max) & rate.ge(zero));
        let r = select(rate.ge(self.rate_max), self.rate_max, rate);
        let r = select(rate.le(self.rate_min), self.rate_min, r);
        select(stop, zero, r)
    }

    /// CommonRoad's `acceleration_constraints` with the drive limit `pos_limit` given: zero
    /// beyond the speed range, then at least −a_max, then at most `pos_limit`.
    #[inline(always)]
    pub(super) fn clip_acceleration(&self, v: V, pos_limit: V, accel: V) -> V {
        let zero = V::splat(0.0);
        let stop = (v.le(self.speed_min) & accel.le(zero)) | (v.ge(self.speed_max) & accel.ge(zero));
        let a = select(accel.ge(pos_limit), pos_limit, accel);
        let a = select(accel.le(self.neg_accel_max), self.neg_accel_max, a);
        select(stop, zero, a)
    }

    /// The acceleration limits at speed `v` with the power limit a_max v_S / v.
    #[inline(always)]
    pub(super) fn acceleration(&self, v: V, accel: V) -> V {
        let pos_limit = select(v.gt(self.switch_speed), self.accel_switch / v, self.accel_max);
        self.clip_acceleration(v, pos_limit, accel)
    }
}

/// The longitudinal options of a group: the gear's sign and top speed, the grade.
#[derive(Debug, Clone, Copy)]
pub(super) struct Longitudinal {
    /// +1 forward, −1 in reverse.
    pub sign: V,
    /// The speed limit in the direction of drive (v_max, or −v_min in reverse) [m/s].
    pub top: V,
    /// g sin θ [m/s²].
    pub along: V,
    /// g cos θ [m/s²].
    pub normal: V,
}

impl Longitudinal {
    #[inline(always)]
    pub(super) fn of(
        limits: [&crate::models::constraints::InputLimits; W],
        gear: [crate::models::Gear; W],
        grade: [crate::models::longitudinal::Grade; W],
    ) -> Longitudinal {
        Longitudinal {
            sign: V(gear.map(|g| g.sign())),
            top: V(std::array::from_fn(|k| match gear[k] {
                crate::models::Gear::Forward => limits[k].speed_max,
                crate::models::Gear::Reverse => -limits[k].speed_min,
            })),
            along: V(grade.map(|g| g.along)),
            normal: V(grade.map(|g| g.normal)),
        }
    }

    /// The drive and the brake capacity per unit mass of the demand `u` at the signed speed
    /// `speed` = v·sign with the drive limit `power_limit` (`Demand::with_power_limit`).
    #[inline(always)]
    fn demand(&self, l: &Limits, speed: V, power_limit: V, u: V) -> (V, V) {
        let zero = V::splat(0.0);
        let drive = select(u.gt(zero) & speed.lt(self.top), u.min(power_limit), zero);
        let brake = select(u.lt(zero), (-u).min(l.accel_max), zero);
        (drive * self.sign, brake)
    }

    /// `Demand::resolve`: the power limit a_max v_S / |v| by division.
    #[inline(always)]
    pub(super) fn resolve(&self, l: &Limits, v: V, u: V) -> (V, V) {
        let speed = v * self.sign;
        let power_limit = select(speed.gt(l.switch_speed), l.accel_switch / speed, l.accel_max);
        self.demand(l, speed, power_limit, u)
    }

    /// `Demand::resolve_given_inverse_speed`: the power limit a_max v_S · (1/v · sign).
    #[inline(always)]
    fn resolve_given_inverse_speed(&self, l: &Limits, v: V, inv_v: V, u: V) -> (V, V) {
        let speed = v * self.sign;
        let power_limit = select(speed.gt(l.switch_speed), l.accel_switch * (inv_v * self.sign), l.accel_max);
        self.demand(l, speed, power_limit, u)
    }
}

/// Karnopp's stick–slip law with an effective-mass ratio of 1 (`longitudinal::stick_slip`):
/// the acceleration and the brake force supplied.
#[inline(always)]
pub(super) fn stick_slip(v: V, other: V, brake: V) -> (V, V) {
    let applied = (other + v * V::splat(1.0 / STICK_TIME)).clamp(-brake, brake);
    (other - applied, applied)
}

/// The parameters of a group of `st` vehicles.
#[derive(Debug, Clone, Copy)]
pub struct StParams {
    limits: Limits,
    long: Longitudinal,
    mu: V,
    mass: V,
    yaw_inertia: V,
    c_sf: V,
    c_sr: V,
    lf: V,
    lr: V,
    lf2: V,
    lr2: V,
    h: V,
    /// l_f + l_r.
    lwb: V,
    /// μ m / (I_z (l_f + l_r)).
    yaw_gain: V,
    /// μ / (l_f + l_r).
    slip_gain: V,
    /// CommonRoad's low speed (true) or vdyn's physical band, shared by the group.
    commonroad: bool,
}

/// The state of a group, by name.
struct State {
    steer: V,
    v: V,
    yaw: V,
    yaw_rate: V,
    slip: V,
}

impl StParams {
    /// The dynamic equations regrouped around `inv_v` = 1/v (`SingleTrack::dynamic_fast_core`).
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn dynamic_fast_core(&self, x: &State, inv_v: V, rate: V, accel: V, load: V, g: V) -> [V; 7] {
        let one = V::splat(1.0);
        let front = self.c_sf * (g * self.lr - load * self.h);
        let rear = self.c_sr * (g * self.lf + load * self.h);
        let balance = self.lr * rear - self.lf * front;
        let dd_psi = self.yaw_gain
            * (balance * x.slip + self.lf * front * x.steer
                - (self.lf2 * front + self.lr2 * rear) * x.yaw_rate * inv_v);
        let d_beta = (self.slip_gain * balance * inv_v * inv_v - one) * x.yaw_rate
            - self.slip_gain * ((rear + front) * x.slip - front * x.steer) * inv_v;
        let (sin, cos) = (x.yaw + x.slip).sin_cos();
        [x.v * cos, x.v * sin, rate, accel, x.yaw_rate, dd_psi, d_beta]
    }

    /// CommonRoad's published dynamic equations (`SingleTrack::dynamic`): ψ̈ and β̇.
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn dynamic(&self, x: &State, accel_load: V, g: V) -> (V, V) {
        let (mu, m, i, lf, lr, h) = (self.mu, self.mass, self.yaw_inertia, self.lf, self.lr, self.h);
        let (csf, csr, v) = (self.c_sf, self.c_sr, x.v);
        let one = V::splat(1.0);
        let front = g * lr - accel_load * h;
        let rear = g * lf + accel_load * h;
        let dd_psi =
            -mu * m / (v * i * (lr + lf)) * (lf * lf * csf * front + lr * lr * csr * rear) * x.yaw_rate
                + mu * m / (i * (lr + lf)) * (lr * csr * rear - lf * csf * front) * x.slip
                + mu * m / (i * (lr + lf)) * lf * csf * front * x.steer;
        let d_beta = (mu / (v * v * (lr + lf)) * (csr * rear * lr - csf * front * lf) - one) * x.yaw_rate
            - mu / (v * (lr + lf)) * (csr * rear + csf * front) * x.slip
            + mu / (v * (lr + lf)) * (csf * front) * x.steer;
        (dd_psi, d_beta)
    }

    /// [`LowSpeed::Physical`] below 1 m/s (`SingleTrack::physical`).
    #[inline(never)]
    fn physical(&self, x: &State, u: &[V; 2]) -> [V; 7] {
        let zero = V::splat(0.0);
        let one = V::splat(1.0);
        let rate = self.limits.steering_rate(x.steer, u[0]);
        let (drive, brake) = self.long.resolve(&self.limits, x.v, u[1]);
        let (accel, applied) = stick_slip(x.v, drive - self.long.along, brake);
        let (lo, hi) = LOW_SPEED_BAND;
        let s = ((x.v.abs() - V::splat(lo)) / V::splat(hi - lo)).clamp(zero, one);
        let w = s * s * (V::splat(3.0) - V::splat(2.0) * s);
        // The kinematic single track about the CG with exact rates (`KinematicCg`), relaxed.
        let (sd, cd) = x.steer.sin_cos();
        let t = sd / cd;
        let c2 = cd * cd;
        let q = t * self.lr / self.lwb;
        let beta = q.atan();
        let beta_rate = self.lr * rate / (self.lwb * c2 * (one + q * q));
        let (sb, cb) = beta.sin_cos();
        let yaw_rate_k = x.v * cb * t / self.lwb;
        let yaw_accel_k = (accel * cb * t - x.v * sb * beta_rate * t + x.v * cb * rate / c2) / self.lwb;
        let relax = V::splat(1.0 / RELAX_TIME);
        let d_beta_k = beta_rate + (beta - x.slip) * relax;
        let dd_psi_k = yaw_accel_k + (yaw_rate_k - x.yaw_rate) * relax;
        let (dd_psi, d_beta) = self.dynamic(x, drive - applied, self.long.normal);
        // Reversing, the tire forces are CommonRoad's times sgn v.
        let forward = x.v.gt(zero);
        let dd_psi = select(forward, dd_psi, -dd_psi);
        let d_beta = select(forward, d_beta, -(d_beta + x.yaw_rate) - x.yaw_rate);
        let blend = w.gt(zero);
        let (sin, cos) = (x.slip + x.yaw).sin_cos();
        [
            x.v * cos,
            x.v * sin,
            rate,
            accel,
            x.yaw_rate,
            select(blend, w * dd_psi + (one - w) * dd_psi_k, dd_psi_k),
            select(blend, w * d_beta + (one - w) * d_beta_k, d_beta_k),
        ]
    }

    /// CommonRoad's kinematic model about the CG below 0.1 m/s (`SingleTrack::kinematic`).
    #[inline(never)]
    fn kinematic(&self, x: &State, u: &[V; 2]) -> [V; 7] {
        let one = V::splat(1.0);
        let rate = self.limits.steering_rate(x.steer, u[0]);
        let accel = self.limits.acceleration(x.v, u[1]);
        let (sd, cd) = x.steer.sin_cos();
        let t = sd / cd;
        let beta = (t * self.lr / self.lwb).atan();
        let (sbp, cbp) = (beta + x.yaw).sin_cos();
        let (_, cb) = beta.sin_cos();
        let c2 = cd * cd;
        let q = t * t * self.lr / self.lwb;
        let d_beta = (self.lr * rate) / (self.lwb * c2 * (one + q * q));
        let (ss, cs) = x.slip.sin_cos();
        let dd_psi = one / self.lwb * (accel * cs * t - x.v * ss * d_beta * t + x.v * cs * rate / c2);
        [x.v * cbp, x.v * sbp, rate, accel, x.v * cb * t / self.lwb, dd_psi, d_beta]
    }
}

impl LaneModel<7, 2> for StLanes {
    type Scalar = SingleTrack;
    type Params = StParams;

    /// The fast arithmetic (the parity one stays scalar), one low-speed treatment per group.
    fn compatible(first: &SingleTrack, model: &SingleTrack) -> bool {
        model.arithmetic == Arithmetic::Fast && model.low_speed == first.low_speed
    }

    #[inline(always)]
    fn params(m: [&SingleTrack; W]) -> StParams {
        let v = |f: fn(&SingleTrack) -> f64| lanes(&m, f);
        StParams {
            limits: Limits::of(m.map(|m| &m.limits)),
            long: Longitudinal::of(m.map(|m| &m.limits), m.map(|m| m.gear), m.map(|m| m.grade)),
            mu: v(|m| m.mu),
            mass: v(|m| m.mass),
            yaw_inertia: v(|m| m.yaw_inertia),
            c_sf: v(|m| m.c_sf),
            c_sr: v(|m| m.c_sr),
            lf: v(|m| m.lf),
            lr: v(|m| m.lr),
            lf2: v(|m| m.lf * m.lf),
            lr2: v(|m| m.lr * m.lr),
            h: v(|m| m.h),
            lwb: v(|m| m.lf + m.lr),
            yaw_gain: v(|m| m.mu * m.mass / (m.yaw_inertia * (m.lf + m.lr))),
            slip_gain: v(|m| m.mu / (m.lf + m.lr)),
            commonroad: m[0].low_speed == LowSpeed::CommonRoad,
        }
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn derivative(p: &StParams, x: &[V; 7], u: &[V; 2]) -> [V; 7] {
        let s = State { steer: x[2], v: x[3], yaw: x[4], yaw_rate: x[5], slip: x[6] };
        let inv_v = V::splat(1.0) / s.v;
        let rate = p.limits.steering_rate(s.steer, u[0]);
        if p.commonroad {
            let pos_limit =
                select(s.v.gt(p.limits.switch_speed), p.limits.accel_switch * inv_v, p.limits.accel_max);
            let accel = p.limits.clip_acceleration(s.v, pos_limit, u[1]);
            let fast = p.dynamic_fast_core(&s, inv_v, rate, accel, accel, V::splat(crate::models::st::G));
            let dynamic = s.v.abs().ge(V::splat(COMMONROAD_SWITCH));
            if (!dynamic).any() {
                let slow = p.kinematic(&s, u);
                return std::array::from_fn(|j| select(dynamic, fast[j], slow[j]));
            }
            fast
        } else {
            let (drive, brake) = p.long.resolve_given_inverse_speed(&p.limits, s.v, inv_v, u[1]);
            let (accel, applied) = stick_slip(s.v, drive - p.long.along, brake);
            let fast = p.dynamic_fast_core(&s, inv_v, rate, accel, drive - applied, p.long.normal);
            let dynamic = s.v.ge(V::splat(LOW_SPEED_BAND.1));
            if (!dynamic).any() {
                let slow = p.physical(&s, u);
                return std::array::from_fn(|j| select(dynamic, fast[j], slow[j]));
            }
            fast
        }
    }

    #[inline(always)]
    fn in_domain(_: &StParams, x: &[V; 7]) -> Mask {
        finite(x)
    }
}

impl super::LaneRecord<7, 2> for StLanes {
    /// `st`'s outputs (`cg_outputs`): a_y = v̇ sin β + v (ψ̇ + β̇) cos β.
    #[inline(always)]
    fn channels(_: &StParams, x: &[V; 7], f: &[V; 7]) -> super::Channels {
        let (v, beta) = (x[3], x[6]);
        let course_rate = x[5] + f[6];
        let (sin, cos) = beta.sin_cos();
        super::Channels {
            cg_x: x[0],
            cg_y: x[1],
            yaw_rate: x[5],
            lat_accel: f[3] * sin + v * course_rate * cos,
            speed: v,
            steer: x[2],
            lifted: super::Mask::none(),
            hitch_angle: V::splat(f64::NAN),
        }
    }
}

/// One parameter of each of `W` models, in lanes.
#[inline(always)]
pub(super) fn lanes<T>(models: &[&T; W], f: impl Fn(&T) -> f64) -> V {
    V(std::array::from_fn(|k| f(models[k])))
}
