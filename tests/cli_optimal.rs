//! `sbp solve` and `sbp batch` with the optimal and bounded planners: output, exit codes, the
//! pattern-database cache on disk.

use crate::common;

use common::{sbp, temp_path};
use sbp::puzzle::Puzzle;

fn json(out: &std::process::Output) -> serde_json::Value {
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

#[test]
fn optimal_solve_reports_a_proven_optimum() {
    let out = sbp(&[
        "solve",
        "puzzles/8-1blank.txt",
        "--planner",
        "optimal",
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let v = json(&out);
    assert_eq!(v["status"], "solved");
    assert_eq!(v["planner"], "optimal");
    assert_eq!(v["optimal"], true);
    assert_eq!(v["lower_bound"], v["moves"].as_array().unwrap().len());
    assert_eq!(v["moves_over_lower_bound"], 1.0);
    // The text form says so too, and hybrid reports its (weaker) bound.
    let text = sbp(&["solve", "puzzles/8-1blank.txt", "--planner", "optimal"]);
    let text = String::from_utf8(text.stdout).unwrap();
    assert!(
        text.contains("lower bound: 22 (the solution is optimal)"),
        "{text}"
    );
    let hybrid = sbp(&[
        "solve",
        "puzzles/8-1blank.txt",
        "--planner",
        "hybrid",
        "--format",
        "json",
    ]);
    let h = json(&hybrid);
    assert_eq!(h["planner"], "hybrid");
    assert!(h["lower_bound"].as_u64().unwrap() <= 22);
    assert_eq!(h["optimal"], false);
    // The default (auto) planner proves the optimum on a board this small.
    let auto = sbp(&["solve", "puzzles/8-1blank.txt", "--format", "json"]);
    assert_eq!(auto.status.code(), Some(0));
    let a = json(&auto);
    assert_eq!(a["planner"], "auto");
    assert_eq!(a["optimal"], true);
    assert_eq!(a["moves"].as_array().unwrap().len(), 22);
    assert_eq!(a["lower_bound"], 22);
}

#[test]
fn a_limit_exits_1_with_a_valid_solution_and_bound() {
    let dir = temp_path("cli-pdb-limit");
    let out = sbp(&[
        "solve",
        "puzzles/15-1blank.txt",
        "--planner",
        "optimal",
        "--max-nodes",
        "1000",
        "--partition",
        "4-4-4-3",
        "--pdb-dir",
        dir.to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let v = json(&out);
    assert_eq!(v["status"], "failed");
    assert_eq!(v["optimal"], false);
    let lb = v["lower_bound"].as_u64().unwrap();
    assert!(lb <= 57, "Korf 1 has optimum 57, bound {lb}");
    // The reported moves are the complete planner's solution: they replay.
    let p = Puzzle::read_file(std::path::Path::new("puzzles/15-1blank.txt")).unwrap();
    let moves: Vec<sbp::puzzle::Move> = v["moves"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| sbp::puzzle::Move {
            tile: p.tile(m["tile"].as_str().unwrap()).unwrap(),
            dir: sbp::puzzle::Dir::from_letter(m["dir"].as_str().unwrap().chars().next().unwrap())
                .unwrap(),
        })
        .collect();
    p.verify(&moves).unwrap();
}

#[test]
fn bad_search_options_exit_2() {
    for args in [
        &["--planner", "bounded", "--weight", "0.5"][..],
        &["--planner", "optimal", "--time-limit", "-1"],
        &["--planner", "optimal", "--partition", "3-x"],
        &["--planner", "bounded", "--anytime"],
    ] {
        let mut all = vec!["solve", "puzzles/8-1blank.txt"];
        all.extend_from_slice(args);
        let out = sbp(&all);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(!out.stderr.is_empty());
    }
    // Sizes that do not add up to the tiles are reported, not guessed: bad usage (exit 2, on
    // standard error), like every other --partition mistake (issue 22).
    let out = sbp(&[
        "solve",
        "puzzles/15-2blank.txt",
        "--planner",
        "optimal",
        "--partition",
        "7-6",
        "--pdb-dir",
        temp_path("cli-pdb-bad").to_str().unwrap(),
    ]);
    // A partition that does not fit the board is bad input (exit 2), named on stderr.
    let text = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(2), "{text}");
    assert!(text.contains("7-6 do not add up to the 14 tiles"), "{text}");
    assert!(out.stdout.is_empty());
}

#[test]
fn a_damaged_cache_file_is_rebuilt() {
    let dir = temp_path("cli-pdb-damage");
    let _ = std::fs::remove_dir_all(&dir);
    // A 3×4 board has too many arrangements for exhaustive search: IDA* on tables.
    let board = temp_path("cli-pdb-damage-3x4.txt");
    let made = sbp(&[
        "gen",
        "--size",
        "3x4",
        "--blanks",
        "1",
        "--seed",
        "3",
        "--out",
        board.to_str().unwrap(),
    ]);
    assert_eq!(made.status.code(), Some(0));
    let args = [
        "solve",
        board.to_str().unwrap(),
        "--planner",
        "optimal",
        "--partition",
        "4-4-3",
        "--pdb-dir",
        dir.to_str().unwrap(),
        "--format",
        "json",
    ];
    let first = json(&sbp(&args));
    assert_eq!(first["status"], "solved");
    let files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(files.len(), 3);
    // Truncate one table and flip a byte in another.
    let good0 = std::fs::read(&files[0]).unwrap();
    std::fs::write(&files[0], &good0[..good0.len() / 2]).unwrap();
    let mut bad1 = std::fs::read(&files[1]).unwrap();
    let mid = bad1.len() / 2;
    bad1[mid] ^= 0x10;
    std::fs::write(&files[1], &bad1).unwrap();
    let second = json(&sbp(&args));
    assert_eq!(second["moves"], first["moves"]);
    let tables = second["search"]["tables"].as_array().unwrap();
    let rebuilt: Vec<&str> = tables
        .iter()
        .filter(|t| t["source"] == "built")
        .map(|t| t["rejected"].as_str().unwrap())
        .collect();
    assert_eq!(rebuilt.len(), 2, "{tables:?}");
    assert!(rebuilt.iter().any(|r| r.contains("size")));
    assert!(rebuilt.iter().any(|r| r.contains("checksum")));
    assert_eq!(std::fs::read(&files[0]).unwrap(), good0);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn batch_counts_proven_optima_and_checks_known_ones() {
    let out = sbp(&[
        "batch",
        "--input",
        "data/korf100.txt",
        "--count",
        "2",
        "--planner",
        "optimal",
        "--max-nodes",
        "2000",
        "--pdb-dir",
        temp_path("cli-pdb-batch").to_str().unwrap(),
        "--partition",
        "4-4-4-3",
        "--format",
        "json",
    ]);
    // Both stop at the node limit: not solved, but nothing claimed wrongly either.
    assert_eq!(out.status.code(), Some(0));
    let v = json(&out);
    let g = &v["results"][0];
    assert_eq!(g["optimal"], 0);
    assert_eq!(g["failed"], 2);
    let out = sbp(&[
        "batch",
        "--size",
        "3x3",
        "--blanks",
        "1,2",
        "--count",
        "5",
        "--planner",
        "optimal",
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let v = json(&out);
    for g in v["results"].as_array().unwrap() {
        assert_eq!(g["optimal"], 5);
        assert_eq!(g["moves_over_lower_bound"], 1.0);
    }
}
