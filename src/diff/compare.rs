//! Comparing two decoded images: counts, the largest distance and the diff image.
//!
//! # Design, and the cost of the simple version
//!
//! pixelmatch walks every pixel in one loop: compare, and either classify or paint the
//! faded grey. Here rows are handed to rayon in bands of [`BAND_ROWS`] rows; each band reads
//! its rows (and, for the antialiasing test, the rows above and below) from both images and
//! writes only its own rows of the diff image, so bands share no mutable state and the
//! result does not depend on the thread count (counts are sums, the largest distance is a
//! maximum; a property test checks the bands against the plain loop). Inside a band, a row
//! is first painted grey in one tight loop; then, unless the two rows are byte-identical,
//! equal runs are skipped 32 bytes at a time and only differing pixels get the YIQ
//! arithmetic; the neighbourhood test runs only for pixels over the threshold.
//!
//! Measured on W3 (1920×1080, 1 % changed), one thread: the plain loop took 2.0 ms counting
//! and 7.8 ms painting the diff image; this layout 1.1 ms and 5.8 ms (most of that is
//! writing 6 MB of fresh pages). Decoding the two PNGs costs more than the comparison.

use std::borrow::Cow;

use rayon::prelude::*;

use super::pixel::{
    antialiased, channel_gap, color_delta_on, faded_grey, is_edge, Blend, View, MAX_YIQ_DELTA,
};
use crate::{Image, PixelFormat};

/// Rows per rayon task.
const BAND_ROWS: usize = 16;

/// Colour of a pixel that differs (and counts) in the diff image.
pub const DIFF_RED: [u8; 3] = [255, 0, 0];
/// Colour of a pixel that differs only by antialiasing (not counted) in the diff image.
pub const AA_YELLOW: [u8; 3] = [255, 255, 0];

/// How much two images may differ and still match: the per-pixel threshold, whether
/// antialiasing counts, and limits on the number of differing pixels.
///
/// A pair matches when `different ≤ allowed_pixels(total)`. With both limits set the
/// stricter one applies (as Playwright's `maxDiffPixels` / `maxDiffPixelRatio`); with
/// neither, no pixel may differ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Matching threshold in `[0, 1]`: two pixels differ when their YIQ distance
    /// `√(|ΔE²| / 35215)` is above it. 0 flags any change; 0.1 (pixelmatch's default) lets
    /// through changes a person barely sees.
    pub threshold: f64,
    /// Count antialiasing-only differences as differences (pixelmatch's `includeAA`).
    /// When false (the default) they are detected, drawn yellow and not counted.
    pub count_aa: bool,
    /// At most this many pixels may differ.
    pub max_diff_pixels: Option<u64>,
    /// At most this fraction (`[0, 1]`) of the pixels may differ.
    pub max_diff_ratio: Option<f64>,
    /// A tolerance in levels: a pixel also differs when any channel (R, G, B or alpha,
    /// 0–255) differs by more than `N`, whatever its YIQ distance. With it set, the
    /// antialiasing test is kept only for *edge* pixels (see [`Tolerance::for_renders`]).
    pub max_delta: Option<u8>,
    /// What translucent pixels are blended on before the YIQ comparison (pixelmatch 7's
    /// checkerboard by default).
    pub blend: Blend,
}

impl Default for Tolerance {
    fn default() -> Self {
        Tolerance {
            threshold: 0.1,
            count_aa: false,
            max_diff_pixels: None,
            max_diff_ratio: None,
            max_delta: None,
            blend: Blend::Checkerboard,
        }
    }
}

