//! Short solutions: optimal and bounded-suboptimal search with pattern databases.
//!
//! - [`geometry`]: the open cells of a board as a compact graph.
//! - `pdb`: additive pattern databases, built in parallel: one-blank tables (Korf and
//!   Felner's, for boards with one blank) and free-cell tables (admissible with any number of
//!   blanks), both with any walls; `cache`: their files on disk.
//! - [`heuristic`]: Manhattan distance with linear conflicts, and the pattern-database bound
//!   with its reflection about the diagonal.
//! - `bibfs`: exhaustive bidirectional breadth-first search for small state spaces.
//! - `ida`: IDA*; `wastar`: weighted (and anytime) A*.
//! - [`search`] picks the engine for a puzzle and reports its [`Outcome`]; the dispatcher
//!   ([`crate::solve`](mod@crate::solve)) turns that into a solution, falling back on the complete planner for
//!   the best solution when a limit stops the search.
//!
//! # Example
//!
//! ```
//! use sbp::Puzzle;
//! use sbp::optimal::{Goal, OptimalOptions, search};
//!
//! let p = Puzzle::parse("1 2 3\n4 5 6\n. 7 8\n", "p").unwrap();
//! let out = search(&p, Goal::Optimal, &OptimalOptions::default()).unwrap();
//! let moves = out.moves.unwrap();
//! assert_eq!(moves.len(), 2);
//! assert_eq!(out.lower_bound, 2);
//! p.verify(&moves).unwrap();
//! ```

pub(crate) mod anytime;
pub(crate) mod bibfs;
pub(crate) mod cache;
pub mod geometry;
pub mod heuristic;
pub(crate) mod ida;
pub(crate) mod lean;
pub(crate) mod pdb;
pub(crate) mod position;
pub(crate) mod wastar;

use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::sync::{LazyLock, Mutex};
use std::time::{Duration, Instant};

use crate::puzzle::search::arrangement_count;
use crate::puzzle::{Move, Puzzle};
use crate::solution::failure::MEMORY_LIMIT;
pub use crate::solution::{
    Abstraction, Failure, OptimalError, PartitionError, SearchReport, TableReport,
};

use bibfs::{BfsOutcome, bidirectional_bfs};
use geometry::Geometry;
use heuristic::{Partition, PdbBound, goal_mirror};
use ida::{IdaOutcome, Limits, ida_star};
use position::Position;
use wastar::{WeightedOptions, weighted_astar};

/// Where pattern databases are cached.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PdbDir {
    /// `$XDG_CACHE_HOME/sbp`, else `~/.cache/sbp` (what the command line uses; the library
    /// writes no file unless asked).
    UserCache,
    /// Nowhere: tables are built in memory for this process only (the default).
    #[default]
    Memory,
    /// This directory.
    Path(&'static Path),
}

static INTERNED: LazyLock<Mutex<HashSet<&'static Path>>> = LazyLock::new(Default::default);

impl PdbDir {
    /// A directory (interned, so that options stay `Copy`: each distinct path is stored once
    /// for the life of the process).
    ///
    /// # Panics
    /// When another thread panicked while holding the interning lock.
    pub fn path(dir: &Path) -> PdbDir {
        let mut set = INTERNED.lock().expect("intern lock");
        if let Some(&p) = set.get(dir) {
            return PdbDir::Path(p);
        }
        let leaked: &'static Path = Box::leak(dir.to_path_buf().into_boxed_path());
        set.insert(leaked);
        PdbDir::Path(leaked)
    }

    /// The directory to use, if any.
    pub fn resolve(self) -> Option<PathBuf> {
        match self {
            PdbDir::UserCache => cache::default_dir(),
            PdbDir::Memory => None,
            PdbDir::Path(p) => Some(p.to_path_buf()),
        }
    }
}

/// Most groups in an explicit partition.
pub const MAX_GROUPS: usize = 64;

/// How the tiles are split into patterns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PartitionSpec {
    /// Groups of the largest size whose table has at most `max_entries` placements
    /// ([`Partition::auto_sizes`]).
    Auto {
        /// Placements allowed per table.
        max_entries: u64,
    },
    /// Consecutive groups of these sizes in goal order ([`Partition::by_goal_order`]).
    Sizes {
        /// The sizes (the first `len`).
        sizes: [u8; MAX_GROUPS],
        /// How many sizes.
        len: u8,
    },
}

