//! The CPU triangle rasterizer and `flipbook render`'s job runner.
//!
//! ```text
//! mesh.rs      built-in meshes and OBJ files → indexed triangles (object space)
//! renderer.rs  Scene → per frame: poses → clip-space vertices (the vertex stage)
//! pipeline.rs  clip, cull, snap, bin, half-space rasterize, visibility buffer, shade, resolve
//! overlay.rs   motion paths drawn over the frame
//! job.rs       frame ranges, shards, threads, resume, preview GIF, contact sheet
//! ```
//!
//! Conventions (`../../shared/spec/rendering.md`): the camera looks along its local `−z`;
//! OpenGL-style clip space; pixel `(px, py)` has its origin top-left and its single sample at
//! `(px + ½, py + ½)`; colours are used as stored (no gamma); shading is Blinn-Phong.

mod job;
mod light;
pub(crate) mod material;
mod mesh;
mod overlay;
mod pipeline;
mod renderer;
#[cfg(test)]
mod tests;

pub use job::{FrameRange, FrameSet, JobReport, RenderJob, Shard, MAX_FRAMES};
pub use light::{LightKind, PunctualLight};
pub use material::{blinn_phong_terms, AlphaMode, Attributes, Surface, TextureRef};
pub use mesh::Mesh;
pub use pipeline::{
    blinn_phong, rasterize, visibility, world_at_centres, DrawList, Material, SamplePattern,
    Shading, Triangle, Vertex, Viewport, BACKGROUND, MAX_SAMPLES, SUB_BITS, TILE,
};
pub use renderer::{check_size, RenderError, RenderOptions, Renderer, MAX_PIXELS};
