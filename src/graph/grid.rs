//! Four-neighbour grid graphs with walls and per-edge costs.

use super::{Edge, Graph, GraphError};

const NONE: u32 = u32::MAX;

/// An R×C four-neighbour grid restricted to its open cells, as a [`Graph`].
///
/// Cells are numbered row-major (`cell = row * cols + col`); vertices number the open cells in
/// the same order, so vertex order follows cell order. Building is `O(R·C)`.
#[derive(Debug, Clone)]
pub struct Grid {
    rows: usize,
    cols: usize,
    /// The graph on the open cells.
    pub graph: Graph,
    vertex_of_cell: Vec<u32>,
    cell_of_vertex: Vec<u32>,
}

impl Grid {
    /// Builds the grid on the cells for which `open(cell)` holds, with cost `cost(a, b)` on the
    /// edge between adjacent open cells `a < b`.
    ///
    /// # Errors
    /// A cost outside [`MIN_COST`](super::MIN_COST)..=[`MAX_COST`](super::MAX_COST).
    ///
    /// # Example
    /// ```
    /// use sbp::graph::Grid;
    /// // 2×3 grid with the middle of the top row walled off.
    /// let g = Grid::new(2, 3, |cell| cell != 1, |_, _| 1.0).unwrap();
    /// assert_eq!(g.graph.vertex_count(), 5);
    /// assert_eq!(g.graph.edge_count(), 4);
    /// assert_eq!(g.vertex(1), None);
    /// ```
    pub fn new(
        rows: usize,
        cols: usize,
        open: impl Fn(usize) -> bool,
        mut cost: impl FnMut(usize, usize) -> f64,
    ) -> Result<Grid, GraphError> {
        let cells = rows * cols;
        if cells >= NONE as usize {
            return Err(GraphError::TooLarge(format!("{rows}×{cols} grid")));
        }
        let mut vertex_of_cell = vec![NONE; cells];
        let mut cell_of_vertex = Vec::with_capacity(cells);
        for (cell, slot) in vertex_of_cell.iter_mut().enumerate() {
            if open(cell) {
                *slot = cell_of_vertex.len() as u32;
                cell_of_vertex.push(cell as u32);
            }
        }
        let mut edges = Vec::with_capacity(2 * cell_of_vertex.len());
        // Visiting cells in order and emitting (cell, right) before (cell, below) yields edges
        // sorted by (u, v), because vertex numbers are monotone in cell numbers.
        for &cell in &cell_of_vertex {
            let cell = cell as usize;
            let (r, c) = (cell / cols, cell % cols);
            let mut link = |other: usize| -> Result<(), GraphError> {
                if vertex_of_cell[other] == NONE {
                    return Ok(());
                }
                let w = cost(cell, other);
                let (u, v) = (
                    vertex_of_cell[cell] as usize,
                    vertex_of_cell[other] as usize,
                );
                if !super::cost_in_range(w) {
                    return Err(GraphError::BadCost { u, v, cost: w });
                }
                edges.push(Edge { u, v, cost: w });
                Ok(())
            };
            if c + 1 < cols {
                link(cell + 1)?;
            }
            if r + 1 < rows {
                link(cell + cols)?;
            }
        }
        let graph = Graph::from_merged(cell_of_vertex.len(), edges)?;
        Ok(Grid {
            rows,
            cols,
            graph,
            vertex_of_cell,
            cell_of_vertex,
        })
    }

    /// The full R×C grid with unit costs.
    ///
    /// # Panics
    /// Never: unit costs are valid.
    pub fn uniform(rows: usize, cols: usize) -> Grid {
        Grid::new(rows, cols, |_| true, |_, _| 1.0).expect("unit costs are valid")
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of columns.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// The vertex of an open cell, `None` for a wall.
    pub fn vertex(&self, cell: usize) -> Option<usize> {
        match self.vertex_of_cell[cell] {
            NONE => None,
            v => Some(v as usize),
        }
    }

    /// The cell of a vertex.
    pub fn cell(&self, vertex: usize) -> usize {
        self.cell_of_vertex[vertex] as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn full_grid_counts() {
        let g = Grid::uniform(3, 4);
        assert_eq!(g.graph.vertex_count(), 12);
        assert_eq!(g.graph.edge_count(), 3 * 3 + 2 * 4);
        assert_eq!(g.cell(g.vertex(7).unwrap()), 7);
    }

    #[test]
    fn single_row_and_column() {
        assert_eq!(Grid::uniform(1, 5).graph.edge_count(), 4);
        assert_eq!(Grid::uniform(5, 1).graph.edge_count(), 4);
    }

    #[test]
    fn costs_reach_the_right_edges() {
        let g = Grid::new(2, 2, |_| true, |a, b| (a + b) as f64).unwrap();
        let e = g
            .graph
            .find_edge(g.vertex(1).unwrap(), g.vertex(3).unwrap())
            .unwrap();
        assert_eq!(g.graph.edge(e).cost, 4.0);
    }

    #[test]
    fn bad_cost_is_an_error() {
        assert!(Grid::new(2, 2, |_| true, |_, _| -1.0).is_err());
    }
}
