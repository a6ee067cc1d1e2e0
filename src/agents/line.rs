//! Boards that are a single line: tiles keep their order, so push them all to the front and
//! then each, last first, out to its goal cell.

use crate::puzzle::{Board, Cell, Move};

/// Moves that take `board` to `goal` on the line `cells` (in order along the line). Requires
/// the tiles to appear in the same order in both. `O(cells²)` in the worst case, `O(moves)`
/// amortised.
pub fn solve_line(board: &Board, goal: &Board, cells: &[usize]) -> Vec<Move> {
    let mut b = board.clone();
    let mut moves = Vec::new();
    // 1. Compact: slide every tile towards the front as far as it goes.
    let mut front = 0;
    for i in 0..cells.len() {
        if matches!(b.cell(cells[i]), Cell::Tile(_)) {
            for j in (front..i).rev() {
                moves.push(b.slide(cells[j + 1], cells[j]).expect("blank in front"));
            }
            front += 1;
        }
    }
    // 2. The k-th tile now sits at k; its goal index is the k-th tile cell of the goal.
    let targets: Vec<usize> = (0..cells.len())
        .filter(|&i| matches!(goal.cell(cells[i]), Cell::Tile(_)))
        .collect();
    for (k, &target) in targets.iter().enumerate().rev() {
        for j in k..target {
            moves.push(b.slide(cells[j], cells[j + 1]).expect("blank behind"));
        }
    }
    moves
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::puzzle::Puzzle;

    #[test]
    fn solves_rows_and_columns() {
        for text in [". 1 . 2 3 .\n\n1 . 2 . . 3\n", ".\n1\n.\n2\n", "1 . 2\n"] {
            let p = Puzzle::parse(text, "p").unwrap();
            let n = p.rows() * p.cols();
            let cells: Vec<usize> = (0..n).collect();
            let moves = solve_line(&p.start, &p.goal, &cells);
            p.verify(&moves).unwrap();
        }
    }
}
