//! Helpers shared by the integration tests: running the binary, temporary files, and proptest
//! strategies for random graphs.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

use proptest::prelude::*;
use sbp::graph::{Graph, Grid};

/// Runs the `sbp` binary with `args` and waits for it.
pub fn sbp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sbp"))
        .args(args)
        .output()
        .expect("run sbp")
}

/// A path for a test's scratch file in Cargo's per-target temporary directory.
pub fn temp_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name)
}

/// Writes `contents` to a scratch file and returns its path.
pub fn temp_file(name: &str, contents: &str) -> PathBuf {
    let path = temp_path(name);
    std::fs::write(&path, contents).unwrap();
    path
}

/// A random connected graph: a random spanning tree plus extra edges, costs in [0.1, 10].
pub fn connected_graph(max_n: usize) -> impl Strategy<Value = Graph> {
    connected_graph_sized(2, max_n)
}

/// A random connected graph with `min_n..=max_n` vertices (see [`connected_graph`]).
pub fn connected_graph_sized(min_n: usize, max_n: usize) -> impl Strategy<Value = Graph> {
    (min_n..=max_n)
        .prop_flat_map(|n| {
            let tree =
                proptest::collection::vec((any::<prop::sample::Index>(), 0.1f64..10.0), n - 1);
            let extra = proptest::collection::vec((0..n, 0..n, 0.1f64..10.0), 0..2 * n);
            (Just(n), tree, extra)
        })
        .prop_map(|(n, tree, extra)| {
            let mut edges: Vec<(usize, usize, f64)> = tree
                .into_iter()
                .enumerate()
                .map(|(i, (p, c))| (i + 1, p.index(i + 1), c))
                .collect();
            edges.extend(extra.into_iter().filter(|(a, b, _)| a != b));
            Graph::from_edges(n, edges).unwrap()
        })
}

/// A random grid with walls, restricted to its largest open component (at least 2 cells), with
/// costs in [0.5, 4].
pub fn walled_grid() -> impl Strategy<Value = Grid> {
    (1usize..9, 2usize..9)
        .prop_flat_map(|(r, c)| {
            (
                Just(r),
                Just(c),
                proptest::collection::vec(proptest::bool::weighted(0.25), r * c),
                proptest::collection::vec(0.5f64..4.0, 2 * r * c),
            )
        })
        .prop_filter_map("needs two connected open cells", |(r, c, walls, costs)| {
            let first = Grid::new(r, c, |cell| !walls[cell], |_, _| 1.0).ok()?;
            let (comp, count) = first.graph.components();
            let mut size = vec![0usize; count];
            for &k in &comp {
                size[k] += 1;
            }
            let (best, &best_size) = size.iter().enumerate().max_by_key(|&(_, s)| *s)?;
            if best_size < 2 {
                return None;
            }
            let keep: Vec<bool> = (0..r * c)
                .map(|cell| first.vertex(cell).is_some_and(|v| comp[v] == best))
                .collect();
            Grid::new(r, c, |cell| keep[cell], |a, b| costs[(a + b) % costs.len()]).ok()
        })
}

/// A graph with two distinct vertices picked in it.
pub fn graph_with_pair(max_n: usize) -> impl Strategy<Value = (Graph, usize, usize)> {
    prop_oneof![connected_graph(max_n), walled_grid().prop_map(|g| g.graph)]
        .prop_flat_map(|g| {
            let n = g.vertex_count();
            (Just(g), 0..n, 0..n)
        })
        .prop_filter("distinct", |(_, s, t)| s != t)
}
