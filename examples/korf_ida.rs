//! IDA* on Korf's 100 with the default (or `SBP_PARTITION`) tables: nodes, time and time per
//! node of each instance and the total — the per-node figure the criterion bench
//! (`benches/optimal.rs`) measures on four instances.
//!
//! `cargo run --release --example korf_ida -- [FIRST [LAST]]` (instances by id, default all);
//! tables come from the user cache (`$XDG_CACHE_HOME/sbp`), built there if missing.

use sbp::experiment::korf::read_korf;
use sbp::optimal::{Goal, OptimalOptions, PartitionSpec, PdbDir, search, tables};
use std::time::Instant;

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let first = args.first().copied().unwrap_or(1);
    let last = args
        .get(1)
        .copied()
        .unwrap_or(if args.is_empty() { 100 } else { first });
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/data/korf100.txt"))
        .expect("data/korf100.txt");
    let all = read_korf(&text, "korf100.txt").expect("valid");
    let spec = std::env::var("SBP_PARTITION").unwrap_or_else(|_| "auto".into());
    let opts = OptimalOptions {
        partition: PartitionSpec::parse(&spec).expect("partition"),
        pdb_dir: PdbDir::UserCache,
        ..OptimalOptions::default()
    };
    let t = tables(&all[0].puzzle, &opts).expect("tables");
    eprintln!("tables {} in {:.2} s", t.partition.describe(), t.seconds);
    let (mut nodes, mut secs) = (0u64, 0f64);
    for k in all.iter().filter(|k| (first..=last).contains(&k.id)) {
        let began = Instant::now();
        let out = search(&k.puzzle, Goal::Optimal, &opts).expect("search");
        let s = began.elapsed().as_secs_f64();
        let len = out.moves.as_ref().map_or(0, Vec::len);
        assert_eq!(len, k.optimal, "instance {}", k.id);
        k.puzzle
            .verify(out.moves.as_ref().expect("moves"))
            .expect("replays");
        println!(
            "{} {} {} {:.4} {:.1}",
            k.id,
            len,
            out.report.nodes,
            s,
            s * 1e9 / out.report.nodes.max(1) as f64
        );
        nodes += out.report.nodes;
        secs += s;
    }
    println!(
        "total {nodes} nodes {secs:.3} s {:.1} ns/node",
        secs * 1e9 / nodes.max(1) as f64
    );
}
