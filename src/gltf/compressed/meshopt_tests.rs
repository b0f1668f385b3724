//! The meshopt decoders against streams written by the reference encoder (npm `meshoptimizer`
//! 1.3.0, `tests/data/meshopt/make.mjs`), with the bytes its own decoder returns; each filter
//! against the values it encoded; hostile streams (truncated, bit-flipped) against panics.

use proptest::prelude::*;

use super::meshopt::{decode, Filter, Mode};

/// One reference case: a stream and what the reference decoder made of it.
struct Case {
    name: String,
    mode: Mode,
    filter: Filter,
    count: usize,
    stride: usize,
    stream: Vec<u8>,
    expected: Vec<u8>,
}

fn unhex(s: &str) -> Vec<u8> {
    (0..s.len())
        .step_by(2)
        .map(|i| u8::from_str_radix(&s[i..i + 2], 16).unwrap())
        .collect()
}

fn cases() -> Vec<Case> {
    include_str!("../../../tests/data/meshopt/vectors.txt")
        .lines()
        .map(|line| {
            let f: Vec<&str> = line.split(' ').collect();
            Case {
                name: f[0].to_string(),
                mode: Mode::parse(f[1]).unwrap(),
                filter: Filter::parse(f[2]).unwrap(),
                count: f[3].parse().unwrap(),
                stride: f[4].parse().unwrap(),
                stream: unhex(f[5]),
                expected: unhex(f[6]),
            }
        })
        .collect()
}

fn case(name: &str) -> Case {
    cases().into_iter().find(|c| c.name == name).unwrap()
}

fn run(c: &Case, stream: &[u8]) -> Result<Vec<u8>, super::meshopt::MeshoptError> {
    decode(stream, c.count, c.stride, c.mode, c.filter)
}

#[test]
fn every_reference_stream_decodes_to_the_reference_decoders_bytes() {
    let all = cases();
    // Every emit of tests/data/meshopt/make.mjs: both versions of three attribute streams,
    // four index streams, six filters.
    assert_eq!(all.len(), 16);
    for c in &all {
        let got = run(c, &c.stream).unwrap_or_else(|e| panic!("{}: {e}", c.name));
        assert_eq!(got.len(), c.count * c.stride, "{}", c.name);
        if let Some(i) = (0..got.len()).find(|&i| got[i] != c.expected[i]) {
            panic!(
                "{}: byte {i} is {} but the reference decoder gives {}",
                c.name, got[i], c.expected[i]
            );
        }
    }
}

#[test]
fn both_vertex_codec_versions_are_read() {
    // The same data, encoded as v0 and v1, decodes to the same bytes.
    for name in ["attributes", "attributes_blocks", "attributes_ints"] {
        let v0 = case(&format!("{name}_v0"));
        let v1 = case(&format!("{name}_v1"));
        assert_eq!(v0.stream[0], 0xa0);
        assert_eq!(v1.stream[0], 0xa1);
        assert_eq!(run(&v0, &v0.stream).unwrap(), run(&v1, &v1.stream).unwrap());
    }
}

#[test]
fn the_triangle_grid_decodes_to_the_same_triangles_in_16_and_32_bits() {
    let a = case("triangles_u16");
    let b = case("triangles_u32");
    let a = run(&a, &a.stream).unwrap();
    let b = run(&b, &b.stream).unwrap();
    let a: Vec<u32> = a
        .chunks(2)
        .map(|c| u32::from(u16::from_le_bytes([c[0], c[1]])))
        .collect();
    let b: Vec<u32> = b
        .chunks(4)
        .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect();
    assert_eq!(a, b);
    // 12 × 12 vertices: every index is one of them, and every vertex is used.
    assert!(a.iter().all(|&i| i < 144));
    let mut used = [false; 144];
    a.iter().for_each(|&i| used[i as usize] = true);
    assert!(used.iter().all(|&u| u));
}

