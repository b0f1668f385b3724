//! Quaternion operations of the spec: `short`, power, `slerp`.

use glam::{DQuat, DVec4};

/// `short(q)`: `q` when `q.w ≥ 0`, else `−q` (the same rotation, the short way).
#[must_use]
#[inline]
pub fn short(q: DQuat) -> DQuat {
    if q.w >= 0.0 {
        q
    } else {
        -q
    }
}

/// The power `q^α` of a unit quaternion: for `q = [cos θ; sin θ k]` with `θ ∈ [0, π]`,
/// `q^α = [cos αθ; sin αθ k]`.
///
/// Computed as `[cos αθ; sin αθ (v / |v|)]` with `θ = atan2(|v|, w)` (accurate over the
/// whole range, unlike `acos w` near the identity and near 180°), so it is exact and finite
/// near the identity (where `sin αθ / sin θ → α`) and never NaN for finite input.
/// Callers that want the short way apply [`short`] first.
#[must_use]
#[inline]
pub fn qpow(q: DQuat, alpha: f64) -> DQuat {
    let v = glam::DVec3::new(q.x, q.y, q.z);
    let s = v.length();
    if s <= 1e-12 {
        // sin θ ≈ 0: q ≈ ±1, the identity rotation, whose axis is undefined. Near θ = 0 the
        // series `[cos αθ; α v]` is exact to rounding (its error is O(θ²) ≈ 1e-24); for
        // q ≈ −1 (θ ≈ π, same rotation as the identity) the spec's answer is the identity.
        return if q.w >= 0.0 {
            DQuat::from_xyzw(v.x * alpha, v.y * alpha, v.z * alpha, 1.0)
        } else {
            DQuat::IDENTITY
        };
    }
    // The unit axis k = v/|v|, computed beside atan2 rather than after sin_cos: a division
    // off the critical path. sin(αθ) k has unit length with cos αθ even if |q| is off by
    // rounding.
    let k = v * (1.0 / s);
    let theta = s.atan2(q.w);
    let (sin_a, cos_a) = (alpha * theta).sin_cos();
    DQuat::from_xyzw(k.x * sin_a, k.y * sin_a, k.z * sin_a, cos_a)
}

/// `a · b` summed as a tree, `(a.x b.x + a.y b.y) + (a.z b.z + a.w b.w)`: one addition less
/// on the critical path than the running sum.
#[inline(always)]
pub(super) fn dot4(a: DVec4, b: DVec4) -> f64 {
    (a.x * b.x + a.y * b.y) + (a.z * b.z + a.w * b.w)
}

/// `slerp(q0, q1, α) = short(q1 q0⁻¹)^α q0`: always the short way; exactly `q0` at `α = 0`.
///
/// For unit quaternions this is evaluated as the equal expression
///
/// ```text
/// q1' = ±q1 with c = q0 · q1' ≥ 0        (short(q1 q0⁻¹) = [c; …]: its w is q0 · q1)
/// r = q1' − c q0,  s = |r|,  θ = atan2(s, c) ∈ [0, π/2]
/// slerp = cos(αθ) q0 + sin(αθ) r / s
/// ```
///
/// (`short(q1 q0⁻¹) = [cos θ; sin θ k]` and `[cos αθ; sin αθ k] q0 = cos αθ q0 + sin αθ (k q0)`,
/// where `k q0 = r / s` is the unit 4-vector orthogonal to `q0` in the plane of `q0, q1'`).
/// It needs no quaternion product, and its trigonometry is `super::trig`'s: for the usual
/// short arc (`θ ≤ π/4`, `α ∈ [0, 1]`) both weights straight from `s²` and `c`, without a
/// square root; otherwise `θ` and then `sin_cos(αθ)` (std's beyond `|αθ| ≤ π`, and std's
/// `atan2` for input more than 1e-12 off the unit sphere). `θ` is well conditioned from `(s, c)` at every angle; near `q0 = ±q1`
/// `sin(αθ) / s → α`, and for `s = 0` (`q1 = ±q0` exactly) the result is `q0`, as the power
/// of the identity is the identity.
#[must_use]
#[inline(always)]
pub fn slerp(q0: DQuat, q1: DQuat, alpha: f64) -> DQuat {
    let a = DVec4::from(q0);
    let b = DVec4::from(q1);
    let dot = dot4(a, b);
    // A select, not a branch: the sign is data. c = |dot| does not wait for it.
    let b = b * if dot < 0.0 { -1.0 } else { 1.0 };
    let c = dot.abs();
    let r = b - a * c;
    let s2 = dot4(r, r);
    if s2.is_nan() || s2 <= 0.0 {
        return q0;
    }
    // s² + c² = |q1|² for unit q0: on the unit circle (to rounding) for unit input, where
    // `trig` applies; elsewhere std's `atan2`, which does not care about the scale.
    let unit = (s2 + c * c - 1.0).abs() <= 1e-12;
    if unit && s2 <= c * c && (0.0..=1.0).contains(&alpha) {
        // θ ≤ π/4 (a rotation of at most 90°), the usual case: no square root on the way.
        let (cos_a, sin_over_s) = super::trig::short_arc_weights(s2, c, alpha);
        return DQuat::from_vec4(a * cos_a + r * sin_over_s);
    }
    let s = s2.sqrt();
    let theta = if unit {
        super::trig::unit_angle(s, s2, c)
    } else {
        s.atan2(c)
    };
    let (sin_a, cos_a) = super::trig::sin_cos(alpha * theta);
    DQuat::from_vec4(a * cos_a + r * (sin_a / s))
}
