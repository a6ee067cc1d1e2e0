//! Weighted A* with re-opening (Pohl 1970), optionally anytime (Hansen and Zhou 2007): the
//! open list is ordered by `g + W·h` for an admissible `h`; the first goal selected costs at
//! most `W` times the lower bound reported with it, `LB = min(C, min over open of g + h)`.
//!
//! Why `C ≤ W·LB`: the goal was selected first, so `C ≤ g(m) + W·h(m) ≤ W·(g(m) + h(m))` for the
//! open node `m` of least `g + h`. Why `LB ≤ C*`: while the optimum is not found, some open
//! node on an optimal path has its optimal `g`, and `g + h` there is at most `C*`.
//!
//! The anytime mode keeps searching after the first solution, prunes nodes with
//! `g + h ≥ C`, and lowers `C` at every better goal; the bound rises as the open list
//! drains, and an empty open list proves the incumbent optimal.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use hashbrown::HashTable;

use super::geometry::Geometry;
use super::heuristic::Bound;
use super::ida::Limits;
use super::position::Position;

/// Options of [`weighted_astar`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeightedOptions {
    /// The weight `W ≥ 1` of `h`.
    pub weight: f64,
    /// Keep improving after the first solution (until the limits or a proof of optimality).
    pub anytime: bool,
    /// Time and node limits.
    pub limits: Limits,
    /// Most positions to store (the memory limit).
    pub max_states: usize,
    /// The length of a solution known already: positions with `g + h` at least this are
    /// pruned, so only a shorter solution is returned.
    pub incumbent: Option<u32>,
}

/// Result of [`weighted_astar`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct WeightedOutcome {
    /// The best solution found (slides `(from, to)`), if any.
    pub path: Option<Vec<(u8, u8)>>,
    /// A proven lower bound on the optimum; with a solution of `C` moves, `C ≤ W · lower_bound`.
    pub lower_bound: u32,
    /// True when the search ended by exhausting its open list (the solution is optimal) or by
    /// finding a solution in the non-anytime mode; false when a limit stopped it.
    pub complete: bool,
    /// Positions expanded.
    pub expanded: u64,
    /// Positions stored.
    pub stored: usize,
    /// Solutions found (the anytime mode improves on earlier ones).
    pub solutions: u32,
}

struct Arena {
    n: usize,
    cells: Vec<u8>,
    g: Vec<u32>,
    h: Vec<u32>,
    parent: Vec<u32>,
    slide: Vec<(u8, u8)>,
    closed: Vec<bool>,
}

impl Arena {
    fn cells(&self, i: u32) -> &[u8] {
        &self.cells[i as usize * self.n..(i as usize + 1) * self.n]
    }

    fn path(&self, mut i: u32) -> Vec<(u8, u8)> {
        let mut out = Vec::new();
        while self.parent[i as usize] != u32::MAX {
            out.push(self.slide[i as usize]);
            i = self.parent[i as usize];
        }
        out.reverse();
        out
    }
}

fn hash(cells: &[u8]) -> u64 {
    static STATE: std::sync::LazyLock<ahash::RandomState> =
        std::sync::LazyLock::new(|| ahash::RandomState::with_seeds(1, 2, 3, 4));
    STATE.hash_one(cells)
}

/// An open-list entry: key, `g`, node.
type OpenEntry = Reverse<((u64, Reverse<u32>), u32, u32)>;

/// The open list key: `g + W·h` (as ordered float bits), deeper nodes first on ties.
fn key(g: u32, h: u32, w: f64) -> (u64, Reverse<u32>) {
    ((f64::from(g) + w * f64::from(h)).to_bits(), Reverse(g))
}

/// Smallest `f` with a fresh open entry.
fn min_open(histogram: &[u64]) -> Option<u32> {
    histogram.iter().position(|&c| c > 0).map(|f| f as u32)
}

