//! Tests of `channel.rs`.

use super::*;
use crate::spline::{qpow, short};
use glam::{DQuat, DVec3};

fn key<T>(t: f64, value: T) -> Key<T> {
    Key {
        t,
        value,
        inn: None,
        out: None,
    }
}

fn vkeys(pts: &[(f64, [f64; 3])]) -> Vec<Key<DVec3>> {
    pts.iter()
        .map(|&(t, p)| key(t, DVec3::from_array(p)))
        .collect()
}

fn close(a: DVec3, b: DVec3, tol: f64) -> bool {
    (a - b).length() <= tol
}

fn qclose(a: DQuat, b: DQuat, tol: f64) -> bool {
    DQuat::distance(a, b) <= tol
}

const ALL_MODES: [Interpolation; 4] = [
    Interpolation::Step,
    Interpolation::Linear,
    Interpolation::CatmullRom,
    Interpolation::Bezier,
];

#[test]
fn empty_is_none_and_one_key_is_constant() {
    let c = Channel::<DVec3>::new(vec![], Interpolation::CatmullRom, Ends::Reflect).unwrap();
    assert_eq!(c.eval(0.0), None);
    let p = DVec3::new(1.0, 2.0, 3.0);
    let c = Channel::new(vec![key(2.0, p)], Interpolation::CatmullRom, Ends::Cyclic).unwrap();
    for t in [-1e9, 0.0, 2.0, 5.0, f64::NAN, f64::INFINITY] {
        assert_eq!(c.eval(t), Some(p), "t = {t}");
    }
}

#[test]
fn every_mode_passes_through_every_key_exactly() {
    let keys = vkeys(&[
        (0.0, [0.0, 0.0, 0.0]),
        (0.7, [1.0, 2.0, -1.0]),
        (1.0, [3.0, -2.0, 0.5]),
        (2.5, [-1.0, 0.0, 4.0]),
        (3.0, [0.0, 1.0, 1.0]),
    ]);
    for mode in ALL_MODES {
        for ends in [Ends::Reflect, Ends::Phantom] {
            if ends == Ends::Phantom
                && !matches!(mode, Interpolation::CatmullRom | Interpolation::Bezier)
            {
                continue;
            }
            let c = Channel::new(keys.clone(), mode, ends).unwrap();
            let range = if ends == Ends::Phantom {
                1..keys.len() - 1
            } else {
                0..keys.len()
            };
            for k in &keys[range] {
                assert_eq!(
                    c.eval(k.t),
                    Some(k.value),
                    "{mode:?} {ends:?} at t = {}",
                    k.t
                );
            }
        }
    }
}

#[test]
fn step_is_right_continuous_and_linear_is_the_chord() {
    let keys = vkeys(&[(0.0, [0.0; 3]), (1.0, [2.0, 4.0, 6.0]), (3.0, [0.0; 3])]);
    let s = Channel::new(keys.clone(), Interpolation::Step, Ends::Reflect).unwrap();
    assert_eq!(s.eval(0.999), Some(DVec3::ZERO));
    assert_eq!(s.eval(1.0), Some(DVec3::new(2.0, 4.0, 6.0)));
    assert_eq!(s.eval(2.999), Some(DVec3::new(2.0, 4.0, 6.0)));
    assert_eq!(s.eval(3.0), Some(DVec3::ZERO));
    let l = Channel::new(keys, Interpolation::Linear, Ends::Reflect).unwrap();
    let v = l.eval(0.25).unwrap();
    assert!(close(v, DVec3::new(0.5, 1.0, 1.5), 1e-15), "{v}");
    let v = l.eval(2.0).unwrap();
    assert!(close(v, DVec3::new(1.0, 2.0, 3.0), 1e-15), "{v}");
}

#[test]
fn outside_the_keys_the_ends_hold() {
    let keys = vkeys(&[(1.0, [1.0; 3]), (2.0, [2.0; 3]), (3.0, [5.0; 3])]);
    let c = Channel::new(keys, Interpolation::CatmullRom, Ends::Reflect).unwrap();
    assert_eq!(c.eval(-5.0), Some(DVec3::ONE));
    assert_eq!(c.eval(9.0), Some(DVec3::splat(5.0)));
    assert_eq!(c.eval(f64::NAN), Some(DVec3::ONE));
}

