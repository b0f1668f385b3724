//! Resolve: per pixel, shade each distinct visible triangle once (at the pixel centre when
//! it covers every sample, else at the centroid of its samples), average the colours in 0–1
//! weighted by sample share, and round to 8 bits.

use super::draw::{DrawList, Viewport};
use super::setup::{Corners, Setup, RUN};
use super::shade::{Batch, Shading};
use super::tile::{BACKGROUND, TILE};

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
#[inline(never)]
#[allow(clippy::too_many_arguments)]
pub(super) fn resolve_tile<const S: usize>(
    draw: &DrawList,
    setups: &[Setup],
    tile: [i32; 4],
    ids: &[u32],
    vp: &Viewport,
    sh: &Shading,
    pixels: &mut [u8],
    acc: &mut [[f32; 3]],
    batch: &mut Batch,
) {
    let offsets: [(f32, f32); S] = std::array::from_fn(|k| vp.pattern.offset(k));
    let bg = sh.background.to_array();
    let tw = (tile[2] - tile[0]) as usize;
    let mut corners = Corners::new();
    let full = |local: usize| {
        let samples = &ids[local * S..local * S + S];
        samples.iter().all(|&i| i == samples[0])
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
                let mut n = 1;
                while n < RUN
                    && px + (n as i32) < tile[2]
                    && ids[(local + n) * S] == first
                    && full(local + n)
                {
                    n += 1;
                }
                let s = &setups[first as usize];
                corners.load(first, s, draw);
                corners.surfaces(s, px, py, n, |j, surface| {
                    acc[target + j] = [0.0; 3];
                    batch.push(surface, target + j, 1.0);
                    if batch.is_full() {
                        batch.flush(sh, acc);
                    }
                });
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
                        batch.push(&s.surface(x, y, draw), target, w);
                        if batch.is_full() {
                            batch.flush(sh, acc);
                        }
                    }
                }
            }
            if batch.is_full() {
                batch.flush(sh, acc);
            }
            px += 1;
        }
    }
    batch.flush(sh, acc);
    store_tile(tile, vp, acc, pixels);
}

/// Rounds a tile's accumulated colours to 8 bits into its band of image rows.
#[inline(never)]
fn store_tile(tile: [i32; 4], vp: &Viewport, acc: &[[f32; 3]], pixels: &mut [u8]) {
    let tw = (tile[2] - tile[0]) as usize;
    for py in tile[1]..tile[3] {
        // `pixels` is the band of image rows that starts with the tile's first row.
        let row = ((py - tile[1]) as usize * vp.width as usize + tile[0] as usize) * 3;
        let r0 = (py - tile[1]) as usize * tw;
        // Flat channel-by-channel, so that the conversion vectorizes without shuffles.
        let src = acc[r0..r0 + tw].as_flattened();
        for (out, &c) in pixels[row..row + tw * 3].iter_mut().zip(src) {
            *out = to8(c);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{to8, to8_reference};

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
