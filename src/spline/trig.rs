//! `sin_cos` and the angle `atan2(s, c)` of a slerp, without libm calls.
//!
//! A slerp between unit quaternions needs the angle `θ = atan2(sin θ, cos θ)` of two
//! quaternions the short way (`sin θ, cos θ ≥ 0` on the unit circle, so `θ ∈ [0, π/2]`) and
//! `sin_cos(uθ)` for `u ∈ [0, 1]`. glibc spends about 11 ns on each call (full range, every
//! special case); on these domains a fixed polynomial after a short reduction does the same
//! job, and its first steps need no square root (see [`unit_angle`]).
//!
//! | function | fast domain | relative error there |
//! |---|---|---|
//! | [`sin_cos`] | `−π ≤ x ≤ π` | ≤ 1e-15 against the exact sine and cosine |
//! | [`unit_angle`] | `s, c ≥ 0`, `\|s² + c² − 1\| ≤ ε ≤ 1e-12` | ≤ 1e-15 + ε against the exact `atan2(s, c)` |
//!
//! Outside its domain [`sin_cos`] returns std's `f64` result (one predictable branch), so it
//! is total; [`unit_angle`]'s caller checks the unit circle (the slerp does, and takes std's
//! `atan2` off it).
//!
//! **The bound.** The kernels are near-minimax polynomials on `|r| ≤ π/4` (sine degree 13,
//! cosine degree 14) and `|z| ≤ tan(π/8)` (arctangent degree 23), computed and checked by
//! `trig_coefficients.py` beside this file: with their coefficients rounded to `f64`, their
//! approximation errors are 2.1e-17 (sin), 1.3e-18 (cos) and 7.2e-18 (atan) relative, far
//! below an `f64` ulp (1.1e-16). The rest is rounding: the reduction (`|x| − jπ/2` with `π/2`
//! in two parts, exact by Sterbenz's lemma in the first part, ≤ ½ ulp of `r` in the second),
//! the half-angle quotient and the final additions, each a fraction of an ulp, so a few ulps
//! (≤ 1e-15, ≈ 4.5 ulp) in all; off the unit circle the half-angle formula adds at most
//! `ε/2`. `tests` checks the bound against std (itself within 1 ulp) at random points and at
//! the edges (0, tiny and subnormal angles, the reduction boundaries, `π/2`, `π`).

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

/// `π/2 = PI_2_HI + PI_2_LO` to about 1e-33 (`PI_2_HI` is the `f64` nearest `π/2`).
const PI_2_HI: f64 = FRAC_PI_2;
const PI_2_LO: f64 = 6.123_233_995_736_766e-17;
/// `π` in two parts, as `π/2`.
const PI_HI: f64 = PI;
const PI_LO: f64 = 1.224_646_799_147_353_2e-16;
/// The `f64` nearest `3π/4`.
const FRAC_3PI_4: f64 = 2.356_194_490_192_345;

/// `sin r = r + r³ S(r²)` on `|r| ≤ π/4`.
const S: [f64; 6] = [
    -0.166_666_666_666_666_66,
    0.008_333_333_333_330_948,
    -0.000_198_412_698_367_585_74,
    2.755_731_610_255_244e-6,
    -2.505_113_184_500_362_4e-8,
    1.591_812_929_486_660_8e-10,
];
/// `cos r = 1 − r²/2 + r⁴ C(r²)` on `|r| ≤ π/4`.
const C: [f64; 6] = [
    0.041_666_666_666_666_664,
    -0.001_388_888_888_888_739_8,
    2.480_158_729_876_569e-5,
    -2.755_731_727_172_979_3e-7,
    2.087_614_626_840_32e-9,
    -1.138_263_242_552_171_7e-11,
];
/// `atan z = z + z³ A(z²)` on `|z| ≤ tan(π/8)`.
const A: [f64; 11] = [
    -0.333_333_333_333_333_3,
    0.199_999_999_999_955_2,
    -0.142_857_142_846_665_42,
    0.111_111_110_152_563_61,
    -0.090_909_045_781_239_03,
    0.076_921_831_908_260_87,
    -0.066_645_114_473_819_48,
    0.058_581_489_128_022_1,
    -0.050_854_497_379_402_6,
    0.039_231_658_295_587_19,
    -0.019_176_887_119_062_26,
];

