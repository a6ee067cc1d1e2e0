//! PIBT, priority inheritance with backtracking (Okumura et al., AIJ 2022): one step of all
//! agents at once. Agents in priority order take their best free candidate cell by their
//! guide; an agent that wants a cell held by an undecided agent lends it its priority, and that
//! agent must move out of the way first (recursively), or the first agent tries its next
//! candidate. With the swap operation of LaCAM* (Okumura, IJCAI 2023) an agent that meets
//! another head-on in a corridor backs off and pulls the other along until they can pass.
//!
//! The step honours the rules of [`Rules`]: no vertex or swap conflicts, and no rotations when
//! they are forbidden. Cells already fixed by the caller (LaCAM's constraints) are respected.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::guide::Guides;
use super::instance::{Instance, NONE};
use super::plan::Rules;
use super::scatter::Scatter;

/// How many agents ahead (in priority order) a step prefetches the guide rows of: enough to
/// cover a memory latency (an agent's choice takes a few tens of nanoseconds when its row is
/// in the cache), few enough that the lines are still there when the agent's turn comes.
const PREFETCH_AHEAD: usize = 8;

/// Reusable PIBT state for one instance: occupancy tables (`O(V)`) and a random stream for
/// tie-breaking.
#[derive(Debug, Clone)]
pub struct Pibt<'a> {
    inst: &'a Instance,
    guides: &'a Guides,
    scatter: Option<&'a Scatter>,
    rules: Rules,
    swap: bool,
    occupied_now: Vec<u32>,
    occupied_next: Vec<u32>,
    rng: ChaCha8Rng,
}

