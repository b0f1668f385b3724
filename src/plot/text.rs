//! Text: DejaVu Sans (shipped in `assets/fonts/`, embedded in the binary) rasterised by
//! ab_glyph, blended onto the pixmap.
//!
//! Design: a string is laid out with the font's advances and kerning in `f32`; each glyph's
//! origin is rounded to a quarter pixel horizontally and a whole pixel vertically, so a glyph
//! has at most four distinct bitmaps per size. Those are cached per render ([`TextEngine`]),
//! so a plot rasterises each glyph it uses once (W2's 16 tick labels need 8 bitmaps).
//! Parsing the font is lazy in ab_glyph (tables are read on demand), so start-up costs
//! microseconds. Quarter-pixel positions keep the spacing even (whole pixels visibly jitter
//! at 14 px); finer bins cost cache hits and change nothing one can see.

use std::collections::HashMap;

use ab_glyph::{Font, FontRef, GlyphId, PxScale, ScaleFont};

use super::Rgba8;

/// The shipped font: DejaVu Sans (Bitstream Vera licence, see `assets/fonts/`).
static FONT_BYTES: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Horizontal subpixel positions per pixel.
const BINS: f32 = 4.0;

/// Size of a laid-out string at some size: `width` from the origin to the end of the last
/// advance, `ascent`/`descent` of the font (descent negative, below the baseline), and the
/// height of a capital/digit (for centring numbers).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TextMetrics {
    /// Advance width in pixels.
    pub width: f32,
    /// Height above the baseline in pixels.
    pub ascent: f32,
    /// Depth below the baseline in pixels (positive).
    pub descent: f32,
    /// Height of a capital letter in pixels.
    pub cap_height: f32,
}

/// Horizontal anchor of a string at a point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum HAlign {
    Left,
    Center,
    Right,
}

/// Vertical anchor: the top of the font's ascent, the middle of a digit, the baseline, or the
/// bottom of the descent.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum VAlign {
    Top,
    Middle,
    #[cfg_attr(not(test), allow(dead_code))]
    Baseline,
    Bottom,
}

struct GlyphBitmap {
    /// Offset of the bitmap's top-left from the (rounded) pen position.
    left: i32,
    top: i32,
    w: usize,
    h: usize,
    coverage: Vec<u8>,
}

/// The font plus a cache of the glyph bitmaps used so far.
pub(crate) struct TextEngine {
    font: FontRef<'static>,
    cache: HashMap<(GlyphId, u32, u8), GlyphBitmap>,
}

impl TextEngine {
    pub(crate) fn new() -> Self {
        TextEngine {
            font: FontRef::try_from_slice(FONT_BYTES).expect("the embedded font parses"),
            cache: HashMap::new(),
        }
    }

    /// ab_glyph's scale is the font's ascent − descent; we speak pixels per em.
    fn px_scale(&self, em_px: f32) -> PxScale {
        let upem = self.font.units_per_em().unwrap_or(2048.0);
        PxScale::from(em_px * self.font.height_unscaled() / upem)
    }

    /// The size of `s` at `em_px` pixels per em.
    pub(crate) fn measure(&self, s: &str, em_px: f32) -> TextMetrics {
        let sf = self.font.as_scaled(self.px_scale(em_px));
        let mut width = 0.0;
        let mut prev: Option<GlyphId> = None;
        for c in s.chars() {
            let id = self.font.glyph_id(c);
            if let Some(p) = prev {
                width += sf.kern(p, id);
            }
            width += sf.h_advance(id);
            prev = Some(id);
        }
        TextMetrics {
            width,
            ascent: sf.ascent(),
            descent: sf.descent(),
            // DejaVu Sans: digits and capitals are 1493/2048 em tall.
            cap_height: em_px * 1493.0 / 2048.0,
        }
    }

