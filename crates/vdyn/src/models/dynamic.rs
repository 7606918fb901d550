//! [`AnyModel`]: every model behind one enum, for callers that pick a model at run time and pass
//! states as slices (language bindings, the CLI's one-shot commands).
//!
//! The enum dispatches with one `match` per call; the generic code paths ([`crate::with_model!`],
//! the integrators, [`crate::batch::Batch`]) never go through it, so the monomorphised hot path
//! costs exactly what it did. Loops over many steps or vehicles belong in generic code: an
//! [`AnyModel`] hands its concrete model to such code with [`crate::with_any_model!`].
//!
//! Axes, units and signs are those of each model (see [`super`]): the CommonRoad family in
//! CommonRoad's earth axes (x east, y north, yaw counter-clockwise, steering positive left), SI.
//!
//! ```
//! use vdyn::models::{AnyModel, ModelKind};
//! let vehicle = vdyn::Vehicle::preset("bmw-320i").unwrap();
//! let st = AnyModel::new(ModelKind::St, &vehicle).unwrap();
//! assert_eq!((st.state_len(), st.input_len()), (7, 2));
//! let mut f = [0.0; 7];
//! st.derivative_into(&[0.0, 0.0, 0.0, 10.0, 0.0, 0.0, 0.0], &[0.0, 1.0], &mut f).unwrap();
//! assert_eq!(f[0], 10.0);
//! // Wrong lengths are errors naming the model and its states, never a panic.
//! let err = st.derivative(&[0.0; 3], &[0.0, 0.0]).unwrap_err().to_string();
//! assert!(err.contains("takes 7 state values"), "{err}");
//! ```

use super::WithTires;
use super::ks::KinematicSingleTrack;
use super::kst::KinematicSingleTrackTrailer;
use super::mb::MultiBody;
use super::pm::PointMass;
use super::rigid6::RigidBody6;
use super::st::SingleTrack;
use super::std_drift::SingleTrackDrift;
use super::stn::SingleTrackNonlinear;
use super::{
    Arithmetic, LowSpeed, ModelError, ModelInfo, ModelKind, ModelOptions, StandardOutputs, StateVector,
    VehicleModel, to_array,
};
use crate::Vehicle;
use crate::tire::AnyTire;

/// One model of any kind, chosen at run time.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum AnyModel {
    /// `pm`.
    Pm(PointMass),
    /// `ks`.
    Ks(KinematicSingleTrack),
    /// `kst`.
    Kst(KinematicSingleTrackTrailer),
    /// `st`.
    St(SingleTrack),
    /// `std` (boxed: its tire coefficients).
    Std(Box<SingleTrackDrift>),
    /// `std` with the vehicle's own `[tires]`.
    StdTires(Box<SingleTrackDrift<AnyTire>>),
    /// `stn` with CommonRoad's tires.
    Stn(Box<SingleTrackNonlinear>),
    /// `stn` with the vehicle's own `[tires]`.
    StnTires(Box<SingleTrackNonlinear<AnyTire>>),
    /// `mb` (boxed: 29 states' worth of parameters).
    Mb(Box<MultiBody>),
    /// `mb` with the vehicle's own `[tires]`.
    MbTires(Box<MultiBody<AnyTire>>),
    /// `rigid6`.
    Rigid6(Box<RigidBody6>),
}

/// Runs a block with the concrete model inside an [`AnyModel`]: `with_any_model!(&any, |m| expr)`
/// binds `m` to `&PointMass`, `&SingleTrack`, … in the matching arm, so generic code called from
/// `expr` is monomorphised per model. `expr` must have the same type in every arm.
#[macro_export]
macro_rules! with_any_model {
    ($any:expr, |$m:ident| $body:expr) => {
        match $any {
            $crate::models::AnyModel::Pm($m) => $body,
            $crate::models::AnyModel::Ks($m) => $body,
            $crate::models::AnyModel::Kst($m) => $body,
            $crate::models::AnyModel::St($m) => $body,
            $crate::models::AnyModel::Std($m) => {
                let $m = &**$m;
                $body
            }
            $crate::models::AnyModel::StdTires($m) => {
                let $m = &**$m;
                $body
            }
            $crate::models::AnyModel::Stn($m) => {
                let $m = &**$m;
                $body
            }
            $crate::models::AnyModel::StnTires($m) => {
                let $m = &**$m;
                $body
            }
            $crate::models::AnyModel::Mb($m) => {
                let $m = &**$m;
                $body
            }
            $crate::models::AnyModel::MbTires($m) => {
                let $m = &**$m;
                $body
            }
            $crate::models::AnyModel::Rigid6($m) => {
                let $m = &**$m;
                $body
            }
        }
    };
}

