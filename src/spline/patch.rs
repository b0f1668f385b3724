//! Tensor-product Bezier patches, evaluated by the curves' de Casteljau in `u`, then in `v`.

use glam::DVec3;

use super::bezier::{de_casteljau, de_casteljau_levels};

/// The largest degree a patch may have in either direction (a `.bpt` file or an inline patch
/// asking for more is refused on load).
pub const MAX_PATCH_DEGREE: usize = 16;

/// A tensor-product Bezier patch of degree `m × n`:
///
/// ```text
/// S(u, v) = Σ_{i=0..m} Σ_{j=0..n} B_i^m(u) B_j^n(v) P_ij,   u, v ∈ [0, 1]
/// B_i^m(u) = C(m, i) u^i (1 − u)^{m−i}        (the Bernstein polynomials)
/// ```
///
/// Control point `P_ij` is `points[i·(n+1) + j]`: `m + 1` rows (along `u`) of `n + 1` points
/// (along `v`), the order of the `.bpt` format.
#[derive(Debug, Clone, PartialEq)]
pub struct BezierPatch {
    m: usize,
    n: usize,
    points: Vec<DVec3>,
}

/// A point of a patch with its two partial derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PatchSample {
    /// `S(u, v)`.
    pub position: DVec3,
    /// `∂S/∂u`.
    pub du: DVec3,
    /// `∂S/∂v`.
    pub dv: DVec3,
}

impl PatchSample {
    /// `∂S/∂u × ∂S/∂v`, not normalised: zero where the patch is degenerate.
    #[must_use]
    pub fn cross(&self) -> DVec3 {
        self.du.cross(self.dv)
    }
}

impl BezierPatch {
    /// The patch of degree `m × n` with these `(m+1)(n+1)` control points (row-major, see
    /// [`BezierPatch`]); `None` when the count is wrong, a degree is 0 or above
    /// [`MAX_PATCH_DEGREE`], or a point is not finite.
    #[must_use]
    pub fn new(m: usize, n: usize, points: Vec<DVec3>) -> Option<Self> {
        let ok_degree = |d: usize| (1..=MAX_PATCH_DEGREE).contains(&d);
        (ok_degree(m)
            && ok_degree(n)
            && points.len() == (m + 1) * (n + 1)
            && points.iter().all(|p| p.is_finite()))
        .then_some(BezierPatch { m, n, points })
    }

    /// A bicubic patch from its 16 control points (4 rows of 4).
    #[must_use]
    pub fn bicubic(points: [DVec3; 16]) -> Self {
        BezierPatch {
            m: 3,
            n: 3,
            points: points.to_vec(),
        }
    }

    /// Degrees `(m, n)` in `u` and `v`.
    #[must_use]
    pub fn degrees(&self) -> (usize, usize) {
        (self.m, self.n)
    }

    /// The control points, row-major (`P_ij` at `i·(n+1) + j`).
    #[must_use]
    pub fn points(&self) -> &[DVec3] {
        &self.points
    }

    /// `P_ij`.
    #[must_use]
    pub fn point(&self, i: usize, j: usize) -> DVec3 {
        self.points[i * (self.n + 1) + j]
    }

    /// The boundary curve's control points: `edge(0)` is `u = 0` (`P_0j`, `j` rising),
    /// `edge(1)` is `u = 1` (`P_mj`), `edge(2)` is `v = 0` (`P_i0`, `i` rising), `edge(3)` is
    /// `v = 1` (`P_in`). The patch restricted to that edge is this Bezier curve.
    #[must_use]
    pub fn edge(&self, which: usize) -> Vec<DVec3> {
        match which {
            0 => (0..=self.n).map(|j| self.point(0, j)).collect(),
            1 => (0..=self.n).map(|j| self.point(self.m, j)).collect(),
            2 => (0..=self.m).map(|i| self.point(i, 0)).collect(),
            _ => (0..=self.m).map(|i| self.point(i, self.n)).collect(),
        }
    }

    /// `S(u, v)` by de Casteljau: each column `P_{·j}` reduced in `u` gives the `n + 1` points
    /// `Q_j(u)`, then `Q` reduced in `v` gives `S(u, v)`. Exactly a control point at a corner,
    /// and exactly the boundary curve's de Casteljau value on an edge.
    #[must_use]
    pub fn eval(&self, u: f64, v: f64) -> DVec3 {
        let mut q: Vec<DVec3> = (0..=self.n)
            .map(|j| de_casteljau(&mut self.column(j), u))
            .collect();
        de_casteljau(&mut q, v)
    }

