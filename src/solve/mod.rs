//! The one dispatcher: which engine solves a puzzle, what happens when it stops short, and
//! the replay check and statistics every solution passes before it is reported.
//!
//! The engines ([`crate::agents`] on open rectangles, [`crate::pebble`] on walled boards,
//! [`crate::optimal`] for short solutions) know nothing of each other: this module routes a
//! puzzle to them, hands the pebble planner the rectangle engine for its rectangular regions,
//! falls back on the complete planner when a search reaches a limit, strips waste from the
//! moves, replays them on the start board ([`crate::solution::replay`]) and fills in the
//! [`Solution`]. A solution is reported solved only when that replay reaches the goal.

use std::time::Instant;

use crate::agents::{complete_rectangle, complete_rectangle_into};
use crate::agents::stepper::{self, StepperOptions};
use crate::cell_field::FieldCount;
use crate::optimal::{Goal, OptimalOptions, Outcome, heuristic, search};
use crate::pebble::solvability_and_search;
use crate::puzzle::geometry::open_rectangle;
use crate::puzzle::{Move, Puzzle, ReplayError, Solvability, Verdict, VerifyError};
use crate::solution::strip::Stripper;
use crate::solution::{
    Failure, KeptMoves, MoveSink, Phase, Planner, Replayed, SearchReport, Solution, Stats, Status,
    StepperEnd,
};

/// Moves the streaming waste stripper holds back (at most; 16 per cell on small boards): loops
/// up to this long are cut.
pub const STRIP_WINDOW: usize = 1 << 12;

/// Options for [`solve`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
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
    pub optimal: OptimalOptions,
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
            optimal: OptimalOptions::default(),
        }
    }
}

