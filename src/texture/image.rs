//! Decoded textures: PNG or JPEG bytes → a mip chain of 8-bit RGBA levels.

use glam::Vec4;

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
    /// The PNG decoder refused the bytes.
    #[error("the PNG image cannot be decoded: {0}")]
    Png(String),
    /// The JPEG decoder refused the bytes.
    #[error("the JPEG image cannot be decoded")]
    Jpeg(#[source] zune_jpeg::errors::DecodeErrors),
}

use crate::output::PNG_SIGNATURE;
const JPEG_SOI: [u8; 3] = [0xff, 0xd8, 0xff];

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
/// (as a GPU stores an `SRGB8_ALPHA8` texture), which mip levels are computed from.
///
/// Sampling reads linear 0–1 values. A texture whose mip chain has at most
/// `MAX_PREDECODED` texels keeps them decoded as well, one `f32` RGBA texel a load (four
/// times the memory: at most 64 MiB); a larger one is decoded per fetch through its 8-bit
/// table. Both give the same values, to the bit (`Texture::texel_at`).
#[derive(Debug, Clone, PartialEq)]
pub struct Texture {
    pub(crate) levels: Vec<Level>,
    pub(crate) space: ColorSpace,
    /// The 8-bit → linear 0–1 table of `space`, looked up per channel of each fetch.
    lut: &'static [f32; 256],
    /// Every level's texels decoded by [`Texture::texel_at`], one level after the other
    /// (level `k` from texel `tables.start[k]`); empty above [`MAX_PREDECODED`].
    decoded: Vec<Vec4>,
    /// Per level: where it starts in `decoded`, and its sides.
    tables: LevelTables,
}

/// Per mip level `k` (levels number at most [`MAX_LEVELS`]; the entries past the last are
/// 0): its first texel in the texture's decoded texels, its width and its height, as `i32`
/// (exact: the decoded texels number at most [`MAX_PREDECODED`], sides at most
/// [`MAX_SIDE`]). Sixteen entries: a table the AVX2 sampler looks up in two registers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct LevelTables {
    pub(crate) start: [i32; 16],
    pub(crate) width: [i32; 16],
    pub(crate) height: [i32; 16],
    /// Every level's sides are powers of two (then wrapping by repeat is a mask).
    pub(crate) pow2: bool,
}

/// Mip levels a texture has at most: sides up to [`MAX_SIDE`] = 2^14 halve 14 times.
pub(crate) const MAX_LEVELS: usize = 15;
const _: () = assert!(MAX_SIDE == 1 << (MAX_LEVELS - 1) && MAX_LEVELS <= 16);

/// Texels of a mip chain (all levels) up to which a texture keeps them decoded to `f32`
/// (16 bytes a texel: 64 MiB): a 2048 × 1024 texture and below, not a 2048² one.
pub(crate) const MAX_PREDECODED: usize = 1 << 22;

/// `k / 255` for every byte `k`.
static LINEAR8: std::sync::LazyLock<[f32; 256]> =
    std::sync::LazyLock::new(|| std::array::from_fn(|k| k as f32 * (1.0 / 255.0)));

fn lut(space: ColorSpace) -> &'static [f32; 256] {
    match space {
        ColorSpace::Srgb => &DECODE8,
        ColorSpace::Linear => &LINEAR8,
    }
}

impl Texture {
    /// Decodes a PNG or JPEG image (recognised by its signature, not by a name). The size is
    /// read from the header, and its pixel count checked against the limit before any pixel is decoded.
    ///
    /// PNG goes through the crate's one PNG decoder ([`crate::decode_png`]), every colour
    /// type and depth normalised to 8 bits (16-bit samples keep their high byte); JPEG through
    /// `zune-jpeg` (baseline and progressive, converted to RGBA).
    pub fn decode(bytes: &[u8], space: ColorSpace) -> Result<Texture, TextureError> {
        let (width, height, texels) = if bytes.starts_with(&PNG_SIGNATURE) {
            decode_png(bytes)?
        } else if bytes.starts_with(&JPEG_SOI) {
            decode_jpeg(bytes)?
        } else {
            return Err(TextureError::UnknownFormat);
        };
        Ok(Texture::from_rgba8(width, height, texels, space))
    }

