//! Temporary: solve many random walled boards and report failures.
use rand::RngExt;
use sbp::agents::{SolveOptions, Status, solve};
use sbp::puzzle::generate::{instance_rng, random_walls, solved, uniform};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let count: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(200);
    let seed0: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
    let mut rng = instance_rng(seed0, &[]);
    let (mut solved_n, mut failed, mut unsolvable) = (0, 0, 0);
    let mut total_ms = 0.0;
    let mut worst = (0.0, String::new());
    for i in 0..count {
        let rows = rng.random_range(3..=16usize);
        let cols = rng.random_range(3..=16usize);
        let w = rng.random_range(0..=rows * cols / 4);
        let seed = rng.random_range(0..1000u64);
        let mut r = instance_rng(seed, &[rows as u64, cols as u64, 0]);
        let walls = random_walls(rows, cols, w, &mut r);
        let open = rows * cols - walls.len();
        let blanks = rng.random_range(1..=(open / 4).max(1));
        let goal = solved(rows, cols, blanks, &walls);
        let p = uniform(&goal, &mut r);
        let sol = solve(&p, &SolveOptions::default());
        total_ms += sol.stats.time_ms;
        if sol.stats.time_ms > worst.0 {
            worst = (
                sol.stats.time_ms,
                format!("#{i} {rows}x{cols} w{} b{blanks}", walls.len()),
            );
        }
        match sol.status {
            Status::Solved => solved_n += 1,
            Status::Unsolvable => {
                unsolvable += 1;
                println!(
                    "UNSOLVABLE #{i} {rows}x{cols} walls {} blanks {blanks}: {}\n{}",
                    walls.len(),
                    sol.solvability.reason,
                    p.to_text(false)
                );
            }
            Status::Failed => {
                failed += 1;
                println!(
                    "FAILED #{i} {rows}x{cols} walls {} blanks {blanks}: {}\n{}",
                    walls.len(),
                    sol.reason.unwrap_or_default(),
                    p.to_text(false)
                );
            }
        }
    }
    println!(
        "solved {solved_n} failed {failed} unsolvable {unsolvable}; mean {:.1} ms; worst {:.1} ms {}",
        total_ms / count as f64,
        worst.0,
        worst.1
    );
}
