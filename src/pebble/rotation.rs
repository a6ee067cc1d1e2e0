//! 3-cycles in any 2-connected block with one blank, from the blank's closed walks.
//!
//! With the blank resting on a base vertex, every closed walk of the blank permutes the tiles;
//! the walks around the fundamental cycles of a breadth-first tree generate all of them (the
//! cycle space), and on a 2-connected bipartite block that is not a cycle they give exactly the
//! even permutations (Wilson 1974). Two rotations of a θ-subgraph (two cycles sharing a path)
//! have a commutator that moves two or three pairs of tiles near the θ's branch vertex; from a
//! double transposition `(p q)(r s)` and a conjugate `(p q)(r t)` (found by breadth-first search
//! over words, tracking four tiles) their product is the 3-cycle `(r s t)`. Any other 3-cycle
//! is that one conjugated by a word found by breadth-first search tracking three tiles.
//!
//! This is the planner's complete fallback for blocks where no 2×3 window works (thin rings
//! with crossing corridors, narrow strips). Words are closed walks of the blank, so the moves
//! they cost are their lengths.

use crate::solution::Blocked;
use std::collections::VecDeque;

use ahash::AHashMap;

use super::work::Work;
use crate::cells::OpenCells;
use crate::solution::Stuck;

const BLANK: u32 = u32::MAX;

/// The generators and a 3-cycle of one block (see the module documentation).
#[derive(Debug, Clone)]
pub struct Rotations {
    base: usize,
    /// Generator walks (vertex sequences from `base` back to `base`); generator `2k` is walk `k`
    /// forwards, `2k + 1` backwards.
    walks: Vec<Vec<usize>>,
    /// `perms[g][v]`: where generator `g` takes the tile on `v`.
    perms: Vec<Vec<u32>>,
    /// A closed walk whose net effect is the 3-cycle `support[0] → support[1] → support[2]`.
    three: Vec<usize>,
    support: [usize; 3],
}

/// Where a closed walk of the blank from `base` takes the tile on each vertex.
fn walk_perm(n: usize, base: usize, walk: &[usize]) -> Vec<u32> {
    let mut content: Vec<u32> = (0..n as u32).collect();
    content[base] = BLANK;
    for w in walk.windows(2) {
        let (c, d) = (w[0], w[1]);
        content[c] = content[d];
        content[d] = BLANK;
    }
    let mut perm = vec![0u32; n];
    for (v, &x) in content.iter().enumerate() {
        if x != BLANK {
            perm[x as usize] = v as u32;
        }
    }
    perm[base] = base as u32;
    perm
}

fn reversed(walk: &[usize]) -> Vec<usize> {
    walk.iter().rev().copied().collect()
}

/// Concatenates closed walks from the same base.
fn concat(parts: &[&[usize]]) -> Vec<usize> {
    let mut out: Vec<usize> = Vec::new();
    for p in parts {
        if out.is_empty() {
            out.extend_from_slice(p);
        } else {
            out.extend_from_slice(&p[1..]);
        }
    }
    out
}

fn support(perm: &[u32]) -> Vec<usize> {
    (0..perm.len()).filter(|&v| perm[v] as usize != v).collect()
}

impl Rotations {
    /// The generators of block `g` with the blank resting on `base`, and a 3-cycle. `None` when
    /// the block is a cycle or too small to have one.
    pub fn new(g: &OpenCells, base: usize) -> Option<Rotations> {
        let n = g.len();
        // Breadth-first tree from the base.
        let mut parent = vec![usize::MAX; n];
        parent[base] = base;
        let mut queue = VecDeque::from([base]);
        while let Some(x) = queue.pop_front() {
            for y in g.neighbors(x) {
                if parent[y] == usize::MAX {
                    parent[y] = x;
                    queue.push_back(y);
                }
            }
        }
        let to_base = |mut v: usize| {
            let mut p = vec![v];
            while v != base {
                v = parent[v];
                p.push(v);
            }
            p
        };
        let mut walks = Vec::new();
        for x in 0..n {
            for y in g.neighbors(x) {
                if x < y && parent[y] != x && parent[x] != y {
                    let there = reversed(&to_base(x));
                    let back = to_base(y);
                    let mut w = there;
                    w.extend(back);
                    walks.push(w);
                }
            }
        }
        if walks.len() < 2 {
            return None;
        }
        let mut perms = Vec::with_capacity(2 * walks.len());
        for w in &walks {
            perms.push(walk_perm(n, base, w));
            perms.push(walk_perm(n, base, &reversed(w)));
        }
        let (three, support) = three_cycle(g, base)?;
        Some(Rotations {
            base,
            walks,
            perms,
            three,
            support,
        })
    }

