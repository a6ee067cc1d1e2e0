//! Exact placement: the short first pass of the pebble planner (`FirstPass::Exact`).
//!
//! Goal cells are filled line by line, as on an open rectangle: of the bounding box still to
//! fill, a row or a column on a side away from the goal's blanks ([`PeelOrder`] says which
//! first), walls skipped, until a 2×2 box is left. Each tile goes home by a shortest sequence
//! of moves of one blank: a breadth-first search over the pairs (tile's vertex, blank's
//! vertex) on the unfrozen cells, the other tiles unlabelled, started from every blank at
//! once. Where that search finds nothing (a goal cell at a dead end, which needs a second
//! blank in it first), the exact mover ([`super::mover::move_tile`]) decides. A placed tile is
//! frozen, and a cell is only filled when freezing it leaves the open cells connected and
//! makes no dead-end corridor as long as the blanks are many (its tip could not be filled: a
//! tile reaches the tip of a corridor of `k` cells only with `k + 1` blanks in it). A line is
//! retried until a round places nothing; a passage (a run of cells of two open neighbours
//! between two junctions) whose cells it leaves is then filled whole as a shift register
//! ([`Filler::fill_passage`]), and the next line starts. What is left is finished by the
//! planner's exchanges, as after the field pass.
//!
//! The field pass routes a leader along its harmonic field and each blank along its own, in
//! rings around the region's deepest cell: on walled 16×16 boards it places about 150 of 230
//! cells and leaves the rest, scattered, to exchanges at 70–100 moves a tile. Filled in lines,
//! the open cells stay one block near the blanks' goal longer, and fewer are left.

use super::mover::move_tile;
use super::peel::still_connected;
use super::work::Work;
use crate::cells::OpenCells;
use crate::puzzle::{Cell, TileId};
use crate::solution::{Blocked, Phase, Stuck};

/// Regions with more open cells than this get the field pass instead: one placement's search
/// may visit every pair of open cells.
pub const MAX_CELLS: usize = 1024;

/// Which lines exact placement fills first: of the bounding box still to fill, a row or a
/// column on a side away from the goal's blanks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PeelOrder {
    /// The longer side of the box left, as the rectangle engine does (rows on a tie).
    Longer,
    /// Rows until two are left, then columns.
    RowsFirst,
    /// Columns until two are left, then rows.
    ColumnsFirst,
    /// Row or column drawn at random for each line, and each line's direction too (seeded:
    /// the same seed gives the same order).
    Mixed(u64),
    /// Each line chosen by trying every row and column that may come next, either way, and
    /// keeping the one that cost the fewest moves, a cell it could not fill counted as
    /// 400 moves (five fills per line).
    Greedy,
}

impl PeelOrder {
    /// The fixed orders, the default first ([`PeelOrder::Greedy`] is not among them: it
    /// costs five runs).
    pub const ALL: [PeelOrder; 3] = [
        PeelOrder::Longer,
        PeelOrder::RowsFirst,
        PeelOrder::ColumnsFirst,
    ];
}

/// The price of one move in a placement's search: [`STEP`], plus [`AWAY`] when the tile
/// the blank displaces is pushed farther from its goal (on the board before the walk), so
/// that a walk several moves longer that scatters fewer tiles wins; stepping onto another
/// blank costs 1 (no move is made).
const STEP: u32 = 4;

/// See [`STEP`]. Chosen on eight walled 16×16 boards (`--seed 3..10`), best of 10 line
/// orders each, total moves: `AWAY` 0 (shortest walks only) 65 600, 2: 59 916, 8: 58 620,
/// 16: 56 382, 40: 55 032; best of 30 orders: 16: 53 566, 32: 52 224 (before: 62 758). A
/// run takes about twice as long as with shortest walks.
const AWAY: u32 = 32;

/// What a placement's step costs: the goal vertex of every tile and the breadth-first
/// distances between vertices (`n²` entries).
struct Costs {
    n: usize,
    home: Vec<u32>,
    dist: Vec<u16>,
}

impl Costs {
    fn new(g: &OpenCells, goal: &[Cell]) -> Costs {
        let n = g.len();
        let mut home = Vec::new();
        for (v, &c) in goal.iter().enumerate() {
            if let Cell::Tile(t) = c {
                let t = t as usize;
                if home.len() <= t {
                    home.resize(t + 1, u32::MAX);
                }
                home[t] = v as u32;
            }
        }
        let mut dist = Vec::with_capacity(n * n);
        for v in 0..n {
            dist.extend(
                g.distances_from(v)
                    .iter()
                    .map(|&d| d.min(u32::from(u16::MAX)) as u16),
            );
        }
        Costs { n, home, dist }
    }

    /// A lower bound on a walk's cost from the tile on `t` and the blank on `b` to the tile
    /// on `target`: [`STEP`] for each cell the tile has to go, 1 for each the blank has to go
    /// to reach it (a step onto another blank costs 1). Consistent: one step lowers it by no
    /// more than it costs.
    fn lower_bound(&self, t: usize, b: usize, target: usize) -> u32 {
        let tile = u32::from(self.dist[t * self.n + target]);
        if tile == 0 {
            return 0;
        }
        STEP * tile + u32::from(self.dist[b * self.n + t]).saturating_sub(1)
    }

