//! `KHR_lights_punctual` in renders: a file's light nodes, placed by their world matrices at
//! each frame, replace the default light. Files are built here (a grey quad in the xz plane
//! seen from straight above) and the centre pixel is checked against the shading formula
//! worked out by hand.

use std::f64::consts::FRAC_PI_2;
use std::path::Path;

use flipbook::{RenderOptions, Renderer, Scene, SceneOptions};
use serde_json::{json, Value};

use crate::gltf_build::GltfBuild;
use crate::util::{assert_status, flipbook, run, stderr, tmp, write};

/// Image side (odd: the centre pixel's centre is on the view axis).
const SIDE: u32 = 33;
/// The quad's albedo (linear) and the glTF scene's ambient factor.
const ALBEDO: f64 = 0.5;
const AMBIENT: f64 = 0.15;
/// The quad's material is metallic 0, roughness 1: `kd = 1`, exponent `n = 1`,
/// `ks = 0.04 · (n + 8)/8` (README "Shading"), the specular term weighted by `N·L`.
const KS: f64 = 0.04 * 9.0 / 8.0;

/// sRGB encoding (IEC 61966-2-1), to 8 bits.
fn srgb8(l: f64) -> u8 {
    let l = l.clamp(0.0, 1.0);
    let e = if l <= 0.003_130_8 {
        12.92 * l
    } else {
        1.055 * l.powf(1.0 / 2.4) - 0.055
    };
    (255.0 * e).round() as u8
}

/// The shaded colour of the quad (normal +y) at a point seen from straight above (`V = +y`)
/// lit from direction `l` (unit, toward the light) with incoming light `e` per channel.
fn lit(l: [f64; 3], e: [f64; 3]) -> [f64; 3] {
    let ndl = l[1];
    let h = [l[0], l[1] + 1.0, l[2]];
    let ndh = h[1] / (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]).sqrt();
    e.map(|e| {
        let mut c = ALBEDO * AMBIENT;
        if ndl > 0.0 {
            c += ALBEDO * e * ndl + KS * e * ndh * ndl;
        }
        c
    })
}

#[track_caller]
fn within_one_level(got: [u8; 3], want: [f64; 3], what: &str) {
    for (g, w) in got.iter().zip(want) {
        let w = srgb8(w);
        assert!(
            (i32::from(*g) - i32::from(w)).abs() <= 1,
            "{what}: pixel {got:?}, closed form {:?}",
            want.map(srgb8)
        );
    }
}

/// The quad (8 × 8 in the xz plane at y = 0, normal +y, counter-clockwise seen from above)
/// as node 0, a perspective camera 3 above it looking straight down (90° field of view) as
/// node 1, and `extra` nodes after them; `lights` in the file-level extension.
fn file(b: &mut GltfBuild, extra: Vec<Value>, lights: Option<Value>, more: Value) -> String {
    let pos = b.f32s(
        "VEC3",
        &[
            -4.0, 0.0, -4.0, -4.0, 0.0, 4.0, 4.0, 0.0, 4.0, 4.0, 0.0, -4.0,
        ],
    );
    let nrm = b.f32s("VEC3", &[0.0, 1.0, 0.0].repeat(4));
    let idx = b.u16s("SCALAR", &[0, 1, 2, 0, 2, 3]);
    let s = (std::f64::consts::FRAC_1_SQRT_2) as f32;
    let mut nodes = vec![
        json!({ "name": "floor", "mesh": 0 }),
        json!({ "name": "eye", "camera": 0, "translation": [0, 3, 0], "rotation": [-s, 0, 0, s] }),
    ];
    nodes.extend(extra);
    // The roots: every node that is no node's child.
    let children: Vec<u64> = nodes
        .iter()
        .filter_map(|n| n.get("children")?.as_array().cloned())
        .flatten()
        .filter_map(|c| c.as_u64())
        .collect();
    let roots: Vec<u64> = (0..nodes.len() as u64)
        .filter(|i| !children.contains(i))
        .collect();
    let mut root = json!({
        "scenes": [{ "nodes": roots }],
        "nodes": nodes,
        "cameras": [{ "type": "perspective",
            "perspective": { "yfov": FRAC_PI_2, "znear": 0.1, "zfar": 100 } }],
        "materials": [{ "pbrMetallicRoughness": {
            "baseColorFactor": [ALBEDO, ALBEDO, ALBEDO, 1.0],
            "metallicFactor": 0.0, "roughnessFactor": 1.0 } }],
        "meshes": [{ "primitives": [{
            "attributes": { "POSITION": pos, "NORMAL": nrm }, "indices": idx, "material": 0 }] }],
    });
    if let Some(l) = lights {
        root["extensionsUsed"] = json!(["KHR_lights_punctual"]);
        root["extensions"] = json!({ "KHR_lights_punctual": { "lights": l } });
    }
    if let Some(a) = more.get("animations") {
        root["animations"] = a.clone();
    }
    b.finish(root)
}

