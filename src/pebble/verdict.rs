//! The exact verdict on any board: is the goal reachable from the start?
//!
//! The board is decided region by region (a region is a connected set of open cells; tiles and
//! blanks never cross walls). In a region with `h` blanks:
//!
//! - `h = 0`: nothing moves; the region must already be the goal.
//! - the region is a cycle: tiles circulate but keep their cyclic order.
//! - `h = 1`: move the blank to the goal's blank cell along any path. With one blank a tile
//!   never passes a cut vertex (the blank would have to pass it first), so every tile stays in
//!   its *block*: root the block–cut tree at the blank; each block owns its vertices except the
//!   one toward the blank. Inside a block the blank's closed walks give: on a bridge, nothing;
//!   on a cycle, rotations of its tiles; on any other 2-connected block, exactly the even
//!   permutations of its tiles (Wilson 1974; the grid is bipartite, so the blank returns after
//!   an even number of moves and the exceptional θ₀ never occurs). Reachable iff every block
//!   holds its goal tiles in an allowed order.
//! - `h ≥ 2`, not a cycle: the reachable permutations are all permutations that keep every tile
//!   in its class of single-tile reachability (`reach`): a tile's start and goal states
//!   must be mutually reachable, and within a class any two tiles can be exchanged by
//!   conjugating a swap at a vertex of degree three or on a 2×2 square (Kornhauser, Miller and
//!   Spirakis 1984). This is the rule that handles trees, corridors and cut vertices.
//!
//! The rules are checked against exhaustive search over every arrangement of small boards
//! (`tests/solvability_exhaustive.rs`).

use super::reach::{Reach, TooLarge};
use super::structure::blocks;
use crate::cells::OpenCells;
use crate::puzzle::{Board, Cell, Puzzle, Solvability, TileId, Verdict};

/// One connected region of open cells.
#[derive(Debug, Clone)]
pub struct Region {
    /// The region as a graph (vertices number its cells in increasing cell order).
    pub graph: OpenCells,
}

/// The regions of a board's open cells, largest first. `O(cells)`.
pub fn regions(board: &Board) -> Vec<Region> {
    let all = OpenCells::of_open(board);
    let (comp, count) = all.components();
    let mut cells: Vec<Vec<usize>> = vec![Vec::new(); count];
    for v in 0..all.len() {
        cells[comp[v]].push(all.cell(v));
    }
    let mut out: Vec<Region> = cells
        .into_iter()
        .map(|c| Region {
            graph: OpenCells::new(board.rows(), board.cols(), c),
        })
        .collect();
    out.sort_by_key(|r| std::cmp::Reverse(r.graph.len()));
    out
}

/// What decided one region, for the summary sentence.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Rule {
    Full,
    Cycle,
    OneBlank,
    Classes,
}

