//! The one open-cell index: a set of board cells as a four-neighbour graph, shared by the
//! harmonic fields (`graph::Grid`), pebble motion, MAPF (`mapf::Instance`) and the optimal
//! search (`optimal::geometry::Geometry`).
//!
//! Vertices `0..len()` number the cells in the order given (row-major order when built from
//! a board); neighbours are listed in up, left, right, down order, which is ascending cell
//! order. Ids are `u32`, so a 4000×4000 map costs 4 bytes a cell for the cell → vertex table
//! and 25 bytes an open cell for the rest.
//!
//! # Example
//!
//! ```
//! use sbp::cells::OpenCells;
//!
//! // A 2×3 board whose middle top cell is a wall.
//! let g = OpenCells::filtered(2, 3, |cell| cell != 1);
//! assert_eq!(g.len(), 5);
//! assert_eq!(g.vertex(1), None);
//! let from = g.vertex(0).unwrap();
//! assert_eq!(g.distances_from(from)[g.vertex(2).unwrap()], 4);
//! ```

use std::collections::VecDeque;

use crate::puzzle::{Board, Cell};

/// "No vertex": a cell outside the set, or an unused neighbour slot.
pub const NONE: u32 = u32::MAX;

/// A set of board cells as a four-neighbour graph (see the module documentation).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OpenCells {
    rows: usize,
    cols: usize,
    vertex_of_cell: Vec<u32>,
    cell_of_vertex: Vec<usize>,
    neighbors: Vec<[u32; 4]>,
    degree: Vec<u8>,
}

impl OpenCells {
    /// The graph on `cells` of a `rows × cols` board, vertices in the order given.
    /// `O(rows·cols + cells)`.
    ///
    /// # Panics
    /// If a cell is off the board or repeated, or the board has `u32::MAX` cells or more.
    pub fn new(rows: usize, cols: usize, cells: Vec<usize>) -> OpenCells {
        assert!(
            rows * cols < NONE as usize,
            "{rows}×{cols} board too large for u32 vertex ids"
        );
        let mut vertex_of_cell = vec![NONE; rows * cols];
        for (v, &c) in cells.iter().enumerate() {
            assert_eq!(vertex_of_cell[c], NONE, "cell {c} repeated");
            vertex_of_cell[c] = v as u32;
        }
        let mut neighbors = Vec::with_capacity(cells.len());
        let mut degree = Vec::with_capacity(cells.len());
        for &c in &cells {
            let (r, col) = (c / cols, c % cols);
            let mut out = [NONE; 4];
            let mut k = 0;
            let mut push = |other: usize| {
                if vertex_of_cell[other] != NONE {
                    out[k] = vertex_of_cell[other];
                    k += 1;
                }
            };
            if r > 0 {
                push(c - cols);
            }
            if col > 0 {
                push(c - 1);
            }
            if col + 1 < cols {
                push(c + 1);
            }
            if r + 1 < rows {
                push(c + cols);
            }
            neighbors.push(out);
            degree.push(k as u8);
        }
        OpenCells {
            rows,
            cols,
            vertex_of_cell,
            cell_of_vertex: cells,
            neighbors,
            degree,
        }
    }

    /// The graph on the cells `0..rows·cols` for which `keep` holds, in row-major order.
    /// `O(rows·cols)`.
    ///
    /// # Panics
    /// As [`OpenCells::new`].
    pub fn filtered(rows: usize, cols: usize, keep: impl Fn(usize) -> bool) -> OpenCells {
        let cells = (0..rows * cols).filter(|&c| keep(c)).collect();
        OpenCells::new(rows, cols, cells)
    }

    /// The graph on the cells of `board` for which `keep` holds.
    pub fn of_board(board: &Board, keep: impl Fn(usize) -> bool) -> OpenCells {
        OpenCells::filtered(board.rows(), board.cols(), keep)
    }

    /// The graph on the open (non-wall) cells of `board`.
    pub fn of_open(board: &Board) -> OpenCells {
        OpenCells::of_board(board, |c| board.cell(c) != Cell::Wall)
    }

    /// Number of vertices.
    pub fn len(&self) -> usize {
        self.cell_of_vertex.len()
    }

    /// True when there are no vertices.
    pub fn is_empty(&self) -> bool {
        self.cell_of_vertex.is_empty()
    }

    /// Board rows.
    pub fn board_rows(&self) -> usize {
        self.rows
    }

