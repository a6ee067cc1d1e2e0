//! The auto planner and the improver: the improver never lengthens a solution and its output
//! always replays (random boards with walls, sliding rules); the auto planner is never longer
//! than the hybrid planner (also on maps with agents, where it runs rotation-free MAPF); every
//! length it calls optimal equals breadth-first search.

use std::time::{Duration, Instant};

use crate::mapf_check;

use proptest::prelude::*;
use sbp::generate::{instance_rng, random_walls, solved, uniform};
use sbp::improve::{ImproveOptions, cancel_pairs, cut_cycles, improve};
use sbp::mapf::schedule::parallelize;
use sbp::mapf::{Instance, Rules, validate};
use sbp::optimal::{OptimalOptions, PdbDir};
use sbp::pebble::solvability;
use sbp::puzzle::movingai::{Agents, read_map_file, read_scen_file};
use sbp::puzzle::search::{SearchOutcome, bfs};
use sbp::puzzle::{Board, Move, Puzzle, Verdict};
use sbp::{Planner, SolveOptions, Status, solve};

/// A random board with `walls` random walls (kept connected) and `blanks` blanks, or `None`
/// when it is unsolvable.
fn walled(rows: usize, cols: usize, walls: usize, blanks: usize, seed: u64) -> Option<Puzzle> {
    let mut rng = instance_rng(seed, &[rows as u64, cols as u64, walls as u64]);
    let walls = random_walls(rows, cols, walls, &mut rng);
    let open = rows * cols - walls.len();
    if blanks >= open {
        return None;
    }
    let p = uniform(&solved(rows, cols, blanks, &walls), &mut rng);
    (solvability(&p).verdict == Verdict::Solvable).then_some(p)
}

fn hybrid() -> SolveOptions {
    SolveOptions::default().planner(Planner::Hybrid)
}

/// Auto with a short budget and tables in memory only (nothing written to the user's cache).
fn auto(budget_ms: u64) -> SolveOptions {
    SolveOptions::default()
        .planner(Planner::Auto)
        .time_limit(Some(Duration::from_millis(budget_ms)))
        .optimal(OptimalOptions {
            pdb_dir: PdbDir::Memory,
            ..OptimalOptions::default()
        })
}

/// Some random legal moves from the start (a wasteful "solution" to a scrambled goal).
fn random_walk(p: &Puzzle, steps: usize, seed: u64) -> Vec<Move> {
    let mut board = p.start.clone();
    let mut moves = Vec::new();
    let mut x = seed | 1;
    for _ in 0..steps {
        let legal = board.legal_moves();
        if legal.is_empty() {
            break;
        }
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        let m = legal[(x % legal.len() as u64) as usize];
        board.apply(m).unwrap();
        moves.push(m);
    }
    moves
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn the_improver_never_lengthens_and_always_replays(
        rows in 3usize..=7, cols in 3usize..=7, walls in 0usize..=6, blanks in 1usize..=4,
        seed in any::<u64>(),
    ) {
        let Some(p) = walled(rows, cols, walls, blanks, seed) else { return Ok(()) };
        let sol = solve(&p, &hybrid());
        prop_assume!(sol.status == Status::Solved);
        let (out, report) = improve(&p.start, &sol.moves, &ImproveOptions::default());
        prop_assert!(out.len() <= sol.moves.len());
        prop_assert_eq!(report.after, out.len());
        prop_assert!(p.verify(&out).is_ok(), "improved moves do not replay");
    }

    #[test]
    fn the_improver_keeps_the_end_of_any_legal_walk(
        rows in 3usize..=6, cols in 3usize..=6, walls in 0usize..=5, blanks in 1usize..=5,
        steps in 0usize..300, seed in any::<u64>(),
    ) {
        let Some(p) = walled(rows, cols, walls, blanks, seed) else { return Ok(()) };
        let walk = random_walk(&p, steps, seed);
        let end = p.start.replay(&walk).unwrap();
        let (out, _) = improve(&p.start, &walk, &ImproveOptions::default());
        prop_assert!(out.len() <= walk.len());
        prop_assert_eq!(p.start.replay(&out).unwrap(), end.clone());
        let cancelled = cancel_pairs(&walk);
        prop_assert_eq!(p.start.replay(&cancelled).unwrap(), end.clone());
        let cut = cut_cycles(&p.start, &walk).unwrap();
        prop_assert_eq!(p.start.replay(&cut).unwrap(), end);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn auto_is_never_longer_than_hybrid(
        rows in 2usize..=6, cols in 2usize..=6, walls in 0usize..=4, blanks in 1usize..=3,
        seed in any::<u64>(),
    ) {
        let Some(p) = walled(rows, cols, walls, blanks, seed) else { return Ok(()) };
        let h = solve(&p, &hybrid());
        let a = solve(&p, &auto(300));
        prop_assert_eq!(h.status, Status::Solved);
        prop_assert_eq!(a.status, Status::Solved, "{:?}", a.failure);
        prop_assert!(a.moves.len() <= h.moves.len(), "auto {} > hybrid {}", a.moves.len(), h.moves.len());
        prop_assert!(p.verify(&a.moves).is_ok());
        prop_assert!(a.stats.lower_bound <= a.moves.len());
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(8))]

    /// Walled boards above the bounded tier (more than 64 open cells), where exact placement's
    /// restarts run: never longer than the hybrid, and the answer replays.
    #[test]
    fn auto_on_larger_walled_boards_is_never_longer_than_hybrid(
        rows in 9usize..=12, cols in 9usize..=12, walls in 4usize..=14, blanks in 1usize..=2,
        seed in any::<u64>(),
    ) {
        let Some(p) = walled(rows, cols, walls, blanks, seed) else { return Ok(()) };
        prop_assume!(sbp::solve::auto::settle_fits(&p, sbp::solve::auto::tier(&p, &OptimalOptions::default())));
        let h = solve(&p, &hybrid());
        let a = solve(&p, &auto(400));
        prop_assert_eq!(h.status, Status::Solved);
        prop_assert_eq!(a.status, Status::Solved, "{:?}", a.failure);
        prop_assert!(a.moves.len() <= h.moves.len(), "auto {} > hybrid {}", a.moves.len(), h.moves.len());
        prop_assert!(p.verify(&a.moves).is_ok());
    }
}

