//! The run file: a recorded run as CSV, preceded by the metadata that says what was run, in a
//! form that pandas (`comment='#'`) and polars (`comment_prefix='#'`) read unchanged.
//!
//! This module is the one place that writes and reads the format; the command-line tool, the
//! plots and the player, and other front ends go through [`write`](fn@write) and [`read`].
//!
//! # Format, version 1
//!
//! ```text
//! # vdyn run 1
//! # meta: {"vdyn_version":"0.1.0","model":"st","vehicle":{"name":"bmw-320i",…},"integrator":"rk4","step_s":0.001,"arithmetic":"fast","units":["s","m",…]}
//! t,x,y,steer,v,yaw,yaw_rate,slip,u_steer_rate,u_accel,cg_x,…
//! 0,0,0,0,20,0,0,0,0,0,0,…
//! 0.001,0.02,0,…
//! ```
//!
//! 1. Line 1 is exactly `# vdyn run 1`: the format and its version.
//! 2. Line 2 is `# meta: ` followed by one JSON object on that line (keys below, in this order).
//! 3. Then the CSV header row (column names, comma-separated, no units: they are in `units`) and
//!    one row of numbers per sample. Further lines starting with `#` are comments and may appear
//!    anywhere after line 2; blank lines are skipped.
//!
//! | key | value |
//! |---|---|
//! | `vdyn_version` | version of the vdyn library that wrote the file |
//! | `model` | the model's name (`st`, `mb`, …; `vdyn models`) |
//! | `vehicle` | the whole vehicle as a vehicle file holds it: `name` and every parameter, SI numbers; with the rest of the metadata the file alone reproduces the run |
//! | `integrator` | `rk4`, `dopri5` or `euler` |
//! | `step_s` | integration step (fixed-step methods) or output step (dopri5) [s] |
//! | `arithmetic` | `fast` or `parity` ([`crate::models::Arithmetic`]) |
//! | `course` | only when the run had one: the [`Course`] with its cones' hit flags, in its JSON form |
//! | `units` | one unit string per column, in column order (`s`, `m`, `rad`, `m/s`, `rad/s`, `m/s^2`, `N`, …) |
//! | `record_every` | optional: a row was recorded every this many steps |
//! | `rtol`, `atol` | optional: dopri5's tolerances |
//! | `gravity_mps2` | optional: the gravity the run used [m/s²] |
//!
//! Unknown keys are errors, so a misspelt key is never silently dropped; a change of the keys'
//! meaning or a new required key is a new version.
//!
//! Numbers are written in the shortest decimal form that reads back to the same `f64` (plain
//! notation between 10⁻⁵ and 10¹⁶, `1.5e-7` style outside), so [`read`] gives back every value
//! bit for bit, with two exceptions that a reader of the text expects: a negative zero is written
//! `0`, and the time column `t` (the first column, in `s`) is written with the decimals the step
//! `step_s` implies (`0.3`, not the `0.30000000000000004` that three additions of 0.1 give) when
//! that rounding moves the time by less than 10⁻⁹ of a step; a time off the grid (a stop between
//! two samples) keeps its shortest round-trip form. Non-finite values are written `NaN`, `inf`, `-inf`. Serialization is deterministic:
//! the same run and metadata always give the same bytes.
//!
//! # Reading
//!
//! [`read`] takes a version-1 file or a plain CSV (as vdyn wrote before the format had a version,
//! or as any tool writes one): a header row whose names may carry their unit in brackets
//! (`speed [m/s]`, `speed (m/s)`), rows of numbers, `#` comment lines, of which `# key: value`
//! (or `# key = value`) lines are kept in [`RunFile::comments`]. A first line `# vdyn run N` with
//! any other `N` is an error that says which versions this vdyn reads.
//!
//! ```
//! use vdyn::Vehicle;
//! use vdyn::sim::{RunMetadata, run_file};
//!
//! let vehicle = Vehicle::preset("bmw-320i")?;
//! let meta = RunMetadata::new("st", &vehicle, "rk4", 0.001, "fast", &["s", "m/s"]);
//! let columns = ["t".to_string(), "speed".to_string()];
//! let text = run_file::write(&meta, &columns, &[[0.0, 20.0], [0.001, 19.999_999_7]])?;
//! assert!(text.starts_with("# vdyn run 1\n# meta: {\"vdyn_version\":"));
//!
//! let file = run_file::read(&text, "run.csv")?;
//! assert_eq!(file.version, Some(1));
//! assert_eq!(file.metadata.as_ref().map(|m| m.vehicle.name.as_str()), Some("bmw-320i"));
//! assert_eq!(file.units[1].as_deref(), Some("m/s"));
//! assert_eq!(file.rows[1][1], 19.999_999_7);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(clippy::indexing_slicing)]

use crate::Vehicle;
use crate::sim::course::Course;
use crate::sim::run::{Method, Recorded, SolverSettings};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// The format version this module writes (the `N` of `# vdyn run N`).
pub const VERSION: u32 = 1;

/// The first line's prefix, before the version number.
const VERSION_PREFIX: &str = "vdyn run";
/// The metadata line's prefix (after `#`).
const META_PREFIX: &str = "meta:";

