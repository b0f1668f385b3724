//! Mesh deformation: morph targets, then skins (glTF 2.0 "Skins" and "Morph Targets").
//!
//! ```text
//! morph.rs    base attributes + Σ w_k · target_k displacements; the weights a node uses
//! skin.rs     joint matrices J_j = W(joint_j) · IBM_j; linear blend skinning of the morphed
//!             vertex, normals by the inverse transpose
//! ```
//!
//! The order is the specification's: a vertex is first morphed, then skinned.
//!
//! ```text
//! p_m = p₀ + Σ_k w_k Δp_k                 n_m = normalize(n₀ + Σ_k w_k Δn_k)
//! M   = Σ_i ŵ_i J_{j_i}                   ŵ_i = w_i / Σ w   (weights normalised)
//! p   = M · p_m                           n   = normalize(M⁻ᵀ · n_m)
//! ```
//!
//! A skinned vertex comes out in world space: the joint matrices already hold the joints'
//! world transforms, so the transform of the node that holds the mesh is not applied (glTF:
//! "only the joint transforms are applied to the skinned mesh"). A morphed but unskinned
//! vertex stays in the mesh's object space and is placed by its node as usual.
//!
//! Everything here is validated once, when the data is read ([`Influences::new`],
//! [`Skin::new`], [`MorphTargets::new`]); evaluating a frame cannot fail.

mod morph;
mod skin;

#[cfg(test)]
mod tests;

pub use morph::{resolve_weights, MorphTarget, MorphTargets};
pub use skin::{normal_matrix, InfluenceSet, Influences, Skin};

use glam::{Mat4, Vec3};

/// Morphs, then skins, one mesh's vertices: `out_p`, `out_n` become `positions`, `normals`
/// with `morph = (targets, weights)` added and then `skin = (influences, joint matrices)`
/// applied (see the module docs for the formulas). `normals` may be empty. The buffers are
/// reused from frame to frame, so a thread deforming many frames allocates once.
pub fn deform(
    positions: &[Vec3],
    normals: &[Vec3],
    morph: Option<(&MorphTargets, &[f32])>,
    skin: Option<(&Influences, &[Mat4])>,
    out_p: &mut Vec<Vec3>,
    out_n: &mut Vec<Vec3>,
) {
    out_p.clear();
    out_p.extend_from_slice(positions);
    out_n.clear();
    out_n.extend_from_slice(normals);
    if let Some((targets, weights)) = morph {
        targets.apply(weights, out_p, out_n, &mut []);
    }
    if let Some((influences, joints)) = skin {
        influences.apply(joints, out_p, out_n);
    }
}

/// Why skin or morph data cannot be used. The reader that found it adds which file, mesh,
/// primitive or skin it came from.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DeformError {
    /// `JOINTS_n` names a joint the skin does not have.
    #[error(
        "vertex {vertex}: JOINTS_{set} names joint {joint}, but the skin has {joints} joints \
         (0 to {}); fix the joint indices or the skin's joint list",
        joints.saturating_sub(1)
    )]
    JointOutOfRange {
        /// The vertex (element of the attribute).
        vertex: usize,
        /// The set `n` of `JOINTS_n` / `WEIGHTS_n`.
        set: usize,
        /// The joint index given.
        joint: u32,
        /// How many joints the skin has.
        joints: usize,
    },
    /// A weight that is NaN, infinite or negative.
    #[error(
        "vertex {vertex}: WEIGHTS_{set} holds {weight}; joint weights must be finite and \
         not negative"
    )]
    BadWeight {
        /// The vertex (element of the attribute).
        vertex: usize,
        /// The set `n` of `JOINTS_n` / `WEIGHTS_n`.
        set: usize,
        /// The weight given.
        weight: f32,
    },
    /// `JOINTS_n` and `WEIGHTS_n` come in pairs of the mesh's vertex count.
    #[error(
        "{attribute} has {count} values but the primitive has {vertices} vertices; every \
         JOINTS_n and WEIGHTS_n must have one value per vertex"
    )]
    InfluenceCount {
        /// The attribute, e.g. `WEIGHTS_1` or `NORMAL`.
        attribute: String,
        /// How many values it has.
        count: usize,
        /// How many vertices the primitive has.
        vertices: usize,
    },
    /// `inverseBindMatrices` must have one matrix per joint.
    #[error(
        "inverseBindMatrices has {count} matrices but the skin has {joints} joints; give one \
         matrix per joint, or none (identity)"
    )]
    InverseBindCount {
        /// How many matrices the accessor has.
        count: usize,
        /// How many joints the skin has.
        joints: usize,
    },
    /// A skin without joints.
    #[error("the skin has no joints; list at least one node in `joints`")]
    NoJoints,
    /// A skin joint that is not one of the nodes of the scene being drawn.
    #[error(
        "joint {joint} is node {node}, which is not part of the scene being drawn; a skin's \
         joints must be nodes of the same scene"
    )]
    JointNotInScene {
        /// The joint's position in the skin's `joints`.
        joint: usize,
        /// Its node index.
        node: usize,
    },
    /// A target attribute with a different count than the base attribute it displaces.
    #[error(
        "morph target {target}: {attribute} has {count} values but the base {attribute} has \
         {base}; a target gives one displacement per vertex"
    )]
    TargetCount {
        /// The morph target index.
        target: usize,
        /// The attribute, e.g. `WEIGHTS_1` or `NORMAL`.
        attribute: &'static str,
        /// How many values it has.
        count: usize,
        /// How many values the base attribute has.
        base: usize,
    },
    /// A displacement that is not finite.
    #[error("morph target {target}: {attribute} {index} is not finite")]
    TargetNotFinite {
        /// The morph target index.
        target: usize,
        /// The attribute, e.g. `WEIGHTS_1` or `NORMAL`.
        attribute: &'static str,
        /// The offending value's index.
        index: usize,
    },
    /// `weights` with a different count than the mesh's targets.
    #[error(
        "{source_of} weights has {weights} values but the mesh has {targets} morph targets; \
         give one weight per target"
    )]
    WeightsCount {
        /// Whose weights: the mesh's, the node's or the animation's.
        source_of: &'static str,
        /// How many weights are given.
        weights: usize,
        /// How many morph targets the mesh has.
        targets: usize,
    },
    /// A weight (static or animated) that is not finite.
    #[error("{source_of} weight {index} is {value}; weights must be finite")]
    WeightNotFinite {
        /// Whose weights: the mesh's, the node's or the animation's.
        source_of: &'static str,
        /// The offending value's index.
        index: usize,
        /// The value given.
        value: f32,
    },
}
