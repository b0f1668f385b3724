//! glTF meshes as triangle lists: positions, normals (flat ones when the file has none, as
//! the specification requires), `TEXCOORD_0/1`, `COLOR_0`, and the primitive's material.
//!
//! `TRIANGLES`, `TRIANGLE_STRIP` and `TRIANGLE_FAN` become triangles (strips alternate their
//! winding so every triangle keeps the strip's orientation); `POINTS` and the `LINES` modes
//! are skipped and reported. Quantized attributes (`KHR_mesh_quantization`: integer
//! positions, normalized normals and texture coordinates) decode like any accessor.

use glam::Vec3;

use super::accessor::{self, Decoded};
use super::error::{GltfErrorKind, Result};
use super::file::Document;

/// One drawable primitive, every attribute decoded to `f32`, one entry per vertex.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Primitive {
    /// Object-space positions.
    pub positions: Vec<Vec3>,
    /// Unit length; flat (per face, vertices unshared) when the file gives none.
    pub normals: Vec<Vec3>,
    /// `TEXCOORD_0` and `TEXCOORD_1`, when present.
    pub texcoords: [Option<Vec<[f32; 2]>>; 2],
    /// RGBA, linear as stored (`COLOR_0` VEC3 gets alpha 1).
    pub colors: Option<Vec<[f32; 4]>>,
    /// Counter-clockwise seen from the front.
    pub triangles: Vec<[u32; 3]>,
    /// Index into the file's `materials`.
    pub material: Option<usize>,
}

/// A mesh: its drawable primitives.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MeshData {
    /// The primitives that are triangles.
    pub primitives: Vec<Primitive>,
}

impl MeshData {
    /// Every position of every primitive.
    pub fn positions(&self) -> impl Iterator<Item = Vec3> + '_ {
        self.primitives
            .iter()
            .flat_map(|p| p.positions.iter().copied())
    }
}

