//! Space-utilisation optimisation of the guides ("scatter", as LaCAM3 calls it; Okumura,
//! AAMAS 2024): before the search, each agent gets one path from its start to its goal, at
//! most `margin` steps longer than its shortest, chosen to cross as few of the other agents'
//! paths as possible; PIBT then ranks the next cell of that path first (see
//! [`Pibt::with_scatter`](super::pibt::Pibt::with_scatter)). Agents then spread over the
//! map's parallel corridors instead of all crowding the same shortest routes.
//!
//! The paths are built in rounds, agents in a seeded random order, a batch of
//! [`ScatterOptions::batch`] at a time: each agent of the batch is replanned (in parallel)
//! against a space-time count table of everyone's paths but its own, by a best-first search
//! that minimises, lexicographically, the collisions with the counted paths (an agent on the
//! cell at the same time, or resting there on its goal; or one moving the other way along the
//! same edge), then length; then the batch's old paths are removed and its new ones counted,
//! in order. Rounds go on (at least two) while the total collision count falls, until
//! [`ScatterOptions::rounds`] or the deadline. When the first round, extrapolated from its
//! first agents, would not end before the deadline, there is no scatter at all (its time would
//! be spent for a few agents only), unless [`ScatterOptions::whole_first_round`] is off.
//!
//! Memory: the table, `4·V·(T + 1)` bytes (`T` the makespan lower bound plus the margin)
//! while building; the result, 8 bytes per (agent, path step).

use std::time::Instant;

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::guide::Guides;
use super::instance::{Instance, NONE};

/// Agents whose paths are replanned together (in parallel, each against the table of the
/// batch's start) under [`ScatterOptions::default`].
pub const DEFAULT_BATCH: usize = 32;

/// How the scatter paths are built.
#[derive(Debug, Clone, Copy)]
pub struct ScatterOptions {
    /// Steps a path may be longer than the agent's shortest.
    pub margin: u32,
    /// Most rounds over all agents.
    pub rounds: usize,
    /// Stop (keeping the paths of the last finished batch) when this instant passes.
    pub deadline: Option<Instant>,
    /// Seed of the agents' planning order.
    pub seed: u64,
    /// Agents replanned together: each against the table as it was at the batch's start
    /// (without its own old path), in parallel; then the batch's paths are enrolled in order.
    /// The paths depend on the batch size, not on the thread count. `1`: one agent after the
    /// other (each sees every earlier agent's new path).
    pub batch: usize,
    /// Build nothing when the first round would not end before the deadline (extrapolated
    /// from its first agents); `false`: keep the paths of the agents done by then (the others
    /// follow their guides alone).
    pub whole_first_round: bool,
    /// With [`whole_first_round`](Self::whole_first_round): the instant the first round must
    /// be extrapolated to end by (`None`: the deadline). An earlier instant keeps a scatter
    /// that would take a large part of its time for later (the late scatter of
    /// [`solve`](super::solve::solve)).
    pub first_round_by: Option<Instant>,
}

impl Default for ScatterOptions {
    fn default() -> Self {
        ScatterOptions {
            margin: 10,
            rounds: 8,
            deadline: None,
            seed: 0,
            batch: DEFAULT_BATCH,
            whole_first_round: true,
            first_round_by: None,
        }
    }
}

/// Each agent's preferred next vertex at each vertex of its scatter path.
///
/// Stored as one small open-addressing hash table per agent (a power of two of slots, at
/// least twice its path's vertices, linear probing): PIBT looks an agent's vertex up at
/// every step, and one probe mostly touches one cache line, where a binary search over the
/// agent's sorted path touched several (at 10 000 agents it was a quarter of the search's time).
#[derive(Debug, Clone, Default)]
pub struct Scatter {
    /// Agent `i`'s slots are `slots[offsets[i]..offsets[i + 1]]` (a power of two, or none).
    offsets: Vec<u32>,
    /// `(vertex, next vertex)` pairs; [`NONE`] as the vertex of an empty slot.
    slots: Vec<(u32, u32)>,
    /// Collisions counted in each finished round.
    pub collisions: Vec<u64>,
    /// Sum of the paths' lengths.
    pub length: u64,
}

