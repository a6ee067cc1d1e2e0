//! Lower bounds on the number of moves to the goal: Manhattan distance with linear conflicts
//! (walls: shortest-path distances), and the additive pattern databases of a partition of the
//! tiles, maximised with the same tables read on the board reflected about the diagonal when
//! the goal is symmetric.

use std::sync::Arc;

use super::geometry::Geometry;
use super::pdb::PatternDb;
use crate::puzzle::{Board, Cell, Puzzle, TileId};

pub use super::pdb::MAX_PATTERN;

/// A lower bound that search can update move by move.
///
/// A search evaluates a position's children with [`child`](Bound::child), which only reads
/// the state (so that the table reads of all children are independent and overlap in memory),
/// then [`enter`](Bound::enter)s the one it descends into and [`undo`](Bound::undo)es it after.
pub trait Bound: Sync {
    /// Incremental data of one position.
    type State: Clone + Send;
    /// What [`enter`](Bound::enter) needs to move the state to a child.
    type Child: Copy + Default;
    /// What [`enter`](Bound::enter) changed, to undo it.
    type Undo: Copy;
    /// The data and the bound of a position; `pos[t]` is the open cell of tile `t`.
    fn init(&self, pos: &[u8]) -> (Self::State, u32);
    /// The bound after tile `tile` moves from `pos[tile]` to the free cell `to` (`pos` is
    /// the position before the move, `state` its data), and the data to enter that child.
    fn child(&self, state: &Self::State, pos: &[u8], tile: usize, to: u8) -> (u32, Self::Child);
    /// Moves `state` to a child computed by [`child`](Bound::child) from it.
    fn enter(&self, state: &mut Self::State, child: &Self::Child) -> Self::Undo;
    /// Reverts an [`enter`](Bound::enter).
    fn undo(&self, state: &mut Self::State, undo: Self::Undo);
    /// [`child`](Bound::child) then [`enter`](Bound::enter): the bound after the move.
    fn step(&self, state: &mut Self::State, pos: &[u8], tile: usize, to: u8) -> (u32, Self::Undo) {
        let (h, c) = self.child(state, pos, tile, to);
        (h, self.enter(state, &c))
    }
}

/// Open-cell position of every tile of `board` (`pos[t]`), on `geometry`.
///
/// # Panics
/// When one of the tiles `0..tiles` is not on `board`.
pub fn positions(geometry: &Geometry, board: &Board, tiles: usize) -> Vec<u8> {
    (0..tiles as TileId)
        .map(|t| {
            let c = board.position(t).expect("every tile is on the board");
            geometry.open_index(c).expect("tiles sit on open cells") as u8
        })
        .collect()
}

/// Sum over tiles of the shortest-path distance from start to goal on the open cells (the
/// Manhattan distance on open boards), plus linear conflicts on boards without walls: for each
/// row (column), two moves for every tile that must leave it so that the tiles of that row
/// (column) already in their goal row (column) stand in goal order (Hansson, Mayer and Yung
/// 1992, in its admissible "fewest tiles removed" form). Admissible for any number of blanks.
///
/// # Complexity
/// Boards without walls, any size: `O(cells + T log T)`. Walled boards of at most
/// [`super::geometry::MAX_OPEN`] open cells: `O(cells²)` for the distances; larger walled boards
/// get the plain Manhattan distance.
pub fn manhattan_conflicts(puzzle: &Puzzle) -> usize {
    if puzzle.wall_count() == 0 {
        return open_board_bound(puzzle);
    }
    let Some(g) = Geometry::of(&puzzle.start) else {
        return puzzle.manhattan_lower_bound();
    };
    let tiles = puzzle.tile_count();
    let start = positions(&g, &puzzle.start, tiles);
    let goal = positions(&g, &puzzle.goal, tiles);
    let mut total = 0;
    for t in 0..tiles {
        match g.distance(start[t] as usize, goal[t] as usize) {
            Some(d) => total += d,
            None => return usize::MAX, // no tile walk at all: unsolvable
        }
    }
    total
}

