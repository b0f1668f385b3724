//! Full-size GIF frames: a palette of at most 256 colours per frame, then LZW, both done per
//! frame so frames can be prepared in parallel.
//!
//! The palette: a frame with at most 256 distinct colours keeps them exactly; otherwise
//! NeuQuant (A. Dekker, "Kohonen neural networks for optimal colour quantization", Network:
//! Computation in Neural Systems 5, 1994; the `color_quant` crate) learns 256 colours from the
//! frame. Each pixel then takes the palette colour nearest to it in the L1 distance
//! `|Δr| + |Δg| + |Δb|`, or, with dithering, Floyd–Steinberg error diffusion: the error
//! `e = wanted − chosen` of a pixel is added to its neighbours as `7/16 e` (right),
//! `3/16 e` (below left), `5/16 e` (below), `1/16 e` (below right).

use std::collections::HashMap;

use color_quant::NeuQuant;

/// NeuQuant learns from one pixel in `f`: 10 is its author's speed/quality compromise for
/// large frames; small frames are learnt from every pixel.
fn sample_factor(pixels: usize) -> i32 {
    (pixels / 100_000).clamp(1, 10) as i32
}

/// A frame's palette (RGB triples) and its pixels as palette indices.
pub struct Indexed {
    pub palette: Vec<u8>,
    pub indices: Vec<u8>,
}

/// Nearest-colour lookups with a small direct-mapped cache (rendered frames repeat colours).
struct Nearest<'a> {
    palette: &'a [[u8; 3]],
    cache: Vec<(u32, u8)>,
}

impl<'a> Nearest<'a> {
    fn new(palette: &'a [[u8; 3]]) -> Self {
        Nearest {
            palette,
            cache: vec![(u32::MAX, 0); 1 << 14],
        }
    }

    fn index(&mut self, c: [u8; 3]) -> u8 {
        let key = u32::from(c[0]) << 16 | u32::from(c[1]) << 8 | u32::from(c[2]);
        let slot = (key.wrapping_mul(0x9E37_79B1) >> 18) as usize;
        if self.cache[slot].0 == key {
            return self.cache[slot].1;
        }
        let mut best = (u32::MAX, 0u8);
        for (i, p) in self.palette.iter().enumerate() {
            let d: u32 = (0..3).map(|k| u32::from(p[k].abs_diff(c[k]))).sum();
            if d < best.0 {
                best = (d, i as u8);
            }
        }
        self.cache[slot] = (key, best.1);
        best.1
    }
}

/// The frame's palette: its own colours when there are at most 256, else NeuQuant's.
fn palette(rgb: &[u8]) -> Vec<[u8; 3]> {
    let mut seen: HashMap<[u8; 3], ()> = HashMap::new();
    for px in rgb.chunks_exact(3) {
        seen.insert([px[0], px[1], px[2]], ());
        if seen.len() > 256 {
            break;
        }
    }
    if seen.len() <= 256 {
        let mut p: Vec<[u8; 3]> = seen.into_keys().collect();
        p.sort_unstable();
        return p;
    }
    let rgba: Vec<u8> = rgb
        .chunks_exact(3)
        .flat_map(|p| [p[0], p[1], p[2], 255])
        .collect();
    let nq = NeuQuant::new(sample_factor(rgb.len() / 3), 256, &rgba);
    nq.color_map_rgb()
        .chunks_exact(3)
        .map(|c| [c[0], c[1], c[2]])
        .collect()
}

/// Quantizes an RGB frame (`width × height × 3` bytes).
#[must_use]
pub fn quantize(rgb: &[u8], width: usize, dither: bool) -> Indexed {
    let pal = palette(rgb);
    let mut near = Nearest::new(&pal);
    let indices: Vec<u8> = if dither {
        floyd_steinberg(rgb, width, &mut near)
    } else {
        rgb.chunks_exact(3)
            .map(|p| near.index([p[0], p[1], p[2]]))
            .collect()
    };
    Indexed {
        palette: pal.concat(),
        indices,
    }
}

