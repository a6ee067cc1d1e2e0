//! LaCAM, lazy constraints addition search (Okumura, AAAI 2023), with the LaCAM* refinements
//! (Okumura, IJCAI 2023): a depth-first search over *configurations* (one cell per agent)
//! whose successors are generated lazily, one at a time, by [`Pibt`] under constraints.
//!
//! Each search node keeps a breadth-first queue of constraint sets ("agent `a` goes to `u`,
//! agent `b` to `w`, ..."), growing by one agent per level: first the agents off their goals
//! in priority order, then those on their goals next to them, then the rest. A node is revisited
//! until its queue is empty; the queue of a node eventually holds every full assignment, so
//! every successor configuration is eventually generated. Hence the search is **complete**:
//! a solvable instance is eventually solved, and an unsolvable one is proven so when no node
//! is left (only feasible for small instances: the queues grow like `5^N`).
//!
//! After the first solution, LaCAM* keeps searching when asked to ([`SearchOptions::refine`]):
//! revisiting a known configuration rewires the search graph (a Dijkstra update of the cost
//! from the start), nodes whose cost plus heuristic cannot beat the best solution are pruned,
//! and with a small probability the search restarts from the start configuration. If the
//! search space runs out, the solution is optimal for the search's cost model.
//!
//! Cost models ([`Objective`]): `Soc` counts, per step, the agents not resting on their goal
//! (LaCAM*'s "sum of loss"; the plan's sum of costs is at least this); `Makespan` counts steps.

use std::collections::VecDeque;
use std::rc::Rc;
use std::time::{Duration, Instant};

use rand::seq::SliceRandom;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::guide::Guides;
use super::instance::{Instance, NONE};
use super::pibt::Pibt;
use super::plan::Rules;
use super::scatter::Scatter;

/// What the search minimises after its first solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Objective {
    /// Sum over steps of the agents not resting on their goals (sum of loss).
    #[default]
    Soc,
    /// Number of steps.
    Makespan,
}

impl Objective {
    /// The name used on the command line and in records.
    pub fn name(self) -> &'static str {
        match self {
            Objective::Soc => "soc",
            Objective::Makespan => "makespan",
        }
    }
}

/// How to search.
#[derive(Debug, Clone)]
pub struct SearchOptions {
    /// Stop when this instant passes (checked once per iteration).
    pub deadline: Option<Instant>,
    /// Seed of the tie-breaking and constraint-order randomness.
    pub seed: u64,
    /// Whether rotations are allowed.
    pub rules: Rules,
    /// Cost model of the refinement.
    pub objective: Objective,
    /// Keep improving after the first solution until the deadline or exhaustion (LaCAM*).
    pub refine: bool,
    /// Use PIBT's swap operation.
    pub swap: bool,
    /// Probability of restarting from the start node when a known configuration comes up.
    pub restart_rate: f64,
    /// Stop (keeping any solution found) when the search nodes' memory passes this many bytes.
    pub memory_limit: usize,
    /// PIBT draws per successor; the one of least edge cost plus heuristic is kept.
    pub samples: usize,
}

impl Default for SearchOptions {
    fn default() -> Self {
        SearchOptions {
            deadline: None,
            seed: 0,
            rules: Rules::default(),
            objective: Objective::Soc,
            refine: false,
            swap: true,
            restart_rate: 0.001,
            memory_limit: 4 << 30,
            samples: 1,
        }
    }
}

/// How a search ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SearchStatus {
    /// A solution was found.
    Solved,
    /// Every reachable configuration was explored without reaching the goals: no solution.
    Unsolvable,
    /// The deadline passed before a solution was found.
    TimedOut,
    /// The memory limit was reached before a solution was found.
    OutOfMemory,
}

/// A solution: the configurations from the starts to the goals.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Solution {
    /// `configs[t][i]`: agent `i`'s vertex at step `t`.
    pub configs: Vec<Vec<u32>>,
    /// Time from the start of the search.
    pub elapsed: Duration,
    /// Cost in the search's model ([`Objective`]).
    pub cost: u64,
}

