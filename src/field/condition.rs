//! Numerical conditioning of a graph before a field solve.
//!
//! Two transformations, each exact or with a proven error bound:
//! - **Contraction** of edges whose cost is negligible against the rest, only when the costs
//!   span more than [`MAX_COST_RATIO`]: the `k` cheapest edges are merged (their endpoints
//!   become one vertex), for the smallest `k` that brings the ratio within range and whose total
//!   cost `P_k` satisfies `P_k <= 1e-12 · c_k / E`, `c_k` the cheapest edge kept. Setting an edge's cost to zero
//!   lowers every equivalent cost by at most that cost (`dCeq/dC_e = I_e² <= 1` for a unit
//!   current), and every equivalent cost between distinct merged vertices is at least
//!   `c_k / E` (the cut around one of them carries at most `E / c_k` conductance), so the
//!   relative change of every such equivalent cost is at most `1e-12`.
//! - **Scaling** by a power of two so that the largest remaining cost lies in `[1, 2)`: exact in
//!   floating point.
//!
//! What remains must have a cost ratio of at most [`MAX_COST_RATIO`]; wider ranges are refused
//! with [`FieldError::CostRange`], naming the two edges.

use super::FieldError;
use crate::graph::{Edge, Graph};

/// Relative error allowed by contraction (see the module docs).
const CONTRACTION_TOLERANCE: f64 = 1e-12;

/// The widest ratio of edge costs (after contraction) that a field solve accepts. Beyond it the
/// grounded Laplacian's smallest eigenvalues approach the rounding of its diagonal and a
/// factorization in `f64`, even refined, no longer resolves them.
pub const MAX_COST_RATIO: f64 = 1e13;

/// A graph prepared for factorization: contracted, scaled, with the maps back.
#[derive(Debug, Clone)]
pub(crate) struct Conditioned {
    /// The contracted graph with scaled costs.
    pub(crate) graph: Graph,
    /// `cluster[v]`: the contracted vertex of original vertex `v`.
    pub(crate) cluster: Vec<usize>,
    /// Conditioned cost = original cost × `scale` (a power of two).
    pub(crate) scale: f64,
    /// Original edge ids that were contracted, sorted.
    pub(crate) contracted: Vec<usize>,
}

impl Conditioned {
    /// True when no edge was contracted.
    pub(crate) fn is_identity_contraction(&self) -> bool {
        self.contracted.is_empty()
    }
}

/// Conditions `graph`. `O(E)` when the cost ratio is below `1e12`, `O(E log E)` otherwise.
///
/// # Errors
/// [`FieldError::CostRange`] when the remaining costs span more than [`MAX_COST_RATIO`].
pub(crate) fn condition(graph: &Graph) -> Result<Conditioned, FieldError> {
    let edges = graph.edges();
    let n = graph.vertex_count();
    let contracted = negligible_edges(edges);
    let mut cluster: Vec<usize> = (0..n).collect();
    if !contracted.is_empty() {
        let mut uf = UnionFind::new(n);
        for &id in &contracted {
            uf.union(edges[id].u, edges[id].v);
        }
        let mut number = vec![usize::MAX; n];
        let mut next = 0;
        for (v, slot) in cluster.iter_mut().enumerate() {
            let root = uf.find(v);
            if number[root] == usize::MAX {
                number[root] = next;
                next += 1;
            }
            *slot = number[root];
        }
    }
    let clusters = cluster.iter().copied().max().map_or(0, |m| m + 1);
    let mut kept: Vec<(usize, Edge)> = Vec::with_capacity(edges.len() - contracted.len());
    let mut is_contracted = vec![false; edges.len()];
    for &id in &contracted {
        is_contracted[id] = true;
    }
    for (id, e) in edges.iter().enumerate() {
        if !is_contracted[id] && cluster[e.u] != cluster[e.v] {
            kept.push((id, *e));
        }
    }
    let (mut lo, mut hi) = (None::<Edge>, None::<Edge>);
    for &(_, e) in &kept {
        if lo.is_none_or(|l| e.cost < l.cost) {
            lo = Some(e);
        }
        if hi.is_none_or(|h| e.cost > h.cost) {
            hi = Some(e);
        }
    }
    let scale = match (lo, hi) {
        (Some(lo), Some(hi)) => {
            let ratio = hi.cost / lo.cost;
            if ratio > MAX_COST_RATIO {
                return Err(FieldError::CostRange {
                    cheap: (lo.u, lo.v, lo.cost),
                    dear: (hi.u, hi.v, hi.cost),
                    ratio,
                });
            }
            // 2^-floor(log2(hi)): exact, and it brings the largest cost into [1, 2).
            let exponent = hi.cost.log2().floor() as i32;
            2f64.powi(-exponent)
        }
        _ => 1.0,
    };
    let triples = kept
        .iter()
        .map(|&(_, e)| (cluster[e.u], cluster[e.v], e.cost * scale));
    let graph = Graph::from_edges(clusters, triples).map_err(|e| {
        FieldError::Factorization(format!("cannot build the conditioned graph: {e}"))
    })?;
    Ok(Conditioned {
        graph,
        cluster,
        scale,
        contracted,
    })
}

