//! Four-neighbour grid graphs with walls and per-edge costs.

use super::{Edge, Graph, GraphError};
use crate::cells::{NONE, OpenCells};

/// An R×C four-neighbour grid restricted to its open cells, as a [`Graph`].
///
/// Cells are numbered row-major (`cell = row * cols + col`); vertices number the open cells in
/// the same order, so vertex order follows cell order. Building is `O(R·C)`.
#[derive(Debug, Clone)]
pub struct Grid {
    /// The graph on the open cells.
    pub graph: Graph,
    cells: OpenCells,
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
        let open = OpenCells::filtered(rows, cols, open);
        let mut edges = Vec::with_capacity(2 * open.len());
        // Visiting cells in order and emitting (cell, right) before (cell, below) yields edges
        // sorted by (u, v), because vertex numbers are monotone in cell numbers.
        for u in 0..open.len() {
            let cell = open.cell(u);
            let (r, c) = (cell / cols, cell % cols);
            let mut link = |other: usize| -> Result<(), GraphError> {
                let Some(v) = open.vertex(other) else {
                    return Ok(());
                };
                let w = cost(cell, other);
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
        let graph = Graph::from_merged(open.len(), edges)?;
        Ok(Grid { graph, cells: open })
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
        self.cells.board_rows()
    }

    /// Number of columns.
    pub fn cols(&self) -> usize {
        self.cells.board_cols()
    }

    /// The vertex of an open cell, `None` for a wall.
    pub fn vertex(&self, cell: usize) -> Option<usize> {
        self.cells.vertex(cell)
    }

    /// The cell of a vertex.
    pub fn cell(&self, vertex: usize) -> usize {
        self.cells.cell(vertex)
    }

    /// The open-cell index the graph is built on.
    pub fn cells(&self) -> &OpenCells {
        &self.cells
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
