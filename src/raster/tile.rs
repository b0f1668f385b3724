//! The tile rasterizer: bin triangles into 32×32-pixel tiles, then per tile evaluate the
//! half-space edge functions per sample (top-left rule) and depth-test `1/w` into a
//! visibility buffer of (depth, triangle id) per sample.

use super::bin::EdgeFunctions;
#[cfg(test)]
use super::bin::{prepare, tile_rect};
use super::draw::{DrawList, Viewport};
use super::setup::{Setup, ONE, SUB_BITS};
use crate::simd::{depth_quads, Isa, Quads};

/// Tile side in pixels.
pub const TILE: usize = 32;
/// Side of the blocks inside a tile that are skipped or accepted whole.
const BLOCK: i32 = 8;
/// The id of a sample no triangle covers.
pub const BACKGROUND: u32 = u32::MAX;

/// Rasterizes triangle `s` (id `id`) into one tile's visibility buffer.
///
/// `tile` is the tile's pixel rectangle `[x0, x1) × [y0, y1)`; buffers are `TILE × TILE × S`,
/// sample-major inside a pixel. With `MASK`, a covered sample that wins the depth test is
/// also alpha-tested ([`Setup::alpha_passes`] at the sample's position) and dropped when it
/// fails, so a `MASK` material is cut per sample; without it the test is compiled out.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn raster_tile<const S: usize, const MASK: bool>(
    s: &Setup,
    pattern: &[(i64, i64)],
    tile: [i32; 4],
    id: u32,
    depth: &mut [f32],
    ids: &mut [u32],
    draw: &DrawList,
    wide: Option<Quads>,
) {
    let x0 = s.bbox()[0].max(tile[0]);
    let y0 = s.bbox()[1].max(tile[1]);
    let x1 = s.bbox()[2].min(tile[2]);
    let y1 = s.bbox()[3].min(tile[3]);
    if x0 >= x1 || y0 >= y1 {
        return;
    }
    // E_i(p) = A_i·px + B_i·py + C_i at the block grid's first pixel corner.
    let edges = EdgeFunctions::of(s);
    let (ea, eb) = (edges.a, edges.b);
    let (ox, oy) = (i64::from(x0) << SUB_BITS, i64::from(y0) << SUB_BITS);
    let row: [i64; 3] = std::array::from_fn(|i| edges.at(i, ox, oy));
    // Per-sample offsets of each edge function and of the depth.
    let mut so = [[0i64; S]; 3];
    let mut sz = [0f32; S];
    for k in 0..S {
        let (sx, sy) = pattern[k];
        for i in 0..3 {
            so[i][k] = ea[i] * sx + eb[i] * sy;
        }
        sz[k] = s.dz[0] * (sx as f32 / ONE as f32) + s.dz[1] * (sy as f32 / ONE as f32);
    }
    let step_x = ea.map(|a| a * ONE);
    let step_y = eb.map(|b| b * ONE);
    // z(px, py) = z₀ + ∂z/∂x·(px − x₀) + ∂z/∂y·(py − y₀), summed in that order: the
    // column terms once per triangle and tile, the row term once per row.
    let mut zcol = [0f32; TILE];
    for px in x0..x1 {
        zcol[(px - x0) as usize] = s.z0 + s.dz[0] * (px as f32 - s.origin[0]);
    }
    let z_row = |py: i32| s.dz[1] * (py as f32 - s.origin[1]);
    let pass = |px: i32, py: i32, k: usize| {
        let (sx, sy) = pattern[k];
        let (fx, fy) = (sx as f32 / ONE as f32, sy as f32 / ONE as f32);
        s.alpha_passes(px as f32 + fx, py as f32 + fy, draw)
    };
    // Blocks of BLOCK × BLOCK pixels on the tile's grid: a block whose box is outside an
    // edge is skipped, one inside all three needs depth tests only. (An edge function is
    // linear, so its extremes over a box are at the corners; samples lie inside the box.)
    let bx_start = tile[0] + (x0 - tile[0]) / BLOCK * BLOCK;
    let by_start = tile[1] + (y0 - tile[1]) / BLOCK * BLOCK;
    for by in (by_start..y1).step_by(BLOCK as usize) {
        for bx in (bx_start..x1).step_by(BLOCK as usize) {
            let (cx0, cy0) = (bx.max(x0), by.max(y0));
            let (cx1, cy1) = ((bx + BLOCK).min(x1), (by + BLOCK).min(y1));
            let dxp = i64::from(cx0 - x0);
            let dyp = i64::from(cy0 - y0);
            let e00: [i64; 3] = std::array::from_fn(|i| row[i] + step_x[i] * dxp + step_y[i] * dyp);
            let wx = i64::from(cx1 - cx0) << SUB_BITS;
            let wy = i64::from(cy1 - cy0) << SUB_BITS;
            let mut outside = false;
            let mut full = true;
            // Edges that some sample of the block may fail, and whether each of their
            // functions stays within i32 over the block's box.
            let mut active = [false; 3];
            let mut fits = true;
            for i in 0..3 {
                let (ax, by_) = (ea[i] * wx, eb[i] * wy);
                let emax = e00[i] + ax.max(0) + by_.max(0);
                let emin = e00[i] + ax.min(0) + by_.min(0);
                outside |= emax < 0;
                full &= emin >= 0;
                active[i] = emin < 0;
                fits &= emin >= 0 || (emin >= i64::from(i32::MIN) && emax <= i64::from(i32::MAX));
            }
            if outside {
                continue;
            }
            let block = Block::<S, MASK, _, _> {
                x: [cx0, cx1],
                y: [cy0, cy1],
                x0,
                tile,
                zcol: &zcol,
                z_row: &z_row,
                sz: &sz,
                id,
                pass: &pass,
                wide,
            };
            if full {
                block.fill(depth, ids, Inside);
            } else if fits {
                // Every edge function the block tests lies in i32 at every pixel corner and
                // sample of its box, so 32-bit wrapping arithmetic gives the exact values
                // (steps and offsets may wrap; the sums they lead to do not). Edges the
                // whole box is inside of are left out (zero: always inside).
                let on = |i: usize, v: i64| if active[i] { v as i32 } else { 0 };
                block.fill(
                    depth,
                    ids,
                    Edges {
                        e: std::array::from_fn(|i| {
                            std::array::from_fn(|k| on(i, e00[i]).wrapping_add(on(i, so[i][k])))
                        }),
                        sx: std::array::from_fn(|i| on(i, step_x[i])),
                        sy: std::array::from_fn(|i| on(i, step_y[i])),
                    },
                );
            } else {
                block.fill(
                    depth,
                    ids,
                    Edges {
                        e: std::array::from_fn(|i| std::array::from_fn(|k| e00[i] + so[i][k])),
                        sx: step_x,
                        sy: step_y,
                    },
                );
            }
        }
    }
}

