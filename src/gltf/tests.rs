//! glTF files built here (JSON and buffers written by the test), with closed-form answers.

use std::path::Path;

use glam::{DMat4, DQuat, DVec3};
use serde_json::{json, Value};

use super::*;

/// Builds a glTF file: one buffer (as a `data:` URI), accessors appended with `floats` etc.
#[derive(Default)]
pub(crate) struct Builder {
    pub bin: Vec<u8>,
    pub views: Vec<Value>,
    pub accessors: Vec<Value>,
}

impl Builder {
    pub fn view(&mut self, bytes: &[u8]) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        self.views
            .push(json!({"buffer": 0, "byteOffset": self.bin.len(), "byteLength": bytes.len()}));
        self.bin.extend_from_slice(bytes);
        self.views.len() - 1
    }

    /// A FLOAT accessor of `kind` over `values`.
    pub fn floats(&mut self, kind: &str, values: &[f32]) -> usize {
        let width = match kind {
            "SCALAR" => 1,
            "VEC2" => 2,
            "VEC3" => 3,
            _ => 4,
        };
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let v = self.view(&bytes);
        self.accessors.push(json!({"bufferView": v, "componentType": 5126, "count": values.len() / width, "type": kind}));
        self.accessors.len() - 1
    }

    /// An accessor of raw bytes with the given component type.
    pub fn raw(
        &mut self,
        kind: &str,
        ct: u32,
        normalized: bool,
        count: usize,
        bytes: &[u8],
    ) -> usize {
        let v = self.view(bytes);
        self.accessors.push(json!({"bufferView": v, "componentType": ct, "normalized": normalized, "count": count, "type": kind}));
        self.accessors.len() - 1
    }

    /// The whole file's JSON, with `extra` members merged in.
    pub fn json(&self, extra: Value) -> Value {
        use base64::Engine as _;
        let uri = format!(
            "data:application/octet-stream;base64,{}",
            base64::engine::general_purpose::STANDARD.encode(&self.bin)
        );
        let mut root = json!({
            "asset": {"version": "2.0"},
            "buffers": [{"byteLength": self.bin.len(), "uri": uri}],
            "bufferViews": self.views,
            "accessors": self.accessors,
        });
        for (k, v) in extra.as_object().expect("an object") {
            root[k] = v.clone();
        }
        root
    }
}

pub(crate) fn model(root: &Value) -> Result<Model, GltfErrorKind> {
    let doc = Document::from_bytes(Path::new("test.gltf"), root.to_string().as_bytes())?;
    Model::from_document(doc, &Selection::default())
}

/// One node animated by one sampler on `path`.
pub(crate) fn animated(path: &str, mode: &str, times: &[f32], values: &[f32]) -> Value {
    let mut b = Builder::default();
    let kind = if path == "rotation" { "VEC4" } else { "VEC3" };
    let i = b.floats("SCALAR", times);
    let o = b.floats(kind, values);
    b.json(json!({
        "nodes": [{"name": "n"}],
        "scenes": [{"nodes": [0]}],
        "animations": [{
            "channels": [{"sampler": 0, "target": {"node": 0, "path": path}}],
            "samplers": [{"input": i, "output": o, "interpolation": mode}],
        }],
    }))
}

fn close3(a: DVec3, b: DVec3) -> bool {
    (a - b).length() < 1e-6
}

fn qclose(a: DQuat, b: DQuat) -> bool {
    a.dot(b).abs() > 1.0 - 1e-12
}