    /// A texture from texels in memory (`width · height` of them, rows top to bottom).
    ///
    /// # Panics
    /// When `texels.len() != width · height` or a side is 0 or above [`MAX_SIDE`] (a
    /// programming error: decoded images always match and are checked; the sampler's
    /// arithmetic relies on the bound).
    #[must_use]
    pub fn from_rgba8(width: u32, height: u32, texels: Vec<[u8; 4]>, space: ColorSpace) -> Texture {
        assert!(width > 0 && height > 0 && width <= MAX_SIDE && height <= MAX_SIDE);
        assert_eq!(texels.len(), width as usize * height as usize);
        let mut levels = vec![Level {
            width,
            height,
            texels,
        }];
        while let Some(next) = downsample(levels.last().unwrap(), space) {
            levels.push(next);
        }
        Texture::with_levels(levels, space, MAX_PREDECODED)
    }

    /// The texture of `levels`, with its texels pre-decoded if there are at most `limit`.
    fn with_levels(levels: Vec<Level>, space: ColorSpace, limit: usize) -> Texture {
        assert!(!levels.is_empty() && levels.len() <= MAX_LEVELS);
        let mut tables = LevelTables {
            start: [0; 16],
            width: [0; 16],
            height: [0; 16],
            pow2: levels
                .iter()
                .all(|l| l.width.is_power_of_two() && l.height.is_power_of_two()),
        };
        let mut total = 0;
        for (k, l) in levels.iter().enumerate() {
            // Sides up to `MAX_SIDE`, totals checked against `MAX_PREDECODED` before use.
            tables.start[k] = total.min(MAX_PREDECODED) as i32;
            tables.width[k] = l.width as i32;
            tables.height[k] = l.height as i32;
            total += l.texels.len();
        }
        let mut t = Texture {
            levels,
            space,
            lut: lut(space),
            decoded: Vec::new(),
            tables,
        };
        if total <= limit && total <= MAX_PREDECODED {
            t.decoded = t
                .levels
                .iter()
                .flat_map(|l| (0..l.texels.len()).map(|k| Vec4::from_array(t.texel_at(l, k))))
                .collect();
        }
        t
    }

    /// A texture with the given levels (tests of level selection).
    #[cfg(test)]
    pub(crate) fn from_levels(levels: Vec<Level>, space: ColorSpace) -> Texture {
        Texture::with_levels(levels, space, MAX_PREDECODED)
    }

    /// The same texture without its pre-decoded texels: every fetch decodes through the
    /// table (tests that both ways agree).
    #[cfg(test)]
    pub(crate) fn without_predecoded(&self) -> Texture {
        Texture::with_levels(self.levels.clone(), self.space, 0)
    }

