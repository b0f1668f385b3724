//! The compressed variants of `../shared/gltf-samples/Compressed/` (written by
//! `gltf-transform`; skipped with a message when absent) against their uncompressed sources:
//! frames within a FLIP mean of 0.01, `poses` equal where the compression keeps the nodes,
//! skins and morphs still moving, and broken streams refused with exit 2.

use std::path::{Path, PathBuf};

use flipbook::{flip_ldr, read_png, DEFAULT_PPD};

use crate::util::{assert_status, flipbook, run, stderr, stdout, tmp};

fn sample(rel: &str) -> Option<PathBuf> {
    crate::util::gltf_sample(rel)
}

/// (compressed variant, its source, frames to compare).
const VARIANTS: &[(&str, &str, &str)] = &[
    (
        "BoxAnimated-meshopt.glb",
        "BoxAnimated/glTF-Binary/BoxAnimated.glb",
        "0,20,45,70",
    ),
    (
        "BoxAnimated-draco.glb",
        "BoxAnimated/glTF-Binary/BoxAnimated.glb",
        "0,20,45,70",
    ),
    (
        "RiggedSimple-meshopt.glb",
        "RiggedSimple/glTF-Binary/RiggedSimple.glb",
        "1,12,25,37",
    ),
    (
        "RiggedSimple-draco.glb",
        "RiggedSimple/glTF-Binary/RiggedSimple.glb",
        "1,12,25,37",
    ),
    (
        "AnimatedMorphCube-meshopt.glb",
        "AnimatedMorphCube/glTF-Binary/AnimatedMorphCube.glb",
        "0,25,50,75",
    ),
    (
        "AnimatedCube-webp.glb",
        "AnimatedCube/glTF/AnimatedCube.gltf",
        "0,10,20",
    ),
    (
        "VertexColorTest-optimized.glb",
        "VertexColorTest/glTF-Binary/VertexColorTest.glb",
        "0",
    ),
];

/// Renders `frames` of `file` at 160×90 into `dir/name/`.
fn render(dir: &Path, file: &Path, name: &str, frames: &str) -> PathBuf {
    crate::util::render_small(dir, file, name, &["--frames", frames])
}

fn frame(dir: &Path, k: &str) -> flipbook::Image {
    let k: u64 = k.parse().unwrap();
    read_png(&dir.join(format!("frame_{k:04}.png")))
        .unwrap_or_else(|e| panic!("{}: frame {k}: {e}", dir.display()))
        .image
}

#[test]
fn every_compressed_variant_renders_like_its_source() {
    let dir = tmp();
    for (i, &(variant, source, frames)) in VARIANTS.iter().enumerate() {
        let (Some(v), Some(s)) = (sample(&format!("Compressed/{variant}")), sample(source)) else {
            continue;
        };
        let got = render(dir.path(), &v, &format!("v{i}"), frames);
        let want = render(dir.path(), &s, &format!("s{i}"), frames);
        for k in frames.split(',') {
            let mean = flip_ldr(&frame(&want, k), &frame(&got, k), DEFAULT_PPD)
                .unwrap()
                .stats()
                .mean;
            assert!(
                mean < 0.01,
                "{variant} frame {k}: FLIP mean {mean} against {source}"
            );
        }
    }
}

#[test]
fn skins_and_morphs_of_compressed_variants_still_move() {
    let dir = tmp();
    for (i, (variant, a, b)) in [
        ("RiggedSimple-meshopt.glb", "1", "25"),
        ("RiggedSimple-draco.glb", "1", "25"),
        ("AnimatedMorphCube-meshopt.glb", "0", "50"),
    ]
    .into_iter()
    .enumerate()
    {
        let Some(v) = sample(&format!("Compressed/{variant}")) else {
            continue;
        };
        let out = render(dir.path(), &v, &format!("m{i}"), &format!("{a},{b}"));
        let mean = flip_ldr(&frame(&out, a), &frame(&out, b), DEFAULT_PPD)
            .unwrap()
            .stats()
            .mean;
        assert!(
            mean > 0.02,
            "{variant}: frames {a} and {b} are alike (FLIP {mean})"
        );
    }
}

fn poses_text(dir: &Path, file: &Path) -> String {
    let o = run(flipbook(dir).arg("poses").arg(file));
    assert_status(&o, 0);
    stdout(&o)
}

