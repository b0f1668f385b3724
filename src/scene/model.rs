//! The validated scene model: everything the renderer needs, already checked.
//!
//! OWNER: issue 2. The renderer (issue 3) reads these types; add fields as features need them.

use std::path::PathBuf;

use glam::{DVec3, Vec3};

use crate::anim::{Animation, Rbt};

/// A colour with components in `[0, 1]` (8-bit sRGB values divided by 255; no gamma).
pub type Color = Vec3;

/// A loaded, validated scene.
#[derive(Debug, Clone)]
pub struct Scene {
    /// The scene file (mesh paths are relative to its directory).
    pub path: PathBuf,
    pub render: RenderSettings,
    pub camera: Camera,
    /// In file order. Parents come from `Object::parent`.
    pub objects: Vec<Object>,
    /// Directional lights; the default is one white light along `normalize(−0.5, −1, −0.3)`.
    pub lights: Vec<Light>,
    /// Object indices with every parent before its children (set by the loader).
    pub(crate) order: Vec<usize>,
    /// glTF scenes placed in this scene: a glTF file itself (no parent), or `model =`.
    pub models: Vec<ModelInstance>,
}

/// A glTF file's selected scene inside a flipbook scene.
#[derive(Debug, Clone)]
pub struct ModelInstance {
    pub model: std::sync::Arc<crate::gltf::Model>,
    /// The TOML object whose world transform (RBT and scale) the file's roots hang from.
    pub parent: Option<usize>,
    /// Object names are `prefix` + the node's name (`"truck/"` inside a TOML scene).
    pub prefix: String,
}

/// How the camera projects.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum CameraProjection {
    /// Vertical field of view `fov_degrees`, aspect `width/height`.
    #[default]
    Perspective,
    /// Half-height `ymag` of the view volume; half-width `xmag`, or `ymag · width/height`.
    Orthographic { xmag: Option<f64>, ymag: f64 },
}

/// `[render]`.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderSettings {
    pub width: u32,
    pub height: u32,
    pub fps: f64,
    /// Seconds: frame `k` shows `start + k / fps`.
    pub start: f64,
    pub end: f64,
    pub background: Color,
    /// Samples per pixel; 1 = one sample at the pixel centre.
    pub antialias: u32,
    /// Ambient factor: `albedo · ambient` (default 0.15).
    pub ambient: f32,
}

/// `[camera]`: the eye's RBT looks along its local −z, local +y up.
#[derive(Debug, Clone)]
pub struct Camera {
    pub fov_degrees: f64,
    pub near: f64,
    /// May be infinite (a glTF perspective camera without `zfar`).
    pub far: f64,
    pub animation: Animation,
    pub projection: CameraProjection,
    /// A glTF camera node `(models index, node index)`: the eye is that node's world
    /// transform (its scale dropped) instead of `animation`.
    pub node: Option<(usize, usize)>,
}

/// `[[object]]`.
#[derive(Debug, Clone)]
pub struct Object {
    pub name: String,
    pub mesh: MeshSpec,
    pub color: Color,
    /// Static scale, applied before the pose; never interpolated or inherited.
    pub scale: DVec3,
    pub unlit: bool,
    /// Index into `Scene::objects` of the parent; parents are acyclic.
    pub parent: Option<usize>,
    /// Blinn-Phong specular factor (default 0.5) and exponent (default 32).
    pub ks: f32,
    pub shininess: f32,
    /// Draw the path that the object's origin traces (issue 3, "motion paths").
    pub motion_path: bool,
    pub animation: Animation,
}

/// Which mesh an object draws.
#[derive(Debug, Clone, PartialEq)]
pub enum MeshSpec {
    /// A built-in mesh centred on the origin.
    Builtin(BuiltinMesh),
    /// A Wavefront OBJ file, already resolved against the scene's directory.
    Obj(PathBuf),
    /// No mesh of its own: the object places a glTF file's scene (`model =`), whose nodes
    /// are drawn from [`Scene::models`].
    Model(PathBuf),
}

