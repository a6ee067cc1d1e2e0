//! Beam search for short solutions on any board: rectangles, walls, maps under sliding rules,
//! any number of blanks.
//!
//! A state is a board; its successors slide a tile into an adjacent blank. Each layer keeps
//! the `width` best distinct successors of the layer before, ranked by a heuristic: the sum
//! over tiles of the distance to their goal cell (Manhattan on open rectangles; breadth-first
//! distances on the open cells of walled boards and maps, one table per goal cell), on open
//! rectangles plus twice the number of pairs of tiles in linear conflict. The heuristic and a
//! 64-bit Zobrist-style hash are updated per move in `O(1)` (plus `O(rows + cols)` for the
//! conflicts); duplicates are dropped within a layer (equal hashes); a layer stores only a
//! parent index and a move code per state, so a run of `d` layers at width `w` keeps
//! `8·w·d` bytes of trail and two layers of boards.
//!
//! [`search`] runs the beam with doubling widths while the deadline allows, each run bounded
//! by the shortest solution found so far, and returns the best (the anytime behaviour: more
//! time, wider beams, usually shorter solutions); time too short for a wider run goes to runs
//! on the board's transposed, turned and flipped images, which break ties differently. Every
//! returned solution has been replayed.
//! The beam is not complete: it may end without a solution (the caller keeps its own).
//!
//! The engine sees only the lower layers: [`crate::cells`], [`crate::puzzle`] (its
//! [`symmetry`](crate::puzzle::symmetry) for the images).

use std::time::Instant;

use crate::cells::OpenCells;
use crate::puzzle::symmetry::Symmetry;
use crate::puzzle::{Board, Cell, Dir, Move, Puzzle};
use crate::solution::strip::tile_key;

/// An empty cell in a beam state.
const EMPTY: u16 = u16::MAX;

/// Options of [`search`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BeamOptions {
    /// Width of the first run; each following run doubles it.
    pub first_width: usize,
    /// No run wider than this.
    pub max_width: usize,
    /// Stop at this instant (a run in progress is abandoned).
    pub deadline: Option<Instant>,
    /// Only solutions shorter than this are wanted (runs stop at this depth).
    pub max_moves: usize,
    /// Bytes a run may spend on its trail and its two layers of boards; wider runs are not
    /// started when they would need more at the depth of [`BeamOptions::max_moves`] or of the
    /// best solution found.
    pub memory: usize,
    /// When true, the runs stop after the first solution (the first width that solves).
    pub first_only: bool,
}

impl Default for BeamOptions {
    fn default() -> Self {
        BeamOptions {
            first_width: 8,
            max_width: 1 << 16,
            deadline: None,
            max_moves: usize::MAX,
            memory: 192 << 20,
            first_only: false,
        }
    }
}

/// Why the beam did not run.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum BeamError {
    /// Too many tiles for the 16-bit cells of a beam state, or distance tables too large.
    #[error("board too large for the beam: {tiles} tiles on {cells} open cells")]
    TooLarge {
        /// Tiles of the board.
        tiles: usize,
        /// Open cells of the board.
        cells: usize,
    },
    /// A tile cannot reach its goal cell (the board is unsolvable).
    #[error("tile {0} cannot reach its goal cell")]
    Unreachable(u32),
}

/// What [`search`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct BeamReport {
    /// Runs started.
    pub runs: usize,
    /// Runs that reached the goal.
    pub solved_runs: usize,
    /// Width of the run that found the returned solution (0: none).
    pub best_width: usize,
    /// Widest run started.
    pub widest: usize,
    /// Runs on symmetric images of the board (transposed, turned, flipped) made with the
    /// time no wider run fitted in.
    pub images: usize,
    /// Which of those runs found the returned solution (0: a run on the board itself).
    pub best_image: usize,
    /// The heuristic of the start board (a lower bound on walled boards and maps where the
    /// heuristic has no conflict term; on open rectangles Manhattan plus pairwise conflicts,
    /// which is not a proven bound).
    pub start_heuristic: usize,
}

/// Most distance-table entries (tiles × open cells) a walled board may need: 2²⁶ (128 MB).
pub const MAX_TABLE: usize = 1 << 26;

/// Weight of a stage's tiles (their distances and their conflicts among themselves) against
/// the other tiles' in the staged runs on open rectangles.
pub const STAGE_WEIGHT: u32 = 4;

/// Weight of the other tiles in a stage (1: they are ranked too, so a stage's moves also
/// bring them closer; measured on two 10×10 boards: weight 0 gave 7–16 % longer solutions).
const OTHER_WEIGHT: u32 = 1;

/// Weights of the tiles of the lines peeled after a stage's, in order (the next line as much
/// as the stage's own, the one after it half): a stage's moves then also bring the next tiles
/// closer, and do not scatter them. Measured under the auto planner (`sbp batch --planner auto
/// --seed 5151`, 8 boards each, docs/experiments.md): 10×10 1.813 → 1.751× Manhattan, 20×20
/// with one blank 2.214 → 2.110, with two 2.190 → 2.177 against no look-ahead.
pub const LOOKAHEAD_WEIGHTS: [u32; 2] = [STAGE_WEIGHT, STAGE_WEIGHT / 2];

/// Open rectangles of at most this many cells are searched whole; larger ones are peeled a
/// row or a column at a time (see [`staged`]).
pub const WHOLE_CELLS: usize = 30;

/// A rectangle of board cells: rows `r0..r1`, columns `c0..c1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Region {
    /// First row.
    pub r0: usize,
    /// Past the last row.
    pub r1: usize,
    /// First column.
    pub c0: usize,
    /// Past the last column.
    pub c1: usize,
}

