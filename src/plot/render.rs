//! [`Plot`] → pixels: tiny-skia strokes and fills, text through [`TextEngine`], and the pixmap
//! turned into a [`flipbook::Image`](crate::Image). The layout is in `layout.rs`; axes, legend
//! and triad are in `decor.rs`.
//!
//! Drawing order (later on top): background, grid, then per series its control polygon,
//! curve, de Casteljau construction, tangents and markers (clipped to the plot area), then
//! spines, ticks, labels, title, legend. One-pixel lines that run along the pixel grid
//! (grid, spines, ticks) are snapped to pixel centres so they stay crisp; curves are not.

use glam::DVec2;
use tiny_skia::{
    FillRule, LineCap, LineJoin, Mask, Paint, PathBuilder, Pixmap, Rect, Stroke, Transform,
};

use super::layout::{extent, Frame};
use super::text::{HAlign, TextEngine, VAlign};
use super::ticks::tick_values;
use super::{Curve, MarkerKind, Plot, Rgba8, Series, MAX_SIDE};
use crate::output::{Image, PixelFormat};

pub(super) const BLACK: Rgba8 = [0, 0, 0, 255];
pub(super) const TEXT: Rgba8 = [0x22, 0x22, 0x22, 255];
pub(super) const GRID: Rgba8 = [0xe3, 0xe3, 0xe3, 255];
pub(super) const LEVEL1: Rgba8 = [0xff, 0x7f, 0x0e, 255];
pub(super) const LEVEL2: Rgba8 = [0x2c, 0xa0, 0x2c, 255];
pub(super) const POINT: Rgba8 = [0xd6, 0x27, 0x28, 255];
/// Tangent arrows: dark grey, so they read against any series colour.
pub(super) const TANGENT: Rgba8 = [0x44, 0x44, 0x44, 255];
pub(super) const TRIAD: [Rgba8; 3] = [
    [0xd6, 0x27, 0x28, 255],
    [0x2c, 0xa0, 0x2c, 255],
    [0x1f, 0x77, 0xb4, 255],
];

pub(super) fn paint(c: Rgba8) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color_rgba8(c[0], c[1], c[2], c[3]);
    p.anti_alias = true;
    p
}

pub(super) fn stroke(width: f64, cap: LineCap) -> Stroke {
    Stroke {
        width: width as f32,
        line_cap: cap,
        line_join: LineJoin::Round,
        ..Stroke::default()
    }
}

/// A pixel-grid coordinate for a line of width `w`: on a pixel centre for odd widths, on a
/// pixel edge for even ones.
pub(super) fn snap(v: f64, w: f64) -> f32 {
    if (w.round() as i64) % 2 == 1 {
        (v.floor() + 0.5) as f32
    } else {
        v.round() as f32
    }
}

