//! Textures: image bytes → decoded mip chains → filtered samples.
//!
//! ```text
//! color.rs    the sRGB transfer function (decode for colour textures, encode for frames)
//! image.rs    PNG / JPEG → 8-bit RGBA mip chain, size limits
//! sampler.rs  wrap modes, nearest / bilinear / trilinear filtering of lanes
//!   lod.rs    the level of detail from UV derivatives, and the mip levels it picks
//! transform.rs  KHR_texture_transform
//!
//! The eight-lane filter's AVX2 kernel (the same bits) is `simd/texture_avx2.rs`, with the
//! crate's other intrinsics.
//! ```
//!
//! UV `(0, 0)` is the top-left corner of the image and `(1, 1)` its bottom-right corner,
//! as glTF defines it. Samples are linear RGBA in 0–1.

#![warn(missing_docs)]
// Lane loops index several arrays by one lane number, as in the rasterizer.
#![allow(clippy::needless_range_loop)]

mod color;
mod image;
mod sampler;
mod transform;

pub(crate) use color::ENCODE8;
pub use color::{encode_srgb8, linear_to_srgb, srgb_to_linear};
pub use image::{check_texture_size, ColorSpace, Texture, TextureError};
pub(crate) use sampler::{floor_index_bits, UvLanes, LOG2_SERIES};
pub use sampler::{Filter, Sampler, Wrap};
pub use transform::UvTransform;
