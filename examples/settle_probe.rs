//! Probe: the complete planner's length with the field pass and with exact placement in the
//! fixed line orders and the best of SEEDS mixed ones, with the moves of that best run by
//! phase (`settle_probe SEEDS FILE...`).
use std::collections::BTreeMap;

use sbp::Puzzle;
use sbp::pebble::planner::{FirstPass, PeelOrder, complete_with};
use sbp::puzzle::Move;
use sbp::solution::Phase;

fn run(p: &Puzzle, pass: FirstPass) -> Vec<(Move, Phase)> {
    complete_with(
        p,
        &p.start,
        2.0,
        None,
        &sbp::agents::complete_rectangle,
        pass,
    )
    .unwrap()
    .0
}

fn main() {
    let mut args = std::env::args().skip(1);
    let seeds: u64 = args.next().expect("SEEDS").parse().expect("a number");
    for path in args {
        let text = std::fs::read_to_string(&path).unwrap();
        let p = Puzzle::parse(&text, &path).unwrap();
        let fixed: Vec<usize> = std::iter::once(FirstPass::Field)
            .chain(PeelOrder::ALL.map(FirstPass::Exact))
            .chain([FirstPass::Exact(PeelOrder::Greedy)])
            .map(|pass| run(&p, pass).len())
            .collect();
        let t = std::time::Instant::now();
        let best = (0..seeds)
            .map(|s| run(&p, FirstPass::Exact(PeelOrder::Mixed(s))))
            .min_by_key(Vec::len)
            .unwrap_or_default();
        let mut phases = BTreeMap::new();
        for (_, ph) in &best {
            *phases.entry(format!("{ph:?}")).or_insert(0usize) += 1;
        }
        println!(
            "{path} field and fixed {fixed:?} mixed {} {phases:?} ({:.2}s)",
            best.len(),
            t.elapsed().as_secs_f64()
        );
    }
}
