//! The meshopt bitstreams of `EXT_meshopt_compression` and `KHR_meshopt_compression`: vertex
//! streams (mode `ATTRIBUTES`, codec versions 0 and 1), index streams (`TRIANGLES`, codec
//! versions 0 and 1) and index sequences (`INDICES`), and the filters `NONE`, `OCTAHEDRAL`,
//! `QUATERNION`, `EXPONENTIAL` and `COLOR` applied after decoding.
//!
//! A port of the scalar decoders of meshoptimizer by Arseny Kapoulkine (MIT licence;
//! `src/vertexcodec.cpp`, `src/indexcodec.cpp`, `src/vertexfilter.cpp`, and the JavaScript
//! reference decoder by Jasper St. Pierre), with every read bounds-checked: a stream that ends
//! early, claims more than it holds, or leaves bytes over is an error, never a panic.
//!
//! ```text
//! vertex stream  = 0xA0|v, blocks…, tail (padded to 32 bytes in v0, 24 in v1)
//! tail           = the element before the first (the base of the deltas) [, v1: one channel
//!                  mode per 4 bytes]
//! block          = up to min(8192 / stride rounded down to 16, 256) elements;
//!                  [v1: stride/4 control bytes]; for each byte of the element, the byte's
//!                  deltas in groups of 16 (a 2-bit header per group: 0, 1, 2, 4 or 8 bits
//!                  per delta, the top value escaping to a literal byte)
//! delta          = zigzag byte (channel 0), zigzag u16 (channel 1), rotated XOR u32 (channel 2)
//! index stream   = 0xE0|v, one code byte per triangle, free-index bytes, 16-byte table
//! index sequence = 0xD0|v, one LEB128 per index (bit 0: which of two baselines), 4-byte tail
//! ```
//!
//! Memory: the output grows block by block as data is actually decoded, and the index decoders
//! refuse a stream shorter than one byte per triangle (or index) before allocating, so a short
//! stream that declares a huge count allocates in proportion to its own length.

use std::fmt;

/// Why a meshopt stream cannot be decoded.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MeshoptError(pub String);

impl fmt::Display for MeshoptError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for MeshoptError {}

type Result<T> = std::result::Result<T, MeshoptError>;

fn fail<T>(message: impl Into<String>) -> Result<T> {
    Err(MeshoptError(message.into()))
}

/// A stream's mode, as the extension names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Vertex attributes (or any interleaved data): the vertex codec.
    Attributes,
    /// Triangle list indices: the index codec.
    Triangles,
    /// Any other index data: the index sequence codec.
    Indices,
}

impl Mode {
    /// The mode named `name` in the JSON.
    #[must_use]
    pub fn parse(name: &str) -> Option<Mode> {
        Some(match name {
            "ATTRIBUTES" => Mode::Attributes,
            "TRIANGLES" => Mode::Triangles,
            "INDICES" => Mode::Indices,
            _ => return None,
        })
    }
}

/// A filter applied after the vertex codec.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Filter {
    /// The bytes as decoded.
    None,
    /// Octahedral unit vectors: (x, y, 1) in 8 or 16 bits → normalized (x, y, z), `w` kept.
    Octahedral,
    /// Unit quaternions: three smallest components and the index of the largest, 16 bits.
    Quaternion,
    /// 24-bit mantissa and 8-bit exponent → `f32`.
    Exponential,
    /// YCoCg with alpha, 8 or 16 bits → RGBA.
    Color,
}

impl Filter {
    /// The filter named `name` in the JSON.
    #[must_use]
    pub fn parse(name: &str) -> Option<Filter> {
        Some(match name {
            "NONE" => Filter::None,
            "OCTAHEDRAL" => Filter::Octahedral,
            "QUATERNION" => Filter::Quaternion,
            "EXPONENTIAL" => Filter::Exponential,
            "COLOR" => Filter::Color,
            _ => return None,
        })
    }
}

