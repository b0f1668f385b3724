//! Reading PNG files: the crate's one PNG decoder, used by the diff, `render --resume`,
//! `encode` and the textures.
//!
//! Every colour type and bit depth becomes 8-bit RGB or RGBA (grey becomes RGB, grey+alpha
//! RGBA, palettes and low bit depths are expanded, 16-bit samples keep their high byte). The
//! size is read from the header and checked against a pixel limit before any pixel memory is
//! allocated.

use std::io;
use std::path::{Path, PathBuf};

use super::{Image, PixelFormat};
use crate::limits::MAX_DIFF_PIXELS;

/// The 8-byte signature every PNG file starts with.
pub(crate) const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1a, b'\n'];

/// Why a PNG file cannot be read. Every message names the file.
#[derive(Debug, thiserror::Error)]
pub enum PngError {
    #[error("`{}` does not exist: give the path of a PNG file", .path.display())]
    /// The file does not exist.
    Missing {
        /// The path as given.
        path: PathBuf,
    },
    #[error("cannot read `{}`", .path.display())]
    /// The file exists but cannot be read.
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: io::Error,
    },
    #[error("`{}` is not a PNG file ({found}); flipbook reads PNG images", .path.display())]
    /// The file does not start with the PNG signature.
    NotPng {
        /// The file.
        path: PathBuf,
        /// What it starts with instead ("a GIF image", "text `hello`", …).
        found: String,
    },
    #[error("`{}` is a Git LFS pointer: run `git lfs pull` to fetch the image it stands for", .path.display())]
    /// A Git LFS pointer file stands where the PNG should be.
    LfsPointer {
        /// The file.
        path: PathBuf,
    },
    #[error("`{}` is a corrupt or truncated PNG: {reason}", .path.display())]
    /// The PNG decoder refused the file.
    BadPng {
        /// The file.
        path: PathBuf,
        /// The decoder's reason, in words.
        reason: String,
    },
    #[error("`{}` is {width}×{height} pixels, more than the {limit} pixels flipbook reads", .path.display())]
    /// The header announces more pixels than the limit (at most [`MAX_DIFF_PIXELS`]).
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Width from the header.
        width: u32,
        /// Height from the header.
        height: u32,
        /// The most pixels allowed.
        limit: u64,
    },
}

/// A PNG read from disk: the decoded pixels and the file's bytes (embedded as they are in
/// the HTML report).
#[derive(Debug, Clone)]
pub struct LoadedPng {
    /// The decoded pixels.
    pub image: Image,
    /// The file's bytes as read.
    pub bytes: Vec<u8>,
}

/// Reads and decodes the PNG at `path` to 8-bit RGB or RGBA (grey becomes RGB, grey+alpha
/// RGBA, palettes and low bit depths are expanded, 16-bit samples keep their high byte).
pub fn read_png(path: &Path) -> Result<LoadedPng, PngError> {
    let bytes = std::fs::read(path).map_err(|e| open_error(path, e))?;
    let image = decode_png(path, &bytes)?;
    Ok(LoadedPng { image, bytes })
}

/// `Missing` when `path` does not exist, else `Read` with the I/O error.
fn open_error(path: &Path, source: io::Error) -> PngError {
    match source.kind() {
        io::ErrorKind::NotFound => PngError::Missing {
            path: path.to_path_buf(),
        },
        _ => PngError::Read {
            path: path.to_path_buf(),
            source,
        },
    }
}

/// The width and height a PNG file's header gives, read without decoding its pixels.
pub fn png_size(path: &Path) -> Result<(u32, u32), PngError> {
    let file = std::fs::File::open(path).map_err(|e| open_error(path, e))?;
    let mut decoder = png::Decoder::new(io::BufReader::new(file));
    let info = decoder.read_header_info().map_err(|e| PngError::BadPng {
        path: path.to_path_buf(),
        reason: e.to_string(),
    })?;
    Ok((info.width, info.height))
}

/// A Git LFS pointer file (what a checkout without `git lfs pull` holds in place of the
/// image): small text starting with the spec line `version https://git-lfs…`.
#[must_use]
pub fn is_lfs_pointer(bytes: &[u8]) -> bool {
    bytes.len() < 1024 && bytes.starts_with(b"version https://git-lfs.")
}

/// Decodes PNG `bytes` (read from `path`, which names the file in errors).
pub fn decode_png(path: &Path, bytes: &[u8]) -> Result<Image, PngError> {
    decode_png_within(path, bytes, MAX_DIFF_PIXELS, u32::MAX)
}