impl Region {
    fn rows(self) -> usize {
        self.r1 - self.r0
    }
    fn cols(self) -> usize {
        self.c1 - self.c0
    }
}

/// The board model a run works on: the cells it may move on, the tiles of the current stage,
/// the distances.
pub struct Model {
    graph: OpenCells,
    board_cols: usize,
    /// Columns of the region (open rectangles; vertices are its cells in row-major order).
    width: usize,
    n: usize,
    blanks: usize,
    dist: Dist,
    /// Tiles of the current stage (weight [`Model::k`]; a run ends when they are all home).
    stage: Vec<bool>,
    k: u32,
    /// Weights of the tiles of the lines after this stage's (0: the weight of the other tiles).
    next: Vec<u32>,
    /// Weight of the other tiles.
    other: u32,
    /// Linear conflicts on (open rectangles only).
    conflicts: bool,
    start_cells: Vec<u16>,
    start_blanks: Vec<u32>,
}

enum Dist {
    /// Open rectangle: row and column (in the region) of each vertex and of each tile's goal.
    Manhattan {
        row: Vec<u16>,
        col: Vec<u16>,
        goal_row: Vec<u16>,
        goal_col: Vec<u16>,
    },
    /// Breadth-first distance of tile `t` from vertex `v` at `t·n + v`.
    Table(Vec<u16>),
}

/// The Zobrist key of "tile `t` on vertex `v`": the one the improver's cycle cutter uses
/// ([`tile_key`], computed rather than stored, so that large boards need no key table).
#[inline]
fn key(t: u16, v: u32) -> u64 {
    tile_key(u32::from(t), v as usize)
}

/// The heuristic of a state: `h` ranks states (stage tiles weighted, conflicts included),
/// `home` is the stage tiles' distance sum (zero: the stage is done).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Value {
    /// The ranking value.
    pub h: u32,
    /// The stage tiles' distance sum.
    pub home: u32,
}

impl Model {
    /// The model of the whole of `puzzle`, every tile in the one stage. `O(cells)` on open
    /// rectangles; `O(tiles·cells)` time and 2 bytes per entry on other boards.
    ///
    /// # Errors
    /// [`BeamError::TooLarge`] at 65 535 tiles or more or a table above [`MAX_TABLE`]
    /// entries; [`BeamError::Unreachable`] when a tile cannot reach its goal.
    ///
    /// # Panics
    /// Never for a [`Puzzle`]: its goal board holds every tile, on open cells.
    pub fn new(puzzle: &Puzzle) -> Result<Model, BeamError> {
        if puzzle.wall_count() == 0 {
            let all = Region {
                r0: 0,
                r1: puzzle.rows(),
                c0: 0,
                c1: puzzle.cols(),
            };
            return Model::region(&puzzle.start, &puzzle.goal, all, None, 1);
        }
        let board = &puzzle.start;
        let graph = OpenCells::of_open(board);
        let n = graph.len();
        let tiles = puzzle.tile_count();
        if tiles >= usize::from(EMPTY) || tiles.saturating_mul(n) > MAX_TABLE {
            return Err(BeamError::TooLarge { tiles, cells: n });
        }
        let mut table = vec![u16::MAX; tiles * n];
        let mut d = vec![u32::MAX; n];
        for t in 0..tiles {
            let g = puzzle
                .goal
                .position(t as u32)
                .expect("tile on the goal board");
            let g = graph.vertex(g).expect("goals on open cells");
            graph.fill_distances(g, &mut d, || false);
            for (slot, &x) in table[t * n..(t + 1) * n].iter_mut().zip(&d) {
                *slot = u16::try_from(x).unwrap_or(u16::MAX);
            }
        }
        Model::finish(
            graph,
            board,
            Dist::Table(table),
            vec![true; tiles],
            1,
            false,
            0,
        )
    }

    /// The model of `region` of an open rectangle whose cells outside the region are home
    /// already (`board` the current board, `goal` the goal board); the stage is the tiles whose
    /// goals lie on row `line.0` (`line.1` false) or column `line.0` (true), weighted `k`, or
    /// every tile of the region. `O(region cells)`.
    ///
    /// # Errors
    /// As [`Model::new`].
    pub fn region(
        board: &Board,
        goal: &Board,
        region: Region,
        line: Option<(usize, bool)>,
        k: u32,
    ) -> Result<Model, BeamError> {
        let cols = board.cols();
        let cells: Vec<usize> = (region.r0..region.r1)
            .flat_map(|r| (region.c0..region.c1).map(move |c| r * cols + c))
            .collect();
        let tiles = goal.tile_count();
        if tiles >= usize::from(EMPTY) {
            return Err(BeamError::TooLarge {
                tiles,
                cells: cells.len(),
            });
        }
        let graph = OpenCells::new(board.rows(), cols, cells);
        let n = graph.len();
        let row = (0..n).map(|v| (v / region.cols()) as u16).collect();
        let col = (0..n).map(|v| (v % region.cols()) as u16).collect();
        let mut goal_row = vec![u16::MAX; tiles];
        let mut goal_col = vec![u16::MAX; tiles];
        let mut stage = vec![false; tiles];
        for t in 0..tiles {
            let Some(g) = goal.position(t as u32) else {
                continue;
            };
            let (r, c) = (g / cols, g % cols);
            if (region.r0..region.r1).contains(&r) && (region.c0..region.c1).contains(&c) {
                goal_row[t] = (r - region.r0) as u16;
                goal_col[t] = (c - region.c0) as u16;
                stage[t] = match line {
                    None => true,
                    Some((l, false)) => r == l,
                    Some((l, true)) => c == l,
                };
            }
        }
        let dist = Dist::Manhattan {
            row,
            col,
            goal_row,
            goal_col,
        };
        let k = if line.is_some() { k } else { 1 };
        Model::finish(graph, board, dist, stage, k, true, region.cols())
    }

