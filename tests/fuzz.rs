//! Fuzz harness on stable Rust: arbitrary bytes, mutated sample files and extreme numbers fed
//! to every parser and to the library entry point of every command, asserting
//!
//! - no panic (proptest turns one into a failure, with the input shrunk);
//! - every parse error located (line and column at least 1, within the text);
//! - every number printed finite and possible: fields pass their own Kirchhoff check, the
//!   equivalent cost lies in (0, shortest path], potentials in [0, 1], Cholesky and
//!   Gauss–Seidel agree where both converge; A* costs equal Dijkstra's, M* paths are real paths
//!   costing at least Dijkstra's; puzzle solutions replay;
//! - no case runs past its time limit (a hang).
//!
//! `cargo test --release` runs a quick size (smoke: 64 + 64 + 32 cases; `SBP_FULL_TESTS=1`: 256
//! + 256 + 128). The long size is an ignored test:
//!
//! ```text
//! SBP_FUZZ_CASES=1000000 cargo test --release --test tests fuzz::long_fuzz -- --ignored --nocapture
//! ```
//!
//! which splits that many cases over all targets and prints the count per target.

use crate::common;

use std::fmt::Write as _;
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use sbp::agents::{Planner, SolveOptions, Status, solve};
use sbp::field::{GaussSeidel, PairSolver, gauss_seidel_pair};
use sbp::graph::{LabeledGraph, read_dimacs, read_edge_list};
use sbp::plan::{Bound, Realization, astar, mstar, shortest_path};
use sbp::text::ParseError;

/// What the cases reached, for the report: graphs parsed, fields solved and verified, fields
/// refused with an error, A* runs checked against Dijkstra, puzzles solved and replayed.
static GRAPHS: AtomicUsize = AtomicUsize::new(0);
static FIELDS: AtomicUsize = AtomicUsize::new(0);
static REFUSED: AtomicUsize = AtomicUsize::new(0);
static ASTARS: AtomicUsize = AtomicUsize::new(0);
static SOLVED: AtomicUsize = AtomicUsize::new(0);

/// The longest a single case may take before it counts as a hang: generous, so that only a
/// hang (not a loaded machine) trips it.
const HANG: Duration = Duration::from_secs(60);

const SAMPLES: &[(&str, &str)] = &[
    (
        "masoud-fig5.txt",
        include_str!("../puzzles/graphs/masoud-fig5.txt"),
    ),
    (
        "prop6.txt",
        include_str!("../puzzles/graphs/prop6-counterexample.txt"),
    ),
    (
        "pingpong.txt",
        include_str!("../puzzles/graphs/routing-pingpong.txt"),
    ),
    ("8-1blank.txt", include_str!("../puzzles/8-1blank.txt")),
    ("15-2blank.txt", include_str!("../puzzles/15-2blank.txt")),
    ("walls-ring.txt", include_str!("../puzzles/walls-ring.txt")),
    ("walls-5x5.txt", include_str!("../puzzles/walls-5x5.txt")),
    ("letters.txt", include_str!("../puzzles/letters.txt")),
    ("corridor.txt", include_str!("../puzzles/corridor.txt")),
    (
        "15-unsolvable.txt",
        include_str!("../puzzles/15-unsolvable.txt"),
    ),
    (
        "g.gr",
        "c a small DIMACS graph\np sp 5 8\na 1 2 3\na 2 1 3\na 2 3 1.5\na 3 4 2\na 4 5 1\na 1 5 9\na 3 5 4\na 5 3 4\n",
    ),
    (
        "korf.txt",
        "; two instances\n1 57 276361933\n14 13 15 7 11 12 9 5 6 0 2 1 4 8 10 3\n2 3 5\n1 2 3 0\n",
    ),
    (
        "tiny.map",
        "type octile\nheight 4\nwidth 5\nmap\n.....\n.@@..\n.....\nT....\n",
    ),
    (
        "tiny.scen",
        "version 1\n0\ttiny.map\t5\t4\t0\t0\t4\t2\t6.0\n0\ttiny.map\t5\t4\t1\t2\t3\t0\t4.0\n",
    ),
];

