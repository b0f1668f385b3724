//! The CPU triangle rasterizer: clip-space triangles in, an RGB image out.
//!
//! ```text
//! pipeline.rs  the rasterizer's driver and design; its stages:
//!   draw.rs      what a frame hands the rasterizer (vertices, triangles, viewport)
//!   samples.rs   sample patterns
//!   clip.rs      homogeneous clipping, back-face culling
//!   setup.rs     projection, snapping, top-left rule, gradients
//!   interpolate.rs  perspective-correct weights, attributes, runs interpolated side by side
//!   bin.rs       binning into 32×32 tiles; the edge functions (one constructor)
//!   tile.rs      the half-space tile rasterizer (visibility buffer)
//!   shade/       Blinn-Phong: the scalar oracle, the one lane kernel, the edge batch
//!   resolve.rs   per-pixel shading of distinct triangles, averaging, rounding
//!   dispatch.rs  runtime sample count → const-generic instance
//!   reuse.rs     a frame's buffers kept by its thread for the next frame
//! overlay.rs   motion paths over the frame: depth-tested, antialiased, a dot per frame, keys
//! ```
//!
//! The instruction set the tile loop runs with, and its lane types, are `crate::simd`'s.
//!
//! Conventions: the camera looks along its local `−z`; OpenGL-style clip space; pixel
//! `(px, py)` has its origin top-left and its single sample at `(px + ½, py + ½)`; colours
//! are used as stored (no gamma); shading is Blinn-Phong.

// Lane, sample and edge loops index several arrays in step; iterators would hide that.
#![allow(clippy::needless_range_loop)]

mod bin;
mod clip;
#[cfg(test)]
mod coverage_tests;
mod dispatch;
mod draw;
mod interpolate;
mod light;
mod material;
#[cfg(test)]
mod material_tests;
pub(crate) mod overlay;
mod pipeline;
mod resolve;
mod reuse;
mod samples;
mod setup;
mod shade;
#[cfg(test)]
mod tests;
mod tile;

pub use draw::{DrawList, Triangle, Vertex, Viewport};
pub use light::{LightKind, PunctualLight};
pub use material::{blinn_phong_terms, AlphaMode, Attributes, Material, TextureRef};
pub use pipeline::{rasterize, rasterize_with_depth, recycle_image};
#[cfg(test)]
use pipeline::{visibility, world_at_centres};
pub use samples::SamplePattern;
pub use setup::SUB_BITS;
pub use shade::{blinn_phong, Shading, Surface};
pub use tile::{BACKGROUND, TILE};
