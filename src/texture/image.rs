//! Decoded textures: PNG or JPEG bytes → a mip chain of 8-bit RGBA levels.

use std::io::Cursor;

use super::color::{encode_srgb8, DECODE8};
use crate::limits::{MAX_SIDE, MAX_TEXTURE_PIXELS as MAX_TEXELS};

/// Why an image cannot be used as a texture.
#[derive(Debug, thiserror::Error)]
pub enum TextureError {
    /// Neither PNG nor JPEG.
    #[error("the image is neither PNG nor JPEG (only those two are supported)")]
    UnknownFormat,
    /// Larger than [`MAX_SIDE`] a side or [`MAX_TEXELS`] in all.
    #[error(
        "the image is {width}×{height}: textures may be at most {MAX_SIDE} pixels a side \
         and {MAX_TEXELS} pixels in all; scale it down"
    )]
    TooLarge {
        /// Width from the image header.
        width: u32,
        /// Height from the image header.
        height: u32,
    },
    /// The decoder refused the bytes.
    #[error("the image cannot be decoded")]
    Decode(#[source] image::ImageError),
}

/// How a texture's 8-bit values map to the 0–1 values shading uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ColorSpace {
    /// RGB are sRGB-encoded (base colour, emissive): decoded to linear when sampled;
    /// alpha is linear.
    Srgb,
    /// Every channel is `byte / 255` (data textures, and TOML's no-gamma convention).
    Linear,
}

/// One mip level: `width × height` RGBA texels, rows top to bottom (texel `(0, 0)` is the
/// image's top-left corner, which is glTF's UV origin).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Level {
    pub(crate) width: u32,
    pub(crate) height: u32,
    pub(crate) texels: Vec<[u8; 4]>,
}

/// A texture: the image and its mip chain, level `k` of size `max(1, ⌊w/2^k⌋) × max(1,
/// ⌊h/2^k⌋)` down to 1 × 1. Levels are stored as 8-bit values in the texture's colour space
/// (as a GPU stores an `SRGB8_ALPHA8` texture) and decoded to linear 0–1 per fetch.
#[derive(Debug, Clone, PartialEq)]
pub struct Texture {
    pub(crate) levels: Vec<Level>,
    pub(crate) space: ColorSpace,
}

impl Texture {
    /// Decodes a PNG or JPEG image (recognised by its signature, not by a name). The size is
    /// read from the header and checked against the limits before any pixel is decoded.
    pub fn decode(bytes: &[u8], space: ColorSpace) -> Result<Texture, TextureError> {
        let format = image::guess_format(bytes).map_err(|_| TextureError::UnknownFormat)?;
        if !matches!(format, image::ImageFormat::Png | image::ImageFormat::Jpeg) {
            return Err(TextureError::UnknownFormat);
        }
        let reader = || image::ImageReader::with_format(Cursor::new(bytes), format);
        let (width, height) = reader().into_dimensions().map_err(TextureError::Decode)?;
        check_texture_size(width, height)?;
        let mut r = reader();
        let mut limits = image::Limits::default();
        limits.max_image_width = Some(MAX_SIDE);
        limits.max_image_height = Some(MAX_SIDE);
        // RGBA at 16 bits a channel is the largest buffer a decoder makes, plus the copy.
        limits.max_alloc = Some(MAX_TEXELS * 16);
        r.limits(limits);
        let img = r.decode().map_err(TextureError::Decode)?.into_rgba8();
        let texels = img.pixels().map(|p| p.0).collect();
        Ok(Texture::from_rgba8(width, height, texels, space))
    }

    /// A texture from texels in memory (`width · height` of them, rows top to bottom).
    ///
    /// # Panics
    /// When `texels.len() != width · height` or a side is 0 (a programming error: decoded
    /// images always match).
    #[must_use]
    pub fn from_rgba8(width: u32, height: u32, texels: Vec<[u8; 4]>, space: ColorSpace) -> Texture {
        assert!(width > 0 && height > 0);
        assert_eq!(texels.len(), width as usize * height as usize);
        let mut levels = vec![Level {
            width,
            height,
            texels,
        }];
        while let Some(next) = downsample(levels.last().unwrap(), space) {
            levels.push(next);
        }
        Texture { levels, space }
    }

