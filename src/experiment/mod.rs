//! Batch solvability experiments: deterministic instances, a parallel runner that
//! replay-validates every solution, and statistics that merge across shards; [`mapf`]: the
//! records and statistics of `sbp batch mapf`.

pub mod boards;
pub mod korf;
pub mod mapf;
pub mod stats;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;

use crate::generate::{instance_rng, scrambled, solved, uniform};
use crate::puzzle::Puzzle;
use crate::solution::{Planner, Status};
use crate::solve::{SolveOptions, solve};
use crate::text::{ReadError, read_text};
use rand::RngExt;

pub use stats::{GroupStats, Record, RecordFailure, RecordKey, deduplicate, summarize, wilson95};

/// How `--input` is read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum InputFormat {
    /// A directory: its `*.txt` puzzle files. A file: Korf format when its first data line
    /// is three integers and its second `k²` integers (`k >= 2`), which no puzzle file is (its
    /// first two rows have the same width); a puzzle file otherwise.
    #[default]
    Auto,
    /// A Korf-format file (`id optimal nodes`, then the board's `k²` numbers).
    Korf,
    /// One puzzle file, or a directory of them.
    Puzzle,
}

/// One puzzle of a batch.
#[derive(Debug, Clone)]
pub struct BatchInstance {
    /// Position in the batch's instance list.
    pub index: usize,
    /// Where it came from (`gen:4x4:b2:#17`, a path, `korf:12`).
    pub source: String,
    /// The puzzle.
    pub puzzle: Puzzle,
    /// Known optimal length.
    pub optimal: Option<usize>,
    /// Seed for the planner's tie-breaking, derived from the instance.
    pub seed: u64,
    /// The group the statistics put it in beyond its size, blanks and walls (`MAP N=n` for
    /// scenario agents); empty otherwise.
    pub group: String,
    /// Schedule solutions as parallel plans and record their makespan and sum of costs.
    pub parallel: bool,
}

/// Random instances: for each size, each blank count and `0..count`, a board drawn from the
/// generator seeded by `(seed, rows, cols, blanks, i, scramble)` — uniform over reachable
/// arrangements, or a `scramble`-move random walk. The same arguments give the same
/// instances in any run. `O(total cells)`.
pub fn generated(
    sizes: &[(usize, usize)],
    blanks: &[usize],
    count: usize,
    seed: u64,
    scramble: Option<usize>,
) -> Vec<BatchInstance> {
    let mut out = Vec::new();
    for &(rows, cols) in sizes {
        for &b in blanks {
            let goal = solved(rows, cols, b, &[]);
            for i in 0..count {
                let parts = [
                    rows as u64,
                    cols as u64,
                    b as u64,
                    i as u64,
                    scramble.map_or(0, |k| k as u64 + 1),
                ];
                let mut rng = instance_rng(seed, &parts);
                let puzzle = match scramble {
                    Some(k) => scrambled(&goal, k, &mut rng),
                    None => uniform(&goal, &mut rng),
                };
                out.push(BatchInstance {
                    index: out.len(),
                    source: format!("gen:{rows}x{cols}:b{b}:#{i}"),
                    puzzle,
                    optimal: None,
                    seed: rng.random_range(0..u64::MAX),
                    group: String::new(),
                    parallel: false,
                });
            }
        }
    }
    out
}

/// Instances from `path` read as `format` says: a directory (its `*.txt` puzzle files,
/// sorted), a Korf-format file, or one puzzle file. At most `limit` are kept.
///
/// # Errors
/// Unreadable files and located parse errors.
pub fn from_input(
    path: &Path,
    format: InputFormat,
    limit: Option<usize>,
    seed: u64,
) -> Result<Vec<BatchInstance>, ReadError> {
    let mut out = Vec::new();
    let mut push = |source: String, puzzle: Puzzle, optimal: Option<usize>| {
        let index = out.len();
        let seed = instance_rng(seed, &[index as u64]).random_range(0..u64::MAX);
        out.push(BatchInstance {
            index,
            source,
            puzzle,
            optimal,
            seed,
            group: String::new(),
            parallel: false,
        });
    };
    if path.is_dir() {
        let mut files: Vec<PathBuf> = std::fs::read_dir(path)
            .map_err(|source| ReadError::Io {
                path: path.to_path_buf(),
                source,
            })?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|e| e == "txt"))
            .collect();
        files.sort();
        for f in files {
            let p = Puzzle::read_file(&f)?;
            push(f.display().to_string(), p, None);
        }
    } else {
        let text = read_text(path)?;
        let name = path.display().to_string();
        let is_korf = match format {
            InputFormat::Auto => korf::looks_like_korf(&text),
            InputFormat::Korf => true,
            InputFormat::Puzzle => false,
        };
        if is_korf {
            for k in korf::read_korf(&text, &name)? {
                push(format!("korf:{}", k.id), k.puzzle, Some(k.optimal));
            }
        } else {
            push(
                name.clone(),
                crate::puzzle::parse::parse(&text, &name)?,
                None,
            );
        }
    }
    if let Some(n) = limit {
        out.truncate(n);
    }
    Ok(out)
}

