//! TOML → [`Scene`], with file, line and column in every error.
//!
//! Two steps: serde reads the text into the spanned mirror types of `raw.rs` (syntax, types,
//! unknown fields), then [`Loader`] checks every value and builds the model, so that every
//! refusal points at the offending value and says what is allowed.
//!
//! OWNER: issue 2.

use std::ops::Range;
use std::path::{Path, PathBuf};

use glam::{DMat3, DQuat, DVec3, Vec3};
use toml::Spanned;

use super::raw;
use super::{BuiltinMesh, Camera, Color, Light, MeshSpec, Object, RenderSettings, Scene};
use crate::anim::Animation;
use crate::diag::SourceError;
use crate::spline::{Channel, ChannelError, Ends, Interpolation, Key};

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

/// Limits refused up front (README "Scene format").
pub const MAX_SIDE: i64 = crate::output::MAX_SIDE as i64;
pub const MAX_PIXELS: i64 = 64 << 20;
pub const MAX_FPS: f64 = 10_000.0;
pub const MAX_FRAMES: f64 = 10_000_000.0;
pub const MAX_ANTIALIAS: i64 = 64;
pub const MAX_TESSELLATION: i64 = 1024;
pub const MAX_COORDINATE: f64 = 1e12;
pub const MAX_TIME: f64 = 1e9;

const SHAPES: &str = "cube, sphere, plane, cylinder, cone, torus, axes";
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
struct Loader<'a> {
    file: &'a Path,
    src: &'a str,
}

type Result<T, E = SourceError> = std::result::Result<T, E>;

