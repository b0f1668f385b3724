//! glTF materials, textures, samplers and images → the shading stage's [`Material`]s and
//! decoded [`Texture`]s.
//!
//! | glTF | flipbook |
//! |---|---|
//! | `baseColorFactor` (linear) × `baseColorTexture` (sRGB) × `COLOR_0` (linear) | albedo and alpha |
//! | `metallicFactor`, `roughnessFactor` | Blinn-Phong terms by [`crate::blinn_phong_terms`] |
//! | `emissiveFactor` × `emissiveTexture` (sRGB), `KHR_materials_emissive_strength` | added light |
//! | `alphaMode`, `alphaCutoff` (default 0.5) | [`AlphaMode`] |
//! | `doubleSided` | no culling, back faces lit with the flipped normal |
//! | `KHR_materials_unlit` | the albedo unchanged |
//! | `KHR_texture_transform` (`offset`, `rotation`, `scale`, `texCoord`) | [`UvTransform`] |
//! | sampler `magFilter`, `minFilter`, `wrapS`, `wrapT` | [`Sampler`] (undefined filters: bilinear / trilinear) |
//! | `metallicRoughnessTexture`, `normalTexture`, `occlusionTexture` | ignored (factors only, interpolated normals) |
//!
//! Each image is decoded once per colour space it is used in, and only when a material uses
//! it. A primitive without a material gets the specification's default material (white,
//! metallic 1, roughness 1), which [`MaterialTable::material_index`] appends.

use std::collections::HashMap;

use glam::{Vec3, Vec4};
use serde::Deserialize;
use serde_json::{Map, Value};

use crate::raster::{AlphaMode, Material, TextureRef};
use crate::texture::{ColorSpace, Filter, Sampler, Texture, TextureError, UvTransform, Wrap};

/// Why a material, texture, sampler or image cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum MaterialError {
    /// A property with a wrong value: its path (`materials[2].alphaMode`) and the problem.
    #[error("{path}: {message}")]
    Property {
        /// Where in the JSON.
        path: String,
        /// What is wrong, and what to do.
        message: String,
    },
    /// An image that cannot be decoded or is too large.
    #[error("images[{index}]")]
    Image {
        /// Index into `images`.
        index: usize,
        /// Why it cannot be decoded.
        #[source]
        source: TextureError,
    },
    /// An `EXT_texture_webp` image that cannot be decoded or is too large.
    #[error("images[{index}]")]
    Webp {
        /// Index into `images`.
        index: usize,
        /// Why it cannot be decoded.
        #[source]
        source: super::compressed::webp::WebpError,
    },
    /// An image whose bytes cannot be read (its URI or buffer view).
    #[error("images[{index}]: cannot read its data")]
    ImageData {
        /// Index into `images`.
        index: usize,
        /// Why its bytes cannot be read.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
}

fn prop(path: impl Into<String>, message: impl Into<String>) -> MaterialError {
    MaterialError::Property {
        path: path.into(),
        message: message.into(),
    }
}

/// `images[i]` as the file gives it.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(rename_all = "camelCase", default)]
pub struct RawImage {
    /// A `data:` URI or a path relative to the asset.
    pub uri: Option<String>,
    /// A buffer view holding the encoded image (GLB).
    pub buffer_view: Option<usize>,
    /// `image/png` or `image/jpeg` (the bytes' signature decides).
    pub mime_type: Option<String>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(rename_all = "camelCase", default)]
struct RawMaterial {
    pbr_metallic_roughness: Option<RawPbr>,
    emissive_factor: Option<[f32; 3]>,
    emissive_texture: Option<RawTextureInfo>,
    alpha_mode: Option<String>,
    alpha_cutoff: Option<f32>,
    double_sided: bool,
    extensions: Option<Map<String, Value>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(rename_all = "camelCase", default)]
struct RawPbr {
    base_color_factor: Option<[f32; 4]>,
    base_color_texture: Option<RawTextureInfo>,
    metallic_factor: Option<f32>,
    roughness_factor: Option<f32>,
}

#[derive(Debug, Deserialize)]
#[serde(rename_all = "camelCase")]
struct RawTextureInfo {
    index: usize,
    #[serde(default)]
    tex_coord: Option<u32>,
    #[serde(default)]
    extensions: Option<RawTextureInfoExtensions>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(default)]