/// Every tile's cell on `board`, by tile id (one pass over the cells).
fn tile_cells(board: &Board, tiles: usize) -> Vec<usize> {
    let mut at = vec![usize::MAX; tiles];
    for (c, cell) in board.cells().iter().enumerate() {
        if let Cell::Tile(t) = *cell {
            at[t as usize] = c;
        }
    }
    at
}

/// [`manhattan_conflicts`] on a board without walls: Manhattan distances from coordinates, and
/// the linear conflicts of each row and column from the tiles bucketed by line.
fn open_board_bound(puzzle: &Puzzle) -> usize {
    let cols = puzzle.cols();
    let tiles = puzzle.tile_count();
    let (start, goal) = (
        tile_cells(&puzzle.start, tiles),
        tile_cells(&puzzle.goal, tiles),
    );
    let rc = |cell: usize| (cell / cols, cell % cols);
    let mut total = 0;
    // (line, position now, goal position) of every tile whose start and goal share a row, and
    // likewise for columns.
    let (mut rows, mut columns) = (Vec::new(), Vec::new());
    for t in 0..tiles {
        let ((sr, sc), (gr, gc)) = (rc(start[t]), rc(goal[t]));
        total += sr.abs_diff(gr) + sc.abs_diff(gc);
        if sr == gr {
            rows.push((sr, sc, gc));
        }
        if sc == gc {
            columns.push((sc, sr, gr));
        }
    }
    for mut lines in [rows, columns] {
        lines.sort_unstable();
        for line in lines.chunk_by(|a, b| a.0 == b.0) {
            let seq: Vec<usize> = line.iter().map(|&(_, _, g)| g).collect();
            total += 2 * (seq.len() - longest_increasing(&seq));
        }
    }
    total
}

/// Length of the longest strictly increasing subsequence. `O(n log n)`.
fn longest_increasing(seq: &[usize]) -> usize {
    let mut tails: Vec<usize> = Vec::new();
    for &x in seq {
        match tails.binary_search(&x) {
            Ok(_) => {}
            Err(i) if i == tails.len() => tails.push(x),
            Err(i) => tails[i] = x,
        }
    }
    tails.len()
}

/// A partition of the tiles into patterns (tile ids, each pattern in slot order).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Partition(pub Vec<Vec<TileId>>);

impl Partition {
    /// Tiles sorted by their goal cell (row-major) and cut into consecutive groups of the given
    /// sizes; `None` unless the sizes add up to the tile count, each between 1 and
    /// [`MAX_PATTERN`].
    pub fn by_goal_order(goal: &Board, tiles: usize, sizes: &[usize]) -> Option<Partition> {
        if sizes.iter().sum::<usize>() != tiles || sizes.iter().any(|&s| s == 0 || s > MAX_PATTERN)
        {
            return None;
        }
        let mut order: Vec<TileId> = (0..tiles as TileId).collect();
        order.sort_by_key(|&t| goal.position(t));
        let mut groups = Vec::new();
        let mut rest = &order[..];
        for &s in sizes {
            let (head, tail) = rest.split_at(s);
            groups.push(head.to_vec());
            rest = tail;
        }
        Some(Partition(groups))
    }

    /// Compact groups on a goal without walls whose blanks all lie in one row (Korf and
    /// Felner's 6-6-3 shape on the 15-puzzle): the last, smaller group is the tiles of the
    /// blank row; the other rows, read column by column, are cut into the groups of size `k`,
    /// each then a block of `h × k/h` cells for the `h` other rows. `None` unless `sizes` is
    /// `k, …, k, r` with `r` the blank row's tile count and `k` a multiple of `h`.
    /// Compact blocks bound far better than strips of goal order (their tiles interact).
    /// `O(cells)`.
    pub fn blocks(goal: &Board, tiles: usize, sizes: &[usize]) -> Option<Partition> {
        let (rows, cols) = (goal.rows(), goal.cols());
        let blanks = goal.blanks();
        let blank_row = blanks.first()? / cols;
        let (&last, big) = sizes.split_last()?;
        let k = *big.first()?;
        let h = rows.checked_sub(1).filter(|&h| h > 0)?;
        let walls = goal.cells().iter().any(|c| matches!(c, Cell::Wall));
        if walls
            || blanks.iter().any(|&b| b / cols != blank_row)
            || last != cols - blanks.len()
            || big.iter().any(|&s| s != k)
            || k % h != 0
            || sizes.iter().sum::<usize>() != tiles
            || k > MAX_PATTERN
        {
            return None;
        }
        let tile_at = |r: usize, c: usize| match goal.cell(r * cols + c) {
            Cell::Tile(t) => Some(t),
            _ => None,
        };
        let rest: Vec<TileId> = (0..cols)
            .flat_map(|c| {
                (0..rows)
                    .filter(move |&r| r != blank_row)
                    .map(move |r| (r, c))
            })
            .filter_map(|(r, c)| tile_at(r, c))
            .collect();
        let mut groups: Vec<Vec<TileId>> = rest.chunks(k).map(<[TileId]>::to_vec).collect();
        groups.push((0..cols).filter_map(|c| tile_at(blank_row, c)).collect());
        (groups.iter().map(Vec::len).collect::<Vec<_>>() == sizes).then_some(Partition(groups))
    }

