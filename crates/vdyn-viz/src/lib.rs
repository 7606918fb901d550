//! # vdyn-viz — pictures of recorded runs
//!
//! Renderers for the runs that `vdyn simulate` records: time-history and x–y path plots as SVG or
//! PNG ([`plot`]), and a self-contained HTML player that animates the vehicle's path in a
//! top-down view ([`player`]); and grids of x–y charts of curves ([`curves`], the tire curves of
//! `vdyn tire`). This crate does no file or terminal I/O: it takes text (the run file, read by
//! `vdyn::sim::run_file`; the course's JSON) and returns text or bytes; the CLI reads and writes
//! the files.
//!
//! ```
//! use vdyn_viz::{ImageFormat, PlayerOptions, PlotOptions, Run, Trajectory, VehicleShape};
//! let csv = "t,cg_x,cg_y,heading,speed,yaw_rate_out,lat_accel,steer_angle\n\
//!            0,0,0,0,10,0,0,0\n1,10,0,0,10,0,0,0\n";
//! let run = Run::from_csv(csv, "run.csv")?;
//! let car = VehicleShape::from_vehicle(&vdyn::Vehicle::preset("bmw-320i")?, false);
//! let page = vdyn_viz::render_player(&Trajectory::from_run(&run)?, &car, None, &PlayerOptions::default())?;
//! assert!(page.starts_with("<!DOCTYPE html>"));
//! let svg = vdyn_viz::render_plot(&run, None, &PlotOptions::default(), ImageFormat::Svg)?;
//! assert!(String::from_utf8(svg)?.contains("<svg"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # Axes and signs
//!
//! Runs are in the CommonRoad earth frame the models use (`vdyn::models`): x east, y north, z up;
//! yaw ψ counter-clockwise from x; steer angle δ and hitch angle positive to the left
//! (counter-clockwise seen from above). Pictures are drawn with y up, as a map.
//!
//! # Fonts
//!
//! Plot text is laid out with DejaVu Sans, embedded from `assets/DejaVuSans.ttf` (Bitstream Vera
//! licence, `assets/DejaVuSans-LICENSE.txt`), so plotting needs no system fonts. The HTML player
//! loads no fonts at all: it uses the browser's generic `sans-serif`.
#![deny(missing_docs)]

pub mod charts;
pub mod course;
pub mod curves;
pub mod diagram;
mod place;
pub mod player;
pub mod plot;
pub mod run;
pub mod shape;
mod smooth;
pub mod typeset;

pub use course::Course;
pub use curves::{Chart, ChartPage, Curve, render_charts};
pub use player::{PlayerOptions, render_player};
pub use plot::{ImageFormat, PlotOptions, render_plot};
pub use run::{Run, Trajectory};
pub use shape::VehicleShape;

/// Errors of the renderers: unreadable run or course text, missing columns, bad options.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum VizError {
    /// The run file could not be read (format, version, metadata, a row or a number).
    #[error(transparent)]
    RunFile(#[from] vdyn::sim::RunFileError),
    /// A column the renderer needs is absent.
    #[error("{origin}: no column for the {role} (looked for {tried}; the run has: {available})")]
    MissingColumn {
        /// The file name.
        origin: String,
        /// What the column is for, e.g. "CG x position".
        role: &'static str,
        /// The names tried, in order.
        tried: String,
        /// The columns the run has.
        available: String,
    },
    /// A value the renderer needs is NaN or infinite.
    #[error("{origin}:{line}: column `{column}` is {value}, expected a finite number")]
    NonFinite {
        /// The file name.
        origin: String,
        /// The 1-based line number.
        line: usize,
        /// The column's name.
        column: String,
        /// The value.
        value: f64,
    },
    /// Time goes backwards.
    #[error(
        "{origin}:{line}: time `{column}` = {value} s is before the previous row's; expected increasing time"
    )]
    TimeNotIncreasing {
        /// The file name.
        origin: String,
        /// The 1-based line number.
        line: usize,
        /// The time column's name.
        column: String,
        /// The time value [s].
        value: f64,
    },
    /// The course JSON could not be read.
    #[error("{origin}: {message}")]
    Course {
        /// The file name.
        origin: String,
        /// What is wrong, with line and column where known.
        message: String,
    },
    /// A rendering option is out of range.
    #[error("{option}: {message}")]
    Option {
        /// The option's name, e.g. `--size`.
        option: &'static str,
        /// What is wrong and what was expected.
        message: String,
    },
    /// The drawing library failed.
    #[error("drawing failed: {0}")]
    Draw(String),
}
