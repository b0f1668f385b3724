//! CLI tests of render's farm options: frame lists, shards, --name, --video, --json, and a
//! render killed with SIGKILL then run again.

use std::fs;
use std::path::Path;
use std::process::Stdio;
use std::time::{Duration, Instant};

use crate::encode::{have_ffmpeg, probe};
use crate::farm_examples::SHOT;
use crate::util::{assert_status, flipbook, run, stderr, stdout, tmp, write};

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn rgb(path: &Path) -> Vec<u8> {
    image::open(path).unwrap().to_rgb8().into_raw()
}

fn shot() -> tempfile::TempDir {
    let d = tmp();
    write(d.path(), "shot.toml", SHOT);
    d
}

#[test]
fn frame_lists_and_clamp_pick_the_frames() {
    let d = shot();
    let o = run(flipbook(d.path()).args([
        "render",
        "shot.toml",
        "-o",
        "a",
        "--frames",
        "1-3,5,20-22:2,2-9x7",
    ]));
    assert_status(&o, 0);
    let want: Vec<String> = [1, 2, 3, 5, 9, 20, 22]
        .iter()
        .map(|k| format!("frame_{k:04}.png"))
        .collect();
    assert_eq!(names(&d.path().join("a")), want);
    // Past the last frame (23): an error naming the item, unless --clamp.
    let o =
        run(flipbook(d.path()).args(["render", "shot.toml", "-o", "b", "--frames", "0-3,20-29"]));
    assert_status(&o, 2);
    let e = stderr(&o);
    assert!(
        e.contains("`20-29` reaches frame 29") && e.contains("--clamp"),
        "{e}"
    );
    assert!(!d.path().join("b").exists());
    let o = run(flipbook(d.path()).args([
        "render",
        "shot.toml",
        "-o",
        "b",
        "--frames",
        "0-3,20-29",
        "--clamp",
    ]));
    assert_status(&o, 0);
    assert_eq!(names(&d.path().join("b")).len(), 8);
    let o = run(flipbook(d.path()).args(["render", "shot.toml", "-o", "c", "--frames", "1-3,z"]));
    assert_status(&o, 2);
    assert!(
        stderr(&o).contains("`z` is not a frame or range"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn shard_refusals_exit_2() {
    let d = shot();
    let cases: &[(&[&str], &str)] = &[
        (&["--shard", "5/4"], "out of range"),
        (
            &["--shard", "1/2", "--shard-count", "2"],
            "--shard-count goes with --shard auto",
        ),
        (
            &["--shard-count", "2"],
            "--shard-count goes with --shard auto",
        ),
        (&["--contiguous"], "--contiguous goes with --shard"),
        (&["--shard", "auto"], "SLURM_ARRAY_TASK_ID"),
        (&["--name", "frames.png"], "no `#`"),
        (&["--video", "a.avi"], "unknown output extension"),
        (
            &["--video", "a.gif", "--crf", "3"],
            "--crf is for .mp4 and .webm",
        ),
        (
            &["--size", "8200x4400", "--video", "big.mp4"],
            "more than H.264 can take",
        ),
    ];
    for (extra, msg) in cases {
        let mut cmd = flipbook(d.path());
        cmd.args(["render", "shot.toml", "-o", "out"]).args(*extra);
        cmd.env_remove("CI_NODE_INDEX")
            .env_remove("SLURM_ARRAY_TASK_ID");
        let o = run(&mut cmd);
        assert_status(&o, 2);
        assert!(stderr(&o).contains(msg), "{extra:?}: {}", stderr(&o));
    }
    let o = run(flipbook(d.path())
        .args(["render", "shot.toml", "-o", "out", "--shard", "auto"])
        .env("CI_NODE_INDEX", "5")
        .env("CI_NODE_TOTAL", "4"));
    assert_status(&o, 2);
    assert!(stderr(&o).contains("GitLab"), "{}", stderr(&o));
    assert_eq!(names(d.path()), vec!["shot.toml"]);
}

#[test]
fn contiguous_shards_are_runs_and_auto_names_its_source() {
    let d = shot();
    for i in 1..=3 {
        let o = run(flipbook(d.path())
            .args([
                "render",
                "shot.toml",
                "-o",
                &format!("s{i}"),
                "--shard",
                "auto",
                "--contiguous",
            ])
            .env("BUILDKITE_PARALLEL_JOB", (i - 1).to_string())
            .env("BUILDKITE_PARALLEL_JOB_COUNT", "3"));
        assert_status(&o, 0);
        assert!(
            stderr(&o).contains(&format!("shard {i}/3 from Buildkite")),
            "{}",
            stderr(&o)
        );
        let want: Vec<String> = (8 * (i - 1)..8 * i)
            .map(|k| format!("frame_{k:04}.png"))
            .collect();
        assert_eq!(names(&d.path().join(format!("s{i}"))), want);
    }
}

#[test]
fn name_patterns_are_written_and_read_by_check_and_encode() {
    let d = shot();
    let o = run(flipbook(d.path()).args([
        "render",
        "shot.toml",
        "-o",
        "g",
        "--frames",
        "0-2",
        "--name",
        "shot_##.png",
    ]));
    assert_status(&o, 0);
    assert_eq!(
        names(&d.path().join("g")),
        vec!["shot_00.png", "shot_01.png", "shot_02.png"]
    );
    let o = run(flipbook(d.path()).args([
        "check",
        "shot.toml",
        "--golden",
        "g",
        "--name",
        "shot_##.png",
    ]));
    assert_status(&o, 0);
    assert!(
        stdout(&o).contains("3 images checked, 3 match"),
        "{}",
        stdout(&o)
    );
    let o = run(flipbook(d.path()).args(["encode", "g", "-o", "g.apng", "--name", "shot_##.png"]));
    assert_status(&o, 0);
}

#[test]
fn video_while_rendering_matches_the_frames() {
    let d = shot();
    let o = run(flipbook(d.path()).args([
        "render",
        "shot.toml",
        "-o",
        "f",
        "--video",
        "v.apng",
        "--threads",
        "2",
    ]));
    assert_status(&o, 0);
    let dec = png::Decoder::new(std::io::BufReader::new(
        fs::File::open(d.path().join("v.apng")).unwrap(),
    ));
    let mut r = dec.read_info().unwrap();
    assert_eq!(r.info().animation_control.unwrap().num_frames, 24);
    for k in 0..24 {
        let mut buf = vec![0; r.output_buffer_size().unwrap()];
        r.next_frame(&mut buf).unwrap();
        assert_eq!(r.info().frame_control.unwrap().delay_den, 8);
        let want = rgb(&d.path().join(format!("f/frame_{k:04}.png")));
        assert!(buf == want, "frame {k} differs from its PNG");
    }
    // Without -o only the video is written; GIF delays at 8 fps: 12.5 hundredths, spread.
    let o = run(flipbook(d.path()).args(["render", "shot.toml", "--video", "v.gif", "--loop"]));
    assert_status(&o, 0);
    assert_eq!(names(d.path()), vec!["f", "shot.toml", "v.apng", "v.gif"]);
    let mut g = gif::DecodeOptions::new()
        .read_info(fs::File::open(d.path().join("v.gif")).unwrap())
        .unwrap();
    let mut delays = Vec::new();
    while let Some(f) = g.read_next_frame().unwrap() {
        delays.push(f.delay);
    }
    assert_eq!(delays.len(), 24);
    assert_eq!(&delays[..4], &[13, 12, 13, 12]);
    assert_eq!(delays.iter().map(|&x| u32::from(x)).sum::<u32>(), 300);

    if !have_ffmpeg("video_while_rendering_matches_the_frames (mp4 part)") {
        return;
    }
    let o = run(flipbook(d.path()).args(["render", "shot.toml", "--video", "v.mp4"]));
    assert_status(&o, 0);
    let (n, w, h, rate, dur, _) = probe(&d.path().join("v.mp4"));
    assert_eq!((n, w, h, rate.as_str()), (24, 48, 28, "8/1"));
    assert!((dur - 3.0).abs() < 0.05, "{dur}");
    // Contiguous shards, one video each, joined without re-encoding.
    for i in 1..=2 {
        let o = run(flipbook(d.path()).args([
            "render",
            "shot.toml",
            "--shard",
            &format!("{i}/2"),
            "--contiguous",
            "--video",
            &format!("part{i}.mp4"),
        ]));
        assert_status(&o, 0);
    }
    let o = run(flipbook(d.path()).args([
        "encode",
        "--concat",
        "part1.mp4",
        "part2.mp4",
        "-o",
        "all.mp4",
    ]));
    assert_status(&o, 0);
    let (n, ..) = probe(&d.path().join("all.mp4"));
    assert_eq!(n, 24);
}

#[test]
fn json_reports_every_frame_written_or_skipped() {
    let d = shot();
    let o = run(flipbook(d.path()).args([
        "render",
        "shot.toml",
        "-o",
        "f",
        "--frames",
        "0-5",
        "--json",
    ]));
    assert_status(&o, 0);
    let j: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(j["rendered"], 6);
    assert_eq!(j["skipped"], 0);
    assert_eq!(
        (j["width"].as_u64(), j["height"].as_u64()),
        (Some(48), Some(27))
    );
    let frames = j["frames"].as_array().unwrap();
    let listed: Vec<String> = frames
        .iter()
        .map(|f| {
            assert_eq!(f["status"], "written");
            let p = f["path"].as_str().unwrap();
            assert!(d.path().join(p).is_file(), "{p}");
            Path::new(p)
                .file_name()
                .unwrap()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    assert_eq!(listed, names(&d.path().join("f")));
    let secs = j["seconds"].as_f64().unwrap();
    assert!((j["frames_per_second"].as_f64().unwrap() - 6.0 / secs).abs() < 1e-6 * (6.0 / secs));
    // Resumed: the six are skipped, two more written; the report goes to a file.
    let o = run(flipbook(d.path()).args([
        "render",
        "shot.toml",
        "-o",
        "f",
        "--frames",
        "0-7",
        "--resume",
        "--json",
        "r.json",
    ]));
    assert_status(&o, 0);
    let j: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(d.path().join("r.json")).unwrap()).unwrap();
    assert_eq!(
        (j["rendered"].as_u64(), j["skipped"].as_u64()),
        (Some(2), Some(6))
    );
    let status: Vec<&str> = j["frames"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["status"].as_str().unwrap())
        .collect();
    assert_eq!(
        status,
        [["skipped"; 6].as_slice(), &["written"; 2]].concat()
    );
}

/// The host part of our temporary names (as the library builds it).
pub fn host() -> String {
    let raw = fs::read_to_string("/proc/sys/kernel/hostname").unwrap_or_default();
    let h: String = raw
        .trim()
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '.' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if h.is_empty() {
        "localhost".into()
    } else {
        h
    }
}

/// A slow scene: 40 frames of 320×180 at 16 samples a pixel.
const SLOW: &str = r##"
[render]
width = 320
height = 180
fps = 8
antialias = 16

[camera]
keys = [{ t = 0, translation = [0, 0, 3] }]

[[object]]
name = "ball"
mesh = "sphere"
color = "#4080c0"
keys = [{ t = 0, translation = [-0.5, 0, 0] }, { t = 4.875, translation = [0.5, 0, 0] }]
"##;

#[test]
fn a_sigkilled_render_then_a_normal_run_leaves_no_stray_files_and_the_same_bytes() {
    if !Path::new("/proc/self").exists() {
        eprintln!("skipping: no /proc, stale temporary files are not removed on this system");
        return;
    }
    let d = tmp();
    write(d.path(), "slow.toml", SLOW);
    let o = run(flipbook(d.path()).args(["render", "slow.toml", "-o", "ref", "-q"]));
    assert_status(&o, 0);
    let out = d.path().join("out");
    let mut child = flipbook(d.path())
        .args(["render", "slow.toml", "-o", "out", "-q", "--threads", "1"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while t0.elapsed() < Duration::from_secs(20) {
        let n = fs::read_dir(&out).map(|r| r.count()).unwrap_or(0);
        if n >= 3 || child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    child.kill().unwrap(); // SIGKILL
    let killed = child.id();
    child.wait().unwrap();
    // What a killed run leaves, plus files that are not ours to remove.
    let h = host();
    let stale = [
        format!(".frame_0039.png.tmp-{h}-{killed}"),
        format!(".frame_0038.png.tmp-{h}-{killed}"),
    ];
    for s in &stale {
        fs::write(out.join(s), b"half a frame").unwrap();
    }
    let keep = [
        "notes.txt".to_string(),
        format!(".frame_0001.png.tmp-otherhost-{killed}"),
    ];
    for k in &keep {
        fs::write(out.join(k), b"not ours").unwrap();
    }
    let o = run(flipbook(d.path()).args(["render", "slow.toml", "-o", "out", "--json", "-q"]));
    assert_status(&o, 0);
    let j: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!(j["stale_temp_files_removed"].as_array().unwrap().len() >= 2);
    let mut want = names(&d.path().join("ref"));
    want.extend(keep.iter().cloned());
    want.sort();
    assert_eq!(names(&out), want);
    for f in names(&d.path().join("ref")) {
        assert!(
            fs::read(out.join(&f)).unwrap() == fs::read(d.path().join("ref").join(&f)).unwrap(),
            "{f}"
        );
    }
    // A killed --video run leaves its temporary video; the next one removes it.
    let mut child = flipbook(d.path())
        .args([
            "render",
            "slow.toml",
            "--video",
            "v.apng",
            "-q",
            "--threads",
            "1",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(150));
    child.kill().unwrap();
    child.wait().unwrap();
    let o = run(flipbook(d.path()).args([
        "render",
        "slow.toml",
        "--video",
        "v.apng",
        "-q",
        "--frames",
        "0-1",
    ]));
    assert_status(&o, 0);
    assert_eq!(names(d.path()), vec!["out", "ref", "slow.toml", "v.apng"]);
}

#[test]
fn video_without_ffmpeg_is_refused_before_any_frame() {
    let d = shot();
    let empty = d.path().join("empty");
    fs::create_dir(&empty).unwrap();
    let o = run(flipbook(d.path()).env("PATH", &empty).args([
        "render",
        "shot.toml",
        "-o",
        "out",
        "--video",
        "v.webm",
    ]));
    assert_status(&o, 2);
    let e = stderr(&o);
    assert!(
        e.contains("ffmpeg is not on PATH") && e.contains("apt-get install ffmpeg"),
        "{e}"
    );
    assert_eq!(names(d.path()), vec!["empty", "shot.toml"]);
}
