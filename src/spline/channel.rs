//! A keyframed channel: keys at strictly increasing times, an interpolation mode and an end
//! rule, precomputed into Bezier segments so that evaluation is a search and a de Casteljau.
//!
//! OWNER: issue 2. Bodies marked `todo!` are the spline issue's to write.

use super::{CubicBezier, SplineValue};

/// How a channel moves between keys (spec "Interpolation modes").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Interpolation {
    Step,
    Linear,
    #[default]
    CatmullRom,
    Bezier,
}

/// What a Catmull-Rom or Bezier channel uses for the missing neighbours (spec "Ends").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Ends {
    #[default]
    Reflect,
    Phantom,
    Cyclic,
}

/// One key of a channel: a time, a value, and optional explicit Bezier controls
/// (`out` is `d_i` of the segment that starts here, `inn` is `e_{i−1}` of the one that ends here).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Key<T> {
    pub t: f64,
    pub value: T,
    pub inn: Option<T>,
    pub out: Option<T>,
}

/// Why a set of keys cannot make a channel. `key` is the index of the offending key.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ChannelError {
    #[error("key {key}: time {t} does not come after the previous key's time {prev}")]
    NotIncreasing { key: usize, t: f64, prev: f64 },
    #[error("phantom ends need at least 4 keys, this channel has {count}")]
    TooFewForPhantom { count: usize },
    #[error("phantom ends work only with catmull-rom and bezier interpolation")]
    PhantomNeedsCubic,
    #[error("cyclic ends: the last key must equal the first to close the loop")]
    CyclicNotClosed,
    #[error("key {key}: time is not finite")]
    NonFiniteTime { key: usize },
}

/// One segment `[t0, t1]` of a channel with its Bezier control values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment<T> {
    pub t0: f64,
    pub t1: f64,
    pub bezier: CubicBezier<T>,
}

/// A channel of one value type. With no keys it is the identity of its type, which the
/// caller supplies (zero translation, identity rotation).
#[derive(Debug, Clone, PartialEq)]
pub struct Channel<T> {
    keys: Vec<Key<T>>,
    interpolation: Interpolation,
    ends: Ends,
    segments: Vec<Segment<T>>,
}

impl<T: SplineValue> Channel<T> {
    /// Validates the keys and precomputes the segments' control values
    /// (`d_i`, `e_i` of the spec, per mode and end rule).
    pub fn new(
        keys: Vec<Key<T>>,
        interpolation: Interpolation,
        ends: Ends,
    ) -> Result<Self, ChannelError> {
        let _ = (&keys, interpolation, ends);
        todo!("issue 2")
    }

    /// The keys as given.
    #[must_use]
    pub fn keys(&self) -> &[Key<T>] {
        &self.keys
    }

    #[must_use]
    pub fn interpolation(&self) -> Interpolation {
        self.interpolation
    }

    #[must_use]
    pub fn ends(&self) -> Ends {
        self.ends
    }

    /// The cubic segments with their control values, in time order (for catmull-rom and
    /// bezier; for step and linear the controls are the straight-line ones).
    #[must_use]
    pub fn segments(&self) -> &[Segment<T>] {
        &self.segments
    }

    /// The channel's value at time `t` (seconds); `None` when it has no keys.
    #[must_use]
    pub fn eval(&self, t: f64) -> Option<T> {
        let _ = t;
        todo!("issue 2")
    }
}
