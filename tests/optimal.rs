//! The optimal and bounded planners against independent references: a breadth-first distance
//! table over every arrangement of small boards (written here, on packed cells),
//! replay of every solution, and the known optimum of Korf's instances.

use crate::common;

use std::collections::hash_map::Entry;
use std::sync::{Arc, LazyLock, Mutex};

use ahash::AHashMap;

use proptest::prelude::*;
use sbp::generate::{instance_rng, random_walls, scrambled, solved, uniform};
use sbp::optimal::heuristic::{Bound, manhattan_conflicts, positions};
use sbp::optimal::{Goal, OptimalOptions, PartitionSpec, PdbDir, search, tables};
use sbp::puzzle::{Board, Cell, Puzzle};
use sbp::solution::{Planner, Status};
use sbp::solve::{SolveOptions, solve};

/// Packs a board's cells (4 bits each; at most 16 cells and 15 tiles).
fn pack(b: &Board) -> u64 {
    b.cells().iter().enumerate().fold(0u64, |acc, (i, c)| {
        acc | (match c {
            Cell::Tile(t) => u64::from(*t) + 1,
            Cell::Blank => 0,
            Cell::Wall => 15,
        }) << (4 * i)
    })
}

/// Breadth-first distances from the goal to every reachable arrangement, computed once per
/// goal for the whole test binary (the proptests reuse them).
fn distance_table(goal: &Board) -> Arc<AHashMap<u64, u32>> {
    type Tables = AHashMap<(usize, usize, u64), Arc<AHashMap<u64, u32>>>;
    static TABLES: LazyLock<Mutex<Tables>> = LazyLock::new(Default::default);
    let key = (goal.rows(), goal.cols(), pack(goal));
    if let Some(t) = TABLES.lock().unwrap().get(&key) {
        return Arc::clone(t);
    }
    let table = Arc::new(breadth_first(goal));
    TABLES.lock().unwrap().insert(key, Arc::clone(&table));
    table
}

/// Layer-by-layer breadth-first search over packed boards (the 4-bit cells of [`pack`]): a
/// move swaps a blank nibble with a neighbouring tile nibble. Independent of the crate's own
/// search code; only `pack` reads the `Board`.
fn breadth_first(goal: &Board) -> AHashMap<u64, u32> {
    let (rows, cols) = (goal.rows(), goal.cols());
    let nibble = |s: u64, i: usize| (s >> (4 * i)) & 15;
    let start = pack(goal);
    let mut dist = AHashMap::from_iter([(start, 0u32)]);
    let mut layer = vec![start];
    let mut d = 0;
    while !layer.is_empty() {
        d += 1;
        let mut next = Vec::new();
        for &s in &layer {
            for b in (0..rows * cols).filter(|&b| nibble(s, b) == 0) {
                let (r, c) = (b / cols, b % cols);
                let around = [
                    (r > 0).then(|| b - cols),
                    (r + 1 < rows).then(|| b + cols),
                    (c > 0).then(|| b - 1),
                    (c + 1 < cols).then(|| b + 1),
                ];
                for from in around.into_iter().flatten() {
                    let t = nibble(s, from);
                    if t == 0 || t == 15 {
                        continue; // a blank or a wall
                    }
                    let moved = s & !(15 << (4 * from)) | t << (4 * b);
                    if let Entry::Vacant(e) = dist.entry(moved) {
                        e.insert(d);
                        next.push(moved);
                    }
                }
            }
        }
        layer = next;
    }
    dist
}

fn pdb_dir(name: &str) -> PdbDir {
    let dir = common::temp_path(&format!("pdb-{name}"));
    PdbDir::path(&dir)
}

fn small_patterns(name: &str, max_entries: u64) -> OptimalOptions {
    OptimalOptions {
        pdb_dir: pdb_dir(name),
        partition: PartitionSpec::Auto { max_entries },
        ..OptimalOptions::default()
    }
}

