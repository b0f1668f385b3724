//! Resolve: per pixel, shade each distinct visible triangle once (at the pixel centre when
//! it covers every sample, else at the centroid of its samples), average the colours in 0–1
//! weighted by sample share, composite the blended triangles over that, and round to 8 bits
//! (as stored, or sRGB-encoded).
//!
//! # Blending and its limits
//!
//! Triangles of `BLEND` materials do not enter the visibility buffer. After a tile's opaque
//! (and alpha-tested) surfaces are resolved, each blended triangle, in draw-list order, is
//! composited onto the pixels where it covers samples in front of the opaque depth:
//!
//! ```text
//! a = alpha · covered/S,   colour ← (1 − a) · colour + a · shade(surface)
//! ```
//!
//! shaded once per pixel like an opaque triangle. The vertex stage orders blended
//! primitives back to front (by the distance of their centres from the eye), so the result
//! is right for primitives that do not interpenetrate. The limits: blended triangles do not
//! write depth and are not sorted among themselves inside a primitive, so a primitive that
//! folds over itself, or two that intersect, composite in draw order rather than depth
//! order; at an edge inside a pixel the covered share scales alpha (as alpha-to-coverage
//! would), instead of blending per sample.

use super::draw::{DrawList, Viewport};
use super::interpolate::{Corners, TermsCache, RUN, SLOTS};
use super::setup::Setup;
use super::shade::{blinn_phong, shade_lanes, shade_lanes2, shade_lanes4, Batch, Shading};
use super::tile::{covered, BACKGROUND, TILE};
use crate::simd::{Isa, StoreRun, WithIsa, L};
use crate::texture::ENCODE8;

/// `round(255 · c)` for `c` in [0, 1] (NaN as 0): `⌊x⌋` of `x = clamp(c, 0, 1)·255 + ½`,
/// the definition, computed without a float-to-integer conversion so that it vectorises
/// into a few SSE2 instructions.
///
/// `x` lies in [½, 255½]. Adding `2²³` rounds it to the nearest integer `r` (ties to even),
/// exactly, and leaves `r` in the low bits of the sum's mantissa; `⌊x⌋ = r − [r > x]`, and
/// `r − 2²³`, the rounded value as a float, is exact too. `max(0)` first turns NaN into 0,
/// as the saturating conversion did.
#[inline]
fn to8(c: f32) -> u8 {
    // 2^23. Not `clamp` below: that keeps NaN, which the rounding must not see.
    const MAGIC: f32 = 8_388_608.0;
    #[allow(clippy::manual_clamp)]
    let x = c.max(0.0).min(1.0) * 255.0 + 0.5;
    let t = x + MAGIC;
    let r = t.to_bits() & 0x1ff;
    let down = u32::from(t - MAGIC > x);
    (r - down) as u8
}

/// The definition [`to8`] computes: the saturating conversion of `x` above.
#[cfg(test)]
fn to8_reference(c: f32) -> u8 {
    ((c.clamp(0.0, 1.0) * 255.0 + 0.5) as i32).min(255) as u8
}