/// Placements per table of the default partition: 2²³ (6-6-3 on the 15-puzzle, 5-5-5-5-4 on
/// the 24-puzzle, 8 on the 8-puzzle).
pub const DEFAULT_MAX_ENTRIES: u64 = 1 << 23;

impl Default for PartitionSpec {
    fn default() -> Self {
        PartitionSpec::Auto {
            max_entries: DEFAULT_MAX_ENTRIES,
        }
    }
}

impl PartitionSpec {
    /// Parses `auto` or group sizes such as `7-8` or `6-6-3`: exactly that text, decimal sizes
    /// joined by single dashes, nothing around them (no spaces, signs or commas).
    ///
    /// # Errors
    /// A [`PartitionError`] naming what is wrong.
    pub fn parse(text: &str) -> Result<PartitionSpec, PartitionError> {
        if text == "auto" {
            return Ok(PartitionSpec::default());
        }
        if text.is_empty() {
            return Err(PartitionError::Empty);
        }
        let sizes: Vec<usize> = text
            .split('-')
            .map(|s| {
                let digits = !s.is_empty() && s.len() <= 3 && s.bytes().all(|b| b.is_ascii_digit());
                digits
                    .then(|| s.parse::<usize>().ok())
                    .flatten()
                    .filter(|&k| (1..=heuristic::MAX_PATTERN).contains(&k))
                    .ok_or_else(|| PartitionError::Size {
                        part: s.to_string(),
                        max: heuristic::MAX_PATTERN,
                    })
            })
            .collect::<Result<_, _>>()?;
        if sizes.len() > MAX_GROUPS {
            return Err(PartitionError::TooMany {
                count: sizes.len(),
                max: MAX_GROUPS,
            });
        }
        let mut out = [0u8; MAX_GROUPS];
        for (o, &s) in out.iter_mut().zip(&sizes) {
            *o = s as u8;
        }
        Ok(PartitionSpec::Sizes {
            sizes: out,
            len: sizes.len() as u8,
        })
    }

    /// The partition of `puzzle`'s tiles.
    ///
    /// # Errors
    /// Sizes that do not add up to the tile count.
    pub fn partition(&self, puzzle: &Puzzle, cells: usize) -> Result<Partition, OptimalError> {
        let tiles = puzzle.tile_count();
        let sizes = match *self {
            PartitionSpec::Auto { max_entries } => {
                let sizes = Partition::auto_sizes(cells, tiles, max_entries);
                if let Some(p) = Partition::blocks(&puzzle.goal, tiles, &sizes) {
                    return Ok(p);
                }
                sizes
            }
            PartitionSpec::Sizes { sizes, len } => {
                sizes[..len as usize].iter().map(|&s| s as usize).collect()
            }
        };
        Partition::by_goal_order(&puzzle.goal, tiles, &sizes).ok_or_else(|| {
            OptimalError::Partition(PartitionError::Sum {
                sizes: sizes
                    .iter()
                    .map(std::string::ToString::to_string)
                    .collect::<Vec<_>>()
                    .join("-"),
                tiles,
            })
        })
    }
}

/// Options of the optimal and bounded planners.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OptimalOptions {
    /// Bounded planner: the solution is at most `weight` times the optimum (≥ 1).
    pub weight: f64,
    /// Bounded planner: keep improving the solution until `time_limit` (or a proof of
    /// optimality).
    pub anytime: bool,
    /// Give up after this long (then the complete planner supplies the best solution).
    pub time_limit: Option<Duration>,
    /// Give up after this many search nodes.
    pub max_nodes: Option<u64>,
    /// Where pattern databases are cached.
    pub pdb_dir: PdbDir,
    /// How tiles are split into patterns.
    pub partition: PartitionSpec,
    /// Boards with at most this many arrangements are searched exhaustively (bidirectional
    /// breadth-first search) instead of by IDA*; 0 turns that off.
    pub exhaustive_limit: u64,
}

