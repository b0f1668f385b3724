//! The frame around the data: spines, ticks and their labels, axis labels, title, the legend,
//! and the x/y/z triad of projected 3D views.

use glam::DVec2;
use tiny_skia::{FillRule, LineCap, PathBuilder, Pixmap, Rect, Transform};

use super::layout::Frame;
use super::render::{arrow, paint, snap, stroke, BLACK, TEXT, TRIAD};
use super::text::{HAlign, TextEngine, VAlign};
use super::ticks::{format_tick, tick_values};
use super::{Curve, LegendPos, MarkerKind, Plot, Series, Spines};

impl Plot {
    pub(super) fn draw_axes(&self, pm: &mut Pixmap, text: &mut TextEngine, f: &Frame, font: f32) {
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

    pub(super) fn draw_legend(&self, pm: &mut Pixmap, text: &mut TextEngine, f: &Frame, font: f32) {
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

    pub(super) fn draw_triad(&self, pm: &mut Pixmap, text: &mut TextEngine, f: &Frame, font: f32) {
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
