//! The x86-64 backends: eight lanes in an AVX register ([`A8`]), and the AVX-512 shading
//! register of two sets ([`A16`], the first set in the low half).
//!
//! SAFETY, for every `unsafe` block here that calls an intrinsic: an [`A8`] is made only
//! from an [`Avx2`] token and an [`A16`] only from an [`Avx512`] token (the tuple fields
//! are private to this module), and the tokens only by [`Avx2::detect`] and
//! [`Avx2::avx512`] after `is_x86_feature_detected!` found the instruction sets. So a value
//! on which an intrinsic runs proves that the CPU has that intrinsic's instructions, the
//! only requirement of a `target_feature` function. Loads and stores read and write
//! fixed-size arrays of exactly the register's size.

use std::arch::x86_64::*;
use std::ops::{Add, Div, Mul, Sub};

use super::{F32s, Isa, StoreRun, WithIsa, L, LANES};

/// x86-64 with AVX2: made only after the CPU was found to have it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Avx2(());

/// x86-64 with AVX2 and AVX-512 F, BW, DQ and VL: made only after the CPU was found to
/// have them.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Avx512(());

impl Avx2 {
    /// The token, if the CPU has AVX2.
    #[inline]
    pub(crate) fn detect() -> Option<Avx2> {
        std::arch::is_x86_feature_detected!("avx2").then_some(Avx2(()))
    }

    /// The AVX-512 token, if the CPU also has the AVX-512 subsets the AVX-512 instance is
    /// compiled with (F, BW, DQ, VL).
    #[inline]
    pub(crate) fn avx512(self) -> Option<Avx512> {
        (std::arch::is_x86_feature_detected!("avx512f")
            && std::arch::is_x86_feature_detected!("avx512bw")
            && std::arch::is_x86_feature_detected!("avx512dq")
            && std::arch::is_x86_feature_detected!("avx512vl"))
        .then_some(Avx512(()))
    }
}

impl Isa for Avx2 {
    type F8 = A8;
    type Wide = A8;
    #[inline(always)]
    fn f8(self) -> Avx2 {
        self
    }
    #[inline(always)]
    fn wide(self) -> Avx2 {
        self
    }
    #[inline(always)]
    fn avx2(self) -> Option<Avx2> {
        Some(self)
    }
    #[inline(always)]
    fn call<K: WithIsa>(self, job: K) -> K::Out {
        run_avx2(job, self)
    }
}

impl Isa for Avx512 {
    type F8 = A8;
    type Wide = A16;
    #[inline(always)]
    fn f8(self) -> Avx2 {
        Avx2(())
    }
    #[inline(always)]
    fn wide(self) -> Avx512 {
        self
    }
    #[inline(always)]
    fn avx2(self) -> Option<Avx2> {
        Some(Avx2(()))
    }
    #[inline(always)]
    fn quads(self) -> Option<Avx512> {
        Some(self)
    }
    #[inline(always)]
    fn call<K: WithIsa>(self, job: K) -> K::Out {
        run_avx512(job, self)
    }
}

/// `job` compiled with AVX2: the token says the CPU has it.
#[inline]
pub(super) fn run_avx2<K: WithIsa>(job: K, t: Avx2) -> K::Out {
    // Never inlined: [`Isa::call`] relies on it to keep a job a function of its own.
    #[target_feature(enable = "avx2")]
    #[inline(never)]
    fn run<K: WithIsa>(job: K, t: Avx2) -> K::Out {
        job.run(t)
    }
    // SAFETY: a `target_feature` function needs only the CPU to have the features, and an
    // `Avx2` token exists only where it does (module docs).
    unsafe { run(job, t) }
}

/// `job` compiled with AVX2 and AVX-512: the token says the CPU has them.
#[inline]
pub(super) fn run_avx512<K: WithIsa>(job: K, t: Avx512) -> K::Out {
    #[target_feature(enable = "avx2,avx512f,avx512bw,avx512dq,avx512vl")]
    #[inline(never)]
    fn run<K: WithIsa>(job: K, t: Avx512) -> K::Out {
        job.run(t)
    }
    // SAFETY: as in `run_avx2`, with the `Avx512` token.
    unsafe { run(job, t) }
}

