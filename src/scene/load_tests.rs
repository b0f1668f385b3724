//! Unit tests of the scene loader: the spec's example, defaults, located refusals, rotation
//! forms and parent chains.

use std::path::Path;

use glam::{DQuat, DVec3, Vec3};

use super::keys::euler_rotation;
use super::{BuiltinMesh, MeshSpec, Scene};
use crate::diag::SourceError;

fn parse(src: &str) -> Result<Scene, SourceError> {
    Scene::parse(src, Path::new("test.toml"))
}

/// The error's line, column and message for `src`.
#[track_caller]
fn refuse(src: &str) -> (usize, usize, String) {
    match parse(src) {
        Ok(_) => panic!("accepted:\n{src}"),
        Err(e) => (
            e.line,
            e.column,
            format!("{} / {}", e.message, e.help.unwrap_or_default()),
        ),
    }
}

const SPEC_EXAMPLE: &str = r##"
[render]
width = 640
height = 360
fps = 24
start = 0.0
end = 4.0
background = "#1d1f27"
antialias = 4

[camera]
fov_degrees = 45
near = 0.1
far = 100.0
interpolation = "catmull-rom"
keys = [ { t = 0.0, translation = [0, 1, 6] } ]

[[object]]
name = "base"

[[object]]
name = "arm"
mesh = "cube"
color = "#e07a5f"
scale = [1, 1, 1]
unlit = false
parent = "base"
interpolation = "bezier"
ends = "reflect"
keys = [
  { t = 0.0, translation = [0, 0, 0], rotation = { w = 1, x = 0, y = 0, z = 0 },
out = { translation = [0.5, 1, 0] } },        # d_0, used by "bezier"
  { t = 1.5, rotation = { axis = [0, 1, 0], degrees = 90 } },
  { t = 3.0, translation = [2, 0, 0],
in = { translation = [1.5, 1, 0] } },         # e_0, used by "bezier"
]
"##;

#[test]
fn the_spec_example_loads() {
    let s = parse(SPEC_EXAMPLE).unwrap();
    assert_eq!(
        (s.render.width, s.render.height, s.render.fps),
        (640, 360, 24.0)
    );
    assert_eq!(s.frame_count(), 97);
    assert_eq!(s.objects()[1].parent, Some(0));
    let arm = &s.objects()[1].animation;
    assert_eq!(arm.translation.keys().len(), 2);
    assert_eq!(arm.rotation.keys().len(), 2);
    let seg = arm.translation.segments()[0].bezier;
    assert_eq!(seg.d, DVec3::new(0.5, 1.0, 0.0));
    assert_eq!(seg.e, DVec3::new(1.5, 1.0, 0.0));
    let r = arm.rotation.eval(1.5).unwrap();
    let want = DQuat::from_rotation_y(std::f64::consts::FRAC_PI_2);
    assert!(r.abs_diff_eq(want, 1e-15), "{r}");
    let c = (s.objects()[1].color * 255.0).round();
    assert_eq!(c, Vec3::new(224.0, 122.0, 95.0));
}

#[test]
fn defaults() {
    let s = parse("[[object]]\nname = \"a\"\n").unwrap();
    let r = &s.render;
    assert_eq!((r.width, r.height, r.fps, r.antialias), (640, 360, 24.0, 4));
    assert_eq!((r.start, r.end, s.frame_count()), (0.0, 0.0, 1));
    assert_eq!(r.ambient, 0.15);
    assert_eq!((r.background * 255.0).round(), Vec3::new(29.0, 31.0, 39.0));
    assert_eq!(s.camera.fov_degrees, 45.0);
    assert_eq!((s.camera.near, s.camera.far), (0.1, 100.0));
    let o = &s.objects()[0];
    assert_eq!(o.mesh, MeshSpec::Builtin(BuiltinMesh::Cube));
    assert_eq!((o.color * 255.0).round(), Vec3::splat(204.0));
    assert_eq!(
        (o.scale, o.unlit, o.ks, o.shininess, o.motion_path),
        (DVec3::ONE, false, 0.5, 32.0, false)
    );
    assert_eq!(s.lights.len(), 1);
    assert!((s.lights[0].direction - Vec3::new(-0.5, -1.0, -0.3).normalize()).length() < 1e-7);
    assert_eq!(s.camera_pose(0.0), crate::anim::Rbt::IDENTITY);
}

#[test]
fn start_and_end_default_to_the_key_range() {
    let s = parse(
        "[camera]\nkeys = [{ t = -1, translation = [0, 0, 5] }]\n[[object]]\nname = \"a\"\nkeys = [{ t = 0.5, translation = [0, 0, 0] }, { t = 2, translation = [1, 0, 0] }]\n",
    )
    .unwrap();
    assert_eq!((s.render.start, s.render.end), (-1.0, 2.0));
    assert_eq!(s.frame_count(), 73);
}

