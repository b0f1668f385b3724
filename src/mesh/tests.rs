//! Built-in meshes are closed and face outward; OBJ files load or are refused by name.

use glam::Vec3;

use super::*;

/// Every triangle's geometric normal agrees with its vertex normals (so it is
/// counter-clockwise seen from outside), and a closed mesh has every edge used once
/// in each direction.
fn check_outward_and_closed(m: &Mesh, name: &str) {
    for (k, t) in m.triangles.iter().enumerate() {
        let p = t.map(|i| m.positions[i as usize]);
        let face = (p[1] - p[0]).cross(p[2] - p[0]);
        let n: Vec3 = t.iter().map(|&i| m.normals[i as usize]).sum();
        assert!(face.dot(n) > 0.0, "{name}: triangle {k} {p:?} faces inward");
    }
    if m.closed {
        use std::collections::HashMap;
        // Edges by position (flat meshes duplicate vertices at creases).
        let key = |v: Vec3| (v * 1e5).round().as_ivec3().to_array();
        let mut edges: HashMap<([i32; 3], [i32; 3]), i32> = HashMap::new();
        for t in &m.triangles {
            for i in 0..3 {
                let a = key(m.positions[t[i] as usize]);
                let b = key(m.positions[t[(i + 1) % 3] as usize]);
                *edges.entry((a, b)).or_default() += 1;
                *edges.entry((b, a)).or_default() -= 1;
            }
        }
        let open: Vec<_> = edges.iter().filter(|(_, &c)| c != 0).collect();
        assert!(open.is_empty(), "{name}: {} unmatched edges", open.len());
    }
}

#[test]
fn builtins_are_outward_and_closed() {
    check_outward_and_closed(&Mesh::cube(), "cube");
    check_outward_and_closed(&Mesh::sphere(32, 16), "sphere");
    check_outward_and_closed(&Mesh::sphere(5, 3), "coarse sphere");
    check_outward_and_closed(&Mesh::plane(), "plane");
    check_outward_and_closed(&Mesh::cylinder(12), "cylinder");
    check_outward_and_closed(&Mesh::cone(12), "cone");
    check_outward_and_closed(&Mesh::torus(0.35, 0.15, 24, 12), "torus");
    check_outward_and_closed(&Mesh::axes(), "axes");
}

#[test]
fn sphere_is_the_w1_construction() {
    let m = Mesh::sphere(32, 16);
    // 32 top-pole copies, 15 rings of 33 (the seam doubled), 32 bottom-pole copies.
    assert_eq!(m.positions.len(), 32 + 15 * 33 + 32);
    assert_eq!(m.triangles.len(), 960);
    for (p, n) in m.positions.iter().zip(&m.normals) {
        assert!((p.length() - 0.5).abs() < 1e-6, "{p}");
        assert!((*n - *p * 2.0).length() < 1e-6);
    }
    // v(1, 0) = ½ (sin(π/16), cos(π/16), 0); v(1, 8) at θ = π/2: z = −½ sin(π/16).
    let v = |r: u32, s: u32| (32 + (r - 1) * 33 + s) as usize;
    let a = std::f32::consts::PI / 16.0;
    assert!((m.positions[v(1, 0)] - Vec3::new(0.5 * a.sin(), 0.5 * a.cos(), 0.0)).length() < 1e-6);
    assert!((m.positions[v(1, 8)].z + 0.5 * a.sin()).abs() < 1e-6);
    // The seam's copy is the same point, bit for bit (so untextured frames do not change).
    for r in 1..16 {
        assert_eq!(m.positions[v(r, 32)], m.positions[v(r, 0)]);
        assert_eq!(m.normals[v(r, 32)], m.normals[v(r, 0)]);
    }
    // Top cap fan first: (pole, v(1,0), v(1,1)), then the bottom cap's first triangle.
    assert_eq!(m.triangles[0], [0, v(1, 0) as u32, v(1, 1) as u32]);
    assert_eq!(m.positions[0], Vec3::new(0.0, 0.5, 0.0));
    let [b, _, _] = m.triangles[1];
    assert_eq!(m.positions[b as usize], Vec3::new(0.0, -0.5, 0.0));
}

