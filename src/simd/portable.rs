//! The portable backend: eight lanes as `[f32; 8]`, each operation a loop the compiler
//! vectorises for the baseline instruction set, computing what the x86 instruction of the
//! same name computes.

use std::ops::{Add, Div, Mul, Sub};

use super::{F32s, Isa, StoreRun, WithIsa, L, LANES};

/// The portable instruction set: any CPU.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Portable;

impl Isa for Portable {
    type F8 = P8;
    type Wide = P8;
    #[inline(always)]
    fn f8(self) -> Portable {
        self
    }
    #[inline(always)]
    fn wide(self) -> Portable {
        self
    }
    #[inline(never)]
    fn call<K: WithIsa>(self, job: K) -> K::Out {
        job.run(self)
    }
}

/// Eight `f32` lanes in an array.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct P8(pub(crate) L);

/// `f(a[i], b[i])` in every lane.
#[inline(always)]
fn zip(a: L, b: L, f: impl Fn(f32, f32) -> f32) -> P8 {
    P8(std::array::from_fn(|i| f(a[i], b[i])))
}

impl Add for P8 {
    type Output = P8;
    #[inline(always)]
    fn add(self, o: P8) -> P8 {
        zip(self.0, o.0, |a, b| a + b)
    }
}

impl Sub for P8 {
    type Output = P8;
    #[inline(always)]
    fn sub(self, o: P8) -> P8 {
        zip(self.0, o.0, |a, b| a - b)
    }
}

impl Mul for P8 {
    type Output = P8;
    #[inline(always)]
    fn mul(self, o: P8) -> P8 {
        zip(self.0, o.0, |a, b| a * b)
    }
}

impl Div for P8 {
    type Output = P8;
    #[inline(always)]
    fn div(self, o: P8) -> P8 {
        zip(self.0, o.0, |a, b| a / b)
    }
}

impl F32s for P8 {
    type Token = Portable;
    /// All ones (`u32::MAX`) where the test holds, else 0.
    type Mask = [u32; LANES];
    const SETS: usize = 1;

    #[inline(always)]
    fn splat(_: Portable, x: f32) -> P8 {
        P8([x; LANES])
    }
    #[inline(always)]
    fn gather<'a>(_: Portable, set: impl Fn(usize) -> &'a L) -> P8 {
        P8(*set(0))
    }
    #[inline(always)]
    fn iota(_: Portable) -> P8 {
        P8(std::array::from_fn(|i| i as f32))
    }
    #[inline(always)]
    fn scatter(self, mut f: impl FnMut(usize, L)) {
        f(0, self.0);
    }
    #[inline(always)]
    fn sqrt(self) -> P8 {
        P8(self.0.map(f32::sqrt))
    }
    #[inline(always)]
    fn max(self, o: P8) -> P8 {
        zip(self.0, o.0, |a, b| if a > b { a } else { b })
    }
    #[inline(always)]
    fn min(self, o: P8) -> P8 {
        zip(self.0, o.0, |a, b| if a < b { a } else { b })
    }
    #[inline(always)]
    fn recip_or_zero(self) -> P8 {
        P8(self.0.map(|x| {
            let inv = 1.0 / x;
            // An integer compare, which vectorises; the float compares `0 < inv < ∞` are
            // folded by the compiler into a bit classification that does not.
            let keep = u32::from(inv.to_bits().wrapping_sub(1) < 0x7f7f_ffff).wrapping_neg();
            f32::from_bits(inv.to_bits() & keep)
        }))
    }
    #[inline(always)]
    fn gt(self, o: P8) -> [u32; LANES] {
        std::array::from_fn(|i| u32::from(self.0[i] > o.0[i]).wrapping_neg())
    }
    #[inline(always)]
    // `a != b` is true for NaN: the two compares are the point.
    #[allow(clippy::double_comparisons)]
    fn ne(self, o: P8) -> [u32; LANES] {
        // Ordered: `a < b || a > b` (false for NaN), as x86's `NEQ_OQ`.
        std::array::from_fn(|i| {
            let (a, b) = (self.0[i], o.0[i]);
            u32::from(a < b || a > b).wrapping_neg()
        })
    }
    #[inline(always)]
    fn bits_eq(self, x: f32) -> u32 {
        let mut m = 0;
        for i in 0..LANES {
            m |= u32::from(self.0[i].to_bits() == x.to_bits()) << i;
        }
        m
    }
    #[inline(always)]
    fn select(m: [u32; LANES], a: P8, b: P8) -> P8 {
        P8(std::array::from_fn(|i| {
            f32::from_bits((a.0[i].to_bits() & m[i]) | (b.0[i].to_bits() & !m[i]))
        }))
    }
    #[inline(always)]
    fn keep(self, m: [u32; LANES]) -> P8 {
        P8(std::array::from_fn(|i| {
            f32::from_bits(self.0[i].to_bits() & m[i])
        }))
    }
    #[inline(always)]
    fn any(m: [u32; LANES]) -> bool {
        m.iter().fold(0, |a, b| a | b) != 0
    }
}

impl StoreRun for P8 {
    #[inline(always)]
    fn store_rgb(_: Portable, c: &[L; 3], out: &mut [[f32; 3]; LANES]) {
        for (j, o) in out.iter_mut().enumerate() {
            *o = [c[0][j], c[1][j], c[2][j]];
        }
    }
}
