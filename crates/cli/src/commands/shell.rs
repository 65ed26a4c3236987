//! `tetherlyap completions SHELL` and `tetherlyap man`: shell completions and a man page,
//! generated from the same command definitions as `--help`.

use anyhow::Result;
use clap::{Args, CommandFactory};

/// Arguments of `completions`.
#[derive(Debug, Args)]
pub struct CompletionsArgs {
    /// The shell: bash, zsh, fish, elvish or powershell.
    pub shell: clap_complete::Shell,
}

/// Prints the completion script for `a.shell` (e.g. `tetherlyap completions bash >
/// ~/.local/share/bash-completion/completions/tetherlyap`).
pub fn completions<C: CommandFactory>(a: &CompletionsArgs) -> Result<()> {
    let mut cmd = C::command();
    clap_complete::generate(a.shell, &mut cmd, "tetherlyap", &mut std::io::stdout());
    Ok(())
}

/// Prints the man page (roff; `tetherlyap man > tetherlyap.1 && man ./tetherlyap.1`), the
/// subcommands included.
pub fn man<C: CommandFactory>() -> Result<()> {
    let cmd = C::command();
    let mut out = std::io::stdout();
    clap_mangen::Man::new(cmd.clone()).render(&mut out)?;
    for sub in cmd.get_subcommands().filter(|s| s.get_name() != "help") {
        // A page named `tetherlyap-NAME`, as git's are (the name lives as long as the
        // process: one page is printed and the process ends).
        let name: &'static str =
            Box::leak(format!("tetherlyap-{}", sub.get_name()).into_boxed_str());
        let sub = sub.clone().name(name);
        clap_mangen::Man::new(sub).render(&mut out)?;
    }
    Ok(())
}
