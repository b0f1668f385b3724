//! Tests of `compare.rs`.

use super::*;
use proptest::prelude::*;

fn rgb(w: u32, h: u32, f: impl Fn(u32, u32) -> [u8; 3]) -> Image {
    Image::from_fn_rgb(w, h, f)
}

/// A smooth gradient: no two neighbours equal, like a rendered background.
fn gradient(x: u32, y: u32) -> [u8; 3] {
    [(40 + 3 * x) as u8, (60 + 2 * y) as u8, (120 + x + y) as u8]
}

fn px(img: &Image, x: u32, y: u32) -> [u8; 3] {
    let i = ((y * img.width + x) * 3) as usize;
    [img.pixels[i], img.pixels[i + 1], img.pixels[i + 2]]
}

fn diff(a: &Image, b: &Image, tol: &Tolerance) -> (PixelDiff, Image) {
    let (d, img) = compare_images(a, b, tol, true).unwrap();
    (d, img.unwrap())
}

/// A vertical edge between black (left) and white (right) at x = `edge` (in pixels),
/// each pixel the exact coverage of its square.
fn edge(edge: f64) -> Image {
    rgb(12, 6, |x, _| {
        let cover = (x as f64 + 1.0 - edge).clamp(0.0, 1.0);
        let v = (255.0 * cover).round() as u8;
        [v, v, v]
    })
}

#[test]
fn identical_images_match_and_paint_only_grey() {
    let a = rgb(37, 21, gradient);
    let (d, img) = diff(&a, &a.clone(), &Tolerance::default());
    assert_eq!((d.different, d.antialiased, d.max_distance), (0, 0, 0.0));
    assert!(Tolerance::default().accepts(&d));
    for y in 0..21 {
        for x in 0..37 {
            let [r, g, b] = gradient(x, y);
            let grey = faded_grey([r, g, b, 255]);
            assert_eq!(px(&img, x, y), [grey; 3], "({x}, {y})");
        }
    }
}

#[test]
fn one_strongly_changed_pixel_is_found_and_counted() {
    let a = rgb(40, 40, gradient);
    let mut b = a.clone();
    let i = ((17 * 40 + 23) * 3) as usize;
    b.pixels[i..i + 3].copy_from_slice(&[255, 0, 255]);
    let (d, img) = diff(&a, &b, &Tolerance::default());
    assert_eq!((d.different, d.antialiased), (1, 0), "{d:?}");
    assert!(d.max_distance > 0.3, "{d:?}");
    assert_eq!(px(&img, 23, 17), DIFF_RED);
    let reds = img.pixels.chunks(3).filter(|p| *p == DIFF_RED).count();
    assert_eq!(reds, 1);
    assert!(!Tolerance::default().accepts(&d));
}

#[test]
fn sub_pixel_shift_of_an_antialiased_edge_is_antialiasing() {
    // The edge moves from x = 5.3 to x = 5.7: only column 5 changes (77 → 179), a
    // ramp pixel between flat black and flat white.
    let (a, b) = (edge(5.3), edge(5.7));
    let (d, img) = diff(&a, &b, &Tolerance::default());
    assert_eq!((d.different, d.antialiased), (0, 6), "{d:?}");
    for y in 0..6 {
        assert_eq!(px(&img, 5, y), AA_YELLOW);
    }
    assert!(Tolerance::default().accepts(&d));
    // Counted on request.
    let count = Tolerance {
        count_aa: true,
        ..Tolerance::default()
    };
    let (d, img) = diff(&a, &b, &count);
    assert_eq!((d.different, d.antialiased), (6, 0), "{d:?}");
    assert_eq!(px(&img, 5, 3), DIFF_RED);
}

#[test]
fn a_hard_edge_moved_by_a_whole_pixel_is_a_real_difference() {
    // No ramp: column 5 turns from black to white with flat neighbours on both sides.
    let (a, b) = (edge(6.0), edge(5.0));
    let (d, _) = diff(&a, &b, &Tolerance::default());
    assert_eq!((d.different, d.antialiased), (6, 0), "{d:?}");
}

#[test]
fn threshold_is_the_normalised_yiq_distance() {
    // Grey 100 → 110: ΔY = 10·(sum of luma weights), ΔI ≈ ΔQ ≈ 0, so the distance is
    // √(0.5053·ΔY² / 35215) ≈ 0.03788.
    let a = rgb(8, 8, |_, _| [100, 100, 100]);
    let b = rgb(
        8,
        8,
        |x, y| if (x, y) == (4, 4) { [110; 3] } else { [100; 3] },
    );
    let dy = 10.0 * (0.298_895_31 + 0.586_622_47 + 0.114_482_23);
    let expect = (0.5053 * dy * dy / MAX_YIQ_DELTA).sqrt();
    let at = |t: f64| {
        let tol = Tolerance {
            threshold: t,
            ..Tolerance::default()
        };
        compare_images(&a, &b, &tol, false).unwrap().0
    };
    let d = at(0.1);
    assert!(
        (d.max_distance - expect).abs() < 1e-6,
        "{} vs {expect}",
        d.max_distance
    );
    assert_eq!(d.different, 0, "0.038 is under 0.1");
    assert_eq!(at(expect - 1e-4).different, 1);
    assert_eq!(at(expect + 1e-4).different, 0);
    assert_eq!(at(0.0).different, 1, "threshold 0 flags any change");
}

