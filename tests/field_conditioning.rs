//! Property tests of the conditioning behind every field solve: scaling all costs scales the
//! equivalent cost exactly, and edges made negligible are contracted with the proven error
//! bound (the field then equals the one on the explicitly contracted graph).

use crate::common;

use common::graph_with_pair;
use proptest::prelude::*;
use sbp::field::PairSolver;
use sbp::graph::Graph;

/// Union-find root.
fn root(parent: &mut [usize], mut x: usize) -> usize {
    while parent[x] != x {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    x
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(common::cases(50, 200)))]

    /// Costs times 10^k, for k anywhere in ±250: the equivalent cost is times 10^k too, and
    /// the flow field passes its check.
    #[test]
    fn equivalent_cost_scales_with_the_costs((g, s, t) in graph_with_pair(25), k in -250i32..250) {
        let factor = 10f64.powi(k);
        let scaled = g.with_costs(|e| e.cost * factor).unwrap();
        let base = PairSolver::new(&g).unwrap().equivalent_cost(s, t).unwrap();
        let solver = PairSolver::new(&scaled).unwrap();
        let ceq = solver.equivalent_cost(s, t).unwrap();
        prop_assert!(((ceq / factor - base) / base).abs() < 1e-9, "{ceq:e} vs {base:e} × {factor:e}");
        let f = solver.flow_field(s, t).unwrap();
        prop_assert!(f.check(&scaled).is_ok(), "{:?}", f.check(&scaled));
    }

    /// Edges made 1e-20 times cheaper than the rest are contracted: the equivalent cost is the
    /// one of the graph with those edges' endpoints merged (computed independently), and the
    /// flows satisfy Kirchhoff's law, tiny edges included.
    #[test]
    fn negligible_edges_are_contracted_within_the_bound(
        (g, s, t) in graph_with_pair(25),
        picks in prop::collection::vec(any::<prop::sample::Index>(), 1..4),
    ) {
        let m = g.edge_count();
        let tiny: Vec<usize> = picks.iter().map(|i| i.index(m)).collect();
        let h = g
            .with_costs(|e| {
                let id = g.find_edge(e.u, e.v).unwrap();
                if tiny.contains(&id) { e.cost * 1e-20 } else { e.cost }
            })
            .unwrap();
        let n = g.vertex_count();
        let mut parent: Vec<usize> = (0..n).collect();
        for &id in &tiny {
            let e = g.edge(id);
            let (a, b) = (root(&mut parent, e.u), root(&mut parent, e.v));
            parent[a] = b;
        }
        let rep: Vec<usize> = (0..n).map(|v| root(&mut parent, v)).collect();
        let mut number = vec![usize::MAX; n];
        let mut next = 0;
        for v in 0..n {
            if number[rep[v]] == usize::MAX {
                number[rep[v]] = next;
                next += 1;
            }
        }
        let merged_edges: Vec<(usize, usize, f64)> = g
            .edges()
            .iter()
            .filter(|e| number[rep[e.u]] != number[rep[e.v]])
            .map(|e| (number[rep[e.u]], number[rep[e.v]], e.cost))
            .collect();
        let solver = PairSolver::new(&h).unwrap();
        let ceq = solver.equivalent_cost(s, t).unwrap();
        let (cs, ct) = (number[rep[s]], number[rep[t]]);
        if cs == ct {
            prop_assert!(ceq > 0.0 && ceq < 1e-15, "a tiny cluster's own Ceq, got {ceq:e}");
        } else {
            let merged = Graph::from_edges(next, merged_edges).unwrap();
            let want = PairSolver::new(&merged).unwrap().equivalent_cost(cs, ct).unwrap();
            prop_assert!(((ceq - want) / want).abs() < 1e-9, "{ceq:e} vs {want:e}");
        }
        match solver.flow_field(s, t) {
            Ok(f) => prop_assert!(f.check(&h).is_ok(), "{:?}", f.check(&h)),
            // Only a field between the ends of one cluster while other clusters exist may be
            // refused (documented).
            Err(sbp::field::FieldError::Unresolved { .. }) => {
                let others = tiny.iter().any(|&id| number[rep[g.edge(id).u]] != cs);
                prop_assert!(cs == ct && others, "refused a resolvable field");
            }
            Err(e) => prop_assert!(false, "{e}"),
        }
    }
}

/// A large random-cost grid: the residual bound grows with the edges, so the field of a
/// 300×300 grid (and, in `benches/field.rs`, of a 1000×1000 one) is accepted and checked.
#[test]
fn large_grids_pass_their_check() {
    let g = sbp::graph::random::random_grid(300, 300, 1).graph;
    let solver = PairSolver::new(&g).unwrap();
    let f = solver.flow_field(0, g.vertex_count() - 1).unwrap();
    f.check(&g).unwrap();
}