/// Evenly spaced keys: the controls are exactly the book's
/// `d_i = (c_{i+1} − c_{i−1})/6 + c_i`, `e_i = −(c_{i+2} − c_i)/6 + c_{i+1}`.
#[test]
fn even_spacing_gives_the_books_sixths_for_vectors() {
    let c: Vec<DVec3> = (0..6)
        .map(|k| {
            let k = k as f64;
            DVec3::new(k, 2.0 * (0.9 * k).sin(), 3.0 * (0.6 * k).cos())
        })
        .collect();
    let keys: Vec<_> = c
        .iter()
        .enumerate()
        .map(|(i, &v)| key(i as f64, v))
        .collect();
    let ch = Channel::new(keys, Interpolation::CatmullRom, Ends::Reflect).unwrap();
    for i in 1..4 {
        let b = ch.segments()[i].bezier;
        let d = c[i] + (c[i + 1] - c[i - 1]) * (1.0 / 6.0);
        let e = c[i + 1] - (c[i + 2] - c[i]) * (1.0 / 6.0);
        assert_eq!((b.d, b.e), (d, e), "segment {i}");
    }
}

#[test]
fn even_spacing_gives_the_books_sixths_for_rotations() {
    let c: Vec<DQuat> = (0..6)
        .map(|k| {
            let k = k as f64;
            DQuat::from_euler(glam::EulerRot::ZYX, 0.4 * k, 0.7 * k, -0.3 * k)
        })
        .collect();
    let keys: Vec<_> = c
        .iter()
        .enumerate()
        .map(|(i, &v)| key(i as f64, v))
        .collect();
    let ch = Channel::new(keys, Interpolation::CatmullRom, Ends::Reflect).unwrap();
    for i in 1..4 {
        let b = ch.segments()[i].bezier;
        let d = qpow(short(c[i + 1] * c[i - 1].conjugate()), 1.0 / 6.0) * c[i];
        let e = qpow(short(c[i + 2] * c[i].conjugate()), -1.0 / 6.0) * c[i + 1];
        assert_eq!((b.d, b.e), (d, e), "segment {i}");
    }
}

#[test]
fn two_keys_with_reflect_move_straight_at_constant_speed() {
    let (a, b) = (DVec3::new(1.0, -2.0, 0.5), DVec3::new(4.0, 2.0, -1.5));
    let c = Channel::new(
        vec![key(1.0, a), key(3.0, b)],
        Interpolation::CatmullRom,
        Ends::Reflect,
    )
    .unwrap();
    for i in 0..=20 {
        let u = i as f64 / 20.0;
        let v = c.eval(1.0 + 2.0 * u).unwrap();
        assert!(close(v, a + (b - a) * u, 1e-14), "u = {u}: {v}");
    }
    let (qa, qb) = (
        DQuat::from_axis_angle(DVec3::Y, 0.3),
        DQuat::from_axis_angle(DVec3::new(1.0, 1.0, 0.0).normalize(), 2.5),
    );
    let c = Channel::new(
        vec![key(0.0, qa), key(1.0, qb)],
        Interpolation::CatmullRom,
        Ends::Reflect,
    )
    .unwrap();
    for i in 0..=20 {
        let u = i as f64 / 20.0;
        let v = c.eval(u).unwrap();
        let want = crate::spline::slerp(qa, qb, u);
        assert!(qclose(v, want, 1e-13), "u = {u}: {v} vs {want}");
    }
}

#[test]
fn refusals() {
    let k = vkeys(&[(0.0, [0.0; 3]), (1.0, [1.0; 3]), (1.0, [2.0; 3])]);
    assert_eq!(
        Channel::new(k, Interpolation::Linear, Ends::Reflect),
        Err(ChannelError::NotIncreasing {
            key: 2,
            t: 1.0,
            prev: 1.0
        })
    );
    let k = vkeys(&[(0.0, [0.0; 3]), (1.0, [1.0; 3]), (2.0, [2.0; 3])]);
    assert_eq!(
        Channel::new(k.clone(), Interpolation::CatmullRom, Ends::Phantom),
        Err(ChannelError::TooFewForPhantom { count: 3 })
    );
    assert_eq!(
        Channel::new(k.clone(), Interpolation::Linear, Ends::Phantom),
        Err(ChannelError::PhantomNeedsCubic)
    );
    assert_eq!(
        Channel::new(k, Interpolation::CatmullRom, Ends::Cyclic),
        Err(ChannelError::CyclicNotClosed)
    );
    let k = vec![key(f64::NAN, 1.0)];
    assert_eq!(
        Channel::new(k, Interpolation::Step, Ends::Reflect),
        Err(ChannelError::NonFiniteTime { key: 0 })
    );
    // Rotations close up to sign.
    let q = DQuat::from_axis_angle(DVec3::X, 1.0);
    let r = DQuat::from_axis_angle(DVec3::Z, 1.0);
    let keys = vec![key(0.0, q), key(1.0, r), key(2.0, -q)];
    assert!(Channel::new(keys, Interpolation::CatmullRom, Ends::Cyclic).is_ok());
}

