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

use std::hint::black_box;

use divan::Bencher;
use flipbook::{Animation, Channel, Ends, Interpolation, Key, Rbt, Scene};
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
