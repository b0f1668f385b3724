//! Mutation tests of the golden comparison: a shading change too small for pixelmatch's
//! threshold (ambient +0.01, specular exponent +1, the light turned by 0.5°) must make the
//! scene goldens fail at flipbook's own tolerance (`Tolerance::for_renders`, max-delta 1).
//!
//! The scene is mutated in its text (shininess) or after loading (ambient, lights), rendered
//! at the golden size, and checked with `GoldenCheck` against copies of the committed
//! goldens, so the failure artifacts land in a temp directory.

use flipbook::{frame_file_name, GoldenCheck, RenderOptions, Renderer, Scene, Tolerance};
use glam::{Quat, Vec3};

use crate::golden::{golden_frames, SIZE};
use crate::util::{repo, tmp};

/// Scenes whose goldens the mutations are checked against (lit, several materials).
const SCENES: &[&str] = &["robot-arm", "tumbling"];

/// Counts the golden frames of `name` that fail after `mutate`, under `tolerance`.
fn failing_frames(name: &str, tolerance: Tolerance, mutate: &Mutation) -> (usize, usize) {
    let t = tmp();
    let text = std::fs::read_to_string(repo(&format!("scenes/{name}.toml"))).unwrap();
    let file = t.path().join(format!("{name}.toml"));
    std::fs::write(&file, (mutate.text)(text)).unwrap();
    let mut scene = Scene::load(&file).unwrap();
    (mutate.model)(&mut scene);
    let opts = RenderOptions {
        size: Some(SIZE),
        ..RenderOptions::default()
    };
    let renderer = Renderer::new(&scene, &opts).unwrap();
    let check = GoldenCheck {
        tolerance,
        update: false,
        out_dir: None,
    };
    let frames = golden_frames(renderer.frame_count());
    let mut failed = 0;
    for &k in &frames {
        let file = frame_file_name(k);
        let golden = t.path().join(&file);
        std::fs::copy(repo("golden/scenes").join(name).join(&file), &golden).unwrap();
        let o = check.check(&renderer.render_frame(k), &golden).unwrap();
        failed += usize::from(!o.passed());
    }
    (failed, frames.len())
}

/// A change to the scene text, then to the loaded model.
struct Mutation {
    text: Box<dyn Fn(String) -> String>,
    model: Box<dyn Fn(&mut Scene)>,
}

fn none() -> Mutation {
    Mutation {
        text: Box::new(|s| s),
        model: Box::new(|_| {}),
    }
}

fn model(f: impl Fn(&mut Scene) + 'static) -> Mutation {
    Mutation {
        model: Box::new(f),
        ..none()
    }
}

fn assert_caught(what: &str, mutate: &Mutation) {
    for name in SCENES {
        // Sanity: unmutated, every frame passes at the strict tolerance.
        assert_eq!(
            failing_frames(name, Tolerance::for_renders(), &none()).0,
            0,
            "{name}: the goldens must pass before mutation"
        );
        let (failed, of) = failing_frames(name, Tolerance::for_renders(), mutate);
        assert!(
            failed > 0,
            "{what}: {name}: all {of} golden frames still pass at max-delta 1"
        );
    }
}

fn rotate(dir: Vec3, degrees: f32) -> Vec3 {
    // About an axis perpendicular to the direction.
    let axis = dir.cross(Vec3::Y).try_normalize().unwrap_or(Vec3::X);
    Quat::from_axis_angle(axis, degrees.to_radians()) * dir
}

#[test]
fn ambient_plus_one_hundredth_fails_the_goldens() {
    assert_caught("ambient + 0.01", &model(|s| s.render.ambient += 0.01));
}

#[test]
fn specular_exponent_plus_one_fails_the_goldens() {
    // Neither scene sets a shininess: every object has the default exponent 32.
    assert_caught(
        "shininess + 1",
        &Mutation {
            text: Box::new(|s| {
                assert!(!s.contains("shininess"));
                s.replace("[[object]]\n", "[[object]]\nshininess = 33\n")
            }),
            ..none()
        },
    );
}

#[test]
fn light_turned_half_a_degree_fails_the_goldens() {
    assert_caught(
        "light + 0.5°",
        &model(|s| {
            assert!(
                !s.lights.is_empty(),
                "the loader fills in the default light"
            );
            for l in &mut s.lights {
                let d = rotate(l.direction, 0.5);
                assert!((d.angle_between(l.direction).to_degrees() - 0.5).abs() < 1e-3);
                l.direction = d;
            }
        }),
    );
}

#[test]
fn pixelmatch_default_alone_misses_a_uniform_ambient_change() {
    // Why the goldens use max-delta: at pixelmatch's threshold 0.1 the same ambient change
    // passes every frame.
    for name in SCENES {
        let (failed, _) = failing_frames(
            name,
            Tolerance::default(),
            &model(|s| s.render.ambient += 0.01),
        );
        assert_eq!(failed, 0, "{name}");
    }
}
