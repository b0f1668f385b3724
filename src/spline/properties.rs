//! Property tests of the spline core: invariants that must hold for every set of keys.
//!
//! Derivatives are measured by second-order one-sided finite differences,
//! `f'(t) ≈ ±(3 f(t) − 4 f(t ∓ h) + f(t ∓ 2h)) / 2h`, whose error is `O(h²)`; rotations are
//! first mapped to rotation vectors relative to the value at the key,
//! `r(s) = log(short(q(s) q(t)⁻¹))`, whose derivative at `s = t` is half the angular velocity.

use glam::{DQuat, DVec3};
use proptest::prelude::*;

use super::{qpow, short, slerp, Channel, Ends, Interpolation, Key, SplineValue};

fn key<T>(t: f64, value: T) -> Key<T> {
    Key {
        t,
        value,
        inn: None,
        out: None,
    }
}

/// `log(q)` of a unit quaternion as a rotation vector `θ k` for `q = [cos θ; sin θ k]`.
fn log(q: DQuat) -> DVec3 {
    let v = DVec3::new(q.x, q.y, q.z);
    let s = v.length();
    if s < 1e-300 {
        return DVec3::ZERO;
    }
    v * (s.atan2(q.w) / s)
}

fn times(gaps: &[f64]) -> Vec<f64> {
    let mut t = vec![-0.3];
    for g in gaps {
        t.push(t[t.len() - 1] + g);
    }
    t
}

fn vec3() -> impl Strategy<Value = DVec3> {
    (-5.0..5.0f64, -5.0..5.0f64, -5.0..5.0f64).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}

fn rotation() -> impl Strategy<Value = DQuat> {
    (vec3(), 0.0..std::f64::consts::PI).prop_filter_map("axis", |(a, angle)| {
        (a.length() > 0.1).then(|| DQuat::from_axis_angle(a.normalize(), angle))
    })
}

/// Keys whose neighbours are close enough that the interpolated rotations stay far from the
/// short-way switch (a switch is a legitimate corner): each key is its predecessor turned by
/// less than 70°.
fn smooth_rotations(n: usize) -> impl Strategy<Value = Vec<DQuat>> {
    (
        rotation(),
        prop::collection::vec((vec3(), 0.0..1.2f64), n - 1),
    )
        .prop_map(|(q0, steps)| {
            let mut qs = vec![q0];
            for (a, angle) in steps {
                let axis = if a.length() > 0.1 {
                    a.normalize()
                } else {
                    DVec3::X
                };
                let q = DQuat::from_axis_angle(axis, angle) * qs[qs.len() - 1];
                qs.push(q);
            }
            qs
        })
}

fn gaps(n: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(0.3..2.0f64, n - 1)
}

fn mode() -> impl Strategy<Value = Interpolation> {
    prop_oneof![
        Just(Interpolation::Step),
        Just(Interpolation::Linear),
        Just(Interpolation::CatmullRom),
        Just(Interpolation::Bezier),
    ]
}

fn ends() -> impl Strategy<Value = Ends> {
    prop_oneof![Just(Ends::Reflect), Just(Ends::Phantom), Just(Ends::Cyclic)]
}

/// Left and right derivatives of a vector channel at `t`.
fn vector_derivatives(c: &Channel<DVec3>, t: f64, h: f64) -> (DVec3, DVec3) {
    let f = |s: f64| c.eval(s).unwrap();
    let left = (f(t) * 3.0 - f(t - h) * 4.0 + f(t - 2.0 * h)) / (2.0 * h);
    let right = -(f(t) * 3.0 - f(t + h) * 4.0 + f(t + 2.0 * h)) / (2.0 * h);
    (left, right)
}

/// Left and right angular velocities (world frame) of a rotation channel at `t`.
fn angular_velocities(c: &Channel<DQuat>, t: f64, h: f64) -> (DVec3, DVec3) {
    let q0 = c.eval(t).unwrap();
    let r = |s: f64| log(short(c.eval(s).unwrap() * q0.conjugate()));
    let left = (-r(t - h) * 4.0 + r(t - 2.0 * h)) / (2.0 * h) * 2.0;
    let right = -(-r(t + h) * 4.0 + r(t + 2.0 * h)) / (2.0 * h) * 2.0;
    (left, right)
}

