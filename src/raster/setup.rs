//! Triangle setup: project to pixels, snap to 1/4096 px, orient, apply the top-left rule,
//! and prepare the screen-space gradients of the barycentrics and of the depth `1/w`.

use glam::Vec2;

use super::draw::{DrawList, Vertex, Viewport};
use super::material::{AttributeLanes, Attributes, Material};
use std::ops::{Add, Div, Mul, Sub};

use super::shade::{Batch, Lanes, Surface};
use crate::limits::MAX_SIDE;
use crate::simd::{F32s, Isa, LANES};
use crate::texture::UvLanes;

/// Sub-pixel bits of the fixed-point vertex positions: a vertex snaps to 1/4096 px.
pub const SUB_BITS: u32 = 12;
/// One pixel in fixed point.
pub(super) const ONE: i64 = 1 << SUB_BITS;
// With the guard band of the clipper, snapped coordinates stay under 2^17 px, so edge
// functions (products of two differences under 2^30) fit an `i64`.
const _: () = assert!(
    MAX_SIDE <= 16384,
    "the guard band, the i32 vertices and i16 bounds of `Setup`, and i64 edge functions assume it"
);

/// A triangle ready for the tile loop.
///
/// Two cache lines (128 bytes, aligned): the first holds everything the coverage pass
/// reads for each triangle of a tile's bin (vertices, top-left bias, bounding box, depth
/// plane, whether it is alpha-tested), the second what shading reads. A W1 frame stores
/// ≈ 12 k of them, which the band loop reads once per tile they touch.
#[derive(Debug, Clone, Copy)]
#[repr(C, align(64))]
pub(super) struct Setup {
    /// Snapped vertices (1/4096 px), ordered so that `(v1 − v0) × (v2 − v0) > 0` with `y`
    /// growing downward. Within the guard band (`|x|, |y| ≤ 4 w` in clip space) a vertex
    /// lies under 2.5 · 16384 px from the image's top-left corner, ≈ 2^27.3 in 1/4096 px: an
    /// `i32` holds it.
    /// Edge functions are computed from them in `i64`.
    pub(super) x: [i32; 3],
    pub(super) y: [i32; 3],
    /// Pixel bounding box, clamped to the image: `[x0, x1) × [y0, y1)`, read with
    /// [`Setup::bbox`] (a side is at most 16384 px, so `i16` holds it).
    bounds: [i16; 4],
    /// Vertex 0 in pixels: the origin of the depth plane and of the barycentrics.
    pub(super) origin: [f32; 2],
    /// Depth at vertex 0 (larger is nearer: `1/w`, or `2 − d/far` when orthographic, affine
    /// in screen space either way) and its screen-space gradient.
    pub(super) z0: f32,
    pub(super) dz: [f32; 2],
    /// Edge `i` runs from vertex `i+1` to `i+2` (it is opposite vertex `i`); its function
    /// `E_i(p) = (b − a) × (p − a)` is ≥ 0 inside. `bias` is 0 on top and left edges and −1
    /// on the others, so that `E + bias ≥ 0` is the top-left rule.
    pub(super) bias: [i8; 3],
    /// The material's alpha is tested per sample (`MASK`): its cutoff.
    pub(super) cutoff: Option<f32>,
    // Second line: shading.
    /// The screen-space barycentrics `λ1`, `λ2` as `(∂/∂x, ∂/∂y)` from [`Setup::origin`].
    pub(super) l1: [f32; 2],
    pub(super) l2: [f32; 2],
    /// `1/w` at the vertices (the perspective-correct weights; 1 when orthographic).
    pub(super) iw: [f32; 3],
    /// Vertex indices (same order as `x`, `y`), material, and whether the normal flips.
    pub(super) v: [u32; 3],
    pub(super) material: u32,
    pub(super) flip: bool,
    /// The material blends: composited after the opaque pass, not in the visibility buffer.
    pub(super) blend: bool,
    /// The UV sets its material's textures read ([`Material::uv_sets`]), for the
    /// interpolation of only those: a property of the material, set with `cutoff` and
    /// `blend` once a frame, not looked up for every pixel or run.
    pub(super) uv_sets: u8,
}

