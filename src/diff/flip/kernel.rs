//! FLIP's filters, all separable, sampled at pixel spacing `Δ = 1/ppd` degrees.
//!
//! **Colour (contrast sensitivity).** Each opponent channel is filtered by the spatial
//! form of its CSF, a sum of Gaussians
//! `S(x, y) = Σᵢ aᵢ·√(π/bᵢ)·exp(−π²·(x² + y²)·Δ²/bᵢ)` over `x, y ∈ [−r, r]`, normalised to
//! sum 1 in 2D, with (a₁, b₁, a₂, b₂) = (1, 0.0047, 0, 0) for Y, (1, 0.0053, 0, 0) for Cx and
//! (34.1, 0.04, 13.5, 0.025) for Cz. The radius is `r = ⌈3·√(b_max/(2π²))·ppd⌉` with
//! `b_max = 0.04` (10 pixels at 67 ppd). Each Gaussian term is a product of two 1D
//! Gaussians, so the Cz filter is applied as two separable filters, weighted.
//!
//! **Features.** With `σ = ½·0.082°·ppd` pixels and `g(x) = exp(−x²/(2σ²))` on
//! `x ∈ [−⌈3σ⌉, ⌈3σ⌉]`: the edge detector is `−x·g(x)·g(y)`, the point detector
//! `(x²/σ² − 1)·g(x)·g(y)` (and the same with x and y swapped), each normalised so its
//! positive weights sum to 1 and its negative ones to −1. In 1D that is `g` normalised to
//! sum 1 across, and the derivative factor normalised per sign along.

use std::f64::consts::PI;

/// The 1D factors of every filter.
#[derive(Debug, Clone)]
pub struct Kernels {
    /// Colour radius `r`.
    pub rc: usize,
    /// Normalised 1D Gaussians (sum 1) of the Y and Cx filters and of the two Cz terms.
    pub y: Vec<f32>,
    pub cx: Vec<f32>,
    pub cz1: Vec<f32>,
    pub cz2: Vec<f32>,
    /// The weights of the two Cz terms in the 2D-normalised filter (they sum to 1).
    pub wz: [f32; 2],
    /// Feature radius `⌈3σ⌉`.
    pub rf: usize,
    /// `g` normalised to sum 1; `−x·g` and `(x²/σ² − 1)·g` normalised per sign.
    pub gauss: Vec<f32>,
    pub edge: Vec<f32>,
    pub point: Vec<f32>,
}

/// The largest pixels-per-degree accepted: the filters grow with it (a radius of 10 pixels
/// at 67 ppd, 150 at 1000).
pub const MAX_PPD: f64 = 1000.0;

/// `[−r, r]` samples of `f`, as f64.
fn sample(r: usize, f: impl Fn(f64) -> f64) -> Vec<f64> {
    (-(r as i64)..=r as i64).map(|x| f(x as f64)).collect()
}

fn to_f32(v: &[f64], scale: f64) -> Vec<f32> {
    v.iter().map(|&x| (x / scale) as f32).collect()
}

/// Positive weights scaled to sum 1, negative ones to sum −1.
fn per_sign(v: &[f64]) -> Vec<f32> {
    let pos: f64 = v.iter().filter(|&&x| x > 0.0).sum();
    let neg: f64 = -v.iter().filter(|&&x| x < 0.0).sum::<f64>();
    v.iter()
        .map(|&x| {
            if x > 0.0 {
                (x / pos) as f32
            } else if x < 0.0 {
                (x / neg) as f32
            } else {
                0.0
            }
        })
        .collect()
}

impl Kernels {
    /// The filters for `ppd` pixels per degree (`0 < ppd ≤ MAX_PPD`).
    #[must_use]
    pub fn new(ppd: f64) -> Kernels {
        let dx = 1.0 / ppd;
        let b_max: f64 = 0.04;
        let rc = (3.0 * (b_max / (2.0 * PI * PI)).sqrt() * ppd).ceil() as usize;
        // exp(−π²·x²·Δ²/b) in 1D; its 2D square carries the weight a·√(π/b).
        let gauss = |b: f64| sample(rc, move |x| (-PI * PI * x * x * dx * dx / b).exp());
        let (gy, gx, g1, g2) = (gauss(0.0047), gauss(0.0053), gauss(0.04), gauss(0.025));
        let sum = |v: &[f64]| v.iter().sum::<f64>();
        let c1 = 34.1 * (PI / 0.04).sqrt() * sum(&g1).powi(2);
        let c2 = 13.5 * (PI / 0.025).sqrt() * sum(&g2).powi(2);
        let sigma = 0.5 * 0.082 * ppd;
        let rf = (3.0 * sigma).ceil() as usize;
        let g = sample(rf, |x| (-x * x / (2.0 * sigma * sigma)).exp());
        let edge = sample(rf, |x| -x * (-x * x / (2.0 * sigma * sigma)).exp());
        let point = sample(rf, |x| {
            (x * x / (sigma * sigma) - 1.0) * (-x * x / (2.0 * sigma * sigma)).exp()
        });
        Kernels {
            rc,
            y: to_f32(&gy, sum(&gy)),
            cx: to_f32(&gx, sum(&gx)),
            cz1: to_f32(&g1, sum(&g1)),
            cz2: to_f32(&g2, sum(&g2)),
            wz: [(c1 / (c1 + c2)) as f32, (c2 / (c1 + c2)) as f32],
            rf,
            gauss: to_f32(&g, sum(&g)),
            edge: per_sign(&edge),
            point: per_sign(&point),
        }
    }

    /// The larger radius: how far a pixel's error looks.
    #[must_use]
    pub fn reach(&self) -> usize {
        self.rc.max(self.rf)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn radii_and_normalisation_at_67_ppd() {
        let k = Kernels::new(67.020_645_14);
        // 3·√(0.04/(2π²))·67.02 = 9.05 → 10; σ = 2.748 → ⌈8.24⌉ = 9.
        assert_eq!((k.rc, k.rf), (10, 9));
        for v in [&k.y, &k.cx, &k.cz1, &k.cz2, &k.gauss] {
            assert!((v.iter().sum::<f32>() - 1.0).abs() < 1e-5);
            assert_eq!(v.len(), v.len() / 2 * 2 + 1);
        }
        assert!((k.wz[0] + k.wz[1] - 1.0).abs() < 1e-6);
        for v in [&k.edge, &k.point] {
            let pos: f32 = v.iter().filter(|&&x| x > 0.0).sum();
            let neg: f32 = v.iter().filter(|&&x| x < 0.0).sum();
            assert!((pos - 1.0).abs() < 1e-5 && (neg + 1.0).abs() < 1e-5);
        }
        // The edge detector is odd, the point detector even and negative at the centre.
        assert_eq!(k.edge[k.rf], 0.0);
        assert!((k.edge[0] + k.edge[2 * k.rf]).abs() < 1e-7);
        assert!(k.point[k.rf] < 0.0 && (k.point[0] - k.point[2 * k.rf]).abs() < 1e-7);
    }
}
