//! Turning the results of `diff` (pixelmatch and FLIP) and of golden checks into cases.

use super::Case;
use crate::diff::compare::PixelDiff;
use crate::diff::flip::FlipPair;
use crate::diff::golden::{GoldenOutcome, GoldenStatus};
use crate::diff::report;
use crate::diff::result::{PairOutcome, PairResult};

fn pixel_metrics(d: &PixelDiff, allowed: u64) -> Vec<(String, f64)> {
    vec![
        ("different_pixels".into(), d.different as f64),
        ("antialiased_pixels".into(), d.antialiased as f64),
        ("allowed_pixels".into(), allowed as f64),
        ("total_pixels".into(), d.total() as f64),
        ("max_distance".into(), d.max_distance),
        ("max_channel_delta".into(), f64::from(d.max_channel_delta)),
    ]
}

impl From<&PairResult> for Case {
    fn from(p: &PairResult) -> Case {
        let metrics = match &p.outcome {
            PairOutcome::Compared(d) => pixel_metrics(d, p.allowed),
            _ => Vec::new(),
        };
        Case {
            name: p.name.clone(),
            expected: p.expected.clone(),
            actual: p.actual.clone(),
            passed: p.passed,
            message: report::describe(p),
            metrics,
            files: p
                .diff_image
                .iter()
                .map(|d| ("diff".to_string(), d.clone()))
                .collect(),
        }
    }
}

impl From<&FlipPair> for Case {
    fn from(p: &FlipPair) -> Case {
        let mut c = Case {
            name: p.name.clone(),
            expected: p.expected.clone(),
            actual: p.actual.clone(),
            passed: p.passed,
            message: p.describe(),
            metrics: Vec::new(),
            files: Vec::new(),
        };
        add_flip(&mut c, p);
        c.message = p.describe();
        c
    }
}

fn add_flip(c: &mut Case, p: &FlipPair) {
    if let Some(s) = &p.stats {
        c.metrics.extend([
            ("flip_mean".to_string(), s.mean),
            ("flip_weighted_median".to_string(), s.weighted_median),
            ("flip_p50".to_string(), s.percentile(50.0)),
            ("flip_p95".to_string(), s.percentile(95.0)),
            ("flip_p99".to_string(), s.percentile(99.0)),
            ("flip_max".to_string(), s.max),
        ]);
    }
    if let Some(m) = &p.map_file {
        c.files.push(("flip_map".to_string(), m.clone()));
    }
}

/// Adds the FLIP results to the pixelmatch cases of the same names (appending the pairs
/// FLIP saw and pixelmatch did not): a pair passes when both metrics pass.
pub fn merge_flip(cases: &mut Vec<Case>, flip: &[FlipPair]) {
    for p in flip {
        match cases.iter_mut().find(|c| c.name == p.name) {
            Some(c) => {
                add_flip(c, p);
                c.passed &= p.passed;
                c.message = format!("{}; {}", c.message, p.describe());
            }
            None => cases.push(Case::from(p)),
        }
    }
}

impl From<&GoldenOutcome> for Case {
    fn from(o: &GoldenOutcome) -> Case {
        let name = o
            .golden
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let mut files = Vec::new();
        if let Some(d) = &o.diff_file {
            files.push(("diff".to_string(), d.clone()));
        }
        if let Some(a) = &o.actual_file {
            files.push(("actual".to_string(), a.clone()));
        }
        Case {
            name,
            expected: Some(o.golden.clone()),
            actual: o.actual_file.clone(),
            passed: o.passed(),
            message: o.describe().lines().next().unwrap_or_default().to_string(),
            metrics: match (&o.diff, &o.status) {
                (Some(d), _) => pixel_metrics(d, o.allowed),
                (None, GoldenStatus::Missing) => vec![("missing".into(), 1.0)],
                _ => Vec::new(),
            },
            files,
        }
    }
}
