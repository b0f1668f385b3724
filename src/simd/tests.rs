//! Every lane operation of every backend the CPU has against the portable one, bit for bit,
//! on values that tell IEEE operations apart (±0, ±∞, NaN, subnormals, the largest finite),
//! and the portable one against the scalar operation it stands for.

use super::*;

/// Values whose results differ between implementations that are not the same IEEE
/// operation: signed zeros, infinities, NaN, subnormals, the extremes, and ordinary values.
const SPECIAL: [f32; 16] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    f32::INFINITY,
    f32::NEG_INFINITY,
    f32::NAN,
    1.0e-40,
    -1.0e-40,
    f32::MAX,
    f32::MIN_POSITIVE,
    0.5,
    3.0,
    1.0e-30,
    1.0e30,
    0.1,
];

/// Sets of lanes: every pairing of the special values, then pseudo-random ones.
fn inputs() -> (Vec<L>, Vec<L>) {
    let mut a = Vec::new();
    let mut b = Vec::new();
    for (i, &x) in SPECIAL.iter().enumerate() {
        for chunk in SPECIAL.chunks(LANES) {
            a.push([x; LANES]);
            b.push(std::array::from_fn(|j| chunk[j]));
        }
        a.push(std::array::from_fn(|j| SPECIAL[(i + j) % SPECIAL.len()]));
        b.push(std::array::from_fn(|j| {
            SPECIAL[(i + 3 * j + 1) % SPECIAL.len()]
        }));
    }
    let mut state = 0x2545_f491_u32;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        // Exponents around 1, either sign.
        f32::from_bits((state & 0x807f_ffff) | ((120 + (state >> 23) % 16) << 23))
    };
    for _ in 0..64 {
        a.push(std::array::from_fn(|_| next()));
        b.push(std::array::from_fn(|_| next()));
    }
    // A whole number of shading registers of every backend.
    while a.len() % 2 != 0 {
        a.push([1.0; LANES]);
        b.push([2.0; LANES]);
    }
    (a, b)
}

/// The bits of every operation of `V` on `a` and `b`, computed `V::SETS` sets at a time and
/// listed set by set (every operation of set 0, then of set 1, …), so that backends with
/// one and two sets a register list the same values in the same order.
fn ops<V: F32s>(t: V::Token, a: &[L], b: &[L]) -> Vec<u32> {
    let mut per_set = vec![Vec::new(); a.len()];
    for (chunk, (a, b)) in a.chunks(V::SETS).zip(b.chunks(V::SETS)).enumerate() {
        let x = V::gather(t, |k| &a[k]);
        let y = V::gather(t, |k| &b[k]);
        let one = V::splat(t, 1.0);
        let results = [
            x + y,
            x - y,
            x * y,
            x / y,
            x.sqrt(),
            x.max(y),
            x.min(y),
            x.recip_or_zero(),
            V::select(x.gt(y), x, y),
            x.keep(x.ne(y)),
            V::iota(t) * x,
            dot(&[x, y, one], &[y, x, x]),
            normalize([x, y, one])[0],
            normalize([x, y, one])[2],
            pow_by_squaring([x, y], one, 5)[1],
            pow_by_squaring([x], one, 32)[0],
        ];
        for r in results {
            r.scatter(|k, lanes| per_set[chunk * V::SETS + k].extend(lanes.map(f32::to_bits)));
        }
        // The mask reductions span the register: `any` is the OR of its sets' lane tests,
        // and `bits_eq` has set k's lanes at bits 8k…8k+7; listed per set.
        let mut gt_in_set = [false; 2];
        V::select(x.gt(y), one, V::splat(t, 0.0))
            .scatter(|k, lanes| gt_in_set[k] = lanes.contains(&1.0));
        assert_eq!(V::any(x.gt(y)), gt_in_set.iter().any(|&g| g));
        for c in [1.0, -0.0, f32::NAN] {
            let eq = x.bits_eq(c);
            for k in 0..V::SETS {
                per_set[chunk * V::SETS + k].push((eq >> (LANES * k)) & 0xff);
            }
        }
    }
    per_set.concat()
}

/// Runs [`ops`] with an instruction set's eight-lane and shading types, and its run store.
#[derive(Clone)]
struct Ops<'a> {
    a: &'a [L],
    b: &'a [L],
}

impl WithIsa for Ops<'_> {
    type Out = (Vec<u32>, Vec<u32>, Vec<u32>);
    fn run<I: Isa>(self, isa: I) -> Self::Out {
        let mut stored = Vec::new();
        for (i, a) in self.a.iter().enumerate() {
            let c = [*a, self.b[i], self.a[(i + 1) % self.a.len()]];
            let mut px = [[0.0; 3]; LANES];
            I::F8::store_rgb(isa.f8(), &c, &mut px);
            stored.extend(px.iter().flatten().map(|v| v.to_bits()));
        }
        (
            ops::<I::F8>(isa.f8(), self.a, self.b),
            ops::<I::Wide>(isa.wide(), self.a, self.b),
            stored,
        )
    }
}

