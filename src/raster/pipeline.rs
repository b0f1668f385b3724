//! The rasterizer core: clip-space triangles in, an RGB image out.
//!
//! # Design
//!
//! ```text
//! vertices (clip space, world position, normal)
//!   → clip against near/far and a guard band, in homogeneous space (Sutherland–Hodgman)
//!   → cull back faces (sign of the homogeneous determinant), snap to 1/4096 px (i64)
//!   → bin into 32×32-pixel tiles
//!   → per tile: half-space edge functions per sample with a top-left fill rule,
//!     depth test on 1/w, store (depth, triangle id) per sample — a visibility buffer
//!   → per pixel: shade each distinct visible triangle once (at the pixel centre when it
//!     covers every sample, else at the centroid of its samples), average in 0–1, round.
//! ```
//!
//! The simpler design — shade every covered sample as it is rasterized, into a full-frame
//! colour buffer of `width × height × samples` — shades hidden surfaces (overdraw) and, at
//! 4 samples a pixel, four times per pixel; it streams a 44 MB colour buffer through memory
//! for a 1280×720 frame. The visibility buffer shades each visible triangle once per pixel
//! (what GL's MSAA does, "per pixel" in the spec's words) and keeps a tile's buffers
//! (32 × 32 × samples × 8 bytes) in the L1/L2 cache. At one sample a pixel both designs give
//! the same image: the sample, and the shading point, is the pixel centre.
//!
//! Depth is `1/w` (`1/distance` along the view axis), which is affine in screen space and
//! keeps its precision far away (larger is nearer); geometry beyond `far` is clipped.

// Lane, sample and edge loops index several arrays in step; iterators would hide that.
#![allow(clippy::needless_range_loop)]

use glam::{DVec4, Vec3};

use rayon::prelude::*;

use crate::output::{Image, PixelFormat};

/// Sub-pixel bits of the fixed-point vertex positions: a vertex snaps to 1/4096 px.
pub const SUB_BITS: u32 = 12;
const ONE: i64 = 1 << SUB_BITS;
/// Tile side in pixels.
pub const TILE: usize = 32;
/// Side of the blocks inside a tile that are skipped or accepted whole.
const BLOCK: i32 = 8;
/// Most samples a pixel.
pub const MAX_SAMPLES: usize = 16;
// The largest image side (crate::output::MAX_SIDE). With the guard band below, snapped
// coordinates stay under 2^17 px, so edge functions (products of two differences under
// 2^30) fit an `i64`.
pub use crate::output::MAX_SIDE;
const _: () = assert!(
    MAX_SIDE <= 16384,
    "the guard band and i64 edge functions assume it"
);
/// Clip planes `|x| ≤ GUARD·w`, `|y| ≤ GUARD·w`: triangles reaching past the image by more
/// than 1.5 image widths are clipped; the rest is rasterized as it is (bounding boxes are
/// clamped to the image).
const GUARD: f64 = 4.0;
/// The id of a sample no triangle covers.
pub const BACKGROUND: u32 = u32::MAX;

/// A vertex after the vertex stage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vertex {
    /// Clip-space position (OpenGL convention; `w` is the distance in front of the eye).
    /// With an orthographic [`Viewport`], `(x, y)` is already in NDC, `w = 1` and `z` is the
    /// distance in front of the eye.
    pub clip: DVec4,
    /// World-space position, for the view vector.
    pub world: Vec3,
    /// World-space normal (need not be unit length; it is renormalised after interpolation).
    pub normal: Vec3,
}

/// How a triangle is shaded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Albedo, 0–1.
    pub color: Vec3,
    pub ks: f32,
    pub shininess: f32,
    /// Write `color` unchanged.
    pub unlit: bool,
}

/// A triangle of a draw list: vertex indices (counter-clockwise seen from its front),
/// its material, and whether back faces are culled (closed meshes) or drawn with the normal
/// flipped (open meshes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Triangle {
    pub v: [u32; 3],
    pub material: u32,
    pub cull_back: bool,
}

/// Everything one frame draws.
#[derive(Debug, Clone, Default)]
pub struct DrawList {
    pub vertices: Vec<Vertex>,
    pub triangles: Vec<Triangle>,
    pub materials: Vec<Material>,
}

/// Lights, eye and background of a frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Shading {
    /// Eye position in world space.
    pub eye: Vec3,
    /// `albedo · ambient`.
    pub ambient: f32,
    /// Directional lights: (`L`, the unit direction toward the light; colour).
    pub lights: Vec<(Vec3, Vec3)>,
    pub background: Vec3,
}

/// Image size, samples and clip distances of a frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Viewport {
    pub width: u32,
    pub height: u32,
    pub near: f64,
    /// May be infinite.
    pub far: f64,
    /// Orthographic projection: vertices carry their eye distance in `clip.z` (and `w = 1`),
    /// depth is affine in it and attributes interpolate affinely in screen space.
    pub orthographic: bool,
    pub pattern: SamplePattern,
}

