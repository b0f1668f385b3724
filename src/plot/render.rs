//! [`Plot`] → pixels: layout (ranges, ticks, insets), then tiny-skia strokes and fills, text
//! through [`TextEngine`], and the pixmap turned into a [`flipbook::Image`](crate::Image).
//!
//! Drawing order (later on top): background, grid, then per series its control polygon,
//! curve, de Casteljau construction, tangents and markers (clipped to the plot area), then
//! spines, ticks, labels, title, legend. One-pixel lines that run along the pixel grid
//! (grid, spines, ticks) are snapped to pixel centres so they stay crisp; curves are not.

use glam::DVec2;
use tiny_skia::{
    FillRule, LineCap, LineJoin, Mask, Paint, PathBuilder, Pixmap, Rect, Stroke, Transform,
};

use super::text::{HAlign, TextEngine, VAlign};
use super::ticks::{auto_range, format_tick, nice_step, tick_values};
use super::{Curve, LegendPos, MarkerKind, Plot, Rgba8, Series, Spines, MAX_SIDE};
use crate::output::{Image, PixelFormat};

const BLACK: Rgba8 = [0, 0, 0, 255];
const TEXT: Rgba8 = [0x22, 0x22, 0x22, 255];
const GRID: Rgba8 = [0xe3, 0xe3, 0xe3, 255];
const LEVEL1: Rgba8 = [0xff, 0x7f, 0x0e, 255];
const LEVEL2: Rgba8 = [0x2c, 0xa0, 0x2c, 255];
const POINT: Rgba8 = [0xd6, 0x27, 0x28, 255];
const TRIAD: [Rgba8; 3] = [
    [0xd6, 0x27, 0x28, 255],
    [0x2c, 0xa0, 0x2c, 255],
    [0x1f, 0x77, 0xb4, 255],
];

/// The plot area in pixels and the data window it shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Frame {
    pub left: f64,
    pub top: f64,
    pub right: f64,
    pub bottom: f64,
    pub x: (f64, f64),
    pub y: (f64, f64),
    pub x_ticks: Option<f64>,
    pub y_ticks: Option<f64>,
}

impl Frame {
    /// Data → pixel: `px = left + (x − x0)/(x1 − x0)·(right − left)`,
    /// `py = top + (y1 − y)/(y1 − y0)·(bottom − top)` (data y up, pixel y down).
    #[must_use]
    pub fn px(&self, p: DVec2) -> (f32, f32) {
        let px = self.left + (p.x - self.x.0) / (self.x.1 - self.x.0) * (self.right - self.left);
        let py = self.top + (self.y.1 - p.y) / (self.y.1 - self.y.0) * (self.bottom - self.top);
        (px as f32, py as f32)
    }
}

fn paint(c: Rgba8) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color_rgba8(c[0], c[1], c[2], c[3]);
    p.anti_alias = true;
    p
}

fn stroke(width: f64, cap: LineCap) -> Stroke {
    Stroke {
        width: width as f32,
        line_cap: cap,
        line_join: LineJoin::Round,
        ..Stroke::default()
    }
}

/// A pixel-grid coordinate for a line of width `w`: on a pixel centre for odd widths, on a
/// pixel edge for even ones.
fn snap(v: f64, w: f64) -> f32 {
    if (w.round() as i64) % 2 == 1 {
        (v.floor() + 0.5) as f32
    } else {
        v.round() as f32
    }
}