/// What a run file says about its run: the JSON object of the `# meta:` line (see the module
/// docs for each key). Serializes to the same text every time (keys in declaration order).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunMetadata {
    /// Version of the vdyn library that wrote the file.
    pub vdyn_version: String,
    /// The model's name (`st`, `mb`, …).
    pub model: String,
    /// The vehicle: its name and every parameter (SI).
    pub vehicle: Vehicle,
    /// The integration method: `rk4`, `dopri5` or `euler`.
    pub integrator: String,
    /// Integration step (fixed-step methods) or output step (dopri5) [s].
    pub step_s: f64,
    /// The model's arithmetic: `fast` or `parity`.
    pub arithmetic: String,
    /// The course the run was driven on, with its cones' hit flags (driver runs only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub course: Option<Course>,
    /// One unit string per column, in column order.
    pub units: Vec<String>,
    /// A row was recorded every this many integrator steps.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub record_every: Option<usize>,
    /// Relative tolerance (dopri5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rtol: Option<f64>,
    /// Absolute tolerance (dopri5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub atol: Option<f64>,
    /// The gravity the run used [m/s²].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gravity_mps2: Option<f64>,
}

impl RunMetadata {
    /// Metadata with the required keys; `vdyn_version` is this library's version, the optional
    /// keys are unset.
    pub fn new(
        model: &str,
        vehicle: &Vehicle,
        integrator: &str,
        step_s: f64,
        arithmetic: &str,
        units: &[&str],
    ) -> RunMetadata {
        RunMetadata {
            vdyn_version: env!("CARGO_PKG_VERSION").to_string(),
            model: model.to_string(),
            vehicle: vehicle.clone(),
            integrator: integrator.to_string(),
            step_s,
            arithmetic: arithmetic.to_string(),
            course: None,
            units: units.iter().map(|u| u.to_string()).collect(),
            record_every: None,
            rtol: None,
            atol: None,
            gravity_mps2: None,
        }
    }

    /// The metadata of a simulated run: model, integrator, arithmetic, units and course from
    /// the recording, the vehicle it ran, and the step it was given [s].
    pub fn of_recorded(rec: &Recorded, vehicle: &Vehicle, step_s: f64) -> RunMetadata {
        let s = &rec.summary;
        let mut meta = RunMetadata::new(
            s.model,
            vehicle,
            &serde_name(&s.integrator),
            step_s,
            &serde_name(&s.arithmetic),
            &rec.units,
        );
        meta.course = rec.course.clone();
        meta
    }

    /// The metadata of a run simulated with `solver` at `gravity` [m/s²]: [`Self::of_recorded`]
    /// with the solver's step and recording interval, dopri5's tolerances and the gravity, as
    /// `vdyn simulate -o` writes them.
    pub fn of_run(rec: &Recorded, vehicle: &Vehicle, solver: &SolverSettings, gravity: f64) -> RunMetadata {
        let mut meta = RunMetadata::of_recorded(rec, vehicle, solver.step);
        meta.record_every = Some(solver.record_every);
        if solver.method == Method::Dopri5 {
            (meta.rtol, meta.atol) = (Some(solver.rtol), Some(solver.atol));
        }
        meta.gravity_mps2 = Some(gravity);
        meta
    }

    /// The `# meta:` line's JSON (one line, no trailing newline).
    ///
    /// # Errors
    ///
    /// [`RunFileError::Metadata`] when a number is not finite (JSON would write it as `null`,
    /// which does not read back as the number).
    pub fn to_json(&self) -> Result<String, RunFileError> {
        let numbers = [
            ("step_s", Some(self.step_s)),
            ("rtol", self.rtol),
            ("atol", self.atol),
            ("gravity_mps2", self.gravity_mps2),
        ];
        if let Some((key, Some(v))) = numbers.iter().find(|(_, v)| v.is_some_and(|v| !v.is_finite())) {
            return Err(RunFileError::Metadata {
                message: format!("`{key}` is {v}, expected a finite number"),
            });
        }
        serde_json::to_string(self).map_err(|e| RunFileError::Metadata { message: e.to_string() })
    }
}

/// The name an enum serializes to (`rk4`, `fast`), for the metadata's strings.
fn serde_name<T: Serialize>(value: &T) -> String {
    match serde_json::to_value(value) {
        Ok(serde_json::Value::String(s)) => s,
        _ => String::new(),
    }
}

/// A run file read back: metadata (for a versioned file), columns, units and rows.
#[derive(Debug, Clone, PartialEq)]
pub struct RunFile {
    /// The format version of the first line; `None` for a plain CSV.
    pub version: Option<u32>,
    /// The `# meta:` line (every versioned file has one).
    pub metadata: Option<RunMetadata>,
    /// Other `# key: value` (or `# key = value`) comment lines.
    pub comments: BTreeMap<String, String>,
    /// Column names, in file order.
    pub columns: Vec<String>,
    /// Each column's unit: from the metadata, else from the header's brackets, else `None`.
    pub units: Vec<Option<String>>,
    /// The rows, each `columns.len()` values; an empty cell reads as NaN.
    pub rows: Vec<Vec<f64>>,
    /// The 1-based file line of each row (for messages).
    pub row_lines: Vec<usize>,
}

impl RunFile {
    /// The index of a column by exact name.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// The values of column `index`, one per row (empty when there is no such column).
    pub fn values(&self, index: usize) -> Vec<f64> {
        self.rows.iter().filter_map(|r| r.get(index).copied()).collect()
    }
}

