//! Animated PNG through the `png` crate's APNG writer: lossless RGB frames, each with its
//! own delay (`delay_num / delay_den` seconds, both 16-bit).

use std::fs::File;
use std::io::BufWriter;

use super::timing::rational;

/// The delay of a frame that lasts `slots` frames of a `fps` clock, as `(num, den)` seconds:
/// exact when `fps = p/q` with `p ≤ 65535` and `slots·q ≤ 65535`, else in milliseconds.
#[must_use]
pub fn delay(slots: u64, fps: f64) -> (u16, u16) {
    let (p, q) = rational(fps, 65535);
    let exact = (p as f64 / q as f64 - fps).abs() <= 1e-9 * fps;
    if exact && p <= 65535 && slots * q <= 65535 {
        return ((slots * q) as u16, p as u16);
    }
    let ms = (slots as f64 * 1000.0 / fps).round().clamp(1.0, 65535.0);
    (ms as u16, 1000)
}

/// Starts an APNG of `frames` frames of `width × height` RGB.
pub fn start(
    w: BufWriter<File>,
    width: u32,
    height: u32,
    frames: u32,
    looping: bool,
) -> Result<png::Writer<BufWriter<File>>, png::EncodingError> {
    let mut enc = png::Encoder::new(w, width, height);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::Fast);
    enc.set_filter(png::Filter::Adaptive);
    enc.set_animated(frames.max(1), if looping { 0 } else { 1 })?;
    enc.write_header()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn delays_are_exact_for_rational_rates() {
        assert_eq!(delay(1, 24.0), (1, 24));
        assert_eq!(delay(3, 24.0), (3, 24));
        assert_eq!(delay(1, 24000.0 / 1001.0), (1001, 24000));
        // 100000 fps does not fit 16 bits: milliseconds, at least one.
        assert_eq!(delay(1, 100_000.0), (1, 1000));
        assert_eq!(delay(1, 0.5), (2, 1));
    }
}
