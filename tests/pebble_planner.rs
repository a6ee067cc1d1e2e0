//! The complete pebble planner agrees with the verdict: on small walled boards of every
//! structure, every solvable arrangement is solved (its moves replayed on the start board);
//! on random walled boards of all sizes, every board the verdict calls solvable is solved;
//! with exact placement as the first pass, every line order solves random walks from the goal
//! on random walls and generated boards up to 16×16.

use crate::common;

use proptest::prelude::*;
use rand::SeedableRng;
use sbp::generate::{instance_rng, random_walk, random_walls, solved, uniform};
use sbp::pebble::planner::{FirstPass, PeelOrder, complete, complete_with};
use sbp::pebble::verdict::decide;
use sbp::puzzle::{Board, Cell, Move, Puzzle, Verdict};
use sbp::solution::Status;
use sbp::solve::{SolveOptions, solve};

fn key(c: Cell) -> i64 {
    match c {
        Cell::Blank => -1,
        Cell::Tile(t) => i64::from(t),
        Cell::Wall => unreachable!(),
    }
}

/// Every `stride`-th arrangement of the goal's pieces (lexicographic order).
fn arrangements(goal: &Board, stride: usize) -> Vec<Vec<Cell>> {
    let open: Vec<usize> = (0..goal.cells().len())
        .filter(|&i| goal.cell(i) != Cell::Wall)
        .collect();
    let mut pieces: Vec<Cell> = open.iter().map(|&i| goal.cell(i)).collect();
    pieces.sort_by_key(|&c| key(c));
    let mut out = Vec::new();
    let mut k = 0usize;
    loop {
        if k % stride == 0 {
            let mut cells = goal.cells().to_vec();
            for (&i, &c) in open.iter().zip(&pieces) {
                cells[i] = c;
            }
            out.push(cells);
        }
        k += 1;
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

fn shape(text: &str) -> (usize, usize, Vec<usize>) {
    let rows: Vec<&str> = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    let cols = rows[0].len();
    let walls = rows
        .iter()
        .enumerate()
        .flat_map(|(r, l)| {
            l.chars()
                .enumerate()
                .filter(|&(_, ch)| ch == '#')
                .map(move |(c, _)| r * cols + c)
        })
        .collect();
    (rows.len(), cols, walls)
}

fn plan_and_replay(p: &Puzzle) -> Result<Vec<Move>, String> {
    let (moves, _) = complete(p, &p.start, 2.0, None, &sbp::agents::complete_rectangle)
        .map_err(|e| e.to_string())?;
    let plain: Vec<Move> = moves.into_iter().map(|(m, _)| m).collect();
    p.verify(&plain).map_err(|e| e.to_string())?;
    Ok(plain)
}

/// Plans every (sampled) solvable arrangement of a shape with one to three blanks.
fn check_shape(text: &str, max_per_case: usize) -> usize {
    let (rows, cols, walls) = shape(text);
    let open = rows * cols - walls.len();
    let mut planned = 0;
    for blanks in 1..=3.min(open - 1) {
        let goal = solved(rows, cols, blanks, &walls);
        let total: usize = (blanks + 1..=open).product();
        let stride = (total / max_per_case).max(1);
        for cells in arrangements(&goal.goal, stride) {
            let p = Puzzle {
                labels: goal.labels.clone(),
                start: Board::new(rows, cols, cells),
                goal: goal.goal.clone(),
            };
            if decide(&p).verdict != Verdict::Solvable {
                continue;
            }
            if let Err(e) = plan_and_replay(&p) {
                panic!("{text}\n{}\n{e}", p.to_text(false));
            }
            planned += 1;
        }
        // Random walks from the goal are always solvable: they cover every shape.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(blanks as u64);
        for _ in 0..40 {
            let mut start = goal.goal.clone();
            random_walk(&mut start, 200, &mut rng);
            let p = Puzzle {
                labels: goal.labels.clone(),
                start,
                goal: goal.goal.clone(),
            };
            if let Err(e) = plan_and_replay(&p) {
                panic!("{text}\n{}\n{e}", p.to_text(false));
            }
            planned += 1;
        }
    }
    planned
}

#[test]
fn small_walled_boards_of_every_structure() {
    for text in [
        "....\n##..\n",
        "#.#\n...\n#.#\n#.#\n",
        ".#.\n...\n.#.\n",
        "...\n.#.\n..#\n",
        "....\n..##\n",
        "..#\n...\n#..\n",
        "..#..\n.....\n",
        "...#\n....\n",
        "..##\n....\n##..\n",
        "...\n.#.\n...\n",
        "...\n.#.\n...\n#.#\n",
        "#..\n...\n...\n",
        "..#...\n..####\n",
        "..#.\n..#.\n##..\n",
    ] {
        assert!(check_shape(text, 1500) > 0, "{text}");
    }
}

#[test]
fn thin_rings_with_one_blank() {
    // Two rings sharing a column, and a ring with a crossing corridor: no 2×3 window.
    for text in [".....\n.#.#.\n.....\n", ".......\n.#.#.#.\n.......\n"] {
        let (rows, cols, walls) = shape(text);
        let goal = solved(rows, cols, 1, &walls);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for _ in 0..20 {
            let mut start = goal.goal.clone();
            random_walk(&mut start, 500, &mut rng);
            let p = Puzzle {
                labels: goal.labels.clone(),
                start,
                goal: goal.goal.clone(),
            };
            plan_and_replay(&p).unwrap_or_else(|e| panic!("{}\n{e}", p.to_text(false)));
        }
    }
}

/// The batch of the README in small: boards as `sbp gen --size RxC --blanks B --walls W`
/// draws them, every one solved and replayed through `solve`.
#[test]
fn generated_walled_boards_are_all_solved() {
    let mut rng = instance_rng(20_240_601, &[]);
    for i in 0..150 {
        let rows = rand::RngExt::random_range(&mut rng, 3..=10usize);
        let cols = rand::RngExt::random_range(&mut rng, 3..=10usize);
        let w = rand::RngExt::random_range(&mut rng, 0..=rows * cols / 4);
        let mut r = instance_rng(i, &[rows as u64, cols as u64]);
        let walls = random_walls(rows, cols, w, &mut r);
        let open = rows * cols - walls.len();
        let blanks = rand::RngExt::random_range(&mut rng, 1..=(open / 4).max(1));
        let p = uniform(&solved(rows, cols, blanks, &walls), &mut r);
        let sol = solve(&p, &SolveOptions::default());
        assert_eq!(
            sol.status,
            Status::Solved,
            "{}\n{:?}",
            p.to_text(false),
            sol.failure
        );
        p.verify(&sol.moves).unwrap();
    }
}

/// Each of `cells` cells a wall with probability `density` percent (regions may split).
fn walls_by_density(cells: usize, density: usize, rng: &mut rand_chacha::ChaCha8Rng) -> Vec<usize> {
    (0..cells)
        .filter(|_| rand::RngExt::random_range(rng, 0..100) < density)
        .collect()
}

/// Exact placement as the first pass, in every line order: walled boards as `sbp gen` draws
/// them (a random walk from the goal), up to 16×16, all solved and replayed.
#[test]
fn exact_first_pass_solves_generated_walled_boards_in_every_order() {
    let mut rng = instance_rng(20_261_222, &[]);
    for i in 0..24u64 {
        let rows = rand::RngExt::random_range(&mut rng, 4..=16usize);
        let cols = rand::RngExt::random_range(&mut rng, 4..=16usize);
        let mut r = instance_rng(i, &[rows as u64, cols as u64]);
        let walls = random_walls(rows, cols, rows * cols / 10, &mut r);
        let blanks = 1 + (i as usize % 3);
        let goal = solved(rows, cols, blanks, &walls);
        let mut start = goal.goal.clone();
        random_walk(&mut start, 50 * rows * cols, &mut r);
        let p = Puzzle {
            labels: goal.labels.clone(),
            start,
            goal: goal.goal.clone(),
        };
        for order in PeelOrder::ALL
            .into_iter()
            .chain([PeelOrder::Mixed(i), PeelOrder::Greedy])
        {
            let (moves, _) = complete_with(
                &p,
                &p.start,
                2.0,
                None,
                &sbp::agents::complete_rectangle,
                FirstPass::Exact(order),
            )
            .unwrap_or_else(|e| panic!("{order:?}: {e}\n{}", p.to_text(false)));
            let plain: Vec<Move> = moves.into_iter().map(|(m, _)| m).collect();
            p.verify(&plain)
                .unwrap_or_else(|e| panic!("{order:?}: {e}\n{}", p.to_text(false)));
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(common::cases(12, 48)))]

    /// Exact placement as the first pass, in a line order drawn with the board: random walls
    /// (several regions allowed), a random walk from the goal (so solvable), always solved.
    #[test]
    fn exact_first_pass_solves_random_walks_on_random_walls(rows in 3usize..=7, cols in 3usize..=7, density in 0usize..30,
                                                            blanks in 1usize..=4, seed in 0u64..10_000) {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let cells = rows * cols;
        let walls = walls_by_density(cells, density, &mut rng);
        prop_assume!(cells - walls.len() > blanks);
        let goal = solved(rows, cols, blanks, &walls);
        let mut start = goal.goal.clone();
        random_walk(&mut start, 40 * cells, &mut rng);
        let p = Puzzle { labels: goal.labels.clone(), start, goal: goal.goal.clone() };
        let order = [PeelOrder::Longer, PeelOrder::RowsFirst, PeelOrder::ColumnsFirst, PeelOrder::Mixed(seed), PeelOrder::Greedy][seed as usize % 5];
        let planned = complete_with(&p, &p.start, 2.0, None, &sbp::agents::complete_rectangle, FirstPass::Exact(order));
        prop_assert!(planned.is_ok(), "{order:?} {:?}\n{}", planned.err(), p.to_text(false));
        let plain: Vec<Move> = planned.unwrap().0.into_iter().map(|(m, _)| m).collect();
        prop_assert!(p.verify(&plain).is_ok(), "{}", p.to_text(false));
    }

    /// Random walls (several regions allowed) and a uniformly random arrangement: whenever the
    /// verdict says solvable, the planner solves it.
    #[test]
    fn planner_agrees_with_the_verdict(rows in 3usize..=7, cols in 3usize..=7, density in 0usize..30,
                                       blanks in 1usize..=4, seed in 0u64..10_000) {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let cells = rows * cols;
        let walls = walls_by_density(cells, density, &mut rng);
        prop_assume!(cells - walls.len() > blanks);
        let goal = solved(rows, cols, blanks, &walls);
        let open: Vec<usize> = (0..cells).filter(|&c| goal.goal.cell(c) != Cell::Wall).collect();
        let mut pieces: Vec<Cell> = open.iter().map(|&c| goal.goal.cell(c)).collect();
        for i in (1..pieces.len()).rev() {
            let j = rand::RngExt::random_range(&mut rng, 0..=i);
            pieces.swap(i, j);
        }
        let mut start = goal.goal.cells().to_vec();
        for (&c, &x) in open.iter().zip(&pieces) {
            start[c] = x;
        }
        let p = Puzzle { labels: goal.labels.clone(), start: Board::new(rows, cols, start), goal: goal.goal.clone() };
        if decide(&p).verdict == Verdict::Solvable {
            prop_assert!(plan_and_replay(&p).is_ok(), "{}", p.to_text(false));
        }
    }
}
