//! The rasterizer core: clip-space triangles in, an RGB image out.
//!
//! # Design
//!
//! ```text
//! vertices (clip space, world position, normal)
//!   → clip against near/far and a guard band, in homogeneous space (Sutherland–Hodgman)
//!   → cull back faces (sign of the homogeneous determinant), snap to 1/4096 px (i64)
//!   → bin into 32×32-pixel tiles
//!   → per tile: half-space edge functions per sample with a top-left fill rule,
//!     depth test on 1/w, store (depth, triangle id) per sample — a visibility buffer
//!   → per pixel: shade each distinct visible triangle once (at the pixel centre when it
//!     covers every sample, else at the centroid of its samples), average in 0–1, round.
//! ```
//!
//! The simpler design — shade every covered sample as it is rasterized, into a full-frame
//! colour buffer of `width × height × samples` — shades hidden surfaces (overdraw) and, at
//! 4 samples a pixel, four times per pixel; it streams a 44 MB colour buffer through memory
//! for a 1280×720 frame. The visibility buffer shades each visible triangle once per pixel
//! (what GL's MSAA does, "per pixel" in the spec's words) and keeps a tile's buffers
//! (32 × 32 × samples × 8 bytes) in the L1/L2 cache. At one sample a pixel both designs give
//! the same image: the sample, and the shading point, is the pixel centre.
//!
//! Depth is `1/w` (`1/distance` along the view axis), which is affine in screen space and
//! keeps its precision far away (larger is nearer); geometry beyond `far` is clipped.
//!
//! # Stages
//!
//! ```text
//! samples.rs   sample patterns (1/4096 px offsets inside a pixel)
//! clip.rs      homogeneous clipping against near, far and the guard band; back-face culling
//! setup.rs     projection, snapping, orientation, top-left bias, gradients, interpolation
//! tile.rs      binning into tiles; the half-space tile rasterizer and its visibility buffer
//! shade/       Blinn-Phong: the scalar reference, the one lane kernel, the edge batch
//! resolve.rs   per pixel: shade distinct triangles, average by sample share, round to 8 bits
//! dispatch.rs  runtime sample count → const-generic instance
//! pipeline.rs  this driver: rows of tiles in parallel, and the test hooks
//! ```
//!
//! The instruction set is a type parameter of the tile loop ([`crate::simd::Isa`]), picked
//! once per process by [`crate::simd::dispatch`]: a band of tiles runs as a
//! [`WithIsa`] job, compiled for each instruction set and inlined whole into it, so no
//! kernel asks the CPU what it has. The per-ISA shapes (four shading sets side by side
//! with AVX-512, two elsewhere; coverage four pixels at a time) follow the lane types.
//!
//! # Where a new shading input goes
//!
//! A per-point input (a texture channel, a tangent, a material term) is a field of
//! `Lanes` (`shade/mod.rs`) — filled by the run path in `setup.rs` (`Corners::lanes`) and by
//! the edge batch (`shade/batch.rs`) — and, for the scalar oracle, of `Surface`. A
//! per-frame input (an environment, a tone map) is a field of `Shading`. The term itself
//! is written once, in `shade/kernel.rs`, as lane arithmetic over [`crate::simd::F32s`],
//! with its scalar form in `shade/mod.rs`'s `blinn_phong`; an operation the lane types lack
//! is added to `F32s` and each backend of `crate::simd`, where the tests compare the
//! backends bit for bit.

#[cfg(test)]
use glam::Vec3;
use rayon::prelude::*;

use super::bin::{prepare, tile_rect, Prepared};
use super::dispatch::dispatch_samples;
use super::draw::{DrawList, Viewport};
#[cfg(test)]
use super::interpolate::perspective_weights;
use super::resolve::{resolve_tile, store_pixel};
use super::shade::{Batch, Shading};
#[cfg(test)]
use super::tile::for_each_tile;
use super::tile::{draw_tile, BACKGROUND, TILE};
use crate::output::{Image, PixelFormat};
use crate::simd::{self, Isa, WithIsa};

