//! FLIP against figures recorded from NVIDIA's `flip-evaluator` 1.7 (Python API,
//! `flip.evaluate(ref, test, "LDR")` at its default 67.02 pixels per degree; the mean in
//! float64 over its map, numpy's linear-interpolation percentiles), on pairs of rendered
//! frames kept in `tests/data/flip/`.

use flipbook::{flip_ldr, read_png, DEFAULT_PPD};

use crate::util::repo;

/// (reference, test, mean, p99, max) as flip-evaluator reports them.
const RECORDED: &[(&str, &str, f64, f64, f64)] = &[
    (
        "robot-arm-0000",
        "robot-arm-0036",
        0.032_654_448,
        0.708_703_905,
        0.971_477_330,
    ),
    (
        "tumbling-0000",
        "tumbling-0036",
        0.074_055_456,
        0.967_691_644,
        0.981_787_920,
    ),
    (
        "flythrough-0000",
        "phantom-0000",
        0.315_035_509,
        0.974_377_099,
        0.983_239_353,
    ),
];

#[test]
fn flip_agrees_with_flip_evaluator_on_rendered_pairs() {
    for &(a, b, mean, p99, max) in RECORDED {
        let load = |n: &str| {
            read_png(&repo(&format!("tests/data/flip/{n}.png")))
                .unwrap()
                .image
        };
        let s = flip_ldr(&load(a), &load(b), DEFAULT_PPD).unwrap().stats();
        assert!(
            (s.mean - mean).abs() < 1e-4,
            "{a} vs {b}: mean {} vs {mean}",
            s.mean
        );
        assert!(
            (s.percentile(99.0) - p99).abs() < 1e-3,
            "{a}: p99 {}",
            s.percentile(99.0)
        );
        assert!((s.max - max).abs() < 1e-3, "{a}: max {}", s.max);
    }
}
