//! The sliding-block puzzle as a multi-agent harmonic-field system.
//!
//! - `stepper`: the paper's method as such — per-tile purpose fields, a conflict-resolving
//!   field, a stepper moving by the combined flow. Best effort.
//! - `serial`: the complete field-guided serialization (leader along its purpose field,
//!   blanks along their own fields, frozen tiles, exhaustive search of the remainder), every
//!   field on a small window and recalled when an identical window was solved before
//!   (`fields::window_field`).
//! - Walled boards that are not open rectangles go to [`crate::pebble`] (complete on any
//!   board) unless exhaustive search decides them first.
//! - [`solve`] runs a [`Planner`], strips waste from the moves and replays them on the start
//!   board: a solution is reported solved only when the replay reaches the goal;
//!   [`solve_into`] streams the moves to a [`MoveSink`] instead of keeping them.

pub(crate) mod fields;
mod line;
pub(crate) mod output;
pub(crate) mod serial;
pub(crate) mod stepper;
pub(crate) mod strip;

use std::time::Instant;

use crate::puzzle::geometry::{Rect, open_rectangle};
use crate::puzzle::search::{SearchOutcome, bfs_within};
use crate::puzzle::{
    Board, Move, Puzzle, ReplayError, Solvability, Verdict, VerifyError, solvability_and_search,
};

use fields::FieldCount;
pub use fields::heat_map;
use output::Replayed;
pub use output::{KeptMoves, MoveSink};
pub use serial::SerialError;
use serial::{Serial, normalized_goal};
use stepper::{StepperEnd, StepperOptions};

/// Moves the streaming waste stripper holds back (at most; 16 per cell on small boards): loops
/// up to this long are cut.
pub const STRIP_WINDOW: usize = 1 << 12;

/// Which planner to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Planner {
    /// The default of the command line: the shortest solution the time budget allows — the
    /// hybrid planner, the improver, and optimal or bounded search where it fits
    /// ([`crate::auto`]).
    #[default]
    Auto,
    /// The complete serialization on open rectangles (opened by the field stepper only with
    /// [`SolveOptions::stepper_first`]), exact search on small walled boards, the complete
    /// pebble-motion planner ([`crate::pebble::plan::complete`]) on other walled boards.
    Hybrid,
    /// The field stepper alone (best effort).
    Field,
    /// Shortest solutions: exhaustive bidirectional search on small boards, IDA* with
    /// pattern databases beyond ([`crate::optimal`]).
    Optimal,
    /// Solutions at most `weight` times the optimum: weighted A* with pattern databases.
    Bounded,
}

impl Planner {
    /// The planner's name as used on the command line and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Planner::Auto => "auto",
            Planner::Hybrid => "hybrid",
            Planner::Field => "field",
            Planner::Optimal => "optimal",
            Planner::Bounded => "bounded",
        }
    }
}

/// Which part of a planner made a move.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Phase {
    /// The field stepper (local, by the combined flow).
    Stepper,
    /// Completion by serialization: leaders along their purpose fields, blanks along theirs
    /// (and the direct algorithm on single lines).
    Serial,
    /// Completion by exhaustive search of a small block or board.
    Search,
    /// Pebble planner: blanks carried to where the goal has them (unlabelled motion; which
    /// tile ends where does not matter yet).
    Transport,
    /// Pebble planner: exchanges by conjugation — two tiles swapped or three cycled in a small
    /// window, everything else restored — and cycles turned.
    Exchange,
}

impl Phase {
    /// The phase's name in text output and the animation.
    pub fn describe(self) -> &'static str {
        match self {
            Phase::Stepper => "field stepper",
            Phase::Serial => "serialization",
            Phase::Search => "search",
            Phase::Transport => "transport",
            Phase::Exchange => "exchange",
        }
    }
}

/// Outcome of a solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// The moves were replayed and reach the goal.
    Solved,
    /// The planner gave up (best effort) or its moves did not replay to the goal.
    Failed,
    /// The goal is provably unreachable.
    Unsolvable,
}

/// Options for [`solve`]. The default planner here is [`Planner::Hybrid`] (fast, complete);
/// the command line's default is [`Planner::Auto`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveOptions {
    /// The planner.
    pub planner: Planner,
    /// Weight of the conflict-resolving field (extra cost of an occupied cell).
    pub crf_weight: f64,
    /// Seed of the stepper's tie-breaking.
    pub seed: u64,
    /// Move budget of the field stepper, and the longest solution accepted; `None` for the
    /// default `200 × cells` budget and no cap on the completion.
    pub max_moves: Option<usize>,
    /// Random-walk escapes the field stepper may make from cycles and stalls.
    pub escapes: usize,
    /// Let the hybrid planner open with the field stepper (until its first stall) before the
    /// serialization. Off by default: measured, it lengthens solutions and costs time.
    pub stepper_first: bool,
    /// Stop after this long (status failed, the moves made so far kept); `None`: no limit.
    pub time_limit: Option<std::time::Duration>,
    /// Options of the optimal and bounded planners.
    pub optimal: crate::optimal::OptimalOptions,
}

