//! Space-time A\*: one agent's shortest path through cells reserved by the other agents at
//! each time step (the low level of prioritized planning and of the [`lns`](super::lns)
//! refiner).
//!
//! The other agents are seen through [`Occupancy`]: who is on a vertex at a time, and the
//! last time anyone is on a vertex (so the agent may rest on its goal only after that). A move
//! `v → u` from `t` to `t + 1` is legal when nobody is on `u` at `t + 1` (vertex conflict),
//! and not against an agent moving `u → v` at the same time (swap). Moving into the cell its
//! holder leaves in the same step (following) is allowed; with [`Query::rotations`] off, only
//! when it does not close a cycle of followers (a rotation): the chain of moves from `u` on —
//! `u`'s holder at `t` moves on to `w`, `w`'s holder at `t` moves on, … — must end at a cell
//! free at `t`, not at the agent's own cell `v` ([`closes_cycle`]).
//!
//! After [`Occupancy::horizon`] every other agent rests, so states `(v, t ≥ T)` with
//! `T = max(horizon, earliest arrival)` are merged into `(v, T)`: the search is finite. The
//! heuristic is the breadth-first distance to the goal, raised to the earliest time the agent
//! may rest there (consistent), so the first goal state popped is a shortest admissible path, and
//! among those one with the fewest moves (ties go to the fewest moves plus distance left);
//! [`Query::max_cost`] prunes states that cannot arrive
//! in time.

use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::time::Instant;

use ahash::AHashSet;

use super::instance::{DistRow, Instance, NONE};

/// The other agents' positions over time, as the planned agent sees them.
pub trait Occupancy {
    /// The agent (other than the planned one) on `v` at time `t`, or [`NONE`].
    fn occupant(&self, v: u32, t: u32) -> u32;
    /// The last time any other agent is on `v` (`None`: never).
    fn last_visit(&self, v: u32) -> Option<u32>;
    /// From this time on every other agent rests where it is.
    fn horizon(&self) -> u32;
}

/// One agent's planning problem.
#[derive(Debug, Clone, Copy)]
pub struct Query<'a> {
    /// Start vertex (at time 0).
    pub start: u32,
    /// Goal vertex, where the agent rests from its arrival on.
    pub goal: u32,
    /// Breadth-first distance of every vertex to `goal` (the heuristic).
    pub dist: DistRow<'a>,
    /// Longest acceptable arrival time (states with `t + h > max_cost` are pruned).
    pub max_cost: u32,
    /// Whether the agent's moves may close rotations (cycles of three or more agents each
    /// moving into the next one's cell). Following in chains is allowed either way.
    pub rotations: bool,
    /// Give up when this instant passes (checked every 256 expansions).
    pub deadline: Option<Instant>,
    /// Give up after this many expansions.
    pub node_limit: usize,
}

/// Whether the move `v → u` from time `t` to `t + 1` (`u == v`: a wait) is legal among the
/// others of `occ`: no vertex conflict, no swap, and with `rotations` off no rotation closed
/// ([`closes_cycle`]). `O(1)` lookups, plus `O(L·Δ)` for a chain of `L` followers ahead
/// when rotations are off.
#[inline]
pub fn move_ok(
    inst: &Instance,
    occ: &impl Occupancy,
    v: u32,
    t: u32,
    u: u32,
    rotations: bool,
) -> bool {
    if occ.occupant(u, t + 1) != NONE {
        return false;
    }
    if u != v {
        let c = occ.occupant(u, t);
        if c != NONE
            && (occ.occupant(v, t + 1) == c || (!rotations && closes_cycle(inst, occ, v, t, u)))
        {
            return false;
        }
    }
    true
}

