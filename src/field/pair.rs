//! Source/sink fields from one grounded factorization per graph.

use super::condition::{Conditioned, condition};
use super::spd::{RestrictedLaplacian, SpdFactor};
use super::{Field, FieldError};
use crate::graph::Graph;

/// A solve on a graph of up to 10⁴ edges is accepted when the KCL residual, summed over all
/// vertices, is at most this fraction of the current injected; on larger graphs the bound grows
/// with the edges ([`residual_tolerance`]), as the rounding of the residual itself does. For a
/// unit current the bound limits the relative error of the equivalent cost to half of it and
/// the error of every normalized potential to it.
pub const RESIDUAL_TOLERANCE: f64 = 1e-9;

/// The accepted relative residual on a graph with `edges` edges:
/// `RESIDUAL_TOLERANCE · max(1, edges / 10⁴)` (2·10⁻⁷ on a 1000×1000 grid).
pub fn residual_tolerance(edges: usize) -> f64 {
    RESIDUAL_TOLERANCE * (edges as f64 / 1e4).max(1.0)
}

/// At most this many refinement steps per solve.
const MAX_REFINEMENTS: usize = 12;

/// The conductance Laplacian with one vertex per connected component grounded (removed),
/// factored once. A unit current in at `s` and out at `t` is then one solve, and since only
/// potential differences matter it gives the field with `V_s = 1`, `V_t = 0` after scaling,
/// and the equivalent cost `Ceq_st = x_s − x_t` before (effective resistance).
///
/// The graph is first conditioned (negligible edges contracted, costs scaled by a power of two;
/// see [`MAX_COST_RATIO`](super::MAX_COST_RATIO)), and every solve is refined against the
/// exact Kirchhoff residual and checked: a result whose residual exceeds
/// [`residual_tolerance`] is refused, never returned.
///
/// # Complexity
/// [`new`](Self::new): conditioning (`O(E)`, `O(E log E)` for very wide cost ranges), symbolic
/// analysis plus factorization; [`refactor`](Self::refactor) for
/// new costs on the same topology skips the analysis. Each [`field`](Self::field) or
/// [`equivalent_cost`](Self::equivalent_cost): `O(nnz(L))`.
///
/// # Example
/// ```
/// use sbp::field::PairSolver;
/// use sbp::graph::Graph;
/// // Two parallel routes of cost 2 between 0 and 3: Ceq = 1.
/// let g = Graph::from_edges(4, [(0, 1, 1.0), (1, 3, 1.0), (0, 2, 1.0), (2, 3, 1.0)]).unwrap();
/// let solver = PairSolver::new(&g).unwrap();
/// assert!((solver.equivalent_cost(0, 3).unwrap() - 1.0).abs() < 1e-12);
/// let f = solver.field(0, 3).unwrap();
/// assert!((f.field.potentials[1] - 0.5).abs() < 1e-12);
/// ```
#[derive(Debug, Clone)]
pub struct PairSolver {
    graph: Graph,
    cond: Conditioned,
    lap: RestrictedLaplacian,
    factor: SpdFactor,
    /// Components of the conditioned graph (the same as the original's, renumbered).
    component: Vec<usize>,
    components: usize,
}

/// A source/sink field: `V_source = 1`, `V_sink = 0`, KCL elsewhere.
#[derive(Debug, Clone, PartialEq)]
pub struct PairField {
    /// The potentials.
    pub field: Field,
    /// The vertex held at 1.
    pub source: usize,
    /// The vertex held at 0.
    pub sink: usize,
    /// `Ceq = (V_source − V_sink) / I`, the effective resistance between source and sink.
    pub equivalent_cost: f64,
}

impl PairField {
    /// Total flow `I` leaving the source (and entering the sink): `1 / Ceq`.
    pub fn total_flow(&self) -> f64 {
        1.0 / self.equivalent_cost
    }
}

/// A verified source/sink field with the flow on every edge.
#[derive(Debug, Clone, PartialEq)]
pub struct FlowField {
    /// Potentials, the equivalent cost and the endpoints.
    pub pair: PairField,
    /// `flows[e]`: the flow on edge `e`, oriented from its smaller endpoint `u` to `v`.
    /// Contracted (negligible-cost) edges carry the flow Kirchhoff's law leaves them.
    pub flows: Vec<f64>,
}

