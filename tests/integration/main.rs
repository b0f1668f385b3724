//! The one integration test binary: CLI tests run the real `flipbook` binary in a fresh
//! temporary directory each; golden tests compare renders and plots with `golden/`.

mod util;

mod diff;
mod encode;
mod farm;
mod farm_examples;
mod gltf;
mod golden;
mod materials;
mod plot;
mod poses;
mod raycast;
mod render;
