//! Which nodes of a glTF scene deform their mesh, and their deformed vertices at a time.
//!
//! A node's mesh is deformed when the node has a `skin`, or when the mesh has morph targets
//! whose weights are animated or not all 0. Every other mesh is drawn from its base vertices
//! as it is, with nothing recomputed per frame.
//!
//! Per frame and node ([`Deformation::deform`]): the weights are the node's `weights`
//! channel at `t`, else `node.weights`, else `mesh.weights`, else 0; the joint matrices are
//! `W(joint) · IBM` from the frame's world matrices; each primitive is morphed, then skinned
//! ([`crate::deform`]). A skinned primitive comes out in world space, and the world matrix of
//! its node is not applied; a morphed-only one stays in object space. A primitive whose
//! normals were flat (the file gave none) gets flat normals of its deformed triangles.

use glam::{DMat4, Mat4, Vec3};

use super::animation::read_sampler_n;
use super::deform::{read_mesh_deform, read_skin, MeshDeform};
use super::error::{GltfErrorKind, Result};
use super::file::Document;
use super::mesh::MeshData;
use super::weights::WeightsTrack;
use crate::deform::{deform, resolve_weights, Influences, Skin};

/// The space a deformed primitive's vertices are in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Space {
    /// Skinned: world space (the node's world matrix is not applied).
    World,
    /// Morphed only: the mesh's object space (the node's world matrix places it).
    Object,
}

#[derive(Debug, Clone, Default)]
struct NodeDeform {
    /// The node's mesh (`None`: no mesh, or a node outside the scene).
    mesh: Option<usize>,
    /// The skin and, per drawn primitive, its influences (`None`: the primitive has no
    /// `JOINTS_0` and is drawn rigidly).
    skin: Option<(usize, Vec<Option<Influences>>)>,
    /// The static weights (node's, else mesh's, else 0), one per target.
    weights: Vec<f32>,
    track: Option<WeightsTrack>,
}

/// The deformation data of a scene: skins, per-mesh targets and influences, per-node weights.
#[derive(Debug, Clone, Default)]
pub struct Deformation {
    skins: Vec<Option<Skin>>,
    meshes: Vec<MeshDeform>,
    nodes: Vec<NodeDeform>,
    /// The largest input time of the selected `weights` samplers (0 without).
    pub end: f64,
}

/// Reusable per-thread buffers for [`Deformation::deform`].
#[derive(Debug, Clone, Default)]
pub struct DeformScratch {
    joints: Vec<Mat4>,
    weights: Vec<f32>,
    /// The last deformed primitive's positions.
    pub positions: Vec<Vec3>,
    /// The last deformed primitive's normals.
    pub normals: Vec<Vec3>,
}

impl Deformation {
    /// Reads the skins of the scene's skinned nodes (`in_scene`), every mesh's targets and
    /// skin attributes (`meshes`, as read), node and mesh weights, and the `weights` channels
    /// of the `selected` animations (a later animation wins on the same node).
    pub fn read(
        doc: &Document,
        meshes: &[std::sync::Arc<MeshData>],
        in_scene: &[bool],
        selected: &[usize],
    ) -> Result<Deformation> {
        let root = &doc.root;
        let mut d = Deformation {
            skins: vec![None; root.skins.len()],
            meshes: Vec::with_capacity(meshes.len()),
            nodes: vec![NodeDeform::default(); root.nodes.len()],
            end: 0.0,
        };
        for (m, data) in meshes.iter().enumerate() {
            d.meshes.push(read_mesh_deform(doc, m, &data.primitives)?);
        }
        for (i, node) in root.nodes.iter().enumerate() {
            if !in_scene[i] {
                continue;
            }
            let Some(m) = node.mesh else {
                continue;
            };
            let md = &d.meshes[m];
            let node_w = node
                .weights
                .as_ref()
                .map(|w| w.iter().map(|&x| x as f32).collect::<Vec<f32>>());
            let weights = resolve_weights(md.targets, md.weights.as_deref(), node_w.as_deref())
                .map_err(|source| GltfErrorKind::Deform {
                    path: format!("nodes[{i}].weights"),
                    source,
                })?;
            let skin = match node.skin {
                None => None,
                Some(s) => {
                    if s >= root.skins.len() {
                        return Err(GltfErrorKind::at(
                            format!("nodes[{i}].skin"),
                            format!(
                                "skin {s} does not exist (the file has {})",
                                root.skins.len()
                            ),
                        ));
                    }
                    if d.skins[s].is_none() {
                        d.skins[s] = Some(read_skin(doc, s, in_scene)?);
                    }
                    let joints = d.skins[s].as_ref().map_or(0, |k| k.joints().len());
                    let mut per_prim = Vec::with_capacity(md.primitives.len());
                    for (p, pd) in md.primitives.iter().enumerate() {
                        let index = meshes[m].primitives[p].index;
                        per_prim.push(pd.influences(joints).map_err(|source| GltfErrorKind::Deform {
                            path: format!("meshes[{m}].primitives[{index}] (skinned by skins[{s}] of nodes[{i}])"),
                            source,
                        })?);
                    }
                    Some((s, per_prim))
                }
            };
            d.nodes[i] = NodeDeform {
                mesh: Some(m),
                skin,
                weights,
                track: None,
            };
        }
        for &a in selected {
            let anim = &root.animations[a];
            for (c, ch) in anim.channels.iter().enumerate() {
                if ch.target.path != "weights" {
                    continue;
                }
                let at = format!("animations[{a}].channels[{c}]");
                let Some(node) = ch.target.node else { continue };
                let targets = root
                    .nodes
                    .get(node)
                    .and_then(|n| n.mesh)
                    .map_or(0, |m| d.meshes[m].targets);
                if targets == 0 {
                    return Err(GltfErrorKind::at(
                        format!("{at}.target"),
                        format!("animates the weights of node {node}, which has no mesh with morph targets"),
                    ));
                }
                let s = read_sampler_n(doc, a, ch.sampler, 1, targets)?;
                if let Some(&last) = s.times.last() {
                    d.end = d.end.max(last);
                }
                let track = WeightsTrack::new(&s, targets);
                d.nodes[node].track = Some(track);
            }
        }
        Ok(d)
    }

