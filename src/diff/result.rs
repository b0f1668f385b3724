//! What a comparison found: per pair and in total. Read by the runner (`pairs.rs`), the
//! report (`report.rs`) and the one-line summaries.

use std::path::PathBuf;

use super::compare::{PixelDiff, SizeMismatch};

/// What happened to one pair.
#[derive(Debug, Clone, PartialEq)]
pub enum PairOutcome {
    /// Compared pixel by pixel.
    Compared(PixelDiff),
    /// The sizes differ (a difference, not an error).
    SizeMismatch(SizeMismatch),
    /// In the expected directory only.
    Missing,
    /// In the actual directory only.
    Extra,
}

/// One pair's result, handed to the caller as soon as it is known.
#[derive(Debug, Clone, PartialEq)]
pub struct PairResult {
    /// The frame's file name (directory mode) or `EXPECTED vs ACTUAL` (file mode).
    pub name: String,
    /// The expected file, if there is one.
    pub expected: Option<PathBuf>,
    /// The actual file, if there is one.
    pub actual: Option<PathBuf>,
    /// What the comparison found.
    pub outcome: PairOutcome,
    /// Within the tolerance.
    pub passed: bool,
    /// Pixels that may differ in this pair (from the tolerance's limits).
    pub allowed: u64,
    /// Where the diff image was written, if it was.
    pub diff_image: Option<PathBuf>,
}

/// Totals over all pairs.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DiffSummary {
    /// Pairs seen (including missing and extra files).
    pub pairs: u64,
    /// Pairs that do not match.
    pub failed: u64,
    /// Files in the expected directory only.
    pub missing: u64,
    /// Files in the actual directory only.
    pub extra: u64,
    /// Pairs of different sizes.
    pub size_mismatches: u64,
    /// Pixels compared (pairs of equal size).
    pub compared_pixels: u64,
    /// Counted differing pixels over all compared pairs.
    pub different_pixels: u64,
    /// Pixels over the threshold classed as antialiasing (not counted).
    pub antialiased_pixels: u64,
    /// The largest YIQ distance of any pixel, in `[0, 1]`.
    pub max_distance: f64,
}

impl DiffSummary {
    /// Every pair within the tolerance, nothing missing or extra.
    #[must_use]
    pub fn passed(&self) -> bool {
        self.failed == 0
    }

    pub(super) fn add(&mut self, r: &PairResult) {
        self.pairs += 1;
        self.failed += u64::from(!r.passed);
        match &r.outcome {
            PairOutcome::Compared(d) => {
                self.compared_pixels += d.total();
                self.different_pixels += d.different;
                self.antialiased_pixels += d.antialiased;
                self.max_distance = self.max_distance.max(d.max_distance);
            }
            PairOutcome::SizeMismatch(_) => self.size_mismatches += 1,
            PairOutcome::Missing => self.missing += 1,
            PairOutcome::Extra => self.extra += 1,
        }
    }
}
