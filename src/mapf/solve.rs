//! The MAPF planner end to end: the instance, the guides, the LaCAM search, and the plans it
//! found, each checked by [`validate`] before it is returned.

use std::time::{Duration, Instant};

use super::guide::{GuideError, GuideKind, Guides, Ties};
use super::instance::Instance;
use super::lacam::{Objective, SearchOptions, SearchStatus, Solution, search_with};
use super::lns::{Destroy, LnsOptions, LnsStats, refine_owned};
use super::plan::{Plan, PlanCosts, PlanError, Rules, validate};
use super::scatter::{self, ScatterOptions};
use crate::puzzle::Board;
use crate::puzzle::movingai::Agents;

/// What the planner is asked to do.
#[derive(Debug, Clone)]
pub struct MapfOptions {
    /// The guide each agent ranks its cells by.
    pub guide: GuideKind,
    /// How a harmonic guide's flat regions are resolved.
    pub ties: Ties,
    /// What the refinement minimises.
    pub objective: Objective,
    /// Whether rotations are allowed.
    pub rules: Rules,
    /// Total time for guides and search (`None`: no limit).
    pub time_limit: Option<Duration>,
    /// Seed of the planner's randomness.
    pub seed: u64,
    /// What improves the first solution until the time limit.
    pub refine: Refine,
    /// How the LNS refiner chooses its groups.
    pub destroy: Destroy,
    /// Agents per LNS group.
    pub group_size: usize,
    /// The LNS refiner stops after this many rounds in a row without a gain (`0`: never).
    pub stall_rounds: u64,
    /// Use PIBT's swap operation.
    pub swap: bool,
    /// PIBT draws per successor (the best by edge cost plus heuristic is kept; drawn in
    /// parallel). `0`: [`AUTO_SAMPLES`] for at most [`AUTO_SAMPLES_AGENTS`] agents, else 1.
    pub samples: usize,
    /// Space-utilisation paths PIBT follows first ([`super::scatter`]): their
    /// margin over the shortest path, `None` for none. Used with [`GuideKind::Distance`] only.
    pub scatter: Option<u32>,
}

/// PIBT draws per successor under `samples: 0` on small instances.
pub const AUTO_SAMPLES: usize = 4;

/// The most agents for which `samples: 0` draws [`AUTO_SAMPLES`] (above, one draw: each
/// draw costs a PIBT step over all agents).
pub const AUTO_SAMPLES_AGENTS: usize = 1000;

/// The scatter margin of [`MapfOptions::default`].
pub const DEFAULT_SCATTER_MARGIN: u32 = 10;

/// Share of the time left after the guides that the scatter paths may take at most.
pub const SCATTER_SHARE: f64 = 0.25;

/// With [`Refine::Lns`], the share of the time left after the guides within which the
/// scatter's first round must fit for the scatter to be built before the first solution
/// (it may then go on to [`SCATTER_SHARE`]); a dearer scatter is built after the first plan
/// ([`LATE_SCATTER_SHARE`]), so that the first plan is out early. Measured on den520d (10 s,
/// quiet machine): with 4 000 agents a round takes about 0.6 s; built first, the scatter put
/// the first plan at 3.8 s and reached SOC/LB 1.79–1.81 after 10 s, built late the first plan
/// came at 1.2–1.5 s and reached 1.77. With 1 000 agents (a round about 0.13 s) it still
/// comes first: its first plan is 1.03× the bound, 1.35× without it.
pub const FIRST_ROUND_SHARE_WITH_LNS: f64 = 0.05;

/// With [`Refine::Lns`], the largest sum of the agents' shortest distances (the sum-of-costs
/// lower bound) for which the scatter may be built before the first solution; above it the
/// scatter always comes after the first plan, whatever [`FIRST_ROUND_SHARE_WITH_LNS`]'s
/// timing says. A round's work grows with this sum: on den520d 1 000 agents (177 922) take
/// about 0.13 s a round and 4 000 (706 671) about 0.6 s, close enough to the timing rule's
/// 0.48 s that the load decided which side of it the run fell on (a first plan at 0.9 s or at
/// 3.5 s in two runs back to back, 2026-12-22). The bound makes the choice a property of the
/// instance, not of the machine's load.
pub const SCATTER_FIRST_MAX_LB: usize = 400_000;

/// With [`Refine::Lns`], when the scatter did not fit before the first solution: the share of
/// the time left after it (less three times the first search's time, kept for the second
/// search)
/// that a scatter built then may take; the search is then run again along its paths and the
/// cheaper plan is refined.
pub const LATE_SCATTER_SHARE: f64 = 0.9;