/// Whether the planned agent's move `v → u` (from `t` to `t + 1`, `u` held at `t` by another
/// agent that leaves it) closes a cycle of followers among the others of `occ`: walks the
/// chain ahead — `u`'s holder at `t` moves to `w` at `t + 1`, `w`'s holder at `t` moves on, … —
/// until a cell free at `t` (a chain: no cycle) or `v` itself (a cycle; a swap is the cycle of
/// two). A chain agent found nowhere next to its cell at `t + 1` (an inconsistent view) counts
/// as a cycle, so the answer errs on the side of refusing.
///
/// # Complexity
/// `O(L·Δ)` occupancy lookups for a chain of `L` agents (`L` at most the number of vertices).
pub fn closes_cycle(inst: &Instance, occ: &impl Occupancy, v: u32, t: u32, u: u32) -> bool {
    let mut x = u;
    for _ in 0..inst.vertex_count() {
        let c = occ.occupant(x, t);
        if c == NONE {
            return false;
        }
        let Some(&next) = inst
            .neighbors(x)
            .iter()
            .find(|&&w| occ.occupant(w, t + 1) == c)
        else {
            return true;
        };
        if next == v {
            return true;
        }
        x = next;
    }
    // Longer than the map: the others' moves themselves cycle (never in a valid plan).
    true
}

/// The earliest time from which the agent may rest on `goal` (after everyone else's last visit).
pub fn earliest_rest(occ: &impl Occupancy, goal: u32) -> u32 {
    occ.last_visit(goal).map_or(0, |l| l + 1)
}

/// A shortest path (`path[t]` the vertex at time `t`, the last one the goal, reached no earlier
/// than [`earliest_rest`]) for `q` among the others of `occ`, or `None` when none arrives by
/// `q.max_cost` or the deadline or node limit is hit first.
///
/// # Complexity
/// `O(E log E)` for `E` expanded states, at most `V · (T + 1)` with `T` the merged horizon;
/// memory `O(E)`.
pub fn plan(inst: &Instance, occ: &impl Occupancy, q: &Query) -> Option<Vec<u32>> {
    SCRATCH.with(|s| plan_with(&mut s.borrow_mut(), inst, occ, q))
}

/// An open-list entry `(f, moves + h, Reverse(t), node)`: earliest arrival first, then fewest
/// moves, then deepest.
type OpenKey = (u32, u32, Reverse<u32>, u32);

/// Reusable buffers of one thread's searches: a closed set stamped per search (no clearing),
/// the node arena and the heap.
#[derive(Default)]
struct Scratch {
    stamp: u32,
    closed: Vec<u32>,
    /// The closed set when the dense one would pass [`DENSE_CLOSED`] slots.
    sparse: Option<AHashSet<usize>>,
    nodes: Vec<(u32, u32, u32)>,
    open: BinaryHeap<Reverse<OpenKey>>,
}

/// Largest dense closed set (slots of 4 bytes) a thread keeps.
const DENSE_CLOSED: usize = 1 << 23;

impl Scratch {
    #[inline]
    fn is_closed(&self, k: usize) -> bool {
        match &self.sparse {
            Some(set) => set.contains(&k),
            None => self.closed[k] == self.stamp,
        }
    }

    /// Closes `k`; false if it already was.
    #[inline]
    fn close(&mut self, k: usize) -> bool {
        if let Some(set) = &mut self.sparse {
            set.insert(k)
        } else {
            let fresh = self.closed[k] != self.stamp;
            self.closed[k] = self.stamp;
            fresh
        }
    }

    /// Prepares an empty closed set for `slots` keys.
    fn reset(&mut self, slots: usize) {
        if slots > DENSE_CLOSED {
            self.sparse.get_or_insert_with(AHashSet::new).clear();
            return;
        }
        self.sparse = None;
        if self.closed.len() < slots {
            self.closed.resize(slots, 0);
        }
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.closed.fill(0);
            self.stamp = 1;
        }
    }
}

thread_local! {
    static SCRATCH: std::cell::RefCell<Scratch> = std::cell::RefCell::default();
}

