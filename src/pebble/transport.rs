//! Unlabelled motion: putting the blanks on a chosen set of cells (which tile ends where does
//! not matter), and turning the tiles of a cycle to their goal.

use super::work::Work;
use crate::cells::OpenCells;
use crate::puzzle::Cell;
use crate::solution::Stuck;

fn is_blank(work: &Work, g: &OpenCells, v: usize) -> bool {
    work.board.cell(g.cell(v)) == Cell::Blank
}

/// Moves blanks inside the connected graph `g` until exactly the vertices with `target[v]` are
/// blank (as many as there are blanks in `g`). Each round carries the nearest spare blank to a
/// target cell along a shortest path: one move per tile on the path, and the tiles keep their
/// order along it.
///
/// # Errors
/// [`Stuck::Internal`] when `g` holds another number of blanks than targets.
///
/// # Complexity
/// `O(blanks · |g|)` time, at most `blanks · |g|` moves.
pub fn transport(work: &mut Work, g: &OpenCells, target: &[bool]) -> Result<(), Stuck> {
    let wanted = target.iter().filter(|&&t| t).count();
    let have = (0..g.len()).filter(|&v| is_blank(work, g, v)).count();
    if wanted != have {
        return Err(Stuck::Internal(format!(
            "{have} blanks cannot fill {wanted} goal blanks"
        )));
    }
    for b in 0..g.len() {
        if !target[b] || is_blank(work, g, b) {
            continue;
        }
        let path = g
            .path_to(b, |_| true, |v| is_blank(work, g, v) && !target[v])
            .ok_or_else(|| Stuck::Internal("a region that is not connected".into()))?;
        let cells: Vec<usize> = path.iter().rev().map(|&v| g.cell(v)).collect();
        work.carry_blank(&cells)?;
    }
    Ok(())
}

/// Solves a region (or block) whose cells form a cycle, given its goal contents by vertex:
/// turn the tiles around the cycle until one of them is home, then place the blanks along the
/// path that remains. The goal must keep the tiles' cyclic order (what the verdict checks).
///
/// # Errors
/// [`Stuck::Internal`] when `g` is no cycle or the goal has another cyclic order.
///
/// # Complexity
/// `O(cells²)` moves at most.
pub fn align_cycle(work: &mut Work, g: &OpenCells, goal: &[Cell]) -> Result<(), Stuck> {
    let order = g
        .cycle_order(0)
        .ok_or_else(|| Stuck::Internal("not a cycle".into()))?;
    let len = order.len();
    let Some(j) = (0..len).find(|&k| matches!(goal[order[k]], Cell::Tile(_))) else {
        return Ok(());
    };
    let Cell::Tile(anchor) = goal[order[j]] else {
        unreachable!("found a tile");
    };
    let index_of = |work: &Work| -> Result<usize, Stuck> {
        let cell = work
            .board
            .position(anchor)
            .ok_or_else(|| Stuck::Internal("anchor tile missing".into()))?;
        order
            .iter()
            .position(|&v| g.cell(v) == cell)
            .ok_or_else(|| Stuck::Internal("anchor tile off the cycle".into()))
    };
    let back = (index_of(work)? + len - j) % len;
    let (passes, forward) = if back <= len - back {
        (back, false)
    } else {
        (len - back, true)
    };
    for _ in 0..passes {
        // Walk one blank once around: every piece moves one step along the cycle.
        let q = (0..len)
            .find(|&k| is_blank(work, g, order[k]))
            .ok_or_else(|| Stuck::Internal("a cycle without a blank".into()))?;
        for s in 1..len {
            let (cur, prev) = if forward {
                (order[(q + len - s) % len], order[(q + len - s + 1) % len])
            } else {
                (order[(q + s) % len], order[(q + s - 1) % len])
            };
            if !is_blank(work, g, cur) {
                work.slide(g.cell(cur), g.cell(prev))?;
            }
        }
    }
    if index_of(work)? != j {
        return Err(Stuck::Internal("the cycle did not turn as planned".into()));
    }
    // The rest of the cycle is a path: placing the blanks keeps the tiles' order along it.
    let rest: Vec<usize> = (1..len).map(|s| g.cell(order[(j + s) % len])).collect();
    let path = OpenCells::new(work.board.rows(), work.board.cols(), rest.clone());
    let target: Vec<bool> = rest
        .iter()
        .map(|&c| goal[g.vertex(c).expect("on the cycle")] == Cell::Blank)
        .collect();
    transport(work, &path, &target)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::puzzle::Puzzle;
    use crate::solution::Phase;

    #[test]
    fn blanks_go_where_asked() {
        let p = Puzzle::parse("1 . 2\n3 # .\n4 5 6\n", "p").unwrap();
        let g = OpenCells::of_open(&p.start);
        let mut w = Work::new(p.start.clone(), Phase::Serial);
        let target: Vec<bool> = (0..g.len()).map(|v| [0, 8].contains(&g.cell(v))).collect();
        transport(&mut w, &g, &target).unwrap();
        assert_eq!(w.board.cell(0), Cell::Blank);
        assert_eq!(w.board.cell(8), Cell::Blank);
        p.start.replay(&w.moves_since(0)).unwrap();
    }

    #[test]
    fn cycles_turn_to_the_goal() {
        // A ring around a wall; the goal turns everything two cells clockwise.
        let q = Puzzle::parse("1 2 3\n8 # 4\n7 6 .\n\n7 8 1\n6 # 2\n. 4 3\n", "q").unwrap();
        let g = OpenCells::of_open(&q.start);
        let goal: Vec<Cell> = g.cells().iter().map(|&c| q.goal.cell(c)).collect();
        let mut w = Work::new(q.start.clone(), Phase::Serial);
        align_cycle(&mut w, &g, &goal).unwrap();
        assert_eq!(w.board, q.goal);
        q.verify(&w.moves_since(0)).unwrap();
    }
}