    /// Board columns.
    pub fn board_cols(&self) -> usize {
        self.cols
    }

    /// The board cell of vertex `v`.
    #[inline]
    pub fn cell(&self, v: usize) -> usize {
        self.cell_of_vertex[v]
    }

    /// The board cells, by vertex.
    pub fn cells(&self) -> &[usize] {
        &self.cell_of_vertex
    }

    /// The vertex of a board cell, `None` when the cell is not in the graph or off the board.
    #[inline]
    pub fn vertex(&self, cell: usize) -> Option<usize> {
        match self.vertex_of_cell.get(cell) {
            Some(&v) if v != NONE => Some(v as usize),
            _ => None,
        }
    }

    /// The neighbours of `v` as vertex ids (up, left, right, down order): the hot-loop form.
    #[inline]
    pub fn neighbor_ids(&self, v: usize) -> &[u32] {
        &self.neighbors[v][..self.degree[v] as usize]
    }

    /// The neighbours of `v`.
    pub fn neighbors(&self, v: usize) -> impl Iterator<Item = usize> + '_ {
        self.neighbor_ids(v).iter().map(|&w| w as usize)
    }

    /// The number of neighbours of `v`.
    #[inline]
    pub fn degree(&self, v: usize) -> usize {
        self.degree[v] as usize
    }

    /// Connected components: the component of every vertex (numbered from 0 in vertex order)
    /// and their number. `O(V)`.
    pub fn components(&self) -> (Vec<usize>, usize) {
        let n = self.len();
        let mut comp = vec![usize::MAX; n];
        let mut count = 0;
        let mut stack = Vec::new();
        for s in 0..n {
            if comp[s] != usize::MAX {
                continue;
            }
            comp[s] = count;
            stack.push(s);
            while let Some(x) = stack.pop() {
                for y in self.neighbors(x) {
                    if comp[y] == usize::MAX {
                        comp[y] = count;
                        stack.push(y);
                    }
                }
            }
            count += 1;
        }
        (comp, count)
    }

    /// True when the graph is connected and every vertex has exactly two neighbours (a cycle;
    /// on a grid it has at least four vertices).
    pub fn is_cycle(&self) -> bool {
        self.len() >= 3 && (0..self.len()).all(|v| self.degree(v) == 2) && self.components().1 == 1
    }

    /// The vertices of a cycle graph in cyclic order from `start`, `None` if it is no cycle.
    ///
    /// # Panics
    /// Never: the order starts non-empty and only grows.
    pub fn cycle_order(&self, start: usize) -> Option<Vec<usize>> {
        if !self.is_cycle() {
            return None;
        }
        let mut order = vec![start];
        let mut prev = usize::MAX;
        while order.len() < self.len() {
            let x = *order.last().expect("non-empty");
            let next = self.neighbors(x).find(|&y| y != prev)?;
            prev = x;
            order.push(next);
        }
        Some(order)
    }

    /// A shortest path from `from` to the first vertex for which `goal` holds, through vertices
    /// for which `allowed` holds (`from` itself need not be allowed; the goal vertex must be).
    /// Breadth first, `O(V)`.
    pub fn path_to(
        &self,
        from: usize,
        allowed: impl Fn(usize) -> bool,
        goal: impl Fn(usize) -> bool,
    ) -> Option<Vec<usize>> {
        if goal(from) {
            return Some(vec![from]);
        }
        let n = self.len();
        let mut parent = vec![NONE; n];
        parent[from] = from as u32;
        let mut queue = VecDeque::from([from]);
        while let Some(x) = queue.pop_front() {
            for y in self.neighbors(x) {
                if parent[y] != NONE || !allowed(y) {
                    continue;
                }
                parent[y] = x as u32;
                if goal(y) {
                    let mut path = vec![y];
                    let mut at = y;
                    while at != from {
                        at = parent[at] as usize;
                        path.push(at);
                    }
                    path.reverse();
                    return Some(path);
                }
                queue.push_back(y);
            }
        }
        None
    }

    /// Breadth-first distances from `from` through allowed vertices (`usize::MAX` where
    /// unreachable). `O(V)`.
    pub fn distances(&self, from: usize, allowed: impl Fn(usize) -> bool) -> Vec<usize> {
        let mut dist = vec![usize::MAX; self.len()];
        dist[from] = 0;
        let mut queue = VecDeque::from([from]);
        while let Some(x) = queue.pop_front() {
            for y in self.neighbors(x) {
                if dist[y] == usize::MAX && allowed(y) {
                    dist[y] = dist[x] + 1;
                    queue.push_back(y);
                }
            }
        }
        dist
    }

    /// Breadth-first distances from `source` to every vertex (`u32::MAX` where unreachable).
    /// `O(V)`.
    pub fn distances_from(&self, source: usize) -> Vec<u32> {
        let mut dist = vec![u32::MAX; self.len()];
        self.fill_distances(source, &mut dist, || false);
        dist
    }

    /// Writes into `dist` (one slot per vertex) the breadth-first distances from `source`
    /// (`u32::MAX` where unreachable), giving up (`false`) when `stop()` returns true; it is
    /// asked every 65 536 vertices. `O(V)`.
    ///
    /// # Panics
    /// If `dist` has fewer slots than vertices.
    pub fn fill_distances(&self, source: usize, dist: &mut [u32], stop: impl Fn() -> bool) -> bool {
        self.fill_distances_in(source, dist, stop)
    }

    /// [`fill_distances`](Self::fill_distances) into slots of any [`BfsDistance`] width
    /// (`u16` halves the memory of per-agent tables on maps of fewer than 65 535 cells);
    /// unreachable vertices get [`BfsDistance::UNREACHED`]. `O(V)`.
    ///
    /// # Panics
    /// If `dist` has fewer slots than vertices, or a distance does not fit `D` (never when
    /// `len() < D::UNREACHED`).
    pub fn fill_distances_in<D: BfsDistance>(
        &self,
        source: usize,
        dist: &mut [D],
        stop: impl Fn() -> bool,
    ) -> bool {
        dist.fill(D::UNREACHED);
        // Every vertex enters the queue at most once: a vector and a head index, sized once.
        let mut queue: Vec<u32> = Vec::with_capacity(self.len());
        dist[source] = D::ZERO;
        queue.push(source as u32);
        let mut head = 0;
        while let Some(&v) = queue.get(head) {
            head += 1;
            if head % 65_536 == 0 && stop() {
                return false;
            }
            let d = dist[v as usize].next();
            for &u in self.neighbor_ids(v as usize) {
                if dist[u as usize] == D::UNREACHED {
                    dist[u as usize] = d;
                    queue.push(u);
                }
            }
        }
        true
    }
}

