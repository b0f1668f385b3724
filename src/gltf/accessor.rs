//! Accessors: typed views of buffer bytes, decoded to `f64` (every component type, normalized
//! integers, `byteStride`, matrix column padding, sparse substitution), each bound checked
//! before anything is allocated from its claimed count.

use super::error::{GltfErrorKind, Result};
use super::file::Document;

/// Elements in an accessor without a buffer view (all zeros plus sparse values), at most.
pub const MAX_ZERO_ELEMENTS: u64 = 1 << 26;

/// A decoded accessor: `count` elements of `width` components each, row after row.
#[derive(Debug, Clone, PartialEq)]
pub struct Decoded {
    /// Components per element (1 for SCALAR … 16 for MAT4).
    pub width: usize,
    /// Every component of every element, in order (matrices column by column).
    pub data: Vec<f64>,
}

impl Decoded {
    #[must_use]
    /// Number of elements.
    pub fn count(&self) -> usize {
        self.data.len().checked_div(self.width).unwrap_or(0)
    }

    /// Element `i` as a slice of `width` numbers.
    #[must_use]
    pub fn get(&self, i: usize) -> &[f64] {
        &self.data[i * self.width..(i + 1) * self.width]
    }
}

/// Component types of the glTF specification: (size in bytes, name).
fn component(ct: u32) -> Option<(usize, &'static str)> {
    Some(match ct {
        5120 => (1, "BYTE"),
        5121 => (1, "UNSIGNED_BYTE"),
        5122 => (2, "SHORT"),
        5123 => (2, "UNSIGNED_SHORT"),
        5125 => (4, "UNSIGNED_INT"),
        5126 => (4, "FLOAT"),
        _ => return None,
    })
}

/// `(components, columns)` of an accessor type: `MAT3` has 9 components in 3 columns.
fn shape(kind: &str) -> Option<(usize, usize)> {
    Some(match kind {
        "SCALAR" => (1, 1),
        "VEC2" => (2, 1),
        "VEC3" => (3, 1),
        "VEC4" => (4, 1),
        "MAT2" => (4, 2),
        "MAT3" => (9, 3),
        "MAT4" => (16, 4),
        _ => return None,
    })
}

/// One component at `b[0..size]`, as a number; normalized integers map to `[0, 1]`
/// (unsigned, `c / (2ⁿ − 1)`) or `[−1, 1]` (signed, `max(c / (2ⁿ⁻¹ − 1), −1)`).
fn read_component(b: &[u8], ct: u32, normalized: bool) -> f64 {
    match ct {
        5120 => {
            let c = f64::from(b[0] as i8);
            if normalized {
                (c / 127.0).max(-1.0)
            } else {
                c
            }
        }
        5121 => {
            let c = f64::from(b[0]);
            if normalized {
                c / 255.0
            } else {
                c
            }
        }
        5122 => {
            let c = f64::from(i16::from_le_bytes([b[0], b[1]]));
            if normalized {
                (c / 32767.0).max(-1.0)
            } else {
                c
            }
        }
        5123 => {
            let c = f64::from(u16::from_le_bytes([b[0], b[1]]));
            if normalized {
                c / 65535.0
            } else {
                c
            }
        }
        5125 => {
            let c = f64::from(u32::from_le_bytes([b[0], b[1], b[2], b[3]]));
            if normalized {
                c / 4_294_967_295.0
            } else {
                c
            }
        }
        _ => f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
    }
}

/// `(buffer, start, length, stride)` of buffer view `index`, bound checked against its buffer.
pub(super) fn view_range(
    doc: &Document,
    index: usize,
) -> Result<(usize, usize, usize, Option<u64>)> {
    let err = |message: String| GltfErrorKind::BufferView { index, message };
    let v = doc.root.buffer_views.get(index).ok_or_else(|| {
        err(format!(
            "does not exist (the file has {})",
            doc.root.buffer_views.len()
        ))
    })?;
    let buf = doc.buffers.get(v.buffer).ok_or_else(|| {
        err(format!(
            "buffer {} does not exist (the file has {})",
            v.buffer,
            doc.buffers.len()
        ))
    })?;
    let end = v.byte_offset.checked_add(v.byte_length);
    if end.is_none_or(|e| e > buf.len() as u64) {
        return Err(err(format!(
            "byteOffset {} + byteLength {} reaches past the end of buffer {} ({} bytes)",
            v.byte_offset,
            v.byte_length,
            v.buffer,
            buf.len()
        )));
    }
    if let Some(s) = v.byte_stride {
        if !(4..=252).contains(&s) || !s.is_multiple_of(4) {
            return Err(err(format!(
                "byteStride {s}: must be a multiple of 4 from 4 to 252"
            )));
        }
    }
    Ok((
        v.buffer,
        v.byte_offset as usize,
        v.byte_length as usize,
        v.byte_stride,
    ))
}

