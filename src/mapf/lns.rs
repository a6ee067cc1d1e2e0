//! Large neighbourhood search (as in MAPF-LNS, Li et al. 2021, and LaCAM3's refiner): from a
//! valid plan, repeatedly remove the paths of a small group of agents, replan them one at a
//! time by [space-time A\*](super::stastar) against everyone else's reserved cells and moves,
//! and keep the new paths when the cost did not rise.
//!
//! **Groups** ([`Destroy`]): random agents; the agents that pass the most-used cells and their
//! neighbours (congestion); the agents in the way of an agent that loses much time against its
//! shortest path (delay); or an adaptive choice among the three by their recent success
//! (ALNS weights, `w ← (1 − γ)·w + γ·gain/|group|`).
//!
//! **Acceptance**: with [`Objective::Soc`] the group's sum of costs may not rise (each
//! replanned agent's search is cut at the remaining budget, so a hopeless group fails fast);
//! with [`Objective::Makespan`] the pair (makespan, sum of costs) may not rise.
//! Equal-cost plans are accepted (they diversify); only strict gains count as success.
//!
//! **Parallel and deterministic**: each round proposes `K` groups, each from its own random
//! stream derived from `(seed, round, k)`, replanned in parallel (rayon) against the plan of
//! the round's start; the proposals are then committed in the order `0..K`, each re-checked
//! against the plan as committed so far (a proposal whose agents overlap an earlier committed
//! one, or whose paths now conflict, is dropped). The result depends on the seed, `K` and the
//! number of rounds, not on thread timing; under a deadline the number of rounds does.
//!
//! Memory: the reservation table holds one `u32` per (vertex, time step) up to the makespan:
//! `4·V·(makespan + 1)` bytes, plus the paths (`4·SOC` bytes).

use std::time::{Duration, Instant};

use rand::seq::SliceRandom;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::guide::Guides;
use super::instance::{Instance, NONE};
use super::lacam::Objective;
use super::plan::Rules;
use super::stastar::{self, Occupancy, Query};

/// How a neighbourhood (the group of agents to replan) is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Destroy {
    /// Agents drawn uniformly.
    Random,
    /// Agents that pass a much-used cell or its neighbours.
    Congestion,
    /// An agent that arrives late against its shortest path, and the agents in its way.
    Delay,
    /// One of the three, drawn by weights that follow their recent gains (ALNS).
    #[default]
    Adaptive,
}

impl Destroy {
    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Destroy::Random => "random",
            Destroy::Congestion => "congestion",
            Destroy::Delay => "delay",
            Destroy::Adaptive => "adaptive",
        }
    }
}

/// The concrete heuristics, in the order of [`LnsStats::weights`].
const HEURISTICS: [Destroy; 3] = [Destroy::Random, Destroy::Congestion, Destroy::Delay];

/// Reaction factor of the adaptive weights.
const GAMMA: f64 = 0.1;

/// Smallest adaptive weight (every heuristic keeps being tried).
const MIN_WEIGHT: f64 = 0.02;

/// Candidates drawn per tournament (the congested cell, the delayed agent).
const TOURNAMENT: usize = 16;

/// What the refiner is asked to do.
#[derive(Debug, Clone)]
pub struct LnsOptions {
    /// Stop when this instant passes.
    pub deadline: Option<Instant>,
    /// Seed of the group choices and replanning orders.
    pub seed: u64,
    /// What may not rise.
    pub objective: Objective,
    /// Whether rotations are allowed (if not, replanned agents follow others only in chains:
    /// no move closes a cycle of followers, see [`stastar::closes_cycle`]).
    pub rules: Rules,
    /// Agents per group.
    pub group_size: usize,
    /// Groups proposed per round (`0`: the number of rayon threads).
    pub proposals: usize,
    /// How groups are chosen.
    pub destroy: Destroy,
    /// Stop after this many rounds.
    pub max_rounds: u64,
    /// Stop after this many rounds in a row without a strict gain (`0`: never).
    pub stall_rounds: u64,
    /// Expansion limit of one agent's space-time search.
    pub node_limit: usize,
}

