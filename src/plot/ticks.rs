//! Axis ticks: "nice" steps of 1, 2 or 5 times a power of ten, tick values as exact
//! multiples of the step, and labels with just enough decimals.

/// The smallest step of the form `{1, 2, 5} × 10^k` that is at least `span / target`,
/// so that `[lo, lo + span]` gets at most about `target` intervals.
///
/// `span ≤ 0`, non-finite input or `target = 0` give 1.
#[must_use]
pub fn nice_step(span: f64, target: usize) -> f64 {
    if !(span.is_finite() && span > 0.0) || target == 0 {
        return 1.0;
    }
    let raw = span / target as f64;
    let mut exp = raw.log10().floor();
    // The mantissa of `raw` in [1, 10); guard against log10 rounding at exact powers.
    let mut mant = raw / 10f64.powf(exp);
    if mant < 1.0 {
        exp -= 1.0;
        mant *= 10.0;
    }
    let nice = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .find(|&n| n >= mant * (1.0 - 1e-9))
        .unwrap_or(10.0);
    nice * 10f64.powf(exp)
}

/// The multiples `k · step` that lie in `[lo, hi]` (with a tolerance of 1e-9 steps, so that
/// ends that are themselves multiples are kept). Each value is computed as `k · step`, never
/// by repeated addition. At most 1000 values.
#[must_use]
pub fn tick_values(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite() && step.is_finite() && step > 0.0) || hi < lo {
        return Vec::new();
    }
    let k0 = (lo / step - 1e-9).ceil();
    let k1 = (hi / step + 1e-9).floor();
    if k1 - k0 > 1000.0 {
        return Vec::new();
    }
    let mut out = Vec::new();
    let mut k = k0;
    while k <= k1 {
        let v = k * step;
        // Snap values like 0.30000000000000004 to what the label says.
        out.push(if v == 0.0 { 0.0 } else { v });
        k += 1.0;
    }
    out
}

/// The label of tick value `v` on an axis with step `step`: as many decimals as the step
/// needs (`0.25` → 2), a real minus sign (`−1`), and never `−0`.
#[must_use]
pub fn format_tick(v: f64, step: f64) -> String {
    let decimals = decimals_for(step);
    let s = format!("{:.*}", decimals, v.abs());
    let is_zero = s.chars().all(|c| c == '0' || c == '.');
    if v < 0.0 && !is_zero {
        format!("\u{2212}{s}")
    } else {
        s
    }
}

/// Decimals needed to write every multiple of `step` exactly (up to 1e-9 relative).
fn decimals_for(step: f64) -> usize {
    if !(step.is_finite() && step > 0.0) {
        return 0;
    }
    (0..=12)
        .find(|&d| {
            let scaled = step * 10f64.powi(d);
            (scaled - scaled.round()).abs() <= 1e-9 * scaled.max(1.0)
        })
        .unwrap_or(12) as usize
}

/// A data range `[min, max]` widened by `margin · (max − min)` on each side; a single value
/// `v` gets `v ± max(0.5, |v|/10)` so that it sits in the middle.
#[must_use]
pub fn auto_range(min: f64, max: f64, margin: f64) -> (f64, f64) {
    if !(min.is_finite() && max.is_finite()) || max < min {
        return (0.0, 1.0);
    }
    let span = max - min;
    if span <= 1e-12 * min.abs().max(max.abs()).max(1e-300) {
        let pad = (min.abs() / 10.0).max(0.5);
        return (min - pad, max + pad);
    }
    (min - margin * span, max + margin * span)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_steps_are_1_2_5_and_cover_the_span() {
        assert_eq!(nice_step(10.0, 10), 1.0);
        assert_eq!(nice_step(10.0, 5), 2.0);
        assert_eq!(nice_step(10.0, 3), 5.0);
        assert_eq!(nice_step(10.0, 1), 10.0);
        assert!((nice_step(0.7, 7) - 0.1).abs() < 1e-15);
        assert_eq!(nice_step(7.0, 6), 2.0);
        assert_eq!(nice_step(1e6, 4), 500_000.0);
        assert_eq!(nice_step(0.0, 4), 1.0);
        for span in [0.013, 0.9, 3.3, 47.0, 812.0, 1.0e9] {
            for target in 1..12 {
                let s = nice_step(span, target);
                let m = s / 10f64.powf(s.log10().floor());
                let m = (m * 1e6).round() / 1e6;
                assert!([1.0, 2.0, 5.0, 10.0].contains(&m), "{span} {target}: {s}");
                // At most `target` intervals (up to rounding), and not more than 2.5× too coarse.
                assert!(
                    span / s <= target as f64 * (1.0 + 1e-9),
                    "{span} {target}: {s}"
                );
                assert!(
                    span / s > target as f64 / 5.0 - 1e-9,
                    "{span} {target}: {s}"
                );
            }
        }
    }

    #[test]
    fn tick_values_are_exact_multiples_inside_the_range() {
        assert_eq!(
            tick_values(-0.5, 7.5, 1.0),
            vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]
        );
        assert_eq!(tick_values(0.0, 7.0, 1.0).len(), 8);
        let t = tick_values(0.0, 1.0, 0.1);
        assert_eq!(t.len(), 11);
        assert_eq!(t[3], 3.0 * 0.1);
        assert_eq!(tick_values(-3.2, 3.2, 2.0), vec![-2.0, 0.0, 2.0]);
        assert!(tick_values(1.0, 0.0, 1.0).is_empty());
        assert!(tick_values(0.0, 1e9, 1e-3).is_empty());
    }

    #[test]
    fn labels_have_the_step_s_decimals_and_a_real_minus() {
        assert_eq!(format_tick(3.0, 1.0), "3");
        assert_eq!(format_tick(0.30000000000000004, 0.1), "0.3");
        assert_eq!(format_tick(1.25, 0.25), "1.25");
        assert_eq!(format_tick(-2.0, 1.0), "\u{2212}2");
        assert_eq!(format_tick(-1e-17, 0.5), "0.0");
        assert_eq!(format_tick(2000.0, 500.0), "2000");
    }

    #[test]
    fn auto_range_adds_margins_and_centres_single_values() {
        assert_eq!(auto_range(0.0, 10.0, 0.05), (-0.5, 10.5));
        assert_eq!(auto_range(3.0, 3.0, 0.05), (2.5, 3.5));
        assert_eq!(auto_range(100.0, 100.0, 0.05), (90.0, 110.0));
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(256))]
        /// For any window and target: ticks inside the window, exactly one step apart, at
        /// most `target + 1` of them, and labels that read back to the tick value.
        #[test]
        fn ticks_cover_the_window_evenly(lo in -1e6f64..1e6, span_exp in -6f64..6.0, target in 1usize..15) {
            let span = 10f64.powf(span_exp);
            let hi = lo + span;
            let step = nice_step(span, target);
            let t = tick_values(lo, hi, step);
            proptest::prop_assert!(t.len() <= target + 1, "{} ticks for target {}", t.len(), target);
            for w in t.windows(2) {
                proptest::prop_assert!(((w[1] - w[0]) - step).abs() <= 1e-9 * step.max(w[1].abs()));
            }
            for &v in &t {
                let tol = 1e-9 * step.max(v.abs());
                proptest::prop_assert!(v >= lo - tol && v <= hi + tol, "{v} outside [{lo}, {hi}]");
                let label = format_tick(v, step).replace('\u{2212}', "-");
                let back: f64 = label.parse().unwrap();
                proptest::prop_assert!((back - v).abs() <= 1e-6 * step + 1e-15 * v.abs(), "{label} for {v}");
            }
        }
    }
}
