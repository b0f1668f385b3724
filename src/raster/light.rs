//! Punctual lights: directional, point and spot (`KHR_lights_punctual`), as the shading stage
//! sees them.
//!
//! A light gives every surface point `p` a direction `L` toward the light (unit) and an
//! incoming light colour `E` that multiplies the Blinn-Phong terms (see the shading stage):
//!
//! ```text
//! directional:  L = −d                      E = c · I
//! point:        L = (x − p)/r, r = ‖x − p‖  E = c · I · F(r) / r²
//! spot:         as point, times S(cos α), cos α = d · (p − x)/r
//! F(r) = clamp(1 − (r/range)⁴, 0, 1)  (1 without a range)
//! S(c) = clamp((c − cos θ_outer) / max(0.001, cos θ_inner − cos θ_outer), 0, 1)²
//! ```
//!
//! with `d` the unit direction the light travels (a glTF light node's local `−z`), `x` its
//! position, `c` its linear colour and `I` its intensity. The extension gives directional
//! intensity in lux and point/spot intensity in candela; flipbook uses the numbers as they
//! are: 1 lux, or 1 cd seen from 1 m, is a light of colour value 1 (the strength of the
//! default TOML light). `F` and `S` are the falloffs the extension recommends. `r` is floored
//! at 1e-4 so that a light inside a surface stays finite.

#![warn(missing_docs)]

use glam::Vec3;

/// The kind of a punctual light and its cone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LightKind {
    /// Parallel rays along `direction`.
    Directional,
    /// Rays from `position` in every direction.
    Point,
    /// Rays from `position` inside a cone around `direction`: full strength inside
    /// `inner_cone`, none outside `outer_cone` (half-angles in radians,
    /// `0 ≤ inner < outer ≤ π/2`).
    Spot {
        /// Half-angle of full strength, radians.
        inner_cone: f32,
        /// Half-angle beyond which the light is dark, radians.
        outer_cone: f32,
    },
}

/// A light as the shading stage uses it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PunctualLight {
    /// Directional, point or spot.
    pub kind: LightKind,
    /// Linear colour times intensity.
    pub color: Vec3,
    /// World position (point and spot).
    pub position: Vec3,
    /// Unit world direction the light travels (directional and spot).
    pub direction: Vec3,
    /// Distance at which a point or spot light fades to zero; `None`: infinite.
    pub range: Option<f32>,
    /// Spot cone terms: `cos θ_outer` and `1 / max(0.001, cos θ_inner − cos θ_outer)`.
    cone: (f32, f32),
}

impl PunctualLight {
    /// A directional light travelling along `direction` (normalised here).
    #[must_use]
    pub fn directional(direction: Vec3, color: Vec3) -> PunctualLight {
        PunctualLight {
            kind: LightKind::Directional,
            color,
            position: Vec3::ZERO,
            direction: direction.normalize_or_zero(),
            range: None,
            cone: (0.0, 0.0),
        }
    }

    /// A point light at `position`.
    #[must_use]
    pub fn point(position: Vec3, color: Vec3, range: Option<f32>) -> PunctualLight {
        PunctualLight {
            kind: LightKind::Point,
            color,
            position,
            direction: Vec3::ZERO,
            range,
            cone: (0.0, 0.0),
        }
    }

    /// A spot light at `position` shining along `direction` (normalised here).
    #[must_use]
    pub fn spot(
        position: Vec3,
        direction: Vec3,
        color: Vec3,
        range: Option<f32>,
        inner_cone: f32,
        outer_cone: f32,
    ) -> PunctualLight {
        let (ci, co) = (inner_cone.cos(), outer_cone.cos());
        PunctualLight {
            kind: LightKind::Spot {
                inner_cone,
                outer_cone,
            },
            color,
            position,
            direction: direction.normalize_or_zero(),
            range,
            cone: (co, 1.0 / (ci - co).max(0.001)),
        }
    }

