//! Closed-form tests of morphing and skinning.

use glam::{DMat4, DQuat, DVec3, Mat3, Vec3};
use proptest::prelude::*;

use super::*;

const EPS: f32 = 1e-5;

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).abs().max_element() < EPS
}

macro_rules! assert_close {
    ($a:expr, $b:expr) => {{
        let (a, b): (Vec3, Vec3) = ($a, $b);
        assert!(close(a, b), "{a} != {b} (difference {})", a - b);
    }};
}

/// Two joints: node 0 at the origin, node 1 one unit along +x, child of node 0. In the bind
/// pose node 1's world matrix is T(1,0,0), so its inverse bind matrix is T(−1,0,0). At the
/// frame, node 1 turns 90° about +z: W₁ = T(1,0,0)·R_z(90°).
fn two_joints() -> (Skin, Vec<glam::Mat4>) {
    let skin = Skin::new(
        vec![0, 1],
        Some(vec![
            DMat4::IDENTITY,
            DMat4::from_translation(DVec3::new(-1.0, 0.0, 0.0)),
        ]),
    )
    .unwrap();
    let world = |n: usize| match n {
        0 => DMat4::IDENTITY,
        _ => DMat4::from_rotation_translation(
            DQuat::from_rotation_z(std::f64::consts::FRAC_PI_2),
            DVec3::new(1.0, 0.0, 0.0),
        ),
    };
    let mut joints = Vec::new();
    skin.joint_matrices(world, &mut joints);
    (skin, joints)
}

