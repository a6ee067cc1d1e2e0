//! M* (paper §4): a least-cost path extracted from the harmonic flow tree (HFT).
//!
//! The field with `V_S = 1`, `V_T = 0` orients every edge that carries flow downhill; these
//! edges form a DAG ([`FlowDag`]) whose unrolling from `S` is the HFT (Definition 3). M*
//! returns the cheapest downhill `S → T` path. Three realizations ([`Realization`]) compute it:
//!
//! - [`Realization::Dag`]: dynamic programming over the DAG in decreasing-potential order (the
//!   practical one).
//! - [`Realization::Tree`]: the paper's direct realization (§4.1): build the HFT explicitly and
//!   remove branches level by level from the bottom. Exponential; refused above a node limit.
//! - [`Realization::Relax`]: the paper's indirect realization (§4.2): successive relaxation of
//!   the graph with positive and negative flow indices (PFI/NFI) until one branch is left.
//!
//! **M* is not optimal in general.** The paper's Prop. 6 claims that the HFT contains the
//! optimal path; it does not (`puzzles/graphs/prop6-counterexample.txt`, README "Prop. 6 is false"). What
//! holds is that every realization returns a valid `S → T` path whose cost is at least
//! Dijkstra's, and that the three return the cheapest *downhill* path, so their costs agree up
//! to rounding; their paths differ only when several downhill paths tie (each realization
//! breaks ties its own way).
//!
//! Every realization reports the cost of its path summed from `S` along the path
//! ([`Graph::path_cost`]), so equal paths give bit-identical costs.

use std::collections::VecDeque;

use crate::field::{Field, FieldError, PairSolver};
use crate::graph::Graph;
use crate::plan::Route;

/// A potential drop at most this large (potentials are in `[0, 1]`) counts as no flow: it is
/// what rounding leaves on edges that carry no current, e.g. into dead-end branches.
pub const NO_FLOW: f64 = 1e-13;

/// Default limit on the number of HFT nodes [`Realization::Tree`] builds.
pub const DEFAULT_TREE_LIMIT: usize = 200_000;

/// How M* extracts the path from the flow.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Realization {
    /// Dynamic programming over the downhill flow DAG in decreasing-potential order.
    #[default]
    Dag,
    /// Explicit HFT and bottom-up branch removal (§4.1); small graphs only.
    Tree,
    /// The paper's indirect PFI/NFI successive relaxation (§4.2).
    Relax,
}

/// Errors from M*.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MStarError {
    /// The field could not be computed (unknown vertex, same source and target, not
    /// connected, a component without source or target, ...).
    #[error(transparent)]
    Field(#[from] FieldError),
    /// The explicit HFT would have more nodes than the limit.
    #[error(
        "the harmonic flow tree has {nodes:.0} nodes, more than the limit of {limit}; use the dag or relax realization"
    )]
    TreeTooLarge {
        /// Number of HFT nodes (downhill paths from the source to any vertex), as a float
        /// because it can overflow any integer type.
        nodes: f64,
        /// The limit that was exceeded.
        limit: usize,
    },
    /// No downhill path from the source reaches the target. Not expected for an exact field
    /// (Prop. 3); reported instead of a wrong answer if rounding ever cuts every branch.
    #[error("no downhill path from the source reaches the target")]
    NoDownhillPath,
}

/// The downhill flow DAG of a field: an arc `u → v` for every edge whose potential drops by
/// more than [`NO_FLOW`] from `u` to `v`, i.e. every edge with positive flow `u → v`.
///
/// Arcs go from higher to strictly lower potential, so the graph is acyclic for any computed
/// potentials, exact or not.
///
/// # Complexity
/// Building: `O(E + V log V)` (one sort of the vertices by potential).
#[derive(Debug, Clone)]
pub struct FlowDag {
    /// Arcs out of `v` are `out_offsets[v]..out_offsets[v + 1]` in `heads`/`costs`.
    out_offsets: Vec<usize>,
    heads: Vec<usize>,
    costs: Vec<f64>,
    /// Arcs into `v` are `in_offsets[v]..in_offsets[v + 1]` in `in_arcs` (arc indices).
    in_offsets: Vec<usize>,
    in_arcs: Vec<usize>,
    tails: Vec<usize>,
    /// Vertices in decreasing potential (ties by index): a topological order.
    order: Vec<usize>,
}

