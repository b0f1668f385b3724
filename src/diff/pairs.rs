//! `flipbook diff` as a library: two files or two directories of frames, paired by name,
//! compared, with diff images and an HTML report written on the way.
//!
//! Pairs are handled one after another (each one in parallel inside), and the report is
//! streamed, so memory does not grow with the number of frames.

use rayon::prelude::*;
use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

use super::compare::{compare_images, Tolerance};
use super::load::DiffError;
use super::report;
use super::result::{DiffSummary, PairOutcome, PairResult};
use crate::output::{read_png, LoadedPng};
use crate::{write_atomic, Image, PngLevel};

/// What to compare and where the results go.
#[derive(Debug, Clone)]
pub struct DiffJob {
    /// The reference: a PNG file or a directory of PNG frames.
    pub expected: PathBuf,
    /// What is checked against it: the same kind as `expected`.
    pub actual: PathBuf,
    /// When a pair matches.
    pub tolerance: Tolerance,
    /// Diff image(s): a PNG file when comparing two files, a directory when comparing two
    /// directories (one `<frame name>` per differing pair). None: no diff image.
    pub out: Option<PathBuf>,
    /// A self-contained HTML report (images embedded as `data:` URIs).
    pub report: Option<PathBuf>,
}

/// Two files or two directories.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DiffMode {
    /// Two PNG files.
    Files,
    /// Two directories of PNG frames, paired by file name.
    Dirs,
}

impl DiffJob {
    /// Checks the paths and the tolerance before any work: both exist, are of one kind, and
    /// `out` fits the mode.
    pub fn validate(&self) -> Result<DiffMode, DiffError> {
        self.tolerance.validate()?;
        let kind = |p: &Path| -> Result<bool, DiffError> {
            match fs::metadata(p) {
                Ok(m) => Ok(m.is_dir()),
                Err(e) if e.kind() == io::ErrorKind::NotFound => Err(DiffError::Missing {
                    path: p.to_path_buf(),
                }),
                Err(source) => Err(DiffError::Read {
                    path: p.to_path_buf(),
                    source,
                }),
            }
        };
        let mode = match (kind(&self.expected)?, kind(&self.actual)?) {
            (false, false) => DiffMode::Files,
            (true, true) => DiffMode::Dirs,
            (true, false) => {
                return Err(DiffError::KindMismatch {
                    dir: self.expected.clone(),
                    file: self.actual.clone(),
                })
            }
            (false, true) => {
                return Err(DiffError::KindMismatch {
                    dir: self.actual.clone(),
                    file: self.expected.clone(),
                })
            }
        };
        if let Some(out) = &self.out {
            let is_dir = out.is_dir();
            match mode {
                DiffMode::Files if is_dir => return Err(DiffError::OutIsDir(out.clone())),
                DiffMode::Dirs if out.exists() && !is_dir => {
                    return Err(DiffError::OutIsFile(out.clone()))
                }
                _ => {}
            }
        }
        if let Some(r) = &self.report {
            if r.is_dir() {
                return Err(DiffError::ReportIsDir(r.clone()));
            }
        }
        Ok(mode)
    }
}

/// Runs the job: calls `on_pair` for each pair in name order, writes the diff images and
/// the report, and returns the totals. Errors (unreadable or non-PNG input, unwritable
/// output) stop the run; the report is then not written at all.
pub fn run_diff(
    job: &DiffJob,
    mut on_pair: impl FnMut(&PairResult),
) -> Result<DiffSummary, DiffError> {
    let mode = job.validate()?;
    let mut summary = DiffSummary::default();
    let Some(report_path) = &job.report else {
        drive(job, mode, &mut summary, &mut on_pair, None)?;
        return Ok(summary);
    };
    if let Some(parent) = report_path.parent().filter(|p| !p.as_os_str().is_empty()) {
        fs::create_dir_all(parent).map_err(|source| DiffError::Write {
            path: parent.to_path_buf(),
            source,
        })?;
    }
    let mut failure = None;
    let written = write_atomic(report_path, |w| {
        report::header(
            w,
            &format!(
                "flipbook diff: {} vs {}",
                job.expected.display(),
                job.actual.display()
            ),
        )?;
        match drive(job, mode, &mut summary, &mut on_pair, Some(w)) {
            Ok(()) => report::footer(w, &summary, &job.tolerance),
            Err(e) => {
                failure = Some(e);
                Err(io::Error::other("comparison failed"))
            }
        }
    });
    if let Some(e) = failure {
        return Err(e);
    }
    written.map_err(|source| DiffError::Write {
        path: report_path.clone(),
        source,
    })?;
    Ok(summary)
}