impl PairSolver {
    /// Conditions `graph`, grounds the last vertex of every component and factors the rest.
    ///
    /// # Errors
    /// [`FieldError::CostRange`] for costs no `f64` factorization resolves, or a factorization
    /// failure.
    pub fn new(graph: &Graph) -> Result<PairSolver, FieldError> {
        let cond = condition(graph)?;
        let (component, components) = cond.graph.components();
        let lap = ground_each_component(&cond.graph, &component, components);
        let factor = SpdFactor::new(&lap, &cond.graph).map_err(|e| factor_error(graph, e))?;
        Ok(PairSolver {
            graph: graph.clone(),
            cond,
            lap,
            factor,
            component,
            components,
        })
    }

    /// Refactors for new costs on the same topology, reusing the symbolic analysis when the
    /// conditioning contracted the same edges.
    ///
    /// # Errors
    /// [`FieldError::TopologyChanged`] if `graph` has other vertices or edges, and the errors
    /// of [`new`](Self::new).
    pub fn refactor(&mut self, graph: &Graph) -> Result<(), FieldError> {
        if !graph.same_topology(&self.graph) {
            return Err(FieldError::TopologyChanged);
        }
        let cond = condition(graph)?;
        if cond.contracted != self.cond.contracted {
            *self = PairSolver::new(graph)?;
            return Ok(());
        }
        self.factor = SpdFactor::with_symbolic(self.factor.symbolic(), &self.lap, &cond.graph)
            .map_err(|e| factor_error(graph, e))?;
        self.cond = cond;
        self.graph = graph.clone();
        Ok(())
    }

    /// The graph this solver factored.
    pub fn graph(&self) -> &Graph {
        &self.graph
    }

    /// Fails with [`FieldError::NegligibleEdge`] when conditioning contracted an edge (its
    /// endpoints then share a potential): for planners that need strictly decreasing
    /// potentials along every edge that carries flow.
    ///
    /// # Errors
    /// As described.
    pub fn require_no_contraction(&self) -> Result<(), FieldError> {
        match self.cond.contracted.first() {
            None => Ok(()),
            Some(&id) => {
                let e = self.graph.edge(id);
                Err(FieldError::NegligibleEdge {
                    edge: (e.u, e.v, e.cost),
                })
            }
        }
    }

    fn check_pair(&self, s: usize, t: usize) -> Result<(), FieldError> {
        let n = self.graph.vertex_count();
        for v in [s, t] {
            if v >= n {
                return Err(FieldError::UnknownVertex(v));
            }
        }
        if s == t {
            return Err(FieldError::SameVertex(s));
        }
        if self.component[self.cond.cluster[s]] != self.component[self.cond.cluster[t]] {
            return Err(FieldError::NotConnected(s, t));
        }
        Ok(())
    }

    /// Potentials of the conditioned graph (grounds at 0) for the current `injection` on its
    /// vertices, refined until the Kirchhoff residual stops shrinking, and checked.
    fn solve_conditioned(&self, injection: &[f64]) -> Result<Vec<f64>, FieldError> {
        let g = &self.cond.graph;
        let current: f64 = injection.iter().map(|b| b.abs()).sum::<f64>() / 2.0;
        let mut x = vec![0.0; g.vertex_count()];
        if current == 0.0 {
            return Ok(x);
        }
        let mut rhs: Vec<f64> = (0..self.lap.dim())
            .map(|j| injection[self.lap.free_vertex(j)])
            .collect();
        let tolerance = residual_tolerance(g.edge_count());
        // A well-conditioned solve stops after one triangular solve and one residual.
        let refined = tolerance / 10.0;
        let mut residual = f64::INFINITY;
        for _ in 0..=MAX_REFINEMENTS {
            self.factor.solve_in_place(&mut rhs);
            let previous = if residual.is_finite() {
                x.clone()
            } else {
                Vec::new()
            };
            for (j, dx) in rhs.iter().enumerate() {
                x[self.lap.free_vertex(j)] += dx;
            }
            let r = kirchhoff_residual(g, &x, injection);
            let norm = r.iter().map(|v| v.abs()).sum::<f64>() / current;
            if residual.is_finite() && (norm.is_nan() || norm >= residual) {
                x = previous; // the correction made it worse: keep the better solution
                break;
            }
            let stalled = norm > 0.5 * residual;
            residual = norm;
            if norm <= refined || stalled {
                break;
            }
            for (j, slot) in rhs.iter_mut().enumerate() {
                *slot = r[self.lap.free_vertex(j)];
            }
        }
        if residual.is_nan() || residual > tolerance || x.iter().any(|v| !v.is_finite()) {
            return Err(FieldError::Unresolved { residual });
        }
        Ok(x)
    }