#[test]
fn step_linear_cubic_translation_and_scale_closed_forms() {
    let times = [1.0, 2.0, 4.0];
    let vals = [0.0, 0.0, 0.0, 2.0, 4.0, -2.0, 6.0, 0.0, 1.0];
    for path in ["translation", "scale"] {
        let get = |m: &Model, t: f64| {
            let x = m.local_trs(0, t).unwrap();
            if path == "scale" {
                x.s
            } else {
                x.t
            }
        };
        let m = model(&animated(path, "STEP", &times, &vals)).unwrap();
        let v = |k: usize| {
            DVec3::from_slice(
                &vals[3 * k..3 * k + 3]
                    .iter()
                    .map(|&x| f64::from(x))
                    .collect::<Vec<_>>(),
            )
        };
        assert_eq!(m.end, 4.0);
        for (t, k) in [
            (0.0, 0),
            (1.0, 0),
            (1.99, 0),
            (2.0, 1),
            (3.5, 1),
            (4.0, 2),
            (9.0, 2),
        ] {
            assert_eq!(get(&m, t), v(k), "{path} STEP t = {t}");
        }
        let m = model(&animated(path, "LINEAR", &times, &vals)).unwrap();
        assert_eq!(
            get(&m, 0.0),
            v(0),
            "{path}: before the first key, the first value"
        );
        assert_eq!(
            get(&m, 10.0),
            v(2),
            "{path}: after the last key, the last value"
        );
        assert!(close3(get(&m, 1.25), v(0) * 0.75 + v(1) * 0.25));
        assert!(close3(get(&m, 3.0), (v(1) + v(2)) * 0.5));
        for (k, &t) in times.iter().enumerate() {
            assert_eq!(get(&m, f64::from(t)), v(k), "at key {k}");
        }
        // CUBICSPLINE: in-tangent, value, out-tangent per key.
        let (a1, b0) = (DVec3::new(1.0, -1.0, 2.0), DVec3::new(3.0, 0.0, -2.0));
        let (v0, v1) = (DVec3::new(1.0, 2.0, 3.0), DVec3::new(-1.0, 0.0, 5.0));
        let flat = |v: DVec3| [v.x as f32, v.y as f32, v.z as f32];
        let cv: Vec<f32> = [DVec3::splat(9.0), v0, b0, a1, v1, DVec3::splat(-9.0)]
            .iter()
            .flat_map(|&v| flat(v))
            .collect();
        let m = model(&animated(path, "CUBICSPLINE", &[0.5, 2.5], &cv)).unwrap();
        let td = 2.0;
        for u in [0.0, 0.3, 0.5, 0.9, 1.0] {
            let (u2, u3) = (u * u, u * u * u);
            let want = v0 * (2.0 * u3 - 3.0 * u2 + 1.0)
                + b0 * (td * (u3 - 2.0 * u2 + u))
                + v1 * (-2.0 * u3 + 3.0 * u2)
                + a1 * (td * (u3 - u2));
            let got = get(&m, 0.5 + td * u);
            assert!(
                close3(got, want),
                "{path} CUBICSPLINE u = {u}: {got} vs {want}"
            );
        }
        assert_eq!(get(&m, 0.0), v0);
        assert_eq!(get(&m, 3.0), v1);
    }
}

fn q(axis: DVec3, deg: f64) -> DQuat {
    DQuat::from_axis_angle(axis.normalize(), deg.to_radians())
}

fn qflat(qs: &[DQuat]) -> Vec<f32> {
    qs.iter()
        .flat_map(|q| [q.x as f32, q.y as f32, q.z as f32, q.w as f32])
        .collect()
}

/// The specification's slerp: `a = arccos|d|`, `s = sign d`.
fn spec_slerp(q0: DQuat, q1: DQuat, u: f64) -> DQuat {
    let d = q0.dot(q1);
    let a = d.abs().acos();
    let s = d.signum();
    (q0 * ((a * (1.0 - u)).sin() / a.sin()) + q1 * (s * (a * u).sin() / a.sin())).normalize()
}