impl Default for MapfOptions {
    fn default() -> Self {
        MapfOptions {
            guide: GuideKind::Distance,
            ties: Ties::default(),
            objective: Objective::Soc,
            rules: Rules::default(),
            time_limit: Some(Duration::from_secs(10)),
            seed: 0,
            refine: Refine::None,
            destroy: Destroy::Adaptive,
            group_size: 8,
            stall_rounds: 2000,
            swap: true,
            samples: 0,
            scatter: Some(DEFAULT_SCATTER_MARGIN),
        }
    }
}

/// What runs after the first solution, until the time limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Refine {
    /// Stop at the first solution.
    #[default]
    None,
    /// LaCAM*: the search goes on, rewiring and pruning ([`SearchOptions::refine`]).
    LacamStar,
    /// Large neighbourhood search over groups of agents ([`refine`](super::lns::refine)).
    Lns,
}

impl Refine {
    /// The name used on the command line and in records.
    pub fn name(self) -> &'static str {
        match self {
            Refine::None => "none",
            Refine::LacamStar => "lacam-star",
            Refine::Lns => "lns",
        }
    }
}

/// How a MAPF run ended (the exit-code contract: solved 0, not solved 1, unsolvable 3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MapfStatus {
    /// A validated plan was found.
    Solved,
    /// The time or memory ran out first.
    Failed,
    /// Proven unsolvable.
    Unsolvable,
}

/// A validated plan and its costs.
#[derive(Debug, Clone, PartialEq)]
pub struct FoundPlan {
    /// The plan (cells, row-major).
    pub plan: Plan,
    /// Its sum of costs and makespan.
    pub costs: PlanCosts,
    /// Time from the start of the run (guides included).
    pub elapsed: Duration,
}

/// The outcome of [`solve`].
#[derive(Debug, Clone)]
pub struct MapfReport {
    /// How it ended.
    pub status: MapfStatus,
    /// Why it is unsolvable or failed, in words.
    pub reason: Option<String>,
    /// The first plan found.
    pub first: Option<FoundPlan>,
    /// The best plan found (the first unless refined).
    pub best: Option<FoundPlan>,
    /// Sum over agents of the breadth-first distance from start to goal.
    pub soc_lb: usize,
    /// The largest such distance.
    pub makespan_lb: usize,
    /// Time spent building the guides.
    pub setup: Duration,
    /// Total time.
    pub elapsed: Duration,
    /// The search explored everything (a solution is then optimal for the cost model).
    pub exhausted: bool,
    /// Search iterations.
    pub iterations: u64,
    /// Configurations generated.
    pub nodes: usize,
    /// Share of neighbouring cell pairs on which the guide was flat (see
    /// [`Guides::flat_share`]).
    pub flat_share: f64,
    /// `(time, cost)` each time the best solution improved: in the search's cost model for
    /// LaCAM*, the plan's sum of costs (makespan with [`Objective::Makespan`]) for LNS.
    pub improvements: Vec<(Duration, u64)>,
    /// The LNS refiner's counters (when it ran).
    pub lns: Option<LnsStats>,
    /// Time spent on the scatter paths (after [`setup`](Self::setup), before the search).
    pub scatter_time: Duration,
    /// Collisions among the scatter paths after each round (empty: no scatter).
    pub scatter_collisions: Vec<u64>,
    /// Sum of the scatter paths' lengths (0: no scatter).
    pub scatter_length: u64,
    /// The scatter was built after the first solution (it did not fit before; see
    /// [`LATE_SCATTER_SHARE`]), and the search run again along it.
    pub late_scatter: bool,
    /// Other seeds' first plans made for the refiner to start from the cheapest
    /// ([`RESTARTS`]); 0 without them.
    pub restarts: u64,
}

/// Why [`solve`] could not run or produced an invalid plan.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MapfError {
    /// Guides could not be built.
    #[error(transparent)]
    Guide(#[from] GuideError),
    /// The planner produced a plan the checker rejects (a bug; never reported as solved).
    #[error("internal error: the planner's plan is invalid: {0}")]
    InvalidPlan(PlanError),
}

