//! Success statistics over batch records: counts, Wilson intervals, move and time summaries.

use serde::{Deserialize, Serialize};

use crate::solution::{Planner, Status};

/// Why an instance of a batch was not solved, typed so that callers match on it; its
/// `Display` is the record's `reason` text.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, thiserror::Error)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum RecordFailure {
    /// The planner reported solved but its moves do not replay to the goal.
    #[error("REPLAY FAILED: the planner reported solved but {error}")]
    ReplayFailed {
        /// What the replay found.
        error: String,
    },
    /// The solution, scheduled as a parallel plan, failed the plan checker.
    #[error("REPLAY FAILED: the parallel plan is invalid: {error}")]
    InvalidPlan {
        /// The checker's complaint.
        error: String,
    },
    /// The planner gave up (its own sentence).
    #[error("{reason}")]
    GaveUp {
        /// The planner's reason.
        reason: String,
    },
    /// The instance was proven unsolvable.
    #[error("{reason}")]
    Unsolvable {
        /// The proof's sentence.
        reason: String,
    },
    /// The planner proved a length optimal that differs from the known optimum.
    #[error(
        "WRONG OPTIMUM: the planner proved {claimed} moves optimal, the known optimum is {known}"
    )]
    WrongOptimum {
        /// The length the planner called optimal.
        claimed: usize,
        /// The known optimum.
        known: usize,
    },
    /// The planner's lower bound exceeds the known optimum.
    #[error("WRONG BOUND: the planner's lower bound {bound} exceeds the known optimum {known}")]
    WrongBound {
        /// The planner's bound.
        bound: usize,
        /// The known optimum.
        known: usize,
    },
}

/// One finished instance of a batch (one line of `jsonl` output).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// Position of the instance in the batch's instance list (the same in every run, shard
    /// and job count).
    pub index: usize,
    /// Where the instance came from: `gen:RxC:bB:#i`, a file path, or `korf:ID`.
    pub source: String,
    /// The instance's seed (derived from the batch seed and the instance); with `source`,
    /// `planner` and `crf_weight` it identifies the run ([`Record::key`]).
    #[serde(default)]
    pub seed: u64,
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// Blanks.
    pub blanks: usize,
    /// Planner.
    pub planner: Planner,
    /// Conflict-resolving field weight.
    pub crf_weight: f64,
    /// Outcome (a solve whose replay failed is recorded as failed).
    pub status: Status,
    /// Moves of the solution (or made before giving up).
    pub moves: usize,
    /// Of those, made by the field stepper.
    pub stepper_moves: usize,
    /// Manhattan lower bound of the instance.
    pub manhattan: usize,
    /// Known optimal length, when the input carries one.
    pub optimal: Option<usize>,
    /// The solve's proven lower bound on the solution length.
    #[serde(default)]
    pub lower_bound: usize,
    /// True when the solution is proven shortest (its length equals the lower bound).
    #[serde(default)]
    pub proven_optimal: bool,
    /// Wall-clock time of the solve (the only field that differs between runs).
    pub time_ms: f64,
    /// Why it failed, when it did: the text of `failure`.
    pub reason: Option<String>,
    /// Walls on the board.
    #[serde(default)]
    pub walls: usize,
    /// The instance's group beyond size, walls and blanks (`MAP N=n` for scenario agents);
    /// empty for generated boards.
    #[serde(default)]
    pub group: String,
    /// Makespan of the solution scheduled as a parallel plan, when one was made.
    #[serde(default)]
    pub makespan: Option<usize>,
    /// Sum of costs of that plan.
    #[serde(default)]
    pub soc: Option<usize>,
    /// Why it failed, typed (absent in records written before it existed).
    #[serde(default)]
    pub failure: Option<RecordFailure>,
}

impl Record {
    /// The identity of the run: instance source and seed, planner and CRF weight. Resuming
    /// skips, and merging keeps once, the records of each key.
    pub fn key(&self) -> RecordKey {
        RecordKey {
            source: self.source.clone(),
            seed: self.seed,
            planner: self.planner.name(),
            crf_weight_bits: self.crf_weight.to_bits(),
        }
    }

