//! Whole runs of a group under constant inputs or open-loop signals, with the run summary's
//! channels tallied lane by lane: what a sweep member on the lane engine needs from the
//! integration.
//!
//! A run here is the plain fixed-step loop of [`crate::sim::simulate`] (no stop events, no
//! driver): the grid's steps of h, the last shortened to land on the end time, a state recorded
//! after every `record_every`-th step and after the last, plus the initial state. At each
//! recorded state the model's outputs are evaluated from the state and its derivative, as the
//! scalar models' `outputs` do, and tallied as [`crate::sim`]'s summary tallies them: the largest
//! |lateral acceleration| and |yaw rate|, the distance as the sum of the straight segments
//! between recorded CG positions, and the last row's values.
//!
//! The inputs are constant, or open-loop signals evaluated at each stage's time and state as the
//! scalar engine evaluates them ([`GroupInputs`]). Either way the derivative at a recorded state
//! is also the first RK4 stage (or the Euler slope) of the next step, so it is evaluated once for
//! both: recording every step costs the outputs' arithmetic alone.
//!
//! A lane whose state, or one of whose recorded channels, becomes non-finite is *faulted*: its
//! numbers are not used, and the caller runs that vehicle again on the scalar engine, whose
//! fault handling (the partial rows, the error naming the state) is the reference.

use super::{LaneModel, Mask, V, W, add_scaled, components, finite, select};
use crate::integrate::{FixedGrid, FixedStep};
use crate::sim::Signal;
use crate::sim::run::STEER_TRACKING_GAIN;

/// A model whose runs can be recorded lane-wise: the summary's channels from a group's state
/// and derivative.
pub trait LaneRecord<const NX: usize, const NU: usize>: LaneModel<NX, NU> {
    /// The channels the summary tallies at a recorded state `x` with derivative `f` (the scalar
    /// model's `outputs`, restricted to them, and for a model with wheel loads whether a wheel
    /// has lifted off, as the scalar summary finds it), with the group's parameters `p`.
    fn channels(p: &Self::Params, x: &[V; NX], f: &[V; NX]) -> Channels;
}

/// The outputs a run summary tallies, one lane per vehicle.
#[derive(Debug, Clone, Copy)]
pub struct Channels {
    /// CG position east [m].
    pub cg_x: V,
    /// CG position north [m].
    pub cg_y: V,
    /// Yaw rate, counter-clockwise [rad/s].
    pub yaw_rate: V,
    /// Lateral acceleration of the CG along body y [m/s²].
    pub lat_accel: V,
    /// CG speed [m/s].
    pub speed: V,
    /// Front road-wheel angle [rad].
    pub steer: V,
    /// The lanes with a wheel lifted off (a normal load ≤ 0); none for a model without wheel
    /// loads.
    pub lifted: Mask,
    /// The hitch angle [rad]; NaN for a model without a trailer.
    pub hitch_angle: V,
}

impl Channels {
    /// The lanes whose every channel is finite.
    #[inline(always)]
    fn finite(&self) -> Mask {
        finite(&[self.cg_x, self.cg_y, self.yaw_rate, self.lat_accel, self.speed, self.steer])
    }
}

/// The tally of a group's recorded rows, lane by lane.
#[derive(Debug, Clone, Copy)]
pub struct GroupTally {
    /// Largest |lateral acceleration| [m/s²].
    pub peak_lat_accel: V,
    /// Largest |yaw rate| [rad/s].
    pub peak_yaw_rate: V,
    /// Σ of the CG's straight segments between consecutive recorded rows [m].
    pub distance: V,
    /// The last recorded row's channels.
    pub last: Channels,
    /// The last recorded time [s].
    pub last_time: f64,
    /// The first recorded time with a wheel lifted off [s]; NaN in a lane without one.
    pub lift_time: V,
    /// The first recorded time with |hitch angle| ≥ 90° (a jack-knifed trailer) [s]; NaN in a
    /// lane without one.
    pub jackknife_time: V,
    /// The hitch angle at that time [rad].
    pub jackknife_angle: V,
}

impl GroupTally {
    /// The tally of the first row, at `t`.
    #[inline(always)]
    fn first(t: f64, c: Channels) -> GroupTally {
        GroupTally {
            peak_lat_accel: c.lat_accel.abs(),
            peak_yaw_rate: c.yaw_rate.abs(),
            distance: V::splat(0.0),
            last: c,
            last_time: t,
            lift_time: select(c.lifted, V::splat(t), V::splat(f64::NAN)),
            jackknife_time: select(jackknifed(&c), V::splat(t), V::splat(f64::NAN)),
            jackknife_angle: c.hitch_angle,
        }
    }

