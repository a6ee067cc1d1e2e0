//! Windowed re-planning: a segment of a solution is replaced by a shortest sequence between
//! its end states, found by A* confined to the region the segment works in.
//!
//! The segment `moves[i..j]` changes only the cells its moves touch: its tiles leave and enter
//! those cells and nothing else moves. So the boards before and after it agree outside that
//! set, and any sequence inside the region (the touched cells, widened by a margin of open
//! neighbours when that stays small) that turns the region's contents at `i` into those at
//! `j` can replace it. A* on the region with the sum of the tiles' Manhattan distances (a
//! consistent bound on any board, walls included) finds the shortest such sequence, or proves
//! within its node budget that none is shorter than the segment.

use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::time::Instant;

use ahash::AHashMap;

use super::ImproveOptions;
use crate::puzzle::{Board, Cell, Dir, Move, TileId};

/// Row and column change of a slide in `dir`.
fn delta(dir: Dir) -> (i32, i32) {
    match dir {
        Dir::Up => (-1, 0),
        Dir::Down => (1, 0),
        Dir::Left => (0, -1),
        Dir::Right => (0, 1),
    }
}

/// The local bound of a segment: for every tile it moves, the Manhattan distance between where
/// the segment takes it from and to (the sum of its slides). `O(len)` with a small map.
pub fn local_bound(segment: &[Move]) -> usize {
    let mut net: AHashMap<TileId, (i32, i32)> = AHashMap::with_capacity(segment.len());
    for m in segment {
        let (dr, dc) = delta(m.dir);
        let e = net.entry(m.tile).or_default();
        e.0 += dr;
        e.1 += dc;
    }
    net.values()
        .map(|&(r, c)| (r.unsigned_abs() + c.unsigned_abs()) as usize)
        .sum()
}

/// A window to try: moves `start..end` and how far they are above their local bound.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Candidate {
    start: usize,
    end: usize,
    excess: usize,
}

/// Windows of `length` moves at a stride of half that: the `max` most wasteful, no two
/// overlapping, in order of their start; windows already at their local bound are left out.
fn candidates(moves: &[Move], length: usize, max: usize) -> Vec<Candidate> {
    let stride = (length / 2).max(1);
    let mut all: Vec<Candidate> = (0..moves.len())
        .step_by(stride)
        .map(|start| {
            let end = (start + length).min(moves.len());
            let excess = (end - start) - local_bound(&moves[start..end]);
            Candidate { start, end, excess }
        })
        .filter(|c| c.excess >= 2)
        .collect();
    all.sort_by_key(|c| (Reverse(c.excess), c.start));
    let mut picked = Vec::new();
    // Windows overlap only their neighbours at the stride: mark window slots taken.
    let mut slot_taken = vec![false; moves.len() / stride + 2];
    for c in all {
        if picked.len() >= max {
            break;
        }
        let k = c.start / stride;
        let span = length.div_ceil(stride);
        let lo = k.saturating_sub(span - 1);
        let hi = (k + span).min(slot_taken.len());
        if slot_taken[lo..hi].iter().all(|&t| !t) {
            slot_taken[k] = true;
            picked.push(c);
        }
    }
    picked.sort_by_key(|c| c.start);
    picked
}