    /// True when the record failed an independent check: a "solved" that does not replay,
    /// or an optimality claim or bound that contradicts the known optimum.
    pub fn failed_check(&self) -> bool {
        matches!(
            self.failure,
            Some(
                RecordFailure::ReplayFailed { .. }
                    | RecordFailure::InvalidPlan { .. }
                    | RecordFailure::WrongOptimum { .. }
                    | RecordFailure::WrongBound { .. }
            )
        )
    }
}

/// See [`Record::key`].
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct RecordKey {
    /// The instance's source.
    pub source: String,
    /// The instance's seed.
    pub seed: u64,
    /// The planner's name.
    pub planner: &'static str,
    /// The CRF weight's bits.
    pub crf_weight_bits: u64,
}

/// Keeps the first record of every key, in order; returns them and the number dropped.
/// `O(n)` expected.
pub fn deduplicate(records: Vec<Record>) -> (Vec<Record>, usize) {
    let mut seen = ahash::AHashSet::new();
    let before = records.len();
    let kept: Vec<Record> = records
        .into_iter()
        .filter(|r| seen.insert(r.key()))
        .collect();
    let dropped = before - kept.len();
    (kept, dropped)
}

/// Statistics of one (size, blanks, planner, crf-weight) group.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GroupStats {
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// Blanks.
    pub blanks: usize,
    /// Planner.
    pub planner: Planner,
    /// Conflict-resolving field weight.
    pub crf_weight: f64,
    /// Instances run.
    pub instances: usize,
    /// Solved (replay confirmed).
    pub solved: usize,
    /// Not solved.
    pub failed: usize,
    /// Proven unsolvable.
    pub unsolvable: usize,
    /// `solved / (solved + failed)`: proven-unsolvable instances are not counted against a
    /// planner. `None` when there are no solvable instances.
    pub success_rate: Option<f64>,
    /// 95% Wilson score interval of the success rate.
    pub success_ci95: Option<[f64; 2]>,
    /// Mean moves of the solved instances.
    pub moves_mean: Option<f64>,
    /// Median moves of the solved instances.
    pub moves_median: Option<f64>,
    /// 95th percentile (nearest rank) of the solved instances' moves.
    pub moves_p95: Option<f64>,
    /// Most moves of a solved instance.
    pub moves_max: Option<usize>,
    /// Mean of moves / Manhattan lower bound over solved instances with a positive bound.
    pub moves_over_manhattan: Option<f64>,
    /// Mean of moves / known optimum over solved instances that carry one.
    pub moves_over_optimal: Option<f64>,
    /// Mean of moves / the solve's proven lower bound over solved instances with a positive
    /// bound.
    pub moves_over_lower_bound: Option<f64>,
    /// Solved instances whose solution is proven optimal.
    pub optimal: usize,
    /// Mean solve time (all instances), ms.
    pub time_ms_mean: Option<f64>,
    /// 95th percentile solve time, ms.
    pub time_ms_p95: Option<f64>,
    /// Share of the solved instances' moves made by the field stepper.
    pub stepper_share: Option<f64>,
    /// Walls.
    pub walls: usize,
    /// The group (see [`Record::group`]).
    pub group: String,
    /// Mean makespan of the solved instances' parallel plans.
    pub makespan_mean: Option<f64>,
    /// Mean sum of costs of those plans.
    pub soc_mean: Option<f64>,
}

/// The 95% Wilson score interval for `successes` out of `trials`. `None` for no trials.
pub fn wilson95(successes: usize, trials: usize) -> Option<[f64; 2]> {
    if trials == 0 {
        return None;
    }
    let z = 1.959_963_984_540_054_f64;
    let n = trials as f64;
    let p = successes as f64 / n;
    let denom = 1.0 + z * z / n;
    let center = (p + z * z / (2.0 * n)) / denom;
    let half = z * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt() / denom;
    // At 0 and n successes the exact bounds are 0 and 1; do not let rounding move them.
    let lo = if successes == 0 {
        0.0
    } else {
        (center - half).max(0.0)
    };
    let hi = if successes == trials {
        1.0
    } else {
        (center + half).min(1.0)
    };
    Some([lo, hi])
}

