//! A* with the equivalent cost as its lower bound (paper §5).
//!
//! Three bounds ([`AStarBound`]) on the cost from a vertex `x` to the target `T`:
//!
//! - [`AStarBound::Ceq`]: `Ceq(x, T)` on the whole graph, the effective resistance. By Rayleigh
//!   monotonicity (Prop. 1) it is at most the cost of every `x`–`T` path, and since the
//!   effective resistance is a metric with `Ceq(x, y) <= C_xy` on every edge,
//!   `h(x) <= C_xy + h(y)`: the bound is **consistent**, so A* never needs to expand a vertex
//!   twice. Computed exactly, lazily: one pair of triangular solves on one grounded
//!   factorization per vertex the search generates.
//! - [`AStarBound::CeqPruned`]: the paper's eq. (21). Expanding the path `P = (S, …, p)` towards a
//!   neighbour `y`, the paper removes the path's earlier vertices, keeps only the edge `p`–`y`
//!   at `p`, and reads `Ceq_yT = 1 / I_py − C_py` from the flow `I_py` into `y`; that is exactly
//!   the equivalent cost between `y` and `T` on the graph with all of `P`'s vertices removed,
//!   which is what is computed (without the cancellation in `1/I − C`). It is a valid lower
//!   bound for every continuation that avoids `P`, and the continuation of a *shortest* prefix
//!   along a shortest `y`–`T` path always avoids `P` (otherwise a shortcut would beat the
//!   shortest path), so it never overestimates on the prefixes that matter. It is at least the
//!   plain bound (removing vertices only raises resistance) but it depends on the path, not
//!   only on `y`, and is **not consistent** in general: a vertex first reached by a path whose
//!   bound is small may later be reached more cheaply by a path whose bound is large. The search
//!   therefore keeps the best cost found to each vertex, discards paths that do not improve on
//!   it, and re-opens (expands again) a vertex when a cheaper path to it turns up. The proof of
//!   optimality: let `P*` be an optimal path all of whose prefixes are shortest paths; the
//!   deepest vertex of `P*` reached at its optimal cost sits on the open list with
//!   `f <= g + d(x, T) = OPT`, so no costlier path to `T` is taken off before it. If no path
//!   avoiding `P` connects `y` to `T`, the bound is infinite and the extension is dropped.
//! - [`AStarBound::Zero`]: `h = 0`, i.e. Dijkstra's order, the baseline for node expansions.
//!
//! Bounds are multiplied by `1 − 1e-10` before use: on trees (and tree-like remainders) the
//! equivalent cost *equals* the remaining distance, and a bound rounded up by one ulp could
//! otherwise overtake an optimal path.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use crate::field::{FieldError, PairSolver};
use crate::graph::Graph;
use crate::plan::Route;

/// Relative safety margin taken off every bound (see the module docs).
const BOUND_SHRINK: f64 = 1e-10;

/// The lower bound A* uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AStarBound {
    /// `Ceq(x, T)` on the whole graph (consistent).
    #[default]
    Ceq,
    /// The paper's eq. (21): `Ceq(x, T)` on the graph with the path's earlier vertices removed
    /// (path-dependent, admissible, not consistent).
    CeqPruned,
    /// No bound: Dijkstra's order.
    Zero,
}

/// Errors from A*.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AStarError {
    /// A vertex outside the graph.
    #[error("vertex {0} is not in the graph")]
    UnknownVertex(usize),
    /// No path joins source and target.
    #[error("source {0} and target {1} are not connected")]
    NotConnected(usize, usize),
    /// The search ended without reaching the target although it is connected (bounds that
    /// rounding made inadmissible); never expected.
    #[error("the search from {0} ended without reaching {1}")]
    NoRoute(usize, usize),
    /// The factorization behind a bound failed.
    #[error(transparent)]
    Field(#[from] FieldError),
}

