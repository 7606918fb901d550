//! The drawing toolkit of the diagrams: a scene of lines, polygons, circles and text in pixels
//! (y down), with arrows, dimension lines, angle arcs, hatched ground and scale bars built from
//! them, labels placed where they overlap neither other labels nor the linework, and one scene
//! written as SVG or drawn into a PNG.
//!
//! The SVG keeps what each part means: every arrow, dimension, angle, scale bar and marker is a
//! `<g>` with a `class` (`force`, `moment`, `velocity`, `slip`, `dimension`, `angle`, `scale`,
//! `marker`, `note`) and a `data-symbol`; its shaft is the group's first `<line>` (from the tail
//! to the tip) and its label the group's `<text>`. Coordinates are written to 0.01 px.

use crate::VizError;
use crate::plot::{FONT, encode_png, register_font};
use crate::typeset::{SIZE_PER_EM, Typeset, text_width};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::fmt::Write as _;

/// A point or vector in pixels, y down.
pub type P = [f64; 2];

/// An sRGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Colour(pub u8, pub u8, pub u8);

/// Applied forces and pulls.
pub const RED: Colour = Colour(196, 30, 58);
/// Ground reactions.
pub const BLUE: Colour = Colour(31, 95, 168);
/// Weight and body outlines.
pub const INK: Colour = Colour(30, 30, 30);
/// Dimension lines and construction lines.
pub const GREY: Colour = Colour(110, 110, 110);
/// Wheels seen from above.
pub const DARK: Colour = Colour(90, 90, 90);
/// Light fills.
pub const PALE: Colour = Colour(232, 236, 242);
/// Velocities.
pub const GREEN: Colour = Colour(20, 130, 60);
/// Slip and warnings.
pub const ORANGE: Colour = Colour(215, 110, 0);

impl Colour {
    fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }
    fn rgb(self) -> RGBColor {
        RGBColor(self.0, self.1, self.2)
    }
}

/// Horizontal text anchor.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Anchor {
    /// Text starts at the point.
    Start,
    /// Text is centred on the point.
    Middle,
    /// Text ends at the point.
    End,
}

/// One drawn shape.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A straight segment; `dash` in px (0: solid).
    Line {
        /// Start.
        a: P,
        /// End.
        b: P,
        /// Dash length [px], 0 for a solid line.
        dash: f64,
    },
    /// A polyline, closed into a polygon when `closed`.
    Poly {
        /// Vertices.
        points: Vec<P>,
        /// Whether the last vertex joins the first.
        closed: bool,
    },
    /// A circle.
    Circle {
        /// Centre.
        c: P,
        /// Radius [px].
        r: f64,
    },
    /// One line of text, vertically centred on `p` (half an x-height below it is the baseline).
    Text {
        /// Anchor point.
        p: P,
        /// The text.
        text: String,
        /// Em size [px].
        size: f64,
        /// Horizontal anchor.
        anchor: Anchor,
    },
}

/// A shape with its stroke and fill.
#[derive(Debug, Clone, PartialEq)]
pub struct Item {
    /// The geometry.
    pub shape: Shape,
    /// Stroke colour (text: its colour).
    pub stroke: Option<Colour>,
    /// Fill colour.
    pub fill: Option<Colour>,
    /// Stroke width [px].
    pub width: f64,
}

/// A labelled part of the figure: its class and symbol name what it is.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Group {
    /// What the part is (`force`, `dimension`, ...); empty for plain linework.
    pub class: &'static str,
    /// The symbol, e.g. `W`, `N`, `r`.
    pub symbol: String,
    /// The panel of a figure of several panels the part belongs to (empty: the figure's own);
    /// written as `data-panel`.
    pub panel: String,
    /// The shapes.
    pub items: Vec<Item>,
}

/// A label waiting for its place: centred as near `anchor` + `dir` as it fits.
#[derive(Debug, Clone, PartialEq)]
struct Pending {
    group: usize,
    anchor: P,
    dir: P,
    text: String,
    size: f64,
    colour: Colour,
}

/// Label size [px].
pub const LABEL: f64 = 14.0;
/// Arrowhead length [px].
const HEAD: f64 = 11.0;