/// Three copies of the vertex (2, 0, 0) with normal +y: weighted 1 to joint 1, 0.5/0.5, and
/// 1 to joint 0 (0 to joint 1).
fn skin_three(sets: &[InfluenceSet<'_>], joints: &[glam::Mat4]) -> (Vec<Vec3>, Vec<Vec3>) {
    let inf = Influences::new(3, sets, 2).unwrap();
    let mut p = vec![Vec3::new(2.0, 0.0, 0.0); 3];
    let mut n = vec![Vec3::Y; 3];
    inf.apply(joints, &mut p, &mut n);
    (p, n)
}

#[test]
fn second_joint_turning_90_degrees_moves_vertices_by_their_weights() {
    let (_, joints) = two_joints();
    let j: &[[u16; 4]] = &[[1, 0, 0, 0], [0, 1, 0, 0], [0, 1, 0, 0]];
    let w: &[[f32; 4]] = &[
        [1.0, 0.0, 0.0, 0.0],
        [0.5, 0.5, 0.0, 0.0],
        [1.0, 0.0, 0.0, 0.0],
    ];
    let (p, n) = skin_three(&[(j, w)], &joints);
    // J₁ (2,0,0) = T(1,0,0) R_z (1,0,0) = (1,1,0); J₀ = I.
    assert_close!(p[0], Vec3::new(1.0, 1.0, 0.0));
    assert_close!(p[1], Vec3::new(1.5, 0.5, 0.0));
    assert_close!(p[2], Vec3::new(2.0, 0.0, 0.0));
    // Normals: R_z(90°)·y = −x; the blend ½(I + R_z) is √½ times a 45° turn; J₀ keeps +y.
    let h = std::f32::consts::FRAC_1_SQRT_2;
    assert_close!(n[0], Vec3::new(-1.0, 0.0, 0.0));
    assert_close!(n[1], Vec3::new(-h, h, 0.0));
    assert_close!(n[2], Vec3::Y);
}

#[test]
fn weights_are_normalised_and_every_set_counts() {
    let (_, joints) = two_joints();
    let one = skin_three(&[(&[[0, 1, 0, 0]; 3], &[[0.5, 0.5, 0.0, 0.0]; 3])], &joints);
    // The same blend written with weights summing to 0.5, and split over two sets.
    let scaled = skin_three(
        &[(&[[0, 1, 0, 0]; 3], &[[0.25, 0.25, 0.0, 0.0]; 3])],
        &joints,
    );
    let split = skin_three(
        &[
            (&[[0, 0, 0, 0]; 3], &[[0.5, 0.0, 0.0, 0.0]; 3]),
            (&[[1, 0, 0, 0]; 3], &[[0.5, 0.0, 0.0, 0.0]; 3]),
        ],
        &joints,
    );
    for other in [&scaled, &split] {
        for v in 0..3 {
            assert_close!(one.0[v], Vec3::new(1.5, 0.5, 0.0));
            assert_close!(other.0[v], one.0[v]);
            assert_close!(other.1[v], one.1[v]);
        }
    }
}

#[test]
fn a_vertex_without_weight_stays_in_place() {
    let (_, joints) = two_joints();
    let (p, n) = skin_three(&[(&[[1, 0, 0, 0]; 3], &[[0.0; 4]; 3])], &joints);
    assert_eq!(p, vec![Vec3::new(2.0, 0.0, 0.0); 3]);
    assert_eq!(n, vec![Vec3::Y; 3]);
}

#[test]
fn joint_matrix_is_world_times_inverse_bind() {
    let (skin, joints) = two_joints();
    assert_eq!(skin.joints(), &[0, 1]);
    // In the bind pose every joint matrix is the identity.
    let mut bind = Vec::new();
    skin.joint_matrices(
        |n| DMat4::from_translation(DVec3::new(n as f64, 0.0, 0.0)),
        &mut bind,
    );
    for m in &bind {
        assert!(m.abs_diff_eq(glam::Mat4::IDENTITY, 1e-6), "{m}");
    }
    // Without inverse bind matrices, J = W.
    let plain = Skin::new(vec![3], None).unwrap();
    let w = DMat4::from_scale(DVec3::new(2.0, 3.0, 4.0));
    let mut out = Vec::new();
    plain.joint_matrices(|_| w, &mut out);
    assert_eq!(out, vec![w.as_mat4()]);
    assert_eq!(joints.len(), 2);
}

#[test]
fn normals_use_the_inverse_transpose() {
    // A non-uniform scale (2, 1, 1): the normal (1, 1, 0)/√2 of the plane x + y = c becomes
    // that of x/2 + y = c, i.e. (1/2, 1, 0) normalised, not (2, 1, 0).
    let inf = Influences::new(1, &[(&[[0; 4]], &[[1.0, 0.0, 0.0, 0.0]])], 1).unwrap();
    let j = [glam::Mat4::from_scale(Vec3::new(2.0, 1.0, 1.0))];
    let mut p = vec![Vec3::ONE];
    let mut n = vec![Vec3::new(1.0, 1.0, 0.0).normalize()];
    inf.apply(&j, &mut p, &mut n);
    assert_close!(p[0], Vec3::new(2.0, 1.0, 1.0));
    assert_close!(n[0], Vec3::new(0.5, 1.0, 0.0).normalize());
    // A mirror (det < 0) still gives the outward normal.
    let m = Mat3::from_diagonal(Vec3::new(-1.0, 1.0, 1.0));
    assert_close!(normal_matrix(m) * Vec3::X, Vec3::new(-1.0, 0.0, 0.0));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]
    /// For any invertible A and any tangent t ⊥ n: (A t) · (N n) = 0, and N n points the way
    /// A⁻ᵀ n does.
    #[test]
    fn normal_matrix_keeps_normals_perpendicular(
        a in prop::array::uniform9(-2.0f32..2.0),
        n in prop::array::uniform3(-1.0f32..1.0),
        t in prop::array::uniform3(-1.0f32..1.0),
    ) {
        let m = Mat3::from_cols_array(&a);
        prop_assume!(m.determinant().abs() > 0.1);
        let n = Vec3::from(n);
        prop_assume!(n.length() > 0.1);
        let t = Vec3::from(t).reject_from(n);
        let nn = normal_matrix(m) * n;
        prop_assert!((m * t).dot(nn).abs() < 1e-3 * (m * t).length() * nn.length() + 1e-5);
        let exact = m.inverse().transpose() * n;
        prop_assert!((nn.normalize() - exact.normalize()).length() < 1e-3);
    }
}

