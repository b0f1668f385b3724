//! `flipbook plot`: pixels where the math says, labels that render, and errors that exit 2.
//!
//! The geometric tests draw plots with explicit insets and ranges, so the data → pixel map
//! is known here independently of the renderer: `px = L + (x − x0)/(x1 − x0)·(W − L − R)`,
//! `py = T + (y1 − y)/(y1 − y0)·(H − T − B)`. The curves are evaluated here with their own
//! closed forms (Bernstein polynomials, W2's Catmull-Rom matrix form), not with flipbook's.

use std::path::Path;

use flipbook::{Image, PixelFormat, Plot};

use crate::util::{assert_status, flipbook, repo, run, stderr, tmp, write};

/// Insets and window shared by the geometric tests.
const HEAD: &str = r##"
[figure]
width = 400
height = 300
background = "#ffffff"
[axes]
x_range = [0, 10]
y_range = [0, 10]
grid = false
spines = "none"
legend = "none"
insets = { left = 40, right = 10, top = 10, bottom = 40 }
"##;

fn to_px(x: f64, y: f64) -> (f64, f64) {
    let (l, r, t, b, w, h) = (40.0, 10.0, 10.0, 40.0, 400.0, 300.0);
    (
        l + x / 10.0 * (w - l - r),
        t + (10.0 - y) / 10.0 * (h - t - b),
    )
}

fn rgb(img: &Image, x: i64, y: i64) -> [u8; 3] {
    assert_eq!(img.format, PixelFormat::Rgb8);
    let i = (y as usize * img.width as usize + x as usize) * 3;
    [img.pixels[i], img.pixels[i + 1], img.pixels[i + 2]]
}

fn dist(a: [u8; 3], b: [u8; 3]) -> i32 {
    (0..3)
        .map(|k| (i32::from(a[k]) - i32::from(b[k])).abs())
        .max()
        .unwrap()
}

/// The darkest-to-colour pixel within `r` px of `(x, y)`: how close to `c` the ink there is.
fn nearest_ink(img: &Image, x: f64, y: f64, r: i64, c: [u8; 3]) -> i32 {
    let (cx, cy) = (x.floor() as i64, y.floor() as i64);
    let mut best = i32::MAX;
    for dy in -r..=r {
        for dx in -r..=r {
            let (px, py) = (cx + dx, cy + dy);
            if px >= 0 && py >= 0 && px < i64::from(img.width) && py < i64::from(img.height) {
                best = best.min(dist(rgb(img, px, py), c));
            }
        }
    }
    best
}

fn plot(src: &str) -> Plot {
    Plot::parse(src, Path::new("test.toml")).unwrap_or_else(|e| panic!("{e}"))
}

fn bernstein(p: &[(f64, f64); 4], u: f64) -> (f64, f64) {
    let v = 1.0 - u;
    let w = [v * v * v, 3.0 * v * v * u, 3.0 * v * u * u, u * u * u];
    let x = (0..4).map(|k| w[k] * p[k].0).sum();
    let y = (0..4).map(|k| w[k] * p[k].1).sum();
    (x, y)
}

/// Every sampled curve point is inked in the series colour, and every plot-area pixel
/// farther than `far` px from all samples is background.
fn assert_curve_drawn(img: &Image, samples: &[(f64, f64)], color: [u8; 3], far: f64) {
    assert_curve_drawn_except(img, samples, color, far, |_, _| false);
}

/// As [`assert_curve_drawn`], not checking the background where `skip(x, y)`.
fn assert_curve_drawn_except(
    img: &Image,
    samples: &[(f64, f64)],
    color: [u8; 3],
    far: f64,
    skip: impl Fn(u32, u32) -> bool,
) {
    let px: Vec<(f64, f64)> = samples.iter().map(|&(x, y)| to_px(x, y)).collect();
    for (k, &(x, y)) in px.iter().enumerate() {
        let d = nearest_ink(img, x, y, 1, color);
        assert!(
            d <= 40,
            "sample {k} at pixel ({x:.1}, {y:.1}): nearest ink is {d} off the series colour"
        );
    }
    let mut checked = 0;
    for py in (12..258).step_by(3) {
        for qx in (42..388).step_by(3) {
            let (cx, cy) = (f64::from(qx) + 0.5, f64::from(py) + 0.5);
            let near = px
                .iter()
                .map(|&(x, y)| ((x - cx).powi(2) + (y - cy).powi(2)).sqrt())
                .fold(f64::INFINITY, f64::min);
            if near > far && !skip(qx, py) {
                assert_eq!(
                    rgb(img, i64::from(qx), i64::from(py)),
                    [255, 255, 255],
                    "pixel ({qx}, {py}) is {near:.1} px from the curve but inked"
                );
                checked += 1;
            }
        }
    }
    assert!(
        checked > 1000,
        "too few background pixels checked: {checked}"
    );
}

