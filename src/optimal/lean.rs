//! IDA* specialised to one blank and the pattern-database bound: the search the 15-puzzle's
//! optimal solves run (Korf's 100), kept as lean per node as the fastest peers.
//!
//! What a node costs, and why:
//! - the state is the board's bytes, the blank's cell, and per pattern its rank, its value and
//!   a cell → slot map (the same, in mirror coordinates, for the reflected lookup); nothing is
//!   allocated, hashed or copied per node;
//! - a move changes one pattern's rank, updated in place from the cell → slot map: a
//!   horizontal slide (neighbouring open indices) changes it by one multiplier, a vertical one
//!   looks at the `cols − 1` cells between its ends (`PatternDb::rank_delta` without the loop
//!   over all the pattern's tiles);
//! - the reflected table is read only when the direct sum does not already prune the child
//!   (a cut child costs one table read);
//! - the move that would undo the last slide is never generated (the slide back into the
//!   previous blank cell).
//!
//! It explores exactly the tree of [`super::ida::ida_star`] on the same bound, in the same
//! order (the blank's neighbours in [`Geometry`] order), so it finds the same solution and
//! counts the same nodes.

use super::geometry::Geometry;
use super::heuristic::PdbBound;
use super::ida::{IdaOutcome, IdaStats, Limits};
use super::position::Position;

/// No slot: the cell holds no tile of this pattern.
const NONE: u8 = u8::MAX;

/// Cells, tiles and slots are bytes: arrays of 256 are indexed without bounds checks.
const CELLS: usize = 256;

/// One pattern's table and multipliers, and where each cell's tile sits in it.
#[derive(Debug, Clone)]
struct Pattern<'a> {
    table: &'a [u8],
    /// Multiplier of each slot (16 entries, so that a slot masked to 4 bits indexes it).
    mult: [u64; 16],
    /// Cell → slot of this pattern's tile there (direct or mirror coordinates), or [`NONE`].
    occ: [u8; CELLS],
    rank: u64,
    value: u8,
}

impl Pattern<'_> {
    /// The rank after slot `i` moves from cell `from` to the free cell `to`. `O(|to − from|)`.
    #[inline]
    fn moved(&self, i: u8, from: u8, to: u8) -> u64 {
        let mi = self.mult[i as usize & 15];
        let mut rank = self.rank;
        if to > from {
            rank += u64::from(to - from) * mi;
            for c in from + 1..to {
                let j = self.occ[c as usize];
                if j != NONE {
                    if j < i {
                        rank -= mi;
                    } else {
                        rank += self.mult[j as usize & 15];
                    }
                }
            }
        } else {
            rank -= u64::from(from - to) * mi;
            for c in to + 1..from {
                let j = self.occ[c as usize];
                if j != NONE {
                    if j < i {
                        rank += mi;
                    } else {
                        rank -= self.mult[j as usize & 15];
                    }
                }
            }
        }
        rank
    }

    #[inline]
    fn read(&self, rank: u64) -> u8 {
        self.table[rank as usize]
    }
}

/// A child being evaluated: the slide and its new ranks, values and sums.
#[derive(Debug, Clone, Copy, Default)]
struct Kid {
    from: u8,
    p: u8,
    i: u8,
    q: u8,
    j: u8,
    value: u8,
    rvalue: u8,
    /// False once a sum already cuts it.
    live: bool,
    rank: u64,
    rrank: u64,
    sum: u32,
}

/// The search's whole state.
struct Lean<'a> {
    /// Neighbours of each cell, [`NONE`]-padded to four, in [`Geometry`] order.
    nbr: [[u8; 4]; CELLS],
    cells: [u8; CELLS],
    goal: &'a [u8],
    len: usize,
    blank: u8,
    /// Per tile: its pattern and slot, directly and (when reflected) for its mirror image.
    slot: [(u8, u8); CELLS],
    rslot: [(u8, u8); CELLS],
    /// Open cell → its mirror image.
    mirror: [u8; CELLS],
    direct: Vec<Pattern<'a>>,
    reflected: Vec<Pattern<'a>>,
    sum: u32,
    rsum: u32,
    path: Vec<(u8, u8)>,
    nodes: u64,
    next: u32,
    limits: Limits,
    stopped: bool,
}

