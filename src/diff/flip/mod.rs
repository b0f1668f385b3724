//! LDR-FLIP (P. Andersson, J. Nilsson, T. Akenine-Möller, M. Oskarsson, K. Åström and
//! M. D. Fairchild, "FLIP: A Difference Evaluator for Alternating Images", HPG 2020): a
//! per-pixel error in `[0, 1]` for what a person flipping between the two images notices,
//! at a viewing distance given in pixels per degree.
//!
//! For each pixel of the reference `R` and test `T` (8-bit sRGB / 255):
//!
//! 1. **Colour.** Both go to YCxCz, each channel is filtered by its contrast-sensitivity
//!    filter ([`kernel`]), the result goes back to linear RGB, is clamped to `[0, 1]`, goes
//!    to CIELab and is Hunt-adjusted. `ΔE = HyAB(R̃, T̃)^qc` (`qc = 0.7`), remapped to
//!    `[0, 1]` with `cmax = HyAB(green, blue)^qc`, `pc = 0.4`, `pt = 0.95`:
//!    `ΔEc = (pt/(pc·cmax))·ΔE` below `pc·cmax`, else
//!    `pt + (ΔE − pc·cmax)/(cmax − pc·cmax)·(1 − pt)`.
//! 2. **Features.** On the achromatic `y = (Y + 16)/116`, edge magnitudes
//!    `|∇y| = ‖(y∗Eₓ, y∗E_y)‖` and point magnitudes `‖(y∗Pₓ, y∗P_y)‖`;
//!    `ΔEf = (max(| |∇R| − |∇T| |, | |P R| − |P T| |)/√2)^qf` (`qf = 0.5`).
//! 3. **FLIP** `= ΔEc^(1 − ΔEf)`.
//!
//! Filters clamp at the borders (the edge pixel repeats). Alpha is ignored.
//!
//! # Cost
//!
//! A pixel's error depends only on the two images within the filters' reach (10 pixels at
//! 67 ppd); where both agree there, the error is exactly 0. The image is cut into
//! [`TILE`]² tiles; only tiles with a differing pixel within reach are filtered (a
//! summed-area table of the differing pixels answers that in O(1) per tile), the others stay
//! 0. Tiles run in parallel and each pixel is computed the same way whatever the split, so
//! the map does not depend on the thread count.

mod color;
mod job;
mod kernel;
mod magma;
mod stats;

use rayon::prelude::*;

pub use job::{run_flip, FlipJob, FlipLimits, FlipPair};
pub use kernel::MAX_PPD;
pub use magma::MAGMA;
pub use stats::FlipStats;

use super::compare::SizeMismatch;
use crate::{Image, PixelFormat};
use color::{hunt, hyab, linear_table, linear_to_lab, linear_to_ycxcz, ycxcz_to_linear};
use kernel::Kernels;

/// FLIP's default viewing condition: a 0.7 m wide 3840-pixel monitor seen from 0.7 m,
/// `0.7·(3840/0.7)·π/180` pixels per degree.
pub const DEFAULT_PPD: f64 = 67.020_645_14;

/// Tile side in pixels.
pub const TILE: usize = 64;

const QC: f32 = 0.7;
const QF: f32 = 0.5;
const PC: f32 = 0.4;
const PT: f32 = 0.95;

/// The per-pixel FLIP errors of an image pair, row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct FlipMap {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width × height` errors in `[0, 1]`, row-major.
    pub errors: Vec<f32>,
}

impl FlipMap {
    /// The error map in the magma colour map: pixel colour `MAGMA[⌊255·e + 0.5⌋]`.
    #[must_use]
    pub fn magma(&self) -> Image {
        let pixels = self
            .errors
            .iter()
            .flat_map(|&e| MAGMA[((255.0 * e.clamp(0.0, 1.0) + 0.5) as usize).min(255)])
            .collect();
        Image {
            width: self.width,
            height: self.height,
            format: PixelFormat::Rgb8,
            pixels,
        }
    }

    /// Mean, weighted median, percentiles and maximum.
    #[must_use]
    pub fn stats(&self) -> FlipStats {
        FlipStats::of(&self.errors)
    }
}

/// LDR-FLIP of `test` against `reference` at `ppd` pixels per degree
/// (`0 < ppd ≤ MAX_PPD`, checked by the caller; [`DEFAULT_PPD`] is FLIP's default).
pub fn flip_ldr(reference: &Image, test: &Image, ppd: f64) -> Result<FlipMap, SizeMismatch> {
    flip_tiles(reference, test, ppd, true)
}

