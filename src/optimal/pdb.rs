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
//! Placements are ranked as partial permutations: `rank = Σ cᵢ·multᵢ` with
//! `cᵢ = posᵢ − #{j < i : posⱼ < posᵢ}` and `multᵢ = Π_{j>i} (n − j)`, a bijection onto
//! `0..n!/(n−k)!`.

use std::sync::atomic::{AtomicU8, AtomicU64, Ordering};

use rayon::prelude::*;

use super::geometry::Geometry;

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

/// A built pattern database: the goal cells of its tiles and the distance of every placement.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PatternDb {
    n: usize,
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
    pub fn from_table(n: usize, goal: Vec<u8>, table: Vec<u8>) -> Result<PatternDb, PdbError> {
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
            mult: multipliers(n, k),
            goal,
            table,
        })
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
        let n = geometry.len();
        assert!(
            valid_goal(n, goal),
            "pattern goal cells must be distinct open cells"
        );
        let k = goal.len();
        let size = placements(n, k).expect("pattern database too large") as usize;
        let mut db = PatternDb {
            n,
            mult: multipliers(n, k),
            goal: goal.to_vec(),
            table: Vec::new(),
        };
        let table: Vec<AtomicU8> = (0..size).map(|_| AtomicU8::new(UNREACHABLE)).collect();
        table[db.rank(goal) as usize].store(0, Ordering::Relaxed);
        progress(1);
        let chunk = 1 << 14;
        for depth in 0..UNREACHABLE - 1 {
            let settled = AtomicU64::new(0);
            table.par_chunks(chunk).enumerate().for_each(|(c, part)| {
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
                            if table[next]
                                .compare_exchange(
                                    UNREACHABLE,
                                    depth + 1,
                                    Ordering::Relaxed,
                                    Ordering::Relaxed,
                                )
                                .is_ok()
                            {
                                count += 1;
                            }
                        }
                    }
                }
                settled.fetch_add(count, Ordering::Relaxed);
            });
            let settled = settled.into_inner();
            progress(settled);
            if settled == 0 {
                break;
            }
        }
        db.table = table.into_iter().map(AtomicU8::into_inner).collect();
        db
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
            let db = PatternDb { n, goal: (0..k as u8).collect(), mult: multipliers(n, k), table: vec![] };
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
}
