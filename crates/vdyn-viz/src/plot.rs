//! Plots of a run: stacked time histories of chosen columns and an x–y path, as SVG or PNG.
//!
//! Drawn with `plotters` (pure Rust, no system fonts: text is laid out with the embedded DejaVu
//! Sans). Angles are shown in degrees and angular rates in degrees per second (the run stores
//! radians); every other column is shown in the SI unit it is stored in. The path plot uses the
//! run's earth axes, x east and y north, drawn with y up at equal scale on both axes.
//!
//! Every column of time histories has the time axis labelled under its bottom panel; the tick
//! labels' area is sized from the widest label, so no label is cut off. The path plot has a
//! legend above it: the CG path, its start and end markers, and the course's reference path, lane
//! edges and cones (hit or not) where there are any. Text is measured at the font's em size and,
//! in PNG, placed glyph by glyph with kerning ([`crate::typeset`]), as a browser shows the SVG.
//!
//! Long runs are thinned for drawing by keeping, in each of at most 2,000 time buckets, the
//! sample with the smallest and the one with the largest value, so that peaks survive.
//!
//! In PNG the series and the path's end markers are painted anti-aliased from sub-pixel
//! coordinates over what plotters draws (plotters' own bitmap lines stair-step). A rotated axis
//! description longer than its plot is high is shortened to fit, keeping its unit.

use crate::VizError;
use crate::course::Course;
use crate::run::{self, Run};
use crate::smooth::{Overlay, PixelMap, Stroke};
use crate::typeset::Typeset;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor;
use std::sync::OnceLock;

/// The embedded font (DejaVu Sans, Bitstream Vera licence; see `assets/DejaVuSans-LICENSE.txt`).
pub(crate) const FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// The columns plotted when none are chosen: speed, yaw rate, lateral acceleration, steer, and
/// the x–y path (the pseudo-column `path`).
pub const DEFAULT_COLUMNS: &[&str] = &["speed", "yaw_rate", "lat_accel", "steer", "path"];

/// Buckets used to thin a long time history for drawing.
const MAX_BUCKETS: usize = 2000;

/// Output format of a plot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImageFormat {
    /// Scalable vector graphics (text).
    Svg,
    /// Portable network graphics (RGB, 8 bit).
    Png,
}

impl ImageFormat {
    /// The format for a file name's extension (`.svg`, `.png`, any case).
    pub fn from_path(path: &str) -> Option<ImageFormat> {
        let lower = path.to_ascii_lowercase();
        if lower.ends_with(".svg") {
            Some(ImageFormat::Svg)
        } else if lower.ends_with(".png") {
            Some(ImageFormat::Png)
        } else {
            None
        }
    }
}

/// Options of a plot.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotOptions {
    /// Width [px], 200 to 8000.
    pub width: u32,
    /// Height [px], 150 to 8000.
    pub height: u32,
    /// Columns to plot against time, in order; `path` adds the x–y path. Empty: [`DEFAULT_COLUMNS`].
    pub columns: Vec<String>,
    /// Title over the plot.
    pub title: String,
}

impl Default for PlotOptions {
    fn default() -> Self {
        PlotOptions { width: 1200, height: 800, columns: Vec::new(), title: "vdyn run".to_string() }
    }
}

/// How a column is shown: label, unit and the factor from the stored SI value.
#[derive(Debug, Clone, PartialEq)]
pub struct Display {
    /// Axis label, e.g. "yaw rate".
    pub label: String,
    /// Unit shown, e.g. "deg/s".
    pub unit: String,
    /// Shown value = stored value × scale.
    pub scale: f64,
}

const DEG: f64 = 180.0 / std::f64::consts::PI;

/// How to show column `name`, whose header gave `header_unit` (if any).
pub fn display_of(name: &str, header_unit: Option<&str>) -> Display {
    let d = |label: &str, unit: &str, scale: f64| Display { label: label.into(), unit: unit.into(), scale };
    match name {
        "t" | "time" => d("time t", "s", 1.0),
        "cg_x" => d("CG x (east)", "m", 1.0),
        "cg_y" => d("CG y (north)", "m", 1.0),
        "x" => d("x (east)", "m", 1.0),
        "y" => d("y (north)", "m", 1.0),
        "speed" => d("speed", "m/s", 1.0),
        "v" => d("speed v", "m/s", 1.0),
        "yaw" | "heading" => d("heading ψ", "deg", DEG),
        "u_steer_rate" | "steer_rate" => d("steer rate", "deg/s", DEG),
        "u_accel" | "accel" => d("accel. command", "m/s²", 1.0),
        "u_steer" => d("steer command", "deg", DEG),
        "slip" | "slip_angle_cg" => d("sideslip β (CG)", "deg", DEG),
        "roll" => d("roll φ", "deg", DEG),
        "pitch" => d("pitch θ", "deg", DEG),
        "roll_rate" => d("roll rate", "deg/s", DEG),
        "pitch_rate" => d("pitch rate", "deg/s", DEG),
        "yaw_rate" | "yaw_rate_out" => d("yaw rate", "deg/s", DEG),
        "lat_accel" => d("lateral accel.", "m/s²", 1.0),
        "long_accel" => d("longitudinal accel.", "m/s²", 1.0),
        "steer" | "steer_angle" => d("steer δ", "deg", DEG),
        "slip_angle" => d("sideslip β", "deg", DEG),
        "hitch_angle" | "hitch_angle_out" => d("hitch angle", "deg", DEG),
        _ => match header_unit {
            Some("rad") => d(name, "deg", DEG),
            Some("rad/s") => d(name, "deg/s", DEG),
            Some(u) => d(name, u, 1.0),
            None => d(name, "unit not given", 1.0),
        },
    }
}

