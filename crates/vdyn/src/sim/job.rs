//! One run from a scenario, on any model, without I/O: the entry point that `vdyn simulate`, the
//! demo and parallel sweeps share.
//!
//! Axes are the models' (CommonRoad): x east, y north, yaw counter-clockwise, steer left positive.

use crate::Vehicle;
use crate::models::{ModelError, ModelKind, StateVector, VehicleModel};
use crate::sim::loads::WheelLoads;
use crate::sim::run::{Control, Recorded, Rows, RunSpec, SimError, Warning, simulate_keeping};
use crate::sim::scenario::{Initial, Scenario, ScenarioError};

/// Errors of a scenario run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum JobError {
    /// The scenario is invalid.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The model cannot be built or started.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The run failed.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// A vehicle parameter cannot be set (a sweep's `vehicle.<key>` variation).
    #[error(transparent)]
    Vehicle(#[from] crate::VehicleError),
}

/// The model's state from the initial condition: a full state vector (checked for length) or
/// CommonRoad's 7-value core state through the model's own initialisation.
pub fn initial_state<M: VehicleModel>(model: &M, initial: &Initial) -> Result<M::State, ModelError> {
    let info = model.info();
    match initial {
        Initial::State(v) => {
            if v.len() != M::State::LEN {
                return Err(ModelError::WrongLength {
                    model: info.name,
                    what: "state",
                    expected: M::State::LEN,
                    got: v.len(),
                    names: info.states.iter().map(|s| s.name).collect::<Vec<_>>().join(", "),
                });
            }
            let mut x = M::State::zeros();
            x.as_mut().copy_from_slice(v);
            Ok(x)
        }
        Initial::Core(core) => model.init(core).ok_or(ModelError::NoInit { model: info.name }),
    }
}

/// Runs `model` from `initial` as `spec` says (generic, monomorphised per model).
pub fn run_model<M: WheelLoads>(
    model: &M,
    initial: &Initial,
    spec: &RunSpec,
    gravity: f64,
) -> Result<Recorded, JobError> {
    run_model_keeping(model, initial, spec, gravity, Rows::All)
}

/// [`run_model`], keeping the rows `keep` says ([`simulate_keeping`]).
pub fn run_model_keeping<M: WheelLoads>(
    model: &M,
    initial: &Initial,
    spec: &RunSpec,
    gravity: f64,
    keep: Rows,
) -> Result<Recorded, JobError> {
    let x0 = initial_state(model, initial)?;
    Ok(simulate_keeping(model, x0, spec, gravity, keep)?)
}

/// Runs a model named by `kind` on `vehicle`, with the model options `spec.solver` names
/// (arithmetic, low speed, gear, grade).
pub fn run_kind(
    kind: ModelKind,
    vehicle: &Vehicle,
    initial: &Initial,
    spec: &RunSpec,
    gravity: f64,
) -> Result<Recorded, JobError> {
    run_kind_keeping(kind, vehicle, initial, spec, gravity, Rows::All)
}

/// [`run_kind`], keeping the rows `keep` says ([`simulate_keeping`]: with [`Rows::Last`] the
/// same summary and last row, no table).
pub fn run_kind_keeping(
    kind: ModelKind,
    vehicle: &Vehicle,
    initial: &Initial,
    spec: &RunSpec,
    gravity: f64,
    keep: Rows,
) -> Result<Recorded, JobError> {
    crate::with_model!(kind, vehicle, |mut model| {
        model.configure(&spec.solver.model_options());
        run_model_keeping(&model, initial, spec, gravity, keep)
    })?
}

