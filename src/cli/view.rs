//! `flipbook view`: one HTML page that plays a frame directory (see `flipbook::ViewJob`).

use std::path::PathBuf;
use std::process::ExitCode;

use flipbook::{write_view_page, ChannelSpec, NamePattern, Scene, ViewJob};

/// Arguments of `flipbook view`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  flipbook view out/robot-arm\n  flipbook view out/robot-arm -o arm.html --golden golden/scenes/robot-arm\n  flipbook view out/robot-arm --scene scenes/robot-arm.toml --channel upper.rotation.angle"
)]
pub struct Args {
    /// The directory of frames to play.
    dir: PathBuf,

    /// The page to write (default: DIR/index.html). Frames are linked by their path
    /// relative to the page, so keep the page and the frames together.
    #[arg(short, long, value_name = "HTML")]
    output: Option<PathBuf>,

    /// Show each frame beside or over its golden (paired by file name), in the report's
    /// views: side by side, slider, onion skin, difference.
    #[arg(long, value_name = "DIR")]
    golden: Option<PathBuf>,

    /// The scene the frames were rendered from: frame times, and the channels to plot.
    #[arg(long, value_name = "SCENE")]
    scene: Option<PathBuf>,

    /// A channel of --scene to plot under the frames, with a cursor at the frame's time
    /// (as for `flipbook plot`). Repeatable, or a comma list.
    #[arg(long, value_name = "SPEC", requires = "scene")]
    channel: Vec<String>,

    /// Frame file names, Blender's `#` placeholders (default frame_####.png).
    #[arg(long, value_name = "PATTERN", default_value = "frame_####.png")]
    name: NamePattern,

    /// Inline the frames (and goldens) in the page, for a single file; refused past
    /// 64 MiB of images (`flipbook::MAX_EMBED_BYTES`).
    #[arg(long)]
    embed: bool,

    #[command(flatten)]
    select: super::scene_args::SceneArgs,
}

pub fn run(args: Args) -> Result<ExitCode, super::Error> {
    // --fps is the scene's rate with --scene (as for `render`), else the frames' (default 24).
    let fps = args.select.fps.unwrap_or(24.0);
    if !(fps.is_finite() && fps > 0.0 && fps <= 10_000.0) {
        return Err(format!("--fps {fps}: use a rate above 0 and at most 10000").into());
    }
    if !args.dir.is_dir() {
        return Err(format!(
            "`{}` is not a directory: give the directory of frames to play",
            args.dir.display()
        )
        .into());
    }
    if let Some(g) = &args.golden {
        if !g.is_dir() {
            return Err(format!("--golden `{}` is not a directory", g.display()).into());
        }
    }
    let channels = ChannelSpec::parse_list(&args.channel)?;
    let scene = match &args.scene {
        Some(p) => {
            let scene = Scene::load_with(p, &args.select.options())?;
            super::warn(&scene);
            Some(scene)
        }
        None => None,
    };
    let output = args.output.unwrap_or_else(|| args.dir.join("index.html"));
    let job = ViewJob {
        frames: args.dir,
        pattern: args.name,
        output,
        golden: args.golden,
        scene,
        scene_path: args.scene,
        channels,
        fps,
        embed: args.embed,
    };
    let n = write_view_page(&job)?;
    eprintln!("{n} frames → {}", job.output.display());
    Ok(ExitCode::SUCCESS)
}
