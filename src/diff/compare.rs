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
    /// [`EDGE_CONTRAST`] away in YIQ distance. A uniform shading change on a smooth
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
    pub fn validate(&self) -> Result<(), String> {
        if !(0.0..=1.0).contains(&self.threshold) {
            return Err(format!(
                "threshold {} is outside [0, 1]: 0 flags any change, 0.1 is the usual value",
                self.threshold
            ));
        }
        if let Some(r) = self.max_diff_ratio {
            if !(0.0..=1.0).contains(&r) {
                return Err(format!(
                    "max-diff-ratio {r} is outside [0, 1]: it is a fraction of the pixels (0.01 = 1 %)"
                ));
            }
        }
        Ok(())
    }
}

/// What the comparison of two same-sized images found.
#[derive(Debug, Clone, PartialEq)]
pub struct PixelDiff {
    pub width: u32,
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
    pub expected: (u32, u32),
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
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn rgb(w: u32, h: u32, f: impl Fn(u32, u32) -> [u8; 3]) -> Image {
        Image::from_fn_rgb(w, h, f)
    }

    /// A smooth gradient: no two neighbours equal, like a rendered background.
    fn gradient(x: u32, y: u32) -> [u8; 3] {
        [(40 + 3 * x) as u8, (60 + 2 * y) as u8, (120 + x + y) as u8]
    }

    fn px(img: &Image, x: u32, y: u32) -> [u8; 3] {
        let i = ((y * img.width + x) * 3) as usize;
        [img.pixels[i], img.pixels[i + 1], img.pixels[i + 2]]
    }

    fn diff(a: &Image, b: &Image, tol: &Tolerance) -> (PixelDiff, Image) {
        let (d, img) = compare_images(a, b, tol, true).unwrap();
        (d, img.unwrap())
    }

    /// A vertical edge between black (left) and white (right) at x = `edge` (in pixels),
    /// each pixel the exact coverage of its square.
    fn edge(edge: f64) -> Image {
        rgb(12, 6, |x, _| {
            let cover = (x as f64 + 1.0 - edge).clamp(0.0, 1.0);
            let v = (255.0 * cover).round() as u8;
            [v, v, v]
        })
    }

    #[test]
    fn identical_images_match_and_paint_only_grey() {
        let a = rgb(37, 21, gradient);
        let (d, img) = diff(&a, &a.clone(), &Tolerance::default());
        assert_eq!((d.different, d.antialiased, d.max_distance), (0, 0, 0.0));
        assert!(Tolerance::default().accepts(&d));
        for y in 0..21 {
            for x in 0..37 {
                let [r, g, b] = gradient(x, y);
                let grey = faded_grey([r, g, b, 255]);
                assert_eq!(px(&img, x, y), [grey; 3], "({x}, {y})");
            }
        }
    }

    #[test]
    fn one_strongly_changed_pixel_is_found_and_counted() {
        let a = rgb(40, 40, gradient);
        let mut b = a.clone();
        let i = ((17 * 40 + 23) * 3) as usize;
        b.pixels[i..i + 3].copy_from_slice(&[255, 0, 255]);
        let (d, img) = diff(&a, &b, &Tolerance::default());
        assert_eq!((d.different, d.antialiased), (1, 0), "{d:?}");
        assert!(d.max_distance > 0.3, "{d:?}");
        assert_eq!(px(&img, 23, 17), DIFF_RED);
        let reds = img.pixels.chunks(3).filter(|p| *p == DIFF_RED).count();
        assert_eq!(reds, 1);
        assert!(!Tolerance::default().accepts(&d));
    }

    #[test]
    fn sub_pixel_shift_of_an_antialiased_edge_is_antialiasing() {
        // The edge moves from x = 5.3 to x = 5.7: only column 5 changes (77 → 179), a
        // ramp pixel between flat black and flat white.
        let (a, b) = (edge(5.3), edge(5.7));
        let (d, img) = diff(&a, &b, &Tolerance::default());
        assert_eq!((d.different, d.antialiased), (0, 6), "{d:?}");
        for y in 0..6 {
            assert_eq!(px(&img, 5, y), AA_YELLOW);
        }
        assert!(Tolerance::default().accepts(&d));
        // Counted on request.
        let count = Tolerance {
            count_aa: true,
            ..Tolerance::default()
        };
        let (d, img) = diff(&a, &b, &count);
        assert_eq!((d.different, d.antialiased), (6, 0), "{d:?}");
        assert_eq!(px(&img, 5, 3), DIFF_RED);
    }

