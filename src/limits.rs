//! Every limit flipbook refuses up front, defined once.
//!
//! The scene loader, the rasterizer, the job runner, the CLI and the diff all read these, so a
//! size that passes `flipbook check` also renders, and no layer allocates what another layer
//! would have refused. This module depends on nothing in the crate.

/// The largest image side flipbook makes or reads, in pixels (scene `width`/`height`,
/// `--size`, plot sizes). With the rasterizer's guard band, snapped coordinates stay under
/// 2¹⁷ px, so its edge functions fit an `i64`.
pub const MAX_SIDE: u32 = 16384;

/// The most pixels a rendered frame may have: 2²⁶ = 64 Mi (for example 8192 × 8192).
pub const MAX_PIXELS: u64 = 1 << 26;

/// The largest scene `fps`.
pub const MAX_FPS: f64 = 10_000.0;

/// The most frames a scene may have, and the most one job renders (a limit against typos
/// such as `fps = 24000000`).
pub const MAX_FRAMES: u64 = 10_000_000;

/// The most samples a pixel (the scene's `antialias`).
pub const MAX_SAMPLES: usize = 16;

/// The largest `segments` or `rings` of a built-in mesh.
pub const MAX_TESSELLATION: u32 = 1024;

/// The largest coordinate of a position or direction in a scene (poses are printed and
/// rendered in `f32`).
pub const MAX_COORDINATE: f64 = 1e12;

/// The largest key time, `start` or `end`, in seconds, in size.
pub const MAX_TIME: f64 = 1e9;

/// The largest image flipbook decodes for a comparison: 2²⁸ pixels (16384 × 16384). Larger
/// headers are refused before any pixel memory is allocated.
pub const MAX_DIFF_PIXELS: u64 = 1 << 28;

const _: () = assert!(MAX_PIXELS <= MAX_SIDE as u64 * MAX_SIDE as u64);
const _: () = assert!(MAX_DIFF_PIXELS == MAX_SIDE as u64 * MAX_SIDE as u64);
