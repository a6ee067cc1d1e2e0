//! Field solves on grids of 16 to 10^6 cells and on a random graph: a first solve (symbolic
//! analysis + factorization + solve) against a repeated field on the same factorization.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use sbp::field::{GaussSeidel, PairSolver, gauss_seidel};
use sbp::graph::Graph;
use sbp::graph::random::{random_connected, random_grid};
use std::hint::black_box;
use std::time::Duration;

fn cases() -> Vec<(String, Graph)> {
    let mut out: Vec<(String, Graph)> = [(4, 4), (10, 10), (100, 100), (1000, 1000)]
        .into_iter()
        .map(|(r, c)| (format!("grid-{}", r * c), random_grid(r, c, 1).graph))
        .collect();
    out.push(("random-10000".into(), random_connected(10_000, 20_000, 2)));
    out
}

fn first_and_repeated(c: &mut Criterion) {
    let mut group = c.benchmark_group("field");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(8));
    for (name, g) in cases() {
        let (s, t) = (0, g.vertex_count() - 1);
        group.bench_with_input(BenchmarkId::new("first", &name), &g, |b, g| {
            b.iter(|| {
                let solver = PairSolver::new(g).unwrap();
                black_box(solver.field(s, t).unwrap())
            });
        });
        let solver = PairSolver::new(&g).unwrap();
        group.bench_with_input(BenchmarkId::new("repeated", &name), &solver, |b, solver| {
            b.iter(|| black_box(solver.field(s, t).unwrap()));
        });
        if g.vertex_count() <= 100 {
            group.bench_with_input(BenchmarkId::new("gauss-seidel", &name), &g, |b, g| {
                b.iter(|| {
                    black_box(
                        gauss_seidel(g, &[(s, 1.0), (t, 0.0)], GaussSeidel::default()).unwrap(),
                    )
                });
            });
        }
    }
    group.finish();
}

criterion_group!(benches, first_and_repeated);
criterion_main!(benches);