#[test]
fn max_delta_counts_changes_the_yiq_threshold_lets_through() {
    // A uniform +2 levels on a smooth gradient: YIQ distance ≈ 0.0076, far under 0.1.
    let a = rgb(30, 20, gradient);
    let b = rgb(30, 20, |x, y| gradient(x, y).map(|v| v + 2));
    let at = |max_delta| {
        let tol = Tolerance {
            max_delta,
            ..Tolerance::default()
        };
        compare_images(&a, &b, &tol, false).unwrap().0
    };
    let loose = at(None);
    assert_eq!((loose.different, loose.antialiased), (0, 0));
    assert_eq!(loose.max_channel_delta, 2);
    assert_eq!(at(Some(1)).different, 600, "every pixel moved by 2 > 1");
    assert_eq!(at(Some(2)).different, 0, "2 is within 2");
    assert_eq!(Tolerance::for_renders().max_delta, Some(1));
    // One channel suffices, and the YIQ test still applies on its own.
    let c = rgb(30, 20, |x, y| {
        let [r, g, b] = gradient(x, y);
        if (x, y) == (5, 5) {
            [r, g, b + 9]
        } else {
            [r, g, b]
        }
    });
    let d = compare_images(&a, &c, &Tolerance::for_renders(), false)
        .unwrap()
        .0;
    assert_eq!((d.different, d.max_channel_delta), (1, 9));
}

#[test]
fn with_max_delta_antialiasing_is_excused_only_on_edges() {
    // The sub-pixel edge shift stays antialiasing (black and white either side)...
    let (a, b) = (edge(5.3), edge(5.7));
    let (d, _) = diff(&a, &b, &Tolerance::for_renders());
    assert_eq!((d.different, d.antialiased), (0, 6), "{d:?}");
    // ...but a small-contrast ramp whose middle moves is a real change at max-delta 1,
    // while pixelmatch's detector alone calls it antialiasing.
    let ramp = |mid: u8| {
        rgb(12, 6, move |x, _| match x {
            0..=4 => [100; 3],
            5 => [mid; 3],
            _ => [110; 3],
        })
    };
    let (a, b) = (ramp(103), ramp(107));
    let plain = Tolerance {
        threshold: 0.0,
        ..Tolerance::default()
    };
    let (d, _) = diff(&a, &b, &plain);
    assert_eq!((d.different, d.antialiased), (0, 6), "{d:?}");
    let strict = Tolerance {
        threshold: 0.0,
        ..Tolerance::for_renders()
    };
    let (d, _) = diff(&a, &b, &strict);
    assert_eq!((d.different, d.antialiased), (6, 0), "{d:?}");
}

#[test]
fn limits_take_the_stricter_and_default_to_zero() {
    // 10×10 image, 10 isolated strongly changed pixels on a flat background.
    let a = rgb(10, 10, |_, _| [128; 3]);
    let b = rgb(10, 10, |x, y| if x == y { [0, 255, 0] } else { [128; 3] });
    let d = compare_images(&a, &b, &Tolerance::default(), false)
        .unwrap()
        .0;
    assert_eq!(d.different, 10);
    assert!((d.ratio() - 0.1).abs() < 1e-12);
    let tol = |n: Option<u64>, r: Option<f64>| Tolerance {
        max_diff_pixels: n,
        max_diff_ratio: r,
        ..Tolerance::default()
    };
    assert!(!tol(None, None).accepts(&d));
    assert!(tol(Some(10), None).accepts(&d));
    assert!(!tol(Some(9), None).accepts(&d));
    assert!(tol(None, Some(0.1)).accepts(&d));
    assert!(!tol(None, Some(0.09)).accepts(&d));
    assert!(!tol(Some(100), Some(0.09)).accepts(&d), "ratio is stricter");
    assert!(!tol(Some(9), Some(0.5)).accepts(&d), "count is stricter");
    assert_eq!(tol(Some(7), Some(0.05)).allowed_pixels(100), 5);
}

#[test]
fn out_of_range_tolerances_are_refused() {
    for t in [-0.1, 1.5, f64::NAN] {
        let tol = Tolerance {
            threshold: t,
            ..Tolerance::default()
        };
        assert!(tol.validate().is_err(), "{t}");
    }
    let tol = Tolerance {
        max_diff_ratio: Some(2.0),
        ..Tolerance::default()
    };
    assert!(tol
        .validate()
        .unwrap_err()
        .to_string()
        .contains("max-diff-ratio"));
}

#[test]
fn size_mismatch_is_reported_not_compared() {
    let e = compare_images(
        &rgb(4, 3, gradient),
        &rgb(3, 4, gradient),
        &Tolerance::default(),
        true,
    )
    .unwrap_err();
    assert_eq!((e.expected, e.actual), ((4, 3), (3, 4)));
}

