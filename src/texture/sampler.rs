//! Texture sampling: wrap modes, nearest / bilinear / trilinear filters, the mip level from UV
//! derivatives, and `KHR_texture_transform`.
//!
//! The rules are OpenGL's (GL 4.6 core, §8.14 "Texture minification" and §8.14.2 "Coordinate
//! wrapping"), which the glTF sampler object names:
//!
//! ```text
//! ρ = max(‖∂uv/∂x ⊙ (w, h)‖, ‖∂uv/∂y ⊙ (w, h)‖)      texels of the base level a pixel spans
//! λ = log2 ρ                                           λ ≤ 0: magnification, else minification
//! nearest:  texel (⌊u·w⌋, ⌊v·h⌋)
//! bilinear: x = u·w − ½, i = ⌊x⌋, a = x − i (same in y): (1−a)(1−b)·t(i,j) + a(1−b)·t(i+1,j)
//!           + (1−a)b·t(i,j+1) + ab·t(i+1,j+1)
//! mip nearest: level d = 0 if λ ≤ ½, else ⌈λ + ½⌉ − 1, clamped to the last level q
//! mip linear:  levels ⌊λ⌋ and ⌊λ⌋ + 1 (each clamped to q), mixed by λ − ⌊λ⌋
//! ```
//!
//! Texel indices are wrapped per axis after the filter picks them: REPEAT `i mod n`,
//! CLAMP_TO_EDGE `clamp(i, 0, n−1)`, MIRRORED_REPEAT `m = i mod 2n; m < n ? m : 2n − 1 − m`.
//! UV `(0, 0)` is the top-left corner of the image, `(1, 1)` the bottom-right (glTF's).
//! Filtering happens on linear values (sRGB textures are decoded per texel first).

use glam::Vec2;

use super::image::Texture;

/// `⌊x⌋`, exactly `f32::floor`, without a call: the baseline x86-64 instruction set has no
/// rounding instruction, so `f32::floor` is a call into libm there (6 % of a textured
/// frame). For `|x| < 2^23` the truncation `t = x as i32` is exact and `⌊x⌋ = t − [t > x]`;
/// the sign is `x`'s (`⌊−0⌋ = −0`, and a negative `x` has a negative floor). Larger
/// magnitudes, infinities and NaN are already their own floor.
#[inline]
pub(crate) fn floor(x: f32) -> f32 {
    if x.abs() < 8_388_608.0 {
        let t = (x as i32) as f32;
        let t = if t > x { t - 1.0 } else { t };
        t.copysign(x)
    } else {
        x
    }
}

/// How texel indices outside the image are mapped back into it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Wrap {
    /// The image tiles the plane (glTF's default).
    #[default]
    Repeat,
    /// The edge texels extend outward.
    ClampToEdge,
    /// The image tiles the plane, every other copy mirrored.
    MirroredRepeat,
}

impl Wrap {
    /// Texel index `i` wrapped into `0 … n−1` (see the module docs).
    #[inline]
    #[must_use]
    pub fn index(self, i: i64, n: u32) -> u32 {
        let n = i64::from(n);
        let k = match self {
            Wrap::Repeat => i.rem_euclid(n),
            Wrap::ClampToEdge => i.clamp(0, n - 1),
            Wrap::MirroredRepeat => {
                let m = i.rem_euclid(2 * n);
                if m < n {
                    m
                } else {
                    2 * n - 1 - m
                }
            }
        };
        k as u32
    }
}

/// Which texels a filter reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Filter {
    /// The one texel the point falls in.
    Nearest,
    /// The 2 × 2 texels around it, weighted bilinearly.
    Linear,
}

