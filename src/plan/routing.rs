//! Routing on the fly (paper §6): a packet forwarded hop by hop through routers whose potentials
//! are still settling, while routers fail.
//!
//! Every vertex is a router holding a potential. The target is fixed at 0 and the router that
//! holds the packet at 1. In the **decentralized** mode each hop is one round of the paper's
//! procedure:
//!
//! 1. `faults_per_hop` random routers other than the holder and the target go down for this
//!    round: their links carry nothing, they do not update and cannot take the packet;
//! 2. the holder is fixed at 1;
//! 3. `sweeps` times, every other working router (in a fresh random order each sweep: the
//!    updates are asynchronous) replaces its potential by the conductance-weighted mean of its
//!    working neighbours' last reported potentials, update (18). The router that just passed
//!    the packet on still reports 1 until its own update;
//! 4. the holder forwards the packet to the working neighbour with the largest positive flow
//!    `(1 − V_j) / C_hj`; if none has positive flow the packet stays for this round.
//!
//! Start potentials are uniform in `(0, 1)`. A trial ends when the packet reaches the target or
//! after `max_hops` rounds. The paper's procedure is one sweep per hop; with many sweeps and no
//! faults every hop follows the converged field of the current holder.
//!
//! In the **centralized** mode the routers first converge (the field is solved exactly) and a
//! central agent lays the whole path at once by following the largest positive flow from the
//! source (Props. 3, 4); every trial lays the same path, and faults do not apply.
//!
//! Trials are independent and deterministic in the seed: trial `k` draws from a ChaCha8 stream
//! `k` of `seed`, so results do not depend on how many threads run them.

use std::collections::BTreeMap;

use rand::seq::SliceRandom;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use crate::field::{FieldError, PairSolver, descent_path};
use crate::graph::Graph;

/// How the path is laid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Mode {
    /// Hop by hop while the potentials settle (the paper's decentralized procedure).
    #[default]
    Decentralized,
    /// Converge first, then lay the whole path in one shot.
    Centralized,
}

/// Parameters of a routing experiment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoutingOptions {
    /// Number of independent trials.
    pub trials: usize,
    /// Routers down at each hop (decentralized mode only).
    pub faults_per_hop: usize,
    /// Seed of the random start potentials, fault choices and update orders.
    pub seed: u64,
    /// Asynchronous update rounds per hop (the paper's procedure: 1).
    pub sweeps: usize,
    /// Rounds after which an undelivered packet counts as lost.
    pub max_hops: usize,
    /// Decentralized or centralized.
    pub mode: Mode,
}

impl Default for RoutingOptions {
    fn default() -> Self {
        RoutingOptions {
            trials: 1000,
            faults_per_hop: 0,
            seed: 0,
            sweeps: 1,
            max_hops: 1000,
            mode: Mode::Decentralized,
        }
    }
}

/// Errors from setting up a routing experiment.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RoutingError {
    /// A vertex outside the graph.
    #[error("vertex {0} is not in the graph")]
    UnknownVertex(usize),
    /// The packet starts at the target.
    #[error("source and target are the same vertex {0}")]
    SameVertex(usize),
    /// No path joins source and target.
    #[error("source {0} and target {1} are not connected")]
    NotConnected(usize, usize),
    /// More faults per hop than routers that may fail.
    #[error(
        "{faults} faults per hop but only {available} routers besides the holder and the target"
    )]
    TooManyFaults {
        /// Requested faults per hop.
        faults: usize,
        /// Routers other than the holder and the target.
        available: usize,
    },
    /// Faults were asked for in the centralized mode, which lays the path in one shot.
    #[error(
        "faults per hop apply to the decentralized mode; the centralized mode lays the whole path from the converged field"
    )]
    FaultsInCentralizedMode,
    /// Zero trials, or zero sweeps per hop.
    #[error("{0} must be at least 1")]
    Zero(&'static str),
    /// The field for the centralized mode could not be solved.
    #[error(transparent)]
    Field(#[from] FieldError),
}

/// One packet's journey.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Trial {
    /// Whether the packet reached the target within the round limit.
    pub delivered: bool,
    /// Number of forwards (hops) made.
    pub hops: usize,
    /// Rounds in which the holder found no working neighbour with positive flow.
    pub waits: usize,
    /// The routers that held the packet, from the source on.
    pub path: Vec<usize>,
}

