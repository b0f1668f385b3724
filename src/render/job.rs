//! A render job: which frames, where, on how many threads; resume, preview and contact
//! sheet; every file written atomically.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use rayon::prelude::*;

use super::frame::Renderer;
use super::frames::FrameSet;
use super::preview::{
    contact_sheet, picks, preview_frame, thumbnail, write_gif, PREVIEW_MAX_FRAMES, PREVIEW_SIDE,
    SHEET_MAX_FRAMES, SHEET_WIDTH,
};
use super::RenderError;
use crate::output::{frame_file_name, write_atomic, Image, PixelFormat, PngLevel};

/// Everything `flipbook render` does after the scene is loaded.
#[derive(Debug, Clone)]
pub struct RenderJob {
    /// Where the frames go (created if missing).
    pub out_dir: PathBuf,
    /// Which frames.
    pub frames: FrameSet,
    /// Worker threads; `None` = one per core.
    pub threads: Option<usize>,
    /// Skip frames whose file exists (files are written atomically, so they are complete).
    pub resume: bool,
    /// PNG compression level.
    pub png: PngLevel,
    /// An animated GIF of the frames, downscaled.
    pub preview: Option<PathBuf>,
    /// One PNG with a grid of downscaled frames.
    pub contact_sheet: Option<PathBuf>,
}

/// What a job did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JobReport {
    /// Frames rendered and written.
    pub rendered: u64,
    /// Frames skipped by `resume` (their file existed).
    pub skipped: u64,
    /// Wall time of the job.
    pub seconds: f64,
}

impl RenderJob {
    /// Renders the job's frames into `out_dir` (created if missing), each frame rendered,
    /// encoded and written inside the parallel loop, so no frame outlives its own write
    /// (peak memory: README, "Memory").
    /// `progress` is called after every frame (rendered or skipped).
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
        std::fs::create_dir_all(&self.out_dir).map_err(|source| RenderError::CreateDir {
            path: self.out_dir.clone(),
            source,
        })?;
        // Probe once, so an unwritable directory is one clear error before any rendering.
        let probe = self.out_dir.join(".flipbook-write-test");
        write_atomic(&probe, |_| Ok(())).map_err(|source| RenderError::Unwritable {
            path: self.out_dir.clone(),
            source,
        })?;
        let _ = std::fs::remove_file(&probe);

        let preview_picks: Vec<u64> = if self.preview.is_some() {
            picks(self.frames.count, PREVIEW_MAX_FRAMES)
        } else {
            Vec::new()
        };
        let sheet_picks: Vec<u64> = if self.contact_sheet.is_some() {
            picks(self.frames.count, SHEET_MAX_FRAMES)
        } else {
            Vec::new()
        };
        let thumbs: Mutex<BTreeMap<(bool, u64), Image>> = Mutex::new(BTreeMap::new());
        let skipped = std::sync::atomic::AtomicU64::new(0);

        let work = |j: u64| -> Result<(), RenderError> {
            let k = self.frames.frame(j);
            let path = self.out_dir.join(frame_file_name(k));
            let want_preview = preview_picks.binary_search(&j).is_ok();
            let want_sheet = sheet_picks.binary_search(&j).is_ok();
            let img = if self.resume && path.is_file() {
                skipped.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                if want_preview || want_sheet {
                    // The one PNG decoder of the crate; frames flipbook wrote are RGB.
                    let d = crate::diff::read_png(&path)
                        .map_err(|source| RenderError::Resume {
                            path: path.clone(),
                            source,
                        })?
                        .image;
                    Some(match d.format {
                        PixelFormat::Rgb8 => d,
                        PixelFormat::Rgba8 => Image {
                            width: d.width,
                            height: d.height,
                            format: PixelFormat::Rgb8,
                            pixels: d
                                .pixels
                                .chunks_exact(4)
                                .flat_map(|p| [p[0], p[1], p[2]])
                                .collect(),
                        },
                    })
                } else {
                    None
                }
            } else {
                let img = renderer.render_frame(k);
                img.write_png(&path, self.png).map_err(write(&path))?;
                Some(img)
            };
            if let Some(img) = img {
                if want_preview {
                    let t = preview_frame(&img, PREVIEW_SIDE);
                    thumbs.lock().unwrap().insert((true, j), t);
                }
                if want_sheet {
                    let t = thumbnail(&img, SHEET_WIDTH);
                    thumbs.lock().unwrap().insert((false, j), t);
                }
            }
            progress();
            Ok(())
        };
        let mut pool = rayon::ThreadPoolBuilder::new();
        if let Some(t) = self.threads {
            pool = pool.num_threads(t);
        }
        let pool = pool.build().map_err(RenderError::Threads)?;
        pool.install(|| (0..self.frames.count).into_par_iter().try_for_each(work))?;

        let thumbs = thumbs.into_inner().unwrap();
        if let Some(path) = &self.preview {
            let frames: Vec<&Image> = thumbs
                .iter()
                .filter(|((p, _), _)| *p)
                .map(|(_, i)| i)
                .collect();
            let step = self.frames.count.div_ceil(frames.len().max(1) as u64) * self.frames.step;
            write_gif(path, &frames, renderer.fps(), step).map_err(write(path))?;
        }
        if let Some(path) = &self.contact_sheet {
            let frames: Vec<&Image> = thumbs
                .iter()
                .filter(|((p, _), _)| !*p)
                .map(|(_, i)| i)
                .collect();
            let sheet = contact_sheet(&frames);
            sheet.write_png(path, self.png).map_err(write(path))?;
        }
        let skipped = skipped.into_inner();
        Ok(JobReport {
            rendered: self.frames.count - skipped,
            skipped,
            seconds: started.elapsed().as_secs_f64(),
        })
    }
}
