//! Layout: the data window (explicit, or the drawn extent plus margins, widened for equal
//! aspect), the tick steps, and the plot-area insets (explicit, or fitted to the tick labels,
//! axis labels and title in two passes: the y tick labels' width depends on the ticks, which
//! depend on the plot height).

use glam::DVec2;

use super::text::TextEngine;
use super::ticks::{auto_range, format_tick, nice_step, tick_values};
use super::{Curve, Plot, Series, Spines, MAX_SIDE};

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

/// Everything a series draws, for the automatic range.
pub(crate) fn extent(series: &[Series]) -> Option<(DVec2, DVec2)> {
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
}
