//! The complete planner for any board: region by region, put the blanks where the goal has
//! them (unlabelled motion), then put every tile home by exchanges that disturb nothing else.
//!
//! - A region that is an open rectangle: the field-guided serialization of [`crate::agents`]
//!   (complete there, and fast).
//! - A cycle: turn it.
//! - One blank: carry it to the goal's blank; then each 2-connected block that is wrong gets
//!   the blank (carried in from the goal's blank and back afterwards) and is solved on its own
//!   — a cycle by turning, a rectangle by serialization, a small block by exhaustive search,
//!   any other by 3-cycles on 2×3 windows (`gadget::cycle3`).
//! - Two or more blanks: every misplaced tile is swapped with the tile on its goal cell
//!   (`gadget::swap`).
//!
//! Every exchange is a conjugation that restores all other cells, so tiles placed earlier stay
//! placed and the order of placement does not matter for completeness.

use super::gadget::{cycle3, swap, swap_exact};
use super::peel::peel;
use super::rotation::Rotations;
pub use super::settle::PeelOrder;
use super::settle::{self, settle};
use super::transport::{align_cycle, transport};
use super::verdict::{OwnedBlock, block_cycle, regions, rooted_blocks};
use super::work::Work;
use crate::cells::OpenCells;
use crate::puzzle::geometry::Rect;
use crate::puzzle::search::{SearchOutcome, arrangement_count, bfs_within};
use crate::puzzle::{Board, Cell, Move, Puzzle, TileId};
use crate::solution::Blocked;
use crate::solution::{Phase, SerialError, Stuck};

/// Blocks with at most this many arrangements are solved by exhaustive search.
const BLOCK_SEARCH: u64 = 100_000;

/// The engine the planner hands its rectangular regions to (the dispatcher passes the
/// field-guided serialization, `crate::agents::complete_rectangle`): the moves from `board`
/// to `sub`'s goal inside `rect`, with the phase of each, and the fields solved.
pub type RectangleEngine<'a> = dyn Fn(
        &Puzzle,
        &Board,
        Rect,
        f64,
        Option<std::time::Instant>,
    ) -> Result<(Vec<(Move, Phase)>, usize), SerialError>
    + 'a;

/// The first pass on a region that is neither a rectangle nor a cycle, before exchanges
/// finish it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FirstPass {
    /// Field-guided serialization (the hybrid planner's): each leader follows its purpose
    /// field, each blank its own.
    #[default]
    Field,
    /// Exact placement, line by line in the order given: each tile home by a shortest walk
    /// of one blank (regions of at most 1 024 cells; larger ones get the field pass).
    /// Shorter on walled boards (about 15 % on 16×16 with 10 % walls).
    Exact(PeelOrder),
}

/// What every step of the planner needs besides the board: the CRF weight, the rectangle
/// engine and the first pass.
struct Ctx<'a> {
    crf: f64,
    rectangles: &'a RectangleEngine<'a>,
    pass: FirstPass,
}

/// Moves from `board` to `puzzle.goal` on every region, or why the planner got stuck (which,
/// for a solvable puzzle, is a bug: the caller reports it). The moves carry their phases.
///
/// # Errors
/// [`Stuck`] from a region's planner.
pub fn complete(
    puzzle: &Puzzle,
    board: &Board,
    crf_weight: f64,
    deadline: Option<std::time::Instant>,
    rectangles: &RectangleEngine<'_>,
) -> Result<(Vec<(Move, Phase)>, usize), Stuck> {
    complete_with(
        puzzle,
        board,
        crf_weight,
        deadline,
        rectangles,
        FirstPass::Field,
    )
}

/// [`complete`] with the chosen first pass on regions that are neither rectangles nor cycles.
///
/// # Errors
/// [`Stuck`] from a region's planner.
pub fn complete_with(
    puzzle: &Puzzle,
    board: &Board,
    crf_weight: f64,
    deadline: Option<std::time::Instant>,
    rectangles: &RectangleEngine<'_>,
    pass: FirstPass,
) -> Result<(Vec<(Move, Phase)>, usize), Stuck> {
    let mut work = Work::new(board.clone(), Phase::Transport);
    work.deadline = deadline;
    let ctx = Ctx {
        crf: crf_weight,
        rectangles,
        pass,
    };
    for region in regions(board) {
        solve_region(&mut work, puzzle, &region.graph, &ctx)?;
    }
    Ok((work.moves, work.fields))
}

