use glam::Vec2;

use super::*;
use crate::texture::image::Level;
use crate::texture::ColorSpace;

/// A `w × h` checkerboard of 1-texel squares: texel `(i, j)` is white when `i + j` is even,
/// else black; the red channel also holds `i` and the green `j` (×10) so that every texel
/// is distinct.
fn checker(w: u32, h: u32) -> Texture {
    let texels = (0..h)
        .flat_map(|j| {
            (0..w).map(move |i| {
                let on = (i + j).is_multiple_of(2);
                [
                    (i * 10) as u8,
                    (j * 10) as u8,
                    if on { 255 } else { 0 },
                    255,
                ]
            })
        })
        .collect();
    Texture::from_rgba8(w, h, texels, ColorSpace::Linear)
}

fn texel(t: &Texture, i: u32, j: u32) -> [f32; 4] {
    t.fetch(0, i, j)
}

const NEAREST: Sampler = Sampler {
    wrap_s: Wrap::Repeat,
    wrap_t: Wrap::Repeat,
    mag: Filter::Nearest,
    min: Filter::Nearest,
    mip: None,
};

#[test]
fn wrap_indices() {
    let r: Vec<u32> = (-5..9).map(|i| Wrap::Repeat.index(i, 4)).collect();
    assert_eq!(r, [3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0]);
    let c: Vec<u32> = (-2..6).map(|i| Wrap::ClampToEdge.index(i, 4)).collect();
    assert_eq!(c, [0, 0, 0, 1, 2, 3, 3, 3]);
    // Mirrored: … 1 0 | 0 1 2 3 | 3 2 1 0 | 0 1 …
    let m: Vec<u32> = (-2..10).map(|i| Wrap::MirroredRepeat.index(i, 4)).collect();
    assert_eq!(m, [1, 0, 0, 1, 2, 3, 3, 2, 1, 0, 0, 1]);
    // Absurd indices never panic.
    for w in [Wrap::Repeat, Wrap::ClampToEdge, Wrap::MirroredRepeat] {
        assert!(w.index(i64::MAX / 4, 3) < 3);
        assert!(w.index(i64::MIN / 4, 3) < 3);
    }
}

#[test]
fn nearest_reads_the_texel_the_uv_falls_in() {
    let t = checker(4, 4);
    for j in 0..4 {
        for i in 0..4 {
            // Centre and just inside two corners of texel (i, j).
            for (fx, fy) in [(0.5, 0.5), (0.01, 0.01), (0.99, 0.98)] {
                let uv = Vec2::new((i as f32 + fx) / 4.0, (j as f32 + fy) / 4.0);
                assert_eq!(t.sample(&NEAREST, uv, 0.0), texel(&t, i, j), "{uv}");
            }
        }
    }
}

#[test]
fn wrap_modes_outside_the_unit_square() {
    let t = checker(4, 4);
    let with = |w: Wrap| Sampler {
        wrap_s: w,
        wrap_t: w,
        ..NEAREST
    };
    // u = 1.125 is texel 4.5 → repeat 0, clamp 3, mirror 3; u = −0.125 (texel −0.5) →
    // repeat 3, clamp 0, mirror 0.
    let uv = Vec2::new(1.125, -0.125);
    let s = |w| t.sample(&with(w), uv, 0.0);
    assert_eq!(s(Wrap::Repeat), texel(&t, 0, 3));
    assert_eq!(s(Wrap::ClampToEdge), texel(&t, 3, 0));
    assert_eq!(s(Wrap::MirroredRepeat), texel(&t, 3, 0));
    // u = 1.625 (texel 6.5): repeat 2, mirror 1.
    let uv = Vec2::new(1.625, 0.1);
    assert_eq!(t.sample(&with(Wrap::Repeat), uv, 0.0), texel(&t, 2, 0));
    assert_eq!(
        t.sample(&with(Wrap::MirroredRepeat), uv, 0.0),
        texel(&t, 1, 0)
    );
    // Different modes per axis.
    let mixed = Sampler {
        wrap_s: Wrap::ClampToEdge,
        wrap_t: Wrap::Repeat,
        ..NEAREST
    };
    assert_eq!(t.sample(&mixed, Vec2::new(7.0, 1.3), 0.0), texel(&t, 3, 1));
}

