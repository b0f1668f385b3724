//! Helpers for running the real binary (after ripgrep's `tests/util.rs`).

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The repository root (where `Cargo.toml`, `scenes/` and `golden/` are).
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A path under the repository root.
pub fn repo(rel: &str) -> PathBuf {
    root().join(rel)
}

/// A fresh temporary directory, removed when dropped.
pub fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().expect("temporary directory")
}

/// A `flipbook` command run in `dir`.
pub fn flipbook(dir: &Path) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_flipbook"));
    cmd.current_dir(dir);
    cmd.env_remove("FLIPBOOK_UPDATE");
    cmd
}

/// Runs the command and returns its output, printing it when a later assertion fails.
pub fn run(cmd: &mut Command) -> Output {
    cmd.output().expect("run flipbook")
}

/// stdout as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Asserts the exit status, showing both streams when it is not the expected one.
#[track_caller]
pub fn assert_status(o: &Output, code: i32) {
    assert_eq!(
        o.status.code(),
        Some(code),
        "expected exit {code}\n--- stdout\n{}\n--- stderr\n{}",
        stdout(o),
        stderr(o)
    );
    if code == 2 {
        // Every refusal of the suite: its message says each thing once.
        assert_no_repeated_clause(&stderr(o));
    }
}

/// Asserts that no line of `text` says the same clause twice: clauses are the pieces of a
/// line between `: ` and `; ` (an error printed again by its own source would repeat one).
/// Pieces shorter than 12 characters (`error`, a line number) may repeat.
#[track_caller]
pub fn assert_no_repeated_clause(text: &str) {
    for line in text.lines() {
        let mut seen = std::collections::HashSet::new();
        for clause in line.split(": ").flat_map(|c| c.split("; ")) {
            let clause = clause.trim();
            if clause.chars().count() >= 12 && !seen.insert(clause) {
                panic!("this line says `{clause}` twice:\n{line}");
            }
        }
    }
}

/// Writes `text` to `dir/name` and returns the path.
pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    if let Some(parent) = p.parent() {
        std::fs::create_dir_all(parent).unwrap();
    }
    std::fs::write(&p, text).unwrap();
    p
}

/// A Khronos sample under `../shared/gltf-samples`, or `None` where it is absent (said on
/// stderr, so a skipped check shows in the test output).
pub fn gltf_sample(rel: &str) -> Option<PathBuf> {
    let p = root().join("../shared/gltf-samples").join(rel);
    if p.exists() {
        Some(p)
    } else {
        eprintln!("skipped: {} is absent", p.display());
        None
    }
}

/// Whether Debian's chromium runs here (`.ci/run` installs it).
pub fn chromium_runs() -> bool {
    Command::new("chromium")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
}

/// Headless Chromium on `url` with a `width`×`height` window, a fresh profile in `dir`
/// (`profile-TAG`), the flags a machine without network needs, and `extra` flags.
pub fn headless(dir: &Path, tag: &str, url: &str, window: (u32, u32), extra: &[&str]) -> Output {
    Command::new("chromium")
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--allow-file-access-from-files",
            "--virtual-time-budget=3000",
        ])
        .arg(format!("--window-size={},{}", window.0, window.1))
        .arg(format!(
            "--user-data-dir={}",
            dir.join(format!("profile-{tag}")).display()
        ))
        .args(extra)
        .arg(url)
        .output()
        .expect("run chromium")
}

/// The page at `url` as headless Chromium leaves it after its scripts ran (`--dump-dom`), or
/// `None`, said on stderr, where Chromium is installed but cannot run here.
pub fn headless_dom(dir: &Path, tag: &str, url: &str, window: (u32, u32)) -> Option<String> {
    let o = headless(dir, tag, url, window, &["--dump-dom"]);
    let dom = String::from_utf8_lossy(&o.stdout).into_owned();
    if !o.status.success() || dom.is_empty() {
        eprintln!(
            "skipped: chromium cannot run here: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        return None;
    }
    Some(dom)
}

/// Renders `file` at 160×90 into `dir/name/` (with `extra` arguments, `--frames …` say) and
/// returns that directory; the render must succeed.
pub fn render_small(dir: &Path, file: &Path, name: &str, extra: &[&str]) -> PathBuf {
    let out = dir.join(name);
    let o = run(flipbook(dir)
        .arg("render")
        .arg(file)
        .arg("-o")
        .arg(&out)
        .args(["--size", "160x90", "-q"])
        .args(extra));
    assert_status(&o, 0);
    out
}