/// The trials of an experiment and their statistics.
#[derive(Debug, Clone, PartialEq)]
pub struct RoutingReport {
    /// Every trial, in trial order.
    pub trials: Vec<Trial>,
}

impl RoutingReport {
    /// Number of delivered packets.
    pub fn delivered(&self) -> usize {
        self.trials.iter().filter(|t| t.delivered).count()
    }

    /// Delivered packets over trials.
    pub fn delivery_rate(&self) -> f64 {
        self.delivered() as f64 / self.trials.len() as f64
    }

    /// Mean, minimum and maximum hop count over the delivered trials (`None` if none was).
    pub fn hop_stats(&self) -> Option<(f64, usize, usize)> {
        let hops: Vec<usize> = self
            .trials
            .iter()
            .filter(|t| t.delivered)
            .map(|t| t.hops)
            .collect();
        let min = *hops.iter().min()?;
        let max = *hops.iter().max()?;
        Some((
            hops.iter().sum::<usize>() as f64 / hops.len() as f64,
            min,
            max,
        ))
    }

    /// Hop count → number of delivered trials with that count (the paper's Fig. 14).
    pub fn histogram(&self) -> BTreeMap<usize, usize> {
        let mut h = BTreeMap::new();
        for t in self.trials.iter().filter(|t| t.delivered) {
            *h.entry(t.hops).or_insert(0) += 1;
        }
        h
    }

