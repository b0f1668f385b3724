//! JUnit XML: one `<testsuite>` per run inside `<testsuites>`, one `<testcase>` per pair;
//! a failing pair has a `<failure message="…" type="…">` whose text lists the metrics and
//! the files to look at (the diff image, the report). The element and attribute names are
//! those of the common JUnit schema (Ant's `junit-10.xsd`, as Jenkins and GitLab read it).

use std::fmt::Write;
use std::path::Path;

use super::{write_text, Case, Suite};
use crate::diff::load::DiffError;
use crate::diff::report::escape as esc;

fn body(c: &Case) -> String {
    let mut s = String::new();
    for (k, v) in &c.metrics {
        let _ = writeln!(s, "{k}: {v}");
    }
    for (k, p) in &c.files {
        let _ = writeln!(s, "{k}: {}", p.display());
    }
    s
}

/// The JUnit document for `suite`.
#[must_use]
pub fn junit_xml(suite: &Suite) -> String {
    let failures = suite.failures();
    let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        x,
        "<testsuites name=\"flipbook\" tests=\"{}\" failures=\"{failures}\" errors=\"0\" time=\"{:.3}\">",
        suite.cases.len(),
        suite.seconds
    );
    let _ = writeln!(
        x,
        "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{failures}\" errors=\"0\" skipped=\"0\" time=\"{:.3}\">",
        esc(&suite.name),
        suite.cases.len(),
        suite.seconds
    );
    for c in &suite.cases {
        let file = c
            .expected
            .as_deref()
            .map(|p| format!(" file=\"{}\"", esc(&p.display().to_string())))
            .unwrap_or_default();
        let _ = write!(
            x,
            "    <testcase name=\"{}\" classname=\"{}\"{file} time=\"0\"",
            esc(&c.name),
            esc(&suite.name)
        );
        if c.passed {
            x.push_str("/>\n");
        } else {
            let _ = writeln!(
                x,
                ">\n      <failure message=\"{}\" type=\"ImageMismatch\">{}</failure>\n    </testcase>",
                esc(&c.message),
                esc(&body(c))
            );
        }
    }
    x.push_str("  </testsuite>\n</testsuites>\n");
    x
}

/// Writes [`junit_xml`] to `path` (atomically).
pub fn write_junit(path: &Path, suite: &Suite) -> Result<(), DiffError> {
    write_text(path, &junit_xml(suite))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_markup_and_control_characters() {
        assert_eq!(
            esc("a<b & \"c\" 'd'>"),
            "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;"
        );
        assert_eq!(esc("x\u{1}y\nz"), "x?y\nz");
    }
}
