//! The commands of README.md and GUIDE.md, run as a reader would run them, so the docs
//! cannot drift from what flipbook does and prints.
//!
//! Each document runs top to bottom in one fresh directory holding copies of `scenes/` and
//! `golden/`, with the built `flipbook` first on PATH:
//!
//! - a fenced block right after `<!-- file: NAME -->` is written to `NAME` (the reader saving
//!   the example);
//! - in a `console` block, each `$ COMMAND` line is run by bash (stdout and stderr together),
//!   must exit 0 or 1 (1: a difference found), and must print exactly the lines under it,
//!   once durations (`in 0.41 s`, `(58.5 frames/s)`) are replaced by `…`;
//! - in an `sh` block, each command line must exit 0. `cargo …` lines (the build and the
//!   test suite, which CI runs itself) and `git …` lines are not run; `cargo run --release --`
//!   is run as `flipbook`.
//!
//! Blocks of other languages (toml, text, yaml, bash, js) are not run here; the farm
//! examples are run by `farm_examples.rs`. `FLIPBOOK_UPDATE_DOCS=1` rewrites the printed
//! lines of every console block with what the commands print, and still fails, so that
//! rewritten docs are read before they are committed.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::util::{repo, tmp};

/// One fenced block: its language, its lines, where its body starts (0-based line), and
/// the file it is saved as, if any.
struct Block {
    lang: String,
    first: usize,
    lines: Vec<String>,
    file: Option<String>,
}

fn blocks(text: &str) -> Vec<Block> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    let mut i = 0;
    let mut file = None;
    while i < lines.len() {
        let line = lines[i];
        if let Some(rest) = line.strip_prefix("<!-- file: ") {
            file = Some(rest.trim_end_matches("-->").trim().to_string());
        } else if let Some(lang) = line.strip_prefix("```") {
            let first = i + 1;
            let mut j = first;
            while j < lines.len() && !lines[j].starts_with("```") {
                j += 1;
            }
            out.push(Block {
                lang: lang.trim().to_string(),
                first,
                lines: lines[first..j].iter().map(|s| s.to_string()).collect(),
                file: file.take(),
            });
            i = j;
        } else if !line.trim().is_empty() {
            file = None;
        }
        i += 1;
    }
    out
}

/// Durations vary from run to run: `in 0.41 s` → `in … s`, `(58.5 frames/s)` → `(… frames/s)`.
fn normalise(line: &str) -> String {
    let mut out = String::new();
    let mut rest = line;
    while !rest.is_empty() {
        let digits = rest
            .char_indices()
            .find(|(_, c)| !(c.is_ascii_digit() || *c == '.'))
            .map_or(rest.len(), |(k, _)| k);
        let starts_number = digits > 0
            && (out.ends_with("in ") || out.ends_with('('))
            && rest[..digits].contains(['0', '1', '2', '3', '4', '5', '6', '7', '8', '9']);
        let unit = &rest[digits..];
        if starts_number
            && (unit.starts_with(" s") || unit.starts_with(" frames/s") || unit.starts_with(" ms"))
        {
            out.push('…');
            rest = unit;
        } else {
            let c = rest.chars().next().unwrap();
            out.push(c);
            rest = &rest[c.len_utf8()..];
        }
    }
    out.trim_end().to_string()
}

fn copy_dir(from: &Path, to: &Path) {
    fs::create_dir_all(to).unwrap();
    for entry in fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            fs::copy(entry.path(), &target).unwrap();
        }
    }
}

fn path_with_flipbook() -> String {
    let bin = PathBuf::from(env!("CARGO_BIN_EXE_flipbook"));
    let dir = bin.parent().unwrap().display().to_string();
    format!("{dir}:{}", std::env::var("PATH").unwrap_or_default())
}

/// Runs `command` in `dir` with bash; returns the exit code and the output's lines.
fn shell(dir: &Path, command: &str) -> (Option<i32>, Vec<String>) {
    let out = Command::new("bash")
        .arg("-c")
        .arg(format!("exec 2>&1; {command}"))
        .current_dir(dir)
        .env("PATH", path_with_flipbook())
        .env_remove("FLIPBOOK_UPDATE")
        .env_remove("GITHUB_ACTIONS")
        .env_remove("CI")
        .output()
        .expect("run bash");
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    (
        out.status.code(),
        text.lines().map(str::to_string).collect(),
    )
}

/// The command an `sh` line stands for, or None when the docs test does not run it.
fn sh_command(line: &str) -> Option<String> {
    let line = line.trim();
    if line.is_empty() || line.starts_with('#') {
        return None;
    }
    if let Some(rest) = line.strip_prefix("cargo run --release -- ") {
        return Some(format!("flipbook {rest}"));
    }
    let skipped = ["cargo ", "git ", "bash .ci/run", "FLIPBOOK_UPDATE=1 cargo "];
    if skipped.iter().any(|s| line.starts_with(s)) {
        return None;
    }
    Some(line.to_string())
}