#[test]
fn every_length_auto_calls_optimal_is_the_bfs_optimum() {
    let mut claimed = 0;
    for seed in 0..40u64 {
        let (rows, cols, walls, blanks) = match seed % 4 {
            0 => (3, 3, 0, 1),
            1 => (2, 4, 0, 2),
            2 => (3, 4, 2, 2),
            _ => (3, 3, 1, 2),
        };
        let Some(p) = walled(rows, cols, walls, blanks, seed) else {
            continue;
        };
        let a = solve(&p, &auto(2000));
        assert_eq!(a.status, Status::Solved, "{:?}", a.failure);
        let SearchOutcome::Found(shortest) = bfs(&p.start, &p.goal, 5_000_000) else {
            panic!("bfs must decide these boards");
        };
        assert!(a.moves.len() >= shortest.len());
        assert!(
            a.stats.lower_bound <= shortest.len(),
            "bound above the optimum"
        );
        if a.stats.optimal {
            claimed += 1;
            assert_eq!(a.moves.len(), shortest.len(), "{}", p.to_text(false));
        }
    }
    assert!(claimed >= 20, "only {claimed} boards proven optimal");
}

#[test]
fn auto_finds_the_15_puzzle_optimum_with_two_blanks() {
    let p = Puzzle::read_file(std::path::Path::new("puzzles/15-2blank.txt")).unwrap();
    let a = solve(&p, &auto(60_000));
    assert_eq!(a.status, Status::Solved);
    assert!(p.verify(&a.moves).is_ok());
    assert!(a.stats.optimal, "{:?}", a.search);
    assert_eq!(a.moves.len(), 42);
}

#[test]
fn the_improver_respects_its_deadline_on_a_long_solution() {
    let mut rng = instance_rng(5, &[30, 30, 2]);
    let p = uniform(&solved(30, 30, 2, &[]), &mut rng);
    let sol = solve(&p, &hybrid());
    let started = Instant::now();
    let (out, _) = improve(
        &p.start,
        &sol.moves,
        &ImproveOptions {
            deadline: Some(started + Duration::from_millis(200)),
            ..ImproveOptions::default()
        },
    );
    assert!(out.len() <= sol.moves.len());
    assert!(p.verify(&out).is_ok());
}

/// The first `n` agents of a map benchmark's scenario `k`, as the map, the agents and the
/// sliding puzzle they make.
fn map_puzzle(name: &str, k: usize, n: usize) -> (Board, Agents, Puzzle) {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/data/maps");
    let map = read_map_file(format!("{dir}/{name}.map").as_ref()).unwrap();
    let scen = read_scen_file(format!("{dir}/scen/{name}-random-{k}.scen").as_ref()).unwrap();
    let agents = scen.agents(&map, n).unwrap();
    let p = agents.puzzle(&map).unwrap();
    (map, agents, p)
}

/// Sum over agents of the breadth-first distance from start to goal on the map.
fn soc_lower_bound(map: &Board, ag: &Agents) -> usize {
    let inst = Instance::new(map, ag);
    (0..inst.agents())
        .map(|i| inst.distances_from(inst.goals[i])[inst.starts[i] as usize] as usize)
        .sum()
}