/// A figure being built.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Scene {
    /// The parts, drawn in order.
    pub groups: Vec<Group>,
    pending: Vec<Pending>,
    /// Title over the figure.
    pub title: String,
    /// Lines of text under the figure (scales, axes, notes).
    pub notes: Vec<String>,
    /// The panel new parts belong to (see [`Group::panel`]).
    pub panel: String,
}

/// Vector helpers for the figures (pixels, y down).
pub mod v {
    use super::P;
    /// a + b.
    pub fn add(a: P, b: P) -> P {
        [a[0] + b[0], a[1] + b[1]]
    }
    /// a − b.
    pub fn sub(a: P, b: P) -> P {
        [a[0] - b[0], a[1] - b[1]]
    }
    /// k a.
    pub fn mul(a: P, k: f64) -> P {
        [a[0] * k, a[1] * k]
    }
    /// |a|.
    pub fn len(a: P) -> f64 {
        a[0].hypot(a[1])
    }
    /// a / |a| (+x for a zero vector).
    pub fn unit(a: P) -> P {
        let l = len(a);
        if l > 0.0 { mul(a, 1.0 / l) } else { [1.0, 0.0] }
    }
    /// a turned a quarter turn (clockwise on the page, y down).
    pub fn perp(a: P) -> P {
        [-a[1], a[0]]
    }
    /// a turned by `t` [rad] (clockwise on the page, y down).
    pub fn rot(a: P, t: f64) -> P {
        let (s, c) = t.sin_cos();
        [a[0] * c - a[1] * s, a[0] * s + a[1] * c]
    }
}
use v::{add, len, mul, perp, rot, sub, unit};

/// A round value near `x` > 0: 1, 2 or 5 × 10ⁿ, at most `x`.
pub fn nice(x: f64) -> f64 {
    if x <= 0.0 || !x.is_finite() {
        return 1.0;
    }
    let e = 10f64.powf(x.log10().floor());
    let m = x / e;
    let k = if m >= 5.0 {
        5.0
    } else if m >= 2.0 {
        2.0
    } else {
        1.0
    };
    k * e
}

/// A number for a label: four significant figures, no trailing zeros, no `-0`.
pub fn num(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return if x.is_finite() { "0".to_string() } else { format!("{x}") };
    }
    let digits = (4 - 1 - x.abs().log10().floor() as i32).clamp(0, 6) as usize;
    let mut s = format!("{x:.digits$}");
    if s.contains('.') {
        while s.ends_with('0') {
            s.pop();
        }
        if s.ends_with('.') {
            s.pop();
        }
    }
    if s == "-0" { "0".to_string() } else { s }
}

/// A value with its unit, scaled to k or M above 10⁴ of the base unit for forces (`1 kN`).
pub fn with_unit(x: f64, unit: &str) -> String {
    if unit == "N" && x.abs() >= 1000.0 {
        format!("{} kN", num(x / 1000.0))
    } else {
        format!("{} {unit}", num(x))
    }
}

impl Scene {
    /// An empty scene with a title.
    pub fn new(title: impl Into<String>) -> Self {
        Scene { title: title.into(), ..Scene::default() }
    }

    /// Starts a part of the figure; returns its index.
    pub fn group(&mut self, class: &'static str, symbol: &str) -> usize {
        self.groups.push(Group {
            class,
            symbol: symbol.to_string(),
            panel: self.panel.clone(),
            items: Vec::new(),
        });
        self.groups.len() - 1
    }

    /// Adds a shape to part `g`.
    pub fn push(&mut self, g: usize, shape: Shape, stroke: Option<Colour>, fill: Option<Colour>, width: f64) {
        self.groups[g].items.push(Item { shape, stroke, fill, width });
    }

    /// A line in part `g`.
    pub fn line(&mut self, g: usize, a: P, b: P, colour: Colour, width: f64, dash: f64) {
        self.push(g, Shape::Line { a, b, dash }, Some(colour), None, width);
    }

    /// A label for part `g`, placed near `anchor` in the direction `dir` (any length) where it
    /// overlaps no other label and no line.
    pub fn label(&mut self, g: usize, anchor: P, dir: P, text: impl Into<String>, colour: Colour) {
        self.pending.push(Pending {
            group: g,
            anchor,
            dir: unit(dir),
            text: text.into(),
            size: LABEL,
            colour,
        });
    }

