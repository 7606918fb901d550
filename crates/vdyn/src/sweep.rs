//! Batch runs: parameter grids and Monte Carlo samples, split into disjoint shards.
//!
//! A sweep varies named quantities between bounds:
//! - `init.<state>`: a component of the initial state (by the model's state name),
//! - `input.<input>`: a constant input (by the model's input name),
//! - `vehicle.<parameter>`: a vehicle parameter by its key path in the vehicle file
//!   (`vehicle.mass`, `vehicle.multibody.sprung_mass`, `vehicle.tire.p_dy1`).
//!
//! **Grid** (the default): each variation takes `runs` evenly spaced values from LO to HI
//! inclusive; several variations form the full grid (the first varies slowest), `runs^k` runs.
//! **Monte Carlo** (`uniform` or `normal`): `runs` runs in all; each draws every variation
//! independently, uniformly in [LO, HI], or normally with mean (LO + HI)/2 and standard deviation
//! (HI − LO)/4 (so LO..HI is the ±2σ band, 95 %).
//!
//! Every run's values depend only on the plan, the seed and the run's index — never on the thread
//! that runs it or the shard it falls in — so a sweep is reproducible byte for byte whatever the
//! thread count, and shards merge into exactly the unsharded result. Shard K of N (1-based) holds
//! the runs whose index i satisfies i mod N = K − 1, which balances slow and fast corners of a grid.

use crate::Vehicle;
use crate::lane_engine::Engine;
use crate::models::ModelInfo;
use crate::sim::job::{JobError, Prepared, initial_state, run_kind_keeping, run_kind_lanes};
use crate::sim::{CORE_DIMENSIONS, CORE_NAMES, Control, Initial, Recorded, Rows, RunSpec, Summary};
use crate::units::{Dimension, UnitContext, parse_any, parse_quantity};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// Errors of sweep specifications. The messages name the variation, the run count or the shard
/// as given; a front end adds the option or key it read them from.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SweepError {
    /// A variation's text is not `NAME=LO..HI`.
    #[error("`{text}`: expected NAME=LO..HI, e.g. `init.v=10m/s..30m/s` or `vehicle.mass=1200kg..1600kg`")]
    BadVary {
        /// The text given.
        text: String,
    },
    /// The name does not start with one of the three prefixes.
    #[error("`{name}`: the name must start with `init.`, `input.` or `vehicle.`")]
    BadTarget {
        /// The name given.
        name: String,
    },
    /// The same quantity is varied twice.
    #[error("`{name}` is given twice")]
    Duplicate {
        /// The name.
        name: String,
    },
    /// The run count is zero or the grid is too large.
    #[error("{runs} runs: {why}")]
    BadRuns {
        /// The count given.
        runs: usize,
        /// Why it is refused.
        why: &'static str,
    },
    /// A shard spec is not `K/N` with 1 ≤ K ≤ N.
    #[error("shard `{text}`: expected K/N with 1 <= K <= N, e.g. `3/8`")]
    BadShard {
        /// The text given.
        text: String,
    },
    /// A variation cannot be applied to the base run: an unknown state or input, a bound in the
    /// wrong unit, a vehicle key that does not exist. Displayed as `NAME: why`.
    #[error("{name}: {message}")]
    Variation {
        /// The variation's name (`init.v`).
        name: String,
        /// Why it is refused.
        message: String,
    },
    /// The base run cannot start (its model has no initialisation from the core state, or the
    /// state has the wrong length).
    #[error(transparent)]
    Base(#[from] JobError),
    /// A sweep file could not be read.
    #[error("cannot read sweep `{origin}`: {message}")]
    Io {
        /// The file name.
        origin: String,
        /// The operating system's reason.
        message: String,
    },
    /// A sweep file has a syntax error, an unknown key or a wrong type:
    /// `file:line:column: message`, with "did you mean" for a mistyped key.
    #[error("{message}")]
    Parse {
        /// The file name.
        origin: String,
        /// The whole message, starting with the origin, line and column.
        message: String,
    },
    /// A bound is not finite, or the normal distribution has HI < LO.
    #[error("`{name}`: bounds {lo}..{hi} must be finite")]
    BadBounds {
        /// The name.
        name: String,
        /// Lower bound (SI).
        lo: f64,
        /// Upper bound (SI).
        hi: f64,
    },
}

/// What a variation changes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Target {
    /// A component of the initial state, by state name.
    Init(String),
    /// A constant input, by input name.
    Input(String),
    /// A vehicle parameter, by key path (`multibody.sprung_mass`).
    Vehicle(String),
}

impl Target {
    /// Parses `init.x`, `input.x` or `vehicle.x.y`.
    pub fn parse(name: &str) -> Result<Target, SweepError> {
        let bad = || SweepError::BadTarget { name: name.to_string() };
        let (prefix, rest) = name.split_once('.').ok_or_else(bad)?;
        if rest.is_empty() {
            return Err(bad());
        }
        match prefix {
            "init" => Ok(Target::Init(rest.to_string())),
            "input" => Ok(Target::Input(rest.to_string())),
            "vehicle" => Ok(Target::Vehicle(rest.to_string())),
            _ => Err(bad()),
        }
    }
}

/// One varied quantity with its bounds (SI).
#[derive(Debug, Clone, PartialEq)]
pub struct Variation {
    /// The full name as given (`init.v`), used as the summary column name.
    pub name: String,
    /// What it changes.
    pub target: Target,
    /// Lower bound (SI).
    pub lo: f64,
    /// Upper bound (SI).
    pub hi: f64,
}

/// Splits `NAME=LO..HI` into its three texts (units are parsed by the caller, who knows the
/// dimension of NAME).
pub fn split_vary(text: &str) -> Result<(&str, &str, &str), SweepError> {
    let bad = || SweepError::BadVary { text: text.to_string() };
    let (name, range) = text.split_once('=').ok_or_else(bad)?;
    let (lo, hi) = range.split_once("..").ok_or_else(bad)?;
    let (name, lo, hi) = (name.trim(), lo.trim(), hi.trim());
    if name.is_empty() || lo.is_empty() || hi.is_empty() {
        return Err(bad());
    }
    Ok((name, lo, hi))
}