#[test]
fn an_index_sequence_keeps_its_values() {
    let c = case("indices_u32");
    let got: Vec<u32> = run(&c, &c.stream)
        .unwrap()
        .chunks(4)
        .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect();
    assert_eq!(got, [0, 1, 1, 2, 2, 3, 100, 101, 5000, 4999, 7, 70000, 3]);
    let c = case("indices_u16");
    let got: Vec<u16> = run(&c, &c.stream)
        .unwrap()
        .chunks(2)
        .map(|c| u16::from_le_bytes([c[0], c[1]]))
        .collect();
    assert_eq!(got, [9, 8, 7, 6, 5, 60000, 1, 2]);
}

/// The filter inputs of make.mjs, element `i`.
fn normal(i: usize) -> [f64; 4] {
    let (t, p) = (i as f64 * 0.37, i as f64 * 0.11 - 3.0);
    let w = if i % 2 == 1 { 1.0 } else { -1.0 };
    [t.cos() * p.cos(), p.sin(), t.sin() * p.cos(), w]
}

fn quat(i: usize) -> [f64; 4] {
    let (t, p) = (i as f64 * 0.37, i as f64 * 0.11 - 3.0);
    let h = t.sin() * 0.5;
    let ax = [p.cos(), p.sin() * 0.6, 0.8];
    let l = (ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]).sqrt();
    let s = h.sin() / l;
    [ax[0] * s, ax[1] * s, ax[2] * s, h.cos()]
}

fn i16s(b: &[u8]) -> Vec<f64> {
    b.chunks(2)
        .map(|c| f64::from(i16::from_le_bytes([c[0], c[1]])))
        .collect()
}

#[test]
fn octahedral_gives_the_unit_normals_back() {
    let c = case("filter_octahedral_4");
    let got = run(&c, &c.stream).unwrap();
    for (i, e) in got.chunks(4).enumerate() {
        let n = normal(i);
        for k in 0..3 {
            let v = f64::from(e[k] as i8) / 127.0;
            assert!((v - n[k]).abs() < 0.03, "{i}.{k}: {v} against {}", n[k]);
        }
    }
    let c = case("filter_octahedral_8");
    let got = i16s(&run(&c, &c.stream).unwrap());
    for (i, e) in got.chunks(4).enumerate() {
        let n = normal(i);
        let len = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt() / 32767.0;
        assert!((len - 1.0).abs() < 1e-4, "{i}: length {len}");
        for k in 0..3 {
            assert!((e[k] / 32767.0 - n[k]).abs() < 2e-3, "{i}.{k}");
        }
    }
}

#[test]
fn quaternion_gives_the_rotations_back_up_to_sign() {
    let c = case("filter_quaternion_8");
    let got = i16s(&run(&c, &c.stream).unwrap());
    for (i, e) in got.chunks(4).enumerate() {
        let q = quat(i);
        // The decoded quaternion is unit up to its 16-bit rounding: compare directions.
        let len = (0..4).map(|k| e[k] * e[k]).sum::<f64>().sqrt();
        let dot: f64 = (0..4).map(|k| e[k] / len * q[k]).sum();
        assert!(dot.abs() > 1.0 - 1e-6, "{i}: |q·q'| = {}", dot.abs());
    }
}

#[test]
fn exponential_gives_the_floats_back() {
    let c = case("filter_exponential_12");
    let got = run(&c, &c.stream).unwrap();
    let want = |j: usize| {
        let (i, k) = (j / 3, j % 3);
        let f = (i as f64 * 0.05 * (k + 1) as f64).sin() * (k + 1) as f64
            + ((i * 7919 + k * 104_729) % 13) as f64 / 64.0;
        f64::from((f * 10f64.powi((j % 7) as i32 - 3)) as f32)
    };
    for (i, v3) in got.chunks(12).enumerate() {
        // The encoder's default mode shares one exponent across a vector's three
        // components, so each keeps 15 bits relative to the vector's largest.
        let scale = (0..3).map(|k| want(3 * i + k).abs()).fold(0.0, f64::max);
        for (k, e) in v3.chunks(4).enumerate() {
            let j = 3 * i + k;
            let v = f64::from(f32::from_le_bytes([e[0], e[1], e[2], e[3]]));
            assert!(
                (v - want(j)).abs() <= scale * 2f64.powi(-14),
                "{j}: {v} against {}",
                want(j)
            );
        }
    }
}

