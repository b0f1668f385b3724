//! `flipbook poses`. OWNER: issue 2.

use std::process::ExitCode;

/// Arguments of `flipbook poses`.
#[derive(Debug, clap::Args)]
pub struct Args {}

pub fn run(args: Args) -> Result<ExitCode, super::Error> {
    let _ = args;
    Err("`flipbook poses` is not implemented yet".into())
}
