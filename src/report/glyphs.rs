//! Text for the PNG charts, placed glyph by glyph with the font's own
//! metrics.
//!
//! plotters 0.3's ab_glyph text drawing puts each glyph's outline at the
//! pen position without its left side bearing, and rounds the pen to whole
//! pixels per glyph, so bitmap text shows gaps ("identifi cation") and
//! crowding that the SVG (drawn by the browser) does not. [`Glyphs`] wraps a
//! backend and draws text itself: each glyph at the fractional pen position,
//! outline bounds included, kerned; everything else passes through.

use plotters::prelude::*;
use plotters_backend::{
    text_anchor::{HPos, VPos},
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind, FontStyle,
};

use ab_glyph::{Font, FontRef, ScaleFont};

/// A backend whose text is laid out with the bundled DejaVu Sans metrics.
pub struct Glyphs<B> {
    inner: B,
    regular: FontRef<'static>,
    bold: FontRef<'static>,
}

impl<B> Glyphs<B> {
    /// Wraps `inner`; `None` if the bundled fonts do not parse.
    pub fn new(inner: B) -> Option<Self> {
        Some(Glyphs {
            inner,
            regular: FontRef::try_from_slice(dejavu::sans::regular()).ok()?,
            bold: FontRef::try_from_slice(dejavu::sans::bold()).ok()?,
        })
    }
}

/// The pen advance of each character of `text` at `size` pixels, kerned,
/// and the total: plotters' own layout estimate, so legends and labels
/// placed from plotters' measurements line up with the drawn text.
fn pens(font: &FontRef<'static>, size: f32, text: &str) -> (Vec<f32>, f32) {
    let font = font.as_scaled(size);
    let mut x = 0f32;
    let mut prev = None;
    let mut out = Vec::with_capacity(text.len());
    for c in text.chars() {
        let id = font.glyph_id(c);
        if let Some(p) = prev {
            x += font.kern(p, id);
        }
        out.push(x);
        x += font.h_advance(id);
        prev = Some(id);
    }
    (out, x)
}

/// Calls `put(x, y, coverage)` for every pixel of `text` drawn with its
/// pen at `(0, 0)`, the baseline at `size / 2` (plotters' convention).
pub fn rasterize(
    font: &FontRef<'static>,
    size: f32,
    text: &str,
    mut put: impl FnMut(i32, i32, f32),
) {
    let (pen, _) = pens(font, size, text);
    let scaled = font.as_scaled(size);
    for (c, x) in text.chars().zip(pen) {
        let glyph = scaled
            .glyph_id(c)
            .with_scale_and_position(size, ab_glyph::point(x, size / 2.0));
        if let Some(outline) = font.outline_glyph(glyph) {
            let b = outline.px_bounds();
            outline.draw(|gx, gy, cov| {
                put(b.min.x as i32 + gx as i32, b.min.y as i32 + gy as i32, cov);
            });
        }
    }
}

impl<B> Glyphs<B> {
    /// The font, size and box of `text` in `style`: the advances wide and
    /// `size / 1.24` high, the box plotters' own layout gives, so that
    /// text placed from plotters' measurements lines up.
    fn layout<S: BackendTextStyle>(
        &self,
        style: &S,
        text: &str,
    ) -> (&FontRef<'static>, f32, f32, f32) {
        let font = match style.style() {
            FontStyle::Bold => &self.bold,
            _ => &self.regular,
        };
        let size = style.size() as f32;
        let (_, width) = pens(font, size, text);
        (font, size, width, size / 1.24)
    }
}

