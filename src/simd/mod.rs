//! SIMD: the instruction sets the tile loop runs with, their lane types, and the one place
//! that picks one.
//!
//! # Design
//!
//! ```text
//! Isa            a zero-sized token: Portable, Avx2, Avx512 (x86-64)
//!   ├─ F8        eight f32 lanes (a run of pixels, a shading set)
//!   └─ Wide      the shading register: eight lanes, or sixteen (two sets) with AVX-512
//! F32s           the lane arithmetic the kernels need, the same IEEE operation in every
//!                backend: [f32; 8] loops (portable.rs), or AVX / AVX-512 registers (x86.rs)
//! dispatch       picks the widest instruction set the CPU has, once per process, and runs a
//!                `WithIsa` job compiled for it (`#[target_feature]`, inlined whole)
//! ```
//!
//! The kernels (shading, normalisation, powers, perspective weights, interpolation, the run
//! store) are written once, generic over an [`Isa`], and read like scalar code; only this
//! module names an intrinsic. As tiny-skia's `wide`, each lane operation is one instruction
//! of the backend, and the portable backend computes exactly what that instruction computes
//! (`max(a, b)` is `a > b ? a : b`, so its second operand where either is NaN, as x86's
//! `maxps`). No fused multiply-add is enabled and Rust never contracts `a · b + c`, so a
//! kernel does the same IEEE operations in every backend and the frames are the same bytes
//! (a test renders with each and compares).
//!
//! ISA-specific shapes are properties of the lane type, not of the algorithms: the AVX-512
//! shading register holds two sets of eight lanes ([`F32s::SETS`]), so the tile loop shades
//! [`Isa::GROUP`] sets side by side, four instead of two.
//!
//! # Safety
//!
//! Every `unsafe` of the crate is in this module. An intrinsic needs only the CPU to have
//! its instruction set. A value of an x86 lane type can be made only from its token
//! ([`F32s::splat`], [`F32s::gather`] take one), and a token only by [`dispatch`] after
//! `is_x86_feature_detected!` found the instruction set, so wherever an x86 lane value
//! exists the CPU has its instructions. Loads and stores take fixed-size arrays.
//!
//! `FLIPBOOK_SIMD=portable` in the environment forces the portable backend, and
//! `FLIPBOOK_SIMD=avx2` AVX2 on an AVX-512 CPU (read once per process), for comparing the
//! backends and for measuring what they gain.

#![allow(unsafe_code)]

use std::ops::{Add, Div, Mul, Sub};
use std::sync::OnceLock;

mod portable;
#[cfg(target_arch = "x86_64")]
mod texture_avx2;
#[cfg(target_arch = "x86_64")]
mod x86;

pub(crate) use portable::Portable;
#[cfg(test)]
use portable::P8;
#[cfg(target_arch = "x86_64")]
pub(crate) use x86::{depth_quads, Avx2, Avx512};

/// The token of [`depth_quads`]: AVX-512, which only x86-64 has.
#[cfg(target_arch = "x86_64")]
pub(crate) type Quads = Avx512;
/// The token of [`depth_quads`]: none on this architecture.
#[cfg(not(target_arch = "x86_64"))]
#[derive(Debug, Clone, Copy)]
pub(crate) enum Quads {}

/// [`depth_quads`] where it cannot run: never called (no token exists).
#[cfg(not(target_arch = "x86_64"))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn depth_quads(
    t: Quads,
    _: Option<([[i32; 4]; 3], [i32; 3])>,
    _: &mut [[f32; 4]],
    _: &mut [[u32; 4]],
    _: &[f32],
    _: f32,
    _: &[f32; 4],
    _: u32,
) {
    match t {}
}

/// Lanes of a set: a run of pixels, a set of shading points.
pub(crate) const LANES: usize = 8;

/// One `f32` per lane of a set.
pub(crate) type L = [f32; LANES];

/// `f32` lanes: one or two sets of [`LANES`], and the operations the kernels use, each the
/// same IEEE operation lane by lane in every backend.
pub(crate) trait F32s:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self>
{
    /// What making a value takes: the instruction set's token.
    type Token: Copy;
    /// A lane test's result.
    type Mask: Copy;
    /// Sets of [`LANES`] lanes a value holds (1 or 2).
    const SETS: usize;

