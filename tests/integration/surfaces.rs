//! Bezier patch meshes, arcball keys, animated fov and motion paths, through the real binary:
//! seams that leave no background pixel, the arcball's rotations against the formulas by
//! hand, paths hidden behind a box, and the bad input that each refuses with exit 2.

use std::f64::consts::PI;
use std::path::Path;

use glam::{DQuat, DVec3};

use crate::util::*;

fn png(path: &Path) -> (u32, u32, Vec<u8>) {
    let img = image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgb8();
    (img.width(), img.height(), img.into_raw())
}

fn pixel(img: &(u32, u32, Vec<u8>), x: u32, y: u32) -> [u8; 3] {
    let o = ((y * img.0 + x) * 3) as usize;
    [img.2[o], img.2[o + 1], img.2[o + 2]]
}

fn render(dir: &Path, scene: &Path, out: &str) -> (u32, u32, Vec<u8>) {
    let o = run(flipbook(dir)
        .arg("render")
        .arg(scene)
        .args(["-o", out, "--quiet", "--frames", "0"]));
    assert_status(&o, 0);
    png(&dir.join(out).join("frame_0000.png"))
}

/// `h ≥ 0` inside `[−1, 1]²`, zero on its border.
fn bump(x: f64, z: f64) -> f64 {
    (0.5 + 0.2 * (3.0 * x).sin()) * (1.0 - x * x) * (1.0 - z * z)
}

/// The 16 control points of the height field over `[x0, x0+1] × [z0, z0+1]`, with the rows
/// reversed (`flip`) or rows and columns swapped (`swap`), as TOML.
fn patch_toml(x0: f64, z0: f64, flip: bool, swap: bool) -> String {
    let mut pts = Vec::new();
    for a in 0..4 {
        for b in 0..4 {
            let (mut i, mut j) = (a, b);
            if swap {
                std::mem::swap(&mut i, &mut j);
            }
            if flip {
                i = 3 - i;
            }
            let (x, z) = (x0 + i as f64 / 3.0, z0 + j as f64 / 3.0);
            pts.push(format!("[{x}, {}, {z}]", bump(x, z)));
        }
    }
    format!("[{}]", pts.join(", "))
}

#[test]
fn patch_seams_leave_no_background_pixel() {
    let dir = tmp();
    // Four patches tiling [−1, 1]², each parametrised another way, so every seam is run in
    // opposite directions by its two patches; 7 steps make the parameters inexact.
    let patches = [
        patch_toml(-1.0, -1.0, false, false),
        patch_toml(0.0, -1.0, true, false),
        patch_toml(-1.0, 0.0, false, true),
        patch_toml(0.0, 0.0, true, true),
    ]
    .join(",\n  ");
    let scene = write(
        dir.path(),
        "quilt.toml",
        &format!(
            r##"[render]
width = 120
height = 120
antialias = 1
background = "#000000"
[camera]
fov_degrees = 60
keys = [{{ t = 0, translation = [0, 3, 0], rotation = {{ look_at = [0, 0, 0], up = [0, 0, -1] }} }}]
[[object]]
name = "quilt"
unlit = true
color = "#ff8000"
mesh = {{ subdivisions = 7, patches = [
  {patches}
] }}
"##
        ),
    );
    let img = render(dir.path(), &scene, "out");
    // Every ray through the base square [−1, 1]² (seen from above, at depth 3) meets the
    // height field, so every pixel centre inside its image is covered. The square spans
    // ndc ±1/(3 tan 30°), pixels 60 ± 60/(3 tan 30°) = 60 ± 34.64.
    let half = 60.0 / (3.0 * (PI / 6.0).tan());
    let (lo, hi) = ((60.0 - half + 1.0) as u32, (60.0 + half - 1.0) as u32);
    let mut covered = 0;
    for y in lo..=hi {
        for x in lo..=hi {
            assert_eq!(pixel(&img, x, y), [255, 128, 0], "background at ({x}, {y})");
            covered += 1;
        }
    }
    assert!(covered > 60 * 60, "{covered}");
}

/// A scene with one object `ball` whose rotation keys are `keys`, under a camera at the
/// given pose, 160×90.
fn arcball_scene(dir: &Path, camera: &str, keys: &str) -> std::path::PathBuf {
    write(
        dir,
        "arc.toml",
        &format!(
            "[render]\nwidth = 160\nheight = 90\nfps = 1\n[camera]\nkeys = [{camera}]\n[[object]]\nname = \"ball\"\nmesh = \"sphere\"\nkeys = [\n{keys}\n]\n"
        ),
    )
}