/// All built-ins, at small and default tessellations.
fn all_builtins() -> Vec<(&'static str, Mesh)> {
    vec![
        ("cube", Mesh::cube()),
        ("sphere", Mesh::sphere(32, 16)),
        ("coarse sphere", Mesh::sphere(5, 3)),
        ("two-ring sphere", Mesh::sphere(3, 2)),
        ("plane", Mesh::plane()),
        ("cylinder", Mesh::cylinder(12)),
        ("cone", Mesh::cone(7)),
        ("torus", Mesh::torus(0.35, 0.15, 24, 12)),
        ("axes", Mesh::axes()),
    ]
}

/// `(∂p/∂u, ∂p/∂v)` of a triangle: the surface's derivatives along its texture coordinates.
fn uv_frame(m: &Mesh, t: [u32; 3]) -> (Vec3, Vec3, f32) {
    let p = t.map(|i| m.positions[i as usize]);
    let w = t.map(|i| m.uvs[i as usize]);
    let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
    let (d1, d2) = (w[1] - w[0], w[2] - w[0]);
    let det = d1.x * d2.y - d2.x * d1.y;
    (
        (e1 * d2.y - e2 * d1.y) / det,
        (e2 * d1.x - e1 * d2.x) / det,
        det,
    )
}

#[test]
fn builtin_uvs_cover_the_unit_square_upright_and_unmirrored() {
    for (name, m) in all_builtins() {
        assert_eq!(m.uvs.len(), m.positions.len(), "{name}: one UV a vertex");
        for uv in &m.uvs {
            assert!(
                (0.0..=1.0).contains(&uv.x) && (0.0..=1.0).contains(&uv.y),
                "{name}: {uv} outside the image"
            );
        }
        for &t in &m.triangles {
            let (pu, pv, det) = uv_frame(&m, t);
            assert!(
                det.abs() > 1e-9,
                "{name}: triangle {t:?} has a degenerate UV map"
            );
            let p = t.map(|i| m.positions[i as usize]);
            let face = (p[1] - p[0]).cross(p[2] - p[0]);
            // u to the right and v down seen from outside: ∂p/∂u × ∂p/∂v points inward.
            assert!(
                pu.cross(pv).dot(face) < 0.0,
                "{name}: triangle {t:?} shows the image mirrored"
            );
        }
    }
}

#[test]
fn no_triangle_spans_a_seam() {
    // A triangle across a wrapped seam would have u from near 0 to near 1 and show the whole
    // image squeezed backwards; with the seam doubled, a triangle spans one cell at most.
    let cells = [
        ("sphere", Mesh::sphere(32, 16), 32.0, 16.0),
        ("coarse sphere", Mesh::sphere(5, 3), 5.0, 3.0),
        ("torus", Mesh::torus(0.35, 0.15, 24, 12), 24.0, 12.0),
    ];
    for (name, m, su, sv) in cells {
        for t in &m.triangles {
            let w = t.map(|i| m.uvs[i as usize]);
            for (a, b) in [(0, 1), (1, 2), (2, 0)] {
                let d = (w[a] - w[b]).abs();
                assert!(
                    d.x <= 1.0 / su + 1e-6 && d.y <= 1.0 / sv + 1e-6,
                    "{name}: {t:?} spans {d}"
                );
            }
        }
    }
    // The cylinder's and cone's sides: one segment in u.
    for (name, m) in [("cylinder", Mesh::cylinder(12)), ("cone", Mesh::cone(12))] {
        for t in &m.triangles {
            let w = t.map(|i| m.uvs[i as usize]);
            let span = w.iter().map(|w| w.x).fold(f32::MIN, f32::max)
                - w.iter().map(|w| w.x).fold(f32::MAX, f32::min);
            assert!(
                span <= 1.0 / 12.0 + 1e-6 || w.iter().any(|w| w.y != 0.0 && w.y != 1.0),
                "{name}: {t:?} spans {span} in u"
            );
        }
    }
}

