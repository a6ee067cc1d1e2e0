//! How the pebble planner's move count grows with the board: square boards of side 6 to 32
//! with 10 % walls and two blanks (five boards each), and a least-squares fit of
//! log(moves) against log(open cells). Run with
//! `cargo run --release --example pebble_scaling`.

use sbp::generate::{instance_rng, random_walls, solved, uniform};
use sbp::solution::Status;
use sbp::solve::{SolveOptions, solve};

fn main() {
    let sides = [6usize, 8, 10, 12, 16, 20, 24, 32];
    let seeds = 5u64;
    let mut points = Vec::new();
    println!("side  open cells  mean moves  mean ms");
    for &side in &sides {
        let (mut cells, mut moves, mut ms) = (0.0, 0.0, 0.0);
        for seed in 1..=seeds {
            let mut rng = instance_rng(seed, &[side as u64, side as u64, 2]);
            let walls = random_walls(side, side, side * side / 10, &mut rng);
            let p = uniform(&solved(side, side, 2, &walls), &mut rng);
            let sol = solve(&p, &SolveOptions::default());
            assert_eq!(sol.status, Status::Solved);
            let open = (side * side - walls.len()) as f64;
            cells += open;
            moves += sol.stats.moves as f64;
            ms += sol.stats.time_ms;
            points.push((open.ln(), (sol.stats.moves as f64).ln()));
        }
        let k = seeds as f64;
        println!(
            "{side:>4}  {:>10.0}  {:>10.0}  {:>7.1}",
            cells / k,
            moves / k,
            ms / k
        );
    }
    let n = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), &(x, y)| (a + x, b + y));
    let (mx, my) = (sx / n, sy / n);
    let sxx: f64 = points.iter().map(|&(x, _)| (x - mx) * (x - mx)).sum();
    let sxy: f64 = points.iter().map(|&(x, y)| (x - mx) * (y - my)).sum();
    let b = sxy / sxx;
    let a = my - b * mx;
    let ss_res: f64 = points.iter().map(|&(x, y)| (y - a - b * x).powi(2)).sum();
    let ss_tot: f64 = points.iter().map(|&(_, y)| (y - my).powi(2)).sum();
    println!(
        "fit: moves ≈ {:.2} · n^{b:.2} over {} boards (R² = {:.3}); the issue's bound is n^3",
        a.exp(),
        points.len(),
        1.0 - ss_res / ss_tot
    );
}