impl FlowDag {
    /// The downhill DAG of `field` on `graph`.
    pub fn new(graph: &Graph, field: &Field) -> FlowDag {
        let n = graph.vertex_count();
        let v = &field.potentials;
        let mut out_offsets = Vec::with_capacity(n + 1);
        let mut heads = Vec::new();
        let mut costs = Vec::new();
        let mut tails = Vec::new();
        out_offsets.push(0);
        for x in 0..n {
            for nb in graph.neighbors(x) {
                if v[x] - v[nb.vertex] > NO_FLOW {
                    heads.push(nb.vertex);
                    costs.push(nb.cost);
                    tails.push(x);
                }
            }
            out_offsets.push(heads.len());
        }
        let mut in_count = vec![0usize; n + 1];
        for &h in &heads {
            in_count[h + 1] += 1;
        }
        for i in 0..n {
            in_count[i + 1] += in_count[i];
        }
        let in_offsets = in_count;
        let mut fill = in_offsets.clone();
        let mut in_arcs = vec![0; heads.len()];
        for (arc, &h) in heads.iter().enumerate() {
            in_arcs[fill[h]] = arc;
            fill[h] += 1;
        }
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| v[b].total_cmp(&v[a]).then(a.cmp(&b)));
        FlowDag {
            out_offsets,
            heads,
            costs,
            in_offsets,
            in_arcs,
            tails,
            order,
        }
    }

    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.out_offsets.len() - 1
    }

    /// Number of arcs (edges with positive flow).
    pub fn arc_count(&self) -> usize {
        self.heads.len()
    }

    /// Downhill successors of `x` with the edge costs, in increasing vertex order.
    pub fn successors(&self, x: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        (self.out_offsets[x]..self.out_offsets[x + 1]).map(|a| (self.heads[a], self.costs[a]))
    }

    /// Positive flow index of `x` (paper §4.2): the number of its edges with outward flow.
    pub fn pfi(&self, x: usize) -> usize {
        self.out_offsets[x + 1] - self.out_offsets[x]
    }

    /// Negative flow index of `x` (paper §4.2): the number of its edges with inward flow.
    pub fn nfi(&self, x: usize) -> usize {
        self.in_offsets[x + 1] - self.in_offsets[x]
    }

    /// Vertices in decreasing potential, a topological order of the DAG.
    pub fn order(&self) -> &[usize] {
        &self.order
    }

    /// Number of HFT nodes, i.e. of downhill paths from `source` to any vertex (a float: it
    /// grows exponentially). `O(V + E)`.
    pub fn tree_size(&self, source: usize) -> f64 {
        let mut paths = vec![0.0f64; self.vertex_count()];
        paths[source] = 1.0;
        let mut total = 0.0;
        for &x in &self.order {
            if paths[x] == 0.0 {
                continue;
            }
            total += paths[x];
            for a in self.out_offsets[x]..self.out_offsets[x + 1] {
                paths[self.heads[a]] += paths[x];
            }
        }
        total
    }
}

/// M* from scratch: solves the field with `V_source = 1`, `V_target = 0` and extracts the path
/// with `realization`.
///
/// # Errors
/// Field errors (unknown vertices, `source == target`, not connected, a floating component),
/// [`MStarError::TreeTooLarge`] for [`Realization::Tree`] above [`DEFAULT_TREE_LIMIT`].
///
/// # Complexity
/// One sparse factorization and solve, then as [`mstar_on_dag`].
///
/// # Example
/// ```
/// use sbp::graph::Graph;
/// use sbp::plan::mstar::{Realization, mstar};
/// let g = Graph::from_edges(4, [(0, 1, 1.0), (1, 3, 1.0), (0, 2, 1.0), (2, 3, 3.0)]).unwrap();
/// let r = mstar(&g, 0, 3, Realization::Dag).unwrap();
/// assert_eq!((r.path, r.cost), (vec![0, 1, 3], 2.0));
/// ```
pub fn mstar(
    graph: &Graph,
    source: usize,
    target: usize,
    realization: Realization,
) -> Result<Route, MStarError> {
    let solver = PairSolver::new(graph)?;
    solver.require_no_contraction()?;
    let field = solver.field(source, target)?;
    let dag = FlowDag::new(graph, &field.field);
    mstar_on_dag(graph, &dag, source, target, realization)
}

