//! Flows of a field: Ohm's law on every edge, Kirchhoff's current law at every vertex, and
//! descent along the largest positive outflow.

use super::Field;
use crate::graph::Graph;

/// Flow `I_uv = (V_u − V_v) / C_uv` on edge `id`, oriented from its smaller endpoint `u` to `v`.
pub fn edge_flow(graph: &Graph, field: &Field, id: usize) -> f64 {
    let e = graph.edge(id);
    (field.potentials[e.u] - field.potentials[e.v]) / e.cost
}

/// Flows on all edges in edge order, each oriented `u → v` with `u < v`. `O(E)`.
pub fn edge_flows(graph: &Graph, field: &Field) -> Vec<f64> {
    (0..graph.edge_count())
        .map(|id| edge_flow(graph, field, id))
        .collect()
}

/// Net flow leaving `x`: `sum_j (V_x − V_j) / C_xj`. `O(deg x)`.
pub fn net_outflow(graph: &Graph, field: &Field, x: usize) -> f64 {
    let vx = field.potentials[x];
    graph
        .neighbors(x)
        .map(|nb| (vx - field.potentials[nb.vertex]) / nb.cost)
        .sum()
}

/// Kirchhoff residual at `x`; zero at every free vertex of an exact solution. Same as
/// [`net_outflow`], named for what the tests check.
pub fn kcl_residual(graph: &Graph, field: &Field, x: usize) -> f64 {
    net_outflow(graph, field, x)
}

/// Follows the largest positive outflow from `from` until `is_sink` holds or no edge carries
/// positive flow out (ties go to the smaller neighbour index). Potentials strictly decrease
/// along the way, so no vertex repeats and there are at most `V − 1` hops (Props. 3, 4, 7).
/// `O(sum of degrees on the path)`.
///
/// # Example
/// ```
/// use sbp::field::{PairSolver, descent_path};
/// use sbp::graph::Graph;
/// let g = Graph::from_edges(4, [(0, 1, 1.0), (1, 3, 1.0), (0, 2, 5.0), (2, 3, 5.0)]).unwrap();
/// let f = PairSolver::new(&g).unwrap().field(0, 3).unwrap();
/// assert_eq!(descent_path(&g, &f.field, 0, |v| v == 3), vec![0, 1, 3]);
/// ```
pub fn descent_path(
    graph: &Graph,
    field: &Field,
    from: usize,
    is_sink: impl Fn(usize) -> bool,
) -> Vec<usize> {
    let mut path = vec![from];
    let mut x = from;
    while !is_sink(x) {
        let vx = field.potentials[x];
        let mut best: Option<(f64, usize)> = None;
        for nb in graph.neighbors(x) {
            let flow = (vx - field.potentials[nb.vertex]) / nb.cost;
            if flow > 0.0 && best.is_none_or(|(f, _)| flow > f) {
                best = Some((flow, nb.vertex));
            }
        }
        match best {
            Some((_, next)) => {
                path.push(next);
                x = next;
            }
            None => break,
        }
    }
    path
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::PairSolver;

    /// Props. 3 and 4 hold for vertices that carry flow. A dead end carries none: the pendant
    /// vertex 3 hangs off vertex 1 of the path 0 – 1 – 2, so its potential equals vertex 1's
    /// and there is no positive outflow to follow from it.
    #[test]
    fn a_dead_end_has_no_outflow_to_follow() {
        let g = Graph::from_edges(4, [(0, 1, 1.0), (1, 2, 1.0), (1, 3, 1.0)]).unwrap();
        let f = PairSolver::new(&g).unwrap().field(0, 2).unwrap().field;
        assert!((f.potentials[3] - f.potentials[1]).abs() < 1e-12);
        assert!(net_outflow(&g, &f, 3).abs() < 1e-12);
        assert_eq!(descent_path(&g, &f, 0, |v| v == 2), vec![0, 1, 2]);
        let stuck = descent_path(&g, &f, 3, |v| v == 2);
        assert_eq!(
            stuck,
            vec![3],
            "no strictly positive flow out of a dead end"
        );
    }
}