impl Default for SolveOptions {
    fn default() -> Self {
        SolveOptions {
            planner: Planner::Hybrid,
            crf_weight: 2.0,
            seed: 0,
            max_moves: None,
            escapes: usize::MAX,
            stepper_first: false,
            time_limit: None,
            optimal: crate::optimal::OptimalOptions::default(),
        }
    }
}

/// Figures of a solve.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Stats {
    /// Moves in the solution.
    pub moves: usize,
    /// Of those, made by the field stepper.
    pub stepper_moves: usize,
    /// Of those, made by the completion (serialization and search).
    pub completion_moves: usize,
    /// Of the completion's, made by serialization.
    pub serial_moves: usize,
    /// Of the completion's, made by exhaustive search.
    pub search_moves: usize,
    /// Of the completion's, blanks carried by the pebble planner.
    pub transport_moves: usize,
    /// Of the completion's, exchanges by conjugation of the pebble planner.
    pub exchange_moves: usize,
    /// Moves before waste was stripped.
    pub raw_moves: usize,
    /// Harmonic fields solved.
    pub fields: usize,
    /// Harmonic fields recalled from an identical earlier window (same shape, cells, marks,
    /// source and sink) instead of solved again.
    pub fields_recalled: usize,
    /// Wall-clock time in milliseconds.
    pub time_ms: f64,
    /// A proven lower bound on the number of moves of any solution: Manhattan distance with
    /// linear conflicts, or what the optimal and bounded planners proved (0 when unsolvable).
    pub lower_bound: usize,
    /// True when the solution is proven shortest (its length equals the lower bound).
    pub optimal: bool,
}

/// A solve's result.
#[derive(Debug, Clone)]
pub struct Solution {
    /// Solved, failed or unsolvable.
    pub status: Status,
    /// The planner that ran.
    pub planner: Planner,
    /// The moves (for a failed solve, the moves made before giving up).
    pub moves: Vec<Move>,
    /// Which part made each move.
    pub phases: Vec<Phase>,
    /// The solvability verdict and its reason.
    pub solvability: Solvability,
    /// Why it failed, when it did.
    pub reason: Option<String>,
    /// Figures.
    pub stats: Stats,
    /// What the optimal or bounded search did (those planners only).
    pub search: Option<crate::optimal::SearchReport>,
}

/// The default stepper budget: 200 moves per cell.
pub fn default_budget(puzzle: &Puzzle) -> usize {
    200 * puzzle.rows() * puzzle.cols()
}

/// Solves `puzzle` with the chosen planner, strips waste, and replays the moves on the start
/// board; only a replay that reaches the goal makes the status [`Status::Solved`].
///
/// The hybrid planner handles: open rectangles (walls only outside them) of any size — lines
/// exactly, 2×2 by search, larger ones by serialization (optionally opened by the field
/// stepper, [`SolveOptions::stepper_first`]); walled boards decided by exhaustive search by
/// that search's shortest solution; other walled boards by the complete pebble-motion planner
/// ([`crate::pebble::plan::complete`]). The field stepper alone is [`Planner::Field`].
///
/// # Complexity
/// On an open rectangle, `O(moves)` time and `O(cells + moves)` memory (9 bytes a move).
pub fn solve(puzzle: &Puzzle, options: &SolveOptions) -> Solution {
    // About 2.6 n³ moves on an n×n board: reserve that (capped) to spare reallocations.
    let cells = puzzle.start.cells().len() as f64;
    let expected = (3.0 * cells * cells.sqrt()).min(1e6) as usize;
    let mut kept = KeptMoves {
        moves: Vec::with_capacity(expected),
        phases: Vec::with_capacity(expected),
    };
    let mut sol = solve_into(puzzle, options, &mut kept);
    sol.moves = kept.moves;
    sol.phases = kept.phases;
    sol
}

