//! Results for CI systems: JUnit XML (GitLab, Jenkins and the GitHub test-report actions
//! read it), a JSON file with every pair's metrics, and GitHub Actions workflow commands
//! (`::error file=…::`) plus a Markdown table for the job summary.
//!
//! `diff` and `check` turn their pairs into [`Case`]s; the writers only see cases.

mod cases;
mod github;
mod json;
mod junit;

use std::path::{Path, PathBuf};

pub use cases::merge_flip;
pub use github::{annotations, github_actions, step_summary, write_step_summary, SUMMARY_ENV};
pub use json::{to_json, write_json};
pub use junit::{junit_xml, write_junit};

use super::load::DiffError;
use crate::write_atomic;

/// One compared pair (a test case).
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// The pair's name (a frame file name, or `EXPECTED vs ACTUAL`).
    pub name: String,
    /// The reference file (the golden), which annotations point at.
    pub expected: Option<PathBuf>,
    /// The file checked against it.
    pub actual: Option<PathBuf>,
    /// Within every limit.
    pub passed: bool,
    /// One line: what differs (counts, the largest distance, the broken limits).
    pub message: String,
    /// Named numbers, e.g. `("different_pixels", 12.0)`, `("flip_mean", 0.01)`.
    pub metrics: Vec<(String, f64)>,
    /// Files to look at: `("diff", path)`, `("report", path)`, `("flip_map", path)`.
    pub files: Vec<(String, PathBuf)>,
}

/// All cases of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Suite {
    /// `flipbook diff` or `flipbook check SCENE`.
    pub name: String,
    /// Every pair, in the order compared.
    pub cases: Vec<Case>,
    /// Wall time of the run, seconds.
    pub seconds: f64,
}

impl Suite {
    #[must_use]
    /// How many cases failed.
    pub fn failures(&self) -> usize {
        self.cases.iter().filter(|c| !c.passed).count()
    }
}

/// Writes `text` to `path` through a temporary name (nothing half-written stays).
pub(crate) fn write_text(path: &Path, text: &str) -> Result<(), DiffError> {
    let err = |source| DiffError::Write {
        path: path.to_path_buf(),
        source,
    };
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        if !parent.is_dir() {
            return Err(err(std::io::Error::new(
                std::io::ErrorKind::NotFound,
                format!(
                    "the directory `{}` does not exist; create it first",
                    parent.display()
                ),
            )));
        }
    }
    write_atomic(path, |w| std::io::Write::write_all(w, text.as_bytes())).map_err(err)
}

/// Checks before any work that `path` can be written: its directory exists and is not
/// read-only, and it is not itself a directory.
pub fn check_writable(path: &Path, flag: &str) -> Result<(), DiffError> {
    let bad = |why: String| DiffError::Invalid(format!("{flag} `{}`: {why}", path.display()));
    if path.is_dir() {
        return Err(bad(
            "is a directory; give the name of the file to write".into()
        ));
    }
    let parent = match path.parent().filter(|p| !p.as_os_str().is_empty()) {
        Some(p) => p.to_path_buf(),
        None => PathBuf::from("."),
    };
    match std::fs::metadata(&parent) {
        Ok(m) if !m.is_dir() => Err(bad(format!("`{}` is not a directory", parent.display()))),
        Ok(m) if m.permissions().readonly() => Err(bad(format!(
            "the directory `{}` is not writable",
            parent.display()
        ))),
        Ok(_) => Ok(()),
        Err(_) => Err(bad(format!(
            "the directory `{}` does not exist; create it first",
            parent.display()
        ))),
    }
}