    /// Group sizes: as many groups of the largest size `k ≤ max_k` whose table has at most
    /// `max_entries` placements on `cells` open cells, then the remainder (e.g. 6-6-3 for the
    /// 15-puzzle with 2²³ entries, 5-5-5-5-4 for the 24-puzzle).
    pub fn auto_sizes(cells: usize, tiles: usize, max_entries: u64) -> Vec<usize> {
        let k = (1..=MAX_PATTERN.min(tiles).max(1))
            .rev()
            .find(|&k| super::pdb::placements(cells, k).is_some_and(|p| p <= max_entries))
            .unwrap_or(1);
        let mut sizes = vec![k; tiles / k];
        if tiles % k > 0 {
            sizes.push(tiles % k);
        }
        sizes
    }

    /// Group sizes as text, `6-6-3`.
    pub fn describe(&self) -> String {
        self.0
            .iter()
            .map(|g| g.len().to_string())
            .collect::<Vec<_>>()
            .join("-")
    }
}

/// The reflection about the diagonal: cells and tiles of the reflected board.
#[derive(Debug, Clone)]
struct Reflection {
    /// Open cell → its mirror image.
    cell: Vec<u8>,
    /// For each pattern and slot, the tile whose mirror image fills that slot.
    source: Vec<Vec<u32>>,
    /// For each tile, the (pattern, slot) of its mirror image.
    slot: Vec<(u16, u16)>,
}

/// Additive pattern databases of a partition, with the reflected lookup when the goal allows
/// it: `h = max(Σ_p PDB_p(placement), Σ_p PDB_p(reflected placement))`.
#[derive(Debug, Clone)]
pub struct PdbBound {
    dbs: Vec<Arc<PatternDb>>,
    tiles: Vec<Vec<u32>>,
    slot: Vec<(u16, u16)>,
    reflection: Option<Reflection>,
}

/// The tiles of each pattern and the (pattern, slot) of each tile of a [`PdbBound`]; with the
/// reflection, the mirror map of cells, the tile whose mirror image fills each (pattern, slot)
/// and the (pattern, slot) of each tile's mirror image.
pub(super) struct Layout<'a> {
    pub tiles: &'a [Vec<u32>],
    pub slot: &'a [(u16, u16)],
    pub reflection: Option<Mirrored<'a>>,
}

/// The reflection's part of a [`Layout`]: cell → mirror cell, the tile in each (pattern,
/// slot) of the mirror image, and each tile's mirror (pattern, slot).
pub(super) type Mirrored<'a> = (&'a [u8], &'a [Vec<u32>], &'a [(u16, u16)]);

/// The incremental data of [`PdbBound`]: each pattern's rank and value, direct and reflected.
#[derive(Debug, Clone)]
pub struct PdbState {
    rank: Vec<u64>,
    value: Vec<u8>,
    sum: u32,
    rrank: Vec<u64>,
    rvalue: Vec<u8>,
    rsum: u32,
}

