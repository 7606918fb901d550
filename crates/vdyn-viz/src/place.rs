//! Places the parts of a chart that plotters puts at fixed spots: the series legend, which
//! plotters draws in a corner whatever lies under it, goes where it covers no series (measured),
//! and an axis description that does not fit along its axis is shortened to fit.

use plotters::prelude::*;

/// plotters' series-label box: the sample's width and the margin round the text [px].
const SAMPLE: f64 = 30.0;
const MARGIN: f64 = 10.0;
/// Line height of the legend's text [its font size].
const LINE_HEIGHT: f64 = 1.25;

/// The size (w, h) [px] of plotters' legend box for `labels` in `font` (its size `size`).
pub(crate) fn legend_size<DB: DrawingBackend, CT: plotters::coord::CoordTranslate>(
    area: &DrawingArea<DB, CT>,
    labels: &[&str],
    size: f64,
) -> (f64, f64) {
    let font = TextStyle::from(("sans-serif", size).into_font());
    let widest = labels
        .iter()
        .filter_map(|l| area.estimate_text_size(l, &font).ok())
        .map(|(w, _)| f64::from(w))
        .fold(0.0, f64::max);
    let n = labels.len().max(1) as f64;
    // A few px more than plotters' own measure, which differs slightly from the typeset one.
    (
        1.04 * widest + SAMPLE + 2.0 * MARGIN + 4.0,
        (n - 1.0) * LINE_HEIGHT * size + 1.2 * size + 2.0 * MARGIN + 2.0,
    )
}

/// Whether the segment a–b crosses or lies in the box (x0, y0, x1, y1).
pub(crate) fn segment_hits_box(a: [f64; 2], b: [f64; 2], bx: [f64; 4]) -> bool {
    let inside = |p: [f64; 2]| p[0] >= bx[0] && p[0] <= bx[2] && p[1] >= bx[1] && p[1] <= bx[3];
    if inside(a) || inside(b) {
        return true;
    }
    let d = [b[0] - a[0], b[1] - a[1]];
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (p, q) in [(-d[0], a[0] - bx[0]), (d[0], bx[2] - a[0]), (-d[1], a[1] - bx[1]), (d[1], bx[3] - a[1])] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    t0 <= t1
}

/// How many segments of `lines` [px] cross the box.
pub(crate) fn hits(lines: &[Vec<[f64; 2]>], bx: [f64; 4]) -> usize {
    lines
        .iter()
        .map(|l| match l.as_slice() {
            [p] => usize::from(segment_hits_box(*p, *p, bx)),
            _ => l.windows(2).filter(|w| segment_hits_box(w[0], w[1], bx)).count(),
        })
        .sum()
}

/// The top-left corner, relative to the plotting area `plot` (x0, y0, x1, y1) [px], of a legend
/// box of `size` [px] that crosses none of `lines` [px] if it can: the upper right corner, then
/// the other corners and the middles of the edges, then anywhere on a grid over the plot; else
/// the spot that crosses fewest. `None` when the box is larger than the plot: it would hide it.
pub(crate) fn legend_spot(plot: [f64; 4], size: (f64, f64), lines: &[Vec<[f64; 2]>]) -> Option<(i32, i32)> {
    let inset = 6.0;
    let (w, h) = size;
    let (l, r) = (plot[0] + inset, plot[2] - inset - w);
    let (t, b) = (plot[1] + inset, plot[3] - inset - h);
    if r < l || b < t {
        return None;
    }
    let (mx, my) = (0.5 * (l + r), 0.5 * (t + b));
    let named = [(r, t), (l, t), (r, b), (l, b), (mx, t), (mx, b), (r, my), (l, my)];
    let steps = 8;
    let grid = (0..=steps).flat_map(|j| {
        (0..=steps).map(move |i| {
            let (fi, fj) = (f64::from(i) / f64::from(steps), f64::from(j) / f64::from(steps));
            (r + (l - r) * fi, t + (b - t) * fj)
        })
    });
    let mut best = (usize::MAX, named[0]);
    for (x, y) in named.into_iter().chain(grid) {
        let n = hits(lines, [x, y, x + w, y + h]);
        if n < best.0 {
            best = (n, (x, y));
        }
        if n == 0 {
            break;
        }
    }
    let (x, y) = best.1;
    Some(((x - plot[0]).round() as i32, (y - plot[1]).round() as i32))
}

/// `text` shortened with an ellipsis to fit in `room` [px] at plotters size `size` (its unit in
/// brackets kept: `lateral accel. [m/s²]` becomes `lateral… [m/s²]`), the unit alone, or nothing
/// when not even that fits; `text` itself when it fits.
pub(crate) fn fit<DB: DrawingBackend, CT: plotters::coord::CoordTranslate>(
    area: &DrawingArea<DB, CT>,
    text: &str,
    size: f64,
    room: f64,
) -> String {
    let font = TextStyle::from(("sans-serif", size).into_font());
    let width = |s: &str| area.estimate_text_size(s, &font).map_or(0.0, |(w, _)| f64::from(w));
    if width(text) <= room {
        return text.to_string();
    }
    let (name, unit) = match text.rfind(" [") {
        Some(i) => (&text[..i], &text[i..]),
        None => (text, ""),
    };
    let chars: Vec<char> = name.chars().collect();
    for keep in (1..chars.len()).rev() {
        let s: String = chars[..keep].iter().collect();
        let candidate = format!("{}…{unit}", s.trim_end());
        if width(&candidate) <= room {
            return candidate;
        }
    }
    // Not even the name's first letter fits: the unit alone, which says the most, or nothing.
    let unit = unit.trim();
    if width(unit) <= room { unit.to_string() } else { String::new() }
}

