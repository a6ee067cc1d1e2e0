//! The LNS refiner: never an invalid plan (the independent checker of `tests/mapf_check`),
//! never a costlier one, and reproducible for a seed and a number of proposals per round
//! whatever the thread count.

use std::time::Duration;

use crate::common;
use crate::mapf_check;

use mapf_check::check_plan;
use proptest::prelude::*;
use sbp::mapf::lacam::{Objective, SearchOptions, SearchStatus, search};
use sbp::mapf::lns::{Destroy, LnsOptions, refine};
use sbp::mapf::{
    GuideKind, Guides, Instance, MapfOptions, MapfStatus, Plan, Refine, Rules, sequentialize,
    solve, validate,
};
use sbp::puzzle::Board;
use sbp::puzzle::movingai::{Agents, read_map_file, read_scen_file};

/// A random map (4×4 to 8×8, about 1/6 walls) with `n` agents on distinct cells and goals.
fn instance() -> impl Strategy<Value = (Board, Agents, u64)> {
    mapf_check::random_instance(4..=8, 1..=16, 2)
}

fn plan_of(inst: &Instance, configs: &[Vec<u32>]) -> Plan {
    let mut p = Plan {
        steps: configs.iter().map(|q| inst.cells_of(q)).collect(),
    };
    p.trim();
    p
}

/// LaCAM's first plan under `rules` (seed `seed`, at most 2 s), as configurations; `None` when
/// it finds none in that time.
fn first_plan(inst: &Instance, guides: &Guides, seed: u64, rules: Rules) -> Option<Vec<Vec<u32>>> {
    let so = SearchOptions {
        seed,
        rules,
        deadline: Some(std::time::Instant::now() + Duration::from_secs(2)),
        ..SearchOptions::default()
    };
    let first = search(inst, guides, &so);
    (first.status == SearchStatus::Solved).then(|| first.first.unwrap().configs)
}

fn destroy(k: usize) -> Destroy {
    [
        Destroy::Random,
        Destroy::Congestion,
        Destroy::Delay,
        Destroy::Adaptive,
    ][k % 4]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(120))]

    /// From LaCAM's first plan, the refined plan passes the independent checker and sbp's
    /// validator, and is not costlier: sum of costs for `soc`, (makespan, sum of costs) for
    /// `makespan`.
    #[test]
    fn refined_plans_are_valid_and_never_costlier(
        (m, ag, seed) in instance(),
        rotations in any::<bool>(),
        makespan in any::<bool>(),
        group_size in 1usize..6,
        heuristic in 0usize..4,
    ) {
        let inst = Instance::new(&m, &ag);
        prop_assume!(inst.disconnected_agent().is_none());
        let guides = Guides::new(&inst, GuideKind::Distance).unwrap();
        let rules = Rules { rotations };
        let configs = first_plan(&inst, &guides, seed, rules);
        prop_assume!(configs.is_some());
        let configs = configs.unwrap();
        let before = plan_of(&inst, &configs);
        let cost_before = validate(&m, &ag.starts, &ag.goals, &before, rules).unwrap();
        let objective = if makespan { Objective::Makespan } else { Objective::Soc };
        let options = LnsOptions {
            seed,
            objective,
            rules,
            group_size,
            proposals: 2,
            destroy: destroy(heuristic),
            max_rounds: 25,
            ..LnsOptions::default()
        };
        let r = refine(&inst, &guides, &configs, &options);
        let after = plan_of(&inst, &r.configs);
        check_plan(&m, &ag, &after, rotations);
        let cost_after = validate(&m, &ag.starts, &ag.goals, &after, rules).unwrap();
        if makespan {
            prop_assert!((cost_after.makespan, cost_after.soc) <= (cost_before.makespan, cost_before.soc),
                "{cost_before:?} -> {cost_after:?}");
        } else {
            prop_assert!(cost_after.soc <= cost_before.soc, "{cost_before:?} -> {cost_after:?}");
        }
        if let Some(&(_, soc, mk)) = r.improvements.last() {
            prop_assert_eq!((soc, mk), (cost_after.soc, cost_after.makespan));
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(80))]

    /// Rotations forbidden on crowded maps (where replanned agents must follow others): every
    /// accepted plan passes the checker with rotations forbidden and sbp's validator under
    /// `Rules { rotations: false }`, is never costlier, logs its costs, and turns into a
    /// one-move-at-a-time sliding sequence that replays.
    #[test]
    fn rotation_free_refinement_stays_rotation_free_and_never_costlier(
        (m, ag, seed) in mapf_check::random_instance(4..=7, 6..=24, 2),
        group_size in 1usize..6,
        heuristic in 0usize..4,
        rounds in 1u64..40,
    ) {
        let inst = Instance::new(&m, &ag);
        prop_assume!(inst.disconnected_agent().is_none());
        let guides = Guides::new(&inst, GuideKind::Distance).unwrap();
        let rules = Rules { rotations: false };
        let configs = first_plan(&inst, &guides, seed, rules);
        prop_assume!(configs.is_some());
        let configs = configs.unwrap();
        let before = plan_of(&inst, &configs);
        let cost_before = validate(&m, &ag.starts, &ag.goals, &before, rules).unwrap();
        let options = LnsOptions {
            seed,
            rules,
            group_size,
            proposals: 2,
            destroy: destroy(heuristic),
            max_rounds: rounds,
            ..LnsOptions::default()
        };
        let r = refine(&inst, &guides, &configs, &options);
        let after = plan_of(&inst, &r.configs);
        check_plan(&m, &ag, &after, false);
        let cost_after = validate(&m, &ag.starts, &ag.goals, &after, rules).unwrap();
        prop_assert!(cost_after.soc <= cost_before.soc, "{cost_before:?} -> {cost_after:?}");
        // Each logged change is a plan the refiner accepted: its sum of costs never rises.
        let mut floor = cost_before.soc;
        for &(_, soc, _) in &r.improvements {
            prop_assert!(soc <= floor, "{floor} -> {soc}");
            floor = soc;
        }
        if let Some(&(_, soc, mk)) = r.improvements.last() {
            prop_assert_eq!((soc, mk), (cost_after.soc, cost_after.makespan));
        }
        let moves = sequentialize(&after, m.cols()).unwrap();
        let puzzle = ag.puzzle(&m).unwrap();
        prop_assert!(puzzle.verify(&moves).is_ok());
    }
}

