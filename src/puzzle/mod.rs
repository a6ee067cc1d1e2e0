//! Sliding-block puzzles: boards with walls and labelled tiles, the file format, moves and
//! replay, the solvability verdict type, and exact search for small boards.

pub mod board;
pub mod geometry;
pub mod movingai;
pub mod parse;
pub mod search;
pub mod symmetry;
pub mod verdict;
pub mod walk;

pub use board::{Board, Cell, Dir, Move, MoveError, MoveList, ReplayError, TileId};
pub use verdict::{SEARCH_LIMIT, Solvability, Verdict};

/// A puzzle: tile labels, a start board and a goal board of the same shape, walls and labels.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Puzzle {
    /// Tile labels by [`TileId`], in ascending default-goal order.
    pub labels: Vec<String>,
    /// The start board.
    pub start: Board,
    /// The goal board.
    pub goal: Board,
}

/// Why a claimed solution is wrong.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum VerifyError {
    /// A move could not be made.
    #[error(transparent)]
    Illegal(#[from] ReplayError),
    /// All moves were legal but the final board is not the goal.
    #[error("after {moves} moves the board is not the goal")]
    NotGoal {
        /// Number of moves replayed.
        moves: usize,
    },
}

/// The longest puzzle file read (64 MiB): a start and a goal board of 2^20 cells with
/// seven-character labels take 16 MiB.
pub const MAX_PUZZLE_BYTES: u64 = 64 << 20;

/// Shape, tiles and checks (reading and writing are in [`parse`]).
impl Puzzle {
    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.start.rows()
    }

    /// Number of columns.
    pub fn cols(&self) -> usize {
        self.start.cols()
    }

    /// Number of tiles.
    pub fn tile_count(&self) -> usize {
        self.labels.len()
    }

    /// Number of blanks.
    pub fn blank_count(&self) -> usize {
        self.start.blanks().len()
    }

    /// Number of walls.
    pub fn wall_count(&self) -> usize {
        self.start.wall_count()
    }

    /// True when `board` is the goal.
    pub fn is_goal(&self, board: &Board) -> bool {
        *board == self.goal
    }

    /// Replays `moves` on the start board and checks that they end on the goal. This is the
    /// independent check behind every "solved".
    ///
    /// # Errors
    /// The first illegal move, or a final board that is not the goal.
    pub fn verify(&self, moves: &[Move]) -> Result<(), VerifyError> {
        let end = self.start.replay(moves)?;
        if self.is_goal(&end) {
            Ok(())
        } else {
            Err(VerifyError::NotGoal { moves: moves.len() })
        }
    }

    /// The tile id of `label`.
    pub fn tile(&self, label: &str) -> Option<TileId> {
        self.labels
            .iter()
            .position(|l| l == label)
            .map(|i| i as TileId)
    }

    /// Sum over tiles of the Manhattan distance from start to goal: a lower bound on the number
    /// of moves (each move shifts one tile by one cell).
    ///
    /// # Panics
    /// When a tile of the goal board is missing from the start board (a `Puzzle` never has that).
    pub fn manhattan_lower_bound(&self) -> usize {
        let cols = self.cols();
        (0..self.tile_count() as TileId)
            .map(|t| {
                let (a, b) = (
                    self.start.position(t).expect("tile on start"),
                    self.goal.position(t).expect("tile on goal"),
                );
                (a / cols).abs_diff(b / cols) + (a % cols).abs_diff(b % cols)
            })
            .sum()
    }

    /// Parity of the permutation taking start positions to goal positions (the blank counted
    /// as a piece), and parity of the blank's Manhattan displacement: a one-blank board is
    /// solvable by sliding only where the two agree (every move changes both), and on an open
    /// rectangle exactly there. `O(cells)`.
    ///
    /// # Panics
    /// If the board has no blank, or a start tile is missing from the goal board.
    #[must_use]
    pub fn one_blank_parity(&self) -> (bool, bool) {
        let n = self.start.cells().len();
        let blank_start = self.start.blanks()[0];
        let blank_goal = self.goal.blanks()[0];
        // target[i] = where the piece now at cell i must go.
        let mut target: Vec<usize> = (0..n).collect();
        for (i, c) in self.start.cells().iter().enumerate() {
            match c {
                Cell::Tile(t) => target[i] = self.goal.position(*t).expect("tile in goal"),
                Cell::Blank => target[i] = blank_goal,
                Cell::Wall => {}
            }
        }
        let mut seen = vec![false; n];
        let mut odd = false;
        for i in 0..n {
            if seen[i] {
                continue;
            }
            let mut len = 0;
            let mut j = i;
            while !seen[j] {
                seen[j] = true;
                j = target[j];
                len += 1;
            }
            if len % 2 == 0 {
                odd = !odd;
            }
        }
        let cols = self.cols();
        let manhattan = (blank_start / cols).abs_diff(blank_goal / cols)
            + (blank_start % cols).abs_diff(blank_goal % cols);
        (odd, manhattan % 2 == 1)
    }
}
