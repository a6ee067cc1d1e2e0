//! Exhaustive bidirectional breadth-first search for boards whose state space is small: layers
//! grow alternately from the start and from the goal (the smaller frontier first) until they
//! meet; the best meeting over a finished layer is a shortest solution.
//!
//! Why the best meeting of the first layer that meets is optimal: with the start side settled
//! to depth `a` and the goal side to depth `b`, every state in both was detected when it
//! entered the second; a path of length `L ≤ a + b` has its `a`-th state in both, so a
//! meeting no longer than `L` was seen; and every meeting is the length of a real path.

use ahash::AHashMap;

use super::geometry::Geometry;
use super::position::Position;

/// Result of [`bidirectional_bfs`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum BfsOutcome {
    /// A shortest path of slides `(from, to)`.
    Found(Vec<(u8, u8)>),
    /// Both searches ran out of states without meeting: unreachable.
    Unreachable,
    /// The state limit was reached first.
    TooLarge,
}

/// Packs positions into 128 bits, `bits` per open cell.
#[derive(Debug, Clone, Copy)]
struct Packing {
    bits: u32,
    cells: usize,
}

impl Packing {
    fn new(cells: usize, tiles: usize) -> Option<Packing> {
        let bits = usize::BITS - tiles.leading_zeros();
        (bits as usize * cells <= 128).then_some(Packing { bits, cells })
    }

    fn pack(&self, cells: &[u8]) -> u128 {
        cells.iter().enumerate().fold(0u128, |acc, (i, &c)| {
            acc | u128::from(c) << (i as u32 * self.bits)
        })
    }

    fn get(&self, s: u128, i: usize) -> u8 {
        (s >> (i as u32 * self.bits) & ((1u128 << self.bits) - 1)) as u8
    }

    /// The state after the tile on `from` slides into the blank `to`.
    fn slide(&self, s: u128, from: usize, to: usize) -> u128 {
        let code = s >> (from as u32 * self.bits) & ((1u128 << self.bits) - 1);
        s - (code << (from as u32 * self.bits)) + (code << (to as u32 * self.bits))
    }
}

const ROOT: u16 = u16::MAX;

struct Side {
    seen: AHashMap<u128, (u16, u16)>,
    frontier: Vec<u128>,
    depth: u16,
}

impl Side {
    fn new(root: u128) -> Side {
        let mut seen = AHashMap::new();
        seen.insert(root, (ROOT, 0));
        Side {
            seen,
            frontier: vec![root],
            depth: 0,
        }
    }

    /// Slides `(from, to)` from `state` back to the side's root.
    fn trace(&self, packing: &Packing, mut state: u128) -> Vec<(u8, u8)> {
        let mut out = Vec::new();
        while let Some(&(slide, _)) = self.seen.get(&state) {
            if slide == ROOT {
                break;
            }
            let (from, to) = ((slide >> 8) as u8, slide as u8);
            out.push((from, to));
            state = packing.slide(state, to as usize, from as usize);
        }
        out.reverse();
        out
    }
}

/// Expands one full layer of `side`; returns the best meeting with `other` (its length and
/// state).
fn expand(
    side: &mut Side,
    other: &Side,
    geometry: &Geometry,
    packing: &Packing,
) -> Option<(u32, u128)> {
    let mut best: Option<(u32, u128)> = None;
    let mut next = Vec::new();
    let depth = side.depth + 1;
    for &s in &side.frontier {
        for to in 0..packing.cells {
            if packing.get(s, to) != 0 {
                continue;
            }
            for &(from, _) in geometry.neighbors(to) {
                if packing.get(s, from as usize) == 0 {
                    continue;
                }
                let t = packing.slide(s, from as usize, to);
                if side.seen.contains_key(&t) {
                    continue;
                }
                side.seen
                    .insert(t, (u16::from(from) << 8 | to as u16, depth));
                next.push(t);
                if let Some(&(_, d)) = other.seen.get(&t) {
                    let len = u32::from(depth) + u32::from(d);
                    if best.is_none_or(|(b, _)| len < b) {
                        best = Some((len, t));
                    }
                }
            }
        }
    }
    side.frontier = next;
    side.depth = depth;
    best
}

/// A shortest solution by bidirectional breadth-first search over at most `limit` states (both
/// sides together).
///
/// # Complexity
/// `O(S · blanks)` time and `O(S)` memory for the `S ≤ limit` states visited.
pub fn bidirectional_bfs(
    geometry: &Geometry,
    start: &Position,
    goal: &Position,
    limit: usize,
) -> BfsOutcome {
    let Some(packing) = Packing::new(geometry.len(), start.pos.len()) else {
        return BfsOutcome::TooLarge;
    };
    let (s0, g0) = (packing.pack(&start.cells), packing.pack(&goal.cells));
    if s0 == g0 {
        return BfsOutcome::Found(Vec::new());
    }
    let mut fwd = Side::new(s0);
    let mut bwd = Side::new(g0);
    loop {
        if fwd.frontier.is_empty() || bwd.frontier.is_empty() {
            return BfsOutcome::Unreachable;
        }
        if fwd.seen.len() + bwd.seen.len() > limit {
            return BfsOutcome::TooLarge;
        }
        let forward = fwd.frontier.len() <= bwd.frontier.len();
        let met = if forward {
            expand(&mut fwd, &bwd, geometry, &packing)
        } else {
            expand(&mut bwd, &fwd, geometry, &packing)
        };
        if let Some((_, m)) = met {
            let mut path = fwd.trace(&packing, m);
            let back = bwd.trace(&packing, m);
            path.extend(back.iter().rev().map(|&(from, to)| (to, from)));
            return BfsOutcome::Found(path);
        }
    }
}
