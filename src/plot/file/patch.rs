//! `kind = "patch"`: a Bezier surface patch seen in a 3D view, as its control net and its
//! iso-curves.
//!
//! The iso-curve `v ↦ S(u_k, v)` of a patch is itself a Bezier curve of degree `n`, whose
//! control points are the columns reduced in `u` by de Casteljau (`Q_j(u_k)`); likewise
//! `u ↦ S(u, v_k)` has the rows reduced in `v`. For a bicubic patch both are cubics and are
//! drawn exactly (views are linear, Bezier curves affine invariant); other degrees are drawn
//! as polylines of `samples` points (default 32) on each iso-curve.
//!
//! One patch series becomes two drawn series: the control net (thin lines in
//! `polygon_color`, `P_ij` marked as hollow squares) under the iso-curves (`color`, `width`,
//! the legend `label`).

use std::path::Path;

use glam::{DVec2, DVec3};
use toml::Spanned;

use super::{Ctx, MarkerSet, PolygonKind, RawSeries};
use crate::diag::SourceError;
use crate::limits::MAX_PATCH_SAMPLES;
use crate::plot::geometry::View;
use crate::plot::{Curve, Marker, MarkerKind, Series, TAB10};
use crate::spline::{de_casteljau, BezierPatch, CubicBezier, MAX_PATCH_DEGREE};

/// At most this many iso-curves in each direction.
pub const MAX_ISO: i64 = 256;

/// The straight segment `a → b` as a cubic (controls at thirds), so that nets and sampled
/// iso-curves join the exact cubics in one [`Curve::Bezier`].
fn line(a: DVec2, b: DVec2) -> CubicBezier<DVec2> {
    CubicBezier::new(a, a + (b - a) / 3.0, a + (b - a) * (2.0 / 3.0), b)
}

/// A Bezier curve (any degree) seen through `view`: exact for cubics, else `samples` points.
fn curve(ctrl: &[DVec3], view: View, samples: usize, out: &mut Vec<CubicBezier<DVec2>>) {
    if ctrl.len() == 4 {
        let p: Vec<DVec2> = ctrl.iter().map(|&c| view.project(c)).collect();
        out.push(CubicBezier::new(p[0], p[1], p[2], p[3]));
        return;
    }
    let pts: Vec<DVec2> = (0..samples)
        .map(|k| {
            let t = k as f64 / (samples - 1) as f64;
            view.project(de_casteljau(&mut ctrl.to_vec(), t))
        })
        .collect();
    out.extend(pts.windows(2).map(|w| line(w[0], w[1])));
}

/// The iso-curves `u = k/iso` and `v = k/iso` (`k = 0 … iso`) of `p`.
fn iso_curves(p: &BezierPatch, iso: usize, view: View, samples: usize) -> Vec<CubicBezier<DVec2>> {
    let (m, n) = p.degrees();
    let mut out = Vec::new();
    for k in 0..=iso {
        let t = k as f64 / iso as f64;
        // u = t: the columns reduced in u give the curve's controls along v.
        let along_v: Vec<DVec3> = (0..=n)
            .map(|j| de_casteljau(&mut (0..=m).map(|i| p.point(i, j)).collect::<Vec<_>>(), t))
            .collect();
        curve(&along_v, view, samples, &mut out);
    }
    for k in 0..=iso {
        let t = k as f64 / iso as f64;
        let along_u: Vec<DVec3> = (0..=m)
            .map(|i| de_casteljau(&mut (0..=n).map(|j| p.point(i, j)).collect::<Vec<_>>(), t))
            .collect();
        curve(&along_u, view, samples, &mut out);
    }
    out
}

/// The control net: every row and every column of `P_ij` as straight lines.
fn net(p: &BezierPatch, view: View) -> Vec<CubicBezier<DVec2>> {
    let (m, n) = p.degrees();
    let q = |i, j| view.project(p.point(i, j));
    let mut out = Vec::new();
    for i in 0..=m {
        out.extend((0..n).map(|j| line(q(i, j), q(i, j + 1))));
    }
    for j in 0..=n {
        out.extend((0..m).map(|i| line(q(i, j), q(i + 1, j))));
    }
    out
}

