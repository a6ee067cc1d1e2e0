//! The committed counterexample to the paper's Prop. 6 ("the HFT contains the optimal path"):
//! M* returns a valid path that costs more than Dijkstra's, because the least-cost path climbs
//! in potential (puzzles/graphs/prop6-counterexample.txt).

use std::path::Path;

use sbp::field::PairSolver;
use sbp::graph::read_graph_file;
use sbp::plan::mstar::{Realization, mstar};
use sbp::plan::{AStarBound, astar, shortest_path};

#[test]
fn mstar_costs_more_than_dijkstra() {
    let g = read_graph_file(Path::new("puzzles/graphs/prop6-counterexample.txt")).unwrap();
    let v = |l: &str| g.vertex(l).unwrap();
    let (s, t) = (v("S"), v("T"));
    let labels = |p: &[usize]| p.iter().map(|&x| g.label(x)).collect::<Vec<_>>();

    let best = shortest_path(&g.graph, s, t).unwrap();
    assert_eq!(labels(&best.path), ["S", "A", "B", "T"]);
    assert_eq!(best.cost, 30.0);
    assert_eq!(g.graph.path_cost(&best.path), Some(30.0));

    for realization in [Realization::Dag, Realization::Tree, Realization::Relax] {
        let m = mstar(&g.graph, s, t, realization).unwrap();
        assert_eq!(labels(&m.path), ["S", "A", "r1", "T"], "{realization:?}");
        assert_eq!(m.cost, 51.0);
        assert_eq!(g.graph.path_cost(&m.path), Some(51.0), "a valid path");
        assert!(m.cost > best.cost);
    }

    // Why: the shortest path goes uphill from A to B, so it is not a positive-flow path.
    let f = PairSolver::new(&g.graph).unwrap().field(s, t).unwrap();
    let (va, vb) = (f.field.potentials[v("A")], f.field.potentials[v("B")]);
    assert!(va < vb, "V_A = {va}, V_B = {vb}");
    assert!((va - 0.4551).abs() < 1e-3 && (vb - 0.5389).abs() < 1e-3);

    // A* with the equivalent-cost bounds is not fooled.
    for bound in [AStarBound::Ceq, AStarBound::CeqPruned] {
        assert_eq!(astar(&g.graph, s, t, bound).unwrap().route.cost, 30.0);
    }
}
