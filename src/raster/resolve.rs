//! Resolve: per pixel, shade each distinct visible triangle once (at the pixel centre when
//! it covers every sample, else at the centroid of its samples), average the colours in 0–1
//! weighted by sample share, and round to 8 bits.

use super::draw::{DrawList, Viewport};
use super::setup::Setup;
use super::shade::{Batch, Shading};
use super::tile::{BACKGROUND, TILE};

/// `round(255 · c)` for `c` in [0, 1], without a libm call.
#[inline]
fn to8(c: f32) -> u8 {
    // In [0.5, 255.5]: the truncating i32 conversion is one SIMD instruction.
    ((c.clamp(0.0, 1.0) * 255.0 + 0.5) as i32).min(255) as u8
}

/// Shades and resolves one tile into `pixels` (RGB8, the band of image rows the tile is in).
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
    for py in tile[1]..tile[3] {
        for px in tile[0]..tile[2] {
            let local = (py - tile[1]) as usize * TILE + (px - tile[0]) as usize;
            let target = (py - tile[1]) as usize * tw + (px - tile[0]) as usize;
            let samples = &ids[local * S..local * S + S];
            let first = samples[0];
            if samples.iter().all(|&i| i == first) {
                if first == BACKGROUND {
                    acc[target] = bg;
                } else {
                    acc[target] = [0.0; 3];
                    let s = &setups[first as usize];
                    batch.push(
                        &s.surface(px as f32 + 0.5, py as f32 + 0.5, draw),
                        target,
                        1.0,
                    );
                }
            } else {
                // Distinct triangles in this pixel: each shaded once at the centroid of its
                // samples (inside the triangle, which is convex), weighted by its share.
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
        }
    }
    batch.flush(sh, acc);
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