impl Default for LnsOptions {
    fn default() -> Self {
        LnsOptions {
            deadline: None,
            seed: 0,
            objective: Objective::Soc,
            rules: Rules::default(),
            group_size: 8,
            proposals: 0,
            destroy: Destroy::Adaptive,
            max_rounds: u64::MAX,
            stall_rounds: 0,
            node_limit: 1 << 17,
        }
    }
}

/// Counters of a refinement.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct LnsStats {
    /// Rounds run.
    pub rounds: u64,
    /// Groups proposed.
    pub proposed: u64,
    /// Groups whose agents were all replanned within the budget.
    pub replanned: u64,
    /// Groups committed (cost not higher).
    pub accepted: u64,
    /// Groups committed with a strict gain.
    pub improved: u64,
    /// Final adaptive weights of random, congestion, delay.
    pub weights: [f64; 3],
}

/// What the refiner returns.
#[derive(Debug, Clone)]
pub struct LnsResult {
    /// `configs[t][i]`: agent `i`'s vertex at step `t` (the refined plan).
    pub configs: Vec<Vec<u32>>,
    /// `(time since the call, sum of costs, makespan)` after each round that changed them (a
    /// strict gain, or an equal-cost exchange that moved the other measure); the last entry
    /// is the returned plan's.
    pub improvements: Vec<(Duration, usize, usize)>,
    /// Counters.
    pub stats: LnsStats,
}

/// Each agent's path: `paths[i][t]` for `t` up to its cost (its arrival, after which it rests).
type Paths = Vec<Vec<u32>>;

/// The reservation table: who is on each vertex at each time up to its horizon, and beyond it
/// each goal's owner (everyone rests). Slots are `u16` below 65 535 agents (half the memory:
/// at 10 000 agents on a 47 000-cell map with a makespan of 1 500, 140 MB instead of 280 MB),
/// else `u32`; [`NONE`] (or `u16::MAX`) marks a free slot.
#[derive(Debug, Clone)]
struct Table {
    vertices: usize,
    horizon: usize,
    occ: Slots,
    goal_owner: Vec<u32>,
}

/// The slots of a [`Table`], time-major.
#[derive(Debug, Clone)]
enum Slots {
    Narrow(Vec<u16>),
    Wide(Vec<u32>),
}

impl Slots {
    #[inline]
    fn get(&self, k: usize) -> u32 {
        match self {
            Slots::Narrow(s) => match s[k] {
                u16::MAX => NONE,
                a => u32::from(a),
            },
            Slots::Wide(s) => s[k],
        }
    }

    /// Sets slot `k` to agent `a` (or [`NONE`]); `a` fits: narrow slots are only made for
    /// fewer than 65 535 agents.
    #[inline]
    fn set(&mut self, k: usize, a: u32) {
        match self {
            Slots::Narrow(s) => s[k] = if a == NONE { u16::MAX } else { a as u16 },
            Slots::Wide(s) => s[k] = a,
        }
    }

    /// Appends `owners` (agents or [`NONE`]).
    fn extend(&mut self, owners: &[u32]) {
        match self {
            Slots::Narrow(s) => s.extend(
                owners
                    .iter()
                    .map(|&a| if a == NONE { u16::MAX } else { a as u16 }),
            ),
            Slots::Wide(s) => s.extend_from_slice(owners),
        }
    }
}

impl Table {
    fn new(inst: &Instance, paths: &Paths) -> Table {
        let vertices = inst.vertex_count();
        let mut goal_owner = vec![NONE; vertices];
        for (i, &g) in inst.goals.iter().enumerate() {
            goal_owner[g as usize] = i as u32;
        }
        let horizon = paths.iter().map(Vec::len).max().unwrap_or(1);
        let occ = if inst.agents() < usize::from(u16::MAX) {
            Slots::Narrow(vec![u16::MAX; vertices * horizon])
        } else {
            Slots::Wide(vec![NONE; vertices * horizon])
        };
        let mut t = Table {
            vertices,
            horizon,
            occ,
            goal_owner,
        };
        for (i, p) in paths.iter().enumerate() {
            t.write(p, i as u32);
        }
        t
    }

    #[inline]
    fn at(&self, v: u32, t: u32) -> u32 {
        let t = t as usize;
        if t < self.horizon {
            self.occ.get(t * self.vertices + v as usize)
        } else {
            self.goal_owner[v as usize]
        }
    }

