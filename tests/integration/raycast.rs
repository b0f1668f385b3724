//! Conformance with the rendering rules: unlit cubes at one sample a pixel, rendered by
//! the real binary, against an independent ray caster written from the spec alone (the kind
//! of check the external tests make). The ray caster shares no code with flipbook: poses are
//! composed by hand from the scene's numbers, each cube is a slab test in its own frame, and
//! the ray of pixel `(px, py)` is the spec's
//! `(x_n · tan(fov/2) · aspect, y_n · tan(fov/2), −1)`.

use glam::{DMat3, DQuat, DVec3};

use crate::util::*;

/// One unlit box: world pose (`t`, `r`), static scale, colour.
struct BoxObj {
    t: DVec3,
    r: DQuat,
    s: DVec3,
    color: [u8; 3],
}

/// The rotation whose local −z points along `dir` and whose local +y leans toward `up`.
fn look_rotation(dir: DVec3, up: DVec3) -> DQuat {
    let f = dir.normalize();
    let x = f.cross(up).normalize();
    let y = x.cross(f);
    DQuat::from_mat3(&DMat3::from_cols(x, y, -f))
}

/// Nearest hit of the ray `o + s·d` (s > 0) with the unit cube of `b`, as the ray parameter.
fn hit(b: &BoxObj, o: DVec3, d: DVec3) -> Option<f64> {
    let inv = b.r.conjugate();
    let lo = inv * (o - b.t) / b.s;
    let ld = inv * d / b.s;
    let (mut t0, mut t1) = (f64::NEG_INFINITY, f64::INFINITY);
    for a in 0..3 {
        let (p, v) = (lo[a], ld[a]);
        if v.abs() < 1e-300 {
            if p.abs() > 0.5 {
                return None;
            }
            continue;
        }
        let (mut ta, mut tb) = ((-0.5 - p) / v, (0.5 - p) / v);
        if ta > tb {
            std::mem::swap(&mut ta, &mut tb);
        }
        t0 = t0.max(ta);
        t1 = t1.min(tb);
    }
    (t0 <= t1 && t0 > 0.0).then_some(t0)
}

#[test]
fn unlit_boxes_match_an_independent_ray_caster_pixel_for_pixel() {
    compare_with_ray_caster(DVec3::new(1.5, 2.0, 6.0), DVec3::new(0.0, 0.4, 0.0), None);
}

/// The eye stands on the floor box, low, between the objects: the floor's triangles cross
/// the camera plane (rendering.md: "renders its visible part, never wraps around").
#[test]
fn geometry_crossing_the_camera_plane_matches_the_ray_caster() {
    compare_with_ray_caster(
        DVec3::new(0.3, 0.35, 1.6),
        DVec3::new(-0.5, 0.6, -2.0),
        None,
    );
}

/// An orthographic camera (`projection = "orthographic"`, `ymag`): parallel rays from the
/// image plane, `origin = eye + R (x_n · ymag · aspect, y_n · ymag, 0)`, direction `R (0, 0, −1)`.
#[test]
fn orthographic_camera_matches_the_ray_caster() {
    compare_with_ray_caster(
        DVec3::new(2.5, 3.0, 6.0),
        DVec3::new(0.0, 0.4, 0.0),
        Some(1.7),
    );
}