/// How runs are placed in the space of variations (`grid`, `uniform` or `normal` in sweep files
/// and on the command line).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Sampling {
    /// A full linear grid, `runs` values per variation.
    #[default]
    Grid,
    /// Monte Carlo, uniform in [LO, HI].
    Uniform,
    /// Monte Carlo, normal with mean (LO+HI)/2 and σ = (HI−LO)/4.
    Normal,
}

impl Sampling {
    /// Every sampling, in the order of the docs.
    pub const ALL: [Sampling; 3] = [Sampling::Grid, Sampling::Uniform, Sampling::Normal];

    /// The name in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Sampling::Grid => "grid",
            Sampling::Uniform => "uniform",
            Sampling::Normal => "normal",
        }
    }

    /// One line on what the sampling does.
    pub fn description(self) -> &'static str {
        match self {
            Sampling::Grid => "Full linear grid",
            Sampling::Uniform => "Monte Carlo, uniform in [LO, HI]",
            Sampling::Normal => "Monte Carlo, normal: mean (LO+HI)/2, σ = (HI−LO)/4",
        }
    }
}

impl std::fmt::Display for Sampling {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Sampling {
    type Err = String;

    /// Parses `grid`, `uniform` or `normal`; the error lists them.
    fn from_str(text: &str) -> Result<Sampling, String> {
        Sampling::ALL
            .into_iter()
            .find(|s| s.name() == text)
            .ok_or_else(|| format!("`{text}` is not one of grid, uniform, normal"))
    }
}

/// A disjoint slice of a sweep: shard `index` (1-based) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// K, 1-based.
    pub index: usize,
    /// N.
    pub count: usize,
}

impl Shard {
    /// The whole sweep as one shard.
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Parses `K/N`.
    pub fn parse(text: &str) -> Result<Shard, SweepError> {
        let bad = || SweepError::BadShard { text: text.to_string() };
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let index: usize = k.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if index == 0 || count == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    /// Whether run `i` (0-based) belongs to this shard.
    pub fn contains(&self, i: usize) -> bool {
        i % self.count == self.index - 1
    }
}

/// The most runs one sweep may plan (a typo guard: 10 variations × 100 runs is not a grid).
pub const MAX_RUNS: usize = 100_000_000;

/// A sweep: the variations, how they are sampled, how many runs, and the seed.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPlan {
    /// The varied quantities, in the order given.
    pub variations: Vec<Variation>,
    /// Grid or Monte Carlo.
    pub sampling: Sampling,
    /// Grid: values per variation; Monte Carlo: runs in all.
    pub runs: usize,
    /// Seed of the Monte Carlo draws.
    pub seed: u64,
}

impl SweepPlan {
    /// Checks the plan: names distinct, bounds finite, run count positive and not absurd.
    pub fn new(
        variations: Vec<Variation>,
        sampling: Sampling,
        runs: usize,
        seed: u64,
    ) -> Result<SweepPlan, SweepError> {
        if runs == 0 {
            return Err(SweepError::BadRuns { runs, why: "expected at least 1 run" });
        }
        for (i, v) in variations.iter().enumerate() {
            if variations[..i].iter().any(|w| w.name == v.name) {
                return Err(SweepError::Duplicate { name: v.name.clone() });
            }
            if !(v.lo.is_finite() && v.hi.is_finite()) {
                return Err(SweepError::BadBounds { name: v.name.clone(), lo: v.lo, hi: v.hi });
            }
        }
        let plan = SweepPlan { variations, sampling, runs, seed };
        if plan.checked_len().is_none_or(|n| n > MAX_RUNS) {
            return Err(SweepError::BadRuns { runs, why: "the full grid would exceed 100 million runs" });
        }
        Ok(plan)
    }

    fn checked_len(&self) -> Option<usize> {
        match self.sampling {
            Sampling::Grid => {
                let k = u32::try_from(self.variations.len()).ok()?;
                self.runs.checked_pow(k)
            }
            Sampling::Uniform | Sampling::Normal => Some(self.runs),
        }
    }

    /// Total number of runs of the sweep (all shards).
    pub fn len(&self) -> usize {
        self.checked_len().unwrap_or(0)
    }

    /// True when the sweep has no runs (never, for a plan built by [`SweepPlan::new`]).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The values (SI) of every variation for run `index` (0-based), in variation order.
    pub fn values(&self, index: usize) -> Vec<f64> {
        match self.sampling {
            Sampling::Grid => {
                // Mixed radix, the first variation the most significant digit.
                let mut rest = index;
                let mut digits = vec![0usize; self.variations.len()];
                for d in digits.iter_mut().rev() {
                    *d = rest % self.runs;
                    rest /= self.runs;
                }
                self.variations
                    .iter()
                    .zip(digits)
                    .map(|(v, d)| {
                        if self.runs == 1 {
                            0.5 * (v.lo + v.hi)
                        } else {
                            // lo + (hi − lo)·d/(n − 1), exact at both ends.
                            let f = d as f64 / (self.runs - 1) as f64;
                            if d + 1 == self.runs { v.hi } else { v.lo + (v.hi - v.lo) * f }
                        }
                    })
                    .collect()
            }
            Sampling::Uniform | Sampling::Normal => {
                let mut rng = SplitMix64::for_run(self.seed, index as u64);
                self.variations
                    .iter()
                    .map(|v| match self.sampling {
                        Sampling::Normal => {
                            0.5 * (v.lo + v.hi) + 0.25 * (v.hi - v.lo) * rng.standard_normal()
                        }
                        _ => v.lo + (v.hi - v.lo) * rng.unit(),
                    })
                    .collect()
            }
        }
    }

