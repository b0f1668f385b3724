//! A small glTF writer for tests: accessors over one buffer, embedded as a `data:` URI.

#![allow(dead_code)]

use base64::Engine as _;
use serde_json::{json, Value};

/// Accumulates buffer bytes and accessors; the test writes nodes, meshes and animations.
#[derive(Default)]
pub struct GltfBuild {
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

/// Components per element of an accessor type.
fn width(kind: &str) -> usize {
    match kind {
        "SCALAR" => 1,
        "VEC2" => 2,
        "VEC3" => 3,
        "VEC4" => 4,
        "MAT4" => 16,
        _ => panic!("accessor type {kind}"),
    }
}

impl GltfBuild {
    /// A buffer view over `bytes` (4-byte aligned); returns its index.
    pub fn view(&mut self, bytes: &[u8]) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        self.views
            .push(json!({ "buffer": 0, "byteOffset": self.bin.len(), "byteLength": bytes.len() }));
        self.bin.extend_from_slice(bytes);
        self.views.len() - 1
    }

    /// An accessor of any component type over `bytes` (`count` elements); returns its index.
    pub fn raw(
        &mut self,
        kind: &str,
        component: u32,
        normalized: bool,
        bytes: &[u8],
        count: usize,
    ) -> usize {
        let v = self.view(bytes);
        self.accessors.push(json!({
            "bufferView": v, "componentType": component, "normalized": normalized,
            "count": count, "type": kind,
        }));
        self.accessors.len() - 1
    }

    /// A FLOAT accessor (`data.len()` must be a multiple of the type's width).
    pub fn f32s(&mut self, kind: &str, data: &[f32]) -> usize {
        let bytes: Vec<u8> = data.iter().flat_map(|x| x.to_le_bytes()).collect();
        let count = data.len() / width(kind);
        let a = self.raw(kind, 5126, false, &bytes, count);
        if kind == "VEC3" {
            // POSITION accessors carry their bounds.
            let (mut lo, mut hi) = ([f32::MAX; 3], [f32::MIN; 3]);
            for c in data.chunks_exact(3) {
                for i in 0..3 {
                    lo[i] = lo[i].min(c[i]);
                    hi[i] = hi[i].max(c[i]);
                }
            }
            self.accessors[a]["min"] = json!(lo);
            self.accessors[a]["max"] = json!(hi);
        }
        a
    }

    /// An UNSIGNED_SHORT accessor.
    pub fn u16s(&mut self, kind: &str, data: &[u16]) -> usize {
        let bytes: Vec<u8> = data.iter().flat_map(|x| x.to_le_bytes()).collect();
        let count = data.len() / width(kind);
        self.raw(kind, 5123, false, &bytes, count)
    }

    /// A sparse FLOAT accessor of `count` zero elements with `(index, element)` replaced.
    pub fn sparse_f32s(&mut self, kind: &str, count: usize, values: &[(u16, &[f32])]) -> usize {
        let idx: Vec<u8> = values.iter().flat_map(|(i, _)| i.to_le_bytes()).collect();
        let val: Vec<u8> = values
            .iter()
            .flat_map(|(_, v)| v.iter().flat_map(|x| x.to_le_bytes()))
            .collect();
        let (iv, vv) = (self.view(&idx), self.view(&val));
        self.accessors.push(json!({
            "componentType": 5126, "count": count, "type": kind,
            "sparse": {
                "count": values.len(),
                "indices": { "bufferView": iv, "componentType": 5123 },
                "values": { "bufferView": vv },
            },
        }));
        self.accessors.len() - 1
    }

    /// The file: `root` (nodes, meshes, skins, animations, scenes…) with the buffer,
    /// views and accessors added, as `.gltf` JSON text.
    pub fn finish(&self, mut root: Value) -> String {
        let uri = format!(
            "data:application/octet-stream;base64,{}",
            base64::engine::general_purpose::STANDARD.encode(&self.bin)
        );
        root["asset"] = json!({ "version": "2.0" });
        root["buffers"] = json!([{ "byteLength": self.bin.len(), "uri": uri }]);
        root["bufferViews"] = Value::Array(self.views.clone());
        root["accessors"] = Value::Array(self.accessors.clone());
        serde_json::to_string_pretty(&root).expect("JSON")
    }
}

/// A column-major 4×4 matrix as glTF stores it.
pub fn mat4(m: glam::Mat4) -> Vec<f32> {
    m.to_cols_array().to_vec()
}
