//! Overlays drawn over a finished frame: motion paths.

use glam::{DMat4, DVec3, DVec4};

use crate::output::Image;

/// Draws the world-space polyline `points` over `img`, projected by `view_proj`, as a 2 px
/// line in `color`. Segments are clipped against the near plane (`w ≥ near`) in homogeneous
/// space, so a path that passes behind the camera never wraps around.
pub fn polyline(img: &mut Image, view_proj: &DMat4, near: f64, points: &[DVec3], color: [u8; 3]) {
    let clip: Vec<DVec4> = points.iter().map(|p| *view_proj * p.extend(1.0)).collect();
    let (w, h) = (f64::from(img.width), f64::from(img.height));
    let to_px = |c: DVec4| ((c.x / c.w + 1.0) * 0.5 * w, (1.0 - c.y / c.w) * 0.5 * h);
    for seg in clip.windows(2) {
        let (mut a, mut b) = (seg[0], seg[1]);
        let (da, db) = (a.w - near, b.w - near);
        if da < 0.0 && db < 0.0 {
            continue;
        }
        if da < 0.0 {
            a = b + (a - b) * (db / (db - da));
        } else if db < 0.0 {
            b = a + (b - a) * (da / (da - db));
        }
        line(img, to_px(a), to_px(b), color);
    }
}

/// A 2 px wide DDA line from `a` to `b` (pixel coordinates), clipped to the image.
fn line(img: &mut Image, a: (f64, f64), b: (f64, f64), color: [u8; 3]) {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len = dx.abs().max(dy.abs());
    if !len.is_finite() {
        return;
    }
    // Skip segments far outside the image (a limit on the work, not on correctness: the
    // guard keeps `steps` small).
    let lim = 4.0 * (img.width + img.height) as f64;
    if a.0.abs().max(a.1.abs()).max(b.0.abs()).max(b.1.abs()) > lim {
        return;
    }
    let steps = len.ceil().max(1.0) as usize;
    let steep = dy.abs() > dx.abs();
    for i in 0..=steps {
        let t = i as f64 / steps as f64;
        let (x, y) = (a.0 + dx * t - 0.5, a.1 + dy * t - 0.5);
        let (x, y) = (x.round() as i64, y.round() as i64);
        put(img, x, y, color);
        if steep {
            put(img, x + 1, y, color);
        } else {
            put(img, x, y + 1, color);
        }
    }
}

fn put(img: &mut Image, x: i64, y: i64, color: [u8; 3]) {
    if x < 0 || y < 0 || x >= i64::from(img.width) || y >= i64::from(img.height) {
        return;
    }
    let o = (y as usize * img.width as usize + x as usize) * 3;
    img.pixels[o..o + 3].copy_from_slice(&color);
}
