//! Beam runs of fixed widths on random boards or on a MovingAI map, outside the auto planner:
//! length over the Manhattan bound and time per run (docs/experiments.md, issue 20).
//!
//! ```text
//! cargo run --release --example beam_probe -- SIZE BLANKS WIDTHS [COUNT] [WALLS]
//! cargo run --release --example beam_probe -- map MAP SCEN AGENTS WIDTHS
//! ```
//! `WIDTHS` is a comma-separated list; each run may make 5× the Manhattan bound in moves and
//! stops after 60 s. Every solution is replayed (`search` does), and on maps scheduled as a
//! parallel plan (makespan, sum of costs).

use sbp::beam::{BeamOptions, search};
use sbp::generate::{instance_rng, random_walls, solved, uniform};
use sbp::puzzle::Puzzle;
use std::time::{Duration, Instant};

fn widths(s: &str) -> Vec<usize> {
    s.split(',').map(|w| w.parse().expect("a width")).collect()
}

/// One fixed-width search; the moves if it solved.
fn once(p: &Puzzle, width: usize) -> (Option<Vec<sbp::Move>>, f64) {
    let t = Instant::now();
    let options = BeamOptions {
        first_width: width,
        max_width: width,
        max_moves: 5 * p.manhattan_lower_bound(),
        deadline: Some(t + Duration::from_secs(60)),
        ..BeamOptions::default()
    };
    let (moves, _) = search(p, &options).expect("a board the beam takes");
    (moves, t.elapsed().as_secs_f64())
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    if a.len() > 5 && a[1] == "map" {
        use sbp::puzzle::movingai::{read_map_file, read_scen_file};
        let map = read_map_file(std::path::Path::new(&a[2])).expect("map");
        let scen = read_scen_file(std::path::Path::new(&a[3])).expect("scenario");
        let agents = a[4].parse().expect("agents");
        let p = scen
            .agents(&map, agents)
            .expect("agents")
            .puzzle(&map)
            .expect("puzzle");
        let md = p.manhattan_lower_bound();
        for w in widths(&a[5]) {
            let (moves, s) = once(&p, w);
            let plan = moves
                .as_ref()
                .map(|m| sbp::mapf::schedule::parallelize(&p.start, m).expect("replays"));
            println!(
                "map width {w}: {:?} moves ({:.3}× Manhattan {md}), makespan {:?}, {s:.3} s",
                moves.as_ref().map(Vec::len),
                moves.as_ref().map_or(0, Vec::len) as f64 / md as f64,
                plan.map(|p| p.steps.len() - 1)
            );
        }
        return;
    }
    assert!(
        a.len() >= 4,
        "usage: beam_probe SIZE BLANKS WIDTHS [COUNT] [WALLS]"
    );
    let n: usize = a[1].parse().expect("size");
    let blanks: usize = a[2].parse().expect("blanks");
    let count: u64 = a.get(4).map_or(3, |c| c.parse().expect("count"));
    let walls: usize = a.get(5).map_or(0, |c| c.parse().expect("walls"));
    for seed in 0..count {
        let mut rng = instance_rng(seed + 100, &[n as u64, n as u64, blanks as u64]);
        let cells = if walls > 0 {
            random_walls(n, n, walls, &mut rng)
        } else {
            vec![]
        };
        let p = uniform(&solved(n, n, blanks, &cells), &mut rng);
        let md = p.manhattan_lower_bound();
        for w in widths(&a[3]) {
            let (moves, s) = once(&p, w);
            println!(
                "{n}x{n} blanks {blanks} walls {walls} seed {seed} width {w}: {:?} moves ({:.3}× Manhattan), {s:.3} s",
                moves.as_ref().map(Vec::len),
                moves.as_ref().map_or(0, Vec::len) as f64 / md as f64
            );
        }
    }
}