impl Plot {
    /// Draws the plot. Deterministic: the same plot gives the same pixels on every run.
    #[must_use]
    pub fn render(&self) -> Image {
        let (w, h) = self.pixel_size();
        let (w, h) = (w.min(MAX_SIDE), h.min(MAX_SIDE));
        let bg = self.background;
        // One pass that writes the background (premultiplied), instead of zeroing then filling.
        let pre = tiny_skia::ColorU8::from_rgba(bg[0], bg[1], bg[2], bg[3]).premultiply();
        let px = [pre.red(), pre.green(), pre.blue(), pre.alpha()];
        let len = w as usize * h as usize * 4;
        let data = if px.iter().all(|&b| b == px[0]) {
            vec![px[0]; len] // white or transparent: a memset
        } else {
            let mut d = vec![0u8; len];
            for c in d.chunks_exact_mut(4) {
                c.copy_from_slice(&px);
            }
            d
        };
        let size = tiny_skia::IntSize::from_wh(w, h).expect("size is 1..=16384 a side");
        let mut pm = Pixmap::from_vec(data, size).expect("buffer matches the size");
        let mut text = TextEngine::new();
        let f = self.layout(&text);
        let s = self.scale;
        let font = (self.font_size * s) as f32;
        let id = Transform::identity();

        // Grid.
        if self.grid {
            let gw = s.max(1.0);
            let mut pb = PathBuilder::new();
            if let Some(st) = f.x_ticks {
                for v in tick_values(f.x.0, f.x.1, st) {
                    let x = snap(f64::from(f.px(DVec2::new(v, 0.0)).0), gw);
                    pb.move_to(x, f.top as f32);
                    pb.line_to(x, f.bottom as f32);
                }
            }
            if let Some(st) = f.y_ticks {
                for v in tick_values(f.y.0, f.y.1, st) {
                    let y = snap(f64::from(f.px(DVec2::new(0.0, v)).1), gw);
                    pb.move_to(f.left as f32, y);
                    pb.line_to(f.right as f32, y);
                }
            }
            if let Some(p) = pb.finish() {
                pm.stroke_path(&p, &paint(GRID), &stroke(gw, LineCap::Butt), id, None);
            }
        }

        // Series, clipped to the plot area.
        // Clipping through a mask costs about a third of W2's drawing time, so it is used only
        // when something drawn (grown by the widest stroke or marker) leaves the plot area.
        let reach = self
            .series
            .iter()
            .map(|se| se.width.max(se.polygon_width).max(2.0 * se.marker_radius) + 10.0)
            .fold(0.0, f64::max)
            * s;
        let inside = extent(&self.series).is_some_and(|(lo, hi)| {
            let (x0, y1) = f.px(lo);
            let (x1, y0) = f.px(hi);
            f64::from(x0) - reach >= f.left
                && f64::from(x1) + reach <= f.right
                && f64::from(y0) - reach >= f.top
                && f64::from(y1) + reach <= f.bottom
        });
        let clip = if inside {
            None
        } else {
            let mut m = Mask::new(w, h).expect("mask size");
            if let Some(r) = Rect::from_ltrb(
                f.left.floor() as f32,
                f.top.floor() as f32,
                f.right.ceil() as f32,
                f.bottom.ceil() as f32,
            ) {
                m.fill_path(&PathBuilder::from_rect(r), FillRule::Winding, false, id);
            }
            Some(m)
        };
        for series in &self.series {
            draw_series(&mut pm, &mut text, series, &f, s, font, bg, clip.as_ref());
        }

        self.draw_axes(&mut pm, &mut text, &f, font);
        self.draw_legend(&mut pm, &mut text, &f, font);
        self.draw_triad(&mut pm, &mut text, &f, font);
        to_image(pm, bg[3] == 255)
    }
}

/// An arrow from `a` to `b` (pixels) with a filled head of length `head`.
pub(super) fn arrow(
    pm: &mut Pixmap,
    a: (f32, f32),
    b: (f32, f32),
    color: Rgba8,
    width: f32,
    head: f32,
) {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len = (dx * dx + dy * dy).sqrt();
    if len < 1e-3 {
        return;
    }
    let (ux, uy) = (dx / len, dy / len);
    let head = head.min(len);
    let base = (b.0 - ux * head, b.1 - uy * head);
    let id = Transform::identity();
    let mut pb = PathBuilder::new();
    pb.move_to(a.0, a.1);
    pb.line_to(base.0 + ux * 0.5, base.1 + uy * 0.5);
    if let Some(p) = pb.finish() {
        pm.stroke_path(
            &p,
            &paint(color),
            &stroke(f64::from(width), LineCap::Butt),
            id,
            None,
        );
    }
    let hw = head * 0.4;
    let mut pb = PathBuilder::new();
    pb.move_to(b.0, b.1);
    pb.line_to(base.0 - uy * hw, base.1 + ux * hw);
    pb.line_to(base.0 + uy * hw, base.1 - ux * hw);
    pb.close();
    if let Some(p) = pb.finish() {
        pm.fill_path(&p, &paint(color), FillRule::Winding, id, None);
    }
}

pub(super) fn polyline(f: &Frame, pts: &[DVec2]) -> Option<tiny_skia::Path> {
    let mut pb = PathBuilder::new();
    for (i, &p) in pts.iter().enumerate() {
        let (x, y) = f.px(p);
        if i == 0 {
            pb.move_to(x, y);
        } else {
            pb.line_to(x, y);
        }
    }
    pb.finish()
}

