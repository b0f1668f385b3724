//! `flipbook review`: list the pending golden changes (`NAME.new.png`) with their metrics,
//! and accept or reject them; or prune goldens that nothing produces any more.

use std::io::{BufRead, IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use flipbook::review::{patterns, pending, unreferenced};

/// Arguments of `flipbook review`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "On a terminal, without --accept or --reject, review asks for each \
change: [a]ccept, [r]eject, [s]kip, [q]uit. Elsewhere it needs one of the flags. \
Exit status: 0 done, 2 an error (nothing pending, no flag off a terminal, unreadable files)."
)]
pub struct Args {
    /// Only the goldens whose path (relative to --golden) matches one of these globs,
    /// e.g. 'scenes/robot-arm/*' or '**/frame_0000.png'.
    patterns: Vec<String>,
    /// The golden root.
    #[arg(long, value_name = "DIR", default_value = "golden")]
    golden: PathBuf,
    /// Take the proposals from DIR (e.g. a downloaded CI artifact of `check --out DIR`):
    /// DIR/REL.new.png proposes the golden GOLDEN/REL.png. Accepting copies them.
    #[arg(long, value_name = "DIR")]
    from: Option<PathBuf>,
    /// Accept every listed change: the new image becomes the golden.
    #[arg(long, conflicts_with = "reject")]
    accept: bool,
    /// Reject every listed change: the new image is deleted, the golden stays.
    #[arg(long)]
    reject: bool,
    /// List goldens that no scene or plot file under --scenes produces any more; with
    /// --yes, delete them.
    #[arg(long, conflicts_with_all = ["accept", "reject", "from"])]
    prune: bool,
    /// With --prune: delete the listed goldens.
    #[arg(long, requires = "prune")]
    yes: bool,
    /// With --prune: where the scene and plot files are.
    #[arg(long, value_name = "DIR", default_value = "scenes")]
    scenes: PathBuf,
}

pub fn run(args: Args) -> Result<ExitCode, super::Error> {
    let pats = patterns(&args.patterns)?;
    let mut out = std::io::stdout().lock();
    if args.prune {
        let stale = unreferenced(&args.golden, &args.scenes, &pats)?;
        if stale.is_empty() {
            let _ = writeln!(
                out,
                "nothing to prune: every golden has its scene or plot file"
            );
        }
        for p in &stale {
            if args.yes {
                std::fs::remove_file(p)
                    .map_err(|e| format!("cannot remove `{}`: {e}", p.display()))?;
                let _ = writeln!(out, "removed {}", p.display());
            } else {
                let _ = writeln!(out, "unreferenced {}", p.display());
            }
        }
        if !args.yes && !stale.is_empty() {
            let _ = writeln!(
                out,
                "{} unreferenced; run again with --yes to delete them",
                stale.len()
            );
        }
        return Ok(ExitCode::SUCCESS);
    }
    let list = pending(&args.golden, args.from.as_deref(), &pats)?;
    if list.is_empty() {
        return Err(format!(
            "nothing to review: no NAME.new.png under `{}`{} (a failing `flipbook check` writes them)",
            args.from.as_ref().unwrap_or(&args.golden).display(),
            if pats.is_empty() { "" } else { " matching the patterns" }
        )
        .into());
    }
    let interactive = !args.accept && !args.reject;
    if interactive && !(std::io::stdin().is_terminal() && std::io::stdout().is_terminal()) {
        for p in &list {
            let _ = writeln!(out, "pending {}: {}", p.rel, p.change()?.describe());
        }
        return Err(format!(
            "{} pending change{}: not on a terminal, so pass --accept or --reject (optionally with patterns)",
            list.len(),
            if list.len() == 1 { "" } else { "s" }
        )
        .into());
    }
    let from_artifact = args.from.is_some();
    let (mut accepted, mut rejected, mut skipped) = (0, 0, 0);
    let stdin = std::io::stdin();
    let mut lines = stdin.lock().lines();
    for p in &list {
        let change = p.change()?.describe();
        let choice = if args.accept {
            'a'
        } else if args.reject {
            'r'
        } else {
            let _ = write!(
                out,
                "{}: {change}\n  [a]ccept, [r]eject, [s]kip, [q]uit? ",
                p.rel
            );
            let _ = out.flush();
            match lines.next().transpose()?.as_deref().map(str::trim) {
                Some("a" | "A" | "accept") => 'a',
                Some("r" | "R" | "reject") => 'r',
                Some("q" | "Q" | "quit") | None => break,
                _ => 's',
            }
        };
        match choice {
            'a' => {
                p.accept(from_artifact)?;
                accepted += 1;
                let _ = writeln!(out, "accepted {}: {change}", p.rel);
            }
            'r' => {
                p.reject()?;
                rejected += 1;
                let _ = writeln!(out, "rejected {}: {change}", p.rel);
            }
            _ => skipped += 1,
        }
    }
    let _ = writeln!(
        out,
        "review: {accepted} accepted, {rejected} rejected, {skipped} skipped of {}",
        list.len()
    );
    Ok(ExitCode::SUCCESS)
}
