//! Charts of curves: a grid of x–y line charts with legends, as SVG or PNG (the tire curves of
//! `vdyn tire`: F_y(α) at several loads, F_x(κ), M_z(α), the combined-slip envelope).
//!
//! The renderer knows nothing about tires: the caller gives each chart its axis labels (with
//! units) and its curves already in the units to show. A chart with `equal_scale` draws both
//! axes at the same scale (the friction envelope, where F_x and F_y compare as a vector). The
//! legend goes where it covers no curve; in PNG the curves are painted anti-aliased.

use crate::VizError;
use crate::plot::{ImageFormat, register_font};
use crate::smooth::{Overlay, PixelMap};
use crate::typeset::Typeset;
use plotters::coord::Shift;
use plotters::prelude::*;

/// One labelled curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// Legend text.
    pub label: String,
    /// The points, in drawing order (x, y in the chart's units).
    pub points: Vec<(f64, f64)>,
}

/// One chart of the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    /// Caption over the chart.
    pub caption: String,
    /// x-axis label with its unit, e.g. `slip angle α [deg]`.
    pub x_label: String,
    /// y-axis label with its unit.
    pub y_label: String,
    /// The curves.
    pub curves: Vec<Curve>,
    /// Draw both axes at the same scale.
    pub equal_scale: bool,
}

/// A page of charts.
#[derive(Debug, Clone, PartialEq)]
pub struct ChartPage {
    /// Title over the page.
    pub title: String,
    /// A note under the title (the axes' convention), or empty.
    pub subtitle: String,
    /// The charts, laid out two per row.
    pub charts: Vec<Chart>,
    /// Width [px].
    pub width: u32,
    /// Height [px].
    pub height: u32,
}

const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 95, 168),
    RGBColor(200, 82, 0),
    RGBColor(40, 140, 60),
    RGBColor(150, 50, 150),
    RGBColor(120, 120, 120),
    RGBColor(190, 30, 45),
];

fn draw_err<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> VizError {
    VizError::Draw(e.to_string())
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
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
    (lo - 0.05 * span, hi + 0.05 * span)
}

/// Renders a page of charts as SVG text or PNG bytes.
pub fn render_charts(page: &ChartPage, format: ImageFormat) -> Result<Vec<u8>, VizError> {
    let (w, h) = (page.width, page.height);
    if !(300..=8000).contains(&w) || !(200..=8000).contains(&h) {
        return Err(VizError::Option {
            option: "--size",
            message: format!("{w}x{h} px is out of range, expected 300..8000 x 200..8000"),
        });
    }
    if page.charts.is_empty() {
        return Err(VizError::Option { option: "--plot", message: "no charts to draw".into() });
    }
    register_font()?;
    let font = ab_glyph::FontRef::try_from_slice(crate::plot::FONT)
        .map_err(|_| VizError::Draw("the embedded font could not be loaded".to_string()))?;
    match format {
        ImageFormat::Svg => {
            let mut text = String::new();
            {
                let backend = Typeset::new(SVGBackend::with_string(&mut text, (w, h)), font, false);
                let root = backend.into_drawing_area();
                draw_page(&root, page, &mut Overlay::default())?;
                root.present().map_err(|e| VizError::Draw(e.to_string()))?;
            }
            Ok(text.into_bytes())
        }
        ImageFormat::Png => {
            let mut pixels = vec![0u8; 3 * w as usize * h as usize];
            // The curves anti-aliased, over what plotters draws.
            let mut overlay = Overlay::active();
            {
                // Text placed glyph by glyph with kerning, as the SVG's viewer places it.
                let backend = Typeset::new(BitMapBackend::with_buffer(&mut pixels, (w, h)), font, true);
                let root = backend.into_drawing_area();
                draw_page(&root, page, &mut overlay)?;
                root.present().map_err(|e| VizError::Draw(e.to_string()))?;
            }
            overlay.paint(&mut pixels, w, h);
            crate::plot::encode_png(&pixels, w, h)
        }
    }
}

fn draw_page<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    page: &ChartPage,
    overlay: &mut Overlay,
) -> Result<(), VizError>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(draw_err)?;
    let area = root.titled(&page.title, ("sans-serif", 22)).map_err(draw_err)?;
    let area = if page.subtitle.is_empty() {
        area
    } else {
        let (_, ah) = area.dim_in_pixel();
        let (note, rest) = area.split_vertically(22.min(ah / 4));
        note.draw(&Text::new(page.subtitle.as_str(), (10, 3), ("sans-serif", 13).into_font().color(&BLACK)))
            .map_err(draw_err)?;
        rest
    };
    let cols = if page.charts.len() == 1 { 1 } else { 2 };
    let rows = page.charts.len().div_ceil(cols);
    let cells = area.split_evenly((rows, cols));
    for (chart, cell) in page.charts.iter().zip(cells.iter()) {
        draw_chart(cell, chart, overlay)?;
    }
    Ok(())
}

