//! `sbp solve`, `sbp check` and `sbp gen`: the actions.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, bail};
use clap::Args;
use serde_json::json;

use super::{EXIT_NOT_SOLVED, EXIT_OK, EXIT_UNSOLVABLE, Format};
use sbp::generate::{instance_rng, random_walls, scrambled, solved, uniform};
use sbp::pebble::solvability;
use sbp::puzzle::Verdict;
use sbp::solution::Status;
use sbp::solve::{solve_into_with, solve_with};
use sbp::text::source_name;

use super::solve_args::{SolveArgs, check_partition, exit_code, options, parse_size};
use super::solve_output::{plural, write_result};

pub fn run_solve(args: &SolveArgs) -> anyhow::Result<u8> {
    let loaded = super::maps::load(
        &args.file,
        args.scen.as_deref(),
        args.agents,
        args.blank.as_deref(),
    )?;
    let puzzle = loaded.puzzle;
    let opts = options(args)?;
    check_partition(&puzzle, &opts)?;
    if args.field.is_some() {
        return super::pictures::write_tile_field(&puzzle, args);
    }
    super::pictures::check_solve_pictures(args)?;
    if args.gifs.gif.is_some() {
        // Too large a GIF is refused before the solve, not after it.
        let opts = args.gifs.options(args.fps);
        sbp::draw::movie::layout(puzzle.rows(), puzzle.cols(), &opts).context("--gif")?;
    }
    if args.animate {
        // Bad --fps or no terminal: say so before spending time on the solve.
        super::animate::check(args)?;
    }
    if let Some(path) = &args.out_moves {
        let mut file = super::moves_file::MovesFile::create(path, &puzzle.labels)?;
        let sol = solve_into_with(&puzzle, &opts, &mut file, &super::progress::TableBar::new());
        file.commit()?;
        if args.png.is_some() || args.gifs.gif.is_some() {
            let text = sbp::text::read_text(path)?;
            let moves = sbp::view::moves::read_moves(&text, &source_name(path), &puzzle)?;
            super::pictures::write_solve_raster(&puzzle, &moves, args)?;
        }
        super::view::after_solve(args, &puzzle, &sol, Some(path))?;
        write_result(&mut std::io::stdout().lock(), args, &puzzle, &sol)?;
        return Ok(exit_code(sol.status));
    }
    let sol = solve_with(&puzzle, &opts, &super::progress::TableBar::new());
    super::pictures::write_solve_pictures(&puzzle, &sol, args)?;
    super::view::after_solve(args, &puzzle, &sol, None)?;
    if let Some(path) = &args.out_plan {
        let scheduled = match sol.status {
            Status::Solved => Some(super::maps::schedule(&puzzle, &sol)?),
            _ => None,
        };
        let name = loaded
            .map_file
            .clone()
            .unwrap_or_else(|| source_name(&args.file));
        let text = super::maps::plan_file(&puzzle, &name, &sol, scheduled.as_ref());
        super::write_atomically(path, text.as_bytes())?;
    }
    if args.animate {
        return super::animate::run(&puzzle, &sol, args).map(|()| exit_code(sol.status));
    }
    write_result(&mut std::io::stdout().lock(), args, &puzzle, &sol)?;
    Ok(exit_code(sol.status))
}

/// Arguments of `sbp check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Puzzle file, or a MovingAI map with `--scen`.
    pub file: PathBuf,
    /// MovingAI scenario for a map (see `sbp solve`).
    #[arg(long)]
    pub scen: Option<PathBuf>,
    /// With --scen: the first N agents (default: all).
    #[arg(long, requires = "scen")]
    pub agents: Option<usize>,
    /// The label that stands for the blank in the puzzle file (`--blank 0`).
    #[arg(long, value_name = "LABEL")]
    pub blank: Option<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
}

pub fn run_check(args: &CheckArgs) -> anyhow::Result<u8> {
    let p = super::maps::load(
        &args.file,
        args.scen.as_deref(),
        args.agents,
        args.blank.as_deref(),
    )?
    .puzzle;
    let v = solvability(&p);
    let mut out = std::io::stdout().lock();
    match args.format {
        Format::Json => writeln!(
            out,
            "{}",
            json!({
                "rows": p.rows(), "cols": p.cols(), "tiles": p.tile_count(),
                "blanks": p.blank_count(), "walls": p.wall_count(),
                "verdict": v.verdict, "reason": v.reason,
                "manhattan_lower_bound": p.manhattan_lower_bound(),
            })
        )?,
        Format::Text => {
            writeln!(
                out,
                "{}: {}×{}, {}, {}, {}",
                source_name(&args.file),
                p.rows(),
                p.cols(),
                plural(p.tile_count(), "tile"),
                plural(p.blank_count(), "blank"),
                plural(p.wall_count(), "wall")
            )?;
            let word = match v.verdict {
                Verdict::Solvable => "solvable",
                Verdict::Unsolvable => "unsolvable",
                Verdict::Unknown => "unknown",
            };
            writeln!(out, "{word}: {}", v.reason)?;
        }
    }
    Ok(match v.verdict {
        Verdict::Solvable => EXIT_OK,
        Verdict::Unsolvable => EXIT_UNSOLVABLE,
        Verdict::Unknown => EXIT_NOT_SOLVED,
    })
}

