//! `sbp solve`, `sbp check` and `sbp gen` end to end, with every printed solution replayed.

use crate::common;

use common::{sbp, temp_file};

use sbp::puzzle::{Dir, Move, Puzzle};

/// Replays the JSON moves of a solve on the file's start board.
fn replay_json(file: &str, doc: &serde_json::Value) {
    let p = Puzzle::read_file(std::path::Path::new(file)).unwrap();
    let moves: Vec<Move> = doc["moves"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| Move {
            tile: p.tile(m["tile"].as_str().unwrap()).unwrap(),
            dir: Dir::from_letter(m["dir"].as_str().unwrap().chars().next().unwrap()).unwrap(),
        })
        .collect();
    p.verify(&moves).unwrap_or_else(|e| panic!("{file}: {e}"));
}

#[test]
fn every_bundled_solvable_puzzle_is_solved_and_replays() {
    for entry in std::fs::read_dir("puzzles").unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "txt") {
            continue;
        }
        let file = path.to_str().unwrap();
        let out = sbp(&["solve", file, "--format", "json"]);
        let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        match doc["status"].as_str().unwrap() {
            "solved" => {
                assert_eq!(out.status.code(), Some(0), "{file}");
                replay_json(file, &doc);
                assert_eq!(
                    doc["stats"]["moves"],
                    doc["moves"].as_array().unwrap().len()
                );
                assert!(doc["stats"]["time_ms"].as_f64().unwrap() >= 0.0);
            }
            "unsolvable" => {
                assert_eq!(out.status.code(), Some(3), "{file}");
                assert!(file.contains("unsolvable"), "{file} should be solvable");
            }
            other => panic!("{file}: status {other}: {}", doc["reason"]),
        }
    }
}

#[test]
fn json_has_the_contract_fields() {
    let out = sbp(&["solve", "puzzles/15-2blank.txt", "--format", "json"]);
    assert_eq!(out.status.code(), Some(0));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(doc["status"], "solved");
    // The default planner is auto; it names the engine that produced the answer.
    assert_eq!(doc["planner"], "auto");
    assert!(doc["search"]["engine"].is_string(), "{doc}");
    replay_json("puzzles/15-2blank.txt", &doc);
    let (len, bound) = (
        doc["moves"].as_array().unwrap().len() as u64,
        doc["lower_bound"].as_u64().unwrap(),
    );
    assert!(bound <= len);
    // "optimal" only when the length equals the proven bound (the optimum is 42).
    assert_eq!(doc["optimal"], len == bound);
    assert!(bound <= 42, "a bound above the optimum: {bound}");
    assert!(len >= 42, "shorter than the optimum: {len}");
    assert_eq!(
        (
            doc["rows"].as_u64(),
            doc["cols"].as_u64(),
            doc["blanks"].as_u64()
        ),
        (Some(4), Some(4), Some(2))
    );
    assert!(doc["moves"][0]["tile"].is_string());
    assert!(["U", "D", "L", "R"].contains(&doc["moves"][0]["dir"].as_str().unwrap()));
    assert!(doc["stats"]["moves"].is_u64() && doc["stats"]["time_ms"].is_f64());
}

#[test]
fn text_output_has_moves_and_summary() {
    let out = sbp(&["solve", "puzzles/8-1blank.txt"]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("3×3, 1 blank, 0 walls, planner auto"),
        "{text}"
    );
    let moves_line = text.lines().find(|l| l.starts_with("moves: ")).unwrap();
    let p = Puzzle::read_file(std::path::Path::new("puzzles/8-1blank.txt")).unwrap();
    let moves: Vec<Move> = moves_line["moves: ".len()..]
        .split(' ')
        .map(|tok| {
            let (label, dir) = tok.split_at(tok.len() - 1);
            Move {
                tile: p.tile(label).unwrap(),
                dir: Dir::from_letter(dir.chars().next().unwrap()).unwrap(),
            }
        })
        .collect();
    p.verify(&moves).unwrap();
    // The optimum of this board is 22 (breadth-first search; see cli_optimal); auto proves it.
    assert_eq!(moves.len(), 22);
    assert!(
        text.contains("lower bound: 22 (the solution is optimal)"),
        "{text}"
    );
    let last = text.lines().last().unwrap();
    assert!(last.starts_with("solved: 22 moves (engine "), "{text}");
}

#[test]
fn unsolvable_board_exits_3() {
    let out = sbp(&["solve", "puzzles/15-unsolvable.txt", "--format", "json"]);
    assert_eq!(out.status.code(), Some(3));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(doc["status"], "unsolvable");
    assert!(doc["moves"].as_array().unwrap().is_empty());
    let out = sbp(&["check", "puzzles/15-unsolvable.txt"]);
    assert_eq!(out.status.code(), Some(3));
    assert!(String::from_utf8_lossy(&out.stdout).contains("unsolvable: one blank"));
}

