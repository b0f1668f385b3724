//! A keyframed channel: keys at strictly increasing times, an interpolation mode and an end
//! rule, precomputed into Bezier segments so that evaluation is a search and a de Casteljau
//! (for rotations, usually the segment's polynomial fit of it: `fit.rs`).

use super::{fit, CubicBezier, Ends, Interpolation, PreparedBezier, SplineValue};

/// One key of a channel: a time, a value, and optional explicit Bezier controls
/// (`out` is `d_i` of the segment that starts here, `inn` is `e_{i−1}` of the one that ends here).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Key<T> {
    /// Time in seconds.
    pub t: f64,
    /// The value at `t`.
    pub value: T,
    /// Bezier only: the incoming control `e_{i−1}`.
    pub inn: Option<T>,
    /// Bezier only: the outgoing control `d_i`.
    pub out: Option<T>,
}

/// Why a set of keys cannot make a channel. `key` is the index of the offending key.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ChannelError {
    /// Key times must increase strictly.
    #[error("key {key}: time {t} does not come after the previous key's time {prev}")]
    NotIncreasing {
        /// The key.
        key: usize,
        /// Its time.
        t: f64,
        /// The previous key's time.
        prev: f64,
    },
    /// Phantom ends need 4 keys or more.
    #[error("phantom ends need at least 4 keys, this channel has {count}")]
    TooFewForPhantom {
        /// The number of keys.
        count: usize,
    },
    /// Phantom ends with step or linear interpolation.
    #[error("phantom ends work only with catmull-rom and bezier interpolation")]
    PhantomNeedsCubic,
    /// Cyclic ends whose last key differs from the first.
    #[error("cyclic ends: the last key must equal the first to close the loop")]
    CyclicNotClosed,
    /// A key time is NaN or infinite.
    #[error("key {key}: time is not finite")]
    NonFiniteTime {
        /// The key.
        key: usize,
    },
}

/// One segment `[t0, t1]` of a channel with its Bezier control values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment<T> {
    /// Start time.
    pub t0: f64,
    /// End time.
    pub t1: f64,
    /// The segment's controls `c_i, d_i, e_i, c_{i+1}`.
    pub bezier: CubicBezier<T>,
}

/// A channel of one value type. With no keys it is the identity of its type, which the
/// caller supplies (zero translation, identity rotation).
///
/// `new` does all the work that does not depend on the time: it validates the keys, finds
/// every segment's control values `d_i, e_i` and stores them, so that [`Channel::eval`] is a
/// binary search over the segment start times and one de Casteljau evaluation; for
/// quaternions it also fits each cubic segment's curve by a polynomial in `u`, checked to be
/// within 1e-13 of de Casteljau's slerps (`fit.rs`), which `eval` uses instead.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel<T: SplineValue> {
    keys: Vec<Key<T>>,
    interpolation: Interpolation,
    ends: Ends,
    segments: Vec<Segment<T>>,
    /// `segments[i].t0`, kept apart so that the search touches one cache line.
    starts: Vec<f64>,
    /// `segments[i].bezier`, prepared for evaluation, and whether the segment's output is
    /// given as its antipode (quaternions only; see `new`).
    prepared: Vec<(PreparedBezier<T>, bool)>,
    /// Cubic modes: each segment's polynomial fit (`fit.rs`), `fit_len` coefficients
    /// `m_0 … m_D` a segment (the channel's largest degree + 1; 0 without fits), the
    /// antipode already applied. A segment without a fit has zeros here and is evaluated by
    /// de Casteljau.
    fits: Vec<T::Flat>,
    /// Whether each segment has its fit.
    fitted: Vec<bool>,
    fit_len: usize,
    /// `(lo, hi)`: the channel holds `lo.1` at and before `lo.0`, `hi.1` at and after
    /// `hi.0`; `None` without keys.
    bounds: Option<((f64, T), (f64, T))>,
    /// Cyclic ends: `(t_0, P)`; time wraps as `t ↦ t_0 + ((t − t_0) mod P)`.
    period: Option<(f64, f64)>,
}

/// A neighbour key `(t_j, c_j)` used by the Catmull-Rom controls; `None` means "reflect".
type Neighbour<T> = Option<(f64, T)>;