#[test]
fn located_refusals() {
    let cases: &[(&str, usize, usize, &str)] = &[
        ("[render]\nwidth = 0\n", 2, 9, "width must be an integer from 1 to 16384"),
        ("[render]\nwidth = 16384\nheight = 16384\n", 3, 10, "at most 67108864"),
        ("[render]\nfps = -1\n", 2, 7, "fps must be above 0"),
        ("[render]\nstart = 2\nend = 1\n", 2, 9, "comes after end"),
        ("[render]\nend = 1e7\n", 2, 7, "too many"),
        ("[render]\nend = 1e15\n", 2, 7, "at most 1e9 seconds"),
        ("[[object]]\nname = \"a\"\nkeys = [{ t = 1, translation = [0, 0, 0] }, { t = 1, translation = [1, 0, 0] }]\n", 3, 51, "keys[1] has t = 1"),
        ("[[object]]\nname = \"a\"\nkeys = [{ t = 0, rotation = { w = 0, x = 0, y = 0, z = 0 } }]\n", 3, 29, "zero quaternion"),
        ("[[object]]\nname = \"a\"\nends = \"phantom\"\nkeys = [{ t = 0, translation = [0, 0, 0] }, { t = 1, translation = [1, 0, 0] }]\n", 3, 8, "at least 4 keys"),
        ("[[object]]\nname = \"a\"\nends = \"cyclic\"\nkeys = [{ t = 0, translation = [0, 0, 0] }, { t = 1, translation = [1, 0, 0] }]\n", 4, 68, "close the loop"),
        ("[[object]]\nname = \"a\"\nparent = \"b\"\n", 3, 10, "no object is named `b`"),
        ("[[object]]\nname = \"a\"\nparent = \"b\"\n[[object]]\nname = \"b\"\nparent = \"a\"\n", 3, 10, "a → b → a"),
        ("[[object]]\nname = \"a\"\n[[object]]\nname = \"a\"\n", 4, 8, "duplicate object name `a` (first used on line 2)"),
        ("[[object]]\nname = \"a\"\nkeys = [{ t = 0, translation = [0, 0, 0], out = { translation = [1, 0, 0] } }]\n", 3, 49, "only by interpolation = \"bezier\""),
        ("[[object]]\nname = \"a\"\nmesh = \"teapot\"\n", 3, 8, "unknown mesh `teapot`"),
        ("[[object]]\nname = \"a\"\nmesh = \"nothere.obj\"\n", 3, 8, "not found"),
        ("[[object]]\nname = \"a\"\nkeys = [{ t = 0 }]\n", 3, 9, "neither translation, rotation nor scale"),
        ("[[object]]\nname = \"a\"\nkeys = [{ t = 0, rotation = { look_at = [0, 0, 0] } }]\n", 3, 29, "sets no translation"),
        ("[[object]]\nname = \"a\"\nscale = 0\n", 3, 9, "non-zero"),
        ("[[object]]\nname = \"a\"\ncolor = [1, 2, 0]\n", 3, 9, "outside [0, 1]"),
        ("[camera]\nfov_degrees = 180\n", 2, 15, "below 180"),
        ("[camera]\nnear = 1\nfar = 0.5\n", 3, 7, "above near"),
        ("[[light]]\ndirection = [0, 0, 0]\n", 2, 13, "zero vector"),
        ("[[object]]\nname = \"a\"\nkeys = [{ t = nan, translation = [0, 0, 0] }]\n", 3, 15, "finite"),
        ("[[object]]\nname = \"a\"\nkeys = [{ t = 0, translation = [0, inf, 0] }]\n", 3, 32, "not finite"),
        ("[rendr]\n", 1, 2, "unknown field `rendr`"),
        ("[[object]]\nname = \"a\"\nends = \"loop\"\n", 3, 8, "expected one of `reflect`, `phantom`, `cyclic`"),
        ("x = [\n", 1, 6, ""),
    ];
    let mut bad = Vec::new();
    for &(src, line, col, text) in cases {
        let (l, c, msg) = refuse(src);
        if (l, c) != (line, col) || !msg.contains(text) {
            let at = src.lines().nth(l - 1).unwrap_or("");
            bad.push(format!(
                "for\n{src}got {l}:{c} (`{at}`): {msg}\nwanted {line}:{col}: …{text}…\n"
            ));
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

#[test]
fn quaternion_components_default_to_zero_and_are_normalised() {
    let s = parse("[[object]]\nname = \"a\"\nkeys = [{ t = 0, rotation = { w = 0, y = 2 } }]\n")
        .unwrap();
    let r = s.objects()[0].animation.rotation.eval(0.0).unwrap();
    assert_eq!(r, DQuat::from_xyzw(0.0, 1.0, 0.0, 0.0));
}

#[test]
fn euler_angles_are_extrinsic_in_the_named_order() {
    let (x, y, z) = (20f64, -35f64, 70f64);
    let q = euler_rotation(DVec3::new(x, y, z), "xyz");
    // Extrinsic x, then y, then z = R_z R_y R_x = glam's intrinsic ZYX.
    let want = DQuat::from_euler(
        glam::EulerRot::ZYX,
        z.to_radians(),
        y.to_radians(),
        x.to_radians(),
    );
    assert!(q.abs_diff_eq(want, 1e-15), "{q} vs {want}");
    let q = euler_rotation(DVec3::new(x, y, z), "zxy");
    let want = DQuat::from_rotation_y(y.to_radians())
        * DQuat::from_rotation_x(x.to_radians())
        * DQuat::from_rotation_z(z.to_radians());
    assert!(q.abs_diff_eq(want, 1e-15), "{q} vs {want}");
    let s = parse("[[object]]\nname = \"a\"\nkeys = [{ t = 0, rotation = { euler = [90, 0, 0], order = \"yzx\" } }]\n").unwrap();
    let r = s.objects()[0].animation.rotation.eval(0.0).unwrap();
    assert!(
        r.abs_diff_eq(DQuat::from_rotation_x(std::f64::consts::FRAC_PI_2), 1e-15),
        "{r}"
    );
}

#[test]
fn look_at_aims_minus_z_at_the_target_with_y_up() {
    let s = parse(
        "[camera]\nkeys = [{ t = 0, translation = [4, 3, 5], rotation = { look_at = [1, 1, -1] } }, { t = 1, translation = [0, 0, 0], rotation = { look_at = [0, 0, -5], up = [1, 0, 0] } }]\n",
    )
    .unwrap();
    let cam = s.camera_pose(0.0);
    let fwd = cam.r * DVec3::NEG_Z;
    let want = (DVec3::new(1.0, 1.0, -1.0) - DVec3::new(4.0, 3.0, 5.0)).normalize();
    assert!((fwd - want).length() < 1e-14, "{fwd} vs {want}");
    // The target lands on the view axis: x = y = 0, z < 0 in camera space.
    let c = cam.inverse().apply(DVec3::new(1.0, 1.0, -1.0));
    assert!(c.x.abs() < 1e-14 && c.y.abs() < 1e-14 && c.z < 0.0, "{c}");
    // Local +y leans toward up (+y here) and stays perpendicular to the view.
    let up = cam.r * DVec3::Y;
    assert!(up.y > 0.0 && up.dot(fwd).abs() < 1e-14, "{up}");
    let cam = s.camera_pose(1.0);
    assert!((cam.r * DVec3::Y - DVec3::X).length() < 1e-14);
    let refuse = |src: &str| parse(src).unwrap_err().message;
    assert!(refuse("[camera]\nkeys = [{ t = 0, translation = [0, 0, 0], rotation = { look_at = [0, 5, 0] } }]\n").contains("parallel"));
    assert!(refuse("[camera]\nkeys = [{ t = 0, translation = [1, 2, 3], rotation = { look_at = [1, 2, 3] } }]\n").contains("no direction"));
}

#[test]
fn world_poses_follow_parent_chains_declared_in_any_order() {
    let s = parse(
        r#"
[[object]]
name = "hand"
parent = "arm"
keys = [{ t = 0, translation = [0, 1, 0] }]
[[object]]
name = "arm"
parent = "base"
keys = [{ t = 0, translation = [1, 0, 0], rotation = { axis = [0, 0, 1], degrees = 90 } }]
[[object]]
name = "base"
keys = [{ t = 0, translation = [0, 0, 2] }]
"#,
    )
    .unwrap();
    let mut out = Vec::new();
    s.world_poses(0.0, &mut out);
    // hand: base ∘ arm ∘ hand applied to the origin = (0,0,2) + (1,0,0) + Rz(90°)(0,1,0).
    let p = out[0].apply(DVec3::ZERO);
    let want = DVec3::new(0.0, 0.0, 2.0) + DVec3::new(1.0, 0.0, 0.0) + DVec3::new(-1.0, 0.0, 0.0);
    assert!((p - want).length() < 1e-12, "{p}");
    assert!((out[1].apply(DVec3::ZERO) - DVec3::new(1.0, 0.0, 2.0)).length() < 1e-12);
}
