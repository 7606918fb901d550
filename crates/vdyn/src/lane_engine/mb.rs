//! `mb` in lane form: [`crate::models::mb`]'s multibody equations over groups of vehicles.
//!
//! The dynamic equations, with CommonRoad's PAC2002 tire on every wheel ([`MultiBody`]'s
//! default), are the scalar model's in [`Arithmetic::Fast`], operation for operation: the same
//! expressions in the same order, the arctangents, sines and cosines from [`crate::lanes`]'
//! kernels (which the scalar model also uses, over its angles and wheels), and the 32 tires of a
//! group (four wheels of eight vehicles) in one lane-wise call of
//! [`crate::tire::pac2002::forces_lanes`]. So where a vehicle's equations are the dynamic ones,
//! its derivative is the scalar model's bit for bit.
//!
//! The dynamic equations hold everywhere but at low speed: below CommonRoad's switch
//! (|v_x| < 0.1 m/s, [`LowSpeed::CommonRoad`]) or in vdyn's physical hand-over band
//! (v_x < 6 m/s, [`LowSpeed::Physical`], where the rolling vehicle is blended in). A lane there
//! (or with a NaN speed) gets the scalar model's derivative, computed for that lane alone
//! (`lane_engine::scalar_lanes`): a rare branch, evaluated only when some lane of the group is in
//! it, as the engine's other rare branches are.
//!
//! Sources: Althoff & Würsching, "CommonRoad: Vehicle Models", 2020, Sec. 7 (the multibody
//! model), and the module docs of [`crate::models::mb`] for vdyn's low-speed band.

use super::st::{Limits, Longitudinal, lanes};
use super::{LaneModel, Mask, V, W, finite, flat, part, select};
use crate::models::longitudinal::Grade;
use crate::models::mb::MultiBody;
use crate::models::std_drift::{LOW_SPEED_BAND, WHEEL_STICK_TIME};
use crate::models::{Arithmetic, LowSpeed};
use crate::tire::pac2002::{Pac2002Lanes, forces_lanes};
use std::f64::consts::FRAC_PI_2;

/// CommonRoad's switching speed of `mb` [m/s].
const COMMONROAD_SWITCH: f64 = 0.1;

/// The model's tire of each of CommonRoad's wheel slots (LF, RF, LR, RR, in the order the
/// equations name them): CommonRoad's `L` wheels are the model's right ones (module docs of
/// [`crate::models::mb`]), so slot LF takes the right front tire, `tires[1]`.
const TIRE_OF_SLOT: [usize; 4] = [1, 0, 3, 2];

/// The lane form of [`MultiBody`] with CommonRoad's PAC2002 tire.
#[derive(Debug, Clone, Copy)]
pub struct MbLanes;

/// Declares [`MbParams`] with one lane vector per named parameter of [`MultiBody`], and its
/// constructor from the group's models.
macro_rules! mb_params {
    ($($field:ident),* $(,)?) => {
        /// The parameters of a group of `mb` vehicles: each of [`MultiBody`]'s in lanes, the
        /// input limits, the longitudinal options, and the models themselves (for the lanes at
        /// low speed and the tires' coefficients).
        #[derive(Debug, Clone, Copy)]
        pub struct MbParams {
            models: [MultiBody; W],
            /// The tires' coefficients in the 32 lanes of the tire call: slot by slot (LF, RF,
            /// LR, RR), vehicle by vehicle within a slot.
            tire_lanes: Pac2002Lanes<{ 4 * W }>,
            /// [`LowSpeed::Physical`] (true) or CommonRoad's switch, shared by the group.
            physical: bool,
            limits: Limits,
            long: Longitudinal,
            /// g sin θ of the physical treatment's grade, 0 with CommonRoad's [m/s²].
            along: V,
            /// g cos θ, or g [m/s²].
            normal: V,
            $($field: V,)*
        }

        impl MbParams {
            #[inline(always)]
            fn of(m: [&MultiBody; W]) -> MbParams {
                let tire_lanes =
                    Pac2002Lanes::of(std::array::from_fn(|i| &m[i % W].tires[TIRE_OF_SLOT[i / W]].coefficients));
                let physical = m[0].low_speed == LowSpeed::Physical;
                let grade = m.map(|m| if physical { m.grade } else { Grade::LEVEL });
                MbParams {
                    models: m.map(|m| *m),
                    tire_lanes,
                    physical,
                    limits: Limits::of(m.map(|m| &m.limits)),
                    long: Longitudinal::of(m.map(|m| &m.limits), m.map(|m| m.gear), grade),
                    along: V(grade.map(|g| g.along)),
                    normal: V(grade.map(|g| g.normal)),
                    $($field: lanes(&m, |m| m.$field),)*
                }
            }
        }
    };
}

