//! Line charts of x–y series: the performance diagrams (tractive effort per gear with the road
//! loads, Gillespie's classic figure; speed and gear against time; brake proportioning curves).
//!
//! A [`Chart`] is one panel with named series; [`render_charts`] stacks panels vertically into
//! one SVG or PNG. Units belong in the axis labels the caller writes. The legend goes where it
//! covers no series; in PNG the series are painted anti-aliased. Like the rest of the crate this
//! module does no I/O.

use crate::VizError;
use crate::plot::ImageFormat;
use crate::smooth::{Overlay, PixelMap};
use crate::typeset::Typeset;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::sync::OnceLock;

const FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// A solid line in the series' colour.
    Solid,
    /// A thinner grey-ish line for reference curves (road loads, the ideal curve).
    Reference,
    /// Points only, as small circles.
    Points,
}

/// One named series of (x, y) points.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text.
    pub name: String,
    /// The points, in drawing order.
    pub points: Vec<(f64, f64)>,
    /// How to draw it.
    pub style: Style,
}

/// One panel.
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    /// Caption over the panel.
    pub caption: String,
    /// x-axis label with its unit.
    pub x_label: String,
    /// y-axis label with its unit.
    pub y_label: String,
    /// The series.
    pub series: Vec<Series>,
    /// Fixed y range; `None`: from the data, starting at zero when all values are ≥ 0.
    pub y_range: Option<(f64, f64)>,
    /// Fixed x range; `None`: from the data.
    pub x_range: Option<(f64, f64)>,
}

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 95, 168),
    RGBColor(214, 96, 0),
    RGBColor(42, 157, 58),
    RGBColor(190, 30, 45),
    RGBColor(120, 70, 170),
    RGBColor(140, 86, 75),
    RGBColor(200, 60, 160),
    RGBColor(0, 150, 160),
];

fn register_font() -> Result<(), VizError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok =
        *DONE.get_or_init(|| plotters::style::register_font("sans-serif", FontStyle::Normal, FONT).is_ok());
    if ok { Ok(()) } else { Err(VizError::Draw("the embedded font could not be loaded".to_string())) }
}

fn draw_err<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> VizError {
    VizError::Draw(e.to_string())
}

