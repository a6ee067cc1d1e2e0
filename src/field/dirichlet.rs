//! General Dirichlet problems: any set of fixed vertices with any values.

use super::spd::{RestrictedLaplacian, SpdFactor};
use super::{Field, FieldError, check_dirichlet};
use crate::graph::Graph;

/// The Laplacian restricted to the free vertices of a fixed Dirichlet vertex set, factored once;
/// every set of boundary values is then one solve.
///
/// # Complexity
/// Construction: symbolic analysis plus numeric factorization. [`solve`](Self::solve): `O(E)` to
/// form the right-hand side and `O(nnz(L))` for the triangular solves.
#[derive(Debug, Clone)]
pub struct DirichletSystem {
    lap: RestrictedLaplacian,
    factor: SpdFactor,
    fixed: Vec<usize>,
}

impl DirichletSystem {
    /// Factors the system for `graph` with the potentials of `fixed` given.
    ///
    /// # Errors
    /// Unknown or repeated vertices, an empty set, or a component without a fixed vertex.
    pub fn new(graph: &Graph, fixed: &[usize]) -> Result<DirichletSystem, FieldError> {
        let mask = check_dirichlet(graph, fixed.iter().map(|&v| (v, 0.0)))?;
        let lap = RestrictedLaplacian::new(graph, |v| mask[v]);
        let factor = SpdFactor::new(&lap, graph)?;
        Ok(DirichletSystem {
            lap,
            factor,
            fixed: fixed.to_vec(),
        })
    }

    /// The potentials with `values[k]` fixed at the `k`-th fixed vertex. `graph` must be the
    /// graph the system was built for.
    ///
    /// # Errors
    /// A wrong number of values or a non-finite value.
    ///
    /// # Panics
    /// When `values` does not hold one value per fixed vertex.
    pub fn solve(&self, graph: &Graph, values: &[f64]) -> Result<Field, FieldError> {
        assert_eq!(values.len(), self.fixed.len(), "one value per fixed vertex");
        let n = graph.vertex_count();
        let mut potentials = vec![0.0; n];
        for (&v, &x) in self.fixed.iter().zip(values) {
            if !x.is_finite() {
                return Err(FieldError::NonFiniteValue {
                    vertex: v,
                    value: x,
                });
            }
            potentials[v] = x;
        }
        // Right-hand side: b_j = sum over fixed neighbours w of g_jw V_w.
        let mut rhs = vec![0.0; self.lap.dim()];
        for (j, b) in rhs.iter_mut().enumerate() {
            let v = self.lap.free_vertex(j);
            for nb in graph.neighbors(v) {
                if self.lap.free_index(nb.vertex).is_none() {
                    *b += potentials[nb.vertex] / nb.cost;
                }
            }
        }
        self.factor.solve_in_place(&mut rhs);
        for (j, x) in rhs.into_iter().enumerate() {
            potentials[self.lap.free_vertex(j)] = x;
        }
        Ok(Field { potentials })
    }
}
