//! Channel plots: a scene's animation channels as curves `c(t)` against time, the view of an
//! animation curve editor.
//!
//! For a channel with keys `c_i` at `t_i` and segment controls `d_i, e_i` (from
//! [`crate::Channel::segments`]), one component is drawn as
//!
//! - keys at `(t_i, c_i)` (filled discs; phantom end keys hollow),
//! - controls at `(t_i + h_i/3, d_i)` and `(t_i + 2h_i/3, e_i)` (hollow squares), joined by the
//!   control polygon `c_0 d_0 e_0 c_1 …` — for translations this is exactly the Bezier
//!   polygon of the graph `(t, c(t))`, since `t(u) = t_i + h_i u` has the controls
//!   `t_i, t_i + h_i/3, t_i + 2h_i/3, t_{i+1}`;
//! - the curve sampled densely with [`crate::Channel::eval`] (64 samples per segment, key
//!   times included), over `[t_0, t_n]`.
//!
//! Rotations: the components `.w .x .y .z` are those of the unit quaternions the channel
//! holds (keys as loaded, normalised; the controls `d_i, e_i` are quaternions too, and their
//! components are plotted). `q` and `−q` are one rotation: the curve carries one sign from
//! segment to segment (see [`crate::Channel::new`]), and every key and control is drawn with
//! the sign that puts it beside the curve (`±c` with `c · c(t) ≥ 0`), so a key written as
//! `−q` sits on its curve. `.angle` is the rotation angle in degrees of the key, of the control rotation, and of
//! the sampled value, signed about the channel's reference axis (see [`angle_degrees`]). Step channels are drawn as
//! steps, with no controls; linear ones without controls (their controls lie on the line).

use std::path::Path;

use glam::{DQuat, DVec2, DVec3};

use super::{Curve, Marker, MarkerKind, Plot, PlotError, Series, TAB10};
use crate::anim::Animation;
use crate::scene::Scene;
use crate::spline::{Channel, Ends, Interpolation, SplineValue};

/// One component of an object's (or the camera's) translation or rotation channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChannelComponent {
    /// `.translation.x`
    TranslationX,
    /// `.translation.y`
    TranslationY,
    /// `.translation.z`
    TranslationZ,
    /// Rotation angle in degrees.
    RotationAngle,
    /// `.rotation.w`: the quaternion's scalar part.
    RotationW,
    /// `.rotation.x`
    RotationX,
    /// `.rotation.y`
    RotationY,
    /// `.rotation.z`
    RotationZ,
    /// `.scale.x`
    ScaleX,
    /// `.scale.y`
    ScaleY,
    /// `.scale.z`
    ScaleZ,
}

impl ChannelComponent {
    /// The suffix after the object name, e.g. `translation.x`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            ChannelComponent::TranslationX => "translation.x",
            ChannelComponent::TranslationY => "translation.y",
            ChannelComponent::TranslationZ => "translation.z",
            ChannelComponent::RotationAngle => "rotation.angle",
            ChannelComponent::RotationW => "rotation.w",
            ChannelComponent::RotationX => "rotation.x",
            ChannelComponent::RotationY => "rotation.y",
            ChannelComponent::RotationZ => "rotation.z",
            ChannelComponent::ScaleX => "scale.x",
            ChannelComponent::ScaleY => "scale.y",
            ChannelComponent::ScaleZ => "scale.z",
        }
    }

    const ALL: [ChannelComponent; 11] = [
        ChannelComponent::TranslationX,
        ChannelComponent::TranslationY,
        ChannelComponent::TranslationZ,
        ChannelComponent::RotationAngle,
        ChannelComponent::RotationW,
        ChannelComponent::RotationX,
        ChannelComponent::RotationY,
        ChannelComponent::RotationZ,
        ChannelComponent::ScaleX,
        ChannelComponent::ScaleY,
        ChannelComponent::ScaleZ,
    ];
}

/// `OBJECT.translation.x` etc.; `camera` names the camera.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ChannelSpec {
    /// The object's name (`camera` for the camera).
    pub object: String,
    /// Which component of its channels.
    pub component: ChannelComponent,
}

