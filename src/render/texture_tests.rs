//! Textured TOML objects rendered where every pixel's texel is known in closed form: an
//! orthographic camera square on a face of side 2 that exactly fills an 8 × 8 frame, one
//! sample at each pixel centre, so pixel `(px, py)` reads UV `((px + ½)/8, (py + ½)/8)` and,
//! with the nearest filter on a 4 × 4 image, texel `(⌊px/2⌋, ⌊py/2⌋)`.

use super::{RenderError, RenderOptions, Renderer};
use crate::scene::Scene;

/// Texel `(i, j)` of the 4 × 4 test image: every texel different, every byte even.
fn texel(i: u32, j: u32) -> [u8; 3] {
    [
        40 + 50 * i as u8,
        40 + 50 * j as u8,
        200 - 20 * (i + j) as u8,
    ]
}

fn write_texture(dir: &std::path::Path) {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, 4, 4);
    enc.set_color(png::ColorType::Rgb);
    let mut w = enc.write_header().unwrap();
    let data: Vec<u8> = (0..4)
        .flat_map(|j| (0..4).flat_map(move |i| texel(i, j)))
        .collect();
    w.write_image_data(&data).unwrap();
    drop(w);
    std::fs::write(dir.join("t.png"), out).unwrap();
}

/// The 8 × 8 frame of `object` (an `[[object]]` body) seen from `eye` with `up`.
fn frame(render: &str, object: &str, eye: [f32; 3], up: [f32; 3]) -> Vec<[u8; 3]> {
    let dir = tempfile::tempdir().unwrap();
    write_texture(dir.path());
    let src = format!(
        "[render]\nwidth = 8\nheight = 8\nantialias = 1\nbackground = \"#000000\"\n{render}\n\
         [camera]\nprojection = \"orthographic\"\nymag = 1\n\
         keys = [{{ t = 0, translation = {eye:?}, rotation = {{ look_at = [0, 0, 0], up = {up:?} }} }}]\n\
         [[object]]\nname = \"o\"\n{object}\n"
    );
    let path = dir.path().join("s.toml");
    std::fs::write(&path, &src).unwrap();
    let scene = Scene::parse(&src, &path).unwrap();
    let img = Renderer::new(&scene, &RenderOptions::default())
        .unwrap()
        .render_frame(0);
    img.to_rgb8_pixels()
        .chunks_exact(3)
        .map(|p| [p[0], p[1], p[2]])
        .collect()
}

#[track_caller]
fn assert_frame(got: &[[u8; 3]], want: impl Fn(u32, u32) -> [u8; 3], what: &str) {
    for py in 0..8 {
        for px in 0..8 {
            assert_eq!(
                got[(py * 8 + px) as usize],
                want(px, py),
                "{what}: pixel ({px}, {py})"
            );
        }
    }
}

const UNLIT: &str =
    "unlit = true\ncolor = \"#ffffff\"\ntexture = \"t.png\"\ntexture_filter = \"nearest\"";

