//! The CI reporters on `diff` and `check`: JUnit XML read back by a JUnit consumer
//! (`junit-parser`), the JSON file, and GitHub Actions annotations and job summary under a
//! simulated Actions environment; plus `--metric flip` through the CLI.

use std::path::Path;

use crate::diff::png;
use crate::golden::SIZE;
use crate::util::{assert_status, flipbook, repo, run, stderr, stdout, tmp};

const MAGENTA: [u8; 3] = [255, 0, 255];

/// Two directories: frame_0000 equal, frame_0001 with 3 changed pixels.
fn two_dirs(t: &Path) {
    png(t, "a/frame_0000.png", &[]);
    png(t, "b/frame_0000.png", &[]);
    png(t, "a/frame_0001.png", &[]);
    png(
        t,
        "b/frame_0001.png",
        &[((3, 3), MAGENTA), ((9, 4), MAGENTA), ((20, 10), MAGENTA)],
    );
}

fn parse_junit(path: &Path) -> junit_parser::TestSuites {
    let f = std::fs::File::open(path).unwrap();
    junit_parser::from_reader(std::io::BufReader::new(f)).expect("valid JUnit XML")
}

#[test]
fn diff_writes_junit_json_annotations_and_a_step_summary() {
    let t = tmp();
    two_dirs(t.path());
    let summary = t.path().join("summary.md");
    std::fs::write(&summary, "# earlier step\n").unwrap();
    let o = run(flipbook(t.path())
        .args(["diff", "a", "b", "-o", "d", "--report", "r.html"])
        .args(["--junit", "junit.xml", "--json", "out.json"])
        .env("GITHUB_ACTIONS", "true")
        .env("GITHUB_STEP_SUMMARY", &summary));
    assert_status(&o, 1);

    let suites = parse_junit(&t.path().join("junit.xml"));
    assert_eq!((suites.tests, suites.failures), (2, 1));
    let suite = &suites.suites[0];
    assert_eq!(suite.cases.len(), 2);
    let case = |n: &str| suite.cases.iter().find(|c| c.original_name == n).unwrap();
    let ok = case("frame_0000.png");
    assert_eq!(ok.classname.as_deref(), Some("flipbook diff"));
    assert!(ok.status.is_success());
    let bad = case("frame_0001.png");
    let f = bad.status.failure_as_ref();
    assert!(f.message.contains("3 pixels differ"), "{}", f.message);
    assert!(f.message.contains("largest distance"), "{}", f.message);
    assert!(f.text.contains("d/frame_0001.png"), "diff path: {}", f.text);
    assert!(f.text.contains("r.html"), "report path: {}", f.text);
    assert!(f.text.contains("different_pixels: 3"), "{}", f.text);

    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(t.path().join("out.json")).unwrap()).unwrap();
    assert_eq!(json["pairs"], 2);
    assert_eq!(json["failures"], 1);
    let cases = json["cases"].as_array().unwrap();
    assert_eq!(cases[1]["metrics"]["different_pixels"], 3.0);
    assert_eq!(cases[1]["passed"], false);
    assert_eq!(cases[0]["metrics"]["different_pixels"], 0.0);

    let out = stdout(&o);
    let errors: Vec<&str> = out.lines().filter(|l| l.starts_with("::error ")).collect();
    assert_eq!(errors.len(), 1, "{out}");
    assert!(
        errors[0].starts_with("::error file=a/frame_0001.png,title=flipbook diff%3A frame_0001.png differs::3 pixels differ"),
        "{}",
        errors[0]
    );
    let md = std::fs::read_to_string(&summary).unwrap();
    assert!(md.starts_with("# earlier step\n"), "appended, not replaced");
    assert!(md.contains("1 of 2 pairs differ"), "{md}");
    assert!(
        md.contains("| ❌ | `frame_0001.png` | 3 pixels differ"),
        "{md}"
    );
    assert!(md.contains("| ✅ | `frame_0000.png` |"), "{md}");
}

#[test]
fn without_github_actions_no_annotations_are_printed() {
    let t = tmp();
    two_dirs(t.path());
    let summary = t.path().join("summary.md");
    let o = run(flipbook(t.path())
        .args(["diff", "a", "b"])
        .env_remove("GITHUB_ACTIONS")
        .env("GITHUB_STEP_SUMMARY", &summary));
    assert_status(&o, 1);
    assert!(!stdout(&o).contains("::error"));
    assert!(!summary.exists());
}

#[test]
fn check_reports_each_frame_as_a_testcase() {
    let t = tmp();
    let gold = t.path().join("golden");
    std::fs::create_dir_all(&gold).unwrap();
    for k in ["frame_0000.png", "frame_0036.png"] {
        std::fs::copy(repo("golden/scenes/robot-arm").join(k), gold.join(k)).unwrap();
    }
    let text = std::fs::read_to_string(repo("scenes/robot-arm.toml")).unwrap();
    let scene = t.path().join("robot-arm.toml");
    std::fs::write(&scene, text.replace("#e07a5f", "#00ff00")).unwrap();
    let summary = t.path().join("summary.md");
    let o = run(flipbook(t.path())
        .arg("check")
        .arg(&scene)
        .args([
            "--golden",
            "golden",
            "--size",
            &format!("{}x{}", SIZE.0, SIZE.1),
        ])
        .args(["--junit", "j.xml", "--json", "j.json"])
        .env("GITHUB_ACTIONS", "true")
        .env("GITHUB_STEP_SUMMARY", &summary));
    assert_status(&o, 1);
    let suites = parse_junit(&t.path().join("j.xml"));
    assert_eq!(suites.tests, 2);
    assert!(suites.failures >= 1);
    let case = &suites.suites[0].cases[0];
    assert_eq!(case.original_name, "frame_0000.png");
    let f = case.status.failure_as_ref();
    assert!(f.message.contains("pixels differ"), "{}", f.message);
    assert!(f.text.contains("frame_0000.diff.png"), "{}", f.text);
    assert!(
        stdout(&o).contains("::error file=golden/frame_0000.png,"),
        "{}",
        stdout(&o)
    );
    assert!(std::fs::read_to_string(&summary)
        .unwrap()
        .contains("frame_0000.png"));
}

