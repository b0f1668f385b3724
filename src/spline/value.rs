//! The operations a spline needs from its values.

use std::ops::{Add, Mul};

use glam::{DQuat, DVec2, DVec3, DVec4};

/// A value a spline can interpolate: numbers, vectors, unit quaternions.
///
/// | operation | vectors | unit quaternions |
/// |---|---|---|
/// | `between(a, b)` | `b − a` | `short(b a⁻¹)` |
/// | `scale(δ, α)` | `α δ` | `δ^α` |
/// | `offset(a, δ)` | `a + δ` | `δ a` |
/// | `lerp(a, b, u)` | `(1−u) a + u b` | `slerp(a, b, u) = short(b a⁻¹)^u a` |
/// | `distance(a, b)` | `‖b − a‖` | `min(‖b − a‖, ‖b + a‖)` (4-vector norm; `q ≡ −q`) |
/// | `aligned_to(a, r)` | `a` | `a` or `−a`, whichever has `a·r ≥ 0` |
/// | `antipode(a)` | `a` | `−a` |
/// | `opposes(a, b)` | never | `a·b < 0` |
/// | `flat(a)` | `a` | `(x, y, z, w)` as a 4-vector |
pub trait SplineValue: Copy + std::fmt::Debug {
    /// What [`SplineValue::between`] returns: a vector, or a rotation between two rotations.
    type Delta: Copy;
    /// The difference that takes `from` to `to`.
    fn between(from: Self, to: Self) -> Self::Delta;
    /// The difference scaled by `alpha` (any real number, negative too).
    fn scale(delta: Self::Delta, alpha: f64) -> Self::Delta;
    /// `self` moved by `delta`.
    fn offset(self, delta: Self::Delta) -> Self;
    /// Interpolation from `a` (`u = 0`) to `b` (`u = 1`); exactly `a` at `u = 0`, and `b` at
    /// `u = 1` (vectors exactly; quaternions up to rounding and sign).
    fn lerp(a: Self, b: Self, u: f64) -> Self;
    /// How far apart two values are, as the same value (`q` and `−q` are one rotation, so
    /// their distance is 0). Used for the cyclic-closure check (within 1e-5).
    fn distance(a: Self, b: Self) -> f64;
    /// The representative of `self` nearest `reference`: `self` for vectors; `±self` with a
    /// non-negative 4-vector dot product for quaternions. The same value either way; used to
    /// keep a quaternion channel's output on one hemisphere so that its components are
    /// continuous in time.
    #[must_use]
    fn aligned_to(self, reference: Self) -> Self;

    /// The other representative of the same value: `−q` for quaternions (the same rotation);
    /// `self` for vectors, which have only one.
    #[must_use]
    fn antipode(self) -> Self;
    /// True when `a` is on the far side of `b` (quaternions: `a · b < 0`); never for vectors.
    fn opposes(a: Self, b: Self) -> bool;

    /// A fixed pair `(a, b)` prepared for [`SplineValue::arc_at`]: whatever of `lerp(a, b, u)`
    /// does not depend on `u`, computed once.
    type Arc: Copy + std::fmt::Debug + PartialEq;
    /// Prepares `lerp(a, b, ·)`.
    fn arc(a: Self, b: Self) -> Self::Arc;
    /// `lerp(a, b, u)` from the prepared pair: the same value (vectors: the same arithmetic;
    /// quaternions: equal up to rounding), exactly `a` at `u = 0`.
    fn arc_at(arc: &Self::Arc, u: f64) -> Self;

    /// Whether [`super::Channel::new`] fits cubic segments by polynomials (`fit.rs`): for
    /// quaternions, whose de Casteljau is a chain of slerps; not for vectors, whose de
    /// Casteljau already is a cubic polynomial (six lerps, as cheap as any other form, and
    /// these are its exact bits).
    const FIT: bool;
    /// The value's components as a vector (`f64`, `DVec3`, …: the value itself; quaternions:
    /// the 4-vector `(x, y, z, w)`), in which a segment's curve is fitted by a polynomial
    /// (`fit.rs`). Only sums and multiples by numbers are taken in it.
    type Flat: Copy
        + std::fmt::Debug
        + PartialEq
        + Add<Output = Self::Flat>
        + Mul<f64, Output = Self::Flat>;
    /// The zero of [`SplineValue::Flat`].
    const FLAT_ZERO: Self::Flat;
    /// `self` as its components.
    fn flat(self) -> Self::Flat;
    /// The value with components `p`, a point of a fitted curve (`fit.rs`) whose components
    /// at `u = 0` are `start`: `p` itself for vectors; for quaternions `p` brought back to
    /// the sphere of radius `|start|` (the key's own length, 1 to rounding) by one Newton
    /// step, `p (1 + (|start|² − |p|²) / 2)`, which leaves `start` itself unchanged and
    /// brings a fit's length error `δ` (≤ 1e-13) down to `O(δ²)`.
    fn from_fit(p: Self::Flat, start: Self::Flat) -> Self;
    /// The Euclidean length of a component vector.
    fn flat_length(p: Self::Flat) -> f64;
}

