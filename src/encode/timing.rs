//! Frame durations in the units a container can store.

/// The best rational approximation `p/q` of `x > 0` with `q ≤ max_den` (continued
/// fractions, keeping the last convergent within bound). Exact for `24`, `29.97 = 2997/100`,
/// and `24000/1001` whenever `max_den ≥ 1001`.
#[must_use]
pub fn rational(x: f64, max_den: u64) -> (u64, u64) {
    let (mut p0, mut q0, mut p1, mut q1) = (0u64, 1u64, 1u64, 0u64);
    let mut v = x;
    for _ in 0..64 {
        let a = v.floor();
        if a > 1e15 {
            break;
        }
        let a = a as u64;
        let (p2, q2) = (a.saturating_mul(p1) + p0, a.saturating_mul(q1) + q0);
        if q2 > max_den {
            break;
        }
        (p0, q0, p1, q1) = (p1, q1, p2, q2);
        let f = v - a as f64;
        if f < 1e-9 || (p1 as f64 / q1 as f64 - x).abs() <= 1e-12 * x.abs() {
            break;
        }
        v = 1.0 / f;
    }
    if q1 == 0 {
        (x.round() as u64, 1)
    } else {
        (p1, q1)
    }
}

/// Durations, in `1/units_per_second` ticks, of frames that start at slots `positions[i]`
/// of a `fps` clock (the last frame lasts one slot):
///
/// `d_i = round(s_{i+1}·u/fps) − round(s_i·u/fps)`
///
/// Every frame's start is rounded, not its length, so the rounding error never builds up:
/// the sum of the first `n` durations is `round(s_n·u/fps)`, within half a tick of the exact
/// time, and the average frame rate is exact. (GIF: `u = 100`; 24 fps gives 4, 4, 5, 4, 4, 4,
/// 4, 4, 5, … hundredths.)
#[must_use]
pub fn spread_delays(positions: &[u64], fps: f64, units_per_second: f64) -> Vec<u64> {
    let tick = |s: u64| (s as f64 * units_per_second / fps).round() as u64;
    let Some(&first) = positions.first() else {
        return Vec::new();
    };
    let mut out = Vec::with_capacity(positions.len());
    for (i, &s) in positions.iter().enumerate() {
        let next = positions.get(i + 1).copied().unwrap_or(s + 1);
        out.push(tick(next - first) - tick(s - first));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rationals_are_exact_for_the_usual_rates() {
        assert_eq!(rational(24.0, 65535), (24, 1));
        assert_eq!(rational(24000.0 / 1001.0, 65535), (24000, 1001));
        assert_eq!(rational(29.97, 65535), (2997, 100));
        assert_eq!(rational(1.0 / 24.0, 65535), (1, 24));
        assert_eq!(rational(0.5, 65535), (1, 2));
        // Bounded denominator: π's convergents are 3, 22/7, 333/106, …
        assert_eq!(rational(std::f64::consts::PI, 100), (22, 7));
        assert_eq!(rational(std::f64::consts::PI, 106), (333, 106));
    }

    #[test]
    fn delays_keep_the_average_rate_exact() {
        for fps in [24.0, 30.0, 25.0, 7.0, 24000.0 / 1001.0, 60.0] {
            for n in [1u64, 5, 24, 97] {
                let pos: Vec<u64> = (0..n).collect();
                let d = spread_delays(&pos, fps, 100.0);
                let total: u64 = d.iter().sum();
                let exact = n as f64 * 100.0 / fps;
                assert!((total as f64 - exact).abs() <= 0.5, "{fps} {n}");
                // Every prefix is within half a tick too, and lengths differ by at most 1.
                let mut acc = 0;
                for (i, x) in d.iter().enumerate() {
                    acc += x;
                    assert!((acc as f64 - (i + 1) as f64 * 100.0 / fps).abs() <= 0.5);
                }
                let (lo, hi) = (d.iter().min().unwrap(), d.iter().max().unwrap());
                assert!(hi - lo <= 1, "{fps}: {d:?}");
            }
        }
        assert_eq!(
            spread_delays(&[0, 1, 2, 3, 4, 5], 24.0, 100.0),
            vec![4, 4, 5, 4, 4, 4]
        );
        // A gap holds the frame before it: frames at slots 0, 1, 4 of a 10 fps clock.
        assert_eq!(spread_delays(&[10, 11, 14], 10.0, 100.0), vec![10, 30, 10]);
    }
}
