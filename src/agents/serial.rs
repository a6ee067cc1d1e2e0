//! The complete planner: a field-guided serialization of the tiles (README, "How the
//! puzzle solver works"; the discrete analogue of the paper's two-object passage condition, §7).
//!
//! The open rectangle is shrunk one line at a time (the top row while the region is at least as
//! tall as wide, else the left column) until a 2×3, 3×2 or 2×2 remainder is left. Each tile of
//! a line is the leader in turn: it follows its purpose field (a DHPF on the unfrozen cells,
//! its target as the sink, with the conflict-resolving weight raising the cost of occupied
//! cells), and before each of its steps a blank is routed by the blank's own DHPF to the cell
//! the leader needs, around the leader. Finished tiles are frozen: they become walls of every
//! later field. The last two tiles of a line, which cannot be placed one after the other
//! (the corner trap), are brought into the 3×2 block at the end of the line and placed
//! together by exhaustive search of that block; the remainder is searched exhaustively too.
//!
//! Why it cannot get stuck: while a line is being filled the unfrozen cells are a rectangle at
//! least two cells deep below the line plus the unfinished part of the line, a 2-connected
//! graph as long as at least two cells of the line are unfinished, so removing the leader's
//! cell never cuts a blank off from the cell the leader needs.

use std::cell::RefCell;

use ahash::AHashMap;

use crate::puzzle::geometry::Rect;
use crate::puzzle::geometry::manhattan;
use crate::puzzle::search::{SearchOutcome, bfs_within};
use crate::puzzle::{Board, Cell, Move, TileId};

use crate::cell_field::{
    CostModel, Downhill, FieldCount, MEMO_CELLS, window_descent, window_field,
};
use crate::solution::{Phase, SerialError};

/// Longest reach of one leg of a leader or a blank: its field lives on the box from where it
/// is towards where it goes, at most `LEG × LEG` cells (plus a margin of one for blanks), so
/// that every field of a solve is small enough to be recalled by content.
pub const LEG: usize = 5;

/// One line of the freezing order: its cells from the first to the corner, the offset of the
/// cell one step inward (`cols` for a row, 1 for a column), and the region it is cut from.
#[derive(Debug, Clone)]
pub struct Line {
    /// Cells in placement order.
    pub cells: Vec<usize>,
    /// Offset from a line cell to the cell inward of it.
    pub inner: usize,
    /// The unfrozen rectangle while this line is filled.
    pub region: Rect,
}

/// The lines to freeze in order and the final rectangle for exhaustive search. `O(cells)`.
pub fn freeze_plan(mut region: Rect, board_cols: usize) -> (Vec<Line>, Rect) {
    let mut lines = Vec::new();
    while !matches!((region.rows, region.cols), (2 | 3, 2) | (2, 3)) {
        if region.rows >= region.cols {
            let cells = (0..region.cols)
                .map(|c| region.r0 * board_cols + region.c0 + c)
                .collect();
            lines.push(Line {
                cells,
                inner: board_cols,
                region,
            });
            region.r0 += 1;
            region.rows -= 1;
        } else {
            let cells = (0..region.rows)
                .map(|r| (region.r0 + r) * board_cols + region.c0)
                .collect();
            lines.push(Line {
                cells,
                inner: 1,
                region,
            });
            region.c0 += 1;
            region.cols -= 1;
        }
    }
    (lines, region)
}

/// Every cell of `region` in the order serialization finishes them.
pub fn freeze_order(region: Rect, board_cols: usize) -> Vec<usize> {
    let (lines, last) = freeze_plan(region, board_cols);
    let mut order: Vec<usize> = lines.into_iter().flat_map(|l| l.cells).collect();
    order.extend(last.cells(board_cols));
    order
}

/// Where serialization puts its moves: kept in [`Serial::moves`], or handed on as made.
type Emit<'a> = Option<&'a mut dyn FnMut(Move, Phase)>;

const NO_SLOT: u32 = u32::MAX;

