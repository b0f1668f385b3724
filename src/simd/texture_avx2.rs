//! [`Texture::filter_lanes`] of eight lanes in AVX2 registers, for a texture that keeps its
//! texels decoded: the portable lane sampler's IEEE operations, in its order, one lane a
//! register element, so the same bits (a test compares them for every sampler).
//!
//! Where the portable sampler blends each lane's texels with the four channels side by side,
//! this one loads each footprint corner's texel of every lane whole (from all the levels'
//! texels stored one after the other, so one base serves lanes of different levels),
//! transposes them to one register a channel, and blends channel by channel, a footprint row
//! as soon as its two corners are loaded. When every lane's footprint has the same shape (the
//! usual case: no lane wraps differently), each lane's index is taken out of its register
//! once and its four texels are read at offsets shared by all lanes. (AVX2 gathers,
//! one a corner and channel, ran fewer instructions but took longer on Zen 3.) A nearest
//! footprint is its first texel four times with weights 0, which blends to that texel
//! exactly (texels are finite and not −0: `t + (t − t)·0 = t`). Lanes whose two levels are
//! one keep the first level's value, as the portable sampler does.

// Lane loops index several arrays by one lane number, as in the portable sampler.
#![allow(clippy::needless_range_loop)]

use std::arch::x86_64::*;

use super::Avx2;
use crate::texture::{floor_index_bits, Filter, Sampler, Texture, Wrap, LOG2_SERIES};

/// Eight `f32` lanes.
type F = __m256;
/// Eight `i32` lanes (or masks: all ones where true).
type I = __m256i;