impl<T: SplineValue> Channel<T> {
    /// A channel with no keys: [`Channel::eval`] gives `None` at every time (a property
    /// keeps its static value). The end rule does not matter without keys; it is `Reflect`.
    #[must_use]
    pub fn empty(interpolation: Interpolation) -> Channel<T> {
        Channel {
            keys: Vec::new(),
            interpolation,
            ends: Ends::Reflect,
            segments: Vec::new(),
            starts: Vec::new(),
            prepared: Vec::new(),
            fits: Vec::new(),
            fitted: Vec::new(),
            fit_len: 0,
            bounds: None,
            period: None,
        }
    }

    /// Validates the keys and precomputes the segments' control values
    /// (`d_i`, `e_i` of the spec, per mode and end rule).
    ///
    /// For the segment `[t_i, t_{i+1}]`, with `h_i = t_{i+1} − t_i`:
    ///
    /// ```text
    /// d_i = offset(c_i,     scale(between(c_{i−1}, c_{i+1}),  a_i))   a_i = h_i / (3 (t_{i+1} − t_{i−1}))
    /// e_i = offset(c_{i+1}, scale(between(c_i,     c_{i+2}), −b_i))   b_i = h_i / (3 (t_{i+2} − t_i))
    /// ```
    ///
    /// which is `d_i = c_i + a_i (c_{i+1} − c_{i−1})` for vectors and
    /// `d_i = short(c_{i+1} c_{i−1}⁻¹)^{a_i} c_i` for rotations (Gortler §9 with non-uniform
    /// times; `a_i = b_i = 1/6` for evenly spaced keys). Missing neighbours follow the end rule:
    /// reflect uses `d_0 = offset(c_0, scale(between(c_0, c_1), 1/3))` and
    /// `e_{n−1} = offset(c_n, scale(between(c_{n−1}, c_n), −1/3))`; cyclic wraps
    /// (`c_{−1} = c_{n−1}` at `t_{n−1} − P`, `c_{n+1} = c_1` at `t_1 + P`); phantom uses the
    /// first and last keys only as neighbours. Bezier replaces `d_i` by key `i`'s `out` and
    /// `e_i` by key `i+1`'s `inn` where given. Step and linear segments get the straight-line
    /// controls (the points at 1/3 and 2/3 of the way), so that plots can draw them.
    ///
    /// Quaternion values are first put on one hemisphere (each key `±c_i` with
    /// `c_i · c_{i−1} ≥ 0`, controls beside their key), and a cubic segment whose
    /// construction arrives at `−c_{i+1}` makes every later segment's output flip sign: the
    /// same rotations, so the results are unchanged up to sign, but the output is continuous
    /// in time component by component (a cyclic loop may still change sign at its seam).
    ///
    /// A phantom channel with no keys is allowed (it is the identity, like any empty channel).
    pub fn new(
        keys: Vec<Key<T>>,
        interpolation: Interpolation,
        ends: Ends,
    ) -> Result<Self, ChannelError> {
        for (i, k) in keys.iter().enumerate() {
            if !k.t.is_finite() {
                return Err(ChannelError::NonFiniteTime { key: i });
            }
            if i > 0 && k.t <= keys[i - 1].t {
                return Err(ChannelError::NotIncreasing {
                    key: i,
                    t: k.t,
                    prev: keys[i - 1].t,
                });
            }
        }
        if ends == Ends::Phantom {
            if !interpolation.is_cubic() {
                return Err(ChannelError::PhantomNeedsCubic);
            }
            if !keys.is_empty() && keys.len() < 4 {
                return Err(ChannelError::TooFewForPhantom { count: keys.len() });
            }
        }
        // One hemisphere for quaternions (identity for vectors).
        let mut c: Vec<T> = Vec::with_capacity(keys.len());
        for (i, k) in keys.iter().enumerate() {
            let v = if i == 0 {
                k.value
            } else {
                k.value.aligned_to(c[i - 1])
            };
            c.push(v);
        }
        if ends == Ends::Cyclic && keys.len() >= 2 && T::distance(c[0], c[c.len() - 1]) > 1e-5 {
            return Err(ChannelError::CyclicNotClosed);
        }

        let Some(&first) = c.first() else {
            return Ok(Channel {
                ends,
                ..Channel::empty(interpolation)
            });
        };
        let n = c.len() - 1;
        let t: Vec<f64> = keys.iter().map(|k| k.t).collect();
        if n == 0 {
            return Ok(Channel {
                keys,
                ends,
                bounds: Some(((t[0], first), (t[0], first))),
                ..Channel::empty(interpolation)
            });
        }

        let period = t[n] - t[0];
        // The neighbour before key 0 and after key n (reflect: none).
        let before: Neighbour<T> = match ends {
            Ends::Cyclic => Some((t[n - 1] - period, c[n - 1])),
            _ => None,
        };
        let after: Neighbour<T> = match ends {
            Ends::Cyclic => Some((t[1] + period, c[1])),
            _ => None,
        };
        let at = |j: isize| -> Neighbour<T> {
            if j < 0 {
                before
            } else if j as usize > n {
                after
            } else {
                Some((t[j as usize], c[j as usize]))
            }
        };
        let range = match ends {
            Ends::Phantom => 1..n - 1,
            _ => 0..n,
        };
        let cubic = interpolation.is_cubic();
        let mut segments = Vec::with_capacity(range.len());
        for i in range {
            let (t0, t1, c0, c1) = (t[i], t[i + 1], c[i], c[i + 1]);
            let h = t1 - t0;
            let third = T::scale(T::between(c0, c1), 1.0 / 3.0);
            let straight_d = c0.offset(third);
            let straight_e = c1.offset(T::scale(T::between(c0, c1), -1.0 / 3.0));
            let (mut d, mut e) = (straight_d, straight_e);
            if cubic {
                if let Some((tp, cp)) = at(i as isize - 1) {
                    let a = h / (3.0 * (t1 - tp));
                    d = c0.offset(T::scale(T::between(cp, c1), a));
                }
                if let Some((tq, cq)) = at(i as isize + 2) {
                    let b = h / (3.0 * (tq - t0));
                    e = c1.offset(T::scale(T::between(c0, cq), -b));
                }
                if interpolation == Interpolation::Bezier {
                    if let Some(out) = keys[i].out {
                        d = out.aligned_to(c0);
                    }
                    if let Some(inn) = keys[i + 1].inn {
                        e = inn.aligned_to(c1);
                    }
                }
            }
            segments.push(Segment {
                t0,
                t1,
                bezier: CubicBezier::new(c0, d, e, c1),
            });
        }
        let starts = segments.iter().map(|s| s.t0).collect();
        // Quaternion signs: a cubic segment's output is continuous in u and starts at exactly
        // c_i, but wild controls can bring it to −c_{i+1} at u = 1. Each segment's output is
        // then flipped as a whole (the same rotations) so that it starts with the sign the
        // previous one ended with: the output components stay continuous across keys.
        let mut flip = false;
        let mut prepared = Vec::with_capacity(segments.len());
        for s in &segments {
            let p = PreparedBezier::new(&s.bezier);
            prepared.push((p, flip));
            if cubic && T::opposes(p.eval(1.0), s.bezier.c1) {
                flip = !flip;
            }
        }
        let (fits, fit_len, fitted) = if cubic && T::FIT {
            fit_segments(&segments, &prepared)
        } else {
            (Vec::new(), 0, vec![false; segments.len()])
        };
        let signed = |v: T| if flip { v.antipode() } else { v };
        let (lo, hi) = match ends {
            Ends::Phantom => ((t[1], c[1]), (t[n - 1], signed(c[n - 1]))),
            _ => ((t[0], c[0]), (t[n], signed(c[n]))),
        };
        Ok(Channel {
            keys,
            interpolation,
            ends,
            segments,
            starts,
            prepared,
            fits,
            fitted,
            fit_len,
            bounds: Some((lo, hi)),
            period: (ends == Ends::Cyclic).then_some((t[0], period)),
        })
    }