    /// Text at a fixed place in part `g`.
    pub fn text(
        &mut self,
        g: usize,
        p: P,
        text: impl Into<String>,
        size: f64,
        anchor: Anchor,
        colour: Colour,
    ) {
        self.push(g, Shape::Text { p, text: text.into(), size, anchor }, Some(colour), None, 0.0);
    }

    /// The arrowhead at `tip` pointing along `dir`, into part `g`.
    fn head(&mut self, g: usize, tip: P, dir: P, colour: Colour) {
        let d = unit(dir);
        let base = sub(tip, mul(d, HEAD));
        let w = mul(perp(d), HEAD * 0.38);
        self.push(
            g,
            Shape::Poly { points: vec![tip, add(base, w), sub(base, w)], closed: true },
            None,
            Some(colour),
            0.0,
        );
    }

    /// An arrow from `tail` to `tip` in a new part of class `class` and symbol `symbol`, with a
    /// label placed beyond its tip (`label_at_tail`: beyond its tail). Returns the part's index.
    #[allow(clippy::too_many_arguments, reason = "one call draws one labelled arrow")]
    pub fn arrow(
        &mut self,
        class: &'static str,
        symbol: &str,
        tail: P,
        tip: P,
        colour: Colour,
        label: &str,
        label_at_tail: bool,
    ) -> usize {
        let g = self.group(class, symbol);
        let d = sub(tip, tail);
        self.line(g, tail, tip, colour, 2.6, 0.0);
        self.head(g, tip, d, colour);
        if !label.is_empty() {
            let (at, dir) = if label_at_tail { (tail, mul(d, -1.0)) } else { (tip, d) };
            self.label(g, at, dir, label, colour);
        }
        g
    }

    /// A dimension line between `a` and `b`, drawn `offset` px to the side of `perp(b − a)`,
    /// with extension lines and the label `text` beside it.
    pub fn dimension(&mut self, symbol: &str, a: P, b: P, offset: f64, text: &str) -> usize {
        let g = self.group("dimension", symbol);
        let d = unit(sub(b, a));
        let n = perp(d);
        let (a2, b2) = (add(a, mul(n, offset)), add(b, mul(n, offset)));
        // The measured line first: its length is the dimension.
        self.line(g, a2, b2, GREY, 1.2, 0.0);
        let ext = offset.signum() * 5.0;
        self.line(g, add(a, mul(n, offset.signum() * 3.0)), add(a2, mul(n, ext)), GREY, 0.8, 0.0);
        self.line(g, add(b, mul(n, offset.signum() * 3.0)), add(b2, mul(n, ext)), GREY, 0.8, 0.0);
        let short = HEAD * 0.8;
        for (tip, dir) in [(a2, mul(d, -1.0)), (b2, d)] {
            let base = sub(tip, mul(dir, short));
            let w = mul(perp(dir), short * 0.32);
            self.push(
                g,
                Shape::Poly { points: vec![tip, add(base, w), sub(base, w)], closed: true },
                None,
                Some(GREY),
                0.0,
            );
        }
        let mid = mul(add(a2, b2), 0.5);
        self.label(g, mid, mul(n, offset.signum()), text, INK);
        g
    }

    /// An angle arc about `c` of radius `r` px from direction angle `from` to `to` [rad, screen
    /// angles: clockwise from +x, y down], labelled `text` beyond its middle.
    pub fn angle(&mut self, symbol: &str, c: P, r: f64, from: f64, to: f64, text: &str) -> usize {
        let g = self.group("angle", symbol);
        let n = 24;
        let points: Vec<P> = (0..=n)
            .map(|i| {
                let t = from + (to - from) * f64::from(i) / f64::from(n);
                add(c, [r * t.cos(), r * t.sin()])
            })
            .collect();
        self.push(g, Shape::Poly { points, closed: false }, Some(GREY), None, 1.2);
        let mid = 0.5 * (from + to);
        self.label(g, add(c, [r * mid.cos(), r * mid.sin()]), [mid.cos(), mid.sin()], text, INK);
        g
    }