/// Builder-style setters: `SolveOptions::default().planner(Planner::Field).seed(7)`.
impl SolveOptions {
    /// Sets [`SolveOptions::planner`].
    #[must_use]
    pub fn planner(mut self, planner: Planner) -> Self {
        self.planner = planner;
        self
    }
    /// Sets [`SolveOptions::crf_weight`].
    #[must_use]
    pub fn crf_weight(mut self, weight: f64) -> Self {
        self.crf_weight = weight;
        self
    }
    /// Sets [`SolveOptions::seed`].
    #[must_use]
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
    /// Sets [`SolveOptions::max_moves`].
    #[must_use]
    pub fn max_moves(mut self, max_moves: Option<usize>) -> Self {
        self.max_moves = max_moves;
        self
    }
    /// Sets [`SolveOptions::escapes`].
    #[must_use]
    pub fn escapes(mut self, escapes: usize) -> Self {
        self.escapes = escapes;
        self
    }
    /// Sets [`SolveOptions::stepper_first`].
    #[must_use]
    pub fn stepper_first(mut self, on: bool) -> Self {
        self.stepper_first = on;
        self
    }
    /// Sets [`SolveOptions::time_limit`].
    #[must_use]
    pub fn time_limit(mut self, limit: Option<std::time::Duration>) -> Self {
        self.time_limit = limit;
        self
    }
    /// Sets [`SolveOptions::optimal`].
    #[must_use]
    pub fn optimal(mut self, optimal: OptimalOptions) -> Self {
        self.optimal = optimal;
        self
    }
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
///
/// # Example
/// ```
/// use sbp::{Puzzle, SolveOptions, Status, solve};
/// let puzzle = Puzzle::parse("1 2 3\n4 . 6\n7 5 8\n", "eight").unwrap();
/// let solution = solve(&puzzle, &SolveOptions::default());
/// assert_eq!(solution.status, Status::Solved);
/// assert!(puzzle.verify(&solution.moves).is_ok());
/// ```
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
    let mut sol = empty_solution(options.planner, verdict.clone());
    if verdict.verdict == Verdict::Unsolvable {
        sol.status = Status::Unsolvable;
        sol.failure = Some(Failure::Unsolvable(verdict.reason));
        sol.stats.time_ms = started.elapsed().as_secs_f64() * 1e3;
        return sol;
    }
    if matches!(options.planner, Planner::Optimal | Planner::Bounded) {
        let mut sol = optimal_solution(puzzle, options, verdict, searched, started);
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
    let mut stripper = Stripper::new(&puzzle.start, window, |mv, phase| replayed.push(mv, phase));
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

fn empty_solution(planner: Planner, solvability: Solvability) -> Solution {
    Solution {
        status: Status::Failed,
        planner,
        moves: Vec::new(),
        phases: Vec::new(),
        solvability,
        failure: None,
        stats: Stats::default(),
        search: None,
    }
}

/// Runs the field stepper or the hybrid planner, handing its moves to `emit`; why it failed,
/// if it did, and the fields it solved and recalled.
fn plan(
    puzzle: &Puzzle,
    options: &SolveOptions,
    searched: Option<Vec<Move>>,
    deadline: Option<Instant>,
    emit: &mut dyn FnMut(Move, Phase),
) -> (Option<Failure>, FieldCount) {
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
    let failure = match (options.planner, open_rectangle(&puzzle.start), searched) {
        (Planner::Field, _, _) => {
            let run = stepper::run(puzzle, &puzzle.start, stepper_options(false));
            fields.solved += run.fields;
            run.moves.iter().for_each(|&m| emit(m, Phase::Stepper));
            (run.end != StepperEnd::Solved).then_some(Failure::StepperGaveUp {
                escapes: run.escapes,
                end: run.end,
            })
        }
        (Planner::Optimal | Planner::Bounded, _, _) => {
            unreachable!("solve_into routes these to optimal_solution")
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
                Err(e) => Some(Failure::Completion(e)),
            }
        }
        (Planner::Hybrid, None, Some(found)) => {
            for m in found {
                emit(m, Phase::Search);
            }
            None
        }
        (Planner::Hybrid, None, None) => {
            match crate::pebble::plan::complete(
                puzzle,
                &puzzle.start,
                options.crf_weight,
                deadline,
                &complete_rectangle,
            ) {
                Ok((done, f)) => {
                    fields.solved += f;
                    for (m, p) in done {
                        emit(m, p);
                    }
                    None
                }
                Err(crate::solution::Stuck::TimeLimit) => Some(Failure::TimeLimit),
                Err(e) => Some(Failure::PebbleStuck(e)),
            }
        }
    };
    (failure, fields)
}

/// Sets the solution's status, failure and move counts from the replay of its moves and the
/// move cap.
fn finalize(
    puzzle: &Puzzle,
    options: &SolveOptions,
    replayed: Replayed<'_>,
    mut failure: Option<Failure>,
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
            Err(e) => failure = Some(Failure::Replay(e)),
        }
    }
    if let (Some(cap), Status::Solved) = (options.max_moves, sol.status)
        && moves > cap
    {
        sol.status = Status::Failed;
        failure = Some(Failure::MoveCap { moves, cap });
    }
    sol.failure = failure;
    let [stepper, serial, search, transport, exchange] = replayed.by_phase;
    sol.stats.moves = moves;
    sol.stats.stepper_moves = stepper;
    sol.stats.serial_moves = serial;
    sol.stats.search_moves = search;
    sol.stats.transport_moves = transport;
    sol.stats.exchange_moves = exchange;
    sol.stats.completion_moves = serial + search + transport + exchange;
    sol.stats.lower_bound = heuristic::manhattan_conflicts(puzzle);
    sol.stats.optimal = sol.status == Status::Solved && sol.stats.moves == sol.stats.lower_bound;
}

