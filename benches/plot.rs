//! Workload W2 of the peer comparison (`benches/README.md`) in-process: one 800 × 600 plot of a Catmull-Rom
//! curve through 8 points, with control polygon, markers, axes and tick labels.
//!
//! `cargo bench --bench plot`. Compare `w2_whole_plot` with matplotlib's per-plot figure
//! (`peer_w2_matplotlib.py OUT --loop N`: new figure + draw + savefig + close).

use std::path::{Path, PathBuf};

use flipbook::{Plot, PngLevel};

fn main() {
    divan::main();
}

fn w2_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/plots/bench-w2.toml")
}

/// Parse + validate the plot file (Catmull-Rom segments through `Channel`, 400 samples).
#[divan::bench]
fn w2_load() -> Plot {
    Plot::load(divan::black_box(&w2_path())).unwrap()
}

/// Layout, strokes, markers, text → RGB image.
#[divan::bench]
fn w2_render(b: divan::Bencher) {
    let plot = Plot::load(&w2_path()).unwrap();
    b.bench(|| divan::black_box(&plot).render());
}

/// What matplotlib's per-plot figure covers: load, draw, encode the PNG (to memory).
#[divan::bench]
fn w2_whole_plot(b: divan::Bencher) {
    let path = w2_path();
    b.bench_local(|| {
        let img = Plot::load(&path).unwrap().render();
        divan::black_box(img.to_png(PngLevel::Fast).unwrap().len())
    });
}