/// A node holding light `i`.
fn light_node(i: usize, extra: Value) -> Value {
    let mut n = json!({ "extensions": { "KHR_lights_punctual": { "light": i } } });
    for (k, v) in extra.as_object().into_iter().flatten() {
        n[k] = v.clone();
    }
    n
}

fn renderer(dir: &Path, name: &str, text: &str, fps: Option<f64>) -> Renderer {
    let path = write(dir, name, text);
    let scene = Scene::load_with(
        &path,
        &SceneOptions {
            fps,
            ..SceneOptions::default()
        },
    )
    .unwrap_or_else(|e| panic!("{e}"));
    Renderer::new(
        &scene,
        &RenderOptions {
            size: Some((SIDE, SIDE)),
            antialias: Some(1),
            ..RenderOptions::default()
        },
    )
    .unwrap()
}

fn pixel(r: &Renderer, k: u64, x: u32, y: u32) -> [u8; 3] {
    let img = r.render_frame(k);
    let i = ((y * SIDE + x) * 3) as usize;
    [img.pixels[i], img.pixels[i + 1], img.pixels[i + 2]]
}

fn centre(r: &Renderer, k: u64) -> [u8; 3] {
    pixel(r, k, SIDE / 2, SIDE / 2)
}

#[test]
fn a_point_light_above_the_quad_gives_the_closed_form() {
    let t = tmp();
    let mut b = GltfBuild::default();
    // 2 cd of colour (1, 0.5, 0.25) at height 2 with range 4: E = c · I · (1 − (2/4)⁴) / 2².
    let text = file(
        &mut b,
        vec![light_node(0, json!({ "translation": [0, 2, 0] }))],
        Some(
            json!([{ "type": "point", "color": [1.0, 0.5, 0.25], "intensity": 2.0,
                      "range": 4.0 }]),
        ),
        json!({}),
    );
    let r = renderer(t.path(), "point.gltf", &text, None);
    let f = 1.0 - (2.0f64 / 4.0).powi(4);
    let e = [1.0, 0.5, 0.25].map(|c| c * 2.0 * f / 4.0);
    within_one_level(centre(&r, 0), lit([0.0, 1.0, 0.0], e), "point light");
    // The default light is gone: the far corner, 4·√2 from below the light, is outside the
    // range and shows the ambient term only.
    within_one_level(
        pixel(&r, 0, 0, 0),
        lit([0.0, -1.0, 0.0], [0.0; 3]),
        "corner",
    );
}

#[test]
fn a_spot_light_lights_inside_its_cone_only() {
    let t = tmp();
    let mut b = GltfBuild::default();
    // Pointing down (its −z turned to −y) from height 2, outer cone 20°: the centre gets the
    // full 3 cd / 2², a point 45° off the axis (the ring at x = 2) nothing.
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let text = file(
        &mut b,
        vec![light_node(
            0,
            json!({ "translation": [0, 2, 0], "rotation": [-s, 0, 0, s] }),
        )],
        Some(json!([{ "type": "spot", "intensity": 3.0,
                      "spot": { "innerConeAngle": 0.2, "outerConeAngle": 20f64.to_radians() } }])),
        json!({}),
    );
    let r = renderer(t.path(), "spot.gltf", &text, None);
    within_one_level(centre(&r, 0), lit([0.0, 1.0, 0.0], [0.75; 3]), "spot axis");
    // x = 2 on the floor is pixel column 16.5 + 16.5 · 2/3 = 27.5 (90° fov, height 3).
    within_one_level(
        pixel(&r, 0, 27, SIDE / 2),
        lit([0.0, -1.0, 0.0], [0.0; 3]),
        "outside the cone",
    );
}