    /// Sets `value` on agent `i`'s cells along `path` and on its goal to the horizon.
    fn write(&mut self, path: &[u32], value: u32) {
        let last = *path.last().expect("non-empty path");
        for t in 0..self.horizon {
            let v = path.get(t).copied().unwrap_or(last);
            self.occ.set(t * self.vertices + v as usize, value);
        }
    }

    /// Grows the horizon to `h`, the new steps filled with every goal's owner (everyone rests
    /// there at the old horizon) except the agents of `moving`, whose paths are rewritten.
    fn grow(&mut self, h: usize, moving: &[u32], goals: &[u32]) {
        if h <= self.horizon {
            return;
        }
        let old = self.horizon;
        for _ in old..h {
            self.occ.extend(&self.goal_owner);
        }
        for t in old..h {
            for &a in moving {
                self.occ
                    .set(t * self.vertices + goals[a as usize] as usize, NONE);
            }
        }
        self.horizon = h;
    }
}

/// The plan seen by a group being replanned: the table without the group's old paths, with the
/// new paths of the members planned so far.
struct View<'a> {
    table: &'a Table,
    group: &'a [u32],
    planned: Vec<(u32, Vec<u32>)>,
}

impl View<'_> {
    fn overlay(&self, v: u32, t: u32) -> u32 {
        for (m, p) in &self.planned {
            if p[(t as usize).min(p.len() - 1)] == v {
                return *m;
            }
        }
        NONE
    }
}

impl Occupancy for View<'_> {
    #[inline]
    fn occupant(&self, v: u32, t: u32) -> u32 {
        let b = self.table.at(v, t);
        if b != NONE && !self.group.contains(&b) {
            return b;
        }
        self.overlay(v, t)
    }

    fn last_visit(&self, v: u32) -> Option<u32> {
        // Beyond the horizon only goals are held, each by its owner for good.
        let owner = self.table.goal_owner[v as usize];
        if owner != NONE && !self.group.contains(&owner) {
            return Some(u32::MAX - 1);
        }
        (0..self.horizon())
            .rev()
            .find(|&t| self.occupant(v, t) != NONE)
    }

    fn horizon(&self) -> u32 {
        let planned = self.planned.iter().map(|(_, p)| p.len()).max().unwrap_or(0);
        self.table.horizon.max(planned) as u32
    }
}

/// A group and, if every member found a path within the budget, its new paths.
struct Proposal {
    heuristic: usize,
    group: Vec<u32>,
    paths: Option<Vec<Vec<u32>>>,
}

struct Refiner<'a> {
    inst: &'a Instance,
    guides: &'a Guides,
    options: &'a LnsOptions,
    paths: Paths,
    table: Table,
    /// Per vertex, how many (agent, time) pairs before arrival are on it.
    usage: Vec<u32>,
    lb: Vec<u32>,
    weights: [f64; 3],
}

/// Refines the valid plan `configs` (`configs[t][i]`, agent `i`'s vertex at step `t`) of `inst`
/// by large neighbourhood search until the deadline, `max_rounds`, `stall_rounds`, or the
/// lower bound is reached. The result is never costlier under `options.objective`, and is
/// valid if `configs` is (the caller re-validates it).
///
/// # Complexity
/// Per round `K` groups of `g` agents, each agent one space-time A\* (`O(E log E)`, `E ≤
/// V·(makespan + 1)` states); committing a group costs `O(g·makespan)`. Memory `4·V·makespan`
/// bytes for the table plus `O(E)` per search in flight.
///
/// # Panics
/// If `configs` is empty or does not list every agent of `inst` at each step.
pub fn refine(
    inst: &Instance,
    guides: &Guides,
    configs: &[Vec<u32>],
    options: &LnsOptions,
) -> LnsResult {
    refine_paths(inst, guides, paths_of(configs, &inst.goals), options)
}

/// [`refine`] taking the plan by value: its configurations are dropped as soon as they are
/// turned into the agents' paths, before the refiner's tables are allocated (at 10 000 agents
/// and makespan 1 540 the configurations take 62 MB).
///
/// # Complexity
/// As [`refine`].
///
/// # Panics
/// As [`refine`].
pub fn refine_owned(
    inst: &Instance,
    guides: &Guides,
    configs: Vec<Vec<u32>>,
    options: &LnsOptions,
) -> LnsResult {
    let paths = paths_of(&configs, &inst.goals);
    drop(configs);
    refine_paths(inst, guides, paths, options)
}

