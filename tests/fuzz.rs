//! Fuzz harness on stable Rust: arbitrary bytes, mutated sample files and extreme numbers fed
//! to every parser and to the library entry point of every command, asserting
//!
//! - no panic (proptest turns one into a failure, with the input shrunk);
//! - every parse error located (line and column at least 1, within the text);
//! - every number printed finite and possible: fields pass their own Kirchhoff check, the
//!   equivalent cost lies in (0, shortest path], potentials in [0, 1], Cholesky and
//!   Gauss–Seidel agree where both converge; A* costs equal Dijkstra's, M* paths are real paths
//!   costing at least Dijkstra's; puzzle solutions replay;
//! - no case runs past its time limit (a hang);
//! - MAPF plan files for `mapf --check` (mutated headers and steps) get the verdict an
//!   independent checker in this file gives (header against steps and instance, legal steps,
//!   goals reached, the same costs);
//! - maps and scenarios mutated together (headers, sizes, coordinates) are refused located or
//!   make instances whose puzzles solve and replay;
//! - the binary, given every numeric flag of every command at its extremes (0, negative, NaN,
//!   inf, 1e300, huge integers), exits 0–3 within the hang limit, never panics;
//! - every output format of `sbp solve` stays within a fixed multiple of the text output's
//!   peak memory.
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

use crate::mapf_check;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use sbp::field::{GaussSeidel, PairSolver, gauss_seidel_pair};
use sbp::graph::{LabeledGraph, read_dimacs, read_edge_list};
use sbp::plan::{AStarBound, Realization, astar, mstar, shortest_path};
use sbp::solution::{Planner, Status};
use sbp::solve::{SolveOptions, solve};
use sbp::text::ParseError;

