//! `flipbook encode`: a directory of frames (or video parts, with `--concat`) in, one file out.
//!
//! Everything is checked before the output is started: the extension, the settings, the
//! numbering and the size of every frame. The output appears under its name only when it is
//! complete.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use flipbook::{
    concat_videos, frame_size, run_in_order, scan_frames, EncodeError, Image, NamePattern,
    VideoFormat, VideoSettings, VideoWriter,
};
use rayon::prelude::*;

/// Arguments of `flipbook encode`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Formats by extension: .mp4 (H.264, yuv420p, odd sides padded to even, \
faststart) and .webm (VP9) through ffmpeg on PATH; .gif (a palette of 256 colours a frame) and \
.apng/.png (animated PNG, lossless) without ffmpeg."
)]
pub struct Args {
    /// The frame directory; with --concat, the video files to join, in order.
    #[arg(required = true, value_name = "DIR")]
    pub inputs: Vec<PathBuf>,
    /// The output file: .mp4, .webm, .gif, .apng or .png.
    #[arg(short, long, value_name = "OUT")]
    pub output: PathBuf,
    /// Frames per second: a number (24, 29.97) or a ratio (24000/1001).
    #[arg(long, value_name = "F", default_value = "24", value_parser = parse_fps)]
    pub fps: f64,
    /// Quality of mp4 (0–51, default 23) and webm (0–63, default 31): lower is better.
    #[arg(long, value_name = "N")]
    pub crf: Option<u8>,
    /// GIF and APNG: loop forever (default: play once).
    #[arg(long = "loop")]
    pub looping: bool,
    /// GIF: Floyd–Steinberg dithering (smoother gradients, larger files).
    #[arg(long)]
    pub dither: bool,
    /// Accept gaps in the numbering: the frame before a gap is held until the next one, so
    /// the timing stays the scene's.
    #[arg(long)]
    pub allow_gaps: bool,
    /// Frame file names, `#` for the digits (zero-padded to the count of `#`).
    #[arg(long, value_name = "PATTERN", default_value = "frame_####.png")]
    pub name: NamePattern,
    /// Join the video files given (all .mp4 or all .webm, same codec settings) without
    /// re-encoding, through ffmpeg's concat demuxer.
    #[arg(long)]
    pub concat: bool,
    /// Make the output durable (fsync) before it is renamed into place.
    #[arg(long)]
    pub fsync: bool,
    /// No progress bar and no summary line.
    #[arg(short, long)]
    pub quiet: bool,
}

/// `24`, `29.97` or `24000/1001`.
pub fn parse_fps(s: &str) -> Result<f64, String> {
    let bad = || {
        format!("`{s}` is not a frame rate: use a number such as 24 or 29.97, or a ratio such as 24000/1001")
    };
    let v = match s.split_once('/') {
        Some((a, b)) => {
            let (a, b): (f64, f64) = (
                a.trim().parse().map_err(|_| bad())?,
                b.trim().parse().map_err(|_| bad())?,
            );
            a / b
        }
        None => s.trim().parse().map_err(|_| bad())?,
    };
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(bad())
    }
}

/// A progress bar on a terminal, nothing elsewhere.
pub fn progress_bar(len: u64, quiet: bool, what: &str) -> Option<indicatif::ProgressBar> {
    (!quiet && std::io::stderr().is_terminal()).then(|| {
        let bar = indicatif::ProgressBar::new(len);
        let template = format!(
            "{{spinner}} [{{elapsed_precise}}] {{wide_bar}} {{pos}}/{{len}} {what} ({{per_sec}}, eta {{eta}})"
        );
        bar.set_style(
            indicatif::ProgressStyle::with_template(&template)
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar
    })
}

/// Refuses an output that is a directory or whose directory does not exist.
pub fn check_output_file(flag: &str, p: &Path) -> Result<(), super::Error> {
    let parent = p.parent().filter(|d| !d.as_os_str().is_empty());
    if parent.is_some_and(|d| !d.is_dir()) || p.is_dir() {
        return Err(format!(
            "{flag} {}: not a file in an existing directory",
            p.display()
        )
        .into());
    }
    Ok(())
}

fn human_size(path: &Path) -> String {
    let n = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0);
    if n >= 1 << 20 {
        format!("{:.1} MiB", n as f64 / f64::from(1 << 20))
    } else {
        format!("{:.1} KiB", n as f64 / 1024.0)
    }
}

