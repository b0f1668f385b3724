//! Skins and morph targets read from glTF files built here, checked in closed form through
//! the library: the deformed vertices at a time are those of the matrix algebra.

use std::path::Path;

use flipbook::gltf::{DeformScratch, Document, Model, Selection, Space};
use glam::{DMat4, Mat4, Quat, Vec3};
use serde_json::{json, Value};

use crate::gltf_build::{mat4, GltfBuild};

const EPS: f32 = 1e-5;

#[track_caller]
fn assert_close(a: Vec3, b: Vec3) {
    assert!(
        (a - b).abs().max_element() < EPS,
        "{a} != {b} (difference {})",
        a - b
    );
}

fn load(text: &str) -> Result<Model, String> {
    let doc =
        Document::from_bytes(Path::new("test.gltf"), text.as_bytes()).map_err(|e| e.to_string())?;
    Model::from_document(doc, &Selection::default()).map_err(|e| {
        // The whole chain, as the binary prints it.
        let mut s = e.to_string();
        let mut cur = std::error::Error::source(&e);
        while let Some(c) = cur {
            s.push_str(": ");
            s.push_str(&c.to_string());
            cur = c.source();
        }
        s
    })
}

/// Every primitive of node `node` deformed at `t`: (space, positions, normals); empty when
/// the node is not deformed.
fn deformed(model: &Model, node: usize, t: f64) -> Vec<(Space, Vec<Vec3>, Vec<Vec3>)> {
    let mut world = Vec::new();
    model.world_matrices(t, &DMat4::IDENTITY, &mut world);
    let mesh = &model.meshes[model.nodes[node].mesh.expect("a mesh node")];
    let mut s = DeformScratch::default();
    let mut out = Vec::new();
    model
        .deformation
        .deform(node, mesh, t, &world, &mut s, |_, space, p, n| {
            out.push((space, p.to_vec(), n.to_vec()));
        });
    out
}

/// Three vertices at (2, 0, 0) with normal +y, weighted 1 to joint 1, 0.5/0.5, and 1 to
/// joint 0. Joint 0 (node 1) is at the origin; joint 1 (node 2, its child) sits at (1, 0, 0)
/// and turns about +z from 0° at t = 0 to 90° at t = 1 (LINEAR). The mesh node (node 0) has
/// a transform of its own, which skinning ignores. With `morph`, one morph target moves every
/// vertex by (0, 1, 0) at weight 1 (`mesh.weights = [1]`).
fn two_joint_file(
    b: &mut GltfBuild,
    morph: bool,
    ibm_count: usize,
    weights: [[f32; 4]; 3],
) -> Value {
    let pos = b.f32s("VEC3", &[2.0, 0.0, 0.0, 2.0, 0.0, 0.0, 2.0, 0.0, 0.0]);
    let nrm = b.f32s("VEC3", &[0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0]);
    let joints = b.u16s("VEC4", &[1, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0]);
    let w = b.f32s("VEC4", weights.as_flattened());
    let ibm: Vec<f32> = [
        Mat4::IDENTITY,
        Mat4::from_translation(Vec3::new(-1.0, 0.0, 0.0)),
    ]
    .iter()
    .cycle()
    .take(ibm_count)
    .flat_map(|m| mat4(*m))
    .collect();
    let ibm = b.raw(
        "MAT4",
        5126,
        false,
        &ibm.iter()
            .flat_map(|x| x.to_le_bytes())
            .collect::<Vec<u8>>(),
        ibm_count,
    );
    let times = b.f32s("SCALAR", &[0.0, 1.0]);
    let q = Quat::from_rotation_z(std::f32::consts::FRAC_PI_2);
    let rots = b.f32s("VEC4", &[0.0, 0.0, 0.0, 1.0, q.x, q.y, q.z, q.w]);
    let mut prim = json!({ "attributes": { "POSITION": pos, "NORMAL": nrm, "JOINTS_0": joints, "WEIGHTS_0": w } });
    let mut mesh = json!({ "primitives": [] });
    if morph {
        let dp = b.f32s("VEC3", &[0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0]);
        let dn = b.f32s("VEC3", &[1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 1.0, -1.0, 0.0]);
        prim["targets"] = json!([{ "POSITION": dp, "NORMAL": dn }]);
        mesh["weights"] = json!([1.0]);
    }
    mesh["primitives"] = json!([prim]);
    json!({
        "scenes": [{ "nodes": [0, 1] }],
        "nodes": [
            { "mesh": 0, "skin": 0, "translation": [5.0, 5.0, 5.0], "scale": [3.0, 3.0, 3.0] },
            { "name": "root", "children": [2] },
            { "name": "elbow", "translation": [1.0, 0.0, 0.0] },
        ],
        "meshes": [mesh],
        "skins": [{ "joints": [1, 2], "inverseBindMatrices": ibm }],
        "animations": [{
            "samplers": [{ "input": times, "output": rots }],
            "channels": [{ "sampler": 0, "target": { "node": 2, "path": "rotation" } }],
        }],
    })
}

