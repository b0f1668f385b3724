//! A scene's renderer: meshes built once, then any frame drawn on demand. This is the
//! vertex stage: poses → clip-space vertices, handed to the rasterizer.

use std::sync::Arc;

use glam::{DMat4, DVec3, DVec4, Vec3};

use super::RenderError;
use crate::anim::Rbt;
use crate::limits::check_size;
use crate::mesh::{patch_mesh, Mesh};
use crate::output::Image;
use crate::raster::overlay::{draw_path, PathDrawing};
use crate::raster::{
    rasterize, rasterize_with_depth, DrawList, Material, PunctualLight, SamplePattern, Shading,
    TextureRef, Triangle, Vertex, Viewport,
};
use crate::scene::{CameraProjection, MeshSpec, Scene};
use crate::texture::{srgb_to_linear, Texture, UvTransform};

/// Overrides of the scene's `[render]` table (command-line options).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RenderOptions {
    /// Samples per pixel (1–16).
    pub antialias: Option<u32>,
    /// Image size `(width, height)`.
    pub size: Option<(u32, u32)>,
    /// Draw the motion path of every object, not only those with `motion_path = true`.
    pub motion_paths: bool,
}

struct DrawObject {
    mesh: Arc<Mesh>,
    /// Index of the object's first material in `Renderer::materials` (one per palette
    /// entry, or one).
    material: u32,
    scale: DVec3,
}

/// Renders the frames of one scene. Built once (all meshes loaded and tessellated), then
/// [`Renderer::render_frame`] draws any frame; it is pure and can run on many threads.
pub struct Renderer {
    scene: Scene,
    viewport: Viewport,
    objects: Vec<DrawObject>,
    materials: Vec<Material>,
    lights: Vec<PunctualLight>,
    paths: Vec<PathDrawing>,
    /// The background in the shading's colour space.
    background: Vec3,
    /// Per glTF model of the scene, the material of each mesh's primitives.
    models: Vec<super::gltf_draw::ModelDraw>,
    /// The decoded textures: the TOML objects' (one per image file), then the glTF models'.
    textures: Arc<Vec<Texture>>,
    /// What the scene's glTF materials use that is not drawn, one line per file.
    warnings: Vec<String>,
}