#[test]
fn bilinear_by_hand() {
    // 2 × 1 texture, linear: red 0 and 200.
    let t = Texture::from_rgba8(
        2,
        1,
        vec![[0, 0, 0, 255], [200, 0, 0, 255]],
        ColorSpace::Linear,
    );
    let lin = |w: Wrap| Sampler {
        wrap_s: w,
        wrap_t: w,
        mag: Filter::Linear,
        min: Filter::Linear,
        mip: None,
    };
    let red = |w: Wrap, u: f32| t.sample(&lin(w), Vec2::new(u, 0.5), 0.0)[0] * 255.0;
    let close = |a: f32, b: f32| (a - b).abs() < 1e-3;
    // u = 0.375: x = 0.375·2 − ½ = 0.25 → ¾·0 + ¼·200 = 50.
    assert!(close(red(Wrap::ClampToEdge, 0.375), 50.0));
    // At the texel centres exactly the texels.
    assert!(close(red(Wrap::ClampToEdge, 0.25), 0.0));
    assert!(close(red(Wrap::ClampToEdge, 0.75), 200.0));
    // u = 0: x = −½ → between texel −1 and 0, half each. Repeat: texel −1 is texel 1 → 100;
    // clamp: texel 0 twice → 0; mirror: texel −1 is texel 0 → 0.
    assert!(close(red(Wrap::Repeat, 0.0), 100.0));
    assert!(close(red(Wrap::ClampToEdge, 0.0), 0.0));
    assert!(close(red(Wrap::MirroredRepeat, 0.0), 0.0));
    // 2-D: a 2 × 2 checkerboard's blue channel at the image centre is the mean, ½.
    let c = checker(2, 2);
    let v = c.sample(&lin(Wrap::Repeat), Vec2::new(0.5, 0.5), 0.0);
    assert!((v[2] - 0.5).abs() < 1e-6, "{v:?}");
    // Off-centre in both axes: x = 0.6 − ½ = 0.1 → i = 0, a = 0.1; y = 0.8·2 − ½ = 1.1 →
    // j = 1, b = 0.1; row 2 wraps to row 0. Blue: t(0,1) = 0, t(1,1) = 1, t(0,0) = 1,
    // t(1,0) = 0, so (1−a)(1−b)·0 + a(1−b)·1 + (1−a)b·1 + ab·0 = 0.09 + 0.09 = 0.18.
    let v = c.sample(&lin(Wrap::Repeat), Vec2::new(0.3, 0.8), 0.0);
    assert!((v[2] - 0.18).abs() < 1e-5, "{v:?}");
}

/// A texture with the given solid-coloured levels (red = `level · 20`), for level selection.
fn levels(n: u32) -> Texture {
    let levels = (0..n)
        .map(|k| {
            let side = 1 << (n - 1 - k);
            Level {
                width: side,
                height: side,
                texels: vec![[(k * 20) as u8, 0, 0, 255]; (side * side) as usize],
            }
        })
        .collect();
    Texture::from_levels(levels, ColorSpace::Linear)
}

#[test]
fn lod_from_derivatives() {
    let t = levels(9); // 256 × 256
                       // One pixel steps 1/64 in u: 4 texels → λ = 2.
    assert!((t.lod(Vec2::new(1.0 / 64.0, 0.0), Vec2::new(0.0, 1.0 / 256.0)) - 2.0).abs() < 1e-6);
    // The larger of the two axes wins; the length counts both components.
    let d = 3.0 / 256.0;
    let l = t.lod(Vec2::new(0.0, 1.0 / 256.0), Vec2::new(d, d));
    assert!((l - (3.0f32 * 2f32.sqrt()).log2()).abs() < 1e-5);
    // Non-square: ρ is measured in texels of each axis.
    let wide = Texture::from_rgba8(64, 4, vec![[0; 4]; 256], ColorSpace::Linear);
    assert!((wide.lod(Vec2::new(0.0, 0.5), Vec2::new(1.0 / 64.0, 0.0)) - 1.0).abs() < 1e-6);
    assert_eq!(t.lod(Vec2::ZERO, Vec2::ZERO), f32::NEG_INFINITY);
}

#[test]
fn mip_level_selection() {
    let t = levels(9);
    let red = |s: &Sampler, l: f32| t.sample(s, Vec2::new(0.3, 0.6), l)[0] * 255.0;
    let tri = Sampler::default();
    let near_mip = Sampler {
        mip: Some(Filter::Nearest),
        ..tri
    };
    let no_mip = Sampler { mip: None, ..tri };
    let close = |a: f32, b: f32| (a - b).abs() < 1e-3;
    // Magnification and no-mip read the base level.
    assert!(close(red(&tri, -3.0), 0.0));
    assert!(close(red(&tri, 0.0), 0.0));
    assert!(close(red(&no_mip, 5.0), 0.0));
    // Trilinear: λ = 1.25 → ¾ of level 1 (20) + ¼ of level 2 (40) = 25.
    assert!(close(red(&tri, 1.25), 25.0));
    assert!(close(red(&tri, 3.0), 60.0));
    // Mip nearest: d = ⌈λ + ½⌉ − 1: λ = 1.4 → 1; 1.6 → 2; 0.4 → 0.
    assert!(close(red(&near_mip, 1.4), 20.0));
    assert!(close(red(&near_mip, 1.6), 40.0));
    assert!(close(red(&near_mip, 0.4), 0.0));
    // Past the last level (8, 1 × 1): clamped.
    assert!(close(red(&tri, 20.0), 160.0));
    assert!(close(red(&near_mip, f32::INFINITY), 160.0));
    // NaN falls back to the base level instead of panicking.
    assert!(close(red(&tri, f32::NAN), 0.0));
}

