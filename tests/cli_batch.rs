//! `sbp batch`: success statistics, determinism across job counts, sharding and merging,
//! streaming output and the Korf input.

use crate::common;

use common::{sbp, temp_path as tmp};
use std::path::PathBuf;
use std::process::{Command, Output};

use serde_json::Value;

fn json(out: &Output) -> Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// The statistics without the timing fields, which are the only ones that differ between runs.
fn without_times(results: &Value) -> Value {
    let mut r = results.clone();
    for g in r.as_array_mut().unwrap() {
        let g = g.as_object_mut().unwrap();
        g.remove("time_ms_mean");
        g.remove("time_ms_p95");
    }
    r
}

const RUN: [&str; 11] = [
    "batch",
    "--size",
    "4x4",
    "--blanks",
    "2",
    "--count",
    "1000",
    "--seed",
    "7",
    "--planner",
    "hybrid",
];

#[test]
fn hybrid_succeeds_on_1000_two_blank_boards_the_same_with_any_job_count() {
    let one = json(&sbp(
        &[&RUN[..], &["--format", "json", "--jobs", "1"]].concat()
    ));
    let two = json(&sbp(
        &[&RUN[..], &["--format", "json", "--jobs", "2"]].concat()
    ));
    let r = &one["results"][0];
    assert_eq!(r["instances"], 1000);
    assert_eq!(r["solved"], 1000);
    assert_eq!(r["success_rate"], 1.0);
    assert_eq!(r["rows"], 4);
    assert_eq!(r["planner"], "hybrid");
    assert!(r["moves_over_manhattan"].as_f64().unwrap() >= 1.0);
    assert_eq!(
        without_times(&one["results"]),
        without_times(&two["results"])
    );
}

#[test]
fn merged_shards_give_the_unsharded_statistics() {
    let base = [
        "batch",
        "--size",
        "3x3,4x4",
        "--blanks",
        "1,2",
        "--count",
        "30",
        "--seed",
        "5",
        "--planner",
        "field,hybrid",
    ];
    let whole = json(&sbp(&[&base[..], &["--format", "json"]].concat()));
    let mut files = Vec::new();
    for i in 1..=3 {
        let path = tmp(&format!("shard-{i}.jsonl"));
        let shard = format!("{i}/3");
        let out = sbp(&[
            &base[..],
            &[
                "--format",
                "jsonl",
                "--shard",
                &shard,
                "--out",
                path.to_str().unwrap(),
            ],
        ]
        .concat());
        assert!(out.status.success());
        assert!(
            out.stdout.is_empty(),
            "jsonl to --out writes nothing to stdout"
        );
        files.push(path.to_str().unwrap().to_string());
    }
    let lines: usize = files
        .iter()
        .map(|f| std::fs::read_to_string(f).unwrap().lines().count())
        .sum();
    assert_eq!(lines, 4 * 30 * 2, "every instance and planner once");
    let merged = json(&sbp(&[
        &["batch", "merge"][..],
        &files.iter().map(String::as_str).collect::<Vec<_>>(),
        &["--format", "json"],
    ]
    .concat()));
    assert_eq!(
        without_times(&merged["results"]),
        without_times(&whole["results"])
    );
    // The per-instance records are the same too, whatever the shard and job count.
    let jsonl = sbp(&[&base[..], &["--format", "jsonl", "--jobs", "2"]].concat());
    let mut a: Vec<Value> = String::from_utf8(jsonl.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let mut b: Vec<Value> = files
        .iter()
        .flat_map(|f| {
            std::fs::read_to_string(f)
                .unwrap()
                .lines()
                .map(|l| serde_json::from_str(l).unwrap())
                .collect::<Vec<Value>>()
        })
        .collect();
    for v in a.iter_mut().chain(b.iter_mut()) {
        v.as_object_mut().unwrap().remove("time_ms");
    }
    let key = |v: &Value| {
        (
            v["index"].as_u64().unwrap(),
            v["planner"].as_str().unwrap().to_string(),
        )
    };
    a.sort_by_key(key);
    b.sort_by_key(key);
    assert_eq!(a, b);
}

#[test]
fn output_files_are_complete_and_formats_parse() {
    let out_json = tmp("stats.json");
    let out = sbp(&[
        "batch",
        "--size",
        "3x3",
        "--count",
        "20",
        "--format",
        "json",
        "--out",
        out_json.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&out_json).unwrap()).unwrap();
    assert_eq!(doc["config"]["count"], 20);
    assert!(
        !PathBuf::from(format!("{}.partial.jsonl", out_json.display())).exists(),
        "journal removed"
    );
    let out = sbp(&["batch", "--size", "3x3", "--count", "20", "--format", "csv"]);
    let text = String::from_utf8(out.stdout).unwrap();
    let mut rdr = csv::Reader::from_reader(text.as_bytes());
    let rows: Vec<csv::StringRecord> = rdr.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 1);
    assert_eq!(&rows[0][6], "20");
    let out = sbp(&["batch", "--size", "3x3", "--count", "5"]);
    let table = String::from_utf8(out.stdout).unwrap();
    assert!(table.lines().next().unwrap().starts_with("size"));
    assert!(table.contains("100.0%"));
}

