//! `weights` animation channels: one scalar [`Channel`] per morph target.
//!
//! A sampler that targets `weights` has, per key, one value per target (STEP, LINEAR), or
//! for CUBICSPLINE a triplet of `T` values each — in-tangents `a`, values `v`, out-tangents
//! `b` (glTF 2.0 Appendix C), `T` the target count. Target `i` of key `k` is output
//! `k·T + i`; for CUBICSPLINE its in-tangent is `k·3T + i`, its value `k·3T + T + i` and its
//! out-tangent `k·3T + 2T + i`. Each target's keys become a channel of the spline core
//! exactly as a translation's do ([`hermite_keys`] for CUBICSPLINE), so every weight is
//! evaluated by the one evaluator, clamped to its end values outside its keys.

use super::animation::{Sampler, SamplerMode};
use crate::spline::{hermite_keys, Channel, Ends, HermiteKey, Interpolation, Key};

/// The weights of one node over time: a channel per morph target.
#[derive(Debug, Clone, PartialEq)]
pub struct WeightsTrack {
    channels: Vec<Channel<f64>>,
}

impl WeightsTrack {
    /// The track of a checked sampler (`super::animation::read_sampler` with `targets`
    /// values per key: times strictly increasing, outputs finite and of the right count).
    #[must_use]
    pub fn new(s: &Sampler, targets: usize) -> WeightsTrack {
        let keys = s.times.len();
        let per_key = if s.mode == SamplerMode::CubicSpline {
            3 * targets
        } else {
            targets
        };
        let at = |k: usize, j: usize| s.values.data.get(k * per_key + j).copied().unwrap_or(0.0);
        let channels = (0..targets)
            .map(|i| {
                let (keys, mode) = match s.mode {
                    SamplerMode::CubicSpline => (
                        hermite_keys(
                            &(0..keys)
                                .map(|k| HermiteKey {
                                    t: s.times[k],
                                    in_tangent: at(k, i),
                                    value: at(k, targets + i),
                                    out_tangent: at(k, 2 * targets + i),
                                })
                                .collect::<Vec<_>>(),
                        ),
                        Interpolation::Bezier,
                    ),
                    m => (
                        (0..keys)
                            .map(|k| Key {
                                t: s.times[k],
                                value: at(k, i),
                                inn: None,
                                out: None,
                            })
                            .collect(),
                        if m == SamplerMode::Step {
                            Interpolation::Step
                        } else {
                            Interpolation::Linear
                        },
                    ),
                };
                // The sampler's times were checked, so the channel accepts its keys.
                Channel::new(keys, mode, Ends::Reflect).unwrap_or_else(|_| Channel::empty(mode))
            })
            .collect();
        WeightsTrack { channels }
    }

    /// Number of targets.
    #[must_use]
    pub fn len(&self) -> usize {
        self.channels.len()
    }

    /// True for a mesh without targets.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.channels.is_empty()
    }

    /// Target `i`'s channel (for plots).
    #[must_use]
    pub fn channel(&self, i: usize) -> Option<&Channel<f64>> {
        self.channels.get(i)
    }

    /// The weights at the frame time `t` into `out`, one per target (the clock rule of
    /// [`super::animation::eval_at_frame`]).
    pub fn eval(&self, t: f64, out: &mut Vec<f32>) {
        out.clear();
        out.extend(
            self.channels
                .iter()
                .map(|c| super::animation::eval_at_frame(c, t).unwrap_or(0.0) as f32),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gltf::Decoded;

    fn sampler(times: &[f64], values: &[f64], mode: SamplerMode) -> Sampler {
        Sampler {
            times: times.to_vec(),
            mode,
            values: Decoded {
                width: 1,
                data: values.to_vec(),
            },
        }
    }

    /// Appendix C's Hermite form, written out directly.
    fn hermite(t0: f64, t1: f64, v0: f64, b0: f64, v1: f64, a1: f64, t: f64) -> f64 {
        let h = t1 - t0;
        let s = (t - t0) / h;
        let (s2, s3) = (s * s, s * s * s);
        (2.0 * s3 - 3.0 * s2 + 1.0) * v0
            + h * (s3 - 2.0 * s2 + s) * b0
            + (-2.0 * s3 + 3.0 * s2) * v1
            + h * (s3 - s2) * a1
    }

    #[test]
    fn cubic_spline_weights_between_keys() {
        // Two targets, keys at 0, 2 and 3; outputs per key: a₀ a₁, v₀ v₁, b₀ b₁.
        let times = [0.0, 2.0, 3.0];
        #[rustfmt::skip]
        let out: [f64; 18] = [
            9.0, 9.0,   0.0, 1.0,   1.0, -0.5,
            0.0, 2.0,   1.0, 0.0,   -1.0, 4.0,
            3.0, 0.5,   0.25, 0.75, 9.0, 9.0,
        ];
        let track = WeightsTrack::new(&sampler(&times, &out, SamplerMode::CubicSpline), 2);
        assert_eq!(track.len(), 2);
        let mut w = Vec::new();
        // Target 0 at t = 1, s = ½: h00 = h01 = ½, h10 = ⅛, h11 = −⅛: 0 + 2·⅛·1 + ½·1 + 0 = 0.75.
        track.eval(1.0, &mut w);
        assert!((w[0] - 0.75).abs() < 1e-6, "{w:?}");
        for t in [0.3, 1.0, 1.7, 2.2, 2.5, 2.9] {
            track.eval(t, &mut w);
            let (k, t0, t1) = if t < 2.0 {
                (0, 0.0, 2.0)
            } else {
                (1, 2.0, 3.0)
            };
            for (i, &got) in w.iter().enumerate() {
                let at = |key: usize, j: usize| out[key * 6 + j * 2 + i];
                let want = hermite(t0, t1, at(k, 1), at(k, 2), at(k + 1, 1), at(k + 1, 0), t);
                assert!(
                    (f64::from(got) - want).abs() < 1e-5,
                    "t {t} target {i}: {got} vs {want}"
                );
            }
        }
        // At the keys and outside them: the key values, clamped.
        for (t, want) in [(-1.0, [0.0, 1.0]), (2.0, [1.0, 0.0]), (5.0, [0.25, 0.75])] {
            track.eval(t, &mut w);
            assert_eq!(w, want, "t = {t}");
        }
    }

    #[test]
    fn step_and_linear_weights() {
        let times = [0.0, 1.0];
        let out = [0.0, 1.0, 1.0, 0.0];
        let mut w = Vec::new();
        let lin = WeightsTrack::new(&sampler(&times, &out, SamplerMode::Linear), 2);
        lin.eval(0.25, &mut w);
        assert_eq!(w, [0.25, 0.75]);
        let step = WeightsTrack::new(&sampler(&times, &out, SamplerMode::Step), 2);
        step.eval(0.99, &mut w);
        assert_eq!(w, [0.0, 1.0]);
        step.eval(1.0, &mut w);
        assert_eq!(w, [1.0, 0.0]);
    }
}