impl ChannelSpec {
    /// Parses `OBJECT.translation.{x,y,z}` or `OBJECT.rotation.{angle,w,x,y,z}`. The object
    /// name is everything before the last two dots, so it may itself contain dots.
    pub fn parse(spec: &str) -> Result<ChannelSpec, PlotError> {
        let bad = |why: &str| PlotError::BadChannelSpec {
            spec: spec.to_string(),
            why: why.to_string(),
        };
        let s = spec.trim();
        let mut parts = s.rsplitn(3, '.');
        let (comp, chan, obj) = (parts.next(), parts.next(), parts.next());
        let (Some(comp), Some(chan), Some(obj)) = (comp, chan, obj) else {
            return Err(bad("expected OBJECT.CHANNEL.COMPONENT"));
        };
        if obj.is_empty() {
            return Err(bad("the object name is empty"));
        }
        let suffix = format!("{chan}.{comp}");
        let component = ChannelComponent::ALL
            .into_iter()
            .find(|c| c.name() == suffix)
            .ok_or_else(|| bad(&format!("`{suffix}` is not a channel component")))?;
        Ok(ChannelSpec {
            object: obj.to_string(),
            component,
        })
    }

    /// Parses a list of specs, each possibly a comma list (`a.translation.x,a.translation.y`).
    pub fn parse_list<S: AsRef<str>>(specs: &[S]) -> Result<Vec<ChannelSpec>, PlotError> {
        let mut out = Vec::new();
        for s in specs {
            for part in s.as_ref().split(',').filter(|p| !p.trim().is_empty()) {
                out.push(ChannelSpec::parse(part)?);
            }
        }
        Ok(out)
    }
}

impl std::fmt::Display for ChannelSpec {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}.{}", self.object, self.component.name())
    }
}

/// Every channel spec a scene offers, objects in file order, then the camera.
#[must_use]
pub fn available_channels(scene: &Scene) -> Vec<String> {
    let mut names: Vec<String> = scene.pose_names();
    // Without a glTF camera node the camera is the TOML one (or the fixed automatic one).
    if scene.camera.node.is_some() {
        names.retain(|n| n != "camera");
    }
    names
        .iter()
        .map(|n| {
            format!(
                "{n}.translation.{{x,y,z}}  {n}.rotation.{{angle,w,x,y,z}}  {n}.scale.{{x,y,z}}"
            )
        })
        .collect()
}

fn find<'a>(scene: &'a Scene, name: &str) -> Option<&'a Animation> {
    scene
        .objects()
        .iter()
        .find(|o| o.name == name)
        .map(|o| &o.animation)
        .or_else(|| (name == "camera").then_some(&scene.camera.animation))
}

/// Signed rotation angle of `q` in degrees, in `[−180, 180]`: the magnitude is the rotation
/// angle `2·atan2(|v|, |w|)` (`v = (x, y, z)`), the sign is `+` when the rotation's axis
/// (taken for `q` or `−q`, whichever has `w ≥ 0`) points along the reference axis `a`
/// (`v·a·sign(w) ≥ 0`). For rotations about one fixed axis this is the angle about it,
/// continuous through zero.
#[must_use]
fn angle_degrees(q: DQuat, a: DVec3) -> f64 {
    let v = DVec3::new(q.x, q.y, q.z);
    let mag = 2.0 * v.length().atan2(q.w.abs()).to_degrees();
    let w_sign = if q.w < 0.0 { -1.0 } else { 1.0 };
    if v.dot(a) * w_sign < 0.0 {
        -mag
    } else {
        mag
    }
}

/// The reference axis of a rotation channel's `.angle`: the axis of its key with the largest
/// rotation (oriented for `w ≥ 0`); `+z` when every key is the identity.
fn reference_axis(ch: &Channel<DQuat>) -> DVec3 {
    ch.keys()
        .iter()
        .map(|k| {
            let q = if k.value.w < 0.0 { -k.value } else { k.value };
            DVec3::new(q.x, q.y, q.z)
        })
        .max_by(|a, b| a.length().total_cmp(&b.length()))
        .filter(|v| v.length() > 1e-9)
        .map_or(DVec3::Z, |v| v.normalize())
}

/// Samples per segment of a channel plot's curve.
const SAMPLES_PER_SEGMENT: usize = 64;

