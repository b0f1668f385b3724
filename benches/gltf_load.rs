//! Load time of a 3 MB `.glb` with hundreds of nodes and tens of textures, built here:
//! 500 nodes in a tree (each node's parent is node `(i − 1)/3`, six levels), 100 of them
//! holding one of 6 meshes of 5 primitives (40 × 40 vertices each: POSITION, NORMAL,
//! TEXCOORD_0, 16-bit indices), 30 materials each with its own PNG texture (RGB noise,
//! 32² … 177², 3 KB … 94 KB), one 2-second animation (60 LINEAR rotations of 49 keys,
//! 20 CUBICSPLINE translations of 10 keys) and two point lights. No camera: the automatic
//! camera is part of loading the scene.
//!
//! - `model_load`: read the file, parse and check the JSON, decode and check every accessor,
//!   build nodes, channels and meshes (`gltf::Model::load`).
//! - `scene_load`: the same as a scene, plus the automatic camera (every vertex of every
//!   frame) (`Scene::load_with`).
//! - `scene_load_static_meshes`: the same file with the channels on leaf nodes without
//!   meshes, so no mesh moves (the automatic camera walks each mesh once).
//! - `renderer_new`: materials, texture decode (PNG → linear texels) and mipmaps
//!   (`Renderer::new`).
//! - `texture_decode`: the 30 PNGs decoded alone (`Texture::decode`).
//!
//! `cargo bench --bench gltf_load`. `GLTF_BENCH_GLB=FILE cargo bench --bench gltf_load`
//! also writes the file, for the whole-process figures (benches/README.md).

use std::hint::black_box;
use std::path::{Path, PathBuf};

use divan::Bencher;
use flipbook::{ColorSpace, RenderOptions, Renderer, Scene, SceneOptions, Selection, Texture};
use serde_json::{json, Value};

fn main() {
    if let Some(path) = std::env::var_os("GLTF_BENCH_GLB") {
        let bytes = glb(false);
        std::fs::write(&path, &bytes).expect("write the .glb");
        eprintln!(
            "wrote {} ({} bytes)",
            PathBuf::from(path).display(),
            bytes.len()
        );
    }
    divan::main();
}

const NODES: usize = 500;
const MESHES: usize = 6;
const PRIMS: usize = 5;
const GRID: usize = 40;
const TEXTURES: usize = MESHES * PRIMS;
const FRAMES: usize = 49;

/// xorshift64*: the same noise on every run.
struct Noise(u64);

impl Noise {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
}

/// PNG `k`: `32 + 5k` a side, RGB noise (it does not compress, so the sizes are real).
fn png(k: usize, noise: &mut Noise) -> Vec<u8> {
    let side = (32 + 5 * k) as u32;
    let data: Vec<u8> = (0..side * side * 3).map(|_| noise.next() as u8).collect();
    let mut out = Vec::new();
    let mut e = png::Encoder::new(&mut out, side, side);
    e.set_color(png::ColorType::Rgb);
    e.set_depth(png::BitDepth::Eight);
    let mut w = e.write_header().expect("PNG header");
    w.write_image_data(&data).expect("PNG data");
    w.finish().expect("PNG end");
    out
}

/// The buffer and its views and accessors.
#[derive(Default)]
struct Bin {
    bytes: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

impl Bin {
    fn view(&mut self, data: &[u8]) -> usize {
        while !self.bytes.len().is_multiple_of(4) {
            self.bytes.push(0);
        }
        self.views
            .push(json!({ "buffer": 0, "byteOffset": self.bytes.len(), "byteLength": data.len() }));
        self.bytes.extend_from_slice(data);
        self.views.len() - 1
    }

    fn f32s(&mut self, kind: &str, width: usize, data: &[f32]) -> usize {
        let bytes: Vec<u8> = data.iter().flat_map(|x| x.to_le_bytes()).collect();
        let v = self.view(&bytes);
        let mut a = json!({ "bufferView": v, "componentType": 5126,
            "count": data.len() / width, "type": kind });
        if kind == "VEC3" {
            let mut lo = [f32::MAX; 3];
            let mut hi = [f32::MIN; 3];
            for c in data.chunks_exact(3) {
                for i in 0..3 {
                    lo[i] = lo[i].min(c[i]);
                    hi[i] = hi[i].max(c[i]);
                }
            }
            a["min"] = json!(lo);
            a["max"] = json!(hi);
        }
        self.accessors.push(a);
        self.accessors.len() - 1
    }