#[test]
fn linear_rotation_is_the_specifications_slerp_for_dots_of_either_sign_and_near_zero() {
    let q0 = q(DVec3::Y, 10.0);
    // 60°, 170° (dot of the stored keys negative after negating), and 179.9° apart.
    for (q1, negate) in [
        (q(DVec3::Y, 70.0), false),
        (q(DVec3::Y, 70.0), true),
        (q(DVec3::new(1.0, 1.0, 0.0), 150.0), true),
        (q(DVec3::Y, 189.9), false),
        (q(DVec3::Y, 189.9), true),
    ] {
        let q1 = if negate { -q1 } else { q1 };
        let keys = [q0, q1];
        let m = model(&animated("rotation", "LINEAR", &[0.0, 1.0], &qflat(&keys))).unwrap();
        // The keys as the file stores them (f32).
        let k: Vec<DQuat> = qflat(&keys)
            .chunks(4)
            .map(|c| {
                DQuat::from_xyzw(c[0].into(), c[1].into(), c[2].into(), c[3].into()).normalize()
            })
            .collect();
        for u in [0.0, 0.25, 0.5, 0.75, 1.0] {
            let got = m.local_trs(0, u).unwrap().r;
            let want = spec_slerp(k[0], k[1], u);
            assert!(qclose(got, want), "q1 {q1}, u {u}: {got} vs {want}");
        }
    }
    // Dot exactly zero (180° apart): both ways are equally short; the result is unit, finite,
    // and halfway in angle from either key.
    let a = DQuat::IDENTITY;
    let b = DQuat::from_xyzw(0.0, 1.0, 0.0, 0.0);
    let m = model(&animated(
        "rotation",
        "LINEAR",
        &[0.0, 1.0],
        &qflat(&[a, b]),
    ))
    .unwrap();
    let h = m.local_trs(0, 0.5).unwrap().r;
    assert!((h.length() - 1.0).abs() < 1e-12);
    assert!((h.dot(a).abs() - h.dot(b).abs()).abs() < 1e-12, "{h}");
}

#[test]
fn step_and_cubicspline_rotations() {
    let keys = [q(DVec3::X, 0.0), q(DVec3::X, 90.0), q(DVec3::Z, 45.0)];
    let m = model(&animated(
        "rotation",
        "STEP",
        &[0.0, 1.0, 2.0],
        &qflat(&keys),
    ))
    .unwrap();
    assert!(qclose(m.local_trs(0, 0.99).unwrap().r, keys[0]));
    assert!(qclose(m.local_trs(0, 1.5).unwrap().r, keys[1]));
    assert!(qclose(m.local_trs(0, 7.0).unwrap().r, keys[2]));
    // CUBICSPLINE rotation: per-component Hermite, then normalised.
    let (v0, v1) = (q(DVec3::X, 0.0), q(DVec3::Y, 90.0));
    let b0 = DQuat::from_xyzw(0.5, 0.0, 0.0, 0.0);
    let a1 = DQuat::from_xyzw(0.0, 0.0, 0.25, -0.1);
    let z = DQuat::from_xyzw(0.0, 0.0, 0.0, 0.0);
    let cv = qflat(&[z, v0, b0, a1, v1, z]);
    let m = model(&animated("rotation", "CUBICSPLINE", &[1.0, 3.0], &cv)).unwrap();
    let f: Vec<glam::DVec4> = cv
        .chunks(4)
        .map(|c| glam::DVec4::new(c[0].into(), c[1].into(), c[2].into(), c[3].into()))
        .collect();
    for u in [0.0, 0.25, 0.5, 0.75, 1.0] {
        let (u2, u3) = (u * u, u * u * u);
        let td = 2.0;
        let v = f[1] * (2.0 * u3 - 3.0 * u2 + 1.0)
            + f[2] * (td * (u3 - 2.0 * u2 + u))
            + f[4] * (-2.0 * u3 + 3.0 * u2)
            + f[3] * (td * (u3 - u2));
        let want = DQuat::from_vec4(v.normalize());
        let got = m.local_trs(0, 1.0 + td * u).unwrap().r;
        assert!(
            (glam::DVec4::from(got) - glam::DVec4::from(want)).length() < 1e-12,
            "u {u}: {got} vs {want}"
        );
    }
}