#[test]
fn phantom_runs_between_the_second_and_the_second_last_key() {
    let keys = vkeys(&[
        (0.0, [9.0; 3]),
        (1.0, [1.0; 3]),
        (2.0, [2.0; 3]),
        (3.0, [4.0; 3]),
        (4.0, [-9.0; 3]),
    ]);
    let c = Channel::new(keys, Interpolation::CatmullRom, Ends::Phantom).unwrap();
    assert_eq!(c.segments().len(), 2);
    assert_eq!(c.eval(0.5), Some(DVec3::ONE));
    assert_eq!(c.eval(3.5), Some(DVec3::splat(4.0)));
    // d_1 uses the phantom c_0: c_1 + (c_2 − c_0)/6.
    let d = c.segments()[0].bezier.d;
    assert!(
        close(d, DVec3::splat(1.0 + (2.0 - 9.0) / 6.0), 1e-15),
        "{d}"
    );
}

#[test]
fn cyclic_wraps_time() {
    let keys = vkeys(&[
        (0.0, [0.0; 3]),
        (1.0, [1.0, 0.0, 0.0]),
        (3.0, [0.0, 2.0, 0.0]),
        (4.0, [0.0; 3]),
    ]);
    for mode in ALL_MODES {
        let c = Channel::new(keys.clone(), mode, Ends::Cyclic).unwrap();
        for t in [0.3, 1.0, 2.2, 3.9] {
            let v = c.eval(t).unwrap();
            for p in [-8.0, -4.0, 4.0, 12.0] {
                let w = c.eval(t + p).unwrap();
                assert!(close(v, w, 1e-12), "{mode:?} t = {t} + {p}: {v} vs {w}");
            }
        }
    }
}

#[test]
fn bezier_uses_explicit_controls() {
    let mut keys = vkeys(&[(0.0, [0.0; 3]), (3.0, [2.0, 0.0, 0.0])]);
    keys[0].out = Some(DVec3::new(0.5, 1.0, 0.0));
    keys[1].inn = Some(DVec3::new(1.5, 1.0, 0.0));
    let c = Channel::new(keys.clone(), Interpolation::Bezier, Ends::Reflect).unwrap();
    let b = c.segments()[0].bezier;
    assert_eq!(
        (b.d, b.e),
        (DVec3::new(0.5, 1.0, 0.0), DVec3::new(1.5, 1.0, 0.0))
    );
    // Bernstein form at u = 1/2: (c0 + 3d + 3e + c1)/8.
    let v = c.eval(1.5).unwrap();
    assert!(close(v, DVec3::new(1.0, 0.75, 0.0), 1e-15), "{v}");
    // Catmull-Rom ignores them.
    let c = Channel::new(keys, Interpolation::CatmullRom, Ends::Reflect).unwrap();
    assert!(close(
        c.eval(1.5).unwrap(),
        DVec3::new(1.0, 0.0, 0.0),
        1e-15
    ));
}

/// The peers' workload S1 (see `benches/README.md`): uniform Catmull-Rom through
/// `P_k = (k, 2 sin 0.9k, 3 cos 0.6k)`; our non-uniform formula reduces to it, so the
/// checksums of the `splines` crate come out.
#[test]
fn s1_workload_checksums() {
    let keys = (0..10)
        .map(|k| {
            let k = k as f64;
            key(
                k,
                DVec3::new(k, 2.0 * (0.9 * k).sin(), 3.0 * (0.6 * k).cos()),
            )
        })
        .collect();
    let c = Channel::new(keys, Interpolation::CatmullRom, Ends::Reflect).unwrap();
    let n = 1_000_000;
    let mut sum = DVec3::ZERO;
    for i in 0..n {
        sum += c.eval(1.0 + 7.0 * (i as f64 / n as f64)).unwrap();
    }
    let mean = sum / n as f64;
    assert!(
        close(mean, DVec3::new(4.499996, 0.004168, -1.112688), 1e-6),
        "{mean}"
    );
    let v = c.eval(4.5).unwrap();
    assert!(close(v, DVec3::new(4.5, -1.554384, -2.704222), 1e-6), "{v}");
}