/// The name groups a requested column may be found under (so `steer` finds `steer_angle`).
fn aliases(name: &str) -> Option<(&'static str, &'static [&'static str])> {
    let groups: [(&'static str, &'static [&'static str]); 8] = [
        ("speed", run::SPEED),
        ("yaw rate", run::YAW_RATE),
        ("lateral acceleration", run::LAT_ACCEL),
        ("front steer angle", run::STEER),
        ("heading", run::YAW),
        ("CG x position", run::CG_X),
        ("CG y position", run::CG_Y),
        ("hitch angle", run::HITCH),
    ];
    groups.into_iter().find(|(_, names)| names.contains(&name))
}

#[cfg(test)]
pub(crate) fn register_font_for_tests() {
    let _ = register_font();
}

pub(crate) fn register_font() -> Result<(), VizError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok =
        *DONE.get_or_init(|| plotters::style::register_font("sans-serif", FontStyle::Normal, FONT).is_ok());
    if ok { Ok(()) } else { Err(VizError::Draw("the embedded font could not be loaded".to_string())) }
}

/// Thins (t, y) for drawing: per bucket, the samples with the smallest and largest y, in order.
pub fn envelope(t: &[f64], y: &[f64], buckets: usize) -> Vec<(f64, f64)> {
    let n = t.len().min(y.len());
    if n <= 2 * buckets {
        return t.iter().zip(y).map(|(&a, &b)| (a, b)).collect();
    }
    let mut out = Vec::with_capacity(2 * buckets + 1);
    for b in 0..buckets {
        let (lo, hi) = (b * n / buckets, ((b + 1) * n / buckets).min(n));
        if lo >= hi {
            continue;
        }
        let (mut imin, mut imax) = (lo, lo);
        for i in lo..hi {
            if y[i] < y[imin] {
                imin = i;
            }
            if y[i] > y[imax] {
                imax = i;
            }
        }
        let (first, second) = if imin <= imax { (imin, imax) } else { (imax, imin) };
        out.push((t[first], y[first]));
        if second != first {
            out.push((t[second], y[second]));
        }
    }
    if out.last().map(|p| p.0) != Some(t[n - 1]) {
        out.push((t[n - 1], y[n - 1]));
    }
    out
}

/// A value range with a margin; a flat signal gets a small symmetric range.
fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * (1.0 + lo.abs()) {
        let pad = 0.1 * lo.abs().max(1.0);
        return (lo - pad, hi + pad);
    }
    (lo - 0.06 * span, hi + 0.06 * span)
}

/// What one panel shows.
enum Panel {
    Time { display: Display, name: String, values: Vec<f64> },
    Path { x: Vec<f64>, y: Vec<f64> },
}

fn resolve_panels(run: &Run, options: &PlotOptions) -> Result<Vec<Panel>, VizError> {
    let requested: Vec<String> = if options.columns.is_empty() {
        DEFAULT_COLUMNS.iter().map(|s| s.to_string()).collect()
    } else {
        options.columns.clone()
    };
    let mut panels = Vec::new();
    for name in &requested {
        let name = name.trim();
        if name == "path" {
            let (xn, x) = run.find("CG x position (for the path plot)", run::CG_X)?;
            let (yn, y) = run.find("CG y position (for the path plot)", run::CG_Y)?;
            run.require_finite(xn, x)?;
            run.require_finite(yn, y)?;
            panels.push(Panel::Path { x: x.to_vec(), y: y.to_vec() });
            continue;
        }
        let index = match run.index(name) {
            Some(i) => i,
            None => {
                let Some((role, names)) = aliases(name) else {
                    let known: Vec<&str> = run.names.iter().map(String::as_str).chain(["path"]).collect();
                    let hint = vdyn::suggest::did_you_mean(name, known.iter().copied())
                        .map_or_else(String::new, |best| format!(", did you mean `{best}`?"));
                    return Err(VizError::Option {
                        option: "--columns",
                        message: format!(
                            "`{name}` is not a column of {}{hint} (columns: {}; or `path`)",
                            run.origin,
                            run.names.join(", ")
                        ),
                    });
                };
                let (found, _) = run.find(role, names)?;
                run.index(found).unwrap_or_default()
            }
        };
        let col_name = run.names[index].clone();
        panels.push(Panel::Time {
            display: display_of(&col_name, run.units[index].as_deref()),
            name: col_name,
            values: run.columns[index].clone(),
        });
    }
    if panels.is_empty() {
        return Err(VizError::Option { option: "--columns", message: "no columns chosen".to_string() });
    }
    Ok(panels)
}

/// Renders the plot of a run (with the course on the path plot, if given) as SVG text or PNG
/// bytes.
pub fn render_plot(
    run: &Run,
    course: Option<&Course>,
    options: &PlotOptions,
    format: ImageFormat,
) -> Result<Vec<u8>, VizError> {
    let (w, h) = (options.width, options.height);
    if !(200..=8000).contains(&w) || !(150..=8000).contains(&h) {
        return Err(VizError::Option {
            option: "--size",
            message: format!("{w}x{h} px is out of range, expected 200..8000 x 150..8000"),
        });
    }
    register_font()?;
    let font = ab_glyph::FontRef::try_from_slice(FONT)
        .map_err(|_| VizError::Draw("the embedded font could not be loaded".to_string()))?;
    let (_, t) = run.time()?;
    let panels = resolve_panels(run, options)?;
    match format {
        ImageFormat::Svg => {
            let mut text = String::new();
            {
                let backend = Typeset::new(SVGBackend::with_string(&mut text, (w, h)), font, false);
                let root = backend.into_drawing_area();
                draw(&root, t, &panels, course, &options.title, &mut Overlay::default())?;
                root.present().map_err(|e| VizError::Draw(e.to_string()))?;
            }
            Ok(text.into_bytes())
        }
        ImageFormat::Png => {
            let mut pixels = vec![0u8; 3 * w as usize * h as usize];
            // The series anti-aliased, over what plotters draws.
            let mut overlay = Overlay::active();
            {
                let backend = Typeset::new(BitMapBackend::with_buffer(&mut pixels, (w, h)), font, true);
                let root = backend.into_drawing_area();
                draw(&root, t, &panels, course, &options.title, &mut overlay)?;
                root.present().map_err(|e| VizError::Draw(e.to_string()))?;
            }
            overlay.paint(&mut pixels, w, h);
            encode_png(&pixels, w, h)
        }
    }
}

pub(crate) fn encode_png(rgb: &[u8], w: u32, h: u32) -> Result<Vec<u8>, VizError> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::Best);
    let mut writer = enc.write_header().map_err(|e| VizError::Draw(e.to_string()))?;
    writer.write_image_data(rgb).map_err(|e| VizError::Draw(e.to_string()))?;
    writer.finish().map_err(|e| VizError::Draw(e.to_string()))?;
    Ok(out)
}