/// Errors of writing or reading a run file. Reading errors start with the file's name and, where
/// there is one, its line.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RunFileError {
    /// No header line.
    #[error("{origin}: empty run file (expected a CSV header line starting with `t`)")]
    Empty {
        /// The file name.
        origin: String,
    },
    /// A header but no data rows.
    #[error("{origin}: the run has a header but no data rows")]
    NoRows {
        /// The file name.
        origin: String,
    },
    /// A header names the same column twice.
    #[error("{origin}: column `{name}` appears twice in the header")]
    DuplicateColumn {
        /// The file name.
        origin: String,
        /// The repeated name.
        name: String,
    },
    /// A data row has the wrong number of cells.
    #[error("{origin}:{line}: {}, expected {expected} (one per header column)", crate::suggest::count(*.found, "value"))]
    RowLength {
        /// The file name.
        origin: String,
        /// The 1-based line number.
        line: usize,
        /// Cells found.
        found: usize,
        /// Cells expected.
        expected: usize,
    },
    /// A cell is not a number.
    #[error("{origin}:{line}: column `{column}`: `{text}` is not a number")]
    BadNumber {
        /// The file name.
        origin: String,
        /// The 1-based line number.
        line: usize,
        /// The column's name.
        column: String,
        /// The cell's text.
        text: String,
    },
    /// The first line names a format version this library does not read.
    #[error(
        "{origin}:1: run file format version `{found}` is not one this vdyn reads (vdyn {} reads version {VERSION}, and plain CSV without a `# vdyn run` line); a newer vdyn may have written it",
        env!("CARGO_PKG_VERSION")
    )]
    UnknownVersion {
        /// The file name.
        origin: String,
        /// What the first line gave as the version.
        found: String,
    },
    /// A `# vdyn run` line that is not the first line.
    #[error("{origin}:{line}: `# vdyn run …` must be the file's first line")]
    VersionNotFirst {
        /// The file name.
        origin: String,
        /// The 1-based line number.
        line: usize,
    },
    /// A versioned file whose second line is not the `# meta:` line.
    #[error("{origin}:{line}: expected the `# meta: {{…}}` line right after `# vdyn run {VERSION}`")]
    MissingMetadata {
        /// The file name.
        origin: String,
        /// The 1-based line number.
        line: usize,
    },
    /// A `# meta:` line in a file without the version line, or a second one.
    #[error("{origin}:{line}: a `# meta:` line belongs on line 2, after `# vdyn run {VERSION}`")]
    MisplacedMetadata {
        /// The file name.
        origin: String,
        /// The 1-based line number.
        line: usize,
    },
    /// The `# meta:` JSON is malformed, lacks a key, has an unknown one, or holds an impossible
    /// value.
    #[error("{origin}:{line}:{column}: `# meta:` {message}")]
    BadMetadata {
        /// The file name.
        origin: String,
        /// The 1-based line number.
        line: usize,
        /// The 1-based column (byte) in the line, where known (else 1).
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// The metadata's `units` do not match the header.
    #[error("{origin}:{line}: `# meta:` `units` has {units} entries but the header has {columns} columns")]
    UnitsMismatch {
        /// The file name.
        origin: String,
        /// The header's 1-based line number.
        line: usize,
        /// Entries in `units`.
        units: usize,
        /// Columns in the header.
        columns: usize,
    },
    /// Writing: a column name that would not read back as one CSV header cell.
    #[error(
        "column name `{name}` cannot be written to a run file (it must be non-empty and free of commas, quotes, line breaks and a leading `#`)"
    )]
    BadColumnName {
        /// The name.
        name: String,
    },
    /// Writing: the metadata's units, or a row, do not match the columns.
    #[error("{what} has {}, expected {expected} (one per column)", crate::suggest::count(*.found, "value"))]
    Shape {
        /// What does not match (`the metadata's units`, `row 3`).
        what: String,
        /// Values found.
        found: usize,
        /// Values expected.
        expected: usize,
    },
    /// Writing: the metadata could not be serialized (a non-finite number in it).
    #[error("the run file's metadata cannot be written: {message}")]
    Metadata {
        /// What is wrong.
        message: String,
    },
}

/// Appends `v` in the shortest form that reads back to the same bits (see the module docs); a
/// negative zero is written `0`.
fn push_number(out: &mut String, v: f64) {
    // Rust's `{}` and `{:e}` both print the shortest round-trip digits; plain notation for tiny or
    // huge magnitudes would be hundreds of characters long.
    let a = v.abs();
    let _ = if a == 0.0 {
        write!(out, "0")
    } else if !a.is_finite() || (1e-5..1e16).contains(&a) {
        write!(out, "{v}")
    } else {
        write!(out, "{v:e}")
    };
}

/// `v` as the run file writes it: the shortest decimal that reads back to the same bits (plain
/// between 10⁻⁵ and 10¹⁶, `1.5e-7` style outside), a negative zero as `0`.
pub fn format_value(v: f64) -> String {
    let mut out = String::new();
    push_number(&mut out, v);
    out
}

/// The fewest decimals `d` ≤ 9 for which `step`·10^d is a whole number (within 10⁻⁶):
/// the resolution of a time grid with this step. `None` for a step that needs more.
pub fn step_decimals(step: f64) -> Option<usize> {
    if !(step.is_finite() && step > 0.0) {
        return None;
    }
    (0..=9).find(|&d| {
        let scaled = step * 10f64.powi(d as i32);
        (scaled - scaled.round()).abs() <= 1e-6
    })
}

