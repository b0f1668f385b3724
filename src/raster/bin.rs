//! Binning: a frame's triangles clipped, set up and sorted into the tiles they may cover,
//! and the edge functions that decide coverage.

use super::clip::setup_all;
use super::draw::{DrawList, Viewport};
use super::material::AlphaMode;
use super::setup::{Setup, SUB_BITS};
use super::tile::TILE;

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

/// Clips and sets up every triangle, marks the alpha-tested and blended ones and the UV
/// sets each reads from their materials, and bins each into the tiles of its bounding box
/// that it may cover ([`EdgeFunctions::touch`]).
pub(super) fn prepare(draw: &mut DrawList, vp: &Viewport) -> Prepared {
    let triangles = std::mem::take(&mut draw.triangles);
    let (mut setups, mut proj, bins, blend_bins) = super::reuse::with(|k| {
        use std::mem::take;
        (
            take(&mut k.setups),
            take(&mut k.proj),
            take(&mut k.bins),
            take(&mut k.blend_bins),
        )
    });
    setup_all(&triangles, &mut draw.vertices, vp, &mut setups, &mut proj);
    super::reuse::with(|k| k.proj = super::reuse::emptied(proj));
    draw.triangles = triangles;
    for s in &mut setups {
        let m = &draw.materials[s.material as usize];
        match m.alpha_mode {
            AlphaMode::Opaque => {}
            AlphaMode::Mask(c) => s.cutoff = Some(c),
            AlphaMode::Blend => s.blend = true,
        }
        s.uv_sets = m.uv_sets();
    }
    let tiles_x = (vp.width as usize).div_ceil(TILE);
    let tiles_y = (vp.height as usize).div_ceil(TILE);
    let mut bins = super::reuse::bins(bins, tiles_x * tiles_y);
    let mut blend_bins = super::reuse::bins(blend_bins, tiles_x * tiles_y);
    for (i, s) in setups.iter().enumerate() {
        let tx0 = s.bbox()[0] as usize / TILE;
        let ty0 = s.bbox()[1] as usize / TILE;
        let tx1 = (s.bbox()[2] as usize - 1) / TILE;
        let ty1 = (s.bbox()[3] as usize - 1) / TILE;
        let target = if s.blend { &mut blend_bins } else { &mut bins };
        // A triangle within one row or column of tiles touches each tile of its box; a
        // larger one is tested tile by tile.
        let edges = (tx1 > tx0 && ty1 > ty0).then(|| EdgeFunctions::of(s));
        for ty in ty0..=ty1 {
            for tx in tx0..=tx1 {
                if edges
                    .as_ref()
                    .is_none_or(|e| e.touch(s, tile_rect(tx, ty, vp)))
                {
                    target[ty * tiles_x + tx].push(i as u32);
                }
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

impl Prepared {
    /// Keeps this frame's set-ups and bins for this thread's next frame (module `reuse`).
    pub(super) fn recycle(self) {
        super::reuse::with(|k| {
            k.setups = super::reuse::emptied(self.setups);
            k.bins = self.bins;
            k.blend_bins = self.blend_bins;
        });
    }
}

/// [`EdgeFunctions::touch`], for tests.
#[cfg(test)]
pub(super) fn touches(s: &Setup, tile: [i32; 4]) -> bool {
    EdgeFunctions::of(s).touch(s, tile)
}

/// A triangle's edge functions `E_i(x, y) = A_i·x + B_i·y + C_i` in 1/4096 px, the
/// top-left bias in `C_i`: edge `i` runs from vertex `i+1` to vertex `i+2`, and a point is
/// inside where all three are `≥ 0`. The one constructor of the binning, the tile loop and
/// the blended triangles' coverage, so the three agree to the bit (integers; the guard band
/// keeps every value far inside `i64`).
pub(super) struct EdgeFunctions {
    pub(super) a: [i64; 3],
    pub(super) b: [i64; 3],
    pub(super) c: [i64; 3],
}

impl EdgeFunctions {
    /// `A_i = −(y_b − y_a)`, `B_i = x_b − x_a`, `C_i = bias_i − A_i·x_a − B_i·y_a` with
    /// `a = i+1`, `b = i+2` (mod 3), from the set-up's fixed-point vertices.
    #[inline]
    pub(super) fn of(s: &Setup) -> EdgeFunctions {
        let mut e = EdgeFunctions {
            a: [0; 3],
            b: [0; 3],
            c: [0; 3],
        };
        let (x, y, bias) = s.fixed();
        for i in 0..3 {
            let (a, b) = ((i + 1) % 3, (i + 2) % 3);
            e.a[i] = -(y[b] - y[a]);
            e.b[i] = x[b] - x[a];
            e.c[i] = bias[i] - e.a[i] * x[a] - e.b[i] * y[a];
        }
        e
    }

    /// `E_i(x, y)`, `x` and `y` in 1/4096 px.
    #[inline(always)]
    pub(super) fn at(&self, i: usize, x: i64, y: i64) -> i64 {
        self.a[i] * x + self.b[i] * y + self.c[i]
    }

    /// Whether triangle `s` (with these edges) may cover a sample of `tile`: false when
    /// the part of the tile inside the triangle's bounding box lies outside one of its
    /// edges, the test the tile loop applies to each block of the tile (the extremes of an
    /// edge function over a box are at its corners). A tile that fails it has every block
    /// skipped there, and every sample uncovered, so leaving the triangle out of its bin
    /// changes nothing but the time.
    #[inline]
    fn touch(&self, s: &Setup, tile: [i32; 4]) -> bool {
        let x0 = s.bbox()[0].max(tile[0]);
        let y0 = s.bbox()[1].max(tile[1]);
        let x1 = s.bbox()[2].min(tile[2]);
        let y1 = s.bbox()[3].min(tile[3]);
        if x0 >= x1 || y0 >= y1 {
            return false;
        }
        let (ox, oy) = (i64::from(x0) << SUB_BITS, i64::from(y0) << SUB_BITS);
        let wx = i64::from(x1 - x0) << SUB_BITS;
        let wy = i64::from(y1 - y0) << SUB_BITS;
        let mut inside = true;
        for i in 0..3 {
            let (a, b) = (self.a[i], self.b[i]);
            let e00 = self.at(i, ox, oy);
            inside &= e00 + (a * wx).max(0) + (b * wy).max(0) >= 0;
        }
        inside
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
