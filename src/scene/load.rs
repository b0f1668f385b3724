//! TOML → [`Scene`], with file, line and column in every error.
//!
//! Two steps: serde reads the text into the spanned mirror types of `raw.rs` (syntax, types,
//! unknown fields), then [`Loader`] checks every value and builds the model, so that every
//! refusal points at the offending value and says what is allowed. Meshes are checked in
//! `mesh.rs`, keys and rotations in `keys.rs`.
//!
//! OWNER: issue 2.

use std::ops::Range;
use std::path::Path;

use glam::{DVec3, Vec3};
use toml::Spanned;

use super::raw;
use super::{
    BuiltinMesh, Camera, CameraProjection, Color, Light, MeshSpec, Object, RenderSettings, Scene,
};
use crate::anim::Animation;
use crate::diag::SourceError;

/// Why a scene could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The file could not be read.
    #[error("{path}: cannot read the scene file: {source}")]
    Io {
        path: std::path::PathBuf,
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

/// Limits refused up front (README "Scene format").
pub const MAX_SIDE: i64 = crate::output::MAX_SIDE as i64;
pub const MAX_PIXELS: i64 = 64 << 20;
pub const MAX_FPS: f64 = 10_000.0;
pub const MAX_FRAMES: f64 = 10_000_000.0;
pub const MAX_ANTIALIAS: i64 = crate::raster::MAX_SAMPLES as i64;
pub const MAX_TESSELLATION: i64 = 1024;
pub const MAX_COORDINATE: f64 = 1e12;
pub const MAX_TIME: f64 = 1e9;

pub(super) const SHAPES: &str = "cube, sphere, plane, cylinder, cone, torus, axes";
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

/// Validation context: the file name and text for error locations.
pub(super) struct Loader<'a> {
    pub(super) file: &'a Path,
    pub(super) src: &'a str,
}

pub(super) type Result<T, E = SourceError> = std::result::Result<T, E>;

