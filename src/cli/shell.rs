//! `sbp completions SHELL` and `sbp man`: what a command-line tool installs besides itself.

use std::io::Write;
use std::path::PathBuf;

use anyhow::Context;
use clap::{Args, CommandFactory};
use clap_complete::Shell;

use super::{Cli, EXIT_OK};

/// Arguments of `sbp completions`.
#[derive(Debug, Args)]
pub struct CompletionsArgs {
    /// The shell: bash, zsh, fish, elvish or powershell.
    #[arg(value_enum)]
    shell: Shell,
}

/// Arguments of `sbp man`.
#[derive(Debug, Args)]
pub struct ManArgs {
    /// Write one page per command (`sbp.1`, `sbp-solve.1`, `sbp-graph-field.1`, ...) into this
    /// directory instead of printing `sbp.1`.
    #[arg(long, value_name = "DIR")]
    dir: Option<PathBuf>,
}

/// Prints the completion script for a shell.
pub fn completions(args: &CompletionsArgs) -> anyhow::Result<u8> {
    let mut cmd = Cli::command();
    // Generated into memory first: clap_complete panics on a failed write, and a closed pipe
    // (`sbp completions zsh | head -1`) is a normal end.
    let mut buf = Vec::new();
    clap_complete::generate(args.shell, &mut cmd, "sbp", &mut buf);
    let mut out = std::io::stdout().lock();
    out.write_all(&buf)?;
    out.flush()?;
    Ok(EXIT_OK)
}

/// Prints the top-level manual page, or writes every command's page into a directory.
pub fn man(args: &ManArgs) -> anyhow::Result<u8> {
    let cmd = Cli::command();
    if let Some(dir) = &args.dir {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        clap_mangen::generate_to(cmd, dir)
            .with_context(|| format!("cannot write the pages into {}", dir.display()))?;
    } else {
        let mut buf = Vec::new();
        clap_mangen::Man::new(cmd).render(&mut buf)?;
        let mut out = std::io::stdout().lock();
        out.write_all(&buf)?;
        out.flush()?;
    }
    Ok(EXIT_OK)
}
