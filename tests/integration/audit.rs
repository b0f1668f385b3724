//! Conformance regressions found by the independent spec oracle (`tests/oracle/`): small
//! hand-built glTF files through the real binary.

use std::path::Path;

use crate::util::{assert_status, flipbook, run, stdout, tmp, write};

/// `poses` rows as (frame, time, object, numbers).
fn rows(dir: &Path, args: &[&str]) -> Vec<(u64, f64, String, Vec<f64>)> {
    let o = run(flipbook(dir).arg("poses").args(args));
    assert_status(&o, 0);
    stdout(&o)
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let nums = f[3..].iter().map(|x| x.parse().unwrap()).collect();
            (
                f[0].parse().unwrap(),
                f[1].parse().unwrap(),
                f[2].to_string(),
                nums,
            )
        })
        .collect()
}

fn le(values: &[f32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

/// A morph-weights channel that outlasts every transform channel still sets the end:
/// the sequence runs to the largest sampler input of the selected animations, and the
/// translation channel holds its last key after its own range.
#[test]
fn weights_keys_count_toward_the_end() {
    let t = tmp();
    let mut bin = Vec::new();
    bin.extend(le(&[0.0, 1.5])); // 0: weights times
    bin.extend(le(&[0.0, 1.0])); // 8: weights
    bin.extend(le(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0])); // 16: positions
    bin.extend(le(&[0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0])); // 52: target
    bin.extend(le(&[0.0, 0.5])); // 88: translation times
    bin.extend(le(&[0.0, 0.0, 0.0, 1.0, 2.0, 3.0])); // 96: translations
    std::fs::write(t.path().join("m.bin"), &bin).unwrap();
    let views: Vec<String> = [(0, 8), (8, 8), (16, 36), (52, 36), (88, 8), (96, 24)]
        .iter()
        .map(|(o, l)| format!(r#"{{"buffer":0,"byteOffset":{o},"byteLength":{l}}}"#))
        .collect();
    let gltf = format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],
        "nodes":[{{"mesh":0}}],
        "meshes":[{{"primitives":[{{"attributes":{{"POSITION":2}},"targets":[{{"POSITION":3}}]}}],"weights":[0]}}],
        "buffers":[{{"uri":"m.bin","byteLength":{}}}],
        "bufferViews":[{}],
        "accessors":[
          {{"bufferView":0,"componentType":5126,"count":2,"type":"SCALAR","min":[0],"max":[1.5]}},
          {{"bufferView":1,"componentType":5126,"count":2,"type":"SCALAR"}},
          {{"bufferView":2,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}},
          {{"bufferView":3,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,1],"max":[0,0,1]}},
          {{"bufferView":4,"componentType":5126,"count":2,"type":"SCALAR","min":[0],"max":[0.5]}},
          {{"bufferView":5,"componentType":5126,"count":2,"type":"VEC3"}}],
        "animations":[{{"samplers":[{{"input":0,"output":1}},{{"input":4,"output":5}}],
          "channels":[{{"sampler":0,"target":{{"node":0,"path":"weights"}}}},
                      {{"sampler":1,"target":{{"node":0,"path":"translation"}}}}]}}]}}"#,
        bin.len(),
        views.join(",")
    );
    let f = write(t.path(), "morph.gltf", &gltf);
    let r = rows(t.path(), &[f.to_str().unwrap()]);
    // N = floor(1.5 · 24 + 1e-9) + 1 frames, two rows each (the node, the camera).
    let n = (1.5f64 * 24.0 + 1e-9).floor() as u64 + 1;
    assert_eq!(r.len() as u64, 2 * n);
    let last = &r[r.len() - 2];
    assert_eq!((last.0, last.2.as_str()), (n - 1, "node0"));
    assert!((last.1 - 1.5).abs() < 1e-12, "last frame time {}", last.1);
    assert_eq!(last.3[..3], [1.0, 2.0, 3.0]);
}