    fn finish(
        graph: OpenCells,
        board: &Board,
        dist: Dist,
        stage: Vec<bool>,
        k: u32,
        conflicts: bool,
        width: usize,
    ) -> Result<Model, BeamError> {
        let n = graph.len();
        let tiles = stage.len();
        let mut start_cells = vec![EMPTY; n];
        let mut start_blanks = Vec::new();
        for (v, slot) in start_cells.iter_mut().enumerate() {
            match board.cell(graph.cell(v)) {
                Cell::Tile(t) => *slot = t as u16,
                Cell::Blank => start_blanks.push(v as u32),
                Cell::Wall => unreachable!("open cells only"),
            }
        }
        let model = Model {
            board_cols: board.cols(),
            width,
            n,
            blanks: start_blanks.len(),
            dist,
            stage,
            k,
            next: vec![0; tiles],
            other: OTHER_WEIGHT,
            conflicts,
            start_cells,
            start_blanks,
            graph,
        };
        for v in 0..n {
            let t = model.start_cells[v];
            if t != EMPTY && model.distance(t, v as u32) >= u32::from(u16::MAX) {
                return Err(BeamError::Unreachable(u32::from(t)));
            }
        }
        Ok(model)
    }

    /// The model with the tiles whose goals lie on row `line.0` (`line.1` false) or column
    /// `line.0` (true) of `goal`, outside the stage and not weighted yet, weighted `w`: the
    /// look-ahead of a staged run ([`LOOKAHEAD_WEIGHTS`]). `O(tiles)`.
    fn with_next(mut self, goal: &Board, line: (usize, bool), w: u32) -> Model {
        let cols = goal.cols();
        for (t, slot) in self.next.iter_mut().enumerate() {
            if !self.stage[t]
                && *slot == 0
                && goal.position(t as u32).is_some_and(|g| {
                    if line.1 {
                        g % cols == line.0
                    } else {
                        g / cols == line.0
                    }
                })
            {
                *slot = w;
            }
        }
        self
    }

    /// Distance of tile `t` on vertex `v` to its goal. `O(1)`.
    #[inline]
    fn distance(&self, t: u16, v: u32) -> u32 {
        match &self.dist {
            Dist::Manhattan {
                row,
                col,
                goal_row,
                goal_col,
            } => {
                let (t, v) = (usize::from(t), v as usize);
                u32::from(row[v].abs_diff(goal_row[t]) + col[v].abs_diff(goal_col[t]))
            }
            Dist::Table(table) => u32::from(table[usize::from(t) * self.n + v as usize]),
        }
    }

    /// True when tile `t` tells states apart: every tile in whole-board runs; in a stage only
    /// its own tiles, so that states differing only in where the other tiles are count as one
    /// (the blanks' cells count always). A stage's plateaus are then finite and the seen-set
    /// drives the beam off them.
    #[inline]
    fn counts(&self, t: u16) -> bool {
        self.k == 1 || self.stage[usize::from(t)]
    }

    #[inline]
    fn weight(&self, t: u16) -> u32 {
        if self.stage[usize::from(t)] {
            self.k
        } else if self.next[usize::from(t)] > 0 {
            self.next[usize::from(t)]
        } else {
            self.other
        }
    }

    /// Weighted conflicts of tile `t`, standing on vertex `at`, with the other tiles of the
    /// row (`horizontal`) or column through `at`, when that line holds `t`'s goal (else 0);
    /// the cell `at` itself is not read. `O(line length)`.
    fn tile_conflicts(&self, cells: &[u16], t: u16, at: u32, horizontal: bool) -> u32 {
        let Dist::Manhattan {
            goal_row, goal_col, ..
        } = &self.dist
        else {
            return 0;
        };
        let (at, tu) = (at as usize, usize::from(t));
        let (first, len, step, pos, on, g) = if horizontal {
            let r = at / self.width;
            (
                r * self.width,
                self.width,
                1,
                at % self.width,
                usize::from(goal_row[tu]) == r,
                goal_col[tu],
            )
        } else {
            let c = at % self.width;
            (
                c,
                self.n / self.width,
                self.width,
                at / self.width,
                usize::from(goal_col[tu]) == c,
                goal_row[tu],
            )
        };
        if !on {
            return 0;
        }
        let line = if horizontal {
            goal_row[tu]
        } else {
            goal_col[tu]
        };
        let st = self.stage[tu];
        let mut count = 0;
        for i in 0..len {
            if i == pos {
                continue;
            }
            let s = cells[first + i * step];
            if s == EMPTY {
                continue;
            }
            let su = usize::from(s);
            let (son, sg) = if horizontal {
                (goal_row[su] == line, goal_col[su])
            } else {
                (goal_col[su] == line, goal_row[su])
            };
            if son && ((i < pos && sg > g) || (i > pos && sg < g)) {
                count += if st && self.stage[su] {
                    self.k
                } else {
                    self.other
                };
            }
        }
        count
    }

