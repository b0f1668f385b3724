//! Checking `mesh = …`: built-in names, `.obj` paths and tessellation tables. The shapes,
//! their parameters, limits and defaults come from the one table in `crate::mesh`.

use std::ops::Range;
use std::path::{Path, PathBuf};

use toml::Spanned;

use super::load::{Loader, Result};
use super::raw;
use super::MeshSpec;
use crate::limits::MAX_TESSELLATION;
use crate::mesh::{ParamKind, Shape};

impl Loader<'_> {
    pub(super) fn mesh(&self, m: &Spanned<raw::Mesh>) -> Result<MeshSpec> {
        match m.get_ref() {
            raw::Mesh::Name(name) => {
                if name.to_ascii_lowercase().ends_with(".obj") {
                    return self.obj_path(name, m.span());
                }
                match Shape::find(name) {
                    Some(shape) => Ok(MeshSpec::Builtin(shape.default_mesh())),
                    None => Err(self.err(
                        m.span(),
                        format!("unknown mesh `{name}`"),
                        format!(
                            "use a built-in mesh ({}) or a path ending in .obj",
                            Shape::names()
                        ),
                    )),
                }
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
        if let Some(p) = &t.patches {
            let other = t.shape.as_ref().or(t.obj.as_ref());
            if let Some(o) = other {
                return Err(self.err(
                    o.span(),
                    "a mesh table has one of `shape`, `obj` or `patches`",
                    "remove all but one of them",
                ));
            }
            return self.patch_mesh(t, p);
        }
        for (name, v) in [
            ("subdivisions", t.subdivisions.as_ref().map(|v| v.span())),
            ("degree", t.degree.as_ref().map(|v| v.span())),
        ] {
            if let Some(s) = v {
                return Err(self.err(
                    s,
                    format!("`{name}` applies only to patch meshes"),
                    "add patches = \"file.bpt\" (or inline patches), or remove it",
                ));
            }
        }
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
                let Some(sh) = Shape::find(s) else {
                    return Err(self.err(
                        shape.span(),
                        format!("unknown shape `{s}`"),
                        format!("shape is one of {}", Shape::names()),
                    ));
                };
                let keys: Vec<&str> = sh.params.iter().map(|p| p.key).collect();
                refuse_others(&keys, s)?;
                let mut values = Vec::with_capacity(sh.params.len());
                for p in sh.params {
                    let v = match p.kind {
                        ParamKind::Count { min } => {
                            let given = match p.key {
                                "segments" => &t.segments,
                                _ => &t.rings,
                            };
                            given.as_ref().map_or(Ok(p.default), |v| {
                                self.int_in(v, p.key, i64::from(min), i64::from(MAX_TESSELLATION))
                                    .map(|x| x as f64)
                            })?
                        }
                        ParamKind::Radius => {
                            let given = match p.key {
                                "major" => &t.major,
                                _ => &t.minor,
                            };
                            given.as_ref().map_or(Ok(p.default), |v| {
                                self.number(v, p.key, |x| x > 0.0, "above 0")
                            })?
                        }
                    };
                    values.push(v);
                }
                Ok(MeshSpec::Builtin(sh.make(&values)))
            }
            (None, None) => Err(self.err(
                span,
                "a mesh table needs `shape`, `obj` or `patches`",
                "write e.g. { shape = \"sphere\", segments = 32, rings = 16 }, { obj = \"model.obj\" } or { patches = \"teapot.bpt\" }",
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use crate::diag::SourceError;
    use crate::mesh::{BuiltinMesh, Shape, SHAPES};
    use crate::scene::{MeshSpec, Scene};

    fn mesh_of(value: &str) -> Result<MeshSpec, SourceError> {
        let src = format!("[[object]]\nname = \"a\"\nmesh = {value}\n");
        Scene::parse(&src, Path::new("test.toml")).map(|s| s.objects()[0].mesh.clone())
    }

    #[test]
    fn names_and_tables_give_the_table_defaults() {
        for shape in SHAPES {
            let want = MeshSpec::Builtin(shape.default_mesh());
            assert_eq!(mesh_of(&format!("\"{}\"", shape.name)).unwrap(), want);
            let table = format!("{{ shape = \"{}\" }}", shape.name);
            assert_eq!(mesh_of(&table).unwrap(), want, "{table}");
        }
        assert_eq!(
            Shape::find("torus").unwrap().default_mesh(),
            BuiltinMesh::Torus {
                major: 0.35,
                minor: 0.15,
                segments: 48,
                rings: 24
            }
        );
    }

    #[test]
    fn parameters_are_checked_against_the_table() {
        assert_eq!(
            mesh_of("{ shape = \"sphere\", segments = 5, rings = 2 }").unwrap(),
            MeshSpec::Builtin(BuiltinMesh::Sphere {
                segments: 5,
                rings: 2
            })
        );
        // A torus needs three rings around its tube: two are refused at the value, not
        // clamped.
        let e = mesh_of("{ shape = \"torus\", rings = 2 }").unwrap_err();
        assert_eq!((e.line, e.column), (3, 35), "{e:?}");
        assert!(e.message.contains("rings = 2"), "{e:?}");
        assert!(e.help.unwrap().contains("from 3 to 1024"));
        let e = mesh_of("{ shape = \"cone\", rings = 4 }").unwrap_err();
        assert!(
            e.message.contains("`rings` does not apply to cone"),
            "{e:?}"
        );
        let e = mesh_of("{ shape = \"torus\", minor = 0 }").unwrap_err();
        assert!(e.message.contains("minor"), "{e:?}");
    }
}