    #[test]
    fn a_hard_edge_moved_by_a_whole_pixel_is_a_real_difference() {
        // No ramp: column 5 turns from black to white with flat neighbours on both sides.
        let (a, b) = (edge(6.0), edge(5.0));
        let (d, _) = diff(&a, &b, &Tolerance::default());
        assert_eq!((d.different, d.antialiased), (6, 0), "{d:?}");
    }

    #[test]
    fn threshold_is_the_normalised_yiq_distance() {
        // Grey 100 → 110: ΔY = 10·(sum of luma weights), ΔI ≈ ΔQ ≈ 0, so the distance is
        // √(0.5053·ΔY² / 35215) ≈ 0.03788.
        let a = rgb(8, 8, |_, _| [100, 100, 100]);
        let b = rgb(
            8,
            8,
            |x, y| if (x, y) == (4, 4) { [110; 3] } else { [100; 3] },
        );
        let dy = 10.0 * (0.298_895_31 + 0.586_622_47 + 0.114_482_23);
        let expect = (0.5053 * dy * dy / MAX_YIQ_DELTA).sqrt();
        let at = |t: f64| {
            let tol = Tolerance {
                threshold: t,
                ..Tolerance::default()
            };
            compare_images(&a, &b, &tol, false).unwrap().0
        };
        let d = at(0.1);
        assert!(
            (d.max_distance - expect).abs() < 1e-6,
            "{} vs {expect}",
            d.max_distance
        );
        assert_eq!(d.different, 0, "0.038 is under 0.1");
        assert_eq!(at(expect - 1e-4).different, 1);
        assert_eq!(at(expect + 1e-4).different, 0);
        assert_eq!(at(0.0).different, 1, "threshold 0 flags any change");
    }

    #[test]
    fn max_delta_counts_changes_the_yiq_threshold_lets_through() {
        // A uniform +2 levels on a smooth gradient: YIQ distance ≈ 0.0076, far under 0.1.
        let a = rgb(30, 20, gradient);
        let b = rgb(30, 20, |x, y| gradient(x, y).map(|v| v + 2));
        let at = |max_delta| {
            let tol = Tolerance {
                max_delta,
                ..Tolerance::default()
            };
            compare_images(&a, &b, &tol, false).unwrap().0
        };
        let loose = at(None);
        assert_eq!((loose.different, loose.antialiased), (0, 0));
        assert_eq!(loose.max_channel_delta, 2);
        assert_eq!(at(Some(1)).different, 600, "every pixel moved by 2 > 1");
        assert_eq!(at(Some(2)).different, 0, "2 is within 2");
        assert_eq!(Tolerance::for_renders().max_delta, Some(1));
        // One channel suffices, and the YIQ test still applies on its own.
        let c = rgb(30, 20, |x, y| {
            let [r, g, b] = gradient(x, y);
            if (x, y) == (5, 5) {
                [r, g, b + 9]
            } else {
                [r, g, b]
            }
        });
        let d = compare_images(&a, &c, &Tolerance::for_renders(), false)
            .unwrap()
            .0;
        assert_eq!((d.different, d.max_channel_delta), (1, 9));
    }

