//! The graph-planner study: on seeded random graphs, how often M* is optimal and by how much it
//! misses when it is not, whether its `dag` and `relax` realizations agree, and how many nodes
//! A* expands with each bound against Dijkstra's order.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use crate::field::{FieldError, PairSolver};
use crate::graph::Graph;
use crate::graph::random::{random_connected, random_geometric, random_grid};
use crate::plan::astar::{AStarBound, AStarError, astar};
use crate::plan::mstar::{FlowDag, MStarError, dag_path, relax};
use crate::plan::shortest_path;

/// Costs closer than this (relative) count as equal.
pub const COST_TOLERANCE: f64 = 1e-9;

/// A random graph family.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Family {
    /// Square four-neighbour grid of about `nodes` cells, costs uniform in `[1, 10)`.
    Grid,
    /// Random recursive tree plus `nodes` random chords (mean degree about 4), costs uniform in
    /// `[1, 10)`.
    Random,
    /// Random geometric graph in the unit square with mean degree about 8, Euclidean costs.
    Geometric,
}

impl Family {
    /// The family's name as the CLI spells it.
    pub fn name(self) -> &'static str {
        match self {
            Family::Grid => "grid",
            Family::Random => "random",
            Family::Geometric => "geometric",
        }
    }

    /// One graph of the family with about `nodes` vertices, deterministic in `seed`.
    ///
    /// # Complexity
    /// Grid and random: `O(n log n)`; geometric: `O(n²)`.
    pub fn generate(self, nodes: usize, seed: u64) -> Graph {
        match self {
            Family::Grid => {
                let side = ((nodes as f64).sqrt().round() as usize).max(2);
                random_grid(side, side, seed).graph
            }
            Family::Random => random_connected(nodes.max(2), nodes, seed),
            Family::Geometric => {
                let n = nodes.max(2);
                let radius = (8.0 / (std::f64::consts::PI * n as f64)).sqrt();
                random_geometric(n, radius, seed)
            }
        }
    }
}

/// Parameters of a study.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StudyOptions {
    /// Graph family.
    pub family: Family,
    /// About this many vertices per graph.
    pub nodes: usize,
    /// Number of graphs (one random source/target pair each).
    pub count: usize,
    /// Master seed.
    pub seed: u64,
    /// Run A* with [`AStarBound::CeqPruned`] only on graphs with at most this many vertices (it
    /// factors a reduced graph per generated path).
    pub pruned_limit: usize,
}

/// Errors from a study.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StudyError {
    /// Fewer than two vertices asked for, or no graphs.
    #[error("a study needs at least 2 nodes and 1 graph")]
    TooSmall,
    /// A field solve failed.
    #[error(transparent)]
    Field(#[from] FieldError),
    /// M* failed.
    #[error(transparent)]
    MStar(#[from] MStarError),
    /// A* failed.
    #[error(transparent)]
    AStar(#[from] AStarError),
}

/// The measurements on one graph.
#[derive(Debug, Clone, PartialEq)]
pub struct InstanceResult {
    /// Vertices of the graph.
    pub vertices: usize,
    /// Edges of the graph.
    pub edges: usize,
    /// Source and target.
    pub pair: (usize, usize),
    /// Dijkstra's cost.
    pub dijkstra: f64,
    /// M* cost (`dag` realization).
    pub mstar: f64,
    /// M* cost (`relax` realization).
    pub mstar_relax: f64,
    /// Whether `dag` and `relax` returned the same path.
    pub same_path: bool,
    /// A* cost and expansions with [`AStarBound::Zero`], [`AStarBound::Ceq`] and (if run)
    /// [`AStarBound::CeqPruned`].
    pub astar: [Option<(f64, usize)>; 3],
}

impl InstanceResult {
    /// M*'s relative excess over the optimum, `(mstar − dijkstra) / dijkstra`.
    pub fn excess(&self) -> f64 {
        (self.mstar - self.dijkstra) / self.dijkstra
    }

    /// Whether M* found an optimal path.
    pub fn mstar_optimal(&self) -> bool {
        self.excess() <= COST_TOLERANCE
    }
}

/// All measurements of a study.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyReport {
    /// The options it ran with.
    pub options: StudyOptions,
    /// One result per graph, in instance order.
    pub instances: Vec<InstanceResult>,
}

/// Summary of one A* bound over a study.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundSummary {
    /// Instances the bound ran on.
    pub runs: usize,
    /// Instances where its cost equals Dijkstra's.
    pub optimal: usize,
    /// Mean node expansions.
    pub mean_expanded: f64,
    /// Total expansions over total expansions with [`AStarBound::Zero`] on the same instances.
    pub ratio_to_zero: f64,
}

impl StudyReport {
    /// Number of graphs where M* is optimal.
    pub fn mstar_optimal(&self) -> usize {
        self.instances.iter().filter(|i| i.mstar_optimal()).count()
    }

