//! Text metrics and glyph placement for the plots, the same in SVG and PNG.
//!
//! plotters 0.3.7 gives a text style a "size" of 1.24 em: its SVG backend writes
//! `font-size = size / 1.24`. Its `ab_glyph` text, though, scales the font so that ascent −
//! descent equals the size (an em of size / 1.164 for DejaVu Sans): the PNG's letters come out
//! 6.5 % larger than the SVG's, every glyph loses its left side bearing and its pen is rounded to
//! whole pixels, so PNG letters sit unevenly, and text is measured for the layout at that larger
//! size. [`Typeset`] wraps a backend and measures text at the SVG's em (size / 1.24) with
//! kerning, as a browser lays it out; for a bitmap backend it also draws the glyphs itself, each
//! at its kerned sub-pixel pen position with its bearings, the baseline placed as the SVG
//! backend's anchors place it (`dy` of 0.76 em for top, half an x-height for centre and bottom).

use ab_glyph::{Font, FontRef, OutlinedGlyph, PxScale, ScaleFont, point};
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};

/// A backend whose text is measured (and, with `draw_glyphs`, drawn) at the em size.
pub struct Typeset<B> {
    inner: B,
    font: FontRef<'static>,
    draw_glyphs: bool,
}

impl<B: DrawingBackend> Typeset<B> {
    /// Wraps `inner`; `draw_glyphs` for backends that rasterise text themselves (bitmaps), not for
    /// SVG, whose text the viewer lays out.
    pub fn new(inner: B, font: FontRef<'static>, draw_glyphs: bool) -> Self {
        Typeset { inner, font, draw_glyphs }
    }
}

/// plotters' text size per em (see the module docs).
pub const SIZE_PER_EM: f64 = 1.24;

/// A line of text laid out at em size `size` [px] with its pen starting at `origin` (on the
/// baseline): the outlined glyphs and the advance width [px].
pub fn layout(font: &FontRef<'_>, size: f64, text: &str, origin: (f32, f32)) -> (Vec<OutlinedGlyph>, f32) {
    let units_per_em = font.units_per_em().unwrap_or(2048.0);
    let scale = PxScale::from(size as f32 * font.height_unscaled() / units_per_em);
    let scaled = font.as_scaled(scale);
    let mut pen = 0.0f32;
    let mut prev = None;
    let mut glyphs = Vec::with_capacity(text.len());
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(p) = prev {
            pen += scaled.kern(p, id);
        }
        let glyph = id.with_scale_and_position(scale, point(origin.0 + pen, origin.1));
        if let Some(outline) = font.outline_glyph(glyph) {
            glyphs.push(outline);
        }
        pen += scaled.h_advance(id);
        prev = Some(id);
    }
    (glyphs, pen)
}

/// The advance width [px] of `text` in the plots' embedded font at em size `size` [px] (a plotters
/// size of `size` × [`SIZE_PER_EM`]), kerned: what a browser gives the SVG's text in that font,
/// and what the PNG draws.
pub fn text_width(size: f64, text: &str) -> f64 {
    match FontRef::try_from_slice(crate::plot::FONT) {
        Ok(font) => f64::from(layout(&font, size, text, (0.0, 0.0)).1),
        Err(_) => 0.0,
    }
}

/// The font's x-height as a fraction of the em (from the outline of `x`).
fn x_height(font: &FontRef<'_>) -> f32 {
    let units_per_em = font.units_per_em().unwrap_or(2048.0);
    font.outline(font.glyph_id('x')).map_or(0.55, |o| (o.bounds.max.y - o.bounds.min.y).abs() / units_per_em)
}

