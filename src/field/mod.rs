//! Discrete harmonic potential fields (DHPF): potentials that satisfy Kirchhoff's current law
//! at every free vertex of a weighted graph, their flows, and equivalent costs.
//!
//! Three solvers, one answer:
//! - [`PairSolver`] factors the grounded conductance Laplacian once per graph; each
//!   source/sink field is then one pair of triangular solves (the grounded Laplacian form of the paper's §3). This is what the
//!   planners use.
//! - [`DirichletSystem`] factors the Laplacian restricted to the free vertices of an arbitrary
//!   Dirichlet set, for fields with several fixed vertices and values.
//! - [`gauss_seidel`] is the paper's own update (18), kept as the reference.
//!
//! [`solve`] picks between the last two by [`Method`].

mod condition;
mod dirichlet;
mod flow;
mod gauss_seidel;
mod pair;
mod spd;

pub use condition::MAX_COST_RATIO;
pub use dirichlet::DirichletSystem;
pub use flow::{descent_path, edge_flow, edge_flows, kcl_residual, net_outflow};
pub use gauss_seidel::{GaussSeidel, gauss_seidel};
pub use pair::{
    FlowField, PairField, PairSolver, RESIDUAL_TOLERANCE, gauss_seidel_pair, residual_tolerance,
};

use crate::graph::Graph;

/// Errors from setting up or solving a field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FieldError {
    /// No Dirichlet vertex at all.
    #[error("no Dirichlet vertex: a field needs at least one fixed potential")]
    NoDirichlet,
    /// A vertex index outside the graph.
    #[error("vertex {0} is not in the graph")]
    UnknownVertex(usize),
    /// The same vertex given two Dirichlet values.
    #[error("vertex {0} is fixed twice")]
    DuplicateDirichlet(usize),
    /// A Dirichlet value that is NaN or infinite.
    #[error("vertex {vertex} is fixed to {value}, which is not finite")]
    NonFiniteValue {
        /// The vertex.
        vertex: usize,
        /// The value it was given.
        value: f64,
    },
    /// A connected component without a Dirichlet vertex: its potentials are undetermined and
    /// its Laplacian block singular.
    #[error(
        "vertex {vertex} lies in a connected component with no source or sink; its potential is undetermined"
    )]
    FloatingComponent {
        /// A vertex of that component.
        vertex: usize,
    },
    /// Source and sink coincide.
    #[error("source and sink are the same vertex {0}")]
    SameVertex(usize),
    /// Source and sink lie in different components: no flow can pass.
    #[error("source {0} and sink {1} are not connected")]
    NotConnected(usize, usize),
    /// The pair solver was asked to refactor a graph with another topology.
    #[error("the graph's topology differs from the one that was factored")]
    TopologyChanged,
    /// Edge costs that span more than [`MAX_COST_RATIO`] once negligible edges are contracted:
    /// no factorization in `f64` resolves the field.
    #[error(
        "edge ({}, {}) costs {:e} but edge ({}, {}) costs {:e}, a ratio of {ratio:.1e}: fields are solved in f64 for cost ratios up to 1e13 (once edges of negligible cost are merged), so this one cannot be resolved",
        cheap.0, cheap.1, cheap.2, dear.0, dear.1, dear.2
    )]
    CostRange {
        /// The cheapest edge `(u, v, cost)`.
        cheap: (usize, usize, f64),
        /// The dearest edge `(u, v, cost)`.
        dear: (usize, usize, f64),
        /// `dear / cheap`.
        ratio: f64,
    },
    /// A solve whose Kirchhoff residual stayed above [`residual_tolerance`] (relative to the
    /// current), or a field between two vertices joined only by edges of negligible cost.
    #[error(
        "the field cannot be resolved in f64 (relative Kirchhoff residual {residual:e} after refinement; tolerance 1e-9, more on graphs above 1e4 edges): the costs are too ill-conditioned, or source and target are joined by edges of negligible cost"
    )]
    Unresolved {
        /// The relative residual reached (infinite when no solve was possible).
        residual: f64,
    },
    /// Edges of negligible cost were contracted, so the potentials of their endpoints are equal
    /// in `f64`, and a planner that follows strictly decreasing potentials cannot use them.
    #[error(
        "edge ({}, {}) costs {:e}, negligible next to the other costs: its endpoints get the same potential in f64, so descending the field is undefined here",
        edge.0, edge.1, edge.2
    )]
    NegligibleEdge {
        /// The cheapest contracted edge `(u, v, cost)`.
        edge: (usize, usize, f64),
    },
    /// A computed field failed its independent check.
    #[error("the computed field failed its check: {0}")]
    CheckFailed(String),
    /// Gauss–Seidel ran out of time.
    #[error("Gauss–Seidel stopped at its time limit after {sweeps} sweeps (residual {residual:e})")]
    TimeLimit {
        /// Sweeps made.
        sweeps: usize,
        /// The largest scaled KCL residual left.
        residual: f64,
    },
    /// The sparse factorization failed (not numerically positive definite).
    #[error("sparse Cholesky factorization failed: {0}")]
    Factorization(String),
    /// Gauss–Seidel did not reach its tolerance.
    #[error("Gauss–Seidel did not converge in {sweeps} sweeps (residual {residual:e})")]
    NotConverged {
        /// Sweeps made.
        sweeps: usize,
        /// The largest scaled KCL residual left.
        residual: f64,
    },
}