/// The optimal or bounded planner:
/// `shortest` is the solvability check's own exhaustive search of a small walled board, when
/// it ran (a shortest solution already). When the search stops at a limit, the complete
/// planner's solution is reported with the proven lower bound, and the status is solved only
/// if that solution meets the promise anyway (its length equals the bound; for `bounded`, is
/// within the weight of it).
fn optimal_solution(
    puzzle: &Puzzle,
    options: &SolveOptions,
    verdict: Solvability,
    shortest: Option<Vec<Move>>,
    started: Instant,
) -> Solution {
    let goal = if options.planner == Planner::Bounded {
        Goal::Bounded
    } else {
        Goal::Optimal
    };
    let mut sol = empty_solution(options.planner, verdict);
    let outcome = match shortest {
        Some(moves) => Ok(Outcome {
            lower_bound: moves.len(),
            moves: Some(moves),
            complete: true,
            unreachable: false,
            stopped: None,
            report: SearchReport {
                engine: "exhaustive search",
                nodes: 0,
                iterations: 0,
                initial_bound: 0,
                weight: None,
                partition: None,
                reflected: false,
                pdb_bytes: 0,
                pdb_seconds: 0.0,
                tables: Vec::new(),
                search_seconds: 0.0,
            },
        }),
        None => search(puzzle, goal, &options.optimal),
    };
    let weight = if goal == Goal::Bounded {
        options.optimal.weight.max(1.0)
    } else {
        1.0
    };
    let mut lower_bound = heuristic::manhattan_conflicts(puzzle);
    match outcome {
        Err(e) => {
            sol.failure = Some(Failure::Search(e));
            fallback(puzzle, options, &mut sol, lower_bound, weight);
        }
        Ok(out) if out.unreachable => {
            sol.status = Status::Unsolvable;
            sol.failure = Some(Failure::Unreachable);
            if sol.solvability.verdict != Verdict::Unsolvable {
                sol.solvability = Solvability {
                    verdict: Verdict::Unsolvable,
                    reason: format!(
                        "{} visited every reachable position without reaching the goal",
                        out.report.engine
                    ),
                };
            }
            sol.search = Some(out.report);
        }
        Ok(out) => {
            lower_bound = lower_bound.max(out.lower_bound);
            sol.search = Some(out.report.clone());
            match (out.moves, out.stopped) {
                (Some(moves), _) => {
                    // A limit may have cut the anytime search short: its incumbent is still
                    // within the weight of the bound.
                    sol.moves = moves;
                    sol.status = Status::Solved;
                }
                (None, stopped) => {
                    sol.failure = stopped;
                    fallback(puzzle, options, &mut sol, lower_bound, weight);
                }
            }
        }
    }
    finish(puzzle, &mut sol, lower_bound, weight, started);
    sol
}

/// The complete planner's solution when the search could not finish.
fn fallback(
    puzzle: &Puzzle,
    options: &SolveOptions,
    sol: &mut Solution,
    lower_bound: usize,
    weight: f64,
) {
    let complete = solve(
        puzzle,
        &SolveOptions {
            planner: Planner::Hybrid,
            ..*options
        },
    );
    let why = Box::new(sol.failure.take().unwrap_or(Failure::TimeLimit));
    if complete.status == Status::Solved {
        sol.moves = complete.moves;
        let moves = sol.moves.len();
        if moves as f64 <= weight * lower_bound as f64 {
            sol.status = Status::Solved;
        }
        sol.failure = (sol.status != Status::Solved).then_some(Failure::NotProven {
            why,
            moves,
            lower_bound,
        });
    } else {
        sol.moves = complete.moves;
        sol.failure = Some(Failure::FallbackFailed {
            why,
            then: Box::new(complete.failure.unwrap_or(Failure::TimeLimit)),
        });
    }
}

/// Replays the solution, records the bound, and refuses any claim the bound contradicts.
fn finish(puzzle: &Puzzle, sol: &mut Solution, lower_bound: usize, weight: f64, started: Instant) {
    if sol.status == Status::Solved
        && let Err(e) = puzzle.verify(&sol.moves)
    {
        sol.status = Status::Failed;
        sol.failure = Some(Failure::Replay(e));
    }
    if sol.status == Status::Solved
        && (sol.moves.len() < lower_bound || sol.moves.len() as f64 > weight * lower_bound as f64)
    {
        sol.status = Status::Failed;
        sol.failure = Some(Failure::BoundContradicted {
            moves: sol.moves.len(),
            bound: lower_bound,
            weight,
        });
    }
    let moves = sol.moves.len();
    sol.stats.moves = moves;
    sol.stats.search_moves = moves;
    sol.stats.completion_moves = moves;
    sol.stats.raw_moves = moves;
    if sol.status != Status::Unsolvable {
        // A solution shorter than a proven bound would be a bug: never claim it.
        let lb = if sol.status == Status::Solved {
            lower_bound.min(moves)
        } else {
            lower_bound
        };
        sol.stats.lower_bound = lb;
        sol.stats.optimal = sol.status == Status::Solved && moves == lb;
    }
    sol.phases = vec![Phase::Search; moves];
    sol.stats.time_ms = started.elapsed().as_secs_f64() * 1e3;
}
