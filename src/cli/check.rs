//! `flipbook check`: render a scene (or a plot) and compare it with golden images in one step.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use flipbook::limits::parse_size;
use flipbook::limits::MAX_CHECK_FRAMES;
use flipbook::{
    update_requested, write_golden_report, Case, DiffError, FrameList, GoldenCheck, GoldenOutcome,
    GoldenStatus, NamePattern, Plot, RenderOptions, Renderer, Scene, Suite, Tolerance,
};
use rayon::prelude::*;

use super::diff::{CiArgs, ToleranceArgs};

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
    /// plot file NAME.toml. On failure NAME.new.png (the render, for `flipbook review`)
    /// and NAME.diff.png are written beside each golden, or into --out.
    #[arg(long, value_name = "DIR")]
    golden: PathBuf,
    /// Rewrite the goldens that are missing or differ with the rendered images. The run
    /// still fails (exit 1), so the new images are looked at before they are committed.
    /// Same as FLIPBOOK_UPDATE=1.
    #[arg(long)]
    update: bool,
    /// Frames to check (scenes): a frame list as for render, e.g. 0,12,20..24, 0..=6 or
    /// 1-3,5. Default: the frames that have a golden in DIR, or every frame
    /// when DIR has none.
    #[arg(long, value_name = "LIST")]
    frames: Option<String>,
    /// Golden file names of a scene: `#` for the digits, zero-padded to the count of `#`.
    #[arg(long, value_name = "PATTERN", default_value = "frame_####.png")]
    name: NamePattern,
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
    /// Write the failure artifacts (NAME.new.png, NAME.diff.png) into DIR instead of beside
    /// the goldens, e.g. to upload as a CI artifact for `flipbook review --from DIR`.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    #[command(flatten)]
    ci: CiArgs,
    #[command(flatten)]
    select: super::scene_args::SceneArgs,
}

/// `0,12,20..24` or `1-3,5` → the frames, sorted, without repeats, all below `total` (the
/// frame lists of `flipbook render`), at most [`MAX_CHECK_FRAMES`].
fn parse_frames(list: &str, total: u64) -> Result<Vec<u64>, super::Error> {
    let frames = list.parse::<FrameList>()?.resolve(total, false)?;
    if frames.len() as u64 > MAX_CHECK_FRAMES {
        return Err(format!(
            "--frames {list}: {} frames; check at most {MAX_CHECK_FRAMES} at a time",
            frames.len()
        )
        .into());
    }
    Ok(frames)
}

/// Frames `k` with a golden `DIR/<name(k)>` (k < total).
fn golden_frames(dir: &Path, name: &NamePattern, total: u64) -> Vec<u64> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut frames: Vec<u64> = entries
        .filter_map(|e| e.ok())
        .filter_map(|e| {
            let file = e.file_name().into_string().ok()?;
            let k = name.frame_of(&file)?;
            (k < total).then_some(k)
        })
        .collect();
    frames.sort_unstable();
    frames
}

/// The size to render at when `--size` is not given, and the note that says so: the goldens'
/// own size when every golden of the run that exists has one size and it is not the scene's
/// (`None`: the scene's size). Goldens of several sizes get a note that names `--size`.
fn golden_size(goldens: &[PathBuf], scene: (u32, u32)) -> (Option<(u32, u32)>, Option<String>) {
    let mut sizes: Vec<((u32, u32), &Path)> = Vec::new();
    for g in goldens.iter().filter(|g| g.is_file()) {
        // An unreadable golden is reported by its own check, with the others.
        if let Ok(size) = flipbook::png_size(g) {
            if !sizes.iter().any(|(s, _)| *s == size) {
                sizes.push((size, g));
            }
        }
    }
    let (w, h) = scene;
    match sizes.as_slice() {
        [] => (None, None),
        [(size, _)] if *size == scene => (None, None),
        [((gw, gh), _)] => (
            Some((*gw, *gh)),
            Some(format!(
                "note: rendering at {gw}x{gh}, the goldens' size (the scene's is {w}x{h}; --size overrides)"
            )),
        ),
        [(a, first), (b, second), ..] => (
            None,
            Some(format!(
                "note: the goldens have several sizes ({} is {}x{}, {} is {}x{}); rendering at the scene's {w}x{h}: pass --size {}x{} (with --frames) to check the others",
                first.display(),
                a.0,
                a.1,
                second.display(),
                b.0,
                b.1,
                a.0,
                a.1
            )),
        ),
    }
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
    let tolerance: Tolerance = args
        .tolerance
        .tolerance(Tolerance::for_renders().max_delta)?;
    if args.golden.exists() && !args.golden.is_dir() {
        return Err(format!(
            "--golden `{}` is a file: give the directory that holds the golden PNGs",
            args.golden.display()
        )
        .into());
    }
    args.ci.validate()?;
    let started = std::time::Instant::now();
    let check = GoldenCheck {
        tolerance,
        update: args.update || update_requested(),
        out_dir: args.out.clone(),
    };
    if let Some(out) = &args.out {
        std::fs::create_dir_all(out).map_err(|e| {
            format!(
                "--out `{}`: cannot create the directory: {e}",
                out.display()
            )
        })?;
    }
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
        let total = scene.frame_count();
        let frames = match &args.frames {
            Some(list) => parse_frames(list, total)?,
            None => {
                let found = golden_frames(&args.golden, &args.name, total);
                if found.is_empty() {
                    parse_frames("0..", total)?
                } else {
                    found
                }
            }
        };
        let size = match args.size {
            Some(size) => Some(size),
            None => {
                let goldens: Vec<PathBuf> = frames
                    .iter()
                    .map(|&k| args.golden.join(args.name.name(k)))
                    .collect();
                let (size, note) = golden_size(&goldens, (scene.render.width, scene.render.height));
                if let (Some(note), false) = (note, args.quiet) {
                    println!("{note}");
                }
                size
            }
        };
        let opts = RenderOptions {
            antialias: args.antialias,
            size,
            ..RenderOptions::default()
        };
        let renderer = Renderer::new(&scene, &opts)?;
        super::warn_renderer(&renderer);
        Subject::Scene {
            renderer: Box::new(renderer),
            frames,
        }
    };

    let mut stdout = std::io::stdout().lock();
    let mut failed: Vec<GoldenOutcome> = Vec::new();
    let mut cases: Vec<Case> = Vec::new();
    let (mut checked, mut updated) = (0u64, 0u64);
    let mut record = |outcome: GoldenOutcome| {
        checked += 1;
        let mut case = Case::from(&outcome);
        if let (Some(r), false) = (&args.report, outcome.passed()) {
            case.files.push(("report".to_string(), r.clone()));
        }
        cases.push(case);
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
                        let golden = args.golden.join(args.name.name(k));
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
    let suite = Suite {
        name: format!("flipbook check {}", args.subject.display()),
        cases,
        seconds: started.elapsed().as_secs_f64(),
    };
    args.ci.emit(&suite, &mut stdout)?;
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
        let name = NamePattern::default();
        assert_eq!(golden_frames(dir.path(), &name, 50), vec![2, 10]);
        assert!(golden_frames(&dir.path().join("none"), &name, 50).is_empty());
        let short: NamePattern = "frame_#.png".parse().unwrap();
        assert_eq!(golden_frames(dir.path(), &short, 50), vec![2]);
    }
}