/// Shades and resolves one tile into `pixels` (RGB8, the band of image rows the tile is in).
/// (Inlined into the band loop, for each instruction set's instance.) Runs are shaded and
/// batches filled [`Isa::GROUP`] sets at a time: four where the shading register holds two
/// sets (AVX-512), else pairs: the same colours, bit for bit.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(super) fn resolve_tile<const S: usize, I: Isa>(
    isa: I,
    draw: &DrawList,
    setups: &[Setup],
    tile: [i32; 4],
    ids: &[u32],
    depth: &[f32],
    blend_bin: &[u32],
    vp: &Viewport,
    sh: &Shading,
    pixels: &mut [u8],
    acc: &mut [[f32; 3]],
    batch: &mut Batch,
) {
    let offsets: [(f32, f32); S] = std::array::from_fn(|k| vp.pattern.offset(k));
    let bg = sh.background.to_array();
    let tw = (tile[2] - tile[0]) as usize;
    // Runs are shaded in groups of `I::GROUP`, four (`shade_lanes4`, two 512-bit registers
    // side by side) or pairs (`shade_lanes2`): the k-th of a group is interpolated into
    // slot k of `corners`, and waits, with its length and first pixel, in `pending`.
    let mut corners = Corners::new();
    let mut pending = [(0usize, 0usize); SLOTS];
    let mut waiting = 0;
    let group = I::GROUP;
    let mut terms = TermsCache::new();
    let full = |local: usize| {
        let samples = &ids[local * S..local * S + S];
        // Branch-free over the samples (an early exit costs more than the compares).
        let mut same = true;
        for &i in &samples[1..] {
            same &= i == samples[0];
        }
        same
    };
    for py in tile[1]..tile[3] {
        let mut px = tile[0];
        while px < tile[2] {
            let local = (py - tile[1]) as usize * TILE + (px - tile[0]) as usize;
            let target = (py - tile[1]) as usize * tw + (px - tile[0]) as usize;
            let samples = &ids[local * S..local * S + S];
            let first = samples[0];
            if full(local) {
                if first == BACKGROUND {
                    acc[target] = bg;
                    px += 1;
                    continue;
                }
                // A run of up to RUN pixels that this triangle covers whole: interpolated
                // side by side, each shaded at its centre.
                let n = run_length::<S>(ids, local, first, (tile[2] - px) as usize);
                let s = &setups[first as usize];
                corners.load(first, s, draw);
                corners.lanes(isa, waiting, s, px, py, n, draw);
                pending[waiting] = (n, target);
                waiting += 1;
                if waiting == group {
                    isa.call(Waiting {
                        corners: &corners,
                        pending: &pending[..group],
                        sh,
                        acc,
                    });
                    waiting = 0;
                }
                px += n as i32;
                continue;
            }
            // Distinct triangles in this pixel: each shaded once at the centroid of its
            // samples (inside the triangle, which is convex), weighted by its share.
            {
                acc[target] = [0.0; 3];
                let mut done = [false; S];
                for k in 0..S {
                    if done[k] {
                        continue;
                    }
                    let id = samples[k];
                    let (mut cx, mut cy, mut count) = (0.0f32, 0.0f32, 0u32);
                    for j in k..S {
                        if samples[j] == id {
                            done[j] = true;
                            cx += offsets[j].0;
                            cy += offsets[j].1;
                            count += 1;
                        }
                    }
                    let w = count as f32 / S as f32;
                    if id == BACKGROUND {
                        for c in 0..3 {
                            acc[target][c] += bg[c] * w;
                        }
                    } else {
                        let n = count as f32;
                        let s = &setups[id as usize];
                        let (x, y) = (px as f32 + cx / n, py as f32 + cy / n);
                        s.queue(id, x, y, draw, &mut terms, batch, target, w);
                        if batch.is_full(group) {
                            isa.call(Flush {
                                batch,
                                sh,
                                acc,
                                draw,
                            });
                        }
                    }
                }
            }
            px += 1;
        }
    }
    isa.call(Waiting {
        corners: &corners,
        pending: &pending[..waiting],
        sh,
        acc,
    });
    isa.call(Flush {
        batch,
        sh,
        acc,
        draw,
    });
    if !blend_bin.is_empty() {
        blend_tile::<S>(draw, setups, tile, depth, blend_bin, vp, sh, acc);
    }
    store_tile(tile, vp, sh.srgb, acc, pixels);
}

// A group of runs fills slots of `corners`.
const _: () = assert!(<crate::simd::Portable as Isa>::GROUP <= SLOTS);
#[cfg(target_arch = "x86_64")]
const _: () = assert!(
    <crate::simd::Avx2 as Isa>::GROUP <= SLOTS && <crate::simd::Avx512 as Isa>::GROUP <= SLOTS
);

/// The runs waiting in `pending` (run k in slot k of `corners`: its length and first pixel),
/// to shade and put into `acc`: a job the tile loop hands to [`Isa::call`], so that the
/// shading kernel is compiled once per instruction set rather than once per tile-loop
/// instance (sample count).
struct Waiting<'a> {
    corners: &'a Corners,
    pending: &'a [(usize, usize)],
    sh: &'a Shading,
    acc: &'a mut [[f32; 3]],
}

impl WithIsa for Waiting<'_> {
    type Out = ();
    #[inline(always)]
    fn run<I: Isa>(self, isa: I) {
        shade_waiting(isa, self.corners, self.pending, self.sh, self.acc);
    }
}

/// A batch of shading points to shade and add into `acc` ([`Batch::flush`]): a job for
/// [`Isa::call`], as [`Waiting`].
struct Flush<'a> {
    batch: &'a mut Batch,
    sh: &'a Shading,
    acc: &'a mut [[f32; 3]],
    draw: &'a DrawList,
}

impl WithIsa for Flush<'_> {
    type Out = ();
    #[inline(always)]
    fn run<I: Isa>(self, isa: I) {
        self.batch.flush(isa, self.sh, self.acc, self.draw);
    }
}