#[test]
fn a_directional_light_shines_along_its_nodes_minus_z() {
    let t = tmp();
    // Node rotation R_x(θ) turns −z to (0, sin θ, −cos θ): the light travels that way, and
    // comes from L = (0, −sin θ, cos θ), so N·L = −sin θ.
    let case = |degrees: f64| {
        let mut b = GltfBuild::default();
        let h = (degrees.to_radians() / 2.0) as f32;
        let text = file(
            &mut b,
            vec![light_node(
                0,
                json!({ "rotation": [h.sin(), 0, 0, h.cos()] }),
            )],
            Some(json!([{ "type": "directional", "intensity": 0.8 }])),
            json!({}),
        );
        let r = renderer(t.path(), &format!("sun{degrees}.gltf"), &text, None);
        let a = degrees.to_radians();
        (centre(&r, 0), [0.0, -a.sin(), a.cos()])
    };
    let mut seen = Vec::new();
    for degrees in [-90.0, -60.0, -30.0, 0.0, 90.0] {
        let (got, l) = case(degrees);
        within_one_level(got, lit(l, [0.8; 3]), &format!("R_x({degrees}°)"));
        seen.push(got[0]);
    }
    // Brightest from straight above, darker as it tilts; grazing (0°) and from below (+90°)
    // leave the ambient term only.
    assert!(
        seen[0] > seen[1] && seen[1] > seen[2] && seen[2] > seen[3],
        "{seen:?}"
    );
    assert_eq!(seen[3], seen[4]);
}

#[test]
fn an_animated_parent_moves_the_lit_spot_between_frames() {
    let t = tmp();
    let mut b = GltfBuild::default();
    // Node 2 slides from x = −1.5 to x = +1.5 over one second; its child, node 3, holds a
    // point light 0.5 above it.
    let times = b.f32s("SCALAR", &[0.0, 1.0]);
    let moves = b.f32s("VEC3", &[-1.5, 0.0, 0.0, 1.5, 0.0, 0.0]);
    let text = file(
        &mut b,
        vec![
            json!({ "name": "rig", "children": [3] }),
            light_node(0, json!({ "name": "bulb", "translation": [0, 0.5, 0] })),
        ],
        Some(json!([{ "type": "point", "intensity": 0.5 }])),
        json!({ "animations": [{
            "channels": [{ "sampler": 0, "target": { "node": 2, "path": "translation" } }],
            "samplers": [{ "input": times, "output": moves }] }] }),
    );
    let r = renderer(t.path(), "moving.gltf", &text, Some(2.0));
    assert_eq!(r.frame_count(), 3);
    // The brightest pixels of the middle row (8-bit ties all count): where is their centre?
    let brightest = |k: u64| {
        let img = r.render_frame(k);
        let row = (SIDE / 2) as usize;
        let v: Vec<u8> = (0..SIDE as usize)
            .map(|x| img.pixels[(row * SIDE as usize + x) * 3])
            .collect();
        let top = *v.iter().max().unwrap();
        let at: Vec<f64> = (0..v.len())
            .filter(|&x| v[x] == top)
            .map(|x| x as f64 + 0.5)
            .collect();
        (at.iter().sum::<f64>() / at.len() as f64, top)
    };
    // x on the floor lands at column 16.5 + 16.5 · x/3: −1.5 → 8.25, 0 → 16.5, 1.5 → 24.75.
    for (k, want) in [(0, 8.25), (1, 16.5), (2, 24.75)] {
        let (got, top) = brightest(k);
        assert!(
            (got - want).abs() <= 1.0,
            "frame {k}: the brightest pixels are around column {got}, the light over {want}"
        );
        // Lit well above the ambient floor (0.5 · 0.15 → sRGB 77).
        assert!(top > 150, "frame {k}: {top}");
    }
}

#[test]
fn a_file_without_lights_keeps_the_default_light() {
    let t = tmp();
    let mut b = GltfBuild::default();
    let text = file(&mut b, Vec::new(), None, json!({}));
    let r = renderer(t.path(), "plain.gltf", &text, None);
    // The default light travels along normalize(−0.5, −1, −0.3) with strength 1.
    let n = (0.25f64 + 1.0 + 0.09).sqrt();
    within_one_level(
        centre(&r, 0),
        lit([0.5 / n, 1.0 / n, 0.3 / n], [1.0; 3]),
        "default light",
    );
    // A light defined but held by no node of the scene lights nothing either.
    let mut b = GltfBuild::default();
    let text = file(
        &mut b,
        Vec::new(),
        Some(json!([{ "type": "point", "intensity": 9.0 }])),
        json!({}),
    );
    let r2 = renderer(t.path(), "unused.gltf", &text, None);
    assert_eq!(centre(&r2, 0), centre(&r, 0));
}

