//! FLIP against values worked out by hand (flat colours: the filters keep a flat image
//! as it is and find no feature, so FLIP is the remapped colour distance alone) and
//! against figures recorded from NVIDIA's `flip-evaluator` 1.7.

use super::*;

/// The colour error of two flat colours, written out in f64 from the paper's formulas.
fn by_hand(a: [u8; 3], b: [u8; 3]) -> f64 {
    let dec = |v: u8| {
        let c = f64::from(v) / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    };
    let m = [
        [10135552.0, 8788810.0, 4435075.0].map(|x| x / 24577794.0),
        [2613072.0, 8788810.0, 887015.0].map(|x| x / 12288897.0),
        [1425312.0, 8788810.0, 70074185.0].map(|x| x / 73733382.0),
    ];
    let lab = |rgb: [f64; 3]| {
        let xyz: Vec<f64> = (0..3)
            .map(|r| {
                let white: f64 = m[r].iter().sum();
                (m[r][0] * rgb[0] + m[r][1] * rgb[1] + m[r][2] * rgb[2]) / white
            })
            .collect();
        let d: f64 = 6.0 / 29.0;
        let f = |t: f64| {
            if t > d.powi(3) {
                t.cbrt()
            } else {
                t / (3.0 * d * d) + 4.0 / 29.0
            }
        };
        let (l, aa, bb) = (
            116.0 * f(xyz[1]) - 16.0,
            500.0 * (f(xyz[0]) - f(xyz[1])),
            200.0 * (f(xyz[1]) - f(xyz[2])),
        );
        [l, 0.01 * l * aa, 0.01 * l * bb]
    };
    let hyab = |p: [f64; 3], q: [f64; 3]| {
        (p[0] - q[0]).abs() + ((p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
    };
    let cmax = hyab(lab([0.0, 1.0, 0.0]), lab([0.0, 0.0, 1.0])).powf(0.7);
    let de = hyab(lab(a.map(dec)), lab(b.map(dec))).powf(0.7);
    if de < 0.4 * cmax {
        0.95 / (0.4 * cmax) * de
    } else {
        0.95 + (de - 0.4 * cmax) / (cmax - 0.4 * cmax) * 0.05
    }
}

fn flat(w: u32, h: u32, c: [u8; 3]) -> Image {
    Image::from_fn_rgb(w, h, |_, _| c)
}

#[test]
fn flat_colour_pairs_equal_the_hand_computed_colour_error() {
    for (a, b) in [
        ([128; 3], [140; 3]),
        ([0; 3], [255; 3]),
        ([200, 30, 40], [190, 40, 60]),
        ([10, 10, 10], [12, 11, 10]),
        ([0, 255, 0], [0, 0, 255]),
    ] {
        let map = flip_ldr(&flat(70, 50, a), &flat(70, 50, b), DEFAULT_PPD).unwrap();
        let want = by_hand(a, b);
        // In f32 (as FLIP computes) the feature filters of a flat image leave ~1e-8 of
        // rounding, and `ΔEf = (…)^0.5` lifts it to ~1e-4: `ΔEc^(1 − ΔEf)` then sits a
        // little above ΔEc (flip-evaluator shows the same: 0.169142 against 0.169108).
        for (i, &e) in map.errors.iter().enumerate() {
            assert!(
                (f64::from(e) / want - 1.0).abs() < 5e-4,
                "{a:?} vs {b:?} at {i}: {e} vs {want}"
            );
        }
    }
    // Green against blue is the largest colour distance: error 1.
    assert!((by_hand([0, 255, 0], [0, 0, 255]) - 1.0).abs() < 1e-12);
}

#[test]
fn grey_pair_matches_flip_evaluator() {
    // flip-evaluator 1.7, 256×256 grey 128 vs 140 at 67.02 ppd: every pixel 0.169141844
    // (its printed mean 0.169030 is a float32 running sum, 6.6e-4 low).
    let map = flip_ldr(
        &flat(256, 256, [128; 3]),
        &flat(256, 256, [140; 3]),
        DEFAULT_PPD,
    )
    .unwrap();
    let s = map.stats();
    assert!((s.mean - 0.169_141_844).abs() < 1e-5, "{}", s.mean);
    assert!((s.percentile(99.0) - 0.169_141_844).abs() < 1e-5);
}

/// Two images with edges, a disc and a shifted disc, a little like the W3 pair.
fn scene(shift: f64, blob: bool) -> Image {
    Image::from_fn_rgb(150, 100, |x, y| {
        let (fx, fy) = (x as f64 + 0.5, y as f64 + 0.5);
        let mut c = [40.0 + fx, 60.0 + fy, 120.0 + 0.5 * (150.0 - fx)];
        let d = ((fx - 60.0 - shift).powi(2) + (fy - 50.0).powi(2)).sqrt();
        let a = (25.5 - d).clamp(0.0, 1.0);
        for (k, v) in [220.0, 80.0, 60.0].into_iter().enumerate() {
            c[k] = c[k] * (1.0 - a) + v * a;
        }
        if blob && (fx - 120.0).powi(2) + (fy - 30.0).powi(2) < 100.0 {
            c = c.map(|v| 255.0 - v);
        }
        c.map(|v| v.round().clamp(0.0, 255.0) as u8)
    })
}

#[test]
fn identical_images_have_no_error_and_the_map_is_symmetric() {
    let a = scene(0.0, false);
    let map = flip_ldr(&a, &a.clone(), DEFAULT_PPD).unwrap();
    assert!(map.errors.iter().all(|&e| e == 0.0));
    assert_eq!(map.stats().weighted_median, 0.0);
    let b = scene(1.0, true);
    let ab = flip_ldr(&a, &b, DEFAULT_PPD).unwrap();
    let ba = flip_ldr(&b, &a, DEFAULT_PPD).unwrap();
    assert_eq!(ab, ba, "HyAB and the feature difference are symmetric");
    assert!(ab.stats().mean > 0.0);
}

#[test]
fn skipping_clean_tiles_changes_nothing_and_errors_stay_within_reach() {
    let (a, b) = (scene(0.0, false), scene(0.0, true));
    let fast = flip_ldr(&a, &b, DEFAULT_PPD).unwrap();
    let full = flip_tiles(&a, &b, DEFAULT_PPD, false).unwrap();
    assert_eq!(fast, full);
    // The blob (radius 10 around (120, 30)) only reaches 10 + 10 pixels.
    let reach = Kernels::new(DEFAULT_PPD).reach() as f64;
    for (i, &e) in fast.errors.iter().enumerate() {
        let (x, y) = ((i % 150) as f64 + 0.5, (i / 150) as f64 + 0.5);
        let far = (x - 120.0).abs() > 10.0 + reach + 1.0 || (y - 30.0).abs() > 10.0 + reach + 1.0;
        if far {
            assert_eq!(e, 0.0, "({x}, {y})");
        }
    }
    assert!(
        fast.errors.iter().any(|&e| e > 0.5),
        "the inverted blob is a large error"
    );
}

#[test]
fn the_map_does_not_depend_on_the_thread_count() {
    let (a, b) = (scene(0.0, false), scene(1.0, true));
    let run = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(|| flip_ldr(&a, &b, DEFAULT_PPD).unwrap())
    };
    assert_eq!(run(1), run(3));
}

#[test]
fn magma_maps_zero_to_black_and_one_to_pale_yellow() {
    let map = FlipMap {
        width: 3,
        height: 1,
        errors: vec![0.0, 0.5, 1.0],
    };
    let img = map.magma();
    assert_eq!(&img.pixels[0..3], &MAGMA[0]);
    assert_eq!(&img.pixels[3..6], &MAGMA[128]);
    assert_eq!(&img.pixels[6..9], &MAGMA[255]);
    assert!(MAGMA[0].iter().all(|&c| c < 8) && MAGMA[255][0] > 250);
}

#[test]
fn size_mismatch_is_refused() {
    assert!(flip_ldr(&flat(4, 4, [0; 3]), &flat(4, 5, [0; 3]), DEFAULT_PPD).is_err());
}
