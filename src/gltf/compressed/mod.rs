//! Decoders for the compressed data that asset pipelines write, each a pure function from the
//! stored bytes to the decoded bytes, with its own error type:
//!
//! ```text
//! meshopt.rs   EXT_meshopt_compression / KHR_meshopt_compression buffer views
//! draco.rs     KHR_draco_mesh_compression primitives
//! webp.rs      EXT_texture_webp images
//! ```

pub mod draco;
pub mod meshopt;
#[cfg(test)]
mod meshopt_tests;
pub mod webp;

use serde::Deserialize;

use super::error::{GltfErrorKind, Result};
use super::file::MAX_BYTES;
use super::raw;

/// The two names of the meshopt extension; the ratified one first.
const MESHOPT: [&str; 2] = ["KHR_meshopt_compression", "EXT_meshopt_compression"];

/// A meshopt buffer view's stream, as the extension describes it.
#[derive(Debug, Deserialize)]
#[serde(rename_all = "camelCase")]
struct MeshoptView {
    buffer: usize,
    #[serde(default)]
    byte_offset: u64,
    byte_length: u64,
    byte_stride: u64,
    count: u64,
    mode: String,
    filter: Option<String>,
}

fn meshopt_ext(
    extensions: Option<&serde_json::Value>,
) -> Option<(&'static str, &serde_json::Value)> {
    let e = extensions?;
    MESHOPT
        .into_iter()
        .find_map(|name| e.get(name).map(|v| (name, v)))
}

/// True for a buffer that the meshopt extension marks as a fallback: its data is never read.
pub(super) fn is_fallback(buffer: &raw::Buffer) -> bool {
    meshopt_ext(buffer.extensions.as_ref())
        .is_some_and(|(_, v)| v.get("fallback").and_then(serde_json::Value::as_bool) == Some(true))
}

/// Decodes everything compressed in the file's buffers: meshopt buffer views first (a Draco
/// stream could sit in one), then Draco primitives. Decoded bytes go to new buffers past the
/// file's own, and views and accessors are pointed at them, so that everything downstream
/// reads them as any other data.
pub(super) fn decode_views(root: &mut raw::Root, buffers: &mut Vec<Vec<u8>>) -> Result<()> {
    decode_meshopt(root, buffers)?;
    draco::decode_primitives(root, buffers)
}

/// Decodes every meshopt-compressed buffer view: its decoded bytes become a new buffer, and
/// the view is pointed at them.
fn decode_meshopt(root: &mut raw::Root, buffers: &mut Vec<Vec<u8>>) -> Result<()> {
    let file_buffers = root.buffers.len();
    for index in 0..root.buffer_views.len() {
        let view = &root.buffer_views[index];
        let err = |message: String| GltfErrorKind::BufferView { index, message };
        let Some((name, ext)) = meshopt_ext(view.extensions.as_ref()) else {
            if view.buffer < file_buffers && is_fallback(&root.buffers[view.buffer]) {
                return Err(err(format!(
                    "points into buffer {}, a meshopt fallback buffer without data, but has no {} stream",
                    view.buffer, MESHOPT[1]
                )));
            }
            continue;
        };
        let m =
            MeshoptView::deserialize(ext).map_err(|e| err(format!("extensions.{name}: {e}")))?;
        let err = |message: String| err(format!("extensions.{name}: {message}"));
        let source = buffers
            .get(m.buffer)
            .filter(|_| m.buffer < file_buffers)
            .ok_or_else(|| {
                err(format!(
                    "buffer {} does not exist (the file has {file_buffers})",
                    m.buffer
                ))
            })?;
        if is_fallback(&root.buffers[m.buffer]) {
            return Err(err(format!(
                "buffer {} is a fallback buffer; the compressed stream must be in a buffer with data",
                m.buffer
            )));
        }
        let end = m.byte_offset.checked_add(m.byte_length);
        if end.is_none_or(|e| e > source.len() as u64) {
            return Err(err(format!(
                "byteOffset {} + byteLength {} reaches past the end of buffer {} ({} bytes)",
                m.byte_offset,
                m.byte_length,
                m.buffer,
                source.len()
            )));
        }
        let size = m.count.checked_mul(m.byte_stride);
        if size.is_none_or(|s| s > MAX_BYTES) {
            return Err(err(format!(
                "count {} × byteStride {} is more than the limit of 1 GiB",
                m.count, m.byte_stride
            )));
        }
        if view.byte_length > m.count * m.byte_stride {
            return Err(err(format!(
                "count {} × byteStride {} is {} bytes, fewer than the view's byteLength {}",
                m.count,
                m.byte_stride,
                m.count * m.byte_stride,
                view.byte_length
            )));
        }
        let mode = meshopt::Mode::parse(&m.mode).ok_or_else(|| {
            err(format!(
                "mode `{}` is not ATTRIBUTES, TRIANGLES or INDICES",
                m.mode
            ))
        })?;
        let filter = m.filter.as_deref().unwrap_or("NONE");
        let filter = meshopt::Filter::parse(filter).ok_or_else(|| {
            err(format!(
                "filter `{filter}` is not NONE, OCTAHEDRAL, QUATERNION, EXPONENTIAL or COLOR"
            ))
        })?;
        let start = m.byte_offset as usize;
        let stream = &source[start..start + m.byte_length as usize];
        let decoded = meshopt::decode(
            stream,
            m.count as usize,
            m.byte_stride as usize,
            mode,
            filter,
        )
        .map_err(|e| err(format!("{} stream: {e}", m.mode)))?;
        buffers.push(decoded);
        let view = &mut root.buffer_views[index];
        view.buffer = buffers.len() - 1;
        view.byte_offset = 0;
    }
    Ok(())
}

/// The image a texture's `EXT_texture_webp` names, used before its plain `source`.
pub(super) fn texture_source(
    extensions: Option<&serde_json::Map<String, serde_json::Value>>,
) -> Option<usize> {
    let v = extensions?
        .get("EXT_texture_webp")?
        .get("source")?
        .as_u64()?;
    usize::try_from(v).ok()
}