#[test]
fn bezier_curve_is_drawn_where_bernstein_says_and_nowhere_else() {
    let ctrl = [(1.0, 1.0), (2.0, 9.0), (8.0, 9.5), (9.0, 2.0)];
    let img = plot(&format!(
        "{HEAD}[[series]]\nkind = \"bezier\"\npoints = [[1, 1], [2, 9], [8, 9.5], [9, 2]]\ncolor = \"#d62728\"\nwidth = 2\npolygon = \"none\"\nmarkers = \"none\"\n"
    ))
    .render();
    assert_eq!((img.width, img.height), (400, 300));
    let samples: Vec<_> = (0..=300)
        .map(|k| bernstein(&ctrl, f64::from(k) / 300.0))
        .collect();
    assert_curve_drawn(&img, &samples, [0xd6, 0x27, 0x28], 4.0);
}

#[test]
fn sampled_bezier_chain_follows_both_segments() {
    // Two segments: c0 d0 e0 c1 d1 e1 c2, drawn as 200 samples.
    let p = [
        (1.0, 5.0),
        (2.0, 9.0),
        (4.0, 9.0),
        (5.0, 5.0),
        (6.0, 1.0),
        (8.0, 1.0),
        (9.0, 5.0),
    ];
    let img = plot(&format!(
        "{HEAD}[[series]]\nkind = \"bezier\"\npoints = [[1, 5], [2, 9], [4, 9], [5, 5], [6, 1], [8, 1], [9, 5]]\ncolor = \"#2ca02c\"\nsamples = 200\npolygon = \"none\"\nmarkers = \"none\"\n"
    ))
    .render();
    let mut samples = Vec::new();
    for seg in [[p[0], p[1], p[2], p[3]], [p[3], p[4], p[5], p[6]]] {
        samples.extend((0..=150).map(|k| bernstein(&seg, f64::from(k) / 150.0)));
    }
    assert_curve_drawn(&img, &samples, [0x2c, 0xa0, 0x2c], 4.0);
}

/// W2's Catmull-Rom, in the matrix form of WORKLOADS.md (ghost ends 2P0 − P1, 2P7 − P6).
fn w2_curve(pts: &[(f64, f64)], n: usize) -> Vec<(f64, f64)> {
    let m = pts.len();
    let p = |i: isize| -> (f64, f64) {
        if i < 0 {
            (2.0 * pts[0].0 - pts[1].0, 2.0 * pts[0].1 - pts[1].1)
        } else if i as usize >= m {
            (
                2.0 * pts[m - 1].0 - pts[m - 2].0,
                2.0 * pts[m - 1].1 - pts[m - 2].1,
            )
        } else {
            pts[i as usize]
        }
    };
    (0..n)
        .map(|k| {
            let u = (m - 1) as f64 * k as f64 / (n - 1) as f64;
            let i = (u.floor() as isize).min(m as isize - 2);
            let t = u - i as f64;
            let (a, b, c, d) = (p(i - 1), p(i), p(i + 1), p(i + 2));
            let f = |a: f64, b: f64, c: f64, d: f64| {
                0.5 * (2.0 * b
                    + (-a + c) * t
                    + (2.0 * a - 5.0 * b + 4.0 * c - d) * t * t
                    + (-a + 3.0 * b - 3.0 * c + d) * t * t * t)
            };
            (f(a.0, b.0, c.0, d.0), f(a.1, b.1, c.1, d.1))
        })
        .collect()
}