/// Sample positions inside a pixel.
///
/// - 1 sample: the pixel centre `(0.5, 0.5)`, exactly the spec's ray.
/// - 2, 4, 8: the standard MSAA patterns that GL drivers (llvmpipe included) and Vulkan use,
///   given there in GL's window coordinates (`y` up) and therefore mirrored here (`y` down),
///   so that a frame matches a GL render read back and flipped. 4 is the rotated grid
///   `(3/8, 7/8) (7/8, 5/8) (1/8, 3/8) (5/8, 1/8)`.
/// - any other count up to 16: an n-rooks pattern `x_i = (i + ½)/n`, `y_i = ((i·p) mod n + ½)/n`
///   with `p` the integer coprime to `n` nearest `0.618·n` (one sample in every row and column).
///
/// Every pattern is centred on the pixel centre, so a fully covered pixel is shaded there.
#[derive(Debug, Clone, PartialEq)]
pub struct SamplePattern {
    /// Offsets from the pixel's top-left corner in 1/4096 px.
    fixed: Vec<(i64, i64)>,
}

impl SamplePattern {
    /// The pattern for `n` samples; `None` unless `1 ≤ n ≤ 16`.
    #[must_use]
    pub fn new(n: u32) -> Option<SamplePattern> {
        // Offsets from the centre in 1/16 px.
        const D2: [(i64, i64); 2] = [(4, -4), (-4, 4)];
        const D4: [(i64, i64); 4] = [(-2, 6), (6, 2), (-6, -2), (2, -6)];
        const D8: [(i64, i64); 8] = [
            (1, 3),
            (-1, -3),
            (5, -1),
            (-3, 5),
            (-5, -5),
            (-7, 1),
            (3, -7),
            (7, 7),
        ];
        let from16 = |o: &[(i64, i64)]| {
            o.iter()
                .map(|&(x, y)| ((8 + x) * ONE / 16, (8 + y) * ONE / 16))
                .collect::<Vec<_>>()
        };
        let fixed = match n {
            1 => vec![(ONE / 2, ONE / 2)],
            2 => from16(&D2),
            4 => from16(&D4),
            8 => from16(&D8),
            3 | 5..=7 | 9..=16 => {
                let n = i64::from(n);
                let gcd = |mut a: i64, mut b: i64| {
                    while b != 0 {
                        (a, b) = (b, a % b);
                    }
                    a
                };
                let target = (0.618 * n as f64).round() as i64;
                let p = (0..n)
                    .flat_map(|d| [target - d, target + d])
                    .find(|&p| p > 0 && p < n && gcd(p, n) == 1)
                    .unwrap_or(1);
                (0..n)
                    .map(|i| {
                        let x = ((2 * i + 1) * ONE) / (2 * n);
                        let y = ((2 * ((i * p) % n) + 1) * ONE) / (2 * n);
                        (x, y)
                    })
                    .collect()
            }
            _ => return None,
        };
        Some(SamplePattern { fixed })
    }

    /// Samples a pixel.
    #[must_use]
    pub fn len(&self) -> usize {
        self.fixed.len()
    }

    /// Never true: a pattern has at least one sample.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.fixed.is_empty()
    }

    /// Sample `i`'s position inside the pixel, in pixels from its top-left corner.
    #[must_use]
    pub fn offset(&self, i: usize) -> (f32, f32) {
        let (x, y) = self.fixed[i];
        (x as f32 / ONE as f32, y as f32 / ONE as f32)
    }
}

/// A triangle ready for the tile loop.
#[derive(Debug, Clone, Copy)]
struct Setup {
    /// Snapped vertices (1/4096 px), ordered so that `(v1 − v0) × (v2 − v0) > 0` with `y`
    /// growing downward.
    x: [i64; 3],
    y: [i64; 3],
    /// Edge `i` runs from vertex `i+1` to `i+2` (it is opposite vertex `i`); its function
    /// `E_i(p) = (b − a) × (p − a)` is ≥ 0 inside. `bias` is 0 on top and left edges and −1
    /// on the others, so that `E + bias ≥ 0` is the top-left rule.
    bias: [i64; 3],
    /// Pixel bounding box, clamped to the image: `[x0, x1) × [y0, y1)`.
    bbox: [i32; 4],
    /// Vertex 0 in pixels, and the screen-space barycentrics `λ1`, `λ2` as
    /// `(∂/∂x, ∂/∂y)` from it.
    origin: [f32; 2],
    l1: [f32; 2],
    l2: [f32; 2],
    /// `1/w` at the vertices (the perspective-correct weights; 1 when orthographic).
    iw: [f32; 3],
    /// Depth at the vertices (larger is nearer: `1/w`, or `2 − d/far` when orthographic,
    /// affine in screen space either way) and its screen-space gradient.
    z: [f32; 3],
    dz: [f32; 2],
    /// Vertex indices (same order as `x`, `y`), material, and whether the normal flips.
    v: [u32; 3],
    material: u32,
    flip: bool,
}

