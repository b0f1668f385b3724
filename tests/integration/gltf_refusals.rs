//! glTF files refused, through the real binary.
//!
//! Every index of a file is checked before anything is drawn or printed: a valid file that
//! uses every kind of index (nodes, meshes, materials, textures, images, samplers, cameras,
//! skins, accessors, buffer views, buffers, `scene`, `scenes[].nodes`, animation samplers and
//! targets, `KHR_lights_punctual` lights), and each index field of it in turn set just past
//! the end of its array, to `-1` and to `0.5`. Container errors name the container, and no
//! message says the same thing twice (`assert_status` checks that for every refusal of the
//! suite).

use serde_json::{json, Value};

use crate::gltf_build::{mat4, GltfBuild};
use crate::util::{assert_status, flipbook, repo, run, stderr, tmp};

/// A small valid file: a skinned, morphed, textured triangle under a parent, a camera, a
/// light, two animations; two images (a file beside it and one in a buffer view).
fn valid_file() -> Value {
    let mut b = GltfBuild::default();
    let pos = b.f32s("VEC3", &[0., 0., 0., 1., 0., 0., 0., 1., 0.]);
    let normal = b.f32s("VEC3", &[0., 0., 1., 0., 0., 1., 0., 0., 1.]);
    let uv = b.f32s("VEC2", &[0., 0., 1., 0., 0., 1.]);
    let joints = b.u16s("VEC4", &[0, 1, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0]);
    let weights = b.f32s("VEC4", &[0.5, 0.5, 0., 0., 1., 0., 0., 0., 1., 0., 0., 0.]);
    let indices = b.u16s("SCALAR", &[0, 1, 2]);
    let target = b.sparse_f32s("VEC3", 3, &[(1, &[0., 0.5, 0.])]);
    let mut ibm = mat4(glam::Mat4::IDENTITY);
    ibm.extend(mat4(glam::Mat4::from_translation(glam::Vec3::X)));
    let ibm = b.f32s("MAT4", &ibm);
    let times = b.f32s("SCALAR", &[0., 1.]);
    let moves = b.f32s("VEC3", &[0., 0., 0., 0., 1., 0.]);
    let morph = b.f32s("SCALAR", &[0., 1.]);
    let png = std::fs::read(repo("scenes/assets/checker.png")).unwrap();
    let image_view = b.view(&png);
    let text = b.finish(json!({
        "scene": 0,
        "scenes": [{ "nodes": [0, 4] }],
        "nodes": [
            { "name": "rig", "children": [1, 2, 3] },
            { "name": "bone0" },
            { "name": "bone1", "translation": [1, 0, 0] },
            { "name": "body", "mesh": 0, "skin": 0,
              "extensions": { "KHR_lights_punctual": { "light": 0 } } },
            { "name": "eye", "camera": 0, "translation": [0, 0, 4] },
        ],
        "cameras": [{ "type": "perspective", "perspective": { "yfov": 0.8, "znear": 0.1 } }],
        "meshes": [{
            "primitives": [{
                "attributes": { "POSITION": pos, "NORMAL": normal, "TEXCOORD_0": uv,
                                "JOINTS_0": joints, "WEIGHTS_0": weights },
                "indices": indices, "material": 0, "targets": [{ "POSITION": target }],
            }],
            "weights": [0.0],
        }],
        "skins": [{ "inverseBindMatrices": ibm, "skeleton": 1, "joints": [1, 2] }],
        "materials": [{
            "pbrMetallicRoughness": {
                "baseColorTexture": { "index": 0 },
                "metallicRoughnessTexture": { "index": 1 },
            },
            "normalTexture": { "index": 1 },
            "occlusionTexture": { "index": 0 },
            "emissiveTexture": { "index": 1 },
            "emissiveFactor": [0.1, 0.1, 0.1],
            "extensions": { "KHR_materials_clearcoat": { "clearcoatTexture": { "index": 0 } } },
        }],
        "textures": [
            { "sampler": 0, "source": 0 },
            { "source": 1, "extensions": { "EXT_texture_webp": { "source": 1 } } },
        ],
        "images": [
            { "uri": "checker.png" },
            { "bufferView": image_view, "mimeType": "image/png" },
        ],
        "samplers": [{ "magFilter": 9728 }],
        "extensionsUsed": ["KHR_lights_punctual", "KHR_materials_clearcoat", "EXT_texture_webp"],
        "extensions": { "KHR_lights_punctual": { "lights": [{ "type": "point", "intensity": 2 }] } },
        "animations": [
            { "samplers": [{ "input": times, "output": moves }],
              "channels": [{ "sampler": 0, "target": { "node": 1, "path": "translation" } }] },
            { "samplers": [{ "input": times, "output": morph }, { "input": times, "output": moves }],
              "channels": [{ "sampler": 0, "target": { "node": 3, "path": "weights" } },
                           { "sampler": 1, "target": { "node": 4, "path": "translation" } }] },
        ],
    }));
    serde_json::from_str(&text).unwrap()
}