/// Everything a series draws, for the automatic range.
fn extent(series: &[Series]) -> Option<(DVec2, DVec2)> {
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    let mut add = |p: DVec2| {
        lo = lo.min(p);
        hi = hi.max(p);
    };
    for s in series {
        match &s.curve {
            Curve::Bezier(segs) => {
                for b in segs {
                    for k in 0..=16 {
                        add(b.eval(f64::from(k) / 16.0));
                    }
                }
            }
            Curve::Polyline(p) => p.iter().copied().for_each(&mut add),
        }
        s.polygon.iter().copied().for_each(&mut add);
        s.markers.iter().for_each(|m| add(m.at));
        for &(p, v) in &s.tangents {
            add(p);
            add(p + v);
        }
        if let Some(c) = &s.construction {
            let q = c.points;
            for p in [c.bezier.c0, c.bezier.d, c.bezier.e, c.bezier.c1, q.value] {
                add(p);
            }
        }
    }
    (lo.x.is_finite() && hi.x.is_finite()).then_some((lo, hi))
}

impl Plot {
    /// The plot area and data window this plot is drawn with.
    pub(crate) fn layout(&self, text: &TextEngine) -> Frame {
        let s = self.scale;
        let (w, h) = self.pixel_size();
        let (w, h) = (f64::from(w.min(MAX_SIDE)), f64::from(h.min(MAX_SIDE)));
        let ext = extent(&self.series);
        let auto = |r: Option<(f64, f64)>, k: usize| {
            r.unwrap_or_else(|| match ext {
                Some((lo, hi)) => auto_range(lo[k], hi[k], self.margin),
                None => (0.0, 1.0),
            })
        };
        let mut xr = auto(self.x_range, 0);
        let mut yr = auto(self.y_range, 1);
        let ticks = self.spines != Spines::None && self.triad.is_none();
        let font = (self.font_size * s) as f32;
        let tick_len = 5.0 * s;
        let pad = 5.0 * s;

        // Insets: explicit, or fitted to the labels (two passes: the y tick labels' width
        // depends on the ticks, which depend on the plot height).
        let mut ins = match self.insets {
            Some(i) => [i.left * s, i.right * s, i.top * s, i.bottom * s],
            None => [60.0 * s, 20.0 * s, 20.0 * s, 50.0 * s],
        };
        let mut frame = Frame {
            left: 0.0,
            top: 0.0,
            right: 0.0,
            bottom: 0.0,
            x: xr,
            y: yr,
            x_ticks: None,
            y_ticks: None,
        };
        for _pass in 0..2 {
            frame.left = ins[0];
            frame.right = (w - ins[1]).max(ins[0] + 1.0);
            frame.top = ins[2];
            frame.bottom = (h - ins[3]).max(ins[2] + 1.0);
            let (pw, ph) = (frame.right - frame.left, frame.bottom - frame.top);
            if self.equal_aspect {
                // Widen one range so both axes have the same units per pixel.
                let ux = (xr.1 - xr.0) / pw;
                let uy = (yr.1 - yr.0) / ph;
                let u = ux.max(uy);
                let widen = |r: (f64, f64), len: f64| {
                    let c = 0.5 * (r.0 + r.1);
                    (c - 0.5 * u * len, c + 0.5 * u * len)
                };
                xr = widen(xr, pw);
                yr = widen(yr, ph);
            }
            frame.x = xr;
            frame.y = yr;
            if ticks {
                let tx = (pw / (80.0 * s)).round().max(2.0) as usize;
                let ty = (ph / (60.0 * s)).round().max(2.0) as usize;
                frame.x_ticks = Some(self.x_step.unwrap_or_else(|| nice_step(xr.1 - xr.0, tx)));
                frame.y_ticks = Some(self.y_step.unwrap_or_else(|| nice_step(yr.1 - yr.0, ty)));
            }
            if self.insets.is_some() {
                break;
            }
            // Fit: left = y label + y tick labels + ticks; bottom = ticks + x tick labels +
            // x label; top = title or half a label; right = half the last x tick label.
            let m = text.measure("0", font);
            let line = f64::from(m.ascent - m.descent);
            let ylw = frame.y_ticks.map_or(0.0, |st| {
                tick_values(yr.0, yr.1, st)
                    .iter()
                    .map(|&v| f64::from(text.measure(&format_tick(v, st), font).width))
                    .fold(0.0, f64::max)
            });
            let last_x = frame.x_ticks.map_or(0.0, |st| {
                tick_values(xr.0, xr.1, st).last().map_or(0.0, |&v| {
                    f64::from(text.measure(&format_tick(v, st), font).width)
                })
            });
            let label_line = line * 1.1;
            let mut left = 10.0 * s;
            let mut bottom = 10.0 * s;
            if ticks {
                left += ylw + tick_len + pad;
                bottom += line + tick_len + pad;
            }
            if !self.y_label.is_empty() {
                left += label_line + pad;
            }
            if !self.x_label.is_empty() {
                bottom += label_line + pad;
            }
            let top = if self.title.is_empty() {
                (line * 0.75).max(12.0 * s)
            } else {
                line * 1.25 + 3.0 * pad
            };
            let right = (last_x / 2.0 + 6.0 * s).max(15.0 * s);
            ins = [left.ceil(), right.ceil(), top.ceil(), bottom.ceil()];
            if (w - ins[0] - ins[1]) < 20.0 || (h - ins[2] - ins[3]) < 20.0 {
                // A tiny figure: no room for labels; use almost all of it.
                ins = [2.0, 2.0, 2.0, 2.0];
            }
        }
        frame
    }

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

