//! The safe core of an FMU instance: the model on its vehicle, the state, the inputs, the time
//! and the integrator, with the operations FMI 2.0 asks for (set and get by value reference,
//! initialisation, `doStep` for Co-Simulation, states, derivatives and event indicators for
//! Model Exchange). The C entry points in `ffi.rs` only translate pointers to calls here.
//!
//! Co-Simulation steps with vdyn's own integrators ([`vdyn::integrate`]): the inputs set before
//! `doStep` are held over the communication step (zero-order hold), and the step from t to
//! t + H is one fixed step of H (or ⌈H / max_step⌉ equal steps), exactly what `vdyn simulate`
//! computes for the same held inputs; `dopri5` integrates the step with error control.

use crate::layout::{Checked, CsMethod, Layout, OUTPUTS, Role, output_value};
use vdyn::Vehicle;
use vdyn::integrate::{Dopri5, Dopri5Settings, FixedStep};
use vdyn::models::constraints::InputLimits;
use vdyn::models::{ModelInfo, ModelKind, ModelOptions, StandardOutputs, StateVector, VehicleModel};

/// A model with its concrete type erased, over slices (the FMU's states and inputs are vectors
/// whose lengths the layout fixes).
trait Plant: Send {
    fn info(&self) -> &'static ModelInfo;
    fn derivative(&self, x: &[f64], u: &[f64], out: &mut [f64]);
    fn outputs(&self, x: &[f64], u: &[f64]) -> StandardOutputs;
    fn init(&self, core: &[f64; 7]) -> Option<Vec<f64>>;
    fn fixed_step(&self, method: FixedStep, x: &mut [f64], u: &[f64], t: f64, h: f64);
    fn dopri5(
        &self,
        settings: Dopri5Settings,
        x: &mut [f64],
        u: &[f64],
        t0: f64,
        t1: f64,
    ) -> Result<(), String>;
}

struct Typed<M>(M);

fn array<S: StateVector>(values: &[f64]) -> S {
    let mut s = S::zeros();
    for (a, b) in s.as_mut().iter_mut().zip(values) {
        *a = *b;
    }
    s
}

fn copy_back<S: StateVector>(s: &S, out: &mut [f64]) {
    for (a, b) in out.iter_mut().zip(s.as_ref()) {
        *a = *b;
    }
}

impl<M: VehicleModel> Plant for Typed<M> {
    fn info(&self) -> &'static ModelInfo {
        self.0.info()
    }
    fn derivative(&self, x: &[f64], u: &[f64], out: &mut [f64]) {
        let f = self.0.derivative(&array(x), &array(u));
        copy_back(&f, out);
    }
    fn outputs(&self, x: &[f64], u: &[f64]) -> StandardOutputs {
        self.0.outputs(&array(x), &array(u))
    }
    fn init(&self, core: &[f64; 7]) -> Option<Vec<f64>> {
        self.0.init(core).map(|x| x.as_ref().to_vec())
    }
    fn fixed_step(&self, method: FixedStep, x: &mut [f64], u: &[f64], t: f64, h: f64) {
        let input: M::Input = array(u);
        let model = &self.0;
        // The model under inputs held over the step: `vdyn simulate`'s right-hand side of raw
        // inputs, so that one step here is one step there to the bit.
        let mut f = |_t: f64, y: &M::State| model.derivative(y, &input);
        let y1 = method.step(&mut f, t, &array::<M::State>(x), h);
        copy_back(&y1, x);
    }
    fn dopri5(
        &self,
        settings: Dopri5Settings,
        x: &mut [f64],
        u: &[f64],
        t0: f64,
        t1: f64,
    ) -> Result<(), String> {
        let input: M::Input = array(u);
        let model = &self.0;
        let mut f = |_t: f64, y: &M::State| model.derivative(y, &input);
        let mut d = Dopri5::new(&mut f, t0, array::<M::State>(x), settings).map_err(|e| e.to_string())?;
        let y1 = d.advance_to(&mut f, t1).map_err(|e| e.to_string())?;
        copy_back(&y1, x);
        Ok(())
    }
}

