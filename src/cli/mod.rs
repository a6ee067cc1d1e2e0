//! Command-line definitions and dispatch.

mod animate;
mod batch;
mod graph;
mod mapf;
mod mapf_batch;
mod maps;
mod moves_file;
mod pictures;
mod puzzle;
mod route;
mod shell;
mod view;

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
    Solve(Box<puzzle::SolveArgs>),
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
    /// Write a self-contained HTML page that plays a puzzle solution or a MAPF plan.
    View(view::ViewArgs),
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
        Command::Solve(args) => puzzle::run_solve(&args),
        Command::Check(args) => puzzle::run_check(&args),
        Command::Gen(args) => puzzle::run_gen(&args),
        Command::Batch(args) => batch::run(*args),
        Command::Graph(cmd) => graph::run(cmd),
        Command::Route(args) => route::run(args),
        Command::Completions(args) => shell::completions(&args),
        Command::Man(args) => shell::man(&args),
        Command::Mapf(args) => mapf::run(&args),
        Command::View(args) => view::run(&args),
    }
}

/// Parses `--time-limit SECONDS` (positive, finite, at most a year).
pub fn parse_time_limit(s: &str) -> Result<std::time::Duration, String> {
    let secs: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a number of seconds"))?;
    if !(secs > 0.0 && secs <= 3.2e7) {
        return Err(format!(
            "--time-limit must be in (0, 3.2e7] seconds, got {s}"
        ));
    }
    Ok(std::time::Duration::from_secs_f64(secs))
}

/// Runs `work` and returns its result, or, when `limit` passes first, reports that `what`
/// reached its time limit and returns [`EXIT_NOT_SOLVED`]. The work runs on its own thread
/// (which the process abandons on exit), so a limit holds even inside a factorization.
pub fn with_time_limit(
    limit: Option<std::time::Duration>,
    what: &str,
    work: impl FnOnce() -> anyhow::Result<u8> + Send + 'static,
) -> anyhow::Result<u8> {
    let Some(limit) = limit else {
        return work();
    };
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::Builder::new()
        .name("sbp-work".into())
        .spawn(move || {
            let _ = tx.send(work());
        })?;
    if let Ok(result) = rx.recv_timeout(limit) {
        result
    } else {
        use std::io::Write;
        let _ = std::io::stdout().flush();
        eprintln!(
            "sbp: {what} stopped at the time limit of {} s without a result",
            limit.as_secs_f64()
        );
        Ok(EXIT_NOT_SOLVED)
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
        f.write_all(bytes)
            .and_then(|()| f.sync_all())
            .with_context(|| format!("cannot write {}", path.display()))?;
        std::fs::rename(&tmp, path).with_context(|| format!("cannot write {}", path.display()))?;
        Ok(())
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
