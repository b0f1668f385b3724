//! Surface materials: what the shading stage needs to know about a triangle's surface, and
//! how glTF's metallic-roughness materials map onto the renderer's Blinn-Phong.
//!
//! # The surface at a shading point
//!
//! ```text
//! base   = color_factor · texture(base_texture) · vertex colour      (RGBA, linear 0–1)
//! albedo = base.rgb
//! emit   = emissive · texture(emissive_texture).rgb
//! ```
//!
//! A texture that is absent counts as white, as does an absent `COLOR_0`. glTF's base-colour
//! and emissive textures are decoded from sRGB ([`crate::ColorSpace::Srgb`]); glTF's factors
//! and the renderer's arithmetic are linear. TOML materials use the same formulas with the
//! colours taken as stored (no gamma).
//!
//! # Blinn-Phong terms
//!
//! ```text
//! colour = albedo · ambient
//!        + Σ_lights kd · albedo · E · max(N·L, 0)
//!        + Σ_lights (N·L > 0 ? (ks + km · albedo) · E · max(N·H, 0)^shininess · c : 0)
//!        + emit
//! c = N·L for glTF materials (`spec_cosine`), 1 for TOML ones (the rendering spec's form)
//! ```
//!
//! TOML objects have `kd = 1`, `km = 0`, their own `ks` and `shininess`: exactly the
//! rendering spec's formula. glTF's metallic `m` and roughness `r` map monotonically
//! ([`Material::metallic_roughness`]):
//!
//! ```text
//! α = r²,  shininess n = round(clamp(2/α² − 2, 1, 1024))    (Blinn-Phong ≈ Beckmann/GGX α)
//! kd = 1 − m                                                 metals have no diffuse
//! ks = 0.04 · (1 − m) · (n + 8)/8                            dielectric F0 = 4 %, white
//! km = m · (n + 8)/8                                         metal F0 = the albedo
//! ```
//!
//! `(n + 8)/8` is the normalisation of the Blinn-Phong lobe (the energy of a sharper lobe is
//! concentrated, not lost), and the specular term is weighted by `N·L` so that rough
//! surfaces have no hard terminator. Rougher ⇒ smaller `n` (broader, dimmer highlight);
//! more metallic ⇒ less diffuse, more albedo-coloured specular. The exponent is rounded so
//! that the shading stage's exponentiation by squaring applies.

#![warn(missing_docs)]

use glam::{Vec2, Vec3, Vec4};

use crate::simd::{Isa, Portable};
use crate::texture::{Sampler, Texture, UvLanes, UvTransform};

/// How a surface's alpha is used (glTF `alphaMode`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum AlphaMode {
    /// Alpha is ignored: the surface is opaque.
    #[default]
    Opaque,
    /// A sample is drawn when `alpha ≥ cutoff` and discarded otherwise (glTF `MASK`,
    /// `alphaCutoff`, default 0.5). Tested per sample, so antialiasing smooths the cut edge.
    Mask(f32),
    /// Composited over what is behind: `out = α · colour + (1 − α) · behind` (glTF `BLEND`).
    Blend,
}

/// A texture as a material uses it: which image (an index into the frame's texture table),
/// the sampler, `KHR_texture_transform`, and which UV set (0 or 1: `TEXCOORD_0`/`_1`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TextureRef {
    /// Index into the frame's texture table.
    pub texture: u32,
    /// Wrap modes and filters.
    pub sampler: Sampler,
    /// `KHR_texture_transform` (the identity without it).
    pub transform: UvTransform,
    /// The UV set: 0 or 1.
    pub tex_coord: u8,
}

