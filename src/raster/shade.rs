//! Shading: Blinn-Phong, as a scalar formula and as eight-lane SIMD batches side by side.
//!
//! # The interface
//!
//! ```text
//! Material (material.rs)  per triangle: factors, Blinn-Phong terms, textures, alpha mode
//! Vertex (draw.rs)        per vertex: clip position, world position, normal, 2 UV sets, colour
//!      │  setup.rs interpolates (perspective-correct) and samples the textures:
//!      ▼
//! Surface / Lanes         per shading point: position, normal, albedo, alpha, emission, terms
//! Shading                 per frame: eye, ambient, punctual lights, background, encoding
//!      │  shade_lanes (8 lanes, the one kernel) or blinn_phong (scalar, the reference)
//!      ▼
//! linear colour in 0–1, accumulated per pixel, then encoded (as stored, or sRGB)
//! ```
//!
//! Everything a shading point needs is in [`Surface`], or in one lane of [`Lanes`] (the same
//! fields, structure of arrays). The resolve stage fills lanes in two ways: a run of up to
//! [`LANES`] pixels that one triangle covers whole is interpolated straight into them
//! ([`Corners::lanes`](super::setup::Corners::lanes)) and shaded at once; every other
//! shading point (a triangle's share of an edge pixel) is built with
//! [`Setup::surface`](super::setup::Setup::surface) and queued in a [`Batch`], which copies
//! the queued surfaces into its lanes and adds `weight · colour` to their pixels. Both call
//! [`shade_lanes`]. The formula (see [`material`](super::material) for
//! the terms) is
//!
//! ```text
//! colour = albedo · ambient
//!        + Σ_lights kd · albedo · E · max(N·L, 0)
//!        + Σ_lights (N·L > 0 ? (ks + km · albedo) · E · max(N·H, 0)^shininess · c : 0)
//!        + emit,                     clamped to [0, 1]
//! ```
//!
//! with `(L, E)` from each [`PunctualLight`] at the point, `V = normalize(eye − p)`,
//! `H = normalize(L + V)`, `c = N·L` when `spec_cosine` else 1. An unlit surface is its albedo.
//! For a TOML object (`kd = 1`, `km = 0`, no emission, `c = 1`, directional lights) this is
//! the rendering spec's Blinn-Phong to the bit. The scalar [`blinn_phong`] is the reference
//! the batch is tested against (per channel within one level of 255).

#![warn(missing_docs)]

use glam::Vec3;

use super::draw::DrawList;
use super::light::{LightKind, PunctualLight};
use super::material::{AttributeLanes, Material};

/// Lights, eye, background and output encoding of a frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Shading {
    /// Eye position in world space.
    pub eye: Vec3,
    /// `albedo · ambient`.
    pub ambient: f32,
    /// The lights, each adding its diffuse and specular terms.
    pub lights: Vec<PunctualLight>,
    /// In the same space as the shaded colours (linear when `srgb`).
    pub background: Vec3,
    /// Colours are linear and the frame is sRGB-encoded (glTF; TOML with
    /// `color = "srgb"`); otherwise colours are written as they are (TOML's convention).
    pub srgb: bool,
}

/// What a shading point sees: the interpolated surface and its material's terms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Surface {
    /// World-space position, for the view vector and point lights.
    pub position: Vec3,
    /// World-space normal, not necessarily unit length (shading renormalises it).
    pub normal: Vec3,
    /// Base colour after textures and vertex colour, 0–1.
    pub albedo: Vec3,
    /// Base alpha (used by blending).
    pub alpha: f32,
    /// Emitted light.
    pub emit: Vec3,
    /// Diffuse weight ([`Material::kd`]).
    pub kd: f32,
    /// White specular weight ([`Material::ks`]).
    pub ks: f32,
    /// Albedo-coloured specular weight ([`Material::km`]).
    pub km: f32,
    /// Blinn-Phong exponent.
    pub shininess: f32,
    /// Weight the specular term by `N·L`.
    pub spec_cosine: bool,
    /// Write the albedo unchanged.
    pub unlit: bool,
}