/// [`decode_png`] with at most `max_pixels` pixels and `max_side` a side (a texture's
/// limits are lower), both read from the header before any pixel memory is allocated.
pub(crate) fn decode_png_within(
    path: &Path,
    bytes: &[u8],
    max_pixels: u64,
    max_side: u32,
) -> Result<Image, PngError> {
    if is_lfs_pointer(bytes) {
        return Err(PngError::LfsPointer {
            path: path.to_path_buf(),
        });
    }
    if bytes.len() < PNG_SIGNATURE.len() || bytes[..8] != PNG_SIGNATURE {
        let found = if bytes.is_empty() {
            "the file is empty".to_string()
        } else if bytes.len() < 8 && PNG_SIGNATURE.starts_with(bytes) {
            format!("only {} bytes, truncated inside the signature", bytes.len())
        } else {
            format!("it starts with {}", describe_start(bytes))
        };
        return Err(PngError::NotPng {
            path: path.to_path_buf(),
            found,
        });
    }
    let bad = |e: png::DecodingError| PngError::BadPng {
        path: path.to_path_buf(),
        reason: match e {
            png::DecodingError::IoError(e) if e.kind() == io::ErrorKind::UnexpectedEof => {
                "the file ends before the image data is complete".to_string()
            }
            other => other.to_string(),
        },
    };
    let mut decoder = png::Decoder::new(io::Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    // Limits bound the decoder's own buffers; the pixel buffer is checked below.
    decoder.set_limits(png::Limits {
        bytes: crate::limits::MAX_BYTES as usize,
    });
    let header = decoder.read_header_info().map_err(bad)?;
    let (width, height) = (header.width, header.height);
    if u64::from(width) * u64::from(height) > max_pixels || width.max(height) > max_side {
        return Err(PngError::TooLarge {
            path: path.to_path_buf(),
            width,
            height,
            limit: max_pixels,
        });
    }
    let mut reader = decoder.read_info().map_err(bad)?;
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| PngError::TooLarge {
            path: path.to_path_buf(),
            width,
            height,
            limit: max_pixels,
        })?;
    let mut buf = vec![0u8; size];
    let info = reader.next_frame(&mut buf).map_err(bad)?;
    buf.truncate(info.buffer_size());
    let (format, pixels) = match info.color_type {
        png::ColorType::Rgb => (PixelFormat::Rgb8, buf),
        png::ColorType::Rgba => (PixelFormat::Rgba8, buf),
        png::ColorType::Grayscale => (
            PixelFormat::Rgb8,
            buf.iter().flat_map(|&g| [g, g, g]).collect(),
        ),
        png::ColorType::GrayscaleAlpha => (
            PixelFormat::Rgba8,
            buf.chunks_exact(2)
                .flat_map(|p| [p[0], p[0], p[0], p[1]])
                .collect(),
        ),
        png::ColorType::Indexed => {
            return Err(PngError::BadPng {
                path: path.to_path_buf(),
                reason: "palette image could not be expanded".to_string(),
            })
        }
    };
    Ok(Image {
        width: info.width,
        height: info.height,
        format,
        pixels,
    })
}