/// Runs every command of `doc`; returns the failures (and, when updating, the new text).
fn run_doc(doc: &str) -> (Vec<String>, String) {
    let text = fs::read_to_string(repo(doc)).unwrap();
    let dir = tmp();
    copy_dir(&repo("scenes"), &dir.path().join("scenes"));
    copy_dir(&repo("golden"), &dir.path().join("golden"));
    let mut failures = Vec::new();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    // Rewrites go bottom-up so that earlier line numbers stay valid.
    let mut rewrites: Vec<(usize, usize, Vec<String>)> = Vec::new();
    let mut ran = 0;
    for block in blocks(&text) {
        if let Some(name) = &block.file {
            let path = dir.path().join(name);
            fs::create_dir_all(path.parent().unwrap()).unwrap();
            fs::write(&path, block.lines.join("\n") + "\n").unwrap();
        }
        match block.lang.as_str() {
            "console" => {
                let mut k = 0;
                let mut new_body = Vec::new();
                while k < block.lines.len() {
                    let Some(command) = block.lines[k].strip_prefix("$ ") else {
                        failures.push(format!(
                            "{doc}:{}: a console block must start with `$ `",
                            block.first + k + 1
                        ));
                        break;
                    };
                    let at = block.first + k + 1;
                    let mut expected = Vec::new();
                    k += 1;
                    while k < block.lines.len() && !block.lines[k].starts_with("$ ") {
                        expected.push(block.lines[k].clone());
                        k += 1;
                    }
                    let (code, actual) = shell(dir.path(), command);
                    ran += 1;
                    new_body.push(format!("$ {command}"));
                    new_body.extend(actual.iter().cloned());
                    if !matches!(code, Some(0) | Some(1)) {
                        failures.push(format!(
                            "{doc}:{at}: `{command}` exited {code:?}:\n{}",
                            actual.join("\n")
                        ));
                    }
                    let want: Vec<String> = expected.iter().map(|l| normalise(l)).collect();
                    let got: Vec<String> = actual.iter().map(|l| normalise(l)).collect();
                    if want != got {
                        failures.push(format!(
                            "{doc}:{at}: `{command}` printed\n{}\nwhere the docs show\n{}",
                            actual.join("\n"),
                            expected.join("\n")
                        ));
                    }
                }
                rewrites.push((block.first, block.lines.len(), new_body));
            }
            "sh" => {
                for (k, line) in block.lines.iter().enumerate() {
                    let Some(command) = sh_command(line) else {
                        continue;
                    };
                    let (code, actual) = shell(dir.path(), &command);
                    ran += 1;
                    if code != Some(0) {
                        failures.push(format!(
                            "{doc}:{}: `{command}` exited {code:?}:\n{}",
                            block.first + k + 1,
                            actual.join("\n")
                        ));
                    }
                }
            }
            _ => {}
        }
    }
    assert!(ran > 0, "{doc} has no command to run");
    for (first, len, body) in rewrites.into_iter().rev() {
        lines.splice(first..first + len, body);
    }
    (failures, lines.join("\n") + "\n")
}

fn check_doc(doc: &str) {
    let (failures, updated) = run_doc(doc);
    if std::env::var_os("FLIPBOOK_UPDATE_DOCS").is_some() {
        fs::write(repo(doc), updated).unwrap();
        panic!("{doc} rewritten with what its commands print: read the diff, then run again");
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn docs_readme_commands_print_what_the_readme_shows() {
    check_doc("README.md");
}

#[test]
fn docs_guide_commands_print_what_the_guide_shows() {
    check_doc("GUIDE.md");
}

#[test]
fn docs_normalise_replaces_durations_only() {
    assert_eq!(
        normalise("rendered 25 frames at 320×180 in 0.41 s (58.5 frames/s) → frames/"),
        "rendered 25 frames at 320×180 in … s (… frames/s) → frames/"
    );
    assert_eq!(
        normalise("ok   frame_0000.png: 0 pixels differ (0.000 %)"),
        "ok   frame_0000.png: 0 pixels differ (0.000 %)"
    );
    assert_eq!(
        normalise("(1.00 s at 24 fps) in 0.9 s"),
        "(… s at 24 fps) in … s"
    );
}

#[test]
fn docs_blocks_are_found_with_their_file_names() {
    let text = "<!-- file: a.toml -->\n```toml\nx = 1\n```\n\n```console\n$ echo hi\nhi\n```\n";
    let b = blocks(text);
    assert_eq!(b.len(), 2);
    assert_eq!(b[0].file.as_deref(), Some("a.toml"));
    assert_eq!(b[0].lines, vec!["x = 1"]);
    assert_eq!((b[1].lang.as_str(), b[1].first), ("console", 6));
    assert_eq!(b[1].file, None);
}
