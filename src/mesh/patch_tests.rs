use std::collections::HashMap;

use glam::DVec3;

use super::*;

/// A bicubic height field over `[x0, x0+1] × [z0, z0+1]` with height `h(x, z)` at the
/// control points; neighbouring patches built from the same `h` share their boundary
/// control points exactly.
fn height_patch(x0: f64, z0: f64, h: impl Fn(f64, f64) -> f64) -> [DVec3; 16] {
    std::array::from_fn(|k| {
        let (x, z) = (x0 + (k / 4) as f64 / 3.0, z0 + (k % 4) as f64 / 3.0);
        DVec3::new(x, h(x, z), z)
    })
}

fn bump(x: f64, z: f64) -> f64 {
    // Zero on the outer boundary of [−1, 1]², positive inside.
    0.4 * (1.0 - x * x) * (1.0 - z * z) + 0.1 * (x * 3.0).sin() * (1.0 - x * x) * (1.0 - z * z)
}

/// Reverses the patch's `u` direction (rows), or swaps `u` and `v`, keeping the surface.
fn flip_u(p: [DVec3; 16]) -> [DVec3; 16] {
    std::array::from_fn(|k| p[(3 - k / 4) * 4 + k % 4])
}
fn transpose(p: [DVec3; 16]) -> [DVec3; 16] {
    std::array::from_fn(|k| p[(k % 4) * 4 + k / 4])
}

/// Four patches tiling `[−1, 1]²`, each parametrised differently (reversed, transposed), so
/// that the shared seams are run in opposite directions by their two patches.
pub(crate) fn quilt() -> Vec<BezierPatch> {
    vec![
        BezierPatch::bicubic(height_patch(-1.0, -1.0, bump)),
        BezierPatch::bicubic(flip_u(height_patch(0.0, -1.0, bump))),
        BezierPatch::bicubic(transpose(height_patch(-1.0, 0.0, bump))),
        BezierPatch::bicubic(flip_u(transpose(height_patch(0.0, 0.0, bump)))),
    ]
}

/// How many triangles use each undirected edge.
fn edge_uses(m: &Mesh) -> HashMap<(u32, u32), usize> {
    let mut uses = HashMap::new();
    for t in &m.triangles {
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            *uses.entry((a.min(b), a.max(b))).or_insert(0) += 1;
        }
    }
    uses
}

#[test]
fn seams_weld_into_a_watertight_surface() {
    // 7 steps: parameters a/7 are inexact, so only the canonical edge evaluation makes the
    // reversed seams agree bit for bit.
    for s in [1, 2, 7, 12] {
        let m = patch_mesh(&quilt(), s);
        let n = s as usize + 1;
        // Four grids of n² samples; the two seams (2n − 1 samples each, one shared centre)
        // are welded: 4n² − 2(2n − 1) + 1 … the centre is in all four grids.
        let want = 4 * n * n - 4 * n + 1;
        assert_eq!(m.positions.len(), want, "s = {s}: distinct vertices");
        assert_eq!(m.triangles.len(), 8 * (n - 1) * (n - 1));
        // Every edge is used by two triangles, except the 8s edges of the outer boundary,
        // which all lie on the square's border.
        let uses = edge_uses(&m);
        assert!(
            uses.values().all(|&u| u <= 2),
            "s = {s}: an edge used 3 times"
        );
        let open: Vec<_> = uses
            .iter()
            .filter(|(_, &u)| u == 1)
            .map(|(e, _)| *e)
            .collect();
        assert_eq!(
            open.len(),
            8 * s as usize,
            "s = {s}: cracks would add open edges"
        );
        for (a, b) in open {
            for v in [a, b] {
                let p = m.positions[v as usize];
                assert!(
                    p.x.abs() == 1.0 || p.z.abs() == 1.0,
                    "s = {s}: open edge at {p}"
                );
            }
        }
        // Consistently oriented: each interior edge is run once in each direction.
        let mut directed = HashMap::new();
        for t in &m.triangles {
            for e in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                *directed.entry(e).or_insert(0) += 1;
            }
        }
        assert!(
            directed.values().all(|&c| c == 1),
            "s = {s}: an edge twice the same way"
        );
    }
}

