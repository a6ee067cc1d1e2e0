//! Weighted undirected graphs in compressed sparse row (CSR) form.
//!
//! [`Graph`] is the topology plus one positive cost per undirected edge; it knows nothing of
//! labels. [`LabeledGraph`] adds string labels for graphs read from files, and [`Grid`] builds
//! four-neighbour grids with walls, the graphs the puzzle solver works on.

mod grid;
mod io;
pub mod random;

pub use grid::Grid;
pub use io::{ParseError, read_dimacs, read_edge_list, read_graph_file};

use ahash::AHashMap;

/// The smallest edge cost accepted. With every cost in [`MIN_COST`, `MAX_COST`] every sum of
/// up to 2^32 costs or conductances (path costs, vertex degrees, flows) is finite in `f64`.
pub const MIN_COST: f64 = 1e-280;
/// The largest edge cost accepted (see [`MIN_COST`]).
pub const MAX_COST: f64 = 1e280;

/// True when `cost` lies in [`MIN_COST`, `MAX_COST`] (so it is positive and finite).
pub fn cost_in_range(cost: f64) -> bool {
    (MIN_COST..=MAX_COST).contains(&cost)
}

/// Errors from building a graph out of edges.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GraphError {
    /// An edge names a vertex index that is not below the vertex count.
    #[error("edge ({u}, {v}) names a vertex outside 0..{n}")]
    VertexOutOfRange {
        /// One endpoint.
        u: usize,
        /// The other endpoint.
        v: usize,
        /// The vertex count.
        n: usize,
    },
    /// An edge joins a vertex to itself.
    #[error("self-loop at vertex {0}")]
    SelfLoop(usize),
    /// A cost outside [`MIN_COST`, `MAX_COST`]: zero, negative, NaN, infinite or extreme.
    #[error("edge ({u}, {v}) has cost {cost}; costs must lie between 1e-280 and 1e280")]
    BadCost {
        /// One endpoint.
        u: usize,
        /// The other endpoint.
        v: usize,
        /// The offending cost.
        cost: f64,
    },
    /// More vertices or edges than the 32-bit CSR indices hold.
    #[error("graph too large: {0}")]
    TooLarge(String),
}

/// One undirected edge `u`–`v` (stored with `u < v`) and its cost, after parallel edges were
/// combined as parallel conductances.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Edge {
    /// The smaller endpoint.
    pub u: usize,
    /// The larger endpoint.
    pub v: usize,
    /// The cost `C_uv > 0` (a resistance; its inverse is the conductance).
    pub cost: f64,
}

/// A weighted undirected graph on vertices `0..n` in CSR form.
///
/// Neighbour lists are sorted by vertex index; every adjacency entry knows the edge it belongs
/// to, so flows can be stored once per edge. Building is `O(E log E)` (sorting to merge parallel
/// edges); neighbour iteration is `O(deg)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Graph {
    offsets: Vec<usize>,
    neighbors: Vec<u32>,
    edge_ids: Vec<u32>,
    edges: Vec<Edge>,
}

impl Graph {
    /// Builds a graph on `n` vertices from `(u, v, cost)` triples. Parallel edges combine as
    /// parallel conductances (`1/C = sum 1/C_k`).
    ///
    /// # Errors
    /// Self-loops, out-of-range vertices and costs that are not positive and finite.
    ///
    /// # Example
    /// ```
    /// let g = sbp::graph::Graph::from_edges(3, [(0, 1, 2.0), (1, 0, 2.0), (1, 2, 1.0)]).unwrap();
    /// assert_eq!(g.edge_count(), 2);
    /// assert_eq!(g.edge(0).cost, 1.0); // two parallel edges of cost 2
    /// ```
    pub fn from_edges(
        n: usize,
        edges: impl IntoIterator<Item = (usize, usize, f64)>,
    ) -> Result<Graph, GraphError> {
        if n >= u32::MAX as usize {
            return Err(GraphError::TooLarge(format!("{n} vertices")));
        }
        let mut list: Vec<(u32, u32, f64)> = Vec::new();
        for (u, v, cost) in edges {
            if u >= n || v >= n {
                return Err(GraphError::VertexOutOfRange { u, v, n });
            }
            if u == v {
                return Err(GraphError::SelfLoop(u));
            }
            if !cost_in_range(cost) {
                return Err(GraphError::BadCost { u, v, cost });
            }
            let (a, b) = if u < v { (u, v) } else { (v, u) };
            list.push((a as u32, b as u32, cost));
        }
        list.sort_unstable_by(|x, y| (x.0, x.1).cmp(&(y.0, y.1)).then(x.2.total_cmp(&y.2)));
        let mut merged: Vec<Edge> = Vec::with_capacity(list.len());
        let mut k = 0;
        while k < list.len() {
            let (a, b, cheapest) = list[k];
            let mut end = k + 1;
            while end < list.len() && (list[end].0, list[end].1) == (a, b) {
                end += 1;
            }
            merged.push(Edge {
                u: a as usize,
                v: b as usize,
                cost: parallel_cost(cheapest, list[k + 1..end].iter().map(|e| e.2)),
            });
            k = end;
        }
        Self::from_merged(n, merged)
    }