mb_params!(
    a, b, m, i_z, r_w, t_f, t_r, m_s, m_uf, m_ur, i_phi_s, i_y_s, i_xz_s, k_sf, k_sdf, k_sr, k_sdr, k_ras,
    k_rad, k_tsf, k_tsr, k_zt, h_raf, h_rar, h_s, i_uf, i_ur, i_y_w, k_lt, t_sb, t_se, d_f, d_r, e_f, e_r,
);

/// num/den with 0/0 = 0 (the scalar model's `ratio`).
#[inline(always)]
fn ratio(num: V, den: V) -> V {
    let zero = V::splat(0.0);
    select(den.equal(zero) & num.equal(zero), zero, num / den)
}

/// 1 − R_w ω / u_w, zero at u_w = 0 (the scalar model's `slip_ratio`).
#[inline(always)]
fn slip_ratio(r_w: V, omega: V, u_w: V) -> V {
    let zero = V::splat(0.0);
    select(u_w.equal(zero), zero, 1.0 - r_w * omega / u_w)
}

impl MbParams {
    /// The tire forces (F_x, F_y) of the four slots (LF, RF, LR, RR) of every lane.
    #[inline(always)]
    fn tires(&self, fz: [V; 4], kappa: [V; 4], alpha: [V; 4], gamma: [V; 4]) -> ([V; 4], [V; 4]) {
        let (fx, fy) = forces_lanes(&self.tire_lanes, flat(fz), flat(kappa), flat(alpha), flat(gamma));
        (std::array::from_fn(|j| part(&fx, j)), std::array::from_fn(|j| part(&fy, j)))
    }

