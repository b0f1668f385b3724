//! The SIMD batch against the scalar Blinn-Phong, its oracle: random surfaces, eyes, lights
//! and materials; every channel within one 8-bit level.

use glam::Vec3;
use proptest::prelude::*;

use super::batch::SETS;
use super::*;
use crate::raster::{Material, PunctualLight};
use crate::simd::{each_backend, Isa, WithIsa, L, LANES};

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

/// Shades `surfaces` through [`Batch`]es of an instruction set's group (full batches, and
/// the last one partial), one pixel each: the bits of the colours.
#[derive(Clone)]
struct Flush<'a> {
    surfaces: &'a [Surface],
    sh: &'a Shading,
}

impl WithIsa for Flush<'_> {
    type Out = Vec<[u32; 3]>;
    fn run<I: Isa>(self, isa: I) -> Self::Out {
        let mut acc = vec![[0.0f32; 3]; self.surfaces.len()];
        let full = I::GROUP * LANES;
        for (c, chunk) in self.surfaces.chunks(full).enumerate() {
            let mut batch = Batch::new();
            for (i, s) in chunk.iter().enumerate() {
                batch.push(s, c * full + i, 1.0);
            }
            batch.flush(isa, self.sh, &mut acc, &Default::default());
        }
        acc.iter().map(|c| c.map(f32::to_bits)).collect()
    }
}

/// Four sets shaded one at a time, as two pairs, and as four side by side: the bits of
/// each.
#[derive(Clone)]
struct Sets<'a> {
    sets: &'a [Lanes; 4],
    used: [usize; 4],
    sh: &'a Shading,
}

type Colours = [[L; 3]; 4];

impl WithIsa for Sets<'_> {
    type Out = [Colours; 3];
    fn run<I: Isa>(self, isa: I) -> Self::Out {
        let (s, u, sh) = (self.sets, self.used, self.sh);
        let one = std::array::from_fn(|k| shade_lanes(isa, &s[k], u[k], sh));
        let [a, b] = shade_lanes2(isa, [&s[0], &s[1]], [u[0], u[1]], sh);
        let [c, d] = shade_lanes2(isa, [&s[2], &s[3]], [u[2], u[3]], sh);
        let four = shade_lanes4(isa, s.each_ref(), u, sh);
        [one, [a, b, c, d], four]
    }
}

proptest! {
    /// Every backend the CPU has shades a batch to the same bits, and within one 8-bit
    /// level of the scalar oracle, [`blinn_phong`].
    #[test]
    fn simd_batch_matches_scalar_blinn_phong(
        mut surfaces in prop::collection::vec(surface(), 1..=SETS * LANES + 3),
        same_exponent in any::<bool>(),
        zero_normal in prop::option::of(0..LANES),
        sh in shading(),
    ) {
        // Half the batches share one whole exponent: the lane-parallel squaring path.
        if same_exponent {
            let e = surfaces[0].shininess.round().max(1.0);
            for s in &mut surfaces {
                s.shininess = e;
            }
        }
        // A zero normal is normalised to 0.
        if let Some(i) = zero_normal.filter(|&i| i < surfaces.len()) {
            surfaces[i].normal = Vec3::ZERO;
        }
        let runs = each_backend(
            "simd_batch_matches_scalar_blinn_phong",
            Flush { surfaces: &surfaces, sh: &sh },
        );
        for (name, got) in &runs[1..] {
            prop_assert_eq!(got, &runs[0].1, "{} against portable", name);
        }
        for (i, s) in surfaces.iter().enumerate() {
            let got = runs[0].1[i].map(f32::from_bits);
            let want = blinn_phong(s, &sh);
            for c in 0..3 {
                let (got, want) = (level(got[c]), level(want[c]));
                prop_assert!(
                    (got - want).abs() <= 1,
                    "lane {i} channel {c}: SIMD {got}, scalar {want}; {s:?}"
                );
            }
        }
    }

    /// One set, two side by side and four side by side give each set its own colours, in
    /// every backend, bit for bit: random sets, the last one often without a used lane (an
    /// edge-pixel batch of 17 to 24 lanes), with a fractional exponent no used lane has.
    #[test]
    fn sets_side_by_side_shade_as_one_at_a_time(
        surfaces in prop::collection::vec(surface(), 4 * LANES),
        used in [1..=LANES, 1..=LANES, 1..=LANES, 0..=LANES],
        sh in shading(),
    ) {
        let mut sets = [Lanes::new(); 4];
        for (k, chunk) in surfaces.chunks(LANES).enumerate() {
            let mut b = Batch::new();
            for (i, s) in chunk.iter().enumerate() {
                b.push(s, i, 1.0);
            }
            sets[k] = b.lanes[0];
        }
        if used[3] == 0 {
            sets[3].shininess = [0.5; LANES];
        }
        let bits = |c: &Colours, k: usize| -> Vec<u32> {
            (0..3).flat_map(|ch| c[k][ch][..used[k]].iter().map(|v| v.to_bits())).collect()
        };
        let runs = each_backend(
            "sets_side_by_side_shade_as_one_at_a_time",
            Sets { sets: &sets, used, sh: &sh },
        );
        let base = &runs[0].1[0];
        for (name, [one, two, four]) in &runs {
            for k in 0..4 {
                prop_assert_eq!(bits(one, k), bits(base, k), "{} one set, set {}", name, k);
                prop_assert_eq!(bits(two, k), bits(base, k), "{} pairs, set {}", name, k);
                prop_assert_eq!(bits(four, k), bits(base, k), "{} four, set {}", name, k);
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
    batch.flush(crate::simd::Portable, &sh, &mut acc, &Default::default());
    for c in 0..3 {
        assert!((acc[0][c] - 0.75 * m.color[c]).abs() < 1e-6);
    }
}
