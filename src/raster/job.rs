//! A render job: which frames, where, on how many threads; run with bounded memory.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use rayon::prelude::*;

use super::renderer::{RenderError, Renderer};
use crate::limits::MAX_FRAMES;
use crate::output::{frame_file_name, write_atomic, Image, PixelFormat, PngLevel};

/// A frame range as written on the command line: `A..B` (B excluded), `A..=B` (B included),
/// `A..` (to the last frame), `..B`, `..=B`, or a single frame `A`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FrameRange {
    pub start: u64,
    /// Exclusive end; `None` = the scene's frame count.
    pub end: Option<u64>,
}

impl std::str::FromStr for FrameRange {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || {
            format!(
                "`{s}` is not a frame range: use A..B (B excluded), A..=B (B included), \
                 A.. or a single frame number, e.g. 0..24"
            )
        };
        let num = |t: &str| t.trim().parse::<u64>().map_err(|_| bad());
        let s = s.trim();
        let r = if let Some((a, b)) = s.split_once("..") {
            let start = if a.is_empty() { 0 } else { num(a)? };
            let end = if let Some(b) = b.strip_prefix('=') {
                Some(num(b)?.checked_add(1).ok_or_else(bad)?)
            } else if b.is_empty() {
                None
            } else {
                Some(num(b)?)
            };
            FrameRange { start, end }
        } else {
            let a = num(s)?;
            FrameRange {
                start: a,
                end: Some(a.checked_add(1).ok_or_else(bad)?),
            }
        };
        if let Some(e) = r.end {
            if e <= r.start {
                return Err(format!(
                    "`{s}` is an empty frame range: the end must come after the start"
                ));
            }
        }
        Ok(r)
    }
}

/// One of `count` interleaved parts of the frames: `--shard I/N`, `I` from 1 to `N`.
/// Shard `I` takes frames `A + (I−1)`, `A + (I−1) + N`, … of the range `A..B`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 1-based.
    pub index: u64,
    pub count: u64,
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || {
            format!("`{s}` is not a shard: use I/N with 1 ≤ I ≤ N, e.g. 2/4 for the second of four")
        };
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index: u64 = i.trim().parse().map_err(|_| bad())?;
        let count: u64 = n.trim().parse().map_err(|_| bad())?;
        if index == 0 || count == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

/// The frames a job renders, already checked against the scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FrameSet {
    pub first: u64,
    pub step: u64,
    pub count: u64,
}

impl FrameSet {
    /// Frames of `range` (default: all) in shard `shard` (default: all) of a scene with
    /// `total` frames.
    pub fn new(
        range: Option<FrameRange>,
        shard: Option<Shard>,
        total: u64,
    ) -> Result<FrameSet, RenderError> {
        let r = range.unwrap_or(FrameRange {
            start: 0,
            end: None,
        });
        let end = r.end.unwrap_or(total);
        if r.start >= total || end > total {
            return Err(RenderError::Setting(format!(
                "--frames {}..{end}: the scene has {total} frames (0..{total})",
                r.start
            )));
        }
        let sh = shard.unwrap_or(Shard { index: 1, count: 1 });
        let first = r.start + (sh.index - 1);
        let count = if first >= end {
            0
        } else {
            (end - first).div_ceil(sh.count)
        };
        if count > MAX_FRAMES {
            return Err(RenderError::Setting(format!(
                "{count} frames to render: more than {MAX_FRAMES}; pick a range with --frames \
                 or lower the scene's fps"
            )));
        }
        Ok(FrameSet {
            first,
            step: sh.count,
            count,
        })
    }

    /// The `j`-th frame of the set.
    #[must_use]
    pub fn frame(&self, j: u64) -> u64 {
        self.first + j * self.step
    }
}

/// Everything `flipbook render` does after the scene is loaded.
#[derive(Debug, Clone)]
pub struct RenderJob {
    pub out_dir: PathBuf,
    pub frames: FrameSet,
    /// Worker threads; `None` = one per core.
    pub threads: Option<usize>,
    /// Skip frames whose file exists (files are written atomically, so they are complete).
    pub resume: bool,
    pub png: PngLevel,
    /// An animated GIF of the frames, downscaled.
    pub preview: Option<PathBuf>,
    /// One PNG with a grid of downscaled frames.
    pub contact_sheet: Option<PathBuf>,
}

