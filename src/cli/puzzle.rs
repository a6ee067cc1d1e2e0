//! `sbp solve`, `sbp check` and `sbp gen`.

use std::fmt::Write as _;
use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, bail};
use clap::{Args, ValueEnum};
use serde_json::json;

use super::{EXIT_NOT_SOLVED, EXIT_OK, EXIT_UNSOLVABLE, Format};
use sbp::generate::{instance_rng, random_walls, scrambled, solved, uniform};
use sbp::optimal::{OptimalOptions, PartitionSpec, PdbDir};
use sbp::pebble::solvability;
use sbp::puzzle::{MoveList, Puzzle, Verdict};
use sbp::solution::{Planner, Solution, Status};
use sbp::solve::{SolveOptions, solve_into_with, solve_with};
use sbp::text::source_name;

/// Planner choice on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PlannerArg {
    /// The default: the shortest solution the time budget allows (--time-limit, default 5 s):
    /// proven optima on small boards, anytime search on mid-sized ones, the hybrid planner
    /// and the improver on large ones; never longer than `hybrid`.
    Auto,
    /// Complete: field-guided serialization with exhaustive search of small blocks.
    Hybrid,
    /// The field stepper alone (best effort).
    Field,
    /// Shortest solutions (pattern databases and IDA*; exhaustive search on small boards).
    Optimal,
    /// Solutions at most --weight times the optimum (weighted A* on the same bounds).
    Bounded,
}

impl From<PlannerArg> for Planner {
    fn from(p: PlannerArg) -> Planner {
        match p {
            PlannerArg::Auto => Planner::Auto,
            PlannerArg::Hybrid => Planner::Hybrid,
            PlannerArg::Field => Planner::Field,
            PlannerArg::Optimal => Planner::Optimal,
            PlannerArg::Bounded => Planner::Bounded,
        }
    }
}

/// Options of the optimal and bounded planners, shared by `sbp solve` and `sbp batch`.
#[derive(Debug, Args, Clone)]
pub struct SearchArgs {
    /// Bounded planner: every solution is at most W times the optimum (1 <= W <= 1e6).
    #[arg(long, default_value_t = 2.0)]
    pub weight: f64,
    /// Bounded planner: keep improving the solution until --time-limit (or until it is proven
    /// optimal).
    #[arg(long)]
    pub anytime: bool,
    /// Optimal/bounded: give up after this many search nodes.
    #[arg(long, value_name = "N")]
    pub max_nodes: Option<u64>,
    /// Directory of the pattern database cache (default: `$XDG_CACHE_HOME/sbp`, else
    /// `~/.cache/sbp`).
    #[arg(long, value_name = "DIR")]
    pub pdb_dir: Option<PathBuf>,
    /// Pattern sizes in goal order, e.g. `7-8` or `6-6-3` for the 15-puzzle; `auto` picks
    /// patterns whose tables have at most 2^23 entries each.
    #[arg(long, default_value = "auto", value_parser = parse_partition)]
    pub partition: PartitionSpec,
}

fn parse_partition(s: &str) -> Result<PartitionSpec, String> {
    PartitionSpec::parse(s).map_err(|e| e.to_string())
}

impl SearchArgs {
    /// The library options these arguments ask for, with the command's `--time-limit`.
    pub fn options(
        &self,
        time_limit: Option<std::time::Duration>,
    ) -> anyhow::Result<OptimalOptions> {
        if !(self.weight.is_finite() && (1.0..=1e6).contains(&self.weight)) {
            bail!(
                "--weight must be a number between 1 and 1e6, got {}",
                super::short_number(self.weight)
            );
        }
        if let Some(dir) = &self.pdb_dir
            && dir.exists()
            && !dir.is_dir()
        {
            bail!(
                "--pdb-dir {}: not a directory (it is a file); give a directory for the pattern database cache, or a path that does not exist yet",
                dir.display()
            );
        }
        if self.anytime && time_limit.is_none() && self.max_nodes.is_none() {
            bail!("--anytime needs --time-limit or --max-nodes to know when to stop");
        }
        Ok(OptimalOptions {
            weight: self.weight,
            anytime: self.anytime,
            time_limit,
            max_nodes: self.max_nodes,
            pdb_dir: self
                .pdb_dir
                .as_deref()
                .map_or(PdbDir::UserCache, PdbDir::path),
            partition: self.partition,
            ..OptimalOptions::default()
        })
    }
}