/// Decodes accessor `index` (every element, sparse values substituted).
pub fn decode(doc: &Document, index: usize) -> Result<Decoded> {
    let err = |message: String| GltfErrorKind::accessor(index, message);
    let a = doc.root.accessors.get(index).ok_or_else(|| {
        err(format!(
            "does not exist (the file has {})",
            doc.root.accessors.len()
        ))
    })?;
    let (size, _) = component(a.component_type).ok_or_else(|| {
        err(format!(
            "componentType {} is not a glTF component type",
            a.component_type
        ))
    })?;
    let (width, columns) = shape(&a.kind)
        .ok_or_else(|| err(format!("type `{}` is not SCALAR, VEC2–4 or MAT2–4", a.kind)))?;
    if a.component_type == 5126 && a.normalized {
        return Err(err("a FLOAT accessor cannot be normalized".into()));
    }
    if a.count == 0 {
        return Err(err("count is 0 (it must be at least 1)".into()));
    }
    let rows = width / columns;
    // Matrix columns start on 4-byte boundaries.
    let column_bytes = if columns > 1 {
        (rows * size).div_ceil(4) * 4
    } else {
        rows * size
    };
    let elem = column_bytes * columns;
    let mut data = match a.buffer_view {
        None => {
            if a.count > MAX_ZERO_ELEMENTS {
                return Err(err(format!(
                    "count {} is more than the limit of {MAX_ZERO_ELEMENTS}",
                    a.count
                )));
            }
            vec![0.0; a.count as usize * width]
        }
        Some(v) => {
            let (buf, start, len, stride) = view_range(doc, v)?;
            let stride = stride.map_or(elem as u64, |s| s);
            if stride < elem as u64 {
                return Err(err(format!(
                    "bufferView {v}'s byteStride {stride} is smaller than one element ({elem} bytes)"
                )));
            }
            // Last byte needed: byteOffset + stride·(count − 1) + element size.
            let need = (a.count - 1)
                .checked_mul(stride)
                .and_then(|x| x.checked_add(a.byte_offset))
                .and_then(|x| x.checked_add(elem as u64));
            if need.is_none_or(|n| n > len as u64) {
                return Err(err(format!(
                    "byteOffset {} with count {} (stride {stride}) reaches past the end of bufferView {v} ({len} bytes)",
                    a.byte_offset, a.count
                )));
            }
            let bytes = &doc.buffers[buf][start..start + len];
            let mut out = Vec::with_capacity(a.count as usize * width);
            for i in 0..a.count as usize {
                let e = a.byte_offset as usize + i * stride as usize;
                for c in 0..columns {
                    for r in 0..rows {
                        let o = e + c * column_bytes + r * size;
                        out.push(read_component(
                            &bytes[o..o + size],
                            a.component_type,
                            a.normalized,
                        ));
                    }
                }
            }
            out
        }
    };
    if let Some(sp) = &a.sparse {
        if sp.count == 0 || sp.count > a.count {
            return Err(err(format!(
                "sparse.count {} must be 1 to count ({})",
                sp.count, a.count
            )));
        }
        let (isize_, _) = component(sp.indices.component_type)
            .filter(|_| matches!(sp.indices.component_type, 5121 | 5123 | 5125))
            .ok_or_else(|| {
                err(format!(
                    "sparse.indices.componentType {} must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT",
                    sp.indices.component_type
                ))
            })?;
        let (ib, istart, ilen, _) = view_range(doc, sp.indices.buffer_view)?;
        let (vb, vstart, vlen, _) = view_range(doc, sp.values.buffer_view)?;
        let ineed = sp
            .count
            .checked_mul(isize_ as u64)
            .and_then(|x| x.checked_add(sp.indices.byte_offset));
        if ineed.is_none_or(|n| n > ilen as u64) {
            return Err(err(format!(
                "sparse.indices: {} indices at byteOffset {} reach past the end of bufferView {} ({ilen} bytes)",
                sp.count, sp.indices.byte_offset, sp.indices.buffer_view
            )));
        }
        let vneed = sp
            .count
            .checked_mul(elem as u64)
            .and_then(|x| x.checked_add(sp.values.byte_offset));
        if vneed.is_none_or(|n| n > vlen as u64) {
            return Err(err(format!(
                "sparse.values: {} values at byteOffset {} reach past the end of bufferView {} ({vlen} bytes)",
                sp.count, sp.values.byte_offset, sp.values.buffer_view
            )));
        }
        let ibytes = &doc.buffers[ib][istart + sp.indices.byte_offset as usize..];
        let vbytes = &doc.buffers[vb][vstart + sp.values.byte_offset as usize..];
        let mut prev: Option<u64> = None;
        for k in 0..sp.count as usize {
            let target =
                read_component(&ibytes[k * isize_..], sp.indices.component_type, false) as u64;
            if target >= a.count {
                return Err(err(format!(
                    "sparse index {k} is {target}, past the accessor's count {}",
                    a.count
                )));
            }
            if prev.is_some_and(|p| target <= p) {
                return Err(err(format!(
                    "sparse indices must strictly increase: index {k} is {target}"
                )));
            }
            prev = Some(target);
            let e = k * elem;
            let dst = target as usize * width;
            for c in 0..columns {
                for r in 0..rows {
                    let o = e + c * column_bytes + r * size;
                    data[dst + c * rows + r] =
                        read_component(&vbytes[o..o + size], a.component_type, a.normalized);
                }
            }
        }
    }
    Ok(Decoded { width, data })
}

/// The accessor's type name and component type, for checks by the caller.
pub fn describe(doc: &Document, index: usize) -> Result<(&str, u32, bool)> {
    let a = doc.root.accessors.get(index).ok_or_else(|| {
        GltfErrorKind::accessor(
            index,
            format!("does not exist (the file has {})", doc.root.accessors.len()),
        )
    })?;
    Ok((a.kind.as_str(), a.component_type, a.normalized))
}
