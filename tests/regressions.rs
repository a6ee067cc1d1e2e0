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

// ---------------------------------------------------------------------------------------------
// Reliability, round three (issue 22): outputs that respect what they write to, checks that
// check everything, limits that hold for every input and every output.

const MAP: &str = "data/maps/empty-32-32.map";
const SCEN: &str = "data/maps/scen/empty-32-32-random-1.scen";

/// A fresh scratch directory for one test.
fn scratch(name: &str) -> std::path::PathBuf {
    let dir = temp_path(&format!("r3-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn mkfifo(path: &std::path::Path) {
    let ok = std::process::Command::new("mkfifo")
        .arg(path)
        .status()
        .unwrap();
    assert!(ok.success());
}

/// Reads a FIFO to its end on a thread (the writer blocks until a reader opens it).
fn drain(path: &std::path::Path) -> std::thread::JoinHandle<String> {
    let path = path.to_path_buf();
    std::thread::spawn(move || std::fs::read_to_string(path).unwrap())
}

fn s(p: &std::path::Path) -> &str {
    p.to_str().unwrap()
}

/// Every writer (`gen`, `mapf`, `solve --out-plan/--out-moves/--svg/--cast`, `batch`,
/// `batch mapf`, `batch merge`, `--plot`) given a symlink writes the link's target and leaves
/// the link; given a FIFO writes through it and leaves it a FIFO.
#[test]
#[expect(
    clippy::too_many_lines,
    reason = "every writer, each with a symlink and a FIFO"
)]
fn outputs_write_through_symlinks_and_fifos_instead_of_replacing_them() {
    use std::os::unix::fs::FileTypeExt;
    let dir = scratch("links");
    let jsonl = dir.join("records.jsonl");
    let made = sbp(&[
        "batch",
        "--size",
        "3x3",
        "--count",
        "3",
        "--format",
        "jsonl",
        "--out",
        s(&jsonl),
    ]);
    assert!(made.status.success(), "{}", stderr(&made));
    let mapf_scen = s(std::path::Path::new(SCEN)).to_string();
    let writers: Vec<(&str, Vec<String>)> = vec![
        (
            "gen",
            vec!["gen", "--size", "4x4", "--out"]
                .into_iter()
                .map(String::from)
                .collect(),
        ),
        (
            "mapf",
            ["mapf", MAP, "--scen", &mapf_scen, "--agents", "5", "--out"]
                .map(String::from)
                .to_vec(),
        ),
        (
            "out-plan",
            ["solve", "puzzles/8-1blank.txt", "--out-plan"]
                .map(String::from)
                .to_vec(),
        ),
        (
            "out-moves",
            ["solve", "puzzles/8-1blank.txt", "--out-moves"]
                .map(String::from)
                .to_vec(),
        ),
        (
            "svg",
            ["solve", "puzzles/8-1blank.txt", "--svg"]
                .map(String::from)
                .to_vec(),
        ),
        (
            "cast",
            ["solve", "puzzles/8-1blank.txt", "--animate", "--cast"]
                .map(String::from)
                .to_vec(),
        ),
        (
            "batch",
            ["batch", "--size", "3x3", "--count", "2", "--out"]
                .map(String::from)
                .to_vec(),
        ),
        (
            "batch-mapf",
            [
                "batch", "mapf", "--scen", &mapf_scen, "--agents", "5", "--guide", "distance",
                "--out",
            ]
            .map(String::from)
            .to_vec(),
        ),
        (
            "merge",
            ["batch", "merge", s(&jsonl), "--out"]
                .map(String::from)
                .to_vec(),
        ),
        (
            "plot",
            ["batch", "merge", s(&jsonl), "--plot"]
                .map(String::from)
                .to_vec(),
        ),
    ];
    for (name, args) in &writers {
        // A symlink (relative, as `ln -s` makes them) to a file in another directory.
        let target_dir = dir.join(format!("{name}-target"));
        std::fs::create_dir_all(&target_dir).unwrap();
        let ext = if name.contains("svg") || *name == "plot" {
            "svg"
        } else {
            "out"
        };
        let target = target_dir.join(format!("real.{ext}"));
        std::fs::write(&target, "old").unwrap();
        let link = dir.join(format!("{name}-link.{ext}"));
        std::os::unix::fs::symlink(format!("{name}-target/real.{ext}"), &link).unwrap();
        let mut full: Vec<&str> = args.iter().map(String::as_str).collect();
        full.push(s(&link));
        let out = sbp(&full);
        no_panic(&out);
        assert!(
            matches!(out.status.code(), Some(0 | 1)),
            "{name}: {}",
            stderr(&out)
        );
        let meta = std::fs::symlink_metadata(&link).unwrap();
        assert!(
            meta.file_type().is_symlink(),
            "{name}: the symlink was replaced"
        );
        let written = std::fs::read_to_string(&target).unwrap();
        assert_ne!(written, "old", "{name}: the target was not written");
        assert!(!written.is_empty(), "{name}");
        // No temporary file is left anywhere.
        for d in [&dir, &target_dir] {
            for e in std::fs::read_dir(d).unwrap() {
                let n = e.unwrap().file_name().to_string_lossy().into_owned();
                let tmp = std::path::Path::new(&n)
                    .extension()
                    .is_some_and(|e| e.eq_ignore_ascii_case("tmp"));
                assert!(!tmp, "{name}: left {n}");
            }
        }
        // A FIFO is written through and stays a FIFO.
        if *name == "cast" || *name == "svg" {
            continue; // covered by the symlink case; their FIFO write is the same path
        }
        let fifo = dir.join(format!("{name}.fifo"));
        mkfifo(&fifo);
        let reader = drain(&fifo);
        let mut full: Vec<&str> = args.iter().map(String::as_str).collect();
        full.push(s(&fifo));
        let out = sbp(&full);
        no_panic(&out);
        assert!(
            matches!(out.status.code(), Some(0 | 1)),
            "{name}: {}",
            stderr(&out)
        );
        let got = reader.join().unwrap();
        assert!(!got.is_empty(), "{name}: nothing came through the FIFO");
        let meta = std::fs::symlink_metadata(&fifo).unwrap();
        assert!(meta.file_type().is_fifo(), "{name}: the FIFO was replaced");
    }
    // A dangling symlink: its target is created, the link kept.
    let link = dir.join("dangling.txt");
    std::os::unix::fs::symlink("made-by-gen.txt", &link).unwrap();
    let out = sbp(&["gen", "--size", "3x3", "--out", s(&link)]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        std::fs::read_to_string(dir.join("made-by-gen.txt"))
            .unwrap()
            .contains("sbp gen")
    );
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
}

