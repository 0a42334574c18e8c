//! Shell completions and the man page, both generated from the clap definition of [`Cli`], so
//! they can never disagree with the parser.

use std::io::Write;

use clap::CommandFactory;

use crate::cli::{Cli, CompletionShell};
use crate::{Error, Result};

/// Completions for `shell`, as the shell's own script.
pub fn completions_text(shell: CompletionShell) -> Vec<u8> {
    let mut cmd = Cli::command();
    let mut out = Vec::new();
    let shell = match shell {
        CompletionShell::Bash => clap_complete::Shell::Bash,
        CompletionShell::Zsh => clap_complete::Shell::Zsh,
        CompletionShell::Fish => clap_complete::Shell::Fish,
    };
    clap_complete::generate(shell, &mut cmd, "capsize", &mut out);
    out
}

/// The man page, capsize(1), in roff: the top-level page with every subcommand's section.
pub fn man_page() -> Result<Vec<u8>> {
    let cmd = Cli::command();
    let mut out = Vec::new();
    let man = clap_mangen::Man::new(cmd.clone());
    man.render(&mut out)
        .map_err(|e| Error::Internal(format!("cannot render the man page: {e}")))?;
    for sub in cmd.get_subcommands().filter(|s| s.get_name() != "help") {
        let page = clap_mangen::Man::new(sub.clone());
        writeln!(out, ".SH \"CAPSIZE {}\"", sub.get_name().to_uppercase())
            .map_err(|e| Error::Internal(format!("cannot render the man page: {e}")))?;
        page.render_synopsis_section(&mut out)
            .and_then(|_| page.render_description_section(&mut out))
            .and_then(|_| page.render_options_section(&mut out))
            .map_err(|e| Error::Internal(format!("cannot render the man page: {e}")))?;
    }
    Ok(out)
}

/// Write `bytes` to stdout.
pub fn print(bytes: &[u8]) -> Result<()> {
    let mut stdout = std::io::stdout().lock();
    stdout
        .write_all(bytes)
        .and_then(|_| stdout.flush())
        .map_err(|e| Error::Internal(format!("cannot write to stdout: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn completions_name_every_subcommand() {
        // Each script must offer the subcommands of the parser (bash lists them in its case
        // arms, zsh and fish in their descriptions).
        for shell in [
            CompletionShell::Bash,
            CompletionShell::Zsh,
            CompletionShell::Fish,
        ] {
            let text = String::from_utf8(completions_text(shell)).expect("utf-8");
            for sub in [
                "assess",
                "criteria",
                "coefficients",
                "basin",
                "sweep",
                "check",
            ] {
                assert!(text.contains(sub), "{shell:?} lacks {sub}");
            }
            assert!(text.contains("roll-amplitude-deg"), "{shell:?}");
        }
    }

    #[test]
    fn man_page_is_roff_with_every_subcommand() {
        let text = String::from_utf8(man_page().expect("man page")).expect("utf-8");
        assert!(
            text.starts_with(".ie") || text.contains(".TH capsize"),
            "{}",
            &text[..80]
        );
        assert!(text.contains(".TH capsize 1"), "title header");
        for sub in [
            "ASSESS",
            "CRITERIA",
            "COEFFICIENTS",
            "BASIN",
            "SWEEP",
            "CHECK",
        ] {
            assert!(text.contains(&format!(".SH \"CAPSIZE {sub}\"")), "{sub}");
        }
        assert!(text.contains("baseline"), "check's options are listed");
    }
}
