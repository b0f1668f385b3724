//! The shading stage's materials through the whole rasterizer, against values derived by
//! hand: textured quads with known UVs (nearest texels, bilinear values, mip levels),
//! perspective-correct UVs, the alpha test, blending, double-sided lighting, emission and
//! the sRGB round trip.

use std::sync::Arc;

use glam::{DVec4, Vec2, Vec3, Vec4};

use super::*;
use crate::output::Image;
use crate::simd::{Isa, Portable};
use crate::texture::{srgb_to_linear, ColorSpace, Filter, Sampler, Texture, UvTransform, Wrap};

fn viewport(w: u32, h: u32, samples: u32) -> Viewport {
    Viewport {
        width: w,
        height: h,
        near: 0.1,
        far: 100.0,
        orthographic: false,
        pattern: SamplePattern::new(samples).unwrap(),
    }
}

fn shading(lights: Vec<PunctualLight>, srgb: bool) -> Shading {
    Shading {
        eye: Vec3::ZERO,
        ambient: 0.0,
        lights,
        background: Vec3::new(0.0, 0.0, 1.0),
        srgb,
    }
}

/// A vertex at pixel position `(x, y)`, `w` in front of the eye, with UV `uv`.
fn vertex(x: f64, y: f64, w: f64, uv: Vec2, vw: u32, vh: u32) -> Vertex {
    let xn = 2.0 * x / f64::from(vw) - 1.0;
    let yn = 1.0 - 2.0 * y / f64::from(vh);
    let mut v = Vertex::new(DVec4::new(xn * w, yn * w, 0.0, w), Vec3::ZERO, Vec3::Z);
    v.uv = [uv, uv * 2.0];
    v
}

/// A quad over the pixel rectangle `[x0, x1] × [y0, y1]` with UV (0, 0) at its top-left and
/// (1, 1) at its bottom-right corner, vertex distances `w` (top-left, top-right,
/// bottom-right, bottom-left), drawn with material `material`.
#[allow(clippy::too_many_arguments)]
fn quad(
    d: &mut DrawList,
    r: [f64; 4],
    w: [f64; 4],
    material: u32,
    vw: u32,
    vh: u32,
    cull_back: bool,
) {
    let base = d.vertices.len() as u32;
    let corners = [
        (r[0], r[1], Vec2::new(0.0, 0.0)),
        (r[2], r[1], Vec2::new(1.0, 0.0)),
        (r[2], r[3], Vec2::new(1.0, 1.0)),
        (r[0], r[3], Vec2::new(0.0, 1.0)),
    ];
    for (k, &(x, y, uv)) in corners.iter().enumerate() {
        d.vertices.push(vertex(x, y, w[k], uv, vw, vh));
    }
    // Counter-clockwise seen from the eye (y up): top-left, bottom-left, bottom-right, …
    for t in [[0, 3, 2], [0, 2, 1]] {
        d.triangles.push(Triangle {
            v: t.map(|i| base + i),
            material,
            cull_back,
        });
    }
}

fn textured(texture: u32, sampler: Sampler) -> Material {
    let mut m = Material::flat(Vec3::ONE, 0.0, 1.0, true);
    m.base_texture = Some(TextureRef {
        texture,
        sampler,
        transform: UvTransform::IDENTITY,
        tex_coord: 0,
    });
    m
}

const NEAREST: Sampler = Sampler {
    wrap_s: Wrap::Repeat,
    wrap_t: Wrap::Repeat,
    mag: Filter::Nearest,
    min: Filter::Nearest,
    mip: None,
};

/// `n × n` texels, blocks of `b × b` alternating black and white; red also holds the texel
/// column and green the row, so that every texel of a block-1 board is distinct.
fn checker(n: u32, b: u32) -> Texture {
    let texels = (0..n * n)
        .map(|k| {
            let (i, j) = (k % n, k / n);
            let on = ((i / b) + (j / b)).is_multiple_of(2);
            let v = if on { 255 } else { 0 };
            if b == 1 {
                [(i * 16) as u8, (j * 16) as u8, v, 255]
            } else {
                [v, v, v, 255]
            }
        })
        .collect();
    Texture::from_rgba8(n, n, texels, ColorSpace::Linear)
}

fn one_quad(tex: Texture, m: Material, size: u32, samples: u32) -> Image {
    let mut d = DrawList {
        textures: Arc::new(vec![tex]),
        materials: vec![m],
        ..Default::default()
    };
    let s = f64::from(size);
    quad(&mut d, [0.0, 0.0, s, s], [1.0; 4], 0, size, size, false);
    rasterize(
        &mut d,
        &viewport(size, size, samples),
        &shading(vec![], false),
    )
}

