//! `std` in lane form: [`crate::models::std_drift`]'s drift equations over groups of vehicles.
//!
//! The dynamic equations of [`LowSpeed::Physical`] (the default) with CommonRoad's PAC2002 tire
//! on both axles ([`SingleTrackDrift`]'s default), as the scalar model evaluates them in
//! [`Arithmetic::Fast`], operation for operation: the four angles' sines and cosines and the two
//! slip angles' arctangents from [`crate::lanes`]' kernels (which the scalar model also uses),
//! the 16 tires of a group (two axles of eight vehicles) in one lane-wise call of
//! [`crate::tire::pac2002::forces_lanes`], the wheels' brakes through the stick–slip law. So
//! above the hand-over band (v ≥ 6 m/s) a vehicle's derivative is the scalar model's bit for bit.
//!
//! A lane below it (the band 2–6 m/s blends in the rolling single track; standstill, reverse
//! or a NaN speed) gets the scalar model's derivative, computed for that lane alone, as `mb`'s
//! lane form does. CommonRoad's low-speed formulation (its tanh blend runs at every speed) and
//! CommonRoad's 2020 variant have no lane form: those vehicles stay on the scalar engine.
//!
//! Sources: Althoff & Würsching, "CommonRoad: Vehicle Models", 2020, Sec. 6 (the drift model),
//! and the module docs of [`crate::models::std_drift`] for vdyn's low-speed band.

use super::st::{Limits, Longitudinal, lanes};
use super::{LaneModel, Mask, V, W, finite, flat, part};
use crate::models::std_drift::{DriftVariant, LOW_SPEED_BAND, SingleTrackDrift, WHEEL_STICK_TIME};
use crate::models::{Arithmetic, LowSpeed};
use crate::tire::pac2002::{Pac2002Lanes, forces_lanes};

/// CommonRoad's minimum speed of the slip ratios' denominators, v_min = v_s/2 [m/s] (as the
/// scalar model's).
const V_MIN: f64 = 0.1;

/// The lane form of [`SingleTrackDrift`] with CommonRoad's PAC2002 tire, in vdyn's physical
/// low-speed treatment.
#[derive(Debug, Clone, Copy)]
pub struct StdLanes;

/// The parameters of a group of `std` vehicles.
#[derive(Debug, Clone, Copy)]
pub struct StdParams {
    models: [SingleTrackDrift; W],
    /// The tires' coefficients in the 16 lanes of the tire call: the front axles of the eight
    /// vehicles, then the rear ones.
    tire_lanes: Pac2002Lanes<{ 2 * W }>,
    limits: Limits,
    long: Longitudinal,
    /// g sin θ [m/s²].
    along: V,
    /// g cos θ [m/s²].
    normal: V,
    lf: V,
    lr: V,
    mass: V,
    yaw_inertia: V,
    h_s: V,
    wheel_radius: V,
    wheel_inertia: V,
    brake_split_front: V,
    drive_split_front: V,
    /// How many tires each axle's tire stands for, front and rear.
    tires_front: V,
    tires_rear: V,
}