/// Median of sorted values (mean of the middle two for an even count).
pub(crate) fn median(sorted: &[f64]) -> Option<f64> {
    let n = sorted.len();
    match n {
        0 => None,
        _ if n % 2 == 1 => Some(sorted[n / 2]),
        _ => Some(0.5 * (sorted[n / 2 - 1] + sorted[n / 2])),
    }
}

/// Nearest-rank percentile `q` in (0, 1] of sorted values.
fn percentile(sorted: &[f64], q: f64) -> Option<f64> {
    if sorted.is_empty() {
        return None;
    }
    let rank = ((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    Some(sorted[rank - 1])
}

/// Arithmetic mean, `None` for no values.
pub(crate) fn mean(values: impl Iterator<Item = f64>) -> Option<f64> {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    (n > 0).then(|| sum / n as f64)
}

/// The values in increasing order.
pub(crate) fn sorted(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v
}

/// Groups records by (group, rows, cols, walls, blanks, planner, crf weight) in that order and
/// summarises each group. Depends only on the set of records, not their order, so merging shards gives
/// the statistics of the unsharded run. `O(R log R)`.
pub fn summarize(records: &[Record]) -> Vec<GroupStats> {
    let key = |r: &Record| {
        (
            r.group.clone(),
            r.rows,
            r.cols,
            r.walls,
            r.blanks,
            r.planner.name(),
            r.crf_weight.to_bits(),
        )
    };
    let mut order: Vec<&Record> = records.iter().collect();
    order.sort_by(|a, b| {
        key(a)
            .cmp(&key(b))
            .then(a.crf_weight.total_cmp(&b.crf_weight))
            .then(a.index.cmp(&b.index))
    });
    let mut out = Vec::new();
    for group in order.chunk_by(|a, b| key(a) == key(b)) {
        let first = group[0];
        let count = |s: Status| group.iter().filter(|r| r.status == s).count();
        let (solved, failed, unsolvable) = (
            count(Status::Solved),
            count(Status::Failed),
            count(Status::Unsolvable),
        );
        let ok: Vec<&&Record> = group
            .iter()
            .filter(|r| r.status == Status::Solved)
            .collect();
        let moves = sorted(ok.iter().map(|r| r.moves as f64).collect());
        let times = sorted(group.iter().map(|r| r.time_ms).collect());
        let total_moves: usize = ok.iter().map(|r| r.moves).sum();
        let stepper: usize = ok.iter().map(|r| r.stepper_moves).sum();
        out.push(GroupStats {
            rows: first.rows,
            cols: first.cols,
            blanks: first.blanks,
            planner: first.planner,
            crf_weight: first.crf_weight,
            instances: group.len(),
            solved,
            failed,
            unsolvable,
            success_rate: (solved + failed > 0).then(|| solved as f64 / (solved + failed) as f64),
            success_ci95: wilson95(solved, solved + failed),
            moves_mean: mean(moves.iter().copied()),
            moves_median: median(&moves),
            moves_p95: percentile(&moves, 0.95),
            moves_max: ok.iter().map(|r| r.moves).max(),
            moves_over_manhattan: mean(
                ok.iter()
                    .filter(|r| r.manhattan > 0)
                    .map(|r| r.moves as f64 / r.manhattan as f64),
            ),
            moves_over_optimal: mean(ok.iter().filter_map(|r| {
                r.optimal
                    .filter(|&o| o > 0)
                    .map(|o| r.moves as f64 / o as f64)
            })),
            moves_over_lower_bound: mean(
                ok.iter()
                    .filter(|r| r.lower_bound > 0)
                    .map(|r| r.moves as f64 / r.lower_bound as f64),
            ),
            optimal: ok.iter().filter(|r| r.proven_optimal).count(),
            time_ms_mean: mean(times.iter().copied()),
            time_ms_p95: percentile(&times, 0.95),
            stepper_share: (total_moves > 0).then(|| stepper as f64 / total_moves as f64),
            walls: first.walls,
            group: first.group.clone(),
            makespan_mean: mean(ok.iter().filter_map(|r| r.makespan.map(|m| m as f64))),
            soc_mean: mean(ok.iter().filter_map(|r| r.soc.map(|m| m as f64))),
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(
        index: usize,
        status: Status,
        moves: usize,
        manhattan: usize,
        time_ms: f64,
    ) -> Record {
        Record {
            index,
            source: format!("t{index}"),
            rows: 3,
            cols: 3,
            blanks: 1,
            planner: Planner::Field,
            crf_weight: 2.0,
            status,
            moves,
            stepper_moves: moves / 2,
            manhattan,
            optimal: (index == 0).then_some(10),
            lower_bound: manhattan + index % 2,
            proven_optimal: moves == manhattan + index % 2,
            time_ms,
            reason: None,
            failure: None,
            seed: 0,
            walls: 0,
            group: String::new(),
            makespan: None,
            soc: None,
        }
    }

    #[test]
    fn hand_computed_small_case() {
        let records = vec![
            record(0, Status::Solved, 20, 10, 1.0),
            record(1, Status::Solved, 30, 10, 2.0),
            record(2, Status::Solved, 40, 20, 3.0),
            record(3, Status::Failed, 99, 5, 10.0),
            record(4, Status::Unsolvable, 0, 7, 0.5),
        ];
        let s = &summarize(&records)[0];
        assert_eq!(
            (s.instances, s.solved, s.failed, s.unsolvable),
            (5, 3, 1, 1)
        );
        assert_eq!(s.success_rate, Some(0.75));
        // Wilson 95% for 3/4: centre (0.75 + 1.9208/4) / (1 + 3.8415/4) = 0.6278...,
        // half-width 1.96 * sqrt(0.1875/4 + 3.8415/64) / 1.9604 = 0.3273...
        let [lo, hi] = s.success_ci95.unwrap();
        assert!(
            (lo - 0.3006).abs() < 1e-3 && (hi - 0.9544).abs() < 1e-3,
            "{lo} {hi}"
        );
        assert_eq!(s.moves_mean, Some(30.0));
        assert_eq!(s.moves_median, Some(30.0));
        assert_eq!(s.moves_p95, Some(40.0));
        assert_eq!(s.moves_max, Some(40));
        assert_eq!(s.moves_over_manhattan, Some((2.0 + 3.0 + 2.0) / 3.0));
        assert_eq!(s.moves_over_optimal, Some(2.0));
        // Bounds 10, 11, 20 for the three solved instances.
        assert_eq!(
            s.moves_over_lower_bound,
            Some((20.0 / 10.0 + 30.0 / 11.0 + 40.0 / 20.0) / 3.0)
        );
        assert_eq!(s.optimal, 0);
        assert_eq!(s.time_ms_mean, Some(16.5 / 5.0));
        assert_eq!(s.time_ms_p95, Some(10.0));
        assert_eq!(s.stepper_share, Some(f64::from(10 + 15 + 20) / 90.0));
    }

    #[test]
    fn order_does_not_matter() {
        let mut records: Vec<Record> = (0..7)
            .map(|i| {
                record(
                    i,
                    if i % 3 == 0 {
                        Status::Failed
                    } else {
                        Status::Solved
                    },
                    10 + i,
                    5,
                    i as f64,
                )
            })
            .collect();
        let a = summarize(&records);
        records.reverse();
        assert_eq!(a, summarize(&records));
    }

    #[test]
    fn wilson_edges() {
        assert_eq!(wilson95(0, 0), None);
        let [lo, hi] = wilson95(10, 10).unwrap();
        assert!(lo > 0.69 && lo < 0.73 && hi == 1.0);
        let [lo, _] = wilson95(0, 10).unwrap();
        assert_eq!(lo, 0.0);
    }
}
