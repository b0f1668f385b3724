//! Motion paths drawn the way animators read them (as in Blender): an antialiased,
//! depth-tested curve through the positions the object's origin passes, a dot at every
//! frame (so their spacing shows the speed), a larger marker at every key, and optionally the
//! Bezier controls `d_i`, `e_i` joined to their keys.
//!
//! Everything is drawn after the frame is shaded, over its pixels, tested against the scene's
//! depth at each pixel centre (the eye-space depth `w` of the visible surface, `∞` for the
//! background): a path fragment shows where `w_path ≤ w_scene · (1 + 10⁻⁴)`, so a path
//! passes behind objects. Coverage is the exact distance from the pixel centre to the stroke:
//! `α = clamp(half_width + ½ − distance, 0, 1)` for lines, `clamp(radius + ½ − distance, 0, 1)`
//! for discs, blended as `colour·α + pixel·(1 − α)` in 8-bit sRGB values (no gamma, like
//! the shading). Geometry is clipped against the near plane in homogeneous space first.

use glam::{DMat4, DVec2, DVec3, DVec4};

use crate::output::Image;

/// Half the width of the path's curve, in pixels.
pub const PATH_HALF_WIDTH: f64 = 0.75;
/// Radius of the dot at each frame, in pixels.
pub const FRAME_DOT_RADIUS: f64 = 1.6;
/// Radius of the marker at each key, in pixels.
pub const KEY_MARKER_RADIUS: f64 = 3.2;
/// Radius of the marker at each Bezier control (`motion_path = "keys"`), in pixels.
pub const HANDLE_RADIUS: f64 = 2.2;

/// One object's motion path in world space.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PathDrawing {
    /// Dense samples of the path, drawn as a polyline.
    pub curve: Vec<DVec3>,
    /// The position at every frame.
    pub frames: Vec<DVec3>,
    /// The position at every key.
    pub keys: Vec<DVec3>,
    /// `(key, control)` pairs: each Bezier control joined to its key (`motion_path = "keys"`).
    pub handles: Vec<(DVec3, DVec3)>,
    /// The curve's colour; dots are a little darker, key markers white with a dark rim.
    pub color: [u8; 3],
}

/// A point projected to pixels with its eye depth `w`.
#[derive(Debug, Clone, Copy)]
struct Px {
    p: DVec2,
    w: f64,
}

/// Projection from world space to pixels.
struct Projector<'a> {
    view_proj: &'a DMat4,
    near: f64,
    size: DVec2,
}

impl Projector<'_> {
    fn clip(&self, p: DVec3) -> DVec4 {
        *self.view_proj * p.extend(1.0)
    }

    fn to_px(&self, c: DVec4) -> Px {
        Px {
            p: DVec2::new(
                (c.x / c.w + 1.0) * 0.5 * self.size.x,
                (1.0 - c.y / c.w) * 0.5 * self.size.y,
            ),
            w: c.w,
        }
    }

    fn point(&self, p: DVec3) -> Option<Px> {
        let c = self.clip(p);
        (c.w >= self.near).then(|| self.to_px(c))
    }

    /// The segment clipped to `w ≥ near`, in pixels; `None` when wholly behind.
    fn segment(&self, a: DVec3, b: DVec3) -> Option<(Px, Px)> {
        let (mut a, mut b) = (self.clip(a), self.clip(b));
        let (da, db) = (a.w - self.near, b.w - self.near);
        if da < 0.0 && db < 0.0 {
            return None;
        }
        if da < 0.0 {
            a = b + (a - b) * (db / (db - da));
        } else if db < 0.0 {
            b = a + (b - a) * (da / (da - db));
        }
        Some((self.to_px(a), self.to_px(b)))
    }
}

/// A coverage layer: per pixel the strongest visible coverage so far, blended once at the end
/// so that the joints of a polyline are not darkened twice.
struct Layer<'a> {
    depth: &'a [f32],
    width: usize,
    height: usize,
    alpha: Vec<f32>,
}

impl<'a> Layer<'a> {
    fn new(depth: &'a [f32], width: usize, height: usize) -> Self {
        Layer {
            depth,
            width,
            height,
            alpha: vec![0.0; width * height],
        }
    }