/// The coverage of a block's pixels, visited row by row, left to right: the mask of the
/// current pixel's samples, and steps to the right and down.
trait Coverage<const S: usize>: Copy {
    /// All ones for each sample of the current pixel inside the triangle, else zero.
    fn mask(&self) -> [u32; S];
    /// `G` pixels to the right.
    fn step_x<const G: usize>(&mut self);
    /// To the pixel below.
    fn step_y(&mut self);
    /// `n` pixels to the right.
    fn step_n(&mut self, n: usize);
    /// The coverage as [`depth_quads`] takes it, where it can.
    fn wide(&self) -> Option<Wide<S>>;
}

/// A block's coverage at the current pixel for [`depth_quads`]: every sample inside, or
/// the edge functions in wrapping `i32` and their steps by one pixel.
#[derive(Clone, Copy)]
enum Wide<const S: usize> {
    Inside,
    Edges { e: [[i32; S]; 3], sx: [i32; 3] },
}

/// A block inside all three edges.
#[derive(Clone, Copy)]
struct Inside;

impl<const S: usize> Coverage<S> for Inside {
    #[inline(always)]
    fn mask(&self) -> [u32; S] {
        [u32::MAX; S]
    }
    #[inline(always)]
    fn step_x<const G: usize>(&mut self) {}
    #[inline(always)]
    fn step_y(&mut self) {}
    #[inline(always)]
    fn step_n(&mut self, _: usize) {}
    #[inline(always)]
    fn wide(&self) -> Option<Wide<S>> {
        Some(Wide::Inside)
    }
}