// Two cache lines, and the coverage pass's fields in the first.
const _: () = assert!(std::mem::size_of::<Setup>() == 128);
const _: () = assert!(std::mem::offset_of!(Setup, l1) == 64);

impl Setup {
    /// The pixel bounding box, clamped to the image: `[x0, y0, x1, y1]`, `[x0, x1) × [y0, y1)`.
    #[inline(always)]
    pub(super) fn bbox(&self) -> [i32; 4] {
        self.bounds.map(i32::from)
    }

    /// The snapped vertices and the top-left bias (see [`Setup::x`], [`Setup::bias`]) in the
    /// `i64` the edge functions are computed in.
    #[inline(always)]
    pub(super) fn fixed(&self) -> ([i64; 3], [i64; 3], [i64; 3]) {
        (
            self.x.map(i64::from),
            self.y.map(i64::from),
            self.bias.map(i64::from),
        )
    }
}

/// A vertex projected to the image and snapped: what [`snap`] reads of each corner.
#[derive(Debug, Clone, Copy)]
pub(super) struct Projected {
    /// Position in 1/4096 px.
    x: i64,
    y: i64,
    /// `1/w`.
    iw: f32,
    /// Depth (see [`Setup::z`]).
    z: f32,
}

impl Projected {
    /// Projects and snaps `v` (inside the clip volume; a vertex outside it gives values no
    /// triangle that [`snap`] sees uses). The same for every triangle sharing the vertex,
    /// so it is computed once per vertex.
    #[inline]
    pub(super) fn new(v: &Vertex, vp: &Viewport) -> Projected {
        let (w, h) = (f64::from(vp.width), f64::from(vp.height));
        // Orthographic depth 2 − d/far lies in (1, 2] for d in [0, far) (an orthographic
        // far plane is finite).
        let far = if vp.far.is_finite() { vp.far } else { 1e30 };
        let c = v.clip;
        let inv = 1.0 / c.w;
        let px = (c.x * inv + 1.0) * 0.5 * w;
        let py = (1.0 - c.y * inv) * 0.5 * h;
        Projected {
            x: (px * ONE as f64).round() as i64,
            y: (py * ONE as f64).round() as i64,
            iw: inv as f32,
            z: if vp.orthographic {
                (2.0 - c.z / far) as f32
            } else {
                inv as f32
            },
        }
    }
}