#[test]
fn bad_skins_are_refused() {
    let j: &[[u16; 4]] = &[[0, 2, 0, 0]];
    let w: &[[f32; 4]] = &[[0.5, 0.5, 0.0, 0.0]];
    assert_eq!(
        Influences::new(1, &[(j, w)], 2),
        Err(DeformError::JointOutOfRange {
            vertex: 0,
            set: 0,
            joint: 2,
            joints: 2
        })
    );
    for bad in [f32::NAN, -0.25, f32::INFINITY] {
        let w: &[[f32; 4]] = &[[0.5, bad, 0.0, 0.0]];
        assert!(matches!(
            Influences::new(1, &[(&[[0, 1, 0, 0]], w)], 2),
            Err(DeformError::BadWeight {
                vertex: 0,
                set: 0,
                ..
            })
        ));
    }
    assert!(matches!(
        Influences::new(2, &[(&[[0; 4]; 2], &[[1.0, 0.0, 0.0, 0.0]])], 1),
        Err(DeformError::InfluenceCount {
            count: 1,
            vertices: 2,
            ..
        })
    ));
    assert_eq!(
        Skin::new(vec![0, 1], Some(vec![DMat4::IDENTITY])),
        Err(DeformError::InverseBindCount {
            count: 1,
            joints: 2
        })
    );
    assert_eq!(Skin::new(vec![], None), Err(DeformError::NoJoints));
    let skin = Skin::new(vec![4, 7], None).unwrap();
    assert_eq!(
        skin.check_in_scene(|n| n < 5),
        Err(DeformError::JointNotInScene { joint: 1, node: 7 })
    );
    assert_eq!(skin.check_in_scene(|n| n < 8), Ok(()));
    // Messages say what is wrong and what to do.
    let msg = DeformError::JointOutOfRange {
        vertex: 3,
        set: 1,
        joint: 9,
        joints: 2,
    }
    .to_string();
    assert!(
        msg.contains("JOINTS_1") && msg.contains("joint 9") && msg.contains("0 to 1"),
        "{msg}"
    );
}

fn one_target() -> MorphTargets {
    MorphTargets::new(
        1,
        vec![MorphTarget {
            position: vec![Vec3::new(0.0, 2.0, 0.0)],
            normal: vec![Vec3::new(1.0, 0.0, -1.0)],
            tangent: Vec::new(),
        }],
    )
    .unwrap()
}

#[test]
fn morph_target_at_weights_0_03_and_1() {
    let t = one_target();
    for (w, p, n) in [
        (0.0, Vec3::new(1.0, 0.0, 0.0), Vec3::Z),
        (
            0.3,
            Vec3::new(1.0, 0.6, 0.0),
            Vec3::new(0.3, 0.0, 0.7).normalize(),
        ),
        (1.0, Vec3::new(1.0, 2.0, 0.0), Vec3::X),
    ] {
        let (mut op, mut on) = (Vec::new(), Vec::new());
        deform(
            &[Vec3::X],
            &[Vec3::Z],
            Some((&t, &[w])),
            None,
            &mut op,
            &mut on,
        );
        assert_close!(op[0], p);
        assert_close!(on[0], n);
    }
}

