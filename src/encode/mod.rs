//! Frames → one file: animated PNG and GIF in pure Rust, mp4 (H.264) and webm (VP9) through
//! an `ffmpeg` executable on `PATH` that reads raw RGB frames from a pipe.
//!
//! Every output is written to a temporary name beside it and renamed when complete, so a
//! failed or killed encode never leaves a partial file under the final name.

mod apng;
mod ffmpeg;
mod ordered;
mod pattern;
mod quantize;
mod timing;
mod writer;

use std::path::PathBuf;

pub use ffmpeg::{check_video_size, concat_videos};
pub use ordered::run_in_order;
pub use pattern::{scan_frames, FrameFile, NamePattern};
pub use timing::{rational, spread_delays};
pub use writer::{Prepared, Preparer, VideoWriter};

/// The container an output path asks for (by its extension).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VideoFormat {
    /// `.mp4`: H.264, yuv420p, through ffmpeg.
    Mp4,
    /// `.webm`: VP9, yuv420p, through ffmpeg.
    Webm,
    /// `.gif`: 256 colours a frame (NeuQuant), pure Rust.
    Gif,
    /// `.apng` or `.png`: animated PNG, lossless, pure Rust.
    Apng,
}

impl VideoFormat {
    /// The format of `path`, from its extension (case-insensitive).
    pub fn from_path(path: &std::path::Path) -> Result<VideoFormat, EncodeError> {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase())
            .unwrap_or_default();
        match ext.as_str() {
            "mp4" => Ok(VideoFormat::Mp4),
            "webm" => Ok(VideoFormat::Webm),
            "gif" => Ok(VideoFormat::Gif),
            "apng" | "png" => Ok(VideoFormat::Apng),
            _ => Err(EncodeError::Extension(path.to_path_buf())),
        }
    }

    /// True for the formats written by ffmpeg.
    #[must_use]
    pub fn needs_ffmpeg(self) -> bool {
        matches!(self, VideoFormat::Mp4 | VideoFormat::Webm)
    }
}

/// How to encode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VideoSettings {
    /// Frames per second (> 0).
    pub fps: f64,
    /// Constant rate factor for mp4 (0–51, default 23) and webm (0–63, default 31); lower is
    /// better and larger.
    pub crf: Option<u8>,
    /// GIF and APNG: loop forever (otherwise play once).
    pub looping: bool,
    /// GIF: Floyd–Steinberg dithering against the frame's palette.
    pub dither: bool,
    /// Make the file durable (fsync) before it is renamed into place.
    pub fsync: bool,
}

/// An encoding error.
#[derive(Debug, thiserror::Error)]
pub enum EncodeError {
    #[error("{}: unknown output extension: use .mp4 or .webm (through ffmpeg), .gif, or .apng/.png (animated PNG)", .0.display())]
    Extension(PathBuf),
    #[error("{}: ffmpeg is not on PATH; it is needed for .{ext} output. Install it (Debian/Ubuntu: apt-get install ffmpeg; macOS: brew install ffmpeg), or write .gif or .apng, which need no ffmpeg", path.display())]
    NoFfmpeg { path: PathBuf, ext: &'static str },
    #[error("{}: ffmpeg failed ({status}); its messages:\n{stderr}", path.display())]
    Ffmpeg {
        path: PathBuf,
        status: String,
        stderr: String,
    },
    #[error("{}: a {width}×{height} video is more than {codec} can take ({limit}); render smaller (--size) or write .apng or .gif", path.display())]
    VideoSize {
        path: PathBuf,
        width: u32,
        height: u32,
        codec: &'static str,
        limit: &'static str,
    },
    #[error("{}: {message}", path.display())]
    Setting { path: PathBuf, message: String },
    #[error("{}: no frames named like `{pattern}`; render into it first, or give the pattern with --name", dir.display())]
    NoFrames { dir: PathBuf, pattern: String },
    #[error("{}: frames missing from the numbering: {missing}; render them, or pass --allow-gaps to hold the frame before each gap", dir.display())]
    Gaps { dir: PathBuf, missing: String },
    #[error("{}: is {width}×{height}, but {} is {first_w}×{first_h}; every frame of one video has the same size", path.display(), first.display())]
    Size {
        path: PathBuf,
        width: u32,
        height: u32,
        first: PathBuf,
        first_w: u32,
        first_h: u32,
    },
    #[error("--name `{0}`: {1}")]
    Pattern(String, &'static str),
    #[error("{}: cannot read the frame", path.display())]
    Decode {
        path: PathBuf,
        #[source]
        source: image::ImageError,
    },
    #[error("{}: writing the GIF failed", path.display())]
    Gif {
        path: PathBuf,
        #[source]
        source: ::gif::EncodingError,
    },
    #[error("{}: writing the animated PNG failed", path.display())]
    Png {
        path: PathBuf,
        #[source]
        source: png::EncodingError,
    },
    #[error("{}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}
