//! The pebble planner on walled boards and maps: a 16×16 board with 10 % walls and two blanks
//! (the hybrid, and the complete planner with exact placement as its first pass in the
//! longer-side and greedy line orders: one restart of the auto planner's), and 100/200/400 agents of `random-32-32-10-random-1` on `random-32-32-10` as one sliding
//! puzzle (sequential moves; the plan's scheduling is timed separately). Move counts are
//! printed once per instance before timing. Floor (issue 9): each under 1 s on the 2-core
//! development machine.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use sbp::experiment::parallel_costs;
use sbp::generate::{instance_rng, random_walls, solved, uniform};
use sbp::pebble::planner::{FirstPass, PeelOrder, complete_with};
use sbp::puzzle::Puzzle;
use sbp::puzzle::movingai::{read_map_file, read_scen_file};
use sbp::solution::Status;
use sbp::solve::{SolveOptions, solve};
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

/// A 16×16 board with `walls` random walls (connected) and `blanks` blanks, as `sbp gen`
/// draws it (a random walk of 50 moves per open cell from the goal).
fn walled(side: usize, walls: usize, blanks: usize, seed: u64) -> Puzzle {
    let mut rng = instance_rng(seed, &[side as u64, side as u64, blanks as u64]);
    let w = random_walls(side, side, walls, &mut rng);
    uniform(&solved(side, side, blanks, &w), &mut rng)
}

fn map_agents(map: &str, n: usize) -> Puzzle {
    let root = env!("CARGO_MANIFEST_DIR");
    let board = read_map_file(Path::new(&format!("{root}/data/maps/{map}.map"))).unwrap();
    let scen = read_scen_file(Path::new(&format!(
        "{root}/data/maps/scen/{map}-random-1.scen"
    )))
    .unwrap();
    scen.agents(&board, n).unwrap().puzzle(&board).unwrap()
}

fn report(name: &str, p: &Puzzle) {
    let sol = solve(p, &SolveOptions::default());
    assert_eq!(sol.status, Status::Solved, "{name}");
    let costs = parallel_costs(p, &sol.moves).expect("valid plan");
    eprintln!(
        "{name}: {} moves (Manhattan bound {}; serialization {}, transport {}, exchange {}), {:.1} ms; plan makespan {}, sum of costs {}",
        sol.stats.moves,
        p.manhattan_lower_bound(),
        sol.stats.serial_moves,
        sol.stats.transport_moves,
        sol.stats.exchange_moves,
        sol.stats.time_ms,
        costs.makespan,
        costs.soc
    );
}

fn pebble(c: &mut Criterion) {
    let mut group = c.benchmark_group("pebble");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(8));
    let board = walled(16, 26, 2, 1);
    report("16x16, 26 walls, 2 blanks", &board);
    group.bench_function("16x16-w26-b2", |b| {
        b.iter(|| black_box(solve(&board, &SolveOptions::default())));
    });
    for (name, order) in [
        ("exact-longer", PeelOrder::Longer),
        ("exact-greedy", PeelOrder::Greedy),
    ] {
        let run = || {
            complete_with(
                &board,
                &board.start,
                2.0,
                None,
                &sbp::agents::complete_rectangle,
                FirstPass::Exact(order),
            )
            .expect("solvable")
        };
        eprintln!(
            "16x16, 26 walls, 2 blanks, {name}: {} moves before stripping",
            run().0.len()
        );
        group.bench_function(BenchmarkId::new("16x16-w26-b2", name), |b| {
            b.iter(|| black_box(run()));
        });
    }
    for n in [100usize, 200, 400] {
        let p = map_agents("random-32-32-10", n);
        report(&format!("random-32-32-10, {n} agents"), &p);
        group.bench_with_input(BenchmarkId::new("random-32-32-10", n), &p, |b, p| {
            b.iter(|| black_box(solve(p, &SolveOptions::default())));
        });
    }
    let p = map_agents("random-32-32-10", 400);
    let sol = solve(&p, &SolveOptions::default());
    group.bench_function("schedule-400", |b| {
        b.iter(|| black_box(parallel_costs(&p, &sol.moves)));
    });
    group.finish();
}

criterion_group!(benches, pebble);
criterion_main!(benches);
