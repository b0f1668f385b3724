//! The one integration test binary: CLI tests run the real `flipbook` binary in a fresh
//! temporary directory each; golden tests compare renders and plots with `golden/`.

mod gltf_build;
mod util;

mod audit;
mod ci;
mod compressed;
mod diff;
mod docs;
mod encode;
mod farm;
mod farm_examples;
mod flip;
mod generate;
mod gltf;
mod gltf_refusals;
mod golden;
mod lights;
mod materials;
mod mutation;
mod plot;
mod poses;
mod raycast;
mod render;
mod report;
mod review;
mod settings;
mod skin_samples;
mod skins;
mod surfaces;
mod textures;
mod translucent;
mod tube;
mod view;
