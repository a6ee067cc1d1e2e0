//! Exchanges by conjugation. To swap two tiles (or cycle three), bring them into a small
//! window where a short search finds the exchange, make it, and play the moves that brought
//! them there backwards by position: every other cell returns to what it held, so the net effect
//! is exactly the exchange (`σ⁻¹ γ σ`).
//!
//! - With two or more blanks: a transposition on a *star* (a cell with three open neighbours:
//!   the tiles on the centre and one neighbour, blanks on two others) or a 2×2 *square* (the two
//!   tiles and two blanks). Any two tiles of one reachability class can be swapped this way or
//!   through a third tile of the class.
//! - With one blank, inside a 2-connected block: a 3-cycle on a 2×3 window holding the blank
//!   (its five tiles admit every even permutation; Wilson 1974).
//!
//! Tiles are brought into the window one after the other by the exact single-tile mover,
//! earlier ones held in place.

use super::mover::{move_tile, move_tile_leaving};
use super::work::Work;
use crate::cells::OpenCells;
use crate::puzzle::search::{SearchOutcome, bfs_within};
use crate::puzzle::{Cell, TileId};
use crate::solution::Blocked;
use crate::solution::Stuck;

/// How many windows, nearest first, an exchange tries before giving up.
const WINDOWS_TRIED: usize = 24;

/// A window: vertices of the region graph.
#[derive(Debug, Clone)]
struct Window {
    cells: Vec<usize>,
    /// Slot choices worth trying, as window indices, for the first and second tile; a star's
    /// centre is index 0.
    star: bool,
}

/// The open 2×2 squares and stars of `g`.
fn swap_windows(g: &OpenCells) -> Vec<Window> {
    let cols = g.board_cols();
    let mut out = Vec::new();
    for v in 0..g.len() {
        let c = g.cell(v);
        if c % cols + 1 < cols
            && let (Some(a), Some(b), Some(d)) =
                (g.vertex(c + 1), g.vertex(c + cols), g.vertex(c + cols + 1))
        {
            out.push(Window {
                cells: vec![v, a, b, d],
                star: false,
            });
        }
        let nb: Vec<usize> = g.neighbors(v).collect();
        if nb.len() >= 3 {
            for skip in 0..nb.len() {
                if nb.len() == 3 && skip > 0 {
                    break;
                }
                let mut cells = vec![v];
                cells.extend(
                    nb.iter()
                        .enumerate()
                        .filter(|&(k, _)| nb.len() == 3 || k != skip)
                        .map(|(_, &w)| w),
                );
                out.push(Window { cells, star: true });
            }
        }
    }
    out
}

/// The open 2×3 and 3×2 rectangles of `g`.
fn cycle_windows(g: &OpenCells) -> Vec<Window> {
    let cols = g.board_cols();
    let mut out = Vec::new();
    for v in 0..g.len() {
        let c = g.cell(v);
        let (r0, c0) = (c / cols, c % cols);
        for (h, w) in [(2, 3), (3, 2)] {
            if c0 + w > cols {
                continue;
            }
            let cells: Option<Vec<usize>> = (0..h)
                .flat_map(|i| (0..w).map(move |j| (r0 + i) * cols + c0 + j))
                .map(|cell| g.vertex(cell))
                .collect();
            if let Some(cells) = cells {
                out.push(Window { cells, star: false });
            }
        }
    }
    out
}

fn pos(work: &Work, g: &OpenCells, t: TileId) -> Result<usize, Stuck> {
    work.board
        .position(t)
        .and_then(|c| g.vertex(c))
        .ok_or_else(|| Stuck::Internal(format!("tile {t} is not in the region")))
}

/// The graph `g` without the vertices in `held`, restricted to the component of `keep`.
fn without(g: &OpenCells, held: &[usize], keep: usize) -> Option<OpenCells> {
    let rows = g
        .cells()
        .iter()
        .max()
        .map_or(0, |&m| m / g.board_cols() + 1);
    let sub = OpenCells::new(
        rows,
        g.board_cols(),
        (0..g.len())
            .filter(|v| !held.contains(v))
            .map(|v| g.cell(v))
            .collect(),
    );
    let k = sub.vertex(g.cell(keep))?;
    let (comp, _) = sub.components();
    let cells: Vec<usize> = (0..sub.len())
        .filter(|&v| comp[v] == comp[k])
        .map(|v| sub.cell(v))
        .collect();
    Some(OpenCells::new(rows, g.board_cols(), cells))
}