/// The patches of a series: `patches = "file.bpt"` (relative to the plot file) or `points`
/// (one patch, `(m+1)(n+1)` points `[x, y, z]`, with `degree = [m, n]`, default `[3, 3]`).
fn patches(cx: &Ctx, s: &Spanned<RawSeries>) -> Result<Vec<BezierPatch>, SourceError> {
    let r = s.get_ref();
    match (&r.patches, &r.points) {
        (Some(f), None) => {
            if r.degree.is_some() {
                return Err(cx
                    .at(
                        f.span(),
                        "`degree` applies to inline `points`, not to a .bpt file",
                    )
                    .with_help("a .bpt file gives each patch's degrees itself: remove `degree`"));
            }
            let dir = cx.file.parent().unwrap_or(Path::new(""));
            let path = dir.join(f.get_ref());
            let src = std::fs::read_to_string(&path).map_err(|e| {
                cx.at(f.span(), format!("cannot read {}: {e}", path.display()))
                    .with_help("the path is relative to the plot file")
            })?;
            crate::mesh::parse_bpt(&src, &path)
        }
        (None, Some(points)) => {
            let (m, n) = match &r.degree {
                None => (3, 3),
                Some(d) => match d.get_ref()[..] {
                    [m, n]
                        if (1..=MAX_PATCH_DEGREE as i64).contains(&m)
                            && (1..=MAX_PATCH_DEGREE as i64).contains(&n) =>
                    {
                        (m as usize, n as usize)
                    }
                    _ => {
                        return Err(cx
                            .at(d.span(), "degree must be [m, n], each from 1 to 16")
                            .with_help("a bicubic patch is degree = [3, 3] (the default)"))
                    }
                },
            };
            let want = (m + 1) * (n + 1);
            let got = points.get_ref().len();
            if got != want {
                return Err(cx
                    .at(
                        points.span(),
                        format!("a {m}×{n} patch needs {want} control points, found {got}"),
                    )
                    .with_help(format!(
                        "give {} rows of {} points [x, y, z], row by row",
                        m + 1,
                        n + 1
                    )));
            }
            let mut pts = Vec::with_capacity(want);
            for (i, p) in points.get_ref().iter().enumerate() {
                let c = p.get_ref();
                if c.len() != 3 {
                    return Err(cx
                        .at(p.span(), format!("point {i} has {} coordinates", c.len()))
                        .with_help("patch control points are 3D: [x, y, z]"));
                }
                let mut v = [0.0; 3];
                for (k, x) in c.iter().enumerate() {
                    v[k] = cx.finite(x, &format!("coordinate {k} of point {i}"))?;
                    if v[k].abs() > 1e12 {
                        return Err(cx
                            .at(x.span(), format!("point {i} is too far out"))
                            .with_help("keep coordinates at most 1e12 in size"));
                    }
                }
                pts.push(DVec3::from_array(v));
            }
            Ok(vec![
                BezierPatch::new(m, n, pts).expect("degrees and count checked")
            ])
        }
        (Some(f), Some(_)) => Err(cx
            .at(
                f.span(),
                "a patch series has either `patches` or `points`, not both",
            )
            .with_help("remove one of them")),
        (None, None) => Err(cx
            .at(
                s.span(),
                "a patch series needs `points` (one patch) or `patches = \"file.bpt\"`",
            )
            .with_help("write points = [[x, y, z], …] with 16 points for a bicubic patch")),
    }
}

