//! Property tests of the graph planners over random connected graphs and walled grids
//! (issue 6, "Must show"). M* is *not* asserted optimal (Prop. 6 is false, see the README): it
//! must return a valid path of cost at least Dijkstra's.

use crate::common;

use common::graph_with_pair;
use proptest::prelude::*;
use sbp::field::PairSolver;
use sbp::graph::Graph;
use sbp::plan::astar::pruned_bound;
use sbp::plan::mstar::{FlowDag, Realization, dag_path, mstar, mstar_on_dag, relax, tree_path};
use sbp::plan::routing::{RoutingOptions, centralized, route};
use sbp::plan::{AStarBound, astar, distances, shortest_path};

const TOL: f64 = 1e-9;

/// `path` runs from `s` to `t` along edges without repeating a vertex, and costs `cost`.
fn assert_valid_path(g: &Graph, path: &[usize], s: usize, t: usize, cost: f64) {
    assert_eq!(path.first(), Some(&s));
    assert_eq!(path.last(), Some(&t));
    let mut seen = vec![false; g.vertex_count()];
    for &v in path {
        assert!(!seen[v], "vertex {v} repeated in {path:?}");
        seen[v] = true;
    }
    let c = g
        .path_cost(path)
        .expect("consecutive vertices are adjacent");
    assert!((c - cost).abs() <= TOL * c.max(1.0));
}

