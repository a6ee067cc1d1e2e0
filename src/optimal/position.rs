//! The search's view of a board: one byte per open cell, tile positions and blank cells.

use super::geometry::Geometry;
use crate::puzzle::{Board, Cell, Dir, Move, TileId};

/// A position on a [`Geometry`]: `cells[c]` is 0 for a blank, `t + 1` for tile `t`.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Position {
    /// Content of each open cell.
    pub cells: Vec<u8>,
    /// Open cell of each tile.
    pub pos: Vec<u8>,
    /// Open cells of the blanks.
    pub blanks: Vec<u8>,
}

/// Most tiles a search board may have (codes `1..=254`).
pub const MAX_TILES: usize = 254;

impl Position {
    /// The position of `board` on `geometry` (its walls), or `None` with more than
    /// [`MAX_TILES`] tiles.
    pub fn of(geometry: &Geometry, board: &Board, tiles: usize) -> Option<Position> {
        if tiles > MAX_TILES {
            return None;
        }
        let mut cells = vec![0u8; geometry.len()];
        let mut pos = vec![0u8; tiles];
        let mut blanks = Vec::new();
        for (i, c) in cells.iter_mut().enumerate() {
            match board.cell(geometry.board_cell(i)) {
                Cell::Tile(t) => {
                    *c = t as u8 + 1;
                    pos[t as usize] = i as u8;
                }
                Cell::Blank => blanks.push(i as u8),
                Cell::Wall => return None,
            }
        }
        Some(Position { cells, pos, blanks })
    }

    /// Slides the tile on open cell `from` into the blank `to` (they must be neighbours).
    #[inline]
    pub fn slide(&mut self, from: u8, to: u8) {
        let code = self.cells[from as usize];
        debug_assert!(code != 0 && self.cells[to as usize] == 0);
        self.cells[to as usize] = code;
        self.cells[from as usize] = 0;
        self.pos[code as usize - 1] = to;
        let b = self
            .blanks
            .iter()
            .position(|&b| b == to)
            .expect("the destination is a blank");
        self.blanks[b] = from;
    }

    /// The board's moves for a path of slides `(from, to)` made from this position.
    pub fn moves(&self, geometry: &Geometry, path: &[(u8, u8)]) -> Vec<Move> {
        let mut p = self.clone();
        path.iter()
            .map(|&(from, to)| {
                let tile = TileId::from(p.cells[from as usize]) - 1;
                let dir = Dir::between(
                    geometry.board_cell(from as usize),
                    geometry.board_cell(to as usize),
                    geometry.cols(),
                )
                .expect("slides are between neighbours");
                p.slide(from, to);
                Move { tile, dir }
            })
            .collect()
    }
}
