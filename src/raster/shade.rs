//! Shading: Blinn-Phong, as a scalar formula and as eight-lane SIMD batches side by side.
//!
//! The interface is [`Surface`] (what is seen at a point: position, normal, [`Material`]) and
//! [`Shading`] (what lights it: eye, ambient, lights). The resolve stage interpolates a
//! `Surface` per pixel (or per sample group) and queues it in a [`Batch`]; a batch shades up
//! to [`LANES`] surfaces at once and adds `weight · colour` to their pixels. The scalar
//! [`blinn_phong`] is the reference the batch is tested against (per channel within one
//! level of 255).

use glam::Vec3;

/// How a triangle is shaded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Albedo, 0–1.
    pub color: Vec3,
    /// Specular factor `ks`, 0 or more.
    pub ks: f32,
    /// Specular exponent, above 0.
    pub shininess: f32,
    /// Write `color` unchanged.
    pub unlit: bool,
}

/// Lights, eye and background of a frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Shading {
    /// Eye position in world space.
    pub eye: Vec3,
    /// `albedo · ambient`.
    pub ambient: f32,
    /// Directional lights: (`L`, the unit direction toward the light; colour).
    pub lights: Vec<(Vec3, Vec3)>,
    /// Colour of pixels (or samples) no triangle covers, 0–1.
    pub background: Vec3,
}

/// What a pixel sees: the interpolated surface point and the material of its triangle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Surface {
    /// World-space position, for the view vector.
    pub position: Vec3,
    /// World-space normal, not necessarily unit length (shading renormalises it).
    pub normal: Vec3,
    /// The material of the triangle seen.
    pub material: Material,
}

/// Blinn-Phong, exactly as the spec's Lighting section:
///
/// ```text
/// colour = albedo · ambient
///        + Σ albedo · light · max(N·L, 0)
///        + Σ (N·L > 0 ? ks · light · max(N·H, 0)^shininess : 0)
/// ```
///
/// with `N` the surface normal renormalised, `V = normalize(eye − p)`, `H = normalize(L + V)`, clamped to [0, 1].
/// An unlit material returns its colour unchanged.
#[must_use]
pub fn blinn_phong(s: &Surface, sh: &Shading) -> Vec3 {
    let m = &s.material;
    if m.unlit {
        return m.color;
    }
    let n = s.normal.normalize_or_zero();
    let v = (sh.eye - s.position).normalize_or_zero();
    let mut c = m.color * sh.ambient;
    for &(l, light) in &sh.lights {
        let ndl = n.dot(l);
        if ndl > 0.0 {
            c += m.color * light * ndl;
            let h = (l + v).normalize_or_zero();
            c += m.ks * light * pow(n.dot(h).max(0.0), m.shininess);
        }
    }
    c.clamp(Vec3::ZERO, Vec3::ONE)
}

/// `x^e` for `x ≥ 0`: exponentiation by squaring when `e` is a whole number up to 1024
/// (the common case, 32, is five multiplications instead of a `powf` call), else `powf`.
#[inline]
fn pow(x: f32, e: f32) -> f32 {
    if (0.0..=1024.0).contains(&e) && (e as u32) as f32 == e {
        let mut n = e as u32;
        let (mut base, mut acc) = (x, 1.0f32);
        while n > 0 {
            if n & 1 == 1 {
                acc *= base;
            }
            base *= base;
            n >>= 1;
        }
        acc
    } else {
        x.powf(e)
    }
}

/// Shading requests are processed in batches of this many lanes, structure of arrays, so
/// that the normalisations and powers of eight pixels run side by side (the compiler turns
/// the lane loops into SIMD; each lane does the same IEEE operations as the scalar formula).
const LANES: usize = 8;

/// Pending shading requests of one tile: for each lane the target pixel (index into the
/// tile's accumulator), its weight (share of the pixel's samples), and the interpolated
/// surface point, normal and material.
pub(super) struct Batch {
    n: usize,
    target: [usize; LANES],
    weight: [f32; LANES],
    p: [[f32; LANES]; 3],
    nrm: [[f32; LANES]; 3],
    albedo: [[f32; LANES]; 3],
    ks: [f32; LANES],
    shininess: [f32; LANES],
    unlit: [bool; LANES],
}

impl Batch {
    pub(super) fn new() -> Batch {
        Batch {
            n: 0,
            target: [0; LANES],
            weight: [0.0; LANES],
            p: [[0.0; LANES]; 3],
            nrm: [[0.0; LANES]; 3],
            albedo: [[0.0; LANES]; 3],
            ks: [0.0; LANES],
            shininess: [1.0; LANES],
            unlit: [false; LANES],
        }
    }

