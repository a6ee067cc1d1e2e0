//! Scale figures of the complete planner on uniform two-blank n×n boards (the boards of
//! `sbp gen --size NxN --blanks 2 --seed S`): mean moves/n³ against Parberry's expected 8/3,
//! and the exponent of solve time against n fitted by least squares on log–log axes.
//!
//! `cargo bench --bench scale` runs n = 16, 32, 64, 100 with seeds 1..=10;
//! `SBP_SCALE_SIZES=300 SBP_SCALE_SEEDS=1 cargo bench --bench scale` picks other sizes/seeds.
//! Every solution is replayed on its start board by `solve` (status solved) before it counts.

use std::time::Instant;

use sbp::generate::{instance_rng, solved, uniform};
use sbp::puzzle::Puzzle;
use sbp::solution::Status;
use sbp::solve::{SolveOptions, solve};

/// Parberry's expected moves per n³ for his real-time algorithm.
const PARBERRY: f64 = 8.0 / 3.0;

fn board(n: usize, seed: u64) -> Puzzle {
    let mut rng = instance_rng(seed, &[n as u64, n as u64, 2]);
    uniform(&solved(n, n, 2, &[]), &mut rng)
}

fn list(var: &str, default: &[u64]) -> Vec<u64> {
    std::env::var(var).ok().map_or_else(
        || default.to_vec(),
        |v| v.split(',').filter_map(|x| x.trim().parse().ok()).collect(),
    )
}

fn main() {
    if std::env::args().any(|a| a == "--list") {
        return; // `cargo test --benches` asks for the list of benchmarks: there is none to list.
    }
    let sizes = list("SBP_SCALE_SIZES", &[16, 32, 64, 100]);
    let seeds = list("SBP_SCALE_SEEDS", &(1..=10).collect::<Vec<_>>());
    println!(
        "| n | boards | mean moves | mean moves/n³ | min | max | vs 8/3 | mean time | time/move |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    let mut points = Vec::new();
    for &n in &sizes {
        let n = n as usize;
        let (mut ratios, mut times, mut moves) = (Vec::new(), Vec::new(), 0usize);
        for &seed in &seeds {
            let p = board(n, seed);
            let started = Instant::now();
            let sol = solve(&p, &SolveOptions::default());
            let secs = started.elapsed().as_secs_f64();
            assert_eq!(
                sol.status,
                Status::Solved,
                "{n}x{n} seed {seed}: {:?}",
                sol.failure
            );
            ratios.push(sol.stats.moves as f64 / (n * n * n) as f64);
            times.push(secs);
            moves += sol.stats.moves;
        }
        let k = ratios.len() as f64;
        let mean = ratios.iter().sum::<f64>() / k;
        let time = times.iter().sum::<f64>() / k;
        let (lo, hi) = ratios
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &r| (a.min(r), b.max(r)));
        println!(
            "| {n} | {} | {:.0} | {mean:.3} | {lo:.3} | {hi:.3} | {:.1}% | {:.3} s | {:.2} µs |",
            ratios.len(),
            moves as f64 / k,
            100.0 * (mean / PARBERRY - 1.0),
            time,
            1e6 * time * k / moves as f64
        );
        points.push(((n as f64).ln(), time.ln()));
    }
    if points.len() >= 2 {
        let m = points.len() as f64;
        let (sx, sy) = points
            .iter()
            .fold((0.0, 0.0), |(a, b), &(x, y)| (a + x, b + y));
        let (mx, my) = (sx / m, sy / m);
        let slope = points
            .iter()
            .map(|&(x, y)| (x - mx) * (y - my))
            .sum::<f64>()
            / points.iter().map(|&(x, _)| (x - mx).powi(2)).sum::<f64>();
        println!("\nfitted exponent of mean time against n: {slope:.2}");
    }
}
