//! Polynomial fits of a channel's cubic segments, made once in [`super::Channel::new`] so
//! that evaluation is a polynomial in `u` instead of de Casteljau's chain of slerps.
//!
//! A segment's curve `c(u)`, `u ∈ [0, 1]` (de Casteljau on its prepared controls, the
//! channel's sign included) is a fixed function of `u`: for quaternions an analytic one as
//! long as no slerp of the chain changes its short way. (The method is generic; channels use
//! it where [`SplineValue::FIT`] says so, for quaternions: a vector's curve is a cubic
//! polynomial already.)
//! It is sampled at the 17 Chebyshev–Lobatto points and replaced by a polynomial in `u` of
//! degree `D ∈ {3, 7, 11, 15}` in its components ([`SplineValue::flat`]):
//!
//! ```text
//! u_j = (1 + cos(jπ/16)) / 2,  j = 0 … 16          (u_0 = 1, u_16 = 0)
//! a_k = (2/16) Σ''_j c(u_j) cos(jkπ/16)            (Σ'': the terms j = 0, 16 halved; a_0, a_16 halved too)
//! c(u) ≈ Σ_{k ≤ D} a_k T_k(2u − 1) = Σ_{j ≤ D} m_j u^j
//! ```
//!
//! with the smallest `D` whose neglected coefficients sum to `Σ_{D < k ≤ 16} |a_k| ≤ ε/4`,
//! `ε = 1e-13 · max(1, |controls|)` (absolute for quaternions, relative to the segment's
//! size for vectors), and `m_0` set to `c(0)` itself, so that the key's value comes out
//! exactly at its time. Quaternions are then brought back to unit length
//! ([`SplineValue::from_fit`]). **The guard:** the result, computed exactly as
//! `Channel::eval` will ([`estrin`], `from_fit`), is compared with the exact chain at the 17 points and at the 16
//! points between them (`u = (1 + cos((2j+1)π/32)) / 2`); the segment keeps its fit only if
//! every difference is ≤ ε, and is evaluated by de Casteljau otherwise (a segment whose
//! chain changes its short way, wild controls, arcs too long for degree 15). A jump of the
//! chain inside the segment shows as slowly decaying coefficients, so it fails the first
//! test; the property tests (`properties.rs`) check the result against the plain spec chain
//! at random times to 1e-12.
//!
//! Every step is a fixed sequence of `f64` operations on the segment's controls, done once
//! and the same on every thread: the fits, and so the poses, do not depend on the thread
//! count or on which times were evaluated before. Memory: `D + 1` component vectors per
//! segment, the largest `D` of the channel for all of them (a quaternion channel of degree 11:
//! 384 bytes a segment, beside the 368 of its segment and prepared arcs). Time: 33
//! evaluations of the exact chain and a 17 × 17 cosine sum per segment, once, in
//! `Channel::new`.

use super::SplineValue;

/// The Lobatto points `j = 0 … NODES − 1`: degree `NODES − 1` = 16.
const NODES: usize = 17;
/// The fit degrees [`estrin`] evaluates.
const DEGREES: [usize; 4] = [3, 7, 11, 15];
/// The fit's tolerance, relative to `max(1, |controls|)`.
pub(super) const TOLERANCE: f64 = 1e-13;

/// The coefficients of the shifted Chebyshev polynomials `T_k(2u − 1) = Σ_j S[k][j] u^j`
/// (integers, exact in `f64`: the largest is below 2^38), by `T_{k+1} = 2 (2u − 1) T_k − T_{k−1}`.
const fn shifted_chebyshev() -> [[i64; NODES]; NODES] {
    let mut s = [[0i64; NODES]; NODES];
    s[0][0] = 1;
    s[1][0] = -1;
    s[1][1] = 2;
    let mut k = 1;
    while k + 1 < NODES {
        let mut j = 0;
        while j < NODES {
            let up = if j > 0 { 4 * s[k][j - 1] } else { 0 };
            s[k + 1][j] = up - 2 * s[k][j] - s[k - 1][j];
            j += 1;
        }
        k += 1;
    }
    s
}

const SHIFTED: [[i64; NODES]; NODES] = shifted_chebyshev();

