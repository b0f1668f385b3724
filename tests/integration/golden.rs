//! Golden images of every example scene and plot, checked through the library API
//! (`flipbook::GoldenCheck`), and `flipbook check` failing on a deliberately changed scene.
//!
//! Scenes: the first, middle and last frame of every scene file under `scenes/` (also the
//! helper scenes of the plots, `scenes/plots/scenes/`; not the two benchmark scenes) at
//! 160×90 → `golden/scenes/NAME/frame_kkkk.png`. Plots: every plot file under `scenes/`
//! at its own size → `golden/plots/NAME.png`. Bless with
//! `FLIPBOOK_UPDATE=1 cargo test golden` (the run fails; look at the images, run again).

use std::path::{Path, PathBuf};

use flipbook::{
    frame_file_name, write_golden_report, GoldenCheck, GoldenOutcome, Plot, RenderOptions,
    Renderer, Scene, Tolerance,
};
use rayon::prelude::*;

use crate::util::{assert_status, flipbook, repo, run, stdout, tmp};

/// Size of the scene goldens.
pub const SIZE: (u32, u32) = (160, 90);
/// Scenes too heavy for `cargo test` (workload W1: 24 312 triangles, 24 frames; its textured
/// variant, whose textures the closed-form tests of `src/render/texture_tests.rs` cover and
/// `textures.rs` renders once).
const SKIPPED_SCENES: &[&str] = &["bench-w1", "bench-w1-textured"];

/// (file stem, path) of example files.
type Examples = Vec<(String, PathBuf)>;

/// Every `*.toml` under `scenes/` (recursively), split into scenes and plot files (a plot
/// file has `[figure]` or `[[series]]`, as `flipbook check` decides), each as (file stem,
/// path), sorted, without the skipped scenes. Stems must be unique: they name the goldens.
fn examples() -> (Examples, Examples) {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "toml") {
                out.push(p);
            }
        }
    }
    let mut files = Vec::new();
    walk(&repo("scenes"), &mut files);
    let (mut scenes, mut plots) = (Vec::new(), Vec::new());
    for p in files {
        let stem = p.file_stem().unwrap().to_string_lossy().into_owned();
        if flipbook::Plot::is_plot_text(&std::fs::read_to_string(&p).unwrap()) {
            plots.push((stem, p));
        } else if !SKIPPED_SCENES.contains(&stem.as_str()) {
            scenes.push((stem, p));
        }
    }
    for list in [&mut scenes, &mut plots] {
        list.sort();
        let mut stems: Vec<&String> = list.iter().map(|(s, _)| s).collect();
        stems.dedup();
        assert_eq!(
            stems.len(),
            list.len(),
            "two examples share a file name: {list:?}"
        );
    }
    (scenes, plots)
}

/// First, middle and last frame.
pub fn golden_frames(count: u64) -> Vec<u64> {
    let mut f = vec![0, count / 2, count.saturating_sub(1)];
    f.dedup();
    f
}

fn renderer(path: &Path) -> Renderer {
    let scene = Scene::load(path).unwrap_or_else(|e| panic!("{e}"));
    let opts = RenderOptions {
        size: Some(SIZE),
        ..RenderOptions::default()
    };
    Renderer::new(&scene, &opts).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Asserts that every outcome passed, listing all failures at once.
fn assert_all_pass(what: &str, outcomes: Vec<GoldenOutcome>) {
    let failed: Vec<GoldenOutcome> = outcomes.iter().filter(|o| !o.passed()).cloned().collect();
    if failed.is_empty() {
        return;
    }
    let lines: Vec<String> = failed
        .iter()
        .map(|o| format!("  {}", o.describe()))
        .collect();
    let summary = format!(
        "{} of {} {what} golden images fail",
        failed.len(),
        outcomes.len()
    );
    // The HTML report (golden, actual and diff side by side) goes to cargo's scratch
    // directory for integration tests, target/tmp/.
    let report = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("golden-{what}s.html"));
    let report_line = match write_golden_report(
        &report,
        &format!("cargo test golden: {what}s"),
        outcomes.len() as u64,
        &failed,
        &summary,
        &Tolerance::for_renders(),
    ) {
        Ok(()) => format!("report: {}", report.display()),
        Err(e) => format!("(no report: {e})"),
    };
    panic!(
        "{summary}:\n{}\n{report_line}\n\
         If the change is intended: FLIPBOOK_UPDATE=1 cargo test golden (that run fails), \
         look at every rewritten image, commit, run again.",
        lines.join("\n")
    );
}

