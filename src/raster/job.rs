//! A render job: which frames, where, on how many threads; run with bounded memory.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use rayon::prelude::*;

use super::renderer::{RenderError, Renderer};
use crate::encode::{run_in_order, NamePattern, Prepared, VideoSettings, VideoWriter};
use crate::output::{remove_stale_temps, write_atomic, Image, PixelFormat, PngLevel};

/// Most frames one job renders (a limit against typos such as `fps = 24000000`).
pub const MAX_FRAMES: u64 = 10_000_000;

/// Everything `flipbook render` does after the scene is loaded.
#[derive(Debug, Clone)]
pub struct RenderJob {
    /// Where the PNG frames go; `None` with a video: frames are only encoded.
    pub out_dir: Option<PathBuf>,
    /// The frames, sorted, each once.
    pub frames: Vec<u64>,
    /// Frame file names.
    pub name: NamePattern,
    /// Worker threads; `None` = one per core.
    pub threads: Option<usize>,
    /// Skip frames whose file exists (files are written atomically, so they are complete).
    pub resume: bool,
    pub png: PngLevel,
    /// Make every file durable (fsync) before it is renamed into place.
    pub fsync: bool,
    /// Encode the frames, in order, into this file while rendering.
    pub video: Option<(PathBuf, VideoSettings)>,
    /// An animated GIF of the frames, downscaled.
    pub preview: Option<PathBuf>,
    /// One PNG with a grid of downscaled frames.
    pub contact_sheet: Option<PathBuf>,
}

/// What happened to one frame.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameOutcome {
    pub frame: u64,
    /// The PNG file (none when only a video is written).
    pub path: Option<PathBuf>,
    /// False when `--resume` found the file complete.
    pub rendered: bool,
    /// Seconds spent on the frame (render, PNG, video preparation).
    pub seconds: f64,
}

/// What a job did.
#[derive(Debug, Clone, PartialEq)]
pub struct JobReport {
    pub rendered: u64,
    pub skipped: u64,
    pub seconds: f64,
    /// Every frame, in frame order.
    pub frames: Vec<FrameOutcome>,
    /// Temporary files of killed runs that were removed.
    pub stale_removed: Vec<PathBuf>,
}

/// Longest side of a preview GIF frame and most frames in it.
const PREVIEW_SIDE: u32 = 320;
const PREVIEW_MAX_FRAMES: u64 = 120;
/// Thumbnail width on a contact sheet, most frames on it, columns.
const SHEET_SIDE: u32 = 240;
const SHEET_MAX_FRAMES: u64 = 48;
const SHEET_COLUMNS: u64 = 6;

/// Which of the job's frame positions `j` (0-based) are sampled: at most `max`, evenly spaced.
fn picks(count: u64, max: u64) -> Vec<u64> {
    if count <= max {
        return (0..count).collect();
    }
    (0..max).map(|i| i * (count - 1) / (max - 1)).collect()
}

/// A box-filtered copy of `img` whose longer side is at most `side`.
fn downscale(img: &Image, side: u32) -> Image {
    let f = (img.width.max(img.height)).div_ceil(side).max(1);
    let (w, h) = ((img.width / f).max(1), (img.height / f).max(1));
    let mut px = vec![0u8; (w * h * 3) as usize];
    for y in 0..h {
        for x in 0..w {
            let mut sum = [0u32; 3];
            let mut n = 0;
            for sy in y * f..((y + 1) * f).min(img.height) {
                for sx in x * f..((x + 1) * f).min(img.width) {
                    let o = ((sy * img.width + sx) * 3) as usize;
                    for (c, v) in sum.iter_mut().zip(&img.pixels[o..o + 3]) {
                        *c += u32::from(*v);
                    }
                    n += 1;
                }
            }
            let o = ((y * w + x) * 3) as usize;
            for c in 0..3 {
                px[o + c] = ((sum[c] + n / 2) / n) as u8;
            }
        }
    }
    Image {
        width: w,
        height: h,
        format: PixelFormat::Rgb8,
        pixels: px,
    }
}

