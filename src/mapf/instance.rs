//! A MAPF instance as the solvers see it: the open cells of a [`Board`] numbered as vertices
//! (row-major order, as [`Grid`](crate::graph::Grid) numbers them), each vertex's four-neighbour
//! adjacency, connected components, and the agents' start and goal vertices.
//!
//! The map itself stays a [`Board`] and the agents [`Agents`]: this is only the compact
//! vertex view the planners index their arrays by.

use std::collections::VecDeque;

use crate::puzzle::movingai::Agents;
use crate::puzzle::{Board, Cell, Dir};

/// Marks "no vertex" / "no agent" in `u32` arrays.
pub const NONE: u32 = u32::MAX;

/// Agents on the open cells of a map, in vertex numbering.
#[derive(Debug, Clone)]
pub struct Instance {
    rows: usize,
    cols: usize,
    vertex_of_cell: Vec<u32>,
    cell_of_vertex: Vec<u32>,
    neighbors: Vec<[u32; 4]>,
    degree: Vec<u8>,
    component: Vec<u32>,
    /// Start vertex of each agent.
    pub starts: Vec<u32>,
    /// Goal vertex of each agent.
    pub goals: Vec<u32>,
}

impl Instance {
    /// The instance of `agents` (checked cells, as [`Scenario::agents`] gives them) on `map`.
    /// Neighbours are listed in the order up, left, right, down. `O(cells + agents)`.
    ///
    /// [`Scenario::agents`]: crate::puzzle::movingai::Scenario::agents
    ///
    /// # Panics
    /// If an agent's cell is off the map or a wall, or the map has `u32::MAX` cells or more.
    pub fn new(map: &Board, agents: &Agents) -> Instance {
        let cells = map.cells().len();
        assert!(cells < NONE as usize, "map too large for u32 vertex ids");
        let mut vertex_of_cell = vec![NONE; cells];
        let mut cell_of_vertex = Vec::new();
        for (c, slot) in vertex_of_cell.iter_mut().enumerate() {
            if map.cell(c) != Cell::Wall {
                *slot = cell_of_vertex.len() as u32;
                cell_of_vertex.push(c as u32);
            }
        }
        let mut neighbors = Vec::with_capacity(cell_of_vertex.len());
        let mut degree = Vec::with_capacity(cell_of_vertex.len());
        for &c in &cell_of_vertex {
            let mut nb = [NONE; 4];
            let mut d = 0;
            for dir in [Dir::Up, Dir::Left, Dir::Right, Dir::Down] {
                if let Some(n) = map.neighbor(c as usize, dir)
                    && vertex_of_cell[n] != NONE
                {
                    nb[d] = vertex_of_cell[n];
                    d += 1;
                }
            }
            neighbors.push(nb);
            degree.push(d as u8);
        }
        let vertex = |c: usize| {
            let v = vertex_of_cell[c];
            assert!(v != NONE, "agent cell {c} is a wall");
            v
        };
        let starts = agents.starts.iter().map(|&c| vertex(c)).collect();
        let goals = agents.goals.iter().map(|&c| vertex(c)).collect();
        let mut inst = Instance {
            rows: map.rows(),
            cols: map.cols(),
            vertex_of_cell,
            cell_of_vertex,
            neighbors,
            degree,
            component: Vec::new(),
            starts,
            goals,
        };
        inst.component = inst.components();
        inst
    }

    fn components(&self) -> Vec<u32> {
        let n = self.vertex_count();
        let mut comp = vec![NONE; n];
        let mut next = 0;
        let mut queue = VecDeque::new();
        for s in 0..n {
            if comp[s] != NONE {
                continue;
            }
            comp[s] = next;
            queue.push_back(s as u32);
            while let Some(v) = queue.pop_front() {
                for &u in self.neighbors(v) {
                    if comp[u as usize] == NONE {
                        comp[u as usize] = next;
                        queue.push_back(u);
                    }
                }
            }
            next += 1;
        }
        comp
    }

    /// Map rows.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Map columns.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Number of open cells (vertices).
    pub fn vertex_count(&self) -> usize {
        self.cell_of_vertex.len()
    }

    /// Number of agents.
    pub fn agents(&self) -> usize {
        self.starts.len()
    }