/// An index field found in the file: its JSON path, a pointer to it, and the array it indexes.
struct Field {
    path: String,
    pointer: String,
    array: String,
    count: usize,
}

/// Every index field of `root`, found by the glTF 2.0 schema's names: which member names hold
/// an index, and of which array (written here from the specification, not from flipbook).
fn index_fields(root: &Value) -> Vec<Field> {
    fn len(root: &Value, pointer: &str) -> usize {
        root.pointer(pointer)
            .and_then(Value::as_array)
            .map_or(0, Vec::len)
    }
    /// The array that member `key` indexes, by where it stands (`steps`: the names and
    /// indices from the root to it).
    fn target(steps: &[String], key: &str) -> Option<String> {
        let top = steps.first().map(String::as_str).unwrap_or("");
        let parent = steps.iter().rev().find(|s| s.parse::<usize>().is_err());
        let parent = parent.map(String::as_str).unwrap_or("");
        Some(match (top, parent, key) {
            ("", _, "scene") => "/scenes".into(),
            ("scenes", "nodes", _) | ("nodes", "children", _) | ("skins", "joints", _) => {
                "/nodes".into()
            }
            ("nodes", _, "camera") => "/cameras".into(),
            ("nodes", _, "mesh") => "/meshes".into(),
            ("nodes", _, "skin") => "/skins".into(),
            ("nodes", "KHR_lights_punctual", "light") => {
                "/extensions/KHR_lights_punctual/lights".into()
            }
            ("meshes", "attributes", _) | ("meshes", "targets", _) => "/accessors".into(),
            ("meshes", _, "indices") => "/accessors".into(),
            ("meshes", _, "material") => "/materials".into(),
            ("accessors", _, "bufferView") | ("images", _, "bufferView") => "/bufferViews".into(),
            ("bufferViews", _, "buffer") => "/buffers".into(),
            ("animations", "channels", "sampler") => format!("/animations/{}/samplers", steps[1]),
            ("animations", "target", "node") | ("skins", _, "skeleton") => "/nodes".into(),
            ("animations", "samplers", "input" | "output") => "/accessors".into(),
            ("skins", _, "inverseBindMatrices") => "/accessors".into(),
            ("materials", _, "index") => "/textures".into(),
            ("textures", _, "sampler") => "/samplers".into(),
            ("textures", _, "source") => "/images".into(),
            _ => return None,
        })
    }
    fn visit(root: &Value, v: &Value, steps: &mut Vec<String>, out: &mut Vec<Field>) {
        let child = |key: String, c: &Value, steps: &mut Vec<String>, out: &mut Vec<Field>| {
            if c.is_u64() {
                if let Some(array) = target(steps, &key) {
                    let mut path = String::new();
                    for s in steps.iter().chain([&key]) {
                        if s.parse::<usize>().is_ok() {
                            path.push_str(&format!("[{s}]"));
                        } else {
                            if !path.is_empty() {
                                path.push('.');
                            }
                            path.push_str(s);
                        }
                    }
                    let pointer: String = steps
                        .iter()
                        .chain([&key])
                        .map(|s| format!("/{s}"))
                        .collect();
                    out.push(Field {
                        path,
                        pointer,
                        count: len(root, &array),
                        array,
                    });
                }
            }
            steps.push(key);
            visit(root, c, steps, out);
            steps.pop();
        };
        match v {
            Value::Object(m) => {
                for (k, c) in m {
                    child(k.clone(), c, steps, out);
                }
            }
            Value::Array(a) => {
                for (i, c) in a.iter().enumerate() {
                    child(i.to_string(), c, steps, out);
                }
            }
            _ => {}
        }
    }
    let mut out = Vec::new();
    visit(root, root, &mut Vec::new(), &mut out);
    out
}