/// M* on a precomputed flow DAG. `graph` supplies the reported cost.
///
/// # Errors
/// [`MStarError::TreeTooLarge`] (tree realization above [`DEFAULT_TREE_LIMIT`]),
/// [`MStarError::NoDownhillPath`].
///
/// # Complexity
/// Dag: `O(V + E)`. Relax: `O(V + E)`. Tree: `O(HFT nodes)`, exponential in general.
pub fn mstar_on_dag(
    graph: &Graph,
    dag: &FlowDag,
    source: usize,
    target: usize,
    realization: Realization,
) -> Result<Route, MStarError> {
    let path = match realization {
        Realization::Dag => dag_path(dag, source, target)?,
        Realization::Tree => tree_path(dag, source, target, DEFAULT_TREE_LIMIT)?,
        Realization::Relax => relax(dag, source, target)?.0,
    };
    Ok(route(graph, path))
}

fn route(graph: &Graph, path: Vec<usize>) -> Route {
    let cost = graph
        .path_cost(&path)
        .expect("DAG arcs are graph edges, so the path is a graph path");
    Route { path, cost }
}

/// Realization (a): best cost from `source` to every vertex over downhill paths, relaxing arcs
/// in decreasing-potential order. Ties keep the first predecessor found.
///
/// # Errors
/// [`MStarError::NoDownhillPath`].
///
/// # Complexity
/// `O(V + E)` given the DAG.
pub fn dag_path(dag: &FlowDag, source: usize, target: usize) -> Result<Vec<usize>, MStarError> {
    let n = dag.vertex_count();
    let mut best = vec![f64::INFINITY; n];
    let mut parent = vec![usize::MAX; n];
    best[source] = 0.0;
    for &x in &dag.order {
        if !best[x].is_finite() {
            continue;
        }
        for (y, c) in dag.successors(x) {
            let cand = best[x] + c;
            if cand < best[y] {
                best[y] = cand;
                parent[y] = x;
            }
        }
    }
    if !best[target].is_finite() {
        return Err(MStarError::NoDownhillPath);
    }
    Ok(super::dijkstra::walk_back(&parent, source, target))
}

/// Realization (b), the paper's §4.1: unrolls the DAG from `source` into the HFT (one node per
/// downhill path from the source), then, from the deepest parent nodes up, keeps at every node
/// only the child branch of lowest cost to the target (branches ending anywhere but the target
/// cost infinity). The branch left below the root is the path. Ties keep the child with the
/// smallest vertex index.
///
/// # Errors
/// [`MStarError::TreeTooLarge`] when the HFT has more than `limit` nodes (checked before
/// anything is built), [`MStarError::NoDownhillPath`].
///
/// # Complexity
/// `O(V + E)` to count the nodes, then `O(HFT nodes)` time and memory; the HFT grows
/// exponentially with the graph.
pub fn tree_path(
    dag: &FlowDag,
    source: usize,
    target: usize,
    limit: usize,
) -> Result<Vec<usize>, MStarError> {
    struct Node {
        vertex: usize,
        /// Cost of the edge from the parent node.
        cost: f64,
        children: std::ops::Range<usize>,
    }
    let nodes = dag.tree_size(source);
    if nodes > limit as f64 {
        return Err(MStarError::TreeTooLarge { nodes, limit });
    }
    // Breadth-first unrolling: node indices grow with depth, so children follow their parent
    // and every level is a contiguous range.
    let mut tree = vec![Node {
        vertex: source,
        cost: 0.0,
        children: 0..0,
    }];
    let mut next = 0;
    while next < tree.len() {
        let x = tree[next].vertex;
        let start = tree.len();
        if x != target {
            for (y, c) in dag.successors(x) {
                tree.push(Node {
                    vertex: y,
                    cost: c,
                    children: 0..0,
                });
            }
        }
        tree[next].children = start..tree.len();
        next += 1;
    }
    // Branch removal from the last parent nodes up to the root.
    let mut branch = vec![f64::INFINITY; tree.len()];
    let mut kept = vec![usize::MAX; tree.len()];
    for k in (0..tree.len()).rev() {
        let node = &tree[k];
        if node.vertex == target {
            branch[k] = 0.0;
            continue;
        }
        for child in node.children.clone() {
            let c = tree[child].cost + branch[child];
            if c < branch[k] {
                branch[k] = c;
                kept[k] = child;
            }
        }
    }
    if !branch[0].is_finite() {
        return Err(MStarError::NoDownhillPath);
    }
    let mut path = vec![source];
    let mut k = 0;
    while tree[k].vertex != target {
        k = kept[k];
        path.push(tree[k].vertex);
    }
    Ok(path)
}

