//! The geometry of the built-in meshes: all centred on the origin, counter-clockwise seen
//! from outside.
//!
//! Every shape has texture coordinates, laid out so that the image is upright and not
//! mirrored seen from outside: `u` runs to the viewer's right and `v` down (`(0, 0)` is the
//! image's top-left corner). Where a closed surface is wrapped (the sphere's, cylinder's,
//! cone's and torus's seams, the poles), vertices are duplicated so that each copy has its
//! own coordinate; the duplicates have the same positions and normals as the original, so
//! an untextured object renders exactly as without them.

use std::f32::consts::PI;

use glam::{Quat, Vec2, Vec3};

use super::Mesh;

impl Mesh {
    pub(super) fn push_quad(&mut self, corners: [Vec3; 4], normal: Vec3, uvs: [Vec2; 4]) {
        let base = self.positions.len() as u32;
        self.positions.extend_from_slice(&corners);
        self.normals.extend_from_slice(&[normal; 4]);
        self.uvs.extend_from_slice(&uvs);
        self.triangles.push([base, base + 1, base + 2]);
        self.triangles.push([base, base + 2, base + 3]);
    }

    /// Cube of side 1, flat faces: 24 vertices, 12 triangles, each face split along the
    /// same diagonal as the W1 benchmark's reference geometry (peers render the same
    /// triangles).
    ///
    /// Each face carries the whole image, `0 … 1` in `u` and `v`, upright seen from outside:
    /// the four side faces with the image's top at `+y`, the top face (`+y`) with it toward
    /// `−z`, the bottom face (`−y`) toward `+z`. With `U` that "image up" and `n` the face's
    /// normal, `u = ½ + (U × n)·p` and `v = ½ − U·p` for a corner `p`.
    #[must_use]
    pub fn cube() -> Mesh {
        let mut m = Mesh::empty(true);
        let faces: [([f32; 3], [[f32; 3]; 4]); 6] = [
            (
                [1., 0., 0.],
                [[1., -1., -1.], [1., 1., -1.], [1., 1., 1.], [1., -1., 1.]],
            ),
            (
                [-1., 0., 0.],
                [
                    [-1., -1., 1.],
                    [-1., 1., 1.],
                    [-1., 1., -1.],
                    [-1., -1., -1.],
                ],
            ),
            (
                [0., 1., 0.],
                [[-1., 1., -1.], [-1., 1., 1.], [1., 1., 1.], [1., 1., -1.]],
            ),
            (
                [0., -1., 0.],
                [
                    [-1., -1., 1.],
                    [-1., -1., -1.],
                    [1., -1., -1.],
                    [1., -1., 1.],
                ],
            ),
            (
                [0., 0., 1.],
                [[-1., -1., 1.], [1., -1., 1.], [1., 1., 1.], [-1., 1., 1.]],
            ),
            (
                [0., 0., -1.],
                [
                    [1., -1., -1.],
                    [-1., -1., -1.],
                    [-1., 1., -1.],
                    [1., 1., -1.],
                ],
            ),
        ];
        for (n, c) in faces {
            let n = Vec3::from(n);
            let up = match n.y {
                0.0 => Vec3::Y,
                y if y > 0.0 => Vec3::NEG_Z,
                _ => Vec3::Z,
            };
            let right = up.cross(n);
            let c = c.map(|p| Vec3::from(p) * 0.5);
            let uv = c.map(|p| Vec2::new(0.5 + right.dot(p), 0.5 - up.dot(p)));
            m.push_quad(c, n, uv);
        }
        m
    }

