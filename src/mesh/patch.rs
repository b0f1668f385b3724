//! Bezier patches → a welded triangle mesh.
//!
//! Each patch is sampled on a regular `(s+1) × (s+1)` grid of `(u, v) = (a/s, b/s)` and each
//! grid cell becomes two triangles. Three steps make a set of patches one surface:
//!
//! - **Bit-identical seams.** The samples of a boundary edge are computed from that edge's
//!   own control points, by the curves' de Casteljau, in a canonical direction (the one whose
//!   control sequence compares smaller; the reverse direction evaluates the reversed
//!   sequence at `(s − a)/s`). Two patches that share a boundary curve therefore compute the
//!   very same floating-point operations for it, whichever way each runs along it, and get
//!   bit-identical vertices. (On an edge the patch's own de Casteljau is already exactly
//!   that curve's: `lerp(a, b, 0) = a` and `lerp(a, b, 1) = b` exactly.)
//! - **Welding.** Vertices with bit-identical positions (`−0` counted as `+0`) become one
//!   vertex; triangles left with a repeated vertex (at a pole, where a whole edge collapses
//!   to a point) are dropped.
//! - **Orientation.** A patch's front is the side of `∂S/∂u × ∂S/∂v`. Patches that share
//!   vertices are flipped as needed to face the same way as their neighbour (judged at the
//!   shared vertex whose two normals are most nearly parallel, and only if `|n₁ · n₂| ≥ 0.2`,
//!   so a crease decides nothing), so that the welded normals can be averaged and every
//!   triangle winds counter-clockwise around its vertices' normals.
//!
//! A welded vertex's normal is the normalised sum of its samples' unit normals
//! ([`BezierPatch::normal`], with its limit-normal fallback at poles). A vertex none of whose
//! samples has a normal (the patch collapses to a curve there) takes the area-weighted normal
//! of its triangles; failing that, `+y`.
//!
//! Patch meshes are open (two-sided): the inside of the teapot's spout shows.

use std::collections::HashMap;

use glam::{DVec3, Vec3};

use super::Mesh;
use crate::spline::{de_casteljau, BezierPatch};

/// `subdivisions` is allowed from 1 to this (steps per patch side).
pub const MAX_SUBDIVISIONS: u32 = 256;

/// The subdivisions a patch mesh gets when the scene does not say.
pub const DEFAULT_SUBDIVISIONS: u32 = 12;

/// Samples of one patch: `(s+1)²` positions, row `a` (along `u`) major, and their normals.
struct Grid {
    positions: Vec<DVec3>,
    normals: Vec<Option<DVec3>>,
}

/// The edge samples `S(a/s)`, `a = 0 … s`, of the Bezier curve with these control points,
/// computed in the canonical direction (see the module docs) so that the same curve gives
/// the same bits whichever way it is run.
fn edge_samples(mut ctrl: Vec<DVec3>, s: u32) -> Vec<DVec3> {
    let key = |p: &DVec3| p.to_array().map(|x| if x == 0.0 { 0.0 } else { x });
    let forward = ctrl
        .iter()
        .zip(ctrl.iter().rev())
        .flat_map(|(a, b)| key(a).into_iter().zip(key(b)))
        .map(|(x, y)| x.total_cmp(&y))
        .find(|o| o.is_ne())
        .is_none_or(std::cmp::Ordering::is_lt);
    if !forward {
        ctrl.reverse();
    }
    let mut out: Vec<DVec3> = (0..=s)
        .map(|a| {
            let t = if forward { a } else { s - a };
            de_casteljau(&mut ctrl.clone(), f64::from(t) / f64::from(s))
        })
        .collect();
    // The ends are the corner control points, exactly.
    out[0] = if forward {
        ctrl[0]
    } else {
        ctrl[ctrl.len() - 1]
    };
    out[s as usize] = if forward {
        ctrl[ctrl.len() - 1]
    } else {
        ctrl[0]
    };
    out
}

fn grid(p: &BezierPatch, s: u32) -> Grid {
    let n = (s + 1) as usize;
    let mut positions = vec![DVec3::ZERO; n * n];
    let mut normals = vec![None; n * n];
    let t = |a: usize| a as f64 / f64::from(s);
    for a in 0..n {
        for b in 0..n {
            positions[a * n + b] = p.eval(t(a), t(b));
            normals[a * n + b] = p.normal(t(a), t(b));
        }
    }
    let edges = [
        edge_samples(p.edge(0), s), // u = 0, along v
        edge_samples(p.edge(1), s), // u = 1, along v
        edge_samples(p.edge(2), s), // v = 0, along u
        edge_samples(p.edge(3), s), // v = 1, along u
    ];
    for k in 0..n {
        positions[k] = edges[0][k];
        positions[(n - 1) * n + k] = edges[1][k];
        positions[k * n] = edges[2][k];
        positions[k * n + n - 1] = edges[3][k];
    }
    Grid { positions, normals }
}

/// The bits that decide whether two positions weld (`−0` and `+0` are one position).
fn weld_key(p: Vec3) -> [u32; 3] {
    (p + Vec3::ZERO).to_array().map(f32::to_bits)
}