#[test]
fn a_truncated_last_record_is_skipped_on_merge() {
    let path = tmp("cut.jsonl");
    let out = sbp(&[
        "batch", "--size", "3x3", "--count", "4", "--format", "jsonl",
    ]);
    let mut text = String::from_utf8(out.stdout).unwrap();
    let cut = text.len() - 20;
    text.truncate(cut);
    std::fs::write(&path, &text).unwrap();
    let doc = json(&sbp(&[
        "batch",
        "merge",
        path.to_str().unwrap(),
        "--format",
        "json",
    ]));
    assert_eq!(doc["results"][0]["instances"], 3);
    std::fs::write(&path, "{\"index\": 1}\n{}\n").unwrap();
    let out = sbp(&["batch", "merge", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cut.jsonl:1:"));
}

#[test]
fn korf_input_carries_the_optimal_lengths() {
    let doc = json(&sbp(&[
        "batch",
        "--input",
        "data/korf100.txt",
        "--count",
        "10",
        "--format",
        "json",
    ]));
    let r = &doc["results"][0];
    assert_eq!(r["instances"], 10);
    assert_eq!(r["blanks"], 1);
    assert_eq!(r["success_rate"], 1.0);
    assert!(r["moves_over_optimal"].as_f64().unwrap() >= 1.0);
    let out = sbp(&[
        "batch",
        "--input",
        "data/korf100.txt",
        "--count",
        "2",
        "--format",
        "jsonl",
    ]);
    // Records stream in the order they finish: find instance 1's.
    let first: Value = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str::<Value>(l).unwrap())
        .find(|r| r["source"] == "korf:1")
        .expect("a record of instance 1");
    assert_eq!(first["optimal"], 57);
}

#[test]
fn bad_arguments_exit_2() {
    for args in [
        &["batch", "--size", "4y4"][..],
        &["batch", "--shard", "4/3"],
        &["batch", "--crf-weight", "-1"],
        &["batch", "--blanks", "17"],
        &["batch", "--planner", "magic"],
        &["batch", "--input", "no/such/dir.txt"],
        &["batch", "merge"],
    ] {
        assert_eq!(sbp(args).status.code(), Some(2), "{args:?}");
    }
}

#[test]
fn an_interrupted_batch_keeps_every_finished_record() {
    let journal_out = tmp("interrupted.json");
    let journal = PathBuf::from(format!("{}.partial.jsonl", journal_out.display()));
    let _ = std::fs::remove_file(&journal_out);
    let _ = std::fs::remove_file(&journal);
    let mut child = Command::new(env!("CARGO_BIN_EXE_sbp"))
        .args([
            "batch",
            "--size",
            "4x4",
            "--blanks",
            "1",
            "--count",
            "100000",
            "--planner",
            "field",
            "--jobs",
            "2",
        ])
        .args(["--format", "json", "--out", journal_out.to_str().unwrap()])
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    // The argument line and three records.
    while std::fs::read_to_string(&journal).map_or(0, |t| t.lines().count()) < 4 {
        assert!(started.elapsed().as_secs() < 60, "no records appeared");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    nix::sys::signal::kill(
        nix::unistd::Pid::from_raw(child.id() as i32),
        nix::sys::signal::Signal::SIGINT,
    )
    .unwrap();
    let exit = child.wait().unwrap();
    assert!(!exit.success(), "interrupted");
    assert!(!journal_out.exists(), "no half-written result file");
    let text = std::fs::read_to_string(&journal).unwrap();
    // The first line records the batch's arguments (for --resume), not a run.
    assert!(text.starts_with("{\"sbp_journal\""), "{text}");
    let complete = text
        .lines()
        .skip(1)
        .filter(|l| serde_json::from_str::<Value>(l).is_ok())
        .count();
    let lines = text.lines().count() - 1;
    assert!(
        complete >= 3 && complete + 1 >= lines,
        "{complete} of {lines} lines complete"
    );
    // The journal merges like any record file.
    let doc = json(&sbp(&[
        "batch",
        "merge",
        journal.to_str().unwrap(),
        "--format",
        "json",
    ]));
    assert_eq!(
        doc["results"][0]["instances"].as_u64().unwrap() as usize,
        complete
    );
}

#[test]
fn walled_batches_solve_everything_and_count_walls() {
    let out = sbp(&[
        "batch", "--size", "4-5x4-5", "--blanks", "1,25%", "--walls", "0,20%", "--count", "3",
        "--format", "json", "--plan",
    ]);
    let doc = json(&out);
    let results = doc["results"].as_array().unwrap();
    let total: u64 = results
        .iter()
        .map(|r| r["instances"].as_u64().unwrap())
        .sum();
    assert_eq!(total, 4 * 2 * 2 * 3);
    for r in results {
        assert_eq!(r["failed"], 0, "{r}");
        assert_eq!(r["unsolvable"], 0, "{r}");
        assert!(r["makespan_mean"].is_number());
    }
    assert!(results.iter().any(|r| r["walls"].as_u64().unwrap() > 0));
    assert!(sbp(&["batch", "--walls", "200%"]).status.code() == Some(2));
}