impl Surface {
    /// The surface of an untextured material at `position` with `normal`.
    #[must_use]
    pub fn flat(position: Vec3, normal: Vec3, m: &Material) -> Surface {
        Surface::new(position, normal, m, m.color, m.alpha, m.emissive)
    }

    /// The surface of material `m` with its textured albedo, alpha and emission.
    #[inline]
    #[must_use]
    pub fn new(
        position: Vec3,
        normal: Vec3,
        m: &Material,
        albedo: Vec3,
        alpha: f32,
        emit: Vec3,
    ) -> Surface {
        Surface {
            position,
            normal,
            albedo,
            alpha,
            emit,
            kd: m.kd,
            ks: m.ks,
            km: m.km,
            shininess: m.shininess,
            spec_cosine: m.spec_cosine,
            unlit: m.unlit,
        }
    }
}

/// Blinn-Phong with punctual lights and emission, as the module docs say: the scalar
/// reference of the batch.
#[must_use]
pub fn blinn_phong(s: &Surface, sh: &Shading) -> Vec3 {
    if s.unlit {
        return s.albedo;
    }
    let n = s.normal.normalize_or_zero();
    let v = (sh.eye - s.position).normalize_or_zero();
    let mut c = s.albedo * sh.ambient;
    for light in &sh.lights {
        let (l, e) = light.incident(s.position);
        let ndl = n.dot(l);
        if ndl > 0.0 {
            c += s.kd * s.albedo * e * ndl;
            let h = (l + v).normalize_or_zero();
            let cos = if s.spec_cosine { ndl } else { 1.0 };
            c += (s.ks + s.km * s.albedo) * e * pow(n.dot(h).max(0.0), s.shininess) * cos;
        }
    }
    c += s.emit;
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

/// Shading requests are processed in batches of this many lanes, structure of arrays, so
/// that the normalisations and powers of eight pixels run side by side (the compiler turns
/// the lane loops into SIMD; each lane does the same IEEE operations as the scalar formula).
pub(super) const LANES: usize = 8;

/// One value per lane.
pub(super) type L = [f32; LANES];

/// The inputs of [`shade_lanes`]: up to [`LANES`] shading points, structure of arrays.
#[derive(Clone, Copy)]
pub(super) struct Lanes {
    /// World position and (unnormalised) normal.
    pub(super) p: [L; 3],
    pub(super) nrm: [L; 3],
    /// Albedo and emission after textures.
    pub(super) albedo: [L; 3],
    pub(super) emit: [L; 3],
    /// The material's terms per lane.
    pub(super) kd: L,
    pub(super) ks: L,
    pub(super) km: L,
    pub(super) shininess: L,
    /// 1 where the specular term is weighted by `N·L`, else 0.
    pub(super) spec_cosine: L,
    /// 1 where the albedo is written unchanged (unlit), else 0.
    pub(super) unlit: L,
}

impl Lanes {
    pub(super) const fn new() -> Lanes {
        Lanes {
            p: [[0.0; LANES]; 3],
            nrm: [[0.0; LANES]; 3],
            albedo: [[0.0; LANES]; 3],
            emit: [[0.0; LANES]; 3],
            kd: [0.0; LANES],
            ks: [0.0; LANES],
            km: [0.0; LANES],
            shininess: [1.0; LANES],
            spec_cosine: [0.0; LANES],
            unlit: [0.0; LANES],
        }
    }

    /// Sets every lane to material `m`'s terms (what [`Surface::new`] copies).
    #[inline(always)]
    pub(super) fn set_terms(&mut self, m: &Material) {
        self.kd = [m.kd; LANES];
        self.ks = [m.ks; LANES];
        self.km = [m.km; LANES];
        self.shininess = [m.shininess; LANES];
        self.spec_cosine = [mask(m.spec_cosine); LANES];
        self.unlit = [mask(m.unlit); LANES];
    }
}

/// A flag as a lane value: 1 when set, else 0.
#[inline(always)]
fn mask(flag: bool) -> f32 {
    if flag {
        1.0
    } else {
        0.0
    }
}

/// `v / |v|` per lane, 0 where the length is 0 or not finite; `|v| = √((x² + y²) + z²)`.
#[inline(always)]
fn normalize(v: &mut [L; 3]) {
    let mut r: L = [0.0; LANES];
    for i in 0..LANES {
        let len = (v[0][i] * v[0][i] + v[1][i] * v[1][i] + v[2][i] * v[2][i]).sqrt();
        let inv = 1.0 / len;
        // Finite and positive: `inv` is not negative (a sum of squares has no −0), so that is
        // its bits in [1, 0x7f7f_ffff] (NaN and +∞ are above, +0 wraps to the top). An
        // integer compare, which vectorises; the float compares `0 < inv < ∞` are folded by
        // the compiler into a bit classification that does not.
        let keep = u32::from(inv.to_bits().wrapping_sub(1) < 0x7f7f_ffff).wrapping_neg();
        r[i] = f32::from_bits(inv.to_bits() & keep);
    }
    for c in v.iter_mut() {
        for i in 0..LANES {
            c[i] *= r[i];
        }
    }
}

/// Shades the first `used` lanes of `s` as [`blinn_phong`] does (module docs), all
/// [`LANES`] side by side (lanes past `used` are computed and ignored): the linear colour
/// of each lane, clamped to [0, 1] (the albedo where the lane is unlit).
///
/// This is the one shading kernel: the resolve stage's runs of pixels of one triangle and
/// the [`Batch`] of mixed requests both call it. Every lane loop is branch-free, so that it
/// compiles to SIMD.
#[inline(always)]
pub(super) fn shade_lanes(s: &Lanes, used: usize, sh: &Shading) -> [L; 3] {
    let mut n = s.nrm;
    normalize(&mut n);
    let mut v = [[0.0; LANES]; 3];
    for c in 0..3 {
        for i in 0..LANES {
            v[c][i] = sh.eye[c] - s.p[c][i];
        }
    }
    normalize(&mut v);
    let mut col = [[0.0; LANES]; 3];
    for c in 0..3 {
        for i in 0..LANES {
            col[c][i] = s.albedo[c][i] * sh.ambient;
        }
    }
    let shin0 = s.shininess[0];
    // Branch-free over the lanes (lanes past `used` may hold another exponent). Bits, not
    // values: they differ only for NaN (not a whole number either way) and ±0 (x⁰ = 1 by
    // either path).
    let mut same = true;
    for i in 0..LANES {
        same &= (i >= used) | (s.shininess[i].to_bits() == shin0.to_bits());
    }
    let same_int_exponent =
        same && (0.0..=1024.0).contains(&shin0) && (shin0 as u32) as f32 == shin0;
    for light in &sh.lights {
        // L and E per lane: the same numbers in every lane for a directional light.
        let mut l = [[0.0; LANES]; 3];
        let mut e = [[0.0; LANES]; 3];
        if light.kind == LightKind::Directional {
            // `light.incident` for a directional light, inline: a call here would spill
            // every lane array.
            let (ld, ed) = (-light.direction, light.color);
            for c in 0..3 {
                l[c] = [ld[c]; LANES];
                e[c] = [ed[c]; LANES];
            }
        } else {
            for i in 0..used {
                let p = Vec3::new(s.p[0][i], s.p[1][i], s.p[2][i]);
                let (li, ei) = light.incident(p);
                for c in 0..3 {
                    l[c][i] = li[c];
                    e[c][i] = ei[c];
                }
            }
        }
        let mut ndl: L = [0.0; LANES];
        let mut h = [[0.0; LANES]; 3];
        for i in 0..LANES {
            ndl[i] = n[0][i] * l[0][i] + n[1][i] * l[1][i] + n[2][i] * l[2][i];
            for c in 0..3 {
                h[c][i] = l[c][i] + v[c][i];
            }
        }
        normalize(&mut h);
        let mut nh: L = [0.0; LANES];
        for i in 0..LANES {
            nh[i] = (n[0][i] * h[0][i] + n[1][i] * h[1][i] + n[2][i] * h[2][i]).max(0.0);
        }
        let mut spec: L = if same_int_exponent {
            // x^e by squaring, lane-parallel.
            let mut k = shin0 as u32;
            let (mut base, mut out) = (nh, [1.0f32; LANES]);
            while k > 0 {
                if k & 1 == 1 {
                    for i in 0..LANES {
                        out[i] *= base[i];
                    }
                }
                for b in base.iter_mut() {
                    *b *= *b;
                }
                k >>= 1;
            }
            out
        } else {
            std::array::from_fn(|i| pow(nh[i], s.shininess[i]))
        };
        for i in 0..LANES {
            // ×1 (exact) unless the lane weights its highlight by N·L.
            let cos = if s.spec_cosine[i] != 0.0 { ndl[i] } else { 1.0 };
            spec[i] *= cos;
        }
        for c in 0..3 {
            for i in 0..LANES {
                let lit = ndl[i] > 0.0;
                let d = s.kd[i] * s.albedo[c][i] * e[c][i] * ndl[i];
                let sp = (s.ks[i] + s.km[i] * s.albedo[c][i]) * e[c][i] * spec[i];
                let d = if lit { d } else { 0.0 };
                let sp = if lit { sp } else { 0.0 };
                col[c][i] = col[c][i] + d + sp;
            }
        }
    }
    for c in 0..3 {
        for i in 0..LANES {
            col[c][i] = (col[c][i] + s.emit[c][i]).clamp(0.0, 1.0);
        }
    }
    // Unlit lanes (rare) are their albedo. Selected only when a lane is unlit: merged into
    // the loop above, the select made the compiler branch per lane (4 % of a W1 frame).
    // Unlit lanes hold 1, lit ones 0, so the bits' union says whether any lane is.
    if s.unlit.iter().fold(0, |a, u| a | u.to_bits()) != 0 {
        for c in 0..3 {
            for i in 0..LANES {
                if s.unlit[i] != 0.0 {
                    col[c][i] = s.albedo[c][i];
                }
            }
        }
    }
    col
}

/// Pending shading requests of one tile: for each lane the target pixel (index into the
/// tile's accumulator), its weight (share of the pixel's samples), and the surface.
///
/// A surface whose material reads attributes (textures, vertex colours) can be queued
/// before its albedo and emission are known ([`Batch::push_textured`]): its attributes wait
/// in the batch, and [`Batch::flush`] computes the albedo and emission of all such lanes of
/// one material side by side ([`Material::base_and_emit_lanes`], the run path's lanes),
/// instead of one point at a time.
pub(super) struct Batch {
    n: usize,
    target: [usize; LANES],
    weight: L,
    lanes: Lanes,
    /// Bit `i`: lane `i` waits for its albedo and emission, from material `material[i]`
    /// at attributes `attributes` (lane `i`).
    textured: u32,
    material: [u32; LANES],
    attributes: AttributeLanes<LANES>,
}

impl Batch {
    pub(super) fn new() -> Batch {
        Batch {
            n: 0,
            target: [0; LANES],
            weight: [0.0; LANES],
            lanes: Lanes::new(),
            textured: 0,
            material: [0; LANES],
            attributes: AttributeLanes::ZERO,
        }
    }

    /// Whether every lane is taken: [`flush`](Batch::flush) before the next push.
    #[inline]
    pub(super) fn is_full(&self) -> bool {
        self.n == LANES
    }

    /// Queues `s`, whose colour times `weight` is to be added to pixel `target` of the
    /// accumulator.
    #[inline]
    pub(super) fn push(&mut self, s: &Surface, target: usize, weight: f32) {
        let i = self.n;
        let l = &mut self.lanes;
        for c in 0..3 {
            l.p[c][i] = s.position[c];
            l.nrm[c][i] = s.normal[c];
            l.albedo[c][i] = s.albedo[c];
            l.emit[c][i] = s.emit[c];
        }
        l.kd[i] = s.kd;
        l.ks[i] = s.ks;
        l.km[i] = s.km;
        l.shininess[i] = s.shininess;
        l.spec_cosine[i] = mask(s.spec_cosine);
        l.unlit[i] = mask(s.unlit);
        self.target[i] = target;
        self.weight[i] = weight;
        self.n += 1;
    }

    /// Queues the surface of material `m` (number `material` in the draw list) at
    /// `position` with `normal` and attributes `a`, whose albedo and emission
    /// ([`Material::base_and_emit`]) are computed at the flush; as [`Batch::push`] of that
    /// surface otherwise.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn push_textured(
        &mut self,
        position: Vec3,
        normal: Vec3,
        m: &Material,
        material: u32,
        a: &AttributeLanes<1>,
        target: usize,
        weight: f32,
    ) {
        let i = self.n;
        let l = &mut self.lanes;
        for c in 0..3 {
            l.p[c][i] = position[c];
            l.nrm[c][i] = normal[c];
        }
        l.kd[i] = m.kd;
        l.ks[i] = m.ks;
        l.km[i] = m.km;
        l.shininess[i] = m.shininess;
        l.spec_cosine[i] = mask(m.spec_cosine);
        l.unlit[i] = mask(m.unlit);
        self.attributes.set_lane(i, a);
        self.material[i] = material;
        self.textured |= 1 << i;
        self.target[i] = target;
        self.weight[i] = weight;
        self.n += 1;
    }

    /// The albedo and emission of the lanes that [`Batch::push_textured`] queued: per
    /// material among them (nearly always one), its lanes side by side, gathered to the
    /// front when other lanes are in between.
    #[inline(always)]
    fn texture(&mut self, draw: &DrawList) {
        let mut left = self.textured;
        self.textured = 0;
        while left != 0 {
            let id = self.material[left.trailing_zeros() as usize];
            let m = &draw.materials[id as usize];
            let mut same = 0u32;
            for i in 0..LANES {
                same |= u32::from(self.material[i] == id) << i;
            }
            same &= left;
            left &= !same;
            // Lanes 0 … n−1 all of this material: in place; else gathered to the front.
            let mut from: [usize; LANES] = std::array::from_fn(|i| i);
            let mut gathered = AttributeLanes::ZERO;
            let (a, k) = if same == (1u32 << self.n) - 1 {
                (&self.attributes, self.n)
            } else {
                let mut k = 0;
                let mut bits = same;
                while bits != 0 {
                    let i = bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    gathered.copy_lane(k, &self.attributes, i);
                    from[k] = i;
                    k += 1;
                }
                (&gathered, k)
            };
            let (mut albedo, mut emit) = ([[0.0; LANES]; 3], [[0.0; LANES]; 3]);
            m.base_and_emit_lanes(a, &draw.textures, k, &mut albedo, &mut emit);
            for (j, &i) in from[..k].iter().enumerate() {
                for c in 0..3 {
                    self.lanes.albedo[c][i] = albedo[c][j];
                    self.lanes.emit[c][i] = emit[c][j];
                }
            }
        }
    }

    /// Shades the queued lanes ([`shade_lanes`]) and adds `weight · colour` to their pixels
    /// in `acc`. Inlined into the tile loop, so that its AVX2 instance shades with AVX2 too
    /// (as a function of its own, it was compiled for the baseline only).
    /// Lanes queued by [`Batch::push_textured`] get their albedo and emission first, from
    /// `draw`'s materials and textures.
    #[inline(always)]
    pub(super) fn flush(&mut self, sh: &Shading, acc: &mut [[f32; 3]], draw: &DrawList) {
        if self.n == 0 {
            return;
        }
        if self.textured != 0 {
            self.texture(draw);
        }
        let col = shade_lanes(&self.lanes, self.n, sh);
        for i in 0..self.n {
            let t = &mut acc[self.target[i]];
            for c in 0..3 {
                t[c] += col[c][i] * self.weight[i];
            }
        }
        self.n = 0;
    }
}

#[cfg(test)]
#[path = "shade_tests.rs"]
mod tests;