    /// The full heuristic of a state. `O(cells)` (`O(cells·(rows + cols))` with conflicts).
    pub fn value(&self, cells: &[u16]) -> Value {
        let mut v = Value { h: 0, home: 0 };
        for (x, &t) in cells.iter().enumerate() {
            if t != EMPTY {
                let d = self.distance(t, x as u32);
                v.h += self.weight(t) * d;
                if self.stage[usize::from(t)] {
                    v.home += d;
                }
            }
        }
        if self.conflicts {
            // Every conflicting pair is seen from both of its tiles.
            let mut twice = 0;
            for (x, &t) in cells.iter().enumerate() {
                if t != EMPTY {
                    twice += self.tile_conflicts(cells, t, x as u32, true)
                        + self.tile_conflicts(cells, t, x as u32, false);
                }
            }
            v.h += twice;
        }
        v
    }

    /// The heuristic after tile `t` slides from vertex `u` into the blank `b`, given the one
    /// before (`cells` before the move; restored on return). `O(1)`, plus `O(rows + cols)`
    /// with conflicts.
    fn after_move(&self, cells: &[u16], value: Value, t: u16, u: u32, b: u32) -> Value {
        let (before, after) = (self.distance(t, u), self.distance(t, b));
        let w = self.weight(t);
        let mut v = Value {
            h: value.h + w * after - w * before,
            home: if self.stage[usize::from(t)] {
                value.home + after - before
            } else {
                value.home
            },
        };
        if self.conflicts {
            // A horizontal move changes the conflicts of the two columns, a vertical one those
            // of the two rows (the tile's own line keeps its order); there only the pairs with
            // the moving tile change, and only on a line that holds its goal.
            let w = self.width as u32;
            let vertical_lines = u / w == b / w;
            let old = self.tile_conflicts(cells, t, u, !vertical_lines);
            let new = self.tile_conflicts(cells, t, b, !vertical_lines);
            v.h = v.h + 2 * new - 2 * old;
        }
        v
    }

    /// The start board's cells (tile ids, [`u16::MAX`] for blanks) by vertex.
    pub fn start_cells(&self) -> &[u16] {
        &self.start_cells
    }

    /// Bytes a run of `width` needs for `depth` layers of trail and seen states, and for its
    /// two layers of boards and its candidates.
    fn bytes(&self, width: usize, depth: usize) -> usize {
        let state = self.n * 2 + self.blanks * 4 + 24;
        width
            .saturating_mul(STATE_BYTES)
            .saturating_mul(depth)
            .saturating_add(width.saturating_mul(state).saturating_mul(2))
            .saturating_add(width.saturating_mul(self.blanks * 4 * 32))
    }
}

/// Bytes a run spends per state it keeps: 8 of trail, about 16 of seen-set.
const STATE_BYTES: usize = 24;

/// Hashes are already mixed: the seen-set uses them as they are.
#[derive(Default, Clone, Copy)]
struct NoHash(u64);

impl std::hash::Hasher for NoHash {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, _: &[u8]) {
        unreachable!("only u64 keys")
    }
    fn write_u64(&mut self, x: u64) {
        self.0 = x;
    }
}

type BuildNoHash = std::hash::BuildHasherDefault<NoHash>;

/// A successor before it is made: its ranking key (value, then hash bits), hash, parent,
/// move code (blank index · 4 + neighbour slot) and stage distance.
#[derive(Debug, Clone, Copy)]
struct Cand {
    key: u64,
    hash: u64,
    parent: u32,
    code: u32,
    home: u32,
}

/// One beam run of `width` on `model` until every stage tile is home, to at most
/// `max_depth` moves, stopping at `deadline`. The moves of the first such state reached (the
/// best-ranked of its layer), or `None`. States already kept in the run are never kept again.
///
/// # Complexity
/// `O(depth · width · blanks · 4)` successor evaluations of `O(1)` each (plus `O(rows + cols)`
/// with conflicts) and a partial sort of them per layer; `O(depth · width · cells)` bytes
/// copied; 8 bytes of trail and about 16 of seen-set per kept state.
pub fn run(
    model: &Model,
    width: usize,
    max_depth: usize,
    deadline: Option<Instant>,
) -> Option<Vec<Move>> {
    run_within(model, width, max_depth, deadline, usize::MAX)
}