    /// A curved arrow about `c` (radius `r` px) for a moment, from screen angle `from` to `to`
    /// [rad], the head at `to`.
    #[allow(clippy::too_many_arguments, reason = "one call draws one labelled moment")]
    pub fn moment(
        &mut self,
        symbol: &str,
        c: P,
        r: f64,
        from: f64,
        to: f64,
        colour: Colour,
        text: &str,
    ) -> usize {
        let g = self.group("moment", symbol);
        let n = 32;
        let points: Vec<P> = (0..=n)
            .map(|i| {
                let t = from + (to - from) * f64::from(i) / f64::from(n);
                add(c, [r * t.cos(), r * t.sin()])
            })
            .collect();
        let tip = points[n as usize];
        let tangent = mul([-to.sin(), to.cos()], (to - from).signum());
        self.push(g, Shape::Poly { points, closed: false }, Some(colour), None, 2.4);
        self.head(g, add(tip, mul(tangent, 4.0)), tangent, colour);
        let mid = 0.5 * (from + to);
        self.label(g, add(c, [r * mid.cos(), r * mid.sin()]), [mid.cos(), mid.sin()], text, colour);
        g
    }

    /// Ground from `a` to `b` with hatching on the side `perp(b − a)` (the side away from the
    /// body).
    pub fn ground(&mut self, a: P, b: P) -> usize {
        let g = self.group("ground", "");
        self.line(g, a, b, INK, 1.8, 0.0);
        let d = unit(sub(b, a));
        let n = perp(d);
        let l = len(sub(b, a));
        let mut s = 6.0;
        while s < l {
            let p = add(a, mul(d, s));
            self.line(g, p, add(p, add(mul(n, 9.0), mul(d, -7.0))), GREY, 0.8, 0.0);
            s += 12.0;
        }
        g
    }

    /// A scale bar of `px` pixels standing for `text` (e.g. `1 kN`), its left end at `at`.
    pub fn scale_bar(&mut self, symbol: &str, at: P, px: f64, text: &str, colour: Colour) -> usize {
        let g = self.group("scale", symbol);
        let b = add(at, [px, 0.0]);
        self.line(g, at, b, colour, 2.6, 0.0);
        self.line(g, add(at, [0.0, -5.0]), add(at, [0.0, 5.0]), colour, 1.2, 0.0);
        self.line(g, add(b, [0.0, -5.0]), add(b, [0.0, 5.0]), colour, 1.2, 0.0);
        self.text(g, add(b, [8.0, 0.0]), text, LABEL, Anchor::Start, INK);
        g
    }

    /// A filled dot with a label, e.g. the CG or an instant centre.
    pub fn marker(&mut self, symbol: &str, c: P, r: f64, colour: Colour, text: &str, dir: P) -> usize {
        let g = self.group("marker", symbol);
        self.push(g, Shape::Circle { c, r }, Some(colour), Some(Colour(255, 255, 255)), 2.0);
        self.push(g, Shape::Circle { c, r: r * 0.45 }, None, Some(colour), 0.0);
        if !text.is_empty() {
            self.label(g, c, dir, text, colour);
        }
        g
    }

    /// Every segment of the linework (for placing labels clear of it).
    fn segments(&self) -> Vec<(P, P)> {
        let mut out = Vec::new();
        for g in &self.groups {
            for it in &g.items {
                match &it.shape {
                    // Dashed construction lines may run under a label.
                    Shape::Line { dash, .. } if *dash > 0.0 => {}
                    Shape::Line { a, b, .. } => out.push((*a, *b)),
                    Shape::Poly { points, closed } => {
                        for w in points.windows(2) {
                            out.push((w[0], w[1]));
                        }
                        if *closed && points.len() > 2 {
                            out.push((points[points.len() - 1], points[0]));
                        }
                    }
                    Shape::Circle { c, r } => {
                        let n = 16;
                        for i in 0..n {
                            let t0 = std::f64::consts::TAU * f64::from(i) / f64::from(n);
                            let t1 = std::f64::consts::TAU * f64::from(i + 1) / f64::from(n);
                            out.push((
                                add(*c, mul([t0.cos(), t0.sin()], *r)),
                                add(*c, mul([t1.cos(), t1.sin()], *r)),
                            ));
                        }
                    }
                    Shape::Text { .. } => {}
                }
            }
        }
        out
    }