#[allow(clippy::too_many_arguments)]
pub(super) fn draw_series(
    pm: &mut Pixmap,
    text: &mut TextEngine,
    se: &Series,
    f: &Frame,
    s: f64,
    font: f32,
    bg: Rgba8,
    clip: Option<&Mask>,
) {
    let id = Transform::identity();
    // Control polygon, under the curve.
    if se.polygon.len() >= 2 && se.polygon_width > 0.0 {
        if let Some(p) = polyline(f, &se.polygon) {
            pm.stroke_path(
                &p,
                &paint(se.polygon_color),
                &stroke(se.polygon_width * s, LineCap::Butt),
                id,
                clip,
            );
        }
    }
    // The curve.
    if se.width > 0.0 {
        let path = match &se.curve {
            Curve::Polyline(p) => polyline(f, p),
            Curve::Bezier(segs) => {
                let mut pb = PathBuilder::new();
                for (i, b) in segs.iter().enumerate() {
                    let c0 = f.px(b.c0);
                    if i == 0 || segs[i - 1].c1 != b.c0 {
                        pb.move_to(c0.0, c0.1);
                    }
                    let (d, e, c1) = (f.px(b.d), f.px(b.e), f.px(b.c1));
                    pb.cubic_to(d.0, d.1, e.0, e.1, c1.0, c1.1);
                }
                pb.finish()
            }
        };
        if let Some(p) = path {
            pm.stroke_path(
                &p,
                &paint(se.color),
                &stroke(se.width * s, LineCap::Round),
                id,
                clip,
            );
        }
    }
    let small = font * 0.9;
    // Point labels sit on the side of the point away from the centroid of the series'
    // control points, on a halo of the background colour so lines do not cross them.
    let centre = {
        let pts: Vec<DVec2> = se.markers.iter().map(|m| m.at).collect();
        let c = pts.iter().copied().sum::<DVec2>() / pts.len().max(1) as f64;
        f.px(c)
    };
    let label_at = |pm: &mut Pixmap,
                    text: &mut TextEngine,
                    at: (f32, f32),
                    r: f32,
                    label: &str,
                    color: Rgba8| {
        let (mut dx, mut dy) = (at.0 - centre.0, at.1 - centre.1);
        let len = (dx * dx + dy * dy).sqrt();
        if len < 1e-3 {
            (dx, dy) = (0.7, -0.7);
        } else {
            (dx, dy) = (dx / len, dy / len);
        }
        let gap = r + 3.0 * s as f32;
        let (x, y) = (at.0 + dx * gap, at.1 + dy * gap);
        let ha = if dx > 0.38 {
            HAlign::Left
        } else if dx < -0.38 {
            HAlign::Right
        } else {
            HAlign::Center
        };
        let va = if dy < -0.38 {
            VAlign::Bottom
        } else if dy > 0.38 {
            VAlign::Top
        } else {
            VAlign::Middle
        };
        let halo = (1.5 * s).max(1.0) as f32;
        for (ox, oy) in [
            (-1.0, 0.0),
            (1.0, 0.0),
            (0.0, -1.0),
            (0.0, 1.0),
            (-0.7, -0.7),
            (0.7, -0.7),
            (-0.7, 0.7),
            (0.7, 0.7),
        ] {
            text.draw(
                pm,
                label,
                small,
                x + ox * halo,
                y + oy * halo,
                ha,
                va,
                bg,
                false,
            );
        }
        text.draw(pm, label, small, x, y, ha, va, color, false);
    };
    // de Casteljau's construction (Gortler fig. 9.3): f g h on the polygon, m n on f-g-h,
    // the point on m-n.
    if let Some(c) = &se.construction {
        let q = c.points;
        let lw = (1.25 * s) as f32;
        for (pts, col) in [(vec![q.f, q.g, q.h], LEVEL1), (vec![q.m, q.n], LEVEL2)] {
            if let Some(p) = polyline(f, &pts) {
                pm.stroke_path(
                    &p,
                    &paint(col),
                    &stroke(f64::from(lw), LineCap::Butt),
                    id,
                    clip,
                );
            }
        }
        let r = (3.0 * s) as f32;
        for (p, col, name) in [
            (q.f, LEVEL1, "f"),
            (q.g, LEVEL1, "g"),
            (q.h, LEVEL1, "h"),
            (q.m, LEVEL2, "m"),
            (q.n, LEVEL2, "n"),
        ] {
            let at = f.px(p);
            if let Some(circ) = PathBuilder::from_circle(at.0, at.1, r) {
                pm.fill_path(&circ, &paint(col), FillRule::Winding, id, clip);
            }
            if c.labels {
                label_at(pm, text, at, r, name, col);
            }
        }
        let at = f.px(q.value);
        let r = (4.5 * s) as f32;
        if let Some(circ) = PathBuilder::from_circle(at.0, at.1, r) {
            pm.fill_path(&circ, &paint(POINT), FillRule::Winding, id, clip);
            pm.stroke_path(&circ, &paint(BLACK), &stroke(s, LineCap::Butt), id, clip);
        }
        if c.labels {
            label_at(pm, text, at, r, &format!("c({})", c.u), BLACK);
        }
    }
    // Tangent arrows.
    for &(p, v) in &se.tangents {
        let a = f.px(p);
        let b = f.px(p + v);
        arrow(pm, a, b, TANGENT, (1.5 * s) as f32, (8.0 * s) as f32);
    }
    // Markers: keys filled discs, controls hollow squares, phantoms hollow discs.
    let r = (se.marker_radius * s) as f32;
    if r > 0.0 {
        let edge = stroke(1.25 * s, LineCap::Butt);
        for m in &se.markers {
            let at = f.px(m.at);
            match m.kind {
                MarkerKind::Key => {
                    if let Some(c) = PathBuilder::from_circle(at.0, at.1, r) {
                        pm.fill_path(&c, &paint(se.marker_color), FillRule::Winding, id, clip);
                    }
                }
                MarkerKind::Control => {
                    let h = r * 0.85;
                    if let Some(rect) = Rect::from_ltrb(at.0 - h, at.1 - h, at.0 + h, at.1 + h) {
                        let p = PathBuilder::from_rect(rect);
                        pm.fill_path(&p, &paint(bg), FillRule::Winding, id, clip);
                        pm.stroke_path(&p, &paint(se.marker_color), &edge, id, clip);
                    }
                }
                MarkerKind::Phantom => {
                    if let Some(c) = PathBuilder::from_circle(at.0, at.1, r) {
                        pm.fill_path(&c, &paint(bg), FillRule::Winding, id, clip);
                        pm.stroke_path(&c, &paint(se.marker_color), &edge, id, clip);
                    }
                }
            }
            if !m.label.is_empty() {
                label_at(pm, text, at, r, &m.label, TEXT);
            }
        }
    }
}

