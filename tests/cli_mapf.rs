//! `sbp mapf` and `sbp batch mapf` end to end: exit codes, plan files (written atomically,
//! checked here by an independent parser and checker), `--check`, JSON, errors.

use crate::common;
use crate::mapf_check;

use common::{sbp, temp_file, temp_path};
use mapf_check::{check_plan, parse_plan_lines};
use sbp::puzzle::movingai::{read_map_file, read_scen_file};

const MAP: &str = "data/maps/random-32-32-10.map";
const SCEN: &str = "data/maps/scen/random-32-32-10-random-1.scen";

fn stdout(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn solves_writes_a_plan_file_and_checks_it() {
    let out = temp_path("mapf-plan-60.txt");
    for guide in ["field-all", "field", "distance", "ceq"] {
        let o = sbp(&[
            "mapf",
            MAP,
            "--scen",
            SCEN,
            "--agents",
            "60",
            "--guide",
            guide,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(0), "{guide}: {}", stderr(&o));
        assert!(stdout(&o).contains("status: solved"), "{}", stdout(&o));
        let text = std::fs::read_to_string(&out).unwrap();
        assert!(
            text.starts_with("agents=60\nmap_file=random-32-32-10.map\n"),
            "{text}"
        );
        assert!(text.contains(&format!("solver=sbp-lacam-{guide}\n")));
        assert!(text.contains("solved=1\n"));
        // Independent check of the written plan.
        let map = read_map_file(MAP.as_ref()).unwrap();
        let agents = read_scen_file(SCEN.as_ref())
            .unwrap()
            .agents(&map, 60)
            .unwrap();
        let plan = parse_plan_lines(&text, map.cols());
        check_plan(&map, &agents, &plan, true);
        let soc_line = text.lines().find(|l| l.starts_with("soc=")).unwrap();
        let soc: usize = soc_line[4..].parse().unwrap();
        assert_eq!(soc, plan.plan_costs(&agents.goals).soc);
        // And `--check` accepts it.
        let c = sbp(&[
            "mapf",
            MAP,
            "--scen",
            SCEN,
            "--check",
            out.to_str().unwrap(),
        ]);
        assert_eq!(c.status.code(), Some(0), "{}", stdout(&c));
        assert!(stdout(&c).starts_with("valid: 60 agents"), "{}", stdout(&c));
    }
}

#[test]
fn check_names_the_first_conflict() {
    let out = temp_path("mapf-plan-conflict.txt");
    let o = sbp(&[
        "mapf",
        MAP,
        "--scen",
        SCEN,
        "--agents",
        "30",
        "--guide",
        "distance",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0));
    let text = std::fs::read_to_string(&out).unwrap();
    // Put agent 1 on agent 0's cell at step 1: a vertex conflict (or a jump).
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let k = lines.iter().position(|l| l.starts_with("1:")).unwrap();
    let tuples: Vec<&str> = lines[k][2..].split("),").collect();
    let mut edited = tuples.clone();
    edited[1] = tuples[0];
    lines[k] = format!("1:{}", edited.join("),"));
    let bad = temp_file("mapf-plan-bad.txt", &(lines.join("\n") + "\n"));
    let c = sbp(&[
        "mapf",
        MAP,
        "--scen",
        SCEN,
        "--check",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(c.status.code(), Some(1), "{}", stdout(&c));
    let s = stdout(&c);
    assert!(s.starts_with("invalid: step 1: agent"), "{s}");
    let j = sbp(&[
        "mapf",
        MAP,
        "--scen",
        SCEN,
        "--check",
        bad.to_str().unwrap(),
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&j.stdout).unwrap();
    assert_eq!(v["valid"], false);
    assert!(v["error"].as_str().unwrap().contains("step 1"));
    // A plan for fewer agents than asked for is named as such: not a plan for this instance
    // (invalid, exit 1), as `tests/regressions.rs` holds `--agents` to the plan's header.
    let c = sbp(&[
        "mapf",
        MAP,
        "--scen",
        SCEN,
        "--agents",
        "31",
        "--check",
        out.to_str().unwrap(),
    ]);
    assert_eq!(c.status.code(), Some(1));
    assert!(
        stdout(&c).contains("lists 30 agents, the instance has 31"),
        "{}",
        stdout(&c)
    );
}

#[test]
fn json_carries_plan_costs_bounds_and_ratios() {
    let o = sbp(&[
        "mapf",
        MAP,
        "--scen",
        SCEN,
        "--agents",
        "40",
        "--guide",
        "distance",
        "--format",
        "json",
        "--no-rotations",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["status"], "solved");
    assert_eq!(v["rotations"], false);
    let (soc, lb) = (v["soc"].as_u64().unwrap(), v["soc_lb"].as_u64().unwrap());
    assert!(soc >= lb && lb > 0);
    let ratio = v["soc_over_lb"].as_f64().unwrap();
    assert!((ratio - soc as f64 / lb as f64).abs() < 1e-12);
    assert!(v["makespan"].as_u64().unwrap() >= v["makespan_lb"].as_u64().unwrap());
    assert!(v["first"]["time_ms"].as_f64().unwrap() > 0.0);
    // The plan: one list of [x, y] per step, checked independently (no rotations).
    let map = read_map_file(MAP.as_ref()).unwrap();
    let agents = read_scen_file(SCEN.as_ref())
        .unwrap()
        .agents(&map, 40)
        .unwrap();
    let steps: Vec<Vec<u32>> = v["plan"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            s.as_array()
                .unwrap()
                .iter()
                .map(|p| {
                    ((p[1].as_u64().unwrap() as usize) * map.cols()
                        + p[0].as_u64().unwrap() as usize) as u32
                })
                .collect()
        })
        .collect();
    check_plan(&map, &agents, &sbp::mapf::Plan { steps }, false);
}

#[test]
fn unsolvable_instances_exit_3_and_bad_input_exits_2() {
    let map = temp_file(
        "mapf-corridor.map",
        "type octile\nheight 1\nwidth 4\nmap\n....\n",
    );
    let scen = temp_file(
        "mapf-corridor.scen",
        "version 1\n0\tc.map\t4\t1\t0\t0\t3\t0\t3\n0\tc.map\t4\t1\t3\t0\t0\t0\t3\n",
    );
    let (m, s) = (map.to_str().unwrap(), scen.to_str().unwrap());
    let o = sbp(&["mapf", m, "--scen", s]);
    assert_eq!(o.status.code(), Some(3), "{}", stdout(&o));
    assert!(stdout(&o).contains("status: unsolvable"));
    let out = temp_path("mapf-unsolvable-plan.txt");
    let o = sbp(&["mapf", m, "--scen", s, "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(3));
    assert!(
        std::fs::read_to_string(&out)
            .unwrap()
            .contains("solved=0\n")
    );
    // Bad input.
    let o = sbp(&["mapf", "no-such.map", "--scen", s]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("no-such.map"), "{}", stderr(&o));
    let bad = temp_file(
        "mapf-bad.scen",
        "version 1\n0\tc.map\t4\t1\t0\tx\t3\t0\t3\n",
    );
    let o = sbp(&["mapf", m, "--scen", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("mapf-bad.scen:2:"), "{}", stderr(&o));
    let o = sbp(&["mapf", m, "--scen", s, "--agents", "0"]);
    assert_eq!(o.status.code(), Some(2));
    let o = sbp(&["mapf", m, "--scen", s, "--agents", "3"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("3 agents asked for, but the scenario has 2"));
    let o = sbp(&["mapf", m, "--scen", s, "--time-limit", "-1"]);
    assert_eq!(o.status.code(), Some(2));
    let garbage = temp_file(
        "mapf-garbage-plan.txt",
        "agents=2\nsolution=\n0:(0,0),(9,x),\n",
    );
    let o = sbp(&["mapf", m, "--scen", s, "--check", garbage.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("mapf-garbage-plan.txt:3:"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn batch_mapf_reports_groups_in_every_format() {
    let scen = "data/maps/scen/empty-32-32-random-1.scen,data/maps/scen/empty-32-32-random-2.scen";
    let o = sbp(&[
        "batch",
        "mapf",
        "--scen",
        scen,
        "--agents",
        "20,40",
        "--guide",
        "field-all,distance",
        "--time-limit",
        "5",
        "--format",
        "json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let results = v["results"].as_array().unwrap();
    assert_eq!(results.len(), 4);
    for g in results {
        assert_eq!(g["map"], "empty-32-32.map");
        assert_eq!(g["instances"], 2);
        assert_eq!(g["solved"], 2);
        assert_eq!(g["success_rate"], 1.0);
        assert!(g["first_soc_over_lb"].as_f64().unwrap() >= 1.0);
    }
    let out = temp_path("mapf-batch.jsonl");
    let o = sbp(&[
        "batch",
        "mapf",
        "--scen",
        scen,
        "--agents",
        "20",
        "--guide",
        "distance",
        "--format",
        "jsonl",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0));
    let lines = std::fs::read_to_string(&out).unwrap();
    assert_eq!(lines.lines().count(), 2);
    let r: serde_json::Value = serde_json::from_str(lines.lines().next().unwrap()).unwrap();
    assert_eq!(r["status"], "solved");
    let csv = sbp(&[
        "batch",
        "mapf",
        "--scen",
        "data/maps/scen",
        "--map",
        "data/maps/empty-32-32.map",
        "--agents",
        "10",
        "--guide",
        "distance",
        "--format",
        "csv",
    ]);
    assert_eq!(csv.status.code(), Some(0), "{}", stderr(&csv));
    let text = stdout(&csv);
    assert!(text.starts_with("map,agents,guide,instances,solved"));
    assert!(
        text.contains("empty-32-32.map,10,distance,5,5,0,0,1,"),
        "{text}"
    );
    let table = sbp(&[
        "batch", "mapf", "--scen", scen, "--agents", "10", "--guide", "distance",
    ]);
    assert!(stdout(&table).contains("success"));
    // Unknown scenario directory: a clear error.
    let bad = sbp(&["batch", "mapf", "--scen", "no-such-dir/x.scen"]);
    assert_eq!(bad.status.code(), Some(2));
}
