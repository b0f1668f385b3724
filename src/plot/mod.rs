//! 2D curve plots drawn with tiny-skia: Bezier and Catmull-Rom curves, control polygons,
//! de Casteljau constructions, channel plots of a scene.
//!
//! The stages follow the data flow:
//!
//! ```text
//! file.rs     plot file (TOML) → validated Plot  (errors with file:line:column)
//! channel.rs  Scene + "arm.translation.x" specs → Plot (an animation curve editor's view)
//! geometry.rs points → cubic Bezier segments (Catmull-Rom through the generic spline::Channel),
//!             3D → 2D projections
//! ticks.rs    "nice" 1-2-5 tick steps and their labels
//! text.rs     DejaVu Sans through ab_glyph, with a glyph cache
//! layout.rs   data window, ticks, insets
//! render.rs   Plot → tiny-skia pixmap → flipbook::Image (decor.rs: axes, legend, triad)
//! ```
//!
//! A [`Plot`] holds only finished 2D geometry in data coordinates: Bezier segments (or a
//! sampled polyline), the control polygon, markers, tangents and de Casteljau constructions.
//! All curve math happens before rendering, through [`crate::CubicBezier`] and
//! [`crate::Channel`]; the renderer only maps data coordinates to pixels. Because that map
//! (and every 3D view offered) is affine, and Bezier curves are affine invariant, mapping the
//! control points and drawing the cubic through them is exact.
//!
//! Conventions: data `y` grows upward, pixel `y` downward; all lengths in a plot (stroke
//! widths, marker radii, font sizes, insets) are in figure pixels and are multiplied by
//! [`Plot::scale`] when drawn, so `scale = 2` gives the same figure at twice the density.

mod channel;
mod decor;
mod file;
mod geometry;
mod layout;
mod render;
mod text;
mod ticks;

use std::path::PathBuf;

use glam::DVec2;

use crate::diag::SourceError;
use crate::limits::MAX_SIDE;
use crate::spline::{CubicBezier, DeCasteljau};

pub use channel::{available_channels, ChannelComponent, ChannelSpec};
pub use geometry::View;
pub use text::TextMetrics;
pub use ticks::{format_tick, nice_step, tick_values};

/// An 8-bit sRGB colour with straight alpha.
pub type Rgba8 = [u8; 4];

/// matplotlib's "tab10" cycle: the default series colours, in order.
pub const TAB10: [Rgba8; 10] = [
    [0x1f, 0x77, 0xb4, 255],
    [0xff, 0x7f, 0x0e, 255],
    [0x2c, 0xa0, 0x2c, 255],
    [0xd6, 0x27, 0x28, 255],
    [0x94, 0x67, 0xbd, 255],
    [0x8c, 0x56, 0x4b, 255],
    [0xe3, 0x77, 0xc2, 255],
    [0x7f, 0x7f, 0x7f, 255],
    [0xbc, 0xbd, 0x22, 255],
    [0x17, 0xbe, 0xcf, 255],
];

/// A complete figure: size, axes, and the series to draw, in data coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct Plot {
    /// Figure size in figure pixels (the PNG is `width·scale × height·scale`).
    pub width: u32,
    /// Figure height in pixels (before `scale`).
    pub height: u32,
    /// Pixel density: every length is multiplied by it.
    pub scale: f64,
    /// Figure background.
    pub background: Rgba8,
    /// Empty: no title.
    pub title: String,
    /// Label under the x axis (empty: none).
    pub x_label: String,
    /// Label beside the y axis (empty: none).
    pub y_label: String,
    /// Explicit data window; `None` = the data's extent widened by `margin` on each side.
    pub x_range: Option<(f64, f64)>,
    /// Fixed y data range; `None`: from the data.
    pub y_range: Option<(f64, f64)>,
    /// Fraction of the data's extent added on each side of an automatic range.
    pub margin: f64,
    /// Equal units on both axes (circles stay round); the ranges are widened to fit.
    pub equal_aspect: bool,
    /// Draw grid lines at the ticks.
    pub grid: bool,
    /// Which axis lines are drawn.
    pub spines: Spines,
    /// Tick steps; `None` = a "nice" 1-2-5 step giving about one tick per 80 px.
    pub x_step: Option<f64>,
    /// Fixed y tick step; `None`: a 1-2-5 step.
    pub y_step: Option<f64>,
    /// Plot-area insets in figure pixels; `None` = fitted to the labels.
    pub insets: Option<Insets>,
    /// Where the legend goes.
    pub legend: LegendPos,
    /// Tick-label size in pixels per em (title 1.25×, axis labels 1.1×).
    pub font_size: f64,
    /// For projected 3D views: the images of the unit x, y, z axes, drawn as a small triad
    /// instead of ticks.
    pub triad: Option<[DVec2; 3]>,
    /// The series, drawn in order.
    pub series: Vec<Series>,
}

/// Which sides of the plot area get a line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Spines {
    /// Left and bottom, with outward ticks (matplotlib's "despined" look).
    #[default]
    LeftBottom,
    /// All four sides; ticks on the left and bottom.
    Box,
    /// No axes at all (and no ticks).
    None,
}

/// Plot-area insets, figure pixels.
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Insets {
    /// Left inset in pixels.
    pub left: f64,
    /// Right inset in pixels.
    pub right: f64,
    /// Top inset in pixels.
    pub top: f64,
    /// Bottom inset in pixels.
    pub bottom: f64,
}

