//! Graph planners: M* (`dag`) against Dijkstra on 10^5-vertex grids and random graphs, and A*
//! with each bound. A* node expansions per bound are printed once per case before timing
//! (`cargo bench --bench plan`), since criterion measures time only.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use sbp::field::PairSolver;
use sbp::graph::Graph;
use sbp::graph::random::{random_connected, random_grid};
use sbp::plan::mstar::{FlowDag, dag_path, relax};
use sbp::plan::{AStarBound, astar, shortest_path};
use std::hint::black_box;
use std::time::{Duration, Instant};

/// The cases, and whether to time M* from scratch (factorization included) under criterion.
/// Random graphs with mean degree 4 are expanders: their sparse Cholesky fills in badly, and
/// one factorization at 10^5 vertices takes over a minute, so there the factorization is timed
/// once and printed, and criterion times the planning step given the field.
fn large() -> Vec<(String, Graph, bool)> {
    vec![
        ("grid-317x317".into(), random_grid(317, 317, 1).graph, true),
        (
            "random-10000".into(),
            random_connected(10_000, 10_000, 2),
            true,
        ),
        (
            "random-100000".into(),
            random_connected(100_000, 100_000, 2),
            false,
        ),
    ]
}

fn mstar_vs_dijkstra(c: &mut Criterion) {
    let mut group = c.benchmark_group("mstar-vs-dijkstra");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(10));
    for (name, g, total) in large() {
        let (s, t) = (0, g.vertex_count() - 1);
        group.bench_with_input(BenchmarkId::new("dijkstra", &name), &g, |b, g| {
            b.iter(|| black_box(shortest_path(g, s, t).unwrap()));
        });
        // M* from scratch: factorization, field, flow DAG, dynamic programming.
        if total {
            group.bench_with_input(BenchmarkId::new("mstar-dag-total", &name), &g, |b, g| {
                b.iter(|| {
                    let f = PairSolver::new(g).unwrap().field(s, t).unwrap();
                    let dag = FlowDag::new(g, &f.field);
                    black_box(dag_path(&dag, s, t).unwrap())
                });
            });
        }
        // The planning step alone, given the field.
        let start = Instant::now();
        let f = PairSolver::new(&g).unwrap().field(s, t).unwrap();
        eprintln!(
            "{name}: factorization + field solve (once): {:.3} s",
            start.elapsed().as_secs_f64()
        );
        group.bench_with_input(
            BenchmarkId::new("mstar-dag-given-field", &name),
            &g,
            |b, g| {
                b.iter(|| {
                    let dag = FlowDag::new(g, &f.field);
                    black_box(dag_path(&dag, s, t).unwrap())
                });
            },
        );
        group.bench_with_input(
            BenchmarkId::new("mstar-relax-given-field", &name),
            &g,
            |b, g| {
                b.iter(|| {
                    let dag = FlowDag::new(g, &f.field);
                    black_box(relax(&dag, s, t).unwrap())
                });
            },
        );
        let d = shortest_path(&g, s, t).unwrap().cost;
        let dag = FlowDag::new(&g, &f.field);
        let m = g.path_cost(&dag_path(&dag, s, t).unwrap()).unwrap();
        eprintln!(
            "{name}: Dijkstra cost {d:.4}, M* cost {m:.4} (excess {:.3}%)",
            100.0 * (m - d) / d
        );
    }
    group.finish();
}

fn astar_bounds(c: &mut Criterion) {
    let mut group = c.benchmark_group("astar");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(5));
    let cases: Vec<(String, Graph)> = vec![
        ("grid-20x20".into(), random_grid(20, 20, 3).graph),
        ("random-400".into(), random_connected(400, 400, 4)),
        ("grid-100x100".into(), random_grid(100, 100, 5).graph),
    ];
    for (name, g) in cases {
        let (s, t) = (0, g.vertex_count() - 1);
        for (bound, label) in [
            (AStarBound::Zero, "zero"),
            (AStarBound::Ceq, "ceq"),
            (AStarBound::CeqPruned, "ceq-pruned"),
        ] {
            if bound == AStarBound::CeqPruned && g.vertex_count() > 1000 {
                continue;
            }
            let r = astar(&g, s, t, bound).unwrap();
            eprintln!(
                "{name} {label}: cost {:.4}, expanded {}, reopened {}, bound evaluations {}",
                r.route.cost, r.expanded, r.reopened, r.bound_evaluations
            );
            group.bench_with_input(BenchmarkId::new(label, &name), &g, |b, g| {
                b.iter(|| black_box(astar(g, s, t, bound).unwrap()));
            });
        }
    }
    group.finish();
}

criterion_group!(benches, mstar_vs_dijkstra, astar_bounds);
criterion_main!(benches);