    /// `x` in every lane.
    fn splat(t: Self::Token, x: f32) -> Self;
    /// The lanes of sets `set(0)`, …, `set(SETS − 1)`, in that order.
    fn gather<'a>(t: Self::Token, set: impl Fn(usize) -> &'a L) -> Self;
    /// `[0, 1, …, 7]` in each set.
    fn iota(t: Self::Token) -> Self;
    /// The lanes, a set at a time: `f(k, lanes of set k)`.
    fn scatter(self, f: impl FnMut(usize, L));
    /// `√x` per lane.
    fn sqrt(self) -> Self;
    /// `self > o ? self : o` per lane: `o` where either is NaN.
    fn max(self, o: Self) -> Self;
    /// `self < o ? self : o` per lane: `o` where either is NaN.
    fn min(self, o: Self) -> Self;
    /// `r = 1/x` where `r` is finite and positive, else 0 (for `x ≥ 0`: 0 where `x` is 0,
    /// +∞ or NaN). An integer test of `r`'s bits: `bits(r) − 1 < 0x7f7f_ffff` unsigned.
    fn recip_or_zero(self) -> Self;
    /// `self > o` per lane (false where either is NaN).
    fn gt(self, o: Self) -> Self::Mask;
    /// `self ≠ o` per lane (ordered: false where either is NaN).
    fn ne(self, o: Self) -> Self::Mask;
    /// Bit `i`: lane `i` (set `k` at bits `8k…`) has the bits of `x`.
    fn bits_eq(self, x: f32) -> u32;
    /// `a` where `m`, else `b`.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// `self` where `m`, else +0.
    fn keep(self, m: Self::Mask) -> Self;
    /// Whether `m` holds in any lane.
    fn any(m: Self::Mask) -> bool;
}

/// A run's three channels of eight lanes written into eight interleaved `[r, g, b]`
/// pixels: the run store.
pub(crate) trait StoreRun: F32s {
    /// `out[j] = [c[0][j], c[1][j], c[2][j]]`.
    fn store_rgb(t: Self::Token, c: &[L; 3], out: &mut [[f32; 3]; LANES]);
}

/// An instruction set the tile loop can run with: a zero-sized token of it.
pub(crate) trait Isa: Copy + Send + Sync + 'static {
    /// Eight lanes.
    type F8: StoreRun;
    /// The shading register: eight lanes, or two sets of eight.
    type Wide: F32s;
    /// The eight-lane type's token.
    fn f8(self) -> <Self::F8 as F32s>::Token;
    /// The shading register's token.
    fn wide(self) -> <Self::Wide as F32s>::Token;
    /// The AVX2 token, where this is AVX2 or AVX-512 (`None` for the portable backend):
    /// what the texture sampler's eight-lane AVX2 kernel takes.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    fn avx2(self) -> Option<Avx2> {
        None
    }
    /// The token of [`depth_quads`], where this is AVX-512 (`None` elsewhere).
    #[inline(always)]
    fn quads(self) -> Option<Quads> {
        None
    }
    /// Sets of [`LANES`] the tile loop shades side by side: two shading registers.
    const GROUP: usize = 2 * <Self::Wide as F32s>::SETS;
    /// `job.run(self)` as a function of its own, never inlined. The tile loop hands it the
    /// work that does not depend on the sample count (shading a batch, shading waiting
    /// runs), so that one compiled copy of the shading kernel serves every sample count's
    /// instance of the loop instead of one copy inlined into each: a call per batch of
    /// 8 to 32 shading points, and a fraction of the code to compile.
    fn call<K: WithIsa>(self, job: K) -> K::Out;
}

/// A job that runs with an instruction set, generic over it: [`dispatch`] compiles
/// [`WithIsa::run`] for each (so `run` is `#[inline(always)]`, and so is what it calls in
/// the hot path).
pub(crate) trait WithIsa {
    /// The job's result.
    type Out;
    /// Runs the job with `isa`.
    fn run<I: Isa>(self, isa: I) -> Self::Out;
}

/// The instruction set [`dispatch`] runs with, as found once per process.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Chosen {
    /// The baseline (SSE2 on x86-64).
    Portable,
    /// x86-64 with AVX2.
    #[cfg(target_arch = "x86_64")]
    Avx2(Avx2),
    /// x86-64 with AVX2 and AVX-512 (F, BW, DQ, VL).
    #[cfg(target_arch = "x86_64")]
    Avx512(Avx512),
}

/// The instruction set [`dispatch`] runs with: the widest the CPU has, unless
/// `FLIPBOOK_SIMD` is `portable` (the baseline) or `avx2` (AVX2 even on an AVX-512 CPU);
/// `avx512` (or anything else) asks for the widest, as unset does.
pub(crate) fn chosen() -> Chosen {
    static CHOSEN: OnceLock<Chosen> = OnceLock::new();
    *CHOSEN.get_or_init(|| {
        let forced = std::env::var_os("FLIPBOOK_SIMD");
        let forced = forced.as_ref().and_then(|v| v.to_str());
        if forced == Some("portable") {
            return Chosen::Portable;
        }
        #[cfg(target_arch = "x86_64")]
        if let Some(avx2) = Avx2::detect() {
            if forced != Some("avx2") {
                if let Some(avx512) = avx2.avx512() {
                    return Chosen::Avx512(avx512);
                }
            }
            return Chosen::Avx2(avx2);
        }
        Chosen::Portable
    })
}

/// Runs `job` with the instruction set [`chosen`] for this process.
#[inline]
pub(crate) fn dispatch<K: WithIsa>(job: K) -> K::Out {
    match chosen() {
        #[cfg(target_arch = "x86_64")]
        Chosen::Avx512(t) => x86::run_avx512(job, t),
        #[cfg(target_arch = "x86_64")]
        Chosen::Avx2(t) => x86::run_avx2(job, t),
        Chosen::Portable => job.run(Portable),
    }
}