/// The first slot of vertex `v` in a table of `2^bits` slots. `O(1)`.
#[inline]
fn slot_of(v: u32, bits: u32) -> usize {
    if bits == 0 {
        0
    } else {
        (v.wrapping_mul(0x9E37_79B1) >> (32 - bits)) as usize
    }
}

impl Scatter {
    /// The next vertex of agent `i`'s path after `v`, if `v` is on it (and not its goal).
    /// `O(1)` expected (the table is at most half full).
    #[inline]
    pub fn next(&self, i: usize, v: u32) -> Option<u32> {
        let (a, b) = (self.offsets[i] as usize, self.offsets[i + 1] as usize);
        let table = &self.slots[a..b];
        if table.is_empty() {
            return None;
        }
        let mask = table.len() - 1;
        let mut k = slot_of(v, table.len().trailing_zeros());
        loop {
            let (u, next) = table[k];
            if u == v {
                return Some(next);
            }
            if u == NONE {
                return None;
            }
            k = (k + 1) & mask;
        }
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
        self.slots.is_empty()
    }

    /// Bytes the lookup takes.
    pub fn bytes(&self) -> usize {
        4 * self.offsets.len() + 8 * self.slots.len()
    }
}

/// Bits of a table slot's vertex count (the rest: 6 bits per neighbour for the moves).
const COUNT_BITS: u32 = 8;

/// Bits of each of a slot's four move counts.
const MOVE_BITS: u32 = 6;

/// Side of the square tiles the table's slots follow (so that neighbouring vertices at one
/// time mostly share a cache line).
const TILE: usize = 4;

/// Space-time counts of the paths, one `u32` slot per (time, vertex): the low
/// [`COUNT_BITS`] count the paths on the vertex at that time (resting on the goal counted
/// until `T`), the next four fields of [`MOVE_BITS`] the paths moving from it to each of its
/// neighbours to the next time. Counts saturate and then stay (a crowded slot stays
/// crowded). Slots are laid out time-major, the vertices of a time in tile order.
struct Table {
    v: usize,
    horizon: usize,
    slots: Vec<u32>,
    /// Each vertex's position within a time's slots (tile order).
    perm: Vec<u32>,
    /// `back[v·4 + k]`: the index of `v` among the neighbours of its `k`-th neighbour.
    back: Vec<u8>,
}

/// `field` of `slot` (`bits` wide at `shift`) raised or lowered by one; a saturated field
/// stays.
#[inline]
fn bump(slot: &mut u32, shift: u32, bits: u32, add: bool) {
    let max = (1u32 << bits) - 1;
    let x = (*slot >> shift) & max;
    let y = if x == max {
        x
    } else if add {
        x + 1
    } else {
        x.saturating_sub(1)
    };
    *slot = (*slot & !(max << shift)) | (y << shift);
}

impl Table {
    fn new(inst: &Instance, horizon: usize) -> Table {
        let nv = inst.vertex_count();
        let mut back = vec![0u8; 4 * nv];
        for v in 0..nv as u32 {
            for (k, &u) in inst.neighbors(v).iter().enumerate() {
                let j = inst.neighbors(u).iter().position(|&w| w == v);
                back[4 * v as usize + k] = j.expect("symmetric adjacency") as u8;
            }
        }
        let cols = inst.cols().max(1);
        let tile_of = |v: u32| {
            let c = inst.cell(v);
            let (r, c) = (c / cols, c % cols);
            (r / TILE, c / TILE, r % TILE, c % TILE)
        };
        let mut by_tile: Vec<u32> = (0..nv as u32).collect();
        by_tile.sort_by_key(|&v| tile_of(v));
        let mut perm = vec![0u32; nv];
        for (k, &v) in by_tile.iter().enumerate() {
            perm[v as usize] = k as u32;
        }
        Table {
            v: nv,
            horizon,
            slots: vec![0; nv * (horizon + 1)],
            perm,
            back,
        }
    }

