//! `texture =` on objects: the sampler and scale it sets, the colour space its image is read
//! in, one decoded copy per file, and every refusal at its value.

use std::path::Path;
use std::sync::Arc;

use glam::Vec2;

use crate::diag::SourceError;
use crate::scene::Scene;
use crate::texture::{srgb_to_linear, Filter, Sampler, Wrap};

/// A PNG of `w × h` RGBA texels `f(x, y)`.
fn png(w: u32, h: u32, f: impl Fn(u32, u32) -> [u8; 4]) -> Vec<u8> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, w, h);
    enc.set_color(png::ColorType::Rgba);
    let mut wr = enc.write_header().unwrap();
    let f = &f;
    let data: Vec<u8> = (0..h)
        .flat_map(|y| (0..w).flat_map(move |x| f(x, y)))
        .collect();
    wr.write_image_data(&data).unwrap();
    drop(wr);
    out
}

/// A directory with `tex.png` (2 × 1: bytes 128 and 64) and the scene `body` in `s.toml`.
fn scene(body: &str) -> (tempfile::TempDir, Result<Scene, SourceError>) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("tex.png"),
        png(2, 1, |x, _| {
            let k = if x == 0 { 128 } else { 64 };
            [k, k, k, 255]
        }),
    )
    .unwrap();
    let path = dir.path().join("s.toml");
    std::fs::write(&path, body).unwrap();
    let s = Scene::parse(body, &path);
    (dir, s)
}

fn nearest() -> Sampler {
    Sampler {
        wrap_s: Wrap::Repeat,
        wrap_t: Wrap::Repeat,
        mag: Filter::Nearest,
        min: Filter::Nearest,
        mip: None,
    }
}

#[test]
fn texture_keys_set_the_sampler_and_scale() {
    let (_d, s) = scene(
        "[[object]]\nname = \"a\"\ntexture = \"tex.png\"\n\
         [[object]]\nname = \"b\"\nmesh = \"plane\"\ntexture = \"tex.png\"\nuv_scale = [2, 0.5]\n\
         texture_filter = \"nearest\"\ntexture_wrap = \"clamp\"\n\
         [[object]]\nname = \"c\"\ntexture = \"tex.png\"\nuv_scale = 3\n\
         texture_filter = \"bilinear\"\ntexture_wrap = \"mirror\"\n",
    );
    let s = s.unwrap();
    let [a, b, c] = [0, 1, 2].map(|i| s.objects()[i].texture.clone().unwrap());
    assert_eq!(
        a.sampler,
        Sampler::default(),
        "trilinear and repeat by default"
    );
    assert_eq!(a.uv_scale, [1.0, 1.0]);
    assert_eq!(a.at, (3, 11), "the `texture =` value");
    assert_eq!(
        b.sampler,
        Sampler {
            wrap_s: Wrap::ClampToEdge,
            wrap_t: Wrap::ClampToEdge,
            ..nearest()
        }
    );
    assert_eq!(b.uv_scale, [2.0, 0.5]);
    assert_eq!(
        c.sampler,
        Sampler {
            wrap_s: Wrap::MirroredRepeat,
            wrap_t: Wrap::MirroredRepeat,
            mag: Filter::Linear,
            min: Filter::Linear,
            mip: None,
        }
    );
    assert_eq!(c.uv_scale, [3.0, 3.0]);
    // Three objects, one file: one decoded image.
    assert!(Arc::ptr_eq(&a.image, &b.image) && Arc::ptr_eq(&a.image, &c.image));
    assert!(s.objects().iter().all(|o| o.texture.is_some()));
}

#[test]
fn texels_are_read_as_stored_or_srgb_decoded_like_the_colours() {
    let at = |s: &Scene, u: f32| {
        let t = s.objects()[0].texture.as_ref().unwrap();
        t.image.sample(&nearest(), Vec2::new(u, 0.5), 0.0)[0]
    };
    let body = "[[object]]\nname = \"a\"\ntexture = \"tex.png\"\n";
    let (_d, s) = scene(body);
    let s = s.unwrap();
    assert_eq!(at(&s, 0.25), 128.0 / 255.0);
    assert_eq!(at(&s, 0.75), 64.0 / 255.0);
    let (_d, s) = scene(&format!("[render]\ncolor = \"srgb\"\n{body}"));
    let s = s.unwrap();
    assert!((at(&s, 0.25) - srgb_to_linear(128.0 / 255.0)).abs() < 1e-6);
    assert!((at(&s, 0.75) - srgb_to_linear(64.0 / 255.0)).abs() < 1e-6);
}