const H: f64 = 1e-4;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// Catmull-Rom is C¹ in time at every interior key, for any key spacing.
    #[test]
    fn catmull_rom_translation_is_c1_at_interior_keys(
        values in prop::collection::vec(vec3(), 6),
        gaps in gaps(6),
        ends in prop_oneof![Just(Ends::Reflect), Just(Ends::Phantom)],
    ) {
        let t = times(&gaps);
        let keys = t.iter().zip(&values).map(|(&t, &v)| key(t, v)).collect();
        let c = Channel::new(keys, Interpolation::CatmullRom, ends).unwrap();
        let interior = if ends == Ends::Phantom { 2..4 } else { 1..5 };
        for i in interior {
            let (l, r) = vector_derivatives(&c, t[i], H);
            prop_assert!((l - r).length() < 1e-5 * (1.0 + l.length()), "key {i}: {l} vs {r}");
        }
    }

    /// The angular velocity of a Catmull-Rom rotation channel is continuous at interior keys.
    #[test]
    fn catmull_rom_angular_velocity_is_c1_at_interior_keys(
        qs in smooth_rotations(6),
        gaps in gaps(6),
    ) {
        let t = times(&gaps);
        let keys = t.iter().zip(&qs).map(|(&t, &q)| key(t, q)).collect();
        let c = Channel::new(keys, Interpolation::CatmullRom, Ends::Reflect).unwrap();
        for (i, &ti) in t.iter().enumerate().take(5).skip(1) {
            let (l, r) = angular_velocities(&c, ti, H);
            prop_assert!((l - r).length() < 1e-5 * (1.0 + l.length()), "key {i}: {l} vs {r}");
        }
    }

    /// A cyclic channel is C¹ across the seam `t_n ≡ t_0`, translations and rotations.
    #[test]
    fn cyclic_is_c1_across_the_seam(
        values in prop::collection::vec(vec3(), 4),
        qs in smooth_rotations(4),
        gaps in gaps(5),
    ) {
        let t = times(&gaps);
        let mut values = values;
        values.push(values[0]);
        let mut qs = qs;
        qs.push(-qs[0]);
        let c = Channel::new(
            t.iter().zip(&values).map(|(&t, &v)| key(t, v)).collect(),
            Interpolation::CatmullRom,
            Ends::Cyclic,
        ).unwrap();
        let (l, _) = vector_derivatives(&c, t[4], H);
        let (_, r) = vector_derivatives(&c, t[0], H);
        prop_assert!((l - r).length() < 1e-5 * (1.0 + l.length()), "{l} vs {r}");
        // The loop also continues smoothly one period later.
        let (_, r2) = vector_derivatives(&c, t[4], H);
        prop_assert!((l - r2).length() < 1e-5 * (1.0 + l.length()), "{l} vs {r2}");
        let q = Channel::new(
            t.iter().zip(&qs).map(|(&t, &v)| key(t, v)).collect(),
            Interpolation::CatmullRom,
            Ends::Cyclic,
        ).unwrap();
        let (l, _) = angular_velocities(&q, t[4], H);
        let (_, r) = angular_velocities(&q, t[0], H);
        prop_assert!((l - r).length() < 1e-5 * (1.0 + l.length()), "{l} vs {r}");
    }

    /// Every mode and end rule passes through each of its keys (translation exactly; the
    /// rotation up to sign and rounding).
    #[test]
    fn interpolates_every_key(
        values in prop::collection::vec(vec3(), 5),
        qs in prop::collection::vec(rotation(), 5),
        gaps in gaps(5),
        mode in mode(),
        ends in ends(),
    ) {
        let t = times(&gaps);
        let mut values = values;
        let mut qs = qs;
        if ends == Ends::Cyclic {
            values[4] = values[0];
            qs[4] = qs[0];
        }
        let vc = Channel::new(t.iter().zip(&values).map(|(&t, &v)| key(t, v)).collect(), mode, ends);
        let qc = Channel::new(t.iter().zip(&qs).map(|(&t, &v)| key(t, v)).collect(), mode, ends);
        let cubic = matches!(mode, Interpolation::CatmullRom | Interpolation::Bezier);
        if ends == Ends::Phantom && !cubic {
            prop_assert!(vc.is_err() && qc.is_err());
            return Ok(());
        }
        let (vc, qc) = (vc.unwrap(), qc.unwrap());
        let inner = if ends == Ends::Phantom { 1..4 } else { 0..5 };
        for i in inner {
            prop_assert_eq!(vc.eval(t[i]), Some(values[i]));
            let q = qc.eval(t[i]).unwrap();
            prop_assert!(DQuat::distance(q, qs[i]) < 1e-15, "key {i}: {q} vs {}", qs[i]);
        }
    }

    /// Constant keys stay constant between them: the de Casteljau weights sum to one.
    #[test]
    fn constant_keys_stay_constant(
        v in vec3(),
        q in rotation(),
        signs in prop::collection::vec(any::<bool>(), 5),
        gaps in gaps(5),
        mode in mode(),
        ends in ends(),
        s in 0.0..1.0f64,
    ) {
        let t = times(&gaps);
        let cubic = matches!(mode, Interpolation::CatmullRom | Interpolation::Bezier);
        prop_assume!(ends != Ends::Phantom || cubic);
        let vc = Channel::new(t.iter().map(|&t| key(t, v)).collect(), mode, ends).unwrap();
        let qc = Channel::new(
            t.iter().zip(&signs).map(|(&t, &neg)| key(t, if neg { -q } else { q })).collect(),
            mode,
            ends,
        ).unwrap();
        let at = t[0] - 1.0 + s * (t[4] - t[0] + 2.0);
        let got = vc.eval(at).unwrap();
        prop_assert!((got - v).length() < 1e-13 * (1.0 + v.length()), "{got} vs {v}");
        let got = qc.eval(at).unwrap();
        prop_assert!(DQuat::distance(got, q) < 1e-14, "{got} vs {q}");
    }

    /// Rotations stay unit quaternions, for any keys (large turns included).
    #[test]
    fn rotations_stay_unit(
        qs in prop::collection::vec(rotation(), 5),
        gaps in gaps(5),
        mode in mode(),
        s in 0.0..1.0f64,
    ) {
        let t = times(&gaps);
        let c = Channel::new(t.iter().zip(&qs).map(|(&t, &q)| key(t, q)).collect(), mode, Ends::Reflect).unwrap();
        let q = c.eval(t[0] + s * (t[4] - t[0])).unwrap();
        prop_assert!((q.length() - 1.0).abs() < 1e-14, "|q| = {}", q.length());
    }

    /// A key and its negation are the same rotation, so they give the same channel.
    #[test]
    fn negating_keys_changes_nothing(
        qs in prop::collection::vec(rotation(), 5),
        signs in prop::collection::vec(any::<bool>(), 5),
        gaps in gaps(5),
        mode in mode(),
        s in 0.0..1.0f64,
    ) {
        let t = times(&gaps);
        let a = Channel::new(t.iter().zip(&qs).map(|(&t, &q)| key(t, q)).collect(), mode, Ends::Reflect).unwrap();
        let b = Channel::new(
            t.iter().zip(&qs).zip(&signs).map(|((&t, &q), &neg)| key(t, if neg { -q } else { q })).collect(),
            mode,
            Ends::Reflect,
        ).unwrap();
        let at = t[0] + s * (t[4] - t[0]);
        let (qa, qb) = (a.eval(at).unwrap(), b.eval(at).unwrap());
        prop_assert!(DQuat::distance(qa, qb) < 1e-13, "{qa} vs {qb}");
    }

    /// Rotations about one fixed axis are the scalar spline of the angle,
    /// `q(t) = [cos(φ(t)/2); sin(φ(t)/2) k]` with `φ` the f64 channel through the angles —
    /// as long as neighbouring angles differ by less than 180° (so "short" never flips).
    #[test]
    fn same_axis_rotations_are_the_scalar_spline_of_the_angle(
        axis in vec3().prop_filter("axis", |a| a.length() > 0.1),
        start in -3.0..3.0f64,
        steps in prop::collection::vec(-1.5..1.5f64, 4),
        gaps in gaps(5),
        mode in mode(),
        ends in prop_oneof![Just(Ends::Reflect), Just(Ends::Phantom)],
        s in 0.0..1.0f64,
    ) {
        let cubic = matches!(mode, Interpolation::CatmullRom | Interpolation::Bezier);
        prop_assume!(ends != Ends::Phantom || cubic);
        let k = axis.normalize();
        let mut angles = vec![start];
        for d in steps {
            angles.push(angles[angles.len() - 1] + d);
        }
        let t = times(&gaps);
        let phi = Channel::new(t.iter().zip(&angles).map(|(&t, &a)| key(t, a)).collect(), mode, ends).unwrap();
        let q = Channel::new(
            t.iter().zip(&angles).map(|(&t, &a)| key(t, DQuat::from_axis_angle(k, a))).collect(),
            mode,
            ends,
        ).unwrap();
        let at = t[0] + s * (t[4] - t[0]);
        let want = DQuat::from_axis_angle(k, phi.eval(at).unwrap());
        let got = q.eval(at).unwrap();
        prop_assert!(DQuat::distance(got, want) < 1e-13, "{got} vs {want}");
    }

    /// The output quaternion's sign is continuous too: sampled densely, neighbouring samples
    /// are close as 4-vectors (not just as rotations), across keys included.
    #[test]
    fn quaternion_components_are_continuous(
        qs in smooth_rotations(6),
        signs in prop::collection::vec(any::<bool>(), 6),
        gaps in gaps(6),
        mode in prop_oneof![Just(Interpolation::Linear), Just(Interpolation::CatmullRom)],
    ) {
        let t = times(&gaps);
        let keys = t.iter().zip(&qs).zip(&signs)
            .map(|((&t, &q), &neg)| key(t, if neg { -q } else { q }))
            .collect();
        let c = Channel::new(keys, mode, Ends::Reflect).unwrap();
        let n = 2000;
        let mut prev = c.eval(t[0]).unwrap();
        for i in 1..=n {
            let q = c.eval(t[0] + (t[5] - t[0]) * i as f64 / n as f64).unwrap();
            prop_assert!((q - prev).length() < 0.05, "step {i}: {prev} → {q}");
            prev = q;
        }
    }

    /// Even with wild explicit Bezier controls, a segment's output meets the next key with
    /// the key's own sign (no jump from −c to c in the printed components).
    #[test]
    fn bezier_segments_meet_their_keys_with_the_same_sign(
        qs in prop::collection::vec(rotation(), 3),
        outs in prop::collection::vec(rotation(), 3),
        ins in prop::collection::vec(rotation(), 3),
    ) {
        let keys: Vec<Key<DQuat>> = (0..3)
            .map(|i| Key { t: i as f64, value: qs[i], inn: Some(ins[i]), out: Some(outs[i]) })
            .collect();
        let c = Channel::new(keys, Interpolation::Bezier, Ends::Reflect).unwrap();
        let at_key = c.eval(1.0).unwrap();
        let before = c.eval(1.0 - 1e-9).unwrap();
        prop_assert!((at_key - before).length() < 1e-6, "{before} → {at_key}");
        // And no sign jump inside the segments either.
        let n = 4000;
        let mut prev = c.eval(0.0).unwrap();
        for i in 1..=n {
            let q = c.eval(2.0 * i as f64 / n as f64).unwrap();
            prop_assert!((q - prev).length() < 0.2, "step {i}: {prev} → {q}");
            prev = q;
        }
    }

    /// `qpow` is `[cos αθ; sin αθ k]` for every angle, tiny and near 180° included.
    #[test]
    fn qpow_matches_the_closed_form(
        axis in vec3().prop_filter("axis", |a| a.length() > 0.1),
        theta in prop_oneof![0.0..1e-6f64, 0.0..std::f64::consts::PI, (std::f64::consts::PI - 1e-6)..std::f64::consts::PI],
        alpha in -2.0..2.0f64,
    ) {
        let k = axis.normalize();
        let q = DQuat::from_xyzw(k.x * theta.sin(), k.y * theta.sin(), k.z * theta.sin(), theta.cos());
        let p = qpow(q, alpha);
        let (s, c) = (alpha * theta).sin_cos();
        let want = DQuat::from_xyzw(k.x * s, k.y * s, k.z * s, c);
        prop_assert!((p - want).length() < 1e-14, "{p} vs {want}");
        prop_assert!(p.is_finite());
    }

    /// `slerp` is exact at both ends (up to sign), goes the short way, and stays finite for
    /// rotations that are nearly the same or nearly opposite.
    #[test]
    fn slerp_ends_and_short_way(
        q0 in rotation(),
        q1 in rotation(),
        u in 0.0..1.0f64,
    ) {
        prop_assert_eq!(slerp(q0, q1, 0.0), q0);
        prop_assert!(DQuat::distance(slerp(q0, q1, 1.0), q1) < 1e-15);
        let m = slerp(q0, q1, u);
        prop_assert!(m.is_finite() && (m.length() - 1.0).abs() < 1e-14);
        // The short way: the angle travelled is u times the angle between, at most 180°.
        let total = 2.0 * log(short(q1 * q0.conjugate())).length();
        let part = 2.0 * log(short(m * q0.conjugate())).length();
        prop_assert!(total <= std::f64::consts::PI + 1e-12);
        prop_assert!((part - u * total).abs() < 1e-12, "{part} vs {}", u * total);
    }
}