#[test]
fn cube_faces_carry_the_whole_image_upright() {
    let m = Mesh::cube();
    // Closed forms per face: (normal, u, v) of a corner p.
    type F = fn(Vec3) -> f32;
    let faces: [(Vec3, F, F); 6] = [
        (Vec3::Z, |p| p.x + 0.5, |p| 0.5 - p.y),
        (Vec3::NEG_Z, |p| 0.5 - p.x, |p| 0.5 - p.y),
        (Vec3::X, |p| 0.5 - p.z, |p| 0.5 - p.y),
        (Vec3::NEG_X, |p| p.z + 0.5, |p| 0.5 - p.y),
        (Vec3::Y, |p| p.x + 0.5, |p| p.z + 0.5),
        (Vec3::NEG_Y, |p| p.x + 0.5, |p| 0.5 - p.z),
    ];
    for (n, fu, fv) in faces {
        let corners: Vec<usize> = (0..24).filter(|&i| m.normals[i] == n).collect();
        assert_eq!(corners.len(), 4, "{n}");
        let mut seen: Vec<[i32; 2]> = Vec::new();
        for i in corners {
            let (p, uv) = (m.positions[i], m.uvs[i]);
            assert_eq!((uv.x, uv.y), (fu(p), fv(p)), "face {n}, corner {p}");
            seen.push([uv.x as i32, uv.y as i32]);
        }
        seen.sort_unstable();
        assert_eq!(seen, [[0, 0], [0, 1], [1, 0], [1, 1]], "face {n}");
    }
}

#[test]
fn plane_sphere_and_torus_uvs_are_their_closed_forms() {
    let m = Mesh::plane();
    for (p, uv) in m.positions.iter().zip(&m.uvs) {
        assert_eq!((uv.x, uv.y), (p.x + 0.5, p.z + 0.5));
    }
    // Sphere: v = φ/π from +y; u = θ/2π with θ = atan2(−z, x), except on the seam and poles.
    let m = Mesh::sphere(32, 16);
    let tau = std::f32::consts::TAU;
    for (p, uv) in m.positions.iter().zip(&m.uvs) {
        let v = (2.0 * p.y).clamp(-1.0, 1.0).acos() / std::f32::consts::PI;
        assert!((uv.y - v).abs() < 1e-5, "{p}: {uv}");
        if p.x * p.x + p.z * p.z < 1e-12 {
            // A pole copy, at the middle of its cap triangle's longitudes.
            assert!(((uv.x * 32.0 - 0.5).fract()).abs() < 1e-4, "{uv}");
            continue;
        }
        let theta = (-p.z).atan2(p.x).rem_euclid(tau);
        let u = theta / tau;
        let on_seam = p.z.abs() < 1e-6 && p.x > 0.0;
        assert!(
            (uv.x - u).abs() < 1e-5 || on_seam && (uv.x == 0.0 || uv.x == 1.0),
            "{p}: {uv}, want u {u}"
        );
    }
    // Cylinder and cone: caps inscribed in the image (top: v = ½ + z/2r, bottom: ½ − z/2r);
    // sides u = θ/2π, v = ½ − y.
    for (name, m) in [("cylinder", Mesh::cylinder(12)), ("cone", Mesh::cone(12))] {
        for ((p, n), uv) in m.positions.iter().zip(&m.normals).zip(&m.uvs) {
            let want = if *n == Vec3::Y {
                glam::Vec2::new(0.5 + p.x, 0.5 + p.z)
            } else if *n == Vec3::NEG_Y {
                glam::Vec2::new(0.5 + p.x, 0.5 - p.z)
            } else if p.x * p.x + p.z * p.z < 1e-12 {
                // A cone's apex copy: at its segment's middle, the image's top edge.
                assert!(
                    uv.y == 0.0 && ((uv.x * 12.0 - 0.5).fract()).abs() < 1e-4,
                    "{uv}"
                );
                continue;
            } else {
                let u = (-p.z).atan2(p.x).rem_euclid(tau) / tau;
                let seam = p.z.abs() < 1e-6 && p.x > 0.0;
                assert!(!seam || uv.x == 0.0 || uv.x == 1.0, "{name} seam {p}: {uv}");
                let u = if seam { uv.x } else { u };
                glam::Vec2::new(u, 0.5 - p.y)
            };
            assert!(
                (*uv - want).length() < 1e-5,
                "{name} {p} {n}: {uv}, want {want}"
            );
        }
    }
    // Torus: u around the ring from +x, v = 1 − (tube angle)/2π from the outer equator.
    let (major, minor) = (0.35f32, 0.15f32);
    let m = Mesh::torus(major, minor, 24, 12);
    for (p, uv) in m.positions.iter().zip(&m.uvs) {
        let ring = (-p.z).atan2(p.x).rem_euclid(tau);
        let r = (p.x * p.x + p.z * p.z).sqrt();
        let tube = p.y.atan2(r - major).rem_euclid(tau);
        let (u, v) = (ring / tau, 1.0 - tube / tau);
        let close = |a: f32, b: f32| (a - b).abs() < 1e-4 || (a - b).abs() > 1.0 - 1e-4;
        assert!(
            close(uv.x, u) && close(uv.y, v),
            "{p}: {uv}, want ({u}, {v})"
        );
    }
}

