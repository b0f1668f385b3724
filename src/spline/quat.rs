//! Quaternion operations of the spec: `short`, power, `slerp`.

use glam::DQuat;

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

/// `slerp(q0, q1, α) = short(q1 q0⁻¹)^α q0`: always the short way; exactly `q0` at `α = 0`.
#[must_use]
#[inline]
pub fn slerp(q0: DQuat, q1: DQuat, alpha: f64) -> DQuat {
    qpow(short(q1 * q0.conjugate()), alpha) * q0
}