    /// The dynamic equations (the scalar model's right-hand side with the dynamic weight 1).
    #[allow(clippy::too_many_lines, reason = "the model's equations, in the scalar model's order")]
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn dynamic(&self, x: &[V; 29], u: &[V; 2]) -> [V; 29] {
        let p = self;
        let zero = V::splat(0.0);
        let rate = p.limits.steering_rate(x[2], u[0]);
        let (accel, drive, brake) = if p.physical {
            let (drive, brake) = p.long.resolve(&p.limits, x[3], u[1]);
            (zero, drive, brake)
        } else {
            (p.limits.acceleration(x[3], u[1]), zero, zero)
        };
        let nf = x[10] + p.a * x[5] - x[14] * (p.r_w - x[16]);
        let nr = x[10] - p.b * x[5] - x[19] * (p.r_w - x[21]);
        let slips: [f64; 5 * W] = flat([
            ratio(nf, x[3] + 0.5 * p.t_f * x[5]),
            ratio(nf, x[3] - 0.5 * p.t_f * x[5]),
            ratio(nr, x[3] + 0.5 * p.t_r * x[5]),
            ratio(nr, x[3] - 0.5 * p.t_r * x[5]),
            x[10] / x[3],
        ]);
        let slips = crate::lanes::atan(slips);
        let [atan_lf, atan_rf, atan_lr, atan_rr, beta] = std::array::from_fn(|j| part(&slips, j));
        let vel = (x[3] * x[3] + x[10] * x[10]).sqrt();
        let angles: [f64; 7 * W] = flat([x[13], x[18], x[2], x[6], x[6] - x[13], x[6] - x[18], beta + x[4]]);
        let (sines, cosines) = crate::lanes::sin_cos(angles);
        let [s_uf, s_ur, sd, sr, s_dpf, s_dpr, s_course] = std::array::from_fn(|j| part(&sines, j));
        let [c_uf, c_ur, cd, cr, c_dpf, c_dpr, c_course] = std::array::from_fn(|j| part(&cosines, j));

        // Vertical tire forces.
        let f_z_lf = (x[16] + p.r_w * (c_uf - 1.0) - 0.5 * p.t_f * s_uf) * p.k_zt;
        let f_z_rf = (x[16] + p.r_w * (c_uf - 1.0) + 0.5 * p.t_f * s_uf) * p.k_zt;
        let f_z_lr = (x[21] + p.r_w * (c_ur - 1.0) - 0.5 * p.t_r * s_ur) * p.k_zt;
        let f_z_rr = (x[21] + p.r_w * (c_ur - 1.0) + 0.5 * p.t_r * s_ur) * p.k_zt;

        // Wheel longitudinal speeds, clipped at zero.
        let u_w_lf = ((x[3] + 0.5 * p.t_f * x[5]) * cd + (x[10] + p.a * x[5]) * sd).max(zero);
        let u_w_rf = ((x[3] - 0.5 * p.t_f * x[5]) * cd + (x[10] + p.a * x[5]) * sd).max(zero);
        let u_w_lr = (x[3] + 0.5 * p.t_r * x[5]).max(zero);
        let u_w_rr = (x[3] - 0.5 * p.t_r * x[5]).max(zero);
        let s_lf = slip_ratio(p.r_w, x[23], u_w_lf);
        let s_rf = slip_ratio(p.r_w, x[24], u_w_rf);
        let s_lr = slip_ratio(p.r_w, x[25], u_w_lr);
        let s_rr = slip_ratio(p.r_w, x[26], u_w_rr);
        let (alpha_lf, alpha_rf, alpha_lr, alpha_rr) = (atan_lf - x[2], atan_rf - x[2], atan_lr, atan_rr);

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
        let gamma_lf = x[6] + p.d_f * z_slf + p.e_f * (z_slf * z_slf);
        let gamma_rf = x[6] - p.d_f * z_srf - p.e_f * (z_srf * z_srf);
        let gamma_lr = x[6] + p.d_r * z_slr + p.e_r * (z_slr * z_slr);
        let gamma_rr = x[6] - p.d_r * z_srr - p.e_r * (z_srr * z_srr);

        // Tire forces (κ = −s).
        let ([f_x_lf, f_x_rf, f_x_lr, f_x_rr], [f_y_lf, f_y_rf, f_y_lr, f_y_rr]) = p.tires(
            [f_z_lf, f_z_rf, f_z_lr, f_z_rr],
            [-s_lf, -s_rf, -s_lr, -s_rr],
            [alpha_lf, alpha_rf, alpha_lr, alpha_rr],
            [gamma_lf, gamma_rf, gamma_lr, gamma_rr],
        );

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
        let static_f = p.m_s * p.normal * p.b / (2.0 * (p.a + p.b));
        let static_r = p.m_s * p.normal * p.a / (2.0 * (p.a + p.b));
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

        let mut f = [zero; 29];
        f[0] = c_course * vel;
        f[1] = s_course * vel;
        f[2] = rate;
        f[3] = if p.physical {
            1.0 / p.m * sum_x + x[5] * x[10] - p.along
        } else {
            1.0 / p.m * sum_x + x[5] * x[10]
        };
        f[4] = x[5];
        f[5] = 1.0 / (p.i_z - p.i_xz_s * p.i_xz_s / p.i_phi_s) * (sum_n + p.i_xz_s / p.i_phi_s * sum_l);
        f[6] = x[7];
        f[7] = 1.0 / (p.i_phi_s - p.i_xz_s * p.i_xz_s / p.i_z) * (p.i_xz_s / p.i_z * sum_n + sum_l);
        f[8] = x[9];
        f[9] = 1.0 / p.i_y_s * sum_m_s;
        f[10] = 1.0 / p.m_s * sum_y_s - x[5] * x[3];
        f[11] = x[12];
        f[12] = p.normal - 1.0 / p.m_s * sum_z_s;
        f[13] = x[14];
        f[14] = 1.0 / p.i_uf * sum_l_uf;
        f[15] = 1.0 / p.m_uf * sum_y_uf - x[5] * x[3];
        f[16] = x[17];
        f[17] = p.normal - 1.0 / p.m_uf * sum_z_uf;
        f[18] = x[19];
        f[19] = 1.0 / p.i_ur * sum_l_ur;
        f[20] = 1.0 / p.m_ur * sum_y_ur - x[5] * x[3];
        f[21] = x[22];
        f[22] = p.normal - 1.0 / p.m_ur * sum_z_ur;

        // Wheel spins: drive and brake torques T = m R_w u₂, split front/rear then left/right.
        let f_x = [f_x_lf, f_x_rf, f_x_lr, f_x_rr];
        if p.physical {
            // The brake torque on each wheel through the stick–slip law.
            let (t_e, t_b) = (p.m * p.r_w * drive, p.m * p.r_w * brake);
            let (front, rear) = (0.5 * p.t_se, 0.5 * (1.0 - p.t_se));
            let (front_b, rear_b) = (0.5 * p.t_sb, 0.5 * (1.0 - p.t_sb));
            for (k, (drive_share, brake_share)) in
                [(front, front_b), (front, front_b), (rear, rear_b), (rear, rear_b)].into_iter().enumerate()
            {
                let other = -p.r_w * f_x[k] + drive_share * t_e;
                let cap = brake_share * t_b;
                let applied = (other + p.i_y_w * x[23 + k] * (1.0 / WHEEL_STICK_TIME)).clamp(-cap, cap);
                f[23 + k] = (other - applied) / p.i_y_w;
            }
        } else {
            let torque = p.m * p.r_w * accel;
            let driving = accel.gt(zero);
            let (t_b, t_e) = (select(driving, zero, torque), select(driving, torque, zero));
            for k in 0..4 {
                let (brake_share, drive_share) = if k < 2 {
                    (0.5 * p.t_sb, 0.5 * p.t_se)
                } else {
                    (0.5 * (1.0 - p.t_sb), 0.5 * (1.0 - p.t_se))
                };
                let spin = 1.0 / p.i_y_w * (-p.r_w * f_x[k] + brake_share * t_b + drive_share * t_e);
                f[23 + k] = select(x[23 + k].lt(zero), zero, spin);
            }
        }
        f[27] = dot_delta_y_f;
        f[28] = dot_delta_y_r;
        f
    }
}

