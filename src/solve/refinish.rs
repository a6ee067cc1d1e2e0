//! Re-solving the end of a solution on the part of the board it still has to fix.
//!
//! A line-by-line planner leaves its last few dozen cells to exchanges that cost 50–100 moves
//! a cell: on walled 16×16 boards, a fifth to a half of the whole solution is spent fixing a
//! remainder of 20–60 cells. From the board where only a few cells still differ from the goal,
//! those cells and the open cells within a margin around them (frozen tiles that may have to
//! step aside) form a small board of their own, walls elsewhere; solved there by any engine
//! (the caller's), its moves replace the end of the solution when they are fewer. The cells
//! outside the small board already hold their goal contents, so the moves on it finish the
//! whole board.
//!
//! This module only cuts and maps: which suffixes to try ([`suffixes`]), the small board
//! ([`sub_puzzle`]), the moves mapped back ([`Sub::moves_back`]); the dispatcher solves.

use crate::puzzle::{Board, Cell, Move, Puzzle, TileId};

/// The sizes of remainder the suffixes are cut at: for each, the earliest point of the
/// solution after which at most that many cells differ from the goal.
pub const SIZES: [usize; 4] = [24, 40, 64, 96];

/// The margins tried around a remainder, in order, while the small board is unsolvable.
pub const MARGINS: [usize; 3] = [1, 2, 3];

/// Positions `k` of `moves` (a solution of `puzzle`) from which to re-solve the rest: for each
/// size of [`SIZES`], the earliest `k` after which at most that many cells differ from the
/// goal, latest first, each once, none at the very end. `O(moves + cells)`.
///
/// # Panics
/// If a move is illegal (the caller passes a replayed solution).
#[must_use]
pub fn suffixes(puzzle: &Puzzle, moves: &[Move]) -> Vec<usize> {
    let mut board = puzzle.start.clone();
    let goal = &puzzle.goal;
    let mut wrong: usize = (0..goal.cells().len())
        .filter(|&c| board.cell(c) != goal.cell(c))
        .count();
    let mut counts = Vec::with_capacity(moves.len() + 1);
    counts.push(wrong);
    for &mv in moves {
        let from = board.position(mv.tile).expect("a replayed solution");
        let to = board.destination(mv).expect("a replayed solution");
        let before = usize::from(board.cell(from) != goal.cell(from))
            + usize::from(board.cell(to) != goal.cell(to));
        board.apply(mv).expect("a replayed solution");
        let after = usize::from(board.cell(from) != goal.cell(from))
            + usize::from(board.cell(to) != goal.cell(to));
        wrong = wrong + after - before;
        counts.push(wrong);
    }
    let mut out = Vec::new();
    for size in SIZES {
        // The earliest k with counts[j] ≤ size for every j ≥ k.
        let mut k = counts.len();
        while k > 0 && counts[k - 1] <= size {
            k -= 1;
        }
        if k < moves.len() && !out.contains(&k) {
            out.push(k);
        }
    }
    out
}

/// A small board cut from a larger one, and how its tiles map back.
#[derive(Debug, Clone)]
pub struct Sub {
    /// The small board: its start is the cut board, its goal the goal there.
    pub puzzle: Puzzle,
    /// The large board's tile of each small-board tile.
    tiles: Vec<TileId>,
}

impl Sub {
    /// Moves of the small board as moves of the large one. `O(moves)`.
    #[must_use]
    pub fn moves_back(&self, moves: &[Move]) -> Vec<Move> {
        moves
            .iter()
            .map(|mv| Move {
                tile: self.tiles[mv.tile as usize],
                dir: mv.dir,
            })
            .collect()
    }
}

