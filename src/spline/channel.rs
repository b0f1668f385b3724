//! A keyframed channel: keys at strictly increasing times, an interpolation mode and an end
//! rule, precomputed into Bezier segments so that evaluation is a search and a de Casteljau.

use super::{CubicBezier, Ends, Interpolation, PreparedBezier, SplineValue};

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
/// binary search over the segment start times and one de Casteljau evaluation.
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
    /// `(lo, hi)`: the channel holds `lo.1` at and before `lo.0`, `hi.1` at and after
    /// `hi.0`; `None` without keys.
    bounds: Option<((f64, T), (f64, T))>,
    /// Cyclic ends: `(t_0, P)`; time wraps as `t ↦ t_0 + ((t − t_0) mod P)`.
    period: Option<(f64, f64)>,
}

/// A neighbour key `(t_j, c_j)` used by the Catmull-Rom controls; `None` means "reflect".
type Neighbour<T> = Option<(f64, T)>;

impl<T: SplineValue> Channel<T> {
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
                keys,
                interpolation,
                ends,
                segments: Vec::new(),
                starts: Vec::new(),
                prepared: Vec::new(),
                bounds: None,
                period: None,
            });
        };
        let n = c.len() - 1;
        let t: Vec<f64> = keys.iter().map(|k| k.t).collect();
        if n == 0 {
            return Ok(Channel {
                keys,
                interpolation,
                ends,
                segments: Vec::new(),
                starts: Vec::new(),
                prepared: Vec::new(),
                bounds: Some(((t[0], first), (t[0], first))),
                period: None,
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
    /// controls, with `u = (t − t_i) / h_i`. Each key's own value is returned exactly at its
    /// time. Before the first (after the last) moving key the channel holds its end value;
    /// cyclic channels wrap `t ↦ t_0 + ((t − t_0) mod P)` first. A NaN time gives the first
    /// value (never a panic).
    #[must_use]
    #[inline]
    pub fn eval(&self, t: f64) -> Option<T> {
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
            Interpolation::Linear => T::lerp(b.c0, b.c1, (t - seg.t0) / (seg.t1 - seg.t0)),
            Interpolation::CatmullRom | Interpolation::Bezier => {
                // q ≡ −q: the segment's sign was chosen in `new` to continue the previous one.
                let (bezier, flip) = &self.prepared[i];
                let v = bezier.eval((t - seg.t0) / (seg.t1 - seg.t0));
                if *flip {
                    v.antipode()
                } else {
                    v
                }
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spline::{qpow, short};
    use glam::{DQuat, DVec3};

    fn key<T>(t: f64, value: T) -> Key<T> {
        Key {
            t,
            value,
            inn: None,
            out: None,
        }
    }

    fn vkeys(pts: &[(f64, [f64; 3])]) -> Vec<Key<DVec3>> {
        pts.iter()
            .map(|&(t, p)| key(t, DVec3::from_array(p)))
            .collect()
    }

    fn close(a: DVec3, b: DVec3, tol: f64) -> bool {
        (a - b).length() <= tol
    }

    fn qclose(a: DQuat, b: DQuat, tol: f64) -> bool {
        DQuat::distance(a, b) <= tol
    }

    const ALL_MODES: [Interpolation; 4] = [
        Interpolation::Step,
        Interpolation::Linear,
        Interpolation::CatmullRom,
        Interpolation::Bezier,
    ];

    #[test]
    fn empty_is_none_and_one_key_is_constant() {
        let c = Channel::<DVec3>::new(vec![], Interpolation::CatmullRom, Ends::Reflect).unwrap();
        assert_eq!(c.eval(0.0), None);
        let p = DVec3::new(1.0, 2.0, 3.0);
        let c = Channel::new(vec![key(2.0, p)], Interpolation::CatmullRom, Ends::Cyclic).unwrap();
        for t in [-1e9, 0.0, 2.0, 5.0, f64::NAN, f64::INFINITY] {
            assert_eq!(c.eval(t), Some(p), "t = {t}");
        }
    }

    #[test]
    fn every_mode_passes_through_every_key_exactly() {
        let keys = vkeys(&[
            (0.0, [0.0, 0.0, 0.0]),
            (0.7, [1.0, 2.0, -1.0]),
            (1.0, [3.0, -2.0, 0.5]),
            (2.5, [-1.0, 0.0, 4.0]),
            (3.0, [0.0, 1.0, 1.0]),
        ]);
        for mode in ALL_MODES {
            for ends in [Ends::Reflect, Ends::Phantom] {
                if ends == Ends::Phantom
                    && !matches!(mode, Interpolation::CatmullRom | Interpolation::Bezier)
                {
                    continue;
                }
                let c = Channel::new(keys.clone(), mode, ends).unwrap();
                let range = if ends == Ends::Phantom {
                    1..keys.len() - 1
                } else {
                    0..keys.len()
                };
                for k in &keys[range] {
                    assert_eq!(
                        c.eval(k.t),
                        Some(k.value),
                        "{mode:?} {ends:?} at t = {}",
                        k.t
                    );
                }
            }
        }
    }

    #[test]
    fn step_is_right_continuous_and_linear_is_the_chord() {
        let keys = vkeys(&[(0.0, [0.0; 3]), (1.0, [2.0, 4.0, 6.0]), (3.0, [0.0; 3])]);
        let s = Channel::new(keys.clone(), Interpolation::Step, Ends::Reflect).unwrap();
        assert_eq!(s.eval(0.999), Some(DVec3::ZERO));
        assert_eq!(s.eval(1.0), Some(DVec3::new(2.0, 4.0, 6.0)));
        assert_eq!(s.eval(2.999), Some(DVec3::new(2.0, 4.0, 6.0)));
        assert_eq!(s.eval(3.0), Some(DVec3::ZERO));
        let l = Channel::new(keys, Interpolation::Linear, Ends::Reflect).unwrap();
        let v = l.eval(0.25).unwrap();
        assert!(close(v, DVec3::new(0.5, 1.0, 1.5), 1e-15), "{v}");
        let v = l.eval(2.0).unwrap();
        assert!(close(v, DVec3::new(1.0, 2.0, 3.0), 1e-15), "{v}");
    }

    #[test]
    fn outside_the_keys_the_ends_hold() {
        let keys = vkeys(&[(1.0, [1.0; 3]), (2.0, [2.0; 3]), (3.0, [5.0; 3])]);
        let c = Channel::new(keys, Interpolation::CatmullRom, Ends::Reflect).unwrap();
        assert_eq!(c.eval(-5.0), Some(DVec3::ONE));
        assert_eq!(c.eval(9.0), Some(DVec3::splat(5.0)));
        assert_eq!(c.eval(f64::NAN), Some(DVec3::ONE));
    }

    /// Evenly spaced keys: the controls are exactly the book's
    /// `d_i = (c_{i+1} − c_{i−1})/6 + c_i`, `e_i = −(c_{i+2} − c_i)/6 + c_{i+1}`.
    #[test]
    fn even_spacing_gives_the_books_sixths_for_vectors() {
        let c: Vec<DVec3> = (0..6)
            .map(|k| {
                let k = k as f64;
                DVec3::new(k, 2.0 * (0.9 * k).sin(), 3.0 * (0.6 * k).cos())
            })
            .collect();
        let keys: Vec<_> = c
            .iter()
            .enumerate()
            .map(|(i, &v)| key(i as f64, v))
            .collect();
        let ch = Channel::new(keys, Interpolation::CatmullRom, Ends::Reflect).unwrap();
        for i in 1..4 {
            let b = ch.segments()[i].bezier;
            let d = c[i] + (c[i + 1] - c[i - 1]) * (1.0 / 6.0);
            let e = c[i + 1] - (c[i + 2] - c[i]) * (1.0 / 6.0);
            assert_eq!((b.d, b.e), (d, e), "segment {i}");
        }
    }

    #[test]
    fn even_spacing_gives_the_books_sixths_for_rotations() {
        let c: Vec<DQuat> = (0..6)
            .map(|k| {
                let k = k as f64;
                DQuat::from_euler(glam::EulerRot::ZYX, 0.4 * k, 0.7 * k, -0.3 * k)
            })
            .collect();
        let keys: Vec<_> = c
            .iter()
            .enumerate()
            .map(|(i, &v)| key(i as f64, v))
            .collect();
        let ch = Channel::new(keys, Interpolation::CatmullRom, Ends::Reflect).unwrap();
        for i in 1..4 {
            let b = ch.segments()[i].bezier;
            let d = qpow(short(c[i + 1] * c[i - 1].conjugate()), 1.0 / 6.0) * c[i];
            let e = qpow(short(c[i + 2] * c[i].conjugate()), -1.0 / 6.0) * c[i + 1];
            assert_eq!((b.d, b.e), (d, e), "segment {i}");
        }
    }

    #[test]
    fn two_keys_with_reflect_move_straight_at_constant_speed() {
        let (a, b) = (DVec3::new(1.0, -2.0, 0.5), DVec3::new(4.0, 2.0, -1.5));
        let c = Channel::new(
            vec![key(1.0, a), key(3.0, b)],
            Interpolation::CatmullRom,
            Ends::Reflect,
        )
        .unwrap();
        for i in 0..=20 {
            let u = i as f64 / 20.0;
            let v = c.eval(1.0 + 2.0 * u).unwrap();
            assert!(close(v, a + (b - a) * u, 1e-14), "u = {u}: {v}");
        }
        let (qa, qb) = (
            DQuat::from_axis_angle(DVec3::Y, 0.3),
            DQuat::from_axis_angle(DVec3::new(1.0, 1.0, 0.0).normalize(), 2.5),
        );
        let c = Channel::new(
            vec![key(0.0, qa), key(1.0, qb)],
            Interpolation::CatmullRom,
            Ends::Reflect,
        )
        .unwrap();
        for i in 0..=20 {
            let u = i as f64 / 20.0;
            let v = c.eval(u).unwrap();
            let want = crate::spline::slerp(qa, qb, u);
            assert!(qclose(v, want, 1e-13), "u = {u}: {v} vs {want}");
        }
    }

    #[test]
    fn refusals() {
        let k = vkeys(&[(0.0, [0.0; 3]), (1.0, [1.0; 3]), (1.0, [2.0; 3])]);
        assert_eq!(
            Channel::new(k, Interpolation::Linear, Ends::Reflect),
            Err(ChannelError::NotIncreasing {
                key: 2,
                t: 1.0,
                prev: 1.0
            })
        );
        let k = vkeys(&[(0.0, [0.0; 3]), (1.0, [1.0; 3]), (2.0, [2.0; 3])]);
        assert_eq!(
            Channel::new(k.clone(), Interpolation::CatmullRom, Ends::Phantom),
            Err(ChannelError::TooFewForPhantom { count: 3 })
        );
        assert_eq!(
            Channel::new(k.clone(), Interpolation::Linear, Ends::Phantom),
            Err(ChannelError::PhantomNeedsCubic)
        );
        assert_eq!(
            Channel::new(k, Interpolation::CatmullRom, Ends::Cyclic),
            Err(ChannelError::CyclicNotClosed)
        );
        let k = vec![key(f64::NAN, 1.0)];
        assert_eq!(
            Channel::new(k, Interpolation::Step, Ends::Reflect),
            Err(ChannelError::NonFiniteTime { key: 0 })
        );
        // Rotations close up to sign.
        let q = DQuat::from_axis_angle(DVec3::X, 1.0);
        let r = DQuat::from_axis_angle(DVec3::Z, 1.0);
        let keys = vec![key(0.0, q), key(1.0, r), key(2.0, -q)];
        assert!(Channel::new(keys, Interpolation::CatmullRom, Ends::Cyclic).is_ok());
    }

    #[test]
    fn phantom_runs_between_the_second_and_the_second_last_key() {
        let keys = vkeys(&[
            (0.0, [9.0; 3]),
            (1.0, [1.0; 3]),
            (2.0, [2.0; 3]),
            (3.0, [4.0; 3]),
            (4.0, [-9.0; 3]),
        ]);
        let c = Channel::new(keys, Interpolation::CatmullRom, Ends::Phantom).unwrap();
        assert_eq!(c.segments().len(), 2);
        assert_eq!(c.eval(0.5), Some(DVec3::ONE));
        assert_eq!(c.eval(3.5), Some(DVec3::splat(4.0)));
        // d_1 uses the phantom c_0: c_1 + (c_2 − c_0)/6.
        let d = c.segments()[0].bezier.d;
        assert!(
            close(d, DVec3::splat(1.0 + (2.0 - 9.0) / 6.0), 1e-15),
            "{d}"
        );
    }

    #[test]
    fn cyclic_wraps_time() {
        let keys = vkeys(&[
            (0.0, [0.0; 3]),
            (1.0, [1.0, 0.0, 0.0]),
            (3.0, [0.0, 2.0, 0.0]),
            (4.0, [0.0; 3]),
        ]);
        for mode in ALL_MODES {
            let c = Channel::new(keys.clone(), mode, Ends::Cyclic).unwrap();
            for t in [0.3, 1.0, 2.2, 3.9] {
                let v = c.eval(t).unwrap();
                for p in [-8.0, -4.0, 4.0, 12.0] {
                    let w = c.eval(t + p).unwrap();
                    assert!(close(v, w, 1e-12), "{mode:?} t = {t} + {p}: {v} vs {w}");
                }
            }
        }
    }

    #[test]
    fn bezier_uses_explicit_controls() {
        let mut keys = vkeys(&[(0.0, [0.0; 3]), (3.0, [2.0, 0.0, 0.0])]);
        keys[0].out = Some(DVec3::new(0.5, 1.0, 0.0));
        keys[1].inn = Some(DVec3::new(1.5, 1.0, 0.0));
        let c = Channel::new(keys.clone(), Interpolation::Bezier, Ends::Reflect).unwrap();
        let b = c.segments()[0].bezier;
        assert_eq!(
            (b.d, b.e),
            (DVec3::new(0.5, 1.0, 0.0), DVec3::new(1.5, 1.0, 0.0))
        );
        // Bernstein form at u = 1/2: (c0 + 3d + 3e + c1)/8.
        let v = c.eval(1.5).unwrap();
        assert!(close(v, DVec3::new(1.0, 0.75, 0.0), 1e-15), "{v}");
        // Catmull-Rom ignores them.
        let c = Channel::new(keys, Interpolation::CatmullRom, Ends::Reflect).unwrap();
        assert!(close(
            c.eval(1.5).unwrap(),
            DVec3::new(1.0, 0.0, 0.0),
            1e-15
        ));
    }

    /// The peers' workload S1 (`shared/peers/WORKLOADS.md`): uniform Catmull-Rom through
    /// `P_k = (k, 2 sin 0.9k, 3 cos 0.6k)`; our non-uniform formula reduces to it, so the
    /// checksums of the `splines` crate come out.
    #[test]
    fn s1_workload_checksums() {
        let keys = (0..10)
            .map(|k| {
                let k = k as f64;
                key(
                    k,
                    DVec3::new(k, 2.0 * (0.9 * k).sin(), 3.0 * (0.6 * k).cos()),
                )
            })
            .collect();
        let c = Channel::new(keys, Interpolation::CatmullRom, Ends::Reflect).unwrap();
        let n = 1_000_000;
        let mut sum = DVec3::ZERO;
        for i in 0..n {
            sum += c.eval(1.0 + 7.0 * (i as f64 / n as f64)).unwrap();
        }
        let mean = sum / n as f64;
        assert!(
            close(mean, DVec3::new(4.499996, 0.004168, -1.112688), 1e-6),
            "{mean}"
        );
        let v = c.eval(4.5).unwrap();
        assert!(close(v, DVec3::new(4.5, -1.554384, -2.704222), 1e-6), "{v}");
    }

    /// The controls are the spec's formulas for uneven spacing, ends included.
    #[test]
    fn uneven_spacing_controls_follow_the_spec() {
        let t = [0.0, 0.4, 1.5, 1.7, 3.0];
        let c: Vec<DVec3> = (0..5)
            .map(|k| DVec3::new(k as f64, (k * k) as f64 * 0.3, -(k as f64).sqrt()))
            .collect();
        let keys: Vec<_> = t.iter().zip(&c).map(|(&t, &v)| key(t, v)).collect();
        let ch = Channel::new(keys.clone(), Interpolation::CatmullRom, Ends::Reflect).unwrap();
        let s = ch.segments();
        for i in 1..3 {
            let h = t[i + 1] - t[i];
            let a = h / (3.0 * (t[i + 1] - t[i - 1]));
            let b = h / (3.0 * (t[i + 2] - t[i]));
            assert_eq!(s[i].bezier.d, c[i] + (c[i + 1] - c[i - 1]) * a, "d_{i}");
            assert_eq!(s[i].bezier.e, c[i + 1] + (c[i + 2] - c[i]) * -b, "e_{i}");
        }
        // Reflect: d_0 = c_0 + (c_1 − c_0)/3, e_{n−1} = c_n − (c_n − c_{n−1})/3.
        assert!(close(s[0].bezier.d, c[0] + (c[1] - c[0]) / 3.0, 1e-15));
        assert!(close(s[3].bezier.e, c[4] - (c[4] - c[3]) / 3.0, 1e-15));
        // Cyclic: c_{−1} = c_{n−1} at t_{n−1} − P, c_{n+1} = c_1 at t_1 + P.
        let mut ck = keys;
        ck[4].value = c[0];
        let cy = Channel::new(ck, Interpolation::CatmullRom, Ends::Cyclic).unwrap();
        let p = t[4] - t[0];
        let a0 = (t[1] - t[0]) / (3.0 * (t[1] - (t[3] - p)));
        let d0 = c[0] + (c[1] - c[3]) * a0;
        assert!(close(cy.segments()[0].bezier.d, d0, 1e-15));
        let b3 = (t[4] - t[3]) / (3.0 * (t[1] + p - t[3]));
        let e3 = c[0] - (c[1] - c[3]) * b3;
        assert!(close(cy.segments()[3].bezier.e, e3, 1e-15));
    }

    /// Regression: with these bezier controls (identities) the second segment's construction
    /// arrives at −c_2; before the sign was carried from segment to segment, the output
    /// components jumped from −c_2 to c_2 at t_2 (found by
    /// `properties::bezier_segments_meet_their_keys_with_the_same_sign`).
    #[test]
    fn a_segment_arriving_at_the_antipode_flips_what_follows() {
        let q = |z: f64, w: f64| DQuat::from_xyzw(0.0, 0.0, z, w);
        let keys: Vec<Key<DQuat>> = [
            q(0.0, 1.0),
            q(-0.9277663991493313, 0.3731615047261487),
            q(0.964844924269254, 0.26281984725636237),
        ]
        .iter()
        .enumerate()
        .map(|(i, &v)| Key {
            t: i as f64,
            value: v,
            inn: Some(DQuat::IDENTITY),
            out: Some(DQuat::IDENTITY),
        })
        .collect();
        let c = Channel::new(keys, Interpolation::Bezier, Ends::Reflect).unwrap();
        let (before, at, after) = (
            c.eval(2.0 - 1e-9).unwrap(),
            c.eval(2.0).unwrap(),
            c.eval(3.0).unwrap(),
        );
        assert!(
            (before - at).length() < 1e-6 && at == after,
            "{before} {at} {after}"
        );
        assert!(qclose(at, q(0.964844924269254, 0.26281984725636237), 1e-15));
    }
}