impl Loader<'_> {
    fn err(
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

    fn finite(&self, v: &Spanned<f64>, what: &str) -> Result<f64> {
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

    fn vec3(&self, v: &Spanned<raw::V3>, what: &str) -> Result<DVec3> {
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

    fn nonzero_dir(&self, v: &Spanned<raw::V3>, what: &str) -> Result<DVec3> {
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

    fn int_in(&self, v: &Spanned<i64>, what: &str, lo: i64, hi: i64) -> Result<i64> {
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
    fn number(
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

    fn mesh(&self, m: &Spanned<raw::Mesh>) -> Result<MeshSpec> {
        match m.get_ref() {
            raw::Mesh::Name(name) => {
                if name.to_ascii_lowercase().ends_with(".obj") {
                    return self.obj_path(name, m.span());
                }
                let mesh = match name.as_str() {
                    "cube" => BuiltinMesh::Cube,
                    "sphere" => BuiltinMesh::Sphere {
                        segments: 32,
                        rings: 16,
                    },
                    "plane" => BuiltinMesh::Plane,
                    "cylinder" => BuiltinMesh::Cylinder { segments: 32 },
                    "cone" => BuiltinMesh::Cone { segments: 32 },
                    "torus" => BuiltinMesh::Torus {
                        major: 0.35,
                        minor: 0.15,
                        segments: 48,
                        rings: 24,
                    },
                    "axes" => BuiltinMesh::Axes,
                    _ => {
                        return Err(self.err(
                            m.span(),
                            format!("unknown mesh `{name}`"),
                            format!("use a built-in mesh ({SHAPES}) or a path ending in .obj"),
                        ))
                    }
                };
                Ok(MeshSpec::Builtin(mesh))
            }
            raw::Mesh::Table(t) => self.mesh_table(t, m.span()),
        }
    }

    fn obj_path(&self, name: &str, span: Range<usize>) -> Result<MeshSpec> {
        let dir = self.file.parent().unwrap_or(Path::new(""));
        let path: PathBuf = dir.join(name);
        if path.is_file() {
            Ok(MeshSpec::Obj(path))
        } else {
            Err(self.err(
                span,
                format!(
                    "mesh file `{name}` not found (looked for {})",
                    path.display()
                ),
                "mesh paths are relative to the scene file's directory",
            ))
        }
    }

    fn mesh_table(&self, t: &raw::MeshTable, span: Range<usize>) -> Result<MeshSpec> {
        let params: [(&str, Option<Range<usize>>); 4] = [
            ("segments", t.segments.as_ref().map(|v| v.span())),
            ("rings", t.rings.as_ref().map(|v| v.span())),
            ("major", t.major.as_ref().map(|v| v.span())),
            ("minor", t.minor.as_ref().map(|v| v.span())),
        ];
        let refuse_others = |allowed: &[&str], shape: &str| -> Result<()> {
            for (p, s) in &params {
                if let Some(s) = s {
                    if !allowed.contains(p) {
                        let help = if allowed.is_empty() {
                            format!("{shape} takes no parameters")
                        } else {
                            format!("{shape} takes {}", allowed.join(", "))
                        };
                        return Err(self.err(
                            s.clone(),
                            format!("`{p}` does not apply to {shape}"),
                            help,
                        ));
                    }
                }
            }
            Ok(())
        };
        let segments = |default: u32| -> Result<u32> {
            t.segments.as_ref().map_or(Ok(default), |v| {
                self.int_in(v, "segments", 3, MAX_TESSELLATION)
                    .map(|x| x as u32)
            })
        };
        let rings = |default: u32| -> Result<u32> {
            t.rings.as_ref().map_or(Ok(default), |v| {
                self.int_in(v, "rings", 2, MAX_TESSELLATION)
                    .map(|x| x as u32)
            })
        };
        match (&t.shape, &t.obj) {
            (Some(_), Some(o)) => Err(self.err(
                o.span(),
                "a mesh table has either `shape` or `obj`, not both",
                "remove one of them",
            )),
            (None, Some(o)) => {
                refuse_others(&[], "an .obj mesh")?;
                if !o.get_ref().to_ascii_lowercase().ends_with(".obj") {
                    return Err(self.err(
                        o.span(),
                        format!("`{}` does not end in .obj", o.get_ref()),
                        "obj = \"…\" takes a Wavefront .obj file, relative to the scene file",
                    ));
                }
                self.obj_path(o.get_ref(), o.span())
            }
            (Some(shape), None) => {
                let s = shape.get_ref().as_str();
                let mesh = match s {
                    "cube" | "plane" | "axes" => {
                        refuse_others(&[], s)?;
                        match s {
                            "cube" => BuiltinMesh::Cube,
                            "plane" => BuiltinMesh::Plane,
                            _ => BuiltinMesh::Axes,
                        }
                    }
                    "sphere" => {
                        refuse_others(&["segments", "rings"], s)?;
                        BuiltinMesh::Sphere {
                            segments: segments(32)?,
                            rings: rings(16)?,
                        }
                    }
                    "cylinder" | "cone" => {
                        refuse_others(&["segments"], s)?;
                        let segments = segments(32)?;
                        if s == "cylinder" {
                            BuiltinMesh::Cylinder { segments }
                        } else {
                            BuiltinMesh::Cone { segments }
                        }
                    }
                    "torus" => {
                        refuse_others(&["segments", "rings", "major", "minor"], s)?;
                        let radius = |v: &Option<Spanned<f64>>, what: &str, d: f64| {
                            v.as_ref().map_or(Ok(d), |v| {
                                self.number(v, what, |x| x > 0.0, "above 0")
                            })
                        };
                        BuiltinMesh::Torus {
                            major: radius(&t.major, "major", 0.35)? as f32,
                            minor: radius(&t.minor, "minor", 0.15)? as f32,
                            segments: segments(48)?,
                            rings: rings(24)?,
                        }
                    }
                    _ => {
                        return Err(self.err(
                            shape.span(),
                            format!("unknown shape `{s}`"),
                            format!("shape is one of {SHAPES}"),
                        ))
                    }
                };
                Ok(MeshSpec::Builtin(mesh))
            }
            (None, None) => Err(self.err(
                span,
                "a mesh table needs `shape` or `obj`",
                "write e.g. { shape = \"sphere\", segments = 32, rings = 16 } or { obj = \"model.obj\" }",
            )),
        }
    }

    /// Both channels of an object or the camera from its keys.
    fn animation(
        &self,
        owner: &str,
        interpolation: Option<Spanned<raw::Interpolation>>,
        ends: Option<Spanned<raw::Ends>>,
        keys: &[Spanned<raw::Key>],
    ) -> Result<Animation> {
        let mode = match interpolation.as_ref().map(|v| *v.get_ref()) {
            None | Some(raw::Interpolation::CatmullRom) => Interpolation::CatmullRom,
            Some(raw::Interpolation::Step) => Interpolation::Step,
            Some(raw::Interpolation::Linear) => Interpolation::Linear,
            Some(raw::Interpolation::Bezier) => Interpolation::Bezier,
        };
        let end_rule = match ends.as_ref().map(|v| *v.get_ref()) {
            None | Some(raw::Ends::Reflect) => Ends::Reflect,
            Some(raw::Ends::Phantom) => Ends::Phantom,
            Some(raw::Ends::Cyclic) => Ends::Cyclic,
        };
        let mode_name = mode_name(mode);
        // Per channel: the keys, and for each the index in `keys` and the value's span.
        let mut tk: Vec<Key<DVec3>> = Vec::new();
        let mut tk_src: Vec<(usize, Range<usize>)> = Vec::new();
        let mut rk: Vec<Key<DQuat>> = Vec::new();
        let mut rk_src: Vec<(usize, Range<usize>)> = Vec::new();
        for (i, key) in keys.iter().enumerate() {
            let k = key.get_ref();
            let t = self.number(
                &k.t,
                "t",
                |x| x.abs() <= MAX_TIME,
                "at most 1e9 seconds in size",
            )?;
            if k.translation.is_none() && k.rotation.is_none() {
                return Err(self.err(
                    key.span(),
                    format!("{owner}: keys[{i}] sets neither translation nor rotation"),
                    "a key sets translation = [x, y, z], rotation = { … }, or both",
                ));
            }
            for (which, c) in [("in", &k.inn), ("out", &k.out)] {
                if let Some(c) = c {
                    if mode != Interpolation::Bezier {
                        return Err(self.err(
                            c.span(),
                            format!(
                                "`{which}` controls are used only by interpolation = \"bezier\", and {owner} uses \"{mode_name}\""
                            ),
                            format!("set interpolation = \"bezier\", or remove `{which}`"),
                        ));
                    }
                    let c = c.get_ref();
                    if let (Some(ct), None) = (&c.translation, &k.translation) {
                        return Err(self.err(
                            ct.span(),
                            format!("{owner}: keys[{i}] has `{which}.translation` but sets no translation"),
                            "a control belongs to a key's value: set the key's translation too, or remove the control",
                        ));
                    }
                    if let (Some(cr), None) = (&c.rotation, &k.rotation) {
                        return Err(self.err(
                            cr.span(),
                            format!("{owner}: keys[{i}] has `{which}.rotation` but sets no rotation"),
                            "a control belongs to a key's value: set the key's rotation too, or remove the control",
                        ));
                    }
                }
            }
            let position = k
                .translation
                .as_ref()
                .map(|v| self.vec3(v, "translation"))
                .transpose()?;
            if let Some(v) = &k.translation {
                let ctl = |c: Option<&raw::Controls>, what: &str| {
                    c.and_then(|c| c.translation.as_ref())
                        .map(|v| self.vec3(v, what))
                        .transpose()
                };
                tk.push(Key {
                    t,
                    value: position.unwrap_or_default(),
                    inn: ctl(k.inn.as_ref().map(Spanned::get_ref), "in.translation")?,
                    out: ctl(k.out.as_ref().map(Spanned::get_ref), "out.translation")?,
                });
                tk_src.push((i, v.span()));
            }
            if let Some(r) = &k.rotation {
                let ctl = |c: Option<&raw::Controls>| {
                    c.and_then(|c| c.rotation.as_ref())
                        .map(|r| self.rotation(r, position, owner, i))
                        .transpose()
                };
                rk.push(Key {
                    t,
                    value: self.rotation(r, position, owner, i)?,
                    inn: ctl(k.inn.as_ref().map(Spanned::get_ref))?,
                    out: ctl(k.out.as_ref().map(Spanned::get_ref))?,
                });
                rk_src.push((i, r.span()));
            }
        }
        let ends_span = ends.as_ref().map(|e| e.span());
        let translation = Channel::new(tk, mode, end_rule).map_err(|e| {
            self.channel_error(
                e,
                owner,
                "translation",
                keys,
                &tk_src,
                ends_span.clone(),
                mode_name,
            )
        })?;
        let rotation = Channel::new(rk, mode, end_rule).map_err(|e| {
            self.channel_error(
                e,
                owner,
                "rotation",
                keys,
                &rk_src,
                ends_span.clone(),
                mode_name,
            )
        })?;
        Ok(Animation {
            translation,
            rotation,
        })
    }

    #[allow(clippy::too_many_arguments)]
    fn channel_error(
        &self,
        e: ChannelError,
        owner: &str,
        channel: &str,
        keys: &[Spanned<raw::Key>],
        src: &[(usize, Range<usize>)],
        ends_span: Option<Range<usize>>,
        mode_name: &str,
    ) -> SourceError {
        let ends_at = || ends_span.clone().unwrap_or(0..0);
        match e {
            ChannelError::NotIncreasing { key, t, prev } => {
                let (i, _) = src[key];
                let (p, _) = src[key - 1];
                self.err(
                    keys[i].get_ref().t.span(),
                    format!(
                        "key times must increase: {owner} keys[{i}] has t = {t}, not after the previous {channel} key (keys[{p}], t = {prev})"
                    ),
                    "the keys of a channel need strictly increasing times: sort the keys by time, or remove the duplicate",
                )
            }
            ChannelError::NonFiniteTime { key } => {
                let (i, _) = src[key];
                self.err(
                    keys[i].get_ref().t.span(),
                    "key time must be a finite number",
                    "write t in seconds as a finite number",
                )
            }
            ChannelError::TooFewForPhantom { count } => self.err(
                ends_at(),
                format!(
                    "phantom ends need at least 4 keys per channel, and the {channel} channel of {owner} has {count}"
                ),
                "the first and last keys are only neighbours: add keys, or use ends = \"reflect\"",
            ),
            ChannelError::PhantomNeedsCubic => self.err(
                ends_at(),
                format!("phantom ends work only with catmull-rom and bezier, and {owner} uses \"{mode_name}\""),
                "use interpolation = \"catmull-rom\" or \"bezier\", or ends = \"reflect\"",
            ),
            ChannelError::CyclicNotClosed => {
                let (i, span) = src[src.len() - 1].clone();
                let (f, _) = src[0];
                self.err(
                    span,
                    format!(
                        "cyclic ends: the last {channel} key (keys[{i}]) of {owner} must equal the first (keys[{f}]) to close the loop"
                    ),
                    format!(
                        "repeat the first key's {channel} at the last key (within 1e-5; rotations up to sign), or use ends = \"reflect\""
                    ),
                )
            }
        }
    }

    /// A rotation in any of its forms → a unit quaternion. `position` is the key's
    /// translation (for `look_at`).
    fn rotation(
        &self,
        r: &Spanned<raw::Rotation>,
        position: Option<DVec3>,
        owner: &str,
        key: usize,
    ) -> Result<DQuat> {
        let f = &r.get_ref().0;
        const FORMS: &str = "a rotation is { w, x, y, z }, { axis = [x, y, z], degrees }, { look_at = [x, y, z], up = [x, y, z] } or { euler = [x, y, z], order = \"xyz\" }";
        let quat = f.w.is_some() || f.x.is_some() || f.y.is_some() || f.z.is_some();
        let axis = f.axis.is_some() || f.degrees.is_some();
        let look = f.look_at.is_some() || f.up.is_some();
        let euler = f.euler.is_some() || f.order.is_some();
        let forms = [quat, axis, look, euler].iter().filter(|b| **b).count();
        if forms != 1 {
            let msg = if forms == 0 {
                "empty rotation table"
            } else {
                "this rotation mixes fields of different forms"
            };
            return Err(self.err(r.span(), msg, FORMS));
        }
        let missing = |what: &str, form: &str| {
            self.err(
                r.span(),
                format!("this rotation lacks `{what}`"),
                format!("the {form} form needs all of its fields; {FORMS}"),
            )
        };
        if quat {
            let mut c = [0.0; 4];
            for (slot, (v, name)) in
                c.iter_mut()
                    .zip([(&f.w, "w"), (&f.x, "x"), (&f.y, "y"), (&f.z, "z")])
            {
                // A missing component is 0: `{ w = 0, y = 1 }` is 180° about y.
                if let Some(v) = v {
                    *slot = self.finite(v, name)?;
                }
            }
            let q = DQuat::from_xyzw(c[1], c[2], c[3], c[0]);
            let len = q.length();
            if !(len > 1e-12 && len.is_finite()) {
                return Err(self.err(
                    r.span(),
                    "the zero quaternion is not a rotation",
                    "give a non-zero { w, x, y, z } (it is normalised on load); { w = 1, x = 0, y = 0, z = 0 } is no rotation",
                ));
            }
            return Ok(q / len);
        }
        if axis {
            let a = f
                .axis
                .as_ref()
                .ok_or_else(|| missing("axis", "{ axis, degrees }"))?;
            let d = f
                .degrees
                .as_ref()
                .ok_or_else(|| missing("degrees", "{ axis, degrees }"))?;
            let a = self.nonzero_dir(a, "axis")?;
            let deg = self.finite(d, "degrees")?;
            return Ok(DQuat::from_axis_angle(a, deg.to_radians()));
        }
        if look {
            let target = f
                .look_at
                .as_ref()
                .ok_or_else(|| missing("look_at", "{ look_at, up }"))?;
            let Some(eye) = position else {
                return Err(self.err(
                    r.span(),
                    format!("{owner}: keys[{key}] uses look_at but sets no translation"),
                    "look_at aims from the key's translation: add translation = [x, y, z] to this key",
                ));
            };
            let target_v = self.vec3(target, "look_at")?;
            let up = match &f.up {
                Some(u) => self.nonzero_dir(u, "up")?,
                None => DVec3::Y,
            };
            let dir = target_v - eye;
            if !dir.length().is_finite() || dir.length() <= 1e-9 {
                return Err(self.err(
                    target.span(),
                    "look_at target is at the key's translation: no direction to look",
                    "aim at a point away from the key's translation",
                ));
            }
            let fwd = dir.normalize();
            let side = fwd.cross(up);
            if side.is_nan() || side.length() <= 1e-6 {
                let at = f.up.as_ref().map_or(target.span(), |u| u.span());
                return Err(self.err(
                    at,
                    "`up` is parallel to the view direction, so the roll is undefined",
                    "give an up = [x, y, z] that is not parallel to the direction to the target",
                ));
            }
            return Ok(look_rotation(fwd, up));
        }
        let e = f
            .euler
            .as_ref()
            .ok_or_else(|| missing("euler", "{ euler, order }"))?;
        let angles = self.vec3(e, "euler")?;
        let order = match &f.order {
            None => "xyz".to_string(),
            Some(o) => {
                let s = o.get_ref().clone();
                let mut sorted: Vec<char> = s.chars().collect();
                sorted.sort_unstable();
                if sorted != ['x', 'y', 'z'] {
                    return Err(self.err(
                        o.span(),
                        format!("unknown Euler order `{s}`"),
                        "order is one of \"xyz\", \"xzy\", \"yxz\", \"yzx\", \"zxy\", \"zyx\" (lower case, extrinsic: the first letter's rotation is applied first)",
                    ));
                }
                s
            }
        };
        Ok(euler_rotation(angles, &order))
    }
}

/// The rotation whose local `−z` points along `fwd` (unit) and whose local `+y` leans toward
/// `up` (not parallel to `fwd`): columns `x = normalize(fwd × up)`, `y = x × fwd`, `z = −fwd`.
#[must_use]
pub fn look_rotation(fwd: DVec3, up: DVec3) -> DQuat {
    let x = fwd.cross(up).normalize();
    let y = x.cross(fwd);
    DQuat::from_mat3(&DMat3::from_cols(x, y, -fwd)).normalize()
}

/// Euler angles in degrees about x, y and z (`angles.x` about x, …), applied about the fixed
/// (world) axes in `order`, first letter first: `"xyz"` is `R_z R_y R_x`, like scipy's
/// lower-case (extrinsic) `"xyz"` and Blender's `XYZ Euler`.
#[must_use]
pub fn euler_rotation(angles: DVec3, order: &str) -> DQuat {
    let mut q = DQuat::IDENTITY;
    for c in order.chars() {
        let (axis, a) = match c {
            'x' => (DVec3::X, angles.x),
            'y' => (DVec3::Y, angles.y),
            _ => (DVec3::Z, angles.z),
        };
        q = DQuat::from_axis_angle(axis, a.to_radians()) * q;
    }
    q
}

fn mode_name(m: Interpolation) -> &'static str {
    match m {
        Interpolation::Step => "step",
        Interpolation::Linear => "linear",
        Interpolation::CatmullRom => "catmull-rom",
        Interpolation::Bezier => "bezier",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(src: &str) -> Result<Scene, SourceError> {
        Scene::parse(src, Path::new("test.toml"))
    }

    /// The error's line, column and message for `src`.
    #[track_caller]
    fn refuse(src: &str) -> (usize, usize, String) {
        match parse(src) {
            Ok(_) => panic!("accepted:\n{src}"),
            Err(e) => (
                e.line,
                e.column,
                format!("{} / {}", e.message, e.help.unwrap_or_default()),
            ),
        }
    }

    const SPEC_EXAMPLE: &str = r##"
[render]
width = 640
height = 360
fps = 24
start = 0.0
end = 4.0
background = "#1d1f27"
antialias = 4

[camera]
fov_degrees = 45
near = 0.1
far = 100.0
interpolation = "catmull-rom"
keys = [ { t = 0.0, translation = [0, 1, 6] } ]

[[object]]
name = "base"

[[object]]
name = "arm"
mesh = "cube"
color = "#e07a5f"
scale = [1, 1, 1]
unlit = false
parent = "base"
interpolation = "bezier"
ends = "reflect"
keys = [
  { t = 0.0, translation = [0, 0, 0], rotation = { w = 1, x = 0, y = 0, z = 0 },
    out = { translation = [0.5, 1, 0] } },        # d_0, used by "bezier"
  { t = 1.5, rotation = { axis = [0, 1, 0], degrees = 90 } },
  { t = 3.0, translation = [2, 0, 0],
    in = { translation = [1.5, 1, 0] } },         # e_0, used by "bezier"
]
"##;

    #[test]
    fn the_spec_example_loads() {
        let s = parse(SPEC_EXAMPLE).unwrap();
        assert_eq!(
            (s.render.width, s.render.height, s.render.fps),
            (640, 360, 24.0)
        );
        assert_eq!(s.frame_count(), 97);
        assert_eq!(s.objects[1].parent, Some(0));
        let arm = &s.objects[1].animation;
        assert_eq!(arm.translation.keys().len(), 2);
        assert_eq!(arm.rotation.keys().len(), 2);
        let seg = arm.translation.segments()[0].bezier;
        assert_eq!(seg.d, DVec3::new(0.5, 1.0, 0.0));
        assert_eq!(seg.e, DVec3::new(1.5, 1.0, 0.0));
        let r = arm.rotation.eval(1.5).unwrap();
        let want = DQuat::from_rotation_y(std::f64::consts::FRAC_PI_2);
        assert!(r.abs_diff_eq(want, 1e-15), "{r}");
        let c = (s.objects[1].color * 255.0).round();
        assert_eq!(c, Vec3::new(224.0, 122.0, 95.0));
    }

    #[test]
    fn defaults() {
        let s = parse("[[object]]\nname = \"a\"\n").unwrap();
        let r = &s.render;
        assert_eq!((r.width, r.height, r.fps, r.antialias), (640, 360, 24.0, 4));
        assert_eq!((r.start, r.end, s.frame_count()), (0.0, 0.0, 1));
        assert_eq!(r.ambient, 0.15);
        assert_eq!((r.background * 255.0).round(), Vec3::new(29.0, 31.0, 39.0));
        assert_eq!(s.camera.fov_degrees, 45.0);
        assert_eq!((s.camera.near, s.camera.far), (0.1, 100.0));
        let o = &s.objects[0];
        assert_eq!(o.mesh, MeshSpec::Builtin(BuiltinMesh::Cube));
        assert_eq!((o.color * 255.0).round(), Vec3::splat(204.0));
        assert_eq!(
            (o.scale, o.unlit, o.ks, o.shininess, o.motion_path),
            (DVec3::ONE, false, 0.5, 32.0, false)
        );
        assert_eq!(s.lights.len(), 1);
        assert!((s.lights[0].direction - Vec3::new(-0.5, -1.0, -0.3).normalize()).length() < 1e-7);
        assert_eq!(s.camera_pose(0.0), crate::anim::Rbt::IDENTITY);
    }

    #[test]
    fn start_and_end_default_to_the_key_range() {
        let s = parse(
            "[camera]\nkeys = [{ t = -1, translation = [0, 0, 5] }]\n[[object]]\nname = \"a\"\nkeys = [{ t = 0.5, translation = [0, 0, 0] }, { t = 2, translation = [1, 0, 0] }]\n",
        )
        .unwrap();
        assert_eq!((s.render.start, s.render.end), (-1.0, 2.0));
        assert_eq!(s.frame_count(), 73);
    }

    #[test]
    fn located_refusals() {
        let cases: &[(&str, usize, usize, &str)] = &[
            ("[render]\nwidth = 0\n", 2, 9, "width must be an integer from 1 to 16384"),
            ("[render]\nwidth = 16384\nheight = 16384\n", 3, 10, "at most 67108864"),
            ("[render]\nfps = -1\n", 2, 7, "fps must be above 0"),
            ("[render]\nstart = 2\nend = 1\n", 2, 9, "comes after end"),
            ("[render]\nend = 1e7\n", 2, 7, "too many"),
            ("[render]\nend = 1e15\n", 2, 7, "at most 1e9 seconds"),
            ("[[object]]\nname = \"a\"\nkeys = [{ t = 1, translation = [0, 0, 0] }, { t = 1, translation = [1, 0, 0] }]\n", 3, 51, "keys[1] has t = 1"),
            ("[[object]]\nname = \"a\"\nkeys = [{ t = 0, rotation = { w = 0, x = 0, y = 0, z = 0 } }]\n", 3, 29, "zero quaternion"),
            ("[[object]]\nname = \"a\"\nends = \"phantom\"\nkeys = [{ t = 0, translation = [0, 0, 0] }, { t = 1, translation = [1, 0, 0] }]\n", 3, 8, "at least 4 keys"),
            ("[[object]]\nname = \"a\"\nends = \"cyclic\"\nkeys = [{ t = 0, translation = [0, 0, 0] }, { t = 1, translation = [1, 0, 0] }]\n", 4, 68, "close the loop"),
            ("[[object]]\nname = \"a\"\nparent = \"b\"\n", 3, 10, "no object is named `b`"),
            ("[[object]]\nname = \"a\"\nparent = \"b\"\n[[object]]\nname = \"b\"\nparent = \"a\"\n", 3, 10, "a → b → a"),
            ("[[object]]\nname = \"a\"\n[[object]]\nname = \"a\"\n", 4, 8, "duplicate object name `a` (first used on line 2)"),
            ("[[object]]\nname = \"a\"\nkeys = [{ t = 0, translation = [0, 0, 0], out = { translation = [1, 0, 0] } }]\n", 3, 49, "only by interpolation = \"bezier\""),
            ("[[object]]\nname = \"a\"\nmesh = \"teapot\"\n", 3, 8, "unknown mesh `teapot`"),
            ("[[object]]\nname = \"a\"\nmesh = \"nothere.obj\"\n", 3, 8, "not found"),
            ("[[object]]\nname = \"a\"\nkeys = [{ t = 0 }]\n", 3, 9, "neither translation nor rotation"),
            ("[[object]]\nname = \"a\"\nkeys = [{ t = 0, rotation = { look_at = [0, 0, 0] } }]\n", 3, 29, "sets no translation"),
            ("[[object]]\nname = \"a\"\nscale = 0\n", 3, 9, "non-zero"),
            ("[[object]]\nname = \"a\"\ncolor = [1, 2, 0]\n", 3, 9, "outside [0, 1]"),
            ("[camera]\nfov_degrees = 180\n", 2, 15, "below 180"),
            ("[camera]\nnear = 1\nfar = 0.5\n", 3, 7, "above near"),
            ("[[light]]\ndirection = [0, 0, 0]\n", 2, 13, "zero vector"),
            ("[[object]]\nname = \"a\"\nkeys = [{ t = nan, translation = [0, 0, 0] }]\n", 3, 15, "finite"),
            ("[[object]]\nname = \"a\"\nkeys = [{ t = 0, translation = [0, inf, 0] }]\n", 3, 32, "not finite"),
            ("[rendr]\n", 1, 2, "unknown field `rendr`"),
            ("[[object]]\nname = \"a\"\nends = \"loop\"\n", 3, 8, "expected one of `reflect`, `phantom`, `cyclic`"),
            ("x = [\n", 1, 6, ""),
        ];
        let mut bad = Vec::new();
        for &(src, line, col, text) in cases {
            let (l, c, msg) = refuse(src);
            if (l, c) != (line, col) || !msg.contains(text) {
                let at = src.lines().nth(l - 1).unwrap_or("");
                bad.push(format!(
                    "for\n{src}got {l}:{c} (`{at}`): {msg}\nwanted {line}:{col}: …{text}…\n"
                ));
            }
        }
        assert!(bad.is_empty(), "{}", bad.join("\n"));
    }

    #[test]
    fn quaternion_components_default_to_zero_and_are_normalised() {
        let s =
            parse("[[object]]\nname = \"a\"\nkeys = [{ t = 0, rotation = { w = 0, y = 2 } }]\n")
                .unwrap();
        let r = s.objects[0].animation.rotation.eval(0.0).unwrap();
        assert_eq!(r, DQuat::from_xyzw(0.0, 1.0, 0.0, 0.0));
    }

    #[test]
    fn euler_angles_are_extrinsic_in_the_named_order() {
        let (x, y, z) = (20f64, -35f64, 70f64);
        let q = euler_rotation(DVec3::new(x, y, z), "xyz");
        // Extrinsic x, then y, then z = R_z R_y R_x = glam's intrinsic ZYX.
        let want = DQuat::from_euler(
            glam::EulerRot::ZYX,
            z.to_radians(),
            y.to_radians(),
            x.to_radians(),
        );
        assert!(q.abs_diff_eq(want, 1e-15), "{q} vs {want}");
        let q = euler_rotation(DVec3::new(x, y, z), "zxy");
        let want = DQuat::from_rotation_y(y.to_radians())
            * DQuat::from_rotation_x(x.to_radians())
            * DQuat::from_rotation_z(z.to_radians());
        assert!(q.abs_diff_eq(want, 1e-15), "{q} vs {want}");
        let s = parse("[[object]]\nname = \"a\"\nkeys = [{ t = 0, rotation = { euler = [90, 0, 0], order = \"yzx\" } }]\n").unwrap();
        let r = s.objects[0].animation.rotation.eval(0.0).unwrap();
        assert!(
            r.abs_diff_eq(DQuat::from_rotation_x(std::f64::consts::FRAC_PI_2), 1e-15),
            "{r}"
        );
    }

    #[test]
    fn look_at_aims_minus_z_at_the_target_with_y_up() {
        let s = parse(
            "[camera]\nkeys = [{ t = 0, translation = [4, 3, 5], rotation = { look_at = [1, 1, -1] } }, { t = 1, translation = [0, 0, 0], rotation = { look_at = [0, 0, -5], up = [1, 0, 0] } }]\n",
        )
        .unwrap();
        let cam = s.camera_pose(0.0);
        let fwd = cam.r * DVec3::NEG_Z;
        let want = (DVec3::new(1.0, 1.0, -1.0) - DVec3::new(4.0, 3.0, 5.0)).normalize();
        assert!((fwd - want).length() < 1e-14, "{fwd} vs {want}");
        // The target lands on the view axis: x = y = 0, z < 0 in camera space.
        let c = cam.inverse().apply(DVec3::new(1.0, 1.0, -1.0));
        assert!(c.x.abs() < 1e-14 && c.y.abs() < 1e-14 && c.z < 0.0, "{c}");
        // Local +y leans toward up (+y here) and stays perpendicular to the view.
        let up = cam.r * DVec3::Y;
        assert!(up.y > 0.0 && up.dot(fwd).abs() < 1e-14, "{up}");
        let cam = s.camera_pose(1.0);
        assert!((cam.r * DVec3::Y - DVec3::X).length() < 1e-14);
        let refuse = |src: &str| parse(src).unwrap_err().message;
        assert!(refuse("[camera]\nkeys = [{ t = 0, translation = [0, 0, 0], rotation = { look_at = [0, 5, 0] } }]\n").contains("parallel"));
        assert!(refuse("[camera]\nkeys = [{ t = 0, translation = [1, 2, 3], rotation = { look_at = [1, 2, 3] } }]\n").contains("no direction"));
    }

    #[test]
    fn world_poses_follow_parent_chains_declared_in_any_order() {
        let s = parse(
            r#"
[[object]]
name = "hand"
parent = "arm"
keys = [{ t = 0, translation = [0, 1, 0] }]
[[object]]
name = "arm"
parent = "base"
keys = [{ t = 0, translation = [1, 0, 0], rotation = { axis = [0, 0, 1], degrees = 90 } }]
[[object]]
name = "base"
keys = [{ t = 0, translation = [0, 0, 2] }]
"#,
        )
        .unwrap();
        let mut out = Vec::new();
        s.world_poses(0.0, &mut out);
        // hand: base ∘ arm ∘ hand applied to the origin = (0,0,2) + (1,0,0) + Rz(90°)(0,1,0).
        let p = out[0].apply(DVec3::ZERO);
        let want =
            DVec3::new(0.0, 0.0, 2.0) + DVec3::new(1.0, 0.0, 0.0) + DVec3::new(-1.0, 0.0, 0.0);
        assert!((p - want).length() < 1e-12, "{p}");
        assert!((out[1].apply(DVec3::ZERO) - DVec3::new(1.0, 0.0, 2.0)).length() < 1e-12);
    }
}
