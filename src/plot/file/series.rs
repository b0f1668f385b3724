//! One `[[series]]` table → a [`Series`]: points checked and splined, the control points
//! given their roles (`c_i` keys, `d_i e_i` controls, phantom ends), polygon, markers,
//! tangents and the de Casteljau construction; or a scene channel for `kind = "channel"`.

use std::path::Path;

use glam::{DVec2, DVec3};
use toml::Spanned;

use super::{Ctx, Kind, MarkerSet, PolygonKind, RawSeries};
use crate::diag::SourceError;
use crate::plot::geometry::{self, View};
use crate::plot::{subscript, Construction, Curve, Marker, MarkerKind, Series, TAB10};
use crate::spline::{ChannelError, Ends};

pub(super) fn build_series(
    cx: &Ctx,
    s: &Spanned<RawSeries>,
    index: usize,
    view: View,
    dims: &mut Option<usize>,
) -> Result<Series, SourceError> {
    let r = s.get_ref();
    if r.kind == Kind::Channel {
        return channel_series(cx, s, index);
    }
    if r.scene.is_some() || r.channel.is_some() {
        return Err(cx
            .at(
                s.span(),
                "`scene` and `channel` apply only to kind = \"channel\"",
            )
            .with_help("remove them, or use kind = \"channel\""));
    }
    let Some(points) = &r.points else {
        return Err(cx
            .at(s.span(), "this series has no `points`")
            .with_help("add points = [[x, y], …] (or [x, y, z])"));
    };
    let pspan = points.span();
    // Points: all 2D or all 3D (across series too), finite.
    let mut pts = Vec::with_capacity(points.get_ref().len());
    for (i, p) in points.get_ref().iter().enumerate() {
        let coords = p.get_ref();
        let n = coords.len();
        if n != 2 && n != 3 {
            return Err(cx
                .at(p.span(), format!("point {i} has {n} coordinates"))
                .with_help("write [x, y] or [x, y, z]"));
        }
        match *dims {
            None => *dims = Some(n),
            Some(d) if d != n => {
                return Err(cx
                    .at(
                        p.span(),
                        format!("point {i} is {n}D but the plot's first point is {d}D"),
                    )
                    .with_help("give every point of the plot the same number of coordinates"));
            }
            _ => {}
        }
        let mut v = [0.0; 3];
        for (k, c) in coords.iter().enumerate() {
            v[k] = cx.finite(c, &format!("coordinate {k} of point {i}"))?;
        }
        if v.iter().any(|x| x.abs() > 1e150) {
            return Err(cx
                .at(p.span(), format!("point {i} is too far out"))
                .with_help("keep coordinates below 1e150 in magnitude"));
        }
        pts.push(DVec3::from_array(v));
    }
    if pts.len() > 1_000_000 {
        return Err(cx
            .at(pspan, "more than a million points")
            .with_help("thin the data"));
    }
    let n = pts.len();
    let ends = r.ends.unwrap_or_default();
    if r.kind != Kind::CatmullRom && (r.ends.is_some() || r.times.is_some()) {
        return Err(cx
            .at(
                s.span(),
                "`ends` and `times` apply only to kind = \"catmull-rom\"",
            )
            .with_help("remove them, or use kind = \"catmull-rom\""));
    }
    let default_color = TAB10[index % TAB10.len()];
    let color = match &r.color {
        Some(c) => cx.plot_color(c)?,
        None => default_color,
    };

    // The curve and the roles of its control points.
    let (segs, key_idx): (Option<geometry::Segments>, Vec<usize>) = match r.kind {
        Kind::Bezier => {
            if n < 4 || (n - 1) % 3 != 0 {
                let lo = if n < 4 { 4 } else { 3 * ((n - 1) / 3) + 1 };
                return Err(cx
                    .at(pspan, format!("a Bezier chain needs 3k + 1 control points (c0, d0, e0, c1, …), found {n}"))
                    .with_help(format!("use {lo} or {} points", lo + 3)));
            }
            (
                Some(geometry::bezier_chain(&pts)),
                (0..n).step_by(3).collect(),
            )
        }
        Kind::CatmullRom => {
            let need = match ends {
                Ends::Reflect => 2,
                Ends::Cyclic => 3,
                Ends::Phantom => 4,
            };
            if n < need {
                return Err(cx
                    .at(pspan, format!("a Catmull-Rom curve with {} ends needs at least {need} points, found {n}", ends.name()))
                    .with_help("add points, or choose other ends"));
            }
            let times = r.times.unwrap_or_default().of(&pts);
            let segs = geometry::catmull_rom(&pts, &times, ends).map_err(|e| match e {
                ChannelError::NotIncreasing { key, .. } => cx
                    .at(points.get_ref()[key].span(), format!("point {key} coincides with point {}: its chord-length parameter does not increase", key - 1))
                    .with_help("remove the repeated point, or use times = \"uniform\""),
                ChannelError::CyclicNotClosed => cx
                    .at(points.get_ref()[n - 1].span(), "cyclic ends: the last point must equal the first, to close the loop")
                    .with_help("repeat the first point at the end"),
                other => cx.at(pspan, other.to_string()),
            })?;
            let key_idx = if ends == Ends::Phantom {
                (1..n - 1).collect()
            } else {
                (0..n).collect()
            };
            (Some(segs), key_idx)
        }
        Kind::Polyline | Kind::Channel | Kind::Patch => {
            if n < 2 {
                return Err(cx
                    .at(
                        pspan,
                        format!("a polyline needs at least 2 points, found {n}"),
                    )
                    .with_help("add points"));
            }
            (None, (0..n).collect())
        }
    };
    let samples = match &r.samples {
        None => None,
        Some(v) => {
            let x = *v.get_ref();
            if !(2..=1_000_000).contains(&x) {
                return Err(cx
                    .at(v.span(), format!("samples = {x} is out of range"))
                    .with_help("use 2 to 1000000 samples, or leave it out to draw exact cubics"));
            }
            Some(x as usize)
        }
    };
    let projected = segs.as_ref().map(|s| s.project(view));
    let curve = match (&projected, samples) {
        (Some(p), Some(k)) => Curve::Polyline(geometry::sample_chain(p, k)),
        (Some(p), None) => Curve::Bezier(p.clone()),
        (None, _) => Curve::Polyline(pts.iter().map(|&p| view.project(p)).collect()),
    };
    let mut series = Series::new(curve, color);
    style(cx, r, &mut series)?;
    let labels = r.labels.unwrap_or(false);

    // Control points in order c0 d0 e0 c1 … with their roles.
    let mut ctrl: Vec<(DVec2, MarkerKind, String)> = Vec::new();
    match &projected {
        Some(p) if r.kind != Kind::Polyline => {
            let first = key_idx[0];
            if ends == Ends::Phantom && r.kind == Kind::CatmullRom {
                ctrl.push((view.project(pts[0]), MarkerKind::Phantom, subscript('c', 0)));
            }
            for (i, b) in p.iter().enumerate() {
                let ki = first + i;
                ctrl.push((b.c0, MarkerKind::Key, subscript('c', ki)));
                ctrl.push((b.d, MarkerKind::Control, subscript('d', ki)));
                ctrl.push((b.e, MarkerKind::Control, subscript('e', ki)));
            }
            if let Some(b) = p.last() {
                let last = first + p.len();
                let cyclic_close = ends == Ends::Cyclic && r.kind == Kind::CatmullRom;
                if !cyclic_close {
                    ctrl.push((b.c1, MarkerKind::Key, subscript('c', last)));
                }
            }
            if ends == Ends::Phantom && r.kind == Kind::CatmullRom {
                ctrl.push((
                    view.project(pts[n - 1]),
                    MarkerKind::Phantom,
                    subscript('c', n - 1),
                ));
            }
        }
        _ => {
            for (i, &p) in pts.iter().enumerate() {
                ctrl.push((view.project(p), MarkerKind::Key, subscript('c', i)));
            }
        }
    }
    let default_polygon = if r.kind == Kind::Polyline {
        PolygonKind::None
    } else {
        PolygonKind::Bezier
    };
    series.polygon = match r.polygon.unwrap_or(default_polygon) {
        PolygonKind::None => Vec::new(),
        PolygonKind::Points => pts.iter().map(|&p| view.project(p)).collect(),
        PolygonKind::Bezier => match &projected {
            Some(p) => {
                let mut v = vec![];
                if let Some(b) = p.first() {
                    v.push(b.c0);
                }
                for b in p {
                    v.extend([b.d, b.e, b.c1]);
                }
                v
            }
            None => pts.iter().map(|&p| view.project(p)).collect(),
        },
    };
    let default_markers = if r.kind == Kind::Polyline {
        MarkerSet::None
    } else {
        MarkerSet::All
    };
    let set = r.markers.unwrap_or(default_markers);
    series.markers = ctrl
        .into_iter()
        .filter(|(_, kind, _)| match set {
            MarkerSet::All => true,
            MarkerSet::Points => *kind != MarkerKind::Control,
            MarkerSet::None => false,
        })
        .map(|(at, kind, label)| Marker {
            at,
            kind,
            label: if labels { label } else { String::new() },
        })
        .collect();

    if r.tangents.unwrap_or(false) {
        let Some(sg) = &segs else {
            return Err(cx
                .at(
                    s.span(),
                    "tangents need a curve (kind = \"bezier\" or \"catmull-rom\")",
                )
                .with_help("remove `tangents`"));
        };
        let k = cx.number_in(&r.tangent_scale, 1.0, 1e-6, 1e6, "tangent_scale")?;
        series.tangents = sg
            .tangents()
            .into_iter()
            .map(|(p, v)| (view.project(p), view.project(v * k)))
            .collect();
        if ends == Ends::Cyclic && r.kind == Kind::CatmullRom {
            series.tangents.pop();
        }
    } else if let Some(v) = &r.tangent_scale {
        return Err(cx
            .at(v.span(), "tangent_scale without tangents = true")
            .with_help("add tangents = true"));
    }

    if let Some(u) = &r.construction {
        let uu = cx.finite(u, "construction")?;
        if !(0.0..=1.0).contains(&uu) {
            return Err(cx
                .at(
                    u.span(),
                    format!("construction = {uu}: the parameter u must be in [0, 1]"),
                )
                .with_help("e.g. construction = 0.5"));
        }
        let Some(p) = &projected else {
            return Err(cx
                .at(u.span(), "a de Casteljau construction needs a curve (kind = \"bezier\" or \"catmull-rom\")")
                .with_help("remove `construction`"));
        };
        let seg = match &r.construction_segment {
            None => 0,
            Some(v) => {
                let x = *v.get_ref();
                if x < 0 || x as usize >= p.len() {
                    return Err(cx
                        .at(
                            v.span(),
                            format!(
                                "construction_segment = {x}, but the curve has {} segments",
                                p.len()
                            ),
                        )
                        .with_help(format!("use 0 to {}", p.len() - 1)));
                }
                x as usize
            }
        };
        let b = p[seg];
        series.construction = Some(Construction {
            u: uu,
            bezier: b,
            points: b.construction(uu),
            labels,
        });
    } else if let Some(v) = &r.construction_segment {
        return Err(cx
            .at(v.span(), "construction_segment without construction = u")
            .with_help("add construction = 0.5"));
    }
    Ok(series)
}

