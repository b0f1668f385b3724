//! The scene file as written: serde types that mirror the TOML, with the source span of every
//! value (`toml::Spanned`) so that validation (`load.rs`) can point at the offending text.
//!
//! Every table denies unknown fields: a typo is an error that lists the allowed names. Fields
//! that take several forms (a scale as a number or a
//! vector, a mesh as a name or a table, a rotation as one of four tables) have hand-written
//! visitors so that a wrong form gets a message that names the allowed ones.

use std::fmt;

use serde::de::{self, value::MapAccessDeserializer, Deserializer, MapAccess, SeqAccess, Visitor};
use serde::Deserialize;
use toml::Spanned;

pub use crate::spline::{Ends, Interpolation};

/// The whole file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct File {
    pub render: Option<Spanned<Render>>,
    pub camera: Option<Spanned<Camera>>,
    #[serde(default)]
    pub object: Vec<Spanned<Object>>,
    #[serde(default)]
    pub light: Vec<Spanned<Light>>,
}

/// `[render]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Render {
    pub width: Option<Spanned<i64>>,
    pub height: Option<Spanned<i64>>,
    pub fps: Option<Spanned<f64>>,
    pub start: Option<Spanned<f64>>,
    pub end: Option<Spanned<f64>>,
    pub background: Option<Spanned<Color>>,
    pub antialias: Option<Spanned<i64>>,
    pub ambient: Option<Spanned<f64>>,
    pub color: Option<Spanned<String>>,
}

/// `[camera]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Camera {
    pub fov_degrees: Option<Spanned<f64>>,
    pub near: Option<Spanned<f64>>,
    pub far: Option<Spanned<f64>>,
    /// `"perspective"` (default) or `"orthographic"`.
    pub projection: Option<Spanned<String>>,
    /// Orthographic: half the view's height in scene units.
    pub ymag: Option<Spanned<f64>>,
    pub interpolation: Option<Spanned<Interpolation>>,
    pub ends: Option<Spanned<Ends>>,
    #[serde(default)]
    pub keys: Vec<Spanned<Key>>,
}

/// `[[object]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Object {
    pub name: Option<Spanned<String>>,
    pub mesh: Option<Spanned<Mesh>>,
    pub color: Option<Spanned<Color>>,
    pub scale: Option<Spanned<Scale>>,
    pub unlit: Option<bool>,
    pub parent: Option<Spanned<String>>,
    pub interpolation: Option<Spanned<Interpolation>>,
    pub ends: Option<Spanned<Ends>>,
    #[serde(default)]
    pub keys: Vec<Spanned<Key>>,
    pub ks: Option<Spanned<f64>>,
    pub shininess: Option<Spanned<f64>>,
    pub motion_path: Option<Spanned<MotionPath>>,
    /// A glTF file placed under this object (relative to the scene file).
    pub model: Option<Spanned<String>>,
    /// The model's animations: names or indices, comma-separated, or `all`.
    pub animation: Option<Spanned<String>>,
    /// The model's scene: a name or an index.
    pub gltf_scene: Option<Spanned<NameOrIndex>>,
    /// With `model`: light the scene with the model's `KHR_lights_punctual` lights too.
    pub model_lights: Option<Spanned<bool>>,
    /// A PNG or JPEG image (relative to the scene file) that multiplies `color`.
    pub texture: Option<Spanned<String>>,
    /// With `texture`: `uv' = scale ⊙ uv`, one number or `[su, sv]`.
    pub uv_scale: Option<Spanned<UvScale>>,
    /// With `texture`: `"nearest"`, `"bilinear"` or `"trilinear"`.
    pub texture_filter: Option<Spanned<String>>,
    /// With `texture`: `"repeat"`, `"clamp"` or `"mirror"`.
    pub texture_wrap: Option<Spanned<String>>,
}

/// `uv_scale`: one number for both axes or `[su, sv]`.
pub type UvScale = PerAxis<2>;

/// A name or an index (`gltf_scene = "Scene"` or `gltf_scene = 1`).
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum NameOrIndex {
    Index(u64),
    Name(String),
}

/// `motion_path = true | false | "keys"`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum MotionPath {
    /// `true` or `false`.
    Show(bool),
    /// A string: valid only if it is `"keys"` (checked in `objects.rs`).
    Named(String),
}

