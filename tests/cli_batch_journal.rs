//! Batches that stop, resume and never lose work: the input-format rule, a closed pipe or a
//! failed write stopping the run, kills by SIGINT, SIGTERM and SIGKILL at any moment followed
//! by `--resume`, and merges that count each run once.

use crate::common;

use std::collections::BTreeMap;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use common::{sbp, temp_path};
use nix::sys::signal::{Signal, kill};
use nix::unistd::Pid;
use serde_json::Value;

const BATCH: [&str; 12] = [
    "batch",
    "--size",
    "3x3,4x4",
    "--blanks",
    "1,2",
    "--count",
    "40",
    "--planner",
    "field",
    "--seed",
    "3",
    "--jobs",
];

fn batch(out: &Path, extra: &[&str]) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_sbp"));
    cmd.args(BATCH)
        .arg("2")
        .args(["--format", "jsonl", "--out", out.to_str().unwrap()])
        .args(extra)
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    cmd
}

fn journal_of(out: &Path) -> PathBuf {
    PathBuf::from(format!("{}.partial.jsonl", out.display()))
}

/// Record lines of a jsonl file (a journal's first line records its arguments, not a run).
fn lines(path: &Path) -> usize {
    std::fs::read_to_string(path).map_or(0, |t| {
        t.lines()
            .filter(|l| !l.starts_with("{\"sbp_journal\""))
            .count()
    })
}

/// Records of a jsonl file by key (source, planner), with their times (which differ between
/// runs, so an equal time means the record was kept, not recomputed); a journal's argument
/// line is not a record.
fn records(path: &Path) -> BTreeMap<(String, String), f64> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .filter(|l| !l.starts_with("{\"sbp_journal\""))
        .filter_map(|l| serde_json::from_str::<Value>(l).ok())
        .map(|r| {
            (
                (
                    r["source"].as_str().unwrap().to_string(),
                    r["planner"].as_str().unwrap().to_string(),
                ),
                r["time_ms"].as_f64().unwrap(),
            )
        })
        .collect()
}