#[expect(
    clippy::too_many_lines,
    reason = "the LNS loop: destroy, repair, accept, with its deadline and statistics in one place"
)]
fn refine_paths(inst: &Instance, guides: &Guides, paths: Paths, options: &LnsOptions) -> LnsResult {
    let started = Instant::now();
    let n = inst.agents();
    let table = Table::new(inst, &paths);
    let mut usage = vec![0u32; inst.vertex_count()];
    for p in &paths {
        for &v in &p[..p.len() - 1] {
            usage[v as usize] += 1;
        }
    }
    let lb: Vec<u32> = (0..n).map(|i| guides.distance(i, inst.starts[i])).collect();
    let mut r = Refiner {
        inst,
        guides,
        options,
        paths,
        table,
        usage,
        lb,
        weights: [1.0; 3],
    };
    let mut stats = LnsStats::default();
    let mut improvements = Vec::new();
    let lb_soc: usize = r.lb.iter().map(|&d| d as usize).sum();
    let k = if options.proposals == 0 {
        rayon::current_num_threads().max(1)
    } else {
        options.proposals
    };
    let group_size = options.group_size.clamp(1, n.max(1));
    let mut stall = 0u64;
    let mut logged = (r.soc(), r.makespan());
    let expired = || options.deadline.is_some_and(|d| Instant::now() >= d);
    while n > 0
        && stats.rounds < options.max_rounds
        && (options.stall_rounds == 0 || stall < options.stall_rounds)
        && !expired()
        && r.soc() > lb_soc
    {
        let round = stats.rounds;
        let proposals: Vec<Proposal> = (0..k)
            .into_par_iter()
            .map(|j| {
                let mut rng = ChaCha8Rng::seed_from_u64(stream(options.seed, round, j as u64));
                r.propose(&mut rng, group_size)
            })
            .collect();
        stats.rounds += 1;
        stats.proposed += k as u64;
        let mut touched = vec![false; n];
        let mut gained = false;
        for p in proposals {
            let mut gain = 0;
            if let Some(paths) = &p.paths {
                stats.replanned += 1;
                if !p.group.iter().any(|&a| touched[a as usize])
                    && let Some(g) = r.commit(&p.group, paths)
                {
                    for &a in &p.group {
                        touched[a as usize] = true;
                    }
                    stats.accepted += 1;
                    gain = g;
                }
            }
            let h = p.heuristic;
            let reward = gain as f64 / p.group.len() as f64;
            r.weights[h] = ((1.0 - GAMMA) * r.weights[h] + GAMMA * reward).max(MIN_WEIGHT);
            if gain > 0 {
                stats.improved += 1;
                gained = true;
            }
        }
        if gained {
            stall = 0;
        } else {
            stall += 1;
        }
        // Equal-cost exchanges are accepted too and may move the other measure (the makespan
        // under `soc`): log every change, so the last entry is the returned plan's costs.
        let costs = (r.soc(), r.makespan());
        if costs != logged {
            logged = costs;
            improvements.push((started.elapsed(), costs.0, costs.1));
        }
    }
    stats.weights = r.weights;
    LnsResult {
        configs: configs_of(&r.paths),
        improvements,
        stats,
    }
}