/// The rotation of `object` at every frame of `poses` (world space).
fn rotations(dir: &Path, scene: &Path, object: &str) -> Vec<DQuat> {
    let o = run(flipbook(dir).arg("poses").arg(scene));
    assert_status(&o, 0);
    stdout(&o)
        .lines()
        .skip(1)
        .filter(|l| l.split(',').nth(2) == Some(object))
        .map(|l| {
            let f: Vec<f64> = l
                .split(',')
                .skip(6)
                .take(4)
                .map(|x| x.parse().unwrap())
                .collect();
            DQuat::from_xyzw(f[1], f[2], f[3], f[0])
        })
        .collect()
}

fn same_rotation(a: DQuat, b: DQuat, tol: f64) -> bool {
    a.dot(b).abs() > 1.0 - tol
}

#[test]
fn arcball_drags_are_half_turns_and_their_reverse_and_compose() {
    let dir = tmp();
    // Centre (80, 45), default radius 0.45 · 90 = 40.5. Camera at rest: eye = world axes.
    let cam = "{ t = 0, translation = [0, 0, 5] }";
    let keys = "{ t = 0, rotation = { arcball = { from = [80, 45], to = [120.5, 45] } } },\n\
                { t = 1, rotation = { arcball = { from = [120.5, 45], to = [80, 45] } } },\n\
                { t = 2, rotation = { arcball = { from = [80, 45], to = [80, 24.75] } } },";
    let scene = arcball_scene(dir.path(), cam, keys);
    let r = rotations(dir.path(), &scene, "ball");
    assert_eq!(r.len(), 3);
    // Centre → rim, rightward: v1 = +z, v2 = +x: q = [0; +y], half a turn about +y.
    let half_y = DQuat::from_xyzw(0.0, 1.0, 0.0, 0.0);
    assert!(same_rotation(r[0], half_y, 1e-6), "{}", r[0]);
    // Rim → centre is the reverse, composed on the first: back to the identity.
    assert!(same_rotation(r[1], DQuat::IDENTITY, 1e-6), "{}", r[1]);
    // Centre upward by r/2: v2 = (0, ½, √3/2), a 60° turn about −x, on the identity.
    let want = DQuat::from_axis_angle(-DVec3::X, PI / 3.0);
    assert!(same_rotation(r[2], want, 1e-6), "{} vs {want}", r[2]);

    // A camera turned 90° about +y (looking along −x): the rightward drag turns about the
    // camera's up, still world +y; an upward drag turns about the camera's −x, world +z.
    let cam = "{ t = 0, translation = [5, 0, 0], rotation = { axis = [0, 1, 0], degrees = 90 } }";
    let keys = "{ t = 0, rotation = { arcball = { from = [80, 45], to = [80, 4.5] } } },\n\
                { t = 1, rotation = { arcball = { from = [80, 45], to = [120.5, 45] } } },";
    let scene = arcball_scene(dir.path(), cam, keys);
    let r = rotations(dir.path(), &scene, "ball");
    let first = DQuat::from_axis_angle(DVec3::Z, PI);
    assert!(same_rotation(r[0], first, 1e-6), "{} vs {first}", r[0]);
    // The second drag composes on the first: world = half turn about +y after it.
    let second = DQuat::from_axis_angle(DVec3::Y, PI) * first;
    assert!(same_rotation(r[1], second, 1e-6), "{} vs {second}", r[1]);
}

