//! The powertrain: engine full-load torque curve, gearbox, final drive, driveline efficiency,
//! rotating inertias and the drive layout (Gillespie ch. 2, "Power-limited acceleration").
//!
//! Speeds are angular velocities [rad/s] inside (`"6000 rpm"` in files); torques [N·m]. A gear
//! ratio N is input speed over output speed (> 1 is a reduction). The overall ratio in gear k is
//! N_tf = N_k·N_f, and the engine turns at ω_e = N_tf·V/r for a road speed V on wheels of
//! rolling radius r (no tire slip).
//!
//! # Effective mass (Gillespie eq. 2-9 to 2-11)
//!
//! With the engine driving through gear k, the tractive force at the ground is
//!
//! ```text
//! F_x = T_e N_tf η_tf / r − [(I_e + I_t) N_tf² + I_d N_f² + I_w] a / r²
//! ```
//!
//! so the equation of motion reads (M + M_r) a = T_e N_tf η_tf / r − road loads, with the
//! "equivalent mass of the rotating components" M_r = [(I_e + I_t) N_tf² + I_d N_f² + I_w]/r².
//! I_e is the engine (crank, flywheel, clutch), I_t the gearbox referred to its input shaft (one
//! value per gear), I_d the driveshaft (turning at N_f times the wheel speed) and I_w all wheels,
//! tires, brake discs and axle shafts together. The efficiency multiplies the engine torque only,
//! as in Gillespie: the driveline loss is (1 − η) T_e ω_e.

use super::PerformanceError;
use crate::quantity_serde as q;
use serde::{Deserialize, Deserializer, Serialize};

/// Which axles are driven.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "layout")]
pub enum DriveLayout {
    /// Front-wheel drive.
    Fwd,
    /// Rear-wheel drive.
    Rwd,
    /// All-wheel drive. `front_share`: the fixed share of the tractive force on the front axle
    /// (a centre differential's torque split, 0–1); `None` for a drive that always uses the
    /// grip of both axles fully (the lecture's all-wheel-drive limit a/g = μ cos θ − sin θ).
    Awd {
        /// Front share of the tractive force [-], or `None` for the ideal distribution.
        front_share: Option<f64>,
    },
}

impl DriveLayout {
    /// The layout's name as written in files and on the command line (`fwd`, `rwd`, `awd`).
    pub fn name(self) -> &'static str {
        match self {
            DriveLayout::Fwd => "fwd",
            DriveLayout::Rwd => "rwd",
            DriveLayout::Awd { .. } => "awd",
        }
    }

    /// Parses `fwd`, `rwd` or `awd` (with the optional split for `awd`).
    pub fn parse(name: &str, awd_front_share: Option<f64>) -> Result<DriveLayout, PerformanceError> {
        let layout = match name.trim().to_ascii_lowercase().as_str() {
            "fwd" | "front" => DriveLayout::Fwd,
            "rwd" | "rear" => DriveLayout::Rwd,
            "awd" | "4wd" | "all" => DriveLayout::Awd { front_share: awd_front_share },
            _ => {
                return Err(PerformanceError::Invalid {
                    key: "powertrain.drive",
                    value: f64::NAN,
                    expected: "`fwd`, `rwd` or `awd`",
                });
            }
        };
        if let Some(s) = awd_front_share {
            if !matches!(layout, DriveLayout::Awd { .. }) {
                return Err(PerformanceError::Invalid {
                    key: "powertrain.awd_front_share",
                    value: s,
                    expected: "no split unless drive = \"awd\"",
                });
            }
            if !(s.is_finite() && (0.0..=1.0).contains(&s)) {
                return Err(PerformanceError::Invalid {
                    key: "powertrain.awd_front_share",
                    value: s,
                    expected: "a share between 0 and 1",
                });
            }
        }
        Ok(layout)
    }
}

