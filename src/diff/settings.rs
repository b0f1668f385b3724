//! Per-golden settings: `golden.toml` in the golden directory (or any directory above a
//! golden) maps glob patterns to a tolerance and to regions that are not compared.
//!
//! ```toml
//! [[golden]]
//! match = "plots/*.png"        # glob on the path relative to this file's directory
//! max-delta = 2                # any Tolerance field: threshold, count-aa, max-delta,
//! max-diff-pixels = 10         #   max-diff-pixels, max-diff-ratio, blend ("white")
//! max-flip-mean = 0.01         # FLIP limits: checked only when set
//! max-flip-percentile = { 99 = 0.5 }
//! ignore = [[0, 0, 40, 12]]    # rectangles [x, y, width, height] in pixels
//! mask = "masks/clock.png"     # same size as the golden; pixels with R, G or B ≥ 128 ignored
//! ```
//!
//! Every entry whose pattern matches applies, in file order; a later entry overrides the
//! fields it sets, and ignore regions add up. Ignored pixels count as equal (the actual
//! pixel is replaced by the expected one before comparing, and their FLIP error is 0); the
//! diff image shows them hatched.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::compare::{compare_images, PixelDiff, SizeMismatch, Tolerance};
use super::flip::{flip_ldr, FlipLimits, FlipStats, DEFAULT_PPD};
use super::load::DiffError;
use super::pixel::Blend;
use crate::output::read_png;
use crate::{Image, SourceError};

/// The file name looked for.
pub const SETTINGS_FILE: &str = "golden.toml";

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    #[serde(default)]
    golden: Vec<RawEntry>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
struct RawEntry {
    #[serde(rename = "match")]
    pattern: String,
    threshold: Option<f64>,
    count_aa: Option<bool>,
    max_delta: Option<u8>,
    max_diff_pixels: Option<u64>,
    max_diff_ratio: Option<f64>,
    blend: Option<String>,
    max_flip_mean: Option<f64>,
    #[serde(default)]
    max_flip_percentile: BTreeMap<String, f64>,
    #[serde(default)]
    ignore: Vec<[u32; 4]>,
    mask: Option<PathBuf>,
}

#[derive(Debug, Clone)]
struct Entry {
    pattern: glob::Pattern,
    raw: RawEntry,
}

/// A parsed `golden.toml`.
#[derive(Debug, Clone)]
pub struct GoldenSettings {
    /// The file.
    pub path: PathBuf,
    entries: Vec<Entry>,
}

/// What applies to one golden.
#[derive(Debug, Clone, PartialEq)]
pub struct Resolved {
    /// The tolerance after every matching entry.
    pub tolerance: Tolerance,
    /// FLIP limits; None when no entry sets one.
    pub flip: Option<FlipLimits>,
    /// Rectangles `[x, y, w, h]`.
    pub ignore: Vec<[u32; 4]>,
    /// Mask files (absolute or relative to the working directory).
    pub masks: Vec<PathBuf>,
}