fn goal_of(puzzle: &Puzzle, g: &OpenCells) -> Vec<Cell> {
    g.cells().iter().map(|&c| puzzle.goal.cell(c)).collect()
}

fn is_done(work: &Work, g: &OpenCells, goal: &[Cell]) -> bool {
    (0..g.len()).all(|v| work.board.cell(g.cell(v)) == goal[v])
}

/// The rectangle the cells fill, if they fill one.
fn rectangle(g: &OpenCells) -> Option<Rect> {
    let cols = g.board_cols();
    let cells = g.cells();
    let r0 = cells.iter().map(|c| c / cols).min()?;
    let r1 = cells.iter().map(|c| c / cols).max()?;
    let c0 = cells.iter().map(|c| c % cols).min()?;
    let c1 = cells.iter().map(|c| c % cols).max()?;
    let rect = Rect {
        r0,
        c0,
        rows: r1 - r0 + 1,
        cols: c1 - c0 + 1,
    };
    (rect.rows * rect.cols == cells.len()).then_some(rect)
}

fn solve_region(
    work: &mut Work,
    puzzle: &Puzzle,
    g: &OpenCells,
    ctx: &Ctx<'_>,
) -> Result<(), Stuck> {
    let goal = goal_of(puzzle, g);
    if is_done(work, g, &goal) {
        return Ok(());
    }
    let holes = (0..g.len())
        .filter(|&v| work.board.cell(g.cell(v)) == Cell::Blank)
        .count();
    if holes == 0 {
        return Err(Stuck::Internal(
            "a full region differs from its goal".into(),
        ));
    }
    if let Some(rect) = rectangle(g)
        && g.len() > 1
    {
        let sub = with_goal(puzzle, &work.board, g, &goal);
        return serialize_rectangle(work, &sub, rect, ctx);
    }
    if g.is_cycle() {
        work.phase = Phase::Exchange;
        return align_cycle(work, g, &goal);
    }
    // The fast pass: field-guided serialization; exchanges finish what it leaves.
    let frozen = match ctx.pass {
        FirstPass::Exact(order) if g.len() <= settle::MAX_CELLS => settle(work, g, &goal, order),
        _ => peel(work, g, &goal, ctx.crf),
    };
    let open = open_part(work, g, &frozen);
    if holes == 1 {
        return one_blank(work, puzzle, g, &open, &goal, ctx);
    }
    work.phase = Phase::Transport;
    let target: Vec<bool> = (0..open.len())
        .map(|u| goal[g.vertex(open.cell(u)).expect("open part of the region")] == Cell::Blank)
        .collect();
    transport(work, &open, &target)?;
    work.phase = Phase::Exchange;
    for (v, &want) in goal.iter().enumerate() {
        let Cell::Tile(t) = want else { continue };
        if let Cell::Tile(s) = work.board.cell(g.cell(v))
            && s != t
        {
            swap_or_chain(work, g, t, s)?;
        }
    }
    if is_done(work, g, &goal) {
        Ok(())
    } else {
        Err(Stuck::Internal("exchanges left the region unsolved".into()))
    }
}

