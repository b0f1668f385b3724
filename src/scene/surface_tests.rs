//! The loader's surface and camera additions: `fov` keys, patch meshes, `motion_path =
//! "keys"`, arcball keys through a parent.

use std::path::Path;

use glam::{DQuat, DVec3};

use super::{MeshSpec, Scene};
use crate::spline::{Channel, Ends, Interpolation, Key};

fn scene(src: &str) -> Scene {
    Scene::parse(src, Path::new("test.toml")).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn fov_keys_interpolate_like_scalars() {
    let s = scene(
        "[camera]\nfov_degrees = 50\nkeys = [\n  { t = 0, translation = [0, 0, 5], fov = 60 },\n  { t = 1, fov = 30 },\n  { t = 2, fov = 40 },\n  { t = 3, translation = [0, 0, 9], fov = 20 },\n]\n",
    );
    let keys: Vec<Key<f64>> = [(0.0, 60.0), (1.0, 30.0), (2.0, 40.0), (3.0, 20.0)]
        .iter()
        .map(|&(t, v)| Key {
            t,
            value: v,
            inn: None,
            out: None,
        })
        .collect();
    let chan = Channel::new(keys, Interpolation::CatmullRom, Ends::Reflect).unwrap();
    for k in 0..=30 {
        let t = k as f64 / 10.0;
        assert_eq!(s.camera.fov_at(t), chan.eval(t).unwrap(), "t = {t}");
    }
    // The book's Catmull-Rom on evenly spaced keys, by hand, on the middle segment:
    // d_1 = c_1 + (c_2 − c_0)/6, e_1 = c_2 − (c_3 − c_1)/6, Bernstein form at u = ½.
    let (c0, c1, c2, c3) = (60.0, 30.0, 40.0, 20.0);
    let (d, e) = (c1 + (c2 - c0) / 6.0, c2 - (c3 - c1) / 6.0);
    let mid = (c1 + 3.0 * d + 3.0 * e + c2) / 8.0;
    assert!(
        (s.camera.fov_at(1.5) - mid).abs() < 1e-12,
        "{}",
        s.camera.fov_at(1.5)
    );
    // Linear mode: a straight line between keys; the keys' times count for the scene's range.
    let s = scene(
        "[camera]\ninterpolation = \"linear\"\nkeys = [{ t = 0, fov = 60 }, { t = 4, fov = 20 }]\n",
    );
    assert!((s.camera.fov_at(1.0) - 50.0).abs() < 1e-12);
    assert_eq!((s.render.start, s.render.end), (0.0, 4.0));
    // Without fov keys, fov_degrees holds.
    let s = scene("[camera]\nfov_degrees = 33\nkeys = [{ t = 0, translation = [0, 0, 1] }]\n");
    assert_eq!(s.camera.fov_at(0.5), 33.0);
}

#[test]
fn patch_meshes_and_key_paths_load() {
    let pts: Vec<String> = (0..4).map(|k| format!("[{k}, 0, {}]", k % 2)).collect();
    let s = scene(&format!(
        "[[object]]\nname = \"p\"\nmotion_path = \"keys\"\nmesh = {{ patches = [[{}]], degree = [1, 1], subdivisions = 3 }}\n",
        pts.join(", ")
    ));
    let o = &s.objects()[0];
    assert!(o.motion_path && o.motion_handles);
    match &o.mesh {
        MeshSpec::Patches {
            patches,
            subdivisions,
        } => {
            assert_eq!((patches.len(), *subdivisions), (1, 3));
            assert_eq!(patches[0].degrees(), (1, 1));
            assert_eq!(patches[0].point(1, 0), DVec3::new(2.0, 0.0, 0.0));
        }
        other => panic!("{other:?}"),
    }
    let e = Scene::parse(
        "[[object]]\nname = \"p\"\nmotion_path = \"all\"\n",
        Path::new("t.toml"),
    )
    .unwrap_err();
    assert_eq!(e.line, 3, "{e}");
    let e = Scene::parse(
        "[[object]]\nname = \"p\"\nmesh = { shape = \"sphere\", subdivisions = 4 }\n",
        Path::new("t.toml"),
    )
    .unwrap_err();
    assert!(e.message.contains("only to patch meshes"), "{e}");
}

#[test]
fn arcball_keys_of_a_child_turn_it_in_the_world_as_dragged() {
    // The parent is turned 90° about +x; the child's drag (centre → right rim, half a turn
    // about the camera's up = world +y) must turn the child half a turn about world +y.
    let s = scene(
        "[render]\nwidth = 100\nheight = 100\n[[object]]\nname = \"base\"\nkeys = [{ t = 0, rotation = { axis = [1, 0, 0], degrees = 90 } }]\n[[object]]\nname = \"arm\"\nparent = \"base\"\nkeys = [{ t = 0, rotation = { arcball = { from = [50, 50], to = [95, 50] } } }]\n",
    );
    let mut poses = Vec::new();
    s.world_poses(0.0, &mut poses);
    let parent = DQuat::from_axis_angle(DVec3::X, std::f64::consts::FRAC_PI_2);
    let want = DQuat::from_axis_angle(DVec3::Y, std::f64::consts::PI) * parent;
    assert!(
        poses[1].r.dot(want).abs() > 1.0 - 1e-12,
        "{} vs {want}",
        poses[1].r
    );
    // The camera cannot use the arcball.
    let e = Scene::parse(
        "[camera]\nkeys = [{ t = 0, rotation = { arcball = { from = [0, 0], to = [1, 1] } } }]\n",
        Path::new("t.toml"),
    )
    .unwrap_err();
    assert!(e.message.contains("cannot use an arcball"), "{e}");
}