    /// Mean relative excess of M* over all graphs.
    pub fn mean_excess(&self) -> f64 {
        self.instances
            .iter()
            .map(InstanceResult::excess)
            .sum::<f64>()
            / self.instances.len() as f64
    }

    /// Mean relative excess of M* over the graphs where it is not optimal (`None` if none).
    pub fn mean_excess_when_suboptimal(&self) -> Option<f64> {
        let miss: Vec<f64> = self
            .instances
            .iter()
            .filter(|i| !i.mstar_optimal())
            .map(InstanceResult::excess)
            .collect();
        (!miss.is_empty()).then(|| miss.iter().sum::<f64>() / miss.len() as f64)
    }

    /// Largest relative excess of M*.
    pub fn max_excess(&self) -> f64 {
        self.instances
            .iter()
            .map(InstanceResult::excess)
            .fold(0.0, f64::max)
    }

    /// Graphs where `dag` and `relax` return the same path, and where their costs agree.
    pub fn dag_relax_agreement(&self) -> (usize, usize) {
        let paths = self.instances.iter().filter(|i| i.same_path).count();
        let costs = self
            .instances
            .iter()
            .filter(|i| (i.mstar - i.mstar_relax).abs() <= COST_TOLERANCE * i.mstar)
            .count();
        (paths, costs)
    }

    /// Summary of the bound at index `k` (0 zero, 1 ceq, 2 ceq-pruned).
    ///
    /// # Panics
    /// When `k` is not the index of one of the study's bounds.
    pub fn bound_summary(&self, k: usize) -> BoundSummary {
        let runs: Vec<&InstanceResult> = self
            .instances
            .iter()
            .filter(|i| i.astar[k].is_some())
            .collect();
        let expanded = |i: &InstanceResult, b: usize| i.astar[b].map_or(0, |(_, e)| e);
        let total: usize = runs.iter().map(|i| expanded(i, k)).sum();
        let zero: usize = runs.iter().map(|i| expanded(i, 0)).sum();
        BoundSummary {
            runs: runs.len(),
            optimal: runs
                .iter()
                .filter(|i| {
                    let (c, _) = i.astar[k].expect("filtered");
                    (c - i.dijkstra).abs() <= COST_TOLERANCE * i.dijkstra
                })
                .count(),
            mean_expanded: total as f64 / runs.len().max(1) as f64,
            ratio_to_zero: total as f64 / zero.max(1) as f64,
        }
    }
}

/// Runs the study: `count` graphs of `family`, in parallel.
///
/// # Errors
/// [`StudyError::TooSmall`], or a planner failure (not expected on connected graphs).
///
/// # Complexity
/// Per graph: one factorization, Dijkstra, M*, A* with two or three bounds — the `ceq` bound
/// one solve per generated vertex, the pruned bound one factorization per generated path.
pub fn study(options: &StudyOptions) -> Result<StudyReport, StudyError> {
    if options.nodes < 2 || options.count == 0 {
        return Err(StudyError::TooSmall);
    }
    let instances = (0..options.count)
        .into_par_iter()
        .map(|k| instance(options, k as u64))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(StudyReport {
        options: *options,
        instances,
    })
}

/// Graph number `k` of the study and its measurements.
fn instance(options: &StudyOptions, k: u64) -> Result<InstanceResult, StudyError> {
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    rng.set_stream(k);
    let g = options.family.generate(options.nodes, rng.random());
    let n = g.vertex_count();
    let s = rng.random_range(0..n);
    let t = loop {
        let t = rng.random_range(0..n);
        if t != s {
            break t;
        }
    };
    let reference = shortest_path(&g, s, t).expect("generated graphs are connected");
    let field = PairSolver::new(&g)?.field(s, t)?;
    let dag = FlowDag::new(&g, &field.field);
    let dag_route = dag_path(&dag, s, t)?;
    let relax_route = relax(&dag, s, t)?.0;
    let cost = |p: &[usize]| g.path_cost(p).expect("M* paths are graph paths");
    let mut astar_runs = [None; 3];
    for (slot, bound) in [AStarBound::Zero, AStarBound::Ceq, AStarBound::CeqPruned]
        .into_iter()
        .enumerate()
    {
        if bound == AStarBound::CeqPruned && n > options.pruned_limit {
            continue;
        }
        let r = astar(&g, s, t, bound)?;
        astar_runs[slot] = Some((r.route.cost, r.expanded));
    }
    Ok(InstanceResult {
        vertices: n,
        edges: g.edge_count(),
        pair: (s, t),
        dijkstra: reference.cost,
        mstar: cost(&dag_route),
        mstar_relax: cost(&relax_route),
        same_path: dag_route == relax_route,
        astar: astar_runs,
    })
}
