//! glTF animation samplers as spline channels (the glTF specification's Appendix C).
//!
//! | glTF | channel |
//! |---|---|
//! | `STEP` | [`Interpolation::Step`]: `v_k` on `[t_k, t_{k+1})` |
//! | `LINEAR` translation, scale | [`Interpolation::Linear`]: `(1−u) v_k + u v_{k+1}` |
//! | `LINEAR` rotation | linear on unit quaternions: `slerp(q_k, q_{k+1}, u)` the short way, which for unit keys is the specification's `sin(a(1−u))/sin a · q_k + s · sin(a u)/sin a · q_{k+1}` with `a = arccos|d|`, `s = sign d`, `d = q_k·q_{k+1}` |
//! | `CUBICSPLINE` | [`Interpolation::Bezier`] with `d = v_k + b_k t_d/3`, `e = v_{k+1} − a_{k+1} t_d/3` ([`hermite_keys`]); rotations per component on 4-vectors, then normalised |
//!
//! Every channel holds its first value before its first key and its last after its last key.
//! Rotation keys of `STEP` and `LINEAR` samplers are normalised on load (the specification
//! requires unit quaternions; some exporters write them a little off).

use glam::{DQuat, DVec3, DVec4};

use super::accessor;
use super::error::{GltfErrorKind, Result};
use super::file::Document;
use crate::spline::{hermite_keys, Channel, Ends, HermiteKey, Interpolation, Key, SplineValue};

/// A glTF channel's value at the frame time `t` (seconds, `f64`), by the clock rule:
///
/// - the sampler is read at `t` itself, not at `t` rounded to `f32`;
/// - a key time `t_k` (an `f32` widened to `f64`) counts as reached when `t` rounds to it in
///   `f32`, that is when `|t − t_k|` is within half an `f32` ulp of `t_k`: then the key's own
///   value is returned (a frame at `k/24` shows key `k/24` stored as `f32`, STEP keys
///   included);
/// - only the parameter inside a segment, `u = (t − t_k)/(t_{k+1} − t_k)`, is rounded to
///   `f32` (the precision of the key times it is computed from).
///
/// At `t = 27 s` the `f32` rounding of `t` itself is up to 9.5 · 10⁻⁷ s, which on a segment
/// of one frame moves `u` by 2 · 10⁻⁵; the rounding of `u` is at most 3 · 10⁻⁸ at any `t`.
#[must_use]
pub fn eval_at_frame<T: SplineValue>(c: &Channel<T>, t: f64) -> Option<T> {
    let keys = c.keys();
    let i = keys.partition_point(|k| k.t <= t);
    let reached = |k: usize| keys.get(k).is_some_and(|k| f64::from(t as f32) == k.t);
    let t = match (i.checked_sub(1), i) {
        (Some(before), _) if reached(before) => keys[before].t,
        (_, after) if reached(after) => keys[after].t,
        _ => t,
    };
    c.eval_with(t, |u| f64::from(u as f32))
}

/// glTF's three interpolation modes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SamplerMode {
    /// `STEP`: the key's value until the next key.
    Step,
    /// `LINEAR`: lerp, slerp for rotations.
    Linear,
    /// `CUBICSPLINE`: Hermite with in- and out-tangents.
    CubicSpline,
}

/// An animated translation or scale.
pub type VecChannel = Channel<DVec3>;

/// An animated rotation: slerped unit quaternions (`LINEAR`), or 4-vectors (`STEP`, exactly
/// the keys; `CUBICSPLINE`, per-component Hermite) normalised after evaluation.
#[derive(Debug, Clone, PartialEq)]
pub enum RotationChannel {
    /// `LINEAR` rotations: unit quaternions, slerped.
    Slerp(Channel<DQuat>),
    /// `STEP` and `CUBICSPLINE` rotations: 4-vectors `(x, y, z, w)`, normalised after evaluation.
    Components(Channel<DVec4>),
}