    /// Adds the row recorded at `t` (the operations of the scalar tally, lane by lane).
    #[inline(always)]
    fn add(&mut self, t: f64, c: Channels) {
        self.peak_lat_accel = max(self.peak_lat_accel, c.lat_accel.abs());
        self.peak_yaw_rate = max(self.peak_yaw_rate, c.yaw_rate.abs());
        let (dx, dy) = (c.cg_x - self.last.cg_x, c.cg_y - self.last.cg_y);
        self.distance = self.distance + (dx * dx + dy * dy).sqrt();
        self.last = c;
        self.last_time = t;
        let none_yet = !self.lift_time.equal(self.lift_time);
        self.lift_time = select(c.lifted & none_yet, V::splat(t), self.lift_time);
        let first = jackknifed(&c) & !self.jackknife_time.equal(self.jackknife_time);
        self.jackknife_time = select(first, V::splat(t), self.jackknife_time);
        self.jackknife_angle = select(first, c.hitch_angle, self.jackknife_angle);
    }
}

/// The lanes whose trailer has jack-knifed: |hitch angle| ≥ 90° (never for a NaN angle, the
/// models without a trailer).
#[inline(always)]
fn jackknifed(c: &Channels) -> Mask {
    c.hitch_angle.abs().ge(V::splat(std::f64::consts::FRAC_PI_2))
}

/// `f64::max` of finite lanes (a faulted lane's value is not used).
#[inline(always)]
fn max(a: V, b: V) -> V {
    select(b.gt(a), b, a)
}

/// A recorded run of a group: the state at the end, the tally, the steps taken, the faulted
/// lanes.
#[derive(Debug, Clone, Copy)]
pub struct GroupRun<const NX: usize> {
    /// The state after the last step.
    pub x: [V; NX],
    /// The recorded rows' tally.
    pub tally: GroupTally,
    /// The steps taken (the grid's count).
    pub steps: usize,
    /// The lanes whose state or a recorded channel became non-finite.
    pub faulted: Mask,
}

/// The open-loop signals of one lane ([`crate::sim::Control::OpenLoop`]): the road-wheel angle
/// (`None` holds the steering still) and the longitudinal acceleration (`None` is zero).
#[derive(Debug, Clone, Copy, Default)]
pub struct LaneSignals<'a> {
    /// Road-wheel angle δ_ref(t) [rad].
    pub steer: Option<&'a Signal>,
    /// Longitudinal acceleration a(t) [m/s²].
    pub accel: Option<&'a Signal>,
}

/// The inputs of a group's run.
#[derive(Debug, Clone, Copy)]
pub enum GroupInputs<'a, const NU: usize> {
    /// Constant raw inputs, lane by lane.
    Constant([V; NU]),
    /// Open-loop signals, lane by lane, mapped onto the inputs [steering rate, acceleration] of
    /// the CommonRoad family as [`crate::sim`] maps them: v_δ = δ̇_ref + k_δ (δ_ref − δ) with the
    /// steering angle δ the third state and k_δ = [`STEER_TRACKING_GAIN`], and a = a(t); at each
    /// stage of the method, from its time and state.
    OpenLoop(&'a [LaneSignals<'a>; W]),
}

impl<const NU: usize> GroupInputs<'_, NU> {
    /// The inputs at time `t` [s] and state `x`.
    #[inline(always)]
    fn at<const NX: usize>(&self, t: f64, x: &[V; NX]) -> [V; NU] {
        match self {
            GroupInputs::Constant(u) => *u,
            GroupInputs::OpenLoop(signals) => open_loop(signals, t, x),
        }
    }
}

/// [`GroupInputs::OpenLoop`]'s inputs at `t` and `x`, lane by lane with the signals' own scalar
/// evaluation (the operations of the scalar engine's): out of line, once per shape.
#[inline(never)]
fn open_loop<const NX: usize, const NU: usize>(
    signals: &[LaneSignals<'_>; W],
    t: f64,
    x: &[V; NX],
) -> [V; NU] {
    let mut u = [V::splat(0.0); NU];
    let steer = x.get(2).copied().unwrap_or(V::splat(0.0));
    for (k, s) in signals.iter().enumerate() {
        let rate = match s.steer {
            Some(signal) => {
                let (reference, reference_rate) = signal.eval(t);
                reference_rate + STEER_TRACKING_GAIN * (reference - steer.0[k])
            }
            None => 0.0,
        };
        let accel = s.accel.map_or(0.0, |a| a.value(t));
        for (j, value) in [rate, accel].into_iter().enumerate() {
            if let Some(input) = u.get_mut(j) {
                input.0[k] = value;
            }
        }
    }
    u
}

/// What a group's run is: parameters, initial state, inputs, the grid and the method.
#[derive(Debug, Clone, Copy)]
pub struct GroupJob<'a, P, const NX: usize, const NU: usize> {
    /// The group's parameters.
    pub params: &'a P,
    /// The initial state.
    pub x0: [V; NX],
    /// The inputs.
    pub inputs: GroupInputs<'a, NU>,
    /// The time grid.
    pub grid: FixedGrid,
    /// The method.
    pub method: FixedStep,
    /// A row after every this many steps (and after the last).
    pub record_every: usize,
}