impl RenderJob {
    /// Renders the job's frames into `out_dir` (created if missing), each frame rendered,
    /// encoded and written inside the parallel loop, so memory stays at one frame a thread
    /// (with a video, a reorder window of a few frames a thread). Temporary files of the job's
    /// naming pattern left by a killed run on this host are removed first. `progress` is
    /// called after every frame (rendered or skipped).
    pub fn run(
        &self,
        renderer: &Renderer,
        progress: &(dyn Fn() + Sync),
    ) -> Result<JobReport, RenderError> {
        let started = Instant::now();
        let io = |path: &Path| {
            let path = path.to_path_buf();
            move |source| RenderError::Io { path, source }
        };
        let mut stale_removed = Vec::new();
        // The video first: a missing ffmpeg is an error before any frame is rendered.
        let mut video = match &self.video {
            Some((path, settings)) => {
                let dir = path.parent().filter(|d| !d.as_os_str().is_empty());
                let file = path.file_name().map(|n| n.to_string_lossy().into_owned());
                stale_removed.extend(
                    remove_stale_temps(dir.unwrap_or(Path::new(".")), &|t| {
                        Some(t) == file.as_deref()
                    })
                    .map_err(io(path))?,
                );
                let (w, h) = renderer.size();
                let n = self.frames.len() as u64;
                Some(VideoWriter::create(path, *settings, w, h, n)?)
            }
            None => None,
        };
        if let Some(dir) = &self.out_dir {
            std::fs::create_dir_all(dir).map_err(|e| {
                RenderError::Setting(format!(
                    "{}: cannot create the output directory: {e}",
                    dir.display()
                ))
            })?;
            // Probe once, so an unwritable directory is one clear error before any rendering.
            let probe = dir.join(".flipbook-write-test");
            write_atomic(&probe, |_| Ok(())).map_err(|e| {
                RenderError::Setting(format!(
                    "{}: cannot write into the output directory: {e}",
                    dir.display()
                ))
            })?;
            let _ = std::fs::remove_file(&probe);
            let name = &self.name;
            stale_removed
                .extend(remove_stale_temps(dir, &|t| name.frame_of(t).is_some()).map_err(io(dir))?);
        }

        let count = self.frames.len() as u64;
        let preview_picks: Vec<u64> = if self.preview.is_some() {
            picks(count, PREVIEW_MAX_FRAMES)
        } else {
            Vec::new()
        };
        let sheet_picks: Vec<u64> = if self.contact_sheet.is_some() {
            picks(count, SHEET_MAX_FRAMES)
        } else {
            Vec::new()
        };
        let thumbs: Mutex<BTreeMap<(bool, u64), Image>> = Mutex::new(BTreeMap::new());
        let preparer = video.as_ref().map(VideoWriter::preparer);

        // One frame: render (or read back, with --resume), write, thumbnails, and the video
        // frame prepared.
        let work = |j: u64| -> Result<(FrameOutcome, Option<Prepared>), RenderError> {
            let t0 = Instant::now();
            let k = self.frames[j as usize];
            let path = self.out_dir.as_ref().map(|d| d.join(self.name.name(k)));
            let want_preview = preview_picks.binary_search(&j).is_ok();
            let want_sheet = sheet_picks.binary_search(&j).is_ok();
            let need = want_preview || want_sheet || preparer.is_some();
            let existing = path.as_ref().filter(|p| self.resume && p.is_file());
            let img = if let Some(p) = existing {
                if need {
                    let d = image::open(p)
                        .map_err(|e| io(p)(std::io::Error::other(e)))?
                        .to_rgb8();
                    Some(Image {
                        width: d.width(),
                        height: d.height(),
                        format: PixelFormat::Rgb8,
                        pixels: d.into_raw(),
                    })
                } else {
                    None
                }
            } else {
                let img = renderer.render_frame(k);
                if let Some(p) = &path {
                    img.write_png_with(p, self.png, self.fsync).map_err(io(p))?;
                }
                Some(img)
            };
            let mut prepared = None;
            if let Some(img) = img {
                if want_preview {
                    let t = downscale(&img, PREVIEW_SIDE);
                    thumbs.lock().unwrap().insert((true, j), t);
                }
                if want_sheet {
                    let t = downscale(&img, SHEET_SIDE);
                    thumbs.lock().unwrap().insert((false, j), t);
                }
                if let Some(v) = &preparer {
                    prepared = Some(v.prepare(&img));
                }
            }
            progress();
            let rendered = existing.is_none();
            let outcome = FrameOutcome {
                frame: k,
                path,
                rendered,
                seconds: t0.elapsed().as_secs_f64(),
            };
            Ok((outcome, prepared))
        };
        let mut pool = rayon::ThreadPoolBuilder::new();
        if let Some(t) = self.threads {
            pool = pool.num_threads(t);
        }
        let pool = pool
            .build()
            .map_err(|e| RenderError::Setting(format!("cannot start worker threads: {e}")))?;
        let outcomes: Vec<FrameOutcome> = if video.is_some() {
            // Frames taken in order by one worker a thread, each frame's tiles on the pool,
            // encoded in order as soon as each is ready.
            let threads = pool.current_num_threads();
            let mut outcomes = Vec::with_capacity(self.frames.len());
            let produce = |j: usize| pool.install(|| work(j as u64));
            let mut consume = |j: usize, (o, p): (FrameOutcome, Option<Prepared>)| {
                let slots = self.frames.get(j + 1).map_or(1, |n| n - self.frames[j]);
                outcomes.push(o);
                match (video.as_mut(), p) {
                    (Some(v), Some(p)) => v.push(p, slots).map_err(RenderError::from),
                    _ => Ok(()),
                }
            };
            run_in_order(
                self.frames.len(),
                threads,
                2 * threads + 2,
                &produce,
                &mut consume,
            )?;
            outcomes
        } else {
            pool.install(|| {
                (0..count)
                    .into_par_iter()
                    .map(|j| work(j).map(|(o, _)| o))
                    .collect::<Result<_, _>>()
            })?
        };
        if let Some(v) = video.take() {
            v.finish()?;
        }

        let thumbs = thumbs.into_inner().unwrap();
        let step = if count > 1 {
            (self.frames[count as usize - 1] - self.frames[0]) / (count - 1)
        } else {
            1
        };
        if let Some(path) = &self.preview {
            let frames: Vec<&Image> = thumbs
                .iter()
                .filter(|((p, _), _)| *p)
                .map(|(_, i)| i)
                .collect();
            let step = count.div_ceil(frames.len().max(1) as u64) * step.max(1);
            write_gif(path, &frames, renderer.fps(), step).map_err(io(path))?;
        }
        if let Some(path) = &self.contact_sheet {
            let frames: Vec<&Image> = thumbs
                .iter()
                .filter(|((p, _), _)| !*p)
                .map(|(_, i)| i)
                .collect();
            let sheet = contact_sheet(&frames);
            sheet
                .write_png_with(path, self.png, self.fsync)
                .map_err(io(path))?;
        }
        let rendered = outcomes.iter().filter(|o| o.rendered).count() as u64;
        Ok(JobReport {
            rendered,
            skipped: count - rendered,
            seconds: started.elapsed().as_secs_f64(),
            frames: outcomes,
            stale_removed,
        })
    }
}

