//! `sbp graph field` end to end: the paper's numbers in JSON, and bad input failing with exit
//! code 2 and a message that names the line.

use crate::common;

use common::{sbp, temp_file};

#[test]
fn json_field_on_the_paper_graph() {
    let out = sbp(&[
        "graph",
        "field",
        "puzzles/graphs/masoud-fig5.txt",
        "--source",
        "1",
        "--target",
        "5",
        "--format",
        "json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let v = |l: &str| doc["potentials"][l].as_f64().unwrap();
    for (label, want) in [
        ("2", 0.74673),
        ("3", 0.33753),
        ("4", 0.70006),
        ("6", 0.84902),
        ("7", 0.41093),
    ] {
        assert!((v(label) - want).abs() < 5e-6, "V{label}");
    }
    let flows = doc["flows"].as_array().unwrap();
    assert_eq!(flows.len(), 10, "each edge once");
    assert!(flows.iter().all(|f| f["flow"].as_f64().unwrap() >= 0.0));
    let i35 = flows
        .iter()
        .find(|f| f["from"] == "3" && f["to"] == "5")
        .unwrap();
    assert!((i35["flow"].as_f64().unwrap() - 0.16877).abs() < 1e-5);
    let ceq = doc["equivalent_cost"].as_f64().unwrap();
    assert!((ceq - 1.0 / (0.09998 + 0.15098)).abs() < 1e-3);
}

#[test]
fn methods_agree_through_the_cli() {
    let run = |method: &str| {
        let out = sbp(&[
            "graph",
            "field",
            "puzzles/graphs/masoud-fig5.txt",
            "--source",
            "1",
            "--target",
            "5",
            "--format",
            "json",
            "--method",
            method,
        ]);
        assert!(out.status.success());
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()
    };
    let (a, b) = (run("cholesky"), run("gauss-seidel"));
    for label in ["1", "2", "3", "4", "5", "6", "7"] {
        let d = a["potentials"][label].as_f64().unwrap() - b["potentials"][label].as_f64().unwrap();
        assert!(d.abs() < 1e-9);
    }
}

/// Runs `graph field` on `contents` and returns the stderr of a run that must exit with 2.
fn bad_input(name: &str, contents: &str, source: &str, target: &str) -> String {
    let path = temp_file(name, contents);
    let out = sbp(&[
        "graph",
        "field",
        path.to_str().unwrap(),
        "--source",
        source,
        "--target",
        target,
    ]);
    assert_eq!(out.status.code(), Some(2), "exit code for {name}");
    assert!(out.stdout.is_empty(), "nothing on stdout for {name}");
    String::from_utf8(out.stderr).unwrap()
}

#[test]
fn bad_input_exits_2_naming_the_line() {
    let e = bad_input("truncated.txt", "a b 1\nb c\n", "a", "c");
    assert!(
        e.contains("truncated.txt:2:4:") && e.contains("truncated"),
        "{e}"
    );
    let e = bad_input("badnum.txt", "a b 1\nb c one\n", "a", "c");
    assert!(
        e.contains("badnum.txt:2:5:") && e.contains("not a number"),
        "{e}"
    );
    let e = bad_input("negative.txt", "a b -1\n", "a", "b");
    assert!(
        e.contains("negative.txt:1:5:") && e.contains("positive"),
        "{e}"
    );
    let e = bad_input("empty.txt", "", "a", "b");
    assert!(e.contains("empty.txt:1:1:") && e.contains("empty"), "{e}");
    let e = bad_input("unknown.txt", "a b 1\n", "a", "zz");
    assert!(e.contains("unknown target vertex `zz`"), "{e}");
    let e = bad_input("floating.txt", "a b 1\nc d 1\n", "a", "b");
    assert!(
        e.contains("`c`") && e.contains("neither source nor target"),
        "{e}"
    );
    let e = bad_input("apart.txt", "a b 1\nc d 1\n", "a", "c");
    assert!(e.contains("not connected"), "{e}");
    let e = bad_input("bad.gr", "p sp 2 1\na 1 x 3\n", "1", "2");
    assert!(e.contains("bad.gr:2:5:"), "{e}");
    let missing = bad_input("same.txt", "a b 1\n", "a", "a");
    assert!(missing.contains("same vertex"), "{missing}");
}

#[test]
fn missing_file_exits_2() {
    let out = sbp(&[
        "graph",
        "field",
        "no/such/file.txt",
        "--source",
        "a",
        "--target",
        "b",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no/such/file.txt"));
}
