//! What `flipbook poses` prints for every scene kind: per object (TOML objects in file
//! order, each followed by the nodes of a glTF model it places; then a glTF file's own
//! nodes), then the camera, a translation, rotation, scale and 4 × 4 matrix.

use glam::{DMat4, DQuat, DVec3};

use super::Scene;
use crate::anim::Rbt;
use crate::gltf::decompose;

/// World poses (parent chains applied) or local, parent-relative ones.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PoseSpace {
    /// Parent chains applied.
    World,
    /// Parent-relative.
    Local,
}

/// One printed pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseRow {
    /// Translation.
    pub t: DVec3,
    /// Rotation (unit quaternion).
    pub r: DQuat,
    /// Scale.
    pub s: DVec3,
    /// The 4 × 4 matrix (column vectors): world, or local with [`PoseSpace::Local`].
    pub matrix: DMat4,
}

/// Where a row comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Source {
    Object(usize),
    Node { model: usize, node: usize },
    Camera,
}

impl Scene {
    fn row_sources(&self) -> Vec<Source> {
        let mut out = Vec::new();
        let nodes_of = |m: usize, out: &mut Vec<Source>| {
            for &node in &self.models[m].model.objects {
                out.push(Source::Node { model: m, node });
            }
        };
        for i in 0..self.objects().len() {
            out.push(Source::Object(i));
            for m in 0..self.models.len() {
                if self.models[m].parent == Some(i) {
                    nodes_of(m, &mut out);
                }
            }
        }
        for m in 0..self.models.len() {
            if self.models[m].parent.is_none() {
                nodes_of(m, &mut out);
            }
        }
        out.push(Source::Camera);
        out
    }

    /// The names of the rows, in order; the camera last as `camera`.
    #[must_use]
    pub fn pose_names(&self) -> Vec<String> {
        self.row_sources()
            .into_iter()
            .map(|s| match s {
                Source::Object(i) => self.objects()[i].name.clone(),
                Source::Node { model, node } => {
                    let m = &self.models[model];
                    format!("{}{}", m.prefix, m.model.nodes[node].name)
                }
                Source::Camera => "camera".to_string(),
            })
            .collect()
    }

    /// Every row at time `t`, in the order of [`Scene::pose_names`], into `out`.
    ///
    /// - TOML objects: the RBT (world or local) and the object's scale `s` (static × keyed,
    ///   never inherited); the matrix is `RBT · S`.
    /// - glTF nodes: world, the world matrix decomposed; local, the node's animated T, R, S
    ///   (a `matrix` node: its matrix decomposed); the matrix is the world or local one.
    /// - The camera: its eye (a glTF camera node: as that node), scale 1 otherwise.
    pub fn pose_rows(&self, t: f64, space: PoseSpace, out: &mut Vec<PoseRow>) {
        out.clear();
        let mut rbts: Vec<Rbt> = Vec::new();
        match space {
            PoseSpace::World => self.world_poses(t, &mut rbts),
            PoseSpace::Local => self.local_poses(t, &mut rbts),
        }
        let mut worlds: Vec<Vec<DMat4>> = Vec::with_capacity(self.models.len());
        for m in 0..self.models.len() {
            let mut w = Vec::new();
            self.models[m]
                .model
                .world_matrices(t, &self.model_root(m, t), &mut w);
            worlds.push(w);
        }
        let node_row = |model: usize, node: usize| -> PoseRow {
            let m = &self.models[model].model;
            match space {
                PoseSpace::World => {
                    let w = worlds[model][node];
                    let d = decompose(&w);
                    PoseRow {
                        t: d.t,
                        r: d.r,
                        s: d.s,
                        matrix: w,
                    }
                }
                PoseSpace::Local => {
                    let l = m.local_matrix(node, t);
                    let d = m.local_trs(node, t).unwrap_or_else(|| decompose(&l));
                    PoseRow {
                        t: d.t,
                        r: d.r,
                        s: d.s,
                        matrix: l,
                    }
                }
            }
        };
        for src in self.row_sources() {
            out.push(match src {
                Source::Object(i) => {
                    let p = rbts[i];
                    let s = self.object_scale(i, t);
                    PoseRow {
                        t: p.t,
                        r: p.r,
                        s,
                        matrix: p.to_mat4() * DMat4::from_scale(s),
                    }
                }
                Source::Node { model, node } => node_row(model, node),
                Source::Camera => match self.camera.node {
                    Some((model, node)) => node_row(model, node),
                    None => {
                        let p = self.camera_pose(t);
                        PoseRow {
                            t: p.t,
                            r: p.r,
                            s: DVec3::ONE,
                            matrix: p.to_mat4(),
                        }
                    }
                },
            });
        }
    }
}
