//! `flipbook diff --metric flip` as a library: two files or two directories (paired by
//! name), each pair's FLIP map and statistics, the error maps written as magma PNGs, and
//! the pass/fail verdict from limits on the mean or on percentiles.

use std::path::{Path, PathBuf};

use super::{flip_ldr, FlipStats, MAX_PPD};
use crate::diff::compare::SizeMismatch;
use crate::diff::load::DiffError;
use crate::diff::pairs::{list_pngs, DiffMode};
use crate::output::read_png;
use crate::{write_atomic, PngLevel};

/// Limits a pair's FLIP statistics must keep; with none, any error passes (the numbers are
/// only reported).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FlipLimits {
    /// The mean error must be at most this.
    pub max_mean: Option<f64>,
    /// `(p, x)`: the `p`-th percentile (`p ∈ [0, 100]`) must be at most `x`.
    pub max_percentiles: Vec<(f64, f64)>,
}

impl FlipLimits {
    /// Checks the ranges: limits in `[0, 1]`, percentiles in `[0, 100]`.
    pub fn validate(&self) -> Result<(), FlipLimitError> {
        if let Some(m) = self.max_mean {
            if !(0.0..=1.0).contains(&m) {
                return Err(FlipLimitError::Mean(m));
            }
        }
        for &(p, x) in &self.max_percentiles {
            if !(0.0..=100.0).contains(&p) || !(0.0..=1.0).contains(&x) {
                return Err(FlipLimitError::Percentile { p, limit: x });
            }
        }
        Ok(())
    }

    /// The limits `s` breaks, in words (empty when it passes).
    #[must_use]
    pub fn broken(&self, s: &FlipStats) -> Vec<String> {
        let mut out = Vec::new();
        if let Some(m) = self.max_mean {
            if s.mean > m {
                out.push(format!("mean {:.6} > {m}", s.mean));
            }
        }
        for &(p, x) in &self.max_percentiles {
            let v = s.percentile(p);
            if v > x {
                out.push(format!("p{p} {v:.6} > {x}"));
            }
        }
        out
    }
}

/// What to compare with FLIP.
#[derive(Debug, Clone)]
pub struct FlipJob {
    /// The reference: a PNG file or a directory of PNG frames.
    pub expected: PathBuf,
    /// The test images: the same kind as `expected`.
    pub actual: PathBuf,
    /// Pixels per degree of visual angle.
    pub ppd: f64,
    /// Limits on the statistics.
    pub limits: FlipLimits,
    /// The error map(s): a PNG file (two files) or a directory (two directories).
    pub map_out: Option<PathBuf>,
}

/// One pair's FLIP result.
#[derive(Debug, Clone, PartialEq)]
pub struct FlipPair {
    /// The frame's file name, or `EXPECTED vs ACTUAL`.
    pub name: String,
    /// The reference file, when it exists.
    pub expected: Option<PathBuf>,
    /// The test file, when it exists.
    pub actual: Option<PathBuf>,
    /// The statistics, when both exist and the sizes match.
    pub stats: Option<FlipStats>,
    /// The sizes, when they differ.
    pub size_mismatch: Option<SizeMismatch>,
    /// Within the limits (and both present, same size).
    pub passed: bool,
    /// The limits it broke (or "missing", "extra", "size differs").
    pub broken: Vec<String>,
    /// Where the magma error map was written.
    pub map_file: Option<PathBuf>,
}

impl FlipPair {
    /// `mean 0.010100, weighted median 0.61, p50 0, p99 0.60, max 0.98` and what broke.
    #[must_use]
    pub fn describe(&self) -> String {
        let mut s = match &self.stats {
            Some(st) => format!(
                "FLIP mean {:.9}, weighted median {:.6}, p50 {:.6}, p95 {:.6}, p99 {:.6}, max {:.6}, {} pixels with error",
                st.mean,
                st.weighted_median,
                st.percentile(50.0),
                st.percentile(95.0),
                st.percentile(99.0),
                st.max,
                st.nonzero
            ),
            None => String::new(),
        };
        if !self.broken.is_empty() {
            if !s.is_empty() {
                s.push_str("; ");
            }
            s.push_str(&self.broken.join(", "));
        }
        s
    }
}