    /// Width and height of the base level.
    #[must_use]
    pub fn size(&self) -> (u32, u32) {
        (self.levels[0].width, self.levels[0].height)
    }

    /// Number of mip levels (1 for a 1 × 1 image; `⌊log2(max(w, h))⌋ + 1` in general).
    #[must_use]
    pub fn level_count(&self) -> usize {
        self.levels.len()
    }

    /// Texel `(i, j)` of `level`, decoded to linear 0–1 RGBA. Indices must be in range.
    #[inline]
    #[must_use]
    pub(crate) fn fetch(&self, level: usize, i: u32, j: u32) -> [f32; 4] {
        let l = &self.levels[level];
        let t = l.texels[j as usize * l.width as usize + i as usize];
        decode(t, self.space)
    }
}

/// Refuses a texture size that is empty or past the limits.
pub fn check_texture_size(width: u32, height: u32) -> Result<(), TextureError> {
    if width == 0
        || height == 0
        || width > MAX_SIDE
        || height > MAX_SIDE
        || u64::from(width) * u64::from(height) > MAX_TEXELS
    {
        return Err(TextureError::TooLarge { width, height });
    }
    Ok(())
}

#[inline]
fn decode(t: [u8; 4], space: ColorSpace) -> [f32; 4] {
    let a = f32::from(t[3]) * (1.0 / 255.0);
    match space {
        ColorSpace::Srgb => [
            DECODE8[t[0] as usize],
            DECODE8[t[1] as usize],
            DECODE8[t[2] as usize],
            a,
        ],
        ColorSpace::Linear => [
            f32::from(t[0]) * (1.0 / 255.0),
            f32::from(t[1]) * (1.0 / 255.0),
            f32::from(t[2]) * (1.0 / 255.0),
            a,
        ],
    }
}