    /// The run indices of a shard, in increasing order.
    pub fn shard_indices(&self, shard: Shard) -> impl Iterator<Item = usize> + '_ {
        (shard.index - 1..self.len()).step_by(shard.count)
    }
}

/// Runs per variation (grid) or in all (Monte Carlo) when neither the caller nor the file says.
pub const DEFAULT_RUNS: usize = 5;
/// Monte Carlo seed when neither the caller nor the file says.
pub const DEFAULT_SEED: u64 = 1;

/// One variation as written: its name and its bounds as text with units (`60 km/h`); a bare
/// number is SI. [`Sweep::new`] reads the bounds in the unit of the varied quantity.
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VarySpec {
    /// `init.<state>`, `input.<input>` or `vehicle.<key>`.
    pub name: String,
    /// Lower bound.
    #[serde(deserialize_with = "bound_text")]
    pub lo: String,
    /// Upper bound.
    #[serde(deserialize_with = "bound_text")]
    pub hi: String,
}

impl VarySpec {
    /// Parses `NAME=LO..HI` ([`split_vary`]).
    ///
    /// # Errors
    ///
    /// [`SweepError::BadVary`] when the text is not of that form.
    pub fn parse(text: &str) -> Result<VarySpec, SweepError> {
        let (name, lo, hi) = split_vary(text)?;
        Ok(VarySpec { name: name.to_string(), lo: lo.to_string(), hi: hi.to_string() })
    }
}

/// A bound written as a string (`"60 km/h"`) or a bare number (SI), kept as text.
fn bound_text<'de, D: serde::Deserializer<'de>>(d: D) -> Result<String, D::Error> {
    Ok(match toml::Value::deserialize(d)? {
        toml::Value::String(s) => s,
        other => other.to_string(),
    })
}

/// A sweep file (TOML): the scenario to vary, the variations and the sampling.
///
/// ```toml
/// scenario = "../scenarios/step-steer.toml"   # relative to the sweep file
/// runs = 5                                    # grid: values per variation; Monte Carlo: runs
/// sample = "grid"                             # grid | uniform | normal
/// seed = 1                                    # Monte Carlo seed
///
/// [[vary]]
/// name = "init.v"
/// lo = "60 km/h"
/// hi = "120 km/h"
/// ```
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// The scenario file; after [`SweepFile::load`], resolved against the sweep file's directory.
    pub scenario: PathBuf,
    /// Grid values per variation, or Monte Carlo runs.
    #[serde(default)]
    pub runs: Option<usize>,
    /// How runs are placed.
    #[serde(default)]
    pub sample: Option<Sampling>,
    /// Monte Carlo seed.
    #[serde(default)]
    pub seed: Option<u64>,
    /// The variations.
    pub vary: Vec<VarySpec>,
    /// The line and column (1-based) of each `[[vary]]` table's `name` value, in file order
    /// ([`SweepFile::load`]).
    #[serde(skip)]
    name_positions: Vec<Option<(usize, usize)>>,
}

/// The line and column of the `name` value of each `[[vary]]` table of a sweep file's text.
fn vary_name_positions(text: &str) -> Vec<Option<(usize, usize)>> {
    let Ok(root) = toml::de::DeTable::parse(text) else { return Vec::new() };
    let Some((_, vary)) = root.get_ref().iter().find(|(k, _)| k.get_ref() == "vary") else {
        return Vec::new();
    };
    let toml::de::DeValue::Array(tables) = vary.get_ref() else { return Vec::new() };
    tables
        .iter()
        .map(|t| match t.get_ref() {
            toml::de::DeValue::Table(table) => table
                .iter()
                .find(|(k, _)| k.get_ref() == "name")
                .map(|(_, v)| crate::suggest::line_column(text, v.span().start)),
            _ => None,
        })
        .collect()
}

impl SweepFile {
    /// The line and column of the `name = "..."` of the first `[[vary]]` table that varies
    /// `name`, for errors about that variation.
    pub fn vary_position(&self, name: &str) -> Option<(usize, usize)> {
        let i = self.vary.iter().position(|v| v.name == name)?;
        self.name_positions.get(i).copied().flatten()
    }

    /// Reads a sweep file; its `scenario` is resolved against the file's directory.
    ///
    /// # Errors
    ///
    /// [`SweepError::Io`] when it cannot be read, [`SweepError::Parse`] with `file:line:column`
    /// for syntax, unknown keys and wrong types.
    pub fn load(path: &Path) -> Result<SweepFile, SweepError> {
        let origin = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| SweepError::Io { origin: origin.clone(), message: e.to_string() })?;
        SweepFile::from_toml(&text, &origin, path.parent().unwrap_or(Path::new(".")))
    }

    /// Parses sweep-file text; `origin` names it in errors and a relative `scenario` path is
    /// resolved against `base` (the folder a file of this text would be in).
    ///
    /// # Errors
    ///
    /// [`SweepError::Parse`] with `origin:line:column` for syntax, unknown keys and wrong types.
    ///
    /// ```
    /// use std::path::Path;
    /// use vdyn::sweep::SweepFile;
    /// let text = "scenario = \"step.toml\"\nruns = 3\n[[vary]]\nname = \"init.v\"\nlo = \"10 m/s\"\nhi = \"20 m/s\"\n";
    /// let file = SweepFile::from_toml(text, "inline", Path::new("examples"))?;
    /// assert_eq!(file.scenario, Path::new("examples").join("step.toml"));
    /// assert_eq!((file.runs, file.vary.len()), (Some(3), 1));
    /// let e = SweepFile::from_toml("scenario = \"a.toml\"\nvary = []\nrun = 3\n", "inline", Path::new("."));
    /// assert!(e.unwrap_err().to_string().starts_with("inline:3:1: unknown key `run`"));
    /// # Ok::<(), vdyn::sweep::SweepError>(())
    /// ```
    pub fn from_toml(text: &str, origin: &str, base: &Path) -> Result<SweepFile, SweepError> {
        let mut file: SweepFile = toml::from_str(text).map_err(|e| SweepError::Parse {
            message: crate::suggest::describe_toml_error(origin, text, &e),
            origin: origin.to_string(),
        })?;
        file.scenario = base.join(&file.scenario);
        file.name_positions = vary_name_positions(text);
        Ok(file)
    }
}