/// Rotations forbidden on a dense map: the refiner lets replanned agents follow others in
/// chains, so it improves the first plan (it used to accept no group at all, never following),
/// and the refined plan stays rotation-free.
#[test]
fn rotation_free_refinement_improves_a_dense_plan() {
    let (m, ag) = benchmark("random-32-32-10", 300);
    let inst = Instance::new(&m, &ag);
    let guides = Guides::new(&inst, GuideKind::Distance).unwrap();
    let rules = Rules { rotations: false };
    let first = search(
        &inst,
        &guides,
        &SearchOptions {
            rules,
            ..SearchOptions::default()
        },
    );
    let configs = first.first.unwrap().configs;
    let r = refine(
        &inst,
        &guides,
        &configs,
        &LnsOptions {
            seed: 3,
            rules,
            proposals: 2,
            max_rounds: 60,
            ..LnsOptions::default()
        },
    );
    let before = validate(&m, &ag.starts, &ag.goals, &plan_of(&inst, &configs), rules).unwrap();
    let after_plan = plan_of(&inst, &r.configs);
    check_plan(&m, &ag, &after_plan, false);
    let after = validate(&m, &ag.starts, &ag.goals, &after_plan, rules).unwrap();
    assert!(r.stats.improved > 0, "{:?}", r.stats);
    assert!(after.soc < before.soc, "{before:?} -> {after:?}");
}

fn benchmark(name: &str, n: usize) -> (Board, Agents) {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/data/maps");
    let map = read_map_file(format!("{dir}/{name}.map").as_ref()).unwrap();
    let scen = read_scen_file(format!("{dir}/scen/{name}-random-1.scen").as_ref()).unwrap();
    let agents = scen.agents(&map, n).unwrap();
    (map, agents)
}