/// Reading plotters' SVG back, for the tests of the placement: its text (with each one's box)
/// and its legend boxes and polylines.
#[cfg(test)]
pub(crate) mod svg {
    /// The value of attribute `name` in the tag text `tag`.
    fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
        let key = format!(" {name}=\"");
        let at = tag.find(&key)? + key.len();
        let rest = tag.get(at..)?;
        Some(&rest[..rest.find('"')?])
    }

    fn num(tag: &str, name: &str) -> f64 {
        attr(tag, name).and_then(|v| v.parse().ok()).unwrap_or(f64::NAN)
    }

    /// Every `<name …>` tag's text (up to its `>`) and what follows it up to the next `<`.
    fn tags<'a>(svg: &'a str, name: &str) -> Vec<(&'a str, &'a str)> {
        let open = format!("<{name} ");
        svg.match_indices(&open)
            .filter_map(|(i, _)| {
                let rest = &svg[i..];
                let end = rest.find('>')?;
                let after = &rest[end + 1..];
                Some((&rest[..end], &after[..after.find('<').unwrap_or(after.len())]))
            })
            .collect()
    }

    /// One text: its box (x0, y0, x1, y1) [px], whether it is rotated, and its text.
    #[derive(Debug, Clone)]
    pub(crate) struct Label {
        pub boxed: [f64; 4],
        pub rotated: bool,
        pub text: String,
    }

    /// The texts of plotters' SVG with their boxes, measured in the embedded font.
    pub(crate) fn labels(svg: &str) -> Vec<Label> {
        tags(svg, "text")
            .into_iter()
            .map(|(tag, content)| {
                let text = content.trim().replace("&amp;", "&").replace("&lt;", "<").replace("&gt;", ">");
                let (x, y, size) = (num(tag, "x"), num(tag, "y"), num(tag, "font-size"));
                let w = crate::typeset::text_width(size, &text);
                let h = 1.2 * size;
                let rotated = tag.contains("rotate(270");
                // plotters writes dy 0.76em (top at y) or 0.5ex (centred on y).
                let top = if attr(tag, "dy") == Some("0.76em") { 0.0 } else { -0.5 * h };
                let (along0, along1) = match attr(tag, "text-anchor") {
                    Some("middle") => (-0.5 * w, 0.5 * w),
                    Some("end") => (-w, 0.0),
                    _ => (0.0, w),
                };
                let boxed = if rotated {
                    // Turned a quarter turn anticlockwise about (x, y): along the text is up the
                    // page, its top towards +x.
                    [x + top, y - along1, x + top + h, y - along0]
                } else {
                    [x + along0, y + top, x + along1, y + top + h]
                };
                Label { boxed, rotated, text }
            })
            .filter(|l| !l.text.is_empty())
            .collect()
    }

    /// The legend boxes (plotters' translucent white rectangles).
    pub(crate) fn legends(svg: &str) -> Vec<[f64; 4]> {
        tags(svg, "rect")
            .into_iter()
            .filter(|(t, _)| attr(t, "opacity") == Some("0.85"))
            .map(|(t, _)| {
                let (x, y) = (num(t, "x"), num(t, "y"));
                [x, y, x + num(t, "width"), y + num(t, "height")]
            })
            .collect()
    }

    /// The polylines of three or more points (the series; axes and grid lines have two).
    pub(crate) fn series(svg: &str) -> Vec<Vec<[f64; 2]>> {
        tags(svg, "polyline")
            .into_iter()
            .filter_map(|(t, _)| attr(t, "points"))
            .map(|p| {
                p.split_whitespace()
                    .filter_map(|xy| xy.split_once(','))
                    .filter_map(|(x, y)| Some([x.parse().ok()?, y.parse().ok()?]))
                    .collect::<Vec<[f64; 2]>>()
            })
            .filter(|p| p.len() >= 3)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_legend_goes_where_no_line_runs() {
        let plot = [0.0, 0.0, 400.0, 300.0];
        // A line along the top: the legend leaves the upper corners for a lower one.
        let top = vec![vec![[0.0, 20.0], [400.0, 20.0]]];
        let (x, y) = legend_spot(plot, (120.0, 60.0), &top).unwrap();
        assert!(hits(&top, [f64::from(x), f64::from(y), f64::from(x) + 120.0, f64::from(y) + 60.0]) == 0);
        assert!(y > 100, "{x} {y}");
        // Lines along the top, the bottom and the middle: a free band between them.
        let three = vec![
            vec![[0.0, 20.0], [400.0, 20.0]],
            vec![[0.0, 150.0], [400.0, 150.0]],
            vec![[0.0, 280.0], [400.0, 280.0]],
        ];
        let (x, y) = legend_spot(plot, (120.0, 60.0), &three).unwrap();
        assert_eq!(hits(&three, [f64::from(x), f64::from(y), f64::from(x) + 120.0, f64::from(y) + 60.0]), 0);
        // Larger than the plot: left off.
        assert_eq!(legend_spot(plot, (500.0, 60.0), &top), None);
    }

    #[test]
    fn a_long_description_is_shortened_keeping_its_unit() {
        crate::plot::register_font_for_tests();
        let mut s = String::new();
        let area = SVGBackend::with_string(&mut s, (400, 300)).into_drawing_area();
        assert_eq!(fit(&area, "speed [m/s]", 15.0, 300.0), "speed [m/s]");
        let short = fit(&area, "lateral accel. [m/s²]", 15.0, 90.0);
        assert!(short.ends_with("… [m/s²]") && short.starts_with("la"), "{short}");
        assert_eq!(fit(&area, "lateral accel. [m/s²]", 15.0, 50.0), "[m/s²]");
        assert_eq!(fit(&area, "lateral accel. [m/s²]", 15.0, 10.0), "");
    }
}
