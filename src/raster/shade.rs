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

impl Lanes {
    /// Sets lane `i`'s material terms: `kd, ks, km, shininess` and the two flags.
    #[inline(always)]
    fn set_lane_terms(&mut self, i: usize, t: [f32; 4], spec_cosine: bool, unlit: bool) {
        self.kd[i] = t[0];
        self.ks[i] = t[1];
        self.km[i] = t[2];
        self.shininess[i] = t[3];
        self.spec_cosine[i] = mask(spec_cosine);
        self.unlit[i] = mask(unlit);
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
    #[cfg(target_arch = "x86_64")]
    if super::cpu::avx2() {
        #[allow(unsafe_code)]
        // SAFETY: a `target_feature` function needs only the CPU to have the feature, and
        // `cpu::avx2()` is true only after `is_x86_feature_detected!("avx2")`.
        return unsafe { avx2::shade_lanes(s, used, sh) };
    }
    shade_lanes_portable(s, used, sh)
}

/// [`shade_lanes`] for two sets of lanes at once (a pair of runs, and the batches of edge
/// pixels that fill two sets): the same colours, bit for bit, as two calls; with AVX2 the
/// two sets go side by side, with AVX-512 in one register of sixteen lanes.
#[inline(always)]
pub(super) fn shade_lanes2(s: [&Lanes; 2], used: [usize; 2], sh: &Shading) -> [[L; 3]; 2] {
    #[cfg(target_arch = "x86_64")]
    match super::cpu::isa() {
        #[allow(unsafe_code)]
        // SAFETY: a `target_feature` function needs only the CPU to have the features, and
        // `cpu::isa()` is `Avx512` only after `is_x86_feature_detected!` found AVX2 and
        // AVX-512 F, BW, DQ, VL.
        super::cpu::Isa::Avx512 => return unsafe { avx512::shade_lanes2(s, used, sh) },
        #[allow(unsafe_code)]
        // SAFETY: as above; `Avx2` only after `is_x86_feature_detected!("avx2")`.
        super::cpu::Isa::Avx2 => return unsafe { avx2::shade_lanes2(s, used, sh) },
        super::cpu::Isa::Portable => {}
    }
    [0, 1].map(|k| shade_lanes_portable(s[k], used[k], sh))
}

/// [`shade_lanes`] for four sets of lanes at once: the same colours, bit for bit, as four
/// calls. With AVX-512 they go in two registers of sixteen lanes, side by side, so that the
/// processor overlaps the two chains of dependent operations (square roots, divisions,
/// powers) that one register leaves it waiting on; otherwise as two [`shade_lanes2`].
#[inline(always)]
pub(super) fn shade_lanes4(s: [&Lanes; 4], used: [usize; 4], sh: &Shading) -> [[L; 3]; 4] {
    #[cfg(target_arch = "x86_64")]
    if super::cpu::isa() == super::cpu::Isa::Avx512 {
        #[allow(unsafe_code)]
        // SAFETY: a `target_feature` function needs only the CPU to have the features, and
        // `cpu::isa()` is `Avx512` only after `is_x86_feature_detected!` found AVX2 and
        // AVX-512 F, BW, DQ, VL.
        return unsafe { avx512::shade_lanes4(s, used, sh) };
    }
    let [a, b] = shade_lanes2([s[0], s[1]], [used[0], used[1]], sh);
    let [c, d] = shade_lanes2([s[2], s[3]], [used[2], used[3]], sh);
    [a, b, c, d]
}

/// Whether every used lane of `s` has the same shininess, a whole number in 0..=1024 (then
/// `x^e` is computed by squaring, side by side; else per lane by [`pow`]). Bits, not values:
/// they differ only for NaN (not a whole number either way) and ±0 (x⁰ = 1 by either path).
/// Branch-free over the lanes (lanes past `used` may hold another exponent).
#[inline(always)]
fn same_int_exponent(s: &Lanes, used: usize) -> bool {
    let shin0 = s.shininess[0];
    let mut same = true;
    for i in 0..LANES {
        same &= (i >= used) | (s.shininess[i].to_bits() == shin0.to_bits());
    }
    same && (0.0..=1024.0).contains(&shin0) && (shin0 as u32) as f32 == shin0
}

/// The direction to `light` and its radiance at each used lane of `s` (0 past `used`): the
/// same numbers in every lane for a directional light.
#[inline(always)]
fn incident_lanes(light: &PunctualLight, s: &Lanes, used: usize) -> ([L; 3], [L; 3]) {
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
    (l, e)
}

/// [`shade_lanes`] in lane arrays, which the compiler vectorises: the portable instance,
/// and the definition [`avx2::shade_lanes`] follows operation by operation.
#[inline(always)]
fn shade_lanes_portable(s: &Lanes, used: usize, sh: &Shading) -> [L; 3] {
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
    let same_int_exponent = same_int_exponent(s, used);
    for light in &sh.lights {
        let (l, e) = incident_lanes(light, s, used);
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
/// Up to [`SETS`] sets of [`LANES`], shaded side by side when full: with `WIDE` (the
/// tile loop's AVX-512 instance) four ([`shade_lanes4`], two 512-bit registers), else two
/// ([`shade_lanes2`], what the AVX2 kernel's registers hold): see [`group`].
///
/// A surface whose material reads attributes (textures, vertex colours) can be queued
/// before its albedo and emission are known ([`Batch::push_textured`]): its attributes wait
/// in the batch, and [`Batch::flush`] computes the albedo and emission of all such lanes of
/// one material in a set side by side ([`Material::base_and_emit_lanes`], the run path's
/// lanes), instead of one point at a time.
pub(super) struct Batch {
    n: usize,
    target: [usize; SETS * LANES],
    weight: [f32; SETS * LANES],
    lanes: [Lanes; SETS],
    /// Bit `i`: lane `i` (of both sets, in order) waits for its albedo and emission, from
    /// material `material[i]` at its set's attributes.
    textured: u32,
    material: [u32; SETS * LANES],
    attributes: [AttributeLanes<LANES>; SETS],
}

/// Sets of lanes in a [`Batch`].
const SETS: usize = 4;

/// How many sets of [`LANES`] the band loop's instance shades side by side: four with
/// `WIDE` (the AVX-512 instance, [`shade_lanes4`]), else two ([`shade_lanes2`]). The size
/// of a full [`Batch`] in sets, and of a group of runs in [`resolve_tile`].
///
/// [`resolve_tile`]: super::resolve::resolve_tile
pub(super) const fn group<const WIDE: bool>() -> usize {
    if WIDE {
        SETS
    } else {
        2
    }
}

impl Batch {
    pub(super) fn new() -> Batch {
        Batch {
            n: 0,
            target: [0; SETS * LANES],
            weight: [0.0; SETS * LANES],
            lanes: [Lanes::new(); SETS],
            textured: 0,
            material: [0; SETS * LANES],
            attributes: [AttributeLanes::ZERO; SETS],
        }
    }

    /// Whether every lane of the batch's sets (four with `WIDE`, else two) is taken:
    /// [`flush`](Batch::flush) before the next push.
    #[inline]
    pub(super) fn is_full<const WIDE: bool>(&self) -> bool {
        self.n == group::<WIDE>() * LANES
    }

    /// Queues `s`, whose colour times `weight` is to be added to pixel `target` of the
    /// accumulator.
    #[inline]
    pub(super) fn push(&mut self, s: &Surface, target: usize, weight: f32) {
        let terms = [s.kd, s.ks, s.km, s.shininess];
        let (k, i) = self.place(s.position, s.normal, terms, s.spec_cosine, s.unlit);
        let l = &mut self.lanes[k];
        for c in 0..3 {
            l.albedo[c][i] = s.albedo[c];
            l.emit[c][i] = s.emit[c];
        }
        self.target[self.n] = target;
        self.weight[self.n] = weight;
        self.n += 1;
    }

    /// Writes the next lane's position, normal and material terms: its set and its lane
    /// there.
    #[inline(always)]
    fn place(
        &mut self,
        position: Vec3,
        normal: Vec3,
        terms: [f32; 4],
        spec_cosine: bool,
        unlit: bool,
    ) -> (usize, usize) {
        let (k, i) = (self.n / LANES, self.n % LANES);
        let l = &mut self.lanes[k];
        for c in 0..3 {
            l.p[c][i] = position[c];
            l.nrm[c][i] = normal[c];
        }
        l.set_lane_terms(i, terms, spec_cosine, unlit);
        (k, i)
    }

    /// Queues the surface of material `m` (number `material` in the draw list) at
    /// `position` with `normal` and attributes `a` (of the UV sets `sets`, `m`'s
    /// [`Material::uv_sets`]), whose albedo and emission ([`Material::base_and_emit`]) are
    /// computed at the flush; as [`Batch::push`] of that surface otherwise.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn push_textured(
        &mut self,
        position: Vec3,
        normal: Vec3,
        m: &Material,
        material: u32,
        a: &AttributeLanes<1>,
        sets: u8,
        target: usize,
        weight: f32,
    ) {
        let terms = [m.kd, m.ks, m.km, m.shininess];
        let (k, i) = self.place(position, normal, terms, m.spec_cosine, m.unlit);
        self.attributes[k].copy_used(i, a, 0, sets, m.vertex_color);
        self.material[self.n] = material;
        self.textured |= 1 << self.n;
        self.target[self.n] = target;
        self.weight[self.n] = weight;
        self.n += 1;
    }

    /// The albedo and emission of the lanes that [`Batch::push_textured`] queued: per set,
    /// per material among them (nearly always one), its lanes side by side, gathered to the
    /// front when other lanes are in between.
    #[inline(always)]
    fn texture(&mut self, draw: &DrawList) {
        for set in 0..SETS {
            let n = self.n.saturating_sub(set * LANES).min(LANES);
            let mut left = (self.textured >> (set * LANES)) & ((1u32 << LANES) - 1);
            let material = &self.material[set * LANES..][..LANES];
            while left != 0 {
                let id = material[left.trailing_zeros() as usize];
                let m = &draw.materials[id as usize];
                let mut same = 0u32;
                for i in 0..LANES {
                    same |= u32::from(material[i] == id) << i;
                }
                same &= left;
                left &= !same;
                // Lanes 0 … n−1 all of this material: in place, the albedo and emission
                // written straight into the set's lanes (those past n are not shaded);
                // else gathered to the front, and the results scattered back.
                let lanes = &mut self.lanes[set];
                if same == (1u32 << n) - 1 {
                    let (albedo, emit) = (&mut lanes.albedo, &mut lanes.emit);
                    m.base_and_emit_lanes(&self.attributes[set], &draw.textures, n, albedo, emit);
                    continue;
                }
                let mut from: [usize; LANES] = [0; LANES];
                let mut gathered = AttributeLanes::ZERO;
                let mut k = 0;
                let mut bits = same;
                while bits != 0 {
                    let i = bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    gathered.copy_lane(k, &self.attributes[set], i);
                    from[k] = i;
                    k += 1;
                }
                let (mut albedo, mut emit) = ([[0.0; LANES]; 3], [[0.0; LANES]; 3]);
                m.base_and_emit_lanes(&gathered, &draw.textures, k, &mut albedo, &mut emit);
                for (j, &i) in from[..k].iter().enumerate() {
                    for c in 0..3 {
                        lanes.albedo[c][i] = albedo[c][j];
                        lanes.emit[c][i] = emit[c][j];
                    }
                }
            }
        }
        self.textured = 0;
    }

    /// Shades the queued lanes ([`shade_lanes`], [`shade_lanes2`] past the first [`LANES`],
    /// with `WIDE` [`shade_lanes4`] past the first two sets) and adds `weight · colour` to
    /// their pixels in `acc`. Inlined into the tile loop, so that its AVX2 and AVX-512
    /// instances shade with their kernels (as a function of its own, it was compiled for
    /// the baseline only). Lanes queued by [`Batch::push_textured`] get their albedo and
    /// emission first, from `draw`'s materials and textures.
    #[inline(always)]
    pub(super) fn flush<const WIDE: bool>(
        &mut self,
        sh: &Shading,
        acc: &mut [[f32; 3]],
        draw: &DrawList,
    ) {
        if self.n == 0 {
            return;
        }
        if self.textured != 0 {
            self.texture(draw);
        }
        debug_assert!(
            WIDE || self.n <= 2 * LANES,
            "a two-set batch holds {} lanes",
            self.n
        );
        let none = [[0.0; LANES]; 3];
        let cols = if WIDE && self.n > 2 * LANES {
            let used = std::array::from_fn(|k| self.n.saturating_sub(k * LANES).min(LANES));
            shade_lanes4(self.lanes.each_ref(), used, sh)
        } else if self.n > LANES {
            let [a, b] = shade_lanes2(
                [&self.lanes[0], &self.lanes[1]],
                [LANES, self.n - LANES],
                sh,
            );
            [a, b, none, none]
        } else {
            [shade_lanes(&self.lanes[0], self.n, sh), none, none, none]
        };
        for i in 0..self.n {
            let (col, j) = (&cols[i / LANES], i % LANES);
            let t = &mut acc[self.target[i]];
            for c in 0..3 {
                t[c] += col[c][j] * self.weight[i];
            }
        }
        self.n = 0;
    }
}

/// [`shade_lanes`] written out in AVX registers, operation by operation as
/// [`shade_lanes_portable`] (the same IEEE operations in the same order, no fused
/// multiply-add, so the same bits). Given the lane arrays, the compiler vectorises parts of
/// the kernel across channels or pairs of terms instead of across the lanes, with shuffles
/// and store-to-load round trips between them; written out, every step is one instruction
/// for eight lanes.
#[cfg(target_arch = "x86_64")]
mod avx2 {
    use std::arch::x86_64::*;

    use super::{incident_lanes, pow, same_int_exponent, Lanes, Shading, L, LANES};

    #[target_feature(enable = "avx2")]
    #[inline]
    fn load(a: &L) -> __m256 {
        #[allow(unsafe_code)]
        // SAFETY: `a` is eight `f32`s, what an unaligned 256-bit load reads.
        unsafe {
            _mm256_loadu_ps(a.as_ptr())
        }
    }

    #[target_feature(enable = "avx2")]
    #[inline]
    fn store(v: __m256) -> L {
        let mut a = [0.0; LANES];
        #[allow(unsafe_code)]
        // SAFETY: `a` is eight `f32`s, what an unaligned 256-bit store writes.
        unsafe {
            _mm256_storeu_ps(a.as_mut_ptr(), v);
        }
        a
    }

    /// `(a₀·b₀ + a₁·b₁) + a₂·b₂` per lane.
    #[target_feature(enable = "avx2")]
    #[inline]
    fn dot(a: &[__m256; 3], b: &[__m256; 3]) -> __m256 {
        _mm256_add_ps(
            _mm256_add_ps(_mm256_mul_ps(a[0], b[0]), _mm256_mul_ps(a[1], b[1])),
            _mm256_mul_ps(a[2], b[2]),
        )
    }

    /// `super::normalize`: `v · r` with `r = 1/√(v·v)` where that is finite and positive,
    /// else 0 (the bits of `r` minus one, unsigned, below `0x7f7f_ffff`; compared signed
    /// after flipping the top bit).
    #[target_feature(enable = "avx2")]
    #[inline]
    fn normalize(v: [__m256; 3]) -> [__m256; 3] {
        let len = _mm256_sqrt_ps(dot(&v, &v));
        let inv = _mm256_div_ps(_mm256_set1_ps(1.0), len);
        let top = _mm256_set1_epi32(i32::MIN);
        let b = _mm256_xor_si256(
            _mm256_sub_epi32(_mm256_castps_si256(inv), _mm256_set1_epi32(1)),
            top,
        );
        let limit = _mm256_xor_si256(_mm256_set1_epi32(0x7f7f_ffff), top);
        let keep = _mm256_cmpgt_epi32(limit, b);
        let r = _mm256_and_ps(inv, _mm256_castsi256_ps(keep));
        v.map(|c| _mm256_mul_ps(c, r))
    }

    /// [`super::shade_lanes`] for one set of lanes.
    #[target_feature(enable = "avx2")]
    #[inline]
    pub(super) fn shade_lanes(s: &Lanes, used: usize, sh: &Shading) -> [L; 3] {
        let [col] = shade([s], [used], sh);
        col
    }

    /// [`super::shade_lanes2`]: two independent sets of lanes, step by step side by side,
    /// so that the processor overlaps their chains of dependent operations (square roots,
    /// divisions, powers); each set's operations are those of [`shade_lanes`].
    #[target_feature(enable = "avx2")]
    #[inline]
    pub(super) fn shade_lanes2(s: [&Lanes; 2], used: [usize; 2], sh: &Shading) -> [[L; 3]; 2] {
        shade(s, used, sh)
    }

    /// The kernel for `N` sets of lanes.
    #[target_feature(enable = "avx2")]
    #[inline]
    fn shade<const N: usize>(s: [&Lanes; N], used: [usize; N], sh: &Shading) -> [[L; 3]; N] {
        let zero = _mm256_setzero_ps();
        let one = _mm256_set1_ps(1.0);
        let each = |a: &[L; 3]| a.each_ref().map(|a| load(a));
        let n: [[__m256; 3]; N] = std::array::from_fn(|k| normalize(each(&s[k].nrm)));
        let v: [[__m256; 3]; N] = std::array::from_fn(|k| {
            let p = each(&s[k].p);
            normalize(std::array::from_fn(|c| {
                _mm256_sub_ps(_mm256_set1_ps(sh.eye[c]), p[c])
            }))
        });
        // The albedo and the material terms are loaded where they are used, not held:
        // held, with the normals, view vectors and colours of both sets, they are more
        // values than the 16 registers, and the compiler spills them to the stack.
        let ambient = _mm256_set1_ps(sh.ambient);
        let mut col: [[__m256; 3]; N] =
            std::array::from_fn(|k| each(&s[k].albedo).map(|a| _mm256_mul_ps(a, ambient)));
        // The whole exponent of each set that is raised by squaring.
        // (Loops, not `array::from_fn`: LLVM left these closures as calls.)
        let mut exponent: [Option<u32>; N] = [None; N];
        for k in 0..N {
            exponent[k] = same_int_exponent(s[k], used[k]).then_some(s[k].shininess[0] as u32);
        }
        for light in &sh.lights {
            let mut le = [([zero; 3], [zero; 3]); N];
            for k in 0..N {
                let (l, e) = incident_lanes(light, s[k], used[k]);
                le[k] = (each(&l), each(&e));
            }
            let ndl: [__m256; N] = std::array::from_fn(|k| dot(&n[k], &le[k].0));
            let h: [[__m256; 3]; N] = std::array::from_fn(|k| {
                normalize(std::array::from_fn(|c| _mm256_add_ps(le[k].0[c], v[k][c])))
            });
            // `max(x, 0)`: the second operand where either is NaN, as `f32::max`.
            let nh: [__m256; N] = std::array::from_fn(|k| _mm256_max_ps(dot(&n[k], &h[k]), zero));
            let mut spec: [__m256; N] = [one; N];
            if let Some(e) = exponent[0].filter(|&e| exponent.iter().all(|&x| x == Some(e))) {
                // One exponent for every set: one loop, the sets' squarings side by side.
                let (mut k, mut base) = (e, nh);
                while k > 0 {
                    if k & 1 == 1 {
                        spec = std::array::from_fn(|j| _mm256_mul_ps(spec[j], base[j]));
                    }
                    base = base.map(|b| _mm256_mul_ps(b, b));
                    k >>= 1;
                }
            } else {
                for j in 0..N {
                    spec[j] = match exponent[j] {
                        Some(mut k) => {
                            let (mut base, mut out) = (nh[j], one);
                            while k > 0 {
                                if k & 1 == 1 {
                                    out = _mm256_mul_ps(out, base);
                                }
                                base = _mm256_mul_ps(base, base);
                                k >>= 1;
                            }
                            out
                        }
                        None => {
                            let x = store(nh[j]);
                            load(&std::array::from_fn(|i| pow(x[i], s[j].shininess[i])))
                        }
                    };
                }
            }
            for j in 0..N {
                let [kd, ks, km] = [load(&s[j].kd), load(&s[j].ks), load(&s[j].km)];
                let (e, ndl) = (&le[j].1, ndl[j]);
                let spec_cosine = _mm256_cmp_ps::<_CMP_NEQ_OQ>(load(&s[j].spec_cosine), zero);
                let spec = _mm256_mul_ps(spec[j], _mm256_blendv_ps(one, ndl, spec_cosine));
                let lit = _mm256_cmp_ps::<_CMP_GT_OQ>(ndl, zero);
                for c in 0..3 {
                    let a = load(&s[j].albedo[c]);
                    let d = _mm256_mul_ps(_mm256_mul_ps(_mm256_mul_ps(kd, a), e[c]), ndl);
                    let sp = _mm256_mul_ps(
                        _mm256_mul_ps(_mm256_add_ps(ks, _mm256_mul_ps(km, a)), e[c]),
                        spec,
                    );
                    let d = _mm256_and_ps(d, lit);
                    let sp = _mm256_and_ps(sp, lit);
                    col[j][c] = _mm256_add_ps(_mm256_add_ps(col[j][c], d), sp);
                }
            }
        }
        let mut out = [[[0.0; LANES]; 3]; N];
        for j in 0..N {
            let emit = each(&s[j].emit);
            let unlit = _mm256_cmp_ps::<_CMP_NEQ_OQ>(load(&s[j].unlit), zero);
            let any_unlit = _mm256_movemask_ps(unlit) != 0;
            for c in 0..3 {
                // `clamp(x, 0, 1)`, NaN kept: `max(0, x)` and `min(1, x)` return `x` when it
                // is NaN (their second operand).
                let x = _mm256_add_ps(col[j][c], emit[c]);
                let mut y = _mm256_min_ps(one, _mm256_max_ps(zero, x));
                if any_unlit {
                    y = _mm256_blendv_ps(y, load(&s[j].albedo[c]), unlit);
                }
                out[j][c] = store(y);
            }
        }
        out
    }
}

/// [`shade_lanes2`] and [`shade_lanes4`] in 512-bit registers: each pair of sets of
/// [`LANES`] side by side in one register of sixteen lanes (the first set in the low half),
/// and two such registers step by step side by side for four sets, operation by operation as
/// [`avx2::shade_lanes2`] and so as [`shade_lanes_portable`] (the same IEEE operations in
/// the same order, no fused multiply-add). Lane masks are mask registers here: a blend by a
/// mask and a zeroing move give the bits that the AVX2 kernel's blend and `and` give. Sets
/// that are not raised to one whole exponent together go to the AVX2 kernel.
#[cfg(target_arch = "x86_64")]
mod avx512 {
    use std::arch::x86_64::*;

    use glam::Vec3;

    use super::{incident_lanes, Lanes, LightKind, Shading, L, LANES};

    /// The two sets' lane arrays `a` (low half) and `b` (high half) as one register.
    #[target_feature(enable = "avx2,avx512f,avx512bw,avx512dq,avx512vl")]
    #[inline]
    fn load(a: &L, b: &L) -> __m512 {
        #[allow(unsafe_code)]
        // SAFETY: `a` and `b` are eight `f32`s each, what unaligned 256-bit loads read.
        unsafe {
            _mm512_insertf32x8::<1>(
                _mm512_castps256_ps512(_mm256_loadu_ps(a.as_ptr())),
                _mm256_loadu_ps(b.as_ptr()),
            )
        }
    }

    /// A register's two halves as lane arrays.
    #[target_feature(enable = "avx2,avx512f,avx512bw,avx512dq,avx512vl")]
    #[inline]
    fn store(v: __m512) -> [L; 2] {
        let mut a = [[0.0; LANES]; 2];
        #[allow(unsafe_code)]
        // SAFETY: `a` is sixteen `f32`s, what an unaligned 512-bit store writes.
        unsafe {
            _mm512_storeu_ps(a.as_mut_ptr().cast(), v);
        }
        a
    }

    /// `(a₀·b₀ + a₁·b₁) + a₂·b₂` per lane.
    #[target_feature(enable = "avx2,avx512f,avx512bw,avx512dq,avx512vl")]
    #[inline]
    fn dot(a: &[__m512; 3], b: &[__m512; 3]) -> __m512 {
        _mm512_add_ps(
            _mm512_add_ps(_mm512_mul_ps(a[0], b[0]), _mm512_mul_ps(a[1], b[1])),
            _mm512_mul_ps(a[2], b[2]),
        )
    }

    /// `super::normalize`, as `avx2::normalize`: `v · r` with `r = 1/√(v·v)` where that
    /// is finite and positive, else 0.
    #[target_feature(enable = "avx2,avx512f,avx512bw,avx512dq,avx512vl")]
    #[inline]
    fn normalize(v: [__m512; 3]) -> [__m512; 3] {
        let len = _mm512_sqrt_ps(dot(&v, &v));
        let inv = _mm512_div_ps(_mm512_set1_ps(1.0), len);
        let top = _mm512_set1_epi32(i32::MIN);
        let b = _mm512_xor_si512(
            _mm512_sub_epi32(_mm512_castps_si512(inv), _mm512_set1_epi32(1)),
            top,
        );
        let limit = _mm512_xor_si512(_mm512_set1_epi32(0x7f7f_ffff), top);
        let keep = _mm512_cmpgt_epi32_mask(limit, b);
        let r = _mm512_maskz_mov_ps(keep, inv);
        v.map(|c| _mm512_mul_ps(c, r))
    }

    /// [`super::shade_lanes2`] for two sets of lanes in one register.
    #[target_feature(enable = "avx2,avx512f,avx512bw,avx512dq,avx512vl")]
    pub(super) fn shade_lanes2(s: [&Lanes; 2], used: [usize; 2], sh: &Shading) -> [[L; 3]; 2] {
        let [out] = shade([s], [used], sh);
        out
    }

    /// [`super::shade_lanes4`]: four sets of lanes in two registers, whose chains of
    /// dependent operations the processor overlaps.
    #[target_feature(enable = "avx2,avx512f,avx512bw,avx512dq,avx512vl")]
    pub(super) fn shade_lanes4(s: [&Lanes; 4], used: [usize; 4], sh: &Shading) -> [[L; 3]; 4] {
        let pairs = [[s[0], s[1]], [s[2], s[3]]];
        let [[a, b], [c, d]] = shade(pairs, [[used[0], used[1]], [used[2], used[3]]], sh);
        [a, b, c, d]
    }

    /// The whole exponent that every used lane of the `M` pairs of sets is raised to by
    /// squaring, if there is one: [`super::same_int_exponent`] of each set, and one exponent
    /// for all, in a compare a pair. It asks for the bits of the first set's lane 0 in every
    /// used lane, as `same_int_exponent` asks of each set; sets of other bits but one
    /// exponent (0 and −0) go to the AVX2 kernel, which gives the same colours.
    #[target_feature(enable = "avx2,avx512f,avx512bw,avx512dq,avx512vl")]
    #[inline]
    fn one_int_exponent<const M: usize>(s: [[&Lanes; 2]; M], used: [[usize; 2]; M]) -> Option<u32> {
        let e = s[0][0].shininess[0];
        if used[0][0] == 0 || !((0.0..=1024.0).contains(&e) && (e as u32) as f32 == e) {
            return None;
        }
        let first = _mm512_set1_epi32(e.to_bits() as i32);
        let mut differ = 0;
        for m in 0..M {
            let bits = _mm512_castps_si512(load(&s[m][0].shininess, &s[m][1].shininess));
            let lanes = ((1u32 << used[m][0]) - 1) | (((1u32 << used[m][1]) - 1) << LANES);
            differ |= _mm512_mask_cmpneq_epi32_mask(lanes as u16, bits, first);
        }
        (differ == 0).then_some(e as u32)
    }

    /// The kernel for `M` pairs of sets, a register of sixteen lanes each, step by step side
    /// by side. Unless every used lane is raised to one whole exponent, each pair goes to
    /// the AVX2 kernel.
    #[target_feature(enable = "avx2,avx512f,avx512bw,avx512dq,avx512vl")]
    #[inline]
    fn shade<const M: usize>(
        s: [[&Lanes; 2]; M],
        used: [[usize; 2]; M],
        sh: &Shading,
    ) -> [[[L; 3]; 2]; M] {
        let Some(exponent) = one_int_exponent(s, used) else {
            let mut out = [[[[0.0; LANES]; 3]; 2]; M];
            for m in 0..M {
                out[m] = super::avx2::shade_lanes2(s[m], used[m], sh);
            }
            return out;
        };
        let zero = _mm512_setzero_ps();
        let one = _mm512_set1_ps(1.0);
        let each = |a: &[L; 3], b: &[L; 3]| [0, 1, 2].map(|c| load(&a[c], &b[c]));
        let ambient = _mm512_set1_ps(sh.ambient);
        let mut n = [[zero; 3]; M];
        let mut v = [[zero; 3]; M];
        let mut col = [[zero; 3]; M];
        for m in 0..M {
            let [a, b] = s[m];
            n[m] = normalize(each(&a.nrm, &b.nrm));
            let p = each(&a.p, &b.p);
            v[m] = normalize(std::array::from_fn(|c| {
                _mm512_sub_ps(_mm512_set1_ps(sh.eye[c]), p[c])
            }));
            col[m] = each(&a.albedo, &b.albedo).map(|x| _mm512_mul_ps(x, ambient));
        }
        for light in &sh.lights {
            let mut le = [([zero; 3], [zero; 3]); M];
            if light.kind == LightKind::Directional {
                // What `incident_lanes` gives a directional light, the same in every lane,
                // as broadcasts rather than through lane arrays on the stack.
                let (ld, ed) = (-light.direction, light.color);
                let b = |x: Vec3| [0, 1, 2].map(|c| _mm512_set1_ps(x[c]));
                le = [(b(ld), b(ed)); M];
            } else {
                for m in 0..M {
                    let (l0, e0) = incident_lanes(light, s[m][0], used[m][0]);
                    let (l1, e1) = incident_lanes(light, s[m][1], used[m][1]);
                    le[m] = (each(&l0, &l1), each(&e0, &e1));
                }
            }
            let mut ndl = [zero; M];
            let mut base = [zero; M];
            for m in 0..M {
                let l = &le[m].0;
                ndl[m] = dot(&n[m], l);
                let h = normalize(std::array::from_fn(|c| _mm512_add_ps(l[c], v[m][c])));
                // `max(x, 0)`: the second operand where either is NaN, as `f32::max`.
                base[m] = _mm512_max_ps(dot(&n[m], &h), zero);
            }
            let (mut k, mut spec) = (exponent, [one; M]);
            while k > 0 {
                for m in 0..M {
                    if k & 1 == 1 {
                        spec[m] = _mm512_mul_ps(spec[m], base[m]);
                    }
                    base[m] = _mm512_mul_ps(base[m], base[m]);
                }
                k >>= 1;
            }
            for m in 0..M {
                let [a, b] = s[m];
                let (kd, ks, km) = (load(&a.kd, &b.kd), load(&a.ks, &b.ks), load(&a.km, &b.km));
                let spec_cosine = load(&a.spec_cosine, &b.spec_cosine);
                let spec_cosine = _mm512_cmp_ps_mask::<_CMP_NEQ_OQ>(spec_cosine, zero);
                let (e, ndl) = (&le[m].1, ndl[m]);
                let spec = _mm512_mul_ps(spec[m], _mm512_mask_blend_ps(spec_cosine, one, ndl));
                let lit = _mm512_cmp_ps_mask::<_CMP_GT_OQ>(ndl, zero);
                let albedo = each(&a.albedo, &b.albedo);
                for c in 0..3 {
                    let x = albedo[c];
                    let d = _mm512_mul_ps(_mm512_mul_ps(_mm512_mul_ps(kd, x), e[c]), ndl);
                    let sp = _mm512_mul_ps(
                        _mm512_mul_ps(_mm512_add_ps(ks, _mm512_mul_ps(km, x)), e[c]),
                        spec,
                    );
                    let d = _mm512_maskz_mov_ps(lit, d);
                    let sp = _mm512_maskz_mov_ps(lit, sp);
                    col[m][c] = _mm512_add_ps(_mm512_add_ps(col[m][c], d), sp);
                }
            }
        }
        let mut out = [[[[0.0; LANES]; 3]; 2]; M];
        for m in 0..M {
            let [a, b] = s[m];
            let emit = each(&a.emit, &b.emit);
            let unlit = _mm512_cmp_ps_mask::<_CMP_NEQ_OQ>(load(&a.unlit, &b.unlit), zero);
            let albedo = (unlit != 0).then(|| each(&a.albedo, &b.albedo));
            for c in 0..3 {
                // `clamp(x, 0, 1)`, NaN kept: `max(0, x)` and `min(1, x)` return `x` when
                // it is NaN (their second operand).
                let x = _mm512_add_ps(col[m][c], emit[c]);
                let mut y = _mm512_min_ps(one, _mm512_max_ps(zero, x));
                if let Some(a) = &albedo {
                    y = _mm512_mask_blend_ps(unlit, y, a[c]);
                }
                let [lo, hi] = store(y);
                out[m][0][c] = lo;
                out[m][1][c] = hi;
            }
        }
        out
    }
}

#[cfg(test)]
#[path = "shade_tests.rs"]
mod tests;
