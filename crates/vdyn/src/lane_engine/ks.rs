//! `ks` and `kst` in lane form: [`crate::models::ks`] and [`crate::models::kst`] over groups.
//!
//! ẋ = v cos ψ, ẏ = v sin ψ, δ̇ = u₁, v̇ = a, ψ̇ = v tan δ / L (Althoff & Würsching 2020,
//! Sec. 3), and for `kst` α̇ = −v (sin α / l_wbt + tan δ / L) while |α| ≤ π/2, else 0 (Sec. 4).
//! u₁ after CommonRoad's steering constraints; a the physical demand through Karnopp's
//! stick–slip brake and the grade ([`LowSpeed::Physical`]) or CommonRoad's clipped acceleration
//! ([`LowSpeed::CommonRoad`]), both as masks.

use super::st::{Limits, Longitudinal, stick_slip};
use super::{LaneModel, Mask, V, W, finite, select};
use crate::models::LowSpeed;
use crate::models::constraints::InputLimits;
use crate::models::ks::KinematicSingleTrack;
use crate::models::kst::KinematicSingleTrackTrailer;
use crate::models::longitudinal::Grade;
use std::f64::consts::FRAC_PI_2;

/// The lane form of [`KinematicSingleTrack`].
#[derive(Debug, Clone, Copy)]
pub struct KsLanes;

/// The lane form of [`KinematicSingleTrackTrailer`].
#[derive(Debug, Clone, Copy)]
pub struct KstLanes;

/// The parameters of a group of `ks` or `kst` vehicles.
#[derive(Debug, Clone, Copy)]
pub struct KinematicParams {
    limits: Limits,
    long: Longitudinal,
    /// Tractor wheelbase L [m].
    wheelbase: V,
    /// Trailer wheelbase l_wbt [m] (`kst`; 1 for `ks`, unused).
    trailer_wheelbase: V,
    /// CG to rear axle b [m] (the outputs).
    cg_to_rear: V,
    /// CommonRoad's low speed (true) or the physical demand, shared by the group.
    commonroad: bool,
}

impl KinematicParams {
    #[inline(always)]
    fn of(
        limits: [&InputLimits; W],
        gear: [crate::models::Gear; W],
        grade: [Grade; W],
        [wheelbase, trailer_wheelbase, cg_to_rear]: [V; 3],
        low_speed: LowSpeed,
    ) -> Self {
        KinematicParams {
            limits: Limits::of(limits),
            long: Longitudinal::of(limits, gear, grade),
            wheelbase,
            trailer_wheelbase,
            cg_to_rear,
            commonroad: low_speed == LowSpeed::CommonRoad,
        }
    }

    /// The first five derivatives (`KinematicSingleTrack::derivative`) and tan δ.
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn ks(&self, x: &[V], u: &[V; 2]) -> ([V; 5], V) {
        let (steer, v, yaw) = (x[2], x[3], x[4]);
        let rate = self.limits.steering_rate(steer, u[0]);
        let accel = if self.commonroad {
            self.limits.acceleration(v, u[1])
        } else {
            let (drive, brake) = self.long.resolve(&self.limits, v, u[1]);
            stick_slip(v, drive - self.long.along, brake).0
        };
        let (sd, cd) = steer.sin_cos();
        let tan = sd / cd;
        let (sin, cos) = yaw.sin_cos();
        ([v * cos, v * sin, rate, accel, v / self.wheelbase * tan], tan)
    }
}

impl LaneModel<5, 2> for KsLanes {
    type Scalar = KinematicSingleTrack;
    type Params = KinematicParams;

    fn compatible(first: &KinematicSingleTrack, model: &KinematicSingleTrack) -> bool {
        model.low_speed == first.low_speed
    }