/// Optimal lengths by both engines against the distance table on `count` uniform boards; IDA*
/// runs on tables of at most `max_entries` placements each.
fn check_against_bfs(goal: &Puzzle, count: usize, seed: u64, name: &str, max_entries: u64) {
    let table = distance_table(&goal.goal);
    let exhaustive = small_patterns(name, max_entries);
    let ida = OptimalOptions {
        exhaustive_limit: 0,
        ..exhaustive
    };
    for i in 0..count {
        let mut rng = instance_rng(seed, &[i as u64]);
        let p = uniform(goal, &mut rng);
        let want = table[&pack(&p.start)] as usize;
        for (engine, options) in [("bfs", &exhaustive), ("ida", &ida)] {
            let out = search(&p, Goal::Optimal, options).unwrap();
            let moves = out.moves.expect("solvable");
            assert_eq!(
                moves.len(),
                want,
                "{engine} on {name} #{i}:\n{}",
                p.to_text(true)
            );
            assert_eq!(out.lower_bound, want);
            p.verify(&moves).unwrap();
        }
    }
}

#[test]
fn optimal_equals_bfs_on_3x3() {
    check_against_bfs(&solved(3, 3, 1, &[]), 600, 1, "3x3b1", 4000);
    check_against_bfs(&solved(3, 3, 2, &[]), 600, 2, "3x3b2", 4000);
}

#[test]
fn optimal_equals_bfs_on_2x4() {
    check_against_bfs(&solved(2, 4, 1, &[]), 600, 3, "2x4b1", 4000);
    check_against_bfs(&solved(2, 4, 2, &[]), 600, 4, "2x4b2", 4000);
}

// 2×5 (1.8 million arrangements per table) in two tests, so that they run in parallel; 5-tile
// tables keep IDA* quick there.
#[test]
fn optimal_equals_bfs_on_2x5_with_one_blank() {
    check_against_bfs(&solved(2, 5, 1, &[]), 100, 5, "2x5b1", 1 << 15);
}

#[test]
fn optimal_equals_bfs_on_2x5_with_two_blanks() {
    check_against_bfs(&solved(2, 5, 2, &[]), 60, 6, "2x5b2", 1 << 15);
}

#[test]
fn optimal_equals_bfs_on_walled_boards() {
    // 3×3 with the centre walled (a ring), 3×4 with two inner walls (a ring of ten), 4×4 with
    // six random walls (kept connected).
    check_against_bfs(&solved(3, 3, 1, &[4]), 200, 7, "ring-b1", 4000);
    check_against_bfs(&solved(3, 3, 2, &[4]), 200, 8, "ring-b2", 4000);
    check_against_bfs(&solved(3, 4, 3, &[5, 6]), 200, 9, "3x4w2-b3", 4000);
    let walls = random_walls(4, 4, 6, &mut instance_rng(10, &[]));
    check_against_bfs(&solved(4, 4, 2, &walls), 100, 10, "4x4w6-b2", 4000);
}

#[test]
fn ida_and_bidirectional_bfs_agree_on_3x4() {
    // Too many arrangements for a table here (239 million): the two engines check each other,
    // each checked against the table on the boards above.
    for blanks in [1, 2] {
        let goal = solved(3, 4, blanks, &[]);
        let bfs = OptimalOptions {
            exhaustive_limit: u64::MAX,
            ..small_patterns("3x4", 1 << 17)
        };
        let ida = OptimalOptions {
            exhaustive_limit: 0,
            ..bfs
        };
        for i in 0..6 {
            let mut rng = instance_rng(11, &[blanks as u64, i]);
            let p = uniform(&goal, &mut rng);
            let a = search(&p, Goal::Optimal, &bfs).unwrap().moves.unwrap();
            let b = search(&p, Goal::Optimal, &ida).unwrap().moves.unwrap();
            assert_eq!(a.len(), b.len(), "{}", p.to_text(false));
            p.verify(&a).unwrap();
            p.verify(&b).unwrap();
        }
    }
}

