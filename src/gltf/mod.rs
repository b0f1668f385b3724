//! glTF 2.0 files: reading (`.gltf`, `.glb`, buffers), accessors, animations as spline
//! channels, nodes and world matrices, meshes and cameras.
//!
//! ```text
//! file.rs       bytes → JSON root + buffers (GLB chunks, data: URIs, files beside the asset)
//! raw.rs        the JSON as serde reads it
//! accessor.rs   accessor → f64 numbers (component types, normalized, stride, sparse)
//! animation.rs  samplers → spline channels (STEP, LINEAR, CUBICSPLINE)
//! mesh.rs       primitives → triangles with their attributes
//! model.rs      the selected scene: nodes, names, local and world transforms, cameras
//! material.rs   materials, textures, samplers, images → shading materials, decoded textures
//! light.rs      KHR_lights_punctual → punctual lights placed by their nodes
//! select.rs     picking animations, scenes and cameras by name or index; camera checks
//! trs.rs        T, R, S and matrix decomposition
//! deform.rs     skins, JOINTS_n/WEIGHTS_n and morph targets, read and checked
//! deformed.rs   which nodes deform their mesh, and the deformed vertices at a time
//! weights.rs    `weights` samplers → one scalar channel per morph target
//! compressed/   decoders of compressed buffer views, meshes and images (meshopt, …)
//! ```

mod accessor;
mod animation;
mod compressed;
mod deform;
mod deformed;
mod error;
mod file;
mod light;
mod material;
mod mesh;
mod model;
mod raw;
mod select;
mod trs;
mod validate;
mod weights;

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_input;

pub use accessor::{decode, Decoded};
pub use animation::{eval_at_frame, RotationChannel, SamplerMode, VecChannel};
pub use deform::{MeshDeform, PrimitiveDeform};
pub use deformed::{DeformScratch, Deformation, Space};
pub use error::{GltfError, GltfErrorKind};
pub use file::{is_gltf, Document, MAX_BYTES};
pub use light::{node_light, place, read_lights, RawLight, RawSpot};
pub use material::{MaterialError, MaterialSource, MaterialTable, RawImage};
pub use mesh::{MeshData, Primitive};
pub use model::{decompose, Local, Model, Node, Projection, Selection, Trs};
pub use weights::WeightsTrack;