/// [`run`] keeping at most `max_states` states in all (trail and seen-set: the run gives up,
/// `None`, when the next layer would pass that).
#[expect(
    clippy::too_many_lines,
    reason = "one layer loop: successors, selection and the next layer share their buffers"
)]
fn run_within(
    model: &Model,
    width: usize,
    max_depth: usize,
    deadline: Option<Instant>,
    max_states: usize,
) -> Option<Vec<Move>> {
    let n = model.n;
    let nb = model.blanks;
    let v0 = model.value(&model.start_cells);
    if v0.home == 0 {
        return Some(Vec::new());
    }
    if nb == 0 || width == 0 {
        return None;
    }
    let mut start_hash = 0u64;
    for (v, &t) in model.start_cells.iter().enumerate() {
        if t == EMPTY {
            start_hash ^= key(EMPTY, v as u32);
        } else if model.counts(t) {
            start_hash ^= key(t, v as u32);
        }
    }
    // The current layer: boards, blanks, value, hash, the last move's (blank, vertex).
    let mut cells = model.start_cells.clone();
    let mut blanks = model.start_blanks.clone();
    let mut values = vec![v0];
    let mut hashes = vec![start_hash];
    let mut back = vec![(u32::MAX, u32::MAX)];
    let mut next_cells: Vec<u16> = Vec::new();
    let mut next_blanks: Vec<u32> = Vec::new();
    // The trail: (parent, code) per state per layer; layer `d` starts at `starts[d]`.
    let mut trail: Vec<(u32, u32)> = Vec::new();
    let mut starts: Vec<usize> = Vec::new();
    let mut cands: Vec<Cand> = Vec::new();
    let mut picked: Vec<Cand> = Vec::new();
    // Every state kept so far (by hash): a run never returns to one, so it cannot circle.
    let mut seen: hashbrown::HashSet<u64, BuildNoHash> = hashbrown::HashSet::default();
    seen.insert(start_hash);
    for depth in 0..max_depth {
        if deadline.is_some_and(|d| Instant::now() >= d) {
            return None;
        }
        cands.clear();
        for s in 0..values.len() {
            let state = &cells[s * n..(s + 1) * n];
            let (value, hash, (bk, bv)) = (values[s], hashes[s], back[s]);
            for (k, &b) in blanks[s * nb..(s + 1) * nb].iter().enumerate() {
                for (slot, &u) in model.graph.neighbor_ids(b as usize).iter().enumerate() {
                    let t = state[u as usize];
                    if t == EMPTY || (k as u32 == bk && u == bv) {
                        continue;
                    }
                    let vc = model.after_move(state, value, t, u, b);
                    let mut child_hash = hash ^ key(EMPTY, u) ^ key(EMPTY, b);
                    if model.counts(t) {
                        child_hash ^= key(t, u) ^ key(t, b);
                    }
                    cands.push(Cand {
                        key: u64::from(vc.h) << 32 | (child_hash & 0xFFFF_FFFF),
                        hash: child_hash,
                        parent: s as u32,
                        code: (k as u32) << 2 | slot as u32,
                        home: vc.home,
                    });
                }
            }
        }
        if cands.is_empty() {
            return None;
        }
        // The best `width` new distinct candidates: equal states have equal keys, so they
        // are neighbours once sorted. The best `2·width` first; the rest only when those
        // hold too many states seen before.
        picked.clear();
        let keep = (2 * width).min(cands.len());
        if keep < cands.len() {
            cands.select_nth_unstable_by_key(keep - 1, |c| c.key);
        }
        cands[..keep].sort_unstable_by_key(|c| c.key);
        let mut last_hash = None;
        let mut take = |c: &Cand, picked: &mut Vec<Cand>| {
            if last_hash != Some(c.hash) && seen.insert(c.hash) {
                picked.push(*c);
            }
            last_hash = Some(c.hash);
            picked.len() < width
        };
        let mut more = true;
        for c in &cands[..keep] {
            more = take(c, &mut picked);
            if !more {
                break;
            }
        }
        if more && keep < cands.len() {
            cands[keep..].sort_unstable_by_key(|c| c.key);
            for c in &cands[keep..] {
                if !take(c, &mut picked) {
                    break;
                }
            }
        }
        let chosen = picked.len();
        if chosen == 0 || trail.len() + chosen > max_states {
            return None;
        }
        starts.push(trail.len());
        trail.extend(picked.iter().map(|c| (c.parent, c.code)));
        if let Some(done) = picked.iter().position(|c| c.home == 0) {
            return Some(moves_of(model, &trail, &starts, depth, done));
        }
        // The next layer's boards.
        next_cells.clear();
        next_blanks.clear();
        let mut next_values = Vec::with_capacity(chosen);
        let mut next_hash = Vec::with_capacity(chosen);
        let mut next_back = Vec::with_capacity(chosen);
        for c in &picked {
            let s = c.parent as usize;
            let (k, slot) = ((c.code >> 2) as usize, (c.code & 3) as usize);
            let cell_base = next_cells.len();
            next_cells.extend_from_slice(&cells[s * n..(s + 1) * n]);
            let blank_base = next_blanks.len();
            next_blanks.extend_from_slice(&blanks[s * nb..(s + 1) * nb]);
            let b = next_blanks[blank_base + k];
            let u = model.graph.neighbor_ids(b as usize)[slot];
            next_cells[cell_base + b as usize] = next_cells[cell_base + u as usize];
            next_cells[cell_base + u as usize] = EMPTY;
            next_blanks[blank_base + k] = u;
            next_values.push(Value {
                h: (c.key >> 32) as u32,
                home: c.home,
            });
            next_hash.push(c.hash);
            next_back.push((k as u32, b));
        }
        std::mem::swap(&mut cells, &mut next_cells);
        std::mem::swap(&mut blanks, &mut next_blanks);
        values = next_values;
        hashes = next_hash;
        back = next_back;
    }
    None
}

/// The moves that lead to state `index` of layer `last`, replayed from the start. `O(depth)`.
fn moves_of(
    model: &Model,
    trail: &[(u32, u32)],
    starts: &[usize],
    last: usize,
    index: usize,
) -> Vec<Move> {
    let mut codes = Vec::with_capacity(last + 1);
    let mut at = index;
    for d in (0..=last).rev() {
        let (parent, code) = trail[starts[d] + at];
        codes.push(code);
        at = parent as usize;
    }
    codes.reverse();
    let mut cells = model.start_cells.clone();
    let mut blanks = model.start_blanks.clone();
    codes
        .into_iter()
        .map(|code| {
            let (k, slot) = ((code >> 2) as usize, (code & 3) as usize);
            let b = blanks[k];
            let u = model.graph.neighbor_ids(b as usize)[slot];
            let t = cells[u as usize];
            cells[b as usize] = t;
            cells[u as usize] = EMPTY;
            blanks[k] = u;
            let (from, to) = (model.graph.cell(u as usize), model.graph.cell(b as usize));
            let dir = Dir::between(from, to, model.board_cols).expect("neighbours are adjacent");
            Move {
                tile: u32::from(t),
                dir,
            }
        })
        .collect()
}

