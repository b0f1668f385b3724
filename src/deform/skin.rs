//! Skins: joint matrices and linear blend skinning (glTF 2.0 "Skins").
//!
//! A skin lists joint nodes and, per joint, an inverse bind matrix `IBM_j` (the identity
//! when the skin has none). At time t, with `W(n)` the world matrix of node `n`:
//!
//! ```text
//! J_j = W(joints[j]) · IBM_j                         joint matrix, 4 × 4
//! M_v = Σ_i ŵ_{v,i} J_{j_{v,i}}                      over every JOINTS_n / WEIGHTS_n set
//! ŵ_{v,i} = w_{v,i} / Σ_i w_{v,i}                    weights normalised to sum 1
//! p'  = M_v · p                                      world space
//! n'  = normalize(M_v⁻ᵀ · n)                         the normal (inverse transpose)
//! ```
//!
//! The inverse transpose of the upper 3 × 3 block `A = [a b c]` (columns) is computed without
//! a division as its cofactor matrix, `cof(A) = [b×c  c×a  a×b] = det(A) · A⁻ᵀ`, times the
//! sign of `det(A) = a · (b×c)`: the same direction once renormalised, and defined for every
//! `A`.

use glam::{DMat4, Mat3, Mat4, Vec3};

use super::DeformError;

/// A validated skin: joint node indices and one inverse bind matrix per joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Skin {
    joints: Vec<usize>,
    inverse_bind: Vec<DMat4>,
}

impl Skin {
    /// A skin with `joints` (node indices) and `inverse_bind` matrices, the identity for every
    /// joint when `None`. Refuses a skin without joints, and a matrix count that is not the
    /// joint count.
    pub fn new(joints: Vec<usize>, inverse_bind: Option<Vec<DMat4>>) -> Result<Skin, DeformError> {
        if joints.is_empty() {
            return Err(DeformError::NoJoints);
        }
        let inverse_bind = match inverse_bind {
            None => vec![DMat4::IDENTITY; joints.len()],
            Some(m) if m.len() == joints.len() => m,
            Some(m) => {
                return Err(DeformError::InverseBindCount {
                    count: m.len(),
                    joints: joints.len(),
                })
            }
        };
        Ok(Skin {
            joints,
            inverse_bind,
        })
    }

    /// The joints' node indices, in joint order.
    #[must_use]
    pub fn joints(&self) -> &[usize] {
        &self.joints
    }

    /// Checks that every joint is a node of the scene being drawn (`in_scene(node)`).
    pub fn check_in_scene(&self, in_scene: impl Fn(usize) -> bool) -> Result<(), DeformError> {
        match self.joints.iter().position(|&n| !in_scene(n)) {
            Some(joint) => Err(DeformError::JointNotInScene {
                joint,
                node: self.joints[joint],
            }),
            None => Ok(()),
        }
    }

    /// The joint matrices `J_j = W(joints[j]) · IBM_j`, with `world(node)` the node's world
    /// matrix at the frame's time. Computed in `f64`, stored in `f32` for the vertex loop.
    pub fn joint_matrices(&self, world: impl Fn(usize) -> DMat4, out: &mut Vec<Mat4>) {
        out.clear();
        out.extend(
            self.joints
                .iter()
                .zip(&self.inverse_bind)
                .map(|(&n, ibm)| (world(n) * *ibm).as_mat4()),
        );
    }
}

/// The inverse transpose of `a` up to a positive factor: `sign(det a) · cof(a)`, with
/// `cof(a) = [b×c  c×a  a×b]` for the columns `a = [a b c]` (`cof(a) = det(a) · a⁻ᵀ`).
/// Normals transformed by it and renormalised are exactly those of `a⁻ᵀ`; a singular `a`
/// gives a finite (possibly zero) matrix rather than infinities.
#[must_use]
pub fn normal_matrix(a: Mat3) -> Mat3 {
    let cof = Mat3::from_cols(
        a.y_axis.cross(a.z_axis),
        a.z_axis.cross(a.x_axis),
        a.x_axis.cross(a.y_axis),
    );
    if a.x_axis.dot(cof.x_axis) < 0.0 {
        -cof
    } else {
        cof
    }
}

/// One `(JOINTS_n, WEIGHTS_n)` pair: four joint indices and four weights per vertex.
pub type InfluenceSet<'a> = (&'a [[u16; 4]], &'a [[f32; 4]]);

