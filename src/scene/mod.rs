//! Scene files: TOML → a validated [`Scene`].
//!
//! The model in `model.rs` is what the renderer and the plots read.

mod keys;
mod load;
#[cfg(test)]
mod load_tests;
mod mesh;
mod model;
mod objects;
mod raw;

#[cfg(test)]
mod fuzz;

pub use load::LoadError;
pub use model::{BuiltinMesh, Camera, Color, Light, MeshSpec, Object, RenderSettings, Scene};
