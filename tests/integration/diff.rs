//! CLI tests of `flipbook diff`: exit statuses, summary lines, diff images, directory mode,
//! the HTML report and the error messages, on constructed PNGs.

use std::path::{Path, PathBuf};

use flipbook::{read_png, write_png_atomic, PixelFormat, PngLevel};

use crate::util::{assert_status, flipbook, run, stderr, stdout, tmp, write};

/// A smooth 32×20 gradient (no two neighbours equal), with `changes` applied.
pub fn png(dir: &Path, name: &str, changes: &[((u32, u32), [u8; 3])]) -> PathBuf {
    png_sized(dir, name, 32, 20, changes)
}

pub fn png_sized(
    dir: &Path,
    name: &str,
    w: u32,
    h: u32,
    changes: &[((u32, u32), [u8; 3])],
) -> PathBuf {
    let mut px = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let mut p = [(40 + 3 * x) as u8, (60 + 5 * y) as u8, (120 + x + y) as u8];
            for &((cx, cy), c) in changes {
                if (cx, cy) == (x, y) {
                    p = c;
                }
            }
            px.extend_from_slice(&p);
        }
    }
    let p = dir.join(name);
    std::fs::create_dir_all(p.parent().unwrap()).unwrap();
    write_png_atomic(&p, &px, w, h, PixelFormat::Rgb8, PngLevel::Fast).unwrap();
    p
}

const MAGENTA: [u8; 3] = [255, 0, 255];

#[test]
fn identical_files_exit_0() {
    let t = tmp();
    png(t.path(), "a.png", &[]);
    png(t.path(), "b.png", &[]);
    let o = run(flipbook(t.path()).args(["diff", "a.png", "b.png", "-o", "d.png"]));
    assert_status(&o, 0);
    let s = stdout(&o);
    assert!(s.contains("ok   a.png vs b.png: 0 pixels differ"), "{s}");
    assert!(s.contains("total: 1 pair, 1 match, 0 differ"), "{s}");
    assert!(
        !t.path().join("d.png").exists(),
        "no diff image for a match"
    );
}

#[test]
fn one_changed_pixel_exits_1_and_is_red_in_the_diff_image() {
    let t = tmp();
    png(t.path(), "a.png", &[]);
    png(t.path(), "b.png", &[((7, 11), MAGENTA)]);
    let o = run(flipbook(t.path()).args(["diff", "a.png", "b.png", "-o", "out/d.png"]));
    assert_status(&o, 1);
    let s = stdout(&o);
    assert!(
        s.contains("FAIL a.png vs b.png: 1 pixels differ (0.156 %)"),
        "{s}"
    );
    let d = read_png(&t.path().join("out/d.png")).unwrap().image;
    assert_eq!((d.width, d.height), (32, 20));
    let red: Vec<usize> = d
        .pixels
        .chunks(3)
        .enumerate()
        .filter(|(_, p)| *p == [255, 0, 0])
        .map(|(i, _)| i)
        .collect();
    assert_eq!(red, vec![11 * 32 + 7]);
    // Everything else is a light grey (the faded expected image).
    assert!(d
        .pixels
        .chunks(3)
        .enumerate()
        .all(|(i, p)| i == 11 * 32 + 7 || (p[0] == p[1] && p[1] == p[2] && p[0] >= 229)));
}

#[test]
fn limits_let_a_few_pixels_through() {
    let t = tmp();
    png(t.path(), "a.png", &[]);
    png(t.path(), "b.png", &[((1, 1), MAGENTA), ((20, 9), MAGENTA)]);
    let status = |extra: &[&str]| {
        let mut cmd = flipbook(t.path());
        cmd.args(["diff", "a.png", "b.png"]).args(extra);
        run(&mut cmd).status.code()
    };
    assert_eq!(status(&[]), Some(1));
    assert_eq!(status(&["--max-diff-pixels", "2"]), Some(0));
    assert_eq!(status(&["--max-diff-pixels", "1"]), Some(1));
    // 2 of 640 pixels = 0.3125 %.
    assert_eq!(status(&["--max-diff-ratio", "0.004"]), Some(0));
    assert_eq!(status(&["--max-diff-ratio", "0.003"]), Some(1));
    assert_eq!(
        status(&["--max-diff-pixels", "5", "--max-diff-ratio", "0.002"]),
        Some(1),
        "the stricter limit applies"
    );
}