/// Decides reachability exactly for any board (see the module documentation). `Unknown` only
/// when a region's single-tile reachability exceeds its memory limit
/// ([`MAX_KEYS`](super::MAX_KEYS)).
///
/// # Panics
/// When a tile of the goal board is missing from the start board (a `Puzzle` never has that).
///
/// # Complexity
/// `O(cells)` per region with one blank; with more, linear in the reachability keys (at most
/// `min(blanks, tiles) + 1` per component at each cut vertex).
pub fn decide(p: &Puzzle) -> Solvability {
    let say = |verdict, reason: String| Solvability { verdict, reason };
    let regions = regions(&p.start);
    let cols = p.cols();
    let at = |cell: usize| format!("(row {}, column {})", cell / cols, cell % cols);
    let label = |t: TileId| p.labels[t as usize].as_str();
    // Tiles and blanks stay in their region.
    let mut region_of = vec![usize::MAX; p.start.cells().len()];
    for (r, reg) in regions.iter().enumerate() {
        for &c in reg.graph.cells() {
            region_of[c] = r;
        }
    }
    for t in 0..p.tile_count() as TileId {
        let (a, b) = (
            p.start.position(t).expect("tile on start"),
            p.goal.position(t).expect("tile on goal"),
        );
        if region_of[a] != region_of[b] {
            return say(
                Verdict::Unsolvable,
                format!(
                    "walls split the board into {} regions and tile `{}` would have to cross from the region at {} to the one at {}",
                    regions.len(),
                    label(t),
                    at(a),
                    at(b)
                ),
            );
        }
    }
    let mut rules = Vec::new();
    for reg in &regions {
        let g = &reg.graph;
        let holes = (0..g.len())
            .filter(|&v| p.start.cell(g.cell(v)) == Cell::Blank)
            .count();
        if holes == g.len() {
            continue;
        }
        let outcome = if holes == 0 {
            full_region(p, g, &at).map(|()| Rule::Full)
        } else if g.is_cycle() {
            cycle_region(p, g, &at).map(|()| Rule::Cycle)
        } else if holes == 1 {
            one_blank_region(p, g, &at).map(|()| Rule::OneBlank)
        } else {
            match class_region(p, g, holes, &at) {
                Ok(r) => r.map(|()| Rule::Classes),
                Err(e) => {
                    return say(
                        Verdict::Unknown,
                        format!(
                            "the region at {} is too large to decide: {e}",
                            at(g.cell(0))
                        ),
                    );
                }
            }
        };
        match outcome {
            Ok(rule) => rules.push(rule),
            Err(reason) => return say(Verdict::Unsolvable, reason),
        }
    }
    say(Verdict::Solvable, summary(&regions, &rules))
}

fn summary(regions: &[Region], rules: &[Rule]) -> String {
    let mut parts = Vec::new();
    let count = |r: Rule| rules.iter().filter(|&&x| x == r).count();
    let mut kinds: Vec<Rule> = rules.to_vec();
    kinds.sort();
    kinds.dedup();
    for k in kinds {
        let n = count(k);
        let s = if n == 1 { "" } else { "s" };
        parts.push(match k {
            Rule::Full => format!("{n} region{s} without a blank already in the goal arrangement"),
            Rule::Cycle => format!("{n} cycle{s} where the goal keeps the tiles' cyclic order"),
            Rule::OneBlank => format!(
                "{n} region{s} with one blank where every block (2-connected piece) holds its goal tiles, in an even permutation where the block is not a cycle (Wilson 1974) and in the same cyclic order where it is"
            ),
            Rule::Classes => format!(
                "{n} region{s} with two or more blanks where every tile can reach its goal (exact single-tile reachability, which tiles may exchange places; Kornhauser, Miller and Spirakis 1984)"
            ),
        });
    }
    let head = if regions.len() == 1 {
        "the open cells form one region".to_string()
    } else {
        format!(
            "walls split the open cells into {} regions and every tile's goal is in its own region",
            regions.len()
        )
    };
    format!("{head}; {}", parts.join("; "))
}

fn full_region(p: &Puzzle, g: &OpenCells, at: &impl Fn(usize) -> String) -> Result<(), String> {
    for &c in g.cells() {
        if p.start.cell(c) != p.goal.cell(c) {
            return Err(format!(
                "the region at {} has no blank, so nothing in it can move, and it differs from the goal at {}",
                at(g.cell(0)),
                at(c)
            ));
        }
    }
    Ok(())
}

/// The tiles in cyclic order, read along `order`.
fn tiles_along(board: &Board, g: &OpenCells, order: &[usize]) -> Vec<Cell> {
    order
        .iter()
        .map(|&v| board.cell(g.cell(v)))
        .filter(|c| matches!(c, Cell::Tile(_)))
        .collect()
}

fn is_rotation(a: &[Cell], b: &[Cell]) -> bool {
    a.len() == b.len()
        && (a.is_empty() || (0..a.len()).any(|k| a[k..].iter().chain(&a[..k]).eq(b.iter())))
}

