//! The simulation panel's run (`/api/simulate`): a preset vehicle, a model and one of a few
//! maneuvers, with the speed, the maneuver's size, the duration, the step and any vehicle
//! parameter taken from the query; run by the library (`vdyn::sim`) exactly as `vdyn simulate`
//! runs the scenario file the answer carries, and drawn by vdyn-viz's player and plots.
//!
//! A request cannot make the server work for long: the run is at most [`MAX_DURATION`] long and
//! [`MAX_STEPS`] integration steps, records at most about [`MAX_ROWS`] rows, and changes at most
//! [`MAX_PARAMETERS`] vehicle parameters; larger requests are refused with the reason.
//!
//! Axes as `vdyn simulate` (CommonRoad): x east, y north, yaw counter-clockwise, steer left
//! positive.

use crate::args::Edge;
use vdyn::models::ModelKind;
use vdyn::sim::job::{JobError, prepare, run_kind, run_warnings};
use vdyn::sim::{Scenario, SimError};
use vdyn::units::Dimension;
use vdyn_viz::{ImageFormat, PlayerOptions, PlotOptions, Trajectory, VehicleShape};

/// The longest run served [s].
pub const MAX_DURATION: f64 = 60.0;

/// The most integration steps of one run (duration / step).
pub const MAX_STEPS: f64 = 60_000.0;

/// About the most rows recorded: longer runs record every n-th step.
pub const MAX_ROWS: usize = 6_000;

/// The most vehicle parameters one request changes.
pub const MAX_PARAMETERS: usize = 8;

/// The step when none is given [s].
const DEFAULT_STEP: f64 = 1e-3;

