//! mp4 and webm through an `ffmpeg` executable on `PATH`: raw RGB frames go to its standard
//! input, so no frame is written to disk twice; its standard error is kept and shown when it
//! fails. ffmpeg writes to the output's temporary name, renamed when ffmpeg succeeds.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::thread::JoinHandle;

use super::timing::rational;
use super::{EncodeError, VideoFormat, VideoSettings};

/// H.264 level 6.2, the highest: at most 139 264 macroblocks (16×16) a frame.
const H264_MAX_MACROBLOCKS: u64 = 139_264;

/// Most bytes of ffmpeg's standard error kept (the end is kept).
const STDERR_KEEP: usize = 64 * 1024;

/// Refuses a frame size the codec cannot take (after mp4's padding to even sides).
pub fn check_video_size(
    path: &Path,
    format: VideoFormat,
    width: u32,
    height: u32,
) -> Result<(), EncodeError> {
    if format == VideoFormat::Mp4 {
        let mbs = u64::from(width.div_ceil(16)) * u64::from(height.div_ceil(16));
        if mbs > H264_MAX_MACROBLOCKS {
            return Err(EncodeError::VideoSize {
                path: path.to_path_buf(),
                width,
                height,
                codec: "H.264",
                limit: "level 6.2: 139264 macroblocks of 16×16, e.g. 8192×4352",
            });
        }
    }
    Ok(())
}

/// The codec arguments of a format (after `-i pipe:0`).
fn codec_args(format: VideoFormat, crf: Option<u8>, width: u32, height: u32) -> Vec<String> {
    let mut a: Vec<String> = Vec::new();
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    match format {
        VideoFormat::Mp4 => {
            if width % 2 == 1 || height % 2 == 1 {
                a.extend(s(&["-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2"]));
            }
            a.extend(s(&["-c:v", "libx264", "-preset", "medium", "-crf"]));
            a.push(crf.unwrap_or(23).to_string());
            a.extend(s(&[
                "-pix_fmt",
                "yuv420p",
                "-movflags",
                "+faststart",
                "-f",
                "mp4",
            ]));
        }
        _ => {
            a.extend(s(&["-c:v", "libvpx-vp9", "-crf"]));
            a.push(crf.unwrap_or(31).to_string());
            a.extend(s(&[
                "-b:v", "0", "-row-mt", "1", "-pix_fmt", "yuv420p", "-f", "webm",
            ]));
        }
    }
    a
}

/// The frame rate as ffmpeg reads it: `P/Q`.
fn rate(fps: f64) -> String {
    let (p, q) = rational(fps, 100_000);
    format!("{p}/{q}")
}

/// A running ffmpeg that reads frames.
pub struct Ffmpeg {
    child: Child,
    stdin: Option<ChildStdin>,
    stderr: Option<JoinHandle<Vec<u8>>>,
    out: PathBuf,
    tmp: PathBuf,
}

fn spawn(cmd: &mut Command, out: &Path, ext: &'static str) -> Result<Child, EncodeError> {
    cmd.stdin(Stdio::piped())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| {
            if e.kind() == std::io::ErrorKind::NotFound {
                EncodeError::NoFfmpeg {
                    path: out.to_path_buf(),
                    ext,
                }
            } else {
                EncodeError::Io {
                    path: PathBuf::from("ffmpeg"),
                    source: e,
                }
            }
        })
}

/// Collects the end of a child's standard error on a thread.
fn collect(mut r: impl Read + Send + 'static) -> JoinHandle<Vec<u8>> {
    std::thread::spawn(move || {
        let mut kept = Vec::new();
        let mut buf = [0u8; 8192];
        while let Ok(n) = r.read(&mut buf) {
            if n == 0 {
                break;
            }
            kept.extend_from_slice(&buf[..n]);
            if kept.len() > 2 * STDERR_KEEP {
                kept.drain(..kept.len() - STDERR_KEEP);
            }
        }
        kept
    })
}

fn ext(format: VideoFormat) -> &'static str {
    if format == VideoFormat::Mp4 {
        "mp4"
    } else {
        "webm"
    }
}

impl Ffmpeg {
    /// Starts ffmpeg writing `out` (through its temporary name) from `width × height` RGB
    /// frames.
    pub fn start(
        out: &Path,
        format: VideoFormat,
        settings: &VideoSettings,
        width: u32,
        height: u32,
    ) -> Result<Ffmpeg, EncodeError> {
        check_video_size(out, format, width, height)?;
        let tmp = crate::temp_path(out);
        let mut cmd = Command::new("ffmpeg");
        cmd.args(["-hide_banner", "-loglevel", "error", "-y"])
            .args(["-f", "rawvideo", "-pix_fmt", "rgb24", "-video_size"])
            .arg(format!("{width}x{height}"))
            .arg("-framerate")
            .arg(rate(settings.fps))
            .args(["-i", "pipe:0"])
            .args(codec_args(format, settings.crf, width, height))
            .arg(&tmp);
        Self::run(cmd, out, tmp, ext(format))
    }

