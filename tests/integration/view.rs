//! `flipbook view`: the page links its frames relatively and fetches nothing; `--embed`
//! inlines them and refuses past its limit; and in headless Chromium scrubbing to frame k
//! shows frame k's pixels, the golden views load, and the plot's cursor moves with the
//! frame's time. The browser tests skip, with a message, when `chromium` is not installed.

use std::path::Path;

use flipbook::{read_png, write_png_atomic, PixelFormat, PngLevel};

use crate::util::{assert_status, flipbook, run, stderr, tmp, write};

/// 24 frames at 8 fps (0 … 2.875 s), as `farm_examples`' shot: one channel to plot.
const SCENE: &str = r##"
[render]
width = 64
height = 36
fps = 8

[camera]
keys = [{ t = 0, translation = [0, 0, 3] }]

[[object]]
name = "box"
keys = [
  { t = 0, translation = [-0.8, 0, 0] },
  { t = 2.875, translation = [0.8, 0, 0] },
]
"##;

/// Frame k's colour: no two frames within 40 levels of each other in every channel.
fn colour(k: u32) -> [u8; 3] {
    [(20 * (k % 12)) as u8, if k < 12 { 40 } else { 160 }, 90]
}

fn flat(path: &Path, c: [u8; 3]) {
    let px: Vec<u8> = (0..64 * 36).flat_map(|_| c).collect();
    write_png_atomic(path, &px, 64, 36, PixelFormat::Rgb8, PngLevel::Fast).unwrap();
}

/// `dir/frames/frame_0000.png …` for 24 frames, and the scene.
fn frames(dir: &Path) {
    std::fs::create_dir_all(dir.join("frames")).unwrap();
    for k in 0..24 {
        flat(&dir.join(format!("frames/frame_{k:04}.png")), colour(k));
    }
    write(dir, "shot.toml", SCENE);
}

#[test]
fn the_page_links_frames_relative_to_itself_and_fetches_nothing() {
    let t = tmp();
    frames(t.path());
    let o = run(flipbook(t.path()).args(["view", "frames", "-o", "pages/shot.html"]));
    assert_status(&o, 0);
    assert!(
        stderr(&o).contains("24 frames → pages/shot.html"),
        "{}",
        stderr(&o)
    );
    let html = std::fs::read_to_string(t.path().join("pages/shot.html")).unwrap();
    assert!(html.contains("\"src\":\"../frames/frame_0000.png\""));
    assert!(html.contains("\"src\":\"../frames/frame_0023.png\""));
    // The frames' times at the default 24 fps: frame 12 at 0.5 s.
    assert!(
        html.contains("{\"frame\":12,\"time\":0.5,"),
        "time of frame 12"
    );
    assert!(!html.contains("http://") && !html.contains("https://"));
    assert!(
        !html.contains("<script src") && !html.contains("<link"),
        "no external script or style"
    );

    // Default output: DIR/index.html, the frames beside it.
    let o = run(flipbook(t.path()).args(["view", "frames"]));
    assert_status(&o, 0);
    let html = std::fs::read_to_string(t.path().join("frames/index.html")).unwrap();
    assert!(html.contains("\"src\":\"frame_0005.png\""));
}

#[test]
fn embed_inlines_the_frames_and_refuses_past_its_limit() {
    let t = tmp();
    frames(t.path());
    let o = run(flipbook(t.path()).args(["view", "frames", "-o", "one.html", "--embed"]));
    assert_status(&o, 0);
    let html = std::fs::read_to_string(t.path().join("one.html")).unwrap();
    assert_eq!(html.matches("\"src\":\"data:image/png;base64,").count(), 24);
    assert!(!html.contains("frame_0000.png\""), "no links left");

    // A 65 MiB frame (sparse: nothing is written) takes the total past 64 MiB.
    let big = std::fs::File::create(t.path().join("frames/frame_0024.png")).unwrap();
    big.set_len(65 << 20).unwrap();
    let o = run(flipbook(t.path()).args(["view", "frames", "-o", "two.html", "--embed"]));
    assert_status(&o, 2);
    assert!(stderr(&o).contains("64 MiB limit"), "{}", stderr(&o));
    assert!(!t.path().join("two.html").exists(), "nothing written");
}

#[test]
fn bad_input_is_refused_before_anything_is_written() {
    let t = tmp();
    frames(t.path());
    let o = run(flipbook(t.path()).args(["view", "nothing-here", "-o", "p.html"]));
    assert_status(&o, 2);
    assert!(stderr(&o).contains("nothing-here"), "{}", stderr(&o));
    let o = run(flipbook(t.path()).args([
        "view",
        "frames",
        "-o",
        "p.html",
        "--scene",
        "shot.toml",
        "--channel",
        "crate.translation.x",
    ]));
    assert_status(&o, 2);
    assert!(
        stderr(&o).contains("box"),
        "lists the channels: {}",
        stderr(&o)
    );
    assert!(!t.path().join("p.html").exists());
}

/// Headless Chromium with this file's window.
fn headless(dir: &Path, tag: &str, url: &str, extra: &[&str]) -> std::process::Output {
    crate::util::headless(dir, tag, url, (900, 900), extra)
}

