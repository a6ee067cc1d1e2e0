//! The open cells of a board as a compact graph: the index space of pattern databases and
//! the cells of the search states.

use crate::cells::OpenCells;
use crate::puzzle::{Board, Dir};

/// Most open cells a search board may have (cell indices and tile codes are bytes).
pub const MAX_OPEN: usize = 255;

/// The open (non-wall) cells of an R×C board, numbered `0..n` row-major, with their
/// neighbours and all shortest-path distances between them.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Geometry {
    rows: usize,
    cols: usize,
    /// The open cells (the one open-cell index; its vertices are the open indices here).
    open: OpenCells,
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
        let open = OpenCells::of_open(board);
        if open.len() > MAX_OPEN {
            return None;
        }
        // The search's own neighbour lists, in its move order (`Dir::ALL`).
        let neighbors: Vec<Vec<(u8, Dir)>> = (0..open.len())
            .map(|i| {
                let c = open.cell(i);
                Dir::ALL
                    .iter()
                    .filter_map(|&d| {
                        let m = board.neighbor(c, d)?;
                        open.vertex(m).map(|k| (k as u8, d))
                    })
                    .collect()
            })
            .collect();
        let n = open.len();
        // At most 255 cells: every distance fits u16, unreachable stays u16::MAX.
        let dist: Vec<u16> = (0..n)
            .flat_map(|a| open.distances_from(a))
            .map(|d| u16::try_from(d).unwrap_or(u16::MAX))
            .collect();
        Some(Geometry {
            rows,
            cols,
            open,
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
        self.open.len()
    }

    /// True when there is no open cell.
    pub fn is_empty(&self) -> bool {
        self.open.is_empty()
    }

    /// The board cell (row-major) of open cell `i`.
    pub fn board_cell(&self, i: usize) -> usize {
        self.open.cell(i)
    }

    /// The open index of board cell `c`, `None` for a wall.
    pub fn open_index(&self, c: usize) -> Option<usize> {
        self.open.vertex(c)
    }

    /// The wall cells (row-major board indices).
    pub fn walls(&self) -> Vec<usize> {
        (0..self.rows * self.cols)
            .filter(|&c| self.open.vertex(c).is_none())
            .collect()
    }

    /// Neighbours of open cell `i` and the direction a tile slides from `i` to each.
    pub fn neighbors(&self, i: usize) -> &[(u8, Dir)] {
        &self.neighbors[i]
    }

    /// Moves a lone tile needs from open cell `a` to open cell `b`, `None` when walls separate
    /// them.
    pub fn distance(&self, a: usize, b: usize) -> Option<usize> {
        let d = self.dist[a * self.open.len() + b];
        (d != u16::MAX).then_some(d as usize)
    }

    /// True when every cell of the bounding rectangle is open (so distances are Manhattan's).
    pub fn is_open_rectangle(&self) -> bool {
        self.open.len() == self.rows * self.cols
    }

    /// The reflection about the main diagonal as a map of open cells, when the board is square
    /// and its walls are symmetric.
    pub fn transpose(&self) -> Option<Vec<u8>> {
        if self.rows != self.cols {
            return None;
        }
        let n = self.cols;
        self.open
            .cells()
            .iter()
            .map(|&c| {
                let t = (c % n) * n + c / n;
                self.open.vertex(t).map(|i| i as u8)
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