fn draw_chart<DB: DrawingBackend>(
    cell: &DrawingArea<DB, Shift>,
    chart: &Chart,
    overlay: &mut Overlay,
) -> Result<(), VizError>
where
    DB::ErrorType: 'static,
{
    let all = || chart.curves.iter().flat_map(|c| c.points.iter());
    let (mut x0, mut x1) = range(all().map(|p| p.0));
    let (mut y0, mut y1) = range(all().map(|p| p.1));
    if chart.equal_scale {
        let (pw, ph) = cell.dim_in_pixel();
        let (plot_w, plot_h) = ((pw as f64 - 90.0).max(50.0), (ph as f64 - 70.0).max(50.0));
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
    }
    // Tick labels with the decimals their step needs (`15`, not `15.0`), never `-0`.
    let (x_ticks, y_ticks) = (crate::plot::Ticks::new(x0, x1, 10), crate::plot::Ticks::new(y0, y1, 10));
    let right_margin = crate::plot::end_margin(&x_ticks.labels(x0, x1), 12, 8);
    let mut ctx = ChartBuilder::on(cell)
        .caption(&chart.caption, ("sans-serif", 15))
        .margin(8)
        // Room for half of the last x label, which is centred on the axis's end.
        .margin_right(right_margin)
        .x_label_area_size(36)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(draw_err)?;
    let map = PixelMap::of(&ctx, (x0, x1), (y0, y1));
    // Descriptions no longer than their axes, so that the rotated one never runs past the plot.
    let y_label = crate::place::fit(cell, &chart.y_label, 13.0, map.clip[3] - map.clip[1]);
    let x_label = crate::place::fit(cell, &chart.x_label, 13.0, map.clip[2] - map.clip[0]);
    ctx.configure_mesh()
        .x_desc(x_label.as_str())
        .y_desc(y_label.as_str())
        .label_style(("sans-serif", 12))
        .axis_desc_style(("sans-serif", 13))
        .light_line_style(RGBColor(240, 240, 240))
        .max_light_lines(2)
        .x_labels(x_ticks.max)
        .y_labels(y_ticks.max)
        .x_label_formatter(&|v| x_ticks.label(*v))
        .y_label_formatter(&|v| y_ticks.label(*v))
        .draw()
        .map_err(draw_err)?;
    // The axes through the origin, where it is in view.
    let grey = RGBColor(160, 160, 160);
    if x0 < 0.0 && x1 > 0.0 {
        ctx.draw_series(LineSeries::new([(0.0, y0), (0.0, y1)], grey)).map_err(draw_err)?;
    }
    if y0 < 0.0 && y1 > 0.0 {
        ctx.draw_series(LineSeries::new([(x0, 0.0), (x1, 0.0)], grey)).map_err(draw_err)?;
    }
    let mut drawn = Vec::new();
    for (i, curve) in chart.curves.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let pts: Vec<(f64, f64)> =
            curve.points.iter().copied().filter(|p| p.0.is_finite() && p.1.is_finite()).collect();
        drawn.push(pts.iter().map(|&p| map.point(p)).collect::<Vec<_>>());
        // In a PNG the overlay draws the curve anti-aliased; plotters an empty series, for the
        // legend's entry.
        let shown = if overlay.active {
            overlay.strokes.push(map.stroke(pts, color, 2.0));
            Vec::new()
        } else {
            pts
        };
        ctx.draw_series(LineSeries::new(shown, color.stroke_width(2)))
            .map_err(draw_err)?
            .label(curve.label.as_str())
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], color.stroke_width(2)));
    }
    // Where it covers no curve (plotters would put it in a corner regardless); left off a plot
    // too small to hold it.
    let names: Vec<&str> = chart.curves.iter().map(|c| c.label.as_str()).collect();
    let size = crate::place::legend_size(cell, &names, 12.0);
    let spot = crate::place::legend_spot(map.clip, size, &drawn);
    if let (true, Some((lx, ly))) = (chart.curves.iter().any(|c| !c.label.is_empty()), spot) {
        ctx.configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(200, 200, 200))
            .label_font(("sans-serif", 12))
            .position(SeriesLabelPosition::Coordinate(lx, ly))
            .draw()
            .map_err(draw_err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn page() -> ChartPage {
        let curve = |label: &str, k: f64| Curve {
            label: label.into(),
            points: (0..=20).map(|i| (i as f64 - 10.0, k * (0.2 * (i as f64 - 10.0)).atan())).collect(),
        };
        ChartPage {
            title: "test".into(),
            subtitle: "ISO-W axes".into(),
            charts: vec![
                Chart {
                    caption: "a".into(),
                    x_label: "x [deg]".into(),
                    y_label: "y [N]".into(),
                    curves: vec![curve("2 kN", 1.0), curve("4 kN", 2.0)],
                    equal_scale: false,
                },
                Chart {
                    caption: "b".into(),
                    x_label: "Fx [N]".into(),
                    y_label: "Fy [N]".into(),
                    curves: vec![curve("", 1.0)],
                    equal_scale: true,
                },
            ],
            width: 900,
            height: 600,
        }
    }

    #[test]
    fn png_text_is_kerned_and_sized_as_in_the_svg() {
        // The page title, 22 in plotters' size (an em of 22 / 1.24 px), centred at the top.
        let mut p = page();
        p.title = "AVAVAVAVAV".into();
        let png = render_charts(&p, ImageFormat::Png).unwrap();
        let (first, last) = crate::typeset::ink_span(&png, 0..28).unwrap();
        let want = crate::typeset::text_width(22.0 / crate::typeset::SIZE_PER_EM, &p.title);
        let ink = (last + 1 - first) as f64;
        assert!((ink - want).abs() <= 2.0, "ink {ink} px vs the kerned advance {want} px");
    }

    #[test]
    fn svg_and_png_render_with_labels() {
        let svg = String::from_utf8(render_charts(&page(), ImageFormat::Svg).unwrap()).unwrap();
        assert!(svg.contains("<svg") && svg.contains("4 kN") && svg.contains("x [deg]"));
        let png = render_charts(&page(), ImageFormat::Png).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
        let mut bad = page();
        bad.width = 10;
        assert!(render_charts(&bad, ImageFormat::Svg).unwrap_err().to_string().contains("--size"));
        bad.width = 900;
        bad.charts.clear();
        assert!(render_charts(&bad, ImageFormat::Svg).is_err());
    }
}