#[test]
fn minified_checkerboard_averages_to_grey() {
    // A 64 × 64 one-texel checkerboard seen from 64 texels a pixel is its mean: the 1 × 1
    // level, linear ½ (blue channel).
    let t = checker(64, 64);
    let l = t.lod(Vec2::new(1.0, 0.0), Vec2::new(0.0, 1.0));
    assert_eq!(l, 6.0);
    let v = t.sample(&Sampler::default(), Vec2::new(0.37, 0.81), l);
    assert!((v[2] - 0.5).abs() < 1.0 / 255.0, "{v:?}");
}

#[test]
fn absurd_uvs_do_not_panic() {
    let t = checker(4, 4);
    for uv in [
        Vec2::new(f32::NAN, 0.5),
        Vec2::new(f32::INFINITY, f32::NEG_INFINITY),
        Vec2::new(1e30, -1e30),
    ] {
        for s in [NEAREST, Sampler::default()] {
            let v = t.sample(&s, uv, 0.0);
            assert!(v.iter().all(|c| (0.0..=1.0).contains(c)), "{uv}: {v:?}");
        }
    }
}

#[test]
fn texture_transform_examples_of_the_extension() {
    // "The lower left quadrant of the source image, rotated clockwise 90°":
    // offset (0, 1), rotation π/2, scale ½.
    let t = UvTransform::new([0.0, 1.0], std::f32::consts::FRAC_PI_2, [0.5, 0.5]);
    let at = |u: f32, v: f32| t.apply(Vec2::new(u, v));
    let close = |a: Vec2, b: Vec2| (a - b).length() < 1e-6;
    assert!(close(at(0.0, 0.0), Vec2::new(0.0, 1.0)));
    assert!(close(at(1.0, 0.0), Vec2::new(0.0, 0.5)));
    assert!(close(at(0.0, 1.0), Vec2::new(0.5, 1.0)));
    assert!(close(at(1.0, 1.0), Vec2::new(0.5, 0.5)));
    // "Inverts the T axis": offset (0, 1), scale (1, −1).
    let flip = UvTransform::new([0.0, 1.0], 0.0, [1.0, -1.0]);
    assert!(close(
        flip.apply(Vec2::new(0.25, 0.2)),
        Vec2::new(0.25, 0.8)
    ));
    // Derivatives see only the linear part.
    assert!(close(
        t.apply_linear(Vec2::new(1.0, 0.0)),
        Vec2::new(0.0, -0.5)
    ));
    assert!(UvTransform::new([0.0; 2], 0.0, [1.0; 2]).is_identity());
    assert!(!flip.is_identity());
}

/// The call-free floor is `f32::floor` bit for bit: every float of magnitude below 2^25 on a
/// stride, around every integer up to 2^12 and the powers of two, signed zeros, the
/// specials.
#[test]
fn floor_is_std_floor_bit_for_bit() {
    let check = |x: f32| {
        assert_eq!(
            super::floor(x).to_bits(),
            x.floor().to_bits(),
            "x = {x:e} ({:#x})",
            x.to_bits()
        );
        // And `−⌊−x⌋` is `f32::ceil` (the mipmap-nearest level uses it).
        assert_eq!(
            (-super::floor(-x)).to_bits(),
            x.ceil().to_bits(),
            "ceil of {x:e}"
        );
    };
    for b in (0..0x4c00_0000u32).step_by(997) {
        check(f32::from_bits(b));
        check(-f32::from_bits(b));
    }
    for i in -4096i32..=4096 {
        let x = i as f32;
        for d in -2i32..=2 {
            check(f32::from_bits((x.to_bits() as i32 + d) as u32));
        }
    }
    for e in 0..32 {
        let p = (1u64 << e) as f32;
        for x in [p, -p, p - 0.5, -p + 0.5, p + 0.5, -p - 0.5] {
            check(x);
        }
    }
    for x in [
        0.0,
        -0.0,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::NAN,
        f32::MAX,
        f32::MIN,
        f32::MIN_POSITIVE,
        -f32::MIN_POSITIVE,
    ] {
        check(x);
    }
}

