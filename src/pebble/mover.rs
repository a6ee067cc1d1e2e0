//! Moving one tile to a chosen cell, exactly: a breadth-first search over the reachability keys
//! of [`super::reach`] finds a sequence of abstract steps whenever one exists, and each step is
//! carried out by moving blanks inside the components the tile separates (the other tiles are
//! unlabelled and may move anywhere in the graph given) and then sliding the tile.

use crate::solution::Blocked;
use std::collections::VecDeque;

use super::reach::{Layout, companion_range, step_targets};
use super::work::Work;
use crate::cells::OpenCells;
use crate::puzzle::{Cell, TileId};
use crate::solution::Stuck;

/// How the search reached a key.
#[derive(Debug, Clone, Copy)]
enum Via {
    Start,
    /// The tile stepped from the parent key's vertex to `w`.
    Step(usize),
    /// The tile stepped into component `i` and back, to rearrange the blanks of the others.
    Bounce(usize),
}

fn is_blank(work: &Work, g: &OpenCells, v: usize) -> bool {
    work.board.cell(g.cell(v)) == Cell::Blank
}

/// Blank counts per component of `g − u` on the current board.
fn counts_at(work: &Work, g: &OpenCells, layout: &Layout, u: usize, holes: usize) -> Vec<usize> {
    let prefix = layout.sep.prefix_counts(|v| is_blank(work, g, v));
    layout.sep.counts(u, &prefix, holes)
}

/// Moves `tile` to vertex `target` of `g` (the cells the planner may use; the tile must be on
/// one of them, `g` connected). Other tiles in `g` may move; nothing outside `g` does.
///
/// # Errors
/// [`Stuck::Blocked`] when no sequence of moves inside `g` brings the tile there.
///
/// # Complexity
/// One search over the reachability keys (linear in them), then per abstract step a few blank
/// transports of `O(|g|)` each.
pub fn move_tile(work: &mut Work, g: &OpenCells, tile: TileId, target: usize) -> Result<(), Stuck> {
    move_tile_leaving(work, g, tile, target, &[])
}

/// [`move_tile`], ending in a state where every vertex of `needs` can be made blank without
/// moving the tile again: each component of `g − target` holds at least as many blanks as it
/// has vertices in `needs`.
///
/// # Errors
/// [`Stuck::Blocked`] when no such state is reachable inside `g`.
pub fn move_tile_leaving(
    work: &mut Work,
    g: &OpenCells,
    tile: TileId,
    target: usize,
    needs: &[usize],
) -> Result<(), Stuck> {
    let start = work
        .board
        .position(tile)
        .and_then(|c| g.vertex(c))
        .ok_or_else(|| Stuck::Internal(format!("tile {tile} is not in the graph")))?;
    if start == target && needs.is_empty() {
        return Ok(());
    }
    let holes = (0..g.len()).filter(|&v| is_blank(work, g, v)).count();
    if holes == 0 {
        return Err(Stuck::Blocked(Blocked::NoBlank));
    }
    let layout = Layout::new(g, holes).map_err(|e| {
        Stuck::Blocked(Blocked::LayoutTooLarge {
            keys: e.keys,
            limit: e.limit,
        })
    })?;
    let sep = &layout.sep;
    // Blanks needed per component of g − target.
    let m = sep.components(target);
    let mut need = vec![0usize; m.max(1)];
    for &v in needs {
        if v == target {
            return Err(Stuck::Blocked(Blocked::TargetMustStayFilled));
        }
        need[if m <= 1 {
            0
        } else {
            sep.component_of(target, v)
        }] += 1;
    }
    let sizes: Vec<usize> = (0..m).map(|j| sep.component_size(target, j)).collect();
    let accept = |u: usize, i: usize, k: usize| -> bool {
        if u != target {
            return false;
        }
        if m <= 1 {
            return need[0] <= holes;
        }
        let others: usize = (0..m).filter(|&j| j != i).map(|j| need[j]).sum();
        k >= need[i] && others <= holes - k && (0..m).all(|j| need[j] <= sizes[j])
    };
    let counts = counts_at(work, g, &layout, start, holes);
    let key0 = layout
        .key_of(start, &counts)
        .ok_or_else(|| Stuck::Internal("a state without a key".into()))?;
    let satisfied = |work: &Work| -> bool {
        m <= 1 || {
            let c = counts_at(work, g, &layout, target, holes);
            (0..m).all(|j| c[j] >= need[j])
        }
    };
    if start == target && satisfied(work) {
        return Ok(());
    }
    let path = search(g, &layout, key0, &accept).ok_or({
        Stuck::Blocked(Blocked::CannotReach {
            tile,
            vertex: target,
        })
    })?;
    let mut last = key0;
    for (from, to, via) in path {
        match via {
            Via::Step(w) => step(work, g, &layout, from, to, w)?,
            Via::Bounce(i) => bounce(work, g, &layout, from, to, i)?,
            Via::Start => {}
        }
        last = to;
    }
    if !satisfied(work) {
        // The accepted key fixes one component's blanks; a bounce into it sets the others.
        let (u, i, _) = layout.decode(last);
        debug_assert_eq!(u, target);
        let mut min = need.clone();
        min[i] = 0;
        bounce_with(work, g, &layout, u, i, vec![usize::MAX; m], &min)?;
    }
    Ok(())
}