/// [`solve`], handing the moves to `sink` as they are made (after waste stripping, which holds
/// back the latest [`STRIP_WINDOW`] moves) instead of keeping them: the returned solution has
/// no moves, only their count and the verdict of their replay. On an open rectangle the
/// memory is `O(cells)` whatever the number of moves.
pub fn solve_into(puzzle: &Puzzle, options: &SolveOptions, sink: &mut dyn MoveSink) -> Solution {
    let started = Instant::now();
    let (verdict, searched) = solvability_and_search(puzzle);
    let mut sol = Solution {
        status: Status::Failed,
        planner: options.planner,
        moves: Vec::new(),
        phases: Vec::new(),
        solvability: verdict.clone(),
        reason: None,
        stats: Stats::default(),
        search: None,
    };
    if verdict.verdict == Verdict::Unsolvable {
        sol.status = Status::Unsolvable;
        sol.reason = Some(verdict.reason);
        sol.stats.time_ms = started.elapsed().as_secs_f64() * 1e3;
        return sol;
    }
    if matches!(
        options.planner,
        Planner::Optimal | Planner::Bounded | Planner::Auto
    ) {
        let mut sol = if options.planner == Planner::Auto {
            let silent = crate::optimal::Silent;
            crate::auto::solve_checked(puzzle, options, verdict, searched, started, &silent)
        } else {
            crate::optimal::solve(puzzle, options, verdict, searched, started)
        };
        for (&mv, &phase) in sol.moves.iter().zip(&sol.phases) {
            sink.push(mv, phase);
        }
        sol.moves.clear();
        sol.phases.clear();
        return sol;
    }
    let mut replayed = Replayed::new(&puzzle.start, sink);
    let mut raw = 0usize;
    // Small boards make short solutions: a window of 16 moves per cell is plenty there.
    let window = STRIP_WINDOW.min(16 * puzzle.start.cells().len());
    let mut stripper =
        strip::Stripper::new(&puzzle.start, window, |mv, phase| replayed.push(mv, phase));
    let mut emit = |mv: Move, phase: Phase| {
        raw += 1;
        stripper.push(mv, phase);
    };
    let deadline = options.time_limit.map(|d| started + d);
    let (failure, fields) = plan(puzzle, options, searched, deadline, &mut emit);
    stripper.finish();
    sol.stats.raw_moves = raw;
    sol.stats.fields = fields.solved;
    sol.stats.fields_recalled = fields.recalled;
    finalize(puzzle, options, replayed, failure, &mut sol);
    sol.stats.time_ms = started.elapsed().as_secs_f64() * 1e3;
    sol
}

/// Runs the planner, handing its moves to `emit`; the reason it failed, if it did, and the
/// fields it solved and recalled.
fn plan(
    puzzle: &Puzzle,
    options: &SolveOptions,
    searched: Option<Vec<Move>>,
    deadline: Option<Instant>,
    emit: &mut dyn FnMut(Move, Phase),
) -> (Option<String>, FieldCount) {
    let budget = options.max_moves.unwrap_or_else(|| default_budget(puzzle));
    let stepper_options = |stop_at_first_stall: bool| StepperOptions {
        crf_weight: options.crf_weight,
        max_moves: budget,
        seed: options.seed,
        stop_at_first_stall,
        escapes: if stop_at_first_stall {
            0
        } else {
            options.escapes
        },
        deadline,
    };
    let mut fields = FieldCount::default();
    // The field stepper on its own, from the start; the reason it gave up, if it did.
    let mut field_run = |emit: &mut dyn FnMut(Move, Phase), context: &str| {
        let run = stepper::run(puzzle, &puzzle.start, stepper_options(false));
        fields.solved += run.fields;
        run.moves.iter().for_each(|&m| emit(m, Phase::Stepper));
        (run.end != StepperEnd::Solved).then(|| {
            format!(
                "{context}the field stepper gave up after {} random-walk escapes: {}",
                run.escapes,
                run.end.describe()
            )
        })
    };
    let failure = match (options.planner, open_rectangle(&puzzle.start), searched) {
        (Planner::Field, _, _) => field_run(emit, ""),
        (Planner::Optimal | Planner::Bounded | Planner::Auto, _, _) => {
            unreachable!("solve_into dispatches these to crate::optimal and crate::auto")
        }
        (Planner::Hybrid, Some(rect), _) => {
            let mut board = puzzle.start.clone();
            if options.stepper_first && rect.rows >= 2 && rect.cols >= 2 {
                let run = stepper::run(puzzle, &board, stepper_options(true));
                fields.solved += run.fields;
                run.moves.iter().for_each(|&m| emit(m, Phase::Stepper));
                board = run.board;
            }
            match complete_rectangle_into(puzzle, &board, rect, options.crf_weight, deadline, emit)
            {
                Ok(f) => {
                    fields.solved += f.solved;
                    fields.recalled += f.recalled;
                    None
                }
                Err(e) => Some(format!("completion failed: {e}")),
            }
        }
        (Planner::Hybrid, None, Some(found)) => {
            for m in found {
                emit(m, Phase::Search);
            }
            None
        }
        (Planner::Hybrid, None, None) => {
            match crate::pebble::plan::complete(puzzle, &puzzle.start, options.crf_weight, deadline)
            {
                Ok((done, f)) => {
                    fields.solved += f;
                    for (m, p) in done {
                        emit(m, p);
                    }
                    None
                }
                Err(crate::pebble::work::Stuck::TimeLimit) => {
                    Some("the time limit was reached".to_string())
                }
                Err(e) => Some(format!("the pebble planner got stuck: {e}")),
            }
        }
    };
    (failure, fields)
}

