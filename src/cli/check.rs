//! `flipbook check`: render a scene (or a plot) and compare it with golden images in one step.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use flipbook::limits::parse_size;
use flipbook::parse_frame_list;
use flipbook::{
    frame_file_name, update_requested, write_golden_report, DiffError, GoldenCheck, GoldenOutcome,
    GoldenStatus, Plot, RenderOptions, Renderer, Scene, Tolerance,
};
use rayon::prelude::*;

use super::diff::ToleranceArgs;

/// Arguments of `flipbook check`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Exit status: 0 every image matches its golden, 1 something differs, \
is missing or was rewritten by --update, 2 an error."
)]
pub struct Args {
    /// A scene file, or a plot file (a TOML file with [figure] or [[series]] is a plot).
    subject: PathBuf,
    /// The golden directory: frame_0000.png, frame_0001.png, … for a scene; NAME.png for the
    /// plot file NAME.toml. On failure NAME.actual.png and NAME.diff.png are written beside
    /// each golden.
    #[arg(long, value_name = "DIR")]
    golden: PathBuf,
    /// Rewrite the goldens that are missing or differ with the rendered images. The run
    /// still fails (exit 1), so the new images are looked at before they are committed.
    /// Same as FLIPBOOK_UPDATE=1.
    #[arg(long)]
    update: bool,
    /// Frames to check (scenes): a comma-separated list of frames and ranges, e.g.
    /// 0,12,20..24 or 0..=6. Default: the frames that have a golden in DIR, or every frame
    /// when DIR has none.
    #[arg(long, value_name = "LIST")]
    frames: Option<String>,
    /// Render size (scenes), overriding [render], e.g. 160x90. Must match the goldens.
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    size: Option<(u32, u32)>,
    /// Samples per pixel (scenes), 1 to 16, overriding [render].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=16))]
    antialias: Option<u32>,
    #[command(flatten)]
    tolerance: ToleranceArgs,
    /// Write a self-contained HTML report of the failing images (golden, actual and diff
    /// side by side).
    #[arg(long, value_name = "FILE.html")]
    report: Option<PathBuf>,
    /// Print only the failures and the total.
    #[arg(short, long)]
    quiet: bool,
    #[command(flatten)]
    select: super::scene_args::SceneArgs,
}

/// Frames `k` with a golden `DIR/frame_kkkk.png` (k < total).
fn golden_frames(dir: &Path, total: u64) -> Vec<u64> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut frames: Vec<u64> = entries
        .filter_map(|e| e.ok())
        .filter_map(|e| {
            let name = e.file_name().into_string().ok()?;
            let k: u64 = name
                .strip_prefix("frame_")?
                .strip_suffix(".png")?
                .parse()
                .ok()?;
            (k < total && frame_file_name(k) == name).then_some(k)
        })
        .collect();
    frames.sort_unstable();
    frames
}

/// True when the TOML file is a plot file ([figure] or [[series]] at the top level).
fn is_plot(path: &Path) -> Result<bool, super::Error> {
    let bytes = std::fs::read(path).map_err(|source| match source.kind() {
        std::io::ErrorKind::NotFound => super::IoError::Missing(path.to_path_buf()),
        _ => super::IoError::Read {
            path: path.to_path_buf(),
            source,
        },
    })?;
    if flipbook::gltf::is_gltf(path, &bytes) {
        return Ok(false);
    }
    Ok(Plot::is_plot_text(&String::from_utf8_lossy(&bytes)))
}

/// What is checked: the images, one at a time, with their golden paths.
enum Subject {
    Scene {
        renderer: Box<Renderer>,
        frames: Vec<u64>,
    },
    Plot(Box<Plot>, PathBuf),
}

