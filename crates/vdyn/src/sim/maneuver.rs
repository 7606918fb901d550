//! Open-loop input signals: constants, piecewise-linear tables and the standard steering
//! maneuvers, each a function of time with its exact time derivative.
//!
//! # Conventions
//!
//! Time `t` [s] from the start of the run; each maneuver begins at its `start` time and is zero
//! (or its initial value) before it. Steering angles are positive to the left (CommonRoad,
//! ISO 8855); a maneuver's value is a steering-wheel angle or a road-wheel angle as the scenario
//! says ([`SteerSource`]); road-wheel angle = steering-wheel angle / steering ratio.
//!
//! # Maneuvers
//!
//! - Step steer (ISO 7401:2011 §6.3): from 0 to `amplitude` as a linear ramp of `rise_time`
//!   (the standard asks for the 10 %–90 % rise within 0.15 s), then held.
//! - Ramp / slowly increasing steer (ISO 4138 §6.4 method, SAE J266): δ = rate · (t − start),
//!   optionally capped at `max`.
//! - Sine: δ = A sin(2π f (t − start)) for `cycles` periods (all time when absent).
//! - Sine with dwell (FMVSS No. 126, S7.9; NHTSA 49 CFR 571.126): a 0.7 Hz sine of amplitude A
//!   whose third quarter-peak (−A at 3/(4f)) is held for the dwell (500 ms), then the sine
//!   resumes and ends at zero at 1/f + dwell. The sign of `amplitude` chooses the first steer
//!   direction (positive = left first).
//! - Swept sine (ISO 7401 §6.5 random/frequency response family): a linear chirp
//!   δ = A sin(2π (f₀ τ + (f₁ − f₀) τ² / (2 T))) for τ = t − start in [0, T].
//! - Table: piecewise-linear interpolation of (t, value) pairs, held constant outside.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Whether a steering signal is the steering-wheel angle or the road-wheel angle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum SteerSource {
    /// Steering-wheel angle; divided by the steering ratio.
    SteeringWheel,
    /// Road-wheel angle, used as it is.
    #[default]
    RoadWheel,
}

impl SteerSource {
    /// The name a scenario gives: `steering-wheel` or `road-wheel`.
    pub fn name(self) -> &'static str {
        match self {
            SteerSource::SteeringWheel => "steering-wheel",
            SteerSource::RoadWheel => "road-wheel",
        }
    }
}

/// A name that is neither `steering-wheel` nor `road-wheel`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`{0}` is not one of steering-wheel, road-wheel")]
pub struct UnknownSteerSource(pub String);

impl std::str::FromStr for SteerSource {
    type Err = UnknownSteerSource;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        [SteerSource::SteeringWheel, SteerSource::RoadWheel]
            .into_iter()
            .find(|k| k.name() == s.trim())
            .ok_or_else(|| UnknownSteerSource(s.to_string()))
    }
}

impl std::fmt::Display for SteerSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// An input signal of time.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Signal {
    /// A constant value.
    Constant {
        /// The value (SI).
        value: f64,
    },
    /// Step steer (ISO 7401) with a linear rise.
    Step {
        /// Start of the rise [s].
        start: f64,
        /// Final value (SI).
        amplitude: f64,
        /// Rise time [s] (0 for an ideal step).
        rise_time: f64,
    },
    /// Ramp at a constant rate, optionally capped.
    Ramp {
        /// Start [s].
        start: f64,
        /// Rate (SI per second).
        rate: f64,
        /// Magnitude cap (SI), if any.
        max: Option<f64>,
    },
    /// Sine.
    Sine {
        /// Start [s].
        start: f64,
        /// Amplitude (SI).
        amplitude: f64,
        /// Frequency [Hz].
        frequency: f64,
        /// Number of periods; `None` runs forever.
        cycles: Option<f64>,
    },
    /// Sine with dwell (FMVSS 126).
    SineWithDwell {
        /// Start [s].
        start: f64,
        /// Amplitude (SI); positive steers left first.
        amplitude: f64,
        /// Frequency [Hz] (0.7 in FMVSS 126).
        frequency: f64,
        /// Dwell at the third quarter-peak [s] (0.5 in FMVSS 126).
        dwell: f64,
    },
    /// Linear chirp from `f_start` to `f_end` over `duration`.
    SweptSine {
        /// Start [s].
        start: f64,
        /// Amplitude (SI).
        amplitude: f64,
        /// Initial frequency [Hz].
        f_start: f64,
        /// Final frequency [Hz].
        f_end: f64,
        /// Sweep duration [s].
        duration: f64,
    },
    /// Piecewise-linear table of (time [s], value) pairs, times strictly increasing.
    Table {
        /// Times [s].
        times: Vec<f64>,
        /// Values (SI).
        values: Vec<f64>,
    },
}