impl Tolerance {
    /// The tolerance for images flipbook rendered itself (its own goldens, and
    /// `flipbook check`): pixelmatch's threshold 0.1 **and** `max_delta = 1`, no pixel
    /// allowed to differ.
    ///
    /// Renders are deterministic; a last-bit difference of floating point on another CPU
    /// moves a value by at most one level, so any channel moving by 2 or more is a real
    /// change (a shading term, a light, a colour). The antialiasing exemption then applies
    /// only to edge pixels: pixels with an 8-neighbour, in either image, more than
    /// `EDGE_CONTRAST` away in YIQ distance. A uniform shading change on a smooth
    /// surface is never "antialiasing".
    #[must_use]
    pub fn for_renders() -> Self {
        Tolerance {
            max_delta: Some(1),
            ..Tolerance::default()
        }
    }

    /// How many of `total` pixels may differ: the smaller of the two limits (0 without any).
    #[must_use]
    pub fn allowed_pixels(&self, total: u64) -> u64 {
        let by_ratio = self
            .max_diff_ratio
            .map(|r| (r.clamp(0.0, 1.0) * total as f64).floor() as u64);
        match (self.max_diff_pixels, by_ratio) {
            (Some(a), Some(b)) => a.min(b),
            (Some(a), None) | (None, Some(a)) => a,
            (None, None) => 0,
        }
    }

    /// True when the comparison is within the limits.
    #[must_use]
    pub fn accepts(&self, diff: &PixelDiff) -> bool {
        diff.different <= self.allowed_pixels(diff.total())
    }

    /// Checks the ranges: threshold and ratio finite and in `[0, 1]`.
    pub fn validate(&self) -> Result<(), ToleranceError> {
        if !(0.0..=1.0).contains(&self.threshold) {
            return Err(ToleranceError::Threshold(self.threshold));
        }
        if let Some(r) = self.max_diff_ratio {
            if !(0.0..=1.0).contains(&r) {
                return Err(ToleranceError::Ratio(r));
            }
        }
        Ok(())
    }
}

/// A [`Tolerance`] outside its ranges.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ToleranceError {
    /// The YIQ threshold is outside `[0, 1]`.
    #[error("threshold {0} is outside [0, 1]: 0 flags any change, 0.1 is the usual value")]
    Threshold(f64),
    /// The largest allowed fraction of differing pixels is outside `[0, 1]`.
    #[error("max-diff-ratio {0} is outside [0, 1]: it is a fraction of the pixels (0.01 = 1 %)")]
    Ratio(f64),
}

/// What the comparison of two same-sized images found.
#[derive(Debug, Clone, PartialEq)]
pub struct PixelDiff {
    /// Width of both images, in pixels.
    pub width: u32,
    /// Height of both images, in pixels.
    pub height: u32,
    /// Pixels over the threshold that count (not antialiasing, or antialiasing counted).
    pub different: u64,
    /// Pixels over the threshold classed as antialiasing and not counted.
    pub antialiased: u64,
    /// The largest distance of any pixel, `√(|ΔE²| / 35215)` in `[0, 1]` (same scale as the
    /// threshold; 0 when the images are identical).
    pub max_distance: f64,
    /// The largest difference of any channel of any pixel, in levels (0–255).
    pub max_channel_delta: u8,
}

impl PixelDiff {
    /// `width × height`.
    #[must_use]
    pub fn total(&self) -> u64 {
        u64::from(self.width) * u64::from(self.height)
    }

    /// `different / total` (0 for an empty image).
    #[must_use]
    pub fn ratio(&self) -> f64 {
        let total = self.total();
        if total == 0 {
            0.0
        } else {
            self.different as f64 / total as f64
        }
    }

    /// True when some pixel is over the threshold (counted or antialiasing).
    #[must_use]
    pub fn any_over_threshold(&self) -> bool {
        self.different + self.antialiased > 0
    }
}

/// Sizes that do not match: the images cannot be compared pixel by pixel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SizeMismatch {
    /// `(width, height)` of the expected image.
    pub expected: (u32, u32),
    /// `(width, height)` of the actual image.
    pub actual: (u32, u32),
}

#[derive(Debug, Clone, Copy, Default)]
struct Counts {
    different: u64,
    antialiased: u64,
    max_delta: f64,
    max_levels: u8,
}