/// What a search found.
#[derive(Debug, Clone)]
pub struct SearchResult {
    /// How it ended.
    pub status: SearchStatus,
    /// The first solution.
    pub first: Option<Solution>,
    /// The best solution when the search stopped (the first one unless refined).
    pub best: Option<Solution>,
    /// Whether the search space was exhausted (then `best` is optimal for the cost model).
    pub exhausted: bool,
    /// `(time, cost)` each time the best cost improved, the first solution included.
    pub improvements: Vec<(Duration, u64)>,
    /// Search iterations.
    pub iterations: u64,
    /// Configurations generated.
    pub nodes: usize,
    /// PIBT calls that failed under their constraints.
    pub pibt_failures: u64,
}

/// A low-level node: one constraint (agent, vertex) on top of its parent's.
#[derive(Debug, Clone, Copy)]
struct Constraint {
    parent: u32,
    agent: u32,
    vertex: u32,
    depth: u32,
}

/// A high-level node: a configuration and its lazily expanded constraint queue.
#[derive(Debug)]
struct Node {
    config: Rc<[u32]>,
    parent: u32,
    successors: Vec<u32>,
    g: u64,
    h: u64,
    priorities: Vec<f32>,
    order: Vec<u32>,
    constrain: Vec<u32>,
    pending: VecDeque<u32>,
}

impl Node {
    fn f(&self) -> u64 {
        self.g + self.h
    }
}

struct Search<'a> {
    inst: &'a Instance,
    guides: &'a Guides,
    options: &'a SearchOptions,
    nodes: Vec<Node>,
    constraints: Vec<Constraint>,
    /// Every node by its configuration: `(hash, node)`, the hash computed once per
    /// configuration ([`config_hash`]; at 10 000 agents a configuration is 40 KB to hash).
    explored: hashbrown::HashTable<(u64, u32)>,
    open: Vec<u32>,
    goal: Option<u32>,
    rng: ChaCha8Rng,
    bytes: usize,
    holder: Vec<u32>,
}

/// Runs LaCAM (LaCAM* with [`SearchOptions::refine`]) on `inst` with `guides` ranking each
/// agent's candidate cells.
///
/// # Panics
/// When `guides` were not built for `inst` (an agent without a guide); never otherwise.
///
/// # Complexity
/// Per iteration one PIBT step (`O(N·Δ)`) and one hash of a configuration (`O(N)`); memory
/// `O(N)` per configuration generated.
pub fn search(inst: &Instance, guides: &Guides, options: &SearchOptions) -> SearchResult {
    search_with(inst, guides, None, options)
}