/// Sets the solution's status, reason and move counts from the replay of its moves and the
/// move cap.
fn finalize(
    puzzle: &Puzzle,
    options: &SolveOptions,
    replayed: Replayed<'_>,
    mut failure: Option<String>,
    sol: &mut Solution,
) {
    let moves = replayed.moves;
    if failure.is_none() {
        let check = match replayed.illegal {
            Some((index, error)) => Err(VerifyError::Illegal(ReplayError { index, error })),
            None if replayed.board == puzzle.goal => Ok(()),
            None => Err(VerifyError::NotGoal { moves }),
        };
        match check {
            Ok(()) => sol.status = Status::Solved,
            Err(e) => {
                failure = Some(format!(
                    "internal error: the planner's moves do not replay to the goal: {e}"
                ));
            }
        }
    }
    if let (Some(cap), Status::Solved) = (options.max_moves, sol.status)
        && moves > cap
    {
        sol.status = Status::Failed;
        failure = Some(format!(
            "the solution has {moves} moves, more than --max-moves {cap}"
        ));
    }
    sol.reason = failure;
    let [stepper, serial, search, transport, exchange] = replayed.by_phase;
    sol.stats.moves = moves;
    sol.stats.stepper_moves = stepper;
    sol.stats.serial_moves = serial;
    sol.stats.search_moves = search;
    sol.stats.transport_moves = transport;
    sol.stats.exchange_moves = exchange;
    sol.stats.completion_moves = serial + search + transport + exchange;
    sol.stats.lower_bound = crate::optimal::heuristic::manhattan_conflicts(puzzle);
    sol.stats.optimal = sol.status == Status::Solved && sol.stats.moves == sol.stats.lower_bound;
}

/// Completes an open rectangle from `board` to the puzzle's goal: lines directly, 2×2 by
/// search, everything else by serialization to the normalized goal and back. The moves, each
/// with the part that made it, and the number of fields solved.
///
/// # Errors
/// A [`SerialError`], which only an unsolvable board produces.
pub fn complete_rectangle(
    puzzle: &Puzzle,
    board: &Board,
    rect: Rect,
    crf_weight: f64,
    deadline: Option<Instant>,
) -> Result<(Vec<(Move, Phase)>, usize), serial::SerialError> {
    let mut moves = Vec::new();
    let count = complete_rectangle_into(puzzle, board, rect, crf_weight, deadline, &mut |m, p| {
        moves.push((m, p));
    })?;
    Ok((moves, count.solved))
}

/// [`complete_rectangle`], handing the moves to `emit` as they are made.
///
/// # Errors
/// As [`complete_rectangle`].
pub fn complete_rectangle_into(
    puzzle: &Puzzle,
    board: &Board,
    rect: Rect,
    crf_weight: f64,
    deadline: Option<Instant>,
    emit: &mut dyn FnMut(Move, Phase),
) -> Result<FieldCount, serial::SerialError> {
    let cols = board.cols();
    if rect.rows == 1 || rect.cols == 1 {
        let moves = line::solve_line(board, &puzzle.goal, &rect.cells(cols));
        for m in moves {
            emit(m, Phase::Serial);
        }
        return Ok(FieldCount::default());
    }
    if rect.rows == 2 && rect.cols == 2 {
        let cells = rect.cells(cols);
        let want: Vec<_> = cells.iter().map(|&c| puzzle.goal.cell(c)).collect();
        return match bfs_within(board, &cells, |c| c == want.as_slice(), 100) {
            SearchOutcome::Found(m) => {
                for m in m {
                    emit(m, Phase::Search);
                }
                Ok(FieldCount::default())
            }
            _ => Err(serial::SerialError::BlockUnsolvable),
        };
    }
    let (goal, to_normal) = normalized_goal(&puzzle.goal, rect)?;
    let mut s = Serial::streaming(board.clone(), rect, crf_weight, emit);
    s.deadline = deadline;
    s.solve(&goal, rect)?;
    let count = FieldCount {
        solved: s.fields,
        recalled: s.recalled,
    };
    drop(s);
    to_normal
        .iter()
        .rev()
        .for_each(|&(m, p)| emit(m.inverse(), p));
    Ok(count)
}
