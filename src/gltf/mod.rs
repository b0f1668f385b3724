//! glTF 2.0 files: materials, textures and lights for the shading stage.
//!
//! ```text
//! material.rs   materials, textures, samplers, images → shading materials, decoded textures
//! light.rs      KHR_lights_punctual → punctual lights placed by their nodes
//! ```

#![warn(missing_docs)]

mod light;
mod material;

pub use light::{node_light, place, read_lights, RawLight, RawSpot};
pub use material::{MaterialError, MaterialSource, MaterialTable, RawImage};