/// Brings `tiles[k]` to window vertex `slots[k]` in turn, holding the earlier ones, then blanks
/// onto `blanks` (window vertices) — or, with `blank_anywhere`, one blank onto any other window
/// vertex — without moving the held tiles.
fn gather(
    work: &mut Work,
    g: &OpenCells,
    tiles: &[TileId],
    slots: &[usize],
    window: &[usize],
    blanks_needed: usize,
) -> Result<(), Stuck> {
    for k in 0..tiles.len() {
        let at = pos(work, g, tiles[k])?;
        let sub = without(g, &slots[..k], at).ok_or(Stuck::Blocked(Blocked::TileCutOff))?;
        let target = sub
            .vertex(g.cell(slots[k]))
            .ok_or(Stuck::Blocked(Blocked::SlotCutOff))?;
        if k + 1 == tiles.len() {
            // The last tile must leave blanks where the window needs them.
            let needs: Vec<usize> = window
                .iter()
                .filter(|v| !slots.contains(v))
                .take(blanks_needed)
                .filter_map(|&v| sub.vertex(g.cell(v)))
                .collect();
            move_tile_leaving(work, &sub, tiles[k], target, &needs)?;
        } else {
            move_tile(work, &sub, tiles[k], target)?;
        }
    }
    // Blanks onto the other window cells, nearest spare blank first.
    let free: Vec<usize> = window
        .iter()
        .copied()
        .filter(|v| !slots.contains(v))
        .collect();
    let blank = |work: &Work, v: usize| work.board.cell(g.cell(v)) == Cell::Blank;
    let mut placed = free.iter().filter(|&&v| blank(work, v)).count();
    for &c in &free {
        if placed >= blanks_needed {
            break;
        }
        if blank(work, c) {
            continue;
        }
        let path = g
            .path_to(
                c,
                |v| !slots.contains(&v),
                |v| blank(work, v) && !free.contains(&v),
            )
            .ok_or(Stuck::Blocked(Blocked::NoBlankReachesWindow))?;
        let cells: Vec<usize> = path.iter().rev().map(|&v| g.cell(v)).collect();
        work.carry_blank(&cells)?;
        placed += 1;
    }
    if placed < blanks_needed {
        return Err(Stuck::Blocked(Blocked::TooFewBlanksInWindow));
    }
    Ok(())
}

/// Searches the window for the moves that put `after[k]` on window vertex `k`, and makes
/// them; then plays `mark..` (the gathering) backwards.
fn exchange_in_window(
    work: &mut Work,
    g: &OpenCells,
    window: &[usize],
    after: &[Cell],
    mark: usize,
) -> Result<(), Stuck> {
    let cells: Vec<usize> = window.iter().map(|&v| g.cell(v)).collect();
    let gathered = work.mark();
    match bfs_within(&work.board, &cells, |c| c == after, 100_000) {
        SearchOutcome::Found(moves) => {
            for mv in moves {
                work.apply(mv)?;
            }
        }
        _ => return Err(Stuck::Blocked(Blocked::NoExchangeInWindow)),
    }
    work.replay_backwards(mark, gathered)
}

