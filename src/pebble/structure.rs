//! The structure pebble motion depends on, over the open-cell index ([`OpenCells`]): cut
//! vertices with the components they separate, and 2-connected blocks.

use crate::cells::{NONE, OpenCells};

/// How a connected graph falls apart when one vertex is removed: for every vertex `u`, the
/// components of `G − u` (numbered `0..components(u)`) and their sizes, from one depth-first
/// search (Tarjan's low-link). Vertex `u` is a cut vertex when it separates two or more.
///
/// # Complexity
/// `O(V)` to build; [`component_of`](Self::component_of) is `O(components(u))`.
#[derive(Debug, Clone)]
pub struct Separations {
    tin: Vec<u32>,
    tout: Vec<u32>,
    /// For vertex `u`: `seps[sep_start[u]..sep_start[u+1]]` are the children whose subtrees
    /// are separated from the rest by `u` (all children for the root).
    sep_start: Vec<u32>,
    seps: Vec<u32>,
    root: usize,
}

impl Separations {
    /// Analyses the connected graph `g`.
    ///
    /// # Panics
    /// If `g` is empty.
    pub fn new(g: &OpenCells) -> Separations {
        let n = g.len();
        assert!(n > 0, "an empty graph has no separations");
        let root = 0;
        let mut tin = vec![NONE; n];
        let mut tout = vec![0u32; n];
        let mut low = vec![0u32; n];
        let mut parent = vec![NONE; n];
        let mut next = vec![0u8; n];
        let mut children: Vec<Vec<u32>> = vec![Vec::new(); n];
        let mut clock = 0u32;
        tin[root] = 0;
        low[root] = 0;
        clock += 1;
        let mut stack = vec![root];
        while let Some(&x) = stack.last() {
            let k = next[x] as usize;
            if k < g.degree(x) {
                next[x] += 1;
                let y = g.neighbor_ids(x)[k] as usize;
                if tin[y] == NONE {
                    tin[y] = clock;
                    low[y] = clock;
                    clock += 1;
                    parent[y] = x as u32;
                    children[x].push(y as u32);
                    stack.push(y);
                } else if y as u32 != parent[x] {
                    low[x] = low[x].min(tin[y]);
                }
            } else {
                stack.pop();
                tout[x] = clock;
                if parent[x] != NONE {
                    let p = parent[x] as usize;
                    low[p] = low[p].min(low[x]);
                }
            }
        }
        debug_assert!(tin.iter().all(|&t| t != NONE), "graph must be connected");
        let mut sep_start = Vec::with_capacity(n + 1);
        let mut seps = Vec::new();
        for u in 0..n {
            sep_start.push(seps.len() as u32);
            for &c in &children[u] {
                if u == root || low[c as usize] >= tin[u] {
                    seps.push(c);
                }
            }
        }
        sep_start.push(seps.len() as u32);
        Separations {
            tin,
            tout,
            sep_start,
            seps,
            root,
        }
    }

    fn separated(&self, u: usize) -> &[u32] {
        &self.seps[self.sep_start[u] as usize..self.sep_start[u + 1] as usize]
    }

    fn vertex_count(&self) -> usize {
        self.tin.len()
    }

    /// Number of components of `G − u`.
    pub fn components(&self, u: usize) -> usize {
        let s = self.separated(u).len();
        if u == self.root || self.rest_size(u) == 0 {
            s
        } else {
            s + 1
        }
    }

    fn rest_size(&self, u: usize) -> usize {
        if u == self.root {
            return 0;
        }
        let sep: usize = self
            .separated(u)
            .iter()
            .map(|&c| (self.tout[c as usize] - self.tin[c as usize]) as usize)
            .sum();
        self.vertex_count() - 1 - sep
    }

    /// True when removing `u` disconnects the graph.
    pub fn is_cut(&self, u: usize) -> bool {
        self.components(u) >= 2
    }