/// Plans `agents` on `map` (LaCAM over PIBT with the chosen guide) and validates every plan
/// with [`validate`] before returning it.
///
/// # Errors
/// [`MapfError::Guide`] when guides do not fit in memory or a field fails;
/// [`MapfError::InvalidPlan`] if a plan fails validation.
#[expect(
    clippy::too_many_lines,
    reason = "guides, first solution, refinement and the report in the order they run"
)]
pub fn solve(map: &Board, agents: &Agents, options: &MapfOptions) -> Result<MapfReport, MapfError> {
    let started = Instant::now();
    let deadline = options.time_limit.map(|t| started + t);
    let inst = Instance::new(map, agents);
    let mut report = MapfReport::empty();
    if let Some(i) = inst.disconnected_agent() {
        let (x, y) = crate::puzzle::movingai::xy(agents.goals[i], map.cols());
        report.status = MapfStatus::Unsolvable;
        report.reason = Some(format!(
            "agent {i}'s goal x={x}, y={y} is not reachable from its start"
        ));
        report.elapsed = started.elapsed();
        return Ok(report);
    }
    let guides = match Guides::until(&inst, options.guide, options.ties, deadline) {
        Err(GuideError::TimedOut) => {
            report.reason = Some(GuideError::TimedOut.to_string());
            report.setup = started.elapsed();
            report.elapsed = started.elapsed();
            return Ok(report);
        }
        g => g?,
    };
    report.setup = started.elapsed();
    // Scatter paths follow breadth-first distances; the harmonic guides keep their own
    // ranking (with them scatter was measured to slow the search down several-fold).
    let scatter_margin = options
        .scatter
        .filter(|_| options.guide == GuideKind::Distance);
    let distances = (0..inst.agents()).map(|i| guides.distance(i, inst.starts[i]) as usize);
    report.soc_lb = distances.clone().sum();
    report.makespan_lb = distances.max().unwrap_or(0);
    let scatter_first = may_scatter_first(options.refine, report.soc_lb);
    let sc = scatter_margin.map(|margin| {
        if !scatter_first {
            return scatter::Scatter::none(inst.agents());
        }
        let at = Instant::now();
        let left = deadline.map(|d| d.saturating_duration_since(at));
        let sc = scatter::build(
            &inst,
            &guides,
            &ScatterOptions {
                margin,
                deadline: left.map(|l| at + l.mul_f64(SCATTER_SHARE)),
                first_round_by: left
                    .filter(|_| options.refine == Refine::Lns)
                    .map(|l| at + l.mul_f64(FIRST_ROUND_SHARE_WITH_LNS)),
                seed: options.seed,
                ..ScatterOptions::default()
            },
        );
        report.scatter_time = at.elapsed();
        sc
    });
    // Dropped for want of time (not for want of paths): perhaps built after the first plan.
    let dropped =
        sc.as_ref().is_some_and(scatter::Scatter::is_empty) && !inst.starts.eq(&inst.goals);
    let sc = sc.filter(|sc| !sc.is_empty());
    if let Some(sc) = &sc {
        report.scatter_collisions.clone_from(&sc.collisions);
        report.scatter_length = sc.length;
    }
    let offset = started.elapsed();
    let result = search_with(
        &inst,
        &guides,
        sc.as_ref(),
        &search_options(options, deadline, inst.agents()),
    );
    release_freed_memory();
    report.flat_share = guides.flat_share(&inst);
    report.iterations = result.iterations;
    report.nodes = result.nodes;
    report.exhausted = result.exhausted;
    report.improvements = result
        .improvements
        .iter()
        .map(|&(t, c)| (t + offset, c))
        .collect();
    let check = |s: &Solution| -> Result<FoundPlan, MapfError> {
        let plan = to_plan(&inst, s);
        let costs = validate(map, &agents.starts, &agents.goals, &plan, options.rules)
            .map_err(MapfError::InvalidPlan)?;
        Ok(FoundPlan {
            plan,
            costs,
            elapsed: s.elapsed + offset,
        })
    };
    report.first = result.first.as_ref().map(check).transpose()?;
    report.best = result.best.as_ref().map(check).transpose()?;
    // The search's best configurations are in `report.best` now: at 10 000 agents each copy
    // is tens of megabytes, so it goes before the refiner allocates its own.
    let mut result = result;
    result.best = None;
    if options.refine == Refine::Lns
        && let Some(first) = result.first.take()
    {
        let late = match (dropped, scatter_margin, deadline) {
            (true, Some(margin), Some(d)) => late_scatter(
                &inst,
                &guides,
                options,
                margin,
                d,
                (started + offset, first.elapsed),
                &mut report,
            ),
            _ => None,
        };
        let better = |a: &PlanCosts, b: &PlanCosts| match options.objective {
            Objective::Soc => (a.soc, a.makespan) < (b.soc, b.makespan),
            Objective::Makespan => (a.makespan, a.soc) < (b.makespan, b.soc),
        };
        // Where the scatter came first (or there is none), other seeds' first plans, for a
        // small share of the time: the refiner starts from the cheapest.
        let late = match late {
            None if !dropped => {
                let (found, made) = restarts(
                    &inst,
                    &guides,
                    options,
                    scatter_margin,
                    deadline,
                    (started + offset, report.scatter_time + first.elapsed),
                    first.cost,
                );
                report.restarts = made;
                found
            }
            late => late,
        };
        let late = late.map(|s| check(&s).map(|c| (c, s))).transpose()?;
        // A late plan no cheaper than the first is dropped at once (its memory too).
        let mut late_start = None;
        if let Some((found, s)) = late
            && report
                .first
                .as_ref()
                .is_some_and(|f| better(&found.costs, &f.costs))
        {
            report.improvements.push((
                found.elapsed,
                match options.objective {
                    Objective::Soc => found.costs.soc,
                    Objective::Makespan => found.costs.makespan,
                } as u64,
            ));
            report.best = Some(found);
            late_start = Some(s);
        }
        let start = late_start.unwrap_or(first);
        // The refiner logs every change of (soc, makespan); the report lists the objective's
        // strict gains.
        let mut floor = report
            .best
            .as_ref()
            .map_or(u64::MAX, |f| match options.objective {
                Objective::Soc => f.costs.soc,
                Objective::Makespan => f.costs.makespan,
            } as u64);
        // The refiner's plan replaces the best one (never costlier: it starts from it), so
        // the copy goes before the refiner allocates its tables (62 MB at 10 000 agents and
        // makespan 1 540).
        report.best = None;
        let from = started.elapsed();
        let start_elapsed = start.elapsed;
        let lns = refine_owned(
            &inst,
            &guides,
            start.configs,
            &lns_options(options, deadline),
        );
        for &(t, soc, makespan) in &lns.improvements {
            let c = match options.objective {
                Objective::Soc => soc,
                Objective::Makespan => makespan,
            } as u64;
            if c < floor {
                floor = c;
                report.improvements.push((t + from, c));
            }
        }
        let elapsed = lns
            .improvements
            .last()
            .map_or(start_elapsed + offset, |i| i.0 + from);
        let refined = Solution {
            configs: lns.configs,
            elapsed: elapsed.saturating_sub(offset),
            cost: 0,
        };
        report.best = Some(check(&refined)?);
        report.lns = Some(lns.stats);
    }
    let (status, reason) = outcome(result.status);
    report.status = status;
    report.reason = reason;
    report.elapsed = started.elapsed();
    Ok(report)
}