    /// The equivalent cost (effective resistance) between `s` and `t`, within a relative
    /// [`residual_tolerance`] (plus `1e-12` where negligible edges were contracted).
    ///
    /// # Errors
    /// Unknown vertices, `s == t`, `s` and `t` in different components, or a solve that does
    /// not pass its residual check.
    ///
    /// # Panics
    /// Never: a vertex is always found among the members of its own cluster.
    pub fn equivalent_cost(&self, s: usize, t: usize) -> Result<f64, FieldError> {
        self.check_pair(s, t)?;
        let (cs, ct) = (self.cond.cluster[s], self.cond.cluster[t]);
        if cs == ct {
            // Joined by negligible edges: the rest of the graph carries a negligible share of
            // the current, so the cluster alone decides.
            let (sub, members, _) = cluster_subgraph(&self.graph, &self.cond, s)?;
            let at = |v| members.binary_search(&v).expect("a member of its cluster");
            return PairSolver::new(&sub)?.equivalent_cost(at(s), at(t));
        }
        let mut b = vec![0.0; self.cond.graph.vertex_count()];
        b[cs] = 1.0;
        b[ct] = -1.0;
        let x = self.solve_conditioned(&b)?;
        Ok((x[cs] - x[ct]) / self.cond.scale)
    }

    /// The field with source `s` at 1 and sink `t` at 0.
    ///
    /// # Errors
    /// As [`equivalent_cost`](Self::equivalent_cost); [`FieldError::FloatingComponent`] when
    /// the graph has a component without `s` and `t`; [`FieldError::Unresolved`] when a
    /// solve fails its residual check. When `s` and `t` are joined by edges of negligible cost,
    /// the field is that of their cluster's subgraph, extended harmonically to the rest.
    pub fn field(&self, s: usize, t: usize) -> Result<PairField, FieldError> {
        match self.unit_field(s, t) {
            Err(FieldError::Unresolved { .. }) if self.same_cluster(s, t) => {
                self.cluster_flow_field(s, t).map(|f| f.pair)
            }
            other => other.map(|(pair, _)| pair),
        }
    }

    fn same_cluster(&self, s: usize, t: usize) -> bool {
        s < self.graph.vertex_count()
            && t < self.graph.vertex_count()
            && self.cond.cluster[s] == self.cond.cluster[t]
    }

