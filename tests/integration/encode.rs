//! CLI tests of `flipbook encode`: outputs decoded back (APNG exactly, GIF within its
//! palette), mp4/webm probed with ffprobe when it is installed, and the refusals.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::util::{assert_status, flipbook, run, stderr, tmp, write};

/// Frame `k` of a test animation: a gradient (more than 256 colours) with a white square
/// moving right.
fn frame(k: u32, w: u32, h: u32) -> image::RgbImage {
    image::RgbImage::from_fn(w, h, |x, y| {
        let sq = x >= 4 + 3 * k && x < 12 + 3 * k && (6..14).contains(&y);
        if sq {
            image::Rgb([255, 255, 255])
        } else {
            image::Rgb([
                (x * 255 / w) as u8,
                (y * 255 / h) as u8,
                (40 + 20 * k) as u8,
            ])
        }
    })
}

/// Writes frames `ks` as `dir/name(k)` and returns their pixels.
fn frames(dir: &Path, ks: &[u32], w: u32, h: u32, name: &dyn Fn(u32) -> String) -> Vec<Vec<u8>> {
    fs::create_dir_all(dir).unwrap();
    ks.iter()
        .map(|&k| {
            let f = frame(k, w, h);
            f.save(dir.join(name(k))).unwrap();
            f.into_raw()
        })
        .collect()
}

