//! Pooling a FLIP map into numbers: mean, FLIP's weighted median, percentiles, maximum.

/// Summary statistics of a FLIP error map.
#[derive(Debug, Clone, PartialEq)]
pub struct FlipStats {
    /// Pixels in the map.
    pub pixels: u64,
    /// `Σ e / N`, summed in f64.
    pub mean: f64,
    /// FLIP's weighted median: the smallest error `m` such that the pixels with `e ≤ m`
    /// carry at least half of the total error `Σ e` (0 when the map is all 0). It says
    /// how large the errors are that make up the mean.
    pub weighted_median: f64,
    /// The largest error.
    pub max: f64,
    /// Pixels with `e > 0`.
    pub nonzero: u64,
    /// The non-zero errors, ascending (the zeros are only counted).
    sorted: Vec<f32>,
}

impl FlipStats {
    /// The statistics of `errors` (every value in `[0, 1]`).
    #[must_use]
    pub fn of(errors: &[f32]) -> FlipStats {
        let mut sorted: Vec<f32> = errors.iter().copied().filter(|&e| e > 0.0).collect();
        sorted.sort_unstable_by(f32::total_cmp);
        let total: f64 = errors.iter().map(|&e| f64::from(e)).sum();
        let n = errors.len() as u64;
        let mut weighted_median = 0.0;
        let mut acc = 0.0f64;
        for &e in &sorted {
            acc += f64::from(e);
            if acc >= 0.5 * total {
                weighted_median = f64::from(e);
                break;
            }
        }
        FlipStats {
            pixels: n,
            mean: if n == 0 { 0.0 } else { total / n as f64 },
            weighted_median,
            max: sorted.last().map_or(0.0, |&e| f64::from(e)),
            nonzero: sorted.len() as u64,
            sorted,
        }
    }

    /// The `p`-th percentile (`p ∈ [0, 100]`) with linear interpolation between the two
    /// nearest ranks (numpy's default): rank `p/100·(N − 1)` in the ascending errors.
    #[must_use]
    pub fn percentile(&self, p: f64) -> f64 {
        if self.pixels == 0 {
            return 0.0;
        }
        let zeros = (self.pixels - self.nonzero) as usize;
        let at = |k: usize| {
            if k < zeros {
                0.0
            } else {
                f64::from(self.sorted[k - zeros])
            }
        };
        let rank = p.clamp(0.0, 100.0) / 100.0 * (self.pixels - 1) as f64;
        let lo = rank.floor() as usize;
        let hi = rank.ceil() as usize;
        at(lo) + (at(hi) - at(lo)) * (rank - lo as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_interpolate_like_numpy() {
        // numpy.percentile([0, 0, 0.1, 0.2, 0.4], [0, 50, 62.5, 90, 100]) =
        // [0, 0.1, 0.15, 0.32, 0.4]: rank p/100·4.
        let s = FlipStats::of(&[0.2, 0.0, 0.4, 0.0, 0.1]);
        for (p, want) in [
            (0.0, 0.0),
            (50.0, 0.1),
            (62.5, 0.15),
            (90.0, 0.32),
            (100.0, 0.4),
        ] {
            assert!(
                (s.percentile(p) - want).abs() < 1e-6,
                "p{p}: {}",
                s.percentile(p)
            );
        }
        assert!((s.mean - 0.7 / 5.0).abs() < 1e-7);
        assert_eq!((s.nonzero, s.pixels), (3, 5));
        assert!((s.max - 0.4).abs() < 1e-7);
    }

    #[test]
    fn weighted_median_is_where_half_the_error_is_reached() {
        // Total 0.7: 0.1 + 0.2 = 0.3 < 0.35 ≤ 0.3 + 0.4, so 0.4, while the plain median is 0.1.
        let s = FlipStats::of(&[0.2, 0.0, 0.4, 0.0, 0.1]);
        assert!((s.weighted_median - 0.4).abs() < 1e-7);
        // Many small errors and one large: the small ones hold most of the error.
        let mut v = vec![0.01f32; 100];
        v.push(0.5);
        assert!((FlipStats::of(&v).weighted_median - 0.01).abs() < 1e-7);
        assert_eq!(FlipStats::of(&[0.0; 4]).weighted_median, 0.0);
    }
}