    /// Covers the pixels near the segment `a → b` (already in pixels) with a stroke of half
    /// width `hw`. The eye depth along it is interpolated as `1/w`, which is linear on screen.
    fn stroke(&mut self, a: Px, b: Px, hw: f64) {
        let lim = 4.0 * (self.width + self.height) as f64;
        if !(a.p.is_finite() && b.p.is_finite())
            || a.p.abs().max_element().max(b.p.abs().max_element()) > lim
        {
            return;
        }
        let r = hw + 1.0;
        let (lo, hi) = (a.p.min(b.p) - r, a.p.max(b.p) + r);
        let ab = b.p - a.p;
        let len2 = ab.length_squared();
        for py in self.rows(lo.y, hi.y) {
            for px in self.cols(lo.x, hi.x) {
                let c = DVec2::new(px as f64 + 0.5, py as f64 + 0.5);
                let t = if len2 > 0.0 {
                    ((c - a.p).dot(ab) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let d = (a.p + ab * t).distance(c);
                let w = 1.0 / ((1.0 - t) / a.w + t / b.w);
                self.cover(px, py, hw + 0.5 - d, w);
            }
        }
    }

    /// Covers a disc of `radius` pixels around `c` at eye depth `w`.
    fn disc(&mut self, c: Px, radius: f64) {
        let lim = 4.0 * (self.width + self.height) as f64;
        if !c.p.is_finite() || c.p.abs().max_element() > lim {
            return;
        }
        let r = radius + 1.0;
        for py in self.rows(c.p.y - r, c.p.y + r) {
            for px in self.cols(c.p.x - r, c.p.x + r) {
                let d = DVec2::new(px as f64 + 0.5, py as f64 + 0.5).distance(c.p);
                self.cover(px, py, radius + 0.5 - d, c.w);
            }
        }
    }

    fn rows(&self, lo: f64, hi: f64) -> std::ops::Range<usize> {
        let lo = lo.floor().max(0.0) as usize;
        let hi = (hi.ceil().max(0.0) as usize).min(self.height);
        lo.min(hi)..hi
    }

    fn cols(&self, lo: f64, hi: f64) -> std::ops::Range<usize> {
        let lo = lo.floor().max(0.0) as usize;
        let hi = (hi.ceil().max(0.0) as usize).min(self.width);
        lo.min(hi)..hi
    }

    fn cover(&mut self, px: usize, py: usize, alpha: f64, w: f64) {
        let i = py * self.width + px;
        let scene = f64::from(self.depth[i]);
        if alpha > 0.0 && w <= scene * (1.0 + 1e-4) {
            let a = alpha.min(1.0) as f32;
            if a > self.alpha[i] {
                self.alpha[i] = a;
            }
        }
    }

    /// Blends `color` over `img` by the layer's coverage, and clears the layer.
    fn blend(&mut self, img: &mut Image, color: [u8; 3]) {
        let bpp = img.format.bytes_per_pixel();
        for (i, a) in self.alpha.iter_mut().enumerate() {
            if *a > 0.0 {
                let o = i * bpp;
                for (k, &c) in color.iter().enumerate() {
                    let v = f32::from(img.pixels[o + k]) * (1.0 - *a) + f32::from(c) * *a;
                    img.pixels[o + k] = v.round().clamp(0.0, 255.0) as u8;
                }
                *a = 0.0;
            }
        }
    }
}

/// Draws `path` over `img`. `depth` is the scene's eye depth at each pixel centre (row-major,
/// `f32::INFINITY` for the background); `view_proj` maps world space to clip space and
/// `near` is the near plane's `w`.
pub fn draw_path(img: &mut Image, depth: &[f32], view_proj: &DMat4, near: f64, path: &PathDrawing) {
    let (w, h) = (img.width as usize, img.height as usize);
    assert_eq!(depth.len(), w * h, "one depth per pixel");
    let proj = Projector {
        view_proj,
        near,
        size: DVec2::new(w as f64, h as f64),
    };
    let mut layer = Layer::new(depth, w, h);
    let darker = path.color.map(|c| (f32::from(c) * 0.55).round() as u8);

    // Handles under everything else: a thin line from the key to its control, and a disc.
    for &(key, ctl) in &path.handles {
        if let Some((a, b)) = proj.segment(key, ctl) {
            layer.stroke(a, b, PATH_HALF_WIDTH * 0.5);
        }
    }
    layer.blend(img, darker);
    for &(_, ctl) in &path.handles {
        if let Some(c) = proj.point(ctl) {
            layer.disc(c, HANDLE_RADIUS);
        }
    }
    layer.blend(img, darker);

    for seg in path.curve.windows(2) {
        if let Some((a, b)) = proj.segment(seg[0], seg[1]) {
            layer.stroke(a, b, PATH_HALF_WIDTH);
        }
    }
    layer.blend(img, path.color);
    for &p in &path.frames {
        if let Some(c) = proj.point(p) {
            layer.disc(c, FRAME_DOT_RADIUS);
        }
    }
    layer.blend(img, darker);
    // Keys: a dark rim, then white inside.
    for &p in &path.keys {
        if let Some(c) = proj.point(p) {
            layer.disc(c, KEY_MARKER_RADIUS);
        }
    }
    layer.blend(img, [20, 20, 24]);
    for &p in &path.keys {
        if let Some(c) = proj.point(p) {
            layer.disc(c, KEY_MARKER_RADIUS - 1.2);
        }
    }
    layer.blend(img, [255, 255, 255]);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::PixelFormat;

    fn blank(w: u32, h: u32) -> Image {
        Image {
            width: w,
            height: h,
            format: PixelFormat::Rgb8,
            pixels: vec![0; (w * h * 3) as usize],
        }
    }

    /// Looking down −z from the origin, 90° fov, square image.
    fn camera() -> DMat4 {
        DMat4::perspective_rh_gl(std::f64::consts::FRAC_PI_2, 1.0, 0.1, 100.0)
    }

    fn path(z: f64) -> PathDrawing {
        PathDrawing {
            curve: vec![DVec3::new(-0.8, 0.1, z), DVec3::new(0.8, 0.1, z)],
            frames: vec![DVec3::new(0.0, 0.1, z)],
            keys: vec![DVec3::new(-0.8, 0.1, z)],
            handles: vec![],
            color: [200, 100, 0],
        }
    }

    #[test]
    fn coverage_falls_off_with_distance_and_depth_hides() {
        let (w, h) = (64u32, 64u32);
        let far = vec![f32::INFINITY; (w * h) as usize];
        let mut img = blank(w, h);
        draw_path(&mut img, &far, &camera(), 0.1, &path(-2.0));
        // The line y = 0.1 at depth 2 is at pixel row (1 − 0.05)·32 = 30.4: the centres of
        // row 30 (30.5) are 0.1 px away, fully covered; row 28 (28.5, 1.9 px away) is not.
        let at = |img: &Image, x: usize, y: usize| img.pixels[(y * w as usize + x) * 3];
        assert_eq!(at(&img, 40, 30), 200, "on the line");
        assert_eq!(at(&img, 40, 28), 0, "two pixels off");
        let partial = at(&img, 40, 29); // 0.9 px away: α = 0.75 + 0.5 − 0.9 = 0.35
        assert_eq!(partial, (200.0f32 * 0.35).round() as u8);

        // The same path behind a surface at depth 1.5 is hidden where the surface is.
        let mut near: Vec<f32> = far.clone();
        for y in 0..h as usize {
            for x in 36..w as usize {
                near[y * w as usize + x] = 1.5;
            }
        }
        let mut hidden = blank(w, h);
        draw_path(&mut hidden, &near, &camera(), 0.1, &path(-2.0));
        assert_eq!(at(&hidden, 40, 30), 0, "behind the surface");
        assert_eq!(at(&hidden, 26, 30), 200, "beside it");
        // In front of the surface (depth 1) it shows again.
        let mut front = blank(w, h);
        draw_path(&mut front, &near, &camera(), 0.1, &path(-1.0));
        assert!(at(&front, 40, 29) > 0, "in front of the surface");
    }

    #[test]
    fn frame_dots_and_key_markers_have_their_sizes() {
        let (w, h) = (64u32, 64u32);
        let far = vec![f32::INFINITY; (w * h) as usize];
        let mut img = blank(w, h);
        let p = PathDrawing {
            curve: vec![],
            frames: vec![DVec3::new(-0.5, 0.0, -1.0)],
            keys: vec![DVec3::new(0.5, 0.0, -1.0)],
            handles: vec![],
            color: [200, 100, 0],
        };
        draw_path(&mut img, &far, &camera(), 0.1, &p);
        // Count touched pixels in each half: a disc of radius r covers about π(r + ½)².
        let count = |x0: usize, x1: usize| {
            (0..h as usize)
                .flat_map(|y| (x0..x1).map(move |x| (x, y)))
                .filter(|&(x, y)| img.pixels[(y * w as usize + x) * 3 + 1] > 0)
                .count() as f64
        };
        let dot = count(0, 32);
        let key = count(32, 64);
        let area = |r: f64| std::f64::consts::PI * (r + 0.5) * (r + 0.5);
        assert!(
            (dot - area(FRAME_DOT_RADIUS)).abs() < 6.0,
            "dot covers {dot}"
        );
        assert!(
            (key - area(KEY_MARKER_RADIUS)).abs() < 10.0,
            "key covers {key}"
        );
        // The key marker's centre is white.
        assert_eq!(
            img.pixels[(32 * w as usize + 48) * 3..][..3],
            [255, 255, 255]
        );
    }

    #[test]
    fn a_path_through_the_camera_plane_is_clipped_not_wrapped() {
        let (w, h) = (32u32, 32u32);
        let far = vec![f32::INFINITY; (w * h) as usize];
        let mut img = blank(w, h);
        let mut p = path(-1.0);
        p.curve = vec![DVec3::new(0.0, -0.5, -1.0), DVec3::new(0.0, -0.5, 5.0)];
        p.frames.clear();
        p.keys.clear();
        draw_path(&mut img, &far, &camera(), 0.1, &p);
        // The visible part runs from the point ahead down toward the bottom edge, never
        // into the top half.
        let top: usize = (0..16 * w as usize)
            .map(|i| img.pixels[i * 3] as usize)
            .sum();
        assert_eq!(top, 0);
        let bottom: usize = (16 * w as usize..(w * h) as usize)
            .map(|i| img.pixels[i * 3] as usize)
            .sum();
        assert!(bottom > 0);
    }
}