#[test]
fn threshold_decides_what_a_small_change_is() {
    let t = tmp();
    png(t.path(), "a.png", &[]);
    // Pixel (3, 3) is (49, 75, 126) in a; a shift of 6 levels is a distance of about 0.023.
    png(t.path(), "b.png", &[((3, 3), [55, 81, 132])]);
    let status = |th: &str| {
        run(flipbook(t.path()).args(["diff", "a.png", "b.png", "--threshold", th]))
            .status
            .code()
    };
    assert_eq!(status("0.1"), Some(0));
    assert_eq!(status("0.02"), Some(1));
    assert_eq!(status("0"), Some(1));
}

/// expected/: f0 (same), f1 (one pixel), f2 (other size), f3 (missing from actual);
/// actual/ has f4 (extra) too, and a non-PNG file that is ignored.
fn frame_dirs(t: &Path) {
    for d in ["expected", "actual"] {
        png(t, &format!("{d}/frame_0000.png"), &[]);
    }
    png(t, "expected/frame_0001.png", &[]);
    png(t, "actual/frame_0001.png", &[((5, 5), MAGENTA)]);
    png(t, "expected/frame_0002.png", &[]);
    png_sized(t, "actual/frame_0002.png", 16, 10, &[]);
    png(t, "expected/frame_0003.png", &[]);
    png(t, "actual/frame_0004.png", &[]);
    write(t, "actual/notes.txt", "not an image");
    // Artifacts of a failed golden check are not frames.
    png(t, "expected/frame_0000.diff.png", &[]);
    png(t, "expected/frame_0000.new.png", &[]);
}