    fn draw_axes(&self, pm: &mut Pixmap, text: &mut TextEngine, f: &Frame, font: f32) {
        let s = self.scale;
        let id = Transform::identity();
        let lw = s.max(1.0);
        let (l, r, t, b) = (
            snap(f.left, lw),
            snap(f.right - 1.0, lw),
            snap(f.top, lw),
            snap(f.bottom - 1.0, lw),
        );
        let mut pb = PathBuilder::new();
        match self.spines {
            Spines::None => {}
            Spines::LeftBottom => {
                pb.move_to(l, t);
                pb.line_to(l, b);
                pb.line_to(r, b);
            }
            Spines::Box => {
                pb.move_to(l, t);
                pb.line_to(l, b);
                pb.line_to(r, b);
                pb.line_to(r, t);
                pb.close();
            }
        }
        let tick_len = (5.0 * s) as f32;
        let pad = (5.0 * s) as f32;
        let mut labels: Vec<(String, f32, f32, HAlign, VAlign)> = Vec::new();
        if let Some(st) = f.x_ticks {
            for v in tick_values(f.x.0, f.x.1, st) {
                let x = snap(f64::from(f.px(DVec2::new(v, 0.0)).0), lw);
                pb.move_to(x, b);
                pb.line_to(x, b + tick_len);
                labels.push((
                    format_tick(v, st),
                    x,
                    b + tick_len + pad,
                    HAlign::Center,
                    VAlign::Top,
                ));
            }
        }
        if let Some(st) = f.y_ticks {
            for v in tick_values(f.y.0, f.y.1, st) {
                let y = snap(f64::from(f.px(DVec2::new(0.0, v)).1), lw);
                pb.move_to(l, y);
                pb.line_to(l - tick_len, y);
                labels.push((
                    format_tick(v, st),
                    l - tick_len - pad,
                    y,
                    HAlign::Right,
                    VAlign::Middle,
                ));
            }
        }
        if let Some(p) = pb.finish() {
            pm.stroke_path(&p, &paint(BLACK), &stroke(lw, LineCap::Square), id, None);
        }
        for (txt, x, y, ha, va) in labels {
            text.draw(pm, &txt, font, x, y, ha, va, TEXT, false);
        }
        let m = text.measure("0", font);
        let line = m.ascent - m.descent;
        let label_font = font * 1.1;
        if !self.x_label.is_empty() {
            let y = if f.x_ticks.is_some() {
                b + tick_len + 2.0 * pad + line
            } else {
                b + pad
            };
            let x = ((f.left + f.right) / 2.0) as f32;
            text.draw(
                pm,
                &self.x_label,
                label_font,
                x,
                y,
                HAlign::Center,
                VAlign::Top,
                TEXT,
                false,
            );
        }
        if !self.y_label.is_empty() {
            let widest = f.y_ticks.map_or(0.0, |st| {
                tick_values(f.y.0, f.y.1, st)
                    .iter()
                    .map(|&v| text.measure(&format_tick(v, st), font).width)
                    .fold(0.0, f32::max)
            });
            let x = if f.y_ticks.is_some() {
                l - tick_len - 2.0 * pad - widest
            } else {
                l - pad
            };
            let y = ((f.top + f.bottom) / 2.0) as f32;
            // Rotated: "Bottom" puts the descent at the anchor, i.e. the text left of x.
            text.draw(
                pm,
                &self.y_label,
                label_font,
                x,
                y,
                HAlign::Center,
                VAlign::Bottom,
                TEXT,
                true,
            );
        }
        if !self.title.is_empty() {
            let x = ((f.left + f.right) / 2.0) as f32;
            let y = f.top as f32 - 2.0 * pad;
            text.draw(
                pm,
                &self.title,
                font * 1.25,
                x,
                y,
                HAlign::Center,
                VAlign::Bottom,
                BLACK,
                false,
            );
        }
    }