impl StdParams {
    /// CommonRoad's dynamic equations (v > 0) with the demand's drive torque and the brakes
    /// through the stick–slip law (the scalar model's `dynamic_physical`).
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn dynamic(&self, x: &[V; 9], u: &[V; 2]) -> [V; 9] {
        let p = self;
        let zero = V::splat(0.0);
        let rate = p.limits.steering_rate(x[2], u[0]);
        let (drive, brake) = p.long.resolve(&p.limits, x[3], u[1]);
        let (lf, lr, m, i, rw) = (p.lf, p.lr, p.mass, p.yaw_inertia, p.wheel_radius);
        let load = drive - brake;
        let angles: [f64; 4 * W] = flat([x[6], x[2], x[2] - x[6], x[6] + x[4]]);
        let (sines, cosines) = crate::lanes::sin_cos(angles);
        let [sin_beta, sin_steer, sin_diff, sin_course] = std::array::from_fn(|j| part(&sines, j));
        let [cos_beta, cos_steer, cos_diff, cos_course] = std::array::from_fn(|j| part(&cosines, j));
        let slips: [f64; 2 * W] = flat([
            (x[3] * sin_beta + x[5] * lf) / (x[3] * cos_beta),
            (x[3] * sin_beta - x[5] * lr) / (x[3] * cos_beta),
        ]);
        let slips = crate::lanes::atan(slips);
        let (alpha_f, alpha_r) = (part(&slips, 0) - x[2], part(&slips, 1));
        let f_zf = m * (-load * p.h_s + p.normal * lr) / (lr + lf);
        let f_zr = m * (load * p.h_s + p.normal * lf) / (lr + lf);
        let u_wf = (x[3] * cos_beta * cos_steer + (x[3] * sin_beta + lf * x[5]) * sin_steer).max(zero);
        let u_wr = (x[3] * cos_beta).max(zero);
        let s_f = 1.0 - rw * x[7] / u_wf.max(V::splat(V_MIN));
        let s_r = 1.0 - rw * x[8] / u_wr.max(V::splat(V_MIN));
        // n·F(F_z/n), both axles of every lane in one call.
        let (nf, nr) = (p.tires_front, p.tires_rear);
        let (fx, fy) = forces_lanes(
            &p.tire_lanes,
            flat([f_zf / nf, f_zr / nr]),
            flat([-s_f, -s_r]),
            flat([alpha_f, alpha_r]),
            [0.0; 2 * W],
        );
        let (f_xf, f_yf, f_xr, f_yr) =
            (nf * part(&fx, 0), nf * part(&fy, 0), nr * part(&fx, 1), nr * part(&fy, 1));
        let d_v = 1.0 / m * (-f_yf * sin_diff + f_yr * sin_beta + f_xr * cos_beta + f_xf * cos_diff)
            - p.along * cos_beta;
        let dd_psi = 1.0 / i * (f_yf * cos_steer * lf - f_yr * lr + f_xf * sin_steer * lf);
        let d_beta = -x[5]
            + 1.0 / (m * x[3]) * (f_yf * cos_diff + f_yr * cos_beta - f_xr * sin_beta + f_xf * sin_diff)
            + p.along * sin_beta / x[3];
        let (tsb, tse, iw) = (p.brake_split_front, p.drive_split_front, p.wheel_inertia);
        let (t_e, t_b) = (m * rw * drive, m * rw * brake);
        let wheel = |omega: V, f_x: V, drive_share: V, brake_share: V| {
            let other = -rw * f_x + drive_share * t_e;
            let applied =
                (other + iw * omega * (1.0 / WHEEL_STICK_TIME)).clamp(-brake_share * t_b, brake_share * t_b);
            (other - applied) / iw
        };
        [
            x[3] * cos_course,
            x[3] * sin_course,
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

impl LaneModel<9, 2> for StdLanes {
    type Scalar = SingleTrackDrift;
    type Params = StdParams;

    /// The fast arithmetic, vdyn's physical low-speed treatment and the current CommonRoad
    /// variant; the others stay scalar.
    fn compatible(first: &SingleTrackDrift, model: &SingleTrackDrift) -> bool {
        let lanes = |m: &SingleTrackDrift| {
            m.arithmetic == Arithmetic::Fast
                && m.low_speed == LowSpeed::Physical
                && m.variant == DriftVariant::Current
        };
        lanes(first) && lanes(model)
    }

    #[inline(always)]
    fn params(m: [&SingleTrackDrift; W]) -> StdParams {
        let v = |f: fn(&SingleTrackDrift) -> f64| lanes(&m, f);
        StdParams {
            models: m.map(|m| *m),
            tire_lanes: Pac2002Lanes::of(std::array::from_fn(|i| {
                let model = m[i % W];
                if i < W { &model.tire_front.coefficients } else { &model.tire_rear.coefficients }
            })),
            limits: Limits::of(m.map(|m| &m.limits)),
            long: Longitudinal::of(m.map(|m| &m.limits), m.map(|m| m.gear), m.map(|m| m.grade)),
            along: v(|m| m.grade.along),
            normal: v(|m| m.grade.normal),
            lf: v(|m| m.lf),
            lr: v(|m| m.lr),
            mass: v(|m| m.mass),
            yaw_inertia: v(|m| m.yaw_inertia),
            h_s: v(|m| m.h_s),
            wheel_radius: v(|m| m.wheel_radius),
            wheel_inertia: v(|m| m.wheel_inertia),
            brake_split_front: v(|m| m.brake_split_front),
            drive_split_front: v(|m| m.drive_split_front),
            tires_front: v(|m| m.tires_per_axle[0]),
            tires_rear: v(|m| m.tires_per_axle[1]),
        }
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn derivative(p: &StdParams, x: &[V; 9], u: &[V; 2]) -> [V; 9] {
        let dynamic = x[3].ge(V::splat(LOW_SPEED_BAND.1));
        let mut f = p.dynamic(x, u);
        let slow = !dynamic;
        if slow.any() {
            super::scalar_lanes(&p.models, slow, x, u, &mut f);
        }
        f
    }

    #[inline(always)]
    fn in_domain(_: &StdParams, x: &[V; 9]) -> Mask {
        finite(x)
    }
}

impl super::LaneRecord<9, 2> for StdLanes {
    /// `std`'s outputs (`cg_outputs`): a_y = v̇ sin β + v (ψ̇ + β̇) cos β, with the platform's sine
    /// and cosine as there.
    #[inline(always)]
    fn channels(_: &StdParams, x: &[V; 9], f: &[V; 9]) -> super::Channels {
        let (v, beta) = (x[3], x[6]);
        let course_rate = x[5] + f[6];
        let (sin, cos) = (beta.map(f64::sin), beta.map(f64::cos));
        super::Channels {
            cg_x: x[0],
            cg_y: x[1],
            yaw_rate: x[5],
            lat_accel: f[3] * sin + v * course_rate * cos,
            speed: v,
            steer: x[2],
            lifted: Mask::none(),
            hitch_angle: V::splat(f64::NAN),
        }
    }
}