    #[inline]
    fn slot(&self, v: u32, t: usize) -> u32 {
        self.slots[t.min(self.horizon) * self.v + self.perm[v as usize] as usize]
    }

    #[inline]
    fn slot_mut(&mut self, v: u32, t: usize) -> &mut u32 {
        let k = t.min(self.horizon) * self.v + self.perm[v as usize] as usize;
        &mut self.slots[k]
    }

    /// Paths on `v` at `t`.
    #[inline]
    fn at(&self, v: u32, t: usize) -> u32 {
        self.slot(v, t) & ((1 << COUNT_BITS) - 1)
    }

    /// Collisions of the move `v → u` (`u` the `k`-th neighbour of `v`) from `t` to `t + 1`:
    /// paths on `u` at `t + 1`, and paths moving `u → v` at the same time (a swap).
    #[inline]
    fn cost(&self, v: u32, k: usize, u: u32, t: usize) -> u64 {
        let j = u32::from(self.back[4 * v as usize + k]);
        let swaps = (self.slot(u, t) >> (COUNT_BITS + MOVE_BITS * j)) & ((1 << MOVE_BITS) - 1);
        u64::from(self.at(u, t + 1)) + u64::from(swaps)
    }

    /// Adds (`add`) or removes a path's occupation, its goal held to the horizon.
    fn enroll(&mut self, inst: &Instance, path: &[u32], add: bool) {
        let Some(&last) = path.last() else { return };
        for (t, w) in path.windows(2).enumerate() {
            if let Some(k) = inst.neighbors(w[0]).iter().position(|&u| u == w[1]) {
                let shift = COUNT_BITS + MOVE_BITS * k as u32;
                bump(self.slot_mut(w[0], t), shift, MOVE_BITS, add);
            }
        }
        for (t, &v) in path.iter().enumerate() {
            bump(self.slot_mut(v, t), 0, COUNT_BITS, add);
        }
        for t in path.len()..=self.horizon {
            bump(self.slot_mut(last, t), 0, COUNT_BITS, add);
        }
    }

