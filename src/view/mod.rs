//! The flipbook page: one self-contained HTML file that plays a directory of frames, with
//! play and pause, a scrub bar, single-frame steps (the arrow keys), the frame rate and
//! looping, a frame counter and the frame's time; optionally each frame beside or over its
//! golden in the report's views (side by side, slider, onion skin, difference), and a
//! channel plot with a cursor that follows the frame.
//!
//! Frames are linked by their path relative to the page, so a page written into (or beside)
//! a frame directory keeps working when the directory is downloaded as a CI artifact;
//! [`ViewJob::embed`] inlines them as `data:` URIs instead, up to [`MAX_EMBED_BYTES`]. The
//! page's style is the HTML report's, its script (`page.js`) is inline, and it fetches
//! nothing from a network.
//!
//! The channel plot is drawn with fixed insets and the x range `[start, end]` of the scene,
//! so a frame at time `t` sits at `px = left + (t − start)/(end − start)·(width − left −
//! right)` (times the plot's scale), which the script uses to place the cursor.

use std::io::{self, Write};
use std::path::{Component, Path, PathBuf};

use crate::diff::report::{base64, escape, STYLE};
use crate::{scan_frames, ChannelSpec, EncodeError, Insets, NamePattern, Plot, PlotError, Scene};

/// The largest total size of the frames (and goldens) that `--embed` inlines: 64 MiB,
/// about what a browser opens from one file without stalling.
pub const MAX_EMBED_BYTES: u64 = 64 << 20;

/// The plot's insets in figure pixels (fixed, so that the cursor's mapping is known).
const PLOT_INSETS: Insets = Insets {
    left: 70.0,
    right: 24.0,
    top: 34.0,
    bottom: 50.0,
};

/// The page's script (see the module docs).
const PAGE_JS: &str = include_str!("page.js");

/// What a page shows.
#[derive(Debug, Clone)]
pub struct ViewJob {
    /// The frame directory.
    pub frames: PathBuf,
    /// Frame file names (default `frame_####.png`).
    pub pattern: NamePattern,
    /// The page to write.
    pub output: PathBuf,
    /// Goldens paired with the frames by file name.
    pub golden: Option<PathBuf>,
    /// A scene for frame times, and the channels to plot (may be empty: times only).
    pub scene: Option<Scene>,
    /// The scene file, as given (the plot's channel names are read from it).
    pub scene_path: Option<PathBuf>,
    /// Channels of `scene` to plot.
    pub channels: Vec<ChannelSpec>,
    /// Frames per second when there is no scene (the scene's rate otherwise).
    pub fps: f64,
    /// Inline the frames as `data:` URIs (a single file) instead of linking them.
    pub embed: bool,
}

/// Why a page could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ViewError {
    /// The frame directory could not be scanned, or holds no frames.
    #[error(transparent)]
    Frames(#[from] EncodeError),
    /// The channel plot could not be made.
    #[error(transparent)]
    Plot(Box<PlotError>),
    /// `--embed` past [`MAX_EMBED_BYTES`].
    #[error("--embed would inline {} MiB of images, over the {} MiB limit: link the frames (leave out --embed) or view fewer frames", .bytes >> 20, MAX_EMBED_BYTES >> 20)]
    TooLarge {
        /// The total size of the images.
        bytes: u64,
    },
    /// A file could not be read or written (the cause follows in the error chain).
    #[error("{}: cannot read or write it", .path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        #[source]
        source: io::Error,
    },
}

impl From<PlotError> for ViewError {
    fn from(e: PlotError) -> ViewError {
        // Boxed: a plot error is large, and every `Result` of this module carries the enum.
        ViewError::Plot(Box::new(e))
    }
}

/// One frame of the page.
#[derive(Debug, Clone, PartialEq)]
struct Entry {
    frame: u64,
    time: f64,
    src: String,
    golden: Option<String>,
}

