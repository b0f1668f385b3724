//! CLI tests of `flipbook poses` and the scene loader.

use std::io::Read;
use std::process::Stdio;

use flipbook::{Rbt, Scene, SplineValue};
use glam::{DQuat, DVec3};

use crate::util::{assert_status, flipbook, repo, run, stderr, stdout, tmp, write};

const SCENES: [&str; 6] = [
    "robot-arm",
    "tumbling",
    "flythrough",
    "loop",
    "timing",
    "phantom",
];

/// One CSV row: frame, time, object, translation, rotation.
struct Row {
    frame: u64,
    time: f64,
    object: String,
    t: DVec3,
    q: DQuat,
    s: DVec3,
}

fn parse_csv(text: &str) -> Vec<Row> {
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("frame,time,object,tx,ty,tz,qw,qx,qy,qz,sx,sy,sz")
    );
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            assert_eq!(f.len(), 13, "{l}");
            let n = |i: usize| -> f64 {
                let x: f32 = f[i].parse().unwrap_or_else(|_| panic!("{l}"));
                x as f64
            };
            Row {
                frame: f[0].parse().unwrap(),
                time: f[1].parse().unwrap(),
                object: f[2].to_string(),
                t: DVec3::new(n(3), n(4), n(5)),
                q: DQuat::from_xyzw(n(7), n(8), n(9), n(6)),
                s: DVec3::new(n(10), n(11), n(12)),
            }
        })
        .collect()
}

#[test]
fn every_example_scene_gives_one_row_per_frame_per_object_then_the_camera() {
    for name in SCENES {
        let path = repo(&format!("scenes/{name}.toml"));
        let scene = Scene::load(&path).unwrap();
        let o = run(flipbook(&repo("")).arg("poses").arg(&path));
        assert_status(&o, 0);
        let rows = parse_csv(&stdout(&o));
        let per_frame = scene.objects().len() + 1;
        assert_eq!(
            rows.len() as u64,
            scene.frame_count() * per_frame as u64,
            "{name}"
        );
        let mut world = Vec::new();
        for (i, row) in rows.iter().enumerate() {
            let k = (i / per_frame) as u64;
            let j = i % per_frame;
            assert_eq!(row.frame, k);
            assert_eq!(row.time, scene.frame_time(k), "{name} frame {k}");
            if j == 0 {
                scene.world_poses(row.time, &mut world);
            }
            let (want_name, want) = if j < scene.objects().len() {
                (scene.objects()[j].name.as_str(), world[j])
            } else {
                ("camera", scene.camera_pose(row.time))
            };
            assert_eq!(row.object, want_name);
            // The printed f32 reads back to the f32 of the pose.
            assert_eq!(
                row.t,
                want.t.as_vec3().as_dvec3(),
                "{name} {want_name} frame {k}"
            );
            let wq = want.r;
            assert_eq!(
                [row.q.w, row.q.x, row.q.y, row.q.z],
                [wq.w, wq.x, wq.y, wq.z].map(|x| x as f32 as f64 + 0.0),
                "{name} {want_name} frame {k}"
            );
            assert!((row.q.length() - 1.0).abs() < 1e-6);
        }
    }
}

/// Where a world point lands for the camera: in front of it (z < 0) and inside the frustum.
fn visible(cam: &Rbt, p: DVec3, fov_degrees: f64, aspect: f64) -> bool {
    let c = cam.inverse().apply(p);
    let half = (fov_degrees.to_radians() / 2.0).tan();
    c.z < 0.0 && (c.y / -c.z).abs() < half && (c.x / -c.z).abs() < half * aspect
}

#[test]
fn example_cameras_frame_the_action_and_the_motion_is_smooth() {
    for name in SCENES {
        let scene = Scene::load(&repo(&format!("scenes/{name}.toml"))).unwrap();
        let aspect = scene.render.width as f64 / scene.render.height as f64;
        let mut world = Vec::new();
        let mut prev: Option<Vec<Rbt>> = None;
        for k in 0..scene.frame_count() {
            let t = scene.frame_time(k);
            scene.world_poses(t, &mut world);
            let cam = scene.camera_pose(t);
            let shown: Vec<bool> = scene
                .objects()
                .iter()
                .zip(&world)
                .map(|(o, p)| {
                    o.name == "ground" || visible(&cam, p.t, scene.camera.fov_degrees, aspect)
                })
                .collect();
            let count = shown.iter().filter(|s| **s).count();
            if name == "flythrough" {
                // Flying among the objects, some are behind the eye; most are in view.
                assert!(count * 2 > shown.len(), "{name} frame {k}: {shown:?}");
            } else {
                assert!(count == shown.len(), "{name} frame {k}: {shown:?}");
            }
            // Between frames nothing jumps: no flip the long way round, no teleport.
            let mut now = world.clone();
            now.push(cam);
            if let Some(before) = &prev {
                for (a, b) in before.iter().zip(&now) {
                    let turn = 2.0 * DQuat::distance(a.r, b.r).asin();
                    assert!(turn < 0.6, "{name} frame {k}: turned {turn} rad");
                    assert!((a.t - b.t).length() < 0.6, "{name} frame {k}");
                }
            }
            prev = Some(now);
        }
    }
}