#[test]
fn every_cube_face_shows_the_image_upright_and_unmirrored() {
    // Eye and up for each face, seen head-on from outside: the sides with +y up, the top with
    // −z up, the bottom with +z up (the layout the README documents).
    let views = [
        ("+z", [0.0, 0.0, 5.0], [0.0, 1.0, 0.0]),
        ("−z", [0.0, 0.0, -5.0], [0.0, 1.0, 0.0]),
        ("+x", [5.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ("−x", [-5.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ("+y", [0.0, 5.0, 0.0], [0.0, 0.0, -1.0]),
        ("−y", [0.0, -5.0, 0.0], [0.0, 0.0, 1.0]),
    ];
    for (face, eye, up) in views {
        let got = frame("", &format!("mesh = \"cube\"\nscale = 2\n{UNLIT}"), eye, up);
        assert_frame(&got, |px, py| texel(px / 2, py / 2), face);
    }
}

#[test]
fn plane_uv_scale_repeats_and_colour_multiplies() {
    let top = ([0.0, 5.0, 0.0], [0.0, 0.0, -1.0]);
    let got = frame(
        "",
        &format!("mesh = \"plane\"\nscale = 2\n{UNLIT}"),
        top.0,
        top.1,
    );
    assert_frame(&got, |px, py| texel(px / 2, py / 2), "plane");
    // uv_scale 2, repeat: u' = (px + ½)/4, texel px mod 4 (and the same in v).
    let got = frame(
        "",
        &format!("mesh = \"plane\"\nscale = 2\n{UNLIT}\nuv_scale = 2"),
        top.0,
        top.1,
    );
    assert_frame(&got, |px, py| texel(px % 4, py % 4), "uv_scale 2");
    // [2, 1] with clamp: u' = (px + ½)/4 clamps to the last column past u' = 1.
    let got = frame(
        "",
        &format!(
            "mesh = \"plane\"\nscale = 2\n{UNLIT}\nuv_scale = [2, 1]\ntexture_wrap = \"clamp\""
        ),
        top.0,
        top.1,
    );
    assert_frame(&got, |px, py| texel(px.min(3), py / 2), "clamp");
    // The texture multiplies the object's colour: ½ grey halves every (even) byte.
    let got = frame(
        "",
        &format!("mesh = \"plane\"\nscale = 2\n{UNLIT}\ncolor = [0.5, 0.5, 0.5]")
            .replace("color = \"#ffffff\"\n", ""),
        top.0,
        top.1,
    );
    assert_frame(
        &got,
        |px, py| texel(px / 2, py / 2).map(|b| b / 2),
        "colour × texture",
    );
}

#[test]
fn srgb_scenes_decode_texels_and_encode_the_frame() {
    // Decoded from sRGB, unlit, encoded again: the texel's own bytes. Were the texels taken
    // as stored in an sRGB scene, the encode would brighten them.
    let top = ([0.0, 5.0, 0.0], [0.0, 0.0, -1.0]);
    let got = frame(
        "color = \"srgb\"",
        &format!("mesh = \"plane\"\nscale = 2\n{UNLIT}"),
        top.0,
        top.1,
    );
    assert_frame(&got, |px, py| texel(px / 2, py / 2), "srgb");
}

#[test]
fn lit_texels_scale_the_lit_colour() {
    // Diffuse and ambient only (ks = 0): colour = albedo · (ambient + N·L), so a textured
    // pixel is the untextured one times the texel, up to rounding.
    let top = ([0.0, 5.0, 0.0], [0.0, 0.0, -1.0]);
    let body = "mesh = \"plane\"\nscale = 2\nks = 0\ncolor = [0.8, 0.8, 0.8]";
    let plain = frame("", body, top.0, top.1);
    let tex = frame(
        "",
        &format!("{body}\ntexture = \"t.png\"\ntexture_filter = \"nearest\""),
        top.0,
        top.1,
    );
    for py in 0..8 {
        for px in 0..8 {
            let (p, t) = (plain[py * 8 + px], tex[py * 8 + px]);
            let k = texel(px as u32 / 2, py as u32 / 2);
            for c in 0..3 {
                let want = f32::from(p[c]) * f32::from(k[c]) / 255.0;
                assert!(
                    (f32::from(t[c]) - want).abs() <= 1.0,
                    "pixel ({px}, {py}) channel {c}: {} vs {want}",
                    t[c]
                );
            }
        }
    }
}

#[test]
fn an_obj_without_vt_is_refused_at_the_texture_value() {
    let dir = tempfile::tempdir().unwrap();
    write_texture(dir.path());
    std::fs::write(
        dir.path().join("tri.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    )
    .unwrap();
    let src = "[[object]]\nname = \"tri\"\nmesh = \"tri.obj\"\ntexture = \"t.png\"\n";
    let path = dir.path().join("s.toml");
    let scene = Scene::parse(src, &path).unwrap();
    let Err(e) = Renderer::new(&scene, &RenderOptions::default()) else {
        panic!("a texture on a mesh without coordinates rendered");
    };
    assert!(matches!(
        e,
        RenderError::NoTexCoords {
            line: 4,
            column: 11,
            ..
        }
    ));
    let msg = e.to_string();
    assert!(
        msg.contains("s.toml:4:11: error:") && msg.contains("tri.obj"),
        "{msg}"
    );
    assert!(msg.contains("vt"), "{msg}");
}
