//! Scene files: TOML → a validated [`Scene`].
//!
//! OWNER: issue 2 (loader). The model in `model.rs` is what the renderer and the plots read.

mod arcball;
mod keys;
mod load;
#[cfg(test)]
mod load_tests;
mod mesh;
mod model;
mod raw;

#[cfg(test)]
mod fuzz;

pub use arcball::{arcball_drag, arcball_key, arcball_point};
pub use load::LoadError;
pub use model::*;