#[test]
fn zero_tangent_cubicspline_is_smoothstep() {
    let z = [0.0f32; 3];
    let cv: Vec<f32> = [z, [0.0, 0.0, 0.0], z, z, [4.0, -8.0, 2.0], z].concat();
    let m = model(&animated("translation", "CUBICSPLINE", &[0.0, 2.0], &cv)).unwrap();
    for u in [0.1, 0.5, 0.7] {
        let s = 3.0 * u * u - 2.0 * u * u * u;
        assert!(close3(
            m.local_trs(0, 2.0 * u).unwrap().t,
            DVec3::new(4.0, -8.0, 2.0) * s
        ));
    }
}

#[test]
fn normalized_integer_rotation_keys() {
    // SHORT normalized: c / 32767; the key [0, 0, 23170, 23170] is 90° about z.
    let mut b = Builder::default();
    let i = b.floats("SCALAR", &[0.0, 1.0]);
    let shorts: Vec<u8> = [0i16, 0, 0, 32767, 0, 0, 23170, 23170]
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let o = b.raw("VEC4", 5122, true, 2, &shorts);
    let root = b.json(json!({
        "nodes": [{}], "scenes": [{"nodes": [0]}],
        "animations": [{"channels": [{"sampler": 0, "target": {"node": 0, "path": "rotation"}}],
                        "samplers": [{"input": i, "output": o}]}],
    }));
    let m = model(&root).unwrap();
    let r = m.local_trs(0, 1.0).unwrap().r;
    assert!(qclose(r, q(DVec3::Z, 90.0)), "{r}");
    let h = m.local_trs(0, 0.5).unwrap().r;
    assert!((h.dot(q(DVec3::Z, 45.0)).abs() - 1.0).abs() < 1e-9, "{h}");
    assert_eq!(m.nodes[0].name, "node0");
}

#[test]
fn sparse_accessor_substitutes_values_and_normalized_bytes_decode() {
    let mut b = Builder::default();
    let base = b.floats("VEC3", &[0.0; 12]);
    let idx = b.view(&[1u16.to_le_bytes(), 3u16.to_le_bytes()].concat());
    let vals: Vec<u8> = [1.0f32, 2.0, 3.0, -4.0, 5.0, 6.5]
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let val = b.view(&vals);
    b.accessors[base]["sparse"] = json!({"count": 2, "indices": {"bufferView": idx, "componentType": 5123}, "values": {"bufferView": val}});
    // No buffer view at all: zeros plus sparse.
    b.accessors.push(json!({"componentType": 5126, "count": 4, "type": "VEC3",
        "sparse": {"count": 1, "indices": {"bufferView": idx, "componentType": 5123, "byteOffset": 2}, "values": {"bufferView": val, "byteOffset": 12}}}));
    let ub = b.raw("VEC2", 5121, true, 2, &[0, 255, 51, 102]);
    let sb = b.raw("SCALAR", 5120, true, 2, &[0x81, 0x80]);
    let root = b.json(json!({}));
    let doc = Document::from_bytes(Path::new("a.gltf"), root.to_string().as_bytes()).unwrap();
    let d = decode(&doc, base).unwrap();
    assert_eq!(
        d.data,
        vec![0.0, 0.0, 0.0, 1.0, 2.0, 3.0, 0.0, 0.0, 0.0, -4.0, 5.0, 6.5]
    );
    let d = decode(&doc, 1).unwrap();
    assert_eq!(
        d.data,
        vec![0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -4.0, 5.0, 6.5]
    );
    assert_eq!(decode(&doc, ub).unwrap().data, vec![0.0, 1.0, 0.2, 0.4]);
    // -127/127 = -1, and -128 clamps to -1.
    assert_eq!(decode(&doc, sb).unwrap().data, vec![-1.0, -1.0]);
}