/// One step of the successive relaxation, as in the paper's Fig. 8.
#[derive(Debug, Clone, PartialEq)]
pub enum RelaxStep {
    /// A junction (PFI > 1) whose branches all lead to the target through PFI = 1 vertices:
    /// the cheapest branch is kept, the first edges of the others are deleted (steps 2–6).
    Junction {
        /// The junction vertex.
        vertex: usize,
        /// Every branch as (first vertex after the junction, cost to the target), in
        /// increasing vertex order.
        branches: Vec<(usize, f64)>,
        /// The first vertex of the branch kept.
        kept: usize,
    },
    /// A vertex other than the source whose NFI dropped to zero: nothing flows into it any
    /// more, so its outgoing edges are deleted (step 7).
    Orphan {
        /// The vertex.
        vertex: usize,
        /// The heads of the deleted edges.
        removed: Vec<usize>,
    },
}

/// Realization (c), the paper's §4.2: successive relaxation of the flow graph.
///
/// Every vertex starts with its PFI (outgoing flow edges) and NFI (incoming ones). Starting at
/// the target and walking up against the flow, a vertex is processed once every vertex it
/// flows into has been (the paper's junction levels). A vertex with PFI = 1 simply extends the
/// chain below it; a junction compares its branches — each a chain of PFI = 1 vertices down to
/// the target, whose cost was recorded when the chain was built — keeps the cheapest and
/// deletes the first edge of every other one, decrementing its own PFI and the NFI of the
/// vertices cut off. A vertex other than the source whose NFI reaches zero loses its outgoing
/// edges, recursively (steps 7–8; vertices that no flow from the source reaches are removed
/// this way from the start). When the source has been processed, one branch is left: the path.
///
/// Returns the path and the steps taken.
///
/// # Errors
/// [`MStarError::NoDownhillPath`].
///
/// # Panics
/// Never: every vertex on the last live branch keeps a live out-edge until the target.
///
/// # Complexity
/// `O(V + E)`: every vertex is processed once, every edge deleted at most once, and a branch
/// cost is read from the chain's recorded cost instead of re-walking it.
pub fn relax(
    dag: &FlowDag,
    source: usize,
    target: usize,
) -> Result<(Vec<usize>, Vec<RelaxStep>), MStarError> {
    let n = dag.vertex_count();
    let mut r = Relaxation::new(dag, source);
    for v in 0..n {
        if v != source && r.nfi[v] == 0 && r.pfi[v] > 0 {
            r.orphan(v);
        }
    }

    // Cost from each processed vertex to the target along its (single) remaining branch.
    let mut to_target = vec![f64::INFINITY; n];
    let mut pending: Vec<usize> = (0..n).map(|v| dag.pfi(v)).collect();
    let mut queue: VecDeque<usize> = (0..n).filter(|&v| pending[v] == 0).collect();
    to_target[target] = 0.0;
    let mut source_done = false;
    while let Some(w) = queue.pop_front() {
        if w == source {
            source_done = true;
        }
        for k in dag.in_offsets[w]..dag.in_offsets[w + 1] {
            let u = dag.tails[dag.in_arcs[k]];
            pending[u] -= 1;
            if pending[u] > 0 {
                continue;
            }
            // Every vertex `u` flows into is processed: process `u`.
            queue.push_back(u);
            if r.dead[u] || u == target {
                continue;
            }
            if let Some(cost) = r.junction(u, &to_target) {
                to_target[u] = cost;
            }
        }
    }
    debug_assert!(
        source_done,
        "a DAG's reverse topological sweep reaches every vertex"
    );
    if !to_target[source].is_finite() {
        return Err(MStarError::NoDownhillPath);
    }
    // One branch is left from the source: follow it.
    let mut path = vec![source];
    let mut x = source;
    while x != target {
        let a = (dag.out_offsets[x]..dag.out_offsets[x + 1])
            .find(|&a| r.alive[a])
            .expect("a finite branch continues to the target");
        debug_assert_eq!(r.pfi[x], 1, "every vertex on the last branch has PFI 1");
        x = dag.heads[a];
        path.push(x);
    }
    Ok((path, r.steps))
}