impl Texture {
    /// [`Texture::filter_lanes`] of eight lanes with AVX2 (the same bits), or `false`,
    /// having written nothing, where the texture does not keep its texels decoded.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn filter8<const C: usize>(
        &self,
        _: Avx2,
        s: &Sampler,
        u: &[f32; 8],
        v: &[f32; 8],
        lambda: &[f32; 8],
        count: usize,
        out: &mut [[f32; 8]; C],
    ) -> bool {
        // SAFETY: a `target_feature` function needs only the CPU to have the feature, and
        // an `Avx2` token exists only where it does (module docs of `simd`).
        unsafe { self.filter8_avx2(s, u, v, lambda, count, out) }
    }

    /// The level of detail of eight lanes' derivatives with AVX2 (the bits of the portable
    /// `lod_lanes`).
    #[inline]
    pub(crate) fn lod8(&self, _: Avx2, d: [&[f32; 8]; 4], count: usize) -> [f32; 8] {
        // SAFETY: as in `filter8`.
        unsafe { self.lod8_avx2(d, count) }
    }

    /// [`Texture::filter_lanes`] of eight lanes (the same bits), or `false`, having written
    /// nothing, when the texture does not keep its texels decoded (or a texel index were
    /// out of range, which the wrapping rules out: the portable sampler's bounds checks
    /// then say where).
    #[target_feature(enable = "avx2")]
    #[inline]
    fn filter8_avx2<const C: usize>(
        &self,
        s: &Sampler,
        u: &[f32; 8],
        v: &[f32; 8],
        lambda: &[f32; 8],
        count: usize,
        out: &mut [[f32; 8]; C],
    ) -> bool {
        let Some((texels, tables)) = self.decoded_levels() else {
            return false;
        };
        let count = count.min(8);
        if count == 0 {
            return true;
        }
        // SAFETY (every block below): the arrays loaded and stored are eight `f32` or
        // `i32`, what unaligned 256-bit loads and stores read and write; the texel loads
        // are justified where they are.
        let ld = |a: &[f32; 8]| unsafe { _mm256_loadu_ps(a.as_ptr()) };
        let ldi = |a: &[i32]| {
            let a: &[i32; 8] = a.try_into().unwrap();
            unsafe { _mm256_loadu_si256(a.as_ptr().cast()) }
        };
        let set = _mm256_set1_ps;
        let seti = _mm256_set1_epi32;
        let active = active(count);
        let inactive = _mm256_xor_si256(active, seti(-1));
        let lambda = ld(lambda);

        // `levels_lane`: the filter (a mask, true when linear), the two levels, their mix.
        let (linear, level_a, level_b, mix) = levels(s, lambda, self.levels.len() - 1);
        let differ = _mm256_andnot_si256(_mm256_cmpeq_epi32(level_a, level_b), active);
        let two = _mm256_testz_si256(differ, differ) == 0;

        let (ru, rv) = (reduce(s.wrap_s, ld(u)), reduce(s.wrap_t, ld(v)));
        let total = texels.len() as i32;
        let pow2 = tables.pow2;
        let halves = |t: &[i32; 16]| (ldi(&t[..8]), ldi(&t[8..]));
        let (start, width, height) = (
            halves(&tables.start),
            halves(&tables.width),
            halves(&tables.height),
        );
        let mut value = [[set(0.0); 4]; 2];
        for k in 0..1 + usize::from(two) {
            let level = if k == 0 { level_a } else { level_b };
            let start = lookup16(start.0, start.1, level);
            let w = lookup16(width.0, width.1, level);
            let h = lookup16(height.0, height.1, level);
            // The footprint: first texel index and the one after it per axis (the first
            // again when nearest), its weights, wrapped indices.
            let half = _mm256_and_ps(linear, set(0.5));
            let x = _mm256_sub_ps(_mm256_mul_ps(ru, _mm256_cvtepi32_ps(w)), half);
            let y = _mm256_sub_ps(_mm256_mul_ps(rv, _mm256_cvtepi32_ps(h)), half);
            let ((fx, ix), (fy, iy)) = (floor_index(x), floor_index(y));
            let wa = _mm256_and_ps(linear, _mm256_sub_ps(x, fx));
            let wb = _mm256_and_ps(linear, _mm256_sub_ps(y, fy));
            let step = _mm256_castps_si256(linear);
            // `i − (−1)` where linear, `i − 0` where not.
            let (nx, ny) = (_mm256_sub_epi32(ix, step), _mm256_sub_epi32(iy, step));
            let (i0, i1) = (wrap(s.wrap_s, pow2, ix, w), wrap(s.wrap_s, pow2, nx, w));
            let (j0, j1) = (wrap(s.wrap_t, pow2, iy, h), wrap(s.wrap_t, pow2, ny, h));
            let (r0, r1) = (_mm256_mullo_epi32(j0, w), _mm256_mullo_epi32(j1, w));
            let corner = [
                _mm256_add_epi32(start, _mm256_add_epi32(i0, r0)),
                _mm256_add_epi32(start, _mm256_add_epi32(i1, r0)),
                _mm256_add_epi32(start, _mm256_add_epi32(i0, r1)),
                _mm256_add_epi32(start, _mm256_add_epi32(i1, r1)),
            ];
            // Every lane's texel index is in `0 … total − 1` (as unsigned), or the
            // portable sampler does the work (and its bounds checks).
            let last = seti(total - 1);
            let most = _mm256_max_epu32(
                _mm256_max_epu32(corner[0], corner[1]),
                _mm256_max_epu32(corner[2], corner[3]),
            );
            let within = _mm256_cmpeq_epi32(_mm256_max_epu32(most, last), last);
            if _mm256_testc_si256(within, seti(-1)) == 0 {
                return false;
            }
            // When every lane's footprint has the same shape (the same steps from its
            // first corner to the other three: no lane wraps differently, the common case),
            // each lane's index is taken out of its register once, and its four texels are
            // read at three offsets shared by all lanes. Lanes past `count` take lane 0's
            // footprint (their results are not kept), so that they neither break the shape
            // nor read outside `texels`.
            let (dx, dy) = (
                _mm256_sub_epi32(corner[1], corner[0]),
                _mm256_sub_epi32(corner[2], corner[0]),
            );
            let (dx0, dy0) = (_mm256_cvtsi256_si32(dx), _mm256_cvtsi256_si32(dy));
            let shaped = _mm256_and_si256(
                _mm256_cmpeq_epi32(dx, seti(dx0)),
                _mm256_cmpeq_epi32(dy, seti(dy0)),
            );
            let shared = _mm256_testc_si256(_mm256_or_si256(shaped, inactive), seti(-1)) != 0;
            let mut first = [0i32; 8];
            if shared {
                let lane0 = _mm256_permutevar8x32_epi32(corner[0], _mm256_setzero_si256());
                // SAFETY: `first` is eight `i32`s, what an unaligned 256-bit store writes.
                unsafe {
                    _mm256_storeu_si256(first.as_mut_ptr().cast(), select(active, corner[0], lane0))
                };
            }
            let offset = [0, dx0, dy0, dx0 + dy0];
            // Each row of the footprint (corners 0 and 1, then 2 and 3) blended across,
            // `q₀ + (q₁ − q₀)·a` per channel, as soon as its two corners are loaded (the four
            // corners' channels held at once are more values than the 16 registers, and
            // were spilled).
            let mut rows = [[set(0.0); C]; 2];
            for (r, row) in rows.iter_mut().enumerate() {
                let left = 2 * r;
                // SAFETY: every lane's index was checked to be one of `texels`' just
                // above; with a shared shape, `first[j] + offset[m]` is lane `j`'s corner
                // `m` (lane 0's for lanes past `count`).
                let (l, r) = unsafe {
                    if shared {
                        (
                            channels_at(texels, &first, offset[left]),
                            channels_at(texels, &first, offset[left + 1]),
                        )
                    } else {
                        (
                            channels(texels, corner[left]),
                            channels(texels, corner[left + 1]),
                        )
                    }
                };
                for c in 0..C {
                    row[c] = _mm256_add_ps(l[c], _mm256_mul_ps(_mm256_sub_ps(r[c], l[c]), wa));
                }
            }
            let [top, bottom] = rows;
            for c in 0..C {
                let (top, bottom) = (top[c], bottom[c]);
                value[k][c] = _mm256_add_ps(top, _mm256_mul_ps(_mm256_sub_ps(bottom, top), wb));
            }
        }
        let same = _mm256_castsi256_ps(_mm256_cmpeq_epi32(level_a, level_b));
        let keep = _mm256_castsi256_ps(active);
        for c in 0..C {
            let (a, b) = (value[0][c], value[1][c]);
            let v = if two {
                let mixed = _mm256_add_ps(a, _mm256_mul_ps(_mm256_sub_ps(b, a), mix));
                _mm256_blendv_ps(mixed, a, same)
            } else {
                a
            };
            let o = &mut out[c];
            let v = _mm256_blendv_ps(ld(o), v, keep);
            unsafe { _mm256_storeu_ps(o.as_mut_ptr(), v) };
        }
        true
    }

    /// [`Texture::lod_lanes`] of eight lanes, from their derivatives `[∂u/∂x, ∂v/∂x, ∂u/∂y,
    /// ∂v/∂y]`: `rho2` and [`log2`](crate::texture::log2) with the same IEEE operations in the same
    /// order (so the same bits), lanes past `count` 0.
    #[target_feature(enable = "avx2")]
    #[inline]
    fn lod8_avx2(&self, d: [&[f32; 8]; 4], count: usize) -> [f32; 8] {
        // SAFETY: the arrays loaded and stored are eight `f32`, what unaligned 256-bit
        // loads and stores read and write.
        let ld = |a: &[f32; 8]| unsafe { _mm256_loadu_ps(a.as_ptr()) };
        let set = _mm256_set1_ps;
        let (w, h) = self.size_f32();
        // `rho2`: `f32::max(a, b)`, which returns the other operand where one is NaN (the
        // sums are never −0).
        let (ax, ay) = (
            _mm256_mul_ps(ld(d[0]), set(w)),
            _mm256_mul_ps(ld(d[1]), set(h)),
        );
        let (bx, by) = (
            _mm256_mul_ps(ld(d[2]), set(w)),
            _mm256_mul_ps(ld(d[3]), set(h)),
        );
        let a = _mm256_add_ps(_mm256_mul_ps(ax, ax), _mm256_mul_ps(ay, ay));
        let b = _mm256_add_ps(_mm256_mul_ps(bx, bx), _mm256_mul_ps(by, by));
        let a_nan = _mm256_cmp_ps::<_CMP_UNORD_Q>(a, a);
        let x = _mm256_blendv_ps(_mm256_max_ps(b, a), b, a_nan);
        let l = _mm256_mul_ps(set(0.5), log2(x));
        let mut out = [0.0f32; 8];
        let l = _mm256_and_ps(_mm256_castsi256_ps(active(count)), l);
        unsafe { _mm256_storeu_ps(out.as_mut_ptr(), l) };
        out
    }
}

