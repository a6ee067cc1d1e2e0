//! Probe: the complete planner's length with the field pass and with exact placement in
//! several orders (`settle_probe SEEDS FILE...`: the best of SEEDS mixed orders as well).
use sbp::Puzzle;
use sbp::pebble::planner::{FirstPass, PeelOrder, complete_with};
fn main() {
    let mut args = std::env::args().skip(1);
    let seeds: u64 = args.next().unwrap().parse().unwrap();
    for path in args {
        let text = std::fs::read_to_string(&path).unwrap();
        let p = Puzzle::parse(&text, &path).unwrap();
        let len = |pass| {
            complete_with(
                &p,
                &p.start,
                2.0,
                None,
                &sbp::agents::complete_rectangle,
                pass,
            )
            .unwrap()
            .0
            .len()
        };
        let fixed: Vec<usize> = std::iter::once(FirstPass::Field)
            .chain(PeelOrder::ALL.map(FirstPass::Exact))
            .map(len)
            .collect();
        let t = std::time::Instant::now();
        let mixed = (0..seeds)
            .map(|s| len(FirstPass::Exact(PeelOrder::Mixed(s))))
            .min()
            .unwrap_or(usize::MAX);
        let best = fixed[1..].iter().copied().min().unwrap().min(mixed);
        println!(
            "{path} {fixed:?} mixed {mixed} best {best} ({:.2}s)",
            t.elapsed().as_secs_f64()
        );
    }
}
