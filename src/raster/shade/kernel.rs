//! The shading kernel, written once over the lane types of [`crate::simd`]: sets of
//! [`LANES`] shading points, structure of arrays, side by side.
//!
//! A new shading term goes here, in [`kernel`], as lane arithmetic ([`F32s`]), with its
//! scalar form beside [`blinn_phong`](super::blinn_phong) as the oracle of the tests; its
//! per-point inputs are fields of [`Lanes`] (filled by the resolve stage's runs and by the
//! [`Batch`](super::Batch)), and its per-frame inputs fields of
//! [`Shading`](super::Shading).

use glam::Vec3;

use super::{Lanes, LightKind, PunctualLight, Shading};
use crate::simd::{
    dot, each3, normalize, pow, pow_by_squaring, whole_exponent, F32s, Isa, L, LANES,
};

/// Shades the first `used` lanes of `s` as [`blinn_phong`](super::blinn_phong) does
/// (module docs of [`shade`](super)), all [`LANES`] side by side (lanes past `used` are
/// computed and ignored): the linear colour of each lane, clamped to [0, 1] (the albedo
/// where the lane is unlit).
#[inline(always)]
pub(in crate::raster) fn shade_lanes<I: Isa>(
    isa: I,
    s: &Lanes,
    used: usize,
    sh: &Shading,
) -> [L; 3] {
    let mut out = [[[0.0; LANES]; 3]; 1];
    kernel::<I::F8, 1>(isa.f8(), &[s], &[used], sh, &mut out);
    out[0]
}

/// [`shade_lanes`] for two sets of lanes at once (a pair of runs, and the batches of edge
/// pixels that fill two sets): the same colours, bit for bit, as two calls; side by side
/// in two registers, or in one of sixteen lanes where the shading register holds two sets.
#[inline(always)]
pub(in crate::raster) fn shade_lanes2<I: Isa>(
    isa: I,
    s: [&Lanes; 2],
    used: [usize; 2],
    sh: &Shading,
) -> [[L; 3]; 2] {
    let mut out = [[[0.0; LANES]; 3]; 2];
    if <I::Wide as F32s>::SETS == 2 {
        kernel::<I::Wide, 1>(isa.wide(), &s, &used, sh, &mut out);
    } else {
        kernel::<I::F8, 2>(isa.f8(), &s, &used, sh, &mut out);
    }
    out
}

/// [`shade_lanes`] for four sets of lanes at once: the same colours, bit for bit, as four
/// calls. Where the shading register holds two sets, in two registers side by side, so that
/// the processor overlaps the two chains of dependent operations (square roots, divisions,
/// powers) that one register leaves it waiting on; otherwise as two [`shade_lanes2`].
#[inline(always)]
pub(in crate::raster) fn shade_lanes4<I: Isa>(
    isa: I,
    s: [&Lanes; 4],
    used: [usize; 4],
    sh: &Shading,
) -> [[L; 3]; 4] {
    if <I::Wide as F32s>::SETS == 2 {
        let mut out = [[[0.0; LANES]; 3]; 4];
        kernel::<I::Wide, 2>(isa.wide(), &s, &used, sh, &mut out);
        return out;
    }
    let [a, b] = shade_lanes2(isa, [s[0], s[1]], [used[0], used[1]], sh);
    let [c, d] = shade_lanes2(isa, [s[2], s[3]], [used[2], used[3]], sh);
    [a, b, c, d]
}

/// Lanes of field `f` of register `r`'s sets (sets `r·SETS …` of `s`).
#[inline(always)]
fn load<'a, V: F32s>(t: V::Token, s: &[&'a Lanes], r: usize, f: impl Fn(&'a Lanes) -> &'a L) -> V {
    V::gather(t, |k| f(s[r * V::SETS + k]))
}