/// All ones in lanes `0 … count − 1`, zeros past them.
#[target_feature(enable = "avx2")]
#[inline]
fn active(count: usize) -> I {
    let lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    _mm256_cmpgt_epi32(_mm256_set1_epi32(count as i32), lane)
}

/// [`log2`](crate::texture::log2) of every lane, operation by operation.
#[target_feature(enable = "avx2")]
#[inline]
fn log2(x: F) -> F {
    let c = LOG2_SERIES;
    let set = _mm256_set1_ps;
    let seti = _mm256_set1_epi32;
    let tiny = _mm256_cmp_ps::<_CMP_LT_OQ>(x, set(f32::MIN_POSITIVE));
    let y = _mm256_blendv_ps(x, _mm256_mul_ps(x, set(8_388_608.0)), tiny);
    let b = _mm256_castps_si256(y);
    let e = _mm256_sub_epi32(
        _mm256_and_si256(_mm256_srli_epi32::<23>(b), seti(0xff)),
        seti(127),
    );
    let e = _mm256_sub_epi32(e, _mm256_and_si256(_mm256_castps_si256(tiny), seti(23)));
    let frac = _mm256_or_si256(_mm256_and_si256(b, seti(0x007f_ffff)), seti(0x3f80_0000));
    // Fractions are positive as `i32`: the signed compare is the unsigned one.
    let big = _mm256_cmpgt_epi32(frac, seti(0x3fb5_04f3));
    let m = _mm256_castsi256_ps(_mm256_sub_epi32(
        frac,
        _mm256_and_si256(big, seti(0x0080_0000)),
    ));
    // `big` is −1 where true.
    let e = _mm256_cvtepi32_ps(_mm256_sub_epi32(e, big));
    let one = set(1.0);
    let s = _mm256_div_ps(_mm256_sub_ps(m, one), _mm256_add_ps(m, one));
    let z = _mm256_mul_ps(s, s);
    let mut p = _mm256_mul_ps(z, set(c[4]));
    for k in (0..4).rev() {
        p = _mm256_add_ps(set(c[k]), p);
        if k > 0 {
            p = _mm256_mul_ps(z, p);
        }
    }
    let r = _mm256_add_ps(e, _mm256_mul_ps(s, p));
    let inf = set(f32::INFINITY);
    let finite = _mm256_and_ps(
        _mm256_cmp_ps::<_CMP_GE_OQ>(x, _mm256_setzero_ps()),
        _mm256_cmp_ps::<_CMP_LT_OQ>(x, inf),
    );
    let special = _mm256_blendv_ps(set(f32::NAN), inf, _mm256_cmp_ps::<_CMP_EQ_OQ>(x, inf));
    let v = _mm256_blendv_ps(special, r, finite);
    _mm256_blendv_ps(
        v,
        set(f32::NEG_INFINITY),
        _mm256_cmp_ps::<_CMP_EQ_OQ>(x, _mm256_setzero_ps()),
    )
}

