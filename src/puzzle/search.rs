//! Exact breadth-first search over the states of small boards.

use ahash::AHashMap;

use super::board::{Board, Cell, Move};

/// Outcome of an exhaustive search.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SearchOutcome {
    /// A shortest solution.
    Found(Vec<Move>),
    /// Every reachable state was visited and none is the goal: proven unsolvable.
    Exhausted {
        /// How many states are reachable.
        states: usize,
    },
    /// The state limit was hit first: no verdict.
    LimitReached,
}

/// Encodes a board compactly: 0 wall, 1 blank, 2 + id for tiles; `None` when a tile id does
/// not fit a byte.
fn encode(board: &Board) -> Option<Box<[u8]>> {
    board
        .cells()
        .iter()
        .map(|c| match c {
            Cell::Wall => Some(0u8),
            Cell::Blank => Some(1),
            Cell::Tile(t) if *t < 250 => Some(*t as u8 + 2),
            Cell::Tile(_) => None,
        })
        .collect()
}

/// Breadth-first search from `start` to `goal` over at most `limit` states. Returns a
/// shortest move sequence, a proof that the goal is unreachable, or [`SearchOutcome::LimitReached`].
///
/// # Complexity
/// `O(S · (cells + blanks))` time and `O(S · cells)` memory for `S` visited states.
pub fn bfs(start: &Board, goal: &Board, limit: usize) -> SearchOutcome {
    let (Some(s), Some(g)) = (encode(start), encode(goal)) else {
        return SearchOutcome::LimitReached;
    };
    if s == g {
        return SearchOutcome::Found(Vec::new());
    }
    // For every cell, its neighbours and the direction a tile slides from them into it.
    let cols = start.cols();
    let adjacent: Vec<Vec<(usize, super::Dir)>> = (0..s.len())
        .map(|c| {
            super::Dir::ALL
                .iter()
                .filter_map(|&d| {
                    let n = start.neighbor(c, d)?;
                    Some((n, super::Dir::between(n, c, cols)?))
                })
                .collect()
        })
        .collect();
    // parent[k] = (index of the predecessor, the move from it)
    let mut states: Vec<Box<[u8]>> = vec![s.clone()];
    let mut parent: Vec<(u32, Move)> = vec![(
        u32::MAX,
        Move {
            tile: 0,
            dir: super::Dir::Up,
        },
    )];
    let mut index: AHashMap<Box<[u8]>, u32> = AHashMap::new();
    index.insert(s, 0);
    let mut head = 0usize;
    while head < states.len() {
        for blank in 0..states[head].len() {
            if states[head][blank] != 1 {
                continue;
            }
            for &(from, dir) in &adjacent[blank] {
                let piece = states[head][from];
                if piece < 2 {
                    continue;
                }
                let mut code = states[head].clone();
                code.swap(blank, from);
                if index.contains_key(&code) {
                    continue;
                }
                if states.len() >= limit {
                    return SearchOutcome::LimitReached;
                }
                let k = states.len() as u32;
                let mv = Move {
                    tile: (piece - 2) as u16,
                    dir,
                };
                index.insert(code.clone(), k);
                parent.push((head as u32, mv));
                let done = code == g;
                states.push(code);
                if done {
                    let mut moves = Vec::new();
                    let mut at = k;
                    while at != 0 {
                        let (p, mv) = parent[at as usize];
                        moves.push(mv);
                        at = p;
                    }
                    moves.reverse();
                    return SearchOutcome::Found(moves);
                }
            }
        }
        head += 1;
    }
    SearchOutcome::Exhausted {
        states: states.len(),
    }
}

/// Number of arrangements of the tiles and blanks over the open cells, `open! / blanks!`,
/// saturating at `u64::MAX`: an upper bound on the reachable states.
pub fn arrangement_count(open: usize, blanks: usize) -> u64 {
    ((blanks + 1)..=open).fold(1u64, |acc, k| acc.saturating_mul(k as u64))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::puzzle::Puzzle;

    #[test]
    fn finds_a_shortest_solution() {
        let p = Puzzle::parse("1 2 3\n4 5 6\n. 7 8\n", "p").unwrap();
        let SearchOutcome::Found(moves) = bfs(&p.start, &p.goal, 1_000_000) else {
            panic!("solvable");
        };
        assert_eq!(moves.len(), 2);
        p.verify(&moves).unwrap();
    }

    #[test]
    fn proves_the_swap_unsolvable() {
        let p = Puzzle::parse("2 1\n3 .\n", "p").unwrap();
        assert_eq!(
            bfs(&p.start, &p.goal, 1_000_000),
            SearchOutcome::Exhausted { states: 12 }
        );
    }

    #[test]
    fn counts_arrangements() {
        assert_eq!(arrangement_count(9, 1), 362_880);
        assert_eq!(arrangement_count(4, 2), 12);
        assert_eq!(arrangement_count(100, 1), u64::MAX);
    }
}
