//! The solvability verdict against exhaustive search: for every arrangement of small boards,
//! "solvable" must mean "in the set reachable from the goal" — on rectangles and on walled
//! boards of every structure the pebble-motion rules distinguish (trees, corridors, cut
//! vertices, several regions, cycles, 2-connected blocks), with one to three blanks.

use crate::common;

use std::collections::{HashSet, VecDeque};

use proptest::prelude::*;
use rand::SeedableRng;
use sbp::generate::{random_walk, solved};
use sbp::pebble::solvability;
use sbp::pebble::verdict::decide;
use sbp::puzzle::{Board, Cell, Puzzle, Verdict};

/// Every board reachable from `goal`.
fn reachable(goal: &Board) -> HashSet<Vec<Cell>> {
    let mut seen = HashSet::from([goal.cells().to_vec()]);
    let mut queue = VecDeque::from([goal.clone()]);
    while let Some(b) = queue.pop_front() {
        for mv in b.legal_moves() {
            let mut next = b.clone();
            next.apply(mv).unwrap();
            if seen.insert(next.cells().to_vec()) {
                queue.push_back(next);
            }
        }
    }
    seen
}

fn key(c: Cell) -> i64 {
    match c {
        Cell::Blank => -1,
        Cell::Tile(t) => i64::from(t),
        Cell::Wall => unreachable!(),
    }
}

/// All arrangements of the goal's pieces over its open cells (distinct up to blank order).
fn arrangements(goal: &Board) -> Vec<Vec<Cell>> {
    let open: Vec<usize> = (0..goal.cells().len())
        .filter(|&i| goal.cell(i) != Cell::Wall)
        .collect();
    let mut pieces: Vec<Cell> = open.iter().map(|&i| goal.cell(i)).collect();
    pieces.sort_by_key(|&c| key(c));
    let mut out = Vec::new();
    loop {
        let mut cells = goal.cells().to_vec();
        for (&i, &c) in open.iter().zip(&pieces) {
            cells[i] = c;
        }
        out.push(cells);
        let Some(i) = (0..pieces.len().saturating_sub(1))
            .rev()
            .find(|&i| key(pieces[i]) < key(pieces[i + 1]))
        else {
            break;
        };
        let j = (i + 1..pieces.len())
            .rev()
            .find(|&j| key(pieces[j]) > key(pieces[i]))
            .unwrap();
        pieces.swap(i, j);
        pieces[i + 1..].reverse();
    }
    out
}

/// Checks the verdict of every arrangement against the goal `goal`; returns (solvable,
/// unsolvable) counts.
fn check_against(labels: &[String], goal: &Board) -> (usize, usize) {
    let reach = reachable(goal);
    let mut counted = (0, 0);
    for cells in arrangements(goal) {
        let p = Puzzle {
            labels: labels.to_vec(),
            start: Board::new(goal.rows(), goal.cols(), cells.clone()),
            goal: goal.clone(),
        };
        let v = solvability(&p);
        let truth = reach.contains(&cells);
        assert_ne!(v.verdict, Verdict::Unknown, "decided");
        assert_eq!(
            v.verdict == Verdict::Solvable,
            truth,
            "\n{}\n{}\n{}",
            p.to_text(false),
            p.to_text(true).split("\n\n").nth(1).unwrap_or(""),
            v.reason
        );
        if truth {
            counted.0 += 1;
        } else {
            counted.1 += 1;
        }
    }
    counted
}

fn check_all(rows: usize, cols: usize, blanks: usize, walls: &[usize]) -> (usize, usize) {
    let goal = solved(rows, cols, blanks, walls);
    check_against(&goal.labels, &goal.goal)
}

/// A board shape drawn with `#` for walls and `.` for open cells, one line per row.
fn shape(text: &str) -> (usize, usize, Vec<usize>) {
    let rows: Vec<&str> = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    let cols = rows[0].len();
    let mut walls = Vec::new();
    for (r, line) in rows.iter().enumerate() {
        assert_eq!(line.len(), cols, "ragged shape");
        for (c, ch) in line.chars().enumerate() {
            if ch == '#' {
                walls.push(r * cols + c);
            }
        }
    }
    (rows.len(), cols, walls)
}

/// Every arrangement of `text`'s shape with 1, 2 and 3 blanks, against three goals each: the
/// solved one, its reverse (blanks first), and a random walk away from it.
fn check_shape(text: &str) -> usize {
    let (rows, cols, walls) = shape(text);
    let open = rows * cols - walls.len();
    let mut checked = 0;
    for blanks in 1..=3.min(open - 1) {
        let solved_goal = solved(rows, cols, blanks, &walls);
        let mut goals = vec![solved_goal.goal.clone()];
        // The reverse: the same pieces in reverse cell order.
        let open_cells: Vec<usize> = (0..rows * cols)
            .filter(|c| solved_goal.goal.cell(*c) != Cell::Wall)
            .collect();
        let mut cells = solved_goal.goal.cells().to_vec();
        for (k, &c) in open_cells.iter().enumerate() {
            cells[c] = solved_goal.goal.cell(open_cells[open_cells.len() - 1 - k]);
        }
        goals.push(Board::new(rows, cols, cells));
        let mut walked = solved_goal.goal.clone();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(blanks as u64);
        random_walk(&mut walked, 37, &mut rng);
        goals.push(walked);
        for goal in &goals {
            let (yes, no) = check_against(&solved_goal.labels, goal);
            checked += yes + no;
        }
    }
    checked
}