#[test]
fn catmull_rom_through_points_is_drawn_where_the_w2_formula_says() {
    let pts = [(1.0, 2.0), (3.0, 8.0), (5.0, 3.0), (7.0, 7.0), (9.0, 4.0)];
    for samples in ["", "samples = 300\n"] {
        let img = plot(&format!(
            "{HEAD}[[series]]\nkind = \"catmull-rom\"\npoints = [[1, 2], [3, 8], [5, 3], [7, 7], [9, 4]]\ncolor = \"#1f77b4\"\n{samples}polygon = \"none\"\nmarkers = \"none\"\n"
        ))
        .render();
        assert_curve_drawn(&img, &w2_curve(&pts, 400), [0x1f, 0x77, 0xb4], 4.0);
    }
}

#[test]
fn control_polygon_passes_through_the_control_points() {
    let pts = [(1.0, 1.0), (3.0, 9.0), (7.0, 8.0), (9.0, 2.0)];
    let img = plot(&format!(
        "{HEAD}[[series]]\nkind = \"bezier\"\npoints = [[1, 1], [3, 9], [7, 8], [9, 2]]\nwidth = 0\npolygon = \"bezier\"\npolygon_color = \"#9467bd\"\npolygon_width = 2\nmarkers = \"none\"\n"
    ))
    .render();
    let c = [0x94, 0x67, 0xbd];
    for w in pts.windows(2) {
        for k in 0..=20 {
            let u = f64::from(k) / 20.0;
            let (x, y) = to_px(
                w[0].0 + u * (w[1].0 - w[0].0),
                w[0].1 + u * (w[1].1 - w[0].1),
            );
            let d = nearest_ink(&img, x, y, 1, c);
            assert!(d <= 40, "polygon point at pixel ({x:.1}, {y:.1}): {d}");
        }
    }
    // The curve itself (width 0) is not drawn: its middle, away from the polygon, is blank.
    let mid = bernstein(&[pts[0], pts[1], pts[2], pts[3]], 0.5);
    let (x, y) = to_px(mid.0, mid.1);
    assert_eq!(nearest_ink(&img, x, y, 2, [255, 255, 255]), 0);
}

#[test]
fn keys_are_filled_discs_and_derived_controls_hollow_squares() {
    let img = plot(&format!(
        "{HEAD}[[series]]\nkind = \"bezier\"\npoints = [[2, 2], [3, 8], [7, 8], [8, 2]]\nwidth = 0\npolygon = \"none\"\nmarker_radius = 6\nmarker_color = \"#000000\"\n"
    ))
    .render();
    for (x, y) in [(2.0, 2.0), (8.0, 2.0)] {
        let (px, py) = to_px(x, y);
        assert_eq!(rgb(&img, px as i64, py as i64), [0, 0, 0], "key centre");
    }
    for (x, y) in [(3.0, 8.0), (7.0, 8.0)] {
        let (px, py) = to_px(x, y);
        // Hollow: white inside, ink on the square's edge (half side 0.85·6 ≈ 5 px).
        assert_eq!(
            rgb(&img, px as i64, py as i64),
            [255, 255, 255],
            "control centre"
        );
        assert!(
            nearest_ink(&img, px + 5.1, py, 1, [0, 0, 0]) < 110,
            "control edge"
        );
    }
}

#[test]
fn markers_sit_on_the_w2_points() {
    let img = Plot::load(&repo("scenes/plots/bench-w2.toml"))
        .unwrap()
        .render();
    assert_eq!((img.width, img.height), (800, 600));
    let pts = [
        (0.0, 1.0),
        (1.0, 3.0),
        (2.0, 2.0),
        (3.0, 5.0),
        (4.0, 4.5),
        (5.0, 6.0),
        (6.0, 3.0),
        (7.0, 4.0),
    ];
    for &(x, y) in &pts {
        let px = 60.0 + (x + 0.5) / 8.0 * 720.0;
        let py = 20.0 + (7.0 - y) / 7.0 * 530.0;
        assert!(
            dist(rgb(&img, px as i64, py as i64), [0xd6, 0x27, 0x28]) <= 2,
            "marker at {x}, {y}"
        );
    }
    // The curve passes between markers: sample u = 0.5 of the first segment.
    let c = w2_curve(&pts, 15);
    let (x, y) = c[1];
    let (px, py) = (
        60.0 + (x + 0.5) / 8.0 * 720.0,
        20.0 + (7.0 - y) / 7.0 * 530.0,
    );
    assert!(nearest_ink(&img, px, py, 1, [0x1f, 0x77, 0xb4]) <= 40);
}

