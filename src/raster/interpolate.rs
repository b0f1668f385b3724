//! Interpolation across a set-up triangle: the perspective-correct weights, the attributes
//! and their per-pixel derivatives, and the runs of pixels interpolated side by side for the
//! shading kernel. Each is written once, for one point (`f32`) and for lanes of any
//! instruction set ([`F32s`]).

use std::ops::{Add, Div, Mul, Sub};

use glam::Vec2;

use super::draw::{DrawList, Vertex};
use super::material::{AttributeLanes, Attributes, Material};
use super::setup::Setup;
use super::shade::{Batch, Lanes, Surface};
use crate::simd::{F32s, Isa, LANES};
use crate::texture::UvLanes;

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
    ([q[0] * inv, q[1] * inv, q[2] * inv], inv)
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
