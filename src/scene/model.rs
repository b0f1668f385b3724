//! The validated scene model: everything the renderer needs, already checked.
//!
//! OWNER: issue 2. The renderer (issue 3) reads these types; add fields as features need them.

use std::path::PathBuf;

use glam::{DVec3, Vec3};

use crate::anim::{Animation, Rbt};
pub use crate::mesh::BuiltinMesh;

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
    pub far: f64,
    pub animation: Animation,
}

/// `[[object]]`.
#[derive(Debug, Clone)]
pub struct Object {
    pub name: String,
    pub mesh: MeshSpec,
    /// Line and column (1-based) of the object's `mesh =` value, for errors found later
    /// (an unreadable mesh file); `None` when the object has no `mesh =`.
    pub mesh_at: Option<(usize, usize)>,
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
        self.camera.animation.pose_at(t)
    }
}