/// One maneuver of the panel: its name, what it does, its default speed [m/s] and duration [s],
/// and the one size it takes (key, dimension, default SI value), if any.
pub struct Maneuver {
    /// The name in the query (`maneuver=step-steer`).
    pub name: &'static str,
    /// What it does, in a line.
    pub description: &'static str,
    /// Initial speed when `speed` is not given [m/s].
    pub speed: f64,
    /// Duration when `duration` is not given [s].
    pub duration: f64,
    /// The size it takes: its key, its dimension and its default (SI).
    pub size: Option<(&'static str, Dimension, f64)>,
}

/// The maneuvers served.
pub const MANEUVERS: &[Maneuver] = &[
    Maneuver {
        name: "step-steer",
        description: "ISO 7401 step steer: road-wheel angle `steer` from 0.5 s, rising in 0.1 s",
        speed: 80.0 / 3.6,
        duration: 4.0,
        size: Some(("steer", Dimension::Angle, 2.0 * std::f64::consts::PI / 180.0)),
    },
    Maneuver {
        name: "sine-with-dwell",
        description: "FMVSS 126 sine with dwell: 0.7 Hz, 500 ms dwell, road-wheel amplitude `steer`, from 0.5 s",
        speed: 80.0 / 3.6,
        duration: 4.0,
        size: Some(("steer", Dimension::Angle, 5.0 * std::f64::consts::PI / 180.0)),
    },
    Maneuver {
        name: "lane-change",
        description: "ISO 3888-2 double lane change, driven by the path-following driver at `speed`",
        speed: 60.0 / 3.6,
        duration: 5.0,
        size: None,
    },
    Maneuver {
        name: "circle",
        description: "steady-state circle of `radius`, turning left, driven at `speed`",
        speed: 40.0 / 3.6,
        duration: 20.0,
        size: Some(("radius", Dimension::Length, 40.0)),
    },
    Maneuver {
        name: "braking",
        description: "straight-line braking at a constant demand `decel`, to a standstill",
        speed: 100.0 / 3.6,
        duration: 6.0,
        size: Some(("decel", Dimension::Acceleration, 8.0)),
    },
];

/// The keys `/api/simulate` takes besides its maneuver's size and `vehicle.<parameter>`.
const KEYS: &[&str] = &["vehicle", "model", "maneuver", "speed", "duration", "step"];

/// The answer of `/api/simulate`: `{"summary", "scenario", "vehicle_file", "rows", "player",
/// "plot"}` (see the module docs of `explore`), or the one-line error.
pub fn simulate(query: &[(String, String)]) -> Result<String, String> {
    let edge = Edge { ctx: vdyn::UnitContext::default() };
    let value = |key: &str| query.iter().rev().find(|(k, _)| k == key).map(|(_, v)| v.as_str());
    let maneuver_name = value("maneuver").unwrap_or("step-steer");
    let maneuver = MANEUVERS.iter().find(|m| m.name == maneuver_name).ok_or_else(|| {
        format!(
            "maneuver: `{}` is not one of {}",
            maneuver_name.escape_debug(),
            MANEUVERS.iter().map(|m| m.name).collect::<Vec<_>>().join(", ")
        )
    })?;
    let mut parameters = Vec::new();
    for (i, (key, text)) in query.iter().enumerate() {
        if query[..i].iter().any(|(k, _)| k == key) {
            return Err(format!("`{}` is given more than once", key.escape_debug()));
        }
        if let Some(path) = key.strip_prefix("vehicle.") {
            parameters.push((path, text.as_str()));
        } else if !KEYS.contains(&key.as_str()) && maneuver.size.is_none_or(|(k, _, _)| k != key) {
            let size = maneuver.size.map(|(k, _, _)| format!("{k}, ")).unwrap_or_default();
            return Err(format!(
                "`{}` is not an input of the {} simulation; expected {size}{}, or vehicle.<parameter>",
                key.escape_debug(),
                maneuver.name,
                KEYS.join(", ")
            ));
        }
    }
    if parameters.len() > MAX_PARAMETERS {
        return Err(format!(
            "{} vehicle parameters changed at once; the explorer changes at most {MAX_PARAMETERS}",
            parameters.len()
        ));
    }
    let quantity = |key: &str, dim: Dimension, default: f64, positive: bool| -> Result<f64, String> {
        let Some(text) = value(key) else { return Ok(default) };
        let v = if positive { edge.positive(key, text, dim) } else { edge.quantity(key, text, dim) };
        v.map_err(|e| format!("{e:#}"))
    };
    let preset = value("vehicle").unwrap_or("bmw-320i");
    let mut vehicle = super::preset(preset)?;
    for (path, text) in &parameters {
        vehicle = vehicle.with_parameter_text(path, text, &edge.ctx).map_err(|e| {
            // Named by the query's key; the library's own naming of it left out where it leads.
            let message = e.to_string().replace('\n', " ");
            let named = format!("vehicle `{}`, parameter `{path}`: ", vehicle.name);
            format!("vehicle.{path}: {}", message.strip_prefix(&named).unwrap_or(&message))
        })?;
    }
    let model = value("model").unwrap_or("st");
    let kind = ModelKind::from_name(model).map_err(|e| format!("model: {e}"))?;
    let speed = quantity("speed", Dimension::Velocity, maneuver.speed, false)?;
    let duration = quantity("duration", Dimension::Time, maneuver.duration, true)?;
    let step = quantity("step", Dimension::Time, DEFAULT_STEP, true)?;
    if duration > MAX_DURATION {
        return Err(format!(
            "duration: {duration} s is longer than the explorer runs (at most {MAX_DURATION} s); \
             longer runs go to vdyn simulate"
        ));
    }
    let steps = duration / step;
    if steps > MAX_STEPS {
        return Err(format!(
            "step: {step} s over {duration} s is {steps:.0} steps; the explorer runs at most \
             {MAX_STEPS} (a longer step or a shorter run; longer runs go to vdyn simulate)"
        ));
    }
    let size = match maneuver.size {
        Some((key, dim, default)) => Some(quantity(key, dim, default, key != "steer")?),
        None => None,
    };
    let record_every = (steps / MAX_ROWS as f64).ceil().max(1.0);
    let scenario_text = scenario_toml(
        maneuver,
        kind,
        if parameters.is_empty() { preset } else { "vehicle.toml" },
        [speed, duration, step, record_every],
        size,
    )?;
    let scenario = Scenario::from_toml(&scenario_text, "the simulation", &edge.ctx)
        .map_err(|e| e.to_string())?
        .unlocated();
    let p = prepare(&scenario, &vehicle, "the simulation").map_err(|e| e.to_string())?;
    let mut rec = match run_kind(p.kind, &vehicle, &p.initial, &p.spec, edge.ctx.gravity) {
        Ok(rec) => rec,
        Err(JobError::Sim(e @ SimError::Unstable(_))) => return Err(format!("step: {e}")),
        Err(e) => return Err(e.to_string().replace('\n', " ")),
    };
    let warnings = run_warnings(p.kind, &vehicle, &p.spec, &rec);
    rec.summary.warnings.extend(warnings);
    crate::finite::ensure_finite(&rec.summary).map_err(|e| format!("{e:#}"))?;
    let run = vdyn_viz::Run::from_rows("the simulated run", &rec.columns, &rec.units, &rec.rows)
        .map_err(|e| e.to_string())?;
    let course = rec.course.as_ref().map(vdyn_viz::Course::from);
    // The page and the plot `vdyn simulate --animate` and `vdyn plot` draw of this run.
    let title = format!("vdyn simulate: model {} on {}", rec.summary.model, vehicle.name);
    let traj = Trajectory::from_run(&run).map_err(|e| e.to_string())?;
    let shape = VehicleShape::from_vehicle(&vehicle, traj.hitch.is_some());
    let options = PlayerOptions { title: title.clone(), fps: 50.0, gravity: edge.ctx.gravity };
    let player =
        vdyn_viz::render_player(&traj, &shape, course.as_ref(), &options).map_err(|e| e.to_string())?;
    let plot_options = PlotOptions { width: 1000, height: 760, columns: Vec::new(), title };
    let plot = vdyn_viz::render_plot(&run, course.as_ref(), &plot_options, ImageFormat::Svg)
        .map_err(|e| e.to_string())?;
    let answer = serde_json::json!({
        "summary": rec.summary,
        "scenario": scenario_text,
        "vehicle_file": (!parameters.is_empty()).then(|| vehicle.to_toml()),
        "rows": rec.rows.len(),
        "player": player,
        "plot": String::from_utf8_lossy(&plot),
    });
    Ok(format!("{answer}\n"))
}

/// The scenario file of the run, for `vdyn simulate FILE` (numbers in SI).
fn scenario_toml(
    maneuver: &Maneuver,
    kind: ModelKind,
    vehicle: &str,
    [speed, duration, step, record_every]: [f64; 4],
    size: Option<f64>,
) -> Result<String, String> {
    use toml::{Table, Value};
    let table = |pairs: &[(&str, Value)]| {
        Value::Table(pairs.iter().map(|(k, v)| ((*k).to_string(), v.clone())).collect::<Table>())
    };
    let (f, s) = (Value::Float, |t: &str| Value::String(t.to_string()));
    let size = size.unwrap_or_default();
    let mut root = Table::new();
    root.insert("description".into(), s(&format!("vdyn explore: {}", maneuver.description)));
    root.insert("vehicle".into(), s(vehicle));
    root.insert("model".into(), s(kind.name()));
    root.insert("duration".into(), f(duration));
    root.insert("integrator".into(), table(&[("method", s("rk4")), ("step", f(step))]));
    // At most a few thousand rows (a whole number, exactly representable).
    root.insert("record".into(), table(&[("every", Value::Integer(record_every as i64))]));
    let mut initial = vec![("v", f(speed))];
    match maneuver.name {
        "step-steer" => {
            root.insert(
                "steering".into(),
                table(&[
                    ("maneuver", s("step")),
                    ("source", s("road-wheel")),
                    ("amplitude", f(size)),
                    ("start", f(0.5)),
                    ("rise_time", f(0.1)),
                ]),
            );
        }
        "sine-with-dwell" => {
            root.insert(
                "steering".into(),
                table(&[
                    ("maneuver", s("sine-with-dwell")),
                    ("source", s("road-wheel")),
                    ("amplitude", f(size)),
                    ("frequency", f(0.7)),
                    ("dwell", f(0.5)),
                    ("start", f(0.5)),
                ]),
            );
        }
        "lane-change" => {
            initial.push(("x", f(-10.0)));
            root.insert("driver".into(), table(&[("speed", f(speed))]));
            root.insert("course".into(), table(&[("type", s("iso3888-2")), ("run_out", f(40.0))]));
        }
        "circle" => {
            root.insert("driver".into(), table(&[("speed", f(speed))]));
            root.insert(
                "course".into(),
                table(&[("type", s("circle")), ("radius", f(size)), ("direction", s("left"))]),
            );
        }
        "braking" => {
            root.insert("longitudinal".into(), table(&[("maneuver", s("constant")), ("value", f(-size))]));
        }
        other => return Err(format!("maneuver: `{other}` has no scenario")),
    }
    root.insert("initial".into(), table(&initial));
    toml::to_string(&root).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use vdyn::Vehicle;

    fn q(pairs: &[(&str, &str)]) -> Vec<(String, String)> {
        pairs.iter().map(|(k, v)| ((*k).to_string(), (*v).to_string())).collect()
    }

    #[test]
    fn explore_simulation_refuses_absurd_sizes_before_running() {
        let e = simulate(&q(&[("duration", "1h")])).unwrap_err();
        assert!(e.starts_with("duration: 3600 s is longer") && e.contains("60 s"), "{e}");
        let e = simulate(&q(&[("duration", "10s"), ("step", "0.001ms")])).unwrap_err();
        assert!(e.starts_with("step: ") && e.contains("10000000 steps"), "{e}");
        let many: Vec<(String, String)> =
            (0..9).map(|i| (format!("vehicle.p{i}"), "1".to_string())).collect();
        assert!(simulate(&many).unwrap_err().contains("at most 8"));
        let e = simulate(&q(&[("step", "-1ms")])).unwrap_err();
        assert!(e.starts_with("step:") && e.contains("-1ms"), "{e}");
    }

    #[test]
    fn explore_simulation_names_the_key_of_a_bad_value() {
        let e = simulate(&q(&[("maneuver", "loop")])).unwrap_err();
        assert!(e.starts_with("maneuver: `loop` is not one of step-steer"), "{e}");
        let e = simulate(&q(&[("model", "tank")])).unwrap_err();
        assert!(e.starts_with("model: ") && e.contains("tank"), "{e}");
        let e = simulate(&q(&[("speed", "fast")])).unwrap_err();
        assert!(e.starts_with("speed: ") && e.contains("fast"), "{e}");
        let e = simulate(&q(&[("maneuver", "lane-change"), ("steer", "2deg")])).unwrap_err();
        assert!(e.contains("`steer` is not an input of the lane-change simulation"), "{e}");
        let e = simulate(&q(&[("vehicle.mas", "1500kg")])).unwrap_err();
        assert!(e.starts_with("vehicle.mas: no parameter `mas`") && e.contains("`mass`"), "{e}");
        let e = simulate(&q(&[("vehicle.mass", "")])).unwrap_err();
        assert!(e.starts_with("vehicle.mass: empty value, expected a mass"), "{e}");
        let e = simulate(&q(&[("speed", "10m/s"), ("speed", "20m/s")])).unwrap_err();
        assert_eq!(e, "`speed` is given more than once");
        let e = simulate(&q(&[("vehicle", "/etc/passwd")])).unwrap_err();
        assert!(e.starts_with("vehicle: `/etc/passwd` is not a preset"), "{e}");
    }

    #[test]
    fn explore_simulation_scenarios_parse_for_every_maneuver() {
        for m in MANEUVERS {
            let text =
                scenario_toml(m, ModelKind::St, "bmw-320i", [20.0, 2.0, 1e-3, 1.0], Some(0.03)).unwrap();
            let s = Scenario::from_toml(&text, "t", &vdyn::UnitContext::default()).unwrap();
            let v = Vehicle::preset("bmw-320i").unwrap();
            prepare(&s, &v, "t").unwrap_or_else(|e| panic!("{}: {e}\n{text}", m.name));
        }
    }
}