    /// The size of component `i` of `G − u`.
    pub fn component_size(&self, u: usize, i: usize) -> usize {
        let sep = self.separated(u);
        if i < sep.len() {
            let c = sep[i] as usize;
            (self.tout[c] - self.tin[c]) as usize
        } else {
            self.rest_size(u)
        }
    }

    /// The sizes of all components of `G − u`.
    pub fn component_sizes(&self, u: usize) -> Vec<usize> {
        (0..self.components(u))
            .map(|i| self.component_size(u, i))
            .collect()
    }

    /// The component of `G − u` that holds vertex `v` (`v ≠ u`).
    pub fn component_of(&self, u: usize, v: usize) -> usize {
        let t = self.tin[v];
        let sep = self.separated(u);
        for (i, &c) in sep.iter().enumerate() {
            let c = c as usize;
            if self.tin[c] <= t && t < self.tout[c] {
                return i;
            }
        }
        sep.len()
    }

    /// Counts per component of `G − u` of the vertices marked in `prefix` (a prefix count over
    /// depth-first order, see [`Separations::prefix_counts`]); `total` is the number of
    /// marked vertices, `u` itself unmarked.
    pub fn counts(&self, u: usize, prefix: &[u32], total: usize) -> Vec<usize> {
        let sep = self.separated(u);
        let mut out: Vec<usize> = sep
            .iter()
            .map(|&c| {
                (prefix[self.tout[c as usize] as usize] - prefix[self.tin[c as usize] as usize])
                    as usize
            })
            .collect();
        if self.components(u) > sep.len() {
            let inside: usize = out.iter().sum();
            out.push(total - inside);
        }
        out
    }

    /// Prefix counts over depth-first order of the vertices for which `marked` holds:
    /// `prefix[t]` = marked vertices with discovery time below `t`.
    pub fn prefix_counts(&self, marked: impl Fn(usize) -> bool) -> Vec<u32> {
        let n = self.vertex_count();
        let mut by_time = vec![0u32; n];
        for v in 0..n {
            if marked(v) {
                by_time[self.tin[v] as usize] = 1;
            }
        }
        let mut prefix = Vec::with_capacity(n + 1);
        prefix.push(0);
        let mut acc = 0;
        for x in by_time {
            acc += x;
            prefix.push(acc);
        }
        prefix
    }
}

