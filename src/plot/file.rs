//! Plot files (TOML) → a validated [`Plot`]. Every refusal names the file, line and column.
//!
//! ```toml
//! [figure]                # all optional
//! width = 800             # figure pixels
//! height = 600
//! scale = 1.0             # pixel density: the PNG is width·scale × height·scale
//! background = "#ffffff"
//! title = "Catmull-Rom through 8 points"
//! font_size = 14          # tick labels, px per em
//!
//! [axes]                  # all optional
//! x_label = "x"
//! y_label = "y"
//! x_range = [-0.5, 7.5]   # default: the data's extent plus `margin` on each side
//! y_range = [0, 7]
//! margin = 0.05
//! x_step = 1              # tick step; default a 1-2-5 step, about one tick per 80 px
//! y_step = 1
//! grid = true
//! spines = "left-bottom"  # or "box", "none"
//! aspect = "auto"         # or "equal"
//! legend = "upper-left"   # upper-right, lower-left, lower-right, none
//! insets = { left = 60, right = 20, top = 20, bottom = 50 }   # default: fitted to the labels
//! view = "xy"             # 3D points: xy, xz, yz, isometric, oblique
//!
//! [[series]]
//! kind = "catmull-rom"    # or "bezier" (c0, d0, e0, c1, …), "polyline"
//! points = [[0, 1], [1, 3], [2, 2]]   # 2D or 3D, all alike
//! ```

use std::ops::Range;
use std::path::Path;

use glam::{DVec2, DVec3};
use serde::Deserialize;
use toml::Spanned;

use super::geometry::{self, Times, View};
use super::{
    subscript, Construction, Curve, Insets, LegendPos, Marker, MarkerKind, Plot, PlotError, Rgba8,
    Series, Spines, MAX_SIDE, TAB10,
};
use crate::diag::SourceError;
use crate::spline::{ChannelError, Ends};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPlot {
    figure: Option<RawFigure>,
    axes: Option<RawAxes>,
    #[serde(default)]
    series: Vec<Spanned<RawSeries>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFigure {
    width: Option<Spanned<i64>>,
    height: Option<Spanned<i64>>,
    scale: Option<Spanned<f64>>,
    background: Option<Spanned<toml::Value>>,
    title: Option<String>,
    font_size: Option<Spanned<f64>>,
}

#[derive(Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
enum Aspect {
    Auto,
    Equal,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAxes {
    x_label: Option<String>,
    y_label: Option<String>,
    x_range: Option<Spanned<Vec<f64>>>,
    y_range: Option<Spanned<Vec<f64>>>,
    margin: Option<Spanned<f64>>,
    x_step: Option<Spanned<f64>>,
    y_step: Option<Spanned<f64>>,
    grid: Option<bool>,
    spines: Option<Spines>,
    aspect: Option<Aspect>,
    legend: Option<LegendPos>,
    insets: Option<Spanned<Insets>>,
    view: Option<View>,
}

#[derive(Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
enum Kind {
    Bezier,
    CatmullRom,
    Polyline,
    /// A scene's animation channel against time: `scene = "…"`, `channel = "arm.translation.x"`.
    Channel,
}

#[derive(Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
enum RawEnds {
    Reflect,
    Phantom,
    Cyclic,
}

/// Which points the control polygon joins.
#[derive(Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
enum PolygonKind {
    /// `c0 d0 e0 c1 …`: the Bezier control polygon.
    Bezier,
    /// Only the interpolated points `c_i` (W2's grey polyline).
    Points,
    None,
}

/// Which control points get markers.
#[derive(Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
enum MarkerSet {
    /// `c_i` and `d_i, e_i`.
    All,
    /// Only the `c_i`.
    Points,
    None,
}

/// One point: `[x, y]` or `[x, y, z]`, each number with its location.
type RawPoint = Spanned<Vec<Spanned<f64>>>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSeries {
    kind: Kind,
    points: Option<Spanned<Vec<RawPoint>>>,
    scene: Option<Spanned<String>>,
    channel: Option<Spanned<String>>,
    label: Option<String>,
    color: Option<Spanned<toml::Value>>,
    width: Option<Spanned<f64>>,
    ends: Option<RawEnds>,
    times: Option<Times>,
    samples: Option<Spanned<i64>>,
    polygon: Option<PolygonKind>,
    polygon_color: Option<Spanned<toml::Value>>,
    polygon_width: Option<Spanned<f64>>,
    markers: Option<MarkerSet>,
    marker_radius: Option<Spanned<f64>>,
    marker_color: Option<Spanned<toml::Value>>,
    labels: Option<bool>,
    tangents: Option<bool>,
    tangent_scale: Option<Spanned<f64>>,
    construction: Option<Spanned<f64>>,
    construction_segment: Option<Spanned<i64>>,
}

/// Validation context: the file name and text for error locations.
struct Ctx<'a> {
    path: &'a Path,
    src: &'a str,
}

impl Ctx<'_> {
    fn err(&self, span: Range<usize>, msg: impl Into<String>) -> SourceError {
        SourceError::at(self.path, self.src, span, msg)
    }

    fn finite(&self, v: &Spanned<f64>, what: &str) -> Result<f64, SourceError> {
        let x = *v.get_ref();
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self
                .err(v.span(), format!("{what} must be a finite number, not {x}"))
                .with_help("write an ordinary number such as 1.5"))
        }
    }

    /// A finite number in `[lo, hi]`.
    fn number_in(
        &self,
        v: &Option<Spanned<f64>>,
        default: f64,
        lo: f64,
        hi: f64,
        what: &str,
    ) -> Result<f64, SourceError> {
        let Some(v) = v else { return Ok(default) };
        let x = self.finite(v, what)?;
        if x < lo || x > hi {
            return Err(self
                .err(v.span(), format!("{what} = {x} is out of range"))
                .with_help(format!("use a value from {lo} to {hi}")));
        }
        Ok(x)
    }

    fn range(
        &self,
        v: &Option<Spanned<Vec<f64>>>,
        axis: &str,
    ) -> Result<Option<(f64, f64)>, SourceError> {
        let Some(v) = v else { return Ok(None) };
        let r = v.get_ref();
        let help = format!("write {axis}_range = [low, high] with low < high, or leave it out for an automatic range");
        if r.len() != 2 {
            return Err(self
                .err(
                    v.span(),
                    format!("{axis}_range needs two numbers, found {}", r.len()),
                )
                .with_help(help));
        }
        let (a, b) = (r[0], r[1]);
        if !(a.is_finite() && b.is_finite()) {
            return Err(self
                .err(v.span(), format!("{axis}_range [{a}, {b}] is not finite"))
                .with_help(help));
        }
        if a >= b {
            return Err(self
                .err(
                    v.span(),
                    format!("{axis}_range [{a}, {b}] is empty or inverted"),
                )
                .with_help(help));
        }
        if !(b - a).is_finite() || b - a < 1e-300 {
            return Err(self
                .err(
                    v.span(),
                    format!("{axis}_range [{a}, {b}] is too narrow or too wide"),
                )
                .with_help(help));
        }
        Ok(Some((a, b)))
    }

    fn color(&self, v: &Spanned<toml::Value>) -> Result<Rgba8, SourceError> {
        parse_color(v.get_ref()).ok_or_else(|| {
            self.err(v.span(), format!("`{}` is not a colour", v.get_ref()))
                .with_help(
                    "write \"#rrggbb\", \"#rrggbbaa\", or [r, g, b] with components from 0 to 1",
                )
        })
    }
}