/// `floor_index` is `f32::floor` and its integer on `|x| < 2^22`, to the bit except `−0`
/// (which gives `+0`, integer 0): a sweep of bit patterns, every float near the integers
/// and half-integers up to 2^15 (where texel coordinates lie), and the range's ends.
#[test]
fn floor_index_is_floor_in_its_range() {
    let check = |x: f32| {
        let (f, i) = super::floor_index(x);
        let want = if x == 0.0 { 0.0 } else { x.floor() };
        assert_eq!(
            f.to_bits(),
            want.to_bits(),
            "x = {x:e} ({:#x})",
            x.to_bits()
        );
        assert_eq!(i, want as i32, "x = {x:e}");
    };
    let limit = 4_194_304.0f32;
    for b in (0..limit.to_bits()).step_by(257) {
        check(f32::from_bits(b));
        check(-f32::from_bits(b));
    }
    for k in -65_536i32..=65_536 {
        let x = k as f32 * 0.5;
        for d in -3i32..=3 {
            let y = f32::from_bits((x.to_bits() as i32 + d) as u32);
            if y.abs() < limit {
                check(y);
            }
        }
    }
    let below = f32::from_bits(limit.to_bits() - 1);
    for x in [
        below,
        -below,
        0.0,
        -0.0,
        f32::MIN_POSITIVE,
        -f32::MIN_POSITIVE,
    ] {
        check(x);
    }
}

mod lanes {
    use super::*;
    use crate::simd::{each_backend, Isa, Portable, WithIsa};
    use crate::texture::UvLanes;
    use proptest::prelude::*;

    /// Coordinates: ordinary, far outside the unit square, huge, and not finite.
    fn coord() -> impl Strategy<Value = f32> {
        prop_oneof![
            6 => -2.0f32..3.0,
            1 => -1e6f32..1e6,
            1 => prop::sample::select(vec![
                0.0, -0.0, 1.0, 0.5, f32::NAN, f32::INFINITY, f32::NEG_INFINITY, 1e30, -1e30,
            ]),
        ]
    }

    /// Derivatives from magnification to far minification, zero and not finite.
    fn derivative() -> impl Strategy<Value = f32> {
        prop_oneof![
            6 => (-12.0f32..4.0, any::<bool>())
                .prop_map(|(e, neg)| if neg { -e.exp2() } else { e.exp2() }),
            1 => prop::sample::select(vec![0.0, -0.0, f32::NAN, f32::INFINITY]),
        ]
    }

    fn sampler() -> impl Strategy<Value = Sampler> {
        let wrap =
            || prop::sample::select(vec![Wrap::Repeat, Wrap::ClampToEdge, Wrap::MirroredRepeat]);
        let filter = || prop::sample::select(vec![Filter::Nearest, Filter::Linear]);
        (
            wrap(),
            wrap(),
            filter(),
            filter(),
            prop::sample::select(vec![None, Some(Filter::Nearest), Some(Filter::Linear)]),
        )
            .prop_map(|(wrap_s, wrap_t, mag, min, mip)| Sampler {
                wrap_s,
                wrap_t,
                mag,
                min,
                mip,
            })
    }

    fn texture() -> impl Strategy<Value = Texture> {
        (1u32..40, 1u32..40, any::<u64>(), any::<bool>()).prop_map(|(w, h, seed, srgb)| {
            let mut x = seed | 1;
            let texels = (0..w * h)
                .map(|_| {
                    // xorshift: distinct texels without a table.
                    x ^= x << 13;
                    x ^= x >> 7;
                    x ^= x << 17;
                    x.to_le_bytes()[..4].try_into().unwrap()
                })
                .collect();
            let space = if srgb {
                ColorSpace::Srgb
            } else {
                ColorSpace::Linear
            };
            Texture::from_rgba8(w, h, texels, space)
        })
    }

