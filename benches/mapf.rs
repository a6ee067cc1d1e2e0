//! MAPF benchmark: time to the first solution on all 461 agents of
//! `random-32-32-10-random-1` and 800 agents of `warehouse-10-20-10-2-1-random-1` (guides and
//! search, as `sbp mapf` runs them, seed 0), for the distance guide (alone and with three PIBT
//! draws per successor) and the field-all guide.
//!
//! Before timing, each configuration is solved once and its first-solution SOC/LB printed
//! next to the floors (under 1 s and 5 s; SOC/LB at most 2.6 and 2.7) with the verdict; the
//! run fails if a plan is not found.
//!
//! The `mapf_lns` group then runs the default `sbp mapf` configuration (distance guide, LNS
//! refinement on both cores) with time limits of 1 s and 10 s on the same two instances, once
//! each, and prints the first-solution time and SOC/LB and the SOC/LB reached (reported, not
//! sampled).
//!
//! The `mapf_guides` group times the distance guides of 1 000 agents on the 256×257 map
//! `den520d` (one breadth-first search per agent on both cores): the
//! part of a first plan that grows with agents × cells (at 10 000 agents about a third of it).
//!
//! `cargo bench --bench mapf` (about 3 minutes on a quiet 2-core machine;
//! `cargo bench --bench mapf -- mapf_guides` for the guides alone)

use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use sbp::mapf::{GuideKind, Guides, Instance, MapfOptions, MapfStatus, Refine, solve};
use sbp::puzzle::Board;
use sbp::puzzle::movingai::{Agents, read_map_file, read_scen_file};

struct Case {
    name: &'static str,
    map: Board,
    agents: Agents,
    time_floor: Duration,
    soc_floor: f64,
}

fn case(name: &'static str, n: usize, time_floor: f64, soc_floor: f64) -> Case {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/data/maps");
    let map = read_map_file(format!("{dir}/{name}.map").as_ref()).expect("map");
    let scen = read_scen_file(format!("{dir}/scen/{name}-random-1.scen").as_ref()).expect("scen");
    let agents = scen.agents(&map, n).expect("agents");
    Case {
        name,
        map,
        agents,
        time_floor: Duration::from_secs_f64(time_floor),
        soc_floor,
    }
}

fn options(guide: GuideKind, samples: usize) -> MapfOptions {
    MapfOptions {
        guide,
        samples,
        time_limit: Some(Duration::from_secs(60)),
        ..MapfOptions::default()
    }
}

fn first_solution(c: &mut Criterion) {
    let cases = [
        case("random-32-32-10", 461, 1.0, 2.6),
        case("warehouse-10-20-10-2-1", 800, 5.0, 2.7),
    ];
    let mut group = c.benchmark_group("mapf_first_solution");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(20));
    for case in &cases {
        for (guide, samples) in [
            (GuideKind::Distance, 1),
            (GuideKind::Distance, 3),
            (GuideKind::FieldAll, 1),
        ] {
            let report = solve(&case.map, &case.agents, &options(guide, samples)).expect("solve");
            assert_eq!(report.status, MapfStatus::Solved, "{} {guide:?}", case.name);
            let first = report.first.as_ref().expect("first solution");
            let ratio = first.costs.soc as f64 / report.soc_lb as f64;
            let meets = first.elapsed <= case.time_floor && ratio <= case.soc_floor;
            println!(
                "{} {} agents, {} ×{samples}: first solution {:.0} ms (floor {:.0} ms), SOC/LB {:.3} (floor {}), makespan/LB {:.3}: {}",
                case.name,
                case.agents.starts.len(),
                guide.name(),
                first.elapsed.as_secs_f64() * 1000.0,
                case.time_floor.as_secs_f64() * 1000.0,
                ratio,
                case.soc_floor,
                first.costs.makespan as f64 / report.makespan_lb as f64,
                if meets {
                    "meets the floors"
                } else {
                    "MISSES a floor"
                },
            );
            let name = format!("{}/{}-x{samples}", case.name, guide.name());
            group.bench_function(name, |b| {
                b.iter(|| {
                    let r =
                        solve(&case.map, &case.agents, &options(guide, samples)).expect("solve");
                    assert_eq!(r.status, MapfStatus::Solved);
                    r.first.map(|f| f.elapsed)
                });
            });
        }
    }
    group.finish();
}

/// SOC/LB after 1 s and 10 s of LNS refinement (the time limit covers guides, first solution
/// and refinement), with the first solution's time and SOC/LB: one run each, reported, not
/// sampled (a 10 s anytime run sampled ten times would take minutes per case).
fn refined(_: &mut Criterion) {
    let cases = [
        case("random-32-32-10", 461, 1.0, 2.6),
        case("warehouse-10-20-10-2-1", 800, 5.0, 2.7),
    ];
    for case in &cases {
        for limit in [1u64, 10] {
            let options = MapfOptions {
                refine: Refine::Lns,
                time_limit: Some(Duration::from_secs(limit)),
                ..MapfOptions::default()
            };
            let r = solve(&case.map, &case.agents, &options).expect("solve");
            assert_eq!(r.status, MapfStatus::Solved);
            let (first, best) = (r.first.expect("first"), r.best.expect("best"));
            let lb = r.soc_lb as f64;
            println!(
                "mapf_lns {} {} agents, --time-limit {limit}: first solution {:.0} ms SOC/LB {:.3}; after {:.2} s SOC/LB {:.3} ({} rounds, {} gains, {} threads)",
                case.name,
                case.agents.starts.len(),
                first.elapsed.as_secs_f64() * 1000.0,
                first.costs.soc as f64 / lb,
                r.elapsed.as_secs_f64(),
                best.costs.soc as f64 / lb,
                r.lns.as_ref().map_or(0, |l| l.rounds),
                r.lns.as_ref().map_or(0, |l| l.improved),
                rayon::current_num_threads(),
            );
        }
    }
}

fn guides(c: &mut Criterion) {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/data/maps/large");
    let map = read_map_file(format!("{dir}/den520d.map").as_ref()).expect("map");
    let scen = read_scen_file(format!("{dir}/scen/den520d-seeded-1.scen").as_ref()).expect("scen");
    let agents = scen.agents(&map, 1000).expect("agents");
    let inst = Instance::new(&map, &agents);
    let mut group = c.benchmark_group("mapf_guides");
    group.sample_size(10);
    group.bench_function("den520d-1000-distance", |b| {
        b.iter(|| Guides::new(&inst, GuideKind::Distance).expect("guides"));
    });
    group.finish();
}

criterion_group!(lns, refined);
criterion_group!(guide_tables, guides);
criterion_group!(benches, first_solution);
criterion_main!(benches, lns, guide_tables);