impl std::fmt::Display for DriveLayout {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for DriveLayout {
    type Err = PerformanceError;
    /// `fwd`, `rwd` or `awd` (all-wheel drive with the ideal distribution; a fixed split is
    /// [`DriveLayout::parse`]'s second argument).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        DriveLayout::parse(s, None)
    }
}

/// One point of the full-load torque curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TorquePoint {
    /// Engine speed [rad/s].
    #[serde(deserialize_with = "q::angular_velocity")]
    pub speed: f64,
    /// Full-load engine torque at that speed [N·m].
    #[serde(deserialize_with = "q::torque")]
    pub torque: f64,
}

/// When to change up a gear in an acceleration run. Serialised as the text a file uses
/// (`"max-power"`, `"rev-limit"`, `"733.0 rad/s"`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ShiftPolicy {
    /// At the engine speed of maximum power.
    MaxPower,
    /// At the engine's maximum speed.
    RevLimit,
    /// At this engine speed [rad/s].
    EngineSpeed(f64),
}

impl ShiftPolicy {
    /// The policy as written in a file: `max-power`, `rev-limit` or an engine speed.
    pub fn describe(self) -> String {
        match self {
            ShiftPolicy::MaxPower => "max-power".into(),
            ShiftPolicy::RevLimit => "rev-limit".into(),
            ShiftPolicy::EngineSpeed(w) => format!("{w} rad/s"),
        }
    }
}

impl Serialize for ShiftPolicy {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.describe())
    }
}

/// A shift policy that is neither a name nor an engine speed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}; or `max-power` (shift at the speed of maximum power) or `rev-limit`")]
pub struct ShiftPolicyError(pub crate::units::UnitError);

impl std::fmt::Display for ShiftPolicy {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.describe())
    }
}

impl std::str::FromStr for ShiftPolicy {
    type Err = ShiftPolicyError;
    /// `max-power`, `rev-limit`, or an engine speed with its unit (`6500rpm`, `680 rad/s`).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim() {
            "max-power" => Ok(ShiftPolicy::MaxPower),
            "rev-limit" => Ok(ShiftPolicy::RevLimit),
            other => crate::units::parse_quantity(
                other,
                crate::units::Dimension::AngularVelocity,
                &crate::units::UnitContext::default(),
            )
            .map(ShiftPolicy::EngineSpeed)
            .map_err(ShiftPolicyError),
        }
    }
}

fn shift_policy<'de, D: Deserializer<'de>>(d: D) -> Result<Option<ShiftPolicy>, D::Error> {
    #[derive(Deserialize)]
    #[serde(untagged)]
    enum Raw {
        Float(f64),
        Int(i64),
        Text(String),
    }
    let policy = match Raw::deserialize(d)? {
        Raw::Float(x) => ShiftPolicy::EngineSpeed(x),
        Raw::Int(i) => ShiftPolicy::EngineSpeed(i as f64),
        Raw::Text(t) => t.parse().map_err(serde::de::Error::custom)?,
    };
    Ok(Some(policy))
}