/// The pixmap as an 8-bit image: RGB when the background is opaque (every pixel then is),
/// else straight-alpha RGBA (tiny-skia stores premultiplied alpha).
pub(super) fn to_image(pm: Pixmap, opaque: bool) -> Image {
    let (w, h) = (pm.width(), pm.height());
    if opaque {
        // Drop alpha, four pixels (16 bytes → 12) at a time as little-endian words: the
        // byte-by-byte loop was a quarter of W2's drawing time.
        let src = pm.data();
        let n = w as usize * h as usize;
        let mut px = vec![0u8; 3 * n];
        let word = |b: &[u8], i: usize| u32::from_le_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
        let mut dst_chunks = px.chunks_exact_mut(12);
        let mut src_chunks = src.chunks_exact(16);
        for (d, s4) in (&mut dst_chunks).zip(&mut src_chunks) {
            let (a, b, c, e) = (
                word(s4, 0) & 0x00ff_ffff,
                word(s4, 4) & 0x00ff_ffff,
                word(s4, 8) & 0x00ff_ffff,
                word(s4, 12) & 0x00ff_ffff,
            );
            d[0..4].copy_from_slice(&(a | b << 24).to_le_bytes());
            d[4..8].copy_from_slice(&(b >> 8 | c << 16).to_le_bytes());
            d[8..12].copy_from_slice(&(c >> 16 | e << 8).to_le_bytes());
        }
        let tail = src_chunks.remainder();
        for (d, s1) in dst_chunks
            .into_remainder()
            .chunks_exact_mut(3)
            .zip(tail.chunks_exact(4))
        {
            d.copy_from_slice(&s1[..3]);
        }
        Image {
            width: w,
            height: h,
            format: PixelFormat::Rgb8,
            pixels: px,
        }
    } else {
        let mut px = Vec::with_capacity(w as usize * h as usize * 4);
        for p in pm.pixels() {
            let c = p.demultiply();
            px.extend_from_slice(&[c.red(), c.green(), c.blue(), c.alpha()]);
        }
        Image {
            width: w,
            height: h,
            format: PixelFormat::Rgba8,
            pixels: px,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dropping_alpha_keeps_every_pixel_s_rgb_including_the_tail() {
        // 3 × 3 = 9 pixels: two 4-pixel words and a one-pixel tail.
        let data: Vec<u8> = (0..36u8)
            .map(|i| if i % 4 == 3 { 255 } else { i })
            .collect();
        let size = tiny_skia::IntSize::from_wh(3, 3).unwrap();
        let img = to_image(Pixmap::from_vec(data.clone(), size).unwrap(), true);
        let want: Vec<u8> = data
            .chunks_exact(4)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect();
        assert_eq!(img.format, PixelFormat::Rgb8);
        assert_eq!(img.pixels, want);
    }

    #[test]
    fn snapped_lines_sit_on_pixel_centres_for_odd_widths() {
        assert_eq!(snap(60.0, 1.0), 60.5);
        assert_eq!(snap(60.7, 1.0), 60.5);
        assert_eq!(snap(60.7, 2.0), 61.0);
    }
}
