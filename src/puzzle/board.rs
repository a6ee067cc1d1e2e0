//! Boards, cells, moves and replay.

use std::fmt;

/// Index of a tile label in [`Puzzle::labels`](super::Puzzle::labels).
pub type TileId = u32;

/// The content of one cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Cell {
    /// A fixed wall: nothing ever enters it.
    Wall,
    /// An empty cell a neighbouring tile can slide into.
    Blank,
    /// A tile.
    Tile(TileId),
}

/// The direction a tile slides.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Dir {
    /// Row − 1.
    #[serde(rename = "U")]
    Up,
    /// Row + 1.
    #[serde(rename = "D")]
    Down,
    /// Column − 1.
    #[serde(rename = "L")]
    Left,
    /// Column + 1.
    #[serde(rename = "R")]
    Right,
}

impl Dir {
    /// All four directions.
    pub const ALL: [Dir; 4] = [Dir::Up, Dir::Down, Dir::Left, Dir::Right];

    /// The direction that undoes this one.
    #[must_use]
    pub fn opposite(self) -> Dir {
        match self {
            Dir::Up => Dir::Down,
            Dir::Down => Dir::Up,
            Dir::Left => Dir::Right,
            Dir::Right => Dir::Left,
        }
    }

    /// The letter used in move lists: `U`, `D`, `L`, `R`.
    pub fn letter(self) -> char {
        match self {
            Dir::Up => 'U',
            Dir::Down => 'D',
            Dir::Left => 'L',
            Dir::Right => 'R',
        }
    }

    /// Parses `U`, `D`, `L` or `R`.
    pub fn from_letter(c: char) -> Option<Dir> {
        match c {
            'U' => Some(Dir::Up),
            'D' => Some(Dir::Down),
            'L' => Some(Dir::Left),
            'R' => Some(Dir::Right),
            _ => None,
        }
    }

    /// The direction from `from` to the adjacent cell `to` on a board with `cols` columns.
    pub fn between(from: usize, to: usize, cols: usize) -> Option<Dir> {
        if to + cols == from {
            Some(Dir::Up)
        } else if from + cols == to {
            Some(Dir::Down)
        } else if to + 1 == from && from % cols != 0 {
            Some(Dir::Left)
        } else if from + 1 == to && to % cols != 0 {
            Some(Dir::Right)
        } else {
            None
        }
    }
}

/// One move: `tile` slides one cell in direction `dir` into a blank.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Move {
    /// The tile that slides.
    pub tile: TileId,
    /// Where it slides.
    pub dir: Dir,
}

impl Move {
    /// The move that undoes this one.
    #[must_use]
    pub fn inverse(self) -> Move {
        Move {
            tile: self.tile,
            dir: self.dir.opposite(),
        }
    }
}

/// Why a move cannot be made.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum MoveError {
    /// The tile id is not on the board.
    #[error("tile {0} is not on the board")]
    UnknownTile(TileId),
    /// The tile would leave the board.
    #[error("tile {tile} cannot slide {dir:?} off the board")]
    OffBoard {
        /// The tile.
        tile: TileId,
        /// The direction asked for.
        dir: Dir,
    },
    /// The destination is a wall or another tile.
    #[error("tile {tile} cannot slide {dir:?}: the cell is not blank")]
    NotBlank {
        /// The tile.
        tile: TileId,
        /// The direction asked for.
        dir: Dir,
    },
}

/// A replay that went wrong at move `index`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("move {} is illegal: {error}", index + 1)]
pub struct ReplayError {
    /// 0-based index of the offending move.
    pub index: usize,
    /// What was wrong with it.
    pub error: MoveError,
}

/// An R×C board: walls, blanks and tiles, with each tile's position kept alongside so a move
/// costs `O(1)`.
#[derive(Debug, Clone)]
pub struct Board {
    rows: usize,
    cols: usize,
    cells: Vec<Cell>,
    positions: Vec<u32>,
}

const NOWHERE: u32 = u32::MAX;

impl PartialEq for Board {
    fn eq(&self, other: &Self) -> bool {
        self.rows == other.rows && self.cols == other.cols && self.cells == other.cells
    }
}

impl Eq for Board {}

