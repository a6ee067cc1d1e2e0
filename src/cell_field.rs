//! Harmonic fields on board cells: the purpose field of a tile and the routing field of a
//! blank are both a DHPF on a window of the board with some cells left out.

use std::cell::RefCell;
use std::rc::Rc;

use ahash::AHashMap;

use crate::field::{PairSolver, descent_path};
use crate::graph::Grid;
use crate::puzzle::geometry::Rect;
use crate::puzzle::geometry::flood_fill;
use crate::puzzle::{Board, Cell, Puzzle, TileId};

/// A source/sink field over the cells of a window that a predicate allows, restricted to the
/// source's connected part.
#[derive(Debug, Clone)]
pub struct CellField {
    rect: Rect,
    board_cols: usize,
    grid: Grid,
    potentials: Vec<f64>,
    sink: usize,
}

impl CellField {
    /// The field with `source` at 1 and `sink` at 0 on the cells of `rect` where `allowed`
    /// holds, edge costs from `cost(a, b)` (board cells). `None` when the sink cannot be
    /// reached from the source inside the window.
    ///
    /// # Complexity
    /// `O(window)` to build the graph plus one factorization and solve (dense below 48 cells).
    pub fn new(
        rect: Rect,
        board_cols: usize,
        allowed: impl Fn(usize) -> bool,
        mut cost: impl FnMut(usize, usize) -> f64,
        source: usize,
        sink: usize,
    ) -> Option<CellField> {
        if source == sink || !rect.contains(source, board_cols) || !rect.contains(sink, board_cols)
        {
            return None;
        }
        let local = |cell: usize| rect.local(cell, board_cols);
        let global = |local: usize| rect.global(local, board_cols);
        // Flood fill from the source: the field lives on its connected part only.
        let reach = flood_fill(rect, board_cols, source, |c| c == sink || allowed(c));
        if !reach[local(sink)] {
            return None;
        }
        let grid = Grid::new(
            rect.rows,
            rect.cols,
            |x| reach[x],
            |a, b| cost(global(a), global(b)),
        )
        .ok()?;
        let (s, t) = (grid.vertex(local(source))?, grid.vertex(local(sink))?);
        let field = PairSolver::new(&grid.graph).ok()?.field(s, t).ok()?;
        Some(CellField {
            rect,
            board_cols,
            grid,
            potentials: field.field.potentials,
            sink: t,
        })
    }

    fn local(&self, cell: usize) -> usize {
        self.rect.local(cell, self.board_cols)
    }

    fn global(&self, local: usize) -> usize {
        self.rect.global(local, self.board_cols)
    }

    /// The potential of a board cell, `None` outside the field.
    pub fn potential(&self, cell: usize) -> Option<f64> {
        if !self.rect.contains(cell, self.board_cols) {
            return None;
        }
        self.grid
            .vertex(self.local(cell))
            .map(|v| self.potentials[v])
    }

    /// The flow from cell `a` to the adjacent cell `b`, `None` unless both are in the field.
    pub fn flow(&self, a: usize, b: usize) -> Option<f64> {
        let (va, vb) = (
            self.grid.vertex(self.local(a))?,
            self.grid.vertex(self.local(b))?,
        );
        let e = self.grid.graph.find_edge(va, vb)?;
        Some((self.potentials[va] - self.potentials[vb]) / self.grid.graph.edge(e).cost)
    }

    /// Total positive outflow from `a` (the denominator that turns a flow into a share).
    pub fn outflow(&self, a: usize) -> f64 {
        let Some(va) = self.grid.vertex(self.local(a)) else {
            return 0.0;
        };
        self.grid
            .graph
            .neighbors(va)
            .map(|nb| ((self.potentials[va] - self.potentials[nb.vertex]) / nb.cost).max(0.0))
            .sum()
    }

    /// Board cells along the largest positive outflow from `from` to the sink. Props. 3–4:
    /// strictly descending, no repeats.
    pub fn descent(&self, from: usize) -> Vec<usize> {
        let Some(v) = self.grid.vertex(self.local(from)) else {
            return vec![from];
        };
        let f = crate::field::Field {
            potentials: self.potentials.clone(),
        };
        descent_path(&self.grid.graph, &f, v, |x| x == self.sink)
            .into_iter()
            .map(|x| self.global(self.grid.cell(x)))
            .collect()
    }
}