    /// UV sphere of radius 0.5 (the W1 benchmark's construction): poles `(0, ±½, 0)`, rings `r = 1 … N−1` of
    /// `S` vertices `p = ½ (sin φ cos θ, cos φ, −sin φ sin θ)`, `φ = π r/N`, `θ = 2π s/S`;
    /// cap fans `(pole, v(1,s), v(1,s+1))` and `(pole, v(N−1,s+1), v(N−1,s))`, quads
    /// `v(r,s) v(r+1,s) v(r+1,s+1) v(r,s+1)` split (0,1,2) (0,2,3); smooth normals `p/R`.
    /// `2S + 2S(N−2)` triangles (960 for 32 × 16). `segments ≥ 3`, `rings ≥ 2` (clamped).
    ///
    /// Texture coordinates are longitude and latitude: `u = s/S` (`θ/2π`, so `u = 0` and 1
    /// meet at the seam in the `+x` half of the xy plane), `v = r/N` (`φ/π`: 0 at the north
    /// pole `+y`, 1 at the south pole). Each ring has `S + 1` vertices (`s = S` repeats
    /// `s = 0` with `u = 1`), and each pole `S` vertices, one per cap triangle, at
    /// `u = (s + ½)/S`: `S + (S + 1)(N − 1) + S` vertices (559 for 32 × 16).
    #[must_use]
    pub fn sphere(segments: u32, rings: u32) -> Mesh {
        let (s_n, r_n) = (segments.max(3), rings.max(2));
        let mut m = Mesh::empty(true);
        let dir = |r: u32, s: u32| {
            // f64 for the angles, as the reference does, then rounded once.
            let phi = std::f64::consts::PI * f64::from(r) / f64::from(r_n);
            let th = 2.0 * std::f64::consts::PI * f64::from(s % s_n) / f64::from(s_n);
            glam::DVec3::new(phi.sin() * th.cos(), phi.cos(), -phi.sin() * th.sin()).as_vec3()
        };
        let (fs, fr) = (s_n as f32, r_n as f32);
        // S copies of a pole at height y, one per cap triangle, at its middle longitude.
        let pole = |m: &mut Mesh, y: f32, v: f32| {
            for s in 0..s_n {
                m.positions.push(Vec3::new(0.0, y, 0.0));
                m.normals.push(Vec3::new(0.0, y.signum(), 0.0));
                m.uvs.push(Vec2::new((s as f32 + 0.5) / fs, v));
            }
        };
        pole(&mut m, 0.5, 0.0);
        for r in 1..r_n {
            for s in 0..=s_n {
                let d = dir(r, s);
                m.positions.push(d * 0.5);
                m.normals.push(d.normalize());
                m.uvs.push(Vec2::new(s as f32 / fs, r as f32 / fr));
            }
        }
        let bottom = m.positions.len() as u32;
        pole(&mut m, -0.5, 1.0);
        let v = |r: u32, s: u32| s_n + (r - 1) * (s_n + 1) + s;
        for s in 0..s_n {
            m.triangles.push([s, v(1, s), v(1, s + 1)]);
            m.triangles
                .push([bottom + s, v(r_n - 1, s + 1), v(r_n - 1, s)]);
            for r in 1..r_n - 1 {
                let (a, b, c, d) = (v(r, s), v(r + 1, s), v(r + 1, s + 1), v(r, s + 1));
                m.triangles.push([a, b, c]);
                m.triangles.push([a, c, d]);
            }
        }
        m
    }

    /// 1 × 1 square in the xz plane, normal `+y`, two-sided. The image covers it once,
    /// upright seen from above with its top toward `−z`: `u = x + ½`, `v = z + ½`.
    #[must_use]
    pub fn plane() -> Mesh {
        let mut m = Mesh::empty(false);
        let corners = [
            Vec3::new(-0.5, 0.0, -0.5),
            Vec3::new(-0.5, 0.0, 0.5),
            Vec3::new(0.5, 0.0, 0.5),
            Vec3::new(0.5, 0.0, -0.5),
        ];
        m.push_quad(
            corners,
            Vec3::Y,
            corners.map(|p| Vec2::new(p.x + 0.5, p.z + 0.5)),
        );
        m
    }

    /// A ring of `segments` points of radius `r` at height `y`: `(r cos θ, y, −r sin θ)`.
    fn ring(r: f32, y: f32, segments: u32) -> impl Iterator<Item = (Vec3, Vec3)> {
        (0..segments).map(move |s| {
            let th = 2.0 * PI * s as f32 / segments as f32;
            let d = Vec3::new(th.cos(), 0.0, -th.sin());
            (Vec3::new(r * d.x, y, r * d.z), d)
        })
    }