    #[test]
    fn with_max_delta_antialiasing_is_excused_only_on_edges() {
        // The sub-pixel edge shift stays antialiasing (black and white either side)...
        let (a, b) = (edge(5.3), edge(5.7));
        let (d, _) = diff(&a, &b, &Tolerance::for_renders());
        assert_eq!((d.different, d.antialiased), (0, 6), "{d:?}");
        // ...but a small-contrast ramp whose middle moves is a real change at max-delta 1,
        // while pixelmatch's detector alone calls it antialiasing.
        let ramp = |mid: u8| {
            rgb(12, 6, move |x, _| match x {
                0..=4 => [100; 3],
                5 => [mid; 3],
                _ => [110; 3],
            })
        };
        let (a, b) = (ramp(103), ramp(107));
        let plain = Tolerance {
            threshold: 0.0,
            ..Tolerance::default()
        };
        let (d, _) = diff(&a, &b, &plain);
        assert_eq!((d.different, d.antialiased), (0, 6), "{d:?}");
        let strict = Tolerance {
            threshold: 0.0,
            ..Tolerance::for_renders()
        };
        let (d, _) = diff(&a, &b, &strict);
        assert_eq!((d.different, d.antialiased), (6, 0), "{d:?}");
    }

    #[test]
    fn limits_take_the_stricter_and_default_to_zero() {
        // 10×10 image, 10 isolated strongly changed pixels on a flat background.
        let a = rgb(10, 10, |_, _| [128; 3]);
        let b = rgb(10, 10, |x, y| if x == y { [0, 255, 0] } else { [128; 3] });
        let d = compare_images(&a, &b, &Tolerance::default(), false)
            .unwrap()
            .0;
        assert_eq!(d.different, 10);
        assert!((d.ratio() - 0.1).abs() < 1e-12);
        let tol = |n: Option<u64>, r: Option<f64>| Tolerance {
            max_diff_pixels: n,
            max_diff_ratio: r,
            ..Tolerance::default()
        };
        assert!(!tol(None, None).accepts(&d));
        assert!(tol(Some(10), None).accepts(&d));
        assert!(!tol(Some(9), None).accepts(&d));
        assert!(tol(None, Some(0.1)).accepts(&d));
        assert!(!tol(None, Some(0.09)).accepts(&d));
        assert!(!tol(Some(100), Some(0.09)).accepts(&d), "ratio is stricter");
        assert!(!tol(Some(9), Some(0.5)).accepts(&d), "count is stricter");
        assert_eq!(tol(Some(7), Some(0.05)).allowed_pixels(100), 5);
    }

    #[test]
    fn out_of_range_tolerances_are_refused() {
        for t in [-0.1, 1.5, f64::NAN] {
            let tol = Tolerance {
                threshold: t,
                ..Tolerance::default()
            };
            assert!(tol.validate().is_err(), "{t}");
        }
        let tol = Tolerance {
            max_diff_ratio: Some(2.0),
            ..Tolerance::default()
        };
        assert!(tol.validate().unwrap_err().contains("max-diff-ratio"));
    }

    #[test]
    fn size_mismatch_is_reported_not_compared() {
        let e = compare_images(
            &rgb(4, 3, gradient),
            &rgb(3, 4, gradient),
            &Tolerance::default(),
            true,
        )
        .unwrap_err();
        assert_eq!((e.expected, e.actual), ((4, 3), (3, 4)));
    }

    #[test]
    fn rgb_equals_opaque_rgba() {
        let a = rgb(9, 7, gradient);
        let b = Image {
            format: PixelFormat::Rgba8,
            pixels: a
                .pixels
                .chunks(3)
                .flat_map(|p| [p[0], p[1], p[2], 255])
                .collect(),
            ..a.clone()
        };
        let (d, _) = diff(&a, &b, &Tolerance::default());
        assert_eq!((d.different, d.antialiased, d.max_distance), (0, 0, 0.0));
    }