/// Runs `job` with the backend named `name` (`portable`, `avx2`, `avx512`) if the CPU has
/// it: how the tests compare every backend the CPU has, whatever [`chosen`] is.
#[cfg(test)]
pub(crate) fn dispatch_named<K: WithIsa>(name: &str, job: K) -> Option<K::Out> {
    match name {
        "portable" => Some(job.run(Portable)),
        #[cfg(target_arch = "x86_64")]
        "avx2" => Avx2::detect().map(|t| x86::run_avx2(job, t)),
        #[cfg(target_arch = "x86_64")]
        "avx512" => Avx2::detect()
            .and_then(Avx2::avx512)
            .map(|t| x86::run_avx512(job, t)),
        _ => None,
    }
}

/// The backends' names, the portable one first.
#[cfg(test)]
pub(crate) const BACKENDS: [&str; 3] = ["portable", "avx2", "avx512"];

/// `job` run with every backend the CPU has, by name, the portable one first. A backend
/// the CPU lacks is reported on the test's stderr (written past libtest's capture, so it
/// shows in `cargo test`'s output) and, under `CI=true`, a summary line lists what ran and
/// what was skipped, once per test however many cases it runs.
#[cfg(test)]
pub(crate) fn each_backend<K: WithIsa + Clone>(test: &str, job: K) -> Vec<(&'static str, K::Out)> {
    use std::io::Write;
    let (mut ran, mut skipped) = (Vec::new(), Vec::new());
    for name in BACKENDS {
        match dispatch_named(name, job.clone()) {
            Some(out) => ran.push((name, out)),
            None => skipped.push(name),
        }
    }
    // Said once per test, however many cases a property test runs.
    static SAID: std::sync::Mutex<Vec<String>> = std::sync::Mutex::new(Vec::new());
    let mut said = SAID
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    if said.iter().any(|t| t == test) {
        return ran;
    }
    said.push(test.to_string());
    let mut err = std::io::stderr().lock();
    for name in &skipped {
        let _ = writeln!(err, "{test}: SKIPPED backend {name}: this CPU lacks it");
    }
    if std::env::var_os("CI").is_some_and(|v| v == "true") {
        let names: Vec<_> = ran.iter().map(|r| r.0).collect();
        let _ = writeln!(
            err,
            "{test}: backends tested: {}; skipped: {}",
            names.join(" "),
            if skipped.is_empty() {
                "none".to_string()
            } else {
                skipped.join(" ")
            }
        );
    }
    ran
}

/// `x^n` by squaring: `n`'s bits from the lowest, `acc *= base` where set, `base *= base`
/// each step (`x⁰ = 1`). Every value of `xs` is raised side by side (their chains of
/// multiplications overlap), each with the multiplications a scalar loop would do, so the
/// same bits.
#[inline(always)]
pub(crate) fn pow_by_squaring<T: Mul<Output = T> + Copy, const R: usize>(
    xs: [T; R],
    one: T,
    n: u32,
) -> [T; R] {
    let (mut n, mut base, mut acc) = (n, xs, [one; R]);
    while n > 0 {
        if n & 1 == 1 {
            for r in 0..R {
                acc[r] = acc[r] * base[r];
            }
        }
        for b in base.iter_mut() {
            *b = *b * *b;
        }
        n >>= 1;
    }
    acc
}

/// The whole exponent of `e`, when `e` is one in 0..=1024 (then `x^e` is computed by
/// squaring).
#[inline(always)]
#[must_use]
pub(crate) fn whole_exponent(e: f32) -> Option<u32> {
    ((0.0..=1024.0).contains(&e) && (e as u32) as f32 == e).then_some(e as u32)
}

/// `x^e` for `x ≥ 0`: by squaring when `e` is a whole number up to 1024 (the common
/// case, 32, is five multiplications instead of a `powf` call), else `powf`.
#[inline]
#[must_use]
pub(crate) fn pow(x: f32, e: f32) -> f32 {
    match whole_exponent(e) {
        Some(n) => pow_by_squaring([x], 1.0, n)[0],
        None => x.powf(e),
    }
}

/// `(a₀·b₀ + a₁·b₁) + a₂·b₂` per lane.
#[inline(always)]
pub(crate) fn dot<V: F32s>(a: &[V; 3], b: &[V; 3]) -> V {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `v / |v|` per lane, 0 where the length is 0 or not finite; `|v| = √((x² + y²) + z²)`.
#[inline(always)]
pub(crate) fn normalize<V: F32s>(v: [V; 3]) -> [V; 3] {
    let r = dot(&v, &v).sqrt().recip_or_zero();
    each3(|c| v[c] * r)
}

/// `[f(0), f(1), f(2)]`, written out: what the kernels use instead of `array::map` and
/// `array::from_fn` on lane values. Those run their closure through core's `try_map`, which
/// LLVM may leave as calls; a lane operation called from such a function is compiled without
/// the instruction set's target features, so each of its intrinsics becomes a call (measured:
/// AVX-512 frames twice as slow as with this).
#[inline(always)]
pub(crate) fn each3<T>(mut f: impl FnMut(usize) -> T) -> [T; 3] {
    [f(0), f(1), f(2)]
}

#[cfg(test)]
mod tests;
