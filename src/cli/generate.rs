//! `flipbook generate man|bash|zsh|fish`: the man page and shell completions, written from
//! the same clap definitions that parse the arguments, so they list every subcommand and
//! flag the binary has (ripgrep's `--generate`).

use std::io::Write;
use std::process::ExitCode;

use clap::{CommandFactory, ValueEnum};

use super::{Cli, Error};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// What to write to standard output: the man page (roff, for `man -l -`), or the
    /// completion script of a shell.
    #[arg(value_enum)]
    what: What,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum What {
    /// flipbook(1), with a section for every subcommand.
    Man,
    Bash,
    Zsh,
    Fish,
}

pub fn run(args: Args) -> Result<ExitCode, Error> {
    let mut out = std::io::stdout().lock();
    out.write_all(&generate(args.what))?;
    out.flush()?;
    Ok(ExitCode::SUCCESS)
}

/// The bytes of the man page or completion script.
fn generate(what: What) -> Vec<u8> {
    let mut cmd = Cli::command();
    let mut buf = Vec::new();
    let shell = match what {
        What::Man => {
            man_page(&cmd, &mut buf).expect("writing to a Vec cannot fail");
            return buf;
        }
        What::Bash => clap_complete::Shell::Bash,
        What::Zsh => clap_complete::Shell::Zsh,
        What::Fish => clap_complete::Shell::Fish,
    };
    clap_complete::generate(shell, &mut cmd, "flipbook", &mut buf);
    buf
}

/// flipbook(1): the top-level page, then each subcommand's synopsis, options and help as a
/// section of its own (clap_mangen renders one command a page; one page is what `man
/// flipbook` finds).
fn man_page(cmd: &clap::Command, out: &mut Vec<u8>) -> std::io::Result<()> {
    let man = clap_mangen::Man::new(cmd.clone());
    man.render_title(out)?;
    man.render_name_section(out)?;
    man.render_synopsis_section(out)?;
    man.render_description_section(out)?;
    man.render_options_section(out)?;
    man.render_subcommands_section(out)?;
    for sub in cmd.get_subcommands().filter(|s| s.get_name() != "help") {
        let heading = format!("FLIPBOOK {}", sub.get_name().to_uppercase());
        let name = format!("flipbook {}", sub.get_name());
        let sub = sub.clone().bin_name(name);
        let page = clap_mangen::Man::new(sub);
        let mut section = Vec::new();
        page.render_synopsis_section(&mut section)?;
        page.render_description_section(&mut section)?;
        page.render_options_section(&mut section)?;
        // Each part's `.SH` heading becomes a `.SS` under one `.SH` per subcommand.
        let text = String::from_utf8_lossy(&section).replace(".SH ", ".SS ");
        writeln!(out, ".SH \"{heading}\"")?;
        out.write_all(text.as_bytes())?;
    }
    man.render_version_section(out)?;
    Ok(())
}
