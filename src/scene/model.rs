//! The validated scene model: everything the renderer needs, already checked.

use std::path::PathBuf;

use glam::{DVec3, Vec3};

use crate::anim::{Animation, Hierarchy, Rbt};
pub use crate::mesh::BuiltinMesh;
use crate::spline::{BezierPatch, Channel};

/// A colour with components in `[0, 1]` (8-bit sRGB values divided by 255; no gamma).
pub type Color = Vec3;

/// A loaded, validated scene.
///
/// The objects and their parent links are fixed at load, so the order in which poses are
/// resolved always matches them: they can be read, not changed.
///
/// ```compile_fail
/// let mut s = flipbook::Scene::parse("", std::path::Path::new("s.toml")).unwrap();
/// s.objects.clear(); // private: the hierarchy would go stale
/// ```
#[derive(Debug, Clone)]
pub struct Scene {
    /// The scene file (mesh paths are relative to its directory).
    pub path: PathBuf,
    /// `[render]`: size, frame times, background, antialiasing, ambient.
    pub render: RenderSettings,
    /// `[camera]`: projection and the eye's animation.
    pub camera: Camera,
    /// In file order; read with [`Scene::objects`]. Private, like `hierarchy`, so that the
    /// two cannot disagree.
    objects: Vec<Object>,
    /// Directional lights; the default is one white light along `normalize(−0.5, −1, −0.3)`.
    pub lights: Vec<Light>,
    /// `lights` is the default light (a TOML scene without `[[light]]`, or a glTF file):
    /// the lights of the models (see [`ModelInstance::lights`]) replace it when there are
    /// any; explicit `[[light]]`s are kept and the models' lights added to them.
    pub default_light: bool,
    /// The parent links of `objects`, checked acyclic by the loader.
    hierarchy: Hierarchy,
    /// glTF scenes placed in this scene: a glTF file itself (no parent), or `model =`.
    pub models: Vec<ModelInstance>,
}

/// A glTF file's selected scene inside a flipbook scene.
#[derive(Debug, Clone)]
pub struct ModelInstance {
    /// The file's nodes, channels, meshes and cameras.
    pub model: std::sync::Arc<crate::gltf::Model>,
    /// The TOML object whose world transform (RBT and scale) the file's roots hang from.
    pub parent: Option<usize>,
    /// Object names are `prefix` + the node's name (`"truck/"` inside a TOML scene).
    pub prefix: String,
    /// The file's `KHR_lights_punctual` lights light the scene: always for a glTF file
    /// rendered as a scene, with `model_lights = true` for a `model =` (placed by the
    /// nodes' world matrices, so under the object's transform).
    pub lights: bool,
}

/// How the camera projects.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum CameraProjection {
    /// Vertical field of view `fov_degrees`, aspect `width/height`.
    #[default]
    Perspective,
    /// An orthographic view volume.
    Orthographic {
        /// Half-width; `None`: `ymag · width/height`.
        xmag: Option<f64>,
        /// Half-height.
        ymag: f64,
    },
}

/// `[render]`.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderSettings {
    /// Frame width in pixels.
    pub width: u32,
    /// Frame height in pixels.
    pub height: u32,
    /// Frames per second.
    pub fps: f64,
    /// Seconds: frame `k` shows `start + k / fps`.
    pub start: f64,
    /// Seconds: the last frame is at or before `end`.
    pub end: f64,
    /// Background colour.
    pub background: Color,
    /// Samples per pixel; 1 = one sample at the pixel centre.
    pub antialias: u32,
    /// Ambient factor: `albedo · ambient` (default 0.15).
    pub ambient: f32,
    /// `color = "srgb"`: the scene's colours are sRGB-encoded, decoded for linear lighting,
    /// and frames are sRGB-encoded (glTF's colour handling). Default `false`: colours are
    /// used as stored, no gamma step.
    pub srgb: bool,
}

/// `[camera]`: the eye's RBT looks along its local −z, local +y up.
#[derive(Debug, Clone)]
pub struct Camera {
    /// Vertical field of view in degrees.
    pub fov_degrees: f64,
    /// Near clipping distance (> 0).
    pub near: f64,
    /// Far clipping distance (> near); may be infinite (a glTF perspective camera without
    /// `zfar`).
    pub far: f64,
    /// The eye's animated pose (world frame).
    pub animation: Animation,
    /// Perspective or orthographic.
    pub projection: CameraProjection,
    /// A glTF camera node `(models index, node index)`: the eye is that node's world
    /// transform (its scale dropped) instead of `animation`.
    pub node: Option<(usize, usize)>,
    /// The field of view keyed by `fov` in camera keys (degrees), a scalar channel in the
    /// camera's interpolation and ends; `None` without `fov` keys (then `fov_degrees` holds).
    pub fov: Option<Channel<f64>>,
}

/// The interpolated field of view is kept inside `[MIN_FOV, MAX_FOV]` degrees: a
/// Catmull-Rom zoom may overshoot its keys, and a projection needs `0 < fov < 180`.
pub const MIN_FOV: f64 = 0.01;
/// See [`MIN_FOV`].
pub const MAX_FOV: f64 = 179.99;