struct RawTextureInfoExtensions {
    #[serde(rename = "KHR_texture_transform")]
    transform: Option<RawTransform>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(rename_all = "camelCase", default)]
struct RawTransform {
    offset: Option<[f32; 2]>,
    rotation: Option<f32>,
    scale: Option<[f32; 2]>,
    tex_coord: Option<u32>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(default)]
struct RawTexture {
    sampler: Option<usize>,
    source: Option<usize>,
    /// `EXT_texture_webp`'s `source`, used before the plain one.
    extensions: Option<Map<String, Value>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(rename_all = "camelCase", default)]
struct RawSampler {
    mag_filter: Option<u32>,
    min_filter: Option<u32>,
    wrap_s: Option<u32>,
    wrap_t: Option<u32>,
}

/// The file's materials as the shading stage uses them, and the textures they read.
#[derive(Debug, Default)]
pub struct MaterialTable {
    /// `materials[i]` is the file's material `i`; the default material, when some primitive
    /// needs it, comes last.
    pub materials: Vec<Material>,
    /// Whether material `i` is double-sided (drawn without back-face culling).
    pub double_sided: Vec<bool>,
    /// The textures that [`TextureRef::texture`] indexes.
    pub textures: Vec<Texture>,
    /// What was ignored, once per kind (for one warning).
    pub ignored: Vec<String>,
    default_index: Option<u32>,
}

/// The arrays of a glTF document that materials read.
#[derive(Debug, Clone, Copy)]
pub struct MaterialSource<'a> {
    /// `materials`.
    pub materials: &'a [Value],
    /// `textures`.
    pub textures: &'a [Value],
    /// `samplers`.
    pub samplers: &'a [Value],
    /// `images`.
    pub images: &'a [Value],
}

fn parse<T: for<'de> Deserialize<'de>>(v: &Value, path: &str) -> Result<T, MaterialError> {
    T::deserialize(v).map_err(|e| prop(path, format!("{e} (see the glTF 2.0 schema)")))
}

fn finite(values: &[f32], path: &str) -> Result<(), MaterialError> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(prop(path, "must be finite numbers"))
    }
}

impl MaterialTable {
    /// Reads every material of `src`, decoding the images they use; `image_bytes` returns
    /// the encoded bytes of image `i` (its `uri` or `bufferView`).
    pub fn read(
        src: MaterialSource<'_>,
        mut image_bytes: impl FnMut(usize, &RawImage) -> Result<Vec<u8>, MaterialError>,
    ) -> Result<MaterialTable, MaterialError> {
        let mut table = MaterialTable::default();
        let mut decoded: HashMap<(usize, ColorSpace), u32> = HashMap::new();
        for (i, v) in src.materials.iter().enumerate() {
            let at = format!("materials[{i}]");
            let raw: RawMaterial = parse(v, &at)?;
            let pbr = raw.pbr_metallic_roughness.unwrap_or_default();
            let base = pbr.base_color_factor.unwrap_or([1.0; 4]);
            finite(&base, &format!("{at}.pbrMetallicRoughness.baseColorFactor"))?;
            let metallic = pbr.metallic_factor.unwrap_or(1.0);
            let roughness = pbr.roughness_factor.unwrap_or(1.0);
            finite(
                &[metallic, roughness],
                &format!("{at}.pbrMetallicRoughness"),
            )?;
            let mut m = Material::metallic_roughness(Vec4::from(base), metallic, roughness);
            let ext = raw.extensions.unwrap_or_default();
            let strength = match ext.get("KHR_materials_emissive_strength") {
                Some(e) => e
                    .get("emissiveStrength")
                    .and_then(Value::as_f64)
                    .unwrap_or(1.0) as f32,
                None => 1.0,
            };
            let emissive = raw.emissive_factor.unwrap_or([0.0; 3]);
            finite(&emissive, &format!("{at}.emissiveFactor"))?;
            m.emissive = Vec3::from(emissive) * strength;
            m.unlit = ext.contains_key("KHR_materials_unlit");
            m.alpha_mode = match raw.alpha_mode.as_deref().unwrap_or("OPAQUE") {
                "OPAQUE" => AlphaMode::Opaque,
                "MASK" => {
                    let c = raw.alpha_cutoff.unwrap_or(0.5);
                    if !(c.is_finite() && c >= 0.0) {
                        return Err(prop(format!("{at}.alphaCutoff"), "must be ≥ 0"));
                    }
                    AlphaMode::Mask(c)
                }
                "BLEND" => AlphaMode::Blend,
                other => {
                    return Err(prop(
                        format!("{at}.alphaMode"),
                        format!("`{other}` is not OPAQUE, MASK or BLEND"),
                    ))
                }
            };
            let mut slot = |info: &Option<RawTextureInfo>, what: &str, space| match info {
                None => Ok(None),
                Some(info) => table.texture_ref(
                    info,
                    &format!("{at}.{what}"),
                    space,
                    src,
                    &mut decoded,
                    &mut image_bytes,
                ),
            };
            m.base_texture = slot(
                &pbr.base_color_texture,
                "pbrMetallicRoughness.baseColorTexture",
                ColorSpace::Srgb,
            )?;
            if m.emissive != Vec3::ZERO {
                m.emissive_texture =
                    slot(&raw.emissive_texture, "emissiveTexture", ColorSpace::Srgb)?;
            }
            for (key, what) in [
                ("normalTexture", "normal textures"),
                ("occlusionTexture", "occlusion textures"),
            ] {
                if v.get(key).is_some() {
                    table.ignore(what);
                }
            }
            if v.get("pbrMetallicRoughness")
                .and_then(|p| p.get("metallicRoughnessTexture"))
                .is_some()
            {
                table.ignore("metallic-roughness textures (the factors are used)");
            }
            table.materials.push(m);
            table.double_sided.push(raw.double_sided);
        }
        Ok(table)
    }

