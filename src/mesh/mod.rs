//! Triangle meshes in object space: the built-in shapes, imported files and Bezier patches.
//!
//! ```text
//! builtin.rs  BuiltinMesh and the one table of shapes: names, parameters, limits, defaults
//! shapes.rs   the geometry of each built-in (centred on the origin, counter-clockwise
//!             seen from outside)
//! obj.rs      Wavefront OBJ files
//! bpt.rs      the .bpt text format → Bezier patches (file, line and column in every error)
//! patch.rs    Bezier patches → a welded, watertight, consistently oriented triangle mesh
//! ```
//!
//! Adding a built-in shape touches `builtin.rs` (its variant, its row in [`SHAPES`] and its
//! arm in [`Mesh::builtin`]) and `shapes.rs` (its geometry); the scene loader reads the table.

mod bpt;
mod builtin;
mod obj;
mod patch;
mod shapes;
#[cfg(test)]
mod tests;

use glam::{Vec2, Vec3};

pub use bpt::{parse_bpt, MAX_PATCHES};
pub use builtin::{BuiltinMesh, Param, ParamKind, Shape, SHAPES};
pub use obj::MeshError;
pub use patch::{patch_mesh, DEFAULT_SUBDIVISIONS, MAX_SUBDIVISIONS};

/// An indexed triangle mesh in object space.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// One per position, unit length.
    pub normals: Vec<Vec3>,
    /// Counter-clockwise seen from the side the normals point to.
    pub triangles: Vec<[u32; 3]>,
    /// Closed meshes are drawn with back faces culled; open ones (plane, OBJ files) are
    /// two-sided: a back face is drawn with its normal flipped.
    pub closed: bool,
    /// Texture coordinates, one per position (`(0, 0)` is the image's top-left corner, `v`
    /// runs down it); empty: the mesh has none (Bezier patches, OBJ files without `vt`).
    /// The built-in shapes' layouts are documented on their constructors and in the README.
    pub uvs: Vec<Vec2>,
    /// Colours of parts (the axes gizmo); empty: the whole mesh has the object's colour.
    pub palette: Vec<Vec3>,
    /// Per triangle, an index into `palette` (empty when `palette` is).
    pub tri_palette: Vec<u8>,
}

impl Mesh {
    pub(crate) fn empty(closed: bool) -> Mesh {
        Mesh {
            positions: Vec::new(),
            normals: Vec::new(),
            triangles: Vec::new(),
            uvs: Vec::new(),
            closed,
            palette: Vec::new(),
            tri_palette: Vec::new(),
        }
    }
}