impl Counts {
    fn merge(self, o: Counts) -> Counts {
        Counts {
            different: self.different + o.different,
            antialiased: self.antialiased + o.antialiased,
            max_delta: self.max_delta.max(o.max_delta),
            max_levels: self.max_levels.max(o.max_levels),
        }
    }
}

/// The per-pixel rule derived from a [`Tolerance`].
#[derive(Debug, Clone, Copy)]
struct Rule {
    /// Squared YIQ bound, `35215·threshold²`.
    max_yiq: f64,
    count_aa: bool,
    max_levels: Option<u8>,
    blend: Blend,
}

/// Compares `actual` with `expected` pixel by pixel (pixelmatch's algorithm, see
/// [`color_delta`](super::pixel::color_delta)). With `diff_image`, also paints the diff image
/// (RGB, same size): counted pixels [`DIFF_RED`], antialiasing [`AA_YELLOW`], all others the
/// expected image in faded grey.
///
/// Images of different pixel formats are compared as RGBA (RGB reads as opaque).
pub fn compare_images(
    expected: &Image,
    actual: &Image,
    opts: &Tolerance,
    diff_image: bool,
) -> Result<(PixelDiff, Option<Image>), SizeMismatch> {
    if (expected.width, expected.height) != (actual.width, actual.height) {
        return Err(SizeMismatch {
            expected: (expected.width, expected.height),
            actual: (actual.width, actual.height),
        });
    }
    let (w, h) = (expected.width as usize, expected.height as usize);
    let rule = Rule {
        max_yiq: MAX_YIQ_DELTA * opts.threshold * opts.threshold,
        count_aa: opts.count_aa,
        max_levels: opts.max_delta,
        blend: opts.blend,
    };
    let mut out = diff_image.then(|| vec![0u8; w * h * 3]);

    let counts = if expected.format == actual.format {
        match expected.format {
            PixelFormat::Rgb8 => run::<3>(
                &expected.pixels,
                &actual.pixels,
                w,
                h,
                rule,
                out.as_deref_mut(),
            ),
            PixelFormat::Rgba8 => run::<4>(
                &expected.pixels,
                &actual.pixels,
                w,
                h,
                rule,
                out.as_deref_mut(),
            ),
        }
    } else {
        let a = to_rgba(expected);
        let b = to_rgba(actual);
        run::<4>(&a, &b, w, h, rule, out.as_deref_mut())
    };

    let diff = PixelDiff {
        width: expected.width,
        height: expected.height,
        different: counts.different,
        antialiased: counts.antialiased,
        max_distance: (counts.max_delta / MAX_YIQ_DELTA).sqrt().min(1.0),
        max_channel_delta: counts.max_levels,
    };
    let image = out.map(|pixels| Image {
        width: expected.width,
        height: expected.height,
        format: PixelFormat::Rgb8,
        pixels,
    });
    Ok((diff, image))
}

/// The pixels as RGBA (borrowed when they already are).
fn to_rgba(img: &Image) -> Cow<'_, [u8]> {
    match img.format {
        PixelFormat::Rgba8 => Cow::Borrowed(&img.pixels),
        PixelFormat::Rgb8 => Cow::Owned(
            img.pixels
                .chunks_exact(3)
                .flat_map(|p| [p[0], p[1], p[2], 255])
                .collect(),
        ),
    }
}