/// `Σ_j m_j u^j` for 4, 8, 12 or 16 coefficients (degree 3, 7, 11, 15) by Estrin's scheme,
/// as pairs `m_j + m_{j+1} u`, then by `u²`, `u⁴`, `u⁸`: the latency of four levels instead
/// of Horner's fifteen (no FMA on the baseline target). The halves are evaluated the same
/// way at every length, so zero coefficients appended to a shorter fit change nothing, bit for
/// bit. Exactly `m_0` at `u = 0`.
#[inline(always)]
pub(super) fn estrin<F>(m: &[F], u: f64) -> F
where
    F: Copy + std::ops::Add<Output = F> + std::ops::Mul<f64, Output = F>,
{
    #[inline(always)]
    fn e4<F>(m: &[F], u: f64, u2: f64) -> F
    where
        F: Copy + std::ops::Add<Output = F> + std::ops::Mul<f64, Output = F>,
    {
        (m[0] + m[1] * u) + (m[2] + m[3] * u) * u2
    }
    #[inline(always)]
    fn e8<F>(m: &[F], u: f64, u2: f64, u4: f64) -> F
    where
        F: Copy + std::ops::Add<Output = F> + std::ops::Mul<f64, Output = F>,
    {
        e4(&m[..4], u, u2) + e4(&m[4..8], u, u2) * u4
    }
    let u2 = u * u;
    match m.len() {
        4 => e4(m, u, u2),
        8 => e8(m, u, u2, u2 * u2),
        12 => {
            let u4 = u2 * u2;
            e8(&m[..8], u, u2, u4) + e4(&m[8..12], u, u2) * (u4 * u4)
        }
        16 => {
            let u4 = u2 * u2;
            e8(&m[..8], u, u2, u4) + e8(&m[8..16], u, u2, u4) * (u4 * u4)
        }
        n => unreachable!("fits have 4, 8, 12 or 16 coefficients, not {n}"),
    }
}

/// The fit of one segment: its degree `D` and the coefficients `m_0 … m_D` (then zeros).
#[derive(Debug, Clone, Copy)]
pub(super) struct SegmentFit<F> {
    pub(super) degree: usize,
    pub(super) m: [F; 16],
}

/// The fit of the curve `c` (exact evaluation at `u ∈ [0, 1]`) of a segment whose controls
/// are at most `size` long, or `None` when no polynomial of degree ≤ 15 passes the guard
/// (see the module).
pub(super) fn fit_segment<T: SplineValue>(
    c: impl Fn(f64) -> T,
    size: f64,
) -> Option<SegmentFit<T::Flat>> {
    let eps = TOLERANCE * size.max(1.0);
    let n = (NODES - 1) as f64;
    // cos(mπ/16), m = 0 … 31, and the samples at the Lobatto points.
    let cos: [f64; 32] = std::array::from_fn(|m| (m as f64 * std::f64::consts::PI / n).cos());
    let node = |j: usize| {
        if j == NODES - 1 {
            0.0
        } else {
            0.5 * (1.0 + cos[j])
        }
    };
    let f: [T::Flat; NODES] = std::array::from_fn(|j| c(node(j)).flat());
    let a: [T::Flat; NODES] = std::array::from_fn(|k| {
        let mut sum = T::FLAT_ZERO;
        for (j, &fj) in f.iter().enumerate() {
            let w = if j == 0 || j == NODES - 1 { 0.5 } else { 1.0 };
            sum = sum + fj * (w * cos[(j * k) % 32]);
        }
        let w = if k == 0 || k == NODES - 1 { 0.5 } else { 1.0 };
        sum * (w * 2.0 / n)
    });
    let tail = |d: usize| a[d + 1..].iter().map(|&x| T::flat_length(x)).sum::<f64>();
    let degree = DEGREES.into_iter().find(|&d| tail(d) <= eps / 4.0)?;
    let mut m = [T::FLAT_ZERO; 16];
    for (j, mj) in m.iter_mut().enumerate().take(degree + 1) {
        for (k, &ak) in a.iter().enumerate().take(degree + 1).skip(j) {
            *mj = *mj + ak * SHIFTED[k][j] as f64;
        }
    }
    m[0] = f[NODES - 1];
    let fit = SegmentFit { degree, m };
    let close = |u: f64, exact: T::Flat| {
        let d = T::from_fit(fit.eval(u), fit.m[0]).flat() + exact * -1.0;
        T::flat_length(d) <= eps
    };
    let nodes_ok = (0..NODES).all(|j| close(node(j), f[j]));
    let between_ok = (0..NODES - 1).all(|j| {
        let x = ((2 * j + 1) as f64 * std::f64::consts::PI / (2.0 * n)).cos();
        let u = 0.5 * (1.0 + x);
        close(u, c(u).flat())
    });
    (nodes_ok && between_ok).then_some(fit)
}

