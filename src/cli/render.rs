//! `flipbook render`: a scene in, a directory of PNG frames out.
//!
//! Everything is checked before any work starts (scene, meshes, frame range, size, output
//! path): a refused run does not create or touch the output directory.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use flipbook::limits::parse_size;
use flipbook::{
    check_video_size, resolve_shard, write_atomic, FrameList, JobReport, NamePattern, PngLevel,
    RenderJob, RenderOptions, Renderer, ResolvedShard, Scene, ShardArg, ShardLayout, VideoFormat,
    VideoSettings, VideoWriter,
};

use super::encode::{check_output_file, progress_bar};

/// Arguments of `flipbook render`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The scene file (TOML, or glTF: `.gltf`, `.glb`).
    pub scene: PathBuf,
    /// Output directory for the frames, frame_0000.png, … (created if missing). Optional
    /// with --video.
    #[arg(short, long, value_name = "DIR", required_unless_present = "video")]
    pub output: Option<PathBuf>,
    /// Frames to render: a comma-separated list of N, A-B (both included), A-B:S or A-BxS
    /// (every S-th), A..B (B excluded), A..=B, A..; overlaps are merged. Default: all.
    #[arg(long, value_name = "LIST")]
    pub frames: Option<FrameList>,
    /// Drop the frames of --frames past the scene's end instead of refusing the list.
    #[arg(long)]
    pub clamp: bool,
    /// Render part I of N (I from 1 to N), or `auto`: read the part from the CI or farm job
    /// (Slurm, GitLab, CircleCI, Buildkite, Kubernetes with --shard-count). Every part
    /// writes into the same directory.
    #[arg(long, value_name = "I/N|auto")]
    pub shard: Option<ShardArg>,
    /// The shard count for --shard auto in a Kubernetes indexed Job (its completions).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub shard_count: Option<u64>,
    /// Shards take contiguous runs of the frames (default: interleaved, frame I−1, I−1+N, …).
    #[arg(long)]
    pub contiguous: bool,
    /// Frame file names: `#` for the digits, zero-padded to the count of `#`.
    #[arg(long, value_name = "PATTERN", default_value = "frame_####.png")]
    pub name: NamePattern,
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
    /// Also encode the frames, in order while rendering, into OUT (.mp4, .webm, .gif, .apng)
    /// at the scene's fps.
    #[arg(long, value_name = "OUT")]
    pub video: Option<PathBuf>,
    /// --video quality: mp4 0–51 (default 23), webm 0–63 (default 31).
    #[arg(long, value_name = "N", requires = "video")]
    pub crf: Option<u8>,
    /// --video .gif/.apng: loop forever (default: play once).
    #[arg(long = "loop", requires = "video")]
    pub looping: bool,
    /// --video .gif: Floyd–Steinberg dithering.
    #[arg(long, requires = "video")]
    pub dither: bool,
    /// Write a JSON report of the run (every frame written or skipped, seconds, frames/s,
    /// paths) to FILE, or to stdout without FILE.
    #[arg(long, value_name = "FILE", num_args = 0..=1, default_missing_value = "-")]
    pub json: Option<PathBuf>,
    /// Make every file durable (fsync the file before its rename and the directory after).
    #[arg(long)]
    pub fsync: bool,
    /// Also write an animated GIF preview of the frames (at most 120, 320 px wide).
    #[arg(long, value_name = "FILE.gif")]
    pub preview: Option<PathBuf>,
    /// Also write a contact sheet: up to 48 frames in a grid, 240 px wide each.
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

