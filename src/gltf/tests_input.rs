//! Broken and hostile glTF files built here: each is refused with what is wrong.

use std::path::Path;

use serde_json::{json, Value};

use super::tests::{animated, model, Builder};
use super::*;

fn refused(root: &Value) -> String {
    match model(root) {
        Ok(_) => panic!("accepted: {root}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_files_are_refused_with_what_is_wrong() {
    // An accessor past its buffer view, before anything is allocated from its count.
    let mut b = Builder::default();
    let i = b.floats("SCALAR", &[0.0, 1.0]);
    b.accessors[i]["count"] = json!(4_000_000_000u64);
    let e = refused(&b.json(json!({"animations": [{"channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}], "samplers": [{"input": i, "output": i}]}], "nodes": [{}]})));
    assert!(
        e.contains("accessors[0]") && e.contains("reaches past"),
        "{e}"
    );
    // Times not increasing; count mismatch; CUBICSPLINE triplets; NaN values.
    let e = refused(&animated(
        "translation",
        "LINEAR",
        &[0.0, 1.0, 1.0],
        &[0.0; 9],
    ));
    assert!(e.contains("strictly increase"), "{e}");
    let e = refused(&animated("translation", "LINEAR", &[0.0, 1.0], &[0.0; 9]));
    assert!(e.contains("3 values for 2 key times"), "{e}");
    let e = refused(&animated(
        "translation",
        "CUBICSPLINE",
        &[0.0, 1.0],
        &[0.0; 9],
    ));
    assert!(e.contains("needs 6"), "{e}");
    let e = refused(&animated(
        "translation",
        "LINEAR",
        &[0.0, 1.0],
        &[0.0, f32::NAN, 0.0, 1.0, 1.0, 1.0],
    ));
    assert!(e.contains("not a finite"), "{e}");
    let e = refused(&animated(
        "translation",
        "LINEAR",
        &[0.0, f32::INFINITY],
        &[0.0; 6],
    ));
    assert!(e.contains("not a finite"), "{e}");
    // Unsupported required extension, named.
    let e = refused(
        &json!({"asset": {"version": "2.0"}, "extensionsRequired": ["KHR_texture_basisu"]}),
    );
    assert!(e.contains("KHR_texture_basisu"), "{e}");
    // URIs outside the directory.
    for uri in [
        "../secret.bin",
        "/etc/passwd",
        "http://example.com/a.bin",
        "https://x/y.bin",
        "a/../../b.bin",
        "file:///etc/passwd",
    ] {
        let e = refused(
            &json!({"asset": {"version": "2.0"}, "buffers": [{"uri": uri, "byteLength": 4}]}),
        );
        assert!(e.contains("URI"), "{uri}: {e}");
    }
    // Hierarchy: cycles and two parents.
    let e = refused(&json!({"asset": {"version": "2.0"},
        "nodes": [{"children": [1]}, {"children": [0, 2]}, {}]}));
    assert!(
        e.contains("nodes[0]: is its own ancestor") && e.contains("(children 0 → 1 → 0)"),
        "{e}"
    );
    let e = refused(
        &json!({"asset": {"version": "2.0"}, "nodes": [{"children": [2]}, {"children": [2]}, {}]}),
    );
    assert!(e.contains("nodes[1].children[0]"), "{e}");
    // Index out of range in a primitive.
    let mut b = Builder::default();
    let p = b.floats("VEC3", &[0.0; 9]);
    let ix = b.raw("SCALAR", 5121, false, 3, &[0, 1, 7]);
    let e = refused(&b.json(
        json!({"meshes": [{"primitives": [{"attributes": {"POSITION": p}, "indices": ix}]}]}),
    ));
    assert!(
        e.contains("accessors[1]") && e.contains("index 2 is 7"),
        "{e}"
    );
}

#[test]
fn json_errors_name_line_and_column_and_glb_errors_the_chunk_and_offset() {
    let e = Document::from_bytes(
        Path::new("a.gltf"),
        b"{\n  \"asset\": {\"version\": \"2.0\"},\n  \"nodes\": [}\n",
    )
    .unwrap_err();
    assert!(matches!(e, GltfErrorKind::Json { line: 3, .. }), "{e}");
    let e = Document::from_bytes(Path::new("a.gltf"), b"").unwrap_err();
    assert!(matches!(e, GltfErrorKind::Empty));
    let mut glb = b"glTF".to_vec();
    glb.extend(2u32.to_le_bytes());
    glb.extend(40u32.to_le_bytes());
    glb.extend(100u32.to_le_bytes());
    glb.extend(0x4E4F_534Au32.to_le_bytes());
    glb.resize(40, b' ');
    let e = Document::from_bytes(Path::new("a.glb"), &glb)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("chunk 0 (JSON) at byte 12") && e.contains("past the end"),
        "{e}"
    );
    // A well-formed GLB with a BIN chunk.
    let json = br#"{"asset":{"version":"2.0"},"buffers":[{"byteLength":4}]}"#;
    let mut j = json.to_vec();
    while !j.len().is_multiple_of(4) {
        j.push(b' ');
    }
    let mut glb = b"glTF".to_vec();
    glb.extend(2u32.to_le_bytes());
    glb.extend(((12 + 8 + j.len() + 8 + 4) as u32).to_le_bytes());
    glb.extend((j.len() as u32).to_le_bytes());
    glb.extend(0x4E4F_534Au32.to_le_bytes());
    glb.extend(&j);
    glb.extend(4u32.to_le_bytes());
    glb.extend(0x004E_4942u32.to_le_bytes());
    glb.extend([1, 2, 3, 4]);
    let d = Document::from_bytes(Path::new("a.glb"), &glb).unwrap();
    assert_eq!(d.buffers[0], vec![1, 2, 3, 4]);
    assert!(is_gltf(Path::new("scene.toml"), &glb));
    assert!(is_gltf(
        Path::new("x.txt"),
        br#" {"asset": {"version": "2.0"}}"#
    ));
    assert!(!is_gltf(Path::new("x.toml"), b"[render]\nwidth = 3\n"));
    assert!(is_gltf(Path::new("x.GLB"), b""));
}

/// The supported required extensions are listed once, in `SUPPORTED_REQUIRED`: the refusal
/// message prints that list, and the reference's glTF table (docs/reference.md) says the same.
#[test]
fn the_reference_lists_the_supported_required_extensions() {
    let reference = include_str!("../../docs/reference.md");
    let row = reference
        .lines()
        .find(|l| l.starts_with("| extensions | required: "))
        .expect("the reference's glTF table has an extensions row");
    let listed = row["| extensions | required: ".len()..]
        .split(" | ")
        .next()
        .unwrap_or("");
    let want: Vec<String> = super::file::SUPPORTED_REQUIRED
        .iter()
        .map(|e| format!("`{e}`"))
        .collect();
    assert_eq!(listed, want.join(", "), "docs/reference.md: {row}");
    let e = refused(&json!({"asset": {"version": "2.0"}, "extensionsRequired": ["EXT_x"]}));
    assert!(
        e.contains(&format!(
            "(supported: {})",
            super::file::SUPPORTED_REQUIRED.join(", ")
        )),
        "{e}"
    );
}