/// `p0 + p1 y + … + p5 y⁵` by Estrin's scheme: three independent pairs, then two levels,
/// so the latency is that of about three multiply-adds instead of six (no FMA on the
/// baseline x86-64 target, where Horner's chain would be twelve dependent operations).
#[inline(always)]
fn poly6(p: &[f64; 6], y: f64, y2: f64) -> f64 {
    let a = p[0] + p[1] * y;
    let b = p[2] + p[3] * y;
    let c = p[4] + p[5] * y;
    a + y2 * (b + y2 * c)
}

/// `(sin r, cos r)` for `|r| ≤ π/4` (a little beyond is fine: the error grows smoothly).
#[inline(always)]
fn kernel_sin_cos(r: f64) -> (f64, f64) {
    let y = r * r;
    let y2 = y * y;
    let s = r + r * y * poly6(&S, y, y2);
    let c = 1.0 + y * (-0.5 + y * poly6(&C, y, y2));
    (s, c)
}

/// `atan(z) / z = 1 + w A(w)` for `w = z²`, `|z| ≤ tan(π/8)`: Estrin's scheme over A's
/// eleven coefficients (depth five instead of eleven).
#[inline(always)]
fn atan_ratio(w: f64) -> f64 {
    let w2 = w * w;
    let w4 = w2 * w2;
    let p01 = A[0] + A[1] * w;
    let p23 = A[2] + A[3] * w;
    let p45 = A[4] + A[5] * w;
    let p67 = A[6] + A[7] * w;
    let p89 = A[8] + A[9] * w;
    let q0 = p01 + p23 * w2;
    let q1 = p45 + p67 * w2;
    let q2 = p89 + A[10] * w2;
    1.0 + w * ((q0 + q1 * w4) + q2 * (w4 * w4))
}

/// `(sin x / x, cos x)` from `y = x²` for `|x| ≤ π/4`: the kernels without `x` itself.
#[inline(always)]
fn kernel_ratio(y: f64) -> (f64, f64) {
    let y2 = y * y;
    let s = 1.0 + y * poly6(&S, y, y2);
    let c = 1.0 + y * (-0.5 + y * poly6(&C, y, y2));
    (s, c)
}

/// A slerp's two weights for a short arc: for a point `(c, s)` of the unit circle (as in
/// [`unit_angle`]) with `θ = atan2(s, c) ≤ π/4` (`s² ≤ c²`) and `α ∈ [0, 1]`,
/// `(cos αθ, sin(αθ) / s)` from `s²` alone. With `z = tan(θ/2) = s / (1 + c)` and
/// `atan z = z P(z²)`, `θ = 2 s P / (1 + c)`, so
///
/// ```text
/// (αθ)² = 4α² z² P²,   sin(αθ) / s = (αθ / s) · sin(αθ)/(αθ) = (2α P / (1 + c)) · sin(αθ)/(αθ)
/// ```
///
/// need neither the square root `s` nor a range reduction (`αθ ≤ π/4` is the kernels'
/// interval). The caller checks the conditions (elsewhere the result is wrong, never a
/// panic). Each weight is within 1e-15 (relative) of its exact value, like [`unit_angle`]
/// followed by [`sin_cos`].
#[must_use]
#[inline(always)]
pub(super) fn short_arc_weights(s2: f64, c: f64, alpha: f64) -> (f64, f64) {
    let inv = 1.0 / (1.0 + c);
    let w = s2 * (inv * inv);
    let p = atan_ratio(w);
    let two_alpha = alpha + alpha;
    let y = (two_alpha * two_alpha * w) * (p * p);
    let (sin_ratio, cos) = kernel_ratio(y);
    (cos, (two_alpha * inv * p) * sin_ratio)
}