#[test]
fn qpow_and_slerp_are_finite_and_exact_at_the_degenerate_points() {
    let id = DQuat::IDENTITY;
    for alpha in [-1.0, 0.0, 1.0 / 6.0, 0.5, 3.0] {
        assert_eq!(qpow(id, alpha), id);
        // −1 is the identity rotation: its power is the identity.
        assert_eq!(qpow(-id, alpha), id);
        // 1e-300 rad: [cos αθ; α v] to the last bit.
        let tiny = DQuat::from_xyzw(1e-300, 0.0, 0.0, 1.0);
        assert_eq!(
            qpow(tiny, alpha),
            DQuat::from_xyzw(alpha * 1e-300, 0.0, 0.0, 1.0)
        );
    }
    // Exactly 180° apart (w = 0 after the product): finite, unit, along the great circle.
    let q1 = DQuat::from_xyzw(0.0, 1.0, 0.0, 0.0);
    let m = slerp(id, q1, 0.5);
    let h = std::f64::consts::FRAC_1_SQRT_2;
    assert!(
        (m - DQuat::from_xyzw(0.0, h, 0.0, h)).length() < 1e-15,
        "{m}"
    );
    // Just past 180°: the short way is the other way round.
    let past = DQuat::from_axis_angle(DVec3::Y, std::f64::consts::PI + 1e-3);
    let m = slerp(id, past, 0.5);
    let want = DQuat::from_axis_angle(DVec3::Y, -(std::f64::consts::PI - 1e-3) / 2.0);
    assert!(DQuat::distance(m, want) < 1e-13, "{m} vs {want}");
    // Nearly equal rotations.
    let a = DQuat::from_axis_angle(DVec3::Z, 1.0);
    let b = DQuat::from_axis_angle(DVec3::Z, 1.0 + 1e-13);
    let m = slerp(a, b, 0.5);
    assert!(
        m.is_finite() && DQuat::distance(m, DQuat::from_axis_angle(DVec3::Z, 1.0 + 5e-14)) < 1e-15
    );
    assert!(SplineValue::distance(slerp(a, -a, 0.3), a) < 1e-15);
}

