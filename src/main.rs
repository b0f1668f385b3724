//! The `flipbook` command: thin glue over the library. Each subcommand parses its arguments
//! (clap derive), validates them into a job before any work starts, runs the library and maps
//! the outcome to an exit status: 0 success, 1 a difference was found, 2 an error.

mod cli;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(code) => code,
        Err(err) => {
            if cli::is_broken_pipe(&*err) {
                return ExitCode::SUCCESS;
            }
            eprintln!("{}", cli::format_error(&*err));
            ExitCode::from(2)
        }
    }
}
