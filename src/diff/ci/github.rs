//! GitHub Actions: when `GITHUB_ACTIONS=true`, each failing pair becomes an error
//! annotation on its golden file (`::error file=PATH,title=TITLE::MESSAGE`, printed on
//! stdout, where the runner reads workflow commands), and a Markdown table of all pairs is
//! appended to the file named by `GITHUB_STEP_SUMMARY` (the job summary page).
//!
//! Escaping follows the runner: in the message `%`, CR and LF become `%25`, `%0D`, `%0A`;
//! in property values also `:` and `,` become `%3A` and `%2C`.

use std::io::Write;
use std::path::Path;

use super::Suite;
use crate::diff::load::DiffError;

/// The variable naming the job-summary file.
pub const SUMMARY_ENV: &str = "GITHUB_STEP_SUMMARY";

/// True when running under GitHub Actions (`GITHUB_ACTIONS=true`).
#[must_use]
pub fn github_actions() -> bool {
    std::env::var("GITHUB_ACTIONS").is_ok_and(|v| v == "true")
}

fn esc_data(s: &str) -> String {
    s.replace('%', "%25")
        .replace('\r', "%0D")
        .replace('\n', "%0A")
}

fn esc_prop(s: &str) -> String {
    esc_data(s).replace(':', "%3A").replace(',', "%2C")
}

/// One `::error …::` line per failing case.
#[must_use]
pub fn annotations(suite: &Suite) -> Vec<String> {
    suite
        .cases
        .iter()
        .filter(|c| !c.passed)
        .map(|c| {
            let file = c
                .expected
                .as_ref()
                .or(c.actual.as_ref())
                .map(|p| format!("file={},", esc_prop(&p.display().to_string())))
                .unwrap_or_default();
            let mut msg = c.message.clone();
            for (k, p) in &c.files {
                msg.push_str(&format!("\n{k}: {}", p.display()));
            }
            format!(
                "::error {file}title={}::{}",
                esc_prop(&format!("{}: {} differs", suite.name, c.name)),
                esc_data(&msg)
            )
        })
        .collect()
}

/// Markdown cell text: `|` escaped, newlines as spaces.
fn cell(s: &str) -> String {
    s.replace('|', "\\|").replace(['\n', '\r'], " ")
}

/// The job-summary Markdown: a heading, the totals, and a table of every pair.
#[must_use]
pub fn step_summary(suite: &Suite) -> String {
    let failed = suite.failures();
    let mut s = format!(
        "### {}: {} of {} pair{} {}\n\n| | pair | result |\n| --- | --- | --- |\n",
        cell(&suite.name),
        if failed == 0 {
            suite.cases.len()
        } else {
            failed
        },
        suite.cases.len(),
        if suite.cases.len() == 1 { "" } else { "s" },
        if failed == 0 { "match" } else { "differ" }
    );
    for c in &suite.cases {
        s.push_str(&format!(
            "| {} | `{}` | {} |\n",
            if c.passed { "✅" } else { "❌" },
            cell(&c.name),
            cell(&c.message)
        ));
    }
    s.push('\n');
    s
}

/// Appends [`step_summary`] to the file in `GITHUB_STEP_SUMMARY`, if that is set.
pub fn write_step_summary(suite: &Suite) -> Result<(), DiffError> {
    let Some(path) = std::env::var_os(SUMMARY_ENV).filter(|p| !p.is_empty()) else {
        return Ok(());
    };
    let path = Path::new(&path);
    let err = |source| DiffError::Write {
        path: path.to_path_buf(),
        source,
    };
    let mut f = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
        .map_err(err)?;
    f.write_all(step_summary(suite).as_bytes()).map_err(err)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diff::ci::Case;

    #[test]
    fn annotations_escape_properties_and_data() {
        let suite = Suite {
            name: "flipbook check".into(),
            seconds: 0.0,
            cases: vec![
                Case {
                    name: "a,b.png".into(),
                    expected: Some("g/a:b.png".into()),
                    actual: None,
                    passed: false,
                    message: "100% off\nbadly".into(),
                    metrics: vec![],
                    files: vec![("diff".into(), "g/a.diff.png".into())],
                },
                Case {
                    name: "ok.png".into(),
                    expected: None,
                    actual: None,
                    passed: true,
                    message: "matches".into(),
                    metrics: vec![],
                    files: vec![],
                },
            ],
        };
        let a = annotations(&suite);
        assert_eq!(
            a,
            ["::error file=g/a%3Ab.png,title=flipbook check%3A a%2Cb.png differs::100%25 off%0Abadly%0Adiff: g/a.diff.png"]
        );
        let md = step_summary(&suite);
        assert!(md.contains("1 of 2 pairs differ"), "{md}");
        assert!(md.contains("| ❌ | `a,b.png` | 100% off badly |"), "{md}");
        assert!(md.contains("| ✅ | `ok.png` | matches |"), "{md}");
    }
}
