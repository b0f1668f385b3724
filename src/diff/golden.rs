//! Golden-image checks for tests and for `flipbook check`: compare an image with a reference
//! PNG under a [`Tolerance`], leave what a person needs beside the reference when it fails,
//! and rewrite the reference on request — the bless workflow of insta and Playwright.
//!
//! - On failure, `NAME.new.png` (what was produced: the proposed new golden, which
//!   `flipbook review` accepts or rejects) and `NAME.diff.png` (red: differing
//!   pixels, yellow: antialiasing-only, over the faded golden) are written **beside the
//!   golden** `NAME.png`, so they sit next to what they explain; `golden/.gitignore` keeps
//!   them out of commits. A later passing check removes them again.
//! - With `FLIPBOOK_UPDATE=1` in the environment (or [`GoldenCheck::update`]), a golden that
//!   is missing, corrupt or out of tolerance is rewritten with the actual image (best PNG
//!   compression) — and the check still **fails**, saying so, so a regenerated image is
//!   always looked at before the next, passing run. Goldens within tolerance are left
//!   untouched (no churn in the repository).

use std::fs;
use std::path::{Path, PathBuf};

use super::compare::{PixelDiff, SizeMismatch, Tolerance};
use super::flip::FlipStats;
use super::load::DiffError;
use super::pairs::encode;
use super::report;
use super::settings::{compare_resolved, Compared, GoldenSettings, Resolved};
use crate::output::{read_png, PngError};
use crate::{write_atomic, Image, PngLevel};

/// The environment variable that turns on updating goldens: `FLIPBOOK_UPDATE=1`.
pub const UPDATE_ENV: &str = "FLIPBOOK_UPDATE";

/// True when `FLIPBOOK_UPDATE` is set to `1`, `true` or `yes` (any case).
#[must_use]
pub fn update_requested() -> bool {
    std::env::var(UPDATE_ENV)
        .map(|v| matches!(v.trim().to_ascii_lowercase().as_str(), "1" | "true" | "yes"))
        .unwrap_or(false)
}

/// How goldens are checked.
#[derive(Debug, Clone, PartialEq)]
pub struct GoldenCheck {
    /// When a check passes.
    pub tolerance: Tolerance,
    /// Rewrite goldens that fail (the run still fails).
    pub update: bool,
    /// Where failure artifacts go: `DIR/NAME.new.png` and `DIR/NAME.diff.png` (the golden's
    /// file name). None: beside the golden.
    pub out_dir: Option<PathBuf>,
}

impl GoldenCheck {
    /// A check with `tolerance`, updating when `FLIPBOOK_UPDATE=1`.
    #[must_use]
    pub fn new(tolerance: Tolerance) -> Self {
        GoldenCheck {
            tolerance,
            update: update_requested(),
            out_dir: None,
        }
    }

    /// The artifact `NAME.<suffix>.png` of `golden`: in `out_dir`, or beside the golden.
    #[must_use]
    pub fn artifact(&self, golden: &Path, suffix: &str) -> PathBuf {
        let beside = artifact_path(golden, suffix);
        match (&self.out_dir, beside.file_name()) {
            (Some(dir), Some(name)) => dir.join(name),
            _ => beside,
        }
    }
}

/// What a golden check found.
#[derive(Debug, Clone, PartialEq)]
pub enum GoldenStatus {
    /// Within the tolerance.
    Matched,
    /// More pixels differ than allowed.
    Differs,
    /// The image and the golden have different sizes.
    SizeMismatch(SizeMismatch),
    /// There is no golden (and no update was asked for).
    Missing,
    /// The golden was missing, corrupt or out of tolerance and has been rewritten.
    Updated,
}

/// The result of one check, with the files it wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct GoldenOutcome {
    /// The golden file checked.
    pub golden: PathBuf,
    /// What the check found.
    pub status: GoldenStatus,
    /// The comparison, when the sizes matched.
    pub diff: Option<PixelDiff>,
    /// Pixels allowed to differ.
    pub allowed: u64,
    /// `NAME.new.png`, written on failure.
    pub actual_file: Option<PathBuf>,
    /// `NAME.diff.png`, written on failure when some pixel is over the threshold.
    pub diff_file: Option<PathBuf>,
    /// FLIP statistics and the FLIP limits they break, when `golden.toml` sets FLIP limits.
    pub flip: Option<(FlipStats, Vec<String>)>,
}

impl GoldenOutcome {
    /// Only [`GoldenStatus::Matched`] passes: an updated golden fails its run.
    #[must_use]
    pub fn passed(&self) -> bool {
        self.status == GoldenStatus::Matched
    }