const WEIGHTS_1_HALF_0: [[f32; 4]; 3] = [
    [1.0, 0.0, 0.0, 0.0],
    [0.5, 0.5, 0.0, 0.0],
    [1.0, 0.0, 0.0, 0.0],
];

#[test]
fn second_joint_turning_90_degrees_moves_vertices_by_their_weights() {
    let mut b = GltfBuild::default();
    let root = two_joint_file(&mut b, false, 2, WEIGHTS_1_HALF_0);
    let model = load(&b.finish(root)).unwrap();
    assert!(model.deformation.is_deformed(0));
    // Bind pose at t = 0: every joint matrix is the identity, the mesh node's own transform
    // is ignored, so the vertices stay at (2, 0, 0).
    let bind = deformed(&model, 0, 0.0);
    assert_eq!(bind.len(), 1);
    assert_eq!(bind[0].0, Space::World);
    for p in &bind[0].1 {
        assert_close(*p, Vec3::new(2.0, 0.0, 0.0));
    }
    // t = 1: J₁ = T(1,0,0) R_z(90°) T(−1,0,0), so J₁ (2,0,0) = (1,1,0); J₀ = I.
    let bent = deformed(&model, 0, 1.0);
    let (p, n) = (&bent[0].1, &bent[0].2);
    assert_close(p[0], Vec3::new(1.0, 1.0, 0.0));
    assert_close(p[1], Vec3::new(1.5, 0.5, 0.0));
    assert_close(p[2], Vec3::new(2.0, 0.0, 0.0));
    let h = std::f32::consts::FRAC_1_SQRT_2;
    assert_close(n[0], Vec3::new(-1.0, 0.0, 0.0));
    assert_close(n[1], Vec3::new(-h, h, 0.0));
    assert_close(n[2], Vec3::Y);
    // t = 0.5: 45°, J₁ (2,0,0) = (1 + cos 45°, sin 45°, 0).
    let half = deformed(&model, 0, 0.5);
    assert_close(half[0].1[0], Vec3::new(1.0 + h, h, 0.0));
}

#[test]
fn morph_first_then_skin() {
    // Morphed to (2,1,0), then J₁ (2,1,0) = T(1,0,0) R_z (1,1,0) = (0,1,0) at t = 1; skinning
    // first and adding the displacement after would give (1,2,0).
    let mut b = GltfBuild::default();
    let root = two_joint_file(&mut b, true, 2, WEIGHTS_1_HALF_0);
    let model = load(&b.finish(root)).unwrap();
    let d = deformed(&model, 0, 1.0);
    assert_close(d[0].1[0], Vec3::new(0.0, 1.0, 0.0));
    // The morphed normal (1, 0, 0) turned 90°: +y.
    assert_close(d[0].2[0], Vec3::Y);
    // The vertex on joint 0 is only morphed.
    assert_close(d[0].1[2], Vec3::new(2.0, 1.0, 0.0));
}

#[test]
fn weights_that_do_not_sum_to_one_are_normalised() {
    let mut b = GltfBuild::default();
    let w = [
        [0.5, 0.0, 0.0, 0.0],
        [0.2, 0.2, 0.0, 0.0],
        [3.0, 0.0, 0.0, 0.0],
    ];
    let root = two_joint_file(&mut b, false, 2, w);
    let model = load(&b.finish(root)).unwrap();
    let d = deformed(&model, 0, 1.0);
    assert_close(d[0].1[0], Vec3::new(1.0, 1.0, 0.0));
    assert_close(d[0].1[1], Vec3::new(1.5, 0.5, 0.0));
    assert_close(d[0].1[2], Vec3::new(2.0, 0.0, 0.0));
}

