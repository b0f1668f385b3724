//! Scene files: TOML → a validated [`Scene`].
//!
//! The model in `model.rs` is what the renderer and the plots read.

mod gltf;
mod keys;
mod load;
#[cfg(test)]
mod load_tests;
mod mesh;
mod model;
mod objects;
mod raw;
mod rows;

#[cfg(test)]
mod fuzz;

pub use gltf::SceneOptions;
pub use load::LoadError;
pub use model::{
    BuiltinMesh, Camera, CameraProjection, Color, Light, MeshSpec, ModelInstance, Object,
    RenderSettings, Scene,
};
pub use rows::{PoseRow, PoseSpace};
