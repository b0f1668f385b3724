//! The CPU triangle rasterizer: camera, clipping, half-space rasterization with a top-left
//! fill rule, depth buffer, Blinn-Phong shading, supersampling.
//!
//! OWNER: issue 3.

#[doc(hidden)]
pub struct RasterPlaceholder;
