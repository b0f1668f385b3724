//! `flipbook plot`: a plot file, or channels of a scene, to one PNG.

use std::path::PathBuf;
use std::process::ExitCode;

use flipbook::limits::MAX_SIDE;
use flipbook::{ChannelSpec, Plot, PngLevel, Scene};

/// Arguments of `flipbook plot`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  flipbook plot scenes/plots/bezier-construction.toml -o bezier.png\n  flipbook plot --scene scenes/robot-arm.toml --channel upper.rotation.angle,lower.rotation.angle -o arm.png"
)]
pub struct Args {
    /// The plot file (TOML; see the README's "Plot format").
    #[arg(required_unless_present = "scene", conflicts_with = "scene")]
    plot: Option<PathBuf>,

    /// Plot animation channels of this scene instead of a plot file.
    #[arg(long, value_name = "SCENE", requires = "channel")]
    scene: Option<PathBuf>,

    /// A channel to plot: OBJECT.translation.{x,y,z} or OBJECT.rotation.{angle,w,x,y,z}
    /// (`camera` is the camera). Repeatable, or a comma list.
    #[arg(long, value_name = "SPEC")]
    channel: Vec<String>,

    /// The PNG to write (default: the input's name with `.png`, in the current directory).
    #[arg(short, long, value_name = "PNG")]
    output: Option<PathBuf>,

    /// Figure width in pixels (overrides the file).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_SIDE)))]
    width: Option<u32>,

    /// Figure height in pixels (overrides the file).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_SIDE)))]
    height: Option<u32>,

    /// Pixel density: 2 draws the same figure with twice the pixels a side.
    #[arg(long)]
    scale: Option<f64>,

    /// Title (overrides the file; "" for none).
    #[arg(long)]
    title: Option<String>,

    /// PNG compression: fast (default) or best (smaller files, for committed images), as
    /// for `render`.
    #[arg(long, value_name = "LEVEL", default_value = "fast", value_parser = super::parse_png)]
    png: PngLevel,

    #[command(flatten)]
    select: super::scene_args::SceneArgs,
}

pub fn run(args: Args) -> Result<ExitCode, super::Error> {
    // Validate everything before any work.
    if args.plot.is_some() && !args.channel.is_empty() {
        return Err("--channel plots a scene's channels: use it with --scene SCENE, not with a plot file (a plot file takes kind = \"channel\" series)".into());
    }
    if let Some(s) = args.scale {
        if !(s.is_finite() && (0.01..=16.0).contains(&s)) {
            return Err(
                format!("--scale {s} is out of range; use a number from 0.01 to 16").into(),
            );
        }
    }
    let (mut plot, input) = match (&args.plot, &args.scene) {
        (Some(p), _) => (Plot::load(p)?, p.clone()),
        (None, Some(scene_path)) => {
            let specs = ChannelSpec::parse_list(&args.channel)?;
            let scene = Scene::load_with(scene_path, &args.select.options())?;
            (
                Plot::from_channels(&scene, scene_path, &specs)?,
                scene_path.clone(),
            )
        }
        (None, None) => return Err("give a plot file, or --scene SCENE --channel SPEC".into()),
    };
    if let Some(w) = args.width {
        plot.width = w;
    }
    if let Some(h) = args.height {
        plot.height = h;
    }
    if let Some(s) = args.scale {
        plot.scale = s;
    }
    if let Some(t) = args.title {
        plot.title = t;
    }
    let (w, h) = plot.pixel_size();
    if w > MAX_SIDE || h > MAX_SIDE {
        return Err(format!(
            "the image would be {w} × {h} px; keep width·scale and height·scale at most {MAX_SIDE}"
        )
        .into());
    }
    let out = args.output.unwrap_or_else(|| {
        let stem = input
            .file_stem()
            .map(|s| s.to_os_string())
            .unwrap_or_default();
        PathBuf::from(stem).with_extension("png")
    });
    let img = plot.render();
    img.write_png(&out, args.png)
        .map_err(|source| super::IoError::WritePng {
            path: out.clone(),
            source,
        })?;
    Ok(ExitCode::SUCCESS)
}
