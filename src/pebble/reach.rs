//! Where one tile can go: the exact reachability of a single marked tile among unlabelled ones.
//!
//! With the marked tile `x` on vertex `u` of a connected region, the other tiles and the blanks
//! in each component of `G − u` can be rearranged freely (unlabelled motion on a connected graph
//! is free), and nothing crosses `u`. So the state that matters is `x`'s vertex and the number
//! of blanks in each component of `G − u`: `(u, d)`. `x` can step into a neighbour `w` in
//! component `K` iff `d_K ≥ 1`, and afterwards the blanks of `K` may be split freely among the
//! parts of `K − w` (one is left at `u`). This abstraction is exact.
//!
//! States are grouped by *keys* `(u, K, k)` — "x on `u` with `k ≥ 1` blanks in `K`": all states
//! with the same key are mutually reachable (step into `K` and back, rearranging the rest on the
//! way), and a state belongs to the keys of its non-empty components. A union–find over keys,
//! with range unions for the intervals of blank counts a move can produce, gives the classes of
//! the abstract state graph in `O(keys)` time and memory; [`Reach::classes`] names the classes of
//! concrete states. Two states of a tile are mutually reachable iff they have the same class.
//!
//! # Complexity
//! Keys: one per non-cut vertex, and for a cut vertex `u` one per feasible blank count of every
//! component of `G − u`, at most `min(blanks, tiles) + 1` each. Building is linear in the keys.

use super::structure::Separations;
use crate::cells::OpenCells;

/// The keys are too many for memory: the board has too many cut vertices with too many blanks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error(
    "single-tile reachability needs {keys} states, more than the limit of {limit} (many cut vertices and many blanks)"
)]
pub struct TooLarge {
    /// Keys needed.
    pub keys: usize,
    /// The limit, [`MAX_KEYS`].
    pub limit: usize,
}

/// Most keys the reachability layout allocates (about 12 bytes each).
pub const MAX_KEYS: usize = 12_000_000;

/// The blank counts `kmin..=kmax` a marked tile on a vertex can have in one component of the
/// rest, and where their keys start.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Family {
    pub off: u32,
    pub kmin: u32,
    pub kmax: u32,
}

impl Family {
    pub fn key(&self, k: usize) -> Option<usize> {
        (k >= self.kmin as usize && k <= self.kmax as usize)
            .then(|| self.off as usize + k - self.kmin as usize)
    }

    pub fn is_empty(&self) -> bool {
        self.kmin > self.kmax
    }

    /// Clamps `lo..=hi` to this family; `None` when the intersection is empty.
    pub fn clamp(&self, lo: usize, hi: usize) -> Option<(usize, usize)> {
        let lo = lo.max(self.kmin as usize);
        let hi = hi.min(self.kmax as usize);
        (lo <= hi && !self.is_empty()).then_some((lo, hi))
    }
}

/// The key families of a region with a given number of blanks: for each vertex `u` and each
/// component of `G − u`.
#[derive(Debug, Clone)]
pub(crate) struct Layout {
    pub holes: usize,
    pub sep: Separations,
    fam_start: Vec<u32>,
    fams: Vec<Family>,
    /// Indices of the non-empty families, in key order.
    nonempty: Vec<u32>,
    /// The vertex of each family.
    owner: Vec<u32>,
    pub total: usize,
}

impl Layout {
    /// # Errors
    /// [`TooLarge`] beyond [`MAX_KEYS`].
    pub fn new(g: &OpenCells, holes: usize) -> Result<Layout, TooLarge> {
        debug_assert!(holes >= 1);
        let n = g.len();
        let sep = Separations::new(g);
        let mut fam_start = Vec::with_capacity(n + 1);
        let mut fams = Vec::new();
        let mut owner = Vec::new();
        let mut total = 0usize;
        for u in 0..n {
            fam_start.push(fams.len() as u32);
            let m = sep.components(u);
            for i in 0..m {
                let size = sep.component_size(u, i);
                let (kmin, kmax) = if m == 1 {
                    (holes, holes)
                } else {
                    let others = n - 1 - size;
                    (1.max(holes.saturating_sub(others)), holes.min(size))
                };
                fams.push(Family {
                    off: total as u32,
                    kmin: kmin as u32,
                    kmax: kmax as u32,
                });
                owner.push(u as u32);
                if kmin <= kmax {
                    total += kmax - kmin + 1;
                }
                if total > MAX_KEYS {
                    return Err(TooLarge {
                        keys: total,
                        limit: MAX_KEYS,
                    });
                }
            }
        }
        fam_start.push(fams.len() as u32);
        let nonempty = (0..fams.len() as u32)
            .filter(|&f| !fams[f as usize].is_empty())
            .collect();
        Ok(Layout {
            holes,
            sep,
            fam_start,
            fams,
            nonempty,
            owner,
            total,
        })
    }