impl std::hash::Hash for Board {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.rows.hash(state);
        self.cells.hash(state);
    }
}

impl Board {
    /// A board from its cells in row-major order. Each tile id must appear at most once.
    ///
    /// # Panics
    /// If `cells.len() != rows * cols` or a tile id repeats.
    pub fn new(rows: usize, cols: usize, cells: Vec<Cell>) -> Board {
        assert_eq!(cells.len(), rows * cols, "one cell per position");
        let tiles = cells
            .iter()
            .filter_map(|c| match c {
                Cell::Tile(t) => Some(*t as usize + 1),
                _ => None,
            })
            .max()
            .unwrap_or(0);
        let mut positions = vec![NOWHERE; tiles];
        for (i, c) in cells.iter().enumerate() {
            if let Cell::Tile(t) = c {
                assert_eq!(positions[*t as usize], NOWHERE, "tile {t} appears twice");
                positions[*t as usize] = i as u32;
            }
        }
        Board {
            rows,
            cols,
            cells,
            positions,
        }
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of columns.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// All cells, row-major.
    pub fn cells(&self) -> &[Cell] {
        &self.cells
    }

    /// The cell at index `i` (row-major).
    pub fn cell(&self, i: usize) -> Cell {
        self.cells[i]
    }

    /// The cell at row `r`, column `c`.
    pub fn at(&self, r: usize, c: usize) -> Cell {
        self.cells[r * self.cols + c]
    }

    /// Where `tile` is, if it is on the board.
    pub fn position(&self, tile: TileId) -> Option<usize> {
        match self.positions.get(tile as usize) {
            Some(&p) if p != NOWHERE => Some(p as usize),
            _ => None,
        }
    }

    /// Number of tile ids this board has room for (the largest id + 1).
    pub fn tile_count(&self) -> usize {
        self.positions.len()
    }

    /// Indices of the blank cells, in increasing order.
    pub fn blanks(&self) -> Vec<usize> {
        (0..self.cells.len())
            .filter(|&i| self.cells[i] == Cell::Blank)
            .collect()
    }

    /// Number of walls.
    pub fn wall_count(&self) -> usize {
        self.cells.iter().filter(|&&c| c == Cell::Wall).count()
    }

    /// The neighbour of cell `i` in direction `dir`, if it is on the board.
    pub fn neighbor(&self, i: usize, dir: Dir) -> Option<usize> {
        let (r, c) = (i / self.cols, i % self.cols);
        match dir {
            Dir::Up if r > 0 => Some(i - self.cols),
            Dir::Down if r + 1 < self.rows => Some(i + self.cols),
            Dir::Left if c > 0 => Some(i - 1),
            Dir::Right if c + 1 < self.cols => Some(i + 1),
            _ => None,
        }
    }

    /// Checks a move without making it and returns the destination cell.
    ///
    /// # Errors
    /// Unknown tile, off the board, or destination not blank.
    pub fn destination(&self, mv: Move) -> Result<usize, MoveError> {
        let from = self
            .position(mv.tile)
            .ok_or(MoveError::UnknownTile(mv.tile))?;
        let to = self.neighbor(from, mv.dir).ok_or(MoveError::OffBoard {
            tile: mv.tile,
            dir: mv.dir,
        })?;
        if self.cells[to] != Cell::Blank {
            return Err(MoveError::NotBlank {
                tile: mv.tile,
                dir: mv.dir,
            });
        }
        Ok(to)
    }

    /// Makes a move. `O(1)`.
    ///
    /// # Errors
    /// As [`destination`](Self::destination); the board is unchanged on error.
    pub fn apply(&mut self, mv: Move) -> Result<(), MoveError> {
        let to = self.destination(mv)?;
        let from = self.positions[mv.tile as usize] as usize;
        self.cells[to] = Cell::Tile(mv.tile);
        self.cells[from] = Cell::Blank;
        self.positions[mv.tile as usize] = to as u32;
        Ok(())
    }

    /// Slides the tile at `from` into the adjacent blank `to` and returns the move, or `None`
    /// when `from` holds no tile, `to` is not blank or the cells are not adjacent.
    pub fn slide(&mut self, from: usize, to: usize) -> Option<Move> {
        let Cell::Tile(tile) = self.cells[from] else {
            return None;
        };
        let dir = Dir::between(from, to, self.cols)?;
        let mv = Move { tile, dir };
        self.apply(mv).ok()?;
        Some(mv)
    }

    /// The board after `moves`. `O(moves)`.
    ///
    /// # Errors
    /// The first illegal move, with its index.
    pub fn replay(&self, moves: &[Move]) -> Result<Board, ReplayError> {
        let mut b = self.clone();
        for (index, &mv) in moves.iter().enumerate() {
            b.apply(mv).map_err(|error| ReplayError { index, error })?;
        }
        Ok(b)
    }

    /// Every legal move in this position, tiles next to blanks in cell order. `O(blanks)`.
    pub fn legal_moves(&self) -> Vec<Move> {
        let mut out = Vec::new();
        for b in 0..self.cells.len() {
            if self.cells[b] != Cell::Blank {
                continue;
            }
            for dir in Dir::ALL {
                if let Some(from) = self.neighbor(b, dir)
                    && let Cell::Tile(tile) = self.cells[from]
                {
                    out.push(Move {
                        tile,
                        dir: dir.opposite(),
                    });
                }
            }
        }
        out.sort_by_key(|m| (self.positions[m.tile as usize], m.dir as u8));
        out
    }
}

/// Formats moves as `7L 12U ...` with the given labels.
pub struct MoveList<'a> {
    /// The moves.
    pub moves: &'a [Move],
    /// Tile labels by id.
    pub labels: &'a [String],
}