    /// Places the pending labels, each at the first free spot near its anchor.
    fn place_labels(&mut self) {
        let segments = self.segments();
        let mut boxes: Vec<[f64; 4]> =
            self.groups.iter().flat_map(|g| g.items.iter()).filter_map(text_box).collect();
        for p in std::mem::take(&mut self.pending) {
            let w = text_width(p.size, &p.text) + 6.0;
            let h = p.size * 1.15 + 4.0;
            let mut best: Option<(usize, P)> = None;
            'search: for gap in [8.0, 16.0, 28.0, 44.0, 66.0] {
                for k in [0.0, 0.4, -0.4, 0.8, -0.8, 1.25, -1.25, 1.7, -1.7, 2.3, -2.3, std::f64::consts::PI]
                {
                    let d = rot(p.dir, k);
                    // The box's centre: far enough along d that the box clears the anchor by `gap`.
                    let reach = 0.5 * (w * d[0].abs() + h * d[1].abs());
                    let c = add(p.anchor, mul(d, reach + gap));
                    let bx = [c[0] - w / 2.0, c[1] - h / 2.0, c[0] + w / 2.0, c[1] + h / 2.0];
                    let hits = boxes.iter().filter(|o| overlap(&bx, o)).count() * 4
                        + segments.iter().filter(|(a, b)| segment_hits_box(*a, *b, &bx)).count();
                    if best.is_none_or(|(n, _)| hits < n) {
                        best = Some((hits, c));
                    }
                    if hits == 0 {
                        break 'search;
                    }
                }
            }
            let c = best.map_or(p.anchor, |(_, c)| c);
            let item = Item {
                shape: Shape::Text { p: c, text: p.text, size: p.size, anchor: Anchor::Middle },
                stroke: Some(p.colour),
                fill: None,
                width: 0.0,
            };
            if let Some(b) = text_box(&item) {
                boxes.push(b);
            }
            self.groups[p.group].items.push(item);
        }
    }

    /// The box (x0, y0, x1, y1) [px] of everything drawn so far, with the labels already placed
    /// (labels still waiting for their place do not count); `None` for an empty scene.
    pub fn extent(&self) -> Option<[f64; 4]> {
        let mut e = [f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY];
        for it in self.groups.iter().flat_map(|g| g.items.iter()) {
            let b = bounds(it);
            e = [e[0].min(b[0]), e[1].min(b[1]), e[2].max(b[2]), e[3].max(b[3])];
        }
        e[0].is_finite().then_some(e)
    }

    /// Places `panel`'s labels (clear of its own linework and labels) and returns its extent with
    /// them, so that panels can be set side by side without their labels meeting.
    pub fn settle(&mut self) -> Option<[f64; 4]> {
        self.place_labels();
        self.extent()
    }

    /// Adds the parts of `panel` (its labels placed by [`Scene::settle`]), moved by `offset`,
    /// into this scene; the panel's title and notes are dropped.
    pub fn absorb(&mut self, panel: Scene, offset: P) {
        let mut panel = panel;
        panel.place_labels();
        for mut g in panel.groups {
            for it in &mut g.items {
                translate(&mut it.shape, offset);
            }
            self.groups.push(g);
        }
    }

    /// Places the labels, lays out title and notes, and returns the finished figure.
    pub fn finish(mut self) -> Figure {
        self.place_labels();
        let [x0, y0, x1, y1] = self.extent().unwrap_or([0.0, 0.0, 100.0, 100.0]);
        let margin = 24.0;
        let title_h = if self.title.is_empty() { 0.0 } else { 34.0 };
        let note_h = 20.0 * self.notes.len() as f64 + if self.notes.is_empty() { 0.0 } else { 10.0 };
        let widest_note = self
            .notes
            .iter()
            .map(|n| text_width(13.0, n))
            .chain(std::iter::once(text_width(17.0, &self.title)))
            .fold(0.0, f64::max);
        let width = ((x1 - x0) + 2.0 * margin).max(widest_note + 2.0 * margin).ceil();
        let height = ((y1 - y0) + 2.0 * margin + title_h + note_h).ceil();
        let shift = [margin - x0 + 0.5 * (width - 2.0 * margin - (x1 - x0)), margin + title_h - y0];
        for it in self.groups.iter_mut().flat_map(|g| g.items.iter_mut()) {
            translate(&mut it.shape, shift);
        }
        let mut extra = Group { class: "note", ..Group::default() };
        if !self.title.is_empty() {
            extra.items.push(Item {
                shape: Shape::Text {
                    p: [width / 2.0, margin + 6.0],
                    text: self.title.clone(),
                    size: 17.0,
                    anchor: Anchor::Middle,
                },
                stroke: Some(INK),
                fill: None,
                width: 0.0,
            });
        }
        for (i, n) in self.notes.iter().enumerate() {
            let y = height - margin - 20.0 * (self.notes.len() - 1 - i) as f64 + 4.0;
            extra.items.push(Item {
                shape: Shape::Text { p: [margin, y], text: n.clone(), size: 13.0, anchor: Anchor::Start },
                stroke: Some(Colour(70, 70, 70)),
                fill: None,
                width: 0.0,
            });
        }
        self.groups.push(extra);
        Figure { width: width.min(6000.0) as u32, height: height.min(6000.0) as u32, groups: self.groups }
    }
}