/// "the bytes `GIF89a`" or "the bytes ff d8 ff e0 …" for a non-PNG file.
fn describe_start(bytes: &[u8]) -> String {
    let head = &bytes[..bytes.len().min(8)];
    let known = [
        (&b"GIF8"[..], "a GIF image"),
        (&[0xff, 0xd8, 0xff][..], "a JPEG image"),
        (&b"BM"[..], "a BMP image"),
        (&b"RIFF"[..], "a RIFF (WebP?) file"),
    ];
    for (magic, what) in known {
        if head.starts_with(magic) {
            return format!("the bytes of {what}");
        }
    }
    if head
        .iter()
        .all(|b| b.is_ascii_graphic() || *b == b' ' || *b == b'\n')
    {
        format!("text `{}`", String::from_utf8_lossy(head).trim_end())
    } else {
        let hex: Vec<String> = head.iter().map(|b| format!("{b:02x}")).collect();
        format!("the bytes {}", hex.join(" "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{encode_png, PngLevel};
    use std::path::Path;

    fn png_bytes(w: u32, h: u32, format: PixelFormat) -> Vec<u8> {
        let px: Vec<u8> = (0..w as usize * h as usize * format.bytes_per_pixel())
            .map(|i| (i * 37 % 251) as u8)
            .collect();
        let mut out = Vec::new();
        encode_png(&mut out, &px, w, h, format, PngLevel::Fast).unwrap();
        out
    }

    #[test]
    fn decodes_rgb_and_rgba() {
        for format in [PixelFormat::Rgb8, PixelFormat::Rgba8] {
            let img = decode_png(Path::new("x.png"), &png_bytes(5, 3, format)).unwrap();
            assert_eq!((img.width, img.height, img.format), (5, 3, format));
            assert_eq!(img.pixels.len(), 15 * format.bytes_per_pixel());
            assert_eq!(img.pixels[9], (9 * 37 % 251) as u8);
        }
    }

    #[test]
    fn grey_becomes_rgb() {
        let mut out = Vec::new();
        let mut enc = png::Encoder::new(&mut out, 2, 1);
        enc.set_color(png::ColorType::Grayscale);
        enc.set_depth(png::BitDepth::Eight);
        let mut w = enc.write_header().unwrap();
        w.write_image_data(&[10, 200]).unwrap();
        w.finish().unwrap();
        let img = decode_png(Path::new("g.png"), &out).unwrap();
        assert_eq!(img.format, PixelFormat::Rgb8);
        assert_eq!(img.pixels, vec![10, 10, 10, 200, 200, 200]);
    }

    #[test]
    fn truncated_and_foreign_files_are_named_errors() {
        let p = Path::new("dir/f.png");
        let full = png_bytes(40, 30, PixelFormat::Rgb8);
        for cut in [full.len() / 2, full.len() - 13, 20] {
            let e = decode_png(p, &full[..cut]).unwrap_err();
            let s = e.to_string();
            assert!(matches!(e, PngError::BadPng { .. }), "{s}");
            assert!(s.contains("dir/f.png"), "{s}");
        }
        let e = decode_png(p, b"GIF89a\x01\x00").unwrap_err().to_string();
        assert!(e.contains("not a PNG") && e.contains("GIF"), "{e}");
        let e = decode_png(p, b"").unwrap_err().to_string();
        assert!(e.contains("empty"), "{e}");
        let e = decode_png(p, b"hello world\n").unwrap_err().to_string();
        assert!(e.contains("text `hello wo`"), "{e}");
        let pointer = b"version https://git-lfs.github.com/spec/v1\noid sha256:4d7a214614ab2935c943f9e0ff69d22eadbb8f32b1258daaa5e2ca24d17e2393\nsize 12345\n";
        let e = decode_png(p, pointer).unwrap_err();
        assert!(matches!(e, PngError::LfsPointer { .. }));
        let e = e.to_string();
        assert!(
            e.contains("dir/f.png") && e.contains("is a Git LFS pointer: run `git lfs pull`"),
            "{e}"
        );
    }

    #[test]
    fn absurd_header_is_refused_before_allocating() {
        // A valid header claiming 100000 × 100000 pixels, and nothing else.
        let mut out = Vec::new();
        out.extend_from_slice(&PNG_SIGNATURE);
        let mut ihdr = Vec::new();
        ihdr.extend_from_slice(&100_000u32.to_be_bytes());
        ihdr.extend_from_slice(&100_000u32.to_be_bytes());
        ihdr.extend_from_slice(&[8, 2, 0, 0, 0]);
        out.extend_from_slice(&13u32.to_be_bytes());
        let mut chunk = b"IHDR".to_vec();
        chunk.extend_from_slice(&ihdr);
        out.extend_from_slice(&chunk);
        out.extend_from_slice(&crc32(&chunk).to_be_bytes());
        let e = decode_png(Path::new("big.png"), &out).unwrap_err();
        assert!(
            matches!(e, PngError::TooLarge { width: 100_000, .. }),
            "{e}"
        );
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(300))]

        /// Damaged files (cut short, bytes overwritten) give an error or an image, never a
        /// panic.
        #[test]
        fn damaged_pngs_never_panic(
            cut in 0usize..400,
            flips in proptest::collection::vec((0usize..400, proptest::prelude::any::<u8>()), 0..4),
        ) {
            let mut bytes = png_bytes(9, 7, PixelFormat::Rgba8);
            for (at, v) in flips {
                let n = bytes.len();
                bytes[at % n] = v;
            }
            bytes.truncate(cut.min(bytes.len()));
            if let Ok(img) = decode_png(Path::new("d.png"), &bytes) {
                let bpp = img.format.bytes_per_pixel();
                proptest::prop_assert_eq!(img.pixels.len(), (img.width * img.height) as usize * bpp);
            }
        }
    }

    fn crc32(data: &[u8]) -> u32 {
        let mut c = 0xffff_ffffu32;
        for &b in data {
            c ^= u32::from(b);
            for _ in 0..8 {
                c = if c & 1 != 0 {
                    0xedb8_8320 ^ (c >> 1)
                } else {
                    c >> 1
                };
            }
        }
        !c
    }
}