#[test]
fn obj_texture_coordinates_come_from_vt_with_v_flipped() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("quad.obj");
    std::fs::write(
        &p,
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0.25 0.75\n\
         f 1/1 2/2 3/3 4/4\n",
    )
    .unwrap();
    let m = Mesh::load_obj(&p).unwrap();
    assert_eq!(m.uvs.len(), m.positions.len());
    for (pos, uv) in m.positions.iter().zip(&m.uvs) {
        // vt (s, t) at each corner, as flipbook's (s, 1 − t).
        let want = match (pos.x as i32, pos.y as i32) {
            (0, 0) => glam::Vec2::new(0.0, 1.0),
            (1, 0) => glam::Vec2::new(1.0, 1.0),
            (1, 1) => glam::Vec2::new(1.0, 0.0),
            _ => glam::Vec2::new(0.25, 0.25),
        };
        assert_eq!(*uv, want, "{pos}");
    }
    // Without vt: no coordinates.
    std::fs::write(&p, "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n").unwrap();
    assert!(Mesh::load_obj(&p).unwrap().uvs.is_empty());
    // One object with vt and one without: none at all (not some vertices' only).
    std::fs::write(
        &p,
        "o a\nv 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nf 1/1 2/2 3/3\n\
         o b\nv 0 0 1\nv 1 0 1\nv 1 1 1\nf 4 5 6\n",
    )
    .unwrap();
    let m = Mesh::load_obj(&p).unwrap();
    assert_eq!(m.triangles.len(), 2);
    assert!(m.uvs.is_empty());
}

#[test]
fn cube_has_side_one() {
    let m = Mesh::cube();
    assert_eq!(m.triangles.len(), 12);
    for p in &m.positions {
        assert_eq!(p.abs(), Vec3::splat(0.5));
    }
}

#[test]
fn obj_without_normals_gets_face_normals_and_bad_files_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("quad.obj");
    std::fs::write(&p, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n").unwrap();
    let m = Mesh::load_obj(&p).unwrap();
    assert_eq!(m.triangles.len(), 2);
    assert!(m.normals.iter().all(|n| *n == Vec3::Z));

    let bad = dir.path().join("bad.obj");
    std::fs::write(&bad, "v 0 0 0\nf 1 2 3\n").unwrap();
    let e = Mesh::load_obj(&bad).unwrap_err().to_string();
    assert!(e.contains("bad.obj"), "{e}");

    let missing = dir.path().join("missing.obj");
    let e = Mesh::load_obj(&missing).unwrap_err().to_string();
    assert!(
        e.contains("missing.obj") && e.contains("cannot read"),
        "{e}"
    );
}