/// Decodes a buffer view's stream: `count` elements of `stride` bytes each, then `filter`.
/// The result has exactly `count · stride` bytes.
pub fn decode(
    source: &[u8],
    count: usize,
    stride: usize,
    mode: Mode,
    filter: Filter,
) -> Result<Vec<u8>> {
    let mut out = match mode {
        Mode::Attributes => decode_vertices(source, count, stride)?,
        Mode::Triangles => decode_triangles(source, count, stride)?,
        Mode::Indices => decode_sequence(source, count, stride)?,
    };
    if filter != Filter::None {
        if mode != Mode::Attributes {
            return fail("a filter other than NONE needs mode ATTRIBUTES");
        }
        apply_filter(&mut out, stride, filter)?;
    }
    Ok(out)
}

const VERTEX_HEADER: u8 = 0xa0;
const INDEX_HEADER: u8 = 0xe0;
const SEQUENCE_HEADER: u8 = 0xd0;
const GROUP: usize = 16;
/// The encoder stops a byte's groups when fewer than this many bytes remain before the tail,
/// so the decoder does too (a conforming stream always has them).
const GROUP_DECODE_LIMIT: usize = 24;

/// Elements per block of the vertex codec for `stride`-byte elements.
fn block_elements(stride: usize) -> usize {
    ((8192 / stride) & !(GROUP - 1)).min(256)
}

/// A cursor over the stream, every read checked.
struct Reader<'a> {
    data: &'a [u8],
    pos: usize,
    /// The reads stop here.
    end: usize,
}

impl<'a> Reader<'a> {
    fn remaining(&self) -> usize {
        self.end - self.pos
    }

    fn take(&mut self, n: usize) -> Result<&'a [u8]> {
        if self.remaining() < n {
            return fail(format!(
                "the stream ends early: {n} more bytes needed at byte {}, {} left",
                self.pos,
                self.remaining()
            ));
        }
        let s = &self.data[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }

    fn byte(&mut self) -> Result<u8> {
        Ok(self.take(1)?[0])
    }
}

/// The vertex codec (mode `ATTRIBUTES`).
pub fn decode_vertices(source: &[u8], count: usize, stride: usize) -> Result<Vec<u8>> {
    if stride == 0 || stride > 256 || !stride.is_multiple_of(4) {
        return fail(format!(
            "byteStride {stride}: mode ATTRIBUTES needs a multiple of 4 from 4 to 256"
        ));
    }
    let Some(&header) = source.first() else {
        return fail("the stream is empty");
    };
    if header & 0xf0 != VERTEX_HEADER {
        return fail(format!(
            "header byte 0x{header:02x} is not a vertex stream (0xa0 or 0xa1)"
        ));
    }
    let version = header & 0x0f;
    if version > 1 {
        return fail(format!(
            "vertex codec version {version}: versions 0 and 1 are supported"
        ));
    }
    let tail = stride + if version == 0 { 0 } else { stride / 4 };
    let tail_padded = tail.max(if version == 0 { 32 } else { 24 });
    if source.len() - 1 < tail_padded {
        return fail(format!(
            "the stream has {} bytes, fewer than its {tail_padded}-byte tail needs",
            source.len()
        ));
    }
    let tail_start = source.len() - tail;
    let mut last = [0u8; 256];
    last[..stride].copy_from_slice(&source[tail_start..tail_start + stride]);
    let channels = &source[tail_start + stride..];
    if let Some(c) = channels.iter().find(|c| *c & 3 == 3) {
        return fail(format!("channel mode {} is not 0, 1 or 2", c & 3));
    }
    // The reference decoder's bounds are the whole stream, tail included; the tail must be
    // exactly what is left at the end.
    let mut r = Reader {
        data: source,
        pos: 1,
        end: source.len(),
    };
    let block = block_elements(stride);
    // The first blocks' worth up front; the rest as each block is decoded.
    let mut out = Vec::with_capacity(count.min(block * 4).saturating_mul(stride));
    let mut deltas = vec![0u8; GROUP * 16 * stride];
    let mut done = 0;
    while done < count {
        let n = block.min(count - done);
        decode_block(
            &mut r,
            &mut deltas,
            &mut out,
            n,
            stride,
            &mut last,
            channels,
            version,
        )?;
        done += n;
    }
    if r.remaining() != tail_padded {
        return fail(format!(
            "{} bytes are left after {count} elements where the {tail_padded}-byte tail should start",
            r.remaining()
        ));
    }
    Ok(out)
}