impl<F> SegmentFit<F>
where
    F: Copy + std::ops::Add<Output = F> + std::ops::Mul<f64, Output = F>,
{
    /// The polynomial at `u`, as [`estrin`] evaluates it with `D + 1` coefficients.
    fn eval(&self, u: f64) -> F {
        estrin(&self.m[..self.degree + 1], u)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spline::{CubicBezier, PreparedBezier};
    use glam::{DQuat, DVec3, DVec4};

    #[test]
    fn shifted_chebyshev_polynomials_are_cosines() {
        // T_k(2u − 1) = cos(k acos(2u − 1)), to the rounding of the monomial sum, whose
        // terms add up to Σ_j |S[k][j]| = T_k(3) in size (8.9e11 for k = 16).
        for (k, row) in SHIFTED.iter().enumerate() {
            let size: f64 = row.iter().map(|&s| s.abs() as f64).sum();
            let at_3 = (k as f64 * 3f64.acosh()).cosh();
            assert!(
                (size - at_3).abs() <= 1e-9 * at_3,
                "Σ|S[{k}]| = {size} vs T_k(3) = {at_3}"
            );
            for i in 0..=20 {
                let u = i as f64 / 20.0;
                let p: f64 = row.iter().rev().fold(0.0, |acc, &s| acc * u + s as f64);
                let want = (k as f64 * (2.0 * u - 1.0).clamp(-1.0, 1.0).acos()).cos();
                assert!((p - want).abs() < 4e-16 * size, "T_{k}({u}): {p} vs {want}");
            }
        }
        assert_eq!(SHIFTED[16][16], 1 << 31, "leading coefficient 2^(2k−1)");
        let largest = SHIFTED.iter().flatten().map(|s| s.abs()).max().unwrap();
        assert!(largest < 1 << 38, "exact in f64: {largest}");
    }

    #[test]
    fn estrin_is_the_polynomial_and_zero_padding_changes_nothing() {
        let m: [f64; 16] = std::array::from_fn(|j| (j as f64 * 0.37).sin());
        for i in 0..=10 {
            let u = i as f64 / 10.0;
            let horner = m.iter().rev().fold(0.0, |acc, &c| acc * u + c);
            assert!((estrin(&m, u) - horner).abs() < 1e-14);
            let mut short = [0.0; 16];
            short[..8].copy_from_slice(&m[..8]);
            for len in [8, 12, 16] {
                assert_eq!(
                    estrin(&short[..len], u).to_bits(),
                    estrin(&m[..8], u).to_bits()
                );
            }
        }
        assert_eq!(estrin(&m, 0.0), m[0]);
    }

    #[test]
    fn a_cubic_is_fitted_by_degree_3() {
        let b = CubicBezier::new(
            DVec3::new(0.0, 1.0, 2.0),
            DVec3::new(3.0, -1.0, 0.5),
            DVec3::new(-2.0, 4.0, 1.0),
            DVec3::new(1.0, 1.0, -3.0),
        );
        let fit = fit_segment(|u| b.eval(u), 4.0).expect("a cubic fits");
        assert_eq!(fit.degree, 3);
        assert_eq!(fit.eval(0.0), b.c0);
        for i in 0..=100 {
            let u = i as f64 / 100.0;
            assert!((fit.eval(u) - b.eval(u)).length() < 1e-13);
        }
    }

    /// S2's keys (`benches/poses.rs`): extrinsic xyz Euler angles 15k°, 25k°, 10k°.
    fn s2_segment(i: usize) -> CubicBezier<DQuat> {
        let keys = (0..10)
            .map(|k| {
                let k = k as f64;
                let q = DQuat::from_rotation_z((10.0 * k).to_radians())
                    * DQuat::from_rotation_y((25.0 * k).to_radians())
                    * DQuat::from_rotation_x((15.0 * k).to_radians());
                crate::spline::Key {
                    t: k,
                    value: q,
                    inn: None,
                    out: None,
                }
            })
            .collect();
        let c = crate::spline::Channel::new(
            keys,
            crate::spline::Interpolation::CatmullRom,
            crate::spline::Ends::Reflect,
        )
        .unwrap();
        c.segments()[i].bezier
    }

    #[test]
    fn quaternion_segments_are_fitted_within_the_tolerance() {
        for i in 0..9 {
            let b = s2_segment(i);
            let p = PreparedBezier::new(&b);
            let fit = fit_segment(|u| p.eval(u), 1.0).expect("S2's segments fit");
            assert_eq!(fit.degree, 11, "segment {i}");
            let start = DVec4::from(b.c0);
            assert_eq!(
                DQuat::from_fit(fit.eval(0.0), start),
                b.c0,
                "the key exactly"
            );
            for j in 0..=1000 {
                let u = j as f64 / 1000.0;
                let q = DQuat::from_fit(fit.eval(u), start);
                let d = (DVec4::from(q) - DVec4::from(p.eval(u))).length();
                assert!(d <= TOLERANCE, "segment {i}, u = {u}: {d:e}");
                assert!((q.length() - 1.0).abs() < 1e-15, "|q| = {}", q.length());
            }
        }
    }

    #[test]
    fn a_segment_beyond_degree_15_is_refused() {
        // Controls that zigzag by 0.2–0.4 rad: the coefficients fall by only about 5 a degree.
        let q = |x: f64, y: f64, z: f64| DQuat::from_euler(glam::EulerRot::ZYX, z, y, x);
        let b = CubicBezier::new(
            q(0.0, 0.1, 0.2),
            q(0.2, 0.3, 0.1),
            q(0.3, 0.2, 0.5),
            q(0.5, 0.6, 0.4),
        );
        let p = PreparedBezier::new(&b);
        assert!(fit_segment(|u| p.eval(u), 1.0).is_none());
    }

    #[test]
    fn a_jump_is_refused() {
        // A curve with a corner (the short way changing inside the segment) is not fitted.
        let fit = fit_segment(|u: f64| if u < 0.37 { 0.0 } else { 1.0 }, 1.0);
        assert!(fit.is_none());
        let kink = fit_segment(|u: f64| (u - 0.41).abs(), 1.0);
        assert!(kink.is_none());
    }
}
