//! Completeness and correctness of the MAPF planner on small instances, against an exhaustive
//! breadth-first search over joint configurations written here, and every plan checked by an
//! independent checker written here (not `sbp::mapf::plan::validate`).

use crate::common;

use crate::mapf_check;

use std::collections::{HashMap, VecDeque};

use mapf_check::{check_plan, legal_step, map, open_neighbours, random_map, xorshift};
use proptest::prelude::*;
use sbp::mapf::guide::Ties;
use sbp::mapf::lacam::{Objective, SearchOptions, SearchStatus, search};
use sbp::mapf::{
    GuideKind, Guides, Instance, MapfOptions, MapfStatus, Rules, sequentialize, solve,
};
use sbp::puzzle::movingai::Agents;
use sbp::puzzle::{Board, Cell};

/// All legal successors of a joint configuration.
fn successors(m: &Board, q: &[usize], rotations: bool) -> Vec<Vec<usize>> {
    fn rec(
        k: usize,
        options: &[Vec<usize>],
        cur: &mut Vec<usize>,
        out: &mut Vec<Vec<usize>>,
        m: &Board,
        q: &[usize],
        rotations: bool,
    ) {
        if k == options.len() {
            if legal_step(m, q, cur, rotations).is_ok() {
                out.push(cur.clone());
            }
            return;
        }
        for &c in &options[k] {
            if cur[..k].contains(&c) {
                continue;
            }
            cur[k] = c;
            rec(k + 1, options, cur, out, m, q, rotations);
        }
    }
    let options: Vec<Vec<usize>> = q
        .iter()
        .map(|&c| {
            let mut o = open_neighbours(m, c);
            o.push(c);
            o
        })
        .collect();
    let mut out = Vec::new();
    let mut cur = vec![0usize; q.len()];
    rec(0, &options, &mut cur, &mut out, m, q, rotations);
    out
}

/// Exhaustive breadth-first search over joint configurations: the optimal makespan, or
/// `None` when the goals are unreachable.
fn optimal_makespan(m: &Board, ag: &Agents, rotations: bool) -> Option<usize> {
    let mut seen: HashMap<Vec<usize>, usize> = HashMap::new();
    let mut queue = VecDeque::new();
    seen.insert(ag.starts.clone(), 0);
    queue.push_back(ag.starts.clone());
    while let Some(q) = queue.pop_front() {
        let d = seen[&q];
        if q == ag.goals {
            return Some(d);
        }
        for s in successors(m, &q, rotations) {
            if !seen.contains_key(&s) {
                seen.insert(s.clone(), d + 1);
                queue.push_back(s);
            }
        }
    }
    None
}

fn options(guide: GuideKind, rotations: bool) -> MapfOptions {
    MapfOptions {
        guide,
        rules: Rules { rotations },
        time_limit: None,
        ..MapfOptions::default()
    }
}

/// Runs the planner with every guide and checks it against the exhaustive search.
fn agree_with_exhaustive(m: &Board, ag: &Agents, rotations: bool) {
    let want = optimal_makespan(m, ag, rotations);
    for guide in GuideKind::ALL {
        let r = solve(m, ag, &options(guide, rotations)).unwrap();
        match want {
            Some(opt) => {
                assert_eq!(r.status, MapfStatus::Solved, "{guide:?}: {:?}", r.reason);
                let best = r.best.as_ref().unwrap();
                check_plan(m, ag, &best.plan, rotations);
                assert!(best.costs.makespan >= opt, "{guide:?}: below the optimum");
                assert!(best.costs.soc >= r.soc_lb && best.costs.makespan >= r.makespan_lb);
            }
            None => assert_eq!(r.status, MapfStatus::Unsolvable, "{guide:?}"),
        }
    }
}

#[test]
fn swap_through_a_side_branch() {
    // A corridor with one side cell: the two agents must swap ends, one waits in the branch.
    let m = map(&["@@.@@", "....."]);
    let ag = Agents {
        starts: vec![5, 9],
        goals: vec![9, 5],
    };
    assert_eq!(optimal_makespan(&m, &ag, true), Some(6));
    agree_with_exhaustive(&m, &ag, true);
    agree_with_exhaustive(&m, &ag, false);
}

