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

/// Children evaluated together: their table reads are independent, so the processor overlaps
/// their cache misses (the search is bound by memory latency on large tables).
const BATCH: usize = 8;

impl<B: Bound> Search<'_, B> {
    /// The slides from the current position that the pruning keeps, in the order they are
    /// tried, written into `out` from index `skip` on (at most [`BATCH`]); returns how many
    /// slides there are in all (a count beyond `skip + BATCH` means another batch follows).
    fn slides(&self, last: Option<(u8, u8)>, skip: usize, out: &mut [(u8, u8); BATCH]) -> usize {
        let mut count = 0;
        for &to in &self.at.blanks {
            for &(from, _) in self.geometry.neighbors(to as usize) {
                if self.at.cells[from as usize] == 0 {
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
                if count >= skip && count < skip + BATCH {
                    out[count - skip] = (from, to);
                }
                count += 1;
            }
        }
        count
    }

    /// Depth-first search below the current position with `g` moves made; true when the goal
    /// was reached (the path is then in `self.path`). No allocation: children live in arrays
    /// on the stack, the path's capacity is reserved up front.
    fn dfs(&mut self, g: u32, limit: u32, last: Option<(u8, u8)>) -> bool {
        let mut moves = [(0u8, 0u8); BATCH];
        let mut kids = [(0u32, B::Child::default()); BATCH];
        let mut skip = 0;
        loop {
            let total = self.slides(last, skip, &mut moves);
            let n = total.saturating_sub(skip).min(BATCH);
            for (kid, &(from, to)) in kids.iter_mut().zip(&moves[..n]) {
                let tile = self.at.cells[from as usize] as usize - 1;
                *kid = self.bound.child(&self.state, &self.at.pos, tile, to);
            }
            for (&(h, child), &(from, to)) in kids.iter().zip(&moves[..n]) {
                let f = g + 1 + h;
                if f > limit {
                    self.next = self.next.min(f);
                    continue;
                }
                self.nodes += 1;
                let undo = self.bound.enter(&mut self.state, &child);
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
            skip += BATCH;
            if total <= skip {
                return false;
            }
        }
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
        path: Vec::with_capacity(256),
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