fn cycle_region(p: &Puzzle, g: &OpenCells, at: &impl Fn(usize) -> String) -> Result<(), String> {
    let order = g.cycle_order(0).expect("a cycle");
    if is_rotation(
        &tiles_along(&p.start, g, &order),
        &tiles_along(&p.goal, g, &order),
    ) {
        Ok(())
    } else {
        Err(format!(
            "the region at {} is a cycle of {} cells, where tiles keep their cyclic order, and the goal's order is different",
            at(g.cell(0)),
            g.len()
        ))
    }
}

/// The contents of the region's vertices after moving the single blank of `board` to vertex
/// `to` along a shortest path.
pub(crate) fn blank_moved(board: &Board, g: &OpenCells, to: usize) -> Vec<Cell> {
    let mut contents: Vec<Cell> = g.cells().iter().map(|&c| board.cell(c)).collect();
    let from = (0..g.len())
        .find(|&v| contents[v] == Cell::Blank)
        .expect("one blank");
    let path = g.path_to(from, |_| true, |v| v == to).expect("connected");
    for w in path.windows(2) {
        contents[w[0]] = contents[w[1]];
        contents[w[1]] = Cell::Blank;
    }
    contents
}

/// One block with its root (the vertex toward the blank) and the vertices it owns.
#[derive(Debug, Clone)]
pub(crate) struct OwnedBlock {
    /// All vertices of the block.
    pub vertices: Vec<usize>,
    /// The vertex toward the blank (the blank's own vertex for the blocks around it).
    pub root: usize,
    /// The block's vertices except the root.
    pub owned: Vec<usize>,
}

/// The blocks of `g` rooted toward vertex `omega`. `O(V)`.
pub(crate) fn rooted_blocks(g: &OpenCells, omega: usize) -> Vec<OwnedBlock> {
    let bs = blocks(g);
    let mut of_vertex: Vec<Vec<usize>> = vec![Vec::new(); g.len()];
    for (i, b) in bs.iter().enumerate() {
        for &v in b {
            of_vertex[v].push(i);
        }
    }
    let mut root = vec![usize::MAX; bs.len()];
    let mut queue = std::collections::VecDeque::new();
    for &b in &of_vertex[omega] {
        root[b] = omega;
        queue.push_back(b);
    }
    let mut order = Vec::new();
    while let Some(b) = queue.pop_front() {
        order.push(b);
        for &v in &bs[b] {
            if v == root[b] {
                continue;
            }
            for &other in &of_vertex[v] {
                if root[other] == usize::MAX {
                    root[other] = v;
                    queue.push_back(other);
                }
            }
        }
    }
    order
        .into_iter()
        .map(|b| OwnedBlock {
            vertices: bs[b].clone(),
            root: root[b],
            owned: bs[b].iter().copied().filter(|&v| v != root[b]).collect(),
        })
        .collect()
}

/// The order of a cycle block's vertices from its root, walking inside the block.
pub(crate) fn block_cycle(g: &OpenCells, block: &OwnedBlock) -> Option<Vec<usize>> {
    let inside = |v: usize| block.vertices.binary_search(&v).is_ok();
    if block.vertices.len() < 4
        || !block
            .vertices
            .iter()
            .all(|&v| g.neighbors(v).filter(|&w| inside(w)).count() == 2)
    {
        return None;
    }
    let mut order = vec![block.root];
    let mut prev = usize::MAX;
    while order.len() < block.vertices.len() {
        let x = *order.last().expect("non-empty");
        let next = g.neighbors(x).find(|&y| y != prev && inside(y))?;
        prev = x;
        order.push(next);
    }
    Some(order)
}