fn draw_err<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> VizError {
    VizError::Draw(e.to_string())
}

/// The CG path.
const LINE: RGBColor = RGBColor(31, 95, 168);
/// The start marker.
const START: RGBColor = RGBColor(0, 160, 60);
/// The end marker.
const END: RGBColor = RGBColor(128, 40, 168);
/// The course's reference path (dashed).
const REFERENCE: RGBColor = RGBColor(42, 157, 58);
/// Lane edges.
const LANE: RGBColor = RGBColor(138, 143, 148);
/// A cone the vehicle did not touch.
const CONE: RGBColor = RGBColor(240, 124, 0);
/// A cone the vehicle touched.
const CONE_HIT: RGBColor = RGBColor(200, 0, 0);

/// Text sizes in plotters' unit (1.24 em, [`crate::typeset::SIZE_PER_EM`]): tick labels and the
/// legend, axis descriptions.
const TICK_FONT: u32 = 14;
const DESC_FONT: u32 = 15;

/// The step of "nice" ticks (1, 2 or 5 × 10ᵏ) that puts at most `max` ticks on `lo..hi`, as
/// plotters chooses them, and the decimals that show such a step exactly.
fn tick_step(lo: f64, hi: f64, max: usize) -> (f64, usize) {
    let span = hi - lo;
    if !(span > 0.0 && span.is_finite()) {
        return (1.0, 0);
    }
    let mut k = span.log10().floor() as i32 - 2;
    loop {
        for m in [1.0, 2.0, 5.0] {
            let step = m * 10f64.powi(k);
            let count = (hi / step).floor() - (lo / step).ceil() + 1.0;
            if count <= max as f64 {
                return (step, usize::try_from(-k).unwrap_or(0));
            }
        }
        k += 1;
    }
}

/// How an axis's ticks are labelled: at most `max` ticks `step` apart, with `decimals`
/// decimals, in scientific notation for very large or very small magnitudes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Ticks {
    pub(crate) max: usize,
    step: f64,
    decimals: usize,
    scientific: bool,
}

impl Ticks {
    pub(crate) fn new(lo: f64, hi: f64, max: usize) -> Ticks {
        let (step, decimals) = tick_step(lo, hi, max);
        let magnitude = lo.abs().max(hi.abs());
        let scientific = magnitude >= 1e6 || (magnitude > 0.0 && magnitude < 1e-3);
        let decimals = if scientific {
            // Mantissa digits down to the step's.
            ((magnitude.log10().floor() - step.log10().floor()).max(0.0) as usize).min(6)
        } else {
            decimals
        };
        Ticks { max, step, decimals, scientific }
    }