fn rasterize_n<const S: usize>(
    draw: &mut DrawList,
    vp: &Viewport,
    sh: &Shading,
    want_depth: bool,
) -> (Image, Vec<f32>) {
    let p = prepare(draw, vp);
    let draw = &*draw;
    let width = vp.width as usize;
    // Every pixel is written below (each tile is filled or resolved), so a buffer kept
    // from this thread's last frame needs no clearing.
    let mut pixels = super::reuse::pixels(width * vp.height as usize * 3);
    let mut depth_out = if want_depth {
        vec![f32::INFINITY; width * vp.height as usize]
    } else {
        Vec::new()
    };
    let bands = (vp.height as usize).div_ceil(TILE);
    let mut depth_bands: Vec<&mut [f32]> = if want_depth {
        depth_out.chunks_mut(TILE * width).collect()
    } else {
        (0..bands).map(|_| Default::default()).collect()
    };
    // Rows of tiles in parallel (rayon): each band of TILE image rows is one task with its
    // own buffers. Every tile is computed the same way whichever thread takes it, so the
    // image does not depend on the thread count. Inside a frame-parallel job this only
    // helps when there are fewer frames than threads.
    pixels
        .par_chunks_mut(TILE * width * 3)
        .zip(depth_bands.par_iter_mut())
        .enumerate()
        .for_each_init(
            || {
                (
                    vec![0f32; TILE * TILE * S],
                    vec![BACKGROUND; TILE * TILE * S],
                    vec![[0f32; 3]; TILE * TILE],
                    Batch::new(),
                )
            },
            |(depth, ids, acc, batch), (ty, (band, depth_band))| {
                let mut bufs = TileBuffers {
                    depth,
                    ids,
                    acc,
                    batch,
                };
                let band = Band {
                    ty,
                    pixels: band,
                    depth_out: depth_band,
                };
                let job = BandJob::<S> {
                    draw,
                    p: &p,
                    vp,
                    sh,
                    band,
                    b: &mut bufs,
                };
                // The sample counts of the standard patterns run with the widest
                // instruction set the CPU has; the others with the portable one (fewer
                // instances of the tile loop to compile).
                if matches!(S, 1 | 2 | 4 | 8) {
                    simd::dispatch(job);
                } else {
                    job.run(simd::Portable);
                }
            },
        );
    p.recycle();
    let img = Image {
        width: vp.width,
        height: vp.height,
        format: PixelFormat::Rgb8,
        pixels,
    };
    (img, depth_out)
}

/// A band of `TILE` image rows: its index, its rows of RGB pixels and of eye depth (empty
/// unless wanted).
struct Band<'a> {
    ty: usize,
    pixels: &'a mut [u8],
    depth_out: &'a mut [f32],
}

/// A worker's tile buffers: the visibility buffer, the colour accumulator, the shading batch.
struct TileBuffers<'a> {
    depth: &'a mut Vec<f32>,
    ids: &'a mut Vec<u32>,
    acc: &'a mut Vec<[f32; 3]>,
    batch: &'a mut Batch,
}

/// One band's work for [`simd::dispatch`], which runs it with an instruction set.
struct BandJob<'a, 'b, const S: usize> {
    draw: &'a DrawList,
    p: &'a Prepared,
    vp: &'a Viewport,
    sh: &'a Shading,
    band: Band<'a>,
    b: &'a mut TileBuffers<'b>,
}

impl<const S: usize> WithIsa for BandJob<'_, '_, S> {
    type Out = ();
    /// [`band_tiles`], inlined whole, so that each instruction set's instance compiles all
    /// of it for its registers.
    #[inline(always)]
    fn run<I: Isa>(self, isa: I) {
        band_tiles::<S, I>(isa, self.draw, self.p, self.vp, self.sh, self.band, self.b);
    }
}

/// Rasterizes, shades and resolves the tiles of one band, left to right, with instruction
/// set `isa`. Its shapes follow the lane types: where the shading register holds two sets
/// (AVX-512), runs are shaded four at a time, batches hold four sets and coverage is
/// tested four pixels at a time; the same bytes either way.
#[inline(always)]
fn band_tiles<const S: usize, I: Isa>(
    isa: I,
    draw: &DrawList,
    p: &Prepared,
    vp: &Viewport,
    sh: &Shading,
    band: Band<'_>,
    b: &mut TileBuffers<'_>,
) {
    let width = vp.width as usize;
    let bg = background_rgb8(sh);
    for tx in 0..p.tiles_x {
        let tile = tile_rect(tx, band.ty, vp);
        let bin = band.ty * p.tiles_x + tx;
        if p.bins[bin].is_empty() && p.blend_bins[bin].is_empty() {
            // Nothing touches the tile: the background, as the resolve stage would round it
            // (the eye depth is ∞ already).
            fill_tile(tile, width, bg, band.pixels);
            continue;
        }
        draw_tile::<S, I>(isa, &p.setups, &p.bins[bin], tile, vp, b.depth, b.ids, draw);
        if !band.depth_out.is_empty() {
            eye_depth::<S>(tile, band.ty, width, vp, b.depth, band.depth_out);
        }
        let blend = &p.blend_bins[bin];
        resolve_tile::<S, I>(
            isa,
            draw,
            &p.setups,
            tile,
            b.ids,
            b.depth,
            blend,
            vp,
            sh,
            band.pixels,
            b.acc,
            b.batch,
        );
    }
}

/// The background colour in 8 bits, rounded as [`resolve_tile`] rounds a background pixel.
fn background_rgb8(sh: &Shading) -> [u8; 3] {
    let mut out = [0u8; 3];
    store_pixel(sh.background.to_array(), sh.srgb, &mut out);
    out
}

/// Sets every pixel of `tile` in `pixels` (its band of RGB8 rows, `width` pixels each) to
/// `rgb`.
#[inline(always)]
fn fill_tile(tile: [i32; 4], width: usize, rgb: [u8; 3], pixels: &mut [u8]) {
    let tw = (tile[2] - tile[0]) as usize;
    // One row of the colour, copied into each row (a copy of 96 bytes, not 32 stores of 3).
    let mut line = [0u8; TILE * 3];
    for px in line.as_chunks_mut::<3>().0 {
        *px = rgb;
    }
    for py in 0..(tile[3] - tile[1]) as usize {
        let row = (py * width + tile[0] as usize) * 3;
        pixels[row..row + tw * 3].copy_from_slice(&line[..tw * 3]);
    }
}