/// The planes a vertex must be inside of, as signed distances (≥ 0 inside). The eye
/// distance is `w` (perspective) or `z` (orthographic).
fn plane_distances(c: DVec4, near: f64, far: f64, ortho: bool) -> [f64; 6] {
    let d = if ortho { c.z } else { c.w };
    [
        d - near,
        far - d,
        GUARD * c.w - c.x,
        GUARD * c.w + c.x,
        GUARD * c.w - c.y,
        GUARD * c.w + c.y,
    ]
}

fn lerp_vertex(a: &Vertex, b: &Vertex, t: f64) -> Vertex {
    let tf = t as f32;
    Vertex {
        clip: a.clip + (b.clip - a.clip) * t,
        world: a.world + (b.world - a.world) * tf,
        normal: a.normal + (b.normal - a.normal) * tf,
    }
}

/// Clips the polygon `poly` (vertex indices into `verts`) against plane `p`, appending new
/// vertices to `verts`. An edge's intersection is always computed from its inside end, so
/// two triangles sharing an edge get the same new vertex.
fn clip_polygon(
    poly: &[u32],
    verts: &mut Vec<Vertex>,
    p: usize,
    vp: &Viewport,
    out: &mut Vec<u32>,
) {
    let (near, far, ortho) = (vp.near, vp.far, vp.orthographic);
    out.clear();
    let n = poly.len();
    for i in 0..n {
        let a = poly[i];
        let b = poly[(i + 1) % n];
        let da = plane_distances(verts[a as usize].clip, near, far, ortho)[p];
        let db = plane_distances(verts[b as usize].clip, near, far, ortho)[p];
        if da >= 0.0 {
            out.push(a);
        }
        if (da >= 0.0) != (db >= 0.0) {
            let (i_, o_, di, do_) = if da >= 0.0 {
                (a, b, da, db)
            } else {
                (b, a, db, da)
            };
            let t = di / (di - do_);
            let v = lerp_vertex(&verts[i_ as usize], &verts[o_ as usize], t);
            verts.push(v);
            out.push((verts.len() - 1) as u32);
        }
    }
}

/// Clips, culls, snaps and sets up every triangle. Appends clipped vertices to `verts`.
fn setup_all(tris: &[Triangle], verts: &mut Vec<Vertex>, vp: &Viewport) -> Vec<Setup> {
    let mut setups = Vec::with_capacity(tris.len());
    let mut poly = Vec::with_capacity(12);
    let mut tmp = Vec::with_capacity(12);
    for tri in tris {
        let c = tri.v.map(|i| verts[i as usize].clip);
        // Orientation seen from the eye, valid on either side of the camera plane:
        // det[(x, y, w)_0; (x, y, w)_1; (x, y, w)_2] > 0 ⇔ counter-clockwise in NDC.
        let r = |v: DVec4| glam::DVec3::new(v.x, v.y, v.w);
        let det = r(c[0]).dot(r(c[1]).cross(r(c[2])));
        if det == 0.0 || !det.is_finite() || (tri.cull_back && det < 0.0) {
            continue;
        }
        let flip = det < 0.0;
        let d = c.map(|v| plane_distances(v, vp.near, vp.far, vp.orthographic));
        let mut outside_all = false;
        let mut any_outside = [false; 6];
        for p in 0..6 {
            let outs = d.iter().filter(|d| d[p] < 0.0).count();
            outside_all |= outs == 3;
            any_outside[p] = outs > 0;
        }
        if outside_all {
            continue;
        }
        if !any_outside.contains(&true) {
            if let Some(s) = snap(tri.v, verts, vp, tri.material, flip) {
                setups.push(s);
            }
            continue;
        }
        poly.clear();
        poly.extend_from_slice(&tri.v);
        for (p, &out) in any_outside.iter().enumerate() {
            if out && poly.len() >= 3 {
                clip_polygon(&poly, verts, p, vp, &mut tmp);
                std::mem::swap(&mut poly, &mut tmp);
            }
        }
        for i in 1..poly.len().saturating_sub(1) {
            if let Some(s) = snap(
                [poly[0], poly[i], poly[i + 1]],
                verts,
                vp,
                tri.material,
                flip,
            ) {
                setups.push(s);
            }
        }
    }
    setups
}

/// Projects and snaps one triangle (all vertices inside the clip volume).
fn snap(v: [u32; 3], verts: &[Vertex], vp: &Viewport, material: u32, flip: bool) -> Option<Setup> {
    let (w, h) = (f64::from(vp.width), f64::from(vp.height));
    let mut x = [0i64; 3];
    let mut y = [0i64; 3];
    let mut iw = [0f32; 3];
    let mut z = [0f32; 3];
    // Orthographic depth 2 − d/far lies in (1, 2] for d in [0, far); an infinite far
    // plane (perspective only) never reaches here with ortho.
    let far = if vp.far.is_finite() { vp.far } else { 1e30 };
    for k in 0..3 {
        let c = verts[v[k] as usize].clip;
        let inv = 1.0 / c.w;
        let px = (c.x * inv + 1.0) * 0.5 * w;
        let py = (1.0 - c.y * inv) * 0.5 * h;
        x[k] = (px * ONE as f64).round() as i64;
        y[k] = (py * ONE as f64).round() as i64;
        iw[k] = inv as f32;
        z[k] = if vp.orthographic {
            (2.0 - c.z / far) as f32
        } else {
            inv as f32
        };
    }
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
    Some(Setup {
        x,
        y,
        bias,
        bbox,
        origin: [fx[0] as f32, fy[0] as f32],
        l1: l1.map(|v| v as f32),
        l2: l2.map(|v| v as f32),
        iw,
        z,
        dz: dz.map(|v| v as f32),
        v,
        material,
        flip,
    })
}

