//! Translucent pixels compared as pixelmatch 7.2 compares them: counts recorded from
//! pixelmatch 7.2.0 (node, threshold 0.1, `checkerboard` true and false) on the RGBA pairs
//! in `tests/data/translucent/`: a soft-edged disc moved by 3 pixels, a transparent image
//! against opaque white, and a translucent ramp whose alpha drops inside a box.

use flipbook::{compare_images, read_png, Blend, Tolerance};

use crate::util::{assert_status, flipbook, repo, run, stdout};

/// (a, b, count with the checkerboard, count on white).
const RECORDED: &[(&str, &str, u64, u64)] = &[
    ("disc_a", "disc_b", 96, 96),
    ("clear", "white", 3072, 0),
    ("ramp_a", "ramp_b", 0, 7),
];

fn load(n: &str) -> flipbook::Image {
    read_png(&repo(&format!("tests/data/translucent/{n}.png")))
        .unwrap()
        .image
}

#[test]
fn counts_equal_pixelmatch_7_2_on_translucent_pairs() {
    for &(a, b, checker, white) in RECORDED {
        let (ia, ib) = (load(a), load(b));
        assert_eq!(ia.format, flipbook::PixelFormat::Rgba8);
        for (blend, want) in [(Blend::Checkerboard, checker), (Blend::White, white)] {
            let tol = Tolerance {
                blend,
                ..Tolerance::default()
            };
            let d = compare_images(&ia, &ib, &tol, false).unwrap().0;
            assert_eq!(d.different, want, "{a} vs {b} on {blend:?}");
        }
    }
}

#[test]
fn a_transparent_image_no_longer_passes_for_opaque_white() {
    let t = crate::util::tmp();
    let p = |n: &str| repo(&format!("tests/data/translucent/{n}.png"));
    let o = run(flipbook(t.path())
        .arg("diff")
        .arg(p("clear"))
        .arg(p("white")));
    assert_status(&o, 1);
    assert!(stdout(&o).contains("3072 pixels differ"), "{}", stdout(&o));
    let o = run(flipbook(t.path())
        .arg("diff")
        .arg(p("clear"))
        .arg(p("white"))
        .args(["--blend", "white"]));
    assert_status(&o, 0);
}