/// Sets up one triangle from its projected vertices `proj` (all inside the clip volume).
pub(super) fn snap(
    v: [u32; 3],
    proj: &[Projected],
    vp: &Viewport,
    material: u32,
    flip: bool,
) -> Option<Setup> {
    let c = v.map(|k| proj[k as usize]);
    let mut x = c.map(|p| p.x);
    let mut y = c.map(|p| p.y);
    let mut iw = c.map(|p| p.iw);
    let mut z = c.map(|p| p.z);
    let mut v = v;
    let mut area = (x[1] - x[0]) * (y[2] - y[0]) - (y[1] - y[0]) * (x[2] - x[0]);
    // Front faces are counter-clockwise with y up, so clockwise here (y down): swap to make
    // the area positive. Back faces (drawn flipped) already are.
    if !flip {
        x.swap(1, 2);
        y.swap(1, 2);
        iw.swap(1, 2);
        z.swap(1, 2);
        v.swap(1, 2);
        area = -area;
    }
    if area <= 0 {
        // Degenerate, or turned over by snapping: covers no sample consistently.
        return None;
    }
    let mut bias = [0i64; 3];
    for (i, b) in bias.iter_mut().enumerate() {
        let (a, e) = ((i + 1) % 3, (i + 2) % 3);
        let (dx, dy) = (x[e] - x[a], y[e] - y[a]);
        let top_left = dy < 0 || (dy == 0 && dx > 0);
        *b = if top_left { 0 } else { -1 };
    }
    let min_x = *x.iter().min().unwrap();
    let max_x = *x.iter().max().unwrap();
    let min_y = *y.iter().min().unwrap();
    let max_y = *y.iter().max().unwrap();
    let bbox = [
        (min_x >> SUB_BITS).max(0) as i32,
        (min_y >> SUB_BITS).max(0) as i32,
        ((max_x >> SUB_BITS) + 1).min(i64::from(vp.width)) as i32,
        ((max_y >> SUB_BITS) + 1).min(i64::from(vp.height)) as i32,
    ];
    if bbox[0] >= bbox[2] || bbox[1] >= bbox[3] {
        return None;
    }
    let s = 1.0 / ONE as f64;
    let fx = x.map(|v| v as f64 * s);
    let fy = y.map(|v| v as f64 * s);
    let area_f = area as f64 * s * s;
    // λ1 = E_1(p)/area with edge 1 from v2 to v0; λ2 = E_2(p)/area with edge 2 from v0 to v1;
    // both vanish at v0, so relative to v0 they are linear: E(p) = −Δy·(px − x0) + Δx·(py − y0).
    let l1 = [-(fy[0] - fy[2]) / area_f, (fx[0] - fx[2]) / area_f];
    let l2 = [-(fy[1] - fy[0]) / area_f, (fx[1] - fx[0]) / area_f];
    let (d1, d2) = (f64::from(z[1] - z[0]), f64::from(z[2] - z[0]));
    let dz = [l1[0] * d1 + l2[0] * d2, l1[1] * d1 + l2[1] * d2];
    // In the guard band (see `Setup::x`); a side of at most 16384 px (`MAX_SIDE`).
    debug_assert!(x.iter().chain(&y).all(|&c| i32::try_from(c).is_ok()));
    Some(Setup {
        x: x.map(|c| c as i32),
        y: y.map(|c| c as i32),
        bias: bias.map(|b| b as i8),
        bounds: bbox.map(|b| b as i16),
        origin: [fx[0] as f32, fy[0] as f32],
        l1: l1.map(|v| v as f32),
        l2: l2.map(|v| v as f32),
        iw,
        z0: z[0],
        dz: dz.map(|v| v as f32),
        v,
        material,
        flip,
        cutoff: None,
        blend: false,
        uv_sets: 0,
    })
}

/// Perspective-correct barycentric weights of pixel position `(x, y)`:
/// `μ_i = (λ_i / w_i) / Σ_j (λ_j / w_j)` with `λ` the screen-space barycentrics.
#[cfg(test)]
pub(super) fn perspective_weights(s: &Setup, x: f32, y: f32) -> [f32; 3] {
    perspective_at(s, x, y).0
}

/// [`perspective_weights`] and the `1/Q = 1/Σ_j (λ_j / w_j)` they divide by (which the
/// attributes' derivatives need too), at `(dx, dy)` from the setup's origin, for one point
/// (`T = f32`) or a lane of each (`splat` makes a `T` of a number).
#[inline(always)]
fn perspective<T>(s: &Setup, dx: T, dy: f32, splat: impl Fn(f32) -> T) -> ([T; 3], T)
where
    T: Copy + Add<Output = T> + Sub<Output = T> + Mul<Output = T> + Div<Output = T>,
{
    let l1 = splat(s.l1[0]) * dx + splat(s.l1[1] * dy);
    let l2 = splat(s.l2[0]) * dx + splat(s.l2[1] * dy);
    let l0 = splat(1.0) - l1 - l2;
    let q = [
        l0 * splat(s.iw[0]),
        l1 * splat(s.iw[1]),
        l2 * splat(s.iw[2]),
    ];
    let inv = splat(1.0) / (q[0] + q[1] + q[2]);
    (q.map(|q| q * inv), inv)
}

/// [`perspective`] at pixel position `(x, y)`.
#[inline]
fn perspective_at(s: &Setup, x: f32, y: f32) -> ([f32; 3], f32) {
    perspective(s, x - s.origin[0], y - s.origin[1], |x| x)
}

