//! Checking `mesh = …`: built-in names, `.obj` paths and tessellation tables.

use std::ops::Range;
use std::path::{Path, PathBuf};

use toml::Spanned;

use super::load::{Loader, Result, SHAPES};
use super::raw;
use super::{BuiltinMesh, MeshSpec};
use crate::limits::MAX_TESSELLATION;

impl Loader<'_> {
    pub(super) fn mesh(&self, m: &Spanned<raw::Mesh>) -> Result<MeshSpec> {
        match m.get_ref() {
            raw::Mesh::Name(name) => {
                if name.to_ascii_lowercase().ends_with(".obj") {
                    return self.obj_path(name, m.span());
                }
                let mesh = match name.as_str() {
                    "cube" => BuiltinMesh::Cube,
                    "sphere" => BuiltinMesh::Sphere {
                        segments: 32,
                        rings: 16,
                    },
                    "plane" => BuiltinMesh::Plane,
                    "cylinder" => BuiltinMesh::Cylinder { segments: 32 },
                    "cone" => BuiltinMesh::Cone { segments: 32 },
                    "torus" => BuiltinMesh::Torus {
                        major: 0.35,
                        minor: 0.15,
                        segments: 48,
                        rings: 24,
                    },
                    "axes" => BuiltinMesh::Axes,
                    _ => {
                        return Err(self.err(
                            m.span(),
                            format!("unknown mesh `{name}`"),
                            format!("use a built-in mesh ({SHAPES}) or a path ending in .obj"),
                        ))
                    }
                };
                Ok(MeshSpec::Builtin(mesh))
            }
            raw::Mesh::Table(t) => self.mesh_table(t, m.span()),
        }
    }

    fn obj_path(&self, name: &str, span: Range<usize>) -> Result<MeshSpec> {
        let dir = self.file.parent().unwrap_or(Path::new(""));
        let path: PathBuf = dir.join(name);
        if path.is_file() {
            Ok(MeshSpec::Obj(path))
        } else {
            Err(self.err(
                span,
                format!(
                    "mesh file `{name}` not found (looked for {})",
                    path.display()
                ),
                "mesh paths are relative to the scene file's directory",
            ))
        }
    }

    fn mesh_table(&self, t: &raw::MeshTable, span: Range<usize>) -> Result<MeshSpec> {
        let params: [(&str, Option<Range<usize>>); 4] = [
            ("segments", t.segments.as_ref().map(|v| v.span())),
            ("rings", t.rings.as_ref().map(|v| v.span())),
            ("major", t.major.as_ref().map(|v| v.span())),
            ("minor", t.minor.as_ref().map(|v| v.span())),
        ];
        let refuse_others = |allowed: &[&str], shape: &str| -> Result<()> {
            for (p, s) in &params {
                if let Some(s) = s {
                    if !allowed.contains(p) {
                        let help = if allowed.is_empty() {
                            format!("{shape} takes no parameters")
                        } else {
                            format!("{shape} takes {}", allowed.join(", "))
                        };
                        return Err(self.err(
                            s.clone(),
                            format!("`{p}` does not apply to {shape}"),
                            help,
                        ));
                    }
                }
            }
            Ok(())
        };
        let segments = |default: u32| -> Result<u32> {
            t.segments.as_ref().map_or(Ok(default), |v| {
                self.int_in(v, "segments", 3, i64::from(MAX_TESSELLATION))
                    .map(|x| x as u32)
            })
        };
        let rings = |default: u32| -> Result<u32> {
            t.rings.as_ref().map_or(Ok(default), |v| {
                self.int_in(v, "rings", 2, i64::from(MAX_TESSELLATION))
                    .map(|x| x as u32)
            })
        };
        match (&t.shape, &t.obj) {
            (Some(_), Some(o)) => Err(self.err(
                o.span(),
                "a mesh table has either `shape` or `obj`, not both",
                "remove one of them",
            )),
            (None, Some(o)) => {
                refuse_others(&[], "an .obj mesh")?;
                if !o.get_ref().to_ascii_lowercase().ends_with(".obj") {
                    return Err(self.err(
                        o.span(),
                        format!("`{}` does not end in .obj", o.get_ref()),
                        "obj = \"…\" takes a Wavefront .obj file, relative to the scene file",
                    ));
                }
                self.obj_path(o.get_ref(), o.span())
            }
            (Some(shape), None) => {
                let s = shape.get_ref().as_str();
                let mesh = match s {
                    "cube" | "plane" | "axes" => {
                        refuse_others(&[], s)?;
                        match s {
                            "cube" => BuiltinMesh::Cube,
                            "plane" => BuiltinMesh::Plane,
                            _ => BuiltinMesh::Axes,
                        }
                    }
                    "sphere" => {
                        refuse_others(&["segments", "rings"], s)?;
                        BuiltinMesh::Sphere {
                            segments: segments(32)?,
                            rings: rings(16)?,
                        }
                    }
                    "cylinder" | "cone" => {
                        refuse_others(&["segments"], s)?;
                        let segments = segments(32)?;
                        if s == "cylinder" {
                            BuiltinMesh::Cylinder { segments }
                        } else {
                            BuiltinMesh::Cone { segments }
                        }
                    }
                    "torus" => {
                        refuse_others(&["segments", "rings", "major", "minor"], s)?;
                        let radius = |v: &Option<Spanned<f64>>, what: &str, d: f64| {
                            v.as_ref().map_or(Ok(d), |v| {
                                self.number(v, what, |x| x > 0.0, "above 0")
                            })
                        };
                        BuiltinMesh::Torus {
                            major: radius(&t.major, "major", 0.35)? as f32,
                            minor: radius(&t.minor, "minor", 0.15)? as f32,
                            segments: segments(48)?,
                            rings: rings(24)?,
                        }
                    }
                    _ => {
                        return Err(self.err(
                            shape.span(),
                            format!("unknown shape `{s}`"),
                            format!("shape is one of {SHAPES}"),
                        ))
                    }
                };
                Ok(MeshSpec::Builtin(mesh))
            }
            (None, None) => Err(self.err(
                span,
                "a mesh table needs `shape` or `obj`",
                "write e.g. { shape = \"sphere\", segments = 32, rings = 16 } or { obj = \"model.obj\" }",
            )),
        }
    }
}
