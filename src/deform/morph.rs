//! Morph targets (glTF 2.0 "Morph Targets"): displacements added to the base attributes.
//!
//! ```text
//! p = p₀ + Σ_k w_k Δp_k
//! n = normalize(n₀ + Σ_k w_k Δn_k)
//! t = normalize(t₀ + Σ_k w_k Δt_k)      tangent xyz; its handedness w is not morphed
//! ```
//!
//! The weights `w_k` are the node's `weights` when it has them, else the mesh's `weights`,
//! else 0 for every target; an animation channel on the node's `weights` replaces them all.

use glam::Vec3;

use super::DeformError;

/// One target's displacements; an attribute the target does not move is empty.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MorphTarget {
    /// `POSITION` displacements, one per vertex (or none).
    pub position: Vec<Vec3>,
    /// `NORMAL` displacements, one per vertex (or none).
    pub normal: Vec<Vec3>,
    /// `TANGENT` displacements (xyz), one per vertex (or none).
    pub tangent: Vec<Vec3>,
}

/// A primitive's validated morph targets.
#[derive(Debug, Clone, PartialEq)]
pub struct MorphTargets {
    vertices: usize,
    targets: Vec<MorphTarget>,
}

impl MorphTargets {
    /// Validates `targets` for a primitive of `vertices` vertices: each attribute a target has
    /// must give one finite displacement per vertex.
    pub fn new(vertices: usize, targets: Vec<MorphTarget>) -> Result<MorphTargets, DeformError> {
        for (target, t) in targets.iter().enumerate() {
            for (attribute, values) in [
                ("POSITION", &t.position),
                ("NORMAL", &t.normal),
                ("TANGENT", &t.tangent),
            ] {
                if !values.is_empty() && values.len() != vertices {
                    return Err(DeformError::TargetCount {
                        target,
                        attribute,
                        count: values.len(),
                        base: vertices,
                    });
                }
                if let Some(index) = values.iter().position(|v| !v.is_finite()) {
                    return Err(DeformError::TargetNotFinite {
                        target,
                        attribute,
                        index,
                    });
                }
            }
        }
        Ok(MorphTargets { vertices, targets })
    }

    /// Number of targets.
    #[must_use]
    pub fn len(&self) -> usize {
        self.targets.len()
    }

    /// True without targets.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.targets.is_empty()
    }

    /// Vertices per target.
    #[must_use]
    pub fn vertices(&self) -> usize {
        self.vertices
    }

    /// The same targets for the vertices `source[i]`, in that order (for a mesh whose
    /// vertices were duplicated from the primitive's). `source` indices must be
    /// `< vertices()`.
    #[must_use]
    pub fn remap(&self, source: &[u32]) -> MorphTargets {
        let pick = |v: &Vec<Vec3>| -> Vec<Vec3> {
            if v.is_empty() {
                Vec::new()
            } else {
                source.iter().map(|&s| v[s as usize]).collect()
            }
        };
        MorphTargets {
            vertices: source.len(),
            targets: self
                .targets
                .iter()
                .map(|t| MorphTarget {
                    position: pick(&t.position),
                    normal: pick(&t.normal),
                    tangent: pick(&t.tangent),
                })
                .collect(),
        }
    }

    /// Adds `Σ_k w_k Δ_k` to `positions`, `normals` and `tangents` in place (each either
    /// empty or one entry per vertex), then renormalises the normals and tangents when any
    /// weight moved them. Targets of weight 0 cost nothing; missing weights count as 0.
    pub fn apply(
        &self,
        weights: &[f32],
        positions: &mut [Vec3],
        normals: &mut [Vec3],
        tangents: &mut [Vec3],
    ) {
        let mut moved_n = false;
        let mut moved_t = false;
        for (t, &w) in self.targets.iter().zip(weights) {
            if w == 0.0 {
                continue;
            }
            add_scaled(positions, &t.position, w);
            moved_n |= add_scaled(normals, &t.normal, w);
            moved_t |= add_scaled(tangents, &t.tangent, w);
        }
        if moved_n {
            normals.iter_mut().for_each(|n| *n = n.normalize_or_zero());
        }
        if moved_t {
            tangents.iter_mut().for_each(|n| *n = n.normalize_or_zero());
        }
    }
}

/// `out += w · delta` when both have values; true when something was added.
fn add_scaled(out: &mut [Vec3], delta: &[Vec3], w: f32) -> bool {
    if out.is_empty() || delta.is_empty() {
        return false;
    }
    for (o, d) in out.iter_mut().zip(delta) {
        *o += *d * w;
    }
    true
}

/// The static weights of a node's mesh with `targets` targets: the node's `weights` when
/// given, else the mesh's, else all 0. A given list must have exactly one finite value per
/// target.
pub fn resolve_weights(
    targets: usize,
    mesh: Option<&[f32]>,
    node: Option<&[f32]>,
) -> Result<Vec<f32>, DeformError> {
    for (source_of, w) in [("the mesh's", mesh), ("the node's", node)] {
        let Some(w) = w else { continue };
        if w.len() != targets {
            return Err(DeformError::WeightsCount {
                source_of,
                weights: w.len(),
                targets,
            });
        }
        if let Some(index) = w.iter().position(|v| !v.is_finite()) {
            return Err(DeformError::WeightNotFinite {
                source_of,
                index,
                value: w[index],
            });
        }
    }
    Ok(node
        .or(mesh)
        .map_or_else(|| vec![0.0; targets], <[f32]>::to_vec))
}
