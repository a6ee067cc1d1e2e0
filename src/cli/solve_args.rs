//! The arguments of `sbp solve` (with the search options `batch` shares), their checks and
//! their translation into library options; the exit code of a solve.

use std::path::PathBuf;

use anyhow::{Context, bail};
use clap::{Args, ValueEnum};

use super::{EXIT_NOT_SOLVED, EXIT_OK, EXIT_UNSOLVABLE, Format};
use sbp::optimal::{OptimalOptions, PartitionSpec, PdbDir};
use sbp::puzzle::Puzzle;
use sbp::solution::{Planner, Status};
use sbp::solve::SolveOptions;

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
#[command(group(clap::ArgGroup::new("motion").args(["animate", "svg", "gif"]).multiple(true)))]
#[command(group(clap::ArgGroup::new("still").args(["svg", "png"]).multiple(true)))]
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
    #[arg(long, allow_negative_numbers = true, value_parser = super::parse_time_limit)]
    pub time_limit: Option<std::time::Duration>,
    /// Animate the solution full-screen (needs a terminal on standard output; keys: space
    /// pause, ← → step, + − speed, f heat map, q quit). Afterwards the usual result is printed.
    #[arg(long)]
    pub animate: bool,
    /// Moves per second of the animation (0.1 to 1000), of a --cast recording and of an
    /// animated --svg; frames per second of a --gif (0.1 to 50). With --plain: the pace of the frames on a terminal; when standard output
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
    /// Write the first and the last frame of the solution side by side as a PNG (the still
    /// frames of --svg-frames, rendered at 2 pixels per unit with the embedded font); with
    /// --field TILE, that tile's purpose field instead.
    #[arg(long, value_name = "FILE.png")]
    pub png: Option<PathBuf>,
    /// With --svg or --png: draw the purpose field of the tile with this label on the start
    /// board — cells shaded by potential, positive flows as arrows, the tile's cell (at 1) and
    /// goal cell (at 0) marked — and stop (the board is not solved).
    #[arg(long, value_name = "TILE", requires = "still", conflicts_with_all = ["animate", "svg_frames", "gif"])]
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
    pub gifs: super::gif_args::GifArgs,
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

/// True when the output should carry a parallel plan: asked for, or a map instance.
pub fn wants_plan(args: &SolveArgs) -> bool {
    args.plan || args.out_plan.is_some() || args.scen.is_some() || super::maps::is_map(&args.file)
}
