//! The operations a spline needs from its values.

use glam::{DQuat, DVec2, DVec3};

/// A value a spline can interpolate: numbers, vectors, unit quaternions.
///
/// | operation | vectors | unit quaternions |
/// |---|---|---|
/// | `between(a, b)` | `b − a` | `short(b a⁻¹)` |
/// | `scale(δ, α)` | `α δ` | `δ^α` |
/// | `offset(a, δ)` | `a + δ` | `δ a` |
/// | `lerp(a, b, u)` | `(1−u) a + u b` | `slerp(a, b, u) = short(b a⁻¹)^u a` |
pub trait SplineValue: Copy + std::fmt::Debug {
    /// What [`SplineValue::between`] returns: a vector, or a rotation between two rotations.
    type Delta: Copy;
    /// The difference that takes `from` to `to`.
    fn between(from: Self, to: Self) -> Self::Delta;
    /// The difference scaled by `alpha` (any real number, negative too).
    fn scale(delta: Self::Delta, alpha: f64) -> Self::Delta;
    /// `self` moved by `delta`.
    fn offset(self, delta: Self::Delta) -> Self;
    /// Interpolation from `a` (`u = 0`) to `b` (`u = 1`); exact at both ends.
    fn lerp(a: Self, b: Self, u: f64) -> Self;
}

macro_rules! linear_value {
    ($t:ty) => {
        impl SplineValue for $t {
            type Delta = $t;
            #[inline]
            fn between(from: Self, to: Self) -> Self {
                to - from
            }
            #[inline]
            fn scale(delta: Self, alpha: f64) -> Self {
                delta * alpha
            }
            #[inline]
            fn offset(self, delta: Self) -> Self {
                self + delta
            }
            /// `(1−u) a + u b`: exactly `a` at `u = 0` and exactly `b` at `u = 1`.
            #[inline]
            fn lerp(a: Self, b: Self, u: f64) -> Self {
                a * (1.0 - u) + b * u
            }
        }
    };
}

linear_value!(f64);
linear_value!(DVec2);
linear_value!(DVec3);

impl SplineValue for DQuat {
    type Delta = DQuat;
    #[inline]
    fn between(from: Self, to: Self) -> Self {
        super::short(to * from.conjugate())
    }
    #[inline]
    fn scale(delta: Self, alpha: f64) -> Self {
        super::qpow(delta, alpha)
    }
    #[inline]
    fn offset(self, delta: Self) -> Self {
        delta * self
    }
    #[inline]
    fn lerp(a: Self, b: Self, u: f64) -> Self {
        super::slerp(a, b, u)
    }
}