/// The next line to peel off `region` of an open rectangle: a row when the region has at
/// least as many rows as columns (else a column), on the side whose goal cells hold no blank
/// (top and left first); `None` when no side can go (then the rest is searched whole).
fn next_line(goal: &Board, region: Region) -> Option<(usize, bool)> {
    let cols = goal.cols();
    let no_blank_row =
        |r: usize| (region.c0..region.c1).all(|c| goal.cell(r * cols + c) != Cell::Blank);
    let no_blank_col =
        |c: usize| (region.r0..region.r1).all(|r| goal.cell(r * cols + c) != Cell::Blank);
    let rows_ok = region.rows() > 2;
    let cols_ok = region.cols() > 2;
    let row = || {
        if !rows_ok {
            None
        } else if no_blank_row(region.r0) {
            Some((region.r0, false))
        } else if no_blank_row(region.r1 - 1) {
            Some((region.r1 - 1, false))
        } else {
            None
        }
    };
    let col = || {
        if !cols_ok {
            None
        } else if no_blank_col(region.c0) {
            Some((region.c0, true))
        } else if no_blank_col(region.c1 - 1) {
            Some((region.c1 - 1, true))
        } else {
            None
        }
    };
    if region.rows() >= region.cols() {
        row().or_else(col)
    } else {
        col().or_else(row)
    }
}

/// `region` without `line` (on its edge). `O(1)`.
fn peeled(mut region: Region, line: (usize, bool)) -> Region {
    match line {
        (l, false) if l == region.r0 => region.r0 += 1,
        (_, false) => region.r1 -= 1,
        (l, true) if l == region.c0 => region.c0 += 1,
        (_, true) => region.c1 -= 1,
    }
    region
}

/// A staged beam run on an open rectangle (no walls): while the region left is larger than
/// [`WHOLE_CELLS`], a beam of `width` brings home the tiles of one row or column on its edge
/// ([`STAGE_WEIGHT`] on them, [`LOOKAHEAD_WEIGHTS`] on the tiles of the next two lines, the
/// other tiles ranked too), which then stay; the rest is
/// searched whole. The moves, at most `max_moves` in all, or `None` when a stage fails or the
/// deadline passes.
///
/// # Complexity
/// The sum of the stages' [`run`]s; `O(cells)` per stage to build its model.
pub fn staged(
    puzzle: &Puzzle,
    width: usize,
    max_moves: usize,
    deadline: Option<Instant>,
) -> Option<Vec<Move>> {
    staged_within(puzzle, width, max_moves, deadline, usize::MAX).map(|(moves, _)| moves)
}

/// [`staged`] with each stage's run keeping at most `max_states` states; the moves and the
/// length of the longest stage.
fn staged_within(
    puzzle: &Puzzle,
    width: usize,
    max_moves: usize,
    deadline: Option<Instant>,
    max_states: usize,
) -> Option<(Vec<Move>, usize)> {
    let mut longest = 0;
    let mut board = puzzle.start.clone();
    let mut region = Region {
        r0: 0,
        r1: puzzle.rows(),
        c0: 0,
        c1: puzzle.cols(),
    };
    let mut moves = Vec::new();
    loop {
        let line = if region.rows() * region.cols() > WHOLE_CELLS {
            next_line(&puzzle.goal, region)
        } else {
            None
        };
        let mut model = Model::region(&board, &puzzle.goal, region, line, STAGE_WEIGHT).ok()?;
        if let Some(mut l) = line {
            let mut after = region;
            for w in LOOKAHEAD_WEIGHTS {
                after = peeled(after, l);
                if after.rows() * after.cols() <= WHOLE_CELLS {
                    break;
                }
                let Some(n) = next_line(&puzzle.goal, after) else {
                    break;
                };
                model = model.with_next(&puzzle.goal, n, w);
                l = n;
            }
        }
        let left = max_moves.checked_sub(moves.len())?;
        let found = run_within(&model, width, left, deadline, max_states)?;
        for &mv in &found {
            board.apply(mv).ok()?;
        }
        longest = longest.max(found.len());
        moves.extend(found);
        match line {
            None => return Some((moves, longest)),
            Some(l) => region = peeled(region, l),
        }
    }
}

/// The one-blank form of an open rectangle with two or more blanks, and the moves to make
/// first: every blank but one becomes an extra tile (ids from [`Puzzle::tile_count`] up, in
/// cell order) whose goal is another blank's goal cell, chosen so that the form is solvable
/// (the two parities of [`Puzzle::one_blank_parity`] agree); where no choice agrees (two
/// blanks on cells of different colours, their goals too), one tile slides into the second
/// blank first (`lead`, one move) and the choice is made after it. A solution of the form,
/// with the extra tiles' moves dropped (each swaps two blanks, which leaves the board as it
/// is), solves `puzzle` after `lead`. `None` on walled boards and with fewer than two blanks.
///
/// The staged beam works better on the form than on the board itself: its stages peel every
/// line (no goal blank holds one back) and it does not spend moves bringing home tiles off the
/// stage because a second blank makes that cheap (docs/experiments.md, issue 20).
///
/// # Complexity
/// `O(cells)` for each of at most eight choices.
pub fn one_blank_form(puzzle: &Puzzle) -> Option<(Vec<Move>, Puzzle)> {
    if puzzle.wall_count() > 0 || puzzle.blank_count() < 2 {
        return None;
    }
    let choose = |start: &Board| {
        let (starts, goals) = (start.blanks(), puzzle.goal.blanks());
        let tiles = puzzle.tile_count() as u32;
        // The blank kept, the goal it takes, and (three blanks or more) whether the first two
        // extra tiles trade goals: each trade of two goals flips the permutation's parity.
        for keep in 0..2 {
            for target in 0..2 {
                for trade in [false, true] {
                    if trade && starts.len() < 3 {
                        continue;
                    }
                    let from: Vec<usize> = (0..starts.len()).filter(|&i| i != keep).collect();
                    let mut to: Vec<usize> = (0..goals.len()).filter(|&i| i != target).collect();
                    if trade {
                        to.swap(0, 1);
                    }
                    let mut s = start.cells().to_vec();
                    let mut g = puzzle.goal.cells().to_vec();
                    for (k, (&a, &b)) in from.iter().zip(&to).enumerate() {
                        s[starts[a]] = Cell::Tile(tiles + k as u32);
                        g[goals[b]] = Cell::Tile(tiles + k as u32);
                    }
                    let mut labels = puzzle.labels.clone();
                    labels.extend((0..from.len()).map(|k| format!("blank{}", k + 1)));
                    let form = Puzzle {
                        labels,
                        start: Board::new(start.rows(), start.cols(), s),
                        goal: Board::new(start.rows(), start.cols(), g),
                    };
                    let (perm, blank) = form.one_blank_parity();
                    if perm == blank {
                        return Some(form);
                    }
                }
            }
        }
        None
    };
    if let Some(form) = choose(&puzzle.start) {
        return Some((Vec::new(), form));
    }
    let second = puzzle.start.blanks()[1];
    let mut board = puzzle.start.clone();
    let lead = Dir::ALL.into_iter().find_map(|d| {
        let from = board.neighbor(second, d.opposite())?;
        match board.cell(from) {
            Cell::Tile(tile) => Some(Move { tile, dir: d }),
            _ => None,
        }
    })?;
    board.apply(lead).ok()?;
    choose(&board).map(|form| (vec![lead], form))
}