#[test]
fn two_blank_4x4_boards_are_solved_optimally() {
    // Two admissible bounds (5-5-5 and 4-4-4-3 tables) must give the same length, and short
    // scrambles are checked against bidirectional search.
    let goal = solved(4, 4, 2, &[]);
    let a = OptimalOptions {
        exhaustive_limit: 0,
        partition: PartitionSpec::parse("5-5-4").unwrap(),
        pdb_dir: pdb_dir("4x4b2"),
        ..OptimalOptions::default()
    };
    let b = OptimalOptions {
        partition: PartitionSpec::parse("4-4-3-3").unwrap(),
        ..a
    };
    for i in 0..3 {
        let mut rng = instance_rng(12, &[i]);
        let p = scrambled(&goal, 200, &mut rng);
        let x = search(&p, Goal::Optimal, &a).unwrap().moves.unwrap();
        let y = search(&p, Goal::Optimal, &b).unwrap().moves.unwrap();
        assert_eq!(x.len(), y.len(), "{}", p.to_text(false));
        p.verify(&x).unwrap();
        p.verify(&y).unwrap();
    }
    let bfs = OptimalOptions {
        exhaustive_limit: u64::MAX,
        ..a
    };
    for i in 0..10 {
        let mut rng = instance_rng(13, &[i]);
        let p = scrambled(&goal, 24, &mut rng);
        let x = search(&p, Goal::Optimal, &a).unwrap().moves.unwrap();
        let y = search(&p, Goal::Optimal, &bfs).unwrap().moves.unwrap();
        assert_eq!(x.len(), y.len(), "{}", p.to_text(false));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(common::cases(16, 64)))]

    /// Every bound is admissible: Manhattan with conflicts and the pattern databases never
    /// exceed the true distance, with one or two blanks, with and without walls.
    #[test]
    fn bounds_never_exceed_the_distance(seed in any::<u64>(), blanks in 1usize..=2, walled in any::<bool>()) {
        let goal = if walled { solved(3, 3, blanks, &[4]) } else { solved(3, 3, blanks, &[]) };
        let table = distance_table(&goal.goal);
        let mut rng = instance_rng(seed, &[]);
        let p = uniform(&goal, &mut rng);
        let d = table[&pack(&p.start)] as usize;
        prop_assert!(manhattan_conflicts(&p) <= d);
        let t = tables(&p, &small_patterns("admissible", 600)).unwrap();
        let g = sbp::optimal::geometry::Geometry::of(&p.start).unwrap();
        let (_, h) = t.bound.init(&positions(&g, &p.start, p.tile_count()));
        prop_assert!(h as usize <= d, "pdb {h} > {d}");
    }

    /// Bounded search: within W of the bound it reports, and the bound is below the optimum.
    #[test]
    fn bounded_is_within_its_weight(seed in any::<u64>(), blanks in 1usize..=2, w in 1.0f64..3.0) {
        let goal = solved(3, 3, blanks, &[]);
        let table = distance_table(&goal.goal);
        let mut rng = instance_rng(seed, &[]);
        let p = uniform(&goal, &mut rng);
        let opt = table[&pack(&p.start)] as usize;
        let options = OptimalOptions { weight: w, ..small_patterns("bounded", 600) };
        let out = search(&p, Goal::Bounded, &options).unwrap();
        let moves = out.moves.unwrap();
        p.verify(&moves).unwrap();
        prop_assert!(out.lower_bound <= opt);
        prop_assert!(moves.len() as f64 <= w * out.lower_bound as f64 + 1e-9);
        prop_assert!(moves.len() >= opt);
    }
}