    /// What happened, in words, with the paths to look at.
    #[must_use]
    pub fn describe(&self) -> String {
        let g = self.golden.display();
        let counts = |d: &PixelDiff| {
            let mut s = format!(
                "{} pixels differ ({:.3} %, {} allowed), largest distance {:.3}, largest channel difference {}",
                d.different,
                100.0 * d.ratio(),
                self.allowed,
                d.max_distance,
                d.max_channel_delta
            );
            if d.antialiased > 0 {
                s.push_str(&format!(", {} antialiased ignored", d.antialiased));
            }
            if let Some((f, broken)) = &self.flip {
                s.push_str(&format!(
                    ", FLIP mean {:.6}, p99 {:.6}",
                    f.mean,
                    f.percentile(99.0)
                ));
                if !broken.is_empty() {
                    s.push_str(&format!(" ({})", broken.join(", ")));
                }
            }
            s
        };
        let mut s = match &self.status {
            GoldenStatus::Matched => match &self.diff {
                Some(d) => format!("{g}: matches: {}", counts(d)),
                None => format!("{g}: matches"),
            },
            GoldenStatus::Differs => match &self.diff {
                Some(d) => format!("{g}: differs: {}", counts(d)),
                None => format!("{g}: differs"),
            },
            GoldenStatus::SizeMismatch(m) => format!(
                "{g}: size differs: golden {}×{}, actual {}×{} (a scene renders at the golden's size with --size {}x{})",
                m.expected.0, m.expected.1, m.actual.0, m.actual.1, m.expected.0, m.expected.1
            ),
            GoldenStatus::Missing => format!(
                "{g}: no golden image; run again with {UPDATE_ENV}=1 (or --update) to create it, \
                 then look at it"
            ),
            GoldenStatus::Updated => format!(
                "{g}: golden rewritten ({UPDATE_ENV}/--update); look at it, commit it, and run \
                 again without updating"
            ),
        };
        if let Some(a) = &self.actual_file {
            s.push_str(&format!("\n    actual: {}", a.display()));
        }
        if let Some(d) = &self.diff_file {
            s.push_str(&format!("\n    diff:   {}", d.display()));
        }
        s
    }
}

/// `dir/NAME.png` → `dir/NAME.<suffix>.png`.
#[must_use]
pub fn artifact_path(golden: &Path, suffix: &str) -> PathBuf {
    let stem = golden
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    golden.with_file_name(format!("{stem}.{suffix}.png"))
}

impl GoldenCheck {
    /// Compares `actual` with the golden PNG at `golden` (see the module docs for what is
    /// written where). Errors: an unreadable golden (when not updating), unwritable files.
    pub fn check(&self, actual: &Image, golden: &Path) -> Result<GoldenOutcome, DiffError> {
        let actual_path = self.artifact(golden, "new");
        let diff_path = self.artifact(golden, "diff");
        let mut outcome = GoldenOutcome {
            golden: golden.to_path_buf(),
            status: GoldenStatus::Missing,
            diff: None,
            allowed: 0,
            actual_file: None,
            diff_file: None,
            flip: None,
        };
        let write_err = |path: &Path| {
            let path = path.to_path_buf();
            move |source| DiffError::Write { path, source }
        };
        let resolved = match GoldenSettings::discover(golden)? {
            Some(s) => s.resolve(golden, self.tolerance),
            None => Resolved::base(self.tolerance),
        };
        let tolerance = resolved.tolerance;
        let loaded = match read_png(golden) {
            Ok(g) => Some(g.image),
            Err(PngError::Missing { .. }) => None,
            Err(PngError::NotPng { .. } | PngError::BadPng { .. }) if self.update => None,
            Err(e) => return Err(e.into()),
        };
        let mut diff_image = None;
        if let Some(expected) = &loaded {
            match compare_resolved(expected, actual, &resolved)? {
                Ok(Compared { diff, image, flip }) => {
                    outcome.allowed = tolerance.allowed_pixels(diff.total());
                    let flip_ok = flip.as_ref().is_none_or(|(_, broken)| broken.is_empty());
                    outcome.status = if tolerance.accepts(&diff) && flip_ok {
                        GoldenStatus::Matched
                    } else {
                        GoldenStatus::Differs
                    };
                    if diff.any_over_threshold() || !flip_ok {
                        diff_image = image;
                    }
                    outcome.diff = Some(diff);
                    outcome.flip = flip;
                }
                Err(m) => outcome.status = GoldenStatus::SizeMismatch(m),
            }
        }
        if outcome.status == GoldenStatus::Matched {
            remove_stale(&[&actual_path, &diff_path]);
            return Ok(outcome);
        }
        if self.update {
            if let Some(parent) = golden.parent().filter(|p| !p.as_os_str().is_empty()) {
                fs::create_dir_all(parent).map_err(write_err(parent))?;
            }
            actual
                .write_png(golden, PngLevel::Best)
                .map_err(write_err(golden))?;
            remove_stale(&[&actual_path, &diff_path]);
            outcome.status = GoldenStatus::Updated;
            return Ok(outcome);
        }
        // A failure: leave the actual image and the diff beside the golden.
        if let Some(parent) = golden.parent().filter(|p| !p.as_os_str().is_empty()) {
            fs::create_dir_all(parent).map_err(write_err(parent))?;
        }
        actual
            .write_png(&actual_path, PngLevel::Fast)
            .map_err(write_err(&actual_path))?;
        outcome.actual_file = Some(actual_path);
        match diff_image {
            Some(image) => {
                let bytes = encode(&image);
                write_atomic(&diff_path, |w| std::io::Write::write_all(w, &bytes))
                    .map_err(write_err(&diff_path))?;
                outcome.diff_file = Some(diff_path);
            }
            None => remove_stale(&[&diff_path]),
        }
        Ok(outcome)
    }
}

