//! The one dispatcher: which engine solves a puzzle, what happens when it stops short, and
//! the replay check and statistics every solution passes before it is reported.
//!
//! The engines ([`crate::agents`] on open rectangles, [`crate::pebble`] on walled boards,
//! [`crate::optimal`] for short solutions) know nothing of each other: this module routes a
//! puzzle to them, hands the pebble planner the rectangle engine for its rectangular regions,
//! falls back on the complete planner when a search reaches a limit, strips waste from the
//! moves, replays them on the start board ([`crate::solution::replay`]) and fills in the
//! [`Solution`]. A solution is reported solved only when that replay reaches the goal.

pub mod auto;
mod exact;
mod hybrid;
mod options;
pub mod refinish;

use std::time::Instant;

use crate::optimal::{BuildProgress, Silent};
use crate::pebble::solvability_and_search;
use crate::puzzle::{Puzzle, Verdict};
use crate::solution::{Failure, MoveSink, Planner, Solution, Status};

pub use options::{STRIP_WINDOW, SolveOptions, default_budget};

/// Solves `puzzle` with the chosen planner, strips waste, and replays the moves on the start
/// board; only a replay that reaches the goal makes the status [`Status::Solved`].
///
/// The hybrid planner handles: open rectangles (walls only outside them) of any size — lines
/// exactly, 2×2 by search, larger ones by serialization (optionally opened by the field
/// stepper, [`SolveOptions::stepper_first`]); walled boards decided by exhaustive search by
/// that search's shortest solution; other walled boards by the complete pebble-motion planner
/// ([`crate::pebble::planner::complete`]). The field stepper alone is [`Planner::Field`].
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
    solve_with(puzzle, options, &Silent)
}

/// [`solve`], handing the moves to `sink` as they are made (after waste stripping, which holds
/// back the latest [`STRIP_WINDOW`] moves) instead of keeping them: the returned solution has
/// no moves, only their count and the verdict of their replay. On an open rectangle the
/// memory is `O(cells)` whatever the number of moves.
pub fn solve_into(puzzle: &Puzzle, options: &SolveOptions, sink: &mut dyn MoveSink) -> Solution {
    solve_into_with(puzzle, options, sink, &Silent)
}

/// [`solve`], telling `progress` how pattern-database builds advance (the optimal, bounded
/// and auto planners build them; the library draws nothing itself).
pub fn solve_with(
    puzzle: &Puzzle,
    options: &SolveOptions,
    progress: &dyn BuildProgress,
) -> Solution {
    let mut kept = hybrid::kept_for(puzzle);
    let mut sol = solve_into_with(puzzle, options, &mut kept, progress);
    sol.moves = kept.moves;
    sol.phases = kept.phases;
    sol
}

/// [`solve_into`], telling `progress` how pattern-database builds advance.
pub fn solve_into_with(
    puzzle: &Puzzle,
    options: &SolveOptions,
    sink: &mut dyn MoveSink,
    progress: &dyn BuildProgress,
) -> Solution {
    let started = Instant::now();
    let (verdict, searched) = solvability_and_search(puzzle);
    if verdict.verdict == Verdict::Unsolvable {
        let mut sol = hybrid::empty_solution(options.planner, verdict.clone());
        sol.status = Status::Unsolvable;
        sol.failure = Some(Failure::Unsolvable(verdict.reason));
        sol.stats.time_ms = started.elapsed().as_secs_f64() * 1e3;
        return sol;
    }
    let mut sol = match options.planner {
        Planner::Optimal | Planner::Bounded => {
            exact::optimal_solution(puzzle, options, verdict, searched, started, progress)
        }
        Planner::Auto if auto::streams(puzzle, options) => {
            // Nothing after the hybrid planner could run (see `auto::streams`): its moves go
            // straight to the sink, in `O(cells)` memory, as with `--planner hybrid`.
            let mut sol = hybrid::stream_checked(
                puzzle,
                &options.planner(Planner::Hybrid),
                verdict,
                searched,
                started,
                sink,
            );
            sol.planner = Planner::Auto;
            sol.search = Some(crate::solution::SearchReport::named("hybrid"));
            return sol;
        }
        Planner::Auto => auto::solve_checked(puzzle, options, verdict, searched, started, progress),
        Planner::Hybrid | Planner::Field => {
            return hybrid::stream_checked(puzzle, options, verdict, searched, started, sink);
        }
    };
    for (&mv, &phase) in sol.moves.iter().zip(&sol.phases) {
        sink.push(mv, phase);
    }
    sol.moves.clear();
    sol.phases.clear();
    sol
}