/// A time `t` [s] of a grid with `step` [s] as text, as the run file writes its `t` column: with
/// the decimals the step implies ([`step_decimals`]) when that moves it by less than 10⁻⁹ of a
/// step (`0.3`, not `0.30000000000000004`), else the shortest decimal that reads back to its bits.
pub fn format_time(t: f64, step: f64) -> String {
    let mut out = String::new();
    push_time(&mut out, t, step, step_decimals(step));
    out
}

/// Appends a time `t` of a grid with `step` and `decimals` ([`step_decimals`]): rounded to those
/// decimals when that moves it by less than 10⁻⁹ of a step, else as [`push_number`].
fn push_time(out: &mut String, t: f64, step: f64, decimals: Option<usize>) {
    if let Some(d) = decimals.filter(|_| t.is_finite()) {
        let text = format!("{t:.d$}");
        let text = if text.contains('.') { text.trim_end_matches('0').trim_end_matches('.') } else { &text };
        if let Ok(r) = text.parse::<f64>()
            && (r - t).abs() <= 1e-9 * step
        {
            if r == 0.0 {
                out.push('0');
            } else {
                out.push_str(text);
            }
            return;
        }
    }
    push_number(out, t);
}

fn check_column_name(name: &str) -> Result<(), RunFileError> {
    let bad = name.is_empty()
        || name.trim() != name
        || name.starts_with('#')
        || name.contains([',', '"', '\n', '\r']);
    if bad { Err(RunFileError::BadColumnName { name: name.to_string() }) } else { Ok(()) }
}

/// Writes a version-1 run file: the version line, the metadata line, the header and the rows.
///
/// # Errors
///
/// [`RunFileError::Shape`] when the metadata's `units` or a row do not have one value per column,
/// [`RunFileError::BadColumnName`] for a name that would not read back, and
/// [`RunFileError::Metadata`] when the metadata holds a non-finite number.
pub fn write<R: AsRef<[f64]>>(
    meta: &RunMetadata,
    columns: &[String],
    rows: &[R],
) -> Result<String, RunFileError> {
    let n = columns.len();
    if meta.units.len() != n {
        return Err(RunFileError::Shape {
            what: "the metadata's `units`".to_string(),
            found: meta.units.len(),
            expected: n,
        });
    }
    for c in columns {
        check_column_name(c)?;
    }
    let json = meta.to_json()?;
    let mut out = String::with_capacity(json.len() + 64 + rows.len() * n * 12);
    let _ = writeln!(out, "# {VERSION_PREFIX} {VERSION}");
    let _ = writeln!(out, "# {META_PREFIX} {json}");
    out.push_str(&columns.join(","));
    out.push('\n');
    let time_first =
        columns.first().is_some_and(|c| c == "t") && meta.units.first().is_some_and(|u| u == "s");
    let decimals = step_decimals(meta.step_s);
    for (i, row) in rows.iter().enumerate() {
        let row = row.as_ref();
        if row.len() != n {
            return Err(RunFileError::Shape {
                what: format!("row {}", i + 1),
                found: row.len(),
                expected: n,
            });
        }
        for (j, &v) in row.iter().enumerate() {
            if j > 0 {
                out.push(',');
            }
            if j == 0 && time_first {
                push_time(&mut out, v, meta.step_s, decimals);
            } else {
                push_number(&mut out, v);
            }
        }
        out.push('\n');
    }
    Ok(out)
}

/// Writes a simulated run as a version-1 run file (see [`write`](fn@write)).
///
/// # Errors
///
/// As [`write`](fn@write).
pub fn write_recorded(rec: &Recorded, meta: &RunMetadata) -> Result<String, RunFileError> {
    write(meta, &rec.columns, &rec.rows)
}

/// Splits a plain CSV's header cell `speed [m/s]` into (`speed`, `m/s`).
fn split_unit(cell: &str) -> (String, Option<String>) {
    let cell = cell.trim().trim_matches('"').trim();
    for (open, close) in [('[', ']'), ('(', ')')] {
        if let Some(start) = cell.find(open)
            && cell.ends_with(close)
        {
            let name = cell.get(..start).unwrap_or_default().trim();
            let unit = cell.get(start + 1..cell.len() - 1).unwrap_or_default().trim();
            if !name.is_empty() {
                return (name.to_string(), (!unit.is_empty()).then(|| unit.to_string()));
            }
        }
    }
    (cell.to_string(), None)
}

/// serde_json's message without its ` at line L column C` suffix (we give the file's position).
fn json_message(e: &serde_json::Error) -> String {
    let text = e.to_string();
    match text.rfind(" at line ") {
        Some(i) => text.get(..i).unwrap_or(&text).to_string(),
        None => text,
    }
}

/// Parses the `# meta:` line `line` (number `line_no`) of a version-1 file.
fn parse_metadata(line: &str, line_no: usize, origin: &str) -> Result<RunMetadata, RunFileError> {
    let start = line.find('{').unwrap_or(line.len());
    let json = line.get(start..).unwrap_or_default();
    let bad = |column: usize, message: String| RunFileError::BadMetadata {
        origin: origin.to_string(),
        line: line_no,
        column,
        message,
    };
    let meta: RunMetadata =
        serde_json::from_str(json).map_err(|e| bad(start + e.column().max(1), json_message(&e)))?;
    meta.vehicle.validate().map_err(|e| bad(1, format!("`vehicle`: {e}")))?;
    if !(meta.step_s.is_finite() && meta.step_s > 0.0) {
        return Err(bad(1, format!("`step_s` = {} must be a positive number of seconds", meta.step_s)));
    }
    Ok(meta)
}

