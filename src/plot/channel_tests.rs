//! Tests of `channel.rs`.

use super::*;

#[test]
fn specs_parse_and_name_their_parts() {
    let s = ChannelSpec::parse("arm.translation.x").unwrap();
    assert_eq!(s.object, "arm");
    assert_eq!(s.component, ChannelComponent::TranslationX);
    let s = ChannelSpec::parse("robot.arm.rotation.angle").unwrap();
    assert_eq!(s.object, "robot.arm");
    assert_eq!(s.component, ChannelComponent::RotationAngle);
    assert_eq!(s.to_string(), "robot.arm.rotation.angle");
    assert!(ChannelSpec::parse("arm.translation.q").is_err());
    assert!(ChannelSpec::parse("arm.x").is_err());
    assert!(ChannelSpec::parse(".rotation.w").is_err());
    let l =
        ChannelSpec::parse_list(&["a.translation.x,a.translation.y", "camera.rotation.w"]).unwrap();
    assert_eq!(l.len(), 3);
    assert_eq!(l[2].object, "camera");
}

#[test]
fn angle_is_the_signed_rotation_angle_about_the_reference_axis() {
    let y = DVec3::Y;
    let q = DQuat::from_axis_angle(y, 90f64.to_radians());
    assert!((angle_degrees(q, y) - 90.0).abs() < 1e-9);
    // q and −q are one rotation: one angle.
    assert!((angle_degrees(-q, y) - 90.0).abs() < 1e-9);
    assert!(angle_degrees(DQuat::IDENTITY, y).abs() < 1e-12);
    // About −y, or by a negative angle about y: negative.
    let r = DQuat::from_axis_angle(y, -30f64.to_radians());
    assert!((angle_degrees(r, y) + 30.0).abs() < 1e-9);
    assert!((angle_degrees(-r, y) + 30.0).abs() < 1e-9);
    // Any rotation: the magnitude is its angle.
    let q = DQuat::from_axis_angle(DVec3::new(1.0, 2.0, 2.0).normalize(), 2.5);
    assert!((angle_degrees(q, y).abs() - 2.5f64.to_degrees()).abs() < 1e-9);
}

#[test]
fn angle_plot_of_a_one_axis_rotation_is_signed_and_passes_through_its_keys() {
    let key = |t: f64, deg: f64| crate::spline::Key {
        t,
        value: DQuat::from_axis_angle(DVec3::Z, deg.to_radians()),
        inn: None,
        out: None,
    };
    let ch = Channel::new(
        vec![key(0.0, 25.0), key(1.0, -10.0), key(2.0, 30.0)],
        Interpolation::CatmullRom,
        Ends::Reflect,
    )
    .unwrap();
    let a = reference_axis(&ch);
    assert!((a - DVec3::Z).length() < 1e-12, "{a}");
    let (curve, polygon, markers) = channel_series(
        &ch,
        |q| angle_degrees(q, a),
        hemisphere,
        DQuat::IDENTITY,
        (0.0, 2.0),
    );
    let keys: Vec<DVec2> = markers
        .iter()
        .filter(|m| m.kind == MarkerKind::Key)
        .map(|m| m.at)
        .collect();
    for (k, (t, deg)) in keys.iter().zip([(0.0, 25.0), (1.0, -10.0), (2.0, 30.0)]) {
        assert!((k.x - t).abs() < 1e-12 && (k.y - deg).abs() < 1e-9, "{k}");
    }
    // Controls at t_i + h/3 and t_i + 2h/3; polygon c0 d0 e0 c1 d1 e1 c2.
    assert_eq!(polygon.len(), 7);
    assert!((polygon[1].x - 1.0 / 3.0).abs() < 1e-12 && (polygon[2].x - 2.0 / 3.0).abs() < 1e-12);
    // The sampled curve goes through every key and has no jumps.
    let Curve::Polyline(pts) = curve else {
        panic!("polyline")
    };
    for (t, deg) in [(0.0, 25.0), (1.0, -10.0), (2.0, 30.0)] {
        let p = pts.iter().find(|p| (p.x - t).abs() < 1e-12).unwrap();
        assert!((p.y - deg).abs() < 1e-6, "{p}");
    }
    for w in pts.windows(2) {
        assert!((w[1].y - w[0].y).abs() < 3.0, "jump {} → {}", w[0], w[1]);
    }
}

/// A key written as `−q` (the second key below is the rotation of +60° about z, written
/// with `w < 0`) must be drawn on its curve, for every component: keys, controls and curve
/// on one hemisphere.
#[test]
fn a_key_written_as_minus_q_sits_on_its_curve() {
    let (s, c) = (30f64.to_radians().sin(), 30f64.to_radians().cos());
    let src = format!(
        "[[object]]\nname = \"a\"\nkeys = [\n  {{ t = 0, rotation = {{ w = 1, x = 0, y = 0, z = 0 }} }},\n  {{ t = 1, rotation = {{ w = {}, x = 0, y = 0, z = {} }} }},\n  {{ t = 2, rotation = {{ w = 1, x = 0, y = 0, z = 0 }} }},\n]\n",
        -c, -s
    );
    let scene = Scene::parse(&src, Path::new("minus-q.toml")).unwrap();
    for comp in ["w", "x", "y", "z", "angle"] {
        let spec = ChannelSpec::parse(&format!("a.rotation.{comp}")).unwrap();
        let series = series_for(&scene, &spec, TAB10[0]).unwrap();
        let Curve::Polyline(pts) = &series.curve else {
            panic!("polyline")
        };
        let keys: Vec<DVec2> = series
            .markers
            .iter()
            .filter(|m| m.kind == MarkerKind::Key)
            .map(|m| m.at)
            .collect();
        assert_eq!(keys.len(), 3);
        for k in &keys {
            let p = pts.iter().find(|p| (p.x - k.x).abs() < 1e-12).unwrap();
            assert!(
                (p.y - k.y).abs() < 1e-9,
                "{comp}: key {k} off its curve at {p}"
            );
        }
        // The control polygon starts and ends at the keys, and every control lies
        // within reach of the curve's value at its key (one hemisphere: no point near
        // the far side, at distance ≈ 2|c|).
        let first = series.polygon[0];
        let last = series.polygon[series.polygon.len() - 1];
        assert!((first - keys[0]).length() < 1e-9 && (last - keys[2]).length() < 1e-9);
        for (i, p) in series.polygon.iter().enumerate() {
            let key = keys[(i + 1) / 3];
            let tol = if comp == "angle" { 40.0 } else { 0.5 };
            assert!(
                (p.y - key.y).abs() < tol,
                "{comp}: point {i} {p} far from key {key}"
            );
        }
        // The curve itself has no jump.
        let jump = if comp == "angle" { 5.0 } else { 0.1 };
        for w in pts.windows(2) {
            assert!(
                (w[1].y - w[0].y).abs() < jump,
                "{comp}: jump {} → {}",
                w[0],
                w[1]
            );
        }
    }
}