#[test]
fn color_gives_the_rgba_back() {
    for (name, max, tol) in [
        ("filter_color_4", 255.0, 2.5),
        ("filter_color_8", 65535.0, 40.0),
    ] {
        let c = case(name);
        let got = run(&c, &c.stream).unwrap();
        let vals: Vec<f64> = if c.stride == 4 {
            got.iter().map(|&b| f64::from(b)).collect()
        } else {
            got.chunks(2)
                .map(|b| f64::from(u16::from_le_bytes([b[0], b[1]])))
                .collect()
        };
        for (i, e) in vals.chunks(4).enumerate() {
            let want = [
                (i % 8) as f64 / 7.0,
                (i % 5) as f64 / 4.0,
                1.0 - i as f64 / 64.0,
                (i % 3) as f64 / 2.0,
            ];
            for k in 0..4 {
                assert!(
                    (e[k] - want[k] * max).abs() <= tol,
                    "{name} {i}.{k}: {} against {}",
                    e[k],
                    want[k] * max
                );
            }
        }
    }
}

#[test]
fn short_long_and_mislabelled_streams_are_refused() {
    for c in cases() {
        let n = c.stream.len();
        let e = run(&c, &c.stream[..n - 1]).unwrap_err();
        assert!(!e.0.is_empty(), "{}", c.name);
        // A byte past the end is refused (inside the stream, a byte can read as valid data).
        let mut long = c.stream.clone();
        long.push(0);
        assert!(run(&c, &long).is_err(), "{}: a byte too many", c.name);
        let mut bad = c.stream.clone();
        bad[0] = 0x55;
        let e = run(&c, &bad).unwrap_err();
        assert!(e.0.contains("0x55"), "{}: {e}", c.name);
    }
    // A huge declared count on a short stream fails on the stream, at once.
    let c = case("attributes_v0");
    let e = decode(&c.stream, 1 << 26, 12, Mode::Attributes, Filter::None).unwrap_err();
    assert!(e.0.contains("ends early"), "{e}");
    let c = case("triangles_u32");
    let e = decode(&c.stream, 3 << 26, 4, Mode::Triangles, Filter::None).unwrap_err();
    assert!(e.0.contains("triangles need"), "{e}");
    // Filters check their strides.
    let c = case("attributes_v0");
    let e = decode(&c.stream, c.count, 12, Mode::Attributes, Filter::Quaternion).unwrap_err();
    assert!(e.0.contains("QUATERNION needs 8"), "{e}");
}

/// Decodes case `which` cut to `keep` bytes (if given) with `flips` bit flips: it may fail, but it must
/// not panic, and a success has exactly the declared size.
fn hostile(which: usize, keep: Option<usize>, flips: &[(usize, u8)]) {
    let all = cases_cached();
    let c = &all[which % all.len()];
    let mut s = c.stream.clone();
    for &(at, bit) in flips {
        let at = at % s.len();
        s[at] ^= 1 << (bit % 8);
    }
    if let Some(keep) = keep {
        s.truncate(keep % (s.len() + 1));
    }
    if let Ok(out) = run(c, &s) {
        assert_eq!(out.len(), c.count * c.stride, "{}", c.name);
    }
}

fn cases_cached() -> &'static [Case] {
    static ALL: std::sync::OnceLock<Vec<Case>> = std::sync::OnceLock::new();
    ALL.get_or_init(cases)
}

proptest! {
    // 2 000 hostile streams in every `cargo test`; the 10⁵ run is the ignored test below.
    #![proptest_config(ProptestConfig::with_cases(2_000))]
    #[test]
    fn hostile_streams_never_panic(
        which in 0usize..18,
        keep in prop::option::of(any::<usize>()),
        flips in prop::collection::vec((any::<usize>(), any::<u8>()), 0..4),
    ) {
        hostile(which, keep, &flips);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100_000))]
    /// `cargo test --lib meshopt_hostile_1e5 -- --ignored`: 10⁵ hostile streams.
    #[test]
    #[ignore]
    fn meshopt_hostile_1e5(
        which in 0usize..18,
        keep in prop::option::of(any::<usize>()),
        flips in prop::collection::vec((any::<usize>(), any::<u8>()), 0..4),
    ) {
        hostile(which, keep, &flips);
    }
}