/// Which interface the instance was created for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    /// Model Exchange: the host integrates.
    ModelExchange,
    /// Co-Simulation: the FMU integrates with its own solver.
    CoSimulation,
}

/// The FMI 2.0 state machine's states that matter here.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// After instantiation: parameters, inputs and start values may be set.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    Initialization,
    /// Simulating: `doStep` (CS) or states and derivatives (ME).
    Running,
    /// After `fmi2Terminate`.
    Terminated,
}

/// An error of an FMU call: its message for the host's logger.
pub type Error = String;

/// One FMU instance (see the module docs).
pub struct Instance {
    checked: Checked,
    interface: Interface,
    base: Vehicle,
    layout: Layout,
    parameters: Vec<f64>,
    core: [f64; 7],
    plant: Option<Box<dyn Plant>>,
    limits: InputLimits,
    x: Vec<f64>,
    /// The state a step computes before it is accepted, and the derivatives read by value
    /// reference: allocated once, so that `doStep` and `fmi2GetReal` allocate nothing.
    scratch: Vec<f64>,
    u: Vec<f64>,
    t: f64,
    mode: Mode,
}

impl std::fmt::Debug for Instance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Instance")
            .field("model", &self.checked.kind)
            .field("vehicle", &self.base.name)
            .field("t", &self.t)
            .field("x", &self.x)
            .field("u", &self.u)
            .field("mode", &self.mode)
            .finish()
    }
}

impl Instance {
    /// A new instance of the configured model on `vehicle`.
    ///
    /// # Errors
    ///
    /// The model cannot be built on the vehicle (a missing parameter group, named).
    pub fn new(checked: Checked, vehicle: Vehicle, interface: Interface) -> Result<Instance, Error> {
        let layout = Layout::new(checked.kind, &vehicle)?;
        let parameters = layout.parameters.iter().map(|p| p.value).collect();
        let n = (layout.n_states, layout.n_inputs);
        let mut instance = Instance {
            limits: InputLimits::of(&vehicle),
            checked,
            interface,
            base: vehicle,
            layout,
            parameters,
            core: [0.0; 7],
            plant: None,
            x: vec![0.0; n.0],
            scratch: vec![0.0; n.0],
            u: vec![0.0; n.1],
            t: 0.0,
            mode: Mode::Instantiated,
        };
        instance.build()?;
        Ok(instance)
    }

    /// The layout of the variables.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// The model.
    pub fn kind(&self) -> ModelKind {
        self.checked.kind
    }

    /// The current mode.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// The current time [s].
    pub fn time(&self) -> f64 {
        self.t
    }

    /// The vehicle with the parameters as set, the model on it, and the initial state from the
    /// core state `init.*` (outside the running mode, where the states are calculated).
    fn build(&mut self) -> Result<(), Error> {
        let mut vehicle = self.base.clone();
        for (p, v) in self.layout.parameters.iter().zip(&self.parameters) {
            if p.value.to_bits() != v.to_bits() {
                vehicle = vehicle.with_parameter(&p.path, *v).map_err(|e| e.to_string())?;
            }
        }
        let options = ModelOptions {
            arithmetic: self.checked.arithmetic,
            low_speed: self.checked.low_speed,
            ..ModelOptions::default()
        };
        let plant = vdyn::with_model!(self.checked.kind, &vehicle, |mut model| {
            model.configure(&options);
            Box::new(Typed(model)) as Box<dyn Plant>
        })
        .map_err(|e| e.to_string())?;
        let x0 = plant.init(&self.core).ok_or_else(|| {
            format!("model `{}` has no initialisation from the core state init.*", plant.info().name)
        })?;
        self.limits = InputLimits::of(&vehicle);
        self.x = x0;
        self.plant = Some(plant);
        Ok(())
    }

    fn plant(&self) -> Result<&dyn Plant, Error> {
        self.plant.as_deref().ok_or_else(|| "the model is not built".to_string())
    }