#[test]
fn byte_stride_and_matrix_column_padding() {
    let mut b = Builder::default();
    // Two VEC2 floats interleaved with 8 bytes of something else: stride 16.
    let data: Vec<u8> = [1.0f32, 2.0, 99.0, 99.0, 3.0, 4.0]
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let v = b.view(&data);
    b.views[v]["byteStride"] = json!(16);
    b.accessors
        .push(json!({"bufferView": v, "componentType": 5126, "count": 2, "type": "VEC2"}));
    // MAT2 of bytes: each column padded to 4 bytes.
    let m = b.raw("MAT2", 5121, false, 1, &[1, 2, 0, 0, 3, 4, 0, 0]);
    let doc = Document::from_bytes(
        Path::new("a.gltf"),
        b.json(json!({})).to_string().as_bytes(),
    )
    .unwrap();
    assert_eq!(decode(&doc, 0).unwrap().data, vec![1.0, 2.0, 3.0, 4.0]);
    assert_eq!(decode(&doc, m).unwrap().data, vec![1.0, 2.0, 3.0, 4.0]);
}

#[test]
fn hierarchy_inherits_scale_and_matrix_nodes_decompose() {
    let root = json!({
        "asset": {"version": "2.0"},
        "nodes": [
            {"name": "p", "children": [1], "translation": [1, 0, 0], "scale": [2, 2, 2],
             "rotation": [0, 0.5, 0, 0.5]},
            {"name": "c", "children": [2], "translation": [0, 0, 1], "scale": [1, 3, 1]},
            {"name": "p", "matrix": [0, 0, -1, 0,  0, 1, 0, 0,  1, 0, 0, 0,  5, 6, 7, 1]},
        ],
        "scenes": [{"nodes": [0]}],
    });
    let m = model(&root).unwrap();
    assert_eq!(m.objects, vec![0, 1, 2]);
    assert_eq!(m.nodes[2].name, "p#2");
    let mut w = Vec::new();
    m.world_matrices(0.0, &DMat4::IDENTITY, &mut w);
    // Child origin: p maps (0, 0, 1) → 1 + R_y(90°)·(0, 0, 2) = (3, 0, 0).
    assert!(close3(w[1].w_axis.truncate(), DVec3::new(3.0, 0.0, 0.0)));
    let d = decompose(&w[1]);
    assert!(close3(d.s, DVec3::new(2.0, 6.0, 2.0)), "{}", d.s);
    assert!(qclose(d.r, q(DVec3::Y, 90.0)));
    // The grandchild: a point p lands at W1 · M · p.
    let p = DVec3::new(0.3, -1.0, 2.0);
    let local = DMat4::from_cols_array(&[
        0., 0., -1., 0., 0., 1., 0., 0., 1., 0., 0., 0., 5., 6., 7., 1.,
    ]);
    assert!(close3(
        w[2].transform_point3(p),
        w[1].transform_point3(local.transform_point3(p))
    ));
    let ld = decompose(&local);
    assert!(close3(ld.t, DVec3::new(5.0, 6.0, 7.0)) && close3(ld.s, DVec3::ONE));
    assert!(qclose(ld.r, q(DVec3::Y, 90.0)), "{}", ld.r);
    // A mirror: negative determinant, negative sx.
    let mirror = DMat4::from_scale(DVec3::new(-2.0, 1.0, 1.0));
    assert!(close3(decompose(&mirror).s, DVec3::new(-2.0, 1.0, 1.0)));
}

