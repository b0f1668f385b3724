//! The cost of texture sampling: one 1280×720 frame at 4 samples a pixel, a lit floor and
//! back wall (5 000 triangles, seen in perspective so that every mip level is used), drawn
//! with a 1024² sRGB texture under the default trilinear sampler, and the same frame with
//! the texture removed (everything else equal). The requirement is textured ≤ 2 × untextured.
//!
//! `cargo bench --bench texture` (one worker thread: per-core figures); with
//! `TEXTURE_BENCH_PAIRS=N`, the two frames alternately, N times each (see `main`).

use std::sync::Arc;

use divan::Bencher;
use flipbook::{
    rasterize, ColorSpace, DrawList, Material, PunctualLight, SamplePattern, Sampler, Shading,
    Texture, TextureRef, Triangle, UvTransform, Vertex, Viewport,
};
use glam::{DMat4, DVec3, Vec2, Vec3, Vec4};

fn main() {
    // `TEXTURE_BENCH_PNG=DIR` writes the two frames, to look at them.
    if let Some(dir) = std::env::var_os("TEXTURE_BENCH_PNG") {
        let tex = Arc::new(vec![texture()]);
        for (name, textured) in [("textured", true), ("untextured", false)] {
            let mut d = draw_list(textured, &tex);
            let img = rasterize(&mut d, &viewport(), &shading());
            let path = std::path::Path::new(&dir).join(format!("{name}.png"));
            img.write_png(&path, flipbook::PngLevel::Fast).unwrap();
        }
    }
    // `TEXTURE_BENCH_ONCE=textured` (or `untextured`) renders that frame once and exits:
    // a fixed workload for `valgrind --tool=callgrind` instruction counts.
    if let Some(which) = std::env::var_os("TEXTURE_BENCH_ONCE") {
        let tex = Arc::new(vec![texture()]);
        let mut d = draw_list(which == "textured", &tex);
        let img = one_thread().install(|| rasterize(&mut d, &viewport(), &shading()));
        std::hint::black_box(img);
        return;
    }
    // `TEXTURE_BENCH_PAIRS=N` renders the two frames alternately, N times each, and prints
    // their fastest and median times and ratios: both frames under the same machine load,
    // which divan's one-benchmark-after-the-other cannot promise on a shared machine.
    if let Some(n) = std::env::var_os("TEXTURE_BENCH_PAIRS") {
        let n: usize = n.to_str().and_then(|s| s.parse().ok()).unwrap_or(20);
        let tex = Arc::new(vec![texture()]);
        let lists = [draw_list(true, &tex), draw_list(false, &tex)];
        let (vp, sh) = (viewport(), shading());
        let pool = one_thread();
        let mut ms = [Vec::new(), Vec::new()];
        let mut ratios = Vec::new();
        for _ in 0..n {
            for (k, list) in lists.iter().enumerate() {
                let mut d = list.clone();
                let start = std::time::Instant::now();
                std::hint::black_box(pool.install(|| rasterize(&mut d, &vp, &sh)));
                ms[k].push(start.elapsed().as_secs_f64() * 1e3);
            }
            ratios.push(ms[0][ms[0].len() - 1] / ms[1][ms[1].len() - 1]);
        }
        let fastest_and_median = |v: &mut Vec<f64>| {
            v.sort_by(f64::total_cmp);
            (v[0], v[v.len() / 2])
        };
        let ((t0, tm), (u0, um), (_, rm)) = (
            fastest_and_median(&mut ms[0]),
            fastest_and_median(&mut ms[1]),
            fastest_and_median(&mut ratios),
        );
        println!(
            "{n} pairs: textured fastest {t0:.2} ms, median {tm:.2} ms; untextured fastest \
             {u0:.2} ms, median {um:.2} ms; ratio of fastest {:.3}, of medians {:.3}, median \
             ratio within a pair {rm:.3}",
            t0 / u0,
            tm / um
        );
        return;
    }
    divan::main();
}

fn one_thread() -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
}

const W: u32 = 1280;
const H: u32 = 720;

