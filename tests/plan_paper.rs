//! The paper's worked example (Fig. 5, S = 1, T = 5) through every planner: M* in all three
//! realizations, A* with every bound, and routing on the fly (§4.2, §5.1, §6).

use std::path::Path;

use sbp::field::PairSolver;
use sbp::graph::{Graph, LabeledGraph, read_graph_file};
use sbp::plan::astar::pruned_bound;
use sbp::plan::mstar::{FlowDag, MStarError, Realization, RelaxStep, mstar, relax, tree_path};
use sbp::plan::routing::{Mode, RoutingOptions, route};
use sbp::plan::{AStarBound, astar, shortest_path};

fn fig5() -> LabeledGraph {
    read_graph_file(Path::new("puzzles/graphs/masoud-fig5.txt")).unwrap()
}

fn labels(g: &LabeledGraph, path: &[usize]) -> Vec<String> {
    path.iter().map(|&v| g.label(v).to_string()).collect()
}

const PAPER_PATH: [&str; 5] = ["1", "6", "2", "3", "5"];

fn ends(g: &LabeledGraph) -> (usize, usize) {
    (g.vertex("1").unwrap(), g.vertex("5").unwrap())
}

#[test]
fn dijkstra_is_the_papers_path() {
    let g = fig5();
    let (s, t) = ends(&g);
    let r = shortest_path(&g.graph, s, t).unwrap();
    assert_eq!(labels(&g, &r.path), PAPER_PATH);
    assert_eq!(r.cost, 8.0);
}

#[test]
fn every_mstar_realization_finds_the_papers_path() {
    let g = fig5();
    let (s, t) = ends(&g);
    for realization in [Realization::Dag, Realization::Tree, Realization::Relax] {
        let r = mstar(&g.graph, s, t, realization).unwrap();
        assert_eq!(labels(&g, &r.path), PAPER_PATH, "{realization:?}");
        assert_eq!(r.cost, 8.0, "{realization:?}");
    }
}

#[test]
fn every_astar_bound_finds_the_papers_path() {
    let g = fig5();
    let (s, t) = ends(&g);
    let mut expanded = Vec::new();
    for bound in [AStarBound::Ceq, AStarBound::CeqPruned, AStarBound::Zero] {
        let r = astar(&g.graph, s, t, bound).unwrap();
        assert_eq!(labels(&g, &r.route.path), PAPER_PATH, "{bound:?}");
        assert_eq!(r.route.cost, 8.0, "{bound:?}");
        assert!(r.expanded >= PAPER_PATH.len(), "{bound:?}");
        expanded.push(r.expanded);
    }
    // A bound can only save expansions on this graph: never more than Dijkstra's order.
    assert!(expanded[0] <= expanded[2] && expanded[1] <= expanded[2]);
}

/// The relaxation follows the paper's Fig. 8: junction 7 drops 7→3, junction 6 drops 6→7,
/// junction 4 drops 4→7 (leaving 7 without inflow, so 7→5 goes), junction 1 drops 1→4 (so
/// 4→3 goes), with the branch costs the paper lists.
#[test]
fn relaxation_steps_match_figure_8() {
    let g = fig5();
    let (s, t) = ends(&g);
    let field = PairSolver::new(&g.graph).unwrap().field(s, t).unwrap();
    let dag = FlowDag::new(&g.graph, &field.field);
    let v = |l: &str| g.vertex(l).unwrap();
    // Figure 7's indices at the start: vertex 3 has three inflows and one outflow.
    assert_eq!((dag.pfi(v("3")), dag.nfi(v("3"))), (1, 3));
    assert_eq!((dag.pfi(v("1")), dag.nfi(v("1"))), (2, 0));
    let (path, steps) = relax(&dag, s, t).unwrap();
    assert_eq!(labels(&g, &path), PAPER_PATH);
    let mut junctions = Vec::new();
    let mut orphans = Vec::new();
    for step in &steps {
        match step {
            RelaxStep::Junction {
                vertex,
                branches,
                kept,
            } => {
                let mut b: Vec<(String, f64)> = branches
                    .iter()
                    .map(|&(w, c)| (g.label(w).to_string(), c))
                    .collect();
                b.sort_by(|x, y| x.0.cmp(&y.0));
                junctions.push((g.label(*vertex).to_string(), b, g.label(*kept).to_string()));
            }
            RelaxStep::Orphan { vertex, removed } => {
                orphans.push((g.label(*vertex).to_string(), labels(&g, removed)));
            }
        }
    }
    let j = |v: &str, b: &[(&str, f64)], k: &str| {
        (
            v.to_string(),
            b.iter()
                .map(|&(w, c)| (w.to_string(), c))
                .collect::<Vec<_>>(),
            k.to_string(),
        )
    };
    // Junction 7 first (its branches are the shortest), then 6 and 4 in either order, then 1.
    assert_eq!(junctions[0], j("7", &[("3", 7.0), ("5", 5.0)], "5"));
    assert_eq!(junctions[3], j("1", &[("4", 12.0), ("6", 8.0)], "6"));
    let mid = [&junctions[1], &junctions[2]];
    assert!(mid.contains(&&j("6", &[("2", 7.0), ("7", 14.0)], "2")));
    assert!(mid.contains(&&j("4", &[("3", 9.0), ("7", 11.0)], "3")));
    assert_eq!(junctions.len(), 4);
    assert_eq!(
        orphans,
        vec![
            ("7".to_string(), vec!["5".to_string()]),
            ("4".to_string(), vec!["3".to_string()])
        ]
    );
}

