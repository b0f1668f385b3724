//! The level of detail: how many base-level texels a pixel spans (`ρ`, from the UV
//! derivatives), its logarithm `λ`, and the mip levels and mix that `λ` picks.

use super::{floor, Filter, Sampler};

/// The coefficients of [`log2`]'s series: `2 / ((2k + 1) ln 2)`, `k = 0 … 4`.
pub(crate) const LOG2_SERIES: [f32; 5] = [
    2.0 / std::f32::consts::LN_2,
    2.0 / 3.0 / std::f32::consts::LN_2,
    2.0 / 5.0 / std::f32::consts::LN_2,
    2.0 / 7.0 / std::f32::consts::LN_2,
    2.0 / 9.0 / std::f32::consts::LN_2,
];

/// `log2 x` for `x ≥ 0` in `f32` arithmetic of its own (the same bits on every machine
/// and in every lane loop, where a libm call would be neither), within 3 units in the last
/// place:
///
/// ```text
/// x = 2^e · m,  m ∈ [√½, √2]          (subnormal x scaled by 2^23 first)
/// s = (m − 1) / (m + 1),  |s| ≤ 0.1716
/// log2 m = 2/ln 2 · atanh s = 2/ln 2 · (s + s³/3 + s⁵/5 + s⁷/7 + s⁹/9 + …)
/// log2 x = e + log2 m
/// ```
///
/// The series' next term is below `2^−28` of the sum. Exact at powers of two (`m = 1`,
/// `s = 0`); `log2 0 = −∞`, `log2 ∞ = ∞`, NaN (and a negative `x`) gives NaN.
#[inline(always)]
pub(crate) fn log2(x: f32) -> f32 {
    const C: [f32; 5] = LOG2_SERIES;
    let tiny = x < f32::MIN_POSITIVE;
    let y = if tiny { x * 8_388_608.0 } else { x };
    let b = y.to_bits();
    let e = ((b >> 23) & 0xff) as i32 - 127 - if tiny { 23 } else { 0 };
    // `m ∈ [1, 2)` from the fraction; above √2 (`0x3fb504f3`, √2 rounded up) halved.
    let frac = (b & 0x007f_ffff) | 0x3f80_0000;
    let big = frac > 0x3fb5_04f3;
    let m = f32::from_bits(if big { frac - 0x0080_0000 } else { frac });
    let e = (e + i32::from(big)) as f32;
    let s = (m - 1.0) / (m + 1.0);
    let z = s * s;
    let r = e + s * (C[0] + z * (C[1] + z * (C[2] + z * (C[3] + z * C[4]))));
    if x == 0.0 {
        f32::NEG_INFINITY
    } else if (0.0..f32::INFINITY).contains(&x) {
        r
    } else if x == f32::INFINITY {
        x
    } else {
        f32::NAN
    }
}

/// `ρ² = max(‖∂uv/∂x ⊙ (w, h)‖², ‖∂uv/∂y ⊙ (w, h)‖²)` (module docs).
#[inline(always)]
pub(super) fn rho2(w: f32, h: f32, dudx: f32, dvdx: f32, dudy: f32, dvdy: f32) -> f32 {
    let (ax, ay) = (dudx * w, dvdx * h);
    let (bx, by) = (dudy * w, dvdy * h);
    (ax * ax + ay * ay).max(bx * bx + by * by)
}

/// The filter (linear or not), the two levels `A`, `B` and their mix that sampler `s` uses
/// at level of detail `lambda` in a texture of last level `q` (module docs; one level is
/// returned twice, with mix 0), without a branch on `lambda` (the sampler's modes are the
/// same for every lane).
#[inline(always)]
pub(super) fn levels_lane(s: &Sampler, lambda: f32, q: usize) -> (bool, usize, usize, f32) {
    // Not `lambda <= 0` and not NaN.
    let minify = lambda > 0.0;
    let linear = if minify { s.min } else { s.mag } == Filter::Linear;
    let (a, b, f) = match s.mip {
        None => (0, 0, 0.0),
        Some(Filter::Nearest) => {
            let d = mip_nearest(lambda, q);
            (d, d, 0.0)
        }
        Some(Filter::Linear) => {
            // Levels number at most 15 (sides up to 2^14): exact as `i32` and `f32`; below
            // the top, 0 ≤ ⌊λ⌋ < q. (`as` saturates: NaN and ∞ give levels not selected.)
            let d1 = floor(lambda);
            let top = d1 >= q as i32 as f32;
            let d = d1.max(0.0) as i32 as usize;
            if top {
                (q, q, 0.0)
            } else {
                (d, d + 1, lambda - d1)
            }
        }
    };
    if minify {
        (linear, a, b, f)
    } else {
        (linear, 0, 0, 0.0)
    }
}

/// [`levels_lane`] of every lane into `linear`, `level` (A, B) and `mix`, in a loop for
/// the sampler's mip mode alone (which vectorises).
#[inline(always)]
pub(super) fn levels_lanes<const N: usize>(
    s: &Sampler,
    lambda: &[f32; N],
    q: usize,
    linear: &mut [bool; N],
    level: &mut [[u32; N]; 2],
    mix: &mut [f32; N],
) {
    let mut one = |s: &Sampler| {
        for j in 0..N {
            let (l, a, b, f) = levels_lane(s, lambda[j], q);
            (linear[j], level[0][j], level[1][j], mix[j]) = (l, a as u32, b as u32, f);
        }
    };
    let (mag, min) = (s.mag, s.min);
    // The same sampler, spelled out per mode so that each loop sees constants.
    match (s.mip, mag, min) {
        (Some(Filter::Linear), Filter::Linear, Filter::Linear) => one(&Sampler {
            mip: Some(Filter::Linear),
            mag: Filter::Linear,
            min: Filter::Linear,
            ..*s
        }),
        (Some(Filter::Linear), _, _) => one(&Sampler {
            mip: Some(Filter::Linear),
            ..*s
        }),
        (Some(Filter::Nearest), _, _) => one(&Sampler {
            mip: Some(Filter::Nearest),
            ..*s
        }),
        (None, _, _) => one(&Sampler { mip: None, ..*s }),
    }
}

/// The mipmap-nearest level for `λ > 0` and last level `q` (module docs).
#[inline(always)]
pub(super) fn mip_nearest(lambda: f32, q: usize) -> usize {
    if lambda <= 0.5 {
        0
    } else {
        // `⌈x⌉ = −⌊−x⌋` (exactly, `f32::ceil`), without the call `ceil` is on the baseline
        // instruction set, which the compiler makes for every lane, as it is cheap on AVX2.
        (-floor(-(lambda + 0.5)) - 1.0).min(q as i32 as f32) as i32 as usize
    }
}