#[test]
fn an_unwritable_junit_path_is_refused_before_any_work() {
    let t = tmp();
    two_dirs(t.path());
    for (flag, path, needle) in [
        ("--junit", "no/such/dir/j.xml", "does not exist"),
        ("--junit", "a", "is a directory"),
        ("--json", "no/x.json", "does not exist"),
    ] {
        let o = run(flipbook(t.path()).args(["diff", "a", "b", "-o", "d", flag, path]));
        assert_status(&o, 2);
        let e = stderr(&o);
        assert!(
            e.contains(flag) && e.contains(path) && e.contains(needle),
            "{e}"
        );
        assert!(!t.path().join("d").exists(), "nothing ran");
    }
}

#[test]
fn flip_metric_reports_and_thresholds() {
    let t = tmp();
    png(t.path(), "a.png", &[]);
    png(t.path(), "b.png", &[((7, 11), MAGENTA)]);
    let o = run(flipbook(t.path()).args([
        "diff", "a.png", "b.png", "--metric", "flip", "-o", "map.png", "--json", "f.json",
    ]));
    assert_status(&o, 0);
    assert!(stdout(&o).contains("FLIP mean"), "{}", stdout(&o));
    let map = flipbook::read_png(&t.path().join("map.png")).unwrap().image;
    assert_eq!((map.width, map.height), (32, 20));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(t.path().join("f.json")).unwrap()).unwrap();
    let mean = json["cases"][0]["metrics"]["flip_mean"].as_f64().unwrap();
    let max = json["cases"][0]["metrics"]["flip_max"].as_f64().unwrap();
    assert!(mean > 0.0 && max > mean, "{mean} {max}");
    // The worst pixel in the map is the magma colour of the maximum.
    let want = flipbook::MAGMA[(255.0 * max + 0.5) as usize];
    assert!(map.pixels.chunks(3).any(|p| p == want));
    // A mean limit below the mean fails; one above passes; percentiles likewise.
    let lim = |args: &[&str]| {
        run(flipbook(t.path())
            .args(["diff", "a.png", "b.png", "--metric", "flip"])
            .args(args))
    };
    assert_status(&lim(&["--max-flip-mean", &format!("{}", mean * 0.9)]), 1);
    assert_status(&lim(&["--max-flip-mean", &format!("{}", mean * 1.1)]), 0);
    assert_status(
        &lim(&["--max-flip-percentile", &format!("100={}", max * 0.9)]),
        1,
    );
    assert_status(&lim(&["--max-flip-percentile", "50=0.5"]), 0);
    // Both metrics: pixelmatch fails the pair, one case carries both sets of metrics.
    let o = lim(&["--metric", "pixelmatch,flip", "--json", "both.json"]);
    assert_status(&o, 1);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(t.path().join("both.json")).unwrap())
            .unwrap();
    assert_eq!(json["pairs"], 1);
    let m = &json["cases"][0]["metrics"];
    assert_eq!(m["different_pixels"], 1.0);
    assert!(m["flip_mean"].as_f64().unwrap() > 0.0);
}

#[test]
fn unknown_metric_and_bad_limits_exit_2() {
    let t = tmp();
    png(t.path(), "a.png", &[]);
    png(t.path(), "b.png", &[]);
    for (args, needle) in [
        (vec!["--metric", "ssim"], "ssim"),
        (
            vec!["--metric", "flip", "--max-flip-mean", "2"],
            "outside [0, 1]",
        ),
        (
            vec!["--metric", "flip", "--max-flip-percentile", "99"],
            "PERCENTILE=LIMIT",
        ),
        (
            vec!["--metric", "flip", "--max-flip-percentile", "101=0.1"],
            "[0, 100]",
        ),
        (vec!["--metric", "flip", "--ppd", "0"], "--ppd"),
        (vec!["--max-delta", "300"], "0 to 255"),
        (
            vec!["--metric", "flip", "--report", "r.html"],
            "--metric pixelmatch,flip",
        ),
    ] {
        let o = run(flipbook(t.path())
            .args(["diff", "a.png", "b.png"])
            .args(&args));
        assert_status(&o, 2);
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
    }
}

#[test]
fn a_git_lfs_pointer_golden_says_run_git_lfs_pull() {
    let t = tmp();
    png(t.path(), "b.png", &[]);
    std::fs::write(
        t.path().join("a.png"),
        "version https://git-lfs.github.com/spec/v1\noid sha256:4d7a214614ab2935c943f9e0ff69d22eadbb8f32b1258daaa5e2ca24d17e2393\nsize 1234\n",
    )
    .unwrap();
    for metric in ["pixelmatch", "flip"] {
        let o = run(flipbook(t.path()).args(["diff", "a.png", "b.png", "--metric", metric]));
        assert_status(&o, 2);
        assert!(
            stderr(&o).contains("`a.png` is a Git LFS pointer: run `git lfs pull`"),
            "{}",
            stderr(&o)
        );
    }
}