/// Tessellates `patches` into one welded, consistently oriented, open mesh, with
/// `subdivisions` (1 to [`MAX_SUBDIVISIONS`]) steps along each side of each patch.
#[must_use]
pub fn patch_mesh(patches: &[BezierPatch], subdivisions: u32) -> Mesh {
    let s = subdivisions.clamp(1, MAX_SUBDIVISIONS);
    let n = (s + 1) as usize;
    let grids: Vec<Grid> = patches.iter().map(|p| grid(p, s)).collect();

    // Weld: one index per distinct position, in first-seen order.
    let mut index: HashMap<[u32; 3], u32> = HashMap::new();
    let mut positions: Vec<Vec3> = Vec::new();
    let ids: Vec<Vec<u32>> = grids
        .iter()
        .map(|g| {
            g.positions
                .iter()
                .map(|p| {
                    let p = p.as_vec3();
                    *index.entry(weld_key(p)).or_insert_with(|| {
                        positions.push(p);
                        positions.len() as u32 - 1
                    })
                })
                .collect()
        })
        .collect();

    let signs = orientations(&grids, &ids, positions.len());

    // Normals: the sum of the oriented unit normals of each vertex's samples.
    let mut sums = vec![DVec3::ZERO; positions.len()];
    for ((g, id), sign) in grids.iter().zip(&ids).zip(&signs) {
        for (k, nrm) in g.normals.iter().enumerate() {
            if let Some(nrm) = nrm {
                sums[id[k] as usize] += *nrm * *sign;
            }
        }
    }

    let mut triangles = Vec::with_capacity(patches.len() * (n - 1) * (n - 1) * 2);
    for (id, sign) in ids.iter().zip(&signs) {
        for a in 0..n - 1 {
            for b in 0..n - 1 {
                let (v00, v10) = (id[a * n + b], id[(a + 1) * n + b]);
                let (v11, v01) = (id[(a + 1) * n + b + 1], id[a * n + b + 1]);
                for t in [[v00, v10, v11], [v00, v11, v01]] {
                    if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
                        continue;
                    }
                    triangles.push(if *sign < 0.0 { [t[0], t[2], t[1]] } else { t });
                }
            }
        }
    }

    // Vertices without a sample normal: the area-weighted normal of their triangles.
    if sums.iter().any(|v| v.length_squared() < 1e-24) {
        let mut face = vec![DVec3::ZERO; positions.len()];
        for t in &triangles {
            let [a, b, c] = t.map(|i| positions[i as usize].as_dvec3());
            let nrm = (b - a).cross(c - a);
            for &i in t {
                face[i as usize] += nrm;
            }
        }
        for (sum, f) in sums.iter_mut().zip(face) {
            if sum.length_squared() < 1e-24 {
                *sum = f;
            }
        }
    }
    let normals = sums
        .iter()
        .map(|v| v.try_normalize().unwrap_or(DVec3::Y).as_vec3())
        .collect();
    Mesh {
        positions,
        normals,
        triangles,
        // Welded across patches: no one (u, v) per vertex.
        uvs: Vec::new(),
        closed: false,
        palette: Vec::new(),
        tri_palette: Vec::new(),
    }
}

/// `±1` per patch: flips that make patches sharing vertices face the same way.
fn orientations(grids: &[Grid], ids: &[Vec<u32>], vertices: usize) -> Vec<f64> {
    // For each welded vertex, the (patch, unit normal) samples on it.
    let mut at: Vec<Vec<(usize, DVec3)>> = vec![Vec::new(); vertices];
    for (p, (g, id)) in grids.iter().zip(ids).enumerate() {
        let n = (g.positions.len() as f64).sqrt() as usize;
        for (k, nrm) in g.normals.iter().enumerate() {
            let (a, b) = (k / n, k % n);
            let boundary = a == 0 || b == 0 || a == n - 1 || b == n - 1;
            if let (true, Some(nrm)) = (boundary, nrm) {
                at[id[k] as usize].push((p, *nrm));
            }
        }
    }
    // Best evidence per patch pair: the dot product with the largest magnitude.
    let mut best: HashMap<(usize, usize), f64> = HashMap::new();
    for samples in &at {
        for (i, &(p, np)) in samples.iter().enumerate() {
            for &(q, nq) in &samples[i + 1..] {
                if p != q {
                    let d = np.dot(nq);
                    let e = best.entry((p.min(q), p.max(q))).or_insert(0.0);
                    if d.abs() > e.abs() {
                        *e = d;
                    }
                }
            }
        }
    }
    let mut neighbours: Vec<Vec<(usize, f64)>> = vec![Vec::new(); grids.len()];
    let mut pairs: Vec<_> = best.into_iter().filter(|(_, d)| d.abs() >= 0.2).collect();
    pairs.sort_by_key(|(k, _)| *k);
    for ((p, q), d) in pairs {
        neighbours[p].push((q, d.signum()));
        neighbours[q].push((p, d.signum()));
    }
    let mut sign = vec![0.0; grids.len()];
    for start in 0..grids.len() {
        if sign[start] != 0.0 {
            continue;
        }
        sign[start] = 1.0;
        let mut stack = vec![start];
        while let Some(p) = stack.pop() {
            for &(q, d) in &neighbours[p] {
                if sign[q] == 0.0 {
                    sign[q] = sign[p] * d;
                    stack.push(q);
                }
            }
        }
    }
    sign
}

#[cfg(test)]
#[path = "patch_tests.rs"]
mod tests;
