//! `flipbook review`: accept, reject, accept from an artifact folder, prune, and the
//! refusals (nothing pending; no flag off a terminal).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use crate::golden::SIZE;
use crate::util::{assert_status, flipbook, repo, run, stderr, stdout, tmp};

/// A golden root `g/` with robot-arm's goldens under `g/arm/`, and the scene recoloured so
/// that every frame fails.
fn setup(t: &Path) -> (PathBuf, PathBuf) {
    let gold = t.join("g/arm");
    std::fs::create_dir_all(&gold).unwrap();
    for k in ["frame_0000.png", "frame_0036.png"] {
        std::fs::copy(repo("golden/scenes/robot-arm").join(k), gold.join(k)).unwrap();
    }
    let text = std::fs::read_to_string(repo("scenes/robot-arm.toml")).unwrap();
    let scene = t.join("arm.toml");
    std::fs::write(&scene, text.replace("#e07a5f", "#00ff00")).unwrap();
    (scene, gold)
}

fn check(t: &Path, scene: &Path, extra: &[&str]) -> std::process::Output {
    run(flipbook(t)
        .arg("check")
        .arg(scene)
        .args([
            "--golden",
            "g/arm",
            "--size",
            &format!("{}x{}", SIZE.0, SIZE.1),
        ])
        .args(extra))
}

fn review(t: &Path, args: &[&str]) -> std::process::Output {
    run(flipbook(t).args(["review", "--golden", "g"]).args(args))
}

#[test]
fn accept_makes_the_new_image_the_golden() {
    let t = tmp();
    let (scene, gold) = setup(t.path());
    assert_status(&check(t.path(), &scene, &[]), 1);
    let new = gold.join("frame_0000.new.png");
    assert!(new.exists() && gold.join("frame_0000.diff.png").exists());
    // Off a terminal without a flag: listed with metrics, then refused.
    let o = review(t.path(), &[]);
    assert_status(&o, 2);
    assert!(
        stdout(&o).contains("pending arm/frame_0000.png:"),
        "{}",
        stdout(&o)
    );
    assert!(stdout(&o).contains("pixels differ"), "{}", stdout(&o));
    assert!(
        stderr(&o).contains("--accept or --reject"),
        "{}",
        stderr(&o)
    );
    let new_bytes = std::fs::read(&new).unwrap();
    let o = review(t.path(), &["--accept"]);
    assert_status(&o, 0);
    assert!(
        stdout(&o).contains("2 accepted, 0 rejected"),
        "{}",
        stdout(&o)
    );
    assert_eq!(
        std::fs::read(gold.join("frame_0000.png")).unwrap(),
        new_bytes
    );
    assert!(!new.exists() && !gold.join("frame_0000.diff.png").exists());
    assert_status(&check(t.path(), &scene, &[]), 0);
    // Now nothing is pending.
    let o = review(t.path(), &["--accept"]);
    assert_status(&o, 2);
    assert!(stderr(&o).contains("nothing to review"), "{}", stderr(&o));
}

#[test]
fn reject_deletes_only_the_matching_proposals() {
    let t = tmp();
    let (scene, gold) = setup(t.path());
    let before = std::fs::read(gold.join("frame_0000.png")).unwrap();
    assert_status(&check(t.path(), &scene, &[]), 1);
    let o = review(t.path(), &["--reject", "arm/frame_0000*"]);
    assert_status(&o, 0);
    assert!(
        stdout(&o).contains("0 accepted, 1 rejected"),
        "{}",
        stdout(&o)
    );
    assert_eq!(std::fs::read(gold.join("frame_0000.png")).unwrap(), before);
    assert!(!gold.join("frame_0000.new.png").exists());
    assert!(
        gold.join("frame_0036.new.png").exists(),
        "not matched, still pending"
    );
    let o = review(t.path(), &["--reject", "nothing/*"]);
    assert_status(&o, 2);
    assert!(stderr(&o).contains("matching the patterns"));
    let o = review(t.path(), &["--accept", "[oops"]);
    assert_status(&o, 2);
    assert!(
        stderr(&o).contains("`[oops` is not a glob"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn accept_from_an_artifact_folder() {
    let t = tmp();
    let (scene, gold) = setup(t.path());
    // CI writes the artifacts into art/ (nothing beside the goldens)...
    assert_status(&check(t.path(), &scene, &["--out", "art"]), 1);
    assert!(t.path().join("art/frame_0000.new.png").exists());
    assert!(!gold.join("frame_0000.new.png").exists());
    // ...which a developer downloads and accepts into the golden directory.
    let o =
        run(flipbook(t.path()).args(["review", "--golden", "g/arm", "--from", "art", "--accept"]));
    assert_status(&o, 0);
    assert!(stdout(&o).contains("2 accepted"), "{}", stdout(&o));
    assert!(
        t.path().join("art/frame_0000.new.png").exists(),
        "the artifact is copied"
    );
    assert_status(&check(t.path(), &scene, &[]), 0);
}

#[test]
fn prune_lists_then_removes_goldens_without_a_scene() {
    let t = tmp();
    let (_, gold) = setup(t.path());
    std::fs::create_dir_all(t.path().join("s")).unwrap();
    std::fs::write(t.path().join("s/arm.toml"), "").unwrap();
    std::fs::write(t.path().join("s/curve.toml"), "").unwrap();
    let gone = t.path().join("g/gone/frame_0000.png");
    std::fs::create_dir_all(gone.parent().unwrap()).unwrap();
    std::fs::copy(gold.join("frame_0000.png"), &gone).unwrap();
    let plot = t.path().join("g/plots/curve.png");
    std::fs::create_dir_all(plot.parent().unwrap()).unwrap();
    std::fs::copy(gold.join("frame_0000.png"), &plot).unwrap();
    let o = review(t.path(), &["--prune", "--scenes", "s"]);
    assert_status(&o, 0);
    let out = stdout(&o);
    assert!(out.contains("unreferenced g/gone/frame_0000.png"), "{out}");
    assert!(out.contains("1 unreferenced"), "{out}");
    assert!(gone.exists(), "listed, not removed");
    let o = review(t.path(), &["--prune", "--scenes", "s", "--yes"]);
    assert_status(&o, 0);
    assert!(!gone.exists());
    assert!(plot.exists() && gold.join("frame_0000.png").exists());
}

#[test]
fn on_a_terminal_review_asks_for_each_change() {
    // A pseudo-terminal from util-linux `script`; skipped when it is not installed.
    if Command::new("script").arg("--version").output().is_err() {
        eprintln!("skipped: `script` (util-linux) is not installed, no pseudo-terminal");
        return;
    }
    let t = tmp();
    let (scene, gold) = setup(t.path());
    assert_status(&check(t.path(), &scene, &[]), 1);
    let before = std::fs::read(gold.join("frame_0036.png")).unwrap();
    let cmd = format!("{} review --golden g", env!("CARGO_BIN_EXE_flipbook"));
    let mut child = Command::new("script")
        .args(["-qec", &cmd, "/dev/null"])
        .current_dir(t.path())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    // Accept the first change, reject the second.
    child.stdin.take().unwrap().write_all(b"a\nr\n").unwrap();
    let o = child.wait_with_output().unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("[a]ccept, [r]eject, [s]kip, [q]uit?"), "{out}");
    assert!(
        out.contains("1 accepted, 1 rejected, 0 skipped of 2"),
        "{out}"
    );
    assert!(!gold.join("frame_0000.new.png").exists() && !gold.join("frame_0036.new.png").exists());
    assert_eq!(
        std::fs::read(gold.join("frame_0036.png")).unwrap(),
        before,
        "rejected"
    );
}
