//! The motion paths of a scene's objects in world space, computed once per render: the
//! curve the origin traces, its position at every frame and at every key, and (for
//! `motion_path = "keys"`) the Bezier controls `d_i`, `e_i` of each translation segment.

use glam::{DVec3, Vec3};

use crate::anim::Rbt;
use crate::raster::overlay::PathDrawing;
use crate::scene::Scene;

/// Frame dots are drawn only for scenes of at most this many frames (beyond it they would
/// merge into the curve anyway, and computing them would cost a pose per frame).
pub const MAX_FRAME_DOTS: u64 = 5000;

/// The paths of the objects that ask for one (`all`: every object), skipping objects that do
/// not move. `handles(i)` says whether object `i` also shows its Bezier controls.
pub(super) fn motion_paths(
    scene: &Scene,
    all: bool,
    handles: impl Fn(usize) -> bool,
) -> Vec<PathDrawing> {
    let wanted: Vec<usize> = (0..scene.objects().len())
        .filter(|&i| all || scene.objects()[i].motion_path)
        .collect();
    if wanted.is_empty() {
        return Vec::new();
    }
    let r = &scene.render;
    let frames = scene.frame_count();
    // Dense enough for a smooth curve: 8 points a frame, at least 200, at most 4000.
    let n = (frames.saturating_mul(8)).clamp(200, 4000) as usize;
    let span = r.end - r.start;
    let mut poses: Vec<Rbt> = Vec::new();
    let mut at = |t: f64, o: usize| -> Rbt {
        scene.world_poses(t, &mut poses);
        poses[o]
    };
    let mut out = Vec::new();
    for &o in &wanted {
        let curve: Vec<DVec3> = (0..=n)
            .map(|i| at(r.start + span * i as f64 / n as f64, o).t)
            .collect();
        // An object that does not move has no path to draw.
        if !curve.iter().any(|p| p.distance(curve[0]) > 1e-9) {
            continue;
        }
        let frame_dots: Vec<DVec3> = if frames <= MAX_FRAME_DOTS {
            (0..frames).map(|k| at(scene.frame_time(k), o).t).collect()
        } else {
            Vec::new()
        };
        let obj = &scene.objects()[o];
        let anim = &obj.animation;
        let mut times: Vec<f64> = anim
            .translation
            .keys()
            .iter()
            .map(|k| k.t)
            .chain(anim.rotation.keys().iter().map(|k| k.t))
            .filter(|t| (r.start..=r.end).contains(t))
            .collect();
        times.sort_by(f64::total_cmp);
        times.dedup();
        let keys: Vec<DVec3> = times.iter().map(|&t| at(t, o).t).collect();
        let mut pairs = Vec::new();
        if handles(o) {
            // Controls live in the parent's frame: place each at the parent's world pose at
            // the time of the key it belongs to (d_i with c_i at t_i, e_i with c_{i+1}).
            let parent = |t: f64, p: DVec3, at: &mut dyn FnMut(f64, usize) -> Rbt| match obj.parent
            {
                Some(q) => at(t, q).apply(p),
                None => p,
            };
            for s in anim.translation.segments() {
                let b = &s.bezier;
                let (c0, d) = (parent(s.t0, b.c0, &mut at), parent(s.t0, b.d, &mut at));
                let (c1, e) = (parent(s.t1, b.c1, &mut at), parent(s.t1, b.e, &mut at));
                pairs.push((c0, d));
                pairs.push((c1, e));
            }
        }
        // The object's colour, halfway to white, so the path stands out from it.
        let c = (obj.color + Vec3::ONE) * 0.5 * 255.0;
        out.push(PathDrawing {
            curve,
            frames: frame_dots,
            keys,
            handles: pairs,
            color: [c.x.round() as u8, c.y.round() as u8, c.z.round() as u8],
        });
    }
    out
}
