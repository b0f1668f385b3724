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

use glam::{Vec2, Vec4};

use super::image::Texture;
use super::transform::UvTransform;
use crate::simd::Isa;

/// `⌊x⌋`, exactly `f32::floor`, without a call: the baseline x86-64 instruction set has no
/// rounding instruction, so `f32::floor` is a call into libm there (6 % of a textured
/// frame). For `|x| < 2^23` the truncation `t = x as i32` is exact and `⌊x⌋ = t − [t > x]`;
/// the sign is `x`'s (`⌊−0⌋ = −0`, and a negative `x` has a negative floor). Larger
/// magnitudes, infinities and NaN are already their own floor.
#[inline(always)]
pub(crate) fn floor(x: f32) -> f32 {
    // Both sides are computed and one is selected, so that lane loops vectorise (`as i32`
    // saturates, never traps).
    let t = (x as i32) as f32;
    let t = if t > x { t - 1.0 } else { t };
    let t = t.copysign(x);
    if x.abs() < 8_388_608.0 {
        t
    } else {
        x
    }
}

/// `(⌊x⌋, ⌊x⌋ as i32)` for `|x| < 2^22`, without a conversion: adding `1.5·2^23` rounds
/// `x` to the nearest integer `r` exactly (the sum lies in `[2^23, 2^24)`, whose floats are
/// the integers), and leaves `r` in the sum's low bits; `⌊x⌋ = r − [r > x]`. The float is
/// `f32::floor`'s, except that `−0` gives `+0` (the integer is 0 either way).
#[inline(always)]
pub(crate) fn floor_index(x: f32) -> (f32, i32) {
    let (magic, magic_bits) = floor_index_bits();
    let m = x + magic;
    let r = m - magic;
    let down = r > x;
    let i = (m.to_bits() as i32 - magic_bits) - i32::from(down);
    (if down { r - 1.0 } else { r }, i)
}