/// The four channels of texels `t` (one index a lane) of `texels`, one register a channel
/// ([`channels_at`] with offset 0).
///
/// # Safety
/// Every lane of `t` must be an index of `texels` (and the CPU have AVX2).
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn channels(texels: &[glam::Vec4], t: I) -> [F; 4] {
    let mut k = [0i32; 8];
    // SAFETY: `k` is eight `i32`s, what an unaligned 256-bit store writes.
    unsafe { _mm256_storeu_si256(k.as_mut_ptr().cast(), t) };
    // SAFETY: the caller's promise.
    unsafe { channels_at(texels, &k, 0) }
}

/// The four channels of texels `k[j] + offset` (lane `j`) of `texels`, one register a
/// channel: each lane's texel loaded whole, two lanes a register (lanes `j` and `j + 4`),
/// transposed.
///
/// # Safety
/// Every `k[j] + offset` must be an index of `texels` (and the CPU have AVX2).
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn channels_at(texels: &[glam::Vec4], k: &[i32; 8], offset: i32) -> [F; 4] {
    let base = texels.as_ptr().cast::<f32>();
    let mut y = [_mm256_setzero_ps(); 4];
    for j in 0..4 {
        // SAFETY: `k[j] + offset` and `k[j + 4] + offset` are indices of `texels` (the
        // caller's promise), and a `Vec4` is four `f32`s.
        let (lo, hi) = unsafe {
            (
                _mm_loadu_ps(base.add(4 * (k[j] + offset) as usize)),
                _mm_loadu_ps(base.add(4 * (k[j + 4] + offset) as usize)),
            )
        };
        y[j] = _mm256_insertf128_ps::<1>(_mm256_castps128_ps256(lo), hi);
    }
    let (a, b) = (
        _mm256_unpacklo_ps(y[0], y[1]),
        _mm256_unpackhi_ps(y[0], y[1]),
    );
    let (c, d) = (
        _mm256_unpacklo_ps(y[2], y[3]),
        _mm256_unpackhi_ps(y[2], y[3]),
    );
    [
        _mm256_shuffle_ps::<0x44>(a, c),
        _mm256_shuffle_ps::<0xee>(a, c),
        _mm256_shuffle_ps::<0x44>(b, d),
        _mm256_shuffle_ps::<0xee>(b, d),
    ]
}