/// Breadth-first search from `key0` to any key on vertex `target`; the transitions in order.
fn search(
    g: &OpenCells,
    layout: &Layout,
    key0: usize,
    accept: &impl Fn(usize, usize, usize) -> bool,
) -> Option<Vec<(usize, usize, Via)>> {
    let total = layout.total;
    let mut jump: Vec<u32> = (0..total as u32).collect();
    let mut parent = vec![u32::MAX; total];
    let mut via = vec![Via::Start; total];
    let mut queue = VecDeque::new();
    let visit_one = |jump: &mut Vec<u32>, k: usize| {
        jump[k] = (k + 1).min(total) as u32;
    };
    visit_one(&mut jump, key0);
    parent[key0] = key0 as u32;
    queue.push_back(key0);
    let mut targets = Vec::new();
    let sep = &layout.sep;
    let h = layout.holes;
    let mut found = {
        let (u, i, k) = layout.decode(key0);
        accept(u, i, k).then_some(key0)
    };
    'bfs: while let Some(key) = queue.pop_front() {
        if found.is_some() {
            break;
        }
        let (u, i, k) = layout.decode(key);
        let mut visit = |fam_key_lo: usize,
                         fam_key_hi: usize,
                         how: Via,
                         jump: &mut Vec<u32>,
                         queue: &mut VecDeque<usize>|
         -> Option<usize> {
            let mut x = next_open(jump, fam_key_lo);
            while x <= fam_key_hi && x < total {
                parent[x] = key as u32;
                via[x] = how;
                jump[x] = (x + 1).min(total) as u32;
                let (xu, xi, xk) = layout.decode(x);
                if accept(xu, xi, xk) {
                    return Some(x);
                }
                queue.push_back(x);
                x = next_open(jump, x + 1);
            }
            None
        };
        let m = sep.components(u);
        if m >= 2 {
            let sizes = sep.component_sizes(u);
            for j in 0..m {
                if j == i {
                    continue;
                }
                let (lo, hi) = companion_range(&sizes, h, i, k, j);
                let fj = layout.family(u, j);
                if let Some((lo, hi)) = fj.clamp(lo.max(1), hi) {
                    let (a, b) = (fj.key(lo).expect("clamped"), fj.key(hi).expect("clamped"));
                    if let Some(hit) = visit(a, b, Via::Bounce(i), &mut jump, &mut queue) {
                        found = Some(hit);
                        break 'bfs;
                    }
                }
            }
        }
        for w in g.neighbors(u) {
            if m >= 2 && sep.component_of(u, w) != i {
                continue;
            }
            step_targets(g, layout, u, k, w, &mut targets);
            for &(j, lo, hi) in &targets {
                let fj = layout.family(w, j);
                let (a, b) = (fj.key(lo).expect("clamped"), fj.key(hi).expect("clamped"));
                if let Some(hit) = visit(a, b, Via::Step(w), &mut jump, &mut queue) {
                    found = Some(hit);
                    break 'bfs;
                }
            }
        }
    }
    Some(transitions(&parent, &via, key0, found?))
}

