//! Scene files: TOML → a validated [`Scene`].
//!
//! OWNER: issue 2 (loader). The model in `model.rs` is what the renderer and the plots read.

mod gltf;
mod keys;
mod load;
#[cfg(test)]
mod load_tests;
mod mesh;
mod model;
mod raw;
mod rows;

#[cfg(test)]
mod fuzz;

pub use gltf::{SceneOptions, AUTO_DIRECTION, AUTO_FILL, AUTO_FOV_DEGREES};
pub use load::LoadError;
pub use model::*;
pub use rows::{PoseRow, PoseSpace};