/// How a triangle is shaded (see the module docs for the formulas).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Base colour factor, RGB 0–1.
    pub color: Vec3,
    /// Base colour factor, alpha.
    pub alpha: f32,
    /// Weight of the diffuse term.
    pub kd: f32,
    /// White specular weight.
    pub ks: f32,
    /// Albedo-coloured (metallic) specular weight.
    pub km: f32,
    /// Blinn-Phong exponent, at least 0.
    pub shininess: f32,
    /// Weight the specular term by `N·L` (glTF materials).
    pub spec_cosine: bool,
    /// Write the base colour unchanged (TOML `unlit`, `KHR_materials_unlit`).
    pub unlit: bool,
    /// Emitted light, linear RGB.
    pub emissive: Vec3,
    /// Multiplies the base colour (RGBA).
    pub base_texture: Option<TextureRef>,
    /// Multiplies `emissive` (RGB).
    pub emissive_texture: Option<TextureRef>,
    /// How alpha is used.
    pub alpha_mode: AlphaMode,
    /// Multiply the base colour by the vertex colour (glTF `COLOR_0`, linear).
    pub vertex_color: bool,
}

impl Material {
    /// A TOML object's material: the rendering spec's Blinn-Phong with a flat colour.
    #[must_use]
    pub fn flat(color: Vec3, ks: f32, shininess: f32, unlit: bool) -> Material {
        Material {
            color,
            alpha: 1.0,
            kd: 1.0,
            ks,
            km: 0.0,
            shininess,
            spec_cosine: false,
            unlit,
            emissive: Vec3::ZERO,
            base_texture: None,
            emissive_texture: None,
            alpha_mode: AlphaMode::Opaque,
            vertex_color: false,
        }
    }

    /// A glTF metallic-roughness material with base colour factor `base` (linear RGBA),
    /// `metallic` and `roughness` (clamped to [0, 1]; see the module docs for the mapping).
    #[must_use]
    pub fn metallic_roughness(base: Vec4, metallic: f32, roughness: f32) -> Material {
        let (kd, ks, km, shininess) = blinn_phong_terms(metallic, roughness);
        Material {
            color: base.truncate(),
            alpha: base.w,
            kd,
            ks,
            km,
            shininess,
            spec_cosine: true,
            ..Material::flat(Vec3::ONE, 0.0, 1.0, false)
        }
    }

    /// Whether shading this material reads per-vertex attributes beyond position and
    /// normal (UVs, colours).
    #[must_use]
    pub fn reads_attributes(&self) -> bool {
        self.vertex_color || self.base_texture.is_some() || self.emissive_texture.is_some()
    }
}

/// `(kd, ks, km, shininess)` for metallic `m` and roughness `r` (module docs).
#[must_use]
pub fn blinn_phong_terms(metallic: f32, roughness: f32) -> (f32, f32, f32, f32) {
    let m = if metallic.is_nan() {
        1.0
    } else {
        metallic.clamp(0.0, 1.0)
    };
    let r = if roughness.is_nan() {
        1.0
    } else {
        roughness.clamp(0.0, 1.0)
    };
    let a = r * r;
    let n = if a == 0.0 {
        1024.0
    } else {
        (2.0 / (a * a) - 2.0).clamp(1.0, 1024.0).round()
    };
    let norm = (n + 8.0) / 8.0;
    (1.0 - m, 0.04 * (1.0 - m) * norm, m * norm, n)
}

/// The interpolated vertex attributes at a shading point: the two UV sets with their
/// screen-space derivatives (per pixel), and the vertex colour (linear RGBA; white without
/// `COLOR_0`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attributes {
    /// `TEXCOORD_0`, `TEXCOORD_1`.
    pub uv: [Vec2; 2],
    /// `∂uv/∂x` per UV set (per pixel to the right).
    pub duv_dx: [Vec2; 2],
    /// `∂uv/∂y` per UV set (per pixel down).
    pub duv_dy: [Vec2; 2],
    /// Vertex colour, linear RGBA.
    pub color: Vec4,
}