impl Renderer {
    /// Checks the settings and builds every mesh (built-ins, OBJ files) of `scene`.
    pub fn new(scene: &Scene, opts: &RenderOptions) -> Result<Renderer, RenderError> {
        let (width, height) = opts
            .size
            .unwrap_or((scene.render.width, scene.render.height));
        check_size(width, height)?;
        let samples = opts.antialias.unwrap_or(scene.render.antialias);
        let pattern = SamplePattern::new(samples).ok_or(RenderError::Samples { samples })?;
        let cam = &scene.camera;
        let ortho = matches!(cam.projection, CameraProjection::Orthographic { .. });
        // Perspective: 0 < near < far, far possibly infinite; orthographic: 0 ≤ near < far < ∞.
        let near_ok = if ortho {
            cam.near >= 0.0
        } else {
            cam.near > 0.0
        };
        if !(near_ok && cam.far > cam.near && (cam.far.is_finite() || !ortho)) {
            return Err(RenderError::ClipDistances {
                near: cam.near,
                far: cam.far,
            });
        }
        if !(ortho || cam.fov_degrees > 0.0 && cam.fov_degrees < 180.0) {
            return Err(RenderError::FieldOfView {
                fov: cam.fov_degrees,
            });
        }
        let mut cache: Vec<(MeshSpec, Arc<Mesh>)> = Vec::new();
        let mut objects = Vec::with_capacity(scene.objects().len());
        let mut materials = Vec::new();
        // The objects' images, each once (objects naming one file share its decoded copy).
        let mut images: Vec<Arc<Texture>> = Vec::new();
        // `color = "srgb"`: the scene's colours are decoded for linear shading (and the
        // frame encoded); by default they are used as stored.
        let srgb = scene.render.srgb;
        let lin = |c: Vec3| {
            if srgb {
                Vec3::new(
                    srgb_to_linear(c.x),
                    srgb_to_linear(c.y),
                    srgb_to_linear(c.z),
                )
            } else {
                c
            }
        };
        for o in scene.objects() {
            let mesh = match cache.iter().find(|(s, _)| *s == o.mesh) {
                Some((_, m)) => m.clone(),
                None => {
                    let m = Arc::new(match &o.mesh {
                        MeshSpec::Builtin(b) => Mesh::builtin(*b),
                        MeshSpec::Patches {
                            patches,
                            subdivisions,
                        } => patch_mesh(patches, *subdivisions),
                        MeshSpec::Model(_) => Mesh::empty(false),
                        MeshSpec::Obj(path) => Mesh::load_obj(path).map_err(|source| {
                            let (line, column) = o.mesh_at.unwrap_or((1, 1));
                            RenderError::Mesh {
                                scene: scene.path.clone(),
                                line,
                                column,
                                object: o.name.clone(),
                                source,
                            }
                        })?,
                    });
                    cache.push((o.mesh.clone(), m.clone()));
                    m
                }
            };
            let material = materials.len() as u32;
            let mut base = Material::flat(lin(o.color), o.ks, o.shininess, o.unlit);
            if let Some(t) = &o.texture {
                if mesh.uvs.is_empty() {
                    // Only an OBJ file can get here: the scene loader refuses textures on
                    // patches and models, and every built-in shape has coordinates.
                    return Err(RenderError::NoTexCoords {
                        scene: scene.path.clone(),
                        line: t.at.0,
                        column: t.at.1,
                        object: o.name.clone(),
                        mesh: match &o.mesh {
                            MeshSpec::Obj(path) => format!("`{}`", path.display()),
                            _ => "of this kind".to_string(),
                        },
                    });
                }
                let index = match images.iter().position(|i| Arc::ptr_eq(i, &t.image)) {
                    Some(i) => i,
                    None => {
                        images.push(t.image.clone());
                        images.len() - 1
                    }
                };
                base.base_texture = Some(TextureRef {
                    texture: index as u32,
                    sampler: t.sampler,
                    transform: UvTransform::new([0.0, 0.0], 0.0, t.uv_scale),
                    tex_coord: 0,
                });
            }
            if mesh.palette.is_empty() {
                materials.push(base);
            } else {
                materials.extend(mesh.palette.iter().map(|&color| Material {
                    color: lin(color),
                    ..base
                }));
            }
            objects.push(DrawObject {
                mesh,
                material,
                scale: o.scale,
            });
        }
        let lights = scene
            .lights
            .iter()
            .map(|l| PunctualLight::directional(l.direction, lin(l.color)))
            .collect();
        let mut r = Renderer {
            scene: scene.clone(),
            viewport: Viewport {
                width,
                height,
                near: cam.near,
                far: cam.far,
                orthographic: ortho,
                pattern,
            },
            objects,
            materials,
            lights,
            paths: Vec::new(),
            background: lin(scene.render.background),
            models: Vec::new(),
            warnings: Vec::new(),
            textures: Default::default(),
        };
        let mut textures: Vec<Texture> = images.iter().map(|i| Texture::clone(i)).collect();
        r.models =
            super::gltf_draw::prepare(scene, &mut r.materials, &mut textures, &mut r.warnings)?;
        r.textures = Arc::new(textures);
        r.paths = super::paths::motion_paths(&r.scene, opts.motion_paths, |i| {
            scene.objects()[i].motion_handles
        });
        Ok(r)
    }

    /// What the scene's glTF materials use that is not drawn (normal or occlusion textures,
    /// say), one line per file that names it: for the caller to show (the library does not
    /// print). The scene's own warnings are in each model's [`crate::gltf::Model::warnings`].
    #[must_use]
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// Frames in the scene: `floor((end − start)·fps + 1e-9) + 1`.
    #[must_use]
    pub fn frame_count(&self) -> u64 {
        self.scene.frame_count()
    }

    /// Frame size in pixels.
    #[must_use]
    pub fn size(&self) -> (u32, u32) {
        (self.viewport.width, self.viewport.height)
    }

    /// Frames per second of the scene.
    #[must_use]
    pub fn fps(&self) -> f64 {
        self.scene.render.fps
    }

    /// The OpenGL-style perspective matrix at time `t`: the camera's vertical field of view
    /// at `t` (`fov` keys, or `fov_degrees`), aspect `width/height`.
    #[must_use]
    ///
    /// With an infinite far plane it is the limit of that matrix as far → ∞. Orthographic:
    /// `(x, y, z) ↦ (x / xmag, y / ymag, −z, 1)`, with `xmag = ymag · width/height` unless
    /// given; the eye distance `−z` goes to the clip `z` for the rasterizer's depth.
    pub fn projection(&self, t: f64) -> DMat4 {
        let aspect = f64::from(self.viewport.width) / f64::from(self.viewport.height);
        let fov = self.scene.camera.fov_at(t).to_radians();
        match self.scene.camera.projection {
            CameraProjection::Orthographic { xmag, ymag } => {
                let xmag = xmag.unwrap_or(ymag * aspect);
                DMat4::from_cols(
                    DVec4::new(1.0 / xmag, 0.0, 0.0, 0.0),
                    DVec4::new(0.0, 1.0 / ymag, 0.0, 0.0),
                    DVec4::new(0.0, 0.0, -1.0, 0.0),
                    DVec4::new(0.0, 0.0, 0.0, 1.0),
                )
            }
            CameraProjection::Perspective if !self.viewport.far.is_finite() => {
                let f = 1.0 / (fov / 2.0).tan();
                let n = self.viewport.near;
                DMat4::from_cols(
                    DVec4::new(f / aspect, 0.0, 0.0, 0.0),
                    DVec4::new(0.0, f, 0.0, 0.0),
                    DVec4::new(0.0, 0.0, -1.0, -1.0),
                    DVec4::new(0.0, 0.0, -2.0 * n, 0.0),
                )
            }
            CameraProjection::Perspective => {
                DMat4::perspective_rh_gl(fov, aspect, self.viewport.near, self.viewport.far)
            }
        }
    }