/// A glTF sampler: wrap modes and filters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Sampler {
    /// Along `u` (glTF `wrapS`).
    pub wrap_s: Wrap,
    /// Along `v` (glTF `wrapT`).
    pub wrap_t: Wrap,
    /// Filter when a pixel spans at most one texel (glTF `magFilter`).
    pub mag: Filter,
    /// Filter inside a level when minifying (the first half of glTF `minFilter`).
    pub min: Filter,
    /// Between levels when minifying: `None` reads the base level only (`minFilter` NEAREST
    /// or LINEAR); `Some(Nearest)` the nearest level (`*_MIPMAP_NEAREST`); `Some(Linear)`
    /// the two nearest levels mixed (`*_MIPMAP_LINEAR`, trilinear with `min = Linear`).
    pub mip: Option<Filter>,
}

impl Default for Sampler {
    /// glTF leaves undefined filters to the application: flipbook uses bilinear
    /// magnification and trilinear minification (LINEAR, LINEAR_MIPMAP_LINEAR), and REPEAT.
    fn default() -> Sampler {
        Sampler {
            wrap_s: Wrap::Repeat,
            wrap_t: Wrap::Repeat,
            mag: Filter::Linear,
            min: Filter::Linear,
            mip: Some(Filter::Linear),
        }
    }
}

/// `KHR_texture_transform`: `uv' = offset + R(rotation) · (scale ⊙ uv)` with
///
/// ```text
/// u' = ox + cos θ · sx·u + sin θ · sy·v
/// v' = oy − sin θ · sx·u + cos θ · sy·v
/// ```
///
/// the extension's `translation · rotation · scale` (its GLSL listing is column-major; this
/// is the matrix that its examples and the implementations it lists use: θ turns the UVs
/// counter-clockwise as seen with `v` pointing down, i.e. the image clockwise).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UvTransform {
    /// Rows of the 2 × 2 linear part: `u' = m[0]·u + m[1]·v + offset.x`,
    /// `v' = m[2]·u + m[3]·v + offset.y`.
    m: [f32; 4],
    offset: Vec2,
}

impl Default for UvTransform {
    fn default() -> UvTransform {
        UvTransform::IDENTITY
    }
}

impl UvTransform {
    /// `uv' = uv`.
    pub const IDENTITY: UvTransform = UvTransform {
        m: [1.0, 0.0, 0.0, 1.0],
        offset: Vec2::ZERO,
    };

    /// The transform of the extension's `offset`, `rotation` (radians) and `scale`.
    #[must_use]
    pub fn new(offset: [f32; 2], rotation: f32, scale: [f32; 2]) -> UvTransform {
        let (s, c) = rotation.sin_cos();
        UvTransform {
            m: [c * scale[0], s * scale[1], -s * scale[0], c * scale[1]],
            offset: Vec2::from(offset),
        }
    }

    /// Whether this is the identity (no work to do).
    #[must_use]
    pub fn is_identity(&self) -> bool {
        *self == UvTransform::IDENTITY
    }

    /// The transformed coordinate.
    #[inline]
    #[must_use]
    pub fn apply(&self, uv: Vec2) -> Vec2 {
        self.apply_linear(uv) + self.offset
    }

    /// The linear part only: how a UV derivative transforms.
    #[inline]
    #[must_use]
    pub fn apply_linear(&self, d: Vec2) -> Vec2 {
        Vec2::new(
            self.m[0] * d.x + self.m[1] * d.y,
            self.m[2] * d.x + self.m[3] * d.y,
        )
    }
}

impl Wrap {
    /// `c` reduced to one period of the wrap (REPEAT: `[0, 1)`, MIRRORED_REPEAT: `[0, 2)`,
    /// CLAMP_TO_EDGE: `[−1, 2]`), which leaves every texel index it leads to unchanged after
    /// wrapping, and keeps texel coordinates small enough for `f32` and `i32`; NaN reads 0.
    #[inline]
    fn reduce(self, c: f32) -> f32 {
        let r = match self {
            Wrap::Repeat => c - floor(c),
            Wrap::MirroredRepeat => c - 2.0 * floor(c * 0.5),
            Wrap::ClampToEdge => c.clamp(-1.0, 2.0),
        };
        if r.is_finite() {
            r
        } else {
            0.0
        }
    }

