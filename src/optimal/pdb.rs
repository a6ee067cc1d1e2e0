//! Additive pattern databases in the free-cell abstraction.
//!
//! A pattern is a set of `k` tiles with their goal cells. Its database holds, for every
//! placement of those tiles on the `n` open cells, the fewest moves *of the pattern's tiles*
//! that bring them to their goal cells when every other open cell is free (walls stay walls).
//! Every real solution moves the pattern's tiles at least that often: a real move needs a
//! blank, the abstraction lets a tile enter any cell no pattern tile holds. So the value is a
//! lower bound with any number of blanks and any walls, and the values of disjoint patterns
//! add up (a move shifts one tile, counted by one pattern only).
//!
//! With exactly one blank a stronger table is admissible ([`Abstraction::OneBlank`], after
//! Korf and Felner's disjoint databases): the abstract state is the placement and the blank,
//! a pattern tile moves only into the blank (cost 1), the blank passes the other tiles for
//! free (cost 0), and the table keeps the minimum over the blank's cells. A pattern tile can
//! then block the blank, which the free-cell table ignores.
//!
//! Placements are ranked as partial permutations: `rank = Σ cᵢ·multᵢ` with
//! `cᵢ = posᵢ − #{j < i : posⱼ < posᵢ}` and `multᵢ = Π_{j>i} (n − j)`, a bijection onto
//! `0..n!/(n−k)!`.

use std::sync::atomic::{AtomicBool, AtomicU8, AtomicU64, Ordering};
use std::time::Instant;

use rayon::prelude::*;

use super::geometry::Geometry;

/// Most tiles in one pattern.
pub const MAX_PATTERN: usize = 12;
pub use crate::solution::Abstraction;

/// Table value of a placement from which the goal cannot be reached (walls separate them).
pub const UNREACHABLE: u8 = u8::MAX;

/// Number of placements of `k` distinct tiles on `n` cells, `n!/(n−k)!`, or `None` above
/// 2⁶³.
pub fn placements(n: usize, k: usize) -> Option<u64> {
    if k > n {
        return Some(0);
    }
    (n - k + 1..=n).try_fold(1u64, |acc, x| {
        acc.checked_mul(x as u64).filter(|&v| v < 1 << 63)
    })
}

/// Most memory a one-blank build may use for its visited sets (8 bytes per placement): 1 GB,
/// so 7-tile tables on 16 cells (461 MB) and 5-tile tables on 25 cells qualify, 8-tile tables
/// on 16 cells (4.2 GB) do not and stay free-cell tables.
pub const ONE_BLANK_BUILD_BYTES: u64 = 1 << 30;

impl Abstraction {
    /// The strongest abstraction a pattern of `k` tiles on `n` open cells can use on a board
    /// with `blanks` blanks: one-blank tables when there is one blank, at most 64 open cells
    /// and the build fits `ONE_BLANK_BUILD_BYTES`; free-cell tables otherwise.
    pub fn choose(n: usize, k: usize, blanks: usize) -> Abstraction {
        let fits = n <= 64
            && placements(n, k).is_some_and(|p| p.saturating_mul(8) <= ONE_BLANK_BUILD_BYTES);
        if blanks == 1 && fits {
            Abstraction::OneBlank
        } else {
            Abstraction::FreeCells
        }
    }
}

/// A built pattern database: the goal cells of its tiles and the distance of every placement.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PatternDb {
    n: usize,
    abstraction: Abstraction,
    goal: Vec<u8>,
    mult: Vec<u64>,
    table: Vec<u8>,
}

/// Why a table cannot be a pattern database.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PdbError {
    /// The table has the wrong number of entries.
    #[error("a pattern of {k} tiles on {n} cells needs {expected} entries, the table has {got}")]
    Size {
        /// Open cells.
        n: usize,
        /// Pattern tiles.
        k: usize,
        /// `n!/(n−k)!`.
        expected: u64,
        /// Entries given.
        got: u64,
    },
    /// Goal cells repeat or lie outside the board.
    #[error("the pattern's goal cells must be distinct open cells")]
    Goal,
}

/// An empty vector with room for `len` elements, whose memory the kernel is asked to back
/// with huge pages (Linux transparent huge pages, `madvise(MADV_HUGEPAGE)`; elsewhere a plain
/// allocation). Search reads large tables at random, one read per node: with 4 KiB pages
/// nearly every read also misses the TLB, with 2 MiB pages the TLB covers the table.
pub fn table_vec<T>(len: usize) -> Vec<T> {
    let v = Vec::with_capacity(len);
    #[cfg(target_os = "linux")]
    advise_huge_pages(v.as_ptr() as usize, len * std::mem::size_of::<T>());
    v
}