impl Setup {
    /// The surface of this triangle at pixel position `(x, y)`, with perspective-correct
    /// attributes `attribute = Σ μ_i a_i` (see [`perspective_weights`]); the normal is
    /// flipped on a back face that is drawn. A material that reads UVs or colours gets them
    /// with their per-pixel derivatives ([`AttributeTerms`]) and its textures sampled.
    #[inline(always)]
    pub(super) fn surface(&self, x: f32, y: f32, draw: &DrawList) -> Surface {
        let m = &draw.materials[self.material as usize];
        let (mu, inv_q) = perspective_at(self, x, y);
        let vs = self.v.map(|k| &draw.vertices[k as usize]);
        let (position, normal) = self.position_normal(vs, mu);
        if !m.reads_attributes() {
            return Surface::flat(position, normal, m);
        }
        let a = AttributeTerms::new(self, vs).at(mu, inv_q);
        let (base, emit) = m.base_and_emit(&a, &draw.textures);
        Surface::new(position, normal, m, base.truncate(), base.w, emit)
    }

    /// The world position and normal (flipped on a back face) at weights `mu`.
    #[inline(always)]
    fn position_normal(&self, vs: [&Vertex; 3], mu: [f32; 3]) -> (glam::Vec3, glam::Vec3) {
        let position = vs[0].world * mu[0] + vs[1].world * mu[1] + vs[2].world * mu[2];
        let mut normal = vs[0].normal * mu[0] + vs[1].normal * mu[1] + vs[2].normal * mu[2];
        if self.flip {
            normal = -normal;
        }
        (position, normal)
    }

    /// Queues [`Setup::surface`] of this triangle (number `id`) at `(x, y)` in `batch`,
    /// to add `weight` times its colour to pixel `target`: the same bits, with a textured
    /// material's textures sampled at the flush, side by side with the batch's other lanes
    /// ([`Batch::push_textured`]), from the attributes of only the UV sets it reads, and
    /// the triangle's attribute terms from `terms`.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn queue(
        &self,
        id: u32,
        x: f32,
        y: f32,
        draw: &DrawList,
        terms: &mut TermsCache,
        batch: &mut Batch,
        target: usize,
        weight: f32,
    ) {
        let m = &draw.materials[self.material as usize];
        let (mu, inv_q) = perspective_at(self, x, y);
        let vs = self.v.map(|k| &draw.vertices[k as usize]);
        let (position, normal) = self.position_normal(vs, mu);
        if !m.reads_attributes() {
            batch.push(&Surface::flat(position, normal, m), target, weight);
            return;
        }
        let sets = self.uv_sets;
        let a =
            terms
                .get(id, self, vs)
                .lanes::<1>(&mu.map(|m| [m]), &[inv_q], sets, m.vertex_color);
        batch.push_textured(position, normal, m, self.material, &a, sets, target, weight);
    }

    /// Whether the alpha test of a `MASK` material passes at sample position `(x, y)`:
    /// `alpha ≥ cutoff` (true for other materials).
    #[inline]
    pub(super) fn alpha_passes(&self, x: f32, y: f32, draw: &DrawList) -> bool {
        let Some(cutoff) = self.cutoff else {
            return true;
        };
        let m: &Material = &draw.materials[self.material as usize];
        let (mu, inv_q) = perspective_at(self, x, y);
        let vs = self.v.map(|k| &draw.vertices[k as usize]);
        let alpha = if m.reads_attributes() {
            m.alpha_at(&AttributeTerms::new(self, vs).at(mu, inv_q), &draw.textures)
        } else {
            m.alpha
        };
        alpha >= cutoff
    }
}

/// What the attributes of one triangle need beyond the weights of a point: its vertices'
/// UVs and colours, and the terms of their derivatives that do not depend on the point.
///
/// With `q_i = λ_i / w_i` (the screen-space barycentrics `λ_i` are affine in `x`, `y`),
/// `Q = Σ q_i` and `a = Σ q_i a_i / Q = Σ μ_i a_i`, the quotient rule gives, exactly at the
/// point,
///
/// ```text
/// ∂a/∂x = (Σ ∂q_i/∂x · a_i − a · ∂Q/∂x) / Q,   ∂q_i/∂x = ∂λ_i/∂x / w_i
/// ```
///
/// (and the same in `y`): the derivatives of a perspective-correct attribute, per pixel.
/// `Σ ∂q_i/∂x · a_i` and `∂Q/∂x` are the same all over the triangle.
#[derive(Clone, Copy)]
struct AttributeTerms {
    uv: [[Vec2; 3]; 2],
    color: [glam::Vec4; 3],
    /// `Σ ∂q_i/∂x · uv_i` and `Σ ∂q_i/∂y · uv_i` per UV set.
    sx: [Vec2; 2],
    sy: [Vec2; 2],
    /// `∂Q/∂x`, `∂Q/∂y`.
    qx: f32,
    qy: f32,
}