/// One round of re-planning the (at most `max_windows`) most wasteful windows of `length`
/// moves: returns the new moves, the windows searched and the windows replaced. The moves
/// must be legal from `start`.
///
/// # Complexity
/// `O(moves)` to rank the windows and replay, plus per window an A* of at most
/// `options.window_nodes` stored positions.
///
/// # Panics
/// When `moves` are not legal from `start` (the caller replays them first).
pub fn replan(
    start: &Board,
    moves: &[Move],
    length: usize,
    max_windows: usize,
    options: &ImproveOptions,
) -> (Vec<Move>, usize, usize) {
    let picked = candidates(moves, length, max_windows);
    let mut board = start.clone();
    let mut out: Vec<Move> = Vec::with_capacity(moves.len());
    let mut done = 0usize; // moves[..done] are applied to `board` and decided
    let (mut tried, mut improved) = (0, 0);
    for c in picked {
        if options.deadline.is_some_and(|d| Instant::now() >= d) {
            break;
        }
        for &m in &moves[done..c.start] {
            board.apply(m).expect("legal moves");
            out.push(m);
        }
        done = c.start;
        let segment = &moves[c.start..c.end];
        // The cells the segment touches, then its end state there.
        let mut touched = Vec::with_capacity(2 * segment.len());
        for &m in segment {
            touched.push(board.position(m.tile).expect("tile on board"));
            board.apply(m).expect("legal moves");
            touched.push(board.position(m.tile).expect("tile on board"));
        }
        touched.sort_unstable();
        touched.dedup();
        let region = widen(&board, &touched, options.max_region);
        let target: Vec<Cell> = region.iter().map(|&c| board.cell(c)).collect();
        for &m in segment.iter().rev() {
            board.apply(m.inverse()).expect("undo");
        }
        if region.len() > options.max_region {
            continue;
        }
        tried += 1;
        let found = shortest_in(&board, &region, &target, segment.len() - 1, options);
        if let Some(better) = found {
            for &m in &better {
                board.apply(m).expect("searched moves are legal");
            }
            out.extend_from_slice(&better);
            improved += 1;
        } else {
            for &m in segment {
                board.apply(m).expect("legal moves");
            }
            out.extend_from_slice(segment);
        }
        done = c.end;
    }
    out.extend_from_slice(&moves[done..]);
    (out, tried, improved)
}

/// `cells` (sorted) widened by their open neighbours when that keeps at most `max` cells.
fn widen(board: &Board, cells: &[usize], max: usize) -> Vec<usize> {
    let mut wide = cells.to_vec();
    for &c in cells {
        for d in Dir::ALL {
            if let Some(n) = board.neighbor(c, d)
                && board.cell(n) != Cell::Wall
            {
                wide.push(n);
            }
        }
    }
    wide.sort_unstable();
    wide.dedup();
    if wide.len() <= max {
        wide
    } else {
        cells.to_vec()
    }
}

/// A shortest sequence of at most `max_len` moves confined to `region` that turns what
/// `board` holds there into `target` (`target[k]` for `region[k]`), by A* with the Manhattan
/// bound; `None` when there is none that short or the node budget ran out first.
///
/// # Complexity
/// At most `options.window_nodes` stored positions of `region.len()` bytes each.
#[expect(
    clippy::too_many_lines,
    reason = "one A* over the window: setup, the search loop and the path read back share their state"
)]
pub fn shortest_in(
    board: &Board,
    region: &[usize],
    target: &[Cell],
    max_len: usize,
    options: &ImproveOptions,
) -> Option<Vec<Move>> {
    let cols = board.cols();
    let slot_of: AHashMap<usize, usize> = region.iter().enumerate().map(|(k, &c)| (c, k)).collect();
    // Neighbouring slots of every slot.
    let adjacent: Vec<Vec<u8>> = region
        .iter()
        .map(|&c| {
            Dir::ALL
                .iter()
                .filter_map(|&d| board.neighbor(c, d).and_then(|n| slot_of.get(&n)))
                .map(|&k| k as u8)
                .collect()
        })
        .collect();
    // Local codes: 0 blank, 1 + index into `tiles`.
    let mut tiles: Vec<TileId> = Vec::new();
    let mut state: Vec<u8> = Vec::with_capacity(region.len());
    for &c in region {
        match board.cell(c) {
            Cell::Tile(t) => {
                tiles.push(t);
                state.push(tiles.len() as u8);
            }
            _ => state.push(0),
        }
    }
    if tiles.len() >= 255 {
        return None;
    }
    let mut goal_slot = vec![0usize; tiles.len()];
    let mut goal_state = vec![0u8; region.len()];
    for (k, &cell) in target.iter().enumerate() {
        if let Cell::Tile(t) = cell {
            let local = tiles.iter().position(|&x| x == t)?;
            goal_slot[local] = k;
            goal_state[k] = local as u8 + 1;
        }
    }
    let rc = |slot: usize| {
        let c = region[slot];
        ((c / cols) as i32, (c % cols) as i32)
    };
    let dist = |a: usize, b: usize| {
        let ((ra, ca), (rb, cb)) = (rc(a), rc(b));
        (ra.abs_diff(rb) + ca.abs_diff(cb)) as usize
    };
    let h0: usize = state
        .iter()
        .enumerate()
        .filter(|&(_, &v)| v > 0)
        .map(|(k, &v)| dist(k, goal_slot[v as usize - 1]))
        .sum();
    if h0 > max_len {
        return None;
    }
    let n = region.len();
    let mut arena: Vec<u8> = state.clone();
    let mut g: Vec<u16> = vec![0];
    let mut h: Vec<u16> = vec![h0 as u16];
    let mut parent: Vec<(u32, u8, u8)> = vec![(u32::MAX, 0, 0)];
    let mut index: AHashMap<Box<[u8]>, u32> = AHashMap::new();
    index.insert(state.clone().into_boxed_slice(), 0);
    let mut open = BinaryHeap::new();
    open.push(Reverse((h0 as u16, Reverse(0u16), 0u32)));
    let mut cur = vec![0u8; n];
    while let Some(Reverse((f, Reverse(gi), i))) = open.pop() {
        let iu = i as usize;
        if g[iu] != gi {
            continue;
        }
        if usize::from(f) > max_len {
            return None;
        }
        cur.copy_from_slice(&arena[iu * n..(iu + 1) * n]);
        if h[iu] == 0 && cur == goal_state {
            return Some(path(board, region, &parent, i));
        }
        for blank in 0..n {
            if cur[blank] != 0 {
                continue;
            }
            for &from in &adjacent[blank] {
                let from = from as usize;
                let v = cur[from];
                if v == 0 {
                    continue;
                }
                let goal = goal_slot[v as usize - 1];
                let hc = (usize::from(h[iu]) + dist(blank, goal)) - dist(from, goal);
                let gc = gi + 1;
                if usize::from(gc) + hc > max_len {
                    continue;
                }
                cur.swap(blank, from);
                match index.get(cur.as_slice()) {
                    Some(&j) if g[j as usize] <= gc => {}
                    Some(&j) => {
                        g[j as usize] = gc;
                        parent[j as usize] = (i, from as u8, blank as u8);
                        open.push(Reverse((gc + hc as u16, Reverse(gc), j)));
                    }
                    None => {
                        if g.len() >= options.window_nodes {
                            return None;
                        }
                        let j = g.len() as u32;
                        arena.extend_from_slice(&cur);
                        g.push(gc);
                        h.push(hc as u16);
                        parent.push((i, from as u8, blank as u8));
                        index.insert(cur.clone().into_boxed_slice(), j);
                        open.push(Reverse((gc + hc as u16, Reverse(gc), j)));
                    }
                }
                cur.swap(blank, from);
            }
        }
    }
    None
}

