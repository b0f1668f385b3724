//! `flipbook render`'s engine: a [`Renderer`] per scene (meshes built once, the vertex
//! stage per frame, the rasterizer from `crate::raster`) and a [`RenderJob`] that runs it
//! over frames.
//!
//! ```text
//! frame.rs    Scene → per frame: poses → clip-space draw list → raster → motion paths
//! frames.rs   frame ranges, frame lists, shards, the checked frame set
//! job.rs      threads, resume, atomic writes, the frame loop
//! preview.rs  preview GIF and contact sheet
//! error.rs    RenderError
//! gltf_draw.rs glTF nodes → world matrices and flat materials in the draw list
//! ```

mod error;
mod frame;
mod frames;
mod gltf_draw;
mod job;
mod preview;

pub use error::RenderError;
pub use frame::{RenderOptions, Renderer};
pub use frames::{parse_frame_list, FrameError, FrameRange, FrameSet, Shard};
pub use job::{JobReport, RenderJob};