/// [`run_kind_keeping`] with [`Rows::Last`] of each of `members` (a vehicle, initial state and
/// run each, or the error of making them), in order, on the lane engine at `level` where the
/// model has a lane form with its summary's channels (`st`, `ks`, `kst`, and `std` and `mb` with
/// CommonRoad's tire) and the run qualifies ([`crate::sim::simulate_lanes`]), else on the scalar
/// engine. The members of a call should share a model kind's code paths (a sweep's do); each
/// member's result is the same whatever the others are.
///
/// # Errors
///
/// Each member's own, as [`run_kind_keeping`] gives it.
pub fn run_kind_lanes<V: std::borrow::Borrow<Vehicle>>(
    kind: ModelKind,
    members: Vec<Result<(V, Initial, RunSpec), JobError>>,
    gravity: f64,
    level: crate::lane_engine::Level,
) -> Vec<Result<Recorded, JobError>> {
    use crate::lane_engine::{KsLanes, KstLanes, MbLanes, StLanes, StdLanes};
    use crate::models::kst::KinematicSingleTrackTrailer;
    use crate::models::std_drift::SingleTrackDrift;
    use crate::models::{WithTires, ks::KinematicSingleTrack, mb::MultiBody, st::SingleTrack};
    match kind {
        ModelKind::St => {
            lanes_of::<StLanes, V, 7, 2>(kind, members, |v| SingleTrack::new(v).map(Some), gravity, level)
        }
        ModelKind::Kst => lanes_of::<KstLanes, V, 6, 2>(
            kind,
            members,
            |v| KinematicSingleTrackTrailer::new(v).map(Some),
            gravity,
            level,
        ),
        ModelKind::Ks => lanes_of::<KsLanes, V, 5, 2>(
            kind,
            members,
            |v| KinematicSingleTrack::new(v).map(Some),
            gravity,
            level,
        ),
        // A vehicle with its own `[tires]` runs on the scalar engine.
        ModelKind::Std => lanes_of::<StdLanes, V, 9, 2>(
            kind,
            members,
            |v| SingleTrackDrift::build(v).map(WithTires::commonroad),
            gravity,
            level,
        ),
        ModelKind::Mb => lanes_of::<MbLanes, V, 29, 2>(
            kind,
            members,
            |v| MultiBody::build(v).map(WithTires::commonroad),
            gravity,
            level,
        ),
        _ => members
            .into_iter()
            .map(|m| {
                let (vehicle, initial, spec) = m?;
                run_kind_keeping(kind, vehicle.borrow(), &initial, &spec, gravity, Rows::Last)
            })
            .collect(),
    }
}

/// [`run_kind_lanes`] for a model with a lane form `L`, built by `build` (`None`: this
/// vehicle's model has no lane form, and the member runs on the scalar engine).
fn lanes_of<L, V, const NX: usize, const NU: usize>(
    kind: ModelKind,
    members: Vec<Result<(V, Initial, RunSpec), JobError>>,
    build: fn(&Vehicle) -> Result<Option<L::Scalar>, ModelError>,
    gravity: f64,
    level: crate::lane_engine::Level,
) -> Vec<Result<Recorded, JobError>>
where
    L: crate::lane_engine::LaneRecord<NX, NU>,
    L::Scalar: WheelLoads + Copy,
    V: std::borrow::Borrow<Vehicle>,
{
    use crate::sim::run::{LaneRun, simulate_lanes};
    // The members that have a model with a lane form and an initial state, as runs; the others
    // have their result already (their error, or their run on the scalar engine).
    let mut out: Vec<Option<Result<Recorded, JobError>>> = Vec::with_capacity(members.len());
    let mut runs = Vec::with_capacity(members.len());
    for m in members {
        let (vehicle, initial, spec) = match m {
            Ok(member) => member,
            Err(e) => {
                out.push(Some(Err(e)));
                continue;
            }
        };
        let vehicle = vehicle.borrow();
        let mut model = match build(vehicle) {
            Ok(Some(model)) => model,
            Ok(None) => {
                out.push(Some(run_kind_keeping(kind, vehicle, &initial, &spec, gravity, Rows::Last)));
                continue;
            }
            Err(e) => {
                out.push(Some(Err(e.into())));
                continue;
            }
        };
        model.configure(&spec.solver.model_options());
        match initial_state(&model, &initial) {
            Ok(x0) => {
                runs.push(LaneRun { model, x0, spec });
                out.push(None);
            }
            Err(e) => out.push(Some(Err(e.into()))),
        }
    }
    // The runs' results fill the members' empty places, in order (one result per run).
    let done = simulate_lanes::<L, NX, NU>(&runs, level, gravity);
    for (place, result) in out.iter_mut().filter(|o| o.is_none()).zip(done) {
        *place = Some(result.map_err(JobError::from));
    }
    out.into_iter().flatten().collect()
}

