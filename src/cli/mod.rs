//! Argument parsing and dispatch. One file per subcommand, each with its `Args` and `run`.

mod check;
mod diff;
mod encode;
mod generate;
mod plot;
mod poses;
mod render;
mod review;
mod scene_args;
mod view;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// The error type of the glue: any library error, printed once with its chain.
pub type Error = Box<dyn std::error::Error + Send + Sync>;

/// The glue's own I/O failures (the library's errors carry theirs).
#[derive(Debug, thiserror::Error)]
pub enum IoError {
    /// The input file does not exist.
    #[error("`{}` does not exist: give a scene or plot file", .0.display())]
    Missing(std::path::PathBuf),
    /// The input file exists but cannot be read.
    #[error("cannot read `{}`", .path.display())]
    Read {
        path: std::path::PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The output file cannot be written.
    #[error("{}: cannot write the PNG", .path.display())]
    WritePng {
        path: std::path::PathBuf,
        #[source]
        source: std::io::Error,
    },
}

/// Headless software renderer: keyframed animations to PNG frames, spline plots,
/// golden-image diffs.
#[derive(Debug, Parser)]
#[command(name = "flipbook", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Print the pose of every object and the camera at every frame, as CSV (or JSON).
    Poses(poses::Args),
    /// Render a scene to a directory of PNG frames.
    Render(render::Args),
    /// Plot curves (a plot file) or a scene's animation channels to a PNG.
    Plot(plot::Args),
    /// Turn a directory of frames into one .mp4, .webm, .gif or animated .png (or join
    /// videos with --concat).
    Encode(encode::Args),
    /// Compare two PNG files or two directories of frames; exit 1 when they differ.
    Diff(diff::Args),
    /// Render a scene or plot and compare it with golden images; exit 1 when they differ.
    Check(check::Args),
    /// Accept or reject the pending golden changes (NAME.new.png) a failing check left.
    Review(review::Args),
    /// Write one HTML page that plays a directory of frames (beside their goldens, with a
    /// channel plot).
    View(view::Args),
    /// Write the man page or a shell's completion script to standard output.
    Generate(generate::Args),
}

/// Runs the parsed command.
pub fn run(cli: Cli) -> Result<ExitCode, Error> {
    match cli.command {
        Command::Poses(a) => poses::run(a),
        Command::Render(a) => render::run(a),
        Command::Plot(a) => plot::run(a),
        Command::Encode(a) => encode::run(a),
        Command::Diff(a) => diff::run(a),
        Command::Check(a) => check::run(a),
        Command::Review(a) => review::run(a),
        Command::View(a) => view::run(a),
        Command::Generate(a) => generate::run(a),
    }
}

/// Prints the things a glTF file has that flipbook ignores, one line each, to stderr.
pub fn warn(scene: &flipbook::Scene) {
    for m in &scene.models {
        for w in &m.model.warnings {
            eprintln!("warning: {}: {w}", m.model.document.path.display());
        }
    }
}

/// Prints the renderer's warnings (what the glTF materials use that is not drawn).
pub fn warn_renderer(renderer: &flipbook::Renderer) {
    for w in renderer.warnings() {
        eprintln!("warning: {w}");
    }
}

/// `--png fast|best`, shared by `render` and `plot`.
pub fn parse_png(s: &str) -> Result<flipbook::PngLevel, String> {
    match s {
        "fast" => Ok(flipbook::PngLevel::Fast),
        "best" => Ok(flipbook::PngLevel::Best),
        _ => Err(format!("`{s}`: use fast or best")),
    }
}

/// `error: <message>: <cause>: <cause>…`: the `#[source]` chain, each error's own message
/// once (no message pastes its source's text).
pub fn format_error(err: &(dyn std::error::Error + 'static)) -> String {
    // A located error (`file:line:col: error: …`, see `SourceError`) already says "error".
    let top = err.to_string();
    let mut s = if top.contains(": error: ") {
        top
    } else {
        format!("error: {top}")
    };
    let mut cur = err.source();
    while let Some(cause) = cur {
        s.push_str(": ");
        s.push_str(&cause.to_string());
        cur = cause.source();
    }
    s
}

/// True when the error is a write to a closed pipe (`flipbook poses | head`): not a failure.
pub fn is_broken_pipe(err: &(dyn std::error::Error + 'static)) -> bool {
    let mut cur = Some(err);
    while let Some(e) = cur {
        if let Some(io) = e.downcast_ref::<std::io::Error>() {
            if io.kind() == std::io::ErrorKind::BrokenPipe {
                return true;
            }
        }
        cur = e.source();
    }
    false
}

#[cfg(test)]
mod tests {
    /// clap's own consistency checks of the whole command tree (conflicting names, bad
    /// defaults, …), which otherwise run only when an affected argument is used.
    #[test]
    fn the_command_tree_is_consistent() {
        use clap::CommandFactory;
        super::Cli::command().debug_assert();
    }
}