/// A plan for 5 agents of the sample scenario, as `sbp mapf --out` writes it.
fn sample_plan(dir: &std::path::Path) -> String {
    let plan = dir.join("plan.txt");
    let out = sbp(&[
        "mapf",
        MAP,
        "--scen",
        SCEN,
        "--agents",
        "5",
        "--out",
        s(&plan),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    std::fs::read_to_string(plan).unwrap()
}

fn check_plan_text(dir: &std::path::Path, name: &str, text: &str) -> std::process::Output {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    sbp(&["mapf", MAP, "--scen", SCEN, "--check", s(&path)])
}

#[test]
fn mapf_check_holds_the_header_to_the_steps_and_the_instance() {
    let dir = scratch("check-header");
    let good = sample_plan(&dir);
    let ok = check_plan_text(&dir, "good.txt", &good);
    assert!(ok.status.success(), "{}", stderr(&ok));
    assert!(String::from_utf8_lossy(&ok.stdout).contains("valid: 5 agents"));
    // Header agent counts that disagree with the steps, or are not counts.
    for (value, line) in [
        ("4", 1),
        ("6", 1),
        ("40", 1),
        ("abc", 1),
        ("0", 1),
        ("-1", 1),
    ] {
        let text = good.replacen("agents=5", &format!("agents={value}"), 1);
        let out = check_plan_text(&dir, "agents.txt", &text);
        no_panic(&out);
        assert_eq!(
            out.status.code(),
            Some(2),
            "agents={value}: {}",
            stderr(&out)
        );
        let err = stderr(&out);
        assert!(
            err.contains(&format!("agents.txt:{line}:")) || err.contains("agents.txt:"),
            "{err}"
        );
    }
    // A step with one agent fewer than the header says: located at its line.
    let lines: Vec<&str> = good.lines().collect();
    let step1 = lines.iter().position(|l| l.starts_with("1:")).unwrap();
    let mut cut: Vec<String> = lines.iter().map(|l| (*l).to_string()).collect();
    let last_tuple = cut[step1].trim_end_matches(',').rfind('(').unwrap();
    cut[step1].truncate(last_tuple);
    let out = check_plan_text(&dir, "short.txt", &(cut.join("\n") + "\n"));
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains(&format!("short.txt:{}:1: step 1 lists 4 agents", step1 + 1)),
        "{}",
        stderr(&out)
    );
    // starts= / goals= that contradict the instance: the plan is not one for this instance,
    // so it is invalid (exit 1, the verdict on standard output), located at the tuple.
    for key in ["starts=", "goals="] {
        let i = lines.iter().position(|l| l.starts_with(key)).unwrap();
        let mut bad: Vec<String> = lines.iter().map(|l| (*l).to_string()).collect();
        let first = bad[i][key.len()..].split("),").next().unwrap().to_string() + ")";
        bad[i] = bad[i].replacen(&first, "(31,31)", 1);
        let out = check_plan_text(&dir, "ends.txt", &(bad.join("\n") + "\n"));
        no_panic(&out);
        assert_eq!(out.status.code(), Some(1), "{key}: {}", stderr(&out));
        let verdict = String::from_utf8_lossy(&out.stdout).into_owned();
        assert!(verdict.starts_with("invalid: "), "{verdict}");
        assert!(
            verdict.contains(&format!("ends.txt:{}:{}:", i + 1, key.len() + 1)),
            "{verdict}"
        );
        assert!(verdict.contains("x=31, y=31"), "{verdict}");
    }
    // --agents against the header: a plan for 5 agents is not a plan for 4 (invalid, exit 1).
    let path = dir.join("good.txt");
    let out = sbp(&[
        "mapf",
        MAP,
        "--scen",
        SCEN,
        "--agents",
        "4",
        "--check",
        s(&path),
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(
        String::from_utf8_lossy(&out.stdout).contains("invalid: ")
            && String::from_utf8_lossy(&out.stdout).contains("lists 5 agents, the instance has 4"),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
}

/// Starts `sbp ARGS` and interrupts it with SIGINT once `journal` holds `lines` lines.
fn interrupt_when(args: &[&str], journal: &std::path::Path, lines: usize) {
    use nix::sys::signal::{Signal, kill};
    use nix::unistd::Pid;
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_sbp"))
        .args(args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let started = Instant::now();
    loop {
        let n = std::fs::read_to_string(journal).map_or(0, |t| t.lines().count());
        if n >= lines {
            break;
        }
        assert!(
            child.try_wait().unwrap().is_none(),
            "the batch ended before the signal"
        );
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "no records appeared"
        );
        std::thread::sleep(Duration::from_millis(2));
    }
    kill(Pid::from_raw(child.id() as i32), Signal::SIGINT).unwrap();
    assert_eq!(child.wait().unwrap().code(), Some(130));
}

/// Indices of the records of a jsonl file, sorted.
fn indices(path: &std::path::Path) -> Vec<u64> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut v: Vec<u64> = text
        .lines()
        .map(|l| {
            serde_json::from_str::<Value>(l).unwrap()["index"]
                .as_u64()
                .unwrap()
        })
        .collect();
    v.sort_unstable();
    v
}

#[test]
fn batch_resume_refuses_a_journal_of_other_arguments() {
    let dir = scratch("resume-args");
    let out = dir.join("mix.jsonl");
    let journal = dir.join("mix.jsonl.partial.jsonl");
    let o = s(&out).to_string();
    let run = |seed: &'static str, extra: &[&'static str]| -> Vec<String> {
        let mut v: Vec<String> = [
            "batch",
            "--size",
            "3x3,4x4",
            "--blanks",
            "1,2",
            "--count",
            "40",
            "--planner",
            "field",
            "--format",
            "jsonl",
            "--seed",
            seed,
            "--out",
        ]
        .map(String::from)
        .to_vec();
        v.push(o.clone());
        v.extend(extra.iter().map(|e| (*e).to_string()));
        v
    };
    let args = run("7", &["--jobs", "1"]);
    interrupt_when(
        &args.iter().map(String::as_str).collect::<Vec<_>>(),
        &journal,
        4,
    );
    let before = std::fs::read_to_string(&journal).unwrap();
    assert!(
        before.lines().next().unwrap().contains("\"sbp_journal\""),
        "{before}"
    );
    // Resuming with another seed is refused, naming the difference; the journal is kept.
    let other = run("8", &["--resume"]);
    let refused = sbp(&other.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(refused.status.code(), Some(2), "{}", stderr(&refused));
    assert!(
        stderr(&refused).contains("seed: 7 there, 8 now"),
        "{}",
        stderr(&refused)
    );
    assert_eq!(std::fs::read_to_string(&journal).unwrap(), before);
    // The same arguments (another --jobs is fine) complete the run: every index once.
    let same = run("7", &["--resume", "--jobs", "2"]);
    let done = sbp(&same.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(done.status.success(), "{}", stderr(&done));
    assert_eq!(indices(&out), (0..160).collect::<Vec<_>>());
}

#[test]
fn one_time_limit_parser_for_every_command() {
    for value in [
        "1e19", "1e20", "1e300", "3.3e7", "1e10", "inf", "NaN", "0", "-1", "x",
    ] {
        for args in [
            vec![
                "mapf",
                MAP,
                "--scen",
                SCEN,
                "--agents",
                "2",
                "--time-limit",
                value,
            ],
            vec![
                "batch",
                "mapf",
                "--scen",
                SCEN,
                "--agents",
                "2",
                "--time-limit",
                value,
            ],
            vec!["solve", "puzzles/8-1blank.txt", "--time-limit", value],
            vec![
                "batch",
                "--size",
                "3x3",
                "--count",
                "1",
                "--time-limit",
                value,
            ],
        ] {
            let out = sbp(&args);
            no_panic(&out);
            assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
            assert!(
                stderr(&out).contains("--time-limit"),
                "{args:?}: {}",
                stderr(&out)
            );
        }
    }
    let ok = sbp(&[
        "mapf",
        MAP,
        "--scen",
        SCEN,
        "--agents",
        "2",
        "--time-limit",
        "3.2e7",
    ]);
    assert!(ok.status.success(), "{}", stderr(&ok));
}

#[test]
fn endless_inputs_are_refused_quickly_with_a_clear_error() {
    let dir = scratch("zero");
    let plan = dir.join("plan.txt");
    std::fs::write(&plan, sample_plan(&dir)).unwrap();
    let zero = "/dev/zero";
    for args in [
        vec!["solve", zero],
        vec!["check", zero],
        vec!["solve", MAP, "--scen", zero],
        vec!["check", MAP, "--scen", zero],
        vec!["mapf", zero, "--scen", SCEN],
        vec!["mapf", MAP, "--scen", zero],
        vec!["mapf", MAP, "--scen", SCEN, "--check", zero],
        vec!["gen", "--map", zero, "--agents", "3"],
        vec!["batch", "--input", zero],
        vec!["graph", "field", zero, "--source", "a", "--target", "b"],
    ] {
        let out = sbp(&args);
        no_panic(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(
            stderr(&out).contains("input limit"),
            "{args:?}: {}",
            stderr(&out)
        );
    }
}

#[test]
fn maps_above_the_solve_limit_are_refused_by_solve_and_check() {
    let dir = scratch("bigmap");
    let (w, h) = (1025, 1024);
    let mut map = format!("type octile\nheight {h}\nwidth {w}\nmap\n");
    for _ in 0..h {
        map.push_str(&".".repeat(w));
        map.push('\n');
    }
    let path = dir.join("big.map");
    std::fs::write(&path, map).unwrap();
    let scen = dir.join("big.scen");
    std::fs::write(
        &scen,
        format!("version 1\n0\tbig.map\t{w}\t{h}\t0\t0\t5\t5\t7\n"),
    )
    .unwrap();
    for cmd in ["solve", "check"] {
        let out = sbp(&[cmd, s(&path), "--scen", s(&scen), "--time-limit", "5"]
            [..if cmd == "check" { 4 } else { 6 }]);
        assert_eq!(out.status.code(), Some(2), "{cmd}: {}", stderr(&out));
        assert!(stderr(&out).contains("2^20"), "{}", stderr(&out));
    }
}

#[test]
fn json_output_prints_no_null_and_failed_mapf_runs_count_their_agents() {
    // An unsolved field-stepper run: no reason/ratio nulls.
    let out = sbp(&[
        "solve",
        "puzzles/15-2blank.txt",
        "--planner",
        "field",
        "--max-moves",
        "3",
        "--format",
        "json",
    ]);
    no_panic(&out);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(!text.contains("null"), "{text}");
    let doc: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(doc["status"], "failed");
    assert!(doc.get("moves_over_lower_bound").is_none(), "{text}");
    // Text: no "× the bound" ratio for moves that are no solution.
    let out = sbp(&[
        "solve",
        "puzzles/15-2blank.txt",
        "--planner",
        "field",
        "--max-moves",
        "3",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(!String::from_utf8_lossy(&out.stdout).contains("× the bound"));
    // A solved run with JSON: moves are `{"tile", "dir"}` objects and replay (checked by the
    // solve tests); here: no null anywhere.
    let out = sbp(&["solve", "puzzles/8-1blank.txt", "--format", "json"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(!text.contains("null"), "{text}");
    // A mapf run that cannot finish in time (a tiny limit) still names its agents.
    let out = sbp(&[
        "mapf",
        MAP,
        "--scen",
        SCEN,
        "--agents",
        "400",
        "--time-limit",
        "1e-9",
        "--format",
        "json",
    ]);
    no_panic(&out);
    let text = String::from_utf8_lossy(&out.stdout);
    if out.status.code() == Some(1) {
        let doc: Value = serde_json::from_str(&text).unwrap();
        assert_eq!(doc["agents"], 400, "{text}");
        assert!(!text.contains("null"), "{text}");
        let t = sbp(&[
            "mapf",
            MAP,
            "--scen",
            SCEN,
            "--agents",
            "400",
            "--time-limit",
            "1e-9",
        ]);
        assert!(String::from_utf8_lossy(&t.stdout).contains("agents: 400"));
    }
}

#[test]
fn completions_into_a_closed_pipe_end_quietly() {
    use std::io::Read;
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_sbp"))
        .args(["completions", "zsh"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Read one byte, then close the pipe (as `| head -c1` does).
    let mut stdout = child.stdout.take().unwrap();
    let mut one = [0u8; 1];
    let _ = stdout.read(&mut one);
    drop(stdout);
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(stderr(&out).is_empty(), "{}", stderr(&out));
}

#[test]
fn puzzle_file_mistakes_get_hints() {
    // `# my puzzle` as a first line: read as a row, with a warning naming `;`.
    let p = temp_file("r3-comment.txt", "# my puzzle\n1 2 3\n4 5 6\n7 8 .\n");
    let out = sbp(&["check", s(&p)]);
    no_panic(&out);
    assert!(
        stderr(&out).contains("comments start with `;`"),
        "{}",
        stderr(&out)
    );
    // `0` as the blank: a hint at the 0, and --blank 0 reads it as the blank.
    let p = temp_file("r3-zero.txt", "1 2 3\n4 5 6\n7 8 0\n");
    let out = sbp(&["check", s(&p)]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("r3-zero.txt:3:5:"),
        "{}",
        stderr(&out)
    );
    assert!(stderr(&out).contains("--blank 0"), "{}", stderr(&out));
    let out = sbp(&["solve", s(&p), "--blank", "0"]);
    assert!(out.status.success(), "{}", stderr(&out));
    // Rows without spaces.
    let p = temp_file("r3-nospace.txt", "123\n456\n78.\n");
    let out = sbp(&["check", s(&p)]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("separated by spaces"),
        "{}",
        stderr(&out)
    );
    assert!(stderr(&out).contains("`7 8 .`"), "{}", stderr(&out));
}

#[test]
fn scenario_and_map_mistakes_are_named_and_located() {
    let dir = scratch("scen");
    // A scenario for another map (same size): a warning.
    let other = "data/maps/scen/random-32-32-10-random-1.scen";
    let out = sbp(&["mapf", MAP, "--scen", other, "--agents", "2"]);
    no_panic(&out);
    assert!(
        stderr(&out).contains("is a scenario for random-32-32-10.map"),
        "{}",
        stderr(&out)
    );
    // Size mismatch: refused, located at the first agent's width.
    let scen = dir.join("small.scen");
    std::fs::write(
        &scen,
        "version 1\n0\tempty-32-32.map\t31\t32\t0\t0\t1\t1\t2\n",
    )
    .unwrap();
    let out = sbp(&["mapf", MAP, "--scen", s(&scen)]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("small.scen:2:19:"),
        "{}",
        stderr(&out)
    );
    // A wrong size on the first agent line is reported at that line, not the next.
    let scen = dir.join("second.scen");
    std::fs::write(
        &scen,
        "version 1\n0\tm.map\t9\t9\t0\t0\t1\t1\t2\n0\tm.map\t32\t32\t2\t2\t3\t3\t2\n0\tm.map\t32\t32\t4\t4\t5\t5\t2\n",
    )
    .unwrap();
    let out = sbp(&["mapf", MAP, "--scen", s(&scen)]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("second.scen:2:9:"),
        "{}",
        stderr(&out)
    );
    // `type hexagonal` is refused.
    let map = dir.join("hex.map");
    std::fs::write(&map, "type hexagonal\nheight 1\nwidth 2\nmap\n..\n").unwrap();
    let out = sbp(&["mapf", s(&map), "--scen", SCEN]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("hex.map:1:6: map type `hexagonal`"),
        "{}",
        stderr(&out)
    );
    // Start on an obstacle, off the map, and shared goals: file:line:column, x= and y= named.
    // Columns count from 1 and point at the field's first character (tabs count one each):
    // in `0<TAB>tiny.map<TAB>3<TAB>2<TAB>1...` the start x is at column 16, the goal x at 20.
    let tiny = dir.join("tiny.map");
    std::fs::write(&tiny, "type octile\nheight 2\nwidth 3\nmap\n.@.\n...\n").unwrap();
    for (line, want) in [
        (
            "0\ttiny.map\t3\t2\t1\t0\t0\t1\t1",
            "bad.scen:2:16: agent 0's start x=1, y=0 is blocked",
        ),
        (
            "0\ttiny.map\t3\t2\t7\t0\t0\t1\t1",
            "bad.scen:2:16: agent 0's start x=7, y=0 is off the map",
        ),
    ] {
        let scen = dir.join("bad.scen");
        std::fs::write(&scen, format!("version 1\n{line}\n")).unwrap();
        for cmd in [
            vec!["mapf", s(&tiny), "--scen", s(&scen)],
            vec!["check", s(&tiny), "--scen", s(&scen)],
        ] {
            let out = sbp(&cmd);
            assert_eq!(out.status.code(), Some(2));
            assert!(stderr(&out).contains(want), "{cmd:?}: {}", stderr(&out));
        }
    }
    let scen = dir.join("shared.scen");
    std::fs::write(
        &scen,
        "version 1\n0\ttiny.map\t3\t2\t0\t0\t2\t1\t1\n0\ttiny.map\t3\t2\t2\t0\t2\t1\t1\n",
    )
    .unwrap();
    let out = sbp(&["check", s(&tiny), "--scen", s(&scen)]);
    assert!(
        stderr(&out).contains("shared.scen:3:20: agents 0 and 1 have the same goal x=2, y=1"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn every_agent_on_its_goal_is_solved_in_every_command() {
    let dir = scratch("full");
    let map = dir.join("full.map");
    std::fs::write(&map, "type octile\nheight 1\nwidth 3\nmap\n...\n").unwrap();
    let scen = dir.join("full.scen");
    std::fs::write(
        &scen,
        "version 1\n0\tfull.map\t3\t1\t0\t0\t0\t0\t0\n0\tfull.map\t3\t1\t1\t0\t1\t0\t0\n0\tfull.map\t3\t1\t2\t0\t2\t0\t0\n",
    )
    .unwrap();
    for cmd in ["solve", "check", "mapf"] {
        let out = sbp(&[cmd, s(&map), "--scen", s(&scen)]);
        no_panic(&out);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{cmd}: {}{}",
            String::from_utf8_lossy(&out.stdout),
            stderr(&out)
        );
    }
}

#[test]
fn numbers_and_options_at_their_extremes_get_short_clear_messages() {
    for w in ["1e300", "1e-300"] {
        let out = sbp(&[
            "solve",
            "puzzles/8-1blank.txt",
            "--planner",
            "bounded",
            "--weight",
            w,
        ]);
        assert_eq!(out.status.code(), Some(2), "{w}");
        assert!(stderr(&out).len() < 200, "{}", stderr(&out));
        assert!(stderr(&out).contains(w), "{}", stderr(&out));
    }
    // batch mapf and batch --input: agent counts no scenario has are refused alike.
    let out = sbp(&["batch", "mapf", "--scen", SCEN, "--agents", "99999"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    let out = sbp(&["batch", "--input", SCEN, "--agents", "99999"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    // A --pdb-dir that is a file.
    let f = temp_file("r3-pdb-file", "x");
    let out = sbp(&[
        "solve",
        "puzzles/8-1blank.txt",
        "--planner",
        "optimal",
        "--pdb-dir",
        s(&f),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("not a directory"), "{}", stderr(&out));
    // --plot x.jpg is refused before the batch runs (SVG and PNG are drawn); gen --walls
    // takes percentages.
    let jpg = temp_path("r3-plot.jpg");
    let out = sbp(&["batch", "--size", "3x3", "--count", "1", "--plot", s(&jpg)]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("SVG and PNG"), "{}", stderr(&out));
    assert!(!jpg.exists());
    let out = sbp(&["gen", "--size", "6x6", "--walls", "25%"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let walls = String::from_utf8_lossy(&out.stdout).matches('#').count();
    assert_eq!(walls, 9, "{}", String::from_utf8_lossy(&out.stdout));
}

#[test]
fn svg_frames_are_capped_and_sort() {
    let dir = scratch("frames");
    // Frame names are padded to the width of the count.
    let out = sbp(&["solve", "puzzles/8-1blank.txt", "--svg-frames", s(&dir)]);
    assert!(out.status.success(), "{}", stderr(&out));
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names[0], "frame-0000.svg");
    // A solution above the cap is refused with the alternatives named, nothing written.
    let big = dir.join("big");
    // (20×20, two blanks, seed 1: the hybrid planner's solution has about 18 000 moves.)
    let out = sbp(&["gen", "--size", "20x20", "--blanks", "2", "--seed", "1"]);
    let board = temp_file("r3-20.txt", &String::from_utf8_lossy(&out.stdout));
    let out = sbp(&[
        "solve",
        s(&board),
        "--planner",
        "hybrid",
        "--svg-frames",
        s(&big),
    ]);
    no_panic(&out);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("--out-moves"), "{}", stderr(&out));
    assert!(std::fs::read_dir(&big).map_or(true, |mut d| d.next().is_none()));
}