/// The edges to contract (sorted by edge id): none when the costs span at most
/// [`MAX_COST_RATIO`]; otherwise the shortest prefix of the edges in increasing cost that is
/// negligible (total at most `1e-12 · c_k / E`, `c_k` the first edge left out) and leaves a
/// ratio within range, or failing that the longest negligible prefix.
fn negligible_edges(edges: &[Edge]) -> Vec<usize> {
    let (lo, hi) = edges.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), e| {
        (lo.min(e.cost), hi.max(e.cost))
    });
    if edges.is_empty() || hi / lo <= MAX_COST_RATIO {
        return Vec::new();
    }
    let mut order: Vec<usize> = (0..edges.len()).collect();
    order.sort_by(|&a, &b| edges[a].cost.total_cmp(&edges[b].cost));
    let count = edges.len() as f64;
    let mut prefix = 0.0;
    let mut take = 0;
    for (k, &id) in order.iter().enumerate() {
        let c = edges[id].cost;
        if k > 0 && prefix <= CONTRACTION_TOLERANCE * c / count {
            take = k;
            if hi / c <= MAX_COST_RATIO {
                break;
            }
        }
        prefix += c;
    }
    let mut chosen = order[..take].to_vec();
    chosen.sort_unstable();
    chosen
}

/// Disjoint sets with path halving and union by size. Near-constant time per operation.
struct UnionFind {
    parent: Vec<usize>,
    size: Vec<usize>,
}

impl UnionFind {
    fn new(n: usize) -> Self {
        UnionFind {
            parent: (0..n).collect(),
            size: vec![1; n],
        }
    }

    fn find(&mut self, mut x: usize) -> usize {
        while self.parent[x] != x {
            self.parent[x] = self.parent[self.parent[x]];
            x = self.parent[x];
        }
        x
    }

    fn union(&mut self, a: usize, b: usize) {
        let (mut a, mut b) = (self.find(a), self.find(b));
        if a == b {
            return;
        }
        if self.size[a] < self.size[b] {
            std::mem::swap(&mut a, &mut b);
        }
        self.parent[b] = a;
        self.size[a] += self.size[b];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_negligible_edge_is_contracted_and_the_rest_scaled() {
        let g = Graph::from_edges(3, [(0, 1, 1e-17), (1, 2, 1.0)]).unwrap();
        let c = condition(&g).unwrap();
        assert_eq!(c.contracted, vec![0]);
        assert_eq!(c.cluster, vec![0, 0, 1]);
        assert_eq!(c.graph.edge_count(), 1);
        assert_eq!(c.graph.edge(0).cost, 1.0);
        let g = Graph::from_edges(2, [(0, 1, 1e-200)]).unwrap();
        let c = condition(&g).unwrap();
        assert!(c.contracted.is_empty());
        assert!((1.0..2.0).contains(&c.graph.edge(0).cost));
        assert_eq!(c.graph.edge(0).cost / c.scale, 1e-200);
    }

    #[test]
    fn an_unresolvable_range_is_refused() {
        // Costs spread evenly over 16 decades: no prefix is negligible, the ratio is too wide.
        let g =
            Graph::from_edges(5, [(0, 1, 1.0), (1, 2, 1e4), (2, 3, 1e8), (3, 4, 1e16)]).unwrap();
        assert!(matches!(condition(&g), Err(FieldError::CostRange { .. })));
        // A ratio within range is left alone.
        let g = Graph::from_edges(3, [(0, 1, 1.0), (1, 2, 1e13)]).unwrap();
        assert!(condition(&g).unwrap().contracted.is_empty());
        let g =
            Graph::from_edges(4, [(0, 1, 1.0), (1, 2, 1e-16), (2, 3, 1.0), (0, 3, 3.0)]).unwrap();
        let c = condition(&g).unwrap();
        assert_eq!(c.contracted.len(), 1);
        assert_eq!(g.edge(c.contracted[0]).cost, 1e-16);
    }
}