    /// The field between two vertices joined by edges of negligible cost (one cluster `K`):
    /// the cluster's own edges carry all but a negligible share of the current (every route
    /// out of `K` and back costs at least `1e12` times more), so `K`'s potentials and flows are
    /// those of its own subgraph, and every other vertex takes the harmonic extension of `K`'s
    /// potentials (a Dirichlet problem with `K` fixed), checked by its Kirchhoff residual.
    /// Refused ([`FieldError::Unresolved`]) when negligible edges outside `K` were contracted
    /// too.
    fn cluster_flow_field(&self, s: usize, t: usize) -> Result<FlowField, FieldError> {
        let (sub, members, ids) = cluster_subgraph(&self.graph, &self.cond, s)?;
        let k = self.cond.cluster[s];
        let elsewhere = self.cond.contracted.iter().any(|&id| {
            let e = self.graph.edge(id);
            self.cond.cluster[e.u] != k || self.cond.cluster[e.v] != k
        });
        if elsewhere {
            // The extension's Dirichlet problem would keep those other negligible edges, and
            // their cost range is what no factorization resolves.
            return Err(FieldError::Unresolved {
                residual: f64::INFINITY,
            });
        }
        let at = |v: usize| {
            members
                .binary_search(&v)
                .map_err(|_| FieldError::UnknownVertex(v))
        };
        let inner = PairSolver::new(&sub)?.flow_field(at(s)?, at(t)?)?;
        let n = self.graph.vertex_count();
        let values: Vec<f64> = (0..members.len())
            .map(|i| inner.pair.field.potentials[i])
            .collect();
        let mut potentials = if members.len() == n {
            values.clone()
        } else {
            let outside = super::DirichletSystem::new(&self.graph, &members)?;
            outside.solve(&self.graph, &values)?.potentials
        };
        let mut flows = vec![0.0; self.graph.edge_count()];
        let mut inside = vec![false; self.graph.edge_count()];
        for (k, &id) in ids.iter().enumerate() {
            flows[id] = inner.flows[k];
            inside[id] = true;
        }
        // The extension's Kirchhoff residual at each vertex outside K, divided by the vertex's
        // total conductance: the error of its potential, in potential units.
        let mut residual = vec![0.0; n];
        let mut conductance = vec![0.0; n];
        for (id, e) in self.graph.edges().iter().enumerate() {
            if !inside[id] {
                let f = (potentials[e.u] - potentials[e.v]) / e.cost;
                flows[id] = f;
                residual[e.u] -= f;
                residual[e.v] += f;
                conductance[e.u] += 1.0 / e.cost;
                conductance[e.v] += 1.0 / e.cost;
            }
        }
        let mut is_member = vec![false; n];
        for &m in &members {
            is_member[m] = true;
        }
        let off = (0..n)
            .filter(|&v| !is_member[v] && conductance[v] > 0.0)
            .map(|v| residual[v].abs() / conductance[v])
            .fold(0.0, f64::max);
        if off.is_nan() || off > RESIDUAL_TOLERANCE {
            return Err(FieldError::Unresolved { residual: off });
        }
        let tolerance = residual_tolerance(self.graph.edge_count());
        for p in &mut potentials {
            *p = clamp_unit(*p, tolerance)?;
        }
        potentials[s] = 1.0;
        potentials[t] = 0.0;
        let pair = PairField {
            field: Field { potentials },
            source: s,
            sink: t,
            equivalent_cost: inner.pair.equivalent_cost,
        };
        Ok(FlowField { pair, flows })
    }

    /// [`field`](Self::field) and the unit-current potentials of the conditioned graph it
    /// came from (grounds at 0, differences free of the normalization's rounding).
    fn unit_field(&self, s: usize, t: usize) -> Result<(PairField, Vec<f64>), FieldError> {
        self.check_pair(s, t)?;
        if self.components > 1 {
            let cs = self.component[self.cond.cluster[s]];
            let vertex = (0..self.graph.vertex_count())
                .find(|&v| self.component[self.cond.cluster[v]] != cs)
                .ok_or(FieldError::NotConnected(s, t))?;
            return Err(FieldError::FloatingComponent { vertex });
        }
        let (cs, ct) = (self.cond.cluster[s], self.cond.cluster[t]);
        if cs == ct {
            return Err(FieldError::Unresolved {
                residual: f64::INFINITY,
            });
        }
        let mut b = vec![0.0; self.cond.graph.vertex_count()];
        b[cs] = 1.0;
        b[ct] = -1.0;
        let x = self.solve_conditioned(&b)?;
        let (xs, xt) = (x[cs], x[ct]);
        let ceq = xs - xt;
        let mut potentials: Vec<f64> = self
            .cond
            .cluster
            .iter()
            .map(|&c| {
                clamp_unit(
                    (x[c] - xt) / ceq,
                    residual_tolerance(self.cond.graph.edge_count()),
                )
            })
            .collect::<Result<_, _>>()?;
        // Exact boundary values, free of rounding.
        potentials[s] = 1.0;
        potentials[t] = 0.0;
        let pair = PairField {
            field: Field { potentials },
            source: s,
            sink: t,
            equivalent_cost: ceq / self.cond.scale,
        };
        Ok((pair, x))
    }