    /// `fmi2SetupExperiment`: the start time.
    pub fn setup_experiment(&mut self, start: f64) -> Result<(), Error> {
        if self.mode != Mode::Instantiated {
            return Err("fmi2SetupExperiment is allowed only after instantiation".into());
        }
        if !start.is_finite() {
            return Err(format!("startTime = {start} is invalid: expected a finite time [s]"));
        }
        self.t = start;
        Ok(())
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization(&mut self) -> Result<(), Error> {
        if self.mode != Mode::Instantiated {
            return Err("fmi2EnterInitializationMode is allowed only after instantiation".into());
        }
        self.mode = Mode::Initialization;
        Ok(())
    }

    /// `fmi2ExitInitializationMode`: the vehicle and the initial state as set.
    pub fn exit_initialization(&mut self) -> Result<(), Error> {
        if self.mode != Mode::Initialization {
            return Err("fmi2ExitInitializationMode is allowed only in initialisation mode".into());
        }
        self.build()?;
        self.mode = Mode::Running;
        Ok(())
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Result<(), Error> {
        self.mode = Mode::Terminated;
        Ok(())
    }

    /// `fmi2Reset`: back to the state after instantiation, parameters at their start values.
    pub fn reset(&mut self) -> Result<(), Error> {
        self.parameters = self.layout.parameters.iter().map(|p| p.value).collect();
        self.core = [0.0; 7];
        self.u.iter_mut().for_each(|u| *u = 0.0);
        self.t = 0.0;
        self.mode = Mode::Instantiated;
        self.build()
    }

    /// `fmi2SetReal` of one variable.
    ///
    /// # Errors
    ///
    /// An unknown value reference, a variable that cannot be set in this mode, or a value that
    /// is not finite; each message names the variable.
    pub fn set_real(&mut self, vr: u32, value: f64) -> Result<(), Error> {
        let var = self.layout.find(vr).ok_or_else(|| format!("no variable has value reference {vr}"))?;
        if !value.is_finite() {
            return Err(format!(
                "`{}` = {value} is invalid: expected a finite number [{}]",
                var.name, var.unit
            ));
        }
        let setup = matches!(self.mode, Mode::Instantiated | Mode::Initialization);
        match var.role {
            Role::Input(i) => {
                if let Some(u) = self.u.get_mut(i) {
                    *u = value;
                }
                Ok(())
            }
            Role::Init(i) if setup => {
                if let Some(c) = self.core.get_mut(i) {
                    *c = value;
                }
                Ok(())
            }
            Role::Parameter(i) if setup => {
                if let Some(p) = self.parameters.get_mut(i) {
                    *p = value;
                }
                Ok(())
            }
            Role::State(i) if self.interface == Interface::ModelExchange && self.mode == Mode::Running => {
                if let Some(x) = self.x.get_mut(i) {
                    *x = value;
                }
                Ok(())
            }
            _ => Err(format!("`{}` (value reference {vr}) cannot be set {}", var.name, self.mode_text())),
        }
    }

    fn mode_text(&self) -> &'static str {
        match self.mode {
            Mode::Instantiated => "after instantiation",
            Mode::Initialization => "in initialisation mode",
            Mode::Running => "while simulating (parameters are fixed; inputs only)",
            Mode::Terminated => "after termination",
        }
    }

    /// `fmi2GetReal` of one variable.
    ///
    /// # Errors
    ///
    /// An unknown value reference, or the vehicle as set is invalid (in initialisation mode,
    /// where the states are calculated from the parameters).
    pub fn get_real(&mut self, vr: u32) -> Result<f64, Error> {
        let role = self.layout.find(vr).ok_or_else(|| format!("no variable has value reference {vr}"))?.role;
        if matches!(self.mode, Mode::Instantiated | Mode::Initialization)
            && matches!(role, Role::State(_) | Role::Derivative(_) | Role::Output(_))
        {
            self.build()?;
        }
        Ok(match role {
            Role::State(i) => self.x.get(i).copied().unwrap_or(f64::NAN),
            Role::Derivative(i) => {
                let plant = self.plant.as_deref().ok_or("the model is not built")?;
                plant.derivative(&self.x, &self.u, &mut self.scratch);
                self.scratch.get(i).copied().unwrap_or(f64::NAN)
            }
            Role::Input(i) => self.u.get(i).copied().unwrap_or(f64::NAN),
            Role::Output(i) => {
                output_value(&self.plant()?.outputs(&self.x, &self.u), i.min(OUTPUTS.len() - 1))
            }
            Role::Init(i) => self.core.get(i).copied().unwrap_or(f64::NAN),
            Role::Parameter(i) => self.parameters.get(i).copied().unwrap_or(f64::NAN),
        })
    }

    /// `fmi2DoStep`: from the current communication point t to t + h with the inputs held.
    ///
    /// # Errors
    ///
    /// Not running, a communication point other than the current time, a step that is not
    /// positive, or a state that became non-finite (naming it; the state is then left as it
    /// was before the step).
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), Error> {
        if self.mode != Mode::Running || self.interface != Interface::CoSimulation {
            return Err(format!(
                "fmi2DoStep is allowed only while simulating a Co-Simulation FMU ({})",
                self.mode_text()
            ));
        }
        if !(h > 0.0 && h.is_finite()) {
            return Err(format!("communicationStepSize = {h} is invalid: expected a positive time [s]"));
        }
        if (t - self.t).abs() > 1e-9 * h.max(t.abs()) {
            return Err(format!(
                "currentCommunicationPoint = {t} s is not the FMU's time {} s (rejected steps are not supported)",
                self.t
            ));
        }
        let cfg = &self.checked.config;
        let x = &mut self.scratch;
        x.copy_from_slice(&self.x);
        let plant = self.plant.as_deref().ok_or("the model is not built")?;
        match cfg.method {
            CsMethod::Euler | CsMethod::Rk4 => {
                let method = if cfg.method == CsMethod::Euler { FixedStep::Euler } else { FixedStep::Rk4 };
                let n = if cfg.max_step > 0.0 { (h / cfg.max_step).ceil().max(1.0) as usize } else { 1 };
                let hs = h / n as f64;
                for k in 0..n {
                    plant.fixed_step(method, x, &self.u, t + k as f64 * hs, hs);
                }
            }
            CsMethod::Dopri5 => {
                let settings = Dopri5Settings { rtol: cfg.rtol, atol: cfg.atol, ..Default::default() };
                plant.dopri5(settings, x, &self.u, t, t + h)?;
            }
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            let name = plant.info().states.get(i).map_or("?", |c| c.name);
            return Err(format!(
                "the state `{name}` became non-finite in the step from t = {t} s (try a smaller step)"
            ));
        }
        std::mem::swap(&mut self.x, &mut self.scratch);
        self.t = t + h;
        Ok(())
    }