#[cfg(target_os = "linux")]
fn advise_huge_pages(addr: usize, bytes: usize) {
    const PAGE: usize = 4096;
    const HUGE: usize = 2 << 20;
    const MADV_HUGEPAGE: i32 = 14;
    unsafe extern "C" {
        fn madvise(addr: *mut std::ffi::c_void, len: usize, advice: i32) -> i32;
    }
    if bytes < 2 * HUGE {
        return;
    }
    let start = addr.next_multiple_of(PAGE);
    let end = (addr + bytes) & !(PAGE - 1);
    // SAFETY: the range lies inside an allocation this process owns and has not touched yet;
    // MADV_HUGEPAGE only advises the kernel how to back it (a failure changes nothing).
    unsafe {
        madvise(start as *mut std::ffi::c_void, end - start, MADV_HUGEPAGE);
    }
}

/// Gives an unreached table entry its distance; true when this call did (an entry is settled
/// once, by whichever thread reaches it first).
fn settle(entry: &AtomicU8, depth: u8) -> bool {
    entry
        .compare_exchange(UNREACHABLE, depth, Ordering::Relaxed, Ordering::Relaxed)
        .is_ok()
}

/// True once `deadline` has passed (remembered in `stop`, so every worker gives up).
fn out_of_time(stop: &AtomicBool, deadline: Option<Instant>) -> bool {
    if stop.load(Ordering::Relaxed) {
        return true;
    }
    if deadline.is_some_and(|d| Instant::now() >= d) {
        stop.store(true, Ordering::Relaxed);
        return true;
    }
    false
}

fn multipliers(n: usize, k: usize) -> Vec<u64> {
    let mut mult = vec![1u64; k];
    for i in (0..k.saturating_sub(1)).rev() {
        mult[i] = mult[i + 1] * (n - i - 1) as u64;
    }
    mult
}

fn valid_goal(n: usize, goal: &[u8]) -> bool {
    let mut seen = vec![false; n];
    goal.iter()
        .all(|&g| (g as usize) < n && !std::mem::replace(&mut seen[g as usize], true))
}

impl PatternDb {
    /// A database from a table made earlier (a cache file).
    ///
    /// # Errors
    /// A table of the wrong size or invalid goal cells.
    pub fn from_table(
        n: usize,
        abstraction: Abstraction,
        goal: Vec<u8>,
        table: Vec<u8>,
    ) -> Result<PatternDb, PdbError> {
        if !valid_goal(n, &goal) {
            return Err(PdbError::Goal);
        }
        let k = goal.len();
        let expected = placements(n, k).unwrap_or(u64::MAX);
        if table.len() as u64 != expected {
            return Err(PdbError::Size {
                n,
                k,
                expected,
                got: table.len() as u64,
            });
        }
        Ok(PatternDb {
            n,
            abstraction,
            mult: multipliers(n, k),
            goal,
            table,
        })
    }

    /// The abstraction of its values.
    pub fn abstraction(&self) -> Abstraction {
        self.abstraction
    }

    /// Open cells of the board it was built for.
    pub fn cells(&self) -> usize {
        self.n
    }

    /// The goal cell of each tile of the pattern, in slot order.
    pub fn goal(&self) -> &[u8] {
        &self.goal
    }

    /// The table, indexed by rank.
    pub fn table(&self) -> &[u8] {
        &self.table
    }

    /// The rank multiplier of each slot (`rank = Σ cᵢ·multᵢ`, see the module documentation).
    pub fn multipliers(&self) -> &[u64] {
        &self.mult
    }

    /// The rank of a placement (`pos[i]`: the cell of slot `i`). `O(k²)`.
    pub fn rank(&self, pos: &[u8]) -> u64 {
        let mut r = 0;
        for (i, &p) in pos.iter().enumerate() {
            let below = pos[..i].iter().filter(|&&q| q < p).count();
            r += (u64::from(p) - below as u64) * self.mult[i];
        }
        r
    }