/// The integer an edge function is evaluated in: `i64`, or wrapping `i32` where every
/// value a block reaches fits (steps may wrap; the sums they lead to do not). An `i64`
/// edge function never overflows (the guard band bounds it), so wrapping there is plain
/// arithmetic.
trait EdgeInt: Copy {
    fn add(self, o: Self) -> Self;
    fn times(self, n: usize) -> Self;
    /// All ones where the sign bits of `a`, `b` and `c` are all clear (`E + bias ≥ 0`).
    fn inside(a: Self, b: Self, c: Self) -> u32;
    /// The value, if the type is `i32`.
    fn as_i32(self) -> Option<i32>;
}

impl EdgeInt for i64 {
    #[inline(always)]
    fn add(self, o: i64) -> i64 {
        self.wrapping_add(o)
    }
    #[inline(always)]
    fn times(self, n: usize) -> i64 {
        self.wrapping_mul(n as i64)
    }
    #[inline(always)]
    fn inside(a: i64, b: i64, c: i64) -> u32 {
        !(((a | b | c) >> 63) as u32)
    }
    #[inline(always)]
    fn as_i32(self) -> Option<i32> {
        None
    }
}

impl EdgeInt for i32 {
    #[inline(always)]
    fn add(self, o: i32) -> i32 {
        self.wrapping_add(o)
    }
    #[inline(always)]
    fn times(self, n: usize) -> i32 {
        self.wrapping_mul(n as i32)
    }
    #[inline(always)]
    fn inside(a: i32, b: i32, c: i32) -> u32 {
        !((a | b | c) >> 31) as u32
    }
    #[inline(always)]
    fn as_i32(self) -> Option<i32> {
        Some(self)
    }
}

/// The three edge functions at each sample of the current pixel, and their steps by one
/// pixel.
#[derive(Clone, Copy)]
struct Edges<T, const S: usize> {
    e: [[T; S]; 3],
    sx: [T; 3],
    sy: [T; 3],
}

impl<T: EdgeInt, const S: usize> Coverage<S> for Edges<T, S> {
    #[inline(always)]
    fn mask(&self) -> [u32; S] {
        let e = &self.e;
        std::array::from_fn(|k| T::inside(e[0][k], e[1][k], e[2][k]))
    }
    #[inline(always)]
    fn step_x<const G: usize>(&mut self) {
        for i in 0..3 {
            let d = self.sx[i].times(G);
            self.e[i] = std::array::from_fn(|k| self.e[i][k].add(d));
        }
    }
    #[inline(always)]
    fn step_y(&mut self) {
        for i in 0..3 {
            self.e[i] = std::array::from_fn(|k| self.e[i][k].add(self.sy[i]));
        }
    }
    #[inline(always)]
    fn step_n(&mut self, n: usize) {
        for i in 0..3 {
            let d = self.sx[i].times(n);
            self.e[i] = std::array::from_fn(|k| self.e[i][k].add(d));
        }
    }
    #[inline(always)]
    fn wide(&self) -> Option<Wide<S>> {
        // Both are i32 or neither (one type).
        self.sx[0].as_i32()?;
        let i32_of = |v: T| v.as_i32().unwrap_or(0);
        Some(Wide::Edges {
            e: self.e.map(|e| e.map(i32_of)),
            sx: self.sx.map(i32_of),
        })
    }
}

/// One block of one triangle's pass over a tile: pixels `x[0]..x[1]` × `y[0]..y[1]`.
struct Block<
    'a,
    const S: usize,
    const MASK: bool,
    Z: Fn(i32) -> f32,
    P: Fn(i32, i32, usize) -> bool,
> {
    x: [i32; 2],
    y: [i32; 2],
    /// The triangle's first column in the tile, which `zcol` starts at.
    x0: i32,
    tile: [i32; 4],
    zcol: &'a [f32; TILE],
    z_row: &'a Z,
    sz: &'a [f32; S],
    id: u32,
    /// With `MASK`: whether the alpha test passes at sample `k` of pixel `(px, py)`.
    pass: &'a P,
    /// The token of [`depth_quads`](crate::simd::depth_quads), where the tile loop runs
    /// with AVX-512.
    wide: Option<Quads>,
}