/// A sweep ready to run: the base run (vehicle, model, initial condition, run description), the
/// variations resolved against it, and the plan.
#[derive(Debug, Clone)]
pub struct Sweep {
    vehicle: Vehicle,
    prepared: Prepared,
    /// The full initial state of the base run (a core state resolved through the model's init).
    state0: Vec<f64>,
    /// The 7-value core state when the base run starts from one.
    core: Option<[f64; 7]>,
    info: &'static ModelInfo,
    gravity: f64,
    plan: SweepPlan,
    /// The dimension of each variation's values, where known.
    dims: Vec<Option<Dimension>>,
}

impl Sweep {
    /// Resolves the variations against the base run and builds the plan. Bounds are read in the
    /// unit of the varied quantity (the model's state or input, a core-state component, or the
    /// vehicle file's key), with `units` giving the value of `g` and the gravity of the runs.
    ///
    /// # Errors
    ///
    /// [`SweepError::Base`] when the base run cannot start; [`SweepError::Variation`] naming the
    /// variation for an unknown state, input or vehicle key, an input that is not constant, or
    /// a bound in the wrong unit; the errors of [`SweepPlan::new`].
    pub fn new(
        vehicle: Vehicle,
        prepared: Prepared,
        vary: &[VarySpec],
        sampling: Sampling,
        runs: usize,
        seed: u64,
        units: &UnitContext,
    ) -> Result<Sweep, SweepError> {
        let info = prepared.kind.info();
        let state0 = crate::with_model!(prepared.kind, &vehicle, |model| {
            initial_state(&model, &prepared.initial).map(|x| AsRef::<[f64]>::as_ref(&x).to_vec())
        })
        .map_err(JobError::from)?
        .map_err(JobError::from)?;
        let core = match &prepared.initial {
            Initial::Core(c) => Some(*c),
            Initial::State(_) => None,
        };
        let mut sweep = Sweep {
            vehicle,
            prepared,
            state0,
            core,
            info,
            gravity: units.gravity,
            plan: SweepPlan { variations: Vec::new(), sampling, runs, seed },
            dims: Vec::new(),
        };
        let (variations, dims): (Vec<_>, Vec<_>) = vary
            .iter()
            .map(|v| sweep.variation(v, units))
            .collect::<Result<Vec<_>, _>>()?
            .into_iter()
            .unzip();
        sweep.plan = SweepPlan::new(variations, sampling, runs, seed)?;
        sweep.dims = dims;
        Ok(sweep)
    }

    /// The plan: variations in SI, sampling, run count, seed.
    pub fn plan(&self) -> &SweepPlan {
        &self.plan
    }

    /// The base run's vehicle.
    pub fn vehicle(&self) -> &Vehicle {
        &self.vehicle
    }

    /// Resolves one variation's target and reads its bounds in the target's unit; with the
    /// dimension of its values where known (a vehicle key's from its bounds' unit).
    fn variation(
        &self,
        spec: &VarySpec,
        units: &UnitContext,
    ) -> Result<(Variation, Option<Dimension>), SweepError> {
        let name = spec.name.as_str();
        let fail = |message: String| SweepError::Variation { name: name.to_string(), message };
        let bound = |text: &str, dim: Option<Dimension>| {
            match dim {
                Some(d) => parse_quantity(text, d, units),
                None => parse_any(text, units).map(|(v, _)| v),
            }
            .map_err(|e| fail(e.to_string()))
        };
        let target = Target::parse(name)?;
        let info = &self.info;
        let names = |signals: &[crate::models::Channel]| {
            signals.iter().map(|s| s.name).collect::<Vec<_>>().join(", ")
        };
        let hint = |word: &str, signals: &[crate::models::Channel]| {
            crate::suggest::did_you_mean(word, signals.iter().map(|s| s.name))
                .map(|c| format!(", did you mean `{c}`?"))
                .unwrap_or_default()
        };
        let dim = match &target {
            Target::Init(state) if self.core.is_some() && CORE_NAMES.contains(&state.as_str()) => {
                CORE_NAMES.iter().position(|c| c == state).map(|j| CORE_DIMENSIONS[j])
            }
            Target::Init(state) => {
                let sig = info.states.iter().find(|s| s.name == state).ok_or_else(|| {
                    fail(format!(
                        "model `{}` has no state `{state}`{} (states: {})",
                        info.name,
                        hint(state, info.states),
                        names(info.states)
                    ))
                })?;
                sig.dimension()
            }
            Target::Input(input) => {
                if !matches!(self.prepared.spec.control, Control::Raw(_)) {
                    return Err(fail(
                        "this run's inputs come from a maneuver or the driver, not constant inputs".into(),
                    ));
                }
                let j = info.inputs.iter().position(|s| s.name == input).ok_or_else(|| {
                    fail(format!(
                        "model `{}` has no input `{input}`{} (inputs: {})",
                        info.name,
                        hint(input, info.inputs),
                        names(info.inputs)
                    ))
                })?;
                info.input_roles.get(j).map(|r| r.dimension())
            }
            Target::Vehicle(key) => {
                // The vehicle file's own field checks the dimension of a bound written with a
                // unit; a bare number is SI and is checked when it is set.
                let mut written = None;
                for text in [&spec.lo, &spec.hi] {
                    let unit = parse_any(text, units)
                        .ok()
                        .map(|(_, d)| d)
                        .filter(|d| *d != Dimension::Dimensionless);
                    written = written.or(unit);
                    if unit.is_some() {
                        self.vehicle
                            .with_parameter_text(key, text, units)
                            .map_err(|e| fail(e.to_string()))?;
                    } else {
                        let v = bound(text, None)?;
                        self.vehicle.with_parameter(key, v).map_err(|e| fail(e.to_string()))?;
                    }
                }
                let (lo, hi) = (bound(&spec.lo, None)?, bound(&spec.hi, None)?);
                return Ok((Variation { name: name.to_string(), target, lo, hi }, written));
            }
        };
        let (lo, hi) = (bound(&spec.lo, dim)?, bound(&spec.hi, dim)?);
        Ok((Variation { name: name.to_string(), target, lo, hi }, dim))
    }