impl Lean<'_> {
    /// The children of the current position (the blank's neighbours but `prev`) with their
    /// direct ranks and values: the reads are issued together (independent loads, so their
    /// cache misses overlap). Returns how many there are.
    #[inline]
    fn children(&self, prev: u8, kids: &mut [Kid; 4]) -> usize {
        let to = self.blank;
        let mut n = 0;
        for from in self.nbr[to as usize] {
            if from == NONE {
                break;
            }
            if from == prev {
                continue;
            }
            let tile = self.cells[from as usize].wrapping_sub(1);
            let (p, i) = self.slot[tile as usize];
            let pat = &self.direct[p as usize];
            let rank = pat.moved(i, from, to);
            kids[n] = Kid {
                from,
                p,
                i,
                rank,
                value: pat.read(rank),
                ..Kid::default()
            };
            n += 1;
        }
        n
    }

    /// Slides `kid`'s tile into the blank and moves the patterns' state along (`rsum`: the
    /// reflected sum after the move); returns what [`leave`](Lean::leave) restores.
    #[inline]
    fn enter(&mut self, kid: &Kid, rsum: u32) -> Saved {
        let (from, to) = (kid.from, self.blank);
        let pat = &mut self.direct[kid.p as usize];
        let mut saved = Saved {
            direct: (pat.rank, pat.value, self.sum),
            reflected: (0, 0, 0),
        };
        pat.rank = kid.rank;
        pat.value = kid.value;
        pat.occ[from as usize] = NONE;
        pat.occ[to as usize] = kid.i;
        self.sum = kid.sum;
        if !self.reflected.is_empty() {
            let (mf, mt) = (self.mirror[from as usize], self.mirror[to as usize]);
            let rp = &mut self.reflected[kid.q as usize];
            saved.reflected = (rp.rank, rp.value, self.rsum);
            rp.rank = kid.rrank;
            rp.value = kid.rvalue;
            rp.occ[mf as usize] = NONE;
            rp.occ[mt as usize] = kid.j;
            self.rsum = rsum;
        }
        self.cells[to as usize] = self.cells[from as usize];
        self.cells[from as usize] = 0;
        self.blank = from;
        self.path.push((from, to));
        saved
    }

    /// Undoes [`enter`](Lean::enter) of `kid`, the blank having been at `to`.
    #[inline]
    fn leave(&mut self, kid: &Kid, to: u8, saved: Saved) {
        let from = kid.from;
        self.path.pop();
        self.blank = to;
        self.cells[from as usize] = self.cells[to as usize];
        self.cells[to as usize] = 0;
        if !self.reflected.is_empty() {
            let (mf, mt) = (self.mirror[from as usize], self.mirror[to as usize]);
            let rp = &mut self.reflected[kid.q as usize];
            (rp.rank, rp.value, self.rsum) = saved.reflected;
            rp.occ[mt as usize] = NONE;
            rp.occ[mf as usize] = kid.j;
        }
        let pat = &mut self.direct[kid.p as usize];
        (pat.rank, pat.value, self.sum) = saved.direct;
        pat.occ[to as usize] = NONE;
        pat.occ[from as usize] = kid.i;
    }

    /// Depth-first search below the current position (`g` moves made, `prev`: the blank's
    /// cell before the last slide); true when the goal was reached. The reflected tables are
    /// read only for the children the direct sum keeps.
    fn dfs(&mut self, g: u32, limit: u32, prev: u8) -> bool {
        let to = self.blank;
        let mut all = [Kid::default(); 4];
        let n = self.children(prev, &mut all);
        let kids = &mut all[..n];
        for kid in kids.iter_mut() {
            let pat = &self.direct[kid.p as usize];
            kid.sum = self.sum + u32::from(kid.value) - u32::from(pat.value);
            if g + 1 + kid.sum > limit {
                self.next = self.next.min(g + 1 + kid.sum);
                continue;
            }
            kid.live = true;
            if !self.reflected.is_empty() {
                let tile = self.cells[kid.from as usize].wrapping_sub(1);
                (kid.q, kid.j) = self.rslot[tile as usize];
                let (mf, mt) = (self.mirror[kid.from as usize], self.mirror[to as usize]);
                let rp = &self.reflected[kid.q as usize];
                kid.rrank = rp.moved(kid.j, mf, mt);
                kid.rvalue = rp.read(kid.rrank);
            }
        }
        for kid in kids.iter() {
            if !kid.live {
                continue;
            }
            let mut h = kid.sum;
            let mut rsum = 0;
            if !self.reflected.is_empty() {
                let rp = &self.reflected[kid.q as usize];
                rsum = self.rsum + u32::from(kid.rvalue) - u32::from(rp.value);
                if g + 1 + rsum > limit {
                    self.next = self.next.min(g + 1 + rsum);
                    continue;
                }
                h = h.max(rsum);
            }
            self.nodes += 1;
            let saved = self.enter(kid, rsum);
            if h == 0 && self.cells[..self.len] == *self.goal {
                return true;
            }
            if self.nodes.trailing_zeros() >= 12 && self.limits.exceeded(self.nodes) {
                self.stopped = true;
            }
            if !self.stopped && self.dfs(g + 1, limit, to) {
                return true;
            }
            self.leave(kid, to, saved);
            if self.stopped {
                return false;
            }
        }
        false
    }
}