    /// pixelmatch's main loop, written plainly: no bands, no fast paths.
    fn reference(a: &Image, b: &Image, tol: &Tolerance) -> (u64, u64) {
        let (w, h) = (a.width as usize, a.height as usize);
        let va = View::<3> {
            px: &a.pixels,
            width: w,
            height: h,
            blend: tol.blend,
        };
        let vb = View::<3> {
            px: &b.pixels,
            width: w,
            height: h,
            blend: tol.blend,
        };
        let max = MAX_YIQ_DELTA * tol.threshold * tol.threshold;
        let (mut diff, mut aa) = (0, 0);
        for y in 0..h {
            for x in 0..w {
                let i = y * w + x;
                let (pa, pb) = (va.rgba(i), vb.rgba(i));
                let levels = (0..4).map(|k| pa[k].abs_diff(pb[k])).max().unwrap();
                let over_levels = tol.max_delta.is_some_and(|n| levels > n);
                if color_delta_on(pa, pb, tol.blend.background(i)).abs() > max || over_levels {
                    let edge = tol.max_delta.is_none() || is_edge(&va, &vb, x, y);
                    if !tol.count_aa
                        && edge
                        && (antialiased(&va, &vb, x, y) || antialiased(&vb, &va, x, y))
                    {
                        aa += 1;
                    } else {
                        diff += 1;
                    }
                }
            }
        }
        (diff, aa)
    }

    /// Random images made of few colours, so that equal neighbours (and with them the
    /// antialiasing verdicts) are common; taller than a band so band edges are crossed.
    fn arb_pair() -> impl Strategy<Value = (Image, Image)> {
        (1u32..24, 1u32..40).prop_flat_map(|(w, h)| {
            let n = (w * h) as usize;
            (
                proptest::collection::vec(0u8..5, n),
                proptest::collection::vec(0u8..5, n),
                proptest::collection::vec(proptest::bool::weighted(0.2), n),
            )
                .prop_map(move |(ca, cb, change)| {
                    let pal = |c: u8| -> [u8; 3] {
                        [
                            [0, 0, 0],
                            [255, 255, 255],
                            [128, 128, 128],
                            [200, 40, 40],
                            [130, 127, 129],
                        ][c as usize]
                    };
                    let a = rgb(w, h, |x, y| pal(ca[(y * w + x) as usize]));
                    let b = rgb(w, h, |x, y| {
                        let i = (y * w + x) as usize;
                        if change[i] {
                            pal(cb[i])
                        } else {
                            pal(ca[i])
                        }
                    });
                    (a, b)
                })
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        #[test]
        fn banded_parallel_compare_equals_the_plain_loop(
            (a, b) in arb_pair(),
            count_aa: bool,
            max_delta in proptest::option::of(0u8..130),
        ) {
            let tol = Tolerance { count_aa, max_delta, ..Tolerance::default() };
            let (d, img) = compare_images(&a, &b, &tol, true).unwrap();
            prop_assert_eq!((d.different, d.antialiased), reference(&a, &b, &tol));
            // Without the diff image: same counts.
            let (d2, none) = compare_images(&a, &b, &tol, false).unwrap();
            prop_assert!(none.is_none());
            prop_assert_eq!(&d, &d2);
            // The image shows exactly the counted pixels in red and the rest in yellow.
            let img = img.unwrap();
            let reds = img.pixels.chunks(3).filter(|p| *p == DIFF_RED).count() as u64;
            let yellows = img.pixels.chunks(3).filter(|p| *p == AA_YELLOW).count() as u64;
            prop_assert_eq!((reds, yellows), (d.different, d.antialiased));
        }

        #[test]
        fn comparison_is_symmetric((a, b) in arb_pair()) {
            let tol = Tolerance::default();
            let ab = compare_images(&a, &b, &tol, false).unwrap().0;
            let ba = compare_images(&b, &a, &tol, false).unwrap().0;
            prop_assert_eq!(ab, ba);
        }
    }

    #[test]
    fn result_does_not_depend_on_the_thread_count() {
        let a = rgb(300, 90, gradient);
        let b = rgb(300, 90, |x, y| {
            if (x / 7 + y / 5) % 11 == 0 {
                [250, 10, 10]
            } else {
                gradient(x, y)
            }
        });
        let tol = Tolerance::default();
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
            .install(|| compare_images(&a, &b, &tol, true).unwrap());
        let many = rayon::ThreadPoolBuilder::new()
            .num_threads(3)
            .build()
            .unwrap()
            .install(|| compare_images(&a, &b, &tol, true).unwrap());
        assert!(one.0.different > 0);
        assert_eq!(one, many);
    }
}