/// Arguments of `sbp solve`.
#[derive(Debug, Args)]
#[expect(
    clippy::struct_excessive_bools,
    reason = "command-line flags: clap maps each switch to a bool"
)]
#[command(group(clap::ArgGroup::new("motion").args(["animate", "svg"]).multiple(true)))]
pub struct SolveArgs {
    /// Puzzle file (start board, optional goal board), or a MovingAI map (`.map`) with
    /// `--scen`.
    pub file: PathBuf,
    /// MovingAI scenario (`.scen`) for a map: its first `--agents` agents are the tiles (labels
    /// = agent indices), their goals the goal, every other passable cell blank.
    #[arg(long)]
    pub scen: Option<PathBuf>,
    /// With --scen: how many agents, the first N of the scenario (default: all).
    #[arg(long, requires = "scen")]
    pub agents: Option<usize>,
    /// The label that stands for the blank in the puzzle file, e.g. `--blank 0` for the
    /// common convention of writing the blank as 0 (the file's own blank is `.`).
    #[arg(long, value_name = "LABEL")]
    pub blank: Option<String>,
    /// Also schedule the solution as a parallel plan, validated (JSON carries it; text gives
    /// its makespan and sum of costs). Always on for maps.
    #[arg(long)]
    pub plan: bool,
    /// Write the parallel plan to FILE in the lacam / mapf-visualizer format (atomically).
    #[arg(long, value_name = "FILE")]
    pub out_plan: Option<PathBuf>,
    /// Planner.
    #[arg(long, value_enum, default_value_t = PlannerArg::Auto)]
    pub planner: PlannerArg,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Seed for the field stepper's tie-breaking.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Field stepper move budget, and the longest solution accepted.
    #[arg(long)]
    pub max_moves: Option<usize>,
    /// Weight of the conflict-resolving field (extra cost of an occupied cell).
    #[arg(long, default_value_t = 2.0)]
    pub crf_weight: f64,
    /// Field stepper: random-walk escapes allowed from cycles and stalls (default: as many as
    /// the move budget allows; 0 = the pure greedy stepper).
    #[arg(long)]
    pub escapes: Option<usize>,
    /// Hybrid only: open with the field stepper (until its first stall) before serializing.
    #[arg(long)]
    pub stepper_first: bool,
    /// Stop after this many seconds with the moves made so far (not solved: exit 1).
    #[arg(long, value_parser = super::parse_time_limit)]
    pub time_limit: Option<std::time::Duration>,
    /// Animate the solution full-screen (needs a terminal on standard output; keys: space
    /// pause, ← → step, + − speed, f heat map, q quit). Afterwards the usual result is printed.
    #[arg(long)]
    pub animate: bool,
    /// Moves per second of the animation (0.1 to 1000), of a --cast recording and of an
    /// animated --svg. With --plain: the pace of the frames on a terminal; when standard output
    /// is not a terminal the frames are written at once.
    #[arg(long, default_value_t = 8.0, requires = "motion")]
    pub fps: f64,
    /// With --animate: write plain-text frames (no escape codes), one per move, instead of a
    /// full-screen animation; works on terminals, pipes and files.
    #[arg(long, requires = "animate")]
    pub plain: bool,
    /// With --animate: record the animation as an asciicast v2 file (what asciinema plays)
    /// instead of playing it; needs no terminal. The usual result is printed afterwards.
    #[arg(
        long,
        value_name = "FILE.cast",
        requires = "animate",
        conflicts_with = "plain"
    )]
    pub cast: Option<PathBuf>,
    /// With --animate: start with the heat map on (the moving tile's purpose field); not with
    /// --plain, whose frames have no colours.
    #[arg(long, requires = "animate", conflicts_with = "plain")]
    pub heat: bool,
    /// Write the solution as an animated SVG (loops in any browser); with --field TILE, that
    /// tile's purpose field on the start board instead.
    #[arg(long, value_name = "FILE.svg")]
    pub svg: Option<PathBuf>,
    /// With --svg: draw the purpose field of the tile with this label on the start board —
    /// cells shaded by potential, positive flows as arrows, the tile's cell (1) and goal cell
    /// (0) marked — and stop (the board is not solved).
    #[arg(long, value_name = "TILE", requires = "svg", conflicts_with_all = ["animate", "svg_frames"])]
    pub field: Option<String>,
    /// Write one still SVG per frame into DIR: frame-0000.svg (the start) to frame-N.svg.
    #[arg(long, value_name = "DIR")]
    pub svg_frames: Option<PathBuf>,
    /// Write the moves to this file as they are made (`7L 12U ...`, 16 a line) instead of
    /// holding them: memory stays linear in the board however long the solution. The file is
    /// written atomically (a temporary file renamed at the end); the printed result then
    /// omits the move list.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["animate", "plan", "out_plan", "svg", "svg_frames"])]
    pub out_moves: Option<PathBuf>,
    /// Write the solution as a self-contained HTML player (see `sbp view`).
    #[arg(long, value_name = "FILE.html")]
    pub view: Option<PathBuf>,
    #[command(flatten)]
    pub search: SearchArgs,
}