    /// The cost of the blank's step from `b` to `w`, where tile `x` stands.
    fn step(&self, b: usize, w: usize, x: TileId) -> u32 {
        let h = self.home.get(x as usize).copied().unwrap_or(u32::MAX);
        if h == u32::MAX {
            return STEP;
        }
        let h = h as usize;
        if self.dist[b * self.n + h] > self.dist[w * self.n + h] {
            STEP + AWAY
        } else {
            STEP
        }
    }
}

/// A placement's search gives up after this many states per open cell: a walk it has not
/// found by then is rare and long, and a walk one blank cannot make at all would otherwise
/// cost all `n²` pairs, again at every round. On eight walled 16×16 boards (best of ten
/// orders each): no cap 55 898 moves in 7.9 s, 64: 56 514 in 5.3 s, 16: 61 792 in 3.2 s; on
/// a walled 32×32 board a run takes 1.2 s with 64, 4.1 s without. Never below
/// [`EXPANSION_FLOOR`] states, so that boards up to 16×16 are searched in full.
const EXPANSION_CAP: usize = 64;

/// See [`EXPANSION_CAP`].
const EXPANSION_FLOOR: usize = 1 << 16;

/// The search over (tile, blank) pairs, its tables kept between placements.
struct PairSearch {
    n: usize,
    /// The stamp of the search that reached a state (`tile · n + blank`).
    seen: Vec<u32>,
    dist: Vec<u32>,
    parent: Vec<u32>,
    stamp: u32,
    buckets: Vec<Vec<u32>>,
}

impl PairSearch {
    fn new(n: usize) -> PairSearch {
        PairSearch {
            n,
            seen: vec![0; n * n],
            dist: vec![0; n * n],
            parent: vec![0; n * n],
            stamp: 0,
            buckets: Vec::new(),
        }
    }

    /// The blank's vertices along the cheapest walk (one active blank, the others counted as
    /// tiles) that brings the tile on `from` to `target` through vertices where `open` holds,
    /// starting from any of `blanks`; `None` when one blank cannot do it. A step of the
    /// blank from `b` to `w` with the tile on `t` costs `cost(t, b, w)`, at least 1; `h(t, b)`
    /// is a consistent lower bound on what is left (A*, Dial's buckets of `f = g + h`; one
    /// step raises `f` by at most `rise`). `None` too after [`EXPANSION_CAP`]` · n` states
    /// (at least [`EXPANSION_FLOOR`]; the exact mover then decides).
    /// `O(max(n · EXPANSION_CAP, EXPANSION_FLOOR) + rise)`.
    #[allow(clippy::too_many_arguments)]
    fn walk(
        &mut self,
        g: &OpenCells,
        open: &[bool],
        from: usize,
        blanks: &[usize],
        target: usize,
        cost: impl Fn(usize, usize, usize) -> u32,
        h: impl Fn(usize, usize) -> u32,
        rise: u32,
    ) -> Option<Vec<usize>> {
        let n = self.n;
        self.stamp += 1;
        let stamp = self.stamp;
        let k = rise as usize + 1;
        self.buckets.resize_with(k, Vec::new);
        for b in &mut self.buckets {
            b.clear();
        }
        let mut pending = 0usize;
        let mut f = u32::MAX;
        for &b in blanks {
            let s = from * n + b;
            if self.seen[s] != stamp {
                self.seen[s] = stamp;
                self.dist[s] = 0;
                self.parent[s] = s as u32;
                let fs = h(from, b);
                f = f.min(fs);
                self.buckets[fs as usize % k].push(s as u32);
                pending += 1;
            }
        }
        let cap = (EXPANSION_CAP * n).max(EXPANSION_FLOOR);
        let mut expanded = 0usize;
        while pending > 0 {
            let slot = f as usize % k;
            while let Some(s) = self.buckets[slot].pop() {
                pending -= 1;
                let s = s as usize;
                let (t, b) = (s / n, s % n);
                let d = self.dist[s];
                if d + h(t, b) != f {
                    continue;
                }
                expanded += 1;
                if expanded > cap {
                    return None;
                }
                if t == target {
                    return Some(self.blank_walk(s));
                }
                for w in g.neighbors(b) {
                    if !open[w] {
                        continue;
                    }
                    let (nt, nb) = if w == t { (b, w) } else { (t, w) };
                    let next = nt * n + nb;
                    let nd = d + cost(t, b, w);
                    if self.seen[next] == stamp && self.dist[next] <= nd {
                        continue;
                    }
                    self.seen[next] = stamp;
                    self.dist[next] = nd;
                    self.parent[next] = s as u32;
                    self.buckets[(nd + h(nt, nb)) as usize % k].push(next as u32);
                    pending += 1;
                }
            }
            f += 1;
        }
        None
    }

