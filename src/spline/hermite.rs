//! Cubic Hermite keys (glTF's `CUBICSPLINE`) as Bezier keys, so that one evaluator serves both.
//!
//! A Hermite segment from `(t_k, v_k)` to `(t_{k+1}, v_{k+1})` with out-tangent `b_k` and
//! in-tangent `a_{k+1}` (both per second) is, with `t_d = t_{k+1} − t_k` and
//! `u = (t − t_k) / t_d`,
//!
//! ```text
//! p(u) = (2u³ − 3u² + 1) v_k + t_d (u³ − 2u² + u) b_k + (−2u³ + 3u²) v_{k+1} + t_d (u³ − u²) a_{k+1}
//! ```
//!
//! which is exactly the cubic Bezier with controls
//!
//! ```text
//! c0 = v_k,   d = v_k + b_k·t_d/3,   e = v_{k+1} − a_{k+1}·t_d/3,   c1 = v_{k+1}
//! ```
//!
//! (expand the Bernstein form: `3(d − c0) = t_d b_k` is the Hermite start tangent in `u`,
//! `3(c1 − e) = t_d a_{k+1}` the end one). [`hermite_keys`] writes those controls into the
//! keys' `out` and `inn`, for a [`super::Channel`] with [`super::Interpolation::Bezier`].

use super::{Key, SplineValue};

/// One Hermite key: time, value, in-tangent `a` and out-tangent `b` (per second).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HermiteKey<T> {
    /// Time.
    pub t: f64,
    /// Value `v_k`.
    pub value: T,
    /// In-tangent `a_k` (per second).
    pub in_tangent: T,
    /// Out-tangent `b_k` (per second).
    pub out_tangent: T,
}

/// Bezier keys for Hermite keys (times strictly increasing; the channel checks that):
/// key `k`'s `out` is `v_k + b_k·(t_{k+1} − t_k)/3` and key `k+1`'s `inn` is
/// `v_{k+1} − a_{k+1}·(t_{k+1} − t_k)/3`. The first key's `inn` and the last key's `out`
/// belong to no segment and are left empty.
#[must_use]
pub fn hermite_keys<T>(keys: &[HermiteKey<T>]) -> Vec<Key<T>>
where
    T: SplineValue<Delta = T>,
{
    let mut out: Vec<Key<T>> = keys
        .iter()
        .map(|k| Key {
            t: k.t,
            value: k.value,
            inn: None,
            out: None,
        })
        .collect();
    for (i, w) in keys.windows(2).enumerate() {
        let td = w[1].t - w[0].t;
        out[i].out = Some(w[0].value.offset(T::scale(w[0].out_tangent, td / 3.0)));
        out[i + 1].inn = Some(w[1].value.offset(T::scale(w[1].in_tangent, -td / 3.0)));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spline::{Channel, Ends, Interpolation};
    use glam::DVec3;

    /// The Hermite basis form, straight from the glTF specification's Appendix C.
    fn hermite(v0: DVec3, b0: DVec3, v1: DVec3, a1: DVec3, td: f64, u: f64) -> DVec3 {
        let (u2, u3) = (u * u, u * u * u);
        v0 * (2.0 * u3 - 3.0 * u2 + 1.0)
            + b0 * (td * (u3 - 2.0 * u2 + u))
            + v1 * (-2.0 * u3 + 3.0 * u2)
            + a1 * (td * (u3 - u2))
    }

    #[test]
    fn bezier_controls_reproduce_the_hermite_basis() {
        let ks = [
            HermiteKey {
                t: 0.5,
                value: DVec3::new(1.0, -2.0, 0.0),
                in_tangent: DVec3::new(9.0, 9.0, 9.0),
                out_tangent: DVec3::new(3.0, 0.5, -1.0),
            },
            HermiteKey {
                t: 2.0,
                value: DVec3::new(-1.0, 4.0, 2.0),
                in_tangent: DVec3::new(-2.0, 1.0, 5.0),
                out_tangent: DVec3::new(0.0, 7.0, 0.0),
            },
            HermiteKey {
                t: 2.25,
                value: DVec3::new(0.0, 0.0, 1.0),
                in_tangent: DVec3::new(1.0, 1.0, 1.0),
                out_tangent: DVec3::ZERO,
            },
        ];
        let c = Channel::new(hermite_keys(&ks), Interpolation::Bezier, Ends::Reflect).unwrap();
        for seg in 0..2 {
            let (k0, k1) = (ks[seg], ks[seg + 1]);
            let td = k1.t - k0.t;
            for i in 0..=16 {
                let u = i as f64 / 16.0;
                let want = hermite(k0.value, k0.out_tangent, k1.value, k1.in_tangent, td, u);
                let got = c.eval(k0.t + u * td).unwrap();
                assert!(
                    (got - want).length() < 1e-12,
                    "seg {seg} u {u}: {got} vs {want}"
                );
            }
        }
        // Clamped outside the keys, to the end values (not the tangents).
        assert_eq!(c.eval(0.0), Some(ks[0].value));
        assert_eq!(c.eval(10.0), Some(ks[2].value));
    }

    /// Zero tangents: `p(u) = v_k + (v_{k+1} − v_k)(3u² − 2u³)` (smoothstep).
    #[test]
    fn zero_tangents_give_smoothstep() {
        let z = DVec3::ZERO;
        let (a, b) = (DVec3::new(1.0, 2.0, 3.0), DVec3::new(-3.0, 0.0, 5.0));
        let ks = [
            HermiteKey {
                t: 1.0,
                value: a,
                in_tangent: z,
                out_tangent: z,
            },
            HermiteKey {
                t: 3.0,
                value: b,
                in_tangent: z,
                out_tangent: z,
            },
        ];
        let c = Channel::new(hermite_keys(&ks), Interpolation::Bezier, Ends::Reflect).unwrap();
        for u in [0.0, 0.1, 0.25, 0.5, 0.8, 1.0] {
            let want = a + (b - a) * (3.0 * u * u - 2.0 * u * u * u);
            let got = c.eval(1.0 + 2.0 * u).unwrap();
            assert!((got - want).length() < 1e-14, "u {u}: {got} vs {want}");
        }
    }
}
