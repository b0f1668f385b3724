//! The per-pixel metric and the antialiasing detector: a port of pixelmatch's YIQ
//! `colorDelta`, `antialiased` and `hasManySiblings` (mapbox/pixelmatch up to 7.x, ISC
//! licence; the 8.x line replaced YIQ by OKLab HyAB).
//!
//! Everything here works on one image *view* (`B` = 3 bytes a pixel for RGB, 4 for RGBA);
//! RGB pixels read as alpha 255. The loop orders, the strict comparisons and the
//! border handling follow pixelmatch exactly, because they decide which neighbour is "the
//! darkest" when two tie, and with it the antialiasing verdict.

/// The largest value of [`color_delta`] over all pairs of opaque colours (black against
/// white: `0.5053·255² + 0.299·0 + 0.1957·0`, rounded up by pixelmatch to 35215), so that a
/// threshold `t ∈ [0, 1]` becomes the squared bound `35215·t²`.
pub const MAX_YIQ_DELTA: f64 = 35215.0;

/// Rec. 601 luma weights used by pixelmatch (`Y = 0.29889531 R + 0.58662247 G + 0.11448223 B`).
const YR: f64 = 0.298_895_31;
const YG: f64 = 0.586_622_47;
const YB: f64 = 0.114_482_23;

/// What translucent pixels are blended against before they are compared.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Blend {
    /// pixelmatch 7's default (`checkerboard: true`): pixel `i` (row-major index) lies on
    /// `(48, 48 + 159·(⌊4i/φ⌋ mod 2), 48 + 159·(⌊4i/φ²⌋ mod 2))`, φ the golden ratio (its
    /// red term `48 + 159·(4i mod 2)` is always 48). A transparent image then differs from
    /// an opaque white one.
    #[default]
    Checkerboard,
    /// White (pixelmatch's `checkerboard: false`): transparent equals opaque white.
    White,
}

impl Blend {
    /// The background behind pixel index `i`.
    #[must_use]
    #[inline(always)]
    pub fn background(self, i: usize) -> [f64; 3] {
        match self {
            Blend::White => [255.0; 3],
            Blend::Checkerboard => {
                let k = (4 * i) as f64;
                let bit = |d: f64| (((k / d) as i64) % 2) as f64;
                [
                    48.0,
                    48.0 + 159.0 * bit(1.618_033_988_749_895),
                    48.0 + 159.0 * bit(2.618_033_988_749_895),
                ]
            }
        }
    }
}

/// A borrowed `width × height` image with `B` bytes a pixel, rows top to bottom, and the
/// background its translucent pixels are compared on.
#[derive(Debug, Clone, Copy)]
pub(crate) struct View<'a, const B: usize> {
    pub px: &'a [u8],
    pub width: usize,
    pub height: usize,
    pub blend: Blend,
}

impl<'a, const B: usize> View<'a, B> {
    /// `[r, g, b, a]` of pixel index `i` (alpha 255 for RGB).
    #[inline(always)]
    pub fn rgba(&self, i: usize) -> [u8; 4] {
        let p = &self.px[i * B..i * B + B];
        if B == 4 {
            [p[0], p[1], p[2], p[3]]
        } else {
            [p[0], p[1], p[2], 255]
        }
    }

    /// The pixel as one number, for the exact equality tests of `hasManySiblings`.
    #[inline(always)]
    fn key(&self, i: usize) -> u32 {
        u32::from_le_bytes(self.rgba(i))
    }

    /// Bytes of row `y`.
    #[inline(always)]
    pub fn row(&self, y: usize) -> &'a [u8] {
        &self.px[y * self.width * B..(y + 1) * self.width * B]
    }
}