/// The state of [`relax`]: live edges, flow indices, removed vertices and the steps taken.
struct Relaxation<'d> {
    dag: &'d FlowDag,
    source: usize,
    alive: Vec<bool>,
    pfi: Vec<usize>,
    nfi: Vec<usize>,
    dead: Vec<bool>,
    steps: Vec<RelaxStep>,
}

impl<'d> Relaxation<'d> {
    fn new(dag: &'d FlowDag, source: usize) -> Relaxation<'d> {
        let n = dag.vertex_count();
        Relaxation {
            dag,
            source,
            alive: vec![true; dag.arc_count()],
            pfi: (0..n).map(|v| dag.pfi(v)).collect(),
            nfi: (0..n).map(|v| dag.nfi(v)).collect(),
            dead: vec![false; n],
            steps: Vec::new(),
        }
    }

    /// Deletes the outgoing edges of `start` (whose NFI is zero), and recursively of every
    /// vertex other than the source left without incoming flow.
    fn orphan(&mut self, start: usize) {
        let dag = self.dag;
        let mut stack = vec![start];
        while let Some(v) = stack.pop() {
            if self.dead[v] {
                continue;
            }
            self.dead[v] = true;
            let mut removed = Vec::new();
            let arcs = dag.out_offsets[v]..dag.out_offsets[v + 1];
            for (live, &w) in self.alive[arcs.clone()].iter_mut().zip(&dag.heads[arcs]) {
                if !*live {
                    continue;
                }
                *live = false;
                self.pfi[v] -= 1;
                self.nfi[w] -= 1;
                removed.push(w);
                if self.nfi[w] == 0 && w != self.source {
                    stack.push(w);
                }
            }
            if !removed.is_empty() {
                self.steps.push(RelaxStep::Orphan { vertex: v, removed });
            }
        }
    }

    /// Keeps the first cheapest live branch out of `u` (smallest head among equal costs) and
    /// deletes the others, orphaning what they leave without flow; the kept branch's cost to
    /// the target, `None` when `u` has no live branch.
    fn junction(&mut self, u: usize, to_target: &[f64]) -> Option<f64> {
        let dag = self.dag;
        let live: Vec<(usize, f64)> = (dag.out_offsets[u]..dag.out_offsets[u + 1])
            .filter(|&a| self.alive[a])
            .map(|a| (a, dag.costs[a] + to_target[dag.heads[a]]))
            .collect();
        let &(best, best_cost) =
            live.iter()
                .fold(None, |acc: Option<&(usize, f64)>, b| match acc {
                    Some(a) if a.1 <= b.1 => Some(a),
                    _ => Some(b),
                })?;
        if live.len() > 1 {
            self.steps.push(RelaxStep::Junction {
                vertex: u,
                branches: live.iter().map(|&(a, c)| (dag.heads[a], c)).collect(),
                kept: dag.heads[best],
            });
            for &(a, _) in live.iter().filter(|&&(a, _)| a != best) {
                self.alive[a] = false;
                self.pfi[u] -= 1;
                let x = dag.heads[a];
                self.nfi[x] -= 1;
                if self.nfi[x] == 0 && x != self.source {
                    self.orphan(x);
                }
            }
        }
        Some(best_cost)
    }
}