/// The transitions `(from, to, how)` from `key0` to `end` along the search's parents.
fn transitions(parent: &[u32], via: &[Via], key0: usize, end: usize) -> Vec<(usize, usize, Via)> {
    let mut at = end;
    let mut out = Vec::new();
    while at != key0 {
        let p = parent[at] as usize;
        out.push((p, at, via[at]));
        at = p;
    }
    out.reverse();
    out
}

fn next_open(jump: &mut [u32], x: usize) -> usize {
    let n = jump.len();
    if x >= n {
        return n;
    }
    let mut root = x;
    while root < n && jump[root] as usize != root {
        root = jump[root] as usize;
    }
    let mut y = x;
    while y < n && jump[y] as usize != y {
        let next = jump[y] as usize;
        jump[y] = root as u32;
        y = next;
    }
    root
}

/// Carries out a step of the tile from `from`'s vertex `u` to the neighbour `w`, landing in
/// key `to`.
fn step(
    work: &mut Work,
    g: &OpenCells,
    layout: &Layout,
    from: usize,
    to: usize,
    w: usize,
) -> Result<(), Stuck> {
    let sep = &layout.sep;
    let h = layout.holes;
    let (u, i, k) = layout.decode(from);
    let (w2, j, val) = layout.decode(to);
    debug_assert_eq!(w, w2);
    let mu = sep.components(u);
    let in_k = |v: usize| v != u && (mu == 1 || sep.component_of(u, v) == i);
    let mw = sep.components(w);
    let c = sep.component_of(w, u);
    // Parts of K − w: the components of G − w met inside K (C's part is K ∩ C).
    let mut cap = vec![0usize; mw];
    let mut cur = vec![0usize; mw];
    let mut part = vec![u32::MAX; g.len()];
    for (v, slot) in part.iter_mut().enumerate() {
        if v == w || !in_k(v) {
            continue;
        }
        let p = sep.component_of(w, v);
        *slot = p as u32;
        cap[p] += 1;
        if is_blank(work, g, v) {
            cur[p] += 1;
        }
    }
    let mut desired = vec![usize::MAX; mw];
    if j == c {
        desired[c] = val - (h - k) - 1;
    } else {
        desired[j] = val;
    }
    fill(&mut desired, &cur, &cap, k - 1)?;
    arrange(work, g, &part, &desired, Some(w))?;
    work.slide(g.cell(u), g.cell(w))
}

/// Carries out a bounce: the tile on `u` steps into component `i` and back, and meanwhile the
/// blanks of the other components are rearranged to land in key `to`.
fn bounce(
    work: &mut Work,
    g: &OpenCells,
    layout: &Layout,
    from: usize,
    to: usize,
    i: usize,
) -> Result<(), Stuck> {
    let (u, _, _) = layout.decode(from);
    let (_, j, b) = layout.decode(to);
    let m = layout.sep.components(u);
    let mut desired = vec![usize::MAX; m];
    desired[j] = b;
    bounce_with(work, g, layout, u, i, desired, &vec![0; m])
}