/// [`flip_ldr`]; with `skip_clean` false every tile is filtered (the tests compare both).
fn flip_tiles(
    reference: &Image,
    test: &Image,
    ppd: f64,
    skip_clean: bool,
) -> Result<FlipMap, SizeMismatch> {
    if (reference.width, reference.height) != (test.width, test.height) {
        return Err(SizeMismatch {
            expected: (reference.width, reference.height),
            actual: (test.width, test.height),
        });
    }
    let (w, h) = (reference.width as usize, reference.height as usize);
    let mut errors = vec![0.0f32; w * h];
    if w == 0 || h == 0 {
        return Ok(FlipMap {
            width: reference.width,
            height: reference.height,
            errors,
        });
    }
    let k = Kernels::new(ppd);
    let (ra, rb) = (rgb_view(reference), rgb_view(test));
    let sat = differing_table(&ra, &rb, w, h);
    let reach = k.reach();
    let lut = linear_table();
    let cmax = hyab(
        hunt(linear_to_lab([0.0, 1.0, 0.0])),
        hunt(linear_to_lab([0.0, 0.0, 1.0])),
    )
    .powf(QC);
    let ctx = Ctx {
        a: &ra,
        b: &rb,
        w,
        h,
        k: &k,
        lut: &lut,
        cmax,
    };
    errors
        .par_chunks_mut(w * TILE)
        .enumerate()
        .for_each(|(band, rows)| {
            let y0 = band * TILE;
            let th = rows.len() / w;
            for x0 in (0..w).step_by(TILE) {
                let tw = TILE.min(w - x0);
                let dirty = sat.any(
                    x0.saturating_sub(reach),
                    y0.saturating_sub(reach),
                    (x0 + tw + reach).min(w),
                    (y0 + th + reach).min(h),
                );
                if dirty || !skip_clean {
                    ctx.tile(x0, y0, tw, th, rows);
                }
            }
        });
    Ok(FlipMap {
        width: reference.width,
        height: reference.height,
        errors,
    })
}

/// The RGB bytes (alpha dropped).
fn rgb_view(img: &Image) -> std::borrow::Cow<'_, [u8]> {
    match img.format {
        PixelFormat::Rgb8 => std::borrow::Cow::Borrowed(&img.pixels),
        PixelFormat::Rgba8 => std::borrow::Cow::Owned(
            img.pixels
                .chunks_exact(4)
                .flat_map(|p| [p[0], p[1], p[2]])
                .collect(),
        ),
    }
}

/// Summed-area table of "this pixel differs".
struct Sat {
    w1: usize,
    t: Vec<u32>,
}

impl Sat {
    /// Whether any pixel of `[x0, x1) × [y0, y1)` differs.
    fn any(&self, x0: usize, y0: usize, x1: usize, y1: usize) -> bool {
        let at = |x: usize, y: usize| self.t[y * self.w1 + x];
        at(x1, y1) + at(x0, y0) != at(x0, y1) + at(x1, y0)
    }
}

fn differing_table(a: &[u8], b: &[u8], w: usize, h: usize) -> Sat {
    let w1 = w + 1;
    let mut t = vec![0u32; w1 * (h + 1)];
    for y in 0..h {
        let (ra, rb) = (
            &a[y * w * 3..(y + 1) * w * 3],
            &b[y * w * 3..(y + 1) * w * 3],
        );
        let mut run = 0u32;
        for x in 0..w {
            run += u32::from(ra[x * 3..x * 3 + 3] != rb[x * 3..x * 3 + 3]);
            t[(y + 1) * w1 + x + 1] = t[y * w1 + x + 1] + run;
        }
    }
    Sat { w1, t }
}

struct Ctx<'a> {
    a: &'a [u8],
    b: &'a [u8],
    w: usize,
    h: usize,
    k: &'a Kernels,
    lut: &'a [f32; 256],
    cmax: f32,
}

/// One image's filtered planes over a tile.
struct Filtered {
    /// Filtered Y, Cx, Cz (tile-sized).
    ycc: [Vec<f32>; 3],
    /// Edge and point magnitudes.
    edge: Vec<f32>,
    point: Vec<f32>,
}

/// `out[i] = Σₖ k[k]·src[i + k]`, i < out.len() (vectorises over `i`).
#[inline]
fn conv_row(src: &[f32], k: &[f32], out: &mut [f32]) {
    out.fill(0.0);
    for (j, &kj) in k.iter().enumerate() {
        for (o, &s) in out.iter_mut().zip(&src[j..]) {
            *o += kj * s;
        }
    }
}

/// Vertical pass: `out[y][x] = Σₖ k[k]·src[y + k][x]` over `rows` output rows of width `tw`.
#[inline]
fn conv_cols(src: &[f32], tw: usize, k: &[f32], rows: usize, out: &mut [f32]) {
    out.fill(0.0);
    for y in 0..rows {
        let o = &mut out[y * tw..(y + 1) * tw];
        for (j, &kj) in k.iter().enumerate() {
            let s = &src[(y + j) * tw..(y + j + 1) * tw];
            for (o, &s) in o.iter_mut().zip(s) {
                *o += kj * s;
            }
        }
    }
}

