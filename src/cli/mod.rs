//! Command-line definitions and dispatch.

mod animate;
mod batch;
mod graph;
mod maps;
mod puzzle;
mod route;

use clap::{Parser, Subcommand, ValueEnum};

/// Exit code: success.
pub const EXIT_OK: u8 = 0;
/// Exit code: not solved (a best-effort planner gave up; solvability unknown).
pub const EXIT_NOT_SOLVED: u8 = 1;
/// Exit code: bad usage or bad input.
pub const EXIT_BAD_INPUT: u8 = 2;
/// Exit code: proven unsolvable.
pub const EXIT_UNSOLVABLE: u8 = 3;

/// Planning with discrete harmonic potential fields.
#[derive(Debug, Parser)]
#[command(name = "sbp", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Solve a sliding-block puzzle file.
    Solve(puzzle::SolveArgs),
    /// Report a puzzle's size, blanks, walls and solvability.
    Check(puzzle::CheckArgs),
    /// Write a random puzzle.
    Gen(puzzle::GenArgs),
    /// Batch solvability experiments with success statistics.
    Batch(Box<batch::BatchArgs>),
    /// Fields and planners on weighted graphs.
    #[command(subcommand)]
    Graph(graph::GraphCommand),
    /// Routing on the fly through failing routers (paper §6).
    Route(route::RouteArgs),
}

/// Output format of the single-result commands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum Format {
    /// Human-readable text.
    #[default]
    Text,
    /// One JSON object.
    Json,
}

/// Runs the parsed command and returns its exit code.
pub fn run(cli: Cli) -> anyhow::Result<u8> {
    match cli.command {
        Command::Solve(args) => puzzle::run_solve(args),
        Command::Check(args) => puzzle::run_check(args),
        Command::Gen(args) => puzzle::run_gen(args),
        Command::Batch(args) => batch::run(*args),
        Command::Graph(cmd) => graph::run(cmd),
        Command::Route(args) => route::run(args),
    }
}

/// Writes `bytes` to `path` through a temporary file in the same directory and a rename, so
/// that `path` never holds a half-written result.
pub fn write_atomically(path: &std::path::Path, bytes: &[u8]) -> anyhow::Result<()> {
    use anyhow::Context;
    use std::io::Write;
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    let name = path.file_name().context("output path has no file name")?;
    let tmp = dir.join(format!(
        ".{}.{}.tmp",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| -> anyhow::Result<()> {
        let mut f = std::fs::File::create(&tmp)
            .with_context(|| format!("cannot create {}", tmp.display()))?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path).with_context(|| format!("cannot write {}", path.display()))?;
        Ok(())
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