#[test]
fn local_space_gives_parent_relative_poses() {
    let path = repo("scenes/robot-arm.toml");
    let world = parse_csv(&stdout(&run(flipbook(&repo("")).arg("poses").arg(&path))));
    let o = run(flipbook(&repo(""))
        .args(["poses", "--space", "local"])
        .arg(&path));
    assert_status(&o, 0);
    let local = parse_csv(&stdout(&o));
    let upper = |rows: &[Row]| rows.iter().find(|r| r.object == "upper").map(|r| r.t);
    assert_eq!(upper(&local), Some(DVec3::new(0.0, 0.2f32 as f64, 0.0)));
    // The base sits at y = 0.15: the shoulder is 0.2 above it in the world.
    let w = upper(&world).unwrap();
    assert!((w - DVec3::new(0.0, 0.35, 0.0)).length() < 1e-6, "{w}");
}

#[test]
fn closed_form_linear_motion_in_the_csv() {
    let dir = tmp();
    let path = write(
        dir.path(),
        "line.toml",
        "[render]\nfps = 4\n[[object]]\nname = \"a\"\ninterpolation = \"linear\"\nkeys = [\n  { t = 0, translation = [0, 0, 0], rotation = { axis = [0, 1, 0], degrees = 0 } },\n  { t = 1, translation = [4, -2, 8], rotation = { axis = [0, 1, 0], degrees = 90 } },\n]\n",
    );
    let o = run(flipbook(dir.path()).arg("poses").arg(&path));
    assert_status(&o, 0);
    let rows = parse_csv(&stdout(&o));
    assert_eq!(rows.len(), 10);
    for (k, pair) in rows.chunks(2).enumerate() {
        let u = k as f64 / 4.0;
        assert_eq!(pair[0].time, u);
        assert!((pair[0].t - DVec3::new(4.0, -2.0, 8.0) * u).length() < 1e-6);
        let want = DQuat::from_rotation_y(u * std::f64::consts::FRAC_PI_2);
        assert!(DQuat::distance(pair[0].q, want) < 1e-6);
        assert_eq!(pair[1].object, "camera");
        assert_eq!((pair[1].t, pair[1].q), (DVec3::ZERO, DQuat::IDENTITY));
    }
}

#[test]
fn json_has_the_same_rows_as_csv() {
    let path = repo("scenes/loop.toml");
    let csv = parse_csv(&stdout(&run(flipbook(&repo("")).arg("poses").arg(&path))));
    let o = run(flipbook(&repo(""))
        .args(["poses", "--format", "json"])
        .arg(&path));
    assert_status(&o, 0);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("valid JSON");
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), csv.len());
    for (j, c) in rows.iter().zip(&csv) {
        assert_eq!(j["frame"].as_u64(), Some(c.frame));
        assert_eq!(j["time"].as_f64(), Some(c.time));
        assert_eq!(j["object"].as_str(), Some(c.object.as_str()));
        let f = |k: &str| j[k].as_f64().unwrap() as f32 as f64;
        assert_eq!(DVec3::new(f("tx"), f("ty"), f("tz")), c.t);
        assert_eq!(DQuat::from_xyzw(f("qx"), f("qy"), f("qz"), f("qw")), c.q);
    }
}

#[test]
fn names_with_commas_and_quotes_are_quoted() {
    let dir = tmp();
    let path = write(
        dir.path(),
        "names.toml",
        "[[object]]\nname = 'arm, \"left\"'\n",
    );
    let o = run(flipbook(dir.path()).arg("poses").arg(&path));
    assert_status(&o, 0);
    let out = stdout(&o);
    assert!(
        out.contains("0,0,\"arm, \"\"left\"\"\",0,0,0,1,0,0,0,1,1,1\n"),
        "{out}"
    );
}