/// The spec's `short(q1 q0⁻¹)^α q0` written out plainly, with std's trigonometry and the
/// quaternion product: the reference for the channel's faster evaluation.
fn plain_slerp(q0: DQuat, q1: DQuat, alpha: f64) -> DQuat {
    plain_pow(q1 * q0.conjugate(), alpha) * q0
}

/// `short(q)^α = [cos αθ; sin αθ k]` for `short(q) = [cos θ; sin θ k]`, plainly.
fn plain_pow(q: DQuat, alpha: f64) -> DQuat {
    let q = if q.w < 0.0 { -q } else { q };
    let v = DVec3::new(q.x, q.y, q.z);
    let s = v.length();
    if s == 0.0 {
        return DQuat::IDENTITY;
    }
    let theta = s.atan2(q.w);
    let (sin, cos) = (alpha * theta).sin_cos();
    let k = v / s;
    DQuat::from_xyzw(k.x * sin, k.y * sin, k.z * sin, cos)
}

/// A catmull-rom rotation channel with reflect ends at time `t`, straight from the spec:
/// keys on one hemisphere, the controls `d_i = short(c_{i+1} c_{i−1}⁻¹)^{a_i} c_i` and
/// `e_i = short(c_{i+2} c_i⁻¹)^{−b_i} c_{i+1}` (reflect: the thirds), and de Casteljau's six
/// slerps.
fn plain_catmull_rom(ts: &[f64], keys: &[DQuat], t: f64) -> DQuat {
    let mut c = keys.to_vec();
    for i in 1..c.len() {
        if c[i].dot(c[i - 1]) < 0.0 {
            c[i] = -c[i];
        }
    }
    let n = c.len() - 1;
    let i = (0..n).rev().find(|&i| ts[i] <= t).unwrap_or(0);
    let h = ts[i + 1] - ts[i];
    let d = if i == 0 {
        plain_pow(c[1] * c[0].conjugate(), 1.0 / 3.0) * c[0]
    } else {
        let a = h / (3.0 * (ts[i + 1] - ts[i - 1]));
        plain_pow(c[i + 1] * c[i - 1].conjugate(), a) * c[i]
    };
    let e = if i + 1 == n {
        plain_pow(c[n] * c[n - 1].conjugate(), -1.0 / 3.0) * c[n]
    } else {
        let b = h / (3.0 * (ts[i + 2] - ts[i]));
        plain_pow(c[i + 2] * c[i].conjugate(), -b) * c[i + 1]
    };
    let u = (t - ts[i]) / h;
    let f = plain_slerp(c[i], d, u);
    let g = plain_slerp(d, e, u);
    let hh = plain_slerp(e, c[i + 1], u);
    let m = plain_slerp(f, g, u);
    let nn = plain_slerp(g, hh, u);
    plain_slerp(m, nn, u)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// One slerp (the fast trigonometry, no quaternion product) against the plain formula.
    #[test]
    fn slerp_is_the_plain_formula(q0 in rotation(), q1 in rotation(), u in 0.0..=1.0f64) {
        let (got, want) = (slerp(q0, q1, u), plain_slerp(q0, q1, u));
        prop_assert!((got - want).length() < 2e-15, "{got} vs {want}");
    }

    /// A whole catmull-rom rotation channel (prepared first level, fast slerps) against the
    /// plain spec chain, for arbitrary keys (any angle between neighbours), uneven times and
    /// any time over the keys: within 1e-12, up to sign.
    #[test]
    fn rotation_channel_is_the_plain_spec_chain(
        keys in prop::collection::vec(rotation(), 2..9),
        gaps in prop::collection::vec(0.05..3.0f64, 8),
        at in prop::collection::vec(0.0..=1.0f64, 16),
    ) {
        let ts = times(&gaps[..keys.len() - 1]);
        let c = Channel::new(
            ts.iter().zip(&keys).map(|(&t, &q)| key(t, q)).collect(),
            Interpolation::CatmullRom,
            Ends::Reflect,
        )
        .unwrap();
        let (t0, t1) = (ts[0], ts[ts.len() - 1]);
        for s in at {
            let t = t0 + s * (t1 - t0);
            let (got, want) = (c.eval(t).unwrap(), plain_catmull_rom(&ts, &keys, t));
            prop_assert!(DQuat::distance(got, want) < 1e-12, "t = {t}: {got} vs {want}");
        }
    }
}

