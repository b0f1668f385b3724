//! flipbook: a headless software renderer that turns keyframed animations into PNG frames,
//! plots Bezier and Catmull-Rom curves, and diffs images against golden PNGs.
//!
//! The modules follow the data flow:
//!
//! ```text
//! scene/  TOML → validated `Scene` (file, line and column in every error)
//! spline/ keys → value at time t (one generic de Casteljau / Catmull-Rom for
//!         numbers, vectors and quaternions)
//! anim    RBTs, channels, parent chains → world pose of every object at time t
//! texture/ PNG / JPEG → mip chains → filtered, wrapped samples
//! raster/ triangles → pixels (our own half-space rasterizer)
//! plot/   curves → tiny-skia
//! output/ PNG encoding, frame names, atomic writes
//! diff/   golden-image comparison
//! ```
//!
//! # Conventions
//!
//! - World and object frames are right-handed, `+y` up. The camera looks along its local
//!   `−z`, local `+y` is up, local `+x` is right.
//! - Quaternions are written `[w; x, y, z]` in the docs (Gortler's `[cos φ; sin φ k]`);
//!   in code they are `glam::DQuat` (stored `x, y, z, w`). `q` and `−q` are one rotation.
//! - A pose (RBT) maps a point `p` to `t + r·p`; world = parent ∘ local.
//! - Time is in seconds, `f64`. Frame `k` shows `start + k / fps`, computed directly.
//! - Pixel `(px, py)` has its origin at the top-left, `py` grows downward; a pixel's single
//!   sample sits at its centre `(px + 0.5, py + 0.5)`.
//! - Colours are 8-bit sRGB values used as they are (0–1 after dividing by 255): no gamma step.
//!
//! Source of the interpolation method: S. Gortler, *Foundations of 3D Computer Graphics*
//! (MIT Press, 2012), chapter 9.

mod anim;
mod diag;
mod diff;
pub mod gltf;
pub mod limits;
pub mod mesh;
mod output;
mod plot;
mod raster;
mod render;
mod scene;
mod spline;
mod texture;

pub use anim::*;
pub use diag::*;
pub use diff::*;
pub use output::*;
pub use plot::*;
pub use raster::*;
pub use render::*;
pub use scene::*;
pub use spline::*;
pub use texture::*;
