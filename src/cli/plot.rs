//! `flipbook plot`. OWNER: issue 4.

use std::process::ExitCode;

/// Arguments of `flipbook plot`.
#[derive(Debug, clap::Args)]
pub struct Args {}

pub fn run(args: Args) -> Result<ExitCode, super::Error> {
    let _ = args;
    Err("`flipbook plot` is not implemented yet".into())
}