#[test]
fn every_example_scene_matches_its_golden_frames() {
    let check = GoldenCheck::new(Tolerance::for_renders());
    let scenes = examples().0;
    assert!(scenes.len() >= 3, "example scenes: {scenes:?}");
    let jobs: Vec<(String, Renderer)> = scenes
        .iter()
        .map(|(name, path)| (name.clone(), renderer(path)))
        .collect();
    let work: Vec<(&str, &Renderer, u64)> = jobs
        .iter()
        .flat_map(|(n, r)| {
            golden_frames(r.frame_count())
                .into_iter()
                .map(move |k| (n.as_str(), r, k))
        })
        .collect();
    let outcomes: Vec<GoldenOutcome> = work
        .par_iter()
        .map(|&(name, r, k)| {
            let golden = repo("golden/scenes").join(name).join(frame_file_name(k));
            check
                .check(&r.render_frame(k), &golden)
                .unwrap_or_else(|e| panic!("{e}"))
        })
        .collect();
    assert_all_pass("scene", outcomes);
}

#[test]
fn every_example_plot_matches_its_golden() {
    let check = GoldenCheck::new(Tolerance::for_renders());
    let plots = examples().1;
    assert!(!plots.is_empty());
    let outcomes: Vec<GoldenOutcome> = plots
        .par_iter()
        .map(|(name, path)| {
            let plot = Plot::load(path).unwrap_or_else(|e| panic!("{e}"));
            let golden = repo("golden/plots").join(format!("{name}.png"));
            check
                .check(&plot.render(), &golden)
                .unwrap_or_else(|e| panic!("{e}"))
        })
        .collect();
    assert_all_pass("plot", outcomes);
}

#[test]
fn every_golden_belongs_to_an_example() {
    // A golden left behind by a renamed or deleted scene would never be checked.
    let (scenes, plots) = examples();
    let scenes: Vec<String> = scenes.into_iter().map(|(n, _)| n).collect();
    let plots: Vec<String> = plots.into_iter().map(|(n, _)| format!("{n}.png")).collect();
    for e in std::fs::read_dir(repo("golden/scenes")).unwrap() {
        let name = e.unwrap().file_name().into_string().unwrap();
        assert!(
            scenes.contains(&name),
            "golden/scenes/{name} has no scenes/{name}.toml"
        );
    }
    for e in std::fs::read_dir(repo("golden/plots")).unwrap() {
        let name = e.unwrap().file_name().into_string().unwrap();
        if name.ends_with(".new.png") || name.ends_with(".diff.png") {
            continue;
        }
        assert!(
            plots.contains(&name),
            "golden/plots/{name} has no plot file"
        );
    }
}

/// Copies `golden/scenes/NAME/frame_*.png` and the scene into a temp dir.
fn scene_copy(t: &Path, name: &str) -> (PathBuf, PathBuf) {
    let gold = t.join("golden");
    std::fs::create_dir_all(&gold).unwrap();
    for e in std::fs::read_dir(repo("golden/scenes").join(name)).unwrap() {
        let p = e.unwrap().path();
        let n = p.file_name().unwrap().to_string_lossy().into_owned();
        if n.starts_with("frame_") && !n.contains(".new") && !n.contains(".diff") {
            std::fs::copy(&p, gold.join(&n)).unwrap();
        }
    }
    let scene = t.join(format!("{name}.toml"));
    std::fs::copy(repo("scenes").join(format!("{name}.toml")), &scene).unwrap();
    (scene, gold)
}

