//! A MAPF instance as the solvers see it: the open cells of a [`Board`] numbered as vertices
//! (row-major order, as [`Grid`](crate::graph::Grid) numbers them), each vertex's four-neighbour
//! adjacency, connected components, and the agents' start and goal vertices.
//!
//! The map itself stays a [`Board`] and the agents [`Agents`]: this is only the compact
//! vertex view the planners index their arrays by.

use crate::cells::OpenCells;
use crate::puzzle::Board;
use crate::puzzle::movingai::Agents;

/// Marks "no vertex" / "no agent" in `u32` arrays.
pub const NONE: u32 = crate::cells::NONE;

/// Agents on the open cells of a map, in vertex numbering.
#[derive(Debug, Clone)]
pub struct Instance {
    cells: OpenCells,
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
        let cells = OpenCells::of_open(map);
        let vertex = |c: usize| match cells.vertex(c) {
            Some(v) => v as u32,
            None => panic!("agent cell {c} is a wall"),
        };
        let starts = agents.starts.iter().map(|&c| vertex(c)).collect();
        let goals = agents.goals.iter().map(|&c| vertex(c)).collect();
        let component = cells.components().0.into_iter().map(|c| c as u32).collect();
        Instance {
            cells,
            component,
            starts,
            goals,
        }
    }

    /// The open-cell index of the map.
    pub fn cells(&self) -> &OpenCells {
        &self.cells
    }

    /// Map rows.
    pub fn rows(&self) -> usize {
        self.cells.board_rows()
    }

    /// Map columns.
    pub fn cols(&self) -> usize {
        self.cells.board_cols()
    }

    /// Number of open cells (vertices).
    pub fn vertex_count(&self) -> usize {
        self.cells.len()
    }

    /// Number of agents.
    pub fn agents(&self) -> usize {
        self.starts.len()
    }

    /// The open neighbours of vertex `v` (up, left, right, down order).
    #[inline]
    pub fn neighbors(&self, v: u32) -> &[u32] {
        self.cells.neighbor_ids(v as usize)
    }

    /// Number of open neighbours of `v`.
    #[inline]
    pub fn degree(&self, v: u32) -> usize {
        self.cells.degree(v as usize)
    }

    /// The row-major cell of vertex `v`.
    pub fn cell(&self, v: u32) -> usize {
        self.cells.cell(v as usize)
    }

    /// The vertex of a cell, `None` for a wall or a cell off the map.
    pub fn vertex(&self, cell: usize) -> Option<u32> {
        self.cells.vertex(cell).map(|v| v as u32)
    }

    /// The connected component of vertex `v` (components numbered from 0 in vertex order).
    pub fn component(&self, v: u32) -> u32 {
        self.component[v as usize]
    }

    /// Cells of a configuration (one vertex per agent).
    pub fn cells_of(&self, config: &[u32]) -> Vec<u32> {
        config
            .iter()
            .map(|&v| super::plan::cell32(self.cell(v)))
            .collect()
    }

    /// Breadth-first distances from `source` to every vertex (`u32::MAX` where unreachable).
    /// `O(V)`.
    pub fn distances_from(&self, source: u32) -> Vec<u32> {
        self.cells.distances_from(source as usize)
    }

    /// [`OpenCells::fill_distances`] from `source`.
    ///
    /// # Panics
    /// If `dist` has fewer slots than vertices.
    pub fn fill_distances(&self, source: u32, dist: &mut [u32], stop: impl Fn() -> bool) -> bool {
        self.cells.fill_distances(source as usize, dist, stop)
    }

    /// The first agent whose goal lies in another connected component than its start.
    pub fn disconnected_agent(&self) -> Option<usize> {
        (0..self.agents())
            .find(|&i| self.component(self.starts[i]) != self.component(self.goals[i]))
    }
}

/// One agent's breadth-first distances to a vertex (its goal), as the guides store them:
/// 12-bit slots where every distance fits ([`super::packed`]), else `u16` slots on maps of
/// fewer than 65 535 open cells, else `u32`. [`get`](Self::get) reads each as `u32`
/// (`u32::MAX`: unreachable).
#[derive(Debug, Clone, Copy)]
pub enum DistRow<'a> {
    /// Three bytes a pair of vertices ([`super::packed`]); `len` vertices.
    Packed {
        /// The packed row.
        bytes: &'a [u8],
        /// Number of vertices.
        len: usize,
    },
    /// Two bytes a vertex (`u16::MAX`: unreachable).
    Short(&'a [u16]),
    /// Four bytes a vertex (`u32::MAX`: unreachable).
    Wide(&'a [u32]),
}

impl DistRow<'_> {
    /// The distance of vertex `v` (`u32::MAX` if unreachable). `O(1)`.
    #[inline]
    pub fn get(self, v: u32) -> u32 {
        use crate::cells::BfsDistance;
        match self {
            DistRow::Packed { bytes, .. } => super::packed::get(bytes, v as usize),
            DistRow::Short(r) => r[v as usize].widen(),
            DistRow::Wide(r) => r[v as usize],
        }
    }

    /// Number of vertices.
    pub fn len(self) -> usize {
        match self {
            DistRow::Packed { len, .. } => len,
            DistRow::Short(r) => r.len(),
            DistRow::Wide(r) => r.len(),
        }
    }

    /// Whether the row has no vertex.
    pub fn is_empty(self) -> bool {
        self.len() == 0
    }
}

impl<'a> From<&'a [u32]> for DistRow<'a> {
    fn from(r: &'a [u32]) -> Self {
        DistRow::Wide(r)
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