    /// Projection × view at time `t` (view = inverse of the eye's world RBT) and the eye.
    fn camera_at(&self, t: f64) -> (DMat4, DVec3) {
        let eye = self.scene.camera_pose(t);
        (self.projection(t) * eye.inverse().to_mat4(), eye.t)
    }

    /// The frame's draw list: every object's vertices in clip space (pre-transformed once
    /// per object), with world positions and normals for shading; and the glTF models'
    /// lights placed at `t` (see [`Renderer::lights_with`]).
    fn draw_list(
        &self,
        t: f64,
        poses: &[Rbt],
        view_proj: &DMat4,
    ) -> (DrawList, Vec<PunctualLight>) {
        let vcount: usize = self.objects.iter().map(|o| o.mesh.positions.len()).sum();
        let tcount: usize = self.objects.iter().map(|o| o.mesh.triangles.len()).sum();
        let mut draw = DrawList::reusing(
            vcount + vcount / 8,
            tcount,
            self.materials.clone(),
            self.textures.clone(),
        );
        for (i, (o, pose)) in self.objects.iter().zip(poses).enumerate() {
            // p ↦ t + r·(s ⊙ p); normals by the inverse transpose: r·(n / s), renormalised.
            let scale = o.scale * self.scene.objects()[i].animation.scale_at(t);
            let model = pose.to_mat4() * DMat4::from_scale(scale);
            let clip = *view_proj * model;
            let rot = pose.r.as_quat();
            let inv_s = (1.0 / scale).as_vec3();
            let base = draw.vertices.len() as u32;
            let m = &o.mesh;
            for (k, (p, n)) in m.positions.iter().zip(&m.normals).enumerate() {
                let p4 = DVec4::new(f64::from(p.x), f64::from(p.y), f64::from(p.z), 1.0);
                let mut v = Vertex::new(
                    clip * p4,
                    (model * p4).truncate().as_vec3(),
                    (rot * (*n * inv_s)).normalize_or_zero(),
                );
                if let Some(uv) = m.uvs.get(k) {
                    v.uv[0] = *uv;
                }
                draw.vertices.push(v);
            }
            let cull_back = m.closed;
            for (k, t) in m.triangles.iter().enumerate() {
                let part = m.tri_palette.get(k).copied().unwrap_or(0);
                draw.triangles.push(Triangle {
                    v: t.map(|i| i + base),
                    material: o.material + u32::from(part),
                    cull_back,
                });
            }
        }
        let mut file_lights = Vec::new();
        super::gltf_draw::append(
            &self.scene,
            &self.models,
            t,
            view_proj,
            &mut draw,
            &mut file_lights,
        );
        (draw, file_lights)
    }

    /// The frame's lights, given the glTF models' lights `file` (their light nodes placed by
    /// their world matrices at the frame, see [`crate::scene::ModelInstance::lights`]): they
    /// replace the default light, or are added after the scene's own `[[light]]`s; without
    /// any, the scene's lights.
    fn lights_with(&self, mut file: Vec<PunctualLight>) -> Vec<PunctualLight> {
        if file.is_empty() {
            return self.lights.clone();
        }
        if self.scene.default_light {
            return file;
        }
        let mut all = self.lights.clone();
        all.append(&mut file);
        all
    }

    /// Renders frame `k` (time `start + k/fps`). Pure: the same `k` gives the same image.
    #[must_use]
    pub fn render_frame(&self, k: u64) -> Image {
        let t = self.scene.frame_time(k);
        let mut poses = Vec::with_capacity(self.objects.len());
        if !self.objects.is_empty() {
            self.scene.world_poses(t, &mut poses);
        }
        let (view_proj, eye) = self.camera_at(t);
        let (mut draw, file_lights) = self.draw_list(t, &poses, &view_proj);
        let shading = Shading {
            eye: eye.as_vec3(),
            ambient: self.scene.render.ambient,
            lights: self.lights_with(file_lights),
            background: self.background,
            srgb: self.scene.render.srgb,
        };
        let img = if self.paths.is_empty() {
            rasterize(&mut draw, &self.viewport, &shading)
        } else {
            let (mut img, depth) = rasterize_with_depth(&mut draw, &self.viewport, &shading);
            for p in &self.paths {
                draw_path(&mut img, &depth, &view_proj, self.viewport.near, p);
            }
            img
        };
        draw.recycle();
        img
    }
}
