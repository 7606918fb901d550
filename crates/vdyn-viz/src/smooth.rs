//! Anti-aliased lines and dots for the PNG charts.
//!
//! plotters' bitmap backend draws a line through whole-pixel vertices with no anti-aliasing, so
//! a shallow 2 px line stair-steps. In a PNG the charts instead hand their series to an
//! [`Overlay`] in sub-pixel coordinates ([`PixelMap`]), which paints them after the chart: each
//! pixel takes the stroke's colour in proportion to how much of it the stroke covers (the
//! coverage of a pixel whose centre lies d from the stroke's centre line is
//! clamp(w/2 + 1/2 − d, 0, 1) for a stroke of width w, a box filter of the pixel). The SVG keeps
//! plotters' own vector lines.

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// One stroke: a polyline (a single point is a dot of diameter `width`) in pixel coordinates
/// (x right, y down, pixel (i, j) covering [i, i + 1) × [j, j + 1)), clipped to a box.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Stroke {
    /// Vertices [px].
    pub points: Vec<[f64; 2]>,
    /// Colour.
    pub colour: RGBColor,
    /// Width [px] (a dot's diameter).
    pub width: f64,
    /// Clip box (x0, y0, x1, y1) [px].
    pub clip: [f64; 4],
}

/// The strokes of one PNG, painted after plotters has drawn the rest; inactive for SVG, where
/// the series are drawn by plotters.
#[derive(Debug, Default)]
pub(crate) struct Overlay {
    /// Whether the series go here (PNG) rather than to plotters (SVG).
    pub active: bool,
    /// The strokes, painted in order.
    pub strokes: Vec<Stroke>,
}

impl Overlay {
    /// An overlay that takes the series (PNG).
    pub fn active() -> Self {
        Overlay { active: true, strokes: Vec::new() }
    }

    /// Paints every stroke into `rgb` (8-bit RGB, `w` × `h` pixels, rows top to bottom).
    pub fn paint(&self, rgb: &mut [u8], w: u32, h: u32) {
        for s in &self.strokes {
            paint(rgb, w, h, s);
        }
    }
}

/// Distance from `p` to the segment a–b.
fn distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 { (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0) } else { 0.0 };
    (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
}

/// Paints one stroke into `rgb` (8-bit RGB, `w` × `h` pixels, rows top to bottom).
pub(crate) fn paint(rgb: &mut [u8], w: u32, h: u32, s: &Stroke) {
    let half = 0.5 * s.width;
    let reach = half + 1.0;
    let finite: Vec<[f64; 2]> =
        s.points.iter().copied().filter(|p| p[0].is_finite() && p[1].is_finite()).collect();
    if finite.is_empty() {
        return;
    }
    // The box the stroke can touch, inside the clip and the image.
    let lo_x = finite.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min) - reach;
    let hi_x = finite.iter().map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max) + reach;
    let lo_y = finite.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min) - reach;
    let hi_y = finite.iter().map(|p| p[1]).fold(f64::NEG_INFINITY, f64::max) + reach;
    let x0 = lo_x.max(s.clip[0]).max(0.0).floor() as i64;
    let y0 = lo_y.max(s.clip[1]).max(0.0).floor() as i64;
    let x1 = hi_x.min(s.clip[2]).min(f64::from(w)).ceil() as i64;
    let y1 = hi_y.min(s.clip[3]).min(f64::from(h)).ceil() as i64;
    if x1 <= x0 || y1 <= y0 {
        return;
    }
    let (bw, bh) = ((x1 - x0) as usize, (y1 - y0) as usize);
    // The largest coverage of each pixel over the segments, so that joints are not painted twice.
    let mut cover = vec![0.0_f32; bw * bh];
    let segments: Vec<([f64; 2], [f64; 2])> = if finite.len() == 1 {
        vec![(finite[0], finite[0])]
    } else {
        finite.windows(2).map(|p| (p[0], p[1])).collect()
    };
    for (a, b) in segments {
        let sx0 = ((a[0].min(b[0]) - reach).floor() as i64).max(x0);
        let sx1 = ((a[0].max(b[0]) + reach).ceil() as i64).min(x1);
        let sy0 = ((a[1].min(b[1]) - reach).floor() as i64).max(y0);
        let sy1 = ((a[1].max(b[1]) + reach).ceil() as i64).min(y1);
        for j in sy0..sy1 {
            for i in sx0..sx1 {
                let d = distance([i as f64 + 0.5, j as f64 + 0.5], a, b);
                let c = (half + 0.5 - d).clamp(0.0, 1.0) as f32;
                if c > 0.0 {
                    let k = (j - y0) as usize * bw + (i - x0) as usize;
                    if let Some(slot) = cover.get_mut(k) {
                        *slot = slot.max(c);
                    }
                }
            }
        }
    }
    let colour = [s.colour.0, s.colour.1, s.colour.2];
    for j in 0..bh {
        for i in 0..bw {
            let c = cover[j * bw + i];
            if c <= 0.0 {
                continue;
            }
            let (px, py) = (x0 as usize + i, y0 as usize + j);
            let at = 3 * (py * w as usize + px);
            if let Some(pixel) = rgb.get_mut(at..at + 3) {
                for (v, &target) in pixel.iter_mut().zip(&colour) {
                    let blended = f32::from(*v) * (1.0 - c) + f32::from(target) * c;
                    *v = blended.round().clamp(0.0, 255.0) as u8;
                }
            }
        }
    }
}