/// The controls are the spec's formulas for uneven spacing, ends included.
#[test]
fn uneven_spacing_controls_follow_the_spec() {
    let t = [0.0, 0.4, 1.5, 1.7, 3.0];
    let c: Vec<DVec3> = (0..5)
        .map(|k| DVec3::new(k as f64, (k * k) as f64 * 0.3, -(k as f64).sqrt()))
        .collect();
    let keys: Vec<_> = t.iter().zip(&c).map(|(&t, &v)| key(t, v)).collect();
    let ch = Channel::new(keys.clone(), Interpolation::CatmullRom, Ends::Reflect).unwrap();
    let s = ch.segments();
    for i in 1..3 {
        let h = t[i + 1] - t[i];
        let a = h / (3.0 * (t[i + 1] - t[i - 1]));
        let b = h / (3.0 * (t[i + 2] - t[i]));
        assert_eq!(s[i].bezier.d, c[i] + (c[i + 1] - c[i - 1]) * a, "d_{i}");
        assert_eq!(s[i].bezier.e, c[i + 1] + (c[i + 2] - c[i]) * -b, "e_{i}");
    }
    // Reflect: d_0 = c_0 + (c_1 − c_0)/3, e_{n−1} = c_n − (c_n − c_{n−1})/3.
    assert!(close(s[0].bezier.d, c[0] + (c[1] - c[0]) / 3.0, 1e-15));
    assert!(close(s[3].bezier.e, c[4] - (c[4] - c[3]) / 3.0, 1e-15));
    // Cyclic: c_{−1} = c_{n−1} at t_{n−1} − P, c_{n+1} = c_1 at t_1 + P.
    let mut ck = keys;
    ck[4].value = c[0];
    let cy = Channel::new(ck, Interpolation::CatmullRom, Ends::Cyclic).unwrap();
    let p = t[4] - t[0];
    let a0 = (t[1] - t[0]) / (3.0 * (t[1] - (t[3] - p)));
    let d0 = c[0] + (c[1] - c[3]) * a0;
    assert!(close(cy.segments()[0].bezier.d, d0, 1e-15));
    let b3 = (t[4] - t[3]) / (3.0 * (t[1] + p - t[3]));
    let e3 = c[0] - (c[1] - c[3]) * b3;
    assert!(close(cy.segments()[3].bezier.e, e3, 1e-15));
}

/// Regression: with these bezier controls (identities) the second segment's construction
/// arrives at −c_2; before the sign was carried from segment to segment, the output
/// components jumped from −c_2 to c_2 at t_2 (found by
/// `properties::bezier_segments_meet_their_keys_with_the_same_sign`).
#[test]
fn a_segment_arriving_at_the_antipode_flips_what_follows() {
    let q = |z: f64, w: f64| DQuat::from_xyzw(0.0, 0.0, z, w);
    let keys: Vec<Key<DQuat>> = [
        q(0.0, 1.0),
        q(-0.9277663991493313, 0.3731615047261487),
        q(0.964844924269254, 0.26281984725636237),
    ]
    .iter()
    .enumerate()
    .map(|(i, &v)| Key {
        t: i as f64,
        value: v,
        inn: Some(DQuat::IDENTITY),
        out: Some(DQuat::IDENTITY),
    })
    .collect();
    let c = Channel::new(keys, Interpolation::Bezier, Ends::Reflect).unwrap();
    let (before, at, after) = (
        c.eval(2.0 - 1e-9).unwrap(),
        c.eval(2.0).unwrap(),
        c.eval(3.0).unwrap(),
    );
    assert!(
        (before - at).length() < 1e-6 && at == after,
        "{before} {at} {after}"
    );
    assert!(qclose(at, q(0.964844924269254, 0.26281984725636237), 1e-15));
}

/// The fits are made once in `new`: evaluation is a pure function of the time, the same
/// bits in any order of evaluation (so the same for every thread count and frame split).
#[test]
fn evaluation_does_not_depend_on_what_was_evaluated_before() {
    let keys: Vec<Key<DQuat>> = (0..6)
        .map(|k| {
            key(
                k as f64 * 0.7,
                DQuat::from_euler(glam::EulerRot::XYZ, 0.3 * k as f64, 0.2, -0.1 * k as f64),
            )
        })
        .collect();
    let a = Channel::new(keys.clone(), Interpolation::CatmullRom, Ends::Reflect).unwrap();
    let b = Channel::new(keys, Interpolation::CatmullRom, Ends::Reflect).unwrap();
    assert!(a.fitted.iter().all(|&f| f), "these segments are fitted");
    let ts: Vec<f64> = (0..500).map(|i| i as f64 * 3.5 / 500.0).collect();
    let forward: Vec<DQuat> = ts.iter().map(|&t| a.eval(t).unwrap()).collect();
    for (i, &t) in ts.iter().enumerate().rev() {
        assert_eq!(b.eval(t).unwrap(), forward[i], "t = {t}");
    }
}