    fn u16s(&mut self, data: &[u16]) -> usize {
        let bytes: Vec<u8> = data.iter().flat_map(|x| x.to_le_bytes()).collect();
        let v = self.view(&bytes);
        self.accessors
            .push(json!({ "bufferView": v, "componentType": 5123,
            "count": data.len(), "type": "SCALAR" }));
        self.accessors.len() - 1
    }
}

/// One primitive: a bumpy patch of a sphere of radius 1, `GRID × GRID` vertices.
fn patch(bin: &mut Bin, k: usize, material: usize) -> Value {
    let (mut pos, mut nrm, mut uv) = (Vec::new(), Vec::new(), Vec::new());
    let g = GRID as f32 - 1.0;
    for j in 0..GRID {
        for i in 0..GRID {
            let (u, v) = (i as f32 / g, j as f32 / g);
            let theta = (k as f32 + u) * std::f32::consts::TAU / TEXTURES as f32;
            let phi = 0.2 + 2.7 * v;
            let r = 1.0 + 0.05 * (7.0 * theta).sin() * (5.0 * phi).cos();
            let n = [phi.sin() * theta.cos(), phi.cos(), phi.sin() * theta.sin()];
            pos.extend(n.map(|c| c * r));
            nrm.extend(n);
            uv.extend([u, v]);
        }
    }
    let mut idx = Vec::new();
    for j in 0..GRID - 1 {
        for i in 0..GRID - 1 {
            let a = (j * GRID + i) as u16;
            let (b, c, d) = (a + 1, a + GRID as u16, a + GRID as u16 + 1);
            idx.extend([a, c, b, b, c, d]);
        }
    }
    json!({
        "attributes": {
            "POSITION": bin.f32s("VEC3", 3, &pos),
            "NORMAL": bin.f32s("VEC3", 3, &nrm),
            "TEXCOORD_0": bin.f32s("VEC2", 2, &uv),
        },
        "indices": bin.u16s(&idx),
        "material": material,
    })
}

/// The whole `.glb`: header, JSON chunk, BIN chunk. `static_meshes`: the same file with
/// the channels moved to leaf nodes without meshes, so that no mesh moves.
fn glb(static_meshes: bool) -> Vec<u8> {
    let mut bin = Bin::default();
    let mut noise = Noise(0x9e37_79b9_7f4a_7c15);
    let mut images = Vec::new();
    for k in 0..TEXTURES {
        let bytes = png(k, &mut noise);
        images.push(json!({ "bufferView": bin.view(&bytes), "mimeType": "image/png" }));
    }
    let materials: Vec<Value> = (0..TEXTURES)
        .map(|k| {
            json!({ "pbrMetallicRoughness": { "baseColorTexture": { "index": k },
                "metallicFactor": 0.1, "roughnessFactor": 0.6 } })
        })
        .collect();
    let textures: Vec<Value> = (0..TEXTURES)
        .map(|k| json!({ "source": k, "sampler": 0 }))
        .collect();
    let meshes: Vec<Value> = (0..MESHES)
        .map(|m| {
            let prims: Vec<Value> = (0..PRIMS)
                .map(|p| patch(&mut bin, m * PRIMS + p, m * PRIMS + p))
                .collect();
            json!({ "primitives": prims })
        })
        .collect();
    let mut nodes: Vec<Value> = (0..NODES)
        .map(|i| {
            let a = i as f32 * 2.399;
            let mut n = json!({
                "name": format!("n{i}"),
                "translation": [1.5 * a.cos(), 0.3 * (i % 7) as f32, 1.5 * a.sin()],
                "scale": [0.8, 0.8, 0.8],
            });
            if i % 5 == 0 {
                n["mesh"] = json!((i / 5) % MESHES);
            }
            n
        })
        .collect();
    for i in 1..NODES {
        let p = (i - 1) / 3;
        let children = nodes[p]
            .as_object_mut()
            .unwrap()
            .entry("children")
            .or_insert_with(|| json!([]));
        children.as_array_mut().unwrap().push(json!(i));
    }
    for (k, i) in [(0, 7), (1, 301)] {
        nodes[i]["extensions"] = json!({ "KHR_lights_punctual": { "light": k } });
    }
    // The animation: 2 s, 24 keys a second.
    let times: Vec<f32> = (0..FRAMES).map(|k| k as f32 / 24.0).collect();
    let t_in = bin.f32s("SCALAR", 1, &times);
    let (mut channels, mut samplers) = (Vec::new(), Vec::new());
    let targets: Vec<usize> = if static_meshes {
        (NODES / 3..NODES).filter(|i| i % 5 != 0).take(80).collect()
    } else {
        (0..60)
            .map(|c| 1 + c * 7)
            .chain((0..20).map(|c| 2 + c * 11))
            .collect()
    };
    for (c, &node) in targets[..60].iter().enumerate() {
        let q: Vec<f32> = (0..FRAMES)
            .flat_map(|k| {
                let h = (k as f32 * 0.1 + c as f32) * 0.5;
                [0.0, h.sin(), 0.0, h.cos()]
            })
            .collect();
        samplers.push(json!({ "input": t_in, "output": bin.f32s("VEC4", 4, &q) }));
        channels.push(json!({ "sampler": samplers.len() - 1,
            "target": { "node": node, "path": "rotation" } }));
    }
    let t10: Vec<f32> = (0..10).map(|k| k as f32 * 2.0 / 9.0).collect();
    let t10 = bin.f32s("SCALAR", 1, &t10);
    for (c, &node) in targets[60..].iter().enumerate() {
        // In-tangent, value, out-tangent per key.
        let v: Vec<f32> = (0..10)
            .flat_map(|k| {
                let y = (k as f32 + c as f32).sin() * 0.2;
                [0.0, 0.1, 0.0, 0.0, y, 0.0, 0.0, 0.1, 0.0]
            })
            .collect();
        samplers.push(json!({ "input": t10, "output": bin.f32s("VEC3", 3, &v),
            "interpolation": "CUBICSPLINE" }));
        channels.push(json!({ "sampler": samplers.len() - 1,
            "target": { "node": node, "path": "translation" } }));
    }
    let root = json!({
        "asset": { "version": "2.0", "generator": "flipbook benches/gltf_load.rs" },
        "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": { "KHR_lights_punctual": { "lights": [
            { "type": "point", "intensity": 20.0, "color": [1.0, 0.9, 0.8] },
            { "type": "point", "intensity": 10.0, "range": 20.0 },
        ] } },
        "scene": 0,
        "scenes": [{ "nodes": [0] }],
        "nodes": nodes,
        "meshes": meshes,
        "materials": materials,
        "textures": textures,
        "images": images,
        "samplers": [{ "magFilter": 9729, "minFilter": 9987 }],
        "animations": [{ "channels": channels, "samplers": samplers }],
        "buffers": [{ "byteLength": bin.bytes.len() }],
        "bufferViews": bin.views,
        "accessors": bin.accessors,
    });
    let mut json = serde_json::to_vec(&root).expect("JSON");
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    while !bin.bytes.len().is_multiple_of(4) {
        bin.bytes.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + bin.bytes.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(&(bin.bytes.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin.bytes);
    out
}

/// The file (`static_meshes`: its variant), written once per process into a temporary
/// directory.
fn file_of(static_meshes: bool) -> &'static Path {
    type Once = std::sync::OnceLock<(tempfile::TempDir, PathBuf)>;
    static FILES: [Once; 2] = [Once::new(), Once::new()];
    let (_, p) = FILES[usize::from(static_meshes)].get_or_init(|| {
        let dir = tempfile::tempdir().expect("temporary directory");
        let p = dir.path().join("load.glb");
        std::fs::write(&p, glb(static_meshes)).expect("write the .glb");
        (dir, p)
    });
    p
}

fn file() -> &'static Path {
    file_of(false)
}

#[divan::bench(sample_count = 10)]
fn model_load(b: Bencher) {
    let path = file();
    b.bench(|| flipbook::gltf::Model::load(black_box(path), &Selection::default()).unwrap());
}

#[divan::bench(sample_count = 10)]
fn scene_load(b: Bencher) {
    let path = file();
    b.bench(|| Scene::load_with(black_box(path), &SceneOptions::default()).unwrap());
}

/// The same with no mesh moving: the automatic camera walks the meshes at one frame.
#[divan::bench(sample_count = 10)]
fn scene_load_static_meshes(b: Bencher) {
    let path = file_of(true);
    b.bench(|| Scene::load_with(black_box(path), &SceneOptions::default()).unwrap());
}

#[divan::bench(sample_count = 10)]
fn renderer_new(b: Bencher) {
    let scene = Scene::load_with(file(), &SceneOptions::default()).unwrap();
    b.bench(|| Renderer::new(black_box(&scene), &RenderOptions::default()).unwrap());
}

#[divan::bench(sample_count = 10)]
fn texture_decode(b: Bencher) {
    let mut noise = Noise(0x9e37_79b9_7f4a_7c15);
    let pngs: Vec<Vec<u8>> = (0..TEXTURES).map(|k| png(k, &mut noise)).collect();
    b.bench(|| {
        for p in &pngs {
            black_box(Texture::decode(black_box(p), ColorSpace::Srgb).unwrap());
        }
    });
}
