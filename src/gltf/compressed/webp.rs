//! `EXT_texture_webp` images: WebP (lossy VP8, lossless VP8L, with or without alpha; the first
//! frame of an animation) decoded to RGBA8 by the `image-webp` crate, the `image` crate's own
//! pure-Rust WebP decoder. The size is read from the header and checked against the texture
//! limits before any pixel is decoded.

use std::io::Cursor;

use crate::texture::check_texture_size;

/// True when `bytes` start like a WebP file (`RIFF` … `WEBP`).
#[must_use]
pub fn is_webp(bytes: &[u8]) -> bool {
    bytes.len() >= 12 && &bytes[..4] == b"RIFF" && &bytes[8..12] == b"WEBP"
}

/// Why a WebP image cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum WebpError {
    /// The decoder refused the bytes.
    #[error("the WebP image cannot be decoded: {0}")]
    Decode(#[from] image_webp::DecodingError),
    /// The header's size is beyond the texture limits.
    #[error(transparent)]
    Size(#[from] crate::texture::TextureError),
}

/// Width, height and the texels (rows top to bottom) of a WebP image.
pub fn decode(bytes: &[u8]) -> Result<(u32, u32, Vec<[u8; 4]>), WebpError> {
    let mut d = image_webp::WebPDecoder::new(Cursor::new(bytes))?;
    let (w, h) = d.dimensions();
    check_texture_size(w, h)?;
    let alpha = d.has_alpha();
    let size = d
        .output_buffer_size()
        .ok_or(image_webp::DecodingError::ImageTooLarge)?;
    let mut buf = vec![0u8; size];
    d.read_image(&mut buf)?;
    let texels = if alpha {
        buf.chunks_exact(4)
            .map(|c| [c[0], c[1], c[2], c[3]])
            .collect()
    } else {
        buf.chunks_exact(3)
            .map(|c| [c[0], c[1], c[2], 255])
            .collect()
    };
    Ok((w, h, texels))
}