    /// The field with source `s` at 1 and sink `t` at 0 and the flow on every edge, Kirchhoff's
    /// law checked at every vertex. `O(E)` beyond [`field`](Self::field), plus one solve per
    /// cluster of contracted edges.
    ///
    /// # Errors
    /// As [`field`](Self::field).
    pub fn flow_field(&self, s: usize, t: usize) -> Result<FlowField, FieldError> {
        let (pair, x) = match self.unit_field(s, t) {
            Err(FieldError::Unresolved { .. }) if self.same_cluster(s, t) => {
                return self.cluster_flow_field(s, t);
            }
            other => other?,
        };
        // Flows of the unit current, from its own potentials (exact differences), then
        // scaled to the field's total flow.
        let unit: Vec<f64> = self
            .cond
            .cluster
            .iter()
            .map(|&c| x[c] / self.cond.scale)
            .collect();
        let mut injection = vec![0.0; self.graph.vertex_count()];
        injection[s] = 1.0;
        injection[t] = -1.0;
        let total = pair.total_flow();
        let flows = flows_for(&self.graph, &self.cond, &unit, &injection)?
            .into_iter()
            .map(|f| f * total)
            .collect();
        Ok(FlowField { pair, flows })
    }

    /// Potentials on the original vertices (original units, grounds at 0) for a current
    /// `injection` on the original vertices.
    fn solve_potentials(&self, injection: &[f64]) -> Result<Vec<f64>, FieldError> {
        let mut b = vec![0.0; self.cond.graph.vertex_count()];
        for (v, &x) in injection.iter().enumerate() {
            b[self.cond.cluster[v]] += x;
        }
        let x = self.solve_conditioned(&b)?;
        Ok(self
            .cond
            .cluster
            .iter()
            .map(|&c| x[c] / self.cond.scale)
            .collect())
    }
}

/// Flows on the original edges for `potentials` (original units) that solve the
/// conditioned problem with `injection` (original vertices): Ohm's law on the edges kept,
/// and a solve of each cluster's own edges for the current Kirchhoff's law leaves them.
fn flows_for(
    g: &Graph,
    cond: &Conditioned,
    potentials: &[f64],
    injection: &[f64],
) -> Result<Vec<f64>, FieldError> {
    let cluster = &cond.cluster;
    let mut flows = vec![0.0; g.edge_count()];
    let mut left = injection.to_vec(); // current still to leave each vertex
    for (id, e) in g.edges().iter().enumerate() {
        if cluster[e.u] != cluster[e.v] {
            let f = (potentials[e.u] - potentials[e.v]) / e.cost;
            flows[id] = f;
            left[e.u] -= f;
            left[e.v] += f;
        }
    }
    if cond.is_identity_contraction() {
        return Ok(flows);
    }
    let mut done = vec![false; g.vertex_count()];
    for v in 0..g.vertex_count() {
        if done[v] {
            continue;
        }
        let (sub, members, ids) = cluster_subgraph(g, cond, v)?;
        for &m in &members {
            done[m] = true;
        }
        if ids.is_empty() {
            continue;
        }
        // What must leave through the cluster's own edges sums to zero but for the rounding
        // of the outer solve: spread that mismatch evenly, so the cluster's problem is
        // consistent (it is far below the outer solve's tolerance).
        let mut b: Vec<f64> = members.iter().map(|&m| left[m]).collect();
        let mismatch = b.iter().sum::<f64>() / b.len() as f64;
        for x in &mut b {
            *x -= mismatch;
        }
        let solver = PairSolver::new(&sub)?;
        let x = solver.solve_potentials(&b)?;
        let sub_flows = flows_for(&sub, &solver.cond, &x, &b)?;
        for (k, &id) in ids.iter().enumerate() {
            flows[id] = sub_flows[k];
        }
    }
    Ok(flows)
}