#[test]
fn draco_variants_keep_their_nodes_so_their_poses_are_the_sources() {
    let dir = tmp();
    for (variant, source) in [
        (
            "BoxAnimated-draco.glb",
            "BoxAnimated/glTF-Binary/BoxAnimated.glb",
        ),
        (
            "RiggedSimple-draco.glb",
            "RiggedSimple/glTF-Binary/RiggedSimple.glb",
        ),
    ] {
        let (Some(v), Some(s)) = (sample(&format!("Compressed/{variant}")), sample(source)) else {
            continue;
        };
        // Row by row: the same frames, objects and times. BoxAnimated's node values are the
        // source's to the digit; gltf-transform writes RiggedSimple's matrices as TRS, so its
        // values agree to rounding (1e-6, a quaternion up to its sign: q and −q are one
        // rotation). The automatic camera frames the meshes' bounds, which Draco's quantized
        // positions move by a fraction of a step: within 1e-4.
        let (got, want) = (poses_text(dir.path(), &v), poses_text(dir.path(), &s));
        assert!(got.lines().count() > 10, "{variant}: {got}");
        assert_eq!(got.lines().count(), want.lines().count(), "{variant}");
        let nums =
            |l: &str| -> Vec<f64> { l.split(',').skip(3).map(|x| x.parse().unwrap()).collect() };
        assert_eq!(
            got.lines().next(),
            want.lines().next(),
            "{variant}: the header"
        );
        for (g, w) in got.lines().zip(want.lines()).skip(1) {
            let key = |l: &str| l.split(',').take(3).collect::<Vec<_>>().join(",");
            assert_eq!(key(g), key(w), "{variant}");
            if variant.starts_with("BoxAnimated") && !g.contains(",camera,") {
                assert_eq!(g, w, "{variant}");
            }
            let tol = if g.contains(",camera,") { 1e-4 } else { 1e-6 };
            let (a, b) = (nums(g), nums(w));
            let close = |a: &[f64], b: &[f64], sign: f64| {
                a.iter()
                    .zip(b)
                    .all(|(x, y)| (x - sign * y).abs() <= tol * y.abs().max(1.0))
            };
            assert!(
                close(&a[..3], &b[..3], 1.0) && close(&a[7..], &b[7..], 1.0),
                "{variant}: {g} against {w}"
            );
            assert!(
                close(&a[3..7], &b[3..7], 1.0) || close(&a[3..7], &b[3..7], -1.0),
                "{variant}: {g} against {w}"
            );
        }
    }
}

/// A copy of GLB `src` in `dir` with `patch` applied to its JSON and BIN chunk.
fn patched(
    dir: &Path,
    src: &Path,
    patch: impl FnOnce(&serde_json::Value, &mut Vec<u8>),
) -> PathBuf {
    let b = std::fs::read(src).unwrap();
    let jl = u32::from_le_bytes(b[12..16].try_into().unwrap()) as usize;
    let json: serde_json::Value = serde_json::from_slice(&b[20..20 + jl]).unwrap();
    let bin_at = 20 + jl + 8;
    let mut bin = b[bin_at..].to_vec();
    patch(&json, &mut bin);
    let mut out = b[..bin_at].to_vec();
    out.extend_from_slice(&bin);
    let p = dir.join(src.file_name().unwrap());
    std::fs::write(&p, out).unwrap();
    p
}

/// Renders `file`, which must be refused with exit 2 naming it and `what`, writing nothing.
#[track_caller]
fn refused(dir: &Path, file: &Path, what: &[&str]) {
    let out = dir.join("out");
    let o = run(flipbook(dir)
        .arg("render")
        .arg(file)
        .arg("-o")
        .arg(&out)
        .arg("-q"));
    assert_status(&o, 2);
    let e = stderr(&o);
    let name = file.file_name().unwrap().to_string_lossy();
    assert!(e.contains(&*name), "the file is not named: {e}");
    for w in what {
        assert!(e.contains(w), "`{w}` is not in: {e}");
    }
    assert!(!e.contains("panicked"), "{e}");
    assert!(!out.exists(), "something was written");
}

#[test]
fn a_broken_meshopt_stream_is_refused_naming_its_buffer_view() {
    let Some(src) = sample("Compressed/BoxAnimated-meshopt.glb") else {
        return;
    };
    let dir = tmp();
    // bufferViews[3] is the TRIANGLES stream; its first byte is the 0xe1 header.
    let bad = patched(dir.path(), &src, |j, bin| {
        let ext = &j["bufferViews"][3]["extensions"]["EXT_meshopt_compression"];
        assert_eq!(ext["mode"], "TRIANGLES");
        bin[ext["byteOffset"].as_u64().unwrap() as usize] = 0x55;
    });
    refused(dir.path(), &bad, &["bufferViews[3]", "0x55", "TRIANGLES"]);
}

#[test]
fn a_broken_draco_stream_is_refused_naming_its_buffer_view() {
    let Some(src) = sample("Compressed/BoxAnimated-draco.glb") else {
        return;
    };
    let dir = tmp();
    // meshes[0]'s stream is bufferViews[1]; it starts with the magic `DRACO`.
    let bad = patched(dir.path(), &src, |j, bin| {
        let at = j["bufferViews"][1]["byteOffset"].as_u64().unwrap() as usize;
        assert_eq!(&bin[at..at + 5], b"DRACO");
        bin[at] = b'X';
    });
    refused(dir.path(), &bad, &["bufferViews[1]", "Draco"]);
}