    /// The blank's vertices from the start state to `end`.
    fn blank_walk(&self, end: usize) -> Vec<usize> {
        let mut walk = vec![end % self.n];
        let mut s = end;
        while self.parent[s] as usize != s {
            s = self.parent[s] as usize;
            walk.push(s % self.n);
        }
        walk.reverse();
        walk
    }
}

/// Moves the blank on `walk[0]` along `walk`: each step slides the tile on the next vertex
/// into it (none when that vertex is blank too: the active blank changes).
fn follow(work: &mut Work, g: &OpenCells, walk: &[usize]) -> Result<(), Stuck> {
    for step in walk.windows(2) {
        let (b, w) = (g.cell(step[0]), g.cell(step[1]));
        if work.board.cell(w) != Cell::Blank {
            work.slide(w, b)?;
        }
    }
    Ok(())
}

/// Brings `tile` to vertex `target`: a shortest walk of one blank when there is one, else the
/// exact mover on the open cells.
fn place(
    work: &mut Work,
    g: &OpenCells,
    search: &mut PairSearch,
    costs: &Costs,
    frozen: &[bool],
    tile: TileId,
    target: usize,
) -> Result<(), Stuck> {
    let at = work
        .board
        .position(tile)
        .and_then(|c| g.vertex(c))
        .ok_or_else(|| Stuck::Internal(format!("tile {tile} left its region")))?;
    if at == target {
        return Ok(());
    }
    let open: Vec<bool> = frozen.iter().map(|&f| !f).collect();
    let blanks: Vec<usize> = (0..g.len())
        .filter(|&v| open[v] && work.board.cell(g.cell(v)) == Cell::Blank)
        .collect();
    let board = &work.board;
    let step = |t: usize, b: usize, w: usize| match board.cell(g.cell(w)) {
        Cell::Tile(x) if w != t => costs.step(b, w, x),
        Cell::Tile(_) => STEP,
        _ => 1,
    };
    let h = |t: usize, b: usize| costs.lower_bound(t, b, target);
    let rise = STEP + AWAY + 2 * STEP + 2;
    let found = search.walk(g, &open, at, &blanks, target, step, h, rise);
    if let Some(walk) = found {
        return follow(work, g, &walk);
    }
    let part = OpenCells::new(
        work.board.rows(),
        work.board.cols(),
        (0..g.len())
            .filter(|&u| open[u])
            .map(|u| g.cell(u))
            .collect(),
    );
    // The exact mover needs a connected graph: the open cells are not always one piece
    // while thawed cells are refilled.
    if part.components().1 != 1 {
        return Err(Stuck::Blocked(Blocked::CannotReach {
            tile,
            vertex: target,
        }));
    }
    let local = part.vertex(g.cell(target)).expect("the target is open");
    move_tile(work, &part, tile, local)
}

/// The bounding box of the cells still to fill, in board rows and columns (inclusive), and
/// the sides the peel moves towards (where the goal's blanks are).
#[derive(Debug, Clone, Copy)]
struct Bounds {
    r0: usize,
    r1: usize,
    c0: usize,
    c1: usize,
    down: bool,
    right: bool,
}

/// A line to fill next: a row (else a column) of the box, from its start (else its end).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Line {
    row: bool,
    forward: bool,
}

impl Bounds {
    /// The box of `g`'s cells; rows are peeled from the top when the goal's blanks lie in the
    /// lower half (else from the bottom), columns from the left when they lie in the right
    /// half (else from the right). `None` for an empty region. `O(V)`.
    fn of(g: &OpenCells, goal: &[Cell]) -> Option<Bounds> {
        let cols = g.board_cols();
        let rows = g.cells().iter().map(|&c| c / cols);
        let cs = g.cells().iter().map(|&c| c % cols);
        let (r0, r1) = (rows.clone().min()?, rows.max()?);
        let (c0, c1) = (cs.clone().min()?, cs.max()?);
        let blanks: Vec<usize> = (0..g.len())
            .filter(|&v| goal[v] == Cell::Blank)
            .map(|v| g.cell(v))
            .collect();
        // Twice the blanks' mean row and column (the box's far side when there are none).
        let twice = |f: &dyn Fn(usize) -> usize, far: usize| {
            if blanks.is_empty() {
                2 * far
            } else {
                2 * blanks.iter().map(|&c| f(c)).sum::<usize>() / blanks.len()
            }
        };
        Some(Bounds {
            r0,
            r1,
            c0,
            c1,
            down: twice(&|c| c / cols, r1) >= r0 + r1,
            right: twice(&|c| c % cols, c1) >= c0 + c1,
        })
    }

    fn rows(&self) -> usize {
        self.r1 - self.r0 + 1
    }

    fn width(&self) -> usize {
        self.c1 - self.c0 + 1
    }

    /// True once a 2×2 box (or a smaller one) is left.
    fn last(&self) -> bool {
        self.rows() <= 2 && self.width() <= 2
    }

