//! Skins and morph targets as the file gives them, checked and handed to the deform stage
//! ([`crate::Skin`], [`crate::Influences`], [`crate::MorphTargets`]).
//!
//! - `skins[i]`: `joints` (node indices) and `inverseBindMatrices` (a MAT4 accessor, one
//!   matrix per joint; the identity for every joint when absent). `skeleton` only names the
//!   root of the hierarchy and changes nothing: joint matrices use the joints' world
//!   matrices.
//! - Primitive attributes `JOINTS_n` (VEC4 UNSIGNED_BYTE or UNSIGNED_SHORT) and `WEIGHTS_n`
//!   (VEC4 FLOAT, or normalized UNSIGNED_BYTE / UNSIGNED_SHORT), for every set `n` the
//!   primitive has (`JOINTS_0`, `JOINTS_1`, … until one is missing), decoded by the same
//!   accessor code as every attribute (sparse and quantized accessors included).
//! - `targets`: per target, `POSITION`, `NORMAL` and `TANGENT` displacements (VEC3, float or
//!   the quantized integer types of `KHR_mesh_quantization`).
//! - `mesh.weights` and `node.weights`: one default weight per target.

use std::collections::BTreeMap;

use glam::{DMat4, Vec3};
use serde::Deserialize;

use super::accessor::{self, Decoded};
use super::error::{GltfErrorKind, Result};
use super::file::Document;
use super::mesh::Primitive;
use crate::deform::{DeformError, Influences, MorphTarget, MorphTargets, Skin};

#[derive(Debug, Deserialize)]
#[serde(rename_all = "camelCase")]
struct RawSkin {
    inverse_bind_matrices: Option<usize>,
    joints: Vec<usize>,
}

fn deform_error(path: String) -> impl FnOnce(DeformError) -> GltfErrorKind {
    move |source| GltfErrorKind::Deform { path, source }
}

/// Reads skin `i`: joint nodes (each an existing node, each a node of the scene being
/// drawn: `in_scene[node]`) and inverse bind matrices.
pub fn read_skin(doc: &Document, i: usize, in_scene: &[bool]) -> Result<Skin> {
    let path = format!("skins[{i}]");
    let value = doc.root.skins.get(i).ok_or_else(|| {
        GltfErrorKind::at(
            &path,
            format!("does not exist (the file has {})", doc.root.skins.len()),
        )
    })?;
    let raw: RawSkin = serde_json::from_value(value.clone())
        .map_err(|e| GltfErrorKind::at(&path, format!("is not a glTF skin: {e}")))?;
    let n = doc.root.nodes.len();
    if let Some(j) = raw.joints.iter().position(|&node| node >= n) {
        return Err(GltfErrorKind::at(
            format!("{path}.joints[{j}]"),
            format!("node {} does not exist (the file has {n})", raw.joints[j]),
        ));
    }
    let ibm = match raw.inverse_bind_matrices {
        None => None,
        Some(a) => {
            let d = accessor::decode(doc, a)?;
            if d.width != 16 {
                return Err(GltfErrorKind::accessor(
                    a,
                    "inverseBindMatrices must be a MAT4 accessor",
                ));
            }
            if let Some(k) = d.data.iter().position(|v| !v.is_finite()) {
                return Err(GltfErrorKind::accessor(
                    a,
                    format!("matrix {} has a component that is not finite", k / 16),
                ));
            }
            Some(
                (0..d.count())
                    .map(|k| DMat4::from_cols_slice(d.get(k)))
                    .collect(),
            )
        }
    };
    let skin =
        Skin::new(raw.joints, ibm).map_err(deform_error(format!("{path}.inverseBindMatrices")))?;
    skin.check_in_scene(|node| in_scene.get(node).copied().unwrap_or(false))
        .map_err(deform_error(format!("{path}.joints")))?;
    Ok(skin)
}

/// One `(JOINTS_n, WEIGHTS_n)` pair as read: four joints and four weights per vertex.
pub type OwnedInfluenceSet = (Vec<[u16; 4]>, Vec<[f32; 4]>);

/// What a primitive needs to be deformed, in the vertex order of its [`Primitive`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PrimitiveDeform {
    /// `(JOINTS_n, WEIGHTS_n)` per set, unnormalised and unchecked against a skin (a mesh may
    /// be used by nodes with different skins); empty without sets.
    pub sets: Vec<OwnedInfluenceSet>,
    /// The morph targets; `None` without targets.
    pub morph: Option<MorphTargets>,
}

impl PrimitiveDeform {
    /// The influences for a skin of `joints` joints (the checks of [`Influences::new`]);
    /// `None` for a primitive without `JOINTS_0`.
    pub fn influences(
        &self,
        joints: usize,
    ) -> std::result::Result<Option<Influences>, DeformError> {
        if self.sets.is_empty() {
            return Ok(None);
        }
        let vertices = self.sets[0].0.len();
        let sets: Vec<_> = self.sets.iter().map(|(j, w)| (&j[..], &w[..])).collect();
        Influences::new(vertices, &sets, joints).map(Some)
    }
}

/// A mesh's deformation data: one entry per drawn primitive, and the target count.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MeshDeform {
    /// One per drawn primitive, in the order of the mesh's primitives as read.
    pub primitives: Vec<PrimitiveDeform>,
    /// Morph targets per primitive (the same for every primitive of the mesh).
    pub targets: usize,
    /// `mesh.weights`, when given.
    pub weights: Option<Vec<f32>>,
}

