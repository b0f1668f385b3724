//! The interpolation modes and end rules of a channel: one definition, read by the spline
//! core, the scene loader (`interpolation = "…"`, `ends = "…"`) and the plot files.
//!
//! Adding a mode: a variant here (and its name in [`Interpolation::name`]), and its controls in `channel.rs` (`Channel::new`).

use serde::Deserialize;

/// How a channel moves between keys.
///
/// - `step`: the value of key `i` holds on `[t_i, t_{i+1})`.
/// - `linear`: `lerp(c_i, c_{i+1}, u)` (slerp for rotations), `u = (t − t_i)/(t_{i+1} − t_i)`.
/// - `catmull-rom`: the cubic Bezier `c_i, d_i, e_i, c_{i+1}` with Catmull-Rom controls
///   (see [`crate::Channel::new`] for `d_i`, `e_i`).
/// - `bezier`: as `catmull-rom`, with the key's explicit `out` / `in` controls where given.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Interpolation {
    /// Hold each key's value until the next key.
    Step,
    /// Straight line (slerp for rotations) between neighbouring keys.
    Linear,
    /// Cubic through the keys with Catmull-Rom controls (the default).
    #[default]
    CatmullRom,
    /// Cubic with explicit controls where given, Catmull-Rom controls elsewhere.
    Bezier,
}

impl Interpolation {
    /// The name as written in scene and plot files (`"catmull-rom"`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Interpolation::Step => "step",
            Interpolation::Linear => "linear",
            Interpolation::CatmullRom => "catmull-rom",
            Interpolation::Bezier => "bezier",
        }
    }

    /// True for the modes whose segments are true cubics built from neighbouring keys (and
    /// so need an end rule for the first and last segment).
    #[must_use]
    pub fn is_cubic(self) -> bool {
        matches!(self, Interpolation::CatmullRom | Interpolation::Bezier)
    }
}

/// What a Catmull-Rom or Bezier channel uses for the missing neighbours of its first and
/// last key.
///
/// - `reflect` (default): `d_0 = c_0 + (c_1 − c_0)/3`, `e_{n−1} = c_n − (c_n − c_{n−1})/3`.
/// - `phantom`: the first and last keys are only neighbours; the channel runs from key 1 to
///   key `n − 1` (at least 4 keys).
/// - `cyclic`: the last key must equal the first; time wraps with period `P = t_n − t_0`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Ends {
    /// Reflect the neighbouring key across the end key (the default).
    #[default]
    Reflect,
    /// The first and last keys serve only as neighbours.
    Phantom,
    /// The keys form a loop; time wraps around.
    Cyclic,
}

impl Ends {
    /// The name as written in scene and plot files (`"reflect"`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Ends::Reflect => "reflect",
            Ends::Phantom => "phantom",
            Ends::Cyclic => "cyclic",
        }
    }
}
