//! The example scenes' skinned asset, `scenes/assets/bending-tube.gltf`, is generated here:
//! the test fails when the committed file differs from what this code writes
//! (`FLIPBOOK_UPDATE=1 cargo test tube` rewrites it, and still fails so that it is looked at).
//!
//! A capped tube along +y (height 2, radius 0.3) on a three-joint skin (`base` at y = 0,
//! `middle` at 0.7, `tip` at 1.4) that bends it one way at t = 1 s and the other way at 2 s, with a
//! morph target `bulge` that swells its middle, driven by a CUBICSPLINE `weights` channel.

use std::f32::consts::TAU;

use flipbook::gltf::{DeformScratch, Model, Selection};
use glam::{DMat4, Mat4, Quat, Vec3};
use serde_json::json;

use crate::gltf_build::{mat4, GltfBuild};
use crate::util::repo;

const SEGMENTS: usize = 16;
const RINGS: usize = 24;
const HEIGHT: f32 = 2.0;
const RADIUS: f32 = 0.3;
const PIVOTS: [f32; 3] = [0.0, 0.7, 1.4];
/// Half the height over which two bones blend around a pivot.
const BLEND: f32 = 0.3;

/// Joint weights `[w_base, w_middle, w_tip]` at height `y`: the bone that contains `y`,
/// blended smoothly with the next one within `BLEND` of their pivot.
fn weights_at(y: f32) -> [f32; 3] {
    let mut w = [0.0; 3];
    for k in 1..3 {
        let d = y - PIVOTS[k];
        if d.abs() < BLEND {
            let s = (d + BLEND) / (2.0 * BLEND);
            let s = s * s * (3.0 - 2.0 * s);
            w[k - 1] = 1.0 - s;
            w[k] = s;
            return w;
        }
    }
    let bone = PIVOTS.iter().rposition(|&p| y >= p).unwrap_or(0);
    w[bone] = 1.0;
    w
}

/// The asset's JSON text.
fn tube() -> String {
    let mut b = GltfBuild::default();
    let (mut pos, mut nrm, mut joints, mut weights, mut bulge) =
        (vec![], vec![], vec![], vec![], vec![]);
    let mut push = |p: Vec3, n: Vec3, d: Vec3| {
        let w = weights_at(p.y);
        pos.extend(p.to_array());
        nrm.extend(n.to_array());
        joints.extend([0u16, 1, 2, 0]);
        weights.extend([w[0], w[1], w[2], 0.0]);
        bulge.extend(d.to_array());
    };
    let mut idx: Vec<u16> = vec![];
    // The side: (RINGS + 1) rings of SEGMENTS + 1 vertices (the seam is duplicated).
    for r in 0..=RINGS {
        let y = HEIGHT * r as f32 / RINGS as f32;
        // The bulge: radial, a bell around y = 1.
        let bell = 0.12 * (-((y - 1.0) / 0.35).powi(2)).exp();
        for s in 0..=SEGMENTS {
            let a = TAU * s as f32 / SEGMENTS as f32;
            let n = Vec3::new(a.cos(), 0.0, -a.sin());
            push(Vec3::new(0.0, y, 0.0) + n * RADIUS, n, n * bell);
        }
    }
    let row = SEGMENTS as u16 + 1;
    for r in 0..RINGS as u16 {
        for s in 0..SEGMENTS as u16 {
            let (a, b2) = (r * row + s, (r + 1) * row + s);
            // Counter-clockwise seen from outside.
            idx.extend([a, a + 1, b2, b2, a + 1, b2 + 1]);
        }
    }
    // The caps: a centre and a ring each, facing −y and +y.
    for (c, (y, n)) in [(0.0, -Vec3::Y), (HEIGHT, Vec3::Y)].into_iter().enumerate() {
        let centre = ((RINGS + 1 + c) * (SEGMENTS + 1)) as u16;
        push(Vec3::new(0.0, y, 0.0), n, Vec3::ZERO);
        for s in 0..SEGMENTS {
            let a = TAU * s as f32 / SEGMENTS as f32;
            push(
                Vec3::new(a.cos() * RADIUS, y, -a.sin() * RADIUS),
                n,
                Vec3::ZERO,
            );
        }
        for s in 0..SEGMENTS as u16 {
            let (p, q) = (centre + 1 + s, centre + 1 + (s + 1) % SEGMENTS as u16);
            idx.extend(if n.y > 0.0 {
                [centre, p, q]
            } else {
                [centre, q, p]
            });
        }
    }
    let (pos, nrm) = (b.f32s("VEC3", &pos), b.f32s("VEC3", &nrm));
    let (joints, weights) = (b.u16s("VEC4", &joints), b.f32s("VEC4", &weights));
    let bulge = b.f32s("VEC3", &bulge);
    let indices = b.u16s("SCALAR", &idx);
    let ibm: Vec<f32> = PIVOTS
        .iter()
        .flat_map(|&y| mat4(Mat4::from_translation(Vec3::new(0.0, -y, 0.0))))
        .collect();
    let ibm = b.raw(
        "MAT4",
        5126,
        false,
        &ibm.iter()
            .flat_map(|x| x.to_le_bytes())
            .collect::<Vec<u8>>(),
        3,
    );
    // Bends about z: the middle joint 0 → 40° → −35°, the tip 0 → 50° → −45°, at t = 0, 1, 2.
    let times = b.f32s("SCALAR", &[0.0, 1.0, 2.0]);
    let rot = |deg: [f32; 3], b: &mut GltfBuild| {
        let q: Vec<f32> = deg
            .iter()
            .flat_map(|d| Quat::from_rotation_z(d.to_radians()).to_array())
            .collect();
        b.f32s("VEC4", &q)
    };
    let mid = rot([0.0, 40.0, -35.0], &mut b);
    let tip = rot([0.0, 50.0, -45.0], &mut b);
    // The bulge: CUBICSPLINE (in-tangent, value, out-tangent) 0 → 1 at t = 1 → 0, flat at
    // the keys.
    let wt = b.f32s("SCALAR", &[0.0, 1.0, 2.0]);
    let wv = b.f32s("SCALAR", &[0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0]);
    b.finish(json!({
        "asset": {},
        "scene": 0,
        "scenes": [{ "nodes": [0, 1] }],
        "nodes": [
            { "name": "tube", "mesh": 0, "skin": 0 },
            { "name": "base", "children": [2] },
            { "name": "middle", "translation": [0.0, PIVOTS[1], 0.0], "children": [3] },
            { "name": "tip", "translation": [0.0, PIVOTS[2] - PIVOTS[1], 0.0] },
        ],
        "meshes": [{
            "name": "tube",
            "primitives": [{
                "attributes": { "POSITION": pos, "NORMAL": nrm, "JOINTS_0": joints, "WEIGHTS_0": weights },
                "indices": indices,
                "material": 0,
                "targets": [{ "POSITION": bulge }],
            }],
            "weights": [0.0],
            "extras": { "targetNames": ["bulge"] },
        }],
        "materials": [{ "name": "clay", "pbrMetallicRoughness": { "baseColorFactor": [0.85, 0.45, 0.25, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.6 } }],
        "skins": [{ "joints": [1, 2, 3], "inverseBindMatrices": ibm, "skeleton": 1 }],
        "animations": [{
            "name": "bend",
            "samplers": [
                { "input": times, "output": mid },
                { "input": times, "output": tip },
                { "input": wt, "output": wv, "interpolation": "CUBICSPLINE" },
            ],
            "channels": [
                { "sampler": 0, "target": { "node": 2, "path": "rotation" } },
                { "sampler": 1, "target": { "node": 3, "path": "rotation" } },
                { "sampler": 2, "target": { "node": 0, "path": "weights" } },
            ],
        }],
    }))
}

#[test]
fn tube_asset_is_the_generated_one() {
    let path = repo("scenes/assets/bending-tube.gltf");
    let text = tube() + "\n";
    if std::env::var_os("FLIPBOOK_UPDATE").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, &text).unwrap();
        panic!(
            "{} rewritten: look at it (render the scene), then run again",
            path.display()
        );
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == text,
        "{} is not what tests/integration/tube.rs writes; FLIPBOOK_UPDATE=1 rewrites it",
        path.display()
    );
}