/// One triangle with one morph target moving vertex `k` by (0, 0, k+1) — vertex 0 not at
/// all, written as a sparse accessor — and a `weights` sampler `(times, outputs, mode)`.
fn morph_file(
    b: &mut GltfBuild,
    times: &[f32],
    outputs: &[f32],
    mode: &str,
    targets: usize,
) -> Value {
    let pos = b.f32s("VEC3", &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    let mut list = Vec::new();
    for t in 0..targets {
        let s = (t + 1) as f32;
        list.push(json!({ "POSITION": b.sparse_f32s("VEC3", 3, &[(1, &[0.0, 0.0, 2.0 * s]), (2, &[0.0, 0.0, 3.0 * s])]) }));
    }
    let input = b.f32s("SCALAR", times);
    let output = b.f32s("SCALAR", outputs);
    json!({
        "scenes": [{ "nodes": [0] }],
        "nodes": [{ "name": "Mesh", "mesh": 0, "translation": [0.0, 0.0, 7.0] }],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": pos }, "targets": list }], "weights": vec![0.0; targets] }],
        "animations": [{
            "samplers": [{ "input": input, "output": output, "interpolation": mode }],
            "channels": [{ "sampler": 0, "target": { "node": 0, "path": "weights" } }],
        }],
    })
}

#[test]
fn morph_target_at_weights_0_03_and_1() {
    let mut b = GltfBuild::default();
    let root = morph_file(&mut b, &[0.0, 1.0], &[0.0, 1.0], "LINEAR", 1);
    let model = load(&b.finish(root)).unwrap();
    assert_eq!(model.end, 1.0);
    for w in [0.0f32, 0.3, 1.0] {
        let d = deformed(&model, 0, f64::from(w));
        assert_eq!(
            d[0].0,
            Space::Object,
            "morphed only: the node's matrix still places it"
        );
        let p = &d[0].1;
        assert_close(p[0], Vec3::ZERO);
        assert_close(p[1], Vec3::new(1.0, 0.0, 2.0 * w));
        assert_close(p[2], Vec3::new(0.0, 1.0, 3.0 * w));
        // No NORMAL in the file: flat normals, of the deformed triangle.
        let want = (p[1] - p[0]).cross(p[2] - p[0]).normalize();
        for n in &d[0].2 {
            assert_close(*n, want);
        }
    }
}

/// Appendix C's Hermite form, written out directly.
fn hermite(t0: f64, t1: f64, v0: f64, b0: f64, v1: f64, a1: f64, t: f64) -> f64 {
    let h = t1 - t0;
    let s = (t - t0) / h;
    let (s2, s3) = (s * s, s * s * s);
    (2.0 * s3 - 3.0 * s2 + 1.0) * v0
        + h * (s3 - 2.0 * s2 + s) * b0
        + (-2.0 * s3 + 3.0 * s2) * v1
        + h * (s3 - s2) * a1
}

#[test]
fn cubic_spline_weights_between_keys() {
    // Two targets; per key: in-tangents (a₀ a₁), values (v₀ v₁), out-tangents (b₀ b₁).
    #[rustfmt::skip]
    let out = [
        9.0, 9.0,   0.0, 1.0,   1.0, -0.5,
        0.0, 2.0,   1.0, 0.0,   9.0, 9.0,
    ];
    let mut b = GltfBuild::default();
    let root = morph_file(&mut b, &[0.0, 2.0], &out, "CUBICSPLINE", 2);
    let model = load(&b.finish(root)).unwrap();
    for t in [0.25, 1.0, 1.5] {
        let mut w = Vec::new();
        model.deformation.weights_at(0, t, &mut w);
        let want: Vec<f64> = (0..2)
            .map(|i| {
                hermite(
                    0.0,
                    2.0,
                    out[2 + i].into(),
                    out[4 + i].into(),
                    out[8 + i].into(),
                    out[6 + i].into(),
                    t,
                )
            })
            .collect();
        for i in 0..2 {
            assert!(
                (f64::from(w[i]) - want[i]).abs() < 1e-6,
                "t {t} target {i}: {} vs {}",
                w[i],
                want[i]
            );
        }
        // The vertex moves by Σ w_k Δ_k: target k moves vertex 1 by 2(k+1) along z.
        let d = deformed(&model, 0, t);
        let z = 2.0 * want[0] + 4.0 * want[1];
        assert!(
            (f64::from(d[0].1[1].z) - z).abs() < 1e-5,
            "t {t}: {} vs {z}",
            d[0].1[1].z
        );
    }
    // At t = 1, s = ½ for target 0: 2·⅛·1 + ½·1 = 0.75.
    let mut w = Vec::new();
    model.deformation.weights_at(0, 1.0, &mut w);
    assert!((w[0] - 0.75).abs() < 1e-6, "{w:?}");
}

#[test]
fn node_weights_override_mesh_weights() {
    let mut b = GltfBuild::default();
    let mut root = morph_file(&mut b, &[0.0, 1.0], &[0.0, 1.0], "LINEAR", 1);
    root.as_object_mut().unwrap().remove("animations");
    root["meshes"][0]["weights"] = json!([1.0]);
    let text = b.finish(root.clone());
    let model = load(&text).unwrap();
    assert_close(deformed(&model, 0, 0.0)[0].1[1], Vec3::new(1.0, 0.0, 2.0));
    root["nodes"][0]["weights"] = json!([0.25]);
    let model = load(&b.finish(root.clone())).unwrap();
    assert_close(deformed(&model, 0, 0.0)[0].1[1], Vec3::new(1.0, 0.0, 0.5));
    // All weights 0 and nothing animated: the mesh is not deformed at all.
    root["nodes"][0]["weights"] = json!([0.0]);
    let model = load(&b.finish(root)).unwrap();
    assert!(!model.deformation.is_deformed(0));
    assert!(deformed(&model, 0, 0.0).is_empty());
}

#[test]
fn a_second_set_of_joints_and_weights_counts() {
    let mut b = GltfBuild::default();
    let mut root = two_joint_file(&mut b, false, 2, [[0.5, 0.0, 0.0, 0.0]; 3]);
    // JOINTS_0 puts weight 0.5 on joint 1 (vertex 0) or 0 (others); JOINTS_1 adds 0.5 on joint 0.
    let j1 = b.u16s("VEC4", &[0; 12]);
    let w1 = b.f32s("VEC4", &[0.5, 0.0, 0.0, 0.0].repeat(3));
    root["meshes"][0]["primitives"][0]["attributes"]["JOINTS_1"] = json!(j1);
    root["meshes"][0]["primitives"][0]["attributes"]["WEIGHTS_1"] = json!(w1);
    let model = load(&b.finish(root)).unwrap();
    let d = deformed(&model, 0, 1.0);
    assert_close(d[0].1[0], Vec3::new(1.5, 0.5, 0.0));
    assert_close(d[0].1[1], Vec3::new(2.0, 0.0, 0.0));
}

#[track_caller]
fn refused(root: Value, b: &GltfBuild, words: &[&str]) {
    let err = load(&b.finish(root)).expect_err("the file must be refused");
    for w in words {
        assert!(err.contains(w), "`{w}` not in: {err}");
    }
}

#[test]
fn bad_skins_are_refused() {
    let mut b = GltfBuild::default();
    // A joint index past the skin's two joints.
    let mut root = two_joint_file(&mut b, false, 2, WEIGHTS_1_HALF_0);
    let j = b.u16s("VEC4", &[2, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0]);
    root["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"] = json!(j);
    refused(
        root,
        &b,
        &[
            "meshes[0].primitives[0]",
            "JOINTS_0 names joint 2",
            "2 joints",
        ],
    );
    // Three inverse bind matrices for two joints.
    let mut b = GltfBuild::default();
    refused(
        two_joint_file(&mut b, false, 3, WEIGHTS_1_HALF_0),
        &b,
        &["skins[0].inverseBindMatrices", "3 matrices", "2 joints"],
    );
    // NaN and negative weights.
    for bad in [f32::NAN, -0.5] {
        let mut b = GltfBuild::default();
        let w = [
            [1.0, 0.0, 0.0, 0.0],
            [0.5, bad, 0.0, 0.0],
            [1.0, 0.0, 0.0, 0.0],
        ];
        refused(
            two_joint_file(&mut b, false, 2, w),
            &b,
            &["vertex 1", "WEIGHTS_0", "not negative"],
        );
    }
    // A joint that is not a node of the scene: node 3 is a root the scene does not list.
    let mut b = GltfBuild::default();
    let mut root = two_joint_file(&mut b, false, 2, WEIGHTS_1_HALF_0);
    root["nodes"]
        .as_array_mut()
        .unwrap()
        .push(json!({ "name": "elsewhere" }));
    root["skins"][0]["joints"] = json!([1, 3]);
    refused(
        root,
        &b,
        &["skins[0].joints", "node 3", "not part of the scene"],
    );
}

#[test]
fn bad_morphs_are_refused() {
    // A target with 2 displacements for 3 vertices.
    let mut b = GltfBuild::default();
    let mut root = morph_file(&mut b, &[0.0, 1.0], &[0.0, 1.0], "LINEAR", 1);
    let short = b.f32s("VEC3", &[0.0; 6]);
    root["meshes"][0]["primitives"][0]["targets"][0]["POSITION"] = json!(short);
    refused(
        root,
        &b,
        &[
            "meshes[0].primitives[0].targets",
            "morph target 0",
            "2 values",
            "base POSITION has 3",
        ],
    );
    // mesh.weights with more values than targets, and fewer.
    for w in [json!([0.0, 0.0]), json!([])] {
        let mut b = GltfBuild::default();
        let mut root = morph_file(&mut b, &[0.0, 1.0], &[0.0, 1.0], "LINEAR", 1);
        root["meshes"][0]["weights"] = w;
        refused(root, &b, &["meshes[0].weights", "1 morph targets"]);
    }
    // node.weights likewise.
    let mut b = GltfBuild::default();
    let mut root = morph_file(&mut b, &[0.0, 1.0], &[0.0, 1.0], "LINEAR", 1);
    root["nodes"][0]["weights"] = json!([0.0, 1.0, 0.0]);
    refused(
        root,
        &b,
        &["nodes[0].weights", "3 values", "1 morph targets"],
    );
    // A weights sampler with one value per key for two targets.
    let mut b = GltfBuild::default();
    let mut root = morph_file(&mut b, &[0.0, 1.0], &[0.0, 1.0], "LINEAR", 2);
    root["meshes"][0]["weights"] = json!([0.0, 0.0]);
    refused(
        root,
        &b,
        &["2 values for 2 key times", "needs 4", "2 per key"],
    );
    // A weights channel on a node without morph targets.
    let mut b = GltfBuild::default();
    let mut root = morph_file(&mut b, &[0.0, 1.0], &[0.0, 1.0], "LINEAR", 1);
    root["meshes"][0]["primitives"][0]
        .as_object_mut()
        .unwrap()
        .remove("targets");
    root["meshes"][0].as_object_mut().unwrap().remove("weights");
    refused(
        root,
        &b,
        &["animations[0].channels[0]", "no mesh with morph targets"],
    );
}

/// `plot --scene FILE --channel NODE.weights.I`: the keys of the weights channel, and its
/// CUBICSPLINE curve between them (zero tangents: `3s² − 2s³` of the way from key to key).
#[test]
fn weights_channels_plot_through_their_keys() {
    let path = crate::util::repo("scenes/assets/bending-tube.gltf");
    let scene = flipbook::Scene::load(&path).unwrap();
    let specs = flipbook::ChannelSpec::parse_list(&["tube.weights.0"]).unwrap();
    let plot = flipbook::Plot::from_channels(&scene, &path, &specs).unwrap();
    let s = &plot.series[0];
    let keys: Vec<_> = s
        .markers
        .iter()
        .filter(|m| m.kind == flipbook::MarkerKind::Key)
        .map(|m| (m.at.x, m.at.y))
        .collect();
    assert_eq!(keys, [(0.0, 0.0), (1.0, 1.0), (2.0, 0.0)]);
    let flipbook::Curve::Polyline(pts) = &s.curve else {
        panic!("a sampled curve")
    };
    for p in pts {
        let u = if p.x <= 1.0 { p.x } else { 2.0 - p.x };
        let want = 3.0 * u * u - 2.0 * u * u * u;
        assert!((p.y - want).abs() < 1e-6, "t {}: {} vs {want}", p.x, p.y);
    }
    // Through the binary: a PNG; an index past the targets lists the weights it has.
    let dir = crate::util::tmp();
    let o = crate::util::run(
        crate::util::flipbook(dir.path())
            .args(["plot", "--scene"])
            .arg(&path)
            .args(["--channel", "tube.weights.0", "-o", "w.png"]),
    );
    crate::util::assert_status(&o, 0);
    assert!(dir.path().join("w.png").exists());
    let o = crate::util::run(
        crate::util::flipbook(dir.path())
            .args(["plot", "--scene"])
            .arg(&path)
            .args(["--channel", "tube.weights.1", "-o", "x.png"]),
    );
    crate::util::assert_status(&o, 2);
    let err = crate::util::stderr(&o);
    assert!(
        err.contains("tube.weights.1") && err.contains("tube.weights.{0..0}"),
        "{err}"
    );
    assert!(!dir.path().join("x.png").exists());
}