/// `"#rrggbb"`, `"#rrggbbaa"`, or `[r, g, b]` / `[r, g, b, a]` with components in `[0, 1]`.
#[must_use]
pub(crate) fn parse_color(v: &toml::Value) -> Option<Rgba8> {
    match v {
        toml::Value::String(s) => {
            let hex = s.strip_prefix('#')?;
            if !(hex.len() == 6 || hex.len() == 8) || !hex.is_ascii() {
                return None;
            }
            let byte = |i: usize| u8::from_str_radix(&hex[i..i + 2], 16).ok();
            let a = if hex.len() == 8 { byte(6)? } else { 255 };
            Some([byte(0)?, byte(2)?, byte(4)?, a])
        }
        toml::Value::Array(items) if items.len() == 3 || items.len() == 4 => {
            let mut c = [255u8; 4];
            for (k, it) in items.iter().enumerate() {
                let x = match it {
                    toml::Value::Float(f) => *f,
                    toml::Value::Integer(i) => *i as f64,
                    _ => return None,
                };
                if !(0.0..=1.0).contains(&x) {
                    return None;
                }
                c[k] = (x * 255.0).round() as u8;
            }
            Some(c)
        }
        _ => None,
    }
}

/// The point colours of de Casteljau's construction and of tangents.
pub(crate) const TANGENT_COLOR: Rgba8 = [0x44, 0x44, 0x44, 255];