/// The tube bends and never tears or explodes: at every frame, every triangle edge keeps its
/// bind length within a factor 0.2–2 (the inside of a bend is squeezed, the outside stretched and swollen by the bulge), and the tip's top moves where its joints take it.
#[test]
fn tube_bends_without_tearing() {
    let model = Model::load(
        &repo("scenes/assets/bending-tube.gltf"),
        &Selection::default(),
    )
    .unwrap();
    let mesh = &model.meshes[0];
    let prim = &mesh.primitives[0];
    let edges: Vec<(u32, u32)> = prim
        .triangles
        .iter()
        .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
        .collect();
    let len = |p: &[Vec3], (a, b): (u32, u32)| p[a as usize].distance(p[b as usize]);
    let mut world = Vec::new();
    let mut s = DeformScratch::default();
    let top = (RINGS + 1) * (SEGMENTS + 1) + SEGMENTS + 1; // the top cap's centre
    let mut tip_x = Vec::new();
    for k in 0..=48 {
        let t = f64::from(k) / 24.0;
        model.world_matrices(t, &DMat4::IDENTITY, &mut world);
        let drawn = model
            .deformation
            .deform(0, mesh, t, &world, &mut s, |_, _, p, n| {
                for &e in &edges {
                    let r = len(p, e) / len(&prim.positions, e);
                    assert!(
                        (0.2..2.0).contains(&r),
                        "t {t}: edge {e:?} stretched by {r}"
                    );
                }
                assert!(
                    n.iter().all(|n| (n.length() - 1.0).abs() < 1e-4),
                    "t {t}: normals stay unit"
                );
                tip_x.push(p[top].x);
            });
        assert!(drawn);
    }
    // Straight at 0, bent towards −x (positive angles about z) at t = 1, towards +x at t = 2.
    assert!(tip_x[0].abs() < 1e-5, "{}", tip_x[0]);
    assert!(tip_x[24] < -0.5, "t = 1: {}", tip_x[24]);
    assert!(tip_x[48] > 0.5, "t = 2: {}", tip_x[48]);
}
