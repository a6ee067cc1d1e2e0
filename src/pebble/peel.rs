//! Field-guided serialization on any region: the fast first pass of the pebble planner.
//!
//! Goal cells are filled from the outside in — in decreasing breadth-first distance from a root
//! in the widest part of the region — so that the cells still open stay connected. Each tile is
//! the leader in turn: it follows its purpose field (a DHPF on the open, unfrozen cells, its
//! goal as the sink, occupied cells made dearer by the conflict-resolving weight), and before
//! each of its steps a blank is routed to the cell it needs along the blank's own field, around
//! the leader. A goal cell that is a dead end of the open cells gets its blank first and keeps
//! it for the leader. A placed tile is frozen (a wall for every later field) when that leaves
//! the open cells connected.
//!
//! This pass is not complete on its own: a tile whose blanks are all behind it (corridors, dead
//! ends) is skipped, and what is left is finished by exchanges ([`super::planner`]), which never
//! disturb a frozen tile for good. On open areas it places nearly every tile at a fraction of
//! the cost of exchanges.

use super::mover::move_tile;
use super::work::Work;
use crate::cell_field::{CellField, crf_cost};
use crate::cells::OpenCells;
use crate::puzzle::geometry::Rect;
use crate::puzzle::{Cell, TileId};
use crate::solution::Blocked;
use crate::solution::Phase;
use crate::solution::Stuck;

/// The serialization pass over one region.
struct Peel<'a> {
    g: &'a OpenCells,
    /// Vertices no tile may enter: frozen tiles.
    frozen: Vec<bool>,
    crf: f64,
    bounds: Rect,
}

impl Peel<'_> {
    fn cols(&self) -> usize {
        self.g.board_cols()
    }

    fn open(&self, v: usize) -> bool {
        !self.frozen[v]
    }

    fn vertex_of(&self, work: &Work, t: TileId) -> Result<usize, Stuck> {
        work.board
            .position(t)
            .and_then(|c| self.g.vertex(c))
            .ok_or_else(|| Stuck::Internal(format!("tile {t} left its region")))
    }

    /// True when freezing `v` leaves the other open vertices connected.
    fn may_freeze(&self, v: usize) -> bool {
        still_connected(self.g, &self.frozen, v)
    }

    /// A harmonic field from `source` to `sink` on the allowed vertices of the smallest window
    /// around both (grown by one cell, then three) that connects them, else of the region's
    /// bounding box.
    fn field(
        &self,
        allowed: impl Fn(usize) -> bool + Copy,
        cost: impl Fn(usize, usize) -> f64 + Copy,
        source: usize,
        sink: usize,
    ) -> Option<CellField> {
        let cols = self.cols();
        let (s, t) = (self.g.cell(source), self.g.cell(sink));
        let g = self.g;
        let cell_ok = |c: usize| g.vertex(c).is_some_and(allowed);
        let cell_cost = |a: usize, b: usize| cost(a, b);
        [1, 3]
            .into_iter()
            .map(|m| Rect::around(s, t, m, self.bounds, cols))
            .chain([self.bounds])
            .find_map(|w| CellField::new(w, cols, cell_ok, cell_cost, s, t))
    }

    /// Makes vertex `w` blank with the nearest blank through open vertices outside `avoid`,
    /// routed along its field (blank cells on the way are cheap: passing one costs no move).
    fn bring_blank(&self, work: &mut Work, w: usize, avoid: &[usize]) -> Result<(), Stuck> {
        let g = self.g;
        let is_blank = |work: &Work, v: usize| work.board.cell(g.cell(v)) == Cell::Blank;
        if is_blank(work, w) {
            return Ok(());
        }
        let allowed = |v: usize| self.open(v) && !avoid.contains(&v);
        let bfs = g
            .path_to(w, allowed, |v| is_blank(work, v))
            .ok_or(Stuck::Blocked(Blocked::NoBlankReaches { vertex: w }))?;
        let blank = *bfs.last().expect("non-empty");
        let mut path: Vec<usize> = bfs.iter().rev().copied().collect();
        if path.len() > 2 {
            let board = &work.board;
            let entry = |c: usize| {
                if board.cell(c) == Cell::Blank {
                    0.25
                } else {
                    1.0
                }
            };
            let cost = |a: usize, b: usize| 0.5 * (entry(a) + entry(b));
            if let Some(f) = self.field(allowed, cost, blank, w) {
                let d: Vec<usize> = f
                    .descent(g.cell(blank))
                    .into_iter()
                    .filter_map(|c| g.vertex(c))
                    .collect();
                work.fields += 1;
                if d.last() == Some(&w) {
                    path = d;
                }
            }
        }
        let cells: Vec<usize> = path.iter().map(|&v| g.cell(v)).collect();
        work.carry_blank(&cells)
    }

    /// Leads `tile` to vertex `target` along its purpose field, bringing a blank ahead of it at
    /// every step.
    fn place(&self, work: &mut Work, tile: TileId, target: usize) -> Result<(), Stuck> {
        let g = self.g;
        let mut at = self.vertex_of(work, tile)?;
        if at == target {
            return Ok(());
        }
        // A dead-end goal gets its blank first and keeps it until the leader arrives.
        let dead_end = g.neighbors(target).filter(|&u| self.open(u)).count() <= 1;
        let mut reserved = Vec::new();
        if dead_end {
            self.bring_blank(work, target, &[at])?;
            reserved.push(target);
        }
        let board = &work.board;
        let leader_cell = g.cell(at);
        let crf = self.crf;
        let occupied = |c: usize| c != leader_cell && matches!(board.cell(c), Cell::Tile(_));
        let cost = |a: usize, b: usize| crf_cost(crf, occupied(a), occupied(b));
        let field = self
            .field(|v| self.open(v), cost, at, target)
            .ok_or(Stuck::Blocked(Blocked::NoPathHome { tile }))?;
        work.fields += 1;
        let path: Vec<usize> = field
            .descent(g.cell(at))
            .into_iter()
            .filter_map(|c| g.vertex(c))
            .collect();
        if path.last() != Some(&target) {
            return Err(Stuck::Blocked(Blocked::FieldMissesHome { tile }));
        }
        for &next in &path[1..] {
            let mut avoid = reserved.clone();
            avoid.retain(|&r| r != next);
            avoid.push(at);
            self.bring_blank(work, next, &avoid)?;
            work.slide(g.cell(at), g.cell(next))?;
            at = next;
        }
        Ok(())
    }
}