/// Keys, controls and a dense curve of one scalar view of a channel.
///
/// `align(v, r)` returns the representative of value `v` that lies beside the curve's value
/// `r` (for quaternions `±v`, whichever has `v·r ≥ 0`; the identity for vectors): keys and
/// controls are drawn with it, so that a key written as `−q` sits on the curve, which carries
/// one sign from segment to segment.
fn channel_series<T: SplineValue>(
    ch: &Channel<T>,
    comp: impl Fn(T) -> f64,
    align: impl Fn(T, T) -> T,
    identity: T,
    fallback_span: (f64, f64),
) -> (Curve, Vec<DVec2>, Vec<Marker>) {
    let keys = ch.keys();
    // The curve's own representative of `v` at time `t`.
    let on_curve = |v: T, t: f64| ch.eval(t).map_or(v, |r| align(v, r));
    if keys.is_empty() {
        let v = comp(identity);
        let curve = Curve::Polyline(vec![
            DVec2::new(fallback_span.0, v),
            DVec2::new(fallback_span.1, v),
        ]);
        return (curve, Vec::new(), Vec::new());
    }
    let (t0, tn) = (keys[0].t, keys[keys.len() - 1].t);
    let cubic = ch.interpolation().is_cubic();
    let phantom = ch.ends() == Ends::Phantom && cubic;
    let mut markers = Vec::new();
    let mut polygon = Vec::new();
    // Keys.
    for (i, k) in keys.iter().enumerate() {
        let kind = if phantom && (i == 0 || i == keys.len() - 1) {
            MarkerKind::Phantom
        } else {
            MarkerKind::Key
        };
        markers.push(Marker {
            at: DVec2::new(k.t, comp(on_curve(k.value, k.t))),
            kind,
            label: String::new(),
        });
    }
    // Controls and polygon.
    if cubic {
        for (i, seg) in ch.segments().iter().enumerate() {
            let h = seg.t1 - seg.t0;
            let b = seg.bezier;
            // d lies beside c0 and e beside c1: each takes the curve's sign at its key.
            let pts = [
                DVec2::new(seg.t0, comp(on_curve(b.c0, seg.t0))),
                DVec2::new(seg.t0 + h / 3.0, comp(on_curve(b.d, seg.t0))),
                DVec2::new(seg.t0 + 2.0 * h / 3.0, comp(on_curve(b.e, seg.t1))),
                DVec2::new(seg.t1, comp(on_curve(b.c1, seg.t1))),
            ];
            if i == 0 {
                polygon.push(pts[0]);
            }
            polygon.extend_from_slice(&pts[1..]);
            for p in [pts[1], pts[2]] {
                markers.push(Marker {
                    at: p,
                    kind: MarkerKind::Control,
                    label: String::new(),
                });
            }
        }
    }
    // The curve.
    let mut pts = Vec::new();
    if keys.len() == 1 {
        let v = comp(on_curve(keys[0].value, t0));
        pts.push(DVec2::new(fallback_span.0.min(t0), v));
        pts.push(DVec2::new(fallback_span.1.max(t0), v));
    } else if ch.interpolation() == Interpolation::Step {
        for (i, k) in keys.iter().enumerate() {
            let v = comp(on_curve(k.value, k.t));
            if i > 0 {
                let prev = comp(on_curve(keys[i - 1].value, keys[i - 1].t));
                pts.push(DVec2::new(k.t, prev));
            }
            pts.push(DVec2::new(k.t, v));
        }
    } else {
        for w in keys.windows(2) {
            let (a, b) = (w[0].t, w[1].t);
            for j in 0..SAMPLES_PER_SEGMENT {
                let t = a + (b - a) * j as f64 / SAMPLES_PER_SEGMENT as f64;
                if let Some(v) = ch.eval(t) {
                    pts.push(DVec2::new(t, comp(v)));
                }
            }
        }
        if let Some(v) = ch.eval(tn) {
            pts.push(DVec2::new(tn, comp(v)));
        }
    }
    (Curve::Polyline(pts), polygon, markers)
}

/// `±q`, whichever lies on the hemisphere of `r` (`q·r ≥ 0`).
#[must_use]
fn hemisphere(q: DQuat, r: DQuat) -> DQuat {
    if q.dot(r) < 0.0 {
        -q
    } else {
        q
    }
}

