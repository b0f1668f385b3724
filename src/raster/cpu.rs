//! Runtime CPU dispatch: the tile loop (coverage, depth, interpolation, shading, resolve)
//! is compiled three times, for the baseline instruction set, with AVX2 enabled, and with
//! AVX2 and AVX-512 enabled, and each frame band runs the widest instance the CPU has.
//!
//! The instances are the same Rust code: the lane loops of eight `f32` become one 256-bit
//! register instead of two 128-bit ones; with AVX-512 the compiler also has 32 vector
//! registers instead of 16, mask registers for the lane tests, and 512-bit registers for
//! the longer loops. Some kernels are also written out in AVX2
//! intrinsics, because the compiler vectorises their lane loops across the wrong axis
//! (pairs of terms, channels) with shuffles between the steps, or not at all: a run's
//! perspective weights (`setup::weights_avx2`), the shading kernel
//! (`shade::avx2::shade_lanes`; with AVX-512, `shade::avx512` shades two sets of eight
//! lanes in one 512-bit register, and four sets in two), the coverage and depth tests of
//! four pixels at four samples with AVX-512 (`tile::quads_avx512`), the store of a run's
//! colours into its pixels
//! (`resolve::store_run_avx2`), and the eight-lane texture sampler
//! (`texture::sampler::avx2`, whose level choice and `as i32` conversions stayed scalar
//! calls and lane-by-lane code in the portable loops). They follow the portable code
//! operation by operation; tests compare their bits with it. No
//! fused multiply-add is enabled and Rust never contracts `a · b + c` on its own, so every
//! IEEE operation is the same in every instance and the frames are the same bytes (a test
//! renders with each and compares).
//!
//! The `unsafe` blocks call `target_feature` functions (the instances
//! `pipeline::band_tiles_avx2` and `pipeline::band_tiles_avx512` and the kernels) after
//! [`isa`] has found their instruction sets with `is_x86_feature_detected!`, the only
//! requirement of a `target_feature` function, and
//! load and store the kernels' eight-lane arrays (the sampler also loads texels at indices
//! it has checked to be in range first).
//!
//! `FLIPBOOK_SIMD=portable` in the environment forces the baseline instance, and
//! `FLIPBOOK_SIMD=avx2` the AVX2 instance on an AVX-512 CPU (read once per process), for
//! those comparisons and for measuring what the dispatch gains.

use std::sync::OnceLock;

/// The instruction sets a tile loop can be run with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Isa {
    /// The target's baseline (SSE2 on x86-64).
    Portable,
    /// x86-64 with AVX2.
    Avx2,
    /// x86-64 with AVX2 and AVX-512 (F, BW, DQ, VL).
    Avx512,
}

/// The instruction set to use: the widest the CPU has, unless `FLIPBOOK_SIMD` is
/// `portable` (the baseline) or `avx2` (AVX2 even on an AVX-512 CPU).
pub(crate) fn isa() -> Isa {
    static ISA: OnceLock<Isa> = OnceLock::new();
    *ISA.get_or_init(|| {
        let forced = std::env::var_os("FLIPBOOK_SIMD");
        if forced.as_ref().is_some_and(|v| v == "portable") {
            return Isa::Portable;
        }
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            if avx512_detected() && forced.is_none_or(|v| v != "avx2") {
                return Isa::Avx512;
            }
            return Isa::Avx2;
        }
        Isa::Portable
    })
}

/// Whether the CPU has the AVX-512 subsets the AVX-512 instance and kernel are compiled
/// with (F, BW, DQ, VL), whatever `FLIPBOOK_SIMD` says.
#[cfg(target_arch = "x86_64")]
pub(crate) fn avx512_detected() -> bool {
    std::arch::is_x86_feature_detected!("avx512f")
        && std::arch::is_x86_feature_detected!("avx512bw")
        && std::arch::is_x86_feature_detected!("avx512dq")
        && std::arch::is_x86_feature_detected!("avx512vl")
}

/// Whether the AVX2 kernels may run: [`isa`] is `Avx2` or `Avx512` only after
/// `is_x86_feature_detected!("avx2")`.
#[inline(always)]
pub(crate) fn avx2() -> bool {
    isa() != Isa::Portable
}
