//! Where a solve's moves go: kept in memory, or streamed (e.g. to a file) as they are made.
//! Every move passes the replay check on its way, so a streamed solution is verified too.

use crate::puzzle::{Board, Move, MoveError};

use super::Phase;

/// A consumer of a solution's moves, one at a time in order.
pub trait MoveSink {
    /// Takes the next move and the part of the planner that made it.
    fn push(&mut self, mv: Move, phase: Phase);
}

/// Keeps the moves and their phases in memory (9 bytes a move).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct KeptMoves {
    /// The moves.
    pub moves: Vec<Move>,
    /// Which part made each move.
    pub phases: Vec<Phase>,
}

impl MoveSink for KeptMoves {
    fn push(&mut self, mv: Move, phase: Phase) {
        self.moves.push(mv);
        self.phases.push(phase);
    }
}

/// Counts the moves that pass, by phase, and replays them on the start board: the independent
/// check behind "solved". `O(1)` per move.
pub struct Replayed<'a> {
    /// The board after the moves so far.
    pub board: Board,
    /// Moves seen.
    pub moves: usize,
    /// Moves seen, by [`Phase`] (in declaration order).
    pub by_phase: [usize; 5],
    /// The first illegal move (its index and why), if any.
    pub illegal: Option<(usize, MoveError)>,
    sink: &'a mut dyn MoveSink,
}

impl<'a> Replayed<'a> {
    /// A replay from `start` that passes every move on to `sink`.
    pub fn new(start: &Board, sink: &'a mut dyn MoveSink) -> Replayed<'a> {
        Replayed {
            board: start.clone(),
            moves: 0,
            by_phase: [0; 5],
            illegal: None,
            sink,
        }
    }

    /// Applies `mv` (recording the first illegal one) and hands it to the sink.
    pub fn push(&mut self, mv: Move, phase: Phase) {
        if self.illegal.is_none()
            && let Err(e) = self.board.apply(mv)
        {
            self.illegal = Some((self.moves, e));
        }
        self.moves += 1;
        self.by_phase[phase as usize] += 1;
        self.sink.push(mv, phase);
    }
}