    /// The sampler as it was before its level choice, wrapping and texel indices became
    /// lane loops (and the module docs' rules, step by step): branches on `λ`, `f32::floor`,
    /// and [`Wrap::index`] of the unwrapped `i64` texel indices.
    fn reference(t: &Texture, s: &Sampler, uv: Vec2, lambda: f32) -> [f32; 4] {
        let q = t.levels.len() - 1;
        let (filter, la, lb, f) = if lambda.is_nan() || lambda <= 0.0 {
            (s.mag, 0, 0, 0.0)
        } else {
            match s.mip {
                None => (s.min, 0, 0, 0.0),
                Some(Filter::Nearest) => {
                    let d = mip_nearest(lambda, q);
                    (s.min, d, d, 0.0)
                }
                Some(Filter::Linear) => {
                    let d1 = lambda.floor();
                    if d1 >= q as f32 {
                        (s.min, q, q, 0.0)
                    } else {
                        (s.min, d1 as usize, d1 as usize + 1, lambda - d1)
                    }
                }
            }
        };
        let reduce = |w: Wrap, c: f32| {
            let r = match w {
                Wrap::Repeat => c - c.floor(),
                Wrap::MirroredRepeat => c - 2.0 * (c * 0.5).floor(),
                Wrap::ClampToEdge => c.clamp(-1.0, 2.0),
            };
            if r.is_finite() {
                r
            } else {
                0.0
            }
        };
        let (ru, rv) = (reduce(s.wrap_s, uv.x), reduce(s.wrap_t, uv.y));
        let linear = filter == Filter::Linear;
        let level = |l: usize| {
            let (w, h) = (t.levels[l].width, t.levels[l].height);
            let half = if linear { 0.5 } else { 0.0 };
            let (x, y) = (ru * w as f32 - half, rv * h as f32 - half);
            let (fx, fy) = (x.floor(), y.floor());
            let (ix, iy) = (fx as i64, fy as i64);
            let tx =
                |i: i64, j: i64| Vec4::from(t.fetch(l, s.wrap_s.index(i, w), s.wrap_t.index(j, h)));
            if !linear {
                return tx(ix, iy);
            }
            let (a, b) = (x - fx, y - fy);
            let top = tx(ix, iy) + (tx(ix + 1, iy) - tx(ix, iy)) * a;
            let bottom = tx(ix, iy + 1) + (tx(ix + 1, iy + 1) - tx(ix, iy + 1)) * a;
            top + (bottom - top) * b
        };
        let a = level(la);
        if lb == la {
            a.to_array()
        } else {
            let b = level(lb);
            (a + (b - a) * f).to_array()
        }
    }

    /// Levels of detail: magnification, every level and past the last, whole numbers
    /// (level boundaries), and not finite.
    fn lambda() -> impl Strategy<Value = f32> {
        prop_oneof![
            6 => -2.0f32..8.0,
            2 => (0u32..8).prop_map(|k| k as f32),
            1 => prop::sample::select(vec![0.0, -0.0, 0.5, f32::NAN, f32::INFINITY, f32::NEG_INFINITY]),
        ]
    }

    /// Both samplers with `C` channels on lanes `l`: the AVX2 one done, and the same bits
    /// (lanes past `count` and channels left as they were given).
    #[cfg(target_arch = "x86_64")]
    fn same<const C: usize>(
        avx2: crate::simd::Avx2,
        t: &Texture,
        s: &Sampler,
        l: &UvLanes<8>,
        lambda: &[f32; 8],
        count: usize,
    ) -> Result<(), TestCaseError> {
        let (mut a, mut b) = ([[-7.0f32; 8]; C], [[-7.0f32; 8]; C]);
        let done = t.filter8(avx2, s, &l.u, &l.v, lambda, count, &mut a);
        prop_assert!(done);
        t.filter_lanes(s, &l.u, &l.v, lambda, count, &mut b);
        prop_assert_eq!(
            a.map(|c| c.map(f32::to_bits)),
            b.map(|c| c.map(f32::to_bits))
        );
        Ok(())
    }

