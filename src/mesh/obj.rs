//! Wavefront OBJ files → [`Mesh`].

use std::path::{Path, PathBuf};

use glam::{Vec2, Vec3};

use super::Mesh;

/// Why a mesh file cannot be used. Every message names the file.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    /// The file cannot be read.
    #[error("{}: cannot read the mesh file", path.display())]
    Read {
        /// The mesh file.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    #[error(
        "{}: not a valid Wavefront OBJ file; faces must index existing `v` lines",
        path.display()
    )]
    /// The file is not valid OBJ.
    Parse {
        /// The mesh file.
        path: PathBuf,
        /// The cause.
        #[source]
        source: tobj::LoadError,
    },
    /// A vertex is not finite.
    #[error("{}: object `{object}` has a vertex that is not a finite number", path.display())]
    NotFinite {
        /// The mesh file.
        path: PathBuf,
        /// The OBJ object.
        object: String,
    },
    /// A face indexes a vertex that does not exist.
    #[error(
        "{}: object `{object}` has a face with a vertex index past its {count} vertices",
        path.display()
    )]
    IndexPastEnd {
        /// The mesh file.
        path: PathBuf,
        /// The OBJ object.
        object: String,
        /// Its vertex count.
        count: usize,
    },
    /// The file has no face.
    #[error(
        "{}: the file has no faces (`f` lines); a mesh needs at least one triangle",
        path.display()
    )]
    NoFaces {
        /// The mesh file.
        path: PathBuf,
    },
}

impl Mesh {
    /// Loads a Wavefront OBJ file: every object in it, polygons triangulated, normals from
    /// the file or, when it has none, flat face normals (as Blender and three.js do).
    /// Drawn two-sided, since an OBJ file need not be closed.
    ///
    /// Texture coordinates come from the file's `vt` lines, turned to flipbook's convention
    /// (OBJ's `v` runs up from the image's bottom edge: `v = 1 − vt_v`). A file in which any
    /// object has no `vt` for its vertices has no coordinates at all ([`Mesh::uvs`] empty).
    pub fn load_obj(path: &Path) -> Result<Mesh, MeshError> {
        let path_buf = || path.to_path_buf();
        std::fs::metadata(path).map_err(|source| MeshError::Read {
            path: path_buf(),
            source,
        })?;
        let opts = tobj::LoadOptions {
            triangulate: true,
            single_index: true,
            ..Default::default()
        };
        let (models, _materials) =
            tobj::load_obj(path, &opts).map_err(|source| MeshError::Parse {
                path: path_buf(),
                source,
            })?;
        let mut m = Mesh::empty(false);
        let mut all_uvs = true;
        for model in &models {
            let mesh = &model.mesh;
            let count = mesh.positions.len() / 3;
            let pos: Vec<Vec3> = mesh
                .positions
                .chunks_exact(3)
                .map(|c| Vec3::new(c[0], c[1], c[2]))
                .collect();
            if pos.iter().any(|p| !p.is_finite()) {
                return Err(MeshError::NotFinite {
                    path: path_buf(),
                    object: model.name.clone(),
                });
            }
            let has_normals = mesh.normals.len() == mesh.positions.len();
            let has_uvs = mesh.texcoords.len() == 2 * count;
            all_uvs &= has_uvs;
            for tri in mesh.indices.chunks_exact(3) {
                if tri.iter().any(|&i| i as usize >= count) {
                    return Err(MeshError::IndexPastEnd {
                        path: path_buf(),
                        object: model.name.clone(),
                        count,
                    });
                }
                let p = [0, 1, 2].map(|k| pos[tri[k] as usize]);
                let face = (p[1] - p[0]).cross(p[2] - p[0]);
                if face.length_squared() == 0.0 {
                    continue;
                }
                let base = m.positions.len() as u32;
                for k in 0..3 {
                    let i = tri[k] as usize;
                    m.positions.push(p[k]);
                    let n = if has_normals {
                        let n = Vec3::new(
                            mesh.normals[3 * i],
                            mesh.normals[3 * i + 1],
                            mesh.normals[3 * i + 2],
                        );
                        n.try_normalize().unwrap_or(face.normalize())
                    } else {
                        face.normalize()
                    };
                    m.normals.push(n);
                    if has_uvs {
                        let t = &mesh.texcoords[2 * i..2 * i + 2];
                        m.uvs.push(Vec2::new(t[0], 1.0 - t[1]));
                    }
                }
                m.triangles.push([base, base + 1, base + 2]);
            }
        }
        if m.triangles.is_empty() {
            return Err(MeshError::NoFaces { path: path_buf() });
        }
        if !all_uvs || m.uvs.iter().any(|t| !t.is_finite()) {
            m.uvs.clear();
        }
        Ok(m)
    }
}