/// An A* result: the route and what the search did.
#[derive(Debug, Clone, PartialEq)]
pub struct AStarRoute {
    /// The least-cost path and its cost.
    pub route: Route,
    /// Nodes taken off the open list and expanded, the target's final pop included.
    pub expanded: usize,
    /// Expansions of a vertex that had been expanded before (only [`AStarBound::CeqPruned`] can
    /// cause them).
    pub reopened: usize,
    /// Bound evaluations (field solves for the Ceq bounds; zero for [`AStarBound::Zero`]).
    pub bound_evaluations: usize,
}

#[derive(Debug, Clone, Copy)]
struct Node {
    vertex: usize,
    parent: usize,
    g: f64,
}

/// Open-list entry: smallest `f` first, then smallest `h` (deepest), then oldest node.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Open {
    f: f64,
    h: f64,
    node: usize,
}

impl Eq for Open {}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .f
            .total_cmp(&self.f)
            .then_with(|| other.h.total_cmp(&self.h))
            .then_with(|| other.node.cmp(&self.node))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

const NO_PARENT: usize = usize::MAX;

/// A least-cost path from `source` to `target` by A* with `bound`.
///
/// # Errors
/// Unknown vertices, source and target not connected, or a failed factorization.
///
/// # Complexity
/// The search is `O(E log V)` plus the bounds: [`AStarBound::Ceq`] factors the graph once and
/// solves once per generated vertex (`O(nnz(L))` each); [`AStarBound::CeqPruned`] builds and factors
/// the reduced graph once per generated path, so it suits small graphs only; [`AStarBound::Zero`]
/// costs nothing.
///
/// # Example
/// ```
/// use sbp::graph::Graph;
/// use sbp::plan::{AStarBound, astar};
/// let g = Graph::from_edges(4, [(0, 1, 1.0), (1, 3, 1.0), (0, 2, 1.0), (2, 3, 3.0)]).unwrap();
/// let r = astar(&g, 0, 3, AStarBound::Ceq).unwrap();
/// assert_eq!((r.route.path, r.route.cost), (vec![0, 1, 3], 2.0));
/// ```
pub fn astar(
    graph: &Graph,
    source: usize,
    target: usize,
    bound: AStarBound,
) -> Result<AStarRoute, AStarError> {
    let n = graph.vertex_count();
    for v in [source, target] {
        if v >= n {
            return Err(AStarError::UnknownVertex(v));
        }
    }
    let (comp, _) = graph.components();
    if comp[source] != comp[target] {
        return Err(AStarError::NotConnected(source, target));
    }
    let mut heuristic = Heuristic::new(graph, target, bound)?;
    let mut nodes: Vec<Node> = Vec::new();
    let mut best_g = vec![f64::INFINITY; n];
    let mut best_node = vec![NO_PARENT; n];
    let mut expanded_before = vec![false; n];
    let mut open = BinaryHeap::new();
    let (mut expanded, mut reopened) = (0, 0);

    nodes.push(Node {
        vertex: source,
        parent: NO_PARENT,
        g: 0.0,
    });
    best_g[source] = 0.0;
    best_node[source] = 0;
    let h0 = heuristic.at(&nodes, NO_PARENT, source)?;
    open.push(Open {
        f: h0,
        h: h0,
        node: 0,
    });
    while let Some(Open { node, .. }) = open.pop() {
        let Node { vertex: x, g, .. } = nodes[node];
        if best_node[x] != node {
            continue; // superseded by a cheaper path to x
        }
        expanded += 1;
        if expanded_before[x] {
            reopened += 1;
        }
        expanded_before[x] = true;
        if x == target {
            let mut path = vec![x];
            let mut k = nodes[node].parent;
            while k != NO_PARENT {
                path.push(nodes[k].vertex);
                k = nodes[k].parent;
            }
            path.reverse();
            return Ok(AStarRoute {
                route: Route { path, cost: g },
                expanded,
                reopened,
                bound_evaluations: heuristic.evaluations,
            });
        }
        for nb in graph.neighbors(x) {
            let y = nb.vertex;
            let gy = g + nb.cost;
            // A path through a vertex already on this path costs more than that vertex's best
            // cost, so this test also keeps every path simple.
            if gy >= best_g[y] {
                continue;
            }
            let h = heuristic.at(&nodes, node, y)?;
            if !h.is_finite() {
                continue; // no continuation to the target avoids the path
            }
            nodes.push(Node {
                vertex: y,
                parent: node,
                g: gy,
            });
            best_g[y] = gy;
            best_node[y] = nodes.len() - 1;
            open.push(Open {
                f: gy + h,
                h,
                node: nodes.len() - 1,
            });
        }
    }
    // Source and target are connected, so an exact search reaches the target; only bounds
    // broken by rounding could cut every route, and that is reported, not hidden.
    Err(AStarError::NoRoute(source, target))
}