/// A TOML scene placing the quad-and-bulb file: its lights are used only with
/// `model_lights = true`, then under the object's transform, replacing only the default
/// light. TOML scenes write linear values as they are (no sRGB step).
#[test]
fn a_models_lights_in_a_toml_scene_are_opt_in_and_follow_the_object() {
    let t = tmp();
    let mut b = GltfBuild::default();
    let text = file(
        &mut b,
        vec![light_node(0, json!({ "translation": [0, 1, 0] }))],
        Some(json!([{ "type": "point", "intensity": 1.0 }])),
        json!({}),
    );
    write(t.path(), "lamp.gltf", &text);
    let scene = |object: &str, light: &str| {
        let src = format!(
            "[render]\nwidth = {SIDE}\nheight = {SIDE}\nantialias = 1\nambient = 0.15\n\
             [camera]\nfov_degrees = 90\nkeys = [{{ t = 0, translation = [0, 3, 0], \
             rotation = {{ axis = [1, 0, 0], degrees = -90 }} }}]\n{light}\n\
             [[object]]\nname = 'lamp'\nmodel = 'lamp.gltf'\n{object}\n"
        );
        let s = Scene::parse(&src, &t.path().join("s.toml")).unwrap_or_else(|e| panic!("{e}"));
        let r = Renderer::new(&s, &RenderOptions::default()).unwrap();
        let img = r.render_frame(0);
        let i = ((SIDE / 2 * SIDE + SIDE / 2) * 3) as usize;
        [img.pixels[i], img.pixels[i + 1], img.pixels[i + 2]]
    };
    #[track_caller]
    fn stored(got: [u8; 3], want: [f64; 3], what: &str) {
        for (g, w) in got.iter().zip(want) {
            let w = (255.0 * w.clamp(0.0, 1.0)).round() as i32;
            assert!(
                (i32::from(*g) - w).abs() <= 1,
                "{what}: {got:?}, closed form {w}"
            );
        }
    }
    let n = (0.25f64 + 1.0 + 0.09).sqrt();
    let default = lit([0.5 / n, 1.0 / n, 0.3 / n], [1.0; 3]);
    // Without `model_lights`: the default light (the file's lights are not used).
    stored(scene("", ""), default, "no model_lights");
    stored(
        scene("model_lights = false", ""),
        default,
        "model_lights = false",
    );
    // With it: the bulb, 1 above the quad, moved by the object's scale 2 to 2 above it,
    // replaces the default light: E = 1/2².
    let up = [0.0, 1.0, 0.0];
    stored(
        scene("model_lights = true\nscale = 2", ""),
        lit(up, [0.25; 3]),
        "bulb",
    );
    // An explicit light (straight down, strength 128/255) is kept and the bulb added to it.
    let sun = "[[light]]\ndirection = [0, -1, 0]\ncolor = '#808080'";
    let half = 128.0 / 255.0;
    stored(scene("", sun), lit(up, [half; 3]), "sun");
    stored(
        scene("model_lights = true\nscale = 2", sun),
        lit(up, [half + 0.25; 3]),
        "sun and bulb",
    );
}

#[test]
fn bad_lights_are_refused_by_every_command() {
    let t = tmp();
    let mut b = GltfBuild::default();
    let text = file(
        &mut b,
        vec![light_node(1, json!({}))],
        Some(json!([{ "type": "point" }])),
        json!({}),
    );
    write(t.path(), "index.gltf", &text);
    let mut b = GltfBuild::default();
    let text = file(
        &mut b,
        Vec::new(),
        Some(json!([{ "type": "area" }])),
        json!({}),
    );
    write(t.path(), "kind.gltf", &text);
    for (name, want) in [
        (
            "index.gltf",
            "nodes[2].extensions.KHR_lights_punctual.light: 1 is past the end of `extensions.KHR_lights_punctual.lights` (1 entry, index 0)",
        ),
        (
            "kind.gltf",
            "extensions.KHR_lights_punctual.lights[0].type: `area`",
        ),
    ] {
        for args in [vec!["render", name, "-o", "out"], vec!["poses", name]] {
            let cmd = args[0];
            let o = run(flipbook(t.path()).args(&args));
            assert_status(&o, 2);
            assert!(stderr(&o).contains(want), "{cmd} {name}: {}", stderr(&o));
            assert!(stderr(&o).contains(name), "{}", stderr(&o));
        }
        assert!(!t.path().join("out").exists());
    }
    write(
        t.path(),
        "s.toml",
        "[[object]]\nname = 'a'\nmesh = 'cube'\nmodel_lights = true\n",
    );
    let o = run(flipbook(t.path()).args(["render", "s.toml", "-o", "out"]));
    assert_status(&o, 2);
    assert!(
        stderr(&o).contains("s.toml:4:") && stderr(&o).contains("`model_lights`"),
        "{}",
        stderr(&o)
    );
}