fn ink_in(img: &Image, x0: u32, y0: u32, x1: u32, y1: u32) -> usize {
    let mut n = 0;
    for y in y0..y1 {
        for x in x0..x1 {
            if dist(rgb(img, i64::from(x), i64::from(y)), [255, 255, 255]) > 60 {
                n += 1;
            }
        }
    }
    n
}

#[test]
fn title_axis_labels_and_tick_labels_render_in_their_boxes() {
    let src = format!("{HEAD}[[series]]\nkind = \"polyline\"\npoints = [[1, 1], [9, 9]]\n");
    let mut p = plot(&src);
    p.insets = None;
    p.spines = flipbook::Spines::LeftBottom;
    let bare = p.render();
    p.title = "A title".into();
    p.x_label = "time (s)".into();
    p.y_label = "height".into();
    let labelled = p.render();
    // Title: ink in the top band only when there is a title.
    assert_eq!(ink_in(&bare, 100, 0, 300, 8), 0);
    assert!(ink_in(&labelled, 100, 0, 300, 30) > 40);
    // x label: below the tick labels, centred; y label: at the left edge.
    assert!(ink_in(&labelled, 150, 270, 300, 300) > 30);
    assert!(ink_in(&labelled, 0, 100, 20, 200) > 30);
    assert_eq!(ink_in(&bare, 0, 100, 12, 200), 0);
    // Tick labels: some ink under the x axis and left of the y axis even without labels.
    assert!(ink_in(&bare, 30, 255, 390, 290) > 50);
    assert!(ink_in(&bare, 0, 10, 35, 260) > 50);
}

#[test]
fn scale_multiplies_the_size() {
    let p = Plot::load(&repo("scenes/plots/bench-w2.toml")).unwrap();
    let mut p2 = p.clone();
    p2.scale = 2.0;
    let img = p2.render();
    assert_eq!((img.width, img.height), (1600, 1200));
}

#[test]
fn cli_writes_a_png_of_the_plot() {
    let dir = tmp();
    let o = run(flipbook(dir.path()).args([
        "plot",
        repo("scenes/plots/bench-w2.toml").to_str().unwrap(),
        "-o",
        "w2.png",
    ]));
    assert_status(&o, 0);
    let img = image::open(dir.path().join("w2.png")).unwrap().to_rgb8();
    assert_eq!(img.dimensions(), (800, 600));
    let lib = Plot::load(&repo("scenes/plots/bench-w2.toml"))
        .unwrap()
        .render();
    assert_eq!(img.as_raw(), &lib.pixels);
}

/// A bad plot file exits 2 and names the file, line and column.
#[track_caller]
fn assert_plot_error(body: &str, line: usize, needle: &str) {
    let dir = tmp();
    write(dir.path(), "bad.toml", body);
    let o = run(flipbook(dir.path()).args(["plot", "bad.toml", "-o", "out.png"]));
    assert_status(&o, 2);
    let err = stderr(&o);
    assert!(
        err.contains(&format!("bad.toml:{line}:")),
        "expected line {line}:\n{err}"
    );
    assert!(err.contains(needle), "expected `{needle}`:\n{err}");
    assert!(
        !dir.path().join("out.png").exists(),
        "nothing may be written"
    );
}