impl<const S: usize, const MASK: bool, Z: Fn(i32) -> f32, P: Fn(i32, i32, usize) -> bool>
    Block<'_, S, MASK, Z, P>
{
    /// Depth-tests the samples that `cover` (starting at the block's corner) marks as
    /// covered, keeping the nearer (larger `1/w`; ties keep the earlier triangle); with
    /// `MASK`, a sample that wins is kept only where the alpha test passes (tested per
    /// sample, after the depth test). Pixels go two at a time (the last of an odd row
    /// alone), so that at 4 samples a pixel the depth tests and merges are 8-lane vectors.
    #[inline(always)]
    fn fill(&self, depth: &mut [f32], ids: &mut [u32], cover: impl Coverage<S>) {
        let [cx0, cx1] = self.x;
        let n = (cx1 - cx0) as usize;
        let zcol = &self.zcol[(cx0 - self.x0) as usize..][..n];
        // With AVX-512 at four samples a pixel, the row's first pixels go four at a time
        // (a 512-bit register), the rest as below.
        let quads = if self.wide.is_some() && S == 4 && !MASK {
            n / 4 * 4
        } else {
            0
        };
        let mut row = cover;
        for py in self.y[0]..self.y[1] {
            let zr = (self.z_row)(py);
            let base = ((py - self.tile[1]) as usize * TILE + (cx0 - self.tile[0]) as usize) * S;
            let (dst, _) = depth[base..base + n * S].as_chunks_mut::<S>();
            let (idst, _) = ids[base..base + n * S].as_chunks_mut::<S>();
            let mut done = 0;
            if let (Some(t), Some(w), true) = (self.wide, row.wide(), quads > 0) {
                // S is 4 here: the quads' arrays are the pixels' own.
                let four = |a: &[i32; S]| -> [i32; 4] { std::array::from_fn(|k| a[k]) };
                let edges = match w {
                    Wide::Inside => None,
                    Wide::Edges { e, sx } => Some((e.each_ref().map(four), sx)),
                };
                let d = dst[..quads].as_flattened_mut().as_chunks_mut::<4>().0;
                let i = idst[..quads].as_flattened_mut().as_chunks_mut::<4>().0;
                let sz = std::array::from_fn(|k| self.sz[k]);
                depth_quads(t, edges, d, i, &zcol[..quads], zr, &sz, self.id);
                done = quads;
            }
            let (zcol2, zcol1) = zcol[done..].as_chunks::<2>();
            let (dst2, dst1) = dst[done..].as_chunks_mut::<2>();
            let (idst2, idst1) = idst[done..].as_chunks_mut::<2>();
            // The coverage at the even and at the odd pixels of the row, each stepped by two.
            let (mut c0, mut c1) = (row, row);
            c0.step_n(done);
            c1.step_n(done + 1);
            let mut px = cx0 + done as i32;
            for ((dst, idst), zc) in dst2.iter_mut().zip(idst2).zip(zcol2) {
                self.pixels([c0.mask(), c1.mask()], dst, idst, *zc, zr, px, py);
                c0.step_x::<2>();
                c1.step_x::<2>();
                px += 2;
            }
            if let ([dst], [idst], [zc]) = (dst1, idst1, zcol1) {
                let (dst, idst) = (std::array::from_mut(dst), std::array::from_mut(idst));
                self.pixels([c0.mask()], dst, idst, [*zc], zr, px, py);
            }
            row.step_y();
        }
    }

    /// The depth tests and merges of `G` adjacent pixels from `(px, py)` on: `cover`
    /// their coverage masks, `zc` their column depth terms, `zr` the row's.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn pixels<const G: usize>(
        &self,
        cover: [[u32; S]; G],
        dst: &mut [[f32; S]; G],
        idst: &mut [[u32; S]; G],
        zc: [f32; G],
        zr: f32,
        px: i32,
        py: i32,
    ) {
        // All ones, but opaque to the optimiser: ANDed into the masks, it keeps the
        // compiler from seeing them as comparison results, so that the merges below stay
        // bit operations and the pixels are stored whole (seen as a select of the loaded
        // value, the compiler emits a masked store, which is microcoded, several times
        // slower, on AMD CPUs). Being opaque, it also keeps the caller's loop from being
        // vectorised across pixel groups, which transposes the samples (slower than
        // vectors of whole pixels) and leaves narrow blocks to a scalar epilogue. The
        // same bits either way.
        let ones = std::hint::black_box(u32::MAX);
        let (od, oi) = (*dst, *idst);
        let d: [[f32; S]; G] = std::array::from_fn(|g| {
            let z = zc[g] + zr;
            std::array::from_fn(|k| z + self.sz[k])
        });
        let mut win: [[u32; S]; G] = std::array::from_fn(|g| {
            std::array::from_fn(|k| {
                cover[g][k] & u32::from(d[g][k] > od[g][k]).wrapping_neg() & ones
            })
        });
        if MASK {
            for (g, w) in win.iter_mut().enumerate() {
                for (k, w) in w.iter_mut().enumerate() {
                    if *w != 0 && !(self.pass)(px + g as i32, py, k) {
                        *w = 0;
                    }
                }
            }
        }
        *dst = std::array::from_fn(|g| {
            std::array::from_fn(|k| {
                let (d, od, w) = (d[g][k].to_bits(), od[g][k].to_bits(), win[g][k]);
                f32::from_bits((d & w) | (od & !w))
            })
        });
        *idst = std::array::from_fn(|g| {
            std::array::from_fn(|k| (self.id & win[g][k]) | (oi[g][k] & !win[g][k]))
        });
    }
}

