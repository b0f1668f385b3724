//! Runtime CPU dispatch: the tile loop (coverage, depth, interpolation, shading, resolve)
//! is compiled twice, once for the baseline instruction set and once with AVX2 enabled,
//! and each frame band runs the AVX2 instance when the CPU has it.
//!
//! Both instances are the same Rust code: the lane loops of eight `f32` become one 256-bit
//! register instead of two 128-bit ones. Some kernels are also written out in AVX2
//! intrinsics, because the compiler vectorises their lane loops across the wrong axis
//! (pairs of terms, channels) with shuffles between the steps, or not at all: a run's
//! perspective weights (`setup::weights_avx2`), the shading kernel
//! (`shade::avx2::shade_lanes`), the store of a run's colours into its pixels
//! (`resolve::store_run_avx2`), and the eight-lane texture sampler
//! (`texture::sampler::avx2`, whose level choice and `as i32` conversions stayed scalar
//! calls and lane-by-lane code in the portable loops). They follow the portable code
//! operation by operation; tests compare their bits with it. No
//! fused multiply-add is enabled and Rust never contracts `a · b + c` on its own, so every
//! IEEE operation is the same in both and the frames are the same bytes (a test renders
//! with both and compares).
//!
//! The `unsafe` blocks call `target_feature` functions (the AVX2 instance
//! `pipeline::band_tiles_avx2` and the kernels) after [`isa`] has found AVX2 with
//! `is_x86_feature_detected!`, the only requirement of a `target_feature` function, and
//! load and store the kernels' eight-lane arrays (the sampler also loads texels at indices
//! it has checked to be in range first).
//!
//! `FLIPBOOK_SIMD=portable` in the environment forces the baseline instance (read once per
//! process), for that comparison and for measuring what the dispatch gains.

use std::sync::OnceLock;

/// The instruction sets a tile loop can be run with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Isa {
    /// The target's baseline (SSE2 on x86-64).
    Portable,
    /// x86-64 with AVX2.
    Avx2,
}

/// The instruction set to use: AVX2 when the CPU has it, unless `FLIPBOOK_SIMD=portable`.
pub(crate) fn isa() -> Isa {
    static ISA: OnceLock<Isa> = OnceLock::new();
    *ISA.get_or_init(|| {
        if std::env::var_os("FLIPBOOK_SIMD").is_some_and(|v| v == "portable") {
            return Isa::Portable;
        }
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            return Isa::Avx2;
        }
        Isa::Portable
    })
}
