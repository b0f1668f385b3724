//! Points → cubic Bezier segments, and 3D → 2D views.
//!
//! Catmull-Rom curves are not computed here: the points become the keys of a
//! [`crate::Channel`] (times `t_i` by the chosen parameterisation) and its segments are the
//! Bezier controls `c_i, d_i, e_i, c_{i+1}` of the spec, with its end rules. With uniform
//! times that is the book's `d_i = c_i + (c_{i+1} − c_{i−1})/6`,
//! `e_i = c_{i+1} − (c_{i+2} − c_i)/6`.

use glam::{DVec2, DVec3};

use crate::spline::{Channel, ChannelError, CubicBezier, Ends, Interpolation, Key};

/// How a 3D curve is shown. Every view is a linear map, so projecting the Bezier controls
/// and drawing the cubic through them is exact (Bezier curves are affine invariant).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum View {
    /// `(x, y)`.
    #[default]
    Xy,
    /// `(x, z)`.
    Xz,
    /// `(y, z)`.
    Yz,
    /// Orthographic view from direction `(1, 1, 1)` with `+y` up:
    /// `(X, Y) = ((x − z)/√2, (−x + 2y − z)/√6)`.
    Isometric,
    /// Cabinet oblique view: `x` right, `y` up, `+z` (towards the viewer) drawn down-left
    /// at 45° and half length: `(X, Y) = (x − z/(2√2), y − z/(2√2))`.
    Oblique,
}

impl View {
    /// The 2D image of `p`.
    #[must_use]
    pub fn project(self, p: DVec3) -> DVec2 {
        match self {
            View::Xy => DVec2::new(p.x, p.y),
            View::Xz => DVec2::new(p.x, p.z),
            View::Yz => DVec2::new(p.y, p.z),
            View::Isometric => DVec2::new(
                (p.x - p.z) / 2f64.sqrt(),
                (-p.x + 2.0 * p.y - p.z) / 6f64.sqrt(),
            ),
            View::Oblique => {
                let k = 0.5 / 2f64.sqrt();
                DVec2::new(p.x - k * p.z, p.y - k * p.z)
            }
        }
    }

    /// True for the views whose 2D axes are not data axes (drawn with a triad, no ticks).
    #[must_use]
    pub fn is_projection(self) -> bool {
        matches!(self, View::Isometric | View::Oblique)
    }

    /// Default axis labels of the axis-aligned views.
    #[must_use]
    pub fn axis_names(self) -> (&'static str, &'static str) {
        match self {
            View::Xy => ("x", "y"),
            View::Xz => ("x", "z"),
            View::Yz => ("y", "z"),
            View::Isometric | View::Oblique => ("", ""),
        }
    }
}

/// Parameter values for Catmull-Rom through points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Times {
    /// `t_i = i` (the book's uniform spline, W2).
    #[default]
    Uniform,
    /// `t_{i+1} − t_i = |c_{i+1} − c_i|`.
    Chord,
    /// `t_{i+1} − t_i = |c_{i+1} − c_i|^{1/2}`.
    Centripetal,
}

impl Times {
    /// The parameter of each point; `t_0 = 0`. Coincident neighbours give equal times,
    /// which [`Channel::new`] refuses (the caller reports which point).
    #[must_use]
    pub fn of(self, points: &[DVec3]) -> Vec<f64> {
        let mut t = Vec::with_capacity(points.len());
        let mut acc = 0.0;
        for (i, p) in points.iter().enumerate() {
            if i > 0 {
                let d = p.distance(points[i - 1]);
                acc += match self {
                    Times::Uniform => 1.0,
                    Times::Chord => d,
                    Times::Centripetal => d.sqrt(),
                };
            }
            t.push(acc);
        }
        t
    }
}

/// A curve as Bezier segments in 3D with their parameter intervals.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Segments {
    pub beziers: Vec<CubicBezier<DVec3>>,
    /// Parameter length of each segment (1 for explicit Bezier segments).
    pub h: Vec<f64>,
}

/// Catmull-Rom through `points` at parameters `times`, with end rule `ends`: the segments of
/// the [`Channel`] with those keys.
pub(crate) fn catmull_rom(
    points: &[DVec3],
    times: &[f64],
    ends: Ends,
) -> Result<Segments, ChannelError> {
    let keys = points
        .iter()
        .zip(times)
        .map(|(&value, &t)| Key {
            t,
            value,
            inn: None,
            out: None,
        })
        .collect();
    let ch = Channel::new(keys, Interpolation::CatmullRom, ends)?;
    Ok(Segments {
        beziers: ch.segments().iter().map(|s| s.bezier).collect(),
        h: ch.segments().iter().map(|s| s.t1 - s.t0).collect(),
    })
}

/// Explicit Bezier controls `c0, d0, e0, c1, d1, e1, c2, …` (`3k + 1` points) → `k` segments.
pub(crate) fn bezier_chain(points: &[DVec3]) -> Segments {
    let beziers: Vec<_> = points
        .windows(4)
        .step_by(3)
        .map(|w| CubicBezier::new(w[0], w[1], w[2], w[3]))
        .collect();
    let h = vec![1.0; beziers.len()];
    Segments { beziers, h }
}

