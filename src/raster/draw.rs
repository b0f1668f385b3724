//! What a frame hands the rasterizer: clip-space vertices, triangles, materials, and the
//! viewport (image size, samples, clip distances).

#![warn(missing_docs)]

use std::sync::Arc;

use glam::{DVec4, Vec2, Vec3, Vec4};

use super::material::Material;
use super::samples::SamplePattern;
use crate::texture::Texture;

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
    /// Texture coordinates `TEXCOORD_0` and `TEXCOORD_1` (read only by textured materials).
    pub uv: [Vec2; 2],
    /// Vertex colour, linear RGBA (read only by materials with `vertex_color`).
    pub color: Vec4,
}

impl Vertex {
    /// A vertex without texture coordinates (zero) or colour (white).
    #[must_use]
    pub fn new(clip: DVec4, world: Vec3, normal: Vec3) -> Vertex {
        Vertex {
            clip,
            world,
            normal,
            uv: [Vec2::ZERO; 2],
            color: Vec4::ONE,
        }
    }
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

/// Everything one frame draws. Triangles whose material blends ([`AlphaMode::Blend`]) are
/// composited after all the others, in draw-list order: the vertex stage puts them last,
/// sorted back to front.
///
/// [`AlphaMode::Blend`]: super::material::AlphaMode::Blend
#[derive(Debug, Clone, Default)]
pub struct DrawList {
    /// Vertices after the vertex stage; clipping appends to them.
    pub vertices: Vec<Vertex>,
    /// Triangles in drawing order (ties in depth go to the earlier one).
    pub triangles: Vec<Triangle>,
    /// Materials the triangles index.
    pub materials: Vec<Material>,
    /// The textures that materials' [`TextureRef`](super::material::TextureRef)s index
    /// (shared between frames).
    pub textures: Arc<Vec<Texture>>,
}

impl DrawList {
    /// An empty draw list with room for `vertices` and `triangles`, in the buffers this
    /// thread's last draw list gave back by [`DrawList::recycle`] if there is one (their
    /// capacity, not their contents: frames rendered one after another on a thread then
    /// allocate nothing).
    #[must_use]
    pub fn reusing(
        vertices: usize,
        triangles: usize,
        materials: Vec<Material>,
        textures: Arc<Vec<Texture>>,
    ) -> DrawList {
        let (v, t) = super::reuse::take(vertices, triangles);
        DrawList {
            vertices: v,
            triangles: t,
            materials,
            textures,
        }
    }

    /// Gives this draw list's vertex and triangle buffers back to this thread, for the
    /// next [`DrawList::reusing`].
    pub fn recycle(self) {
        super::reuse::keep(self.vertices, self.triangles);
    }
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