/// The camera row is the eye: the camera node's world transform with its scale dropped, in
/// either space, even under a scaled and rotated parent; the node keeps its own row.
#[test]
fn the_camera_row_is_the_eye_without_scale() {
    let t = tmp();
    let (s, c) = (20f64.to_radians().sin(), 20f64.to_radians().cos());
    let n = 14f64.sqrt();
    let (s30, c30) = (15f64.to_radians().sin(), 15f64.to_radians().cos());
    let gltf = format!(
        r#"{{"asset":{{"version":"2.0"}},"scenes":[{{"nodes":[0]}}],
        "cameras":[{{"type":"perspective","perspective":{{"yfov":0.7,"znear":0.1}}}}],
        "nodes":[
          {{"name":"rig","translation":[1,0,0],"scale":[2,3,4],
            "rotation":[{},{},{},{c}],"children":[1]}},
          {{"name":"eye","camera":0,"translation":[0,0,5],"rotation":[0,{s30},0,{c30}]}}]}}"#,
        s / n,
        2.0 * s / n,
        3.0 * s / n
    );
    let f = write(t.path(), "cam.gltf", &gltf);
    let f = f.to_str().unwrap();
    let world = rows(t.path(), &[f]);
    let local = rows(t.path(), &["--space", "local", f]);
    let find = |r: &[(u64, f64, String, Vec<f64>)], name: &str| {
        r.iter().find(|x| x.2 == name).unwrap().3.clone()
    };
    let eye = find(&world, "eye");
    assert!(
        eye[7..].iter().any(|s| (s - 1.0).abs() > 0.1),
        "the node row keeps its scale"
    );
    for cam in [find(&world, "camera"), find(&local, "camera")] {
        assert_eq!(cam[7..], [1.0, 1.0, 1.0]);
        assert_eq!(cam[..3], eye[..3]);
        let dot: f64 = (3..7).map(|i| cam[i] * eye[i]).sum();
        assert!(dot.abs() > 1.0 - 1e-6, "camera {cam:?} eye node {eye:?}");
    }
    let m = rows(t.path(), &["--matrix", f]);
    let cam = find(&m, "camera");
    for col in 0..3 {
        let len: f64 = cam[4 * col..4 * col + 3]
            .iter()
            .map(|x| x * x)
            .sum::<f64>()
            .sqrt();
        assert!((len - 1.0).abs() < 1e-6, "column {col} of {cam:?}");
    }
    assert_eq!(cam[12..15], eye[..3]);
}

/// Bezier `in`/`out` controls apply to the scale channel too ("per channel", and scale is
/// interpolated like translation): the keyed scale follows the cubic Bernstein form
/// `(1−u)³c₀ + 3u(1−u)²d + 3u²(1−u)e + u³c₁`, times the static scale.
#[test]
fn bezier_controls_shape_the_scale_channel() {
    let t = tmp();
    let f = write(
        t.path(),
        "s.toml",
        r#"
[render]
fps = 4
[[object]]
name = "box"
mesh = "cube"
scale = [2, 1, 1]
interpolation = "bezier"
keys = [
  { t = 0.0, scale = 1, out = { scale = [5, 1, 1] } },
  { t = 1.0, scale = 3, in = { scale = [-1, 3, 3] } },
]
"#,
    );
    let r = rows(t.path(), &[f.to_str().unwrap()]);
    let boxes: Vec<_> = r.iter().filter(|x| x.2 == "box").collect();
    assert_eq!(boxes.len(), 5);
    for (k, row) in boxes.iter().enumerate() {
        let u = k as f64 / 4.0;
        let v = 1.0 - u;
        let bez = |c0: f64, d: f64, e: f64, c1: f64| {
            v * v * v * c0 + 3.0 * u * v * v * d + 3.0 * u * u * v * e + u * u * u * c1
        };
        let want = [2.0 * bez(1.0, 5.0, -1.0, 3.0), bez(1.0, 1.0, 3.0, 3.0)];
        for (got, want) in row.3[7..9].iter().zip(want) {
            assert!(
                (got - want).abs() < 1e-5,
                "frame {k}: {:?}, want {want}",
                &row.3[7..]
            );
        }
    }
    let bad = write(
        t.path(),
        "bad.toml",
        r#"
[[object]]
name = "box"
mesh = "cube"
interpolation = "bezier"
keys = [ { t = 0.0, translation = [0, 0, 0], out = { scale = 2 } }, { t = 1.0, scale = 3 } ]
"#,
    );
    let o = run(flipbook(t.path()).args(["poses", bad.to_str().unwrap()]));
    assert_status(&o, 2);
    let e = crate::util::stderr(&o);
    assert!(
        e.contains("bad.toml:6:") && e.contains("`out.scale`"),
        "{e}"
    );
}
