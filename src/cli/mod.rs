//! Command-line definitions and dispatch.

mod graph;
mod route;

use clap::{Parser, Subcommand, ValueEnum};

/// Exit code: success.
pub const EXIT_OK: u8 = 0;
/// Exit code: bad usage or bad input.
pub const EXIT_BAD_INPUT: u8 = 2;

/// Planning with discrete harmonic potential fields.
#[derive(Debug, Parser)]
#[command(name = "sbp", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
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
        Command::Graph(cmd) => graph::run(cmd),
        Command::Route(args) => route::run(args),
    }
}