/// Arguments of `sbp gen`.
#[derive(Debug, Args)]
pub struct GenArgs {
    /// Board size, `RxC` (e.g. `4x4`).
    #[arg(long, value_parser = parse_size, required_unless_present = "map", conflicts_with = "map")]
    pub size: Option<(usize, usize)>,
    /// A MovingAI map: draw `--agents` random agents on it (a `.scen` on standard output, or
    /// a puzzle file with `--puzzle`).
    #[arg(long, requires = "agents")]
    pub map: Option<PathBuf>,
    /// With --map: the number of agents.
    #[arg(long, requires = "map")]
    pub agents: Option<usize>,
    /// With --map: write a puzzle file (agents as tiles) instead of a scenario.
    #[arg(long, requires = "map")]
    pub puzzle: bool,
    /// Number of blanks.
    #[arg(long, default_value_t = 1)]
    pub blanks: usize,
    /// Seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// A random walk of this many moves (at most 10^8) from the goal instead of a uniform
    /// draw.
    #[arg(long, value_parser = super::at_most::<100_000_000>)]
    pub scramble: Option<usize>,
    /// Walls: a count of random wall cells (kept connected), a percentage of all cells
    /// (`25%`), or cells `r,c;r,c;...` (0-based).
    #[arg(long)]
    pub walls: Option<String>,
    /// Write here (atomically) instead of standard output.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

pub fn run_gen(args: &GenArgs) -> anyhow::Result<u8> {
    if let (Some(map), Some(agents)) = (&args.map, args.agents) {
        let text = super::maps::gen_on_map(map, agents, args.seed, args.puzzle)?;
        match &args.out {
            Some(path) => super::write_atomically(path, text.as_bytes())?,
            None => std::io::stdout().lock().write_all(text.as_bytes())?,
        }
        return Ok(EXIT_OK);
    }
    let (rows, cols) = args.size.context("--size is required")?;
    let mut rng = instance_rng(args.seed, &[rows as u64, cols as u64, args.blanks as u64]);
    let walls = match &args.walls {
        None => Vec::new(),
        Some(spec)
            if spec.trim().ends_with('%') || spec.trim().chars().all(|c| c.is_ascii_digit()) =>
        {
            // A count, or a percentage of all cells (as `sbp batch --walls` takes it).
            let count = sbp::experiment::boards::Amount::parse(spec)
                .map_err(|e| anyhow::anyhow!("--walls {e}"))?
                .of(rows * cols);
            let walls = random_walls(rows, cols, count, &mut rng);
            if walls.len() < count {
                bail!(
                    "only {} of {count} walls fit without disconnecting the board",
                    walls.len()
                );
            }
            walls
        }
        Some(spec) => parse_wall_cells(spec, rows, cols)?,
    };
    let open = rows * cols - walls.len();
    if args.blanks == 0 || args.blanks > open {
        bail!("--blanks must be between 1 and the {open} open cells");
    }
    let goal = solved(rows, cols, args.blanks, &walls);
    let p = match args.scramble {
        Some(k) => scrambled(&goal, k, &mut rng),
        None => uniform(&goal, &mut rng),
    };
    let mut text = format!(
        "; sbp gen --size {rows}x{cols} --blanks {} --seed {}{}{}\n",
        args.blanks,
        args.seed,
        args.scramble
            .map(|k| format!(" --scramble {k}"))
            .unwrap_or_default(),
        args.walls
            .as_ref()
            .map(|w| format!(" --walls '{w}'"))
            .unwrap_or_default(),
    );
    text.push_str(&p.to_text(false));
    match &args.out {
        Some(path) => super::write_atomically(path, text.as_bytes())
            .with_context(|| format!("cannot write {}", path.display()))?,
        None => std::io::stdout().lock().write_all(text.as_bytes())?,
    }
    Ok(EXIT_OK)
}

fn parse_wall_cells(spec: &str, rows: usize, cols: usize) -> anyhow::Result<Vec<usize>> {
    let mut cells = Vec::new();
    for part in spec.split(';').map(str::trim).filter(|p| !p.is_empty()) {
        let Some((r, c)) = part.split_once(',') else {
            bail!("wall `{part}` is not `row,col`");
        };
        let (r, c): (usize, usize) = (
            r.trim()
                .parse()
                .with_context(|| format!("wall row `{r}`"))?,
            c.trim()
                .parse()
                .with_context(|| format!("wall column `{c}`"))?,
        );
        if r >= rows || c >= cols {
            bail!("wall {r},{c} is outside the {rows}x{cols} board");
        }
        cells.push(r * cols + c);
    }
    cells.sort_unstable();
    cells.dedup();
    Ok(cells)
}
