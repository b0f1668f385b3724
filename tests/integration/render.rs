//! CLI tests of `flipbook render`, through the real binary, on tiny scenes (64×36) so that
//! the whole file runs in a few seconds.

use std::fs;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use crate::util::{assert_status, flipbook, repo, run, stderr, tmp, write};

/// An unlit orange cube (`#ff8000`) sliding from x = −0.3 to +0.3 in front of the camera,
/// a lit sphere behind it; 5 frames (fps 4, one second).
const SCENE: &str = r##"
[render]
width = 64
height = 36
fps = 4
background = "#102030"
antialias = 4

[camera]
keys = [{ t = 0, translation = [0, 0, 3] }]

[[object]]
name = "box"
mesh = "cube"
color = "#ff8000"
unlit = true
keys = [
  { t = 0, translation = [-0.3, 0, 0] },
  { t = 1, translation = [0.3, 0, 0] },
]

[[object]]
name = "ball"
mesh = "sphere"
color = "#4080c0"
keys = [{ t = 0, translation = [1.2, 0.3, -1] }]
"##;

/// Decoded RGB pixels and size of a PNG.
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

/// Names of the files in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn frame_names(n: u64) -> Vec<String> {
    (0..n).map(|k| format!("frame_{k:04}.png")).collect()
}

/// Runs `flipbook render scene -o out ARGS` in `dir` and asserts exit 0.
fn render(dir: &Path, scene: &Path, out: &str, args: &[&str]) {
    let o = run(flipbook(dir)
        .arg("render")
        .arg(scene)
        .args(["-o", out])
        .args(args));
    assert_status(&o, 0);
}

#[test]
fn frames_are_numbered_from_zero_with_exact_unlit_colour_and_background() {
    let t = tmp();
    let scene = write(t.path(), "s.toml", SCENE);
    let o = run(flipbook(t.path())
        .arg("render")
        .arg(&scene)
        .args(["-o", "out"]));
    assert_status(&o, 0);
    assert_eq!(names(&t.path().join("out")), frame_names(5));
    // A one-line summary on stderr (not a terminal: no progress bar).
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("5 frames") && err.contains("frames/s"),
        "{err}"
    );

    let f0 = png(&t.path().join("out/frame_0000.png"));
    assert_eq!((f0.0, f0.1), (64, 36));
    // Centre: the unlit cube, exactly #ff8000 (antialias 4, all samples covered).
    assert_eq!(pixel(&f0, 30, 18), [0xff, 0x80, 0x00]);
    // Corner: the background, exactly.
    assert_eq!(pixel(&f0, 0, 0), [0x10, 0x20, 0x30]);
    // The cube moves right: in the last frame its left edge has passed column 24.
    let f4 = png(&t.path().join("out/frame_0004.png"));
    assert_eq!(pixel(&f0, 24, 18), [0xff, 0x80, 0x00]);
    assert_eq!(pixel(&f4, 24, 18), [0x10, 0x20, 0x30]);
    // The lit sphere shows shading: not flat, not background.
    let ball: Vec<[u8; 3]> = (44..56).map(|x| pixel(&f0, x, 14)).collect();
    assert!(ball.iter().any(|p| p[2] > 0x60), "{ball:?}");
    assert!(ball.windows(2).any(|w| w[0] != w[1]), "{ball:?}");
}

#[test]
fn same_bytes_for_every_thread_count_and_split() {
    let t = tmp();
    let scene = write(t.path(), "s.toml", SCENE);
    render(t.path(), &scene, "t1", &["--threads", "1"]);
    render(t.path(), &scene, "t2", &["--threads", "2"]);
    render(
        t.path(),
        &scene,
        "sh",
        &["--shard", "1/2", "--threads", "2"],
    );
    render(t.path(), &scene, "sh", &["--shard", "2/2"]);
    render(t.path(), &scene, "fr", &["--frames", "0..2"]);
    render(t.path(), &scene, "fr", &["--frames", "2..=4"]);
    let read =
        |d: &str, k: u64| fs::read(t.path().join(d).join(format!("frame_{k:04}.png"))).unwrap();
    for d in ["t2", "sh", "fr"] {
        assert_eq!(names(&t.path().join(d)), frame_names(5), "{d}");
        for k in 0..5 {
            assert!(read("t1", k) == read(d, k), "frame {k} differs in {d}");
        }
    }
    // And the frames differ from each other (the cube moves).
    assert!(read("t1", 0) != read("t1", 4));
}