    /// The placement of rank `r`, written into `pos`. `O(k·n)`.
    pub fn unrank(&self, mut r: u64, pos: &mut [u8]) {
        let mut used = [0u64; 4];
        for (slot, &mult) in pos.iter_mut().zip(&self.mult) {
            let mut c = r / mult;
            r %= mult;
            let mut cell = 0usize;
            loop {
                if used[cell / 64] >> (cell % 64) & 1 == 0 {
                    if c == 0 {
                        break;
                    }
                    c -= 1;
                }
                cell += 1;
            }
            used[cell / 64] |= 1 << (cell % 64);
            *slot = cell as u8;
        }
    }

    /// How the rank changes when slot `i` moves from `pos[i]` to the free cell `to`. `O(k)`.
    #[inline]
    pub fn rank_delta(&self, pos: &[u8], i: usize, to: u8) -> i64 {
        let from = pos[i];
        let (lo, hi, s) = if to > from {
            (from, to, 1i64)
        } else {
            (to, from, -1i64)
        };
        let mut delta = (i64::from(to) - i64::from(from)) * self.mult[i] as i64;
        if hi - lo > 1 {
            for (j, &p) in pos.iter().enumerate() {
                if p > lo && p < hi {
                    if j < i {
                        delta -= s * self.mult[i] as i64;
                    } else if j > i {
                        delta += s * self.mult[j] as i64;
                    }
                }
            }
        }
        delta
    }

    /// The value at rank `r`.
    #[inline]
    pub fn at(&self, r: u64) -> u8 {
        self.table[r as usize]
    }

    /// Builds the database of the pattern whose tiles have goal cells `goal` on `geometry`,
    /// by breadth-first search backwards from the goal placement, level by level, each level
    /// in parallel (rayon). `progress(k)` is called with the number of placements settled as
    /// they are.
    ///
    /// # Complexity
    /// `O(P · k · (k + 4))` time for `P = n!/(n−k)!` placements, `P` bytes of memory.
    ///
    /// # Panics
    /// If the goal cells are not distinct open cells or the table would not fit in memory.
    pub fn build(geometry: &Geometry, goal: &[u8], progress: &(dyn Fn(u64) + Sync)) -> PatternDb {
        PatternDb::build_until(geometry, goal, progress, None).expect("no deadline")
    }

    /// [`build`](PatternDb::build), giving up (`None`, the partial table dropped) once
    /// `deadline` has passed; the clock is read once per chunk of 2¹⁴ placements.
    ///
    /// # Complexity
    /// As [`build`](PatternDb::build).
    ///
    /// # Panics
    /// As [`build`](PatternDb::build).
    pub fn build_until(
        geometry: &Geometry,
        goal: &[u8],
        progress: &(dyn Fn(u64) + Sync),
        deadline: Option<Instant>,
    ) -> Option<PatternDb> {
        let n = geometry.len();
        assert!(
            valid_goal(n, goal),
            "pattern goal cells must be distinct open cells"
        );
        let k = goal.len();
        let size = placements(n, k).expect("pattern database too large") as usize;
        let mut db = PatternDb {
            n,
            abstraction: Abstraction::FreeCells,
            mult: multipliers(n, k),
            goal: goal.to_vec(),
            table: Vec::new(),
        };
        let mut table: Vec<AtomicU8> = table_vec(size);
        table.extend((0..size).map(|_| AtomicU8::new(UNREACHABLE)));
        table[db.rank(goal) as usize].store(0, Ordering::Relaxed);
        progress(1);
        let chunk = 1 << 14;
        let stop = AtomicBool::new(false);
        for depth in 0..UNREACHABLE - 1 {
            let settled = AtomicU64::new(0);
            table.par_chunks(chunk).enumerate().for_each(|(c, part)| {
                if out_of_time(&stop, deadline) {
                    return;
                }
                let mut pos = vec![0u8; k];
                let mut count = 0u64;
                for (off, v) in part.iter().enumerate() {
                    if v.load(Ordering::Relaxed) != depth {
                        continue;
                    }
                    let r = (c * chunk + off) as u64;
                    db.unrank(r, &mut pos);
                    let mut occupied = [0u64; 4];
                    for &p in &pos {
                        occupied[p as usize / 64] |= 1 << (p % 64);
                    }
                    for i in 0..k {
                        for &(to, _) in geometry.neighbors(pos[i] as usize) {
                            if occupied[to as usize / 64] >> (to % 64) & 1 == 1 {
                                continue;
                            }
                            let next = (r as i64 + db.rank_delta(&pos, i, to)) as usize;
                            count += u64::from(settle(&table[next], depth + 1));
                        }
                    }
                }
                settled.fetch_add(count, Ordering::Relaxed);
            });
            if stop.load(Ordering::Relaxed) {
                return None;
            }
            let settled = settled.into_inner();
            progress(settled);
            if settled == 0 {
                break;
            }
        }
        db.table = table.into_iter().map(AtomicU8::into_inner).collect();
        Some(db)
    }
}