/// What the first `#` line of a file says about its format version.
fn version_of(comment: &str) -> Option<&str> {
    let rest = comment.trim().strip_prefix(VERSION_PREFIX)?;
    (rest.is_empty() || rest.starts_with(char::is_whitespace)).then(|| rest.trim())
}

/// Reads a run file: version 1 or a plain CSV (module docs); `origin` names the file in errors.
///
/// # Errors
///
/// [`RunFileError::UnknownVersion`] for a `# vdyn run N` line of another version; the
/// metadata errors ([`RunFileError::MissingMetadata`], [`RunFileError::BadMetadata`],
/// [`RunFileError::UnitsMismatch`], …); and the CSV errors ([`RunFileError::Empty`],
/// [`RunFileError::NoRows`], [`RunFileError::DuplicateColumn`], [`RunFileError::RowLength`],
/// [`RunFileError::BadNumber`]), each with the file's name and line.
pub fn read(text: &str, origin: &str) -> Result<RunFile, RunFileError> {
    let o = || origin.to_string();
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut version = None;
    let mut metadata = None;
    let mut comments = BTreeMap::new();
    let mut header: Option<(Vec<String>, Vec<Option<String>>, usize)> = None;
    let mut rows = Vec::new();
    let mut row_lines = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line_no = i + 1;
        let line = raw.trim();
        if let Some(comment) = line.strip_prefix('#') {
            if let Some(found) = version_of(comment) {
                if line_no != 1 {
                    return Err(RunFileError::VersionNotFirst { origin: o(), line: line_no });
                }
                if found.parse::<u32>() != Ok(VERSION) {
                    return Err(RunFileError::UnknownVersion { origin: o(), found: found.to_string() });
                }
                version = Some(VERSION);
                continue;
            }
            let is_meta = comment.trim_start().starts_with(META_PREFIX);
            match (version, line_no, is_meta) {
                (Some(_), 2, true) => {
                    metadata = Some(parse_metadata(line, line_no, origin)?);
                    continue;
                }
                (Some(_), 2, false) => {
                    return Err(RunFileError::MissingMetadata { origin: o(), line: line_no });
                }
                (_, _, true) => return Err(RunFileError::MisplacedMetadata { origin: o(), line: line_no }),
                _ => {}
            }
            if let Some((k, v)) = comment.split_once(':').or_else(|| comment.split_once('=')) {
                let key = k.trim();
                if !key.is_empty() && !key.contains(' ') {
                    comments.insert(key.to_string(), v.trim().to_string());
                }
            }
            continue;
        }
        if version.is_some() && metadata.is_none() {
            return Err(RunFileError::MissingMetadata { origin: o(), line: line_no });
        }
        if line.is_empty() {
            continue;
        }
        match &header {
            None => {
                // A versioned file's units are in the metadata: its names are taken as they are.
                let (names, units): (Vec<_>, Vec<_>) = if version.is_some() {
                    line.split(',').map(|c| (c.trim().to_string(), None)).unzip()
                } else {
                    line.split(',').map(split_unit).unzip()
                };
                for (j, n) in names.iter().enumerate() {
                    if names.get(..j).is_some_and(|before| before.contains(n)) {
                        return Err(RunFileError::DuplicateColumn { origin: o(), name: n.clone() });
                    }
                }
                header = Some((names, units, line_no));
            }
            Some((names, _, _)) => {
                let found = line.split(',').count();
                if found != names.len() {
                    return Err(RunFileError::RowLength {
                        origin: o(),
                        line: line_no,
                        found,
                        expected: names.len(),
                    });
                }
                let mut row = Vec::with_capacity(names.len());
                for (cell, name) in line.split(',').zip(names) {
                    let cell = cell.trim().trim_matches('"');
                    let value = if cell.is_empty() {
                        f64::NAN
                    } else {
                        cell.parse::<f64>().map_err(|_| RunFileError::BadNumber {
                            origin: o(),
                            line: line_no,
                            column: name.clone(),
                            text: cell.to_string(),
                        })?
                    };
                    row.push(value);
                }
                rows.push(row);
                row_lines.push(line_no);
            }
        }
    }
    if version.is_some() && metadata.is_none() {
        return Err(RunFileError::MissingMetadata { origin: o(), line: 2 });
    }
    let Some((columns, mut units, header_line)) = header else {
        return Err(RunFileError::Empty { origin: o() });
    };
    if let Some(meta) = &metadata {
        if meta.units.len() != columns.len() {
            return Err(RunFileError::UnitsMismatch {
                origin: o(),
                line: header_line,
                units: meta.units.len(),
                columns: columns.len(),
            });
        }
        units = meta.units.iter().map(|u| (!u.is_empty()).then(|| u.clone())).collect();
    }
    if rows.is_empty() {
        return Err(RunFileError::NoRows { origin: o() });
    }
    Ok(RunFile { version, metadata, comments, columns, units, rows, row_lines })
}

#[cfg(test)]
#[allow(clippy::indexing_slicing)]
mod tests {
    use super::*;
    use crate::sim::{Scenario, job};

