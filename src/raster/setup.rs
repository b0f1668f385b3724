//! Triangle setup: project to pixels, snap to 1/4096 px, orient, apply the top-left rule,
//! and prepare the screen-space gradients of the barycentrics and of the depth `1/w`.

use super::draw::{Vertex, Viewport};

use crate::limits::MAX_SIDE;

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
