//! Every limit flipbook refuses up front, defined once.
//!
//! The scene loader, the rasterizer, the job runner, the CLI and the diff all read these, so a
//! size that passes `flipbook check` also renders, and no layer allocates what another layer
//! would have refused. This module depends on nothing in the crate.

/// The largest image side flipbook makes or reads, in pixels (scene `width`/`height`,
/// `--size`, plot sizes). With the rasterizer's guard band, snapped coordinates stay under
/// 2¹⁷ px, so its edge functions fit an `i64`.
pub const MAX_SIDE: u32 = 16384;

/// The most pixels a rendered frame may have: 2²⁶ = 64 Mi (for example 8192 × 8192).
pub const MAX_PIXELS: u64 = 1 << 26;

/// The most pixels a texture image may have (as a frame: 2²⁶ = 64 Mi); each side is also at
/// most [`MAX_SIDE`]. Larger images are refused from their header, before decoding.
pub const MAX_TEXTURE_PIXELS: u64 = 1 << 26;

/// The largest scene `fps`.
pub const MAX_FPS: f64 = 10_000.0;

/// The most frames a scene may have, and the most one job renders (a limit against typos
/// such as `fps = 24000000`).
pub const MAX_FRAMES: u64 = 10_000_000;

/// The most samples a pixel (the scene's `antialias`).
pub const MAX_SAMPLES: usize = 16;

/// The largest `segments` or `rings` of a built-in mesh.
pub const MAX_TESSELLATION: u32 = 1024;

/// The largest coordinate of a position or direction in a scene (poses are printed and
/// rendered in `f32`).
pub const MAX_COORDINATE: f64 = 1e12;

/// The largest key time, `start` or `end`, in seconds, in size.
pub const MAX_TIME: f64 = 1e9;

/// The largest image flipbook decodes for a comparison: 2²⁸ pixels (16384 × 16384). Larger
/// headers are refused before any pixel memory is allocated.
pub const MAX_DIFF_PIXELS: u64 = 1 << 28;

const _: () = assert!(MAX_PIXELS <= MAX_SIDE as u64 * MAX_SIDE as u64);
const _: () = assert!(MAX_DIFF_PIXELS == MAX_SIDE as u64 * MAX_SIDE as u64);

/// The most frames one `flipbook check --frames` item may name.
pub const MAX_CHECK_FRAMES: u64 = 100_000;

/// The largest file, glTF buffer, image or `data:` URI read: 2³⁰ bytes (1 GiB), refused
/// before anything is allocated.
pub const MAX_BYTES: u64 = 1 << 30;

/// The largest frame rate `flipbook encode` writes into a video or an animated image.
pub const MAX_ENCODE_FPS: f64 = 1000.0;

/// The most samples a plotted patch's iso-curve may have (`samples`).
pub const MAX_PATCH_SAMPLES: i64 = 4096;

/// `n` in binary units when it is a whole number of them (`1 Gi`, `64 Mi`, `16 Ki`), else
/// `n` itself: how limit messages show [`MAX_BYTES`] and [`MAX_PIXELS`].
#[must_use]
pub fn binary_units(n: u64) -> String {
    for (shift, unit) in [(30, "Gi"), (20, "Mi"), (10, "Ki")] {
        if n >= 1 << shift && n.is_multiple_of(1 << shift) {
            return format!("{} {unit}", n >> shift);
        }
    }
    n.to_string()
}

/// Why an image size is refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SizeError {
    /// Not `WIDTHxHEIGHT`.
    #[error("`{text}` is not a size: use WIDTHxHEIGHT, e.g. 640x360")]
    Syntax {
        /// The text given.
        text: String,
    },
    /// A side is 0 or above [`MAX_SIDE`].
    #[error("image size {width}×{height}: each side must be 1 to {MAX_SIDE} pixels")]
    Side {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
    },
    /// More than [`MAX_PIXELS`] pixels.
    #[error(
        "image size {width}×{height}: more than {MAX_PIXELS} pixels ({}) a frame",
        binary_units(MAX_PIXELS)
    )]
    Pixels {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
    },
}

/// Refuses frame sizes that cannot be rendered or would not fit in memory: each side 1 to
/// [`MAX_SIDE`], at most [`MAX_PIXELS`] pixels.
pub fn check_size(width: u32, height: u32) -> Result<(), SizeError> {
    if width == 0 || height == 0 || width > MAX_SIDE || height > MAX_SIDE {
        return Err(SizeError::Side { width, height });
    }
    if u64::from(width) * u64::from(height) > MAX_PIXELS {
        return Err(SizeError::Pixels { width, height });
    }
    Ok(())
}

/// `WIDTHxHEIGHT` (also `X` or `×`), e.g. `640x360`, checked by [`check_size`].
pub fn parse_size(s: &str) -> Result<(u32, u32), SizeError> {
    let bad = || SizeError::Syntax {
        text: s.to_string(),
    };
    let (w, h) = s.split_once(['x', 'X', '×']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    check_size(w, h)?;
    Ok((w, h))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_and_are_checked_against_the_limits() {
        assert_eq!(parse_size("640x360"), Ok((640, 360)));
        assert_eq!(parse_size(" 16 × 9 "), Ok((16, 9)));
        assert_eq!(parse_size("8X2"), Ok((8, 2)));
        assert!(matches!(parse_size("640"), Err(SizeError::Syntax { .. })));
        assert!(matches!(parse_size("ax2"), Err(SizeError::Syntax { .. })));
        assert!(matches!(parse_size("0x10"), Err(SizeError::Side { .. })));
        let over = MAX_SIDE + 1;
        assert!(matches!(
            parse_size(&format!("{over}x1")),
            Err(SizeError::Side { .. })
        ));
        // Both sides allowed, the product not.
        assert!(matches!(
            check_size(MAX_SIDE, MAX_SIDE),
            Err(SizeError::Pixels { .. })
        ));
        assert_eq!(check_size(8192, 8192), Ok(()));
    }

    #[test]
    fn binary_units_name_whole_multiples_only() {
        assert_eq!(binary_units(MAX_BYTES), "1 Gi");
        assert_eq!(binary_units(MAX_PIXELS), "64 Mi");
        assert_eq!(binary_units(3 << 10), "3 Ki");
        assert_eq!(binary_units(1025), "1025");
        assert_eq!(binary_units(0), "0");
    }
}