/// The warnings about a run that depend on the vehicle and the model kind, in this order:
/// constant inputs outside the vehicle's limits, which the CommonRoad models (`ks`, `kst`, `st`,
/// `std`, `mb`) clip inside their right-hand side ([`Warning::SteerRateClipped`],
/// [`Warning::AccelClipped`]); `mb` reversing under CommonRoad's low-speed formulation, where
/// CommonRoad does not define it ([`Warning::MbReversing`]). The engine's own warnings are in
/// the run's summary already.
///
/// ```
/// use vdyn::Vehicle;
/// use vdyn::models::ModelKind;
/// use vdyn::sim::{Control, RunSpec, SolverSettings, StopEvents, Warning};
/// use vdyn::sim::job::run_warnings;
/// use vdyn::sim::scenario::Initial;
/// let vehicle = Vehicle::preset("bmw-320i")?;
/// let spec = RunSpec {
///     solver: SolverSettings::default(),
///     duration: 0.1,
///     stop: StopEvents::default(),
///     control: Control::Raw(vec![1.0, 0.0]), // 1 rad/s: beyond the 0.4 rad/s steering-rate limit
///     footprint: None,
/// };
/// let run = vdyn::sim::job::run_kind(ModelKind::St, &vehicle, &Initial::Core([0.0; 7]), &spec, 9.81)?;
/// let w = run_warnings(ModelKind::St, &vehicle, &spec, &run);
/// assert!(matches!(w[..], [Warning::SteerRateClipped { value: 1.0, .. }]), "{w:?}");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn run_warnings(kind: ModelKind, vehicle: &Vehicle, spec: &RunSpec, run: &Recorded) -> Vec<Warning> {
    let mut out = Vec::new();
    let commonroad = matches!(
        kind,
        ModelKind::Ks | ModelKind::Kst | ModelKind::St | ModelKind::Stn | ModelKind::Std | ModelKind::Mb
    );
    if let (Control::Raw(u), true) = (&spec.control, commonroad)
        && let (Some(&rate), Some(&accel)) = (u.first(), u.get(1))
    {
        let s = &vehicle.steering;
        if !(s.min_rate..=s.max_rate).contains(&rate) {
            out.push(Warning::SteerRateClipped { value: rate, min: s.min_rate, max: s.max_rate });
        }
        let l = &vehicle.longitudinal;
        if accel.abs() > l.max_accel {
            out.push(Warning::AccelClipped { value: accel, max: l.max_accel, switch_speed: l.switch_speed });
        }
    }
    // An initial state beyond the vehicle's speed or steering range (rigid6 has no such limits).
    if kind != ModelKind::Rigid6
        && let (Some(first), Some(i_speed)) = (run.rows.first(), run.column("speed"))
    {
        let steer = run.column("steer_angle").and_then(|i| first.get(i).copied());
        let speed = first.get(i_speed).copied().unwrap_or(0.0);
        let notes = crate::models::constraints::InputLimits::of(vehicle).state_notes(speed, steer);
        out.extend(notes.into_iter().map(Warning::InitialState));
    }
    if kind == ModelKind::Mb
        && spec.solver.low_speed == crate::models::LowSpeed::CommonRoad
        && let Some(i) = run.column("speed")
        && run.rows.iter().any(|r| r.get(i).is_some_and(|v| *v < 0.0))
    {
        out.push(Warning::MbReversing);
    }
    out
}

/// A scenario ready to run: model kind, initial condition and run description.
#[derive(Debug, Clone, PartialEq)]
pub struct Prepared {
    /// The model.
    pub kind: ModelKind,
    /// The initial condition.
    pub initial: Initial,
    /// The run.
    pub spec: RunSpec,
}