/// Rasterizes triangle `s` (id `id`) into one tile's visibility buffer.
///
/// `tile` is the tile's pixel rectangle `[x0, x1) × [y0, y1)`; buffers are `TILE × TILE × S`,
/// sample-major inside a pixel.
#[inline]
fn raster_tile<const S: usize>(
    s: &Setup,
    pattern: &[(i64, i64)],
    tile: [i32; 4],
    id: u32,
    depth: &mut [f32],
    ids: &mut [u32],
) {
    let x0 = s.bbox[0].max(tile[0]);
    let y0 = s.bbox[1].max(tile[1]);
    let x1 = s.bbox[2].min(tile[2]);
    let y1 = s.bbox[3].min(tile[3]);
    if x0 >= x1 || y0 >= y1 {
        return;
    }
    // Edge i: from a = vertex i+1 to b = vertex i+2; E(p) = A·px + B·py + C.
    let mut ea = [0i64; 3];
    let mut eb = [0i64; 3];
    let mut row = [0i64; 3];
    let (ox, oy) = (i64::from(x0) << SUB_BITS, i64::from(y0) << SUB_BITS);
    for i in 0..3 {
        let (a, b) = ((i + 1) % 3, (i + 2) % 3);
        ea[i] = -(s.y[b] - s.y[a]);
        eb[i] = s.x[b] - s.x[a];
        row[i] = ea[i] * (ox - s.x[a]) + eb[i] * (oy - s.y[a]) + s.bias[i];
    }
    // Per-sample offsets of each edge function and of the depth.
    let mut so = [[0i64; S]; 3];
    let mut sz = [0f32; S];
    for k in 0..S {
        let (sx, sy) = pattern[k];
        for i in 0..3 {
            so[i][k] = ea[i] * sx + eb[i] * sy;
        }
        sz[k] = s.dz[0] * (sx as f32 / ONE as f32) + s.dz[1] * (sy as f32 / ONE as f32);
    }
    let step_x = ea.map(|a| a * ONE);
    let step_y = eb.map(|b| b * ONE);
    let z_at = |px: i32, py: i32| {
        s.z[0] + s.dz[0] * (px as f32 - s.origin[0]) + s.dz[1] * (py as f32 - s.origin[1])
    };
    // Blocks of BLOCK × BLOCK pixels on the tile's grid: a block whose box is outside an
    // edge is skipped, one inside all three needs depth tests only. (An edge function is
    // linear, so its extremes over a box are at the corners; samples lie inside the box.)
    let bx_start = tile[0] + (x0 - tile[0]) / BLOCK * BLOCK;
    let by_start = tile[1] + (y0 - tile[1]) / BLOCK * BLOCK;
    for by in (by_start..y1).step_by(BLOCK as usize) {
        for bx in (bx_start..x1).step_by(BLOCK as usize) {
            let (cx0, cy0) = (bx.max(x0), by.max(y0));
            let (cx1, cy1) = ((bx + BLOCK).min(x1), (by + BLOCK).min(y1));
            let dxp = i64::from(cx0 - x0);
            let dyp = i64::from(cy0 - y0);
            let e00: [i64; 3] = std::array::from_fn(|i| row[i] + step_x[i] * dxp + step_y[i] * dyp);
            let wx = i64::from(cx1 - cx0) << SUB_BITS;
            let wy = i64::from(cy1 - cy0) << SUB_BITS;
            let mut outside = false;
            let mut full = true;
            for i in 0..3 {
                let (ax, by_) = (ea[i] * wx, eb[i] * wy);
                let emax = e00[i] + ax.max(0) + by_.max(0);
                let emin = e00[i] + ax.min(0) + by_.min(0);
                outside |= emax < 0;
                full &= emin >= 0;
            }
            if outside {
                continue;
            }
            let mut erow = e00;
            for py in cy0..cy1 {
                let base_row = (py - tile[1]) as usize * TILE;
                let mut e = erow;
                for px in cx0..cx1 {
                    let base = (base_row + (px - tile[0]) as usize) * S;
                    let z = z_at(px, py);
                    let dst = &mut depth[base..base + S];
                    let idst = &mut ids[base..base + S];
                    if full {
                        for k in 0..S {
                            let d = z + sz[k];
                            if d > dst[k] {
                                dst[k] = d;
                                idst[k] = id;
                            }
                        }
                    } else {
                        for k in 0..S {
                            let inside =
                                ((e[0] + so[0][k]) | (e[1] + so[1][k]) | (e[2] + so[2][k])) >= 0;
                            let d = z + sz[k];
                            if inside && d > dst[k] {
                                dst[k] = d;
                                idst[k] = id;
                            }
                        }
                    }
                    for i in 0..3 {
                        e[i] += step_x[i];
                    }
                }
                for i in 0..3 {
                    erow[i] += step_y[i];
                }
            }
        }
    }
}