impl Default for OptimalOptions {
    fn default() -> Self {
        OptimalOptions {
            weight: 2.0,
            anytime: false,
            time_limit: None,
            max_nodes: None,
            pdb_dir: PdbDir::Memory,
            partition: PartitionSpec::default(),
            exhaustive_limit: 4_000_000,
        }
    }
}

/// The pattern databases of a puzzle's goal, ready for search.
#[derive(Debug, Clone)]
pub struct Tables {
    /// The bound.
    pub bound: PdbBound,
    /// The partition.
    pub partition: Partition,
    /// What loading each table did.
    pub reports: Vec<TableReport>,
    /// Seconds spent loading or building.
    pub seconds: f64,
}

impl Tables {
    /// Total table bytes.
    pub fn bytes(&self) -> u64 {
        self.reports.iter().map(|r| r.bytes).sum()
    }
}

/// Receives the progress of pattern-database builds; the library prints nothing itself, the
/// caller (the command line) draws what it likes.
pub trait BuildProgress: Sync {
    /// The build of table `index` (from 0) of `count` starts: `tiles` tiles, `entries`
    /// placements to settle.
    fn start(&self, index: usize, count: usize, tiles: usize, entries: u64) {
        let _ = (index, count, tiles, entries);
    }
    /// `settled` more placements have their value.
    fn advance(&self, settled: u64) {
        let _ = settled;
    }
    /// The build that started last ended (finished or cut short).
    fn finish(&self) {}
}

/// A [`BuildProgress`] that ignores everything.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl BuildProgress for Silent {}

/// The goal cells (open-cell indices) of each pattern of `partition`.
fn pattern_goals(puzzle: &Puzzle, geometry: &Geometry, partition: &Partition) -> Vec<Vec<u8>> {
    partition
        .0
        .iter()
        .map(|group| {
            group
                .iter()
                .map(|&t| {
                    let c = puzzle.goal.position(t).expect("goal tile");
                    geometry.open_index(c).expect("open") as u8
                })
                .collect()
        })
        .collect()
}

/// What the tables of a puzzle under `options` would be: the partition, the placements of
/// each table, and which of them are already loaded or on disk.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TablePlan {
    /// The partition, `6-6-3`.
    pub partition: String,
    /// Placements of each table.
    pub entries: Vec<u64>,
    /// Whether each table is loaded in this process or has a cache file.
    pub cached: Vec<bool>,
}

impl TablePlan {
    /// Placements still to build (those of the tables not cached).
    pub fn to_build(&self) -> u64 {
        self.entries
            .iter()
            .zip(&self.cached)
            .filter(|(_, c)| !**c)
            .map(|(e, _)| *e)
            .sum()
    }
}

/// The tables [`tables`] would load or build for `puzzle`, without building anything.
/// `O(tiles + tables)` plus a file-existence check per table.
///
/// # Errors
/// As [`tables`], except the memory limit.
pub fn table_plan(puzzle: &Puzzle, options: &OptimalOptions) -> Result<TablePlan, OptimalError> {
    let geometry = geometry_of(puzzle)?;
    let partition = options.partition.partition(puzzle, geometry.len())?;
    let dir = options.pdb_dir.resolve();
    let blanks = puzzle.start.blanks().len();
    let goals = pattern_goals(puzzle, &geometry, &partition);
    Ok(TablePlan {
        partition: partition.describe(),
        entries: goals
            .iter()
            .map(|g| pdb::placements(geometry.len(), g.len()).unwrap_or(u64::MAX))
            .collect(),
        cached: goals
            .iter()
            .map(|g| {
                let abstraction = Abstraction::choose(geometry.len(), g.len(), blanks);
                cache::available(dir.as_deref(), &geometry, g, abstraction)
            })
            .collect(),
    })
}

/// Loads (or builds and caches) the pattern databases for `puzzle`'s goal and walls: each
/// pattern's table in the strongest abstraction admissible for the puzzle's blanks
/// (`pdb::Abstraction::choose`), silently (see [`tables_with`] for progress); builds until
/// [`OptimalOptions::time_limit`] from
/// now.
///
/// # Errors
/// As [`tables_with`].
pub fn tables(puzzle: &Puzzle, options: &OptimalOptions) -> Result<Tables, OptimalError> {
    let deadline = options.time_limit.map(|t| Instant::now() + t);
    tables_until(puzzle, options, deadline)
}