/// The frames of this run: the list, then the shard's part of it.
fn job_frames(args: &Args, total: u64) -> Result<(Vec<u64>, Option<ResolvedShard>), super::Error> {
    let shard = resolve_shard(args.shard, args.shard_count, &|k| std::env::var(k).ok())?;
    if args.contiguous && shard.is_none() {
        return Err("--contiguous goes with --shard I/N or --shard auto".into());
    }
    let list = args.frames.clone().unwrap_or_else(FrameList::all);
    let mut frames = list.resolve(total, args.clamp)?;
    if let Some(s) = shard {
        let layout = if args.contiguous {
            ShardLayout::Contiguous
        } else {
            ShardLayout::Interleaved
        };
        frames = s.part.select(&frames, layout);
    }
    Ok((frames, shard))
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
    super::warn_renderer(&renderer);
    let (frames, shard) = job_frames(&args, renderer.frame_count())?;
    if let Some(out) = &args.output {
        if out.exists() && !out.is_dir() {
            return Err(format!(
                "{}: the output path exists and is not a directory",
                out.display()
            )
            .into());
        }
    }
    for (flag, path) in [
        ("--preview", &args.preview),
        ("--contact-sheet", &args.contact_sheet),
        ("--video", &args.video),
    ] {
        if let Some(p) = path {
            check_output_file(flag, p)?;
        }
    }
    if let Some(p) = args.json.as_ref().filter(|p| p.as_os_str() != "-") {
        check_output_file("--json", p)?;
    }
    let (w, h) = renderer.size();
    let video = match &args.video {
        Some(path) => {
            let format = VideoFormat::from_path(path)?;
            let settings = VideoSettings {
                fps: renderer.fps(),
                crf: args.crf,
                looping: args.looping,
                dither: args.dither,
                fsync: args.fsync,
            };
            VideoWriter::check(path, format, &settings)?;
            check_video_size(path, format, w, h)?;
            if frames.is_empty() {
                return Err(format!(
                    "--video {}: this shard has no frames to encode",
                    path.display()
                )
                .into());
            }
            Some((path.clone(), settings))
        }
        None => None,
    };
    let job = RenderJob {
        out_dir: args.output.clone(),
        frames,
        name: args.name.clone(),
        threads: args.threads.map(usize::from),
        resume: args.resume,
        png: args.png,
        fsync: args.fsync,
        video,
        preview: args.preview.clone(),
        contact_sheet: args.contact_sheet.clone(),
    };

    let bar = progress_bar(job.frames.len() as u64, args.quiet, "frames");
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
        let skipped = if report.skipped > 0 {
            format!(", {} skipped (already complete)", report.skipped)
        } else {
            String::new()
        };
        let plural = if report.rendered == 1 { "" } else { "s" };
        let mut to: Vec<String> = Vec::new();
        to.extend(args.output.iter().map(|p| p.display().to_string()));
        to.extend(args.video.iter().map(|p| p.display().to_string()));
        let part = shard.map_or(String::new(), |s| {
            format!(
                " (shard {}/{} from {})",
                s.part.index, s.part.count, s.source
            )
        });
        eprintln!(
            "rendered {} frame{plural}{skipped}{part} at {w}×{h} in {:.2} s ({:.1} frames/s) → {}",
            report.rendered,
            report.seconds,
            report.rendered as f64 / report.seconds.max(1e-9),
            to.join(" and ")
        );
        if !report.stale_removed.is_empty() {
            eprintln!(
                "removed {} temporary file(s) left by a killed run",
                report.stale_removed.len()
            );
        }
    }
    if let Some(p) = &args.json {
        let text = json_report(&args, &report, shard, (w, h), renderer.fps());
        if p.as_os_str() == "-" {
            println!("{text}");
        } else {
            write_atomic(p, |f| {
                use std::io::Write;
                writeln!(f, "{text}")
            })
            .map_err(|e| format!("--json {}: {e}", p.display()))?;
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn path_value(p: Option<&Path>) -> serde_json::Value {
    p.map_or(serde_json::Value::Null, |p| {
        serde_json::Value::String(p.display().to_string())
    })
}

/// The `--json` report.
fn json_report(
    args: &Args,
    report: &JobReport,
    shard: Option<ResolvedShard>,
    (w, h): (u32, u32),
    fps: f64,
) -> String {
    use serde_json::json;
    let frames: Vec<serde_json::Value> = report
        .frames
        .iter()
        .map(|f| {
            json!({
                "frame": f.frame,
                "status": if f.rendered { "written" } else { "skipped" },
                "path": path_value(f.path.as_deref()),
                "seconds": f.seconds,
            })
        })
        .collect();
    let shard = shard.map(|s| {
        json!({
            "index": s.part.index,
            "count": s.part.count,
            "source": s.source,
            "layout": if args.contiguous { "contiguous" } else { "interleaved" },
        })
    });
    let removed: Vec<serde_json::Value> = report
        .stale_removed
        .iter()
        .map(|p| path_value(Some(p)))
        .collect();
    json!({
        "scene": args.scene.display().to_string(),
        "output_dir": path_value(args.output.as_deref()),
        "video": path_value(args.video.as_deref()),
        "width": w,
        "height": h,
        "fps": fps,
        "shard": shard,
        "rendered": report.rendered,
        "skipped": report.skipped,
        "seconds": report.seconds,
        "frames_per_second": report.rendered as f64 / report.seconds.max(1e-9),
        "stale_temp_files_removed": removed,
        "frames": frames,
    })
    .to_string()
}
