//! Dijkstra's algorithm, the reference for shortest paths.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use crate::graph::Graph;

/// A path and its cost.
#[derive(Debug, Clone, PartialEq)]
pub struct Route {
    /// Vertices from source to target.
    pub path: Vec<usize>,
    /// Sum of the edge costs along `path`.
    pub cost: f64,
}

/// Min-heap entry ordered by cost (ties by vertex, for determinism).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Queued {
    pub(crate) cost: f64,
    pub(crate) vertex: usize,
}

impl Eq for Queued {}

impl Ord for Queued {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .cost
            .total_cmp(&self.cost)
            .then_with(|| other.vertex.cmp(&self.vertex))
    }
}

impl PartialOrd for Queued {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// Shortest-path distances from `source` to every vertex (`f64::INFINITY` when unreachable).
/// `O(E log V)`.
pub fn distances(graph: &Graph, source: usize) -> Vec<f64> {
    search(graph, source, None).0
}

/// A least-cost path from `source` to `target`, or `None` when there is none.
/// `O(E log V)`.
///
/// # Example
/// ```
/// use sbp::graph::Graph;
/// let g = Graph::from_edges(3, [(0, 1, 1.0), (1, 2, 1.0), (0, 2, 5.0)]).unwrap();
/// let r = sbp::plan::shortest_path(&g, 0, 2).unwrap();
/// assert_eq!((r.path, r.cost), (vec![0, 1, 2], 2.0));
/// ```
pub fn shortest_path(graph: &Graph, source: usize, target: usize) -> Option<Route> {
    let (dist, parent) = search(graph, source, Some(target));
    if !dist[target].is_finite() {
        return None;
    }
    Some(Route {
        path: walk_back(&parent, source, target),
        cost: dist[target],
    })
}

/// The path from `source` to `target` read back through `parent` links. `O(path)`.
pub(crate) fn walk_back(parent: &[usize], source: usize, target: usize) -> Vec<usize> {
    let mut path = vec![target];
    let mut x = target;
    while x != source {
        x = parent[x];
        path.push(x);
    }
    path.reverse();
    path
}

fn search(graph: &Graph, source: usize, stop: Option<usize>) -> (Vec<f64>, Vec<usize>) {
    let n = graph.vertex_count();
    let mut dist = vec![f64::INFINITY; n];
    let mut parent = vec![usize::MAX; n];
    let mut done = vec![false; n];
    let mut heap = BinaryHeap::new();
    dist[source] = 0.0;
    heap.push(Queued {
        cost: 0.0,
        vertex: source,
    });
    while let Some(Queued { cost, vertex }) = heap.pop() {
        if done[vertex] {
            continue;
        }
        done[vertex] = true;
        if Some(vertex) == stop {
            break;
        }
        for nb in graph.neighbors(vertex) {
            let c = cost + nb.cost;
            if c < dist[nb.vertex] {
                dist[nb.vertex] = c;
                parent[nb.vertex] = vertex;
                heap.push(Queued {
                    cost: c,
                    vertex: nb.vertex,
                });
            }
        }
    }
    (dist, parent)
}
