//! Channel plots of glTF nodes: a node's sampler channels, drawn like TOML channels.

use glam::{DQuat, DVec2, DVec3};

use super::{angle_degrees, channel_series, hemisphere, reference_axis, ChannelComponent};
use crate::plot::{Curve, Marker};
use crate::scene::Scene;
use crate::spline::{Channel, Ends, Interpolation};

/// A glTF node of the scene named `name` (with its model's prefix): the model and the node.
pub(super) fn gltf_node<'a>(
    scene: &'a Scene,
    name: &str,
) -> Option<(&'a crate::gltf::Model, usize)> {
    scene.models.iter().find_map(|m| {
        m.model
            .objects
            .iter()
            .find(|&&i| {
                name.strip_prefix(m.prefix.as_str()) == Some(m.model.nodes[i].name.as_str())
            })
            .map(|&i| (&*m.model, i))
    })
}

/// A glTF node's channel: its sampler channels, or a flat line at its static value. A
/// `CUBICSPLINE` rotation is plotted from its 4-vector Bezier controls, each normalised.
pub(super) fn gltf_series(
    model: &crate::gltf::Model,
    node: usize,
    comp: ChannelComponent,
    span: (f64, f64),
) -> (Curve, Vec<DVec2>, Vec<Marker>) {
    use crate::gltf::{Local, RotationChannel};
    use ChannelComponent as C;
    let n = &model.nodes[node];
    let rest = match n.local {
        Local::Trs { t, r, s } => crate::gltf::Trs { t, r, s },
        Local::Matrix(m) => crate::gltf::decompose(&m),
    };
    let empty3 = || {
        Channel::<DVec3>::new(Vec::new(), Interpolation::Linear, Ends::Reflect).expect("no keys")
    };
    let vec = |ch: &Option<Channel<DVec3>>, rest: DVec3, f: fn(DVec3) -> f64| match ch {
        Some(c) => channel_series(c, f, |v, _| v, rest, span),
        None => channel_series(&empty3(), f, |v, _| v, rest, span),
    };
    let qcomp = |q: DQuat, a: DVec3| -> f64 {
        match comp {
            C::RotationAngle => angle_degrees(q, a),
            C::RotationW => q.w,
            C::RotationX => q.x,
            C::RotationY => q.y,
            _ => q.z,
        }
    };
    match comp {
        C::TranslationX => vec(&n.translation, rest.t, |v| v.x),
        C::TranslationY => vec(&n.translation, rest.t, |v| v.y),
        C::TranslationZ => vec(&n.translation, rest.t, |v| v.z),
        C::ScaleX => vec(&n.scale, rest.s, |v| v.x),
        C::ScaleY => vec(&n.scale, rest.s, |v| v.y),
        C::ScaleZ => vec(&n.scale, rest.s, |v| v.z),
        _ => match &n.rotation {
            Some(RotationChannel::Slerp(ch)) => {
                let a = reference_axis(ch);
                channel_series(ch, |q| qcomp(q, a), hemisphere, rest.r, span)
            }
            Some(RotationChannel::Components(ch)) => {
                let unit = |v: glam::DVec4| {
                    let l = v.length();
                    if l > 0.0 {
                        DQuat::from_vec4(v / l)
                    } else {
                        DQuat::IDENTITY
                    }
                };
                let keys: Vec<crate::spline::Key<DQuat>> = ch
                    .keys()
                    .iter()
                    .map(|k| crate::spline::Key {
                        t: k.t,
                        value: unit(k.value),
                        inn: None,
                        out: None,
                    })
                    .collect();
                let axis_of = Channel::new(keys, Interpolation::Linear, Ends::Reflect)
                    .map_or(DVec3::Z, |c| reference_axis(&c));
                channel_series(
                    ch,
                    |v| qcomp(unit(v), axis_of),
                    |v, _| v,
                    glam::DVec4::from(rest.r),
                    span,
                )
            }
            None => {
                let empty = Channel::<DQuat>::new(Vec::new(), Interpolation::Linear, Ends::Reflect)
                    .expect("no keys");
                channel_series(&empty, |q| qcomp(q, DVec3::Z), hemisphere, rest.r, span)
            }
        },
    }
}
