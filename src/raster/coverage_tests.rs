//! The tile rasterizer against a brute-force oracle: every sample of the image tested
//! against every triangle's edge functions in 128-bit integers, depth evaluated by the
//! formula of the tile loop, the nearer (ties: the earlier) triangle kept. The tile loop
//! skips and accepts 8×8 blocks whole and evaluates the edges in 32-bit integers where the
//! values fit and in 64-bit ones elsewhere, so random triangles from sub-pixel slivers to
//! several hundred pixels across exercise every path; the visibility buffers must be equal.

use glam::{DVec4, Vec3};
use proptest::prelude::*;

use super::bin::{prepare, tile_rect, touches, Prepared};
use super::draw::{DrawList, Triangle, Vertex, Viewport};
use super::interpolate::{perspective_weights, weights};
use super::material::Material;
use super::pipeline::visibility;
use super::samples::SamplePattern;
use super::setup::{Setup, ONE};
use super::tile::{draw_tile, BACKGROUND, TILE};
use crate::simd::{each_backend, F32s, Isa, WithIsa};

/// Whether sample `(sx, sy)` (1/4096 px) is inside `s`'s three edges, top-left rule
/// included, in 128-bit integers.
fn inside(s: &Setup, sx: i128, sy: i128) -> bool {
    (0..3).all(|i| {
        let (a, b) = ((i + 1) % 3, (i + 2) % 3);
        let (xa, ya) = (i128::from(s.x[a]), i128::from(s.y[a]));
        let (xb, yb) = (i128::from(s.x[b]), i128::from(s.y[b]));
        (xb - xa) * (sy - ya) - (yb - ya) * (sx - xa) + i128::from(s.bias[i]) >= 0
    })
}

/// The depth of `s` at offset `(ox, oy)` (1/4096 px) of pixel `(px, py)`, by the formula of
/// the tile loop.
fn depth_at(s: &Setup, px: i32, py: i32, (ox, oy): (i64, i64)) -> f32 {
    let z = (s.z0 + s.dz[0] * (px as f32 - s.origin[0])) + s.dz[1] * (py as f32 - s.origin[1]);
    z + (s.dz[0] * (ox as f32 / ONE as f32) + s.dz[1] * (oy as f32 / ONE as f32))
}

/// The sample `k` of pixel `(px, py)` in 1/4096 px.
fn sample(vp: &Viewport, px: i32, py: i32, k: usize) -> (i128, i128) {
    let (ox, oy) = vp.pattern.fixed[k];
    (
        i128::from(px) * i128::from(ONE) + i128::from(ox),
        i128::from(py) * i128::from(ONE) + i128::from(oy),
    )
}

/// The visibility buffer (triangle material per pixel and sample) by brute force.
fn oracle(draw: &mut DrawList, vp: &Viewport) -> Vec<u32> {
    let setups = prepare(draw, vp).setups;
    let (w, h, n) = (vp.width as usize, vp.height as usize, vp.pattern.len());
    let mut depth = vec![0f32; w * h * n];
    let mut ids = vec![BACKGROUND; w * h * n];
    for s in &setups {
        for py in s.bbox()[1]..s.bbox()[3] {
            for px in s.bbox()[0]..s.bbox()[2] {
                for k in 0..n {
                    let (sx, sy) = sample(vp, px, py, k);
                    let d = depth_at(s, px, py, vp.pattern.fixed[k]);
                    let o = (py as usize * w + px as usize) * n + k;
                    if inside(s, sx, sy) && d > depth[o] {
                        depth[o] = d;
                        ids[o] = s.material;
                    }
                }
            }
        }
    }
    ids
}

/// A perspective viewport of `width × height` pixels at `samples` a pixel (near 0.1, far 100).
fn viewport(width: u32, height: u32, samples: u32) -> Viewport {
    Viewport {
        width,
        height,
        near: 0.1,
        far: 100.0,
        orthographic: false,
        pattern: SamplePattern::new(samples).unwrap(),
    }
}