    /// The lines that may come next: rows only while more than two are left, columns
    /// likewise, each either way.
    fn options(&self) -> Vec<Line> {
        let mut out = Vec::with_capacity(4);
        for row in [true, false] {
            if (row && self.rows() > 2) || (!row && self.width() > 2) {
                for forward in [true, false] {
                    out.push(Line { row, forward });
                }
            }
        }
        out
    }

    /// The cells of `line` (walls skipped), and the box without it.
    fn take(&self, g: &OpenCells, line: Line) -> (Vec<usize>, Bounds) {
        let cols = g.board_cols();
        let at = |r: usize, c: usize| g.vertex(r * cols + c);
        let mut rest = *self;
        let cells = if line.row {
            let r = if self.down { self.r0 } else { self.r1 };
            if self.down {
                rest.r0 += 1;
            } else {
                rest.r1 -= 1;
            }
            let ahead = self.right == line.forward;
            (0..self.width())
                .filter_map(|k| at(r, if ahead { self.c0 + k } else { self.c1 - k }))
                .collect()
        } else {
            let c = if self.right { self.c0 } else { self.c1 };
            if self.right {
                rest.c0 += 1;
            } else {
                rest.c1 -= 1;
            }
            let ahead = self.down == line.forward;
            (0..self.rows())
                .filter_map(|k| at(if ahead { self.r0 + k } else { self.r1 - k }, c))
                .collect()
        };
        (cells, rest)
    }

    /// The cells of the box, row by row.
    fn cells(&self, g: &OpenCells) -> Vec<usize> {
        let cols = g.board_cols();
        (self.r0..=self.r1)
            .flat_map(|r| (self.c0..=self.c1).map(move |c| r * cols + c))
            .filter_map(|c| g.vertex(c))
            .collect()
    }
}

/// One bit of a seeded sequence (splitmix64), for [`PeelOrder::Mixed`].
fn coin(state: &mut u64) -> bool {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    (z ^ (z >> 31)) & 1 == 1
}

impl PeelOrder {
    /// The next line of a box of `rows × width` cells (not both 2 or less); `None` for
    /// [`PeelOrder::Greedy`], which chooses by trying.
    fn next(self, rows: usize, width: usize, state: &mut u64) -> Option<Line> {
        let (row, forward) = match self {
            PeelOrder::Longer => (rows >= width, true),
            PeelOrder::RowsFirst => (rows > 2, true),
            PeelOrder::ColumnsFirst => (width <= 2, true),
            PeelOrder::Mixed(_) => {
                let row = if rows <= 2 {
                    false
                } else {
                    width <= 2 || coin(state)
                };
                (row, coin(state))
            }
            PeelOrder::Greedy => return None,
        };
        Some(Line { row, forward })
    }
}

/// The region's cells as lines to fill in turn (see the module documentation) in a fixed
/// `order` (for [`PeelOrder::Greedy`], as [`PeelOrder::Longer`]); the last line is the 2×2
/// box left. Walls are skipped. `O(box)`.
#[cfg(test)]
fn line_order(g: &OpenCells, goal: &[Cell], order: PeelOrder) -> Vec<Vec<usize>> {
    let Some(mut b) = Bounds::of(g, goal) else {
        return Vec::new();
    };
    let mut state = match order {
        PeelOrder::Mixed(seed) => seed,
        _ => 0,
    };
    let mut lines = Vec::new();
    while !b.last() {
        let line = order
            .next(b.rows(), b.width(), &mut state)
            .or_else(|| PeelOrder::Longer.next(b.rows(), b.width(), &mut state))
            .expect("fixed orders always name a line");
        let (cells, rest) = b.take(g, line);
        lines.push(cells);
        b = rest;
    }
    lines.push(b.cells(g));
    lines
}

/// True when freezing `v` leaves a dead-end corridor of open cells, one with a tile's goal
/// on it, at least as long as the blanks are many: its tip can then no longer be filled (a
/// tile reaches the tip of a corridor of `k` cells only with `k + 1` blanks in it).
/// `O(corridor)`.
fn traps(g: &OpenCells, frozen: &[bool], goal: &[Cell], v: usize, holes: usize) -> bool {
    let open = |u: usize| u != v && !frozen[u];
    let degree = |u: usize| g.neighbors(u).filter(|&w| open(w)).count();
    g.neighbors(v).filter(|&w| open(w)).any(|w| {
        if degree(w) > 2 {
            return false;
        }
        // Walk both ways along cells of degree ≤ 2 from w.
        let mut len = 1;
        let mut tip = degree(w) <= 1;
        let mut tile = matches!(goal[w], Cell::Tile(_));
        for first in g.neighbors(w).filter(|&u| open(u)) {
            let (mut prev, mut at) = (w, first);
            loop {
                let d = degree(at);
                if d > 2 {
                    break;
                }
                len += 1;
                tile |= matches!(goal[at], Cell::Tile(_));
                if d <= 1 {
                    tip = true;
                    break;
                }
                let Some(next) = g.neighbors(at).find(|&u| open(u) && u != prev) else {
                    break;
                };
                if next == w {
                    break;
                }
                (prev, at) = (at, next);
            }
        }
        tip && tile && len >= holes
    })
}