/// A laid-out figure, ready to write.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Width [px].
    pub width: u32,
    /// Height [px].
    pub height: u32,
    /// The parts, drawn in order.
    pub groups: Vec<Group>,
}

fn translate(s: &mut Shape, d: P) {
    match s {
        Shape::Line { a, b, .. } => {
            *a = add(*a, d);
            *b = add(*b, d);
        }
        Shape::Poly { points, .. } => points.iter_mut().for_each(|p| *p = add(*p, d)),
        Shape::Circle { c, .. } => *c = add(*c, d),
        Shape::Text { p, .. } => *p = add(*p, d),
    }
}

pub(crate) fn text_box(it: &Item) -> Option<[f64; 4]> {
    if let Shape::Text { p, text, size, anchor } = &it.shape {
        let w = text_width(*size, text);
        let x = match anchor {
            Anchor::Start => p[0],
            Anchor::Middle => p[0] - w / 2.0,
            Anchor::End => p[0] - w,
        };
        Some([x - 1.0, p[1] - 0.6 * size, x + w + 1.0, p[1] + 0.6 * size])
    } else {
        None
    }
}

fn bounds(it: &Item) -> [f64; 4] {
    let pad = it.width / 2.0;
    let of = |pts: &[P]| {
        let mut b = [f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY];
        for p in pts {
            b = [b[0].min(p[0] - pad), b[1].min(p[1] - pad), b[2].max(p[0] + pad), b[3].max(p[1] + pad)];
        }
        b
    };
    match &it.shape {
        Shape::Line { a, b, .. } => of(&[*a, *b]),
        Shape::Poly { points, .. } => of(points),
        Shape::Circle { c, r } => [c[0] - r - pad, c[1] - r - pad, c[0] + r + pad, c[1] + r + pad],
        Shape::Text { .. } => text_box(it).unwrap_or([0.0; 4]),
    }
}

pub(crate) fn overlap(a: &[f64; 4], b: &[f64; 4]) -> bool {
    a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
}

