//! Helpers shared by the integration tests: running the binary, temporary files, and proptest
//! strategies for random graphs.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

use proptest::prelude::*;
use sbp::graph::{Graph, Grid};

/// Runs the `sbp` binary with `args` and waits for it.
/// `out` when the command succeeded; fails the test with its exit code and both streams
/// otherwise.
pub fn ok(out: &Output) -> &Output {
    assert!(
        out.status.success(),
        "exit {:?}\nstdout: {}\nstderr: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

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

/// True for the full-count tier: `SBP_FULL_TESTS=1 cargo test --release` (any value but empty
/// or `0`). By default the suite runs smoke-sized counts (see docs/testing.md); every assertion
/// is the same in both tiers, only how many cases, boards or seeds it sees changes.
pub fn full() -> bool {
    std::env::var("SBP_FULL_TESTS").is_ok_and(|v| !v.is_empty() && v != "0")
}

/// `smoke` by default, `full` with `SBP_FULL_TESTS=1`.
pub fn count(smoke: usize, full: usize) -> usize {
    if self::full() { full } else { smoke }
}

/// Proptest case count: `smoke` by default, `full` with `SBP_FULL_TESTS=1`.
pub fn cases(smoke: u32, full: u32) -> u32 {
    if self::full() { full } else { smoke }
}

/// True when the environment says this is CI (`CI` set, and not empty, `0` or `false`): then
/// the tools the tests drive (tmux, script, zsh, fish, asciinema) must be installed.
pub fn in_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| !v.is_empty() && v != "0" && v != "false")
}

/// True when `program` can be run (`command -v` finds it). When it cannot: under CI the test
/// fails (`.ci/run` installs every tool the tests use), elsewhere it says on stderr which test
/// skips what and returns false.
///
/// # Panics
/// Under CI, when `program` is missing.
pub fn tool(program: &str, test: &str) -> bool {
    let found = Command::new("sh")
        .args(["-c", &format!("command -v {program}")])
        .output()
        .is_ok_and(|o| o.status.success());
    if !found {
        assert!(
            !in_ci(),
            "{test}: `{program}` is not installed, and CI must run this test (.ci/run installs it)"
        );
        eprintln!("skipping {test}: `{program}` is not installed (under CI=true this fails)");
    }
    found
}

/// The moves of a solve's JSON output (`[{"tile": "3", "dir": "U"}, ...]`) on `puzzle`.
///
/// # Panics
/// When a move names no tile of the puzzle or no direction.
pub fn json_moves(
    puzzle: &sbp::puzzle::Puzzle,
    moves: &serde_json::Value,
) -> Vec<sbp::puzzle::Move> {
    moves
        .as_array()
        .expect("a list of moves")
        .iter()
        .map(|m| sbp::puzzle::Move {
            tile: puzzle.tile(m["tile"].as_str().unwrap()).unwrap(),
            dir: sbp::puzzle::Dir::from_letter(m["dir"].as_str().unwrap().chars().next().unwrap())
                .unwrap(),
        })
        .collect()
}