/// The moves from the root to node `i` of the search.
fn path(board: &Board, region: &[usize], parent: &[(u32, u8, u8)], mut i: u32) -> Vec<Move> {
    let mut slides = Vec::new();
    while parent[i as usize].0 != u32::MAX {
        let (p, from, to) = parent[i as usize];
        slides.push((region[from as usize], region[to as usize]));
        i = p;
    }
    slides.reverse();
    let mut b = board.clone();
    slides
        .into_iter()
        .map(|(from, to)| b.slide(from, to).expect("a legal slide of the search"))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::puzzle::Puzzle;

    #[test]
    fn the_local_bound_is_the_net_displacement() {
        let m = |tile, dir| Move { tile, dir };
        assert_eq!(
            local_bound(&[m(0, Dir::Left), m(1, Dir::Up), m(0, Dir::Right)]),
            1
        );
        assert_eq!(local_bound(&[m(0, Dir::Left), m(0, Dir::Left)]), 2);
    }

    #[test]
    fn a_rotation_the_long_way_round_is_replaced_by_the_short_one() {
        let p = Puzzle::parse("1 2 3\n4 5 6\n7 8 .\n", "p").unwrap();
        let mut board = p.start.clone();
        let cycle = [(7, 8), (4, 7), (5, 4), (8, 5)];
        let mut moves = Vec::new();
        for _ in 0..2 {
            for &(from, to) in &cycle {
                moves.push(board.slide(from, to).unwrap());
            }
        }
        let region = vec![4, 5, 7, 8];
        let target: Vec<Cell> = region.iter().map(|&c| board.cell(c)).collect();
        let best = shortest_in(&p.start, &region, &target, 7, &ImproveOptions::default()).unwrap();
        assert_eq!(best.len(), 4);
        assert_eq!(p.start.replay(&best).unwrap(), board);
    }
}