    pub fn family(&self, u: usize, i: usize) -> Family {
        self.fams[self.fam_start[u] as usize + i]
    }

    pub fn families(&self, u: usize) -> &[Family] {
        &self.fams[self.fam_start[u] as usize..self.fam_start[u + 1] as usize]
    }

    /// The key of a concrete state: the marked tile on `u`, `counts[i]` blanks in component `i`.
    pub fn key_of(&self, u: usize, counts: &[usize]) -> Option<usize> {
        let fams = self.families(u);
        if fams.len() == 1 {
            return fams[0].key(self.holes);
        }
        counts
            .iter()
            .enumerate()
            .find(|&(_, &c)| c >= 1)
            .and_then(|(i, &c)| fams[i].key(c))
    }

    /// Which vertex and component a key belongs to, and its blank count.
    pub fn decode(&self, key: usize) -> (usize, usize, usize) {
        let at = self
            .nonempty
            .partition_point(|&f| self.fams[f as usize].off as usize <= key)
            - 1;
        let f = self.nonempty[at] as usize;
        let u = self.owner[f] as usize;
        let fam = self.fams[f];
        (
            u,
            f - self.fam_start[u] as usize,
            fam.kmin as usize + key - fam.off as usize,
        )
    }
}

/// The ranges of keys one move leads to: from a key `(u, K, k)` by stepping to the neighbour
/// `w` in `K`, the keys of `w` (family index and `lo..=hi`) that the resulting states have.
pub(crate) fn step_targets(
    g: &OpenCells,
    layout: &Layout,
    u: usize,
    k: usize,
    w: usize,
    out: &mut Vec<(usize, usize, usize)>,
) {
    out.clear();
    let sep = &layout.sep;
    let h = layout.holes;
    let n = g.len();
    let size_k = if sep.components(u) == 1 {
        n - 1
    } else {
        sep.component_size(u, sep.component_of(u, w))
    };
    let mw = sep.components(w);
    let c = sep.component_of(w, u);
    let sizes: Vec<usize> = (0..mw).map(|j| sep.component_size(w, j)).collect();
    let sum_d: usize = sizes.iter().sum::<usize>() - sizes[c];
    let kc = size_k - 1 - sum_d;
    let tmin = (k - 1).saturating_sub(sum_d);
    let tmax = kc.min(k - 1);
    if tmin > tmax {
        return;
    }
    let fam_c = layout.family(w, c);
    if let Some((lo, hi)) = fam_c.clamp(h - k + 1 + tmin, h - k + 1 + tmax) {
        out.push((c, lo, hi));
    }
    for (j, &dj) in sizes.iter().enumerate() {
        if j == c {
            continue;
        }
        let lo = 1.max((k - 1).saturating_sub(kc + sum_d - dj));
        let hi = dj.min(k - 1);
        if let Some((lo, hi)) = layout.family(w, j).clamp(lo, hi) {
            out.push((j, lo, hi));
        }
    }
}

/// For a cut vertex `u` with component sizes `sizes`, the blank counts component `j` can have
/// in a feasible state whose component `i` holds `a`.
pub(crate) fn companion_range(
    sizes: &[usize],
    holes: usize,
    i: usize,
    a: usize,
    j: usize,
) -> (usize, usize) {
    let total: usize = sizes.iter().sum();
    let others = total - sizes[i] - sizes[j];
    let lo = holes.saturating_sub(a + others);
    let hi = sizes[j].min(holes.saturating_sub(a));
    (lo, hi)
}

/// The first key `y >= x` whose link to `y + 1` is not yet made.
fn next_open(jump: &mut [u32], x: usize) -> usize {
    let mut root = x;
    while jump[root] as usize != root {
        root = jump[root] as usize;
    }
    let mut y = x;
    while jump[y] as usize != y {
        let next = jump[y] as usize;
        jump[y] = root as u32;
        y = next;
    }
    root
}

/// Unites the consecutive keys `lo..=hi`, skipping links made before (amortized `O(1)`).
fn union_range(dsu: &mut Dsu, jump: &mut [u32], lo: usize, hi: usize) {
    let mut x = next_open(jump, lo);
    while x < hi {
        dsu.union(x, x + 1);
        jump[x] = (x + 1) as u32;
        x = next_open(jump, x + 1);
    }
}