/// Runs the job, calling `on_pair` for each pair in name order; returns every pair.
pub fn run_flip(
    job: &FlipJob,
    mode: DiffMode,
    mut on_pair: impl FnMut(&FlipPair),
) -> Result<Vec<FlipPair>, DiffError> {
    if !(job.ppd > 0.0 && job.ppd <= MAX_PPD) {
        return Err(DiffError::Ppd {
            ppd: job.ppd,
            max: MAX_PPD,
        });
    }
    job.limits.validate()?;
    let mut pairs = Vec::new();
    let mut emit = |p: FlipPair| {
        on_pair(&p);
        pairs.push(p);
    };
    match mode {
        DiffMode::Files => {
            let name = format!("{} vs {}", job.expected.display(), job.actual.display());
            emit(flip_pair(
                name,
                &job.expected,
                &job.actual,
                job,
                job.map_out.as_deref(),
            )?);
        }
        DiffMode::Dirs => {
            if let Some(out) = &job.map_out {
                std::fs::create_dir_all(out).map_err(|source| DiffError::Write {
                    path: out.clone(),
                    source,
                })?;
            }
            let a = list_pngs(&job.expected)?;
            let b = list_pngs(&job.actual)?;
            let mut names: Vec<&String> = a.iter().chain(b.iter()).collect();
            names.sort();
            names.dedup();
            for name in names {
                let (in_a, in_b) = (a.binary_search(name).is_ok(), b.binary_search(name).is_ok());
                let (pe, pa) = (job.expected.join(name), job.actual.join(name));
                if in_a && in_b {
                    let out = job.map_out.as_ref().map(|o| o.join(name));
                    emit(flip_pair(name.clone(), &pe, &pa, job, out.as_deref())?);
                } else {
                    emit(FlipPair {
                        name: name.clone(),
                        expected: in_a.then_some(pe),
                        actual: in_b.then_some(pa),
                        stats: None,
                        size_mismatch: None,
                        passed: false,
                        broken: vec![if in_a { "missing" } else { "extra" }.to_string()],
                        map_file: None,
                    });
                }
            }
        }
    }
    Ok(pairs)
}

fn flip_pair(
    name: String,
    expected: &Path,
    actual: &Path,
    job: &FlipJob,
    out: Option<&Path>,
) -> Result<FlipPair, DiffError> {
    let (a, b) = rayon::join(|| read_png(expected), || read_png(actual));
    let (a, b) = (a?.image, b?.image);
    let mut pair = FlipPair {
        name,
        expected: Some(expected.to_path_buf()),
        actual: Some(actual.to_path_buf()),
        stats: None,
        size_mismatch: None,
        passed: false,
        broken: Vec::new(),
        map_file: None,
    };
    match flip_ldr(&a, &b, job.ppd) {
        Err(m) => {
            pair.broken.push(format!(
                "size differs: expected {}×{}, actual {}×{}",
                m.expected.0, m.expected.1, m.actual.0, m.actual.1
            ));
            pair.size_mismatch = Some(m);
        }
        Ok(map) => {
            if let Some(out) = out {
                if let Some(parent) = out.parent().filter(|p| !p.as_os_str().is_empty()) {
                    std::fs::create_dir_all(parent).map_err(|source| DiffError::Write {
                        path: parent.to_path_buf(),
                        source,
                    })?;
                }
                let bytes =
                    map.magma()
                        .to_png(PngLevel::Fast)
                        .map_err(|source| DiffError::Write {
                            path: out.to_path_buf(),
                            source,
                        })?;
                write_atomic(out, |w| std::io::Write::write_all(w, &bytes)).map_err(|source| {
                    DiffError::Write {
                        path: out.to_path_buf(),
                        source,
                    }
                })?;
                pair.map_file = Some(out.to_path_buf());
            }
            let stats = map.stats();
            pair.broken = job.limits.broken(&stats);
            pair.passed = pair.broken.is_empty();
            pair.stats = Some(stats);
        }
    }
    Ok(pair)
}

/// A FLIP limit outside its range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FlipLimitError {
    /// A mean limit outside `[0, 1]`.
    #[error("FLIP mean limit {0} is outside [0, 1]: FLIP errors lie in [0, 1]")]
    Mean(f64),
    /// A percentile outside `[0, 100]` or its limit outside `[0, 1]`.
    #[error("FLIP percentile limit p{p} ≤ {limit}: give P in [0, 100] and a limit in [0, 1], e.g. 99=0.5")]
    Percentile {
        /// The percentile.
        p: f64,
        /// Its limit.
        limit: f64,
    },
}