/// How to solve a general Dirichlet problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// Sparse Cholesky of the restricted Laplacian (faer).
    #[default]
    Cholesky,
    /// The paper's successive update (18) until the KCL residual is below tolerance.
    GaussSeidel,
}

/// Potentials on every vertex of a graph.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    /// `potentials[v]` is the potential of vertex `v`.
    pub potentials: Vec<f64>,
}

/// Solves the Dirichlet problem: potentials fixed at the given vertices, Kirchhoff's current law
/// everywhere else.
///
/// # Errors
/// Unknown or repeated Dirichlet vertices, non-finite values, no Dirichlet vertex, a component
/// without one, or (Gauss–Seidel) no convergence.
///
/// # Complexity
/// Cholesky: one symbolic analysis and factorization, `O(nnz(L))` memory, about `O(n^1.5)` time
/// on planar graphs. Gauss–Seidel: `O(E)` per sweep, sweeps growing with the graph's diameter
/// squared.
///
/// # Example
/// ```
/// use sbp::field::{Method, solve};
/// use sbp::graph::Graph;
/// // A path 0 - 1 - 2 with costs 1 and 3: the middle sits a quarter of the way down.
/// let g = Graph::from_edges(3, [(0, 1, 1.0), (1, 2, 3.0)]).unwrap();
/// let f = solve(&g, &[(0, 1.0), (2, 0.0)], Method::Cholesky).unwrap();
/// assert!((f.potentials[1] - 0.75).abs() < 1e-12);
/// ```
pub fn solve(
    graph: &Graph,
    dirichlet: &[(usize, f64)],
    method: Method,
) -> Result<Field, FieldError> {
    match method {
        Method::Cholesky => {
            let vertices: Vec<usize> = dirichlet.iter().map(|&(v, _)| v).collect();
            let values: Vec<f64> = dirichlet.iter().map(|&(_, x)| x).collect();
            DirichletSystem::new(graph, &vertices)?.solve(graph, &values)
        }
        Method::GaussSeidel => gauss_seidel(graph, dirichlet, GaussSeidel::default()),
    }
}

/// Checks a Dirichlet set: known vertices, no repeats, finite values, at least one, and every
/// connected component touched. Returns the fixed mask. `O(V + E)`.
pub(crate) fn check_dirichlet(
    graph: &Graph,
    dirichlet: impl Iterator<Item = (usize, f64)>,
) -> Result<Vec<bool>, FieldError> {
    let n = graph.vertex_count();
    let mut fixed = vec![false; n];
    let mut any = false;
    for (v, value) in dirichlet {
        if v >= n {
            return Err(FieldError::UnknownVertex(v));
        }
        if fixed[v] {
            return Err(FieldError::DuplicateDirichlet(v));
        }
        if !value.is_finite() {
            return Err(FieldError::NonFiniteValue { vertex: v, value });
        }
        fixed[v] = true;
        any = true;
    }
    if !any {
        return Err(FieldError::NoDirichlet);
    }
    let (comp, count) = graph.components();
    let mut touched = vec![false; count];
    for v in 0..n {
        if fixed[v] {
            touched[comp[v]] = true;
        }
    }
    if let Some(v) = (0..n).find(|&v| !touched[comp[v]]) {
        return Err(FieldError::FloatingComponent { vertex: v });
    }
    Ok(fixed)
}