/// With [`Refine::Lns`], when the scatter was built before the first plan (or there is
/// none): how many other seeds' first plans (`seed + 1`, `seed + 2`, …) the refiner's start
/// is chosen among. A first plan's cost varies with the seed far more than LNS makes up for
/// in 10 s on dense instances: maze-32-32-2 with 200 agents (`random-2`), seeds 0–5, SOC/LB
/// 2.445–2.669, and after 10 s of LNS 2.132 from the 2.445 start, 2.258 from the 2.669 one.
pub const RESTARTS: u64 = 8;

/// The restarts of [`RESTARTS`] stop before one would pass this share of the time left when
/// they began (each assumed to take as long as the last; without a time limit all run, so
/// the result depends on the seed alone).
pub const RESTART_SHARE: f64 = 0.05;

/// Up to [`RESTARTS`] more first plans, each with its own seed's scatter and search, for
/// [`RESTART_SHARE`] of the time left before `deadline`; `first` is the time the first plan
/// took (scatter and search), `cost` its cost in the search's model. Returns the cheapest
/// that is cheaper than `cost` (its elapsed time counted from `search_at`), if any, and how
/// many restarts ran.
fn restarts(
    inst: &Instance,
    guides: &Guides,
    options: &MapfOptions,
    scatter_margin: Option<u32>,
    deadline: Option<Instant>,
    (search_at, first): (Instant, Duration),
    cost: u64,
) -> (Option<Solution>, u64) {
    let at = Instant::now();
    let until = deadline.map(|d| at + d.saturating_duration_since(at).mul_f64(RESTART_SHARE));
    let mut best: Option<Solution> = None;
    let mut last = first;
    let mut made = 0;
    for k in 1..=RESTARTS {
        if until.is_some_and(|u| Instant::now() + last > u) {
            break;
        }
        let began = Instant::now();
        let seed = options.seed.wrapping_add(k);
        let sc = scatter_margin
            .map(|margin| {
                scatter::build(
                    inst,
                    guides,
                    &ScatterOptions {
                        margin,
                        deadline: until,
                        seed,
                        ..ScatterOptions::default()
                    },
                )
            })
            .filter(|sc| !sc.is_empty());
        let again = MapfOptions {
            seed,
            ..options.clone()
        };
        let result = search_with(
            inst,
            guides,
            sc.as_ref(),
            &search_options(&again, until, inst.agents()),
        );
        last = began.elapsed();
        made = k;
        if let Some(mut s) = result.first
            && s.cost < best.as_ref().map_or(cost, |b| b.cost)
        {
            s.elapsed = Instant::now().duration_since(search_at);
            best = Some(s);
        }
    }
    (best, made)
}