#[test]
fn a_closed_pipe_is_not_an_error() {
    let dir = tmp();
    let path = write(
        dir.path(),
        "long.toml",
        "[render]\nfps = 1000\nend = 100\n[[object]]\nname = \"a\"\nkeys = [{ t = 0, translation = [0, 0, 0] }, { t = 100, translation = [1, 0, 0] }]\n",
    );
    let mut child = flipbook(dir.path())
        .arg("poses")
        .arg(&path)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 100];
    child.stdout.take().unwrap().read_exact(&mut first).unwrap();
    // The read end is dropped here; the writer gets a broken pipe.
    let out = child.wait_with_output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stderr.is_empty());
}

/// `(scene text, line, column, words of the message)` for scenes that must be refused.
const BROKEN: &[(&str, usize, usize, &str)] = &[
    ("[render\nwidth = 1\n", 1, 8, ""),
    ("[render]\nwidht = 640\n", 2, 1, "unknown field `widht`, expected one of `width`"),
    ("[render]\nwidth = \"big\"\n", 2, 9, "invalid type"),
    ("[render]\nwidth = -5\n", 2, 9, "from 1 to 16384"),
    ("[render]\nwidth = 200000\nheight = 200000\n", 2, 9, "from 1 to 16384"),
    ("[render]\nfps = 0\n", 2, 7, "fps = 0 is out of range"),
    ("[render]\nstart = 3\nend = 1\n", 2, 9, "comes after end"),
    ("[render]\nend = 1e7\n", 2, 7, "too many"),
            ("[render]\nend = 1e15\n", 2, 7, "at most 1e9 seconds"),
    ("[render]\nantialias = 0\n", 2, 13, "from 1 to 16"),
    ("[camera]\nnear = 0\n", 2, 8, "near must be above 0"),
    ("[[object]]\nname = \"a\"\ninterpolation = \"smooth\"\n", 3, 17, "expected one of `step`, `linear`, `catmull-rom`, `bezier`"),
    ("[[object]]\nname = \"a\"\nkeys = [{ t = 0, translation = [1, 2] }]\n", 3, 32, "invalid length 2, expected an array of 3 numbers"),
    ("[[object]]\nname = \"a\"\nkeys = [{ t = 0, translation = [0, nan, 0] }]\n", 3, 32, "not finite"),
    ("[[object]]\nname = \"a\"\nkeys = [\n  { t = 0, translation = [0, 0, 0] },\n  { t = 2, translation = [1, 0, 0] },\n  { t = 1, translation = [2, 0, 0] },\n]\n", 6, 9, "keys[2] has t = 1"),
    ("[[object]]\nname = \"a\"\nkeys = [{ t = 0, rotation = { w = 0, x = 0, y = 0, z = 0 } }]\n", 3, 29, "zero quaternion"),
    ("[[object]]\nname = \"a\"\nkeys = [{ t = 0, rotation = { axis = [0, 0, 0], degrees = 10 } }]\n", 3, 38, "zero vector"),
    ("[[object]]\nname = \"a\"\nends = \"phantom\"\nkeys = [{ t = 0, translation = [0, 0, 0] }, { t = 1, translation = [1, 0, 0] }, { t = 2, translation = [0, 0, 0] }]\n", 3, 8, "at least 4 keys"),
    ("[[object]]\nname = \"a\"\nends = \"cyclic\"\nkeys = [{ t = 0, rotation = { axis = [0, 1, 0], degrees = 0 } }, { t = 1, rotation = { axis = [0, 1, 0], degrees = 90 } }]\n", 4, 86, "close the loop"),
    ("[[object]]\nname = \"a\"\nparent = \"ghost\"\n", 3, 10, "no object is named `ghost`"),
    ("[[object]]\nname = \"a\"\nparent = \"a\"\n", 3, 10, "parents form a loop: a → a"),
    ("[[object]]\nname = \"a\"\n[[object]]\nname = \"a\"\n", 4, 8, "duplicate object name"),
    ("[[object]]\nname = \"camera\"\n", 2, 8, "reserved"),
    ("[[object]]\nname = \"a\"\nmesh = \"missing.obj\"\n", 3, 8, "not found"),
    ("[[object]]\nname = \"a\"\ncolor = \"#12345\"\n", 3, 9, "not a colour"),
    ("[[object]]\nname = \"a\"\nkeys = [{ t = 0, translation = [0, 0, 0], in = { translation = [0, 1, 0] } }]\n", 3, 48, "only by interpolation = \"bezier\""),
];

