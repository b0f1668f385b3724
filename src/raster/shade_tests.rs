//! The SIMD batch against the scalar Blinn-Phong, its oracle: random surfaces, eyes, lights
//! and materials; every channel within one 8-bit level.

use glam::Vec3;
use proptest::prelude::*;

use super::*;
use crate::raster::{Material, PunctualLight};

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

/// TOML-like surfaces (`kd = 1`, `km = 0`) and glTF-like ones (metallic terms, emission,
/// the `N·L` weight).
fn surface() -> impl Strategy<Value = Surface> {
    (
        (vec3(5.0), direction(), colour()),
        (0.0f32..1.0, shininess(), prop::bool::weighted(0.1)),
        prop::option::weighted(0.5, (0.0f32..1.0, 0.0f32..2.0, colour())),
    )
        .prop_map(
            |((position, normal, color), (ks, shininess, unlit), gltf)| {
                let m = Material::flat(color, ks, shininess, unlit);
                let mut s = Surface::flat(position, normal, &m);
                if let Some((kd, km, emit)) = gltf {
                    s.kd = kd;
                    s.km = km;
                    s.emit = emit * 0.3;
                    s.spec_cosine = true;
                }
                s
            },
        )
}

fn light() -> impl Strategy<Value = PunctualLight> {
    prop_oneof![
        (direction(), colour()).prop_map(|(d, c)| PunctualLight::directional(d, c)),
        (vec3(6.0), colour(), prop::option::of(1.0f32..20.0))
            .prop_map(|(p, c, r)| PunctualLight::point(p, c * 10.0, r)),
        (vec3(6.0), direction(), colour(), 0.0f32..0.5, 0.6f32..1.5).prop_map(
            |(p, d, c, inner, outer)| PunctualLight::spot(p, d, c * 10.0, None, inner, outer)
        ),
    ]
}

fn shading() -> impl Strategy<Value = Shading> {
    (
        vec3(10.0),
        0.0f32..1.0,
        prop::collection::vec(light(), 0..=3),
    )
        .prop_map(|(eye, ambient, lights)| Shading {
            eye,
            ambient,
            lights,
            background: Vec3::ZERO,
            srgb: false,
        })
}

/// `round(255 · c)` of a channel in [0, 1].
fn level(c: f32) -> i32 {
    (c.clamp(0.0, 1.0) * 255.0).round() as i32
}