impl RotationChannel {
    /// The unit rotation at the frame time `t` by the clock rule of [`eval_at_frame`] (a zero
    /// 4-vector result gives the identity).
    #[must_use]
    pub fn eval(&self, t: f64) -> Option<DQuat> {
        match self {
            RotationChannel::Slerp(c) => eval_at_frame(c, t),
            RotationChannel::Components(c) => eval_at_frame(c, t).map(|v| {
                let n = v.length();
                if n > 0.0 && n.is_finite() {
                    DQuat::from_vec4(v / n)
                } else {
                    DQuat::IDENTITY
                }
            }),
        }
    }

    /// `(t_0, t_n)` of the keys.
    #[must_use]
    pub fn span(&self) -> Option<(f64, f64)> {
        match self {
            RotationChannel::Slerp(c) => c.span(),
            RotationChannel::Components(c) => c.span(),
        }
    }
}

/// One sampler read from the file: times, mode, and values (`3n` of them for CUBICSPLINE:
/// in-tangent, value, out-tangent per key).
pub struct Sampler {
    pub times: Vec<f64>,
    pub mode: SamplerMode,
    pub values: accessor::Decoded,
}

/// Reads and checks sampler `s` of animation `a` (`width` = 3 or 4 components).
pub fn read_sampler(doc: &Document, a: usize, s: usize, width: usize) -> Result<Sampler> {
    read_sampler_n(doc, a, s, width, 1)
}

/// Reads and checks sampler `s` of animation `a` whose keys each have `elements` values of
/// `width` components (a `weights` sampler: one scalar per morph target).
pub fn read_sampler_n(
    doc: &Document,
    a: usize,
    s: usize,
    width: usize,
    elements: usize,
) -> Result<Sampler> {
    let path = format!("animations[{a}].samplers[{s}]");
    let raw = doc.root.animations[a]
        .samplers
        .get(s)
        .ok_or_else(|| GltfErrorKind::at(&path, "does not exist"))?;
    let mode = match raw.interpolation.as_deref().unwrap_or("LINEAR") {
        "STEP" => SamplerMode::Step,
        "LINEAR" => SamplerMode::Linear,
        "CUBICSPLINE" => SamplerMode::CubicSpline,
        other => {
            return Err(GltfErrorKind::at(
                &path,
                format!("interpolation `{other}`: must be STEP, LINEAR or CUBICSPLINE"),
            ))
        }
    };
    let input = accessor::decode(doc, raw.input)?;
    if input.width != 1 {
        return Err(GltfErrorKind::accessor(
            raw.input,
            "a sampler input must be SCALAR",
        ));
    }
    let times = input.data;
    for (k, &t) in times.iter().enumerate() {
        if !t.is_finite() {
            return Err(GltfErrorKind::accessor(
                raw.input,
                format!("key time {k} is {t}, not a finite number"),
            ));
        }
        if k > 0 && t <= times[k - 1] {
            return Err(GltfErrorKind::accessor(
                raw.input,
                format!(
                    "key times must strictly increase: time {k} is {t}, after {}",
                    times[k - 1]
                ),
            ));
        }
    }
    let values = accessor::decode(doc, raw.output)?;
    if values.width != width {
        return Err(GltfErrorKind::accessor(
            raw.output,
            format!(
                "this output needs {width} components a value, the accessor has {}",
                values.width
            ),
        ));
    }
    let per_key = if mode == SamplerMode::CubicSpline {
        3 * elements
    } else {
        elements
    };
    if values.count() != times.len() * per_key {
        return Err(GltfErrorKind::accessor(
            raw.output,
            format!(
                "{} values for {} key times: {} needs {}{}",
                values.count(),
                times.len(),
                if mode == SamplerMode::CubicSpline {
                    "CUBICSPLINE"
                } else {
                    "STEP and LINEAR"
                },
                times.len() * per_key,
                match (mode == SamplerMode::CubicSpline, elements) {
                    (true, 1) => " (in-tangent, value, out-tangent per key)".to_string(),
                    (false, 1) => " (one per key)".to_string(),
                    (true, n) => format!(
                        " (in-tangents, values, out-tangents of the {n} morph targets per key)"
                    ),
                    (false, n) => format!(" ({n} per key: one per morph target)"),
                }
            ),
        ));
    }
    if let Some(i) = values.data.iter().position(|v| !v.is_finite()) {
        return Err(GltfErrorKind::accessor(
            raw.output,
            format!(
                "value {} component {} is not a finite number",
                i / width,
                i % width
            ),
        ));
    }
    Ok(Sampler {
        times,
        mode,
        values,
    })
}