/// Writes the page (atomically) and returns the number of frames it plays.
pub fn write_view_page(job: &ViewJob) -> Result<usize, ViewError> {
    let io_err = |path: &Path| {
        let path = path.to_path_buf();
        move |source| ViewError::Io { path, source }
    };
    let files = scan_frames(&job.frames, &job.pattern, true)?;
    let goldens: Vec<Option<PathBuf>> = files
        .iter()
        .map(|f| {
            let g = job.golden.as_ref()?.join(f.path.file_name()?);
            g.is_file().then_some(g)
        })
        .collect();
    if job.embed {
        let mut bytes = 0u64;
        for p in files
            .iter()
            .map(|f| &f.path)
            .chain(goldens.iter().flatten())
        {
            bytes += std::fs::metadata(p).map_err(io_err(p))?.len();
        }
        if bytes > MAX_EMBED_BYTES {
            return Err(ViewError::TooLarge { bytes });
        }
    }
    let (fps, start) = match &job.scene {
        Some(s) => (s.render.fps, s.render.start),
        None => (job.fps, 0.0),
    };
    let page_dir = absolute(job.output.parent().unwrap_or(Path::new(".")));
    let src_of = |p: &Path| -> Result<String, ViewError> {
        if job.embed {
            let png = std::fs::read(p).map_err(io_err(p))?;
            Ok(data_uri(&png))
        } else {
            Ok(url_path(&relative(&page_dir, &absolute(p))))
        }
    };
    let mut entries = Vec::with_capacity(files.len());
    for (f, g) in files.iter().zip(&goldens) {
        entries.push(Entry {
            frame: f.frame,
            time: start + f.frame as f64 / fps,
            src: src_of(&f.path)?,
            golden: g.as_deref().map(src_of).transpose()?,
        });
    }
    let plot = match (&job.scene, &job.scene_path) {
        (Some(scene), Some(path)) if !job.channels.is_empty() => {
            Some(channel_plot(scene, path, &job.channels)?)
        }
        _ => None,
    };
    let title = format!("flipbook view: {}", job.frames.display());
    // `-o pages/shot.html` makes `pages/`, as `render -o` makes its directory.
    if let Some(parent) = job.output.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(io_err(parent))?;
    }
    crate::write_atomic_with(&job.output, false, |w| {
        page(
            w,
            &title,
            &entries,
            fps,
            job.golden.is_some(),
            plot.as_ref(),
        )
    })
    .map_err(io_err(&job.output))?;
    Ok(entries.len())
}

/// The channel plot as a PNG and the cursor's mapping: `x_px = a + b·t`, as fractions of the
/// image's width.
struct ChannelPlot {
    png: Vec<u8>,
    x0: f64,
    dx: f64,
}