/// One pattern's rank and value after a move, direct and reflected, with the new sums: a child
/// of a [`PdbState`] (and, saved before entering it, the undo record).
#[derive(Debug, Clone, Copy, Default)]
pub struct PdbChild {
    pattern: u16,
    rank: u64,
    value: u8,
    sum: u32,
    rpattern: u16,
    rrank: u64,
    rvalue: u8,
    rsum: u32,
}

/// The mirror image of each tile about the diagonal, when `goal` maps onto itself: the tile
/// whose goal cell is the mirror of `t`'s goal cell. `None` for non-square boards,
/// asymmetric walls, or a goal whose blanks are not symmetric.
pub fn goal_mirror(geometry: &Geometry, goal: &Board, tiles: usize) -> Option<(Vec<u8>, Vec<u32>)> {
    let cell = geometry.transpose()?;
    let mut tile = vec![0u32; tiles];
    for (t, image) in tile.iter_mut().enumerate() {
        let g = geometry.open_index(goal.position(t as TileId)?)?;
        match goal.cell(geometry.board_cell(cell[g] as usize)) {
            Cell::Tile(u) => *image = u,
            _ => return None,
        }
    }
    Some((cell, tile))
}

impl PdbBound {
    /// The bound of `partition` with its databases (`dbs[p]` built for pattern `p`'s goal
    /// cells), reflected when `mirror` (from [`goal_mirror`]) is given.
    ///
    /// # Panics
    /// If the partition does not cover `tiles` tiles exactly once or a database does not match
    /// its pattern's size.
    pub fn new(
        partition: &Partition,
        dbs: Vec<Arc<PatternDb>>,
        tiles: usize,
        mirror: Option<(Vec<u8>, Vec<u32>)>,
    ) -> PdbBound {
        assert_eq!(partition.0.len(), dbs.len(), "one database per pattern");
        let mut slot = vec![(u16::MAX, u16::MAX); tiles];
        for (p, group) in partition.0.iter().enumerate() {
            assert_eq!(
                group.len(),
                dbs[p].goal().len(),
                "database of the pattern's size"
            );
            for (i, &t) in group.iter().enumerate() {
                assert_eq!(slot[t as usize].0, u16::MAX, "tile {t} in two patterns");
                slot[t as usize] = (p as u16, i as u16);
            }
        }
        assert!(
            slot.iter().all(|s| s.0 != u16::MAX),
            "every tile in a pattern"
        );
        let reflection = mirror.map(|(cell, image)| {
            let mut source = partition
                .0
                .iter()
                .map(|g| vec![0u32; g.len()])
                .collect::<Vec<_>>();
            let mut rslot = vec![(0u16, 0u16); tiles];
            for t in 0..tiles {
                let (p, i) = slot[image[t] as usize];
                source[p as usize][i as usize] = t as u32;
                rslot[t] = (p, i);
            }
            Reflection {
                cell,
                source,
                slot: rslot,
            }
        });
        PdbBound {
            dbs,
            tiles: partition.0.clone(),
            slot,
            reflection,
        }
    }

    /// True when the reflected lookup is used.
    pub fn reflected(&self) -> bool {
        self.reflection.is_some()
    }

    /// The databases.
    pub fn databases(&self) -> &[Arc<PatternDb>] {
        &self.dbs
    }

    /// Which tiles each pattern holds and where each tile sits, directly and reflected: what
    /// a specialised search ([`super::lean`]) needs to keep its own incremental state.
    pub(super) fn layout(&self) -> Layout<'_> {
        Layout {
            tiles: &self.tiles,
            slot: &self.slot,
            reflection: self
                .reflection
                .as_ref()
                .map(|r| (&r.cell[..], &r.source[..], &r.slot[..])),
        }
    }

    fn gather(&self, p: usize, pos: &[u8], out: &mut [u8; MAX_PATTERN]) -> usize {
        let group = &self.tiles[p];
        for (i, &t) in group.iter().enumerate() {
            out[i] = pos[t as usize];
        }
        group.len()
    }

    fn gather_reflected(
        r: &Reflection,
        p: usize,
        pos: &[u8],
        out: &mut [u8; MAX_PATTERN],
    ) -> usize {
        let src = &r.source[p];
        for (i, &t) in src.iter().enumerate() {
            out[i] = r.cell[pos[t as usize] as usize];
        }
        src.len()
    }
}