/// Eight `f32` lanes in an AVX register.
#[derive(Debug, Clone, Copy)]
pub(crate) struct A8(__m256);

/// Sixteen `f32` lanes, two sets of eight, in an AVX-512 register.
#[derive(Debug, Clone, Copy)]
pub(crate) struct A16(__m512);

/// The arithmetic operators of a lane type, each one intrinsic.
macro_rules! ops {
    ($t:ident, $add:ident, $sub:ident, $mul:ident, $div:ident) => {
        impl Add for $t {
            type Output = $t;
            #[inline(always)]
            fn add(self, o: $t) -> $t {
                // SAFETY: module docs.
                $t(unsafe { $add(self.0, o.0) })
            }
        }
        impl Sub for $t {
            type Output = $t;
            #[inline(always)]
            fn sub(self, o: $t) -> $t {
                // SAFETY: module docs.
                $t(unsafe { $sub(self.0, o.0) })
            }
        }
        impl Mul for $t {
            type Output = $t;
            #[inline(always)]
            fn mul(self, o: $t) -> $t {
                // SAFETY: module docs.
                $t(unsafe { $mul(self.0, o.0) })
            }
        }
        impl Div for $t {
            type Output = $t;
            #[inline(always)]
            fn div(self, o: $t) -> $t {
                // SAFETY: module docs.
                $t(unsafe { $div(self.0, o.0) })
            }
        }
    };
}

ops!(
    A8,
    _mm256_add_ps,
    _mm256_sub_ps,
    _mm256_mul_ps,
    _mm256_div_ps
);
ops!(
    A16,
    _mm512_add_ps,
    _mm512_sub_ps,
    _mm512_mul_ps,
    _mm512_div_ps
);

impl F32s for A8 {
    type Token = Avx2;
    type Mask = __m256;
    const SETS: usize = 1;

    #[inline(always)]
    fn splat(_: Avx2, x: f32) -> A8 {
        // SAFETY: the token (module docs).
        A8(unsafe { _mm256_set1_ps(x) })
    }
    #[inline(always)]
    fn gather<'a>(_: Avx2, set: impl Fn(usize) -> &'a L) -> A8 {
        // SAFETY: the token; a set is eight `f32`s, what an unaligned 256-bit load reads.
        A8(unsafe { _mm256_loadu_ps(set(0).as_ptr()) })
    }
    #[inline(always)]
    fn iota(_: Avx2) -> A8 {
        // SAFETY: the token (module docs).
        A8(unsafe { _mm256_setr_ps(0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0) })
    }
    #[inline(always)]
    fn scatter(self, mut f: impl FnMut(usize, L)) {
        let mut a = [0.0; LANES];
        // SAFETY: module docs; `a` is eight `f32`s, what an unaligned 256-bit store writes.
        unsafe { _mm256_storeu_ps(a.as_mut_ptr(), self.0) };
        f(0, a);
    }
    #[inline(always)]
    fn sqrt(self) -> A8 {
        // SAFETY: module docs.
        A8(unsafe { _mm256_sqrt_ps(self.0) })
    }
    #[inline(always)]
    fn max(self, o: A8) -> A8 {
        // SAFETY: module docs.
        A8(unsafe { _mm256_max_ps(self.0, o.0) })
    }
    #[inline(always)]
    fn min(self, o: A8) -> A8 {
        // SAFETY: module docs.
        A8(unsafe { _mm256_min_ps(self.0, o.0) })
    }
    #[inline(always)]
    fn recip_or_zero(self) -> A8 {
        // SAFETY: module docs.
        unsafe {
            let inv = _mm256_div_ps(_mm256_set1_ps(1.0), self.0);
            // `bits − 1 < 0x7f7f_ffff` unsigned, as a signed compare after flipping the top
            // bit of both sides.
            let top = _mm256_set1_epi32(i32::MIN);
            let b = _mm256_xor_si256(
                _mm256_sub_epi32(_mm256_castps_si256(inv), _mm256_set1_epi32(1)),
                top,
            );
            let limit = _mm256_xor_si256(_mm256_set1_epi32(0x7f7f_ffff), top);
            let keep = _mm256_cmpgt_epi32(limit, b);
            A8(_mm256_and_ps(inv, _mm256_castsi256_ps(keep)))
        }
    }
    #[inline(always)]
    fn gt(self, o: A8) -> __m256 {
        // SAFETY: module docs.
        unsafe { _mm256_cmp_ps::<_CMP_GT_OQ>(self.0, o.0) }
    }
    #[inline(always)]
    fn ne(self, o: A8) -> __m256 {
        // SAFETY: module docs.
        unsafe { _mm256_cmp_ps::<_CMP_NEQ_OQ>(self.0, o.0) }
    }
    #[inline(always)]
    fn bits_eq(self, x: f32) -> u32 {
        // SAFETY: module docs.
        unsafe {
            let eq = _mm256_cmpeq_epi32(
                _mm256_castps_si256(self.0),
                _mm256_set1_epi32(x.to_bits() as i32),
            );
            _mm256_movemask_ps(_mm256_castsi256_ps(eq)) as u32
        }
    }
    #[inline(always)]
    fn select(m: __m256, a: A8, b: A8) -> A8 {
        // SAFETY: module docs.
        A8(unsafe { _mm256_blendv_ps(b.0, a.0, m) })
    }
    #[inline(always)]
    fn keep(self, m: __m256) -> A8 {
        // SAFETY: module docs.
        A8(unsafe { _mm256_and_ps(self.0, m) })
    }
    #[inline(always)]
    fn any(m: __m256) -> bool {
        // SAFETY: module docs.
        unsafe { _mm256_movemask_ps(m) != 0 }
    }
}