/// Blinn-Phong, exactly as the spec's Lighting section:
///
/// ```text
/// colour = albedo · ambient
///        + Σ albedo · light · max(N·L, 0)
///        + Σ (N·L > 0 ? ks · light · max(N·H, 0)^shininess : 0)
/// ```
///
/// with `N` renormalised, `V = normalize(eye − p)`, `H = normalize(L + V)`, clamped to [0, 1].
/// An unlit material returns its colour unchanged.
#[must_use]
pub fn blinn_phong(m: &Material, p: Vec3, n: Vec3, sh: &Shading) -> Vec3 {
    if m.unlit {
        return m.color;
    }
    let n = n.normalize_or_zero();
    let v = (sh.eye - p).normalize_or_zero();
    let mut c = m.color * sh.ambient;
    for &(l, light) in &sh.lights {
        let ndl = n.dot(l);
        if ndl > 0.0 {
            c += m.color * light * ndl;
            let h = (l + v).normalize_or_zero();
            c += m.ks * light * pow(n.dot(h).max(0.0), m.shininess);
        }
    }
    c.clamp(Vec3::ZERO, Vec3::ONE)
}

/// `x^e` for `x ≥ 0`: exponentiation by squaring when `e` is a whole number up to 1024
/// (the common case, 32, is five multiplications instead of a `powf` call), else `powf`.
#[inline]
fn pow(x: f32, e: f32) -> f32 {
    if (0.0..=1024.0).contains(&e) && (e as u32) as f32 == e {
        let mut n = e as u32;
        let (mut base, mut acc) = (x, 1.0f32);
        while n > 0 {
            if n & 1 == 1 {
                acc *= base;
            }
            base *= base;
            n >>= 1;
        }
        acc
    } else {
        x.powf(e)
    }
}

/// Perspective-correct barycentric weights of pixel position `(x, y)`:
/// `μ_i = (λ_i / w_i) / Σ_j (λ_j / w_j)` with `λ` the screen-space barycentrics.
#[inline]
fn perspective_weights(s: &Setup, x: f32, y: f32) -> [f32; 3] {
    let (dx, dy) = (x - s.origin[0], y - s.origin[1]);
    let l1 = s.l1[0] * dx + s.l1[1] * dy;
    let l2 = s.l2[0] * dx + s.l2[1] * dy;
    let l0 = 1.0 - l1 - l2;
    let q = [l0 * s.iw[0], l1 * s.iw[1], l2 * s.iw[2]];
    let inv = 1.0 / (q[0] + q[1] + q[2]);
    q.map(|q| q * inv)
}

/// Runs the tile loop, calling `resolve` with each tile's rectangle and visibility buffer.
fn for_each_tile<const S: usize>(
    draw: &mut DrawList,
    vp: &Viewport,
    mut resolve: impl FnMut(&DrawList, &[Setup], [i32; 4], &[u32]),
) {
    let (setups, bins, tiles_x, tiles_y) = prepare(draw, vp);
    let mut depth = vec![0f32; TILE * TILE * S];
    let mut ids = vec![BACKGROUND; TILE * TILE * S];
    for ty in 0..tiles_y {
        for tx in 0..tiles_x {
            let tile = tile_rect(tx, ty, vp);
            draw_tile::<S>(
                &setups,
                &bins[ty * tiles_x + tx],
                tile,
                vp,
                &mut depth,
                &mut ids,
            );
            resolve(draw, &setups, tile, &ids);
        }
    }
}

/// Clips and sets up every triangle and bins it into the tiles its bounding box touches.
/// Returns the setups, the bins (row-major), and the number of tiles across and down.
fn prepare(draw: &mut DrawList, vp: &Viewport) -> (Vec<Setup>, Vec<Vec<u32>>, usize, usize) {
    let triangles = std::mem::take(&mut draw.triangles);
    let setups = setup_all(&triangles, &mut draw.vertices, vp);
    draw.triangles = triangles;
    let tiles_x = (vp.width as usize).div_ceil(TILE);
    let tiles_y = (vp.height as usize).div_ceil(TILE);
    let mut bins: Vec<Vec<u32>> = vec![Vec::new(); tiles_x * tiles_y];
    for (i, s) in setups.iter().enumerate() {
        let tx0 = s.bbox[0] as usize / TILE;
        let ty0 = s.bbox[1] as usize / TILE;
        let tx1 = (s.bbox[2] as usize - 1) / TILE;
        let ty1 = (s.bbox[3] as usize - 1) / TILE;
        for ty in ty0..=ty1 {
            for tx in tx0..=tx1 {
                bins[ty * tiles_x + tx].push(i as u32);
            }
        }
    }
    (setups, bins, tiles_x, tiles_y)
}