/// What [`Lean::enter`] changed: (rank, value, sum) of the moved tile's pattern, directly and
/// reflected.
#[derive(Debug, Clone, Copy)]
struct Saved {
    direct: (u64, u8, u32),
    reflected: (u64, u8, u32),
}

/// IDA* from `start` (exactly one blank) to `goal` on the pattern databases of `bound`: the
/// same search as [`super::ida::ida_star`] with that bound, `None` when `start` does not have
/// one blank.
///
/// # Complexity
/// Time proportional to the nodes generated (exponential in the solution length, reduced by the
/// bound's strength), `O(1)` per child on open boards (`O(cols)` for a vertical slide's rank
/// update); memory `O(cells · patterns + solution length)`.
pub fn ida_one_blank(
    geometry: &Geometry,
    bound: &PdbBound,
    start: &Position,
    goal: &Position,
    limits: Limits,
) -> Option<(IdaOutcome, IdaStats)> {
    let &[blank] = start.blanks.as_slice() else {
        return None;
    };
    let n = geometry.len();
    let layout = bound.layout();
    let direct = patterns(bound, &|t| start.pos[t], layout.tiles);
    let mut mirror = [0u8; CELLS];
    let mut rslot = [(0u8, 0u8); CELLS];
    let reflected = match &layout.reflection {
        Some((cell, source, slots)) => {
            mirror[..cell.len()].copy_from_slice(cell);
            for (r, &(p, i)) in rslot.iter_mut().zip(slots.iter()) {
                *r = (p as u8, i as u8);
            }
            patterns(bound, &|t| cell[start.pos[t] as usize], source)
        }
        None => Vec::new(),
    };
    let sum: u32 = direct.iter().map(|p| u32::from(p.value)).sum();
    let rsum: u32 = reflected.iter().map(|p| u32::from(p.value)).sum();
    let h0 = sum.max(rsum);
    let stats = IdaStats {
        initial_bound: h0,
        ..IdaStats::default()
    };
    if start.cells == goal.cells {
        return Some((IdaOutcome::Found(Vec::new()), stats));
    }
    let mut nbr = [[NONE; 4]; CELLS];
    for (c, a) in nbr.iter_mut().enumerate().take(n) {
        for (k, &(m, _)) in geometry.neighbors(c).iter().enumerate() {
            a[k] = m;
        }
    }
    let mut cells = [0u8; CELLS];
    cells[..n].copy_from_slice(&start.cells);
    let mut slot = [(0u8, 0u8); CELLS];
    for (s, &(p, i)) in slot.iter_mut().zip(layout.slot) {
        *s = (p as u8, i as u8);
    }
    let mut search = Box::new(Lean {
        nbr,
        cells,
        goal: &goal.cells,
        len: n,
        blank,
        slot,
        rslot,
        mirror,
        direct,
        reflected,
        sum,
        rsum,
        path: Vec::with_capacity(256),
        nodes: 0,
        next: u32::MAX,
        limits,
        stopped: false,
    });
    Some(iterate(&mut search, h0, stats))
}

/// The tables' patterns in `source` (the tiles of each, direct or mirror), with the cells
/// `pos(t)` of each tile `t`: their maps, ranks and values.
fn patterns<'a>(
    bound: &'a PdbBound,
    pos: &dyn Fn(usize) -> u8,
    source: &[Vec<u32>],
) -> Vec<Pattern<'a>> {
    source
        .iter()
        .zip(bound.databases())
        .map(|(tiles, db)| {
            let cells: Vec<u8> = tiles.iter().map(|&t| pos(t as usize)).collect();
            let mut occ = [NONE; CELLS];
            for (i, &c) in cells.iter().enumerate() {
                occ[c as usize] = i as u8;
            }
            let mut mult = [0u64; 16];
            mult[..db.multipliers().len()].copy_from_slice(db.multipliers());
            let rank = db.rank(&cells);
            Pattern {
                table: db.table(),
                mult,
                occ,
                rank,
                value: db.at(rank),
            }
        })
        .collect()
}