/// Delta bits per header value: v0, then v1 by control mode 0 and 1.
const BITS: [[u8; 4]; 3] = [[0, 2, 4, 8], [0, 1, 2, 4], [1, 2, 4, 8]];

#[allow(clippy::too_many_arguments)]
fn decode_block(
    r: &mut Reader<'_>,
    deltas: &mut [u8],
    out: &mut Vec<u8>,
    n: usize,
    stride: usize,
    last: &mut [u8; 256],
    channels: &[u8],
    version: u8,
) -> Result<()> {
    let aligned = n.div_ceil(GROUP) * GROUP;
    let control: &[u8] = if version == 0 {
        &[]
    } else {
        r.take(stride / 4)?
    };
    for byte in 0..stride {
        let dst = &mut deltas[byte * aligned..(byte + 1) * aligned];
        let ctrl = if version == 0 {
            0
        } else {
            (control[byte / 4] >> ((byte % 4) * 2)) & 3
        };
        match ctrl {
            3 => {
                dst[..n].copy_from_slice(r.take(n)?);
                continue;
            }
            2 => {
                dst.fill(0);
                continue;
            }
            _ => {}
        }
        let bits = &BITS[if version == 0 { 0 } else { 1 + ctrl as usize }];
        let groups = aligned / GROUP;
        let header = r.take(groups.div_ceil(4))?;
        for g in 0..groups {
            if r.remaining() < GROUP_DECODE_LIMIT {
                return fail(format!(
                    "the stream ends early: a group of deltas at byte {} has {} bytes before the tail, {GROUP_DECODE_LIMIT} needed",
                    r.pos,
                    r.remaining()
                ));
            }
            let mode = (header[g / 4] >> ((g % 4) * 2)) & 3;
            decode_group(r, &mut dst[g * GROUP..(g + 1) * GROUP], bits[mode as usize])?;
        }
    }
    let base = out.len();
    out.resize(base + n * stride, 0);
    let block_out = &mut out[base..];
    for k in (0..stride).step_by(4) {
        let channel = if version == 0 { 0 } else { channels[k / 4] };
        let d = |b: usize, i: usize| deltas[b * aligned + i];
        match channel & 3 {
            0 => {
                for b in k..k + 4 {
                    let mut p = last[b];
                    for i in 0..n {
                        let v = d(b, i);
                        p = p.wrapping_add((v >> 1) ^ (v & 1).wrapping_neg());
                        block_out[i * stride + b] = p;
                    }
                    last[b] = p;
                }
            }
            1 => {
                for b in (k..k + 4).step_by(2) {
                    let mut p = u16::from_le_bytes([last[b], last[b + 1]]);
                    for i in 0..n {
                        let v = u16::from(d(b, i)) | (u16::from(d(b + 1, i)) << 8);
                        p = p.wrapping_add((v >> 1) ^ (v & 1).wrapping_neg());
                        block_out[i * stride + b..i * stride + b + 2]
                            .copy_from_slice(&p.to_le_bytes());
                    }
                    last[b..b + 2].copy_from_slice(&p.to_le_bytes());
                }
            }
            _ => {
                let rot = u32::from(channel >> 4);
                let mut p = u32::from_le_bytes([last[k], last[k + 1], last[k + 2], last[k + 3]]);
                for i in 0..n {
                    let v = u32::from_le_bytes([d(k, i), d(k + 1, i), d(k + 2, i), d(k + 3, i)]);
                    p ^= v.rotate_right(rot);
                    block_out[i * stride + k..i * stride + k + 4].copy_from_slice(&p.to_le_bytes());
                }
                last[k..k + 4].copy_from_slice(&p.to_le_bytes());
            }
        }
    }
    Ok(())
}