/// Edge cost of the conflict-resolving field (the paper's CRF as a cost): an edge into or out
/// of a cell held by another tile costs `1 + weight` instead of 1, half for each end.
pub fn crf_cost(weight: f64, occupied_a: bool, occupied_b: bool) -> f64 {
    1.0 + weight * 0.5 * f64::from(u8::from(occupied_a) + u8::from(occupied_b))
}

/// Edge cost of a blank's routing field: entering a cell held by a tile costs 1 (one move),
/// passing another blank costs 1/4 (no move, only a choice of blank), half for each end.
pub fn blank_cost(blank_a: bool, blank_b: bool) -> f64 {
    let entry = |blank: bool| if blank { 0.25 } else { 1.0 };
    0.5 * (entry(blank_a) + entry(blank_b))
}

/// The cost model of a field on board cells: which edge costs follow from a cell's mark.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CostModel {
    /// A leader's purpose field; a cell is marked when another tile holds it ([`crf_cost`]).
    Crf(f64),
    /// A blank's routing field; a cell is marked when it is blank ([`blank_cost`]).
    Blank,
}

impl CostModel {
    /// The edge cost between two cells with marks `a` and `b`.
    pub fn cost(self, a: bool, b: bool) -> f64 {
        match self {
            CostModel::Crf(w) => crf_cost(w, a, b),
            CostModel::Blank => blank_cost(a, b),
        }
    }

    fn key(self) -> u64 {
        match self {
            CostModel::Crf(w) => w.to_bits() & !1,
            CostModel::Blank => 1,
        }
    }
}

/// Windows up to this many cells are small enough to remember their fields by content.
pub const MEMO_CELLS: usize = 64;

/// Everything a field on a small window depends on: its shape, source, sink, which cells are
/// in it and which are marked. Two equal keys give the same field, so its descent is solved
/// once and then recalled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
struct WindowKey {
    model: u64,
    shape: [u8; 4],
    allowed: u64,
    marked: u64,
}

/// Recalled downhill maps, per thread; cleared when it grows past its cap.
struct Memo {
    maps: AHashMap<WindowKey, Option<Rc<[u16]>>>,
}

const MEMO_CAP: usize = 1 << 17;

thread_local! {
    static MEMO: RefCell<Memo> = RefCell::new(Memo { maps: AHashMap::new() });
}

/// How many fields were solved and how many recalled.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FieldCount {
    /// Fields solved (a factorization and a solve).
    pub solved: usize,
    /// Fields recalled from an identical earlier window.
    pub recalled: usize,
}

/// What a planner needs of a field on a window: for every cell, its downhill neighbours (those
/// its positive flow goes to), largest flow first. Following the first is the field's descent
/// (Props. 3–4: strictly descending, so any downhill walk ends at the sink).
#[derive(Debug, Clone)]
pub struct Downhill {
    window: Rect,
    board_cols: usize,
    /// Per local cell: bits 0–2 the number of downhill neighbours, then 2 bits per neighbour
    /// (0 up, 1 left, 2 right, 3 down), largest flow first.
    order: Rc<[u16]>,
    sink: usize,
}

impl Downhill {
    fn from_field(field: &CellField, window: Rect, board_cols: usize, sink: usize) -> Downhill {
        let order = (0..window.area())
            .map(|k| {
                let cell = window.global(k, board_cols);
                let (r, c) = (k / window.cols, k % window.cols);
                let steps = [
                    (r > 0).then(|| cell - board_cols),
                    (c > 0).then(|| cell - 1),
                    (c + 1 < window.cols).then(|| cell + 1),
                    (r + 1 < window.rows).then(|| cell + board_cols),
                ];
                let mut down: Vec<(f64, u16)> = steps
                    .iter()
                    .enumerate()
                    .filter_map(|(d, n)| Some((field.flow(cell, (*n)?)?, d as u16)))
                    .filter(|&(f, _)| f > 0.0)
                    .collect();
                down.sort_by(|x, y| y.0.total_cmp(&x.0));
                down.iter()
                    .enumerate()
                    .fold(down.len() as u16, |acc, (i, &(_, d))| {
                        acc | d << (3 + 2 * i)
                    })
            })
            .collect();
        Downhill {
            window,
            board_cols,
            order,
            sink,
        }
    }