/// Colour differences blended with the background `bg` for translucent pixels:
/// `d = (c₁·a₁ − c₂·a₂ − bg·(a₁ − a₂)) / 255`, which equals the difference of
/// `bg + (c − bg)·a/255` for each pixel (pixelmatch's blend).
#[inline(always)]
fn channel_deltas(p1: [u8; 4], p2: [u8; 4], bg: [f64; 3]) -> (f64, f64, f64) {
    let (r1, g1, b1, a1) = (p1[0] as f64, p1[1] as f64, p1[2] as f64, p1[3] as f64);
    let (r2, g2, b2, a2) = (p2[0] as f64, p2[1] as f64, p2[2] as f64, p2[3] as f64);
    if p1[3] < 255 || p2[3] < 255 {
        let da = a1 - a2;
        (
            (r1 * a1 - r2 * a2 - bg[0] * da) / 255.0,
            (g1 * a1 - g2 * a2 - bg[1] * da) / 255.0,
            (b1 * a1 - b2 * a2 - bg[2] * da) / 255.0,
        )
    } else {
        (r1 - r2, g1 - g2, b1 - b2)
    }
}

/// Squared perceptual distance between two pixels in YIQ space (Kotsarenko & Ramos,
/// "Measuring perceived color difference using YIQ NTSC transmission color space in mobile
/// applications", 2010):
///
/// `ΔE² = 0.5053·ΔY² + 0.299·ΔI² + 0.1957·ΔQ²`, with
/// `Y = 0.29889531 R + 0.58662247 G + 0.11448223 B`,
/// `I = 0.59597799 R − 0.27417610 G − 0.32180189 B`,
/// `Q = 0.21147017 R − 0.52261711 G + 0.31114694 B` (R, G, B in 0–255).
///
/// The result lies in `[0, 35215]`; like pixelmatch it is returned *negative* when the second
/// pixel is darker (`ΔY > 0`), so callers compare `|delta|`. Translucent pixels are
/// blended with white here; [`color_delta_on`] takes the background.
#[must_use]
#[inline]
pub fn color_delta(p1: [u8; 4], p2: [u8; 4]) -> f64 {
    color_delta_on(p1, p2, [255.0; 3])
}

/// [`color_delta`] with translucent pixels blended on `bg`.
#[must_use]
#[inline]
pub fn color_delta_on(p1: [u8; 4], p2: [u8; 4], bg: [f64; 3]) -> f64 {
    if p1 == p2 {
        return 0.0;
    }
    let (dr, dg, db) = channel_deltas(p1, p2, bg);
    let y = dr * YR + dg * YG + db * YB;
    let i = dr * 0.595_977_99 - dg * 0.274_176_10 - db * 0.321_801_89;
    let q = dr * 0.211_470_17 - dg * 0.522_617_11 + db * 0.311_146_94;
    let delta = 0.5053 * y * y + 0.299 * i * i + 0.1957 * q * q;
    if y > 0.0 {
        -delta
    } else {
        delta
    }
}

/// Brightness difference `Y(p1) − Y(p2)` (pixelmatch's `brightnessDelta`), translucent
/// pixels on white; [`brightness_delta_on`] takes the background.
#[must_use]
#[inline]
pub fn brightness_delta(p1: [u8; 4], p2: [u8; 4]) -> f64 {
    brightness_delta_on(p1, p2, [255.0; 3])
}

/// [`brightness_delta`] with translucent pixels blended on `bg`.
#[must_use]
#[inline]
pub fn brightness_delta_on(p1: [u8; 4], p2: [u8; 4], bg: [f64; 3]) -> f64 {
    if p1 == p2 {
        return 0.0;
    }
    let (dr, dg, db) = channel_deltas(p1, p2, bg);
    dr * YR + dg * YG + db * YB
}