impl Material {
    /// `(base, emit)`: `base = color_factor · texture · vertex colour` (RGBA) and
    /// `emit = emissive · texture` at a point with attributes `a` (whose colour is white
    /// unless the material has `vertex_color`); `textures` is the frame's texture table.
    /// `Material::base_and_emit_lanes` with one lane.
    #[must_use]
    pub fn base_and_emit(&self, a: &Attributes, textures: &[Texture]) -> (Vec4, Vec3) {
        let a = AttributeLanes::from(a);
        let (mut base, mut emit) = ([[0.0; 1]; 4], [[0.0; 1]; 3]);
        self.base_and_emit_lanes(Portable, &a, textures, 1, &mut base, &mut emit);
        (
            Vec4::from_array(base.map(|c| c[0])),
            Vec3::from_array(emit.map(|c| c[0])),
        )
    }

    /// The base alpha alone (for the alpha test of `MASK` materials).
    #[must_use]
    pub fn alpha_at(&self, a: &Attributes, textures: &[Texture]) -> f32 {
        let mut base = [[0.0; 1]; 4];
        self.base_lanes(Portable, &AttributeLanes::from(a), textures, 1, &mut base);
        base[3][0]
    }
}

/// [`Attributes`] of `N` shading points, structure of arrays: the UV sets that the
/// material reads ([`Material::uv_sets`]; the others may stay zero), and the vertex colour
/// when it has `vertex_color`.
#[derive(Clone, Copy)]
pub(super) struct AttributeLanes<const N: usize> {
    pub(super) uv: [UvLanes<N>; 2],
    pub(super) color: [[f32; N]; 4],
}

impl<const N: usize> AttributeLanes<N> {
    /// All zero.
    pub(super) const ZERO: AttributeLanes<N> = AttributeLanes {
        uv: [UvLanes::ZERO; 2],
        color: [[0.0; N]; 4],
    };

    /// Lane `i` set to lane `j` of `a`.
    #[inline(always)]
    pub(super) fn copy_lane<const M: usize>(&mut self, i: usize, a: &AttributeLanes<M>, j: usize) {
        self.copy_used(i, a, j, 0b11, true);
    }

    /// Lane `i` set to lane `j` of `a` in the UV sets `sets` (bit `k` for set `k`) and, when
    /// `color`, the colour: what a material with those [`Material::uv_sets`] and
    /// `vertex_color` reads; the rest of the lane is left as it is.
    #[inline(always)]
    pub(super) fn copy_used<const M: usize>(
        &mut self,
        i: usize,
        a: &AttributeLanes<M>,
        j: usize,
        sets: u8,
        color: bool,
    ) {
        for (k, (o, a)) in self.uv.iter_mut().zip(&a.uv).enumerate() {
            if sets & (1 << k) != 0 {
                o.set_lane(i, a, j);
            }
        }
        if color {
            for c in 0..4 {
                self.color[c][i] = a.color[c][j];
            }
        }
    }
}

impl From<&Attributes> for AttributeLanes<1> {
    fn from(a: &Attributes) -> AttributeLanes<1> {
        AttributeLanes {
            uv: [0, 1].map(|k| UvLanes {
                u: [a.uv[k].x],
                v: [a.uv[k].y],
                dudx: [a.duv_dx[k].x],
                dvdx: [a.duv_dx[k].y],
                dudy: [a.duv_dy[k].x],
                dvdy: [a.duv_dy[k].y],
            }),
            color: a.color.to_array().map(|c| [c]),
        }
    }
}

impl Material {
    /// The UV sets that shading reads: bit `k` for `TEXCOORD_k`.
    #[must_use]
    pub(super) fn uv_sets(&self) -> u8 {
        [self.base_texture, self.emissive_texture]
            .iter()
            .flatten()
            .fold(0, |bits, t| bits | 1 << t.tex_coord.min(1))
    }