/// One RK4 step from (t, y) with `k1` = f(t, y) already evaluated (the order of operations of
/// [`super::rk4_group`], the stage times of [`crate::integrate::rk4_step`]).
#[inline(always)]
fn rk4_from<P, const NX: usize, const NU: usize>(
    f: impl Fn(&P, &[V; NX], &[V; NU]) -> [V; NX],
    p: &P,
    t: f64,
    y: &[V; NX],
    k1: &[V; NX],
    inputs: &GroupInputs<'_, NU>,
    h: f64,
) -> [V; NX] {
    let half = 0.5 * h;
    let stage = |t: f64, y: [V; NX]| f(p, &y, &inputs.at(t, &y));
    let k2 = stage(t + 0.5 * h, add_scaled(y, half, k1));
    let k3 = stage(t + 0.5 * h, add_scaled(y, half, &k2));
    let k4 = stage(t + h, add_scaled(y, h, &k3));
    let sixth = h / 6.0;
    components(|j, l| y[j].0[l] + sixth * (k1[j].0[l] + 2.0 * k2[j].0[l] + 2.0 * k3[j].0[l] + k4[j].0[l]))
}

/// The run loop with the right-hand side `f` (see the module docs).
#[cfg_attr(not(debug_assertions), inline(always))]
pub(super) fn run<L: LaneRecord<NX, NU>, const NX: usize, const NU: usize>(
    job: GroupJob<'_, L::Params, NX, NU>,
    f: impl Fn(&L::Params, &[V; NX], &[V; NU]) -> [V; NX] + Copy,
) -> GroupRun<NX> {
    let GroupJob { params: p, x0, inputs, grid, method, record_every } = job;
    let mut x = x0;
    let mut slope = f(p, &x, &inputs.at(grid.t0, &x));
    let first = L::channels(p, &x, &slope);
    let mut tally = GroupTally::first(grid.t0, first);
    let mut ok = finite(&x) & first.finite();
    let mut have_slope = true;
    let mut countdown = record_every;
    let mut t = grid.t0;
    for i in 0..grid.n {
        if !ok.any() {
            break;
        }
        let t1 = grid.end_of(i);
        // Every step is exactly h but the last, which lands on the end time (`FixedGrid::run`).
        let h = if i + 1 == grid.n { t1 - t } else { grid.h };
        let k1 = if have_slope { slope } else { f(p, &x, &inputs.at(t, &x)) };
        let next = match method {
            FixedStep::Rk4 => rk4_from(f, p, t, &x, &k1, &inputs, h),
            FixedStep::Euler => add_scaled(&x, h, &k1),
        };
        ok = ok & finite(&next);
        countdown -= 1;
        have_slope = countdown == 0 || i + 1 == grid.n;
        if have_slope {
            slope = f(p, &next, &inputs.at(t1, &next));
            let c = L::channels(p, &next, &slope);
            ok = ok & c.finite();
            tally.add(t1, c);
            countdown = record_every;
        }
        x = next;
        t = t1;
    }
    GroupRun { x, tally, steps: grid.n, faulted: !ok }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tally_takes_peaks_of_magnitudes_and_sums_segments() {
        let c = |x: f64, lat: f64| Channels {
            cg_x: V::splat(x),
            cg_y: V::splat(0.0),
            yaw_rate: V::splat(-lat),
            lat_accel: V::splat(lat),
            speed: V::splat(1.0),
            steer: V::splat(0.0),
            lifted: if x >= 3.0 { Mask::all() } else { Mask::none() },
            hitch_angle: V::splat(if x >= 7.0 { -2.0 } else { f64::NAN }),
        };
        let mut t = GroupTally::first(0.0, c(0.0, 1.0));
        t.add(0.5, c(3.0, -4.0));
        t.add(1.0, c(7.0, 2.0));
        assert_eq!(t.peak_lat_accel, V::splat(4.0));
        assert_eq!(t.peak_yaw_rate, V::splat(4.0));
        assert_eq!(t.distance, V::splat(7.0));
        assert_eq!((t.last_time, t.last.lat_accel), (1.0, V::splat(2.0)));
        // The first row with a wheel lifted off sets the lift time; a later one keeps it.
        assert_eq!(t.lift_time, V::splat(0.5));
        // A jack-knife: the time and angle of the first row past 90°.
        assert_eq!((t.jackknife_time, t.jackknife_angle), (V::splat(1.0), V::splat(-2.0)));
    }
}