/// Breadth-first distances from many sources over one [`OpenCells`], searched on the board's
/// cell grid rather than through the neighbour lists: a grid one cell wider on every side,
/// closed cells and the border marked as settled, so that a search step reads the four cells
/// at fixed offsets of the current one (no neighbour table, no degree) and the grid, smaller
/// than a row of the table plus the neighbour lists, stays in the core's cache. The result
/// is gathered into vertex order at the end. For the per-agent tables of MAPF (one search
/// per agent on the same map).
///
/// Memory: the template grid and a vertex → grid-cell table, `(rows + 2)·(cols + 2)` slots of
/// `D` and `4·V` bytes, shared; each worker's [`GridBfsWork`] holds one grid and a queue.
#[derive(Debug, Clone)]
pub struct GridBfs<D> {
    width: usize,
    template: Vec<D>,
    grid_cell: Vec<u32>,
}

/// One worker's scratch for [`GridBfs::fill`]: a grid and a queue, sized on first use.
#[derive(Debug, Clone)]
pub struct GridBfsWork<D> {
    grid: Vec<D>,
    queue: Vec<u32>,
}

impl<D> Default for GridBfsWork<D> {
    fn default() -> Self {
        GridBfsWork {
            grid: Vec::new(),
            queue: Vec::new(),
        }
    }
}

impl<D: BfsDistance> GridBfs<D> {
    /// The grid of `cells`: open cells unreached, the rest settled. `O(rows·cols)`.
    ///
    /// # Panics
    /// If the padded grid has `u32::MAX` cells or more.
    pub fn new(cells: &OpenCells) -> GridBfs<D> {
        let width = cells.cols + 2;
        let size = (cells.rows + 2) * width;
        assert!(size < NONE as usize, "grid too large for u32 cell ids");
        let mut template = vec![D::ZERO; size];
        let grid_cell: Vec<u32> = cells
            .cell_of_vertex
            .iter()
            .map(|&c| ((c / cells.cols + 1) * width + c % cells.cols + 1) as u32)
            .collect();
        for &g in &grid_cell {
            template[g as usize] = D::UNREACHED;
        }
        GridBfs {
            width,
            template,
            grid_cell,
        }
    }