/// `x ? a : b` of masks.
#[target_feature(enable = "avx2")]
#[inline]
fn select(x: I, a: I, b: I) -> I {
    _mm256_blendv_epi8(b, a, x)
}

/// Entry `i` (0 … 15) of the table whose entries 0 … 7 are `lo` and 8 … 15 are `hi`.
#[target_feature(enable = "avx2")]
#[inline]
fn lookup16(lo: I, hi: I, i: I) -> I {
    let (a, b) = (
        _mm256_permutevar8x32_epi32(lo, i),
        _mm256_permutevar8x32_epi32(hi, i),
    );
    select(_mm256_cmpgt_epi32(i, _mm256_set1_epi32(7)), b, a)
}

/// `levels_lane` of every lane: the filter (all ones where linear), the levels A and B,
/// and their mix.
#[target_feature(enable = "avx2")]
#[inline]
fn levels(s: &Sampler, lambda: F, q: usize) -> (F, I, I, F) {
    let zero = _mm256_setzero_ps();
    let minify = _mm256_cmp_ps::<_CMP_GT_OQ>(lambda, zero);
    let is_linear =
        |f: Filter| _mm256_castsi256_ps(_mm256_set1_epi32(-i32::from(f == Filter::Linear)));
    let linear = _mm256_blendv_ps(is_linear(s.mag), is_linear(s.min), minify);
    let qi = _mm256_set1_epi32(q as i32);
    let qf = _mm256_set1_ps(q as i32 as f32);
    let (a, b, f) = match s.mip {
        None => (_mm256_setzero_si256(), _mm256_setzero_si256(), zero),
        Some(Filter::Nearest) => {
            // `mip_nearest`: 0 when `λ ≤ ½`, else `min(−⌊−(λ + ½)⌋ − 1, q)`.
            let neg = _mm256_set1_ps(-0.0);
            let t = _mm256_floor_ps(_mm256_xor_ps(
                _mm256_add_ps(lambda, _mm256_set1_ps(0.5)),
                neg,
            ));
            let d = _mm256_sub_ps(_mm256_xor_ps(t, neg), _mm256_set1_ps(1.0));
            // `f32::min(d, q)`: `d` is not NaN where it is used (λ > ½).
            let d = _mm256_cvttps_epi32(_mm256_min_ps(d, qf));
            let low = _mm256_castps_si256(_mm256_cmp_ps::<_CMP_LE_OQ>(lambda, _mm256_set1_ps(0.5)));
            let d = _mm256_andnot_si256(low, d);
            (d, d, zero)
        }
        Some(Filter::Linear) => {
            // `⌊λ⌋` (exactly `f32::floor`); at or past the top, the last level alone; else
            // `⌊λ⌋` and the next, mixed by `λ − ⌊λ⌋` (where minifying, `⌊λ⌋ ≥ 0`).
            let d1 = _mm256_floor_ps(lambda);
            let top = _mm256_cmp_ps::<_CMP_GE_OQ>(d1, qf);
            let topi = _mm256_castps_si256(top);
            let d = _mm256_cvttps_epi32(_mm256_max_ps(d1, zero));
            let a = select(topi, qi, d);
            let b = select(topi, qi, _mm256_add_epi32(d, _mm256_set1_epi32(1)));
            let f = _mm256_andnot_ps(top, _mm256_sub_ps(lambda, d1));
            (a, b, f)
        }
    };
    let mi = _mm256_castps_si256(minify);
    (
        linear,
        _mm256_and_si256(mi, a),
        _mm256_and_si256(mi, b),
        _mm256_and_ps(minify, f),
    )
}