fn px(img: &Image, x: u32, y: u32) -> [u8; 3] {
    let i = ((y * img.width + x) * 3) as usize;
    [img.pixels[i], img.pixels[i + 1], img.pixels[i + 2]]
}

#[test]
fn nearest_reads_the_exact_texel_at_each_pixel() {
    // A 4 × 4 board on 8 × 8 pixels: pixel (x, y) has UV ((x + ½)/8, (y + ½)/8), inside
    // texel (⌊x/2⌋, ⌊y/2⌋).
    let img = one_quad(checker(4, 1), textured(0, NEAREST), 8, 1);
    for y in 0..8u32 {
        for x in 0..8u32 {
            let (i, j) = (x / 2, y / 2);
            let on = (i + j).is_multiple_of(2);
            let want = [(i * 16) as u8, (j * 16) as u8, if on { 255 } else { 0 }];
            assert_eq!(px(&img, x, y), want, "pixel ({x}, {y})");
        }
    }
}

#[test]
fn bilinear_values_by_hand() {
    // A 2 × 1 texture (red 0 and 255) stretched over 8 × 8 pixels, clamped: at pixel x the
    // texel coordinate is (x + ½)/8 · 2 − ½, so the red value is 255 · clamp((x − 1.5)/4, 0, 1).
    let t = Texture::from_rgba8(
        2,
        1,
        vec![[0, 0, 0, 255], [255, 0, 0, 255]],
        ColorSpace::Linear,
    );
    let s = Sampler {
        wrap_s: Wrap::ClampToEdge,
        wrap_t: Wrap::ClampToEdge,
        mag: Filter::Linear,
        min: Filter::Linear,
        mip: None,
    };
    let img = one_quad(t, textured(0, s), 8, 1);
    for x in 0..8 {
        let want = (255.0 * ((x as f32 - 1.5) / 4.0).clamp(0.0, 1.0)).round() as i32;
        let got = i32::from(px(&img, x, 3)[0]);
        assert!((got - want).abs() <= 1, "pixel {x}: {got}, want {want}");
    }
}

#[test]
fn mip_level_follows_the_uv_derivatives() {
    // A 64 × 64 board of 8 × 8 blocks. On 8 × 8 pixels a pixel spans 8 texels: λ = 3, the
    // 8 × 8 level, whose texels are whole blocks: the board comes out crisp. On 4 × 4 pixels,
    // λ = 4: the 4 × 4 level, each texel the mean of 2 × 2 blocks, grey.
    let tri = Sampler::default();
    let img = one_quad(checker(64, 8), textured(0, tri), 8, 1);
    for y in 0..8u32 {
        for x in 0..8u32 {
            let want = if (x + y).is_multiple_of(2) { 255 } else { 0 };
            assert_eq!(px(&img, x, y)[0], want, "λ = 3, pixel ({x}, {y})");
        }
    }
    // (Nearest inside a level, so that only the level choice can make the grey.)
    let point_mips = Sampler {
        mag: Filter::Nearest,
        min: Filter::Nearest,
        ..tri
    };
    let img = one_quad(checker(64, 8), textured(0, point_mips), 4, 1);
    for y in 0..4 {
        for x in 0..4 {
            let v = i32::from(px(&img, x, y)[0]);
            assert!((v - 128).abs() <= 1, "λ = 4, pixel ({x}, {y}): {v}");
        }
    }
    // Without mipmaps (and nearest minification) the same 4 × 4 quad reads the base level:
    // black or white.
    let base_only = Sampler {
        mip: None,
        ..point_mips
    };
    let img = one_quad(checker(64, 8), textured(0, base_only), 4, 1);
    assert!(img.pixels.iter().all(|&v| v == 0 || v == 255));
}

