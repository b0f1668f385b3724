//! One writer for every output format: frames are prepared (in parallel, any order), then
//! pushed in order.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use super::ffmpeg::Ffmpeg;
use super::{apng, quantize as gifq, EncodeError, VideoFormat, VideoSettings};
use crate::limits::MAX_ENCODE_FPS;
use crate::output::Image;

/// A frame ready to be pushed: RGB bytes, or a quantized and compressed GIF frame.
pub struct Prepared {
    width: u32,
    height: u32,
    data: Data,
}

enum Data {
    Rgb(Vec<u8>),
    Gif(::gif::Frame<'static>),
}

/// Makes frames ready for a [`VideoWriter`] (GIF: palette and LZW), from many threads at
/// once.
#[derive(Debug, Clone, Copy)]
pub struct Preparer {
    format: VideoFormat,
    width: u32,
    height: u32,
    dither: bool,
}

impl Preparer {
    /// The frame, ready to push.
    #[must_use]
    pub fn prepare(&self, img: &Image) -> Prepared {
        let rgb = img.to_rgb8_pixels();
        let fits = img.width == self.width && img.height == self.height;
        let data = if self.format == VideoFormat::Gif && fits {
            Data::Gif(gifq::prepare(&rgb, img.width, img.height, self.dither))
        } else {
            Data::Rgb(rgb)
        };
        Prepared {
            width: img.width,
            height: img.height,
            data,
        }
    }
}

enum Sink {
    Apng(png::Writer<BufWriter<File>>),
    Gif(::gif::Encoder<BufWriter<File>>),
    Ffmpeg(Ffmpeg),
}

/// An output being written. Dropped before [`VideoWriter::finish`], it removes its partial
/// file.
pub struct VideoWriter {
    sink: Option<Sink>,
    format: VideoFormat,
    settings: VideoSettings,
    path: PathBuf,
    tmp: PathBuf,
    width: u32,
    height: u32,
    frames: u64,
    /// Frame slots shown so far (a frame before a gap lasts several).
    slots: u64,
    /// A second handle on the temporary file (APNG, GIF), to make it durable.
    file: Option<File>,
}

impl VideoWriter {
    /// Starts writing `path` (format from its extension) for `frames` frames of
    /// `width × height`.
    pub fn create(
        path: &Path,
        settings: VideoSettings,
        width: u32,
        height: u32,
        frames: u64,
    ) -> Result<VideoWriter, EncodeError> {
        let format = VideoFormat::from_path(path)?;
        Self::check(path, format, &settings)?;
        let tmp = crate::temp_path(path);
        let io = |source| EncodeError::Io {
            path: path.to_path_buf(),
            source,
        };
        let mut kept = None;
        let mut file = || -> std::io::Result<BufWriter<File>> {
            let f = File::create(&tmp)?;
            kept = Some(f.try_clone()?);
            Ok(BufWriter::with_capacity(1 << 16, f))
        };
        let sink = match format {
            VideoFormat::Apng => {
                let n = u32::try_from(frames).map_err(|_| EncodeError::Setting {
                    path: path.to_path_buf(),
                    message: format!("{frames} frames: more than an APNG holds"),
                })?;
                let w = file().map_err(io)?;
                Sink::Apng(apng::start(w, width, height, n, settings.looping).map_err(
                    |source| EncodeError::Png {
                        path: path.to_path_buf(),
                        source,
                    },
                )?)
            }
            VideoFormat::Gif => {
                let gif_err = |source| EncodeError::Gif {
                    path: path.to_path_buf(),
                    source,
                };
                let w = file().map_err(io)?;
                let mut enc =
                    ::gif::Encoder::new(w, width as u16, height as u16, &[]).map_err(gif_err)?;
                if settings.looping {
                    enc.set_repeat(::gif::Repeat::Infinite).map_err(gif_err)?;
                }
                Sink::Gif(enc)
            }
            VideoFormat::Mp4 | VideoFormat::Webm => {
                Sink::Ffmpeg(Ffmpeg::start(path, format, &settings, width, height)?)
            }
        };
        Ok(VideoWriter {
            sink: Some(sink),
            format,
            settings,
            path: path.to_path_buf(),
            tmp,
            width,
            height,
            frames: 0,
            slots: 0,
            file: kept,
        })
    }

