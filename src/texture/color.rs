//! The sRGB transfer function, both ways.
//!
//! glTF stores base-colour and emissive textures and `COLOR_0`… as 8-bit sRGB values; lighting
//! is computed on linear values; the frame is encoded back to sRGB. The formulas are IEC
//! 61966-2-1's:
//!
//! ```text
//! decode: c ≤ 0.04045   ? c / 12.92   : ((c + 0.055) / 1.055)^2.4
//! encode: l ≤ 0.0031308 ? 12.92 · l   : 1.055 · l^(1/2.4) − 0.055
//! ```
//!
//! Both are continuous and strictly increasing on [0, 1] and map 0 ↦ 0, 1 ↦ 1.

use std::sync::LazyLock;

/// The sRGB decode (`c` in [0, 1], result in [0, 1]); see the module docs.
#[must_use]
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.040_45 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// The sRGB encode (`l` in [0, 1], result in [0, 1]); see the module docs.
#[must_use]
pub fn linear_to_srgb(l: f32) -> f32 {
    if l <= 0.003_130_8 {
        12.92 * l
    } else {
        1.055 * l.powf(1.0 / 2.4) - 0.055
    }
}

/// `srgb_to_linear(k / 255)` for every byte `k`: an 8-bit sRGB texel decoded by one load.
pub(crate) static DECODE8: LazyLock<[f32; 256]> =
    LazyLock::new(|| std::array::from_fn(|k| srgb_to_linear(k as f32 / 255.0)));

/// `T_k = srgb_to_linear((k − ½)/255)` for `k = 1 … 255`: the linear value at which the
/// rounded 8-bit encoding steps from `k − 1` to `k`.
static ENCODE8_STEPS: LazyLock<[f32; 255]> =
    LazyLock::new(|| std::array::from_fn(|i| srgb_to_linear((i as f32 + 0.5) / 255.0)));

/// `round(255 · linear_to_srgb(l))` for `l` clamped to [0, 1], without a `powf`: the number of
/// steps `T_k` (see `ENCODE8_STEPS`) at or below `l`. Since the encode is increasing, this
/// is the rounded encoding computed in exact arithmetic (a value within one float ulp of a
/// step may land on either side of it). Found in constant time by `Encode8`.
#[must_use]
#[inline]
pub fn encode_srgb8(l: f32) -> u8 {
    ENCODE8.encode(l)
}

/// [`encode_srgb8`]'s count of steps, in constant time: the floats from `2^e0` (the power of
/// two at or below `T_1`) to 1 are cut into buckets of `2^BUCKET_BITS` consecutive bit
/// patterns (1/256 of a binade); each bucket holds at most one step (the steps are 0.6 % or
/// more apart there, a bucket at most 0.4 % wide: checked when the table is built), so the
/// count is the steps below the bucket plus one compare with the bucket's step.
pub(crate) struct Encode8 {
    /// `T_1`, the first step.
    first: f32,
    /// The bit pattern that bucket 0 starts at.
    lo: u32,
    /// Per bucket: the steps below its first float, and its step (`+∞` if none).
    below: Vec<u8>,
    step: Vec<f32>,
}

/// Bits of the bucket width: 2^15 float bit patterns.
const BUCKET_BITS: u32 = 15;

impl Encode8 {
    fn new() -> Encode8 {
        let steps = &*ENCODE8_STEPS;
        // The largest power of two at or below T_1: its exponent bits, no mantissa.
        let lo = steps[0].to_bits() & 0xff80_0000;
        let buckets = ((1.0f32.to_bits() - lo) >> BUCKET_BITS) as usize + 1;
        let mut below = vec![0u8; buckets];
        let mut step = vec![f32::INFINITY; buckets];
        for b in 0..buckets {
            let first = f32::from_bits(lo + ((b as u32) << BUCKET_BITS));
            let next = f32::from_bits(lo + ((b as u32 + 1) << BUCKET_BITS));
            below[b] = steps.partition_point(|&t| t < first) as u8;
            let inside = &steps[below[b] as usize..steps.partition_point(|&t| t < next)];
            assert!(inside.len() <= 1, "two sRGB steps in one bucket");
            if let Some(&t) = inside.first() {
                step[b] = t;
            }
        }
        Encode8 {
            first: steps[0],
            lo,
            below,
            step,
        }
    }

