//! `KHR_draco_mesh_compression` primitives, decoded by `draco-core` (a pure-Rust port of
//! Google's Draco decoder, sequential and EdgeBreaker meshes).
//!
//! Each compressed primitive names a buffer view with the Draco stream and maps each of its
//! glTF attributes to a Draco attribute's unique id. The stream is decoded once; then each
//! mapped attribute's accessor (and the `indices` accessor) is given a new buffer view over
//! the decoded values, converted to the accessor's own component type, so that everything
//! downstream reads them as any other accessor's. Attributes that are not mapped, and morph
//! targets, keep their own uncompressed accessors.
//!
//! Counts are checked before anything is written: the accessor's `count` must be the
//! stream's point count (or three times its face count for `indices`), and the stream's
//! decoded size is capped at [`MAX_BYTES`].

use std::collections::{BTreeMap, HashMap};

use draco_core::{
    DataType, DecodeLimits, DecoderBuffer, Mesh, MeshDecoder, PointAttribute, PointIndex,
};
use serde::Deserialize;

use super::super::error::{GltfErrorKind, Result};
use super::super::file::MAX_BYTES;
use super::super::raw;

/// The extension's name.
pub const DRACO: &str = "KHR_draco_mesh_compression";

/// A primitive's `KHR_draco_mesh_compression` object.
#[derive(Debug, Deserialize)]
#[serde(rename_all = "camelCase")]
struct DracoPrimitive {
    buffer_view: usize,
    attributes: BTreeMap<String, u32>,
}

/// A decoded Draco stream: triangles of point indices and attributes by unique id.
pub struct Decoded {
    /// The mesh as `draco-core` gives it.
    mesh: Mesh,
}

impl Decoded {
    /// Points (vertices) in the stream.
    #[must_use]
    pub fn points(&self) -> usize {
        self.mesh.num_points()
    }

    /// Triangles in the stream.
    #[must_use]
    pub fn faces(&self) -> usize {
        self.mesh.num_faces()
    }

    /// The corner indices, three per triangle.
    #[must_use]
    pub fn indices(&self) -> Vec<u32> {
        self.mesh
            .faces()
            .iter()
            .flat_map(|f| f.map(|p| p.0))
            .collect()
    }

    fn attribute(&self, unique_id: u32) -> Option<&PointAttribute> {
        self.mesh.attribute_by_unique_id(unique_id)
    }

    /// Attribute `unique_id`'s values, `components` per point as `f64` (integers as they are,
    /// not normalized), or why not.
    pub fn values(
        &self,
        unique_id: u32,
        components: usize,
    ) -> std::result::Result<Vec<f64>, String> {
        let att = self
            .attribute(unique_id)
            .ok_or_else(|| format!("the stream has no attribute with id {unique_id}"))?;
        let have = usize::from(att.num_components());
        if have < components {
            return Err(format!(
                "attribute id {unique_id} has {have} components, the accessor needs {components}"
            ));
        }
        let dt = att.data_type();
        let width = dt.byte_length();
        if width == 0 || matches!(dt, DataType::Invalid) {
            return Err(format!("attribute id {unique_id} has no data type"));
        }
        let stride = usize::try_from(att.byte_stride()).unwrap_or(0);
        let data = att.buffer().data();
        let points = self.points();
        let mut out = Vec::with_capacity(points * components);
        for p in 0..points {
            let v = att.mapped_index(PointIndex(p as u32)).0 as usize;
            let start = v.checked_mul(stride);
            let Some(bytes) = start.and_then(|s| data.get(s..s + components * width)) else {
                return Err(format!(
                    "attribute id {unique_id}: point {p} maps to value {v}, past its {} values",
                    att.size()
                ));
            };
            out.extend(bytes.chunks_exact(width).map(|b| scalar(dt, b)));
        }
        Ok(out)
    }
}

