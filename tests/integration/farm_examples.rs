//! The guide's farm and CI examples, run as those systems would run them: the same
//! environment variables, the commands as written, and the frames compared byte for byte
//! with a single-machine render.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::util::{assert_status, flipbook, repo, run, tmp, write};

/// 24 frames (0..=23 at 8 fps), 48×27: a box crossing the view, turning.
pub const SHOT: &str = r##"
[render]
width = 48
height = 27
fps = 8
antialias = 2
background = "#203040"

[camera]
keys = [{ t = 0, translation = [0, 0, 3] }]

[[object]]
name = "box"
mesh = "cube"
color = "#ff8000"
keys = [
  { t = 0, translation = [-0.8, 0, 0], rotation = { axis = [0, 1, 0], degrees = 0 } },
  { t = 2.875, translation = [0.8, 0, 0], rotation = { axis = [0, 1, 0], degrees = 180 } },
]
"##;

/// The fenced block after `<!-- example: NAME -->` in GUIDE.md.
fn readme_block(name: &str) -> String {
    let text = fs::read_to_string(repo("GUIDE.md")).unwrap();
    let marker = format!("<!-- example: {name} -->");
    let at = text
        .find(&marker)
        .unwrap_or_else(|| panic!("GUIDE.md has no {marker}"));
    let rest = &text[at..];
    let open = rest.find("```").unwrap();
    let body = &rest[open..];
    let start = body.find('\n').unwrap() + 1;
    let end = body[start..].find("```").unwrap();
    body[start..start + end].to_string()
}

/// PATH with the built flipbook first.
fn path_with_flipbook() -> String {
    let bin = PathBuf::from(env!("CARGO_BIN_EXE_flipbook"));
    let dir = bin.parent().unwrap().display().to_string();
    format!("{dir}:{}", std::env::var("PATH").unwrap_or_default())
}

/// A shell running `script` in `dir` with `vars` set (and no shard variables inherited).
fn sh(dir: &Path, script: &str, vars: &[(&str, String)]) {
    let mut cmd = Command::new("bash");
    cmd.arg("-c").arg(script).current_dir(dir);
    for v in [
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_MIN",
        "SLURM_ARRAY_TASK_COUNT",
        "SLURM_ARRAY_TASK_STEP",
        "CI_NODE_INDEX",
        "CI_NODE_TOTAL",
        "CIRCLE_NODE_INDEX",
        "CIRCLE_NODE_TOTAL",
        "BUILDKITE_PARALLEL_JOB",
        "BUILDKITE_PARALLEL_JOB_COUNT",
        "JOB_COMPLETION_INDEX",
    ] {
        cmd.env_remove(v);
    }
    cmd.env("PATH", path_with_flipbook());
    for (k, v) in vars {
        cmd.env(k, v);
    }
    assert_status(&cmd.output().unwrap(), 0);
}

/// Every file of `dir`, name → bytes.
fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

/// A directory with `shot.toml` and the reference frames rendered in one run.
fn setup() -> (tempfile::TempDir, Vec<(String, Vec<u8>)>) {
    let d = tmp();
    write(d.path(), "shot.toml", SHOT);
    let o = run(flipbook(d.path()).args(["render", "shot.toml", "-o", "reference", "-q"]));
    assert_status(&o, 0);
    let reference = files(&d.path().join("reference"));
    assert_eq!(reference.len(), 24);
    (d, reference)
}

/// The `- run:`/`- ` command lines of a YAML block that call flipbook.
fn yaml_commands(block: &str) -> Vec<String> {
    block
        .lines()
        .filter_map(|l| {
            let l = l.trim_start().strip_prefix("- ")?;
            let l = l.strip_prefix("run: ").unwrap_or(l);
            l.starts_with("flipbook ").then(|| l.to_string())
        })
        .collect()
}

#[test]
fn slurm_array_script_renders_every_frame_once() {
    let (d, reference) = setup();
    let script = readme_block("slurm");
    assert!(script.contains("#SBATCH --array=0-3"));
    for id in 0..4 {
        sh(
            d.path(),
            &script,
            &[
                ("SLURM_ARRAY_TASK_ID", id.to_string()),
                ("SLURM_ARRAY_TASK_MIN", "0".into()),
                ("SLURM_ARRAY_TASK_MAX", "3".into()),
                ("SLURM_ARRAY_TASK_COUNT", "4".into()),
                ("SLURM_CPUS_PER_TASK", "1".into()),
            ],
        );
        // Task `id` adds exactly its own frames: id, id+4, …
        let n = fs::read_dir(d.path().join("frames")).unwrap().count();
        assert_eq!(n, 6 * (id + 1), "after task {id}");
    }
    assert_eq!(files(&d.path().join("frames")), reference);
}

#[test]
fn gitlab_parallel_jobs_then_encode() {
    let (d, reference) = setup();
    let block = readme_block("gitlab");
    assert!(block.contains("parallel: 4"));
    let cmds = yaml_commands(&block);
    assert_eq!(cmds.len(), 2, "{cmds:?}");
    for node in 1..=4 {
        sh(
            d.path(),
            &cmds[0],
            &[
                ("CI_NODE_INDEX", node.to_string()),
                ("CI_NODE_TOTAL", "4".into()),
            ],
        );
    }
    assert_eq!(files(&d.path().join("frames")), reference);
    sh(d.path(), &cmds[1], &[]);
    let gif = gif::DecodeOptions::new()
        .read_info(fs::File::open(d.path().join("shot.gif")).unwrap())
        .unwrap();
    let mut gif = gif;
    let mut n = 0;
    while gif.read_next_frame().unwrap().is_some() {
        n += 1;
    }
    assert_eq!(n, 24);
    assert_eq!(gif.repeat(), gif::Repeat::Infinite);
}

