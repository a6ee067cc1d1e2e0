//! The paper's reference solver: Gauss–Seidel sweeps of update (18).

use super::{Field, FieldError, check_dirichlet, kcl_residual};
use crate::graph::Graph;

/// Stopping rule for [`gauss_seidel`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaussSeidel {
    /// Stop when every free vertex's KCL residual, divided by its total conductance (so in
    /// units of potential), is at most this.
    pub tolerance: f64,
    /// Give up after this many sweeps.
    pub max_sweeps: usize,
    /// Give up at this instant ([`FieldError::TimeLimit`]).
    pub deadline: Option<std::time::Instant>,
}

impl Default for GaussSeidel {
    fn default() -> Self {
        GaussSeidel {
            tolerance: 1e-13,
            max_sweeps: 2_000_000,
            deadline: None,
        }
    }
}

/// Solves the Dirichlet problem by the paper's procedure: free potentials start at 1/2 (17) and
/// each sweep replaces every free `V_i` by the conductance-weighted mean of its neighbours (18).
///
/// # Errors
/// As [`solve`](super::solve), plus [`FieldError::NotConverged`].
///
/// # Complexity
/// `O(E)` per sweep; the number of sweeps grows like the square of the graph's diameter, so this
/// is a reference for small graphs, not a production solver.
pub fn gauss_seidel(
    graph: &Graph,
    dirichlet: &[(usize, f64)],
    options: GaussSeidel,
) -> Result<Field, FieldError> {
    let fixed = check_dirichlet(graph, dirichlet.iter().copied())?;
    let n = graph.vertex_count();
    let mut v = vec![0.5; n];
    for &(x, value) in dirichlet {
        v[x] = value;
    }
    let free: Vec<usize> = (0..n).filter(|&x| !fixed[x]).collect();
    let total: Vec<f64> = free
        .iter()
        .map(|&x| graph.neighbors(x).map(|nb| 1.0 / nb.cost).sum())
        .collect();
    let mut residual = f64::INFINITY;
    for sweep in 1..=options.max_sweeps {
        for (k, &x) in free.iter().enumerate() {
            let weighted: f64 = graph.neighbors(x).map(|nb| v[nb.vertex] / nb.cost).sum();
            v[x] = weighted / total[k];
        }
        // Checking the residual costs a sweep; do it every few sweeps.
        if sweep % 16 == 0 || sweep == options.max_sweeps {
            let field = Field { potentials: v };
            residual = free
                .iter()
                .zip(&total)
                .map(|(&x, &t)| kcl_residual(graph, &field, x).abs() / t)
                .fold(0.0, f64::max);
            v = field.potentials;
            if residual <= options.tolerance {
                return Ok(Field { potentials: v });
            }
            if options
                .deadline
                .is_some_and(|d| std::time::Instant::now() >= d)
            {
                return Err(FieldError::TimeLimit {
                    sweeps: sweep,
                    residual,
                });
            }
        }
    }
    if free.is_empty() {
        return Ok(Field { potentials: v });
    }
    Err(FieldError::NotConverged {
        sweeps: options.max_sweeps,
        residual,
    })
}
