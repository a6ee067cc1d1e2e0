//! Sliding-block puzzles: boards with walls and labelled tiles, the file format, moves and
//! replay, the solvability verdict type, and exact search for small boards.

pub mod board;
pub mod geometry;
pub mod movingai;
pub mod parse;
pub mod search;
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
}