#[test]
fn uvs_are_perspective_correct() {
    // A quad whose right edge is 4× farther away than its left: u is not linear across the
    // screen but u/w and 1/w are. A 256-texel ramp (red = texel index) read with nearest
    // shows u at each pixel centre; compare with u = (λ/w_r) / ((1 − λ)/w_l + λ/w_r), λ the
    // screen-space fraction across the quad.
    let n = 256;
    let ramp = Texture::from_rgba8(
        n,
        1,
        (0..n).map(|i| [i as u8, 0, 0, 255]).collect(),
        ColorSpace::Linear,
    );
    let mut d = DrawList {
        textures: Arc::new(vec![ramp]),
        materials: vec![textured(0, NEAREST)],
        ..Default::default()
    };
    let (w_l, w_r) = (1.0, 4.0);
    quad(
        &mut d,
        [0.0, 0.0, 32.0, 4.0],
        [w_l, w_r, w_r, w_l],
        0,
        32,
        4,
        false,
    );
    let img = rasterize(&mut d, &viewport(32, 4, 1), &shading(vec![], false));
    for x in 0..32u32 {
        let lam = (f64::from(x) + 0.5) / 32.0;
        let u = (lam / w_r) / ((1.0 - lam) / w_l + lam / w_r);
        let want = (u * f64::from(n)).floor() as i32;
        let got = i32::from(px(&img, x, 2)[0]);
        assert!(
            (got - want).abs() <= 1,
            "pixel {x}: texel {got}, want {want}"
        );
    }
    // Affine interpolation would be far off in the middle: λ = ½ gives u = 0.2, not 0.5.
    assert!(i32::from(px(&img, 16, 2)[0]) < 60);
}

#[test]
fn texcoord_one_and_the_transform_are_applied() {
    // The vertices' second UV set is twice the first, so texCoord 1 reads the board twice
    // over; a transform with offset ½ shifts it back by half a tile.
    let mut m = textured(0, NEAREST);
    m.base_texture.as_mut().unwrap().tex_coord = 1;
    let img = one_quad(checker(4, 1), m, 8, 1);
    // Pixel (x, y): UV1 = 2·((x + ½)/8, …) → texel ⌊x⌋ mod 4.
    for x in 0..8 {
        assert_eq!(px(&img, x, 0)[0], ((x % 4) * 16) as u8);
    }
    let mut m = textured(0, NEAREST);
    m.base_texture.as_mut().unwrap().transform = UvTransform::new([0.5, 0.0], 0.0, [1.0, 1.0]);
    let img = one_quad(checker(4, 1), m, 8, 1);
    for x in 0..8 {
        assert_eq!(px(&img, x, 0)[0], (((x / 2 + 2) % 4) * 16) as u8);
    }
}

#[test]
fn alpha_mask_cuts_per_sample_and_lets_the_far_surface_show() {
    // A far red quad, and in front of it a masked white one whose texture is transparent on
    // its left half (alpha 0) and opaque on the right (alpha 1); cutoff ½.
    let tex = Texture::from_rgba8(
        2,
        1,
        vec![[255, 255, 255, 0], [255, 255, 255, 255]],
        ColorSpace::Linear,
    );
    let mut front = textured(0, NEAREST);
    front.alpha_mode = AlphaMode::Mask(0.5);
    let back = Material::flat(Vec3::X, 0.0, 1.0, true);
    for samples in [1, 4] {
        let mut d = DrawList {
            textures: Arc::new(vec![tex.clone()]),
            materials: vec![front, back],
            ..Default::default()
        };
        quad(&mut d, [0.0, 0.0, 8.0, 8.0], [2.0; 4], 1, 8, 8, false);
        quad(&mut d, [0.0, 0.0, 8.0, 8.0], [1.0; 4], 0, 8, 8, false);
        let img = rasterize(&mut d, &viewport(8, 8, samples), &shading(vec![], false));
        for x in 0..8 {
            let want = if x < 4 { [255, 0, 0] } else { [255, 255, 255] };
            assert_eq!(px(&img, x, 5), want, "{samples} spp, pixel {x}");
        }
    }
    // Per sample: the front quad shifted left by half a pixel puts the alpha edge at
    // x = 3.5, inside pixel 3, whose samples sit at x = 3 + 1/8, 3/8, 5/8, 7/8: two pass.
    let tex = Texture::from_rgba8(
        2,
        1,
        vec![[255, 255, 255, 0], [255, 255, 255, 255]],
        ColorSpace::Linear,
    );
    let mut d = DrawList {
        textures: Arc::new(vec![tex]),
        materials: vec![front, back],
        ..Default::default()
    };
    quad(&mut d, [0.0, 0.0, 8.0, 8.0], [2.0; 4], 1, 8, 8, false);
    quad(&mut d, [-0.5, 0.0, 7.5, 8.0], [1.0; 4], 0, 8, 8, false);
    let img = rasterize(&mut d, &viewport(8, 8, 4), &shading(vec![], false));
    // Pixel 3: half red, half white → (255, 128, 128).
    let p = px(&img, 3, 5);
    assert_eq!(p[0], 255);
    assert!((i32::from(p[1]) - 128).abs() <= 1, "{p:?}");
}

