//! Solves one puzzle file many times (for profilers): `cargo run --release --example
//! profile_solve -- FILE [REPEATS]`.
use sbp::puzzle::Puzzle;
use sbp::solve::{SolveOptions, solve};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let p = Puzzle::read_file(std::path::Path::new(&args[1])).expect("puzzle");
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1000);
    let t = std::time::Instant::now();
    let mut moves = 0;
    for seed in 0..n {
        let sol = solve(&p, &SolveOptions::default().seed(seed as u64));
        moves += sol.moves.len();
    }
    let dt = t.elapsed().as_secs_f64();
    println!(
        "{n} solves, {:.1} µs each, {} moves each",
        dt / n as f64 * 1e6,
        moves / n
    );
}