#[test]
fn every_index_set_past_its_end_negative_or_fractional_is_refused_with_its_path() {
    let t = tmp();
    std::fs::copy(
        repo("scenes/assets/checker.png"),
        t.path().join("checker.png"),
    )
    .unwrap();
    let valid = valid_file();
    let file = t.path().join("model.gltf");
    std::fs::write(&file, valid.to_string()).unwrap();
    let o = run(flipbook(t.path()).args(["poses", "model.gltf"]));
    assert_status(&o, 0);
    let o = run(flipbook(t.path()).args(["render", "model.gltf", "--size", "32x18", "-o", "ok"]));
    assert_status(&o, 0);

    let fields = index_fields(&valid);
    // Every kind of index is in the file.
    let arrays: std::collections::BTreeSet<&str> =
        fields.iter().map(|f| f.array.as_str()).collect();
    for a in [
        "/scenes",
        "/nodes",
        "/cameras",
        "/meshes",
        "/skins",
        "/materials",
        "/textures",
        "/images",
        "/samplers",
        "/accessors",
        "/bufferViews",
        "/buffers",
        "/animations/0/samplers",
        "/animations/1/samplers",
        "/extensions/KHR_lights_punctual/lights",
    ] {
        assert!(arrays.contains(a), "the file has no index into {a}");
    }
    assert!(fields.len() >= 45, "{} index fields", fields.len());
    eprintln!("walking {} index fields, 3 bad values each", fields.len());

    let out = t.path().join("out");
    for f in &fields {
        for (bad, what) in [
            (json!(f.count), "past the end"),
            (json!(-1), "-1"),
            (json!(0.5), "0.5"),
        ] {
            let mut doc = valid.clone();
            *doc.pointer_mut(&f.pointer).unwrap() = bad.clone();
            std::fs::write(&file, doc.to_string()).unwrap();
            // Rendering for one bad value, `poses` (which prints as it goes) for the others.
            let o = if what == "past the end" {
                run(flipbook(t.path())
                    .args(["render", "model.gltf", "--size", "32x18", "-o"])
                    .arg(&out))
            } else {
                run(flipbook(t.path()).args(["poses", "model.gltf"]))
            };
            assert_status(&o, 2);
            let e = stderr(&o);
            let want = format!("model.gltf: {}: {bad} ", f.path);
            assert!(
                e.contains(&want),
                "{} = {bad}: want `{want}` in: {e}",
                f.path
            );
            let entries = match f.count {
                1 => "1 entry".to_string(),
                n => format!("{n} entries"),
            };
            assert!(
                e.contains(&entries),
                "{} = {bad}: the count `{entries}` in: {e}",
                f.path
            );
            assert!(!out.exists(), "{}: nothing written", f.path);
            assert!(o.stdout.is_empty(), "{}: nothing printed", f.path);
        }
    }
}