    /// Whether every lane is taken: [`flush`](Batch::flush) before the next push.
    #[inline]
    pub(super) fn is_full(&self) -> bool {
        self.n == LANES
    }

    /// Queues `s`, whose colour times `weight` is to be added to pixel `target` of the
    /// accumulator.
    #[inline]
    pub(super) fn push(&mut self, s: &Surface, target: usize, weight: f32) {
        let i = self.n;
        let m = &s.material;
        for c in 0..3 {
            self.p[c][i] = s.position[c];
            self.nrm[c][i] = s.normal[c];
            self.albedo[c][i] = m.color[c];
        }
        self.ks[i] = m.ks;
        self.shininess[i] = m.shininess;
        self.unlit[i] = m.unlit;
        self.target[i] = target;
        self.weight[i] = weight;
        self.n += 1;
    }

    /// Shades the queued lanes (Blinn-Phong, as [`blinn_phong`]) and adds `weight · colour`
    /// to their pixels in `acc`.
    pub(super) fn flush(&mut self, sh: &Shading, acc: &mut [[f32; 3]]) {
        type L = [f32; LANES];
        let normalize = |v: &mut [L; 3]| {
            for i in 0..LANES {
                let len = (v[0][i] * v[0][i] + v[1][i] * v[1][i] + v[2][i] * v[2][i]).sqrt();
                let r = 1.0 / len;
                let r = if r.is_finite() && r > 0.0 { r } else { 0.0 };
                for c in v.iter_mut() {
                    c[i] *= r;
                }
            }
        };
        let mut n = self.nrm;
        normalize(&mut n);
        let mut v = [[0.0; LANES]; 3];
        for c in 0..3 {
            for i in 0..LANES {
                v[c][i] = sh.eye[c] - self.p[c][i];
            }
        }
        normalize(&mut v);
        let mut col = [[0.0; LANES]; 3];
        for c in 0..3 {
            for i in 0..LANES {
                col[c][i] = self.albedo[c][i] * sh.ambient;
            }
        }
        let shin0 = self.shininess[0];
        let same_int_exponent = (0.0..=1024.0).contains(&shin0)
            && (shin0 as u32) as f32 == shin0
            && self.shininess[..self.n].iter().all(|&e| e == shin0);
        for &(l, light) in &sh.lights {
            let mut ndl: L = [0.0; LANES];
            let mut h = [[0.0; LANES]; 3];
            for i in 0..LANES {
                ndl[i] = n[0][i] * l.x + n[1][i] * l.y + n[2][i] * l.z;
                for c in 0..3 {
                    h[c][i] = l[c] + v[c][i];
                }
            }
            normalize(&mut h);
            let mut nh: L = [0.0; LANES];
            for i in 0..LANES {
                nh[i] = (n[0][i] * h[0][i] + n[1][i] * h[1][i] + n[2][i] * h[2][i]).max(0.0);
            }
            let spec: L = if same_int_exponent {
                // x^e by squaring, lane-parallel.
                let mut e = shin0 as u32;
                let (mut base, mut out) = (nh, [1.0f32; LANES]);
                while e > 0 {
                    if e & 1 == 1 {
                        for i in 0..LANES {
                            out[i] *= base[i];
                        }
                    }
                    for b in base.iter_mut() {
                        *b *= *b;
                    }
                    e >>= 1;
                }
                out
            } else {
                std::array::from_fn(|i| pow(nh[i], self.shininess[i]))
            };
            for c in 0..3 {
                for i in 0..LANES {
                    let lit = ndl[i] > 0.0;
                    let d = if lit {
                        self.albedo[c][i] * light[c] * ndl[i]
                    } else {
                        0.0
                    };
                    let s = if lit {
                        self.ks[i] * light[c] * spec[i]
                    } else {
                        0.0
                    };
                    col[c][i] = col[c][i] + d + s;
                }
            }
        }
        for i in 0..self.n {
            let t = &mut acc[self.target[i]];
            for c in 0..3 {
                let v = if self.unlit[i] {
                    self.albedo[c][i]
                } else {
                    col[c][i].clamp(0.0, 1.0)
                };
                t[c] += v * self.weight[i];
            }
        }
        self.n = 0;
    }
}

#[cfg(test)]
#[path = "shade_tests.rs"]
mod tests;