impl StoreRun for A8 {
    /// Three 256-bit stores: the eight lanes of each channel permuted into their places in
    /// the interleaved `r g b` sequence and blended (the compiler, given the loop, moved the
    /// 24 values one or two at a time).
    #[inline(always)]
    fn store_rgb(_: Avx2, c: &[L; 3], out: &mut [[f32; 3]; LANES]) {
        // SAFETY: the token; `c` is three arrays of eight `f32`s and `out` 24 contiguous
        // `f32`s: what the unaligned loads and stores read and write.
        unsafe {
            let (r, g, b) = (
                _mm256_loadu_ps(c[0].as_ptr()),
                _mm256_loadu_ps(c[1].as_ptr()),
                _mm256_loadu_ps(c[2].as_ptr()),
            );
            let idx =
                |a: [i32; 8]| _mm256_setr_epi32(a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7]);
            let perm = |v: __m256, a: [i32; 8]| _mm256_permutevar8x32_ps(v, idx(a));
            // Output k holds floats 8k..8k+8 of r0 g0 b0 r1 g1 b1 …; lane j of it is channel
            // (8k + j) mod 3 of pixel ⌊(8k + j)/3⌋. Blend masks select g (0x92, 0x24, 0x49)
            // and b (0x24, 0x49, 0x92) lanes.
            let o0 = _mm256_blend_ps::<0x24>(
                _mm256_blend_ps::<0x92>(
                    perm(r, [0, 0, 0, 1, 0, 0, 2, 0]),
                    perm(g, [0, 0, 0, 0, 1, 0, 0, 2]),
                ),
                perm(b, [0, 0, 0, 0, 0, 1, 0, 0]),
            );
            let o1 = _mm256_blend_ps::<0x49>(
                _mm256_blend_ps::<0x24>(
                    perm(r, [0, 3, 0, 0, 4, 0, 0, 5]),
                    perm(g, [0, 0, 3, 0, 0, 4, 0, 0]),
                ),
                perm(b, [2, 0, 0, 3, 0, 0, 4, 0]),
            );
            let o2 = _mm256_blend_ps::<0x92>(
                _mm256_blend_ps::<0x49>(
                    perm(r, [0, 0, 6, 0, 0, 7, 0, 0]),
                    perm(g, [5, 0, 0, 6, 0, 0, 7, 0]),
                ),
                perm(b, [0, 5, 0, 0, 6, 0, 0, 7]),
            );
            let p = out.as_mut_ptr().cast::<f32>();
            _mm256_storeu_ps(p, o0);
            _mm256_storeu_ps(p.add(8), o1);
            _mm256_storeu_ps(p.add(16), o2);
        }
    }
}

