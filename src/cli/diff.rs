//! `flipbook diff`. OWNER: issue 5.

use std::process::ExitCode;

/// Arguments of `flipbook diff`.
#[derive(Debug, clap::Args)]
pub struct Args {}

pub fn run(args: Args) -> Result<ExitCode, super::Error> {
    let _ = args;
    Err("`flipbook diff` is not implemented yet".into())
}