/// The `[powertrain]` section of a vehicle file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PowertrainSpec {
    /// Driven axles: `fwd`, `rwd` or `awd`.
    pub drive: String,
    /// For `awd`: the front axle's share of the tractive force [-]; absent: both axles use their
    /// grip fully (ideal distribution).
    #[serde(default, deserialize_with = "q::opt_dimensionless", skip_serializing_if = "Option::is_none")]
    pub awd_front_share: Option<f64>,
    /// Full-load torque curve: engine speed → torque, interpolated linearly, at least two points
    /// in increasing speed.
    pub torque_curve: Vec<TorquePoint>,
    /// Idle speed [rad/s]: the lowest engine speed in gear.
    #[serde(deserialize_with = "q::angular_velocity")]
    pub engine_idle_speed: f64,
    /// Maximum engine speed (rev limit) [rad/s]; no torque above it.
    #[serde(deserialize_with = "q::angular_velocity")]
    pub engine_max_speed: f64,
    /// Engine speed held while the clutch slips at launch [rad/s]. Absent: the speed of maximum
    /// torque.
    #[serde(default, deserialize_with = "q::opt_angular_velocity", skip_serializing_if = "Option::is_none")]
    pub launch_speed: Option<f64>,
    /// When to change up: `"max-power"` (default), `"rev-limit"` or an engine speed.
    #[serde(default, deserialize_with = "shift_policy", skip_serializing_if = "Option::is_none")]
    pub shift_speed: Option<ShiftPolicy>,
    /// Time without drive torque for each upshift [s]. Absent: 0.3 s.
    #[serde(default, deserialize_with = "q::opt_time", skip_serializing_if = "Option::is_none")]
    pub shift_time: Option<f64>,
    /// Gearbox ratios, first gear first [-].
    pub gear_ratios: Vec<f64>,
    /// Final-drive (axle) ratio [-].
    #[serde(deserialize_with = "q::dimensionless")]
    pub final_drive: f64,
    /// Driveline efficiency, engine to wheels [-] (`85 %` or 0.85).
    #[serde(deserialize_with = "q::dimensionless")]
    pub driveline_efficiency: f64,
    /// Engine rotating inertia: crank, flywheel, clutch [kg·m²]. Absent: 0.
    #[serde(default, deserialize_with = "q::opt_inertia", skip_serializing_if = "Option::is_none")]
    pub engine_inertia: Option<f64>,
    /// Gearbox inertia referred to its input shaft, one per gear [kg·m²]. Absent: 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gearbox_inertias: Option<Vec<f64>>,
    /// Driveshaft (propeller shaft) inertia, turning at N_f times the wheel speed [kg·m²].
    /// Absent: 0.
    #[serde(default, deserialize_with = "q::opt_inertia", skip_serializing_if = "Option::is_none")]
    pub driveshaft_inertia: Option<f64>,
    /// All wheels, tires, discs and axle shafts together, about their spin axes [kg·m²]. Absent: 0.
    #[serde(default, deserialize_with = "q::opt_inertia", skip_serializing_if = "Option::is_none")]
    pub wheel_inertia: Option<f64>,
}

/// A validated powertrain, SI throughout.
#[derive(Debug, Clone, PartialEq)]
pub struct Powertrain {
    /// Driven axles.
    pub drive: DriveLayout,
    /// Torque curve speeds [rad/s], increasing.
    pub curve_speeds: Vec<f64>,
    /// Torque curve torques [N·m].
    pub curve_torques: Vec<f64>,
    /// Idle speed [rad/s].
    pub idle_speed: f64,
    /// Rev limit [rad/s].
    pub max_speed: f64,
    /// Clutch-slip launch speed [rad/s].
    pub launch_speed: f64,
    /// Upshift policy.
    pub shift: ShiftPolicy,
    /// Torque-free time per upshift [s].
    pub shift_time: f64,
    /// Gear ratios [-].
    pub gear_ratios: Vec<f64>,
    /// Final drive ratio [-].
    pub final_drive: f64,
    /// Driveline efficiency [-].
    pub efficiency: f64,
    /// Engine inertia [kg·m²].
    pub engine_inertia: f64,
    /// Gearbox inertia per gear, at the input shaft [kg·m²].
    pub gearbox_inertias: Vec<f64>,
    /// Driveshaft inertia [kg·m²].
    pub driveshaft_inertia: f64,
    /// All wheels' inertia [kg·m²].
    pub wheel_inertia: f64,
}