impl Camera {
    /// The vertical field of view in degrees at time `t`: the `fov` channel's value, clamped
    /// to `[MIN_FOV, MAX_FOV]`, or `fov_degrees` without `fov` keys.
    #[must_use]
    pub fn fov_at(&self, t: f64) -> f64 {
        self.fov
            .as_ref()
            .and_then(|c| c.eval(t))
            .map_or(self.fov_degrees, |f| f.clamp(MIN_FOV, MAX_FOV))
    }
}

/// `[[object]]`.
#[derive(Debug, Clone)]
pub struct Object {
    /// Unique name (`camera` is reserved).
    pub name: String,
    /// What it draws.
    pub mesh: MeshSpec,
    /// Line and column (1-based) of the object's `mesh =` value, for errors found later
    /// (an unreadable mesh file); `None` when the object has no `mesh =`.
    pub mesh_at: Option<(usize, usize)>,
    /// Albedo (or flat colour when unlit).
    pub color: Color,
    /// Static scale, applied before the pose; never interpolated or inherited.
    pub scale: DVec3,
    /// Drawn in its flat colour, without shading.
    pub unlit: bool,
    /// Index into `Scene::objects` of the parent; parents are acyclic.
    pub parent: Option<usize>,
    /// Blinn-Phong specular factor (default 0.5) and exponent (default 32).
    pub ks: f32,
    /// Blinn-Phong exponent.
    pub shininess: f32,
    /// Draw the path that the object's origin traces ("motion paths" in the README).
    pub motion_path: bool,
    /// With the path, draw each translation segment's Bezier controls `d_i`, `e_i` joined
    /// to their keys (`motion_path = "keys"`).
    pub motion_handles: bool,
    /// The local (parent-relative) animated pose.
    pub animation: Animation,
    /// `texture = "…"`: an image that multiplies `color`, read with the mesh's texture
    /// coordinates.
    pub texture: Option<ObjectTexture>,
}

/// A TOML object's texture: the decoded image (shared by every object that names the same
/// file) and how it is read.
#[derive(Debug, Clone)]
pub struct ObjectTexture {
    /// Line and column (1-based) of the `texture =` value, for errors found later (a mesh
    /// without texture coordinates).
    pub at: (usize, usize),
    /// The decoded image: 8-bit values taken as they are (`/ 255`) in a scene whose colours
    /// are stored, sRGB-decoded under `[render] color = "srgb"`.
    pub image: std::sync::Arc<crate::texture::Texture>,
    /// Filters and wrap modes.
    pub sampler: crate::texture::Sampler,
    /// `uv' = uv_scale ⊙ uv` before sampling.
    pub uv_scale: [f32; 2],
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
    /// Bezier patches (read from a `.bpt` file or given inline), tessellated to
    /// `subdivisions` steps along each side of each patch.
    Patches {
        /// The patches, already parsed and checked.
        patches: Vec<BezierPatch>,
        /// Steps a patch side, 1 to 256.
        subdivisions: u32,
    },
}

/// `[[light]]`: a directional light.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Light {
    /// The direction the light travels (normalised); `L = −direction`.
    pub direction: Vec3,
    /// Colour × intensity.
    pub color: Color,
}

impl Light {
    /// The default light: white, travelling along `normalize(−0.5, −1, −0.3)`.
    #[must_use]
    pub fn default_light() -> Light {
        Light {
            direction: Vec3::new(-0.5, -1.0, -0.3).normalize(),
            color: Vec3::ONE,
        }
    }
}

impl Scene {
    /// The model from validated parts; `hierarchy` holds `objects`' parent links.
    pub(crate) fn new(
        path: PathBuf,
        render: RenderSettings,
        camera: Camera,
        objects: Vec<Object>,
        (lights, default_light): (Vec<Light>, bool),
        hierarchy: Hierarchy,
        models: Vec<ModelInstance>,
    ) -> Scene {
        debug_assert_eq!(objects.len(), hierarchy.len());
        Scene {
            path,
            render,
            camera,
            objects,
            lights,
            default_light,
            hierarchy,
            models,
        }
    }

    /// The objects, in file order (the order of [`Scene::world_poses`]).
    #[must_use]
    pub fn objects(&self) -> &[Object] {
        &self.objects
    }

    /// The parent links of the objects.
    #[must_use]
    pub fn hierarchy(&self) -> &Hierarchy {
        &self.hierarchy
    }

    /// `N = floor((end − start)·fps + 1e-9) + 1`.
    #[must_use]
    pub fn frame_count(&self) -> u64 {
        crate::anim::frame_count(self.render.end - self.render.start, self.render.fps)
    }

    /// The time frame `k` shows: `start + k / fps`, computed directly in f64.
    #[must_use]
    pub fn frame_time(&self, k: u64) -> f64 {
        self.render.start + k as f64 / self.render.fps
    }

    /// World RBTs of every object at time `t`, in file order, into `out` (cleared first):
    /// `world_i = world_{parent(i)} ∘ local_i` (see [`Hierarchy::world_poses`]).
    pub fn world_poses(&self, t: f64, out: &mut Vec<Rbt>) {
        self.hierarchy
            .world_poses(|i| self.objects[i].animation.pose_at(t), out);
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