#[test]
fn check_passes_on_the_goldens_and_fails_on_a_changed_scene() {
    let t = tmp();
    let (scene, gold) = scene_copy(t.path(), "robot-arm");
    let size = format!("{}x{}", SIZE.0, SIZE.1);
    let check = |report: &str| {
        run(flipbook(t.path())
            .args(["check"])
            .arg(&scene)
            .arg("--golden")
            .arg(&gold)
            .args(["--size", &size, "--report", report]))
    };
    // Unchanged: the CLI agrees with the library harness.
    let o = check("ok.html");
    assert_status(&o, 0);
    assert!(stdout(&o).contains(" 0 fail"), "{}", stdout(&o));

    // A deliberate change: the upper bone turns from terracotta to bright green.
    let text = std::fs::read_to_string(&scene).unwrap();
    assert!(text.contains("#e07a5f"));
    std::fs::write(&scene, text.replace("#e07a5f", "#00ff00")).unwrap();
    let o = check("report.html");
    assert_status(&o, 1);
    let out = stdout(&o);
    assert!(out.contains("FAIL"), "{out}");
    let diff = gold.join("frame_0000.diff.png");
    assert!(diff.exists(), "no diff image; stdout:\n{out}");
    assert!(gold.join("frame_0000.new.png").exists());
    let d = flipbook::read_png(&diff).unwrap().image;
    let reds = d.pixels.chunks(3).filter(|p| *p == [255, 0, 0]).count();
    assert!(reds > 20, "the recoloured bone shows in red: {reds} pixels");
    let html = std::fs::read_to_string(t.path().join("report.html")).unwrap();
    assert!(
        html.contains("<h2>golden/frame_0000.png</h2>"),
        "report names the failing frame"
    );
    assert!(html.contains("data:image/png;base64,"));
}

#[test]
fn update_blesses_and_still_fails_then_passes() {
    let t = tmp();
    let (scene, gold) = scene_copy(t.path(), "robot-arm");
    let text = std::fs::read_to_string(&scene).unwrap();
    std::fs::write(&scene, text.replace("#e07a5f", "#00ff00")).unwrap();
    let size = format!("{}x{}", SIZE.0, SIZE.1);
    let check = |update: bool| {
        let mut cmd = flipbook(t.path());
        cmd.args(["check"])
            .arg(&scene)
            .arg("--golden")
            .arg(&gold)
            .args(["--size", &size]);
        if update {
            cmd.env("FLIPBOOK_UPDATE", "1");
        }
        run(&mut cmd)
    };
    let o = check(true);
    assert_status(&o, 1);
    assert!(stdout(&o).contains("NEW"), "{}", stdout(&o));
    assert!(!gold.join("frame_0000.diff.png").exists());
    assert_status(&check(false), 0);
}

#[test]
fn check_handles_plots_and_picks_frames() {
    let t = tmp();
    let gold = t.path().join("g");
    let plot = repo("scenes/plots/catmull-rom.toml");
    // A plot checks against DIR/NAME.png: missing → exit 1 naming the fix, then bless.
    let o = run(flipbook(t.path())
        .arg("check")
        .arg(&plot)
        .arg("--golden")
        .arg(&gold));
    assert_status(&o, 1);
    assert!(stdout(&o).contains("FLIPBOOK_UPDATE=1"), "{}", stdout(&o));
    let o = run(flipbook(t.path())
        .arg("check")
        .arg(&plot)
        .arg("--golden")
        .arg(&gold)
        .arg("--update"));
    assert_status(&o, 1);
    assert!(gold.join("catmull-rom.png").exists());
    let o = run(flipbook(t.path())
        .arg("check")
        .arg(&plot)
        .arg("--golden")
        .arg(&gold));
    assert_status(&o, 0);

    // Scenes: --frames picks the frames; later runs check the frames that have goldens.
    let scene = repo("scenes/loop.toml");
    let sg = t.path().join("s");
    let run_check = |size: &str, extra: &[&str]| {
        run(flipbook(t.path())
            .arg("check")
            .arg(&scene)
            .arg("--golden")
            .arg(&sg)
            .args(["--size", size])
            .args(extra))
    };
    assert_status(
        &run_check("32x18", &["--frames", "3,10..12", "--update"]),
        1,
    );
    let mut made: Vec<String> = std::fs::read_dir(&sg)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    made.sort();
    assert_eq!(made, ["frame_0003.png", "frame_0010.png", "frame_0011.png"]);
    let o = run_check("32x18", &[]);
    assert_status(&o, 0);
    assert!(
        stdout(&o).contains("total: 3 images checked, 3 match, 0 fail"),
        "{}",
        stdout(&o)
    );
    // At another size every frame is a size mismatch.
    let o = run_check("16x9", &[]);
    assert_status(&o, 1);
    assert!(
        stdout(&o).contains("size differs: golden 32×18, actual 16×9"),
        "{}",
        stdout(&o)
    );
}