impl PowertrainSpec {
    /// Checks the section and builds the [`Powertrain`]; errors name the key.
    pub fn build(&self) -> Result<Powertrain, PerformanceError> {
        let invalid = |key: &'static str, value: f64, expected: &'static str| PerformanceError::Invalid {
            key,
            value,
            expected,
        };
        let drive = DriveLayout::parse(&self.drive, self.awd_front_share)?;
        if self.torque_curve.len() < 2 {
            return Err(invalid(
                "powertrain.torque_curve",
                self.torque_curve.len() as f64,
                "at least two points { speed = ..., torque = ... }",
            ));
        }
        let mut last = f64::NEG_INFINITY;
        for p in &self.torque_curve {
            if !(p.speed.is_finite() && p.speed >= 0.0 && p.speed > last) {
                return Err(invalid(
                    "powertrain.torque_curve.speed",
                    p.speed,
                    "speeds ≥ 0 in strictly increasing order",
                ));
            }
            if !(p.torque.is_finite() && p.torque >= 0.0) {
                return Err(invalid("powertrain.torque_curve.torque", p.torque, "a full-load torque ≥ 0"));
            }
            last = p.speed;
        }
        let first_speed = self.torque_curve.first().map_or(0.0, |p| p.speed);
        let idle = self.engine_idle_speed;
        if !(idle.is_finite() && idle > 0.0 && idle >= first_speed) {
            return Err(invalid(
                "powertrain.engine_idle_speed",
                idle,
                "a speed > 0 within the torque curve (at or above its first point)",
            ));
        }
        let max = self.engine_max_speed;
        if !(max.is_finite() && max > idle && max <= last) {
            return Err(invalid(
                "powertrain.engine_max_speed",
                max,
                "a speed above the idle speed and within the torque curve (at or below its last point)",
            ));
        }
        if self.gear_ratios.is_empty() {
            return Err(invalid("powertrain.gear_ratios", 0.0, "at least one gear ratio"));
        }
        for &n in &self.gear_ratios {
            if !(n.is_finite() && n > 0.0) {
                return Err(invalid("powertrain.gear_ratios", n, "positive ratios"));
            }
        }
        for w in self.gear_ratios.windows(2) {
            if let [a, b] = w
                && b >= a
            {
                return Err(invalid(
                    "powertrain.gear_ratios",
                    *b,
                    "ratios decreasing from first gear to top gear",
                ));
            }
        }
        if !(self.final_drive.is_finite() && self.final_drive > 0.0) {
            return Err(invalid("powertrain.final_drive", self.final_drive, "a positive ratio"));
        }
        let eta = self.driveline_efficiency;
        if !(eta.is_finite() && eta > 0.0 && eta <= 1.0) {
            return Err(invalid("powertrain.driveline_efficiency", eta, "an efficiency in (0, 1]"));
        }
        let non_negative = |key: &'static str, v: Option<f64>| -> Result<f64, PerformanceError> {
            match v {
                None => Ok(0.0),
                Some(x) if x.is_finite() && x >= 0.0 => Ok(x),
                Some(x) => Err(invalid(key, x, "an inertia ≥ 0")),
            }
        };
        let engine_inertia = non_negative("powertrain.engine_inertia", self.engine_inertia)?;
        let driveshaft_inertia = non_negative("powertrain.driveshaft_inertia", self.driveshaft_inertia)?;
        let wheel_inertia = non_negative("powertrain.wheel_inertia", self.wheel_inertia)?;
        let gearbox_inertias = match &self.gearbox_inertias {
            None => vec![0.0; self.gear_ratios.len()],
            Some(list) => {
                if list.len() != self.gear_ratios.len() {
                    return Err(invalid(
                        "powertrain.gearbox_inertias",
                        list.len() as f64,
                        "one inertia per gear ratio",
                    ));
                }
                for &i in list {
                    non_negative("powertrain.gearbox_inertias", Some(i))?;
                }
                list.clone()
            }
        };
        let curve_speeds: Vec<f64> = self.torque_curve.iter().map(|p| p.speed).collect();
        let curve_torques: Vec<f64> = self.torque_curve.iter().map(|p| p.torque).collect();
        let mut pt = Powertrain {
            drive,
            curve_speeds,
            curve_torques,
            idle_speed: idle,
            max_speed: max,
            launch_speed: idle,
            shift: self.shift_speed.unwrap_or(ShiftPolicy::MaxPower),
            shift_time: 0.3,
            gear_ratios: self.gear_ratios.clone(),
            final_drive: self.final_drive,
            efficiency: eta,
            engine_inertia,
            gearbox_inertias,
            driveshaft_inertia,
            wheel_inertia,
        };
        pt.launch_speed = match self.launch_speed {
            None => pt.max_torque_speed(),
            Some(w) if w.is_finite() && w >= idle && w <= max => w,
            Some(w) => {
                return Err(invalid(
                    "powertrain.launch_speed",
                    w,
                    "an engine speed between the idle speed and the maximum speed",
                ));
            }
        };
        if let ShiftPolicy::EngineSpeed(w) = pt.shift
            && !(w.is_finite() && w > idle && w <= max)
        {
            return Err(invalid(
                "powertrain.shift_speed",
                w,
                "an engine speed above idle and at most the maximum speed, or `max-power` / `rev-limit`",
            ));
        }
        if let Some(t) = self.shift_time {
            if !(t.is_finite() && t >= 0.0) {
                return Err(invalid("powertrain.shift_time", t, "a time ≥ 0"));
            }
            pt.shift_time = t;
        }
        Ok(pt)
    }
}