#[test]
fn bad_plot_files_exit_2_with_file_line_and_column() {
    let s = "[[series]]\nkind = \"bezier\"\n";
    assert_plot_error(
        &format!("{s}points = [[0, 0], [1, 1], [2, 0], [3, 1], [4, 0]]\n"),
        3,
        "3k + 1",
    );
    assert_plot_error(&format!("{s}points = [[0, 0], [1, 1]]\n"), 3, "found 2");
    assert_plot_error(
        "[[series]]\nkind = \"catmull-rom\"\npoints = [[0, 0]]\n",
        3,
        "at least 2 points",
    );
    assert_plot_error(
        "[[series]]\nkind = \"catmull-rom\"\nends = \"phantom\"\npoints = [[0, 0], [1, 1], [2, 0]]\n",
        4,
        "at least 4",
    );
    assert_plot_error(
        "[[series]]\nkind = \"catmull-rom\"\npoints = [[0, 0], [1, nan]]\n",
        3,
        "finite",
    );
    assert_plot_error(
        "[[series]]\nkind = \"catmull-rom\"\npoints = [[0, 0], [1, 2, 3]]\n",
        3,
        "3D",
    );
    assert_plot_error(
        "[axes]\nx_range = [2, 1]\n[[series]]\nkind = \"polyline\"\npoints = [[0, 0], [1, 1]]\n",
        2,
        "inverted",
    );
    assert_plot_error(
        "[axes]\ny_range = [1, 1]\n[[series]]\nkind = \"polyline\"\npoints = [[0, 0], [1, 1]]\n",
        2,
        "empty",
    );
    assert_plot_error(
        "[figure]\nwidth = 200000\n[[series]]\nkind = \"polyline\"\npoints = [[0, 0], [1, 1]]\n",
        2,
        "200000",
    );
    assert_plot_error("[figure]\nscale = 8\nwidth = 4000\n[[series]]\nkind = \"polyline\"\npoints = [[0, 0], [1, 1]]\n", 2, "32000");
    assert_plot_error("[figure]\ncolour = \"#fff\"\n", 2, "unknown field");
    assert_plot_error(
        "[[series]]\nkind = \"spiral\"\npoints = [[0, 0], [1, 1]]\n",
        2,
        "unknown variant",
    );
    assert_plot_error(
        "[[series]]\nkind = \"polyline\"\ncolor = \"red\"\npoints = [[0, 0], [1, 1]]\n",
        3,
        "colour",
    );
    assert_plot_error(
        "[[series]]\nkind = \"catmull-rom\"\nends = \"cyclic\"\npoints = [[0, 0], [1, 1], [2, 0]]\n",
        4,
        "last point must equal the first",
    );
    assert_plot_error(
        "[[series]]\nkind = \"catmull-rom\"\ntimes = \"chord\"\npoints = [[0, 0], [1, 1], [1, 1]]\n",
        4,
        "coincides",
    );
    assert_plot_error(
        "[[series]]\nkind = \"bezier\"\npoints = [[0, 0], [1, 1], [2, 0], [3, 1]]\nconstruction = 1.5\n",
        4,
        "[0, 1]",
    );
    assert_plot_error("[figure]\ntitle = \"no series\"\n", 1, "no series");
}

#[test]
fn a_missing_plot_file_exits_2() {
    let dir = tmp();
    let o = run(flipbook(dir.path()).args(["plot", "nope.toml", "-o", "x.png"]));
    assert_status(&o, 2);
    assert!(stderr(&o).contains("nope.toml"), "{}", stderr(&o));
}

const SCENE: &str = r#"
[render]
fps = 10
[[object]]
name = "arm"
mesh = "cube"
keys = [
  { t = 0.0, translation = [0, 0, 0], rotation = { axis = [0, 1, 0], degrees = 0 } },
  { t = 1.0, translation = [1, 2, 0], rotation = { axis = [0, 1, 0], degrees = 90 } },
  { t = 3.0, translation = [2, 0, 0], rotation = { axis = [0, 1, 0], degrees = 30 } },
]
"#;

#[test]
fn unknown_channel_exits_2_and_lists_the_scene_s_channels() {
    let dir = tmp();
    write(dir.path(), "s.toml", SCENE);
    let o = run(flipbook(dir.path()).args([
        "plot",
        "--scene",
        "s.toml",
        "--channel",
        "leg.translation.x",
        "-o",
        "c.png",
    ]));
    assert_status(&o, 2);
    let err = stderr(&o);
    assert!(err.contains("leg.translation.x"), "{err}");
    assert!(
        err.contains("arm.translation.{x,y,z}") && err.contains("camera.rotation"),
        "{err}"
    );
    let o = run(flipbook(dir.path()).args([
        "plot",
        "--scene",
        "s.toml",
        "--channel",
        "arm.scale.w",
        "-o",
        "c.png",
    ]));
    assert_status(&o, 2);
    assert!(
        stderr(&o).contains("not a channel component"),
        "{}",
        stderr(&o)
    );
    assert!(!dir.path().join("c.png").exists());
}

