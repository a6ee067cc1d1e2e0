//! The beam engine: one whole-board run on a two-blank 5×5 board and on a walled 6×6 board at
//! a few widths, and the staged run on a 6×6 rectangle. Lengths and the Manhattan bound are
//! printed once per case before timing (the walled board is not solved within 4000 moves at
//! these widths: its time is that of a failing run, which is why the auto planner does not
//! run the beam on walled boards).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use sbp::beam::{Model, run, staged};
use sbp::generate::{instance_rng, random_walls, solved, uniform};
use sbp::puzzle::Puzzle;
use std::hint::black_box;
use std::time::Duration;

fn board(n: usize, blanks: usize, walls: usize) -> Puzzle {
    let mut rng = instance_rng(5, &[n as u64, n as u64, blanks as u64, walls as u64]);
    let walls = random_walls(n, n, walls, &mut rng);
    uniform(&solved(n, n, blanks, &walls), &mut rng)
}

fn beam(c: &mut Criterion) {
    let mut group = c.benchmark_group("beam");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(5));
    for (name, p) in [
        ("5x5-2blank", board(5, 2, 0)),
        ("6x6-3walls", board(6, 2, 3)),
    ] {
        let model = Model::new(&p).expect("small board");
        for width in [64usize, 512] {
            let moves = run(&model, width, 4000, None);
            eprintln!(
                "{name} width {width}: {:?} moves, Manhattan {}",
                moves.as_ref().map(Vec::len),
                p.manhattan_lower_bound()
            );
            group.bench_with_input(BenchmarkId::new(name, width), &width, |b, &w| {
                b.iter(|| black_box(run(&model, w, 4000, None)));
            });
        }
    }
    let p = board(6, 1, 0);
    eprintln!(
        "6x6 staged width 256: {:?} moves, Manhattan {}",
        staged(&p, 256, 4000, None).map(|m| m.len()),
        p.manhattan_lower_bound()
    );
    group.bench_function("6x6-staged-256", |b| {
        b.iter(|| black_box(staged(&p, 256, 4000, None)));
    });
    group.finish();
}

criterion_group!(benches, beam);
criterion_main!(benches);