impl LaneModel<29, 2> for MbLanes {
    type Scalar = MultiBody;
    type Params = MbParams;

    /// The fast arithmetic (the parity one stays scalar), one low-speed treatment per group.
    fn compatible(first: &MultiBody, model: &MultiBody) -> bool {
        model.arithmetic == Arithmetic::Fast && model.low_speed == first.low_speed
    }

    #[inline(always)]
    fn params(m: [&MultiBody; W]) -> MbParams {
        MbParams::of(m)
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn derivative(p: &MbParams, x: &[V; 29], u: &[V; 2]) -> [V; 29] {
        let v = x[3];
        let dynamic = if p.physical {
            v.ge(V::splat(LOW_SPEED_BAND.1))
        } else {
            v.abs().ge(V::splat(COMMONROAD_SWITCH))
        };
        let mut f = p.dynamic(x, u);
        let slow = !dynamic;
        if slow.any() {
            super::scalar_lanes(&p.models, slow, x, u, &mut f);
        }
        f
    }

    /// Finite, with the sprung mass's roll and pitch below 90° (as the scalar model's domain).
    #[inline(always)]
    fn in_domain(_: &MbParams, x: &[V; 29]) -> Mask {
        let right = V::splat(FRAC_PI_2);
        finite(x) & x[6].abs().lt(right) & x[8].abs().lt(right)
    }
}

impl super::LaneRecord<29, 2> for MbLanes {
    /// `mb`'s outputs: a_y = v̇_y + ψ̇ v_x, the speed sgn(v_x) √(v_x² + v_y²), and whether a
    /// wheel has lifted off (a normal load ≤ 0, [`MultiBody::normal_loads`], with the platform's
    /// cosine and sine as there).
    #[inline(always)]
    fn channels(p: &MbParams, x: &[V; 29], f: &[V; 29]) -> super::Channels {
        let (cos_f, sin_f) = (x[13].map(f64::cos), x[13].map(f64::sin));
        let (cos_r, sin_r) = (x[18].map(f64::cos), x[18].map(f64::sin));
        let zero = V::splat(0.0);
        let loads = [
            (x[16] + p.r_w * (cos_f - 1.0) - 0.5 * p.t_f * sin_f) * p.k_zt,
            (x[16] + p.r_w * (cos_f - 1.0) + 0.5 * p.t_f * sin_f) * p.k_zt,
            (x[21] + p.r_w * (cos_r - 1.0) - 0.5 * p.t_r * sin_r) * p.k_zt,
            (x[21] + p.r_w * (cos_r - 1.0) + 0.5 * p.t_r * sin_r) * p.k_zt,
        ];
        let lifted = loads.iter().fold(Mask::none(), |m, load| m | load.le(zero));
        super::Channels {
            cg_x: x[0],
            cg_y: x[1],
            yaw_rate: x[5],
            lat_accel: f[10] + x[5] * x[3],
            speed: x[3].map(f64::signum) * (x[3] * x[3] + x[10] * x[10]).sqrt(),
            steer: x[2],
            lifted,
            hitch_angle: V::splat(f64::NAN),
        }
    }
}
