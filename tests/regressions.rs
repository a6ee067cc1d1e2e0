//! The reproducers of the reliability review, one test each: panics, aborts and wrong numbers
//! that used to exit 0, now either a verified answer or a located refusal.

use crate::common;

use std::fmt::Write as _;
use std::time::{Duration, Instant};

use common::{sbp, temp_file, temp_path};
use serde_json::Value;

fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Runs `graph CMD FILE --source S --target T [extra]` on a graph given as text.
fn graph(
    cmd: &str,
    name: &str,
    text: &str,
    s: &str,
    t: &str,
    extra: &[&str],
) -> std::process::Output {
    let path = temp_file(name, text);
    let p = path.to_str().unwrap();
    sbp(&[&["graph", cmd, p, "--source", s, "--target", t], extra].concat())
}

fn no_panic(out: &std::process::Output) {
    let err = stderr(out);
    assert!(!err.contains("panicked"), "{err}");
    assert_ne!(out.status.code(), Some(101), "{err}");
    assert!(out.status.code().is_some(), "killed by a signal: {err}");
}

fn field_json(name: &str, text: &str, s: &str, t: &str, method: &str) -> Value {
    let out = graph(
        "field",
        name,
        text,
        s,
        t,
        &["--format", "json", "--method", method],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
    for (_, p) in doc["potentials"].as_object().unwrap() {
        let p = p.as_f64().expect("a number, not null");
        assert!((0.0..=1.0).contains(&p), "potential {p}");
    }
    for f in doc["flows"].as_array().unwrap() {
        let x = f["flow"].as_f64().expect("a number, not null");
        assert!(x.is_finite() && x >= 0.0, "flow {x}");
    }
    doc
}

#[test]
fn huge_costs_are_refused_at_the_boundary_by_every_command() {
    for (name, text) in [
        ("e308.txt", "a b 1e308\nb c 1e308\n"),
        ("max.txt", "a b 1.7976931348623157e308\nb c 1\n"),
        ("sub.txt", "a b 5e-324\nb c 1\n"),
        ("e320.txt", "1 2 1e-320\n"),
    ] {
        for (cmd, extra) in [
            ("shortest", &[][..]),
            ("astar", &["--bound", "ceq"][..]),
            ("astar", &["--bound", "ceq-pruned"][..]),
            ("astar", &["--bound", "zero"][..]),
            ("mstar", &[][..]),
            ("field", &[][..]),
            ("field", &["--method", "gauss-seidel"][..]),
        ] {
            let (s, t) = if name == "e320.txt" {
                ("1", "2")
            } else {
                ("a", "c")
            };
            let out = graph(cmd, name, text, s, t, extra);
            no_panic(&out);
            assert_eq!(out.status.code(), Some(2), "{cmd} {extra:?} on {name}");
            assert!(
                stderr(&out).contains(&format!("{name}:1:")),
                "located: {}",
                stderr(&out)
            );
        }
    }
}

#[test]
fn huge_dimacs_headers_are_refused_without_allocating() {
    let started = Instant::now();
    for header in [
        "p sp 4000000000 1",
        "p sp 10000000 1",
        "p sp 18446744073709551615 1",
    ] {
        let out = graph(
            "field",
            "huge.gr",
            &format!("{header}\na 1 2 1\n"),
            "1",
            "2",
            &[],
        );
        no_panic(&out);
        assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
        assert!(stderr(&out).contains("huge.gr:1:"), "{}", stderr(&out));
    }
    // A hang guard (allocating from the header would take minutes or abort), generous enough
    // for a loaded machine.
    assert!(started.elapsed() < Duration::from_secs(60));
}

#[test]
fn a_negligible_edge_is_contracted_exactly() {
    for method in ["cholesky", "gauss-seidel"] {
        for cost in ["1e-17", "1e-16"] {
            let doc = field_json(
                "tiny.txt",
                &format!("a b {cost}\nb c 1\n"),
                "a",
                "c",
                method,
            );
            let ceq = doc["equivalent_cost"].as_f64().unwrap();
            assert!((ceq - 1.0).abs() < 1e-12, "{method} {cost}: Ceq {ceq}");
            for f in doc["flows"].as_array().unwrap() {
                assert!((f["flow"].as_f64().unwrap() - 1.0).abs() < 1e-9);
            }
        }
    }
}

#[test]
fn a_wide_but_resolvable_range_gives_the_right_cost() {
    let doc = field_json("wide.txt", "a b 1\nb c 1e14\n", "a", "c", "cholesky");
    let ceq = doc["equivalent_cost"].as_f64().unwrap();
    assert!(((ceq - (1e14 + 1.0)) / 1e14).abs() < 1e-9, "Ceq {ceq}");
    let doc = field_json(
        "wide12.txt",
        "a b 1\nb c 1e12\nc d 3\n",
        "a",
        "d",
        "cholesky",
    );
    let ceq = doc["equivalent_cost"].as_f64().unwrap();
    assert!(((ceq - (1e12 + 4.0)) / 1e12).abs() < 1e-9, "Ceq {ceq}");
}

#[test]
fn a_range_no_factorization_resolves_is_refused_naming_the_edges() {
    let out = graph(
        "field",
        "spread.txt",
        "a b 1\nb c 1e4\nc d 1e8\nd e 1e16\n",
        "a",
        "e",
        &[],
    );
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(err.contains("`a`–`b`") && err.contains("`d`–`e`"), "{err}");
}

#[test]
fn the_near_zero_cycle_no_longer_fails_in_cholesky() {
    let text = "S x 1\nx y 1e-16\ny T 1\nS T 3\n";
    let doc = field_json("cycle.txt", text, "S", "T", "cholesky");
    // Two parallel routes of cost 2 (contracted) and 3: Ceq = 6/5.
    let ceq = doc["equivalent_cost"].as_f64().unwrap();
    assert!((ceq - 1.2).abs() < 1e-12, "Ceq {ceq}");
    let astar = graph("astar", "cycle.txt", text, "S", "T", &["--format", "json"]);
    assert!(astar.status.success(), "{}", stderr(&astar));
    let r: Value = serde_json::from_slice(&astar.stdout).unwrap();
    assert!((r["cost"].as_f64().unwrap() - 2.0).abs() < 1e-12);
    let shortest = graph(
        "shortest",
        "cycle.txt",
        text,
        "S",
        "T",
        &["--format", "json"],
    );
    let r: Value = serde_json::from_slice(&shortest.stdout).unwrap();
    assert!((r["cost"].as_f64().unwrap() - 2.0).abs() < 1e-12);
    // M* and routing follow strictly decreasing potentials, which f64 cannot give x and y:
    // they refuse with the edge named instead of a wrong path.
    for realization in ["dag", "relax"] {
        let out = graph(
            "mstar",
            "cycle.txt",
            text,
            "S",
            "T",
            &["--realization", realization],
        );
        assert_eq!(out.status.code(), Some(2), "{realization}");
        assert!(stderr(&out).contains("`x`–`y`"), "{}", stderr(&out));
    }
    let path = temp_file("cycle.txt", text);
    let out = sbp(&[
        "route",
        path.to_str().unwrap(),
        "--source",
        "S",
        "--target",
        "T",
        "--mode",
        "centralized",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("`x`–`y`"), "{}", stderr(&out));
}

#[test]
fn vertex_labels_may_start_with_a_dash() {
    let out = graph("shortest", "dash.txt", "-1 b 1\nb c 1\n", "-1", "c", &[]);
    assert!(out.status.success(), "{}", stderr(&out));
    let out = graph("shortest", "dash.txt", "-1 b 1\nb c 1\n", "-2", "c", &[]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("unknown source vertex `-2`"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn gen_sizes_are_checked_and_large_boards_round_trip() {
    let out = sbp(&["gen", "--size", "4294967296x4294967296", "--blanks", "1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("out of range"), "{}", stderr(&out));
    for (size, blanks) in [("300x300", "2"), ("256x256", "1"), ("65539x1", "2")] {
        let path = temp_path(&format!("gen-{size}.txt"));
        let out = sbp(&[
            "gen",
            "--size",
            size,
            "--blanks",
            blanks,
            "--seed",
            "1",
            "--out",
            path.to_str().unwrap(),
        ]);
        no_panic(&out);
        assert!(out.status.success(), "{size}: {}", stderr(&out));
        let check = sbp(&["check", path.to_str().unwrap()]);
        no_panic(&check);
        assert!(check.status.success(), "{size}: {}", stderr(&check));
    }
}

#[test]
fn a_korf_file_with_a_257_board_is_read() {
    let n = 257 * 257;
    let cells: Vec<String> = (0..n).map(|i| ((i + 1) % n).to_string()).collect();
    let path = temp_file("korf257.txt", &format!("1 0 0\n{}\n", cells.join(" ")));
    let instances =
        sbp::experiment::from_input(&path, sbp::experiment::InputFormat::Auto, None, 0).unwrap();
    assert_eq!(instances.len(), 1);
    assert_eq!(instances[0].puzzle.tile_count(), n - 1);
}

#[test]
fn planners_stop_at_their_time_limit_with_exit_1() {
    // Gauss–Seidel on a 120x120 grid needs far more than the limit.
    let mut text = String::new();
    let k = 120;
    for r in 0..k {
        for c in 0..k {
            if c + 1 < k {
                writeln!(text, "{r}_{c} {r}_{} 1", c + 1).unwrap();
            }
            if r + 1 < k {
                writeln!(text, "{r}_{c} {}_{c} 1", r + 1).unwrap();
            }
        }
    }
    let target = format!("{}_{}", k - 1, k - 1);
    for (cmd, extra) in [
        ("field", &["--method", "gauss-seidel"][..]),
        ("astar", &["--bound", "ceq-pruned"][..]),
    ] {
        let started = Instant::now();
        let out = graph(
            cmd,
            "grid120.txt",
            &text,
            "0_0",
            &target,
            &[extra, &["--time-limit", "1"]].concat(),
        );
        let took = started.elapsed();
        assert_eq!(out.status.code(), Some(1), "{cmd}: {}", stderr(&out));
        assert!(stderr(&out).contains("time limit"), "{}", stderr(&out));
        // Exit 1 with "time limit" shows the limit stopped it; the bound is only a hang guard.
        assert!(took < Duration::from_secs(60), "{cmd} took {took:?}");
    }
    // The field planner on a 10x10 board used to run for 24 s.
    let board = temp_path("board10.txt");
    let out = sbp(&[
        "gen",
        "--size",
        "10x10",
        "--blanks",
        "1",
        "--seed",
        "4",
        "--out",
        board.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let started = Instant::now();
    let out = sbp(&[
        "solve",
        board.to_str().unwrap(),
        "--planner",
        "field",
        "--time-limit",
        "1",
    ]);
    let took = started.elapsed();
    no_panic(&out);
    assert!(took < Duration::from_secs(60), "solve took {took:?}");
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(
        String::from_utf8_lossy(&out.stdout).contains("time limit"),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
}

#[test]
fn bad_time_limits_are_usage_errors() {
    for bad in ["0", "-1", "nan", "inf", "x"] {
        let out = graph(
            "shortest",
            "t.txt",
            "a b 1\n",
            "a",
            "b",
            &["--time-limit", bad],
        );
        assert_eq!(out.status.code(), Some(2), "{bad}");
    }
}

#[test]
fn a_field_between_the_ends_of_a_negligible_edge_is_the_clusters_own() {
    // a–b costs 1 next to 1e14: contracted, yet the field from a to b is exact: c hangs off
    // b, so a = 1, b = c = 0, Ceq = 1.
    let doc = field_json("pair14.txt", "a b 1\nb c 1e14\n", "a", "b", "cholesky");
    assert!((doc["equivalent_cost"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    assert_eq!(doc["potentials"]["c"].as_f64().unwrap(), 0.0);
    let doc = field_json(
        "pair17.txt",
        "a b 1e-17\nb c 1\nc a 2\n",
        "a",
        "b",
        "cholesky",
    );
    let ceq = doc["equivalent_cost"].as_f64().unwrap();
    assert!(((ceq - 1e-17) / 1e-17).abs() < 1e-9, "Ceq {ceq}");
    let c = doc["potentials"]["c"].as_f64().unwrap();
    assert!((c - 1.0 / 3.0).abs() < 1e-9, "c = {c}");
}
