//! `sbp graph mstar|astar|shortest|study` and `sbp route` end to end: JSON keys and values on
//! the paper's graph, and bad input exiting with 2 and a clear message.

use crate::common;

use std::fmt::Write as _;

use common::{sbp, temp_file};

use serde_json::Value;

const FIG5: &str = "puzzles/graphs/masoud-fig5.txt";

fn json(args: &[&str]) -> Value {
    let out = sbp(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn fails(args: &[&str]) -> String {
    let out = sbp(args);
    assert_eq!(out.status.code(), Some(2), "{args:?}");
    assert!(out.stdout.is_empty(), "{args:?}: nothing on stdout");
    String::from_utf8(out.stderr).unwrap()
}

fn paper_path(doc: &Value) {
    assert_eq!(doc["path"], serde_json::json!(["1", "6", "2", "3", "5"]));
    assert_eq!(doc["cost"].as_f64(), Some(8.0));
}

#[test]
fn planners_print_the_papers_path_as_json() {
    let base = ["graph", "mstar", FIG5, "--source", "1", "--target", "5"];
    for r in ["dag", "tree", "relax"] {
        let mut args = base.to_vec();
        args.extend(["--realization", r, "--format", "json"]);
        let doc = json(&args);
        paper_path(&doc);
        assert_eq!(doc.as_object().unwrap().len(), 2, "keys path and cost");
    }
    for b in ["ceq", "ceq-pruned", "zero"] {
        let doc = json(&[
            "graph", "astar", FIG5, "--source", "1", "--target", "5", "--bound", b, "--format",
            "json",
        ]);
        paper_path(&doc);
        assert!(doc["expanded"].as_u64().unwrap() >= 5);
    }
    paper_path(&json(&[
        "graph", "shortest", FIG5, "--source", "1", "--target", "5", "--format", "json",
    ]));
}

#[test]
fn text_output_names_path_and_cost() {
    let out = sbp(&["graph", "mstar", FIG5, "--source", "1", "--target", "5"]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("path 1 → 6 → 2 → 3 → 5") && text.contains("cost 8"),
        "{text}"
    );
}

#[test]
fn route_json_has_the_issue_keys() {
    let doc = json(&[
        "route",
        FIG5,
        "--source",
        "1",
        "--target",
        "5",
        "--trials",
        "200",
        "--faults-per-hop",
        "1",
        "--seed",
        "3",
        "--format",
        "json",
    ]);
    assert_eq!(doc["trials"], 200);
    assert_eq!(doc["delivered"], 200);
    assert_eq!(doc["delivery_rate"].as_f64(), Some(1.0));
    let hist = doc["histogram"].as_object().unwrap();
    assert_eq!(hist.values().map(|v| v.as_u64().unwrap()).sum::<u64>(), 200);
    let mean = doc["hops_mean"].as_f64().unwrap();
    let (min, max) = (
        doc["hops_min"].as_u64().unwrap(),
        doc["hops_max"].as_u64().unwrap(),
    );
    assert!(min as f64 <= mean && mean <= max as f64);
    assert_eq!(doc["example_path"][0], "1");
    let paths = doc["paths"].as_array().unwrap();
    assert_eq!(
        paths
            .iter()
            .map(|p| p["trials"].as_u64().unwrap())
            .sum::<u64>(),
        200
    );

    let central = json(&[
        "route",
        FIG5,
        "--source",
        "1",
        "--target",
        "5",
        "--mode",
        "centralized",
        "--trials",
        "4",
        "--format",
        "json",
    ]);
    assert_eq!(
        central["example_path"],
        serde_json::json!(["1", "6", "2", "3", "5"])
    );
    assert_eq!(central["histogram"], serde_json::json!({"4": 4}));
}

#[test]
fn route_text_shows_histogram_and_paths() {
    let out = sbp(&[
        "route", FIG5, "--source", "1", "--target", "5", "--trials", "50",
    ]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("delivered 50 / 50"), "{text}");
    assert!(
        text.contains("histogram") && text.contains("paths taken"),
        "{text}"
    );
}

#[test]
fn study_reports_mstar_and_astar_figures() {
    let doc = json(&[
        "graph", "study", "--family", "random", "--nodes", "40", "--count", "12", "--seed", "1",
        "--format", "json",
    ]);
    assert_eq!(doc["count"], 12);
    let rate = doc["mstar"]["optimal_rate"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&rate));
    assert!(doc["mstar"]["mean_excess"].as_f64().unwrap() >= 0.0);
    for b in ["zero", "ceq", "ceq-pruned"] {
        assert_eq!(
            doc["astar"][b]["optimal"], 12,
            "{b} is optimal on every graph"
        );
    }
    assert_eq!(doc["astar"]["zero"]["ratio_to_zero"].as_f64(), Some(1.0));
    // Deterministic in the seed.
    let again = json(&[
        "graph", "study", "--family", "random", "--nodes", "40", "--count", "12", "--seed", "1",
        "--format", "json",
    ]);
    assert_eq!(doc, again);
    for family in ["grid", "geometric"] {
        let d = json(&[
            "graph", "study", "--family", family, "--nodes", "36", "--count", "3", "--format",
            "json",
        ]);
        assert_eq!(d["family"], family);
    }
}

#[test]
#[expect(
    clippy::too_many_lines,
    reason = "a table of bad inputs and the message each must give"
)]
fn bad_input_exits_2() {
    let e = fails(&["graph", "mstar", FIG5, "--source", "1", "--target", "99"]);
    assert!(e.contains("unknown target vertex `99`"), "{e}");
    let e = fails(&["graph", "astar", FIG5, "--source", "1", "--target", "1"]);
    assert!(e.contains("same vertex"), "{e}");
    let e = fails(&[
        "graph",
        "mstar",
        FIG5,
        "--source",
        "1",
        "--target",
        "5",
        "--realization",
        "x",
    ]);
    assert!(e.contains("invalid value"), "{e}");
    let apart = temp_file("plan-apart.txt", "a b 1\nc d 1\n");
    let e = fails(&[
        "graph",
        "shortest",
        apart.to_str().unwrap(),
        "--source",
        "a",
        "--target",
        "c",
    ]);
    assert!(e.contains("not connected"), "{e}");
    let e = fails(&[
        "graph",
        "mstar",
        apart.to_str().unwrap(),
        "--source",
        "a",
        "--target",
        "b",
    ]);
    assert!(
        e.contains("`c`") && e.contains("neither source nor target"),
        "{e}"
    );
    let bad = temp_file("plan-bad.txt", "a b 1\nb c x\n");
    let e = fails(&[
        "route",
        bad.to_str().unwrap(),
        "--source",
        "a",
        "--target",
        "c",
    ]);
    assert!(e.contains("plan-bad.txt:2:5:"), "{e}");
    let e = fails(&[
        "route",
        FIG5,
        "--source",
        "1",
        "--target",
        "5",
        "--mode",
        "centralized",
        "--faults-per-hop",
        "1",
    ]);
    assert!(e.contains("decentralized mode"), "{e}");
    let e = fails(&[
        "route",
        FIG5,
        "--source",
        "1",
        "--target",
        "5",
        "--faults-per-hop",
        "6",
    ]);
    assert!(e.contains("6 faults per hop but only 5 routers"), "{e}");
    let e = fails(&["graph", "study", "--nodes", "1"]);
    assert!(e.contains("at least 2 nodes"), "{e}");
    // A grid whose flow tree is far too large for the tree realization.
    let mut grid = String::new();
    for r in 0..30 {
        for c in 0..30 {
            if c + 1 < 30 {
                writeln!(grid, "{r}_{c} {r}_{} 1", c + 1).unwrap();
            }
            if r + 1 < 30 {
                writeln!(grid, "{r}_{c} {}_{c} 1", r + 1).unwrap();
            }
        }
    }
    let g = temp_file("plan-grid.txt", &grid);
    let e = fails(&[
        "graph",
        "mstar",
        g.to_str().unwrap(),
        "--source",
        "0_0",
        "--target",
        "29_29",
        "--realization",
        "tree",
    ]);
    assert!(
        e.contains("more than the limit") && e.contains("dag or relax"),
        "{e}"
    );
}
