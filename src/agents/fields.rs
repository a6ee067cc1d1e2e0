//! Harmonic fields on board cells: the purpose field of a tile and the routing field of a
//! blank are both a DHPF on a window of the board with some cells left out.

use crate::field::{PairSolver, descent_path};
use crate::graph::Grid;

/// A rectangle of board cells.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rect {
    /// First row.
    pub r0: usize,
    /// First column.
    pub c0: usize,
    /// Number of rows.
    pub rows: usize,
    /// Number of columns.
    pub cols: usize,
}

impl Rect {
    /// True when the board cell `cell` (on a board `board_cols` wide) lies inside.
    pub fn contains(&self, cell: usize, board_cols: usize) -> bool {
        let (r, c) = (cell / board_cols, cell % board_cols);
        r >= self.r0 && r < self.r0 + self.rows && c >= self.c0 && c < self.c0 + self.cols
    }

    /// The board cells inside, row-major.
    pub fn cells(&self, board_cols: usize) -> Vec<usize> {
        let mut out = Vec::with_capacity(self.rows * self.cols);
        for r in self.r0..self.r0 + self.rows {
            for c in self.c0..self.c0 + self.cols {
                out.push(r * board_cols + c);
            }
        }
        out
    }

    /// The smallest rectangle holding both cells, grown by `margin` on every side and clipped
    /// to `bounds`.
    pub fn around(a: usize, b: usize, margin: usize, bounds: Rect, board_cols: usize) -> Rect {
        let (ra, ca, rb, cb) = (
            a / board_cols,
            a % board_cols,
            b / board_cols,
            b % board_cols,
        );
        let r0 = ra.min(rb).saturating_sub(margin).max(bounds.r0);
        let c0 = ca.min(cb).saturating_sub(margin).max(bounds.c0);
        let r1 = (ra.max(rb) + margin).min(bounds.r0 + bounds.rows - 1);
        let c1 = (ca.max(cb) + margin).min(bounds.c0 + bounds.cols - 1);
        Rect {
            r0,
            c0,
            rows: r1 + 1 - r0,
            cols: c1 + 1 - c0,
        }
    }
}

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
        let global =
            |local: usize| (rect.r0 + local / rect.cols) * board_cols + rect.c0 + local % rect.cols;
        let local =
            |cell: usize| (cell / board_cols - rect.r0) * rect.cols + (cell % board_cols - rect.c0);
        // Flood fill from the source: the field lives on its connected part only.
        let n = rect.rows * rect.cols;
        let mut reach = vec![false; n];
        let mut stack = vec![local(source)];
        reach[local(source)] = true;
        while let Some(x) = stack.pop() {
            let (r, c) = (x / rect.cols, x % rect.cols);
            let mut visit = |y: usize| {
                if !reach[y] && (y == local(sink) || allowed(global(y))) {
                    reach[y] = true;
                    stack.push(y);
                }
            };
            if r > 0 {
                visit(x - rect.cols);
            }
            if r + 1 < rect.rows {
                visit(x + rect.cols);
            }
            if c > 0 {
                visit(x - 1);
            }
            if c + 1 < rect.cols {
                visit(x + 1);
            }
        }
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
        (cell / self.board_cols - self.rect.r0) * self.rect.cols
            + (cell % self.board_cols - self.rect.c0)
    }

    fn global(&self, local: usize) -> usize {
        (self.rect.r0 + local / self.rect.cols) * self.board_cols
            + self.rect.c0
            + local % self.rect.cols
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
    fn unreachable_sink_gives_none() {
        let rect = Rect {
            r0: 0,
            c0: 0,
            rows: 1,
            cols: 3,
        };
        assert!(CellField::new(rect, 3, |c| c != 1, |_, _| 1.0, 0, 2).is_none());
    }

    #[test]
    fn window_around_is_clipped() {
        let bounds = Rect {
            r0: 1,
            c0: 0,
            rows: 3,
            cols: 4,
        };
        let w = Rect::around(5, 6, 2, bounds, 4);
        assert_eq!(w, bounds);
        assert!(w.contains(9, 4) && !w.contains(1, 4));
    }
}
