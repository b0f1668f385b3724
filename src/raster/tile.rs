//! The tile rasterizer: bin triangles into 32×32-pixel tiles, then per tile evaluate the
//! half-space edge functions per sample (top-left rule) and depth-test `1/w` into a
//! visibility buffer of (depth, triangle id) per sample.

use super::clip::setup_all;
use super::draw::{DrawList, Viewport};
use super::material::AlphaMode;
use super::setup::{Setup, ONE, SUB_BITS};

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
) {
    let x0 = s.bbox[0].max(tile[0]);
    let y0 = s.bbox[1].max(tile[1]);
    let x1 = s.bbox[2].min(tile[2]);
    let y1 = s.bbox[3].min(tile[3]);
    if x0 >= x1 || y0 >= y1 {
        return;
    }
    // Edge i: from a = vertex i+1 to b = vertex i+2; E(p) = A·px + B·py + C.
    let mut ea = [0i64; 3];
    let mut eb = [0i64; 3];
    let mut row = [0i64; 3];
    let (ox, oy) = (i64::from(x0) << SUB_BITS, i64::from(y0) << SUB_BITS);
    for i in 0..3 {
        let (a, b) = ((i + 1) % 3, (i + 2) % 3);
        ea[i] = -(s.y[b] - s.y[a]);
        eb[i] = s.x[b] - s.x[a];
        row[i] = ea[i] * (ox - s.x[a]) + eb[i] * (oy - s.y[a]) + s.bias[i];
    }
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
        zcol[(px - x0) as usize] = s.z[0] + s.dz[0] * (px as f32 - s.origin[0]);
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
            let mut block = Block::<S, MASK, _, _> {
                x: [cx0, cx1],
                y: [cy0, cy1],
                x0,
                tile,
                zcol: &zcol,
                z_row: &z_row,
                sz: &sz,
                id,
                depth: &mut *depth,
                ids: &mut *ids,
                pass: &pass,
            };
            if full {
                block.fill(|_, _| [u32::MAX; S]);
            } else if fits {
                // Every edge function the block tests lies in i32 at every pixel corner and
                // sample of its box, so 32-bit wrapping arithmetic gives the exact values
                // (steps and offsets may wrap; the sums they lead to do not). Edges the
                // whole box is inside of are left out (zero: always inside).
                let on = |i: usize, v: i64| if active[i] { v as i32 } else { 0 };
                let e0: [i32; 3] = std::array::from_fn(|i| on(i, e00[i]));
                let sx: [i32; 3] = std::array::from_fn(|i| on(i, step_x[i]));
                let sy: [i32; 3] = std::array::from_fn(|i| on(i, step_y[i]));
                let so32: [[i32; S]; 3] =
                    std::array::from_fn(|i| std::array::from_fn(|k| on(i, so[i][k])));
                block.fill(|dx, dy| {
                    let e: [i32; 3] = std::array::from_fn(|i| {
                        e0[i]
                            .wrapping_add(sx[i].wrapping_mul(dx))
                            .wrapping_add(sy[i].wrapping_mul(dy))
                    });
                    // All ones where the sum's sign bit is clear: inside all three edges.
                    std::array::from_fn(|k| {
                        !((e[0].wrapping_add(so32[0][k])
                            | e[1].wrapping_add(so32[1][k])
                            | e[2].wrapping_add(so32[2][k]))
                            >> 31) as u32
                    })
                });
            } else {
                block.fill(|dx, dy| {
                    let (dx, dy) = (i64::from(dx), i64::from(dy));
                    let e: [i64; 3] =
                        std::array::from_fn(|i| e00[i] + step_x[i] * dx + step_y[i] * dy);
                    std::array::from_fn(|k| {
                        !(((e[0] + so[0][k]) | (e[1] + so[1][k]) | (e[2] + so[2][k])) >> 63) as u32
                    })
                });
            }
        }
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
    depth: &'a mut [f32],
    ids: &'a mut [u32],
    /// With `MASK`: whether the alpha test passes at sample `k` of pixel `(px, py)`.
    pass: &'a P,
}

impl<const S: usize, const MASK: bool, Z: Fn(i32) -> f32, P: Fn(i32, i32, usize) -> bool>
    Block<'_, S, MASK, Z, P>
{
    /// Depth-tests the samples that `inside(dx, dy)` (pixel offsets from the block's
    /// corner) marks as covered (all ones), keeping the nearer (larger `1/w`; ties keep the
    /// earlier triangle); with `MASK`, a sample that wins is kept only where the alpha test
    /// passes (tested per sample, after the depth test). Bit-mask selects on whole pixels, so that the sample loop is a
    /// few SIMD instructions.
    #[inline(always)]
    fn fill(&mut self, mut inside: impl FnMut(i32, i32) -> [u32; S]) {
        for py in self.y[0]..self.y[1] {
            let base_row = (py - self.tile[1]) as usize * TILE;
            let zr = (self.z_row)(py);
            for px in self.x[0]..self.x[1] {
                let cover = inside(px - self.x[0], py - self.y[0]);
                let base = (base_row + (px - self.tile[0]) as usize) * S;
                let z = self.zcol[(px - self.x0) as usize] + zr;
                let dst: &mut [f32; S] = (&mut self.depth[base..base + S]).try_into().unwrap();
                let idst: &mut [u32; S] = (&mut self.ids[base..base + S]).try_into().unwrap();
                let (od, oi) = (*dst, *idst);
                let d: [f32; S] = std::array::from_fn(|k| z + self.sz[k]);
                let mut win = [0u32; S];
                for k in 0..S {
                    win[k] = cover[k] & u32::from(d[k] > od[k]).wrapping_neg();
                    if MASK && win[k] != 0 && !(self.pass)(px, py, k) {
                        win[k] = 0;
                    }
                }
                // Opaque to the optimiser, so that the merges below stay bit operations and
                // the pixel is stored whole: seen as a select of the loaded value, the
                // compiler emits a masked store, which is microcoded (several times slower)
                // on AMD CPUs. The same bits either way.
                let win = std::hint::black_box(win);
                let mut nd = [0f32; S];
                let mut ni = [0u32; S];
                for k in 0..S {
                    nd[k] = f32::from_bits((d[k].to_bits() & win[k]) | (od[k].to_bits() & !win[k]));
                    ni[k] = (self.id & win[k]) | (oi[k] & !win[k]);
                }
                *dst = nd;
                *idst = ni;
            }
        }
    }
}

