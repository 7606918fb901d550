//! Control: the model's inputs at each instant, from raw constant inputs, open-loop signals or
//! the path-following driver, mapped onto the model's input roles.

use super::{Control, SimError};
use crate::models::{InputRole, StateVector, VehicleModel};

/// Gain k_δ of the steering-angle tracking for steering-rate inputs [1/s].
pub const STEER_TRACKING_GAIN: f64 = 20.0;

#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Role {
    SteerRate(usize),
    Steer(usize),
    Accel(usize),
}

pub(super) fn roles<M: VehicleModel>(model: &M) -> Result<Vec<Role>, SimError> {
    let info = model.info();
    info.inputs
        .iter()
        .enumerate()
        .map(|(i, s)| match info.input_roles.get(i) {
            Some(InputRole::SteerRate) => Ok(Role::SteerRate(i)),
            Some(InputRole::SteerAngle) => Ok(Role::Steer(i)),
            Some(InputRole::LongitudinalAccel) => Ok(Role::Accel(i)),
            _ => Err(SimError::Control {
                model: info.name,
                message: format!(
                    "input `{}` [{}] cannot be driven by steering and acceleration commands; give raw `inputs` instead",
                    s.name, s.unit
                ),
            }),
        })
        .collect()
}

pub(super) struct Inputs<'a> {
    pub(super) control: &'a Control,
    pub(super) roles: Vec<Role>,
    pub(super) hint: std::cell::Cell<usize>,
    /// The fixed step [s], for the row of [`Control::Held`] at a time.
    pub(super) step: f64,
}

/// Row `k` of held inputs as the model's input vector.
pub(super) fn held_row<M: VehicleModel>(rows: &[Vec<f64>], k: usize) -> M::Input {
    let mut u = M::Input::zeros();
    if let Some(row) = rows.get(k.min(rows.len().saturating_sub(1))) {
        for (ui, vi) in u.as_mut().iter_mut().zip(row) {
            *ui = *vi;
        }
    }
    u
}

impl Inputs<'_> {
    /// The model's input at (t, x); constant raw inputs inline into every stage.
    #[inline(always)]
    pub(super) fn at<M: VehicleModel>(&self, model: &M, t: f64, x: &M::State) -> M::Input {
        if let Control::Raw(v) = self.control {
            let mut u = M::Input::zeros();
            for (ui, vi) in u.as_mut().iter_mut().zip(v) {
                *ui = *vi;
            }
            return u;
        }
        self.signals_at(model, t, x)
    }

    /// Inputs from signals or the driver.
    pub(super) fn signals_at<M: VehicleModel>(&self, model: &M, t: f64, x: &M::State) -> M::Input {
        let mut u = M::Input::zeros();
        let (steer_ref, steer_rate_ref, accel) = match self.control {
            Control::Raw(v) => {
                for (ui, vi) in u.as_mut().iter_mut().zip(v) {
                    *ui = *vi;
                }
                return u;
            }
            // The row of the step that starts at t (recording and the stability check; the
            // steps themselves hold their row, see `stepping::plain_fixed_steps`).
            Control::Held(rows) => return held_row::<M>(rows, (t / self.step).round().max(0.0) as usize),
            Control::OpenLoop { steer, accel } => {
                let (s, sd) = match steer {
                    Some(sig) => {
                        let (s, sd) = sig.eval(t);
                        (Some(s), sd)
                    }
                    None => (None, 0.0),
                };
                (s, sd, accel.as_ref().map_or(0.0, |a| a.value(t)))
            }
            Control::Driver { driver, course } => {
                let o = model.outputs(x, &u);
                let cmd = driver.command_near(&course.reference, &o, &self.hint);
                (Some(cmd.steer), 0.0, cmd.accel)
            }
        };
        let needs_current = self.roles.iter().any(|r| matches!(r, Role::SteerRate(_)));
        let current = if needs_current { model.steer_angle(x) } else { 0.0 };
        for r in &self.roles {
            match *r {
                Role::SteerRate(i) => {
                    u.as_mut()[i] = match steer_ref {
                        Some(s) => steer_rate_ref + STEER_TRACKING_GAIN * (s - current),
                        None => 0.0,
                    }
                }
                Role::Steer(i) => u.as_mut()[i] = steer_ref.unwrap_or(0.0),
                Role::Accel(i) => u.as_mut()[i] = accel,
            }
        }
        u
    }
}
