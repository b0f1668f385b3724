//! The spline core: one algorithm for numbers, vectors and quaternions.
//!
//! Gortler's idea (ch. 9): write de Casteljau and Catmull-Rom once in terms of a few
//! operations, then substitute them. For vectors the "difference" of `a` and `b` is `b − a`,
//! scaling is multiplication and applying a difference is addition; for unit quaternions the
//! difference is `short(b a⁻¹)`, scaling is the power `q^α` and applying is left
//! multiplication. [`SplineValue`] names those operations; [`CubicBezier`] and [`Channel`]
//! use nothing else.
//!
//! OWNER: issue 2 (spline core). Public names listed here are used by `anim`, `plot` and
//! `raster`; extend them freely, rename only with a grep.

mod bezier;
mod channel;
mod quat;
mod value;

#[cfg(test)]
mod properties;

pub use bezier::{CubicBezier, DeCasteljau, PreparedBezier};
pub use channel::{Channel, ChannelError, Ends, Interpolation, Key, Segment};
pub use quat::{qpow, short, slerp};
pub use value::{QuatArc, SplineValue};
