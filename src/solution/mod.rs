//! What a solve produces, below every engine: the planner names, the phase of each move, the
//! solution with its status, statistics and typed [`Failure`], the optimal search's report, and
//! the one replay check behind "solved" ([`replay`]), with the waste stripper ([`strip`]).

pub mod failure;
pub mod replay;
pub mod report;
pub mod strip;

pub use failure::{Blocked, Failure, OptimalError, PartitionError, SerialError, StepperEnd, Stuck};
pub use replay::{KeptMoves, MoveSink, Replayed};
pub use report::{Abstraction, SearchReport, TableReport};

use crate::puzzle::{Move, Solvability};

/// Which planner to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Planner {
    /// The default of the command line: the shortest solution the time budget allows — the
    /// hybrid planner, the improver, and optimal or bounded search where it fits
    /// ([`crate::solve::auto`]).
    #[default]
    Auto,
    /// The complete serialization on open rectangles (opened by the field stepper only when
    /// asked), exact search on small walled boards, the complete pebble-motion planner
    /// ([`crate::pebble::planner::complete`]) on other walled boards.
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

/// Figures of a solve.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
#[non_exhaustive]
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
#[non_exhaustive]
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
    /// Why it failed (or, unsolvable, why no solution exists), when it did.
    pub failure: Option<Failure>,
    /// Figures.
    pub stats: Stats,
    /// What the optimal or bounded search did (those planners only).
    pub search: Option<SearchReport>,
}

impl Solution {
    /// The failure as a sentence, for output; `None` when solved.
    pub fn reason(&self) -> Option<String> {
        self.failure.as_ref().map(ToString::to_string)
    }
}