/// The options every kind of series shares: label, widths, colours of markers and polygon.
pub(super) fn style(cx: &Ctx, r: &RawSeries, series: &mut Series) -> Result<(), SourceError> {
    if let Some(l) = &r.label {
        series.label = l.clone();
    }
    series.width = cx.number_in(&r.width, 2.0, 0.0, 100.0, "width")?;
    series.marker_radius = cx.number_in(&r.marker_radius, 4.0, 0.0, 100.0, "marker_radius")?;
    series.polygon_width = cx.number_in(&r.polygon_width, 1.0, 0.0, 100.0, "polygon_width")?;
    if let Some(c) = &r.marker_color {
        series.marker_color = cx.plot_color(c)?;
    }
    if let Some(c) = &r.polygon_color {
        series.polygon_color = cx.plot_color(c)?;
    }
    Ok(())
}

/// `kind = "channel"`: a scene's channel against time (see [`super::channel`]). The scene
/// path is relative to the plot file.
fn channel_series(cx: &Ctx, s: &Spanned<RawSeries>, index: usize) -> Result<Series, SourceError> {
    let r = s.get_ref();
    let (Some(scene_rel), Some(chan)) = (&r.scene, &r.channel) else {
        return Err(cx
            .at(s.span(), "kind = \"channel\" needs `scene` and `channel`")
            .with_help("add scene = \"../robot-arm.toml\" and channel = \"arm.translation.x\""));
    };
    refuse_options(
        cx,
        s.span(),
        "channel",
        &[
            ("points", r.points.is_some()),
            ("ends", r.ends.is_some()),
            ("times", r.times.is_some()),
            ("samples", r.samples.is_some()),
            ("labels", r.labels.is_some()),
            ("tangents", r.tangents.is_some()),
            ("construction", r.construction.is_some()),
        ],
        ": the scene's keys and interpolation define the curve",
    )?;
    let dir = cx.file.parent().unwrap_or(Path::new(""));
    let scene_path = dir.join(scene_rel.get_ref());
    let scene = crate::scene::Scene::load(&scene_path).map_err(|e| match e {
        crate::scene::LoadError::Invalid(se) => se,
        crate::scene::LoadError::Io { source, .. } => cx
            .at(
                scene_rel.span(),
                format!("cannot read the scene {}: {source}", scene_path.display()),
            )
            .with_help("the path is relative to the plot file"),
        e @ (crate::scene::LoadError::Gltf(_) | crate::scene::LoadError::Option(_)) => cx
            .at(scene_rel.span(), e.to_string())
            .with_help("the scene is a TOML or glTF file, relative to the plot file"),
    })?;
    let spec = crate::plot::ChannelSpec::parse(chan.get_ref())
        .map_err(|e| cx.at(chan.span(), e.to_string()))?;
    let color = match &r.color {
        Some(c) => cx.plot_color(c)?,
        None => TAB10[index % TAB10.len()],
    };
    let mut series = crate::plot::channel::series_for(&scene, &spec, color).ok_or_else(|| {
        cx.at(
            chan.span(),
            format!(
                "the scene {} has no object `{}`",
                scene_path.display(),
                spec.object
            ),
        )
        .with_help(format!(
            "channels of the scene: {}",
            crate::plot::channel::available_channels(&scene).join("; ")
        ))
    })?;
    if r.color.is_some() && r.polygon_color.is_none() {
        series.polygon_color = crate::plot::channel::lighten(color, 0.45);
    }
    series.marker_color = color;
    style(cx, r, &mut series)?;
    match r.polygon {
        Some(PolygonKind::None) => series.polygon.clear(),
        Some(PolygonKind::Points) => {
            let keys: Vec<DVec2> = series
                .markers
                .iter()
                .filter(|m| m.kind != MarkerKind::Control)
                .map(|m| m.at)
                .collect();
            series.polygon = keys;
        }
        _ => {}
    }
    match r.markers {
        Some(MarkerSet::None) => series.markers.clear(),
        Some(MarkerSet::Points) => series.markers.retain(|m| m.kind != MarkerKind::Control),
        _ => {}
    }
    Ok(series)
}

/// Refuses the first option set in `options` that a series of `kind` does not take, at the
/// series' span, with "remove `name`" and `why` as the help.
pub(super) fn refuse_options(
    cx: &Ctx,
    span: std::ops::Range<usize>,
    kind: &str,
    options: &[(&str, bool)],
    why: &str,
) -> Result<(), SourceError> {
    match options.iter().find(|(_, set)| *set) {
        Some((name, _)) => Err(cx
            .at(
                span,
                format!("`{name}` does not apply to kind = \"{kind}\""),
            )
            .with_help(format!("remove `{name}`{why}"))),
        None => Ok(()),
    }
}
