//! FLIP's colour spaces: sRGB → linear RGB → CIE XYZ (D65) → YCxCz (the linear opponent
//! space the contrast-sensitivity filters work in) and → CIELab with the Hunt adjustment,
//! where the HyAB distance is taken.

/// linear RGB → XYZ for sRGB primaries and D65 white, as exact fractions:
/// `X = (10135552 R + 8788810 G + 4435075 B) / 24577794`,
/// `Y = (2613072 R + 8788810 G + 887015 B) / 12288897`,
/// `Z = (1425312 R + 8788810 G + 70074185 B) / 73733382`.
const RGB_TO_XYZ: [[f32; 3]; 3] = [
    [
        10135552.0 / 24577794.0,
        8788810.0 / 24577794.0,
        4435075.0 / 24577794.0,
    ],
    [
        2613072.0 / 12288897.0,
        8788810.0 / 12288897.0,
        887015.0 / 12288897.0,
    ],
    [
        1425312.0 / 73733382.0,
        8788810.0 / 73733382.0,
        70074185.0 / 73733382.0,
    ],
];

/// The inverse of [`RGB_TO_XYZ`] (computed in f64 and rounded).
const XYZ_TO_RGB: [[f32; 3]; 3] = [
    [3.241_003_2, -1.537_398_9, -0.498_615_9],
    [-0.969_224_3, 1.875_93, 0.041_554_24],
    [0.055_639_42, -0.204_011_2, 1.057_148_9],
];

/// The D65 white in XYZ: `RGB_TO_XYZ · (1, 1, 1)`.
const WHITE: [f32; 3] = [0.950_428_55, 1.0, 1.088_900_4];

#[inline(always)]
fn mul(m: &[[f32; 3]; 3], v: [f32; 3]) -> [f32; 3] {
    [
        m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
        m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
        m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2],
    ]
}

/// sRGB decoding of an 8-bit value: `c = v/255`, `c/12.92` for `c ≤ 0.04045`, else
/// `((c + 0.055)/1.055)^2.4`.
#[must_use]
pub fn srgb_to_linear(v: u8) -> f32 {
    let c = f32::from(v) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// The 256 decoded values, so an 8-bit image converts by table lookup.
#[must_use]
pub fn linear_table() -> [f32; 256] {
    std::array::from_fn(|v| srgb_to_linear(v as u8))
}

/// linear RGB → YCxCz: with `(x, y, z) = XYZ / white`,
/// `Y = 116·y − 16`, `Cx = 500·(x − y)`, `Cz = 200·(y − z)`.
#[must_use]
#[inline(always)]
pub fn linear_to_ycxcz(rgb: [f32; 3]) -> [f32; 3] {
    let [x, y, z] = mul(&RGB_TO_XYZ, rgb);
    let (x, y, z) = (x / WHITE[0], y / WHITE[1], z / WHITE[2]);
    [116.0 * y - 16.0, 500.0 * (x - y), 200.0 * (y - z)]
}

/// YCxCz → linear RGB (the inverse of [`linear_to_ycxcz`]).
#[must_use]
#[inline(always)]
pub fn ycxcz_to_linear(c: [f32; 3]) -> [f32; 3] {
    let y = (c[0] + 16.0) / 116.0;
    let x = c[1] / 500.0 + y;
    let z = y - c[2] / 200.0;
    mul(&XYZ_TO_RGB, [x * WHITE[0], y * WHITE[1], z * WHITE[2]])
}

/// linear RGB → CIELab (D65): `f(t) = t^(1/3)` above `(6/29)³`, else `t/(3·(6/29)²) + 4/29`;
/// `L = 116·f(y) − 16`, `a = 500·(f(x) − f(y))`, `b = 200·(f(y) − f(z))`.
#[must_use]
#[inline(always)]
pub fn linear_to_lab(rgb: [f32; 3]) -> [f32; 3] {
    const D: f32 = 6.0 / 29.0;
    let f = |t: f32| {
        if t > D * D * D {
            t.cbrt()
        } else {
            t / (3.0 * D * D) + 4.0 / 29.0
        }
    };
    let [x, y, z] = mul(&RGB_TO_XYZ, rgb);
    let (fx, fy, fz) = (f(x / WHITE[0]), f(y / WHITE[1]), f(z / WHITE[2]));
    [116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)]
}

/// The Hunt adjustment: chroma scaled by lightness, `(L, 0.01·L·a, 0.01·L·b)`.
#[must_use]
#[inline(always)]
pub fn hunt(lab: [f32; 3]) -> [f32; 3] {
    [lab[0], 0.01 * lab[0] * lab[1], 0.01 * lab[0] * lab[2]]
}

/// HyAB distance: `|ΔL| + √(Δa² + Δb²)`.
#[must_use]
#[inline(always)]
pub fn hyab(p: [f32; 3], q: [f32; 3]) -> f32 {
    let (da, db) = (p[1] - q[1], p[2] - q[2]);
    (p[0] - q[0]).abs() + (da * da + db * db).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_matrices_are_inverse_and_white_is_the_row_sums() {
        for k in 0..3 {
            let e: [f32; 3] = std::array::from_fn(|i| f32::from(u8::from(i == k)));
            let back = mul(&XYZ_TO_RGB, mul(&RGB_TO_XYZ, e));
            for i in 0..3 {
                assert!((back[i] - e[i]).abs() < 1e-6, "{k}: {back:?}");
            }
            let sum: f32 = RGB_TO_XYZ[k].iter().sum();
            assert!((sum - WHITE[k]).abs() < 1e-6);
        }
    }

    #[test]
    fn ycxcz_round_trips_and_white_is_100_0_0() {
        let w = linear_to_ycxcz([1.0, 1.0, 1.0]);
        assert!((w[0] - 100.0).abs() < 1e-4 && w[1].abs() < 1e-4 && w[2].abs() < 1e-4);
        let c = [0.2, 0.7, 0.05];
        let back = ycxcz_to_linear(linear_to_ycxcz(c));
        for i in 0..3 {
            assert!((back[i] - c[i]).abs() < 1e-5, "{back:?}");
        }
    }

    #[test]
    fn lab_of_known_colours() {
        // White is L = 100; sRGB mid grey 119/255 is L ≈ 50 (decoded 0.1845, cube root).
        let w = linear_to_lab([1.0; 3]);
        assert!((w[0] - 100.0).abs() < 1e-3 && w[1].abs() < 1e-3);
        let g = srgb_to_linear(119);
        let l = linear_to_lab([g; 3])[0];
        assert!((l - (116.0 * g.cbrt() - 16.0)).abs() < 1e-3 && (l - 50.0).abs() < 0.5);
        // Below the knee the curve is linear: L = 903.3·y.
        let l = linear_to_lab([0.001; 3])[0];
        assert!((l - 0.9033).abs() < 1e-3, "{l}");
        assert_eq!(hyab([50.0, 3.0, 4.0], [40.0, 0.0, 0.0]), 15.0);
    }
}