#[test]
fn tree_realization_refuses_a_large_tree() {
    let g = fig5();
    let (s, t) = ends(&g);
    let field = PairSolver::new(&g.graph).unwrap().field(s, t).unwrap();
    let dag = FlowDag::new(&g.graph, &field.field);
    // HFT of Fig. 5: one node per downhill path from 1 to any vertex.
    let nodes = dag.tree_size(s);
    assert!(nodes > 10.0);
    assert!(tree_path(&dag, s, t, nodes as usize).is_ok());
    assert!(matches!(
        tree_path(&dag, s, t, nodes as usize - 1),
        Err(MStarError::TreeTooLarge { .. })
    ));
    // A 40×40 grid has astronomically many downhill paths: refused before anything is built.
    let grid = sbp::graph::Grid::uniform(40, 40).graph;
    let err = mstar(&grid, 0, 1599, Realization::Tree).unwrap_err();
    assert!(matches!(err, MStarError::TreeTooLarge { nodes, .. } if nodes > 1e20));
    assert!(err.to_string().contains("use the dag or relax realization"));
}

/// Eq. (21) read literally — keep only the edge 1–6 at vertex 1, solve, `1/I16 − C16` — is the
/// equivalent cost between 6 and 5 with vertex 1 removed, which is what the pruned bound uses.
#[test]
fn pruned_bound_is_equation_21() {
    let g = fig5();
    let (s, t) = ends(&g);
    let six = g.vertex("6").unwrap();
    let kept: Vec<(usize, usize, f64)> = g
        .graph
        .edges()
        .iter()
        .filter(|e| (e.u != s && e.v != s) || e.u == six || e.v == six)
        .map(|e| (e.u, e.v, e.cost))
        .collect();
    let reduced = Graph::from_edges(g.graph.vertex_count(), kept).unwrap();
    let f = PairSolver::new(&reduced).unwrap().field(s, t).unwrap();
    let c16 = 1.0;
    let eq21 = f.equivalent_cost - c16;
    let mut removed = vec![false; g.graph.vertex_count()];
    removed[s] = true;
    let direct = pruned_bound(&g.graph, &removed, six, t).unwrap();
    assert!((eq21 - direct).abs() < 1e-12, "{eq21} vs {direct}");
    // A lower bound on the rest of the optimal path 6 → 2 → 3 → 5 (cost 7), above the plain one.
    let plain = PairSolver::new(&g.graph)
        .unwrap()
        .equivalent_cost(six, t)
        .unwrap();
    assert!(plain < direct && direct < 7.0);
}

#[test]
fn centralized_routing_lays_the_papers_path() {
    let g = fig5();
    let (s, t) = ends(&g);
    let options = RoutingOptions {
        trials: 5,
        mode: Mode::Centralized,
        ..Default::default()
    };
    let report = route(&g.graph, s, t, &options).unwrap();
    assert_eq!(report.delivered(), 5);
    for trial in &report.trials {
        assert_eq!(labels(&g, &trial.path), PAPER_PATH);
    }
}

#[test]
fn decentralized_routing_with_many_sweeps_takes_the_papers_path_every_time() {
    let g = fig5();
    let (s, t) = ends(&g);
    let options = RoutingOptions {
        trials: 300,
        sweeps: 200,
        seed: 7,
        ..Default::default()
    };
    let report = route(&g.graph, s, t, &options).unwrap();
    assert_eq!(report.delivered(), 300);
    let paths = report.path_counts();
    assert_eq!(paths.len(), 1, "{paths:?}");
    assert_eq!(labels(&g, &paths[0].0), PAPER_PATH);
    assert_eq!(
        report.histogram().into_iter().collect::<Vec<_>>(),
        [(4, 300)]
    );
}

/// The paper's one sweep per hop from random potentials: every packet arrives, and the report
/// says which paths were taken and how often (their counts add up to the trials).
#[test]
fn decentralized_routing_with_one_sweep_reports_its_paths() {
    let g = fig5();
    let (s, t) = ends(&g);
    let report = route(&g.graph, s, t, &RoutingOptions::default()).unwrap();
    assert_eq!(report.delivered(), 1000);
    let paths = report.path_counts();
    assert_eq!(paths.iter().map(|p| p.1).sum::<usize>(), 1000);
    assert_eq!(
        labels(&g, &paths[0].0),
        PAPER_PATH,
        "most frequent: {paths:?}"
    );
    for (p, _) in &paths {
        assert_eq!((p[0], *p.last().unwrap()), (s, t));
        assert!(g.graph.path_cost(p).is_some(), "every hop is an edge");
    }
}

/// The paper's robustness experiment (Figs. 13–14): one random router down at every hop, random
/// start potentials; all of 1000 trials are delivered, with a spread of hop counts.
#[test]
fn one_fault_per_hop_all_of_1000_trials_delivered() {
    let g = fig5();
    let (s, t) = ends(&g);
    let options = RoutingOptions {
        trials: 1000,
        faults_per_hop: 1,
        seed: 2024,
        ..Default::default()
    };
    let report = route(&g.graph, s, t, &options).unwrap();
    assert_eq!(report.delivered(), 1000);
    assert_eq!(report.delivery_rate(), 1.0);
    let histogram = report.histogram();
    assert_eq!(histogram.values().sum::<usize>(), 1000);
    let (mean, min, max) = report.hop_stats().unwrap();
    // Three hops (1 → 4 → 3 → 5 or 1 → 6 → 7 → 5) is the fewest possible.
    assert_eq!(min, 3);
    assert!(max > min && mean > 3.0, "faults make some packets wander");
    // Same seed, same result; another seed, another result.
    assert_eq!(route(&g.graph, s, t, &options).unwrap(), report);
    let other = RoutingOptions {
        seed: 2025,
        ..options
    };
    assert_ne!(route(&g.graph, s, t, &other).unwrap(), report);
}