macro_rules! linear_value {
    ($t:ty, $norm:expr, $zero:expr) => {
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
            #[inline]
            fn distance(a: Self, b: Self) -> f64 {
                let norm: fn($t) -> f64 = $norm;
                norm(b - a)
            }
            #[inline]
            fn aligned_to(self, _reference: Self) -> Self {
                self
            }
            #[inline]
            fn antipode(self) -> Self {
                self
            }
            #[inline]
            fn opposes(_a: Self, _b: Self) -> bool {
                false
            }
            type Arc = ($t, $t);
            #[inline]
            fn arc(a: Self, b: Self) -> ($t, $t) {
                (a, b)
            }
            #[inline]
            fn arc_at(arc: &($t, $t), u: f64) -> Self {
                Self::lerp(arc.0, arc.1, u)
            }
            const FIT: bool = false;
            type Flat = $t;
            const FLAT_ZERO: $t = $zero;
            #[inline(always)]
            fn flat(self) -> $t {
                self
            }
            #[inline(always)]
            fn from_fit(p: $t, _start: $t) -> Self {
                p
            }
            #[inline]
            fn flat_length(p: $t) -> f64 {
                let norm: fn($t) -> f64 = $norm;
                norm(p)
            }
        }
    };
}

linear_value!(f64, f64::abs, 0.0);
linear_value!(DVec2, DVec2::length, DVec2::ZERO);
linear_value!(DVec3, DVec3::length, DVec3::ZERO);
// A quaternion as four numbers: glTF's CUBICSPLINE rotations are per-component Hermite
// curves, normalised afterwards.
linear_value!(DVec4, DVec4::length, DVec4::ZERO);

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
    #[inline(always)]
    fn lerp(a: Self, b: Self, u: f64) -> Self {
        super::slerp(a, b, u)
    }
    #[inline]
    fn distance(a: Self, b: Self) -> f64 {
        let (a, b) = (DVec4::from(a), DVec4::from(b));
        (b - a).length().min((b + a).length())
    }
    #[inline]
    fn aligned_to(self, reference: Self) -> Self {
        if self.dot(reference) < 0.0 {
            -self
        } else {
            self
        }
    }
    #[inline]
    fn antipode(self) -> Self {
        -self
    }
    #[inline]
    fn opposes(a: Self, b: Self) -> bool {
        a.dot(b) < 0.0
    }
    type Arc = QuatArc;
    #[inline]
    fn arc(a: Self, b: Self) -> QuatArc {
        QuatArc::new(a, b)
    }
    #[inline(always)]
    fn arc_at(arc: &QuatArc, u: f64) -> Self {
        arc.at(u)
    }
    const FIT: bool = true;
    type Flat = DVec4;
    const FLAT_ZERO: DVec4 = DVec4::ZERO;
    #[inline(always)]
    fn flat(self) -> DVec4 {
        DVec4::from(self)
    }
    #[inline(always)]
    fn from_fit(p: DVec4, start: DVec4) -> Self {
        let gap = super::quat::dot4(start, start) - super::quat::dot4(p, p);
        DQuat::from_vec4(p * (1.0 + 0.5 * gap))
    }
    #[inline]
    fn flat_length(p: DVec4) -> f64 {
        p.length()
    }
}

/// `slerp(a, b, ·)` with its `u`-independent part done: with [`super::slerp`]'s notation,
/// `a`, the unit 4-vector `r / s` orthogonal to `a` and the angle `θ ∈ [0, π/2]` (`short(b a⁻¹)
/// = [cos θ; sin θ k]`, `r / s = k a`), so that `slerp(a, b, u) = cos uθ a + sin uθ (r / s)`
/// costs one `sin_cos` and eight multiplications.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuatArc {
    a: DVec4,
    r: DVec4,
    theta: f64,
}

impl QuatArc {
    /// Prepares `slerp(a, b, ·)`. For `b = ±a` exactly (`s = 0`) the arc is the point `a`.
    #[must_use]
    pub fn new(a: DQuat, b: DQuat) -> Self {
        let (a, b) = (DVec4::from(a), DVec4::from(b));
        let dot = a.dot(b);
        let (b, c) = if dot < 0.0 { (-b, -dot) } else { (b, dot) };
        let r = b - a * c;
        let s = r.length();
        if s > 0.0 {
            QuatArc {
                a,
                r: r / s,
                theta: s.atan2(c),
            }
        } else {
            QuatArc {
                a,
                r: DVec4::ZERO,
                theta: 0.0,
            }
        }
    }

    /// `slerp(a, b, u)`; exactly `a` at `u = 0`.
    #[must_use]
    #[inline(always)]
    pub fn at(&self, u: f64) -> DQuat {
        let (s, c) = super::trig::sin_cos(u * self.theta);
        DQuat::from_vec4(self.a * c + self.r * s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quaternion_distance_is_up_to_sign() {
        let q = DQuat::from_axis_angle(DVec3::new(1.0, 2.0, 3.0).normalize(), 2.0);
        assert!(DQuat::distance(q, -q) < 1e-15);
        assert!(DQuat::distance(q, q) < 1e-15);
        let r = DQuat::from_axis_angle(DVec3::Z, 0.1);
        // ‖r − 1‖ = 2 sin(0.1/4) for a rotation by 0.1 rad.
        let d = DQuat::distance(DQuat::IDENTITY, r);
        assert!((d - 2.0 * (0.025f64).sin()).abs() < 1e-15, "{d}");
    }

    #[test]
    fn aligned_to_keeps_the_rotation_and_the_hemisphere() {
        let q = DQuat::from_axis_angle(DVec3::Y, 3.0);
        let a = (-q).aligned_to(q);
        assert_eq!(a, q);
        assert!(a.dot(q) >= 0.0);
        assert_eq!(DVec3::X.aligned_to(-DVec3::X), DVec3::X);
    }

    #[test]
    fn vector_distance_is_the_length_of_the_difference() {
        assert_eq!(DVec3::distance(DVec3::ZERO, DVec3::new(3.0, 4.0, 0.0)), 5.0);
        assert_eq!(f64::distance(2.0, -1.5), 3.5);
    }
}
