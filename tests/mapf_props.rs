//! Property tests of the MAPF building blocks on random maps: PIBT steps are legal and honour
//! their constraints, the guides are what their definitions say.

use crate::common;

use crate::mapf_check;

use mapf_check::{legal_step, widen};
use proptest::prelude::*;
use sbp::field::PairSolver;
use sbp::graph::Grid;
use sbp::mapf::guide::Ties;
use sbp::mapf::instance::NONE;
use sbp::mapf::pibt::Pibt;
use sbp::mapf::{GuideKind, Guides, Instance, Rules};
use sbp::puzzle::Board;
use sbp::puzzle::movingai::Agents;

/// A random map (3×3 to 7×7, about 1/6 walls), `n` agents on distinct open cells with distinct
/// goals, and a seed for the rest.
fn instance() -> impl Strategy<Value = (Board, Agents, u64)> {
    mapf_check::random_instance(3..=7, 1..=12, 1)
}

fn kind(k: usize) -> GuideKind {
    GuideKind::ALL[k % GuideKind::ALL.len()]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(common::cases(40, 150)))]

    /// Every guide's distances (searched on the padded cell grid, `cells::GridBfs`) are the
    /// breadth-first distances of a plain search over the map's open cells from each goal, on
    /// maps with walls (unreachable cells included: `u32::MAX`).
    #[test]
    fn guide_distances_are_breadth_first_distances_from_the_goal((m, ag, _) in instance()) {
        let inst = Instance::new(&m, &ag);
        let guides = Guides::new(&inst, GuideKind::Distance).unwrap();
        for (i, &goal) in ag.goals.iter().enumerate() {
            let mut dist = vec![u32::MAX; m.rows() * m.cols()];
            let mut queue = std::collections::VecDeque::from([goal]);
            dist[goal] = 0;
            while let Some(c) = queue.pop_front() {
                for u in mapf_check::open_neighbours(&m, c) {
                    if dist[u] == u32::MAX {
                        dist[u] = dist[c] + 1;
                        queue.push_back(u);
                    }
                }
            }
            for v in 0..inst.vertex_count() as u32 {
                prop_assert_eq!(guides.distance(i, v), dist[inst.cell(v)], "agent {} vertex {}", i, v);
            }
        }
    }

    /// A PIBT step that succeeds is a legal joint move (no vertex or swap conflict, no rotation
    /// when forbidden) and keeps every constraint.
    #[test]
    fn pibt_steps_are_legal_and_keep_constraints(
        (m, ag, seed) in instance(),
        guide in 0usize..4,
        rotations in any::<bool>(),
        constrained in proptest::collection::vec((any::<prop::sample::Index>(), 0usize..5), 0..4),
    ) {
        let inst = Instance::new(&m, &ag);
        let guides = Guides::new(&inst, kind(guide)).unwrap();
        let rules = Rules { rotations };
        let mut pibt = Pibt::new(&inst, &guides, rules, seed % 2 == 0, seed);
        let n = inst.agents();
        let from = inst.starts.clone();
        let mut to = vec![NONE; n];
        for (who, k) in &constrained {
            let i = who.index(n);
            let mut options = inst.neighbors(from[i]).to_vec();
            options.push(from[i]);
            to[i] = options[k % options.len()];
        }
        let constraints = to.clone();
        let mut order: Vec<u32> = (0..n as u32).collect();
        order.rotate_left((seed % n as u64) as usize);
        if pibt.step(&from, &mut to, &order) {
            let a = widen(&inst.cells_of(&from));
            let b = widen(&inst.cells_of(&to));
            prop_assert!(legal_step(&m, &a, &b, rotations).is_ok(), "{:?}", legal_step(&m, &a, &b, rotations));
            for i in 0..n {
                if constraints[i] != NONE {
                    prop_assert_eq!(to[i], constraints[i]);
                }
            }
        }
        // Without constraints a step always exists (everyone may stay).
        let mut free = vec![NONE; n];
        prop_assert!(pibt.step(&from, &mut free, &order));
    }

    /// The reservoir field has no local minimum but the goal: every cell's potential is a
    /// weighted mean of its neighbours' and the reservoir's 1, so some neighbour is lower.
    #[test]
    fn reservoir_field_has_no_local_minima((m, ag, _) in instance()) {
        let inst = Instance::new(&m, &ag);
        let g = Guides::with_ties(&inst, GuideKind::FieldAll, Ties::Raw).unwrap();
        for i in 0..inst.agents() {
            let comp = inst.component(inst.goals[i]);
            for v in 0..inst.vertex_count() as u32 {
                if v == inst.goals[i] || inst.component(v) != comp {
                    continue;
                }
                let better = inst.neighbors(v).iter().any(|&u| g.value(i, u) < g.value(i, v));
                prop_assert!(better, "agent {}: cell {} is a local minimum", i, inst.cell(v));
                prop_assert!(g.value(i, v) > 0.0 && g.value(i, v) < 1.0);
            }
            prop_assert_eq!(g.value(i, inst.goals[i]), 0.0);
        }
    }

    /// The Ceq guide is the effective resistance to the goal, pair by pair.
    #[test]
    fn ceq_guide_is_the_effective_resistance((m, ag, _) in instance()) {
        let inst = Instance::new(&m, &ag);
        let g = Guides::with_ties(&inst, GuideKind::Ceq, Ties::Raw).unwrap();
        let i = 0;
        let goal_cell = ag.goals[i];
        let comp = inst.component(inst.goals[i]);
        let open = |c: usize| inst.vertex(c).is_some_and(|v| inst.component(v) == comp);
        let grid = Grid::new(m.rows(), m.cols(), open, |_, _| 1.0).unwrap();
        let solver = PairSolver::new(&grid.graph).unwrap();
        let t = grid.vertex(goal_cell).unwrap();
        for k in 0..grid.graph.vertex_count() {
            let cell = grid.cell(k);
            let want = if k == t { 0.0 } else { solver.equivalent_cost(k, t).unwrap() };
            let got = g.value(i, inst.vertex(cell).unwrap());
            prop_assert!((want - got).abs() <= 1e-9 * (1.0 + want), "cell {}: {} vs {}", cell, got, want);
        }
    }

    /// Greedy descent on any guide strictly improves at every step (so it never cycles) and
    /// ends at the goal or at a cell with no better neighbour.
    #[test]
    fn greedy_descent_never_cycles((m, ag, _) in instance(), guide in 0usize..4) {
        let inst = Instance::new(&m, &ag);
        let g = Guides::new(&inst, kind(guide)).unwrap();
        for i in 0..inst.agents() {
            let mut v = inst.starts[i];
            let mut seen = std::collections::HashSet::new();
            while v != inst.goals[i] {
                prop_assert!(seen.insert(v), "descent revisits cell {}", inst.cell(v));
                match inst.neighbors(v).iter().copied().find(|&u| {
                    g.prefers(i, u, v) && inst.neighbors(v).iter().all(|&w| !g.prefers(i, w, u))
                }) {
                    Some(u) => v = u,
                    None => break,
                }
            }
        }
    }
}
