//! The `.bpt` text format for Bezier patches.
//!
//! ```text
//! 2                 the number of patches
//! 3 3               patch 1: its degrees m n
//! 0.0 0.0 0.0       then (m+1)(n+1) points x y z: m+1 rows of n+1 points (P_ij, i = row)
//! …
//! 1 1               patch 2 …
//! ```
//!
//! Numbers are separated by any whitespace (the line breaks are customary, not required);
//! `#` starts a comment that runs to the end of the line.

use std::path::Path;

use glam::DVec3;

use crate::diag::SourceError;
use crate::spline::{BezierPatch, MAX_PATCH_DEGREE};

/// At most this many patches in one file or inline table.
pub const MAX_PATCHES: usize = 100_000;

/// A whitespace-separated token and its byte range in the text.
struct Tokens<'a> {
    src: &'a str,
    pos: usize,
}

impl<'a> Tokens<'a> {
    fn next(&mut self) -> Option<(&'a str, std::ops::Range<usize>)> {
        let bytes = self.src.as_bytes();
        loop {
            while self.pos < bytes.len() && bytes[self.pos].is_ascii_whitespace() {
                self.pos += 1;
            }
            if self.pos < bytes.len() && bytes[self.pos] == b'#' {
                while self.pos < bytes.len() && bytes[self.pos] != b'\n' {
                    self.pos += 1;
                }
                continue;
            }
            break;
        }
        if self.pos >= bytes.len() {
            return None;
        }
        let start = self.pos;
        while self.pos < bytes.len() && !bytes[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
        Some((&self.src[start..self.pos], start..self.pos))
    }
}

/// Parses `.bpt` text; `file` names it in errors, which give the line and column of the
/// offending token (or of the end of the file, for a truncated one) and say what is expected.
pub fn parse_bpt(src: &str, file: &Path) -> Result<Vec<BezierPatch>, SourceError> {
    let mut t = Tokens { src, pos: 0 };
    let end = src.len()..src.len();
    let err = |span: std::ops::Range<usize>, msg: String, help: &str| {
        SourceError::at(file, src, span, msg).with_help(help)
    };
    let truncated = |what: String| {
        err(
            end.clone(),
            format!("the file ends early: expected {what}"),
            "a .bpt file is the patch count, then per patch \"m n\" and (m+1)(n+1) points \"x y z\"",
        )
    };
    let int = |t: &mut Tokens, what: &str, lo: usize, hi: usize| {
        let (s, span) = t.next().ok_or_else(|| truncated(what.to_string()))?;
        match s.parse::<usize>() {
            Ok(v) if (lo..=hi).contains(&v) => Ok(v),
            _ => Err(err(
                span,
                format!("`{s}` is not a valid {what}"),
                &format!("{what} is a whole number from {lo} to {hi}"),
            )),
        }
    };
    let count = int(&mut t, "patch count", 1, MAX_PATCHES)?;
    let mut patches = Vec::with_capacity(count.min(1024));
    for p in 0..count {
        let m = int(
            &mut t,
            &format!("degree m of patch {}", p + 1),
            1,
            MAX_PATCH_DEGREE,
        )?;
        let n = int(
            &mut t,
            &format!("degree n of patch {}", p + 1),
            1,
            MAX_PATCH_DEGREE,
        )?;
        let mut points = Vec::with_capacity((m + 1) * (n + 1));
        for k in 0..(m + 1) * (n + 1) {
            let mut c = [0.0; 3];
            for (axis, slot) in c.iter_mut().enumerate() {
                let what = format!(
                    "coordinate {} of point {} of patch {}",
                    ["x", "y", "z"][axis],
                    k + 1,
                    p + 1
                );
                let (s, span) = t.next().ok_or_else(|| truncated(what.clone()))?;
                *slot = match s.parse::<f64>() {
                    Ok(v) if v.is_finite() && v.abs() <= 1e12 => v,
                    _ => {
                        return Err(err(
                            span,
                            format!("`{s}` is not a number ({what})"),
                            "coordinates are finite decimal numbers such as 1.5 or -2e-3, at most 1e12 in size",
                        ))
                    }
                };
            }
            points.push(DVec3::from_array(c));
        }
        patches.push(BezierPatch::new(m, n, points).expect("degrees and count checked"));
    }
    if let Some((s, span)) = t.next() {
        return Err(err(
            span,
            format!("unexpected `{s}` after the last of {count} patches"),
            "the patch count at the top of the file must match the patches that follow",
        ));
    }
    Ok(patches)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bpt(n: usize) -> String {
        let mut s = format!("{n}\n");
        for p in 0..n {
            s.push_str("1 2\n");
            for k in 0..6 {
                s.push_str(&format!("{} {} {}\n", k, p, k as f64 * 0.5));
            }
        }
        s
    }

    #[test]
    fn reads_points_in_row_order() {
        let p = parse_bpt(&bpt(2), Path::new("a.bpt")).unwrap();
        assert_eq!(p.len(), 2);
        assert_eq!(p[1].degrees(), (1, 2));
        // P_ij is point i·(n+1) + j: the 4th point (k = 3) is P_10.
        assert_eq!(p[1].point(1, 0), DVec3::new(3.0, 1.0, 1.5));
        let commented = format!(
            "# two patches\n{}",
            bpt(2).replace("1 2\n", "1 2 # degrees\n")
        );
        assert_eq!(parse_bpt(&commented, Path::new("a.bpt")).unwrap(), p);
    }

    #[test]
    fn bad_files_name_the_line_and_column() {
        let f = Path::new("t.bpt");
        let truncated = bpt(2);
        let truncated = &truncated[..truncated.len() - 6];
        let e = parse_bpt(truncated, f).unwrap_err();
        assert!(e.message.contains("ends early"), "{e}");
        assert_eq!(e.line, 15, "{e}");

        let bad = bpt(1).replace("2 0 1", "2 zero 1");
        let e = parse_bpt(&bad, f).unwrap_err();
        assert_eq!((e.line, e.column), (5, 3), "{e}");
        assert!(e.message.contains("`zero` is not a number"), "{e}");

        let e = parse_bpt(&bpt(1).replace("1 2\n", "1 99\n"), f).unwrap_err();
        assert_eq!((e.line, e.column), (2, 3), "{e}");
        let e = parse_bpt(&format!("{}7\n", bpt(1)), f).unwrap_err();
        assert!(e.message.contains("after the last of 1 patches"), "{e}");
        assert!(parse_bpt("0\n", f).is_err());
        assert!(parse_bpt("", f)
            .unwrap_err()
            .message
            .contains("patch count"));
        assert!(parse_bpt(&bpt(1).replace("2 0 1", "2 0 NaN"), f).is_err());
    }
}