impl PatternDb {
    /// Builds the table of `abstraction` ([`build`](PatternDb::build) or
    /// [`build_one_blank`](PatternDb::build_one_blank)), or `None` when `deadline` passed
    /// first (nothing of the partial table is kept).
    ///
    /// # Complexity
    /// As the build of that abstraction.
    pub fn build_as(
        abstraction: Abstraction,
        geometry: &Geometry,
        goal: &[u8],
        progress: &(dyn Fn(u64) + Sync),
        deadline: Option<Instant>,
    ) -> Option<PatternDb> {
        match abstraction {
            Abstraction::FreeCells => PatternDb::build_until(geometry, goal, progress, deadline),
            Abstraction::OneBlank => {
                PatternDb::build_one_blank_until(geometry, goal, progress, deadline)
            }
        }
    }

    /// Builds the [`Abstraction::OneBlank`] table of the pattern with goal cells `goal`: a
    /// breadth-first search backwards from the goal placement with the blank anywhere, whose
    /// states are a placement and the region of free cells holding the blank (moving the blank
    /// inside its region costs nothing, so a region is one state). Each level's states are
    /// expanded in parallel (rayon); a state is claimed by an atomic OR of its region into the
    /// placement's visited mask. A placement's value is the level it is first reached at.
    ///
    /// # Complexity
    /// `O(S · k · n / 64)` time for the `S` (placement, region) states, `9·P` bytes for the
    /// `P = n!/(n−k)!` placements plus the two levels' state lists.
    ///
    /// # Panics
    /// With more than 64 open cells, invalid goal cells, or a table too large for memory.
    pub fn build_one_blank(
        geometry: &Geometry,
        goal: &[u8],
        progress: &(dyn Fn(u64) + Sync),
    ) -> PatternDb {
        PatternDb::build_one_blank_until(geometry, goal, progress, None).expect("no deadline")
    }

    /// [`build_one_blank`](PatternDb::build_one_blank), giving up (`None`) once `deadline`
    /// has passed; the clock is read once per chunk of 2¹² states.
    ///
    /// # Complexity
    /// As [`build_one_blank`](PatternDb::build_one_blank).
    ///
    /// # Panics
    /// As [`build_one_blank`](PatternDb::build_one_blank).
    pub fn build_one_blank_until(
        geometry: &Geometry,
        goal: &[u8],
        progress: &(dyn Fn(u64) + Sync),
        deadline: Option<Instant>,
    ) -> Option<PatternDb> {
        let n = geometry.len();
        assert!(n <= 64, "one-blank tables need at most 64 open cells");
        assert!(
            valid_goal(n, goal),
            "pattern goal cells must be distinct open cells"
        );
        let k = goal.len();
        let size = placements(n, k).expect("pattern database too large") as usize;
        let mut db = PatternDb {
            n,
            abstraction: Abstraction::OneBlank,
            mult: multipliers(n, k),
            goal: goal.to_vec(),
            table: Vec::new(),
        };
        let near: Vec<u64> = (0..n)
            .map(|c| {
                geometry
                    .neighbors(c)
                    .iter()
                    .fold(0u64, |m, &(t, _)| m | 1 << t)
            })
            .collect();
        let mut table: Vec<AtomicU8> = table_vec(size);
        table.extend((0..size).map(|_| AtomicU8::new(UNREACHABLE)));
        let search = OneBlankSearch {
            db: &db,
            near: &near,
            all: if n == 64 { u64::MAX } else { (1u64 << n) - 1 },
            table: &table,
            visited: (0..size).map(|_| AtomicU64::new(0)).collect(),
        };
        let mut level = search.goal_level();
        progress(1);
        let mut depth = 0u8;
        let stop = AtomicBool::new(false);
        while !level.is_empty() && depth < UNREACHABLE - 1 {
            let settled = AtomicU64::new(0);
            level = level
                .par_chunks(1 << 12)
                .flat_map_iter(|part| {
                    if out_of_time(&stop, deadline) {
                        Vec::new()
                    } else {
                        search.expand(part, depth, &settled)
                    }
                })
                .collect();
            if stop.load(Ordering::Relaxed) {
                return None;
            }
            progress(settled.into_inner());
            depth += 1;
        }
        drop(search);
        db.table = table.into_iter().map(AtomicU8::into_inner).collect();
        Some(db)
    }
}