impl Plot {
    /// Reads and validates the plot file at `path`.
    pub fn load(path: &Path) -> Result<Plot, PlotError> {
        let src = std::fs::read_to_string(path).map_err(|source| PlotError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Ok(Plot::parse(&src, path)?)
    }

    /// Validates plot-file text; `path` names the file in errors.
    pub fn parse(src: &str, path: &Path) -> Result<Plot, SourceError> {
        let cx = Ctx { path, src };
        let raw: RawPlot = toml::from_str(src).map_err(|e| {
            let span = e.span().unwrap_or(0..0);
            cx.err(span, e.message().trim().to_string()).with_help(
                "see the README's \"Plot format\" for the sections [figure], [axes], [[series]]",
            )
        })?;
        let mut plot = Plot::default();

        if let Some(f) = &raw.figure {
            for (v, dst, what) in [
                (&f.width, &mut plot.width, "width"),
                (&f.height, &mut plot.height, "height"),
            ] {
                if let Some(v) = v {
                    let x = *v.get_ref();
                    if !(1..=i64::from(MAX_SIDE)).contains(&x) {
                        return Err(cx
                            .err(
                                v.span(),
                                format!("{what} = {x} px is not a usable figure size"),
                            )
                            .with_help(format!("use 1 to {MAX_SIDE} pixels")));
                    }
                    *dst = x as u32;
                }
            }
            plot.scale = cx.number_in(&f.scale, 1.0, 0.01, 16.0, "scale")?;
            if let Some(s) = &f.scale {
                let (w, h) = plot.pixel_size();
                if w > MAX_SIDE || h > MAX_SIDE {
                    return Err(cx
                        .err(s.span(), format!("the image would be {w} × {h} px"))
                        .with_help(format!(
                            "keep width·scale and height·scale at most {MAX_SIDE}"
                        )));
                }
            }
            if let Some(bg) = &f.background {
                plot.background = cx.color(bg)?;
            }
            plot.title = f.title.clone().unwrap_or_default();
            plot.font_size = cx.number_in(&f.font_size, 14.0, 4.0, 200.0, "font_size")?;
        }

        let mut view = View::Xy;
        let mut equal = None;
        if let Some(a) = &raw.axes {
            plot.x_label = a.x_label.clone().unwrap_or_default();
            plot.y_label = a.y_label.clone().unwrap_or_default();
            plot.x_range = cx.range(&a.x_range, "x")?;
            plot.y_range = cx.range(&a.y_range, "y")?;
            plot.margin = cx.number_in(&a.margin, 0.05, 0.0, 10.0, "margin")?;
            plot.x_step = step(&cx, &a.x_step, "x_step")?;
            plot.y_step = step(&cx, &a.y_step, "y_step")?;
            plot.grid = a.grid.unwrap_or(true);
            plot.spines = a.spines.unwrap_or_default();
            equal = a.aspect.map(|x| x == Aspect::Equal);
            plot.legend = a.legend.unwrap_or_default();
            if let Some(ins) = &a.insets {
                let i = *ins.get_ref();
                let ok = [i.left, i.right, i.top, i.bottom]
                    .iter()
                    .all(|v| v.is_finite() && *v >= 0.0);
                if !ok
                    || i.left + i.right >= f64::from(plot.width)
                    || i.top + i.bottom >= f64::from(plot.height)
                {
                    return Err(cx
                        .err(ins.span(), "the insets leave no room for the plot area")
                        .with_help("use non-negative pixel insets smaller than the figure"));
                }
                plot.insets = Some(i);
            }
            view = a.view.unwrap_or_default();
        }
        if view.is_projection() {
            plot.equal_aspect = equal.unwrap_or(true);
            plot.spines = Spines::None;
            if raw.axes.as_ref().and_then(|a| a.grid).is_none() {
                plot.grid = false;
            }
            plot.triad = Some([
                view.project(DVec3::X),
                view.project(DVec3::Y),
                view.project(DVec3::Z),
            ]);
        } else {
            plot.equal_aspect = equal.unwrap_or(false);
        }

        if raw.series.is_empty() {
            return Err(
                SourceError::whole_file(path, "the plot has no series").with_help(
                    "add a [[series]] table with kind = \"catmull-rom\" and points = [[x, y], …]",
                ),
            );
        }
        let mut dims = None;
        for (k, s) in raw.series.iter().enumerate() {
            let series = build_series(&cx, s, k, view, &mut dims)?;
            plot.series.push(series);
        }
        let has_channel = raw.series.iter().any(|s| s.get_ref().kind == Kind::Channel);
        if has_channel && raw.series.iter().any(|s| s.get_ref().kind != Kind::Channel) {
            return Err(SourceError::whole_file(
                path,
                "a plot cannot mix channel series with curves",
            )
            .with_help("channel series have time on the x axis; put them in a plot of their own"));
        }
        if has_channel && plot.x_label.is_empty() {
            plot.x_label = "time (s)".into();
        }
        if dims == Some(3)
            && !view.is_projection()
            && plot.x_label.is_empty()
            && plot.y_label.is_empty()
        {
            let (x, y) = view.axis_names();
            plot.x_label = x.into();
            plot.y_label = y.into();
        }
        Ok(plot)
    }

    /// The PNG's size in pixels: `width·scale × height·scale`, rounded.
    #[must_use]
    pub fn pixel_size(&self) -> (u32, u32) {
        let s = |v: u32| ((f64::from(v) * self.scale).round() as u32).max(1);
        (s(self.width), s(self.height))
    }
}

fn step(cx: &Ctx, v: &Option<Spanned<f64>>, what: &str) -> Result<Option<f64>, SourceError> {
    let Some(v) = v else { return Ok(None) };
    let x = cx.finite(v, what)?;
    if x <= 0.0 {
        return Err(cx
            .err(v.span(), format!("{what} = {x} must be positive"))
            .with_help("a tick step such as 1 or 0.5"));
    }
    Ok(Some(x))
}

fn build_series(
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
            .err(
                s.span(),
                "`scene` and `channel` apply only to kind = \"channel\"",
            )
            .with_help("remove them, or use kind = \"channel\""));
    }
    let Some(points) = &r.points else {
        return Err(cx
            .err(s.span(), "this series has no `points`")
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
                .err(p.span(), format!("point {i} has {n} coordinates"))
                .with_help("write [x, y] or [x, y, z]"));
        }
        match *dims {
            None => *dims = Some(n),
            Some(d) if d != n => {
                return Err(cx
                    .err(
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
                .err(p.span(), format!("point {i} is too far out"))
                .with_help("keep coordinates below 1e150 in magnitude"));
        }
        pts.push(DVec3::from_array(v));
    }
    if pts.len() > 1_000_000 {
        return Err(cx
            .err(pspan, "more than a million points")
            .with_help("thin the data"));
    }
    let n = pts.len();
    let ends = match r.ends {
        None | Some(RawEnds::Reflect) => Ends::Reflect,
        Some(RawEnds::Phantom) => Ends::Phantom,
        Some(RawEnds::Cyclic) => Ends::Cyclic,
    };
    if r.kind != Kind::CatmullRom && (r.ends.is_some() || r.times.is_some()) {
        return Err(cx
            .err(
                s.span(),
                "`ends` and `times` apply only to kind = \"catmull-rom\"",
            )
            .with_help("remove them, or use kind = \"catmull-rom\""));
    }
    let default_color = TAB10[index % TAB10.len()];
    let color = match &r.color {
        Some(c) => cx.color(c)?,
        None => default_color,
    };

    // The curve and the roles of its control points.
    let (segs, key_idx): (Option<geometry::Segments>, Vec<usize>) = match r.kind {
        Kind::Bezier => {
            if n < 4 || (n - 1) % 3 != 0 {
                let lo = if n < 4 { 4 } else { 3 * ((n - 1) / 3) + 1 };
                return Err(cx
                    .err(pspan, format!("a Bezier chain needs 3k + 1 control points (c0, d0, e0, c1, …), found {n}"))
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
                    .err(pspan, format!("a Catmull-Rom curve with {} ends needs at least {need} points, found {n}", ends_name(ends)))
                    .with_help("add points, or choose other ends"));
            }
            let times = r.times.unwrap_or_default().of(&pts);
            let segs = geometry::catmull_rom(&pts, &times, ends).map_err(|e| match e {
                ChannelError::NotIncreasing { key, .. } => cx
                    .err(points.get_ref()[key].span(), format!("point {key} coincides with point {}: its chord-length parameter does not increase", key - 1))
                    .with_help("remove the repeated point, or use times = \"uniform\""),
                ChannelError::CyclicNotClosed => cx
                    .err(points.get_ref()[n - 1].span(), "cyclic ends: the last point must equal the first, to close the loop")
                    .with_help("repeat the first point at the end"),
                other => cx.err(pspan, other.to_string()),
            })?;
            let key_idx = if ends == Ends::Phantom {
                (1..n - 1).collect()
            } else {
                (0..n).collect()
            };
            (Some(segs), key_idx)
        }
        Kind::Polyline | Kind::Channel => {
            if n < 2 {
                return Err(cx
                    .err(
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
                    .err(v.span(), format!("samples = {x} is out of range"))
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
                .err(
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
            .err(v.span(), "tangent_scale without tangents = true")
            .with_help("add tangents = true"));
    }

    if let Some(u) = &r.construction {
        let uu = cx.finite(u, "construction")?;
        if !(0.0..=1.0).contains(&uu) {
            return Err(cx
                .err(
                    u.span(),
                    format!("construction = {uu}: the parameter u must be in [0, 1]"),
                )
                .with_help("e.g. construction = 0.5"));
        }
        let Some(p) = &projected else {
            return Err(cx
                .err(u.span(), "a de Casteljau construction needs a curve (kind = \"bezier\" or \"catmull-rom\")")
                .with_help("remove `construction`"));
        };
        let seg = match &r.construction_segment {
            None => 0,
            Some(v) => {
                let x = *v.get_ref();
                if x < 0 || x as usize >= p.len() {
                    return Err(cx
                        .err(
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
            .err(v.span(), "construction_segment without construction = u")
            .with_help("add construction = 0.5"));
    }
    Ok(series)
}

/// The options every kind of series shares: label, widths, colours of markers and polygon.
fn style(cx: &Ctx, r: &RawSeries, series: &mut Series) -> Result<(), SourceError> {
    if let Some(l) = &r.label {
        series.label = l.clone();
    }
    series.width = cx.number_in(&r.width, 2.0, 0.0, 100.0, "width")?;
    series.marker_radius = cx.number_in(&r.marker_radius, 4.0, 0.0, 100.0, "marker_radius")?;
    series.polygon_width = cx.number_in(&r.polygon_width, 1.0, 0.0, 100.0, "polygon_width")?;
    if let Some(c) = &r.marker_color {
        series.marker_color = cx.color(c)?;
    }
    if let Some(c) = &r.polygon_color {
        series.polygon_color = cx.color(c)?;
    }
    Ok(())
}

/// `kind = "channel"`: a scene's channel against time (see [`super::channel`]). The scene
/// path is relative to the plot file.
fn channel_series(cx: &Ctx, s: &Spanned<RawSeries>, index: usize) -> Result<Series, SourceError> {
    let r = s.get_ref();
    let (Some(scene_rel), Some(chan)) = (&r.scene, &r.channel) else {
        return Err(cx
            .err(s.span(), "kind = \"channel\" needs `scene` and `channel`")
            .with_help("add scene = \"../robot-arm.toml\" and channel = \"arm.translation.x\""));
    };
    let unsupported = [
        ("points", r.points.is_some()),
        ("ends", r.ends.is_some()),
        ("times", r.times.is_some()),
        ("samples", r.samples.is_some()),
        ("labels", r.labels.is_some()),
        ("tangents", r.tangents.is_some()),
        ("construction", r.construction.is_some()),
    ];
    if let Some((name, _)) = unsupported.iter().find(|(_, set)| *set) {
        return Err(cx
            .err(
                s.span(),
                format!("`{name}` does not apply to kind = \"channel\""),
            )
            .with_help(format!(
                "remove `{name}`: the scene's keys and interpolation define the curve"
            )));
    }
    let dir = cx.path.parent().unwrap_or(Path::new(""));
    let scene_path = dir.join(scene_rel.get_ref());
    let scene = crate::scene::Scene::load(&scene_path).map_err(|e| match e {
        crate::scene::LoadError::Invalid(se) => se,
        crate::scene::LoadError::Io { source, .. } => cx
            .err(
                scene_rel.span(),
                format!("cannot read the scene {}: {source}", scene_path.display()),
            )
            .with_help("the path is relative to the plot file"),
    })?;
    let spec = super::ChannelSpec::parse(chan.get_ref())
        .map_err(|e| cx.err(chan.span(), e.to_string()))?;
    let color = match &r.color {
        Some(c) => cx.color(c)?,
        None => TAB10[index % TAB10.len()],
    };
    let mut series = super::channel::series_for(&scene, &spec, color).ok_or_else(|| {
        cx.err(
            chan.span(),
            format!(
                "the scene {} has no object `{}`",
                scene_path.display(),
                spec.object
            ),
        )
        .with_help(format!(
            "channels of the scene: {}",
            super::channel::available_channels(&scene).join("; ")
        ))
    })?;
    if r.color.is_some() && r.polygon_color.is_none() {
        series.polygon_color = super::channel::lighten(color, 0.45);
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

fn ends_name(e: Ends) -> &'static str {
    match e {
        Ends::Reflect => "reflect",
        Ends::Phantom => "phantom",
        Ends::Cyclic => "cyclic",
    }
}