/// `kind = "patch"` → the net series and the iso-curve series (see the module docs).
pub(super) fn patch_series(
    cx: &Ctx,
    s: &Spanned<RawSeries>,
    index: usize,
    view: View,
    dims: &mut Option<usize>,
) -> Result<Vec<Series>, SourceError> {
    let r = s.get_ref();
    super::series::refuse_options(
        cx,
        s.span(),
        "patch",
        &[
            ("scene", r.scene.is_some()),
            ("channel", r.channel.is_some()),
            ("ends", r.ends.is_some()),
            ("times", r.times.is_some()),
            ("labels", r.labels.is_some()),
            ("tangents", r.tangents.is_some()),
            ("construction", r.construction.is_some()),
        ],
        "",
    )?;
    if let Some(d) = *dims {
        if d != 3 {
            return Err(cx
                .at(
                    s.span(),
                    format!("a patch is 3D but the plot's first point is {d}D"),
                )
                .with_help("plot patches with 3D curves only, in a 3D view"));
        }
    }
    *dims = Some(3);
    let list = patches(cx, s)?;
    let iso = match &r.iso {
        None => 8,
        Some(v) => {
            let x = *v.get_ref();
            if !(1..=MAX_ISO).contains(&x) {
                return Err(cx
                    .at(v.span(), format!("iso = {x} is out of range"))
                    .with_help("use 1 to 256 iso-curves in each direction"));
            }
            x as usize
        }
    };
    let samples = match &r.samples {
        None => 32,
        Some(v) => {
            let x = *v.get_ref();
            if !(2..=MAX_PATCH_SAMPLES).contains(&x) {
                return Err(cx
                    .at(v.span(), format!("samples = {x} is out of range"))
                    .with_help(format!(
                        "use 2 to {MAX_PATCH_SAMPLES} samples per iso-curve"
                    )));
            }
            x as usize
        }
    };
    let color = match &r.color {
        Some(c) => cx.plot_color(c)?,
        None => TAB10[index % TAB10.len()],
    };
    let isos: Vec<_> = list
        .iter()
        .flat_map(|p| iso_curves(p, iso, view, samples))
        .collect();
    let mut surface = Series::new(Curve::Bezier(isos), color);
    super::series::style(cx, r, &mut surface)?;
    surface.width = cx.number_in(&r.width, 1.5, 0.0, 100.0, "width")?;

    let mut out = Vec::new();
    if r.polygon.unwrap_or(PolygonKind::Bezier) != PolygonKind::None {
        let lines: Vec<_> = list.iter().flat_map(|p| net(p, view)).collect();
        let mut n = Series::new(Curve::Bezier(lines), surface.polygon_color);
        n.width = surface.polygon_width;
        n.marker_radius = cx.number_in(&r.marker_radius, 2.5, 0.0, 100.0, "marker_radius")?;
        n.marker_color = surface.marker_color;
        if r.markers.unwrap_or(MarkerSet::All) != MarkerSet::None {
            n.markers = list
                .iter()
                .flat_map(|p| p.points().iter())
                .map(|&c| Marker {
                    at: view.project(c),
                    kind: MarkerKind::Control,
                    label: String::new(),
                })
                .collect();
        }
        out.push(n);
    }
    out.push(surface);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bicubic_iso_curves_are_exact_cubics_on_the_surface() {
        let pts: Vec<DVec3> = (0..16)
            .map(|k| DVec3::new((k / 4) as f64, ((k * 7) % 5) as f64 * 0.3, (k % 4) as f64))
            .collect();
        let p = BezierPatch::new(3, 3, pts).unwrap();
        let curves = iso_curves(&p, 4, View::Xz, 32);
        assert_eq!(curves.len(), 10, "5 iso-curves each way");
        // Curve k = 1 of the first family is u = 1/4: its points are S(1/4, v).
        for s in 0..=8 {
            let v = s as f64 / 8.0;
            let on = curves[1].eval(v);
            let want = View::Xz.project(p.eval(0.25, v));
            assert!((on - want).length() < 1e-12, "v = {v}: {on} vs {want}");
            let on = curves[5 + 3].eval(v);
            let want = View::Xz.project(p.eval(v, 0.75));
            assert!((on - want).length() < 1e-12, "u = {v}: {on} vs {want}");
        }
    }

    #[test]
    fn other_degrees_are_sampled_on_the_surface() {
        let pts: Vec<DVec3> = (0..6)
            .map(|k| DVec3::new((k / 3) as f64, (k % 3) as f64, (k * k) as f64 * 0.1))
            .collect();
        let p = BezierPatch::new(1, 2, pts).unwrap();
        let curves = iso_curves(&p, 2, View::Isometric, 5);
        // Family u: 3 curves of degree 2, 4 line pieces each; family v: 3 lines (exact, as
        // 2-point curves sampled into 4 pieces).
        assert_eq!(curves.len(), 3 * 4 + 3 * 4);
        let want = View::Isometric.project(p.eval(0.5, 0.25));
        assert!(
            (curves[4].c1 - want).length() < 1e-12,
            "{} vs {want}",
            curves[4].c1
        );
        // The net: 2 rows of 2 lines and 3 columns of 1 line.
        assert_eq!(net(&p, View::Xy).len(), 7);
    }

    #[test]
    fn bad_patch_series_are_refused_at_their_value() {
        let plot = |series: &str| {
            let src =
                format!("[axes]\nview = \"isometric\"\n[[series]]\nkind = \"patch\"\n{series}\n");
            crate::plot::Plot::parse(&src, Path::new("p.toml"))
        };
        let pts = |n: usize| {
            let v: Vec<String> = (0..n).map(|k| format!("[{k}, 0, 1]")).collect();
            format!("points = [{}]", v.join(", "))
        };
        let ok = plot(&pts(16)).unwrap();
        assert_eq!(ok.series.len(), 2, "the net and the iso-curves");
        let e = plot(&pts(15)).unwrap_err();
        assert_eq!(e.line, 5, "{e}");
        assert!(
            e.message.contains("needs 16 control points, found 15"),
            "{e}"
        );
        let e = plot(&format!("{}\ndegree = [2, 1]", pts(16))).unwrap_err();
        assert!(e.message.contains("needs 6"), "{e}");
        let e = plot(&format!("{}\niso = 0", pts(16))).unwrap_err();
        assert_eq!(e.line, 6, "{e}");
        let e = plot("patches = \"missing.bpt\"").unwrap_err();
        assert!(e.message.contains("cannot read"), "{e}");
        let e = plot(&format!("{}\ntangents = true", pts(16))).unwrap_err();
        assert!(e.message.contains("does not apply"), "{e}");
    }
}