#[test]
fn blended_quads_composite_in_order_over_the_opaque_pass() {
    // Opaque red far away; two blended quads in front, drawn (as the vertex stage sorts them)
    // back to front: green with alpha ¼, then white with alpha ½.
    let red = Material::flat(Vec3::X, 0.0, 1.0, true);
    let mut green = Material::flat(Vec3::Y, 0.0, 1.0, true);
    green.alpha = 0.25;
    green.alpha_mode = AlphaMode::Blend;
    let mut white = Material::flat(Vec3::ONE, 0.0, 1.0, true);
    white.alpha = 0.5;
    white.alpha_mode = AlphaMode::Blend;
    let mut d = DrawList {
        materials: vec![red, green, white],
        ..Default::default()
    };
    quad(&mut d, [0.0, 0.0, 8.0, 8.0], [4.0; 4], 0, 8, 8, false);
    quad(&mut d, [0.0, 0.0, 8.0, 4.0], [2.0; 4], 1, 8, 8, false);
    quad(&mut d, [0.0, 0.0, 4.0, 8.0], [1.0; 4], 2, 8, 8, false);
    // Behind the red quad: a blended quad that must not show.
    quad(&mut d, [0.0, 0.0, 8.0, 8.0], [8.0; 4], 2, 8, 8, false);
    let img = rasterize(&mut d, &viewport(8, 8, 1), &shading(vec![], false));
    let c = |v: [f32; 3]| v.map(|c| (c * 255.0).round() as u8);
    // Green over red: (0.75, 0.25, 0); then white ½ over that: (0.875, 0.625, 0.5).
    assert_eq!(px(&img, 6, 2), c([0.75, 0.25, 0.0]));
    assert_eq!(px(&img, 2, 2), c([0.875, 0.625, 0.5]));
    assert_eq!(px(&img, 2, 6), c([1.0, 0.5, 0.5]));
    assert_eq!(px(&img, 6, 6), [255, 0, 0]);
}

#[test]
fn double_sided_back_faces_are_lit_with_the_flipped_normal() {
    // The same wall seen from its back (its normal points away from the eye) is lit like the
    // front of a wall facing the eye, when it is drawn (no culling); culled, it vanishes.
    let light = PunctualLight::directional(Vec3::new(0.3, -0.2, -1.0), Vec3::ONE);
    let sh = shading(vec![light], false);
    let lit = Material::metallic_roughness(Vec4::new(0.8, 0.5, 0.2, 1.0), 0.0, 0.5);
    let render = |normal: Vec3, reverse: bool, cull_back: bool| {
        let mut d = DrawList {
            materials: vec![lit],
            ..Default::default()
        };
        quad(&mut d, [0.0, 0.0, 8.0, 8.0], [3.0; 4], 0, 8, 8, cull_back);
        for v in &mut d.vertices {
            v.normal = normal;
            v.world = Vec3::new(0.0, 0.0, -3.0);
        }
        if reverse {
            for t in &mut d.triangles {
                t.v.swap(1, 2);
            }
        }
        rasterize(&mut d, &viewport(8, 8, 1), &sh)
    };
    let front = render(Vec3::Z, false, true);
    let back = render(Vec3::NEG_Z, true, false);
    // (The two windings interpolate in a different order: equal within a rounding step.)
    for (a, b) in front.pixels.iter().zip(&back.pixels) {
        assert!(a.abs_diff(*b) <= 1, "front {a}, back {b}");
    }
    // Lit: N·L = L_z > 0, so the colour is more than the (zero) ambient term.
    assert!(px(&front, 4, 4)[0] > 100);
    let culled = render(Vec3::NEG_Z, true, true);
    assert!(culled.pixels.chunks(3).all(|p| p == [0, 0, 255]));
}

#[test]
fn emission_adds_to_the_lit_colour() {
    let mut m = Material::metallic_roughness(Vec4::new(0.0, 0.0, 0.0, 1.0), 0.0, 1.0);
    m.emissive = Vec3::new(0.5, 0.25, 0.0);
    let mut d = DrawList {
        materials: vec![m],
        ..Default::default()
    };
    quad(&mut d, [0.0, 0.0, 4.0, 4.0], [1.0; 4], 0, 4, 4, false);
    let img = rasterize(&mut d, &viewport(4, 4, 1), &shading(vec![], false));
    assert_eq!(px(&img, 1, 1), [128, 64, 0]);
}