    fn draw_legend(&self, pm: &mut Pixmap, text: &mut TextEngine, f: &Frame, font: f32) {
        let entries: Vec<&Series> = self.series.iter().filter(|s| !s.label.is_empty()).collect();
        if entries.is_empty() || self.legend == LegendPos::None {
            return;
        }
        let s = self.scale as f32;
        let pad = 8.0 * s;
        let sample = 28.0 * s;
        let m = text.measure("0", font);
        let row = (m.ascent - m.descent) * 1.35;
        let tw = entries
            .iter()
            .map(|e| text.measure(&e.label, font).width)
            .fold(0.0, f32::max);
        let bw = pad + sample + pad * 0.75 + tw + pad;
        let bh = pad * 0.75 * 2.0 + row * entries.len() as f32;
        let inset = 10.0 * s;
        let (fl, ft, fr, fb) = (f.left as f32, f.top as f32, f.right as f32, f.bottom as f32);
        let corner = |pos: LegendPos| match pos {
            LegendPos::UpperLeft | LegendPos::None | LegendPos::Best => (fl + inset, ft + inset),
            LegendPos::UpperRight => (fr - inset - bw, ft + inset),
            LegendPos::LowerLeft => (fl + inset, fb - inset - bh),
            LegendPos::LowerRight => (fr - inset - bw, fb - inset - bh),
        };
        let pos = if self.legend == LegendPos::Best {
            // Count what the legend box would hide: curve samples, polygon and markers.
            let mut pts: Vec<(f32, f32)> = Vec::new();
            for se in &self.series {
                match &se.curve {
                    Curve::Bezier(segs) => {
                        for b in segs {
                            pts.extend((0..=32).map(|k| f.px(b.eval(f64::from(k) / 32.0))));
                        }
                    }
                    Curve::Polyline(p) => pts.extend(p.iter().map(|&q| f.px(q))),
                }
                pts.extend(se.markers.iter().map(|m| f.px(m.at)));
                for w in se.polygon.windows(2) {
                    pts.extend((0..8).map(|k| f.px(w[0].lerp(w[1], f64::from(k) / 8.0))));
                }
            }
            let grow = 4.0 * s;
            [
                LegendPos::UpperRight,
                LegendPos::UpperLeft,
                LegendPos::LowerLeft,
                LegendPos::LowerRight,
            ]
            .into_iter()
            .min_by_key(|&p| {
                let (x, y) = corner(p);
                pts.iter()
                    .filter(|q| {
                        q.0 >= x - grow
                            && q.0 <= x + bw + grow
                            && q.1 >= y - grow
                            && q.1 <= y + bh + grow
                    })
                    .count()
            })
            .unwrap_or(LegendPos::UpperRight)
        } else {
            self.legend
        };
        let (x0, y0) = corner(pos);
        let (x0, y0) = (x0.round(), y0.round());
        let id = Transform::identity();
        if let Some(r) = Rect::from_xywh(x0, y0, bw.round(), bh.round()) {
            let path = PathBuilder::from_rect(r);
            let mut bgc = self.background;
            bgc[3] = 230;
            pm.fill_path(&path, &paint(bgc), FillRule::Winding, id, None);
            let edge = Rect::from_xywh(x0 + 0.5, y0 + 0.5, bw.round() - 1.0, bh.round() - 1.0)
                .unwrap_or(r);
            pm.stroke_path(
                &PathBuilder::from_rect(edge),
                &paint([0xcc, 0xcc, 0xcc, 255]),
                &stroke(1.0, LineCap::Butt),
                id,
                None,
            );
        }
        for (k, e) in entries.iter().enumerate() {
            let cy = y0 + pad * 0.75 + row * (k as f32 + 0.5);
            let mut pb = PathBuilder::new();
            pb.move_to(x0 + pad, cy);
            pb.line_to(x0 + pad + sample, cy);
            if let Some(p) = pb.finish() {
                pm.stroke_path(
                    &p,
                    &paint(e.color),
                    &stroke(e.width * f64::from(s), LineCap::Butt),
                    id,
                    None,
                );
            }
            if e.markers.iter().any(|m| m.kind == MarkerKind::Key) {
                let r = (e.marker_radius * f64::from(s)) as f32;
                if let Some(c) = PathBuilder::from_circle(x0 + pad + sample / 2.0, cy, r) {
                    pm.fill_path(&c, &paint(e.marker_color), FillRule::Winding, id, None);
                }
            }
            text.draw(
                pm,
                &e.label,
                font,
                x0 + pad + sample + pad * 0.75,
                cy,
                HAlign::Left,
                VAlign::Middle,
                TEXT,
                false,
            );
        }
    }