/// How far from a cell that cannot be filled frozen cells are thawed to let its tile in.
const THAW_RADIUS: usize = 2;

/// What a cell [`PeelOrder::Greedy`] leaves unfilled counts as, in moves: far more than the
/// exchange that finishes it (70–100 moves), since the open cells it holds on to split the
/// lines after it. On eight walled 16×16 boards (one run each): 20 → 66 706 moves in all, 80
/// → 61 876, 300 and above → 56 980.
pub const LEFT_COST: usize = 400;

/// The most moves a cell a passage filled as a shift register may cost
/// ([`Filler::fill_passage`]); dearer, it is left to the exchanges (70–100 moves a cell).
pub const PASSAGE_COST: usize = 60;

/// The state of one exact placement pass over a region.
struct Filler<'a> {
    g: &'a OpenCells,
    goal: &'a [Cell],
    holes: usize,
    search: PairSearch,
    costs: Costs,
    frozen: Vec<bool>,
    /// When each frozen cell was frozen: thawed cells are refilled in this order.
    rank: Vec<usize>,
    clock: usize,
}

impl Filler<'_> {
    fn freeze(&mut self, v: usize) {
        self.frozen[v] = true;
        self.rank[v] = self.clock;
        self.clock += 1;
    }

    /// Fills what it can of `line`, in rounds until one places nothing; returns how many of
    /// its tiles' cells are left open.
    ///
    /// # Errors
    /// [`Stuck::TimeLimit`] past the work's deadline (the last placement taken back).
    fn fill(&mut self, work: &mut Work, line: &[usize]) -> Result<usize, Stuck> {
        let (g, goal) = (self.g, self.goal);
        loop {
            let mut placed = 0;
            for &v in line {
                let Cell::Tile(t) = goal[v] else { continue };
                if self.frozen[v]
                    || !still_connected(g, &self.frozen, v)
                    || traps(g, &self.frozen, goal, v, self.holes)
                {
                    continue;
                }
                let mark = work.mark();
                match place(work, g, &mut self.search, &self.costs, &self.frozen, t, v) {
                    Ok(()) => {
                        self.freeze(v);
                        placed += 1;
                    }
                    Err(Stuck::TimeLimit) => {
                        work.undo_since(mark);
                        return Err(Stuck::TimeLimit);
                    }
                    Err(_) => {
                        work.undo_since(mark);
                        if self.place_thawing(work, t, v) {
                            placed += 1;
                        }
                    }
                }
            }
            if placed == 0 {
                let mut any = false;
                for &v in line {
                    if !self.frozen[v] && matches!(goal[v], Cell::Tile(_)) {
                        any |= self.fill_passage(work, v)?;
                    }
                }
                if !any {
                    break;
                }
            }
        }
        Ok(line
            .iter()
            .filter(|&&v| !self.frozen[v] && matches!(goal[v], Cell::Tile(_)))
            .count())
    }

    /// The passage through `v`: the open cells of at most two open neighbours reached from
    /// `v` through such cells, in order, with the open cells beyond its two ends (`j1` next
    /// to the first, `j2` next to the last), each of three open neighbours or more; `None`
    /// when `v` has more, the run ends in a dead end or closes on itself, or a cell of it is
    /// a goal blank. `O(passage)`.
    fn passage(&self, v: usize) -> Option<(Vec<usize>, usize, usize)> {
        let g = self.g;
        let open = |u: usize| !self.frozen[u];
        let degree = |u: usize| g.neighbors(u).filter(|&w| open(w)).count();
        if degree(v) != 2 {
            return None;
        }
        let mut sides = Vec::with_capacity(2);
        for first in g.neighbors(v).filter(|&w| open(w)) {
            let (mut prev, mut at) = (v, first);
            let mut run = Vec::new();
            loop {
                match degree(at) {
                    2 => {}
                    d if d > 2 => break,
                    _ => return None,
                }
                if at == v {
                    return None;
                }
                run.push(at);
                let next = g.neighbors(at).find(|&u| open(u) && u != prev)?;
                (prev, at) = (at, next);
            }
            sides.push((run, at));
        }
        let [(left, j1), (right, j2)] = <[_; 2]>::try_from(sides).ok()?;
        if j1 == j2 {
            return None;
        }
        let mut path: Vec<usize> = left.into_iter().rev().collect();
        path.push(v);
        path.extend(right);
        path.iter()
            .all(|&u| matches!(self.goal[u], Cell::Tile(_)))
            .then_some((path, j1, j2))
    }

    /// Fills the passage through `v` (see [`passage`](Self::passage)) as a shift register
    /// while both its ends are open: a tile is brought to `j2`, a blank to `j1` (around the
    /// passage), the blank walks the passage, each tile in it shifting one cell towards `j1`
    /// (the one at its first cell leaving it), and the tile steps in at the last cell. Its
    /// goal tiles pushed first to last, after as many other tiles as it takes for them all to
    /// have left it, fill it in order; then it is frozen. Kept when it costs at most
    /// [`PASSAGE_COST`] moves a cell and leaves the open cells connected; else every move is
    /// taken back. A freeze cell by cell could not do it: the first frozen cell of a passage
    /// of `k` cells leaves a dead end of `k − 1`, which `k` blanks are needed to fill.
    ///
    /// # Errors
    /// [`Stuck::TimeLimit`] past the work's deadline (its moves taken back).
    fn fill_passage(&mut self, work: &mut Work, v: usize) -> Result<bool, Stuck> {
        let Some((path, j1, j2)) = self.passage(v) else {
            return Ok(false);
        };
        let g = self.g;
        let k = path.len();
        let targets: Vec<TileId> = path
            .iter()
            .map(|&u| match self.goal[u] {
                Cell::Tile(t) => t,
                _ => unreachable!("passage() keeps goal tiles only"),
            })
            .collect();
        let mut walled = self.frozen.clone();
        for &u in &path {
            walled[u] = true;
        }
        // Pushes of other tiles first, until no goal tile of the passage is still in it when
        // its turn comes (the tile at position j leaves at push j).
        let at = |work: &Work, t: TileId| {
            work.board
                .position(t)
                .and_then(|c| g.vertex(c))
                .and_then(|u| path.iter().position(|&p| p == u))
        };
        let flush = targets
            .iter()
            .enumerate()
            .filter_map(|(i, &t)| at(work, t).map(|j| (j + 1).saturating_sub(i)))
            .max()
            .unwrap_or(0);
        let mark = work.mark();
        let mut ok = true;
        for step in 0..flush + k {
            let tile = if step < flush {
                self.junk_near(work, &walled, &targets, j2)
            } else {
                Some(targets[step - flush])
            };
            let done = tile.is_some_and(|t| {
                at(work, t).is_none() && self.conveyor_step(work, &walled, &path, j1, j2, t)
            });
            if !done || work.past_deadline() {
                ok = false;
                break;
            }
        }
        let filled = ok
            && path
                .iter()
                .zip(&targets)
                .all(|(&u, &t)| work.board.cell(g.cell(u)) == Cell::Tile(t));
        // The passage is walled already, so this asks whether the rest is one piece.
        let connected = filled && still_connected(g, &walled, path[0]);
        if !connected || work.moves.len() - mark > PASSAGE_COST * k {
            let late = work.past_deadline();
            work.undo_since(mark);
            return if late {
                Err(Stuck::TimeLimit)
            } else {
                Ok(false)
            };
        }
        for &u in &path {
            self.freeze(u);
        }
        Ok(true)
    }

    /// A tile that is not one of `targets` and not in a walled cell, nearest to `to` over the
    /// open cells.
    fn junk_near(
        &self,
        work: &Work,
        walled: &[bool],
        targets: &[TileId],
        to: usize,
    ) -> Option<TileId> {
        let g = self.g;
        let d = g.distances(to, |u| !walled[u]);
        (0..g.len())
            .filter(|&u| d[u] != usize::MAX)
            .filter_map(|u| match work.board.cell(g.cell(u)) {
                Cell::Tile(t) if !targets.contains(&t) => Some((d[u], t)),
                _ => None,
            })
            .min()
            .map(|(_, t)| t)
    }

    /// One push of the shift register of [`fill_passage`](Self::fill_passage): `tile` to `j2`,
    /// a blank to `j1` without crossing the passage or `j2`, the blank along the passage, and
    /// `tile` into its last cell. False (moves kept; the caller takes them back) where a step
    /// cannot be made.
    fn conveyor_step(
        &mut self,
        work: &mut Work,
        walled: &[bool],
        path: &[usize],
        j1: usize,
        j2: usize,
        tile: TileId,
    ) -> bool {
        let g = self.g;
        if place(work, g, &mut self.search, &self.costs, walled, tile, j2).is_err() {
            return false;
        }
        // A blank to j1 over the open cells but j2.
        let free = |u: usize| !walled[u] && u != j2;
        let d = g.distances(j1, free);
        let Some(mut b) = (0..g.len())
            .filter(|&u| d[u] != usize::MAX && work.board.cell(g.cell(u)) == Cell::Blank)
            .min_by_key(|&u| d[u])
        else {
            return false;
        };
        while b != j1 {
            let Some(next) = g.neighbors(b).find(|&u| free(u) && d[u] + 1 == d[b]) else {
                return false;
            };
            if work.board.cell(g.cell(next)) != Cell::Blank
                && work.slide(g.cell(next), g.cell(b)).is_err()
            {
                return false;
            }
            b = next;
        }
        let mut prev = j1;
        for &u in path {
            if work.board.cell(g.cell(u)) != Cell::Blank
                && work.slide(g.cell(u), g.cell(prev)).is_err()
            {
                return false;
            }
            prev = u;
        }
        work.slide(g.cell(j2), g.cell(prev)).is_ok()
    }

    /// Fills `v` with `tile` after thawing the frozen cells within [`THAW_RADIUS`] of it,
    /// then fills the thawed cells again in the order they were first filled; true when all
    /// of it worked (else every move is taken back and the frozen cells are as they were).
    fn place_thawing(&mut self, work: &mut Work, tile: TileId, v: usize) -> bool {
        let g = self.g;
        let near = g.distances(v, |_| true);
        let mut thawed: Vec<usize> = (0..g.len())
            .filter(|&u| self.frozen[u] && near[u] <= THAW_RADIUS)
            .collect();
        if thawed.is_empty() {
            return false;
        }
        thawed.sort_by_key(|&u| self.rank[u]);
        let mark = work.mark();
        for &u in &thawed {
            self.frozen[u] = false;
        }
        let (search, costs) = (&mut self.search, &self.costs);
        let mut ok = place(work, g, search, costs, &self.frozen, tile, v).is_ok();
        if ok {
            self.frozen[v] = true;
            for &u in &thawed {
                let Cell::Tile(t) = self.goal[u] else {
                    continue;
                };
                if !still_connected(g, &self.frozen, u)
                    || place(work, g, search, costs, &self.frozen, t, u).is_err()
                {
                    ok = false;
                    break;
                }
                self.frozen[u] = true;
            }
        }
        if ok {
            self.frozen[v] = false;
            self.freeze(v);
        } else {
            work.undo_since(mark);
            self.frozen[v] = false;
            for &u in &thawed {
                self.frozen[u] = true;
            }
        }
        ok
    }

    /// Tries every line that may come next from box `b` and returns the cheapest (moves, a
    /// cell left counted as [`LEFT_COST`]), everything taken back.
    fn cheapest_line(&mut self, work: &mut Work, b: &Bounds) -> Result<Line, Stuck> {
        let mut best: Option<(usize, Line)> = None;
        for line in b.options() {
            let (cells, _) = b.take(self.g, line);
            let mark = work.mark();
            let saved = (self.frozen.clone(), self.rank.clone(), self.clock);
            let left = self.fill(work, &cells);
            let cost = work.moves.len() - mark + LEFT_COST * left.as_ref().copied().unwrap_or(0);
            work.undo_since(mark);
            (self.frozen, self.rank, self.clock) = saved;
            left?;
            if best.is_none_or(|(c, _)| cost < c) {
                best = Some((cost, line));
            }
        }
        Ok(best.expect("a box larger than 2×2 has a line to take").1)
    }
}