fn drive(
    job: &DiffJob,
    mode: DiffMode,
    summary: &mut DiffSummary,
    on_pair: &mut dyn FnMut(&PairResult),
    mut report: Option<&mut dyn Write>,
) -> Result<(), DiffError> {
    let report_path = job.report.clone().unwrap_or_default();
    let report_err = |source| DiffError::Write {
        path: report_path.clone(),
        source,
    };
    let want_image = job.out.is_some() || job.report.is_some();
    match mode {
        DiffMode::Files => {
            let name = format!("{} vs {}", job.expected.display(), job.actual.display());
            if let Some(out) = &job.out {
                create_parent(out)?;
            }
            let (result, files) = diff_pair(
                name,
                &job.expected,
                &job.actual,
                &job.tolerance,
                want_image,
                job.out.as_deref(),
            )?;
            summary.add(&result);
            on_pair(&result);
            if let (Some(w), false) = (report.as_deref_mut(), result.passed) {
                report::pair_section(w, &result, &files).map_err(report_err)?;
            }
        }
        DiffMode::Dirs => {
            if let Some(out) = &job.out {
                fs::create_dir_all(out).map_err(|source| DiffError::Write {
                    path: out.clone(),
                    source,
                })?;
            }
            let a = list_pngs(&job.expected)?;
            let b = list_pngs(&job.actual)?;
            let mut names: Vec<&String> = a.iter().chain(b.iter()).collect();
            names.sort();
            names.dedup();
            // Pairs are read and compared in parallel, a chunk of names at a time (so that
            // only a chunk's files are held for the report), and reported in name order.
            // An error stops the run at the first failing name; pairs after it in the same
            // chunk may already have written their diff images.
            let with_report = report.is_some();
            let chunk = 2 * rayon::current_num_threads().max(1);
            for names in names.chunks(chunk) {
                let done: Vec<_> = names
                    .par_iter()
                    .map(|name| dir_pair(job, name, &a, &b, want_image, with_report))
                    .collect();
                for pair in done {
                    let (result, files) = pair?;
                    summary.add(&result);
                    on_pair(&result);
                    if let (Some(w), false) = (report.as_deref_mut(), result.passed) {
                        report::pair_section(w, &result, &files).map_err(report_err)?;
                    }
                }
            }
        }
    }
    Ok(())
}

/// One name of a directory pair: compared when both sides have it, else missing or extra.
fn dir_pair(
    job: &DiffJob,
    name: &str,
    a: &[String],
    b: &[String],
    want_image: bool,
    with_report: bool,
) -> Result<(PairResult, report::Files), DiffError> {
    let name = name.to_string();
    let (in_a, in_b) = (
        a.binary_search(&name).is_ok(),
        b.binary_search(&name).is_ok(),
    );
    let pe = job.expected.join(&name);
    let pa = job.actual.join(&name);
    let pair = if in_a && in_b {
        let out = job.out.as_ref().map(|o| o.join(&name));
        diff_pair(
            name.clone(),
            &pe,
            &pa,
            &job.tolerance,
            want_image,
            out.as_deref(),
        )?
    } else {
        let (path, outcome) = if in_a {
            (&pe, PairOutcome::Missing)
        } else {
            (&pa, PairOutcome::Extra)
        };
        // Read it anyway: a corrupt lone file is still an error, and the report shows it.
        let png = with_report.then(|| read_png(path)).transpose()?;
        let result = PairResult {
            name: name.clone(),
            expected: in_a.then(|| pe.clone()),
            actual: in_b.then(|| pa.clone()),
            outcome,
            passed: false,
            allowed: 0,
            diff_image: None,
        };
        let bytes = png.map(|p| p.bytes);
        let files = if in_a {
            report::Files {
                expected: bytes,
                ..Default::default()
            }
        } else {
            report::Files {
                actual: bytes,
                ..Default::default()
            }
        };
        (result, files)
    };
    Ok(pair)
}