#[test]
fn channel_plot_draws_keys_at_their_times_and_values() {
    let dir = tmp();
    let scene_path = write(dir.path(), "s.toml", SCENE);
    let scene = flipbook::Scene::load(&scene_path).unwrap();
    let specs = flipbook::ChannelSpec::parse_list(&["arm.translation.y"]).unwrap();
    let mut p = Plot::from_channels(&scene, &scene_path, &specs).unwrap();
    p.x_range = Some((-0.5, 3.5));
    p.y_range = Some((-1.0, 3.0));
    p.insets = Some(flipbook::Insets {
        left: 40.0,
        right: 10.0,
        top: 10.0,
        bottom: 40.0,
    });
    p.width = 400;
    p.height = 300;
    let img = p.render();
    let to = |t: f64, v: f64| {
        (
            40.0 + (t + 0.5) / 4.0 * 350.0,
            10.0 + (3.0 - v) / 4.0 * 250.0,
        )
    };
    for (t, v) in [(0.0, 0.0), (1.0, 2.0), (3.0, 0.0)] {
        let (x, y) = to(t, v);
        assert!(
            dist(rgb(&img, x as i64, y as i64), [0x1f, 0x77, 0xb4]) <= 2,
            "key at t = {t}"
        );
    }
    // Through the CLI, with a comma list of two channels.
    let o = run(flipbook(dir.path()).args([
        "plot",
        "--scene",
        "s.toml",
        "--channel",
        "arm.translation.x,arm.rotation.angle",
        "-o",
        "c.png",
    ]));
    assert_status(&o, 0);
    assert!(dir.path().join("c.png").exists());
}

#[test]
fn de_casteljau_points_are_drawn_at_their_lerps() {
    let c = [(1.0, 1.0), (2.0, 9.0), (8.0, 9.0), (9.0, 1.0)];
    let u = 0.3;
    let img = plot(&format!(
        "{HEAD}[[series]]\nkind = \"bezier\"\npoints = [[1, 1], [2, 9], [8, 9], [9, 1]]\nwidth = 0\npolygon = \"none\"\nmarkers = \"none\"\nconstruction = {u}\n"
    ))
    .render();
    let lerp = |a: (f64, f64), b: (f64, f64)| (a.0 + u * (b.0 - a.0), a.1 + u * (b.1 - a.1));
    let (f, g, h) = (lerp(c[0], c[1]), lerp(c[1], c[2]), lerp(c[2], c[3]));
    let (m, n) = (lerp(f, g), lerp(g, h));
    let p = lerp(m, n);
    let orange = [0xff, 0x7f, 0x0e];
    let green = [0x2c, 0xa0, 0x2c];
    for (q, col, name) in [
        (f, orange, "f"),
        (g, orange, "g"),
        (h, orange, "h"),
        (m, green, "m"),
        (n, green, "n"),
    ] {
        let (x, y) = to_px(q.0, q.1);
        assert!(
            dist(rgb(&img, x as i64, y as i64), col) <= 30,
            "{name} at {q:?}"
        );
    }
    // The segment f–g is drawn (its midpoint is orange), and the point c(u) is red.
    let (x, y) = to_px((f.0 + g.0) / 2.0, (f.1 + g.1) / 2.0);
    assert!(nearest_ink(&img, x, y, 1, orange) <= 40);
    let (x, y) = to_px(p.0, p.1);
    assert!(
        dist(rgb(&img, x as i64, y as i64), [0xd6, 0x27, 0x28]) <= 30,
        "c(u)"
    );
}

