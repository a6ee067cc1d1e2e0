//! The optimal and bounded planners: the search engine's outcome made a solution, with the
//! complete planner's solution as the fallback when a limit stops the search.

use std::time::Instant;

use super::hybrid::{empty_solution, solve_checked};
use super::options::SolveOptions;
use crate::optimal::{BuildProgress, Goal, Outcome, heuristic, search_with};
use crate::puzzle::{Move, Puzzle, Solvability, Verdict};
use crate::solution::{Failure, Phase, Planner, SearchReport, Solution, Status};

/// The optimal or bounded planner:
/// `shortest` is the solvability check's own exhaustive search of a small walled board, when
/// it ran (a shortest solution already). When the search stops at a limit, the complete
/// planner's solution is reported with the proven lower bound, and the status is solved only
/// if that solution meets the promise anyway (its length equals the bound; for `bounded`, is
/// within the weight of it).
pub(super) fn optimal_solution(
    puzzle: &Puzzle,
    options: &SolveOptions,
    verdict: Solvability,
    shortest: Option<Vec<Move>>,
    started: Instant,
    progress: &dyn BuildProgress,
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
            report: SearchReport::named("exhaustive search"),
        }),
        None => search_with(
            puzzle,
            goal,
            &options.optimal,
            options.optimal.time_limit.map(|t| Instant::now() + t),
            progress,
        ),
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
    let complete = solve_checked(
        puzzle,
        &options.planner(Planner::Hybrid),
        sol.solvability.clone(),
        None,
        Instant::now(),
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