/// One group of 16 deltas with `bits` bits each; the all-ones value escapes to a literal byte.
fn decode_group(r: &mut Reader<'_>, dst: &mut [u8], bits: u8) -> Result<()> {
    match bits {
        0 => dst.fill(0),
        8 => dst.copy_from_slice(r.take(GROUP)?),
        _ => {
            let packed = r.take(GROUP * bits as usize / 8)?;
            let top = (1u8 << bits) - 1;
            for (m, slot) in dst.iter_mut().enumerate() {
                let v = match bits {
                    // 1-bit values run from the least significant bit up.
                    1 => (packed[m / 8] >> (m % 8)) & 1,
                    // 2- and 4-bit values run from the most significant bits down.
                    2 => (packed[m / 4] >> (6 - (m % 4) * 2)) & 3,
                    _ => (packed[m / 2] >> (4 - (m % 2) * 4)) & 15,
                };
                *slot = if v == top { r.byte()? } else { v };
            }
        }
    }
    Ok(())
}

fn index_bytes(stride: usize, what: &str) -> Result<()> {
    if stride == 2 || stride == 4 {
        Ok(())
    } else {
        fail(format!("byteStride {stride}: mode {what} needs 2 or 4"))
    }
}

fn push_index(out: &mut Vec<u8>, stride: usize, v: u32) {
    if stride == 2 {
        out.extend_from_slice(&(v as u16).to_le_bytes());
    } else {
        out.extend_from_slice(&v.to_le_bytes());
    }
}

/// An unsigned LEB128 number (at most 5 bytes).
fn read_varint(r: &mut Reader<'_>) -> Result<u32> {
    let mut v = 0u32;
    for shift in (0..35).step_by(7) {
        let b = r.byte()?;
        v |= u32::from(b & 0x7f).wrapping_shl(shift);
        if b < 0x80 {
            return Ok(v);
        }
    }
    fail(format!(
        "a variable-length number at byte {} runs past 5 bytes",
        r.pos
    ))
}

fn unzigzag(v: u32) -> u32 {
    (v >> 1) ^ (v & 1).wrapping_neg()
}