impl Loader<'_> {
    pub(super) fn err(
        &self,
        span: Range<usize>,
        msg: impl Into<String>,
        help: impl Into<String>,
    ) -> SourceError {
        SourceError::at(self.file, self.src, span, msg).with_help(help)
    }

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
        let (objects, order, models) = self.objects(file.object)?;
        let lights = if file.light.is_empty() {
            vec![Light {
                direction: Vec3::new(-0.5, -1.0, -0.3).normalize(),
                color: Vec3::ONE,
            }]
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
            .reduce(|(a, b), (c, d)| (a.min(c), b.max(d)));
        let render = self.render(file.render, key_range)?;
        Ok(Scene {
            path: self.file.to_path_buf(),
            render,
            camera,
            objects,
            lights,
            order,
            models,
        })
    }

    pub(super) fn finite(&self, v: &Spanned<f64>, what: &str) -> Result<f64> {
        let x = *v.get_ref();
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self.err(
                v.span(),
                format!("{what} must be a finite number, not {x}"),
                "write a finite number (nan and inf are not allowed here)",
            ))
        }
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

    fn color(&self, c: &Spanned<raw::Color>, what: &str) -> Result<Color> {
        match *c.get_ref() {
            raw::Color::Hex([r, g, b]) => Ok(Vec3::new(r as f32, g as f32, b as f32) / 255.0),
            raw::Color::Rgb(v) => {
                if v.iter().all(|x| (0.0..=1.0).contains(x)) {
                    Ok(Vec3::new(v[0] as f32, v[1] as f32, v[2] as f32))
                } else {
                    Err(self.err(
                        c.span(),
                        format!(
                            "{what} [{}, {}, {}] has a component outside [0, 1]",
                            v[0], v[1], v[2]
                        ),
                        r##"write [r, g, b] with each component in [0, 1], or "#rrggbb""##,
                    ))
                }
            }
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
        });
        let width = match &r.width {
            Some(v) => self.int_in(v, "width", 1, MAX_SIDE)?,
            None => 640,
        };
        let height = match &r.height {
            Some(v) => self.int_in(v, "height", 1, MAX_SIDE)?,
            None => 360,
        };
        if width * height > MAX_PIXELS {
            let at = r
                .height
                .as_ref()
                .or(r.width.as_ref())
                .map_or(span, |v| v.span());
            return Err(self.err(
                at,
                format!("{width}×{height} is {} pixels, too many", width * height),
                format!("width × height may be at most {MAX_PIXELS} (64 Mi) pixels"),
            ));
        }
        let fps = match &r.fps {
            Some(v) => self.number(
                v,
                "fps",
                |x| x > 0.0 && x <= MAX_FPS,
                "above 0 and at most 10000",
            )?,
            None => 24.0,
        };
        let antialias = match &r.antialias {
            Some(v) => self.int_in(v, "antialias", 1, MAX_ANTIALIAS)?,
            None => 4,
        };
        let ambient = match &r.ambient {
            Some(v) => self.number(v, "ambient", |x| (0.0..=1.0).contains(&x), "from 0 to 1")?,
            None => 0.15,
        };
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
        let frames = ((end - start) * fps + 1e-9).floor() + 1.0;
        if frames.is_nan() || frames > MAX_FRAMES {
            let at = r.fps.as_ref().map_or(at, |v| v.span());
            return Err(self.err(
                at,
                format!("{start} s to {end} s at {fps} fps is {frames} frames, too many"),
                "a scene may have at most 10000000 frames: shorten start..end or lower fps",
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
        })
    }

    fn camera(&self, c: Option<Spanned<raw::Camera>>) -> Result<Camera> {
        let Some(c) = c else {
            return Ok(Camera {
                fov_degrees: 45.0,
                near: 0.1,
                far: 100.0,
                animation: self.animation("the camera", None, None, &[])?,
                projection: CameraProjection::Perspective,
                node: None,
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
        let animation = self.animation("the camera", c.interpolation, c.ends, &c.keys)?;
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

    /// Objects in file order, and an order in which every parent comes before its children.
    #[allow(clippy::type_complexity)]
    fn objects(
        &self,
        raws: Vec<Spanned<raw::Object>>,
    ) -> Result<(Vec<Object>, Vec<usize>, Vec<super::ModelInstance>)> {
        let mut names: Vec<(String, Range<usize>)> = Vec::with_capacity(raws.len());
        for o in &raws {
            let Some(name) = &o.get_ref().name else {
                return Err(self.err(
                    o.span(),
                    "an [[object]] needs a name",
                    "add name = \"…\", unique in the scene",
                ));
            };
            let n = name.get_ref();
            if n.is_empty() || n == "camera" {
                return Err(self.err(
                    name.span(),
                    format!("`{n}` cannot be an object name"),
                    "names must be non-empty, and `camera` is reserved for the camera",
                ));
            }
            if let Some((_, first)) = names.iter().find(|(m, _)| m == n) {
                let (line, _) = crate::diag::line_col(self.src, first.start);
                return Err(self.err(
                    name.span(),
                    format!("duplicate object name `{n}` (first used on line {line})"),
                    "object names must be unique: rename one of them",
                ));
            }
            names.push((n.clone(), name.span()));
        }
        let mut parents = Vec::with_capacity(raws.len());
        for o in &raws {
            let p = match &o.get_ref().parent {
                None => None,
                Some(p) => match names.iter().position(|(n, _)| n == p.get_ref()) {
                    Some(i) => Some(i),
                    None => {
                        let known: Vec<&str> = names.iter().map(|(n, _)| n.as_str()).collect();
                        return Err(self.err(
                            p.span(),
                            format!("no object is named `{}`", p.get_ref()),
                            format!(
                                "parent must be the name of another object: {}",
                                if known.is_empty() {
                                    "this scene has none".to_string()
                                } else {
                                    known.join(", ")
                                }
                            ),
                        ));
                    }
                },
            };
            parents.push(p);
        }
        let order = self.parent_order(&raws, &parents, &names)?;
        let mut objects = Vec::with_capacity(raws.len());
        let mut models = Vec::new();
        for (i, (o, parent)) in raws.into_iter().zip(parents).enumerate() {
            let (object, model) = self.object(o.into_inner(), parent)?;
            if let Some(m) = model {
                models.push(super::ModelInstance {
                    model: std::sync::Arc::new(m),
                    parent: Some(i),
                    prefix: format!("{}/", object.name),
                });
            }
            objects.push(object);
        }
        Ok((objects, order, models))
    }

    /// Parents before children, refusing loops (each chain is walked once).
    fn parent_order(
        &self,
        raws: &[Spanned<raw::Object>],
        parents: &[Option<usize>],
        names: &[(String, Range<usize>)],
    ) -> Result<Vec<usize>> {
        // 0 = not visited, 1 = on the current chain, 2 = placed.
        let mut state = vec![0u8; parents.len()];
        let mut order = Vec::with_capacity(parents.len());
        let mut chain: Vec<usize> = Vec::new();
        for i in 0..parents.len() {
            let mut j = i;
            chain.clear();
            loop {
                match state[j] {
                    2 => break,
                    1 => {
                        let start = chain.iter().position(|&k| k == j).unwrap_or(0);
                        let mut path: Vec<&str> = chain[start..]
                            .iter()
                            .map(|&k| names[k].0.as_str())
                            .collect();
                        path.push(names[j].0.as_str());
                        let span = raws[j]
                            .get_ref()
                            .parent
                            .as_ref()
                            .map_or(names[j].1.clone(), |p| p.span());
                        return Err(self.err(
                            span,
                            format!("parents form a loop: {}", path.join(" → ")),
                            "parent chains must end at an object without a parent",
                        ));
                    }
                    _ => {
                        state[j] = 1;
                        chain.push(j);
                        match parents[j] {
                            Some(p) => j = p,
                            None => break,
                        }
                    }
                }
            }
            for &k in chain.iter().rev() {
                state[k] = 2;
                order.push(k);
            }
        }
        Ok(order)
    }

    fn object(
        &self,
        o: raw::Object,
        parent: Option<usize>,
    ) -> Result<(Object, Option<crate::gltf::Model>)> {
        let name = o.name.clone().map(Spanned::into_inner).unwrap_or_default();
        let model = self.model(&o)?;
        let mesh = match (&o.mesh, &model) {
            (Some(m), None) => self.mesh(m)?,
            (None, None) => MeshSpec::Builtin(BuiltinMesh::Cube),
            (_, Some((path, _))) => MeshSpec::Model(path.clone()),
        };
        let model = model.map(|(_, m)| m);
        let color = match &o.color {
            Some(c) => self.color(c, "color")?,
            None => Vec3::splat(0xcc as f32 / 255.0),
        };
        let scale = match &o.scale {
            Some(s) => {
                let v = s.get_ref().0;
                if v.iter().all(|x| x.is_finite() && *x != 0.0) {
                    DVec3::from_array(v)
                } else {
                    return Err(self.err(
                        s.span(),
                        format!(
                            "scale [{}, {}, {}] must be finite and non-zero",
                            v[0], v[1], v[2]
                        ),
                        "write a non-zero number, or [x, y, z] with non-zero finite components",
                    ));
                }
            }
            None => DVec3::ONE,
        };
        let ks = match &o.ks {
            Some(v) => self.number(v, "ks", |x| x >= 0.0, "0 or more")?,
            None => 0.5,
        };
        let shininess = match &o.shininess {
            Some(v) => self.number(v, "shininess", |x| x > 0.0, "above 0")?,
            None => 32.0,
        };
        let animation = self.animation(
            &format!("object `{name}`"),
            o.interpolation,
            o.ends,
            &o.keys,
        )?;
        Ok((
            Object {
                name,
                mesh,
                color,
                scale,
                unlit: o.unlit.unwrap_or(false),
                parent,
                ks: ks as f32,
                shininess: shininess as f32,
                motion_path: o.motion_path.unwrap_or(false),
                animation,
            },
            model,
        ))
    }

    /// `model = "file.glb"` with its `animation` and `gltf_scene`, loaded.
    fn model(&self, o: &raw::Object) -> Result<Option<(std::path::PathBuf, crate::gltf::Model)>> {
        let Some(m) = &o.model else {
            for (key, span) in [
                ("animation", o.animation.as_ref().map(|a| a.span())),
                ("gltf_scene", o.gltf_scene.as_ref().map(|a| a.span())),
            ] {
                if let Some(span) = span {
                    return Err(self.err(
                        span,
                        format!("`{key}` applies to a glTF model, and this object has no `model`"),
                        "add model = \"file.glb\", or remove it",
                    ));
                }
            }
            return Ok(None);
        };
        if let Some(mesh) = &o.mesh {
            return Err(self.err(
                mesh.span(),
                "`mesh` and `model` exclude each other: the object draws the model's meshes",
                "remove `mesh`, or `model`",
            ));
        }
        let dir = self.file.parent().unwrap_or(Path::new(""));
        let path = dir.join(m.get_ref());
        let sel = crate::gltf::Selection {
            animations: o
                .animation
                .as_ref()
                .map(|a| {
                    a.get_ref()
                        .split(',')
                        .map(|s| s.trim().to_string())
                        .collect()
                })
                .unwrap_or_default(),
            scene: o.gltf_scene.as_ref().map(|s| match s.get_ref() {
                raw::NameOrIndex::Index(i) => i.to_string(),
                raw::NameOrIndex::Name(n) => n.clone(),
            }),
            camera: None,
            resample: false,
        };
        let model = crate::gltf::Model::load(&path, &sel).map_err(|e| {
            let span = match &e.kind {
                crate::gltf::GltfErrorKind::Selection(_)
                    if o.animation.is_some() || o.gltf_scene.is_some() =>
                {
                    o.animation
                        .as_ref()
                        .map(|a| a.span())
                        .or(o.gltf_scene.as_ref().map(|a| a.span()))
                        .unwrap_or(m.span())
                }
                _ => m.span(),
            };
            self.err(
                span,
                e.to_string(),
                "the model is a glTF 2.0 file (.gltf or .glb), relative to the scene file",
            )
        })?;
        Ok(Some((path, model)))
    }
}