    /// The closed walk of generator `k`.
    fn generator_walk(&self, k: usize) -> Vec<usize> {
        if k % 2 == 0 {
            self.walks[k / 2].clone()
        } else {
            reversed(&self.walks[k / 2])
        }
    }

    /// Cycles the tiles on vertices `a`, `b`, `c`: the tile on `a` goes to `b`, `b`'s to `c`,
    /// `c`'s to `a`. The blank must rest on the base.
    ///
    /// # Errors
    /// [`Stuck::Blocked`] when the search for a conjugating word exceeds its limit.
    pub fn cycle3(
        &self,
        work: &mut Work,
        g: &OpenCells,
        a: usize,
        b: usize,
        c: usize,
    ) -> Result<(), Stuck> {
        let n = g.len();
        if n.pow(3) > 40_000_000 {
            return Err(Stuck::Blocked(Blocked::BlockTooLarge));
        }
        let [s1, s2, s3] = self.support;
        let encode = |x: usize, y: usize, z: usize| (x * n + y) * n + z;
        let targets = [encode(s1, s2, s3), encode(s2, s3, s1), encode(s3, s1, s2)];
        let start = encode(a, b, c);
        let mut parent: AHashMap<usize, (usize, u32)> = AHashMap::new();
        parent.insert(start, (start, u32::MAX));
        let mut queue = VecDeque::from([start]);
        let mut found = targets.contains(&start).then_some(start);
        'bfs: while let Some(s) = queue.pop_front() {
            if found.is_some() {
                break;
            }
            let (x, y, z) = (s / (n * n), s / n % n, s % n);
            for (k, p) in self.perms.iter().enumerate() {
                let t = encode(p[x] as usize, p[y] as usize, p[z] as usize);
                if let std::collections::hash_map::Entry::Vacant(e) = parent.entry(t) {
                    e.insert((s, k as u32));
                    if targets.contains(&t) {
                        found = Some(t);
                        break 'bfs;
                    }
                    queue.push_back(t);
                }
            }
        }
        let end = found.ok_or(Stuck::Blocked(Blocked::NoRotationWord))?;
        let mut gens = Vec::new();
        let mut at = end;
        while at != start {
            let (p, k) = parent[&at];
            gens.push(k as usize);
            at = p;
        }
        gens.reverse();
        let mut u: Vec<usize> = vec![self.base];
        for &k in &gens {
            u = concat(&[&u, &self.generator_walk(k)]);
        }
        let walk = concat(&[&u, &self.three, &reversed(&u)]);
        debug_assert_eq!(walk.first(), Some(&self.base));
        for w in walk.windows(2) {
            work.slide(g.cell(w[1]), g.cell(w[0]))?;
        }
        Ok(())
    }
}

/// A closed walk that is a 3-cycle, and its support in cycle order.
fn three_cycle(g: &OpenCells, base: usize) -> Option<(Vec<usize>, [usize; 3])> {
    let n = g.len();
    let (alpha, beta) = theta_rotations(g, base)?;
    let d = concat(&[&alpha, &beta, &reversed(&alpha), &reversed(&beta)]);
    let dp = walk_perm(n, base, &d);
    let sup = support(&dp);
    let cycle_of = |walk: &Vec<usize>| -> Option<(Vec<usize>, [usize; 3])> {
        let p = walk_perm(n, base, walk);
        let s = support(&p);
        if s.len() != 3 {
            return None;
        }
        let c1 = s[0];
        let c2 = p[c1] as usize;
        let c3 = p[c2] as usize;
        (p[c3] as usize == c1).then(|| (walk.clone(), [c1, c2, c3]))
    };
    if sup.len() == 3 {
        return cycle_of(&d);
    }
    if sup.len() != 4 {
        return None;
    }
    // d = (p q)(r s): find a word v in the θ's rotations fixing p, q, r and moving s; then
    // d followed by v⁻¹ d v is the 3-cycle (r s t). The rotations act on the θ only, so the
    // search tracks four of its tiles.
    let gens: Vec<Vec<usize>> = vec![
        alpha.clone(),
        reversed(&alpha),
        beta.clone(),
        reversed(&beta),
    ];
    let perms: Vec<Vec<u32>> = gens.iter().map(|w| walk_perm(n, base, w)).collect();
    let p0 = sup[0];
    let q0 = dp[p0] as usize;
    let r0 = sup.iter().copied().find(|&x| x != p0 && x != q0)?;
    let s0 = dp[r0] as usize;
    let key = |a: usize, b: usize, c: usize, e: usize| ((a * n + b) * n + c) * n + e;
    let start = key(p0, q0, r0, s0);
    let mut parent: AHashMap<usize, (usize, u32)> = AHashMap::new();
    parent.insert(start, (start, u32::MAX));
    let mut queue = VecDeque::from([start]);
    let mut found = None;
    'bfs: while let Some(st) = queue.pop_front() {
        let (a, b, c, e) = (st / (n * n * n), st / (n * n) % n, st / n % n, st % n);
        for (k, p) in perms.iter().enumerate() {
            let (a2, b2, c2, e2) = (p[a] as usize, p[b] as usize, p[c] as usize, p[e] as usize);
            let t = key(a2, b2, c2, e2);
            if let std::collections::hash_map::Entry::Vacant(en) = parent.entry(t) {
                en.insert((st, k as u32));
                if a2 == p0 && b2 == q0 && c2 == r0 && e2 != s0 {
                    found = Some(t);
                    break 'bfs;
                }
                if parent.len() > 20_000_000 {
                    return None;
                }
                queue.push_back(t);
            }
        }
    }
    let mut at = found?;
    let mut letters = Vec::new();
    while at != start {
        let (p, k) = parent[&at];
        letters.push(k as usize);
        at = p;
    }
    letters.reverse();
    let mut v: Vec<usize> = vec![base];
    for &k in &letters {
        v = concat(&[&v, &gens[k]]);
    }
    let walk = concat(&[&d, &reversed(&v), &d, &v]);
    cycle_of(&walk)
}