/// The index codec (mode `TRIANGLES`): `count` indices, a multiple of 3.
pub fn decode_triangles(source: &[u8], count: usize, stride: usize) -> Result<Vec<u8>> {
    index_bytes(stride, "TRIANGLES")?;
    if !count.is_multiple_of(3) {
        return fail(format!(
            "count {count}: mode TRIANGLES needs a multiple of 3"
        ));
    }
    let tris = count / 3;
    if source.len() < 1 + tris + 16 {
        return fail(format!(
            "the stream has {} bytes, fewer than the {} that {tris} triangles need",
            source.len(),
            1 + tris + 16
        ));
    }
    let header = source[0];
    if header & 0xf0 != INDEX_HEADER || header & 0x0f > 1 {
        return fail(format!(
            "header byte 0x{header:02x} is not a triangle stream (0xe0 or 0xe1)"
        ));
    }
    let fecmax = if header & 0x0f >= 1 { 13 } else { 15 };
    let codes = &source[1..1 + tris];
    let table_start = source.len() - 16;
    let table = &source[table_start..];
    let mut r = Reader {
        data: source,
        pos: 1 + tris,
        end: table_start,
    };
    let mut edges = [[u32::MAX; 2]; 16];
    let mut edge_at = 0usize;
    let mut verts = [u32::MAX; 16];
    let mut vert_at = 0usize;
    let mut next = 0u32;
    let mut last = 0u32;
    let mut out = Vec::with_capacity(count * stride);
    let push_vert = |verts: &mut [u32; 16], at: &mut usize, v: u32, cond: bool| {
        verts[*at] = v;
        *at = (*at + usize::from(cond)) & 15;
    };
    let push_edge = |edges: &mut [[u32; 2]; 16], at: &mut usize, a: u32, b: u32| {
        edges[*at] = [a, b];
        *at = (*at + 1) & 15;
    };
    for &code in codes {
        if code < 0xf0 {
            let fe = usize::from(code >> 4);
            let [a, b] = edges[(edge_at.wrapping_sub(1 + fe)) & 15];
            let fec = usize::from(code & 15);
            let c;
            if fec < fecmax {
                let cf = verts[(vert_at.wrapping_sub(1 + fec)) & 15];
                c = if fec == 0 { next } else { cf };
                if fec == 0 {
                    next = next.wrapping_add(1);
                }
                push_vert(&mut verts, &mut vert_at, c, fec == 0);
            } else {
                c = if fec != 15 {
                    // 13 and 14 are the last free index −1 and +1.
                    last.wrapping_add((fec as u32 * 2).wrapping_sub(27))
                } else {
                    last.wrapping_add(unzigzag(read_varint(&mut r)?))
                };
                last = c;
                push_vert(&mut verts, &mut vert_at, c, true);
            }
            push_edge(&mut edges, &mut edge_at, c, b);
            push_edge(&mut edges, &mut edge_at, a, c);
            for v in [a, b, c] {
                push_index(&mut out, stride, v);
            }
        } else {
            // Which of b and c were new (pushed to the vertex FIFO).
            let (a, b, c, push_b, push_c);
            if code < 0xfe {
                let aux = table[usize::from(code & 15)];
                let feb = usize::from(aux >> 4);
                let fec = usize::from(aux & 15);
                (push_b, push_c) = (feb == 0, fec == 0);
                a = next;
                next = next.wrapping_add(1);
                b = if feb == 0 {
                    next
                } else {
                    verts[(vert_at.wrapping_sub(feb)) & 15]
                };
                if feb == 0 {
                    next = next.wrapping_add(1);
                }
                c = if fec == 0 {
                    next
                } else {
                    verts[(vert_at.wrapping_sub(fec)) & 15]
                };
                if fec == 0 {
                    next = next.wrapping_add(1);
                }
            } else {
                let aux = r.byte()?;
                if aux == 0 {
                    next = 0;
                }
                let free_a = code != 0xfe;
                let feb = usize::from(aux >> 4);
                let fec = usize::from(aux & 15);
                (push_b, push_c) = (feb == 0 || feb == 15, fec == 0 || fec == 15);
                let mut ta = 0;
                if !free_a {
                    ta = next;
                    next = next.wrapping_add(1);
                }
                let mut tb = if feb == 0 {
                    let v = next;
                    next = next.wrapping_add(1);
                    v
                } else {
                    verts[(vert_at.wrapping_sub(feb)) & 15]
                };
                let mut tc = if fec == 0 {
                    let v = next;
                    next = next.wrapping_add(1);
                    v
                } else {
                    verts[(vert_at.wrapping_sub(fec)) & 15]
                };
                if free_a {
                    last = last.wrapping_add(unzigzag(read_varint(&mut r)?));
                    ta = last;
                }
                if feb == 15 {
                    last = last.wrapping_add(unzigzag(read_varint(&mut r)?));
                    tb = last;
                }
                if fec == 15 {
                    last = last.wrapping_add(unzigzag(read_varint(&mut r)?));
                    tc = last;
                }
                (a, b, c) = (ta, tb, tc);
            }
            for v in [a, b, c] {
                push_index(&mut out, stride, v);
            }
            push_vert(&mut verts, &mut vert_at, a, true);
            push_vert(&mut verts, &mut vert_at, b, push_b);
            push_vert(&mut verts, &mut vert_at, c, push_c);
            push_edge(&mut edges, &mut edge_at, b, a);
            push_edge(&mut edges, &mut edge_at, c, b);
            push_edge(&mut edges, &mut edge_at, a, c);
        }
    }
    if r.remaining() != 0 {
        return fail(format!(
            "{} bytes are left over after {tris} triangles",
            r.remaining()
        ));
    }
    Ok(out)
}

