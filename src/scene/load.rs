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
use super::{BuiltinMesh, Camera, Color, Light, MeshSpec, Object, RenderSettings, Scene};
use crate::anim::Animation;
use crate::diag::SourceError;
use crate::limits::{
    MAX_COORDINATE, MAX_FPS, MAX_FRAMES, MAX_PIXELS, MAX_SAMPLES, MAX_SIDE, MAX_TIME,
};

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
}

const FORMAT_HELP: &str = "the scene format is described in README.md, section \"Scene format\"";

impl Scene {
    /// Reads and validates the scene file at `path`.
    pub fn load(path: &Path) -> Result<Scene, LoadError> {
        let src = std::fs::read_to_string(path).map_err(|source| LoadError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Ok(Scene::parse(&src, path)?)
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
        let (objects, order) = self.objects(file.object)?;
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
            .reduce(|(a, b), (c, d)| (a.min(c), b.max(d)));
        let render = self.render(file.render, key_range)?;
        Ok(Scene {
            path: self.file.to_path_buf(),
            render,
            camera,
            objects,
            lights,
            order,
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
            Some(v) => self.int_in(v, "antialias", 1, MAX_SAMPLES as i64)?,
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
        if frames.is_nan() || frames > MAX_FRAMES as f64 {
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
        Ok(Camera {
            fov_degrees,
            near,
            far,
            animation,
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
    fn objects(&self, raws: Vec<Spanned<raw::Object>>) -> Result<(Vec<Object>, Vec<usize>)> {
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
        for (o, parent) in raws.into_iter().zip(parents) {
            objects.push(self.object(o.into_inner(), parent)?);
        }
        Ok((objects, order))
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

    fn object(&self, o: raw::Object, parent: Option<usize>) -> Result<Object> {
        let name = o.name.map(Spanned::into_inner).unwrap_or_default();
        let mesh = match &o.mesh {
            Some(m) => self.mesh(m)?,
            None => MeshSpec::Builtin(BuiltinMesh::Cube),
        };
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
        Ok(Object {
            name,
            mesh,
            mesh_at: (o.mesh.as_ref()).map(|m| crate::diag::line_col(self.src, m.span().start)),
            color,
            scale,
            unlit: o.unlit.unwrap_or(false),
            parent,
            ks: ks as f32,
            shininess: shininess as f32,
            motion_path: o.motion_path.unwrap_or(false),
            animation,
        })
    }
}