fn std_name(k: u32) -> String {
    format!("frame_{k:04}.png")
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// APNG frames (RGB), delays (num, den) and play count.
fn read_apng(path: &Path) -> (Vec<Vec<u8>>, Vec<(u16, u16)>, u32) {
    let dec = png::Decoder::new(std::io::BufReader::new(fs::File::open(path).unwrap()));
    let mut r = dec.read_info().unwrap();
    let actl = r.info().animation_control.expect("an animated PNG");
    let mut out = Vec::new();
    let mut delays = Vec::new();
    for _ in 0..actl.num_frames {
        let mut buf = vec![0; r.output_buffer_size().unwrap()];
        let info = r.next_frame(&mut buf).unwrap();
        buf.truncate(info.buffer_size());
        let fc = r.info().frame_control.unwrap();
        delays.push((fc.delay_num, fc.delay_den));
        out.push(buf);
    }
    (out, delays, actl.num_plays)
}

/// GIF frames (RGB), delays (hundredths) and whether it loops.
fn read_gif(path: &Path) -> (Vec<Vec<u8>>, Vec<u16>, bool) {
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut d = opts.read_info(fs::File::open(path).unwrap()).unwrap();
    let mut out = Vec::new();
    let mut delays = Vec::new();
    while let Some(f) = d.read_next_frame().unwrap() {
        delays.push(f.delay);
        out.push(
            f.buffer
                .chunks_exact(4)
                .flat_map(|p| [p[0], p[1], p[2]])
                .collect(),
        );
    }
    let loops = d.repeat() == gif::Repeat::Infinite;
    (out, delays, loops)
}

#[test]
fn apng_gives_the_frames_back_exactly_with_their_delays() {
    let d = tmp();
    let px = frames(&d.path().join("f"), &[0, 1, 2, 3, 4], 40, 24, &std_name);
    let o =
        run(flipbook(d.path()).args(["encode", "f", "-o", "out.apng", "--fps", "24", "--loop"]));
    assert_status(&o, 0);
    assert!(
        stderr(&o).contains("encoded 5 frames at 40×24"),
        "{}",
        stderr(&o)
    );
    let (got, delays, plays) = read_apng(&d.path().join("out.apng"));
    assert_eq!(got, px);
    assert_eq!(delays, vec![(1, 24); 5]);
    assert_eq!(plays, 0, "--loop: forever");
    // Without --loop it plays once; .png is also an APNG.
    let o = run(flipbook(d.path()).args(["encode", "f", "-o", "once.png", "--fps", "24000/1001"]));
    assert_status(&o, 0);
    let (_, delays, plays) = read_apng(&d.path().join("once.png"));
    assert_eq!((delays[0], plays), ((1001, 24000), 1));
    assert_eq!(names(d.path()), vec!["f", "once.png", "out.apng"]);
}

#[test]
fn gif_gives_the_frames_back_within_the_palette_error_and_keeps_the_rate() {
    let d = tmp();
    let px = frames(
        &d.path().join("f"),
        &(0..6).collect::<Vec<_>>(),
        48,
        30,
        &std_name,
    );
    for dither in [false, true] {
        let mut cmd = flipbook(d.path());
        cmd.args(["encode", "f", "-o", "out.gif", "--fps", "24"]);
        if dither {
            cmd.arg("--dither");
        }
        assert_status(&run(&mut cmd), 0);
        let (got, delays, loops) = read_gif(&d.path().join("out.gif"));
        assert_eq!(got.len(), 6);
        assert!(!loops);
        // 24 fps in hundredths: each frame's start rounded, so 4, 4, 5, 4, 4, 4 (25 = 6/24 s).
        assert_eq!(delays, vec![4, 4, 5, 4, 4, 4]);
        for (k, (g, p)) in got.iter().zip(&px).enumerate() {
            let err: Vec<u32> = g
                .chunks_exact(3)
                .zip(p.chunks_exact(3))
                .map(|(a, b)| (0..3).map(|c| u32::from(a[c].abs_diff(b[c]))).sum())
                .collect();
            let mean = err.iter().sum::<u32>() as f64 / err.len() as f64;
            // 256 colours for a two-axis gradient: a few levels a channel on average;
            // dithering trades a larger error a pixel for the right mean over an area.
            let bound = if dither { 24.0 } else { 16.0 };
            assert!(mean < bound, "dither {dither}: mean L1 error {mean}");
            for c in 0..3 {
                let avg = |v: &[u8]| {
                    v.iter()
                        .skip(c)
                        .step_by(3)
                        .map(|&x| f64::from(x))
                        .sum::<f64>()
                };
                let drift = (avg(g) - avg(p)).abs() / (g.len() / 3) as f64;
                assert!(
                    drift < 1.5,
                    "dither {dither}: channel {c} mean moved by {drift}"
                );
            }
            // The white square is exact (a colour this far from the rest gets its own entry).
            let (w, sq) = (48usize, [255u8, 255, 255]);
            let o = (8 * w + 5 + 3 * k) * 3;
            assert_eq!(&g[o..o + 3], &sq);
        }
    }
    let o = run(flipbook(d.path()).args(["encode", "f", "-o", "l.gif", "--fps", "10", "--loop"]));
    assert_status(&o, 0);
    let (_, delays, loops) = read_gif(&d.path().join("l.gif"));
    assert!(loops);
    assert_eq!(delays, vec![10; 6]);
}

#[test]
fn gaps_and_sizes_are_errors_that_name_the_frames() {
    let d = tmp();
    frames(&d.path().join("f"), &[0, 1, 4, 5, 7], 20, 16, &std_name);
    let o = run(flipbook(d.path()).args(["encode", "f", "-o", "a.gif"]));
    assert_status(&o, 2);
    let e = stderr(&o);
    assert!(
        e.contains("frame_0002.png to frame_0003.png, frame_0006.png (3 frames)"),
        "{e}"
    );
    assert!(e.contains("--allow-gaps"), "{e}");
    // Allowed, the frame before a gap is held: at 10 fps, 0.1, 0.3, 0.1, 0.2, 0.1 s.
    let o =
        run(flipbook(d.path()).args(["encode", "f", "-o", "a.gif", "--fps", "10", "--allow-gaps"]));
    assert_status(&o, 0);
    assert_eq!(
        read_gif(&d.path().join("a.gif")).1,
        vec![10, 30, 10, 20, 10]
    );
    let o = run(flipbook(d.path()).args([
        "encode",
        "f",
        "-o",
        "a.apng",
        "--fps",
        "10",
        "--allow-gaps",
    ]));
    assert_status(&o, 0);
    let delays = read_apng(&d.path().join("a.apng")).1;
    assert_eq!(delays, vec![(1, 10), (3, 10), (1, 10), (2, 10), (1, 10)]);

    image::RgbImage::new(22, 16)
        .save(d.path().join("f/frame_0006.png"))
        .unwrap();
    let o = run(flipbook(d.path()).args(["encode", "f", "-o", "b.gif", "--allow-gaps"]));
    assert_status(&o, 2);
    let e = stderr(&o);
    assert!(
        e.contains("frame_0006.png: is 22×16, but") && e.contains("frame_0000.png is 20×16"),
        "{e}"
    );
    assert!(!d.path().join("b.gif").exists());
}

#[test]
fn bad_requests_exit_2_and_write_nothing() {
    let d = tmp();
    frames(&d.path().join("f"), &[0, 1], 20, 16, &std_name);
    let cases: &[(&[&str], &str)] = &[
        (&["encode", "f", "-o", "a.avi"], "unknown output extension"),
        (
            &["encode", "f", "-o", "a.gif", "--crf", "20"],
            "--crf is for .mp4 and .webm",
        ),
        (
            &["encode", "f", "-o", "a.mp4", "--crf", "60"],
            "H.264 takes 0 to 51",
        ),
        (
            &["encode", "f", "-o", "a.mp4", "--loop"],
            "--loop is for .gif and .apng",
        ),
        (
            &["encode", "f", "-o", "a.gif", "--fps", "0"],
            "is not a frame rate",
        ),
        (
            &["encode", "f", "-o", "a.gif", "--fps", "5000"],
            "--fps 5000",
        ),
        (
            &["encode", "f", "-o", "a.gif", "--name", "shot.png"],
            "no `#`",
        ),
        (
            &["encode", "f", "-o", "a.gif", "--name", "s_##.png"],
            "no frames named like `s_##.png`",
        ),
        (
            &["encode", "nothere", "-o", "a.gif"],
            "not a directory of frames",
        ),
        (
            &["encode", "f", "-o", "nodir/a.gif"],
            "not a file in an existing directory",
        ),
    ];
    for (args, msg) in cases {
        let o = run(flipbook(d.path()).args(*args));
        assert_status(&o, 2);
        assert!(stderr(&o).contains(msg), "{args:?}: {}", stderr(&o));
    }
    assert_eq!(names(d.path()), vec!["f"]);
}

#[test]
fn name_patterns_are_read_by_encode() {
    let d = tmp();
    let px = frames(&d.path().join("f"), &[1, 2, 3], 16, 12, &|k| {
        format!("shot_{k:03}.png")
    });
    // Other files beside them are not frames.
    write(d.path(), "f/frame_0000.png", "not read");
    let o = run(flipbook(d.path()).args(["encode", "f", "-o", "a.apng", "--name", "shot_###.png"]));
    assert_status(&o, 0);
    assert_eq!(read_apng(&d.path().join("a.apng")).0, px);
}

/// A directory with a fake `ffmpeg` that prints a message, writes half a file and fails.
fn failing_ffmpeg(dir: &Path) -> PathBuf {
    let bin = dir.join("bin");
    fs::create_dir_all(&bin).unwrap();
    let script = bin.join("ffmpeg");
    fs::write(
        &script,
        "#!/bin/sh\nfor a; do out=\"$a\"; done\nprintf partial > \"$out\"\n\
         echo 'Unknown encoder libx264 (test)' >&2\nexit 1\n",
    )
    .unwrap();
    use std::os::unix::fs::PermissionsExt;
    fs::set_permissions(&script, fs::Permissions::from_mode(0o755)).unwrap();
    bin
}

#[test]
fn a_failing_or_missing_ffmpeg_is_a_clear_error_and_leaves_no_file() {
    let d = tmp();
    frames(&d.path().join("f"), &[0, 1, 2], 20, 16, &std_name);
    let bin = failing_ffmpeg(d.path());
    let o = run(flipbook(d.path())
        .env("PATH", &bin)
        .args(["encode", "f", "-o", "a.mp4"]));
    assert_status(&o, 2);
    let e = stderr(&o);
    assert!(
        e.contains("ffmpeg failed") && e.contains("Unknown encoder libx264 (test)"),
        "{e}"
    );
    assert_eq!(names(d.path()), vec!["bin", "f"]);

    let empty = d.path().join("empty");
    fs::create_dir(&empty).unwrap();
    for ext in ["mp4", "webm"] {
        let out = format!("a.{ext}");
        let o = run(flipbook(d.path())
            .env("PATH", &empty)
            .args(["encode", "f", "-o", &out]));
        assert_status(&o, 2);
        let e = stderr(&o);
        assert!(
            e.contains("ffmpeg is not on PATH") && e.contains("apt-get install ffmpeg"),
            "{e}"
        );
        assert!(e.contains(".gif or .apng"), "{e}");
    }
    // GIF and APNG need no ffmpeg.
    let o = run(flipbook(d.path())
        .env("PATH", &empty)
        .args(["encode", "f", "-o", "a.gif"]));
    assert_status(&o, 0);
    assert_eq!(names(d.path()), vec!["a.gif", "bin", "empty", "f"]);
}

/// Whether ffmpeg and ffprobe are installed; prints why a test is skipped when not.
pub fn have_ffmpeg(test: &str) -> bool {
    let ok = ["ffmpeg", "ffprobe"].iter().all(|p| {
        Command::new(p)
            .arg("-version")
            .output()
            .is_ok_and(|o| o.status.success())
    });
    if !ok {
        eprintln!("skipping {test}: ffmpeg/ffprobe not installed (apt-get install ffmpeg)");
    }
    ok
}

/// ffprobe's (frames, width, height, frame rate, duration in seconds, codec) of a video.
pub fn probe(path: &Path) -> (u64, u32, u32, String, f64, String) {
    let o = Command::new("ffprobe")
        .args(["-v", "error", "-count_frames", "-select_streams", "v:0"])
        .args([
            "-show_entries",
            "stream=nb_read_frames,width,height,r_frame_rate,codec_name",
        ])
        .args([
            "-show_entries",
            "format=duration",
            "-of",
            "default=noprint_wrappers=1",
        ])
        .arg(path)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    let get = |k: &str| {
        text.lines()
            .find_map(|l| l.strip_prefix(&format!("{k}=")))
            .unwrap_or_else(|| panic!("{k} in {text}"))
            .to_string()
    };
    (
        get("nb_read_frames").parse().unwrap(),
        get("width").parse().unwrap(),
        get("height").parse().unwrap(),
        get("r_frame_rate"),
        get("duration").parse().unwrap(),
        get("codec_name"),
    )
}

#[test]
fn mp4_and_webm_have_the_frames_size_rate_and_duration() {
    if !have_ffmpeg("mp4_and_webm_have_the_frames_size_rate_and_duration") {
        return;
    }
    let d = tmp();
    // Odd sides: mp4 pads them to even, webm keeps them.
    frames(
        &d.path().join("f"),
        &(0..12).collect::<Vec<_>>(),
        41,
        25,
        &std_name,
    );
    for (out, codec, w, h) in [("a.mp4", "h264", 42, 26), ("a.webm", "vp9", 41, 25)] {
        let o = run(flipbook(d.path()).args(["encode", "f", "-o", out, "--fps", "12"]));
        assert_status(&o, 0);
        let (n, pw, ph, rate, dur, c) = probe(&d.path().join(out));
        assert_eq!(
            (n, pw, ph, rate.as_str(), c.as_str()),
            (12, w, h, "12/1", codec),
            "{out}"
        );
        assert!((dur - 1.0).abs() < 0.02, "{out}: {dur} s");
    }
    // Held over a gap: 0, 1, 4 at 10 fps are 5 frame slots.
    frames(&d.path().join("g"), &[0, 1, 4], 20, 16, &std_name);
    let o =
        run(flipbook(d.path()).args(["encode", "g", "-o", "g.mp4", "--fps", "10", "--allow-gaps"]));
    assert_status(&o, 0);
    let (n, ..) = probe(&d.path().join("g.mp4"));
    assert_eq!(n, 5);
    // Joined without re-encoding: 12 + 12 frames, 2 s.
    let o = run(flipbook(d.path()).args(["encode", "--concat", "a.mp4", "a.mp4", "-o", "j.mp4"]));
    assert_status(&o, 0);
    let (n, pw, ph, _, dur, _) = probe(&d.path().join("j.mp4"));
    assert_eq!((n, pw, ph), (24, 42, 26));
    assert!((dur - 2.0).abs() < 0.05, "{dur}");
    let o = run(flipbook(d.path()).args(["encode", "--concat", "a.mp4", "a.webm", "-o", "k.mp4"]));
    assert_status(&o, 2);
    assert!(stderr(&o).contains("every input has the output's format"));
    assert!(!d.path().join("k.mp4").exists());
}

#[test]
fn a_killed_encodes_temporary_file_is_removed_by_the_next() {
    let d = tmp();
    frames(&d.path().join("f"), &[0, 1], 20, 16, &std_name);
    // A finished process's pid stands for the killed encode.
    let mut child = Command::new("true").spawn().unwrap();
    let dead = child.id();
    child.wait().unwrap();
    let h = crate::farm::host();
    let stale = format!(".a.gif.tmp-{h}-{dead}");
    let other = format!(".b.gif.tmp-{h}-{dead}");
    write(d.path(), &stale, "half a gif");
    write(d.path(), &other, "another output's");
    let o = run(flipbook(d.path()).args(["encode", "f", "-o", "a.gif"]));
    assert_status(&o, 0);
    assert_eq!(
        names(d.path()),
        vec![other, "a.gif".to_string(), "f".to_string()]
    );
}
