//! Mesh deformation per frame. Run with `cargo bench --bench deform`.
//!
//! - `skin_100k`: linear blend skinning of 100 000 vertices, two influences each (of 8
//!   joints), positions and normals (`Influences::apply`).
//! - `morph_100k`: two morph targets (POSITION and NORMAL) added to 100 000 vertices
//!   (`MorphTargets::apply`).
//!
//! Divide by 100 000 for the cost per vertex.

use std::hint::black_box;

use divan::Bencher;
use flipbook::{Influences, MorphTarget, MorphTargets};
use glam::{Mat4, Quat, Vec3};

fn main() {
    divan::main();
}

const N: usize = 100_000;

fn base() -> (Vec<Vec3>, Vec<Vec3>) {
    let p = (0..N)
        .map(|i| Vec3::new(i as f32 * 1e-4, (i % 97) as f32 * 0.01, 0.5))
        .collect();
    let n = (0..N)
        .map(|i| Vec3::new(0.0, (i % 2) as f32, 1.0).normalize())
        .collect();
    (p, n)
}

#[divan::bench]
fn skin_100k(b: Bencher) {
    let joints: Vec<[u16; 4]> = (0..N)
        .map(|i| [(i % 8) as u16, ((i + 1) % 8) as u16, 0, 0])
        .collect();
    let weights: Vec<[f32; 4]> = (0..N)
        .map(|i| [0.3 + (i % 5) as f32 * 0.1, 0.5, 0.0, 0.0])
        .collect();
    let inf = Influences::new(N, &[(&joints, &weights)], 8).expect("valid influences");
    let mats: Vec<Mat4> = (0..8)
        .map(|j| {
            Mat4::from_rotation_translation(
                Quat::from_rotation_z(j as f32 * 0.2),
                Vec3::splat(j as f32),
            )
        })
        .collect();
    let (p0, n0) = base();
    let (mut p, mut n) = (p0.clone(), n0.clone());
    b.bench_local(|| {
        p.copy_from_slice(&p0);
        n.copy_from_slice(&n0);
        inf.apply(black_box(&mats), &mut p, &mut n);
    });
}

#[divan::bench]
fn morph_100k(b: Bencher) {
    let target = |s: f32| MorphTarget {
        position: (0..N)
            .map(|i| Vec3::new(0.0, s * (i % 7) as f32, 0.0))
            .collect(),
        normal: (0..N).map(|_| Vec3::new(s, 0.0, 0.0)).collect(),
        tangent: Vec::new(),
    };
    let t = MorphTargets::new(N, vec![target(0.1), target(-0.2)]).expect("valid targets");
    let (p0, n0) = base();
    let (mut p, mut n) = (p0.clone(), n0.clone());
    b.bench_local(|| {
        p.copy_from_slice(&p0);
        n.copy_from_slice(&n0);
        t.apply(black_box(&[0.3, 0.6]), &mut p, &mut n, &mut []);
    });
}
