//! `flipbook generate`: the man page and the shell completions come from the clap
//! definitions, so they must name every subcommand that `flipbook --help` lists, with its
//! flags.

use crate::util::{assert_status, flipbook, run, stdout, tmp};

/// The subcommands `flipbook --help` lists (its "Commands:" section), without `help`.
fn subcommands(dir: &std::path::Path) -> Vec<String> {
    let o = run(flipbook(dir).arg("--help"));
    assert_status(&o, 0);
    let text = stdout(&o);
    let after = text.split("Commands:").nth(1).expect("a Commands: section");
    after
        .lines()
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        // A name starts at column 2; deeper lines continue the previous one's help.
        .filter(|l| !l.starts_with("   "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|name| *name != "help")
        .map(str::to_string)
        .collect()
}

#[test]
fn the_man_page_has_a_section_for_every_subcommand() {
    let t = tmp();
    let subs = subcommands(t.path());
    assert!(subs.len() >= 9, "{subs:?}");
    for expected in ["render", "plot", "diff", "check", "view", "generate"] {
        assert!(subs.iter().any(|s| s == expected), "{expected} in {subs:?}");
    }
    let o = run(flipbook(t.path()).args(["generate", "man"]));
    assert_status(&o, 0);
    let man = stdout(&o);
    assert!(
        man.starts_with(".ie") || man.contains(".TH flipbook"),
        "roff: {}",
        &man[..200.min(man.len())]
    );
    for s in &subs {
        let heading = format!(".SH \"FLIPBOOK {}\"", s.to_uppercase());
        assert!(man.contains(&heading), "the man page has no {heading}");
    }
    // Each section carries its subcommand's own flags (roff escapes `-` as `\-`).
    let render = man.split(".SH \"FLIPBOOK RENDER\"").nth(1).unwrap();
    let render = render.split(".SH \"FLIPBOOK ").next().unwrap();
    assert!(
        render.contains("\\-\\-shard"),
        "render's section lists --shard"
    );
    assert!(
        !render.contains("\\-\\-max\\-flip\\-mean"),
        "diff's flags stay in diff's section"
    );
}

#[test]
fn completions_name_every_subcommand_and_bash_parses_its_script() {
    let t = tmp();
    let subs = subcommands(t.path());
    for shell in ["bash", "zsh", "fish"] {
        let o = run(flipbook(t.path()).args(["generate", shell]));
        assert_status(&o, 0);
        let script = stdout(&o);
        for s in &subs {
            assert!(script.contains(s.as_str()), "{shell} completion names {s}");
        }
        std::fs::write(t.path().join(format!("flipbook.{shell}")), &script).unwrap();
    }
    // `bash -n` parses without running: a completion script with a syntax error fails here.
    let o = std::process::Command::new("bash")
        .arg("-n")
        .arg(t.path().join("flipbook.bash"))
        .output()
        .expect("run bash");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn generate_refuses_an_unknown_target() {
    let t = tmp();
    let o = run(flipbook(t.path()).args(["generate", "powershell-9"]));
    assert_status(&o, 2);
    assert!(
        crate::util::stderr(&o).contains("man"),
        "the error lists the targets"
    );
}