#[test]
fn a_3d_bezier_is_drawn_where_its_projected_samples_are() {
    // Sample in 3D with Bernstein, then project: the renderer projects the controls instead,
    // which must give the same curve (Bezier curves are affine invariant).
    let c3 = [
        [1.0, 1.0, 2.0],
        [3.0, 8.0, -4.0],
        [9.0, 6.0, 5.0],
        [6.0, 2.0, -1.0],
    ];
    let iso = |p: [f64; 3]| {
        (
            (p[0] - p[2]) / 2f64.sqrt(),
            (-p[0] + 2.0 * p[1] - p[2]) / 6f64.sqrt(),
        )
    };
    let head = HEAD
        .replace("x_range = [0, 10]", "x_range = [-5, 5]")
        .replace("y_range = [0, 10]", "y_range = [-3, 7]");
    let img = Plot::parse(
        &format!("{head}aspect = \"auto\"\nview = \"isometric\"\n[[series]]\nkind = \"bezier\"\npoints = [[1, 1, 2], [3, 8, -4], [9, 6, 5], [6, 2, -1]]\ncolor = \"#8c564b\"\npolygon = \"none\"\nmarkers = \"none\"\n"),
        Path::new("t.toml"),
    )
    .unwrap()
    .render();
    let samples: Vec<(f64, f64)> = (0..=300)
        .map(|k| {
            let u = f64::from(k) / 300.0;
            let v = 1.0 - u;
            let w = [v * v * v, 3.0 * v * v * u, 3.0 * v * u * u, u * u * u];
            let p = [0, 1, 2].map(|j| (0..4).map(|i| w[i] * c3[i][j]).sum::<f64>());
            let (x, y) = iso(p);
            (x + 5.0, y + 3.0) // into HEAD's [0, 10] window, which to_px assumes
        })
        .collect();
    // The x/y/z triad sits in the lower-left corner of projected views.
    assert_curve_drawn_except(&img, &samples, [0x8c, 0x56, 0x4b], 4.0, |x, y| {
        x < 150 && y > 150
    });
}

#[test]
fn tangent_arrows_end_at_key_plus_velocity() {
    // Uniform Catmull-Rom, reflect ends: c′(t_1) = (c_2 − c_0)/2.
    let img = plot(&format!(
        "{HEAD}[[series]]\nkind = \"catmull-rom\"\npoints = [[1, 1], [5, 2], [9, 7]]\nwidth = 0\npolygon = \"none\"\nmarkers = \"none\"\ntangents = true\n"
    ))
    .render();
    let tip = (5.0 + (9.0 - 1.0) / 2.0, 2.0 + (7.0 - 1.0) / 2.0);
    let (x, y) = to_px(tip.0 - 0.15 * 4.0 / 5.0, tip.1 - 0.15 * 3.0 / 5.0);
    assert!(
        nearest_ink(&img, x, y, 1, [0x44, 0x44, 0x44]) <= 60,
        "arrow head near {tip:?}"
    );
    let (x, y) = to_px(5.0 + 2.0, 2.0 + 1.5);
    assert!(
        nearest_ink(&img, x, y, 1, [0x44, 0x44, 0x44]) <= 60,
        "arrow shaft"
    );
}

#[test]
fn a_transparent_background_gives_straight_alpha_rgba() {
    let src = HEAD.replace("background = \"#ffffff\"", "background = \"#ffffff00\"");
    let img = plot(&format!("{src}[[series]]\nkind = \"polyline\"\npoints = [[0, 5], [10, 5]]\ncolor = \"#ff0000\"\nwidth = 4\n")).render();
    assert_eq!(img.format, PixelFormat::Rgba8);
    let at = |x: usize, y: usize| {
        let i = (y * 400 + x) * 4;
        [
            img.pixels[i],
            img.pixels[i + 1],
            img.pixels[i + 2],
            img.pixels[i + 3],
        ]
    };
    assert_eq!(at(5, 5)[3], 0);
    let (_, y) = to_px(5.0, 5.0);
    assert_eq!(at(200, y as usize), [255, 0, 0, 255]);
}

#[test]
fn channel_series_in_plot_files_are_checked_against_the_scene() {
    let dir = tmp();
    write(dir.path(), "s.toml", SCENE);
    write(
        dir.path(),
        "good.toml",
        "[[series]]\nkind = \"channel\"\nscene = \"s.toml\"\nchannel = \"arm.rotation.angle\"\n",
    );
    let o = run(flipbook(dir.path()).args(["plot", "good.toml", "-o", "g.png"]));
    assert_status(&o, 0);
    write(
        dir.path(),
        "bad.toml",
        "[[series]]\nkind = \"channel\"\nscene = \"s.toml\"\nchannel = \"leg.rotation.angle\"\n",
    );
    let o = run(flipbook(dir.path()).args(["plot", "bad.toml", "-o", "b.png"]));
    assert_status(&o, 2);
    let err = stderr(&o);
    assert!(
        err.contains("bad.toml:4:11")
            && err.contains("no object `leg`")
            && err.contains("arm.translation"),
        "{err}"
    );
    write(dir.path(), "bad2.toml", "[[series]]\nkind = \"channel\"\nscene = \"missing.toml\"\nchannel = \"arm.translation.x\"\n");
    let o = run(flipbook(dir.path()).args(["plot", "bad2.toml", "-o", "b.png"]));
    assert_status(&o, 2);
    assert!(stderr(&o).contains("bad2.toml:3:9"), "{}", stderr(&o));
    // --channel belongs to --scene.
    let o = run(flipbook(dir.path()).args(["plot", "good.toml", "--channel", "arm.translation.x"]));
    assert_status(&o, 2);
}

