//! Board geometry: rectangles of cells, the open rectangle of a board, and the one flood fill
//! over board cells (connected regions).

use super::board::{Board, Cell};

/// A rectangle of board cells: rows `r0..r0 + rows`, columns `c0..c0 + cols`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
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
    /// The whole of a `rows × cols` board.
    pub fn board(rows: usize, cols: usize) -> Rect {
        Rect {
            r0: 0,
            c0: 0,
            rows,
            cols,
        }
    }

    /// Number of cells inside.
    pub fn area(&self) -> usize {
        self.rows * self.cols
    }

    /// True when the board cell `cell` (on a board `board_cols` wide) lies inside.
    pub fn contains(&self, cell: usize, board_cols: usize) -> bool {
        let (r, c) = (cell / board_cols, cell % board_cols);
        r >= self.r0 && r < self.r0 + self.rows && c >= self.c0 && c < self.c0 + self.cols
    }

    /// The index inside the rectangle (row-major) of a board cell that lies inside.
    pub fn local(&self, cell: usize, board_cols: usize) -> usize {
        (cell / board_cols - self.r0) * self.cols + (cell % board_cols - self.c0)
    }

    /// The board cell of the index `local` inside the rectangle.
    pub fn global(&self, local: usize, board_cols: usize) -> usize {
        (self.r0 + local / self.cols) * board_cols + self.c0 + local % self.cols
    }

    /// The board cells inside, row-major.
    pub fn cells(&self, board_cols: usize) -> Vec<usize> {
        (0..self.area())
            .map(|k| self.global(k, board_cols))
            .collect()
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

/// Manhattan distance between two cells of a board `board_cols` wide.
pub fn manhattan(a: usize, b: usize, board_cols: usize) -> usize {
    (a / board_cols).abs_diff(b / board_cols) + (a % board_cols).abs_diff(b % board_cols)
}

/// The bounding box of the open (non-wall) cells when every cell inside it is open; `None`
/// for a board without open cells or with a wall inside the box. `O(cells)`.
pub fn open_rectangle(board: &Board) -> Option<Rect> {
    let cols = board.cols();
    let (mut r0, mut r1, mut c0, mut c1, mut open) = (usize::MAX, 0, usize::MAX, 0, 0usize);
    for (i, &cell) in board.cells().iter().enumerate() {
        if cell != Cell::Wall {
            let (r, c) = (i / cols, i % cols);
            (r0, r1, c0, c1) = (r0.min(r), r1.max(r), c0.min(c), c1.max(c));
            open += 1;
        }
    }
    if open == 0 {
        return None;
    }
    let rect = Rect {
        r0,
        c0,
        rows: r1 - r0 + 1,
        cols: c1 - c0 + 1,
    };
    (open == rect.area()).then_some(rect)
}

/// Flood fill inside `rect` from the board cell `start` through 4-neighbours for which
/// `passable(board cell)` holds (`start` itself is always reached). The result is indexed by
/// [`Rect::local`]. `O(rect.area())`.
pub fn flood_fill(
    rect: Rect,
    board_cols: usize,
    start: usize,
    passable: impl Fn(usize) -> bool,
) -> Vec<bool> {
    let mut reach = vec![false; rect.area()];
    let first = rect.local(start, board_cols);
    reach[first] = true;
    let mut stack = vec![first];
    while let Some(x) = stack.pop() {
        let (r, c) = (x / rect.cols, x % rect.cols);
        let mut visit = |y: usize| {
            if !reach[y] && passable(rect.global(y, board_cols)) {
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
    reach
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::puzzle::Puzzle;

    #[test]
    fn open_rectangle_inside_walls() {
        let p = Puzzle::parse("# # # #\n# 1 2 #\n# 3 . #\n", "p").unwrap();
        assert_eq!(
            open_rectangle(&p.start),
            Some(Rect {
                r0: 1,
                c0: 1,
                rows: 2,
                cols: 2
            })
        );
        let holed = Puzzle::parse("1 2 3\n4 # 5\n6 7 .\n", "p").unwrap();
        assert_eq!(open_rectangle(&holed.start), None);
    }

    #[test]
    fn window_around_is_clipped_and_indices_round_trip() {
        let bounds = Rect {
            r0: 1,
            c0: 0,
            rows: 3,
            cols: 4,
        };
        let w = Rect::around(5, 6, 2, bounds, 4);
        assert_eq!(w, bounds);
        assert!(w.contains(9, 4) && !w.contains(1, 4));
        for cell in w.cells(4) {
            assert_eq!(w.global(w.local(cell, 4), 4), cell);
        }
    }

    #[test]
    fn flood_fill_stops_at_blocked_cells() {
        let rect = Rect::board(1, 4);
        assert_eq!(
            flood_fill(rect, 4, 0, |c| c != 2),
            vec![true, true, false, false]
        );
    }
}