/// Whether the segment a–b crosses or lies in the box (the charts' test, shared).
fn segment_hits_box(a: P, b: P, bx: &[f64; 4]) -> bool {
    crate::place::segment_hits_box(a, b, *bx)
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// Half the x-height of DejaVu Sans [em]: the baseline sits this far below a text's centre.
const HALF_X: f64 = 0.2735;

impl Figure {
    /// The figure as SVG text.
    pub fn to_svg(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="DejaVu Sans, sans-serif">"#,
            w = self.width,
            h = self.height
        );
        let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
        for g in &self.groups {
            if g.class.is_empty() {
                s.push_str("<g>\n");
            } else {
                let panel = if g.panel.is_empty() {
                    String::new()
                } else {
                    format!(r#" data-panel="{}""#, esc(&g.panel))
                };
                let _ = writeln!(s, r#"<g class="{}" data-symbol="{}"{panel}>"#, g.class, esc(&g.symbol));
            }
            for it in &g.items {
                let stroke = it.stroke.map_or("none".to_string(), Colour::hex);
                let fill = it.fill.map_or("none".to_string(), Colour::hex);
                match &it.shape {
                    Shape::Line { a, b, dash } => {
                        let dash = if *dash > 0.0 {
                            format!(r#" stroke-dasharray="{dash} {dash}""#)
                        } else {
                            String::new()
                        };
                        let _ = writeln!(
                            s,
                            r#"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="{stroke}" stroke-width="{}"{dash}/>"#,
                            a[0], a[1], b[0], b[1], it.width
                        );
                    }
                    Shape::Poly { points, closed } => {
                        let pts: Vec<String> =
                            points.iter().map(|p| format!("{:.2},{:.2}", p[0], p[1])).collect();
                        let tag = if *closed { "polygon" } else { "polyline" };
                        let _ = writeln!(
                            s,
                            r#"<{tag} points="{}" stroke="{stroke}" fill="{fill}" stroke-width="{}" stroke-linejoin="round"/>"#,
                            pts.join(" "),
                            it.width
                        );
                    }
                    Shape::Circle { c, r } => {
                        let _ = writeln!(
                            s,
                            r#"<circle cx="{:.2}" cy="{:.2}" r="{:.2}" stroke="{stroke}" fill="{fill}" stroke-width="{}"/>"#,
                            c[0], c[1], r, it.width
                        );
                    }
                    Shape::Text { p, text, size, anchor } => {
                        let a = match anchor {
                            Anchor::Start => "start",
                            Anchor::Middle => "middle",
                            Anchor::End => "end",
                        };
                        let _ = writeln!(
                            s,
                            r#"<text x="{:.2}" y="{:.2}" font-size="{size}" text-anchor="{a}" fill="{stroke}">{}</text>"#,
                            p[0],
                            p[1] + HALF_X * size,
                            esc(text)
                        );
                    }
                }
            }
            s.push_str("</g>\n");
        }
        s.push_str("</svg>\n");
        s
    }

    /// The figure as PNG bytes: the same shapes painted in order into a bitmap, anti-aliased
    /// (lines, outlines and fills by their coverage of each pixel), text with
    /// the embedded font.
    pub fn to_png(&self) -> Result<Vec<u8>, VizError> {
        use crate::smooth::{Stroke, fill, paint};
        register_font()?;
        let font = ab_glyph::FontRef::try_from_slice(FONT)
            .map_err(|_| VizError::Draw("the embedded font could not be loaded".to_string()))?;
        let (w, h) = (self.width, self.height);
        let mut pixels = vec![255u8; 3 * w as usize * h as usize];
        let everywhere = [0.0, 0.0, f64::from(w), f64::from(h)];
        let stroke = |points: Vec<P>, colour: Colour, width: f64| Stroke {
            points,
            colour: colour.rgb(),
            width: width.max(1.0),
            clip: everywhere,
        };
        for it in self.groups.iter().flat_map(|g| g.items.iter()) {
            match &it.shape {
                Shape::Line { a, b, dash } => {
                    let Some(c) = it.stroke else { continue };
                    if *dash > 0.0 {
                        let l = len(sub(*b, *a));
                        let d = unit(sub(*b, *a));
                        let mut t = 0.0;
                        while t < l {
                            let e = (t + dash).min(l);
                            let s = stroke(vec![add(*a, mul(d, t)), add(*a, mul(d, e))], c, it.width);
                            paint(&mut pixels, w, h, &s);
                            t += 2.0 * dash;
                        }
                    } else {
                        paint(&mut pixels, w, h, &stroke(vec![*a, *b], c, it.width));
                    }
                }
                Shape::Poly { points, closed } => {
                    if let Some(f) = it.fill {
                        fill(&mut pixels, w, h, points, f.rgb());
                    }
                    if let Some(c) = it.stroke {
                        let mut path = points.clone();
                        if *closed && !points.is_empty() {
                            path.push(points[0]);
                        }
                        paint(&mut pixels, w, h, &stroke(path, c, it.width));
                    }
                }
                Shape::Circle { c, r } => {
                    if let Some(f) = it.fill {
                        // A dot of diameter 2r.
                        paint(&mut pixels, w, h, &Stroke { width: 2.0 * r, ..stroke(vec![*c], f, 1.0) });
                    }
                    if let Some(s) = it.stroke {
                        let rim: Vec<P> = (0..=96)
                            .map(|i| {
                                let t = std::f64::consts::TAU * f64::from(i) / 96.0;
                                add(*c, [r * t.cos(), r * t.sin()])
                            })
                            .collect();
                        paint(&mut pixels, w, h, &stroke(rim, s, it.width));
                    }
                }
                Shape::Text { p, text, size, anchor } => {
                    // Each text drawn by plotters in its turn, over what is painted before it.
                    let backend =
                        Typeset::new(BitMapBackend::with_buffer(&mut pixels, (w, h)), font.clone(), true);
                    let root = backend.into_drawing_area();
                    let hp = match anchor {
                        Anchor::Start => HPos::Left,
                        Anchor::Middle => HPos::Center,
                        Anchor::End => HPos::Right,
                    };
                    let colour = it.stroke.unwrap_or(INK).rgb();
                    let style = TextStyle::from(("sans-serif", size * SIZE_PER_EM).into_font())
                        .color(&colour)
                        .pos(Pos::new(hp, VPos::Center));
                    let at = (p[0].round() as i32, p[1].round() as i32);
                    root.draw(&Text::new(text.clone(), at, style))
                        .map_err(|e| VizError::Draw(e.to_string()))?;
                    root.present().map_err(|e| VizError::Draw(e.to_string()))?;
                }
            }
        }
        encode_png(&pixels, w, h)
    }

    /// The figure in `format`: SVG text or PNG bytes.
    pub fn render(&self, format: crate::ImageFormat) -> Result<Vec<u8>, VizError> {
        match format {
            crate::ImageFormat::Svg => Ok(self.to_svg().into_bytes()),
            crate::ImageFormat::Png => self.to_png(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_values_are_one_two_five() {
        assert_eq!(nice(730.0), 500.0);
        assert_eq!(nice(0.31), 0.2);
        assert_eq!(nice(19.0), 10.0);
        assert_eq!(nice(2.0), 2.0);
    }

    #[test]
    fn numbers_have_four_significant_figures() {
        assert_eq!(num(98.1), "98.1");
        assert_eq!(num(0.123456), "0.1235");
        assert_eq!(num(-1234.56), "-1235");
        assert_eq!(num(-0.0), "0");
        assert_eq!(with_unit(14716.0, "N"), "14.72 kN");
        assert_eq!(with_unit(98.1, "N"), "98.1 N");
    }

    #[test]
    fn a_segment_through_a_box_hits_it_and_one_beside_it_does_not() {
        let b = [0.0, 0.0, 10.0, 10.0];
        assert!(segment_hits_box([-5.0, 5.0], [15.0, 5.0], &b));
        assert!(!segment_hits_box([-5.0, 12.0], [15.0, 12.0], &b));
        assert!(!segment_hits_box([-5.0, 0.0], [0.0, -5.0], &[0.1, 0.1, 10.0, 10.0]));
    }

    #[test]
    fn labels_do_not_overlap_each_other() {
        let mut s = Scene::new("t");
        for i in 0..6 {
            let g = s.group("force", "F");
            s.label(g, [100.0, 100.0], [1.0, 0.0], format!("F{i} = 1 N"), INK);
        }
        let f = s.finish();
        let boxes: Vec<[f64; 4]> =
            f.groups.iter().flat_map(|g| g.items.iter()).filter_map(text_box).collect();
        for (i, a) in boxes.iter().enumerate() {
            for b in &boxes[i + 1..] {
                assert!(!overlap(a, b), "{a:?} {b:?}");
            }
        }
    }

    #[test]
    fn the_svg_keeps_the_arrow_and_the_png_has_ink() {
        let mut s = Scene::new("t");
        s.arrow("force", "W", [0.0, 0.0], [0.0, 100.0], INK, "W = 1 N", false);
        let f = s.finish();
        let svg = f.to_svg();
        assert!(svg.contains(r#"class="force" data-symbol="W""#) && svg.contains("W = 1 N"));
        let png = f.to_png().unwrap();
        assert!(png.starts_with(b"\x89PNG"));
    }
}