#[test]
fn github_actions_matrix_then_encode_job() {
    let (d, reference) = setup();
    let block = readme_block("github");
    assert!(block.contains("matrix: { shard: [1, 2, 3, 4] }"));
    let cmds = yaml_commands(&block);
    assert_eq!(cmds.len(), 2, "{cmds:?}");
    // Each matrix job renders into its own checkout; the artifacts are merged after.
    let merged = d.path().join("merged");
    fs::create_dir(&merged).unwrap();
    for shard in 1..=4 {
        let job = d.path().join(format!("job{shard}"));
        fs::create_dir(&job).unwrap();
        fs::copy(d.path().join("shot.toml"), job.join("shot.toml")).unwrap();
        sh(
            &job,
            &cmds[0].replace("${{ matrix.shard }}", &shard.to_string()),
            &[],
        );
        for (name, bytes) in files(&job.join("frames")) {
            assert!(!merged.join(&name).exists(), "{name} rendered twice");
            fs::write(merged.join(&name), bytes).unwrap();
        }
    }
    assert_eq!(files(&merged), reference);
    let enc = d.path().join("encode");
    fs::create_dir(&enc).unwrap();
    fs::rename(&merged, enc.join("frames")).unwrap();
    sh(&enc, &cmds[1], &[]);
    let dec = png::Decoder::new(std::io::BufReader::new(
        fs::File::open(enc.join("shot.apng")).unwrap(),
    ));
    let r = dec.read_info().unwrap();
    assert_eq!(r.info().animation_control.unwrap().num_frames, 24);
}

/// Runs the Flamenco job type under node with the Manager's API stubbed: `frameChunker`
/// as Flamenco's (consecutive frames of the list, `chunk_size` at a time, written `A-B`),
/// `author.Task`/`author.Command`, `job.addTask`, `path`. Prints the tasks as JSON.
const FLAMENCO_HARNESS: &str = r#"
const fs = require("fs");
const path = require("path");
function frameChunker(frames, size) {
  const list = [];
  for (const part of frames.split(",")) {
    const [a, b] = part.trim().split("-").map(Number);
    for (let f = a; f <= (b === undefined ? a : b); f++) list.push(f);
  }
  const chunks = [];
  for (let i = 0; i < list.length; i += size) {
    const c = list.slice(i, i + size);
    chunks.push(c.length > 1 ? `${c[0]}-${c[c.length - 1]}` : `${c[0]}`);
  }
  return chunks;
}
const author = {
  Task: (name, type) => ({ name, type, commands: [], deps: [],
    addCommand(c) { this.commands.push(c); }, addDependency(t) { this.deps.push(t.name); } }),
  Command: (type, params) => ({ type, params }),
};
const job = { settings: JSON.parse(process.argv[3]), tasks: [], addTask(t) { this.tasks.push(t); } };
eval(fs.readFileSync(process.argv[2], "utf8"));
compileJob(job);
console.log(JSON.stringify(job.tasks.map(t => ({ name: t.name, deps: t.deps, commands: t.commands }))));
"#;

#[test]
fn flamenco_job_type_chunks_render_then_encode() {
    if Command::new("node").arg("--version").output().is_err() {
        eprintln!("skipping flamenco_job_type_chunks_render_then_encode: node is not installed");
        return;
    }
    let (d, reference) = setup();
    write(d.path(), "flipbook.js", &readme_block("flamenco"));
    write(d.path(), "harness.js", FLAMENCO_HARNESS);
    let out = d.path().join("render").join("frames");
    // A last chunk running past the scene (24 frames) is what --clamp is for.
    let settings = serde_json::json!({
        "scene": d.path().join("shot.toml"),
        "frames": "0-25",
        "chunk_size": 9,
        "render_output": out,
    });
    let o = Command::new("node")
        .current_dir(d.path())
        .args(["harness.js", "flipbook.js", &settings.to_string()])
        .output()
        .unwrap();
    assert_status(&o, 0);
    let tasks: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let tasks = tasks.as_array().unwrap();
    let names: Vec<&str> = tasks.iter().map(|t| t["name"].as_str().unwrap()).collect();
    assert_eq!(
        names,
        ["render-0-8", "render-9-17", "render-18-25", "encode"]
    );
    assert_eq!(tasks[3]["deps"].as_array().unwrap().len(), 3);
    // A Worker runs each task's exec commands.
    for t in tasks {
        for c in t["commands"].as_array().unwrap() {
            assert_eq!(c["type"], "exec");
            let exe = c["params"]["exe"].as_str().unwrap();
            let args: Vec<String> = c["params"]["args"]
                .as_array()
                .unwrap()
                .iter()
                .map(|a| a.as_str().unwrap().to_string())
                .collect();
            let o = Command::new(exe)
                .args(&args)
                .env("PATH", path_with_flipbook())
                .current_dir(d.path())
                .output()
                .unwrap();
            assert_status(&o, 0);
        }
    }
    assert_eq!(files(&out), reference);
    assert!(d.path().join("render/shot.gif").is_file());
}