fn channel_plot(
    scene: &Scene,
    path: &Path,
    specs: &[ChannelSpec],
) -> Result<ChannelPlot, ViewError> {
    let mut plot = Plot::from_channels(scene, path, specs)?;
    let (t0, t1) = (scene.render.start, scene.render.end);
    let t1 = if t1 > t0 { t1 } else { t0 + 1.0 };
    plot.width = 800;
    plot.height = 260;
    plot.title = String::new();
    plot.insets = Some(PLOT_INSETS);
    plot.x_range = Some((t0, t1));
    let img = plot.render();
    let mut png = Vec::new();
    crate::encode_png(
        &mut png,
        &img.pixels,
        img.width,
        img.height,
        img.format,
        crate::PngLevel::Fast,
    )
    .map_err(|source| ViewError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    // Fractions of the width, so the mapping holds at any displayed size.
    let w = f64::from(plot.width);
    let inner = w - PLOT_INSETS.left - PLOT_INSETS.right;
    Ok(ChannelPlot {
        png,
        x0: (PLOT_INSETS.left - t0 / (t1 - t0) * inner) / w,
        dx: inner / (t1 - t0) / w,
    })
}

fn data_uri(png: &[u8]) -> String {
    let mut out = b"data:image/png;base64,".to_vec();
    base64(&mut out, png).expect("writing to a Vec cannot fail");
    String::from_utf8(out).expect("base64 is ASCII")
}

/// A JSON string literal (the frame list is inline JSON that the script reads).
fn json_str(s: &str) -> String {
    serde_json::to_string(s).expect("a string serialises")
}

fn page(
    w: &mut dyn Write,
    title: &str,
    entries: &[Entry],
    fps: f64,
    golden: bool,
    plot: Option<&ChannelPlot>,
) -> io::Result<()> {
    write!(
        w,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <title>{}</title><style>{STYLE}{PAGE_STYLE}</style></head>\n<body>\n\
         <h1>{}</h1>\n<div id=\"player\"></div>\n",
        escape(title),
        escape(title)
    )?;
    if let Some(p) = plot {
        write!(
            w,
            "<div id=\"plot\" data-x0=\"{}\" data-dx=\"{}\"><img alt=\"channel plot\" src=\"data:image/png;base64,",
            p.x0, p.dx
        )?;
        base64(w, &p.png)?;
        writeln!(w, "\"><div id=\"cursor\"></div></div>")?;
    }
    write!(w, "<script>var FRAMES=[")?;
    for (k, e) in entries.iter().enumerate() {
        if k > 0 {
            write!(w, ",")?;
        }
        write!(
            w,
            "{{\"frame\":{},\"time\":{},\"src\":{}",
            e.frame,
            e.time,
            json_str(&e.src)
        )?;
        if let Some(g) = &e.golden {
            write!(w, ",\"golden\":{}", json_str(g))?;
        }
        write!(w, "}}")?;
    }
    writeln!(
        w,
        "],FPS={fps},GOLDEN={golden};\n{PAGE_JS}</script>\n</body></html>"
    )
}

/// The page's own additions to the report's style.
const PAGE_STYLE: &str = "\
#player .stage{background:#000}.controls{margin:.5em 0;display:flex;gap:.6em;align-items:center;\
flex-wrap:wrap}.controls input[type=range].scrub{flex:1 1 320px}#counter{font-family:ui-monospace,\
monospace}.blend{mix-blend-mode:difference}#plot{position:relative;display:inline-block;\
max-width:100%;line-height:0;margin-top:.6em}#plot img{max-width:100%}#cursor{position:absolute;\
top:0;bottom:0;width:2px;margin-left:-1px;background:#ff00ff}";

/// `p` as an absolute path, without `.` components (`..` is kept: the file system decides).
fn absolute(p: &Path) -> PathBuf {
    let p = if p.is_absolute() {
        p.to_path_buf()
    } else {
        std::env::current_dir().unwrap_or_default().join(p)
    };
    p.components().filter(|c| *c != Component::CurDir).collect()
}

/// The path from directory `from` to `to` (both absolute): `..` for each component of
/// `from` past their common prefix, then the rest of `to`.
fn relative(from: &Path, to: &Path) -> PathBuf {
    let a: Vec<_> = from.components().collect();
    let b: Vec<_> = to.components().collect();
    let common = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let mut out = PathBuf::new();
    for _ in common..a.len() {
        out.push("..");
    }
    for c in &b[common..] {
        out.push(c);
    }
    out
}

/// A relative path as a URL path: `/` separators, and every byte outside the unreserved
/// set percent-encoded.
fn url_path(p: &Path) -> String {
    let mut out = String::new();
    for (k, c) in p.components().enumerate() {
        if k > 0 {
            out.push('/');
        }
        for b in c.as_os_str().to_string_lossy().bytes() {
            if b.is_ascii_alphanumeric() || b"-._~".contains(&b) {
                out.push(b as char);
            } else {
                out.push_str(&format!("%{b:02X}"));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_paths_climb_then_descend() {
        let r = relative(Path::new("/a/b/c"), Path::new("/a/d/f.png"));
        assert_eq!(r, PathBuf::from("../../d/f.png"));
        assert_eq!(
            relative(Path::new("/a/b"), Path::new("/a/b/f.png")),
            PathBuf::from("f.png")
        );
    }

    #[test]
    fn url_paths_are_percent_encoded() {
        assert_eq!(
            url_path(Path::new("../my frames/f#1.png")),
            "../my%20frames/f%231.png"
        );
    }

    #[test]
    fn json_strings_cannot_close_the_script() {
        // `</script>` inside a frame name must not end the inline script.
        let s = json_str("a\"b");
        assert_eq!(s, "\"a\\\"b\"");
        assert!(!url_path(Path::new("</script>.png")).contains('<'));
    }
}