#[test]
fn shards_and_ranges_render_only_their_frames() {
    let t = tmp();
    let scene = write(t.path(), "s.toml", SCENE);
    render(t.path(), &scene, "a", &["--shard", "2/3"]);
    assert_eq!(
        names(&t.path().join("a")),
        ["frame_0001.png", "frame_0004.png"]
    );
    render(t.path(), &scene, "b", &["--frames", "3.."]);
    assert_eq!(
        names(&t.path().join("b")),
        ["frame_0003.png", "frame_0004.png"]
    );
    render(
        t.path(),
        &scene,
        "c",
        &["--frames", "1..3", "--shard", "1/2"],
    );
    assert_eq!(names(&t.path().join("c")), ["frame_0001.png"]);
}

#[test]
fn resume_skips_complete_frames_and_renders_missing_ones() {
    let t = tmp();
    let scene = write(t.path(), "s.toml", SCENE);
    render(t.path(), &scene, "out", &[]);
    let out = t.path().join("out");
    let original = fs::read(out.join("frame_0002.png")).unwrap();
    // A marker in frame 1 must survive --resume; a deleted frame 2 comes back identical.
    fs::write(out.join("frame_0001.png"), b"marker").unwrap();
    fs::remove_file(out.join("frame_0002.png")).unwrap();
    let o = run(flipbook(t.path())
        .arg("render")
        .arg(&scene)
        .args(["-o", "out", "--resume"]));
    assert_status(&o, 0);
    assert!(stderr(&o).contains("4 skipped"), "{}", stderr(&o));
    assert_eq!(fs::read(out.join("frame_0001.png")).unwrap(), b"marker");
    assert_eq!(fs::read(out.join("frame_0002.png")).unwrap(), original);
    // Without --resume every frame is rendered again.
    render(t.path(), &scene, "out", &[]);
    assert_ne!(fs::read(out.join("frame_0001.png")).unwrap(), b"marker");
    // No temporary files are left behind.
    assert_eq!(names(&out), frame_names(5));
}

#[test]
fn overrides_size_and_antialias() {
    let t = tmp();
    let scene = write(t.path(), "s.toml", SCENE);
    render(
        t.path(),
        &scene,
        "o",
        &["--size", "40x20", "--antialias", "1", "--frames", "0"],
    );
    let f = png(&t.path().join("o/frame_0000.png"));
    assert_eq!((f.0, f.1), (40, 20));
    // At one sample a pixel there are only the two flat colours around the unlit cube's edge.
    let row: Vec<[u8; 3]> = (0..20).map(|x| pixel(&f, x, 10)).collect();
    assert!(row
        .iter()
        .all(|p| *p == [0xff, 0x80, 0x00] || *p == [0x10, 0x20, 0x30]));
}

#[test]
fn preview_gif_and_contact_sheet_are_written() {
    let t = tmp();
    let scene = write(t.path(), "s.toml", SCENE);
    render(
        t.path(),
        &scene,
        "out",
        &["--preview", "p.gif", "--contact-sheet", "sheet.png"],
    );
    let gif = fs::read(t.path().join("p.gif")).unwrap();
    assert_eq!(&gif[..6], b"GIF89a");
    let decoder = image::codecs::gif::GifDecoder::new(std::io::Cursor::new(gif)).expect("a GIF");
    use image::AnimationDecoder;
    assert_eq!(decoder.into_frames().count(), 5);
    // Five 64×36 thumbnails in one row of five, 4 px apart.
    let sheet = png(&t.path().join("sheet.png"));
    assert_eq!((sheet.0, sheet.1), (5 * 68 + 4, 36 + 8));
}

#[test]
fn motion_path_is_drawn_when_asked() {
    let t = tmp();
    // The box, shrunk to 0.2, moves 0.6 along x: its path leaves the box, so (depth-tested)
    // it shows beside it, about 0.6 / (2 · 3 · tan 22.5°) · 36 ≈ 9 px long.
    let small = SCENE
        .replace("mesh = \"cube\"", "mesh = \"cube\"\nscale = 0.2")
        .replace("antialias = 4", "antialias = 1");
    let with = small.replace("unlit = true", "unlit = true\nmotion_path = true");
    let scene = write(t.path(), "s.toml", &small);
    let scene_mp = write(t.path(), "m.toml", &with);
    render(t.path(), &scene, "a", &["--frames", "0"]);
    render(t.path(), &scene_mp, "b", &["--frames", "0"]);
    render(t.path(), &scene, "c", &["--frames", "0", "--motion-paths"]);
    let img = |d: &str| png(&t.path().join(d).join("frame_0000.png")).2;
    let (a, b, c) = (img("a"), img("b"), img("c"));
    let changed = a.chunks(3).zip(b.chunks(3)).filter(|(x, y)| x != y).count();
    assert!(changed >= 12, "the path changed {changed} pixels");
    // `--motion-paths` draws the same path as `motion_path = true` (the ball does not move).
    assert_eq!(b, c);
}