/// [`tables`] with the deadline given.
fn tables_until(
    puzzle: &Puzzle,
    options: &OptimalOptions,
    deadline: Option<Instant>,
) -> Result<Tables, OptimalError> {
    tables_with(puzzle, options, deadline, &Silent)
}

/// Loads (or builds and caches) the pattern databases for `puzzle`'s goal and walls, each in
/// the strongest abstraction admissible for the puzzle's blanks (`pdb::Abstraction::choose`),
/// telling `progress` how builds advance. A build still running at `deadline` is abandoned
/// (and not cached).
///
/// # Complexity
/// Loading: `O(entries)`. Building: as the builds (`O(P · k · (k + 4))` per table of `P`
/// placements of `k` tiles), in parallel.
///
/// # Errors
/// Boards too large, partitions that do not fit, tables over the memory limit, the deadline.
///
/// # Panics
/// When a tile of the start board is missing from the goal board (a `Puzzle` never has that).
pub fn tables_with(
    puzzle: &Puzzle,
    options: &OptimalOptions,
    deadline: Option<Instant>,
    progress: &dyn BuildProgress,
) -> Result<Tables, OptimalError> {
    let started = Instant::now();
    let geometry = geometry_of(puzzle)?;
    let partition = options.partition.partition(puzzle, geometry.len())?;
    let bytes: u64 = partition
        .0
        .iter()
        .map(|g| pdb::placements(geometry.len(), g.len()).unwrap_or(u64::MAX))
        .fold(0u64, u64::saturating_add);
    if bytes > MEMORY_LIMIT * 3 / 4 {
        return Err(OptimalError::Memory { bytes });
    }
    let dir = options.pdb_dir.resolve();
    let count = partition.0.len();
    let blanks = puzzle.start.blanks().len();
    let mut dbs = Vec::with_capacity(count);
    let mut reports = Vec::with_capacity(count);
    for (p, goal) in pattern_goals(puzzle, &geometry, &partition)
        .into_iter()
        .enumerate()
    {
        let total = pdb::placements(geometry.len(), goal.len()).unwrap_or(0);
        let begun = std::sync::atomic::AtomicBool::new(false);
        let advance = |k: u64| {
            if !begun.swap(true, std::sync::atomic::Ordering::Relaxed) {
                progress.start(p, count, goal.len(), total);
            }
            progress.advance(k);
        };
        let abstraction = Abstraction::choose(geometry.len(), goal.len(), blanks);
        let loaded = cache::shared(
            dir.as_deref(),
            &geometry,
            &goal,
            abstraction,
            &advance,
            deadline,
        );
        if begun.load(std::sync::atomic::Ordering::Relaxed) {
            progress.finish();
        }
        let (db, report) = loaded.ok_or(OptimalError::TimeLimit)?;
        dbs.push(db);
        reports.push(report);
    }
    let mirror = goal_mirror(&geometry, &puzzle.goal, puzzle.tile_count());
    let bound = PdbBound::new(&partition, dbs, puzzle.tile_count(), mirror);
    Ok(Tables {
        bound,
        partition,
        reports,
        seconds: started.elapsed().as_secs_f64(),
    })
}

fn geometry_of(puzzle: &Puzzle) -> Result<Geometry, OptimalError> {
    let too_large = || OptimalError::TooLarge {
        cells: puzzle.rows() * puzzle.cols() - puzzle.wall_count(),
        tiles: puzzle.tile_count(),
        max_cells: geometry::MAX_OPEN,
        max_tiles: position::MAX_TILES,
    };
    if puzzle.tile_count() > position::MAX_TILES {
        return Err(too_large());
    }
    Geometry::of(&puzzle.start).ok_or_else(too_large)
}

/// Which search to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Goal {
    /// A shortest solution.
    Optimal,
    /// A solution at most `weight` times the optimum.
    Bounded,
}