/// Pixel rectangle `[x0, x1) × [y0, y1)` of tile `(tx, ty)`.
fn tile_rect(tx: usize, ty: usize, vp: &Viewport) -> [i32; 4] {
    [
        (tx * TILE) as i32,
        (ty * TILE) as i32,
        ((tx + 1) * TILE).min(vp.width as usize) as i32,
        ((ty + 1) * TILE).min(vp.height as usize) as i32,
    ]
}

/// Clears a tile's visibility buffer and rasterizes its triangles, in draw-list order.
fn draw_tile<const S: usize>(
    setups: &[Setup],
    bin: &[u32],
    tile: [i32; 4],
    vp: &Viewport,
    depth: &mut [f32],
    ids: &mut [u32],
) {
    depth.fill(0.0);
    ids.fill(BACKGROUND);
    for &i in bin {
        raster_tile::<S>(&setups[i as usize], &vp.pattern.fixed, tile, i, depth, ids);
    }
}

/// Shading requests are processed in batches of this many lanes, structure of arrays, so
/// that the normalisations and powers of eight pixels run side by side (the compiler turns
/// the lane loops into SIMD; each lane does the same IEEE operations as the scalar formula).
const LANES: usize = 8;

/// Pending shading requests of one tile: for each lane the target pixel (index into the
/// tile's accumulator), its weight (share of the pixel's samples), and the interpolated
/// surface point, normal and material.
struct Batch {
    n: usize,
    target: [usize; LANES],
    weight: [f32; LANES],
    p: [[f32; LANES]; 3],
    nrm: [[f32; LANES]; 3],
    albedo: [[f32; LANES]; 3],
    ks: [f32; LANES],
    shininess: [f32; LANES],
    unlit: [bool; LANES],
}

impl Batch {
    fn new() -> Batch {
        Batch {
            n: 0,
            target: [0; LANES],
            weight: [0.0; LANES],
            p: [[0.0; LANES]; 3],
            nrm: [[0.0; LANES]; 3],
            albedo: [[0.0; LANES]; 3],
            ks: [0.0; LANES],
            shininess: [1.0; LANES],
            unlit: [false; LANES],
        }
    }

    /// Queues triangle `s` at pixel position `(x, y)` with perspective-correct attributes,
    /// `μ_i = (λ_i / w_i) / Σ_j (λ_j / w_j)`, `attribute = Σ μ_i a_i`.
    #[inline]
    fn push(&mut self, s: &Setup, x: f32, y: f32, target: usize, weight: f32, draw: &DrawList) {
        let i = self.n;
        let m = &draw.materials[s.material as usize];
        let mu = perspective_weights(s, x, y);
        let vs = s.v.map(|k| &draw.vertices[k as usize]);
        let p = vs[0].world * mu[0] + vs[1].world * mu[1] + vs[2].world * mu[2];
        let mut n = vs[0].normal * mu[0] + vs[1].normal * mu[1] + vs[2].normal * mu[2];
        if s.flip {
            n = -n;
        }
        for c in 0..3 {
            self.p[c][i] = p[c];
            self.nrm[c][i] = n[c];
            self.albedo[c][i] = m.color[c];
        }
        self.ks[i] = m.ks;
        self.shininess[i] = m.shininess;
        self.unlit[i] = m.unlit;
        self.target[i] = target;
        self.weight[i] = weight;
        self.n += 1;
    }

    /// Shades the queued lanes (Blinn-Phong, as [`blinn_phong`]) and adds `weight · colour`
    /// to their pixels in `acc`.
    fn flush(&mut self, sh: &Shading, acc: &mut [[f32; 3]]) {
        type L = [f32; LANES];
        let normalize = |v: &mut [L; 3]| {
            for i in 0..LANES {
                let len = (v[0][i] * v[0][i] + v[1][i] * v[1][i] + v[2][i] * v[2][i]).sqrt();
                let r = 1.0 / len;
                let r = if r.is_finite() && r > 0.0 { r } else { 0.0 };
                for c in v.iter_mut() {
                    c[i] *= r;
                }
            }
        };
        let mut n = self.nrm;
        normalize(&mut n);
        let mut v = [[0.0; LANES]; 3];
        for c in 0..3 {
            for i in 0..LANES {
                v[c][i] = sh.eye[c] - self.p[c][i];
            }
        }
        normalize(&mut v);
        let mut col = [[0.0; LANES]; 3];
        for c in 0..3 {
            for i in 0..LANES {
                col[c][i] = self.albedo[c][i] * sh.ambient;
            }
        }
        let shin0 = self.shininess[0];
        let same_int_exponent = (0.0..=1024.0).contains(&shin0)
            && (shin0 as u32) as f32 == shin0
            && self.shininess[..self.n].iter().all(|&e| e == shin0);
        for &(l, light) in &sh.lights {
            let mut ndl: L = [0.0; LANES];
            let mut h = [[0.0; LANES]; 3];
            for i in 0..LANES {
                ndl[i] = n[0][i] * l.x + n[1][i] * l.y + n[2][i] * l.z;
                for c in 0..3 {
                    h[c][i] = l[c] + v[c][i];
                }
            }
            normalize(&mut h);
            let mut nh: L = [0.0; LANES];
            for i in 0..LANES {
                nh[i] = (n[0][i] * h[0][i] + n[1][i] * h[1][i] + n[2][i] * h[2][i]).max(0.0);
            }
            let spec: L = if same_int_exponent {
                // x^e by squaring, lane-parallel.
                let mut e = shin0 as u32;
                let (mut base, mut out) = (nh, [1.0f32; LANES]);
                while e > 0 {
                    if e & 1 == 1 {
                        for i in 0..LANES {
                            out[i] *= base[i];
                        }
                    }
                    for b in base.iter_mut() {
                        *b *= *b;
                    }
                    e >>= 1;
                }
                out
            } else {
                std::array::from_fn(|i| pow(nh[i], self.shininess[i]))
            };
            for c in 0..3 {
                for i in 0..LANES {
                    let lit = ndl[i] > 0.0;
                    let d = if lit {
                        self.albedo[c][i] * light[c] * ndl[i]
                    } else {
                        0.0
                    };
                    let s = if lit {
                        self.ks[i] * light[c] * spec[i]
                    } else {
                        0.0
                    };
                    col[c][i] = col[c][i] + d + s;
                }
            }
        }
        for i in 0..self.n {
            let t = &mut acc[self.target[i]];
            for c in 0..3 {
                let v = if self.unlit[i] {
                    self.albedo[c][i]
                } else {
                    col[c][i].clamp(0.0, 1.0)
                };
                t[c] += v * self.weight[i];
            }
        }
        self.n = 0;
    }
}