/// Keeps the instances of shard `i` of `n` (1-based): those whose index is `i − 1` mod `n`.
pub fn shard(instances: Vec<BatchInstance>, i: usize, n: usize) -> Vec<BatchInstance> {
    instances
        .into_iter()
        .filter(|x| x.index % n == i - 1)
        .collect()
}

/// Solves one instance with `base` options but the given planner and CRF weight, seeded from
/// the instance, and replays the result independently; a "solved" whose replay fails is
/// recorded as failed, with the reason.
pub fn run_one(
    instance: &BatchInstance,
    planner: Planner,
    crf_weight: f64,
    base: &SolveOptions,
) -> Record {
    let p = &instance.puzzle;
    let options = SolveOptions {
        planner,
        crf_weight,
        seed: instance.seed,
        ..*base
    };
    let sol = solve(p, &options);
    let (status, failure) = match (sol.status, p.verify(&sol.moves)) {
        (Status::Solved, Err(e)) => (
            Status::Failed,
            Some(RecordFailure::ReplayFailed {
                error: e.to_string(),
            }),
        ),
        (Status::Solved, Ok(())) => match optimality_check(&sol.stats, instance.optimal) {
            Some(wrong) => (Status::Failed, Some(wrong)),
            None => (Status::Solved, None),
        },
        (Status::Unsolvable, _) => (
            Status::Unsolvable,
            Some(RecordFailure::Unsolvable {
                reason: sol.reason().unwrap_or_default(),
            }),
        ),
        (s, _) => (
            s,
            Some(RecordFailure::GaveUp {
                reason: sol.reason().unwrap_or_default(),
            }),
        ),
    };
    // A solved instance's parallel plan, validated; a failed validation is a failure.
    let (mut makespan, mut soc) = (None, None);
    let (mut status, mut failure) = (status, failure);
    if instance.parallel && status == Status::Solved {
        match parallel_costs(p, &sol.moves) {
            Ok(c) => {
                makespan = Some(c.makespan);
                soc = Some(c.soc);
            }
            Err(e) => {
                status = Status::Failed;
                failure = Some(RecordFailure::InvalidPlan {
                    error: e.to_string(),
                });
            }
        }
    }
    Record {
        index: instance.index,
        source: instance.source.clone(),
        seed: instance.seed,
        rows: p.rows(),
        cols: p.cols(),
        blanks: p.blank_count(),
        planner,
        crf_weight,
        status,
        moves: sol.stats.moves,
        stepper_moves: sol.stats.stepper_moves,
        manhattan: p.manhattan_lower_bound(),
        optimal: instance.optimal,
        lower_bound: sol.stats.lower_bound,
        proven_optimal: status == Status::Solved && sol.stats.optimal,
        time_ms: sol.stats.time_ms,
        reason: failure.as_ref().map(ToString::to_string),
        failure,
        walls: p.wall_count(),
        group: instance.group.clone(),
        makespan,
        soc,
    }
}

/// How [`run_batch`] runs: threads, runs to skip, and a flag that stops it.
pub struct BatchControl<'a> {
    /// Worker threads (`1` runs serially on the calling thread).
    pub jobs: usize,
    /// Runs whose records already exist (`--resume`): not run again.
    pub skip: &'a ahash::AHashSet<RecordKey>,
    /// Once set (a failed write, a signal), no further run starts.
    pub stop: &'a AtomicBool,
}

/// The key a run of `instance` with `planner` and `crf_weight` will have.
pub fn run_key(instance: &BatchInstance, planner: Planner, crf_weight: f64) -> RecordKey {
    RecordKey {
        source: instance.source.clone(),
        seed: instance.seed,
        planner: planner.name(),
        crf_weight_bits: crf_weight.to_bits(),
    }
}