/// On a map with agents the auto planner runs rotation-free MAPF: within 4 s (alone it
/// needs well under a second; the budget is wall time, shared with the tests running beside
/// it — 1 s failed once with the suite running in parallel) its sequence is shorter than the hybrid planner's, replays (independently), and its parallel
/// schedule is valid with rotations forbidden and far below the hybrid's sum of costs.
#[test]
fn auto_on_a_map_with_agents_is_shorter_than_hybrid_and_replays() {
    for (name, k, n) in [("random-32-32-10", 2, 150), ("room-32-32-4", 3, 100)] {
        let (m, ag, p) = map_puzzle(name, k, n);
        let h = solve(&p, &hybrid());
        let a = solve(&p, &auto(4000));
        assert_eq!(a.status, Status::Solved, "{:?}", a.failure);
        assert!(
            a.moves.len() < h.moves.len(),
            "{name}: auto {} >= hybrid {}",
            a.moves.len(),
            h.moves.len()
        );
        let engine = a.search.as_ref().unwrap().engine;
        assert!(engine.contains("lacam"), "{name}: engine {engine}");
        mapf_check::check_moves(&m, &ag, &a.moves);
        assert!(p.verify(&a.moves).is_ok());
        let lb = soc_lower_bound(&m, &ag);
        let soc = |moves: &[Move]| {
            let plan = parallelize(&p.start, moves).unwrap();
            mapf_check::check_plan(&m, &ag, &plan, false);
            validate(&m, &ag.starts, &ag.goals, &plan, Rules { rotations: false })
                .unwrap()
                .soc
        };
        let (sa, sh) = (soc(&a.moves), soc(&h.moves));
        assert!(sa <= 3 * lb, "{name}: sum of costs {sa}, lower bound {lb}");
        assert!(sa < sh, "{name}: sum of costs {sa} >= hybrid's {sh}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// Random walled maps with agents (of the improver's tier, with room to move: where the
    /// auto planner runs rotation-free MAPF): never longer than the hybrid planner, and the
    /// moves replay (independently of the library's replay too).
    #[test]
    fn auto_on_random_maps_with_agents_is_never_longer_than_hybrid(
        (m, ag, _) in mapf_check::random_instance(10..=13, 5..=45, 8),
    ) {
        let p = ag.puzzle(&m).unwrap();
        prop_assume!(solvability(&p).verdict == Verdict::Solvable);
        let h = solve(&p, &hybrid());
        let a = solve(&p, &auto(200));
        prop_assert_eq!(h.status, Status::Solved);
        prop_assert_eq!(a.status, Status::Solved, "{:?}", a.failure);
        prop_assert!(a.moves.len() <= h.moves.len(), "auto {} > hybrid {}", a.moves.len(), h.moves.len());
        prop_assert!(p.verify(&a.moves).is_ok());
        mapf_check::check_moves(&m, &ag, &a.moves);
        prop_assert!(a.stats.lower_bound <= a.moves.len());
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(5))]

    /// Walled boards of at least `REFINISH_MIN_CELLS` open cells, where the end of the
    /// solution is re-solved on small boards: never longer than the hybrid, and it replays.
    #[test]
    fn auto_on_walled_boards_that_re_solve_their_end_is_never_longer_than_hybrid(
        rows in 13usize..=15, cols in 13usize..=15, walls in 8usize..=20, blanks in 1usize..=2,
        seed in any::<u64>(),
    ) {
        let Some(p) = walled(rows, cols, walls, blanks, seed) else { return Ok(()) };
        prop_assume!(rows * cols - p.wall_count() >= sbp::solve::auto::REFINISH_MIN_CELLS);
        let h = solve(&p, &hybrid());
        let a = solve(&p, &auto(800));
        prop_assert_eq!(h.status, Status::Solved);
        prop_assert_eq!(a.status, Status::Solved, "{:?}", a.failure);
        prop_assert!(a.moves.len() <= h.moves.len(), "auto {} > hybrid {}", a.moves.len(), h.moves.len());
        prop_assert!(p.verify(&a.moves).is_ok());
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// The cut and the mapping back: from every point `suffixes` names in a solution, a
    /// solution of the small board, mapped back after the solution's first moves, solves the
    /// large board (checked by an independent replay); a small board the solver calls
    /// unsolvable is the only other outcome.
    #[test]
    fn a_small_board_solution_mapped_back_finishes_the_board(
        rows in 5usize..=9, cols in 5usize..=9, walls in 2usize..=8, blanks in 1usize..=2,
        seed in any::<u64>(), margin in 0usize..=3,
    ) {
        use sbp::solve::refinish::{sub_puzzle, suffixes};
        let Some(p) = walled(rows, cols, walls, blanks, seed) else { return Ok(()) };
        let h = solve(&p, &hybrid());
        prop_assert_eq!(h.status, Status::Solved);
        for k in suffixes(&p, &h.moves) {
            let board = p.start.replay(&h.moves[..k]).unwrap();
            let Some(sub) = sub_puzzle(&p.labels, &board, &p.goal, margin) else { continue };
            prop_assert!(sub.puzzle.wall_count() > p.wall_count());
            let s = solve(&sub.puzzle, &hybrid());
            if s.status != Status::Solved {
                prop_assert_eq!(s.status, Status::Unsolvable);
                continue;
            }
            let mut moves = h.moves[..k].to_vec();
            moves.extend(sub.moves_back(&s.moves));
            prop_assert!(p.verify(&moves).is_ok(), "k {}, margin {}", k, margin);
        }
    }
}