impl Signal {
    /// FMVSS 126 sine with dwell: 0.7 Hz, 500 ms dwell, starting at `start` with `amplitude`.
    pub fn fmvss126(start: f64, amplitude: f64) -> Self {
        Signal::SineWithDwell { start, amplitude, frequency: 0.7, dwell: 0.5 }
    }

    /// Value and time derivative at `t`.
    pub fn eval(&self, t: f64) -> (f64, f64) {
        match self {
            Signal::Constant { value } => (*value, 0.0),
            Signal::Step { start, amplitude, rise_time } => {
                let tau = t - start;
                if tau < 0.0 {
                    (0.0, 0.0)
                } else if tau < *rise_time {
                    (amplitude * tau / rise_time, amplitude / rise_time)
                } else {
                    (*amplitude, 0.0)
                }
            }
            Signal::Ramp { start, rate, max } => {
                let tau = (t - start).max(0.0);
                let v = rate * tau;
                match max {
                    Some(m) if v.abs() >= m.abs() => (m.abs() * v.signum(), 0.0),
                    _ if t < *start => (0.0, 0.0),
                    _ => (v, *rate),
                }
            }
            Signal::Sine { start, amplitude, frequency, cycles } => {
                let tau = t - start;
                let end = cycles.map_or(f64::INFINITY, |c| c / frequency);
                if tau < 0.0 || tau > end {
                    return (0.0, 0.0);
                }
                let w = 2.0 * PI * frequency;
                (amplitude * (w * tau).sin(), amplitude * w * (w * tau).cos())
            }
            Signal::SineWithDwell { start, amplitude, frequency, dwell } => {
                let tau = t - start;
                let w = 2.0 * PI * frequency;
                let quarter3 = 0.75 / frequency;
                if tau < 0.0 || tau > 1.0 / frequency + dwell {
                    (0.0, 0.0)
                } else if tau < quarter3 {
                    (amplitude * (w * tau).sin(), amplitude * w * (w * tau).cos())
                } else if tau < quarter3 + dwell {
                    (-amplitude, 0.0)
                } else {
                    let s = tau - dwell;
                    (amplitude * (w * s).sin(), amplitude * w * (w * s).cos())
                }
            }
            Signal::SweptSine { start, amplitude, f_start, f_end, duration } => {
                let tau = t - start;
                if tau < 0.0 || tau > *duration {
                    return (0.0, 0.0);
                }
                let k = (f_end - f_start) / duration;
                let phase = 2.0 * PI * (f_start * tau + 0.5 * k * tau * tau);
                let dphase = 2.0 * PI * (f_start + k * tau);
                (amplitude * phase.sin(), amplitude * dphase * phase.cos())
            }
            Signal::Table { times, values } => table_eval(times, values, t),
        }
    }

    /// Value at `t`.
    pub fn value(&self, t: f64) -> f64 {
        self.eval(t).0
    }