/// `sin x` and `cos x` (like [`f64::sin_cos`]); fast for `|x| ≤ π`, see the module.
#[must_use]
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let ax = x.abs();
    if ax.is_nan() || ax > PI {
        return x.sin_cos();
    }
    // r = |x| − jπ/2 ∈ [−π/4, π/4] for j = 0, 1, 2, chosen by comparisons (a slerp's uθ is
    // almost always below π/4, so the branch is predictable). `|x| − j·PI_2_HI` is exact: it
    // is within a factor 2 of |x| whenever j ≠ 0 (Sterbenz's lemma).
    let (s, c) = if ax <= FRAC_PI_4 {
        kernel_sin_cos(ax)
    } else if ax <= FRAC_3PI_4 {
        // |x| = π/2 + r: (sin, cos) = (cos r, −sin r).
        let (s, c) = kernel_sin_cos((ax - PI_2_HI) - PI_2_LO);
        (c, -s)
    } else {
        // |x| = π + r: (sin, cos) = (−sin r, −cos r).
        let (s, c) = kernel_sin_cos((ax - PI_HI) - PI_LO);
        (-s, -c)
    };
    // The sine is odd, the cosine even.
    (s.copysign(x), c)
}

/// The angle `θ = atan2(s, c) ∈ [0, π/2]` of a point `(c, s) = (cos θ, sin θ)` of the unit
/// circle's first quadrant: `s, c ≥ 0` with `|s² + c² − 1| ≤ 1e-12` (the caller checks;
/// elsewhere the result is wrong, never a panic). `s2` is `s²` as the caller has it (the sum
/// of squares that `s` is the root of), so that the usual case waits for no square root:
///
/// ```text
/// θ ≤ π/4:   θ = 2 atan z,        z = tan(θ/2) = s / (1 + c),   z² = s² / (1 + c)²
/// θ > π/4:   θ = π/2 − 2 atan z,  z = tan((π/2 − θ)/2) = c / (1 + s)
/// ```
///
/// with `z ∈ [0, tan(π/8)]` in both. There is no cancellation in either, so tiny angles keep
/// their relative accuracy.
#[must_use]
#[inline(always)]
pub(super) fn unit_angle(s: f64, s2: f64, c: f64) -> f64 {
    if s2 <= c * c {
        let inv = 1.0 / (1.0 + c);
        // 2z as (2s)/(1 + c), so that a subnormal s does not underflow in z.
        (s + s) * inv * atan_ratio(s2 * (inv * inv))
    } else {
        let z = c / (1.0 + s);
        PI_2_HI + (PI_2_LO - 2.0 * z * atan_ratio(z * z))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use std::f64::consts::FRAC_PI_8;

    /// The documented bound, relative; checked against std, which is within 1 ulp
    /// (1.1e-16) of the exact value, so the exact-value bound 1e-15 becomes this.
    const BOUND: f64 = 1e-15 + 2.3e-16;

    fn close(fast: f64, std: f64, bound: f64) -> bool {
        (fast - std).abs() <= bound * std.abs()
    }

    fn check_sin_cos(x: f64) {
        let (s, c) = sin_cos(x);
        let (ws, wc) = x.sin_cos();
        assert!(close(s, ws, BOUND), "sin {x:e}: {s:e} vs std {ws:e}");
        assert!(close(c, wc, BOUND), "cos {x:e}: {c:e} vs std {wc:e}");
    }

    /// `unit_angle` at `(s, c)` scaled by `1 + e` (off the unit circle by about `2e`).
    fn check_angle(s: f64, c: f64, e: f64) {
        let (s, c) = (s * (1.0 + e), c * (1.0 + e));
        let off = (s * s + c * c - 1.0).abs();
        assert!(off <= 1e-12, "test input off the domain: {off:e}");
        let (got, want) = (unit_angle(s, s * s, c), s.atan2(c));
        assert!(
            close(got, want, BOUND + off / 2.0),
            "atan2({s:e}, {c:e}): {got:e} vs std {want:e}"
        );
    }

    /// `short_arc_weights` against std: `cos(αθ)` and `sin(αθ) / s` with `θ = atan2(s, c)`.
    fn check_weights(theta: f64, alpha: f64) {
        let (s, c) = theta.sin_cos();
        let (cos, ratio) = short_arc_weights(s * s, c, alpha);
        let t = s.atan2(c);
        let (ws, wc) = (alpha * t).sin_cos();
        assert!(
            close(cos, wc, BOUND),
            "cos({alpha} θ), θ = {theta:e}: {cos:e} vs {wc:e}"
        );
        if s > 0.0 {
            let want = ws / s;
            assert!(
                close(ratio, want, 2.0 * BOUND),
                "sin({alpha} θ)/s, θ = {theta:e}: {ratio:e} vs {want:e}"
            );
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(20_000))]

        #[test]
        fn short_arc_weights_match_std(theta in 0.0..=FRAC_PI_4, alpha in 0.0..=1.0f64) {
            check_weights(theta, alpha);
        }

        #[test]
        fn short_arc_weights_of_tiny_arcs(m in 1.0..2.0f64, e in -1000i32..-1, alpha in 0.0..=1.0f64) {
            check_weights(m * 2f64.powi(e), alpha);
        }

        #[test]
        fn sin_cos_matches_std_over_the_domain(x in -PI..=PI) {
            check_sin_cos(x);
        }

        #[test]
        fn sin_cos_matches_std_on_the_slerp_domain(theta in 0.0..=FRAC_PI_2, u in 0.0..=1.0f64) {
            check_sin_cos(u * theta);
        }

        #[test]
        fn unit_angle_matches_std_atan2(theta in 0.0..=FRAC_PI_2, e in -4e-13..4e-13f64) {
            let (s, c) = theta.sin_cos();
            check_angle(s, c.max(0.0), 0.0);
            check_angle(s, c.max(0.0), e);
        }

        #[test]
        fn small_angles_keep_their_relative_accuracy(m in 1.0..2.0f64, e in -1074i32..-1) {
            let t = m * 2f64.powi(e);
            check_sin_cos(t);
            check_sin_cos(-t);
            let (s, c) = t.sin_cos();
            check_angle(s, c, 0.0);
            check_angle(c, s, 0.0);
        }
    }

    #[test]
    fn edges() {
        let ulps = |x: f64, n: i64| f64::from_bits((x.to_bits() as i64 + n) as u64);
        for x in [
            0.0,
            -0.0,
            f64::MIN_POSITIVE,
            5e-324,
            1e-300,
            1e-160,
            1e-8,
            1e-4,
        ] {
            check_sin_cos(x);
            check_sin_cos(-x);
        }
        assert_eq!(sin_cos(0.0), (0.0, 1.0), "exact at 0");
        for edge in [FRAC_PI_4, FRAC_PI_2, FRAC_3PI_4, PI] {
            for n in -3..=3 {
                check_sin_cos(ulps(edge, n).min(PI));
                check_sin_cos(-ulps(edge, n).min(PI));
            }
        }
        // Past π: std's answer.
        assert_eq!(sin_cos(4.0), 4f64.sin_cos());
        assert_eq!(sin_cos(-1e10), (-1e10f64).sin_cos());
        assert!(sin_cos(f64::NAN).0.is_nan());

        // The angle: the axes, the case boundary π/4, π/8 (z = tan(π/8)), tiny components.
        assert_eq!(unit_angle(0.0, 0.0, 1.0), 0.0);
        assert_eq!(unit_angle(1.0, 1.0, 0.0), FRAC_PI_2);
        for theta in [FRAC_PI_8, FRAC_PI_4, 3.0 * FRAC_PI_8, FRAC_PI_2] {
            for n in -3..=3 {
                let (s, c) = ulps(theta, n).sin_cos();
                check_angle(s, c.max(0.0), 0.0);
            }
        }
        for (s, c) in [(5e-324, 1.0), (1.0, 5e-324), (1e-300, 1.0), (1.0, 1e-300)] {
            check_angle(s, c, 0.0);
        }
        let h = std::f64::consts::FRAC_1_SQRT_2;
        check_angle(h, h, 0.0);

        // The short-arc weights at their ends: α = 0 and 1, θ = 0 and π/4.
        assert_eq!(short_arc_weights(0.0, 1.0, 0.3), (1.0, 0.3));
        assert_eq!(short_arc_weights(0.25, 0.75f64.sqrt(), 0.0), (1.0, 0.0));
        for theta in [1e-300, 1e-8, 0.5, ulps(FRAC_PI_4, -1), FRAC_PI_4] {
            for alpha in [0.0, 1e-9, 0.5, 1.0] {
                check_weights(theta, alpha);
            }
        }
    }
}