/// One scalar of type `dt` at `b`, as `f64`.
fn scalar(dt: DataType, b: &[u8]) -> f64 {
    let a = |n: usize| -> [u8; 8] {
        let mut x = [0u8; 8];
        x[..n].copy_from_slice(&b[..n]);
        x
    };
    match dt {
        DataType::Int8 => f64::from(b[0] as i8),
        DataType::Uint8 | DataType::Bool => f64::from(b[0]),
        DataType::Int16 => f64::from(i16::from_le_bytes([b[0], b[1]])),
        DataType::Uint16 => f64::from(u16::from_le_bytes([b[0], b[1]])),
        DataType::Int32 => f64::from(i32::from_le_bytes([b[0], b[1], b[2], b[3]])),
        DataType::Uint32 => f64::from(u32::from_le_bytes([b[0], b[1], b[2], b[3]])),
        DataType::Int64 => i64::from_le_bytes(a(8)) as f64,
        DataType::Uint64 => u64::from_le_bytes(a(8)) as f64,
        DataType::Float32 => f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
        DataType::Float64 => f64::from_le_bytes(a(8)),
        _ => 0.0,
    }
}

/// Decodes one Draco stream, its decoded size capped at [`MAX_BYTES`].
pub fn decode(stream: &[u8]) -> std::result::Result<Decoded, String> {
    let mut limits = DecodeLimits::default();
    limits.max_decoded_bytes = MAX_BYTES;
    limits.max_points = MAX_BYTES / 4;
    limits.max_faces = MAX_BYTES / 12;
    let mut buffer = DecoderBuffer::new(stream).with_limits(limits);
    let mut mesh = Mesh::new();
    MeshDecoder::new()
        .decode(&mut buffer, &mut mesh)
        .map_err(|e| e.to_string())?;
    Ok(Decoded { mesh })
}

/// `(bytes, components)` of a glTF accessor's component type and type.
fn layout(accessor: &raw::Accessor) -> Option<(usize, usize)> {
    let size = match accessor.component_type {
        5120 | 5121 => 1,
        5122 | 5123 => 2,
        5125 | 5126 => 4,
        _ => return None,
    };
    let n = match accessor.kind.as_str() {
        "SCALAR" => 1,
        "VEC2" => 2,
        "VEC3" => 3,
        "VEC4" => 4,
        _ => return None,
    };
    Some((size, n))
}

/// `v` written as component type `ct`; `None` when it does not fit.
fn encode(v: f64, ct: u32, out: &mut Vec<u8>) -> Option<()> {
    let int = |lo: f64, hi: f64| (v.fract() == 0.0 && v >= lo && v <= hi).then_some(v);
    match ct {
        5120 => out.push(int(-128.0, 127.0)? as i8 as u8),
        5121 => out.push(int(0.0, 255.0)? as u8),
        5122 => out.extend_from_slice(&(int(-32768.0, 32767.0)? as i16).to_le_bytes()),
        5123 => out.extend_from_slice(&(int(0.0, 65535.0)? as u16).to_le_bytes()),
        5125 => out.extend_from_slice(&(int(0.0, 4_294_967_295.0)? as u32).to_le_bytes()),
        _ => out.extend_from_slice(&(v as f32).to_le_bytes()),
    }
    Some(())
}