#[test]
fn two_by_two() {
    assert_eq!(check_all(2, 2, 1, &[]), (12, 12));
    assert_eq!(check_all(2, 2, 2, &[]), (12, 0));
    assert_eq!(check_all(2, 2, 3, &[]), (4, 0));
}

#[test]
fn two_by_three_and_three_by_two() {
    assert_eq!(check_all(2, 3, 1, &[]), (360, 360));
    assert_eq!(check_all(3, 2, 1, &[]), (360, 360));
    assert_eq!(check_all(2, 3, 2, &[]), (360, 0));
}

#[test]
fn three_by_three() {
    assert_eq!(check_all(3, 3, 1, &[]), (181_440, 181_440));
    assert_eq!(check_all(3, 3, 2, &[]), (181_440, 0));
}

#[test]
fn lines() {
    // 1×4 with one or two blanks: only the tile order matters.
    assert_eq!(check_all(1, 4, 1, &[]), (4, 20));
    assert_eq!(check_all(1, 4, 2, &[]), (6, 6));
}

#[test]
fn corridors_and_trees() {
    for text in [
        // A corridor with a bend.
        "....\n##..\n",
        // A T-junction with arms of two.
        "#.#\n...\n#.#\n#.#\n",
        // A plus.
        "#.#\n...\n#.#\n",
        // Two junctions (an H lying down).
        ".#.\n...\n.#.\n",
        // A comb: a spine with three teeth.
        "...\n.#.\n..#\n",
        // A junction with a long arm.
        "#.##\n....\n#.##\n",
    ] {
        assert!(check_shape(text) > 0, "{text}");
    }
}

#[test]
fn cut_vertices_and_blocks() {
    for text in [
        // A 2×2 square with a tail of two.
        "....\n..##\n",
        // A square with a tail on each side.
        "#..#\n....\n",
        // Two squares sharing a cell (a bowtie).
        "..#\n...\n#..\n",
        // Two squares joined by a corridor of one cell.
        "..#..\n.....\n",
        // A 2×3 block (two squares sharing an edge) with a tail.
        "...#\n....\n",
        // A square with a square-shaped loop hanging off a corner.
        "..##\n....\n##..\n",
    ] {
        assert!(check_shape(text) > 0, "{text}");
    }
}

#[test]
fn cycles_and_two_connected_regions() {
    for text in [
        // A ring around a wall.
        "...\n.#.\n...\n",
        // A ring with a tail.
        "...\n.#.\n...\n#.#\n",
        // 3×3 without a corner: 2-connected, not a cycle.
        "#..\n...\n...\n",
    ] {
        assert!(check_shape(text) > 0, "{text}");
    }
}

#[test]
fn several_regions() {
    for text in [
        // A square and a corridor separated by a wall column.
        "..#...\n..####\n",
        // A ring piece and a dead end.
        "..#.\n..#.\n##..\n",
        // Three pieces: a square, a pair and a single cell.
        "..#..\n..###\n###.#\n",
    ] {
        assert!(check_shape(text) > 0, "{text}");
    }
}

#[test]
fn several_regions_with_crossing_tiles_are_unsolvable() {
    let p = Puzzle::parse("1 . # 2 .\n\n2 . # 1 .\n", "p").unwrap();
    let v = decide(&p);
    assert_eq!(v.verdict, Verdict::Unsolvable);
    assert!(v.reason.contains("cross"), "{}", v.reason);
}

/// A walled board: random walls on an R×C grid (cells may end up in several regions).
fn walled_board(rows: usize, cols: usize, mask: u32, blanks: usize) -> Option<Puzzle> {
    let walls: Vec<usize> = (0..rows * cols).filter(|&c| mask >> c & 1 == 1).collect();
    let open = rows * cols - walls.len();
    if open < 2 || blanks >= open {
        return None;
    }
    Some(solved(rows, cols, blanks, &walls))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(common::cases(16, 64)))]

    /// On random walled boards up to 3×4 (any walls, so several regions and trees too), the
    /// verdict for a random arrangement against the goal agrees with exhaustive search.
    #[test]
    fn random_walled_boards(rows in 2usize..=3, cols in 2usize..=4, mask in 0u32..4096,
                            blanks in 1usize..=3, perm_seed in 0u64..1000) {
        let Some(goal) = walled_board(rows, cols, mask & ((1 << (rows * cols)) - 1), blanks) else {
            return Ok(());
        };
        let open: Vec<usize> = (0..rows * cols).filter(|&c| goal.goal.cell(c) != Cell::Wall).collect();
        prop_assume!(open.len() <= 9);
        // A uniformly shuffled arrangement of the pieces.
        let mut pieces: Vec<Cell> = open.iter().map(|&c| goal.goal.cell(c)).collect();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(perm_seed);
        for i in (1..pieces.len()).rev() {
            let j = rand::RngExt::random_range(&mut rng, 0..=i);
            pieces.swap(i, j);
        }
        let mut cells = goal.goal.cells().to_vec();
        for (&c, &x) in open.iter().zip(&pieces) {
            cells[c] = x;
        }
        let p = Puzzle { labels: goal.labels.clone(), start: Board::new(rows, cols, cells.clone()), goal: goal.goal.clone() };
        let truth = reachable(&goal.goal).contains(&cells);
        let v = decide(&p);
        prop_assert_eq!(v.verdict == Verdict::Solvable, truth, "{}\n{}", p.to_text(true), v.reason);
    }
}
