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
/// steps `T_k` (see [`ENCODE8_STEPS`]) at or below `l`, found by binary search. Since the
/// encode is increasing, this is the rounded encoding computed in exact arithmetic (a value
/// within one float ulp of a step may land on either side of it).
#[must_use]
pub fn encode_srgb8(l: f32) -> u8 {
    let steps = &*ENCODE8_STEPS;
    // NaN compares false everywhere: it encodes as 0.
    steps.partition_point(|&t| t <= l) as u8
}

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