#[test]
fn bounded_on_5x5_stays_within_the_weight() {
    // Small (4-tile) tables keep the test fast; W = 1.5 on 5×5 needs the default 5-tile tables
    // and is measured in the README.
    for blanks in [1, 2] {
        let goal = solved(5, 5, blanks, &[]);
        for w in [2.0, 3.0] {
            let options =
                SolveOptions::default()
                    .planner(Planner::Bounded)
                    .optimal(OptimalOptions {
                        weight: w,
                        ..small_patterns("5x5", 400_000)
                    });
            for i in 0..3 {
                let mut rng = instance_rng(14, &[blanks as u64, i]);
                let p = uniform(&goal, &mut rng);
                let sol = solve(&p, &options);
                assert_eq!(sol.status, Status::Solved, "{:?}", sol.failure);
                p.verify(&sol.moves).unwrap();
                let lb = sol.stats.lower_bound;
                assert!(lb >= manhattan_conflicts(&p).min(sol.moves.len()));
                assert!(
                    sol.moves.len() as f64 <= w * lb as f64,
                    "{} > {w}·{lb}",
                    sol.moves.len()
                );
            }
        }
    }
}

#[test]
fn anytime_improves_and_never_breaks_the_bound() {
    let goal = solved(3, 3, 1, &[]);
    let table = distance_table(&goal.goal);
    for i in 0..20 {
        let mut rng = instance_rng(15, &[i]);
        let p = uniform(&goal, &mut rng);
        let opt = table[&pack(&p.start)] as usize;
        let options = OptimalOptions {
            weight: 3.0,
            anytime: true,
            time_limit: Some(std::time::Duration::from_secs(20)),
            ..small_patterns("anytime", 600)
        };
        let out = search(&p, Goal::Bounded, &options).unwrap();
        // Given time, the anytime search drains its open list: optimal and proven so.
        assert!(out.complete);
        assert_eq!(out.moves.unwrap().len(), opt);
        assert_eq!(out.lower_bound, opt);
    }
}

#[test]
fn a_node_limit_reports_the_complete_planners_solution_and_a_true_bound() {
    let p = Puzzle::read_file(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/puzzles/15-1blank.txt"
    )))
    .unwrap();
    let options = SolveOptions::default()
        .planner(Planner::Optimal)
        .optimal(OptimalOptions {
            max_nodes: Some(5000),
            ..small_patterns("limit", 1 << 16)
        });
    let sol = solve(&p, &options);
    assert_eq!(sol.status, Status::Failed);
    assert!(!sol.stats.optimal);
    p.verify(&sol.moves).unwrap();
    // Korf's instance 1 has optimum 57.
    assert!(sol.stats.lower_bound <= 57 && sol.stats.lower_bound >= manhattan_conflicts(&p));
    assert!(sol.moves.len() > 57);
    assert_eq!(
        sol.failure,
        Some(sbp::Failure::NodeLimit { limit: 5000 }).map(|why| sbp::Failure::NotProven {
            why: Box::new(why),
            moves: sol.moves.len(),
            lower_bound: sol.stats.lower_bound
        })
    );
}

/// All of Korf's 100 with the published lengths. Needs the one-blank 7-7-1 tables (115 MB,
/// built once into the cache directory, a few minutes):
/// `cargo test --release --test tests optimal::korf -- --ignored`.
#[test]
#[ignore = "full tier: needs the one-blank 7-7-1 pattern databases (115 MB, built once into the cache in a few minutes): cargo test --release --test tests optimal::korf -- --ignored"]
fn korf_100_have_the_published_lengths() {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/data/korf100.txt")).unwrap();
    let all = sbp::experiment::korf::read_korf(&text, "korf100.txt").unwrap();
    let options = OptimalOptions {
        partition: PartitionSpec::parse("7-7-1").unwrap(),
        ..OptimalOptions::default()
    };
    for k in &all {
        let out = search(&k.puzzle, Goal::Optimal, &options).unwrap();
        let moves = out.moves.unwrap();
        k.puzzle.verify(&moves).unwrap();
        assert_eq!(moves.len(), k.optimal, "instance {}", k.id);
    }
}