impl GoldenSettings {
    /// Reads and checks `path`. Errors name the file, line and column.
    pub fn load(path: &Path) -> Result<GoldenSettings, DiffError> {
        let text = std::fs::read_to_string(path).map_err(|source| DiffError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        let located = |span: Option<std::ops::Range<usize>>, msg: String| {
            let e = match span {
                Some(s) => SourceError::at(path, &text, s, msg),
                None => SourceError::whole_file(path, msg),
            };
            DiffError::Settings(Box::new(e.with_help(
                "see the golden.toml section of the README: [[golden]] tables with match = \"GLOB\"",
            )))
        };
        let raw: RawFile =
            toml::from_str(&text).map_err(|e| located(e.span(), e.message().to_string()))?;
        let at = |needle: &str| text.find(needle).map(|i| i..i + needle.len());
        let mut entries = Vec::new();
        for r in raw.golden {
            let pattern = glob::Pattern::new(&r.pattern).map_err(|e| {
                located(
                    at(&r.pattern),
                    format!("`{}` is not a glob: {e}", r.pattern),
                )
            })?;
            if let Some(b) = &r.blend {
                if b != "checkerboard" && b != "white" {
                    return Err(located(
                        at(b),
                        format!("blend `{b}`: use \"checkerboard\" or \"white\""),
                    ));
                }
            }
            let entry = Entry { pattern, raw: r };
            let resolved = entry.apply(Resolved::base(Tolerance::default()), path);
            resolved
                .tolerance
                .validate()
                .map_err(|m| located(at(&entry.raw.pattern), m.to_string()))?;
            if let Some(f) = &resolved.flip {
                f.validate()
                    .map_err(|m| located(at(&entry.raw.pattern), m.to_string()))?;
            }
            entries.push(entry);
        }
        Ok(GoldenSettings {
            path: path.to_path_buf(),
            entries,
        })
    }

    /// The nearest `golden.toml` in the golden's directory or above it, read.
    pub fn discover(golden: &Path) -> Result<Option<GoldenSettings>, DiffError> {
        let mut dir = golden.parent();
        while let Some(d) = dir {
            let candidate = d.join(SETTINGS_FILE);
            if candidate.is_file() {
                return GoldenSettings::load(&candidate).map(Some);
            }
            dir = d.parent();
        }
        Ok(None)
    }

    /// The settings for `golden` on top of `base`.
    #[must_use]
    pub fn resolve(&self, golden: &Path, base: Tolerance) -> Resolved {
        let root = self.path.parent().unwrap_or(Path::new(""));
        let rel = golden
            .strip_prefix(root)
            .unwrap_or(golden)
            .components()
            .map(|c| c.as_os_str().to_string_lossy().into_owned())
            .collect::<Vec<_>>()
            .join("/");
        self.entries
            .iter()
            .filter(|e| e.pattern.matches(&rel))
            .fold(Resolved::base(base), |r, e| e.apply(r, &self.path))
    }
}

impl Resolved {
    /// Only `tolerance`, nothing ignored.
    #[must_use]
    pub fn base(tolerance: Tolerance) -> Resolved {
        Resolved {
            tolerance,
            flip: None,
            ignore: Vec::new(),
            masks: Vec::new(),
        }
    }