/// The subgraph of the contracted edges inside the cluster of `v`, renumbered, with the map
/// from its vertices to the original ones and from its edges to the original edge ids.
fn cluster_subgraph(
    graph: &Graph,
    cond: &Conditioned,
    v: usize,
) -> Result<(Graph, Vec<usize>, Vec<usize>), FieldError> {
    let cluster = &cond.cluster;
    let c = cluster[v];
    let members: Vec<usize> = (0..graph.vertex_count())
        .filter(|&x| cluster[x] == c)
        .collect();
    let mut index = vec![usize::MAX; graph.vertex_count()];
    for (i, &x) in members.iter().enumerate() {
        index[x] = i;
    }
    // Only the contracted edges: they connect the cluster, and any other edge inside it
    // (parallel to a negligible route) carries a negligible share of the current.
    let ids: Vec<usize> = cond
        .contracted
        .iter()
        .copied()
        .filter(|&id| index[graph.edge(id).u] != usize::MAX)
        .collect();
    if ids.len() == graph.edge_count() {
        // The whole graph collapsed into one vertex: there is nothing smaller to recurse on.
        return Err(FieldError::Unresolved {
            residual: f64::INFINITY,
        });
    }
    let sub = Graph::from_edges(
        members.len(),
        ids.iter().map(|&id| {
            let e = graph.edge(id);
            (index[e.u], index[e.v], e.cost)
        }),
    )
    .map_err(|e| FieldError::Factorization(e.to_string()))?;
    Ok((sub, members, ids))
}

/// The Laplacian pattern with the last vertex of every component grounded.
fn ground_each_component(
    graph: &Graph,
    component: &[usize],
    components: usize,
) -> RestrictedLaplacian {
    let mut is_ground = vec![false; graph.vertex_count()];
    let mut seen = vec![false; components];
    for v in (0..graph.vertex_count()).rev() {
        if !seen[component[v]] {
            seen[component[v]] = true;
            is_ground[v] = true;
        }
    }
    RestrictedLaplacian::new(graph, |v| is_ground[v])
}

/// A failed factorization of a graph whose costs passed conditioning: reported with the cost
/// range, since that is what makes a Laplacian numerically indefinite.
fn factor_error(graph: &Graph, e: FieldError) -> FieldError {
    let cheap = graph
        .edges()
        .iter()
        .min_by(|a, b| a.cost.total_cmp(&b.cost));
    let dear = graph
        .edges()
        .iter()
        .max_by(|a, b| a.cost.total_cmp(&b.cost));
    match (e, cheap, dear) {
        (FieldError::Factorization(_), Some(lo), Some(hi)) => FieldError::CostRange {
            cheap: (lo.u, lo.v, lo.cost),
            dear: (hi.u, hi.v, hi.cost),
            ratio: hi.cost / lo.cost,
        },
        (e, _, _) => e,
    }
}

/// A normalized potential, which lies in [0, 1] by the maximum principle: rounding slightly
/// outside is clamped, anything further is an error.
fn clamp_unit(p: f64, tolerance: f64) -> Result<f64, FieldError> {
    if (-tolerance..=1.0 + tolerance).contains(&p) {
        Ok(p.clamp(0.0, 1.0))
    } else {
        Err(FieldError::Unresolved { residual: p })
    }
}

/// `injection − L x` at every vertex, with `L x` summed edge by edge (no cancellation in a
/// stored diagonal). `O(V + E)`.
pub(crate) fn kirchhoff_residual(graph: &Graph, x: &[f64], injection: &[f64]) -> Vec<f64> {
    let mut r = injection.to_vec();
    for e in graph.edges() {
        let f = (x[e.u] - x[e.v]) / e.cost;
        r[e.u] -= f;
        r[e.v] += f;
    }
    r
}