/// Swaps tiles `x` and `y` of the region `g` (two or more blanks; the two must be in one
/// reachability class): afterwards each is where the other was and nothing else has changed.
///
/// # Errors
/// [`Stuck::Blocked`] when no window near them works.
pub fn swap(work: &mut Work, g: &OpenCells, x: TileId, y: TileId) -> Result<(), Stuck> {
    let dx = g.distances(pos(work, g, x)?, |_| true);
    let dy = g.distances(pos(work, g, y)?, |_| true);
    let mut windows = swap_windows(g);
    let near = |d: &[usize], w: &Window| w.cells.iter().map(|&v| d[v]).min().unwrap_or(usize::MAX);
    windows.sort_by_key(|w| near(&dx, w).saturating_add(near(&dy, w)));
    for w in windows.iter().take(WINDOWS_TRIED) {
        let pairs: Vec<(usize, usize)> = if w.star {
            (1..w.cells.len()).flat_map(|k| [(0, k), (k, 0)]).collect()
        } else {
            (0..4)
                .flat_map(|a| (0..4).filter(move |&b| b != a).map(move |b| (a, b)))
                .collect()
        };
        let mut pairs = pairs;
        pairs.sort_by_key(|&(a, b)| dx[w.cells[a]] + dy[w.cells[b]]);
        for &(a, b) in pairs.iter().take(4) {
            // Either tile may go first: the second is routed around the first.
            for first_x in [true, false] {
                let mark = work.mark();
                let (tiles, slots) = if first_x {
                    ([x, y], [w.cells[a], w.cells[b]])
                } else {
                    ([y, x], [w.cells[b], w.cells[a]])
                };
                let attempt = gather(work, g, &tiles, &slots, &w.cells, 2).and_then(|()| {
                    let mut after: Vec<Cell> = w
                        .cells
                        .iter()
                        .map(|&v| work.board.cell(g.cell(v)))
                        .collect();
                    after.swap(a, b);
                    exchange_in_window(work, g, &w.cells, &after, mark)
                });
                match attempt {
                    Ok(()) => return Ok(()),
                    Err(Stuck::Blocked(_)) => work.undo_since(mark),
                    Err(e) => return Err(e),
                }
            }
        }
    }
    Err(Stuck::Blocked(Blocked::NoWindowSwaps { x, y }))
}

/// States an exact search for a swap may visit.
const PAIR_STATES: usize = 3_000_000;

/// Swaps `x` and `y` by an exact search: breadth first over the states that matter for two
/// marked tiles — their cells and the set of blank cells (the other tiles unlabelled) — to any
/// state where they sit in a star or square with the blanks it needs; then the exchange and
/// the way back. Complete for directly swappable pairs; limited to regions of at most 128
/// cells and [`PAIR_STATES`] states.
///
/// # Errors
/// [`Stuck::Blocked`] when no such state is reachable or the limits are exceeded.
pub fn swap_exact(work: &mut Work, g: &OpenCells, x: TileId, y: TileId) -> Result<(), Stuck> {
    check_pair_search_size(work, g)?;
    let n = g.len();
    let windows = swap_windows(g);
    let mut at_vertex: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (k, w) in windows.iter().enumerate() {
        for &v in &w.cells {
            at_vertex[v].push(k);
        }
    }
    let mut holes0: u128 = 0;
    for v in 0..n {
        if work.board.cell(g.cell(v)) == Cell::Blank {
            holes0 |= 1 << v;
        }
    }
    let start: PairState = (pos(work, g, x)? as u8, pos(work, g, y)? as u8, holes0);
    let fits = |st: PairState| window_fit(&windows, &at_vertex, st);
    let (found, parent) = search_pair_states(g, start, fits)?;
    let (end, (k, a, b)) = found.ok_or(Stuck::Blocked(Blocked::NotDirectlySwappable { x, y }))?;
    let mut slides = Vec::new();
    let mut at = end;
    while at != start {
        let (prev, from, to) = parent[&at];
        slides.push((from as usize, to as usize));
        at = prev;
    }
    slides.reverse();
    let mark = work.mark();
    for (from, to) in slides {
        work.slide(g.cell(from), g.cell(to))?;
    }
    let w = &windows[k];
    let mut after: Vec<Cell> = w
        .cells
        .iter()
        .map(|&v| work.board.cell(g.cell(v)))
        .collect();
    after.swap(a, b);
    exchange_in_window(work, g, &w.cells, &after, mark)
}

/// A state of the exact swap search: (x's vertex, y's vertex, blank set).
type PairState = (u8, u8, u128);

