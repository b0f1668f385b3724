//! PNG encoding, frame names and atomic writes.
//!
//! Every file flipbook writes goes to a temporary name in the same directory first and is
//! renamed into place, so a file that exists is complete, even after a crash or Ctrl-C.

use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::Path;

mod png_read;
mod temp;

pub use png_read::{decode_png, is_lfs_pointer, png_size, read_png, LoadedPng, PngError};
pub(crate) use png_read::{decode_png_within, PNG_SIGNATURE};
pub use temp::{remove_stale_temps, temp_owner, temp_path};

/// How hard the PNG encoder works.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PngLevel {
    /// Fast deflate and the Up filter: encoding stays a small part of the frame time.
    #[default]
    Fast,
    /// Best compression with adaptive filtering: for images that are committed
    /// (goldens, docs).
    Best,
}

/// Pixel layout of a buffer handed to [`encode_png`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PixelFormat {
    /// 3 bytes a pixel, rows top to bottom.
    Rgb8,
    /// 4 bytes a pixel (straight alpha), rows top to bottom.
    Rgba8,
}

impl PixelFormat {
    /// Bytes per pixel.
    #[must_use]
    pub fn bytes_per_pixel(self) -> usize {
        match self {
            PixelFormat::Rgb8 => 3,
            PixelFormat::Rgba8 => 4,
        }
    }
}

/// An 8-bit image in memory, rows top to bottom: what the renderer and the plots produce and
/// what the diff compares.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Bytes a pixel and their meaning.
    pub format: PixelFormat,
    /// `width × height × format.bytes_per_pixel()` bytes.
    pub pixels: Vec<u8>,
}

impl Image {
    /// Writes the image as a PNG, atomically.
    pub fn write_png(&self, path: &Path, level: PngLevel) -> io::Result<()> {
        write_png_atomic(
            path,
            &self.pixels,
            self.width,
            self.height,
            self.format,
            level,
        )
    }

    /// An RGB image whose pixel `(x, y)` (origin top-left) is `f(x, y)`.
    #[must_use]
    pub fn from_fn_rgb(width: u32, height: u32, mut f: impl FnMut(u32, u32) -> [u8; 3]) -> Image {
        let mut pixels = Vec::with_capacity(width as usize * height as usize * 3);
        for y in 0..height {
            for x in 0..width {
                pixels.extend_from_slice(&f(x, y));
            }
        }
        Image {
            width,
            height,
            format: PixelFormat::Rgb8,
            pixels,
        }
    }

    /// The pixels as RGB (alpha dropped).
    #[must_use]
    pub fn to_rgb8_pixels(&self) -> Vec<u8> {
        match self.format {
            PixelFormat::Rgb8 => self.pixels.clone(),
            PixelFormat::Rgba8 => self
                .pixels
                .chunks_exact(4)
                .flat_map(|p| [p[0], p[1], p[2]])
                .collect(),
        }
    }

    /// Writes the image as a PNG, atomically, and with `fsync` durably (see
    /// [`write_atomic_with`]).
    pub fn write_png_with(&self, path: &Path, level: PngLevel, fsync: bool) -> io::Result<()> {
        write_atomic_with(path, fsync, |w| {
            encode_png(w, &self.pixels, self.width, self.height, self.format, level)
        })
    }

    /// The image as PNG bytes in memory (for reports, benchmarks and tests).
    pub fn to_png(&self, level: PngLevel) -> io::Result<Vec<u8>> {
        let mut out = Vec::with_capacity(self.pixels.len() / 8 + 1024);
        encode_png(
            &mut out,
            &self.pixels,
            self.width,
            self.height,
            self.format,
            level,
        )?;
        Ok(out)
    }
}

/// Encodes `pixels` (`width × height`, `format`) as PNG into `out`.
///
/// The output depends only on the inputs: no timestamps, no text chunks.
pub fn encode_png<W: Write>(
    out: W,
    pixels: &[u8],
    width: u32,
    height: u32,
    format: PixelFormat,
    level: PngLevel,
) -> io::Result<()> {
    let expected = width as usize * height as usize * format.bytes_per_pixel();
    if pixels.len() != expected {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!(
                "pixel buffer has {} bytes, a {width}×{height} image needs {expected}",
                pixels.len()
            ),
        ));
    }
    let mut enc = png::Encoder::new(out, width, height);
    enc.set_color(match format {
        PixelFormat::Rgb8 => png::ColorType::Rgb,
        PixelFormat::Rgba8 => png::ColorType::Rgba,
    });
    enc.set_depth(png::BitDepth::Eight);
    match level {
        PngLevel::Fast => {
            enc.set_compression(png::Compression::Fast);
            enc.set_filter(png::Filter::Up);
        }
        PngLevel::Best => {
            enc.set_compression(png::Compression::High);
            enc.set_filter(png::Filter::Adaptive);
        }
    }
    let mut writer = enc.write_header().map_err(png_to_io)?;
    writer.write_image_data(pixels).map_err(png_to_io)?;
    writer.finish().map_err(png_to_io)
}

