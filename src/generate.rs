//! Seeded instance generators: uniform over reachable arrangements, or random walks from the
//! goal.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::pebble::solvability;
use crate::puzzle::geometry::{Rect, flood_fill, open_rectangle};
pub use crate::puzzle::walk::random_walk;
use crate::puzzle::{Board, Cell, Puzzle, TileId, Verdict};

/// The solved board for `rows`×`cols` with the given wall cells and `blanks` blanks: tiles
/// labelled `1..=n` row-major over the open cells, blanks last. Returns the board and labels.
///
/// # Panics
/// If the walls leave fewer open cells than `blanks`.
pub fn solved(rows: usize, cols: usize, blanks: usize, walls: &[usize]) -> Puzzle {
    let open = rows * cols - walls.len();
    assert!(blanks >= 1 && blanks <= open, "need 1..=open blanks");
    let tiles = open - blanks;
    let mut cells = vec![Cell::Blank; rows * cols];
    for &w in walls {
        cells[w] = Cell::Wall;
    }
    let mut next = 0;
    for c in &mut cells {
        if *c == Cell::Blank && next < tiles {
            *c = Cell::Tile(next as TileId);
            next += 1;
        }
    }
    let board = Board::new(rows, cols, cells);
    let labels = (1..=tiles).map(|i| i.to_string()).collect();
    Puzzle {
        labels,
        start: board.clone(),
        goal: board,
    }
}

/// A start board drawn uniformly from the arrangements reachable from the goal, when the open
/// cells form a rectangle: a uniform shuffle, with two tiles swapped when one blank leaves it
/// in the wrong parity class (a bijection between the classes, so the draw stays uniform), and
/// on a single line the tiles kept in order with the blanks placed uniformly. Walled boards of
/// other shapes get a random walk of `50 × open cells` moves instead (uniformity is not
/// available there). `O(cells)` for rectangles.
///
/// # Panics
/// Never: the shuffle draws exactly as many tiles as the goal has non-blank open cells.
pub fn uniform(goal: &Puzzle, rng: &mut ChaCha8Rng) -> Puzzle {
    let Some(Rect {
        rows: h, cols: w, ..
    }) = open_rectangle(&goal.goal)
    else {
        let open = goal.goal.cells().len() - goal.goal.wall_count();
        return scrambled(goal, 50 * open, rng);
    };
    let open: Vec<usize> = (0..goal.goal.cells().len())
        .filter(|&i| goal.goal.cell(i) != Cell::Wall)
        .collect();
    let mut pieces: Vec<Cell> = open.iter().map(|&i| goal.goal.cell(i)).collect();
    if h == 1 || w == 1 {
        // Keep the tile order; choose which cells are blank.
        let tiles: Vec<Cell> = pieces
            .iter()
            .copied()
            .filter(|c| *c != Cell::Blank)
            .collect();
        let blanks = pieces.len() - tiles.len();
        let mut is_blank: Vec<bool> = (0..pieces.len()).map(|k| k < blanks).collect();
        shuffle(&mut is_blank, rng);
        let mut next = tiles.into_iter();
        for (k, slot) in pieces.iter_mut().enumerate() {
            *slot = if is_blank[k] {
                Cell::Blank
            } else {
                next.next().expect("as many tiles as non-blank slots")
            };
        }
    } else {
        shuffle(&mut pieces, rng);
    }
    let mut cells = goal.goal.cells().to_vec();
    for (&i, &c) in open.iter().zip(&pieces) {
        cells[i] = c;
    }
    let mut p = Puzzle {
        labels: goal.labels.clone(),
        start: Board::new(goal.rows(), goal.cols(), cells),
        goal: goal.goal.clone(),
    };
    if solvability(&p).verdict == Verdict::Unsolvable {
        // One blank and the wrong parity: swap the first two tiles in cell order.
        let tiles: Vec<usize> = open
            .iter()
            .copied()
            .filter(|&i| matches!(p.start.cell(i), Cell::Tile(_)))
            .take(2)
            .collect();
        let mut cells = p.start.cells().to_vec();
        cells.swap(tiles[0], tiles[1]);
        p.start = Board::new(p.rows(), p.cols(), cells);
    }
    p
}

/// A start board `k` random moves away from the goal (see [`random_walk`]). `O(k · blanks)`.
pub fn scrambled(goal: &Puzzle, k: usize, rng: &mut ChaCha8Rng) -> Puzzle {
    let mut board = goal.goal.clone();
    random_walk(&mut board, k, rng);
    Puzzle {
        labels: goal.labels.clone(),
        start: board,
        goal: goal.goal.clone(),
    }
}

/// `count` random wall cells that leave the open cells connected (tried in random order;
/// cells whose removal would disconnect are skipped). `O(count · cells)`.
pub fn random_walls(rows: usize, cols: usize, count: usize, rng: &mut ChaCha8Rng) -> Vec<usize> {
    let n = rows * cols;
    let mut order: Vec<usize> = (0..n).collect();
    shuffle(&mut order, rng);
    let mut wall = vec![false; n];
    let mut walls = Vec::new();
    for cell in order {
        if walls.len() == count {
            break;
        }
        wall[cell] = true;
        if connected(rows, cols, &wall) {
            walls.push(cell);
        } else {
            wall[cell] = false;
        }
    }
    walls.sort_unstable();
    walls
}

/// True when the non-wall cells form one 4-connected region (and there is at least one).
fn connected(rows: usize, cols: usize, wall: &[bool]) -> bool {
    let Some(first) = (0..rows * cols).find(|&i| !wall[i]) else {
        return false;
    };
    let reach = flood_fill(Rect::board(rows, cols), cols, first, |c| !wall[c]);
    reach.iter().filter(|&&r| r).count() == wall.iter().filter(|w| !**w).count()
}

fn shuffle<T>(items: &mut [T], rng: &mut ChaCha8Rng) {
    for i in (1..items.len()).rev() {
        let j = rng.random_range(0..=i);
        items.swap(i, j);
    }
}

/// A generator seeded from a user seed and an instance's coordinates, so that every run,
/// shard and job count derives the same instance (SplitMix64 mixing of the parts).
pub fn instance_rng(seed: u64, parts: &[u64]) -> ChaCha8Rng {
    let mut h = splitmix(seed);
    for &p in parts {
        h = splitmix(h ^ p);
    }
    ChaCha8Rng::seed_from_u64(h)
}

fn splitmix(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_boards_are_solvable() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for (r, c, b) in [(3, 3, 1), (4, 4, 1), (4, 4, 2), (2, 5, 1), (1, 6, 2)] {
            for _ in 0..20 {
                let p = uniform(&solved(r, c, b, &[]), &mut rng);
                assert_eq!(solvability(&p).verdict, Verdict::Solvable);
                assert_eq!(p.blank_count(), b);
            }
        }
    }

    #[test]
    fn scramble_stays_reachable() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let walls = random_walls(4, 4, 3, &mut rng);
        assert_eq!(walls.len(), 3);
        let p = scrambled(&solved(4, 4, 1, &walls), 40, &mut rng);
        assert_eq!(p.wall_count(), 3);
        assert_ne!(solvability(&p).verdict, Verdict::Unsolvable);
    }

    #[test]
    fn instance_rng_depends_on_every_part() {
        let a = instance_rng(1, &[4, 4, 2, 0]).random_range(0..u64::MAX);
        let b = instance_rng(1, &[4, 4, 2, 1]).random_range(0..u64::MAX);
        let c = instance_rng(1, &[4, 4, 2, 0]).random_range(0..u64::MAX);
        assert_ne!(a, b);
        assert_eq!(a, c);
    }
}