#[test]
fn obj_meshes_render_and_broken_ones_are_refused_before_any_output() {
    let t = tmp();
    write(
        t.path(),
        "tri.obj",
        "# a big triangle facing +z\nv -2 -2 0\nv 2 -2 0\nv 0 2 0\nf 1 2 3\n",
    );
    let obj_scene = SCENE.replace("mesh = \"cube\"", "mesh = \"tri.obj\"");
    let scene = write(t.path(), "s.toml", &obj_scene);
    render(t.path(), &scene, "out", &["--frames", "0"]);
    let f = png(&t.path().join("out/frame_0000.png"));
    assert_eq!(pixel(&f, 32, 18), [0xff, 0x80, 0x00]);

    write(t.path(), "tri.obj", "v 0 0 0\nf 1 2 3\n");
    let o = run(flipbook(t.path())
        .arg("render")
        .arg(&scene)
        .args(["-o", "bad"]));
    assert_status(&o, 2);
    // The OBJ file, and the scene line and column of the `mesh =` that names it.
    let err = stderr(&o);
    assert!(err.contains("tri.obj"), "{err}");
    assert!(err.contains("s.toml:14:8: error:"), "{err}");
    assert!(!t.path().join("bad").exists());

    // A file that went missing after the scene was checked: the same location.
    fs::remove_file(t.path().join("tri.obj")).unwrap();
    let o = run(flipbook(t.path())
        .arg("render")
        .arg(&scene)
        .args(["-o", "bad"]));
    assert_status(&o, 2);
    let err = stderr(&o);
    assert!(err.contains("s.toml:14:8: error:"), "{err}");
}

/// Every refusal: exit 2, a message, and no output directory.
#[test]
fn bad_input_exits_2_and_leaves_the_output_directory_alone() {
    let t = tmp();
    let scene = write(t.path(), "s.toml", SCENE);
    let broken = write(
        t.path(),
        "broken.toml",
        &SCENE.replace("fps = 4", "fps = \"four\""),
    );
    let cases: Vec<(PathBuf, Vec<&str>, &str)> = vec![
        (t.path().join("missing.toml"), vec![], "missing.toml"),
        (broken.clone(), vec![], "broken.toml:5:7"),
        (scene.clone(), vec!["--frames", "3..9"], "5 frames"),
        (scene.clone(), vec!["--frames", "4..2"], "empty"),
        (scene.clone(), vec!["--shard", "3/2"], "shard"),
        (scene.clone(), vec!["--size", "0x10"], "size"),
        (scene.clone(), vec!["--size", "200000x200000"], "size"),
        (scene.clone(), vec!["--antialias", "64"], "antialias"),
        (scene.clone(), vec!["--png", "max"], "best"),
        (
            scene.clone(),
            vec!["--preview", "no/such/dir/p.gif"],
            "--preview",
        ),
        (
            scene.clone(),
            vec!["--contact-sheet", "no/sheet.png"],
            "--contact-sheet",
        ),
    ];
    for (path, args, needle) in cases {
        let o = run(flipbook(t.path())
            .arg("render")
            .arg(&path)
            .args(["-o", "out"])
            .args(&args));
        assert_status(&o, 2);
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
        assert!(
            !t.path().join("out").exists(),
            "{args:?} created the output directory"
        );
    }
    // An output path under a regular file cannot be created: a clear error, exit 2.
    write(t.path(), "file", "x");
    let o = run(flipbook(t.path())
        .arg("render")
        .arg(&scene)
        .args(["-o", "file/out"]));
    assert_status(&o, 2);
    assert!(stderr(&o).contains("output directory"), "{}", stderr(&o));
}