/// Fills the polygon `points` [px] (even–odd rule) into `rgb` with `colour`, each pixel covered
/// in proportion: four sample rows per pixel, each span's ends to the exact fraction of a pixel.
pub(crate) fn fill(rgb: &mut [u8], w: u32, h: u32, points: &[[f64; 2]], colour: RGBColor) {
    const SUB: usize = 4;
    let pts: Vec<[f64; 2]> =
        points.iter().copied().filter(|p| p[0].is_finite() && p[1].is_finite()).collect();
    if pts.len() < 3 {
        return;
    }
    let lo_x = pts.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min).floor().max(0.0);
    let hi_x = pts.iter().map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max).ceil().min(f64::from(w));
    let lo_y = pts.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min).floor().max(0.0);
    let hi_y = pts.iter().map(|p| p[1]).fold(f64::NEG_INFINITY, f64::max).ceil().min(f64::from(h));
    if hi_x <= lo_x || hi_y <= lo_y {
        return;
    }
    let (x0, bw) = (lo_x as usize, (hi_x - lo_x) as usize);
    let target = [colour.0, colour.1, colour.2];
    let mut row = vec![0.0_f32; bw];
    let mut xs: Vec<f64> = Vec::new();
    for j in lo_y as usize..hi_y as usize {
        row.iter_mut().for_each(|c| *c = 0.0);
        for k in 0..SUB {
            let y = j as f64 + (k as f64 + 0.5) / SUB as f64;
            xs.clear();
            for (i, a) in pts.iter().enumerate() {
                let b = pts[(i + 1) % pts.len()];
                if (a[1] <= y) != (b[1] <= y) {
                    xs.push(a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1]));
                }
            }
            xs.sort_by(f64::total_cmp);
            for span in xs.chunks_exact(2) {
                let (s0, s1) = (span[0].max(lo_x), span[1].min(hi_x));
                if s1 <= s0 {
                    continue;
                }
                let (i0, i1) = (s0.floor() as usize, (s1.ceil() as usize).min(x0 + bw));
                for i in i0..i1 {
                    let cover = (s1.min(i as f64 + 1.0) - s0.max(i as f64)).max(0.0);
                    if let Some(c) = row.get_mut(i - x0) {
                        *c += (cover / SUB as f64) as f32;
                    }
                }
            }
        }
        for (i, &c) in row.iter().enumerate() {
            if c <= 0.0 {
                continue;
            }
            let c = c.min(1.0);
            let at = 3 * (j * w as usize + x0 + i);
            if let Some(pixel) = rgb.get_mut(at..at + 3) {
                for (v, &t) in pixel.iter_mut().zip(&target) {
                    *v = (f32::from(*v) * (1.0 - c) + f32::from(t) * c).round().clamp(0.0, 255.0) as u8;
                }
            }
        }
    }
}

/// The dashes of the polyline `points` [px]: `on` px drawn, `off` px left out, from its start.
pub(crate) fn dashes(points: &[[f64; 2]], on: f64, off: f64) -> Vec<Vec<[f64; 2]>> {
    let mut out: Vec<Vec<[f64; 2]>> = Vec::new();
    let mut current: Vec<[f64; 2]> = Vec::new();
    // Where along the dash pattern (of length on + off) the walk is.
    let mut phase = 0.0_f64;
    let period = (on + off).max(f64::MIN_POSITIVE);
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let l = (b[0] - a[0]).hypot(b[1] - a[1]);
        let at = |t: f64| {
            [
                a[0] + (b[0] - a[0]) * t / l.max(f64::MIN_POSITIVE),
                a[1] + (b[1] - a[1]) * t / l.max(f64::MIN_POSITIVE),
            ]
        };
        let mut t = 0.0;
        while t < l {
            let drawing = phase < on;
            let step = if drawing { on - phase } else { period - phase }.min(l - t);
            if drawing {
                if current.is_empty() {
                    current.push(at(t));
                }
                current.push(at(t + step));
            } else if !current.is_empty() {
                out.push(std::mem::take(&mut current));
            }
            t += step;
            phase = (phase + step) % period;
        }
    }
    if current.len() > 1 {
        out.push(current);
    }
    out
}

/// The map from a chart's data coordinates to sub-pixel coordinates of its backend, the same
/// affine map plotters rounds to whole pixels, and the chart's plotting area as the clip box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PixelMap {
    x: (f64, f64, f64, f64),
    y: (f64, f64, f64, f64),
    /// The plotting area (x0, y0, x1, y1) [px].
    pub clip: [f64; 4],
}

