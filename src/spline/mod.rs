//! The spline core: one algorithm for numbers, vectors and quaternions.
//!
//! Gortler's idea (ch. 9): write de Casteljau and Catmull-Rom once in terms of a few
//! operations, then substitute them. For vectors the "difference" of `a` and `b` is `b − a`,
//! scaling is multiplication and applying a difference is addition; for unit quaternions the
//! difference is `short(b a⁻¹)`, scaling is the power `q^α` and applying is left
//! multiplication. [`SplineValue`] names those operations; [`CubicBezier`] and [`Channel`]
//! use nothing else.
//!
//! # Evaluation cost, and the design it replaced
//!
//! [`Channel::new`] does everything that does not depend on the time: it checks the keys,
//! computes every segment's controls `d_i, e_i` and prepares each segment
//! ([`PreparedBezier`]), so [`Channel::eval`] is a binary search over the segment start times
//! and one de Casteljau evaluation. The simpler design — [`CubicBezier::eval`] on the stored
//! controls, six full slerps per quaternion value — measured 281 ns per rotation and 337 ns
//! per pose (`benches/poses.rs`, 2-core Xeon). Its three first-level slerps run between fixed
//! controls, so preparing them as an arc ([`QuatArc`]) leaves one `sin_cos` each: 196 ns per
//! rotation, 212 ns per pose, the same formula to rounding. Vectors keep exactly the same
//! arithmetic (14.5 ns per S1 translation).
//!
//! The slerps themselves ([`slerp`], [`QuatArc::at`]) are `cos(uθ) q0 + sin(uθ) r/s`, the
//! spec's `short(q1 q0⁻¹)^u q0` expanded (no quaternion product), with a `sin_cos` and an
//! `atan2` of our own (`trig.rs`: polynomials on the slerp's angles, within 1e-15 of the
//! exact functions) instead of libm's: a whole pose costs about two thirds of the time it
//! took with libm (`benches/README.md`, "Poses").
//!
//! Last, a cubic segment's whole curve is a fixed function of `u`, so `Channel::new` also
//! fits it by a polynomial of degree 3–15 in `u` (`fit.rs`: Chebyshev interpolation at 17
//! points, checked against the exact chain at 33 and kept only within 1e-13), and
//! [`Channel::eval`] evaluates that polynomial (Estrin's scheme, about 4 dependent
//! multiply-adds deep) instead of the chain of slerps, whose second and third levels are
//! dependent on each other: 37 ns instead of 170 ns per rotation, 62 ns instead of 222 ns
//! per pose in one session on the 2-core EPYC. Vectors keep de Casteljau: their curve is a
//! cubic already, and six lerps cost no more than its power form. A segment that does not
//! fit (a chain that changes its short way inside the segment, wild controls) keeps de
//! Casteljau; the values are the chain's to within 1e-13 either way (property-tested
//! against the plain chain to 1e-12).

mod bezier;
mod channel;
mod fit;
mod hermite;
mod mode;
mod patch;
mod quat;
mod trig;
mod value;

#[cfg(test)]
mod properties;

pub use bezier::{de_casteljau, de_casteljau_levels, CubicBezier, DeCasteljau, PreparedBezier};
pub use channel::{Channel, ChannelError, Key, Segment};
pub use hermite::{hermite_keys, HermiteKey};
pub use mode::{Ends, Interpolation};
pub use patch::{bernstein, BezierPatch, PatchSample, MAX_PATCH_DEGREE};
pub use quat::{qpow, short, slerp};
pub use value::{QuatArc, SplineValue};
