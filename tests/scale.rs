//! The scale machinery against independent references (the streaming waste stripper is tested
//! against replay in `src/agents/strip.rs`): streamed solves against kept ones, `--out-moves` files against the puzzle's replay,
//! and the board geometry (open rectangle, flood fill) against brute force.

use crate::common;

use std::collections::VecDeque;

use common::{sbp, temp_file, temp_path};
use proptest::prelude::*;
use sbp::generate::{instance_rng, random_walls, solved, uniform};
use sbp::puzzle::geometry::{Rect, flood_fill, open_rectangle};
use sbp::puzzle::{Board, Cell, Dir, Move, Puzzle};
use sbp::solution::{KeptMoves, Status};
use sbp::solve::{SolveOptions, solve, solve_into};

fn board(rows: usize, cols: usize, blanks: usize, seed: u64) -> Puzzle {
    let mut rng = instance_rng(seed, &[rows as u64, cols as u64, blanks as u64]);
    uniform(&solved(rows, cols, blanks, &[]), &mut rng)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(common::cases(16, 64)))]

    /// A streamed solve hands out exactly the moves a kept solve returns.
    #[test]
    fn streamed_solve_equals_kept_solve(rows in 2usize..=8, cols in 2usize..=8, blanks in 1usize..=3, seed in any::<u64>()) {
        let p = board(rows, cols, blanks, seed);
        let kept = solve(&p, &SolveOptions::default());
        let mut sink = KeptMoves::default();
        let streamed = solve_into(&p, &SolveOptions::default(), &mut sink);
        prop_assert_eq!(kept.status, streamed.status);
        prop_assert!(streamed.moves.is_empty());
        prop_assert_eq!(&sink.moves, &kept.moves);
        prop_assert_eq!(&sink.phases, &kept.phases);
        prop_assert_eq!(streamed.stats.moves, kept.stats.moves);
        if kept.status == Status::Solved {
            prop_assert!(p.verify(&sink.moves).is_ok());
        }
    }

    /// `open_rectangle` is the bounding box of the open cells exactly when no wall lies inside.
    #[test]
    fn open_rectangle_matches_brute_force(rows in 1usize..=7, cols in 1usize..=7, walls in 0usize..10, frame in any::<bool>(), seed in any::<u64>()) {
        let mut rng = instance_rng(seed, &[rows as u64, cols as u64]);
        let mut wall = random_walls(rows, cols, walls.min(rows * cols - 1), &mut rng);
        if frame {
            wall.extend(0..cols);
        }
        let cells: Vec<Cell> = (0..rows * cols)
            .map(|i| if wall.contains(&i) && i != rows * cols - 1 { Cell::Wall } else { Cell::Blank })
            .collect();
        let b = Board::new(rows, cols, cells);
        let open: Vec<usize> = (0..rows * cols).filter(|&i| b.cell(i) != Cell::Wall).collect();
        let (r0, r1) = (open.iter().map(|i| i / cols).min().unwrap(), open.iter().map(|i| i / cols).max().unwrap());
        let (c0, c1) = (open.iter().map(|i| i % cols).min().unwrap(), open.iter().map(|i| i % cols).max().unwrap());
        let bbox = Rect { r0, c0, rows: r1 - r0 + 1, cols: c1 - c0 + 1 };
        let expected = (bbox.area() == open.len()).then_some(bbox);
        prop_assert_eq!(open_rectangle(&b), expected);
    }

    /// The flood fill reaches exactly the cells a breadth-first search reaches.
    #[test]
    fn flood_fill_matches_breadth_first_search(rows in 1usize..=8, cols in 1usize..=8, blocked in proptest::collection::vec(any::<bool>(), 64), start in 0usize..64) {
        let n = rows * cols;
        let start = start % n;
        let passable = |c: usize| !blocked[c] || c == start;
        let reach = flood_fill(Rect::board(rows, cols), cols, start, passable);
        let b = Board::new(rows, cols, vec![Cell::Blank; n]);
        let mut seen = vec![false; n];
        seen[start] = true;
        let mut queue = VecDeque::from([start]);
        while let Some(x) = queue.pop_front() {
            for d in Dir::ALL {
                if let Some(y) = b.neighbor(x, d) && !seen[y] && passable(y) {
                    seen[y] = true;
                    queue.push_back(y);
                }
            }
        }
        prop_assert_eq!(reach, seen);
    }
}

/// Reads a moves file (`label`+direction tokens separated by white space).
fn read_moves(p: &Puzzle, text: &str) -> Vec<Move> {
    text.split_whitespace()
        .map(|tok| {
            let (label, dir) = tok.split_at(tok.len() - 1);
            Move {
                tile: p
                    .tile(label)
                    .unwrap_or_else(|| panic!("unknown label {label}")),
                dir: Dir::from_letter(dir.chars().next().unwrap()).unwrap(),
            }
        })
        .collect()
}

#[test]
fn out_moves_writes_a_file_that_replays_to_the_goal() {
    let p = board(12, 12, 2, 5);
    let file = temp_file("scale-12x12.txt", &p.to_text(false));
    let moves_path = temp_path("scale-12x12.moves");
    let _ = std::fs::remove_file(&moves_path);
    let out = sbp(&[
        "solve",
        file.to_str().unwrap(),
        "--out-moves",
        moves_path.to_str().unwrap(),
        // The library's default planner, to compare with the in-memory solve below (auto's
        // improver runs on a clock, so its moves depend on the machine's speed).
        "--planner",
        "hybrid",
        "--format",
        "json",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(doc["status"], "solved");
    assert_eq!(doc["moves_file"], moves_path.to_str().unwrap());
    let text = std::fs::read_to_string(&moves_path).unwrap();
    let moves = read_moves(&p, &text);
    assert_eq!(doc["stats"]["moves"], moves.len());
    p.verify(&moves).unwrap();
    // The same moves as the in-memory solve, 16 to a line.
    assert_eq!(moves, solve(&p, &SolveOptions::default()).moves);
    assert!(text.lines().all(|l| l.split_whitespace().count() <= 16));
    // No temporary file is left beside it.
    let dir = moves_path.parent().unwrap();
    let leftovers = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(std::result::Result::ok)
        .filter(|e| {
            e.file_name()
                .to_string_lossy()
                .starts_with(".scale-12x12.moves")
        })
        .count();
    assert_eq!(leftovers, 0);
}

#[test]
fn out_moves_into_a_missing_directory_fails_cleanly() {
    let file = temp_file("scale-4x4.txt", &board(4, 4, 2, 1).to_text(false));
    let missing = temp_path("no-such-dir/solution.moves");
    let out = sbp(&[
        "solve",
        file.to_str().unwrap(),
        "--out-moves",
        missing.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no-such-dir"));
    assert!(!missing.exists());
}

#[test]
fn out_moves_and_animate_conflict() {
    let file = temp_file("scale-4x4b.txt", &board(4, 4, 2, 2).to_text(false));
    let out = sbp(&[
        "solve",
        file.to_str().unwrap(),
        "--out-moves",
        "x.moves",
        "--animate",
    ]);
    assert_eq!(out.status.code(), Some(2));
}
