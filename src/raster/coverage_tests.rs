//! The tile rasterizer against a brute-force oracle: every sample of the image tested
//! against every triangle's edge functions in 128-bit integers, depth evaluated by the
//! formula of the tile loop, the nearer (ties: the earlier) triangle kept. The tile loop
//! skips and accepts 8×8 blocks whole and evaluates the edges in 32-bit integers where the
//! values fit and in 64-bit ones elsewhere, so random triangles from sub-pixel slivers to
//! several hundred pixels across exercise every path; the visibility buffers must be equal.

use glam::{DVec4, Vec3};
use proptest::prelude::*;

use super::draw::{DrawList, Triangle, Vertex, Viewport};
use super::material::Material;
use super::pipeline::visibility;
use super::samples::SamplePattern;
use super::setup::ONE;
use super::tile::{prepare, BACKGROUND};

/// The visibility buffer (triangle material per pixel and sample) by brute force.
fn oracle(draw: &mut DrawList, vp: &Viewport) -> Vec<u32> {
    let setups = prepare(draw, vp).setups;
    let (w, h, n) = (vp.width as usize, vp.height as usize, vp.pattern.len());
    let mut depth = vec![0f32; w * h * n];
    let mut ids = vec![BACKGROUND; w * h * n];
    for s in &setups {
        for py in s.bbox[1]..s.bbox[3] {
            for px in s.bbox[0]..s.bbox[2] {
                let z = (s.z[0] + s.dz[0] * (px as f32 - s.origin[0]))
                    + s.dz[1] * (py as f32 - s.origin[1]);
                for (k, &(ox, oy)) in vp.pattern.fixed.iter().enumerate() {
                    let (sx, sy) = (
                        i128::from(px) * i128::from(ONE) + i128::from(ox),
                        i128::from(py) * i128::from(ONE) + i128::from(oy),
                    );
                    let inside = (0..3).all(|i| {
                        let (a, b) = ((i + 1) % 3, (i + 2) % 3);
                        let (xa, ya) = (i128::from(s.x[a]), i128::from(s.y[a]));
                        let (xb, yb) = (i128::from(s.x[b]), i128::from(s.y[b]));
                        (xb - xa) * (sy - ya) - (yb - ya) * (sx - xa) + i128::from(s.bias[i]) >= 0
                    });
                    let d = z
                        + (s.dz[0] * (ox as f32 / ONE as f32) + s.dz[1] * (oy as f32 / ONE as f32));
                    let o = (py as usize * w + px as usize) * n + k;
                    if inside && d > depth[o] {
                        depth[o] = d;
                        ids[o] = s.material;
                    }
                }
            }
        }
    }
    ids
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
        let vp = Viewport {
            width: 160,
            height: 90,
            near: 0.1,
            far: 100.0,
            orthographic: false,
            pattern: SamplePattern::new(samples).unwrap(),
        };
        let mut a = draw_list(&tris, vp.width, vp.height);
        let mut b = a.clone();
        let fast = visibility(&mut a, &vp);
        let slow = oracle(&mut b, &vp);
        prop_assert!(fast == slow, "visibility differs at {} samples",
            fast.iter().zip(&slow).filter(|(x, y)| x != y).count());
    }
}