impl AnyModel {
    /// Builds the model of `kind` from a vehicle, with the model's defaults (as `vdyn simulate`
    /// builds it).
    pub fn new(kind: ModelKind, vehicle: &Vehicle) -> Result<AnyModel, ModelError> {
        Ok(match kind {
            ModelKind::Pm => AnyModel::Pm(PointMass::new(vehicle)?),
            ModelKind::Ks => AnyModel::Ks(KinematicSingleTrack::new(vehicle)?),
            ModelKind::Kst => AnyModel::Kst(KinematicSingleTrackTrailer::new(vehicle)?),
            ModelKind::St => AnyModel::St(SingleTrack::new(vehicle)?),
            // The tired models take the vehicle's `[tires]` where it names them.
            ModelKind::Std => match SingleTrackDrift::build(vehicle)? {
                WithTires::CommonRoad(m) => AnyModel::Std(Box::new(m)),
                WithTires::Custom(m) => AnyModel::StdTires(Box::new(m)),
            },
            ModelKind::Stn => match SingleTrackNonlinear::build(vehicle)? {
                WithTires::CommonRoad(m) => AnyModel::Stn(Box::new(m)),
                WithTires::Custom(m) => AnyModel::StnTires(Box::new(m)),
            },
            ModelKind::Mb => match MultiBody::build(vehicle)? {
                WithTires::CommonRoad(m) => AnyModel::Mb(Box::new(m)),
                WithTires::Custom(m) => AnyModel::MbTires(Box::new(m)),
            },
            ModelKind::Rigid6 => AnyModel::Rigid6(Box::new(RigidBody6::new(vehicle)?)),
        })
    }

    /// Builds the model of `kind` with CommonRoad 3.0.2's behaviour, explicitly: the
    /// [`Arithmetic::Parity`] expressions and CommonRoad's low-speed switch, so that the
    /// derivative is bit-identical to the Python package's (see [`super`]). `pm` and `rigid6`
    /// are not CommonRoad's models; they are built as by [`AnyModel::new`].
    pub fn commonroad(kind: ModelKind, vehicle: &Vehicle) -> Result<AnyModel, ModelError> {
        let mut model = AnyModel::new(kind, vehicle)?;
        model.configure(&ModelOptions {
            arithmetic: Arithmetic::Parity,
            low_speed: LowSpeed::CommonRoad,
            ..ModelOptions::default()
        });
        Ok(model)
    }

    /// Which model this is.
    pub fn kind(&self) -> ModelKind {
        match self {
            AnyModel::Pm(_) => ModelKind::Pm,
            AnyModel::Ks(_) => ModelKind::Ks,
            AnyModel::Kst(_) => ModelKind::Kst,
            AnyModel::St(_) => ModelKind::St,
            AnyModel::Std(_) | AnyModel::StdTires(_) => ModelKind::Std,
            AnyModel::Stn(_) | AnyModel::StnTires(_) => ModelKind::Stn,
            AnyModel::Mb(_) | AnyModel::MbTires(_) => ModelKind::Mb,
            AnyModel::Rigid6(_) => ModelKind::Rigid6,
        }
    }