impl<'de> Deserialize<'de> for MotionPath {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(MotionPathVisitor)
    }
}

struct MotionPathVisitor;

impl<'de> Visitor<'de> for MotionPathVisitor {
    type Value = MotionPath;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(r#"true, false or "keys""#)
    }
    fn visit_bool<E: de::Error>(self, v: bool) -> Result<MotionPath, E> {
        Ok(MotionPath::Show(v))
    }
    fn visit_str<E: de::Error>(self, s: &str) -> Result<MotionPath, E> {
        Ok(MotionPath::Named(s.to_string()))
    }
}

/// `[[light]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Light {
    pub direction: Option<Spanned<V3>>,
    pub color: Option<Spanned<Color>>,
    pub intensity: Option<Spanned<f64>>,
}

/// One key of `keys = [ … ]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Key {
    pub t: Spanned<f64>,
    pub translation: Option<Spanned<V3>>,
    pub rotation: Option<Spanned<Rotation>>,
    /// Keyed scale, `[x, y, z]` or one number; multiplies the static `scale`.
    pub scale: Option<Spanned<Scale>>,
    /// Camera keys only: the vertical field of view in degrees.
    pub fov: Option<Spanned<f64>>,
    #[serde(rename = "in")]
    pub inn: Option<Spanned<Controls>>,
    pub out: Option<Spanned<Controls>>,
}

/// `in = { … }` / `out = { … }`: explicit Bezier controls, per channel.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Controls {
    pub translation: Option<Spanned<V3>>,
    pub rotation: Option<Spanned<Rotation>>,
    pub scale: Option<Spanned<Scale>>,
}

/// Three numbers `[x, y, z]` (integers are fine).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct V3(pub [f64; 3]);

impl<'de> Deserialize<'de> for V3 {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_seq(V3Visitor)
    }
}

struct V3Visitor;

impl<'de> Visitor<'de> for V3Visitor {
    type Value = V3;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("an array of 3 numbers [x, y, z]")
    }
    fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<V3, A::Error> {
        numbers(seq, &self).map(V3)
    }
}

/// A colour as written (the grammar of `crate::color`, checked in `load.rs`).
pub type Color = toml::Value;

/// `scale`: one number for the three axes or `[x, y, z]`.
pub type Scale = PerAxis<3>;

/// One number for every axis, or an array of `N` numbers (integers are fine): `scale`
/// (`N = 3`) and `uv_scale` (`N = 2`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PerAxis<const N: usize>(pub [f64; N]);

impl<'de, const N: usize> Deserialize<'de> for PerAxis<N> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(PerAxisVisitor::<N>)
    }
}

struct PerAxisVisitor<const N: usize>;

impl<'de, const N: usize> Visitor<'de> for PerAxisVisitor<N> {
    type Value = PerAxis<N>;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        if N == 2 {
            f.write_str("a UV scale: a number, or an array of 2 numbers [su, sv]")
        } else {
            f.write_str("a scale: a number, or an array of 3 numbers [x, y, z]")
        }
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<PerAxis<N>, E> {
        Ok(PerAxis([v as f64; N]))
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<PerAxis<N>, E> {
        Ok(PerAxis([v as f64; N]))
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<PerAxis<N>, E> {
        Ok(PerAxis([v; N]))
    }
    fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<PerAxis<N>, A::Error> {
        numbers(seq, &self).map(PerAxis)
    }
}

/// Exactly `N` numbers from `seq`; a shorter or longer array is an error that counts its
/// elements and says what was `expected`.
fn numbers<'de, A: SeqAccess<'de>, const N: usize>(
    mut seq: A,
    expected: &dyn de::Expected,
) -> Result<[f64; N], A::Error> {
    let mut v = [0.0; N];
    for (i, slot) in v.iter_mut().enumerate() {
        *slot = seq
            .next_element::<f64>()?
            .ok_or_else(|| de::Error::invalid_length(i, expected))?;
    }
    let mut extra = 0;
    while seq.next_element::<de::IgnoredAny>()?.is_some() {
        extra += 1;
    }
    if extra > 0 {
        return Err(de::Error::invalid_length(N + extra, expected));
    }
    Ok(v)
}

/// `mesh`: a name or `.obj` path, or a table with a `shape` or an `obj`.
#[derive(Debug)]
pub enum Mesh {
    Name(String),
    /// Boxed: a table is much larger than a name.
    Table(Box<MeshTable>),
}

/// `mesh = { shape = "sphere", segments = 32, rings = 16 }` or `mesh = { obj = "a.obj" }`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshTable {
    pub shape: Option<Spanned<String>>,
    pub obj: Option<Spanned<String>>,
    pub segments: Option<Spanned<i64>>,
    pub rings: Option<Spanned<i64>>,
    pub major: Option<Spanned<f64>>,
    pub minor: Option<Spanned<f64>>,
    pub patches: Option<Spanned<Patches>>,
    pub subdivisions: Option<Spanned<i64>>,
    pub degree: Option<Spanned<Vec<i64>>>,
}

/// `patches = "file.bpt"` or `patches = [[[x, y, z], …], …]` (inline control points).
#[derive(Debug)]
pub enum Patches {
    /// A `.bpt` file, relative to the scene file.
    File(String),
    /// One list of points per patch.
    Inline(Vec<Spanned<Vec<Spanned<V3>>>>),
}

impl<'de> Deserialize<'de> for Patches {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(PatchesVisitor)
    }
}

