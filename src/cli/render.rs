//! `flipbook render`: a scene in, a directory of PNG frames out.
//!
//! Everything is checked before any work starts (scene, meshes, frame range, size, output
//! path): a refused run does not create or touch the output directory.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

use flipbook::limits::parse_size;
use flipbook::{FrameRange, FrameSet, PngLevel, RenderJob, RenderOptions, Renderer, Scene, Shard};

/// Arguments of `flipbook render`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The scene file (TOML, or glTF: `.gltf`, `.glb`).
    pub scene: PathBuf,
    /// Output directory for frame_0000.png, frame_0001.png, … (created if missing).
    #[arg(short, long, value_name = "DIR")]
    pub output: PathBuf,
    /// Frames to render: A..B (B excluded), A..=B (B included), A.., or one frame A.
    /// Default: all.
    #[arg(long, value_name = "RANGE")]
    pub frames: Option<FrameRange>,
    /// Render only part I of N interleaved parts (I from 1 to N): frames A+I−1, A+I−1+N, …
    /// For CI matrices and array jobs; every part writes into the same directory.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<Shard>,
    /// Worker threads (default: one per core).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..=1024))]
    pub threads: Option<u16>,
    /// Image size, overriding [render] width and height, e.g. 640x360.
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    pub size: Option<(u32, u32)>,
    /// Samples per pixel, 1 to 16 (1 = one sample at the pixel centre), overriding [render].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=16))]
    pub antialias: Option<u32>,
    /// Skip frames whose file already exists (files are written atomically, so an existing
    /// frame is complete).
    #[arg(long)]
    pub resume: bool,
    /// PNG compression: fast (default) or best (smaller files, for committed images).
    #[arg(long, value_name = "LEVEL", default_value = "fast", value_parser = super::parse_png)]
    pub png: PngLevel,
    /// Also write an animated GIF preview of the frames (at most 120, 320 px wide).
    #[arg(long, value_name = "FILE.gif")]
    pub preview: Option<PathBuf>,
    /// Also write a contact sheet: up to 48 frames, six to a row, each 240 px wide
    /// (narrower frames keep their width).
    #[arg(long, value_name = "FILE.png")]
    pub contact_sheet: Option<PathBuf>,
    /// Draw every object's motion path (the curve its origin traces) over the frames.
    #[arg(long)]
    pub motion_paths: bool,
    /// No progress bar and no summary line.
    #[arg(short, long)]
    pub quiet: bool,
    #[command(flatten)]
    pub select: super::scene_args::SceneArgs,
}

pub fn run(args: Args) -> Result<ExitCode, super::Error> {
    let scene = Scene::load_with(&args.scene, &args.select.options())?;
    super::warn(&scene);
    let opts = RenderOptions {
        antialias: args.antialias,
        size: args.size,
        motion_paths: args.motion_paths,
    };
    let renderer = Renderer::new(&scene, &opts)?;
    let frames = FrameSet::new(args.frames, args.shard, renderer.frame_count())?;
    if args.output.exists() && !args.output.is_dir() {
        return Err(format!(
            "{}: the output path exists and is not a directory",
            args.output.display()
        )
        .into());
    }
    for (flag, path) in [
        ("--preview", &args.preview),
        ("--contact-sheet", &args.contact_sheet),
    ] {
        if let Some(p) = path {
            let parent = p.parent().filter(|d| !d.as_os_str().is_empty());
            if parent.is_some_and(|d| !d.is_dir()) || p.is_dir() {
                return Err(format!(
                    "{flag} {}: not a file in an existing directory",
                    p.display()
                )
                .into());
            }
        }
    }
    let job = RenderJob {
        out_dir: args.output.clone(),
        frames,
        threads: args.threads.map(usize::from),
        resume: args.resume,
        png: args.png,
        preview: args.preview,
        contact_sheet: args.contact_sheet,
    };

    let bar = (!args.quiet && std::io::stderr().is_terminal()).then(|| {
        let bar = indicatif::ProgressBar::new(frames.count);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} frames ({per_sec}, eta {eta})",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar
    });
    let report = job.run(&renderer, &|| {
        if let Some(b) = &bar {
            b.inc(1);
        }
    });
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let report = report?;
    if !args.quiet {
        let (w, h) = renderer.size();
        let skipped = if report.skipped > 0 {
            format!(", {} skipped (already complete)", report.skipped)
        } else {
            String::new()
        };
        let plural = if report.rendered == 1 { "" } else { "s" };
        eprintln!(
            "rendered {} frame{plural}{skipped} at {w}×{h} in {:.2} s ({:.1} frames/s) → {}",
            report.rendered,
            report.seconds,
            report.rendered as f64 / report.seconds.max(1e-9),
            args.output.display()
        );
    }
    Ok(ExitCode::SUCCESS)
}