#[test]
fn bad_puzzle_files_exit_2_with_line_and_column() {
    let cases = [
        ("ragged.txt", "1 2 3\n4 5\n", "ragged.txt:2:4:", "ragged"),
        ("dup.txt", "1 2\n2 .\n", "dup.txt:2:1:", "duplicate label"),
        ("noblank.txt", "1 2\n3 4\n", "noblank.txt:1:1:", "no blank"),
        (
            "goal.txt",
            "1 2\n3 .\n\n1 2\n9 .\n",
            "goal.txt:5:1:",
            "does not appear",
        ),
        (
            "walls.txt",
            "1 #\n3 .\n\n1 3\n# .\n",
            "walls.txt:4:3:",
            "wall",
        ),
        (
            "token.txt",
            "1 2\n3 @\n",
            "token.txt:2:3:",
            "invalid character",
        ),
        ("empty.txt", "", "empty.txt:1:1:", "no board"),
    ];
    for (name, text, location, reason) in cases {
        let path = temp_file(name, text);
        for cmd in ["solve", "check"] {
            let out = sbp(&[cmd, path.to_str().unwrap()]);
            assert_eq!(out.status.code(), Some(2), "{cmd} {name}");
            let err = String::from_utf8(out.stderr).unwrap();
            assert!(
                err.contains(location) && err.contains(reason),
                "{cmd} {name}: {err}"
            );
            assert!(out.stdout.is_empty());
        }
    }
    let out = sbp(&["solve", "no/such/puzzle.txt"]);
    assert_eq!(out.status.code(), Some(2));
    let out = sbp(&["solve", "puzzles/8-1blank.txt", "--planner", "magic"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn gen_writes_solvable_boards() {
    for (size, blanks, extra) in [
        ("4x4", "1", None),
        ("3x5", "2", None),
        ("4x4", "1", Some("12")),
        ("2x6", "1", None),
    ] {
        let mut args = vec!["gen", "--size", size, "--blanks", blanks, "--seed", "9"];
        if let Some(k) = extra {
            args.extend(["--scramble", k]);
        }
        let out = sbp(&args);
        assert_eq!(out.status.code(), Some(0));
        let text = String::from_utf8(out.stdout).unwrap();
        let p = Puzzle::parse(&text, "gen").unwrap();
        assert_eq!(p.blank_count(), blanks.parse::<usize>().unwrap());
        let path = temp_file(&format!("gen-{size}-{blanks}.txt"), &text);
        let out = sbp(&["solve", path.to_str().unwrap(), "--format", "json"]);
        assert_eq!(out.status.code(), Some(0), "{text}");
        replay_json(
            path.to_str().unwrap(),
            &serde_json::from_slice(&out.stdout).unwrap(),
        );
    }
    // Same seed, same board.
    let a = sbp(&["gen", "--size", "5x5", "--blanks", "2", "--seed", "3"]).stdout;
    let b = sbp(&["gen", "--size", "5x5", "--blanks", "2", "--seed", "3"]).stdout;
    assert_eq!(a, b);
    // Walls given as cells, and bad sizes.
    let out = sbp(&["gen", "--size", "3x3", "--walls", "1,1"]);
    assert!(
        String::from_utf8_lossy(&out.stdout)
            .lines()
            .nth(2)
            .unwrap()
            .contains('#')
    );
    assert_eq!(sbp(&["gen", "--size", "0x3"]).status.code(), Some(2));
    assert_eq!(
        sbp(&["gen", "--size", "3x3", "--blanks", "10"])
            .status
            .code(),
        Some(2)
    );
}

#[test]
fn field_planner_is_deterministic_per_seed_and_honest() {
    let run = |seed: &str| {
        sbp(&[
            "solve",
            "puzzles/8-1blank.txt",
            "--planner",
            "field",
            "--seed",
            seed,
            "--format",
            "json",
        ])
    };
    let (a, b) = (run("4"), run("4"));
    let (da, db): (serde_json::Value, serde_json::Value) = (
        serde_json::from_slice(&a.stdout).unwrap(),
        serde_json::from_slice(&b.stdout).unwrap(),
    );
    assert_eq!(da["moves"], db["moves"]);
    match da["status"].as_str().unwrap() {
        "solved" => replay_json("puzzles/8-1blank.txt", &da),
        "failed" => {
            assert_eq!(a.status.code(), Some(1));
            assert!(da["reason"].as_str().unwrap().contains("gave up"));
        }
        s => panic!("status {s}"),
    }
}

#[test]
fn dash_reads_standard_input_and_a_bom_is_ignored() {
    use std::io::Write;
    use std::process::{Command, Stdio};
    let run = |input: &[u8], args: &[&str]| {
        let mut child = Command::new(env!("CARGO_BIN_EXE_sbp"))
            .args(args)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        child.stdin.take().unwrap().write_all(input).unwrap();
        child.wait_with_output().unwrap()
    };
    let board = sbp(&["gen", "--size", "5x5", "--blanks", "2", "--seed", "4"]).stdout;
    let out = run(&board, &["solve", "-", "--format", "json"]);
    assert_eq!(out.status.code(), Some(0));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(doc["status"], "solved");
    let out = run(b"\xef\xbb\xbf1 2\n3 .\n", &["check", "-"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("<stdin>: 2×2"));
    let out = run(b"1 2\n3 @\n", &["solve", "-"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("<stdin>:2:3:"));
}
