//! A glTF file as a [`Scene`], the automatic camera, and the options every scene loads with.

use std::path::Path;
use std::sync::Arc;

use glam::{DMat4, DVec3, Vec3};

use super::keys::look_rotation;
use super::load::LoadError;
use super::{Camera, CameraProjection, Light, ModelInstance, RenderSettings, Scene};
use crate::anim::Animation;
use crate::gltf::{is_gltf, DeformScratch, Model, Projection, Selection, Space};
use crate::limits::{MAX_FPS, MAX_FRAMES};
use crate::spline::{Channel, Ends, Interpolation, Key};

/// What the command line adds to a scene file: which parts of a glTF file, and `--fps`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SceneOptions {
    /// Which animations, scene and camera of a glTF file.
    pub gltf: Selection,
    /// Frames per second (glTF default 24; a TOML scene's `[render] fps` otherwise).
    pub fps: Option<f64>,
}

/// The automatic camera's view direction (from the centre toward the eye), before
/// normalisation, and the share of the smaller image side the bounding sphere fills.
pub const AUTO_DIRECTION: DVec3 = DVec3::new(1.0, 0.6, 1.6);
pub const AUTO_FILL: f64 = 0.9;
pub const AUTO_FOV_DEGREES: f64 = 45.0;

impl Scene {
    /// Reads a scene file of either kind (README "A glTF file is a scene": a `.gltf`/`.glb`
    /// name, the GLB magic, or a JSON object with `asset` is glTF; anything else is TOML).
    pub fn load_with(path: &Path, opts: &SceneOptions) -> Result<Scene, LoadError> {
        let io = |source| LoadError::Io {
            path: path.to_path_buf(),
            source,
        };
        let bytes = std::fs::read(path).map_err(io)?;
        if is_gltf(path, &bytes) {
            return Scene::from_gltf(path, opts);
        }
        let src = String::from_utf8(bytes)
            .map_err(|e| io(std::io::Error::new(std::io::ErrorKind::InvalidData, e)))?;
        let mut scene = Scene::parse(&src, path)?;
        if let Some(fps) = opts.fps {
            scene.render.fps = check_fps(path, fps, scene.render.end - scene.render.start)?;
        }
        Ok(scene)
    }

    /// A glTF file's selected scene as a flipbook scene: its nodes are the objects, its
    /// camera (or the automatic one) the camera; frames run from 0 to the end of the
    /// selected animations.
    pub fn from_gltf(path: &Path, opts: &SceneOptions) -> Result<Scene, LoadError> {
        let model = Arc::new(Model::load(path, &opts.gltf)?);
        let fps = check_fps(path, opts.fps.unwrap_or(24.0), model.end)?;
        let render = RenderSettings {
            width: 640,
            height: 360,
            fps,
            start: 0.0,
            end: model.end,
            background: Vec3::new(0x1d as f32, 0x1f as f32, 0x27 as f32) / 255.0,
            antialias: 4,
            ambient: 0.15,
            // glTF's colour handling: linear factors and lighting, sRGB textures and frames.
            srgb: true,
        };
        let no_objects = crate::anim::Hierarchy::new(Vec::new())
            .map_err(|e| LoadError::Option(e.to_string()))?;
        let mut scene = Scene::new(
            path.to_path_buf(),
            render,
            fixed_camera(DVec3::new(0.0, 0.0, 5.0), glam::DQuat::IDENTITY),
            Vec::new(),
            (vec![Light::default_light()], true),
            no_objects,
            vec![ModelInstance {
                model: model.clone(),
                lights: true,
                parent: None,
                prefix: String::new(),
            }],
        );
        scene.camera = match model.camera_node {
            Some(node) => {
                let cam = model.nodes[node].camera.unwrap_or(0);
                let mut c = fixed_camera(DVec3::ZERO, glam::DQuat::IDENTITY);
                match model.cameras[cam] {
                    Projection::Perspective { yfov, znear, zfar } => {
                        c.fov_degrees = yfov.to_degrees();
                        c.near = znear;
                        c.far = zfar.unwrap_or(f64::INFINITY);
                    }
                    Projection::Orthographic {
                        xmag,
                        ymag,
                        znear,
                        zfar,
                    } => {
                        c.projection = CameraProjection::Orthographic {
                            xmag: Some(xmag.abs()),
                            ymag: ymag.abs(),
                        };
                        c.near = znear;
                        c.far = zfar;
                    }
                }
                c.node = Some((0, node));
                c
            }
            None => scene.auto_camera(),
        };
        Ok(scene)
    }