/// The value of the channel at `t` from its segments' controls by the plain chain, six
/// full slerps ([`super::CubicBezier::eval`], no prepared arcs, no fit), with the segment
/// found by a linear scan and the channel's end and wrap rules: the reference for the
/// fitted evaluation. Up to sign for quaternions.
fn exact_chain<T: SplineValue>(c: &Channel<T>, t: f64) -> T {
    let segs = c.segments();
    let i = segs.iter().rposition(|s| s.t0 <= t).unwrap_or(0);
    let s = &segs[i];
    s.bezier.eval((t - s.t0) / (s.t1 - s.t0))
}

/// Keys with neighbours turned by an angle near 180° (quaternions nearly orthogonal), where
/// the short way of the controls and of the chain's slerps can switch.
fn near_antipodal_rotations(n: usize) -> impl Strategy<Value = Vec<DQuat>> {
    (
        rotation(),
        prop::collection::vec((vec3(), -0.2..0.2f64, any::<bool>()), n - 1),
    )
        .prop_map(|(q0, steps)| {
            let mut qs = vec![q0];
            for (a, off, far) in steps {
                let axis = if a.length() > 0.1 {
                    a.normalize()
                } else {
                    DVec3::Y
                };
                let angle = if far {
                    std::f64::consts::PI + off
                } else {
                    0.5 + off
                };
                let q = DQuat::from_axis_angle(axis, angle) * qs[qs.len() - 1];
                qs.push(q);
            }
            qs
        })
}