fn one_blank_region(
    p: &Puzzle,
    g: &OpenCells,
    at: &impl Fn(usize) -> String,
) -> Result<(), String> {
    let omega = (0..g.len())
        .find(|&v| p.goal.cell(g.cell(v)) == Cell::Blank)
        .expect("one goal blank");
    let now = blank_moved(&p.start, g, omega);
    let goal: Vec<Cell> = g.cells().iter().map(|&c| p.goal.cell(c)).collect();
    let blocks = rooted_blocks(g, omega);
    let mut owner = vec![usize::MAX; g.len()];
    for (i, b) in blocks.iter().enumerate() {
        for &v in &b.owned {
            owner[v] = i;
        }
    }
    // Where each tile's goal is.
    let mut goal_at = vec![usize::MAX; p.tile_count()];
    for (v, &c) in goal.iter().enumerate() {
        if let Cell::Tile(t) = c {
            goal_at[t as usize] = v;
        }
    }
    let label = |t: usize| p.labels[t].as_str();
    for v in 0..g.len() {
        if let Cell::Tile(t) = now[v] {
            let gv = goal_at[t as usize];
            if owner[v] != owner[gv] {
                return Err(format!(
                    "one blank: tile `{}` would have to pass a cut vertex to get from {} to its goal {}, and with a single blank no tile ever passes one (the blank would have to pass it first)",
                    label(t as usize),
                    at(p.start.position(t).expect("tile")),
                    at(g.cell(gv))
                ));
            }
        }
    }
    for b in &blocks {
        if b.owned.len() <= 1 {
            continue;
        }
        if let Some(order) = block_cycle(g, b) {
            let seq = |c: &[Cell]| -> Vec<Cell> { order[1..].iter().map(|&v| c[v]).collect() };
            if !is_rotation(&seq(&now), &seq(&goal)) {
                return Err(format!(
                    "one blank: the tiles on the cycle of {} cells through {} can only rotate, and the goal's cyclic order is different",
                    b.vertices.len(),
                    at(g.cell(b.root))
                ));
            }
            continue;
        }
        // Parity of the permutation taking each owned tile to its goal.
        let mut seen = vec![false; g.len()];
        let mut odd = false;
        for &v in &b.owned {
            if seen[v] {
                continue;
            }
            let mut len = 0;
            let mut x = v;
            while !seen[x] {
                seen[x] = true;
                let Cell::Tile(t) = now[x] else {
                    unreachable!("owned vertices hold tiles")
                };
                x = goal_at[t as usize];
                len += 1;
            }
            if len % 2 == 0 {
                odd = !odd;
            }
        }
        if odd {
            return Err(format!(
                "one blank: in the 2-connected block of {} cells through {} the tiles must undergo an odd permutation, but the blank returns after an even number of moves (the grid is bipartite), so only even ones are reachable (Wilson 1974)",
                b.vertices.len(),
                at(g.cell(b.root))
            ));
        }
    }
    Ok(())
}

fn class_region(
    p: &Puzzle,
    g: &OpenCells,
    holes: usize,
    at: &impl Fn(usize) -> String,
) -> Result<Result<(), String>, TooLarge> {
    let reach = Reach::new(g, holes)?;
    let mut tiles = Vec::new();
    let mut goals = Vec::new();
    let mut ids = Vec::new();
    for v in 0..g.len() {
        if let Cell::Tile(t) = p.start.cell(g.cell(v)) {
            tiles.push(v);
            goals.push(
                g.vertex(p.goal.position(t).expect("tile"))
                    .expect("same region"),
            );
            ids.push(t);
        }
    }
    let start_blank = |v: usize| p.start.cell(g.cell(v)) == Cell::Blank;
    let goal_blank = |v: usize| p.goal.cell(g.cell(v)) == Cell::Blank;
    let a = reach.classes(&tiles, start_blank);
    let b = reach.classes(&goals, goal_blank);
    for k in 0..tiles.len() {
        if a[k] != b[k] {
            return Ok(Err(format!(
                "with {holes} blanks in its region, tile `{}` cannot get from {} to its goal {}: the tiles it would have to pass cannot be moved out of its way (corridors and dead ends longer than the blanks allow)",
                p.labels[ids[k] as usize],
                at(g.cell(tiles[k])),
                at(g.cell(goals[k]))
            )));
        }
    }
    Ok(Ok(()))
}