/// Runs the tile loop, calling `resolve` with each tile's rectangle and visibility buffer.
#[cfg(test)]
pub(super) fn for_each_tile<const S: usize>(
    draw: &mut DrawList,
    vp: &Viewport,
    mut resolve: impl FnMut(&DrawList, &[Setup], [i32; 4], &[u32]),
) {
    use crate::simd::Portable;
    let p = prepare(draw, vp);
    let mut depth = vec![0f32; TILE * TILE * S];
    let mut ids = vec![BACKGROUND; TILE * TILE * S];
    for ty in 0..p.tiles_y {
        for tx in 0..p.tiles_x {
            let tile = tile_rect(tx, ty, vp);
            let bin = &p.bins[ty * p.tiles_x + tx];
            draw_tile::<S, _>(
                Portable, &p.setups, bin, tile, vp, &mut depth, &mut ids, draw,
            );
            resolve(draw, &p.setups, tile, &ids);
        }
    }
}

/// Clears a tile's visibility buffer and rasterizes its triangles, in draw-list order.
/// (Inlined into the band loop, for each instruction set's instance.) With AVX-512, four
/// pixels at a time ([`depth_quads`]); the same depths and visibility either way.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(super) fn draw_tile<const S: usize, I: Isa>(
    isa: I,
    setups: &[Setup],
    bin: &[u32],
    tile: [i32; 4],
    vp: &Viewport,
    depth: &mut [f32],
    ids: &mut [u32],
    draw: &DrawList,
) {
    depth.fill(0.0);
    ids.fill(BACKGROUND);
    let pattern = &vp.pattern.fixed;
    let wide = isa.quads();
    for &i in bin {
        let s = &setups[i as usize];
        if s.cutoff.is_some() {
            raster_tile::<S, true>(s, pattern, tile, i, depth, ids, draw, wide);
        } else {
            raster_tile::<S, false>(s, pattern, tile, i, depth, ids, draw, wide);
        }
    }
}

/// The samples of pixel `(px, py)` that blended triangle `s` covers in front of the opaque
/// depth `depth` (the pixel's `S` entries), as a bit mask; the same edge functions, top-left
/// rule and depth as [`raster_tile`].
#[inline]
pub(super) fn covered<const S: usize>(
    s: &Setup,
    pattern: &[(i64, i64)],
    px: i32,
    py: i32,
    depth: &[f32],
) -> u32 {
    let (ox, oy) = (i64::from(px) << SUB_BITS, i64::from(py) << SUB_BITS);
    let z = s.z0 + s.dz[0] * (px as f32 - s.origin[0]) + s.dz[1] * (py as f32 - s.origin[1]);
    let mut mask = 0u32;
    let edges = EdgeFunctions::of(s);
    for k in 0..S {
        let (sx, sy) = pattern[k];
        let (x, y) = (ox + sx, oy + sy);
        let mut inside = true;
        for i in 0..3 {
            inside &= edges.at(i, x, y) >= 0;
        }
        let sz = s.dz[0] * (sx as f32 / ONE as f32) + s.dz[1] * (sy as f32 / ONE as f32);
        let d = z + sz;
        if inside && d > depth[k] {
            mask |= 1 << k;
        }
    }
    mask
}