/// A 1024² texture (or `TEXTURE_BENCH_SIDE`², 1 to 4096, to see what the cache does):
/// 16 × 16 checks (of 64 texels at 1024²) with a fine per-texel pattern, so that
/// neighbouring levels differ and filtering does real work.
fn texture() -> Texture {
    let n: u32 = match std::env::var("TEXTURE_BENCH_SIDE") {
        Err(_) => 1024,
        Ok(s) => match s.parse() {
            Ok(n) if (1..=4096).contains(&n) => n,
            _ => {
                eprintln!("TEXTURE_BENCH_SIDE={s}: give a side from 1 to 4096");
                std::process::exit(2)
            }
        },
    };
    let texels = (0..n * n)
        .map(|k| {
            let (i, j) = (k % n, k / n);
            let on = ((i * 16 / n) + (j * 16 / n)).is_multiple_of(2);
            let fine = ((i * 7 + j * 13) % 32) as u8;
            if on {
                [220 - fine, 180, 120 + fine, 255]
            } else {
                [40 + fine, 60, 90, 255]
            }
        })
        .collect();
    Texture::from_rgba8(n, n, texels, ColorSpace::Srgb)
}

/// A floor `y = −1` and a wall `z = −30`, `n × n` quads each, UVs repeating 8 times.
fn draw_list(textured: bool, tex: &Arc<Vec<Texture>>) -> DrawList {
    let aspect = f64::from(W) / f64::from(H);
    let proj = DMat4::perspective_rh_gl(50f64.to_radians(), aspect, 0.1, 100.0);
    let eye = DMat4::look_at_rh(
        DVec3::new(0.0, 1.5, 6.0),
        DVec3::new(0.0, 0.0, -10.0),
        DVec3::Y,
    );
    let vp = proj * eye;
    let mut m = Material::metallic_roughness(Vec4::new(1.0, 1.0, 1.0, 1.0), 0.0, 0.5);
    if textured {
        m.base_texture = Some(TextureRef {
            texture: 0,
            sampler: Sampler::default(),
            transform: UvTransform::IDENTITY,
            tex_coord: 0,
        });
    } else {
        // The texture's mean colour, so that both frames look alike.
        m.color = Vec3::new(0.35, 0.3, 0.25);
    }
    let mut d = DrawList {
        materials: vec![m],
        textures: tex.clone(),
        ..Default::default()
    };
    let n = 50;
    let mut plane = |corner: DVec3, du: DVec3, dv: DVec3, normal: Vec3| {
        let base = d.vertices.len() as u32;
        for j in 0..=n {
            for i in 0..=n {
                let (s, t) = (f64::from(i) / f64::from(n), f64::from(j) / f64::from(n));
                let p = corner + du * s + dv * t;
                let mut v = Vertex::new(vp * p.extend(1.0), p.as_vec3(), normal);
                v.uv[0] = Vec2::new(s as f32, t as f32) * 8.0;
                d.vertices.push(v);
            }
        }
        for j in 0..n {
            for i in 0..n {
                let k = base + j * (n + 1) + i;
                let (a, b, c, e) = (k, k + 1, k + n + 2, k + n + 1);
                for v in [[a, e, c], [a, c, b]] {
                    d.triangles.push(Triangle {
                        v,
                        material: 0,
                        cull_back: false,
                    });
                }
            }
        }
    };
    plane(
        DVec3::new(-30.0, -1.0, -30.0),
        DVec3::new(60.0, 0.0, 0.0),
        DVec3::new(0.0, 0.0, 36.0),
        Vec3::Y,
    );
    plane(
        DVec3::new(-30.0, 29.0, -30.0),
        DVec3::new(60.0, 0.0, 0.0),
        DVec3::new(0.0, -30.0, 0.0),
        Vec3::Z,
    );
    d
}

fn viewport() -> Viewport {
    Viewport {
        width: W,
        height: H,
        near: 0.1,
        far: 100.0,
        orthographic: false,
        pattern: SamplePattern::new(4).unwrap(),
    }
}

fn shading() -> Shading {
    Shading {
        eye: Vec3::new(0.0, 1.5, 6.0),
        ambient: 0.15,
        lights: vec![PunctualLight::directional(
            Vec3::new(-0.5, -1.0, -0.3),
            Vec3::ONE,
        )],
        background: Vec3::ZERO,
        srgb: true,
    }
}

fn frame(b: Bencher, textured: bool) {
    let tex = Arc::new(vec![texture()]);
    let list = draw_list(textured, &tex);
    let (vp, sh) = (viewport(), shading());
    let pool = one_thread();
    b.bench_local(|| {
        let mut d = list.clone();
        pool.install(|| rasterize(&mut d, &vp, &sh))
    });
}

/// The frame with its texture (trilinear, sRGB decode per texel).
#[divan::bench(sample_count = 20)]
fn textured_frame(b: Bencher) {
    frame(b, true);
}

/// The same frame without the texture.
#[divan::bench(sample_count = 20)]
fn untextured_frame(b: Bencher) {
    frame(b, false);
}