    /// The open neighbours of vertex `v` (up, left, right, down order).
    #[inline]
    pub fn neighbors(&self, v: u32) -> &[u32] {
        let v = v as usize;
        &self.neighbors[v][..self.degree[v] as usize]
    }

    /// Number of open neighbours of `v`.
    #[inline]
    pub fn degree(&self, v: u32) -> usize {
        self.degree[v as usize] as usize
    }

    /// The row-major cell of vertex `v`.
    pub fn cell(&self, v: u32) -> usize {
        self.cell_of_vertex[v as usize] as usize
    }

    /// The vertex of a cell, `None` for a wall or a cell off the map.
    pub fn vertex(&self, cell: usize) -> Option<u32> {
        self.vertex_of_cell
            .get(cell)
            .copied()
            .filter(|&v| v != NONE)
    }

    /// The connected component of vertex `v` (components numbered from 0 in vertex order).
    pub fn component(&self, v: u32) -> u32 {
        self.component[v as usize]
    }

    /// Cells of a configuration (one vertex per agent).
    pub fn cells_of(&self, config: &[u32]) -> Vec<usize> {
        config.iter().map(|&v| self.cell(v)).collect()
    }

    /// Breadth-first distances from `source` to every vertex (`u32::MAX` where unreachable).
    /// `O(V)`.
    pub fn distances_from(&self, source: u32) -> Vec<u32> {
        let mut dist = vec![u32::MAX; self.vertex_count()];
        self.fill_distances(source, &mut dist, || false);
        dist
    }

    /// Writes into `dist` (one slot per vertex) the breadth-first distances from `source`
    /// (`u32::MAX` where unreachable), giving up (`false`) when `stop()` returns true; it is
    /// asked every 65 536 vertices. `O(V)`.
    ///
    /// # Panics
    /// If `dist` has fewer slots than vertices.
    pub fn fill_distances(&self, source: u32, dist: &mut [u32], stop: impl Fn() -> bool) -> bool {
        dist.fill(u32::MAX);
        let mut queue = VecDeque::with_capacity(64);
        dist[source as usize] = 0;
        queue.push_back(source);
        let mut popped = 0u32;
        while let Some(v) = queue.pop_front() {
            popped = popped.wrapping_add(1);
            if popped % 65_536 == 0 && stop() {
                return false;
            }
            let d = dist[v as usize] + 1;
            for &u in self.neighbors(v) {
                if dist[u as usize] == u32::MAX {
                    dist[u as usize] = d;
                    queue.push_back(u);
                }
            }
        }
        true
    }

    /// The first agent whose goal lies in another connected component than its start.
    pub fn disconnected_agent(&self) -> Option<usize> {
        (0..self.agents())
            .find(|&i| self.component(self.starts[i]) != self.component(self.goals[i]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::puzzle::movingai::read_map;

    #[test]
    fn vertices_follow_cells_and_neighbours_skip_walls() {
        let map = read_map("type octile\nheight 2\nwidth 3\nmap\n.@.\n...\n", "m").unwrap();
        let agents = Agents {
            starts: vec![0],
            goals: vec![2],
        };
        let inst = Instance::new(&map, &agents);
        assert_eq!(inst.vertex_count(), 5);
        assert_eq!(inst.vertex(1), None);
        assert_eq!(inst.cell(inst.goals[0]), 2);
        // Cell 4 (row 1, col 1): up is a wall; left 3, right 5.
        let v = inst.vertex(4).unwrap();
        let nb: Vec<usize> = inst.neighbors(v).iter().map(|&u| inst.cell(u)).collect();
        assert_eq!(nb, vec![3, 5]);
        let d = inst.distances_from(inst.starts[0]);
        assert_eq!(d[inst.goals[0] as usize], 4);
        assert_eq!(inst.disconnected_agent(), None);
    }

    #[test]
    fn components_separate_walled_regions() {
        let map = read_map("type octile\nheight 1\nwidth 3\nmap\n.@.\n", "m").unwrap();
        let agents = Agents {
            starts: vec![0],
            goals: vec![2],
        };
        let inst = Instance::new(&map, &agents);
        assert_ne!(inst.component(0), inst.component(1));
        assert_eq!(inst.disconnected_agent(), Some(0));
    }
}