    /// The keys as given.
    #[must_use]
    pub fn keys(&self) -> &[Key<T>] {
        &self.keys
    }

    /// The interpolation mode.
    #[must_use]
    pub fn interpolation(&self) -> Interpolation {
        self.interpolation
    }

    /// The end rule.
    #[must_use]
    pub fn ends(&self) -> Ends {
        self.ends
    }

    /// The cubic segments with their control values, in time order (for catmull-rom and
    /// bezier; for step and linear the controls are the straight-line ones). Phantom channels
    /// have segments only over `[t_1, t_{n−1}]`; a channel with fewer than two keys has none.
    #[must_use]
    pub fn segments(&self) -> &[Segment<T>] {
        &self.segments
    }

    /// Whether each segment is evaluated by its polynomial fit (`fit.rs`).
    #[cfg(test)]
    pub(super) fn fitted(&self) -> &[bool] {
        &self.fitted
    }

    /// The time interval over which the channel moves: `[t_0, t_n]` (phantom: `[t_1, t_{n−1}]`);
    /// `None` without keys. Outside it the channel holds its end values (cyclic: wraps).
    #[must_use]
    pub fn span(&self) -> Option<(f64, f64)> {
        self.bounds.map(|(lo, hi)| (lo.0, hi.0))
    }

