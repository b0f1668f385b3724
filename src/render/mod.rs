//! `flipbook render`'s engine: a [`Renderer`] per scene (meshes built once, the vertex
//! stage per frame, the rasterizer from `crate::raster`) and a [`RenderJob`] that runs it
//! over frames.
//!
//! ```text
//! frame.rs    Scene → per frame: poses → clip-space draw list → raster → motion paths
//! frames.rs   frame lists (1-10, 1-3,5, 1-20:2, 1-20x2, A..B) and shards of them
//! paths.rs    motion paths in world space: the curve, frame dots, keys, Bezier handles
//! shard.rs    --shard I/N and --shard auto (Slurm, GitLab, CircleCI, Buildkite, Kubernetes)
//! job.rs      threads, resume, atomic writes, stale temporary files, the frame loop, the
//!             in-order video encode
//! preview.rs  preview GIF and contact sheet
//! error.rs    RenderError
//! gltf_draw.rs glTF nodes → world matrices and flat materials in the draw list
//! ```

mod error;
mod frame;
mod frames;
mod gltf_draw;
mod job;
mod paths;
mod preview;
mod shard;
#[cfg(test)]
mod texture_tests;

pub use error::RenderError;
pub use frame::{RenderOptions, Renderer};
pub use frames::{FrameError, FrameItem, FrameList, ShardLayout, ShardPart};
pub use job::{FrameOutcome, JobReport, RenderJob};
pub use shard::{resolve_shard, ResolvedShard, ShardArg, ShardError, SHARD_SYSTEMS};