impl AttributeTerms {
    const ZERO: AttributeTerms = AttributeTerms {
        uv: [[Vec2::ZERO; 3]; 2],
        color: [glam::Vec4::ZERO; 3],
        sx: [Vec2::ZERO; 2],
        sy: [Vec2::ZERO; 2],
        qx: 0.0,
        qy: 0.0,
    };

    #[inline(always)]
    fn new(s: &Setup, vs: [&Vertex; 3]) -> AttributeTerms {
        let gx = [
            -(s.l1[0] + s.l2[0]) * s.iw[0],
            s.l1[0] * s.iw[1],
            s.l2[0] * s.iw[2],
        ];
        let gy = [
            -(s.l1[1] + s.l2[1]) * s.iw[0],
            s.l1[1] * s.iw[1],
            s.l2[1] * s.iw[2],
        ];
        let uv = [0, 1].map(|k| vs.map(|v| v.uv[k]));
        AttributeTerms {
            uv,
            color: vs.map(|v| v.color),
            sx: uv.map(|t| t[0] * gx[0] + t[1] * gx[1] + t[2] * gx[2]),
            sy: uv.map(|t| t[0] * gy[0] + t[1] * gy[1] + t[2] * gy[2]),
            qx: gx[0] + gx[1] + gx[2],
            qy: gy[0] + gy[1] + gy[2],
        }
    }

    /// The attributes at a point with weights `mu` and `inv_q = 1/Q`.
    #[inline(always)]
    fn at(&self, mu: [f32; 3], inv_q: f32) -> Attributes {
        let mut uv = [Vec2::ZERO; 2];
        let mut duv_dx = [Vec2::ZERO; 2];
        let mut duv_dy = [Vec2::ZERO; 2];
        for k in 0..2 {
            let t = self.uv[k];
            let a = t[0] * mu[0] + t[1] * mu[1] + t[2] * mu[2];
            uv[k] = a;
            duv_dx[k] = (self.sx[k] - a * self.qx) * inv_q;
            duv_dy[k] = (self.sy[k] - a * self.qy) * inv_q;
        }
        let c = self.color;
        Attributes {
            uv,
            duv_dx,
            duv_dy,
            color: c[0] * mu[0] + c[1] * mu[1] + c[2] * mu[2],
        }
    }

    /// [`AttributeTerms::at`] for `N` points side by side, for the UV sets in `sets` (bit
    /// `k` for set `k`) and the colour when `color`: the same operations lane by lane.
    #[inline(always)]
    fn lanes<const N: usize>(
        &self,
        mu: &[[f32; N]; 3],
        inv_q: &[f32; N],
        sets: u8,
        color: bool,
    ) -> AttributeLanes<N> {
        let mut out = AttributeLanes {
            uv: [UvLanes::ZERO; 2],
            color: [[0.0; N]; 4],
        };
        for k in 0..2 {
            if sets & (1 << k) == 0 {
                continue;
            }
            let (t, o) = (self.uv[k], &mut out.uv[k]);
            for j in 0..N {
                let u = t[0].x * mu[0][j] + t[1].x * mu[1][j] + t[2].x * mu[2][j];
                let v = t[0].y * mu[0][j] + t[1].y * mu[1][j] + t[2].y * mu[2][j];
                o.u[j] = u;
                o.v[j] = v;
                o.dudx[j] = (self.sx[k].x - u * self.qx) * inv_q[j];
                o.dvdx[j] = (self.sx[k].y - v * self.qx) * inv_q[j];
                o.dudy[j] = (self.sy[k].x - u * self.qy) * inv_q[j];
                o.dvdy[j] = (self.sy[k].y - v * self.qy) * inv_q[j];
            }
        }
        if color {
            for c in 0..4 {
                let v = self.color.map(|v| v[c]);
                for j in 0..N {
                    out.color[c][j] = v[0] * mu[0][j] + v[1] * mu[1][j] + v[2] * mu[2][j];
                }
            }
        }
        out
    }
}