/// The index sequence codec (mode `INDICES`).
pub fn decode_sequence(source: &[u8], count: usize, stride: usize) -> Result<Vec<u8>> {
    index_bytes(stride, "INDICES")?;
    if source.len() < 1 + count + 4 {
        return fail(format!(
            "the stream has {} bytes, fewer than the {} that {count} indices need",
            source.len(),
            count.saturating_add(5)
        ));
    }
    let header = source[0];
    if header & 0xf0 != SEQUENCE_HEADER || header & 0x0f > 1 {
        return fail(format!(
            "header byte 0x{header:02x} is not an index sequence (0xd0 or 0xd1)"
        ));
    }
    let mut r = Reader {
        data: source,
        pos: 1,
        end: source.len() - 4,
    };
    let mut last = [0u32; 2];
    let mut out = Vec::with_capacity(count * stride);
    for _ in 0..count {
        let v = read_varint(&mut r)?;
        let which = (v & 1) as usize;
        last[which] = last[which].wrapping_add(unzigzag(v >> 1));
        push_index(&mut out, stride, last[which]);
    }
    if r.remaining() != 0 {
        return fail(format!(
            "{} bytes are left over after {count} indices",
            r.remaining()
        ));
    }
    Ok(out)
}

/// Applies `filter` in place to `stride`-byte elements.
pub fn apply_filter(data: &mut [u8], stride: usize, filter: Filter) -> Result<()> {
    let need = |ok: bool, what: &str| {
        if ok {
            Ok(())
        } else {
            fail(format!("byteStride {stride}: filter {what}"))
        }
    };
    match filter {
        Filter::None => {}
        Filter::Octahedral => {
            need(stride == 4 || stride == 8, "OCTAHEDRAL needs 4 or 8")?;
            if stride == 4 {
                for e in data.chunks_exact_mut(4) {
                    let [x, y, z] =
                        octahedral([e[0] as i8, e[1] as i8, e[2] as i8].map(f32::from), 127.0);
                    e[0] = x as i8 as u8;
                    e[1] = y as i8 as u8;
                    e[2] = z as i8 as u8;
                }
            } else {
                for e in data.chunks_exact_mut(8) {
                    let v = [0, 2, 4].map(|o| f32::from(i16::from_le_bytes([e[o], e[o + 1]])));
                    let xyz = octahedral(v, 32767.0);
                    for (o, c) in [0, 2, 4].into_iter().zip(xyz) {
                        e[o..o + 2].copy_from_slice(&(c as i16).to_le_bytes());
                    }
                }
            }
        }
        Filter::Quaternion => {
            need(stride == 8, "QUATERNION needs 8")?;
            for e in data.chunks_exact_mut(8) {
                let c = [0, 2, 4, 6].map(|o| i16::from_le_bytes([e[o], e[o + 1]]));
                let q = quaternion(c);
                for (i, v) in q.into_iter().enumerate() {
                    e[i * 2..i * 2 + 2].copy_from_slice(&v.to_le_bytes());
                }
            }
        }
        Filter::Exponential => {
            need(
                stride.is_multiple_of(4),
                "EXPONENTIAL needs a multiple of 4",
            )?;
            for e in data.chunks_exact_mut(4) {
                let v = u32::from_le_bytes([e[0], e[1], e[2], e[3]]);
                e.copy_from_slice(&exponential(v).to_le_bytes());
            }
        }
        Filter::Color => {
            need(stride == 4 || stride == 8, "COLOR needs 4 or 8")?;
            if stride == 4 {
                for e in data.chunks_exact_mut(4) {
                    let c = color([e[0], e[1], e[2], e[3]].map(i32::from), 8, |v| {
                        i32::from(v as u8 as i8)
                    });
                    for (slot, v) in e.iter_mut().zip(c) {
                        *slot = v as u8;
                    }
                }
            } else {
                for e in data.chunks_exact_mut(8) {
                    let raw = [0, 2, 4, 6].map(|o| i32::from(u16::from_le_bytes([e[o], e[o + 1]])));
                    let c = color(raw, 16, |v| i32::from(v as u16 as i16));
                    for (i, v) in c.into_iter().enumerate() {
                        e[i * 2..i * 2 + 2].copy_from_slice(&(v as u16).to_le_bytes());
                    }
                }
            }
        }
    }
    Ok(())
}