/// The two rotations of a θ-subgraph (two cycles sharing a path) through a vertex of degree
/// three, as closed walks of the blank from `base`.
fn theta_rotations(g: &OpenCells, base: usize) -> Option<(Vec<usize>, Vec<usize>)> {
    let b = (0..g.len()).find(|&v| g.degree(v) >= 3)?;
    let nb: Vec<usize> = g.neighbors(b).collect();
    let (n1, n2, n3) = (nb[0], nb[1], nb[2]);
    // A cycle through n1, b, n2 (a path from n1 to n2 avoiding b), and an ear from n3.
    let q = g.path_to(n1, |v| v != b, |v| v == n2)?;
    let on_q = |v: usize| q.contains(&v);
    let ear = g.path_to(n3, |v| v != b, on_q)?;
    let c = *ear.last()?;
    let ci = q.iter().position(|&v| v == c)?;
    // Rotation A: b → n1 … c (along q) → back along the ear to n3 → b.
    let mut rot_a = vec![b];
    rot_a.extend_from_slice(&q[..=ci]);
    rot_a.extend(ear.iter().rev().skip(1));
    rot_a.push(b);
    // Rotation B: b → n2 … c (along q backwards) → ear back → b.
    let mut rot_b = vec![b];
    rot_b.extend(q[ci..].iter().rev());
    rot_b.extend(ear.iter().rev().skip(1));
    rot_b.push(b);
    let path = g.path_to(base, |_| true, |v| v == b)?;
    let back = reversed(&path);
    Some((
        concat(&[&path, &rot_a, &back]),
        concat(&[&path, &rot_b, &back]),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::puzzle::{Cell, Puzzle};
    use crate::solution::Phase;

    #[test]
    fn three_cycles_on_a_thin_theta() {
        // Two rings sharing a column: no 2×3 window anywhere.
        let p = Puzzle::parse("1 2 3 4 5\n6 # 7 # 8\n9 10 11 12 .\n", "p").unwrap();
        let g = OpenCells::of_open(&p.start);
        let base = g.vertex(14).unwrap();
        let rot = Rotations::new(&g, base).expect("a θ has 3-cycles");
        for (a, b, c) in [(0, 1, 2), (0, 9, 13), (5, 12, 3), (7, 10, 11)] {
            let (a, b, c) = (
                g.vertex(a).unwrap(),
                g.vertex(b).unwrap(),
                g.vertex(c).unwrap(),
            );
            let mut w = Work::new(p.start.clone(), Phase::Exchange);
            rot.cycle3(&mut w, &g, a, b, c).unwrap();
            let mut want = p.start.cells().to_vec();
            let (ca, cb, cc) = (g.cell(a), g.cell(b), g.cell(c));
            want[cb] = p.start.cell(ca);
            want[cc] = p.start.cell(cb);
            want[ca] = p.start.cell(cc);
            assert_eq!(w.board.cells(), &want[..]);
            assert_eq!(w.board.cell(14), Cell::Blank);
        }
    }
}