/// The refusals a new user met: each names the file and the container, and says each thing
/// once (no message followed by its own source's copy of it).
#[test]
fn container_errors_name_the_container_and_say_each_thing_once() {
    let t = tmp();
    let dir = t.path();
    let minimal = r#"{"asset": {"version": "2.0"}, "nodes": [{"name": "a"}]}"#;
    let cases: [(&str, &[u8], &[&str]); 7] = [
        (
            "basisu.gltf",
            br#"{"asset": {"version": "2.0"}, "extensionsRequired": ["KHR_texture_basisu"]}"#,
            &[
                "required extension `KHR_texture_basisu` is not supported",
                "KHR_mesh_quantization",
            ],
        ),
        (
            "nouri.gltf",
            br#"{"asset": {"version": "2.0"}, "buffers": [{"byteLength": 4}]}"#,
            &["buffers[0]: has no uri"],
        ),
        (
            "syntax.gltf",
            b"{\"asset\": {\"version\": \"2.0\"},\n \"nodes\": [}",
            &["syntax.gltf: 2:12: invalid glTF JSON: expected value ("],
        ),
        (
            "json.glb",
            minimal.as_bytes(),
            &[
                "not a GLB file: its magic bytes are 7b 22 61 73",
                "name it .gltf",
            ],
        ),
        (
            "zip.glb",
            b"PK\x03\x04rest",
            &["not a GLB file: its magic bytes are 50 4b 03 04"],
        ),
        (
            "binary.gltf",
            b"\x89PNG\r\n",
            &["neither glTF JSON nor a GLB: the file starts with 89 50 4e 47"],
        ),
        (
            "chunk.glb",
            &glb_with_json(b"{\"asset\": 7}"),
            &["chunk.glb: 1:11: invalid glTF JSON in the GLB's JSON chunk: invalid type"],
        ),
    ];
    for (name, bytes, want) in cases {
        std::fs::write(dir.join(name), bytes).unwrap();
        let o = run(flipbook(dir).args(["poses", name]));
        assert_status(&o, 2);
        let e = stderr(&o);
        for w in want {
            assert!(e.contains(w), "{name}: want `{w}` in: {e}");
        }
        assert!(
            e.contains(&format!("{name}: ")),
            "{name}: the file is named: {e}"
        );
        assert_eq!(e.lines().count(), 1, "{name}: one line: {e}");
    }
    // Too many frames: the message names the file as well as --fps.
    let mut b = GltfBuild::default();
    let times = b.f32s("SCALAR", &[0.0, 2000.0]);
    let moves = b.f32s("VEC3", &[0., 0., 0., 0., 1., 0.]);
    let long = b.finish(json!({
        "nodes": [{ "name": "a" }],
        "animations": [{ "samplers": [{ "input": times, "output": moves }],
            "channels": [{ "sampler": 0, "target": { "node": 0, "path": "translation" } }] }],
    }));
    std::fs::write(dir.join("long.gltf"), long).unwrap();
    let o = run(flipbook(dir).args(["poses", "long.gltf", "--fps", "10000"]));
    assert_status(&o, 2);
    let e = stderr(&o);
    assert!(
        e.contains("long.gltf: --fps 10000: ") && e.contains("more than 10000000"),
        "{e}"
    );
}

/// A GLB with `json` as its JSON chunk and no BIN chunk.
fn glb_with_json(json: &[u8]) -> Vec<u8> {
    let mut chunk = json.to_vec();
    while !chunk.len().is_multiple_of(4) {
        chunk.push(b' ');
    }
    let mut out = b"glTF".to_vec();
    out.extend(2u32.to_le_bytes());
    out.extend(((12 + 8 + chunk.len()) as u32).to_le_bytes());
    out.extend((chunk.len() as u32).to_le_bytes());
    out.extend(0x4E4F_534Au32.to_le_bytes());
    out.extend(chunk);
    out
}
