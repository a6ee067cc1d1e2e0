//! The eight symmetries of a rectangle (transpose, then flip rows, flip columns) applied to
//! boards and puzzles, and solutions of a transformed puzzle mapped back.
//!
//! A search that breaks ties by position (the beam's stage order, its hash order) finds a
//! different solution on each transform of a board; the shortest of several is what an
//! engine with time left keeps ([`crate::beam::search`]).

use super::{Board, Dir, Move, Puzzle};

/// One symmetry of a rectangle: `transpose` first (rows become columns), then `flip_rows`
/// (the first row becomes the last) and `flip_cols` (the first column becomes the last).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Symmetry {
    /// Swap rows and columns.
    pub transpose: bool,
    /// Reverse the order of the rows (after the transpose).
    pub flip_rows: bool,
    /// Reverse the order of the columns (after the transpose).
    pub flip_cols: bool,
}

impl Symmetry {
    /// All eight, the identity first; then the transpose and the half turn, which change a
    /// staged search's order the most.
    pub const ALL: [Symmetry; 8] = [
        Symmetry::of(false, false, false),
        Symmetry::of(true, false, false),
        Symmetry::of(false, true, true),
        Symmetry::of(true, true, true),
        Symmetry::of(false, false, true),
        Symmetry::of(false, true, false),
        Symmetry::of(true, false, true),
        Symmetry::of(true, true, false),
    ];

    const fn of(transpose: bool, flip_rows: bool, flip_cols: bool) -> Symmetry {
        Symmetry {
            transpose,
            flip_rows,
            flip_cols,
        }
    }

    /// True for the identity.
    pub fn is_identity(self) -> bool {
        self == Symmetry::default()
    }

    /// `board` transformed: the cell at `(r, c)` of the result is the cell of `board` this
    /// symmetry maps there. `O(cells)`.
    pub fn board(self, board: &Board) -> Board {
        let (rows, cols) = (board.rows(), board.cols());
        let (out_rows, out_cols) = if self.transpose {
            (cols, rows)
        } else {
            (rows, cols)
        };
        let mut cells = Vec::with_capacity(rows * cols);
        for r in 0..out_rows {
            for c in 0..out_cols {
                let r1 = if self.flip_rows { out_rows - 1 - r } else { r };
                let c1 = if self.flip_cols { out_cols - 1 - c } else { c };
                let (r0, c0) = if self.transpose { (c1, r1) } else { (r1, c1) };
                cells.push(board.cell(r0 * cols + c0));
            }
        }
        Board::new(out_rows, out_cols, cells)
    }

    /// `puzzle` transformed: start and goal boards, the same tiles and labels. `O(cells)`.
    pub fn puzzle(self, puzzle: &Puzzle) -> Puzzle {
        Puzzle {
            labels: puzzle.labels.clone(),
            start: self.board(&puzzle.start),
            goal: self.board(&puzzle.goal),
        }
    }

    /// The direction on the original board of a slide in direction `dir` on the transformed
    /// one. `O(1)`.
    pub fn dir_back(self, dir: Dir) -> Dir {
        let mut d = dir;
        if self.flip_rows && matches!(d, Dir::Up | Dir::Down) {
            d = d.opposite();
        }
        if self.flip_cols && matches!(d, Dir::Left | Dir::Right) {
            d = d.opposite();
        }
        if self.transpose {
            d = match d {
                Dir::Up => Dir::Left,
                Dir::Left => Dir::Up,
                Dir::Down => Dir::Right,
                Dir::Right => Dir::Down,
            };
        }
        d
    }

    /// Moves made on the transformed board, as moves on the original: the same tiles, each
    /// direction mapped back. `O(moves)`.
    pub fn moves_back(self, moves: &[Move]) -> Vec<Move> {
        moves
            .iter()
            .map(|m| Move {
                tile: m.tile,
                dir: self.dir_back(m.dir),
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn eight_distinct_symmetries_and_a_transpose_swaps_the_sides() {
        let p = Puzzle::parse("1 2 3 4 5\n6 7 . 9 10\n11 12 13 14 8\n", "t.txt").unwrap();
        let boards: Vec<Board> = Symmetry::ALL.iter().map(|s| s.board(&p.start)).collect();
        for (i, a) in boards.iter().enumerate() {
            for b in &boards[i + 1..] {
                assert_ne!(a, b);
            }
        }
        assert_eq!((boards[1].rows(), boards[1].cols()), (5, 3));
        assert!(Symmetry::ALL[0].is_identity());
        assert_eq!(boards[0], p.start);
        // The transpose's first row is the first column.
        let first_col: Vec<_> = (0..3).map(|r| p.start.cell(r * 5)).collect();
        assert_eq!(&boards[1].cells()[..3], &first_col[..]);
    }
}