/// The attribute terms of the last triangles whose edge pixels were queued, by triangle
/// number (direct-mapped: an edge pixel is mostly shared by the same two or three
/// triangles as the pixels next to it).
pub(super) struct TermsCache {
    id: [u32; TERMS_CACHED],
    terms: [AttributeTerms; TERMS_CACHED],
}

/// Entries of a [`TermsCache`] (a power of two).
const TERMS_CACHED: usize = 4;

impl TermsCache {
    /// Empty.
    pub(super) fn new() -> TermsCache {
        TermsCache {
            id: [u32::MAX; TERMS_CACHED],
            terms: [AttributeTerms::ZERO; TERMS_CACHED],
        }
    }

    /// The terms of triangle `id` (setup `s`, vertices `vs`): [`AttributeTerms::new`],
    /// computed unless they are cached.
    #[inline(always)]
    fn get(&mut self, id: u32, s: &Setup, vs: [&Vertex; 3]) -> &AttributeTerms {
        let k = id as usize & (TERMS_CACHED - 1);
        if self.id[k] != id {
            self.id[k] = id;
            self.terms[k] = AttributeTerms::new(s, vs);
        }
        &self.terms[k]
    }
}

/// `(v₀·μ₀ + v₁·μ₁ + v₂·μ₂)·f` per lane: one channel of a vertex attribute interpolated
/// with the weights `mu`, in the operation order of [`Setup::surface`] (`f` is 1 or −1,
/// exact).
#[inline(always)]
fn weigh<V: F32s>(t: V::Token, v: [f32; 3], mu: &[V; 3], f: f32) -> V {
    let s = |x| V::splat(t, x);
    (s(v[0]) * mu[0] + s(v[1]) * mu[1] + s(v[2]) * mu[2]) * s(f)
}

/// The perspective weights `μ_k` and `1/Q` of a run's pixel centres `(x0 + j + ½, y)`:
/// [`perspective`] lane by lane (the row terms `l·dy`, the same in every lane, computed
/// once: the same values).
#[inline(always)]
pub(super) fn weights<V: F32s>(t: V::Token, s: &Setup, x0: f32, y: f32) -> ([V; 3], V) {
    let dx = V::splat(t, x0) + V::iota(t) + V::splat(t, 0.5) - V::splat(t, s.origin[0]);
    perspective(s, dx, y - s.origin[1], |x| V::splat(t, x))
}

/// A run's world positions and normals from its corners' with the weights `mu`
/// ([`weigh`]), into `out`. The normal is multiplied by `flip` (±1: negation is exact, the
/// bits of `−n`).
#[inline(always)]
fn interpolate<V: F32s>(
    t: V::Token,
    world: &[glam::Vec3; 3],
    normal: &[glam::Vec3; 3],
    flip: f32,
    mu: &[V; 3],
    out: &mut Lanes,
) {
    for c in 0..3 {
        weigh(t, world.map(|v| v[c]), mu, 1.0).scatter(|_, l| out.p[c] = l);
        weigh(t, normal.map(|v| v[c]), mu, flip).scatter(|_, l| out.nrm[c] = l);
    }
}

/// Pixels of a run in [`Corners::lanes`]: one triangle's pixels interpolated side by side,
/// one a shading lane.
pub(super) const RUN: usize = LANES;

/// The shading inputs of one triangle, fetched once for the runs of pixels that it covers
/// (its material and its vertices' world positions and normals, in [`Setup::v`] order),
/// and [`SLOTS`] slots of lanes, each holding a run being shaded (runs are shaded four at
/// a time, and consecutive runs are often of one triangle, which is then loaded once). A
/// slot keeps its material's terms (and a flat material's colours) between runs of
/// triangles of the same material.
#[derive(Clone, Copy)]
pub(super) struct Corners {
    id: u32,
    material: u32,
    world: [glam::Vec3; 3],
    normal: [glam::Vec3; 3],
    /// The loaded triangle's attribute terms, when its material reads attributes.
    attributes: Option<AttributeTerms>,
    slots: [Slot; SLOTS],
}

