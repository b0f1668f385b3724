//! Golden-image comparison: a perceptual per-pixel difference with antialiasing detection
//! (pixelmatch's algorithm), diff images, HTML reports, and the golden-test API.
//!
//! ```text
//! load     PNG bytes → Image (errors name the file and what is wrong)
//! pixel    YIQ distance, antialiasing detector (pixelmatch port)
//! compare  two Images → PixelDiff (+ diff image), Tolerance
//! pairs    two files or two directories → per-pair results, diff PNGs, report
//! result   what a pair and the whole run found
//! report   the self-contained HTML report
//! flip     NVIDIA's FLIP metric (LDR): error map, mean, weighted median, percentiles
//! ci       JUnit XML, JSON, GitHub Actions annotations and job summary
//! review   pending NAME.new.png: accept, reject, prune
//! settings golden.toml: per-golden tolerances, ignore rectangles and masks
//! golden   golden checks for tests and `flipbook check` (bless with FLIPBOOK_UPDATE=1)
//! ```
//!
//! A pixel *differs* when its YIQ distance to the expected pixel is above the threshold
//! and it is not classed as antialiasing (unless antialiasing is counted). A pair
//! *matches* when the number of differing pixels is within the [`Tolerance`]'s limits.

mod ci;
mod compare;
mod flip;
mod golden;
mod load;
mod pairs;
mod pixel;
pub(crate) mod report;
mod result;
pub mod review;
mod settings;

pub use ci::{
    annotations, check_writable, github_actions, junit_xml, merge_flip, step_summary, to_json,
    write_json, write_junit, write_step_summary, Case, Suite, SUMMARY_ENV,
};
pub use compare::{
    compare_images, PixelDiff, SizeMismatch, Tolerance, ToleranceError, AA_YELLOW, DIFF_RED,
};
pub use flip::{
    flip_ldr, run_flip, FlipJob, FlipLimitError, FlipLimits, FlipMap, FlipPair, FlipStats,
    DEFAULT_PPD, MAGMA, MAX_PPD,
};
pub use golden::{
    artifact_path, assert_golden, update_requested, write_golden_report, GoldenCheck,
    GoldenOutcome, GoldenStatus, UPDATE_ENV,
};
pub use load::{DiffError, Unwritable};
pub use pairs::{run_diff, DiffJob, DiffMode};
pub use pixel::{
    brightness_delta, brightness_delta_on, channel_gap, color_delta, color_delta_on, faded_grey,
    Blend, EDGE_CONTRAST, MAX_YIQ_DELTA,
};
pub use result::{DiffSummary, PairOutcome, PairResult};
pub use settings::{hatch, masked, GoldenSettings, Resolved, HATCH, SETTINGS_FILE};

/// One line of text for a pair: `FAIL name: 12 pixels differ (0.010 %), …`.
#[must_use]
pub fn pair_line(pair: &PairResult) -> String {
    format!(
        "{} {}: {}",
        if pair.passed { "ok  " } else { "FAIL" },
        pair.name,
        report::describe(pair)
    )
}

/// The closing line: pairs, failures and pixels over all pairs.
#[must_use]
pub fn summary_line(s: &DiffSummary) -> String {
    let mut kinds = Vec::new();
    if s.missing > 0 {
        kinds.push(format!("{} missing", s.missing));
    }
    if s.extra > 0 {
        kinds.push(format!("{} extra", s.extra));
    }
    if s.size_mismatches > 0 {
        kinds.push(format!("{} of another size", s.size_mismatches));
    }
    let kinds = if kinds.is_empty() {
        String::new()
    } else {
        format!(" ({})", kinds.join(", "))
    };
    let ratio = if s.compared_pixels == 0 {
        0.0
    } else {
        100.0 * s.different_pixels as f64 / s.compared_pixels as f64
    };
    format!(
        "total: {} pair{}, {} match, {} differ{kinds}; {} of {} compared pixels differ ({ratio:.3} %), {} antialiased ignored, largest distance {:.3}",
        s.pairs,
        if s.pairs == 1 { "" } else { "s" },
        s.pairs - s.failed,
        s.failed,
        s.different_pixels,
        s.compared_pixels,
        s.antialiased_pixels,
        s.max_distance
    )
}