    /// The downhill neighbours of a board cell of the window, largest flow first.
    pub fn downhill(&self, cell: usize) -> impl Iterator<Item = usize> + '_ {
        let code = self.order[self.window.local(cell, self.board_cols)];
        let cols = self.board_cols;
        (0..(code & 7) as usize).map(move |i| match (code >> (3 + 2 * i)) & 3 {
            0 => cell - cols,
            1 => cell - 1,
            2 => cell + 1,
            _ => cell + cols,
        })
    }

    /// The descent from `from`: board cells along the largest positive outflow, ending at the
    /// sink (or where no flow leaves, which only a cell carrying no flow does).
    pub fn descent(&self, from: usize) -> Vec<usize> {
        let mut path = vec![from];
        let mut at = from;
        while at != self.sink {
            match self.downhill(at).next() {
                Some(next) => {
                    path.push(next);
                    at = next;
                }
                None => break,
            }
        }
        path
    }

    /// True when the descent from `from` ends at the sink. `O(path)`, no allocation.
    pub fn reaches(&self, from: usize) -> bool {
        let mut at = from;
        for _ in 0..self.order.len() {
            if at == self.sink {
                return true;
            }
            match self.downhill(at).next() {
                Some(next) => at = next,
                None => return false,
            }
        }
        at == self.sink
    }

    /// The field's sink.
    pub fn sink(&self) -> usize {
        self.sink
    }
}

/// The downhill map of the field from `source` to `sink` on the cells of `window` where
/// `allowed` holds, edge costs from `model` and the marks `marked(cell)`. `None` when the sink
/// cannot be reached from the source inside the window.
///
/// A window of at most [`MEMO_CELLS`] cells is keyed by its content: a field seen before on
/// this thread is recalled instead of solved (the same numbers give the same field).
///
/// # Complexity
/// Recalled: `O(window)` to build the key. Solved: as [`CellField::new`].
pub fn window_field(
    window: Rect,
    board_cols: usize,
    allowed: impl Fn(usize) -> bool,
    marked: impl Fn(usize) -> bool,
    model: CostModel,
    (source, sink): (usize, usize),
    count: &mut FieldCount,
) -> Option<Downhill> {
    if source == sink || !window.contains(source, board_cols) || !window.contains(sink, board_cols)
    {
        return None;
    }
    let solve = |count: &mut FieldCount| {
        count.solved += 1;
        let field = CellField::new(
            window,
            board_cols,
            |c| c == source || allowed(c),
            |a, b| model.cost(marked(a), marked(b)),
            source,
            sink,
        )?;
        Some(Downhill::from_field(&field, window, board_cols, sink))
    };
    if window.area() > MEMO_CELLS {
        return solve(count);
    }
    let (mut allowed_bits, mut marked_bits) = (0u64, 0u64);
    for k in 0..window.area() {
        let cell = window.global(k, board_cols);
        if cell == source || cell == sink || allowed(cell) {
            allowed_bits |= 1 << k;
            if marked(cell) {
                marked_bits |= 1 << k;
            }
        }
    }
    let key = WindowKey {
        model: model.key(),
        shape: [
            window.rows as u8,
            window.cols as u8,
            window.local(source, board_cols) as u8,
            window.local(sink, board_cols) as u8,
        ],
        allowed: allowed_bits,
        marked: marked_bits,
    };
    let rebuild = |order: Rc<[u16]>| Downhill {
        window,
        board_cols,
        order,
        sink,
    };
    if let Some(found) = MEMO.with(|m| m.borrow().maps.get(&key).cloned()) {
        count.recalled += 1;
        return found.map(rebuild);
    }
    let map = solve(count);
    MEMO.with(|m| {
        let mut m = m.borrow_mut();
        if m.maps.len() >= MEMO_CAP {
            m.maps.clear();
        }
        m.maps.insert(key, map.as_ref().map(|d| d.order.clone()));
    });
    map
}