    #[inline(always)]
    fn params(m: [&KinematicSingleTrack; W]) -> KinematicParams {
        KinematicParams::of(
            m.map(|m| &m.limits),
            m.map(|m| m.gear),
            m.map(|m| m.grade),
            [V(m.map(|m| m.wheelbase)), V::splat(1.0), V(m.map(|m| m.cg_to_rear))],
            m[0].low_speed,
        )
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn derivative(p: &KinematicParams, x: &[V; 5], u: &[V; 2]) -> [V; 5] {
        p.ks(x, u).0
    }

    #[inline(always)]
    fn in_domain(_: &KinematicParams, x: &[V; 5]) -> Mask {
        finite(x)
    }
}

impl super::LaneRecord<5, 2> for KsLanes {
    /// `ks`'s outputs (`rear_axle_outputs`).
    #[inline(always)]
    fn channels(p: &KinematicParams, x: &[V; 5], f: &[V; 5]) -> super::Channels {
        p.rear_axle_channels(x, f, V::splat(f64::NAN))
    }
}

impl super::LaneRecord<6, 2> for KstLanes {
    /// `kst`'s outputs: the truck's as `ks`'s, and the hitch angle α (the jack-knife warning's).
    #[inline(always)]
    fn channels(p: &KinematicParams, x: &[V; 6], f: &[V; 6]) -> super::Channels {
        p.rear_axle_channels(x, f, x[5])
    }
}

impl KinematicParams {
    /// The outputs of a kinematic single track about its rear axle (`rear_axle_outputs`): the CG
    /// b ahead of the rear axle along ψ, its speed v / cos β with β = atan(b tan δ / L), ψ̇ = f₄
    /// and a_y = b ψ̈ + v ψ̇ with ψ̈ = (v̇ tan δ + v δ̇ / cos² δ) / L; and the hitch angle given.
    #[inline(always)]
    fn rear_axle_channels(&self, x: &[V], f: &[V], hitch_angle: V) -> super::Channels {
        let (b, l) = (self.cg_to_rear, self.wheelbase);
        let (sd, cd) = x[2].sin_cos();
        let tan = sd / cd;
        let beta = (tan * b / l).atan();
        let (_, cos_beta) = beta.sin_cos();
        let (sin_yaw, cos_yaw) = x[4].sin_cos();
        let yaw_rate = f[4];
        let yaw_accel = (f[3] * tan + x[3] * f[2] / (cd * cd)) / l;
        super::Channels {
            cg_x: x[0] + b * cos_yaw,
            cg_y: x[1] + b * sin_yaw,
            yaw_rate,
            lat_accel: b * yaw_accel + x[3] * yaw_rate,
            speed: x[3] / cos_beta,
            steer: x[2],
            lifted: super::Mask::none(),
            hitch_angle,
        }
    }
}

impl LaneModel<6, 2> for KstLanes {
    type Scalar = KinematicSingleTrackTrailer;
    type Params = KinematicParams;

    fn compatible(first: &KinematicSingleTrackTrailer, model: &KinematicSingleTrackTrailer) -> bool {
        model.low_speed == first.low_speed
    }

    #[inline(always)]
    fn params(m: [&KinematicSingleTrackTrailer; W]) -> KinematicParams {
        KinematicParams::of(
            m.map(|m| &m.limits),
            m.map(|m| m.gear),
            m.map(|m| m.grade),
            [V(m.map(|m| m.wheelbase)), V(m.map(|m| m.trailer_wheelbase)), V(m.map(|m| m.cg_to_rear))],
            m[0].low_speed,
        )
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn derivative(p: &KinematicParams, x: &[V; 6], u: &[V; 2]) -> [V; 6] {
        let (f, tan) = p.ks(x, u);
        let (v, alpha) = (x[3], x[5]);
        let within = alpha.ge(V::splat(-FRAC_PI_2)) & alpha.le(V::splat(FRAC_PI_2));
        let (sa, _) = alpha.sin_cos();
        let d_alpha = -v * (sa / p.trailer_wheelbase + tan / p.wheelbase);
        [f[0], f[1], f[2], f[3], f[4], select(within, d_alpha, V::splat(0.0))]
    }

    /// Finite, and the hitch angle within ±90° (a jack-knifed trailer is out of the domain).
    #[inline(always)]
    fn in_domain(_: &KinematicParams, x: &[V; 6]) -> Mask {
        finite(x) & x[5].abs().lt(V::splat(FRAC_PI_2))
    }
}
