//! The solvability verdict against exhaustive search: for every arrangement of small boards,
//! "solvable" must mean "in the set reachable from the goal".

use std::collections::{HashSet, VecDeque};

use sbp::puzzle::generate::solved;
use sbp::puzzle::solvability::structural_verdict;
use sbp::puzzle::{Board, Cell, Puzzle, Verdict, solvability};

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

/// All arrangements of the goal's pieces over its open cells (distinct up to blank order).
fn arrangements(goal: &Board) -> Vec<Vec<Cell>> {
    let open: Vec<usize> = (0..goal.cells().len())
        .filter(|&i| goal.cell(i) != Cell::Wall)
        .collect();
    let mut pieces: Vec<Cell> = open.iter().map(|&i| goal.cell(i)).collect();
    pieces.sort_by_key(|c| match c {
        Cell::Blank => -1,
        Cell::Tile(t) => *t as i32,
        Cell::Wall => unreachable!(),
    });
    let mut out = Vec::new();
    // Heap-free lexicographic next-permutation enumeration handles repeated blanks.
    let key = |c: &Cell| match c {
        Cell::Blank => -1,
        Cell::Tile(t) => *t as i32,
        Cell::Wall => unreachable!(),
    };
    loop {
        let mut cells = goal.cells().to_vec();
        for (&i, &c) in open.iter().zip(&pieces) {
            cells[i] = c;
        }
        out.push(cells);
        let Some(i) = (0..pieces.len().saturating_sub(1))
            .rev()
            .find(|&i| key(&pieces[i]) < key(&pieces[i + 1]))
        else {
            break;
        };
        let j = (i + 1..pieces.len())
            .rev()
            .find(|&j| key(&pieces[j]) > key(&pieces[i]))
            .unwrap();
        pieces.swap(i, j);
        pieces[i + 1..].reverse();
    }
    out
}

fn check_all(rows: usize, cols: usize, blanks: usize, walls: &[usize]) -> (usize, usize) {
    let goal = solved(rows, cols, blanks, walls);
    let reach = reachable(&goal.goal);
    let mut counted = (0, 0);
    for cells in arrangements(&goal.goal) {
        let p = Puzzle {
            labels: goal.labels.clone(),
            start: Board::new(rows, cols, cells.clone()),
            goal: goal.goal.clone(),
        };
        let v = solvability(&p);
        let truth = reach.contains(&cells);
        assert_ne!(v.verdict, Verdict::Unknown, "{rows}x{cols} decided");
        assert_eq!(
            v.verdict == Verdict::Solvable,
            truth,
            "{rows}x{cols} b={blanks} walls={walls:?}:\n{}\n{}",
            p.to_text(false),
            v.reason
        );
        if truth {
            counted.0 += 1
        } else {
            counted.1 += 1
        }
    }
    counted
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
fn lines_and_walled_boards() {
    // 1×4 with one or two blanks: only the tile order matters.
    assert_eq!(check_all(1, 4, 1, &[]), (4, 20));
    assert_eq!(check_all(1, 4, 2, &[]), (6, 6));
    // 2×3 with one wall, and a 3×3 ring (centre wall).
    let (yes, no) = check_all(2, 3, 1, &[1]);
    assert!(yes > 0 && no > 0);
    let (yes, no) = check_all(3, 3, 1, &[4]);
    assert!(yes > 0 && no > 0);
}

/// The structural rules (cycles; Wilson's theorem on 2-connected regions) against exhaustive
/// search, on every arrangement of walled boards small enough to enumerate.
fn check_structural(rows: usize, cols: usize, blanks: usize, walls: &[usize]) -> usize {
    let goal = solved(rows, cols, blanks, walls);
    let reach = reachable(&goal.goal);
    let mut decided = 0;
    for cells in arrangements(&goal.goal) {
        let p = Puzzle {
            labels: goal.labels.clone(),
            start: Board::new(rows, cols, cells.clone()),
            goal: goal.goal.clone(),
        };
        let v = structural_verdict(&p).expect("a cycle or a 2-connected region");
        assert_eq!(
            v.verdict == Verdict::Solvable,
            reach.contains(&cells),
            "{}\n{}",
            p.to_text(false),
            v.reason
        );
        decided += 1;
    }
    decided
}

#[test]
fn structural_rules_match_exhaustive_search() {
    // A ring (3×3 around a centre wall): a cycle.
    assert_eq!(check_structural(3, 3, 1, &[4]), 40_320);
    assert_eq!(check_structural(3, 3, 2, &[4]), 20_160);
    // 3×3 without a corner, and 3×4 without one inner cell: 2-connected, not cycles.
    assert_eq!(check_structural(3, 3, 1, &[0]), 40_320);
    assert_eq!(check_structural(3, 3, 2, &[0]), 20_160);
    assert_eq!(check_structural(3, 3, 3, &[0]), 6_720);
    assert_eq!(check_structural(3, 4, 5, &[5]), 332_640);
    // A region with a cut vertex gets no structural verdict.
    let p = solved(2, 3, 1, &[1]);
    assert!(structural_verdict(&p).is_none());
}
