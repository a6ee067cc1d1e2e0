//! Exhaustive breadth-first search confined to a set of cells: the completion step for the
//! last small region and for the last two tiles of a line.

use ahash::AHashMap;

use crate::puzzle::{Board, Cell, Dir, Move};

/// A shortest sequence of moves inside `cells` (tiles outside never move) after which
/// `done(contents)` holds, where `contents[k]` is what cell `cells[k]` holds. `None` when no
/// such state is reachable within `limit` states.
///
/// # Complexity
/// `O(S · |cells|)` for `S` visited states; a 2×3 window has at most 720.
pub fn search_within(
    board: &Board,
    cells: &[usize],
    done: impl Fn(&[Cell]) -> bool,
    limit: usize,
) -> Option<Vec<Move>> {
    let cols = board.cols();
    let slot: AHashMap<usize, usize> = cells.iter().enumerate().map(|(k, &c)| (c, k)).collect();
    // For every slot, the neighbouring slots with the direction a tile slides from them into it.
    let adjacent: Vec<Vec<(usize, Dir)>> = cells
        .iter()
        .map(|&c| {
            Dir::ALL
                .iter()
                .filter_map(|&d| {
                    let n = board.neighbor(c, d)?;
                    let k = *slot.get(&n)?;
                    Some((k, Dir::between(n, c, cols)?))
                })
                .collect()
        })
        .collect();
    let start: Vec<Cell> = cells.iter().map(|&c| board.cell(c)).collect();
    if done(&start) {
        return Some(Vec::new());
    }
    let mut states: Vec<Vec<Cell>> = vec![start.clone()];
    let mut parent: Vec<(usize, Move)> = vec![(
        usize::MAX,
        Move {
            tile: 0,
            dir: Dir::Up,
        },
    )];
    let mut seen: AHashMap<Vec<Cell>, ()> = AHashMap::new();
    seen.insert(start, ());
    let mut head = 0;
    while head < states.len() {
        for b in 0..cells.len() {
            if states[head][b] != Cell::Blank {
                continue;
            }
            for &(n, dir) in &adjacent[b] {
                let Cell::Tile(tile) = states[head][n] else {
                    continue;
                };
                let mut next = states[head].clone();
                next.swap(b, n);
                if seen.contains_key(&next) {
                    continue;
                }
                if states.len() >= limit {
                    return None;
                }
                let finished = done(&next);
                seen.insert(next.clone(), ());
                states.push(next);
                parent.push((head, Move { tile, dir }));
                if finished {
                    let mut moves = Vec::new();
                    let mut at = states.len() - 1;
                    while at != 0 {
                        moves.push(parent[at].1);
                        at = parent[at].0;
                    }
                    moves.reverse();
                    return Some(moves);
                }
            }
        }
        head += 1;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::puzzle::Puzzle;

    #[test]
    fn solves_a_corner_of_a_larger_board() {
        let p = Puzzle::parse("1 2 3\n4 6 .\n7 5 8\n", "p").unwrap();
        // Work in the bottom-right 2×2 block only: bring label 5 (tile id 4) to the centre.
        let cells = [4, 5, 7, 8];
        let moves = search_within(&p.start, &cells, |c| c[0] == Cell::Tile(4), 1000).unwrap();
        let end = p.start.replay(&moves).unwrap();
        assert_eq!(end.cell(4), Cell::Tile(4));
        // Nothing outside the window moved.
        for c in [0, 1, 2, 3, 6] {
            assert_eq!(end.cell(c), p.start.cell(c));
        }
    }

    #[test]
    fn unreachable_goal_is_none() {
        let p = Puzzle::parse("1 2\n3 .\n", "p").unwrap();
        let cells = [0, 1, 2, 3];
        let swapped =
            |c: &[Cell]| c[0] == Cell::Tile(1) && c[1] == Cell::Tile(0) && c[3] == Cell::Blank;
        assert!(search_within(&p.start, &cells, swapped, 1000).is_none());
    }
}