/// `Wrap::reduce_lanes`: the coordinate reduced to one period of the wrap, 0 where that is
/// not finite.
#[target_feature(enable = "avx2")]
#[inline]
fn reduce(w: Wrap, c: F) -> F {
    let r = match w {
        Wrap::Repeat => _mm256_sub_ps(c, _mm256_floor_ps(c)),
        Wrap::MirroredRepeat => _mm256_sub_ps(
            c,
            _mm256_mul_ps(
                _mm256_set1_ps(2.0),
                _mm256_floor_ps(_mm256_mul_ps(c, _mm256_set1_ps(0.5))),
            ),
        ),
        // `f32::clamp(c, −1, 2)`: `−1 > c ? −1 : c`, then `2 < c ? 2 : c` (NaN stays NaN).
        Wrap::ClampToEdge => {
            _mm256_min_ps(_mm256_set1_ps(2.0), _mm256_max_ps(_mm256_set1_ps(-1.0), c))
        }
    };
    let abs = _mm256_andnot_ps(_mm256_set1_ps(-0.0), r);
    let finite = _mm256_cmp_ps::<_CMP_LT_OQ>(abs, _mm256_set1_ps(f32::INFINITY));
    _mm256_and_ps(finite, r)
}

/// `floor_index` of every lane: `(⌊x⌋, ⌊x⌋ as i32)` for `|x| < 2^22`.
#[target_feature(enable = "avx2")]
#[inline]
fn floor_index(x: F) -> (F, I) {
    let (magic, magic_bits) = floor_index_bits();
    let m = _mm256_add_ps(x, _mm256_set1_ps(magic));
    let r = _mm256_sub_ps(m, _mm256_set1_ps(magic));
    let down = _mm256_cmp_ps::<_CMP_GT_OQ>(r, x);
    // `down` is −1 where true.
    let i = _mm256_add_epi32(
        _mm256_sub_epi32(_mm256_castps_si256(m), _mm256_set1_epi32(magic_bits)),
        _mm256_castps_si256(down),
    );
    let f = _mm256_blendv_ps(r, _mm256_sub_ps(r, _mm256_set1_ps(1.0)), down);
    (f, i)
}

/// `Wrap::reduced_lanes`: index `i` (in the range the footprints give: `−1 … n` for
/// REPEAT, `−1 … 2n` for MIRRORED_REPEAT) wrapped on a side of `n` texels; `pow2` when
/// every `n` is a power of two.
#[target_feature(enable = "avx2")]
#[inline]
fn wrap(w: Wrap, pow2: bool, i: I, n: I) -> I {
    let zero = _mm256_setzero_si256();
    let one = _mm256_set1_epi32(1);
    match w {
        // `i mod n` in two's complement: −1 → n − 1, n → 0, the same as below.
        Wrap::Repeat if pow2 => _mm256_and_si256(i, _mm256_sub_epi32(n, one)),
        Wrap::Repeat => {
            // `i < 0 ? i + n : i`, then `i ≥ n ? i − n : i`.
            let i = _mm256_add_epi32(i, _mm256_and_si256(_mm256_cmpgt_epi32(zero, i), n));
            let over = _mm256_cmpgt_epi32(i, _mm256_sub_epi32(n, one));
            _mm256_sub_epi32(i, _mm256_and_si256(over, n))
        }
        Wrap::ClampToEdge => _mm256_min_epi32(_mm256_max_epi32(i, zero), _mm256_sub_epi32(n, one)),
        Wrap::MirroredRepeat => {
            // `i < 0 ? −1 − i : i`, `i ≥ 2n ? i − 2n : i`, `i ≥ n ? 2n − 1 − i : i`.
            let n2 = _mm256_add_epi32(n, n);
            let i = select(
                _mm256_cmpgt_epi32(zero, i),
                _mm256_sub_epi32(_mm256_set1_epi32(-1), i),
                i,
            );
            let over = _mm256_cmpgt_epi32(i, _mm256_sub_epi32(n2, one));
            let i = _mm256_sub_epi32(i, _mm256_and_si256(over, n2));
            let back = _mm256_cmpgt_epi32(i, _mm256_sub_epi32(n, one));
            select(back, _mm256_sub_epi32(_mm256_sub_epi32(n2, one), i), i)
        }
    }
}