    /// [`Wrap::index`] for the small indices of a reduced coordinate: in range, returned as
    /// it is (the common case, no division).
    #[inline]
    fn small_index(self, i: i32, n: u32) -> u32 {
        if (0..n as i32).contains(&i) {
            i as u32
        } else {
            self.index(i64::from(i), n)
        }
    }
}

impl Texture {
    /// `λ = log2 ρ` for the screen-space UV derivatives `∂uv/∂x`, `∂uv/∂y` (per pixel);
    /// see the module docs. `−∞` when both are zero. (Computed as `½ log2 ρ²`: one
    /// logarithm, no square root.)
    #[must_use]
    pub fn lod(&self, duv_dx: Vec2, duv_dy: Vec2) -> f32 {
        let (w, h) = self.size();
        let size = Vec2::new(w as f32, h as f32);
        let rho2 = (duv_dx * size)
            .length_squared()
            .max((duv_dy * size).length_squared());
        0.5 * rho2.log2()
    }

    /// The filtered, linear RGBA value at `uv` for level-of-detail `lambda` (from
    /// [`Texture::lod`]).
    #[must_use]
    pub fn sample(&self, s: &Sampler, uv: Vec2, lambda: f32) -> [f32; 4] {
        // NaN goes to the magnification filter too.
        if lambda.is_nan() || lambda <= 0.0 {
            return self.filter(s, s.mag, 0, uv);
        }
        let q = self.levels.len() - 1;
        match s.mip {
            None => self.filter(s, s.min, 0, uv),
            Some(Filter::Nearest) => {
                let d = if lambda <= 0.5 {
                    0
                } else {
                    ((lambda + 0.5).ceil() - 1.0).min(q as f32) as usize
                };
                self.filter(s, s.min, d, uv)
            }
            Some(Filter::Linear) => {
                let d1 = floor(lambda);
                if d1 >= q as f32 {
                    return self.filter(s, s.min, q, uv);
                }
                let d1 = d1 as usize;
                let f = lambda - d1 as f32;
                let a = self.filter(s, s.min, d1, uv);
                let b = self.filter(s, s.min, d1 + 1, uv);
                std::array::from_fn(|c| a[c] + (b[c] - a[c]) * f)
            }
        }
    }

    /// One level filtered with `filter`.
    #[inline]
    fn filter(&self, s: &Sampler, filter: Filter, level: usize, uv: Vec2) -> [f32; 4] {
        let l = &self.levels[level];
        let (w, h) = (l.width, l.height);
        let x = s.wrap_s.reduce(uv.x) * w as f32;
        let y = s.wrap_t.reduce(uv.y) * h as f32;
        match filter {
            Filter::Nearest => {
                let i = s.wrap_s.small_index(floor(x) as i32, w);
                let j = s.wrap_t.small_index(floor(y) as i32, h);
                self.fetch_in(l, i, j)
            }
            Filter::Linear => {
                let (x, y) = (x - 0.5, y - 0.5);
                let (fx, fy) = (floor(x), floor(y));
                let (a, b) = (x - fx, y - fy);
                let (i0, j0) = (fx as i32, fy as i32);
                let (i0, i1) = (s.wrap_s.small_index(i0, w), s.wrap_s.small_index(i0 + 1, w));
                let (j0, j1) = (s.wrap_t.small_index(j0, h), s.wrap_t.small_index(j0 + 1, h));
                let t00 = self.fetch_in(l, i0, j0);
                let t10 = self.fetch_in(l, i1, j0);
                let t01 = self.fetch_in(l, i0, j1);
                let t11 = self.fetch_in(l, i1, j1);
                std::array::from_fn(|c| {
                    let top = t00[c] + (t10[c] - t00[c]) * a;
                    let bottom = t01[c] + (t11[c] - t01[c]) * a;
                    top + (bottom - top) * b
                })
            }
        }
    }
}

#[cfg(test)]
#[path = "sampler_tests.rs"]
mod tests;