/// Checks a solve's claims against a known optimum: a proven-optimal length must equal it and
/// no lower bound may exceed it.
pub fn optimality_check(
    stats: &crate::solution::Stats,
    known: Option<usize>,
) -> Option<RecordFailure> {
    let known = known?;
    if stats.optimal && stats.moves != known {
        return Some(RecordFailure::WrongOptimum {
            claimed: stats.moves,
            known,
        });
    }
    (stats.lower_bound > known).then_some(RecordFailure::WrongBound {
        bound: stats.lower_bound,
        known,
    })
}

/// Loads or builds the pattern databases of every distinct goal that an optimal or bounded
/// configuration will search, once, before the batch runs; returns the seconds spent. Goals
/// whose tables cannot be made are left for the instances to report.
pub fn prepare_tables(
    instances: &[BatchInstance],
    configs: &[(Planner, f64)],
    base: &SolveOptions,
) -> f64 {
    let started = std::time::Instant::now();
    if !configs
        .iter()
        .any(|c| matches!(c.0, Planner::Optimal | Planner::Bounded))
    {
        return 0.0;
    }
    let mut seen = std::collections::HashSet::new();
    for i in instances {
        let p = &i.puzzle;
        let open = p.rows() * p.cols() - p.wall_count();
        let exhaustive = crate::puzzle::search::arrangement_count(open, p.blank_count())
            <= base.optimal.exhaustive_limit;
        let only_optimal = configs.iter().all(|c| c.0 != Planner::Bounded);
        if (exhaustive && only_optimal) || !seen.insert(p.goal.clone()) {
            continue;
        }
        let _ = crate::optimal::tables(p, &base.optimal);
    }
    started.elapsed().as_secs_f64()
}

/// Why a solution's parallel plan could not be made or did not validate.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ParallelError {
    /// The moves do not replay, so they cannot be scheduled.
    #[error("the moves cannot be scheduled: {0}")]
    Schedule(#[from] crate::puzzle::ReplayError),
    /// The scheduled plan breaks a rule of parallel motion.
    #[error("{0}")]
    Invalid(#[from] crate::mapf::plan::PlanError),
}

/// The costs of `moves` scheduled as a parallel plan ([`crate::mapf::schedule::parallelize`]),
/// checked by [`crate::mapf::validate`] with rotations forbidden.
///
/// # Errors
/// [`ParallelError`]: moves that do not replay, or the validator's complaint.
///
/// # Panics
/// When a tile id below `p.start.tile_count()` is missing from the start board (a parsed or
/// generated `Puzzle` never has that).
pub fn parallel_costs(
    p: &Puzzle,
    moves: &[crate::puzzle::Move],
) -> Result<crate::mapf::PlanCosts, ParallelError> {
    let plan = crate::mapf::schedule::parallelize(&p.start, moves)?;
    let crate::puzzle::movingai::Agents { starts, goals } =
        crate::puzzle::movingai::Agents::of_puzzle(p);
    crate::mapf::validate(
        &p.start,
        &starts,
        &goals,
        &plan,
        crate::mapf::Rules { rotations: false },
    )
    .map_err(ParallelError::from)
}

/// Runs every instance with every `(planner, crf weight)` configuration (other options from
/// `base`), except the runs in `control.skip`, calling `done` as each record finishes, until
/// `control.stop` is set. Returns the records made, sorted by instance and configuration,
/// identical for any job count.
///
/// # Errors
/// A thread pool that cannot be built.
pub fn run_batch(
    instances: &[BatchInstance],
    configs: &[(Planner, f64)],
    base: &SolveOptions,
    control: &BatchControl<'_>,
    done: &(dyn Fn(&Record) + Sync),
) -> Result<Vec<Record>, rayon::ThreadPoolBuildError> {
    let work: Vec<(usize, usize)> = (0..instances.len())
        .flat_map(|i| (0..configs.len()).map(move |c| (i, c)))
        .filter(|&(i, c)| {
            let (planner, w) = configs[c];
            !control.skip.contains(&run_key(&instances[i], planner, w))
        })
        .collect();
    let one = |&(i, c): &(usize, usize)| {
        if control.stop.load(Ordering::SeqCst) {
            return None;
        }
        let (planner, w) = configs[c];
        let r = run_one(&instances[i], planner, w, base);
        done(&r);
        Some(r)
    };
    let records: Vec<Option<Record>> = if control.jobs <= 1 {
        work.iter().map(one).collect()
    } else {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(control.jobs)
            .build()?;
        pool.install(|| work.par_iter().map(one).collect())
    };
    Ok(records.into_iter().flatten().collect())
}