    /// Draws `s` with its anchor at pixel position `(x, y)`. `vertical` rotates the text
    /// 90° counter-clockwise (reading bottom to top, for a y-axis label); the anchors then
    /// refer to the rotated text's own directions.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn draw(
        &mut self,
        pixmap: &mut tiny_skia::Pixmap,
        s: &str,
        em_px: f32,
        x: f32,
        y: f32,
        h: HAlign,
        v: VAlign,
        color: Rgba8,
        vertical: bool,
    ) {
        if s.is_empty() {
            return;
        }
        let m = self.measure(s, em_px);
        let dx = match h {
            HAlign::Left => 0.0,
            HAlign::Center => -m.width / 2.0,
            HAlign::Right => -m.width,
        };
        // Offset of the baseline below the anchor.
        let dy = match v {
            VAlign::Top => m.ascent,
            VAlign::Middle => m.cap_height / 2.0,
            VAlign::Baseline => 0.0,
            VAlign::Bottom => m.descent,
        };
        let scale = self.px_scale(em_px);
        let mut pen = 0.0f32;
        let mut prev: Option<GlyphId> = None;
        let chars: Vec<char> = s.chars().collect();
        for c in chars {
            let id = self.font.glyph_id(c);
            let (kern, adv) = {
                let sf = self.font.as_scaled(scale);
                (prev.map_or(0.0, |p| sf.kern(p, id)), sf.h_advance(id))
            };
            pen += kern;
            // Glyph origin in the text's own frame (x right, y down, baseline at 0).
            let gx = dx + pen;
            let gy = dy;
            // Its position on the pixmap.
            let (px, py) = if vertical {
                (x + gy, y - gx)
            } else {
                (x + gx, y + gy)
            };
            // Round the along-text coordinate to a bin, the across one to a pixel.
            let along = if vertical { -py } else { px };
            let along_floor = along.floor();
            let bin = ((along - along_floor) * BINS).floor().min(BINS - 1.0) as u8;
            let across = if vertical { px.round() } else { py.round() };
            let key = (id, em_px.to_bits(), bin);
            if !self.cache.contains_key(&key) {
                let g = rasterize(&self.font, id, scale, f32::from(bin) / BINS);
                self.cache.insert(key, g);
            }
            let g = &self.cache[&key];
            if vertical {
                blit(
                    pixmap,
                    g,
                    (across as i32, -(along_floor as i32)),
                    color,
                    true,
                );
            } else {
                blit(pixmap, g, (along_floor as i32, across as i32), color, false);
            }
            pen += adv;
            prev = Some(id);
        }
    }
}

fn rasterize(font: &FontRef<'static>, id: GlyphId, scale: PxScale, frac: f32) -> GlyphBitmap {
    let glyph = id.with_scale_and_position(scale, ab_glyph::point(frac, 0.0));
    let Some(outlined) = font.outline_glyph(glyph) else {
        return GlyphBitmap {
            left: 0,
            top: 0,
            w: 0,
            h: 0,
            coverage: Vec::new(),
        };
    };
    let b = outlined.px_bounds();
    let w = (b.max.x - b.min.x).max(0.0) as usize;
    let h = (b.max.y - b.min.y).max(0.0) as usize;
    let mut coverage = vec![0u8; w * h];
    outlined.draw(|gx, gy, c| {
        let i = gy as usize * w + gx as usize;
        if i < coverage.len() {
            coverage[i] = (c.clamp(0.0, 1.0) * 255.0 + 0.5) as u8;
        }
    });
    GlyphBitmap {
        left: b.min.x as i32,
        top: b.min.y as i32,
        w,
        h,
        coverage,
    }
}

/// `dst = dst·(1 − a) + src·a` on premultiplied RGBA, `a` = coverage × colour alpha.
#[inline]
fn blend(px: &mut [u8], color: Rgba8, cov: u8) {
    let a = u32::from(cov) * u32::from(color[3]) / 255;
    if a == 0 {
        return;
    }
    let inv = 255 - a;
    for k in 0..3 {
        let src = u32::from(color[k]) * a;
        px[k] = ((u32::from(px[k]) * inv + src + 127) / 255) as u8;
    }
    px[3] = ((u32::from(px[3]) * inv + 255 * a + 127) / 255) as u8;
}