/// Union–find with union by size and path halving.
#[derive(Debug, Clone)]
struct Dsu {
    parent: Vec<u32>,
    size: Vec<u32>,
}

impl Dsu {
    fn new(n: usize) -> Dsu {
        Dsu {
            parent: (0..n as u32).collect(),
            size: vec![1; n],
        }
    }

    fn find(&mut self, mut x: usize) -> usize {
        while self.parent[x] as usize != x {
            let p = self.parent[x] as usize;
            self.parent[x] = self.parent[p];
            x = p;
        }
        x
    }

    fn find_const(&self, mut x: usize) -> usize {
        while self.parent[x] as usize != x {
            x = self.parent[x] as usize;
        }
        x
    }

    fn union(&mut self, a: usize, b: usize) {
        let (mut a, mut b) = (self.find(a), self.find(b));
        if a == b {
            return;
        }
        if self.size[a] < self.size[b] {
            std::mem::swap(&mut a, &mut b);
        }
        self.parent[b] = a as u32;
        self.size[a] += self.size[b];
    }
}

/// The classes of a single marked tile's abstract states on a connected region with a fixed
/// number of blanks (see the module documentation).
#[derive(Debug, Clone)]
pub struct Reach {
    layout: Layout,
    dsu: Dsu,
}

impl Reach {
    /// Computes the classes on the connected region `g` with `holes ≥ 1` blanks.
    ///
    /// # Errors
    /// [`TooLarge`] when the keys exceed [`MAX_KEYS`].
    ///
    /// # Panics
    /// If `g` is empty or `holes` is 0 or leaves no tile.
    pub fn new(g: &OpenCells, holes: usize) -> Result<Reach, TooLarge> {
        assert!(holes >= 1 && holes < g.len(), "need blanks and a tile");
        let layout = Layout::new(g, holes)?;
        let mut dsu = Dsu::new(layout.total);
        // jump[x]: the first key y >= x whose link to y + 1 is not yet made (range unions).
        let mut jump: Vec<u32> = (0..layout.total as u32).collect();
        let h = holes;
        let sep = &layout.sep;
        let n = g.len();
        // Same state, several keys: link the keys of every feasible point.
        for u in 0..n {
            let m = sep.components(u);
            if m < 2 {
                continue;
            }
            let sizes = sep.component_sizes(u);
            for i in 0..m {
                let fi = layout.family(u, i);
                if fi.is_empty() {
                    continue;
                }
                for j in (i + 1)..m {
                    let fj = layout.family(u, j);
                    for a in fi.kmin as usize..=fi.kmax as usize {
                        let (lo, hi) = companion_range(&sizes, h, i, a, j);
                        if let Some((lo, hi)) = fj.clamp(lo.max(1), hi) {
                            let ka = fi.key(a).expect("in family");
                            dsu.union(ka, fj.key(lo).expect("clamped"));
                            union_range(
                                &mut dsu,
                                &mut jump,
                                fj.key(lo).expect("clamped"),
                                fj.key(hi).expect("clamped"),
                            );
                        }
                    }
                }
            }
        }
        // Moves.
        let mut targets = Vec::new();
        for u in 0..n {
            for w in g.neighbors(u) {
                let i = if sep.components(u) == 1 {
                    0
                } else {
                    sep.component_of(u, w)
                };
                let fam = layout.family(u, i);
                if fam.is_empty() {
                    continue;
                }
                for k in fam.kmin as usize..=fam.kmax as usize {
                    step_targets(g, &layout, u, k, w, &mut targets);
                    let from = fam.key(k).expect("in family");
                    for &(j, lo, hi) in &targets {
                        let fj = layout.family(w, j);
                        let (klo, khi) =
                            (fj.key(lo).expect("clamped"), fj.key(hi).expect("clamped"));
                        dsu.union(from, klo);
                        union_range(&mut dsu, &mut jump, klo, khi);
                    }
                }
            }
        }
        Ok(Reach { layout, dsu })
    }

    /// The class of the state with the marked tile on `u` and the blanks on the vertices for
    /// which `blank` holds (`u` itself must not be blank). `O(components)` after an `O(V)`
    /// prefix count; use [`Reach::classes`] for many tiles of one board.
    #[cfg(test)]
    pub fn class(&self, u: usize, blank: impl Fn(usize) -> bool) -> usize {
        let prefix = self.layout.sep.prefix_counts(&blank);
        self.class_with(u, &prefix)
    }