    /// Refuses settings the format cannot take, before anything is written.
    pub fn check(
        path: &Path,
        format: VideoFormat,
        settings: &VideoSettings,
    ) -> Result<(), EncodeError> {
        let bad = |message: String| {
            Err(EncodeError::Setting {
                path: path.to_path_buf(),
                message,
            })
        };
        if !(settings.fps.is_finite() && settings.fps > 0.0 && settings.fps <= MAX_ENCODE_FPS) {
            return bad(format!(
                "--fps {}: use a rate above 0 and at most {MAX_ENCODE_FPS}",
                settings.fps
            ));
        }
        match (format, settings.crf) {
            (VideoFormat::Mp4, Some(c)) if c > 51 => bad(format!("--crf {c}: H.264 takes 0 to 51")),
            (VideoFormat::Webm, Some(c)) if c > 63 => bad(format!("--crf {c}: VP9 takes 0 to 63")),
            (VideoFormat::Gif | VideoFormat::Apng, Some(_)) => {
                bad("--crf is for .mp4 and .webm; .apng is lossless and .gif has a palette".into())
            }
            _ if settings.dither && format != VideoFormat::Gif => {
                bad("--dither is for .gif output".into())
            }
            _ if settings.looping && format.needs_ffmpeg() => bad(
                "--loop is for .gif and .apng: mp4 and webm have no loop flag (players loop them)"
                    .into(),
            ),
            _ => Ok(()),
        }
    }

    /// The output's format.
    #[must_use]
    pub fn format(&self) -> VideoFormat {
        self.format
    }

    /// What prepares frames for this writer, on any thread.
    #[must_use]
    pub fn preparer(&self) -> Preparer {
        Preparer {
            format: self.format,
            width: self.width,
            height: self.height,
            dither: self.settings.dither,
        }
    }

    /// Appends a frame that lasts `slots` frames of the clock (1, or more to hold a frame
    /// over a gap in the numbering).
    pub fn push(&mut self, frame: Prepared, slots: u64) -> Result<(), EncodeError> {
        if (frame.width, frame.height) != (self.width, self.height) {
            return Err(EncodeError::Setting {
                path: self.path.clone(),
                message: format!(
                    "a {}×{} frame in a {}×{} video: every frame has the same size",
                    frame.width, frame.height, self.width, self.height
                ),
            });
        }
        let slots = slots.max(1);
        let tick = |s: u64, units: f64| (s as f64 * units / self.settings.fps).round() as u64;
        let (start, end) = (self.slots, self.slots + slots);
        let path = &self.path;
        match (self.sink.as_mut(), frame.data) {
            (Some(Sink::Gif(enc)), Data::Gif(mut f)) => {
                f.delay = (tick(end, 100.0) - tick(start, 100.0)).min(65535) as u16;
                enc.write_lzw_pre_encoded_frame(&f)
                    .map_err(|source| EncodeError::Gif {
                        path: path.clone(),
                        source,
                    })?;
            }
            (Some(Sink::Apng(w)), Data::Rgb(rgb)) => {
                let png_err = |source| EncodeError::Png {
                    path: path.clone(),
                    source,
                };
                let (num, den) = apng::delay(slots, self.settings.fps);
                w.set_frame_delay(num, den).map_err(png_err)?;
                w.write_image_data(&rgb).map_err(png_err)?;
            }
            (Some(Sink::Ffmpeg(ff)), Data::Rgb(rgb)) => {
                for _ in 0..slots {
                    ff.write(&rgb)?;
                }
            }
            _ => unreachable!("a frame is prepared for its writer's format"),
        }
        self.slots = end;
        self.frames += 1;
        Ok(())
    }

    /// Completes the file and renames it into place. Returns the frames written and the
    /// duration in seconds.
    pub fn finish(mut self) -> Result<(u64, f64), EncodeError> {
        let io = |source| EncodeError::Io {
            path: self.path.clone(),
            source,
        };
        let fsync = self.settings.fsync;
        match self.sink.take() {
            Some(Sink::Ffmpeg(ff)) => ff.finish(fsync)?,
            Some(Sink::Apng(w)) => w.finish().map_err(|source| EncodeError::Png {
                path: self.path.clone(),
                source,
            })?,
            Some(Sink::Gif(enc)) => {
                enc.into_inner()
                    .map_err(|source| EncodeError::Gif {
                        path: self.path.clone(),
                        source,
                    })?
                    .flush()
                    .map_err(io)?;
            }
            None => {}
        }
        if let Some(f) = self.file.take() {
            if fsync {
                f.sync_all().map_err(io)?;
            }
            drop(f);
            std::fs::rename(&self.tmp, &self.path).map_err(io)?;
            if fsync {
                crate::sync_dir(&self.path).map_err(io)?;
            }
        }
        Ok((self.frames, self.slots as f64 / self.settings.fps))
    }
}

impl Drop for VideoWriter {
    fn drop(&mut self) {
        // Not finished (or finished: then the name is gone and this does nothing): ffmpeg's
        // own drop stops it, and the partial file goes.
        drop(self.sink.take());
        let _ = std::fs::remove_file(&self.tmp);
    }
}