/// Triangles given in pixels `(x, y)` with a distance `w` each vertex; triangle `i` has
/// material `i`; two-sided, so winding does not matter.
fn draw_list(tris: &[[(f64, f64, f64); 3]], vw: u32, vh: u32) -> DrawList {
    let mut d = DrawList::default();
    for (i, t) in tris.iter().enumerate() {
        let base = d.vertices.len() as u32;
        for &(x, y, w) in t {
            let (xn, yn) = (2.0 * x / f64::from(vw) - 1.0, 1.0 - 2.0 * y / f64::from(vh));
            d.vertices.push(Vertex::new(
                DVec4::new(xn * w, yn * w, 0.0, w),
                Vec3::ZERO,
                Vec3::Z,
            ));
        }
        d.triangles.push(Triangle {
            v: [base, base + 1, base + 2],
            material: i as u32,
            cull_back: false,
        });
        d.materials.push(Material::flat(Vec3::ONE, 0.0, 1.0, true));
    }
    d
}

/// A triangle around a centre in (−40, 200) × (−40, 130) px, of size 0.3 to 400 px.
fn triangle() -> impl Strategy<Value = [(f64, f64, f64); 3]> {
    (
        -40.0f64..200.0,
        -40.0f64..130.0,
        prop_oneof![0.3f64..4.0, 4.0f64..20.0, 20.0f64..400.0],
        proptest::array::uniform3((-1.0f64..1.0, -1.0f64..1.0, 1.0f64..30.0)),
    )
        .prop_map(|(cx, cy, size, v)| v.map(|(dx, dy, w)| (cx + dx * size, cy + dy * size, w)))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]
    #[test]
    fn tile_loop_matches_brute_force(
        tris in proptest::collection::vec(triangle(), 1..24),
        samples in prop_oneof![Just(1u32), Just(4), Just(5), Just(8)],
    ) {
        let vp = viewport(160, 90, samples);
        let mut a = draw_list(&tris, vp.width, vp.height);
        let mut b = a.clone();
        let fast = visibility(&mut a, &vp);
        let slow = oracle(&mut b, &vp);
        prop_assert!(fast == slow, "visibility differs at {} samples",
            fast.iter().zip(&slow).filter(|(x, y)| x != y).count());
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// Binning leaves a triangle out of a tile of its bounding box only where no sample of
    /// the tile is inside it (128-bit test of every sample, at 8 samples a pixel).
    #[test]
    fn binning_leaves_out_only_tiles_without_covered_samples(
        tris in proptest::collection::vec(triangle(), 1..8),
    ) {
        let vp = viewport(160, 90, 8);
        let mut draw = draw_list(&tris, vp.width, vp.height);
        let p = prepare(&mut draw, &vp);
        for ty in 0..p.tiles_y {
            for tx in 0..p.tiles_x {
                let tile = tile_rect(tx, ty, &vp);
                let bin = &p.bins[ty * p.tiles_x + tx];
                for (i, s) in p.setups.iter().enumerate() {
                    let covers = (tile[1].max(s.bbox()[1])..tile[3].min(s.bbox()[3])).any(|py| {
                        (tile[0].max(s.bbox()[0])..tile[2].min(s.bbox()[2])).any(|px| {
                            (0..8).any(|k| {
                                let (sx, sy) = sample(&vp, px, py, k);
                                inside(s, sx, sy)
                            })
                        })
                    });
                    prop_assert!(
                        !covers || bin.contains(&(i as u32)),
                        "triangle {} covers tile ({}, {}) but is not in its bin", i, tx, ty
                    );
                }
            }
        }
    }
}

/// A triangle whose bounding box is the whole image but that covers only its upper-left
/// half is left out of the tiles past its diagonal, and kept in the tiles it crosses.
#[test]
fn binning_leaves_out_tiles_outside_an_edge() {
    let vp = viewport(256, 256, 4);
    let tri = [(0.0, 0.0, 1.0), (256.0, 0.0, 1.0), (0.0, 256.0, 1.0)];
    let mut draw = draw_list(&[tri], vp.width, vp.height);
    let p = prepare(&mut draw, &vp);
    let s = &p.setups[0];
    assert_eq!(s.bbox(), [0, 0, 256, 256]);
    let n = (vp.width as usize) / TILE;
    for ty in 0..n {
        for tx in 0..n {
            // Tile (tx, ty) spans [32 tx, 32 tx + 32) in x and y; the diagonal is x + y = 256.
            let binned = !p.bins[ty * p.tiles_x + tx].is_empty();
            assert_eq!(binned, tx + ty < n, "tile ({tx}, {ty})");
            assert_eq!(binned, touches(s, tile_rect(tx, ty, &vp)));
        }
    }
}