    /// `S(u, v)` and both partial derivatives, from de Casteljau's last levels:
    ///
    /// ```text
    /// column j, reduced in u to its last two points a_j, b_j:
    ///     Q_j = lerp(a_j, b_j, u)       ∂Q_j/∂u = m (b_j − a_j)
    /// Q reduced in v to its last two points a, b:
    ///     S = lerp(a, b, v)             ∂S/∂v = n (b − a)
    /// ∂S/∂u = (the ∂Q_j/∂u reduced in v)
    /// ```
    #[must_use]
    pub fn sample(&self, u: f64, v: f64) -> PatchSample {
        let mut q = Vec::with_capacity(self.n + 1);
        let mut qu = Vec::with_capacity(self.n + 1);
        for j in 0..=self.n {
            let mut col = self.column(j);
            de_casteljau_levels(&mut col, u, 1);
            q.push(<DVec3 as super::SplineValue>::lerp(col[0], col[1], u));
            qu.push((col[1] - col[0]) * self.m as f64);
        }
        let du = de_casteljau(&mut qu, v);
        de_casteljau_levels(&mut q, v, 1);
        PatchSample {
            position: <DVec3 as super::SplineValue>::lerp(q[0], q[1], v),
            du,
            dv: (q[1] - q[0]) * self.n as f64,
        }
    }

    /// The unit normal `normalize(∂S/∂u × ∂S/∂v)` at `(u, v)`.
    ///
    /// Where the cross product vanishes (a degenerate edge whose control points coincide, such
    /// as the pole at the top of the teapot's lid, or a cusp), this returns the limit normal,
    /// approximated by the normal at a point moved toward the patch centre `(½, ½)` by a
    /// fraction `δ = 10⁻⁴, 10⁻³, 10⁻², 10⁻¹` of the way, the first that is not degenerate.
    /// `None` when even that fails: the patch has collapsed to a curve or a point around
    /// `(u, v)` (the mesh builder then uses the neighbouring samples' normals).
    ///
    /// "Vanishes" means `‖∂u × ∂v‖ ≤ 10⁻¹² · (‖∂u‖² + ‖∂v‖²)`, or both partials zero.
    #[must_use]
    pub fn normal(&self, u: f64, v: f64) -> Option<DVec3> {
        let at = |u: f64, v: f64| {
            let s = self.sample(u, v);
            let c = s.cross();
            let scale = s.du.length_squared() + s.dv.length_squared();
            (scale > 0.0 && c.length_squared() > (1e-12 * scale).powi(2)).then(|| c.normalize())
        };
        at(u, v).or_else(|| {
            [1e-4, 1e-3, 1e-2, 1e-1].iter().find_map(|&d| {
                let nu = u + (0.5 - u) * d;
                let nv = v + (0.5 - v) * d;
                at(nu, nv)
            })
        })
    }

    /// The Bernstein form of [`BezierPatch::eval`], for tests:
    /// `Σ_i Σ_j C(m,i) u^i (1−u)^{m−i} C(n,j) v^j (1−v)^{n−j} P_ij`.
    #[must_use]
    pub fn bernstein(&self, u: f64, v: f64) -> DVec3 {
        let mut s = DVec3::ZERO;
        for i in 0..=self.m {
            for j in 0..=self.n {
                s += self.point(i, j) * (bernstein(self.m, i, u) * bernstein(self.n, j, v));
            }
        }
        s
    }

    fn column(&self, j: usize) -> Vec<DVec3> {
        (0..=self.m).map(|i| self.point(i, j)).collect()
    }
}

/// `B_i^n(t) = C(n, i) tⁱ (1 − t)^{n−i}`.
#[must_use]
pub fn bernstein(n: usize, i: usize, t: f64) -> f64 {
    let mut c = 1.0;
    for k in 0..i {
        c = c * (n - k) as f64 / (k + 1) as f64;
    }
    c * t.powi(i as i32) * (1.0 - t).powi((n - i) as i32)
}

#[cfg(test)]
#[path = "patch_tests.rs"]
mod tests;