/// A random stream's seed from the run's seed, the round and the proposal (SplitMix64 mixing).
fn stream(seed: u64, round: u64, j: u64) -> u64 {
    let mut z =
        seed ^ round.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ j.wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Per-agent paths of a plan, each cut at its cost (the step from which it rests on its goal).
fn paths_of(configs: &[Vec<u32>], goals: &[u32]) -> Paths {
    let n = goals.len();
    (0..n)
        .map(|i| {
            let mut end = configs.len() - 1;
            while end > 0 && configs[end - 1][i] == goals[i] {
                end -= 1;
            }
            configs[..=end].iter().map(|q| q[i]).collect()
        })
        .collect()
}

/// The plan of per-agent paths, as configurations up to the makespan.
fn configs_of(paths: &Paths) -> Vec<Vec<u32>> {
    let len = paths.iter().map(Vec::len).max().unwrap_or(1);
    (0..len)
        .map(|t| paths.iter().map(|p| p[t.min(p.len() - 1)]).collect())
        .collect()
}

fn cost(p: &[u32]) -> usize {
    p.len() - 1
}

impl Refiner<'_> {
    fn soc(&self) -> usize {
        self.paths.iter().map(|p| cost(p)).sum()
    }

    fn makespan(&self) -> usize {
        self.paths.iter().map(|p| cost(p)).max().unwrap_or(0)
    }

    fn rotations(&self) -> bool {
        self.options.rules.rotations
    }

    /// Chooses a group with a heuristic drawn from the weights and replans it against the
    /// table; `None` if an agent finds no path within the budget.
    fn propose(&self, rng: &mut ChaCha8Rng, size: usize) -> Proposal {
        let heuristic = match self.options.destroy {
            Destroy::Random => 0,
            Destroy::Congestion => 1,
            Destroy::Delay => 2,
            Destroy::Adaptive => {
                let total: f64 = self.weights.iter().sum();
                let mut x = rng.random::<f64>() * total;
                let mut h = 2;
                for (j, &w) in self.weights.iter().enumerate() {
                    if x < w {
                        h = j;
                        break;
                    }
                    x -= w;
                }
                h
            }
        };
        let mut group = match HEURISTICS[heuristic] {
            Destroy::Congestion => self.congestion_group(rng, size),
            Destroy::Delay => self.delay_group(rng, size),
            Destroy::Random | Destroy::Adaptive => Vec::new(),
        };
        self.fill_random(rng, &mut group, size);
        group.shuffle(rng);
        let paths = self.replan(&group);
        Proposal {
            heuristic,
            group,
            paths,
        }
    }

    /// Adds distinct random agents until `group` has `size`.
    fn fill_random(&self, rng: &mut ChaCha8Rng, group: &mut Vec<u32>, size: usize) {
        let n = self.paths.len();
        while group.len() < size.min(n) {
            let a = rng.random_range(0..n) as u32;
            if !group.contains(&a) {
                group.push(a);
            }
        }
    }

    /// Agents on a much-used vertex (best of a tournament over random path cells) and its
    /// neighbours, scanned from a random time.
    fn congestion_group(&self, rng: &mut ChaCha8Rng, size: usize) -> Vec<u32> {
        let n = self.paths.len();
        let mut hot = NONE;
        for _ in 0..TOURNAMENT {
            let p = &self.paths[rng.random_range(0..n)];
            let v = p[rng.random_range(0..p.len())];
            if hot == NONE || self.usage[v as usize] > self.usage[hot as usize] {
                hot = v;
            }
        }
        let mut cells = vec![hot];
        cells.extend_from_slice(self.inst.neighbors(hot));
        let h = self.table.horizon;
        let t0 = rng.random_range(0..h);
        let mut group = Vec::with_capacity(size);
        for dt in 0..h {
            let t = ((t0 + dt) % h) as u32;
            for &v in &cells {
                let b = self.table.at(v, t);
                // Agents resting on their goal there are not in the way of anyone passing.
                if b != NONE && (t as usize) < self.paths[b as usize].len() && !group.contains(&b) {
                    group.push(b);
                    if group.len() == size {
                        return group;
                    }
                }
            }
        }
        group
    }

    /// A late agent (best of a tournament by delay), the last agents to cross its goal, and
    /// the agents on its shortest route at the times it would pass there.
    fn delay_group(&self, rng: &mut ChaCha8Rng, size: usize) -> Vec<u32> {
        let n = self.paths.len();
        let mut late = rng.random_range(0..n);
        let delay = |i: usize| cost(&self.paths[i]) - self.lb[i] as usize;
        for _ in 0..TOURNAMENT {
            let i = rng.random_range(0..n);
            if delay(i) > delay(late) {
                late = i;
            }
        }
        let mut group = vec![late as u32];
        if delay(late) == 0 {
            return group;
        }
        // The last agents to cross its goal before it may rest there (they hold it back).
        let goal = self.inst.goals[late];
        for t in (0..self.table.horizon as u32).rev() {
            let b = self.table.at(goal, t);
            if b != NONE && b as usize != late && !group.contains(&b) {
                group.push(b);
                if group.len() * 2 >= size {
                    break;
                }
            }
        }
        // Walk a shortest route of `late` from its start, ties at random.
        let dist = self.guides.distances(late);
        let mut v = self.inst.starts[late];
        let mut t = 0u32;
        while group.len() < size {
            for tt in [t, t + 1] {
                let b = self.table.at(v, tt);
                if b != NONE && !group.contains(&b) {
                    group.push(b);
                    if group.len() == size {
                        return group;
                    }
                }
            }
            if dist.get(v) == 0 {
                break;
            }
            let next: Vec<u32> = self
                .inst
                .neighbors(v)
                .iter()
                .copied()
                .filter(|&u| dist.get(u) < dist.get(v))
                .collect();
            v = next[rng.random_range(0..next.len())];
            t += 1;
        }
        group
    }

    /// New paths for `group`, planned in its order against the others; `None` when the budget
    /// (the group's old cost) cannot be met.
    fn replan(&self, group: &[u32]) -> Option<Vec<Vec<u32>>> {
        let old: Vec<usize> = group
            .iter()
            .map(|&a| cost(&self.paths[a as usize]))
            .collect();
        let mut view = View {
            table: &self.table,
            group,
            planned: Vec::with_capacity(group.len()),
        };
        let makespan = self.makespan();
        let mut budget: usize = old.iter().sum();
        for (j, &a) in group.iter().enumerate() {
            let i = a as usize;
            let rest_lb: usize = group[j + 1..]
                .iter()
                .map(|&b| self.lb[b as usize] as usize)
                .sum();
            let max_cost = match self.options.objective {
                Objective::Soc => budget.checked_sub(rest_lb)?,
                Objective::Makespan => makespan,
            };
            let q = Query {
                start: self.inst.starts[i],
                goal: self.inst.goals[i],
                dist: self.guides.distances(i),
                max_cost: u32::try_from(max_cost).unwrap_or(u32::MAX),
                rotations: self.rotations(),
                deadline: self.options.deadline,
                node_limit: self.options.node_limit,
            };
            let p = stastar::plan(self.inst, &view, &q)?;
            budget = budget.saturating_sub(cost(&p));
            view.planned.push((a, p));
        }
        Some(view.planned.into_iter().map(|(_, p)| p).collect())
    }

    /// Commits `p` if it still fits the table and does not raise the cost; returns the gain
    /// (old minus new sum of costs, or makespan gain for the makespan objective).
    fn commit(&mut self, group: &[u32], paths: &[Vec<u32>]) -> Option<usize> {
        let old: usize = group.iter().map(|&a| cost(&self.paths[a as usize])).sum();
        let new: usize = paths.iter().map(|q| cost(q)).sum();
        let gain = match self.options.objective {
            Objective::Soc => {
                if new > old {
                    return None;
                }
                old - new
            }
            Objective::Makespan => {
                let before = self.makespan();
                let after = (0..self.paths.len())
                    .filter(|i| !group.contains(&(*i as u32)))
                    .map(|i| cost(&self.paths[i]))
                    .chain(paths.iter().map(|q| cost(q)))
                    .max()
                    .unwrap_or(0);
                if (after, new) > (before, old) {
                    return None;
                }
                if after < before {
                    before - after
                } else {
                    old - new
                }
            }
        };
        // Re-check against the table as committed so far.
        let mut view = View {
            table: &self.table,
            group,
            planned: Vec::with_capacity(group.len()),
        };
        for (&a, q) in group.iter().zip(paths) {
            if q[0] != self.inst.starts[a as usize]
                || *q.last().expect("non-empty") != self.inst.goals[a as usize]
                || !stastar::path_fits(self.inst, &view, q, self.rotations())
            {
                return None;
            }
            view.planned.push((a, q.clone()));
        }
        for (&a, q) in group.iter().zip(paths) {
            let i = a as usize;
            let old_path = std::mem::replace(&mut self.paths[i], q.clone());
            self.table.write(&old_path, NONE);
            for &v in &old_path[..old_path.len() - 1] {
                self.usage[v as usize] -= 1;
            }
        }
        let h = paths.iter().map(Vec::len).max().unwrap_or(0);
        self.table.grow(h, group, &self.inst.goals);
        for (&a, q) in group.iter().zip(paths) {
            self.table.write(q, a);
            for &v in &q[..q.len() - 1] {
                self.usage[v as usize] += 1;
            }
        }
        Some(gain)
    }
}