/// Checks the channel against [`exact_chain`] at the given fractions of its span and at every
/// key: within `1e-12 · max(1, |value|)`, unit length for quaternions; returns how many
/// segments have a fit.
fn check_fitted<T: SplineValue>(
    c: &Channel<T>,
    at: &[f64],
    unit: bool,
) -> Result<usize, TestCaseError> {
    let Some((lo, hi)) = c.span() else {
        return Ok(0);
    };
    let segs = c.segments();
    let keys = segs.iter().map(|s| s.t0);
    let times = at.iter().map(|s| lo + s * (hi - lo)).chain(keys);
    for t in times.filter(|&t| t < hi) {
        let (got, want) = (c.eval(t).unwrap(), exact_chain(c, t));
        let size = T::flat_length(want.flat()).max(1.0);
        let d = T::distance(got, want);
        prop_assert!(d <= 1e-12 * size, "t = {t}: {got:?} vs {want:?} ({d:e})");
        if unit {
            let n = T::flat_length(got.flat());
            prop_assert!((n - 1.0).abs() < 1e-14, "t = {t}: |q| = {n}");
        }
    }
    Ok(c.fitted().iter().filter(|&&f| f).count())
}

fn cubic_mode() -> impl Strategy<Value = Interpolation> {
    prop_oneof![Just(Interpolation::CatmullRom), Just(Interpolation::Bezier)]
}

