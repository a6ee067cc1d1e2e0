//! Routing on the fly beyond the paper's example: a graph where the decentralized procedure
//! loops (`puzzles/graphs/routing-pingpong.txt`), and argument checking.

use std::path::Path;

use sbp::graph::{LabeledGraph, read_graph_file};
use sbp::plan::routing::{Mode, RoutingError, RoutingOptions, route};

fn pingpong() -> (LabeledGraph, usize, usize) {
    let g = read_graph_file(Path::new("puzzles/graphs/routing-pingpong.txt")).unwrap();
    let (p, t) = (g.vertex("P").unwrap(), g.vertex("T").unwrap());
    (g, p, t)
}

#[test]
fn settled_fields_bounce_the_packet_between_two_routers() {
    let (g, p, t) = pingpong();
    let h = g.vertex("H").unwrap();
    let options = RoutingOptions {
        trials: 50,
        sweeps: 200,
        max_hops: 100,
        ..Default::default()
    };
    let report = route(&g.graph, p, t, &options).unwrap();
    assert_eq!(report.delivered(), 0);
    for trial in &report.trials {
        assert_eq!(trial.hops, 100);
        for (k, &v) in trial.path.iter().enumerate() {
            assert_eq!(v, if k % 2 == 0 { p } else { h });
        }
    }
}

#[test]
fn one_sweep_per_hop_mostly_bounces_too() {
    let (g, p, t) = pingpong();
    let options = RoutingOptions {
        trials: 1000,
        max_hops: 200,
        ..Default::default()
    };
    let report = route(&g.graph, p, t, &options).unwrap();
    let rate = report.delivery_rate();
    assert!(rate > 0.0 && rate < 0.5, "delivery rate {rate}");
    // Whatever is delivered went straight down one of P's own routes.
    for (path, _) in report.path_counts() {
        assert_eq!(path.len(), 3);
        assert_eq!(path[0], p);
    }
}

#[test]
fn centralized_mode_and_faults_deliver() {
    let (g, p, t) = pingpong();
    let central = RoutingOptions {
        trials: 3,
        mode: Mode::Centralized,
        ..Default::default()
    };
    let report = route(&g.graph, p, t, &central).unwrap();
    assert_eq!(report.delivered(), 3);
    let labels: Vec<&str> = report.trials[0].path.iter().map(|&v| g.label(v)).collect();
    assert_eq!(labels, ["P", "H", "y1", "T"]);
    let faulty = RoutingOptions {
        trials: 500,
        sweeps: 200,
        faults_per_hop: 1,
        max_hops: 200,
        ..Default::default()
    };
    assert_eq!(route(&g.graph, p, t, &faulty).unwrap().delivered(), 500);
}

#[test]
fn bad_options_are_errors() {
    let (g, p, t) = pingpong();
    let run = |o: RoutingOptions| route(&g.graph, p, t, &o).unwrap_err();
    let base = RoutingOptions::default();
    assert_eq!(
        run(RoutingOptions {
            faults_per_hop: 6,
            ..base
        }),
        RoutingError::TooManyFaults {
            faults: 6,
            available: 5
        }
    );
    assert_eq!(
        run(RoutingOptions {
            mode: Mode::Centralized,
            faults_per_hop: 1,
            ..base
        }),
        RoutingError::FaultsInCentralizedMode
    );
    assert!(matches!(
        run(RoutingOptions { sweeps: 0, ..base }),
        RoutingError::Zero(_)
    ));
    assert!(matches!(
        run(RoutingOptions { trials: 0, ..base }),
        RoutingError::Zero(_)
    ));
    assert_eq!(
        route(&g.graph, p, p, &base).unwrap_err(),
        RoutingError::SameVertex(p)
    );
}
