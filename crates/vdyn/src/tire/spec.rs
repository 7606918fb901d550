//! A vehicle's tires: the `[tires]` section of a vehicle file.
//!
//! ```toml
//! [tires]
//! front = "tires/front.tir"          # a property file, relative to the vehicle file
//! rear = "tires/rear.tir"            # absent: the front axle's tire
//!
//! # or a model with parameters (SI numbers or strings with units):
//! [tires.rear]
//! model = "fiala"                    # fiala, dugoff, brush, linear or pac2002-commonroad
//! cornering_stiffness = "80 kN/rad"  # C_α, needed by fiala, dugoff, brush and linear
//! slip_stiffness = "100 kN"          # C_κ; default: C_α per radian
//! mu = 1.0                           # default 1
//! half_length = "7 cm"               # fiala and brush; default 0.07 m
//! friction_decay = 0.0               # dugoff, s/m; default 0
//! ```
//!
//! `model = "pac2002-commonroad"` is CommonRoad's PAC2002 with the vehicle's own `[tire]`
//! coefficients, the tire the presets use. Without `[tires]`, the models `std`, `mb` and `stn`
//! take that tire on every wheel, as the presets do.
//!
//! Each tire is one wheel's, given as mounted on the left of the vehicle; `mb` mirrors it for
//! the right wheels ([`super::TireModel::mirrored`]; for a property file, its TYRESIDE
//! decides). The single-track models `std` and `stn` put two of them on each axle, each at half
//! the axle load (F_axle = 2 F(F_z/2), [`AxleTires::tires_per_axle`]), except CommonRoad's
//! PAC2002, which CommonRoad evaluates once at the axle load. Signs and axes: ISO-W, see
//! [`super`].
//!
//! A property file is read when the vehicle is loaded from its file
//! ([`crate::Vehicle::from_file`]), its path taken relative to the directory of the vehicle
//! file. A vehicle parsed from text alone ([`crate::Vehicle::from_toml`]) builds its inline
//! models; file tires are then read by [`crate::Vehicle::load_tires`] with the directory to
//! resolve them against.

use super::{AnyTire, Brush, CommonRoadPac2002, Dugoff, Fiala, LinearTire, MagicFormula, TirFile, TireError};
use crate::quantity_serde as q;
use crate::vehicle::Pac2002Coefficients;
use serde::{Deserialize, Deserializer, Serialize};
use std::path::Path;

/// `[tires]`: the tire of each axle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TireSpecs {
    /// The front axle's tire.
    pub front: TireSpec,
    /// The rear axle's tire; absent: the front axle's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rear: Option<TireSpec>,
}

/// One axle's tire: a property file or a model with parameters.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum TireSpec {
    /// A `.tir` property file, as written (relative to the vehicle file's directory unless
    /// absolute).
    File(String),
    /// A model with parameters.
    Model(InlineTire),
}

impl<'de> Deserialize<'de> for TireSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        // A string is a file, a table a model (whose own errors name the key).
        match toml::Value::deserialize(d)? {
            toml::Value::String(s) => Ok(TireSpec::File(s)),
            v @ toml::Value::Table(_) => {
                InlineTire::deserialize(v).map(TireSpec::Model).map_err(serde::de::Error::custom)
            }
            other => Err(serde::de::Error::custom(format!(
                "expected a .tir file name (a string) or a table with `model = \"fiala\"` etc., found a {}",
                other.type_str()
            ))),
        }
    }
}

/// A tire model given by its parameters in a vehicle file (SI, or strings with units).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InlineTire {
    /// The model: one of [`INLINE_MODELS`].
    pub model: String,
    /// Cornering stiffness C_α [N/rad] (fiala, dugoff, brush, linear).
    #[serde(
        default,
        deserialize_with = "q::opt_cornering_stiffness",
        skip_serializing_if = "Option::is_none"
    )]
    pub cornering_stiffness: Option<f64>,
    /// Longitudinal slip stiffness C_κ [N] (force per unit slip ratio); absent: C_α per radian.
    #[serde(default, deserialize_with = "q::opt_force", skip_serializing_if = "Option::is_none")]
    pub slip_stiffness: Option<f64>,
    /// Friction coefficient μ [-]; absent: 1.
    #[serde(default, deserialize_with = "q::opt_dimensionless", skip_serializing_if = "Option::is_none")]
    pub mu: Option<f64>,
    /// Contact half-length a [m] (fiala, brush); absent: 0.07 m.
    #[serde(default, deserialize_with = "q::opt_length", skip_serializing_if = "Option::is_none")]
    pub half_length: Option<f64>,
    /// Dugoff's friction decay with sliding speed ε_r [s/m]; absent: 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction_decay: Option<f64>,
}