    /// The summary's column names: `run`, the variations, `status`, `final.<state>` for each of
    /// the model's states, then [`METRICS`].
    pub fn columns(&self) -> Vec<String> {
        let mut cols: Vec<String> = vec!["run".into()];
        cols.extend(self.plan.variations.iter().map(|v| v.name.clone()));
        cols.push("status".into());
        cols.extend(self.info.states.iter().map(|s| format!("final.{}", s.name)));
        cols.extend(METRICS.iter().map(|m| m.to_string()));
        cols
    }

    /// The SI unit of each column of [`Sweep::columns`] (`"1"` for a dimensionless number, `""`
    /// for the run index, the status, the stop reason and the counts). A vehicle parameter varied
    /// between bare numbers has `None`: its values are in the key's SI unit, which the sweep does
    /// not know; written with units (`"1000 kg"`), the unit is theirs.
    ///
    /// ```
    /// use vdyn::sim::{Scenario, job::prepare};
    /// use vdyn::sweep::{Sampling, Sweep, VarySpec};
    /// use vdyn::UnitContext;
    /// let text = "vehicle = \"bmw-320i\"\nmodel = \"ks\"\nduration = \"1 s\"\ninputs = [0.0, 0.0]\n";
    /// let scenario = Scenario::from_toml(text, "inline", &UnitContext::default())?;
    /// let vehicle = scenario.load_vehicle()?;
    /// let prepared = prepare(&scenario, &vehicle, "inline")?;
    /// let vary = [VarySpec::parse("init.v=10m/s..20m/s")?, VarySpec::parse("vehicle.mass=1t..2t")?];
    /// let sweep = Sweep::new(vehicle, prepared, &vary, Sampling::Grid, 2, 1, &UnitContext::default())?;
    /// let units = sweep.column_units();
    /// assert_eq!(units.len(), sweep.columns().len());
    /// assert_eq!(&units[..4], &[Some(""), Some("m/s"), Some("kg"), Some("")]);
    /// assert_eq!(units.last(), Some(&Some("")));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn column_units(&self) -> Vec<Option<&'static str>> {
        let mut units: Vec<Option<&'static str>> = vec![Some("")];
        units.extend(self.dims.iter().map(|d| d.map(Dimension::si_unit)));
        units.push(Some(""));
        units.extend(self.info.states.iter().map(|s| Some(s.unit)));
        units.extend(METRIC_UNITS.iter().map(|u| Some(*u)));
        units
    }

    /// Runs member `index` (0-based) of the sweep: applies its values to the base run (a varied
    /// core state re-runs the model's initialisation, so that derived states such as the wheel
    /// speeds of `mb` stay consistent) and simulates it.
    ///
    /// # Errors
    ///
    /// The run's [`JobError`]: a vehicle parameter out of range, a model that cannot start, a
    /// diverging state.
    pub fn run_member(&self, index: usize) -> Result<Recorded, JobError> {
        self.run_values(&self.plan.values(index), Rows::All)
    }

    fn run_values(&self, values: &[f64], keep: Rows) -> Result<Recorded, JobError> {
        let (vehicle, initial, spec) = self.member(values)?;
        run_kind_keeping(self.prepared.kind, &vehicle, &initial, &spec, self.gravity, keep)
    }

    /// The vehicle, initial state and run of the member with `values`.
    fn member(&self, values: &[f64]) -> Result<(std::borrow::Cow<'_, Vehicle>, Initial, RunSpec), JobError> {
        let mut vehicle = std::borrow::Cow::Borrowed(&self.vehicle);
        let mut spec = self.prepared.spec.clone();
        let mut core = self.core;
        let mut core_changed = false;
        let mut state_overrides: Vec<(usize, f64)> = Vec::new();
        for (v, value) in self.plan.variations.iter().zip(values) {
            match &v.target {
                Target::Init(name) => match (core.as_mut(), CORE_NAMES.iter().position(|c| c == name)) {
                    (Some(c), Some(j)) => {
                        c[j] = *value;
                        core_changed = true;
                    }
                    _ => {
                        if let Some(j) = self.info.states.iter().position(|s| s.name == name) {
                            state_overrides.push((j, *value));
                        }
                    }
                },
                Target::Input(name) => {
                    if let (Some(j), Control::Raw(u)) =
                        (self.info.inputs.iter().position(|s| s.name == name), &mut spec.control)
                    {
                        u[j] = *value;
                    }
                }
                Target::Vehicle(key) => {
                    vehicle = std::borrow::Cow::Owned(vehicle.with_parameter(key, *value)?)
                }
            }
        }
        let mut state = match core {
            Some(c) if core_changed => crate::with_model!(self.prepared.kind, &vehicle, |model| {
                initial_state(&model, &Initial::Core(c)).map(|x| AsRef::<[f64]>::as_ref(&x).to_vec())
            })??,
            _ => self.state0.clone(),
        };
        for (j, value) in state_overrides {
            state[j] = value;
        }
        Ok((vehicle, Initial::State(state), spec))
    }
}

/// The metric columns of the summary, after the final state.
pub const METRICS: [&str; 10] = [
    "end_time_s",
    "stop_reason",
    "peak_lat_accel_mps2",
    "peak_yaw_rate_radps",
    "final_speed_mps",
    "distance_m",
    "cones_hit",
    "max_path_error_m",
    "rms_path_error_m",
    "steps",
];