/// What a job did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JobReport {
    pub rendered: u64,
    pub skipped: u64,
    pub seconds: f64,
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
    /// encoded and written inside the parallel loop, so memory stays at one frame a thread.
    /// `progress` is called after every frame (rendered or skipped).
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
        std::fs::create_dir_all(&self.out_dir).map_err(|e| {
            RenderError::Setting(format!(
                "{}: cannot create the output directory: {e}",
                self.out_dir.display()
            ))
        })?;
        // Probe once, so an unwritable directory is one clear error before any rendering.
        let probe = self.out_dir.join(".flipbook-write-test");
        write_atomic(&probe, |_| Ok(())).map_err(|e| {
            RenderError::Setting(format!(
                "{}: cannot write into the output directory: {e}",
                self.out_dir.display()
            ))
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
                    let d = image::open(&path)
                        .map_err(|e| io(&path)(std::io::Error::other(e)))?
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
                img.write_png(&path, self.png).map_err(io(&path))?;
                Some(img)
            };
            if let Some(img) = img {
                if want_preview {
                    let t = downscale(&img, PREVIEW_SIDE);
                    thumbs.lock().unwrap().insert((true, j), t);
                }
                if want_sheet {
                    let t = downscale(&img, SHEET_SIDE);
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
        let pool = pool
            .build()
            .map_err(|e| RenderError::Setting(format!("cannot start worker threads: {e}")))?;
        pool.install(|| (0..self.frames.count).into_par_iter().try_for_each(work))?;

        let thumbs = thumbs.into_inner().unwrap();
        if let Some(path) = &self.preview {
            let frames: Vec<&Image> = thumbs
                .iter()
                .filter(|((p, _), _)| *p)
                .map(|(_, i)| i)
                .collect();
            let step = self.frames.count.div_ceil(frames.len().max(1) as u64) * self.frames.step;
            write_gif(path, &frames, renderer.fps(), step).map_err(io(path))?;
        }
        if let Some(path) = &self.contact_sheet {
            let frames: Vec<&Image> = thumbs
                .iter()
                .filter(|((p, _), _)| !*p)
                .map(|(_, i)| i)
                .collect();
            let sheet = contact_sheet(&frames);
            sheet.write_png(path, self.png).map_err(io(path))?;
        }
        let skipped = skipped.into_inner();
        Ok(JobReport {
            rendered: self.frames.count - skipped,
            skipped,
            seconds: started.elapsed().as_secs_f64(),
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
    fn frame_ranges_parse_like_rust_ranges() {
        let r = |s: &str| s.parse::<FrameRange>();
        assert_eq!(
            r("2..5"),
            Ok(FrameRange {
                start: 2,
                end: Some(5)
            })
        );
        assert_eq!(
            r("2..=5"),
            Ok(FrameRange {
                start: 2,
                end: Some(6)
            })
        );
        assert_eq!(
            r("7"),
            Ok(FrameRange {
                start: 7,
                end: Some(8)
            })
        );
        assert_eq!(
            r("3.."),
            Ok(FrameRange {
                start: 3,
                end: None
            })
        );
        assert_eq!(
            r("..4"),
            Ok(FrameRange {
                start: 0,
                end: Some(4)
            })
        );
        for bad in ["5..5", "5..2", "a..b", "", "1..=x", "-1..3"] {
            assert!(r(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn shards_partition_the_range_exactly() {
        for total in [1u64, 7, 24, 25] {
            for n in 1..=5u64 {
                let mut seen = vec![0u32; total as usize];
                for i in 1..=n {
                    let s = FrameSet::new(None, Some(Shard { index: i, count: n }), total).unwrap();
                    for j in 0..s.count {
                        seen[s.frame(j) as usize] += 1;
                    }
                }
                assert!(
                    seen.iter().all(|&c| c == 1),
                    "total {total}, {n} shards: {seen:?}"
                );
            }
        }
        assert!("0/3".parse::<Shard>().is_err());
        assert!("4/3".parse::<Shard>().is_err());
        assert_eq!("2/3".parse::<Shard>(), Ok(Shard { index: 2, count: 3 }));
        // A range past the scene's end is refused, not clamped.
        assert!(FrameSet::new(
            Some(FrameRange {
                start: 0,
                end: Some(30)
            }),
            None,
            24
        )
        .is_err());
    }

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
