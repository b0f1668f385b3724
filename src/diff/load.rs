//! The errors of the diff layer (reading PNG files is `output`'s, see [`crate::read_png`]).

use std::io;
use std::path::PathBuf;

/// Why a comparison could not be made (exit status 2). Every message names the path.
#[derive(Debug, thiserror::Error)]
pub enum DiffError {
    #[error("`{}` does not exist: give the path of a PNG file or a directory of PNG frames", .path.display())]
    /// The path does not exist.
    Missing {
        /// The path as given.
        path: PathBuf,
    },
    #[error("cannot read `{}`", .path.display())]
    /// The file exists but cannot be read.
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: io::Error,
    },
    #[error("`{}` is a directory but `{}` is a file: give two PNG files or two directories", .dir.display(), .file.display())]
    /// One path is a directory and the other a file.
    KindMismatch {
        /// The directory.
        dir: PathBuf,
        /// The file.
        file: PathBuf,
    },
    #[error("cannot write `{}`", .path.display())]
    /// A diff image or report cannot be written.
    Write {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: io::Error,
    },
    /// A PNG that cannot be read.
    #[error(transparent)]
    Png(#[from] crate::output::PngError),
    /// The comparison's tolerance is out of range.
    #[error(transparent)]
    Tolerance(#[from] super::compare::ToleranceError),
    /// `-o` names a directory where a file is written (two files compared).
    #[error("-o `{}` is a directory: when comparing two files, -o names the diff PNG to write", .0.display())]
    OutIsDir(PathBuf),
    /// `-o` names a file where a directory is written (two directories compared).
    #[error("-o `{}` is a file: when comparing two directories, -o names a directory for the diff images", .0.display())]
    OutIsFile(PathBuf),
    /// A FLIP limit outside its range.
    #[error(transparent)]
    FlipLimit(#[from] super::flip::FlipLimitError),
    /// `--ppd` outside `(0, max]`.
    #[error("--ppd {ppd} is outside (0, {max}]: 67.02 is a 0.7 m wide 4K monitor seen from 0.7 m")]
    Ppd {
        /// The value given.
        ppd: f64,
        /// The largest allowed.
        max: f64,
    },
    /// A report file (`--junit`, `--json`, …) that cannot be written, found before any work.
    #[error("{flag} `{}`: {problem}", .path.display())]
    Unwritable {
        /// The option that names it.
        flag: String,
        /// The file.
        path: PathBuf,
        /// Why it cannot be written.
        problem: Unwritable,
    },
    /// A `golden.toml` mask whose size is not the golden's.
    #[error("mask `{}` is {width}×{height} but the golden is {golden_width}×{golden_height}: make the mask the golden's size", .mask.display())]
    MaskSize {
        /// The mask file.
        mask: PathBuf,
        /// Its width.
        width: u32,
        /// Its height.
        height: u32,
        /// The golden's width.
        golden_width: u32,
        /// The golden's height.
        golden_height: u32,
    },
    /// A glob pattern that does not parse.
    #[error("pattern `{pattern}` is not a glob; use e.g. scenes/*/frame_0000.png")]
    Pattern {
        /// The pattern as given.
        pattern: String,
        /// What the glob parser says.
        #[source]
        source: glob::PatternError,
    },
    /// A malformed `golden.toml`, located by file, line and column.
    #[error("{0}")]
    Settings(Box<crate::SourceError>),
    /// `--report` names a directory.
    #[error("--report `{}` is a directory: give the name of the HTML file to write", .0.display())]
    ReportIsDir(PathBuf),
}

/// Why an output file cannot be written.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum Unwritable {
    /// The path is a directory.
    #[error("is a directory; give the name of the file to write")]
    IsDirectory,
    /// Its parent is not a directory.
    #[error("`{}` is not a directory", .0.display())]
    ParentNotDirectory(PathBuf),
    /// Its directory is read-only.
    #[error("the directory `{}` is not writable", .0.display())]
    ParentReadOnly(PathBuf),
    /// Its directory does not exist.
    #[error("the directory `{}` does not exist; create it first", .0.display())]
    ParentMissing(PathBuf),
}