/// The SI unit of each of [`METRICS`] (`""` for the stop reason and the counts).
pub const METRIC_UNITS: [&str; 10] = ["s", "", "m/s^2", "rad/s", "m/s", "m", "", "m", "m", ""];

/// Settings of [`run`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SweepOptions {
    /// The slice of the sweep to run ([`Shard::ALL`] by default).
    pub shard: Shard,
    /// The engine of the members the lane engine can run ([`crate::sim::simulate_lanes`]): by
    /// default the best level of this CPU ([`Engine::detect`]); [`Engine::Scalar`] runs every
    /// member on the scalar engine, the reference. The front ends take it from `VDYN_SIMD`
    /// ([`Engine::from_env`]).
    pub engine: Engine,
}

impl Default for SweepOptions {
    fn default() -> Self {
        SweepOptions { shard: Shard::ALL, engine: Engine::detect() }
    }
}

impl Default for Shard {
    fn default() -> Self {
        Shard::ALL
    }
}

/// What a front end hears of a running sweep. Every method is called from the worker thread
/// that runs the member, so an observer is `Sync`; the defaults do nothing.
pub trait SweepObserver: Sync {
    /// Checked before each member starts: `true` skips the members not started yet (Ctrl-C).
    fn stop_requested(&self) -> bool {
        false
    }

    /// Whether [`SweepObserver::finished`] reads the runs' rows (e.g. to write them). When it does
    /// not, the members run keeping their last row only ([`Rows::Last`]), which leaves the
    /// summary as it is and saves building the table; the default is `true`.
    fn needs_rows(&self) -> bool {
        true
    }

    /// A member's run has finished (e.g. to write its CSV); its rows are all of them, or only the
    /// last when [`SweepObserver::needs_rows`] is false. An `Err(text)` becomes the member's
    /// status in the summary instead of `ok`.
    fn finished(&self, index: usize, run: &Recorded) -> Result<(), String> {
        let _ = (index, run);
        Ok(())
    }

    /// A member is done (finished or failed), after [`SweepObserver::finished`].
    fn done(&self, index: usize) {
        let _ = index;
    }
}

/// The observer that hears nothing (and reads no rows).
impl SweepObserver for () {
    fn needs_rows(&self) -> bool {
        false
    }
}

/// One member's result, as it goes into the summary.
#[derive(Debug, Clone, PartialEq)]
pub struct MemberResult {
    /// The run index (0-based, over the whole sweep).
    pub index: usize,
    /// The varied values (SI), in variation order.
    pub values: Vec<f64>,
    /// The run's final state and summary, or why it failed.
    pub outcome: Result<MemberRun, String>,
}

impl MemberResult {
    /// The warnings of a run that finished (a wheel lift, a jack-knife, a lateral acceleration no
    /// tyre gives), in words; none for a run that failed. The summary's columns do not carry
    /// them, so the front ends list them beside it.
    pub fn warnings(&self) -> Vec<String> {
        match &self.outcome {
            Ok(run) => run.summary.warnings.iter().map(ToString::to_string).collect(),
            Err(_) => Vec::new(),
        }
    }
}

/// A member run that finished.
#[derive(Debug, Clone, PartialEq)]
pub struct MemberRun {
    /// The state in the last recorded row, in model order.
    pub final_state: Option<Vec<f64>>,
    /// The run's summary.
    pub summary: Summary,
    /// The observer's complaint ([`SweepObserver::finished`]), shown as the status.
    pub note: Option<String>,
}

/// The result of [`run`]: one row per member run, in run order.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepResult {
    /// Column names of the summary ([`Sweep::columns`]).
    pub columns: Vec<String>,
    /// The members that ran, in increasing index.
    pub members: Vec<MemberResult>,
    /// The members of the shard (more than `members.len()` when stopped early).
    pub planned: usize,
    /// The runs of the whole sweep, all shards.
    pub total: usize,
    states: usize,
}

impl SweepResult {
    /// Whether the sweep was stopped before every member of the shard ran.
    pub fn interrupted(&self) -> bool {
        self.members.len() < self.planned
    }

    /// The summary CSV: the header, then one line per member. A failed run keeps its row, with
    /// `error: ...` as its status and the other fields empty. Numbers are written as in the run
    /// file ([`crate::sim::run_file::format_value`]): shortest round-trip digits, `1e-14` rather
    /// than fourteen zeros, never `-0`.
    pub fn to_csv(&self) -> String {
        let num = crate::sim::run_file::format_value;
        let mut text = self.columns.join(",") + "\n";
        for m in &self.members {
            let mut row: Vec<String> = vec![m.index.to_string()];
            row.extend(m.values.iter().map(|v| num(*v)));
            match &m.outcome {
                Ok(run) => {
                    row.push(run.note.as_deref().map_or_else(|| "ok".to_string(), csv_field));
                    for j in 0..self.states {
                        let v = run.final_state.as_ref().and_then(|x| x.get(j));
                        row.push(v.map_or_else(String::new, |v| num(*v)));
                    }
                    let s = &run.summary;
                    let opt = |v: Option<f64>| v.map_or_else(String::new, num);
                    row.extend([
                        num(s.end_time_s),
                        s.stop_reason.to_string(),
                        num(s.peak_lat_accel_mps2),
                        num(s.peak_yaw_rate_radps),
                        num(s.final_speed_mps),
                        num(s.distance_m),
                        s.cones_hit.to_string(),
                        opt(s.max_path_error_m),
                        opt(s.rms_path_error_m),
                        s.steps.to_string(),
                    ]);
                }
                Err(e) => {
                    row.push(csv_field(&format!("error: {e}")));
                    row.extend(std::iter::repeat_n(String::new(), self.states + METRICS.len()));
                }
            }
            text.push_str(&row.join(","));
            text.push('\n');
        }
        text
    }
}

