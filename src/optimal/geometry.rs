//! The open cells of a board as a compact graph: the index space of pattern databases and
//! the cells of the search states.

use std::collections::VecDeque;

use crate::puzzle::{Board, Cell, Dir};

/// Most open cells a search board may have (cell indices and tile codes are bytes).
pub const MAX_OPEN: usize = 255;

/// Marks a board cell that is a wall.
const WALL: u8 = u8::MAX;

/// The open (non-wall) cells of an R×C board, numbered `0..n` row-major, with their
/// neighbours and all shortest-path distances between them.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Geometry {
    rows: usize,
    cols: usize,
    /// Board cell of each open cell.
    cells: Vec<usize>,
    /// Open index of each board cell, [`WALL`] for walls.
    index: Vec<u8>,
    /// Neighbours of each open cell: the neighbouring open cell and the direction a tile
    /// slides to get from this cell to that one.
    neighbors: Vec<Vec<(u8, Dir)>>,
    /// `dist[a * n + b]`: moves a lone tile needs from `a` to `b` (`u16::MAX`: unreachable).
    dist: Vec<u16>,
}

impl Geometry {
    /// The geometry of `board`'s walls, or `None` when it has more than [`MAX_OPEN`] open
    /// cells. `O(n²)` for the distances.
    pub fn of(board: &Board) -> Option<Geometry> {
        let (rows, cols) = (board.rows(), board.cols());
        let cells: Vec<usize> = (0..rows * cols)
            .filter(|&c| board.cell(c) != Cell::Wall)
            .collect();
        if cells.len() > MAX_OPEN {
            return None;
        }
        let mut index = vec![WALL; rows * cols];
        for (i, &c) in cells.iter().enumerate() {
            index[c] = i as u8;
        }
        let neighbors: Vec<Vec<(u8, Dir)>> = cells
            .iter()
            .map(|&c| {
                Dir::ALL
                    .iter()
                    .filter_map(|&d| {
                        let m = board.neighbor(c, d)?;
                        (index[m] != WALL).then_some((index[m], d))
                    })
                    .collect()
            })
            .collect();
        let n = cells.len();
        let mut dist = vec![u16::MAX; n * n];
        let mut queue = VecDeque::new();
        for a in 0..n {
            let row = &mut dist[a * n..(a + 1) * n];
            row[a] = 0;
            queue.push_back(a);
            while let Some(x) = queue.pop_front() {
                for &(y, _) in &neighbors[x] {
                    let y = y as usize;
                    if row[y] == u16::MAX {
                        row[y] = row[x] + 1;
                        queue.push_back(y);
                    }
                }
            }
        }
        Some(Geometry {
            rows,
            cols,
            cells,
            index,
            neighbors,
            dist,
        })
    }

    /// Rows of the board.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Columns of the board.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Number of open cells.
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// True when there is no open cell.
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// The board cell (row-major) of open cell `i`.
    pub fn board_cell(&self, i: usize) -> usize {
        self.cells[i]
    }

    /// The open index of board cell `c`, `None` for a wall.
    pub fn open_index(&self, c: usize) -> Option<usize> {
        let i = self.index[c];
        (i != WALL).then_some(i as usize)
    }

    /// The wall cells (row-major board indices).
    pub fn walls(&self) -> Vec<usize> {
        (0..self.rows * self.cols)
            .filter(|&c| self.index[c] == WALL)
            .collect()
    }

    /// Neighbours of open cell `i` and the direction a tile slides from `i` to each.
    pub fn neighbors(&self, i: usize) -> &[(u8, Dir)] {
        &self.neighbors[i]
    }

    /// Moves a lone tile needs from open cell `a` to open cell `b`, `None` when walls separate
    /// them.
    pub fn distance(&self, a: usize, b: usize) -> Option<usize> {
        let d = self.dist[a * self.cells.len() + b];
        (d != u16::MAX).then_some(d as usize)
    }

    /// True when every cell of the bounding rectangle is open (so distances are Manhattan's).
    pub fn is_open_rectangle(&self) -> bool {
        self.cells.len() == self.rows * self.cols
    }

    /// The reflection about the main diagonal as a map of open cells, when the board is square
    /// and its walls are symmetric.
    pub fn transpose(&self) -> Option<Vec<u8>> {
        if self.rows != self.cols {
            return None;
        }
        let n = self.cols;
        self.cells
            .iter()
            .map(|&c| {
                let t = (c % n) * n + c / n;
                let i = self.index[t];
                (i != WALL).then_some(i)
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::puzzle::Puzzle;

    #[test]
    fn walls_are_not_cells_and_detours_count() {
        // . 1 2
        // 3 # 4
        // 5 6 7
        let p = Puzzle::parse(". 1 2\n3 # 4\n5 6 7\n", "g").unwrap();
        let g = Geometry::of(&p.start).unwrap();
        assert_eq!(g.len(), 8);
        assert_eq!(g.open_index(4), None);
        assert_eq!(g.walls(), vec![4]);
        // Top middle to bottom middle: around the wall, 4 moves (Manhattan says 2).
        let (a, b) = (g.open_index(1).unwrap(), g.open_index(7).unwrap());
        assert_eq!(g.distance(a, b), Some(4));
        assert!(!g.is_open_rectangle());
        // Symmetric walls: the transpose maps open cells to open cells.
        let t = g.transpose().unwrap();
        assert_eq!(g.board_cell(t[g.open_index(1).unwrap()] as usize), 3);
    }

    #[test]
    fn asymmetric_walls_have_no_transpose() {
        let p = Puzzle::parse("1 #\n2 .\n", "g").unwrap();
        assert!(Geometry::of(&p.start).unwrap().transpose().is_none());
        let p = Puzzle::parse("1 2 3\n4 5 .\n", "g").unwrap();
        assert!(Geometry::of(&p.start).unwrap().transpose().is_none());
    }
}