fn wait_for(child: &mut Child, journal: &Path, at_least: usize) {
    let started = Instant::now();
    while !journal.exists() || lines(journal) < at_least {
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "no records appeared"
        );
        assert!(child.try_wait().unwrap().is_none(), "the batch ended early");
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Kill with `signal` once `records` have been written (0: at once), check what is left,
/// resume, and check the resumed run kept every earlier record and completed the batch.
fn kill_and_resume(name: &str, signal: Signal, records_before: usize) {
    let out = temp_path(name);
    let journal = journal_of(&out);
    let _ = std::fs::remove_file(&journal);
    std::fs::write(&out, "previous\n").unwrap();
    let mut child = batch(&out, &[]).spawn().unwrap();
    // The journal appears once signals are watched; 0 records: kill right then.
    wait_for(&mut child, &journal, records_before);
    kill(Pid::from_raw(child.id() as i32), signal).unwrap();
    let status = child.wait().unwrap();
    match signal {
        Signal::SIGINT => assert_eq!(status.code(), Some(130), "{name}"),
        Signal::SIGTERM => assert_eq!(status.code(), Some(143), "{name}"),
        _ => assert!(status.code().is_none(), "{name}: killed by the signal"),
    }
    assert_eq!(
        std::fs::read_to_string(&out).unwrap(),
        "previous\n",
        "{name}: the previous output is untouched"
    );
    let kept = if journal.exists() {
        records(&journal)
    } else {
        BTreeMap::new()
    };
    if signal != Signal::SIGKILL && journal.exists() {
        let text = std::fs::read_to_string(&journal).unwrap();
        assert!(
            text.is_empty() || text.ends_with('\n'),
            "{name}: a signal finishes the journal line"
        );
    }
    assert!(
        kept.len() >= records_before,
        "{name}: finished records are kept"
    );
    let resumed = batch(&out, &["--resume"]).output().unwrap();
    assert!(
        resumed.status.success(),
        "{name}: {}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    let all = records(&out);
    assert_eq!(
        all.len(),
        4 * 40,
        "{name}: the resumed run completes the batch"
    );
    for (key, time) in &kept {
        assert_eq!(all.get(key), Some(time), "{name}: {key:?} was rerun");
    }
    assert!(
        !journal.exists(),
        "{name}: the journal is removed once complete"
    );
}

#[test]
fn sigint_at_once_and_midway_then_resume() {
    kill_and_resume("kill-int-0.jsonl", Signal::SIGINT, 0);
    kill_and_resume("kill-int-5.jsonl", Signal::SIGINT, 5);
}

#[test]
fn sigterm_midway_then_resume() {
    kill_and_resume("kill-term-1.jsonl", Signal::SIGTERM, 1);
    kill_and_resume("kill-term-40.jsonl", Signal::SIGTERM, 40);
}

#[test]
fn sigkill_midway_then_resume() {
    kill_and_resume("kill-kill-2.jsonl", Signal::SIGKILL, 2);
    kill_and_resume("kill-kill-30.jsonl", Signal::SIGKILL, 30);
}

#[test]
fn a_journal_is_never_truncated_and_resume_skips_what_it_holds() {
    let out = temp_path("keep.json");
    let journal = journal_of(&out);
    let _ = std::fs::remove_file(&out);
    // An earlier, interrupted run's journal: records of 3x3 instances, and a line cut short.
    let full = sbp(&[
        "batch",
        "--size",
        "3x3",
        "--blanks",
        "1",
        "--count",
        "6",
        "--seed",
        "3",
        "--planner",
        "field",
        "--format",
        "jsonl",
    ]);
    let text = String::from_utf8(full.stdout).unwrap();
    let first: Vec<&str> = text.lines().take(4).collect();
    let journal_text = format!(
        "{}\n{}",
        first.join("\n"),
        &text.lines().nth(4).unwrap()[..30]
    );
    std::fs::write(&journal, &journal_text).unwrap();
    let args = [
        "batch",
        "--size",
        "3x3",
        "--blanks",
        "1",
        "--count",
        "6",
        "--seed",
        "3",
        "--planner",
        "field",
        "--format",
        "json",
        "--out",
    ];
    let refused = sbp(&[&args[..], &[out.to_str().unwrap()]].concat());
    assert_eq!(refused.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("--resume"));
    assert_eq!(
        std::fs::read_to_string(&journal).unwrap(),
        journal_text,
        "kept as it was"
    );
    let resumed = sbp(&[&args[..], &[out.to_str().unwrap(), "--resume"]].concat());
    assert!(
        resumed.status.success(),
        "{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(doc["results"][0]["instances"], 6);
}

#[test]
fn merge_counts_each_run_once() {
    let path = temp_path("dup.jsonl");
    let out = sbp(&[
        "batch",
        "--size",
        "3x3",
        "--count",
        "5",
        "--format",
        "jsonl",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let p = path.to_str().unwrap();
    let merged = sbp(&["batch", "merge", p, p, "--format", "json"]);
    assert!(merged.status.success());
    let doc: Value = serde_json::from_slice(&merged.stdout).unwrap();
    assert_eq!(doc["results"][0]["instances"], 5, "not 10");
    assert_eq!(doc["config"]["duplicates_dropped"], 5);
    assert!(String::from_utf8_lossy(&merged.stderr).contains("duplicate"));
}

#[test]
fn a_closed_pipe_stops_the_batch_within_a_second() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_sbp"))
        .args([
            "batch", "--size", "4x4", "--count", "100000", "--format", "jsonl", "--jobs", "2",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut reader = BufReader::new(child.stdout.take().unwrap());
    let mut line = String::new();
    reader.read_line(&mut line).unwrap();
    assert!(serde_json::from_str::<Value>(&line).is_ok());
    drop(reader); // `| head -1`
    let closed = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        assert!(closed.elapsed() < Duration::from_secs(5), "still running");
        std::thread::sleep(Duration::from_millis(10));
    };
    let took = closed.elapsed();
    assert_eq!(status.code(), Some(0), "a closed pipe is a normal end");
    assert!(took < Duration::from_secs(1), "stopped after {took:?}");
}

#[test]
fn a_failed_write_stops_the_batch_with_exit_2() {
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let started = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_sbp"))
        .args([
            "batch", "--size", "4x4", "--count", "100000", "--format", "jsonl",
        ])
        .stdout(Stdio::from(full))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(
        started.elapsed() < Duration::from_secs(10),
        "stopped at the first write"
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("cannot write the records to standard output"),
        "{err}"
    );
}

#[test]
fn puzzle_files_with_three_integer_rows_are_not_korf() {
    for file in ["puzzles/8-1blank.txt", "puzzles/walls-ring.txt"] {
        let out = sbp(&["batch", "--input", file, "--format", "json"]);
        assert!(
            out.status.success(),
            "{file}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(doc["results"][0]["instances"], 1, "{file}");
    }
    let forced = sbp(&[
        "batch",
        "--input",
        "puzzles/8-1blank.txt",
        "--input-format",
        "korf",
    ]);
    assert_eq!(forced.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&forced.stderr).contains("8-1blank.txt:"));
    let korf = sbp(&[
        "batch",
        "--input",
        "data/korf100.txt",
        "--count",
        "2",
        "--format",
        "json",
    ]);
    assert!(korf.status.success());
    let doc: Value = serde_json::from_slice(&korf.stdout).unwrap();
    assert_eq!(doc["results"][0]["instances"], 2);
}

#[test]
fn a_per_instance_time_limit_bounds_each_solve() {
    let started = Instant::now();
    let out = sbp(&[
        "batch",
        "--size",
        "10x10",
        "--blanks",
        "1",
        "--count",
        "3",
        "--planner",
        "field",
        "--jobs",
        "1",
        "--time-limit",
        "0.3",
        "--format",
        "jsonl",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        started.elapsed() < Duration::from_secs(120),
        "took {:?}",
        started.elapsed()
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let records: Vec<Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(records.len(), 3);
    for r in &records {
        assert!(r["time_ms"].as_f64().unwrap() < 3000.0, "{r}");
        if r["status"] == "failed" {
            assert_eq!(r["failure"]["kind"], "gave_up", "{r}");
            assert!(r["reason"].as_str().unwrap().contains("time limit"), "{r}");
        }
    }
}