/// The model names an inline tire may have.
pub const INLINE_MODELS: &str = "fiala, dugoff, brush, linear, pac2002-commonroad";

/// An error about one axle's tire: the key (`tires.front`) and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct TireSpecError {
    /// The key: `tires.front` or `tires.rear`.
    pub key: &'static str,
    /// The message, naming the file or parameter concerned.
    pub message: String,
}

impl InlineTire {
    /// The tire model these parameters describe; `commonroad` is the vehicle's `[tire]`, which
    /// `pac2002-commonroad` needs.
    pub fn build(&self, commonroad: Option<&Pac2002Coefficients>) -> Result<AnyTire, TireError> {
        let model = self.model.trim();
        let invalid = |message: String| TireError::File {
            origin: "[tires]".into(),
            line: None,
            key: Some("model".into()),
            message,
        };
        if model == "pac2002-commonroad" {
            return match commonroad {
                Some(p) => Ok(AnyTire::CommonRoad(CommonRoadPac2002::new(*p))),
                None => Err(invalid(
                    "`pac2002-commonroad` takes the vehicle's `[tire]` coefficients, and the vehicle has none"
                        .into(),
                )),
            };
        }
        let Some(ca) = self.cornering_stiffness else {
            return Err(if ["fiala", "dugoff", "brush", "linear"].contains(&model) {
                invalid(format!("the `{model}` tire needs `cornering_stiffness` (N/rad)"))
            } else {
                unknown_model(model)
            });
        };
        let ck = self.slip_stiffness.unwrap_or(ca);
        let mu = self.mu.unwrap_or(1.0);
        let a = self.half_length.unwrap_or(0.07);
        match model {
            "fiala" => Ok(AnyTire::Fiala(Fiala::new(ca, ck, mu, a)?)),
            "brush" => Ok(AnyTire::Brush(Brush::new(ca, ck, mu, a)?)),
            "dugoff" => Ok(AnyTire::Dugoff(Dugoff::new(ca, ck, mu, self.friction_decay.unwrap_or(0.0))?)),
            "linear" => Ok(AnyTire::Linear(LinearTire::new(ca, ck)?)),
            other => Err(unknown_model(other)),
        }
    }
}

fn unknown_model(model: &str) -> TireError {
    TireError::File {
        origin: "[tires]".into(),
        line: None,
        key: Some("model".into()),
        message: format!(
            "`{model}` is not a tire model for a vehicle file (models: {INLINE_MODELS}{}; or give a .tir file name)",
            crate::suggest::hint_among(model, INLINE_MODELS)
        ),
    }
}

/// The tire models of both axles, as mounted on the left.
#[derive(Debug, Clone, PartialEq)]
pub struct AxleTires {
    /// The front axle's tire.
    pub front: AnyTire,
    /// The rear axle's tire.
    pub rear: AnyTire,
}

impl AxleTires {
    /// How many tires each axle's tire stands for in the single-track models, [front, rear]:
    /// 1 for CommonRoad's PAC2002 (CommonRoad's `std` evaluates it at the axle load, and its
    /// coefficients have no nominal load), 2 for every other model, which describes one wheel's
    /// tire (a property file is one tire's; so are an inline model's stiffnesses).
    pub fn tires_per_axle(&self) -> [f64; 2] {
        let n = |t: &AnyTire| if matches!(t, AnyTire::CommonRoad(_)) { 1.0 } else { 2.0 };
        [n(&self.front), n(&self.rear)]
    }
}

/// Reads a `.tir` property file into a Magic Formula tire for the left side of the vehicle.
///
/// # Errors
///
/// The file cannot be read, or [`TireError`] naming the file, line and key.
pub fn read_tir_file(path: &Path) -> Result<MagicFormula, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read `{}`: {e}", path.display()))?;
    let origin = path.display().to_string();
    let file = TirFile::parse_bytes(&bytes, &origin).map_err(|e| e.to_string())?;
    let tire = MagicFormula::from_tir(&file).map_err(|e| e.to_string())?;
    Ok(tire.for_side(super::magic_formula::TireSide::Left))
}

impl TireSpecs {
    /// The rear axle's specification (the front one when `rear` is absent).
    pub fn rear_spec(&self) -> &TireSpec {
        self.rear.as_ref().unwrap_or(&self.front)
    }

