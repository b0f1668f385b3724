//! A render job: which frames, where, on how many threads; resume, preview, contact sheet
//! and a video encoded while rendering; every file written atomically, and the temporary
//! files of killed runs removed.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use rayon::prelude::*;

use super::frame::Renderer;
use super::preview::{
    contact_sheet, picks, preview_frame, thumbnail, write_gif, PREVIEW_MAX_FRAMES, PREVIEW_SIDE,
    SHEET_MAX_FRAMES, SHEET_WIDTH,
};
use super::RenderError;
use crate::encode::{run_in_order, NamePattern, Prepared, VideoSettings, VideoWriter};
use crate::output::{remove_stale_temps, write_atomic, Image, PixelFormat, PngLevel};

/// Everything `flipbook render` does after the scene is loaded.
#[derive(Debug, Clone)]
pub struct RenderJob {
    /// Where the PNG frames go (created if missing); `None` with a video: frames are only
    /// encoded.
    pub out_dir: Option<PathBuf>,
    /// The frames, sorted, each once.
    pub frames: Vec<u64>,
    /// Frame file names.
    pub name: NamePattern,
    /// Worker threads; `None` = one per core.
    pub threads: Option<usize>,
    /// Skip frames whose file exists (files are written atomically, so they are complete).
    pub resume: bool,
    /// PNG compression level.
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
    /// The frame number.
    pub frame: u64,
    /// The PNG file (none when only a video is written).
    pub path: Option<PathBuf>,
    /// False when `resume` found the file complete.
    pub rendered: bool,
    /// Seconds spent on the frame (render or read back, PNG, video preparation).
    pub seconds: f64,
}

/// What a job did.
#[derive(Debug, Clone, PartialEq)]
pub struct JobReport {
    /// Frames rendered and written.
    pub rendered: u64,
    /// Frames skipped by `resume` (their file existed).
    pub skipped: u64,
    /// Wall time of the job.
    pub seconds: f64,
    /// Every frame, in frame order.
    pub frames: Vec<FrameOutcome>,
    /// Temporary files of killed runs that were removed.
    pub stale_removed: Vec<PathBuf>,
}

/// A frame kept by `resume`, read back as RGB.
fn read_back(path: &Path) -> Result<Image, RenderError> {
    // The one PNG decoder of the crate; frames flipbook wrote are RGB.
    let d = crate::output::read_png(path)
        .map_err(|source| RenderError::Resume {
            path: path.to_path_buf(),
            source,
        })?
        .image;
    Ok(match d.format {
        PixelFormat::Rgb8 => d,
        PixelFormat::Rgba8 => Image {
            width: d.width,
            height: d.height,
            format: PixelFormat::Rgb8,
            pixels: d.to_rgb8_pixels(),
        },
    })
}

impl RenderJob {
    /// Renders the job's frames into `out_dir` (created if missing), each frame rendered,
    /// encoded and written inside the parallel loop, so no frame outlives its own write
    /// (peak memory: README, "Memory"); with a video, frames are taken in order and held
    /// in a reorder window of `2 × threads + 2` frames until the encoder takes them.
    /// Temporary files of the job's naming pattern left by a killed run on this host are
    /// removed first. `progress` is called after every frame (rendered or skipped).
    pub fn run(
        &self,
        renderer: &Renderer,
        progress: &(dyn Fn() + Sync),
    ) -> Result<JobReport, RenderError> {
        let started = Instant::now();
        let write = |path: &Path| {
            let path = path.to_path_buf();
            move |source| RenderError::Write { path, source }
        };
        let mut stale_removed = Vec::new();
        // The video first: a missing ffmpeg is an error before any frame is rendered.
        let mut video = match &self.video {
            Some((path, settings)) => {
                let dir = path.parent().filter(|d| !d.as_os_str().is_empty());
                let file = path.file_name().map(|n| n.to_string_lossy().into_owned());
                let dir = dir.unwrap_or(Path::new("."));
                let ours = |t: &str| Some(t) == file.as_deref();
                stale_removed.extend(remove_stale_temps(dir, &ours).map_err(write(dir))?);
                let (w, h) = renderer.size();
                let n = self.frames.len() as u64;
                Some(VideoWriter::create(path, *settings, w, h, n)?)
            }
            None => None,
        };
        if let Some(dir) = &self.out_dir {
            std::fs::create_dir_all(dir).map_err(|source| RenderError::CreateDir {
                path: dir.clone(),
                source,
            })?;
            // Probe once, so an unwritable directory is one clear error before any rendering.
            let probe = dir.join(".flipbook-write-test");
            write_atomic(&probe, |_| Ok(())).map_err(|source| RenderError::Unwritable {
                path: dir.clone(),
                source,
            })?;
            let _ = std::fs::remove_file(&probe);
            let ours = |t: &str| self.name.frame_of(t).is_some();
            stale_removed.extend(remove_stale_temps(dir, &ours).map_err(write(dir))?);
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

        // One frame: render (or read back), write, thumbnails, the video frame prepared.
        let work = |j: u64| -> Result<(FrameOutcome, Option<Prepared>), RenderError> {
            let t0 = Instant::now();
            let k = self.frames[j as usize];
            let path = self.out_dir.as_ref().map(|d| d.join(self.name.name(k)));
            let want_preview = preview_picks.binary_search(&j).is_ok();
            let want_sheet = sheet_picks.binary_search(&j).is_ok();
            let need = want_preview || want_sheet || preparer.is_some();
            let existing = path.as_ref().filter(|p| self.resume && p.is_file());
            let img = match existing {
                Some(p) if need => Some(read_back(p)?),
                Some(_) => None,
                None => {
                    let img = renderer.render_frame(k);
                    if let Some(p) = &path {
                        img.write_png_with(p, self.png, self.fsync)
                            .map_err(write(p))?;
                    }
                    Some(img)
                }
            };
            let rendered = existing.is_none();
            let mut prepared = None;
            if let Some(img) = img {
                if want_preview {
                    let t = preview_frame(&img, PREVIEW_SIDE);
                    thumbs.lock().unwrap().insert((true, j), t);
                }
                if want_sheet {
                    let t = thumbnail(&img, SHEET_WIDTH);
                    thumbs.lock().unwrap().insert((false, j), t);
                }
                prepared = preparer.map(|v| v.prepare(&img));
                // Its pixel buffer, for this thread's next frame.
                crate::raster::recycle_image(img);
            }
            progress();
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
        let pool = pool.build().map_err(RenderError::Threads)?;
        let outcomes: Vec<FrameOutcome> = if video.is_some() {
            // Frames taken in order by one worker a thread, each frame's tiles on the pool,
            // pushed to the encoder in order as soon as each is ready.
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
            let window = 2 * threads + 2;
            run_in_order(self.frames.len(), threads, window, &produce, &mut consume)?;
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
        // The mean distance between two frames of the list (the shard count for a plain
        // shard), for the preview's delays.
        let step = match self.frames.as_slice() {
            [first, .., last] => ((last - first) / (count - 1)).max(1),
            _ => 1,
        };
        if let Some(path) = &self.preview {
            let frames: Vec<&Image> = thumbs
                .iter()
                .filter(|((p, _), _)| *p)
                .map(|(_, i)| i)
                .collect();
            let step = count.div_ceil(frames.len().max(1) as u64) * step;
            write_gif(path, &frames, renderer.fps(), step).map_err(write(path))?;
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
                .map_err(write(path))?;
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