/// What the cases reached, for the report: graphs parsed, fields solved and verified, fields
/// refused with an error, A* runs checked against Dijkstra, puzzles solved and replayed.
static GRAPHS: AtomicUsize = AtomicUsize::new(0);
static FIELDS: AtomicUsize = AtomicUsize::new(0);
static REFUSED: AtomicUsize = AtomicUsize::new(0);
static ASTARS: AtomicUsize = AtomicUsize::new(0);
static SOLVED: AtomicUsize = AtomicUsize::new(0);
/// Plan files judged (valid and invalid) against the independent checker.
static PLANS: AtomicUsize = AtomicUsize::new(0);
/// Of those, valid.
static VALID_PLANS: AtomicUsize = AtomicUsize::new(0);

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
    let bounds: &[AStarBound] = if n <= 12 {
        &[AStarBound::Ceq, AStarBound::Zero, AStarBound::CeqPruned]
    } else {
        &[AStarBound::Ceq, AStarBound::Zero]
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
        let options = SolveOptions::default()
            .planner(planner)
            .max_moves(Some(if planner == Planner::Field { 100 } else { 500 }))
            .time_limit(Some(Duration::from_secs(2)));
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

/// Runs `check` on `text` under the hang limit.
fn timed_with(
    text: &str,
    check: fn(&str) -> Result<(), TestCaseError>,
) -> Result<(), TestCaseError> {
    let started = Instant::now();
    check(text)?;
    prop_assert!(
        started.elapsed() < HANG,
        "a case ran {:?}",
        started.elapsed()
    );
    Ok(())
}

fn run_target<S: Strategy<Value = String>>(name: &str, strategy: S, cases: u32) {
    run_target_with(name, strategy, cases, all_parsers);
}

fn run_target_with<S: Strategy<Value = String>>(
    name: &str,
    strategy: S,
    cases: u32,
    check: fn(&str) -> Result<(), TestCaseError>,
) {
    let mut runner = TestRunner::new(Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    });
    let started = Instant::now();
    if let Err(e) = runner.run(&strategy, |text| timed_with(&text, check)) {
        panic!("fuzz target {name}: {e}");
    }
    eprintln!(
        "fuzz target {name}: {cases} cases passed in {:.1} s (so far: {} graphs, {} fields verified, {} refused, {} A* runs, {} puzzles solved and replayed, {} plans judged, {} of them valid)",
        started.elapsed().as_secs_f64(),
        GRAPHS.load(Relaxed),
        FIELDS.load(Relaxed),
        REFUSED.load(Relaxed),
        ASTARS.load(Relaxed),
        SOLVED.load(Relaxed),
        PLANS.load(Relaxed),
        VALID_PLANS.load(Relaxed),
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

#[test]
fn mutated_plans_to_mapf_check_against_the_independent_checker() {
    run_target_with("plans", plans(), 512, judge_plan);
}

#[test]
fn mutated_maps_and_scenarios_together() {
    run_target_with("maps", maps_and_scenarios(), 256, map_and_scenario);
}

/// The long run: `SBP_FUZZ_CASES` cases (default 10^6) split over the five targets, then every
/// numeric flag at every extreme value.
#[test]
#[ignore = "long: SBP_FUZZ_CASES=1000000 cargo test --release --test tests fuzz::long_fuzz -- --ignored --nocapture"]
fn long_fuzz() {
    let total: u32 = std::env::var("SBP_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    let started = Instant::now();
    let part = |percent: u32| total / 100 * percent;
    run_target("bytes", bytes(), part(30));
    run_target("mutated", mutated(), part(25));
    run_target("extreme", extreme_graph(), part(15));
    run_target_with("plans", plans(), part(20), judge_plan);
    let rest = total - part(30) - part(25) - part(15) - part(20);
    run_target_with("maps", maps_and_scenarios(), rest, map_and_scenario);
    let flags = numeric_flag_cases(EXTREMES);
    eprintln!(
        "long fuzz: {total} library cases, then {flags} command lines with extreme numeric flags, 0 failures, {:.0} s",
        started.elapsed().as_secs_f64()
    );
}

// --- MAPF plan files for `mapf --check` -----------------------------------------------------

/// The tiny map and scenario of [`SAMPLES`] and a valid plan for its two agents, as `sbp mapf
/// --out` writes it.
fn plan_instance() -> &'static (sbp::puzzle::Board, sbp::puzzle::movingai::Agents, String) {
    static CELL: std::sync::OnceLock<(sbp::puzzle::Board, sbp::puzzle::movingai::Agents, String)> =
        std::sync::OnceLock::new();
    CELL.get_or_init(|| {
        let map = sbp::puzzle::movingai::read_map(SAMPLES[12].1, "tiny.map").unwrap();
        let scen = sbp::puzzle::movingai::read_scen(SAMPLES[13].1, "tiny.scen").unwrap();
        let agents = scen.agents(&map, 2).unwrap();
        let report = sbp::mapf::solve(&map, &agents, &sbp::mapf::MapfOptions::default()).unwrap();
        let plan = report.best.expect("the tiny instance is solved").plan;
        let text = sbp::mapf::plan::write_plan_file(
            &sbp::mapf::plan::PlanHeader::default(),
            map.cols(),
            &agents.starts,
            &agents.goals,
            &plan,
        );
        (map, agents, text)
    })
}

/// Plan files: the valid plan under the generic byte edits, and under edits that know the
/// format (another `agents=` value, a tuple dropped, moved or changed, a step repeated or
/// dropped, another `starts=`/`goals=` tuple).
fn plans() -> impl Strategy<Value = String> {
    let edit = (0usize..8, any::<usize>(), any::<usize>());
    (
        prop::collection::vec(edit, 0..4),
        prop::collection::vec((0usize..5, any::<usize>(), any::<usize>()), 0..3),
    )
        .prop_map(|(format_edits, byte_edits)| {
            let (_, _, base) = plan_instance();
            let mut lines: Vec<String> = base.lines().map(String::from).collect();
            for (kind, a, b) in format_edits {
                plan_edit(&mut lines, kind, a, b);
            }
            let text = lines.join("\n") + "\n";
            splice(&text, &byte_edits)
        })
}

/// One format-aware edit of a plan file's lines.
#[expect(clippy::too_many_lines, reason = "one arm per kind of edit")]
fn plan_edit(lines: &mut Vec<String>, kind: usize, a: usize, b: usize) {
    const VALUES: &[&str] = &[
        "0",
        "1",
        "2",
        "3",
        "40",
        "abc",
        "-1",
        "",
        " 2",
        "2 ",
        "+2",
        "18446744073709551616",
    ];
    let steps: Vec<usize> = (0..lines.len())
        .filter(|&i| {
            lines[i]
                .split_once(':')
                .is_some_and(|(t, _)| t.parse::<usize>().is_ok())
        })
        .collect();
    let tuples = |l: &str| -> Option<(String, Vec<String>)> {
        let k = l.find(['=', ':'])?;
        let list: Vec<String> = l[k + 1..]
            .split("),")
            .filter(|t| !t.trim().is_empty())
            .map(|t| t.trim_end_matches(',').trim_end_matches(')').to_string() + ")")
            .collect();
        Some((l[..=k].to_string(), list))
    };
    let join = |head: String, list: &[String]| -> String {
        list.iter().fold(head, |mut s, t| {
            let _ = write!(s, "{t},");
            s
        })
    };
    let with_tuples: Vec<usize> = (0..lines.len())
        .filter(|&i| {
            lines[i].starts_with("starts=") || lines[i].starts_with("goals=") || steps.contains(&i)
        })
        .collect();
    match kind {
        0 => {
            if let Some(l) = lines.iter_mut().find(|l| l.starts_with("agents=")) {
                *l = format!("agents={}", VALUES[a % VALUES.len()]);
            }
        }
        1..=3 if !with_tuples.is_empty() => {
            let i = with_tuples[a % with_tuples.len()];
            if let Some((head, mut list)) = tuples(&lines[i]) {
                if list.is_empty() {
                    return;
                }
                let k = b % list.len();
                match kind {
                    1 => {
                        list.remove(k);
                    }
                    2 => {
                        let (x, y) = ((b / 7) % 6, (b / 61) % 5);
                        list[k] = format!("({x},{y})");
                    }
                    _ => {
                        let t = list[k].clone();
                        list.insert((b / 3) % (list.len() + 1), t);
                    }
                }
                lines[i] = join(head, &list);
            }
        }
        4 if !steps.is_empty() => {
            // Repeat a step (renumbering the rest keeps the file readable).
            let i = steps[a % steps.len()];
            let copy = lines[i].clone();
            lines.insert(i + 1, copy);
            renumber(lines);
        }
        5 if steps.len() > 1 => {
            lines.remove(steps[a % steps.len()]);
            renumber(lines);
        }
        6 if steps.len() > 1 => {
            let (i, j) = (steps[a % steps.len()], steps[b % steps.len()]);
            let (ti, tj) = (tuples(&lines[i]), tuples(&lines[j]));
            if let (Some((hi, li)), Some((hj, lj))) = (ti, tj) {
                lines[i] = join(hi, &lj);
                lines[j] = join(hj, &li);
            }
        }
        7 => {
            // Drop a header line.
            let header: Vec<usize> = (0..lines.len())
                .filter(|&i| lines[i].contains('=') && !lines[i].starts_with("solution"))
                .collect();
            if !header.is_empty() {
                lines.remove(header[a % header.len()]);
            }
        }
        _ => {}
    }
}

/// Step numbers counted from 0 again after steps were added or removed.
fn renumber(lines: &mut [String]) {
    let mut t = 0;
    for l in lines.iter_mut() {
        if let Some((num, rest)) = l.split_once(':')
            && num.parse::<usize>().is_ok()
        {
            *l = format!("{t}:{rest}");
            t += 1;
        }
    }
}

/// The plan file as the independent checker reads it: `agents=` (text), `starts=`, `goals=`
/// and the steps as `(x, y)` lists, split by hand.
struct Independent {
    agents: Option<String>,
    starts: Option<Vec<(usize, usize)>>,
    goals: Option<Vec<(usize, usize)>>,
    steps: Vec<Vec<(usize, usize)>>,
}

fn split_tuples(list: &str) -> Option<Vec<(usize, usize)>> {
    let compact: String = list.chars().filter(|c| !c.is_whitespace()).collect();
    let mut out = Vec::new();
    for t in compact.split("),").map(|t| t.trim_end_matches(',')) {
        if t.is_empty() {
            continue;
        }
        let inner = t.strip_prefix('(')?.trim_end_matches(')');
        let (x, y) = inner.split_once(',')?;
        out.push((x.parse().ok()?, y.parse().ok()?));
    }
    Some(out)
}

fn read_independently(text: &str) -> Option<Independent> {
    let mut ind = Independent {
        agents: None,
        starts: None,
        goals: None,
        steps: Vec::new(),
    };
    let mut solution = false;
    for line in text.lines() {
        let line = line.trim_end_matches('\r');
        if line.trim().is_empty() {
            continue;
        }
        if solution {
            let (_, rest) = line.split_once(':')?;
            ind.steps.push(split_tuples(rest)?);
            continue;
        }
        let (k, v) = line.split_once('=')?;
        match k.trim() {
            "solution" => solution = true,
            "agents" => ind.agents = Some(v.trim().to_string()),
            "starts" => ind.starts = Some(split_tuples(v)?),
            "goals" => ind.goals = Some(split_tuples(v)?),
            _ => {}
        }
    }
    Some(ind)
}

/// The independent verdict on a plan file for the tiny instance (`n` of its agents as the CLI
/// takes them): `Ok((soc, makespan))` or why not.
fn judge_independently(
    ind: &Independent,
    map: &sbp::puzzle::Board,
    agents: &sbp::puzzle::movingai::Agents,
) -> Result<(usize, usize), String> {
    let n = agents.starts.len();
    let cols = map.cols();
    let xy = |c: usize| (c % cols, c / cols);
    if let Some(a) = &ind.agents
        && a.parse::<usize>().ok() != Some(n)
    {
        return Err(format!("agents={a}, not {n}"));
    }
    for (what, list, cells) in [
        ("starts", &ind.starts, &agents.starts),
        ("goals", &ind.goals, &agents.goals),
    ] {
        if let Some(list) = list {
            let want: Vec<(usize, usize)> = cells.iter().map(|&c| xy(c)).collect();
            if list != &want {
                return Err(format!("{what} differ"));
            }
        }
    }
    if ind.steps.is_empty() {
        return Err("no steps".into());
    }
    let mut steps: Vec<Vec<usize>> = Vec::new();
    for (t, s) in ind.steps.iter().enumerate() {
        if s.len() != n {
            return Err(format!("step {t} has {} agents", s.len()));
        }
        if s.iter().any(|&(x, y)| x >= cols || y >= map.rows()) {
            return Err(format!("step {t} off the map"));
        }
        steps.push(s.iter().map(|&(x, y)| y * cols + x).collect());
    }
    if steps[0] != agents.starts {
        return Err("not at the starts".into());
    }
    for t in 0..steps.len() {
        if let Some(&c) = steps[t]
            .iter()
            .find(|&&c| map.cell(c) == sbp::puzzle::Cell::Wall)
        {
            return Err(format!("step {t}: a wall at {c}"));
        }
        for i in 0..n {
            for j in 0..i {
                if steps[t][i] == steps[t][j] {
                    return Err(format!("step {t}: collision"));
                }
            }
        }
        if t > 0 {
            mapf_check::legal_step(map, &steps[t - 1], &steps[t], true)
                .map_err(|e| format!("step {t}: {e}"))?;
        }
    }
    if steps.last() != Some(&agents.goals) {
        return Err("not at the goals".into());
    }
    // Costs: each agent's first step from which it stays on its goal.
    let cost = |i: usize| {
        let mut t = steps.len() - 1;
        while t > 0 && steps[t - 1][i] == agents.goals[i] {
            t -= 1;
        }
        t
    };
    let costs: Vec<usize> = (0..n).map(cost).collect();
    Ok((costs.iter().sum(), costs.iter().copied().max().unwrap_or(0)))
}

/// `mapf --check` on a plan file (as `sbp mapf` does it: read, header against steps and
/// instance, validate) against the independent checker.
fn judge_plan(text: &str) -> Result<(), TestCaseError> {
    use sbp::mapf::plan::read_plan_file;
    let (map, all, _) = plan_instance();
    let file = match read_plan_file(text, "plan.txt") {
        Ok(f) => f,
        Err(e) => return located(&e, text),
    };
    // The instance the CLI loads: as many agents as the plan is for (the scenario has 2).
    let Some(n) = file.agents() else {
        return Ok(());
    };
    if n == 0 || n > 2 {
        return Ok(()); // refused by the scenario (`TooFewAgents`, `NoAgents`) before any check
    }
    let agents = sbp::puzzle::movingai::Agents {
        starts: all.starts[..n].to_vec(),
        goals: all.goals[..n].to_vec(),
    };
    let verdict = file
        .check_instance("plan.txt", map.cols(), &agents.starts, &agents.goals)
        .map_err(|e| e.to_string())
        .and_then(|()| file.plan(map.cols(), map.rows()).map_err(|e| e.to_string()))
        .and_then(|plan| {
            sbp::mapf::validate(
                map,
                &agents.starts,
                &agents.goals,
                &plan,
                sbp::mapf::Rules::default(),
            )
            .map_err(|e| e.to_string())
        });
    let Some(ind) = read_independently(text) else {
        return Err(TestCaseError::fail(format!(
            "sbp read a plan the independent reader cannot:\n{text}"
        )));
    };
    let independent = judge_independently(&ind, map, &agents);
    PLANS.fetch_add(1, Relaxed);
    match (&verdict, &independent) {
        (Ok(c), Ok((soc, makespan))) => {
            VALID_PLANS.fetch_add(1, Relaxed);
            prop_assert_eq!(
                (c.soc, c.makespan),
                (*soc, *makespan),
                "costs differ:\n{}",
                text
            );
        }
        (Err(_), Err(_)) => {}
        (a, b) => {
            return Err(TestCaseError::fail(format!(
                "sbp says {a:?}, the independent checker {b:?}:\n{text}"
            )));
        }
    }
    Ok(())
}

// --- maps and scenarios mutated together -------------------------------------------------------

fn maps_and_scenarios() -> impl Strategy<Value = String> {
    let edits = || prop::collection::vec((0usize..5, any::<usize>(), any::<usize>()), 0..4);
    (edits(), edits()).prop_map(|(m, s)| {
        // The two files in one string, split again by the checker.
        format!(
            "{}\u{1}{}",
            splice(SAMPLES[12].1, &m),
            splice(SAMPLES[13].1, &s)
        )
    })
}

/// A mutated map with a mutated scenario: located refusals, or instances whose puzzles solve
/// and replay and whose MAPF plans pass the independent checker.
fn map_and_scenario(text: &str) -> Result<(), TestCaseError> {
    use sbp::puzzle::movingai::{read_map, read_scen};
    let (map_text, scen_text) = text.split_once('\u{1}').unwrap_or((text, ""));
    let map = match read_map(map_text, "m.map") {
        Ok(m) => m,
        Err(e) => return located(&e, map_text),
    };
    let scen = match read_scen(scen_text, "s.scen") {
        Ok(s) => s,
        Err(e) => return located(&e, scen_text),
    };
    let Ok(agents) = scen.agents(&map, scen.agents.len().clamp(1, 3)) else {
        return Ok(());
    };
    if map.rows() * map.cols() <= 64 {
        let options = sbp::mapf::MapfOptions {
            time_limit: Some(Duration::from_secs(2)),
            ..sbp::mapf::MapfOptions::default()
        };
        if let Ok(report) = sbp::mapf::solve(&map, &agents, &options)
            && let Some(best) = &report.best
        {
            // The independent checker (it panics on a bad plan, which fails the case).
            let checked = std::panic::catch_unwind(|| {
                mapf_check::check_plan(&map, &agents, &best.plan, true);
            });
            prop_assert!(
                checked.is_ok(),
                "a MAPF plan the independent checker rejects"
            );
        }
    }
    if let Ok(p) = agents.puzzle(&map) {
        puzzle_commands(&p)?;
    }
    Ok(())
}

// --- numeric flags of every command at their extremes ---------------------------------------

/// Every extreme value a numeric flag gets in the long run.
const EXTREMES: &[&str] = &[
    "0",
    "-1",
    "NaN",
    "inf",
    "-inf",
    "1e300",
    "1e-300",
    "0.5",
    "4294967296",
    "18446744073709551615",
    "18446744073709551616",
    "99999999999999999999999",
    "",
];

/// The default (smoke) run's values.
const SMOKE: &[&str] = &["0", "NaN", "1e300", "18446744073709551615"];

/// Each command (with what it needs to run) and its numeric flags.
#[expect(clippy::too_many_lines, reason = "one entry per command")]
fn numeric_flags() -> Vec<(Vec<&'static str>, Vec<&'static str>)> {
    let scen = "data/maps/scen/empty-32-32-random-1.scen";
    let map = "data/maps/empty-32-32.map";
    let graph = "puzzles/graphs/masoud-fig5.txt";
    vec![
        (
            vec!["solve", "puzzles/8-1blank.txt"],
            vec![
                "--seed",
                "--max-moves",
                "--crf-weight",
                "--escapes",
                "--time-limit",
            ],
        ),
        (
            vec!["solve", "puzzles/8-1blank.txt", "--planner", "bounded"],
            vec!["--weight", "--max-nodes"],
        ),
        (
            vec![
                "solve",
                "puzzles/8-1blank.txt",
                "--svg",
                "target/fuzz-fps.svg",
            ],
            vec!["--fps"],
        ),
        (vec!["solve", map, "--scen", scen], vec!["--agents"]),
        (vec!["check", map, "--scen", scen], vec!["--agents"]),
        (
            vec!["gen", "--size", "4x4"],
            vec!["--blanks", "--seed", "--scramble", "--walls"],
        ),
        (vec!["gen", "--map", map], vec!["--agents"]),
        (vec!["gen"], vec!["--size"]),
        (
            vec!["batch", "--size", "3x3", "--count", "2"],
            vec![
                "--seed",
                "--crf-weight",
                "--escapes",
                "--max-moves",
                "--scramble",
                "--jobs",
                "--time-limit",
                "--blanks",
                "--walls",
                "--weight",
                "--max-nodes",
                "--shard",
            ],
        ),
        (vec!["batch", "--size", "3x3"], vec!["--count"]),
        (vec!["batch", "--count", "1"], vec!["--size"]),
        (
            vec!["batch", "--input", scen, "--count", "1"],
            vec!["--agents"],
        ),
        (
            vec!["mapf", map, "--scen", scen, "--agents", "5"],
            vec!["--time-limit", "--seed", "--samples"],
        ),
        (vec!["mapf", map, "--scen", scen], vec!["--agents"]),
        (
            vec![
                "batch", "mapf", "--scen", scen, "--agents", "5", "--guide", "distance",
            ],
            vec!["--time-limit", "--seed", "--samples", "--jobs", "--shard"],
        ),
        (
            vec!["batch", "mapf", "--scen", scen, "--guide", "distance"],
            vec!["--agents"],
        ),
        (
            vec!["graph", "field", graph, "--source", "1", "--target", "5"],
            vec!["--time-limit"],
        ),
        (
            vec!["graph", "shortest", graph, "--source", "1", "--target", "5"],
            vec!["--time-limit"],
        ),
        (
            vec!["graph", "astar", graph, "--source", "1", "--target", "5"],
            vec!["--time-limit"],
        ),
        (
            vec!["graph", "mstar", graph, "--source", "1", "--target", "5"],
            vec!["--time-limit"],
        ),
        (
            vec!["graph", "study", "--count", "2", "--nodes", "20"],
            vec!["--seed", "--pruned-limit"],
        ),
        (vec!["graph", "study", "--count", "2"], vec!["--nodes"]),
        (vec!["graph", "study", "--nodes", "20"], vec!["--count"]),
        (
            vec![
                "route", graph, "--source", "1", "--target", "5", "--trials", "3",
            ],
            vec![
                "--faults-per-hop",
                "--seed",
                "--sweeps",
                "--max-hops",
                "--time-limit",
            ],
        ),
        (
            vec!["route", graph, "--source", "1", "--target", "5"],
            vec!["--trials"],
        ),
    ]
}

/// Runs every command with every numeric flag at each of `values`: exit 0–3 within the hang
/// limit, no panic, no signal. Returns the number of command lines run.
fn numeric_flag_cases(values: &[&str]) -> usize {
    use std::process::{Command, Stdio};
    let mut runs = 0;
    for (base, flags) in numeric_flags() {
        for flag in flags {
            for value in values {
                let mut args: Vec<String> = base.iter().map(|s| (*s).to_string()).collect();
                args.push(flag.to_string());
                args.push((*value).to_string());
                let mut child = Command::new(env!("CARGO_BIN_EXE_sbp"))
                    .args(&args)
                    .stdout(Stdio::null())
                    .stderr(Stdio::piped())
                    .spawn()
                    .unwrap();
                let started = Instant::now();
                let status = loop {
                    if let Some(status) = child.try_wait().unwrap() {
                        break status;
                    }
                    if started.elapsed() > HANG {
                        let _ = child.kill();
                        panic!("{args:?} ran past {HANG:?}");
                    }
                    std::thread::sleep(Duration::from_millis(2));
                };
                let mut err = String::new();
                let _ = std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err);
                assert!(!err.contains("panicked"), "{args:?}: {err}");
                assert!(
                    matches!(status.code(), Some(0..=3)),
                    "{args:?}: exit {status:?}: {err}"
                );
                runs += 1;
            }
        }
    }
    runs
}

#[test]
fn numeric_flags_at_their_extremes_smoke() {
    let runs = numeric_flag_cases(SMOKE);
    eprintln!("numeric flags: {runs} command lines, none panicked or hung");
}

// --- output sizes ---------------------------------------------------------------------------

/// Peak resident memory in KiB of `sbp ARGS` (GNU time's `%M`), its output discarded.
fn peak_kib(args: &[&str]) -> u64 {
    let out = std::process::Command::new("/usr/bin/time")
        .args(["-f", "%M"])
        .arg(env!("CARGO_BIN_EXE_sbp"))
        .args(args)
        .stdout(std::process::Stdio::null())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    err.lines()
        .last()
        .and_then(|l| l.trim().parse().ok())
        .unwrap_or_else(|| panic!("{args:?}: {err}"))
}

/// Every output of `sbp solve` (JSON, the moves file, the plan file, the recording) within a
/// fixed multiple of the text output's peak memory: JSON is streamed, not built as a value.
#[test]
fn every_output_format_stays_within_a_multiple_of_the_text_outputs_memory() {
    if !std::path::Path::new("/usr/bin/time").exists() {
        eprintln!("skipped: no /usr/bin/time");
        return;
    }
    let generated = std::process::Command::new(env!("CARGO_BIN_EXE_sbp"))
        .args(["gen", "--size", "24x24", "--blanks", "2", "--seed", "5"])
        .output()
        .unwrap();
    let board = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fuzz-24.txt");
    std::fs::write(&board, &generated.stdout).unwrap();
    let b = board.to_str().unwrap();
    let scratch = |n: &str| {
        std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
            .join(n)
            .to_str()
            .unwrap()
            .to_string()
    };
    let text = peak_kib(&["solve", b]);
    let (moves, plan, cast) = (
        scratch("fuzz-24.moves"),
        scratch("fuzz-24.plan"),
        scratch("fuzz-24.cast"),
    );
    for args in [
        vec!["solve", b, "--format", "json"],
        vec!["solve", b, "--format", "json", "--plan"],
        vec!["solve", b, "--out-moves", &moves],
        vec!["solve", b, "--out-plan", &plan],
    ] {
        let peak = peak_kib(&args);
        assert!(
            peak <= 3 * text + 32 * 1024,
            "{args:?}: {peak} KiB against text {text} KiB"
        );
    }
    // The recording of a smaller board (one screen is held at a time).
    let generated = std::process::Command::new(env!("CARGO_BIN_EXE_sbp"))
        .args(["gen", "--size", "8x8", "--blanks", "2", "--seed", "5"])
        .output()
        .unwrap();
    let small = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fuzz-8.txt");
    std::fs::write(&small, &generated.stdout).unwrap();
    let s = small.to_str().unwrap();
    let text = peak_kib(&["solve", s]);
    let peak = peak_kib(&["solve", s, "--animate", "--cast", &cast]);
    assert!(
        peak <= 3 * text + 32 * 1024,
        "--cast: {peak} KiB against text {text} KiB"
    );
}