/// Whether the scatter may be built before the first solution (then the timing rule of
/// [`FIRST_ROUND_SHARE_WITH_LNS`] still decides): always without LNS, with it only up to
/// [`SCATTER_FIRST_MAX_LB`].
fn may_scatter_first(refine: Refine, soc_lb: usize) -> bool {
    refine != Refine::Lns || soc_lb <= SCATTER_FIRST_MAX_LB
}

/// The scatter built after the first solution (whose search began at `search_at` and took
/// `first`) while more than three times that is left before `deadline`, and the search run
/// again along it (until `deadline` at most): its solution (elapsed time counted from
/// `search_at`), if it found one. Records the scatter in `report`.
fn late_scatter(
    inst: &Instance,
    guides: &Guides,
    options: &MapfOptions,
    margin: u32,
    deadline: Instant,
    (search_at, first): (Instant, Duration),
    report: &mut MapfReport,
) -> Option<Solution> {
    let at = Instant::now();
    let spare = deadline
        .saturating_duration_since(at)
        .checked_sub(3 * first)?;
    let sc = scatter::build(
        inst,
        guides,
        &ScatterOptions {
            margin,
            deadline: Some(at + spare.mul_f64(LATE_SCATTER_SHARE)),
            seed: options.seed,
            whole_first_round: false,
            ..ScatterOptions::default()
        },
    );
    report.scatter_time = at.elapsed();
    if sc.is_empty() {
        return None;
    }
    report.late_scatter = true;
    report.scatter_collisions.clone_from(&sc.collisions);
    report.scatter_length = sc.length;
    // The second search may run to the deadline: along the scatter its plan is usually far
    // cheaper than what the refiner makes of the first in the same time (measured on 4 000
    // agents of den520d, docs/benchmarks.md round 5).
    let again = Instant::now();
    let result = search_with(
        inst,
        guides,
        Some(&sc),
        &search_options(options, Some(deadline), inst.agents()),
    );
    report.iterations += result.iterations;
    report.nodes = report.nodes.max(result.nodes);
    result.first.map(|mut s| {
        s.elapsed += again.duration_since(search_at);
        s
    })
}

impl MapfReport {
    /// A report of nothing done yet: failed, no plan, zero counts.
    fn empty() -> MapfReport {
        MapfReport {
            status: MapfStatus::Failed,
            reason: None,
            first: None,
            best: None,
            soc_lb: 0,
            makespan_lb: 0,
            setup: Duration::ZERO,
            elapsed: Duration::ZERO,
            exhausted: false,
            iterations: 0,
            nodes: 0,
            flat_share: 0.0,
            improvements: Vec::new(),
            lns: None,
            scatter_time: Duration::ZERO,
            scatter_collisions: Vec::new(),
            scatter_length: 0,
            late_scatter: false,
            restarts: 0,
        }
    }
}

/// The search's options from the planner's.
fn search_options(
    options: &MapfOptions,
    deadline: Option<Instant>,
    agents: usize,
) -> SearchOptions {
    let samples = match options.samples {
        0 if agents <= AUTO_SAMPLES_AGENTS => AUTO_SAMPLES,
        0 => 1,
        k => k,
    };
    SearchOptions {
        deadline,
        seed: options.seed,
        rules: options.rules,
        objective: options.objective,
        refine: options.refine == Refine::LacamStar,
        swap: options.swap,
        samples,
        ..SearchOptions::default()
    }
}

