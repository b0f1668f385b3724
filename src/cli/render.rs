//! `flipbook render`. OWNER: issue 3.

use std::process::ExitCode;

/// Arguments of `flipbook render`.
#[derive(Debug, clap::Args)]
pub struct Args {}

pub fn run(args: Args) -> Result<ExitCode, super::Error> {
    let _ = args;
    Err("`flipbook render` is not implemented yet".into())
}