/// Every vertex's joint influences, normalised, in one flat list: vertex `v` has the pairs
/// `joint[start[v]..start[v+1]]`, `weight[…]`. Pairs of weight 0 are dropped.
///
/// A vertex whose weights are all 0 has no influence: it is left where it is, as if its
/// joint matrix were the identity (its bind-space position is used as its world position).
#[derive(Debug, Clone, PartialEq)]
pub struct Influences {
    start: Vec<u32>,
    joint: Vec<u16>,
    weight: Vec<f32>,
}

impl Influences {
    /// Validates and normalises the influence sets of a primitive with `vertices` vertices:
    /// `sets[n] = (JOINTS_n, WEIGHTS_n)`, four joints and four weights per vertex, for a skin
    /// of `joints` joints. Every joint index must be below `joints` (even with weight 0),
    /// every weight finite and not negative, and every set one value per vertex.
    pub fn new(
        vertices: usize,
        sets: &[InfluenceSet<'_>],
        joints: usize,
    ) -> Result<Influences, DeformError> {
        for (n, (j, w)) in sets.iter().enumerate() {
            for (attribute, count) in [
                (format!("JOINTS_{n}"), j.len()),
                (format!("WEIGHTS_{n}"), w.len()),
            ] {
                if count != vertices {
                    return Err(DeformError::InfluenceCount {
                        attribute,
                        count,
                        vertices,
                    });
                }
            }
        }
        let mut inf = Influences {
            start: Vec::with_capacity(vertices + 1),
            joint: Vec::with_capacity(vertices * 4),
            weight: Vec::with_capacity(vertices * 4),
        };
        inf.start.push(0);
        for vertex in 0..vertices {
            let first = inf.joint.len();
            let mut sum = 0.0f64;
            for (set, (j, w)) in sets.iter().enumerate() {
                for (&joint, &weight) in j[vertex].iter().zip(&w[vertex]) {
                    if usize::from(joint) >= joints {
                        return Err(DeformError::JointOutOfRange {
                            vertex,
                            set,
                            joint: u32::from(joint),
                            joints,
                        });
                    }
                    if !(weight.is_finite() && weight >= 0.0) {
                        return Err(DeformError::BadWeight {
                            vertex,
                            set,
                            weight,
                        });
                    }
                    if weight > 0.0 {
                        inf.joint.push(joint);
                        inf.weight.push(weight);
                        sum += f64::from(weight);
                    }
                }
            }
            for w in &mut inf.weight[first..] {
                *w = (f64::from(*w) / sum) as f32;
            }
            inf.start.push(inf.joint.len() as u32);
        }
        Ok(inf)
    }

    /// Number of vertices.
    #[must_use]
    pub fn len(&self) -> usize {
        self.start.len() - 1
    }

    /// True for a primitive without vertices.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Vertex `v`'s normalised `(joint, weight)` pairs.
    pub fn of(&self, v: usize) -> impl Iterator<Item = (u16, f32)> + '_ {
        let r = self.start[v] as usize..self.start[v + 1] as usize;
        self.joint[r.clone()]
            .iter()
            .copied()
            .zip(self.weight[r].iter().copied())
    }

    /// The same influences for the vertices `source[i]`, in that order (for a mesh whose
    /// vertices were duplicated from the primitive's). `source` indices must be `< len()`.
    #[must_use]
    pub fn remap(&self, source: &[u32]) -> Influences {
        let mut out = Influences {
            start: Vec::with_capacity(source.len() + 1),
            joint: Vec::new(),
            weight: Vec::new(),
        };
        out.start.push(0);
        for &s in source {
            for (j, w) in self.of(s as usize) {
                out.joint.push(j);
                out.weight.push(w);
            }
            out.start.push(out.joint.len() as u32);
        }
        out
    }

    /// Linear blend skinning in place: each position `p ↦ M_v · p` and normal
    /// `n ↦ normalize(M_v⁻ᵀ n)`, with `M_v = Σ ŵ J_j` from `joint_matrices` (the skin's
    /// [`Skin::joint_matrices`]). `positions` and `normals` have one entry per vertex
    /// (`normals` may be empty). A vertex without influences is left as it is.
    pub fn apply(&self, joint_matrices: &[Mat4], positions: &mut [Vec3], normals: &mut [Vec3]) {
        for v in 0..self.len().min(positions.len()) {
            let mut pairs = self.of(v);
            let Some((j0, w0)) = pairs.next() else {
                continue;
            };
            let mut m = joint_matrices[usize::from(j0)] * w0;
            for (j, w) in pairs {
                m += joint_matrices[usize::from(j)] * w;
            }
            positions[v] = m.transform_point3(positions[v]);
            if let Some(n) = normals.get_mut(v) {
                *n = (normal_matrix(Mat3::from_mat4(m)) * *n).normalize_or_zero();
            }
        }
    }
}