/// Blends glyph `g` into the pixmap with its origin at `(ox, oy)`. `rotated` turns it 90°
/// counter-clockwise (its `+x` goes up, its `+y` goes right), for vertical labels.
fn blit(
    pixmap: &mut tiny_skia::Pixmap,
    g: &GlyphBitmap,
    (ox, oy): (i32, i32),
    color: Rgba8,
    rotated: bool,
) {
    let (pw, ph) = (pixmap.width() as i32, pixmap.height() as i32);
    let data = pixmap.data_mut();
    for row in 0..g.h {
        for col in 0..g.w {
            let cov = g.coverage[row * g.w + col];
            if cov == 0 {
                continue;
            }
            let (x, y) = if rotated {
                (ox + g.top + row as i32, oy - (g.left + col as i32) - 1)
            } else {
                (ox + g.left + col as i32, oy + g.top + row as i32)
            };
            if x < 0 || x >= pw || y < 0 || y >= ph {
                continue;
            }
            let i = (y as usize * pw as usize + x as usize) * 4;
            blend(&mut data[i..i + 4], color, cov);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ink_box(p: &tiny_skia::Pixmap) -> Option<(u32, u32, u32, u32)> {
        let mut b: Option<(u32, u32, u32, u32)> = None;
        for y in 0..p.height() {
            for x in 0..p.width() {
                let c = p.pixel(x, y).unwrap();
                if c.red() < 200 {
                    b = Some(match b {
                        None => (x, y, x, y),
                        Some((a, b2, c2, d)) => (a.min(x), b2.min(y), c2.max(x), d.max(y)),
                    });
                }
            }
        }
        b
    }

    fn white(w: u32, h: u32) -> tiny_skia::Pixmap {
        let mut p = tiny_skia::Pixmap::new(w, h).unwrap();
        p.fill(tiny_skia::Color::WHITE);
        p
    }

    #[test]
    fn text_inks_inside_its_measured_box_and_empty_text_inks_nothing() {
        let mut t = TextEngine::new();
        let mut p = white(200, 60);
        let m = t.measure("Time (s) 0123", 14.0);
        assert!(m.width > 60.0 && m.width < 120.0, "{m:?}");
        t.draw(
            &mut p,
            "Time (s) 0123",
            14.0,
            100.0,
            30.0,
            HAlign::Center,
            VAlign::Middle,
            [0, 0, 0, 255],
            false,
        );
        let (x0, y0, x1, y1) = ink_box(&p).expect("ink");
        let left = 100.0 - m.width / 2.0;
        assert!(x0 as f32 >= left - 1.0 && (x1 as f32) <= left + m.width + 1.0);
        let baseline = 30.0 + m.cap_height / 2.0;
        assert!(y0 as f32 >= baseline - m.ascent - 1.0, "{y0}");
        assert!((y1 as f32) <= baseline - m.descent + 1.0, "{y1}");
        // The digits' top is about a cap height above the baseline.
        assert!(
            (y0 as f32 - (baseline - m.cap_height)).abs() <= 2.0,
            "{y0} {baseline}"
        );

        let mut q = white(50, 50);
        t.draw(
            &mut q,
            "",
            14.0,
            25.0,
            25.0,
            HAlign::Left,
            VAlign::Baseline,
            [0, 0, 0, 255],
            false,
        );
        assert!(ink_box(&q).is_none());
    }

    #[test]
    fn vertical_text_is_tall_and_narrow() {
        let mut t = TextEngine::new();
        let mut p = white(60, 200);
        let m = t.measure("position", 14.0);
        t.draw(
            &mut p,
            "position",
            14.0,
            30.0,
            100.0,
            HAlign::Center,
            VAlign::Middle,
            [0, 0, 0, 255],
            true,
        );
        let (x0, y0, x1, y1) = ink_box(&p).expect("ink");
        let (w, h) = ((x1 - x0 + 1) as f32, (y1 - y0 + 1) as f32);
        assert!((h - m.width).abs() <= 3.0, "{h} vs {}", m.width);
        assert!(w <= m.ascent - m.descent + 1.0, "{w}");
        // Centred on the anchor.
        assert!(((y0 + y1) as f32 / 2.0 - 100.0).abs() <= 2.0);
    }
}