fn range(values: impl Iterator<Item = f64>, from_zero: bool) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if from_zero && lo >= 0.0 {
        lo = 0.0;
    }
    if hi - lo < 1e-12 {
        return (lo - 0.5, hi + 0.5);
    }
    let pad = 0.04 * (hi - lo);
    (if from_zero && lo == 0.0 { 0.0 } else { lo - pad }, hi + pad)
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
    overlay: &mut Overlay,
) -> Result<(), VizError>
where
    DB::ErrorType: 'static,
{
    let all = || chart.series.iter().flat_map(|s| s.points.iter());
    let (x0, x1) = chart.x_range.unwrap_or_else(|| {
        let (lo, hi) = range(all().map(|p| p.0), false);
        (lo, hi)
    });
    let (y0, y1) = chart.y_range.unwrap_or_else(|| range(all().map(|p| p.1), true));
    // Tick labels with the decimals their step needs (`15`, not `15.0`), never `-0`.
    let (x_ticks, y_ticks) = (crate::plot::Ticks::new(x0, x1, 10), crate::plot::Ticks::new(y0, y1, 10));
    let right_margin = crate::plot::end_margin(&x_ticks.labels(x0, x1), 12, 10);
    // Room left of the axis for the widest tick label, the ticks and the rotated description.
    let label_font = TextStyle::from(("sans-serif", 12).into_font());
    let widest = y_ticks
        .labels(y0, y1)
        .iter()
        .filter_map(|l| area.estimate_text_size(l, &label_font).ok())
        .map(|(w, _)| w)
        .max()
        .unwrap_or(0);
    let mut c = ChartBuilder::on(area)
        .caption(&chart.caption, ("sans-serif", 16))
        .margin(10)
        // Room for half of the last x label, which is centred on the axis's end.
        .margin_right(right_margin)
        .x_label_area_size(40)
        .y_label_area_size((widest + 5 + 8 + 13 + 10).max(72))
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(draw_err)?;
    let map = PixelMap::of(&c, (x0, x1), (y0, y1));
    // The rotated y description no longer than the plot is high, so that it never runs past it
    // into the tick labels of the panel above or below.
    let y_label = crate::place::fit(area, &chart.y_label, 13.0, map.clip[3] - map.clip[1]);
    let x_label = crate::place::fit(area, &chart.x_label, 13.0, map.clip[2] - map.clip[0]);
    c.configure_mesh()
        .x_desc(&x_label)
        .y_desc(&y_label)
        .label_style(("sans-serif", 12))
        .axis_desc_style(("sans-serif", 13))
        .light_line_style(RGBColor(238, 238, 238))
        .x_labels(x_ticks.max)
        .y_labels(y_ticks.max)
        .x_label_formatter(&|v| x_ticks.label(*v))
        .y_label_formatter(&|v| y_ticks.label(*v))
        .draw()
        .map_err(draw_err)?;
    let mut colour = 0usize;
    let mut grey = 0usize;
    let mut drawn: Vec<Vec<[f64; 2]>> = Vec::new();
    for s in &chart.series {
        let inside: Vec<(f64, f64)> =
            s.points.iter().copied().filter(|p| p.0.is_finite() && p.1.is_finite()).collect();
        drawn.push(inside.iter().map(|&p| map.point(p)).collect());
        // In a PNG the overlay draws the series anti-aliased; plotters then draws an empty
        // series, for the legend's entry.
        let shown = |pts: &Vec<(f64, f64)>| if overlay.active { Vec::new() } else { pts.clone() };
        match s.style {
            Style::Solid => {
                let col = PALETTE[colour % PALETTE.len()];
                colour += 1;
                if overlay.active {
                    overlay.strokes.push(map.stroke(inside.iter().copied(), col, 2.0));
                }
                c.draw_series(LineSeries::new(shown(&inside), col.stroke_width(2)))
                    .map_err(draw_err)?
                    .label(s.name.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], col.stroke_width(2)));
            }
            Style::Reference => {
                let shade = [RGBColor(60, 60, 60), RGBColor(120, 120, 120), RGBColor(170, 170, 170)];
                let col = shade[grey % shade.len()];
                grey += 1;
                if overlay.active {
                    overlay.strokes.push(map.stroke(inside.iter().copied(), col, 1.0));
                }
                c.draw_series(LineSeries::new(shown(&inside), col.stroke_width(1)))
                    .map_err(draw_err)?
                    .label(s.name.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], col.stroke_width(1)));
            }
            Style::Points => {
                let col = PALETTE[colour % PALETTE.len()];
                colour += 1;
                if overlay.active {
                    for &p in &inside {
                        overlay.strokes.push(map.stroke([p], col, 7.0));
                    }
                }
                c.draw_series(shown(&inside).into_iter().map(|p| Circle::new(p, 3, col.filled())))
                    .map_err(draw_err)?
                    .label(s.name.as_str())
                    .legend(move |(x, y)| Circle::new((x + 9, y), 3, col.filled()));
            }
        }
    }
    // The legend where it covers no series (plotters would put it in a corner regardless).
    let names: Vec<&str> = chart.series.iter().map(|s| s.name.as_str()).collect();
    let size = crate::place::legend_size(area, &names, 12.0);
    // Left off a plot too small to hold it.
    if let Some((lx, ly)) = crate::place::legend_spot(map.clip, size, &drawn) {
        c.configure_series_labels()
            .position(SeriesLabelPosition::Coordinate(lx, ly))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(200, 200, 200))
            .label_font(("sans-serif", 12))
            .draw()
            .map_err(draw_err)?;
    }
    Ok(())
}

fn draw_all<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    charts: &[Chart],
    overlay: &mut Overlay,
) -> Result<(), VizError>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(draw_err)?;
    let area = root.titled(title, ("sans-serif", 22)).map_err(draw_err)?;
    let cells = area.split_evenly((charts.len().max(1), 1));
    for (chart, cell) in charts.iter().zip(cells.iter()) {
        draw_panel(cell, chart, overlay)?;
    }
    Ok(())
}