proptest! {
    #[test]
    fn simd_batch_matches_scalar_blinn_phong(
        mut surfaces in prop::collection::vec(surface(), 1..=SETS * LANES),
        same_exponent in any::<bool>(),
        sh in shading(),
    ) {
        // Half the batches share one whole exponent: the lane-parallel squaring path.
        if same_exponent {
            let e = surfaces[0].shininess.round().max(1.0);
            for s in &mut surfaces {
                s.shininess = e;
            }
        }
        let mut batch = Batch::new();
        for (i, s) in surfaces.iter().enumerate() {
            batch.push(s, i, 1.0);
        }
        let mut acc = vec![[0.0f32; 3]; surfaces.len()];
        batch.flush::<true>(&sh, &mut acc, &Default::default());
        // The AVX2 and baseline instances' batches hold two sets, the AVX-512 one's four:
        // the same colours, bit for bit, where both hold the lanes.
        if surfaces.len() <= 2 * LANES {
            let mut pair = Batch::new();
            for (i, s) in surfaces.iter().enumerate() {
                pair.push(s, i, 1.0);
            }
            let mut two = vec![[0.0f32; 3]; surfaces.len()];
            pair.flush::<false>(&sh, &mut two, &Default::default());
            let bits = |v: &[[f32; 3]]| v.iter().map(|c| c.map(f32::to_bits)).collect::<Vec<_>>();
            prop_assert_eq!(bits(&two), bits(&acc));
        }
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
    let m = Material::flat(Vec3::new(0.2, 0.4, 0.8), 0.5, 32.0, true);
    let s = Surface::flat(Vec3::ZERO, Vec3::Z, &m);
    let sh = Shading {
        eye: Vec3::Z,
        ambient: 0.1,
        lights: vec![],
        background: Vec3::ZERO,
        srgb: false,
    };
    let mut batch = Batch::new();
    batch.push(&s, 0, 0.25);
    batch.push(&s, 0, 0.5);
    let mut acc = vec![[0.0f32; 3]];
    batch.flush::<false>(&sh, &mut acc, &Default::default());
    for c in 0..3 {
        assert!((acc[0][c] - 0.75 * m.color[c]).abs() < 1e-6);
    }
}

proptest! {
    /// The AVX2 kernel, and the AVX-512 one where the CPU has it, give the bits of the
    /// portable one: random batches, mixed or shared exponents, all light kinds, unlit
    /// lanes, and zero normals (normalised to 0).
    #[test]
    fn avx2_kernel_matches_the_portable_one_bit_for_bit(
        mut surfaces in prop::collection::vec(surface(), 1..=LANES),
        same_exponent in any::<bool>(),
        zero_normal in prop::option::of(0..LANES),
        sh in shading(),
    ) {
        #[cfg(target_arch = "x86_64")]
        {
            if !std::arch::is_x86_feature_detected!("avx2") {
                eprintln!("skipped: this CPU has no AVX2");
                return Ok(());
            }
            if same_exponent {
                let e = surfaces[0].shininess.round().max(1.0);
                for s in &mut surfaces {
                    s.shininess = e;
                }
            }
            if let Some(i) = zero_normal.filter(|&i| i < surfaces.len()) {
                surfaces[i].normal = Vec3::ZERO;
            }
            let mut batch = Batch::new();
            for (i, s) in surfaces.iter().enumerate() {
                batch.push(s, i, 1.0);
            }
            let used = surfaces.len();
            let want = shade_lanes_portable(&batch.lanes[0], used, &sh);
            #[allow(unsafe_code)]
            // SAFETY: the CPU has AVX2 (checked above).
            let got = unsafe { avx2::shade_lanes(&batch.lanes[0], used, &sh) };
            for c in 0..3 {
                for i in 0..used {
                    prop_assert_eq!(got[c][i].to_bits(), want[c][i].to_bits(),
                        "lane {} channel {}: {:?}", i, c, surfaces[i]);
                }
            }
            // Two sets side by side: this batch, and it reversed (another exponent in lane
            // 0 unless they share one), give each its own colours.
            let mut other = Batch::new();
            for (i, s) in surfaces.iter().rev().enumerate() {
                other.push(s, i, 1.0);
            }
            let want2 = shade_lanes_portable(&other.lanes[0], used, &sh);
            #[allow(unsafe_code)]
            // SAFETY: the CPU has AVX2 (checked above).
            let [a, b] = unsafe { avx2::shade_lanes2([&batch.lanes[0], &other.lanes[0]], [used, used], &sh) };
            for c in 0..3 {
                for i in 0..used {
                    prop_assert_eq!(a[c][i].to_bits(), want[c][i].to_bits(), "pair, first set");
                    prop_assert_eq!(b[c][i].to_bits(), want2[c][i].to_bits(), "pair, second set");
                }
            }
            // Four sets (the second pair reversed), the last with no used lane (an edge-pixel
            // batch of 17 to 24 lanes): through the dispatch, and so with AVX-512 where the
            // CPU has it, each used set gets its own colours.
            // (A fractional exponent there, which no used lane is raised to.)
            let unused = Lanes { shininess: [0.5; LANES], ..Lanes::new() };
            let (sets, four) = (
                [&batch.lanes[0], &other.lanes[0], &other.lanes[0], &unused],
                [used, used, used, 0],
            );
            let want4 = [&want, &want2, &want2];
            let got4 = shade_lanes4(sets, four, &sh);
            for (k, want) in want4.iter().enumerate() {
                for c in 0..3 {
                    for i in 0..used {
                        prop_assert_eq!(got4[k][c][i].to_bits(), want[c][i].to_bits(),
                            "four sets, set {}", k);
                    }
                }
            }
            // The same pair in one 512-bit register, where the CPU has AVX-512.
            if crate::raster::cpu::avx512_detected() {
                #[allow(unsafe_code)]
                // SAFETY: the CPU has AVX2 and AVX-512 F, BW, DQ, VL (checked above).
                let [a, b] = unsafe {
                    avx512::shade_lanes2([&batch.lanes[0], &other.lanes[0]], [used, used], &sh)
                };
                for c in 0..3 {
                    for i in 0..used {
                        prop_assert_eq!(a[c][i].to_bits(), want[c][i].to_bits(), "512, first set");
                        prop_assert_eq!(b[c][i].to_bits(), want2[c][i].to_bits(), "512, second set");
                    }
                }
            } else {
                eprintln!("AVX-512 kernel skipped: this CPU lacks one of AVX-512 F, BW, DQ, VL");
            }
        }
    }
}
