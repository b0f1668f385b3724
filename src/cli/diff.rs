//! `flipbook diff`: compare two PNG files or two directories of frames.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use flipbook::{pair_line, run_diff, summary_line, DiffJob, Tolerance};

/// Arguments of `flipbook diff`.
#[derive(Debug, clap::Args)]
#[command(after_help = "Exit status: 0 all pairs match, 1 something differs \
(pixels over the limits, a size mismatch, a missing or extra frame), 2 an error.")]
pub struct Args {
    /// The reference: a PNG file, or a directory of PNG frames.
    expected: PathBuf,
    /// The images checked against it: a PNG file, or a directory (the same kind as EXPECTED).
    actual: PathBuf,
    #[command(flatten)]
    tolerance: ToleranceArgs,
    /// Write diff images: a PNG file when comparing two files, a directory (one image per
    /// differing frame, same name) when comparing two directories. Differing pixels are
    /// red, antialiasing-only ones yellow, over a faded grey copy of EXPECTED.
    #[arg(short = 'o', long = "output", value_name = "PATH")]
    out: Option<PathBuf>,
    /// Write a self-contained HTML report (images embedded) showing expected, actual and
    /// diff side by side for every failing pair.
    #[arg(long, value_name = "FILE.html")]
    report: Option<PathBuf>,
    /// Print only the failing pairs and the total.
    #[arg(short, long)]
    quiet: bool,
}

/// The tolerance flags shared by `diff` and `check`.
#[derive(Debug, Clone, clap::Args)]
pub struct ToleranceArgs {
    /// Per-pixel matching threshold in [0, 1] (YIQ distance, as pixelmatch): 0 flags any
    /// change.
    #[arg(
        long,
        default_value_t = 0.1,
        value_name = "T",
        allow_negative_numbers = true
    )]
    threshold: f64,
    /// Count antialiasing-only differences (an edge moved by a fraction of a pixel) as
    /// differences; by default they are detected and ignored.
    #[arg(long, visible_alias = "include-aa")]
    count_aa: bool,
    /// A tolerance in levels: a pixel also differs when any channel differs by more than N
    /// (0–255), whatever its YIQ distance; the antialiasing test then excuses only edge
    /// pixels. `off` turns it off. Default: off for `diff`, 1 for `check` (flipbook's
    /// renders are deterministic).
    #[arg(long, value_name = "N|off", value_parser = parse_levels)]
    max_delta: Option<Levels>,
    /// Let up to N pixels differ per image.
    #[arg(long, value_name = "N")]
    max_diff_pixels: Option<u64>,
    /// Let up to this fraction of the pixels differ per image (0.01 = 1 %). With
    /// --max-diff-pixels too, the stricter limit applies.
    #[arg(long, value_name = "R", allow_negative_numbers = true)]
    max_diff_ratio: Option<f64>,
}

/// `--max-delta N` or `--max-delta off`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Levels {
    Off,
    Max(u8),
}

fn parse_levels(s: &str) -> Result<Levels, String> {
    if s.eq_ignore_ascii_case("off") {
        return Ok(Levels::Off);
    }
    s.parse::<u8>()
        .map(Levels::Max)
        .map_err(|_| format!("`{s}`: give a number of levels from 0 to 255, or off"))
}

impl ToleranceArgs {
    /// The checked tolerance; `default_delta` applies when `--max-delta` is not given.
    pub fn tolerance(&self, default_delta: Option<u8>) -> Result<Tolerance, super::Error> {
        let t = Tolerance {
            threshold: self.threshold,
            count_aa: self.count_aa,
            max_diff_pixels: self.max_diff_pixels,
            max_diff_ratio: self.max_diff_ratio,
            max_delta: match self.max_delta {
                None => default_delta,
                Some(Levels::Off) => None,
                Some(Levels::Max(n)) => Some(n),
            },
        };
        t.validate()?;
        Ok(t)
    }
}

pub fn run(args: Args) -> Result<ExitCode, super::Error> {
    let job = DiffJob {
        expected: args.expected,
        actual: args.actual,
        tolerance: args.tolerance.tolerance(None)?,
        out: args.out,
        report: args.report,
    };
    let mut stdout = std::io::stdout().lock();
    let summary = run_diff(&job, |pair| {
        if !(args.quiet && pair.passed) {
            // A closed pipe must not stop the comparison: the exit status still counts.
            let _ = writeln!(stdout, "{}", pair_line(pair));
        }
    })?;
    let _ = writeln!(stdout, "{}", summary_line(&summary));
    Ok(if summary.passed() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