/// [`staged`] on the [`one_blank_form`] of `puzzle`, mapped back: the lead move, then the
/// form's moves without the extra tiles'. At most `max_moves` (counting the form's moves).
fn staged_one_blank(
    puzzle: &Puzzle,
    form: &(Vec<Move>, Puzzle),
    width: usize,
    max_moves: usize,
    deadline: Option<Instant>,
    max_states: usize,
) -> Option<(Vec<Move>, usize)> {
    let (lead, form) = form;
    let left = max_moves.checked_sub(lead.len())?;
    let (moves, longest) = staged_within(form, width, left, deadline, max_states)?;
    let tiles = puzzle.tile_count() as u32;
    let moves = lead
        .iter()
        .copied()
        .chain(moves.into_iter().filter(|m| m.tile < tiles))
        .collect();
    Some((moves, longest))
}

/// Beam runs of doubling width on `puzzle` until the deadline, the width limit or the memory
/// limit (staged runs on open rectangles larger than [`WHOLE_CELLS`], on their
/// [`one_blank_form`] where they have two blanks or more; whole-board runs elsewhere); the shortest replayed solution found (shorter than [`BeamOptions::max_moves`])
/// and what was done. With a deadline, the next width is the smaller of twice the last and
/// the width the time left allows at the last run's rate (runs take time about linear in the
/// width); none is started when that would not widen by a fifth, and the time then left goes
/// to runs as wide as the last on the board's symmetric images (`run_images`).
///
/// # Complexity
/// The sum of the runs' (see [`run`]); the model's `O(tiles·cells)` on walled boards.
///
/// # Errors
/// As [`Model::new`].
pub fn search(
    puzzle: &Puzzle,
    options: &BeamOptions,
) -> Result<(Option<Vec<Move>>, BeamReport), BeamError> {
    let subject = Subject::new(puzzle)?;
    let model = &subject.model;
    let mut report = BeamReport {
        start_heuristic: model.value(&model.start_cells).h as usize,
        ..BeamReport::default()
    };
    let mut best: Option<Vec<Move>> = None;
    let mut width = options.first_width.max(1);
    // Staged runs keep one stage's states at a time: the longest stage of the last run that
    // finished, with half again for safety, is the depth the memory must hold (each run is
    // also capped, and gives up rather than pass the limit).
    let mut stage_depth: Option<usize> = None;
    while width <= options.max_width {
        let cap = best.as_ref().map_or(options.max_moves, Vec::len);
        let depth = stage_depth.map_or(cap, |d| (d + d / 2).min(cap));
        if cap == 0 || model.bytes(width, depth.min(1 << 24)) > options.memory && width > 1 {
            break;
        }
        let max_states = options.memory.saturating_sub(model.bytes(width, 0)) / STATE_BYTES;
        let began = Instant::now();
        if options.deadline.is_some_and(|d| began >= d) {
            break;
        }
        report.runs += 1;
        report.widest = width;
        let found = subject.run(width, cap.saturating_sub(1), options.deadline, max_states);
        if let Some((moves, longest)) = found {
            if longest.is_some() {
                stage_depth = longest;
            }
            if puzzle.verify(&moves).is_ok() && moves.len() < cap {
                report.solved_runs += 1;
                report.best_width = width;
                best = Some(moves);
                if options.first_only {
                    break;
                }
            }
        }
        // The next width: double, or as wide as the time left allows at the rate of this run
        // (runs take about linear time in the width), when that is less; none when it would
        // not widen by a fifth. Then the time left goes to the board's images.
        let mut next = width.saturating_mul(2);
        if let Some(d) = options.deadline {
            let took = began.elapsed().as_secs_f64().max(1e-6);
            let left = d.saturating_duration_since(Instant::now()).as_secs_f64();
            let fits = (width as f64 * left / (took * 1.15)) as usize;
            if fits < width + width / 5 {
                if !options.first_only {
                    run_images(
                        puzzle,
                        options,
                        width.min(fits),
                        took / width as f64,
                        &mut best,
                        &mut report,
                    );
                }
                break;
            }
            next = next.min(fits);
        }
        width = next;
    }
    Ok((best, report))
}