/// `round(255 · c)` for `c` in [0, 1], without a libm call.
#[inline]
fn to8(c: f32) -> u8 {
    // In [0.5, 255.5]: the truncating i32 conversion is one SIMD instruction.
    ((c.clamp(0.0, 1.0) * 255.0 + 0.5) as i32).min(255) as u8
}

/// Shades and resolves one tile into `pixels` (RGB8, the band of image rows the tile is in).
#[allow(clippy::too_many_arguments)]
fn resolve_tile<const S: usize>(
    draw: &DrawList,
    setups: &[Setup],
    tile: [i32; 4],
    ids: &[u32],
    vp: &Viewport,
    sh: &Shading,
    pixels: &mut [u8],
    acc: &mut [[f32; 3]],
    batch: &mut Batch,
) {
    let offsets: [(f32, f32); S] = std::array::from_fn(|k| vp.pattern.offset(k));
    let bg = sh.background.to_array();
    let tw = (tile[2] - tile[0]) as usize;
    for py in tile[1]..tile[3] {
        for px in tile[0]..tile[2] {
            let local = (py - tile[1]) as usize * TILE + (px - tile[0]) as usize;
            let target = (py - tile[1]) as usize * tw + (px - tile[0]) as usize;
            let samples = &ids[local * S..local * S + S];
            let first = samples[0];
            if samples.iter().all(|&i| i == first) {
                if first == BACKGROUND {
                    acc[target] = bg;
                } else {
                    acc[target] = [0.0; 3];
                    let s = &setups[first as usize];
                    batch.push(s, px as f32 + 0.5, py as f32 + 0.5, target, 1.0, draw);
                }
            } else {
                // Distinct triangles in this pixel: each shaded once at the centroid of its
                // samples (inside the triangle, which is convex), weighted by its share.
                acc[target] = [0.0; 3];
                let mut done = [false; S];
                for k in 0..S {
                    if done[k] {
                        continue;
                    }
                    let id = samples[k];
                    let (mut cx, mut cy, mut count) = (0.0f32, 0.0f32, 0u32);
                    for j in k..S {
                        if samples[j] == id {
                            done[j] = true;
                            cx += offsets[j].0;
                            cy += offsets[j].1;
                            count += 1;
                        }
                    }
                    let w = count as f32 / S as f32;
                    if id == BACKGROUND {
                        for c in 0..3 {
                            acc[target][c] += bg[c] * w;
                        }
                    } else {
                        let n = count as f32;
                        let s = &setups[id as usize];
                        let (x, y) = (px as f32 + cx / n, py as f32 + cy / n);
                        batch.push(s, x, y, target, w, draw);
                        if batch.n == LANES {
                            batch.flush(sh, acc);
                        }
                    }
                }
            }
            if batch.n == LANES {
                batch.flush(sh, acc);
            }
        }
    }
    batch.flush(sh, acc);
    for py in tile[1]..tile[3] {
        // `pixels` is the band of image rows that starts with the tile's first row.
        let row = ((py - tile[1]) as usize * vp.width as usize + tile[0] as usize) * 3;
        let r0 = (py - tile[1]) as usize * tw;
        // Flat channel-by-channel, so that the conversion vectorizes without shuffles.
        let src = acc[r0..r0 + tw].as_flattened();
        for (out, &c) in pixels[row..row + tw * 3].iter_mut().zip(src) {
            *out = to8(c);
        }
    }
}

