//! The HTML report: one self-contained file (no external files, no network) that shows
//! every failing pair in the standard views: side by side (expected, actual, diff), a
//! slider between expected and actual, blink (toggle), onion skin (expected over actual
//! at an opacity), the diff alone, and zoom at whole multiples with nearest-neighbour
//! pixels. The views are a small inline script (`report_views.js`) over the images the
//! page already holds; without scripts the side-by-side row still shows.
//!
//! Images are embedded as `data:image/png;base64,…` URIs, so the report survives being
//! downloaded alone (CI systems often upload only the one file). It is streamed: a section
//! is written as soon as its pair is compared, and the totals (written last) are moved to
//! the top with CSS `order`.

use std::io::{self, Write};
use std::path::Path;

use super::compare::Tolerance;
use super::result::{DiffSummary, PairOutcome, PairResult};

/// The PNG bytes shown for one pair (each one present when it exists).
#[derive(Debug, Default)]
pub(crate) struct Files {
    pub expected: Option<Vec<u8>>,
    pub actual: Option<Vec<u8>>,
    pub diff: Option<Vec<u8>>,
}

pub(crate) const STYLE: &str = "\
body{font:14px/1.4 system-ui,sans-serif;margin:1.5em;background:#fafafa;color:#222;\
display:flex;flex-direction:column}\
h1{font-size:1.3em;margin:0 0 .3em}#summary{order:-1;margin-bottom:1em}\
section{background:#fff;border:1px solid #ddd;border-radius:6px;padding:.8em 1em;margin:.6em 0}\
h2{font-size:1.1em;margin:0 0 .3em;font-family:ui-monospace,monospace}\
.row{display:flex;gap:1em;align-items:flex-start}\
figure{flex:1 1 0;margin:0;min-width:0}\
figure img{width:100%;image-rendering:pixelated;border:1px solid #ccc;background:\
repeating-conic-gradient(#eee 0 25%,#fff 0 50%) 0 0/16px 16px}\
figcaption{font-size:.85em;color:#555;word-break:break-all}\
.none{color:#999;border:1px dashed #ccc;padding:2em;text-align:center}\
.fail{color:#b00}.ok{color:#070}code{font-family:ui-monospace,monospace}\
.views{margin-top:.6em}.tabs button{font:inherit;margin:0 .3em .4em 0;padding:.2em .7em;\
border:1px solid #bbb;border-radius:4px;background:#f4f4f4;cursor:pointer}\
.tabs button.on{background:#246;color:#fff;border-color:#246}\
.stage{position:relative;display:inline-block;max-width:100%;line-height:0}\
.stage img{display:block;max-width:100%;min-width:320px;image-rendering:pixelated}\
.stage img.over{position:absolute;left:0;top:0;width:100%;height:100%}\
.zoomrow{display:flex;gap:1em;overflow:auto;max-height:80vh}.zoomrow figure{flex:none}\
.zoomrow img{image-rendering:pixelated;image-rendering:crisp-edges;max-width:none;width:auto}\
.pos,.zoom{display:block;width:320px}.hint{font-size:.85em;color:#555}";

/// The views' script (see the module docs).
const VIEWS_JS: &str = include_str!("report_views.js");

/// The start of the document, with its `<title>`.
pub(crate) fn header(w: &mut dyn Write, title: &str) -> io::Result<()> {
    write!(
        w,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <title>{}</title><style>{STYLE}</style></head>\n<body>\n",
        escape(title)
    )
}

/// One image of a section: a label, the file it shows (if any) and its PNG bytes.
pub(crate) struct Figure<'a> {
    pub label: &'a str,
    pub path: Option<&'a Path>,
    pub png: Option<&'a [u8]>,
}

/// One failing pair of `flipbook diff`: its name, what differs, and the three images.
pub(crate) fn pair_section(w: &mut dyn Write, pair: &PairResult, files: &Files) -> io::Result<()> {
    section(
        w,
        &pair.name,
        &describe(pair),
        &[
            Figure {
                label: "expected",
                path: pair.expected.as_deref(),
                png: files.expected.as_deref(),
            },
            Figure {
                label: "actual",
                path: pair.actual.as_deref(),
                png: files.actual.as_deref(),
            },
            Figure {
                label: "diff",
                path: pair.diff_image.as_deref(),
                png: files.diff.as_deref(),
            },
        ],
    )
}