impl FlowField {
    /// Checks the field independently of how it was solved: finite numbers, potentials in
    /// [0, 1] with the source at 1 and the sink at 0, a positive finite equivalent cost, and
    /// Kirchhoff's law at every vertex (net outflow `1/Ceq` at the source, `−1/Ceq` at the
    /// sink, 0 elsewhere) within `10 ·` [`residual_tolerance`] of the total flow, summed over
    /// the vertices (`1e-8` up to 10⁴ edges). `O(V + E)`.
    ///
    /// # Errors
    /// [`FieldError::CheckFailed`] naming the first violation.
    pub fn check(&self, graph: &Graph) -> Result<(), FieldError> {
        let fail = |what: String| Err(FieldError::CheckFailed(what));
        let p = &self.pair.field.potentials;
        let (s, t) = (self.pair.source, self.pair.sink);
        let ceq = self.pair.equivalent_cost;
        if p.len() != graph.vertex_count() || self.flows.len() != graph.edge_count() {
            return fail("the field does not match the graph".into());
        }
        if !(ceq.is_finite() && ceq > 0.0) {
            return fail(format!("equivalent cost {ceq} is not positive and finite"));
        }
        if let Some(v) = (0..p.len()).find(|&v| !(0.0..=1.0).contains(&p[v])) {
            return fail(format!(
                "potential {} at vertex {v} is outside [0, 1]",
                p[v]
            ));
        }
        if p[s] != 1.0 || p[t] != 0.0 {
            return fail("source and sink potentials are not 1 and 0".into());
        }
        if let Some(e) = self.flows.iter().position(|f| !f.is_finite()) {
            return fail(format!("flow {} on edge {e} is not finite", self.flows[e]));
        }
        let total = 1.0 / ceq;
        let mut net = vec![0.0; p.len()];
        for (e, f) in graph.edges().iter().zip(&self.flows) {
            net[e.u] += f;
            net[e.v] -= f;
        }
        net[s] -= total;
        net[t] += total;
        let residual = net.iter().map(|x| x.abs()).sum::<f64>() / total;
        let tolerance = 10.0 * residual_tolerance(graph.edge_count());
        if residual.is_nan() || residual > tolerance {
            return fail(format!(
                "Kirchhoff's law fails: relative residual {residual:e} above {tolerance:e}"
            ));
        }
        Ok(())
    }
}

/// The source/sink field by the paper's Gauss–Seidel update (18), on the same conditioned graph
/// as [`PairSolver`] (negligible edges contracted, costs scaled), with the flow on every edge.
///
/// # Errors
/// As [`PairSolver::field`], and [`FieldError::NotConverged`].
///
/// # Complexity
/// As [`gauss_seidel`](super::gauss_seidel), plus `O(E log E)` conditioning.
pub fn gauss_seidel_pair(
    graph: &Graph,
    s: usize,
    t: usize,
    options: super::GaussSeidel,
) -> Result<FlowField, FieldError> {
    let n = graph.vertex_count();
    if s >= n || t >= n {
        return Err(FieldError::UnknownVertex(s.max(t)));
    }
    if s == t {
        return Err(FieldError::SameVertex(s));
    }
    let (comp, _) = graph.components();
    if comp[s] != comp[t] {
        return Err(FieldError::NotConnected(s, t));
    }
    super::check_dirichlet(graph, [(s, 1.0), (t, 0.0)].into_iter())?;
    let cond = condition(graph)?;
    let (cs, ct) = (cond.cluster[s], cond.cluster[t]);
    if cs == ct {
        return Err(FieldError::Unresolved {
            residual: f64::INFINITY,
        });
    }
    let f = super::gauss_seidel(&cond.graph, &[(cs, 1.0), (ct, 0.0)], options)?;
    let outflow = super::net_outflow(&cond.graph, &f, cs);
    let ceq = 1.0 / outflow / cond.scale;
    let mut potentials: Vec<f64> = cond
        .cluster
        .iter()
        .map(|&c| clamp_unit(f.potentials[c], residual_tolerance(graph.edge_count())))
        .collect::<Result<_, _>>()?;
    potentials[s] = 1.0;
    potentials[t] = 0.0;
    let pair = PairField {
        field: Field { potentials },
        source: s,
        sink: t,
        equivalent_cost: ceq,
    };
    let mut injection = vec![0.0; n];
    injection[s] = pair.total_flow();
    injection[t] = -pair.total_flow();
    let flows = flows_for(graph, &cond, &pair.field.potentials, &injection)?;
    Ok(FlowField { pair, flows })
}
