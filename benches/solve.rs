//! Solve time for two-blank boards of 4×4 to 32×32 with each planner, and for a batch of 100
//! different 4×4 boards. Move counts and the field planner's outcome are printed once per board
//! before timing.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use sbp::generate::{instance_rng, solved, uniform};
use sbp::puzzle::Puzzle;
use sbp::solution::Planner;
use sbp::solve::{SolveOptions, solve};
use std::hint::black_box;
use std::time::Duration;

fn board(n: usize) -> Puzzle {
    let mut rng = instance_rng(1, &[n as u64, n as u64, 2]);
    uniform(&solved(n, n, 2, &[]), &mut rng)
}

fn planners(c: &mut Criterion) {
    let mut group = c.benchmark_group("solve-2blank");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(5));
    for n in [4usize, 8, 16, 32] {
        let p = board(n);
        let hybrid = SolveOptions::default();
        // The field stepper solves a field per candidate tile per move on the whole board;
        // above 8×8 it gets a budget of 2 moves per cell so that a run ends in seconds.
        let field = SolveOptions::default()
            .planner(Planner::Field)
            .max_moves((n > 8).then_some(2 * n * n));
        for (name, options) in [("hybrid", hybrid), ("field", field)] {
            let sol = solve(&p, &options);
            eprintln!(
                "{n}x{n} {name}: {:?}, {} moves (Manhattan bound {}), {} fields, {:.3} ms",
                sol.status,
                sol.stats.moves,
                p.manhattan_lower_bound(),
                sol.stats.fields,
                sol.stats.time_ms
            );
            if name == "field" && n > 8 {
                continue; // Reported above; too slow to repeat ten times.
            }
            group.bench_with_input(BenchmarkId::new(name, format!("{n}x{n}")), &p, |b, p| {
                b.iter(|| black_box(solve(p, &options)));
            });
        }
    }
    group.finish();
}

/// The 4×4 two-blank boards of a batch: 100 uniform boards per iteration (the per-board time is
/// the reported time over 100), fields and blocks recalled across boards as in a batch.
fn many_small(c: &mut Criterion) {
    let boards: Vec<Puzzle> = (0..100u64)
        .map(|seed| {
            let mut rng = instance_rng(seed, &[4, 4, 2]);
            uniform(&solved(4, 4, 2, &[]), &mut rng)
        })
        .collect();
    let mut group = c.benchmark_group("solve-4x4-2blank");
    group.sample_size(20);
    group.throughput(criterion::Throughput::Elements(boards.len() as u64));
    group.bench_function("hybrid-100-boards", |b| {
        b.iter(|| {
            for p in &boards {
                black_box(solve(p, &SolveOptions::default()));
            }
        });
    });
    group.finish();
}

criterion_group!(benches, planners, many_small);
criterion_main!(benches);