/// The solve options the arguments ask for.
pub fn options(args: &SolveArgs) -> anyhow::Result<SolveOptions> {
    if !(args.crf_weight.is_finite() && args.crf_weight >= 0.0) {
        bail!(
            "--crf-weight must be a finite number >= 0, got {}",
            super::short_number(args.crf_weight)
        );
    }
    Ok(SolveOptions::default()
        .planner(args.planner.into())
        .crf_weight(args.crf_weight)
        .seed(args.seed)
        .max_moves(args.max_moves)
        .stepper_first(args.stepper_first)
        .escapes(args.escapes.unwrap_or(usize::MAX))
        .time_limit(args.time_limit)
        .optimal(args.search.options(args.time_limit)?))
}

/// Refuses (bad usage, exit 2) an explicit `--partition` whose sizes do not add up to the
/// puzzle's tiles, for the planners that use pattern tables.
pub fn check_partition(puzzle: &Puzzle, opts: &SolveOptions) -> anyhow::Result<()> {
    let uses_tables = matches!(
        opts.planner,
        Planner::Optimal | Planner::Bounded | Planner::Auto
    );
    if uses_tables && matches!(opts.optimal.partition, PartitionSpec::Sizes { .. }) {
        let open = puzzle.rows() * puzzle.cols() - puzzle.wall_count();
        opts.optimal
            .partition
            .partition(puzzle, open)
            .context("--partition")?;
    }
    Ok(())
}

/// Exit code of a solve.
pub fn exit_code(status: Status) -> u8 {
    match status {
        Status::Solved => EXIT_OK,
        Status::Failed => EXIT_NOT_SOLVED,
        Status::Unsolvable => EXIT_UNSOLVABLE,
    }
}

/// True when the output should carry a parallel plan: asked for, or a map instance.
fn wants_plan(args: &SolveArgs) -> bool {
    args.plan || args.out_plan.is_some() || args.scen.is_some() || super::maps::is_map(&args.file)
}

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
    if args.animate {
        // Bad --fps or no terminal: say so before spending time on the solve.
        super::animate::check(args)?;
    }
    if let Some(path) = &args.out_moves {
        let mut file = super::moves_file::MovesFile::create(path, &puzzle.labels)?;
        let sol = solve_into_with(&puzzle, &opts, &mut file, &super::progress::TableBar::new());
        file.commit()?;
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

/// Prints a solve's result in the format `args` asks for.
pub fn write_result(
    out: &mut impl Write,
    args: &SolveArgs,
    puzzle: &Puzzle,
    sol: &Solution,
) -> anyhow::Result<()> {
    let scheduled = match sol.status {
        // Streamed moves (`--out-moves`) are not held, so there is nothing to schedule.
        Status::Solved if wants_plan(args) && args.out_moves.is_none() => {
            Some(super::maps::schedule(puzzle, sol)?)
        }
        _ => None,
    };
    match args.format {
        Format::Json => {
            let doc = SolutionDoc::new(puzzle, sol, scheduled.as_ref(), args);
            // Streamed: the moves (and plan steps) go straight to the writer, one at a time.
            let mut w = std::io::BufWriter::with_capacity(1 << 16, &mut *out);
            serde_json::to_writer(&mut w, &doc)?;
            w.write_all(b"\n")?;
            w.flush()?;
        }
        Format::Text => {
            write_text(out, args, puzzle, sol)?;
            if let Some(s) = &scheduled {
                writeln!(
                    out,
                    "plan: makespan {}, sum of costs {} (lower bounds {} and {}), {} agents, validated",
                    s.costs.makespan,
                    s.costs.soc,
                    s.makespan_lb,
                    s.soc_lb,
                    s.starts.len()
                )?;
            }
        }
    }
    out.flush()?;
    Ok(())
}

/// The solution as the JSON object of the README's "JSON" section, serialized straight to the
/// writer: the moves as a compact array of `{"tile", "dir"}` objects produced one at a time.
/// Absent values (no reason, no ratio, no search report, no plan) are left out, not `null`.
#[derive(serde::Serialize)]
struct SolutionDoc<'a> {
    status: Status,
    planner: &'static str,
    rows: usize,
    cols: usize,
    blanks: usize,
    walls: usize,
    moves: MovesJson<'a>,
    stats: &'a sbp::solution::Stats,
    solvability: SolvabilityJson<'a>,
    #[serde(skip_serializing_if = "Option::is_none")]
    reason: Option<String>,
    lower_bound: usize,
    optimal: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    moves_over_lower_bound: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    search: Option<serde_json::Value>,
    #[serde(skip_serializing_if = "Option::is_none")]
    plan: Option<super::maps::PlanJson<'a>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    moves_file: Option<String>,
}

