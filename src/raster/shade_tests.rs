//! The SIMD batch against the scalar Blinn-Phong, its oracle: random surfaces, eyes, lights
//! and materials; every channel within one 8-bit level.

use glam::Vec3;
use proptest::prelude::*;

use super::*;

fn vec3(r: f32) -> impl Strategy<Value = Vec3> {
    [-r..r, -r..r, -r..r].prop_map(Vec3::from)
}

fn colour() -> impl Strategy<Value = Vec3> {
    [0.0f32..1.0, 0.0f32..1.0, 0.0f32..1.0].prop_map(Vec3::from)
}

/// A non-degenerate direction, not normalised (shading must renormalise it).
fn direction() -> impl Strategy<Value = Vec3> {
    (vec3(1.0), 0.1f32..3.0)
        .prop_filter("not near zero", |(v, _)| v.length() > 0.05)
        .prop_map(|(v, s)| v * s)
}

/// Whole exponents (the squaring path) and fractional ones (`powf`).
fn shininess() -> impl Strategy<Value = f32> {
    prop_oneof![(1u32..=256).prop_map(|e| e as f32), 0.5f32..300.0]
}

fn material() -> impl Strategy<Value = Material> {
    (
        colour(),
        0.0f32..1.0,
        shininess(),
        prop::bool::weighted(0.1),
    )
        .prop_map(|(color, ks, shininess, unlit)| Material {
            color,
            ks,
            shininess,
            unlit,
        })
}

fn surface() -> impl Strategy<Value = Surface> {
    (vec3(5.0), direction(), material()).prop_map(|(position, normal, material)| Surface {
        position,
        normal,
        material,
    })
}

fn shading() -> impl Strategy<Value = Shading> {
    (
        vec3(10.0),
        0.0f32..1.0,
        prop::collection::vec((direction(), colour()), 0..=3),
    )
        .prop_map(|(eye, ambient, lights)| Shading {
            eye,
            ambient,
            lights: lights
                .into_iter()
                .map(|(l, c)| (l.normalize(), c))
                .collect(),
            background: Vec3::ZERO,
        })
}

/// `round(255 · c)` of a channel in [0, 1].
fn level(c: f32) -> i32 {
    (c.clamp(0.0, 1.0) * 255.0).round() as i32
}

proptest! {
    #[test]
    fn simd_batch_matches_scalar_blinn_phong(
        mut surfaces in prop::collection::vec(surface(), 1..=LANES),
        same_exponent in any::<bool>(),
        sh in shading(),
    ) {
        // Half the batches share one whole exponent: the lane-parallel squaring path.
        if same_exponent {
            let e = surfaces[0].material.shininess.round().max(1.0);
            for s in &mut surfaces {
                s.material.shininess = e;
            }
        }
        let mut batch = Batch::new();
        for (i, s) in surfaces.iter().enumerate() {
            batch.push(s, i, 1.0);
        }
        let mut acc = vec![[0.0f32; 3]; surfaces.len()];
        batch.flush(&sh, &mut acc);
        for (i, s) in surfaces.iter().enumerate() {
            let want = blinn_phong(s, &sh);
            for c in 0..3 {
                let (got, want) = (level(acc[i][c]), level(want[c]));
                prop_assert!(
                    (got - want).abs() <= 1,
                    "lane {i} channel {c}: SIMD {got}, scalar {want}; {s:?}"
                );
            }
        }
    }
}

#[test]
fn weights_scale_the_shaded_colour_into_the_accumulator() {
    // An unlit surface adds exactly weight · colour; two pushes to one pixel add up.
    let m = Material {
        color: Vec3::new(0.2, 0.4, 0.8),
        ks: 0.5,
        shininess: 32.0,
        unlit: true,
    };
    let s = Surface {
        position: Vec3::ZERO,
        normal: Vec3::Z,
        material: m,
    };
    let sh = Shading {
        eye: Vec3::Z,
        ambient: 0.1,
        lights: vec![],
        background: Vec3::ZERO,
    };
    let mut batch = Batch::new();
    batch.push(&s, 0, 0.25);
    batch.push(&s, 0, 0.5);
    let mut acc = vec![[0.0f32; 3]];
    batch.flush(&sh, &mut acc);
    for c in 0..3 {
        assert!((acc[0][c] - 0.75 * m.color[c]).abs() < 1e-6);
    }
}