    /// Writes into `dist` the breadth-first distances from vertex `source`, as
    /// [`OpenCells::fill_distances_in`] does (the same values), giving up (`false`) when
    /// `stop()` returns true; it is asked every 65 536 cells. `O(rows·cols)` for the grid's
    /// copy, then `O(V)`.
    ///
    /// # Panics
    /// If `dist` has fewer slots than vertices, or a distance does not fit `D`.
    pub fn fill(
        &self,
        source: usize,
        dist: &mut [D],
        work: &mut GridBfsWork<D>,
        stop: impl Fn() -> bool,
    ) -> bool {
        let GridBfsWork { grid, queue } = work;
        grid.clear();
        grid.extend_from_slice(&self.template);
        queue.clear();
        queue.reserve(self.grid_cell.len());
        let w = self.width;
        let start = self.grid_cell[source] as usize;
        grid[start] = D::ZERO;
        queue.push(start as u32);
        let mut head = 0;
        while let Some(&c) = queue.get(head) {
            head += 1;
            if head % 65_536 == 0 && stop() {
                return false;
            }
            let c = c as usize;
            let d = grid[c].next();
            for n in [c - w, c - 1, c + 1, c + w] {
                if grid[n] == D::UNREACHED {
                    grid[n] = d;
                    queue.push(n as u32);
                }
            }
        }
        for (slot, &g) in dist.iter_mut().zip(&self.grid_cell) {
            *slot = grid[g as usize];
        }
        true
    }
}

/// An unsigned integer a breadth-first distance is stored in (`u16` or `u32`); its largest
/// value marks "unreachable".
pub trait BfsDistance: Copy + Eq + Send + Sync + std::fmt::Debug {
    /// The distance 0.
    const ZERO: Self;
    /// The mark of an unreachable vertex (the type's largest value).
    const UNREACHED: Self;
    /// The distance plus one.
    ///
    /// # Panics
    /// If that is [`UNREACHED`](Self::UNREACHED) or more (a path longer than the type holds).
    #[must_use]
    fn next(self) -> Self;
    /// The distance as `u32`, [`UNREACHED`](Self::UNREACHED) as `u32::MAX`.
    fn widen(self) -> u32;
}

impl BfsDistance for u16 {
    const ZERO: u16 = 0;
    const UNREACHED: u16 = u16::MAX;
    #[inline]
    fn next(self) -> u16 {
        assert!(self < u16::MAX - 1, "distance does not fit u16");
        self + 1
    }
    #[inline]
    fn widen(self) -> u32 {
        if self == u16::MAX {
            u32::MAX
        } else {
            u32::from(self)
        }
    }
}

impl BfsDistance for u32 {
    const ZERO: u32 = 0;
    const UNREACHED: u32 = u32::MAX;
    #[inline]
    fn next(self) -> u32 {
        assert!(self < u32::MAX - 1, "distance does not fit u32");
        self + 1
    }
    #[inline]
    fn widen(self) -> u32 {
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vertices_follow_the_given_cells_and_neighbours_skip_missing_ones() {
        // 2×3 board without cell 1: 0 . 2 / 3 4 5
        let g = OpenCells::filtered(2, 3, |c| c != 1);
        assert_eq!(g.len(), 5);
        assert_eq!(g.vertex(1), None);
        assert_eq!(g.vertex(99), None);
        let v4 = g.vertex(4).unwrap();
        let around: Vec<usize> = g.neighbors(v4).map(|w| g.cell(w)).collect();
        assert_eq!(around, vec![3, 5]);
        assert_eq!(g.degree(g.vertex(0).unwrap()), 1);
        assert_eq!(g.components().1, 1);
        let d = g.distances_from(g.vertex(0).unwrap());
        assert_eq!(d[g.vertex(2).unwrap()], 4);
    }

    #[test]
    fn components_and_cycles() {
        // Two separate cells and a 2×2 ring.
        let ring = OpenCells::filtered(2, 2, |_| true);
        assert!(ring.is_cycle());
        assert_eq!(ring.cycle_order(0).unwrap().len(), 4);
        let apart = OpenCells::new(1, 3, vec![0, 2]);
        assert_eq!(apart.components(), (vec![0, 1], 2));
        assert!(!apart.is_cycle());
        assert_eq!(apart.path_to(0, |_| true, |v| v == 1), None);
    }
}
