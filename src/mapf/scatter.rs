//! Space-utilisation optimisation of the guides ("scatter", as LaCAM3 calls it; Okumura,
//! AAMAS 2024): before the search, each agent gets one path from its start to its goal, at
//! most `margin` steps longer than its shortest, chosen to cross as few of the other agents'
//! paths as possible; PIBT then ranks the next cell of that path first (see
//! [`Guides::set_scatter`](super::guide::Guides::set_scatter)). Agents then spread over the
//! map's parallel corridors instead of all crowding the same shortest routes.
//!
//! The paths are built in rounds, agents in a seeded random order: each agent's path is
//! removed from a space-time count table, replanned by a best-first search that minimises,
//! lexicographically, the collisions with the counted paths (an agent on the cell at the same
//! time, or resting there on its goal; or one moving the other way along the same edge), then
//! length, and put back. Rounds go on (at least two)
//! while the total collision count falls, until [`ScatterOptions::rounds`] or the deadline.
//! When the first round, extrapolated from its first agents, would not end before the
//! deadline, there is no scatter at all (its time would be spent for a few agents only).
//!
//! Memory: the count table `V·(T + 1)` `u16` (`T` the makespan lower bound plus the margin)
//! while building; the result, 8 bytes per (agent, path step).

use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::time::Instant;

use ahash::AHashMap;
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

use super::guide::Guides;
use super::instance::{Instance, NONE};

/// How the scatter paths are built.
#[derive(Debug, Clone, Copy)]
pub struct ScatterOptions {
    /// Steps a path may be longer than the agent's shortest.
    pub margin: u32,
    /// Most rounds over all agents.
    pub rounds: usize,
    /// Stop (keeping the paths of the last finished agent) when this instant passes.
    pub deadline: Option<Instant>,
    /// Seed of the agents' planning order.
    pub seed: u64,
}

impl Default for ScatterOptions {
    fn default() -> Self {
        ScatterOptions {
            margin: 10,
            rounds: 8,
            deadline: None,
            seed: 0,
        }
    }
}

/// Each agent's preferred next vertex at each vertex of its scatter path.
#[derive(Debug, Clone, Default)]
pub struct Scatter {
    /// Agent `i`'s entries are `entries[offsets[i]..offsets[i + 1]]`, sorted by vertex.
    offsets: Vec<u32>,
    /// `(vertex, next vertex)` pairs.
    entries: Vec<(u32, u32)>,
    /// Collisions counted in each finished round.
    pub collisions: Vec<u64>,
    /// Sum of the paths' lengths.
    pub length: u64,
}

impl Scatter {
    /// The next vertex of agent `i`'s path after `v`, if `v` is on it (and not its goal).
    /// `O(log path length)`.
    #[inline]
    pub fn next(&self, i: usize, v: u32) -> Option<u32> {
        let (a, b) = (self.offsets[i] as usize, self.offsets[i + 1] as usize);
        let row = &self.entries[a..b];
        row.binary_search_by_key(&v, |e| e.0).ok().map(|k| row[k].1)
    }

    /// No path for any of `n` agents (PIBT follows the guide alone).
    pub fn none(n: usize) -> Scatter {
        Scatter {
            offsets: vec![0; n + 1],
            ..Scatter::default()
        }
    }

    /// Whether no agent has a path.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Bytes the lookup takes.
    pub fn bytes(&self) -> usize {
        4 * self.offsets.len() + 8 * self.entries.len()
    }
}

/// Space-time counts of the paths: `count[t·V + v]` agents on `v` at `t` (resting on the
/// goal counted until `T`).
struct Table {
    v: usize,
    horizon: usize,
    count: Vec<u16>,
    /// Moves `(from, to, t)` (from `from` at `t` to `to` at `t + 1`) and how many paths make them.
    moves: AHashMap<(u32, u32, u32), u16>,
}

impl Table {
    #[inline]
    fn at(&self, v: u32, t: usize) -> u16 {
        self.count[t.min(self.horizon) * self.v + v as usize]
    }