#[test]
fn motion_paths_are_hidden_behind_a_box_in_front_of_them() {
    let dir = tmp();
    let scene = write(
        dir.path(),
        "path.toml",
        r##"[render]
width = 160
height = 90
fps = 8
antialias = 1
background = "#000000"
[camera]
keys = [{ t = 0, translation = [0, 0, 6] }]
[[object]]
name = "wall"
mesh = "cube"
unlit = true
color = "#2040ff"
scale = [1.2, 3, 0.2]
keys = [{ t = 0, translation = [0, 0, 1] }]
[[object]]
name = "mover"
mesh = "sphere"
scale = 0.1
unlit = true
color = "#00ff00"
motion_path = true
keys = [
  { t = 0, translation = [-3, 0, -1] },
  { t = 2, translation = [3, 0, -1] },
]
"##,
    );
    let img = render(dir.path(), &scene, "out");
    // The wall (nearer than the path) covers x ∈ [−0.6, 0.6] at depth 5: pixels 80 ± 0.6 ·
    // 45 / (5 tan 22.5°) ≈ 80 ± 13. Along the path's row every wall pixel is the wall's
    // colour; beside the wall the path shows.
    let row = 45;
    for x in 70..=90 {
        assert_eq!(
            pixel(&img, x, row),
            [0x20, 0x40, 0xff],
            "path shows through at x = {x}"
        );
    }
    let beside: Vec<u32> = (0..160)
        .filter(|&x| !(60..=100).contains(&x))
        .filter(|&x| {
            let p = pixel(&img, x, row)
                .iter()
                .chain(&pixel(&img, x, row - 1))
                .map(|&c| c as u32)
                .sum::<u32>();
            p > 0
        })
        .collect();
    assert!(
        beside.len() > 40,
        "the path is drawn beside the wall: {beside:?}"
    );
}

#[test]
fn bad_patches_arcballs_and_fovs_exit_2_at_their_line() {
    let dir = tmp();
    let d = dir.path();
    write(d, "short.bpt", "1\n3 3\n0 0 0\n1 0 0\n");
    write(d, "nan.bpt", "1\n1 1\n0 0 0\n1 0 0\n0 one 0\n1 1 0\n");
    let obj = |mesh: &str| format!("[[object]]\nname = \"p\"\nmesh = {mesh}\n");
    let sixteen: Vec<String> = (0..16).map(|k| format!("[{k}, 0, 0]")).collect();
    let fifteen = sixteen[..15].join(", ");
    let cases: Vec<(String, &str, &str)> = vec![
        (obj(&format!("{{ patches = [[{fifteen}]] }}")), "scene.toml:3:", "needs 16"),
        (obj("{ patches = \"short.bpt\" }"), "short.bpt:5:", "ends early"),
        (obj("{ patches = \"nan.bpt\" }"), "nan.bpt:5:3", "`one` is not a number"),
        (obj("{ patches = \"missing.bpt\" }"), "scene.toml:3:", "missing.bpt"),
        (
            obj(&format!("{{ patches = [[{}]], subdivisions = 0 }}", sixteen.join(", "))),
            "scene.toml:3:",
            "subdivisions",
        ),
        (
            obj(&format!("{{ patches = [[{}]], subdivisions = 257 }}", sixteen.join(", "))),
            "scene.toml:3:",
            "subdivisions",
        ),
        (
            "[[object]]\nname = \"b\"\nkeys = [{ t = 0, rotation = { arcball = { from = [0, 0], to = [1, 1], radius = 0 } } }]\n".into(),
            "scene.toml:3:",
            "radius",
        ),
        (
            "[camera]\nkeys = [{ t = 0, translation = [0, 0, 5], fov = 180 }]\n".into(),
            "scene.toml:2:",
            "fov",
        ),
        (
            "[camera]\nkeys = [{ t = 0, fov = 0 }]\n".into(),
            "scene.toml:2:",
            "fov",
        ),
        (
            "[[object]]\nname = \"b\"\nkeys = [{ t = 0, fov = 30 }]\n".into(),
            "scene.toml:3:",
            "fov",
        ),
    ];
    for (text, at, what) in cases {
        let scene = write(d, "scene.toml", &text);
        let o = run(flipbook(d)
            .arg("render")
            .arg(&scene)
            .args(["-o", "out", "--quiet"]));
        assert_status(&o, 2);
        let e = stderr(&o);
        assert!(
            e.contains(at) && e.contains(what),
            "{text}\nwanted {at} … {what} in:\n{e}"
        );
        assert!(
            !d.join("out").exists(),
            "nothing written for a refused scene"
        );
    }
    // from = to is the identity drag, not an error.
    let scene = write(
        d,
        "scene.toml",
        "[[object]]\nname = \"b\"\nkeys = [{ t = 0, rotation = { arcball = { from = [3, 4], to = [3, 4] } } }]\n",
    );
    let r = rotations(d, &scene, "b");
    assert!(same_rotation(r[0], DQuat::IDENTITY, 1e-12), "{}", r[0]);
}
