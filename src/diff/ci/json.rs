//! `--json FILE`: every pair with its metrics.
//!
//! ```json
//! {"suite": "flipbook diff", "passed": false, "pairs": 2, "failures": 1, "seconds": 0.02,
//!  "cases": [{"name": "frame_0000.png", "passed": false, "expected": "a/frame_0000.png",
//!             "actual": "b/frame_0000.png", "message": "…",
//!             "metrics": {"different_pixels": 12, "max_distance": 0.41, "flip_mean": 0.01},
//!             "files": {"diff": "out/frame_0000.png"}}]}
//! ```

use std::path::Path;

use serde_json::{json, Map, Value};

use super::{write_text, Suite};
use crate::diff::load::DiffError;

/// The JSON document for `suite`.
#[must_use]
pub fn to_json(suite: &Suite) -> Value {
    let cases: Vec<Value> = suite
        .cases
        .iter()
        .map(|c| {
            let metrics: Map<String, Value> = c
                .metrics
                .iter()
                .map(|(k, v)| (k.clone(), json!(v)))
                .collect();
            let files: Map<String, Value> = c
                .files
                .iter()
                .map(|(k, p)| (k.clone(), json!(p.display().to_string())))
                .collect();
            json!({
                "name": c.name,
                "passed": c.passed,
                "expected": c.expected.as_ref().map(|p| p.display().to_string()),
                "actual": c.actual.as_ref().map(|p| p.display().to_string()),
                "message": c.message,
                "metrics": metrics,
                "files": files,
            })
        })
        .collect();
    json!({
        "suite": suite.name,
        "passed": suite.failures() == 0,
        "pairs": suite.cases.len(),
        "failures": suite.failures(),
        "seconds": suite.seconds,
        "cases": cases,
    })
}

/// Writes [`to_json`] to `path` (atomically, pretty-printed).
pub fn write_json(path: &Path, suite: &Suite) -> Result<(), DiffError> {
    let text = serde_json::to_string_pretty(&to_json(suite))
        .expect("a JSON value of strings and finite numbers serialises");
    write_text(path, &(text + "\n"))
}