/// The result of [`search`].
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The solution found, if any.
    pub moves: Option<Vec<Move>>,
    /// A proven lower bound on the optimal length.
    pub lower_bound: usize,
    /// The search finished: an optimal search found the optimum, a bounded one a solution
    /// within its weight (the anytime mode: proved its incumbent optimal); false when a limit
    /// stopped it.
    pub complete: bool,
    /// True when the goal is unreachable (the search exhausted every position).
    pub unreachable: bool,
    /// Why the search stopped early.
    pub stopped: Option<Failure>,
    /// Figures.
    pub report: SearchReport,
}

/// Runs the optimal or bounded search on `puzzle` (assumed not proven unsolvable).
///
/// Optimal: boards with at most `exhaustive_limit` arrangements by bidirectional BFS,
/// others by IDA* on the pattern databases. Bounded: weighted A* on the same bound.
///
/// # Errors
/// As [`tables`].
///
/// # Panics
/// When a tile of the start board is missing from the goal board (a `Puzzle` never has that);
/// the board's size is checked (an error) before positions are packed.
pub fn search(
    puzzle: &Puzzle,
    goal: Goal,
    options: &OptimalOptions,
) -> Result<Outcome, OptimalError> {
    let deadline = options.time_limit.map(|t| Instant::now() + t);
    search_with(puzzle, goal, options, deadline, &Silent)
}

/// [`search`] until `deadline` (tables and search together; [`OptimalOptions::time_limit`]
/// is not read), telling `progress` how table builds advance.
///
/// # Complexity
/// As the engine chosen: bidirectional BFS `O(states)`, IDA* or weighted A* exponential in
/// the solution length (see [`tables_with`] for the tables).
///
/// # Errors
/// As [`tables_with`].
///
/// # Panics
/// As [`search`].
pub fn search_with(
    puzzle: &Puzzle,
    goal: Goal,
    options: &OptimalOptions,
    deadline: Option<Instant>,
    progress: &dyn BuildProgress,
) -> Result<Outcome, OptimalError> {
    let started = Instant::now();
    let geometry = geometry_of(puzzle)?;
    let tiles = puzzle.tile_count();
    let start = Position::of(&geometry, &puzzle.start, tiles).expect("checked sizes");
    let target = Position::of(&geometry, &puzzle.goal, tiles).expect("checked sizes");
    let limits = Limits {
        deadline,
        max_nodes: options.max_nodes,
    };
    let mut report = SearchReport {
        engine: "bidirectional bfs",
        nodes: 0,
        iterations: 0,
        initial_bound: 0,
        weight: (goal == Goal::Bounded).then_some(options.weight),
        partition: None,
        reflected: false,
        pdb_bytes: 0,
        pdb_seconds: 0.0,
        tables: Vec::new(),
        search_seconds: 0.0,
    };
    let arrangements = arrangement_count(geometry.len(), start.blanks.len());
    if goal == Goal::Optimal && arrangements <= options.exhaustive_limit {
        let limit = options
            .max_nodes
            .map_or(usize::MAX, |m| m.min(usize::MAX as u64) as usize);
        let outcome = bidirectional_bfs(&geometry, &start, &target, limit);
        report.search_seconds = started.elapsed().as_secs_f64();
        if let Some(done) = exhaustive_outcome(outcome, &geometry, &start, &report) {
            return Ok(done);
        } // else the node limit or the packing: IDA* below
    }
    let tables = tables_with(puzzle, options, deadline, progress)?;
    report.partition = Some(tables.partition.describe());
    report.reflected = tables.bound.reflected();
    report.pdb_bytes = tables.bytes();
    report.pdb_seconds = tables.seconds;
    report.tables.clone_from(&tables.reports);
    let searching = Instant::now();
    let ends = (&start, &target);
    let mut outcome = match goal {
        Goal::Optimal => ida_outcome(&geometry, &tables, ends, limits, options, report),
        Goal::Bounded => bounded_outcome(&geometry, &tables, ends, limits, options, report),
    };
    outcome.report.search_seconds = searching.elapsed().as_secs_f64();
    Ok(outcome)
}