/// Pixels of the screenshot within 6 levels of `c`, and their mean x.
fn near(img: &flipbook::Image, c: [u8; 3]) -> (usize, f64) {
    let bpp = img.format.bytes_per_pixel();
    let (mut n, mut sx) = (0usize, 0f64);
    for (i, p) in img.pixels.chunks(bpp).enumerate() {
        if (0..3).all(|k| p[k].abs_diff(c[k]) <= 6) {
            n += 1;
            sx += (i % img.width as usize) as f64;
        }
    }
    (n, if n == 0 { 0.0 } else { sx / n as f64 })
}

fn screenshot(dir: &Path, page: &Path, frag: &str) -> flipbook::Image {
    let tag = frag.replace(['=', '&'], "-");
    let shot = dir.join(format!("shot-{tag}.png"));
    let url = format!("file://{}#{frag}", page.display());
    let o = headless(
        dir,
        &tag,
        &url,
        &[&format!("--screenshot={}", shot.display())],
    );
    assert!(
        shot.exists(),
        "no screenshot: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    read_png(&shot).unwrap().image
}

#[test]
fn in_chromium_scrubbing_shows_the_frame_and_the_cursor_follows_its_time() {
    if !crate::util::chromium_runs() {
        eprintln!("skipped: chromium is not installed (.ci/run installs it with apt-get)");
        return;
    }
    let t = tmp();
    frames(t.path());
    let o = run(flipbook(t.path()).args([
        "view",
        "frames",
        "-o",
        "page.html",
        "--scene",
        "shot.toml",
        "--channel",
        "box.translation.x",
    ]));
    assert_status(&o, 0);
    let page = t.path().join("page.html");

    // The DOM after the scrub bar was dragged to frame 3.
    let url = |frag: &str| format!("file://{}#{frag}", page.display());
    let Some(dom) = crate::util::headless_dom(t.path(), "dom", &url("scrub=3"), (900, 900)) else {
        return;
    };
    assert!(dom.contains("data-frame=\"3\""), "{dom}");
    assert!(
        dom.contains("frame 3 (4 of 24) · t = 0.375 s"),
        "the counter and time"
    );

    // Arrow keys step one frame: 10 → 11 → 12 → 11; and stop at the last frame.
    let o = headless(
        t.path(),
        "keys",
        &url("frame=10&keys=ArrowRight,ArrowRight,ArrowLeft"),
        &["--dump-dom"],
    );
    let dom = String::from_utf8_lossy(&o.stdout);
    assert!(dom.contains("frame 11 (12 of 24) · t = 1.375 s"), "{dom}");
    let o = headless(
        t.path(),
        "end",
        &url("frame=22&keys=ArrowRight,ArrowRight,ArrowRight"),
        &["--dump-dom"],
    );
    let dom = String::from_utf8_lossy(&o.stdout);
    assert!(dom.contains("data-frame=\"23\""), "{dom}");

    let mut cursor_x = Vec::new();
    for k in [3u32, 20] {
        let img = screenshot(t.path(), &page, &format!("scrub={k}"));
        let (n, _) = near(&img, colour(k));
        assert!(n > 5000, "frame {k}'s pixels show: {n}");
        for other in [k - 1, k + 1, 0, 23].into_iter().filter(|&o| o != k) {
            let (m, _) = near(&img, colour(other));
            assert!(
                m < 50,
                "frame {other}'s pixels do not show at frame {k}: {m}"
            );
        }
        let (nc, xc) = near(&img, [255, 0, 255]);
        assert!(nc > 100, "the cursor shows: {nc} pixels");
        cursor_x.push(xc);
    }
    // The plot is 800 px wide with insets 70 and 24 over 0 … 2.875 s: from t = 0.375 s to
    // 2.5 s the cursor moves 706 · 2.125/2.875 = 521.8 px.
    let moved = cursor_x[1] - cursor_x[0];
    assert!((moved - 521.8).abs() < 3.0, "the cursor moved {moved} px");
}

#[test]
fn in_chromium_the_golden_views_show_frame_and_golden() {
    if !crate::util::chromium_runs() {
        eprintln!("skipped: chromium is not installed (.ci/run installs it with apt-get)");
        return;
    }
    let t = tmp();
    frames(t.path());
    std::fs::create_dir_all(t.path().join("golden")).unwrap();
    let golden = [250, 250, 20];
    for k in 0..24 {
        flat(&t.path().join(format!("golden/frame_{k:04}.png")), golden);
    }
    let o = run(flipbook(t.path()).args(["view", "frames", "-o", "g.html", "--golden", "golden"]));
    assert_status(&o, 0);
    let page = t.path().join("g.html");
    let mut shares = Vec::new();
    for pos in [25, 75] {
        let img = screenshot(t.path(), &page, &format!("frame=5&view=slider&pos={pos}"));
        let (ng, xg) = near(&img, golden);
        let (nf, xf) = near(&img, colour(5));
        assert!(
            ng > 2000 && nf > 2000,
            "both show: {ng} golden, {nf} frame pixels"
        );
        assert!(xg < xf, "golden left of the split, frame right");
        shares.push(ng as f64 / (ng + nf) as f64);
    }
    assert!(
        (shares[0] - 0.25).abs() < 0.05 && (shares[1] - 0.75).abs() < 0.05,
        "{shares:?}"
    );

    // Difference: |frame − golden| per channel, e.g. frame 5 (100, 40, 90) on (250, 250, 20).
    let img = screenshot(t.path(), &page, "frame=5&view=difference");
    let (n, _) = near(&img, [150, 210, 70]);
    assert!(n > 5000, "the difference shows: {n} pixels");
}