impl Bound for PdbBound {
    type State = PdbState;
    type Child = PdbChild;
    type Undo = PdbChild;

    fn init(&self, pos: &[u8]) -> (PdbState, u32) {
        let mut buf = [0u8; MAX_PATTERN];
        let mut st = PdbState {
            rank: Vec::with_capacity(self.dbs.len()),
            value: Vec::with_capacity(self.dbs.len()),
            sum: 0,
            rrank: Vec::new(),
            rvalue: Vec::new(),
            rsum: 0,
        };
        for (p, db) in self.dbs.iter().enumerate() {
            let k = self.gather(p, pos, &mut buf);
            let r = db.rank(&buf[..k]);
            st.rank.push(r);
            st.value.push(db.at(r));
            st.sum += u32::from(db.at(r));
        }
        if let Some(refl) = &self.reflection {
            for (p, db) in self.dbs.iter().enumerate() {
                let k = Self::gather_reflected(refl, p, pos, &mut buf);
                let r = db.rank(&buf[..k]);
                st.rrank.push(r);
                st.rvalue.push(db.at(r));
                st.rsum += u32::from(db.at(r));
            }
        }
        let h = st.sum.max(st.rsum);
        (st, h)
    }

    /// Only the moved tile's pattern changes: its rank is updated in `O(k)` and read once
    /// directly and once reflected (both reads unconditional, so that the reads of sibling
    /// children overlap).
    #[inline]
    fn child(&self, st: &PdbState, pos: &[u8], tile: usize, to: u8) -> (u32, PdbChild) {
        let mut buf = [0u8; MAX_PATTERN];
        let (p, i) = self.slot[tile];
        let k = self.gather(p as usize, pos, &mut buf);
        let db = &self.dbs[p as usize];
        let rank = (st.rank[p as usize] as i64 + db.rank_delta(&buf[..k], i as usize, to)) as u64;
        let value = db.at(rank);
        let sum = st.sum + u32::from(value) - u32::from(st.value[p as usize]);
        let mut c = PdbChild {
            pattern: p,
            rank,
            value,
            sum,
            rpattern: u16::MAX,
            ..PdbChild::default()
        };
        if let Some(refl) = &self.reflection {
            let (q, j) = refl.slot[tile];
            let k = Self::gather_reflected(refl, q as usize, pos, &mut buf);
            let db = &self.dbs[q as usize];
            let delta = db.rank_delta(&buf[..k], j as usize, refl.cell[to as usize]);
            c.rpattern = q;
            c.rrank = (st.rrank[q as usize] as i64 + delta) as u64;
            c.rvalue = db.at(c.rrank);
            c.rsum = st.rsum + u32::from(c.rvalue) - u32::from(st.rvalue[q as usize]);
        }
        (c.sum.max(c.rsum), c)
    }

    #[inline]
    fn enter(&self, st: &mut PdbState, c: &PdbChild) -> PdbChild {
        let p = c.pattern as usize;
        let mut undo = PdbChild {
            pattern: c.pattern,
            rank: st.rank[p],
            value: st.value[p],
            sum: st.sum,
            rpattern: c.rpattern,
            ..PdbChild::default()
        };
        st.rank[p] = c.rank;
        st.value[p] = c.value;
        st.sum = c.sum;
        if c.rpattern != u16::MAX {
            let q = c.rpattern as usize;
            undo.rrank = st.rrank[q];
            undo.rvalue = st.rvalue[q];
            undo.rsum = st.rsum;
            st.rrank[q] = c.rrank;
            st.rvalue[q] = c.rvalue;
            st.rsum = c.rsum;
        }
        undo
    }