    fn draw_triad(&self, pm: &mut Pixmap, text: &mut TextEngine, f: &Frame, font: f32) {
        let Some(axes) = self.triad else { return };
        let s = self.scale as f32;
        let len = 34.0 * s;
        let longest = axes.iter().map(|a| a.length()).fold(0.0, f64::max);
        if longest <= 0.0 {
            return;
        }
        let o = (
            f.left as f32 + 14.0 * s + len,
            f.bottom as f32 - 14.0 * s - len,
        );
        let names = ["x", "y", "z"];
        for k in 0..3 {
            let v = axes[k] / longest;
            let tip = (o.0 + len * v.x as f32, o.1 - len * v.y as f32);
            arrow(pm, o, tip, TRIAD[k], 1.5 * s, 7.0 * s);
            let lv = (v.x as f32, -v.y as f32);
            let ln = (lv.0 * lv.0 + lv.1 * lv.1).sqrt().max(1e-6);
            let lp = (tip.0 + 9.0 * s * lv.0 / ln, tip.1 + 9.0 * s * lv.1 / ln);
            text.draw(
                pm,
                names[k],
                font,
                lp.0,
                lp.1,
                HAlign::Center,
                VAlign::Middle,
                TRIAD[k],
                false,
            );
        }
    }
}

/// An arrow from `a` to `b` (pixels) with a filled head of length `head`.
fn arrow(pm: &mut Pixmap, a: (f32, f32), b: (f32, f32), color: Rgba8, width: f32, head: f32) {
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

fn polyline(f: &Frame, pts: &[DVec2]) -> Option<tiny_skia::Path> {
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
fn draw_series(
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
        arrow(
            pm,
            a,
            b,
            super::file::TANGENT_COLOR,
            (1.5 * s) as f32,
            (8.0 * s) as f32,
        );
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
fn to_image(pm: Pixmap, opaque: bool) -> Image {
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