impl<B: DrawingBackend> DrawingBackend for Glyphs<B> {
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
        (iw, ih): (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.blit_bitmap(pos, (iw, ih), src)
    }
    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let (font, size, width, height) = self.layout(style, text);
        let (width, height) = (width as i32, height as i32);
        let dx = match style.anchor().h_pos {
            HPos::Left => 0,
            HPos::Right => -width,
            HPos::Center => -width / 2,
        };
        let dy = match style.anchor().v_pos {
            VPos::Top => 0,
            VPos::Center => -height / 2,
            VPos::Bottom => -height,
        };
        let trans = style.transform();
        let (w, h) = self.get_size();
        let mut pixels = Vec::new();
        rasterize(font, size, text, |x, y, cov| {
            let (x, y) = trans.transform(x + dx, y + dy);
            let (x, y) = (pos.0 + x, pos.1 + y);
            if x >= 0 && x < w as i32 && y >= 0 && y < h as i32 && cov > 0.0 {
                pixels.push((x, y, cov));
            }
        });
        for (x, y, cov) in pixels {
            let c = BackendColor {
                alpha: color.alpha * f64::from(cov.min(1.0)),
                rgb: color.rgb,
            };
            self.inner.draw_pixel((x, y), c)?;
        }
        Ok(())
    }
    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
        let (_, _, width, height) = self.layout(style, text);
        Ok((width.max(0.0) as u32, height as u32))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::coord::Shift;

    const W: u32 = 480;
    const H: u32 = 64;

    fn draw_text<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, text: &str, size: f64) {
        root.fill(&WHITE).unwrap();
        let style = TextStyle::from(("sans-serif", size).into_font()).color(&BLACK);
        root.draw_text(text, &style, (10, 10)).unwrap();
        root.present().unwrap();
    }

    /// Which pixel columns of `text`, drawn black on white, hold ink
    /// (plotters' own text drawing when `plain`).
    fn ink(text: &str, size: f64, plain: bool) -> Vec<bool> {
        let _ = plotters::style::register_font(
            "sans-serif",
            plotters::style::FontStyle::Normal,
            dejavu::sans::regular(),
        );
        let mut buf = vec![255u8; (W * H * 3) as usize];
        {
            let bm = BitMapBackend::with_buffer(&mut buf, (W, H));
            if plain {
                draw_text(bm.into_drawing_area(), text, size);
            } else {
                draw_text(Glyphs::new(bm).unwrap().into_drawing_area(), text, size);
            }
        }
        (0..W as usize)
            .map(|x| (0..H as usize).any(|y| buf[(y * W as usize + x) * 3] < 160))
            .collect()
    }

    /// Runs of ink columns as `(first, last)`.
    fn runs(cols: &[bool]) -> Vec<(usize, usize)> {
        let mut out: Vec<(usize, usize)> = Vec::new();
        for (x, &on) in cols.iter().enumerate() {
            match out.last_mut() {
                Some(r) if on && r.1 + 1 == x => r.1 = x,
                _ if on => out.push((x, x)),
                _ => {}
            }
        }
        out
    }

    /// The widest blank gap inside the ink of `cols`.
    fn widest_gap(cols: &[bool]) -> usize {
        runs(cols)
            .windows(2)
            .map(|w| w[1].0 - w[0].1 - 1)
            .max()
            .unwrap_or(0)
    }

    #[test]
    fn a_word_has_no_gap_wider_than_its_letters_allow() {
        // DejaVu Sans leaves at most a few pixels between letters at
        // 24 px; plotters' own drawing opens a gap after `f` and
        // crowds others, which is what the reader saw as
        // "identifi cation".
        for word in ["identification", "T=kappa", "fifth"] {
            let gap = widest_gap(&ink(word, 24.0, false));
            assert!(gap <= 4, "`{word}`: a {gap} px gap inside the word");
        }
    }

    /// Where the ink of `text`'s first glyph starts, drawn at x = 10.
    fn first_ink(text: &str, size: f64, plain: bool) -> usize {
        runs(&ink(text, size, plain))[0].0
    }

    #[test]
    fn a_glyph_sits_at_its_side_bearing_and_advances_by_its_advance() {
        let regular = FontRef::try_from_slice(dejavu::sans::regular()).unwrap();
        let size = 48.0f32;
        let scaled = regular.as_scaled(size);
        for c in ['l', 'H', 'i', 'o'] {
            let bearing = scaled.h_side_bearing(regular.glyph_id(c));
            let at = first_ink(&c.to_string(), f64::from(size), false) as f32;
            assert!(
                (at - (10.0 + bearing)).abs() <= 1.0,
                "`{c}` starts at {at}, the pen at 10 plus its side bearing {bearing}"
            );
            // plotters' own drawing leaves the bearing out (the defect
            // this backend exists for), so this check can tell them apart.
            let plain = first_ink(&c.to_string(), f64::from(size), true) as f32;
            assert!(bearing < 2.0 || (plain - (10.0 + bearing)).abs() > 1.0);
        }
        let advance = scaled.h_advance(regular.glyph_id('l'));
        let r = runs(&ink("ll", f64::from(size), false));
        assert_eq!(r.len(), 2, "two separate glyphs: {r:?}");
        let step = (r[1].0 - r[0].0) as f32;
        assert!(
            (step - advance).abs() <= 1.0,
            "the second glyph starts {step} px after the first, the font's advance is {advance}"
        );
    }
}
