//! Benchmark placeholder.

fn main() {
    divan::main();
}