#[test]
fn every_backend_computes_the_portable_bits() {
    let (a, b) = inputs();
    let runs = each_backend(
        "every_backend_computes_the_portable_bits",
        Ops { a: &a, b: &b },
    );
    let (name0, base) = &runs[0];
    assert_eq!(*name0, "portable");
    // The portable eight and shading lanes are one type.
    assert_eq!(base.0, base.1);
    for (name, out) in &runs[1..] {
        for (what, got, want) in [
            ("eight lanes", &out.0, &base.0),
            ("shading register", &out.1, &base.1),
            ("run store", &out.2, &base.2),
        ] {
            assert_eq!(got.len(), want.len(), "{name} {what}");
            if let Some(i) = (0..got.len()).find(|&i| got[i] != want[i]) {
                panic!(
                    "{name} {what}: value {i} is {:#010x}, portable gives {:#010x}",
                    got[i], want[i]
                );
            }
        }
    }
}

#[test]
fn portable_lanes_are_the_scalar_operations() {
    let (a, b) = inputs();
    let t = Portable;
    for (a, b) in a.iter().zip(&b) {
        let (x, y) = (P8(*a), P8(*b));
        for i in 0..LANES {
            let (p, q) = (a[i], b[i]);
            let same = |got: P8, want: f32, what: &str| {
                let got = got.0[i];
                assert!(
                    got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
                    "{what}({p:e}, {q:e}) = {got:e}, want {want:e}"
                );
            };
            same(x + y, p + q, "add");
            same(x * y, p * q, "mul");
            same(x / y, p / q, "div");
            same(x.sqrt(), p.sqrt(), "sqrt");
            // x86's maxps/minps: the second operand unless the first is strictly greater
            // (smaller), so the second where either is NaN.
            same(x.max(y), if p > q { p } else { q }, "max");
            same(x.min(y), if p < q { p } else { q }, "min");
            let r = 1.0 / p;
            let want = if r > 0.0 && r.is_finite() { r } else { 0.0 };
            same(x.recip_or_zero(), want, "recip_or_zero");
            same(
                P8::select(x.gt(y), x, y),
                if p > q { p } else { q },
                "select(gt)",
            );
            #[allow(clippy::double_comparisons)] // ordered: false for NaN, unlike `p != q`
            let ordered_ne = p < q || p > q;
            same(
                x.keep(x.ne(y)),
                if ordered_ne { p } else { 0.0 },
                "keep(ne)",
            );
        }
        assert_eq!(P8::any(x.gt(y)), a.iter().zip(b).any(|(p, q)| p > q));
        let eq = x.bits_eq(b[0]);
        for (i, p) in a.iter().enumerate() {
            assert_eq!(eq >> i & 1 == 1, p.to_bits() == b[0].to_bits());
        }
        assert_eq!(P8::iota(t).0, std::array::from_fn(|i| i as f32));
    }
}

#[test]
fn powers_by_squaring_are_repeated_products() {
    for x in [0.0_f32, 1.0, 0.9, 1.1, 0.5, 2.0, 0.999] {
        let mut want = 1.0_f32;
        for n in 0..=40 {
            // Closed form where exact: powers of two.
            if x == 2.0 || x == 0.5 {
                assert_eq!(pow(x, n as f32), x.powi(n), "{x}^{n}");
            }
            let got = pow(x, n as f32);
            let rel = ((got - want) / want.max(f32::MIN_POSITIVE)).abs();
            assert!(rel < 1e-5 || got == want, "{x}^{n} = {got}, want {want}");
            want *= x;
        }
    }
    // Fractional exponents go to powf.
    assert_eq!(pow(0.25, 0.5), 0.5);
    assert_eq!(whole_exponent(32.0), Some(32));
    assert_eq!(whole_exponent(32.5), None);
    assert_eq!(whole_exponent(-1.0), None);
    assert_eq!(whole_exponent(2000.0), None);
}

#[test]
fn normalize_gives_unit_vectors_and_zero_for_degenerate_ones() {
    let v = [
        P8([3.0, 0.0, 1e-30, 0.0, 1e20, f32::NAN, 1.0, -2.0]),
        P8([4.0, 0.0, 0.0, 0.0, 1e20, 0.0, 1.0, 0.0]),
        P8([0.0, 0.0, 0.0, -0.0, 0.0, 0.0, 1.0, 0.0]),
    ];
    let n = normalize(v);
    assert_eq!([n[0].0[0], n[1].0[0], n[2].0[0]], [0.6, 0.8, 0.0]);
    // Zero length (+0 and −0), a length that squares to zero or to +∞: all zero.
    for i in [1, 2, 3, 4] {
        assert_eq!([n[0].0[i], n[1].0[i], n[2].0[i]], [0.0; 3], "lane {i}");
    }
    // A NaN component stays NaN (NaN · 0), the others become zero.
    assert!(n[0].0[5].is_nan());
    assert_eq!([n[1].0[5], n[2].0[5]], [0.0; 2]);
    let len = dot(&n, &n).0[6];
    assert!((len - 1.0).abs() < 1e-6);
    assert_eq!([n[0].0[7], n[1].0[7], n[2].0[7]], [-1.0, 0.0, 0.0]);
}
