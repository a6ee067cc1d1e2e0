//! Temporary: time the pebble planner on a few boards.
use sbp::agents::{SolveOptions, solve};
use sbp::puzzle::generate::{instance_rng, random_walls, solved, uniform};
use sbp::puzzle::movingai::{read_map_file, read_scen_file};
use std::path::Path;

fn main() {
    for seed in 1..=3u64 {
        let mut r = instance_rng(seed, &[16, 16, 2]);
        let walls = random_walls(16, 16, 26, &mut r);
        let p = uniform(&solved(16, 16, 2, &walls), &mut r);
        let sol = solve(&p, &SolveOptions::default());
        println!(
            "16x16 w26 b2 seed {seed}: {:?} moves {} time {:.1} ms stats {:?}",
            sol.status, sol.stats.moves, sol.stats.time_ms, sol.stats
        );
    }
    let map = read_map_file(Path::new("data/maps/random-32-32-10.map")).unwrap();
    let scen = read_scen_file(Path::new("data/maps/scen/random-32-32-10-random-1.scen")).unwrap();
    for n in [100, 200, 400] {
        let p = scen.agents(&map, n).unwrap().puzzle(&map).unwrap();
        let sol = solve(&p, &SolveOptions::default());
        println!(
            "map n={n}: {:?} moves {} time {:.1} ms {:?}",
            sol.status, sol.stats.moves, sol.stats.time_ms, sol.reason
        );
    }
}
