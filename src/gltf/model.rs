//! A glTF file as flipbook objects: the selected scene's nodes, their animated local
//! transforms, world matrices, names, cameras and meshes.

use std::sync::Arc;

use glam::{DMat4, DQuat, DVec3};

use crate::anim::{Hierarchy, HierarchyError};
use crate::raster::PunctualLight;

use super::animation::{
    eval_at_frame, read_sampler, rotation_channel, vec_channel, RotationChannel, VecChannel,
};
use super::deformed::Deformation;
use super::error::{GltfError, GltfErrorKind, Result};
use super::file::Document;
use super::light::{node_light, place, read_lights, RawLight};
use super::mesh::{read_mesh, MeshData};
use super::select::{camera, pick, select_animations, select_camera};
pub use super::trs::{decompose, Trs};

/// Which animations, scene and camera to use (the command line's `--animation`,
/// `--gltf-scene`, `--camera`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Selection {
    /// Names or indices; empty or `all`: every animation.
    pub animations: Vec<String>,
    /// A scene name or index; `None`: the file's `scene`, else 0.
    pub scene: Option<String>,
    /// A camera node name or camera index; `None`: the first node with a camera.
    pub camera: Option<String>,
    /// Re-interpolate `LINEAR` channels through the same keys with Catmull-Rom.
    pub resample: bool,
}

/// A node's static local transform.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Local {
    /// A `matrix`.
    Matrix(DMat4),
    /// `T · R · S` from `translation`, `rotation`, `scale`.
    Trs {
        /// Translation.
        t: DVec3,
        /// Rotation (unit).
        r: DQuat,
        /// Scale.
        s: DVec3,
    },
}

/// A glTF camera's projection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Projection {
    /// `yfov` in radians; `zfar = None` is an infinite far plane.
    Perspective {
        /// Vertical field of view in radians.
        yfov: f64,
        /// Near plane distance.
        znear: f64,
        /// Far plane distance; `None`: infinite.
        zfar: Option<f64>,
    },
    /// An orthographic camera.
    Orthographic {
        /// Half-width of the view volume.
        xmag: f64,
        /// Half-height of the view volume.
        ymag: f64,
        /// Near plane distance.
        znear: f64,
        /// Far plane distance.
        zfar: f64,
    },
}

/// One node of the file.
#[derive(Debug, Clone)]
pub struct Node {
    /// The object name (README rule: `name`, or `node<i>`; later duplicates get `#<i>`).
    pub name: String,
    /// The parent node, if any.
    pub parent: Option<usize>,
    /// The static local transform.
    pub local: Local,
    /// Index into [`Model::meshes`].
    pub mesh: Option<usize>,
    /// Index into [`Model::cameras`].
    pub camera: Option<usize>,
    /// Index into [`Model::lights`] (`KHR_lights_punctual`).
    pub light: Option<usize>,
    /// Animated translation (the selected animations), if any.
    pub translation: Option<VecChannel>,
    /// Animated rotation, if any.
    pub rotation: Option<RotationChannel>,
    /// Animated scale, if any.
    pub scale: Option<VecChannel>,
}

/// The file's selected scene, ready to be posed at any time.
#[derive(Debug, Clone)]
pub struct Model {
    /// Every node of the file (names are set for the selected scene's nodes).
    pub nodes: Vec<Node>,
    /// The selected scene's nodes in increasing node index: flipbook's objects.
    pub objects: Vec<usize>,
    /// The same nodes, every parent before its children.
    pub order: Vec<usize>,
    /// The largest sampler input of the selected animations (0 without any).
    pub end: f64,
    /// The file's meshes, shared (never copied per frame).
    pub meshes: Vec<Arc<MeshData>>,
    /// The file's cameras.
    pub cameras: Vec<Projection>,
    /// The file's `KHR_lights_punctual` lights, checked (placed by the nodes that hold
    /// them, see [`Model::lights_at`]).
    pub lights: Vec<RawLight>,
    /// The camera node chosen (`--camera`, else the first node with a camera), if any.
    pub camera_node: Option<usize>,
    /// One line per thing ignored (skins, morph targets, point and line primitives).
    pub warnings: Vec<String>,
    /// The parsed file, for the shading stage (materials, textures, images).
    pub document: Arc<Document>,
    /// Skins, morph targets and weights: which nodes deform their mesh, and how.
    pub deformation: Deformation,
}