/// Slots of [`Corners`]: the runs shaded together ([`super::shade::shade_lanes4`]).
pub(super) const SLOTS: usize = 4;

/// A slot of [`Corners`]: the lanes of a run, the material whose terms they hold in every
/// lane, and whether its flat colours are there too.
#[derive(Clone, Copy)]
struct Slot {
    terms: u32,
    flat: bool,
    lanes: Lanes,
}

impl Corners {
    /// No triangle loaded yet.
    pub(super) fn new() -> Corners {
        let slot = Slot {
            terms: u32::MAX,
            flat: false,
            lanes: Lanes::new(),
        };
        Corners {
            id: u32::MAX,
            material: u32::MAX,
            world: [glam::Vec3::ZERO; 3],
            normal: [glam::Vec3::ZERO; 3],
            attributes: None,
            slots: [slot; SLOTS],
        }
    }

    /// The lanes of the run last interpolated into slot `slot` by [`Corners::lanes`].
    #[inline(always)]
    pub(super) fn shaded(&self, slot: usize) -> &Lanes {
        &self.slots[slot].lanes
    }

    /// Loads triangle `id` (setup `s`) unless it is the one already loaded. (Inlined: the
    /// call was 2 % of a W1 frame.)
    #[inline(always)]
    pub(super) fn load(&mut self, id: u32, s: &Setup, draw: &DrawList) {
        if self.id != id {
            self.id = id;
            self.material = s.material;
            let vs = s.v.map(|k| &draw.vertices[k as usize]);
            self.world = vs.map(|v| v.world);
            self.normal = vs.map(|v| v.normal);
            let m = &draw.materials[s.material as usize];
            self.attributes = m.reads_attributes().then(|| AttributeTerms::new(s, vs));
        }
    }

    /// The surfaces of the loaded triangle `s` at the pixel centres `(px + j + ½, py + ½)`,
    /// `j < count ≤ RUN`, as lanes: the same IEEE operations, in the same order, as
    /// [`Setup::surface`] per pixel (so the same bits), computed lane by lane in arrays the
    /// compiler vectorises. A material that reads attributes gets the UV sets it uses, their
    /// derivatives and its colour as lanes ([`AttributeTerms::lanes`], the triangle's terms
    /// computed once when it is loaded), and its textures sampled lane by lane
    /// ([`Material::base_and_emit_lanes`]): again the bits of [`Setup::surface`].
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn lanes<I: Isa>(
        &mut self,
        isa: I,
        slot: usize,
        s: &Setup,
        px: i32,
        py: i32,
        count: usize,
        draw: &DrawList,
    ) -> &Lanes {
        let slot = &mut self.slots[slot];
        let out = &mut slot.lanes;
        let y = py as f32 + 0.5;
        // `(px + j) as f32`, exactly (both are integers below 2^24), without a conversion
        // per lane.
        let x0 = px as f32;
        let flip = if s.flip { -1.0 } else { 1.0 };
        let t = isa.f8();
        let (mu, inv_q) = weights::<I::F8>(t, s, x0, y);
        interpolate(t, &self.world, &self.normal, flip, &mu, out);
        let m = &draw.materials[self.material as usize];
        if slot.terms != self.material {
            slot.terms = self.material;
            slot.flat = false;
            out.set_terms(m);
        }
        if let Some(t) = &self.attributes {
            slot.flat = false;
            let mut weights = ([[0.0; RUN]; 3], [0.0; RUN]);
            for k in 0..3 {
                mu[k].scatter(|_, l| weights.0[k] = l);
            }
            inv_q.scatter(|_, l| weights.1 = l);
            let a = t.lanes(&weights.0, &weights.1, s.uv_sets, m.vertex_color);
            m.base_and_emit_lanes(
                isa,
                &a,
                &draw.textures,
                count,
                &mut out.albedo,
                &mut out.emit,
            );
        } else if !slot.flat {
            slot.flat = true;
            for c in 0..3 {
                out.albedo[c] = [m.color[c]; RUN];
                out.emit[c] = [m.emissive[c]; RUN];
            }
        }
        &slot.lanes
    }
}
