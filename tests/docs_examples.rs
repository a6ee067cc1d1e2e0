//! The documentation, run: every example in README.md and docs/*.md is executed and its output
//! compared with what the docs show, so that a drift between the docs and the code fails here.
//!
//! What a fenced block's info string means (the first word is the language GitHub shows):
//!
//! - ` ```console ` — `$ sbp ...` lines are commands (a trailing `\` continues one), the lines
//!   after one up to the next `$` are its expected output (stdout, then stderr). Lines are
//!   compared one by one: text exactly, numbers exactly except those followed by a time unit
//!   (`ms`, `s`, `µs`, ...); a line `...` stands for any number of lines, a line ending in
//!   `...` for any rest of that line, and a line `[exit N]` for the exit code (0 otherwise).
//! - ` ```console shape ` — only the shape: the same number of lines (up to `...`) and the same
//!   first word on each, numbers ignored (for output that depends on the default planner).
//! - ` ```sh ` — the block is run as one bash script (`set -euo pipefail`) and must exit 0.
//! - a second word `slow` runs the block only in the full tier (`SBP_FULL_TESTS=1`); `norun`
//!   never (installation, interactive terminals, cluster jobs); `text`, `json`, `rust` blocks
//!   are not run (the README's library example is checked against [`readme_library_example`]).
//!
//! `cargo run --release --` in a command stands for the `sbp` binary under test. Commands run
//! in a scratch directory holding links to `puzzles/` and `data/` and an empty `docs/`, with
//! the pattern-database cache in the target directory, so nothing in the tree is written.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::Command;

use sbp::puzzle::Puzzle;
use sbp::{SolveOptions, Status, solve};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// One fenced block of a markdown file.
struct Block {
    /// `file:line` of the opening fence.
    at: String,
    /// The info string's words: language, then tags.
    info: Vec<String>,
    /// The lines between the fences.
    lines: Vec<String>,
}

impl Block {
    fn lang(&self) -> &str {
        self.info.first().map_or("", String::as_str)
    }
    fn tagged(&self, tag: &str) -> bool {
        self.info.iter().skip(1).any(|t| t == tag)
    }
    /// Whether this run executes the block.
    fn runs(&self) -> bool {
        !self.tagged("norun") && (!self.tagged("slow") || common::full())
    }
}

/// The fenced blocks of a markdown file.
fn blocks(path: &Path) -> Vec<Block> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let name = path
        .strip_prefix(ROOT)
        .unwrap_or(path)
        .display()
        .to_string();
    let mut out = Vec::new();
    let mut open: Option<Block> = None;
    for (i, line) in text.lines().enumerate() {
        if let Some(rest) = line.strip_prefix("```") {
            match open.take() {
                Some(block) => out.push(block),
                None => {
                    open = Some(Block {
                        at: format!("{name}:{}", i + 1),
                        info: rest.split_whitespace().map(str::to_string).collect(),
                        lines: Vec::new(),
                    });
                }
            }
        } else if let Some(block) = open.as_mut() {
            block.lines.push(line.to_string());
        }
    }
    assert!(open.is_none(), "{name}: a fenced block is not closed");
    out
}

/// One `$ command` of a console block and what it should print.
struct Example {
    at: String,
    command: String,
    expected: Vec<String>,
    exit: i32,
}

/// The commands of a console block with their expected output.
fn examples(block: &Block) -> Vec<Example> {
    let mut out: Vec<Example> = Vec::new();
    let mut continued = false;
    for (i, line) in block.lines.iter().enumerate() {
        if let Some(cmd) = line.strip_prefix("$ ") {
            out.push(Example {
                at: format!("{} (+{})", block.at, i + 1),
                command: cmd.trim_end_matches('\\').trim().to_string(),
                expected: Vec::new(),
                exit: 0,
            });
            continued = line.ends_with('\\');
        } else if continued {
            let e = out.last_mut().unwrap();
            e.command.push(' ');
            e.command.push_str(line.trim_end_matches('\\').trim());
            continued = line.ends_with('\\');
        } else if let Some(code) = line
            .strip_prefix("[exit ")
            .and_then(|c| c.strip_suffix(']'))
        {
            out.last_mut().expect("output before a command").exit = code.parse().unwrap();
        } else {
            let e = out
                .last_mut()
                .unwrap_or_else(|| panic!("{}: output before a command", block.at));
            e.expected.push(line.trim_end().to_string());
        }
    }
    out
}