impl Powertrain {
    /// Full-load engine torque at engine speed `omega` [N·m]: linear between the curve's points,
    /// the first point's torque below it, and zero above the rev limit (fuel cut).
    pub fn engine_torque(&self, omega: f64) -> f64 {
        if omega > self.max_speed {
            return 0.0;
        }
        let (s, t) = (&self.curve_speeds, &self.curve_torques);
        let n = s.len();
        let first = s.first().copied().unwrap_or(0.0);
        if omega <= first {
            return t.first().copied().unwrap_or(0.0);
        }
        // First index whose speed is ≥ omega (≥ 1 here).
        let i = s.partition_point(|&x| x < omega).clamp(1, n - 1);
        let (s0, s1, t0, t1) = (s[i - 1], s[i], t[i - 1], t[i]);
        t0 + (t1 - t0) * (omega - s0) / (s1 - s0)
    }

    /// Engine power at full load [W].
    pub fn engine_power(&self, omega: f64) -> f64 {
        self.engine_torque(omega) * omega
    }

    /// The engine speed of maximum torque within idle..max [rad/s].
    pub fn max_torque_speed(&self) -> f64 {
        self.argmax(|w| self.engine_torque(w))
    }

    /// The engine speed of maximum power within idle..max [rad/s] (the curve's points are the
    /// candidates, since power is piecewise quadratic: its maximum is at a point or where the
    /// derivative of T·ω vanishes inside a segment).
    pub fn max_power_speed(&self) -> f64 {
        self.argmax(|w| self.engine_power(w))
    }

    fn argmax(&self, f: impl Fn(f64) -> f64) -> f64 {
        let mut candidates: Vec<f64> = vec![self.idle_speed, self.max_speed];
        let (s, t) = (&self.curve_speeds, &self.curve_torques);
        for i in 1..s.len() {
            let (s0, s1, t0, t1) = (s[i - 1], s[i], t[i - 1], t[i]);
            candidates.push(s0);
            candidates.push(s1);
            // P = (t0 + k (w − s0)) w, dP/dw = t0 − k s0 + 2 k w = 0.
            let k = (t1 - t0) / (s1 - s0);
            if k < 0.0 {
                let w = (k * s0 - t0) / (2.0 * k);
                if w > s0 && w < s1 {
                    candidates.push(w);
                }
            }
        }
        let mut best = (self.idle_speed, f64::NEG_INFINITY);
        for w in candidates {
            if w >= self.idle_speed && w <= self.max_speed {
                let v = f(w);
                if v > best.1 {
                    best = (w, v);
                }
            }
        }
        best.0
    }

