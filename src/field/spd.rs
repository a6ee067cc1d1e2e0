//! The restricted conductance Laplacian and its sparse Cholesky factorization (faer).

use std::sync::Arc;

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::SparseColMatRef;
use faer::sparse::SymbolicSparseColMatRef;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, LltRef, SymbolicCholesky, SymmetricOrdering,
    factorize_symbolic_cholesky,
};
use faer::{Conj, MatMut, Par, Side, Spec};

use super::FieldError;
use crate::graph::Graph;

const FIXED: u32 = u32::MAX;

/// Above this many unknowns the factorization and solves run on every thread of the current
/// rayon pool (`Par::rayon(0)`: one per core unless `RAYON_NUM_THREADS` says otherwise).
const PARALLEL_THRESHOLD: usize = 50_000;

/// The conductance Laplacian restricted to the free (non-fixed) vertices, as the lower triangle
/// of a CSC matrix. Free vertices are numbered in vertex order, so with sorted neighbour lists
/// every column's row indices come out sorted.
#[derive(Debug, Clone)]
pub(crate) struct RestrictedLaplacian {
    free_index: Vec<u32>,
    free_vertices: Vec<u32>,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
}

impl RestrictedLaplacian {
    /// The pattern for `graph` with the vertices where `fixed` holds removed. `O(V + E)`.
    pub(crate) fn new(graph: &Graph, fixed: impl Fn(usize) -> bool) -> RestrictedLaplacian {
        let n = graph.vertex_count();
        let mut free_index = vec![FIXED; n];
        let mut free_vertices = Vec::new();
        for (v, slot) in free_index.iter_mut().enumerate() {
            if !fixed(v) {
                *slot = free_vertices.len() as u32;
                free_vertices.push(v as u32);
            }
        }
        let mut col_ptr = Vec::with_capacity(free_vertices.len() + 1);
        let mut row_idx = Vec::with_capacity(free_vertices.len() + 2 * graph.edge_count());
        col_ptr.push(0);
        for (j, &v) in free_vertices.iter().enumerate() {
            row_idx.push(j);
            for nb in graph.neighbors(v as usize) {
                let i = free_index[nb.vertex];
                if i != FIXED && i as usize > j {
                    row_idx.push(i as usize);
                }
            }
            col_ptr.push(row_idx.len());
        }
        RestrictedLaplacian {
            free_index,
            free_vertices,
            col_ptr,
            row_idx,
        }
    }

    /// Number of free vertices (the matrix dimension).
    pub(crate) fn dim(&self) -> usize {
        self.free_vertices.len()
    }

    /// The free index of `v`, `None` when `v` is fixed.
    pub(crate) fn free_index(&self, v: usize) -> Option<usize> {
        match self.free_index[v] {
            FIXED => None,
            i => Some(i as usize),
        }
    }

    /// The vertex with free index `j`.
    pub(crate) fn free_vertex(&self, j: usize) -> usize {
        self.free_vertices[j] as usize
    }

    /// The matrix values for `graph`'s costs, in the pattern's order. `O(V + E)`.
    pub(crate) fn values(&self, graph: &Graph) -> Vec<f64> {
        let mut values = Vec::with_capacity(self.row_idx.len());
        for (j, &v) in self.free_vertices.iter().enumerate() {
            let diag = values.len();
            values.push(0.0);
            let mut total = 0.0;
            for nb in graph.neighbors(v as usize) {
                let g = 1.0 / nb.cost;
                total += g;
                let i = self.free_index[nb.vertex];
                if i != FIXED && i as usize > j {
                    values.push(-g);
                }
            }
            values[diag] = total;
        }
        values
    }

    fn symbolic(&self) -> SymbolicSparseColMatRef<'_, usize> {
        SymbolicSparseColMatRef::new_checked(
            self.dim(),
            self.dim(),
            &self.col_ptr,
            None,
            &self.row_idx,
        )
    }
}

/// Up to this many unknowns a dense Cholesky factorization beats the sparse machinery (no
/// ordering, no symbolic analysis, no allocation of elimination structures).
pub(crate) const DENSE_MAX: usize = 48;

/// A Cholesky factorization `L Lᵀ` of a [`RestrictedLaplacian`]: sparse (faer, AMD ordering,
/// symbolic analysis shared and reusable for new values) above [`DENSE_MAX`] unknowns, dense
/// below.
#[derive(Debug, Clone)]
pub(crate) struct SpdFactor {
    inner: Inner,
    par: Par,
}