fn csv_field(text: &str) -> String {
    let flat = text.replace(['\n', '\r'], " ");
    if flat.contains([',', '"']) { format!("\"{}\"", flat.replace('"', "\"\"")) } else { flat }
}

/// Runs the members of `options.shard` on the current rayon thread pool (install a pool to set
/// the thread count) and collects their summary rows in run order. A member that fails keeps its
/// row with the error; the result does not depend on the thread count.
///
/// # Errors
///
/// None as a whole: a member whose run fails (a vehicle parameter out of range, a diverging
/// state) keeps its row, with the error as [`MemberResult::outcome`]; a stop requested by the
/// observer leaves [`SweepResult::interrupted`] true. The sweep's own errors are those of
/// [`Sweep::new`].
///
/// ```
/// use vdyn::sim::Scenario;
/// use vdyn::sim::job::prepare;
/// use vdyn::sweep::{Sampling, Sweep, SweepOptions, VarySpec, run};
/// use vdyn::UnitContext;
/// let text = "vehicle = \"bmw-320i\"\nmodel = \"ks\"\nduration = \"1 s\"\ninputs = [0.0, 0.0]\n";
/// let scenario = Scenario::from_toml(text, "inline", &UnitContext::default())?;
/// let vehicle = scenario.load_vehicle()?;
/// let prepared = prepare(&scenario, &vehicle, "inline")?;
/// let vary = [VarySpec::parse("init.v=10m/s..20m/s")?];
/// let sweep = Sweep::new(vehicle, prepared, &vary, Sampling::Grid, 3, 1, &UnitContext::default())?;
/// let result = run(&sweep, &SweepOptions::default(), &());
/// assert_eq!(result.members.len(), 3);
/// let distance: Vec<f64> =
///     result.members.iter().map(|m| m.outcome.as_ref().unwrap().summary.distance_m).collect();
/// assert!((distance[0] - 10.0).abs() < 1e-9 && (distance[2] - 20.0).abs() < 1e-9);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn run<O: SweepObserver + ?Sized>(sweep: &Sweep, options: &SweepOptions, observer: &O) -> SweepResult {
    use rayon::prelude::*;
    let indices: Vec<usize> = sweep.plan.shard_indices(options.shard).collect();
    let keep = if observer.needs_rows() { Rows::All } else { Rows::Last };
    let finish = |index: usize, values: Vec<f64>, outcome: Result<Recorded, JobError>| {
        let outcome = match outcome {
            Ok(rec) => {
                let note = observer.finished(index, &rec).err();
                let n = sweep.info.states.len();
                let final_state = rec.rows.last().and_then(|r| r.get(1..=n)).map(<[f64]>::to_vec);
                Ok(MemberRun { final_state, summary: rec.summary, note })
            }
            Err(e) => Err(e.to_string()),
        };
        observer.done(index);
        MemberResult { index, values, outcome }
    };
    let members: Vec<Option<MemberResult>> = match (options.engine, keep) {
        // Members in groups of the lane width, each group on the lane engine where its members
        // qualify (`sim::simulate_lanes`); a member's numbers do not depend on its group.
        (Engine::Lanes(level), Rows::Last) => indices
            .par_chunks(crate::lane_engine::W)
            .flat_map_iter(|chunk| {
                if observer.stop_requested() {
                    return chunk.iter().map(|_| None).collect::<Vec<_>>();
                }
                let values: Vec<Vec<f64>> = chunk.iter().map(|&i| sweep.plan.values(i)).collect();
                let members: Vec<_> = values.iter().map(|v| sweep.member(v)).collect();
                let outcomes = run_kind_lanes(sweep.prepared.kind, members, sweep.gravity, level);
                chunk.iter().zip(values).zip(outcomes).map(|((&i, v), o)| Some(finish(i, v, o))).collect()
            })
            .collect(),
        _ => indices
            .par_iter()
            .map(|&index| {
                if observer.stop_requested() {
                    return None;
                }
                let values = sweep.plan.values(index);
                let outcome = sweep.run_values(&values, keep);
                Some(finish(index, values, outcome))
            })
            .collect(),
    };
    SweepResult {
        columns: sweep.columns(),
        members: members.into_iter().flatten().collect(),
        planned: indices.len(),
        total: sweep.plan.len(),
        states: sweep.info.states.len(),
    }
}