    /// `(L, E)` at surface point `p`: the unit direction toward the light and the light's
    /// colour arriving there (see the module docs). A directional light returns its own
    /// direction and colour unchanged, whatever `p`.
    #[inline]
    #[must_use]
    pub fn incident(&self, p: Vec3) -> (Vec3, Vec3) {
        if self.kind == LightKind::Directional {
            return (-self.direction, self.color);
        }
        let to = self.position - p;
        let r = to.length().max(1e-4);
        let l = to / r;
        let mut e = self.color / (r * r);
        if let Some(range) = self.range {
            let q = r / range;
            e *= (1.0 - q * q * q * q).clamp(0.0, 1.0);
        }
        if let LightKind::Spot { .. } = self.kind {
            let (cos_outer, scale) = self.cone;
            let c = self.direction.dot(-l);
            let s = ((c - cos_outer) * scale).clamp(0.0, 1.0);
            e *= s * s;
        }
        (l, e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).length() < 1e-5
    }

    #[test]
    fn directional_is_constant() {
        let l = PunctualLight::directional(Vec3::new(0.0, -2.0, 0.0), Vec3::new(0.5, 1.0, 2.0));
        for p in [Vec3::ZERO, Vec3::splat(100.0)] {
            let (dir, e) = l.incident(p);
            assert_eq!(dir, Vec3::Y);
            assert_eq!(e, Vec3::new(0.5, 1.0, 2.0));
        }
    }

    #[test]
    fn point_falls_off_with_the_square_and_the_range_window() {
        let l = PunctualLight::point(Vec3::new(0.0, 3.0, 0.0), Vec3::splat(9.0), None);
        let (dir, e) = l.incident(Vec3::ZERO);
        assert!(close(dir, Vec3::Y));
        assert!(close(e, Vec3::ONE)); // 9 cd at 3 m
        let (_, e2) = l.incident(Vec3::new(0.0, -3.0, 0.0));
        assert!(close(e2, Vec3::splat(0.25))); // twice as far: a quarter
                                               // With a range: F(r) = 1 − (r/range)⁴; zero at and beyond the range.
        let ranged = PunctualLight::point(Vec3::ZERO, Vec3::ONE, Some(2.0));
        let (_, e) = ranged.incident(Vec3::new(1.0, 0.0, 0.0));
        assert!(close(e, Vec3::splat(1.0 - 1.0 / 16.0)));
        assert_eq!(ranged.incident(Vec3::new(2.0, 0.0, 0.0)).1, Vec3::ZERO);
        assert_eq!(ranged.incident(Vec3::new(0.0, 5.0, 0.0)).1, Vec3::ZERO);
        // A point at the light stays finite.
        assert!(ranged.incident(Vec3::ZERO).1.is_finite());
    }

    #[test]
    fn spot_cone() {
        use std::f32::consts::FRAC_PI_4;
        let inner = FRAC_PI_4 / 2.0;
        let l = PunctualLight::spot(Vec3::ZERO, Vec3::NEG_Y, Vec3::ONE, None, inner, FRAC_PI_4);
        let at_angle = |a: f32| l.incident(Vec3::new(a.sin(), -a.cos(), 0.0)).1.x;
        // On the axis and inside the inner cone: the full 1/r² (r = 1).
        assert!((at_angle(0.0) - 1.0).abs() < 1e-6);
        assert!((at_angle(inner * 0.9) - 1.0).abs() < 1e-6);
        // Outside the outer cone: nothing. Behind the light: nothing.
        assert_eq!(at_angle(FRAC_PI_4 * 1.01), 0.0);
        assert_eq!(l.incident(Vec3::Y).1, Vec3::ZERO);
        // Between: the squared linear ramp in cos α, and decreasing with the angle.
        let mid = (inner + FRAC_PI_4) / 2.0;
        let t = (mid.cos() - FRAC_PI_4.cos()) / (inner.cos() - FRAC_PI_4.cos());
        assert!((at_angle(mid) - t * t).abs() < 1e-5);
        let mut prev = 2.0;
        for i in 0..=50 {
            let v = at_angle(FRAC_PI_4 * i as f32 / 50.0);
            // (r = 1 up to rounding, so allow an ulp of 1/r².)
            assert!(v <= prev + 1e-6, "{v} > {prev}");
            prev = v;
        }
    }
}