/// The descent path (board cells from `source` to `sink`) of [`window_field`]'s field; `None`
/// when there is no field or its descent does not reach the sink.
pub fn window_descent(
    window: Rect,
    board_cols: usize,
    allowed: impl Fn(usize) -> bool,
    marked: impl Fn(usize) -> bool,
    model: CostModel,
    ends: (usize, usize),
    count: &mut FieldCount,
) -> Option<Vec<usize>> {
    let map = window_field(window, board_cols, allowed, marked, model, ends, count)?;
    map.reaches(ends.0).then(|| map.descent(ends.0))
}

/// The purpose field of `tile` on `board` "as if alone in the workspace", for the heat map: a
/// DHPF on the open (non-wall) cells, unit costs, the tile's cell at 1 and its goal cell at 0.
/// One entry per board cell, `None` outside the field (walls, cells not connected to the
/// tile). `None` altogether when the tile is on its goal already or cannot reach it.
///
/// # Complexity
/// One field on the whole board.
pub fn heat_map(puzzle: &Puzzle, board: &Board, tile: TileId) -> Option<Vec<Option<f64>>> {
    let source = board.position(tile)?;
    let sink = puzzle.goal.position(tile)?;
    let field = CellField::new(
        Rect::board(board.rows(), board.cols()),
        board.cols(),
        |cell| board.cell(cell) != Cell::Wall,
        |_, _| 1.0,
        source,
        sink,
    )?;
    Some(
        (0..board.cells().len())
            .map(|cell| field.potential(cell))
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn descent_goes_around_excluded_cells() {
        // 3×3 board, centre excluded: from the top-left corner to the bottom-right one.
        let rect = Rect {
            r0: 0,
            c0: 0,
            rows: 3,
            cols: 3,
        };
        let f = CellField::new(rect, 3, |c| c != 4, |_, _| 1.0, 0, 8).unwrap();
        let path = f.descent(0);
        assert_eq!(path.first(), Some(&0));
        assert_eq!(path.last(), Some(&8));
        assert_eq!(path.len(), 5);
        assert!(!path.contains(&4));
        assert!(f.potential(4).is_none());
    }

    #[test]
    fn recalled_descent_equals_solved_descent() {
        // 4×4 board, the centre-left cell held by another tile (marked) and one cell blocked.
        let window = Rect::board(4, 4);
        let allowed = |c: usize| c != 6;
        let marked = |c: usize| c == 5;
        let mut count = FieldCount::default();
        let model = CostModel::Crf(2.0);
        let first = window_descent(window, 4, allowed, marked, model, (0, 15), &mut count);
        let again = window_descent(window, 4, allowed, marked, model, (0, 15), &mut count);
        let field = CellField::new(
            window,
            4,
            allowed,
            |a, b| model.cost(marked(a), marked(b)),
            0,
            15,
        )
        .unwrap();
        let direct = Some(field.descent(0));
        assert_eq!(first, direct);
        assert_eq!(again, direct);
        assert!(count.recalled >= 1);
        let path = first.unwrap();
        assert_eq!((path[0], *path.last().unwrap()), (0, 15));
        assert!(!path.contains(&6));
    }

    #[test]
    fn crf_costs() {
        assert_eq!(crf_cost(2.0, false, false), 1.0);
        assert_eq!(crf_cost(2.0, true, false), 2.0);
        assert_eq!(crf_cost(2.0, true, true), 3.0);
        assert_eq!(blank_cost(true, true), 0.25);
    }

    #[test]
    fn unreachable_sink_gives_none() {
        let rect = Rect {
            r0: 0,
            c0: 0,
            rows: 1,
            cols: 3,
        };
        assert!(CellField::new(rect, 3, |c| c != 1, |_, _| 1.0, 0, 2).is_none());
    }
}