/// The working state of serialization.
pub struct Serial<'a> {
    /// The current board.
    pub board: Board,
    /// Cells no tile may enter: walls, frozen cells and temporarily held ones.
    fixed: Vec<bool>,
    /// Weight of the conflict-resolving field.
    crf_weight: f64,
    /// The blank cells of the board, in no order, and each cell's index in that list.
    blanks: Vec<usize>,
    blank_slot: Vec<u32>,
    /// The rectangle being solved.
    region: Rect,
    /// Moves made so far, each with the part that made it (unless they are handed on).
    pub moves: Vec<(Move, Phase)>,
    emit: Emit<'a>,
    /// Number of fields solved.
    pub fields: usize,
    /// Number of fields recalled from an identical earlier window instead of solved.
    pub recalled: usize,
    /// Stop (with [`SerialError::TimeLimit`]) when this instant passes; checked per line.
    pub deadline: Option<std::time::Instant>,
}

impl<'a> Serial<'a> {
    /// Starts from `board`; cells outside `region` and walls are fixed. Moves are kept in
    /// [`moves`](Self::moves).
    pub fn new(board: Board, region: Rect, crf_weight: f64) -> Serial<'a> {
        let cols = board.cols();
        let fixed = (0..board.cells().len())
            .map(|c| !region.contains(c, cols) || board.cell(c) == Cell::Wall)
            .collect();
        let blanks = board.blanks();
        let mut blank_slot = vec![NO_SLOT; board.cells().len()];
        for (k, &b) in blanks.iter().enumerate() {
            blank_slot[b] = k as u32;
        }
        Serial {
            board,
            fixed,
            crf_weight,
            blanks,
            blank_slot,
            region,
            moves: Vec::new(),
            emit: None,
            fields: 0,
            recalled: 0,
            deadline: None,
        }
    }

    /// As [`new`](Self::new), but every move is handed to `emit` as it is made instead of kept.
    pub fn streaming(
        board: Board,
        region: Rect,
        crf_weight: f64,
        emit: &'a mut dyn FnMut(Move, Phase),
    ) -> Serial<'a> {
        let mut s = Serial::new(board, region, crf_weight);
        s.emit = Some(emit);
        s
    }

    fn cols(&self) -> usize {
        self.board.cols()
    }

    fn free(&self, cell: usize) -> bool {
        !self.fixed[cell]
    }

    fn record(&mut self, mv: Move, phase: Phase) {
        match self.emit.as_mut() {
            Some(emit) => emit(mv, phase),
            None => self.moves.push((mv, phase)),
        }
    }

    fn slide_as(&mut self, from: usize, to: usize, phase: Phase) {
        let mv = self
            .board
            .slide(from, to)
            .expect("serialization only slides tiles into adjacent blanks");
        let k = self.blank_slot[to];
        self.blanks[k as usize] = from;
        self.blank_slot[from] = k;
        self.blank_slot[to] = NO_SLOT;
        self.record(mv, phase);
    }

    fn slide(&mut self, from: usize, to: usize) {
        self.slide_as(from, to, Phase::Serial);
    }

    fn count(&mut self, c: FieldCount) {
        self.fields += c.solved;
        self.recalled += c.recalled;
    }

    /// Solves the board to `goal` (whose blanks must lie at the end of the freezing order, see
    /// [`normalized_goal`]).
    ///
    /// # Errors
    /// See [`SerialError`]; only an unsolvable board reaches the final one.
    pub fn solve(&mut self, goal: &Board, region: Rect) -> Result<(), SerialError> {
        self.region = region;
        let (lines, last) = freeze_plan(region, self.cols());
        for line in &lines {
            if self
                .deadline
                .is_some_and(|d| std::time::Instant::now() >= d)
            {
                return Err(SerialError::TimeLimit);
            }
            self.fill_line(line, goal)?;
        }
        let want: Vec<Want> = last
            .cells(self.cols())
            .iter()
            .map(|&c| match goal.cell(c) {
                Cell::Tile(t) => Want::Tile(t),
                _ => Want::Blank,
            })
            .collect();
        self.search_block(last, &want)
    }

    /// Places the goal contents of one line and freezes it.
    fn fill_line(&mut self, line: &Line, goal: &Board) -> Result<(), SerialError> {
        self.region = line.region;
        let m = line.cells.len();
        let tiles: Vec<(usize, TileId)> = line
            .cells
            .iter()
            .map_while(|&c| match goal.cell(c) {
                Cell::Tile(t) => Some((c, t)),
                _ => None,
            })
            .collect();
        let k = tiles.len();
        let direct = if k == m { m - 2 } else { k };
        for &(cell, tile) in &tiles[..direct] {
            self.place(tile, cell)?;
            self.fixed[cell] = true;
        }
        if k == m {
            self.place_pair(line, tiles[m - 2].1, tiles[m - 1].1)?;
        } else {
            // The goal has blanks at the end of this line: route one into each, corner first.
            for &cell in line.cells[k..].iter().rev() {
                self.bring_blank(cell, None)?;
                self.fixed[cell] = true;
            }
        }
        Ok(())
    }

    /// Routes `tile` to `target` along its purpose field, one leg at a time; a blank is brought
    /// to each next cell first. The target must not be a dead end of the unfrozen cells.
    fn place(&mut self, tile: TileId, target: usize) -> Result<(), SerialError> {
        let mut at = self.board.position(tile).expect("tile on board");
        while at != target {
            let field = self
                .leader_field(at, target)
                .ok_or(SerialError::NoPath(tile))?;
            while at != field.sink() {
                let (next, route) = self
                    .cheapest_step(&field, at)
                    .ok_or(SerialError::NoPath(tile))?;
                match route {
                    Some(path) => self.follow_blank_path(&path),
                    None => self.bring_blank(next, Some(at))?,
                }
                self.slide(at, next);
                at = next;
            }
        }
        Ok(())
    }

    /// The leader's next cell: of the cells its field's flow goes to from `at` (every one
    /// descends, so the leg ends at the sink whichever is taken), the one a blank opens in the
    /// fewest moves, the largest flow among equals; with the blank's route to it when known.
    fn cheapest_step(
        &mut self,
        field: &Downhill,
        at: usize,
    ) -> Option<(usize, Option<Vec<usize>>)> {
        let mut best: Option<(usize, usize, Option<Vec<usize>>)> = None;
        for next in field.downhill(at) {
            let (cost, route) = self.opening_cost(next, at);
            if best.as_ref().is_none_or(|b| cost < b.0) {
                best = Some((cost, next, route));
            }
            if cost == 0 {
                break;
            }
        }
        best.map(|(_, next, route)| (next, route))
    }

    /// Moves a blank needs to open `cell` without passing `leader`, and its route: the tiles on
    /// the nearest blank's field path when that is small, else the Manhattan distance.
    fn opening_cost(&mut self, cell: usize, leader: usize) -> (usize, Option<Vec<usize>>) {
        if self.board.cell(cell) == Cell::Blank {
            return (0, None);
        }
        let cols = self.cols();
        let Some(blank) = self.nearest_blank(cell, Some(leader)) else {
            return (usize::MAX, None);
        };
        let near = Rect::around(blank, cell, 1, self.region, cols);
        if near.area() > MEMO_CELLS {
            return (manhattan(blank, cell, cols) + 2, None);
        }
        let board = &self.board;
        let fixed = &self.fixed;
        let mut count = FieldCount::default();
        let path = window_descent(
            near,
            cols,
            |c| !fixed[c] && c != leader,
            |c| board.cell(c) == Cell::Blank,
            CostModel::Blank,
            (blank, cell),
            &mut count,
        );
        self.count(count);
        match path {
            Some(p) => {
                let moves = p[1..]
                    .iter()
                    .filter(|&&c| self.board.cell(c) != Cell::Blank)
                    .count();
                (moves, Some(p))
            }
            None => (manhattan(blank, cell, cols) + 4, None),
        }
    }

    /// The free blank nearest `cell` (Manhattan), other than `avoid`; of several as near, the
    /// one listed first in `blanks`.
    ///
    /// # Complexity
    /// `O(min(d², blanks))` for a nearest blank at distance `d`: rings of growing radius
    /// around `cell` are searched while they hold fewer cells than the blank list, then the
    /// list (a map with a million blanks and a few agents asks this for nearly every cell).
    fn nearest_blank(&self, cell: usize, avoid: Option<usize>) -> Option<usize> {
        let cols = self.cols();
        let rows = self.board.rows();
        let eligible = |b: usize| self.blank_slot[b] != NO_SLOT && self.free(b) && Some(b) != avoid;
        let (r, c) = ((cell / cols) as isize, (cell % cols) as isize);
        let mut checked = 0usize;
        for radius in 0..(rows + cols) as isize {
            if checked >= self.blanks.len() {
                break;
            }
            // The eligible blank of this ring listed first (the list scan's tie-break).
            let mut first: Option<usize> = None;
            for dr in -radius..=radius {
                let dc = radius - dr.abs();
                let y = r + dr;
                if y < 0 || y >= rows as isize {
                    continue;
                }
                for x in [c - dc, c + dc]
                    .into_iter()
                    .take(if dc == 0 { 1 } else { 2 })
                {
                    if x < 0 || x >= cols as isize {
                        continue;
                    }
                    checked += 1;
                    let b = y as usize * cols + x as usize;
                    if eligible(b) && first.is_none_or(|f| self.blank_slot[b] < self.blank_slot[f])
                    {
                        first = Some(b);
                    }
                }
            }
            if first.is_some() {
                return first;
            }
        }
        self.blanks
            .iter()
            .copied()
            .filter(|&b| self.free(b) && Some(b) != avoid)
            .min_by_key(|&b| manhattan(b, cell, cols))
    }

    /// Moves the blank at the head of `path` along it (tiles on the way slide back one cell).
    fn follow_blank_path(&mut self, path: &[usize]) {
        for w in path.windows(2) {
            let (hole, next) = (w[0], w[1]);
            if matches!(self.board.cell(next), Cell::Tile(_)) {
                self.slide(next, hole);
            }
        }
    }

    /// The purpose field of a leader at `at` bound for `target` (with the conflict-resolving
    /// cost) on the box from `at` towards `target`, at most [`LEG`]` × `[`LEG`] cells, its sink
    /// the box cell nearest the target; on the whole bounding box (grown by one, then three,
    /// then the region) when the small box does not connect them.
    fn leader_field(&mut self, at: usize, target: usize) -> Option<Downhill> {
        let cols = self.cols();
        let board = &self.board;
        let fixed = &self.fixed;
        let allowed = |c: usize| !fixed[c];
        let marked = |c: usize| c != at && matches!(board.cell(c), Cell::Tile(_));
        let model = CostModel::Crf(self.crf_weight);
        let mut count = FieldCount::default();
        let mut field = None;
        if let Some((window, waypoint)) = self.leg_box(at, target, LEG, 0) {
            field = window_field(
                window,
                cols,
                allowed,
                marked,
                model,
                (at, waypoint),
                &mut count,
            )
            .filter(|f| f.reaches(at));
        }
        if field.is_none() {
            field = [1, 3]
                .into_iter()
                .map(|m| Rect::around(at, target, m, self.region, cols))
                .chain([self.region])
                .find_map(|w| {
                    window_field(w, cols, allowed, marked, model, (at, target), &mut count)
                        .filter(|f| f.reaches(at))
                });
        }
        self.count(count);
        field
    }

    /// The box from `at` reaching at most `reach − 1` rows and columns towards `target`, grown
    /// by `margin` (clipped to the region), and the free cell of the unmargined box nearest
    /// `target` (its far corner when that is free). `None` when no cell of the box is closer
    /// to `target` than `at`.
    fn leg_box(
        &self,
        at: usize,
        target: usize,
        reach: usize,
        margin: usize,
    ) -> Option<(Rect, usize)> {
        let cols = self.cols();
        let step = |from: usize, to: usize| {
            if to >= from {
                from + (to - from).min(reach - 1)
            } else {
                from - (from - to).min(reach - 1)
            }
        };
        let (r, c) = (at / cols, at % cols);
        let corner = step(r, target / cols) * cols + step(c, target % cols);
        let boxed = Rect::around(at, corner, 0, self.region, cols);
        let waypoint = if self.free(corner) || corner == target {
            corner
        } else {
            boxed
                .cells(cols)
                .into_iter()
                .filter(|&x| self.free(x))
                .min_by_key(|&x| (manhattan(x, target, cols), manhattan(x, corner, cols)))?
        };
        if manhattan(waypoint, target, cols) >= manhattan(at, target, cols) {
            return None;
        }
        Some((
            Rect::around(at, corner, margin, self.region, cols),
            waypoint,
        ))
    }

    /// Makes `cell` blank by routing a blank to it along the blank's own field, one leg at a
    /// time, never through fixed cells or `avoid`. Blanks are tried nearest first.
    fn bring_blank(&mut self, cell: usize, avoid: Option<usize>) -> Result<(), SerialError> {
        if self.board.cell(cell) == Cell::Blank {
            return Ok(());
        }
        if let Some(first) = self.nearest_blank(cell, avoid)
            && self.route_blank(first, cell, avoid)
        {
            return Ok(());
        }
        let cols = self.cols();
        let mut candidates: Vec<usize> = self
            .blanks
            .iter()
            .copied()
            .filter(|&b| self.free(b) && Some(b) != avoid)
            .collect();
        candidates.sort_by_key(|&b| manhattan(b, cell, cols));
        for blank in candidates.into_iter().skip(1) {
            if self.route_blank(blank, cell, avoid) {
                return Ok(());
            }
        }
        Err(SerialError::BlankCutOff(cell))
    }

    /// Routes the blank at `blank` to `cell` leg by leg; false when a leg finds no path (the
    /// moves made so far stay: they are legal, and waste stripping removes any detour).
    fn route_blank(&mut self, mut blank: usize, cell: usize, avoid: Option<usize>) -> bool {
        while blank != cell {
            let Some(path) = self.blank_leg(blank, cell, avoid) else {
                return false;
            };
            self.follow_blank_path(&path);
            blank = *path.last().expect("non-empty path");
        }
        true
    }

    /// One leg of a blank at `blank` bound for `cell`: the descent of the blank's field (blank
    /// cells cheap, since passing another blank costs no move) on the bounding box grown by one
    /// when that is small, else on the box of at most [`LEG`] + 1 rows and columns towards
    /// `cell` (grown by one) to its free cell nearest `cell`; else on larger windows.
    fn blank_leg(&mut self, blank: usize, cell: usize, avoid: Option<usize>) -> Option<Vec<usize>> {
        let cols = self.cols();
        let board = &self.board;
        let fixed = &self.fixed;
        let allowed = |c: usize| !fixed[c] && Some(c) != avoid;
        let marked = |c: usize| board.cell(c) == Cell::Blank;
        let model = CostModel::Blank;
        let mut count = FieldCount::default();
        let near = Rect::around(blank, cell, 1, self.region, cols);
        let mut leg = None;
        if near.area() <= MEMO_CELLS {
            leg = window_descent(
                near,
                cols,
                allowed,
                marked,
                model,
                (blank, cell),
                &mut count,
            );
        } else if let Some((window, waypoint)) = self.leg_box(blank, cell, LEG + 1, 1)
            && Some(waypoint) != avoid
        {
            leg = window_descent(
                window,
                cols,
                allowed,
                marked,
                model,
                (blank, waypoint),
                &mut count,
            );
        }
        if leg.is_none() {
            leg = [1, 3]
                .into_iter()
                .map(|m| Rect::around(blank, cell, m, self.region, cols))
                .chain([self.region])
                .find_map(|w| {
                    window_descent(w, cols, allowed, marked, model, (blank, cell), &mut count)
                });
        }
        self.count(count);
        leg
    }

    /// Places the last two tiles of a line together: `tb` (bound for the corner) is led to the
    /// cell before the corner, `ta` into the 3×2 block at the end of the line, a blank into the
    /// block, and the block is searched exhaustively.
    fn place_pair(&mut self, line: &Line, ta: TileId, tb: TileId) -> Result<(), SerialError> {
        let m = line.cells.len();
        let (a, b) = (line.cells[m - 2], line.cells[m - 1]);
        let cols = self.cols();
        let block_cells = [
            a,
            b,
            a + line.inner,
            b + line.inner,
            a + 2 * line.inner,
            b + 2 * line.inner,
        ];
        let block = Rect::around(a, b + 2 * line.inner, 0, self.region, cols);
        let pos = |s: &Serial, t: TileId| s.board.position(t).expect("tile on board");
        if pos(self, ta) != a || pos(self, tb) != b {
            self.place(tb, a)?;
            self.fixed[a] = true;
            if !block_cells.contains(&pos(self, ta)) {
                self.place(ta, a + line.inner)?;
            }
            let held = pos(self, ta);
            self.fixed[held] = true;
            if !block_cells
                .iter()
                .any(|&c| self.board.cell(c) == Cell::Blank)
            {
                let reached = block_cells[1..]
                    .iter()
                    .any(|&c| c != held && self.bring_blank(c, None).is_ok());
                if !reached {
                    return Err(SerialError::BlankCutOff(b));
                }
            }
            self.fixed[a] = false;
            self.fixed[held] = false;
            let want: Vec<Want> = block
                .cells(cols)
                .iter()
                .map(|&c| match c {
                    c if c == a => Want::Tile(ta),
                    c if c == b => Want::Tile(tb),
                    _ => Want::Any,
                })
                .collect();
            self.search_block(block, &want)?;
        }
        self.fixed[a] = true;
        self.fixed[b] = true;
        Ok(())
    }

    /// Solves a small block exhaustively (breadth-first, shortest) until every cell holds what
    /// `want` asks. Blocks are recalled by their content up to renaming of the tiles, so each
    /// distinct block is searched once per thread.
    ///
    /// # Errors
    /// [`SerialError::BlockUnsolvable`] when no arrangement of the block meets `want`.
    fn search_block(&mut self, block: Rect, want: &[Want]) -> Result<(), SerialError> {
        let cols = self.cols();
        let cells = block.cells(cols);
        let contents: Vec<Cell> = cells.iter().map(|&c| self.board.cell(c)).collect();
        let slides = block_slides(block.rows, block.cols, &contents, want)
            .ok_or(SerialError::BlockUnsolvable)?;
        for (from, to) in slides {
            self.slide_as(cells[from as usize], cells[to as usize], Phase::Search);
        }
        Ok(())
    }
}