    /// Distinct paths of the delivered trials with how many trials took each, most frequent
    /// first (ties by path).
    pub fn path_counts(&self) -> Vec<(Vec<usize>, usize)> {
        let mut counts: BTreeMap<&[usize], usize> = BTreeMap::new();
        for t in self.trials.iter().filter(|t| t.delivered) {
            *counts.entry(&t.path).or_insert(0) += 1;
        }
        let mut out: Vec<(Vec<usize>, usize)> =
            counts.into_iter().map(|(p, c)| (p.to_vec(), c)).collect();
        out.sort_by(|a, b| b.1.cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
        out
    }
}

/// Runs `options.trials` routing trials from `source` to `target` (in parallel).
///
/// # Errors
/// Unknown vertices, `source == target`, not connected, zero trials or sweeps, more faults than
/// routers that may fail, faults in the centralized mode.
///
/// # Complexity
/// Decentralized: `O(max_hops · sweeps · E)` per trial at worst. Centralized: one field solve.
///
/// # Example
/// ```
/// use sbp::graph::Graph;
/// use sbp::plan::routing::{RoutingOptions, route};
/// let g = Graph::from_edges(4, [(0, 1, 1.0), (1, 3, 1.0), (0, 2, 1.0), (2, 3, 3.0)]).unwrap();
/// let options = RoutingOptions { trials: 50, faults_per_hop: 1, ..Default::default() };
/// let report = route(&g, 0, 3, &options).unwrap();
/// assert_eq!(report.trials.len(), 50);
/// ```
pub fn route(
    graph: &Graph,
    source: usize,
    target: usize,
    options: &RoutingOptions,
) -> Result<RoutingReport, RoutingError> {
    let n = graph.vertex_count();
    for v in [source, target] {
        if v >= n {
            return Err(RoutingError::UnknownVertex(v));
        }
    }
    if source == target {
        return Err(RoutingError::SameVertex(source));
    }
    let (component, _) = graph.components();
    if component[source] != component[target] {
        return Err(RoutingError::NotConnected(source, target));
    }
    if options.trials == 0 {
        return Err(RoutingError::Zero("the number of trials"));
    }
    if options.sweeps == 0 {
        return Err(RoutingError::Zero("the number of sweeps per hop"));
    }
    match options.mode {
        Mode::Centralized => {
            if options.faults_per_hop > 0 {
                return Err(RoutingError::FaultsInCentralizedMode);
            }
            let trial = centralized(graph, source, target)?;
            Ok(RoutingReport {
                trials: vec![trial; options.trials],
            })
        }
        Mode::Decentralized => {
            if options.faults_per_hop > n - 2 {
                return Err(RoutingError::TooManyFaults {
                    faults: options.faults_per_hop,
                    available: n - 2,
                });
            }
            let trials = (0..options.trials)
                .into_par_iter()
                .map(|k| decentralized(graph, source, target, options, k as u64))
                .collect();
            Ok(RoutingReport { trials })
        }
    }
}

/// The centralized mode: converge, then lay the whole path along the largest positive flows.
///
/// # Errors
/// A field error (a component without source or target).
///
/// # Complexity
/// One factorization and solve, then `O(sum of degrees on the path)`.
pub fn centralized(graph: &Graph, source: usize, target: usize) -> Result<Trial, RoutingError> {
    let solver = PairSolver::new(graph)?;
    solver.require_no_contraction()?;
    let field = solver.field(source, target)?;
    let path = descent_path(graph, &field.field, source, |v| v == target);
    Ok(Trial {
        delivered: path.last() == Some(&target),
        hops: path.len() - 1,
        waits: 0,
        path,
    })
}

/// Trial number `trial` of the decentralized mode (see the module docs for the procedure).
///
/// # Complexity
/// `O(max_hops · sweeps · E)` at worst.
pub fn decentralized(
    graph: &Graph,
    source: usize,
    target: usize,
    options: &RoutingOptions,
    trial: u64,
) -> Trial {
    let n = graph.vertex_count();
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    rng.set_stream(trial);
    let mut v: Vec<f64> = (0..n)
        .map(|_| {
            loop {
                let x: f64 = rng.random_range(0.0..1.0);
                if x > 0.0 {
                    break x;
                }
            }
        })
        .collect();
    v[target] = 0.0;
    let mut down = vec![false; n];
    let mut holder = source;
    let mut path = vec![source];
    let (mut hops, mut waits) = (0, 0);
    let mut others: Vec<usize> = Vec::with_capacity(n);
    for _ in 0..options.max_hops {
        v[holder] = 1.0;
        // Routers other than the holder and the target: the fault candidates, and (when up)
        // the routers that update.
        others.clear();
        others.extend((0..n).filter(|&x| x != holder && x != target));
        if options.faults_per_hop > 0 {
            let picks = rand::seq::index::sample(&mut rng, others.len(), options.faults_per_hop);
            for i in picks.iter() {
                down[others[i]] = true;
            }
        }
        others.retain(|&x| !down[x]);
        for _ in 0..options.sweeps {
            others.shuffle(&mut rng);
            for &x in &others {
                let (mut weighted, mut total) = (0.0, 0.0);
                for nb in graph.neighbors(x) {
                    if !down[nb.vertex] {
                        weighted += v[nb.vertex] / nb.cost;
                        total += 1.0 / nb.cost;
                    }
                }
                if total > 0.0 {
                    v[x] = weighted / total;
                }
            }
        }
        let mut best: Option<(f64, usize)> = None;
        for nb in graph.neighbors(holder) {
            if down[nb.vertex] {
                continue;
            }
            let flow = (1.0 - v[nb.vertex]) / nb.cost;
            if flow > 0.0 && best.is_none_or(|(f, _)| flow > f) {
                best = Some((flow, nb.vertex));
            }
        }
        down.fill(false);
        match best {
            Some((_, next)) => {
                holder = next;
                path.push(next);
                hops += 1;
                if next == target {
                    return Trial {
                        delivered: true,
                        hops,
                        waits,
                        path,
                    };
                }
            }
            None => waits += 1,
        }
    }
    Trial {
        delivered: false,
        hops,
        waits,
        path,
    }
}