    /// The shading material of a primitive with glTF material `index` (`None`: the default
    /// material, appended on first use), or `None` when the index does not exist.
    pub fn material_index(&mut self, index: Option<usize>) -> Option<u32> {
        match index {
            Some(i) if i < self.double_sided.len() => Some(i as u32),
            Some(_) => None,
            None => Some(*self.default_index.get_or_insert_with(|| {
                self.materials
                    .push(Material::metallic_roughness(Vec4::ONE, 1.0, 1.0));
                self.double_sided.push(false);
                (self.materials.len() - 1) as u32
            })),
        }
    }

    fn ignore(&mut self, what: &str) {
        if !self.ignored.iter().any(|w| w == what) {
            self.ignored.push(what.to_string());
        }
    }

    /// A texture info → a texture reference, decoding its image in `space` on first use.
    /// A `texCoord` past 1 (flipbook reads `TEXCOORD_0` and `_1`) drops the texture.
    fn texture_ref(
        &mut self,
        info: &RawTextureInfo,
        at: &str,
        space: ColorSpace,
        src: MaterialSource<'_>,
        decoded: &mut HashMap<(usize, ColorSpace), u32>,
        image_bytes: &mut impl FnMut(usize, &RawImage) -> Result<Vec<u8>, MaterialError>,
    ) -> Result<Option<TextureRef>, MaterialError> {
        let tv = src.textures.get(info.index).ok_or_else(|| {
            prop(
                format!("{at}.index"),
                format!(
                    "texture {} does not exist (the file has {})",
                    info.index,
                    src.textures.len()
                ),
            )
        })?;
        let tat = format!("textures[{}]", info.index);
        let tex: RawTexture = parse(tv, &tat)?;
        let Some(image) = super::compressed::texture_source(tex.extensions.as_ref()).or(tex.source)
        else {
            // A texture whose only source is an extension (KTX2) that is not read.
            self.ignore("textures without a PNG, JPEG or WebP `source`");
            return Ok(None);
        };
        let iv = src.images.get(image).ok_or_else(|| {
            prop(
                format!("{tat}.source"),
                format!(
                    "image {image} does not exist (the file has {})",
                    src.images.len()
                ),
            )
        })?;
        let sampler = match tex.sampler {
            None => Sampler::default(),
            Some(s) => {
                let sv = src.samplers.get(s).ok_or_else(|| {
                    prop(
                        format!("{tat}.sampler"),
                        format!(
                            "sampler {s} does not exist (the file has {})",
                            src.samplers.len()
                        ),
                    )
                })?;
                sampler(
                    &parse(sv, &format!("samplers[{s}]"))?,
                    &format!("samplers[{s}]"),
                )?
            }
        };
        let tr = info.extensions.as_ref().and_then(|e| e.transform.as_ref());
        let tex_coord = tr.and_then(|t| t.tex_coord).or(info.tex_coord).unwrap_or(0);
        if tex_coord > 1 {
            self.ignore("textures on TEXCOORD_2 and above");
            return Ok(None);
        }
        let transform = match tr {
            None => UvTransform::IDENTITY,
            Some(t) => {
                let offset = t.offset.unwrap_or([0.0; 2]);
                let rotation = t.rotation.unwrap_or(0.0);
                let scale = t.scale.unwrap_or([1.0; 2]);
                finite(
                    &[offset[0], offset[1], rotation, scale[0], scale[1]],
                    &format!("{at}.extensions.KHR_texture_transform"),
                )?;
                UvTransform::new(offset, rotation, scale)
            }
        };
        let texture = match decoded.get(&(image, space)) {
            Some(&t) => t,
            None => {
                let raw: RawImage = parse(iv, &format!("images[{image}]"))?;
                let bytes = image_bytes(image, &raw)?;
                let t = if super::compressed::webp::is_webp(&bytes) {
                    let (w, h, texels) =
                        super::compressed::webp::decode(&bytes).map_err(|source| {
                            MaterialError::Webp {
                                index: image,
                                source,
                            }
                        })?;
                    Texture::from_rgba8(w, h, texels, space)
                } else {
                    Texture::decode(&bytes, space).map_err(|source| MaterialError::Image {
                        index: image,
                        source,
                    })?
                };
                self.textures.push(t);
                let k = (self.textures.len() - 1) as u32;
                decoded.insert((image, space), k);
                k
            }
        };
        Ok(Some(TextureRef {
            texture,
            sampler,
            transform,
            tex_coord: tex_coord as u8,
        }))
    }
}