    /// A driven run with a course (the ISO 3888-2 lane change on `st`, 1 s at 2 ms) and its
    /// metadata.
    fn lane_change() -> (Recorded, RunMetadata) {
        let text = r#"
            vehicle = "bmw-320i"
            model = "st"
            duration = "1 s"
            [integrator]
            step = "2 ms"
            [initial]
            x = "-10 m"
            v = "60 km/h"
            [driver]
            speed = "60 km/h"
            [course]
            type = "iso3888-2"
        "#;
        let scenario = Scenario::from_toml(text, "lane-change.toml", &crate::UnitContext::default()).unwrap();
        let vehicle = Vehicle::preset("bmw-320i").unwrap();
        let rec = job::run_scenario(&scenario, &vehicle, "lane-change.toml", 9.81).unwrap();
        let meta = RunMetadata::of_recorded(&rec, &vehicle, 0.002);
        (rec, meta)
    }

    fn same_bits(a: &[Vec<f64>], b: &[Vec<f64>]) -> bool {
        a.len() == b.len()
            && a.iter()
                .zip(b)
                .all(|(x, y)| x.len() == y.len() && x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits()))
    }

    #[test]
    fn a_simulated_run_reads_back_bit_for_bit_with_its_metadata() {
        let (rec, meta) = lane_change();
        assert!(rec.course.is_some() && rec.rows.len() == 501);
        let text = write_recorded(&rec, &meta).unwrap();
        let file = read(&text, "run.csv").unwrap();
        assert_eq!(file.version, Some(1));
        assert_eq!(file.columns, rec.columns);
        let untimed = |rows: &[Vec<f64>]| rows.iter().map(|r| r[1..].to_vec()).collect::<Vec<_>>();
        assert!(
            same_bits(&untimed(&file.rows), &untimed(&rec.rows)),
            "every value comes back to the same bits"
        );
        for (a, b) in file.rows.iter().zip(&rec.rows) {
            assert!((a[0] - b[0]).abs() <= 1e-9 * meta.step_s, "t {} vs {}", a[0], b[0]);
        }
        let units: Vec<Option<String>> = rec.units.iter().map(|u| Some(u.to_string())).collect();
        assert_eq!(file.units, units);
        let back = file.metadata.unwrap();
        assert_eq!(back, meta);
        // What the metadata says is the run's, not a default.
        assert_eq!(
            (back.model.as_str(), back.integrator.as_str(), back.arithmetic.as_str()),
            ("st", "rk4", "fast")
        );
        assert_eq!(back.vehicle, Vehicle::preset("bmw-320i").unwrap());
        assert_eq!(back.course, rec.course);
        assert_eq!(file.row_lines[0], 4, "rows start after the version, metadata and header lines");
    }

    #[test]
    fn the_format_is_what_pandas_and_polars_read_with_a_comment_character() {
        // pandas (`comment='#'`) and polars (`comment_prefix='#'`) skip the lines that start with
        // `#` and read the rest as a plain CSV: that holds when the first two lines are comments,
        // no other line contains `#` or a quote, and every line after them has as many cells as
        // the header.
        let (rec, meta) = lane_change();
        let text = write_recorded(&rec, &meta).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "# vdyn run 1");
        assert!(lines[1].starts_with("# meta: {") && lines[1].ends_with('}'));
        let header: Vec<&str> = lines[2].split(',').collect();
        assert_eq!(header.len(), rec.columns.len());
        for line in &lines[2..] {
            assert!(!line.contains(['#', '"']), "{line}");
            assert_eq!(line.split(',').count(), header.len(), "{line}");
        }
        assert_eq!(lines.len(), 3 + rec.rows.len());
        assert!(text.ends_with('\n'));
        // The keys in the documented order; writing again gives the same bytes.
        let order =
            ["vdyn_version", "model", "vehicle", "integrator", "step_s", "arithmetic", "course", "units"];
        let at: Vec<usize> = order.iter().map(|k| lines[1].find(&format!("\"{k}\":")).unwrap()).collect();
        assert!(at.windows(2).all(|w| w[0] < w[1]), "{at:?}");
        assert_eq!(write_recorded(&rec, &meta).unwrap(), text);
    }

    #[test]
    fn extreme_numbers_are_short_and_exact() {
        let meta = RunMetadata::new(
            "pm",
            &Vehicle::preset("bmw-320i").unwrap(),
            "euler",
            0.1,
            "parity",
            &["s", "m"],
        );
        let values = [
            0.0,
            -0.0,
            1e-300,
            f64::MIN_POSITIVE / 3.0, // subnormal
            -2.5e-7,
            1e-5,
            0.1 + 0.2,
            123456.789,
            9.999e15,
            1e16,
            f64::MAX,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        let rows: Vec<Vec<f64>> = values.iter().enumerate().map(|(i, v)| vec![i as f64, *v]).collect();
        let columns = ["t".to_string(), "x".to_string()];
        let text = write(&meta, &columns, &rows).unwrap();
        assert!(text.lines().all(|l| l.len() < 40 || l.starts_with('#')), "{text}");
        assert!(text.contains("\n2,1e-300\n") && text.contains("\n11,inf\n"), "{text}");
        assert!(text.contains("\n1,0\n"), "a negative zero is written 0: {text}");
        let unsigned_zero: Vec<Vec<f64>> =
            rows.iter().map(|r| r.iter().map(|v| if *v == 0.0 { 0.0 } else { *v }).collect()).collect();
        assert!(same_bits(&read(&text, "x.csv").unwrap().rows, &unsigned_zero));
        let nan = write(&meta, &columns, &[[0.0, f64::NAN]]).unwrap();
        assert!(read(&nan, "x.csv").unwrap().rows[0][1].is_nan());
    }

    #[test]
    fn an_unknown_version_is_a_clear_error() {
        let (rec, meta) = lane_change();
        let text = write_recorded(&rec, &meta).unwrap();
        let newer = text.replacen("# vdyn run 1", "# vdyn run 2", 1);
        let e = read(&newer, "new.csv").unwrap_err();
        assert!(matches!(&e, RunFileError::UnknownVersion { found, .. } if found == "2"), "{e:?}");
        let m = e.to_string();
        assert!(
            m.starts_with("new.csv:1: run file format version `2`") && m.contains("reads version 1"),
            "{m}"
        );
        for first in ["# vdyn run one", "# vdyn run", "#vdyn run 1.0"] {
            let e = read(&text.replacen("# vdyn run 1", first, 1), "f.csv").unwrap_err();
            assert!(matches!(e, RunFileError::UnknownVersion { .. }), "{first}: {e:?}");
        }
        // `# vdyn run` elsewhere than line 1.
        let later = format!("# a comment\n{text}");
        assert!(matches!(read(&later, "f.csv"), Err(RunFileError::VersionNotFirst { line: 2, .. })));
    }

    #[test]
    fn metadata_errors_name_the_line_and_the_key() {
        let (rec, meta) = lane_change();
        let text = write_recorded(&rec, &meta).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        let rest = lines[2..].join("\n");
        let with_meta = |m: &str| format!("# vdyn run 1\n{m}\n{rest}\n");
        // No metadata line, or a comment where it belongs.
        let e = read(&format!("# vdyn run 1\n{rest}\n"), "f.csv").unwrap_err();
        assert!(matches!(e, RunFileError::MissingMetadata { line: 2, .. }), "{e:?}");
        let e = read(&with_meta("# written by hand"), "f.csv").unwrap_err();
        assert_eq!(e.to_string(), "f.csv:2: expected the `# meta: {…}` line right after `# vdyn run 1`");
        // A metadata line without the version line.
        let e = read(&text.replacen("# vdyn run 1\n", "", 1), "f.csv").unwrap_err();
        assert!(matches!(e, RunFileError::MisplacedMetadata { line: 1, .. }), "{e:?}");
        // An unknown key, a missing key, malformed JSON, an impossible vehicle.
        let e = read(&with_meta(&lines[1].replacen("\"model\"", "\"modle\"", 1)), "f.csv")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("f.csv:2:") && e.contains("unknown field `modle`"), "{e}");
        let json: serde_json::Value = serde_json::from_str(&lines[1]["# meta: ".len()..]).unwrap();
        let mut missing = json.clone();
        missing.as_object_mut().unwrap().remove("integrator");
        let e = read(&with_meta(&format!("# meta: {missing}")), "f.csv").unwrap_err().to_string();
        assert!(e.contains("missing field `integrator`"), "{e}");
        let e = read(&with_meta("# meta: {\"vdyn_version\": "), "f.csv").unwrap_err().to_string();
        assert!(e.starts_with("f.csv:2:") && e.contains("EOF"), "{e}");
        let mut heavy = json.clone();
        heavy["vehicle"]["mass"] = serde_json::json!(-1.0);
        let e = read(&with_meta(&format!("# meta: {heavy}")), "f.csv").unwrap_err().to_string();
        assert!(e.contains("`vehicle`") && e.contains("`mass` = -1"), "{e}");
        let mut zero_step = json.clone();
        zero_step["step_s"] = serde_json::json!(0.0);
        let e = read(&with_meta(&format!("# meta: {zero_step}")), "f.csv").unwrap_err().to_string();
        assert!(e.contains("`step_s`"), "{e}");
        // Units that do not match the header.
        let mut short = json;
        short["units"].as_array_mut().unwrap().pop();
        let e = read(&with_meta(&format!("# meta: {short}")), "f.csv").unwrap_err();
        let n = rec.columns.len();
        assert!(
            matches!(e, RunFileError::UnitsMismatch { line: 3, units, columns, .. } if units == n - 1 && columns == n)
        );
    }

    #[test]
    fn plain_csv_reads_as_before() {
        let text = "# vehicle: bmw-320i\n# a comment without key\nt,speed [m/s],yaw (rad)\n\n0,1,2\n0.5,3,\n";
        let f = read(text, "r.csv").unwrap();
        assert_eq!((f.version, f.metadata.as_ref()), (None, None));
        assert_eq!(f.columns, ["t", "speed", "yaw"]);
        assert_eq!(f.units, [None, Some("m/s".to_string()), Some("rad".to_string())]);
        assert_eq!(f.comments.get("vehicle").map(String::as_str), Some("bmw-320i"));
        assert_eq!(f.rows[0], [0.0, 1.0, 2.0]);
        assert!(f.rows[1][2].is_nan(), "an empty cell is NaN");
        assert_eq!(f.row_lines, [5, 6]);
        assert_eq!(f.values(1), [1.0, 3.0]);
        assert_eq!(f.column("yaw"), Some(2));
    }

    #[test]
    fn csv_errors_name_file_line_and_column() {
        let e = read("t,x\n0,1\n1,abc\n", "r.csv").unwrap_err().to_string();
        assert_eq!(e, "r.csv:3: column `x`: `abc` is not a number");
        let e = read("t,x\n0,1,2\n", "r.csv").unwrap_err().to_string();
        assert_eq!(e, "r.csv:2: 3 values, expected 2 (one per header column)");
        assert!(matches!(read("t,x\n", "r.csv"), Err(RunFileError::NoRows { .. })));
        assert!(matches!(read("# only a comment\n\n", "r.csv"), Err(RunFileError::Empty { .. })));
        assert!(matches!(read("t,t\n0,0\n", "r.csv"), Err(RunFileError::DuplicateColumn { .. })));
    }

    #[test]
    fn the_writer_refuses_what_would_not_read_back() {
        let v = Vehicle::preset("bmw-320i").unwrap();
        let meta = RunMetadata::new("st", &v, "rk4", 0.001, "fast", &["s", "m"]);
        for bad in ["", "a,b", "#x", " x", "say \"x\"", "a\nb"] {
            let columns = ["t".to_string(), bad.to_string()];
            let e = write(&meta, &columns, &[[0.0, 0.0]]).unwrap_err();
            assert!(matches!(e, RunFileError::BadColumnName { .. }), "{bad:?}: {e:?}");
        }
        let columns = ["t".to_string(), "x".to_string()];
        let e = write(&meta, &columns, &[vec![0.0, 0.0], vec![1.0]]).unwrap_err().to_string();
        assert_eq!(e, "row 2 has 1 value, expected 2 (one per column)");
        let e = write(&meta, &columns[..1], &[[0.0]]).unwrap_err().to_string();
        assert!(e.contains("`units` has 2 values, expected 1"), "{e}");
        let mut odd = meta;
        odd.rtol = Some(f64::NAN);
        // JSON would write NaN as null, which would not read back as a tolerance: refused.
        let e = write(&odd, &columns, &[[0.0, 0.0]]).unwrap_err().to_string();
        assert!(e.contains("`rtol` is NaN"), "{e}");
    }
}