/// `round(v)` away from zero at halves, as the reference filters round.
fn round_signed(v: f32) -> i32 {
    (v + if v >= 0.0 { 0.5 } else { -0.5 }) as i32
}

/// Octahedral decoding: `z = one − |x| − |y|`; for `z < 0`, `x ← x + sign(x)·z` and
/// `y ← y + sign(y)·z`; then (x, y, z) is scaled to length `max`.
fn octahedral([x, y, one]: [f32; 3], max: f32) -> [i32; 3] {
    let z = one - x.abs() - y.abs();
    let t = z.min(0.0);
    let x = x + if x >= 0.0 { t } else { -t };
    let y = y + if y >= 0.0 { t } else { -t };
    let s = max / (x * x + y * y + z * z).sqrt();
    [
        round_signed(x * s),
        round_signed(y * s),
        round_signed(z * s),
    ]
}

/// Quaternion decoding: three components scaled by `1 / (√2 · (w | 3))`, the fourth (the
/// largest, at index `w & 3`) as `√(1 − x² − y² − z²)`, all scaled to 32767.
fn quaternion(c: [i16; 4]) -> [i16; 4] {
    let sf = i32::from(c[3]) | 3;
    let s = sf as f32;
    let [x, y, z] = [c[0], c[1], c[2]].map(f32::from);
    let ww = s * s * 2.0 - x * x - y * y - z * z;
    let w = ww.max(0.0).sqrt();
    let ss = 32767.0 / std::f32::consts::SQRT_2 / s;
    let qc = (c[3] & 3) as usize;
    let mut q = [0i16; 4];
    q[(qc + 1) & 3] = round_signed(x * ss) as i16;
    q[(qc + 2) & 3] = round_signed(y * ss) as i16;
    q[(qc + 3) & 3] = round_signed(z * ss) as i16;
    q[qc] = (w * ss + 0.5) as i32 as i16;
    q
}

/// Exponential decoding: `m · 2^e` with `m` the low 24 bits and `e` the high 8, both signed.
fn exponential(v: u32) -> u32 {
    let m = ((v << 8) as i32) >> 8;
    let e = (v as i32) >> 24;
    let scale = f32::from_bits(((e + 127) as u32) << 23);
    (scale * m as f32).to_bits()
}

/// YCoCg-R with alpha: `r = y + co − cg`, `g = y + cg`, `b = y − co − cg`; the alpha's highest
/// set bit gives the bit depth, and everything is scaled to `2^bits − 1`.
fn color(raw: [i32; 4], bits: u32, signed: impl Fn(i32) -> i32) -> [i32; 4] {
    let max = ((1u32 << bits) - 1) as f32;
    let mut scale = raw[3];
    scale |= scale >> 1;
    scale |= scale >> 2;
    scale |= scale >> 4;
    scale |= scale >> 8;
    let (y, co, cg) = (raw[0], signed(raw[1]), signed(raw[2]));
    let r = y + co - cg;
    let g = y + cg;
    let b = y - co - cg;
    let a = ((raw[3] << 1) & scale) | (raw[3] & 1);
    let ss = max / scale as f32;
    [r, g, b, a].map(|v| (v as f32 * ss + 0.5) as i32)
}