impl fmt::Display for MoveList<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, m) in self.moves.iter().enumerate() {
            if i > 0 {
                f.write_str(" ")?;
            }
            write!(f, "{}{}", self.labels[m.tile as usize], m.dir.letter())?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn board() -> Board {
        // 1 2
        // 3 .
        Board::new(
            2,
            2,
            vec![Cell::Tile(0), Cell::Tile(1), Cell::Tile(2), Cell::Blank],
        )
    }

    #[test]
    fn moves_apply_and_undo() {
        let mut b = board();
        let start = b.clone();
        let mv = Move {
            tile: 1,
            dir: Dir::Down,
        };
        b.apply(mv).unwrap();
        assert_eq!(b.at(1, 1), Cell::Tile(1));
        assert_eq!(b.position(1), Some(3));
        b.apply(mv.inverse()).unwrap();
        assert_eq!(b, start);
    }

    #[test]
    fn illegal_moves_are_refused() {
        let mut b = board();
        let before = b.clone();
        assert!(matches!(
            b.apply(Move {
                tile: 0,
                dir: Dir::Up
            }),
            Err(MoveError::OffBoard { .. })
        ));
        assert!(matches!(
            b.apply(Move {
                tile: 0,
                dir: Dir::Right
            }),
            Err(MoveError::NotBlank { .. })
        ));
        assert!(matches!(
            b.apply(Move {
                tile: 9,
                dir: Dir::Right
            }),
            Err(MoveError::UnknownTile(9))
        ));
        assert_eq!(b, before);
    }

    #[test]
    fn legal_moves_next_to_the_blank() {
        let got = board().legal_moves();
        assert_eq!(
            got,
            vec![
                Move {
                    tile: 1,
                    dir: Dir::Down
                },
                Move {
                    tile: 2,
                    dir: Dir::Right
                }
            ]
        );
    }

    #[test]
    fn replay_reports_the_bad_index() {
        let b = board();
        let moves = [
            Move {
                tile: 2,
                dir: Dir::Right,
            },
            Move {
                tile: 2,
                dir: Dir::Right,
            },
        ];
        let e = b.replay(&moves).unwrap_err();
        assert_eq!(e.index, 1);
    }

    #[test]
    fn between_respects_row_ends() {
        assert_eq!(Dir::between(5, 6, 4), Some(Dir::Right));
        assert_eq!(Dir::between(6, 5, 4), Some(Dir::Left));
        assert_eq!(Dir::between(3, 4, 4), None);
        assert_eq!(Dir::between(4, 3, 4), None);
        assert_eq!(Dir::between(2, 3, 3), None);
        assert_eq!(Dir::between(0, 3, 3), Some(Dir::Down));
    }
}
