//! `sbp pdb build`: builds (and caches) the pattern databases of a puzzle's goal ahead of
//! time, so that the first solve does not pay for them.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, bail};
use clap::{Args, Subcommand};

use super::{EXIT_NOT_SOLVED, EXIT_OK};
use sbp::generate::solved;
use sbp::optimal::{OptimalError, OptimalOptions, PartitionSpec, PdbDir, tables_with};

/// `sbp pdb` subcommands.
#[derive(Debug, Subcommand)]
pub enum PdbCommand {
    /// Build the pattern databases of a board's goal and write them to the cache.
    Build(BuildArgs),
}

/// Arguments of `sbp pdb build`.
#[derive(Debug, Args)]
pub struct BuildArgs {
    /// A puzzle file whose goal (and walls and blanks) the tables are for.
    #[arg(required_unless_present = "size", conflicts_with = "size")]
    pub file: Option<PathBuf>,
    /// Instead of a file: an open `RxC` board with the standard goal.
    #[arg(long, value_parser = super::solve_args::parse_size)]
    pub size: Option<(usize, usize)>,
    /// With --size: the number of blanks (one-blank boards get the stronger one-blank tables).
    #[arg(long, default_value_t = 1, requires = "size")]
    pub blanks: usize,
    /// Pattern sizes in goal order (`7-8`, `6-6-3`) or `auto` (at most 2^23 entries a table,
    /// what the planners use by default).
    #[arg(long, default_value = "auto", value_parser = parse_partition)]
    pub partition: PartitionSpec,
    /// Cache directory (default: `$XDG_CACHE_HOME/sbp`, else `~/.cache/sbp`).
    #[arg(long, value_name = "DIR")]
    pub pdb_dir: Option<PathBuf>,
    /// Give up after this many seconds (nothing half-built is written; exit 1).
    #[arg(long, allow_negative_numbers = true, value_parser = super::parse_time_limit)]
    pub time_limit: Option<std::time::Duration>,
}

fn parse_partition(s: &str) -> Result<PartitionSpec, String> {
    PartitionSpec::parse(s).map_err(|e| e.to_string())
}

/// Runs `sbp pdb`.
pub fn run(cmd: &PdbCommand) -> anyhow::Result<u8> {
    match cmd {
        PdbCommand::Build(args) => build(args),
    }
}

fn build(args: &BuildArgs) -> anyhow::Result<u8> {
    let puzzle = match (&args.file, args.size) {
        (Some(path), _) => super::maps::load(path, None, None, None)?.puzzle,
        (None, Some((rows, cols))) => {
            if args.blanks == 0 || args.blanks >= rows * cols {
                bail!("--blanks must be between 1 and {}", rows * cols - 1);
            }
            solved(rows, cols, args.blanks, &[])
        }
        (None, None) => bail!("give a puzzle file or --size"),
    };
    let open = puzzle.rows() * puzzle.cols() - puzzle.wall_count();
    args.partition
        .partition(&puzzle, open)
        .context("--partition")?;
    let options = OptimalOptions {
        pdb_dir: args
            .pdb_dir
            .as_deref()
            .map_or(PdbDir::UserCache, PdbDir::path),
        partition: args.partition,
        ..OptimalOptions::default()
    };
    if options.pdb_dir.resolve().is_none() {
        bail!("no cache directory: set --pdb-dir, XDG_CACHE_HOME or HOME");
    }
    let deadline = args.time_limit.map(|t| std::time::Instant::now() + t);
    let bar = super::progress::TableBar::new();
    let mut out = std::io::stdout().lock();
    match tables_with(&puzzle, &options, deadline, &bar) {
        Ok(tables) => {
            writeln!(
                out,
                "pattern databases {} for {}×{} with {} blank(s): {:.1} MB in {:.2} s",
                tables.partition.describe(),
                puzzle.rows(),
                puzzle.cols(),
                puzzle.blank_count(),
                tables.bytes() as f64 / 1e6,
                tables.seconds
            )?;
            for r in &tables.reports {
                let file = r
                    .file
                    .as_ref()
                    .map_or_else(|| "(in memory)".to_string(), |f| f.display().to_string());
                writeln!(
                    out,
                    "  {} tiles, {} entries, {}: {file}{}",
                    r.tiles,
                    r.bytes,
                    r.source,
                    r.write_error
                        .as_ref()
                        .map(|e| format!(" ({e})"))
                        .unwrap_or_default()
                )?;
            }
            Ok(EXIT_OK)
        }
        Err(OptimalError::TimeLimit) => {
            writeln!(
                out,
                "not built: the time limit was reached (tables finished before it are cached)"
            )?;
            Ok(EXIT_NOT_SOLVED)
        }
        Err(e) => Err(e.into()),
    }
}
