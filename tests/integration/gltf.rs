//! glTF files through the real binary: every sample asset of `../shared/gltf-samples`
//! (skipped with a message when that folder is absent) rendered, posed against values
//! derived by hand from the files, and broken copies of them refused.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use crate::util::{assert_status, flipbook, run, stderr, stdout, tmp};

/// The shared sample assets, beside the checkout; `None` (with a message) when absent.
fn samples() -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/gltf-samples");
    if p.is_dir() {
        Some(p)
    } else {
        eprintln!(
            "skipped: {} is absent (the glTF sample assets)",
            p.display()
        );
        None
    }
}

/// Every `.gltf` and `.glb` of every sample, in every variant.
fn sample_files(root: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for asset in std::fs::read_dir(root).unwrap() {
        let asset = asset.unwrap().path();
        if !asset.is_dir() {
            continue;
        }
        for variant in std::fs::read_dir(&asset).unwrap() {
            let v = variant.unwrap().path();
            if !v.is_dir() || !v.file_name().unwrap().to_string_lossy().starts_with("glTF") {
                continue;
            }
            for f in std::fs::read_dir(&v).unwrap() {
                let f = f.unwrap().path();
                if f.extension().is_some_and(|e| e == "gltf" || e == "glb") {
                    out.push(f);
                }
            }
        }
    }
    out.sort();
    out
}

/// `poses` rows as (frame, object) → the ten numbers.
fn poses(dir: &Path, args: &[&str]) -> HashMap<(u64, String), Vec<f64>> {
    let o = run(flipbook(dir).arg("poses").args(args));
    assert_status(&o, 0);
    let text = stdout(&o);
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("frame,time,object,tx,ty,tz,qw,qx,qy,qz,sx,sy,sz")
    );
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let nums = f[3..].iter().map(|x| x.parse().unwrap()).collect();
            ((f[0].parse().unwrap(), f[2].to_string()), nums)
        })
        .collect()
}

#[track_caller]
fn near(got: f64, want: f64, what: &str) {
    assert!((got - want).abs() < 2e-6, "{what}: {got}, want {want}");
}

/// `[qw, qx, qy, qz]` equal up to sign.
#[track_caller]
fn same_rotation(row: &[f64], want: [f64; 4], what: &str) {
    let dot: f64 = (0..4).map(|i| row[3 + i] * want[i]).sum();
    assert!(
        dot.abs() > 1.0 - 1e-6,
        "{what}: {:?}, want ±{want:?}",
        &row[3..7]
    );
}

#[test]
fn every_sample_renders_and_poses_without_warnings() {
    let Some(root) = samples() else { return };
    let files = sample_files(&root);
    assert!(files.len() >= 20, "{files:?}");
    let t = tmp();
    for (i, f) in files.iter().enumerate() {
        let name = f.display().to_string();
        let o = run(flipbook(t.path()).arg("poses").arg(f));
        assert_status(&o, 0);
        let rows = stdout(&o).lines().count();
        assert!(rows >= 2, "{name}: {rows} rows");
        let err = stderr(&o);
        // Skins and morph targets are drawn, so no sample has anything ignored.
        assert_eq!(err.lines().count(), 0, "{name}: nothing is ignored: {err}");
        let out = t.path().join(format!("out{i}"));
        let o = run(flipbook(t.path())
            .args(["render", "--frames", "0", "--size", "160x90", "-q", "-o"])
            .arg(&out)
            .arg(f));
        assert_status(&o, 0);
        let png = out.join("frame_0000.png");
        let img = image::open(&png)
            .unwrap_or_else(|e| panic!("{name}: {e}"))
            .to_rgb8();
        // Something is drawn: not every pixel is the background.
        let bg = *img.get_pixel(0, 0);
        assert!(
            img.pixels().filter(|p| **p != bg).count() > 100,
            "{name}: nothing drawn"
        );
    }
}

