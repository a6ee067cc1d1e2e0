//! MovingAI maps end to end: `sbp solve MAP --scen FILE --agents N` (moves replayed, the
//! parallel plan in JSON and in the lacam plan file validated independently), `sbp check` on
//! a map, `sbp gen --map`, `sbp batch --input FILE.scen --agents ...`, and bad input.

use crate::common;

use common::{sbp, temp_path};
use std::path::Path;

use sbp::mapf::plan::read_plan_file;
use sbp::mapf::{Plan, Rules, validate};
use sbp::puzzle::movingai::{read_map_file, read_scen_file};
use sbp::puzzle::{Dir, Move};

const MAP: &str = "data/maps/random-32-32-10.map";
const SCEN: &str = "data/maps/scen/random-32-32-10-random-1.scen";

fn instance(
    map: &str,
    scen: &str,
    n: usize,
) -> (sbp::puzzle::Board, sbp::puzzle::movingai::Agents) {
    let board = read_map_file(Path::new(map)).unwrap();
    let agents = read_scen_file(Path::new(scen))
        .unwrap()
        .agents(&board, n)
        .unwrap();
    (board, agents)
}

#[test]
fn map_agents_are_solved_and_the_plan_validates() {
    let plan_path = temp_path("maps-100.plan");
    let out = sbp(&[
        "solve",
        MAP,
        "--scen",
        SCEN,
        "--agents",
        "100",
        "--format",
        "json",
        "--out-plan",
        plan_path.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(doc["status"], "solved");
    // The sequential moves replay on the puzzle the agents make.
    let (board, agents) = instance(MAP, SCEN, 100);
    let p = agents.puzzle(&board).unwrap();
    let moves: Vec<Move> = doc["moves"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| Move {
            tile: p.tile(m["tile"].as_str().unwrap()).unwrap(),
            dir: Dir::from_letter(m["dir"].as_str().unwrap().chars().next().unwrap()).unwrap(),
        })
        .collect();
    p.verify(&moves).unwrap();
    // The JSON plan is valid under the strict rules and its costs are what it says.
    let steps: Vec<Vec<u32>> = doc["plan"]["steps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|row| {
            row.as_array()
                .unwrap()
                .iter()
                .map(|xy| (xy[1].as_u64().unwrap() * 32 + xy[0].as_u64().unwrap()) as u32)
                .collect()
        })
        .collect();
    let plan = Plan { steps };
    let costs = validate(
        &board,
        &agents.starts,
        &agents.goals,
        &plan,
        Rules { rotations: false },
    )
    .unwrap();
    assert_eq!(doc["plan"]["makespan"], costs.makespan);
    assert_eq!(doc["plan"]["soc"], costs.soc);
    assert!(costs.soc >= doc["plan"]["soc_lb"].as_u64().unwrap() as usize);
    // The plan file: lacam format, the same plan.
    let text = std::fs::read_to_string(&plan_path).unwrap();
    let file = read_plan_file(&text, "plan").unwrap();
    assert!(file.header.iter().any(|(k, v)| k == "solved" && v == "1"));
    assert!(
        file.header
            .iter()
            .any(|(k, v)| k == "map_file" && v == "random-32-32-10.map")
    );
    let from_file = file.plan(32, 32).unwrap();
    assert_eq!(from_file, plan);
}

#[test]
fn text_output_reports_the_plan() {
    let out = sbp(&[
        "solve",
        "puzzles/maps/rooms-12.map",
        "--scen",
        "puzzles/maps/rooms-12.scen",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("plan: makespan"), "{text}");
    assert!(text.contains("40 agents, validated"), "{text}");
}

#[test]
fn check_decides_map_instances() {
    let out = sbp(&["check", MAP, "--scen", SCEN, "--agents", "400"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stdout).contains("solvable"));
}

#[test]
fn gen_on_a_map_writes_a_scenario_and_a_puzzle() {
    let out = sbp(&[
        "gen",
        "--map",
        "puzzles/maps/rooms-12.map",
        "--agents",
        "25",
        "--seed",
        "3",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let scen =
        sbp::puzzle::movingai::read_scen(&String::from_utf8(out.stdout.clone()).unwrap(), "g")
            .unwrap();
    assert_eq!(scen.agents.len(), 25);
    assert_eq!(scen.map_file, "rooms-12.map");
    let again = sbp(&[
        "gen",
        "--map",
        "puzzles/maps/rooms-12.map",
        "--agents",
        "25",
        "--seed",
        "3",
    ]);
    assert_eq!(out.stdout, again.stdout);
    let path = temp_path("rooms-12-gen.scen");
    std::fs::write(&path, &out.stdout).unwrap();
    let solved = sbp(&[
        "solve",
        "puzzles/maps/rooms-12.map",
        "--scen",
        path.to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert!(matches!(solved.status.code(), Some(0 | 3)));
    let puzzle = sbp(&[
        "gen",
        "--map",
        "puzzles/maps/rooms-12.map",
        "--agents",
        "25",
        "--puzzle",
    ]);
    assert_eq!(puzzle.status.code(), Some(0));
    let p = sbp::puzzle::Puzzle::parse(&String::from_utf8(puzzle.stdout).unwrap(), "p").unwrap();
    assert_eq!(p.tile_count(), 25);
}

#[test]
fn batch_on_scenarios_reports_makespan_and_sum_of_costs() {
    let out = sbp(&[
        "batch",
        "--input",
        "puzzles/maps/rooms-12.scen",
        "--agents",
        "10,20",
        "--format",
        "json",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let results = doc["results"].as_array().unwrap();
    assert_eq!(results.len(), 2);
    for r in results {
        assert_eq!(r["solved"], 1);
        assert!(r["makespan_mean"].as_f64().unwrap() > 0.0);
        assert!(r["soc_mean"].as_f64().unwrap() >= r["makespan_mean"].as_f64().unwrap());
    }
    assert_eq!(results[0]["group"], "rooms-12 N=10");
}

#[test]
fn bad_map_input_exits_2() {
    // A map without its scenario, too many agents, and a malformed map.
    assert_eq!(sbp(&["solve", MAP]).status.code(), Some(2));
    let out = sbp(&["solve", MAP, "--scen", SCEN, "--agents", "100000"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("agents"));
    let bad = temp_path("bad.map");
    std::fs::write(&bad, "type octile\nheight 2\nwidth 3\nmap\n...\n..\n").unwrap();
    let out = sbp(&["solve", bad.to_str().unwrap(), "--scen", SCEN]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("bad.map:6:3:"));
    assert_eq!(
        sbp(&[
            "gen",
            "--map",
            "puzzles/maps/rooms-12.map",
            "--agents",
            "1000"
        ])
        .status
        .code(),
        Some(2)
    );
    assert_eq!(
        sbp(&["solve", "puzzles/8-1blank.txt", "--agents", "3"])
            .status
            .code(),
        Some(2)
    );
}
