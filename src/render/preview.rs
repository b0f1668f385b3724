//! The job's by-products: an animated preview GIF and a contact sheet of thumbnails.

use std::path::Path;

use crate::output::{write_atomic, Image, PixelFormat};

/// Longest side of a preview GIF frame and most frames in it.
pub(super) const PREVIEW_SIDE: u32 = 320;
pub(super) const PREVIEW_MAX_FRAMES: u64 = 120;
/// Thumbnail width on a contact sheet (frames narrower than this keep their width), most
/// frames on it, columns.
pub(super) const SHEET_WIDTH: u32 = 240;
pub(super) const SHEET_MAX_FRAMES: u64 = 48;
const SHEET_COLUMNS: u64 = 6;

/// Which of the job's frame positions `j` (0-based) are sampled: at most `max`, evenly spaced.
#[must_use]
pub(super) fn picks(count: u64, max: u64) -> Vec<u64> {
    if count <= max {
        return (0..count).collect();
    }
    (0..max).map(|i| i * (count - 1) / (max - 1)).collect()
}

/// A preview frame: `img` shrunk by the whole factor `f = ⌈max(w, h) / side⌉` to
/// `⌊w/f⌋ × ⌊h/f⌋`, so its longer side is at most `side`.
#[must_use]
pub(super) fn preview_frame(img: &Image, side: u32) -> Image {
    let f = (img.width.max(img.height)).div_ceil(side).max(1);
    downscale(img, (img.width / f).max(1), (img.height / f).max(1))
}

/// A contact-sheet thumbnail: `width` pixels wide (or the frame's own width if narrower),
/// height `round(h · width / w)`.
#[must_use]
pub(super) fn thumbnail(img: &Image, width: u32) -> Image {
    let tw = width.min(img.width).max(1);
    let th = ((u64::from(img.height) * u64::from(tw) + u64::from(img.width) / 2)
        / u64::from(img.width))
    .max(1) as u32;
    downscale(img, tw, th)
}

/// Box filter of `img` (RGB8) down to `w × h` (each at most the source's): output pixel
/// `(x, y)` is the rounded mean of source columns `⌊x·W/w⌋ ≤ sx < ⌊(x+1)·W/w⌋` and rows
/// likewise.
#[must_use]
fn downscale(img: &Image, w: u32, h: u32) -> Image {
    let span = |i: u32, out: u32, src: u32| {
        let a = (u64::from(i) * u64::from(src) / u64::from(out)) as u32;
        let b = (u64::from(i + 1) * u64::from(src) / u64::from(out)) as u32;
        a..b.max(a + 1).min(src)
    };
    let mut px = vec![0u8; (w * h * 3) as usize];
    for y in 0..h {
        for x in 0..w {
            let mut sum = [0u32; 3];
            let mut n = 0;
            for sy in span(y, h, img.height) {
                for sx in span(x, w, img.width) {
                    let o = ((sy * img.width + sx) * 3) as usize;
                    for (c, v) in sum.iter_mut().zip(&img.pixels[o..o + 3]) {
                        *c += u32::from(*v);
                    }
                    n += 1;
                }
            }
            let o = ((y * w + x) * 3) as usize;
            for c in 0..3 {
                px[o + c] = ((sum[c] + n / 2) / n) as u8;
            }
        }
    }
    Image {
        width: w,
        height: h,
        format: PixelFormat::Rgb8,
        pixels: px,
    }
}