/// The iterations of IDA* from the search's start, whose bound is `h0`.
fn iterate(search: &mut Lean<'_>, h0: u32, mut stats: IdaStats) -> (IdaOutcome, IdaStats) {
    let mut limit = h0.max(1);
    loop {
        stats.iterations += 1;
        search.next = u32::MAX;
        let found = search.dfs(0, limit, NONE);
        stats.nodes = search.nodes;
        if found {
            return (IdaOutcome::Found(std::mem::take(&mut search.path)), stats);
        }
        if search.stopped {
            return (IdaOutcome::Stopped { lower_bound: limit }, stats);
        }
        if search.next == u32::MAX {
            return (IdaOutcome::Unreachable, stats);
        }
        limit = search.next;
        if search.limits.exceeded(search.nodes) {
            return (IdaOutcome::Stopped { lower_bound: limit }, stats);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optimal::ida::ida_star;
    use crate::optimal::{OptimalOptions, PartitionSpec, tables};
    use crate::puzzle::Puzzle;
    use rand::{RngExt, SeedableRng};

    /// `goal`'s goal board scrambled by a random walk of `steps` legal moves.
    fn scrambled(goal: &Puzzle, steps: usize, rng: &mut rand_chacha::ChaCha8Rng) -> Puzzle {
        let mut p = goal.clone();
        p.start = p.goal.clone();
        for _ in 0..steps {
            let moves = p.start.legal_moves();
            let mv = moves[rng.random_range(0..moves.len())];
            p.start.apply(mv).unwrap();
        }
        p
    }

    /// The lean search and the generic IDA* on the same tables: the same outcome (so the same
    /// path), the same nodes and iterations, on open boards (with the reflection and the
    /// block partition) and walled ones, and a node limit stops both alike.
    #[test]
    fn lean_search_is_the_generic_ida() {
        let boards = [
            ("1 2 3\n4 5 6\n7 8 .\n", 1 << 12, 30),
            (
                ". 1 2 3\n4 5 6 7\n8 9 10 11\n12 13 14 15\n\n. 1 2 3\n4 5 6 7\n8 9 10 11\n12 13 14 15\n",
                1 << 16,
                30,
            ),
            ("1 2 3 4\n5 6 7 8\n9 10 11 .\n", 1 << 14, 30),
            ("1 . 2\n3 # 4\n5 6 7\n", 1 << 10, 40),
            ("1 2 3 4\n5 # # 6\n7 8 9 .\n", 1 << 12, 40),
        ];
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(20);
        for (text, max_entries, steps) in boards {
            let goal = Puzzle::parse(text, "g").unwrap();
            let options = OptimalOptions {
                partition: PartitionSpec::Auto { max_entries },
                ..OptimalOptions::default()
            };
            let t = tables(&goal, &options).unwrap();
            let g = Geometry::of(&goal.start).unwrap();
            let tiles = goal.tile_count();
            let target = Position::of(&g, &goal.goal, tiles).unwrap();
            for case in 0..8 {
                let p = scrambled(&goal, steps, &mut rng);
                let start = Position::of(&g, &p.start, tiles).unwrap();
                let limits = Limits {
                    deadline: None,
                    max_nodes: (case % 4 == 3).then_some(200),
                };
                let want = ida_star(&g, &t.bound, &start, &target, limits);
                let got = ida_one_blank(&g, &t.bound, &start, &target, limits).unwrap();
                assert_eq!(got, want, "{text} case {case}:\n{}", p.to_text(false));
                if let IdaOutcome::Found(path) = &got.0 {
                    p.verify(&start.moves(&g, path)).unwrap();
                }
            }
        }
        // Two blanks: not this search's.
        let two = Puzzle::parse("1 2 3\n4 5 6\n7 . .\n", "g").unwrap();
        let g = Geometry::of(&two.start).unwrap();
        let t = tables(&two, &OptimalOptions::default()).unwrap();
        let s = Position::of(&g, &two.start, two.tile_count()).unwrap();
        assert!(ida_one_blank(&g, &t.bound, &s, &s, Limits::default()).is_none());
    }
}