/// Reads the skin attributes and morph targets of mesh `m`'s drawn primitives `prims`.
pub fn read_mesh_deform(doc: &Document, m: usize, prims: &[Primitive]) -> Result<MeshDeform> {
    let raw = &doc.root.meshes[m];
    let mut targets = None;
    for (p, prim) in raw.primitives.iter().enumerate() {
        match targets {
            None => targets = Some(prim.targets.len()),
            Some(t) if t != prim.targets.len() => {
                return Err(GltfErrorKind::at(
                    format!("meshes[{m}].primitives[{p}].targets"),
                    format!("has {} morph targets but primitive 0 has {t}; every primitive of a mesh has the same number", prim.targets.len()),
                ))
            }
            Some(_) => {}
        }
    }
    let targets = targets.unwrap_or(0);
    let weights = raw
        .weights
        .as_ref()
        .map(|w| w.iter().map(|&x| x as f32).collect::<Vec<f32>>());
    if let Some(w) = &weights {
        crate::deform::resolve_weights(targets, Some(w), None)
            .map_err(deform_error(format!("meshes[{m}].weights")))?;
    }
    let mut out = MeshDeform {
        primitives: Vec::with_capacity(prims.len()),
        targets,
        weights,
    };
    for prim in prims {
        out.primitives.push(read_primitive(doc, m, prim)?);
    }
    Ok(out)
}

fn read_primitive(doc: &Document, m: usize, prim: &Primitive) -> Result<PrimitiveDeform> {
    let p = prim.index;
    let raw = &doc.root.meshes[m].primitives[p];
    let at = |x: &str| format!("meshes[{m}].primitives[{p}]{x}");
    let vertices = prim.vertices;
    let mut out = PrimitiveDeform::default();
    for n in 0.. {
        let (Some(&ja), wa) = (
            raw.attributes.get(&format!("JOINTS_{n}")),
            raw.attributes.get(&format!("WEIGHTS_{n}")),
        ) else {
            break;
        };
        let Some(&wa) = wa else {
            return Err(GltfErrorKind::at(
                at(".attributes"),
                format!("has JOINTS_{n} but no WEIGHTS_{n}; they come in pairs"),
            ));
        };
        let (kind, ct, normalized) = accessor::describe(doc, ja)?;
        if kind != "VEC4" || !matches!(ct, 5121 | 5123) || normalized {
            return Err(GltfErrorKind::accessor(
                ja,
                format!("JOINTS_{n} must be VEC4 UNSIGNED_BYTE or UNSIGNED_SHORT, not normalized"),
            ));
        }
        let (kind, ct, normalized) = accessor::describe(doc, wa)?;
        if kind != "VEC4" || !(ct == 5126 || (matches!(ct, 5121 | 5123) && normalized)) {
            return Err(GltfErrorKind::accessor(
                wa,
                format!(
                    "WEIGHTS_{n} must be VEC4 FLOAT, or normalized UNSIGNED_BYTE or UNSIGNED_SHORT"
                ),
            ));
        }
        let j = accessor::decode(doc, ja)?;
        let w = accessor::decode(doc, wa)?;
        for (d, a, name) in [(&j, ja, "JOINTS"), (&w, wa, "WEIGHTS")] {
            if d.count() != vertices {
                return Err(GltfErrorKind::accessor(
                    a,
                    format!(
                        "{name}_{n} has {} elements, POSITION has {vertices}",
                        d.count()
                    ),
                ));
            }
        }
        let joints: Vec<[u16; 4]> = (0..vertices).map(|i| j4(&j, i).map(|x| x as u16)).collect();
        let weights: Vec<[f32; 4]> = (0..vertices).map(|i| j4(&w, i)).collect();
        out.sets.push(match &prim.source {
            None => (joints, weights),
            Some(src) => (
                src.iter().map(|&s| joints[s as usize]).collect(),
                src.iter().map(|&s| weights[s as usize]).collect(),
            ),
        });
    }
    if !raw.targets.is_empty() {
        let mut list = Vec::with_capacity(raw.targets.len());
        for (t, value) in raw.targets.iter().enumerate() {
            let attrs: BTreeMap<String, usize> =
                serde_json::from_value(value.clone()).map_err(|e| {
                    GltfErrorKind::at(
                        at(&format!(".targets[{t}]")),
                        format!("is not a map of attribute names to accessors: {e}"),
                    )
                })?;
            let mut target = MorphTarget::default();
            for (name, slot) in [
                ("POSITION", &mut target.position),
                ("NORMAL", &mut target.normal),
                ("TANGENT", &mut target.tangent),
            ] {
                let Some(&a) = attrs.get(name) else { continue };
                let d = accessor::decode(doc, a)?;
                if d.width != 3 {
                    return Err(GltfErrorKind::accessor(
                        a,
                        format!(
                            "morph target {name} must be VEC3, it has {} components",
                            d.width
                        ),
                    ));
                }
                *slot = (0..d.count()).map(|i| v3(&d, i)).collect();
            }
            list.push(target);
        }
        let morph = MorphTargets::new(vertices, list).map_err(deform_error(at(".targets")))?;
        out.morph = Some(match &prim.source {
            None => morph,
            Some(src) => morph.remap(src),
        });
    }
    Ok(out)
}

fn v3(d: &Decoded, i: usize) -> Vec3 {
    let e = d.get(i);
    Vec3::new(e[0] as f32, e[1] as f32, e[2] as f32)
}

fn j4(d: &Decoded, i: usize) -> [f32; 4] {
    let e = d.get(i);
    [e[0] as f32, e[1] as f32, e[2] as f32, e[3] as f32]
}