/// `{"verdict": ..., "reason": ...}`.
#[derive(serde::Serialize)]
struct SolvabilityJson<'a> {
    verdict: Verdict,
    reason: &'a str,
}

/// The moves as `[{"tile": LABEL, "dir": D}, ...]`, serialized one move at a time.
struct MovesJson<'a> {
    moves: &'a [sbp::puzzle::Move],
    labels: &'a [String],
}

impl serde::Serialize for MovesJson<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        #[derive(serde::Serialize)]
        struct One<'a> {
            tile: &'a str,
            dir: sbp::puzzle::Dir,
        }
        s.collect_seq(self.moves.iter().map(|m| One {
            tile: &self.labels[m.tile as usize],
            dir: m.dir,
        }))
    }
}

impl<'a> SolutionDoc<'a> {
    fn new(
        puzzle: &'a Puzzle,
        sol: &'a Solution,
        scheduled: Option<&'a super::maps::Scheduled>,
        args: &SolveArgs,
    ) -> SolutionDoc<'a> {
        SolutionDoc {
            status: sol.status,
            planner: sol.planner.name(),
            rows: puzzle.rows(),
            cols: puzzle.cols(),
            blanks: puzzle.blank_count(),
            walls: puzzle.wall_count(),
            moves: MovesJson {
                moves: &sol.moves,
                labels: &puzzle.labels,
            },
            stats: &sol.stats,
            solvability: SolvabilityJson {
                verdict: sol.solvability.verdict,
                reason: &sol.solvability.reason,
            },
            reason: sol.reason(),
            lower_bound: sol.stats.lower_bound,
            optimal: sol.stats.optimal,
            moves_over_lower_bound: ratio(sol),
            // Small (not per move): a value, its absent members left out.
            search: sol.search.as_ref().and_then(|r| {
                let mut v = serde_json::to_value(r).ok()?;
                super::strip_nulls(&mut v);
                Some(v)
            }),
            plan: scheduled.map(|s| super::maps::PlanJson::new(puzzle, s)),
            moves_file: args.out_moves.as_ref().map(|p| p.display().to_string()),
        }
    }
}

/// Solution length over the proven lower bound, for a solution (a failed solve's moves are no
/// solution, so they get no ratio).
fn ratio(sol: &Solution) -> Option<f64> {
    (sol.status == Status::Solved && sol.stats.lower_bound > 0)
        .then(|| sol.stats.moves as f64 / sol.stats.lower_bound as f64)
}

/// The line on the lower bound (and, for the optimal and bounded planners, the search).
fn bound_line(sol: &Solution) -> String {
    let s = &sol.stats;
    let mut line = format!("lower bound: {}", s.lower_bound);
    if s.optimal {
        line.push_str(" (the solution is optimal)");
    } else if let Some(r) = ratio(sol) {
        write!(line, " (moves {r:.3}× the bound)").unwrap();
    }
    if let Some(r) = &sol.search {
        write!(line, "; {}", r.engine).unwrap();
        if let Some(w) = r.weight {
            write!(line, " weight {}", super::short_number(w)).unwrap();
        }
        if r.nodes > 0 {
            write!(line, ", {} nodes", r.nodes).unwrap();
        }
        if let Some(p) = &r.partition {
            write!(
                line,
                ", pattern databases {p}{} ({:.1} MB, {:.2} s to load or build)",
                if r.reflected { " with reflection" } else { "" },
                r.pdb_bytes as f64 / 1e6,
                r.pdb_seconds
            )
            .unwrap();
        }
        write!(line, ", search {:.3} s", r.search_seconds).unwrap();
    }
    line
}