    /// [`Texture::sample_lanes`] of three channels with an instruction set (lanes past
    /// `count` start at −7).
    #[derive(Clone, Copy)]
    struct SampleLanes<'a> {
        t: &'a Texture,
        s: &'a Sampler,
        l: &'a UvLanes<8>,
        count: usize,
    }

    impl WithIsa for SampleLanes<'_> {
        type Out = [[f32; 8]; 3];
        fn run<I: Isa>(self, isa: I) -> Self::Out {
            let mut out = [[-7.0f32; 8]; 3];
            self.t
                .sample_lanes(isa, self.s, self.l, self.count, &mut out);
            out
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(512))]

        /// The sampler gives the bits of the reference (the sampler as it was) for every
        /// sampler, size, colour space, coordinate and level of detail.
        #[test]
        fn sampler_gives_the_bits_of_the_reference(
            t in texture(),
            s in sampler(),
            uv in prop::collection::vec((coord(), coord(), lambda()), 8),
        ) {
            for &(u, v, lambda) in &uv {
                let p = Vec2::new(u, v);
                let (got, want) = (t.sample(&s, p, lambda), reference(&t, &s, p, lambda));
                prop_assert_eq!(got.map(f32::to_bits), want.map(f32::to_bits),
                    "uv {} λ {}: {:?} against {:?}", p, lambda, got, want);
            }
        }

        /// A reduced coordinate's texel indices (and linear's next ones) lie where
        /// [`Wrap::reduced_index`] is exact: `[−1, n]` (REPEAT), `[−1, 2n]` (MIRRORED_REPEAT),
        /// for every side up to the largest, nearest and linear.
        #[test]
        fn reduced_coordinates_keep_texel_indices_in_range(
            c in prop_oneof![
                4 => coord(),
                1 => any::<f32>(),
                1 => -1e-37f32..1e-37,
            ],
            n in prop_oneof![1u32..64, 1u32..=16384],
        ) {
            for w in [Wrap::Repeat, Wrap::MirroredRepeat, Wrap::ClampToEdge] {
                let r = w.reduce(c);
                for half in [0.0, 0.5] {
                    let i = floor_index(r * n as f32 - half).1;
                    let n = n as i32;
                    let top = if w == Wrap::MirroredRepeat { 2 * n } else { n };
                    // Nearest reads the first texel alone, linear the one after it too.
                    let last = if half == 0.0 { i } else { i + 1 };
                    if w != Wrap::ClampToEdge {
                        prop_assert!(-1 <= i && last <= top,
                            "{:?} c {} r {} n {} half {}: index {}", w, c, r, n, half, i);
                    }
                    for i in i..=last {
                        prop_assert_eq!(w.reduced_index(i, n), w.index(i64::from(i), n as u32) as i32);
                    }
                }
            }
        }

        /// The lane sampler gives the scalar sampler's bits, lane by lane, for every
        /// sampler, size, colour space and level of detail, and leaves lanes past `count`;
        /// with the texels pre-decoded or decoded per fetch.
        #[test]
        fn lanes_give_the_bits_of_the_scalar_sampler(
            t in texture(),
            s in sampler(),
            uv in prop::collection::vec((coord(), coord()), 8),
            d in prop::collection::vec((derivative(), derivative(), derivative(), derivative()), 8),
            count in 1usize..=8,
            predecoded in any::<bool>(),
        ) {
            // Both ways of reading texels: pre-decoded, and through the 8-bit table.
            prop_assert!(t.is_predecoded());
            let t = if predecoded { t } else { t.without_predecoded() };
            let mut l = UvLanes::<8>::ZERO;
            for j in 0..8 {
                (l.u[j], l.v[j]) = uv[j];
                (l.dudx[j], l.dvdx[j], l.dudy[j], l.dvdy[j]) = d[j];
            }
            let job = SampleLanes { t: &t, s: &s, l: &l, count };
            let runs = each_backend("lanes_give_the_bits_of_the_scalar_sampler", job);
            for (name, out) in &runs[1..] {
                prop_assert_eq!(out.map(|c| c.map(f32::to_bits)), runs[0].1.map(|c| c.map(f32::to_bits)),
                    "{} against portable", name);
            }
            let out = runs[0].1;
            for j in 0..8 {
                let p = Vec2::new(l.u[j], l.v[j]);
                let lambda = t.lod(Vec2::new(l.dudx[j], l.dvdx[j]), Vec2::new(l.dudy[j], l.dvdy[j]));
                let want = t.sample(&s, p, lambda);
                for c in 0..3 {
                    if j < count {
                        prop_assert_eq!(out[c][j].to_bits(), want[c].to_bits(),
                            "lane {} channel {}: uv {} λ {}", j, c, p, lambda);
                    } else {
                        prop_assert_eq!(out[c][j], -7.0);
                    }
                }
            }
        }

        /// Pre-decoded texels and texels decoded per fetch through the 8-bit table give
        /// the same samples, to the bit, for every sampler, size and colour space.
        #[test]
        fn predecoded_texels_sample_as_the_table_does(
            t in texture(),
            s in sampler(),
            uv in prop::collection::vec((coord(), coord()), 8),
            d in prop::collection::vec((derivative(), derivative(), derivative(), derivative()), 8),
        ) {
            let table = t.without_predecoded();
            prop_assert!(t.is_predecoded() && !table.is_predecoded());
            let mut l = UvLanes::<8>::ZERO;
            for j in 0..8 {
                (l.u[j], l.v[j]) = uv[j];
                (l.dudx[j], l.dvdx[j], l.dudy[j], l.dvdy[j]) = d[j];
            }
            let (mut a, mut b) = ([[0.0f32; 8]; 4], [[0.0f32; 8]; 4]);
            t.sample_lanes(Portable, &s, &l, 8, &mut a);
            table.sample_lanes(Portable, &s, &l, 8, &mut b);
            prop_assert_eq!(a.map(|c| c.map(f32::to_bits)), b.map(|c| c.map(f32::to_bits)));
        }

        /// The AVX2 lane sampler gives the portable lane sampler's bits in every lane
        /// below `count`, and leaves the others, for every sampler, size (up to 12 levels,
        /// both halves of its level tables; sides that are all powers of two, where REPEAT
        /// wraps by a mask), colour space, coordinate and derivative, with three channels
        /// and with four.
        #[test]
        #[cfg(target_arch = "x86_64")]
        fn avx2_lanes_give_the_bits_of_the_portable_lanes(
            t in prop_oneof![3 => texture(), 1 => strip(), 1 => power_of_two()],
            s in sampler(),
            uv in prop::collection::vec((coord(), coord()), 8),
            d in prop::collection::vec((derivative(), derivative(), derivative(), derivative()), 8),
            count in 0usize..=8,
        ) {
            let Some(avx2) = crate::simd::Avx2::detect() else {
                return Ok(());
            };
            let mut l = UvLanes::<8>::ZERO;
            for j in 0..8 {
                (l.u[j], l.v[j]) = uv[j];
                (l.dudx[j], l.dvdx[j], l.dudy[j], l.dvdy[j]) = d[j];
            }
            let lambda = t.lod_lanes(&l, count);
            same::<4>(avx2, &t, &s, &l, &lambda, count)?;
            same::<3>(avx2, &t, &s, &l, &lambda, count)?;
            // A texture decoded per fetch is left to the portable sampler.
            let mut a3 = [[-7.0f32; 8]; 3];
            let done = t
                .without_predecoded()
                .filter8(avx2, &s, &l.u, &l.v, &lambda, count, &mut a3);
            prop_assert!(!done);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(512))]

        /// The same as the test above for the lanes of a run of pixels: coordinates a small
        /// step apart and one set of derivatives, so that the lanes mostly share a level
        /// and a footprint shape (the AVX2 sampler's shared-offset path), and the steps
        /// cross texel and wrap boundaries between lanes (where a lane's shape differs).
        #[test]
        #[cfg(target_arch = "x86_64")]
        fn avx2_lanes_of_a_run_give_the_bits_of_the_portable_lanes(
            t in prop_oneof![3 => texture(), 1 => strip(), 1 => power_of_two()],
            s in sampler(),
            (u0, v0) in (coord(), coord()),
            (du, dv) in prop_oneof![
                3 => (-0.01f32..0.01, -0.01f32..0.01),
                1 => (-0.3f32..0.3, -0.3f32..0.3),
            ],
            d in (derivative(), derivative(), derivative(), derivative()),
            count in 0usize..=8,
        ) {
            let Some(avx2) = crate::simd::Avx2::detect() else {
                return Ok(());
            };
            let mut l = UvLanes::<8>::ZERO;
            for j in 0..8 {
                (l.u[j], l.v[j]) = (u0 + du * j as f32, v0 + dv * j as f32);
                (l.dudx[j], l.dvdx[j], l.dudy[j], l.dvdy[j]) = d;
            }
            let lambda = t.lod_lanes(&l, count);
            same::<4>(avx2, &t, &s, &l, &lambda, count)?;
            same::<3>(avx2, &t, &s, &l, &lambda, count)?;
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2048))]

        /// The AVX2 level of detail gives the portable lanes' bits (`rho2` and `log2`) for
        /// every derivative, any bit pattern included (subnormal, huge, NaN), and 0 past
        /// `count`.
        #[test]
        #[cfg(target_arch = "x86_64")]
        fn avx2_level_of_detail_gives_the_bits_of_the_portable_one(
            side in (1u32..=16384, 1u32..=16384),
            d in prop::collection::vec(prop_oneof![2 => derivative(), 1 => any::<f32>()], 32),
            count in 0usize..=8,
        ) {
            let Some(avx2) = crate::simd::Avx2::detect() else {
                return Ok(());
            };
            let t = Texture::from_levels(
                vec![Level { width: side.0, height: side.1, texels: Vec::new() }],
                ColorSpace::Linear,
            );
            let mut l = UvLanes::<8>::ZERO;
            for j in 0..8 {
                (l.dudx[j], l.dvdx[j], l.dudy[j], l.dvdy[j]) = (d[4 * j], d[4 * j + 1], d[4 * j + 2], d[4 * j + 3]);
            }
            let got = t.lod8(avx2, [&l.dudx, &l.dvdx, &l.dudy, &l.dvdy], count);
            let want = t.lod_lanes(&l, count);
            for j in 0..8 {
                // NaN lanes agree as NaN (their payloads may differ; every NaN λ reads
                // the base level alike).
                prop_assert!(got[j].to_bits() == want[j].to_bits() || (got[j].is_nan() && want[j].is_nan()),
                    "lane {}: {} against {}", j, got[j], want[j]);
            }
        }
    }

    /// `n` texels, each the top half of a multiplicative hash of its index plus `seed`.
    fn hashed_texels(n: u32, seed: u64) -> Vec<[u8; 4]> {
        (0..u64::from(n))
            .map(|k| ((k + seed).wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 32) as u32)
            .map(u32::to_le_bytes)
            .collect()
    }

    /// Sides `2^a × 2^b` up to 256, the mip chain's sides powers of two as well.
    fn power_of_two() -> impl Strategy<Value = Texture> {
        (0u32..=8, 0u32..=8, any::<u64>(), any::<bool>()).prop_map(|(a, b, seed, srgb)| {
            let (w, h) = (1 << a, 1 << b);
            let texels = hashed_texels(w * h, seed);
            let space = if srgb {
                ColorSpace::Srgb
            } else {
                ColorSpace::Linear
            };
            let t = Texture::from_rgba8(w, h, texels, space);
            assert!(t.decoded_levels().is_some_and(|(_, tables)| tables.pow2));
            t
        })
    }

    /// Wide or tall strips of 9 to 12 levels.
    fn strip() -> impl Strategy<Value = Texture> {
        (256u32..2100, 1u32..4, any::<bool>(), any::<u64>()).prop_map(
            |(long, short, wide, seed)| {
                let (w, h) = if wide { (long, short) } else { (short, long) };
                Texture::from_rgba8(w, h, hashed_texels(w * h, seed), ColorSpace::Srgb)
            },
        )
    }
}