fn plan_with(
    s: &mut Scratch,
    inst: &Instance,
    occ: &impl Occupancy,
    q: &Query,
) -> Option<Vec<u32>> {
    let earliest = earliest_rest(occ, q.goal);
    let horizon = occ.horizon().max(earliest);
    let h = |v: u32| q.dist.get(v);
    if h(q.start) == u32::MAX || h(q.start).max(earliest) > q.max_cost {
        return None;
    }
    // The agent cannot finish before `earliest`: f = max(t + h, earliest) stays consistent.
    // Its ties go to the fewest moves (moves so far + h, consistent too: a wait keeps it, a
    // step towards the goal keeps it, any other step raises it by 2), so among the paths that
    // arrive first the one with the fewest moves (and the most waits) is returned — one move
    // less is one sliding move less when the plan is made sequential. Then deepest first,
    // which sends the search straight on instead of through every waiting state below
    // `earliest`.
    let f_of = |t: u32, v: u32| t.saturating_add(h(v)).max(earliest);
    let nv = inst.vertex_count();
    // Times past `max_cost` are never reached, so the merged horizon is at most that.
    let layers = horizon.min(q.max_cost) as usize + 1;
    s.reset(layers * nv);
    let key = |v: u32, t: u32| t.min(horizon) as usize * nv + v as usize;
    s.nodes.clear();
    s.open.clear();
    s.nodes.push((q.start, 0, NONE));
    s.open
        .push(Reverse((f_of(0, q.start), h(q.start), Reverse(0u32), 0u32)));
    let mut expanded = 0usize;
    while let Some(Reverse((_, moves_h, Reverse(t), idx))) = s.open.pop() {
        let (v, _, _) = s.nodes[idx as usize];
        let moves = moves_h.saturating_sub(h(v));
        if !s.close(key(v, t)) {
            continue;
        }
        if v == q.goal && t >= earliest {
            return Some(path_to(&s.nodes, idx));
        }
        expanded += 1;
        if expanded > q.node_limit
            || (expanded % 256 == 0 && q.deadline.is_some_and(|d| Instant::now() >= d))
        {
            return None;
        }
        let nt = t + 1;
        for u in std::iter::once(v).chain(inst.neighbors(v).iter().copied()) {
            let f = f_of(nt, u);
            if f > q.max_cost || s.is_closed(key(u, nt)) {
                continue;
            }
            if !move_ok(inst, occ, v, t, u, q.rotations) {
                continue;
            }
            let i = s.nodes.len() as u32;
            s.nodes.push((u, nt, idx));
            let m = moves + u32::from(u != v);
            s.open
                .push(Reverse((f, m.saturating_add(h(u)), Reverse(nt), i)));
        }
    }
    None
}

fn path_to(nodes: &[(u32, u32, u32)], mut idx: u32) -> Vec<u32> {
    let mut path = Vec::with_capacity(nodes[idx as usize].1 as usize + 1);
    while idx != NONE {
        let (v, _, p) = nodes[idx as usize];
        path.push(v);
        idx = p;
    }
    path.reverse();
    path
}

