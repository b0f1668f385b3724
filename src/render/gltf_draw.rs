//! The vertex stage for glTF nodes: world matrices (inherited scale, as glTF defines it),
//! normals by the inverse transpose, texture coordinates and vertex colours, and the file's
//! materials ([`MaterialTable`]: factors, textures, alpha modes, metallic-roughness mapped onto
//! Blinn-Phong).
//!
//! Opaque and alpha-tested primitives are drawn in node order; `BLEND` primitives are appended
//! after all of them, sorted back to front by the view depth of their bounding box's centre
//! (the rasterizer composites them in that order). `doubleSided = false` culls back faces; a
//! node with a negative determinant keeps its front faces.

use std::path::PathBuf;

use glam::{DMat3, DMat4, DVec3, DVec4, Vec2, Vec3, Vec4};

use super::RenderError;
use crate::gltf::{DeformScratch, MaterialError, MaterialSource, MaterialTable, RawImage, Space};
use crate::raster::{AlphaMode, DrawList, Material, PunctualLight, Triangle, Vertex};
use crate::scene::Scene;
use crate::texture::Texture;

/// How one primitive is drawn: its material index in the draw list, whether it culls back
/// faces, and whether it blends.
#[derive(Debug, Clone, Copy)]
struct PrimDraw {
    material: u32,
    cull_back: bool,
    blend: bool,
}

/// The materials of one glTF model: `prims[m][p]` for primitive `p` of mesh `m`.
pub struct ModelDraw {
    prims: Vec<Vec<PrimDraw>>,
}

/// The encoded bytes of image `i` of `doc`: its `uri`, or its `bufferView`.
fn image_bytes(
    doc: &crate::gltf::Document,
    i: usize,
    img: &RawImage,
) -> Result<Vec<u8>, MaterialError> {
    let data = |e: crate::gltf::GltfErrorKind| MaterialError::ImageData {
        index: i,
        source: Box::new(e),
    };
    match (&img.uri, img.buffer_view) {
        (Some(uri), _) => doc.read_uri(uri).map_err(data),
        (None, Some(v)) => doc.buffer_view_bytes(v).map(<[u8]>::to_vec).map_err(data),
        (None, None) => Err(MaterialError::Property {
            path: format!("images[{i}]"),
            message: "has neither a uri nor a bufferView".into(),
        }),
    }
}

/// Reads the materials (and decodes the textures) of every glTF model of `scene`, appending
/// them to `materials` and `textures`. Appends to `warnings` one line per model for what it
/// ignores (`FILE: ignored: …`).
pub fn prepare(
    scene: &Scene,
    materials: &mut Vec<Material>,
    textures: &mut Vec<Texture>,
    warnings: &mut Vec<String>,
) -> Result<Vec<ModelDraw>, RenderError> {
    let mut out = Vec::with_capacity(scene.models.len());
    for inst in &scene.models {
        let doc = &inst.model.document;
        let root = &doc.root;
        let src = MaterialSource {
            materials: &root.materials,
            textures: &root.textures,
            samplers: &root.samplers,
            images: &root.images,
        };
        let mut table =
            MaterialTable::read(src, |i, img| image_bytes(doc, i, img)).map_err(|source| {
                RenderError::Material {
                    path: PathBuf::from(&doc.path),
                    source,
                }
            })?;
        if !table.ignored.is_empty() {
            warnings.push(format!(
                "{}: ignored: {}",
                doc.path.display(),
                table.ignored.join(", ")
            ));
        }
        let tex_base = textures.len() as u32;
        textures.append(&mut table.textures);
        let prims = inst
            .model
            .meshes
            .iter()
            .map(|mesh| {
                mesh.primitives
                    .iter()
                    .map(|p| {
                        // An index past the file's materials reads as the default material.
                        let k = table
                            .material_index(p.material)
                            .or_else(|| table.material_index(None))
                            .unwrap_or(0) as usize;
                        let mut m = table.materials[k];
                        for t in [&mut m.base_texture, &mut m.emissive_texture]
                            .into_iter()
                            .flatten()
                        {
                            t.texture += tex_base;
                        }
                        m.vertex_color = p.colors.is_some();
                        materials.push(m);
                        PrimDraw {
                            material: (materials.len() - 1) as u32,
                            cull_back: !table.double_sided[k],
                            blend: m.alpha_mode == AlphaMode::Blend,
                        }
                    })
                    .collect()
            })
            .collect();
        out.push(ModelDraw { prims });
    }
    Ok(out)
}

std::thread_local! {
    /// One deformed copy of a mesh per thread, reused from frame to frame.
    static SCRATCH: std::cell::RefCell<DeformScratch> = std::cell::RefCell::default();
}