#[test]
fn srgb_texels_round_trip_through_linear_shading() {
    // Every 8-bit sRGB value, decoded for shading and encoded for the frame, comes back.
    let tex = Texture::from_rgba8(
        256,
        1,
        (0..256).map(|k| [k as u8, 255 - k as u8, 0, 255]).collect(),
        ColorSpace::Srgb,
    );
    let mut d = DrawList {
        textures: Arc::new(vec![tex]),
        materials: vec![textured(0, NEAREST)],
        ..Default::default()
    };
    quad(&mut d, [0.0, 0.0, 256.0, 1.0], [1.0; 4], 0, 256, 1, false);
    let img = rasterize(&mut d, &viewport(256, 1, 1), &shading(vec![], true));
    for k in 0..256u32 {
        assert_eq!(px(&img, k, 0), [k as u8, 255 - k as u8, 0], "value {k}");
    }
    // Linear shading really happens: half of sRGB 255 averaged with 0 is linear ½ → sRGB
    // 188, not 128 (a 2-sample pixel half covered by a white unlit quad over black).
    let white = Material::flat(Vec3::ONE, 0.0, 1.0, true);
    let mut d = DrawList {
        materials: vec![white],
        ..Default::default()
    };
    quad(&mut d, [0.0, 0.0, 1.5, 1.0], [1.0; 4], 0, 2, 1, false);
    let mut sh = shading(vec![], true);
    sh.background = Vec3::ZERO;
    let img = rasterize(&mut d, &viewport(2, 1, 2), &sh);
    // Samples at x = 1 + ¼ and 1 + ¾ (the 2× pattern): one inside.
    assert_eq!(px(&img, 1, 0), [188; 3]);
    assert!((srgb_to_linear(188.0 / 255.0) - 0.5).abs() < 0.01);
}

#[test]
fn runs_of_textured_pixels_equal_the_per_pixel_surface_bit_for_bit() {
    // The resolve stage shades runs of fully covered pixels through `Corners::lanes`;
    // with a trilinear base texture, an emissive texture and vertex colours on a quad in
    // perspective, every lane must be the `Setup::surface` of its pixel centre, exactly.
    let trilinear = Sampler {
        mag: Filter::Linear,
        min: Filter::Linear,
        mip: Some(Filter::Linear),
        ..NEAREST
    };
    let mut m = textured(0, trilinear);
    m.vertex_color = true;
    m.emissive_texture = m.base_texture;
    let mut d = DrawList {
        textures: Arc::new(vec![checker(16, 2)]),
        materials: vec![m],
        ..Default::default()
    };
    quad(
        &mut d,
        [3.0, 2.0, 60.0, 41.0],
        [1.0, 3.0, 7.0, 2.0],
        0,
        64,
        48,
        false,
    );
    for (k, v) in d.vertices.iter_mut().enumerate() {
        v.color = Vec4::new(0.2 + 0.2 * k as f32, 0.9, 0.5 / (k + 1) as f32, 1.0);
    }
    let vp = viewport(64, 48, 1);
    let p = super::bin::prepare(&mut d, &vp);
    assert_eq!(p.setups.len(), 2);
    for (id, s) in p.setups.iter().enumerate() {
        let mut corners = super::interpolate::Corners::new();
        corners.load(id as u32, s, &d);
        for py in (4..40).step_by(5) {
            for px0 in (5..50).step_by(7) {
                let run = super::interpolate::RUN;
                // Both slots, in turn (they share the loaded triangle).
                let got = *corners.lanes(Portable, (px0 + py) as usize % 2, s, px0, py, run, &d);
                for j in 0..run {
                    let x = (px0 + j as i32) as f32 + 0.5;
                    let want = s.surface(x, py as f32 + 0.5, &d);
                    let lane = Surface {
                        position: Vec3::from(std::array::from_fn(|c| got.p[c][j])),
                        normal: Vec3::from(std::array::from_fn(|c| got.nrm[c][j])),
                        albedo: Vec3::from(std::array::from_fn(|c| got.albedo[c][j])),
                        alpha: want.alpha,
                        emit: Vec3::from(std::array::from_fn(|c| got.emit[c][j])),
                        kd: got.kd[j],
                        ks: got.ks[j],
                        km: got.km[j],
                        shininess: got.shininess[j],
                        spec_cosine: got.spec_cosine[j] != 0.0,
                        unlit: got.unlit[j] != 0.0,
                    };
                    // Bit for bit, not within a tolerance.
                    let bits = |s: &Surface| {
                        [s.position, s.normal, s.albedo, s.emit]
                            .map(|v| v.to_array().map(f32::to_bits))
                    };
                    assert_eq!(
                        (bits(&lane), lane),
                        (bits(&want), want),
                        "triangle {id}, pixel ({}, {py})",
                        px0 + j as i32
                    );
                }
            }
        }
    }
}

