//! The sample-count dispatch: the tile loops take the samples a pixel as a const generic
//! `S`, so that the per-sample loops unroll and the tile buffers have a fixed stride; this
//! turns the runtime count (1 to 16) into the matching instance.

/// `dispatch_samples!(n, f, args…)` calls `f::<n>(args…)` for `n` in 1..=15 and
/// `f::<16>(args…)` otherwise (a [`SamplePattern`](super::SamplePattern) never has more).
macro_rules! dispatch_samples {
    ($n:expr, $f:ident, $($arg:expr),*) => {
        match $n {
            1 => $f::<1>($($arg),*),
            2 => $f::<2>($($arg),*),
            3 => $f::<3>($($arg),*),
            4 => $f::<4>($($arg),*),
            5 => $f::<5>($($arg),*),
            6 => $f::<6>($($arg),*),
            7 => $f::<7>($($arg),*),
            8 => $f::<8>($($arg),*),
            9 => $f::<9>($($arg),*),
            10 => $f::<10>($($arg),*),
            11 => $f::<11>($($arg),*),
            12 => $f::<12>($($arg),*),
            13 => $f::<13>($($arg),*),
            14 => $f::<14>($($arg),*),
            15 => $f::<15>($($arg),*),
            _ => $f::<16>($($arg),*),
        }
    };
}

pub(super) use dispatch_samples;