/// Decodes every Draco-compressed primitive: its accessors are pointed at new buffer views
/// over the decoded values (one new buffer per stream, past the others).
pub(in super::super) fn decode_primitives(
    root: &mut raw::Root,
    buffers: &mut Vec<Vec<u8>>,
) -> Result<()> {
    // Accessor → (stream view, attribute id, or None for indices) it was filled from, so that
    // primitives sharing a stream share accessors, and a clash is caught.
    let mut filled: HashMap<usize, (usize, Option<u32>)> = HashMap::new();
    for mi in 0..root.meshes.len() {
        for pi in 0..root.meshes[mi].primitives.len() {
            let prim = &root.meshes[mi].primitives[pi];
            let Some(ext) = prim.extensions.as_ref().and_then(|e| e.get(DRACO)) else {
                continue;
            };
            let path = format!("meshes[{mi}].primitives[{pi}].extensions.{DRACO}");
            let d = DracoPrimitive::deserialize(ext)
                .map_err(|e| GltfErrorKind::at(&path, e.to_string()))?;
            let vi = d.buffer_view;
            let view_err = |message: String| GltfErrorKind::BufferView {
                index: vi,
                message: format!("({path}) {message}"),
            };
            let view = root.buffer_views.get(vi).ok_or_else(|| {
                GltfErrorKind::at(
                    format!("{path}.bufferView"),
                    format!(
                        "{vi} does not exist (the file has {})",
                        root.buffer_views.len()
                    ),
                )
            })?;
            let buf = buffers
                .get(view.buffer)
                .ok_or_else(|| view_err(format!("buffer {} does not exist", view.buffer)))?;
            let end = view.byte_offset.checked_add(view.byte_length);
            if end.is_none_or(|e| e > buf.len() as u64) {
                return Err(view_err(format!(
                    "byteOffset {} + byteLength {} reaches past the end of buffer {} ({} bytes)",
                    view.byte_offset,
                    view.byte_length,
                    view.buffer,
                    buf.len()
                )));
            }
            let stream =
                &buf[view.byte_offset as usize..(view.byte_offset + view.byte_length) as usize];
            let mut jobs: Vec<(usize, Option<u32>)> = Vec::new();
            if let Some(ix) = prim.indices {
                jobs.push((ix, None));
            }
            for (name, &uid) in &d.attributes {
                let Some(&acc) = prim.attributes.get(name) else {
                    return Err(GltfErrorKind::at(
                        format!("{path}.attributes.{name}"),
                        "names an attribute the primitive does not have",
                    ));
                };
                jobs.push((acc, Some(uid)));
            }
            // Accessors that another primitive filled from this very stream are done.
            let mut todo = Vec::new();
            for (acc, what) in jobs {
                match filled.get(&acc) {
                    Some(&(v, w)) if v == vi && w == what => {}
                    Some(_) => {
                        return Err(GltfErrorKind::accessor(
                            acc,
                            format!(
                                "({path}) is filled by two different Draco streams or attributes"
                            ),
                        ))
                    }
                    None => todo.push((acc, what)),
                }
            }
            if todo.is_empty() {
                continue;
            }
            let decoded = decode(stream)
                .map_err(|e| view_err(format!("the Draco stream cannot be decoded: {e}")))?;
            let mut out = Vec::new();
            let mut views = Vec::new();
            for (acc, what) in todo {
                let a = root.accessors.get(acc).ok_or_else(|| {
                    GltfErrorKind::at(
                        &path,
                        format!(
                            "accessor {acc} does not exist (the file has {})",
                            root.accessors.len()
                        ),
                    )
                })?;
                let aerr = |m: String| GltfErrorKind::accessor(acc, format!("({path}) {m}"));
                let (size, n) = layout(a).ok_or_else(|| {
                    aerr(format!(
                        "component type {} and type {} cannot hold Draco data",
                        a.component_type, a.kind
                    ))
                })?;
                let (values, want) = match what {
                    None => {
                        if n != 1 {
                            return Err(aerr(format!("indices of type {}, not SCALAR", a.kind)));
                        }
                        let ix = decoded.indices();
                        (
                            ix.into_iter().map(f64::from).collect::<Vec<_>>(),
                            decoded.faces() as u64 * 3,
                        )
                    }
                    Some(uid) => (
                        decoded
                            .values(uid, n)
                            .map_err(|m| aerr(format!("Draco {m}")))?,
                        decoded.points() as u64,
                    ),
                };
                if a.count != want {
                    return Err(aerr(format!(
                        "count is {}, but the Draco stream in bufferViews[{vi}] has {want} {}",
                        a.count,
                        if what.is_none() { "indices" } else { "points" }
                    )));
                }
                // Each element starts on a 4-byte boundary, as glTF wants of vertex data.
                while out.len() % 4 != 0 {
                    out.push(0);
                }
                let start = out.len();
                let elem = size * n;
                let stride = elem.div_ceil(4) * 4;
                let padded = what.is_some() && stride != elem;
                for (k, &v) in values.iter().enumerate() {
                    encode(v, a.component_type, &mut out).ok_or_else(|| {
                        aerr(format!(
                            "decoded value {v} (element {}) does not fit component type {}",
                            k / n,
                            a.component_type
                        ))
                    })?;
                    if padded && k % n == n - 1 {
                        out.resize(out.len() + stride - elem, 0);
                    }
                }
                views.push((
                    acc,
                    what,
                    start,
                    out.len() - start,
                    padded.then_some(stride as u64),
                ));
            }
            buffers.push(out);
            let b = buffers.len() - 1;
            for (acc, what, start, len, stride) in views {
                root.buffer_views.push(raw::BufferView {
                    buffer: b,
                    byte_offset: start as u64,
                    byte_length: len as u64,
                    byte_stride: stride,
                    extensions: None,
                });
                let a = &mut root.accessors[acc];
                a.buffer_view = Some(root.buffer_views.len() - 1);
                a.byte_offset = 0;
                filled.insert(acc, (vi, what));
            }
        }
    }
    Ok(())
}
