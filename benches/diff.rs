//! `flipbook diff` on workload W3 of the peer comparison (`benches/README.md`): two 1920×1080 RGB images,
//! 21 804 pixels differ (five inverted blobs and a disc shifted by one pixel).
//!
//! The pair is generated here by the peers' W3 recipe (same raw pixels), so the
//! benchmark needs nothing outside the repository. Stages: decode one PNG, compare (with and
//! without painting the diff image), encode the diff image. The whole process is timed
//! against the peers with hyperfine (README, Performance).
//!
//! `cargo bench --bench diff`

use std::sync::OnceLock;

use divan::{black_box, Bencher};
use flipbook::{compare_images, decode_png, Image, PixelFormat, PngLevel, Tolerance};

fn main() {
    divan::main();
}

const W: usize = 1920;
const H: usize = 1080;

/// One W3 image: gradient, rectangle, two antialiased discs (the second one's centre
/// shifted by `shift` px).
fn render(shift: f64) -> Vec<f64> {
    let mut img = vec![0.0f64; W * H * 3];
    for y in 0..H {
        for x in 0..W {
            let i = (y * W + x) * 3;
            let xs = x as f64 / (W - 1) as f64;
            img[i] = 40.0 + 150.0 * xs;
            img[i + 1] = 60.0 + 120.0 * y as f64 / (H - 1) as f64;
            img[i + 2] = 120.0 + 80.0 * (1.0 - xs);
            if (900..1300).contains(&x) && (600..950).contains(&y) {
                img[i..i + 3].copy_from_slice(&[240.0, 220.0, 90.0]);
            }
        }
    }
    let discs = [
        ((480.0, 540.0), 260.0, [220.0, 80.0, 60.0]),
        ((1400.0 + shift, 300.0), 150.0, [60.0, 200.0, 120.0]),
    ];
    for ((cx, cy), r, col) in discs {
        for y in 0..H {
            for x in 0..W {
                let d = f64::hypot(x as f64 + 0.5 - cx, y as f64 + 0.5 - cy);
                let a = (r + 0.5 - d).clamp(0.0, 1.0);
                let i = (y * W + x) * 3;
                for c in 0..3 {
                    img[i + c] = img[i + c] * (1.0 - a) + col[c] * a;
                }
            }
        }
    }
    img
}

fn to_u8(img: &[f64]) -> Vec<u8> {
    img.iter()
        .map(|v| (v + 0.5).floor().clamp(0.0, 255.0) as u8)
        .collect()
}

/// The W3 pair (A, B).
fn w3() -> &'static (Image, Image) {
    static PAIR: OnceLock<(Image, Image)> = OnceLock::new();
    PAIR.get_or_init(|| {
        let a = to_u8(&render(0.0));
        let mut b = to_u8(&render(1.0));
        let blobs = [
            (200, 150),
            (700, 900),
            (1100, 400),
            (1600, 800),
            (1800, 150),
        ];
        for y in 0..H {
            for x in 0..W {
                for (cx, cy) in blobs {
                    let (dx, dy) = (x as f64 + 0.5 - cx as f64, y as f64 + 0.5 - cy as f64);
                    if dx * dx + dy * dy <= 36.0 * 36.0 {
                        let i = (y * W + x) * 3;
                        for c in 0..3 {
                            b[i + c] = 255 - a[i + c];
                        }
                    }
                }
            }
        }
        let differ = a.chunks(3).zip(b.chunks(3)).filter(|(p, q)| p != q).count();
        assert_eq!(differ, 21_804, "W3 recipe: 21 804 pixels differ");
        let image = |pixels| Image {
            width: W as u32,
            height: H as u32,
            format: PixelFormat::Rgb8,
            pixels,
        };
        (image(a), image(b))
    })
}

fn png_of(img: &Image, level: PngLevel) -> Vec<u8> {
    img.to_png(level).unwrap()
}

/// Decoding one W3 PNG (written with best compression, like the Pillow level-6 originals).
#[divan::bench]
fn decode_one(bencher: Bencher) {
    let bytes = png_of(&w3().1, PngLevel::Best);
    bencher.bench(|| decode_png(std::path::Path::new("w3_b.png"), black_box(&bytes)).unwrap());
}

/// Counting only (no diff image).
#[divan::bench]
fn compare_counts(bencher: Bencher) {
    let (a, b) = w3();
    let tol = Tolerance::default();
    bencher.bench(|| {
        let d = compare_images(black_box(a), black_box(b), &tol, false)
            .unwrap()
            .0;
        assert_eq!(d.different, 20_228);
        d
    });
}

/// Counting and painting the diff image.
#[divan::bench]
fn compare_with_image(bencher: Bencher) {
    let (a, b) = w3();
    let tol = Tolerance::default();
    bencher.bench(|| compare_images(black_box(a), black_box(b), &tol, true).unwrap());
}

/// Encoding the diff image (fast PNG).
#[divan::bench]
fn encode_diff(bencher: Bencher) {
    let (a, b) = w3();
    let img = compare_images(a, b, &Tolerance::default(), true)
        .unwrap()
        .1
        .unwrap();
    bencher.bench(|| png_of(black_box(&img), PngLevel::Fast));
}