#[cfg(test)]
mod time_column {
    use super::*;

    fn written(step: f64, rows: &[[f64; 2]]) -> Vec<String> {
        let v = Vehicle::preset("bmw-320i").unwrap();
        let meta = RunMetadata::new("st", &v, "rk4", step, "fast", &["s", "m"]);
        let text = write(&meta, &["t".to_string(), "x".to_string()], rows).unwrap();
        text.lines().skip(3).map(str::to_string).collect()
    }

    #[test]
    fn the_decimals_of_a_step_are_its_resolution() {
        assert_eq!(step_decimals(0.1), Some(1));
        assert_eq!(step_decimals(0.001), Some(3));
        assert_eq!(step_decimals(0.0025), Some(4));
        assert_eq!(step_decimals(2.0), Some(0));
        assert_eq!(step_decimals(1.0 / 3.0), None);
        assert_eq!(step_decimals(0.0), None);
    }

    #[test]
    fn times_on_the_grid_are_written_with_the_digits_of_the_step() {
        // Repeated addition of 0.1 drifts off the decimals (0.30000000000000004, 0.6000000000000001…);
        // the oracle is the grid i/10 itself.
        let mut t = 0.0;
        let mut rows = Vec::new();
        for _ in 0..=20 {
            rows.push([t, 1.0]);
            t += 0.1;
        }
        assert!(rows.iter().any(|r| format!("{}", r[0]).len() > 6), "the sum drifts: the test can fail");
        let lines = written(0.1, &rows);
        for (i, line) in lines.iter().enumerate() {
            let expected = format!("{}", i as f64 / 10.0);
            assert_eq!(line, &format!("{expected},1"), "row {i}");
        }
    }