/// Built-in meshes and their tessellation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BuiltinMesh {
    /// Side 1, flat faces.
    Cube,
    /// Radius 0.5, UV sphere (W1 uses 32 segments × 16 rings), smooth normals.
    Sphere { segments: u32, rings: u32 },
    /// 1 × 1 in the xz plane, normal +y.
    Plane,
    /// Radius 0.5, height 1 along y.
    Cylinder { segments: u32 },
    /// Base radius 0.5 at y = −0.5, apex at y = +0.5.
    Cone { segments: u32 },
    /// In the xz plane: ring radius `major`, tube radius `minor`.
    Torus {
        major: f32,
        minor: f32,
        segments: u32,
        rings: u32,
    },
    /// Three arrows along +x (red), +y (green), +z (blue), length 1.
    Axes,
}

/// `[[light]]`: a directional light.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Light {
    /// The direction the light travels (normalised); `L = −direction`.
    pub direction: Vec3,
    /// Colour × intensity.
    pub color: Color,
}

impl Scene {
    /// `N = floor((end − start)·fps + 1e-9) + 1`.
    #[must_use]
    pub fn frame_count(&self) -> u64 {
        ((self.render.end - self.render.start) * self.render.fps + 1e-9).floor() as u64 + 1
    }

    /// The time frame `k` shows: `start + k / fps`, computed directly in f64.
    #[must_use]
    pub fn frame_time(&self, k: u64) -> f64 {
        self.render.start + k as f64 / self.render.fps
    }

    /// World RBTs of every object at time `t`, in file order, into `out` (cleared first).
    /// Parents are resolved in order, each once: `world_i = world_{parent(i)} ∘ local_i`.
    pub fn world_poses(&self, t: f64, out: &mut Vec<Rbt>) {
        out.clear();
        out.resize(self.objects.len(), Rbt::IDENTITY);
        for &i in &self.order {
            let o = &self.objects[i];
            let local = o.animation.pose_at(t);
            out[i] = match o.parent {
                Some(p) => out[p].compose(&local),
                None => local,
            };
        }
    }

    /// Local (parent-relative) RBTs of every object at time `t`, in file order, into `out`
    /// (cleared first).
    pub fn local_poses(&self, t: f64, out: &mut Vec<Rbt>) {
        out.clear();
        out.extend(self.objects.iter().map(|o| o.animation.pose_at(t)));
    }

    /// The camera's (eye's) world RBT at time `t`.
    #[must_use]
    pub fn camera_pose(&self, t: f64) -> Rbt {
        match self.camera.node {
            Some((m, node)) => {
                let w = self.model_world(m, t, node);
                let d = crate::gltf::decompose(&w);
                Rbt::new(d.t, d.r)
            }
            None => self.camera.animation.pose_at(t),
        }
    }

    /// An object's scale at time `t`: its static scale times its keyed scale.
    #[must_use]
    pub fn object_scale(&self, i: usize, t: f64) -> DVec3 {
        let o = &self.objects[i];
        o.scale * o.animation.scale_at(t)
    }

    /// The matrix that glTF model `m`'s roots hang from at `t`: the parent object's world
    /// RBT times its scale, or the identity.
    #[must_use]
    pub fn model_root(&self, m: usize, t: f64) -> glam::DMat4 {
        match self.models[m].parent {
            None => glam::DMat4::IDENTITY,
            Some(p) => {
                let mut poses = Vec::new();
                self.world_poses(t, &mut poses);
                poses[p].to_mat4() * glam::DMat4::from_scale(self.object_scale(p, t))
            }
        }
    }

    /// The world matrix of node `node` of model `m` at `t`.
    #[must_use]
    pub fn model_world(&self, m: usize, t: f64, node: usize) -> glam::DMat4 {
        let mut w = Vec::new();
        self.models[m]
            .model
            .world_matrices(t, &self.model_root(m, t), &mut w);
        w[node]
    }
}
