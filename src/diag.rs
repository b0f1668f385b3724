//! Source locations for error messages: every refusal of an input file names the file, the
//! line and the column of the offending value, shows the line with a caret, and says what to do.

use std::fmt;
use std::path::{Path, PathBuf};

/// The validation context of every text loader (scenes and plot files): the file as the user
/// named it and its whole text, so that each refusal names `file:line:column`, shows the line
/// with a caret, and says what to do. Loaders add their own checks as `impl Context` blocks
/// beside the data they validate.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Context<'a> {
    /// The file, as the user named it (relative paths inside it are anchored here).
    pub(crate) file: &'a Path,
    /// Its whole text.
    pub(crate) src: &'a str,
}

impl Context<'_> {
    /// An error at byte range `span` of the text.
    pub(crate) fn at(&self, span: std::ops::Range<usize>, msg: impl Into<String>) -> SourceError {
        SourceError::at(self.file, self.src, span, msg)
    }

    /// An error at `span` with its "what to do" line.
    pub(crate) fn err(
        &self,
        span: std::ops::Range<usize>,
        msg: impl Into<String>,
        help: impl Into<String>,
    ) -> SourceError {
        self.at(span, msg).with_help(help)
    }

    /// The number, when it is finite (NaN and ±∞ are refused at their place).
    pub(crate) fn finite(&self, v: &toml::Spanned<f64>, what: &str) -> Result<f64, SourceError> {
        let x = *v.get_ref();
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self.err(
                v.span(),
                format!("{what} must be a finite number, not {x}"),
                "write a finite number (nan and inf are not allowed here)",
            ))
        }
    }
}

/// An error located in a text file (a scene or a plot file).
///
/// Displayed as
///
/// ```text
/// scenes/arm.toml:12:7: error: key times must increase: key 2 has t = 1.0 after t = 1.5
///    |
/// 12 |   { t = 1.0, translation = [0, 0, 0] },
///    |       ^^^
///    = help: sort the keys by time, or remove the duplicate
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SourceError {
    /// The file, as the user named it.
    pub file: PathBuf,
    /// 1-based line.
    pub line: usize,
    /// 1-based column, in characters.
    pub column: usize,
    /// What is wrong.
    pub message: String,
    /// What is allowed, or how to fix it.
    pub help: Option<String>,
    /// The text of the offending line and the span's length on it (for the caret).
    pub snippet: Option<(String, usize)>,
}

impl SourceError {
    /// An error at byte range `span` of `source` (the file's whole text).
    pub fn at(
        file: &Path,
        source: &str,
        span: std::ops::Range<usize>,
        message: impl Into<String>,
    ) -> Self {
        let start = span.start.min(source.len());
        let (line, column) = line_col(source, start);
        let line_start = source[..start].rfind('\n').map_or(0, |i| i + 1);
        let line_end = source[start..]
            .find('\n')
            .map_or(source.len(), |i| start + i);
        let text = source[line_start..line_end]
            .trim_end_matches('\r')
            .to_string();
        let end = span.end.clamp(start, line_end);
        let width = source[start..end].chars().count().max(1);
        SourceError {
            file: file.to_path_buf(),
            line,
            column,
            message: message.into(),
            help: None,
            snippet: Some((text, width)),
        }
    }

    /// An error about a whole file, with no position inside it (reported as line 1, column 1).
    pub fn whole_file(file: &Path, message: impl Into<String>) -> Self {
        SourceError {
            file: file.to_path_buf(),
            line: 1,
            column: 1,
            message: message.into(),
            help: None,
            snippet: None,
        }
    }

    /// Adds the "what to do" line.
    #[must_use]
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }
}

/// 1-based line and column (in characters) of byte offset `offset` in `source`.
#[must_use]
pub fn line_col(source: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(source.len());
    let mut offset = offset;
    while !source.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &source[..offset];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before[line_start..].chars().count() + 1;
    (line, column)
}

impl fmt::Display for SourceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}:{}: error: {}",
            self.file.display(),
            self.line,
            self.column,
            self.message
        )?;
        if let Some((text, width)) = &self.snippet {
            let num = self.line.to_string();
            let pad = " ".repeat(num.len());
            let caret_pad = " ".repeat(self.column.saturating_sub(1));
            write!(
                f,
                "\n{pad} |\n{num} | {text}\n{pad} | {caret_pad}{}",
                "^".repeat(*width)
            )?;
        }
        if let Some(help) = &self.help {
            write!(f, "\n  = help: {help}")?;
        }
        Ok(())
    }
}

impl std::error::Error for SourceError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_col_counts_from_one() {
        let src = "a = 1\nbb = [1, 2]\n";
        assert_eq!(line_col(src, 0), (1, 1));
        assert_eq!(line_col(src, 6), (2, 1));
        assert_eq!(line_col(src, 11), (2, 6));
    }

    #[test]
    fn display_names_file_line_column_and_caret() {
        let src = "x = 1\ny = nan\n";
        let e = SourceError::at(Path::new("s.toml"), src, 10..13, "not finite")
            .with_help("use a finite number");
        let s = e.to_string();
        assert!(s.starts_with("s.toml:2:5: error: not finite"), "{s}");
        assert!(s.contains("2 | y = nan"), "{s}");
        assert!(s.contains("  |     ^^^"), "{s}");
        assert!(s.ends_with("= help: use a finite number"), "{s}");
    }
}