/// Whether pixel `(x1, y1)` of `img` is likely antialiasing (V. Vyšniauskas, "Anti-aliased
/// pixel and intensity slope detector", 2009, as pixelmatch implements it):
///
/// among its 8 neighbours (pixels off the image count as one "equal" neighbour) it has at
/// most 2 of exactly its colour, at least one darker and one brighter; and the darkest or the
/// brightest of them has 3 or more equal neighbours in *both* images (it lies inside a flat
/// region, so the centre is a ramp between two flat regions).
pub(crate) fn antialiased<const B: usize>(
    img: &View<'_, B>,
    other: &View<'_, B>,
    x1: usize,
    y1: usize,
) -> bool {
    let (w, h) = (img.width, img.height);
    let x0 = x1.saturating_sub(1);
    let y0 = y1.saturating_sub(1);
    let x2 = (x1 + 1).min(w - 1);
    let y2 = (y1 + 1).min(h - 1);
    let centre = img.rgba(y1 * w + x1);
    // pixelmatch blends both pixels on the centre pixel's background.
    let bg = img.blend.background(y1 * w + x1);
    let mut zeroes = u32::from(x1 == x0 || x1 == x2 || y1 == y0 || y1 == y2);
    let (mut min, mut max) = (0.0f64, 0.0f64);
    let (mut min_x, mut min_y, mut max_x, mut max_y) = (0, 0, 0, 0);

    // pixelmatch walks columns outside, rows inside; ties keep the first one found.
    for x in x0..=x2 {
        for y in y0..=y2 {
            if x == x1 && y == y1 {
                continue;
            }
            let delta = brightness_delta_on(centre, img.rgba(y * w + x), bg);
            if delta == 0.0 {
                zeroes += 1;
                if zeroes > 2 {
                    return false;
                }
            } else if delta < min {
                min = delta;
                min_x = x;
                min_y = y;
            } else if delta > max {
                max = delta;
                max_x = x;
                max_y = y;
            }
        }
    }

    if min == 0.0 || max == 0.0 {
        return false;
    }
    (has_many_siblings(img, min_x, min_y) && has_many_siblings(other, min_x, min_y))
        || (has_many_siblings(img, max_x, max_y) && has_many_siblings(other, max_x, max_y))
}

/// Whether pixel `(x1, y1)` has 3 or more neighbours of exactly its colour (a pixel on the
/// image border starts with one).
pub(crate) fn has_many_siblings<const B: usize>(img: &View<'_, B>, x1: usize, y1: usize) -> bool {
    let (w, h) = (img.width, img.height);
    let x0 = x1.saturating_sub(1);
    let y0 = y1.saturating_sub(1);
    let x2 = (x1 + 1).min(w - 1);
    let y2 = (y1 + 1).min(h - 1);
    let val = img.key(y1 * w + x1);
    let mut zeroes = u32::from(x1 == x0 || x1 == x2 || y1 == y0 || y1 == y2);
    for x in x0..=x2 {
        for y in y0..=y2 {
            if x == x1 && y == y1 {
                continue;
            }
            zeroes += u32::from(val == img.key(y * w + x));
            if zeroes > 2 {
                return true;
            }
        }
    }
    false
}

/// The YIQ distance (`√(|ΔE²| / 35215)`, the threshold's scale) above which a neighbour
/// makes a pixel an *edge pixel*: 0.1, pixelmatch's default threshold.
pub const EDGE_CONTRAST: f64 = 0.1;

/// The largest difference of any channel, alpha included: `max |p1ᵢ − p2ᵢ|` in levels.
#[must_use]
#[inline(always)]
pub fn channel_gap(p1: [u8; 4], p2: [u8; 4]) -> u8 {
    (0..4).map(|k| p1[k].abs_diff(p2[k])).max().unwrap_or(0)
}

/// Whether `(x, y)` is an edge pixel: in `a` or in `b`, one of its 8 neighbours lies more
/// than [`EDGE_CONTRAST`] away from it (`|ΔE²| > 35215·0.1²`). On a smooth shaded surface
/// neighbours differ by a few levels, far below that; across a silhouette they do not.
pub(crate) fn is_edge<const B: usize>(
    a: &View<'_, B>,
    b: &View<'_, B>,
    x: usize,
    y: usize,
) -> bool {
    let bound = MAX_YIQ_DELTA * EDGE_CONTRAST * EDGE_CONTRAST;
    let (w, h) = (a.width, a.height);
    let i = y * w + x;
    for img in [a, b] {
        let centre = img.rgba(i);
        let bg = img.blend.background(i);
        for ny in y.saturating_sub(1)..=(y + 1).min(h - 1) {
            for nx in x.saturating_sub(1)..=(x + 1).min(w - 1) {
                if (nx, ny) != (x, y)
                    && color_delta_on(centre, img.rgba(ny * w + nx), bg).abs() > bound
                {
                    return true;
                }
            }
        }
    }
    false
}