/// The error of `body`, at `(line, column)`, its message containing `msg`.
#[track_caller]
fn refused(body: &str, at: (usize, usize), msg: &str) -> SourceError {
    let (_d, s) = scene(body);
    let e = s.unwrap_err();
    assert_eq!((e.line, e.column), at, "{e}");
    assert!(e.message.contains(msg), "{e}");
    assert!(e.help.is_some(), "{e}");
    e
}

#[test]
fn bad_textures_are_refused_at_the_texture_value() {
    let e = refused(
        "[[object]]\nname = \"a\"\ntexture = \"missing.png\"\n",
        (3, 11),
        "texture file `missing.png` cannot be read",
    );
    assert!(e.message.contains("looked for"), "{e}");
    assert!(e.help.unwrap().contains("relative to the scene file"));
    let e = refused(
        "[[object]]\nname = \"a\"\ntexture = \"s.toml\"\n",
        (3, 11),
        "neither PNG nor JPEG",
    );
    assert!(e.help.unwrap().contains("convert"));
    // A truncated PNG: its signature, then nothing.
    let dir = tempfile::tempdir().unwrap();
    let cut = &png(4, 4, |_, _| [1, 2, 3, 4])[..40];
    std::fs::write(dir.path().join("cut.png"), cut).unwrap();
    std::fs::write(dir.path().join("wide.png"), png(20_000, 1, |_, _| [0; 4])).unwrap();
    let path = dir.path().join("s.toml");
    for (name, msg) in [
        ("cut.png", "PNG image cannot be decoded"),
        ("wide.png", "20000×1"),
    ] {
        let body = format!("[[object]]\nname = \"a\"\nmesh = \"plane\"\ntexture = \"{name}\"\n");
        let e = Scene::parse(&body, &path).unwrap_err();
        assert_eq!(
            (e.line, e.column, e.file.as_path()),
            (4, 11, path.as_path()),
            "{e}"
        );
        assert!(e.message.contains(msg), "{e}");
    }
    let e = refused(
        "[[object]]\nname = \"a\"\ntexture = \".\"\n",
        (3, 11),
        "not a file",
    );
    assert!(e.to_string().contains("s.toml:3:11"), "{e}");
}

#[test]
fn texture_keys_are_checked_at_their_values() {
    refused(
        "[[object]]\nname = \"a\"\nuv_scale = 2\n",
        (3, 12),
        "`uv_scale` applies to a textured object",
    );
    refused(
        "[[object]]\nname = \"a\"\ntexture_wrap = \"clamp\"\n",
        (3, 16),
        "`texture_wrap` applies to a textured object",
    );
    refused(
        "[[object]]\nname = \"a\"\ntexture = \"tex.png\"\ntexture_filter = \"cubic\"\n",
        (4, 18),
        "texture_filter = \"cubic\" is not a filter",
    );
    refused(
        "[[object]]\nname = \"a\"\ntexture = \"tex.png\"\ntexture_wrap = \"tile\"\n",
        (4, 16),
        "texture_wrap = \"tile\" is not a wrap mode",
    );
    for bad in ["0", "[1, 0]", "[1, 1e7]", "nan"] {
        refused(
            &format!("[[object]]\nname = \"a\"\ntexture = \"tex.png\"\nuv_scale = {bad}\n"),
            (4, 12),
            "uv_scale",
        );
    }
    let (_d, s) = scene("[[object]]\nname = \"a\"\ntexture = \"tex.png\"\nuv_scale = [1, 2, 3]\n");
    assert!(s.unwrap_err().message.contains("[su, sv]"));
    // Patches have no texture coordinates.
    refused(
        "[[object]]\nname = \"a\"\nmesh = { patches = [[[0, 0, 0], [0, 0, 1], [1, 0, 0], \
         [1, 1, 1]]], degree = [1, 1] }\ntexture = \"tex.png\"\n",
        (4, 11),
        "Bezier patch mesh has no texture coordinates",
    );
}

#[test]
fn a_model_object_takes_no_texture() {
    let gltf = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/assets/bending-tube.gltf");
    refused(
        &format!(
            "[[object]]\nname = \"a\"\nmodel = {:?}\ntexture = \"tex.png\"\n",
            gltf.display().to_string()
        ),
        (4, 11),
        "places a glTF model",
    );
}