impl<'a> Pibt<'a> {
    /// PIBT on `inst` with `guides`, under `rules`, with or without the swap operation, ties
    /// broken by a stream seeded with `seed`.
    pub fn new(
        inst: &'a Instance,
        guides: &'a Guides,
        rules: Rules,
        swap: bool,
        seed: u64,
    ) -> Self {
        let v = inst.vertex_count();
        Pibt {
            inst,
            guides,
            scatter: None,
            rules,
            swap,
            occupied_now: vec![NONE; v],
            occupied_next: vec![NONE; v],
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    /// The same PIBT ranking first, for each agent, the next cell of its scatter path
    /// ([`scatter`](super::scatter)) when it stands on that path (as LaCAM3 does); `None`:
    /// the guide alone.
    #[must_use]
    pub fn with_scatter(mut self, scatter: Option<&'a Scatter>) -> Self {
        self.scatter = scatter;
        self
    }

    /// One step from configuration `from`: fills every `NONE` entry of `to` (entries already
    /// set are constraints), agents taken in `order`. Returns `false` when the constraints
    /// conflict with each other or leave some agent no cell; `to` is then unspecified.
    ///
    /// # Complexity
    /// `O(N·Δ)` cell choices plus the corridor walks of the swap test, `O(V)` at worst each.
    pub fn step(&mut self, from: &[u32], to: &mut [u32], order: &[u32]) -> bool {
        let n = from.len();
        for (i, &v) in from.iter().enumerate() {
            self.occupied_now[v as usize] = i as u32;
        }
        let mut ok = true;
        for i in 0..n {
            let u = to[i];
            if u == NONE {
                continue;
            }
            if self.occupied_next[u as usize] != NONE {
                ok = false;
                break;
            }
            let j = self.occupied_now[u as usize];
            if j != NONE && j as usize != i && to[j as usize] == from[i] {
                ok = false;
                break;
            }
            if !self.rules.rotations && u != from[i] && self.closes_cycle(i as u32, u, from, to) {
                ok = false;
                break;
            }
            self.occupied_next[u as usize] = i as u32;
        }
        if ok {
            for (p, &i) in order.iter().enumerate() {
                if let Some(&ahead) = order.get(p + PREFETCH_AHEAD) {
                    self.prefetch(ahead as usize, from, to);
                }
                if to[i as usize] == NONE && !self.plan_agent(i, from, to) {
                    ok = false;
                    break;
                }
            }
        }
        for i in 0..n {
            self.occupied_now[from[i] as usize] = NONE;
            if to[i] != NONE {
                self.occupied_next[to[i] as usize] = NONE;
            }
        }
        debug_assert!(self.occupied_next.iter().all(|&a| a == NONE));
        ok
    }

    /// Prefetches what [`candidates`](Self::candidates) will read for agent `i`: its guide at
    /// its cell and at the cell's neighbours (nothing for an agent already decided, nor for one
    /// resting on its goal, which [`stays_on_goal`](Self::stays_on_goal) decides unread); and
    /// the rows, at their cells, of the undecided agents on those neighbours, which `i` may
    /// push (most agents PIBT plans at 10 000 agents are planned by a push, not in order).
    #[inline]
    fn prefetch(&self, i: usize, from: &[u32], to: &[u32]) {
        let v = from[i];
        if to[i] != NONE || v == self.inst.goals[i] {
            return;
        }
        self.guides.prefetch(i, v);
        for &u in self.inst.neighbors(v) {
            self.guides.prefetch(i, u);
            let j = self.occupied_now[u as usize];
            if j != NONE && to[j as usize] == NONE {
                self.guides.prefetch(j as usize, u);
            }
        }
    }

    /// Whether agent `mover` moving into `u` closes a cycle of agents each moving into the next
    /// one's cell (a rotation; a swap is the cycle of two). Follows the decided movers from
    /// `u`'s occupant. `O(chain length)`.
    fn closes_cycle(&self, mover: u32, u: u32, from: &[u32], to: &[u32]) -> bool {
        let mut w = self.occupied_now[u as usize];
        for _ in 0..from.len() {
            if w == NONE {
                return false;
            }
            let next = to[w as usize];
            if next == NONE || next == from[w as usize] {
                return false;
            }
            w = self.occupied_now[next as usize];
            if w == mover {
                return true;
            }
        }
        false
    }

    /// Agent `i`'s candidates (its neighbours and its own cell), best first. The guide's
    /// differences from the current cell are rounded to levels one step wide,
    /// `floor(Δ / s + ρ)` with `s` the steepest drop among the candidates (the smallest rise
    /// where there is none) and one `ρ ~ U(0, 1)` per call; levels, then the guide's secondary
    /// key, then a random number order the candidates. Two candidates whose guide values differ
    /// by a fraction `f < 1` of a step share a level with probability `1 − f`. With a scatter,
    /// the next cell of the agent's scatter path (if it stands on it) comes first. For the
    /// distance guide (`Δ ∈ {−1, 0, 1}`, `s = 1`) this is exactly LaCAM's ranking: distance
    /// first, ties at random.
    fn candidates(&mut self, i: usize, v: u32) -> ([u32; 5], usize) {
        if self.guides.kind() == super::guide::GuideKind::Distance
            && let Some(ranked) = self.distance_candidates(i, v)
        {
            return ranked;
        }
        let inst = self.inst;
        let nb = inst.neighbors(v);
        let k = nb.len() + 1;
        let mut keyed = [(0.0f64, 0u32, 0u32, NONE); 5];
        for (slot, &u) in keyed.iter_mut().zip(nb.iter().chain(std::iter::once(&v))) {
            let (delta, secondary) = self.guides.key(i, v, u);
            *slot = (delta, secondary, self.rng.next_u32(), u);
        }
        let cands = &mut keyed[..k];
        let drop = cands.iter().map(|c| -c.0).fold(0.0f64, f64::max);
        let step = if drop > 0.0 {
            drop
        } else {
            cands
                .iter()
                .map(|c| c.0)
                .filter(|&d| d > 0.0)
                .fold(f64::INFINITY, f64::min)
        };
        if step.is_finite() {
            let rho = f64::from(self.rng.next_u32()) / 4_294_967_296.0;
            for c in cands.iter_mut() {
                c.0 = (c.0 / step + rho).floor();
            }
        }
        if let Some(p) = self.scatter.and_then(|sc| sc.next(i, v))
            && let Some(c) = cands.iter_mut().find(|c| c.3 == p)
        {
            c.0 = f64::NEG_INFINITY;
        }
        cands.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
        let mut out = [NONE; 5];
        for (o, c) in out.iter_mut().zip(cands.iter()) {
            *o = c.3;
        }
        (out, k)
    }

    /// [`candidates`](Self::candidates) for the distance guide in integers, when every
    /// candidate's distance differs from the current cell's by at most one (always on a grid):
    /// the step is then 1 and a candidate's level is its difference, so the rounding offset
    /// (still drawn, to keep the random stream) changes nothing, and one packed key per
    /// candidate (level, then the random draw) sorts them as the general path does. `None`
    /// where a difference exceeds one (the general path decides).
    fn distance_candidates(&mut self, i: usize, v: u32) -> Option<([u32; 5], usize)> {
        let nb = self.inst.neighbors(v);
        let k = nb.len() + 1;
        let here = i64::from(self.guides.distance(i, v));
        let mut keyed = [(0u64, NONE); 5];
        for (slot, &u) in keyed.iter_mut().zip(nb.iter().chain(std::iter::once(&v))) {
            let delta = i64::from(self.guides.distance(i, u)) - here;
            if delta.abs() > 1 {
                return None;
            }
            // Levels −1, 0, 1 as 1, 2, 3 above the draw; 0 is the scatter's cell.
            *slot = (((delta + 2) as u64) << 32, u);
        }
        let mut moves = false;
        for slot in &mut keyed[..k] {
            moves |= slot.0 >> 32 != 2;
            slot.0 |= u64::from(self.rng.next_u32());
        }
        if moves {
            self.rng.next_u32();
        }
        let cands = &mut keyed[..k];
        if let Some(p) = self.scatter.and_then(|sc| sc.next(i, v))
            && let Some(c) = cands.iter_mut().find(|c| c.1 == p)
        {
            c.0 &= u64::from(u32::MAX);
        }
        cands.sort_unstable_by_key(|c| c.0);
        let mut out = [NONE; 5];
        for (o, c) in out.iter_mut().zip(cands.iter()) {
            *o = c.1;
        }
        Some((out, k))
    }

    /// The shortcut of an agent on its goal whose cell nobody has claimed, with the distance
    /// guide and no scatter step from there: its best candidate is to stay (every neighbour
    /// is one step farther), which is then free, so it stays, as [`plan_agent`](Self::plan_agent)
    /// would decide, without reading its guide. The random draws [`candidates`](Self::candidates)
    /// would make are made all the same, so the stream and the results do not change.
    #[inline]
    fn stays_on_goal(&mut self, i: usize, v: u32) -> bool {
        if v != self.inst.goals[i]
            || self.occupied_next[v as usize] != NONE
            || self.guides.kind() != super::guide::GuideKind::Distance
            || self.scatter.is_some_and(|sc| sc.next(i, v).is_some())
        {
            return false;
        }
        let degree = self.inst.degree(v);
        // One draw per candidate, and one for the rounding offset when there is a neighbour.
        for _ in 0..degree + 1 + usize::from(degree > 0) {
            self.rng.next_u32();
        }
        self.occupied_next[v as usize] = i as u32;
        true
    }

    /// PIBT for agent `i` (undecided): reserves its next cell, recursing into the agents it
    /// pushes. `false` if it had to stay although its cell was needed.
    fn plan_agent(&mut self, i: u32, from: &[u32], to: &mut [u32]) -> bool {
        let iu = i as usize;
        let v = from[iu];
        if self.stays_on_goal(iu, v) {
            to[iu] = v;
            return true;
        }
        let (mut cands, k) = self.candidates(iu, v);
        let partner = if self.swap {
            self.swap_partner(iu, from, to, cands[0])
        } else {
            NONE
        };
        if partner != NONE {
            cands[..k].reverse();
        }
        // The undecided agents on the candidate cells may be pushed next: their rows too.
        for &u in &cands[..k] {
            let j = self.occupied_now[u as usize];
            if j != NONE && j != i && to[j as usize] == NONE {
                self.guides.prefetch(j as usize, u);
            }
        }
        for (idx, &u) in cands[..k].iter().enumerate() {
            if self.occupied_next[u as usize] != NONE {
                continue;
            }
            let j = self.occupied_now[u as usize];
            if j != NONE && j != i && to[j as usize] == v {
                continue;
            }
            if !self.rules.rotations && u != v && self.closes_cycle(i, u, from, to) {
                continue;
            }
            self.occupied_next[u as usize] = i;
            to[iu] = u;
            if j != NONE && j != i && to[j as usize] == NONE && !self.plan_agent(j, from, to) {
                continue;
            }
            if idx == 0
                && partner != NONE
                && to[partner as usize] == NONE
                && self.occupied_next[v as usize] == NONE
                && (self.rules.rotations || !self.closes_cycle(partner, v, from, to))
            {
                to[partner as usize] = v;
                self.occupied_next[v as usize] = partner;
            }
            return true;
        }
        self.occupied_next[v as usize] = i;
        to[iu] = v;
        false
    }

    /// The agent `i` should swap with, if any: the undecided agent on `i`'s best cell when the
    /// two meet head-on in a corridor, or a neighbour that `i` must let pass ("clear"). `NONE`
    /// otherwise.
    fn swap_partner(&self, i: usize, from: &[u32], to: &[u32], best: u32) -> u32 {
        let v = from[i];
        if best == v {
            return NONE;
        }
        let j = self.occupied_now[best as usize];
        if j != NONE
            && to[j as usize] == NONE
            && self.swap_required(i, j as usize, v, best)
            && self.swap_possible(best, v)
        {
            return j;
        }
        for &u in self.inst.neighbors(v) {
            let k = self.occupied_now[u as usize];
            if k == NONE || from[k as usize] == best {
                continue;
            }
            if self.swap_required(k as usize, i, v, best) && self.swap_possible(best, v) {
                return k;
            }
        }
        NONE
    }

    /// Open cells around `at`, not counting `came_from` nor dead ends held by agents parked on
    /// their goals; and the last such cell.
    fn passages(&self, at: u32, came_from: u32) -> (usize, u32) {
        let mut n = 0;
        let mut last = NONE;
        for &u in self.inst.neighbors(at) {
            let occ = self.occupied_now[u as usize];
            let parked =
                self.inst.degree(u) == 1 && occ != NONE && self.inst.goals[occ as usize] == u;
            if u != came_from && !parked {
                n += 1;
                last = u;
            }
        }
        (n, last)
    }

    /// Whether `pusher` (on `v_pusher`, wanting `v_puller`) and `puller` (on `v_puller`,
    /// wanting `v_pusher`) meet in a corridor too narrow to pass: walking ahead while the
    /// pusher keeps improving finds no branch. `O(corridor length)`.
    ///
    /// The walk stops where the pusher no longer improves, or at a branch (then no swap unless
    /// the pusher stopped improving there with the puller wanting back and the pusher on its
    /// goal). The passages, which read only the shared occupancy, are counted before the
    /// guides are read, and at a branch the guide of the pusher (another agent's row, most
    /// likely a cache miss) is read last: the answer is the same as reading it first.
    fn swap_required(&self, pusher: usize, puller: usize, v_pusher: u32, v_puller: u32) -> bool {
        let g = self.guides;
        let goal = self.inst.goals[pusher];
        let (mut a, mut b) = (v_pusher, v_puller);
        for _ in 0..self.inst.vertex_count() {
            let (n, next) = self.passages(b, a);
            if n >= 2 {
                return a == goal && g.prefers(puller, a, b) && !g.prefers(pusher, b, a);
            }
            if !g.prefers(pusher, b, a) {
                break;
            }
            if n == 0 {
                break;
            }
            a = b;
            b = next;
        }
        g.prefers(puller, a, b) && (a == goal || g.prefers(pusher, b, a))
    }

    /// Whether backing off from `v_puller` away from `v_pusher` reaches a branch where the two
    /// can pass. `O(corridor length)`.
    fn swap_possible(&self, v_pusher: u32, v_puller: u32) -> bool {
        let (mut a, mut b) = (v_pusher, v_puller);
        for _ in 0..self.inst.vertex_count() {
            if b == v_pusher {
                return false;
            }
            let (n, next) = self.passages(b, a);
            if n >= 2 {
                return true;
            }
            if n == 0 {
                return false;
            }
            a = b;
            b = next;
        }
        false
    }
}