#[derive(Debug, Clone)]
enum Inner {
    Empty,
    Dense(faer::linalg::solvers::Llt<f64>),
    Sparse {
        symbolic: Arc<SymbolicCholesky<usize>>,
        l_values: Vec<f64>,
    },
}

impl SpdFactor {
    /// Symbolic analysis of `lap`'s pattern. Roughly `O(nnz(L))`.
    fn analyze(lap: &RestrictedLaplacian) -> Result<Arc<SymbolicCholesky<usize>>, FieldError> {
        factorize_symbolic_cholesky(
            lap.symbolic(),
            Side::Lower,
            SymmetricOrdering::Amd,
            CholeskySymbolicParams::default(),
        )
        .map(Arc::new)
        .map_err(|e| FieldError::Factorization(format!("{e:?}")))
    }

    /// Analyses and factors `lap` with `graph`'s costs.
    pub(crate) fn new(lap: &RestrictedLaplacian, graph: &Graph) -> Result<SpdFactor, FieldError> {
        Self::with_symbolic(None, lap, graph)
    }

    /// Factors `lap` with `graph`'s costs, reusing a symbolic analysis of the same pattern
    /// when one is given (sparse case).
    pub(crate) fn with_symbolic(
        symbolic: Option<Arc<SymbolicCholesky<usize>>>,
        lap: &RestrictedLaplacian,
        graph: &Graph,
    ) -> Result<SpdFactor, FieldError> {
        let n = lap.dim();
        let par = if n >= PARALLEL_THRESHOLD {
            Par::rayon(0)
        } else {
            Par::Seq
        };
        let values = lap.values(graph);
        if n == 0 {
            return Ok(SpdFactor {
                inner: Inner::Empty,
                par,
            });
        }
        if n <= DENSE_MAX {
            let mut dense = faer::Mat::<f64>::zeros(n, n);
            for j in 0..n {
                let range = lap.col_ptr[j]..lap.col_ptr[j + 1];
                for (&i, &x) in lap.row_idx[range.clone()].iter().zip(&values[range]) {
                    dense[(i, j)] = x;
                    dense[(j, i)] = x;
                }
            }
            let llt = dense
                .llt(Side::Lower)
                .map_err(|e| FieldError::Factorization(format!("{e:?}")))?;
            return Ok(SpdFactor {
                inner: Inner::Dense(llt),
                par,
            });
        }
        let symbolic = match symbolic {
            Some(s) => s,
            None => Self::analyze(lap)?,
        };
        let matrix = SparseColMatRef::new(lap.symbolic(), &values);
        let mut l_values = vec![0.0; symbolic.len_val()];
        let mut mem =
            MemBuffer::new(symbolic.factorize_numeric_llt_scratch::<f64>(par, Spec::default()));
        symbolic
            .factorize_numeric_llt(
                &mut l_values,
                matrix,
                Side::Lower,
                LltRegularization::default(),
                par,
                MemStack::new(&mut mem),
                Spec::default(),
            )
            .map_err(|e| FieldError::Factorization(format!("{e:?}")))?;
        Ok(SpdFactor {
            inner: Inner::Sparse { symbolic, l_values },
            par,
        })
    }

    /// The shared symbolic analysis, when the factorization is sparse.
    pub(crate) fn symbolic(&self) -> Option<Arc<SymbolicCholesky<usize>>> {
        match &self.inner {
            Inner::Sparse { symbolic, .. } => Some(symbolic.clone()),
            _ => None,
        }
    }

    /// Solves `A x = rhs` in place: two triangular solves, `O(nnz(L))`.
    pub(crate) fn solve_in_place(&self, rhs: &mut [f64]) {
        let n = rhs.len();
        match &self.inner {
            Inner::Empty => {}
            Inner::Dense(llt) => {
                use faer::linalg::solvers::Solve;
                llt.solve_in_place(MatMut::from_column_major_slice_mut(rhs, n, 1));
            }
            Inner::Sparse { symbolic, l_values } => {
                let mut mem = MemBuffer::new(symbolic.solve_in_place_scratch::<f64>(1, self.par));
                LltRef::new(symbolic, l_values).solve_in_place_with_conj(
                    Conj::No,
                    MatMut::from_column_major_slice_mut(rhs, n, 1),
                    self.par,
                    MemStack::new(&mut mem),
                );
            }
        }
    }
}