impl Ctx<'_> {
    /// Computes the errors of the tile at `(x0, y0)` into `rows` (the band's rows).
    fn tile(&self, x0: usize, y0: usize, tw: usize, th: usize, rows: &mut [f32]) {
        let fa = self.filter(self.a, x0, y0, tw, th);
        let fb = self.filter(self.b, x0, y0, tw, th);
        let pccmax = PC * self.cmax;
        for ty in 0..th {
            for tx in 0..tw {
                let i = ty * tw + tx;
                let lab = |f: &Filtered| {
                    let rgb = ycxcz_to_linear([f.ycc[0][i], f.ycc[1][i], f.ycc[2][i]]);
                    hunt(linear_to_lab(rgb.map(|c| c.clamp(0.0, 1.0))))
                };
                let de = hyab(lab(&fa), lab(&fb)).powf(QC);
                let dec = if de < pccmax {
                    (PT / pccmax) * de
                } else {
                    PT + ((de - pccmax) / (self.cmax - pccmax)) * (1.0 - PT)
                };
                let de_edge = (fa.edge[i] - fb.edge[i]).abs();
                let de_point = (fa.point[i] - fb.point[i]).abs();
                // ≤ 1 in exact arithmetic (each magnitude is at most √2); the clamp keeps a
                // rounding excess from turning 0^(1 − ΔEf) into infinity.
                let def = (std::f32::consts::FRAC_1_SQRT_2 * de_edge.max(de_point))
                    .powf(QF)
                    .min(1.0);
                rows[ty * self.w + x0 + tx] = dec.powf(1.0 - def);
            }
        }
    }

    /// Filters one image over the tile (reading `reach` pixels around it, clamped).
    fn filter(&self, img: &[u8], x0: usize, y0: usize, tw: usize, th: usize) -> Filtered {
        let k = self.k;
        let r = k.reach();
        let (rw, rh) = (tw + 2 * r, th + 2 * r);
        // The region around the tile, clamped at the image border, in YCxCz and y.
        let mut planes = [
            vec![0f32; rw * rh],
            vec![0f32; rw * rh],
            vec![0f32; rw * rh],
            vec![0f32; rw * rh],
        ];
        for j in 0..rh {
            let sy = (y0 + j).saturating_sub(r).min(self.h - 1);
            for i in 0..rw {
                let sx = (x0 + i).saturating_sub(r).min(self.w - 1);
                let p = &img[(sy * self.w + sx) * 3..(sy * self.w + sx) * 3 + 3];
                let c = linear_to_ycxcz([
                    self.lut[p[0] as usize],
                    self.lut[p[1] as usize],
                    self.lut[p[2] as usize],
                ]);
                let o = j * rw + i;
                planes[0][o] = c[0];
                planes[1][o] = c[1];
                planes[2][o] = c[2];
                planes[3][o] = (c[0] + 16.0) / 116.0;
            }
        }
        // Horizontal passes over every region row, tile columns only; then vertical.
        let horizontal = |plane: &[f32], kern: &[f32], rad: usize| -> Vec<f32> {
            let mut out = vec![0f32; tw * rh];
            for j in 0..rh {
                let src = &plane[j * rw + r - rad..(j + 1) * rw];
                conv_row(src, kern, &mut out[j * tw..(j + 1) * tw]);
            }
            out
        };
        let vertical = |hp: &[f32], kern: &[f32], rad: usize| -> Vec<f32> {
            let mut out = vec![0f32; tw * th];
            conv_cols(&hp[(r - rad) * tw..], tw, kern, th, &mut out);
            out
        };
        let rc = k.rc;
        let y = vertical(&horizontal(&planes[0], &k.y, rc), &k.y, rc);
        let cx = vertical(&horizontal(&planes[1], &k.cx, rc), &k.cx, rc);
        let z1 = vertical(&horizontal(&planes[2], &k.cz1, rc), &k.cz1, rc);
        let z2 = vertical(&horizontal(&planes[2], &k.cz2, rc), &k.cz2, rc);
        let cz: Vec<f32> = z1
            .iter()
            .zip(&z2)
            .map(|(a, b)| k.wz[0] * a + k.wz[1] * b)
            .collect();
        let rf = k.rf;
        let hg = horizontal(&planes[3], &k.gauss, rf);
        let he = horizontal(&planes[3], &k.edge, rf);
        let hp = horizontal(&planes[3], &k.point, rf);
        let ex = vertical(&he, &k.gauss, rf);
        let ey = vertical(&hg, &k.edge, rf);
        let px = vertical(&hp, &k.gauss, rf);
        let py = vertical(&hg, &k.point, rf);
        let hyp = |a: &[f32], b: &[f32]| -> Vec<f32> {
            a.iter()
                .zip(b)
                .map(|(a, b)| (a * a + b * b).sqrt())
                .collect()
        };
        Filtered {
            ycc: [y, cx, cz],
            edge: hyp(&ex, &ey),
            point: hyp(&px, &py),
        }
    }
}

#[cfg(test)]
mod tests;