/// [`floor_index`]'s `1.5·2^23` and its bits (as `i32`).
#[inline(always)]
pub(crate) const fn floor_index_bits() -> (f32, i32) {
    const MAGIC: f32 = 12_582_912.0;
    (MAGIC, MAGIC.to_bits() as i32)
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

impl Wrap {
    /// `c` reduced to one period of the wrap (REPEAT: `[0, 1)`, MIRRORED_REPEAT: `[0, 2)`,
    /// CLAMP_TO_EDGE: `[−1, 2]`), which leaves every texel index it leads to unchanged after
    /// wrapping, and keeps texel coordinates small enough for `f32` and `i32`; NaN reads 0.
    #[inline(always)]
    #[cfg(test)]
    fn reduce(self, c: f32) -> f32 {
        let mut r = [0.0];
        self.reduce_lanes(&[c], &mut r);
        r[0]
    }

    /// [`Wrap::reduce`] of every lane, in a loop for this mode alone (which vectorises).
    #[inline(always)]
    fn reduce_lanes<const N: usize>(self, c: &[f32; N], r: &mut [f32; N]) {
        match self {
            Wrap::Repeat => {
                for j in 0..N {
                    r[j] = finite_or_zero(c[j] - floor(c[j]));
                }
            }
            Wrap::MirroredRepeat => {
                for j in 0..N {
                    r[j] = finite_or_zero(c[j] - 2.0 * floor(c[j] * 0.5));
                }
            }
            Wrap::ClampToEdge => {
                for j in 0..N {
                    r[j] = finite_or_zero(c[j].clamp(-1.0, 2.0));
                }
            }
        }
    }

    /// [`Wrap::index`] of texel index `i` of a reduced coordinate ([`Wrap::reduce`]) on a
    /// side of `n` texels, branch-free: such an index lies in `[−1, n]` (REPEAT) or
    /// `[−1, 2n]` (MIRRORED_REPEAT), where one period's arithmetic is the whole of it;
    /// CLAMP_TO_EDGE clamps any index.
    #[inline(always)]
    #[cfg(test)]
    pub(crate) fn reduced_index(self, i: i32, n: i32) -> i32 {
        match self {
            Wrap::Repeat => repeat_reduced(i, n),
            Wrap::ClampToEdge => i.clamp(0, n - 1),
            Wrap::MirroredRepeat => mirrored_reduced(i, n),
        }
    }

    /// [`Wrap::reduced_index`] of every lane `i[j]` on a side of `n[j]` texels, in a loop
    /// for this mode alone (which vectorises).
    #[inline(always)]
    fn reduced_lanes<const N: usize>(self, i: &mut [i32; N], n: &[i32; N]) {
        match self {
            Wrap::Repeat => {
                for j in 0..N {
                    i[j] = repeat_reduced(i[j], n[j]);
                }
            }
            Wrap::ClampToEdge => {
                for j in 0..N {
                    i[j] = i[j].max(0).min(n[j] - 1);
                }
            }
            Wrap::MirroredRepeat => {
                for j in 0..N {
                    i[j] = mirrored_reduced(i[j], n[j]);
                }
            }
        }
    }
}

/// `r`, or 0 where it is not finite.
#[inline(always)]
fn finite_or_zero(r: f32) -> f32 {
    if r.is_finite() {
        r
    } else {
        0.0
    }
}

/// REPEAT's index for `i` in `[−1, n]`.
#[inline(always)]
fn repeat_reduced(i: i32, n: i32) -> i32 {
    let i = if i < 0 { i + n } else { i };
    if i >= n {
        i - n
    } else {
        i
    }
}

/// MIRRORED_REPEAT's index for `i` in `[−1, 2n]`.
#[inline(always)]
fn mirrored_reduced(i: i32, n: i32) -> i32 {
    let i = if i < 0 { -1 - i } else { i };
    let i = if i >= 2 * n { i - 2 * n } else { i };
    if i >= n {
        2 * n - 1 - i
    } else {
        i
    }
}

impl Texture {
    /// `λ = log2 ρ` for the screen-space UV derivatives `∂uv/∂x`, `∂uv/∂y` (per pixel);
    /// see the module docs. `−∞` when both are zero. (Computed as `½ log2 ρ²`: one
    /// logarithm, no square root, by `log2`.)
    #[inline]
    #[must_use]
    pub fn lod(&self, duv_dx: Vec2, duv_dy: Vec2) -> f32 {
        let (w, h) = self.size_f32();
        0.5 * log2(rho2(w, h, duv_dx.x, duv_dx.y, duv_dy.x, duv_dy.y))
    }

    /// Width and height of the base level, as floats (exact: sides are at most
    /// [`crate::limits::MAX_SIDE`]).
    #[inline(always)]
    pub(crate) fn size_f32(&self) -> (f32, f32) {
        let l = &self.levels[0];
        (l.width as i32 as f32, l.height as i32 as f32)
    }

    /// The filtered, linear RGBA value at `uv` for level-of-detail `lambda` (from
    /// `Texture::lod`): `Texture::filter_lanes` with one lane.
    #[must_use]
    pub fn sample(&self, s: &Sampler, uv: Vec2, lambda: f32) -> [f32; 4] {
        let mut out = [[0.0f32; 1]; 4];
        self.filter_lanes(s, &[uv.x], &[uv.y], &[lambda], 1, &mut out);
        out.map(|c| c[0])
    }

    /// The first `C` channels of [`Texture::sample`] at the level of detail of
    /// [`Texture::lod`], for the first `count` of `N` shading points side by side:
    /// `out[c][j]` is channel `c` of `sample(s, uv_j, lod(∂uv_j/∂x, ∂uv_j/∂y))`, to the bit.
    /// Lanes past `count` are left as they are. Eight lanes of a texture kept decoded are
    /// filtered by the AVX2 kernel (`simd/texture_avx2.rs`) when `isa` has AVX2 (the tile
    /// loop's AVX2 and AVX-512 instances), the rest by [`Texture::filter_lanes`].
    #[inline(always)]
    pub(crate) fn sample_lanes<I: Isa, const N: usize, const C: usize>(
        &self,
        isa: I,
        s: &Sampler,
        uv: &UvLanes<N>,
        count: usize,
        out: &mut [[f32; N]; C],
    ) {
        #[cfg(target_arch = "x86_64")]
        if let Some(avx2) = isa.avx2().filter(|_| N == 8) {
            // Eight lanes, by the test just above (the conversions cannot fail): the inputs
            // and the outputs seen in place as arrays of eight.
            fn eight<const N: usize>(a: &[f32; N]) -> &[f32; 8] {
                a[..].try_into().unwrap()
            }
            let d = [&uv.dudx, &uv.dvdx, &uv.dudy, &uv.dvdy].map(eight);
            let (o, _) = out.as_flattened_mut().as_chunks_mut::<8>();
            let o: &mut [[f32; 8]; C] = o.try_into().unwrap();
            let lambda = self.lod8(avx2, d, count);
            let done = self.filter8(avx2, s, eight(&uv.u), eight(&uv.v), &lambda, count, o);
            if done {
                return;
            }
            let mut l = [0.0; N];
            l[..].copy_from_slice(&lambda);
            self.filter_lanes(s, &uv.u, &uv.v, &l, count, out);
            return;
        }
        let lambda = self.lod_lanes(uv, count);
        self.filter_lanes(s, &uv.u, &uv.v, &lambda, count, out);
    }

    /// [`Texture::lod`] of the first `count` of `N` lanes' derivatives (0 past them), as one
    /// lane loop (the logarithm is [`log2`], not a call).
    #[inline(always)]
    pub(crate) fn lod_lanes<const N: usize>(&self, uv: &UvLanes<N>, count: usize) -> [f32; N] {
        let (w, h) = self.size_f32();
        let mut lambda = [0.0f32; N];
        for j in 0..N {
            let r = rho2(w, h, uv.dudx[j], uv.dvdx[j], uv.dudy[j], uv.dvdy[j]);
            let l = 0.5 * log2(r);
            lambda[j] = if j < count { l } else { 0.0 };
        }
        lambda
    }

    /// The first `C` channels of the filtered value at `(u_j, v_j)` for level of detail
    /// `λ_j`, for the first `count` of `N` lanes (the module docs' rules; lanes past `count`
    /// are left as they are).
    ///
    /// Every lane reads one level or two, `A` and `B`, and returns `A + (B − A)·f`. The
    /// level choice, the reduced coordinates, the footprints and their wrapped texel
    /// indices are branch-free lane loops the compiler vectorises; the texel reads and the
    /// blends go one lane at a time with the four channels side by side (one load a texel
    /// when the texture keeps its texels decoded).
    #[inline(always)]
    fn filter_lanes<const N: usize, const C: usize>(
        &self,
        s: &Sampler,
        u: &[f32; N],
        v: &[f32; N],
        lambda: &[f32; N],
        count: usize,
        out: &mut [[f32; N]; C],
    ) {
        let count = count.min(N);
        // Per lane: the filter (linear or not), the two levels and their mix.
        let q = self.levels.len() - 1;
        let mut linear = [false; N];
        let mut level = [[0u32; N]; 2];
        let mut mix = [0.0f32; N];
        levels_lanes(s, lambda, q, &mut linear, &mut level, &mut mix);
        // The coordinates reduced to one period of the wrap, once for both levels.
        let mut ru = [0.0f32; N];
        let mut rv = [0.0f32; N];
        s.wrap_s.reduce_lanes(u, &mut ru);
        s.wrap_t.reduce_lanes(v, &mut rv);
        let mut two = false;
        for j in 0..count {
            two |= level[1][j] != level[0][j];
        }
        // Per level (A, B) and lane: the footprint's texels (row-major indices into the
        // level: `i0 + r0`, `i1 + r0`, `i0 + r1`, `i1 + r1`) and its weights.
        let mut texel = [[[0u32; N]; 4]; 2];
        let mut wa = [[0.0f32; N]; 2];
        let mut wb = [[0.0f32; N]; 2];
        for k in 0..1 + usize::from(two) {
            // Sides are at most `MAX_SIDE` = 2^14: exact as `i32` and `f32`.
            let mut size = [[0i32; N]; 2];
            // Per axis: the footprint's first texel index and the one after it.
            let (mut first, mut next) = ([[0i32; N]; 2], [[0i32; N]; 2]);
            for j in 0..N {
                let l = &self.levels[level[k][j] as usize];
                size[0][j] = l.width as i32;
                size[1][j] = l.height as i32;
            }
            for j in 0..N {
                let (w, h) = (size[0][j], size[1][j]);
                // Nearest: texel ⌊x⌋ of x = u·w. Linear: x = u·w − ½, texels ⌊x⌋ and
                // ⌊x⌋ + 1, weight x − ⌊x⌋. (The same in y.) The reduced coordinates lie in
                // [−1, 2], so |x| ≤ 2^15 + ½, in `floor_index`'s range; its `+0` for
                // `x = −0` changes nothing: `x = −0` only when nearest (`u·w − ½` is never
                // −0), weight 0.
                let half = if linear[j] { 0.5 } else { 0.0 };
                let x = ru[j] * w as f32 - half;
                let y = rv[j] * h as f32 - half;
                let ((fx, ix), (fy, iy)) = (floor_index(x), floor_index(y));
                wa[k][j] = if linear[j] { x - fx } else { 0.0 };
                wb[k][j] = if linear[j] { y - fy } else { 0.0 };
                (first[0][j], first[1][j]) = (ix, iy);
                (next[0][j], next[1][j]) = (ix + 1, iy + 1);
            }
            // Wrapped, each axis in a loop of its own wrap mode.
            for (a, wrap) in [s.wrap_s, s.wrap_t].into_iter().enumerate() {
                wrap.reduced_lanes(&mut first[a], &size[a]);
                wrap.reduced_lanes(&mut next[a], &size[a]);
            }
            for j in 0..N {
                let (i0, i1) = (first[0][j], next[0][j]);
                let (r0, r1) = (first[1][j] * size[0][j], next[1][j] * size[0][j]);
                texel[k][0][j] = (i0 + r0) as u32;
                texel[k][1][j] = (i1 + r0) as u32;
                texel[k][2][j] = (i0 + r1) as u32;
                texel[k][3][j] = (i1 + r1) as u32;
            }
        }
        // Per lane, all four channels side by side: the texels of each level, blended, and
        // the mix. A lane whose two levels are one is that level's value `A` (its mix is 0,
        // and `A + (A − A)·0 = A`).
        for j in 0..count {
            let t = &texel;
            let texels =
                |k: usize| [t[k][0][j], t[k][1][j], t[k][2][j], t[k][3][j]].map(|i| i as usize);
            let a = self
                .footprint(level[0][j] as usize, texels(0), linear[j])
                .blend(wa[0][j], wb[0][j]);
            let value = if level[1][j] == level[0][j] {
                a
            } else {
                let b = self
                    .footprint(level[1][j] as usize, texels(1), linear[j])
                    .blend(wa[1][j], wb[1][j]);
                a + (b - a) * mix[j]
            };
            for c in 0..C {
                out[c][j] = value[c];
            }
        }
    }

    /// The texels `texel` (row-major indices) of level `level` that a footprint reads:
    /// all four when `linear`, else the first alone.
    #[inline(always)]
    fn footprint(&self, level: usize, texel: [usize; 4], linear: bool) -> Footprint {
        let (l, decoded) = (&self.levels[level], self.decoded(level));
        let t = |c: usize| self.fetch_texel(decoded, l, texel[c]);
        if linear {
            Footprint::Four([t(0), t(1), t(2), t(3)])
        } else {
            Footprint::One(t(0))
        }
    }

    /// Texel `k` of level `l`, from its pre-decoded texels `decoded` if the texture keeps
    /// them, else decoded now (the same value).
    #[inline(always)]
    fn fetch_texel(&self, decoded: Option<&[Vec4]>, l: &super::image::Level, k: usize) -> Vec4 {
        match decoded {
            Some(d) => d[k],
            None => Vec4::from_array(self.texel_at(l, k)),
        }
    }
}

/// The texels a filter reads in one level.
enum Footprint {
    /// A nearest filter's one texel.
    One(Vec4),
    /// A linear filter's 2 × 2 texels: `(i, j)`, `(i + 1, j)`, `(i, j + 1)`, `(i + 1, j + 1)`.
    Four([Vec4; 4]),
}

impl Footprint {
    /// The bilinear blend with weights `a` (in x) and `b` (in y), channel by channel:
    /// `top + (bottom − top)·b` with `top = t00 + (t10 − t00)·a`,
    /// `bottom = t01 + (t11 − t01)·a`. One texel `t` is itself: the blend of four copies of
    /// it with weights 0 is `t` exactly (texels are finite and not −0).
    #[inline(always)]
    fn blend(self, a: f32, b: f32) -> Vec4 {
        match self {
            Footprint::One(t) => t,
            Footprint::Four(q) => {
                let top = q[0] + (q[1] - q[0]) * a;
                let bottom = q[2] + (q[3] - q[2]) * a;
                top + (bottom - top) * b
            }
        }
    }
}

/// UVs and their screen-space derivatives at `N` shading points, structure of arrays.
#[derive(Debug, Clone, Copy)]
pub(crate) struct UvLanes<const N: usize> {
    /// The coordinate.
    pub(crate) u: [f32; N],
    pub(crate) v: [f32; N],
    /// `∂uv/∂x`.
    pub(crate) dudx: [f32; N],
    pub(crate) dvdx: [f32; N],
    /// `∂uv/∂y`.
    pub(crate) dudy: [f32; N],
    pub(crate) dvdy: [f32; N],
}

impl<const N: usize> UvLanes<N> {
    /// All zero.
    pub(crate) const ZERO: UvLanes<N> = UvLanes {
        u: [0.0; N],
        v: [0.0; N],
        dudx: [0.0; N],
        dvdx: [0.0; N],
        dudy: [0.0; N],
        dvdy: [0.0; N],
    };
}

impl<const N: usize> UvLanes<N> {
    /// Lane `i` set to lane `j` of `a`.
    #[inline(always)]
    pub(crate) fn set_lane<const M: usize>(&mut self, i: usize, a: &UvLanes<M>, j: usize) {
        self.u[i] = a.u[j];
        self.v[i] = a.v[j];
        self.dudx[i] = a.dudx[j];
        self.dvdx[i] = a.dvdx[j];
        self.dudy[i] = a.dudy[j];
        self.dvdy[i] = a.dvdy[j];
    }
}

impl UvTransform {
    /// [`UvTransform::apply`] to the coordinates and [`UvTransform::apply_linear`] to the
    /// derivatives of every lane (the same operations, lane by lane).
    #[inline(always)]
    pub(crate) fn apply_lanes<const N: usize>(&self, a: &UvLanes<N>) -> UvLanes<N> {
        let mut r = UvLanes::ZERO;
        for j in 0..N {
            let uv = self.apply(Vec2::new(a.u[j], a.v[j]));
            let dx = self.apply_linear(Vec2::new(a.dudx[j], a.dvdx[j]));
            let dy = self.apply_linear(Vec2::new(a.dudy[j], a.dvdy[j]));
            (r.u[j], r.v[j]) = (uv.x, uv.y);
            (r.dudx[j], r.dvdx[j]) = (dx.x, dx.y);
            (r.dudy[j], r.dvdy[j]) = (dy.x, dy.y);
        }
        r
    }
}

#[cfg(target_arch = "x86_64")]
#[path = "lod.rs"]
mod lod;
pub(crate) use lod::log2;
#[cfg(test)]
use lod::mip_nearest;
pub(crate) use lod::LOG2_SERIES;
use lod::{levels_lanes, rho2};

#[cfg(test)]
#[path = "sampler_tests.rs"]
mod tests;