    /// The upshift engine speed [rad/s].
    pub fn shift_speed(&self) -> f64 {
        match self.shift {
            ShiftPolicy::MaxPower => self.max_power_speed(),
            ShiftPolicy::RevLimit => self.max_speed,
            ShiftPolicy::EngineSpeed(w) => w,
        }
    }

    /// Number of gears.
    pub fn gears(&self) -> usize {
        self.gear_ratios.len()
    }

    /// Overall ratio N_tf in gear `gear` (0-based) [-].
    pub fn overall_ratio(&self, gear: usize) -> f64 {
        self.gear_ratios.get(gear).copied().unwrap_or(f64::NAN) * self.final_drive
    }

    /// Equivalent mass of the rotating parts in gear `gear` (0-based) for wheels of radius
    /// `r` [kg] (Gillespie eq. 2-9): [(I_e + I_t) N_tf² + I_d N_f² + I_w]/r². With
    /// `clutch_slipping` the engine turns at its own speed and is left out.
    pub fn rotating_mass(&self, gear: usize, r: f64, clutch_slipping: bool) -> f64 {
        let n = self.overall_ratio(gear);
        let i_e = if clutch_slipping { 0.0 } else { self.engine_inertia };
        let i_t = self.gearbox_inertias.get(gear).copied().unwrap_or(0.0);
        ((i_e + i_t) * n * n
            + self.driveshaft_inertia * self.final_drive * self.final_drive
            + self.wheel_inertia)
            / (r * r)
    }

    /// Rotational kinetic energy of the driveline at road speed `v` in gear `gear` [J], from each
    /// part's own speed: ½ (I_e ω_e² + I_t ω_e² + I_d ω_d² + I_w ω_w²); the engine at
    /// `engine_speed` (its own speed while the clutch slips).
    pub fn rotational_energy(&self, gear: usize, r: f64, v: f64, engine_speed: f64) -> f64 {
        let w_wheel = v / r;
        let w_shaft = w_wheel * self.final_drive;
        let w_input = w_wheel * self.overall_ratio(gear);
        let i_t = self.gearbox_inertias.get(gear).copied().unwrap_or(0.0);
        0.5 * (self.engine_inertia * engine_speed * engine_speed
            + i_t * w_input * w_input
            + self.driveshaft_inertia * w_shaft * w_shaft
            + self.wheel_inertia * w_wheel * w_wheel)
    }

    /// Road-speed range of gear `gear` between idle and the rev limit [m/s].
    pub fn speed_range(&self, gear: usize, r: f64) -> (f64, f64) {
        let n = self.overall_ratio(gear);
        (self.idle_speed * r / n, self.max_speed * r / n)
    }

    /// Tractive force at the ground in steady motion (no acceleration) in gear `gear` at road
    /// speed `v`, full load [N]: T_e(N_tf V/r) N_tf η / r (Gillespie eq. 2-9 with a = 0). Below
    /// the gear's idle speed the engine is taken at idle speed with the clutch slipping.
    pub fn tractive_force(&self, gear: usize, r: f64, v: f64) -> f64 {
        let n = self.overall_ratio(gear);
        let omega = (n * v / r).max(self.idle_speed);
        self.engine_torque(omega) * n * self.efficiency / r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) fn spec() -> PowertrainSpec {
        let rpm = std::f64::consts::PI / 30.0;
        PowertrainSpec {
            drive: "rwd".into(),
            awd_front_share: None,
            torque_curve: vec![
                TorquePoint { speed: 1000.0 * rpm, torque: 150.0 },
                TorquePoint { speed: 4000.0 * rpm, torque: 200.0 },
                TorquePoint { speed: 7000.0 * rpm, torque: 160.0 },
            ],
            engine_idle_speed: 1000.0 * rpm,
            engine_max_speed: 7000.0 * rpm,
            launch_speed: None,
            shift_speed: None,
            shift_time: None,
            gear_ratios: vec![3.5, 2.1, 1.4, 1.0],
            final_drive: 4.0,
            driveline_efficiency: 0.9,
            engine_inertia: Some(0.2),
            gearbox_inertias: None,
            driveshaft_inertia: None,
            wheel_inertia: Some(4.0),
        }
    }

