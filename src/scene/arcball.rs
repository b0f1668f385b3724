//! The arcball rotation form: a mouse drag on a sphere drawn over the image becomes a
//! rotation key (Gortler's arcball: a rotation of 2φ about `v1 × v2`).
//!
//! ```text
//! pixels (x right, y down)  →  eye coordinates (x right, y up, z toward the viewer):
//!     ex = x − cx,  ey = cy − y,  ez = sqrt(r² − ex² − ey²)
//!     (outside the circle, (ex, ey) is scaled to length r and ez = 0: the rim)
//!     v = normalize(ex, ey, ez)
//! the drag from v1 to v2:        q = [v1 · v2; v1 × v2]
//! in world coordinates:          R_eye q R_eye⁻¹
//! the key's local rotation:      R_parent⁻¹ (R_eye q R_eye⁻¹) R_parent · c_prev
//! ```
//!
//! `R_eye` is the camera's world rotation and `R_parent` the parent's at the key's time;
//! `c_prev` is the previous rotation key's value (the identity for the first), so a sequence
//! of drag keys composes like an interactive arcball session.

use glam::{DQuat, DVec2, DVec3};
use toml::Spanned;

use super::keys::KeyContext;
use super::load::{Loader, Result};
use super::raw;

impl Loader<'_> {
    /// An arcball key's value at time `t`, after the channel's previous rotation key `prev`.
    pub(super) fn arcball(
        &self,
        a: &Spanned<raw::Arcball>,
        ctx: &KeyContext,
        t: f64,
        prev: DQuat,
        owner: &str,
    ) -> Result<DQuat> {
        let Some(frame) = &ctx.arcball else {
            return Err(self.err(
                a.span(),
                format!("{owner} cannot use an arcball drag"),
                "arcball drags turn objects in the camera's frame: use another rotation form for the camera",
            ));
        };
        let point = |v: &Spanned<Vec<f64>>, what: &str| -> Result<DVec2> {
            match v.get_ref()[..] {
                [x, y] if x.is_finite() && y.is_finite() && x.abs() <= 1e9 && y.abs() <= 1e9 => {
                    Ok(DVec2::new(x, y))
                }
                _ => Err(self.err(
                    v.span(),
                    format!("{what} must be [x, y], two finite pixel coordinates"),
                    "pixels of the render size: x to the right, y down, from the top-left corner",
                )),
            }
        };
        let a = a.get_ref();
        let (w, h) = frame.size;
        let from = point(&a.from, "from")?;
        let to = point(&a.to, "to")?;
        let center = match &a.center {
            Some(c) => point(c, "center")?,
            None => DVec2::new(w / 2.0, h / 2.0),
        };
        let radius = match &a.radius {
            Some(r) => self.number(r, "radius", |x| x > 0.0 && x <= 1e9, "above 0 (pixels)")?,
            None => 0.45 * w.min(h),
        };
        let drag = arcball_drag(from, to, center, radius);
        let eye = frame.eye.pose_at(t).r;
        Ok(arcball_key(drag, eye, (frame.parent)(t), prev))
    }
}

/// A pixel position on the arcball's sphere, as a unit vector in eye coordinates (x right,
/// y up, z toward the viewer). `radius` must be above 0. A point outside the circle is
/// clamped to the rim (`ez = 0`); the centre itself is `(0, 0, 1)`.
#[must_use]
pub fn arcball_point(p: DVec2, center: DVec2, radius: f64) -> DVec3 {
    let (ex, ey) = (p.x - center.x, center.y - p.y);
    let d2 = ex * ex + ey * ey;
    let r2 = radius * radius;
    if d2 > r2 {
        let s = radius / d2.sqrt();
        DVec3::new(ex * s, ey * s, 0.0).normalize()
    } else {
        DVec3::new(ex, ey, (r2 - d2).sqrt()).normalize()
    }
}

/// The drag's rotation in eye coordinates, `q = [v1 · v2; v1 × v2]`: a rotation by twice the
/// angle between `v1` and `v2`, about `v1 × v2`. A unit quaternion because `v1` and `v2`
/// are unit vectors; `from = to` gives the identity.
#[must_use]
pub fn arcball_drag(from: DVec2, to: DVec2, center: DVec2, radius: f64) -> DQuat {
    let v1 = arcball_point(from, center, radius);
    let v2 = arcball_point(to, center, radius);
    let k = v1.cross(v2);
    DQuat::from_xyzw(k.x, k.y, k.z, v1.dot(v2)).normalize()
}