    /// Collisions of `path` (not counted) with the counted paths: its moves against theirs,
    /// and theirs through its goal after it rests there.
    fn collisions(&self, inst: &Instance, path: &[u32]) -> u64 {
        let Some(&last) = path.last() else { return 0 };
        let moves: u64 = path
            .windows(2)
            .enumerate()
            .map(
                |(t, w)| match inst.neighbors(w[0]).iter().position(|&u| u == w[1]) {
                    Some(k) => self.cost(w[0], k, w[1], t),
                    None => u64::from(self.at(w[1], t + 1)),
                },
            )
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
/// worst, usually far less; rounds × agents searches, a batch of them at a time in parallel
/// (rayon). Memory `4·V·(T + 1)` bytes for the table (`T` the makespan lower bound plus the
/// margin) while building.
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
    let mut table = Table::new(inst, horizon);
    let mut paths: Vec<Vec<u32>> = vec![Vec::new(); n];
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed ^ 0x5ca7_7e12);
    let expired = || options.deadline.is_some_and(|d| Instant::now() >= d);
    let mut collisions = Vec::new();
    let mut order: Vec<usize> = (0..n).collect();
    // The collisions among all enrolled paths, kept up to date.
    let mut total = 0u64;
    let started = Instant::now();
    let batch = options.batch.max(1);
    'rounds: for round in 0..options.rounds.max(1) {
        order.shuffle(&mut rng);
        for (b, chunk) in order.chunks(batch).enumerate() {
            if expired() {
                break 'rounds;
            }
            // A first round that will not finish before the deadline (or `first_round_by`;
            // extrapolated from the agents done, once there are 32 and an eighth of all: the
            // first batches also pay for touching the table first) is not worth its time: no
            // scatter at all.
            let done = b * batch;
            if round == 0
                && options.whole_first_round
                && done >= 32.max(n / 8)
                && options
                    .first_round_by
                    .or(options.deadline)
                    .is_some_and(|d| {
                        started + started.elapsed().mul_f64(n as f64 / done as f64) > d
                    })
            {
                return Scatter::none(n);
            }
            let planned: Vec<Option<Vec<u32>>> = if chunk.len() == 1 {
                vec![AStar::new(nv).plan(
                    inst,
                    guides,
                    &table,
                    chunk[0],
                    &paths[chunk[0]],
                    options.margin,
                )]
            } else {
                chunk
                    .par_iter()
                    .map_init(
                        || AStar::new(nv),
                        |s, &i| s.plan(inst, guides, &table, i, &paths[i], options.margin),
                    )
                    .collect()
            };
            for (&i, p) in chunk.iter().zip(planned) {
                let Some(p) = p else { continue };
                table.enroll(inst, &paths[i], false);
                total = total.saturating_sub(table.collisions(inst, &paths[i]));
                paths[i] = p;
                total += table.collisions(inst, &paths[i]);
                table.enroll(inst, &paths[i], true);
            }
        }
        let stalled = round >= 1 && collisions.last().is_some_and(|&c| total >= c);
        collisions.push(total);
        if total == 0 || stalled {
            break;
        }
    }
    if collisions.is_empty() && paths.iter().any(|p| !p.is_empty()) {
        // A first round cut by the deadline (`whole_first_round` off): its count so far.
        collisions.push(total);
    }
    Scatter::of_paths(&paths, collisions)
}

impl Scatter {
    /// The lookup of `paths` (each from its start to its goal; empty: none).
    ///
    /// # Panics
    /// If the tables have `2^32` slots or more together.
    fn of_paths(paths: &[Vec<u32>], collisions: Vec<u64>) -> Scatter {
        let mut offsets = Vec::with_capacity(paths.len() + 1);
        let mut slots = Vec::new();
        let mut length = 0u64;
        let mut row: Vec<(u32, u32)> = Vec::new();
        offsets.push(0u32);
        for p in paths {
            // A path may pass a vertex twice: the entry kept is the one a binary search of the
            // path's steps sorted by vertex finds (the lookup of earlier rounds), so that the
            // plans do not change.
            row.clear();
            row.extend(p.windows(2).map(|w| (w[0], w[1])));
            row.sort_unstable_by_key(|e| e.0);
            length += p.len().saturating_sub(1) as u64;
            if !row.is_empty() {
                let size = (2 * row.len()).next_power_of_two();
                let bits = size.trailing_zeros();
                let start = slots.len();
                slots.resize(start + size, (NONE, NONE));
                let table = &mut slots[start..];
                for (k, &(v, _)) in row.iter().enumerate() {
                    if k > 0 && row[k - 1].0 == v {
                        continue;
                    }
                    let found = row.binary_search_by_key(&v, |e| e.0).expect("on the path");
                    let mut at = slot_of(v, bits);
                    while table[at].0 != NONE {
                        at = (at + 1) & (size - 1);
                    }
                    table[at] = (v, row[found].1);
                }
            }
            offsets.push(u32::try_from(slots.len()).expect("fewer than 2^32 path slots"));
        }
        Scatter {
            offsets,
            slots,
            collisions,
            length,
        }
    }
}

/// The reusable state of the per-agent search.
struct AStar {
    parent: Vec<u32>,
    /// Time (steps from the start) at which each closed vertex is reached.
    time: Vec<u32>,
    touched: Vec<u32>,
    /// A monotone bucket queue of `(vertex, parent)`: bucket `c·(margin + 1) + f − f₀` holds
    /// the entries of `c` collisions and `f` (path length bound) `f`, `f₀` the shortest;
    /// last in, first out within a bucket (the deepest first, as the ties of `f` want).
    buckets: Vec<Vec<(u32, u32)>>,
}

