//! Rasterizer tests against closed-form answers: exact pixel sets, the fill rule, depth,
//! near-plane clipping, perspective-correct interpolation, exact colours.

use glam::{DMat4, DVec3, DVec4, Vec3};
use proptest::prelude::*;

use super::*;

const W: u32 = 16;
const H: u32 = 12;

fn viewport(w: u32, h: u32, samples: u32) -> Viewport {
    Viewport {
        width: w,
        height: h,
        near: 0.1,
        far: 100.0,
        orthographic: false,
        pattern: SamplePattern::new(samples).unwrap(),
    }
}

/// A vertex at pixel position `(x, y)` (y down), distance `w` in front of the eye.
fn px_vertex(x: f64, y: f64, w: f64, vw: u32, vh: u32) -> Vertex {
    let xn = 2.0 * x / f64::from(vw) - 1.0;
    let yn = 1.0 - 2.0 * y / f64::from(vh);
    Vertex::new(DVec4::new(xn * w, yn * w, 0.0, w), Vec3::ZERO, Vec3::Z)
}

fn unlit(color: Vec3) -> Material {
    Material::flat(color, 0.5, 32.0, true)
}

/// A draw list of pixel-space triangles `(points, w)`, triangle `i` with material `i`,
/// drawn two-sided so that the winding of the test data does not matter.
fn pixel_tris(tris: &[([(f64, f64); 3], f64)], vw: u32, vh: u32) -> DrawList {
    let mut d = DrawList::default();
    for (i, (pts, w)) in tris.iter().enumerate() {
        let base = d.vertices.len() as u32;
        for &(x, y) in pts {
            d.vertices.push(px_vertex(x, y, *w, vw, vh));
        }
        d.triangles.push(Triangle {
            v: [base, base + 1, base + 2],
            material: i as u32,
            cull_back: false,
        });
        d.materials.push(unlit(Vec3::splat(i as f32 / 255.0)));
    }
    d
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> [[(f64, f64); 3]; 2] {
    [
        [(x0, y0), (x0, y1), (x1, y1)],
        [(x0, y0), (x1, y1), (x1, y0)],
    ]
}

fn covered_pixels(ids: &[u32], w: u32) -> Vec<(u32, u32)> {
    ids.iter()
        .enumerate()
        .filter(|(_, &id)| id != BACKGROUND)
        .map(|(i, _)| (i as u32 % w, i as u32 / w))
        .collect()
}

#[test]
fn axis_aligned_rectangle_covers_exactly_the_centres_inside_top_left() {
    // Edges pass exactly through pixel centres: the left and top ones are in, the right and
    // bottom ones out.
    let [a, b] = rect(2.5, 1.5, 6.5, 4.5);
    let mut d = pixel_tris(&[(a, 1.0), (b, 1.0)], W, H);
    let ids = visibility(&mut d, &viewport(W, H, 1));
    let want: Vec<(u32, u32)> = (1..4).flat_map(|y| (2..6).map(move |x| (x, y))).collect();
    let mut got = covered_pixels(&ids, W);
    got.sort_by_key(|&(x, y)| (y, x));
    assert_eq!(got, want);

    // Edges between centres.
    let [a, b] = rect(0.2, 0.7, 3.9, 11.6);
    let mut d = pixel_tris(&[(a, 1.0), (b, 1.0)], W, H);
    let ids = visibility(&mut d, &viewport(W, H, 1));
    let want: Vec<(u32, u32)> = (1..12).flat_map(|y| (0..4).map(move |x| (x, y))).collect();
    let mut got = covered_pixels(&ids, W);
    got.sort_by_key(|&(x, y)| (y, x));
    assert_eq!(got, want);
}

#[test]
fn triangle_covers_exactly_the_centres_inside() {
    // Vertices on a quarter-pixel grid and no centre on an edge: the exact set is the
    // centres with all three cross products positive (exact in f64).
    let pts = [(1.25, 1.25), (13.75, 3.25), (4.25, 10.75)];
    let mut d = pixel_tris(&[(pts, 1.0)], W, H);
    let ids = visibility(&mut d, &viewport(W, H, 1));
    let cross = |a: (f64, f64), b: (f64, f64), p: (f64, f64)| {
        (b.0 - a.0) * (p.1 - a.1) - (b.1 - a.1) * (p.0 - a.0)
    };
    let mut want = Vec::new();
    for y in 0..H {
        for x in 0..W {
            let p = (f64::from(x) + 0.5, f64::from(y) + 0.5);
            let e = [
                cross(pts[0], pts[1], p),
                cross(pts[1], pts[2], p),
                cross(pts[2], pts[0], p),
            ];
            assert!(
                e.iter().all(|&e| e != 0.0),
                "test data puts a centre on an edge"
            );
            if e.iter().all(|&e| e > 0.0) {
                want.push((x, y));
            }
        }
    }
    assert!(want.len() > 30);
    assert_eq!(covered_pixels(&ids, W), want);
}

/// How many triangles of `tris` cover each sample, each rasterized on its own.
fn coverage_counts(tris: &[[(f64, f64); 3]], vp: &Viewport) -> Vec<u32> {
    let mut counts = vec![0u32; (vp.width * vp.height) as usize * vp.pattern.len()];
    for t in tris {
        let mut d = pixel_tris(&[(*t, 1.0)], vp.width, vp.height);
        for (c, id) in counts.iter_mut().zip(visibility(&mut d, vp)) {
            *c += u32::from(id != BACKGROUND);
        }
    }
    counts
}

/// A fan around `centre` through `rim` (in angular order, closed): every sample strictly
/// inside the polygon is covered exactly once, none twice, none outside.
fn check_fan(centre: (f64, f64), rim: &[(f64, f64)], samples: u32) {
    let vp = viewport(W, H, samples);
    let tris: Vec<_> = (0..rim.len())
        .map(|i| [centre, rim[i], rim[(i + 1) % rim.len()]])
        .collect();
    let counts = coverage_counts(&tris, &vp);
    let n = vp.pattern.len();
    for (i, &c) in counts.iter().enumerate() {
        let (pix, k) = (i / n, i % n);
        let (ox, oy) = vp.pattern.offset(k);
        let p = (
            (pix as u32 % W) as f64 + f64::from(ox),
            (pix as u32 / W) as f64 + f64::from(oy),
        );
        assert!(c <= 1, "sample {p:?} covered {c} times");
        // Distance of p to each triangle's edges, positive inside (the fan may be star-shaped,
        // not convex, so each triangle is tested on its own).
        let margin = |t: &[(f64, f64); 3]| {
            let orient = ((t[1].0 - t[0].0) * (t[2].1 - t[0].1)
                - (t[1].1 - t[0].1) * (t[2].0 - t[0].0))
                .signum();
            (0..3)
                .map(|j| {
                    let (a, b) = (t[j], t[(j + 1) % 3]);
                    let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
                    orient * ((b.0 - a.0) * (p.1 - a.1) - (b.1 - a.1) * (p.0 - a.0)) / len
                })
                .fold(f64::INFINITY, f64::min)
        };
        let inside = tris.iter().any(|t| margin(t) > 1e-3);
        let outside = tris.iter().all(|t| margin(t) < -1e-3);
        if inside {
            assert_eq!(c, 1, "sample {p:?} inside the fan is not covered");
        }
        if outside {
            assert_eq!(c, 0, "sample {p:?} outside the fan is covered");
        }
    }
}

#[test]
fn fan_covers_each_sample_exactly_once() {
    // Centre on a pixel centre; spokes along rows, columns and diagonals through centres.
    let c = (8.5, 6.5);
    let rim = [
        (14.5, 6.5),
        (13.5, 1.5),
        (8.5, 0.5),
        (3.5, 1.5),
        (1.5, 6.5),
        (3.5, 11.5),
        (8.5, 11.5),
        (14.5, 11.5),
    ];
    for s in [1, 4, 5] {
        check_fan(c, &rim, s);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn random_fans_cover_each_sample_at_most_once(
        cx in 4.0f64..12.0, cy in 3.0f64..9.0,
        radii in proptest::collection::vec(1.0f64..9.0, 5..9),
        phase in 0.0f64..1.0,
        samples in prop::sample::select(vec![1u32, 2, 4, 8]),
    ) {
        // Snap to the 1/4 px grid so that many samples lie exactly on shared edges.
        let q = |v: f64| (v * 4.0).round() / 4.0;
        let n = radii.len();
        let rim: Vec<(f64, f64)> = radii.iter().enumerate().map(|(i, r)| {
            let a = std::f64::consts::TAU * (i as f64 + phase) / n as f64;
            (q(cx + r * a.cos()), q(cy + r * a.sin()))
        }).collect();
        check_fan((q(cx), q(cy)), &rim, samples);
    }
}

#[test]
fn nearer_triangle_wins_whatever_the_order() {
    let big = [(0.0, 0.0), (0.0, 12.0), (16.0, 0.0)];
    let small = [(2.0, 2.0), (2.0, 8.0), (8.0, 2.0)];
    for (first, second) in [((big, 5.0), (small, 2.0)), ((small, 2.0), (big, 5.0))] {
        let mut d = pixel_tris(&[first, second], W, H);
        let small_id = if first.1 == 2.0 { 0 } else { 1 };
        let ids = visibility(&mut d, &viewport(W, H, 1));
        // Pixel (3, 3) is inside both: the small, nearer one wins.
        assert_eq!(ids[(3 * W + 3) as usize], small_id);
        assert_eq!(ids[(1 + W) as usize], 1 - small_id);
    }
}

/// Eye-space points through an OpenGL projection (fov 45°, the spec's ray formula).
fn eye_list(tris: &[[DVec3; 3]], vp: &Viewport, fov: f64, cull: bool) -> DrawList {
    let proj = DMat4::perspective_rh_gl(
        fov.to_radians(),
        f64::from(vp.width) / f64::from(vp.height),
        vp.near,
        vp.far,
    );
    let mut d = DrawList::default();
    for (i, t) in tris.iter().enumerate() {
        let base = d.vertices.len() as u32;
        for p in t {
            d.vertices
                .push(Vertex::new(proj * p.extend(1.0), p.as_vec3(), Vec3::Y));
        }
        d.triangles.push(Triangle {
            v: [base, base + 1, base + 2],
            material: i as u32,
            cull_back: cull,
        });
        d.materials.push(unlit(Vec3::ONE));
    }
    d
}

/// The spec's camera ray of pixel `(px, py)`.
fn ray(px: u32, py: u32, vp: &Viewport, fov: f64) -> DVec3 {
    let t = (fov.to_radians() / 2.0).tan();
    let aspect = f64::from(vp.width) / f64::from(vp.height);
    let xn = 2.0 * (f64::from(px) + 0.5) / f64::from(vp.width) - 1.0;
    let yn = 1.0 - 2.0 * (f64::from(py) + 0.5) / f64::from(vp.height);
    DVec3::new(xn * t * aspect, yn * t, -1.0)
}

#[test]
fn floor_crossing_the_camera_plane_renders_its_visible_part_only() {
    // A floor y = −1 from z = +6 (behind the eye) to z = −30, x in [−8, 8]: two triangles,
    // each with vertices behind the camera.
    let (x0, x1, zb, zf) = (-8.0, 8.0, 6.0, -30.0);
    let p = |x: f64, z: f64| DVec3::new(x, -1.0, z);
    let tris = [
        [p(x0, zb), p(x1, zb), p(x1, zf)],
        [p(x0, zb), p(x1, zf), p(x0, zf)],
    ];
    let vp = viewport(64, 36, 1);
    let mut d = eye_list(&tris, &vp, 45.0, true);
    let ids = visibility(&mut d, &vp);
    let mut checked = 0;
    for py in 0..vp.height {
        for px in 0..vp.width {
            let r = ray(px, py, &vp, 45.0);
            let got = ids[(py * vp.width + px) as usize] != BACKGROUND;
            // Ray–plane: t = −1 / r.y (r.y < 0), hit = t·r.
            let want = if r.y < 0.0 {
                let hit = r * (-1.0 / r.y);
                let margin = (hit.x - x0).min(x1 - hit.x).min(hit.z - zf);
                if margin.abs() < 1e-2 {
                    continue; // on the outline: either answer is right
                }
                margin > 0.0
            } else {
                false
            };
            checked += 1;
            assert_eq!(got, want, "pixel ({px}, {py})");
        }
    }
    assert!(checked > 2000);
}

#[test]
fn back_faces_are_culled_on_closed_meshes_and_drawn_on_open_ones() {
    // Counter-clockwise with y up is front: seen on screen (y down) it is clockwise.
    let front = [
        DVec3::new(-1.0, -1.0, -3.0),
        DVec3::new(1.0, -1.0, -3.0),
        DVec3::new(0.0, 1.0, -3.0),
    ];
    let back = [front[0], front[2], front[1]];
    let vp = viewport(16, 12, 1);
    let count = |t: [DVec3; 3], cull: bool| {
        let mut d = eye_list(&[t], &vp, 45.0, cull);
        visibility(&mut d, &vp)
            .iter()
            .filter(|&&i| i != BACKGROUND)
            .count()
    };
    let n = count(front, true);
    assert!(n > 10);
    assert_eq!(count(back, true), 0);
    assert_eq!(count(back, false), n);
}

#[test]
fn attributes_are_perspective_correct_on_a_tilted_plane() {
    // Plane through (0, 0, −4) with normal (0, 0.6, 0.8), seen at a slant: world position at
    // every pixel centre equals the spec ray's intersection with the plane.
    let n = DVec3::new(0.0, 0.6, 0.8);
    let c = n.dot(DVec3::new(0.0, 0.0, -4.0));
    // Two big triangles on the plane: points (x, y, z) with z = (c − 0.6 y)/0.8.
    let on = |x: f64, y: f64| DVec3::new(x, y, (c - 0.6 * y) / 0.8);
    let tris = [
        [on(-6.0, -3.0), on(6.0, -3.0), on(6.0, 2.5)],
        [on(-6.0, -3.0), on(6.0, 2.5), on(-6.0, 2.5)],
    ];
    let vp = viewport(48, 32, 1);
    let mut d = eye_list(&tris, &vp, 60.0, false);
    let world = world_at_centres(&mut d, &vp);
    let mut worst: f64 = 0.0;
    let mut hits = 0;
    for py in 0..vp.height {
        for px in 0..vp.width {
            if let Some(p) = world[(py * vp.width + px) as usize] {
                let r = ray(px, py, &vp, 60.0);
                let want = r * (c / n.dot(r));
                worst = worst.max((p.as_dvec3() - want).length() / want.length());
                hits += 1;
            }
        }
    }
    assert!(hits > 600, "{hits}");
    // Affine (screen-linear) interpolation is off by several per cent here.
    assert!(worst < 2e-5, "worst relative error {worst}");
}

#[test]
fn unlit_colour_is_written_unchanged() {
    let orange = Vec3::new(1.0, 128.0 / 255.0, 0.0);
    for samples in [1, 4, 16] {
        let [a, b] = rect(-1.0, -1.0, 20.0, 20.0);
        let mut d = pixel_tris(&[(a, 1.0), (b, 1.0)], W, H);
        for m in &mut d.materials {
            *m = unlit(orange);
        }
        let sh = Shading {
            eye: Vec3::ZERO,
            ambient: 0.15,
            lights: vec![],
            background: Vec3::ZERO,
            srgb: false,
        };
        let img = rasterize(&mut d, &viewport(W, H, samples), &sh);
        assert!(
            img.pixels.chunks(3).all(|p| p == [0xff, 0x80, 0x00]),
            "{samples} spp"
        );
    }
}

#[test]
fn half_covered_pixels_average_their_samples() {
    // The 4× rotated grid has sample x offsets 3/8, 7/8, 1/8, 5/8 (any y order): an edge at x = 4.5 leaves
    // two of pixel 4's samples inside. Colour 1 over background 0.2 → (1 + 0.2)/2.
    let [a, b] = rect(-1.0, -1.0, 4.5, 20.0);
    let mut d = pixel_tris(&[(a, 1.0), (b, 1.0)], W, H);
    for m in &mut d.materials {
        *m = unlit(Vec3::ONE);
    }
    let sh = Shading {
        eye: Vec3::ZERO,
        ambient: 0.15,
        lights: vec![],
        background: Vec3::splat(0.2),
        srgb: false,
    };
    let img = rasterize(&mut d, &viewport(W, H, 4), &sh);
    let px = |x: usize| img.pixels[3 * x];
    assert_eq!(px(3), 255);
    assert_eq!(px(4), (255.0f32 * 0.6).round() as u8);
    assert_eq!(px(5), (255.0f32 * 0.2).round() as u8);
}

#[test]
fn lit_pixel_matches_blinn_phong_by_hand() {
    // A wall z = −5 facing the eye (normal +z), W1's sphere albedo, ks 0.5, shininess 32.
    let vp = viewport(32, 18, 1);
    let z = -5.0;
    let p = |x: f64, y: f64| DVec3::new(x, y, z);
    let tris = [
        [p(-9.0, -9.0), p(9.0, -9.0), p(9.0, 9.0)],
        [p(-9.0, -9.0), p(9.0, 9.0), p(-9.0, 9.0)],
    ];
    let mut d = eye_list(&tris, &vp, 45.0, true);
    for v in &mut d.vertices {
        v.normal = Vec3::Z;
    }
    let albedo = Vec3::new(0.85, 0.35, 0.25);
    for m in &mut d.materials {
        *m = Material::flat(albedo, 0.5, 32.0, false);
    }
    // A light from behind the eye, so that the highlight falls on the wall.
    let l = -DVec3::new(-0.2, -0.3, -1.0).normalize();
    let sh = Shading {
        eye: Vec3::ZERO,
        ambient: 0.15,
        lights: vec![PunctualLight::directional(-l.as_vec3(), Vec3::ONE)],
        background: Vec3::ZERO,
        srgb: false,
    };
    let img = rasterize(&mut d, &vp, &sh);
    let mut specular_seen = false;
    for (px, py) in [(3, 2), (16, 9), (25, 14), (30, 1)] {
        let r = ray(px, py, &vp, 45.0);
        let hit = r * (z / r.z);
        let n = DVec3::Z;
        let v = (-hit).normalize();
        let h = (l + v).normalize();
        let ndl = n.dot(l).max(0.0);
        let spec = if ndl > 0.0 {
            0.5 * n.dot(h).max(0.0).powi(32)
        } else {
            0.0
        };
        specular_seen |= spec > 0.01;
        let a = albedo.as_dvec3();
        let want = (a * 0.15 + a * ndl + DVec3::splat(spec)).clamp(DVec3::ZERO, DVec3::ONE) * 255.0;
        let o = ((py * vp.width + px) * 3) as usize;
        for ch in 0..3 {
            let got = f64::from(img.pixels[o + ch]);
            assert!(
                (got - want[ch]).abs() <= 0.5 + 1e-3,
                "pixel ({px}, {py}) channel {ch}: got {got}, want {:.3}",
                want[ch]
            );
        }
    }
    assert!(specular_seen, "the test should exercise the specular term");
}

#[test]
fn sample_patterns_are_centred_and_one_per_row_and_column() {
    assert_eq!(SamplePattern::new(1).unwrap().offset(0), (0.5, 0.5));
    assert!(SamplePattern::new(0).is_none() && SamplePattern::new(17).is_none());
    for n in 1..=16u32 {
        let p = SamplePattern::new(n).unwrap();
        assert_eq!(p.len(), n as usize);
        let (mut sx, mut sy) = (0.0f64, 0.0f64);
        let mut xs = Vec::new();
        let mut ys = Vec::new();
        for k in 0..p.len() {
            let (x, y) = p.offset(k);
            assert!(x > 0.0 && x < 1.0 && y > 0.0 && y < 1.0);
            sx += f64::from(x);
            sy += f64::from(y);
            xs.push((x * 4096.0) as i32);
            ys.push((y * 4096.0) as i32);
        }
        assert!((sx / f64::from(n) - 0.5).abs() < 1e-3, "{n}: mean x {sx}");
        assert!((sy / f64::from(n) - 0.5).abs() < 1e-3, "{n}: mean y {sy}");
        xs.sort_unstable();
        ys.sort_unstable();
        xs.dedup();
        ys.dedup();
        assert_eq!(xs.len(), n as usize, "{n}: two samples share a column");
        assert_eq!(ys.len(), n as usize, "{n}: two samples share a row");
    }
}

#[test]
fn triangles_far_outside_the_guard_band_are_clipped_not_wrapped() {
    // A triangle spanning ±1000 NDC widths still covers exactly the whole image.
    let vp = viewport(W, H, 1);
    let big = [
        (-20000.0, -20000.0),
        (-20000.0, 40000.0),
        (40000.0, -20000.0),
    ];
    let mut d = pixel_tris(&[(big, 1.0)], W, H);
    let ids = visibility(&mut d, &vp);
    assert!(ids.iter().all(|&i| i == 0));
}

/// A thread's kept buffers (module `reuse`) change no byte: a frame rendered after another
/// frame gave back its set-ups, bins and draw list, and after a stale pixel buffer of its
/// size (every byte 0xAB) was given back, equals the frame rendered on a fresh thread, and
/// it did reuse the buffers.
#[test]
fn frames_rendered_in_kept_buffers_equal_fresh_ones() {
    let (w, h) = (40, 36);
    let vp = viewport(w, h, 4);
    let sh = Shading {
        eye: Vec3::new(0.0, 0.0, 5.0),
        ambient: 0.2,
        lights: vec![PunctualLight::directional(
            Vec3::new(-0.3, -1.0, -0.5),
            Vec3::ONE,
        )],
        background: Vec3::new(0.2, 0.3, 0.4),
        srgb: false,
    };
    let [a, b] = rect(3.0, 2.0, 29.5, 20.0);
    let frame = [
        (a, 5.0),
        (b, 5.0),
        ([(20.0, 4.0), (38.0, 30.0), (6.0, 33.0)], 3.0),
    ];
    let other = [([(0.0, 0.0), (40.0, 0.0), (0.0, 36.0)], 2.0); 40];
    std::thread::spawn(move || {
        let fresh = rasterize(&mut pixel_tris(&frame, w, h), &vp, &sh);
        // Another frame's set-ups, bins and draw list kept by this thread.
        let mut d = pixel_tris(&other, w, h);
        let _ = rasterize(&mut d, &vp, &sh);
        let kept = d.vertices.capacity();
        d.recycle();
        // A stale pixel buffer of the frame's size.
        let stale = vec![0xAB; fresh.pixels.len()];
        let stale_at = stale.as_ptr();
        recycle_image(crate::output::Image {
            pixels: stale,
            ..fresh.clone()
        });
        let src = pixel_tris(&frame, w, h);
        let mut d = DrawList::reusing(0, 0, src.materials.clone(), src.textures.clone());
        assert!(d.vertices.capacity() >= kept, "the kept vertex buffer");
        d.vertices.extend_from_slice(&src.vertices);
        d.triangles.extend_from_slice(&src.triangles);
        let again = rasterize(&mut d, &vp, &sh);
        assert_eq!(again.pixels.as_ptr(), stale_at, "the kept pixel buffer");
        assert!(again.pixels == fresh.pixels, "same bytes");
    })
    .join()
    .unwrap();
}