#[test]
fn catmull_rom_controls_are_marked_at_the_book_s_d_i_and_e_i() {
    // Uniform times: d_i = c_i + (c_{i+1} − c_{i−1})/6, e_i = c_{i+1} − (c_{i+2} − c_i)/6.
    let c = [(1.0, 2.0), (3.0, 8.0), (6.0, 3.0), (9.0, 7.0)];
    let img = plot(&format!(
        "{HEAD}[[series]]\nkind = \"catmull-rom\"\npoints = [[1, 2], [3, 8], [6, 3], [9, 7]]\nwidth = 0\npolygon = \"none\"\nmarker_radius = 6\nmarker_color = \"#000000\"\n"
    ))
    .render();
    let d1 = (
        c[1].0 + (c[2].0 - c[0].0) / 6.0,
        c[1].1 + (c[2].1 - c[0].1) / 6.0,
    );
    let e1 = (
        c[2].0 - (c[3].0 - c[1].0) / 6.0,
        c[2].1 - (c[3].1 - c[1].1) / 6.0,
    );
    for (p, name) in [(d1, "d1"), (e1, "e1")] {
        let (x, y) = to_px(p.0, p.1);
        // A hollow square centred there: white centre, ink 5 px to the left and right.
        assert_eq!(
            rgb(&img, x as i64, y as i64),
            [255, 255, 255],
            "{name} centre"
        );
        assert!(
            nearest_ink(&img, x - 5.1, y, 1, [0, 0, 0]) < 110,
            "{name} left edge"
        );
        assert!(
            nearest_ink(&img, x + 5.1, y, 1, [0, 0, 0]) < 110,
            "{name} right edge"
        );
    }
}

#[test]
fn curves_are_clipped_to_an_explicit_window() {
    // The line y = x runs out of the window [0, 10]² at both ends.
    let img = plot(&format!(
        "{HEAD}[[series]]\nkind = \"polyline\"\npoints = [[-5, -5], [15, 15]]\ncolor = \"#000000\"\nwidth = 3\n"
    ))
    .render();
    let (x, y) = to_px(5.0, 5.0);
    assert_eq!(rgb(&img, x as i64, y as i64), [0, 0, 0]);
    // Beyond the plot area (x < 40 px, y > 260 px) the line's continuation is not drawn.
    let (x, y) = to_px(-0.5, -0.5);
    assert_eq!(nearest_ink(&img, x, y, 2, [255, 255, 255]), 0);
    let (x, y) = to_px(10.2, 10.2);
    assert_eq!(nearest_ink(&img, x, y, 2, [255, 255, 255]), 0);
}

#[test]
fn cli_defaults_the_output_name_and_overrides_size_and_scale() {
    let dir = tmp();
    let w2 = repo("scenes/plots/bench-w2.toml");
    let o = run(flipbook(dir.path()).args(["plot", w2.to_str().unwrap()]));
    assert_status(&o, 0);
    let img = image::open(dir.path().join("bench-w2.png")).unwrap();
    assert_eq!((img.width(), img.height()), (800, 600));
    let o = run(flipbook(dir.path()).args([
        "plot",
        w2.to_str().unwrap(),
        "--width",
        "400",
        "--height",
        "300",
        "--scale",
        "1.5",
        "-o",
        "small.png",
    ]));
    assert_status(&o, 0);
    let img = image::open(dir.path().join("small.png")).unwrap();
    assert_eq!((img.width(), img.height()), (600, 450));
    // Absurd sizes are refused before any work, and nothing is written.
    let o = run(flipbook(dir.path()).args([
        "plot",
        w2.to_str().unwrap(),
        "--width",
        "2000",
        "--scale",
        "16",
        "-o",
        "huge.png",
    ]));
    assert_status(&o, 2);
    assert!(stderr(&o).contains("32000 × 9600"), "{}", stderr(&o));
    assert!(!dir.path().join("huge.png").exists());
}