impl AStar {
    fn new(vertices: usize) -> AStar {
        AStar {
            parent: vec![NONE; vertices],
            time: vec![0; vertices],
            touched: Vec::new(),
            buckets: Vec::new(),
        }
    }

    /// Agent `i`'s path of fewest collisions with `table` (then shortest), at most `margin`
    /// steps over its shortest; `None` when the goal is not reached (another component).
    /// `own` is the agent's path as counted in `table` (empty if none): it is not a
    /// collision with itself.
    fn plan(
        &mut self,
        inst: &Instance,
        guides: &Guides,
        table: &Table,
        i: usize,
        own: &[u32],
        margin: u32,
    ) -> Option<Vec<u32>> {
        let (s, goal) = (inst.starts[i], inst.goals[i]);
        let dist = guides.distances(i);
        let bound = dist.get(s).checked_add(margin)?;
        // Own occupation of `u` at `t`, and own move `u → v` from `t`.
        let own_at = |u: u32, t: usize| -> u64 {
            own.last()
                .is_some_and(|_| own[t.min(own.len() - 1)] == u)
                .into()
        };
        let own_move = |u: u32, v: u32, t: usize| -> u64 {
            (t + 1 < own.len() && own[t] == u && own[t + 1] == v).into()
        };
        let width = margin as usize + 1;
        let f0 = dist.get(s);
        let push = |buckets: &mut Vec<Vec<(u32, u32)>>, c: u64, f: u32, e: (u32, u32)| {
            let k = c.min(1 << 24) as usize * width + (f - f0) as usize;
            if buckets.len() <= k {
                buckets.resize_with(k + 1, Vec::new);
            }
            buckets[k].push(e);
        };
        push(&mut self.buckets, 0, f0, (s, s));
        let mut found = false;
        let mut cursor = 0;
        while cursor < self.buckets.len() {
            let Some((v, p)) = self.buckets[cursor].pop() else {
                cursor += 1;
                continue;
            };
            if self.parent[v as usize] != NONE {
                continue;
            }
            self.parent[v as usize] = p;
            let g = if v == s { 0 } else { self.time[p as usize] + 1 };
            self.time[v as usize] = g;
            self.touched.push(v);
            if v == goal {
                found = true;
                break;
            }
            let c = (cursor / width) as u64;
            for (k, &u) in inst.neighbors(v).iter().enumerate() {
                let hu = dist.get(u);
                if u == s || self.parent[u as usize] != NONE || hu == u32::MAX {
                    continue;
                }
                let fu = g + 1 + hu;
                if fu > bound {
                    continue;
                }
                let t = g as usize;
                let cost = table
                    .cost(v, k, u, t)
                    .saturating_sub(own_at(u, t + 1) + own_move(u, v, t));
                push(&mut self.buckets, c + cost, fu, (u, v));
            }
        }
        let from = cursor.min(self.buckets.len());
        for b in &mut self.buckets[from..] {
            b.clear();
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
    use proptest::prelude::*;

    proptest! {
        /// The hashed lookup answers as a binary search over each path's steps sorted by
        /// vertex (the lookup it replaced), paths passing vertices twice included.
        #[test]
        fn lookup_matches_a_binary_search_of_the_sorted_steps(
            paths in prop::collection::vec(prop::collection::vec(0u32..40, 0..60), 1..8),
        ) {
            let sc = Scatter::of_paths(&paths, Vec::new());
            for (i, p) in paths.iter().enumerate() {
                let mut row: Vec<(u32, u32)> = p.windows(2).map(|w| (w[0], w[1])).collect();
                row.sort_unstable_by_key(|e| e.0);
                for v in 0..41 {
                    let want = row.binary_search_by_key(&v, |e| e.0).ok().map(|k| row[k].1);
                    prop_assert_eq!(sc.next(i, v), want);
                }
            }
            prop_assert_eq!(sc.is_empty(), paths.iter().all(|p| p.len() < 2));
        }
    }
    use crate::mapf::guide::GuideKind;
    use crate::puzzle::movingai::{Agents, read_map};

    /// Two corridors (rows 0 and 2) joined at both ends; two agents going left to right, one
    /// in each; their distance guides.
    fn two_corridors() -> (Instance, Guides) {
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
        (inst, guides)
    }

    #[test]
    fn two_agents_on_parallel_corridors_take_different_ones() {
        let (inst, guides) = two_corridors();
        let sc = build(&inst, &guides, &ScatterOptions::default());
        assert_eq!(sc.collisions.last(), Some(&0));
        assert_walks(&inst, &guides, &sc);
    }

    /// Each agent's path leaves its start cell, ends at its goal, follows map edges and is at
    /// most the default margin (10) longer than its shortest.
    fn assert_walks(inst: &Instance, guides: &Guides, sc: &Scatter) {
        for i in 0..inst.agents() {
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
    #[test]
    fn batched_paths_do_not_depend_on_the_threads_and_stay_walks() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/data/maps");
        let map = crate::puzzle::movingai::read_map_file(std::path::Path::new(&format!(
            "{dir}/random-32-32-10.map"
        )))
        .unwrap();
        let scen = crate::puzzle::movingai::read_scen_file(std::path::Path::new(&format!(
            "{dir}/scen/random-32-32-10-random-1.scen"
        )))
        .unwrap();
        let agents = scen.agents(&map, 200).unwrap();
        let inst = Instance::new(&map, &agents);
        let guides = Guides::new(&inst, GuideKind::Distance).unwrap();
        let run = |threads: usize, batch: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                build(
                    &inst,
                    &guides,
                    &ScatterOptions {
                        batch,
                        seed: 5,
                        ..ScatterOptions::default()
                    },
                )
            })
        };
        for batch in [1, 7, 32] {
            let (a, b) = (run(1, batch), run(2, batch));
            assert_eq!(a.collisions, b.collisions, "batch {batch}");
            assert_eq!(a.slots, b.slots, "batch {batch}");
            // Later rounds lower the collisions of the first.
            assert!(
                a.collisions.last() <= a.collisions.first(),
                "{:?}",
                a.collisions
            );
            assert_walks(&inst, &guides, &a);
        }
    }