#[test]
fn queued_edge_surfaces_shade_to_the_bits_of_the_per_point_surface() {
    // Edge pixels' surfaces are queued through `Setup::queue`: a textured material's
    // textures are sampled at the flush, side by side, gathered to the front when the
    // batch mixes materials. Every lane must shade and accumulate to the bits of
    // `Setup::surface` at its point, queued whole.
    let trilinear = Sampler {
        mag: Filter::Linear,
        min: Filter::Linear,
        mip: Some(Filter::Linear),
        ..NEAREST
    };
    let mut a = textured(0, trilinear);
    a.unlit = false;
    a.vertex_color = true;
    a.emissive = Vec3::new(0.3, 0.2, 0.1);
    a.emissive_texture = a.base_texture;
    let mut b = textured(
        1,
        Sampler {
            wrap_s: Wrap::MirroredRepeat,
            wrap_t: Wrap::ClampToEdge,
            ..trilinear
        },
    );
    b.unlit = false;
    b.base_texture.as_mut().unwrap().tex_coord = 1;
    b.base_texture.as_mut().unwrap().transform = UvTransform::new([0.1, 0.2], 0.3, [1.5, 0.7]);
    let flat = Material::flat(Vec3::new(0.2, 0.5, 0.7), 0.3, 16.0, false);
    let mut d = DrawList {
        textures: Arc::new(vec![checker(16, 2), checker(8, 1)]),
        materials: vec![a, b, flat],
        ..Default::default()
    };
    for m in 0..3 {
        let o = f64::from(m) * 3.0;
        quad(
            &mut d,
            [2.0 + o, 1.0 + o, 60.0 - o, 44.0 - o],
            [1.0, 3.0 + o, 7.0, 2.0],
            m,
            64,
            48,
            false,
        );
    }
    for (k, v) in d.vertices.iter_mut().enumerate() {
        v.color = Vec4::new(0.2 + 0.05 * k as f32, 0.9, 0.5 / (k + 1) as f32, 1.0);
    }
    let vp = viewport(64, 48, 4);
    let p = super::bin::prepare(&mut d, &vp);
    assert_eq!(p.setups.len(), 6);
    let sh = shading(
        vec![PunctualLight::directional(
            Vec3::new(-0.3, -0.4, -1.0),
            Vec3::ONE,
        )],
        true,
    );
    let (mut queued, mut whole) = (shade::Batch::new(), shade::Batch::new());
    let mut terms = super::interpolate::TermsCache::new();
    let n = 300;
    let (mut got, mut want) = (vec![[0.0f32; 3]; n], vec![[0.0f32; 3]; n]);
    // A pseudo-random walk over triangles (runs of one, as at an edge, and mixed batches)
    // and points inside the quads.
    let mut x = 0x2545_f491_u32;
    for k in 0..n {
        x ^= x << 13;
        x ^= x >> 17;
        x ^= x << 5;
        let id = (x % 6) as usize;
        let s = &p.setups[id];
        let (px, py) = (
            10.0 + (x >> 8) as f32 % 40.0,
            10.0 + (x >> 16) as f32 % 25.0,
        );
        let (px, py) = (px + 0.375, py + 0.625);
        let w = 0.25 * (1 + k % 4) as f32;
        s.queue(id as u32, px, py, &d, &mut terms, &mut queued, k, w);
        whole.push(&s.surface(px, py, &d), k, w);
        if queued.is_full(<Portable as Isa>::GROUP) {
            queued.flush(Portable, &sh, &mut got, &d);
            whole.flush(Portable, &sh, &mut want, &d);
        }
    }
    queued.flush(Portable, &sh, &mut got, &d);
    whole.flush(Portable, &sh, &mut want, &d);
    let bits = |v: &Vec<[f32; 3]>| v.iter().map(|c| c.map(f32::to_bits)).collect::<Vec<_>>();
    assert_eq!(bits(&got), bits(&want));
    // Not all black: the points were inside the triangles and lit.
    assert!(want.iter().filter(|c| c[0] > 0.05).count() > n / 2);
}