/// Side of the image of [`huge`]: the largest the renderer accepts, so that with the guard
/// band, snapped coordinates and edge functions are as large as they get.
const HUGE: u32 = crate::limits::MAX_SIDE;

/// A triangle around a centre inside a `HUGE` × `HUGE` image, from 1 px to several image
/// sides across, its vertices kept inside the guard band (1.5 image sides past each border).
fn huge_triangle() -> impl Strategy<Value = [(f64, f64, f64); 3]> {
    let side = f64::from(HUGE);
    (
        0.0..side,
        0.0..side,
        prop_oneof![1.0f64..64.0, 64.0..4096.0, 4096.0..4.0 * side],
        proptest::array::uniform3((-1.0f64..1.0, -1.0f64..1.0, 1.0f64..30.0)),
    )
        .prop_map(move |(cx, cy, size, v)| {
            let g = |c: f64| c.clamp(-1.45 * side, 2.45 * side);
            v.map(|(dx, dy, w)| (g(cx + dx * size), g(cy + dy * size), w))
        })
}

/// The visibility buffers of tiles `tiles` drawn by the tile loop of an instruction set.
#[derive(Clone)]
struct Tiles<'a, const S: usize> {
    p: &'a Prepared,
    tiles: &'a [(usize, usize)],
    vp: &'a Viewport,
    draw: &'a DrawList,
}

impl<const S: usize> WithIsa for Tiles<'_, S> {
    type Out = Vec<Vec<u32>>;
    fn run<I: Isa>(self, isa: I) -> Self::Out {
        let mut depth = vec![0f32; TILE * TILE * S];
        let mut ids = vec![BACKGROUND; TILE * TILE * S];
        let p = self.p;
        let out = self.tiles.iter().map(|&(tx, ty)| {
            let tile = tile_rect(tx, ty, self.vp);
            let bin = &p.bins[ty * p.tiles_x + tx];
            draw_tile::<S, I>(
                isa, &p.setups, bin, tile, self.vp, &mut depth, &mut ids, self.draw,
            );
            ids.clone()
        });
        out.collect()
    }
}

