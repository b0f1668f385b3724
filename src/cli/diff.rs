//! `flipbook diff`: compare two PNG files or two directories of frames.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use flipbook::{
    merge_flip, pair_line, run_diff, run_flip, summary_line, Case, DiffJob, FlipJob, FlipLimits,
    Suite, Tolerance, DEFAULT_PPD,
};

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
    #[command(flatten)]
    flip: FlipArgs,
    #[command(flatten)]
    ci: CiArgs,
}

/// The CI reporter flags shared by `diff` and `check`.
#[derive(Debug, Clone, clap::Args)]
pub struct CiArgs {
    /// Write JUnit XML: one testcase per pair, a failure carrying the counts, the largest
    /// distance and the paths of the diff image and the report.
    #[arg(long, value_name = "FILE.xml")]
    junit: Option<PathBuf>,
    /// Write every pair with its metrics as JSON.
    #[arg(long, value_name = "FILE.json")]
    json: Option<PathBuf>,
}

impl CiArgs {
    /// Checks the output paths before any work.
    pub fn validate(&self) -> Result<(), super::Error> {
        if let Some(p) = &self.junit {
            flipbook::check_writable(p, "--junit")?;
        }
        if let Some(p) = &self.json {
            flipbook::check_writable(p, "--json")?;
        }
        Ok(())
    }

    /// Writes the files asked for and, under GitHub Actions, prints the annotations and
    /// appends the job summary.
    pub fn emit(&self, suite: &Suite, out: &mut dyn Write) -> Result<(), super::Error> {
        if let Some(p) = &self.junit {
            flipbook::write_junit(p, suite)?;
        }
        if let Some(p) = &self.json {
            flipbook::write_json(p, suite)?;
        }
        if flipbook::github_actions() {
            for line in flipbook::annotations(suite) {
                let _ = writeln!(out, "{line}");
            }
            flipbook::write_step_summary(suite)?;
        }
        Ok(())
    }
}

/// Which comparison runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Metric {
    /// pixelmatch's YIQ distance with antialiasing detection (and --max-delta).
    Pixelmatch,
    /// NVIDIA's FLIP (LDR): a perceptual error in [0, 1] per pixel.
    Flip,
}

/// The FLIP flags of `diff`.
#[derive(Debug, Clone, clap::Args)]
pub struct FlipArgs {
    /// The metrics to run, comma-separated: pixelmatch, flip, or both (a pair passes when
    /// every metric passes).
    #[arg(long, value_enum, value_delimiter = ',', default_value = "pixelmatch")]
    metric: Vec<Metric>,
    /// FLIP's viewing condition in pixels per degree (default: a 0.7 m wide 3840-pixel
    /// monitor seen from 0.7 m, 67.02).
    #[arg(long, value_name = "PPD", default_value_t = DEFAULT_PPD)]
    ppd: f64,
    /// Fail a pair whose mean FLIP error is above X (in [0, 1]).
    #[arg(long, value_name = "X")]
    max_flip_mean: Option<f64>,
    /// Fail a pair whose P-th percentile FLIP error is above X, e.g. 99=0.5 (repeatable).
    #[arg(long, value_name = "P=X", value_parser = parse_percentile)]
    max_flip_percentile: Vec<(f64, f64)>,
    /// Write the FLIP error map(s) in the magma colour map: a PNG file (two files) or a
    /// directory (two directories). With --metric flip alone, -o does the same.
    #[arg(long, value_name = "PATH")]
    flip_map: Option<PathBuf>,
}

fn parse_percentile(s: &str) -> Result<(f64, f64), String> {
    let bad = || format!("`{s}`: give PERCENTILE=LIMIT, e.g. 99=0.5");
    let (p, x) = s.split_once('=').ok_or_else(bad)?;
    let p: f64 = p
        .trim()
        .trim_start_matches('p')
        .parse()
        .map_err(|_| bad())?;
    let x: f64 = x.trim().parse().map_err(|_| bad())?;
    Ok((p, x))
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
    /// What translucent pixels are blended on before comparing: pixelmatch 7's
    /// checkerboard (a transparent image differs from an opaque white one), or white.
    #[arg(long, value_enum, default_value = "checkerboard")]
    blend: BlendArg,
    /// Let up to N pixels differ per image.
    #[arg(long, value_name = "N")]
    max_diff_pixels: Option<u64>,
    /// Let up to this fraction of the pixels differ per image (0.01 = 1 %). With
    /// --max-diff-pixels too, the stricter limit applies.
    #[arg(long, value_name = "R", allow_negative_numbers = true)]
    max_diff_ratio: Option<f64>,
}