    /// The number of steps at or below `l` (NaN: 0).
    #[inline]
    pub(crate) fn encode(&self, l: f32) -> u8 {
        // Below the first step, or NaN (which compares as unordered): 0.
        if l.partial_cmp(&self.first).is_none_or(|o| o.is_lt()) {
            return 0;
        }
        if l >= 1.0 {
            return 255;
        }
        let b = ((l.to_bits() - self.lo) >> BUCKET_BITS) as usize;
        self.below[b] + u8::from(l >= self.step[b])
    }
}

/// The constant-time encoder's table.
pub(crate) static ENCODE8: LazyLock<Encode8> = LazyLock::new(Encode8::new);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decode_and_encode_are_inverse_on_every_byte() {
        for k in 0..=255u8 {
            let c = f32::from(k) / 255.0;
            let l = srgb_to_linear(c);
            assert!((linear_to_srgb(l) - c).abs() < 1e-6, "byte {k}: {l}");
            assert_eq!(encode_srgb8(l), k, "byte {k} → {l}");
            assert_eq!(DECODE8[k as usize], l);
        }
    }

    #[test]
    fn encode8_is_the_rounded_formula() {
        // Away from the rounding steps the table search equals the formula.
        for i in 0..=10_000 {
            let l = i as f32 / 10_000.0;
            let exact = linear_to_srgb(l) * 255.0;
            if (exact - exact.floor() - 0.5).abs() > 1e-3 {
                assert_eq!(encode_srgb8(l), exact.round() as u8, "l = {l}");
            }
        }
        assert_eq!(encode_srgb8(-1.0), 0);
        assert_eq!(encode_srgb8(2.0), 255);
        assert_eq!(encode_srgb8(f32::NAN), 0);
    }

    /// The constant-time encoder gives the binary search's count exactly: at every step and
    /// its neighbours (±4 ulps), over a dense sweep of [0, 1] and beyond, and at the special
    /// values.
    #[test]
    fn bucketed_encode_is_the_binary_search() {
        let search = |l: f32| ENCODE8_STEPS.partition_point(|&t| t <= l) as u8;
        let check =
            |l: f32| assert_eq!(encode_srgb8(l), search(l), "l = {l:e} ({:#x})", l.to_bits());
        for &t in ENCODE8_STEPS.iter() {
            for d in -4i32..=4 {
                check(f32::from_bits((t.to_bits() as i32 + d) as u32));
            }
        }
        for b in (0..=1.0f32.to_bits() + 64).step_by(61) {
            check(f32::from_bits(b));
        }
        for l in [
            -0.0,
            -1.0,
            1.0,
            2.0,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
            f32::MIN_POSITIVE,
        ] {
            check(l);
        }
    }

    #[test]
    fn known_values_and_continuity() {
        // Mid-grey: sRGB 0.5 is linear 0.2140 (the textbook value).
        assert!((srgb_to_linear(0.5) - 0.214_041).abs() < 1e-5);
        // The two pieces meet at the breakpoints.
        let (a, b) = (0.040_45f32, 0.040_45f32 + 1e-6);
        assert!((srgb_to_linear(a) - srgb_to_linear(b)).abs() < 1e-6);
        let (a, b) = (0.003_130_8f32, 0.003_130_8f32 + 1e-7);
        assert!((linear_to_srgb(a) - linear_to_srgb(b)).abs() < 1e-5);
        // Increasing.
        let mut prev = -1.0;
        for i in 0..=1000 {
            let v = srgb_to_linear(i as f32 / 1000.0);
            assert!(v > prev);
            prev = v;
        }
    }
}