#[test]
fn interpolation_test_poses_follow_appendix_c() {
    let Some(root) = samples() else { return };
    let t = tmp();
    for f in [
        "glTF-Binary/InterpolationTest.glb",
        "glTF/InterpolationTest.gltf",
    ] {
        let path = root.join("InterpolationTest").join(f);
        let p = poses(t.path(), &["--space", "local", path.to_str().unwrap()]);
        // 42 frames: the longest sampler ends at float32(41/24).
        assert!(p.contains_key(&(41, "Cube".into())) && !p.contains_key(&(42, "Cube".into())));
        let row = |k: u64, o: &str| p[&(k, o.to_string())].clone();
        // Scale keys at 1, 10, 21, 30, 40 (× 1/24 s): 1, 0.5, 1, 0.5, 1.
        // Frame 5: u = 4/9 into the first segment.
        let u: f64 = 4.0 / 9.0;
        near(row(5, "Cube")[7], 1.0, "STEP scale at frame 5");
        near(row(10, "Cube")[7], 0.5, "STEP scale at its key frame 10");
        near(row(0, "Cube")[7], 1.0, "STEP scale before its first key");
        near(row(5, "Cube.001")[7], 1.0 - 0.5 * u, "LINEAR scale");
        near(
            row(5, "Cube.002")[8],
            1.0 - 0.5 * (3.0 * u * u - 2.0 * u * u * u),
            "CUBICSPLINE scale, zero tangents",
        );
        near(row(41, "Cube.002")[7], 1.0, "after the last key");
        // Rotation keys at 0, 10, 21, 30, 41: 0°, 45°, 90°, 135°, 180° about −z.
        let about_minus_z = |deg: f64| {
            let h = deg.to_radians() / 2.0;
            [h.cos(), 0.0, 0.0, -h.sin()]
        };
        same_rotation(&row(15, "Cube.003"), about_minus_z(45.0), "STEP rotation");
        same_rotation(
            &row(41, "Cube.003"),
            about_minus_z(180.0),
            "STEP rotation on its last key frame",
        );
        same_rotation(
            &row(5, "Cube.005"),
            about_minus_z(22.5),
            "LINEAR rotation halfway",
        );
        same_rotation(
            &row(21, "Cube.004"),
            about_minus_z(90.0),
            "CUBICSPLINE rotation on a key",
        );
        // Translation: STEP keys at 0, 11, 20, 31, 41 with y = rest, 10, 6, 10, 6.
        near(
            row(11, "Cube.006")[1],
            10.0,
            "STEP translation on its key frame 11",
        );
        near(
            row(41, "Cube.006")[1],
            6.0,
            "STEP translation on its last key frame",
        );
        near(
            row(25, "Cube.009")[1],
            8.0,
            "LINEAR translation halfway from 6 to 10",
        );
        near(
            row(25, "Cube.008")[1],
            8.0,
            "CUBICSPLINE translation halfway (zero tangents)",
        );
    }
}