    /// True when node `i`'s mesh is drawn deformed (see the module docs).
    #[must_use]
    pub fn is_deformed(&self, i: usize) -> bool {
        self.nodes.get(i).is_some_and(|n| {
            n.skin
                .as_ref()
                .is_some_and(|(_, p)| p.iter().any(Option::is_some))
                || n.track.is_some()
                || n.weights.iter().any(|&w| w != 0.0)
        })
    }

    /// The morph weights of node `i` at `t` (empty for a node without targets).
    pub fn weights_at(&self, i: usize, t: f64, out: &mut Vec<f32>) {
        out.clear();
        if let Some(n) = self.nodes.get(i) {
            match &n.track {
                Some(track) => track.eval(t, out),
                None => out.extend_from_slice(&n.weights),
            }
        }
    }

    /// The number of morph targets of node `i`'s mesh (0 without a mesh or targets).
    #[must_use]
    pub fn targets(&self, i: usize) -> usize {
        self.nodes
            .get(i)
            .and_then(|n| n.mesh)
            .and_then(|m| self.meshes.get(m))
            .map_or(0, |m| m.targets)
    }

    /// The weights channel of node `i`, if it has one (for plots).
    #[must_use]
    pub fn track(&self, i: usize) -> Option<&WeightsTrack> {
        self.nodes.get(i).and_then(|n| n.track.as_ref())
    }

    /// Deforms node `i`'s mesh `mesh` at time `t`, with `world` the frame's world matrix of
    /// every node: for each drawn primitive `p`, calls `draw(p, space, positions, normals)`.
    /// Does nothing (and returns false) for a node that is not deformed.
    pub fn deform(
        &self,
        i: usize,
        mesh: &MeshData,
        t: f64,
        world: &[DMat4],
        s: &mut DeformScratch,
        mut draw: impl FnMut(usize, Space, &[Vec3], &[Vec3]),
    ) -> bool {
        if !self.is_deformed(i) {
            return false;
        }
        let n = &self.nodes[i];
        let mut weights = std::mem::take(&mut s.weights);
        self.weights_at(i, t, &mut weights);
        let morphing = weights.iter().any(|&w| w != 0.0);
        let mut joints = std::mem::take(&mut s.joints);
        if let Some(skin) = n.skin.as_ref().and_then(|(k, _)| self.skins[*k].as_ref()) {
            skin.joint_matrices(
                |node| world.get(node).copied().unwrap_or(DMat4::IDENTITY),
                &mut joints,
            );
        }
        let md = n.mesh.and_then(|m| self.meshes.get(m));
        for (p, prim) in mesh.primitives.iter().enumerate() {
            let morph = md
                .and_then(|md| md.primitives.get(p))
                .and_then(|pd| pd.morph.as_ref())
                .filter(|_| morphing)
                .map(|m| (m, &weights[..]));
            let skin = n
                .skin
                .as_ref()
                .and_then(|(_, per)| per.get(p))
                .and_then(Option::as_ref)
                .map(|inf| (inf, &joints[..]));
            let space = if skin.is_some() {
                Space::World
            } else {
                Space::Object
            };
            deform(
                &prim.positions,
                &prim.normals,
                morph,
                skin,
                &mut s.positions,
                &mut s.normals,
            );
            if prim.source.is_some() {
                // Flat normals: each triangle has its own three vertices.
                for (pc, nc) in s
                    .positions
                    .chunks_exact(3)
                    .zip(s.normals.chunks_exact_mut(3))
                {
                    let f = (pc[1] - pc[0]).cross(pc[2] - pc[0]).normalize_or_zero();
                    nc.fill(f);
                }
            }
            draw(p, space, &s.positions, &s.normals);
        }
        s.weights = weights;
        s.joints = joints;
        true
    }
}