/// Reads, compares and (when asked and the pair has a pixel over the threshold) writes the
/// diff image of one pair.
fn diff_pair(
    name: String,
    expected: &Path,
    actual: &Path,
    tol: &Tolerance,
    want_image: bool,
    out: Option<&Path>,
) -> Result<(PairResult, report::Files), DiffError> {
    let (a, b) = rayon::join(|| read_png(expected), || read_png(actual));
    let (a, b): (LoadedPng, LoadedPng) = (a?, b?);
    let mut result = PairResult {
        name,
        expected: Some(expected.to_path_buf()),
        actual: Some(actual.to_path_buf()),
        outcome: PairOutcome::Missing,
        passed: false,
        allowed: 0,
        diff_image: None,
    };
    let mut diff_png = None;
    match compare_images(&a.image, &b.image, tol, want_image) {
        Err(mismatch) => result.outcome = PairOutcome::SizeMismatch(mismatch),
        Ok((diff, image)) => {
            result.allowed = tol.allowed_pixels(diff.total());
            result.passed = tol.accepts(&diff);
            if let (Some(image), true) = (image, diff.any_over_threshold()) {
                let bytes = encode(&image);
                if let Some(out) = out {
                    write_atomic(out, |w| w.write_all(&bytes)).map_err(|source| {
                        DiffError::Write {
                            path: out.to_path_buf(),
                            source,
                        }
                    })?;
                    result.diff_image = Some(out.to_path_buf());
                }
                diff_png = Some(bytes);
            }
            result.outcome = PairOutcome::Compared(diff);
        }
    }
    let files = report::Files {
        expected: Some(a.bytes),
        actual: Some(b.bytes),
        diff: diff_png,
    };
    Ok((result, files))
}

/// The diff image as PNG bytes (fast compression: it is looked at once).
pub(crate) fn encode(image: &Image) -> Vec<u8> {
    image
        .to_png(PngLevel::Fast)
        .expect("encoding an in-memory image of the right size cannot fail")
}

fn create_parent(path: &Path) -> Result<(), DiffError> {
    match path.parent().filter(|p| !p.as_os_str().is_empty()) {
        Some(parent) => fs::create_dir_all(parent).map_err(|source| DiffError::Write {
            path: parent.to_path_buf(),
            source,
        }),
        None => Ok(()),
    }
}

/// The `*.png` file names directly in `dir` (not hidden, case-insensitive extension),
/// sorted; the failure artifacts `*.new.png` and `*.diff.png` that golden checks leave
/// beside a golden are not frames and are skipped.
pub(crate) fn list_pngs(dir: &Path) -> Result<Vec<String>, DiffError> {
    let err = |source| DiffError::Read {
        path: dir.to_path_buf(),
        source,
    };
    let mut names = Vec::new();
    for entry in fs::read_dir(dir).map_err(err)? {
        let entry = entry.map_err(err)?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let lower = name.to_ascii_lowercase();
        if name.starts_with('.')
            || !lower.ends_with(".png")
            || lower.ends_with(".new.png")
            || lower.ends_with(".diff.png")
        {
            continue;
        }
        if entry.path().is_file() {
            names.push(name);
        }
    }
    names.sort();
    Ok(names)
}