/// `--blend`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum BlendArg {
    Checkerboard,
    White,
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
            blend: match self.blend {
                BlendArg::Checkerboard => flipbook::Blend::Checkerboard,
                BlendArg::White => flipbook::Blend::White,
            },
        };
        t.validate()?;
        Ok(t)
    }
}

pub fn run(args: Args) -> Result<ExitCode, super::Error> {
    let metrics = &args.flip.metric;
    let pixelmatch = metrics.contains(&Metric::Pixelmatch);
    let flip = metrics.contains(&Metric::Flip);
    if !pixelmatch && args.report.is_some() {
        return Err(
            "--report shows the pixelmatch comparison: use --metric pixelmatch,flip \
                    (the FLIP results go to --json, --junit and --flip-map)"
                .into(),
        );
    }
    let flip_map = match (&args.flip.flip_map, pixelmatch) {
        (Some(m), _) => Some(m.clone()),
        (None, false) => args.out.clone(),
        (None, true) => None,
    };
    let job = DiffJob {
        expected: args.expected.clone(),
        actual: args.actual.clone(),
        tolerance: args.tolerance.tolerance(None)?,
        out: if pixelmatch { args.out.clone() } else { None },
        report: if pixelmatch {
            args.report.clone()
        } else {
            None
        },
    };
    let limits = FlipLimits {
        max_mean: args.flip.max_flip_mean,
        max_percentiles: args.flip.max_flip_percentile.clone(),
    };
    // Everything is checked before any comparison runs.
    let mode = DiffJob {
        out: flip_map.clone().or(job.out.clone()),
        ..job.clone()
    }
    .validate()?;
    limits.validate()?;
    args.ci.validate()?;
    let started = std::time::Instant::now();
    let mut stdout = std::io::stdout().lock();
    let mut passed = true;
    let mut cases: Vec<Case> = Vec::new();
    if pixelmatch {
        let summary = run_diff(&job, |pair| {
            let mut case = Case::from(pair);
            if let (Some(r), false) = (&job.report, pair.passed) {
                case.files.push(("report".to_string(), r.clone()));
            }
            cases.push(case);
            if !(args.quiet && pair.passed) {
                // A closed pipe must not stop the comparison: the exit status still counts.
                let _ = writeln!(stdout, "{}", pair_line(pair));
            }
        })?;
        let _ = writeln!(stdout, "{}", summary_line(&summary));
        passed &= summary.passed();
    }
    if flip {
        let fj = FlipJob {
            expected: args.expected.clone(),
            actual: args.actual.clone(),
            ppd: args.flip.ppd,
            limits,
            map_out: flip_map,
        };
        let pairs = run_flip(&fj, mode, |p| {
            if !(args.quiet && p.passed) {
                let tag = if p.passed { "ok  " } else { "FAIL" };
                let _ = writeln!(stdout, "{tag} {}: {}", p.name, p.describe());
            }
        })?;
        merge_flip(&mut cases, &pairs);
        let failed = pairs.iter().filter(|p| !p.passed).count();
        let _ = writeln!(
            stdout,
            "FLIP total: {} pair{}, {} pass, {failed} fail",
            pairs.len(),
            if pairs.len() == 1 { "" } else { "s" },
            pairs.len() - failed
        );
        passed &= failed == 0;
    }
    let suite = Suite {
        name: "flipbook diff".to_string(),
        cases,
        seconds: started.elapsed().as_secs_f64(),
    };
    args.ci.emit(&suite, &mut stdout)?;
    Ok(if passed {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
