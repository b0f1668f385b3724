//! Fuzz-style tests of the loader: random bytes and mutated valid scenes go through
//! [`Scene::parse`]; it must answer `Ok` or a located `Err`, never panic, and every scene it
//! accepts must give finite poses with unit rotations.

use std::path::Path;

use proptest::prelude::*;

use super::Scene;

const SCENES: [&str; 6] = [
    include_str!("../../scenes/robot-arm.toml"),
    include_str!("../../scenes/tumbling.toml"),
    include_str!("../../scenes/flythrough.toml"),
    include_str!("../../scenes/loop.toml"),
    include_str!("../../scenes/timing.toml"),
    include_str!("../../scenes/phantom.toml"),
];

/// Fragments that are likely to reach the validation code rather than the TOML parser.
const TOKENS: [&str; 32] = [
    "0",
    "-1",
    "1e308",
    "-1e308",
    "nan",
    "inf",
    "-0.0",
    "1e-320",
    "\"",
    "[",
    "]",
    "{",
    "}",
    ",",
    "=",
    "\n",
    "#",
    "t = 0",
    "t = 1e300",
    "ends = \"cyclic\"\n",
    "ends = \"phantom\"\n",
    "interpolation = \"step\"\n",
    "interpolation = \"bezier\"\n",
    "parent = \"base\"\n",
    "parent = \"upper\"\n",
    "rotation = { look_at = [0, 0, 0] }",
    "rotation = { w = 0, x = 0, y = 0, z = 0 }",
    "out = { translation = [1, 2, 3] }",
    "[[object]]\nname = \"x\"\n",
    "[render]\n",
    "mesh = { shape = \"torus\", rings = 1 }",
    "é",
];

#[derive(Debug, Clone)]
enum Edit {
    Delete(f64, usize),
    Insert(f64, usize),
    Duplicate(f64),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (0.0..1.0f64, 1..20usize).prop_map(|(p, n)| Edit::Delete(p, n)),
        (0.0..1.0f64, 0..TOKENS.len()).prop_map(|(p, i)| Edit::Insert(p, i)),
        (0.0..1.0f64).prop_map(Edit::Duplicate),
    ]
}

fn at_char(s: &str, p: f64) -> usize {
    let mut i = ((s.len() as f64) * p) as usize;
    while i < s.len() && !s.is_char_boundary(i) {
        i += 1;
    }
    i.min(s.len())
}

fn apply(src: &str, edits: &[Edit]) -> String {
    let mut s = src.to_string();
    for e in edits {
        match *e {
            Edit::Delete(p, n) => {
                let a = at_char(&s, p);
                let mut b = (a + n).min(s.len());
                while !s.is_char_boundary(b) {
                    b += 1;
                }
                s.replace_range(a..b, "");
            }
            Edit::Insert(p, i) => {
                let a = at_char(&s, p);
                s.insert_str(a, TOKENS[i]);
            }
            Edit::Duplicate(p) => {
                let a = at_char(&s, p);
                let start = s[..a].rfind('\n').map_or(0, |i| i + 1);
                let end = s[a..].find('\n').map_or(s.len(), |i| a + i + 1);
                let line = s[start..end].to_string();
                s.insert_str(start, &line);
            }
        }
    }
    s
}

/// Whatever the loader answers, it must be well-formed.
fn check(src: &str) -> Result<(), TestCaseError> {
    match Scene::parse(src, Path::new("fuzz.toml")) {
        Err(e) => {
            let lines = src.split('\n').count();
            prop_assert!(e.line >= 1 && e.line <= lines, "line {} of {lines}", e.line);
            prop_assert!(e.column >= 1);
            prop_assert!(!e.message.is_empty() && e.help.is_some());
            let _ = e.to_string();
        }
        Ok(scene) => {
            prop_assert!(scene.frame_count() <= 10_000_000);
            let mut poses = Vec::new();
            let (a, b) = (scene.render.start, scene.render.end);
            for t in [a, (a + b) / 2.0, b, a - 1.0, b + 1.0] {
                scene.world_poses(t, &mut poses);
                poses.push(scene.camera_pose(t));
                for p in &poses {
                    prop_assert!(p.t.is_finite(), "{p:?}");
                    prop_assert!(
                        p.r.is_finite() && (p.r.length() - 1.0).abs() < 1e-9,
                        "{p:?}"
                    );
                }
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        check(&String::from_utf8_lossy(&bytes))?;
    }

    #[test]
    fn mutated_scenes_never_panic(
        which in 0..SCENES.len(),
        edits in prop::collection::vec(edit(), 1..5),
    ) {
        check(&apply(SCENES[which], &edits))?;
    }
}

#[test]
fn every_example_scene_loads() {
    for src in SCENES {
        check(src).unwrap();
        assert!(Scene::parse(src, Path::new("x.toml")).is_ok());
    }
}