/// Runs the exact placement pass on region `g` (at most [`MAX_CELLS`] vertices) towards
/// `goal` (contents by vertex), its lines in `order`, and returns which vertices it froze,
/// each holding its goal tile. Goal blanks are left open. Moves are recorded with
/// [`Phase::Serial`]; the pass stops at the work's deadline.
///
/// # Complexity
/// Per placement one search of `O(n²)` states at most (`n` open cells), usually far fewer:
/// it stops at the first state with the tile home; `O(n)` per cell and round for the
/// connectivity check; five times as much with [`PeelOrder::Greedy`].
pub fn settle(work: &mut Work, g: &OpenCells, goal: &[Cell], order: PeelOrder) -> Vec<bool> {
    let n = g.len();
    let mut filler = Filler {
        g,
        goal,
        holes: (0..n)
            .filter(|&v| work.board.cell(g.cell(v)) == Cell::Blank)
            .count(),
        search: PairSearch::new(n),
        costs: Costs::new(g, goal),
        frozen: vec![false; n],
        rank: vec![usize::MAX; n],
        clock: 0,
    };
    let phase = work.phase;
    work.phase = Phase::Serial;
    let _ = run_lines(&mut filler, work, order);
    work.phase = phase;
    filler.frozen
}

/// Fills the region line by line in `order` (see [`settle`]).
fn run_lines(filler: &mut Filler<'_>, work: &mut Work, order: PeelOrder) -> Result<(), Stuck> {
    let Some(mut b) = Bounds::of(filler.g, filler.goal) else {
        return Ok(());
    };
    let mut state = match order {
        PeelOrder::Mixed(seed) => seed,
        _ => 0,
    };
    while !b.last() {
        let line = match order.next(b.rows(), b.width(), &mut state) {
            Some(line) => line,
            None => filler.cheapest_line(work, &b)?,
        };
        let (cells, rest) = b.take(filler.g, line);
        filler.fill(work, &cells)?;
        b = rest;
    }
    filler.fill(work, &b.cells(filler.g))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::{instance_rng, random_walk, random_walls, solved};

    /// A walled board as `sbp gen` draws one: random walls, a random walk from the goal.
    fn board(
        rows: usize,
        cols: usize,
        blanks: usize,
        seed: u64,
    ) -> (crate::puzzle::Puzzle, OpenCells) {
        let mut rng = instance_rng(seed, &[rows as u64, cols as u64]);
        let walls = random_walls(rows, cols, rows * cols / 10, &mut rng);
        let mut p = solved(rows, cols, blanks, &walls);
        random_walk(&mut p.start, 50 * rows * cols, &mut rng);
        let g = OpenCells::of_open(&p.goal);
        (p, g)
    }

    #[test]
    fn every_order_lists_every_open_cell_once() {
        for seed in 0..6 {
            let (p, g) = board(7 + seed as usize, 12 - seed as usize, 2, seed);
            let goal: Vec<Cell> = g.cells().iter().map(|&c| p.goal.cell(c)).collect();
            for order in PeelOrder::ALL
                .into_iter()
                .chain([PeelOrder::Mixed(seed), PeelOrder::Greedy])
            {
                let mut seen = vec![0; g.len()];
                for v in line_order(&g, &goal, order).into_iter().flatten() {
                    seen[v] += 1;
                }
                assert!(seen.iter().all(|&k| k == 1), "{order:?}: {seen:?}");
            }
        }
    }

    #[test]
    fn frozen_cells_hold_their_tiles_and_the_rest_stays_connected() {
        for seed in 0..6 {
            let (p, g) = board(12, 12, 1 + seed as usize % 2, seed);
            let goal: Vec<Cell> = g.cells().iter().map(|&c| p.goal.cell(c)).collect();
            let order = [PeelOrder::Mixed(seed), PeelOrder::Greedy][seed as usize % 2];
            let mut work = Work::new(p.start.clone(), Phase::Transport);
            let frozen = settle(&mut work, &g, &goal, order);
            let placed = frozen.iter().filter(|&&f| f).count();
            // Measured 57–91 of 130 on these six boards: a guard against a pass that stalls.
            assert!(placed >= g.len() / 3, "only {placed} of {}", g.len());
            for v in (0..g.len()).filter(|&v| frozen[v]) {
                assert_eq!(work.board.cell(g.cell(v)), goal[v]);
            }
            let open: Vec<usize> = (0..g.len())
                .filter(|&v| !frozen[v])
                .map(|v| g.cell(v))
                .collect();
            let part = OpenCells::new(12, 12, open);
            assert_eq!(part.components().1, 1);
            // The moves made replay from the start to the board the pass left.
            let moves: Vec<_> = work.moves.iter().map(|&(m, _)| m).collect();
            assert_eq!(p.start.replay(&moves).unwrap(), work.board);
        }
    }

    /// A 5×5 board whose top row and side cells form one passage between (2,0) and (2,4)
    /// (walls at (1,1)–(1,3)): filled as a shift register, the passage holds its goal tiles
    /// and is frozen, the rest stays connected and the moves replay; or, when that would cost
    /// too much, nothing moved. Some of the scrambles must succeed.
    #[test]
    fn a_passage_fills_as_a_shift_register_or_not_at_all() {
        let (rows, cols) = (5, 5);
        let mut successes = 0;
        for seed in 0..12 {
            let mut rng = instance_rng(seed, &[rows as u64, cols as u64]);
            let mut p = solved(rows, cols, 2, &[6, 7, 8]);
            random_walk(&mut p.start, 2000, &mut rng);
            let g = OpenCells::of_open(&p.goal);
            let goal: Vec<Cell> = g.cells().iter().map(|&c| p.goal.cell(c)).collect();
            let n = g.len();
            let mut filler = Filler {
                g: &g,
                goal: &goal,
                holes: 2,
                search: PairSearch::new(n),
                costs: Costs::new(&g, &goal),
                frozen: vec![false; n],
                rank: vec![usize::MAX; n],
                clock: 0,
            };
            let mut work = Work::new(p.start.clone(), Phase::Serial);
            let v = g.vertex(2).expect("(0,2) is open");
            let (path, j1, j2) = filler.passage(v).expect("a passage through (0,2)");
            assert_eq!(path.len(), 7);
            assert_eq!((g.cell(j1), g.cell(j2)), (10, 14));
            if filler.fill_passage(&mut work, v).unwrap() {
                successes += 1;
                for &u in &path {
                    assert!(filler.frozen[u]);
                    assert_eq!(work.board.cell(g.cell(u)), goal[u]);
                }
                assert!(work.moves.len() <= PASSAGE_COST * path.len());
                let open: Vec<usize> = (0..n)
                    .filter(|&u| !filler.frozen[u])
                    .map(|u| g.cell(u))
                    .collect();
                assert_eq!(OpenCells::new(rows, cols, open).components().1, 1);
            } else {
                assert!(work.moves.is_empty());
                assert!(filler.frozen.iter().all(|&f| !f));
            }
            let moves: Vec<_> = work.moves.iter().map(|&(m, _)| m).collect();
            assert_eq!(p.start.replay(&moves).unwrap(), work.board);
        }
        assert!(
            successes >= 6,
            "only {successes} of 12 scrambles filled the passage"
        );
    }
}