    /// `fmi2SetTime` (Model Exchange).
    pub fn set_time(&mut self, t: f64) -> Result<(), Error> {
        if !t.is_finite() {
            return Err(format!("time = {t} is invalid: expected a finite time [s]"));
        }
        self.t = t;
        Ok(())
    }

    /// `fmi2SetContinuousStates` (Model Exchange).
    pub fn set_states(&mut self, x: &[f64]) -> Result<(), Error> {
        if x.len() != self.x.len() {
            return Err(format!("nx = {} is invalid: expected the model's {} states", x.len(), self.x.len()));
        }
        self.x.copy_from_slice(x);
        Ok(())
    }

    /// `fmi2GetContinuousStates`.
    pub fn states(&self) -> &[f64] {
        &self.x
    }

    /// `fmi2GetDerivatives` into `out` (the model's length).
    pub fn derivatives(&mut self, out: &mut [f64]) -> Result<(), Error> {
        if out.len() != self.x.len() {
            return Err(format!(
                "nx = {} is invalid: expected the model's {} states",
                out.len(),
                self.x.len()
            ));
        }
        if self.mode != Mode::Running {
            self.build()?;
        }
        self.plant()?.derivative(&self.x, &self.u, out);
        Ok(())
    }

    /// The number of event indicators of the model ([`Instance::event_indicators`]).
    pub fn event_indicator_count(kind: ModelKind) -> usize {
        match kind {
            ModelKind::Ks | ModelKind::Kst | ModelKind::Stn => 5,
            ModelKind::St | ModelKind::Std | ModelKind::Mb => 7,
            ModelKind::Pm | ModelKind::Rigid6 => 0,
        }
    }