/// What a cell of a searched block must hold at the end.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Want {
    /// This tile.
    Tile(TileId),
    /// A blank.
    Blank,
    /// Anything.
    Any,
}

/// A block's content with tiles renamed canonically: a wanted tile by the slot that wants it,
/// the others in order of appearance; and what each slot wants, likewise renamed.
type BlockKey = (u8, u8, [u8; BLOCK_MAX], [u8; BLOCK_MAX]);

/// Most cells of a searched block (the 3×2 corner blocks and the 2×3 remainder have 6).
const BLOCK_MAX: usize = 9;

/// A searched block's solution as slides (from slot, to slot); `None` when it has none.
type BlockSlides = Option<Vec<(u8, u8)>>;

thread_local! {
    static BLOCKS: RefCell<AHashMap<BlockKey, BlockSlides>> = RefCell::new(AHashMap::new());
}

/// The slides (slot → adjacent blank slot) of a shortest solution of a `rows × cols` block
/// with `contents` to `want`, `None` when there is none. Memoized per thread on the renamed
/// content: the search depends only on which slots hold the wanted tiles, other tiles and
/// blanks.
///
/// # Complexity
/// Recalled: `O(cells)`. Searched: as [`bfs_within`], at most `cells!` states.
fn block_slides(rows: usize, cols: usize, contents: &[Cell], want: &[Want]) -> BlockSlides {
    let n = contents.len();
    if n > BLOCK_MAX {
        // Serialization only searches blocks of at most six cells.
        return None;
    }
    let mut other = 0u8;
    let (mut code, mut wanted) = ([0u8; BLOCK_MAX], [u8::MAX; BLOCK_MAX]);
    for (k, c) in contents.iter().enumerate() {
        code[k] = match c {
            Cell::Tile(t) => {
                if let Some(slot) = want.iter().position(|w| *w == Want::Tile(*t)) {
                    1 + slot as u8
                } else {
                    other += 1;
                    1 + n as u8 + other
                }
            }
            _ => 0,
        };
    }
    for (k, w) in want.iter().enumerate() {
        wanted[k] = match w {
            Want::Tile(_) => 1 + k as u8,
            Want::Blank => 0,
            Want::Any => u8::MAX,
        };
    }
    let key: BlockKey = (rows as u8, cols as u8, code, wanted);
    if let Some(found) = BLOCKS.with(|b| b.borrow().get(&key).cloned()) {
        return found;
    }
    let cells: Vec<Cell> = key.2[..n]
        .iter()
        .map(|&x| match x {
            0 => Cell::Blank,
            x => Cell::Tile(TileId::from(x) - 1),
        })
        .collect();
    let mini = Board::new(rows, cols, cells);
    let slots: Vec<usize> = (0..n).collect();
    let goal = &key.3[..n];
    let done = |c: &[Cell]| {
        c.iter().zip(goal).all(|(cell, &w)| match w {
            u8::MAX => true,
            0 => *cell == Cell::Blank,
            w => *cell == Cell::Tile(TileId::from(w) - 1),
        })
    };
    let slides = match bfs_within(&mini, &slots, done, 1_000_000) {
        SearchOutcome::Found(moves) => {
            let mut b = mini.clone();
            Some(
                moves
                    .into_iter()
                    .map(|mv| {
                        let from = b.position(mv.tile).expect("tile in block");
                        let to = b.destination(mv).expect("legal search move");
                        b.apply(mv).expect("legal search move");
                        (from as u8, to as u8)
                    })
                    .collect::<Vec<_>>(),
            )
        }
        _ => None,
    };
    BLOCKS.with(|b| {
        let mut b = b.borrow_mut();
        if b.len() >= 1 << 16 {
            b.clear();
        }
        b.insert(key, slides.clone());
    });
    slides
}

