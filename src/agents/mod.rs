//! The sliding-block puzzle as a multi-agent harmonic-field system.
//!
//! - [`stepper`]: the paper's method as such — per-tile purpose fields, a conflict-resolving
//!   field, a stepper moving by the combined flow. Best effort.
//! - [`serial`]: the complete field-guided serialization (leader along its purpose field,
//!   blanks along their own fields, frozen tiles, exhaustive search of the remainder).
//! - [`solve`] runs a [`Planner`], strips waste from the moves and replays them on the start
//!   board: a solution is reported solved only when the replay reaches the goal.

pub mod fields;
mod line;
pub mod serial;
pub mod stepper;
pub mod strip;

use std::time::Instant;

use crate::puzzle::search::{SearchOutcome, bfs_within};
use crate::puzzle::solvability::open_rectangle;
use crate::puzzle::{Board, Move, Puzzle, Solvability, Verdict, solvability_and_search};

use fields::Rect;
use serial::{Serial, normalized_goal};
use stepper::{StepperEnd, StepperOptions};

/// Which planner to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Planner {
    /// Field stepper first, then the complete serialization from wherever it stopped.
    #[default]
    Hybrid,
    /// The field stepper alone (best effort).
    Field,
}

impl Planner {
    /// The planner's name as used on the command line and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Planner::Hybrid => "hybrid",
            Planner::Field => "field",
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

/// Options for [`solve`].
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
    /// Wall-clock time in milliseconds.
    pub time_ms: f64,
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
}

/// The default stepper budget: 200 moves per cell.
pub fn default_budget(puzzle: &Puzzle) -> usize {
    200 * puzzle.rows() * puzzle.cols()
}

