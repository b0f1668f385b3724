//! Colour handling of TOML scenes: `[render] color = "srgb"` decodes the scene's colours,
//! lights linearly and encodes the frame; the default writes colours as stored.

use std::path::Path;

use flipbook::{RenderOptions, Renderer, Scene};

/// A white cube filling an 8 × 4 view, lit only by `ambient = 0.5` (the light is black).
fn scene(color: &str) -> String {
    format!(
        r##"
[render]
width = 8
height = 4
antialias = 1
ambient = 0.5
background = "#808080"
{color}

[camera]
keys = [ {{ t = 0, translation = [0, 0, 5] }} ]

[[light]]
direction = [0, 0, -1]
color = "#000000"

[[object]]
name = "wall"
mesh = "cube"
color = "#ffffff"
scale = [4, 4, 4]
keys = [ {{ t = 0, translation = [0, 0, 0] }} ]
"##
    )
}

fn centre_and_corner(src: &str) -> ([u8; 3], [u8; 3]) {
    let s = Scene::parse(src, Path::new("colour.toml")).unwrap();
    let r = Renderer::new(&s, &RenderOptions::default()).unwrap();
    let img = r.render_frame(0);
    let px = |x: usize, y: usize| {
        let i = (y * 8 + x) * 3;
        [img.pixels[i], img.pixels[i + 1], img.pixels[i + 2]]
    };
    (px(4, 2), px(0, 0))
}

#[test]
fn srgb_colour_handling_lights_linear_values() {
    // As stored: white · 0.5 = 0.5 → 128. sRGB: linear 1 · 0.5 → encoded 0.735 → 188.
    let (stored, _) = centre_and_corner(&scene(""));
    assert_eq!(stored, [128; 3]);
    let (explicit, _) = centre_and_corner(&scene("color = \"stored\""));
    assert_eq!(explicit, [128; 3]);
    let (srgb, _) = centre_and_corner(&scene("color = \"srgb\""));
    assert_eq!(srgb, [188; 3]);
}

#[test]
fn srgb_background_round_trips() {
    // The background is decoded and encoded again: the same byte (here a view past the
    // cube's edge: the cube scaled down to nothing).
    let src =
        scene("color = \"srgb\"").replace("scale = [4, 4, 4]", "scale = [0.001, 0.001, 0.001]");
    let (_, corner) = centre_and_corner(&src);
    assert_eq!(corner, [0x80; 3]);
}

#[test]
fn unknown_colour_handling_is_refused_with_its_line() {
    let e = Scene::parse(&scene("color = \"gamma\""), Path::new("colour.toml")).unwrap_err();
    assert_eq!(e.line, 8, "{e}");
    assert!(e.to_string().contains("\"stored\""), "{e}");
}
