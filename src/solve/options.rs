//! The options of a solve: planner, field weights, budgets, the optimal planners' options.

use crate::optimal::OptimalOptions;
use crate::puzzle::Puzzle;
use crate::solution::Planner;

/// Moves the streaming waste stripper holds back (at most; 16 per cell on small boards): loops
/// up to this long are cut.
pub const STRIP_WINDOW: usize = 1 << 12;

/// Options for [`super::solve()`].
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