    /// A tick's label, never `-0`.
    pub(crate) fn label(&self, v: f64) -> String {
        if v.abs() < 1e-9 * self.step {
            return if self.scientific { "0".to_string() } else { format!("{:.*}", self.decimals, 0.0) };
        }
        if self.scientific { format!("{v:.*e}", self.decimals) } else { format!("{v:.*}", self.decimals) }
    }

    /// The labels of the ticks on `lo..hi`.
    pub(crate) fn labels(&self, lo: f64, hi: f64) -> Vec<String> {
        let first = (lo / self.step).ceil() as i64;
        let last = (hi / self.step).floor() as i64;
        (first..=last).map(|i| self.label(i as f64 * self.step)).collect()
    }
}

/// The right margin [px] that leaves room for half of the widest of `labels` (plotters size
/// `size`), the last of which is centred on the axis's end; at least `min`.
pub(crate) fn end_margin(labels: &[String], size: u32, min: u32) -> u32 {
    let em = f64::from(size) / crate::typeset::SIZE_PER_EM;
    let widest = labels.iter().map(|l| crate::typeset::text_width(em, l)).fold(0.0, f64::max);
    ((widest / 2.0).ceil() as u32 + 4).max(min)
}

/// The labels of the ticks on `lo..hi` (at most `max`).
fn tick_labels(lo: f64, hi: f64, max: usize) -> Vec<String> {
    Ticks::new(lo, hi, max).labels(lo, hi)
}

/// Ticks for a horizontal axis `length` px long: as many as 10 whose labels do not touch.
fn fitting_ticks<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, lo: f64, hi: f64, length: f64) -> Ticks {
    let mut ticks = Ticks::new(lo, hi, 10);
    for max in (2..=10).rev() {
        ticks = Ticks::new(lo, hi, max);
        let labels = ticks.labels(lo, hi);
        let room = length / (labels.len().max(1) as f64);
        if f64::from(widest(area, &labels, TICK_FONT)) + 12.0 <= room {
            break;
        }
    }
    ticks
}

/// Ticks for a vertical axis `length` px long: at most `max` (and at least 3), and no more than
/// leave each label about 1.8 times its height, so that the labels of a short panel do not run
/// into each other.
fn vertical_ticks(lo: f64, hi: f64, length: f64, max: usize) -> Ticks {
    let room = (length / (1.8 * f64::from(TICK_FONT))).floor().max(0.0) as usize;
    Ticks::new(lo, hi, room.clamp(3, max))
}

/// The width of the widest text [px].
fn widest<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, texts: &[String], size: u32) -> u32 {
    let font = TextStyle::from(("sans-serif", size).into_font());
    texts.iter().filter_map(|t| area.estimate_text_size(t, &font).ok()).map(|(w, _)| w).max().unwrap_or(0)
}

/// The room left of a plot for its tick labels, their ticks and the rotated axis description.
fn y_label_area<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, labels: &[String]) -> u32 {
    widest(area, labels, TICK_FONT) + 5 + 8 + DESC_FONT + 6
}

/// What the path plot's legend shows.
#[derive(Clone, Copy)]
enum Mark {
    Line(RGBColor, bool),
    Dot(RGBColor),
}