/// Cost of the cheapest downhill path, by brute-force enumeration of all downhill paths.
fn cheapest_downhill(dag: &FlowDag, x: usize, t: usize) -> f64 {
    if x == t {
        return 0.0;
    }
    dag.successors(x)
        .map(|(y, c)| c + cheapest_downhill(dag, y, t))
        .fold(f64::INFINITY, f64::min)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(common::cases(50, 200)))]

    /// A* with either equivalent-cost bound returns Dijkstra's cost, on a valid path; and a
    /// consistent bound (ceq) never re-opens a vertex.
    #[test]
    fn astar_is_optimal_with_every_bound((g, s, t) in graph_with_pair(30)) {
        let d = shortest_path(&g, s, t).unwrap();
        for bound in [AStarBound::Ceq, AStarBound::CeqPruned, AStarBound::Zero] {
            let r = astar(&g, s, t, bound).unwrap();
            prop_assert!((r.route.cost - d.cost).abs() <= TOL * d.cost,
                "{:?}: {} vs Dijkstra {}", bound, r.route.cost, d.cost);
            assert_valid_path(&g, &r.route.path, s, t, r.route.cost);
            if bound != AStarBound::CeqPruned {
                prop_assert_eq!(r.reopened, 0);
            }
        }
    }

    /// Ceq(x, T) <= the true distance from x to T at every vertex (Prop. 1), and it is
    /// consistent: Ceq(x, T) <= C_xy + Ceq(y, T) on every edge.
    #[test]
    fn ceq_bound_is_admissible_and_consistent((g, _s, t) in graph_with_pair(30)) {
        let solver = PairSolver::new(&g).unwrap();
        let dist = distances(&g, t);
        let h: Vec<f64> = (0..g.vertex_count())
            .map(|x| if x == t { 0.0 } else { solver.equivalent_cost(x, t).unwrap() })
            .collect();
        for x in 0..g.vertex_count() {
            prop_assert!(h[x] <= dist[x] * (1.0 + 1e-12) + 1e-15, "x {}: {} > {}", x, h[x], dist[x]);
            for nb in g.neighbors(x) {
                prop_assert!(h[x] <= nb.cost + h[nb.vertex] + 1e-12);
            }
        }
    }

    /// The pruned bound is admissible where it matters: along a shortest path, the equivalent
    /// cost from the next vertex to T with the prefix removed is at most the remaining cost;
    /// and it is never below the plain bound.
    #[test]
    fn pruned_bound_is_admissible_along_shortest_paths((g, s, t) in graph_with_pair(30)) {
        let d = shortest_path(&g, s, t).unwrap();
        let solver = PairSolver::new(&g).unwrap();
        let mut removed = vec![false; g.vertex_count()];
        let mut remaining = d.cost;
        for w in d.path.windows(2) {
            removed[w[0]] = true;
            remaining -= g.edge(g.find_edge(w[0], w[1]).unwrap()).cost;
            let b = pruned_bound(&g, &removed, w[1], t).unwrap();
            prop_assert!(b <= remaining * (1.0 + 1e-12) + 1e-12, "{} > {}", b, remaining);
            if w[1] != t {
                let plain = solver.equivalent_cost(w[1], t).unwrap();
                prop_assert!(plain <= b * (1.0 + 1e-12) + 1e-15);
            }
        }
    }

    /// Every M* realization returns a valid S → T path of cost >= Dijkstra's, and that cost is
    /// the cheapest downhill path's (checked by brute force on small HFTs).
    #[test]
    fn mstar_returns_a_valid_path_no_cheaper_than_dijkstra((g, s, t) in graph_with_pair(30)) {
        let d = shortest_path(&g, s, t).unwrap();
        let field = PairSolver::new(&g).unwrap().field(s, t).unwrap();
        let dag = FlowDag::new(&g, &field.field);
        let small = dag.tree_size(s) <= 20_000.0;
        for realization in [Realization::Dag, Realization::Relax, Realization::Tree] {
            if realization == Realization::Tree && !small {
                continue;
            }
            let r = mstar_on_dag(&g, &dag, s, t, realization).unwrap();
            assert_valid_path(&g, &r.path, s, t, r.cost);
            prop_assert!(r.cost >= d.cost * (1.0 - TOL), "{:?} {} < Dijkstra {}", realization, r.cost, d.cost);
            // Every hop goes downhill.
            for w in r.path.windows(2) {
                prop_assert!(field.field.potentials[w[0]] > field.field.potentials[w[1]]);
            }
            if small {
                let best = cheapest_downhill(&dag, s, t);
                prop_assert!((r.cost - best).abs() <= TOL * best);
            }
        }
    }

    /// `dag` and `relax` agree. Both return a cheapest downhill path, so their costs agree to
    /// rounding; their paths can differ only when two downhill paths cost the same (they
    /// break ties differently: the forward DP keeps the first predecessor in
    /// decreasing-potential order, the relaxation the cheapest branch with the smallest next
    /// vertex) or within rounding of the same. Generated costs are continuous, so ties are
    /// rare; on the unit-cost grids below they are the rule, and the test checks that a
    /// differing path is then exactly a tie.
    #[test]
    fn dag_and_relax_agree((g, s, t) in graph_with_pair(30)) {
        let field = PairSolver::new(&g).unwrap().field(s, t).unwrap();
        let dag = FlowDag::new(&g, &field.field);
        let a = dag_path(&dag, s, t).unwrap();
        let (b, _) = relax(&dag, s, t).unwrap();
        let (ca, cb) = (g.path_cost(&a).unwrap(), g.path_cost(&b).unwrap());
        prop_assert!((ca - cb).abs() <= TOL * ca, "dag {} vs relax {}", ca, cb);
        if a != b {
            // Not the same path: then both are downhill paths of the same cost, a tie.
            for p in [&a, &b] {
                for w in p.windows(2) {
                    prop_assert!(dag.successors(w[0]).any(|(y, _)| y == w[1]));
                }
            }
        }
        if dag.tree_size(s) <= 20_000.0 {
            let c = tree_path(&dag, s, t, 20_000).unwrap();
            prop_assert!((g.path_cost(&c).unwrap() - ca).abs() <= TOL * ca);
        }
    }

    /// Centralized routing lays a downhill path to the target with no repeated router
    /// (Props. 3, 4, 7). Decentralized trials are walks along edges from the source, ending at
    /// the target exactly when delivered, within the round limit, and deterministic in the
    /// seed. (Delivery itself is not guaranteed: see tests/plan_routing.rs.)
    #[test]
    fn routing_walks_are_valid((g, s, t) in graph_with_pair(15), faults in 0usize..2, seed in 0u64..1000) {
        let c = centralized(&g, s, t).unwrap();
        prop_assert!(c.delivered);
        assert_valid_path(&g, &c.path, s, t, g.path_cost(&c.path).unwrap());
        prop_assume!(g.vertex_count() >= 2 + faults);
        let options = RoutingOptions { trials: 8, faults_per_hop: faults, seed, max_hops: 60, ..Default::default() };
        let report = route(&g, s, t, &options).unwrap();
        for trial in &report.trials {
            prop_assert_eq!(trial.path[0], s);
            prop_assert_eq!(trial.hops, trial.path.len() - 1);
            prop_assert!(trial.hops + trial.waits <= 60);
            prop_assert!(g.path_cost(&trial.path).is_some(), "every hop is an edge");
            prop_assert_eq!(trial.delivered, *trial.path.last().unwrap() == t);
            prop_assert!(trial.path[..trial.path.len() - 1].iter().all(|&v| v != t));
        }
        prop_assert_eq!(&route(&g, s, t, &options).unwrap(), &report);
    }
}

/// On unit-cost grids nearly every pair has many equal-cost downhill paths. `dag` and `relax`
/// still agree on the cost everywhere; how often their paths differ is measured and printed
/// (`cargo test -- --nocapture`), not asserted.
#[test]
fn dag_and_relax_on_tied_grids() {
    let g = sbp::graph::Grid::uniform(6, 7).graph;
    let n = g.vertex_count();
    let mut differ = 0;
    for s in 0..n {
        let t = (s * 17 + 5) % n;
        if s == t {
            continue;
        }
        let a = mstar(&g, s, t, Realization::Dag).unwrap();
        let b = mstar(&g, s, t, Realization::Relax).unwrap();
        assert!((a.cost - b.cost).abs() <= TOL * a.cost);
        differ += usize::from(a.path != b.path);
    }
    eprintln!("unit grid 6×7: dag and relax paths differ on {differ} of {n} pairs (ties)");
}