/// Shades the runs waiting in `pending` and puts their colours into `acc`: four side by
/// side where the instruction set groups four ([`shade_lanes4`], AVX-512) and four wait,
/// else in pairs, and a last one alone.
#[inline(always)]
fn shade_waiting<I: Isa>(
    isa: I,
    corners: &Corners,
    pending: &[(usize, usize)],
    sh: &Shading,
    acc: &mut [[f32; 3]],
) {
    if I::GROUP == SLOTS && pending.len() == SLOTS {
        let used = std::array::from_fn(|k| pending[k].0);
        let sets = std::array::from_fn(|k| corners.shaded(k));
        let cols = shade_lanes4(isa, sets, used, sh);
        for (col, &(n, target)) in cols.iter().zip(pending) {
            put_run(isa, col, n, &mut acc[target..]);
        }
        return;
    }
    let mut k = 0;
    while k < pending.len() {
        let ((n, target), shaded) = (pending[k], corners.shaded(k));
        if k + 1 < pending.len() {
            let (n1, target1) = pending[k + 1];
            let [a, b] = shade_lanes2(isa, [shaded, corners.shaded(k + 1)], [n, n1], sh);
            put_run(isa, &a, n, &mut acc[target..]);
            put_run(isa, &b, n1, &mut acc[target1..]);
            k += 2;
        } else {
            put_run(isa, &shade_lanes(isa, shaded, n, sh), n, &mut acc[target..]);
            k += 1;
        }
    }
}

/// The number of pixels from `local` on, at most `max` and [`RUN`], whose samples are all
/// `first` (the first pixel's are): the pixels of a run. Each pixel of the window is tested
/// branch-free (the compiler vectorises the compares), and the run ends at the first that
/// fails.
#[inline(always)]
fn run_length<const S: usize>(ids: &[u32], local: usize, first: u32, max: usize) -> usize {
    let max = max.min(RUN);
    match ids.get(local * S..(local + RUN) * S) {
        Some(window) => {
            let mut same = 0u32;
            for (g, px) in window.chunks_exact(S).enumerate() {
                let mut all = true;
                for &i in px {
                    all &= i == first;
                }
                same |= u32::from(all) << g;
            }
            ((!same).trailing_zeros() as usize).min(max)
        }
        // The tile's last pixels: one at a time.
        None => {
            let mut n = 1;
            while n < max
                && ids[(local + n) * S..(local + n + 1) * S]
                    .iter()
                    .all(|&i| i == first)
            {
                n += 1;
            }
            n
        }
    }
}

/// Writes the colours of a run of `n` pixels (channels by lane) into its pixels, the
/// first `n` of `out`, `[r, g, b]` each; a full run by the instruction set's run store
/// ([`StoreRun`]).
#[inline(always)]
fn put_run<I: Isa>(isa: I, col: &[L; 3], n: usize, out: &mut [[f32; 3]]) {
    if let Some(run) = out.first_chunk_mut::<RUN>().filter(|_| n == RUN) {
        I::F8::store_rgb(isa.f8(), col, run);
        return;
    }
    for (j, o) in out[..n].iter_mut().enumerate() {
        *o = [col[0][j], col[1][j], col[2][j]];
    }
}

/// Rounds a tile's accumulated colours to 8 bits (as stored, or sRGB-encoded when `srgb`)
/// into its band of image rows.
#[inline(always)]
fn store_tile(tile: [i32; 4], vp: &Viewport, srgb: bool, acc: &[[f32; 3]], pixels: &mut [u8]) {
    let tw = (tile[2] - tile[0]) as usize;
    for py in tile[1]..tile[3] {
        // `pixels` is the band of image rows that starts with the tile's first row.
        let row = ((py - tile[1]) as usize * vp.width as usize + tile[0] as usize) * 3;
        let r0 = (py - tile[1]) as usize * tw;
        // Flat channel-by-channel, so that the conversion vectorizes without shuffles.
        let src = acc[r0..r0 + tw].as_flattened();
        let out = pixels[row..row + tw * 3].iter_mut().zip(src);
        if srgb {
            let enc = &*ENCODE8;
            for (out, &c) in out {
                *out = enc.encode(c);
            }
        } else {
            for (out, &c) in out {
                *out = to8(c);
            }
        }
    }
}

/// Rounds one colour to 8 bits as [`store_tile`] does.
pub(super) fn store_pixel(c: [f32; 3], srgb: bool, out: &mut [u8; 3]) {
    for (o, c) in out.iter_mut().zip(c) {
        *o = if srgb { ENCODE8.encode(c) } else { to8(c) };
    }
}