/// Removes artifacts of an earlier failed run (ours, by their exact names).
fn remove_stale(paths: &[&Path]) {
    for p in paths {
        let _ = fs::remove_file(p);
    }
}

/// Asserts that `actual` matches the golden PNG at `golden` within `tolerance`, for cargo
/// tests. On failure writes `NAME.new.png` and `NAME.diff.png` beside the golden and
/// panics with the counts and the paths; with `FLIPBOOK_UPDATE=1` rewrites the golden and
/// still panics, so the new image is looked at before it is trusted.
///
/// ```no_run
/// # use flipbook::{assert_golden, Image, PixelFormat, Tolerance};
/// # use std::path::Path;
/// let img = Image { width: 1, height: 1, format: PixelFormat::Rgb8, pixels: vec![0, 0, 0] };
/// assert_golden(&img, Path::new("golden/black.png"), &Tolerance::default());
/// ```
#[track_caller]
pub fn assert_golden(actual: &Image, golden: &Path, tolerance: &Tolerance) {
    match GoldenCheck::new(*tolerance).check(actual, golden) {
        Ok(o) if o.passed() => {}
        Ok(o) => panic!("golden check failed: {}", o.describe()),
        Err(e) => panic!("golden check could not run: {e}"),
    }
}

/// Writes a self-contained HTML report of failed golden checks: golden, actual and diff
/// side by side for each (read back from the files the checks wrote, one at a time, so
/// memory does not grow with the number of frames), with `summary` on top.
pub fn write_golden_report(
    path: &Path,
    title: &str,
    checked: u64,
    failed: &[GoldenOutcome],
    summary: &str,
    tolerance: &Tolerance,
) -> Result<(), DiffError> {
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        fs::create_dir_all(parent).map_err(|source| DiffError::Write {
            path: parent.to_path_buf(),
            source,
        })?;
    }
    let read = |p: Option<&PathBuf>| p.and_then(|p| fs::read(p).ok());
    write_atomic(path, |w| {
        report::header(w, title)?;
        for o in failed {
            let golden = read(Some(&o.golden));
            let actual = read(o.actual_file.as_ref());
            let diff = read(o.diff_file.as_ref());
            // `scene/frame_0003.png`: the file and its folder, which names the scene.
            let part = |p: Option<&std::ffi::OsStr>| {
                p.map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default()
            };
            let file = part(o.golden.file_name());
            let name = match o.golden.parent().and_then(Path::file_name) {
                Some(dir) => format!("{}/{file}", part(Some(dir))),
                None => file,
            };
            let (golden_label, actual_label) = if o.status == GoldenStatus::Updated {
                ("golden (rewritten)", "actual")
            } else {
                ("golden", "actual")
            };
            report::section(
                w,
                &name,
                o.describe().lines().next().unwrap_or_default(),
                &[
                    report::Figure {
                        label: golden_label,
                        path: Some(&o.golden),
                        png: golden.as_deref(),
                    },
                    report::Figure {
                        label: actual_label,
                        path: o.actual_file.as_deref(),
                        png: actual.as_deref(),
                    },
                    report::Figure {
                        label: "diff",
                        path: o.diff_file.as_deref(),
                        png: diff.as_deref(),
                    },
                ],
            )?;
        }
        report::footer_with(
            w,
            title,
            "images",
            failed.len() as u64,
            checked,
            summary,
            tolerance,
        )
    })
    .map_err(|source| DiffError::Write {
        path: path.to_path_buf(),
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn img(w: u32, h: u32, f: impl Fn(u32, u32) -> [u8; 3]) -> Image {
        Image::from_fn_rgb(w, h, f)
    }

    fn base(x: u32, y: u32) -> [u8; 3] {
        [(10 + 7 * x) as u8, (20 + 9 * y) as u8, 90]
    }

    fn check(update: bool) -> GoldenCheck {
        GoldenCheck {
            tolerance: Tolerance::default(),
            update,
            out_dir: None,
        }
    }

    #[test]
    fn missing_golden_fails_then_update_creates_it_and_still_fails() {
        let dir = tempfile::tempdir().unwrap();
        let g = dir.path().join("sub/a.png");
        let a = img(12, 8, base);
        let o = check(false).check(&a, &g).unwrap();
        assert_eq!(o.status, GoldenStatus::Missing);
        assert!(!o.passed());
        assert!(
            o.describe().contains("FLIPBOOK_UPDATE=1"),
            "{}",
            o.describe()
        );
        assert!(!g.exists());
        assert_eq!(
            o.actual_file.as_deref(),
            Some(&*dir.path().join("sub/a.new.png"))
        );
        let o = check(true).check(&a, &g).unwrap();
        assert_eq!(o.status, GoldenStatus::Updated);
        assert!(!o.passed(), "an updated golden fails its run");
        assert_eq!(read_png(&g).unwrap().image, a);
        assert!(!artifact_path(&g, "new").exists(), "stale artifact removed");
        // The next run passes, and updating a matching golden leaves its bytes alone.
        let before = fs::read(&g).unwrap();
        assert!(check(false).check(&a, &g).unwrap().passed());
        assert!(check(true).check(&a, &g).unwrap().passed());
        assert_eq!(fs::read(&g).unwrap(), before);
    }

    #[test]
    fn a_difference_writes_actual_and_diff_beside_the_golden() {
        let dir = tempfile::tempdir().unwrap();
        let g = dir.path().join("f.png");
        img(12, 8, base).write_png(&g, PngLevel::Best).unwrap();
        let changed = img(12, 8, |x, y| {
            if (x, y) == (3, 4) {
                [255, 255, 255]
            } else {
                base(x, y)
            }
        });
        let o = check(false).check(&changed, &g).unwrap();
        assert_eq!(o.status, GoldenStatus::Differs);
        assert_eq!(o.diff.as_ref().unwrap().different, 1);
        let d = read_png(o.diff_file.as_ref().unwrap()).unwrap().image;
        let i = (4 * 12 + 3) * 3;
        assert_eq!(&d.pixels[i..i + 3], &[255, 0, 0]);
        assert_eq!(
            read_png(o.actual_file.as_ref().unwrap()).unwrap().image,
            changed
        );
        let text = o.describe();
        assert!(
            text.contains("1 pixels differ") && text.contains("f.diff.png"),
            "{text}"
        );
        // Within a tolerance of one pixel it passes, and the artifacts go away.
        let lenient = GoldenCheck {
            tolerance: Tolerance {
                max_diff_pixels: Some(1),
                ..Tolerance::default()
            },
            update: false,
            out_dir: None,
        };
        assert!(lenient.check(&changed, &g).unwrap().passed());
        assert!(!artifact_path(&g, "diff").exists());
        assert!(!artifact_path(&g, "new").exists());
    }

    #[test]
    fn size_mismatch_fails_and_update_replaces_a_corrupt_golden() {
        let dir = tempfile::tempdir().unwrap();
        let g = dir.path().join("s.png");
        img(12, 8, base).write_png(&g, PngLevel::Fast).unwrap();
        let small = img(6, 4, base);
        let o = check(false).check(&small, &g).unwrap();
        assert!(matches!(o.status, GoldenStatus::SizeMismatch(_)), "{o:?}");
        assert!(o.describe().contains("golden 12×8, actual 6×4"));
        fs::write(&g, b"garbage").unwrap();
        assert!(matches!(
            check(false).check(&small, &g),
            Err(DiffError::Png(PngError::NotPng { .. }))
        ));
        assert_eq!(
            check(true).check(&small, &g).unwrap().status,
            GoldenStatus::Updated
        );
        assert_eq!(read_png(&g).unwrap().image, small);
    }

    #[test]
    #[should_panic(expected = "golden check failed")]
    fn assert_golden_panics_on_a_difference() {
        let dir = tempfile::tempdir().unwrap();
        let g = dir.path().join("p.png");
        img(4, 4, base).write_png(&g, PngLevel::Fast).unwrap();
        assert_golden(&img(4, 4, |_, _| [0, 0, 0]), &g, &Tolerance::default());
    }

    #[test]
    fn artifact_names_sit_beside_the_golden() {
        assert_eq!(
            artifact_path(Path::new("golden/arm/frame_0003.png"), "diff"),
            Path::new("golden/arm/frame_0003.diff.png")
        );
    }
}