impl F32s for A16 {
    type Token = Avx512;
    type Mask = __mmask16;
    const SETS: usize = 2;

    #[inline(always)]
    fn splat(_: Avx512, x: f32) -> A16 {
        // SAFETY: the token (module docs).
        A16(unsafe { _mm512_set1_ps(x) })
    }
    #[inline(always)]
    fn gather<'a>(_: Avx512, set: impl Fn(usize) -> &'a L) -> A16 {
        // SAFETY: the token; each set is eight `f32`s, what an unaligned 256-bit load reads.
        A16(unsafe {
            _mm512_insertf32x8::<1>(
                _mm512_castps256_ps512(_mm256_loadu_ps(set(0).as_ptr())),
                _mm256_loadu_ps(set(1).as_ptr()),
            )
        })
    }
    #[inline(always)]
    fn iota(_: Avx512) -> A16 {
        const J: [f32; 16] = [
            0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0,
        ];
        let j = J;
        // SAFETY: the token; `j` is sixteen `f32`s, what an unaligned 512-bit load reads.
        A16(unsafe { _mm512_loadu_ps(j.as_ptr()) })
    }
    #[inline(always)]
    fn scatter(self, mut f: impl FnMut(usize, L)) {
        let mut a = [[0.0; LANES]; 2];
        // SAFETY: module docs; `a` is sixteen `f32`s, what an unaligned 512-bit store writes.
        unsafe { _mm512_storeu_ps(a.as_mut_ptr().cast(), self.0) };
        f(0, a[0]);
        f(1, a[1]);
    }
    #[inline(always)]
    fn sqrt(self) -> A16 {
        // SAFETY: module docs.
        A16(unsafe { _mm512_sqrt_ps(self.0) })
    }
    #[inline(always)]
    fn max(self, o: A16) -> A16 {
        // SAFETY: module docs.
        A16(unsafe { _mm512_max_ps(self.0, o.0) })
    }
    #[inline(always)]
    fn min(self, o: A16) -> A16 {
        // SAFETY: module docs.
        A16(unsafe { _mm512_min_ps(self.0, o.0) })
    }
    #[inline(always)]
    fn recip_or_zero(self) -> A16 {
        // SAFETY: module docs.
        unsafe {
            let inv = _mm512_div_ps(_mm512_set1_ps(1.0), self.0);
            let bits = _mm512_sub_epi32(_mm512_castps_si512(inv), _mm512_set1_epi32(1));
            let keep = _mm512_cmplt_epu32_mask(bits, _mm512_set1_epi32(0x7f7f_ffff));
            A16(_mm512_maskz_mov_ps(keep, inv))
        }
    }
    #[inline(always)]
    fn gt(self, o: A16) -> __mmask16 {
        // SAFETY: module docs.
        unsafe { _mm512_cmp_ps_mask::<_CMP_GT_OQ>(self.0, o.0) }
    }
    #[inline(always)]
    fn ne(self, o: A16) -> __mmask16 {
        // SAFETY: module docs.
        unsafe { _mm512_cmp_ps_mask::<_CMP_NEQ_OQ>(self.0, o.0) }
    }
    #[inline(always)]
    fn bits_eq(self, x: f32) -> u32 {
        // SAFETY: module docs.
        let m = unsafe {
            _mm512_cmpeq_epi32_mask(
                _mm512_castps_si512(self.0),
                _mm512_set1_epi32(x.to_bits() as i32),
            )
        };
        u32::from(m)
    }
    #[inline(always)]
    fn select(m: __mmask16, a: A16, b: A16) -> A16 {
        // SAFETY: module docs.
        A16(unsafe { _mm512_mask_blend_ps(m, b.0, a.0) })
    }
    #[inline(always)]
    fn keep(self, m: __mmask16) -> A16 {
        // SAFETY: module docs.
        A16(unsafe { _mm512_maskz_mov_ps(m, self.0) })
    }
    #[inline(always)]
    fn any(m: __mmask16) -> bool {
        m != 0
    }
}
/// The coverage and depth test of four pixels at a time at four samples a pixel, in 512-bit registers:
/// `dst` and `idst` are a row's pixels from the coverage `w` on (a multiple of four),
/// `zcol` their column depth terms. Lane `4g + k` is sample `k` of pixel `g`: the edge
/// functions there are `e + g·sx` (wrapping, as stepping by one pixel `g` times gives), the
/// depth `(zcol[g] + zr) + sz[k]`, in that order, and the merges are [`Block::pixels`]'s:
/// the same values and bits, sixteen lanes an instruction. `edges`: the edge functions at
/// the first pixel's samples and their steps by one pixel, or `None` for a block inside
/// every edge.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn depth_quads(
    _: Avx512,
    edges: Option<([[i32; 4]; 3], [i32; 3])>,
    dst: &mut [[f32; 4]],
    idst: &mut [[u32; 4]],
    zcol: &[f32],
    zr: f32,
    sz: &[f32; 4],
    id: u32,
) {
    assert!(dst.len().is_multiple_of(4) && idst.len() == dst.len() && zcol.len() == dst.len());
    // SAFETY: the token (module docs); the loads and stores below read and write the
    // arrays named beside them.
    unsafe {
        let pixel = _mm512_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3);
        let sample = _mm512_setr_epi32(0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3);
        let from4 = |v: [i32; 4]| {
            _mm512_permutexvar_epi32(
                sample,
                _mm512_castsi128_si512(_mm_setr_epi32(v[0], v[1], v[2], v[3])),
            )
        };
        let szv = _mm512_castsi512_ps(from4(sz.map(|z| z.to_bits() as i32)));
        let zrv = _mm_set1_ps(zr);
        let idv = _mm512_set1_epi32(id as i32);
        // The edge functions at the quad's sixteen samples, and their step by four pixels.
        let (mut e, step, edges) = match edges {
            None => (
                [_mm512_setzero_si512(); 3],
                [_mm512_setzero_si512(); 3],
                false,
            ),
            Some((e, sx)) => {
                // Written out, not `array::from_fn`: see `super::each3`.
                let at = |i: usize| {
                    _mm512_add_epi32(
                        from4(e[i]),
                        _mm512_mullo_epi32(pixel, _mm512_set1_epi32(sx[i])),
                    )
                };
                let step = |i: usize| _mm512_set1_epi32(sx[i].wrapping_mul(4));
                ([at(0), at(1), at(2)], [step(0), step(1), step(2)], true)
            }
        };
        let (d4, _) = dst.as_chunks_mut::<4>();
        let (i4, _) = idst.as_chunks_mut::<4>();
        let (z4, _) = zcol.as_chunks::<4>();
        for ((d, i), z) in d4.iter_mut().zip(i4).zip(z4) {
            let (dp, ip) = (d.as_mut_ptr().cast::<f32>(), i.as_mut_ptr().cast::<i32>());
            // `d` and `i` are four pixels of four samples, sixteen `f32`s and `u32`s, and `z`
            // four `f32`s: what the unaligned loads and stores read and write.
            {
                let zq = _mm_add_ps(_mm_loadu_ps(z.as_ptr()), zrv);
                let depth = _mm512_add_ps(
                    _mm512_permutexvar_ps(pixel, _mm512_castps128_ps512(zq)),
                    szv,
                );
                let cover = if edges {
                    // Inside where the sign bits of all three are clear.
                    !_mm512_movepi32_mask(_mm512_or_si512(_mm512_or_si512(e[0], e[1]), e[2]))
                } else {
                    u16::MAX
                };
                let od = _mm512_loadu_ps(dp);
                let win = _mm512_mask_cmp_ps_mask::<_CMP_GT_OQ>(cover, depth, od);
                _mm512_storeu_ps(dp, _mm512_mask_blend_ps(win, od, depth));
                let oi = _mm512_loadu_si512(ip.cast());
                _mm512_storeu_si512(ip.cast(), _mm512_mask_blend_epi32(win, oi, idv));
            }
            for j in 0..3 {
                e[j] = _mm512_add_epi32(e[j], step[j]);
            }
        }
    }
}
