//! Pose evaluation. Run with `cargo bench --bench poses`.
//!
//! - `pose_10_keys`: an object with 10 keys, translation and rotation, catmull-rom,
//!   reflect ends: one whole pose (`Animation::pose_at`) per iteration, at times that walk
//!   over every segment.
//! - `translation_s1` / `rotation_10_keys`: the two channels alone; `translation_s1` is the
//!   peers' workload S1 (10 Vec3 keys at t = k,
//!   P_k = (k, 2 sin 0.9k, 3 cos 0.6k), times 1 + 7i/N), comparable with the `splines` crate.
//! - `world_poses_robot_arm`: every object of `scenes/robot-arm.toml` at one time, parent
//!   chains included.
//! - `slerp_one` / `slerp_plain_std` / `quat_arc_at` / `std_sin_cos` / `std_atan2`: the
//!   per-call costs inside a rotation: one `slerp` (ours), the same slerp written plainly
//!   with std's trigonometry and two quaternion products, one prepared first-level arc, and
//!   the two libm calls the plain form makes; pairs of S2-like rotations 0–40° apart.

use std::hint::black_box;

use divan::Bencher;
use flipbook::{slerp, Animation, Channel, Ends, Interpolation, Key, QuatArc, Rbt, Scene};
use glam::{DQuat, DVec3};

fn main() {
    divan::main();
}

const N: usize = 4096;

fn key<T>(t: f64, value: T) -> Key<T> {
    Key {
        t,
        value,
        inn: None,
        out: None,
    }
}

fn s1_channel() -> Channel<DVec3> {
    let keys = (0..10)
        .map(|k| {
            let kf = k as f64;
            key(
                kf,
                DVec3::new(kf, 2.0 * (0.9 * kf).sin(), 3.0 * (0.6 * kf).cos()),
            )
        })
        .collect();
    Channel::new(keys, Interpolation::CatmullRom, Ends::Reflect).unwrap()
}

/// S2's key rotations (extrinsic xyz Euler 15k°, 25k°, 10k°).
fn rotation_channel() -> Channel<DQuat> {
    let keys = (0..10)
        .map(|k| {
            let kf = k as f64;
            let (x, y, z) = (
                (15.0 * kf).to_radians(),
                (25.0 * kf).to_radians(),
                (10.0 * kf).to_radians(),
            );
            let q =
                DQuat::from_rotation_z(z) * DQuat::from_rotation_y(y) * DQuat::from_rotation_x(x);
            key(kf, q)
        })
        .collect();
    Channel::new(keys, Interpolation::CatmullRom, Ends::Reflect).unwrap()
}

/// Times spread over `[a, b)`, in a shuffled order so that the branch predictor cannot learn
/// the segment sequence.
fn times(a: f64, b: f64) -> Vec<f64> {
    let mut ts: Vec<f64> = (0..N)
        .map(|i| a + (b - a) * (i as f64 / N as f64))
        .collect();
    let mut state = 0x2545_f491_4f6c_dd1du64;
    for i in (1..N).rev() {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        ts.swap(i, (state % (i as u64 + 1)) as usize);
    }
    ts
}

#[divan::bench(sample_count = 200, sample_size = 1000)]
fn pose_10_keys(b: Bencher) {
    let anim = Animation {
        translation: s1_channel(),
        rotation: rotation_channel(),
        scale: Channel::new(Vec::new(), Interpolation::Linear, Ends::Reflect).unwrap(),
    };
    let ts = times(0.0, 9.0);
    let mut i = 0;
    b.bench_local(|| {
        i = (i + 1) % N;
        black_box(anim.pose_at(black_box(ts[i])))
    });
}

#[divan::bench(sample_count = 200, sample_size = 1000)]
fn translation_s1(b: Bencher) {
    let c = s1_channel();
    let ts = times(1.0, 8.0);
    let mut i = 0;
    b.bench_local(|| {
        i = (i + 1) % N;
        black_box(c.eval(black_box(ts[i])))
    });
}

/// S1 in the peer's own order: increasing times (the branch predictor learns the segment).
#[divan::bench(sample_count = 200, sample_size = 1000)]
fn translation_s1_in_order(b: Bencher) {
    let c = s1_channel();
    let ts: Vec<f64> = (0..N).map(|i| 1.0 + 7.0 * (i as f64 / N as f64)).collect();
    let mut i = 0;
    b.bench_local(|| {
        i = (i + 1) % N;
        black_box(c.eval(black_box(ts[i])))
    });
}