#[test]
fn three_agents_reverse_a_corridor_through_two_branches() {
    let m = map(&["@.@.@@", "......"]);
    let ag = Agents {
        starts: vec![6, 7, 8],
        goals: vec![11, 10, 9],
    };
    assert!(optimal_makespan(&m, &ag, true).is_some());
    agree_with_exhaustive(&m, &ag, true);
}

#[test]
fn swap_in_a_corridor_without_branch_is_unsolvable() {
    let m = map(&["...."]);
    let ag = Agents {
        starts: vec![0, 3],
        goals: vec![3, 0],
    };
    assert_eq!(optimal_makespan(&m, &ag, true), None);
    agree_with_exhaustive(&m, &ag, true);
}

#[test]
fn unreachable_goal_is_unsolvable() {
    let m = map(&["..@.."]);
    let ag = Agents {
        starts: vec![0],
        goals: vec![4],
    };
    let r = solve(&m, &ag, &options(GuideKind::Field, true)).unwrap();
    assert_eq!(r.status, MapfStatus::Unsolvable);
    assert!(r.reason.unwrap().contains("not reachable"));
}

#[test]
fn full_ring_needs_a_rotation() {
    // Four agents fill a 2×2 ring and must each move one cell clockwise: only a rotation
    // does it.
    let m = map(&["..", ".."]);
    let ag = Agents {
        starts: vec![0, 1, 3, 2],
        goals: vec![1, 3, 2, 0],
    };
    assert_eq!(optimal_makespan(&m, &ag, true), Some(1));
    assert_eq!(optimal_makespan(&m, &ag, false), None);
    agree_with_exhaustive(&m, &ag, true);
    agree_with_exhaustive(&m, &ag, false);
}

#[test]
fn exhausted_makespan_search_is_optimal() {
    let m = map(&["@.@.@@", "......"]);
    let ag = Agents {
        starts: vec![6, 7, 8],
        goals: vec![11, 10, 9],
    };
    let opt = optimal_makespan(&m, &ag, true).unwrap();
    let inst = Instance::new(&m, &ag);
    for guide in GuideKind::ALL {
        let guides = Guides::new(&inst, guide).unwrap();
        let so = SearchOptions {
            objective: Objective::Makespan,
            refine: true,
            ..SearchOptions::default()
        };
        let r = search(&inst, &guides, &so);
        assert_eq!(r.status, SearchStatus::Solved);
        assert!(r.exhausted);
        assert_eq!(r.best.unwrap().cost as usize, opt, "{guide:?}");
    }
}

/// A small random map (at most 3×4) with a few walls and 1–3 agents on distinct cells.
fn small_instance() -> impl Strategy<Value = (Board, Agents)> {
    (1usize..=3, 2usize..=4)
        .prop_flat_map(|(r, c)| {
            let walls = proptest::collection::vec(prop::bool::weighted(0.2), r * c);
            (Just(r), Just(c), walls, 1usize..=3, any::<u64>())
        })
        .prop_filter_map("too few open cells", |(r, c, walls, n, seed)| {
            let rows: Vec<String> = (0..r)
                .map(|y| {
                    (0..c)
                        .map(|x| if walls[y * c + x] { '@' } else { '.' })
                        .collect()
                })
                .collect();
            let refs: Vec<&str> = rows.iter().map(String::as_str).collect();
            let m = map(&refs);
            let open: Vec<usize> = (0..r * c).filter(|&k| m.cell(k) != Cell::Wall).collect();
            if open.len() < n {
                return None;
            }
            // Deterministic shuffles of the open cells from the seed.
            let pick = |salt: u64| {
                let mut cells = open.clone();
                let mut s = seed ^ salt;
                for k in (1..cells.len()).rev() {
                    s = s
                        .wrapping_mul(6_364_136_223_846_793_005)
                        .wrapping_add(1_442_695_040_888_963_407);
                    cells.swap(k, (s >> 33) as usize % (k + 1));
                }
                cells[..n].to_vec()
            };
            Some((
                m,
                Agents {
                    starts: pick(1),
                    goals: pick(2),
                },
            ))
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(common::cases(12, 48)))]

    /// Solved exactly when the exhaustive search says solvable, and every plan is legal.
    #[test]
    fn planner_agrees_with_exhaustive_search(
        (m, ag) in small_instance(),
        rotations in any::<bool>(),
    ) {
        agree_with_exhaustive(&m, &ag, rotations);
    }

    /// The tie rules change the ranking, never completeness.
    #[test]
    fn every_tie_rule_is_complete((m, ag) in small_instance(), seed in 0u64..4) {
        let want = optimal_makespan(&m, &ag, true);
        for ties in Ties::ALL {
            let o = MapfOptions { ties, seed, ..options(GuideKind::Field, true) };
            let r = solve(&m, &ag, &o).unwrap();
            prop_assert_eq!(r.status == MapfStatus::Solved, want.is_some());
            if let Some(b) = &r.best {
                check_plan(&m, &ag, &b.plan, true);
            }
        }
    }
}

