//! Workload W1 (`scenes/bench-w1.toml`: 24 312 triangles, 1280×720, 4 samples): one frame's raster time
//! (vertex stage, clipping, binning, rasterization, shading, resolve), its PNG encode time
//! at both levels, and a whole frame as `flipbook render` does it (render + encode + write).
//!
//! `cargo bench --bench render` (one worker thread: per-core figures)

use std::path::Path;

use divan::Bencher;
use flipbook::{Image, PngLevel, RenderOptions, Renderer, Scene};

fn main() {
    divan::main();
}

/// One worker thread: `render_frame` splits a frame's tile rows over rayon's pool, and the
/// figures here are per core.
fn one_thread() -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
}

fn w1() -> Renderer {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/bench-w1.toml");
    let scene = Scene::load(&path).expect("scenes/bench-w1.toml loads");
    Renderer::new(&scene, &RenderOptions::default()).expect("W1 renders")
}

/// Rasterize one W1 frame (1280×720, 4 samples a pixel, 24 312 triangles).
#[divan::bench(sample_count = 30)]
fn w1_frame_raster(b: Bencher) {
    let r = w1();
    let pool = one_thread();
    let mut k = 0;
    b.bench_local(|| {
        k = (k + 5) % 24;
        pool.install(|| r.render_frame(k))
    });
}

/// Same at one sample a pixel.
#[divan::bench(sample_count = 30)]
fn w1_frame_raster_1spp(b: Bencher) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/bench-w1.toml");
    let scene = Scene::load(&path).unwrap();
    let opts = RenderOptions {
        antialias: Some(1),
        ..RenderOptions::default()
    };
    let r = Renderer::new(&scene, &opts).unwrap();
    let pool = one_thread();
    b.bench_local(|| pool.install(|| r.render_frame(3)));
}

fn encode(img: &Image, level: PngLevel) -> Vec<u8> {
    img.to_png(level).unwrap()
}

/// PNG-encode one W1 frame, fast level (the default of `flipbook render`).
#[divan::bench(sample_count = 30)]
fn w1_frame_png_fast(b: Bencher) {
    let img = w1().render_frame(3);
    b.bench_local(|| encode(&img, PngLevel::Fast));
}

/// PNG-encode one W1 frame, best level (`--png best`).
#[divan::bench(sample_count = 10)]
fn w1_frame_png_best(b: Bencher) {
    let img = w1().render_frame(3);
    b.bench_local(|| encode(&img, PngLevel::Best));
}

/// Setup: load the scene and build its meshes.
#[divan::bench(sample_count = 30)]
fn w1_setup() -> Renderer {
    w1()
}