    #[test]
    fn format_time_is_the_time_column() {
        assert_eq!(format_time(0.1 + 0.2, 0.1), "0.3");
        assert_eq!(format_time(0.010000000000000002, 0.01), "0.01");
        assert_eq!(format_time(1.0 / 3.0, 0.001), format!("{}", 1.0 / 3.0));
        assert_eq!(format_time(-0.0, 0.01), "0");
    }

    #[test]
    fn a_time_off_the_grid_and_other_columns_keep_their_bits_and_negative_zero_is_zero() {
        let lines = written(0.1, &[[0.0, -0.0], [0.25, 0.1 + 0.2], [-0.0, -1.5]]);
        assert_eq!(lines, ["0,0", "0.25,0.30000000000000004", "0,-1.5"]);
    }
}

#[cfg(test)]
mod properties {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Any finite or infinite value, of any bit pattern, reads back to the same bits.
        #[test]
        fn every_value_reads_back_to_the_same_bits(bits in prop::collection::vec(any::<u64>(), 1..60)) {
            let values: Vec<f64> = bits.iter().map(|b| f64::from_bits(*b)).filter(|v| !v.is_nan()).collect();
            prop_assume!(!values.is_empty());
            let v = Vehicle::preset("ford-escort").map_err(|e| TestCaseError::fail(e.to_string()))?;
            let meta = RunMetadata::new("ks", &v, "rk4", 0.01, "parity", &["s", "m"]);
            let rows: Vec<[f64; 2]> = values.iter().enumerate().map(|(i, x)| [i as f64, *x]).collect();
            let text = write(&meta, &["t".to_string(), "x".to_string()], &rows)
                .map_err(|e| TestCaseError::fail(e.to_string()))?;
            let back = read(&text, "p.csv").map_err(|e| TestCaseError::fail(e.to_string()))?;
            prop_assert_eq!(back.rows.len(), values.len());
            for (row, x) in back.rows.iter().zip(&values) {
                // A negative zero is written `0`.
                let x = if *x == 0.0 { 0.0 } else { *x };
                prop_assert_eq!(row.get(1).map(|y| y.to_bits()), Some(x.to_bits()));
            }
        }
    }
}