/// Swaps `x` and `y`, directly or as `(x z)(z y)(x z)` through a third tile `z` of the class
/// that each can be swapped with.
fn swap_or_chain(work: &mut Work, g: &OpenCells, x: TileId, y: TileId) -> Result<(), Stuck> {
    match swap(work, g, x, y) {
        Err(Stuck::Blocked(_)) => {}
        other => return other,
    }
    match swap_exact(work, g, x, y) {
        Err(Stuck::Blocked(_)) => {}
        other => return other,
    }
    let from = work
        .board
        .position(x)
        .and_then(|c| g.vertex(c))
        .ok_or_else(|| Stuck::Internal("tile left its region".into()))?;
    let dist = g.distances(from, |_| true);
    let mut others: Vec<(usize, TileId)> = (0..g.len())
        .filter_map(|v| match work.board.cell(g.cell(v)) {
            Cell::Tile(z) if z != x && z != y => Some((dist[v], z)),
            _ => None,
        })
        .collect();
    others.sort_unstable();
    for &(_, z) in others.iter().take(16) {
        let mark = work.mark();
        let chain = swap(work, g, x, z)
            .and_then(|()| swap(work, g, z, y))
            .and_then(|()| swap(work, g, x, z));
        match chain {
            Ok(()) => return Ok(()),
            Err(Stuck::Blocked(_)) => work.undo_since(mark),
            Err(e) => return Err(e),
        }
    }
    Err(Stuck::Blocked(Blocked::SwapFailed { x, y }))
}

/// A puzzle whose start is `board` and whose goal is `board` with the region's cells set to
/// `goal` (a permutation of what they hold now).
fn with_goal(puzzle: &Puzzle, board: &Board, g: &OpenCells, goal: &[Cell]) -> Puzzle {
    let mut cells = board.cells().to_vec();
    for v in 0..g.len() {
        cells[g.cell(v)] = goal[v];
    }
    Puzzle {
        labels: puzzle.labels.clone(),
        start: board.clone(),
        goal: Board::new(board.rows(), board.cols(), cells),
    }
}

fn serialize_rectangle(
    work: &mut Work,
    sub: &Puzzle,
    rect: Rect,
    ctx: &Ctx<'_>,
) -> Result<(), Stuck> {
    let (moves, fields) = (ctx.rectangles)(sub, &work.board, rect, ctx.crf, work.deadline)
        .map_err(|e| Stuck::Internal(format!("rectangle serialization: {e}")))?;
    work.fields += fields;
    for (mv, phase) in moves {
        work.phase = phase;
        work.apply(mv)?;
    }
    Ok(())
}

/// The unfrozen part of region `g` as a graph of its own (connected: serialization only
/// freezes cells whose removal keeps it so).
fn open_part(work: &Work, g: &OpenCells, frozen: &[bool]) -> OpenCells {
    OpenCells::new(
        work.board.rows(),
        work.board.cols(),
        (0..g.len())
            .filter(|&v| !frozen[v])
            .map(|v| g.cell(v))
            .collect(),
    )
}

fn one_blank(
    work: &mut Work,
    puzzle: &Puzzle,
    g: &OpenCells,
    open: &OpenCells,
    goal: &[Cell],
    ctx: &Ctx<'_>,
) -> Result<(), Stuck> {
    let omega = (0..g.len())
        .find(|&v| goal[v] == Cell::Blank)
        .ok_or_else(|| Stuck::Internal("no goal blank".into()))?;
    work.phase = Phase::Transport;
    let target: Vec<bool> = (0..open.len())
        .map(|u| open.cell(u) == g.cell(omega))
        .collect();
    transport(work, open, &target)?;
    for block in rooted_blocks(g, omega) {
        if block.owned.len() <= 1 {
            continue;
        }
        if block
            .owned
            .iter()
            .all(|&v| work.board.cell(g.cell(v)) == goal[v])
        {
            continue;
        }
        // Carry the blank to the block's root, solve the block, carry it back.
        work.phase = Phase::Transport;
        let path = g
            .path_to(omega, |_| true, |v| v == block.root)
            .ok_or_else(|| Stuck::Internal("a block out of reach".into()))?;
        let cells: Vec<usize> = path.iter().map(|&v| g.cell(v)).collect();
        work.carry_blank(&cells)?;
        solve_block(work, puzzle, g, &block, goal, ctx)?;
        work.phase = Phase::Transport;
        let back: Vec<usize> = cells.iter().rev().copied().collect();
        work.carry_blank(&back)?;
    }
    if is_done(work, g, goal) {
        Ok(())
    } else {
        Err(Stuck::Internal("blocks left the region unsolved".into()))
    }
}