/// The three channels of field `f` of register `r`'s sets.
#[inline(always)]
fn load3<'a, V: F32s>(
    t: V::Token,
    s: &[&'a Lanes],
    r: usize,
    f: impl Fn(&'a Lanes) -> &'a [L; 3],
) -> [V; 3] {
    each3(|c| V::gather(t, |k| &f(s[r * V::SETS + k])[c]))
}

/// The whole exponent that every used lane of register `r`'s sets is raised to by
/// squaring, if there is one: the used lanes all hold the bits of the first set's lane 0
/// (bits, not values: they differ only for NaN, not a whole number, and ±0, where x⁰ = 1
/// by either path), and it is whole ([`whole_exponent`]). One compare a register.
#[inline(always)]
fn one_exponent<V: F32s>(t: V::Token, s: &[&Lanes], used: &[usize], r: usize) -> Option<u32> {
    let first = s[r * V::SETS].shininess[0];
    let n = whole_exponent(first)?;
    let mut want = 0u32;
    for k in 0..V::SETS {
        want |= ((1u32 << used[r * V::SETS + k]) - 1) << (k * LANES);
    }
    let same = load::<V>(t, s, r, |l| &l.shininess).bits_eq(first);
    (same & want == want).then_some(n)
}

/// The direction to `light` and its radiance at each used lane of `s` (0 past `used`): the
/// same numbers in every lane for a directional light.
#[inline(always)]
fn incident_lanes(light: &PunctualLight, s: &Lanes, used: usize) -> ([L; 3], [L; 3]) {
    let mut l = [[0.0; LANES]; 3];
    let mut e = [[0.0; LANES]; 3];
    for i in 0..used {
        let p = Vec3::new(s.p[0][i], s.p[1][i], s.p[2][i]);
        let (li, ei) = light.incident(p);
        for c in 0..3 {
            l[c][i] = li[c];
            e[c][i] = ei[c];
        }
    }
    (l, e)
}

/// The kernel: `R` registers of `V` (`R · V::SETS` sets of `s`, used lanes `used`), step by
/// step side by side, their colours into `out` (a set each). The operations and their order
/// are those of [`blinn_phong`](super::blinn_phong) per lane (no fused multiply-add).
#[inline(always)]
fn kernel<V: F32s, const R: usize>(
    t: V::Token,
    s: &[&Lanes],
    used: &[usize],
    sh: &Shading,
    out: &mut [[L; 3]],
) {
    debug_assert!(s.len() == R * V::SETS && used.len() == s.len() && out.len() == s.len());
    let zero = V::splat(t, 0.0);
    let one = V::splat(t, 1.0);
    let ambient = V::splat(t, sh.ambient);
    // (Loops over the registers and `each3`, not `array::from_fn` or `map`: see `each3`.)
    let mut n = [[zero; 3]; R];
    let mut v = [[zero; 3]; R];
    let mut col = [[zero; 3]; R];
    let mut exponent = [None; R];
    for r in 0..R {
        n[r] = normalize(load3::<V>(t, s, r, |l| &l.nrm));
        let p = load3::<V>(t, s, r, |l| &l.p);
        v[r] = normalize(each3(|c| V::splat(t, sh.eye[c]) - p[c]));
        let albedo = load3::<V>(t, s, r, |l| &l.albedo);
        col[r] = each3(|c| albedo[c] * ambient);
        exponent[r] = one_exponent::<V>(t, s, used, r);
    }
    for light in &sh.lights {
        let mut l = [[zero; 3]; R];
        let mut e = [[zero; 3]; R];
        if light.kind == LightKind::Directional {
            // The same in every lane: broadcasts, not lane arrays on the stack.
            let (ld, ed) = (-light.direction, light.color);
            l = [each3(|c| V::splat(t, ld[c])); R];
            e = [each3(|c| V::splat(t, ed[c])); R];
        } else {
            for r in 0..R {
                let mut le = [([[0.0; LANES]; 3], [[0.0; LANES]; 3]); 2];
                for k in 0..V::SETS {
                    let j = r * V::SETS + k;
                    le[k] = incident_lanes(light, s[j], used[j]);
                }
                l[r] = each3(|c| V::gather(t, |k| &le[k].0[c]));
                e[r] = each3(|c| V::gather(t, |k| &le[k].1[c]));
            }
        }
        let mut ndl = [zero; R];
        let mut nh = [zero; R];
        for r in 0..R {
            ndl[r] = dot(&n[r], &l[r]);
            let h = normalize(each3(|c| l[r][c] + v[r][c]));
            // `max(x, 0)`: 0 where `x` is NaN.
            nh[r] = dot(&n[r], &h).max(zero);
        }
        let spec = match exponent[0].filter(|&k| exponent.iter().all(|&x| x == Some(k))) {
            // One exponent for every register: one loop, their squarings side by side.
            Some(k) => pow_by_squaring(nh, one, k),
            None => {
                let mut spec = [one; R];
                for r in 0..R {
                    spec[r] = match exponent[r] {
                        Some(k) => pow_by_squaring([nh[r]], one, k)[0],
                        None => {
                            // Per lane, each with its own exponent.
                            let mut x = [[0.0; LANES]; 2];
                            nh[r].scatter(|k, lanes| x[k] = lanes);
                            for k in 0..V::SETS {
                                let shininess = &s[r * V::SETS + k].shininess;
                                x[k] = std::array::from_fn(|i| pow(x[k][i], shininess[i]));
                            }
                            V::gather(t, |k| &x[k])
                        }
                    };
                }
                spec
            }
        };
        for r in 0..R {
            let kd = load::<V>(t, s, r, |l| &l.kd);
            let ks = load::<V>(t, s, r, |l| &l.ks);
            let km = load::<V>(t, s, r, |l| &l.km);
            let spec_cosine = load::<V>(t, s, r, |l| &l.spec_cosine).ne(zero);
            // ×1 (exact) unless the lane weights its highlight by N·L.
            let spec = spec[r] * V::select(spec_cosine, ndl[r], one);
            let lit = ndl[r].gt(zero);
            // Loaded where used, not held: held with the normals, view vectors and colours
            // of both registers, they are more values than the registers, and spill.
            let albedo = load3::<V>(t, s, r, |l| &l.albedo);
            for c in 0..3 {
                let (a, e) = (albedo[c], e[r][c]);
                let d = kd * a * e * ndl[r];
                let sp = (ks + km * a) * e * spec;
                col[r][c] = col[r][c] + d.keep(lit) + sp.keep(lit);
            }
        }
    }
    for r in 0..R {
        let emit = load3::<V>(t, s, r, |l| &l.emit);
        let unlit = load::<V>(t, s, r, |l| &l.unlit).ne(zero);
        // Unlit lanes (rare) are their albedo, selected only when a lane is unlit.
        let albedo = V::any(unlit).then(|| load3::<V>(t, s, r, |l| &l.albedo));
        for c in 0..3 {
            // `clamp(x, 0, 1)`, NaN kept: `max(0, x)` and `min(1, x)` return `x` when it is
            // NaN (their second operand).
            let mut y = one.min(zero.max(col[r][c] + emit[c]));
            if let Some(a) = &albedo {
                y = V::select(unlit, a[c], y);
            }
            y.scatter(|k, lanes| out[r * V::SETS + k][c] = lanes);
        }
    }
}