#[test]
fn reversed_edges_give_bit_identical_samples() {
    let ctrl: Vec<DVec3> = (0..4)
        .map(|k| DVec3::new(0.1 * k as f64, (k * k) as f64 / 7.0, 1.0 / (k + 3) as f64))
        .collect();
    let mut rev = ctrl.clone();
    rev.reverse();
    for s in [3, 7, 10, 255] {
        let a = edge_samples(ctrl.clone(), s);
        let mut b = edge_samples(rev.clone(), s);
        b.reverse();
        assert_eq!(a, b, "s = {s}");
        // And they are the curve: within rounding of the direct de Casteljau.
        for (k, p) in a.iter().enumerate() {
            let d = de_casteljau(&mut ctrl.clone(), k as f64 / f64::from(s));
            assert!((*p - d).length() < 1e-14);
        }
    }
}

#[test]
fn normals_are_unit_and_face_one_way() {
    let m = patch_mesh(&quilt(), 6);
    assert_eq!(m.normals.len(), m.positions.len());
    let up = m.normals[0].y.signum();
    for (n, p) in m.normals.iter().zip(&m.positions) {
        assert!((n.length() - 1.0).abs() < 1e-5, "{n}");
        // A gentle height field: every normal is within 60° of ±y, all on one side.
        assert!(n.y * up > 0.5, "normal {n} at {p}");
    }
    // Triangles wind counter-clockwise around their vertices' normals.
    for t in &m.triangles {
        let [a, b, c] = t.map(|i| m.positions[i as usize]);
        let face = (b - a).cross(c - a);
        let avg = m.normals[t[0] as usize] + m.normals[t[1] as usize] + m.normals[t[2] as usize];
        assert!(
            face.dot(avg) > 0.0,
            "triangle {t:?} winds against its normals"
        );
    }
}

#[test]
fn a_pole_collapses_to_one_vertex_with_the_limit_normal() {
    // A dome of four bicubic quarter patches whose u = 0 rows all sit at the apex.
    let quarter = |q: usize| {
        let rot = glam::DQuat::from_rotation_y(std::f64::consts::FRAC_PI_2 * q as f64);
        let ring = |r: f64, y: f64| {
            [
                DVec3::new(r, y, 0.0),
                DVec3::new(r, y, r * 0.552),
                DVec3::new(r * 0.552, y, r),
                DVec3::new(0.0, y, r),
            ]
            .map(|p| rot * p)
        };
        let rows = [
            ring(0.0, 1.0),
            ring(0.5, 1.0),
            ring(1.0, 0.5),
            ring(1.0, 0.0),
        ];
        BezierPatch::bicubic(std::array::from_fn(|k| rows[k / 4][k % 4]))
    };
    let m = patch_mesh(&(0..4).map(quarter).collect::<Vec<_>>(), 8);
    let apex: Vec<usize> = (0..m.positions.len())
        .filter(|&i| m.positions[i].distance(Vec3::Y) < 1e-6)
        .collect();
    assert_eq!(apex.len(), 1, "the pole welds to one vertex");
    assert!(m.normals[apex[0]].y.abs() > 0.999, "{}", m.normals[apex[0]]);
    assert!(m
        .triangles
        .iter()
        .all(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2]));
}

#[test]
fn the_teapot_welds_into_one_surface_with_only_its_real_openings() {
    let src = include_str!("../../scenes/teapot.bpt");
    let patches = crate::mesh::parse_bpt(src, std::path::Path::new("teapot.bpt")).unwrap();
    assert_eq!(patches.len(), 32);
    for s in [4, 9] {
        let m = patch_mesh(&patches, s);
        let uses = edge_uses(&m);
        assert!(
            uses.values().all(|&u| u <= 2),
            "s = {s}: an edge used 3 times"
        );
        // The openings, s edges a patch side: the lid's outer edge and the rim's inner edge
        // (4 quarters each), both ends of the handle and of the spout (2 halves each). Every
        // other patch boundary is shared and welded: body quarters, body to rim and to
        // bottom, lid to knob, the mirrored halves of handle and spout; the poles at the
        // knob's top and the bottom's centre collapse.
        let open = uses.values().filter(|&&u| u == 1).count();
        assert_eq!(open, 16 * s as usize, "s = {s}");
    }
}