/// Solves one block with the blank on its root: its owned vertices get their goal tiles and
/// the blank returns to the root.
fn solve_block(
    work: &mut Work,
    puzzle: &Puzzle,
    g: &OpenCells,
    block: &OwnedBlock,
    goal: &[Cell],
    ctx: &Ctx<'_>,
) -> Result<(), Stuck> {
    let cells: Vec<usize> = block.vertices.iter().map(|&v| g.cell(v)).collect();
    let bg = OpenCells::new(work.board.rows(), work.board.cols(), cells.clone());
    let block_goal: Vec<Cell> = (0..bg.len())
        .map(|u| {
            let v = g.vertex(bg.cell(u)).expect("block cell in region");
            if v == block.root {
                Cell::Blank
            } else {
                goal[v]
            }
        })
        .collect();
    if block_cycle(g, block).is_some() {
        work.phase = Phase::Exchange;
        return align_cycle(work, &bg, &block_goal);
    }
    if let Some(rect) = rectangle(&bg) {
        let sub = with_goal(puzzle, &work.board, &bg, &block_goal);
        return serialize_rectangle(work, &sub, rect, ctx);
    }
    if arrangement_count(bg.len(), 1) <= BLOCK_SEARCH {
        work.phase = Phase::Search;
        let want = block_goal.clone();
        let SearchOutcome::Found(moves) = bfs_within(
            &work.board,
            &cells,
            |c| c == want.as_slice(),
            BLOCK_SEARCH as usize + 1,
        ) else {
            return Err(Stuck::Internal(
                "a block the verdict called solvable is not".into(),
            ));
        };
        for mv in moves {
            work.apply(mv)?;
        }
        return Ok(());
    }
    work.phase = Phase::Exchange;
    sort_by_cycles(work, &bg, &block_goal)
}

/// Puts every tile of a 2-connected block with one blank home by 3-cycles: on 2×3 windows
/// where one fits, else by words in the blank's closed walks ([`Rotations`]).
fn sort_by_cycles(work: &mut Work, g: &OpenCells, goal: &[Cell]) -> Result<(), Stuck> {
    let base = (0..g.len())
        .find(|&v| work.board.cell(g.cell(v)) == Cell::Blank)
        .ok_or_else(|| Stuck::Internal("a block without its blank".into()))?;
    let mut rotations: Option<Rotations> = None;
    let goal_at = |t: TileId| -> Option<usize> { (0..g.len()).find(|&v| goal[v] == Cell::Tile(t)) };
    loop {
        let wrong: Vec<usize> = (0..g.len())
            .filter(|&v| matches!(goal[v], Cell::Tile(_)) && work.board.cell(g.cell(v)) != goal[v])
            .collect();
        let Some(&v) = wrong.first() else {
            return Ok(());
        };
        let Cell::Tile(t) = goal[v] else {
            unreachable!()
        };
        let Cell::Tile(s) = work.board.cell(g.cell(v)) else {
            return Err(Stuck::Internal("a blank on a tile's goal".into()));
        };
        // The third tile: the one on s's goal cell (placing s too), else any other misplaced.
        let on = |c: usize| match work.board.cell(g.cell(c)) {
            Cell::Tile(r) => Some(r),
            _ => None,
        };
        let r = goal_at(s)
            .and_then(on)
            .filter(|&r| r != t && r != s)
            .or_else(|| {
                wrong
                    .iter()
                    .filter_map(|&u| on(u))
                    .find(|&r| r != t && r != s)
            })
            .ok_or_else(|| Stuck::Internal("an odd permutation left in a block".into()))?;
        match cycle3(work, g, t, s, r) {
            Ok(()) => {}
            Err(Stuck::Blocked(_)) => {
                if rotations.is_none() {
                    rotations = Some(
                        Rotations::new(g, base)
                            .ok_or_else(|| Stuck::Internal("a block without 3-cycles".into()))?,
                    );
                }
                let at = |t: TileId| {
                    work.board
                        .position(t)
                        .and_then(|c| g.vertex(c))
                        .ok_or_else(|| Stuck::Internal("tile left its block".into()))
                };
                let (a, b, c) = (at(t)?, at(s)?, at(r)?);
                rotations
                    .as_ref()
                    .expect("built")
                    .cycle3(work, g, a, b, c)?;
            }
            Err(e) => return Err(e),
        }
    }
}