#[test]
fn morph_tangents_and_several_targets_add() {
    let t = MorphTargets::new(
        2,
        vec![
            MorphTarget {
                position: vec![Vec3::X, Vec3::Y],
                ..MorphTarget::default()
            },
            MorphTarget {
                position: vec![Vec3::Z, Vec3::Z],
                tangent: vec![Vec3::Y, Vec3::Y],
                ..MorphTarget::default()
            },
        ],
    )
    .unwrap();
    let mut p = vec![Vec3::ZERO; 2];
    let mut tan = vec![Vec3::X; 2];
    t.apply(&[0.5, 1.0], &mut p, &mut [], &mut tan);
    assert_close!(p[0], Vec3::new(0.5, 0.0, 1.0));
    assert_close!(p[1], Vec3::new(0.0, 0.5, 1.0));
    assert_close!(tan[0], Vec3::new(1.0, 1.0, 0.0).normalize());
    // The remapped targets follow their source vertices.
    let r = t.remap(&[1, 1, 0]);
    let mut p = vec![Vec3::ZERO; 3];
    r.apply(&[1.0, 0.0], &mut p, &mut [], &mut []);
    assert_eq!(p, vec![Vec3::Y, Vec3::Y, Vec3::X]);
}

#[test]
fn morph_first_then_skin() {
    // (2,0,0) displaced by (0,1,0), then turned by joint 1: J₁ (2,1,0) = T(1,0,0) R_z (1,1,0)
    // = (0,1,0). Skinning first and then adding the displacement would give (1,2,0).
    let (_, joints) = two_joints();
    let inf = Influences::new(1, &[(&[[1, 0, 0, 0]], &[[1.0, 0.0, 0.0, 0.0]])], 2).unwrap();
    let t = MorphTargets::new(
        1,
        vec![MorphTarget {
            position: vec![Vec3::Y],
            normal: vec![Vec3::new(1.0, -1.0, 0.0)],
            ..MorphTarget::default()
        }],
    )
    .unwrap();
    let (mut p, mut n) = (Vec::new(), Vec::new());
    deform(
        &[Vec3::new(2.0, 0.0, 0.0)],
        &[Vec3::Y],
        Some((&t, &[1.0])),
        Some((&inf, &joints)),
        &mut p,
        &mut n,
    );
    assert_close!(p[0], Vec3::new(0.0, 1.0, 0.0));
    // The morphed normal is +x; turned 90° about z it is +y.
    assert_close!(n[0], Vec3::Y);
    // The remapped influences follow their source vertex.
    let mut q = vec![Vec3::new(2.0, 0.0, 0.0); 2];
    inf.remap(&[0, 0]).apply(&joints, &mut q, &mut []);
    assert_close!(q[1], Vec3::new(1.0, 1.0, 0.0));
}

#[test]
fn bad_morphs_are_refused() {
    assert!(matches!(
        MorphTargets::new(
            3,
            vec![MorphTarget {
                normal: vec![Vec3::X; 2],
                ..MorphTarget::default()
            }]
        ),
        Err(DeformError::TargetCount {
            target: 0,
            attribute: "NORMAL",
            count: 2,
            base: 3
        })
    ));
    assert!(matches!(
        MorphTargets::new(
            1,
            vec![MorphTarget {
                position: vec![Vec3::NAN],
                ..MorphTarget::default()
            }]
        ),
        Err(DeformError::TargetNotFinite { .. })
    ));
    // More targets than weights, and the reverse, for the mesh's and the node's lists.
    for (mesh, node) in [
        (Some(&[0.5][..]), None),
        (None, Some(&[0.5, 0.5, 0.5][..])),
        (Some(&[0.0, 1.0][..]), Some(&[1.0][..])),
    ] {
        assert!(matches!(
            resolve_weights(2, mesh, node),
            Err(DeformError::WeightsCount { targets: 2, .. })
        ));
    }
    assert!(matches!(
        resolve_weights(1, Some(&[f32::NAN]), None),
        Err(DeformError::WeightNotFinite { .. })
    ));
}

#[test]
fn node_weights_override_mesh_weights() {
    assert_eq!(resolve_weights(2, None, None), Ok(vec![0.0, 0.0]));
    assert_eq!(
        resolve_weights(2, Some(&[0.25, 0.5]), None),
        Ok(vec![0.25, 0.5])
    );
    assert_eq!(
        resolve_weights(2, Some(&[0.25, 0.5]), Some(&[1.0, 0.0])),
        Ok(vec![1.0, 0.0])
    );
}