#[test]
fn hierarchies_cameras_and_scenes_of_the_samples() {
    let Some(root) = samples() else { return };
    let t = tmp();
    let s = |rel: &str| root.join(rel).to_str().unwrap().to_string();
    // BoxAnimated: node 0 translates to y = 2.52 at 1.25 s; node 2 (its grandchild) turns from
    // −1 to [1, 0, 0, 4.5e-11] over 1.25–2.5 s: a dot product of nearly zero, negative, so
    // halfway (t = 1.875 s, frame 45) it is +90° about x.
    for f in [
        "BoxAnimated/glTF/BoxAnimated.gltf",
        "BoxAnimated/glTF-Binary/BoxAnimated.glb",
        "BoxAnimated/glTF-Embedded/BoxAnimated.gltf",
    ] {
        let p = poses(t.path(), &[&s(f)]);
        assert!(
            p.contains_key(&(88, "node0".into())) && !p.contains_key(&(89, "node0".into())),
            "89 frames"
        );
        near(
            p[&(15, "node2".into())][1],
            1.26,
            "world y of the grandchild, inherited",
        );
        let h = std::f64::consts::FRAC_1_SQRT_2;
        same_rotation(
            &p[&(45, "node2".into())],
            [h, h, 0.0, 0.0],
            "slerp with dot ≈ 0",
        );
    }
    // AnimatedTriangle: quarter turns about z each 0.25 s (keys 0.707, not unit): frame 3
    // (0.125 s) is 45°.
    for f in [
        "AnimatedTriangle/glTF/AnimatedTriangle.gltf",
        "AnimatedTriangle/glTF-Embedded/AnimatedTriangle.gltf",
    ] {
        let p = poses(t.path(), &[&s(f)]);
        let h = 22.5f64.to_radians();
        same_rotation(
            &p[&(3, "node0".into())],
            [h.cos(), 0.0, 0.0, h.sin()],
            "45° about z",
        );
    }
    // Cameras: the camera row is the first camera node (node1), or the one asked for.
    let p = poses(t.path(), &[&s("Cameras/glTF/Cameras.gltf")]);
    assert_eq!(p[&(0, "camera".into())][..3], [0.5, 0.5, 3.0]);
    let p = poses(
        t.path(),
        &["--camera", "1", &s("Cameras/glTF/Cameras.gltf")],
    );
    assert_eq!(p[&(0, "camera".into())][..3], [0.5, 0.5, 3.0]);
    let o =
        run(flipbook(t.path()).args(["poses", "--camera", "7", &s("Cameras/glTF/Cameras.gltf")]));
    assert_status(&o, 2);
    assert!(stderr(&o).contains("--camera 7"), "{}", stderr(&o));
    // MultipleScenes: the file's `scene` is 1 (node1, the square); --gltf-scene 0 is node0.
    let names = |args: &[&str]| {
        let mut v: Vec<String> = poses(t.path(), args).into_keys().map(|(_, o)| o).collect();
        v.sort();
        v.dedup();
        v
    };
    assert_eq!(
        names(&[&s("MultipleScenes/glTF/MultipleScenes.gltf")]),
        ["camera", "node1"]
    );
    assert_eq!(
        names(&[
            "--gltf-scene",
            "0",
            &s("MultipleScenes/glTF/MultipleScenes.gltf")
        ]),
        ["camera", "node0"]
    );
    // RiggedSimple: `matrix` nodes decompose; Z_UP maps y to z (−90° about x).
    let p = poses(
        t.path(),
        &[
            "--space",
            "local",
            &s("RiggedSimple/glTF/RiggedSimple.gltf"),
        ],
    );
    let h = std::f64::consts::FRAC_1_SQRT_2;
    same_rotation(&p[&(0, "Z_UP".into())], [h, -h, 0.0, 0.0], "Z_UP matrix");
    assert_eq!(p[&(0, "Z_UP".into())][7..], [1.0, 1.0, 1.0]);
}

#[test]
fn matrix_output_is_column_major_with_the_translation_last() {
    let Some(root) = samples() else { return };
    let t = tmp();
    let f = root.join("Cameras/glTF/Cameras.gltf");
    let o = run(flipbook(t.path()).args(["poses", "--matrix"]).arg(&f));
    assert_status(&o, 0);
    let text = stdout(&o);
    assert!(text
        .starts_with("frame,time,object,m0,m1,m2,m3,m4,m5,m6,m7,m8,m9,m10,m11,m12,m13,m14,m15\n"));
    let cam = text.lines().find(|l| l.contains(",node1,")).unwrap();
    let m: Vec<f64> = cam.split(',').skip(3).map(|x| x.parse().unwrap()).collect();
    assert_eq!(
        m,
        [1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., 0.5, 0.5, 3., 1.]
    );
}

#[test]
fn broken_copies_of_a_sample_are_refused_with_exit_2_and_nothing_written() {
    let Some(root) = samples() else { return };
    let t = tmp();
    let src = root.join("BoxAnimated/glTF");
    let json = std::fs::read_to_string(src.join("BoxAnimated.gltf")).unwrap();
    std::fs::copy(
        src.join("BoxAnimated0.bin"),
        t.path().join("BoxAnimated0.bin"),
    )
    .unwrap();
    let out = t.path().join("out");
    let refuse = |name: &str, text: &[u8], want: &[&str]| {
        let f = t.path().join(name);
        std::fs::write(&f, text).unwrap();
        let o = run(flipbook(t.path()).arg("render").arg(&f).arg("-o").arg(&out));
        assert_status(&o, 2);
        let e = stderr(&o);
        for w in want {
            assert!(e.contains(w), "{name}: want `{w}` in: {e}");
        }
        assert!(e.contains(name), "{name}: the message names the file: {e}");
        assert!(!out.exists(), "{name}: nothing written");
    };
    refuse(
        "escape.gltf",
        json.replace("BoxAnimated0.bin", "../BoxAnimated0.bin")
            .as_bytes(),
        &["..", "URI"],
    );
    refuse(
        "web.gltf",
        json.replace("BoxAnimated0.bin", "https://example.com/a.bin")
            .as_bytes(),
        &["https", "URI"],
    );
    refuse(
        "syntax.gltf",
        json.replacen("\"nodes\"", "\"nodes\" \"", 1).as_bytes(),
        &["invalid glTF JSON"],
    );
    refuse(
        "basisu.gltf",
        json.replacen("{", "{\"extensionsRequired\": [\"KHR_texture_basisu\"],", 1)
            .as_bytes(),
        &["KHR_texture_basisu"],
    );
    // A GLB cut short: the chunk and the byte offset are named.
    let glb = std::fs::read(root.join("BoxAnimated/glTF-Binary/BoxAnimated.glb")).unwrap();
    let mut cut = glb[..glb.len() / 2].to_vec();
    let n = cut.len() as u32;
    cut[8..12].copy_from_slice(&n.to_le_bytes());
    refuse("cut.glb", &cut, &["GLB", "at byte"]);
    refuse("empty.glb", b"", &["empty"]);
}