impl Model {
    /// Reads `path` and builds the selected scene.
    pub fn load(path: &std::path::Path, sel: &Selection) -> Result<Model, GltfError> {
        let doc = Document::load(path)?;
        Model::from_document(doc, sel).map_err(|kind| GltfError {
            file: path.to_path_buf(),
            kind,
        })
    }

    /// Builds the selected scene of a parsed file.
    pub fn from_document(doc: Document, sel: &Selection) -> Result<Model> {
        let root = &doc.root;
        let n = root.nodes.len();
        let mut warnings = Vec::new();
        // Parents, checked: every child exists, has one parent, and no node is its own ancestor.
        let mut parent: Vec<Option<usize>> = vec![None; n];
        for (i, node) in root.nodes.iter().enumerate() {
            for (j, &c) in node.children.iter().enumerate() {
                let at = || format!("nodes[{i}].children[{j}]");
                if c >= n {
                    return Err(GltfErrorKind::at(
                        at(),
                        format!("node {c} does not exist (the file has {n})"),
                    ));
                }
                if parent[c].is_some() || c == i {
                    return Err(GltfErrorKind::at(
                        at(),
                        format!("node {c} already has a parent: a node has at most one"),
                    ));
                }
                parent[c] = Some(i);
            }
        }
        // No node is its own ancestor: the scene graph's check, one walk of each chain.
        if let Err(HierarchyError::Loop { cycle }) = Hierarchy::new(parent.clone()) {
            let chain: Vec<String> = cycle.iter().rev().map(usize::to_string).collect();
            return Err(GltfErrorKind::at(
                format!("nodes[{}]", cycle[0]),
                format!(
                    "is its own ancestor: the node hierarchy has a cycle (children {})",
                    chain.join(" → ")
                ),
            ));
        }
        // The scene.
        let roots: Vec<usize> = if root.scenes.is_empty() {
            if let Some(s) = &sel.scene {
                return Err(GltfErrorKind::Selection(format!(
                    "--gltf-scene {s}: the file has no scenes"
                )));
            }
            (0..n).filter(|&i| parent[i].is_none()).collect()
        } else {
            let index = match &sel.scene {
                None => root.scene.unwrap_or(0),
                Some(s) => pick(
                    s,
                    root.scenes.iter().map(|x| x.name.as_deref()),
                    "--gltf-scene",
                    "scene",
                )?,
            };
            let scene = root.scenes.get(index).ok_or_else(|| {
                GltfErrorKind::at(
                    "scene",
                    format!(
                        "scene {index} does not exist (the file has {})",
                        root.scenes.len()
                    ),
                )
            })?;
            for (j, &r) in scene.nodes.iter().enumerate() {
                if r >= n {
                    return Err(GltfErrorKind::at(
                        format!("scenes[{index}].nodes[{j}]"),
                        format!("node {r} does not exist (the file has {n})"),
                    ));
                }
                if parent[r].is_some() {
                    return Err(GltfErrorKind::at(
                        format!("scenes[{index}].nodes[{j}]"),
                        format!(
                            "node {r} is a child of another node; a scene lists root nodes only"
                        ),
                    ));
                }
            }
            scene.nodes.clone()
        };
        let mut in_scene = vec![false; n];
        let mut order = Vec::new();
        let mut stack: Vec<usize> = roots.iter().rev().copied().collect();
        while let Some(i) = stack.pop() {
            if in_scene[i] {
                continue;
            }
            in_scene[i] = true;
            order.push(i);
            stack.extend(root.nodes[i].children.iter().rev());
        }
        let objects: Vec<usize> = (0..n).filter(|&i| in_scene[i]).collect();

        let lights = read_lights(root.extensions.as_ref())?;
        // Nodes: static transforms.
        let mut nodes = Vec::with_capacity(n);
        for (i, raw) in root.nodes.iter().enumerate() {
            let at = |p: &str| format!("nodes[{i}].{p}");
            let finite = |v: &[f64], p: &str| -> Result<()> {
                if v.iter().all(|x| x.is_finite()) {
                    Ok(())
                } else {
                    Err(GltfErrorKind::at(
                        at(p),
                        "has a component that is not a finite number",
                    ))
                }
            };
            let local = match raw.matrix {
                Some(m) => {
                    finite(&m, "matrix")?;
                    Local::Matrix(DMat4::from_cols_array(&m))
                }
                None => {
                    let t = raw.translation.unwrap_or([0.0; 3]);
                    let r = raw.rotation.unwrap_or([0.0, 0.0, 0.0, 1.0]);
                    let s = raw.scale.unwrap_or([1.0; 3]);
                    finite(&t, "translation")?;
                    finite(&r, "rotation")?;
                    finite(&s, "scale")?;
                    let q = DQuat::from_array(r);
                    if q.length() < 1e-12 {
                        return Err(GltfErrorKind::at(
                            at("rotation"),
                            "is the zero quaternion; write a unit quaternion [x, y, z, w]",
                        ));
                    }
                    Local::Trs {
                        t: DVec3::from_array(t),
                        r: q.normalize(),
                        s: DVec3::from_array(s),
                    }
                }
            };
            if let Some(m) = raw.mesh {
                if m >= root.meshes.len() {
                    return Err(GltfErrorKind::at(
                        at("mesh"),
                        format!(
                            "mesh {m} does not exist (the file has {})",
                            root.meshes.len()
                        ),
                    ));
                }
            }
            if let Some(c) = raw.camera {
                if c >= root.cameras.len() {
                    return Err(GltfErrorKind::at(
                        at("camera"),
                        format!(
                            "camera {c} does not exist (the file has {})",
                            root.cameras.len()
                        ),
                    ));
                }
            }
            nodes.push(Node {
                name: String::new(),
                parent: parent[i],
                local,
                mesh: raw.mesh,
                camera: raw.camera,
                light: node_light(i, raw.extensions.as_ref(), lights.len())?,
                translation: None,
                rotation: None,
                scale: None,
            });
        }
        // Names: `name` or `node<i>`; a later duplicate becomes `name#<i>`.
        let mut seen = std::collections::HashSet::new();
        for &i in &objects {
            let base = root.nodes[i]
                .name
                .clone()
                .unwrap_or_else(|| format!("node{i}"));
            let name = if seen.contains(&base) {
                format!("{base}#{i}")
            } else {
                base
            };
            seen.insert(name.clone());
            nodes[i].name = name;
        }

        // Animations: the selected ones, later indices winning on the same target.
        let selected = select_animations(&doc, &sel.animations)?;
        let mut end: f64 = 0.0;
        let mut other_paths = Vec::new();
        for &a in &selected {
            let anim = &root.animations[a];
            for (c, ch) in anim.channels.iter().enumerate() {
                let at = format!("animations[{a}].channels[{c}]");
                let Some(node) = ch.target.node else { continue };
                if node >= n {
                    return Err(GltfErrorKind::at(
                        format!("{at}.target.node"),
                        format!("node {node} does not exist (the file has {n})"),
                    ));
                }
                if ch.sampler >= anim.samplers.len() {
                    return Err(GltfErrorKind::at(
                        format!("{at}.sampler"),
                        format!(
                            "sampler {} does not exist (the animation has {})",
                            ch.sampler,
                            anim.samplers.len()
                        ),
                    ));
                }
                let width = match ch.target.path.as_str() {
                    "translation" | "scale" => 3,
                    "rotation" => 4,
                    skipped => {
                        // Not read here (`weights` is read with the node's morph targets by
                        // `Deformation::read`; other paths are not played), but its keys still
                        // count toward the sequence's end (the largest sampler input of the
                        // selected animations).
                        if skipped != "weights" {
                            other_paths.push(skipped.to_string());
                        }
                        let input = anim.samplers[ch.sampler].input;
                        let times = super::accessor::decode(&doc, input)?.data;
                        end = times
                            .iter()
                            .copied()
                            .filter(|t| t.is_finite())
                            .fold(end, f64::max);
                        continue;
                    }
                };
                let s = read_sampler(&doc, a, ch.sampler, width)?;
                if let Some(&last) = s.times.last() {
                    end = end.max(last);
                }
                let node = &mut nodes[node];
                match ch.target.path.as_str() {
                    "translation" => node.translation = Some(vec_channel(&s, sel.resample)),
                    "scale" => node.scale = Some(vec_channel(&s, sel.resample)),
                    _ => {
                        let r = rotation_channel(&s, sel.resample).map_err(|k| {
                            GltfErrorKind::accessor(
                                anim.samplers[ch.sampler].output,
                                format!("rotation key {k} is the zero quaternion"),
                            )
                        })?;
                        node.rotation = Some(r);
                    }
                }
            }
        }

        // Meshes and cameras.
        let mut meshes = Vec::with_capacity(root.meshes.len());
        let mut skipped_modes = std::collections::BTreeSet::new();
        for m in 0..root.meshes.len() {
            let (data, skipped) = read_mesh(&doc, m)?;
            skipped_modes.extend(skipped);
            meshes.push(Arc::new(data));
        }
        let cameras = root
            .cameras
            .iter()
            .enumerate()
            .map(|(i, c)| camera(i, c))
            .collect::<Result<Vec<_>>>()?;
        let camera_node = match &sel.camera {
            None => objects.iter().copied().find(|&i| nodes[i].camera.is_some()),
            Some(s) => Some(select_camera(s, &objects, &nodes, cameras.len())?),
        };

        // Skins, morph targets and `weights` channels.
        let deformation = Deformation::read(&doc, &meshes, &in_scene, &selected)?;
        end = end.max(deformation.end);
        if !skipped_modes.is_empty() {
            let names: Vec<&str> = skipped_modes.iter().copied().collect();
            warnings.push(format!(
                "primitives in {} mode skipped: only triangles are drawn",
                names.join(", ")
            ));
        }
        if !other_paths.is_empty() {
            other_paths.sort();
            other_paths.dedup();
            warnings.push(format!(
                "animation channels with path {} ignored",
                other_paths.join(", ")
            ));
        }
        Ok(Model {
            nodes,
            objects,
            order,
            end,
            meshes,
            cameras,
            lights,
            camera_node,
            warnings,
            document: Arc::new(doc),
            deformation,
        })
    }