/// Rasterizes the tiles `tiles` of a `HUGE` × `HUGE` image with the tile loop of every
/// backend the CPU has and compares each with the per-sample test in 128-bit integers.
fn huge_tiles_match<const S: usize>(
    tris: &[[(f64, f64, f64); 3]],
    tiles: &[(usize, usize)],
) -> Result<(), TestCaseError> {
    let vp = viewport(HUGE, HUGE, S as u32);
    let mut draw = draw_list(tris, vp.width, vp.height);
    let p = prepare(&mut draw, &vp);
    let job = Tiles::<S> {
        p: &p,
        tiles,
        vp: &vp,
        draw: &draw,
    };
    let runs = each_backend("tile_loop_matches_brute_force_at_guard_band_scale", job);
    for (n, &(tx, ty)) in tiles.iter().enumerate() {
        let tile = tile_rect(tx, ty, &vp);
        let mut want_depth = vec![0f32; TILE * TILE * S];
        let mut want = vec![BACKGROUND; TILE * TILE * S];
        for (i, s) in p.setups.iter().enumerate() {
            for py in tile[1]..tile[3] {
                for px in tile[0]..tile[2] {
                    for k in 0..S {
                        let (sx, sy) = sample(&vp, px, py, k);
                        let d = depth_at(s, px, py, vp.pattern.fixed[k]);
                        let o = ((py - tile[1]) as usize * TILE + (px - tile[0]) as usize) * S + k;
                        if inside(s, sx, sy) && d > want_depth[o] {
                            want_depth[o] = d;
                            want[o] = i as u32;
                        }
                    }
                }
            }
        }
        for (name, got) in &runs {
            let ids = &got[n];
            prop_assert!(
                *ids == want,
                "{}: tile ({}, {}) differs at {} samples",
                name,
                tx,
                ty,
                ids.iter().zip(&want).filter(|(a, b)| a != b).count()
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    /// Edge functions near the largest values the guard band allows (products of
    /// coordinates up to 2^17 px in 1/4096 px), through the 64-bit path, and short edges far
    /// from the origin through the 32-bit one: the tiles the edges cross, where the blocks
    /// are partly covered.
    #[test]
    fn tile_loop_matches_brute_force_at_guard_band_scale(
        tris in proptest::collection::vec(huge_triangle(), 1..5),
        picks in proptest::collection::vec((0usize..4, 0usize..3, 0.0f64..1.0), 6),
        samples in prop_oneof![Just(1u32), Just(4), Just(8)],
    ) {
        // A point on an edge of a triangle, and its tile when it is inside the image.
        let tiles: Vec<(usize, usize)> = picks
            .iter()
            .filter_map(|&(t, e, f)| {
                let t = &tris[t % tris.len()];
                let (a, b) = (t[e], t[(e + 1) % 3]);
                let (x, y) = (a.0 + (b.0 - a.0) * f, a.1 + (b.1 - a.1) * f);
                let side = f64::from(HUGE);
                (x >= 0.0 && y >= 0.0 && x < side && y < side)
                    .then_some((x as usize / TILE, y as usize / TILE))
            })
            .collect();
        match samples {
            1 => huge_tiles_match::<1>(&tris, &tiles)?,
            4 => huge_tiles_match::<4>(&tris, &tiles)?,
            _ => huge_tiles_match::<8>(&tris, &tiles)?,
        }
    }
}

/// The perspective weights of runs at `at` of every set-up in `p`, with an instruction
/// set's eight lanes: the bits of `1/Q` and the three `μ`.
#[derive(Clone)]
struct Weights<'a> {
    setups: &'a [Setup],
    at: &'a [(i32, i32)],
}

impl WithIsa for Weights<'_> {
    type Out = Vec<u32>;
    fn run<I: Isa>(self, isa: I) -> Self::Out {
        let mut out = Vec::new();
        for s in self.setups {
            for &(px, py) in self.at {
                let (mu, inv) = weights::<I::F8>(isa.f8(), s, px as f32, py as f32 + 0.5);
                for v in [inv, mu[0], mu[1], mu[2]] {
                    v.scatter(|_, l| out.extend(l.map(f32::to_bits)));
                }
            }
        }
        out
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    /// A run's perspective weights are the same bits in every backend, and the weights of
    /// each pixel are the scalar ones of its centre, for the set-ups of random triangles
    /// (slivers to several hundred pixels, near and far).
    #[test]
    fn run_weights_are_the_same_bits_in_every_backend(
        tris in proptest::collection::vec(triangle(), 1..8),
        at in proptest::collection::vec((-50i32..250, -50i32..150), 4),
    ) {
        let vp = viewport(160, 90, 1);
        let mut draw = draw_list(&tris, vp.width, vp.height);
        let p = prepare(&mut draw, &vp);
        let job = Weights { setups: &p.setups, at: &at };
        let runs = each_backend("run_weights_are_the_same_bits_in_every_backend", job);
        for (name, got) in &runs[1..] {
            prop_assert_eq!(got, &runs[0].1, "{} against portable", name);
        }
        // Portable lanes against the scalar weights of each pixel centre: the same
        // operations on the same values (`x0 + j + ½` is exact), so the same bits.
        let mut k = 0;
        for s in &p.setups {
            for &(px, py) in &at {
                let lanes = &runs[0].1[k..k + 32];
                k += 32;
                for j in 0..8 {
                    let w = perspective_weights(s, (px + j) as f32 + 0.5, py as f32 + 0.5);
                    let mu: [u32; 3] = std::array::from_fn(|c| lanes[8 * (c + 1) + j as usize]);
                    prop_assert_eq!(mu, w.map(f32::to_bits), "pixel ({}, {})", px + j, py);
                }
            }
        }
    }
}