/// Reads mesh `m`; also returns the names of the modes it skipped.
pub fn read_mesh(doc: &Document, m: usize) -> Result<(MeshData, Vec<&'static str>)> {
    let mut out = MeshData::default();
    let mut skipped = Vec::new();
    for (p, prim) in doc.root.meshes[m].primitives.iter().enumerate() {
        let at = |x: &str| format!("meshes[{m}].primitives[{p}]{x}");
        let mode = prim.mode.unwrap_or(4);
        match mode {
            0 => {
                skipped.push("POINTS");
                continue;
            }
            1 => {
                skipped.push("LINES");
                continue;
            }
            2 => {
                skipped.push("LINE_LOOP");
                continue;
            }
            3 => {
                skipped.push("LINE_STRIP");
                continue;
            }
            4..=6 => {}
            _ => {
                return Err(GltfErrorKind::at(
                    at(".mode"),
                    format!("{mode} is not a glTF primitive mode (0–6)"),
                ))
            }
        }
        let Some(&pos) = prim.attributes.get("POSITION") else {
            return Err(GltfErrorKind::at(at(".attributes"), "has no POSITION"));
        };
        let positions = attribute(doc, pos, &[3], "POSITION")?;
        let count = positions.count();
        if let Some(i) = positions.data.iter().position(|v| !v.is_finite()) {
            return Err(GltfErrorKind::accessor(
                pos,
                format!("position {} is not finite", i / 3),
            ));
        }
        let same_count = |acc: usize, d: &Decoded, what: &str| -> Result<()> {
            if d.count() == count {
                Ok(())
            } else {
                Err(GltfErrorKind::accessor(
                    acc,
                    format!("{what} has {} elements, POSITION has {count}", d.count()),
                ))
            }
        };
        let normals = match prim.attributes.get("NORMAL") {
            Some(&a) => {
                let d = attribute(doc, a, &[3], "NORMAL")?;
                same_count(a, &d, "NORMAL")?;
                Some(d)
            }
            None => None,
        };
        let mut texcoords: [Option<Decoded>; 2] = [None, None];
        for (k, slot) in texcoords.iter_mut().enumerate() {
            if let Some(&a) = prim.attributes.get(&format!("TEXCOORD_{k}")) {
                let d = attribute(doc, a, &[2], "TEXCOORD")?;
                same_count(a, &d, "TEXCOORD")?;
                *slot = Some(d);
            }
        }
        let colors = match prim.attributes.get("COLOR_0") {
            Some(&a) => {
                let d = attribute(doc, a, &[3, 4], "COLOR_0")?;
                same_count(a, &d, "COLOR_0")?;
                Some(d)
            }
            None => None,
        };
        let indices: Vec<u32> = match prim.indices {
            Some(a) => {
                let (kind, ct, _) = accessor::describe(doc, a)?;
                if kind != "SCALAR" || !matches!(ct, 5121 | 5123 | 5125) {
                    return Err(GltfErrorKind::accessor(
                        a,
                        "indices must be SCALAR UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT",
                    ));
                }
                let d = accessor::decode(doc, a)?;
                let mut v = Vec::with_capacity(d.data.len());
                for (k, &x) in d.data.iter().enumerate() {
                    if x >= count as f64 {
                        return Err(GltfErrorKind::accessor(
                            a,
                            format!("index {k} is {x}, past the {count} vertices of POSITION"),
                        ));
                    }
                    v.push(x as u32);
                }
                v
            }
            None => (0..count as u32).collect(),
        };
        let mut triangles = Vec::new();
        match mode {
            4 => triangles.extend(indices.chunks_exact(3).map(|c| [c[0], c[1], c[2]])),
            5 => {
                for i in 0..indices.len().saturating_sub(2) {
                    let (a, b, c) = (indices[i], indices[i + 1], indices[i + 2]);
                    triangles.push(if i % 2 == 0 { [a, b, c] } else { [b, a, c] });
                }
            }
            _ => {
                for i in 1..indices.len().saturating_sub(1) {
                    triangles.push([indices[0], indices[i], indices[i + 1]]);
                }
            }
        }
        triangles.retain(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
        let v3 = |d: &Decoded, i: usize| {
            let e = d.get(i);
            Vec3::new(e[0] as f32, e[1] as f32, e[2] as f32)
        };
        let v2 = |d: &Decoded, i: usize| {
            let e = d.get(i);
            [e[0] as f32, e[1] as f32]
        };
        let rgba = |d: &Decoded, i: usize| {
            let e = d.get(i);
            [
                e[0] as f32,
                e[1] as f32,
                e[2] as f32,
                e.get(3).map_or(1.0, |a| *a as f32),
            ]
        };
        let mut prim_out = Primitive {
            material: prim.material,
            ..Primitive::default()
        };
        match &normals {
            Some(nd) => {
                prim_out.positions = (0..count).map(|i| v3(&positions, i)).collect();
                prim_out.normals = (0..count).map(|i| v3(nd, i).normalize_or_zero()).collect();
                for (k, t) in texcoords.iter().enumerate() {
                    prim_out.texcoords[k] =
                        t.as_ref().map(|d| (0..count).map(|i| v2(d, i)).collect());
                }
                prim_out.colors = colors
                    .as_ref()
                    .map(|d| (0..count).map(|i| rgba(d, i)).collect());
                prim_out.triangles = triangles;
            }
            None => {
                // Flat normals: each triangle gets its own three vertices.
                let src: Vec<usize> = triangles
                    .iter()
                    .flat_map(|t| t.map(|i| i as usize))
                    .collect();
                prim_out.positions = src.iter().map(|&i| v3(&positions, i)).collect();
                prim_out.normals = prim_out
                    .positions
                    .chunks_exact(3)
                    .flat_map(|c| [(c[1] - c[0]).cross(c[2] - c[0]).normalize_or_zero(); 3])
                    .collect();
                for (k, t) in texcoords.iter().enumerate() {
                    prim_out.texcoords[k] =
                        t.as_ref().map(|d| src.iter().map(|&i| v2(d, i)).collect());
                }
                prim_out.colors = colors
                    .as_ref()
                    .map(|d| src.iter().map(|&i| rgba(d, i)).collect());
                prim_out.triangles = (0..triangles.len() as u32)
                    .map(|k| [3 * k, 3 * k + 1, 3 * k + 2])
                    .collect();
            }
        }
        out.primitives.push(prim_out);
    }
    skipped.sort_unstable();
    skipped.dedup();
    Ok((out, skipped))
}

fn attribute(doc: &Document, a: usize, widths: &[usize], what: &str) -> Result<Decoded> {
    let d = accessor::decode(doc, a)?;
    if !widths.contains(&d.width) {
        return Err(GltfErrorKind::accessor(
            a,
            format!("{what} must have {widths:?} components, it has {}", d.width),
        ));
    }
    Ok(d)
}