/// The exact swap search's limits: at most 128 cells and [`PAIR_STATES`] states.
fn check_pair_search_size(work: &Work, g: &OpenCells) -> Result<(), Stuck> {
    let n = g.len();
    if n > 128 {
        return Err(Stuck::Blocked(Blocked::SwapRegionTooLarge));
    }
    let blanks = (0..n)
        .filter(|&v| work.board.cell(g.cell(v)) == Cell::Blank)
        .count();
    let mut binom: u128 = 1;
    for k in 0..blanks {
        binom = binom * (n - 2 - k) as u128 / (k + 1) as u128;
    }
    if (n * (n - 1)) as u128 * binom > PAIR_STATES as u128 {
        return Err(Stuck::Blocked(Blocked::SwapStatesTooMany));
    }
    Ok(())
}

/// A window where the two marked tiles of `state` can be exchanged: the window, and their
/// places in it (in a star one of them must be the centre); it needs two more blanks.
fn window_fit(
    windows: &[Window],
    at_vertex: &[Vec<usize>],
    (ux, uy, holes): PairState,
) -> Option<Fit> {
    let (ux, uy) = (ux as usize, uy as usize);
    for &k in &at_vertex[ux] {
        let w = &windows[k];
        let Some(a) = w.cells.iter().position(|&v| v == ux) else {
            continue;
        };
        let Some(b) = w.cells.iter().position(|&v| v == uy) else {
            continue;
        };
        if w.star && a != 0 && b != 0 {
            continue;
        }
        let free = w
            .cells
            .iter()
            .filter(|&&v| v != ux && v != uy && holes >> v & 1 == 1)
            .count();
        if free >= 2 {
            return Some((k, a, b));
        }
    }
    None
}

/// A window index and the two marked tiles' places in it.
type Fit = (usize, usize, usize);

/// The predecessor of each visited state and the slide `(from, to)` that reached it.
type PairParents = ahash::AHashMap<PairState, (PairState, u8, u8)>;

/// Breadth first from `start` to the first state that `fits`; the state and its fit, with the
/// parents to walk back.
fn search_pair_states(
    g: &OpenCells,
    start: PairState,
    fits: impl Fn(PairState) -> Option<Fit>,
) -> Result<(Option<(PairState, Fit)>, PairParents), Stuck> {
    let mut parent = PairParents::new();
    parent.insert(start, (start, 0, 0));
    let mut queue = std::collections::VecDeque::from([start]);
    let mut found = fits(start).map(|f| (start, f));
    while found.is_none() {
        let Some(st) = queue.pop_front() else { break };
        let (ux, uy, holes) = st;
        let mut hs = holes;
        while hs != 0 {
            let b = hs.trailing_zeros() as usize;
            hs &= hs - 1;
            for a in g.neighbors(b) {
                if holes >> a & 1 == 1 {
                    continue;
                }
                let nx = if a == ux as usize { b as u8 } else { ux };
                let ny = if a == uy as usize { b as u8 } else { uy };
                let next: PairState = (nx, ny, (holes & !(1 << b)) | (1 << a));
                if let std::collections::hash_map::Entry::Vacant(e) = parent.entry(next) {
                    e.insert((st, a as u8, b as u8));
                    if let Some(f) = fits(next) {
                        found = Some((next, f));
                        break;
                    }
                    if parent.len() > PAIR_STATES {
                        return Err(Stuck::Blocked(Blocked::SwapSearchLimit));
                    }
                    queue.push_back(next);
                }
            }
            if found.is_some() {
                break;
            }
        }
    }
    Ok((found, parent))
}

