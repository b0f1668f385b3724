//! `texture = "…"` on an `[[object]]`, with `uv_scale`, `texture_filter` and `texture_wrap`:
//! the image read and decoded at load (so `flipbook check` and `render` refuse a bad one
//! before any frame, at the `texture` value), once per file however many objects name it.

use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use toml::Spanned;

use super::load::{Loader, Result};
use super::raw;
use super::{MeshSpec, ObjectTexture};
use crate::texture::{ColorSpace, Filter, Sampler, Texture, TextureError, Wrap};

/// The largest `uv_scale` component, in size.
const MAX_UV_SCALE: f64 = 1e6;

/// The images already decoded for this scene, by resolved path (every object that names a
/// file shares one decoded copy).
#[derive(Default)]
pub(super) struct TextureCache(Vec<(PathBuf, Arc<Texture>)>);

impl Loader<'_> {
    /// The object's texture, or `None` without `texture =`; `srgb` is the scene's
    /// `[render] color = "srgb"` (the image is then sRGB-decoded, as the object's colour is).
    pub(super) fn object_texture(
        &self,
        o: &raw::Object,
        mesh: &MeshSpec,
        srgb: bool,
        cache: &mut TextureCache,
    ) -> Result<Option<ObjectTexture>> {
        let Some(t) = &o.texture else {
            for (key, span) in [
                ("uv_scale", o.uv_scale.as_ref().map(Spanned::span)),
                (
                    "texture_filter",
                    o.texture_filter.as_ref().map(Spanned::span),
                ),
                ("texture_wrap", o.texture_wrap.as_ref().map(Spanned::span)),
            ] {
                if let Some(span) = span {
                    return Err(self.err(
                        span,
                        format!("`{key}` applies to a textured object, and this object has no `texture`"),
                        "add texture = \"image.png\", or remove it",
                    ));
                }
            }
            return Ok(None);
        };
        match mesh {
            MeshSpec::Model(_) => {
                return Err(self.err(
                    t.span(),
                    "`texture` applies to the object's own mesh, and this object places a glTF \
                     model (whose materials bring their own textures)",
                    "remove `texture`, or `model`",
                ))
            }
            MeshSpec::Patches { .. } => {
                return Err(self.err(
                    t.span(),
                    "a Bezier patch mesh has no texture coordinates, so it cannot take a texture",
                    "texture a built-in shape, or an .obj mesh whose vertices have `vt` \
                     coordinates; or remove `texture`",
                ))
            }
            MeshSpec::Builtin(_) | MeshSpec::Obj(_) => {}
        }
        let uv_scale = match &o.uv_scale {
            None => [1.0, 1.0],
            Some(s) => {
                let [su, sv] = s.get_ref().0;
                if [su, sv]
                    .iter()
                    .all(|x| x.is_finite() && *x != 0.0 && x.abs() <= MAX_UV_SCALE)
                {
                    [su as f32, sv as f32]
                } else {
                    return Err(self.err(
                        s.span(),
                        format!("uv_scale [{su}, {sv}] is out of range"),
                        "write a number, or [su, sv], each non-zero and at most 1e6 in size \
                         (the image repeats su times across u)",
                    ));
                }
            }
        };
        let (mag, min, mip) = match o.texture_filter.as_ref().map(|f| (f.get_ref().as_str(), f)) {
            None | Some(("trilinear", _)) => (Filter::Linear, Filter::Linear, Some(Filter::Linear)),
            Some(("bilinear", _)) => (Filter::Linear, Filter::Linear, None),
            Some(("nearest", _)) => (Filter::Nearest, Filter::Nearest, None),
            Some((other, f)) => {
                return Err(self.err(
                    f.span(),
                    format!("texture_filter = \"{other}\" is not a filter"),
                    "use \"trilinear\" (the default: bilinear within mip levels, mixed between \
                     them), \"bilinear\" (the full-size image only) or \"nearest\" (the one \
                     texel a point falls in)",
                ))
            }
        };
        let wrap =
            match o.texture_wrap.as_ref().map(|w| (w.get_ref().as_str(), w)) {
                None | Some(("repeat", _)) => Wrap::Repeat,
                Some(("clamp", _)) => Wrap::ClampToEdge,
                Some(("mirror", _)) => Wrap::MirroredRepeat,
                Some((other, w)) => return Err(self.err(
                    w.span(),
                    format!("texture_wrap = \"{other}\" is not a wrap mode"),
                    "use \"repeat\" (the default: the image tiles), \"clamp\" (its edge texels \
                     extend) or \"mirror\" (every other copy mirrored)",
                )),
            };
        let dir = self.file.parent().unwrap_or(Path::new(""));
        let path = dir.join(t.get_ref());
        let image = match cache.0.iter().find(|(p, _)| *p == path) {
            Some((_, image)) => image.clone(),
            None => {
                let space = if srgb {
                    ColorSpace::Srgb
                } else {
                    ColorSpace::Linear
                };
                let image = Arc::new(self.decode_texture(t, &path, space)?);
                cache.0.push((path, image.clone()));
                image
            }
        };
        Ok(Some(ObjectTexture {
            at: crate::diag::line_col(self.src, t.span().start),
            image,
            sampler: Sampler {
                wrap_s: wrap,
                wrap_t: wrap,
                mag,
                min,
                mip,
            },
            uv_scale,
        }))
    }

    /// Reads and decodes the image at `path` (named `t` in the scene).
    fn decode_texture(
        &self,
        t: &Spanned<String>,
        path: &Path,
        space: ColorSpace,
    ) -> Result<Texture> {
        let name = t.get_ref();
        let span: Range<usize> = t.span();
        const WHERE: &str = "texture paths are relative to the scene file's directory";
        let unreadable = |e: std::io::Error| {
            self.err(
                span.clone(),
                format!(
                    "texture file `{name}` cannot be read (looked for {}): {e}",
                    path.display()
                ),
                format!("{WHERE}; give a PNG or JPEG image"),
            )
        };
        let meta = std::fs::metadata(path).map_err(unreadable)?;
        if !meta.is_file() {
            return Err(self.err(
                span,
                format!("texture `{name}` is not a file ({})", path.display()),
                format!("{WHERE}; give a PNG or JPEG image"),
            ));
        }
        if meta.len() > crate::limits::MAX_BYTES {
            return Err(self.err(
                span,
                format!(
                    "texture file `{name}` is {} bytes, larger than the limit of {}B",
                    meta.len(),
                    crate::limits::binary_units(crate::limits::MAX_BYTES)
                ),
                "scale the image down or compress it",
            ));
        }
        let bytes = std::fs::read(path).map_err(unreadable)?;
        Texture::decode(&bytes, space).map_err(|e| {
            let cause = std::error::Error::source(&e).map_or(String::new(), |s| format!(": {s}"));
            let help = match e {
                TextureError::TooLarge { .. } => "scale the image down".to_string(),
                TextureError::UnknownFormat => {
                    "convert the image to PNG or JPEG (recognised by their contents, not the \
                     file name)"
                        .to_string()
                }
                TextureError::Png(_) | TextureError::Jpeg(_) => {
                    "the file is damaged or truncated: export the image again".to_string()
                }
            };
            self.err(
                span.clone(),
                format!("texture `{name}` cannot be used: {e}{cause}"),
                help,
            )
        })
    }
}