/// [`search`] with PIBT following `scatter`'s paths where the agents stand on them
/// ([`Pibt::with_scatter`]). With [`SearchOptions::samples`] above 1 the draws of a successor
/// run in parallel on the current rayon pool, each with its own random stream (the result
/// depends on the seed, not on the thread count); PIBT recurses once per agent it pushes, so
/// that pool's threads need stacks as large as the caller's.
///
/// # Panics
/// When `guides` or `scatter` were not built for `inst`; never otherwise.
///
/// # Complexity
/// As [`search`], times the draws per successor (divided by the threads).
pub fn search_with(
    inst: &Instance,
    guides: &Guides,
    scatter: Option<&Scatter>,
    options: &SearchOptions,
) -> SearchResult {
    let started = Instant::now();
    let mut s = Search::new(inst, guides, options);
    // One PIBT per draw, each with its own stream, so the draws can run in parallel and the
    // result does not depend on the thread count.
    let mut pibt: Vec<Pibt<'_>> = (0..options.samples.max(1) as u64)
        .map(|k| {
            let seed = if k == 0 {
                options.seed
            } else {
                options.seed ^ k.wrapping_mul(0x9e37_79b9_7f4a_7c15)
            };
            Pibt::new(inst, guides, options.rules, options.swap, seed).with_scatter(scatter)
        })
        .collect();
    let root = s.add_node(inst.starts.clone().into(), NONE);
    s.open.push(root);
    let mut result = SearchResult {
        status: SearchStatus::TimedOut,
        first: None,
        best: None,
        exhausted: false,
        improvements: Vec::new(),
        iterations: 0,
        nodes: 0,
        pibt_failures: 0,
    };
    let mut to = vec![NONE; inst.agents()];
    let mut out_of_memory = false;
    while let Some(&top) = s.open.last() {
        if options.deadline.is_some_and(|d| Instant::now() >= d) {
            break;
        }
        if s.bytes > options.memory_limit {
            out_of_memory = true;
            break;
        }
        result.iterations += 1;
        if s.nodes[top as usize].pending.is_empty() {
            s.open.pop();
            s.release(top);
            continue;
        }
        if let Some(goal) = s.goal {
            if s.nodes[top as usize].f() >= s.nodes[goal as usize].g {
                s.open.pop();
                continue;
            }
        } else if *s.nodes[top as usize].config == *inst.goals {
            s.goal = Some(top);
            let sol = s.solution(top, started);
            result.improvements.push((sol.elapsed, sol.cost));
            result.first = Some(sol);
            if !options.refine {
                break;
            }
            continue;
        }
        let l = s.nodes[top as usize]
            .pending
            .pop_front()
            .expect("non-empty");
        s.expand_constraint(top, l);
        s.constrained(l, &mut to);
        if !s.successor(&mut pibt, top, &mut to) {
            result.pibt_failures += 1;
            continue;
        }
        s.insert(top, &to, root, started, &mut result);
    }
    s.finish(result, started, out_of_memory)
}

impl<'a> Search<'a> {
    fn new(inst: &'a Instance, guides: &'a Guides, options: &'a SearchOptions) -> Search<'a> {
        Search {
            inst,
            guides,
            options,
            nodes: Vec::new(),
            constraints: vec![Constraint {
                parent: NONE,
                agent: NONE,
                vertex: NONE,
                depth: 0,
            }],
            explored: hashbrown::HashTable::new(),
            open: Vec::new(),
            goal: None,
            rng: ChaCha8Rng::seed_from_u64(options.seed ^ 0x1a_ca_3d),
            bytes: 0,
            holder: vec![NONE; inst.vertex_count()],
        }
    }
}

impl Search<'_> {
    /// `to` holds the vertex constraint `l` and its ancestors impose, `NONE` for free agents.
    fn constrained(&self, l: u32, to: &mut [u32]) {
        to.fill(NONE);
        let mut c = l;
        while self.constraints[c as usize].depth > 0 {
            let k = self.constraints[c as usize];
            to[k.agent as usize] = k.vertex;
            c = k.parent;
        }
    }

