//! Scene files: TOML → a validated [`Scene`].
//!
//! The model in `model.rs` is what the renderer and the plots read.

mod arcball;
mod gltf;
mod keys;
mod load;
#[cfg(test)]
mod load_tests;
mod mesh;
mod model;
mod objects;
mod patches;
mod raw;
mod rows;
#[cfg(test)]
mod surface_tests;
mod texture;
#[cfg(test)]
mod texture_tests;

#[cfg(test)]
mod fuzz;

pub use arcball::{arcball_drag, arcball_key, arcball_point};
pub use gltf::SceneOptions;
pub use load::LoadError;
pub use model::{
    BuiltinMesh, Camera, CameraProjection, Color, Light, MeshSpec, ModelInstance, Object,
    ObjectTexture, RenderSettings, Scene,
};
pub use rows::{PoseRow, PoseSpace};