/// Cycles three tiles of a 2-connected block `g` with one blank: `x` goes where `y` was, `y`
/// where `z` was, `z` where `x` was; nothing else changes.
///
/// # Errors
/// [`Stuck::Blocked`] when no 2×3 window near them works.
pub fn cycle3(
    work: &mut Work,
    g: &OpenCells,
    x: TileId,
    y: TileId,
    z: TileId,
) -> Result<(), Stuck> {
    const ORDERS: [[usize; 3]; 6] = [
        [0, 1, 2],
        [0, 2, 1],
        [1, 0, 2],
        [1, 2, 0],
        [2, 0, 1],
        [2, 1, 0],
    ];
    let tiles = [x, y, z];
    let dist: Vec<Vec<usize>> = tiles
        .iter()
        .map(|&t| pos(work, g, t).map(|p| g.distances(p, |_| true)))
        .collect::<Result<_, _>>()?;
    let mut windows = cycle_windows(g);
    let near = |d: &[usize], w: &Window| w.cells.iter().map(|&v| d[v]).min().unwrap_or(usize::MAX);
    windows.sort_by_key(|w| {
        dist.iter()
            .map(|d| near(d, w))
            .fold(0usize, usize::saturating_add)
    });
    for w in windows.iter().take(WINDOWS_TRIED) {
        for order in ORDERS {
            // Each tile, in this order, takes the free window cell nearest to it.
            let mut slot = [usize::MAX; 3];
            let mut used = Vec::new();
            for &k in &order {
                let best = (0..w.cells.len())
                    .filter(|i| !used.contains(i))
                    .min_by_key(|&i| dist[k][w.cells[i]])
                    .expect("six cells");
                used.push(best);
                slot[k] = best;
            }
            let mark = work.mark();
            let ordered_tiles: Vec<TileId> = order.iter().map(|&k| tiles[k]).collect();
            let ordered_slots: Vec<usize> = order.iter().map(|&k| w.cells[slot[k]]).collect();
            let attempt =
                gather(work, g, &ordered_tiles, &ordered_slots, &w.cells, 1).and_then(|()| {
                    let mut after: Vec<Cell> = w
                        .cells
                        .iter()
                        .map(|&v| work.board.cell(g.cell(v)))
                        .collect();
                    // x to y's slot, y to z's, z to x's.
                    after[slot[1]] = Cell::Tile(x);
                    after[slot[2]] = Cell::Tile(y);
                    after[slot[0]] = Cell::Tile(z);
                    exchange_in_window(work, g, &w.cells, &after, mark)
                });
            match attempt {
                Ok(()) => return Ok(()),
                Err(Stuck::Blocked(_)) => work.undo_since(mark),
                Err(e) => return Err(e),
            }
        }
    }
    Err(Stuck::Blocked(Blocked::NoWindowCycles { x, y, z }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::puzzle::Puzzle;
    use crate::solution::Phase;

    #[test]
    fn swaps_leave_everything_else_in_place() {
        let p = Puzzle::parse("1 2 3 # 4\n5 # 6 7 8\n9 10 11 . .\n", "p").unwrap();
        let g = OpenCells::of_open(&p.start);
        for (x, y) in [(0, 10), (3, 8), (4, 5), (1, 2)] {
            let mut w = Work::new(p.start.clone(), Phase::Serial);
            swap(&mut w, &g, x, y).unwrap();
            let mut want = p.start.cells().to_vec();
            let (a, b) = (p.start.position(x).unwrap(), p.start.position(y).unwrap());
            want.swap(a, b);
            assert_eq!(w.board.cells(), &want[..], "swap {x} {y}");
            p.start.replay(&w.moves_since(0)).unwrap();
        }
    }

    #[test]
    fn three_cycles_in_a_block_with_one_blank() {
        // The 2-connected block of this board leaves out the pendant cell 8.
        let p = Puzzle::parse("1 2 3 4\n5 6 7 8\n9 # 10 .\n", "p").unwrap();
        let g = OpenCells::of_board(&p.start, |c| p.start.cell(c) != Cell::Wall && c != 8);
        for (x, y, z) in [(0, 9, 4), (7, 1, 6), (2, 3, 7)] {
            let mut w = Work::new(p.start.clone(), Phase::Serial);
            cycle3(&mut w, &g, x, y, z).unwrap();
            let mut want = p.start.cells().to_vec();
            let (a, b, c) = (
                p.start.position(x).unwrap(),
                p.start.position(y).unwrap(),
                p.start.position(z).unwrap(),
            );
            want[b] = Cell::Tile(x);
            want[c] = Cell::Tile(y);
            want[a] = Cell::Tile(z);
            assert_eq!(w.board.cells(), &want[..], "cycle {x} {y} {z}");
        }
    }
}