fn compare_with_ray_caster(eye: DVec3, target: DVec3, ymag: Option<f64>) {
    let (w, h, fov) = (160u32, 90u32, 50.0f64);
    let projection = match ymag {
        Some(y) => format!("projection = \"orthographic\"\nymag = {y}"),
        None => String::new(),
    };
    let scene = format!(
        r##"
[render]
width = {w}
height = {h}
antialias = 1
background = "#000000"

[camera]
fov_degrees = {fov}
{projection}
keys = [{{ t = 0, translation = [{}, {}, {}], rotation = {{ look_at = [{}, {}, {}] }} }}]

[[object]]
name = "floor"
mesh = "cube"
unlit = true
color = "#204060"
scale = [8, 0.2, 8]
keys = [{{ t = 0, translation = [0, -0.1, 0] }}]

[[object]]
name = "base"
mesh = "cube"
unlit = true
color = "#ff8000"
scale = [1.2, 0.6, 0.8]
keys = [{{ t = 0, translation = [-0.8, 0.5, 0.3], rotation = {{ axis = [0, 1, 0], degrees = 35 }} }}]

[[object]]
name = "arm"
parent = "base"
mesh = "cube"
unlit = true
color = "#30c050"
scale = [0.3, 1.5, 0.3]
keys = [{{ t = 0, translation = [0.4, 1.0, 0], rotation = {{ axis = [1, 0.5, 0.2], degrees = -40 }} }}]

[[object]]
name = "tilted"
mesh = "cube"
unlit = true
color = "#e0e0ff"
scale = 0.9
keys = [{{ t = 0, translation = [1.4, 0.8, -0.6], rotation = {{ w = 0.8, x = 0.3, y = -0.4, z = 0.33 }} }}]
"##,
        eye.x, eye.y, eye.z, target.x, target.y, target.z
    );
    let dir = tmp();
    write(dir.path(), "s.toml", &scene);
    let o = run(flipbook(dir.path()).args(["render", "s.toml", "-o", "out", "-q"]));
    assert_status(&o, 0);
    let img = image::open(dir.path().join("out/frame_0000.png"))
        .unwrap()
        .to_rgb8();
    assert_eq!(img.dimensions(), (w, h));

    // The same scene, composed by hand.
    let base_r = DQuat::from_axis_angle(DVec3::Y, 35f64.to_radians());
    let base_t = DVec3::new(-0.8, 0.5, 0.3);
    let arm_r = DQuat::from_axis_angle(DVec3::new(1.0, 0.5, 0.2).normalize(), -40f64.to_radians());
    let arm_t = DVec3::new(0.4, 1.0, 0.0);
    let boxes = [
        BoxObj {
            t: DVec3::new(0.0, -0.1, 0.0),
            r: DQuat::IDENTITY,
            s: DVec3::new(8.0, 0.2, 8.0),
            color: [0x20, 0x40, 0x60],
        },
        BoxObj {
            t: base_t,
            r: base_r,
            s: DVec3::new(1.2, 0.6, 0.8),
            color: [0xff, 0x80, 0x00],
        },
        BoxObj {
            // world = parent ∘ local; the parent's scale is not inherited.
            t: base_t + base_r * arm_t,
            r: base_r * arm_r,
            s: DVec3::new(0.3, 1.5, 0.3),
            color: [0x30, 0xc0, 0x50],
        },
        BoxObj {
            t: DVec3::new(1.4, 0.8, -0.6),
            r: DQuat::from_xyzw(0.3, -0.4, 0.33, 0.8).normalize(),
            s: DVec3::splat(0.9),
            color: [0xe0, 0xe0, 0xff],
        },
    ];
    let cam_r = look_rotation(target - eye, DVec3::Y);
    let tan = (fov.to_radians() / 2.0).tan();
    let aspect = f64::from(w) / f64::from(h);
    // What the ray through image point (x, y) (in pixels, y down) sees.
    let cast = |x: f64, y: f64| -> [u8; 3] {
        let xn = 2.0 * x / f64::from(w) - 1.0;
        let yn = 1.0 - 2.0 * y / f64::from(h);
        let (o, d) = match ymag {
            Some(m) => (
                eye + cam_r * DVec3::new(xn * m * aspect, yn * m, 0.0),
                cam_r * DVec3::new(0.0, 0.0, -1.0),
            ),
            None => (eye, cam_r * DVec3::new(xn * tan * aspect, yn * tan, -1.0)),
        };
        let mut best: Option<(f64, [u8; 3])> = None;
        for b in &boxes {
            if let Some(s) = hit(b, o, d) {
                if best.is_none_or(|(bs, _)| s < bs) {
                    best = Some((s, b.color));
                }
            }
        }
        best.map_or([0, 0, 0], |(_, c)| c)
    };

    let (mut exact, mut on_edges) = (0usize, 0usize);
    let mut wrong = Vec::new();
    for py in 0..h {
        for px in 0..w {
            let (cx, cy) = (f64::from(px) + 0.5, f64::from(py) + 0.5);
            let want = cast(cx, cy);
            let got = img.get_pixel(px, py).0;
            if got == want {
                exact += 1;
                continue;
            }
            // A sample within 1/100 px of an edge may go either way (vertices snap to a
            // sub-pixel grid); anything else is an error.
            let e = 0.01;
            let near: Vec<[u8; 3]> = [(-e, 0.0), (e, 0.0), (0.0, -e), (0.0, e)]
                .iter()
                .map(|&(dx, dy)| cast(cx + dx, cy + dy))
                .collect();
            if near.contains(&got) {
                on_edges += 1;
            } else {
                wrong.push((px, py, got, want));
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "{} pixels differ from the ray caster away from any edge, e.g. {:?}",
        wrong.len(),
        &wrong[..wrong.len().min(8)]
    );
    // Every colour appears, and the edge allowance stays an allowance.
    for b in &boxes {
        assert!(
            img.pixels().any(|p| p.0 == b.color),
            "colour {:?} missing",
            b.color
        );
    }
    assert!(
        on_edges * 200 < exact,
        "{on_edges} edge pixels vs {exact} exact"
    );
}
