//! Which frames a process renders: farm frame lists (`1-10`, `1-3,5,7-20`, `1-20:2`,
//! `1-20x2`) and shards (`--shard I/N`, `--shard auto` from the CI or farm job's variables).

mod frames;
mod shard;

pub use frames::*;
pub use shard::*;
