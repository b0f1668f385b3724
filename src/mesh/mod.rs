//! Meshes built from surface descriptions: Bezier patches (`.bpt` files or inline control
//! points) tessellated into welded triangle meshes.
//!
//! ```text
//! bpt.rs    the .bpt text format → patches (file, line and column in every error)
//! patch.rs  patches → a welded, consistently oriented triangle mesh
//! ```

mod bpt;
mod patch;

pub use bpt::{parse_bpt, MAX_PATCHES};
pub use patch::{patch_mesh, DEFAULT_SUBDIVISIONS, MAX_SUBDIVISIONS};