#[test]
fn check_refuses_bad_input_with_exit_2() {
    let t = tmp();
    let scene = repo("scenes/loop.toml");
    let plot = repo("scenes/plots/catmull-rom.toml");
    std::fs::write(t.path().join("file"), "x").unwrap();
    let cases: Vec<(Vec<&std::ffi::OsStr>, &str)> = vec![
        (
            vec!["nope.toml".as_ref(), "--golden".as_ref(), "g".as_ref()],
            "`nope.toml` does not exist",
        ),
        (
            vec![scene.as_os_str(), "--golden".as_ref(), "file".as_ref()],
            "is a file",
        ),
        (
            vec![
                scene.as_os_str(),
                "--golden".as_ref(),
                "g".as_ref(),
                "--frames".as_ref(),
                "5000".as_ref(),
            ],
            "the scene has 48 frames",
        ),
        (
            vec![
                scene.as_os_str(),
                "--golden".as_ref(),
                "g".as_ref(),
                "--frames".as_ref(),
                "a-b".as_ref(),
            ],
            "is not a frame or range",
        ),
        (
            vec![
                plot.as_os_str(),
                "--golden".as_ref(),
                "g".as_ref(),
                "--frames".as_ref(),
                "1".as_ref(),
            ],
            "is a plot file",
        ),
        (
            vec![
                scene.as_os_str(),
                "--golden".as_ref(),
                "g".as_ref(),
                "--threshold".as_ref(),
                "7".as_ref(),
            ],
            "outside [0, 1]",
        ),
    ];
    for (args, needle) in cases {
        let o = run(flipbook(t.path()).arg("check").args(&args));
        assert_status(&o, 2);
        let e = crate::util::stderr(&o);
        assert!(e.contains(needle), "{args:?}: no `{needle}` in\n{e}");
    }
    assert!(!t.path().join("g").exists(), "a refused run writes nothing");
}

#[test]
fn rendered_frames_diff_against_the_golden_directory() {
    // `flipbook render` + `flipbook diff` on directories: the rendered frame matches its
    // golden, the two goldens not rendered are reported missing.
    let t = tmp();
    let size = format!("{}x{}", SIZE.0, SIZE.1);
    let o = run(flipbook(t.path())
        .arg("render")
        .arg(repo("scenes/robot-arm.toml"))
        .args(["-o", "out", "--size", &size, "--frames", "36", "-q"]));
    assert_status(&o, 0);
    let o = run(flipbook(t.path())
        .arg("diff")
        .arg(repo("golden/scenes/robot-arm"))
        .args(["out", "--report", "r.html"]));
    assert_status(&o, 1);
    let s = stdout(&o);
    assert!(s.contains("ok   frame_0036.png: 0 pixels differ"), "{s}");
    assert!(s.contains("FAIL frame_0000.png: missing"), "{s}");
    assert!(s.contains("FAIL frame_0072.png: missing"), "{s}");
    assert!(
        s.contains("total: 3 pairs, 1 match, 2 differ (2 missing)"),
        "{s}"
    );
}
