//! Rigid body transforms (RBTs) and animated poses.

use glam::{DMat4, DQuat, DVec3};

use crate::spline::Channel;

mod hierarchy;

pub use hierarchy::{Hierarchy, HierarchyError};

/// The number of frames of a sequence `span` seconds long at `fps`:
/// `N = floor(span·fps + 1e-9) + 1`, frames `k = 0 … N−1` at `start + k/fps`. The `1e-9`
/// keeps a span that is a whole number of frames (`2.5 s` at 24 fps) from losing its last
/// frame to rounding. In `f64`, so that a limit can be checked before the count is cast.
#[must_use]
pub fn frame_count_f64(span: f64, fps: f64) -> f64 {
    (span * fps + 1e-9).floor() + 1.0
}

/// [`frame_count_f64`] as a count (saturating: callers refuse more than
/// [`crate::limits::MAX_FRAMES`] when the scene is loaded).
#[must_use]
pub fn frame_count(span: f64, fps: f64) -> u64 {
    frame_count_f64(span, fps) as u64
}

/// A rigid body transform: rotation `r` (unit quaternion) then translation `t`;
/// maps a point `p` to `t + r·p`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rbt {
    /// Translation: where the origin goes.
    pub t: DVec3,
    /// Rotation (unit quaternion), applied before the translation.
    pub r: DQuat,
}

impl Default for Rbt {
    fn default() -> Self {
        Rbt::IDENTITY
    }
}

impl Rbt {
    /// The identity: `t = 0`, `r = 1`.
    pub const IDENTITY: Rbt = Rbt {
        t: DVec3::ZERO,
        r: DQuat::IDENTITY,
    };

    /// The transform `p ↦ t + r·p`.
    #[must_use]
    pub fn new(t: DVec3, r: DQuat) -> Self {
        Rbt { t, r }
    }

    /// `self ∘ other`: first `other`, then `self` (world = parent ∘ local).
    #[must_use]
    #[inline]
    pub fn compose(&self, other: &Rbt) -> Rbt {
        Rbt {
            t: self.t + self.r * other.t,
            r: self.r * other.r,
        }
    }

    /// The inverse transform: `(t, r)⁻¹ = (−r⁻¹ t, r⁻¹)`.
    #[must_use]
    #[inline]
    pub fn inverse(&self) -> Rbt {
        let ri = self.r.conjugate();
        Rbt {
            t: -(ri * self.t),
            r: ri,
        }
    }

    /// `t + r·p`.
    #[must_use]
    #[inline]
    pub fn apply(&self, p: DVec3) -> DVec3 {
        self.t + self.r * p
    }

    /// The 4×4 matrix of this transform (column vectors).
    #[must_use]
    pub fn to_mat4(&self) -> DMat4 {
        DMat4::from_rotation_translation(self.r, self.t)
    }
}

/// The animated channels of an object or the camera. Translation, rotation and scale are
/// interpolated separately, as in Gortler ch. 9 (scale like translation).
#[derive(Debug, Clone, PartialEq)]
pub struct Animation {
    /// The translation channel (identity `0` without keys).
    pub translation: Channel<DVec3>,
    /// The rotation channel (identity `1` without keys).
    pub rotation: Channel<DQuat>,
    /// Keyed scale, multiplied component-wise with the object's static scale; `[1, 1, 1]`
    /// without keys.
    pub scale: Channel<DVec3>,
}

impl Animation {
    /// The local pose at time `t`. A channel with no keys is the identity.
    #[must_use]
    #[inline]
    pub fn pose_at(&self, t: f64) -> Rbt {
        Rbt {
            t: self.translation.eval(t).unwrap_or(DVec3::ZERO),
            r: self.rotation.eval(t).unwrap_or(DQuat::IDENTITY),
        }
    }

    /// The keyed scale at time `t` (`[1, 1, 1]` without scale keys).
    #[must_use]
    #[inline]
    pub fn scale_at(&self, t: f64) -> DVec3 {
        self.scale.eval(t).unwrap_or(DVec3::ONE)
    }

    /// Earliest and latest key time over every channel, if any channel has keys.
    #[must_use]
    pub fn time_range(&self) -> Option<(f64, f64)> {
        let ts = self.translation.keys().iter().map(|k| k.t);
        let rs = self.rotation.keys().iter().map(|k| k.t);
        let ss = self.scale.keys().iter().map(|k| k.t);
        ts.chain(rs).chain(ss).fold(None, |acc, t| match acc {
            None => Some((t, t)),
            Some((a, b)) => Some((a.min(t), b.max(t))),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn rbt() -> impl Strategy<Value = Rbt> {
        (
            prop::array::uniform3(-10.0..10.0f64),
            prop::array::uniform3(-1.0..1.0f64),
            -7.0..7.0f64,
        )
            .prop_filter_map("axis", |(t, a, angle)| {
                let a = DVec3::from_array(a);
                (a.length() > 0.1).then(|| {
                    Rbt::new(
                        DVec3::from_array(t),
                        DQuat::from_axis_angle(a.normalize(), angle),
                    )
                })
            })
    }

    fn point() -> impl Strategy<Value = DVec3> {
        prop::array::uniform3(-10.0..10.0f64).prop_map(DVec3::from_array)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(128))]

        /// `(a ∘ b)(p) = a(b(p))`, and the matrix applies the same transform.
        #[test]
        fn compose_applies_the_right_one_first(a in rbt(), b in rbt(), p in point()) {
            let ab = a.compose(&b);
            let want = a.apply(b.apply(p));
            prop_assert!((ab.apply(p) - want).length() < 1e-12, "{} vs {want}", ab.apply(p));
            let m = ab.to_mat4().transform_point3(p);
            prop_assert!((m - want).length() < 1e-12);
        }

        #[test]
        fn inverse_undoes(a in rbt(), p in point()) {
            let back = a.inverse().apply(a.apply(p));
            prop_assert!((back - p).length() < 1e-12, "{back} vs {p}");
            let id = a.compose(&a.inverse());
            prop_assert!(id.t.length() < 1e-12 && (id.r.w.abs() - 1.0).abs() < 1e-12);
        }

        #[test]
        fn composition_is_associative(a in rbt(), b in rbt(), c in rbt(), p in point()) {
            let l = a.compose(&b).compose(&c).apply(p);
            let r = a.compose(&b.compose(&c)).apply(p);
            prop_assert!((l - r).length() < 1e-11);
        }
    }
}
