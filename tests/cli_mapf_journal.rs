//! `sbp batch mapf` stops, resumes and shards as `sbp batch` does: SIGINT and SIGTERM leave a
//! journal whose records `--resume` keeps (refusing other arguments), and the shards of a run
//! together hold exactly its records.

use crate::common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{sbp, temp_path};
use nix::sys::signal::{Signal, kill};
use nix::unistd::Pid;
use serde_json::Value;

const SCEN: &str = "data/maps/scen";

/// A sweep of 5 scenarios (on two maps) × 3 agent counts × 2 guides = 30 runs.
fn args(out: &Path, extra: &[&str]) -> Vec<String> {
    let mut v: Vec<String> = [
        "batch",
        "mapf",
        "--scen",
        &format!("{SCEN}/empty-32-32-random-1.scen,{SCEN}/empty-32-32-random-2.scen,{SCEN}/empty-32-32-random-3.scen,{SCEN}/random-32-32-10-random-1.scen,{SCEN}/random-32-32-10-random-2.scen"),
        "--agents",
        "20,40,60",
        "--guide",
        "distance,field-all",
        "--time-limit",
        "2",
        "--format",
        "jsonl",
        "--out",
        out.to_str().unwrap(),
    ]
    .map(String::from)
    .to_vec();
    v.extend(extra.iter().map(|s| (*s).to_string()));
    v
}

const RUNS: usize = 5 * 3 * 2;

fn journal_of(out: &Path) -> PathBuf {
    PathBuf::from(format!("{}.partial.jsonl", out.display()))
}

/// Records by index, with their times (equal times: the record was kept, not rerun).
fn records(path: &Path) -> BTreeMap<u64, (String, f64)> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with("{\"sbp_journal\""))
        .filter_map(|l| serde_json::from_str::<Value>(l).ok())
        .map(|r| {
            (
                r["index"].as_u64().unwrap(),
                (
                    format!("{} {} {}", r["scen"], r["agents"], r["guide"]),
                    r["time_ms"].as_f64().unwrap_or(-1.0),
                ),
            )
        })
        .collect()
}

fn record_lines(path: &Path) -> usize {
    std::fs::read_to_string(path).map_or(0, |t| {
        t.lines()
            .filter(|l| !l.starts_with("{\"sbp_journal\""))
            .count()
    })
}

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn run(a: &[String]) -> std::process::Output {
    sbp(&a.iter().map(String::as_str).collect::<Vec<_>>())
}

/// Kill with `signal` once `at` records are in the journal, then resume.
fn interrupt_and_resume(name: &str, signal: Signal, at: usize) {
    let out = temp_path(name);
    let journal = journal_of(&out);
    let _ = std::fs::remove_file(&journal);
    let _ = std::fs::remove_file(&out);
    let mut child = Command::new(env!("CARGO_BIN_EXE_sbp"))
        .args(args(&out, &[]))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let started = Instant::now();
    while !journal.exists() || record_lines(&journal) < at {
        assert!(started.elapsed() < Duration::from_secs(300), "no records");
        assert!(child.try_wait().unwrap().is_none(), "{name}: ended early");
        std::thread::sleep(Duration::from_millis(5));
    }
    kill(Pid::from_raw(child.id() as i32), signal).unwrap();
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(128 + signal as i32), "{name}");
    assert!(!out.exists(), "{name}: no output from an interrupted run");
    let text = std::fs::read_to_string(&journal).unwrap();
    assert!(text.ends_with('\n'), "{name}: the signal finished the line");
    let kept = records(&journal);
    assert!(kept.len() >= at, "{name}");
    // Other arguments: refused, the journal kept.
    let other = run(&args(&out, &["--seed", "5", "--resume"]));
    assert_eq!(other.status.code(), Some(2), "{name}: {}", stderr(&other));
    assert!(
        stderr(&other).contains("seed: 0 there, 5 now"),
        "{}",
        stderr(&other)
    );
    assert_eq!(std::fs::read_to_string(&journal).unwrap(), text);
    // Without --resume: refused too (never truncated).
    let fresh = run(&args(&out, &[]));
    assert_eq!(fresh.status.code(), Some(2), "{name}: {}", stderr(&fresh));
    // The same arguments (more jobs is fine): complete, earlier records kept as they were.
    let resumed = run(&args(&out, &["--resume", "--jobs", "2"]));
    assert!(resumed.status.success(), "{name}: {}", stderr(&resumed));
    let all = records(&out);
    assert_eq!(all.len(), RUNS, "{name}");
    assert_eq!(
        std::fs::read_to_string(&out).unwrap().lines().count(),
        RUNS,
        "{name}: each run once"
    );
    for (index, rec) in &kept {
        assert_eq!(all.get(index), Some(rec), "{name}: run {index} was rerun");
    }
    assert!(
        !journal.exists(),
        "{name}: the journal is removed once complete"
    );
}

#[test]
fn batch_mapf_sigint_then_resume() {
    interrupt_and_resume("mapf-int.jsonl", Signal::SIGINT, 3);
}

#[test]
fn batch_mapf_sigterm_then_resume() {
    interrupt_and_resume("mapf-term.jsonl", Signal::SIGTERM, 1);
}

#[test]
fn batch_mapf_shards_together_hold_the_whole_run() {
    let whole = temp_path("mapf-whole.jsonl");
    let _ = std::fs::remove_file(journal_of(&whole));
    let all = run(&args(&whole, &[]));
    assert!(all.status.success(), "{}", stderr(&all));
    let want: BTreeMap<u64, String> = records(&whole).into_iter().map(|(k, v)| (k, v.0)).collect();
    assert_eq!(want.len(), RUNS);
    let mut got = BTreeMap::new();
    let mut files = Vec::new();
    for i in 1..=3 {
        let out = temp_path(&format!("mapf-shard-{i}.jsonl"));
        let _ = std::fs::remove_file(journal_of(&out));
        let shard = format!("{i}/3");
        let o = run(&args(&out, &["--shard", &shard]));
        assert!(o.status.success(), "{}", stderr(&o));
        for (k, v) in records(&out) {
            assert_eq!(k % 3, (i - 1) as u64, "shard {shard} ran {k}");
            assert!(got.insert(k, v.0).is_none(), "run {k} in two shards");
        }
        files.push(out);
    }
    assert_eq!(got, want);
    // The merged shards give the whole run's table (timings aside: compare the counts).
    let list = files
        .iter()
        .map(|f| f.to_str().unwrap().to_string())
        .collect::<Vec<_>>()
        .join(",");
    let merged = sbp(&["batch", "mapf", "--merge", &list, "--format", "csv"]);
    assert!(merged.status.success(), "{}", stderr(&merged));
    let whole_csv = sbp(&[
        "batch",
        "mapf",
        "--merge",
        whole.to_str().unwrap(),
        "--format",
        "csv",
    ]);
    let counts = |o: &std::process::Output| -> Vec<String> {
        String::from_utf8_lossy(&o.stdout)
            .lines()
            .map(|l| l.split(',').take(7).collect::<Vec<_>>().join(","))
            .collect()
    };
    assert_eq!(counts(&merged), counts(&whole_csv));
}