/// The vertex deepest inside the region: farthest (breadth first) from every vertex with an
/// open side missing.
fn root(g: &OpenCells) -> usize {
    let n = g.len();
    let mut depth = vec![usize::MAX; n];
    let mut queue = std::collections::VecDeque::new();
    for (v, d) in depth.iter_mut().enumerate() {
        if g.degree(v) < 4 {
            *d = 0;
            queue.push_back(v);
        }
    }
    while let Some(x) = queue.pop_front() {
        for y in g.neighbors(x) {
            if depth[y] == usize::MAX {
                depth[y] = depth[x] + 1;
                queue.push_back(y);
            }
        }
    }
    (0..n)
        .max_by_key(|&v| (depth[v], std::cmp::Reverse(v)))
        .unwrap_or(0)
}

/// True when freezing vertex `v` of `g` leaves the vertices not `frozen` (but `v`) connected.
/// `O(V)`.
pub fn still_connected(g: &OpenCells, frozen: &[bool], v: usize) -> bool {
    let open = |u: usize| u != v && !frozen[u];
    let Some(start) = (0..g.len()).find(|&u| open(u)) else {
        return true;
    };
    let dist = g.distances(start, open);
    (0..g.len()).all(|u| !open(u) || dist[u] != usize::MAX)
}

/// The order in which goal cells are filled: deepest first, in decreasing breadth-first
/// distance from the [`root`], so that the open cells are always those nearer the root (plus
/// any skipped) and stay connected. `O(V log V)`.
pub fn peel_order(g: &OpenCells) -> Vec<usize> {
    let dist = g.distances(root(g), |_| true);
    let mut order: Vec<usize> = (0..g.len()).collect();
    order.sort_by_key(|&v| (std::cmp::Reverse(dist[v]), v));
    order
}

/// Runs the serialization pass on region `g` towards `goal` (contents by vertex) and returns
/// which vertices it froze (each holding its goal tile or blank). Moves are recorded with
/// [`Phase::Serial`].
pub fn peel(work: &mut Work, g: &OpenCells, goal: &[Cell], crf: f64) -> Vec<bool> {
    let cols = g.board_cols();
    let cells = g.cells();
    let bounds = Rect {
        r0: cells.iter().map(|c| c / cols).min().unwrap_or(0),
        c0: cells.iter().map(|c| c % cols).min().unwrap_or(0),
        rows: cells.iter().map(|c| c / cols).max().unwrap_or(0) + 1
            - cells.iter().map(|c| c / cols).min().unwrap_or(0),
        cols: cells.iter().map(|c| c % cols).max().unwrap_or(0) + 1
            - cells.iter().map(|c| c % cols).min().unwrap_or(0),
    };
    let mut p = Peel {
        g,
        frozen: vec![false; g.len()],
        crf,
        bounds,
    };
    let order = peel_order(g);
    let phase = work.phase;
    work.phase = Phase::Serial;
    let is_blank = |work: &Work, v: usize| work.board.cell(g.cell(v)) == Cell::Blank;
    let mut open_blanks = (0..g.len()).filter(|&v| is_blank(work, v)).count();
    let keep = open_blanks.min(2);
    for v in order {
        if !p.may_freeze(v) {
            continue;
        }
        let mark = work.mark();
        let Cell::Tile(t) = goal[v] else {
            // A goal blank: bring a blank and keep it there, while others remain for routing.
            if open_blanks <= keep {
                continue;
            }
            match p.bring_blank(work, v, &[]) {
                Ok(()) => {
                    p.frozen[v] = true;
                    open_blanks -= 1;
                }
                Err(_) => work.undo_since(mark),
            }
            continue;
        };
        if let Ok(()) = p.place(work, t, v) {
            p.frozen[v] = true;
        } else {
            work.undo_since(mark);
            // The field's route was blocked (blanks behind the leader in a corridor, say):
            // the exact mover on the unfrozen cells knows whether and how the tile gets home.
            let open = OpenCells::new(
                work.board.rows(),
                work.board.cols(),
                (0..g.len())
                    .filter(|&u| !p.frozen[u])
                    .map(|u| g.cell(u))
                    .collect(),
            );
            let target = open.vertex(g.cell(v)).expect("v is open");
            match move_tile(work, &open, t, target) {
                Ok(()) => p.frozen[v] = true,
                Err(_) => work.undo_since(mark),
            }
        }
    }
    work.phase = phase;
    p.frozen
}