    /// Builds both axles' models: inline ones from their parameters (`commonroad` is the
    /// vehicle's `[tire]`), file ones by `file(key, path as written)`, which gives `Ok(None)`
    /// when it does not read files. `Ok(None)` when an axle's tire is not available.
    ///
    /// # Errors
    ///
    /// [`TireSpecError`] naming the axle's key.
    pub fn build(
        &self,
        commonroad: Option<&Pac2002Coefficients>,
        mut file: impl FnMut(&'static str, &str) -> Result<Option<AnyTire>, String>,
    ) -> Result<Option<AxleTires>, TireSpecError> {
        let mut one = |key: &'static str, spec: &TireSpec| match spec {
            TireSpec::File(path) => {
                file(key, path).map_err(|e| TireSpecError { key, message: format!("\"{path}\": {e}") })
            }
            TireSpec::Model(m) => {
                m.build(commonroad).map(Some).map_err(|e| TireSpecError { key, message: e.to_string() })
            }
        };
        let front = one("tires.front", &self.front)?;
        let rear = one("tires.rear", self.rear_spec())?;
        Ok(front.zip(rear).map(|(front, rear)| AxleTires { front, rear }))
    }

    /// Builds both axles' models, reading property files relative to the directory `base`.
    ///
    /// # Errors
    ///
    /// [`TireSpecError`] naming the axle's key and the file.
    pub fn load(
        &self,
        commonroad: Option<&Pac2002Coefficients>,
        base: &Path,
    ) -> Result<AxleTires, TireSpecError> {
        let built = self.build(commonroad, |_, path| {
            read_tir_file(&base.join(path)).map(|t| Some(AnyTire::MagicFormula(t)))
        })?;
        // Every file was read, so every axle has its tire.
        built.ok_or(TireSpecError { key: "tires", message: "a tire could not be built".into() })
    }

    /// True if an axle names a property file.
    pub fn names_files(&self) -> bool {
        matches!(self.front, TireSpec::File(_)) || matches!(self.rear_spec(), TireSpec::File(_))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tire::TireModel;

    #[test]
    fn files_and_inline_models_parse() {
        let s: TireSpecs = toml::from_str("front = \"a.tir\"\n").unwrap();
        assert_eq!(s.rear_spec(), &TireSpec::File("a.tir".into()));
        assert!(s.names_files());
        assert_eq!(s.build(None, |_, _| Ok(None)).unwrap(), None);
        let text = "[front]\nmodel = \"fiala\"\ncornering_stiffness = \"80 kN/rad\"\nhalf_length = \"7 cm\"\n[rear]\nmodel = \"linear\"\ncornering_stiffness = 90000\n";
        let s: TireSpecs = toml::from_str(text).unwrap();
        let t = s.build(None, |_, _| Ok(None)).unwrap().unwrap();
        assert_eq!(t.front.name(), "fiala");
        // Fiala's slope at zero slip is its cornering stiffness: 80 kN/rad as written.
        assert!((t.front.cornering_stiffness(4000.0) - 80_000.0).abs() < 1e-3);
        assert_eq!(t.rear.name(), "linear");
        let back: TireSpecs = toml::from_str(&toml::to_string(&s).unwrap()).unwrap();
        assert_eq!(back, s);
    }

    #[test]
    fn errors_name_the_key() {
        let e = toml::from_str::<TireSpecs>("front = 3\n").unwrap_err().to_string();
        assert!(e.contains("expected a .tir file name"), "{e}");
        let e = toml::from_str::<TireSpecs>("[front]\nmodel = \"fiala\"\ncornering_stifness = 1\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("cornering_stifness"), "{e}");
        let s: TireSpecs =
            toml::from_str("rear = \"b.tir\"\n[front]\nmodel = \"fialla\"\ncornering_stiffness = 1\n")
                .unwrap();
        let e = s.build(None, |_, _| Ok(None)).unwrap_err();
        assert_eq!(e.key, "tires.front");
        assert!(e.message.contains("did you mean `fiala`"), "{}", e.message);
        let s: TireSpecs = toml::from_str("[front]\nmodel = \"pac2002-commonroad\"\n").unwrap();
        let e = s.build(None, |_, _| Ok(None)).unwrap_err();
        assert!(e.message.contains("[tire]"), "{}", e.message);
        let e = s.load(None, Path::new("/nonexistent")).unwrap_err();
        assert_eq!(e.key, "tires.front");
        let s: TireSpecs = toml::from_str("front = \"missing.tir\"\n").unwrap();
        let e = s.load(None, Path::new("/nonexistent-dir")).unwrap_err();
        assert!(e.message.contains("cannot read `/nonexistent-dir/missing.tir`"), "{}", e.message);
    }
}