/// The key's local rotation: `R_parent⁻¹ (R_eye q R_eye⁻¹) R_parent · c_prev`, so that the
/// object's world rotation becomes the world-space drag applied after the previous key's
/// world rotation (`R_parent c_key = (R_eye q R_eye⁻¹) R_parent c_prev`).
#[must_use]
pub fn arcball_key(drag: DQuat, eye: DQuat, parent: DQuat, prev: DQuat) -> DQuat {
    let world = eye * drag * eye.conjugate();
    (parent.conjugate() * world * parent * prev).normalize()
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use super::*;

    const C: DVec2 = DVec2::new(80.0, 45.0);
    const R: f64 = 40.5; // 0.45 · min(160, 90)

    /// Angle in radians and unit axis of a rotation (axis along +k for angle ∈ [0, π]).
    fn angle_axis(q: DQuat) -> (f64, DVec3) {
        let (axis, angle) = q.to_axis_angle();
        (angle, axis)
    }

    fn same_rotation(a: DQuat, b: DQuat) -> bool {
        a.dot(b).abs() > 1.0 - 1e-12
    }

    #[test]
    fn centre_to_rim_is_half_a_turn_about_the_in_plane_axis() {
        // To the right: v1 = +z, v2 = +x, v1 × v2 = +y; q = [0; 0, 1, 0].
        let q = arcball_drag(C, C + DVec2::new(R, 0.0), C, R);
        assert!((q.w).abs() < 1e-15 && (q.y - 1.0).abs() < 1e-15, "{q}");
        let (angle, axis) = angle_axis(q);
        assert!((angle - PI).abs() < 1e-12 && (axis - DVec3::Y).length() < 1e-12);
        // Upward on screen (y down in pixels): v2 = +y, axis +z × +y = −x.
        let up = arcball_drag(C, C - DVec2::new(0.0, R), C, R);
        assert!(
            (DVec3::new(up.x, up.y, up.z) + DVec3::X).length() < 1e-15,
            "{up}"
        );
        // A diagonal drag past the rim is clamped to the rim: still half a turn, about the
        // in-plane axis perpendicular to the drag.
        let d = arcball_drag(C, C + DVec2::new(100.0, 100.0), C, R);
        let want = DVec3::new(1.0, 1.0, 0.0).normalize();
        assert!(d.w.abs() < 1e-15, "{d}");
        assert!((DVec3::new(d.x, d.y, d.z) - want).length() < 1e-12, "{d}");
    }

    #[test]
    fn rim_to_centre_is_the_reverse() {
        for to in [
            DVec2::new(R, 0.0),
            DVec2::new(-3.0, 40.0),
            DVec2::new(10.0, -20.0),
        ] {
            let there = arcball_drag(C, C + to, C, R);
            let back = arcball_drag(C + to, C, C, R);
            assert!(
                (back - there.conjugate()).length() < 1e-15,
                "{there} vs {back}"
            );
            assert!(same_rotation(back * there, DQuat::IDENTITY));
        }
    }

    #[test]
    fn rotation_is_twice_the_angle_between_the_sphere_points() {
        // Halfway to the rim: v2 = (½, 0, √3/2), 30° from +z, so a 60° rotation about +y.
        let q = arcball_drag(C, C + DVec2::new(R / 2.0, 0.0), C, R);
        let (angle, axis) = angle_axis(q);
        assert!((angle - PI / 3.0).abs() < 1e-12, "{}", angle.to_degrees());
        assert!((axis - DVec3::Y).length() < 1e-12);
        // The rotation carries v1 to v2 rotated on by the same angle again (2φ): +z ↦ the
        // point 60° from +z toward +x.
        let v = q * DVec3::Z;
        let want = DVec3::new((PI / 3.0).sin(), 0.0, (PI / 3.0).cos());
        assert!((v - want).length() < 1e-12, "{v}");
        assert_eq!(arcball_drag(C, C, C, R), DQuat::IDENTITY);
    }

    #[test]
    fn drag_keys_compose_in_the_camera_frame_and_through_the_parent() {
        let d1 = arcball_drag(C, C + DVec2::new(R / 2.0, 0.0), C, R);
        let d2 = arcball_drag(C, C + DVec2::new(0.0, -R / 3.0), C, R);
        // Identity camera and parent: two drags give d2 · d1, like an interactive session.
        let k1 = arcball_key(d1, DQuat::IDENTITY, DQuat::IDENTITY, DQuat::IDENTITY);
        let k2 = arcball_key(d2, DQuat::IDENTITY, DQuat::IDENTITY, k1);
        assert!(same_rotation(k2, d2 * d1), "{k2} vs {}", d2 * d1);
        // A camera turned 90° about +y: an upward drag is half a turn about the camera's
        // own x axis, which is world `eye · +x` (= −z).
        let eye = DQuat::from_rotation_y(PI / 2.0);
        let up = arcball_drag(C, C - DVec2::new(0.0, R), C, R); // half a turn about eye −x
        let k = arcball_key(up, eye, DQuat::IDENTITY, DQuat::IDENTITY);
        let (angle, axis) = angle_axis(k);
        assert!((angle - PI).abs() < 1e-12);
        assert!(
            (axis.abs() - (eye * DVec3::X).abs()).length() < 1e-12,
            "{axis}"
        );
        // With a parent, the world rotation is the world drag after the previous world one.
        let parent = DQuat::from_axis_angle(DVec3::new(1.0, 2.0, -0.5).normalize(), 0.8);
        let prev = DQuat::from_rotation_z(0.4);
        let eye = DQuat::from_axis_angle(DVec3::new(-0.3, 1.0, 0.2).normalize(), 1.1);
        let k = arcball_key(d1, eye, parent, prev);
        let world_after = parent * k;
        let want = eye * d1 * eye.conjugate() * parent * prev;
        assert!(same_rotation(world_after, want), "{world_after} vs {want}");
    }
}