/// The tile on `u` steps into component `i` and back; meanwhile the blanks of the other
/// components of `G − u` are rearranged to `desired` (entries `usize::MAX` free, at least
/// `min`; component `i` keeps its count).
fn bounce_with(
    work: &mut Work,
    g: &OpenCells,
    layout: &Layout,
    u: usize,
    i: usize,
    mut desired: Vec<usize>,
    min: &[usize],
) -> Result<(), Stuck> {
    let sep = &layout.sep;
    // Step into component i, preferring a neighbour that is already blank.
    let w = g
        .neighbors(u)
        .filter(|&v| sep.component_of(u, v) == i)
        .min_by_key(|&v| !is_blank(work, g, v))
        .ok_or_else(|| Stuck::Internal("a bounce into an empty component".into()))?;
    if !is_blank(work, g, w) {
        let inside = |v: usize| v != u && sep.component_of(u, v) == i;
        let path = g
            .path_to(w, inside, |v| is_blank(work, g, v))
            .ok_or_else(|| Stuck::Internal("no blank in the bounce component".into()))?;
        let cells: Vec<usize> = path.iter().rev().map(|&v| g.cell(v)).collect();
        work.carry_blank(&cells)?;
    }
    work.slide(g.cell(u), g.cell(w))?;
    // Now in G − w: the component containing u holds u (blank) and every other component of
    // G − u, and possibly part of component i. Rearrange its blanks by component of G − u.
    let cw = sep.component_of(w, u);
    let m = sep.components(u);
    let mut cap = vec![0usize; m];
    let mut cur = vec![0usize; m];
    let mut part = vec![u32::MAX; g.len()];
    for (v, slot) in part.iter_mut().enumerate() {
        if v == u || v == w || sep.component_of(w, v) != cw {
            continue;
        }
        let p = sep.component_of(u, v);
        *slot = p as u32;
        cap[p] += 1;
        if is_blank(work, g, v) {
            cur[p] += 1;
        }
    }
    let total: usize = cur.iter().sum::<usize>() + usize::from(is_blank(work, g, u));
    desired[i] = cur[i];
    fill_at_least(&mut desired, min, &cur, &cap, total - 1)?;
    arrange(work, g, &part, &desired, Some(u))?;
    work.slide(g.cell(w), g.cell(u))
}

/// Completes `desired` (entries `usize::MAX` are free) so that it sums to `total` within the
/// capacities and at least `min`, keeping free entries near their current values.
fn fill_at_least(
    desired: &mut [usize],
    min: &[usize],
    cur: &[usize],
    cap: &[usize],
    total: usize,
) -> Result<(), Stuck> {
    let free: Vec<usize> = (0..desired.len())
        .filter(|&p| desired[p] == usize::MAX)
        .collect();
    for &p in &free {
        desired[p] = cur[p].max(min[p]).min(cap[p]);
    }
    let mut sum: usize = desired.iter().sum();
    for &p in &free {
        while sum > total && desired[p] > min[p] {
            desired[p] -= 1;
            sum -= 1;
        }
    }
    for &p in &free {
        while sum < total && desired[p] < cap[p] {
            desired[p] += 1;
            sum += 1;
        }
    }
    if sum != total || (0..desired.len()).any(|p| desired[p] > cap[p] || desired[p] < min[p]) {
        return Err(Stuck::Internal("infeasible blank counts".into()));
    }
    Ok(())
}

/// [`fill_at_least`] without lower bounds.
fn fill(desired: &mut [usize], cur: &[usize], cap: &[usize], total: usize) -> Result<(), Stuck> {
    let zero = vec![0; desired.len()];
    fill_at_least(desired, &zero, cur, cap, total)
}

