//! Cubic Bezier segments, evaluated by de Casteljau's repeated interpolation.

use std::ops::{Add, Mul, Sub};

use super::SplineValue;

/// A cubic Bezier segment with control values `c0, d, e, c1` (Gortler §9: `c_i, d_i, e_i,
/// c_{i+1}`), in any [`SplineValue`] space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CubicBezier<T> {
    /// Start value (`u = 0`).
    pub c0: T,
    /// First inner control.
    pub d: T,
    /// Second inner control.
    pub e: T,
    /// End value (`u = 1`).
    pub c1: T,
}

/// Every point of de Casteljau's construction at one parameter `u`:
///
/// ```text
/// f = lerp(c0, d, u)   g = lerp(d, e, u)   h = lerp(e, c1, u)
/// m = lerp(f, g, u)    n = lerp(g, h, u)   value = lerp(m, n, u)
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeCasteljau<T> {
    /// `lerp(c0, d, u)`
    pub f: T,
    /// `lerp(d, e, u)`
    pub g: T,
    /// `lerp(e, c1, u)`
    pub h: T,
    /// `lerp(f, g, u)`
    pub m: T,
    /// `lerp(g, h, u)`
    pub n: T,
    /// `lerp(m, n, u)`: the point of the curve at `u`.
    pub value: T,
}

impl<T: SplineValue> CubicBezier<T> {
    /// The segment with these four control values.
    #[must_use]
    pub fn new(c0: T, d: T, e: T, c1: T) -> Self {
        CubicBezier { c0, d, e, c1 }
    }

    /// The value at `u ∈ [0, 1]` by de Casteljau (with `slerp` for quaternions).
    /// Exactly `c0` at `u = 0`; `c1` at `u = 1` (vectors exactly, quaternions up to rounding
    /// and sign).
    #[must_use]
    #[inline]
    pub fn eval(&self, u: f64) -> T {
        let mut points = [self.c0, self.d, self.e, self.c1];
        de_casteljau(&mut points, u)
    }

    /// All intermediate points of de Casteljau's construction at `u`.
    #[must_use]
    #[inline]
    pub fn construction(&self, u: f64) -> DeCasteljau<T> {
        let f = T::lerp(self.c0, self.d, u);
        let g = T::lerp(self.d, self.e, u);
        let h = T::lerp(self.e, self.c1, u);
        let m = T::lerp(f, g, u);
        let n = T::lerp(g, h, u);
        let value = T::lerp(m, n, u);
        DeCasteljau {
            f,
            g,
            h,
            m,
            n,
            value,
        }
    }
}

/// De Casteljau's algorithm for a Bezier curve of any degree `n = points.len() − 1`, in any
/// [`SplineValue`] space: `n` levels of repeated interpolation,
///
/// ```text
/// b_i^0 = points[i]      b_i^r = lerp(b_i^{r−1}, b_{i+1}^{r−1}, u)   (r = 1 … n)
/// value = b_0^n
/// ```
///
/// done in place (`points[i]` holds `b_i^r` after level `r`; the slice is used up). For a
/// cubic this is exactly [`CubicBezier::construction`]'s sequence of `lerp`s; surface patches
/// use it too, so curves and surfaces share one algorithm. Exactly `points[0]` at `u = 0`.
/// Returns `points[0]` unchanged for a single point; an empty slice is not a curve (panics).
#[must_use]
pub fn de_casteljau<T: SplineValue>(points: &mut [T], u: f64) -> T {
    de_casteljau_levels(points, u, 0);
    points[0]
}

/// Runs de Casteljau's levels on `points` until `keep` + 1 points remain (`keep = 1` stops at
/// the last level's two points `b_0^{n−1}, b_1^{n−1}`, whose difference gives the derivative
/// `n (b_1^{n−1} − b_0^{n−1})`). `keep` ≥ the degree leaves `points` as they are.
pub fn de_casteljau_levels<T: SplineValue>(points: &mut [T], u: f64, keep: usize) {
    let n = points.len().saturating_sub(1);
    for level in 0..n.saturating_sub(keep) {
        for i in 0..n - level {
            points[i] = T::lerp(points[i], points[i + 1], u);
        }
    }
}

/// A [`CubicBezier`] prepared for many evaluations: the three first-level interpolations of
/// de Casteljau's construction run between fixed control pairs (`c0→d`, `d→e`, `e→c1`), so
/// their `u`-independent part is computed once ([`SplineValue::arc`]). For quaternions this
/// leaves, per evaluation, three `sin_cos` for the first level and three full slerps for the
/// second and third (each a dot product, a square root, an arctangent and a `sin_cos`),
/// instead of six full slerps: the same formula, equal up to rounding (`benches/poses.rs`
/// measures the difference). For vectors it is the same arithmetic as [`CubicBezier::eval`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreparedBezier<T: SplineValue> {
    arcs: [T::Arc; 3],
}

impl<T: SplineValue> PreparedBezier<T> {
    /// Prepares `b` for repeated evaluation (per value type, see [`SplineValue::arc`]).
    #[must_use]
    pub fn new(b: &CubicBezier<T>) -> Self {
        PreparedBezier {
            arcs: [T::arc(b.c0, b.d), T::arc(b.d, b.e), T::arc(b.e, b.c1)],
        }
    }