    /// Builds the CSR arrays from edges that are unique, sorted by `(u, v)`, with `u < v`.
    fn from_merged(n: usize, edges: Vec<Edge>) -> Result<Graph, GraphError> {
        if 2 * edges.len() >= u32::MAX as usize {
            return Err(GraphError::TooLarge(format!("{} edges", edges.len())));
        }
        let mut degree = vec![0usize; n + 1];
        for e in &edges {
            degree[e.u + 1] += 1;
            degree[e.v + 1] += 1;
        }
        for i in 0..n {
            degree[i + 1] += degree[i];
        }
        let offsets = degree;
        let mut fill = offsets.clone();
        let mut neighbors = vec![0u32; 2 * edges.len()];
        let mut edge_ids = vec![0u32; 2 * edges.len()];
        // Edges come sorted by (u, v), so vertex x first receives its smaller neighbours (edges
        // (u, x), in increasing u) and then its larger ones (edges (x, v), in increasing v):
        // every neighbour list ends up sorted without a sort.
        for (id, e) in edges.iter().enumerate() {
            neighbors[fill[e.u]] = e.v as u32;
            edge_ids[fill[e.u]] = id as u32;
            fill[e.u] += 1;
            neighbors[fill[e.v]] = e.u as u32;
            edge_ids[fill[e.v]] = id as u32;
            fill[e.v] += 1;
        }
        debug_assert!((0..n).all(|x| neighbors[offsets[x]..offsets[x + 1]].is_sorted()));
        Ok(Graph {
            offsets,
            neighbors,
            edge_ids,
            edges,
        })
    }

    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Number of undirected edges (after merging parallel edges).
    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }

    /// The edge with index `id`.
    pub fn edge(&self, id: usize) -> Edge {
        self.edges[id]
    }

    /// All edges, each once, with `u < v`.
    pub fn edges(&self) -> &[Edge] {
        &self.edges
    }

    /// Degree of `x`.
    pub fn degree(&self, x: usize) -> usize {
        self.offsets[x + 1] - self.offsets[x]
    }

    /// Neighbours of `x` in increasing order, each with the cost of the joining edge and the
    /// edge's index. `O(deg x)`.
    pub fn neighbors(&self, x: usize) -> impl ExactSizeIterator<Item = Neighbor> + '_ {
        let range = self.offsets[x]..self.offsets[x + 1];
        range.map(move |k| {
            let edge = self.edge_ids[k] as usize;
            Neighbor {
                vertex: self.neighbors[k] as usize,
                edge,
                cost: self.edges[edge].cost,
            }
        })
    }

    /// The edge joining `a` and `b`, if any. `O(log deg a)`.
    pub fn find_edge(&self, a: usize, b: usize) -> Option<usize> {
        let range = self.offsets[a]..self.offsets[a + 1];
        let list = &self.neighbors[range.clone()];
        list.binary_search(&(b as u32))
            .ok()
            .map(|k| self.edge_ids[range.start + k] as usize)
    }

    /// Component index of every vertex (components numbered in order of their smallest vertex)
    /// and the number of components. `O(V + E)`.
    pub fn components(&self) -> (Vec<usize>, usize) {
        let n = self.vertex_count();
        let mut comp = vec![usize::MAX; n];
        let mut count = 0;
        let mut stack = Vec::new();
        for start in 0..n {
            if comp[start] != usize::MAX {
                continue;
            }
            comp[start] = count;
            stack.push(start);
            while let Some(x) = stack.pop() {
                for nb in self.neighbors(x) {
                    if comp[nb.vertex] == usize::MAX {
                        comp[nb.vertex] = count;
                        stack.push(nb.vertex);
                    }
                }
            }
            count += 1;
        }
        (comp, count)
    }

    /// The same topology with every edge cost replaced by `cost(edge)`.
    ///
    /// # Errors
    /// A new cost outside [`MIN_COST`, `MAX_COST`].
    pub fn with_costs(&self, mut cost: impl FnMut(Edge) -> f64) -> Result<Graph, GraphError> {
        let mut g = self.clone();
        for e in &mut g.edges {
            let c = cost(*e);
            if !cost_in_range(c) {
                return Err(GraphError::BadCost {
                    u: e.u,
                    v: e.v,
                    cost: c,
                });
            }
            e.cost = c;
        }
        Ok(g)
    }

    /// True when both graphs have the same vertices and edges (costs may differ).
    pub fn same_topology(&self, other: &Graph) -> bool {
        self.offsets == other.offsets && self.neighbors == other.neighbors
    }

    /// Sum of the costs along `path`, or `None` if two consecutive vertices are not adjacent.
    pub fn path_cost(&self, path: &[usize]) -> Option<f64> {
        path.windows(2).try_fold(0.0, |acc, w| {
            self.find_edge(w[0], w[1]).map(|e| acc + self.edges[e].cost)
        })
    }
}