/// An animated, looping GIF; each frame shows for `step / fps` seconds.
pub(super) fn write_gif(
    path: &Path,
    frames: &[&Image],
    fps: f64,
    step: u64,
) -> std::io::Result<()> {
    let delay_ms = ((step as f64 * 1000.0 / fps).round() as u32).max(20);
    let side = |v: u32| u16::try_from(v).map_err(|_| std::io::Error::other("thumbnail size"));
    let (w0, h0) = frames.first().map_or((1, 1), |f| (f.width, f.height));
    write_atomic(path, |w| {
        let mut enc =
            gif::Encoder::new(w, side(w0)?, side(h0)?, &[]).map_err(std::io::Error::other)?;
        enc.set_repeat(gif::Repeat::Infinite)
            .map_err(std::io::Error::other)?;
        for f in frames {
            if f.pixels.len() != f.width as usize * f.height as usize * 3 {
                return Err(std::io::Error::other("thumbnail size"));
            }
            let mut rgba: Vec<u8> = f
                .pixels
                .chunks_exact(3)
                .flat_map(|p| [p[0], p[1], p[2], 255])
                .collect();
            // NeuQuant at speed 10 to a 256-colour palette per frame; the delay is in
            // hundredths of a second.
            let mut frame =
                gif::Frame::from_rgba_speed(side(f.width)?, side(f.height)?, &mut rgba, 10);
            frame.delay = u16::try_from(delay_ms / 10).unwrap_or(u16::MAX);
            frame.dispose = gif::DisposalMethod::Background;
            enc.write_frame(&frame).map_err(std::io::Error::other)?;
        }
        enc.into_inner().map(|_| ()).map_err(std::io::Error::other)
    })
}

/// Thumbnails (all the size of the first) in a grid of up to six columns, 4 px apart, on a dark background.
#[must_use]
pub(super) fn contact_sheet(frames: &[&Image]) -> Image {
    let gap = 4u32;
    let (tw, th) = frames.first().map_or((1, 1), |f| (f.width, f.height));
    let n = frames.len().max(1) as u64;
    let cols = n.min(SHEET_COLUMNS) as u32;
    let rows = n.div_ceil(SHEET_COLUMNS) as u32;
    let (w, h) = (cols * (tw + gap) + gap, rows * (th + gap) + gap);
    let mut px = vec![24u8; (w * h * 3) as usize];
    for (i, f) in frames.iter().enumerate() {
        let (cx, cy) = (i as u32 % cols, i as u32 / cols);
        let (x0, y0) = (gap + cx * (tw + gap), gap + cy * (th + gap));
        for y in 0..f.height.min(th) {
            let src = (y * f.width * 3) as usize;
            let dst = (((y0 + y) * w + x0) * 3) as usize;
            let len = (f.width.min(tw) * 3) as usize;
            px[dst..dst + len].copy_from_slice(&f.pixels[src..src + len]);
        }
    }
    Image {
        width: w,
        height: h,
        format: PixelFormat::Rgb8,
        pixels: px,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn picks_are_evenly_spaced_and_include_both_ends() {
        assert_eq!(picks(5, 10), vec![0, 1, 2, 3, 4]);
        let p = picks(1000, 5);
        assert_eq!(p, vec![0, 249, 499, 749, 999]);
    }

    #[test]
    fn downscale_averages_boxes() {
        let img = Image {
            width: 4,
            height: 2,
            format: PixelFormat::Rgb8,
            pixels: [[0u8, 0, 0], [255, 255, 255], [10, 20, 30], [10, 20, 30]]
                .repeat(2)
                .concat(),
        };
        let d = preview_frame(&img, 2);
        assert_eq!((d.width, d.height), (2, 1));
        assert_eq!(d.pixels, vec![128, 128, 128, 10, 20, 30]);
    }

    #[test]
    fn thumbnails_are_the_promised_width_and_keep_the_aspect() {
        // A 640×360 frame whose column x has grey level x mod 256: 240 px wide, 135 high,
        // and each thumbnail pixel is the mean of the 2 or 3 columns it covers.
        let (w, h) = (640u32, 360u32);
        let pixels = (0..h)
            .flat_map(|_| (0..w).flat_map(|x| [(x % 256) as u8; 3]))
            .collect();
        let img = Image {
            width: w,
            height: h,
            format: PixelFormat::Rgb8,
            pixels,
        };
        let t = thumbnail(&img, SHEET_WIDTH);
        assert_eq!((t.width, t.height), (240, 135));
        for x in 0..240u32 {
            let (a, b) = (x * w / 240, (x + 1) * w / 240);
            let n = b - a;
            let mean = ((a..b).map(|c| c % 256).sum::<u32>() + n / 2) / n;
            assert_eq!(u32::from(t.pixels[(x * 3) as usize]), mean, "column {x}");
        }
        // Narrower frames are not enlarged.
        let small = thumbnail(&preview_frame(&img, 64), SHEET_WIDTH);
        assert_eq!((small.width, small.height), (64, 36));
    }
}
