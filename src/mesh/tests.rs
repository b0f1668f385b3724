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
    assert_eq!(m.positions.len(), 482);
    assert_eq!(m.triangles.len(), 960);
    for (p, n) in m.positions.iter().zip(&m.normals) {
        assert!((p.length() - 0.5).abs() < 1e-6, "{p}");
        assert!((*n - *p * 2.0).length() < 1e-6);
    }
    // v(1, 0) = ½ (sin(π/16), cos(π/16), 0); v(1, 8) at θ = π/2: z = −½ sin(π/16).
    let a = std::f32::consts::PI / 16.0;
    assert!((m.positions[1] - Vec3::new(0.5 * a.sin(), 0.5 * a.cos(), 0.0)).length() < 1e-6);
    assert!((m.positions[9].z + 0.5 * a.sin()).abs() < 1e-6);
    // Top cap fan first: (pole, v(1,0), v(1,1)).
    assert_eq!(m.triangles[0], [0, 1, 2]);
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