    /// The value at `u ∈ [0, 1]`: de Casteljau, as [`CubicBezier::eval`]; exactly `c0` at 0.
    #[must_use]
    #[inline]
    pub fn eval(&self, u: f64) -> T {
        let f = T::arc_at(&self.arcs[0], u);
        let g = T::arc_at(&self.arcs[1], u);
        let h = T::arc_at(&self.arcs[2], u);
        let m = T::lerp(f, g, u);
        let n = T::lerp(g, h, u);
        T::lerp(m, n, u)
    }
}

impl<T> CubicBezier<T>
where
    T: Copy + Add<Output = T> + Sub<Output = T> + Mul<f64, Output = T>,
{
    /// The Bernstein form `c(u) = c0 (1−u)³ + 3 d u (1−u)² + 3 e u² (1−u) + c1 u³` (vectors;
    /// equal to de Casteljau's value up to rounding).
    #[must_use]
    pub fn bernstein(&self, u: f64) -> T {
        let v = 1.0 - u;
        self.c0 * (v * v * v)
            + self.d * (3.0 * u * v * v)
            + self.e * (3.0 * u * u * v)
            + self.c1 * (u * u * u)
    }

    /// The derivative in `u`: `c'(u) = 3 [(d − c0)(1−u)² + 2 (e − d) u (1−u) + (c1 − e) u²]`,
    /// so `c'(0) = 3 (d − c0)` and `c'(1) = 3 (c1 − e)`. Divide by the segment's duration for
    /// the velocity in time.
    #[must_use]
    pub fn derivative(&self, u: f64) -> T {
        let v = 1.0 - u;
        ((self.d - self.c0) * (v * v)
            + (self.e - self.d) * (2.0 * u * v)
            + (self.c1 - self.e) * (u * u))
            * 3.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DQuat, DVec3};

    fn vec_bezier() -> CubicBezier<DVec3> {
        CubicBezier::new(
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 2.0, -1.0),
            DVec3::new(3.0, -1.0, 2.0),
            DVec3::new(4.0, 1.0, 0.5),
        )
    }

    #[test]
    fn de_casteljau_is_the_bernstein_form() {
        let b = vec_bezier();
        for i in 0..=32 {
            let u = i as f64 / 32.0;
            let (a, c) = (b.eval(u), b.bernstein(u));
            assert!((a - c).length() < 1e-14, "u = {u}: {a} vs {c}");
        }
        assert_eq!(b.eval(0.0), b.c0);
        assert_eq!(b.eval(1.0), b.c1);
    }

    #[test]
    fn generic_de_casteljau_is_the_cubic_construction_bit_for_bit() {
        let b = vec_bezier();
        for i in 0..=32 {
            let u = i as f64 / 32.0;
            let c = b.construction(u);
            assert_eq!(b.eval(u), c.value, "u = {u}");
            let mut p = [b.c0, b.d, b.e, b.c1];
            de_casteljau_levels(&mut p, u, 1);
            assert_eq!((p[0], p[1]), (c.m, c.n), "u = {u}");
        }
        // Degree 1 is lerp; degree 0 is the point itself.
        let (a, c) = (DVec3::new(1.0, 2.0, 3.0), DVec3::new(-1.0, 0.5, 4.0));
        assert_eq!(de_casteljau(&mut [a, c], 0.25), a * 0.75 + c * 0.25);
        assert_eq!(de_casteljau(&mut [a], 0.7), a);
    }

    #[test]
    fn derivative_matches_finite_differences_and_end_tangents() {
        let b = vec_bezier();
        assert_eq!(b.derivative(0.0), (b.d - b.c0) * 3.0);
        assert_eq!(b.derivative(1.0), (b.c1 - b.e) * 3.0);
        let h = 1e-5;
        for i in 1..16 {
            let u = i as f64 / 16.0;
            let fd = (b.eval(u + h) - b.eval(u - h)) / (2.0 * h);
            assert!((fd - b.derivative(u)).length() < 1e-8, "u = {u}");
        }
    }

    #[test]
    fn prepared_evaluation_equals_de_casteljau() {
        let b = vec_bezier();
        let p = PreparedBezier::new(&b);
        let q = CubicBezier::new(
            DQuat::from_rotation_x(0.3),
            DQuat::from_euler(glam::EulerRot::XYZ, 1.0, 2.0, 0.5),
            DQuat::from_rotation_z(-2.5),
            DQuat::from_euler(glam::EulerRot::XYZ, -0.5, 1.5, 3.0),
        );
        let pq = PreparedBezier::new(&q);
        for i in 0..=64 {
            let u = i as f64 / 64.0;
            assert_eq!(p.eval(u), b.eval(u), "vectors: the same arithmetic");
            let (a, c) = (pq.eval(u), q.eval(u));
            assert!(SplineValue::distance(a, c) < 1e-15, "u = {u}: {a} vs {c}");
        }
        assert_eq!(pq.eval(0.0), q.c0);
        // Nearly equal and identical control pairs stay finite.
        let z = DQuat::from_rotation_y(1.0);
        let flat = PreparedBezier::new(&CubicBezier::new(z, z, z, z));
        assert!(SplineValue::distance(flat.eval(0.4), z) < 1e-15);
    }
}