/// SplitMix64 (Steele, Lea & Flood 2014): a tiny, fast generator whose output is fixed by its
/// definition, so a seed gives the same samples on every platform and in every release of vdyn.
#[derive(Debug, Clone)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator with the given seed.
    pub fn new(seed: u64) -> Self {
        SplitMix64 { state: seed }
    }

    /// An independent stream for one run: the seed and the run index mixed through one round.
    pub fn for_run(seed: u64, run: u64) -> Self {
        let mut g = SplitMix64::new(seed ^ run.wrapping_mul(0xD1B5_4A32_D192_ED03));
        let mixed = g.next_u64();
        SplitMix64::new(mixed ^ run)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1) with 53 random bits.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Standard normal by the Box–Muller transform (one of the pair; simple and exact).
    pub fn standard_normal(&mut self) -> f64 {
        // 1 − unit() is in (0, 1], so the logarithm is finite.
        let u1 = 1.0 - self.unit();
        let u2 = self.unit();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn var(name: &str, lo: f64, hi: f64) -> Variation {
        Variation { name: name.into(), target: Target::parse(name).unwrap(), lo, hi }
    }

    #[test]
    fn splitmix_matches_its_published_sequence() {
        // Reference outputs of SplitMix64 seeded with 1234567 (from the generator's definition,
        // as listed with Vigna's reference implementation).
        let mut g = SplitMix64::new(1234567);
        let want: [u64; 5] = [
            6457827717110365317,
            3203168211198807973,
            9817491932198370423,
            4593380528125082431,
            16408922859458223821,
        ];
        for w in want {
            assert_eq!(g.next_u64(), w);
        }
    }

    #[test]
    fn vary_specs_parse() {
        assert_eq!(split_vary("init.v=10m/s..30 m/s"), Ok(("init.v", "10m/s", "30 m/s")));
        assert_eq!(split_vary("vehicle.mass=-1..2"), Ok(("vehicle.mass", "-1", "2")));
        assert!(split_vary("init.v=10").is_err());
        assert!(split_vary("=1..2").is_err());
        assert_eq!(Target::parse("vehicle.tire.p_dy1"), Ok(Target::Vehicle("tire.p_dy1".into())));
        assert!(Target::parse("mass").is_err());
        assert!(Target::parse("model.v").is_err());
    }

    #[test]
    fn grid_covers_the_bounds_exactly_and_first_varies_slowest() {
        let plan =
            SweepPlan::new(vec![var("init.v", 10.0, 30.0), var("input.a", -1.0, 1.0)], Sampling::Grid, 3, 0)
                .unwrap();
        assert_eq!(plan.len(), 9);
        let all: Vec<Vec<f64>> = (0..9).map(|i| plan.values(i)).collect();
        assert_eq!(all[0], vec![10.0, -1.0]);
        assert_eq!(all[1], vec![10.0, 0.0]);
        assert_eq!(all[2], vec![10.0, 1.0]);
        assert_eq!(all[3], vec![20.0, -1.0]);
        assert_eq!(all[8], vec![30.0, 1.0]);
    }

    #[test]
    fn shards_partition_the_runs() {
        let plan = SweepPlan::new(vec![var("init.v", 0.0, 1.0)], Sampling::Grid, 10, 0).unwrap();
        let mut seen = vec![0; 10];
        for k in 1..=3 {
            for i in plan.shard_indices(Shard { index: k, count: 3 }) {
                seen[i] += 1;
            }
        }
        assert!(seen.iter().all(|&c| c == 1), "{seen:?}");
        assert_eq!(Shard::parse("2/5"), Ok(Shard { index: 2, count: 5 }));
        for bad in ["0/3", "4/3", "3", "a/b", "1/0"] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn monte_carlo_is_reproducible_and_has_the_right_moments() {
        let plan = SweepPlan::new(vec![var("init.v", 10.0, 30.0)], Sampling::Normal, 20_000, 42).unwrap();
        let xs: Vec<f64> = (0..plan.len()).map(|i| plan.values(i)[0]).collect();
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        let variance = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (xs.len() - 1) as f64;
        // Mean 20, σ = 5: the sample mean is within 4 standard errors (5/√20000 ≈ 0.035).
        assert!((mean - 20.0).abs() < 0.15, "{mean}");
        assert!((variance.sqrt() - 5.0).abs() < 0.15, "{}", variance.sqrt());
        // The same seed and index give the same value, whatever was drawn before.
        assert_eq!(plan.values(12_345), plan.values(12_345));
        let uni = SweepPlan::new(vec![var("init.v", 10.0, 30.0)], Sampling::Uniform, 5000, 7).unwrap();
        let us: Vec<f64> = (0..uni.len()).map(|i| uni.values(i)[0]).collect();
        assert!(us.iter().all(|u| (10.0..30.0).contains(u)));
        let umean = us.iter().sum::<f64>() / us.len() as f64;
        assert!((umean - 20.0).abs() < 0.35, "{umean}");
    }

    /// An observer that reads every row, as `vdyn sweep --keep-runs` does.
    struct ReadsRows;

    impl SweepObserver for ReadsRows {
        fn finished(&self, _index: usize, run: &Recorded) -> Result<(), String> {
            assert!(run.rows.len() > 1, "every row is kept");
            Ok(())
        }
    }

    #[test]
    fn members_keeping_their_last_row_give_the_summary_of_members_keeping_every_row() {
        // The double lane change (the driver, its course and cones) at speeds from 40 to 90 km/h
        // and two masses, one row every step.
        let path =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/scenarios/iso3888-2-lane-change.toml");
        let units = UnitContext::default();
        let (vehicle, mut prepared) = crate::sim::job::load_scenario(&path, &units).unwrap();
        prepared.spec.duration = 3.0;
        prepared.spec.solver.record_every = 1;
        let vary = [
            VarySpec::parse("init.v=40km/h..90km/h").unwrap(),
            VarySpec::parse("vehicle.mass=1000kg..1500kg").unwrap(),
        ];
        let sweep = Sweep::new(vehicle, prepared, &vary, Sampling::Grid, 2, 1, &units).unwrap();
        let all = run(&sweep, &SweepOptions::default(), &ReadsRows);
        let last = run(&sweep, &SweepOptions::default(), &());
        assert_eq!(all, last);
        assert_eq!(all.to_csv(), last.to_csv());
        let ok: Vec<&MemberRun> = all.members.iter().filter_map(|m| m.outcome.as_ref().ok()).collect();
        assert_eq!(ok.len(), 4);
        assert!(
            ok.iter().any(|r| r.summary.cones_hit > 0)
                && ok.iter().all(|r| r.summary.max_path_error_m.is_some())
        );
    }

    #[test]
    fn bad_plans_are_refused() {
        assert!(SweepPlan::new(vec![var("init.v", 0.0, 1.0)], Sampling::Grid, 0, 0).is_err());
        assert!(
            SweepPlan::new(vec![var("init.v", 0.0, 1.0), var("init.v", 0.0, 2.0)], Sampling::Grid, 2, 0)
                .is_err()
        );
        let many: Vec<Variation> = (0..10).map(|i| var(&format!("init.s{i}"), 0.0, 1.0)).collect();
        assert!(SweepPlan::new(many, Sampling::Grid, 100, 0).is_err());
        assert!(SweepPlan::new(vec![var("init.v", f64::NAN, 1.0)], Sampling::Grid, 2, 0).is_err());
    }
}
