//! What a frame hands the rasterizer: clip-space vertices, triangles, materials, and the
//! viewport (image size, samples, clip distances).

use glam::{DVec4, Vec3};

use super::samples::SamplePattern;
use super::shade::Material;

/// A vertex after the vertex stage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vertex {
    /// Clip-space position (OpenGL convention; `w` is the distance in front of the eye).
    /// With an orthographic [`Viewport`], `(x, y)` is already in NDC, `w = 1` and `z` is the
    /// distance in front of the eye.
    pub clip: DVec4,
    /// World-space position, for the view vector.
    pub world: Vec3,
    /// World-space normal (need not be unit length; it is renormalised after interpolation).
    pub normal: Vec3,
}

/// A triangle of a draw list: vertex indices (counter-clockwise seen from its front),
/// its material, and whether back faces are culled (closed meshes) or drawn with the normal
/// flipped (open meshes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Triangle {
    /// Indices into [`DrawList::vertices`].
    pub v: [u32; 3],
    /// Index into [`DrawList::materials`].
    pub material: u32,
    /// Cull the back face (closed meshes) instead of drawing it with the normal flipped.
    pub cull_back: bool,
}

/// Everything one frame draws.
#[derive(Debug, Clone, Default)]
pub struct DrawList {
    /// Vertices after the vertex stage; clipping appends to them.
    pub vertices: Vec<Vertex>,
    /// Triangles in drawing order (ties in depth go to the earlier one).
    pub triangles: Vec<Triangle>,
    /// Materials the triangles index.
    pub materials: Vec<Material>,
}

/// Image size, samples and clip distances of a frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Viewport {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Near clip distance, above 0.
    pub near: f64,
    /// Far clip distance, beyond `near`; may be infinite (perspective only).
    pub far: f64,
    /// Orthographic projection: vertices carry their eye distance in `clip.z` (and `w = 1`),
    /// depth is affine in it and attributes interpolate affinely in screen space.
    pub orthographic: bool,
    /// Sample positions inside a pixel.
    pub pattern: SamplePattern,
}