/// The small board of `board` towards `goal`: the cells where they differ and the open cells
/// within `margin` steps of those (over open cells), walls everywhere else; `None` when they
/// do not differ, the small board would hold no blank, or it would be all of the open cells.
/// `O(cells · margin)`.
#[must_use]
pub fn sub_puzzle(labels: &[String], board: &Board, goal: &Board, margin: usize) -> Option<Sub> {
    let (rows, cols) = (board.rows(), board.cols());
    let mut inside: Vec<bool> = (0..board.cells().len())
        .map(|c| board.cell(c) != goal.cell(c))
        .collect();
    if !inside.contains(&true) {
        return None;
    }
    for _ in 0..margin {
        let ring: Vec<usize> = (0..board.cells().len())
            .filter(|&c| {
                !inside[c]
                    && board.cell(c) != Cell::Wall
                    && crate::puzzle::Dir::ALL
                        .into_iter()
                        .any(|d| board.neighbor(c, d).is_some_and(|n| inside[n]))
            })
            .collect();
        for c in ring {
            inside[c] = true;
        }
    }
    let open = (0..board.cells().len())
        .filter(|&c| board.cell(c) != Cell::Wall)
        .count();
    let blanks = (0..board.cells().len())
        .filter(|&c| inside[c] && board.cell(c) == Cell::Blank)
        .count();
    if blanks == 0 || inside.iter().filter(|&&x| x).count() >= open {
        return None;
    }
    // Small-board ids in the order of the large board's ids (the goal's order).
    let mut tiles: Vec<TileId> = (0..board.cells().len())
        .filter(|&c| inside[c])
        .filter_map(|c| match goal.cell(c) {
            Cell::Tile(t) => Some(t),
            _ => None,
        })
        .collect();
    tiles.sort_unstable();
    let id = |t: TileId| tiles.binary_search(&t).ok().map(|i| i as TileId);
    let cut = |b: &Board| -> Option<Board> {
        let mut cells = vec![Cell::Wall; rows * cols];
        for (c, slot) in cells.iter_mut().enumerate() {
            if inside[c] {
                *slot = match b.cell(c) {
                    Cell::Tile(t) => Cell::Tile(id(t)?),
                    other => other,
                };
            }
        }
        Some(Board::new(rows, cols, cells))
    };
    let puzzle = Puzzle {
        labels: tiles.iter().map(|&t| labels[t as usize].clone()).collect(),
        start: cut(board)?,
        goal: cut(goal)?,
    };
    Some(Sub { puzzle, tiles })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn puzzle(text: &str) -> Puzzle {
        Puzzle::parse(text, "test").unwrap()
    }

    #[test]
    fn the_small_board_holds_the_wrong_cells_and_its_moves_map_back() {
        // 3 and 4 trade places by going round the blank; 1, 2, 5, 6 are home.
        let p = puzzle("1 2 #\n4 . 3\n5 6 #\n\n1 2 #\n3 . 4\n5 6 #\n");
        // Without a margin the two cells hold no blank: no small board.
        assert!(sub_puzzle(&p.labels, &p.start, &p.goal, 0).is_none());
        let sub = sub_puzzle(&p.labels, &p.start, &p.goal, 1).expect("a margin");
        // 3, 4, the blank, and 1 and 5 next to 4.
        assert_eq!(sub.puzzle.tile_count(), 4);
        assert_eq!(sub.puzzle.wall_count(), 9 - 5);
        assert_eq!(sub.puzzle.labels, ["1", "3", "4", "5"]);
        // Every move of the small board, mapped back, is legal on the large one.
        // 3 (small-board tile 1) slides left into the blank.
        let mv = Move {
            tile: 1,
            dir: crate::puzzle::Dir::Left,
        };
        let back = sub.moves_back(&[mv]);
        assert_eq!(p.labels[back[0].tile as usize], "3");
        let mut board = p.start.clone();
        assert!(board.apply(back[0]).is_ok());
        assert!(sub_puzzle(&p.labels, &p.goal, &p.goal, 1).is_none());
    }

    #[test]
    fn suffixes_start_where_few_cells_are_left() {
        let p = puzzle("1 2 3\n4 5 6\n7 . 8\n");
        let moves = [Move {
            tile: 7,
            dir: crate::puzzle::Dir::Left,
        }];
        assert!(p.verify(&moves).is_ok());
        // Two cells differ at the start, so every size cuts at 0.
        assert_eq!(suffixes(&p, &moves), vec![0]);
        assert!(suffixes(&p, &[]).is_empty());
    }
}