/// Weighted A* from `start` to `goal` under the admissible `bound`.
///
/// # Complexity
/// `O(E log E)` time for `E` generated positions, `O(S · cells)` memory for `S` stored ones.
#[expect(
    clippy::too_many_lines,
    reason = "the search's hot loop: expansion, relaxation and the f histogram share the arena, \
              table and open list; split, every step would take five of them by reference"
)]
pub fn weighted_astar<B: Bound>(
    geometry: &Geometry,
    bound: &B,
    start: &Position,
    goal: &Position,
    options: WeightedOptions,
) -> WeightedOutcome {
    let n = geometry.len();
    let w = options.weight.max(1.0);
    let (_, h0) = bound.init(&start.pos);
    let mut arena = Arena {
        n,
        cells: start.cells.clone(),
        g: vec![0],
        h: vec![h0],
        parent: vec![u32::MAX],
        slide: vec![(0, 0)],
        closed: vec![false],
    };
    let mut table: HashTable<u32> = HashTable::new();
    table.insert_unique(hash(&start.cells), 0, |&i| hash(arena.cells(i)));
    let mut open: BinaryHeap<OpenEntry> = BinaryHeap::new();
    open.push(Reverse((key(0, h0, w), 0, 0)));
    // Fresh open entries by f = g + h.
    let mut histogram = vec![0u64; h0 as usize + 1];
    histogram[h0 as usize] = 1;
    let mut out = WeightedOutcome {
        path: None,
        lower_bound: h0,
        complete: false,
        expanded: 0,
        stored: 1,
        solutions: 0,
    };
    let mut best: Option<(u32, u32)> = None; // (cost, node)
    let cap = options.incumbent.unwrap_or(u32::MAX);
    // The best lower bound seen: with a consistent bound it only rises, and keeping the
    // largest keeps `C ≤ W · bound` from the first solution on.
    let mut seen_bound = h0;
    let mut at = start.clone();
    while let Some(Reverse((_, g, i))) = open.pop() {
        if arena.g[i as usize] != g || arena.closed[i as usize] {
            continue; // stale entry
        }
        let h = arena.h[i as usize];
        histogram[(g + h) as usize] -= 1;
        arena.closed[i as usize] = true;
        if arena.cells(i) == goal.cells.as_slice() {
            if best.is_none_or(|(c, _)| g < c) {
                best = Some((g, i));
                out.solutions += 1;
            }
            let lb = min_open(&histogram).map_or(g, |m| m.min(g));
            seen_bound = seen_bound.max(lb.min(best.map_or(g, |b| b.0)));
            if !options.anytime {
                break;
            }
            continue;
        }
        if best.is_some_and(|(c, _)| g + h >= c) || g + h >= cap {
            continue; // cannot improve on the incumbent
        }
        out.expanded += 1;
        if out.expanded.trailing_zeros() >= 10 && options.limits.exceeded(out.expanded) {
            // Put it back so the bound below still counts it.
            histogram[(g + h) as usize] += 1;
            arena.closed[i as usize] = false;
            out.stored = arena.g.len();
            return finish(out, &arena, best, &histogram, seen_bound, false);
        }
        at.cells.copy_from_slice(arena.cells(i));
        rebuild(&mut at);
        let (state, _) = bound.init(&at.pos);
        let last = arena.slide[i as usize];
        let has_parent = arena.parent[i as usize] != u32::MAX;
        for bi in 0..at.blanks.len() {
            let to = at.blanks[bi];
            for &(from, _) in geometry.neighbors(to as usize) {
                let code = at.cells[from as usize];
                if code == 0 || (has_parent && from == last.1 && to == last.0) {
                    continue;
                }
                let (hc, _) = bound.child(&state, &at.pos, code as usize - 1, to);
                let gc = g + 1;
                if best.is_some_and(|(c, _)| gc + hc >= c) || gc + hc >= cap {
                    continue;
                }
                at.slide(from, to);
                let hv = hash(&at.cells);
                let found = table
                    .find(hv, |&j| arena.cells(j) == at.cells.as_slice())
                    .copied();
                let fc = (gc + hc) as usize;
                match found {
                    Some(j) if arena.g[j as usize] <= gc => {}
                    Some(j) => {
                        let j = j as usize;
                        if !arena.closed[j] {
                            histogram[arena.g[j] as usize + arena.h[j] as usize] -= 1;
                        }
                        arena.g[j] = gc;
                        arena.parent[j] = i;
                        arena.slide[j] = (from, to);
                        arena.closed[j] = false;
                        if histogram.len() <= fc {
                            histogram.resize(fc + 1, 0);
                        }
                        histogram[fc] += 1;
                        open.push(Reverse((key(gc, hc, w), gc, j as u32)));
                    }
                    None => {
                        if arena.g.len() >= options.max_states {
                            at.slide(to, from);
                            histogram[(g + h) as usize] += 1;
                            arena.closed[i as usize] = false;
                            out.stored = arena.g.len();
                            return finish(out, &arena, best, &histogram, seen_bound, false);
                        }
                        let j = arena.g.len() as u32;
                        arena.cells.extend_from_slice(&at.cells);
                        arena.g.push(gc);
                        arena.h.push(hc);
                        arena.parent.push(i);
                        arena.slide.push((from, to));
                        arena.closed.push(false);
                        table.insert_unique(hv, j, |&k| hash(arena.cells(k)));
                        if histogram.len() <= fc {
                            histogram.resize(fc + 1, 0);
                        }
                        histogram[fc] += 1;
                        open.push(Reverse((key(gc, hc, w), gc, j)));
                    }
                }
                at.slide(to, from);
            }
        }
    }
    out.stored = arena.g.len();
    finish(out, &arena, best, &histogram, seen_bound, true)
}

fn finish(
    mut out: WeightedOutcome,
    arena: &Arena,
    best: Option<(u32, u32)>,
    histogram: &[u64],
    seen_bound: u32,
    drained: bool,
) -> WeightedOutcome {
    // An empty open list proves the incumbent optimal (`min` over nothing is `C`).
    let open_min = min_open(histogram);
    match best {
        Some((c, node)) => {
            out.path = Some(arena.path(node));
            out.lower_bound = open_min.map_or(c, |m| m.min(c)).max(seen_bound).min(c);
        }
        None => out.lower_bound = open_min.unwrap_or(seen_bound).max(seen_bound),
    }
    out.complete = drained;
    out
}

/// Recomputes the tile positions and blanks of `p` from its cells.
fn rebuild(p: &mut Position) {
    p.blanks.clear();
    for (i, &c) in p.cells.iter().enumerate() {
        if c == 0 {
            p.blanks.push(i as u8);
        } else {
            p.pos[c as usize - 1] = i as u8;
        }
    }
}