pub fn run(args: Args) -> Result<ExitCode, super::Error> {
    let tolerance: Tolerance = args.tolerance.tolerance()?;
    if args.golden.exists() && !args.golden.is_dir() {
        return Err(format!(
            "--golden `{}` is a file: give the directory that holds the golden PNGs",
            args.golden.display()
        )
        .into());
    }
    let check = GoldenCheck {
        tolerance,
        update: args.update || update_requested(),
    };
    let subject = if is_plot(&args.subject)? {
        if args.frames.is_some() || args.size.is_some() || args.antialias.is_some() {
            return Err(format!(
                "`{}` is a plot file: --frames, --size and --antialias apply to scenes",
                args.subject.display()
            )
            .into());
        }
        let plot = Plot::load(&args.subject)?;
        let stem = args
            .subject
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "plot".to_string());
        Subject::Plot(Box::new(plot), args.golden.join(format!("{stem}.png")))
    } else {
        let scene = Scene::load_with(&args.subject, &args.select.options())?;
        super::warn(&scene);
        let opts = RenderOptions {
            antialias: args.antialias,
            size: args.size,
            ..RenderOptions::default()
        };
        let renderer = Renderer::new(&scene, &opts)?;
        let total = renderer.frame_count();
        let frames = match &args.frames {
            Some(list) => parse_frame_list(list, total)?,
            None => {
                let found = golden_frames(&args.golden, total);
                if found.is_empty() {
                    parse_frame_list("0..", total)?
                } else {
                    found
                }
            }
        };
        Subject::Scene {
            renderer: Box::new(renderer),
            frames,
        }
    };

    let mut stdout = std::io::stdout().lock();
    let mut failed: Vec<GoldenOutcome> = Vec::new();
    let (mut checked, mut updated) = (0u64, 0u64);
    let mut record = |outcome: GoldenOutcome| {
        checked += 1;
        let tag = match outcome.status {
            GoldenStatus::Matched => "ok  ",
            GoldenStatus::Updated => "NEW ",
            _ => "FAIL",
        };
        if !(args.quiet && outcome.passed()) {
            let _ = writeln!(stdout, "{tag} {}", outcome.describe());
        }
        if outcome.status == GoldenStatus::Updated {
            updated += 1;
        }
        if !outcome.passed() {
            failed.push(outcome);
        }
    };
    match &subject {
        Subject::Plot(plot, golden) => record(check.check(&plot.render(), golden)?),
        Subject::Scene { renderer, frames } => {
            // Frames render and compare in parallel, a chunk at a time, so the lines come
            // out in frame order as they are ready and memory stays bounded.
            for chunk in frames.chunks(16) {
                let outcomes: Vec<Result<GoldenOutcome, DiffError>> = chunk
                    .par_iter()
                    .map(|&k| {
                        let golden = args.golden.join(frame_file_name(k));
                        check.check(&renderer.render_frame(k), &golden)
                    })
                    .collect();
                for outcome in outcomes {
                    record(outcome?);
                }
            }
        }
    }

    let summary = format!(
        "total: {checked} image{} checked, {} match, {} fail{}",
        if checked == 1 { "" } else { "s" },
        checked - failed.len() as u64,
        failed.len(),
        if updated > 0 {
            format!(
                " ({updated} golden{} rewritten: look at {}, then run again without --update)",
                if updated == 1 { "" } else { "s" },
                if updated == 1 { "it" } else { "them" }
            )
        } else {
            String::new()
        }
    );
    if let Some(report) = &args.report {
        write_golden_report(
            report,
            &format!("flipbook check {}", args.subject.display()),
            checked,
            &failed,
            &summary,
            &check.tolerance,
        )?;
    }
    let _ = writeln!(stdout, "{summary}");
    Ok(if failed.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn goldens_on_disk_pick_the_default_frames() {
        let dir = tempfile::tempdir().unwrap();
        for name in [
            "frame_0002.png",
            "frame_0010.png",
            "frame_0099.png",
            "frame_2.png",
        ] {
            std::fs::write(dir.path().join(name), b"").unwrap();
        }
        std::fs::write(dir.path().join("frame_0002.diff.png"), b"").unwrap();
        // frame_0099 is past the last frame; frame_2.png is not a frame file name.
        assert_eq!(golden_frames(dir.path(), 50), vec![2, 10]);
        assert!(golden_frames(&dir.path().join("none"), 50).is_empty());
    }
}