    /// A flat disc cap at height `y` facing `+y` (`up`) or `−y`. Texture coordinates are
    /// the disc seen from outside inscribed in the image: `u = ½ + x/2r`, `v = ½ + z/2r` on
    /// a top cap (its image's top toward `−z`, as the plane's), `v = ½ − z/2r` on a bottom
    /// cap (toward `+z`).
    fn cap(&mut self, r: f32, y: f32, segments: u32, up: bool) {
        let n = if up { Vec3::Y } else { Vec3::NEG_Y };
        let vz = if up { 0.5 / r } else { -0.5 / r };
        let centre = self.positions.len() as u32;
        self.positions.push(Vec3::new(0.0, y, 0.0));
        self.normals.push(n);
        self.uvs.push(Vec2::splat(0.5));
        for (p, _) in Mesh::ring(r, y, segments) {
            self.positions.push(p);
            self.normals.push(n);
            self.uvs
                .push(Vec2::new(0.5 + p.x * (0.5 / r), 0.5 + p.z * vz));
        }
        for s in 0..segments {
            let a = centre + 1 + s;
            let b = centre + 1 + (s + 1) % segments;
            // The ring runs counter-clockwise seen from +y.
            self.triangles
                .push(if up { [centre, a, b] } else { [centre, b, a] });
        }
    }

    /// Cylinder of radius 0.5 and height 1 along `y`, smooth sides, flat caps.
    ///
    /// The side is wrapped once by the image: `u = θ/2π` (`s/segments`, `θ` counter-clockwise
    /// seen from `+y` from the `+x` axis, the seam there with `S + 1` vertices a ring),
    /// `v = ½ − y` (the image's top at the top). The caps as in `Mesh::cap`.
    #[must_use]
    pub fn cylinder(segments: u32) -> Mesh {
        let n = segments.max(3);
        let mut m = Mesh::empty(true);
        let ring: Vec<(Vec3, Vec3)> = Mesh::ring(0.5, -0.5, n).collect();
        for s in 0..=n {
            let (p, d) = ring[(s % n) as usize];
            let u = s as f32 / n as f32;
            m.positions.push(p);
            m.normals.push(d);
            m.uvs.push(Vec2::new(u, 1.0));
            m.positions.push(p + Vec3::Y);
            m.normals.push(d);
            m.uvs.push(Vec2::new(u, 0.0));
        }
        for s in 0..n {
            let (b0, t0) = (2 * s, 2 * s + 1);
            let (b1, t1) = (2 * (s + 1), 2 * (s + 1) + 1);
            m.triangles.push([b0, b1, t1]);
            m.triangles.push([b0, t1, t0]);
        }
        m.cap(0.5, 0.5, n, true);
        m.cap(0.5, -0.5, n, false);
        m
    }

    /// Cone: base radius 0.5 at `y = −½`, apex at `y = +½`; smooth sides (one apex vertex
    /// per segment, normal at the segment's middle angle), flat base.
    ///
    /// The side as the cylinder's: `u = θ/2π` (the base ring has `S + 1` vertices, the seam
    /// at `+x`), `v = ½ − y` (the apex at the image's top edge, each apex vertex at its
    /// segment's middle, `u = (s + ½)/S`). The base as in `Mesh::cap`.
    #[must_use]
    pub fn cone(segments: u32) -> Mesh {
        let n = segments.max(3);
        let mut m = Mesh::empty(true);
        // Side normal for radius ½ over height 1: (cos θ, ½, −sin θ), normalised.
        let side = |th: f32| Vec3::new(th.cos(), 0.5, -th.sin()).normalize();
        for s in 0..=n {
            let th = 2.0 * PI * (s % n) as f32 / n as f32;
            m.positions
                .push(Vec3::new(0.5 * th.cos(), -0.5, -0.5 * th.sin()));
            m.normals.push(side(th));
            m.uvs.push(Vec2::new(s as f32 / n as f32, 1.0));
        }
        for s in 0..n {
            let th = 2.0 * PI * (s as f32 + 0.5) / n as f32;
            m.positions.push(Vec3::new(0.0, 0.5, 0.0));
            m.normals.push(side(th));
            m.uvs.push(Vec2::new((s as f32 + 0.5) / n as f32, 0.0));
        }
        for s in 0..n {
            m.triangles.push([s, s + 1, n + 1 + s]);
        }
        m.cap(0.5, -0.5, n, false);
        m
    }