    /// Collisions of the move `v → u` from `t` to `t + 1`: paths on `u` at `t + 1`, and paths
    /// moving `u → v` at the same time (a swap).
    #[inline]
    fn cost(&self, v: u32, u: u32, t: usize) -> u64 {
        let swap = if self.moves.is_empty() {
            0
        } else {
            self.moves.get(&(u, v, t as u32)).copied().unwrap_or(0)
        };
        u64::from(self.at(u, t + 1)) + u64::from(swap)
    }

    /// Adds (`add`) or removes a path's occupation, its goal held to the horizon.
    fn enroll(&mut self, path: &[u32], add: bool) {
        let Some(&last) = path.last() else { return };
        for (t, w) in path.windows(2).enumerate() {
            let key = (w[0], w[1], t as u32);
            if add {
                *self.moves.entry(key).or_insert(0) += 1;
            } else if let Some(c) = self.moves.get_mut(&key) {
                *c -= 1;
                if *c == 0 {
                    self.moves.remove(&key);
                }
            }
        }
        let mut bump = |k: usize| {
            let c = &mut self.count[k];
            *c = if add {
                c.saturating_add(1)
            } else {
                c.saturating_sub(1)
            };
        };
        for (t, &v) in path.iter().enumerate() {
            bump(t * self.v + v as usize);
        }
        for t in path.len()..=self.horizon {
            bump(t * self.v + last as usize);
        }
    }

    /// Collisions of `path` (not counted) with the counted paths: its moves against theirs,
    /// and theirs through its goal after it rests there.
    fn collisions(&self, path: &[u32]) -> u64 {
        let Some(&last) = path.last() else { return 0 };
        let moves: u64 = path
            .windows(2)
            .enumerate()
            .map(|(t, w)| self.cost(w[0], w[1], t))
            .sum();
        let rest: u64 = (path.len()..=self.horizon)
            .map(|t| u64::from(self.at(last, t)))
            .sum();
        moves + rest
    }
}

/// Builds the scatter paths of every agent of `inst`.
///
/// # Complexity
/// Per agent and round one best-first search over the vertices `v` with
/// `d(start, v) + d(v, goal) ≤ d(start, goal) + margin` (each closed once): `O(E log E)` at
/// worst, usually far less; rounds × agents searches.
///
/// # Panics
/// If the paths have `2^32` steps or more together.
pub fn build(inst: &Instance, guides: &Guides, options: &ScatterOptions) -> Scatter {
    let n = inst.agents();
    let nv = inst.vertex_count();
    let lb = (0..n)
        .map(|i| guides.distance(i, inst.starts[i]) as usize)
        .max()
        .unwrap_or(0);
    let horizon = lb + options.margin as usize + 1;
    let mut table = Table {
        v: nv,
        horizon,
        count: vec![0; nv * (horizon + 1)],
        moves: AHashMap::new(),
    };
    let mut paths: Vec<Vec<u32>> = vec![Vec::new(); n];
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed ^ 0x5ca7_7e12);
    let mut search = AStar {
        parent: vec![NONE; nv],
        touched: Vec::new(),
        open: BinaryHeap::new(),
    };
    let expired = || options.deadline.is_some_and(|d| Instant::now() >= d);
    let mut collisions = Vec::new();
    let mut order: Vec<usize> = (0..n).collect();
    // The collisions among all enrolled paths, kept up to date.
    let mut total = 0u64;
    let started = Instant::now();
    'rounds: for round in 0..options.rounds.max(1) {
        order.shuffle(&mut rng);
        for (done, &i) in order.iter().enumerate() {
            if expired() {
                break 'rounds;
            }
            // A first round that will not finish before the deadline (extrapolated from the
            // agents done, once there are 32) is not worth its time: no scatter at all.
            if round == 0
                && done >= 32
                && options.deadline.is_some_and(|d| {
                    started + started.elapsed().mul_f64(n as f64 / done as f64) > d
                })
            {
                return Scatter::none(n);
            }
            table.enroll(&paths[i], false);
            total = total.saturating_sub(table.collisions(&paths[i]));
            if let Some(p) = search.plan(inst, guides, &table, i, options.margin) {
                paths[i] = p;
            }
            total += table.collisions(&paths[i]);
            table.enroll(&paths[i], true);
        }
        let stalled = round >= 1 && collisions.last().is_some_and(|&c| total >= c);
        collisions.push(total);
        if total == 0 || stalled {
            break;
        }
    }
    let mut offsets = Vec::with_capacity(n + 1);
    let mut entries = Vec::new();
    let mut length = 0u64;
    offsets.push(0u32);
    for p in &paths {
        let start = entries.len();
        entries.extend(p.windows(2).map(|w| (w[0], w[1])));
        entries[start..].sort_unstable_by_key(|e| e.0);
        length += p.len().saturating_sub(1) as u64;
        offsets.push(u32::try_from(entries.len()).expect("fewer than 2^32 path steps"));
    }
    Scatter {
        offsets,
        entries,
        collisions,
        length,
    }
}