fn floyd_steinberg(rgb: &[u8], width: usize, near: &mut Nearest<'_>) -> Vec<u8> {
    let height = rgb.len() / 3 / width.max(1);
    let mut out = Vec::with_capacity(width * height);
    // Error carried into this row and the next, in 1/16 units, with one pixel of margin
    // on both sides.
    let mut cur = vec![[0i32; 3]; width + 2];
    let mut next = vec![[0i32; 3]; width + 2];
    for y in 0..height {
        for x in 0..width {
            let o = (y * width + x) * 3;
            let mut want = [0u8; 3];
            for c in 0..3 {
                let v = i32::from(rgb[o + c]) + (cur[x + 1][c] + 8).div_euclid(16);
                want[c] = v.clamp(0, 255) as u8;
            }
            let i = near.index(want);
            out.push(i);
            let got = near.palette[i as usize];
            for c in 0..3 {
                let e = i32::from(want[c]) - i32::from(got[c]);
                cur[x + 2][c] += 7 * e;
                next[x][c] += 3 * e;
                next[x + 1][c] += 5 * e;
                next[x + 2][c] += e;
            }
        }
        std::mem::swap(&mut cur, &mut next);
        next.iter_mut().for_each(|e| *e = [0; 3]);
    }
    out
}

/// A GIF frame ready for the encoder: quantized and LZW-compressed.
#[must_use]
pub fn prepare(rgb: &[u8], width: u32, height: u32, dither: bool) -> ::gif::Frame<'static> {
    let q = quantize(rgb, width as usize, dither);
    let mut f = ::gif::Frame::from_indexed_pixels(width as u16, height as u16, q.indices, None);
    f.palette = Some(q.palette);
    f.make_lzw_pre_encoded();
    f
}

#[cfg(test)]
mod tests {
    use super::*;

    fn l1(a: &[u8], b: &[u8]) -> u32 {
        a.iter()
            .zip(b)
            .map(|(x, y)| u32::from(x.abs_diff(*y)))
            .sum()
    }

    #[test]
    fn few_colours_are_kept_exactly() {
        let rgb: Vec<u8> = (0..200u32)
            .flat_map(|i| [(i % 7 * 30) as u8, (i % 5 * 50) as u8, 9])
            .collect();
        let q = quantize(&rgb, 20, false);
        let back: Vec<u8> = q
            .indices
            .iter()
            .flat_map(|&i| q.palette[i as usize * 3..i as usize * 3 + 3].to_vec())
            .collect();
        assert_eq!(back, rgb);
        assert_eq!(q.palette.len(), 35 * 3);
    }

    #[test]
    fn many_colours_map_to_their_nearest_palette_entry() {
        // A smooth 64×64 gradient: 4096 colours.
        let rgb: Vec<u8> = (0..64u32 * 64)
            .flat_map(|i| [(i % 64 * 4) as u8, (i / 64 * 4) as u8, 128])
            .collect();
        let q = quantize(&rgb, 64, false);
        assert_eq!(q.palette.len(), 256 * 3);
        let mut total = 0;
        for (px, &i) in rgb.chunks_exact(3).zip(&q.indices) {
            let chosen = &q.palette[i as usize * 3..i as usize * 3 + 3];
            let best = q.palette.chunks_exact(3).map(|p| l1(p, px)).min().unwrap();
            assert_eq!(l1(chosen, px), best);
            total += best;
        }
        // 256 colours for a 64×64 grid of 4-level steps: a few levels off on average.
        assert!(total as f64 / 4096.0 < 12.0, "{}", total as f64 / 4096.0);
    }

    #[test]
    fn dithering_keeps_the_mean_colour() {
        // A flat colour between two palette entries, on a frame with > 256 colours elsewhere:
        // dithered, the left half's mean is close to the wanted colour.
        let (w, h) = (64usize, 64usize);
        let rgb: Vec<u8> = (0..w * h)
            .flat_map(|i| {
                let (x, y) = (i % w, i / w);
                if x < 32 {
                    [101, 101, 101]
                } else {
                    [(x * 4) as u8, (y * 4) as u8, ((x + y) * 2) as u8]
                }
            })
            .collect();
        let q = quantize(&rgb, w, true);
        let mut sum = [0u64; 3];
        let mut n = 0;
        for (i, &ix) in q.indices.iter().enumerate() {
            if i % w < 32 && i / w > 4 {
                for (c, s) in sum.iter_mut().enumerate() {
                    *s += u64::from(q.palette[ix as usize * 3 + c]);
                }
                n += 1;
            }
        }
        for s in sum {
            assert!((s as f64 / n as f64 - 101.0).abs() < 1.5, "{sum:?} / {n}");
        }
    }
}