#[test]
fn later_animations_win_and_selection_by_name_or_index() {
    let mut b = Builder::default();
    let i = b.floats("SCALAR", &[0.0, 2.0]);
    let o1 = b.floats("VEC3", &[1.0, 1.0, 1.0, 1.0, 1.0, 1.0]);
    let i2 = b.floats("SCALAR", &[0.0, 3.0]);
    let o2 = b.floats("VEC3", &[2.0, 2.0, 2.0, 2.0, 2.0, 2.0]);
    let root = b.json(json!({
        "nodes": [{"name": "n"}], "scenes": [{"nodes": [0]}],
        "animations": [
            {"name": "one", "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}], "samplers": [{"input": i, "output": o1}]},
            {"name": "two", "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}], "samplers": [{"input": i2, "output": o2}]},
        ],
    }));
    let m = model(&root).unwrap();
    assert_eq!(m.local_trs(0, 1.0).unwrap().t, DVec3::splat(2.0));
    assert_eq!((m.end, m.frame_count(24.0)), (3.0, 73));
    let doc = || Document::from_bytes(Path::new("t.gltf"), root.to_string().as_bytes()).unwrap();
    let sel = |a: &[&str]| Selection {
        animations: a.iter().map(|s| s.to_string()).collect(),
        ..Selection::default()
    };
    let m = Model::from_document(doc(), &sel(&["one"])).unwrap();
    assert_eq!((m.local_trs(0, 1.0).unwrap().t, m.end), (DVec3::ONE, 2.0));
    let m = Model::from_document(doc(), &sel(&["1"])).unwrap();
    assert_eq!(m.end, 3.0);
    let e = Model::from_document(doc(), &sel(&["three"]))
        .unwrap_err()
        .to_string();
    assert!(e.contains("0 (one), 1 (two)"), "{e}");
}

#[test]
fn resample_turns_linear_channels_into_catmull_rom_through_the_same_keys() {
    let times = [0.0, 1.0, 2.0, 4.0];
    let vals = [0.0, 0.0, 0.0, 1.0, 2.0, 0.0, 3.0, 0.0, 1.0, 0.0, 0.0, 0.0];
    let root = animated("translation", "LINEAR", &times, &vals);
    let doc = Document::from_bytes(Path::new("r.gltf"), root.to_string().as_bytes()).unwrap();
    let sel = Selection {
        resample: true,
        ..Selection::default()
    };
    let m = Model::from_document(doc, &sel).unwrap();
    let c = |k: usize| {
        DVec3::new(
            vals[3 * k].into(),
            vals[3 * k + 1].into(),
            vals[3 * k + 2].into(),
        )
    };
    for (k, &t) in times.iter().enumerate() {
        assert_eq!(m.local_trs(0, t.into()).unwrap().t, c(k), "the keys stay");
    }
    // Segment 1 (t 1..2): d = c1 + a (c2 − c0), e = c2 − b (c3 − c1) with
    // a = h / 3(t2 − t0) = 1/6, b = h / 3(t3 − t1) = 1/9; at u = 1/2 the Bezier is (c1 + 3d + 3e + c2)/8.
    let d = c(1) + (c(2) - c(0)) / 6.0;
    let e = c(2) - (c(3) - c(1)) / 9.0;
    let want = (c(1) + d * 3.0 + e * 3.0 + c(2)) / 8.0;
    assert!(close3(m.local_trs(0, 1.5).unwrap().t, want));
    // Rotations: through the keys, unit, and off the slerp between them.
    let keys = [
        q(DVec3::Y, 0.0),
        q(DVec3::Y, 60.0),
        q(DVec3::X, 60.0),
        q(DVec3::Z, 10.0),
    ];
    let root = animated("rotation", "LINEAR", &[0.0, 1.0, 2.0, 3.0], &qflat(&keys));
    let doc = Document::from_bytes(Path::new("r.gltf"), root.to_string().as_bytes()).unwrap();
    let m = Model::from_document(doc, &sel).unwrap();
    for (k, key) in keys.iter().enumerate() {
        assert!((m.local_trs(0, k as f64).unwrap().r.dot(*key).abs() - 1.0).abs() < 1e-6);
    }
    let mid = m.local_trs(0, 1.5).unwrap().r;
    assert!((mid.length() - 1.0).abs() < 1e-12);
    assert!(!qclose(mid, crate::spline::slerp(keys[1], keys[2], 0.5)));
}

/// The clock: a LINEAR translation keyed near t = 27 s and near t = 3600 s, sampled at every
/// frame time `k/24` in `f64`, against `(1−u) v_a + u v_b` with `u` from the `f64` time and the
/// key times widened from `f32`. The only rounding allowed is `u`'s to `f32`: at most
/// `2⁻²⁵ |v_b − v_a|`. Reading the sampler at the frame time rounded to `f32` (the former
/// rule) misses by far more, which the test checks too, so that it would catch a return to it.
#[test]
fn linear_translation_at_27_s_and_3600_s_follows_the_f64_formula() {
    for start in [27.0f64, 3600.0] {
        // Keys a third of a second apart and 13 ms past a frame time (a third of a second
        // is 8/24 s), so that no frame lands within half an `f32` ulp of a key, where the
        // key's own value is shown; values that jump, so a time error shows.
        let times: Vec<f32> = (0..7)
            .map(|j| (start + f64::from(j) / 3.0 + 0.013) as f32)
            .collect();
        let xs = [0.0f32, 400.0, -250.0, 1000.0, 3.0, -7.5, 120.0];
        let vals: Vec<f32> = xs.iter().flat_map(|&x| [x, -x, 0.5]).collect();
        let m = model(&animated("translation", "LINEAR", &times, &vals)).unwrap();
        let keys: Vec<f64> = times.iter().map(|&t| f64::from(t)).collect();
        let formula = |t: f64| {
            let i = keys.partition_point(|&k| k <= t).clamp(1, keys.len() - 1) - 1;
            let u = (t - keys[i]) / (keys[i + 1] - keys[i]);
            let (a, b) = (f64::from(xs[i]), f64::from(xs[i + 1]));
            ((1.0 - u) * a + u * b, (b - a).abs())
        };
        let (mut worst, mut worst_f32_time) = (0.0f64, 0.0f64);
        let first = (start * 24.0) as u64;
        for k in first + 1..first + 48 {
            let t = k as f64 / 24.0;
            let (want, jump) = formula(t);
            let got = m.local_trs(0, t).unwrap().t;
            let err = (got.x - want).abs();
            assert!(
                err <= jump * 2f64.powi(-25) + 1e-12,
                "t = {t}: x = {}, the f64 formula gives {want} (error {err:e})",
                got.x
            );
            assert_eq!((got.y, got.z), (-got.x, 0.5));
            worst = worst.max(err);
            worst_f32_time = worst_f32_time.max((formula(f64::from(t as f32)).0 - want).abs());
        }
        assert!(
            worst_f32_time > 50.0 * worst.max(1e-9),
            "at {start} s the f32 time would miss by {worst_f32_time:e}, this clock by {worst:e}"
        );
    }
}

/// A frame whose `f64` time is within half an `f32` ulp of a key time shows that key's own
/// value, in LINEAR and STEP channels alike: frame 650 at 24 fps against a key at
/// `650/24` stored as `f32` (27.083334, 6.4 · 10⁻⁷ s after the frame time).
#[test]
fn a_frame_on_a_key_time_stored_as_f32_shows_that_key() {
    let key = (650.0f64 / 24.0) as f32;
    assert_ne!(
        f64::from(key),
        650.0 / 24.0,
        "the key time is not the frame time"
    );
    let times = [26.0f32, key, 28.0];
    let vals = [0.0f32, 0.0, 0.0, 5.0, 6.0, 7.0, -1.0, 2.0, 3.0];
    for mode in ["LINEAR", "STEP"] {
        let m = model(&animated("translation", mode, &times, &vals)).unwrap();
        assert_eq!(
            m.local_trs(0, 650.0 / 24.0).unwrap().t,
            DVec3::new(5.0, 6.0, 7.0),
            "{mode}"
        );
        // One frame earlier is inside the first segment (STEP: still the first key).
        let before = m.local_trs(0, 649.0 / 24.0).unwrap().t;
        assert_ne!(before, DVec3::new(5.0, 6.0, 7.0), "{mode}");
    }
}