    /// The channel's value at time `t` (seconds); `None` when it has no keys.
    ///
    /// Step gives `c_i` on `[t_i, t_{i+1})` (right-continuous: `c_i` at `t_i`); linear gives
    /// `lerp(c_i, c_{i+1}, u)`; catmull-rom and bezier give de Casteljau on the segment's
    /// controls, with `u = (t − t_i) / h_i` (rotations: the segment's polynomial fit of it
    /// where `new` made one, within 1e-13, unit length to rounding). Each key's own value is
    /// returned exactly at its time. Before the first (after the last) moving key the channel holds its end value;
    /// cyclic channels wrap `t ↦ t_0 + ((t − t_0) mod P)` first. A NaN time gives the first
    /// value (never a panic).
    #[must_use]
    #[inline]
    pub fn eval(&self, t: f64) -> Option<T> {
        self.eval_with(t, |u| u)
    }

    /// [`Channel::eval`] with the segment parameter `u = (t − t_i) / h_i` passed through
    /// `param` before it is used (glTF's clock rounds it to `f32`, see
    /// [`crate::gltf::eval_at_frame`]); a time outside the segments does not call it.
    #[must_use]
    #[inline]
    pub fn eval_with(&self, t: f64, param: impl Fn(f64) -> f64) -> Option<T> {
        let (lo, hi) = self.bounds.as_ref()?;
        let t = match self.period {
            // Wrap only outside [t_0, t_n]: `t_0 + (t − t_0)` need not be `t` in floating point.
            Some((t0, p)) if !(t0..=hi.0).contains(&t) => (t0 + (t - t0).rem_euclid(p)).min(hi.0),
            _ => t,
        };
        if t.is_nan() || t <= lo.0 {
            return Some(lo.1);
        }
        if t >= hi.0 {
            return Some(hi.1);
        }
        // t > starts[0], so the partition point is at least 1.
        let i = self.starts.partition_point(|&s| s <= t) - 1;
        let seg = &self.segments[i];
        let b = &seg.bezier;
        Some(match self.interpolation {
            Interpolation::Step => b.c0,
            Interpolation::Linear => T::lerp(b.c0, b.c1, param((t - seg.t0) / (seg.t1 - seg.t0))),
            Interpolation::CatmullRom | Interpolation::Bezier => {
                let u = param((t - seg.t0) / (seg.t1 - seg.t0));
                if self.fitted[i] {
                    let m = &self.fits[i * self.fit_len..(i + 1) * self.fit_len];
                    return Some(T::from_fit(fit::estrin(m, u), m[0]));
                }
                // q ≡ −q: the segment's sign was chosen in `new` to continue the previous one.
                let (bezier, flip) = &self.prepared[i];
                let v = bezier.eval(u);
                if *flip {
                    v.antipode()
                } else {
                    v
                }
            }
        })
    }
}

/// The polynomial fits of a cubic channel's segments (`fit.rs`), `fit_len` coefficients each
/// (`fit_len` = 0 when none fits; a segment without a fit gets zeros), and which have one.
fn fit_segments<T: SplineValue>(
    segments: &[Segment<T>],
    prepared: &[(PreparedBezier<T>, bool)],
) -> (Vec<T::Flat>, usize, Vec<bool>) {
    let fits: Vec<_> = segments
        .iter()
        .zip(prepared)
        .map(|(s, (p, flip))| {
            let b = &s.bezier;
            let size = [b.c0, b.d, b.e, b.c1]
                .iter()
                .map(|&v| T::flat_length(v.flat()))
                .fold(0.0, f64::max);
            let exact = |u: f64| {
                let v = p.eval(u);
                if *flip {
                    v.antipode()
                } else {
                    v
                }
            };
            fit::fit_segment(exact, size)
        })
        .collect();
    let fitted: Vec<bool> = fits.iter().map(Option::is_some).collect();
    let Some(degree) = fits.iter().flatten().map(|f| f.degree).max() else {
        return (Vec::new(), 0, fitted);
    };
    let len = degree + 1;
    let mut out = Vec::with_capacity(len * fits.len());
    for f in &fits {
        match f {
            Some(f) => out.extend_from_slice(&f.m[..len]),
            None => out.extend(std::iter::repeat_n(T::FLAT_ZERO, len)),
        }
    }
    (out, len, fitted)
}

#[cfg(test)]
#[path = "channel_tests.rs"]
mod tests;