impl Segments {
    /// The segments seen through `view`.
    pub(crate) fn project(&self, view: View) -> Vec<CubicBezier<DVec2>> {
        self.beziers
            .iter()
            .map(|b| {
                CubicBezier::new(
                    view.project(b.c0),
                    view.project(b.d),
                    view.project(b.e),
                    view.project(b.c1),
                )
            })
            .collect()
    }

    /// Velocity `c′(t)` at each segment start (`3(d_i − c_i)/h_i`) and at the end of the last
    /// segment (`3(c_n − e_{n−1})/h_{n−1}`), with its foot point.
    pub(crate) fn tangents(&self) -> Vec<(DVec3, DVec3)> {
        let mut out: Vec<(DVec3, DVec3)> = self
            .beziers
            .iter()
            .zip(&self.h)
            .map(|(b, &h)| (b.c0, (b.d - b.c0) * (3.0 / h)))
            .collect();
        if let (Some(b), Some(&h)) = (self.beziers.last(), self.h.last()) {
            out.push((b.c1, (b.c1 - b.e) * (3.0 / h)));
        }
        out
    }
}

/// `n ≥ 2` samples of a chain of segments at `u_k = m·k/(n − 1)` (`m` segments): segment
/// `i = min(⌊u⌋, m − 1)` at `u − i` (W2's sampling).
#[must_use]
pub(crate) fn sample_chain(segs: &[CubicBezier<DVec2>], n: usize) -> Vec<DVec2> {
    let m = segs.len();
    if m == 0 {
        return Vec::new();
    }
    let n = n.max(2);
    (0..n)
        .map(|k| {
            let u = m as f64 * k as f64 / (n - 1) as f64;
            let i = (u.floor() as usize).min(m - 1);
            segs[i].eval(u - i as f64)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn views_are_the_documented_linear_maps() {
        let p = DVec3::new(1.0, 2.0, 3.0);
        assert_eq!(View::Xy.project(p), DVec2::new(1.0, 2.0));
        assert_eq!(View::Xz.project(p), DVec2::new(1.0, 3.0));
        assert_eq!(View::Yz.project(p), DVec2::new(2.0, 3.0));
        // Isometric: the three unit axes have images of equal length √(2/3), 120° apart.
        let imgs: Vec<DVec2> = [DVec3::X, DVec3::Y, DVec3::Z]
            .iter()
            .map(|&a| View::Isometric.project(a))
            .collect();
        for v in &imgs {
            assert!((v.length() - (2.0f64 / 3.0).sqrt()).abs() < 1e-12, "{v}");
        }
        for i in 0..3 {
            let c = imgs[i].dot(imgs[(i + 1) % 3]) / imgs[i].length_squared();
            assert!((c + 0.5).abs() < 1e-12, "cos = {c}");
        }
        // The view direction (1, 1, 1) collapses to a point.
        assert!(View::Isometric.project(DVec3::ONE).length() < 1e-12);
        // Oblique: z at half length, 45° down-left.
        let z = View::Oblique.project(DVec3::Z);
        assert!((z.length() - 0.5).abs() < 1e-12 && (z.x - z.y).abs() < 1e-12 && z.x < 0.0);
    }

    #[test]
    fn chord_times_accumulate_distances() {
        let pts = [
            DVec3::ZERO,
            DVec3::new(3.0, 4.0, 0.0),
            DVec3::new(3.0, 4.0, 2.0),
        ];
        assert_eq!(Times::Uniform.of(&pts), vec![0.0, 1.0, 2.0]);
        assert_eq!(Times::Chord.of(&pts), vec![0.0, 5.0, 7.0]);
        let c = Times::Centripetal.of(&pts);
        assert!((c[2] - (5f64.sqrt() + 2f64.sqrt())).abs() < 1e-12);
    }

    #[test]
    fn bezier_chain_shares_end_points() {
        let pts: Vec<DVec3> = (0..7).map(|i| DVec3::splat(i as f64)).collect();
        let s = bezier_chain(&pts);
        assert_eq!(s.beziers.len(), 2);
        assert_eq!(s.beziers[0].c1, s.beziers[1].c0);
        assert_eq!(s.beziers[1].c1, pts[6]);
    }

    #[test]
    fn sampling_hits_both_ends_and_the_joints() {
        let pts: Vec<DVec3> = (0..7)
            .map(|i| DVec3::new(i as f64, (i * i) as f64, 0.0))
            .collect();
        let segs = bezier_chain(&pts).project(View::Xy);
        let s = sample_chain(&segs, 5);
        assert_eq!(s.len(), 5);
        assert_eq!(s[0], DVec2::new(0.0, 0.0));
        assert_eq!(s[2], DVec2::new(3.0, 9.0));
        assert_eq!(s[4], DVec2::new(6.0, 36.0));
    }
}
