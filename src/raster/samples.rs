//! Sample patterns: where a pixel's samples sit, in fixed point.

use super::setup::ONE;

/// Sample positions inside a pixel.
///
/// - 1 sample: the pixel centre `(0.5, 0.5)`, exactly the spec's ray.
/// - 2, 4, 8: the standard MSAA patterns that GL drivers (llvmpipe included) and Vulkan use,
///   given there in GL's window coordinates (`y` up) and therefore mirrored here (`y` down),
///   so that a frame matches a GL render read back and flipped. 4 is the rotated grid
///   `(3/8, 7/8) (7/8, 5/8) (1/8, 3/8) (5/8, 1/8)`.
/// - any other count up to 16: an n-rooks pattern `x_i = (i + ½)/n`, `y_i = ((i·p) mod n + ½)/n`
///   with `p` the integer coprime to `n` nearest `0.618·n` (one sample in every row and column).
///
/// Every pattern is centred on the pixel centre, so a fully covered pixel is shaded there.
#[derive(Debug, Clone, PartialEq)]
pub struct SamplePattern {
    /// Offsets from the pixel's top-left corner in 1/4096 px.
    pub(super) fixed: Vec<(i64, i64)>,
}

impl SamplePattern {
    /// The pattern for `n` samples; `None` unless `1 ≤ n ≤ 16`.
    #[must_use]
    pub fn new(n: u32) -> Option<SamplePattern> {
        // Offsets from the centre in 1/16 px.
        const D2: [(i64, i64); 2] = [(4, -4), (-4, 4)];
        const D4: [(i64, i64); 4] = [(-2, 6), (6, 2), (-6, -2), (2, -6)];
        const D8: [(i64, i64); 8] = [
            (1, 3),
            (-1, -3),
            (5, -1),
            (-3, 5),
            (-5, -5),
            (-7, 1),
            (3, -7),
            (7, 7),
        ];
        let from16 = |o: &[(i64, i64)]| {
            o.iter()
                .map(|&(x, y)| ((8 + x) * ONE / 16, (8 + y) * ONE / 16))
                .collect::<Vec<_>>()
        };
        let fixed = match n {
            1 => vec![(ONE / 2, ONE / 2)],
            2 => from16(&D2),
            4 => from16(&D4),
            8 => from16(&D8),
            3 | 5..=7 | 9..=16 => {
                let n = i64::from(n);
                let gcd = |mut a: i64, mut b: i64| {
                    while b != 0 {
                        (a, b) = (b, a % b);
                    }
                    a
                };
                let target = (0.618 * n as f64).round() as i64;
                let p = (0..n)
                    .flat_map(|d| [target - d, target + d])
                    .find(|&p| p > 0 && p < n && gcd(p, n) == 1)
                    .unwrap_or(1);
                (0..n)
                    .map(|i| {
                        let x = ((2 * i + 1) * ONE) / (2 * n);
                        let y = ((2 * ((i * p) % n) + 1) * ONE) / (2 * n);
                        (x, y)
                    })
                    .collect()
            }
            _ => return None,
        };
        Some(SamplePattern { fixed })
    }

    /// Samples a pixel.
    #[must_use]
    pub fn len(&self) -> usize {
        self.fixed.len()
    }

    /// Never true: a pattern has at least one sample.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.fixed.is_empty()
    }

    /// Sample `i`'s position inside the pixel, in pixels from its top-left corner.
    #[must_use]
    pub fn offset(&self, i: usize) -> (f32, f32) {
        let (x, y) = self.fixed[i];
        (x as f32 / ONE as f32, y as f32 / ONE as f32)
    }
}