/// A fixed sweep of dense small instances that must contain both verdicts, so the agreement
/// above is exercised on unsolvable instances too.
#[test]
fn dense_sweep_covers_both_verdicts() {
    let mut s: u64 = 0x5eed;
    let mut next = |k: usize| {
        s = s
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (s >> 33) as usize % k
    };
    let (mut solvable, mut unsolvable) = (0, 0);
    for case in 0..120 {
        let (r, c) = [(1, 4), (2, 2), (2, 3), (3, 3), (1, 5), (2, 4)][case % 6];
        let rows: Vec<String> = (0..r)
            .map(|_| {
                (0..c)
                    .map(|_| if next(6) == 0 { '@' } else { '.' })
                    .collect()
            })
            .collect();
        let refs: Vec<&str> = rows.iter().map(String::as_str).collect();
        let m = map(&refs);
        let open: Vec<usize> = (0..r * c).filter(|&k| m.cell(k) != Cell::Wall).collect();
        let n = 2 + next(2);
        if open.len() < n {
            continue;
        }
        let mut draw = || {
            let mut cells = open.clone();
            for k in (1..cells.len()).rev() {
                cells.swap(k, next(k + 1));
            }
            cells[..n].to_vec()
        };
        let ag = Agents {
            starts: draw(),
            goals: draw(),
        };
        let rotations = case % 2 == 0;
        match optimal_makespan(&m, &ag, rotations) {
            Some(_) => solvable += 1,
            None => unsolvable += 1,
        }
        agree_with_exhaustive(&m, &ag, rotations);
    }
    assert!(
        solvable >= 20 && unsolvable >= 20,
        "{solvable} / {unsolvable}"
    );
}

/// A random map (5×5 to 8×8, about 15% walls) with agents whose goals are where a random walk
/// of single-agent slides takes them: solvable by construction, rotations or not.
fn reachable_instance() -> impl Strategy<Value = (Board, Agents)> {
    (5usize..=8, 5usize..=8, 2usize..=10, any::<u64>()).prop_filter_map(
        "too few open cells",
        |(r, c, n, seed)| {
            let mut next = xorshift(seed);
            let m = random_map(r, c, 7, &mut next);
            let mut open: Vec<usize> = (0..r * c).filter(|&k| m.cell(k) != Cell::Wall).collect();
            if open.len() < n + 2 {
                return None;
            }
            for k in (1..open.len()).rev() {
                open.swap(k, next(k + 1));
            }
            let starts = open[..n].to_vec();
            let mut cur = starts.clone();
            for _ in 0..200 {
                let i = next(n);
                let free: Vec<usize> = open_neighbours(&m, cur[i])
                    .into_iter()
                    .filter(|u| !cur.contains(u))
                    .collect();
                if !free.is_empty() {
                    cur[i] = free[next(free.len())];
                }
            }
            Some((m, Agents { starts, goals: cur }))
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(common::cases(10, 40)))]

    /// Solvable instances are solved; plans without rotations become one-at-a-time slides
    /// that replay on the sliding puzzle of the same agents.
    #[test]
    fn reachable_instances_are_solved_and_sequentialize(
        (m, ag) in reachable_instance(),
        guide in prop::sample::select(GuideKind::ALL.to_vec()),
        rotations in any::<bool>(),
    ) {
        let o = MapfOptions {
            time_limit: Some(std::time::Duration::from_secs(20)),
            ..options(guide, rotations)
        };
        let r = solve(&m, &ag, &o).unwrap();
        prop_assert_eq!(r.status, MapfStatus::Solved, "{:?}", r.reason);
        let plan = &r.best.as_ref().unwrap().plan;
        check_plan(&m, &ag, plan, rotations);
        if !rotations {
            let moves = sequentialize(plan, m.cols()).unwrap();
            ag.puzzle(&m).unwrap().verify(&moves).unwrap();
        }
    }
}