    fn run(
        mut cmd: Command,
        out: &Path,
        tmp: PathBuf,
        ext: &'static str,
    ) -> Result<Ffmpeg, EncodeError> {
        let mut child = spawn(&mut cmd, out, ext)?;
        let stdin = child.stdin.take();
        let stderr = child.stderr.take().map(collect);
        Ok(Ffmpeg {
            child,
            stdin,
            stderr,
            out: out.to_path_buf(),
            tmp,
        })
    }

    /// Sends one frame's RGB bytes.
    pub fn write(&mut self, rgb: &[u8]) -> Result<(), EncodeError> {
        let Some(stdin) = self.stdin.as_mut() else {
            return Err(self.failure());
        };
        if stdin.write_all(rgb).is_err() {
            // ffmpeg stopped reading: it failed, and its messages say why.
            self.stdin = None;
            return Err(self.failure());
        }
        Ok(())
    }

    /// Waits for ffmpeg and turns its messages into the error.
    fn failure(&mut self) -> EncodeError {
        self.stdin = None;
        let status = match self.child.wait() {
            Ok(s) => s.to_string(),
            Err(e) => e.to_string(),
        };
        let stderr = self
            .stderr
            .take()
            .and_then(|h| h.join().ok())
            .unwrap_or_default();
        let _ = std::fs::remove_file(&self.tmp);
        EncodeError::Ffmpeg {
            path: self.out.clone(),
            status,
            stderr: String::from_utf8_lossy(&stderr).trim().to_string(),
        }
    }

    /// Closes ffmpeg's input, waits for it and renames the output into place.
    pub fn finish(mut self, fsync: bool) -> Result<(), EncodeError> {
        self.stdin = None;
        let status = self.child.wait().map_err(|e| EncodeError::Io {
            path: PathBuf::from("ffmpeg"),
            source: e,
        })?;
        if !status.success() {
            return Err(self.failure());
        }
        let _ = self.stderr.take().map(JoinHandle::join);
        let io = |source| EncodeError::Io {
            path: self.out.clone(),
            source,
        };
        let done = (|| {
            if fsync {
                std::fs::File::open(&self.tmp)?.sync_all()?;
            }
            std::fs::rename(&self.tmp, &self.out)?;
            if fsync {
                crate::sync_dir(&self.out)?;
            }
            Ok(())
        })();
        if done.is_err() {
            let _ = std::fs::remove_file(&self.tmp);
        }
        done.map_err(io)
    }
}

impl Drop for Ffmpeg {
    /// An encode that did not finish: stop ffmpeg and remove its partial output.
    fn drop(&mut self) {
        self.stdin = None;
        if self.child.try_wait().ok().flatten().is_none() {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
        let _ = std::fs::remove_file(&self.tmp);
    }
}

/// Joins videos of one format without re-encoding (ffmpeg's concat demuxer; the list goes
/// through ffmpeg's standard input, so no list file is written).
pub fn concat_videos(inputs: &[PathBuf], out: &Path, fsync: bool) -> Result<(), EncodeError> {
    let format = VideoFormat::from_path(out)?;
    if !format.needs_ffmpeg() {
        return Err(EncodeError::Setting {
            path: out.to_path_buf(),
            message: "--concat joins .mp4 or .webm files; for .gif or .apng encode the frames \
                      of all parts together instead"
                .into(),
        });
    }
    let mut list = String::from("ffconcat version 1.0\n");
    for p in inputs {
        if VideoFormat::from_path(p).ok() != Some(format) {
            return Err(EncodeError::Setting {
                path: p.clone(),
                message: format!(
                    "--concat: every input has the output's format (.{})",
                    ext(format)
                ),
            });
        }
        let abs = std::fs::canonicalize(p).map_err(|source| EncodeError::Io {
            path: p.clone(),
            source,
        })?;
        let text = abs.to_string_lossy().replace('\'', r"'\''");
        list.push_str(&format!("file 'file:{text}'\n"));
    }
    let tmp = crate::temp_path(out);
    let mut cmd = Command::new("ffmpeg");
    cmd.args(["-hide_banner", "-loglevel", "error", "-y"])
        .args([
            "-f",
            "concat",
            "-safe",
            "0",
            "-protocol_whitelist",
            "file,pipe",
        ])
        .args(["-i", "pipe:0", "-c", "copy"]);
    if format == VideoFormat::Mp4 {
        cmd.args(["-movflags", "+faststart", "-f", "mp4"]);
    } else {
        cmd.args(["-f", "webm"]);
    }
    cmd.arg(&tmp);
    let mut ff = Ffmpeg::run(cmd, out, tmp, ext(format))?;
    ff.write(list.as_bytes())?;
    ff.finish(fsync)
}
