//! The board being solved and the moves made on it, with the primitives every part of the
//! planner shares: sliding, undoing, conjugating (inverting a stretch of moves by position) and
//! transporting a blank along a path.

use crate::puzzle::{Board, Cell, Move};
use crate::solution::{Phase, Stuck};

/// The current board, the moves made so far (each with the planner part that made it) and the
/// cells of every move, so that any stretch can be undone or replayed backwards by position.
#[derive(Debug, Clone)]
pub struct Work {
    /// The current board.
    pub board: Board,
    /// Moves made, with their phases.
    pub moves: Vec<(Move, Phase)>,
    cells: Vec<(u32, u32)>,
    /// The phase recorded for new moves.
    pub phase: Phase,
    /// Harmonic fields solved along the way.
    pub fields: usize,
    /// When to give up ([`Stuck::TimeLimit`]), checked every 1024 slides.
    pub deadline: Option<std::time::Instant>,
}

impl Work {
    /// Starts on `board` with no moves.
    pub fn new(board: Board, phase: Phase) -> Work {
        Work {
            board,
            moves: Vec::new(),
            cells: Vec::new(),
            phase,
            fields: 0,
            deadline: None,
        }
    }

    /// Slides the tile on `from` into the adjacent blank `to`.
    ///
    /// # Errors
    /// [`Stuck::Internal`] when the slide is illegal; [`Stuck::TimeLimit`] past the deadline.
    pub fn slide(&mut self, from: usize, to: usize) -> Result<(), Stuck> {
        let mv = self.board.slide(from, to).ok_or_else(|| {
            Stuck::Internal(format!(
                "cannot slide the tile on cell {from} into cell {to}"
            ))
        })?;
        self.moves.push((mv, self.phase));
        self.cells.push((from as u32, to as u32));
        if self.moves.len() % 1024 == 0
            && self
                .deadline
                .is_some_and(|d| std::time::Instant::now() >= d)
        {
            return Err(Stuck::TimeLimit);
        }
        Ok(())
    }

    /// Whether the deadline has passed.
    pub fn past_deadline(&self) -> bool {
        self.deadline
            .is_some_and(|d| std::time::Instant::now() >= d)
    }

    /// Makes a move given by tile and direction (e.g. from a search).
    ///
    /// # Errors
    /// [`Stuck::Internal`] when the move is illegal.
    pub fn apply(&mut self, mv: Move) -> Result<(), Stuck> {
        let from = self
            .board
            .position(mv.tile)
            .ok_or_else(|| Stuck::Internal(format!("tile {} is not on the board", mv.tile)))?;
        let to = self
            .board
            .destination(mv)
            .map_err(|e| Stuck::Internal(e.to_string()))?;
        self.slide(from, to)
    }

    /// A mark to undo or invert back to.
    pub fn mark(&self) -> usize {
        self.moves.len()
    }

    /// Takes back every move since `mark` (the board returns to its state at the mark).
    pub fn undo_since(&mut self, mark: usize) {
        while self.moves.len() > mark {
            self.moves.pop();
            let (from, to) = self.cells.pop().expect("cells follow moves");
            self.board
                .slide(to as usize, from as usize)
                .expect("undoing a legal slide is legal");
        }
    }

    /// Plays the moves `from..to` backwards by position: each slide `a → b` becomes `b → a`,
    /// whatever tile is on `b` now. After `σ` (moves `from..to`) and some `γ`, this is `σ⁻¹`:
    /// the conjugation `σ⁻¹ γ σ` restores every cell `γ` did not touch.
    ///
    /// # Errors
    /// [`Stuck::Internal`] if a reversed slide is illegal (`γ` left blanks elsewhere).
    pub fn replay_backwards(&mut self, from: usize, to: usize) -> Result<(), Stuck> {
        for k in (from..to).rev() {
            let (a, b) = self.cells[k];
            self.slide(b as usize, a as usize)?;
        }
        Ok(())
    }

    /// Makes the last cell of `path` blank using a blank on `path[0]`: every blank on the path
    /// stays where it is except `path[0]`'s, and every tile on the path moves one cell back
    /// along it (one move per tile). Nothing off the path moves. `O(path)`.
    ///
    /// # Errors
    /// [`Stuck::Internal`] when `path[0]` is not blank or the path is not a path of open cells.
    pub fn carry_blank(&mut self, path: &[usize]) -> Result<(), Stuck> {
        let Some(&last) = path.last() else {
            return Ok(());
        };
        if self.board.cell(last) == Cell::Blank {
            return Ok(());
        }
        if self.board.cell(path[0]) != Cell::Blank {
            return Err(Stuck::Internal(format!(
                "a blank carried from cell {} that is not blank",
                path[0]
            )));
        }
        let holes: Vec<usize> = (0..path.len())
            .filter(|&i| self.board.cell(path[i]) == Cell::Blank)
            .collect();
        let mut end = path.len() - 1;
        for &h in holes.iter().rev() {
            for i in h + 1..=end {
                self.slide(path[i], path[i - 1])?;
            }
            end = h;
        }
        Ok(())
    }

    /// Moves in `self` after `mark`, as plain moves.
    #[cfg(test)]
    pub fn moves_since(&self, mark: usize) -> Vec<Move> {
        self.moves[mark..].iter().map(|&(m, _)| m).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::puzzle::Puzzle;

    #[test]
    fn carrying_a_blank_shifts_the_path() {
        // . 1 . 2 3  →  1 2 . 3 . (the blank on the path stays, the first one moves to the end)
        let p = Puzzle::parse(". 1 . 2 3\n", "p").unwrap();
        let mut w = Work::new(p.start.clone(), Phase::Serial);
        w.carry_blank(&[0, 1, 2, 3, 4]).unwrap();
        let text = crate::puzzle::parse::write_board(&w.board, &p.labels);
        assert_eq!(
            text.split_whitespace().collect::<Vec<_>>(),
            ["1", "2", ".", "3", "."]
        );
        assert_eq!(w.moves.len(), 4);
        w.undo_since(0);
        assert_eq!(w.board, p.start);
    }

    #[test]
    fn replaying_backwards_conjugates() {
        // σ slides 2 down; γ walks the blank once around the 2×2; σ⁻¹ by position. The net
        // effect is a 3-cycle of the tiles with the blank back home.
        let p = Puzzle::parse("1 2\n3 .\n", "p").unwrap();
        let mut w = Work::new(p.start.clone(), Phase::Serial);
        w.slide(1, 3).unwrap();
        let m = w.mark();
        for (a, b) in [(0, 1), (2, 0), (3, 2), (1, 3)] {
            w.slide(a, b).unwrap();
        }
        w.replay_backwards(0, m).unwrap();
        let want = Puzzle::parse("3 1\n2 .\n", "p").unwrap();
        let text = |b: &Board, l: &[String]| crate::puzzle::parse::write_board(b, l);
        assert_eq!(
            text(&w.board, &p.labels)
                .split_whitespace()
                .collect::<Vec<_>>(),
            text(&want.start, &want.labels)
                .split_whitespace()
                .collect::<Vec<_>>()
        );
    }
}