    /// Completes the constrained configuration `to` into a successor of node `top` by PIBT
    /// (with several samples: the draw of least edge cost + heuristic, LaCAM3's Monte-Carlo
    /// configuration generation). False when PIBT fails under the constraints.
    fn successor(&mut self, pibt: &mut [Pibt<'_>], top: u32, to: &mut [u32]) -> bool {
        use rayon::prelude::*;
        let order = std::mem::take(&mut self.nodes[top as usize].order);
        let from = &self.nodes[top as usize].config;
        let ok = if pibt.len() <= 1 {
            pibt[0].step(from, to, &order)
        } else {
            let base = to.to_vec();
            let (inst, guides, objective) = (self.inst, self.guides, self.options.objective);
            let from_slice: &[u32] = from;
            let order_slice: &[u32] = &order;
            // Draws in parallel; the least cost, then the lowest draw index, wins.
            let best = pibt
                .par_iter_mut()
                .enumerate()
                .filter_map(|(k, p)| {
                    let mut cand = base.clone();
                    p.step(from_slice, &mut cand, order_slice).then(|| {
                        let f = edge_cost(inst, objective, from_slice, &cand)
                            + heuristic(inst, guides, objective, &cand);
                        (f, k, cand)
                    })
                })
                .min_by_key(|(f, k, _)| (*f, *k))
                .map(|(f, _, cand)| (f, cand));
            match best {
                Some((_, cand)) => {
                    to.copy_from_slice(&cand);
                    true
                }
                None => false,
            }
        };
        self.nodes[top as usize].order = order;
        ok
    }

    /// Adds the successor `to` of `top`: a known configuration rewires the search graph (and
    /// may improve the best solution, or restart from `root`), a new one becomes a node; either
    /// is opened unless it cannot beat the best solution.
    fn insert(
        &mut self,
        top: u32,
        to: &[u32],
        root: u32,
        started: Instant,
        result: &mut SearchResult,
    ) {
        let hash = config_hash(to);
        let nodes = &self.nodes;
        let known = self
            .explored
            .find(hash, |&(h, id)| {
                h == hash && *nodes[id as usize].config == *to
            })
            .map(|&(_, id)| id);
        if let Some(existing) = known {
            let before = self.goal.map(|g| self.nodes[g as usize].g);
            self.rewrite(top, existing);
            if let (Some(b), Some(g)) = (before, self.goal)
                && self.nodes[g as usize].g < b
            {
                result
                    .improvements
                    .push((started.elapsed(), self.nodes[g as usize].g));
            }
            let insert = if self.rng.random_bool(self.options.restart_rate) {
                root
            } else {
                existing
            };
            if self
                .goal
                .is_none_or(|g| self.nodes[insert as usize].f() < self.nodes[g as usize].g)
            {
                self.open.push(insert);
            }
        } else {
            let new = self.add_node_hashed(to.into(), top, hash);
            self.nodes[top as usize].successors.push(new);
            if self
                .goal
                .is_none_or(|g| self.nodes[new as usize].f() < self.nodes[g as usize].g)
            {
                self.open.push(new);
            }
        }
    }

    /// The result once the loop stops: the best solution and how the search ended.
    fn finish(
        &self,
        mut result: SearchResult,
        started: Instant,
        out_of_memory: bool,
    ) -> SearchResult {
        result.nodes = self.nodes.len();
        result.exhausted = self.open.is_empty();
        if let Some(goal) = self.goal {
            result.status = SearchStatus::Solved;
            let mut best = self.solution(goal, started);
            if let Some(first) = &result.first
                && first.cost <= best.cost
            {
                best = first.clone();
            }
            result.best = Some(best);
        } else if result.exhausted {
            result.status = SearchStatus::Unsolvable;
        } else if out_of_memory {
            result.status = SearchStatus::OutOfMemory;
        }
        result
    }
    fn edge_cost(&self, a: &[u32], b: &[u32]) -> u64 {
        edge_cost(self.inst, self.options.objective, a, b)
    }

    fn heuristic(&self, q: &[u32]) -> u64 {
        heuristic(self.inst, self.guides, self.options.objective, q)
    }

    /// Adds a node for `config` reached from `parent` (`NONE` for the root).
    fn add_node(&mut self, config: Rc<[u32]>, parent: u32) -> u32 {
        let hash = config_hash(&config);
        self.add_node_hashed(config, parent, hash)
    }

    /// [`add_node`](Self::add_node) with the configuration's [`config_hash`] known.
    fn add_node_hashed(&mut self, config: Rc<[u32]>, parent: u32, hash: u64) -> u32 {
        let n = config.len();
        let priorities: Vec<f32> = if parent == NONE {
            (0..n)
                .map(|i| self.guides.distance(i, config[i]) as f32 / n as f32)
                .collect()
        } else {
            let p = &self.nodes[parent as usize].priorities;
            (0..n)
                .map(|i| {
                    if config[i] == self.inst.goals[i] {
                        p[i] - p[i].floor()
                    } else {
                        p[i] + 1.0
                    }
                })
                .collect()
        };
        debug_assert!(priorities.iter().all(|p| *p >= 0.0));
        let order = if parent == NONE {
            priority_order(&priorities)
        } else {
            let p = &self.nodes[parent as usize];
            child_order(&p.order, &p.priorities, &priorities)
        };
        let g = if parent == NONE {
            0
        } else {
            let p = &self.nodes[parent as usize];
            p.g + self.edge_cost(&p.config, &config)
        };
        let h = self.heuristic(&config);
        let id = self.nodes.len() as u32;
        self.explored.insert_unique(hash, (hash, id), |&(h, _)| h);
        self.bytes += 20 * n + 160;
        self.nodes.push(Node {
            config,
            parent,
            successors: Vec::new(),
            g,
            h,
            priorities,
            order,
            constrain: Vec::new(),
            pending: VecDeque::from([0]),
        });
        id
    }

    /// The order in which the constraint queue fixes agents: the agents off their goals (by
    /// priority), then the agents on their goals next to one of them (the ones PIBT is likely
    /// to push aside), then the rest. Any order keeps the search complete; this one reaches
    /// the agents that block others at a shallow depth. `O(N)`.
    fn constraint_order(&mut self, config: &[u32], order: &[u32]) -> Vec<u32> {
        let goals = &self.inst.goals;
        for (i, &v) in config.iter().enumerate() {
            self.holder[v as usize] = i as u32;
        }
        // One class per agent, in agent order (the configuration is read in sequence), then
        // three passes over the priority order that read only the classes.
        let class: Vec<u8> = (0..config.len())
            .map(|i| {
                if config[i] != goals[i] {
                    return 0;
                }
                let blocking = self.inst.neighbors(config[i]).iter().any(|&u| {
                    let j = self.holder[u as usize];
                    j != NONE && config[j as usize] != goals[j as usize]
                });
                if blocking { 1 } else { 2 }
            })
            .collect();
        let mut out = Vec::with_capacity(order.len());
        for c in 0..3 {
            out.extend(order.iter().copied().filter(|&i| class[i as usize] == c));
        }
        for &v in config {
            self.holder[v as usize] = NONE;
        }
        out
    }

    /// Drops what an exhausted node no longer needs (its agent order and priorities).
    fn release(&mut self, id: u32) {
        let node = &mut self.nodes[id as usize];
        if !node.order.is_empty() {
            self.bytes = self.bytes.saturating_sub(12 * node.order.len());
            node.order = Vec::new();
            node.constrain = Vec::new();
            node.priorities = Vec::new();
            node.pending = VecDeque::new();
        }
    }

    /// The agent the constraints of depth `depth + 1` of node `id` fix: entry `depth` of the
    /// node's [`constraint_order`](Self::constraint_order), computed when first needed beyond
    /// its first entry. The first entry, all that most nodes of a first search ever need, is
    /// the first agent off its goal in priority order (the order's first class), found
    /// without classifying the others. `O(N)`.
    fn constrained_agent(&mut self, id: u32, depth: usize) -> u32 {
        let node = &self.nodes[id as usize];
        if let Some(&a) = node.constrain.get(depth) {
            return a;
        }
        let goals = &self.inst.goals;
        if depth == 0
            && let Some(&a) = node
                .order
                .iter()
                .find(|&&i| node.config[i as usize] != goals[i as usize])
        {
            return a;
        }
        let config = node.config.clone();
        let order = std::mem::take(&mut self.nodes[id as usize].order);
        let constrain = self.constraint_order(&config, &order);
        let node = &mut self.nodes[id as usize];
        node.order = order;
        node.constrain = constrain;
        node.constrain[depth]
    }

    /// Queues the children of constraint `l` of node `id`: the next agent in the node's order
    /// at each of its candidate cells, in random order.
    fn expand_constraint(&mut self, id: u32, l: u32) {
        let depth = self.constraints[l as usize].depth;
        let node = &self.nodes[id as usize];
        if depth as usize >= node.config.len() {
            return;
        }
        let agent = self.constrained_agent(id, depth as usize);
        let node = &self.nodes[id as usize];
        let v = node.config[agent as usize];
        let mut cands: Vec<u32> = self.inst.neighbors(v).to_vec();
        cands.push(v);
        cands.shuffle(&mut self.rng);
        for u in cands {
            let c = self.constraints.len() as u32;
            self.constraints.push(Constraint {
                parent: l,
                agent,
                vertex: u,
                depth: depth + 1,
            });
            self.nodes[id as usize].pending.push_back(c);
        }
        self.bytes += 5 * 20;
    }

    /// LaCAM*'s rewiring: records the edge `from → to` and propagates any cost decrease
    /// (Dijkstra over the known edges; positive edge costs keep the parent links acyclic).
    fn rewrite(&mut self, from: u32, to: u32) {
        if !self.nodes[from as usize].successors.contains(&to) {
            self.nodes[from as usize].successors.push(to);
        }
        let mut queue = VecDeque::from([from]);
        while let Some(a) = queue.pop_front() {
            let succ = self.nodes[a as usize].successors.clone();
            for b in succ {
                let g = self.nodes[a as usize].g
                    + self.edge_cost(
                        &self.nodes[a as usize].config,
                        &self.nodes[b as usize].config,
                    );
                if g < self.nodes[b as usize].g {
                    let nb = &mut self.nodes[b as usize];
                    nb.g = g;
                    nb.parent = a;
                    queue.push_back(b);
                    if let Some(goal) = self.goal
                        && b != goal
                        && self.nodes[b as usize].f() < self.nodes[goal as usize].g
                    {
                        self.open.push(b);
                    }
                }
            }
        }
    }

    /// The configurations from the root to node `id`.
    fn solution(&self, id: u32, started: Instant) -> Solution {
        let mut configs = Vec::new();
        let mut k = id;
        while k != NONE {
            configs.push(self.nodes[k as usize].config.to_vec());
            k = self.nodes[k as usize].parent;
        }
        configs.reverse();
        Solution {
            configs,
            elapsed: started.elapsed(),
            cost: self.nodes[id as usize].g,
        }
    }
}

/// The cost of the step `a → b` in `objective`'s model: agents not resting on their goals
/// (sum of loss), or 1 (makespan). `O(N)`.
fn edge_cost(inst: &Instance, objective: Objective, a: &[u32], b: &[u32]) -> u64 {
    match objective {
        Objective::Soc => {
            let goals = &inst.goals;
            (0..a.len())
                .filter(|&i| a[i] != goals[i] || b[i] != goals[i])
                .count() as u64
        }
        Objective::Makespan => 1,
    }
}

/// The hash of a configuration in the search's node table (fixed seeds: the same on every
/// run). `O(N)`.
fn config_hash(q: &[u32]) -> u64 {
    static STATE: std::sync::LazyLock<ahash::RandomState> =
        std::sync::LazyLock::new(|| ahash::RandomState::with_seeds(7, 11, 13, 17));
    STATE.hash_one(q)
}

/// The sort key of agent `i` of priority `p`: highest priority first, ties by agent index
/// (the order a stable sort of `0..n` gives); priorities are non-negative, so their bits
/// order as their values.
#[inline]
fn priority_key(i: usize, p: f32) -> u64 {
    (u64::from(!p.to_bits()) << 32) | i as u64
}

/// The agents in priority order ([`priority_key`]), by one unstable sort of packed keys.
/// `O(N log N)`.
fn priority_order(priorities: &[f32]) -> Vec<u32> {
    let mut keys: Vec<u64> = priorities
        .iter()
        .enumerate()
        .map(|(i, &p)| priority_key(i, p))
        .collect();
    keys.sort_unstable();
    keys.iter().map(|&k| k as u32).collect()
}

/// [`priority_order`] of a child's `priorities`, from its parent's `order` and
/// `parent_priorities`, in `O(N)` plus a sort of the agents that just reached their goals.
/// A child's priority is the parent's plus one (an agent off its goal), the parent's itself
/// (on its goal, already below one), or its fractional part (just arrived): the first two
/// keep the parent's order (`p + 1` only weakly: rounding may tie two priorities, which the
/// agent index then orders, so that run is insertion-sorted, `O(N)` when nearly sorted), the
/// few of the third are sorted, and the three runs are merged.
fn child_order(order: &[u32], parent_priorities: &[f32], priorities: &[f32]) -> Vec<u32> {
    let n = order.len();
    let mut raised: Vec<u64> = Vec::with_capacity(n);
    let mut kept: Vec<u64> = Vec::new();
    let mut arrived: Vec<u64> = Vec::new();
    for &i in order {
        let (old, new) = (parent_priorities[i as usize], priorities[i as usize]);
        let key = priority_key(i as usize, new);
        if new.to_bits() == old.to_bits() {
            kept.push(key);
        } else if new >= old {
            raised.push(key);
        } else {
            arrived.push(key);
        }
    }
    for k in 1..raised.len() {
        let mut j = k;
        while j > 0 && raised[j - 1] > raised[j] {
            raised.swap(j - 1, j);
            j -= 1;
        }
    }
    arrived.sort_unstable();
    merge3(&raised, &kept, &arrived)
}

/// The agents of three sorted key runs, merged in key order. `O(total)`.
fn merge3(a: &[u64], b: &[u64], c: &[u64]) -> Vec<u32> {
    let mut out = Vec::with_capacity(a.len() + b.len() + c.len());
    let (mut i, mut j, mut k) = (0, 0, 0);
    loop {
        let x = a.get(i).copied().unwrap_or(u64::MAX);
        let y = b.get(j).copied().unwrap_or(u64::MAX);
        let z = c.get(k).copied().unwrap_or(u64::MAX);
        let m = x.min(y).min(z);
        if m == u64::MAX {
            break;
        }
        out.push(m as u32);
        if m == x {
            i += 1;
        } else if m == y {
            j += 1;
        } else {
            k += 1;
        }
    }
    out
}

/// The search's heuristic of `q`: the sum (or the largest) of the agents' distances to their
/// goals. `O(N)`.
fn heuristic(inst: &Instance, guides: &Guides, objective: Objective, q: &[u32]) -> u64 {
    // Each agent's distance lies in its own row (another page for every agent): an agent on
    // its goal is at distance 0 unread, and the rows a few agents ahead are prefetched so
    // that the other reads overlap.
    const AHEAD: usize = 16;
    let goals = &inst.goals;
    let d = q.iter().enumerate().map(|(i, &v)| {
        if let Some(&w) = q.get(i + AHEAD)
            && w != goals[i + AHEAD]
        {
            guides.prefetch(i + AHEAD, w);
        }
        if v == goals[i] {
            0
        } else {
            u64::from(guides.distance(i, v))
        }
    });
    match objective {
        Objective::Soc => d.sum(),
        Objective::Makespan => d.max().unwrap_or(0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// The child's order built from the parent's is the order a full sort gives, with
        /// priorities grown as the search grows them (off the goal +1, on it the fractional
        /// part), rounding ties of large priorities included.
        #[test]
        fn child_order_is_the_sorted_order(
            start in prop::collection::vec(0u32..2000, 1..300),
            steps in prop::collection::vec(prop::collection::vec(any::<bool>(), 300), 1..6),
            scale in prop_oneof![Just(1.0f32), Just(1000.0), Just(3.0e6)],
        ) {
            let n = start.len();
            let mut p: Vec<f32> = start.iter().map(|&d| d as f32 / n as f32 * scale).collect();
            let mut order = priority_order(&p);
            for on_goal in &steps {
                let next: Vec<f32> = (0..n)
                    .map(|i| if on_goal[i] { p[i] - p[i].floor() } else { p[i] + 1.0 })
                    .collect();
                let built = child_order(&order, &p, &next);
                prop_assert_eq!(&built, &priority_order(&next));
                order = built;
                p = next;
            }
        }
    }
}