/// The refiner's options from the planner's.
fn lns_options(options: &MapfOptions, deadline: Option<Instant>) -> LnsOptions {
    LnsOptions {
        deadline,
        seed: options.seed,
        objective: options.objective,
        rules: options.rules,
        group_size: options.group_size.max(1),
        destroy: options.destroy,
        stall_rounds: options.stall_rounds,
        ..LnsOptions::default()
    }
}

/// The report's status and reason for the search's outcome.
fn outcome(status: SearchStatus) -> (MapfStatus, Option<String>) {
    match status {
        SearchStatus::Solved => (MapfStatus::Solved, None),
        SearchStatus::Unsolvable => (
            MapfStatus::Unsolvable,
            Some("every reachable configuration was explored".into()),
        ),
        SearchStatus::TimedOut => (MapfStatus::Failed, Some("time limit reached".into())),
        SearchStatus::OutOfMemory => (
            MapfStatus::Failed,
            Some("search memory limit reached".into()),
        ),
    }
}

/// The plan of a solution: vertices back to row-major cells, trailing idle steps dropped.
/// Hands the heap pages freed by the search back to the operating system. The search's nodes
/// (a configuration, priorities and an order per node: 120 KB each at 10 000 agents, 185 MB
/// in all on a plan of makespan 1 540) are allocations too small for the allocator to map
/// them on their own, so after they are freed their pages stay resident, and the refiner's
/// tables come on top: on `Berlin_1_256` with 10 000 agents the peak was 1.22 GB with them
/// kept, 1.08 GB with them released. On glibc only (`malloc_trim`); elsewhere a no-op.
/// `O(heap)`.
fn release_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        unsafe extern "C" {
            fn malloc_trim(pad: usize) -> std::ffi::c_int;
        }
        // SAFETY: malloc_trim only returns free heap pages to the kernel; it changes no
        // allocation the program holds and is safe to call from any thread at any time.
        unsafe {
            malloc_trim(0);
        }
    }
}

fn to_plan(inst: &Instance, s: &Solution) -> Plan {
    let mut plan = Plan {
        steps: s.configs.iter().map(|q| inst.cells_of(q)).collect(),
    };
    plan.trim();
    plan
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::puzzle::movingai::{read_map_file, read_scen_file};

    /// Above the bound the scatter waits for the first plan with LNS; without LNS (no
    /// second search to use a late one) it may always come first.
    #[test]
    fn large_instances_scatter_after_the_first_plan_only_with_lns() {
        assert!(may_scatter_first(Refine::Lns, SCATTER_FIRST_MAX_LB));
        assert!(!may_scatter_first(Refine::Lns, SCATTER_FIRST_MAX_LB + 1));
        for refine in [Refine::None, Refine::LacamStar] {
            assert!(may_scatter_first(refine, usize::MAX));
        }
    }

    /// The scatter built after a first plan, and the search along it: a valid plan (checked by
    /// [`validate`]), the scatter recorded as late, and nothing when too little time is left.
    #[test]
    fn a_late_scatter_gives_a_valid_second_plan_and_none_without_time() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/data/maps");
        let map =
            read_map_file(std::path::Path::new(&format!("{dir}/random-32-32-10.map"))).unwrap();
        let scen = read_scen_file(std::path::Path::new(&format!(
            "{dir}/scen/random-32-32-10-random-1.scen"
        )))
        .unwrap();
        let agents = scen.agents(&map, 200).unwrap();
        let inst = Instance::new(&map, &agents);
        let guides = Guides::new(&inst, GuideKind::Distance).unwrap();
        let options = MapfOptions::default();
        let now = Instant::now();
        let mut report = MapfReport::empty();
        let s = late_scatter(
            &inst,
            &guides,
            &options,
            DEFAULT_SCATTER_MARGIN,
            now + Duration::from_secs(60),
            (now, Duration::from_millis(1)),
            &mut report,
        )
        .expect("a plan");
        assert!(report.late_scatter);
        assert!(!report.scatter_collisions.is_empty());
        let plan = to_plan(&inst, &s);
        validate(&map, &agents.starts, &agents.goals, &plan, Rules::default()).unwrap();
        // Less than three first searches' time left: no scatter, no plan.
        let mut report = MapfReport::empty();
        let none = late_scatter(
            &inst,
            &guides,
            &options,
            DEFAULT_SCATTER_MARGIN,
            now + Duration::from_secs(1),
            (now, Duration::from_secs(1)),
            &mut report,
        );
        assert!(none.is_none());
        assert!(!report.late_scatter);
    }
}