#[test]
fn broken_scenes_are_refused_with_file_line_column_and_nothing_on_stdout() {
    let dir = tmp();
    let mut bad = Vec::new();
    for (i, &(text, line, col, words)) in BROKEN.iter().enumerate() {
        let name = format!("bad{i}.toml");
        let path = write(dir.path(), &name, text);
        let o = run(flipbook(dir.path()).arg("poses").arg(&path));
        let err = stderr(&o);
        let at = format!("{name}:{line}:{col}: error: ");
        crate::util::assert_no_repeated_clause(&err);
        if o.status.code() != Some(2)
            || !o.stdout.is_empty()
            || !err.contains(&at)
            || !err.contains(words)
            || !err.contains("help:")
        {
            bad.push(format!(
                "{text}\n→ status {:?}, stdout {} bytes, stderr:\n{err}\nwanted {at}…{words}",
                o.status.code(),
                o.stdout.len()
            ));
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n\n"));
}

#[test]
fn a_missing_scene_file_is_an_error() {
    let dir = tmp();
    let o = run(flipbook(dir.path()).args(["poses", "nothere.toml"]));
    assert_status(&o, 2);
    assert!(
        stderr(&o).contains("nothere.toml: cannot read the scene file"),
        "{}",
        stderr(&o)
    );
    assert!(o.stdout.is_empty());
}

#[test]
fn obj_meshes_resolve_against_the_scene_directory() {
    let dir = tmp();
    write(
        dir.path(),
        "models/tri.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    );
    let path = write(
        dir.path(),
        "sub/scene.toml",
        "[[object]]\nname = \"a\"\nmesh = \"../models/tri.obj\"\n[[object]]\nname = \"b\"\nmesh = { obj = \"../models/tri.obj\" }\n",
    );
    let scene = Scene::load(&path).unwrap();
    for o in scene.objects() {
        match &o.mesh {
            flipbook::MeshSpec::Obj(p) => assert!(p.is_file(), "{}", p.display()),
            m => panic!("{m:?}"),
        }
    }
}

/// Keyed scale interpolates like translation and multiplies the static scale; it is not
/// inherited; `--matrix` prints `RBT · S` column-major.
#[test]
fn scale_keys_interpolate_multiply_the_static_scale_and_are_not_inherited() {
    let dir = tmp();
    let path = write(
        dir.path(),
        "scale.toml",
        "[render]\nfps = 4\n\n[[object]]\nname = 'a'\nscale = [2, 1, 1]\ninterpolation = 'linear'\n\
         keys = [{ t = 0, scale = 1, translation = [1, 2, 3] }, { t = 1, scale = [3, 5, 1] }]\n\n\
         [[object]]\nname = 'b'\nparent = 'a'\nkeys = [{ t = 0, translation = [1, 0, 0] }]\n",
    );
    let o = run(flipbook(dir.path()).arg("poses").arg(&path));
    assert_status(&o, 0);
    let rows = parse_csv(&stdout(&o));
    let a: Vec<&Row> = rows.iter().filter(|r| r.object == "a").collect();
    assert_eq!(a.len(), 5);
    for r in &a {
        let u = r.time;
        let keyed = DVec3::ONE.lerp(DVec3::new(3.0, 5.0, 1.0), u);
        assert!(
            (r.s - DVec3::new(2.0, 1.0, 1.0) * keyed).length() < 1e-6,
            "{}: {}",
            r.time,
            r.s
        );
    }
    for r in rows.iter().filter(|r| r.object == "b") {
        assert_eq!(r.s, DVec3::ONE, "scale is not inherited");
        assert_eq!(
            r.t,
            DVec3::new(2.0, 2.0, 3.0),
            "nor applied to the child's translation"
        );
    }
    let o = run(flipbook(dir.path()).args(["poses", "--matrix"]).arg(&path));
    assert_status(&o, 0);
    let text = stdout(&o);
    let line = text.lines().find(|l| l.starts_with("4,1,a,")).unwrap();
    let m: Vec<f64> = line
        .split(',')
        .skip(3)
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(
        m,
        [6., 0., 0., 0., 0., 5., 0., 0., 0., 0., 1., 0., 1., 2., 3., 1.]
    );
}