/// Appends every mesh node of every glTF model at time `t`: opaque primitives in node order,
/// then the blended ones back to front. A node that deforms its mesh (skin, morph targets) is
/// drawn from its deformed vertices of the frame: a skinned primitive is already in world
/// space (its node's matrix is not applied), a morphed one is placed by its node's world
/// matrix.
///
/// With the world matrices at hand, it also appends to `lights` the lights of the models
/// whose lights are used ([`ModelInstance::lights`]): every light node of the selected
/// scene, placed by its world matrix at `t` (so animated lights and lights under animated
/// nodes move). glTF light colours are linear and used as they are, like the file's
/// material factors.
///
/// [`ModelInstance::lights`]: crate::scene::ModelInstance::lights
pub fn append(
    scene: &Scene,
    models: &[ModelDraw],
    t: f64,
    view_proj: &DMat4,
    draw: &mut DrawList,
    lights: &mut Vec<PunctualLight>,
) {
    let mut world = Vec::new();
    let mut blended: Vec<(f64, Vec<Triangle>)> = Vec::new();
    for (mi, (inst, md)) in scene.models.iter().zip(models).enumerate() {
        let model = &inst.model;
        model.world_matrices(t, &scene.model_root(mi, t), &mut world);
        if inst.lights {
            model.lights_at(&world, lights);
        }
        for &node in &model.objects {
            let Some(mesh) = model.nodes[node].mesh else {
                continue;
            };
            let data = &model.meshes[mesh];
            if model.deformation.is_deformed(node) {
                SCRATCH.with_borrow_mut(|s| {
                    model
                        .deformation
                        .deform(node, data, t, &world, s, |p, space, pos, nrm| {
                            let w = match space {
                                Space::World => DMat4::IDENTITY,
                                Space::Object => world[node],
                            };
                            push_primitive(
                                draw,
                                &mut blended,
                                &w,
                                view_proj,
                                (pos, nrm),
                                &data.primitives[p],
                                md.prims[mesh][p],
                            );
                        });
                });
                continue;
            }
            for (p, prim) in data.primitives.iter().enumerate() {
                push_primitive(
                    draw,
                    &mut blended,
                    &world[node],
                    view_proj,
                    (&prim.positions, &prim.normals),
                    prim,
                    md.prims[mesh][p],
                );
            }
        }
    }
    // Farthest first; ties keep node order (a stable sort).
    blended.sort_by(|a, b| b.0.total_cmp(&a.0));
    for (_, tris) in blended {
        draw.triangles.extend(tris);
    }
}

/// The clip `w` (the distance in front of the eye along the view axis) of the centre of the
/// positions' bounding box.
fn view_depth(positions: &[Vec3], clip: &DMat4) -> f64 {
    let (lo, hi) = positions.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    let c: DVec3 = ((lo + hi) * 0.5).as_dvec3();
    (*clip * c.extend(1.0)).w
}

/// Appends one primitive: its vertices (`positions`, `normals`: the primitive's own, or its
/// deformed ones of the frame) placed by the world matrix `w`, normals by its inverse
/// transpose, with the primitive's texture coordinates and vertex colours; and its triangles
/// (winding reversed when `w` mirrors), to the draw list, or to `blended` for `BLEND`
/// materials (sorted back to front afterwards).
fn push_primitive(
    draw: &mut DrawList,
    blended: &mut Vec<(f64, Vec<Triangle>)>,
    w: &DMat4,
    view_proj: &DMat4,
    (positions, normals): (&[Vec3], &[Vec3]),
    prim: &crate::gltf::Primitive,
    pd: PrimDraw,
) {
    let clip = *view_proj * *w;
    let m3 = DMat3::from_mat4(*w);
    let mirrored = m3.determinant() < 0.0;
    let normal = m3.inverse().transpose().as_mat3();
    let base = draw.vertices.len() as u32;
    for (i, (pos, n)) in positions.iter().zip(normals).enumerate() {
        let p4 = DVec4::new(f64::from(pos.x), f64::from(pos.y), f64::from(pos.z), 1.0);
        let nn = normal * *n;
        let mut v = Vertex::new(
            clip * p4,
            (*w * p4).truncate().as_vec3(),
            if nn.is_finite() {
                nn.normalize_or_zero()
            } else {
                Vec3::ZERO
            },
        );
        for k in 0..2 {
            if let Some(uv) = prim.texcoords[k].as_ref().and_then(|t| t.get(i)) {
                v.uv[k] = Vec2::from(*uv);
            }
        }
        if let Some(c) = prim.colors.as_ref().and_then(|c| c.get(i)) {
            v.color = Vec4::from(*c);
        }
        draw.vertices.push(v);
    }
    let tris = prim.triangles.iter().map(|tri| Triangle {
        v: if mirrored {
            [tri[0], tri[2], tri[1]]
        } else {
            *tri
        }
        .map(|i| i + base),
        material: pd.material,
        cull_back: pd.cull_back,
    });
    if pd.blend {
        blended.push((view_depth(positions, &clip), tris.collect()));
    } else {
        draw.triangles.extend(tris);
    }
}