    /// The base (its first `C` channels: RGB, or RGBA) and the emission of the first
    /// `count` of `N` shading points side by side (the module docs' formulas, lane by lane).
    /// Lanes past `count` hold anything.
    #[inline(always)]
    pub(super) fn base_and_emit_lanes<I: Isa, const N: usize, const C: usize>(
        &self,
        isa: I,
        a: &AttributeLanes<N>,
        textures: &[Texture],
        count: usize,
        base: &mut [[f32; N]; C],
        emit: &mut [[f32; N]; 3],
    ) {
        self.base_lanes(isa, a, textures, count, base);
        for c in 0..3 {
            emit[c] = [self.emissive[c]; N];
        }
        if let Some(t) = &self.emissive_texture {
            if self.emissive != Vec3::ZERO {
                sample_lanes(isa, t, a, textures, count, emit);
            }
        }
    }

    /// The first `C` channels of the base: `color_factor · vertex colour · texture`.
    #[inline(always)]
    fn base_lanes<I: Isa, const N: usize, const C: usize>(
        &self,
        isa: I,
        a: &AttributeLanes<N>,
        textures: &[Texture],
        count: usize,
        base: &mut [[f32; N]; C],
    ) {
        let factor = self.color.extend(self.alpha);
        for c in 0..C {
            base[c] = [factor[c]; N];
        }
        if self.vertex_color {
            for c in 0..C {
                for j in 0..N {
                    base[c][j] *= a.color[c][j];
                }
            }
        }
        if let Some(t) = &self.base_texture {
            sample_lanes(isa, t, a, textures, count, base);
        }
    }
}