/// The free cells connected to `start` through free cells (`near[c]`: the neighbour mask of
/// cell `c`).
fn region(near: &[u64], free: u64, start: u8) -> u64 {
    let mut region = 1u64 << start;
    let mut fresh = region;
    while fresh != 0 {
        let mut grow = 0;
        let mut bits = fresh;
        while bits != 0 {
            grow |= near[bits.trailing_zeros() as usize];
            bits &= bits - 1;
        }
        fresh = grow & free & !region;
        region |= fresh;
    }
    region
}

fn occupied(pos: &[u8]) -> u64 {
    pos.iter().fold(0u64, |m, &p| m | 1 << p)
}

/// The shared data of a one-blank build; states are `rank << 8 | blank cell`.
struct OneBlankSearch<'a> {
    db: &'a PatternDb,
    near: &'a [u64],
    all: u64,
    table: &'a [AtomicU8],
    /// Per placement, the free cells of the regions already reached.
    visited: Vec<AtomicU64>,
}

impl OneBlankSearch<'_> {
    /// Level 0: the goal placement with the blank in each of its regions.
    fn goal_level(&self) -> Vec<u64> {
        let r0 = self.db.rank(&self.db.goal);
        self.table[r0 as usize].store(0, Ordering::Relaxed);
        let free0 = self.all & !occupied(&self.db.goal);
        let mut level = Vec::new();
        let mut rest = free0;
        while rest != 0 {
            let b = rest.trailing_zeros() as u8;
            let reg = region(self.near, free0, b);
            rest &= !reg;
            self.visited[r0 as usize].fetch_or(reg, Ordering::Relaxed);
            level.push(r0 << 8 | u64::from(b));
        }
        level
    }

    /// The states first reached from `part` (states at `depth`): a pattern tile next to the
    /// blank's region moves into it, the blank takes its cell. Counts newly settled
    /// placements into `settled`.
    fn expand(&self, part: &[u64], depth: u8, settled: &AtomicU64) -> Vec<u64> {
        let k = self.db.goal.len();
        let mut out = Vec::new();
        let mut buf = [0u8; MAX_PATTERN];
        let pos = &mut buf[..k];
        let mut count = 0u64;
        for &state in part {
            let (r, blank) = (state >> 8, (state & 0xff) as u8);
            self.db.unrank(r, pos);
            let free = self.all & !occupied(pos);
            let reg = region(self.near, free, blank);
            for i in 0..k {
                let from = pos[i];
                let bit = 1u64 << from;
                let mut targets = self.near[from as usize] & reg;
                while targets != 0 {
                    let to = targets.trailing_zeros() as u8;
                    targets &= targets - 1;
                    let next = (r as i64 + self.db.rank_delta(pos, i, to)) as usize;
                    if self.visited[next].load(Ordering::Relaxed) & bit != 0 {
                        continue;
                    }
                    let reg2 = region(self.near, (free & !(1 << to)) | bit, from);
                    if self.visited[next].fetch_or(reg2, Ordering::Relaxed) & bit != 0 {
                        continue; // another thread claimed this region first
                    }
                    out.push((next as u64) << 8 | u64::from(from));
                    count += u64::from(settle(&self.table[next], depth + 1));
                }
            }
        }
        settled.fetch_add(count, Ordering::Relaxed);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::puzzle::Puzzle;
    use proptest::prelude::*;

    fn geometry(text: &str) -> Geometry {
        Geometry::of(&Puzzle::parse(text, "g").unwrap().start).unwrap()
    }

    #[test]
    fn counts_placements() {
        assert_eq!(placements(16, 8), Some(518_918_400));
        assert_eq!(placements(16, 0), Some(1));
        assert_eq!(placements(3, 4), Some(0));
        assert_eq!(placements(25, 5), Some(6_375_600));
        assert_eq!(placements(255, 10), None);
    }

    proptest! {
        #[test]
        fn rank_is_a_bijection_and_deltas_agree(n in 2usize..12, k in 1usize..5, seed in any::<u64>()) {
            let k = k.min(n);
            let db = PatternDb { n, abstraction: Abstraction::FreeCells, goal: (0..k as u8).collect(), mult: multipliers(n, k), table: vec![] };
            let size = placements(n, k).unwrap();
            let r = seed % size;
            let mut pos = vec![0u8; k];
            db.unrank(r, &mut pos);
            prop_assert_eq!(db.rank(&pos), r);
            // Moving any slot to any free cell: the delta matches a full re-rank.
            for i in 0..k {
                for to in 0..n as u8 {
                    if pos.contains(&to) { continue; }
                    let mut moved = pos.clone();
                    moved[i] = to;
                    prop_assert_eq!(r as i64 + db.rank_delta(&pos, i, to), db.rank(&moved) as i64);
                }
            }
        }
    }

    #[test]
    fn one_tile_database_is_the_distance() {
        let g = geometry(". 1 2\n3 # 4\n5 6 7\n");
        let db = PatternDb::build(&g, &[0], &|_| {});
        for c in 0..g.len() {
            assert_eq!(
                db.at(db.rank(&[c as u8])) as usize,
                g.distance(c, 0).unwrap()
            );
        }
    }

    #[test]
    fn two_tiles_swapped_in_a_corridor_are_unreachable() {
        // A 1×3 line: two tiles cannot pass each other.
        let g = geometry("1 2 .\n");
        let db = PatternDb::build(&g, &[0, 1], &|_| {});
        assert_eq!(db.at(db.rank(&[1, 0])), UNREACHABLE);
        assert_eq!(db.at(db.rank(&[1, 2])), 2);
        assert_eq!(db.at(db.rank(&[0, 1])), 0);
    }

    #[test]
    fn swapping_two_tiles_on_a_square_costs_four() {
        // 2×2, tiles at 0 and 1 swapped: one steps aside (1), the other slides (1), the first
        // comes round (2) = 4, more than their Manhattan sum of 2.
        let g = geometry("1 2\n. .\n");
        let db = PatternDb::build(&g, &[0, 1], &|_| {});
        assert_eq!(db.at(db.rank(&[1, 0])), 4);
    }

    #[test]
    fn one_blank_table_of_every_tile_is_the_true_distance() {
        // With all five tiles of a 2×3 board in one pattern the one-blank abstraction is the
        // puzzle itself: the table must equal a plain breadth-first search over arrangements
        // (half of them unreachable), and dominate the free-cell table.
        let g = geometry("1 2 3\n4 5 .\n");
        let goal = [0u8, 1, 2, 3, 4];
        let db = PatternDb::build_one_blank(&g, &goal, &|_| {});
        let free = PatternDb::build(&g, &goal, &|_| {});
        let mut dist = std::collections::HashMap::from([(goal.to_vec(), 0u8)]);
        let mut layer = vec![goal.to_vec()];
        for d in 1.. {
            let mut next = Vec::new();
            for pos in &layer {
                let blank = (0..6u8).find(|c| !pos.contains(c)).unwrap();
                for &(from, _) in g.neighbors(blank as usize) {
                    let mut moved = pos.clone();
                    let i = moved.iter().position(|&p| p == from).unwrap();
                    moved[i] = blank;
                    if let std::collections::hash_map::Entry::Vacant(e) = dist.entry(moved.clone())
                    {
                        e.insert(d);
                        next.push(moved);
                    }
                }
            }
            if next.is_empty() {
                break;
            }
            layer = next;
        }
        let mut pos = [0u8; 5];
        let mut reachable = 0;
        for r in 0..placements(6, 5).unwrap() {
            db.unrank(r, &mut pos);
            let want = dist.get(&pos[..]).copied().unwrap_or(UNREACHABLE);
            assert_eq!(db.at(r), want, "placement {pos:?}");
            reachable += usize::from(want != UNREACHABLE);
            assert!(free.at(r) <= db.at(r) || db.at(r) == UNREACHABLE);
        }
        assert_eq!(reachable, 360);
    }

    #[test]
    fn one_blank_tables_dominate_free_cell_tables_and_see_blocking() {
        // Tiles 1 and 2 swapped in the top row of a 2×3 board: with the free-cell rule 4 moves,
        // with one blank the three-cycle round the board costs more.
        let g = geometry("1 2 3\n4 5 .\n");
        let goal = [0u8, 1];
        let one = PatternDb::build_one_blank(&g, &goal, &|_| {});
        let free = PatternDb::build(&g, &goal, &|_| {});
        for r in 0..placements(6, 2).unwrap() {
            assert!(free.at(r) <= one.at(r));
        }
        assert_eq!(free.at(free.rank(&[1, 0])), 4);
        assert!(one.at(one.rank(&[1, 0])) > 4);
        assert_eq!(one.abstraction(), Abstraction::OneBlank);
    }
}
