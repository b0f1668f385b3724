//! Shading: Blinn-Phong, as a scalar formula (the oracle) and as one kernel over the lane
//! types of [`crate::simd`] (`kernel.rs`), fed by runs and by the edge-pixel [`Batch`]
//! (`batch.rs`).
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
//! fields, structure of arrays). A new shading input is a field of both (and of
//! [`Shading`] when it is per frame); a new term is written once, in `kernel.rs`, with its
//! scalar form in [`blinn_phong`]. The resolve stage fills lanes in two ways: a run of up to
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

use super::light::{LightKind, PunctualLight};
use super::material::Material;
use crate::simd::{pow, L, LANES};

mod batch;
mod kernel;

pub(super) use batch::Batch;
pub(super) use kernel::{shade_lanes, shade_lanes2, shade_lanes4};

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

/// The inputs of [`shade_lanes`]: up to [`LANES`] shading points, structure of arrays.
#[derive(Clone, Copy)]
pub(in crate::raster) struct Lanes {
    /// World position and (unnormalised) normal.
    pub(in crate::raster) p: [L; 3],
    pub(in crate::raster) nrm: [L; 3],
    /// Albedo and emission after textures.
    pub(in crate::raster) albedo: [L; 3],
    pub(in crate::raster) emit: [L; 3],
    /// The material's terms per lane.
    pub(in crate::raster) kd: L,
    pub(in crate::raster) ks: L,
    pub(in crate::raster) km: L,
    pub(in crate::raster) shininess: L,
    /// 1 where the specular term is weighted by `N·L`, else 0.
    pub(in crate::raster) spec_cosine: L,
    /// 1 where the albedo is written unchanged (unlit), else 0.
    pub(in crate::raster) unlit: L,
}

impl Lanes {
    pub(in crate::raster) const fn new() -> Lanes {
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
    pub(in crate::raster) fn set_terms(&mut self, m: &Material) {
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
    pub(super) fn set_lane_terms(&mut self, i: usize, t: [f32; 4], spec_cosine: bool, unlit: bool) {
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
pub(super) fn mask(flag: bool) -> f32 {
    if flag {
        1.0
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests;
