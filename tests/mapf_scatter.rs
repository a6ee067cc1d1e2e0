//! The scatter paths (space-utilisation guides) and the parallel PIBT draws: plans with them
//! pass the independent checker of `tests/mapf_check`, refinement never makes them costlier,
//! the scatter paths are legal walks from each start to its goal within the margin, and a run
//! is reproducible for a seed whatever the thread count.

use std::time::Duration;

use crate::mapf_check;

use mapf_check::check_plan;
use proptest::prelude::*;
use sbp::mapf::scatter::{ScatterOptions, build};
use sbp::mapf::{GuideKind, Guides, Instance, MapfOptions, MapfStatus, Refine, Rules, solve};
use sbp::puzzle::Board;
use sbp::puzzle::movingai::Agents;

/// A random map (4×4 to 8×8, about 1/6 walls) with agents on distinct cells and goals.
fn instance() -> impl Strategy<Value = (Board, Agents, u64)> {
    mapf_check::random_instance(4..=8, 1..=16, 2)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(80))]

    /// With scatter paths (any margin) and 1–4 parallel draws, the first and the refined plans
    /// pass the independent checker and the refined one is not costlier.
    #[test]
    fn scatter_plans_are_valid_and_refinement_never_costlier(
        (m, ag, seed) in instance(),
        rotations in any::<bool>(),
        margin in 0u32..12,
        samples in 1usize..5,
        lns in any::<bool>(),
    ) {
        let inst = Instance::new(&m, &ag);
        prop_assume!(inst.disconnected_agent().is_none());
        let options = MapfOptions {
            rules: Rules { rotations },
            seed,
            scatter: Some(margin),
            samples,
            refine: if lns { Refine::Lns } else { Refine::None },
            time_limit: Some(Duration::from_secs(2)),
            stall_rounds: 30,
            ..MapfOptions::default()
        };
        let r = solve(&m, &ag, &options).unwrap();
        // Some dense random instances are neither solved nor exhausted in time (with or
        // without scatter); validity is the point here.
        prop_assume!(r.status == MapfStatus::Solved);
        let (first, best) = (r.first.unwrap(), r.best.unwrap());
        check_plan(&m, &ag, &first.plan, rotations);
        check_plan(&m, &ag, &best.plan, rotations);
        prop_assert!(best.costs.soc <= first.costs.soc);
        prop_assert!(first.costs.soc >= r.soc_lb);
    }

    /// Every agent's scatter path, followed from its start, is a walk along open neighbours
    /// that ends on its goal, at most `margin` steps over its shortest; and the lookup never
    /// names a cell off the path's next step.
    #[test]
    fn scatter_paths_are_walks_to_the_goal_within_the_margin(
        (m, ag, seed) in instance(),
        margin in 0u32..12,
    ) {
        let inst = Instance::new(&m, &ag);
        prop_assume!(inst.disconnected_agent().is_none());
        let guides = Guides::new(&inst, GuideKind::Distance).unwrap();
        let sc = build(&inst, &guides, &ScatterOptions { margin, seed, ..ScatterOptions::default() });
        for i in 0..inst.agents() {
            let mut v = inst.starts[i];
            let mut steps = 0u32;
            while let Some(u) = sc.next(i, v) {
                prop_assert!(inst.neighbors(v).contains(&u));
                v = u;
                steps += 1;
                prop_assert!(steps <= guides.distance(i, inst.starts[i]) + margin);
            }
            prop_assert_eq!(v, inst.goals[i]);
        }
        // Rounds go on only while the collisions fall: every round but the first and the
        // last has fewer than the one before, and the last is the only one with none.
        let c = &sc.collisions;
        prop_assert!(!c.is_empty());
        for k in 1..c.len().saturating_sub(1) {
            prop_assert!(c[k] < c[k - 1], "{:?}", c);
        }
        prop_assert!(c[..c.len() - 1].iter().all(|&x| x > 0), "{:?}", c);
    }
}

/// The same seed gives the same plan with four parallel draws, on one thread and on two.
#[test]
fn parallel_draws_are_reproducible_whatever_the_threads() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/data/maps");
    let m = sbp::puzzle::movingai::read_map_file(std::path::Path::new(&format!(
        "{dir}/random-32-32-10.map"
    )))
    .unwrap();
    let scen = sbp::puzzle::movingai::read_scen_file(std::path::Path::new(&format!(
        "{dir}/scen/random-32-32-10-random-1.scen"
    )))
    .unwrap();
    let ag = scen.agents(&m, 150).unwrap();
    let options = MapfOptions {
        seed: 3,
        samples: 4,
        refine: Refine::None,
        time_limit: None,
        ..MapfOptions::default()
    };
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .stack_size(64 << 20)
            .build()
            .unwrap();
        pool.install(|| solve(&m, &ag, &options).unwrap())
    };
    let (a, b) = (run(1), run(2));
    let (pa, pb) = (a.first.unwrap().plan, b.first.unwrap().plan);
    check_plan(&m, &ag, &pa, true);
    assert_eq!(pa, pb);
    assert_eq!(a.scatter_collisions, b.scatter_collisions);
    assert!(!a.scatter_collisions.is_empty());
}
