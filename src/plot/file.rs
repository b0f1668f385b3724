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

mod patch;
mod series;

use std::path::Path;

use glam::DVec3;
use serde::Deserialize;
use toml::Spanned;

use super::geometry::{Times, View};
use super::{Insets, LegendPos, Plot, PlotError, Rgba8, Spines, MAX_SIDE};
use crate::color::ColorLiteral;
use crate::diag::SourceError;
use crate::spline::Ends;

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
    /// A Bezier surface patch: its control net and iso-curves (`file/patch.rs`).
    Patch,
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
    ends: Option<Ends>,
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
    patches: Option<Spanned<String>>,
    degree: Option<Spanned<Vec<i64>>>,
    iso: Option<Spanned<i64>>,
}

/// The plot loader's checks are `impl` blocks on the crate's one validation context.
type Ctx<'a> = crate::diag::Context<'a>;

impl Ctx<'_> {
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
                .at(v.span(), format!("{what} = {x} is out of range"))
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
                .at(
                    v.span(),
                    format!("{axis}_range needs two numbers, found {}", r.len()),
                )
                .with_help(help));
        }
        let (a, b) = (r[0], r[1]);
        if !(a.is_finite() && b.is_finite()) {
            return Err(self
                .at(v.span(), format!("{axis}_range [{a}, {b}] is not finite"))
                .with_help(help));
        }
        if a >= b {
            return Err(self
                .at(
                    v.span(),
                    format!("{axis}_range [{a}, {b}] is empty or inverted"),
                )
                .with_help(help));
        }
        if !(b - a).is_finite() || b - a < 1e-300 {
            return Err(self
                .at(
                    v.span(),
                    format!("{axis}_range [{a}, {b}] is too narrow or too wide"),
                )
                .with_help(help));
        }
        Ok(Some((a, b)))
    }

    fn plot_color(&self, v: &Spanned<toml::Value>) -> Result<Rgba8, SourceError> {
        ColorLiteral::parse(v.get_ref())
            .map(|(c, _)| c.to_rgba8())
            .map_err(|_| {
                self.at(v.span(), format!("`{}` is not a colour", v.get_ref()))
                    .with_help(
                        "write \"#rgb\", \"#rrggbb\", \"#rrggbbaa\", or [r, g, b] / [r, g, b, a] with components from 0 to 1",
                    )
            })
    }
}

impl Plot {
    /// True when TOML text is a plot file rather than a scene: it has a `[figure]` table or
    /// `[[series]]` at the top level. Text that is not valid TOML counts as a plot when it
    /// contains one of those headers, so that the loader that fits reports its error.
    #[must_use]
    pub fn is_plot_text(src: &str) -> bool {
        match src.parse::<toml::Table>() {
            Ok(t) => t.contains_key("figure") || t.contains_key("series"),
            Err(_) => src.contains("[figure]") || src.contains("[[series]]"),
        }
    }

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
        let cx = Ctx { file: path, src };
        let raw: RawPlot = toml::from_str(src).map_err(|e| {
            let span = e.span().unwrap_or(0..0);
            cx.at(span, e.message().trim().to_string()).with_help(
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
                            .at(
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
                        .at(s.span(), format!("the image would be {w} × {h} px"))
                        .with_help(format!(
                            "keep width·scale and height·scale at most {MAX_SIDE}"
                        )));
                }
            }
            if let Some(bg) = &f.background {
                plot.background = cx.plot_color(bg)?;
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
                        .at(ins.span(), "the insets leave no room for the plot area")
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
            let r = s.get_ref();
            if r.kind == Kind::Patch {
                plot.series
                    .extend(patch::patch_series(&cx, s, k, view, &mut dims)?);
                continue;
            }
            if let Some((name, span)) = [
                ("patches", r.patches.as_ref().map(|v| v.span())),
                ("degree", r.degree.as_ref().map(|v| v.span())),
                ("iso", r.iso.as_ref().map(|v| v.span())),
            ]
            .into_iter()
            .find_map(|(n, sp)| sp.map(|sp| (n, sp)))
            {
                return Err(cx
                    .at(span, format!("`{name}` applies only to kind = \"patch\""))
                    .with_help(format!("remove `{name}`, or use kind = \"patch\"")));
            }
            let series = series::build_series(&cx, s, k, view, &mut dims)?;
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
            .at(v.span(), format!("{what} = {x} must be positive"))
            .with_help("a tick step such as 1 or 0.5"));
    }
    Ok(Some(x))
}
