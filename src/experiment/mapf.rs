//! MAPF experiments: one record per (instance, guide) run, and the per-group statistics of the
//! standard success-rate-against-agents figure (success rate with its Wilson interval, sum of
//! costs and makespan over their lower bounds, time to the first solution).

use serde::{Deserialize, Serialize};

use super::stats::wilson95;
use super::stats::{mean, median, sorted};
use crate::mapf::guide::GuideKind;
use crate::mapf::lacam::Objective;
use crate::mapf::solve::{MapfReport, MapfStatus, Refine};

/// One run of `sbp batch mapf` (one line of its `jsonl` output).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapfRecord {
    /// Position in the batch (instance-major, guides inner).
    pub index: usize,
    /// The map file name.
    pub map: String,
    /// The scenario file name.
    pub scen: String,
    /// Number of agents (the scenario's first N).
    pub agents: usize,
    /// The guide.
    pub guide: GuideKind,
    /// The refinement's objective.
    pub objective: Objective,
    /// Whether rotations were allowed.
    pub rotations: bool,
    /// The planner's seed.
    pub seed: u64,
    /// Outcome.
    pub status: MapfStatus,
    /// Why it was not solved (or why the plan was rejected).
    pub reason: Option<String>,
    /// Sum of the agents' breadth-first distances.
    pub soc_lb: usize,
    /// Largest breadth-first distance.
    pub makespan_lb: usize,
    /// Time to the first solution (ms, guides included).
    pub first_ms: Option<f64>,
    /// Sum of costs of the first solution.
    pub first_soc: Option<usize>,
    /// Makespan of the first solution.
    pub first_makespan: Option<usize>,
    /// Sum of costs of the best solution.
    pub soc: Option<usize>,
    /// Makespan of the best solution.
    pub makespan: Option<usize>,
    /// Total time (ms).
    pub time_ms: f64,
    /// Time spent on the guides (ms).
    pub setup_ms: f64,
    /// Configurations generated.
    pub nodes: usize,
    /// Search iterations.
    pub iterations: u64,
    /// The planner's plan failed the independent checker (a bug, never counted as solved).
    #[serde(default)]
    pub invalid_plan: bool,
    /// What refined the first solution (records written before refiners existed: none).
    #[serde(default)]
    pub refine: Refine,
}

/// What identifies a run apart from its outcome.
#[derive(Debug, Clone)]
pub struct RunKey {
    /// Position in the batch.
    pub index: usize,
    /// Map file name.
    pub map: String,
    /// Scenario file name.
    pub scen: String,
    /// Agents.
    pub agents: usize,
    /// Guide.
    pub guide: GuideKind,
    /// Objective.
    pub objective: Objective,
    /// Rotations allowed.
    pub rotations: bool,
    /// Seed.
    pub seed: u64,
    /// What refined the first solution.
    pub refine: Refine,
}

fn ms(d: std::time::Duration) -> f64 {
    d.as_secs_f64() * 1000.0
}

impl MapfRecord {
    /// The record of a finished run.
    pub fn new(key: RunKey, r: &MapfReport) -> MapfRecord {
        MapfRecord {
            index: key.index,
            map: key.map,
            scen: key.scen,
            agents: key.agents,
            guide: key.guide,
            objective: key.objective,
            rotations: key.rotations,
            seed: key.seed,
            status: r.status,
            reason: r.reason.clone(),
            soc_lb: r.soc_lb,
            makespan_lb: r.makespan_lb,
            first_ms: r.first.as_ref().map(|p| ms(p.elapsed)),
            first_soc: r.first.as_ref().map(|p| p.costs.soc),
            first_makespan: r.first.as_ref().map(|p| p.costs.makespan),
            soc: r.best.as_ref().map(|p| p.costs.soc),
            makespan: r.best.as_ref().map(|p| p.costs.makespan),
            time_ms: ms(r.elapsed),
            setup_ms: ms(r.setup),
            nodes: r.nodes,
            iterations: r.iterations,
            invalid_plan: false,
            refine: key.refine,
        }
    }

    /// The record of a run that ended in an error (`reason` says which); counted as failed.
    pub fn failed(key: RunKey, reason: String, time_ms: f64) -> MapfRecord {
        MapfRecord {
            index: key.index,
            map: key.map,
            scen: key.scen,
            agents: key.agents,
            guide: key.guide,
            objective: key.objective,
            rotations: key.rotations,
            seed: key.seed,
            status: MapfStatus::Failed,
            reason: Some(reason),
            soc_lb: 0,
            makespan_lb: 0,
            first_ms: None,
            first_soc: None,
            first_makespan: None,
            soc: None,
            makespan: None,
            time_ms,
            setup_ms: 0.0,
            nodes: 0,
            iterations: 0,
            invalid_plan: false,
            refine: key.refine,
        }
    }

    /// The record of a run whose plan the checker rejected: failed, with the checker's error.
    pub fn invalid(key: RunKey, error: &str, time_ms: f64) -> MapfRecord {
        MapfRecord {
            invalid_plan: true,
            ..MapfRecord::failed(key, format!("INVALID PLAN: {error}"), time_ms)
        }
    }
}