/// Closes a key list for cyclic ends (the last key equal to the first).
fn closed<T: Copy>(mut v: Vec<T>, ends: Ends) -> Vec<T> {
    if ends == Ends::Cyclic {
        let first = v[0];
        v.push(first);
    }
    v
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// The fitted rotation channel (`fit.rs`) against the plain chain of six slerps on the
    /// same controls, for smooth keys, every cubic mode (bezier with random explicit
    /// controls near the keys) and end rule.
    #[test]
    fn fitted_rotations_are_the_plain_chain(
        qs in smooth_rotations(7),
        gaps in prop::collection::vec(0.05..3.0f64, 8),
        mode in cubic_mode(),
        ends in ends(),
        tweak in prop::collection::vec((vec3(), 0.0..0.3f64), 8),
        at in prop::collection::vec(0.0..=1.0f64, 64),
    ) {
        let qs = closed(qs, ends);
        let ts = times(&gaps[..qs.len() - 1]);
        let keys = ts.iter().zip(&qs).zip(&tweak).map(|((&t, &q), &(a, angle))| {
            let turn = DQuat::from_axis_angle(a.try_normalize().unwrap_or(DVec3::Z), angle);
            Key { t, value: q, inn: Some(turn.conjugate() * q), out: Some(turn * q) }
        });
        let c = Channel::new(keys.collect(), mode, ends).unwrap();
        check_fitted(&c, &at, true)?;
    }

    /// Keys up to 28° apart at times within a factor 2 of each other: every segment is
    /// fitted (so the tests above do test the fits), and the values are the plain chain's.
    #[test]
    fn gentle_rotations_are_all_fitted(
        q0 in rotation(),
        steps in prop::collection::vec((vec3(), 0.0..0.5f64), 6),
        gaps in prop::collection::vec(0.7..1.4f64, 6),
        at in prop::collection::vec(0.0..=1.0f64, 64),
    ) {
        let mut qs = vec![q0];
        for (a, angle) in steps {
            let axis = a.try_normalize().unwrap_or(DVec3::X);
            qs.push(DQuat::from_axis_angle(axis, angle) * qs[qs.len() - 1]);
        }
        let ts = times(&gaps);
        let keys = ts.iter().zip(&qs).map(|(&t, &q)| key(t, q)).collect();
        let c = Channel::new(keys, Interpolation::CatmullRom, Ends::Reflect).unwrap();
        let fitted = check_fitted(&c, &at, true)?;
        prop_assert_eq!(fitted, c.segments().len());
    }

    /// The same for any keys (turns up to 360°) and for keys nearly 180° apart, where the
    /// short way switches: segments the fit cannot follow are evaluated by de Casteljau, and
    /// every value is still the plain chain's.
    #[test]
    fn wild_and_near_antipodal_rotations_are_the_plain_chain(
        any_keys in prop::collection::vec(rotation(), 6),
        far_keys in near_antipodal_rotations(6),
        gaps in prop::collection::vec(0.05..3.0f64, 8),
        ends in ends(),
        at in prop::collection::vec(0.0..=1.0f64, 64),
    ) {
        for qs in [any_keys, far_keys] {
            let qs = closed(qs, ends);
            let ts = times(&gaps[..qs.len() - 1]);
            let keys = ts.iter().zip(&qs).map(|(&t, &q)| key(t, q)).collect();
            let c = Channel::new(keys, Interpolation::CatmullRom, ends).unwrap();
            check_fitted(&c, &at, true)?;
        }
    }
}
