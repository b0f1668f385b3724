//! The HTML report in a real browser: headless Chromium opens the report `diff` wrote,
//! with the slider at two positions (the URL fragment `#view=slider&pos=P` sets it), and
//! the screenshots must show both images loaded and the split moved. Skipped, with a
//! message, when `chromium` is not installed.

use std::path::Path;

use flipbook::{read_png, write_png_atomic, PixelFormat, PngLevel};

use crate::util::{assert_status, flipbook, run, tmp};

const EXPECTED: [u8; 3] = [200, 30, 30];
const ACTUAL: [u8; 3] = [30, 30, 200];

fn flat(path: &Path, c: [u8; 3]) {
    let px: Vec<u8> = (0..64 * 36).flat_map(|_| c).collect();
    write_png_atomic(path, &px, 64, 36, PixelFormat::Rgb8, PngLevel::Fast).unwrap();
}

/// Headless Chromium with this file's window.
fn headless(dir: &Path, tag: &str, url: &str, extra: &[&str]) -> std::process::Output {
    crate::util::headless(dir, tag, url, (900, 700), extra)
}

/// Pixels of the screenshot near `c`, and the mean x of those.
fn near(img: &flipbook::Image, c: [u8; 3]) -> (usize, f64) {
    let bpp = img.format.bytes_per_pixel();
    let (mut n, mut sx) = (0usize, 0f64);
    for (i, p) in img.pixels.chunks(bpp).enumerate() {
        if (0..3).all(|k| p[k].abs_diff(c[k]) < 12) {
            n += 1;
            sx += (i % img.width as usize) as f64;
        }
    }
    (n, if n == 0 { 0.0 } else { sx / n as f64 })
}

#[test]
fn the_report_slider_moves_and_its_images_load_in_chromium() {
    if !crate::util::chromium_runs() {
        eprintln!("skipped: chromium is not installed (.ci/run installs it with apt-get)");
        return;
    }
    let t = tmp();
    flat(&t.path().join("a.png"), EXPECTED);
    flat(&t.path().join("b.png"), ACTUAL);
    let o = run(flipbook(t.path()).args(["diff", "a.png", "b.png", "--report", "r.html"]));
    assert_status(&o, 1);
    let html = std::fs::read_to_string(t.path().join("r.html")).unwrap();
    assert!(
        !html.contains("http://") && !html.contains("https://"),
        "self-contained: nothing fetched from a network"
    );
    let url = |frag: &str| format!("file://{}#{frag}", t.path().join("r.html").display());

    // The DOM after the script ran: all three images decoded.
    let Some(dom) =
        crate::util::headless_dom(t.path(), "dom", &url("view=slider&pos=50"), (900, 700))
    else {
        return;
    };
    assert!(dom.contains("data-images-loaded=\"3/3\""), "{dom}");

    let mut shares = Vec::new();
    for pos in [25, 75] {
        let shot = t.path().join(format!("shot-{pos}.png"));
        let arg = format!("--screenshot={}", shot.display());
        let o = headless(
            t.path(),
            &pos.to_string(),
            &url(&format!("view=slider&pos={pos}")),
            &[&arg],
        );
        assert!(
            shot.exists(),
            "no screenshot: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let img = read_png(&shot).unwrap().image;
        let (ne, xe) = near(&img, EXPECTED);
        let (na, xa) = near(&img, ACTUAL);
        assert!(
            ne > 500 && na > 500,
            "both images show: {ne} expected, {na} actual pixels"
        );
        assert!(xe < xa, "expected left of the split, actual right");
        shares.push(ne as f64 / (ne + na) as f64);
    }
    // The expected image's share of the stage follows the slider: 25 % then 75 %.
    assert!((shares[0] - 0.25).abs() < 0.05, "{shares:?}");
    assert!((shares[1] - 0.75).abs() < 0.05, "{shares:?}");
}