/// A section: a heading naming the pair, a line saying what differs, the figures in a row.
pub(crate) fn section(
    w: &mut dyn Write,
    name: &str,
    description: &str,
    figures: &[Figure<'_>],
) -> io::Result<()> {
    write!(
        w,
        "<section class=\"pair\"><h2>{}</h2><p class=\"fail\">{}</p><div class=\"row\">",
        escape(name),
        escape(description)
    )?;
    for f in figures {
        figure(w, f)?;
    }
    writeln!(w, "</div></section>")
}

fn figure(w: &mut dyn Write, f: &Figure<'_>) -> io::Result<()> {
    write!(w, "<figure>")?;
    match f.png {
        Some(bytes) => {
            write!(w, "<img alt=\"{}\" src=\"data:image/png;base64,", f.label)?;
            base64(w, bytes)?;
            write!(w, "\">")?;
        }
        None => {
            let why = match f.label {
                "diff" => "no diff image",
                _ => "no such file",
            };
            write!(w, "<div class=\"none\">{why}</div>")?;
        }
    }
    write!(w, "<figcaption>{}", f.label)?;
    if let Some(p) = f.path {
        write!(w, "<br><code>{}</code>", escape(&p.display().to_string()))?;
    }
    write!(w, "</figcaption></figure>")
}

/// The totals (shown first by CSS) and the end of the document.
pub(crate) fn footer(w: &mut dyn Write, s: &DiffSummary, tol: &Tolerance) -> io::Result<()> {
    footer_with(
        w,
        "flipbook diff",
        "pairs",
        s.failed,
        s.pairs,
        &super::summary_line(s),
        tol,
    )
}

/// The totals given as counts and a summary line, and the end of the document.
pub(crate) fn footer_with(
    w: &mut dyn Write,
    title: &str,
    noun: &str,
    failed: u64,
    pairs: u64,
    summary: &str,
    tol: &Tolerance,
) -> io::Result<()> {
    let verdict = if failed == 0 {
        format!("<span class=\"ok\">all {noun} match</span>")
    } else {
        format!("<span class=\"fail\">{failed} of {pairs} {noun} differ</span>")
    };
    write!(
        w,
        "<div id=\"summary\"><h1>{}: {verdict}</h1><p>{}</p>\
         <p>Tolerance: threshold {}, antialiasing {}, {}. Red: pixels that differ; \
         yellow: antialiasing-only differences{}; grey: the expected image, faded.</p>",
        escape(title),
        escape(summary),
        tol.threshold,
        if tol.count_aa { "counted" } else { "ignored" },
        limits_text(tol),
        if tol.count_aa {
            " (not used: counted)"
        } else {
            ""
        },
    )?;
    if failed == 0 {
        write!(w, "<p>No failing pairs.</p>")?;
    }
    writeln!(w, "</div>\n<script>{VIEWS_JS}</script>\n</body></html>")
}

fn limits_text(tol: &Tolerance) -> String {
    let levels = match tol.max_delta {
        Some(n) => format!("any channel moving by more than {n} levels counts, "),
        None => String::new(),
    };
    levels
        + &match (tol.max_diff_pixels, tol.max_diff_ratio) {
            (None, None) => "no differing pixel allowed".to_string(),
            (Some(n), None) => format!("at most {n} differing pixels"),
            (None, Some(r)) => format!("at most {} % differing pixels", r * 100.0),
            (Some(n), Some(r)) => {
                format!("at most {n} differing pixels and at most {} %", r * 100.0)
            }
        }
}

/// What a pair's result says, in words (the summary line without the verdict).
#[must_use]
pub(crate) fn describe(pair: &PairResult) -> String {
    match &pair.outcome {
        PairOutcome::Compared(d) => {
            let mut s = format!("{} pixels differ ({:.3} %)", d.different, 100.0 * d.ratio());
            if d.antialiased > 0 {
                s.push_str(&format!(", {} antialiased ignored", d.antialiased));
            }
            s.push_str(&format!(
                ", largest distance {:.3}, largest channel difference {}",
                d.max_distance, d.max_channel_delta
            ));
            if pair.allowed > 0 {
                s.push_str(&format!(", {} allowed", pair.allowed));
            }
            s
        }
        PairOutcome::SizeMismatch(m) => format!(
            "size differs: expected {}×{}, actual {}×{}",
            m.expected.0, m.expected.1, m.actual.0, m.actual.1
        ),
        PairOutcome::Missing => "missing: in the expected directory only".to_string(),
        PairOutcome::Extra => "extra: in the actual directory only".to_string(),
    }
}

/// Escapes text and attribute values for HTML and XML (the report and JUnit files) (`& < > " '`, and control characters that XML
/// 1.0 cannot hold become `?`).
pub(crate) fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\n' | '\t' | '\r' => out.push(c),
            c if (c as u32) < 0x20 => out.push('?'),
            c => out.push(c),
        }
    }
    out
}

/// Writes `bytes` as standard base64 (RFC 4648 §4, with padding), streaming.
pub(crate) fn base64(w: &mut dyn Write, bytes: &[u8]) -> io::Result<()> {
    let mut enc = base64::write::EncoderWriter::new(w, &base64::engine::general_purpose::STANDARD);
    enc.write_all(bytes)?;
    enc.finish().map(|_| ())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn b64(bytes: &[u8]) -> String {
        let mut out = Vec::new();
        base64(&mut out, bytes).unwrap();
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn base64_matches_rfc4648_vectors() {
        // RFC 4648 §10 test vectors.
        for (input, want) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(b64(input.as_bytes()), want, "{input:?}");
        }
        // Long input crosses the chunk flush and keeps its length: 4·⌈n/3⌉.
        let long: Vec<u8> = (0..10_000u32).map(|i| (i * 7) as u8).collect();
        assert_eq!(b64(&long).len(), 4 * 10_000usize.div_ceil(3));
    }

    #[test]
    fn names_are_escaped() {
        assert_eq!(escape("a<b>&\"c\""), "a&lt;b&gt;&amp;&quot;c&quot;");
    }
}