/// The bound of one search, with its caches.
struct Heuristic<'g> {
    graph: &'g Graph,
    target: usize,
    bound: AStarBound,
    /// For [`AStarBound::Ceq`]: the grounded factorization and the bounds computed so far.
    solver: Option<PairSolver>,
    cache: Vec<f64>,
    evaluations: usize,
}

impl<'g> Heuristic<'g> {
    fn new(graph: &'g Graph, target: usize, bound: AStarBound) -> Result<Self, FieldError> {
        let solver = match bound {
            AStarBound::Ceq => Some(PairSolver::new(graph)?),
            _ => None,
        };
        Ok(Heuristic {
            graph,
            target,
            bound,
            solver,
            cache: vec![f64::NAN; graph.vertex_count()],
            evaluations: 0,
        })
    }

    /// The bound at `y` reached by extending the path ending at node `parent`.
    fn at(&mut self, nodes: &[Node], parent: usize, y: usize) -> Result<f64, FieldError> {
        if y == self.target {
            return Ok(0.0);
        }
        match self.bound {
            AStarBound::Zero => Ok(0.0),
            AStarBound::Ceq => {
                if self.cache[y].is_nan() {
                    let solver = self.solver.as_ref().expect("built for AStarBound::Ceq");
                    self.evaluations += 1;
                    self.cache[y] = solver.equivalent_cost(y, self.target)? * (1.0 - BOUND_SHRINK);
                }
                Ok(self.cache[y])
            }
            AStarBound::CeqPruned => {
                let mut removed = vec![false; self.graph.vertex_count()];
                let mut k = parent;
                while k != NO_PARENT {
                    removed[nodes[k].vertex] = true;
                    k = nodes[k].parent;
                }
                self.evaluations += 1;
                Ok(pruned_bound(self.graph, &removed, y, self.target)? * (1.0 - BOUND_SHRINK))
            }
        }
    }
}

/// The equivalent cost between `y` and `target` on `graph` with the vertices marked in
/// `removed` deleted, or infinity when no path joins them there: the paper's eq. (21) bound.
///
/// # Errors
/// A failed factorization.
///
/// # Complexity
/// `O(V + E)` to find `target`'s component in the reduced graph, then one factorization of that
/// component.
pub fn pruned_bound(
    graph: &Graph,
    removed: &[bool],
    y: usize,
    target: usize,
) -> Result<f64, FieldError> {
    if y == target {
        return Ok(0.0);
    }
    let n = graph.vertex_count();
    // Target's component in the reduced graph, renumbered.
    let mut index = vec![usize::MAX; n];
    let mut members = vec![target];
    index[target] = 0;
    let mut head = 0;
    while head < members.len() {
        let x = members[head];
        head += 1;
        for nb in graph.neighbors(x) {
            if !removed[nb.vertex] && index[nb.vertex] == usize::MAX {
                index[nb.vertex] = members.len();
                members.push(nb.vertex);
            }
        }
    }
    if index[y] == usize::MAX {
        return Ok(f64::INFINITY);
    }
    let edges = graph
        .edges()
        .iter()
        .filter(|e| index[e.u] != usize::MAX && index[e.v] != usize::MAX)
        .map(|e| (index[e.u], index[e.v], e.cost));
    let sub = Graph::from_edges(members.len(), edges)
        .map_err(|e| FieldError::Factorization(format!("cannot build the reduced graph: {e}")))?;
    PairSolver::new(&sub)?.equivalent_cost(index[y], 0)
}