/// The cost of parallel edges: `1 / sum(1 / c_k)`, computed as `c_min / sum(c_min / c_k)` so
/// that no conductance overflows. `cheapest` is the smallest cost, `others` the rest.
fn parallel_cost(cheapest: f64, others: impl Iterator<Item = f64>) -> f64 {
    let sum: f64 = others.map(|c| cheapest / c).sum();
    cheapest / (1.0 + sum)
}

/// One entry of a neighbour list.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Neighbor {
    /// The neighbouring vertex.
    pub vertex: usize,
    /// Index of the joining edge.
    pub edge: usize,
    /// Cost of the joining edge.
    pub cost: f64,
}

/// A [`Graph`] whose vertices carry string labels, as read from a file.
#[derive(Debug, Clone)]
pub struct LabeledGraph {
    /// The topology and costs.
    pub graph: Graph,
    labels: Vec<String>,
    index: AHashMap<String, usize>,
}

impl LabeledGraph {
    /// Wraps `graph` with `labels[v]` naming vertex `v`. Labels must be unique and as many as
    /// the vertices.
    ///
    /// # Panics
    /// When `labels` does not hold one label per vertex.
    pub fn new(graph: Graph, labels: Vec<String>) -> LabeledGraph {
        assert_eq!(graph.vertex_count(), labels.len(), "one label per vertex");
        let index: AHashMap<String, usize> = labels
            .iter()
            .enumerate()
            .map(|(i, l)| (l.clone(), i))
            .collect();
        assert_eq!(index.len(), labels.len(), "labels must be unique");
        LabeledGraph {
            graph,
            labels,
            index,
        }
    }

    /// The vertex called `label`.
    pub fn vertex(&self, label: &str) -> Option<usize> {
        self.index.get(label).copied()
    }

    /// The label of vertex `v`.
    pub fn label(&self, v: usize) -> &str {
        &self.labels[v]
    }

    /// All labels in vertex order.
    pub fn labels(&self) -> &[String] {
        &self.labels
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parallel_edges_combine_as_conductances() {
        let g = Graph::from_edges(2, [(0, 1, 3.0), (1, 0, 6.0)]).unwrap();
        assert_eq!(g.edge_count(), 1);
        assert!((g.edge(0).cost - 2.0).abs() < 1e-15);
    }

    #[test]
    fn rejects_bad_edges() {
        assert_eq!(
            Graph::from_edges(2, [(0, 0, 1.0)]),
            Err(GraphError::SelfLoop(0))
        );
        assert!(matches!(
            Graph::from_edges(2, [(0, 1, 0.0)]),
            Err(GraphError::BadCost { .. })
        ));
        assert!(matches!(
            Graph::from_edges(2, [(0, 1, f64::NAN)]),
            Err(GraphError::BadCost { .. })
        ));
        assert!(matches!(
            Graph::from_edges(2, [(0, 1, f64::INFINITY)]),
            Err(GraphError::BadCost { .. })
        ));
        assert!(matches!(
            Graph::from_edges(2, [(0, 2, 1.0)]),
            Err(GraphError::VertexOutOfRange { .. })
        ));
    }

    #[test]
    fn neighbour_lists_are_sorted_and_edges_found() {
        let g = Graph::from_edges(4, [(3, 0, 1.0), (2, 0, 1.0), (1, 0, 1.0), (3, 1, 2.0)]).unwrap();
        let n0: Vec<usize> = g.neighbors(0).map(|nb| nb.vertex).collect();
        assert_eq!(n0, vec![1, 2, 3]);
        let e = g.find_edge(1, 3).unwrap();
        assert_eq!(g.edge(e).cost, 2.0);
        assert_eq!(g.find_edge(1, 2), None);
        assert_eq!(g.path_cost(&[2, 0, 3, 1]), Some(4.0));
        assert_eq!(g.path_cost(&[2, 1]), None);
    }

    #[test]
    fn components_are_counted() {
        let g = Graph::from_edges(5, [(0, 1, 1.0), (3, 4, 1.0)]).unwrap();
        let (comp, count) = g.components();
        assert_eq!(count, 3);
        assert_eq!(comp, vec![0, 0, 1, 2, 2]);
    }
}