/// Tokens spliced into mutated files: extreme and malformed numbers, and format keywords.
const TOKENS: &[&str] = &[
    "0",
    "-1",
    "1",
    "2",
    "3",
    "1e308",
    "1.7976931348623157e308",
    "5e-324",
    "1e-320",
    "1e-17",
    "1e-16",
    "1e14",
    "1e280",
    "1e-280",
    "NaN",
    "inf",
    "-0",
    "4294967296",
    "65535",
    "65536",
    "18446744073709551616",
    "4000000000",
    "p sp",
    "a",
    "c",
    ".",
    "#",
    ";",
    "@",
    "T",
    "\n",
    " ",
    "\t",
    "\r\n",
    "é",
    "\u{0}",
    "x",
    "p sp 3 2",
    "a 1 2 1e-16",
    "goal",
    "map",
    "height 2",
];

fn splice(text: &str, edits: &[(usize, usize, usize)]) -> String {
    let mut bytes = text.as_bytes().to_vec();
    for &(kind, at, arg) in edits {
        let at = if bytes.is_empty() {
            0
        } else {
            at % (bytes.len() + 1)
        };
        match kind % 5 {
            0 => {
                let t = TOKENS[arg % TOKENS.len()].as_bytes();
                bytes.splice(at..at, t.iter().copied());
            }
            1 => {
                let end = (at + 1 + arg % 8).min(bytes.len());
                bytes.drain(at.min(end)..end);
            }
            2 if !bytes.is_empty() => {
                let i = at.min(bytes.len() - 1);
                bytes[i] ^= 1 << (arg % 8);
            }
            3 => {
                let end = (at + 1 + arg % 24).min(bytes.len());
                let piece: Vec<u8> = bytes[at.min(end)..end].to_vec();
                bytes.splice(end..end, piece);
            }
            _ => {
                // Replace a whitespace-separated token with an extreme one.
                let t = TOKENS[arg % TOKENS.len()].as_bytes();
                let start = at.min(bytes.len());
                let end = bytes[start..]
                    .iter()
                    .position(u8::is_ascii_whitespace)
                    .map_or(bytes.len(), |k| start + k);
                bytes.splice(start..end, t.iter().copied());
            }
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

fn located(e: &ParseError, text: &str) -> Result<(), TestCaseError> {
    let lines = text.lines().count().max(1);
    prop_assert!(e.line >= 1 && e.column >= 1, "unlocated error: {e}");
    prop_assert!(
        e.line <= lines + 1,
        "line {} beyond the {lines} lines: {e}",
        e.line
    );
    Ok(())
}

/// Every parser on `text`: no panic, errors located; what parses goes on to the commands.
fn all_parsers(text: &str) -> Result<(), TestCaseError> {
    for (name, parsed) in [
        ("g.txt", read_edge_list(text, "g.txt")),
        ("g.gr", read_dimacs(text, "g.gr")),
    ] {
        match parsed {
            Ok(g) => graph_commands(&g)?,
            Err(e) => {
                located(&e, text).map_err(|err| TestCaseError::fail(format!("{name}: {err}")))?;
            }
        }
    }
    match sbp::puzzle::parse::parse(text, "p.txt") {
        Ok(p) => puzzle_commands(&p)?,
        Err(e) => located(&e, text)?,
    }
    if let Err(e) = sbp::experiment::korf::read_korf(text, "k.txt") {
        located(&e, text)?;
    }
    match sbp::puzzle::movingai::read_map(text, "m.map") {
        Ok(map) => {
            if let Ok(scen) = sbp::puzzle::movingai::read_scen(SAMPLES[13].1, "tiny.scen") {
                let _ = scen.agents(&map, 2);
            }
        }
        Err(e) => located(&e, text)?,
    }
    match sbp::puzzle::movingai::read_scen(text, "s.scen") {
        Ok(scen) => {
            let map = sbp::puzzle::movingai::read_map(SAMPLES[12].1, "tiny.map").unwrap();
            if let Ok(agents) = scen.agents(&map, scen.agents.len().min(3)) {
                let _ = agents.puzzle(&map);
            }
        }
        Err(e) => located(&e, text)?,
    }
    if let Err(e) = sbp::mapf::plan::read_plan_file(text, "plan.txt") {
        located(&e, text)?;
    }
    for line in text.lines() {
        let _ = serde_json::from_str::<sbp::experiment::Record>(line);
    }
    Ok(())
}

/// The graph commands' entry points on a parsed graph, for two source/target pairs.
fn graph_commands(g: &LabeledGraph) -> Result<(), TestCaseError> {
    let n = g.graph.vertex_count();
    if !(2..=400).contains(&n) {
        return Ok(());
    }
    graph_pair(g, 0, n - 1)?;
    if n > 2 {
        graph_pair(g, 1, n / 2)?;
    }
    Ok(())
}

/// Every graph command from `s` to `t`, every result cross-checked.
#[expect(
    clippy::too_many_lines,
    reason = "every graph command on one pair, each checked against the reference in turn"
)]
fn graph_pair(g: &LabeledGraph, s: usize, t: usize) -> Result<(), TestCaseError> {
    let graph = &g.graph;
    let n = graph.vertex_count();
    if s == t {
        return Ok(());
    }
    let Some(best) = shortest_path(graph, s, t) else {
        return Ok(());
    };
    GRAPHS.fetch_add(1, Relaxed);
    prop_assert!(
        best.cost.is_finite() && best.cost > 0.0,
        "shortest {}",
        best.cost
    );
    prop_assert_eq!(graph.path_cost(&best.path), Some(best.cost));
    let chol = PairSolver::new(graph).and_then(|solver| {
        let f = solver.flow_field(s, t);
        if let Ok(ceq) = solver.equivalent_cost(s, t) {
            if let Ok(f) = &f {
                let rel = (ceq - f.pair.equivalent_cost).abs() / ceq;
                assert!(rel < 1e-8, "two equivalent costs differ by {rel:e}");
            }
        }
        f
    });
    match &chol {
        Ok(_) => FIELDS.fetch_add(1, Relaxed),
        Err(_) => REFUSED.fetch_add(1, Relaxed),
    };
    if let Ok(f) = &chol {
        if let Err(e) = f.check(graph) {
            return Err(TestCaseError::fail(format!("Cholesky field: {e}")));
        }
        let ceq = f.pair.equivalent_cost;
        prop_assert!(
            ceq <= best.cost * (1.0 + 1e-9),
            "Ceq {ceq} > shortest {}",
            best.cost
        );
    }
    let ratio = graph
        .edges()
        .iter()
        .map(|e| e.cost)
        .fold(f64::NAN, f64::max)
        / graph
            .edges()
            .iter()
            .map(|e| e.cost)
            .fold(f64::NAN, f64::min);
    if n <= 12 && ratio <= 1e2 {
        let options = GaussSeidel {
            max_sweeps: 4_000,
            ..GaussSeidel::default()
        };
        if let Ok(gs) = gauss_seidel_pair(graph, s, t, options) {
            if let Err(e) = gs.check(graph) {
                return Err(TestCaseError::fail(format!("Gauss–Seidel field: {e}")));
            }
            if let Ok(f) = &chol {
                for v in 0..n {
                    let d = (gs.pair.field.potentials[v] - f.pair.field.potentials[v]).abs();
                    prop_assert!(d < 1e-6, "solvers disagree at {v} by {d:e}");
                }
            }
        }
    }
    let bounds: &[Bound] = if n <= 12 {
        &[Bound::Ceq, Bound::Zero, Bound::CeqPruned]
    } else {
        &[Bound::Ceq, Bound::Zero]
    };
    for &bound in bounds {
        if let Ok(r) = astar(graph, s, t, bound) {
            ASTARS.fetch_add(1, Relaxed);
            prop_assert_eq!(graph.path_cost(&r.route.path), Some(r.route.cost));
            let tol = 1e-9 * best.cost;
            prop_assert!(
                (r.route.cost - best.cost).abs() <= tol,
                "A* {bound:?} cost {} vs Dijkstra {}",
                r.route.cost,
                best.cost
            );
        }
    }
    if let Ok(trial) = sbp::plan::routing::centralized(graph, s, t) {
        prop_assert_eq!(trial.path.first(), Some(&s));
        prop_assert!(
            graph.path_cost(&trial.path).is_some(),
            "a route that is not a path"
        );
    }
    for realization in [Realization::Dag, Realization::Relax] {
        if let Ok(r) = mstar(graph, s, t, realization) {
            prop_assert_eq!(r.path.first(), Some(&s));
            prop_assert_eq!(r.path.last(), Some(&t));
            let cost = graph.path_cost(&r.path);
            prop_assert!(cost.is_some(), "M* path is not a path");
            prop_assert!(r.cost >= best.cost * (1.0 - 1e-9));
        }
    }
    Ok(())
}

/// The puzzle commands' entry points on a parsed puzzle: solve (bounded), replay.
fn puzzle_commands(p: &sbp::puzzle::Puzzle) -> Result<(), TestCaseError> {
    if p.rows() * p.cols() > 16 {
        return Ok(());
    }
    // Both planners, alternately (by the board's first tile), to keep cases cheap.
    let planner = if p.start.cells().len() % 2 == 0 {
        Planner::Hybrid
    } else {
        Planner::Field
    };
    {
        let options = SolveOptions {
            planner,
            max_moves: Some(if planner == Planner::Field { 100 } else { 500 }),
            time_limit: Some(Duration::from_secs(2)),
            ..SolveOptions::default()
        };
        let sol = solve(p, &options);
        if sol.status == Status::Solved {
            SOLVED.fetch_add(1, Relaxed);
            prop_assert!(
                p.verify(&sol.moves).is_ok(),
                "a solution that does not replay"
            );
        }
        prop_assert!(sol.stats.time_ms.is_finite());
    }
    Ok(())
}

/// A random graph written as an edge list with costs from every decade and the extremes.
fn extreme_graph() -> impl Strategy<Value = String> {
    let cost = prop_oneof![
        4 => (-20.0f64..20.0).prop_map(|e| 10f64.powf(e)),
        3 => 0.1f64..10.0,
        2 => (-280.0f64..280.0).prop_map(|e| 10f64.powf(e)),
        1 => Just(1e-16),
        1 => Just(1e-280),
        1 => Just(1e280),
        1 => (-330.0f64..310.0).prop_map(|e| 10f64.powf(e)),
        1 => Just(5e-324),
        1 => Just(f64::MAX),
    ];
    (2usize..9).prop_flat_map(move |n| {
        prop::collection::vec((0..n, 0..n, cost.clone()), 1..(3 * n)).prop_map(move |edges| {
            let mut text = String::new();
            // A spanning path keeps most graphs connected from vertex 0 to the last.
            for v in 1..n {
                writeln!(text, "v{} v{} 1", v - 1, v).unwrap();
            }
            for (u, d, c) in edges {
                // No self-loops (the reader refuses those; the bytes target covers that).
                let v = (u + 1 + d % (n - 1)) % n;
                writeln!(text, "v{u} v{v} {c:e}").unwrap();
            }
            text
        })
    })
}

fn mutated() -> impl Strategy<Value = String> {
    (
        0..SAMPLES.len(),
        prop::collection::vec((0usize..5, any::<usize>(), any::<usize>()), 0..6),
    )
        .prop_map(|(k, edits)| splice(SAMPLES[k].1, &edits))
}

fn bytes() -> impl Strategy<Value = String> {
    prop::collection::vec(any::<u8>(), 0..200)
        .prop_map(|b| String::from_utf8_lossy(&b).into_owned())
}

/// Runs `check` under the hang limit.
fn timed(text: &str) -> Result<(), TestCaseError> {
    let started = Instant::now();
    all_parsers(text)?;
    prop_assert!(
        started.elapsed() < HANG,
        "a case ran {:?}",
        started.elapsed()
    );
    Ok(())
}

fn run_target<S: Strategy<Value = String>>(name: &str, strategy: S, cases: u32) {
    let mut runner = TestRunner::new(Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    });
    let started = Instant::now();
    if let Err(e) = runner.run(&strategy, |text| timed(&text)) {
        panic!("fuzz target {name}: {e}");
    }
    eprintln!(
        "fuzz target {name}: {cases} cases passed in {:.1} s (so far: {} graphs, {} fields verified, {} refused, {} A* runs, {} puzzles solved and replayed)",
        started.elapsed().as_secs_f64(),
        GRAPHS.load(Relaxed),
        FIELDS.load(Relaxed),
        REFUSED.load(Relaxed),
        ASTARS.load(Relaxed),
        SOLVED.load(Relaxed),
    );
}

#[test]
fn arbitrary_bytes_to_every_parser() {
    run_target("bytes", bytes(), common::cases(64, 256));
}

#[test]
fn mutated_samples_to_every_parser_and_command() {
    run_target("mutated", mutated(), common::cases(64, 256));
}

#[test]
fn extreme_costs_to_every_graph_command() {
    run_target("extreme", extreme_graph(), common::cases(32, 128));
}

/// The long run: `SBP_FUZZ_CASES` cases (default 10^6) split over the three targets.
#[test]
#[ignore = "long: SBP_FUZZ_CASES=1000000 cargo test --release --test tests fuzz::long_fuzz -- --ignored --nocapture"]
fn long_fuzz() {
    let total: u32 = std::env::var("SBP_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    let started = Instant::now();
    run_target("bytes", bytes(), total * 4 / 10);
    run_target("mutated", mutated(), total * 4 / 10);
    run_target("extreme", extreme_graph(), total - 2 * (total * 4 / 10));
    eprintln!(
        "long fuzz: {total} cases, 0 failures, {:.0} s",
        started.elapsed().as_secs_f64()
    );
}
