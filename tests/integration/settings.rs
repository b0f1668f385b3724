//! `golden.toml`: per-golden tolerances, ignore rectangles and mask PNGs, read by the
//! library's golden checks and by `flipbook check`; the refusals (malformed file with line
//! and column, a mask of the wrong size).

use std::path::Path;

use flipbook::{GoldenCheck, Image, PngLevel, Tolerance, HATCH};

use crate::golden::SIZE;
use crate::util::{assert_status, flipbook, repo, run, stderr, stdout, tmp};

fn base(x: u32, y: u32) -> [u8; 3] {
    [(20 + 3 * x) as u8, (40 + 4 * y) as u8, 120]
}

/// A 40×30 golden `dir/sub/g.png` and an actual image with a 6×4 block changed at (4, 5).
fn setup(dir: &Path) -> (Image, std::path::PathBuf) {
    let golden = dir.join("sub/g.png");
    std::fs::create_dir_all(golden.parent().unwrap()).unwrap();
    Image::from_fn_rgb(40, 30, base)
        .write_png(&golden, PngLevel::Fast)
        .unwrap();
    let actual = Image::from_fn_rgb(40, 30, |x, y| {
        if (4..10).contains(&x) && (5..9).contains(&y) {
            [255, 0, 255]
        } else {
            base(x, y)
        }
    });
    (actual, golden)
}

fn check(actual: &Image, golden: &Path) -> flipbook::GoldenOutcome {
    GoldenCheck {
        tolerance: Tolerance::for_renders(),
        update: false,
        out_dir: None,
    }
    .check(actual, golden)
    .unwrap()
}

#[test]
fn a_matching_entry_sets_the_tolerance_and_later_entries_override() {
    let t = tmp();
    let (actual, golden) = setup(t.path());
    assert_eq!(check(&actual, &golden).diff.unwrap().different, 24);
    std::fs::write(
        t.path().join("golden.toml"),
        "[[golden]]\nmatch = \"sub/*.png\"\nmax-diff-pixels = 10\n\n\
         [[golden]]\nmatch = \"sub/g.png\"\nmax-diff-pixels = 24\n\n\
         [[golden]]\nmatch = \"other/*\"\nmax-diff-pixels = 0\n",
    )
    .unwrap();
    let o = check(&actual, &golden);
    assert!(o.passed(), "{}", o.describe());
    assert_eq!(o.allowed, 24);
}

#[test]
fn ignore_rectangles_and_masks_exclude_pixels_and_are_hatched() {
    let t = tmp();
    let (actual, golden) = setup(t.path());
    // A rectangle covering only part of the block: the rest still fails, hatched in the diff.
    std::fs::write(
        t.path().join("golden.toml"),
        "[[golden]]\nmatch = \"**/g.png\"\nignore = [[0, 0, 7, 30]]\n",
    )
    .unwrap();
    let o = check(&actual, &golden);
    assert_eq!(o.diff.as_ref().unwrap().different, 12, "{}", o.describe());
    let d = flipbook::read_png(o.diff_file.as_ref().unwrap())
        .unwrap()
        .image;
    let px = |x: u32, y: u32| {
        let i = ((y * 40 + x) * 3) as usize;
        [d.pixels[i], d.pixels[i + 1], d.pixels[i + 2]]
    };
    assert_eq!(px(0, 0), HATCH, "(0 + 0) mod 6 < 2: a stripe");
    assert_ne!(px(3, 0), HATCH, "between stripes");
    assert_ne!(px(20, 20), HATCH, "outside the rectangle");
    assert_eq!(px(8, 6), [255, 0, 0], "the rest of the block still differs");
    // A mask covering the other part: together nothing differs.
    let mask = Image::from_fn_rgb(40, 30, |x, _| {
        if (7..12).contains(&x) {
            [255; 3]
        } else {
            [0; 3]
        }
    });
    mask.write_png(&t.path().join("m.png"), PngLevel::Fast)
        .unwrap();
    std::fs::write(
        t.path().join("golden.toml"),
        "[[golden]]\nmatch = \"**/g.png\"\nignore = [[0, 0, 7, 30]]\nmask = \"m.png\"\n",
    )
    .unwrap();
    let o = check(&actual, &golden);
    assert!(o.passed(), "{}", o.describe());
}

#[test]
fn flip_limits_in_golden_toml_are_checked() {
    let t = tmp();
    let (actual, golden) = setup(t.path());
    std::fs::write(
        t.path().join("golden.toml"),
        "[[golden]]\nmatch = \"**\"\nmax-diff-pixels = 100\nmax-flip-mean = 0.0001\n",
    )
    .unwrap();
    let o = check(&actual, &golden);
    assert!(!o.passed(), "the FLIP mean limit fails it");
    assert!(o.describe().contains("FLIP mean"), "{}", o.describe());
    std::fs::write(
        t.path().join("golden.toml"),
        "[[golden]]\nmatch = \"**\"\nmax-diff-pixels = 100\nmax-flip-percentile = { 50 = 0.01 }\n",
    )
    .unwrap();
    assert!(check(&actual, &golden).passed(), "the median error is 0");
}

#[test]
fn check_reads_golden_toml_and_refuses_bad_files() {
    let t = tmp();
    let gold = t.path().join("g");
    std::fs::create_dir_all(&gold).unwrap();
    std::fs::copy(
        repo("golden/scenes/robot-arm/frame_0000.png"),
        gold.join("frame_0000.png"),
    )
    .unwrap();
    let text = std::fs::read_to_string(repo("scenes/robot-arm.toml")).unwrap();
    let scene = t.path().join("arm.toml");
    std::fs::write(&scene, text.replace("#e07a5f", "#00ff00")).unwrap();
    let check = || {
        run(flipbook(t.path()).arg("check").arg(&scene).args([
            "--golden",
            "g",
            "--size",
            &format!("{}x{}", SIZE.0, SIZE.1),
        ]))
    };
    assert_status(&check(), 1);
    // Ignoring the whole frame makes it pass.
    std::fs::write(
        gold.join("golden.toml"),
        "[[golden]]\nmatch = \"*.png\"\nignore = [[0, 0, 160, 90]]\n",
    )
    .unwrap();
    let o = check();
    assert_status(&o, 0);
    assert!(stdout(&o).contains("1 match"), "{}", stdout(&o));
    // Malformed: line and column.
    std::fs::write(
        gold.join("golden.toml"),
        "[[golden]]\nmatch = \"*.png\"\nmax-delta = \"two\"\n",
    )
    .unwrap();
    let o = check();
    assert_status(&o, 2);
    assert!(stderr(&o).contains("golden.toml:3:13"), "{}", stderr(&o));
    std::fs::write(
        gold.join("golden.toml"),
        "[[golden]]\nmatch = \"*.png\"\ntolerance = 3\n",
    )
    .unwrap();
    let o = check();
    assert_status(&o, 2);
    assert!(
        stderr(&o).contains("golden.toml:3:1") && stderr(&o).contains("tolerance"),
        "{}",
        stderr(&o)
    );
    // A mask of the wrong size.
    Image::from_fn_rgb(10, 10, |_, _| [255; 3])
        .write_png(&gold.join("m.png"), PngLevel::Fast)
        .unwrap();
    std::fs::write(
        gold.join("golden.toml"),
        "[[golden]]\nmatch = \"*.png\"\nmask = \"m.png\"\n",
    )
    .unwrap();
    let o = check();
    assert_status(&o, 2);
    assert!(
        stderr(&o).contains("m.png` is 10×10 but the golden is 160×90"),
        "{}",
        stderr(&o)
    );
}