/// Where the legend goes (inside the plot area).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LegendPos {
    /// No legend.
    None,
    /// The corner where the legend covers the fewest drawn points (ties: upper right, upper
    /// left, lower left, lower right).
    #[default]
    Best,
    /// Upper left corner.
    UpperLeft,
    /// Upper right corner.
    UpperRight,
    /// Lower left corner.
    LowerLeft,
    /// Lower right corner.
    LowerRight,
}

/// One curve with its decorations, in data coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend entry; empty = not in the legend.
    pub label: String,
    /// Curve colour.
    pub color: Rgba8,
    /// Curve stroke width (figure px).
    pub width: f64,
    /// The curve itself.
    pub curve: Curve,
    /// The control polygon (thin line, drawn under the curve); empty = none.
    pub polygon: Vec<DVec2>,
    /// Control polygon colour.
    pub polygon_color: Rgba8,
    /// Control polygon stroke width in pixels.
    pub polygon_width: f64,
    /// Control points, drawn on top of the curve.
    pub markers: Vec<Marker>,
    /// Radius of a key marker (figure px); controls are drawn slightly smaller.
    pub marker_radius: f64,
    /// Marker fill colour.
    pub marker_color: Rgba8,
    /// Tangent (velocity) arrows: (foot, vector) in data units.
    pub tangents: Vec<(DVec2, DVec2)>,
    /// de Casteljau's construction on one segment.
    pub construction: Option<Construction>,
}

/// What a series' curve is made of.
#[derive(Debug, Clone, PartialEq)]
pub enum Curve {
    /// Cubic Bezier segments, drawn as cubics (tiny-skia flattens them to within a small
    /// fraction of a pixel).
    Bezier(Vec<CubicBezier<DVec2>>),
    /// A polyline through samples (sampled Bezier, channel values, steps).
    Polyline(Vec<DVec2>),
}

/// A control point and how it is drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// Position in data coordinates.
    pub at: DVec2,
    /// What the marker shows.
    pub kind: MarkerKind,
    /// Drawn beside the marker (e.g. `c₀`, `d₀`); empty = none.
    pub label: String,
}

/// The role of a control point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MarkerKind {
    /// An interpolated point `c_i`: filled disc.
    Key,
    /// A derived Bezier control `d_i` or `e_i`: hollow square.
    Control,
    /// A point the curve does not reach (phantom ends): hollow disc.
    Phantom,
}

/// The de Casteljau construction at `u` on one segment (Gortler §9.2, Figure 9.3):
/// the segment's controls, the first level `f, g, h`, the second `m, n`, and the point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Construction {
    /// The parameter `u` in `[0, 1]` of the construction.
    pub u: f64,
    /// The segment constructed.
    pub bezier: CubicBezier<DVec2>,
    /// The construction's points at `u`.
    pub points: DeCasteljau<DVec2>,
    /// Label the points `f g h m n` and the curve point.
    pub labels: bool,
}

/// Why a plot could not be made.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// A file could not be read.
    #[error("{path}: cannot read the file")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The plot file was read but is not a valid plot.
    #[error(transparent)]
    Invalid(#[from] SourceError),
    /// The scene of a channel plot could not be loaded.
    #[error(transparent)]
    Scene(#[from] crate::scene::LoadError),
    /// A `--channel` spec is not of the form `OBJECT.translation.x` etc.
    #[error("`{spec}` is not a channel: {why}\n  = help: write OBJECT.translation.{{x,y,z}} or OBJECT.rotation.{{angle,w,x,y,z}} (`camera` is the camera)")]
    BadChannelSpec {
        /// The spec as given.
        spec: String,
        /// What is wrong with it.
        why: String,
    },
    /// A `--channel` names an object the scene does not have.
    #[error("{scene}: no channel `{spec}`; the scene has:\n{}", list_lines(.available))]
    UnknownChannel {
        /// The scene file.
        scene: PathBuf,
        /// The spec as given.
        spec: String,
        /// The channel specs the scene offers.
        available: Vec<String>,
    },
    /// Nothing to plot.
    #[error("no channels given\n  = help: add --channel OBJECT.translation.x (repeatable, or a comma list)")]
    NoChannels,
}

fn list_lines(v: &[String]) -> String {
    v.iter()
        .map(|s| format!("  {s}"))
        .collect::<Vec<_>>()
        .join("\n")
}

impl Default for Plot {
    fn default() -> Self {
        Plot {
            width: 800,
            height: 600,
            scale: 1.0,
            background: [255, 255, 255, 255],
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            x_range: None,
            y_range: None,
            margin: 0.05,
            equal_aspect: false,
            grid: true,
            spines: Spines::LeftBottom,
            x_step: None,
            y_step: None,
            insets: None,
            legend: LegendPos::Best,
            font_size: 14.0,
            triad: None,
            series: Vec::new(),
        }
    }
}

impl Series {
    /// A series with the default look for colour `color`.
    #[must_use]
    pub fn new(curve: Curve, color: Rgba8) -> Self {
        Series {
            label: String::new(),
            color,
            width: 2.0,
            curve,
            polygon: Vec::new(),
            polygon_color: [0x80, 0x80, 0x80, 255],
            polygon_width: 1.0,
            markers: Vec::new(),
            marker_radius: 4.0,
            marker_color: color,
            tangents: Vec::new(),
            construction: None,
        }
    }
}

/// `c₀`, `d₁₂`: a letter with a subscript index in Unicode subscript digits.
#[must_use]
pub fn subscript(letter: char, index: usize) -> String {
    let mut s = String::new();
    s.push(letter);
    for d in index.to_string().chars() {
        let v = d.to_digit(10).unwrap_or(0);
        s.push(char::from_u32(0x2080 + v).unwrap_or(d));
    }
    s
}
