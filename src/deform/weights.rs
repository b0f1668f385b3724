//! `weights` animation channels: one scalar [`Channel`] per morph target.
//!
//! A glTF sampler that targets `weights` has, per key, one value per target (STEP, LINEAR),
//! or a triplet of `targets` values each — in-tangents `a`, values `v`, out-tangents `b` —
//! for CUBICSPLINE (glTF 2.0 Appendix C). Target `i` of key `k` is output
//! `k·T + i` (`k·3T + T + i` for the value of a cubic key, `k·3T + i` for its in-tangent and
//! `k·3T + 2T + i` for its out-tangent, `T` the target count).
//!
//! Appendix C's cubic Hermite segment between keys `k` and `k+1`, with `h = t_{k+1} − t_k`
//! and `s = (t − t_k) / h`,
//!
//! ```text
//! v(t) = (2s³ − 3s² + 1) v_k + h (s³ − 2s² + s) b_k + (−2s³ + 3s²) v_{k+1} + h (s³ − s²) a_{k+1}
//! ```
//!
//! is the cubic Bezier with controls `v_k`, `v_k + h b_k / 3`, `v_{k+1} − h a_{k+1} / 3`,
//! `v_{k+1}`: so CUBICSPLINE becomes a Bezier channel with explicit controls
//! ([`cubic_spline_keys`]) and is evaluated by the one spline core, like every other channel.

use crate::spline::{Channel, ChannelError, Ends, Interpolation, Key, SplineValue};

use super::DeformError;

/// Bezier keys for a glTF CUBICSPLINE sampler: `times[k]` with `(a_k, v_k, b_k)` =
/// `(in-tangent, value, out-tangent)`. Key `k`'s `out` control is `v_k + (t_{k+1} − t_k) b_k / 3`
/// and its `inn` control is `v_k − (t_k − t_{k−1}) a_k / 3` (the first key's in-tangent and
/// the last key's out-tangent are unused, as Appendix C says).
#[must_use]
pub fn cubic_spline_keys<T: SplineValue<Delta = T>>(
    times: &[f64],
    triplets: &[(T, T, T)],
) -> Vec<Key<T>> {
    let n = times.len().min(triplets.len());
    (0..n)
        .map(|k| {
            let (a, v, b) = triplets[k];
            Key {
                t: times[k],
                value: v,
                inn: (k > 0).then(|| v.offset(T::scale(a, -(times[k] - times[k - 1]) / 3.0))),
                out: (k + 1 < n).then(|| v.offset(T::scale(b, (times[k + 1] - times[k]) / 3.0))),
            }
        })
        .collect()
}

/// How a weights sampler interpolates (glTF's sampler `interpolation`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SamplerMode {
    Step,
    Linear,
    CubicSpline,
}

/// The weights of one node over time: a channel per morph target.
#[derive(Debug, Clone, PartialEq)]
pub struct WeightsTrack {
    channels: Vec<Channel<f64>>,
}

impl WeightsTrack {
    /// A track from a sampler's key `times` (seconds, strictly increasing) and its flat
    /// `outputs`, for a mesh with `targets` targets. Refuses an output count that is not
    /// `keys × targets` (`keys × 3 × targets` for CUBICSPLINE) and non-finite outputs.
    pub fn new(
        times: &[f64],
        outputs: &[f32],
        mode: SamplerMode,
        targets: usize,
    ) -> Result<WeightsTrack, WeightsTrackError> {
        let per_key = if mode == SamplerMode::CubicSpline {
            3 * targets
        } else {
            targets
        };
        let needed = times.len() * per_key;
        if outputs.len() != needed {
            return Err(DeformError::WeightsOutputCount {
                outputs: outputs.len(),
                keys: times.len(),
                targets,
                per_key,
                needed,
            }
            .into());
        }
        if let Some(index) = outputs.iter().position(|v| !v.is_finite()) {
            return Err(DeformError::WeightNotFinite {
                source_of: "the animation's",
                index,
                value: outputs[index],
            }
            .into());
        }
        let at = |k: usize, j: usize| f64::from(outputs[k * per_key + j]);
        let mut channels = Vec::with_capacity(targets);
        for i in 0..targets {
            let channel = match mode {
                SamplerMode::CubicSpline => {
                    let triplets: Vec<(f64, f64, f64)> = (0..times.len())
                        .map(|k| (at(k, i), at(k, targets + i), at(k, 2 * targets + i)))
                        .collect();
                    Channel::new(
                        cubic_spline_keys(times, &triplets),
                        Interpolation::Bezier,
                        Ends::Reflect,
                    )
                }
                SamplerMode::Step | SamplerMode::Linear => {
                    let keys = (0..times.len())
                        .map(|k| Key {
                            t: times[k],
                            value: at(k, i),
                            inn: None,
                            out: None,
                        })
                        .collect();
                    let interpolation = if mode == SamplerMode::Step {
                        Interpolation::Step
                    } else {
                        Interpolation::Linear
                    };
                    Channel::new(keys, interpolation, Ends::Reflect)
                }
            };
            channels.push(channel?);
        }
        Ok(WeightsTrack { channels })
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

    /// The weights at time `t` (clamped to the first and last keys outside them) into `out`,
    /// one per target.
    pub fn eval(&self, t: f64, out: &mut Vec<f32>) {
        out.clear();
        out.extend(
            self.channels
                .iter()
                .map(|c| c.eval(t).unwrap_or(0.0) as f32),
        );
    }
}

/// Why a weights sampler cannot make a track.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WeightsTrackError {
    #[error(transparent)]
    Deform(#[from] DeformError),
    #[error("weights sampler input")]
    Keys(#[from] ChannelError),
}