    /// The automatic camera (README): it looks at the centre of the bounding sphere of every
    /// mesh vertex over every frame, from `normalize(1, 0.6, 1.6)`, `+y` up, with a 45°
    /// vertical field of view, at the distance where the sphere fills 90 % of the smaller
    /// image side, near and far planes enclosing the sphere.
    ///
    /// The sphere is centred on the world-space axis-aligned box of the vertices, with the
    /// largest distance of a vertex from that centre as its radius. Its silhouette has the
    /// angular radius `α` with `sin α = r / d`, so `tan α = 0.9 · tan(22.5°) · min(1, aspect)`
    /// gives `d = r / sin α`.
    #[must_use]
    pub fn auto_camera(&self) -> Camera {
        // Two passes over the vertices instead of keeping them (a file's vertices times its
        // frames can be hundreds of MiB): the box, then the farthest vertex from its centre.
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        self.each_world_vertex(|w| {
            lo = lo.min(w);
            hi = hi.max(w);
        });
        let (centre, radius) = if lo.x > hi.x {
            (DVec3::ZERO, 1.0)
        } else {
            let c = (lo + hi) * 0.5;
            let mut r: f64 = 0.0;
            self.each_world_vertex(|w| r = f64::max(r, w.distance(c)));
            (c, if r > 0.0 && r.is_finite() { r } else { 1.0 })
        };
        let aspect = f64::from(self.render.width) / f64::from(self.render.height);
        let half = (AUTO_FOV_DEGREES.to_radians() / 2.0).tan() * AUTO_FILL * aspect.min(1.0);
        let alpha = half.atan();
        let d = radius / alpha.sin();
        let dir = AUTO_DIRECTION.normalize();
        let eye = centre + dir * d;
        let mut c = fixed_camera(eye, look_rotation(-dir, DVec3::Y));
        c.fov_degrees = AUTO_FOV_DEGREES;
        c.near = (d - radius * 1.01).max(d * 1e-3);
        c.far = d + radius * 1.01;
        c
    }

    /// Calls `f` with the world position of every mesh vertex of every model at every
    /// frame (deformed vertices where a node deforms its mesh), except that a rigid node
    /// whose world matrix is the one it had at the previous frame is skipped: its vertices
    /// are the ones `f` has already seen, and the callers only take minima and maxima.
    fn each_world_vertex(&self, mut f: impl FnMut(DVec3)) {
        let mut world = Vec::new();
        let mut scratch = DeformScratch::default();
        let mut previous: Vec<Vec<DMat4>> = vec![Vec::new(); self.models.len()];
        for k in 0..self.frame_count() {
            let t = self.frame_time(k);
            for (m, inst) in self.models.iter().enumerate() {
                inst.model
                    .world_matrices(t, &self.model_root(m, t), &mut world);
                let seen = std::mem::replace(&mut previous[m], world.clone());
                for &i in &inst.model.objects {
                    let Some(mesh) = inst.model.nodes[i].mesh else {
                        continue;
                    };
                    let deformation = &inst.model.deformation;
                    if deformation.is_deformed(i) {
                        // Skinned or morphed: the frame's deformed vertices.
                        let data = &inst.model.meshes[mesh];
                        deformation.deform(i, data, t, &world, &mut scratch, |_, space, pos, _| {
                            let m = match space {
                                Space::World => DMat4::IDENTITY,
                                Space::Object => world[i],
                            };
                            for p in pos {
                                f(m.transform_point3(p.as_dvec3()));
                            }
                        });
                        continue;
                    }
                    if seen.get(i) == Some(&world[i]) {
                        continue;
                    }
                    for p in inst.model.meshes[mesh].positions() {
                        f(world[i].transform_point3(p.as_dvec3()));
                    }
                }
            }
        }
    }
}

/// A camera that does not move.
fn fixed_camera(t: DVec3, r: glam::DQuat) -> Camera {
    Camera {
        fov_degrees: 45.0,
        near: 0.1,
        far: 100.0,
        animation: Animation {
            translation: constant(Some(t)),
            rotation: constant(Some(r)),
            scale: constant(None),
        },
        projection: CameraProjection::Perspective,
        node: None,
        fov: None,
    }
}

/// `--fps`: above 0, at most [`MAX_FPS`], and not so many frames that the sequence is absurd
/// (at most [`MAX_FRAMES`]); the message names the scene file.
fn check_fps(path: &Path, fps: f64, span: f64) -> Result<f64, LoadError> {
    let file = path.display();
    let bad = |message: String| LoadError::Option(format!("{file}: {message}"));
    if !(fps > 0.0 && fps <= MAX_FPS) {
        return Err(bad(format!(
            "--fps {fps}: must be above 0 and at most {MAX_FPS}"
        )));
    }
    let frames = crate::anim::frame_count_f64(span, fps);
    if frames.is_nan() || frames > MAX_FRAMES as f64 {
        return Err(bad(format!(
            "--fps {fps}: the animation lasts {span} s, which at {fps} fps is {frames} frames, more than {MAX_FRAMES}; lower --fps"
        )));
    }
    Ok(fps)
}

/// A channel holding `value` at every time (or none without a value).
fn constant<T: crate::spline::SplineValue>(value: Option<T>) -> Channel<T> {
    let keys = value
        .map(|value| Key {
            t: 0.0,
            value,
            inn: None,
            out: None,
        })
        .into_iter()
        .collect();
    // One key or none: always a valid channel.
    Channel::new(keys, Interpolation::Linear, Ends::Reflect).expect("at most one key")
}