    #[test]
    fn torque_interpolates_and_cuts_off() {
        let p = spec().build().unwrap();
        let rpm = std::f64::consts::PI / 30.0;
        assert!((p.engine_torque(2500.0 * rpm) - 175.0).abs() < 1e-9);
        assert_eq!(p.engine_torque(7001.0 * rpm), 0.0);
        assert_eq!(p.engine_torque(500.0 * rpm), 150.0);
        assert!((p.max_torque_speed() - 4000.0 * rpm).abs() < 1e-9);
    }

    #[test]
    fn max_power_inside_a_falling_segment() {
        // Segment 4000..7000 rpm: T = 200 − (40/3000)(n − 4000) [n in rpm] ⇒ P ∝ T n peaks at
        // n = (200 + 4000·40/3000)/(2·40/3000) = 10 000 rpm, outside: the maximum is at 7000 rpm.
        let p = spec().build().unwrap();
        let rpm = std::f64::consts::PI / 30.0;
        assert!((p.max_power_speed() - 7000.0 * rpm).abs() < 1e-9);
        // A steeper fall: T from 200 at 4000 to 50 at 7000 rpm: k = −0.05 N·m/rpm,
        // n* = (200 + 0.05·4000)/(2·0.05) = 4000 rpm ... at the point itself; use 100 at 7000:
        // k = −1/30, n* = (200 + 4000/30)/(2/30) = 5000 rpm.
        let mut s = spec();
        s.torque_curve[2].torque = 100.0;
        let p = s.build().unwrap();
        assert!((p.max_power_speed() / rpm - 5000.0).abs() < 1e-6);
    }

    #[test]
    fn effective_mass_matches_gillespie() {
        let p = spec().build().unwrap();
        let r = 0.3;
        // Gear 1: N_tf = 14, (0.2·196 + 4)/0.09 = 480 kg.
        assert!((p.rotating_mass(0, r, false) - (0.2 * 196.0 + 4.0) / 0.09).abs() < 1e-9);
        assert!((p.rotating_mass(0, r, true) - 4.0 / 0.09).abs() < 1e-9);
        // ½ M_r V² equals the parts' own kinetic energy.
        let v = 12.0;
        let omega_e = 14.0 * v / r;
        let ke = p.rotational_energy(0, r, v, omega_e);
        assert!((ke - 0.5 * p.rotating_mass(0, r, false) * v * v).abs() < 1e-9 * ke);
    }

    #[test]
    fn bad_sections_name_their_key() {
        let mut s = spec();
        s.gear_ratios = vec![3.0, 3.2];
        assert!(s.build().unwrap_err().to_string().contains("powertrain.gear_ratios"));
        let mut s = spec();
        s.driveline_efficiency = 1.2;
        assert!(s.build().unwrap_err().to_string().contains("powertrain.driveline_efficiency"));
        let mut s = spec();
        s.drive = "6wd".into();
        assert!(s.build().unwrap_err().to_string().contains("powertrain.drive"));
        let mut s = spec();
        s.awd_front_share = Some(0.4);
        assert!(s.build().unwrap_err().to_string().contains("awd_front_share"));
        let mut s = spec();
        s.engine_max_speed = 800.0;
        assert!(s.build().unwrap_err().to_string().contains("engine_max_speed"));
        let mut s = spec();
        s.gearbox_inertias = Some(vec![0.01]);
        assert!(s.build().unwrap_err().to_string().contains("gearbox_inertias"));
    }
}