/// [`Wrap::reduced_index`] is [`Wrap::index`] on the whole of the ranges a reduced
/// coordinate leads to (`[−1, n]` for REPEAT, `[−1, 2n]` for MIRRORED_REPEAT; any index for
/// CLAMP_TO_EDGE), for sides 1 to 300 and some large ones.
#[test]
fn reduced_index_is_wrap_index_on_its_range() {
    for n in (1..=300).chain([1023, 1024, 1025, 4096, 16383, 16384]) {
        let m = n as i32;
        for i in -1..=m {
            assert_eq!(
                Wrap::Repeat.reduced_index(i, m),
                Wrap::Repeat.index(i64::from(i), n) as i32,
                "REPEAT {i} of {n}"
            );
        }
        for i in -1..=2 * m {
            let w = Wrap::MirroredRepeat;
            assert_eq!(
                w.reduced_index(i, m),
                w.index(i64::from(i), n) as i32,
                "MIRRORED {i} of {n}"
            );
        }
        for i in -3 * m..=3 * m {
            let w = Wrap::ClampToEdge;
            assert_eq!(
                w.reduced_index(i, m),
                w.index(i64::from(i), n) as i32,
                "CLAMP {i} of {n}"
            );
        }
    }
}

/// `log2` against the closed form in `f64`: exact at every power of two (subnormal ones
/// too), within 3 units in the last place of the result everywhere (a geometric sweep
/// over every binade, and random bit patterns), and the special values.
#[test]
fn log2_is_exact_at_powers_of_two_and_within_three_ulps() {
    use super::log2;
    for k in -149i32..=127 {
        let p = if k < -126 {
            f32::from_bits(1 << (k + 149))
        } else {
            f32::from_bits(((k + 127) as u32) << 23)
        };
        assert_eq!(log2(p), k as f32, "2^{k}");
    }
    let ulps = |x: f32| {
        let (got, want) = (f64::from(log2(x)), f64::from(x).log2());
        let ulp = if want == 0.0 {
            f64::from(f32::MIN_POSITIVE)
        } else {
            2f64.powi(want.abs().log2().floor() as i32 - 23)
        };
        (got - want).abs() / ulp
    };
    let mut worst = 0.0f64;
    let mut x = f32::from_bits(1);
    while x < f32::MAX / 1.001 {
        worst = worst.max(ulps(x));
        x = (x * 1.000_37).max(f32::from_bits(x.to_bits() + 1));
    }
    let mut state = 0x2545_f491_4f6c_dd1du64;
    for _ in 0..200_000 {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        let x = f32::from_bits((state >> 33) as u32 & 0x7f7f_ffff);
        worst = worst.max(ulps(x));
    }
    // Near 1 the result is small and its last place tiny: the sweep passes through there.
    for k in 1..2000 {
        worst = worst.max(ulps(1.0 + k as f32 * f32::EPSILON));
        worst = worst.max(ulps(1.0 - k as f32 * f32::EPSILON / 2.0));
    }
    assert!(worst <= 3.0, "worst error {worst} ulps");
    assert_eq!(log2(0.0), f32::NEG_INFINITY);
    assert_eq!(log2(-0.0), f32::NEG_INFINITY);
    assert_eq!(log2(f32::INFINITY), f32::INFINITY);
    assert!(log2(f32::NAN).is_nan() && log2(-1.0).is_nan());
}