/// `[[object]] model = …`: the file's roots hang from the object's world RBT and scale, its
/// nodes are named `OBJECT/NODE` and follow their object in `poses`.
#[test]
fn a_model_inside_a_toml_scene_hangs_from_its_object() {
    let t = tmp();
    let gltf = r#"{"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}],
        "nodes": [{"name": "wheel", "translation": [1, 0, 0], "scale": [2, 2, 2], "children": [1]},
                  {"name": "hub", "translation": [0, 1, 0]}]}"#;
    crate::util::write(t.path(), "models/t.gltf", gltf);
    let scene = "[[object]]\nname = 'truck'\nmodel = 'models/t.gltf'\nscale = 3\n\
        keys = [{ t = 0, translation = [10, 0, 0], rotation = { axis = [0, 1, 0], degrees = 90 } }]\n\
        [[object]]\nname = 'after'\n";
    crate::util::write(t.path(), "s.toml", scene);
    let o = run(flipbook(t.path()).args(["poses", "s.toml"]));
    assert_status(&o, 0);
    let text = stdout(&o);
    let names: Vec<&str> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(2).unwrap())
        .collect();
    assert_eq!(
        names,
        ["truck", "truck/wheel", "truck/hub", "after", "camera"]
    );
    let p = poses(t.path(), &["s.toml"]);
    // hub origin: T(10,0,0) R_y(90°) S(3) · T(1,0,0) S(2) · (0, 1, 0) = (10, 0, 0) + R_y(90°)(3, 6, 0).
    let hub = &p[&(0, "truck/hub".into())];
    for (got, want) in hub[..3].iter().zip([10.0, 6.0, -3.0]) {
        near(*got, want, "hub translation");
    }
    for s in &hub[7..] {
        near(*s, 6.0, "inherited scale 3 · 2");
    }
    // Refusals, located in the scene file.
    let bad = |text: &str, want: &str| {
        crate::util::write(t.path(), "bad.toml", text);
        let o = run(flipbook(t.path()).args(["poses", "bad.toml"]));
        assert_status(&o, 2);
        assert!(stderr(&o).contains(want), "{}", stderr(&o));
    };
    bad(
        "[[object]]\nname = 'a'\nmesh = 'cube'\nmodel = 'models/t.gltf'\n",
        "bad.toml:3:8",
    );
    bad(
        "[[object]]\nname = 'a'\nmodel = 'models/none.glb'\n",
        "bad.toml:3:9",
    );
    bad("[[object]]\nname = 'a'\nanimation = 'x'\n", "no `model`");
}