/// The outcome of the exhaustive bidirectional search, `None` when it gave up (too large).
fn exhaustive_outcome(
    outcome: BfsOutcome,
    geometry: &Geometry,
    start: &Position,
    report: &SearchReport,
) -> Option<Outcome> {
    match outcome {
        BfsOutcome::Found(path) => {
            let moves = start.moves(geometry, &path);
            Some(Outcome {
                lower_bound: moves.len(),
                moves: Some(moves),
                complete: true,
                unreachable: false,
                stopped: None,
                report: report.clone(),
            })
        }
        BfsOutcome::Unreachable => Some(Outcome {
            moves: None,
            lower_bound: 0,
            complete: true,
            unreachable: true,
            stopped: None,
            report: report.clone(),
        }),
        BfsOutcome::TooLarge => None,
    }
}

/// IDA* on the pattern databases from `ends.0` to `ends.1`.
fn ida_outcome(
    geometry: &Geometry,
    tables: &Tables,
    (start, target): (&Position, &Position),
    limits: Limits,
    options: &OptimalOptions,
    mut report: SearchReport,
) -> Outcome {
    report.engine = "ida*";
    let (outcome, stats) = lean::ida_one_blank(geometry, &tables.bound, start, target, limits)
        .unwrap_or_else(|| ida_star(geometry, &tables.bound, start, target, limits));
    report.nodes = stats.nodes;
    report.iterations = stats.iterations;
    report.initial_bound = stats.initial_bound as usize;
    match outcome {
        IdaOutcome::Found(path) => {
            let moves = start.moves(geometry, &path);
            Outcome {
                lower_bound: moves.len(),
                moves: Some(moves),
                complete: true,
                unreachable: false,
                stopped: None,
                report,
            }
        }
        IdaOutcome::Stopped { lower_bound } => Outcome {
            moves: None,
            lower_bound: lower_bound as usize,
            complete: false,
            unreachable: false,
            stopped: Some(limit_reason(options, stats.nodes)),
            report,
        },
        IdaOutcome::Unreachable => Outcome {
            moves: None,
            lower_bound: 0,
            complete: true,
            unreachable: true,
            stopped: None,
            report,
        },
    }
}

/// Weighted (optionally anytime) A* on the pattern databases from `ends.0` to `ends.1`, its
/// stored positions capped by what the memory limit leaves beside the tables.
fn bounded_outcome(
    geometry: &Geometry,
    tables: &Tables,
    (start, target): (&Position, &Position),
    limits: Limits,
    options: &OptimalOptions,
    mut report: SearchReport,
) -> Outcome {
    use heuristic::Bound;
    report.engine = if options.anytime {
        "restarting weighted a*"
    } else {
        "weighted a*"
    };
    let bound = &tables.bound;
    let per_state = geometry.len() as u64 + 64;
    let max_states = ((MEMORY_LIMIT * 3 / 4).saturating_sub(tables.bytes()) / per_state)
        .min(u64::from(u32::MAX) - 1) as usize;
    let out = if options.anytime {
        anytime::restarting(
            geometry,
            bound,
            start,
            target,
            options.weight,
            limits,
            max_states,
        )
    } else {
        weighted_astar(
            geometry,
            bound,
            start,
            target,
            WeightedOptions {
                weight: options.weight,
                anytime: false,
                limits,
                max_states,
                incumbent: None,
            },
        )
    };
    let (_, h0) = bound.init(&start.pos);
    report.nodes = out.expanded;
    report.initial_bound = h0 as usize;
    let memory_out = out.stored >= max_states;
    let stopped = (!out.complete).then(|| {
        if memory_out {
            Failure::SearchMemory {
                positions: max_states as u64,
            }
        } else {
            limit_reason(options, out.expanded)
        }
    });
    Outcome {
        unreachable: out.complete && out.path.is_none(),
        moves: out.path.map(|p| start.moves(geometry, &p)),
        lower_bound: out.lower_bound as usize,
        complete: out.complete || (!options.anytime && out.solutions > 0),
        stopped,
        report,
    }
}

fn limit_reason(options: &OptimalOptions, nodes: u64) -> Failure {
    match (options.time_limit, options.max_nodes) {
        (_, Some(limit)) if nodes >= limit => Failure::NodeLimit { limit },
        (Some(t), _) => Failure::SearchTimeLimit {
            seconds: t.as_secs_f64(),
            nodes,
        },
        _ => Failure::SearchStopped { nodes },
    }
}