fn decode(path: &Path) -> Result<Image, EncodeError> {
    flipbook::read_png(path)
        .map(|p| p.image)
        .map_err(|source| EncodeError::Decode {
            path: path.to_path_buf(),
            source,
        })
}

pub fn run(args: Args) -> Result<ExitCode, super::Error> {
    let started = std::time::Instant::now();
    let format = VideoFormat::from_path(&args.output)?;
    check_output_file("-o", &args.output)?;
    // A killed encode of the same output left its temporary file: remove it (only that).
    let out_dir = args.output.parent().filter(|d| !d.as_os_str().is_empty());
    let out_name = args
        .output
        .file_name()
        .map(|n| n.to_string_lossy().into_owned());
    flipbook::remove_stale_temps(out_dir.unwrap_or(Path::new(".")), &|t| {
        Some(t) == out_name.as_deref()
    })
    .map_err(|source| EncodeError::Io {
        path: args.output.clone(),
        source,
    })?;
    if args.concat {
        concat_videos(&args.inputs, &args.output, args.fsync)?;
        if !args.quiet {
            eprintln!(
                "joined {} videos in {:.2} s → {} ({})",
                args.inputs.len(),
                started.elapsed().as_secs_f64(),
                args.output.display(),
                human_size(&args.output)
            );
        }
        return Ok(ExitCode::SUCCESS);
    }
    let [dir] = args.inputs.as_slice() else {
        return Err(format!(
            "encode takes one frame directory ({} given); to join videos pass --concat",
            args.inputs.len()
        )
        .into());
    };
    let settings = VideoSettings {
        fps: args.fps,
        crf: args.crf,
        looping: args.looping,
        dither: args.dither,
        fsync: args.fsync,
    };
    VideoWriter::check(&args.output, format, &settings)?;
    if !dir.is_dir() {
        return Err(format!("{}: not a directory of frames", dir.display()).into());
    }
    let frames = scan_frames(dir, &args.name, args.allow_gaps)?;
    // Every frame's size, from its header, before anything is encoded.
    let sizes: Vec<(u32, u32)> = frames
        .par_iter()
        .map(|f| frame_size(&f.path))
        .collect::<Result<_, _>>()?;
    let (w, h) = sizes[0];
    if let Some(i) = sizes.iter().position(|&s| s != (w, h)) {
        return Err(EncodeError::Size {
            path: frames[i].path.clone(),
            width: sizes[i].0,
            height: sizes[i].1,
            first: frames[0].path.clone(),
            first_w: w,
            first_h: h,
        }
        .into());
    }
    let mut writer = VideoWriter::create(&args.output, settings, w, h, frames.len() as u64)?;
    let preparer = writer.preparer();
    let bar = progress_bar(frames.len() as u64, args.quiet, "frames");
    // Frames are decoded and prepared on every core, taken in order, and pushed in order as
    // soon as each is ready, while the next ones decode: memory holds one reorder window.
    let threads = rayon::current_num_threads().max(2);
    let produce = |i: usize| decode(&frames[i].path).map(|img| preparer.prepare(&img));
    run_in_order(
        frames.len(),
        threads,
        2 * threads + 2,
        &produce,
        &mut |i, p| {
            let slots = frames.get(i + 1).map_or(1, |n| n.frame - frames[i].frame);
            writer.push(p, slots)?;
            if let Some(b) = &bar {
                b.inc(1);
            }
            Ok(())
        },
    )?;
    let (n, seconds) = writer.finish()?;
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    if !args.quiet {
        eprintln!(
            "encoded {n} frames at {w}×{h} ({seconds:.2} s at {} fps) in {:.2} s → {} ({})",
            args.fps,
            started.elapsed().as_secs_f64(),
            args.output.display(),
            human_size(&args.output)
        );
    }
    Ok(ExitCode::SUCCESS)
}