/// Golden frames of a few samples at 160×90 (first, middle, last frame): the automatic
/// camera, a glTF perspective and an orthographic camera, a hierarchy, a sparse accessor.
/// Bless with `FLIPBOOK_UPDATE=1 cargo test gltf_goldens` (that run fails), look at them.
#[test]
fn gltf_goldens() {
    use flipbook::{
        frame_file_name, GoldenCheck, RenderOptions, Renderer, Scene, SceneOptions, Selection,
        Tolerance,
    };
    let Some(root) = samples() else { return };
    let cases: [(&str, &str, Option<&str>); 5] = [
        (
            "interpolation-test",
            "InterpolationTest/glTF-Binary/InterpolationTest.glb",
            None,
        ),
        (
            "box-animated",
            "BoxAnimated/glTF-Binary/BoxAnimated.glb",
            None,
        ),
        ("cameras-perspective", "Cameras/glTF/Cameras.gltf", None),
        (
            "cameras-orthographic",
            "Cameras/glTF/Cameras.gltf",
            Some("1"),
        ),
        (
            "simple-sparse-accessor",
            "SimpleSparseAccessor/glTF/SimpleSparseAccessor.gltf",
            None,
        ),
    ];
    let check = GoldenCheck::new(Tolerance::default());
    let mut failed = Vec::new();
    for (name, rel, camera) in cases {
        let opts = SceneOptions {
            gltf: Selection {
                camera: camera.map(str::to_string),
                ..Selection::default()
            },
            fps: None,
        };
        let scene = Scene::load_with(&root.join(rel), &opts).unwrap_or_else(|e| panic!("{e}"));
        let r = Renderer::new(
            &scene,
            &RenderOptions {
                size: Some(crate::golden::SIZE),
                ..RenderOptions::default()
            },
        )
        .unwrap();
        for k in crate::golden::golden_frames(r.frame_count()) {
            let golden = crate::util::repo("golden/gltf")
                .join(name)
                .join(frame_file_name(k));
            let o = check
                .check(&r.render_frame(k), &golden)
                .unwrap_or_else(|e| panic!("{e}"));
            if !o.passed() {
                failed.push(o.describe());
            }
        }
    }
    assert!(
        failed.is_empty(),
        "glTF goldens differ:\n{}",
        failed.join("\n")
    );
}

/// The automatic camera by hand (README): a triangle that stays put and a copy of it that
/// sits on it for two frames, then moves 4 along x. The sphere is centred on the box of
/// every vertex of every frame, with the farthest vertex as radius.
#[test]
fn the_automatic_camera_bounds_every_vertex_of_every_frame() {
    use flipbook::{Scene, SceneOptions};
    let t = tmp();
    let mut b = crate::gltf_build::GltfBuild::default();
    let pos = b.f32s("VEC3", &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    let times = b.f32s("SCALAR", &[0.0, 1.0, 2.0]);
    let moves = b.f32s("VEC3", &[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 4.0, 0.0, 0.0]);
    let text = b.finish(serde_json::json!({
        "scenes": [{ "nodes": [0, 1] }],
        "nodes": [{ "mesh": 0 }, { "mesh": 0 }],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": pos } }] }],
        "animations": [{
            "channels": [{ "sampler": 0, "target": { "node": 1, "path": "translation" } }],
            "samplers": [{ "input": times, "output": moves }] }],
    }));
    let path = crate::util::write(t.path(), "two.gltf", &text);
    let opts = SceneOptions {
        fps: Some(1.0),
        ..SceneOptions::default()
    };
    let scene = Scene::load_with(&path, &opts).unwrap();
    assert_eq!(scene.frame_count(), 3);
    // Box x ∈ [0, 5], y ∈ [0, 1]: centre (2.5, 0.5, 0); farthest: (0, 0, 0), (5, 0, 0)
    // and (0, 1, 0), all at √6.5.
    let (c, r) = ([2.5, 0.5, 0.0], 6.5f64.sqrt());
    let alpha = (22.5f64.to_radians().tan() * 0.9).atan(); // 640 × 360: min(1, aspect) = 1
    let d = r / alpha.sin();
    let n = (1.0f64 + 0.36 + 2.56).sqrt();
    let dir = [1.0 / n, 0.6 / n, 1.6 / n];
    let cam = &scene.camera;
    let eye = cam.animation.pose_at(0.0).t;
    for (k, got) in [eye.x, eye.y, eye.z].into_iter().enumerate() {
        near(got, c[k] + dir[k] * d, "eye");
    }
    near(cam.fov_degrees, 45.0, "fov");
    near(cam.near, d - 1.01 * r, "near");
    near(cam.far, d + 1.01 * r, "far");
    // It does not move.
    let later = cam.animation.pose_at(2.0).t;
    near((later - eye).length(), 0.0, "eye at t = 2");
}
