//! Textured TOML objects through the real binary: the textured W1 variant, and every bad
//! texture refused with exit 2 at the scene's line and column before anything is written.

use std::fs;

use crate::util::{assert_status, flipbook, repo, run, stderr, tmp, write};

/// The scene's lines that are not comments or blank, with the texture keys removed.
fn body_without_textures(text: &str) -> Vec<&str> {
    text.lines()
        .map(|l| l.split('#').next().unwrap().trim_end())
        .filter(|l| !l.is_empty())
        .filter(|l| !l.starts_with("texture =") && !l.starts_with("uv_scale ="))
        .collect()
}

#[test]
fn textured_w1_is_w1_with_textures_on_the_ground_and_cubes() {
    let plain = fs::read_to_string(repo("scenes/bench-w1.toml")).unwrap();
    let textured = fs::read_to_string(repo("scenes/bench-w1-textured.toml")).unwrap();
    assert_eq!(
        body_without_textures(&textured),
        body_without_textures(&plain)
    );
    // The ground and the 25 cubes, nothing else.
    let objects: Vec<&str> = textured.split("[[object]]").skip(1).collect();
    assert_eq!(objects.len(), 51);
    for o in objects {
        let textured = o.contains("texture = \"assets/checker.png\"");
        let wanted = o.contains("name = \"ground\"") || o.contains("name = \"cube_");
        assert_eq!(textured, wanted, "{o}");
    }
    // It renders, and the checker shows: the textured frame differs from W1's.
    let t = tmp();
    for (scene, out) in [
        ("bench-w1.toml", "plain"),
        ("bench-w1-textured.toml", "tex"),
    ] {
        let o = run(flipbook(t.path())
            .arg("render")
            .arg(repo(&format!("scenes/{scene}")))
            .args(["-o", out, "--frames", "0", "--size", "160x90", "-q"]));
        assert_status(&o, 0);
    }
    let a = fs::read(t.path().join("plain/frame_0000.png")).unwrap();
    let b = fs::read(t.path().join("tex/frame_0000.png")).unwrap();
    assert_ne!(a, b);
}

const SCENE: &str = "[render]\nwidth = 16\nheight = 16\n\n[camera]\nkeys = [{ t = 0, translation = [0, 0, 3] }]\n\n[[object]]\nname = \"box\"\nmesh = \"MESH\"\ntexture = \"TEX\"\n";

#[test]
fn bad_textures_exit_2_at_the_texture_value_and_write_nothing() {
    let t = tmp();
    write(t.path(), "junk.png", "not an image");
    // A PNG signature and a cut-off header.
    fs::write(
        t.path().join("cut.png"),
        b"\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\0",
    )
    .unwrap();
    write(t.path(), "tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    let ok_png = repo("scenes/assets/checker.png");
    let ok = ok_png.to_str().unwrap();
    for (mesh, tex, says) in [
        (
            "cube",
            "missing.png",
            "texture file `missing.png` cannot be read",
        ),
        ("cube", "junk.png", "neither PNG nor JPEG"),
        ("cube", "cut.png", "PNG image cannot be decoded"),
        ("tri.obj", ok, "has no texture coordinates"),
    ] {
        let src = SCENE.replace("MESH", mesh).replace("TEX", tex);
        let scene = write(t.path(), "s.toml", &src);
        for cmd in ["render", "check"] {
            let mut c = flipbook(t.path());
            c.arg(cmd).arg(&scene);
            if cmd == "render" {
                c.args(["-o", "out"]);
            } else {
                c.args(["--golden", "gold"]);
            }
            let o = run(&mut c);
            assert_status(&o, 2);
            let err = stderr(&o);
            assert!(err.contains("s.toml:11:11: error:"), "{cmd} {tex}: {err}");
            assert!(err.contains(says), "{cmd} {tex}: {err}");
            assert!(!err.contains("panicked"), "{err}");
            assert!(!t.path().join("out").exists() && !t.path().join("gold").exists());
        }
    }
}