    #[test]
    fn past_the_deadline_nothing_is_built_whole_round_or_not() {
        let (inst, guides) = two_corridors();
        let past = Some(Instant::now());
        for whole_first_round in [true, false] {
            let sc = build(
                &inst,
                &guides,
                &ScatterOptions {
                    deadline: past,
                    whole_first_round,
                    ..ScatterOptions::default()
                },
            );
            // Past the deadline before the first batch: no path at all, and no round counted.
            assert!(sc.is_empty());
            assert!(sc.collisions.is_empty());
        }
    }

    #[test]
    fn a_first_round_that_cannot_end_by_its_instant_builds_nothing() {
        // 64 agents on an open 16×16 map, from the top four rows to the bottom four.
        let text = format!(
            "type octile\nheight 16\nwidth 16\nmap\n{}",
            "................\n".repeat(16)
        );
        let map = read_map(&text, "m").unwrap();
        let agents = Agents {
            starts: (0..64).collect(),
            goals: (192..256).collect(),
        };
        let inst = Instance::new(&map, &agents);
        let guides = Guides::new(&inst, GuideKind::Distance).unwrap();
        let with = |first_round_by| {
            build(
                &inst,
                &guides,
                &ScatterOptions {
                    first_round_by,
                    ..ScatterOptions::default()
                },
            )
        };
        // No deadline: the scatter is built.
        assert!(!with(None).is_empty());
        // The first round must have ended already: given up once 32 agents are done.
        assert!(with(Some(Instant::now())).is_empty());
    }
}