impl<B: DrawingBackend> DrawingBackend for Typeset<B> {
    type ErrorType = B::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.present()
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.fill_polygon(vert, style)
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.blit_bitmap(pos, size, src)
    }

    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
        let em = style.size() / SIZE_PER_EM;
        let (_, width) = layout(&self.font, em, text, (0.0, 0.0));
        Ok((width.ceil() as u32, em.ceil() as u32))
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        if !self.draw_glyphs {
            return self.inner.draw_text(text, style, pos);
        }
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let em = style.size() / SIZE_PER_EM;
        let size = em as f32;
        let (_, width) = layout(&self.font, em, text, (0.0, 0.0));
        let x0 = match style.anchor().h_pos {
            HPos::Left => 0.0,
            HPos::Center => -0.5 * width,
            HPos::Right => -width,
        };
        let half_x = 0.5 * x_height(&self.font) * size;
        let baseline = match style.anchor().v_pos {
            VPos::Top => 0.76 * size,
            VPos::Center => half_x,
            VPos::Bottom => -half_x,
        };
        let (glyphs, _) = layout(&self.font, em, text, (x0, baseline));
        let transform = style.transform();
        let (w, h) = self.inner.get_size();
        let mut pixels = Vec::new();
        for g in &glyphs {
            let b = g.px_bounds();
            g.draw(|gx, gy, coverage| {
                if coverage > 0.0 {
                    pixels.push((b.min.x as i32 + gx as i32, b.min.y as i32 + gy as i32, coverage));
                }
            });
        }
        for (x, y, coverage) in pixels {
            let (dx, dy) = transform.transform(x, y);
            let (px, py) = (pos.0 + dx, pos.1 + dy);
            if px >= 0 && py >= 0 && (px as u32) < w && (py as u32) < h {
                let c = BackendColor { alpha: color.alpha * f64::from(coverage.min(1.0)), rgb: color.rgb };
                self.inner.draw_pixel((px, py), c)?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn font() -> FontRef<'static> {
        FontRef::try_from_slice(crate::plot::FONT).unwrap()
    }

    #[test]
    fn widths_are_at_the_em_size_and_kerned() {
        let f = font();
        // DejaVu Sans: `0` advances 1303 of 2048 units, so "00" at a 12 px em is 15.27 px wide.
        let (_, w) = layout(&f, 12.0, "00", (0.0, 0.0));
        assert!((w - 2.0 * 12.0 * 1303.0 / 2048.0).abs() < 1e-3, "{w}");
        // A kerned pair is narrower than its two advances.
        let (_, av) = layout(&f, 100.0, "AV", (0.0, 0.0));
        let (_, a) = layout(&f, 100.0, "A", (0.0, 0.0));
        let (_, v) = layout(&f, 100.0, "V", (0.0, 0.0));
        assert!(av < a + v - 1.0, "AV {av} vs A + V {}", a + v);
    }

    #[test]
    fn glyphs_keep_their_bearings() {
        // `l` has a left side bearing: its ink starts right of the pen, not at it.
        let f = font();
        let (glyphs, _) = layout(&f, 100.0, "l", (0.0, 0.0));
        let left = glyphs[0].px_bounds().min.x;
        assert!(left >= 8.0, "ink starts at {left} px");
    }
}
#[cfg(test)]
mod drawn {
    use super::*;
    use plotters::prelude::*;
    use plotters::style::text_anchor::{HPos, Pos, VPos};

    /// The rows and columns with ink after drawing `text` at (150, 50) with the given anchor.
    fn ink(text: &str, anchor: Pos) -> (Vec<usize>, Vec<usize>) {
        let (w, h) = (300usize, 100usize);
        let mut px = vec![255u8; 3 * w * h];
        {
            let font = FontRef::try_from_slice(crate::plot::FONT).unwrap();
            let root = Typeset::new(BitMapBackend::with_buffer(&mut px, (w as u32, h as u32)), font, true)
                .into_drawing_area();
            crate::plot::register_font_for_tests();
            // A plotters size of 24.8 is an em of 20 px.
            let style = TextStyle::from(("sans-serif", 24.8).into_font()).pos(anchor);
            root.draw(&Text::new(text, (150, 50), style)).unwrap();
            root.present().unwrap();
        }
        let dark = |x: usize, y: usize| px[3 * (y * w + x)] < 128;
        let rows = (0..h).filter(|&y| (0..w).any(|x| dark(x, y))).collect();
        let cols = (0..w).filter(|&x| (0..h).any(|y| dark(x, y))).collect();
        (rows, cols)
    }

    #[test]
    fn anchors_place_text_as_the_svg_backend_does() {
        // Centre: the x-height (0.547 em of DejaVu Sans: 11 px at 20 px) is centred on the anchor.
        let (rows, _) = ink("xxxx", Pos::new(HPos::Left, VPos::Center));
        let mid = 0.5 * (rows[0] + rows[rows.len() - 1]) as f64;
        assert!((mid - 50.0).abs() <= 1.0 && (10..=12).contains(&rows.len()), "{rows:?}");
        // Top: the baseline 0.76 em below the anchor (`x` sits on it).
        let (rows, _) = ink("xxxx", Pos::new(HPos::Left, VPos::Top));
        assert!((*rows.last().unwrap() as f64 + 1.0 - (50.0 + 0.76 * 20.0)).abs() <= 1.0, "{rows:?}");
        // Right and centre alignment by the kerned advance width.
        let width = text_width(20.0, "AVA");
        let (_, right) = ink("AVA", Pos::new(HPos::Right, VPos::Center));
        // (The ink ends within the last anti-aliased pixels before the anchor.)
        assert!((*right.last().unwrap() as f64 - 150.0).abs() <= 2.5, "{right:?}");
        let (_, centre) = ink("AVA", Pos::new(HPos::Center, VPos::Center));
        let (_, left) = ink("AVA", Pos::new(HPos::Left, VPos::Center));
        assert!((left[0] as f64 - centre[0] as f64 - 0.5 * width).abs() <= 1.5);
    }
}

/// For tests of the renderers: the first and last ink column of rows `rows` of an RGB PNG.
#[cfg(test)]
pub(crate) fn ink_span(png_bytes: &[u8], rows: std::ops::Range<usize>) -> Option<(usize, usize)> {
    let decoder = png::Decoder::new(png_bytes);
    let mut reader = decoder.read_info().ok()?;
    let mut buf = vec![0u8; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).ok()?;
    let w = info.width as usize;
    let dark = |x: usize, y: usize| buf[3 * (y * w + x)] < 128;
    let cols: Vec<usize> = (0..w).filter(|&x| rows.clone().any(|y| dark(x, y))).collect();
    Some((*cols.first()?, *cols.last()?))
}
