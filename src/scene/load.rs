//! TOML → [`Scene`], with file, line and column in every error.
//!
//! Two steps: serde reads the text into the spanned mirror types of `raw.rs` (syntax, types,
//! unknown fields), then [`Loader`] checks every value and builds the model, so that every
//! refusal points at the offending value and says what is allowed. Objects and their
//! parents are checked in `objects.rs`, meshes in `mesh.rs`, keys and rotations in `keys.rs`.

use std::path::Path;

use glam::{DVec3, Vec3};
use toml::Spanned;

use super::keys::KeyContext;
use super::raw;
use super::{Camera, CameraProjection, Color, Light, RenderSettings, Scene};
use crate::anim::Animation;
use crate::color::{ColorLiteral, ColorProblem};
use crate::diag::SourceError;
use crate::limits::{
    MAX_COORDINATE, MAX_FPS, MAX_FRAMES, MAX_PIXELS, MAX_SAMPLES, MAX_SIDE, MAX_TIME,
};

/// Why a scene could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The file could not be read.
    #[error("{path}: cannot read the scene file")]
    Io {
        /// The scene file.
        path: std::path::PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file was read but is not a valid scene.
    #[error(transparent)]
    Invalid(#[from] SourceError),
    /// A glTF file that cannot be used.
    #[error(transparent)]
    Gltf(#[from] crate::gltf::GltfError),
    /// A command-line option does not fit the scene.
    #[error("{0}")]
    Option(String),
}

const FORMAT_HELP: &str = "the scene format is described in README.md, section \"Scene format\"";

impl Scene {
    /// Reads and validates the scene file at `path`.
    pub fn load(path: &Path) -> Result<Scene, LoadError> {
        Scene::load_with(path, &super::SceneOptions::default())
    }

    /// Validates scene text; `path` names the file in errors and anchors relative mesh paths.
    pub fn parse(src: &str, path: &Path) -> Result<Scene, SourceError> {
        let loader = Loader { file: path, src };
        let file: raw::File = toml::from_str(src).map_err(|e| loader.toml_error(&e))?;
        loader.scene(file)
    }
}

/// The scene loader's checks are `impl` blocks on the crate's one validation context.
pub(super) type Loader<'a> = crate::diag::Context<'a>;

pub(super) type Result<T, E = SourceError> = std::result::Result<T, E>;

impl Loader<'_> {
    fn toml_error(&self, e: &toml::de::Error) -> SourceError {
        let msg = e.message().trim().to_string();
        let help = if msg.starts_with("unknown field") || msg.starts_with("unknown variant") {
            "check the spelling: the allowed names are listed above".to_string()
        } else if msg.starts_with("invalid type") || msg.starts_with("invalid length") {
            format!("write the value in one of the forms named above; {FORMAT_HELP}")
        } else if msg.starts_with("missing field") {
            format!("add the field; {FORMAT_HELP}")
        } else {
            format!("this is not valid TOML here; {FORMAT_HELP}")
        };
        match e.span() {
            Some(span) => self.err(span, msg, help),
            None => SourceError::whole_file(self.file, msg).with_help(help),
        }
    }

    fn scene(&self, file: raw::File) -> Result<Scene> {
        let camera = self.camera(file.camera)?;
        let size = self.render_size(file.render.as_ref())?;
        // Textures are decoded in the scene's colour handling, so it is read first.
        let srgb = self.color_handling(
            file.render
                .as_ref()
                .and_then(|r| r.get_ref().color.as_ref()),
        )?;
        let (objects, hierarchy, models) =
            self.objects(file.object, &camera.animation, size, srgb)?;
        let default_light = file.light.is_empty();
        let lights = if default_light {
            vec![Light::default_light()]
        } else {
            file.light
                .into_iter()
                .map(|l| self.light(l))
                .collect::<Result<_>>()?
        };
        let key_range = objects
            .iter()
            .map(|o| &o.animation)
            .chain(std::iter::once(&camera.animation))
            .filter_map(Animation::time_range)
            // A placed glTF model's animations run from the scene's time 0 to their end.
            .chain(
                models
                    .iter()
                    .filter(|m| m.model.end > 0.0)
                    .map(|m| (0.0, m.model.end)),
            )
            .chain(camera.fov.as_ref().and_then(|f| {
                let k = f.keys();
                Some((k.first()?.t, k.last()?.t))
            }))
            .reduce(|(a, b), (c, d)| (a.min(c), b.max(d)));
        let render = self.render(file.render, key_range)?;
        Ok(Scene::new(
            self.file.to_path_buf(),
            render,
            camera,
            objects,
            (lights, default_light),
            hierarchy,
            models,
        ))
    }

    pub(super) fn vec3(&self, v: &Spanned<raw::V3>, what: &str) -> Result<DVec3> {
        let [x, y, z] = v.get_ref().0;
        if ![x, y, z].iter().all(|c| c.is_finite()) {
            return Err(self.err(
                v.span(),
                format!("{what} has a component that is not finite: [{x}, {y}, {z}]"),
                "write three finite numbers [x, y, z] (nan and inf are not allowed)",
            ));
        }
        if ![x, y, z].iter().all(|c| c.abs() <= MAX_COORDINATE) {
            return Err(self.err(
                v.span(),
                format!("{what} [{x}, {y}, {z}] is too far out"),
                "coordinates may be at most 1e12 in size (poses are printed and rendered in f32)",
            ));
        }
        Ok(DVec3::new(x, y, z))
    }

    pub(super) fn nonzero_dir(&self, v: &Spanned<raw::V3>, what: &str) -> Result<DVec3> {
        let d = self.vec3(v, what)?;
        let len = d.length();
        if len > 1e-12 && len.is_finite() {
            Ok(d / len)
        } else {
            Err(self.err(
                v.span(),
                format!("{what} must not be the zero vector"),
                "give a direction with a non-zero length; it is normalised on load",
            ))
        }
    }

    /// A scene colour: the shared grammar (`crate::color`) without alpha.
    pub(super) fn color(&self, c: &Spanned<toml::Value>, what: &str) -> Result<Color> {
        let v = c.get_ref();
        match ColorLiteral::parse(v) {
            Ok((_, true)) => Err(self.err(
                c.span(),
                format!("{what} {v} has an alpha component, and scene colours are opaque"),
                r##"drop the alpha: write "#rrggbb", "#rgb" or [r, g, b]"##,
            )),
            Ok((ColorLiteral::Hex([r, g, b, _]), false)) => {
                Ok(Vec3::new(r as f32, g as f32, b as f32) / 255.0)
            }
            Ok((ColorLiteral::Components(v), false)) => {
                Ok(Vec3::new(v[0] as f32, v[1] as f32, v[2] as f32))
            }
            Err(ColorProblem::OutOfRange) => Err(self.err(
                c.span(),
                format!("{what} {v} has a component outside [0, 1]"),
                r##"write [r, g, b] with each component in [0, 1], or "#rrggbb""##,
            )),
            Err(ColorProblem::NotAColour) => Err(self.err(
                c.span(),
                format!("{what} {v} is not a colour"),
                r##"write "#rrggbb" or "#rgb" (hex digits), or [r, g, b] with components in [0, 1]"##,
            )),
        }
    }

    pub(super) fn int_in(&self, v: &Spanned<i64>, what: &str, lo: i64, hi: i64) -> Result<i64> {
        let x = *v.get_ref();
        if (lo..=hi).contains(&x) {
            Ok(x)
        } else {
            Err(self.err(
                v.span(),
                format!("{what} = {x} is out of range"),
                format!("{what} must be an integer from {lo} to {hi}"),
            ))
        }
    }

    /// A finite number satisfying `ok`, else an error saying `allowed`.
    pub(super) fn number(
        &self,
        v: &Spanned<f64>,
        what: &str,
        ok: impl Fn(f64) -> bool,
        allowed: &str,
    ) -> Result<f64> {
        let x = self.finite(v, what)?;
        if ok(x) {
            Ok(x)
        } else {
            Err(self.err(
                v.span(),
                format!("{what} = {x} is out of range"),
                format!("{what} must be {allowed}"),
            ))
        }
    }

    /// `[render]` width and height as the arcball sees them (checked fully in `render`; a
    /// bad value here gives the same error).
    fn render_size(&self, r: Option<&Spanned<raw::Render>>) -> Result<(f64, f64)> {
        let r = r.map(Spanned::get_ref);
        let side = |v: Option<&Spanned<i64>>, what: &str, default: i64| {
            v.map_or(Ok(default), |v| {
                self.int_in(v, what, 1, i64::from(MAX_SIDE))
            })
        };
        let w = side(r.and_then(|r| r.width.as_ref()), "width", 640)?;
        let h = side(r.and_then(|r| r.height.as_ref()), "height", 360)?;
        Ok((w as f64, h as f64))
    }

    /// `[render] color`: `true` for `"srgb"`, `false` for `"stored"` or none.
    fn color_handling(&self, c: Option<&Spanned<String>>) -> Result<bool> {
        match c {
            None => Ok(false),
            Some(c) => match c.get_ref().as_str() {
                "stored" => Ok(false),
                "srgb" => Ok(true),
                other => Err(self.err(
                    c.span(),
                    format!("color = \"{other}\" is not a colour handling"),
                    "use \"stored\" (colours written as they are, the default) or \"srgb\" \
                     (colours decoded from sRGB, lit linearly, frames sRGB-encoded)",
                )),
            },
        }
    }

    fn render(
        &self,
        r: Option<Spanned<raw::Render>>,
        key_range: Option<(f64, f64)>,
    ) -> Result<RenderSettings> {
        let span = r.as_ref().map_or(0..0, |r| r.span());
        let r = r.map(Spanned::into_inner).unwrap_or(raw::Render {
            width: None,
            height: None,
            fps: None,
            start: None,
            end: None,
            background: None,
            antialias: None,
            ambient: None,
            color: None,
        });
        let width = match &r.width {
            Some(v) => self.int_in(v, "width", 1, i64::from(MAX_SIDE))?,
            None => 640,
        };
        let height = match &r.height {
            Some(v) => self.int_in(v, "height", 1, i64::from(MAX_SIDE))?,
            None => 360,
        };
        if width * height > MAX_PIXELS as i64 {
            let at = r
                .height
                .as_ref()
                .or(r.width.as_ref())
                .map_or(span, |v| v.span());
            return Err(self.err(
                at,
                format!("{width}×{height} is {} pixels, too many", width * height),
                format!(
                    "width × height may be at most {MAX_PIXELS} ({}) pixels",
                    crate::limits::binary_units(MAX_PIXELS)
                ),
            ));
        }
        let fps = match &r.fps {
            Some(v) => self.number(
                v,
                "fps",
                |x| x > 0.0 && x <= MAX_FPS,
                &format!("above 0 and at most {MAX_FPS}"),
            )?,
            None => 24.0,
        };
        let antialias = match &r.antialias {
            Some(v) => self.int_in(v, "antialias", 1, MAX_SAMPLES as i64)?,
            None => 4,
        };
        let ambient = match &r.ambient {
            Some(v) => self.number(v, "ambient", |x| (0.0..=1.0).contains(&x), "from 0 to 1")?,
            None => 0.15,
        };
        let srgb = self.color_handling(r.color.as_ref())?;
        let background = match &r.background {
            Some(c) => self.color(c, "background")?,
            None => Vec3::new(0x1d as f32, 0x1f as f32, 0x27 as f32) / 255.0,
        };
        let time = |v: &Spanned<f64>, what: &str| {
            self.number(
                v,
                what,
                |x| x.abs() <= MAX_TIME,
                "at most 1e9 seconds in size",
            )
        };
        let start_given = r.start.as_ref().map(|v| time(v, "start")).transpose()?;
        let end_given = r.end.as_ref().map(|v| time(v, "end")).transpose()?;
        let (start, end) = match (start_given, end_given, key_range) {
            (s, e, Some((lo, hi))) => (s.unwrap_or(lo), e.unwrap_or(hi)),
            (Some(s), e, None) => (s, e.unwrap_or(s)),
            (None, Some(e), None) => (e.min(0.0), e),
            (None, None, None) => (0.0, 0.0),
        };
        let at = r
            .start
            .as_ref()
            .or(r.end.as_ref())
            .map_or(span.clone(), |v| v.span());
        if start > end {
            return Err(self.err(
                at,
                format!("start = {start} comes after end = {end}"),
                "start must not be after end (by default they are the earliest and latest key times)",
            ));
        }
        let frames = crate::anim::frame_count_f64(end - start, fps);
        if frames.is_nan() || frames > MAX_FRAMES as f64 {
            let at = r.fps.as_ref().map_or(at, |v| v.span());
            return Err(self.err(
                at,
                format!("{start} s to {end} s at {fps} fps is {frames} frames, too many"),
                format!(
                    "a scene may have at most {MAX_FRAMES} frames: shorten start..end or lower fps"
                ),
            ));
        }
        Ok(RenderSettings {
            width: width as u32,
            height: height as u32,
            fps,
            start,
            end,
            background,
            antialias: antialias as u32,
            ambient: ambient as f32,
            srgb,
        })
    }

    fn camera(&self, c: Option<Spanned<raw::Camera>>) -> Result<Camera> {
        let Some(c) = c else {
            return Ok(Camera {
                fov_degrees: 45.0,
                near: 0.1,
                far: 100.0,
                animation: self.animation(
                    "the camera",
                    None,
                    None,
                    &[],
                    &KeyContext {
                        camera: true,
                        arcball: None,
                    },
                )?,
                projection: CameraProjection::Perspective,
                node: None,
                fov: None,
            });
        };
        let c = c.into_inner();
        let fov_degrees = match &c.fov_degrees {
            Some(v) => self.number(
                v,
                "fov_degrees",
                |x| x > 0.0 && x < 180.0,
                "above 0 and below 180",
            )?,
            None => 45.0,
        };
        let near = match &c.near {
            Some(v) => self.number(v, "near", |x| x > 0.0, "above 0")?,
            None => 0.1,
        };
        let far = match &c.far {
            Some(v) => self.number(v, "far", |x| x > near, &format!("above near = {near}"))?,
            None if near < 100.0 => 100.0,
            None => {
                let at = c.near.as_ref().map_or(0..0, |v| v.span());
                return Err(self.err(
                    at,
                    format!("near = {near} is not below the default far = 100"),
                    "set far to a distance above near",
                ));
            }
        };
        let fov = self.fov_channel(c.interpolation.as_ref(), c.ends.as_ref(), &c.keys)?;
        let animation = self.animation(
            "the camera",
            c.interpolation,
            c.ends,
            &c.keys,
            &KeyContext {
                camera: true,
                arcball: None,
            },
        )?;
        let projection = match c.projection.as_ref().map(|p| p.get_ref().as_str()) {
            None | Some("perspective") => {
                if let Some(y) = &c.ymag {
                    return Err(self.err(
                        y.span(),
                        "ymag is used only by projection = \"orthographic\"",
                        "set projection = \"orthographic\", or remove ymag",
                    ));
                }
                CameraProjection::Perspective
            }
            Some("orthographic") => {
                let ymag = match &c.ymag {
                    Some(v) => self.number(v, "ymag", |x| x > 0.0, "above 0")?,
                    None => {
                        let at = c.projection.as_ref().map_or(0..0, |v| v.span());
                        return Err(self.err(
                            at,
                            "an orthographic camera needs ymag",
                            "add ymag = h, half the height of the view in scene units",
                        ));
                    }
                };
                CameraProjection::Orthographic { xmag: None, ymag }
            }
            Some(other) => {
                let at = c.projection.as_ref().map_or(0..0, |v| v.span());
                return Err(self.err(
                    at,
                    format!("unknown projection `{other}`"),
                    "projection is \"perspective\" (the default) or \"orthographic\"",
                ));
            }
        };
        Ok(Camera {
            fov_degrees,
            near,
            far,
            animation,
            projection,
            node: None,
            fov,
        })
    }

    fn light(&self, l: Spanned<raw::Light>) -> Result<Light> {
        let span = l.span();
        let l = l.into_inner();
        let Some(dir) = &l.direction else {
            return Err(self.err(
                span,
                "a [[light]] needs a direction",
                "add direction = [x, y, z], the direction the light travels",
            ));
        };
        let direction = self.nonzero_dir(dir, "direction")?;
        let color = match &l.color {
            Some(c) => self.color(c, "color")?,
            None => Vec3::ONE,
        };
        let intensity = match &l.intensity {
            Some(v) => self.number(v, "intensity", |x| x >= 0.0, "0 or more")?,
            None => 1.0,
        };
        Ok(Light {
            direction: direction.as_vec3(),
            color: color * intensity as f32,
        })
    }
}