/// Composites the blended triangles of `bin` over the resolved tile `acc` (module docs).
#[allow(clippy::too_many_arguments)]
fn blend_tile<const S: usize>(
    draw: &DrawList,
    setups: &[Setup],
    tile: [i32; 4],
    depth: &[f32],
    bin: &[u32],
    vp: &Viewport,
    sh: &Shading,
    acc: &mut [[f32; 3]],
) {
    let offsets: [(f32, f32); S] = std::array::from_fn(|k| vp.pattern.offset(k));
    let tw = (tile[2] - tile[0]) as usize;
    for &i in bin {
        let s = &setups[i as usize];
        let (x0, y0) = (s.bbox()[0].max(tile[0]), s.bbox()[1].max(tile[1]));
        let (x1, y1) = (s.bbox()[2].min(tile[2]), s.bbox()[3].min(tile[3]));
        for py in y0..y1 {
            for px in x0..x1 {
                let local = (py - tile[1]) as usize * TILE + (px - tile[0]) as usize;
                let mask = covered::<S>(
                    s,
                    &vp.pattern.fixed,
                    px,
                    py,
                    &depth[local * S..local * S + S],
                );
                if mask == 0 {
                    continue;
                }
                let count = mask.count_ones();
                let (x, y) = if count as usize == S {
                    (px as f32 + 0.5, py as f32 + 0.5)
                } else {
                    let (mut cx, mut cy) = (0.0f32, 0.0f32);
                    for k in 0..S {
                        if mask & (1 << k) != 0 {
                            cx += offsets[k].0;
                            cy += offsets[k].1;
                        }
                    }
                    let n = count as f32;
                    (px as f32 + cx / n, py as f32 + cy / n)
                };
                let surface = s.surface(x, y, draw);
                let c = blinn_phong(&surface, sh);
                let a = surface.alpha.clamp(0.0, 1.0) * count as f32 / S as f32;
                let t = &mut acc[(py - tile[1]) as usize * tw + (px - tile[0]) as usize];
                for ch in 0..3 {
                    t[ch] += (c[ch] - t[ch]) * a;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{put_run, to8, to8_reference, RUN};
    use crate::simd::{each_backend, Isa, WithIsa};

    /// A run of `n` pixels stored by [`put_run`].
    #[derive(Clone, Copy)]
    struct Store(usize);

    impl WithIsa for Store {
        type Out = [[f32; 3]; RUN];
        fn run<I: Isa>(self, isa: I) -> Self::Out {
            let col: [[f32; RUN]; 3] =
                std::array::from_fn(|c| std::array::from_fn(|j| (10 * j + c) as f32));
            let mut out = [[-1.0f32; 3]; RUN];
            put_run(isa, &col, self.0, &mut out);
            out
        }
    }

    /// A run's colours land in their pixels, every channel of every lane in its place (24
    /// distinct values), and a partial run's only in its first pixels: with every backend's
    /// run store the CPU has.
    #[test]
    fn store_run_interleaves_channels_by_pixel() {
        for n in [RUN, 5, 1] {
            for (name, out) in each_backend("store_run_interleaves_channels_by_pixel", Store(n)) {
                for (j, px) in out.iter().enumerate() {
                    let want = if j < n {
                        [0, 1, 2].map(|c| (10 * j + c) as f32)
                    } else {
                        [-1.0; 3]
                    };
                    assert_eq!(*px, want, "{name}: run of {n}, pixel {j}");
                }
            }
        }
    }

    /// Every float in [½, 1 + 1/64] (8.5 million bit patterns), every 101st below, every 1009th
    /// negative one, the
    /// rounding boundaries `(k + ½)/255` and their neighbours, and the special values.
    #[test]
    fn to8_is_the_saturating_conversion() {
        let check = |c: f32| assert_eq!(to8(c), to8_reference(c), "c = {c:e} ({:#x})", c.to_bits());
        let hi = (1.0f32 + 1.0 / 64.0).to_bits();
        // Dense where the 255 rounding boundaries are widest apart in bits, strided below.
        for b in (0x3f00_0000..hi).chain((0..0x3f00_0000).step_by(101)) {
            check(f32::from_bits(b));
        }
        for b in (0..hi).step_by(1009) {
            check(-f32::from_bits(b));
        }
        for k in 0..=255 {
            let c = (k as f32 + 0.5) / 255.0;
            for d in -4i32..=4 {
                check(f32::from_bits((c.to_bits() as i32 + d) as u32));
            }
        }
        for c in [
            f32::NAN,
            -f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            0.0,
            -0.0,
            1.0,
            2.0,
        ] {
            check(c);
        }
    }
}