fn mode_of(m: SamplerMode) -> Interpolation {
    match m {
        SamplerMode::Step => Interpolation::Step,
        SamplerMode::Linear => Interpolation::Linear,
        SamplerMode::CubicSpline => Interpolation::Bezier,
    }
}

/// The channel of a translation or scale sampler; with `resample`, a `LINEAR` sampler's keys
/// are interpolated by Catmull-Rom instead (reflect ends, non-uniform times).
pub fn vec_channel(s: &Sampler, resample: bool) -> VecChannel {
    let v = |i: usize| DVec3::from_slice(s.values.get(i));
    let keys = match s.mode {
        SamplerMode::CubicSpline => hermite_keys(
            &(0..s.times.len())
                .map(|k| HermiteKey {
                    t: s.times[k],
                    in_tangent: v(3 * k),
                    value: v(3 * k + 1),
                    out_tangent: v(3 * k + 2),
                })
                .collect::<Vec<_>>(),
        ),
        _ => s
            .times
            .iter()
            .enumerate()
            .map(|(k, &t)| Key {
                t,
                value: v(k),
                inn: None,
                out: None,
            })
            .collect(),
    };
    let mode = match s.mode {
        SamplerMode::Linear if resample => Interpolation::CatmullRom,
        m => mode_of(m),
    };
    // Times were checked above, so the channel accepts the keys.
    Channel::new(keys, mode, Ends::Reflect).unwrap_or_else(|_| Channel::empty(mode))
}

/// The channel of a rotation sampler; `Err(k)` when key `k` is the zero quaternion. With
/// `resample`, a `LINEAR` sampler's unit keys are interpolated by the quaternion Catmull-Rom
/// (controls by powers, evaluation by slerps).
pub fn rotation_channel(s: &Sampler, resample: bool) -> Result<RotationChannel, usize> {
    let v = |i: usize| DVec4::from_slice(s.values.get(i));
    let unit = |k: usize| -> Result<DVec4, usize> {
        let q = v(k);
        let n = q.length();
        if n > 1e-12 {
            Ok(q / n)
        } else {
            Err(k)
        }
    };
    let chan = match s.mode {
        SamplerMode::CubicSpline => {
            let keys: Vec<_> = (0..s.times.len())
                .map(|k| HermiteKey {
                    t: s.times[k],
                    in_tangent: v(3 * k),
                    value: v(3 * k + 1),
                    out_tangent: v(3 * k + 2),
                })
                .collect();
            RotationChannel::Components(
                Channel::new(hermite_keys(&keys), Interpolation::Bezier, Ends::Reflect)
                    .unwrap_or_else(|_| Channel::empty(Interpolation::Bezier)),
            )
        }
        SamplerMode::Step => {
            let keys = (0..s.times.len())
                .map(|k| {
                    Ok(Key {
                        t: s.times[k],
                        value: unit(k)?,
                        inn: None,
                        out: None,
                    })
                })
                .collect::<Result<Vec<_>, usize>>()?;
            RotationChannel::Components(
                Channel::new(keys, Interpolation::Step, Ends::Reflect)
                    .unwrap_or_else(|_| Channel::empty(Interpolation::Step)),
            )
        }
        SamplerMode::Linear => {
            let keys = (0..s.times.len())
                .map(|k| {
                    Ok(Key {
                        t: s.times[k],
                        value: DQuat::from_vec4(unit(k)?),
                        inn: None,
                        out: None,
                    })
                })
                .collect::<Result<Vec<_>, usize>>()?;
            let mode = if resample {
                Interpolation::CatmullRom
            } else {
                Interpolation::Linear
            };
            RotationChannel::Slerp(
                Channel::new(keys, mode, Ends::Reflect).unwrap_or_else(|_| Channel::empty(mode)),
            )
        }
    };
    Ok(chan)
}