/// Runs the tile loop, calling `resolve` with each tile's rectangle and visibility buffer.
#[cfg(test)]
pub(super) fn for_each_tile<const S: usize>(
    draw: &mut DrawList,
    vp: &Viewport,
    mut resolve: impl FnMut(&DrawList, &[Setup], [i32; 4], &[u32]),
) {
    let p = prepare(draw, vp);
    let mut depth = vec![0f32; TILE * TILE * S];
    let mut ids = vec![BACKGROUND; TILE * TILE * S];
    for ty in 0..p.tiles_y {
        for tx in 0..p.tiles_x {
            let tile = tile_rect(tx, ty, vp);
            let bin = &p.bins[ty * p.tiles_x + tx];
            draw_tile::<S>(&p.setups, bin, tile, vp, &mut depth, &mut ids, draw);
            resolve(draw, &p.setups, tile, &ids);
        }
    }
}

/// A frame's triangles, set up and binned.
pub(super) struct Prepared {
    pub(super) setups: Vec<Setup>,
    /// Per tile (row-major), the opaque and alpha-tested triangles touching it, in draw-list
    /// order.
    pub(super) bins: Vec<Vec<u32>>,
    /// Per tile, the blended triangles touching it, in draw-list order.
    pub(super) blend_bins: Vec<Vec<u32>>,
    pub(super) tiles_x: usize,
    #[cfg_attr(not(test), allow(dead_code))]
    pub(super) tiles_y: usize,
}

/// Clips and sets up every triangle, marks the alpha-tested and blended ones from their
/// materials, and bins each into the tiles its bounding box touches.
pub(super) fn prepare(draw: &mut DrawList, vp: &Viewport) -> Prepared {
    let triangles = std::mem::take(&mut draw.triangles);
    let mut setups = setup_all(&triangles, &mut draw.vertices, vp);
    draw.triangles = triangles;
    for s in &mut setups {
        match draw.materials[s.material as usize].alpha_mode {
            AlphaMode::Opaque => {}
            AlphaMode::Mask(c) => s.cutoff = Some(c),
            AlphaMode::Blend => s.blend = true,
        }
    }
    let tiles_x = (vp.width as usize).div_ceil(TILE);
    let tiles_y = (vp.height as usize).div_ceil(TILE);
    let mut bins: Vec<Vec<u32>> = vec![Vec::new(); tiles_x * tiles_y];
    let mut blend_bins: Vec<Vec<u32>> = vec![Vec::new(); tiles_x * tiles_y];
    for (i, s) in setups.iter().enumerate() {
        let tx0 = s.bbox[0] as usize / TILE;
        let ty0 = s.bbox[1] as usize / TILE;
        let tx1 = (s.bbox[2] as usize - 1) / TILE;
        let ty1 = (s.bbox[3] as usize - 1) / TILE;
        let target = if s.blend { &mut blend_bins } else { &mut bins };
        for ty in ty0..=ty1 {
            for tx in tx0..=tx1 {
                target[ty * tiles_x + tx].push(i as u32);
            }
        }
    }
    Prepared {
        setups,
        bins,
        blend_bins,
        tiles_x,
        tiles_y,
    }
}

/// Pixel rectangle `[x0, x1) × [y0, y1)` of tile `(tx, ty)`.
pub(super) fn tile_rect(tx: usize, ty: usize, vp: &Viewport) -> [i32; 4] {
    [
        (tx * TILE) as i32,
        (ty * TILE) as i32,
        ((tx + 1) * TILE).min(vp.width as usize) as i32,
        ((ty + 1) * TILE).min(vp.height as usize) as i32,
    ]
}

/// Clears a tile's visibility buffer and rasterizes its triangles, in draw-list order.
/// (Inlined into the band loop, for its AVX2 instance.)
#[inline(always)]
pub(super) fn draw_tile<const S: usize>(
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
    for &i in bin {
        let s = &setups[i as usize];
        if s.cutoff.is_some() {
            raster_tile::<S, true>(s, pattern, tile, i, depth, ids, draw);
        } else {
            raster_tile::<S, false>(s, pattern, tile, i, depth, ids, draw);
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
    let z = s.z[0] + s.dz[0] * (px as f32 - s.origin[0]) + s.dz[1] * (py as f32 - s.origin[1]);
    let mut mask = 0u32;
    for k in 0..S {
        let (sx, sy) = pattern[k];
        let (x, y) = (ox + sx, oy + sy);
        let mut inside = true;
        for i in 0..3 {
            let (a, b) = ((i + 1) % 3, (i + 2) % 3);
            let e =
                -(s.y[b] - s.y[a]) * (x - s.x[a]) + (s.x[b] - s.x[a]) * (y - s.y[a]) + s.bias[i];
            inside &= e >= 0;
        }
        let sz = s.dz[0] * (sx as f32 / ONE as f32) + s.dz[1] * (sy as f32 / ONE as f32);
        let d = z + sz;
        if inside && d > depth[k] {
            mask |= 1 << k;
        }
    }
    mask
}