/// A board beam runs are made on: the puzzle, its model, whether runs are staged (open
/// rectangles larger than [`WHOLE_CELLS`]) and, for staged runs with two blanks or more, its
/// [`one_blank_form`].
struct Subject<'a> {
    puzzle: &'a Puzzle,
    model: Model,
    stages: bool,
    form: Option<(Vec<Move>, Puzzle)>,
}

impl<'a> Subject<'a> {
    /// `O(cells)` (`O(tiles·cells)` on walled boards, the model's tables).
    fn new(puzzle: &'a Puzzle) -> Result<Subject<'a>, BeamError> {
        let model = Model::new(puzzle)?;
        let stages = puzzle.wall_count() == 0 && puzzle.rows() * puzzle.cols() > WHOLE_CELLS;
        let form = if stages { one_blank_form(puzzle) } else { None };
        Ok(Subject {
            puzzle,
            model,
            stages,
            form,
        })
    }

    /// One run of `width`: staged on the one-blank form, staged on the board, or whole; the
    /// moves (at most `limit`) and, for staged runs, the length of the longest stage. The
    /// run's complexity (see [`run`]).
    fn run(
        &self,
        width: usize,
        limit: usize,
        deadline: Option<Instant>,
        max_states: usize,
    ) -> Option<(Vec<Move>, Option<usize>)> {
        let with_longest =
            |run: Option<(Vec<Move>, usize)>| run.map(|(moves, longest)| (moves, Some(longest)));
        if let Some(form) = &self.form {
            with_longest(staged_one_blank(
                self.puzzle,
                form,
                width,
                limit,
                deadline,
                max_states,
            ))
        } else if self.stages {
            with_longest(staged_within(
                self.puzzle,
                width,
                limit,
                deadline,
                max_states,
            ))
        } else {
            run_within(&self.model, width, limit, deadline, max_states).map(|moves| (moves, None))
        }
    }
}

/// The time left when no wider run fits: runs of width `width` (narrowed to what the time
/// left allows at `per_width` seconds per unit of width, none below three quarters of the
/// best run's width) on the board's symmetric images (transposed, turned, flipped:
/// [`Symmetry`]), each breaking ties differently; a shorter solution, mapped back and
/// replayed, replaces `best`. Each run's complexity (see [`run`]).
fn run_images(
    puzzle: &Puzzle,
    options: &BeamOptions,
    width: usize,
    per_width: f64,
    best: &mut Option<Vec<Move>>,
    report: &mut BeamReport,
) {
    let mut w = width;
    for sym in &Symmetry::ALL[1..] {
        let cap = best.as_ref().map_or(options.max_moves, Vec::len);
        if w == 0 || w < report.best_width.max(1) * 3 / 4 || cap == 0 {
            return;
        }
        let image = sym.puzzle(puzzle);
        let Ok(subject) = Subject::new(&image) else {
            return;
        };
        let max_states = options.memory.saturating_sub(subject.model.bytes(w, 0)) / STATE_BYTES;
        report.runs += 1;
        report.images += 1;
        let began = Instant::now();
        if let Some((moves, _)) =
            subject.run(w, cap.saturating_sub(1), options.deadline, max_states)
        {
            let moves = sym.moves_back(&moves);
            if puzzle.verify(&moves).is_ok() && moves.len() < cap {
                report.solved_runs += 1;
                report.best_width = w;
                report.best_image = report.images;
                *best = Some(moves);
            }
        }
        let Some(d) = options.deadline else { return };
        let per = (began.elapsed().as_secs_f64() / w as f64).max(per_width);
        let left = d.saturating_duration_since(Instant::now()).as_secs_f64();
        w = w.min((left / (per * 1.15)) as usize);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::{instance_rng, solved, uniform};

    /// Random legal moves on `m`'s start board; the incremental value after each equals the
    /// full recomputation.
    fn walk_matches(m: &Model) {
        let mut cells = m.start_cells.clone();
        let mut blanks = m.start_blanks.clone();
        let mut value = m.value(&cells);
        for step in 0..500usize {
            let k = step % blanks.len();
            let b = blanks[k];
            let nbrs = m.graph.neighbor_ids(b as usize);
            let u = nbrs[(step * 7 + 3) % nbrs.len()];
            let t = cells[u as usize];
            if t == EMPTY {
                continue;
            }
            value = m.after_move(&cells, value, t, u, b);
            cells[b as usize] = t;
            cells[u as usize] = EMPTY;
            blanks[k] = u;
            assert_eq!(value, m.value(&cells), "step {step}");
        }
    }

    #[test]
    fn incremental_heuristic_matches_recomputation() {
        let mut rng = instance_rng(3, &[6, 7, 2]);
        let p = uniform(&solved(6, 7, 2, &[]), &mut rng);
        walk_matches(&Model::new(&p).unwrap());
        let region = Region {
            r0: 1,
            r1: 6,
            c0: 0,
            c1: 6,
        };
        walk_matches(&Model::region(&p.start, &p.goal, region, Some((1, false)), 4).unwrap());
        walk_matches(&Model::region(&p.start, &p.goal, region, Some((0, true)), 4).unwrap());
        // With the look-ahead: the next two lines weighted 4 and 2.
        let ahead = Model::region(&p.start, &p.goal, region, Some((1, false)), 4)
            .unwrap()
            .with_next(&p.goal, (2, false), 4)
            .with_next(&p.goal, (0, true), 2);
        assert!(ahead.next.contains(&4) && ahead.next.contains(&2));
        walk_matches(&ahead);
    }
}