/// An animated, looping GIF; each frame shows for `step / fps` seconds.
fn write_gif(path: &Path, frames: &[&Image], fps: f64, step: u64) -> std::io::Result<()> {
    use image::codecs::gif::{GifEncoder, Repeat};
    let delay_ms = ((step as f64 * 1000.0 / fps).round() as u32).max(20);
    write_atomic(path, |w| {
        let mut enc = GifEncoder::new_with_speed(w, 10);
        enc.set_repeat(Repeat::Infinite)
            .map_err(std::io::Error::other)?;
        for f in frames {
            let rgba = image::RgbImage::from_raw(f.width, f.height, f.pixels.clone())
                .map(|i| image::DynamicImage::ImageRgb8(i).to_rgba8())
                .ok_or_else(|| std::io::Error::other("thumbnail size"))?;
            let frame = image::Frame::from_parts(
                rgba,
                0,
                0,
                image::Delay::from_numer_denom_ms(delay_ms, 1),
            );
            enc.encode_frame(frame).map_err(std::io::Error::other)?;
        }
        Ok(())
    })
}

/// Thumbnails in a grid of up to six columns, 4 px apart, on a dark background.
fn contact_sheet(frames: &[&Image]) -> Image {
    let gap = 4u32;
    let (tw, th) = frames.first().map_or((1, 1), |f| (f.width, f.height));
    let n = frames.len().max(1) as u64;
    let cols = n.min(SHEET_COLUMNS) as u32;
    let rows = n.div_ceil(SHEET_COLUMNS) as u32;
    let (w, h) = (cols * (tw + gap) + gap, rows * (th + gap) + gap);
    let mut px = vec![24u8; (w * h * 3) as usize];
    for (i, f) in frames.iter().enumerate() {
        let (cx, cy) = (i as u32 % cols, i as u32 / cols);
        let (x0, y0) = (gap + cx * (tw + gap), gap + cy * (th + gap));
        for y in 0..f.height.min(th) {
            let src = (y * f.width * 3) as usize;
            let dst = (((y0 + y) * w + x0) * 3) as usize;
            let len = (f.width.min(tw) * 3) as usize;
            px[dst..dst + len].copy_from_slice(&f.pixels[src..src + len]);
        }
    }
    Image {
        width: w,
        height: h,
        format: PixelFormat::Rgb8,
        pixels: px,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn picks_are_evenly_spaced_and_include_both_ends() {
        assert_eq!(picks(5, 10), vec![0, 1, 2, 3, 4]);
        let p = picks(1000, 5);
        assert_eq!(p, vec![0, 249, 499, 749, 999]);
    }

    #[test]
    fn downscale_averages_boxes() {
        let img = Image {
            width: 4,
            height: 2,
            format: PixelFormat::Rgb8,
            pixels: [[0u8, 0, 0], [255, 255, 255], [10, 20, 30], [10, 20, 30]]
                .repeat(2)
                .concat(),
        };
        let d = downscale(&img, 2);
        assert_eq!((d.width, d.height), (2, 1));
        assert_eq!(d.pixels, vec![128, 128, 128, 10, 20, 30]);
    }
}
