//! `flipbook check`. OWNER: issue 5.

use std::process::ExitCode;

/// Arguments of `flipbook check`.
#[derive(Debug, clap::Args)]
pub struct Args {}

pub fn run(args: Args) -> Result<ExitCode, super::Error> {
    let _ = args;
    Err("`flipbook check` is not implemented yet".into())
}