    /// Torus in the xz plane: ring radius `major`, tube radius `minor`; `segments` around the
    /// ring, `rings` around the tube; smooth normals.
    ///
    /// The image wraps once each way: `u = i/segments` around the ring (counter-clockwise
    /// seen from `+y`, from `+x`), `v = 1 − j/rings` around the tube, where the tube angle
    /// `2πj/rings` starts at the outer equator and climbs over the top: so `v` runs down the
    /// outside from 0 at the outer equator, under the bottom, up the inside and over the top
    /// back to 1. Both seams are duplicated: `(segments + 1) × (rings + 1)` vertices.
    #[must_use]
    pub fn torus(major: f32, minor: f32, segments: u32, rings: u32) -> Mesh {
        let (nu, nv) = (segments.max(3), rings.max(3));
        let mut m = Mesh::empty(true);
        for i in 0..=nu {
            let u = 2.0 * PI * (i % nu) as f32 / nu as f32;
            for j in 0..=nv {
                let v = 2.0 * PI * (j % nv) as f32 / nv as f32;
                let n = Vec3::new(v.cos() * u.cos(), v.sin(), -v.cos() * u.sin());
                let c = Vec3::new(major * u.cos(), 0.0, -major * u.sin());
                m.positions.push(c + minor * n);
                m.normals.push(n);
                m.uvs
                    .push(Vec2::new(i as f32 / nu as f32, 1.0 - j as f32 / nv as f32));
            }
        }
        let idx = |i: u32, j: u32| i * (nv + 1) + j;
        for i in 0..nu {
            for j in 0..nv {
                let (a, b, c, d) = (idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1));
                m.triangles.push([a, b, c]);
                m.triangles.push([a, c, d]);
            }
        }
        m
    }

    /// Appends `other` scaled by `s`, rotated by `r` and moved by `t`, in palette colour `part`.
    fn append(&mut self, other: &Mesh, s: Vec3, r: Quat, t: Vec3, part: u8) {
        let base = self.positions.len() as u32;
        self.positions
            .extend(other.positions.iter().map(|&p| t + r * (s * p)));
        self.normals
            .extend(other.normals.iter().map(|&n| (r * (n / s)).normalize()));
        self.triangles
            .extend(other.triangles.iter().map(|t| t.map(|i| i + base)));
        self.uvs.extend_from_slice(&other.uvs);
        self.tri_palette
            .extend(std::iter::repeat_n(part, other.triangles.len()));
    }

    /// An axes gizmo: arrows of length 1 along `+x` (red), `+y` (green), `+z` (blue), and a
    /// small grey cube at the origin. Each part keeps its own shape's texture coordinates
    /// (a cylinder shaft, a cone head, the cube).
    #[must_use]
    pub fn axes() -> Mesh {
        let mut m = Mesh::empty(true);
        m.palette = vec![
            Vec3::new(0.90, 0.20, 0.20),
            Vec3::new(0.30, 0.80, 0.30),
            Vec3::new(0.25, 0.45, 0.95),
            Vec3::new(0.75, 0.75, 0.75),
        ];
        let shaft = Mesh::cylinder(16);
        let head = Mesh::cone(16);
        let rotations = [
            Quat::from_rotation_z(-PI / 2.0), // +y → +x
            Quat::IDENTITY,
            Quat::from_rotation_x(PI / 2.0), // +y → +z
        ];
        for (part, r) in rotations.into_iter().enumerate() {
            let part = part as u8;
            m.append(
                &shaft,
                Vec3::new(0.04, 0.8, 0.04),
                r,
                r * Vec3::new(0.0, 0.4, 0.0),
                part,
            );
            m.append(
                &head,
                Vec3::new(0.12, 0.2, 0.12),
                r,
                r * Vec3::new(0.0, 0.9, 0.0),
                part,
            );
        }
        m.append(
            &Mesh::cube(),
            Vec3::splat(0.1),
            Quat::IDENTITY,
            Vec3::ZERO,
            3,
        );
        m
    }
}