    /// The model's name, states, inputs, reference point and source.
    pub fn info(&self) -> &'static ModelInfo {
        with_any_model!(self, |m| m.info())
    }

    /// Number of states.
    pub fn state_len(&self) -> usize {
        self.info().states.len()
    }

    /// Number of inputs.
    pub fn input_len(&self) -> usize {
        self.info().inputs.len()
    }

    /// How the model evaluates its right-hand side.
    pub fn arithmetic(&self) -> Arithmetic {
        with_any_model!(self, |m| m.arithmetic())
    }

    /// Sets the model's options (arithmetic, low-speed formulation, gear, grade; see
    /// [`ModelOptions`]): each model takes the ones it has and ignores the rest.
    pub fn configure(&mut self, options: &ModelOptions) {
        match self {
            AnyModel::Pm(m) => m.configure(options),
            AnyModel::Ks(m) => m.configure(options),
            AnyModel::Kst(m) => m.configure(options),
            AnyModel::St(m) => m.configure(options),
            AnyModel::Std(m) => m.configure(options),
            AnyModel::StdTires(m) => m.configure(options),
            AnyModel::Stn(m) => m.configure(options),
            AnyModel::StnTires(m) => m.configure(options),
            AnyModel::Mb(m) => m.configure(options),
            AnyModel::MbTires(m) => m.configure(options),
            AnyModel::Rigid6(m) => m.configure(options),
        }
    }

    /// f(x, u) written into `out`; every length is checked against the model's.
    pub fn derivative_into(&self, x: &[f64], u: &[f64], out: &mut [f64]) -> Result<(), ModelError> {
        with_any_model!(self, |m| derivative_into(m, x, u, out))
    }

    /// f(x, u) as a new vector; the lengths are checked.
    pub fn derivative(&self, x: &[f64], u: &[f64]) -> Result<Vec<f64>, ModelError> {
        let mut out = vec![0.0; self.state_len()];
        self.derivative_into(x, u, &mut out)?;
        Ok(out)
    }

    /// The standard outputs at (x, u); the lengths are checked.
    pub fn outputs(&self, x: &[f64], u: &[f64]) -> Result<StandardOutputs, ModelError> {
        with_any_model!(self, |m| super::outputs_dyn(m, x, u))
    }

    /// The model's state from CommonRoad's 7-value core state `[x, y, δ, v, ψ, ψ̇, β]`
    /// (see [`VehicleModel::init`]).
    pub fn init(&self, core: &[f64; 7]) -> Result<Vec<f64>, ModelError> {
        with_any_model!(self, |m| super::init_dyn(m, core))
    }
}

fn derivative_into<M: VehicleModel>(
    model: &M,
    x: &[f64],
    u: &[f64],
    out: &mut [f64],
) -> Result<(), ModelError> {
    let info = model.info();
    let xs: M::State = to_array(info, "state", info.states, x)?;
    let us: M::Input = to_array(info, "input", info.inputs, u)?;
    if out.len() != M::State::LEN {
        return Err(ModelError::WrongLength {
            model: info.name,
            what: "output",
            expected: M::State::LEN,
            got: out.len(),
            names: super::names_of(info.states),
        });
    }
    out.copy_from_slice(model.derivative(&xs, &us).as_ref());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_matches_its_concrete_model() {
        let bmw = Vehicle::preset("bmw-320i").unwrap();
        let truck = Vehicle::preset("semi-trailer-truck").unwrap();
        for kind in ModelKind::ALL {
            let vehicle = if kind == ModelKind::Kst { &truck } else { &bmw };
            let any = AnyModel::new(kind, vehicle).unwrap();
            assert_eq!(any.kind(), kind);
            let x = any.init(&[1.0, 2.0, 0.05, 12.0, 0.3, 0.1, 0.02]).unwrap();
            let u: Vec<f64> = (0..any.input_len()).map(|i| 0.1 + i as f64).collect();
            let want = crate::with_model!(kind, vehicle, |m| crate::models::derivative_dyn(&m, &x, &u))
                .unwrap()
                .unwrap();
            assert_eq!(any.derivative(&x, &u).unwrap(), want, "{kind}");
        }
    }

    #[test]
    fn commonroad_behaviour_is_parity() {
        let bmw = Vehicle::preset("bmw-320i").unwrap();
        for kind in [ModelKind::St, ModelKind::Std, ModelKind::Mb] {
            assert_eq!(AnyModel::new(kind, &bmw).unwrap().arithmetic(), Arithmetic::Fast);
            assert_eq!(AnyModel::commonroad(kind, &bmw).unwrap().arithmetic(), Arithmetic::Parity);
        }
        let mut out = [0.0; 3];
        let st = AnyModel::new(ModelKind::St, &bmw).unwrap();
        let err = st.derivative_into(&[0.0; 7], &[0.0; 2], &mut out).unwrap_err().to_string();
        assert!(err.contains("7 output values"), "{err}");
        assert!(st.derivative(&[0.0; 7], &[0.0]).unwrap_err().to_string().contains("2 input values"));
    }
}
