//! Command-line definitions and dispatch.

mod animate;
mod batch;
mod common;
mod gif_args;
mod graph;
mod journal;
mod mapf;
mod mapf_batch;
mod maps;
mod moves_file;
pub mod output;
mod pdb;
mod pictures;
mod progress;
mod puzzle;
mod route;
mod shell;
mod solve_args;
mod solve_output;
mod table;
mod view;

use clap::{CommandFactory, Parser, Subcommand};

pub use common::{
    EXIT_BAD_INPUT, EXIT_NOT_SOLVED, EXIT_OK, EXIT_UNSOLVABLE, Format, at_most, parse_time_limit,
    short_number, strip_nulls, with_time_limit, write_atomically,
};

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
    Solve(Box<solve_args::SolveArgs>),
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
    /// Print a shell completion script (bash, zsh, fish, elvish, powershell).
    Completions(shell::CompletionsArgs),
    /// Print the manual page (roff), or write one page per command into a directory.
    Man(shell::ManArgs),
    /// Multi-agent path finding on a MovingAI map (all agents move at once), or check a plan.
    Mapf(Box<mapf::MapfArgs>),
    /// Pattern databases: build them ahead of time (`sbp pdb build FILE`).
    #[command(subcommand)]
    Pdb(pdb::PdbCommand),
    /// Write a self-contained HTML page that plays a puzzle solution or a MAPF plan.
    View(view::ViewArgs),
}

/// Runs the parsed command and returns its exit code.
pub fn run(cli: Cli) -> anyhow::Result<u8> {
    match cli.command {
        Command::Solve(args) => puzzle::run_solve(&args),
        Command::Check(args) => puzzle::run_check(&args),
        Command::Gen(args) => puzzle::run_gen(&args),
        Command::Batch(args) => batch::run(*args),
        Command::Graph(cmd) => graph::run(cmd),
        Command::Route(args) => route::run(args),
        Command::Completions(args) => shell::completions(&args, Cli::command()),
        Command::Man(args) => shell::man(&args, Cli::command()),
        Command::Mapf(args) => mapf::run(&args),
        Command::Pdb(cmd) => pdb::run(&cmd),
        Command::View(args) => view::run(&args),
    }
}