    /// Checks the parameters; `what` names the signal in the message.
    pub fn validate(&self) -> Result<(), String> {
        let pos = |name: &str, v: f64| {
            if v > 0.0 && v.is_finite() { Ok(()) } else { Err(format!("`{name}` = {v} must be positive")) }
        };
        match self {
            Signal::Step { rise_time, .. } if *rise_time < 0.0 => {
                Err(format!("`rise_time` = {rise_time} must not be negative"))
            }
            Signal::Sine { frequency, .. } => pos("frequency", *frequency),
            Signal::SineWithDwell { frequency, dwell, .. } => {
                pos("frequency", *frequency)?;
                if *dwell < 0.0 { Err(format!("`dwell` = {dwell} must not be negative")) } else { Ok(()) }
            }
            Signal::SweptSine { f_start, f_end, duration, .. } => {
                pos("f_start", *f_start)?;
                pos("f_end", *f_end)?;
                pos("duration", *duration)
            }
            Signal::Table { times, values } => {
                if times.is_empty() || times.len() != values.len() {
                    return Err(format!(
                        "a table needs as many `times` as `values`, at least one (got {} and {})",
                        times.len(),
                        values.len()
                    ));
                }
                if times.windows(2).any(|w| w[1] <= w[0]) {
                    return Err("table `times` must increase strictly".to_string());
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }
}

fn table_eval(times: &[f64], values: &[f64], t: f64) -> (f64, f64) {
    let (Some(&t0), Some(&tn)) = (times.first(), times.last()) else { return (0.0, 0.0) };
    if t <= t0 {
        return (values[0], 0.0);
    }
    if t >= tn {
        return (values[values.len() - 1], 0.0);
    }
    let i = times.partition_point(|&ti| ti <= t).saturating_sub(1);
    let (ta, tb, va, vb) = (times[i], times[i + 1], values[i], values[i + 1]);
    let slope = (vb - va) / (tb - ta);
    (va + slope * (t - ta), slope)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steer_sources_read_back_their_names_as_serde_writes_them() {
        for k in [SteerSource::SteeringWheel, SteerSource::RoadWheel] {
            assert_eq!(k.to_string().parse::<SteerSource>(), Ok(k));
            assert_eq!(serde_json::to_string(&k).unwrap(), format!("\"{k}\""));
        }
        assert!("hand-wheel".parse::<SteerSource>().is_err());
    }

    /// FMVSS 126 S7.9 sample by sample, from the rule's text: A sin(2π·0.7·t) until the third
    /// quarter-peak at 1.0714 s, held at −A for 500 ms, then the sine resumes and ends at
    /// 1/0.7 + 0.5 = 1.9286 s.
    #[test]
    fn sine_with_dwell_matches_fmvss126_definition() {
        let a = 0.1;
        let s = Signal::fmvss126(1.0, a);
        let peak1 = 1.0 + 1.0 / (4.0 * 0.7);
        assert!((s.value(peak1) - a).abs() < 1e-12);
        let q3 = 1.0 + 3.0 / (4.0 * 0.7);
        for i in 0..=50 {
            let t = q3 + 0.5 * i as f64 / 50.0;
            assert!((s.value(t) + a).abs() < 1e-12, "dwell at {t}: {}", s.value(t));
        }
        let end = 1.0 + 1.0 / 0.7 + 0.5;
        assert!(s.value(end).abs() < 1e-12);
        assert_eq!(s.value(end + 0.01), 0.0);
        assert_eq!(s.value(0.99), 0.0);
        // After the dwell: the last quarter of the sine, rising from −A to 0.
        for i in 1..10 {
            let t = q3 + 0.5 + i as f64 * (0.25 / 0.7) / 10.0;
            let phase = 2.0 * PI * 0.7 * (t - 1.5);
            assert!((s.value(t) - a * phase.sin()).abs() < 1e-12);
            assert!(s.value(t) < 0.0 && s.value(t) > -a);
        }
    }

    #[test]
    fn signals_are_continuous_and_rates_match_finite_differences() {
        let signals = [
            Signal::fmvss126(0.3, 0.2),
            Signal::Step { start: 0.5, amplitude: -0.05, rise_time: 0.15 },
            Signal::Ramp { start: 0.2, rate: 0.01, max: Some(0.05) },
            Signal::Sine { start: 0.1, amplitude: 0.03, frequency: 1.3, cycles: Some(2.0) },
            Signal::SweptSine { start: 0.0, amplitude: 0.02, f_start: 0.2, f_end: 3.0, duration: 4.0 },
            Signal::Table { times: vec![0.0, 1.0, 2.5], values: vec![0.0, 0.1, -0.2] },
        ];
        let h = 1e-6;
        for s in &signals {
            s.validate().unwrap();
            for i in 1..600 {
                let t = i as f64 * 0.00731;
                let fd = (s.value(t + h) - s.value(t - h)) / (2.0 * h);
                let (_, rate) = s.eval(t);
                // Away from kinks the analytic rate equals the central difference.
                if (s.value(t + 1e-4) - 2.0 * s.value(t) + s.value(t - 1e-4)).abs() < 1e-9 {
                    assert!((fd - rate).abs() < 1e-5 * (1.0 + rate.abs()), "{s:?} at {t}: {fd} vs {rate}");
                }
                assert!((s.value(t + 1e-9) - s.value(t)).abs() < 1e-6, "{s:?} jumps at {t}");
            }
        }
    }

    #[test]
    fn swept_sine_instantaneous_frequency_rises_linearly() {
        let s = Signal::SweptSine { start: 0.0, amplitude: 1.0, f_start: 1.0, f_end: 3.0, duration: 2.0 };
        // Zero crossings of sin(phase) happen at phase = kπ: phase(2 s) = 2π(2 + 2) = 8π, 8 half-waves.
        let n = (1..2000)
            .filter(|i| {
                let (a, b) = (s.value(*i as f64 * 1e-3), s.value((*i + 1) as f64 * 1e-3));
                a * b < 0.0
            })
            .count();
        assert_eq!(n, 7);
    }

    #[test]
    fn bad_tables_are_rejected() {
        assert!(Signal::Table { times: vec![0.0, 0.0], values: vec![1.0, 2.0] }.validate().is_err());
        assert!(Signal::Table { times: vec![0.0], values: vec![] }.validate().is_err());
    }
}