fn png_to_io(e: png::EncodingError) -> io::Error {
    match e {
        png::EncodingError::IoError(e) => e,
        other => io::Error::other(other),
    }
}

/// Writes a PNG to `path` atomically: to a temporary name beside it, then renamed.
pub fn write_png_atomic(
    path: &Path,
    pixels: &[u8],
    width: u32,
    height: u32,
    format: PixelFormat,
    level: PngLevel,
) -> io::Result<()> {
    write_atomic(path, |w| {
        encode_png(w, pixels, width, height, format, level)
    })
}

/// Writes a file atomically: `fill` writes the contents to a temporary file in the same
/// directory, which is then renamed to `path`. On any error the temporary file is removed
/// and `path` is left as it was.
pub fn write_atomic(
    path: &Path,
    fill: impl FnOnce(&mut BufWriter<fs::File>) -> io::Result<()>,
) -> io::Result<()> {
    write_atomic_with(path, false, fill)
}

/// [`write_atomic`], and with `fsync` the file's data is flushed to the disk before the
/// rename and the directory entry after it, so the file survives a power loss once this
/// returns.
pub fn write_atomic_with(
    path: &Path,
    fsync: bool,
    fill: impl FnOnce(&mut BufWriter<fs::File>) -> io::Result<()>,
) -> io::Result<()> {
    let tmp = temp_path(path);
    let result = (|| {
        let file = fs::File::create(&tmp)?;
        let mut w = BufWriter::with_capacity(1 << 16, file);
        fill(&mut w)?;
        w.flush()?;
        let file = w.into_inner().map_err(io::IntoInnerError::into_error)?;
        if fsync {
            file.sync_all()?;
        }
        drop(file);
        fs::rename(&tmp, path)?;
        if fsync {
            sync_dir(path)?;
        }
        Ok(())
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// Flushes the directory holding `path` (its new entry) to the disk. A no-op where
/// directories cannot be opened as files.
pub fn sync_dir(path: &Path) -> io::Result<()> {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    match fs::File::open(dir) {
        Ok(d) => d.sync_all().or_else(|e| {
            // Some file systems refuse fsync on a directory: nothing more can be done.
            if e.kind() == io::ErrorKind::InvalidInput {
                Ok(())
            } else {
                Err(e)
            }
        }),
        Err(_) => Ok(()),
    }
}

/// The file name of frame `k`: `frame_0000.png`, … (zero-padded to at least four digits).
#[must_use]
pub fn frame_file_name(k: u64) -> String {
    format!("frame_{k:04}.png")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_names_pad_to_four_digits_and_grow() {
        assert_eq!(frame_file_name(0), "frame_0000.png");
        assert_eq!(frame_file_name(42), "frame_0042.png");
        assert_eq!(frame_file_name(12345), "frame_12345.png");
    }

    #[test]
    fn png_round_trips_through_the_image_crate() {
        let dir = tempfile::tempdir().unwrap();
        let px: Vec<u8> = (0..4 * 3 * 3).map(|i| (i * 7) as u8).collect();
        for level in [PngLevel::Fast, PngLevel::Best] {
            let p = dir.path().join("a.png");
            write_png_atomic(&p, &px, 4, 3, PixelFormat::Rgb8, level).unwrap();
            let img = image::open(&p).unwrap().to_rgb8();
            assert_eq!(img.dimensions(), (4, 3));
            assert_eq!(img.as_raw(), &px);
        }
        // No temporary file is left behind.
        let names: Vec<_> = fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 1);
    }

    #[test]
    fn failed_write_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("b.png");
        let err = write_png_atomic(&p, &[0; 5], 4, 3, PixelFormat::Rgb8, PngLevel::Fast);
        assert!(err.is_err());
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}
