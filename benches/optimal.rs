//! Pattern-database lookups and IDA* on Korf instances.
//!
//! Uses the default tables (`auto`: the one-blank 6-6-3 tables in Korf and Felner's block
//! shape, about 11.5 MB, built into the cache directory on the first run, `$XDG_CACHE_HOME/sbp`
//! or `~/.cache/sbp`, in a few seconds) so that the bench starts quickly; each `ida-korf`
//! instance prints its nodes, so criterion's time over them is the time per node of the
//! one-blank search (`optimal::lean`). `SBP_BENCH_PARTITION=6-6-3` measures the goal-order
//! strips of the same sizes, `SBP_BENCH_PARTITION=7-7-1` the 7-7-1 tables (115 MB,
//! a few minutes to build once), `SBP_BENCH_PARTITION=7-8` the 7-8 ones (the 8-tile table is a
//! free-cell table, 576 MB).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use sbp::experiment::korf::{KorfInstance, read_korf};
use sbp::optimal::geometry::Geometry;
use sbp::optimal::heuristic::{Bound, positions};
use sbp::optimal::{Goal, OptimalOptions, PartitionSpec, search, tables};
use std::hint::black_box;
use std::time::Duration;

fn korf() -> Vec<KorfInstance> {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/data/korf100.txt"))
        .expect("data/korf100.txt");
    read_korf(&text, "korf100.txt").expect("valid")
}

fn options() -> OptimalOptions {
    let spec = std::env::var("SBP_BENCH_PARTITION").unwrap_or_else(|_| "auto".into());
    OptimalOptions {
        partition: PartitionSpec::parse(&spec).expect("partition"),
        ..OptimalOptions::default()
    }
}

fn lookup(c: &mut Criterion) {
    let all = korf();
    let p = &all[0].puzzle;
    let t = tables(p, &options()).expect("tables");
    let g = Geometry::of(&p.start).expect("geometry");
    let pos = positions(&g, &p.start, p.tile_count());
    let mut group = c.benchmark_group("pdb");
    // A full evaluation (every pattern, direct and reflected) and one incremental step.
    group.bench_function("init", |b| {
        b.iter(|| black_box(t.bound.init(black_box(&pos))));
    });
    let (mut state, _) = t.bound.init(&pos);
    let blank = g.open_index(p.start.blanks()[0]).expect("open");
    let (from, _) = g.neighbors(blank)[0];
    let tile = (0..p.tile_count())
        .find(|&t| pos[t] == from)
        .expect("a tile");
    group.bench_function("child", |b| {
        b.iter(|| black_box(t.bound.child(&state, black_box(&pos), tile, blank as u8)));
    });
    group.bench_function("step+undo", |b| {
        b.iter(|| {
            let (h, u) = t.bound.step(&mut state, black_box(&pos), tile, blank as u8);
            t.bound.undo(&mut state, u);
            black_box(h)
        });
    });
    group.finish();
}

fn ida(c: &mut Criterion) {
    let all = korf();
    let opts = options();
    let _ = tables(&all[0].puzzle, &opts);
    let mut group = c.benchmark_group("ida-korf");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(10));
    // Instances of a few sizes of search: 2 (optimum 55), 17 (66), 48 (49), 79 (42).
    for id in [2usize, 17, 48, 79] {
        let k = &all[id - 1];
        let out = search(&k.puzzle, Goal::Optimal, &opts).expect("search");
        eprintln!(
            "korf {id}: {} moves (published {}), {} nodes",
            out.moves.as_ref().map_or(0, Vec::len),
            k.optimal,
            out.report.nodes
        );
        group.bench_with_input(BenchmarkId::from_parameter(id), &k.puzzle, |b, p| {
            b.iter(|| black_box(search(p, Goal::Optimal, &opts)));
        });
    }
    group.finish();
}

criterion_group!(benches, lookup, ida);
criterion_main!(benches);
