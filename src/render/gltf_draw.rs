//! The vertex stage for glTF nodes: world matrices (inherited scale, as glTF defines it),
//! normals by the inverse transpose, and one flat material per glTF material.
//!
//! Until the shading stage reads glTF materials, a primitive is drawn in its material's
//! `baseColorFactor` (linear, encoded to sRGB values for the no-gamma pipeline), lit by the
//! scene's Blinn-Phong (`KHR_materials_unlit`: unlit); `doubleSided = false` culls back
//! faces. Textures and `COLOR_0` are not drawn yet.

use glam::{DMat3, DMat4, DVec4, Vec3};
use serde_json::Value;

use crate::raster::{DrawList, Material, Triangle, Vertex};
use crate::scene::Scene;

/// The materials of one glTF model: `material[m][p]` for primitive `p` of mesh `m`, and
/// whether it culls back faces.
pub struct ModelDraw {
    material: Vec<Vec<(u32, bool)>>,
}

/// `c ↦ 12.92 c` below 0.0031308, else `1.055 c^(1/2.4) − 0.055`.
fn srgb(c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

fn flat_material(v: Option<&Value>) -> (Material, bool) {
    let factor = v
        .and_then(|m| m.pointer("/pbrMetallicRoughness/baseColorFactor"))
        .and_then(Value::as_array)
        .map(|a| {
            let c = |i: usize| a.get(i).and_then(Value::as_f64).unwrap_or(1.0) as f32;
            Vec3::new(c(0), c(1), c(2))
        })
        .unwrap_or(Vec3::ONE);
    let unlit = v
        .and_then(|m| m.pointer("/extensions/KHR_materials_unlit"))
        .is_some();
    let double = v
        .and_then(|m| m.get("doubleSided"))
        .and_then(Value::as_bool)
        .unwrap_or(false);
    (
        Material {
            color: Vec3::new(srgb(factor.x), srgb(factor.y), srgb(factor.z)),
            ks: 0.25,
            shininess: 32.0,
            unlit,
        },
        !double,
    )
}

/// Appends the materials of every glTF model of `scene` to `materials`.
pub fn prepare(scene: &Scene, materials: &mut Vec<Material>) -> Vec<ModelDraw> {
    scene
        .models
        .iter()
        .map(|inst| {
            let json = &inst.model.document.root.materials;
            let first = materials.len() as u32;
            let mut cull = Vec::with_capacity(json.len() + 1);
            for m in json.iter().map(Some).chain([None]) {
                let (mat, c) = flat_material(m);
                materials.push(mat);
                cull.push(c);
            }
            let default = json.len();
            let material = inst
                .model
                .meshes
                .iter()
                .map(|mesh| {
                    mesh.primitives
                        .iter()
                        .map(|p| {
                            let k = p.material.filter(|&k| k < json.len()).unwrap_or(default);
                            (first + k as u32, cull[k])
                        })
                        .collect()
                })
                .collect();
            ModelDraw { material }
        })
        .collect()
}

/// Appends every mesh node of every glTF model at time `t`.
pub fn append(scene: &Scene, models: &[ModelDraw], t: f64, view_proj: &DMat4, draw: &mut DrawList) {
    let mut world = Vec::new();
    for (mi, (inst, md)) in scene.models.iter().zip(models).enumerate() {
        let model = &inst.model;
        model.world_matrices(t, &scene.model_root(mi, t), &mut world);
        for &node in &model.objects {
            let Some(mesh) = model.nodes[node].mesh else {
                continue;
            };
            let w = world[node];
            let clip = *view_proj * w;
            let m3 = DMat3::from_mat4(w);
            let mirrored = m3.determinant() < 0.0;
            let normal = m3.inverse().transpose().as_mat3();
            for (p, prim) in model.meshes[mesh].primitives.iter().enumerate() {
                let (material, cull_back) = md.material[mesh][p];
                let base = draw.vertices.len() as u32;
                for (pos, n) in prim.positions.iter().zip(&prim.normals) {
                    let p4 = DVec4::new(f64::from(pos.x), f64::from(pos.y), f64::from(pos.z), 1.0);
                    let nn = normal * *n;
                    draw.vertices.push(Vertex {
                        clip: clip * p4,
                        world: (w * p4).truncate().as_vec3(),
                        normal: if nn.is_finite() {
                            nn.normalize_or_zero()
                        } else {
                            Vec3::ZERO
                        },
                    });
                }
                for tri in &prim.triangles {
                    let v = if mirrored {
                        [tri[0], tri[2], tri[1]]
                    } else {
                        *tri
                    };
                    draw.triangles.push(Triangle {
                        v: v.map(|i| i + base),
                        material,
                        cull_back,
                    });
                }
            }
        }
    }
}