    #[inline]
    fn undo(&self, st: &mut PdbState, u: PdbChild) {
        self.enter(st, &u);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_conflicts_count_reversed_pairs() {
        // 2 1 3 / 4 5 6 / 7 8 . : Manhattan 2, tiles 1 and 2 conflict in row 0: +2.
        let p = Puzzle::parse("2 1 3\n4 5 6\n7 8 .\n", "h").unwrap();
        assert_eq!(manhattan_conflicts(&p), 4);
        // 3 2 1 in a row: Manhattan 4, two of three must leave: +4.
        let p = Puzzle::parse("3 2 1\n4 5 6\n7 8 .\n", "h").unwrap();
        assert_eq!(manhattan_conflicts(&p), 8);
        // Walls: detour distances, no conflicts.
        let p = Puzzle::parse("1 . 2\n3 # 4\n5 6 7\n\n2 . 1\n3 # 4\n5 6 7\n", "h").unwrap();
        assert_eq!(manhattan_conflicts(&p), 4);
    }

    #[test]
    fn auto_sizes() {
        assert_eq!(Partition::auto_sizes(16, 15, 1 << 23), vec![6, 6, 3]);
        assert_eq!(Partition::auto_sizes(16, 15, 600_000_000), vec![8, 7]);
        assert_eq!(Partition::auto_sizes(25, 24, 1 << 23), vec![5, 5, 5, 5, 4]);
        assert_eq!(Partition::auto_sizes(9, 8, 1 << 23), vec![8]);
        assert_eq!(Partition::auto_sizes(2, 1, 1), vec![1]);
    }

    #[test]
    fn blocks_are_korf_and_felners_shape() {
        let text = ". 1 2 3\n4 5 6 7\n8 9 10 11\n12 13 14 15\n";
        let korf = Puzzle::parse(&format!("{text}\n{text}"), "h").unwrap();
        let tile = |p: &Puzzle, l: &str| p.tile(l).unwrap();
        let ids = |p: &Puzzle, ls: &[&str]| ls.iter().map(|l| tile(p, l)).collect::<Vec<_>>();
        let b = Partition::blocks(&korf.goal, 15, &[6, 6, 3]).unwrap();
        assert_eq!(b.0[0], ids(&korf, &["4", "8", "12", "5", "9", "13"]));
        assert_eq!(b.0[1], ids(&korf, &["6", "10", "14", "7", "11", "15"]));
        assert_eq!(b.0[2], ids(&korf, &["1", "2", "3"]));
        assert_eq!(b.describe(), "6-6-3");
        // The standard goal and two blanks in the last row: 3×2 blocks over the rows above.
        let two = Puzzle::parse("1 2 3 4\n5 6 7 8\n9 10 11 12\n13 14 . .\n", "h").unwrap();
        let b = Partition::blocks(&two.goal, 14, &[6, 6, 2]).unwrap();
        assert_eq!(b.0[0], ids(&two, &["1", "5", "9", "2", "6", "10"]));
        assert_eq!(b.0[2], ids(&two, &["13", "14"]));
        // Sizes that do not fit the rows, walls, blanks in two rows: no blocks.
        assert!(Partition::blocks(&korf.goal, 15, &[5, 5, 5]).is_none());
        assert!(Partition::blocks(&korf.goal, 15, &[4, 4, 4, 3]).is_none());
        let walled = Puzzle::parse("1 2 3\n4 # 5\n6 7 .\n", "h").unwrap();
        assert!(Partition::blocks(&walled.goal, 7, &[4, 3]).is_none());
        let apart = Puzzle::parse(". 1 2\n3 4 5\n6 7 .\n\n. 1 2\n3 4 5\n6 7 .\n", "h").unwrap();
        assert!(Partition::blocks(&apart.goal, 7, &[4, 3]).is_none());
    }

    #[test]
    fn mirror_of_the_standard_goal() {
        let p = Puzzle::parse("1 2 3\n4 5 6\n7 8 .\n", "h").unwrap();
        let g = Geometry::of(&p.goal).unwrap();
        let (_, tile) = goal_mirror(&g, &p.goal, 8).unwrap();
        // 2 ↔ 4, 3 ↔ 7, 6 ↔ 8; 1 and 5 stay.
        assert_eq!(tile, vec![0, 3, 6, 1, 4, 7, 2, 5]);
        // A blank off the diagonal's image breaks the symmetry.
        let q = Puzzle::parse("1 2 3\n4 5 6\n7 8 .\n\n1 2 .\n4 5 6\n7 8 3\n", "h").unwrap();
        assert!(goal_mirror(&g, &q.goal, 8).is_none());
    }
}