    /// The local T, R, S of node `i` at the frame time `t` (animated values replacing static
    /// ones); `None` for a `matrix` node. Channels follow the clock rule of
    /// [`super::animation::eval_at_frame`].
    #[must_use]
    pub fn local_trs(&self, i: usize, t: f64) -> Option<Trs> {
        let node = &self.nodes[i];
        match node.local {
            Local::Matrix(_) => None,
            Local::Trs {
                t: t0,
                r: r0,
                s: s0,
            } => Some(Trs {
                t: node
                    .translation
                    .as_ref()
                    .and_then(|c| eval_at_frame(c, t))
                    .unwrap_or(t0),
                r: node.rotation.as_ref().and_then(|c| c.eval(t)).unwrap_or(r0),
                s: node
                    .scale
                    .as_ref()
                    .and_then(|c| eval_at_frame(c, t))
                    .unwrap_or(s0),
            }),
        }
    }

    /// Node `i`'s local matrix at `t`: its `matrix`, or `T·R·S`.
    #[must_use]
    pub fn local_matrix(&self, i: usize, t: f64) -> DMat4 {
        match self.nodes[i].local {
            Local::Matrix(m) => m,
            Local::Trs { .. } => self.local_trs(i, t).map_or(DMat4::IDENTITY, |x| x.matrix()),
        }
    }

    /// World matrices of every node of the scene at `t` (indexed by node; nodes outside the
    /// scene are the identity): `world = world(parent) · local`, `root` for the roots.
    pub fn world_matrices(&self, t: f64, root: &DMat4, out: &mut Vec<DMat4>) {
        out.clear();
        out.resize(self.nodes.len(), DMat4::IDENTITY);
        for &i in &self.order {
            let local = self.local_matrix(i, t);
            out[i] = match self.nodes[i].parent {
                Some(p) => out[p] * local,
                None => *root * local,
            };
        }
    }

    /// Appends the light of every node of the selected scene that holds one, in node
    /// order, placed by `world` (the nodes' world matrices at the frame, as
    /// [`Model::world_matrices`] gives them).
    pub fn lights_at(&self, world: &[DMat4], out: &mut Vec<PunctualLight>) {
        for &i in &self.objects {
            if let Some(l) = self.nodes[i].light {
                out.push(place(&self.lights[l], &world[i]));
            }
        }
    }

    /// Number of frames at `fps`: `floor(end·fps + 1e-9) + 1`.
    #[must_use]
    pub fn frame_count(&self, fps: f64) -> u64 {
        crate::anim::frame_count(self.end, fps)
    }
}