    fn class_with(&self, u: usize, prefix: &[u32]) -> usize {
        let counts = self.layout.sep.counts(u, prefix, self.layout.holes);
        let key = self
            .layout
            .key_of(u, &counts)
            .expect("a feasible state has a key");
        self.dsu.find_const(key)
    }

    /// The class of every vertex in `tiles` for the blank set `blank`.
    pub fn classes(&self, tiles: &[usize], blank: impl Fn(usize) -> bool) -> Vec<usize> {
        let prefix = self.layout.sep.prefix_counts(&blank);
        tiles.iter().map(|&u| self.class_with(u, &prefix)).collect()
    }

    /// True when some state with the marked tile on `v` is in class `class`: the tile can be
    /// brought to `v` from the states of that class.
    #[cfg(test)]
    pub fn can_reach(&self, class: usize, v: usize) -> bool {
        self.layout.families(v).iter().any(|f| {
            !f.is_empty()
                && (f.kmin..=f.kmax)
                    .any(|k| self.dsu.find_const(f.key(k as usize).expect("in family")) == class)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::puzzle::{Cell, Puzzle};
    use ahash::AHashMap;

    /// Brute force: the component of every (marked vertex, blank set) state under single moves
    /// (any tile into an adjacent blank), the marked tile being one of the tiles.
    fn brute(g: &OpenCells, holes: usize) -> AHashMap<(usize, u64), usize> {
        let n = g.len();
        let mut comp: AHashMap<(usize, u64), usize> = AHashMap::new();
        let mut count = 0;
        let all: Vec<u64> = (0u64..(1 << n))
            .filter(|m| m.count_ones() as usize == holes)
            .collect();
        for &mask in &all {
            for x in 0..n {
                if mask >> x & 1 == 1 || comp.contains_key(&(x, mask)) {
                    continue;
                }
                let mut stack = vec![(x, mask)];
                comp.insert((x, mask), count);
                while let Some((x, m)) = stack.pop() {
                    for b in 0..n {
                        if m >> b & 1 == 0 {
                            continue;
                        }
                        for a in g.neighbors(b) {
                            if m >> a & 1 == 1 {
                                continue;
                            }
                            // The tile on a slides into b.
                            let nm = (m & !(1 << b)) | (1 << a);
                            let nx = if a == x { b } else { x };
                            if let std::collections::hash_map::Entry::Vacant(e) =
                                comp.entry((nx, nm))
                            {
                                e.insert(count);
                                stack.push((nx, nm));
                            }
                        }
                    }
                }
                count += 1;
            }
        }
        comp
    }

    fn check(text: &str) {
        let p = Puzzle::parse(text, "p").unwrap();
        let g = OpenCells::of_board(&p.start, |c| p.start.cell(c) != Cell::Wall);
        let n = g.len();
        for holes in 1..n {
            let reach = Reach::new(&g, holes).unwrap();
            let states = brute(&g, holes);
            // Same brute component <=> same class.
            let mut rep: AHashMap<usize, usize> = AHashMap::new();
            let mut back: AHashMap<usize, usize> = AHashMap::new();
            for (&(x, mask), &c) in &states {
                let class = reach.class(x, |v| mask >> v & 1 == 1);
                assert_eq!(
                    *rep.entry(c).or_insert(class),
                    class,
                    "{text}: holes {holes}, state {x} {mask:b} split"
                );
                assert_eq!(
                    *back.entry(class).or_insert(c),
                    c,
                    "{text}: holes {holes}, state {x} {mask:b} merged"
                );
            }
        }
    }

    #[test]
    fn classes_match_brute_force_on_small_shapes() {
        for text in [
            // A corridor.
            "1 2 3 4 5 .\n",
            // A T-junction (a tree with a junction).
            "# 1 #\n2 3 4\n# 5 #\n# . #\n",
            // A square with a tail (cut vertex).
            "1 2 3 4\n5 . # #\n",
            // Two squares joined by a corridor.
            "1 2 # 3 4\n5 6 7 8 .\n",
            // A ring with a tail.
            "1 2 3\n4 # 5\n6 7 8\n# . #\n",
            // Two tails on a square and a spur: several cut vertices.
            "1 2 3 # #\n4 5 6 7 8\n# . # # #\n",
            // A tree with two junctions.
            "1 # 2 # 3\n4 5 6 7 8\n# . # 9 #\n",
        ] {
            check(text);
        }
    }
}