    /// Whether the texels are kept decoded.
    #[cfg(test)]
    pub(crate) fn is_predecoded(&self) -> bool {
        !self.decoded.is_empty()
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
    #[cfg(test)]
    pub(crate) fn fetch(&self, level: usize, i: u32, j: u32) -> [f32; 4] {
        let l = &self.levels[level];
        self.texel_at(l, j as usize * l.width as usize + i as usize)
    }

    /// The decoded texels of level `level`, when the texture keeps them
    /// ([`Texture::texel_at`] of each).
    #[inline(always)]
    pub(crate) fn decoded(&self, level: usize) -> Option<&[Vec4]> {
        if self.decoded.is_empty() {
            return None;
        }
        let start = self.tables.start[level] as usize;
        Some(&self.decoded[start..start + self.levels[level].texels.len()])
    }

    /// Every level's decoded texels, one level after the other, and where each level
    /// starts and its sides ([`LevelTables`]), when the texture keeps them decoded.
    #[inline(always)]
    pub(crate) fn decoded_levels(&self) -> Option<(&[Vec4], &LevelTables)> {
        (!self.decoded.is_empty()).then_some((self.decoded.as_slice(), &self.tables))
    }

    /// Texel `k` (row-major: `j · width + i`) of level `l` (one of this texture's), decoded.
    #[inline(always)]
    pub(crate) fn texel_at(&self, l: &Level, k: usize) -> [f32; 4] {
        let t = l.texels[k];
        let lut = self.lut;
        [
            lut[t[0] as usize],
            lut[t[1] as usize],
            lut[t[2] as usize],
            f32::from(t[3]) * (1.0 / 255.0),
        ]
    }
}

/// A PNG's texels, RGBA, through the crate's PNG decoder ([`crate::read_png`]'s).
fn decode_png(bytes: &[u8]) -> Result<(u32, u32, Vec<[u8; 4]>), TextureError> {
    use crate::output::PngError;
    let image =
        crate::output::decode_png_within(std::path::Path::new(""), bytes, MAX_TEXELS, MAX_SIDE)
            .map_err(|e| match e {
                PngError::TooLarge { width, height, .. } => {
                    TextureError::TooLarge { width, height }
                }
                PngError::BadPng { reason, .. } => TextureError::Png(reason),
                other => TextureError::Png(other.to_string()),
            })?;
    let (width, height) = (image.width, image.height);
    check_texture_size(width, height)?;
    let texels = match image.format {
        crate::PixelFormat::Rgba8 => image
            .pixels
            .chunks_exact(4)
            .map(|p| [p[0], p[1], p[2], p[3]])
            .collect(),
        crate::PixelFormat::Rgb8 => image
            .pixels
            .chunks_exact(3)
            .map(|p| [p[0], p[1], p[2], 255])
            .collect(),
    };
    Ok((width, height, texels))
}

/// A JPEG's texels, RGBA (alpha 255).
fn decode_jpeg(bytes: &[u8]) -> Result<(u32, u32, Vec<[u8; 4]>), TextureError> {
    use zune_jpeg::zune_core::{bytestream::ZCursor, colorspace, options::DecoderOptions};
    let options = DecoderOptions::default()
        .set_max_width(MAX_SIDE as usize)
        .set_max_height(MAX_SIDE as usize)
        .jpeg_set_out_colorspace(colorspace::ColorSpace::RGBA);
    let mut decoder = zune_jpeg::JpegDecoder::new_with_options(ZCursor::new(bytes), options);
    decoder.decode_headers().map_err(TextureError::Jpeg)?;
    let (w, h) = decoder.dimensions().unwrap_or((0, 0));
    let (width, height) = (w as u32, h as u32);
    check_texture_size(width, height)?;
    let pixels = decoder.decode().map_err(TextureError::Jpeg)?;
    let texels: Vec<[u8; 4]> = pixels
        .chunks_exact(4)
        .map(|p| [p[0], p[1], p[2], p[3]])
        .collect();
    if texels.len() != width as usize * height as usize {
        return Err(TextureError::TooLarge { width, height });
    }
    Ok((width, height, texels))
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
        img.write_to(
            &mut std::io::Cursor::new(&mut bytes),
            image::ImageFormat::Jpeg,
        )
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

    /// The pre-decoded texels are the table's decode of every texel, to the bit: every
    /// byte value in every channel, in both colour spaces, at every level.
    #[test]
    fn predecoded_texels_are_the_table_decode_of_every_value() {
        for space in [ColorSpace::Srgb, ColorSpace::Linear] {
            // 16 × 16 texels: channel c of texel k is byte (k + 85·c) mod 256, so every
            // channel takes every value.
            let texels = (0..256u32)
                .map(|k| [0, 85, 170, 255].map(|o| ((k + o) % 256) as u8))
                .collect();
            let t = Texture::from_rgba8(16, 16, texels, space);
            assert!(t.is_predecoded());
            for (level, l) in t.levels.iter().enumerate() {
                let d = t.decoded(level).unwrap();
                assert_eq!(d.len(), l.texels.len());
                for (k, v) in d.iter().enumerate() {
                    let want = t.texel_at(l, k);
                    assert_eq!(v.to_array().map(f32::to_bits), want.map(f32::to_bits));
                    // And the table is the colour space's formula.
                    let byte = l.texels[k];
                    let alpha = f32::from(byte[3]) / 255.0;
                    assert!((want[3] - alpha).abs() <= 1e-7);
                    for c in 0..3 {
                        let x = f32::from(byte[c]) / 255.0;
                        let lin = match space {
                            ColorSpace::Srgb => crate::texture::srgb_to_linear(x),
                            ColorSpace::Linear => x,
                        };
                        assert!((want[c] - lin).abs() <= 1e-7, "{space:?} {byte:?}");
                    }
                }
            }
        }
    }

    /// Textures keep their texels decoded up to [`MAX_PREDECODED`] texels over the chain,
    /// and not above.
    #[test]
    fn predecoding_stops_at_its_limit() {
        let t = Texture::from_rgba8(4, 2, vec![[1, 2, 3, 4]; 8], ColorSpace::Srgb);
        // 4×2, 2×1, 1×1: 11 texels.
        let total: usize = t.levels.iter().map(|l| l.texels.len()).sum();
        assert_eq!(total, 11);
        let at = |limit| Texture::with_levels(t.levels.clone(), t.space, limit).is_predecoded();
        assert!(at(11) && at(MAX_PREDECODED));
        assert!(!at(10) && !at(0));
        // A 2048 × 1024 chain is under the limit, a 2048² one over it.
        let chain = |w: usize, h: usize| {
            (0..=11)
                .map(|k| (w >> k).max(1) * (h >> k).max(1))
                .sum::<usize>()
        };
        assert!(chain(2048, 1024) <= MAX_PREDECODED && chain(2048, 2048) > MAX_PREDECODED);
    }
}