/// The series of one channel spec in `scene`, in colour `color`; `None` when the scene has
/// no such object.
pub(crate) fn series_for(scene: &Scene, spec: &ChannelSpec, color: super::Rgba8) -> Option<Series> {
    let span = (scene.render.start, scene.render.end);
    let toml = if spec.object == "camera" && scene.camera.node.is_some() {
        None
    } else {
        find(scene, &spec.object)
    };
    let Some(anim) = toml else {
        let target = match (spec.object.as_str(), scene.camera.node) {
            ("camera", Some((m, node))) => Some((&*scene.models[m].model, node)),
            _ => gltf_node(scene, &spec.object),
        };
        let (model, node) = target?;
        let (curve, polygon, markers) = gltf_series(model, node, spec.component, span);
        let mut s = Series::new(curve, color);
        s.label = spec.to_string();
        s.polygon = polygon;
        s.polygon_color = lighten(color, 0.45);
        s.markers = markers;
        return Some(s);
    };
    use ChannelComponent as C;
    let tr = &anim.translation;
    let rot = &anim.rotation;
    let sc = &anim.scale;
    let same = |v: DVec3, _: DVec3| v;
    let (curve, polygon, markers) = match spec.component {
        C::ScaleX => channel_series(sc, |v: DVec3| v.x, same, DVec3::ONE, span),
        C::ScaleY => channel_series(sc, |v: DVec3| v.y, same, DVec3::ONE, span),
        C::ScaleZ => channel_series(sc, |v: DVec3| v.z, same, DVec3::ONE, span),
        C::TranslationX => channel_series(tr, |v: DVec3| v.x, same, DVec3::ZERO, span),
        C::TranslationY => channel_series(tr, |v: DVec3| v.y, same, DVec3::ZERO, span),
        C::TranslationZ => channel_series(tr, |v: DVec3| v.z, same, DVec3::ZERO, span),
        C::RotationAngle => {
            let a = reference_axis(rot);
            channel_series(
                rot,
                |q| angle_degrees(q, a),
                hemisphere,
                DQuat::IDENTITY,
                span,
            )
        }
        C::RotationW => channel_series(rot, |q: DQuat| q.w, hemisphere, DQuat::IDENTITY, span),
        C::RotationX => channel_series(rot, |q: DQuat| q.x, hemisphere, DQuat::IDENTITY, span),
        C::RotationY => channel_series(rot, |q: DQuat| q.y, hemisphere, DQuat::IDENTITY, span),
        C::RotationZ => channel_series(rot, |q: DQuat| q.z, hemisphere, DQuat::IDENTITY, span),
    };
    let mut s = Series::new(curve, color);
    s.label = spec.to_string();
    s.polygon = polygon;
    s.polygon_color = lighten(color, 0.45);
    s.markers = markers;
    Some(s)
}

impl Plot {
    /// A channel plot of `specs` in `scene` (file `scene_path`, for messages and the title):
    /// one series per spec, colours from [`TAB10`], time on the x axis.
    pub fn from_channels(
        scene: &Scene,
        scene_path: &Path,
        specs: &[ChannelSpec],
    ) -> Result<Plot, PlotError> {
        if specs.is_empty() {
            return Err(PlotError::NoChannels);
        }
        let mut plot = Plot {
            x_label: "time (s)".into(),
            ..Plot::default()
        };
        for (k, spec) in specs.iter().enumerate() {
            let s = series_for(scene, spec, TAB10[k % TAB10.len()]).ok_or_else(|| {
                PlotError::UnknownChannel {
                    scene: scene_path.to_path_buf(),
                    spec: spec.to_string(),
                    available: available_channels(scene),
                }
            })?;
            plot.series.push(s);
        }
        if specs.len() == 1 {
            plot.y_label = specs[0].to_string();
            if specs[0].component == ChannelComponent::RotationAngle {
                plot.y_label.push_str(" (degrees)");
            }
        }
        plot.title = scene_path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        Ok(plot)
    }
}

/// `c` moved a fraction `k` of the way to white.
pub(crate) fn lighten(c: super::Rgba8, k: f64) -> super::Rgba8 {
    let l = |v: u8| (f64::from(v) + (255.0 - f64::from(v)) * k).round() as u8;
    [l(c[0]), l(c[1]), l(c[2]), c[3]]
}

#[path = "channel_gltf.rs"]
mod gltf;
use self::gltf::{gltf_node, gltf_series};

#[cfg(test)]
#[path = "channel_tests.rs"]
mod tests;
