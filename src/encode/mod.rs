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
pub use pattern::{frame_size, scan_frames, FrameFile, NamePattern};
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

/// An encoding error. Every variant names the file it is about.
#[derive(Debug, thiserror::Error)]
pub enum EncodeError {
    /// The output's extension names no format.
    #[error("{}: unknown output extension: use .mp4 or .webm (through ffmpeg), .gif, or .apng/.png (animated PNG)", .0.display())]
    Extension(PathBuf),
    /// mp4/webm asked for, and no `ffmpeg` on PATH.
    #[error("{}: ffmpeg is not on PATH; it is needed for .{ext} output. Install it (Debian/Ubuntu: apt-get install ffmpeg; macOS: brew install ffmpeg), or write .gif or .apng, which need no ffmpeg", path.display())]
    NoFfmpeg {
        /// The output asked for.
        path: PathBuf,
        /// Its extension.
        ext: &'static str,
    },
    /// ffmpeg exited with an error.
    #[error("{}: ffmpeg failed ({status}); its messages:\n{stderr}", path.display())]
    Ffmpeg {
        /// The output.
        path: PathBuf,
        /// ffmpeg's exit status.
        status: String,
        /// The end of ffmpeg's standard error.
        stderr: String,
    },
    /// A frame size the codec cannot take.
    #[error("{}: a {width}×{height} video is more than {codec} can take ({limit}); render smaller (--size) or write .apng or .gif", path.display())]
    VideoSize {
        /// The output.
        path: PathBuf,
        /// Frame width.
        width: u32,
        /// Frame height.
        height: u32,
        /// The codec.
        codec: &'static str,
        /// Its limit, in words.
        limit: &'static str,
    },
    /// A setting the format cannot take.
    #[error("{}: {message}", path.display())]
    Setting {
        /// The output (or input) concerned.
        path: PathBuf,
        /// What is wrong and what to do.
        message: String,
    },
    /// A frame directory with no frame of the name pattern.
    #[error("{}: no frames named like `{pattern}`; render into it first, or give the pattern with --name", dir.display())]
    NoFrames {
        /// The directory.
        dir: PathBuf,
        /// The pattern, as written.
        pattern: String,
    },
    /// Frames missing from the numbering.
    #[error("{}: frames missing from the numbering: {missing}; render them, or pass --allow-gaps to hold the frame before each gap", dir.display())]
    Gaps {
        /// The directory.
        dir: PathBuf,
        /// The missing frames' names (the first few) and their count.
        missing: String,
    },
    /// A frame whose size differs from the first frame's.
    #[error("{}: is {width}×{height}, but {} is {first_w}×{first_h}; every frame of one video has the same size", path.display(), first.display())]
    Size {
        /// The frame that differs.
        path: PathBuf,
        /// Its width.
        width: u32,
        /// Its height.
        height: u32,
        /// The first frame.
        first: PathBuf,
        /// The first frame's width.
        first_w: u32,
        /// The first frame's height.
        first_h: u32,
    },
    /// A bad `--name` pattern: the pattern and what is wrong.
    #[error("--name `{0}`: {1}")]
    Pattern(String, &'static str),
    /// A frame that cannot be decoded.
    #[error("{}: cannot read the frame", path.display())]
    Decode {
        /// The frame.
        path: PathBuf,
        /// The cause.
        #[source]
        source: crate::output::PngError,
    },
    /// A frame whose PNG header cannot be read.
    #[error("{}: cannot read the frame's PNG header", path.display())]
    Header {
        /// The frame.
        path: PathBuf,
        /// The cause.
        #[source]
        source: crate::output::PngError,
    },
    /// The GIF encoder failed.
    #[error("{}: writing the GIF failed", path.display())]
    Gif {
        /// The output.
        path: PathBuf,
        /// The cause.
        #[source]
        source: ::gif::EncodingError,
    },
    /// The APNG encoder failed.
    #[error("{}: writing the animated PNG failed", path.display())]
    Png {
        /// The output.
        path: PathBuf,
        /// The cause.
        #[source]
        source: png::EncodingError,
    },
    /// Reading or writing a file failed.
    #[error("{}", path.display())]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
}