/// Moves blanks among the vertices with a part (`part[v] != u32::MAX`) until part `p` holds
/// `desired[p]` blanks and `must` (a vertex without a part) is blank. Blanks are carried along
/// shortest paths inside the parts and `must`; nothing else moves.
fn arrange(
    work: &mut Work,
    g: &OpenCells,
    part: &[u32],
    desired: &[usize],
    must: Option<usize>,
) -> Result<(), Stuck> {
    let member = |v: usize| part[v] != u32::MAX || Some(v) == must;
    let count = |work: &Work| -> Vec<usize> {
        let mut cur = vec![0usize; desired.len()];
        for v in 0..g.len() {
            if part[v] != u32::MAX && is_blank(work, g, v) {
                cur[part[v] as usize] += 1;
            }
        }
        cur
    };
    let carry = |work: &mut Work, path: Vec<usize>| -> Result<(), Stuck> {
        let cells: Vec<usize> = path.iter().map(|&v| g.cell(v)).collect();
        work.carry_blank(&cells)
    };
    if let Some(m) = must
        && !is_blank(work, g, m)
    {
        let cur = count(work);
        let surplus = |v: usize| {
            part[v] != u32::MAX
                && is_blank(work, g, v)
                && cur[part[v] as usize] > desired[part[v] as usize]
        };
        let path = g
            .path_to(m, member, surplus)
            .ok_or_else(|| Stuck::Internal("no spare blank for the step".into()))?;
        carry(work, path.into_iter().rev().collect())?;
    }
    loop {
        let cur = count(work);
        let Some(p) = (0..desired.len()).find(|&p| cur[p] < desired[p]) else {
            break;
        };
        // The nearest surplus blank to any tile of part p: search from the tiles of p.
        let is_surplus = |v: usize| {
            part[v] != u32::MAX
                && is_blank(work, g, v)
                && cur[part[v] as usize] > desired[part[v] as usize]
        };
        let sources: Vec<usize> = (0..g.len())
            .filter(|&v| part[v] == p as u32 && !is_blank(work, g, v))
            .collect();
        let mut best: Option<Vec<usize>> = None;
        for &s in &sources {
            if let Some(path) = g.path_to(s, member, is_surplus)
                && best.as_ref().is_none_or(|b| path.len() < b.len())
            {
                best = Some(path);
                if best.as_ref().is_some_and(|b| b.len() <= 2) {
                    break;
                }
            }
        }
        let path = best.ok_or_else(|| Stuck::Internal("no surplus blank".into()))?;
        carry(work, path.into_iter().rev().collect())?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pebble::reach::Reach;
    use crate::puzzle::Puzzle;
    use crate::solution::Phase;

    /// Moves every tile to every vertex its class allows, on boards with corridors and cut
    /// vertices, and checks the mover succeeds exactly where the classes say it can.
    fn check(text: &str) {
        let p = Puzzle::parse(text, "p").unwrap();
        let g = OpenCells::of_board(&p.start, |c| p.start.cell(c) != Cell::Wall);
        let holes = p.blank_count();
        let reach = Reach::new(&g, holes).unwrap();
        for t in 0..p.tile_count() as TileId {
            for target in 0..g.len() {
                let mut work = Work::new(p.start.clone(), Phase::Serial);
                let ok = move_tile(&mut work, &g, t, target).is_ok();
                // Reachable iff some blank placement with the tile on target shares its class.
                let u0 = g.vertex(p.start.position(t).unwrap()).unwrap();
                let c0 = reach.class(u0, |v| p.start.cell(g.cell(v)) == Cell::Blank);
                assert_eq!(
                    ok,
                    reach.can_reach(c0, target),
                    "{text}: tile {t} to {target}"
                );
                if ok {
                    assert_eq!(
                        work.board.position(t),
                        Some(g.cell(target)),
                        "{text} tile {t}"
                    );
                    let c1 = reach.class(target, |v| work.board.cell(g.cell(v)) == Cell::Blank);
                    assert_eq!(c0, c1, "{text}: tile {t} to {target} left its class");
                    p.start.replay(&work.moves_since(0)).unwrap();
                }
            }
        }
    }

    #[test]
    fn moves_tiles_through_corridors_and_cut_vertices() {
        for text in [
            "1 2 3 4 5 .\n",
            "# 1 #\n2 3 4\n# 5 #\n# . #\n",
            "1 2 # 3 4\n5 6 7 8 .\n",
            "1 2 3\n4 # 5\n6 7 8\n# . #\n",
            "1 # 2 # 3\n4 5 6 7 8\n# . # 9 .\n",
            "1 2 3 4 5\n# # 6 # #\n. . 7 8 .\n",
        ] {
            check(text);
        }
    }
}
