//! Cubic Bezier segments, evaluated by de Casteljau's repeated interpolation.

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
    pub f: T,
    pub g: T,
    pub h: T,
    pub m: T,
    pub n: T,
    pub value: T,
}

impl<T: SplineValue> CubicBezier<T> {
    /// The segment with these four control values.
    #[must_use]
    pub fn new(c0: T, d: T, e: T, c1: T) -> Self {
        CubicBezier { c0, d, e, c1 }
    }

    /// The value at `u ∈ [0, 1]` by de Casteljau (with `slerp` for quaternions).
    /// Exactly `c0` at `u = 0` and `c1` at `u = 1`.
    #[must_use]
    #[inline]
    pub fn eval(&self, u: f64) -> T {
        self.construction(u).value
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
