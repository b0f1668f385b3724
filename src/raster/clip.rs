//! Homogeneous clipping (Sutherland–Hodgman against near, far and a guard band) and
//! back-face culling, ahead of [`snap`](super::setup::snap).

use glam::DVec4;

use super::draw::{Triangle, Vertex, Viewport};
use super::setup::{snap, Projected, Setup};

/// Clip planes `|x| ≤ GUARD·w`, `|y| ≤ GUARD·w`: triangles reaching past the image by more
/// than 1.5 image widths are clipped; the rest is rasterized as it is (bounding boxes are
/// clamped to the image).
const GUARD: f64 = 4.0;

/// The planes a vertex must be inside of, as signed distances (≥ 0 inside). The eye
/// distance is `w` (perspective) or `z` (orthographic).
fn plane_distances(c: DVec4, near: f64, far: f64, ortho: bool) -> [f64; 6] {
    let d = if ortho { c.z } else { c.w };
    [
        d - near,
        far - d,
        GUARD * c.w - c.x,
        GUARD * c.w + c.x,
        GUARD * c.w - c.y,
        GUARD * c.w + c.y,
    ]
}

fn lerp_vertex(a: &Vertex, b: &Vertex, t: f64) -> Vertex {
    let tf = t as f32;
    Vertex {
        clip: a.clip + (b.clip - a.clip) * t,
        world: a.world + (b.world - a.world) * tf,
        normal: a.normal + (b.normal - a.normal) * tf,
        uv: [0, 1].map(|k| a.uv[k] + (b.uv[k] - a.uv[k]) * tf),
        color: a.color + (b.color - a.color) * tf,
    }
}

/// Clips the polygon `poly` (vertex indices into `verts`) against plane `p`, appending new
/// vertices to `verts`. An edge's intersection is always computed from its inside end, so
/// two triangles sharing an edge get the same new vertex.
fn clip_polygon(
    poly: &[u32],
    verts: &mut Vec<Vertex>,
    p: usize,
    vp: &Viewport,
    out: &mut Vec<u32>,
) {
    let (near, far, ortho) = (vp.near, vp.far, vp.orthographic);
    out.clear();
    let n = poly.len();
    for i in 0..n {
        let a = poly[i];
        let b = poly[(i + 1) % n];
        let da = plane_distances(verts[a as usize].clip, near, far, ortho)[p];
        let db = plane_distances(verts[b as usize].clip, near, far, ortho)[p];
        if da >= 0.0 {
            out.push(a);
        }
        if (da >= 0.0) != (db >= 0.0) {
            let (i_, o_, di, do_) = if da >= 0.0 {
                (a, b, da, db)
            } else {
                (b, a, db, da)
            };
            let t = di / (di - do_);
            let v = lerp_vertex(&verts[i_ as usize], &verts[o_ as usize], t);
            verts.push(v);
            out.push((verts.len() - 1) as u32);
        }
    }
}

/// Clips, culls, snaps and sets up every triangle into `setups` (emptied first), with every
/// vertex projected once into `proj`. Appends clipped vertices to `verts`.
pub(super) fn setup_all(
    tris: &[Triangle],
    verts: &mut Vec<Vertex>,
    vp: &Viewport,
    setups: &mut Vec<Setup>,
    proj: &mut Vec<Projected>,
) {
    setups.clear();
    setups.reserve(tris.len());
    let mut poly = Vec::with_capacity(12);
    let mut tmp = Vec::with_capacity(12);
    // Every vertex projected once, not once per triangle; clipping appends its new
    // vertices to both.
    proj.clear();
    proj.extend(verts.iter().map(|v| Projected::new(v, vp)));
    for tri in tris {
        let c = tri.v.map(|i| verts[i as usize].clip);
        // Orientation seen from the eye, valid on either side of the camera plane:
        // det[(x, y, w)_0; (x, y, w)_1; (x, y, w)_2] > 0 ⇔ counter-clockwise in NDC.
        let r = |v: DVec4| glam::DVec3::new(v.x, v.y, v.w);
        let det = r(c[0]).dot(r(c[1]).cross(r(c[2])));
        if det == 0.0 || !det.is_finite() || (tri.cull_back && det < 0.0) {
            continue;
        }
        let flip = det < 0.0;
        let d = c.map(|v| plane_distances(v, vp.near, vp.far, vp.orthographic));
        let mut outside_all = false;
        let mut any_outside = [false; 6];
        for p in 0..6 {
            let outs = d.iter().filter(|d| d[p] < 0.0).count();
            outside_all |= outs == 3;
            any_outside[p] = outs > 0;
        }
        if outside_all {
            continue;
        }
        if !any_outside.contains(&true) {
            if let Some(s) = snap(tri.v, proj, vp, tri.material, flip) {
                setups.push(s);
            }
            continue;
        }
        poly.clear();
        poly.extend_from_slice(&tri.v);
        for (p, &out) in any_outside.iter().enumerate() {
            if out && poly.len() >= 3 {
                clip_polygon(&poly, verts, p, vp, &mut tmp);
                std::mem::swap(&mut poly, &mut tmp);
            }
        }
        proj.extend(verts[proj.len()..].iter().map(|v| Projected::new(v, vp)));
        for i in 1..poly.len().saturating_sub(1) {
            if let Some(s) = snap(
                [poly[0], poly[i], poly[i + 1]],
                proj,
                vp,
                tri.material,
                flip,
            ) {
                setups.push(s);
            }
        }
    }
}