/// Solves `puzzle` with the chosen planner, strips waste, and replays the moves on the start
/// board; only a replay that reaches the goal makes the status [`Status::Solved`].
///
/// The hybrid planner handles: open rectangles (walls only outside them) of any size — lines
/// exactly, 2×2 by search, larger ones by the field stepper's opening followed by
/// serialization; walled boards decided by exhaustive search by that search's shortest
/// solution; other walled boards by the field stepper, best effort.
pub fn solve(puzzle: &Puzzle, options: &SolveOptions) -> Solution {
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
    };
    if verdict.verdict == Verdict::Unsolvable {
        sol.status = Status::Unsolvable;
        sol.reason = Some(verdict.reason);
        sol.stats.time_ms = started.elapsed().as_secs_f64() * 1e3;
        return sol;
    }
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
    };
    // The field stepper on its own, from the start; the reason it gave up, if it did.
    let field_run = |moves: &mut Vec<(Move, Phase)>, fields: &mut usize, context: &str| {
        let run = stepper::run(puzzle, &puzzle.start, stepper_options(false));
        *fields += run.fields;
        moves.extend(run.moves.into_iter().map(|m| (m, Phase::Stepper)));
        (run.end != StepperEnd::Solved).then(|| {
            format!(
                "{context}the field stepper gave up after {} random-walk escapes: {}",
                run.escapes,
                run.end.describe()
            )
        })
    };
    let mut moves: Vec<(Move, Phase)> = Vec::new();
    let mut fields = 0;
    let mut failure: Option<String> = None;
    match options.planner {
        Planner::Field => failure = field_run(&mut moves, &mut fields, ""),
        Planner::Hybrid => match open_rectangle(&puzzle.start) {
            Some((r0, c0, rows, cols)) => {
                let rect = Rect { r0, c0, rows, cols };
                let mut board = puzzle.start.clone();
                if options.stepper_first && rows >= 2 && cols >= 2 {
                    let run = stepper::run(puzzle, &board, stepper_options(true));
                    fields += run.fields;
                    moves.extend(run.moves.into_iter().map(|m| (m, Phase::Stepper)));
                    board = run.board;
                }
                match complete_rectangle(puzzle, &board, rect, options.crf_weight) {
                    Ok((done, f)) => {
                        fields += f;
                        moves.extend(done);
                    }
                    Err(e) => failure = Some(format!("completion failed: {e}")),
                }
            }
            None if searched.is_some() => {
                let found = searched.expect("checked");
                moves.extend(found.into_iter().map(|m| (m, Phase::Search)));
            }
            None => {
                match crate::pebble::plan::complete(puzzle, &puzzle.start, options.crf_weight) {
                    Ok((done, f)) => {
                        fields += f;
                        moves.extend(done);
                    }
                    Err(e) => failure = Some(format!("the pebble planner got stuck: {e}")),
                }
            }
        },
    }
    let raw = moves.len();
    let (plain, phases): (Vec<Move>, Vec<Phase>) = moves.into_iter().unzip();
    let (mut kept, mut kept_phases) = strip::strip_waste(&puzzle.start, &plain, &phases);
    if failure.is_none() && puzzle.verify(&kept).is_err() {
        // A hash collision in stripping would show here; the unstripped list is the fallback.
        kept = plain;
        kept_phases = phases;
    }
    sol.stats.raw_moves = raw;
    sol.stats.fields = fields;
    if failure.is_none() {
        match puzzle.verify(&kept) {
            Ok(()) => sol.status = Status::Solved,
            Err(e) => {
                failure = Some(format!(
                    "internal error: the planner's moves do not replay to the goal: {e}"
                ))
            }
        }
    }
    if let (Some(cap), Status::Solved) = (options.max_moves, sol.status)
        && kept.len() > cap
    {
        sol.status = Status::Failed;
        failure = Some(format!(
            "the solution has {} moves, more than --max-moves {cap}",
            kept.len()
        ));
    }
    sol.reason = failure;
    sol.stats.moves = kept.len();
    sol.stats.stepper_moves = kept_phases.iter().filter(|&&p| p == Phase::Stepper).count();
    sol.stats.serial_moves = kept_phases.iter().filter(|&&p| p == Phase::Serial).count();
    sol.stats.search_moves = kept_phases.iter().filter(|&&p| p == Phase::Search).count();
    sol.stats.transport_moves = kept_phases
        .iter()
        .filter(|&&p| p == Phase::Transport)
        .count();
    sol.stats.exchange_moves = kept_phases
        .iter()
        .filter(|&&p| p == Phase::Exchange)
        .count();
    sol.stats.completion_moves = sol.stats.serial_moves
        + sol.stats.search_moves
        + sol.stats.transport_moves
        + sol.stats.exchange_moves;
    sol.moves = kept;
    sol.phases = kept_phases;
    sol.stats.time_ms = started.elapsed().as_secs_f64() * 1e3;
    sol
}

/// Completes an open rectangle from `board` to the puzzle's goal: lines directly, 2×2 by
/// search, everything else by serialization to the normalized goal and back.
pub(crate) fn complete_rectangle(
    puzzle: &Puzzle,
    board: &Board,
    rect: Rect,
    crf_weight: f64,
) -> Result<(Vec<(Move, Phase)>, usize), serial::SerialError> {
    let cols = board.cols();
    if rect.rows == 1 || rect.cols == 1 {
        let moves = line::solve_line(board, &puzzle.goal, &rect.cells(cols));
        return Ok((moves.into_iter().map(|m| (m, Phase::Serial)).collect(), 0));
    }
    if rect.rows == 2 && rect.cols == 2 {
        let cells = rect.cells(cols);
        let want: Vec<_> = cells.iter().map(|&c| puzzle.goal.cell(c)).collect();
        return match bfs_within(board, &cells, |c| c == want.as_slice(), 100) {
            SearchOutcome::Found(m) => Ok((m.into_iter().map(|m| (m, Phase::Search)).collect(), 0)),
            _ => Err(serial::SerialError::BlockUnsolvable),
        };
    }
    let (goal, to_normal) = normalized_goal(&puzzle.goal, rect)?;
    let mut s = Serial::new(board.clone(), rect, crf_weight);
    s.solve(&goal, rect)?;
    let mut moves = s.moves;
    moves.extend(to_normal.iter().rev().map(|&(m, p)| (m.inverse(), p)));
    Ok((moves, s.fields))
}