fn run<const B: usize>(
    a: &[u8],
    b: &[u8],
    w: usize,
    h: usize,
    rule: Rule,
    out: Option<&mut [u8]>,
) -> Counts {
    let va = View::<B> {
        px: a,
        width: w,
        height: h,
        blend: rule.blend,
    };
    let vb = View::<B> {
        px: b,
        width: w,
        height: h,
        blend: rule.blend,
    };
    if w == 0 || h == 0 {
        return Counts::default();
    }
    let band = |y0: usize, out: Option<&mut [u8]>| -> Counts {
        let y1 = (y0 + BAND_ROWS).min(h);
        let mut total = Counts::default();
        let mut out = out;
        for y in y0..y1 {
            let row_out = out
                .as_deref_mut()
                .map(|o| &mut o[(y - y0) * w * 3..(y - y0 + 1) * w * 3]);
            total = total.merge(row::<B>(&va, &vb, y, rule, row_out));
        }
        total
    };
    match out {
        Some(out) => out
            .par_chunks_mut(w * 3 * BAND_ROWS)
            .enumerate()
            .map(|(k, chunk)| band(k * BAND_ROWS, Some(chunk)))
            .reduce(Counts::default, Counts::merge),
        None => (0..h.div_ceil(BAND_ROWS))
            .into_par_iter()
            .map(|k| band(k * BAND_ROWS, None))
            .reduce(Counts::default, Counts::merge),
    }
}

/// One row: pixelmatch's main loop body for every pixel of row `y`.
#[inline]
fn row<const B: usize>(
    a: &View<'_, B>,
    b: &View<'_, B>,
    y: usize,
    rule: Rule,
    out: Option<&mut [u8]>,
) -> Counts {
    let w = a.width;
    let (ra, rb) = (a.row(y), b.row(y));
    let mut c = Counts::default();
    let mut out = out;
    // Grey first (a tight loop over the row), then only the differing pixels are visited.
    if let Some(o) = out.as_deref_mut() {
        grey_row::<B>(ra, o);
    }
    if ra == rb {
        return c;
    }
    let mut from = 0;
    while let Some(byte) = next_mismatch(ra, rb, from) {
        let x = byte / B;
        from = (x + 1) * B;
        let i = y * w + x;
        let (pa, pb) = (a.rgba(i), b.rgba(i));
        let delta = color_delta_on(pa, pb, rule.blend.background(i)).abs();
        let levels = channel_gap(pa, pb);
        c.max_delta = c.max_delta.max(delta);
        c.max_levels = c.max_levels.max(levels);
        let over_levels = rule.max_levels.is_some_and(|n| levels > n);
        if delta <= rule.max_yiq && !over_levels {
            continue;
        }
        // With a level tolerance, only edge pixels may be excused as antialiasing.
        let may_be_aa = !rule.count_aa && (rule.max_levels.is_none() || is_edge(a, b, x, y));
        let colour = if may_be_aa && (antialiased(a, b, x, y) || antialiased(b, a, x, y)) {
            c.antialiased += 1;
            AA_YELLOW
        } else {
            c.different += 1;
            DIFF_RED
        };
        if let Some(o) = out.as_deref_mut() {
            o[x * 3..x * 3 + 3].copy_from_slice(&colour);
        }
    }
    c
}

/// The first index `≥ from` where `a` and `b` differ: 32 bytes at a time over equal runs.
#[inline]
fn next_mismatch(a: &[u8], b: &[u8], from: usize) -> Option<usize> {
    const CHUNK: usize = 32;
    let n = a.len().min(b.len());
    let mut i = from;
    while i + CHUNK <= n {
        let ca: &[u8; CHUNK] = a[i..i + CHUNK].try_into().ok()?;
        let cb: &[u8; CHUNK] = b[i..i + CHUNK].try_into().ok()?;
        if ca != cb {
            break;
        }
        i += CHUNK;
    }
    (i..n).find(|&k| a[k] != b[k])
}

/// Paints a row of the expected image in faded grey.
#[inline]
fn grey_row<const B: usize>(src: &[u8], out: &mut [u8]) {
    for (p, o) in src.chunks_exact(B).zip(out.chunks_exact_mut(3)) {
        let a = if B == 4 { p[3] } else { 255 };
        let g = faded_grey([p[0], p[1], p[2], a]);
        o.copy_from_slice(&[g, g, g]);
    }
}

#[cfg(test)]
#[path = "compare_tests.rs"]
mod tests;
