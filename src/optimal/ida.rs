//! IDA* (Korf 1985): depth-first searches bounded by `f = g + h`, the bound raised each
//! iteration to the smallest `f` that exceeded it. With an admissible `h` the first solution
//! found is a shortest one, in memory linear in its length.
//!
//! Pruning that keeps a shortest solution: a slide never undoes the one before it, and with
//! several blanks two consecutive slides on disjoint cells (which commute) are only tried in
//! one order — every move sequence can be reordered into one that respects this, of the same
//! length and end.

use std::time::Instant;

use super::geometry::Geometry;
use super::heuristic::Bound;
use super::position::Position;

/// When a search must give up.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Limits {
    /// Wall-clock deadline.
    pub deadline: Option<Instant>,
    /// Most nodes (generated positions) to visit.
    pub max_nodes: Option<u64>,
}

impl Limits {
    /// True when `nodes` or the clock is past a limit.
    pub fn exceeded(&self, nodes: u64) -> bool {
        self.max_nodes.is_some_and(|m| nodes >= m)
            || self.deadline.is_some_and(|d| Instant::now() >= d)
    }
}

/// Result of [`ida_star`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum IdaOutcome {
    /// A shortest path of slides `(from, to)`.
    Found(Vec<(u8, u8)>),
    /// A limit was hit; every solution has at least `lower_bound` moves.
    Stopped {
        /// The proven lower bound (the bound of the unfinished iteration).
        lower_bound: u32,
    },
    /// Every path was pruned: the goal is unreachable.
    Unreachable,
}

/// Figures of one search.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct IdaStats {
    /// Positions generated (children whose `f` was within the bound).
    pub nodes: u64,
    /// Iterations run.
    pub iterations: u32,
    /// The bound `h` gave the start.
    pub initial_bound: u32,
}

struct Search<'a, B: Bound> {
    geometry: &'a Geometry,
    bound: &'a B,
    goal: &'a [u8],
    at: Position,
    state: B::State,
    path: Vec<(u8, u8)>,
    nodes: u64,
    next: u32,
    limits: Limits,
    stopped: bool,
    several_blanks: bool,
}

const INFINITE: u32 = u32::MAX;

impl<B: Bound> Search<'_, B> {
    /// Depth-first search below the current position with `g` moves made; true when the goal
    /// was reached (the path is then in `self.path`).
    fn dfs(&mut self, g: u32, limit: u32, last: Option<(u8, u8)>) -> bool {
        for bi in 0..self.at.blanks.len() {
            let to = self.at.blanks[bi];
            for &(from, _) in self.geometry.neighbors(to as usize) {
                let code = self.at.cells[from as usize];
                if code == 0 {
                    continue;
                }
                if let Some((lf, lt)) = last {
                    if from == lt && to == lf {
                        continue; // undoes the last slide
                    }
                    if self.several_blanks
                        && from != lf
                        && from != lt
                        && to != lf
                        && to != lt
                        && (to, from) < (lt, lf)
                    {
                        continue; // commutes with the last slide: only the other order
                    }
                }
                let tile = code as usize - 1;
                let budget = limit.saturating_sub(g + 1);
                let (h, undo) = self
                    .bound
                    .step(&mut self.state, &self.at.pos, tile, to, budget);
                let f = g + 1 + h;
                if f > limit {
                    self.next = self.next.min(f);
                    self.bound.undo(&mut self.state, undo);
                    continue;
                }
                self.nodes += 1;
                self.at.slide(from, to);
                self.path.push((from, to));
                if h == 0 && self.at.cells == self.goal {
                    return true;
                }
                if self.nodes.trailing_zeros() >= 12 && self.limits.exceeded(self.nodes) {
                    self.stopped = true;
                }
                if !self.stopped && self.dfs(g + 1, limit, Some((from, to))) {
                    return true;
                }
                self.path.pop();
                self.at.slide(to, from);
                self.bound.undo(&mut self.state, undo);
                if self.stopped {
                    return false;
                }
            }
        }
        false
    }
}

/// IDA* from `start` to `goal` under `bound`.
///
/// # Complexity
/// Time proportional to the nodes generated (exponential in the solution length, reduced by the
/// bound's strength); memory `O(solution length)`.
pub fn ida_star<B: Bound>(
    geometry: &Geometry,
    bound: &B,
    start: &Position,
    goal: &Position,
    limits: Limits,
) -> (IdaOutcome, IdaStats) {
    let (root, h0) = bound.init(&start.pos);
    let mut stats = IdaStats {
        initial_bound: h0,
        ..IdaStats::default()
    };
    if start.cells == goal.cells {
        return (IdaOutcome::Found(Vec::new()), stats);
    }
    let mut search = Search {
        geometry,
        bound,
        goal: &goal.cells,
        at: start.clone(),
        state: root,
        path: Vec::new(),
        nodes: 0,
        next: INFINITE,
        limits,
        stopped: false,
        several_blanks: start.blanks.len() > 1,
    };
    let mut limit = h0.max(1);
    loop {
        stats.iterations += 1;
        search.next = INFINITE;
        let found = search.dfs(0, limit, None);
        stats.nodes = search.nodes;
        if found {
            return (IdaOutcome::Found(search.path), stats);
        }
        if search.stopped {
            return (IdaOutcome::Stopped { lower_bound: limit }, stats);
        }
        if search.next == INFINITE {
            return (IdaOutcome::Unreachable, stats);
        }
        limit = search.next;
        if limits.exceeded(search.nodes) {
            return (IdaOutcome::Stopped { lower_bound: limit }, stats);
        }
    }
}