/// The tile loop runs as an AVX-512 or AVX2 instance on CPUs that have them, as the AVX2
/// instance with `FLIPBOOK_SIMD=avx2` and as the baseline instance with
/// `FLIPBOOK_SIMD=portable`: the frames must be the same bytes, for every sample count that
/// has SIMD instances (1, 2, 4, 8) and one that does not (3), for lit TOML scenes and, when
/// the shared samples are there, a textured glTF file.
#[test]
fn portable_and_dispatched_tile_loops_give_the_same_bytes() {
    let t = tmp();
    let mut scenes = vec![repo("scenes/teapot.toml"), repo("scenes/bending-tube.toml")];
    let cube = repo("../shared/gltf-samples/AnimatedCube/glTF/AnimatedCube.gltf");
    if cube.exists() {
        scenes.push(cube);
    } else {
        eprintln!(
            "skipping the textured glTF case: {} is absent",
            cube.display()
        );
    }
    // The backends this CPU has: the portable one always, AVX2, and AVX-512 (which the
    // default dispatch picks where present). A missing one is said by name.
    let backends = simd_backends("portable_and_dispatched_tile_loops_give_the_same_bytes");
    for (n, scene) in scenes.iter().enumerate() {
        for aa in ["1", "2", "3", "4", "8"] {
            let args = [
                "--frames",
                "0..2",
                "--size",
                "96x64",
                "--antialias",
                aa,
                "-q",
            ];
            for (dir, simd) in [("d", None), ("a", Some("avx2")), ("p", Some("portable"))] {
                let dir = match simd {
                    Some("avx2") if !backends.1 => continue,
                    None if !backends.2 => continue,
                    _ => dir,
                };
                let mut cmd = flipbook(t.path());
                cmd.arg("render")
                    .arg(scene)
                    .args(["-o", &format!("{dir}{n}-{aa}")])
                    .args(args);
                match simd {
                    Some(v) => cmd.env("FLIPBOOK_SIMD", v),
                    None => cmd.env_remove("FLIPBOOK_SIMD"),
                };
                assert_status(&run(&mut cmd), 0);
            }
            for k in 0..2 {
                let f = format!("{n}-{aa}/frame_{k:04}.png");
                let d = fs::read(t.path().join(format!("p{f}"))).unwrap();
                for other in ["a", "d"] {
                    let Ok(o) = fs::read(t.path().join(format!("{other}{f}"))) else {
                        continue;
                    };
                    assert!(
                        d == o,
                        "{} at {aa} samples, frame {k}: bytes differ ({other})",
                        scene.display()
                    );
                }
                // Not a blank frame: shading, edges and background make many colours.
                let img = png(&t.path().join(format!("p{f}")));
                let colours: std::collections::HashSet<&[u8]> = img.2.chunks(3).collect();
                assert!(
                    colours.len() > 20,
                    "{}: {} colours",
                    scene.display(),
                    colours.len()
                );
            }
        }
    }
}

/// Which SIMD backends this CPU has, `(portable, avx2, avx512)`, as flipbook's dispatch
/// finds them; each one missing is printed by name, and under `CI=true` a summary line says
/// what is tested and what is skipped.
fn simd_backends(test: &str) -> (bool, bool, bool) {
    #[cfg(target_arch = "x86_64")]
    let (avx2, avx512) = (
        std::arch::is_x86_feature_detected!("avx2"),
        std::arch::is_x86_feature_detected!("avx2")
            && std::arch::is_x86_feature_detected!("avx512f")
            && std::arch::is_x86_feature_detected!("avx512bw")
            && std::arch::is_x86_feature_detected!("avx512dq")
            && std::arch::is_x86_feature_detected!("avx512vl"),
    );
    #[cfg(not(target_arch = "x86_64"))]
    let (avx2, avx512) = (false, false);
    let mut err = std::io::stderr().lock();
    let (mut ran, mut skipped) = (vec!["portable"], Vec::new());
    for (name, has) in [("avx2", avx2), ("avx512", avx512)] {
        if has {
            ran.push(name);
        } else {
            skipped.push(name);
            let _ = writeln!(err, "{test}: SKIPPED backend {name}: this CPU lacks it");
        }
    }
    if std::env::var_os("CI").is_some_and(|v| v == "true") {
        let skipped = if skipped.is_empty() {
            "none".to_string()
        } else {
            skipped.join(" ")
        };
        let _ = writeln!(
            err,
            "{test}: backends tested: {}; skipped: {skipped}",
            ran.join(" ")
        );
    }
    (true, avx2, avx512)
}