/// A glTF sampler (OpenGL enums) as a [`Sampler`].
fn sampler(s: &RawSampler, at: &str) -> Result<Sampler, MaterialError> {
    let d = Sampler::default();
    let wrap = |w: Option<u32>, name: &str| match w {
        None | Some(10497) => Ok(Wrap::Repeat),
        Some(33071) => Ok(Wrap::ClampToEdge),
        Some(33648) => Ok(Wrap::MirroredRepeat),
        Some(v) => Err(prop(
            format!("{at}.{name}"),
            format!("{v} is not 33071 (CLAMP_TO_EDGE), 33648 (MIRRORED_REPEAT) or 10497 (REPEAT)"),
        )),
    };
    let mag = match s.mag_filter {
        None => d.mag,
        Some(9728) => Filter::Nearest,
        Some(9729) => Filter::Linear,
        Some(v) => {
            return Err(prop(
                format!("{at}.magFilter"),
                format!("{v} is not 9728 (NEAREST) or 9729 (LINEAR)"),
            ))
        }
    };
    let (min, mip) = match s.min_filter {
        None => (d.min, d.mip),
        Some(9728) => (Filter::Nearest, None),
        Some(9729) => (Filter::Linear, None),
        Some(9984) => (Filter::Nearest, Some(Filter::Nearest)),
        Some(9985) => (Filter::Linear, Some(Filter::Nearest)),
        Some(9986) => (Filter::Nearest, Some(Filter::Linear)),
        Some(9987) => (Filter::Linear, Some(Filter::Linear)),
        Some(v) => {
            return Err(prop(
                format!("{at}.minFilter"),
                format!("{v} is not a GL filter (9728, 9729, 9984–9987)"),
            ))
        }
    };
    Ok(Sampler {
        wrap_s: wrap(s.wrap_s, "wrapS")?,
        wrap_t: wrap(s.wrap_t, "wrapT")?,
        mag,
        min,
        mip,
    })
}

#[cfg(test)]
#[path = "material_tests.rs"]
mod tests;