/// Same seed, same proposals per round, same number of rounds: the same plan, on one thread
/// or two; and it is cheaper than the first plan on a dense instance.
#[test]
fn refinement_is_reproducible_across_thread_counts() {
    let (m, ag) = benchmark("random-32-32-10", 150);
    let inst = Instance::new(&m, &ag);
    let guides = Guides::new(&inst, GuideKind::Distance).unwrap();
    let first = search(&inst, &guides, &SearchOptions::default());
    let configs = first.first.unwrap().configs;
    let options = LnsOptions {
        seed: 7,
        proposals: 2,
        max_rounds: 40,
        ..LnsOptions::default()
    };
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| refine(&inst, &guides, &configs, &options))
    };
    let (a, b, c) = (run(1), run(2), run(2));
    assert_eq!(a.configs, b.configs);
    assert_eq!(b.configs, c.configs);
    assert_eq!(a.stats, b.stats);
    let before = plan_of(&inst, &configs).plan_costs(&ag.goals).soc;
    let after = plan_of(&inst, &a.configs);
    check_plan(&m, &ag, &after, true);
    assert!(
        after.plan_costs(&ag.goals).soc < before,
        "40 rounds should improve a dense first plan"
    );
    let other = refine(&inst, &guides, &configs, &LnsOptions { seed: 8, ..options });
    check_plan(&m, &ag, &plan_of(&inst, &other.configs), true);
}

/// `solve` with LNS keeps the first solution's report and returns a validated best plan that
/// is not costlier, also with rotations forbidden.
#[test]
fn solve_with_lns_reports_first_and_best() {
    let (m, ag) = benchmark("warehouse-10-20-10-2-1", 120);
    for rotations in [true, false] {
        let options = MapfOptions {
            refine: Refine::Lns,
            rules: Rules { rotations },
            time_limit: Some(Duration::from_millis(700)),
            ..MapfOptions::default()
        };
        let r = solve(&m, &ag, &options).unwrap();
        assert_eq!(r.status, MapfStatus::Solved);
        let (first, best) = (r.first.unwrap(), r.best.unwrap());
        check_plan(&m, &ag, &best.plan, rotations);
        assert!(best.costs.soc <= first.costs.soc);
        assert!(best.elapsed >= first.elapsed);
        assert!(r.lns.is_some());
    }
}

/// The command line: LNS by default (a best line and the refiner's counters), `--refine none`
/// stops at the first solution, and the written plan passes the checker.
#[test]
fn cli_refines_by_default_and_not_with_none() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/data/maps");
    let map = format!("{dir}/random-32-32-10.map");
    let scen = format!("{dir}/scen/random-32-32-10-random-1.scen");
    let out = common::temp_path("lns-plan.txt");
    let o = common::sbp(&[
        "mapf",
        &map,
        "--scen",
        &scen,
        "--agents",
        "100",
        "--time-limit",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{text}");
    assert!(text.contains("best solution"), "{text}");
    assert!(text.contains("refine: lns"), "{text}");
    let check = common::sbp(&[
        "mapf",
        &map,
        "--scen",
        &scen,
        "--agents",
        "100",
        "--check",
        out.to_str().unwrap(),
    ]);
    assert_eq!(
        check.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&check.stdout)
    );
    let o = common::sbp(&[
        "mapf", &map, "--scen", &scen, "--agents", "100", "--refine", "none",
    ]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        !text.contains("best solution") && !text.contains("refine: lns"),
        "{text}"
    );
    let _ = std::fs::remove_file(out);
}

/// Without a time limit every restart runs and the outcome depends on the seed alone: two
/// runs give the same plan; the refiner's start is the cheapest first plan, so the best plan
/// is never costlier than the first.
#[test]
fn restarts_without_a_time_limit_all_run_and_reproduce() {
    let (m, ag) = benchmark("maze-32-32-2", 60);
    let options = MapfOptions {
        refine: Refine::Lns,
        time_limit: None,
        stall_rounds: 20,
        ..MapfOptions::default()
    };
    let a = solve(&m, &ag, &options).unwrap();
    let b = solve(&m, &ag, &options).unwrap();
    assert_eq!(a.restarts, sbp::mapf::solve::RESTARTS);
    let (fa, ba) = (a.first.unwrap(), a.best.unwrap());
    check_plan(&m, &ag, &ba.plan, true);
    assert!(ba.costs.soc <= fa.costs.soc);
    assert_eq!(ba.plan, b.best.unwrap().plan);
}