/// Renders `charts` stacked top to bottom under `title`, `width` × `height` pixels.
///
/// # Errors
///
/// [`VizError::Option`] for a size out of range or no charts; [`VizError::Draw`] if drawing
/// fails.
///
/// ```
/// use vdyn_viz::charts::{Chart, Series, Style, render_charts};
/// use vdyn_viz::ImageFormat;
/// let chart = Chart {
///     caption: "a line".into(),
///     x_label: "speed [km/h]".into(),
///     y_label: "force [N]".into(),
///     series: vec![Series { name: "F".into(), points: vec![(0.0, 1.0), (100.0, 2.0)], style: Style::Solid }],
///     y_range: None,
///     x_range: None,
/// };
/// let svg = render_charts("title", &[chart], 800, 500, ImageFormat::Svg)?;
/// assert!(String::from_utf8(svg)?.contains("<svg"));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn render_charts(
    title: &str,
    charts: &[Chart],
    width: u32,
    height: u32,
    format: ImageFormat,
) -> Result<Vec<u8>, VizError> {
    if !(200..=8000).contains(&width) || !(150..=8000).contains(&height) {
        return Err(VizError::Option {
            option: "--size",
            message: format!("{width}x{height} px is out of range, expected 200..8000 x 150..8000"),
        });
    }
    if charts.is_empty() {
        return Err(VizError::Option { option: "--plot", message: "nothing to plot".to_string() });
    }
    register_font()?;
    let font = ab_glyph::FontRef::try_from_slice(crate::plot::FONT)
        .map_err(|_| VizError::Draw("the embedded font could not be loaded".to_string()))?;
    match format {
        ImageFormat::Svg => {
            let mut text = String::new();
            {
                let backend = Typeset::new(SVGBackend::with_string(&mut text, (width, height)), font, false);
                let root = backend.into_drawing_area();
                draw_all(&root, title, charts, &mut Overlay::default())?;
                root.present().map_err(|e| VizError::Draw(e.to_string()))?;
            }
            Ok(text.into_bytes())
        }
        ImageFormat::Png => {
            let mut pixels = vec![0u8; 3 * width as usize * height as usize];
            let mut overlay = Overlay::active();
            {
                // Text placed glyph by glyph with kerning, as the SVG's viewer places it.
                let backend =
                    Typeset::new(BitMapBackend::with_buffer(&mut pixels, (width, height)), font, true);
                let root = backend.into_drawing_area();
                draw_all(&root, title, charts, &mut overlay)?;
                root.present().map_err(|e| VizError::Draw(e.to_string()))?;
            }
            overlay.paint(&mut pixels, width, height);
            let mut out = Vec::new();
            let mut enc = png::Encoder::new(&mut out, width, height);
            enc.set_color(png::ColorType::Rgb);
            enc.set_depth(png::BitDepth::Eight);
            enc.set_compression(png::Compression::Best);
            let mut writer = enc.write_header().map_err(|e| VizError::Draw(e.to_string()))?;
            writer.write_image_data(&pixels).map_err(|e| VizError::Draw(e.to_string()))?;
            writer.finish().map_err(|e| VizError::Draw(e.to_string()))?;
            Ok(out)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chart() -> Chart {
        Chart {
            caption: "c".into(),
            x_label: "x [m]".into(),
            y_label: "y [N]".into(),
            series: vec![
                Series { name: "gear 1".into(), points: vec![(0.0, 5.0), (1.0, 4.0)], style: Style::Solid },
                Series {
                    name: "road load".into(),
                    points: vec![(0.0, 0.0), (1.0, 2.0)],
                    style: Style::Reference,
                },
            ],
            y_range: None,
            x_range: None,
        }
    }

    #[test]
    fn the_legend_covers_no_series_even_on_the_top_line() {
        // The braking chart's efficiency at η = 1 for every μ (ABS): plotters' upper-right legend
        // would sit on the line.
        let flat = Chart {
            caption: "braking efficiency against μ".into(),
            x_label: "tire-road friction μ [-]".into(),
            y_label: "efficiency η_b [-]".into(),
            series: vec![Series {
                name: "η_b = d / (d with all axles at μ)".into(),
                points: (1..=12).map(|i| (0.1 * f64::from(i), 1.0)).collect(),
                style: Style::Solid,
            }],
            y_range: Some((0.0, 1.05)),
            x_range: None,
        };
        for (w, h) in [(1000, 900), (600, 400), (400, 300)] {
            let svg = String::from_utf8(
                render_charts("T", &[chart(), flat.clone()], w, h, ImageFormat::Svg).unwrap(),
            )
            .unwrap();
            let legends = crate::place::svg::legends(&svg);
            // A legend larger than its plot is left off (the small first chart at 400x300).
            assert!(legends.len() == 2 || (w < 600 && legends.len() == 1), "{w}x{h}: {legends:?}");
            let lines = crate::place::svg::series(&svg);
            assert!(!lines.is_empty());
            for bx in &legends {
                assert_eq!(crate::place::hits(&lines, *bx), 0, "{w}x{h}: the legend {bx:?} covers a series");
            }
        }
    }

    #[test]
    fn a_shallow_png_line_is_anti_aliased_with_even_ink() {
        // A 2 px line rising 3 % across the plot, in the first palette colour (31, 95, 168): its
        // coverage of a pixel is (b − r)/137 over any grey, so each column's sum is its ink.
        let shallow = Chart {
            caption: "c".into(),
            x_label: "x [m]".into(),
            y_label: "y [N]".into(),
            series: vec![Series {
                name: "s".into(),
                points: vec![(0.0, 0.30), (1.0, 0.33)],
                style: Style::Solid,
            }],
            y_range: Some((0.0, 1.0)),
            x_range: Some((0.0, 1.0)),
        };
        let png = render_charts("T", &[shallow], 600, 400, ImageFormat::Png).unwrap();
        let mut reader = png::Decoder::new(std::io::Cursor::new(png)).read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        let (w, h) = (info.width as usize, info.height as usize);
        let cover = |i: usize, j: usize| {
            let p = &buf[3 * (j * w + i)..3 * (j * w + i) + 3];
            ((f64::from(p[2]) - f64::from(p[0])) / 137.0).clamp(0.0, 1.0)
        };
        let (mut partial, mut touched) = (0, 0);
        for i in 150..450 {
            let column: Vec<f64> = (0..h).map(|j| cover(i, j)).collect();
            let ink: f64 = column.iter().sum();
            assert!((ink - 2.0).abs() < 0.25, "column {i}: {ink} px of ink");
            touched += column.iter().filter(|&&c| c > 0.02).count();
            partial += column.iter().filter(|&&c| c > 0.02 && c < 0.98).count();
        }
        // Whole-pixel rasterizing leaves every pixel in or out; here most are in part.
        assert!(partial * 2 > touched, "{partial} of {touched} line pixels in part");
    }

    #[test]
    fn svg_has_the_legend_and_png_is_a_png() {
        let svg =
            String::from_utf8(render_charts("T", &[chart()], 600, 400, ImageFormat::Svg).unwrap()).unwrap();
        assert!(svg.contains("gear 1") && svg.contains("road load") && svg.contains("y [N]"));
        let png = render_charts("T", &[chart(), chart()], 600, 400, ImageFormat::Png).unwrap();
        assert_eq!(&png[1..4], b"PNG");
    }

    #[test]
    fn png_text_is_kerned_and_sized_as_in_the_svg() {
        // The title, 22 in plotters' size (an em of 22 / 1.24 px), centred at the top: its ink is
        // as wide as its kerned advance (AV pairs kern strongly in DejaVu Sans), not 6.5 % larger.
        let title = "AVAVAVAVAV";
        let png = render_charts(title, &[chart()], 600, 400, ImageFormat::Png).unwrap();
        let (first, last) = crate::typeset::ink_span(&png, 0..30).unwrap();
        let want = crate::typeset::text_width(22.0 / crate::typeset::SIZE_PER_EM, title);
        let ink = (last + 1 - first) as f64;
        assert!((ink - want).abs() <= 2.0, "ink {ink} px vs the kerned advance {want} px");
    }

    #[test]
    fn tick_labels_have_the_digits_of_their_step_and_room_at_the_end() {
        let mut c = chart();
        c.series[0].points = vec![(0.0, 15000.0), (0.3, -15000.0)];
        c.x_range = Some((-0.3, 0.3));
        let svg = String::from_utf8(render_charts("T", &[c], 600, 400, ImageFormat::Svg).unwrap()).unwrap();
        // The SVG's text elements: (x, text).
        let texts: Vec<(f64, String)> = svg
            .split("<text")
            .skip(1)
            .filter_map(|t| {
                let x = t.split("x=\"").nth(1)?.split('"').next()?.parse().ok()?;
                let body = t.split('>').nth(1)?.split('<').next()?.trim().to_string();
                Some((x, body))
            })
            .collect();
        let labels: Vec<&str> = texts.iter().map(|(_, t)| t.as_str()).collect();
        // Whole thousands without decimals, tenths with one; no negative zero.
        assert!(
            labels.contains(&"10000") && labels.contains(&"-15000") && labels.contains(&"0.3"),
            "{labels:?}"
        );
        assert!(
            !labels.iter().any(|l| l.ends_with("000.0") || *l == "-0" || l.starts_with("-0.0")),
            "{labels:?}"
        );
        // The last x label is centred on the axis's end and fits in the picture.
        let (x, _) = texts.iter().find(|(_, t)| t == "0.3").unwrap();
        let half = 0.5 * crate::typeset::text_width(12.0 / crate::typeset::SIZE_PER_EM, "0.3");
        assert!(x + half <= 600.0, "0.3 at {x} px, half {half} px");
    }

    #[test]
    fn bad_size_and_empty_are_errors() {
        assert!(render_charts("T", &[chart()], 10, 400, ImageFormat::Svg).is_err());
        assert!(render_charts("T", &[], 600, 400, ImageFormat::Svg).is_err());
    }

    #[test]
    fn ranges_start_at_zero_for_positive_data() {
        assert_eq!(range([2.0, 4.0].into_iter(), true).0, 0.0);
        let (lo, hi) = range([-1.0, 1.0].into_iter(), true);
        assert!(lo < -1.0 && hi > 1.0);
    }
}