macro_rules! dispatch_samples {
    ($n:expr, $f:ident, $($arg:expr),*) => {
        match $n {
            1 => $f::<1>($($arg),*),
            2 => $f::<2>($($arg),*),
            3 => $f::<3>($($arg),*),
            4 => $f::<4>($($arg),*),
            5 => $f::<5>($($arg),*),
            6 => $f::<6>($($arg),*),
            7 => $f::<7>($($arg),*),
            8 => $f::<8>($($arg),*),
            9 => $f::<9>($($arg),*),
            10 => $f::<10>($($arg),*),
            11 => $f::<11>($($arg),*),
            12 => $f::<12>($($arg),*),
            13 => $f::<13>($($arg),*),
            14 => $f::<14>($($arg),*),
            15 => $f::<15>($($arg),*),
            _ => $f::<16>($($arg),*),
        }
    };
}

fn rasterize_n<const S: usize>(draw: &mut DrawList, vp: &Viewport, sh: &Shading) -> Image {
    let (setups, bins, tiles_x, _) = prepare(draw, vp);
    let draw = &*draw;
    let width = vp.width as usize;
    let mut pixels = vec![0u8; width * vp.height as usize * 3];
    // Rows of tiles in parallel (rayon): each band of TILE image rows is one task with its
    // own buffers. Every tile is computed the same way whichever thread takes it, so the
    // image does not depend on the thread count. Inside a frame-parallel job this only
    // helps when there are fewer frames than threads.
    pixels
        .par_chunks_mut(TILE * width * 3)
        .enumerate()
        .for_each_init(
            || {
                (
                    vec![0f32; TILE * TILE * S],
                    vec![BACKGROUND; TILE * TILE * S],
                    vec![[0f32; 3]; TILE * TILE],
                    Batch::new(),
                )
            },
            |(depth, ids, acc, batch), (ty, band)| {
                for tx in 0..tiles_x {
                    let tile = tile_rect(tx, ty, vp);
                    draw_tile::<S>(&setups, &bins[ty * tiles_x + tx], tile, vp, depth, ids);
                    resolve_tile::<S>(draw, &setups, tile, ids, vp, sh, band, acc, batch);
                }
            },
        );
    Image {
        width: vp.width,
        height: vp.height,
        format: PixelFormat::Rgb8,
        pixels,
    }
}

/// Rasterizes and shades a draw list. Clipping appends vertices to `draw.vertices`.
#[must_use]
pub fn rasterize(draw: &mut DrawList, vp: &Viewport, sh: &Shading) -> Image {
    dispatch_samples!(vp.pattern.len(), rasterize_n, draw, vp, sh)
}

fn ids_n<const S: usize>(draw: &mut DrawList, vp: &Viewport) -> Vec<u32> {
    let (w, h) = (vp.width as usize, vp.height as usize);
    let mut out = vec![BACKGROUND; w * h * S];
    for_each_tile::<S>(draw, vp, |_, setups, tile, ids| {
        for py in tile[1]..tile[3] {
            for px in tile[0]..tile[2] {
                let base = ((py - tile[1]) as usize * TILE + (px - tile[0]) as usize) * S;
                let o = (py as usize * w + px as usize) * S;
                for k in 0..S {
                    let id = ids[base + k];
                    // Report the index of the draw list's triangle, not of the clipped piece.
                    out[o + k] = if id == BACKGROUND {
                        BACKGROUND
                    } else {
                        setups[id as usize].material
                    };
                }
            }
        }
    });
    out
}

/// The visibility buffer of a draw list: for each pixel (row-major) and sample, the
/// `material` field of the triangle that won the sample, or [`BACKGROUND`]. Tests use it with
/// one material per triangle to see exactly which triangle covers which sample.
#[must_use]
pub fn visibility(draw: &mut DrawList, vp: &Viewport) -> Vec<u32> {
    dispatch_samples!(vp.pattern.len(), ids_n, draw, vp)
}

/// The perspective-correct world position of the visible surface at each pixel centre
/// (row-major; `None` for the background), interpolated exactly as shading does.
/// For tests of the interpolation.
#[must_use]
pub fn world_at_centres(draw: &mut DrawList, vp: &Viewport) -> Vec<Option<Vec3>> {
    assert_eq!(vp.pattern.len(), 1, "one sample a pixel");
    let w = vp.width as usize;
    let mut out = vec![None; w * vp.height as usize];
    for_each_tile::<1>(draw, vp, |draw, setups, tile, ids| {
        for py in tile[1]..tile[3] {
            for px in tile[0]..tile[2] {
                let id = ids[(py - tile[1]) as usize * TILE + (px - tile[0]) as usize];
                if id != BACKGROUND {
                    let s = &setups[id as usize];
                    let mu = perspective_weights(s, px as f32 + 0.5, py as f32 + 0.5);
                    let p: Vec3 = (0..3)
                        .map(|k| draw.vertices[s.v[k] as usize].world * mu[k])
                        .sum();
                    out[py as usize * w + px as usize] = Some(p);
                }
            }
        }
    });
    out
}
