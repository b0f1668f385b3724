//! `KHR_texture_transform`: the affine map of a texture's UVs.

use glam::Vec2;

/// `KHR_texture_transform`: `uv' = offset + R(rotation) · (scale ⊙ uv)` with
///
/// ```text
/// u' = ox + cos θ · sx·u + sin θ · sy·v
/// v' = oy − sin θ · sx·u + cos θ · sy·v
/// ```
///
/// the extension's `translation · rotation · scale` (its GLSL listing is column-major; this
/// is the matrix that its examples and the implementations it lists use: θ turns the UVs
/// counter-clockwise as seen with `v` pointing down, i.e. the image clockwise).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UvTransform {
    /// Rows of the 2 × 2 linear part: `u' = m[0]·u + m[1]·v + offset.x`,
    /// `v' = m[2]·u + m[3]·v + offset.y`.
    m: [f32; 4],
    offset: Vec2,
}

impl Default for UvTransform {
    fn default() -> UvTransform {
        UvTransform::IDENTITY
    }
}

impl UvTransform {
    /// `uv' = uv`.
    pub const IDENTITY: UvTransform = UvTransform {
        m: [1.0, 0.0, 0.0, 1.0],
        offset: Vec2::ZERO,
    };

    /// The transform of the extension's `offset`, `rotation` (radians) and `scale`.
    #[must_use]
    pub fn new(offset: [f32; 2], rotation: f32, scale: [f32; 2]) -> UvTransform {
        let (s, c) = rotation.sin_cos();
        UvTransform {
            m: [c * scale[0], s * scale[1], -s * scale[0], c * scale[1]],
            offset: Vec2::from(offset),
        }
    }

    /// Whether this is the identity (no work to do).
    #[inline]
    #[must_use]
    pub fn is_identity(&self) -> bool {
        *self == UvTransform::IDENTITY
    }

    /// The transformed coordinate.
    #[inline]
    #[must_use]
    pub fn apply(&self, uv: Vec2) -> Vec2 {
        self.apply_linear(uv) + self.offset
    }

    /// The linear part only: how a UV derivative transforms.
    #[inline]
    #[must_use]
    pub fn apply_linear(&self, d: Vec2) -> Vec2 {
        Vec2::new(
            self.m[0] * d.x + self.m[1] * d.y,
            self.m[2] * d.x + self.m[3] * d.y,
        )
    }
}