#[test]
fn directories_report_missing_extra_and_size_mismatch() {
    let t = tmp();
    frame_dirs(t.path());
    let o = run(flipbook(t.path()).args([
        "diff",
        "expected",
        "actual",
        "-o",
        "diffs",
        "--report",
        "r/report.html",
    ]));
    assert_status(&o, 1);
    let s = stdout(&o);
    for line in [
        "ok   frame_0000.png: 0 pixels differ",
        "FAIL frame_0001.png: 1 pixels differ",
        "FAIL frame_0002.png: size differs: expected 32×20, actual 16×10",
        "FAIL frame_0003.png: missing",
        "FAIL frame_0004.png: extra",
        "total: 5 pairs, 1 match, 4 differ (1 missing, 1 extra, 1 of another size); 1 of 1280 compared pixels differ",
    ] {
        assert!(s.contains(line), "no `{line}` in\n{s}");
    }
    // Pairs are compared in parallel but reported in name order.
    let at: Vec<usize> = (0..5)
        .map(|k| s.find(&format!("frame_000{k}.png")).unwrap())
        .collect();
    assert!(
        at.windows(2).all(|w| w[0] < w[1]),
        "not in name order:\n{s}"
    );
    assert!(!s.contains("notes.txt") && !s.contains(".diff.png"), "{s}");
    // One diff image, for the one pair with a pixel over the threshold.
    let mut made: Vec<_> = std::fs::read_dir(t.path().join("diffs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    made.sort();
    assert_eq!(made, vec!["frame_0001.png"]);

    // The report names every failing pair, not the passing one, and is self-contained.
    let html = std::fs::read_to_string(t.path().join("r/report.html")).unwrap();
    for name in [
        "frame_0001.png",
        "frame_0002.png",
        "frame_0003.png",
        "frame_0004.png",
    ] {
        assert!(
            html.contains(&format!("<h2>{name}</h2>")),
            "{name} not named"
        );
    }
    assert!(!html.contains("<h2>frame_0000.png</h2>"));
    assert!(html.contains("4 of 5 pairs differ"), "{html:.400}");
    // f1: expected, actual and diff; f2: expected and actual; f3, f4: one image each.
    assert_eq!(
        html.matches("src=\"data:image/png;base64,").count(),
        3 + 2 + 1 + 1
    );
    assert_eq!(html.matches("src=\"").count(), 7, "only data: URIs");
}

#[test]
fn quiet_prints_only_failures() {
    let t = tmp();
    frame_dirs(t.path());
    let o = run(flipbook(t.path()).args(["diff", "-q", "expected", "actual"]));
    assert_status(&o, 1);
    let s = stdout(&o);
    assert!(!s.contains("frame_0000"), "{s}");
    assert!(s.contains("FAIL frame_0001.png"), "{s}");
}

#[test]
fn matching_directories_exit_0_with_a_report() {
    let t = tmp();
    for d in ["e", "a"] {
        png(t.path(), &format!("{d}/frame_0000.png"), &[]);
        png(
            t.path(),
            &format!("{d}/frame_0001.png"),
            &[((2, 2), [49, 75, 125])],
        );
    }
    let o = run(flipbook(t.path()).args(["diff", "e", "a", "--report", "rep.html"]));
    assert_status(&o, 0);
    let html = std::fs::read_to_string(t.path().join("rep.html")).unwrap();
    assert!(html.contains("all pairs match") && html.contains("No failing pairs"));
}

#[test]
fn bad_inputs_exit_2_naming_the_path() {
    let t = tmp();
    png(t.path(), "a.png", &[]);
    let full = std::fs::read(png(t.path(), "b.png", &[])).unwrap();
    std::fs::write(t.path().join("cut.png"), &full[..full.len() / 2]).unwrap();
    write(t.path(), "text.png", "hello, I am text\n");
    std::fs::create_dir(t.path().join("dir")).unwrap();
    for (args, needle) in [
        (vec!["nope.png", "a.png"], "`nope.png` does not exist"),
        (
            vec!["a.png", "cut.png"],
            "`cut.png` is a corrupt or truncated PNG",
        ),
        (vec!["text.png", "a.png"], "`text.png` is not a PNG file"),
        (
            vec!["dir", "a.png"],
            "`dir` is a directory but `a.png` is a file",
        ),
        (
            vec!["a.png", "dir"],
            "`dir` is a directory but `a.png` is a file",
        ),
        (
            vec!["a.png", "b.png", "-o", "dir"],
            "-o `dir` is a directory",
        ),
        (
            vec!["a.png", "b.png", "--threshold", "3"],
            "threshold 3 is outside [0, 1]",
        ),
        (
            vec!["a.png", "b.png", "--max-diff-ratio", "-1"],
            "outside [0, 1]",
        ),
    ] {
        let o = run(flipbook(t.path()).arg("diff").args(&args));
        assert_status(&o, 2);
        let e = stderr(&o);
        assert!(e.contains(needle), "{args:?}: no `{needle}` in\n{e}");
        assert!(!e.contains("panicked"), "{e}");
    }
}

#[test]
fn an_error_midway_leaves_no_report() {
    let t = tmp();
    frame_dirs(t.path());
    write(t.path(), "actual/frame_0000.png", "garbage");
    let o = run(flipbook(t.path()).args(["diff", "expected", "actual", "--report", "rep.html"]));
    assert_status(&o, 2);
    assert!(
        stderr(&o).contains("actual/frame_0000.png"),
        "{}",
        stderr(&o)
    );
    let left: Vec<_> = std::fs::read_dir(t.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert!(
        left.iter()
            .all(|n| !n.to_string_lossy().contains("rep.html")),
        "{left:?}"
    );
}