#[divan::bench(sample_count = 200, sample_size = 1000)]
fn rotation_10_keys(b: Bencher) {
    let c = rotation_channel();
    let ts = times(0.0, 9.0);
    let mut i = 0;
    b.bench_local(|| {
        i = (i + 1) % N;
        black_box(c.eval(black_box(ts[i])))
    });
}

#[divan::bench(sample_count = 200, sample_size = 1000)]
fn world_poses_robot_arm(b: Bencher) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/robot-arm.toml");
    let scene = Scene::load(&path).unwrap();
    let ts = times(scene.render.start, scene.render.end);
    let mut out: Vec<Rbt> = Vec::new();
    let mut i = 0;
    b.bench_local(|| {
        i = (i + 1) % N;
        scene.world_poses(black_box(ts[i]), &mut out);
        black_box(&out);
    });
}

/// `N` pairs of rotations 0–40° apart and a `u` for each (a level-2/3 slerp's inputs).
fn slerp_inputs() -> Vec<(DQuat, DQuat, f64)> {
    let ts = times(0.0, 1.0);
    (0..N)
        .map(|i| {
            let t = ts[i];
            let a = DQuat::from_euler(glam::EulerRot::ZYX, 3.0 * t, 2.0 * t + 0.3, 5.0 * t);
            let d = DQuat::from_axis_angle(DVec3::new(1.0, t, 0.5).normalize(), 0.7 * t);
            (a, d * a, ts[(i * 7 + 3) % N])
        })
        .collect()
}

/// The spec's slerp written plainly: `short(q1 q0⁻¹)^u q0` with std's `atan2` and `sin_cos`.
fn plain_slerp(q0: DQuat, q1: DQuat, u: f64) -> DQuat {
    let d = q1 * q0.conjugate();
    let d = if d.w < 0.0 { -d } else { d };
    let v = DVec3::new(d.x, d.y, d.z);
    let s = v.length();
    if s == 0.0 {
        return q0;
    }
    let k = v / s;
    let (sin, cos) = (u * s.atan2(d.w)).sin_cos();
    DQuat::from_xyzw(k.x * sin, k.y * sin, k.z * sin, cos) * q0
}

#[divan::bench(sample_count = 200, sample_size = 1000)]
fn slerp_one(b: Bencher) {
    let xs = slerp_inputs();
    let mut i = 0;
    b.bench_local(|| {
        i = (i + 1) % N;
        let (a, c, u) = black_box(xs[i]);
        black_box(slerp(a, c, u))
    });
}

#[divan::bench(sample_count = 200, sample_size = 1000)]
fn slerp_plain_std(b: Bencher) {
    let xs = slerp_inputs();
    let mut i = 0;
    b.bench_local(|| {
        i = (i + 1) % N;
        let (a, c, u) = black_box(xs[i]);
        black_box(plain_slerp(a, c, u))
    });
}

#[divan::bench(sample_count = 200, sample_size = 1000)]
fn quat_arc_at(b: Bencher) {
    let arcs: Vec<(QuatArc, f64)> = slerp_inputs()
        .into_iter()
        .map(|(a, c, u)| (QuatArc::new(a, c), u))
        .collect();
    let mut i = 0;
    b.bench_local(|| {
        i = (i + 1) % N;
        let (arc, u) = black_box(&arcs[i]);
        black_box(arc.at(*u))
    });
}

#[divan::bench(sample_count = 200, sample_size = 1000)]
fn std_sin_cos(b: Bencher) {
    let ts = times(0.0, 1.5);
    let mut i = 0;
    b.bench_local(|| {
        i = (i + 1) % N;
        black_box(black_box(ts[i]).sin_cos())
    });
}

#[divan::bench(sample_count = 200, sample_size = 1000)]
fn std_atan2(b: Bencher) {
    let sc: Vec<(f64, f64)> = times(0.0, 1.5).iter().map(|t| t.sin_cos()).collect();
    let mut i = 0;
    b.bench_local(|| {
        i = (i + 1) % N;
        let (s, c) = black_box(sc[i]);
        black_box(s.atan2(c))
    });
}