/// Whether `path` (from its first vertex, resting on its last from its end on) is legal among
/// the others of `occ`: every step a wait or a move to a neighbour, no vertex or swap conflict
/// (no rotation closed when `rotations` is off), and no one on the last vertex after the
/// arrival. `O(len · Δ)`, times the chain lengths when rotations are off.
pub fn path_fits(inst: &Instance, occ: &impl Occupancy, path: &[u32], rotations: bool) -> bool {
    let Some(&last) = path.last() else {
        return false;
    };
    if occ.occupant(path[0], 0) != NONE {
        return false;
    }
    for (t, w) in path.windows(2).enumerate() {
        let (v, u) = (w[0], w[1]);
        if u != v && !inst.neighbors(v).contains(&u) {
            return false;
        }
        if !move_ok(inst, occ, v, t as u32, u, rotations) {
            return false;
        }
    }
    earliest_rest(occ, last) <= (path.len() - 1) as u32
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::puzzle::movingai::{Agents, read_map};

    /// Others given as full paths (each resting on its last vertex).
    struct Paths(Vec<Vec<u32>>);

    impl Occupancy for Paths {
        fn occupant(&self, v: u32, t: u32) -> u32 {
            for (i, p) in self.0.iter().enumerate() {
                if p[(t as usize).min(p.len() - 1)] == v {
                    return i as u32;
                }
            }
            NONE
        }
        fn last_visit(&self, v: u32) -> Option<u32> {
            let h = self.horizon();
            (0..=h).rev().find(|&t| self.occupant(v, t) != NONE)
        }
        fn horizon(&self) -> u32 {
            self.0.iter().map(|p| p.len() as u32).max().unwrap_or(0)
        }
    }

    fn corridor() -> Instance {
        // A 1x5 corridor with a side pocket above cell 2.
        let map = read_map("type octile\nheight 2\nwidth 5\nmap\n@@.@@\n.....\n", "m").unwrap();
        let agents = Agents {
            starts: vec![5],
            goals: vec![9],
        };
        Instance::new(&map, &agents)
    }

    fn query<'a>(inst: &Instance, dist: &'a [u32], rotations: bool) -> Query<'a> {
        Query {
            start: inst.starts[0],
            goal: inst.goals[0],
            dist: DistRow::Wide(dist),
            max_cost: 100,
            rotations,
            deadline: None,
            node_limit: 1 << 20,
        }
    }

    #[test]
    fn alone_the_path_is_shortest() {
        let inst = corridor();
        let dist = inst.distances_from(inst.goals[0]);
        let p = plan(&inst, &Paths(vec![]), &query(&inst, &dist, true)).unwrap();
        assert_eq!(p.len(), 5);
        assert_eq!(*p.last().unwrap(), inst.goals[0]);
    }

    #[test]
    fn an_oncoming_agent_is_avoided_through_the_pocket() {
        let inst = corridor();
        let v = |c: usize| inst.vertex(c).unwrap();
        let dist = inst.distances_from(inst.goals[0]);
        // Leaving at once, the other agent passes cell 7 (below the pocket) at time 2, when we
        // can be on 6 at best, and then pushes us back to our start, where it rests: no plan.
        let early: Vec<u32> = [9, 8, 7, 6, 5].iter().map(|&c| v(c)).collect();
        assert_eq!(
            plan(&inst, &Paths(vec![early]), &query(&inst, &dist, true)),
            None
        );
        // Waiting one step first, it walks from the right end to the left end and we can wait
        // in the pocket while it passes.
        let other: Vec<u32> = [9, 9, 8, 7, 6, 5].iter().map(|&c| v(c)).collect();
        let occ = Paths(vec![other]);
        let p = plan(&inst, &occ, &query(&inst, &dist, true)).unwrap();
        assert!(path_fits(&inst, &occ, &p, true));
        assert!(p.contains(&v(2)), "must dodge into the pocket: {p:?}");
        // Without the pocket's help a head-on swap would be needed.
        let cap = Query {
            max_cost: 4,
            ..query(&inst, &dist, true)
        };
        assert_eq!(plan(&inst, &occ, &cap), None);
    }

    #[test]
    fn no_rest_on_a_goal_someone_crosses_later() {
        let inst = corridor();
        let v = |c: usize| inst.vertex(c).unwrap();
        // The other agent crosses cell 7 at time 2 and parks in the pocket (cell 2).
        let occ = Paths(vec![[9, 8, 7, 2].iter().map(|&c| v(c)).collect()]);
        let goal = v(7);
        let dist = inst.distances_from(goal);
        let q = Query {
            goal,
            ..query(&inst, &dist, true)
        };
        let p = plan(&inst, &occ, &q).unwrap();
        assert_eq!(earliest_rest(&occ, goal), 3);
        assert_eq!(p.len(), 4, "{p:?}");
        assert!(path_fits(&inst, &occ, &p, true));
        // Parked in the pocket for good, it blocks nothing; parked on cell 7 it would.
        let occ = Paths(vec![[9, 8, 7].iter().map(|&c| v(c)).collect()]);
        assert_eq!(
            plan(
                &inst,
                &occ,
                &query(&inst, &inst.distances_from(inst.goals[0]), true)
            ),
            None
        );
    }

    #[test]
    fn following_in_a_chain_is_allowed_without_rotations() {
        let inst = corridor();
        let v = |c: usize| inst.vertex(c).unwrap();
        // The other agent leaves cell 6 for 7 at time 0 -> 1 and 7 for the pocket (cell 2)
        // at 1 -> 2; we are at 5 and follow it twice on the shortest path.
        let occ = Paths(vec![vec![v(6), v(7), v(2)]]);
        let dist = inst.distances_from(inst.goals[0]);
        for rotations in [true, false] {
            let p = plan(&inst, &occ, &query(&inst, &dist, rotations)).unwrap();
            assert_eq!(p, [5, 6, 7, 8, 9].map(v), "rotations {rotations}");
            assert!(path_fits(&inst, &occ, &p, false));
        }
    }

    #[test]
    fn a_move_closing_a_rotation_is_refused_without_rotations() {
        // A 2×3 block: cells 0 1 / 2 3 / 4 5. We move 2 -> 0 while 0 -> 1, 1 -> 3 and 3 -> ?.
        let map = read_map("type octile\nheight 3\nwidth 2\nmap\n..\n..\n..\n", "m").unwrap();
        let agents = Agents {
            starts: vec![2],
            goals: vec![0],
        };
        let inst = Instance::new(&map, &agents);
        let v = |c: usize| inst.vertex(c).unwrap();
        let others = |last: usize| {
            Paths(vec![
                vec![v(0), v(1)],
                vec![v(1), v(3)],
                vec![v(3), v(last)],
            ])
        };
        // 3 -> 2 closes the cycle 2 -> 0 -> 1 -> 3 -> 2.
        let rotation = others(2);
        assert!(move_ok(&inst, &rotation, v(2), 0, v(0), true));
        assert!(!move_ok(&inst, &rotation, v(2), 0, v(0), false));
        assert!(closes_cycle(&inst, &rotation, v(2), 0, v(0)));
        // 3 -> 5 ends the chain at a free cell.
        let chain = others(5);
        assert!(move_ok(&inst, &chain, v(2), 0, v(0), false));
        assert!(!closes_cycle(&inst, &chain, v(2), 0, v(0)));
        // A swap is refused either way.
        let swap = Paths(vec![vec![v(0), v(2)]]);
        assert!(!move_ok(&inst, &swap, v(2), 0, v(0), true));
        assert!(!move_ok(&inst, &swap, v(2), 0, v(0), false));
    }

    #[test]
    fn among_the_earliest_arrivals_the_fewest_moves_win() {
        // Row 0 is a pocket above cell 5; rows 1 and 2 are open. We go from 4 to 7 (3 steps);
        // the other agent holds 5 until time 2 and parks in the pocket at time 3. Arriving at
        // time 5 takes either two waits and 3 moves or a detour of 5 moves through row 2.
        let map = read_map(
            "type octile\nheight 3\nwidth 4\nmap\n@.@@\n....\n....\n",
            "m",
        )
        .unwrap();
        let agents = Agents {
            starts: vec![4],
            goals: vec![7],
        };
        let inst = Instance::new(&map, &agents);
        let v = |c: usize| inst.vertex(c).unwrap();
        let occ = Paths(vec![vec![v(5), v(5), v(5), v(1)]]);
        let dist = inst.distances_from(inst.goals[0]);
        for rotations in [true, false] {
            let p = plan(&inst, &occ, &query(&inst, &dist, rotations)).unwrap();
            assert_eq!(p.len(), 6, "arrival at time 5: {p:?}");
            let moves = p.windows(2).filter(|w| w[0] != w[1]).count();
            assert_eq!(moves, 3, "{p:?}");
            assert!(path_fits(&inst, &occ, &p, rotations));
        }
    }
}
