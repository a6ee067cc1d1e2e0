//! The rectangle engine: the sliding-block puzzle on an open rectangle as a multi-agent
//! harmonic-field system.
//!
//! - [`stepper`]: the paper's method as such — per-tile purpose fields, a conflict-resolving
//!   field, a stepper moving by the combined flow. Best effort.
//! - `serial`: the complete field-guided serialization (leader along its purpose field,
//!   blanks along their own fields, frozen tiles, exhaustive search of the remainder), every
//!   field on a small window and recalled when an identical window was solved before
//!   ([`crate::cell_field`]).
//! - [`complete_rectangle`]: lines exactly, 2×2 by search, larger rectangles by serialization.
//!
//! Which engine runs, and the replay check behind "solved", are [`crate::solve`](mod@crate::solve)'s.
//!
//! # Example
//!
//! ```
//! use sbp::Puzzle;
//! use sbp::agents::complete_rectangle;
//! use sbp::puzzle::geometry::open_rectangle;
//!
//! let p = Puzzle::parse("4 1 3\n. 2 6\n7 5 8\n", "p").unwrap();
//! let rect = open_rectangle(&p.start).unwrap();
//! let (moves, _fields) = complete_rectangle(&p, &p.start, rect, 2.0, None).unwrap();
//! let moves: Vec<_> = moves.into_iter().map(|(m, _phase)| m).collect();
//! p.verify(&moves).unwrap();
//! ```

mod line;
pub(crate) mod serial;
pub mod stepper;

use std::time::Instant;

use crate::cell_field::FieldCount;
use crate::puzzle::geometry::Rect;
use crate::puzzle::search::{SearchOutcome, bfs_within};
use crate::puzzle::{Board, Move, Puzzle};
use crate::solution::{Phase, SerialError};

use serial::{Serial, normalized_goal};

/// Completes an open rectangle from `board` to the puzzle's goal: lines directly, 2×2 by
/// search, everything else by serialization to the normalized goal and back. The moves, each
/// with the part that made it, and the number of fields solved.
///
/// # Errors
/// A [`SerialError`], which only an unsolvable board produces.
pub fn complete_rectangle(
    puzzle: &Puzzle,
    board: &Board,
    rect: Rect,
    crf_weight: f64,
    deadline: Option<Instant>,
) -> Result<(Vec<(Move, Phase)>, usize), SerialError> {
    let mut moves = Vec::new();
    let count = complete_rectangle_into(puzzle, board, rect, crf_weight, deadline, &mut |m, p| {
        moves.push((m, p));
    })?;
    Ok((moves, count.solved))
}

/// [`complete_rectangle`], handing the moves to `emit` as they are made.
///
/// # Errors
/// As [`complete_rectangle`].
pub fn complete_rectangle_into(
    puzzle: &Puzzle,
    board: &Board,
    rect: Rect,
    crf_weight: f64,
    deadline: Option<Instant>,
    emit: &mut dyn FnMut(Move, Phase),
) -> Result<FieldCount, SerialError> {
    let cols = board.cols();
    if rect.rows == 1 || rect.cols == 1 {
        let moves = line::solve_line(board, &puzzle.goal, &rect.cells(cols));
        for m in moves {
            emit(m, Phase::Serial);
        }
        return Ok(FieldCount::default());
    }
    if rect.rows == 2 && rect.cols == 2 {
        let cells = rect.cells(cols);
        let want: Vec<_> = cells.iter().map(|&c| puzzle.goal.cell(c)).collect();
        return match bfs_within(board, &cells, |c| c == want.as_slice(), 100) {
            SearchOutcome::Found(m) => {
                for m in m {
                    emit(m, Phase::Search);
                }
                Ok(FieldCount::default())
            }
            _ => Err(SerialError::BlockUnsolvable),
        };
    }
    let (goal, to_normal) = normalized_goal(&puzzle.goal, rect)?;
    let mut s = Serial::streaming(board.clone(), rect, crf_weight, emit);
    s.deadline = deadline;
    s.solve(&goal, rect)?;
    let count = FieldCount {
        solved: s.fields,
        recalled: s.recalled,
    };
    drop(s);
    to_normal
        .iter()
        .rev()
        .for_each(|&(m, p)| emit(m.inverse(), p));
    Ok(count)
}
