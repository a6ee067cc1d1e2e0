//! The hybrid and field planners: the engines' moves streamed through the waste stripper and
//! the replay check into a sink, then the statistics.

use std::time::Instant;

use super::options::{STRIP_WINDOW, SolveOptions, default_budget};
use crate::agents::stepper::{self, StepperOptions};
use crate::agents::{complete_rectangle, complete_rectangle_into};
use crate::cell_field::FieldCount;
use crate::optimal::heuristic;
use crate::puzzle::geometry::open_rectangle;
use crate::puzzle::{Move, Puzzle, ReplayError, Solvability, VerifyError};
use crate::solution::strip::Stripper;
use crate::solution::{
    Failure, KeptMoves, MoveSink, Phase, Planner, Replayed, Solution, Stats, Status, StepperEnd,
};

/// An empty move store with room for the moves a solve of `puzzle` is expected to make.
pub(super) fn kept_for(puzzle: &Puzzle) -> KeptMoves {
    // About 2.6 n³ moves on an n×n board: reserve that (capped) to spare reallocations.
    let cells = puzzle.start.cells().len() as f64;
    let expected = (3.0 * cells * cells.sqrt()).min(1e6) as usize;
    KeptMoves {
        moves: Vec::with_capacity(expected),
        phases: Vec::with_capacity(expected),
    }
}

/// The hybrid (or field) planner after the solvability check, its moves kept.
pub(super) fn solve_checked(
    puzzle: &Puzzle,
    options: &SolveOptions,
    verdict: Solvability,
    searched: Option<Vec<Move>>,
    started: Instant,
) -> Solution {
    let mut kept = kept_for(puzzle);
    let mut sol = stream_checked(puzzle, options, verdict, searched, started, &mut kept);
    sol.moves = kept.moves;
    sol.phases = kept.phases;
    sol
}

/// The hybrid (or field) planner after the solvability check, its moves handed to `sink`.
pub(super) fn stream_checked(
    puzzle: &Puzzle,
    options: &SolveOptions,
    verdict: Solvability,
    searched: Option<Vec<Move>>,
    started: Instant,
    sink: &mut dyn MoveSink,
) -> Solution {
    let mut sol = empty_solution(options.planner, verdict);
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

pub(super) fn empty_solution(planner: Planner, solvability: Solvability) -> Solution {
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
        (Planner::Optimal | Planner::Bounded | Planner::Auto, _, _) => {
            unreachable!("the dispatcher routes these to the exact and auto planners")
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
            match crate::pebble::planner::complete(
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