/// Multiplies `into` by the first `C` channels of texture reference `t` at each lane: the UV
/// set it names, after its transform, at the level of detail of the transformed
/// derivatives. A texture index past the table reads white (`x · 1 = x`: nothing to do).
#[inline(always)]
fn sample_lanes<I: Isa, const N: usize, const C: usize>(
    isa: I,
    t: &TextureRef,
    a: &AttributeLanes<N>,
    textures: &[Texture],
    count: usize,
    into: &mut [[f32; N]; C],
) {
    let Some(tex) = textures.get(t.texture as usize) else {
        return;
    };
    let uv = &a.uv[usize::from(t.tex_coord.min(1))];
    let mut s = [[0.0; N]; C];
    if t.transform.is_identity() {
        tex.sample_lanes(isa, &t.sampler, uv, count, &mut s);
    } else {
        tex.sample_lanes(isa, &t.sampler, &t.transform.apply_lanes(uv), count, &mut s);
    }
    for c in 0..C {
        for j in 0..N {
            into[c][j] *= s[c][j];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::texture::{ColorSpace, Filter, Wrap};

    #[test]
    fn mapping_is_monotone_and_hits_its_ends() {
        // Rougher: smaller exponent (non-increasing), from 1024 down to 1.
        let mut prev = f32::INFINITY;
        for i in 0..=100 {
            let r = i as f32 / 100.0;
            let (_, _, _, n) = blinn_phong_terms(0.0, r);
            assert!(n <= prev, "r = {r}: {n} > {prev}");
            assert!((1.0..=1024.0).contains(&n));
            prev = n;
        }
        assert_eq!(blinn_phong_terms(0.0, 0.0).3, 1024.0);
        assert_eq!(blinn_phong_terms(0.0, 1.0).3, 1.0);
        // r = ½: α = ¼, 2/α² − 2 = 30.
        assert_eq!(blinn_phong_terms(0.0, 0.5).3, 30.0);
        // More metallic: less diffuse and white specular, more albedo specular.
        let mut last = blinn_phong_terms(0.0, 0.5);
        for i in 1..=10 {
            let t = blinn_phong_terms(i as f32 / 10.0, 0.5);
            assert!(t.0 < last.0 && t.1 < last.1 && t.2 > last.2);
            last = t;
        }
        // Dielectric: kd 1, 4 % specular times the normalisation; metal: no diffuse.
        let (kd, ks, km, n) = blinn_phong_terms(0.0, 1.0);
        assert_eq!((kd, km, n), (1.0, 0.0, 1.0));
        assert!((ks - 0.04 * 9.0 / 8.0).abs() < 1e-7);
        let (kd, ks, km, _) = blinn_phong_terms(1.0, 1.0);
        assert_eq!((kd, ks), (0.0, 0.0));
        assert!((km - 9.0 / 8.0).abs() < 1e-7);
        // NaN and out-of-range inputs are clamped, never propagated.
        let t = blinn_phong_terms(f32::NAN, 7.0);
        assert!(t.0.is_finite() && t.1.is_finite() && t.2.is_finite() && t.3 == 1.0);
    }

    fn attrs(uv: Vec2, color: Vec4) -> Attributes {
        Attributes {
            uv: [uv, Vec2::ZERO],
            duv_dx: [Vec2::ZERO; 2],
            duv_dy: [Vec2::ZERO; 2],
            color,
        }
    }

    #[test]
    fn albedo_is_the_product_of_factor_texture_and_vertex_colour() {
        // A 2 × 1 texture: left texel sRGB 188 (linear ≈ ½), alpha 128; right white.
        let tex = Texture::from_rgba8(
            2,
            1,
            vec![[188, 188, 188, 128], [255, 255, 255, 255]],
            ColorSpace::Srgb,
        );
        let nearest = Sampler {
            wrap_s: Wrap::ClampToEdge,
            wrap_t: Wrap::ClampToEdge,
            mag: Filter::Nearest,
            min: Filter::Nearest,
            mip: None,
        };
        let mut m = Material::metallic_roughness(Vec4::new(0.5, 1.0, 1.0, 0.8), 0.0, 1.0);
        m.base_texture = Some(TextureRef {
            texture: 0,
            sampler: nearest,
            transform: UvTransform::IDENTITY,
            tex_coord: 0,
        });
        m.vertex_color = true;
        let texels = [tex];
        let vc = Vec4::new(1.0, 0.25, 1.0, 1.0);
        let (base, _) = m.base_and_emit(&attrs(Vec2::new(0.25, 0.5), vc), &texels);
        let lin = crate::texture::srgb_to_linear(188.0 / 255.0);
        let want = Vec4::new(0.5 * lin, 0.25 * lin, lin, 0.8 * 128.0 / 255.0);
        assert!((base - want).abs().max_element() < 1e-6, "{base:?}");
        assert!((m.alpha_at(&attrs(Vec2::new(0.25, 0.5), vc), &texels) - want.w).abs() < 1e-6);
        // The right texel is white: the factor times the vertex colour.
        let (base, _) = m.base_and_emit(&attrs(Vec2::new(0.75, 0.5), vc), &texels);
        assert!((base - Vec4::new(0.5, 0.25, 1.0, 0.8)).abs().max_element() < 1e-6);
        // Without `vertex_color` the vertex colour is not read.
        let mut plain = m;
        plain.vertex_color = false;
        let (base, _) = plain.base_and_emit(&attrs(Vec2::new(0.75, 0.5), vc), &texels);
        assert!((base - Vec4::new(0.5, 1.0, 1.0, 0.8)).abs().max_element() < 1e-6);
        // texCoord = 1 reads the second UV set.
        let mut m1 = m;
        m1.base_texture.as_mut().unwrap().tex_coord = 1;
        let mut a = attrs(Vec2::new(0.75, 0.5), Vec4::ONE);
        a.uv[1] = Vec2::new(0.25, 0.5);
        assert!((m1.base_and_emit(&a, &texels).0.x - 0.5 * lin).abs() < 1e-6);
        // Emission: factor times texture; no texture, the factor.
        let mut e = Material::metallic_roughness(Vec4::ONE, 0.0, 1.0);
        e.emissive = Vec3::new(1.0, 0.5, 0.0);
        assert_eq!(e.base_and_emit(&a, &texels).1, Vec3::new(1.0, 0.5, 0.0));
        e.emissive_texture = m.base_texture;
        let got = e
            .base_and_emit(&attrs(Vec2::new(0.25, 0.5), Vec4::ONE), &texels)
            .1;
        assert!((got - Vec3::new(lin, 0.5 * lin, 0.0)).abs().max_element() < 1e-6);
    }
}
