//! Seeded random graph families for experiments and benchmarks.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{Graph, Grid};

/// A connected random graph on `n` vertices: a uniform random recursive tree (each vertex `i`
/// joins a uniformly chosen earlier vertex) plus `extra` random chords, costs uniform in
/// `[1, 10)`. Deterministic in `seed`. `O((n + extra) log(n + extra))`.
///
/// # Panics
/// Never: the generated edges join distinct vertices with finite positive costs.
pub fn random_connected(n: usize, extra: usize, seed: u64) -> Graph {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut edges = Vec::with_capacity(n + extra);
    for i in 1..n {
        let p = rng.random_range(0..i);
        edges.push((i, p, rng.random_range(1.0..10.0)));
    }
    while edges.len() < n.saturating_sub(1) + extra && n >= 2 {
        let (a, b) = (rng.random_range(0..n), rng.random_range(0..n));
        if a != b {
            edges.push((a, b, rng.random_range(1.0..10.0)));
        }
    }
    Graph::from_edges(n, edges).expect("generated edges are valid")
}

/// An R×C grid with costs uniform in `[1, 10)`. Deterministic in `seed`. `O(R·C)`.
///
/// # Panics
/// Never: the generated costs are finite and positive.
pub fn random_grid(rows: usize, cols: usize, seed: u64) -> Grid {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    Grid::new(rows, cols, |_| true, |_, _| rng.random_range(1.0..10.0)).expect("valid costs")
}

/// A random geometric graph: `n` points uniform in the unit square, an edge between points
/// closer than `radius` with the Euclidean distance as its cost, plus the edges of a
/// nearest-earlier-point chain so that the graph is connected. Deterministic in `seed`.
/// `O(n²)`.
///
/// # Panics
/// Never: the generated edges join distinct vertices with finite positive costs.
pub fn random_geometric(n: usize, radius: f64, seed: u64) -> Graph {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let points: Vec<(f64, f64)> = (0..n)
        .map(|_| (rng.random_range(0.0..1.0), rng.random_range(0.0..1.0)))
        .collect();
    let dist = |a: usize, b: usize| {
        let (dx, dy) = (points[a].0 - points[b].0, points[a].1 - points[b].1);
        (dx * dx + dy * dy).sqrt().max(1e-9)
    };
    let mut edges = Vec::new();
    for a in 0..n {
        let mut nearest: Option<(f64, usize)> = None;
        for b in 0..a {
            let d = dist(a, b);
            if d < radius {
                edges.push((a, b, d));
            } else if nearest.is_none_or(|(nd, _)| d < nd) {
                nearest = Some((d, b));
            }
        }
        // Keep the graph connected: if `a` has no earlier neighbour, link it to the nearest.
        let linked = edges.last().is_some_and(|&(x, _, _)| x == a);
        if a > 0 && !linked {
            if let Some((d, b)) = nearest {
                edges.push((a, b, d));
            }
        }
    }
    Graph::from_edges(n, edges).expect("generated edges are valid")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn families_are_connected_and_deterministic() {
        for g in [
            random_connected(200, 300, 1),
            random_grid(7, 9, 2).graph,
            random_geometric(150, 0.12, 3),
        ] {
            assert_eq!(g.components().1, 1);
        }
        assert_eq!(random_connected(50, 50, 9), random_connected(50, 50, 9));
        assert_ne!(random_connected(50, 50, 9), random_connected(50, 50, 10));
    }
}