struct PatchesVisitor;

impl<'de> Visitor<'de> for PatchesVisitor {
    type Value = Patches;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(
            r#"a .bpt file name, or a list of patches, each a list of control points [x, y, z]"#,
        )
    }
    fn visit_str<E: de::Error>(self, s: &str) -> Result<Patches, E> {
        Ok(Patches::File(s.to_string()))
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Patches, A::Error> {
        let mut out = Vec::new();
        while let Some(p) = seq.next_element::<Spanned<Vec<Spanned<V3>>>>()? {
            out.push(p);
        }
        Ok(Patches::Inline(out))
    }
}

impl<'de> Deserialize<'de> for Mesh {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(MeshVisitor)
    }
}

struct MeshVisitor;

impl<'de> Visitor<'de> for MeshVisitor {
    type Value = Mesh;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(
            r#"a mesh: "cube", "sphere", "plane", "cylinder", "cone", "torus", "axes", a path ending in ".obj", or a table such as { shape = "sphere", segments = 32, rings = 16 } or { patches = "teapot.bpt", subdivisions = 12 }"#,
        )
    }
    fn visit_str<E: de::Error>(self, s: &str) -> Result<Mesh, E> {
        Ok(Mesh::Name(s.to_string()))
    }
    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Mesh, A::Error> {
        MeshTable::deserialize(MapAccessDeserializer::new(map)).map(|t| Mesh::Table(Box::new(t)))
    }
}

/// A rotation in any of its forms; which form it is gets decided (and checked) in `load.rs`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotationFields {
    pub w: Option<Spanned<f64>>,
    pub x: Option<Spanned<f64>>,
    pub y: Option<Spanned<f64>>,
    pub z: Option<Spanned<f64>>,
    pub axis: Option<Spanned<V3>>,
    pub degrees: Option<Spanned<f64>>,
    pub look_at: Option<Spanned<V3>>,
    pub up: Option<Spanned<V3>>,
    pub euler: Option<Spanned<V3>>,
    pub order: Option<Spanned<String>>,
    pub arcball: Option<Spanned<Arcball>>,
}

/// `arcball = { from = [x, y], to = [x, y], center = [x, y], radius = r }`, in pixels.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Arcball {
    pub from: Spanned<Vec<f64>>,
    pub to: Spanned<Vec<f64>>,
    pub center: Option<Spanned<Vec<f64>>>,
    pub radius: Option<Spanned<f64>>,
}

/// `rotation = { … }`.
#[derive(Debug)]
pub struct Rotation(pub RotationFields);

impl<'de> Deserialize<'de> for Rotation {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(RotationVisitor)
    }
}

struct RotationVisitor;

impl<'de> Visitor<'de> for RotationVisitor {
    type Value = Rotation;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(
            "a rotation table: { w, x, y, z }, { axis = [x, y, z], degrees }, { look_at = [x, y, z], up = [x, y, z] }, { euler = [x, y, z], order = \"xyz\" } or { arcball = { from = [x, y], to = [x, y] } }",
        )
    }
    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Rotation, A::Error> {
        RotationFields::deserialize(MapAccessDeserializer::new(map)).map(Rotation)
    }
}