    /// The ignored pixels of a `w × h` image (row-major), or None when nothing is ignored.
    /// A mask of another size is an error naming both sizes.
    pub fn ignored(&self, w: u32, h: u32) -> Result<Option<Vec<bool>>, DiffError> {
        if self.ignore.is_empty() && self.masks.is_empty() {
            return Ok(None);
        }
        let mut out = vec![false; w as usize * h as usize];
        for &[x, y, rw, rh] in &self.ignore {
            for yy in y.min(h)..y.saturating_add(rh).min(h) {
                for xx in x.min(w)..x.saturating_add(rw).min(w) {
                    out[(yy * w + xx) as usize] = true;
                }
            }
        }
        for m in &self.masks {
            let img: Image = read_png(m)?.image;
            if (img.width, img.height) != (w, h) {
                return Err(DiffError::MaskSize {
                    mask: m.clone(),
                    width: img.width,
                    height: img.height,
                    golden_width: w,
                    golden_height: h,
                });
            }
            let bpp = img.format.bytes_per_pixel();
            for (i, p) in img.pixels.chunks_exact(bpp).enumerate() {
                out[i] |= p[..3].iter().any(|&c| c >= 128);
            }
        }
        Ok(Some(out))
    }
}

impl Entry {
    fn apply(&self, mut r: Resolved, file: &Path) -> Resolved {
        let e = &self.raw;
        let t = &mut r.tolerance;
        t.threshold = e.threshold.unwrap_or(t.threshold);
        t.count_aa = e.count_aa.unwrap_or(t.count_aa);
        if e.max_delta.is_some() {
            t.max_delta = e.max_delta;
        }
        if e.max_diff_pixels.is_some() {
            t.max_diff_pixels = e.max_diff_pixels;
        }
        if e.max_diff_ratio.is_some() {
            t.max_diff_ratio = e.max_diff_ratio;
        }
        match e.blend.as_deref() {
            Some("white") => t.blend = Blend::White,
            Some("checkerboard") => t.blend = Blend::Checkerboard,
            _ => {}
        }
        if e.max_flip_mean.is_some() || !e.max_flip_percentile.is_empty() {
            let f = r.flip.get_or_insert_with(FlipLimits::default);
            if e.max_flip_mean.is_some() {
                f.max_mean = e.max_flip_mean;
            }
            for (p, &x) in &e.max_flip_percentile {
                // Keys that are not numbers become NaN and are refused by validate().
                f.max_percentiles
                    .push((p.trim_start_matches('p').parse().unwrap_or(f64::NAN), x));
            }
        }
        r.ignore.extend(e.ignore.iter().copied());
        if let Some(m) = &e.mask {
            r.masks.push(file.parent().unwrap_or(Path::new("")).join(m));
        }
        r
    }
}

/// Paints ignored pixels of a diff image (RGB) with diagonal hatching: stripes of
/// [`HATCH`] where `(x + y) mod 6 < 2`, the faded grey elsewhere.
pub fn hatch(diff: &mut Image, ignored: &[bool]) {
    let w = diff.width as usize;
    for (i, &ign) in ignored.iter().enumerate() {
        if ign && (i % w + i / w) % 6 < 2 {
            diff.pixels[i * 3..i * 3 + 3].copy_from_slice(&HATCH);
        }
    }
}

/// The colour of the hatching over ignored regions in diff images.
pub const HATCH: [u8; 3] = [90, 110, 200];

/// `actual` with every ignored pixel replaced by the expected one (same size; an RGB
/// expected pixel goes into RGBA as opaque, an RGBA one into RGB without its alpha).
#[must_use]
pub fn masked(expected: &Image, actual: &Image, ignored: &[bool]) -> Image {
    let mut out = actual.clone();
    let (be, ba) = (
        expected.format.bytes_per_pixel(),
        actual.format.bytes_per_pixel(),
    );
    for (i, _) in ignored.iter().enumerate().filter(|(_, &g)| g) {
        let src = &expected.pixels[i * be..(i + 1) * be];
        let px = [src[0], src[1], src[2], if be == 4 { src[3] } else { 255 }];
        out.pixels[i * ba..(i + 1) * ba].copy_from_slice(&px[..ba]);
    }
    out
}

/// What a settings-aware comparison found.
#[derive(Debug, Clone)]
pub(crate) struct Compared {
    pub diff: PixelDiff,
    pub image: Option<Image>,
    /// FLIP statistics and the limits they break, when FLIP limits apply.
    pub flip: Option<(FlipStats, Vec<String>)>,
}

/// Compares under `r`: ignored pixels count as equal and are hatched in the diff image;
/// FLIP runs when `r` has FLIP limits.
pub(crate) fn compare_resolved(
    expected: &Image,
    actual: &Image,
    r: &Resolved,
) -> Result<Result<Compared, SizeMismatch>, DiffError> {
    if (expected.width, expected.height) != (actual.width, actual.height) {
        return Ok(Err(SizeMismatch {
            expected: (expected.width, expected.height),
            actual: (actual.width, actual.height),
        }));
    }
    let ignored = r.ignored(expected.width, expected.height)?;
    let owned;
    let actual = match &ignored {
        Some(ign) => {
            owned = masked(expected, actual, ign);
            &owned
        }
        None => actual,
    };
    let (diff, mut image) =
        compare_images(expected, actual, &r.tolerance, true).expect("sizes were checked above");
    if let (Some(img), Some(ign)) = (image.as_mut(), &ignored) {
        hatch(img, ign);
    }
    let flip = r.flip.as_ref().map(|limits| {
        let mut map = flip_ldr(expected, actual, DEFAULT_PPD).expect("sizes were checked above");
        if let Some(ign) = &ignored {
            for (e, _) in map.errors.iter_mut().zip(ign).filter(|(_, &g)| g) {
                *e = 0.0;
            }
        }
        let stats = map.stats();
        let broken = limits.broken(&stats);
        (stats, broken)
    });
    Ok(Ok(Compared { diff, image, flip }))
}