/// Where a solution's moves came from, for the `solved:` line: the field stepper's share and
/// the completion's by phase, or the search that found it.
fn move_breakdown(sol: &Solution) -> Vec<String> {
    let s = &sol.stats;
    if let (Planner::Auto, Some(r)) = (sol.planner, &sol.search) {
        return vec![format!("engine {}", r.engine)];
    }
    if sol.search.is_some() {
        return vec![format!("{} search", sol.planner.name())];
    }
    let mut parts = Vec::new();
    if s.stepper_moves > 0 || s.completion_moves == 0 {
        parts.push(format!("field stepper {}", s.stepper_moves));
    }
    if s.completion_moves > 0 {
        let named = [
            ("serialization", s.serial_moves),
            ("search", s.search_moves),
            ("transport", s.transport_moves),
            ("exchange", s.exchange_moves),
        ];
        let listed: Vec<String> = named
            .iter()
            .filter(|&&(name, n)| {
                n > 0
                    || (name == "serialization"
                        && s.search_moves == 0
                        && s.transport_moves + s.exchange_moves == 0)
            })
            .map(|(name, n)| format!("{name} {n}"))
            .collect();
        parts.push(format!(
            "completion {}: {}",
            s.completion_moves,
            listed.join(", ")
        ));
    }
    parts
}

fn plural(n: usize, word: &str) -> String {
    format!("{n} {word}{}", if n == 1 { "" } else { "s" })
}

fn write_text(
    out: &mut impl Write,
    args: &SolveArgs,
    p: &Puzzle,
    sol: &Solution,
) -> anyhow::Result<()> {
    let file = &args.file;
    writeln!(
        out,
        "{}: {}×{}, {}, {}, planner {}",
        source_name(file),
        p.rows(),
        p.cols(),
        plural(p.blank_count(), "blank"),
        plural(p.wall_count(), "wall"),
        sol.planner.name()
    )?;
    let s = &sol.stats;
    match sol.status {
        Status::Solved => {
            match &args.out_moves {
                Some(path) => writeln!(out, "moves: written to {}", path.display())?,
                None => writeln!(
                    out,
                    "moves: {}",
                    MoveList {
                        moves: &sol.moves,
                        labels: &p.labels
                    }
                )?,
            }
            writeln!(out, "{}", bound_line(sol))?;
            writeln!(
                out,
                "solved: {} ({}) in {:.3} ms",
                plural(s.moves, "move"),
                move_breakdown(sol).join("; "),
                s.time_ms
            )?;
        }
        Status::Failed => {
            let complete = matches!(
                sol.planner,
                Planner::Optimal | Planner::Bounded | Planner::Auto
            ) && !sol.moves.is_empty()
                && p.verify(&sol.moves).is_ok();
            if complete {
                writeln!(
                    out,
                    "best moves: {}",
                    MoveList {
                        moves: &sol.moves,
                        labels: &p.labels
                    }
                )?;
            }
            writeln!(out, "{}", bound_line(sol))?;
            writeln!(
                out,
                "not solved after {} in {:.3} ms: {}",
                plural(s.moves, "move"),
                s.time_ms,
                sol.reason().unwrap_or_else(|| "gave up".into())
            )?;
        }
        Status::Unsolvable => {
            writeln!(out, "unsolvable: {}", sol.solvability.reason)?;
        }
    }
    Ok(())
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

/// Parses `RxC` with R, C >= 1.
pub fn parse_size(s: &str) -> Result<(usize, usize), String> {
    let (r, c) = s
        .split_once(['x', 'X', '×'])
        .ok_or_else(|| format!("`{s}` is not a size like 4x4"))?;
    let r: usize = r
        .trim()
        .parse()
        .map_err(|_| format!("`{r}` is not a row count"))?;
    let c: usize = c
        .trim()
        .parse()
        .map_err(|_| format!("`{c}` is not a column count"))?;
    if r == 0 || c == 0 || r.checked_mul(c).is_none_or(|cells| cells > 1 << 20) {
        return Err(format!("size {r}x{c} is out of range (1..=2^20 cells)"));
    }
    Ok((r, c))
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