fn encode(c: [f32; 4], space: ColorSpace) -> [u8; 4] {
    let lin = |v: f32| (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8;
    match space {
        ColorSpace::Srgb => [
            encode_srgb8(c[0]),
            encode_srgb8(c[1]),
            encode_srgb8(c[2]),
            lin(c[3]),
        ],
        ColorSpace::Linear => c.map(lin),
    }
}

/// The next mip level: each texel is the mean, in linear values, of the 2 × 2 block it covers
/// (a 1 × 2 or 2 × 1 block along a side that is already 1; the last row or column of an odd
/// side is dropped, as `⌊w/2⌋` says). `None` below 1 × 1.
fn downsample(l: &Level, space: ColorSpace) -> Option<Level> {
    if l.width == 1 && l.height == 1 {
        return None;
    }
    let (w, h) = ((l.width / 2).max(1), (l.height / 2).max(1));
    let (fx, fy) = (
        if l.width > 1 { 2 } else { 1 },
        if l.height > 1 { 2 } else { 1 },
    );
    let n = (fx * fy) as f32;
    let mut texels = Vec::with_capacity(w as usize * h as usize);
    for j in 0..h {
        for i in 0..w {
            let mut sum = [0f32; 4];
            for dy in 0..fy {
                for dx in 0..fx {
                    let (x, y) = (i * fx + dx, j * fy + dy);
                    let t = decode(l.texels[(y * l.width + x) as usize], space);
                    for c in 0..4 {
                        sum[c] += t[c];
                    }
                }
            }
            texels.push(encode(sum.map(|s| s / n), space));
        }
    }
    Some(Level {
        width: w,
        height: h,
        texels,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn png(width: u32, height: u32, f: impl Fn(u32, u32) -> [u8; 4]) -> Vec<u8> {
        let mut out = Vec::new();
        let mut enc = png::Encoder::new(&mut out, width, height);
        enc.set_color(png::ColorType::Rgba);
        let mut w = enc.write_header().unwrap();
        let mut data = Vec::new();
        for y in 0..height {
            for x in 0..width {
                data.extend_from_slice(&f(x, y));
            }
        }
        w.write_image_data(&data).unwrap();
        drop(w);
        out
    }

    #[test]
    fn png_texels_arrive_in_place_and_decode_to_linear() {
        let bytes = png(3, 2, |x, y| {
            [(x * 100) as u8, (y * 200) as u8, 7, 255 - x as u8]
        });
        let t = Texture::decode(&bytes, ColorSpace::Linear).unwrap();
        assert_eq!(t.size(), (3, 2));
        let v = t.fetch(0, 2, 1);
        let want = [200.0, 200.0, 7.0, 253.0];
        for (got, want) in v.iter().zip(want) {
            assert!((got - want / 255.0).abs() < 1e-6, "{v:?}");
        }
        let s = Texture::decode(&bytes, ColorSpace::Srgb).unwrap();
        let v = s.fetch(0, 1, 0);
        // sRGB decode of the colour channels only; alpha stays linear.
        assert!((v[0] - crate::texture::srgb_to_linear(100.0 / 255.0)).abs() < 1e-7);
        assert!((v[3] - 254.0 / 255.0).abs() < 1e-6);
    }

    #[test]
    fn jpeg_decodes() {
        // A flat mid-grey JPEG encoded by the `image` crate decodes back to (nearly) it.
        let img = image::RgbImage::from_pixel(16, 8, image::Rgb([128, 64, 32]));
        let mut bytes = Vec::new();
        img.write_to(&mut Cursor::new(&mut bytes), image::ImageFormat::Jpeg)
            .unwrap();
        let t = Texture::decode(&bytes, ColorSpace::Linear).unwrap();
        assert_eq!(t.size(), (16, 8));
        let v = t.fetch(0, 5, 5);
        for (got, want) in v.iter().zip([128.0, 64.0, 32.0, 255.0]) {
            assert!((got * 255.0 - want).abs() <= 3.0, "{v:?}");
        }
    }

    #[test]
    fn refuses_garbage_and_oversized_headers() {
        assert!(matches!(
            Texture::decode(b"GIF89a....", ColorSpace::Srgb),
            Err(TextureError::UnknownFormat)
        ));
        // A PNG whose header claims 20000 × 1 pixels is refused from the header alone.
        let mut bytes = png(1, 1, |_, _| [0; 4]);
        // IHDR width at offset 16 (signature 8, length 4, type 4), then its CRC at 29.
        bytes[16..20].copy_from_slice(&20_000u32.to_be_bytes());
        let crc = png_crc(&bytes[12..29]);
        bytes[29..33].copy_from_slice(&crc.to_be_bytes());
        let e = Texture::decode(&bytes, ColorSpace::Srgb).unwrap_err();
        assert!(
            matches!(
                e,
                TextureError::TooLarge {
                    width: 20_000,
                    height: 1
                }
            ),
            "{e:?}"
        );
        assert!(check_texture_size(8192, 8192).is_ok());
        assert!(check_texture_size(8192, 8193).is_err());
        assert!(check_texture_size(0, 1).is_err());
    }

    fn png_crc(data: &[u8]) -> u32 {
        let mut crc = !0u32;
        for &b in data {
            crc ^= u32::from(b);
            for _ in 0..8 {
                crc = if crc & 1 == 1 {
                    (crc >> 1) ^ 0xEDB8_8320
                } else {
                    crc >> 1
                };
            }
        }
        !crc
    }

    #[test]
    fn mip_chain_sizes_and_means() {
        // 5 × 2: levels 5×2, 2×1, 1×1.
        let texels = (0..10).map(|i| [i as u8 * 20, 0, 0, 255]).collect();
        let t = Texture::from_rgba8(5, 2, texels, ColorSpace::Linear);
        let sizes: Vec<_> = t.levels.iter().map(|l| (l.width, l.height)).collect();
        assert_eq!(sizes, [(5, 2), (2, 1), (1, 1)]);
        // Level 1 texel 0 is the mean of (0,0),(1,0),(0,1),(1,1) = 0, 20, 100, 120 → 60.
        assert_eq!(t.levels[1].texels[0][0], 60);
        // Level 1 texel 1: 40, 60, 140, 160 → 100; level 2: (60 + 100)/2 = 80.
        assert_eq!(t.levels[1].texels[1][0], 100);
        assert_eq!(t.levels[2].texels[0][0], 80);
    }

    #[test]
    fn srgb_mips_average_light_not_bytes() {
        // Black and white texels average to linear ½, which is sRGB byte 188, not 128.
        let t = Texture::from_rgba8(
            2,
            1,
            vec![[0, 0, 0, 255], [255, 255, 255, 255]],
            ColorSpace::Srgb,
        );
        assert_eq!(t.levels[1].texels[0], [188, 188, 188, 255]);
    }
}
