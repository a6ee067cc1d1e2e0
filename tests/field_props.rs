//! Property tests of the DHPF core over random connected graphs and walled grids
//! (the paper's Props. 1–4 and 7, and Rayleigh monotonicity).

use crate::common;

use common::{connected_graph, connected_graph_sized, graph_with_pair};
use proptest::prelude::*;
use sbp::field::{
    DirichletSystem, GaussSeidel, Method, PairSolver, descent_path, gauss_seidel, kcl_residual,
    net_outflow, solve,
};
use sbp::plan::distances;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(common::cases(50, 200)))]

    /// Kirchhoff's current law holds at every free vertex, to ~1e-10.
    #[test]
    fn kcl_residual_vanishes((g, s, t) in graph_with_pair(30)) {
        let f = PairSolver::new(&g).unwrap().field(s, t).unwrap();
        for v in 0..g.vertex_count() {
            if v != s && v != t {
                prop_assert!(kcl_residual(&g, &f.field, v).abs() < 1e-10);
            }
        }
    }

    /// Discrete maximum principle: potentials lie in [0, 1] and each free potential lies
    /// between its neighbours' extremes.
    #[test]
    fn maximum_principle((g, s, t) in graph_with_pair(30)) {
        let f = PairSolver::new(&g).unwrap().field(s, t).unwrap();
        let v = &f.field.potentials;
        for x in 0..g.vertex_count() {
            prop_assert!((-1e-12..=1.0 + 1e-12).contains(&v[x]));
            if x != s && x != t {
                let lo = g.neighbors(x).map(|nb| v[nb.vertex]).fold(f64::INFINITY, f64::min);
                let hi = g.neighbors(x).map(|nb| v[nb.vertex]).fold(f64::NEG_INFINITY, f64::max);
                prop_assert!(lo - 1e-12 <= v[x] && v[x] <= hi + 1e-12);
            }
        }
    }

    /// The grounded pair solver, the general Dirichlet solver and Gauss–Seidel agree to 1e-9.
    #[test]
    fn cholesky_equals_gauss_seidel((g, s, t) in graph_with_pair(25)) {
        let pair = PairSolver::new(&g).unwrap().field(s, t).unwrap();
        let chol = solve(&g, &[(s, 1.0), (t, 0.0)], Method::Cholesky).unwrap();
        let gs = gauss_seidel(&g, &[(s, 1.0), (t, 0.0)], GaussSeidel::default()).unwrap();
        for x in 0..g.vertex_count() {
            prop_assert!((pair.field.potentials[x] - chol.potentials[x]).abs() < 1e-9);
            prop_assert!((pair.field.potentials[x] - gs.potentials[x]).abs() < 1e-9);
        }
        // Ceq from the total flow of the general solution matches the grounded Ceq.
        let ceq = 1.0 / net_outflow(&g, &chol, s);
        prop_assert!((ceq - pair.equivalent_cost).abs() <= 1e-9 * ceq.max(1.0));
    }

    /// General Dirichlet sets with arbitrary values: KCL holds, values stay within the
    /// boundary's range, and Cholesky agrees with Gauss–Seidel.
    #[test]
    fn general_dirichlet_sets(
        g in connected_graph(25),
        picks in proptest::collection::vec((any::<prop::sample::Index>(), -3.0f64..3.0), 1..5),
    ) {
        let mut dirichlet: Vec<(usize, f64)> = Vec::new();
        for (i, value) in picks {
            let v = i.index(g.vertex_count());
            if dirichlet.iter().all(|&(w, _)| w != v) {
                dirichlet.push((v, value));
            }
        }
        let vertices: Vec<usize> = dirichlet.iter().map(|d| d.0).collect();
        let values: Vec<f64> = dirichlet.iter().map(|d| d.1).collect();
        let f = DirichletSystem::new(&g, &vertices).unwrap().solve(&g, &values).unwrap();
        let gs = gauss_seidel(&g, &dirichlet, GaussSeidel::default()).unwrap();
        let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        for x in 0..g.vertex_count() {
            prop_assert!(lo - 1e-12 <= f.potentials[x] && f.potentials[x] <= hi + 1e-12);
            prop_assert!((f.potentials[x] - gs.potentials[x]).abs() < 1e-9);
            if !vertices.contains(&x) {
                prop_assert!(kcl_residual(&g, &f, x).abs() < 1e-10);
            }
        }
    }

    /// Prop. 1: the equivalent cost is at most the least path cost (Rayleigh monotonicity).
    #[test]
    fn ceq_at_most_dijkstra((g, s, t) in graph_with_pair(30)) {
        let ceq = PairSolver::new(&g).unwrap().equivalent_cost(s, t).unwrap();
        let d = distances(&g, s)[t];
        prop_assert!(ceq > 0.0);
        prop_assert!(ceq <= d * (1.0 + 1e-12), "Ceq {} > distance {}", ceq, d);
    }

    /// Ceq is a metric: symmetric and obeys the triangle inequality.
    #[test]
    fn ceq_is_a_metric(g in connected_graph(20), a in any::<prop::sample::Index>(),
                       b in any::<prop::sample::Index>(), c in any::<prop::sample::Index>()) {
        let n = g.vertex_count();
        let (a, b, c) = (a.index(n), b.index(n), c.index(n));
        prop_assume!(a != b && b != c && a != c);
        let solver = PairSolver::new(&g).unwrap();
        let r = |x, y| solver.equivalent_cost(x, y).unwrap();
        prop_assert!((r(a, c) - r(c, a)).abs() <= 1e-9 * r(a, c));
        prop_assert!(r(a, c) <= r(a, b) + r(b, c) + 1e-9);
    }

    /// Props. 3, 4, 7: from every vertex with positive outflow, following the largest positive
    /// outflow reaches the sink without repeating a vertex, in at most N − 1 hops. (Vertices in
    /// dead ends carry no flow at all and are excluded: a pendant vertex has the potential of
    /// its neighbour, so there is no positive outflow to follow.)
    #[test]
    fn descent_reaches_the_sink((g, s, t) in graph_with_pair(30)) {
        let f = PairSolver::new(&g).unwrap().field(s, t).unwrap();
        let n = g.vertex_count();
        for x in 0..n {
            let out_max = g.neighbors(x)
                .map(|nb| (f.field.potentials[x] - f.field.potentials[nb.vertex]) / nb.cost)
                .fold(0.0, f64::max);
            if x == t || out_max <= 1e-9 {
                continue;
            }
            let path = descent_path(&g, &f.field, x, |v| v == t);
            prop_assert_eq!(*path.last().unwrap(), t);
            prop_assert!(path.len() <= n);
            let mut seen = vec![false; n];
            for &v in &path {
                prop_assert!(!seen[v], "vertex {} repeated", v);
                seen[v] = true;
            }
        }
        // From the source there is always positive flow.
        prop_assert_eq!(*descent_path(&g, &f.field, s, |v| v == t).last().unwrap(), t);
    }

    /// Refactoring for new costs on the same topology equals a fresh factorization.
    #[test]
    fn refactor_matches_fresh_factorization((g, s, t) in graph_with_pair(25), scale in 0.2f64..5.0) {
        let g2 = g.with_costs(|e| e.cost * scale + (e.u % 3) as f64).unwrap();
        let mut solver = PairSolver::new(&g).unwrap();
        solver.refactor(&g2).unwrap();
        let fresh = PairSolver::new(&g2).unwrap();
        let (a, b) = (solver.field(s, t).unwrap(), fresh.field(s, t).unwrap());
        for x in 0..g.vertex_count() {
            prop_assert!((a.field.potentials[x] - b.field.potentials[x]).abs() < 1e-10);
        }
    }

    /// Above the dense threshold the sparse (faer) factorization is used: it must agree with
    /// Gauss–Seidel too, and satisfy KCL.
    #[test]
    fn sparse_factorization_matches_gauss_seidel(g in connected_graph_sized(60, 160), seed in 0usize..1000) {
        let n = g.vertex_count();
        let (s, t) = (seed % n, (seed * 7 + 1) % n);
        prop_assume!(s != t);
        let pair = PairSolver::new(&g).unwrap().field(s, t).unwrap();
        let gs = gauss_seidel(&g, &[(s, 1.0), (t, 0.0)], GaussSeidel::default()).unwrap();
        for x in 0..n {
            prop_assert!((pair.field.potentials[x] - gs.potentials[x]).abs() < 1e-9);
            if x != s && x != t {
                prop_assert!(kcl_residual(&g, &pair.field, x).abs() < 1e-10);
            }
        }
    }
}