impl PixelMap {
    /// The map of `chart`, whose data ranges are `x` and `y`.
    pub fn of<DB: DrawingBackend>(
        chart: &ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
        x: (f64, f64),
        y: (f64, f64),
    ) -> Self {
        let spec = chart.as_coord_spec();
        let lo = spec.translate(&(x.0, y.0));
        let hi = spec.translate(&(x.1, y.1));
        let (xr, yr) = chart.plotting_area().get_pixel_range();
        PixelMap {
            x: (x.0, x.1, f64::from(lo.0), f64::from(hi.0)),
            y: (y.0, y.1, f64::from(lo.1), f64::from(hi.1)),
            clip: [f64::from(xr.start), f64::from(yr.start), f64::from(xr.end), f64::from(yr.end)],
        }
    }

    /// The centre of the pixel plotters would put (x, y) in, before its rounding.
    pub fn point(&self, (x, y): (f64, f64)) -> [f64; 2] {
        let along = |v: f64, (a, b, pa, pb): (f64, f64, f64, f64)| {
            if b == a { 0.5 * (pa + pb) } else { pa + (v - a) / (b - a) * (pb - pa) }
        };
        [along(x, self.x) + 0.5, along(y, self.y) + 0.5]
    }

    /// A stroke through `points` (data coordinates), clipped to the plotting area.
    pub fn stroke(
        &self,
        points: impl IntoIterator<Item = (f64, f64)>,
        colour: RGBColor,
        width: f64,
    ) -> Stroke {
        Stroke { points: points.into_iter().map(|p| self.point(p)).collect(), colour, width, clip: self.clip }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_shallow_line_covers_each_column_with_its_width_of_ink() {
        // A 2 px line rising 3 px over 100: in every column the coverage sums to its width, so
        // no column has a step of twice the ink (the stair-step of whole-pixel rasterizing).
        let (w, h) = (120u32, 20u32);
        let mut rgb = vec![255u8; 3 * (w * h) as usize];
        let s = Stroke {
            points: vec![[10.0, 12.0], [110.0, 9.0]],
            colour: RGBColor(0, 0, 0),
            width: 2.0,
            clip: [0.0, 0.0, 120.0, 20.0],
        };
        paint(&mut rgb, w, h, &s);
        for i in 15..105 {
            let ink: f64 =
                (0..h as usize).map(|j| 1.0 - f64::from(rgb[3 * (j * w as usize + i)]) / 255.0).sum();
            assert!((ink - 2.0).abs() < 0.1, "column {i}: {ink} px of ink");
        }
    }

    #[test]
    fn a_filled_square_covers_its_area_and_its_edge_pixels_in_part() {
        // A 10.5 px square from (2.25, 3): pixel column 2 is three quarters inside it.
        let (w, h) = (20u32, 20u32);
        let mut rgb = vec![255u8; 3 * (w * h) as usize];
        fill(&mut rgb, w, h, &[[2.25, 3.0], [12.75, 3.0], [12.75, 13.5], [2.25, 13.5]], RGBColor(0, 0, 0));
        let ink: f64 = rgb.chunks(3).map(|p| 1.0 - f64::from(p[0]) / 255.0).sum();
        assert!((ink - 10.5 * 10.5).abs() < 0.5, "{ink}");
        assert_eq!(rgb[3 * (5 * w as usize + 6)], 0, "inside");
        let edge = rgb[3 * (5 * w as usize + 2)];
        assert!((55..=75).contains(&edge), "a three-quarters covered edge pixel: {edge}");
    }

    #[test]
    fn dashes_follow_the_pattern_round_corners() {
        // 6 on, 4 off along an L of 10 + 10 px: dashes [0, 6], [10, 16] (round the corner).
        let d = dashes(&[[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]], 6.0, 4.0);
        assert_eq!(d.len(), 2);
        assert_eq!(d[0], vec![[0.0, 0.0], [6.0, 0.0]]);
        assert_eq!(d[1], vec![[10.0, 0.0], [10.0, 6.0]]);
    }

    #[test]
    fn strokes_stay_in_their_clip_box() {
        let (w, h) = (50u32, 50u32);
        let mut rgb = vec![255u8; 3 * (w * h) as usize];
        let s = Stroke {
            points: vec![[0.0, 25.0], [50.0, 25.0]],
            colour: RGBColor(0, 0, 0),
            width: 3.0,
            clip: [10.0, 0.0, 40.0, 50.0],
        };
        paint(&mut rgb, w, h, &s);
        for i in (0..10).chain(40..50) {
            assert_eq!(rgb[3 * (25 * w as usize + i)], 255, "column {i} is outside the clip");
        }
        assert_eq!(rgb[3 * (25 * w as usize + 20)], 0);
    }
}