#[test]
fn rgb_equals_opaque_rgba() {
    let a = rgb(9, 7, gradient);
    let b = Image {
        format: PixelFormat::Rgba8,
        pixels: a
            .pixels
            .chunks(3)
            .flat_map(|p| [p[0], p[1], p[2], 255])
            .collect(),
        ..a.clone()
    };
    let (d, _) = diff(&a, &b, &Tolerance::default());
    assert_eq!((d.different, d.antialiased, d.max_distance), (0, 0, 0.0));
}

/// pixelmatch's main loop, written plainly: no bands, no fast paths.
fn reference(a: &Image, b: &Image, tol: &Tolerance) -> (u64, u64) {
    let (w, h) = (a.width as usize, a.height as usize);
    let va = View::<3> {
        px: &a.pixels,
        width: w,
        height: h,
        blend: tol.blend,
    };
    let vb = View::<3> {
        px: &b.pixels,
        width: w,
        height: h,
        blend: tol.blend,
    };
    let max = MAX_YIQ_DELTA * tol.threshold * tol.threshold;
    let (mut diff, mut aa) = (0, 0);
    for y in 0..h {
        for x in 0..w {
            let i = y * w + x;
            let (pa, pb) = (va.rgba(i), vb.rgba(i));
            let levels = (0..4).map(|k| pa[k].abs_diff(pb[k])).max().unwrap();
            let over_levels = tol.max_delta.is_some_and(|n| levels > n);
            if color_delta_on(pa, pb, tol.blend.background(i)).abs() > max || over_levels {
                let edge = tol.max_delta.is_none() || is_edge(&va, &vb, x, y);
                if !tol.count_aa
                    && edge
                    && (antialiased(&va, &vb, x, y) || antialiased(&vb, &va, x, y))
                {
                    aa += 1;
                } else {
                    diff += 1;
                }
            }
        }
    }
    (diff, aa)
}

/// Random images made of few colours, so that equal neighbours (and with them the
/// antialiasing verdicts) are common; taller than a band so band edges are crossed.
fn arb_pair() -> impl Strategy<Value = (Image, Image)> {
    (1u32..24, 1u32..40).prop_flat_map(|(w, h)| {
        let n = (w * h) as usize;
        (
            proptest::collection::vec(0u8..5, n),
            proptest::collection::vec(0u8..5, n),
            proptest::collection::vec(proptest::bool::weighted(0.2), n),
        )
            .prop_map(move |(ca, cb, change)| {
                let pal = |c: u8| -> [u8; 3] {
                    [
                        [0, 0, 0],
                        [255, 255, 255],
                        [128, 128, 128],
                        [200, 40, 40],
                        [130, 127, 129],
                    ][c as usize]
                };
                let a = rgb(w, h, |x, y| pal(ca[(y * w + x) as usize]));
                let b = rgb(w, h, |x, y| {
                    let i = (y * w + x) as usize;
                    if change[i] {
                        pal(cb[i])
                    } else {
                        pal(ca[i])
                    }
                });
                (a, b)
            })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn banded_parallel_compare_equals_the_plain_loop(
        (a, b) in arb_pair(),
        count_aa: bool,
        max_delta in proptest::option::of(0u8..130),
    ) {
        let tol = Tolerance { count_aa, max_delta, ..Tolerance::default() };
        let (d, img) = compare_images(&a, &b, &tol, true).unwrap();
        prop_assert_eq!((d.different, d.antialiased), reference(&a, &b, &tol));
        // Without the diff image: same counts.
        let (d2, none) = compare_images(&a, &b, &tol, false).unwrap();
        prop_assert!(none.is_none());
        prop_assert_eq!(&d, &d2);
        // The image shows exactly the counted pixels in red and the rest in yellow.
        let img = img.unwrap();
        let reds = img.pixels.chunks(3).filter(|p| *p == DIFF_RED).count() as u64;
        let yellows = img.pixels.chunks(3).filter(|p| *p == AA_YELLOW).count() as u64;
        prop_assert_eq!((reds, yellows), (d.different, d.antialiased));
    }

    #[test]
    fn comparison_is_symmetric((a, b) in arb_pair()) {
        let tol = Tolerance::default();
        let ab = compare_images(&a, &b, &tol, false).unwrap().0;
        let ba = compare_images(&b, &a, &tol, false).unwrap().0;
        prop_assert_eq!(ab, ba);
    }
}

#[test]
fn result_does_not_depend_on_the_thread_count() {
    let a = rgb(300, 90, gradient);
    let b = rgb(300, 90, |x, y| {
        if (x / 7 + y / 5) % 11 == 0 {
            [250, 10, 10]
        } else {
            gradient(x, y)
        }
    });
    let tol = Tolerance::default();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| compare_images(&a, &b, &tol, true).unwrap());
    let many = rayon::ThreadPoolBuilder::new()
        .num_threads(3)
        .build()
        .unwrap()
        .install(|| compare_images(&a, &b, &tol, true).unwrap());
    assert!(one.0.different > 0);
    assert_eq!(one, many);
}