/// The goal with its blanks moved to the last cells of the freezing order, and the moves that
/// take the real goal there. Solving to the normalized goal and then undoing those moves in
/// reverse order reaches the real goal.
///
/// # Errors
/// A blank that cannot be routed (not expected on an open rectangle).
pub fn normalized_goal(
    goal: &Board,
    region: Rect,
) -> Result<(Board, Vec<(Move, Phase)>), SerialError> {
    let cols = goal.cols();
    let order = freeze_order(region, cols);
    let blanks = order
        .iter()
        .filter(|&&c| goal.cell(c) == Cell::Blank)
        .count();
    let mut s = Serial::new(goal.clone(), region, 0.0);
    // Claim the last cells one by one, from the very last backwards; claimed cells hold blanks
    // and are fixed so that later routing leaves them alone.
    for &cell in order.iter().rev().take(blanks) {
        s.bring_blank(cell, None)?;
        s.fixed[cell] = true;
    }
    Ok((s.board, s.moves))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect(rows: usize, cols: usize) -> Rect {
        Rect {
            r0: 0,
            c0: 0,
            rows,
            cols,
        }
    }

    /// The ring search of `nearest_blank` picks what the plain scan of the blank list picks
    /// (nearest by Manhattan distance, the first listed of several as near), with and without
    /// `avoid`, on boards from almost full to almost empty and with fixed cells.
    #[test]
    fn nearest_blank_rings_agree_with_the_list_scan() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(22);
        for (rows, cols, blank_share) in [(7, 9, 0.05), (12, 5, 0.5), (16, 16, 0.97), (1, 30, 0.3)]
        {
            let n: usize = rows * cols;
            let mut next = 0u32;
            let cells: Vec<Cell> = (0..n)
                .map(|_| {
                    if rng.random::<f64>() < blank_share {
                        Cell::Blank
                    } else {
                        next += 1;
                        Cell::Tile(next - 1)
                    }
                })
                .collect();
            let mut s = Serial::new(Board::new(rows, cols, cells), rect(rows, cols), 0.0);
            for c in 0..n {
                s.fixed[c] = rng.random::<f64>() < 0.2;
            }
            let scan = |s: &Serial, cell: usize, avoid: Option<usize>| {
                s.blanks
                    .iter()
                    .copied()
                    .filter(|&b| s.free(b) && Some(b) != avoid)
                    .min_by_key(|&b| manhattan(b, cell, cols))
            };
            for cell in 0..n {
                let avoid = scan(&s, cell, None);
                assert_eq!(s.nearest_blank(cell, None), scan(&s, cell, None), "{cell}");
                assert_eq!(
                    s.nearest_blank(cell, avoid),
                    scan(&s, cell, avoid),
                    "{cell}"
                );
            }
        }
    }

    #[test]
    fn freeze_plan_shapes() {
        let (lines, last) = freeze_plan(rect(4, 4), 4);
        assert_eq!(lines.len(), 3);
        assert_eq!(lines[0].cells, vec![0, 1, 2, 3]);
        assert_eq!(lines[1].cells, vec![4, 8, 12]);
        assert_eq!(lines[2].cells, vec![5, 6, 7]);
        assert_eq!((last.rows, last.cols), (2, 3));
        let (lines, last) = freeze_plan(rect(2, 5), 5);
        assert_eq!(lines.len(), 2);
        assert_eq!(lines[0].cells, vec![0, 5]);
        assert_eq!((last.rows, last.cols), (2, 3));
        assert_eq!(freeze_order(rect(3, 2), 2), vec![0, 1, 2, 3, 4, 5]);
    }

    proptest::proptest! {
        /// A recalled block solution is as short as a fresh search of the real block and
        /// reaches what was wanted; renaming the tiles changes nothing.
        #[test]
        fn recalled_blocks_match_a_fresh_search(perm in proptest::sample::subsequence((0u32..6).collect::<Vec<_>>(), 4), offset in 0u32..50, pair in proptest::bool::ANY) {
            let mut contents = vec![Cell::Blank; 6];
            let mut order: Vec<usize> = (0..6).collect();
            order.rotate_left((offset % 6) as usize);
            for (k, &t) in perm.iter().enumerate() {
                contents[order[k]] = Cell::Tile(t + offset);
            }
            let b = Board::new(3, 2, contents.clone());
            let tiles: Vec<u32> = perm.iter().map(|t| t + offset).collect();
            let want: Vec<Want> = if pair {
                let mut w = vec![Want::Any; 6];
                w[0] = Want::Tile(tiles[0]);
                w[1] = Want::Tile(tiles[1]);
                w
            } else {
                (0..6).map(|k| if k < 4 { Want::Tile(tiles[k]) } else { Want::Blank }).collect()
            };
            let done = |c: &[Cell]| c.iter().zip(&want).all(|(c, w)| match w {
                Want::Tile(t) => *c == Cell::Tile(*t),
                Want::Blank => *c == Cell::Blank,
                Want::Any => true,
            });
            let slots: Vec<usize> = (0..6).collect();
            let fresh = bfs_within(&b, &slots, done, 1_000_000);
            for _ in 0..2 {
                let recalled = block_slides(3, 2, &contents, &want);
                match (&fresh, recalled) {
                    (SearchOutcome::Found(m), Some(slides)) => {
                        proptest::prop_assert_eq!(m.len(), slides.len());
                        let mut end = b.clone();
                        for (f, t) in slides {
                            proptest::prop_assert!(end.slide(f as usize, t as usize).is_some());
                        }
                        proptest::prop_assert!(done(end.cells()));
                    }
                    (SearchOutcome::Exhausted { .. }, None) => {}
                    (f, r) => proptest::prop_assert!(false, "fresh {:?}, recalled {:?}", f, r),
                }
            }
        }
    }
}
