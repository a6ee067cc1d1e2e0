//! The field on the paper's Fig. 5 graph against its published numbers (§4.2).

use sbp::field::{GaussSeidel, Method, PairSolver, edge_flow, gauss_seidel, solve};
use sbp::graph::read_graph_file;
use std::path::Path;

fn fig5() -> sbp::graph::LabeledGraph {
    read_graph_file(Path::new("puzzles/graphs/masoud-fig5.txt")).unwrap()
}

#[test]
fn potentials_match_the_paper_to_five_decimals() {
    let g = fig5();
    let (s, t) = (g.vertex("1").unwrap(), g.vertex("5").unwrap());
    let f = PairSolver::new(&g.graph).unwrap().field(s, t).unwrap();
    let expect = [
        ("1", 1.0),
        ("2", 0.74673),
        ("3", 0.33753),
        ("4", 0.70006),
        ("5", 0.0),
        ("6", 0.84902),
        ("7", 0.41093),
    ];
    for (label, v) in expect {
        let got = f.field.potentials[g.vertex(label).unwrap()];
        assert!((got - v).abs() < 5e-6, "V{label} = {got}, paper {v}");
    }
}

#[test]
fn flows_match_the_paper() {
    let g = fig5();
    let (s, t) = (g.vertex("1").unwrap(), g.vertex("5").unwrap());
    let f = PairSolver::new(&g.graph).unwrap().field(s, t).unwrap();
    // The paper's flows, oriented downhill. I23 = 0.1023 and I62 = 0.1023 are printed with four
    // digits, I47 = 0.048189 with six.
    let expect = [
        ("1", "4", 0.09998),
        ("1", "6", 0.15098),
        ("2", "3", 0.1023),
        ("4", "7", 0.048_189),
        ("4", "3", 0.05179),
        ("3", "5", 0.16877),
        ("6", "2", 0.1023),
        ("6", "7", 0.048_677),
        ("7", "3", 0.014_679),
        ("7", "5", 0.082_186),
    ];
    for (a, b, want) in expect {
        let (a, b) = (g.vertex(a).unwrap(), g.vertex(b).unwrap());
        let e = g.graph.find_edge(a, b).unwrap();
        let signed = edge_flow(&g.graph, &f.field, e);
        let downhill = if a < b { signed } else { -signed };
        assert!(
            (downhill - want).abs() < 6e-5,
            "I{}{} = {downhill}, paper {want}",
            g.label(a),
            g.label(b)
        );
    }
    // Total flow I = I14 + I16 and Ceq = 1 / I.
    assert!((f.total_flow() - (0.09998 + 0.15098)).abs() < 1e-4);
}

#[test]
fn all_methods_agree_to_1e_9() {
    let g = fig5();
    let (s, t) = (g.vertex("1").unwrap(), g.vertex("5").unwrap());
    let pair = PairSolver::new(&g.graph).unwrap().field(s, t).unwrap();
    let dirichlet = [(s, 1.0), (t, 0.0)];
    let chol = solve(&g.graph, &dirichlet, Method::Cholesky).unwrap();
    let gs = gauss_seidel(&g.graph, &dirichlet, GaussSeidel::default()).unwrap();
    for v in 0..g.graph.vertex_count() {
        assert!((pair.field.potentials[v] - chol.potentials[v]).abs() < 1e-9);
        assert!((pair.field.potentials[v] - gs.potentials[v]).abs() < 1e-9);
    }
}