/// Draws the legend items in rows across `area` (top to bottom), returning the height used [px].
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    items: &[(Mark, &str)],
    top: i32,
) -> Result<i32, VizError>
where
    DB::ErrorType: 'static,
{
    let (width, _) = area.dim_in_pixel();
    let font = TextStyle::from(("sans-serif", TICK_FONT).into_font());
    let (row_h, sample, gap) = (18, 18, 16);
    let sizes: Vec<i32> = items
        .iter()
        .map(|(_, label)| sample + 6 + area.estimate_text_size(label, &font).map_or(60, |(w, _)| w as i32))
        .collect();
    // Rows that fit the width, each centred.
    let mut rows: Vec<Vec<usize>> = vec![Vec::new()];
    let mut used = 0;
    for (i, w) in sizes.iter().enumerate() {
        let needed = if used == 0 { *w } else { used + gap + w };
        if needed > width as i32 - 8 && used > 0 {
            rows.push(vec![i]);
            used = *w;
        } else {
            if let Some(r) = rows.last_mut() {
                r.push(i);
            }
            used = needed;
        }
    }
    for (r, row) in rows.iter().enumerate() {
        let total: i32 = row.iter().map(|&i| sizes[i]).sum::<i32>() + gap * (row.len() as i32 - 1);
        let mut x = (width as i32 - total) / 2;
        let y = top + r as i32 * row_h + row_h / 2;
        for &i in row {
            let (mark, label) = items[i];
            match mark {
                Mark::Line(colour, dashed) => {
                    let pieces: Vec<(i32, i32)> =
                        if dashed { vec![(0, 5), (7, 11), (13, 18)] } else { vec![(0, sample)] };
                    for (a, b) in pieces {
                        area.draw(&PathElement::new(vec![(x + a, y), (x + b, y)], colour.stroke_width(2)))
                            .map_err(draw_err)?;
                    }
                }
                Mark::Dot(colour) => {
                    area.draw(&Circle::new((x + sample / 2, y), 4, colour.filled())).map_err(draw_err)?;
                }
            }
            let anchor = font.pos(text_anchor::Pos::new(text_anchor::HPos::Left, text_anchor::VPos::Center));
            area.draw(&Text::new(label.to_string(), (x + sample + 6, y), anchor)).map_err(draw_err)?;
            x += sizes[i] + gap;
        }
    }
    Ok(rows.len() as i32 * row_h)
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    t: &[f64],
    panels: &[Panel],
    course: Option<&Course>,
    title: &str,
    overlay: &mut Overlay,
) -> Result<(), VizError>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(draw_err)?;
    let area = root.titled(title, ("sans-serif", 24)).map_err(draw_err)?;
    let (tmin, tmax) = (t[0], t[t.len() - 1]);
    let tmax = if tmax > tmin { tmax } else { tmin + 1.0 };
    let times: Vec<&Panel> = panels.iter().filter(|p| matches!(p, Panel::Time { .. })).collect();
    let path = panels.iter().find(|p| matches!(p, Panel::Path { .. }));
    let (width, height) = area.dim_in_pixel();
    // The path's extent (with the course), known before the layout: a long, narrow path (a lane
    // change) gets a strip across the bottom, anything rounder the right-hand column.
    let extent = match path {
        Some(Panel::Path { x, y }) => {
            let course_points: Vec<(f64, f64)> = course
                .map(|c| {
                    c.cones
                        .iter()
                        .map(|p| (p.x, p.y))
                        .chain(
                            c.lane_boundaries.iter().flatten().chain(&c.reference_path).map(|p| (p.x, p.y)),
                        )
                        .collect()
                })
                .unwrap_or_default();
            let xr = padded_range(x.iter().copied().chain(course_points.iter().map(|p| p.0)));
            let yr = padded_range(y.iter().copied().chain(course_points.iter().map(|p| p.1)));
            Some((xr, yr))
        }
        _ => None,
    };
    let aspect = extent.map_or(1.0, |((x0, x1), (y0, y1))| (x1 - x0) / (y1 - y0));
    let strip = !times.is_empty() && path.is_some() && aspect > 2.5;
    let (left, right) = match (times.is_empty(), path.is_some()) {
        (false, true) if strip => {
            let strip_h =
                ((width as f64 - 100.0) / aspect + 130.0).clamp(0.3 * height as f64, 0.5 * height as f64);
            let (top, bottom) = area.split_vertically(height - strip_h as u32);
            (Some(top), Some(bottom))
        }
        (false, true) => {
            let (l, r) = area.split_horizontally((width as f64 * 0.6) as u32);
            (Some(l), Some(r))
        }
        (false, false) => (Some(area.clone()), None),
        (true, _) => (None, Some(area.clone())),
    };
    if let Some(left) = left {
        // Beside a strip the time histories have the full width: two columns when there are
        // three or more.
        let cols = if strip && times.len() >= 3 { 2 } else { 1 };
        let rows_n = times.len().div_ceil(cols);
        let cells = left.split_evenly((rows_n, cols));
        let shown: Vec<(&Display, &str, Vec<f64>)> = times
            .iter()
            .filter_map(|p| match p {
                Panel::Time { display, name, values } => {
                    Some((display, name.as_str(), values.iter().map(|v| v * display.scale).collect()))
                }
                Panel::Path { .. } => None,
            })
            .collect();
        let ranges: Vec<(f64, f64)> = shown.iter().map(|(_, _, v)| padded_range(v.iter().copied())).collect();
        // One label area for every panel, wide enough for the widest tick label, so that the
        // axes line up and no label is cut off.
        let all_labels: Vec<String> = ranges.iter().flat_map(|&(lo, hi)| tick_labels(lo, hi, 5)).collect();
        let y_area = y_label_area(&left, &all_labels);
        let cell_w = f64::from(left.dim_in_pixel().0) / cols as f64;
        let t_ticks = fitting_ticks(&left, tmin, tmax, cell_w - f64::from(y_area) - 20.0);
        // Room on the right for half of the last time label, which is centred on the axis's end.
        let right_margin = (widest(&left, &t_ticks.labels(tmin, tmax), TICK_FONT) / 2 + 4).max(8);
        for (i, ((display, name, values), cell)) in shown.iter().zip(cells.iter()).enumerate() {
            let (lo, hi) = ranges[i];
            // The bottom panel of each column carries the time axis's description.
            let bottom = i + cols >= shown.len();
            let plot_h = f64::from(cell.dim_in_pixel().1) - 12.0 - if bottom { 46.0 } else { 22.0 };
            let y_ticks = vertical_ticks(lo, hi, plot_h, 5);
            let mut chart = ChartBuilder::on(cell)
                .margin_top(10)
                .margin_bottom(2)
                .margin_left(4)
                .margin_right(right_margin)
                .x_label_area_size(if bottom { 46 } else { 22 })
                .y_label_area_size(y_area)
                .build_cartesian_2d(tmin..tmax, lo..hi)
                .map_err(draw_err)?;
            // No longer than the plot is high: a longer rotated description would run past the
            // panel into the tick labels of the one above or below, or the title.
            let rows = chart.plotting_area().get_pixel_range().1;
            let y_desc = crate::place::fit(
                cell,
                &format!("{} [{}]", display.label, display.unit),
                f64::from(DESC_FONT),
                f64::from(rows.end - rows.start) - 2.0,
            );
            let y_fmt = |v: &f64| y_ticks.label(*v);
            let x_fmt = |v: &f64| t_ticks.label(*v);
            let mut mesh = chart.configure_mesh();
            mesh.y_desc(y_desc.as_str())
                .label_style(("sans-serif", TICK_FONT))
                .axis_desc_style(("sans-serif", DESC_FONT))
                .light_line_style(RGBColor(240, 240, 240))
                .max_light_lines(2)
                .x_labels(t_ticks.max)
                .y_labels(y_ticks.max)
                .x_label_formatter(&x_fmt)
                .y_label_formatter(&y_fmt);
            if bottom {
                mesh.x_desc("time t [s]");
            }
            mesh.draw().map_err(draw_err)?;
            let pts = envelope(t, values, MAX_BUCKETS);
            if overlay.active {
                let map = PixelMap::of(&chart, (tmin, tmax), (lo, hi));
                overlay.strokes.push(map.stroke(pts, LINE, 2.0));
            } else {
                chart.draw_series(LineSeries::new(pts, LINE.stroke_width(2))).map_err(draw_err)?.label(*name);
            }
        }
    }
    if let (Some(right), Some(Panel::Path { x, y }), Some(((mut x0, mut x1), (mut y0, mut y1)))) =
        (right, path, extent)
    {
        // Caption and legend above the plot, so that the legend never hides the path.
        let mut items: Vec<(Mark, &str)> =
            vec![(Mark::Line(LINE, false), "CG path"), (Mark::Dot(START), "start"), (Mark::Dot(END), "end")];
        if let Some(c) = course {
            if !c.reference_path.is_empty() {
                items.push((Mark::Line(REFERENCE, true), "reference path"));
            }
            if !c.lane_boundaries.is_empty() {
                items.push((Mark::Line(LANE, false), "lane edge"));
            }
            if c.cones.iter().any(|k| !k.hit) {
                items.push((Mark::Dot(CONE), "cone"));
            }
            if c.cones.iter().any(|k| k.hit) {
                items.push((Mark::Dot(CONE_HIT), "cone hit"));
            }
        }
        let caption_h = 22;
        right
            .draw(&Text::new(
                "path of the CG (equal scale)",
                (right.dim_in_pixel().0 as i32 / 2, 4),
                TextStyle::from(("sans-serif", 17).into_font())
                    .pos(text_anchor::Pos::new(text_anchor::HPos::Center, text_anchor::VPos::Top)),
            ))
            .map_err(draw_err)?;
        let legend_h = draw_legend(&right, &items, caption_h)?;
        let (_, body) = right.split_vertically((caption_h + legend_h + 2) as u32);
        // Equal scale: widen the narrower range to the plotting area's aspect ratio (twice, as the
        // widened range's tick labels may need more room).
        let (pw, ph) = body.dim_in_pixel();
        let x_area = 46;
        let mut y_area = y_label_area(&body, &tick_labels(y0, y1, 8));
        let mut right_margin = 8;
        for _ in 0..2 {
            let x_ticks = fitting_ticks(&body, x0, x1, pw as f64 - f64::from(y_area) - 20.0);
            right_margin = (widest(&body, &x_ticks.labels(x0, x1), TICK_FONT) / 2 + 4).max(8);
            let plot_w = (pw as f64 - f64::from(y_area) - f64::from(right_margin) - 4.0).max(50.0);
            let plot_h = (ph as f64 - f64::from(x_area) - 10.0 - 2.0).max(50.0);
            let (sx, sy) = ((x1 - x0) / plot_w, (y1 - y0) / plot_h);
            if sx > sy {
                let c = 0.5 * (y0 + y1);
                let half = 0.5 * sx * plot_h;
                (y0, y1) = (c - half, c + half);
            } else {
                let c = 0.5 * (x0 + x1);
                let half = 0.5 * sy * plot_w;
                (x0, x1) = (c - half, c + half);
            }
            y_area = y_label_area(&body, &tick_labels(y0, y1, 8));
        }
        let x_ticks =
            fitting_ticks(&body, x0, x1, pw as f64 - f64::from(y_area) - f64::from(right_margin) - 4.0);
        let y_ticks = vertical_ticks(y0, y1, f64::from(ph) - f64::from(x_area) - 12.0, 8);
        let mut chart = ChartBuilder::on(&body)
            .margin_top(10)
            .margin_bottom(2)
            .margin_left(4)
            .margin_right(right_margin)
            .x_label_area_size(x_area)
            .y_label_area_size(y_area)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(draw_err)?;
        let x_fmt = |v: &f64| x_ticks.label(*v);
        let y_fmt = |v: &f64| y_ticks.label(*v);
        let rows = chart.plotting_area().get_pixel_range().1;
        let path_rows = f64::from(rows.end - rows.start);
        chart
            .configure_mesh()
            .x_desc("x (east) [m]")
            .y_desc(crate::place::fit(&body, "y (north) [m]", f64::from(DESC_FONT), path_rows - 2.0))
            .label_style(("sans-serif", TICK_FONT))
            .axis_desc_style(("sans-serif", DESC_FONT))
            .light_line_style(RGBColor(240, 240, 240))
            .max_light_lines(2)
            .x_labels(x_ticks.max)
            .y_labels(y_ticks.max)
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .draw()
            .map_err(draw_err)?;
        if let Some(c) = course {
            if overlay.active {
                // Anti-aliased as the path is, and under it.
                let map = PixelMap::of(&chart, (x0, x1), (y0, y1));
                for lane in &c.lane_boundaries {
                    overlay.strokes.push(map.stroke(lane.iter().map(|p| (p.x, p.y)), LANE, 1.0));
                }
                let reference: Vec<[f64; 2]> =
                    c.reference_path.iter().map(|p| map.point((p.x, p.y))).collect();
                for dash in crate::smooth::dashes(&reference, 6.0, 4.0) {
                    overlay.strokes.push(Stroke {
                        points: dash,
                        colour: REFERENCE,
                        width: 1.2,
                        clip: map.clip,
                    });
                }
                for k in &c.cones {
                    let colour = if k.hit { CONE_HIT } else { CONE };
                    overlay.strokes.push(map.stroke([(k.x, k.y)], colour, 7.0));
                }
            } else {
                for lane in &c.lane_boundaries {
                    chart
                        .draw_series(LineSeries::new(lane.iter().map(|p| (p.x, p.y)), LANE.stroke_width(1)))
                        .map_err(draw_err)?;
                }
                if !c.reference_path.is_empty() {
                    chart
                        .draw_series(DashedLineSeries::new(
                            c.reference_path.iter().map(|p| (p.x, p.y)),
                            6,
                            4,
                            REFERENCE.stroke_width(1),
                        ))
                        .map_err(draw_err)?;
                }
                chart
                    .draw_series(c.cones.iter().map(|p| {
                        let colour = if p.hit { CONE_HIT } else { CONE };
                        Circle::new((p.x, p.y), 3, colour.filled())
                    }))
                    .map_err(draw_err)?;
            }
        }
        let pts = envelope(x, y, usize::MAX / 4);
        let stride = (pts.len() / 4000).max(1);
        let mut thinned: Vec<(f64, f64)> = pts.iter().step_by(stride).copied().collect();
        if let Some(&last) = pts.last()
            && thinned.last() != Some(&last)
        {
            thinned.push(last);
        }
        let ends = [(x.first(), y.first(), START), (x.last(), y.last(), END)];
        if overlay.active {
            let map = PixelMap::of(&chart, (x0, x1), (y0, y1));
            overlay.strokes.push(map.stroke(thinned, LINE, 2.0));
            for (xe, ye, colour) in ends {
                if let (Some(&xe), Some(&ye)) = (xe, ye) {
                    overlay.strokes.push(map.stroke([(xe, ye)], colour, 9.0));
                }
            }
        } else {
            chart.draw_series(LineSeries::new(thinned, LINE.stroke_width(2))).map_err(draw_err)?;
            for (xe, ye, colour) in ends {
                if let (Some(&xe), Some(&ye)) = (xe, ye) {
                    chart
                        .draw_series(std::iter::once(Circle::new((xe, ye), 4, colour.filled())))
                        .map_err(draw_err)?;
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotated_axis_titles_overlap_no_other_text_down_to_the_smallest_size() {
        let mut csv = String::from("t,speed,yaw_rate,lat_accel,steer,x,y\n");
        for i in 0..200 {
            let t = f64::from(i) * 0.025;
            let s = t.sin();
            csv += &format!(
                "{t},16.6,{},{},{},{},{}\n",
                0.5 * s,
                8.0 * s,
                0.08 * s,
                16.6 * t,
                2.0 * (0.5 * t).sin()
            );
        }
        let run = Run::from_csv(&csv, "r.csv").unwrap();
        for (w, h) in [(200, 150), (300, 200), (400, 300), (640, 480), (1200, 800)] {
            let opts = PlotOptions { width: w, height: h, ..Default::default() };
            let svg = String::from_utf8(render_plot(&run, None, &opts, ImageFormat::Svg).unwrap()).unwrap();
            let labels = crate::place::svg::labels(&svg);
            let rotated: Vec<_> = labels.iter().filter(|l| l.rotated).collect();
            // In full where there is room; shortened, or left off, where the plots are too low.
            if w >= 1200 {
                assert!(rotated.iter().any(|l| l.text == "lateral accel. [m/s²]"), "{w}x{h}: {rotated:?}");
            }
            for r in &rotated {
                for o in labels.iter().filter(|l| !l.rotated) {
                    let (a, b) = (r.boxed, o.boxed);
                    let apart = a[2] <= b[0] || b[2] <= a[0] || a[3] <= b[1] || b[3] <= a[1];
                    assert!(apart, "{w}x{h}: `{}` {a:?} overlaps `{}` {b:?}", r.text, o.text);
                }
            }
        }
    }

    #[test]
    fn an_unknown_column_is_named_with_the_nearest() {
        let csv = "t,speed,yaw_rate\n0,1,0\n1,2,0.1\n";
        let run = Run::from_csv(csv, "r.csv").unwrap();
        let opts = PlotOptions { columns: vec!["speeed".into()], ..Default::default() };
        let e = render_plot(&run, None, &opts, ImageFormat::Svg).unwrap_err().to_string();
        assert!(e.starts_with("--columns: `speeed` is not a column of r.csv, did you mean `speed`?"), "{e}");
        assert!(e.contains("(columns: t, speed, yaw_rate; or `path`)"), "{e}");
    }

    #[test]
    fn the_labels_of_a_short_vertical_axis_keep_apart() {
        // The labels' centres are at least a line of text apart (DejaVu Sans: ascent − descent
        // = 1.164 em, the em being 14 / 1.24 px), so they never overlap, on any axis of 60 px or
        // more, whatever the range.
        let em = f64::from(TICK_FONT) / crate::typeset::SIZE_PER_EM;
        for (lo, hi) in [(-4.9, 10.3), (15.0, 18.2), (-9.0, 9.0), (0.0, 6800.0)] {
            for length in (60..=600).step_by(10) {
                let length = f64::from(length);
                let ticks = vertical_ticks(lo, hi, length, 8);
                let n = ticks.labels(lo, hi).len();
                assert!(n >= 2, "{lo}..{hi} on {length} px: {n} labels");
                let spacing = ticks.step / (hi - lo) * length;
                assert!(spacing >= 1.164 * em, "{lo}..{hi} on {length} px: labels {spacing} px apart");
            }
            assert_eq!(vertical_ticks(lo, hi, 2000.0, 8), Ticks::new(lo, hi, 8), "a tall axis keeps its 8");
        }
    }

    #[test]
    fn envelope_keeps_peaks_and_ends() {
        let n = 100_000;
        let t: Vec<f64> = (0..n).map(|i| i as f64).collect();
        let mut y = vec![0.0; n];
        y[54_321] = 7.0; // a one-sample spike
        let e = envelope(&t, &y, 100);
        assert!(e.len() <= 201);
        assert!(e.iter().any(|p| p.1 == 7.0));
        assert_eq!(e.last().unwrap().0, (n - 1) as f64);
        assert!(e.windows(2).all(|w| w[0].0 < w[1].0));
    }

    #[test]
    fn angles_are_shown_in_degrees() {
        let d = display_of("yaw_rate", None);
        assert_eq!(d.unit, "deg/s");
        assert!((d.scale * std::f64::consts::PI - 180.0).abs() < 1e-12);
        assert_eq!(display_of("foo", Some("N")).unit, "N");
        assert_eq!(display_of("foo", None).unit, "unit not given");
    }

    #[test]
    fn unknown_column_error_names_it() {
        let run = Run::from_csv("t,speed\n0,1\n1,2\n", "r.csv").unwrap();
        let opts = PlotOptions { columns: vec!["torque".into()], ..Default::default() };
        let e = render_plot(&run, None, &opts, ImageFormat::Svg).unwrap_err().to_string();
        assert!(e.contains("`torque`") && e.contains("t, speed"), "{e}");
    }
}

#[cfg(test)]
mod properties {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Thinning for drawing keeps the series' extremes, its ends and time order.
        #[test]
        fn envelope_keeps_extremes(y in prop::collection::vec(-1e3f64..1e3, 1..3000), buckets in 1usize..200) {
            let t: Vec<f64> = (0..y.len()).map(|i| i as f64 * 0.01).collect();
            let e = envelope(&t, &y, buckets);
            let max = y.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let min = y.iter().copied().fold(f64::INFINITY, f64::min);
            prop_assert!(e.iter().any(|p| p.1 == max));
            prop_assert!(e.iter().any(|p| p.1 == min));
            prop_assert_eq!(e[e.len() - 1], (t[t.len() - 1], y[y.len() - 1]));
            prop_assert!(e.windows(2).all(|w| w[0].0 < w[1].0));
            prop_assert!(e.len() <= (2 * buckets + 1).max(y.len().min(2 * buckets)));
        }
    }
}