    /// The model's switches as event indicators, zero where the right-hand side changes its
    /// expression (a host's solver locates their sign changes): for the CommonRoad family, with
    /// δ the steering state and v the speed state, the steering stops δ − δ_min and δ − δ_max
    /// (the steering rate is cut there), the speed limits v − v_min and v − v_max, the switching
    /// speed v − v_S above which the acceleration is power-limited (CommonRoad's
    /// `steering_constraints` and `acceleration_constraints`); and for `st`, `std` and `mb` the
    /// two ends of the low-speed band (`physical`: v − v_lo and v − v_hi of
    /// [`vdyn::models::st::LOW_SPEED_BAND`] or [`vdyn::models::std_drift::LOW_SPEED_BAND`];
    /// `commonroad`: |v| = 0.1 m/s as v − 0.1 and v + 0.1).
    pub fn event_indicators(&mut self, out: &mut [f64]) -> Result<(), Error> {
        let kind = self.checked.kind;
        let n = Self::event_indicator_count(kind);
        if out.len() != n {
            return Err(format!("ni = {} is invalid: expected the model's {n} event indicators", out.len()));
        }
        if n == 0 {
            return Ok(());
        }
        let (steer, v) = (self.x.get(2).copied().unwrap_or(0.0), self.x.get(3).copied().unwrap_or(0.0));
        let l = &self.limits;
        let mut values = [
            steer - l.steer_min,
            steer - l.steer_max,
            v - l.speed_min,
            v - l.speed_max,
            v - l.switch_speed,
            0.0,
            0.0,
        ];
        if n == 7 {
            let (lo, hi) = match (self.checked.low_speed, kind) {
                (vdyn::models::LowSpeed::CommonRoad, _) => (-0.1, 0.1),
                (_, ModelKind::St) => vdyn::models::st::LOW_SPEED_BAND,
                _ => vdyn::models::std_drift::LOW_SPEED_BAND,
            };
            values[5] = v - lo;
            values[6] = v - hi;
        }
        out.copy_from_slice(&values[..n]);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::{Config, VR_INIT, VR_INPUT, VR_PARAMETER, VR_STATE};
    use vdyn::models::st::SingleTrack;

    fn st(interface: Interface) -> Instance {
        let checked = Config::new("st").check().unwrap();
        Instance::new(checked, Vehicle::preset("bmw-320i").unwrap(), interface).unwrap()
    }

    fn start(i: &mut Instance, v: f64) {
        i.setup_experiment(0.0).unwrap();
        i.enter_initialization().unwrap();
        i.set_real(VR_INIT + 3, v).unwrap();
        i.exit_initialization().unwrap();
    }

    #[test]
    fn co_simulation_steps_are_rk4_steps_of_the_library_with_the_inputs_held() {
        let mut fmu = st(Interface::CoSimulation);
        start(&mut fmu, 20.0);
        let vehicle = Vehicle::preset("bmw-320i").unwrap();
        let model = SingleTrack::new(&vehicle).unwrap();
        let mut x = model.init(&[0.0, 0.0, 0.0, 20.0, 0.0, 0.0, 0.0]).unwrap();
        let mut t = 0.0;
        for k in 0..200 {
            let u = [if k < 100 { 0.2 } else { -0.1 }, 0.5];
            fmu.set_real(VR_INPUT, u[0]).unwrap();
            fmu.set_real(VR_INPUT + 1, u[1]).unwrap();
            fmu.do_step(t, 1e-3).unwrap();
            // The oracle: the library's RK4 over the same step with the same constant input.
            x = FixedStep::Rk4.step(&mut |_t, y: &[f64; 7]| model.derivative(y, &u), t, &x, 1e-3);
            t += 1e-3;
        }
        for (i, want) in x.iter().enumerate() {
            assert_eq!(fmu.get_real(VR_STATE + i as u32).unwrap(), *want, "state {i}");
        }
        assert!(x[2] > 0.01, "the car steered: {x:?}");
    }

    #[test]
    fn parameters_set_before_initialisation_change_the_vehicle() {
        let mut fmu = st(Interface::ModelExchange);
        fmu.enter_initialization().unwrap();
        fmu.set_real(VR_INIT + 3, 10.0).unwrap();
        let mass = fmu.layout().variables.iter().find(|v| v.name == "mass").unwrap().vr;
        fmu.set_real(mass, 2000.0).unwrap();
        fmu.exit_initialization().unwrap();
        fmu.set_real(VR_INPUT + 1, 1.0).unwrap();
        let mut f = vec![0.0; 7];
        fmu.derivatives(&mut f).unwrap();
        let heavy = Vehicle::preset("bmw-320i").unwrap().with_parameter("mass", 2000.0).unwrap();
        let model = SingleTrack::new(&heavy).unwrap();
        let x = model.init(&[0.0, 0.0, 0.0, 10.0, 0.0, 0.0, 0.0]).unwrap();
        assert_eq!(f, model.derivative(&x, &[0.0, 1.0]).to_vec());
        // Fixed once running.
        let e = fmu.set_real(mass, 1500.0).unwrap_err();
        assert!(e.contains("`mass`") && e.contains("cannot be set while simulating"), "{e}");
    }

    #[test]
    fn bad_values_and_calls_are_errors_that_name_them() {
        let mut fmu = st(Interface::CoSimulation);
        assert!(fmu.get_real(999_999).unwrap_err().contains("999999"));
        let e = fmu.set_real(VR_INPUT, f64::NAN).unwrap_err();
        assert!(e.starts_with("`steer_rate` = NaN is invalid"), "{e}");
        assert!(fmu.do_step(0.0, 1e-3).unwrap_err().contains("only while simulating"));
        fmu.enter_initialization().unwrap();
        let mass = fmu.layout().variables.iter().find(|v| v.name == "mass").unwrap().vr;
        assert!(mass >= VR_PARAMETER);
        fmu.set_real(mass, -5.0).unwrap();
        let e = fmu.exit_initialization().unwrap_err();
        assert!(e.contains("`mass` = -5"), "{e}");
        let mut fmu = st(Interface::CoSimulation);
        start(&mut fmu, 5.0);
        assert!(fmu.do_step(1.0, 1e-3).unwrap_err().contains("not the FMU's time"));
        assert!(fmu.do_step(0.0, -1.0).unwrap_err().contains("communicationStepSize = -1"));
    }

    #[test]
    fn event_indicators_change_sign_at_the_low_speed_band_and_the_steering_stop() {
        let mut fmu = st(Interface::ModelExchange);
        start(&mut fmu, 0.75);
        let mut z = vec![0.0; 7];
        fmu.event_indicators(&mut z).unwrap();
        let (lo, hi) = vdyn::models::st::LOW_SPEED_BAND;
        assert_eq!((z[5], z[6]), (0.75 - lo, 0.75 - hi));
        assert!(z[5] > 0.0 && z[6] < 0.0);
        let mut x = fmu.states().to_vec();
        x[2] = 1.066;
        fmu.set_states(&x).unwrap();
        fmu.event_indicators(&mut z).unwrap();
        assert_eq!(z[1], 0.0);
        assert!(fmu.event_indicators(&mut [0.0; 3]).unwrap_err().contains("ni = 3"));
    }
}
