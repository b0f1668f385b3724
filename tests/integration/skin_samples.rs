//! The Khronos skinning and morphing samples through the binary, when
//! `../shared/gltf-samples` is present beside the crate (skipped with a message otherwise):
//! the frames change exactly where the animation says they do.
//!
//! Every sequence is drawn from the automatic camera, which does not move, so two frames
//! that show the same pose are the same PNG bytes, and a frame whose pose differs differs.

use std::path::{Path, PathBuf};

use crate::util::{assert_status, flipbook, run, tmp};

fn sample(rel: &str) -> Option<PathBuf> {
    crate::util::gltf_sample(rel)
}

/// Renders every frame of `file` at 160×90 into `dir/name/`.
fn render(dir: &Path, file: &Path, name: &str) -> PathBuf {
    crate::util::render_small(dir, file, name, &[])
}

fn frame(dir: &Path, k: u64) -> Vec<u8> {
    std::fs::read(dir.join(format!("frame_{k:04}.png")))
        .unwrap_or_else(|e| panic!("frame {k}: {e}"))
}

#[track_caller]
fn same(dir: &Path, a: u64, b: u64) {
    assert!(
        frame(dir, a) == frame(dir, b),
        "frames {a} and {b} should show the same pose"
    );
}

#[track_caller]
fn differ(dir: &Path, a: u64, b: u64) {
    assert!(
        frame(dir, a) != frame(dir, b),
        "frames {a} and {b} should show different poses"
    );
}

#[test]
fn simple_skin_bends_and_holds_where_its_keys_do() {
    let Some(file) = sample("SimpleSkin/glTF/SimpleSkin.gltf") else {
        return;
    };
    let dir = tmp();
    let out = render(dir.path(), &file, "frames");
    // Rotation keys every 0.5 s (24 fps: every 12 frames): identity, 45°, 90°, 90°, 45°,
    // identity, identity, −45°, −90°, −90°, −45°, identity about z.
    for k in [60, 72, 132] {
        same(&out, 0, k);
    }
    same(&out, 24, 36);
    same(&out, 96, 108);
    for k in [6, 12, 24, 84, 96, 120] {
        differ(&out, 0, k);
    }
    differ(&out, 12, 24);
    differ(&out, 24, 96);
    // The embedded variant is the same file.
    if let Some(emb) = sample("SimpleSkin/glTF-Embedded/SimpleSkin.gltf") {
        let e = render(dir.path(), &emb, "embedded");
        for k in [0, 24, 96] {
            assert!(frame(&out, k) == frame(&e, k), "embedded frame {k}");
        }
    }
}

#[test]
fn rigged_simple_bends_and_returns() {
    let Some(file) = sample("RiggedSimple/glTF/RiggedSimple.gltf") else {
        return;
    };
    let dir = tmp();
    let out = render(dir.path(), &file, "frames");
    // 50 keys from t = 1/24 to 50/24: the bone's rotation grows from the identity and comes
    // back. Frame 0 is before the first key (clamped to it), frame 1 is the first key.
    same(&out, 0, 1);
    for k in [12, 25, 37] {
        differ(&out, 1, k);
    }
    differ(&out, 12, 25);
    for (variant, name) in [
        ("glTF-Binary/RiggedSimple.glb", "binary"),
        ("glTF-Embedded/RiggedSimple.gltf", "embedded"),
    ] {
        if let Some(f) = sample(&format!("RiggedSimple/{variant}")) {
            let v = render(dir.path(), &f, name);
            for k in [0, 25, 49] {
                assert!(frame(&out, k) == frame(&v, k), "{name} frame {k}");
            }
        }
    }
}

#[test]
fn animated_morph_cube_morphs_in_all_three_variants() {
    let Some(file) = sample("AnimatedMorphCube/glTF/AnimatedMorphCube.gltf") else {
        return;
    };
    let dir = tmp();
    let out = render(dir.path(), &file, "frames");
    // The weights start at (0, 0): the base cube; they move during the animation.
    for k in [25, 50, 75] {
        differ(&out, 0, k);
    }
    if let Some(glb) = sample("AnimatedMorphCube/glTF-Binary/AnimatedMorphCube.glb") {
        let b = render(dir.path(), &glb, "binary");
        for k in [0, 25, 50, 75, 100] {
            assert!(frame(&out, k) == frame(&b, k), "binary frame {k}");
        }
    }
    // Quantized: integer positions and displacements, normalized byte weights. The same
    // motion up to quantisation: `flipbook diff` finds the frames equal (antialiased edge
    // pixels aside).
    if let Some(q) = sample("AnimatedMorphCube/glTF-Quantized/AnimatedMorphCube.gltf") {
        let qd = render(dir.path(), &q, "quantized");
        let o = run(flipbook(dir.path()).arg("diff").arg(&out).arg(&qd).args([
            "-q",
            "--max-diff-pixels",
            "4",
        ]));
        assert_status(&o, 0);
        differ(&qd, 0, 50);
    }
}