/// The 2-connected blocks of a connected graph (maximal sets of vertices without a cut vertex
/// among them; a bridge is a block of two). Every edge lies in exactly one block; cut vertices
/// lie in several. Tarjan and Hopcroft's edge-stack algorithm, iteratively. `O(V + E)`.
pub fn blocks(g: &OpenCells) -> Vec<Vec<usize>> {
    let n = g.len();
    if n == 0 {
        return Vec::new();
    }
    if n == 1 {
        return vec![vec![0]];
    }
    let mut tin = vec![NONE; n];
    let mut low = vec![0u32; n];
    let mut parent = vec![NONE; n];
    let mut next = vec![0u8; n];
    let mut edges: Vec<(u32, u32)> = Vec::new();
    let mut out = Vec::new();
    let mut clock = 0u32;
    let mut mark = vec![false; n];
    for s in 0..n {
        if tin[s] != NONE {
            continue;
        }
        tin[s] = clock;
        low[s] = clock;
        clock += 1;
        let mut stack = vec![s];
        while let Some(&x) = stack.last() {
            let k = next[x] as usize;
            if k < g.degree(x) {
                next[x] += 1;
                let y = g.neighbor_ids(x)[k] as usize;
                if tin[y] == NONE {
                    tin[y] = clock;
                    low[y] = clock;
                    clock += 1;
                    parent[y] = x as u32;
                    edges.push((x as u32, y as u32));
                    stack.push(y);
                } else if y as u32 != parent[x] && tin[y] < tin[x] {
                    edges.push((x as u32, y as u32));
                    low[x] = low[x].min(tin[y]);
                }
            } else {
                stack.pop();
                if parent[x] != NONE {
                    let p = parent[x] as usize;
                    low[p] = low[p].min(low[x]);
                    if low[x] >= tin[p] {
                        let mut block = Vec::new();
                        while let Some((a, b)) = edges.pop() {
                            for v in [a as usize, b as usize] {
                                if !mark[v] {
                                    mark[v] = true;
                                    block.push(v);
                                }
                            }
                            if (a as usize, b as usize) == (p, x) {
                                break;
                            }
                        }
                        for &v in &block {
                            mark[v] = false;
                        }
                        block.sort_unstable();
                        out.push(block);
                    }
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::puzzle::Puzzle;

    fn graph(text: &str) -> OpenCells {
        let p = Puzzle::parse(text, "p").unwrap();
        OpenCells::of_open(&p.start)
    }

    #[test]
    fn separations_of_a_corridor_and_a_square() {
        // A 2×2 square with a corridor of two cells to its right:
        // 1 2 3 4
        // 5 6 # #
        let g = graph("1 2 3 .\n5 6 # #\n");
        let s = Separations::new(&g);
        let v = |cell| g.vertex(cell).unwrap();
        assert!(!s.is_cut(v(0)));
        assert!(s.is_cut(v(1)));
        assert_eq!(s.components(v(1)), 2);
        let mut sizes = s.component_sizes(v(1));
        sizes.sort_unstable();
        assert_eq!(sizes, vec![2, 3]);
        assert!(s.is_cut(v(2)));
        assert!(!s.is_cut(v(3)));
        let i = s.component_of(v(2), v(3));
        assert_eq!(s.component_size(v(2), i), 1);
        let holes = s.prefix_counts(|x| x == v(3) || x == v(5));
        let counts = s.counts(v(2), &holes, 2);
        assert_eq!(counts[s.component_of(v(2), v(3))], 1);
        assert_eq!(counts[s.component_of(v(2), v(5))], 1);
    }

    #[test]
    fn separations_agree_with_removal_and_search() {
        let text = "1 2 3 # 4\n5 # 6 7 8\n9 10 11 # 12\n# 13 # 14 .\n";
        let g = graph(text);
        let s = Separations::new(&g);
        for u in 0..g.len() {
            // Components of G − u by flood fill.
            let mut comp = vec![usize::MAX; g.len()];
            let mut count = 0;
            for start in 0..g.len() {
                if start == u || comp[start] != usize::MAX {
                    continue;
                }
                let mut stack = vec![start];
                comp[start] = count;
                while let Some(x) = stack.pop() {
                    for y in g.neighbors(x) {
                        if y != u && comp[y] == usize::MAX {
                            comp[y] = count;
                            stack.push(y);
                        }
                    }
                }
                count += 1;
            }
            assert_eq!(s.components(u), count, "vertex {u}");
            for a in 0..g.len() {
                for b in 0..g.len() {
                    if a != u && b != u {
                        let same = comp[a] == comp[b];
                        assert_eq!(same, s.component_of(u, a) == s.component_of(u, b));
                    }
                }
                if a != u {
                    let size = comp.iter().filter(|&&c| c == comp[a]).count();
                    assert_eq!(s.component_size(u, s.component_of(u, a)), size);
                }
            }
        }
    }

    #[test]
    fn blocks_of_a_bowtie_with_a_tail() {
        // Two 2×2 squares sharing the centre cell, and a tail.
        // 1 2 # #
        // 3 4 5 #
        // # 6 7 8
        let g = graph("1 2 # #\n3 4 5 #\n# 6 7 8\n# # # .\n");
        let mut bs: Vec<Vec<usize>> = blocks(&g)
            .into_iter()
            .map(|b| b.into_iter().map(|v| g.cell(v)).collect())
            .collect();
        bs.sort();
        assert_eq!(
            bs,
            vec![
                vec![0, 1, 4, 5],
                vec![5, 6, 9, 10],
                vec![10, 11],
                vec![11, 15]
            ]
        );
    }
}