/// Grey level of an unchanged pixel in the diff image: the expected pixel's luma faded
/// towards white, `⌊255 + (Y − 255)·0.1·a/255⌋` (pixelmatch's `drawGrayPixel` with alpha 0.1,
/// truncated as its byte buffer truncates, so the two diff images agree byte for byte).
#[must_use]
#[inline(always)]
pub fn faded_grey(p: [u8; 4]) -> u8 {
    let y = p[0] as f64 * YR + p[1] as f64 * YG + p[2] as f64 * YB;
    let v = 255.0 + (y - 255.0) * 0.1 * p[3] as f64 / 255.0;
    v as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    const BLACK: [u8; 4] = [0, 0, 0, 255];
    const WHITE: [u8; 4] = [255, 255, 255, 255];

    #[test]
    fn black_against_white_is_the_normalisation_constant() {
        // ΔY = 255·(sum of luma weights) = 255·1.00000001, ΔI = 255·0.0000000, ΔQ = 0:
        // 0.5053·255² = 32857.1, plus the tiny I and Q terms: the metric's maximum is
        // close to but below 35215 (pixelmatch's bound is loose on purpose).
        let d = color_delta(BLACK, WHITE);
        let y = 255.0 * (YR + YG + YB);
        let i = 255.0 * (0.595_977_99 - 0.274_176_10 - 0.321_801_89);
        let q = 255.0 * (0.211_470_17 - 0.522_617_11 + 0.311_146_94);
        let expect = 0.5053 * y * y + 0.299 * i * i + 0.1957 * q * q;
        assert!((d - expect).abs() < 1e-9, "{d} vs {expect}");
        assert!(d > 0.0, "white is brighter: positive sign, got {d}");
        assert!(d.abs() <= MAX_YIQ_DELTA);
        // Reversed order: same magnitude, negative (the second pixel is darker).
        assert_eq!(color_delta(WHITE, BLACK), -d);
    }

    #[test]
    fn no_colour_pair_exceeds_the_bound() {
        // The extreme corners of the RGB cube give the extreme deltas (the metric is a
        // positive quadratic form of the channel differences).
        let corners: Vec<[u8; 4]> = (0..8)
            .map(|k| {
                [
                    if k & 1 != 0 { 255 } else { 0 },
                    if k & 2 != 0 { 255 } else { 0 },
                    if k & 4 != 0 { 255 } else { 0 },
                    255,
                ]
            })
            .collect();
        let mut worst = 0.0f64;
        for a in &corners {
            for b in &corners {
                worst = worst.max(color_delta(*a, *b).abs());
            }
        }
        assert!(worst <= MAX_YIQ_DELTA, "{worst}");
        assert!(worst > 0.9 * MAX_YIQ_DELTA, "{worst}");
    }

    #[test]
    fn translucent_pixels_blend_with_white() {
        // Fully transparent anything equals opaque white.
        assert_eq!(color_delta([10, 200, 30, 0], WHITE).abs(), 0.0);
        // Half-transparent black is the grey 255 − 255·(128/255) = 127 (per channel).
        let d = color_delta([0, 0, 0, 128], [127, 127, 127, 255]).abs();
        assert!(d < 1e-9, "{d}");
    }

    #[test]
    fn brightness_delta_is_the_luma_difference() {
        let d = brightness_delta([100, 50, 20, 255], [90, 60, 25, 255]);
        let expect = 10.0 * YR - 10.0 * YG - 5.0 * YB;
        assert!((d - expect).abs() < 1e-12, "{d} vs {expect}");
    }

    #[test]
    fn channel_gap_is_the_largest_channel_difference() {
        assert_eq!(channel_gap([10, 20, 30, 255], [10, 20, 30, 255]), 0);
        assert_eq!(channel_gap([10, 20, 30, 255], [12, 17, 30, 255]), 3);
        assert_eq!(
            channel_gap([0, 0, 0, 255], [0, 0, 0, 0]),
            255,
            "alpha counts"
        );
    }

    #[test]
    fn edge_pixels_have_a_contrasting_neighbour() {
        // A smooth ramp of 3 levels a pixel, and a hard black/white step at x = 4.
        let ramp: Vec<u8> = (0..8 * 3)
            .flat_map(|i| [(100 + 3 * (i % 8)) as u8; 3])
            .collect();
        let step: Vec<u8> = (0..8 * 3)
            .flat_map(|i| [if i % 8 < 4 { 0 } else { 255 }; 3])
            .collect();
        let (r, s) = (view(&ramp, 8, 3), view(&step, 8, 3));
        assert!(!is_edge(&r, &r, 2, 1), "a gentle gradient is no edge");
        assert!(is_edge(&s, &s, 3, 1) && is_edge(&s, &s, 4, 0));
        assert!(!is_edge(&s, &s, 1, 1), "two pixels from the step");
        // Either image makes it an edge.
        assert!(is_edge(&r, &s, 4, 1) && is_edge(&s, &r, 4, 1));
    }

    #[test]
    fn faded_grey_spans_229_to_white() {
        assert_eq!(faded_grey(WHITE), 255);
        assert_eq!(faded_grey(BLACK), 229); // 229.5, truncated like pixelmatch
        assert_eq!(faded_grey([0, 0, 0, 0]), 255);
    }

    fn view(px: &[u8], w: usize, h: usize) -> View<'_, 3> {
        View {
            px,
            width: w,
            height: h,
            blend: Blend::Checkerboard,
        }
    }

    #[test]
    fn checkerboard_background_follows_pixelmatch() {
        // k = 4i: ⌊k/φ⌋ and ⌊k/φ²⌋ mod 2 pick 48 or 207 for green and blue; red stays 48.
        let bg = |i| Blend::Checkerboard.background(i);
        assert_eq!(bg(0), [48.0, 48.0, 48.0]);
        // i = 1: ⌊4/φ⌋ = 2 (even), ⌊4/φ²⌋ = 1 (odd); i = 3: ⌊12/φ⌋ = 7, ⌊12/φ²⌋ = 4.
        assert_eq!(bg(1), [48.0, 48.0, 207.0]);
        assert_eq!(bg(3), [48.0, 207.0, 48.0]);
        assert_eq!(Blend::White.background(3), [255.0; 3]);
        // A transparent pixel is the background: unlike on white, it differs from white.
        let clear = [9, 99, 199, 0];
        assert_eq!(
            color_delta_on(clear, WHITE, Blend::White.background(0)),
            0.0
        );
        assert!(color_delta_on(clear, WHITE, bg(0)).abs() > 0.5 * MAX_YIQ_DELTA);
        assert_eq!(color_delta_on(clear, [48, 48, 48, 255], bg(0)), 0.0);
    }

    #[test]
    fn siblings_count_the_border_as_one() {
        // 3×3 all equal: the centre has 8 equal neighbours; the corner has 3 plus the border.
        let px = [7u8; 27];
        let v = view(&px, 3, 3);
        assert!(has_many_siblings(&v, 1, 1));
        assert!(has_many_siblings(&v, 0, 0));
        // All nine pixels distinct except the top row's first two: the edge pixel (1, 0)
        // has one equal neighbour plus the border, 2, not enough; a third equal pixel at
        // (2, 0) makes 3.
        let mut px: Vec<u8> = (0..27).map(|i| (i / 3 * 20) as u8).collect();
        px[3..6].copy_from_slice(&[0, 0, 0]);
        let v = view(&px, 3, 3);
        assert!(!has_many_siblings(&v, 1, 0));
        px[6..9].copy_from_slice(&[0, 0, 0]);
        let v = view(&px, 3, 3);
        assert!(has_many_siblings(&v, 1, 0));
        // The centre gets no border bonus and has no neighbour of its colour.
        assert!(!has_many_siblings(&v, 1, 1));
    }
}