/// A search entry: `(collisions, f, h, vertex, parent)`.
type Entry = (u64, u32, u32, u32, u32);

/// The reusable state of the per-agent search.
struct AStar {
    parent: Vec<u32>,
    touched: Vec<u32>,
    /// Smallest first.
    open: BinaryHeap<Reverse<Entry>>,
}

impl AStar {
    /// Agent `i`'s path of fewest collisions with `table` (then shortest), at most `margin`
    /// steps over its shortest; `None` when the goal is not reached (another component).
    fn plan(
        &mut self,
        inst: &Instance,
        guides: &Guides,
        table: &Table,
        i: usize,
        margin: u32,
    ) -> Option<Vec<u32>> {
        let (s, goal) = (inst.starts[i], inst.goals[i]);
        let dist = guides.distances(i);
        let bound = dist.get(s).checked_add(margin)?;
        self.open.clear();
        self.open.push(Reverse((0, dist.get(s), dist.get(s), s, s)));
        let mut found = false;
        while let Some(Reverse((c, f, h, v, p))) = self.open.pop() {
            if self.parent[v as usize] != NONE {
                continue;
            }
            self.parent[v as usize] = p;
            self.touched.push(v);
            if v == goal {
                found = true;
                break;
            }
            let g = f - h;
            for &u in inst.neighbors(v) {
                let hu = dist.get(u);
                if u == s || self.parent[u as usize] != NONE || hu == u32::MAX {
                    continue;
                }
                let fu = g + 1 + hu;
                if fu > bound {
                    continue;
                }
                let cu = c + table.cost(v, u, g as usize);
                self.open.push(Reverse((cu, fu, hu, u, v)));
            }
        }
        let path = found.then(|| {
            let mut path = vec![goal];
            let mut v = goal;
            while v != s {
                v = self.parent[v as usize];
                path.push(v);
            }
            path.reverse();
            path
        });
        for &v in &self.touched {
            self.parent[v as usize] = NONE;
        }
        self.touched.clear();
        path
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mapf::guide::GuideKind;
    use crate::puzzle::movingai::{Agents, read_map};

    #[test]
    fn two_agents_on_parallel_corridors_take_different_ones() {
        // Two corridors (rows 0 and 2) joined at both ends; both agents go left to right.
        let map = read_map(
            "type octile\nheight 3\nwidth 5\nmap\n.....\n.@@@.\n.....\n",
            "m",
        )
        .unwrap();
        let agents = Agents {
            starts: vec![5, 10],
            goals: vec![9, 14],
        };
        let inst = Instance::new(&map, &agents);
        let guides = Guides::new(&inst, GuideKind::Distance).unwrap();
        let sc = build(&inst, &guides, &ScatterOptions::default());
        assert_eq!(sc.collisions.last(), Some(&0));
        // Each agent's path leaves its start cell, ends at its goal and follows map edges.
        for i in 0..2 {
            let mut v = inst.starts[i];
            let mut steps = 0;
            while let Some(u) = sc.next(i, v) {
                assert!(inst.neighbors(v).contains(&u));
                v = u;
                steps += 1;
            }
            assert_eq!(v, inst.goals[i]);
            assert!(steps <= guides.distance(i, inst.starts[i]) + 10);
        }
    }
}