/// Resolves a parsed scenario against its vehicle. With a course and no initial `y`/`yaw`, the
/// vehicle starts on the course's reference line, heading along it.
pub fn prepare(scenario: &Scenario, vehicle: &Vehicle, origin: &str) -> Result<Prepared, JobError> {
    let invalid = |key: &str, message: String| {
        scenario.locate(ScenarioError::Invalid {
            origin: origin.to_string(),
            at: None,
            key: key.to_string(),
            message,
        })
    };
    let kind = ModelKind::from_name(&scenario.model).map_err(|e| invalid("model", e.to_string()))?;
    let info = kind.info();
    let names =
        |signals: &[crate::models::Channel]| signals.iter().map(|s| s.name).collect::<Vec<_>>().join(", ");
    if let Some(u) = &scenario.inputs
        && u.len() != info.inputs.len()
    {
        return Err(invalid(
            "inputs",
            format!(
                "model `{}`: expects {} inputs ({}), got {}",
                info.name,
                info.inputs.len(),
                names(info.inputs),
                u.len()
            ),
        )
        .into());
    }
    if let Some(x) = &scenario.initial.state
        && x.len() != info.states.len()
    {
        return Err(invalid(
            "initial.state",
            format!(
                "model `{}`: has {} states ({}), got {}",
                info.name,
                info.states.len(),
                names(info.states),
                x.len()
            ),
        )
        .into());
    }
    let mut initial = scenario.initial(origin)?;
    let speed = match &initial {
        Initial::Core(c) => c[3],
        Initial::State(_) => 0.0,
    };
    let spec = scenario.run_spec(vehicle, speed, origin)?;
    if let (Control::Driver { course, .. }, Initial::Core(core)) = (&spec.control, &mut initial) {
        let i = &scenario.initial;
        if i.init.is_none() && i.y.is_none() && i.yaw.is_none() {
            let (p, heading) = course.start_pose(core[0]);
            core[1] = p[1];
            core[4] = heading;
        }
    }
    Ok(Prepared { kind, initial, spec })
}

/// Reads a scenario file, loads its vehicle (a path relative to the scenario file) and prepares
/// the run: everything a front end needs before [`run_kind`].
///
/// # Errors
///
/// [`JobError::Scenario`]: the file cannot be read or parsed (`file:line:column`), its vehicle
/// cannot be loaded, or a value is invalid (naming its key).
///
/// ```
/// use vdyn::UnitContext;
/// use vdyn::sim::job::{load_scenario, run_kind};
/// let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
///     .join("../../examples/scenarios/step-steer.toml");
/// let (vehicle, prepared) = load_scenario(&path, &UnitContext::default())?;
/// let run = run_kind(prepared.kind, &vehicle, &prepared.initial, &prepared.spec, 9.81)?;
/// assert!(run.summary.end_time_s > 0.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn load_scenario(
    path: &std::path::Path,
    units: &crate::UnitContext,
) -> Result<(Vehicle, Prepared), JobError> {
    let scenario = Scenario::load(path, units)?;
    let vehicle = scenario.load_vehicle()?;
    let prepared = prepare(&scenario, &vehicle, scenario.origin())?;
    Ok((vehicle, prepared))
}

/// Parses, prepares and runs a scenario in one call.
pub fn run_scenario(
    scenario: &Scenario,
    vehicle: &Vehicle,
    origin: &str,
    gravity: f64,
) -> Result<Recorded, JobError> {
    let p = prepare(scenario, vehicle, origin)?;
    run_kind(p.kind, vehicle, &p.initial, &p.spec, gravity)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::Arithmetic;
    use crate::models::mb::MultiBody;
    use crate::sim::run::{SolverSettings, StopEvents};

    #[test]
    fn run_kind_builds_the_model_in_the_arithmetic_the_solver_names() {
        // The same run of mb by kind and by a model built by hand in each arithmetic: by kind it
        // must be the hand-built model's run bit for bit, and the two arithmetics must differ in
        // rounding (else this test could not tell them apart).
        let vehicle = Vehicle::preset("bmw-320i").unwrap();
        let core = [0.0, 0.0, 0.02, 15.0, 0.0, 0.0, 0.0];
        let final_row = |arithmetic: Arithmetic| {
            let spec = RunSpec {
                solver: SolverSettings {
                    step: 0.001,
                    record_every: 1000,
                    arithmetic,
                    ..SolverSettings::default()
                },
                duration: 1.0,
                stop: StopEvents::default(),
                control: Control::Raw(vec![0.05, 0.5]),
                footprint: None,
            };
            let by_kind = run_kind(ModelKind::Mb, &vehicle, &Initial::Core(core), &spec, 9.81).unwrap();
            let model = MultiBody::new(&vehicle).unwrap().with_arithmetic(arithmetic);
            let by_hand = run_model(&model, &Initial::Core(core), &spec, 9.81).unwrap();
            assert_eq!(by_kind.rows, by_hand.rows, "{arithmetic:?}");
            by_kind.rows.last().unwrap().clone()
        };
        let (fast, parity) = (final_row(Arithmetic::Fast), final_row(Arithmetic::Parity));
        assert_ne!(fast, parity);
        for (a, b) in fast.iter().zip(&parity) {
            assert!((a - b).abs() <= 1e-9 * b.abs().max(1.0), "{a} vs {b}");
        }
    }
}