/// Statistics of one (map, agents, guide) group.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapfGroup {
    /// Map file name.
    pub map: String,
    /// Agents.
    pub agents: usize,
    /// Guide.
    pub guide: GuideKind,
    /// Runs.
    pub instances: usize,
    /// Solved (plan validated).
    pub solved: usize,
    /// Not solved in time (or rejected).
    pub failed: usize,
    /// Proven unsolvable.
    pub unsolvable: usize,
    /// `solved / (solved + failed)`; `None` without solvable runs.
    pub success_rate: Option<f64>,
    /// 95% Wilson interval of the success rate.
    pub success_ci95: Option<[f64; 2]>,
    /// Mean time to the first solution over solved runs (ms).
    pub first_ms_mean: Option<f64>,
    /// Median time to the first solution (ms).
    pub first_ms_median: Option<f64>,
    /// Largest time to the first solution (ms).
    pub first_ms_max: Option<f64>,
    /// Mean first-solution sum of costs / lower bound over solved runs.
    pub first_soc_over_lb: Option<f64>,
    /// Mean first-solution makespan / lower bound over solved runs.
    pub first_makespan_over_lb: Option<f64>,
    /// Mean best sum of costs / lower bound (differs from the first with refinement).
    pub soc_over_lb: Option<f64>,
    /// Mean best makespan / lower bound.
    pub makespan_over_lb: Option<f64>,
}

fn ratios<'a>(
    rs: &'a [&MapfRecord],
    pick: impl Fn(&MapfRecord) -> Option<(usize, usize)> + 'a,
) -> impl Iterator<Item = f64> + 'a {
    rs.iter()
        .filter_map(move |r| pick(r))
        .filter(|&(_, lb)| lb > 0)
        .map(|(x, lb)| x as f64 / lb as f64)
}

/// Groups records by (map, agents, guide) in that order and summarises each group. The result
/// depends only on the set of records, not their order. `O(R log R)`.
pub fn summarize_mapf(records: &[MapfRecord]) -> Vec<MapfGroup> {
    let mut order: Vec<&MapfRecord> = records.iter().collect();
    let key = |r: &MapfRecord| (r.map.clone(), r.agents, r.guide.name());
    order.sort_by(|a, b| key(a).cmp(&key(b)).then(a.index.cmp(&b.index)));
    let mut out = Vec::new();
    let mut start = 0;
    while start < order.len() {
        let k = key(order[start]);
        let end = start + order[start..].iter().take_while(|r| key(r) == k).count();
        out.push(group(&order[start..end]));
        start = end;
    }
    out
}

fn group(rs: &[&MapfRecord]) -> MapfGroup {
    let count = |s: MapfStatus| rs.iter().filter(|r| r.status == s).count();
    let (solved, failed, unsolvable) = (
        count(MapfStatus::Solved),
        count(MapfStatus::Failed),
        count(MapfStatus::Unsolvable),
    );
    let solvable = solved + failed;
    let ok: Vec<&MapfRecord> = rs
        .iter()
        .copied()
        .filter(|r| r.status == MapfStatus::Solved)
        .collect();
    let first: Vec<f64> = ok.iter().filter_map(|r| r.first_ms).collect();
    MapfGroup {
        map: rs[0].map.clone(),
        agents: rs[0].agents,
        guide: rs[0].guide,
        instances: rs.len(),
        solved,
        failed,
        unsolvable,
        success_rate: (solvable > 0).then(|| solved as f64 / solvable as f64),
        success_ci95: wilson95(solved, solvable),
        first_ms_mean: mean(first.iter().copied()),
        first_ms_max: first.iter().copied().reduce(f64::max),
        first_ms_median: median(&sorted(first)),
        first_soc_over_lb: mean(ratios(&ok, |r| r.first_soc.map(|s| (s, r.soc_lb)))),
        first_makespan_over_lb: mean(ratios(&ok, |r| {
            r.first_makespan.map(|s| (s, r.makespan_lb))
        })),
        soc_over_lb: mean(ratios(&ok, |r| r.soc.map(|s| (s, r.soc_lb)))),
        makespan_over_lb: mean(ratios(&ok, |r| r.makespan.map(|s| (s, r.makespan_lb)))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(
        index: usize,
        guide: GuideKind,
        status: MapfStatus,
        soc: Option<usize>,
    ) -> MapfRecord {
        let key = RunKey {
            index,
            map: "m.map".into(),
            scen: format!("s{index}.scen"),
            agents: 10,
            guide,
            objective: Objective::Soc,
            rotations: true,
            seed: 0,
            refine: crate::mapf::Refine::None,
        };
        let mut r = MapfRecord::failed(key, String::new(), 1.0);
        r.status = status;
        r.soc_lb = 100;
        r.makespan_lb = 10;
        r.first_soc = soc;
        r.soc = soc;
        r.first_makespan = soc.map(|_| 20);
        r.makespan = r.first_makespan;
        r.first_ms = soc.map(|s| s as f64);
        r
    }

    #[test]
    fn groups_count_and_average_the_solved_runs() {
        let rs = vec![
            record(0, GuideKind::Distance, MapfStatus::Solved, Some(150)),
            record(1, GuideKind::Distance, MapfStatus::Solved, Some(250)),
            record(2, GuideKind::Distance, MapfStatus::Failed, None),
            record(3, GuideKind::Field, MapfStatus::Unsolvable, None),
        ];
        let mut shuffled = rs.clone();
        shuffled.reverse();
        let g = summarize_mapf(&rs);
        assert_eq!(g, summarize_mapf(&shuffled));
        let d = g.iter().find(|g| g.guide == GuideKind::Distance).unwrap();
        assert_eq!((d.instances, d.solved, d.failed), (3, 2, 1));
        assert!((d.success_rate.unwrap() - 2.0 / 3.0).abs() < 1e-12);
        assert!((d.first_soc_over_lb.unwrap() - 2.0).abs() < 1e-12);
        assert_eq!(d.first_makespan_over_lb, Some(2.0));
        assert_eq!(d.first_ms_median, Some(200.0));
        let f = g.iter().find(|g| g.guide == GuideKind::Field).unwrap();
        assert_eq!(f.success_rate, None);
        assert_eq!(f.unsolvable, 1);
    }
}