/// One tile's per-pixel eye depth: the nearest depth `z = max_k z_k` over the pixel's
/// samples, turned back into a distance along the view axis: `w = 1/z` (perspective,
/// `z = 1/w`) or `d = (2 − z)·far` (orthographic, `z = 2 − d/far`); `∞` where no sample is
/// covered.
fn eye_depth<const S: usize>(
    tile: [i32; 4],
    ty: usize,
    width: usize,
    vp: &Viewport,
    depth: &[f32],
    out: &mut [f32],
) {
    for py in tile[1]..tile[3] {
        for px in tile[0]..tile[2] {
            let base = ((py - tile[1]) as usize * TILE + (px - tile[0]) as usize) * S;
            let nearest = depth[base..base + S].iter().fold(0f32, |a, &b| a.max(b));
            let row = py as usize - ty * TILE;
            out[row * width + px as usize] = if nearest <= 0.0 {
                f32::INFINITY
            } else if vp.orthographic {
                (2.0 - nearest) * vp.far as f32
            } else {
                1.0 / nearest
            };
        }
    }
}

/// Gives a rendered frame's pixel buffer back to this thread, for its next frame of the
/// same size (which then neither allocates nor clears it: every pixel is overwritten).
pub fn recycle_image(img: Image) {
    super::reuse::with(|k| k.pixels = img.pixels);
}

/// Rasterizes and shades a draw list. Clipping appends vertices to `draw.vertices`.
#[must_use]
pub fn rasterize(draw: &mut DrawList, vp: &Viewport, sh: &Shading) -> Image {
    dispatch_samples!(vp.pattern.len(), rasterize_n, draw, vp, sh, false).0
}

/// [`rasterize`], and the eye depth `w` (distance along the view axis) of the nearest
/// visible surface in each pixel, row-major, `f32::INFINITY` for the background: what the
/// motion-path overlay is depth-tested against. The image is the same as [`rasterize`]'s.
#[must_use]
pub fn rasterize_with_depth(draw: &mut DrawList, vp: &Viewport, sh: &Shading) -> (Image, Vec<f32>) {
    dispatch_samples!(vp.pattern.len(), rasterize_n, draw, vp, sh, true)
}

#[cfg(test)]
fn ids_n<const S: usize>(draw: &mut DrawList, vp: &Viewport) -> Vec<u32> {
    let (w, h) = (vp.width as usize, vp.height as usize);
    let mut out = vec![BACKGROUND; w * h * S];
    for_each_tile::<S>(draw, vp, |_, setups, tile, ids| {
        for py in tile[1]..tile[3] {
            for px in tile[0]..tile[2] {
                let base = ((py - tile[1]) as usize * TILE + (px - tile[0]) as usize) * S;
                let o = (py as usize * w + px as usize) * S;
                for k in 0..S {
                    let id = ids[base + k];
                    // Report the index of the draw list's triangle, not of the clipped piece.
                    out[o + k] = if id == BACKGROUND {
                        BACKGROUND
                    } else {
                        setups[id as usize].material
                    };
                }
            }
        }
    });
    out
}

/// The visibility buffer of a draw list: for each pixel (row-major) and sample, the
/// `material` field of the triangle that won the sample, or [`BACKGROUND`]. Tests use it with
/// one material per triangle to see exactly which triangle covers which sample.
#[cfg(test)]
#[must_use]
pub(crate) fn visibility(draw: &mut DrawList, vp: &Viewport) -> Vec<u32> {
    dispatch_samples!(vp.pattern.len(), ids_n, draw, vp)
}

/// The perspective-correct world position of the visible surface at each pixel centre
/// (row-major; `None` for the background), interpolated exactly as shading does.
/// For tests of the interpolation.
#[cfg(test)]
#[must_use]
pub(crate) fn world_at_centres(draw: &mut DrawList, vp: &Viewport) -> Vec<Option<Vec3>> {
    assert_eq!(vp.pattern.len(), 1, "one sample a pixel");
    let w = vp.width as usize;
    let mut out = vec![None; w * vp.height as usize];
    for_each_tile::<1>(draw, vp, |draw, setups, tile, ids| {
        for py in tile[1]..tile[3] {
            for px in tile[0]..tile[2] {
                let id = ids[(py - tile[1]) as usize * TILE + (px - tile[0]) as usize];
                if id != BACKGROUND {
                    let s = &setups[id as usize];
                    let mu = perspective_weights(s, px as f32 + 0.5, py as f32 + 0.5);
                    let p: Vec3 = (0..3)
                        .map(|k| draw.vertices[s.v[k] as usize].world * mu[k])
                        .sum();
                    out[py as usize * w + px as usize] = Some(p);
                }
            }
        }
    });
    out
}