/// `cargo run --release -- ARGS` becomes `sbp ARGS`.
fn as_sbp(command: &str) -> String {
    command
        .replace("cargo run --release -- ", "sbp ")
        .replace("cargo run -- ", "sbp ")
}

/// The scratch directory the examples of one test run in: links to `puzzles/` and `data/`, an
/// empty `docs/`.
fn sandbox(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("docs-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("docs")).unwrap();
    for link in ["puzzles", "data"] {
        std::os::unix::fs::symlink(Path::new(ROOT).join(link), dir.join(link)).unwrap();
    }
    dir
}

/// Runs a shell script with the binary under test first on `PATH`: (exit code, stdout + stderr).
fn run(script: &str, dir: &Path) -> (i32, String) {
    let bin = Path::new(env!("CARGO_BIN_EXE_sbp")).parent().unwrap();
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let cache = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("docs-cache");
    // `timeout` is a hang guard only: no documented example comes near it.
    let out = Command::new("timeout")
        .args([
            "1800",
            "bash",
            "-c",
            &format!("set -euo pipefail\n{script}"),
        ])
        .current_dir(dir)
        .env("PATH", path)
        .env("XDG_CACHE_HOME", cache)
        .env("COLUMNS", "100")
        .output()
        .expect("run bash");
    let mut text = String::from_utf8_lossy(&out.stdout).into_owned();
    text.push_str(&String::from_utf8_lossy(&out.stderr));
    (out.status.code().unwrap_or(-1), text)
}

/// A token of an output line: a number or a run of other characters.
#[derive(Debug, PartialEq)]
enum Token<'a> {
    Number(&'a str),
    Text(&'a str),
}

fn tokens(line: &str) -> Vec<Token<'_>> {
    let mut out = Vec::new();
    let mut rest = line;
    while !rest.is_empty() {
        let digits = rest
            .find(|c: char| !(c.is_ascii_digit() || c == '.'))
            .unwrap_or(rest.len());
        let number = rest.as_bytes()[0].is_ascii_digit();
        if number {
            // A number: digits with at most a decimal point in them (not a trailing '.').
            let mut end = digits;
            while end > 0 && rest.as_bytes()[end - 1] == b'.' {
                end -= 1;
            }
            out.push(Token::Number(&rest[..end]));
            rest = &rest[end..];
        } else {
            let end = rest
                .find(|c: char| c.is_ascii_digit())
                .unwrap_or(rest.len());
            out.push(Token::Text(&rest[..end]));
            rest = &rest[end..];
        }
    }
    out
}

/// True when `text` (what follows a number) starts with a time unit.
fn time_unit(text: &str) -> bool {
    let t = text.trim_start();
    ["ms", "µs", "us", "ns", "s", "min"].iter().any(|unit| {
        t.strip_prefix(unit)
            .is_some_and(|after| !after.starts_with(|c: char| c.is_alphabetic()))
    })
}

/// True when `text` (what precedes a number) ends with the key of a time: a JSON key such as
/// `"time_ms": ` or a plan file's `comp_time=`.
fn time_key(text: &str) -> bool {
    let t = text
        .trim_end()
        .trim_end_matches([':', '='])
        .trim_end_matches('"');
    ["_ms", "time", "_s", "seconds"]
        .iter()
        .any(|k| t.ends_with(k))
}

/// Whether one actual line matches one expected line (see the module doc).
fn line_matches(expected: &str, actual: &str, shape: bool) -> bool {
    let actual = actual.trim_end();
    if shape {
        let word = |l: &str| {
            l.split_whitespace()
                .next()
                .unwrap_or("")
                .replace(|c: char| c.is_ascii_digit(), "0")
        };
        return word(expected) == word(actual);
    }
    let (expected, prefix) = match expected.strip_suffix("...") {
        Some(head) => (head.trim_end(), true),
        None => (expected, false),
    };
    let (e, a) = (tokens(expected), tokens(actual));
    if a.len() < e.len() || (!prefix && a.len() != e.len()) {
        return false;
    }
    for (k, (x, y)) in e.iter().zip(&a).enumerate() {
        let last = k + 1 == e.len();
        match (x, y) {
            // The last token of a prefix pattern may be a prefix of the actual number
            // (`0.84902...` for 0.8490249336222415).
            (Token::Number(n), Token::Number(m)) if prefix && last => {
                if !m.starts_with(n) {
                    return false;
                }
            }
            (Token::Number(n), Token::Number(m)) => {
                let after = matches!(e.get(k + 1), Some(Token::Text(t)) if time_unit(t));
                let before = k > 0 && matches!(e.get(k - 1), Some(Token::Text(t)) if time_key(t));
                let timed = after || before;
                if n != m && !timed {
                    return false;
                }
            }
            // The last token of a prefix pattern may be a prefix of the actual token.
            (Token::Text(t), Token::Text(u)) if prefix && last => {
                if !u.starts_with(t) {
                    return false;
                }
            }
            (Token::Text(t), Token::Text(u)) if t == u => {}
            _ => return false,
        }
    }
    true
}

/// Whether the actual lines match the expected ones (`...` lines stand for any lines).
fn lines_match(expected: &[String], actual: &[&str], shape: bool) -> bool {
    match expected.split_first() {
        None => actual.is_empty(),
        Some((first, rest)) if first == "..." => {
            (0..=actual.len()).any(|k| lines_match(rest, &actual[k..], shape))
        }
        Some((first, rest)) => actual.split_first().is_some_and(|(line, more)| {
            line_matches(first, line, shape) && lines_match(rest, more, shape)
        }),
    }
}

/// Runs every example of the given markdown files; returns the failures, one message each.
fn check_files(files: &[&str], name: &str) -> (usize, Vec<String>) {
    let dir = sandbox(name);
    let mut failures = Vec::new();
    let mut ran = 0;
    for file in files {
        for block in blocks(&Path::new(ROOT).join(file)) {
            if !block.runs() {
                continue;
            }
            match block.lang() {
                "console" => {
                    let shape = block.tagged("shape");
                    for ex in examples(&block) {
                        ran += 1;
                        let (code, text) = run(&as_sbp(&ex.command), &dir);
                        let actual: Vec<&str> = text.lines().collect();
                        if code != ex.exit || !lines_match(&ex.expected, &actual, shape) {
                            failures.push(format!(
                                "{}: `{}` (exit {code}, documented {})\n--- documented:\n{}\n--- printed:\n{text}",
                                ex.at,
                                ex.command,
                                ex.exit,
                                ex.expected.join("\n")
                            ));
                        }
                    }
                }
                "sh" => {
                    ran += 1;
                    let script = as_sbp(&block.lines.join("\n"));
                    let (code, text) = run(&script, &dir);
                    if code != 0 {
                        failures.push(format!(
                            "{}: exit {code}\n{script}\n--- printed:\n{text}",
                            block.at
                        ));
                    }
                }
                _ => {}
            }
        }
    }
    // The pictures the examples wrote into `docs/` are the ones committed there.
    for entry in std::fs::read_dir(dir.join("docs")).unwrap() {
        let made = entry.unwrap().path();
        let committed = Path::new(ROOT).join("docs").join(made.file_name().unwrap());
        if committed.exists() && std::fs::read(&made).ok() != std::fs::read(&committed).ok() {
            failures.push(format!(
                "{}: the documented command writes a different picture than the committed one",
                committed.display()
            ));
        }
    }
    (ran, failures)
}

fn assert_docs_run(files: &[&str], name: &str) {
    let (ran, failures) = check_files(files, name);
    assert!(ran > 0, "{files:?}: no examples found");
    assert!(
        failures.is_empty(),
        "{} of {ran} documented examples no longer match the code:\n\n{}",
        failures.len(),
        failures.join("\n\n")
    );
}

#[test]
fn readme_examples_print_what_the_readme_shows() {
    assert_docs_run(&["README.md"], "readme");
}

#[test]
fn guide_examples_print_what_the_guide_shows() {
    assert_docs_run(&["docs/guide.md"], "guide");
}

#[test]
fn paper_claims_examples_print_what_the_page_shows() {
    assert_docs_run(&["docs/paper-claims.md"], "claims");
}

#[test]
fn experiments_benchmarks_and_testing_examples_run() {
    // Most of these pages' commands are long experiments (`slow`): by default this runs the
    // cheap ones and checks that the others parse as blocks.
    let (_, failures) = check_files(
        &[
            "docs/experiments.md",
            "docs/benchmarks.md",
            "docs/testing.md",
            "docs/algorithms.md",
        ],
        "measured",
    );
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

/// The quick start's two commands: the main job solves (whatever the default planner), its
/// moves replay on the board, and the test command is exactly what CI runs.
#[test]
fn quick_start_main_job_solves_and_its_test_command_is_what_ci_runs() {
    let readme = blocks(&Path::new(ROOT).join("README.md"));
    let quick = readme
        .iter()
        .find(|b| b.lang() == "sh" && b.lines.iter().any(|l| l.starts_with("cargo test")))
        .expect("the quick start's block");
    let command = |prefix: &str| {
        quick
            .lines
            .iter()
            .find(|l| l.starts_with(prefix))
            .map_or_else(
                || panic!("{}: no `{prefix}` line", quick.at),
                |l| l.split('#').next().unwrap().trim().to_string(),
            )
    };
    let (main_job, test_command) = (command("cargo run"), command("cargo test"));
    assert_eq!(
        main_job,
        "cargo run --release -- solve puzzles/15-2blank.txt"
    );
    // CI runs the README's test command, nothing else.
    let ci = std::fs::read_to_string(Path::new(ROOT).join(".ci/run")).unwrap();
    assert!(
        ci.lines().any(|l| l.trim() == test_command),
        ".ci/run does not run the README's test command `{test_command}`"
    );
    // The main job: solved, a move count on the summary line, and moves that replay.
    let dir = sandbox("quick");
    let (code, text) = run(&as_sbp(&main_job), &dir);
    assert_eq!(code, 0, "{text}");
    let summary = text
        .lines()
        .find(|l| l.starts_with("solved: "))
        .expect(&text);
    let count: usize = summary["solved: ".len()..]
        .split(' ')
        .next()
        .and_then(|n| n.parse().ok())
        .expect(summary);
    let (code, json) = run(&format!("{} --format json", as_sbp(&main_job)), &dir);
    assert_eq!(code, 0, "{json}");
    let doc: serde_json::Value = serde_json::from_str(&json).expect(&json);
    assert_eq!(doc["status"], "solved");
    let puzzle = Puzzle::read_file(&Path::new(ROOT).join("puzzles/15-2blank.txt")).unwrap();
    let moves = common::json_moves(&puzzle, &doc["moves"]);
    assert_eq!(moves.len(), count);
    puzzle
        .verify(&moves)
        .expect("the main job's moves replay to the goal");
}

/// The README's library example, compiled and run here; the README's `rust` block must be
/// this function's body.
fn readme_library_example() {
    use sbp::puzzle::Puzzle;
    use sbp::{SolveOptions, Status, solve};

    // A 3×3 board: `.` is the blank; without a second block the goal is 1..8 with the blank last.
    let puzzle = Puzzle::parse("1 2 3\n4 . 5\n7 8 6\n", "example.txt").unwrap();
    let solution = solve(&puzzle, &SolveOptions::default());
    assert_eq!(solution.status, Status::Solved);
    // Replay the moves independently on the start board.
    puzzle.verify(&solution.moves).unwrap();
    assert!(solution.moves.len() >= solution.stats.lower_bound);
}

#[test]
fn readme_library_example_compiles_runs_and_matches_the_readme() {
    readme_library_example();
    let source = include_str!("docs_examples.rs");
    let start = source.find("fn readme_library_example() {").unwrap();
    let body: Vec<&str> = source[start..]
        .lines()
        .skip(1)
        .take_while(|l| *l != "}")
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    let readme = blocks(&Path::new(ROOT).join("README.md"));
    let example = readme
        .iter()
        .find(|b| b.lang() == "rust")
        .expect("a rust block");
    let shown: Vec<&str> = example
        .lines
        .iter()
        .map(|l| l.trim())
        .filter(|l| !l.is_empty())
        .collect();
    assert_eq!(
        shown, body,
        "README.md's library example differs from the tested one"
    );
    // The same solve through the library types the test imports at the top.
    let p = Puzzle::parse("1 2 3\n4 . 5\n7 8 6\n", "example.txt").unwrap();
    assert_eq!(solve(&p, &SolveOptions::default()).status, Status::Solved);
}

/// The matcher itself: a drift in a key number fails, a different time does not.
#[test]
fn the_matcher_compares_key_numbers_and_ignores_times() {
    let docs = "solved: 72 moves (completion 72: serialization 50, search 22) in 0.881 ms";
    let same = "solved: 72 moves (completion 72: serialization 50, search 22) in 12.5 ms";
    let drift = "solved: 72 moves (completion 72: serialization 60, search 12) in 0.881 ms";
    assert!(line_matches(docs, same, false));
    assert!(!line_matches(docs, drift, false));
    assert!(line_matches(
        "moves: 3U 1U ...",
        "moves: 3U 1U 13L 14D",
        false
    ));
    assert!(!line_matches(
        "moves: 3U 2U ...",
        "moves: 3U 1U 13L 14D",
        false
    ));
    assert!(line_matches(
        "first solution: 51.9 ms  soc 6949",
        "first solution: 3.2 ms  soc 6949",
        false
    ));
    assert!(line_matches(
        "move 6/668 · 1U · 1.6s · paused",
        "move 6/668 · 1U · 0.2s · paused",
        false
    ));
    assert!(!line_matches(
        "puzzles/x.txt: 4×4, 2 blanks",
        "puzzles/x.txt: 4×4, 3 blanks",
        false
    ));
    assert!(line_matches(
        r#"  "time_ms": 0.45,"#,
        r#"  "time_ms": 1.5,"#,
        false
    ));
    assert!(!line_matches(
        r#"  "moves": 72,"#,
        r#"  "moves": 73,"#,
        false
    ));
    assert!(line_matches(
        r#"    "6": 0.84902..."#,
        r#"    "6": 0.8490249336222415,"#,
        false
    ));
    assert!(!line_matches(
        r#"    "6": 0.84903..."#,
        r#"    "6": 0.8490249336222415,"#,
        false
    ));
    let lines = ["a 1", "b 2", "c 3"];
    let exp = |v: &[&str]| v.iter().map(|s| (*s).to_string()).collect::<Vec<_>>();
    assert!(lines_match(&exp(&["a 1", "...", "c 3"]), &lines, false));
    assert!(!lines_match(&exp(&["a 1", "c 3"]), &lines, false));
    assert!(lines_match(&exp(&["a 9", "b 9", "c 9"]), &lines, true));
    assert!(!lines_match(&exp(&["a 9", "c 9"]), &lines, true));
}
