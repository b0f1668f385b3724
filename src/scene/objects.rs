//! `[[object]]` tables → [`Object`]s: names, parents (as an [`crate::Hierarchy`]), meshes,
//! materials and animations.

use std::ops::Range;

use glam::{DVec3, Vec3};
use toml::Spanned;

use super::load::{Loader, Result};
use super::raw;
use super::{BuiltinMesh, MeshSpec, Object};
use glam::DQuat;

use super::keys::{ArcballFrame, KeyContext};
use super::texture::TextureCache;
use crate::anim::{Animation, Hierarchy, HierarchyError};

impl Loader<'_> {
    /// Objects in file order, and their parent links.
    ///
    /// Objects are built parents first, so that an arcball key can use its parent's world
    /// rotation at the key's time (`eye` is the camera's animation, `size` the render size).
    /// The glTF models that objects place (`model =`) come back in object order. `srgb`:
    /// `[render] color = "srgb"` (textures are then decoded from sRGB).
    #[allow(clippy::type_complexity)]
    pub(super) fn objects(
        &self,
        raws: Vec<Spanned<raw::Object>>,
        eye: &Animation,
        size: (f64, f64),
        srgb: bool,
    ) -> Result<(Vec<Object>, Hierarchy, Vec<super::ModelInstance>)> {
        let mut names: Vec<(String, Range<usize>)> = Vec::with_capacity(raws.len());
        for o in &raws {
            let Some(name) = &o.get_ref().name else {
                return Err(self.err(
                    o.span(),
                    "an [[object]] needs a name",
                    "add name = \"…\", unique in the scene",
                ));
            };
            let n = name.get_ref();
            if n.is_empty() || n == "camera" {
                return Err(self.err(
                    name.span(),
                    format!("`{n}` cannot be an object name"),
                    "names must be non-empty, and `camera` is reserved for the camera",
                ));
            }
            if let Some((_, first)) = names.iter().find(|(m, _)| m == n) {
                let (line, _) = crate::diag::line_col(self.src, first.start);
                return Err(self.err(
                    name.span(),
                    format!("duplicate object name `{n}` (first used on line {line})"),
                    "object names must be unique: rename one of them",
                ));
            }
            names.push((n.clone(), name.span()));
        }
        let mut parents = Vec::with_capacity(raws.len());
        for o in &raws {
            let p = match &o.get_ref().parent {
                None => None,
                Some(p) => match names.iter().position(|(n, _)| n == p.get_ref()) {
                    Some(i) => Some(i),
                    None => {
                        let known: Vec<&str> = names.iter().map(|(n, _)| n.as_str()).collect();
                        return Err(self.err(
                            p.span(),
                            format!("no object is named `{}`", p.get_ref()),
                            format!(
                                "parent must be the name of another object: {}",
                                if known.is_empty() {
                                    "this scene has none".to_string()
                                } else {
                                    known.join(", ")
                                }
                            ),
                        ));
                    }
                },
            };
            parents.push(p);
        }
        let hierarchy = self.hierarchy(&raws, &parents, &names)?;
        let n = raws.len();
        let mut raws: Vec<Option<raw::Object>> =
            raws.into_iter().map(|o| Some(o.into_inner())).collect();
        let mut built: Vec<Option<Object>> = (0..n).map(|_| None).collect();
        let mut placed: Vec<Option<(crate::gltf::Model, bool)>> = (0..n).map(|_| None).collect();
        let mut textures = TextureCache::default();
        for i in 0..n {
            // The chain of i's ancestors not built yet, built from the top down.
            let mut chain = Vec::new();
            let mut j = Some(i);
            while let Some(k) = j {
                if built[k].is_some() {
                    break;
                }
                chain.push(k);
                j = parents[k];
            }
            for &k in chain.iter().rev() {
                let Some(raw) = raws[k].take() else { continue };
                let (object, model) = {
                    let (built, parents) = (&built, &parents);
                    // R_parent(t): the parent's world rotation, composed up its chain.
                    let parent = move |t: f64| {
                        let mut r = DQuat::IDENTITY;
                        let mut p = parents[k];
                        while let Some(q) = p {
                            if let Some(o) = &built[q] {
                                r = o.animation.pose_at(t).r * r;
                            }
                            p = parents[q];
                        }
                        r
                    };
                    let ctx = KeyContext {
                        camera: false,
                        arcball: Some(ArcballFrame {
                            size,
                            eye,
                            parent: &parent,
                        }),
                    };
                    self.object(raw, parents[k], &ctx, (srgb, &mut textures))?
                };
                built[k] = Some(object);
                placed[k] = model;
            }
        }
        let objects: Vec<Object> = built.into_iter().flatten().collect();
        let models = placed
            .into_iter()
            .enumerate()
            .filter_map(|(i, m)| {
                m.map(|(m, lights)| super::ModelInstance {
                    model: std::sync::Arc::new(m),
                    lights,
                    parent: Some(i),
                    prefix: format!("{}/", objects[i].name),
                })
            })
            .collect();
        Ok((objects, hierarchy, models))
    }

    /// The parent links as a [`Hierarchy`]; a loop is refused at the `parent =` that closes it.
    fn hierarchy(
        &self,
        raws: &[Spanned<raw::Object>],
        parents: &[Option<usize>],
        names: &[(String, Range<usize>)],
    ) -> Result<Hierarchy> {
        Hierarchy::new(parents.to_vec()).map_err(|e| {
            let (j, path) = match e {
                HierarchyError::Loop { cycle } => (cycle[cycle.len() - 1], cycle),
                HierarchyError::NoSuchParent { object, .. } => (object, vec![object]),
            };
            let path: Vec<&str> = path.iter().map(|&k| names[k].0.as_str()).collect();
            let span = raws[j]
                .get_ref()
                .parent
                .as_ref()
                .map_or(names[j].1.clone(), |p| p.span());
            self.err(
                span,
                format!("parents form a loop: {}", path.join(" → ")),
                "parent chains must end at an object without a parent",
            )
        })
    }

    fn object(
        &self,
        o: raw::Object,
        parent: Option<usize>,
        ctx: &KeyContext,
        (srgb, textures): (bool, &mut TextureCache),
    ) -> Result<(Object, Option<(crate::gltf::Model, bool)>)> {
        let name = o.name.clone().map(Spanned::into_inner).unwrap_or_default();
        let model = self.model(&o)?;
        let mesh = match (&o.mesh, &model) {
            (Some(m), None) => self.mesh(m)?,
            (None, None) => MeshSpec::Builtin(BuiltinMesh::Cube),
            (_, Some((path, _))) => MeshSpec::Model(path.clone()),
        };
        let texture = self.object_texture(&o, &mesh, srgb, textures)?;
        let lights = o.model_lights.as_ref().is_some_and(|l| *l.get_ref());
        let model = model.map(|(_, m)| (m, lights));
        let color = match &o.color {
            Some(c) => self.color(c, "color")?,
            None => Vec3::splat(0xcc as f32 / 255.0),
        };
        let scale = match &o.scale {
            Some(s) => {
                let v = s.get_ref().0;
                if v.iter().all(|x| x.is_finite() && *x != 0.0) {
                    DVec3::from_array(v)
                } else {
                    return Err(self.err(
                        s.span(),
                        format!(
                            "scale [{}, {}, {}] must be finite and non-zero",
                            v[0], v[1], v[2]
                        ),
                        "write a non-zero number, or [x, y, z] with non-zero finite components",
                    ));
                }
            }
            None => DVec3::ONE,
        };
        let ks = match &o.ks {
            Some(v) => self.number(v, "ks", |x| x >= 0.0, "0 or more")?,
            None => 0.5,
        };
        let shininess = match &o.shininess {
            Some(v) => self.number(v, "shininess", |x| x > 0.0, "above 0")?,
            None => 32.0,
        };
        let animation = self.animation(
            &format!("object `{name}`"),
            o.interpolation,
            o.ends,
            &o.keys,
            ctx,
        )?;
        let (motion_path, motion_handles) =
            match o.motion_path.as_ref().map(|m| (m.get_ref(), m.span())) {
                None => (false, false),
                Some((raw::MotionPath::Show(b), _)) => (*b, false),
                Some((raw::MotionPath::Named(s), _)) if s == "keys" => (true, true),
                Some((raw::MotionPath::Named(s), span)) => return Err(self.err(
                    span,
                    format!("motion_path = \"{s}\" is not an option"),
                    "motion_path is true, false, or \"keys\" (the path with its Bezier controls)",
                )),
            };
        Ok((
            Object {
                name,
                mesh,
                mesh_at: (o.mesh.as_ref()).map(|m| crate::diag::line_col(self.src, m.span().start)),
                color,
                scale,
                unlit: o.unlit.unwrap_or(false),
                parent,
                ks: ks as f32,
                shininess: shininess as f32,
                motion_path,
                motion_handles,
                animation,
                texture,
            },
            model,
        ))
    }

    /// `model = "file.glb"` with its `animation` and `gltf_scene`, loaded.
    fn model(&self, o: &raw::Object) -> Result<Option<(std::path::PathBuf, crate::gltf::Model)>> {
        let Some(m) = &o.model else {
            for (key, span) in [
                ("animation", o.animation.as_ref().map(|a| a.span())),
                ("gltf_scene", o.gltf_scene.as_ref().map(|a| a.span())),
                ("model_lights", o.model_lights.as_ref().map(|a| a.span())),
            ] {
                if let Some(span) = span {
                    return Err(self.err(
                        span,
                        format!("`{key}` applies to a glTF model, and this object has no `model`"),
                        "add model = \"file.glb\", or remove it",
                    ));
                }
            }
            return Ok(None);
        };
        if let Some(mesh) = &o.mesh {
            return Err(self.err(
                mesh.span(),
                "`mesh` and `model` exclude each other: the object draws the model's meshes",
                "remove `mesh`, or `model`",
            ));
        }
        let dir = self.file.parent().unwrap_or(std::path::Path::new(""));
        let path = dir.join(m.get_ref());
        let sel = crate::gltf::Selection {
            animations: o
                .animation
                .as_ref()
                .map(|a| {
                    a.get_ref()
                        .split(',')
                        .map(|s| s.trim().to_string())
                        .collect()
                })
                .unwrap_or_default(),
            scene: o.gltf_scene.as_ref().map(|s| match s.get_ref() {
                raw::NameOrIndex::Index(i) => i.to_string(),
                raw::NameOrIndex::Name(n) => n.clone(),
            }),
            camera: None,
            resample: false,
        };
        let model = crate::gltf::Model::load(&path, &sel).map_err(|e| {
            let selection = matches!(e.kind, crate::gltf::GltfErrorKind::Selection(_));
            let span = match (&o.animation, &o.gltf_scene) {
                (Some(a), _) if selection => a.span(),
                (None, Some(s)) if selection => s.span(),
                _ => m.span(),
            };
            self.err(
                span,
                e.to_string(),
                "the model is a glTF 2.0 file (.gltf or .glb), relative to the scene file",
            )
        })?;
        Ok(Some((path, model)))
    }
}
