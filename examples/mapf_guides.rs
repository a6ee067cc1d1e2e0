//! Measures the per-agent guides of a MAPF instance: build time, how often the harmonic
//! potential is flat (the breadth-first distance then decides), and local minima (cells other
//! than the goal where no neighbour is strictly preferred).
//!
//! `cargo run --release --example mapf_guides -- MAP SCEN N`

use std::time::Instant;

use sbp::mapf::guide::Ties;
use sbp::mapf::{GuideKind, Guides, Instance};
use sbp::puzzle::movingai::{read_map_file, read_scen_file};

#[expect(
    clippy::too_many_lines,
    reason = "a measurement script read top to bottom: load, build, measure, print"
)]
fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 4 {
        eprintln!("usage: mapf_guides MAP SCEN N");
        std::process::exit(2);
    }
    let map = read_map_file(args[1].as_ref()).expect("map");
    let scen = read_scen_file(args[2].as_ref()).expect("scen");
    let n: usize = args[3].parse().expect("N");
    let agents = scen.agents(&map, n).expect("agents");
    let inst = Instance::new(&map, &agents);
    println!(
        "guide              build_ms  flat_share  minima_share  descent/dist(start)  descent/dist(all cells)  stuck"
    );
    let variants = GuideKind::ALL.into_iter().flat_map(|kind| {
        let ties: &[Ties] = if kind == GuideKind::Distance {
            &[Ties::Additive]
        } else {
            &Ties::ALL
        };
        ties.iter().map(move |&t| (kind, t))
    });
    for (kind, ties) in variants {
        let t = Instant::now();
        let g = Guides::with_ties(&inst, kind, ties).expect("guides");
        let build = t.elapsed().as_secs_f64() * 1000.0;
        let flat = g.flat_share(&inst);
        let (mut minima, mut cells) = (0usize, 0usize);
        for i in 0..inst.agents() {
            let c = inst.component(inst.goals[i]);
            for v in 0..inst.vertex_count() as u32 {
                if inst.component(v) != c {
                    continue;
                }
                cells += 1;
                if v != inst.goals[i] && !inst.neighbors(v).iter().any(|&u| g.prefers(i, u, v)) {
                    minima += 1;
                }
            }
        }
        // Greedy descent: always step to the best neighbour (no other agents).
        let descend = |i: usize, from: u32| -> Option<usize> {
            let (mut v, mut steps) = (from, 0usize);
            while v != inst.goals[i] {
                let best = inst
                    .neighbors(v)
                    .iter()
                    .copied()
                    .min_by(|&a, &b| g.key(i, v, a).partial_cmp(&g.key(i, v, b)).unwrap())?;
                if !g.prefers(i, best, v) || steps > 4 * inst.vertex_count() {
                    return None;
                }
                v = best;
                steps += 1;
            }
            Some(steps)
        };
        let (mut r_start, mut n_start, mut r_all, mut n_all, mut stuck) = (0.0, 0, 0.0, 0, 0);
        for i in 0..inst.agents().min(100) {
            let d0 = g.distance(i, inst.starts[i]);
            if d0 > 0 {
                match descend(i, inst.starts[i]) {
                    Some(s) => {
                        r_start += s as f64 / f64::from(d0);
                        n_start += 1;
                    }
                    None => stuck += 1,
                }
            }
            for v in (0..inst.vertex_count() as u32).step_by(7) {
                let d = g.distance(i, v);
                if d == 0 || d == u32::MAX {
                    continue;
                }
                match descend(i, v) {
                    Some(s) => {
                        r_all += s as f64 / f64::from(d);
                        n_all += 1;
                    }
                    None => stuck += 1,
                }
            }
        }
        println!(
            "{:<18} {:>8.1}  {:>10.4}  {:>12.6}  {:>19.3}  {:>23.3}  {:>5}",
            format!(
                "{}/{}",
                kind.name(),
                if kind == GuideKind::Distance {
                    "-"
                } else {
                    ties.name()
                }
            ),
            build,
            flat,
            minima as f64 / cells as f64,
            r_start / f64::from(n_start.max(1)),
            r_all / f64::from(n_all.max(1)),
            stuck
        );
    }
}
