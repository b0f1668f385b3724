use glam::DVec3;
use proptest::prelude::*;

use super::*;
use crate::spline::de_casteljau;

/// A curved bicubic patch over `[0, 3]²` with heights that vary in both directions.
fn wavy() -> BezierPatch {
    let mut p = [DVec3::ZERO; 16];
    for i in 0..4 {
        for j in 0..4 {
            let h = ((i * 7 + j * 3) % 5) as f64 * 0.4 - 0.8;
            p[i * 4 + j] = DVec3::new(i as f64, j as f64 + 0.3 * i as f64, h);
        }
    }
    BezierPatch::bicubic(p)
}

fn patch_of(m: usize, n: usize) -> impl Strategy<Value = BezierPatch> {
    prop::collection::vec(prop::array::uniform3(-5.0..5.0f64), (m + 1) * (n + 1)).prop_map(
        move |v| {
            let pts = v.into_iter().map(DVec3::from_array).collect();
            BezierPatch::new(m, n, pts).expect("valid")
        },
    )
}

#[test]
fn bernstein_polynomials_sum_to_one() {
    for n in 1..8 {
        for k in 0..=10 {
            let t = k as f64 / 10.0;
            let s: f64 = (0..=n).map(|i| bernstein(n, i, t)).sum();
            assert!((s - 1.0).abs() < 1e-14, "n = {n}, t = {t}: {s}");
        }
    }
    // Closed forms: B_1^3(t) = 3 t (1 − t)².
    assert!((bernstein(3, 1, 0.2) - 3.0 * 0.2 * 0.64).abs() < 1e-15);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// de Casteljau in u then v equals the Bernstein double sum, for every degree pair.
    #[test]
    fn eval_is_the_bernstein_form(
        (m, n) in (1usize..5, 1usize..5),
        seed in prop::collection::vec(prop::array::uniform3(-5.0..5.0f64), 25),
        u in 0.0..=1.0f64, v in 0.0..=1.0f64,
    ) {
        let pts = seed[..(m + 1) * (n + 1)].iter().copied().map(DVec3::from_array).collect();
        let p = BezierPatch::new(m, n, pts).unwrap();
        let (a, b) = (p.eval(u, v), p.bernstein(u, v));
        prop_assert!((a - b).length() < 1e-12, "{m}×{n} at ({u}, {v}): {a} vs {b}");
        prop_assert_eq!(p.sample(u, v).position, a);
    }

    /// Both partials equal central finite differences of `eval`.
    #[test]
    fn partials_are_finite_differences(p in patch_of(3, 2), u in 0.01..0.99f64, v in 0.01..0.99f64) {
        let h = 1e-6;
        let s = p.sample(u, v);
        let fu = (p.eval(u + h, v) - p.eval(u - h, v)) / (2.0 * h);
        let fv = (p.eval(u, v + h) - p.eval(u, v - h)) / (2.0 * h);
        prop_assert!((s.du - fu).length() < 1e-6 * (1.0 + fu.length()), "∂u {} vs {fu}", s.du);
        prop_assert!((s.dv - fv).length() < 1e-6 * (1.0 + fv.length()), "∂v {} vs {fv}", s.dv);
    }
}

#[test]
fn corners_are_control_points_and_edges_are_the_boundary_curves() {
    let p = wavy();
    assert_eq!(p.eval(0.0, 0.0), p.point(0, 0));
    assert_eq!(p.eval(1.0, 0.0), p.point(3, 0));
    assert_eq!(p.eval(0.0, 1.0), p.point(0, 3));
    assert_eq!(p.eval(1.0, 1.0), p.point(3, 3));
    for k in 0..=10 {
        let t = k as f64 / 10.0;
        // Bit-identical: the patch at an edge is the curve's own de Casteljau.
        assert_eq!(
            p.eval(0.0, t),
            de_casteljau(&mut p.edge(0), t),
            "u = 0, v = {t}"
        );
        assert_eq!(
            p.eval(1.0, t),
            de_casteljau(&mut p.edge(1), t),
            "u = 1, v = {t}"
        );
        assert_eq!(
            p.eval(t, 0.0),
            de_casteljau(&mut p.edge(2), t),
            "v = 0, u = {t}"
        );
        assert_eq!(
            p.eval(t, 1.0),
            de_casteljau(&mut p.edge(3), t),
            "v = 1, u = {t}"
        );
    }
}

#[test]
fn a_flat_patch_has_a_constant_normal() {
    // Control points on the plane through `o` spanned by `a` and `b`, unevenly spaced and
    // sheared, so the parametrisation is far from uniform.
    let (o, a, b) = (
        DVec3::new(1.0, -2.0, 0.5),
        DVec3::new(1.0, 0.5, -0.25),
        DVec3::new(-0.3, 1.0, 2.0),
    );
    let want = a.cross(b).normalize();
    let mut pts = [DVec3::ZERO; 16];
    for i in 0..4 {
        for j in 0..4 {
            let (s, t) = (
                (i * i) as f64 * 0.4 + j as f64 * 0.1,
                j as f64 + 0.2 * i as f64,
            );
            pts[i * 4 + j] = o + a * s + b * t;
        }
    }
    let p = BezierPatch::bicubic(pts);
    for i in 0..=8 {
        for j in 0..=8 {
            let (u, v) = (i as f64 / 8.0, j as f64 / 8.0);
            let n = p.normal(u, v).expect("not degenerate");
            assert!((n - want).length() < 1e-12, "({u}, {v}): {n} vs {want}");
        }
    }
}

#[test]
fn a_pole_gets_the_limit_normal() {
    // A bicubic dome: the u = 0 row collapses to the apex (0, 1, 0), as at the top of the
    // teapot's lid, so ∂u × ∂v = 0 along that edge. The limit normal there is +y.
    let ring = |r: f64, y: f64| {
        [
            DVec3::new(r, y, 0.0),
            DVec3::new(r, y, r * 0.552),
            DVec3::new(r * 0.552, y, r),
            DVec3::new(0.0, y, r),
        ]
    };
    let rows = [
        ring(0.0, 1.0),
        ring(0.5, 1.0),
        ring(1.0, 0.5),
        ring(1.0, 0.0),
    ];
    let p = BezierPatch::bicubic(std::array::from_fn(|k| rows[k / 4][k % 4]));
    let s = p.sample(0.0, 0.3);
    assert!(
        s.cross().length() < 1e-12,
        "degenerate at the pole: {}",
        s.cross()
    );
    for k in 0..=4 {
        let n = p.normal(0.0, k as f64 / 4.0).expect("limit normal");
        assert!(n.y.abs() > 0.999, "pole normal {n} should be ±y");
        assert!(n.is_normalized());
    }
    // A patch collapsed to one point has no normal at all.
    let point = BezierPatch::bicubic([DVec3::ONE; 16]);
    assert_eq!(point.normal(0.5, 0.5), None);
}

#[test]
fn wrong_counts_and_degrees_are_refused() {
    assert!(BezierPatch::new(3, 3, vec![DVec3::ZERO; 15]).is_none());
    assert!(BezierPatch::new(0, 3, vec![DVec3::ZERO; 4]).is_none());
    assert!(BezierPatch::new(2, 1, vec![DVec3::ZERO; 6]).is_some());
    assert!(BezierPatch::new(1, 1, vec![DVec3::ZERO, DVec3::X, DVec3::NAN, DVec3::Y]).is_none());
    let d = MAX_PATCH_DEGREE + 1;
    assert!(BezierPatch::new(d, 1, vec![DVec3::ZERO; (d + 1) * 2]).is_none());
}
