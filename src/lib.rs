//! # sbp — planning with discrete harmonic potential fields
//!
//! A library (and the `sbp` command) after Masoud, *Planning with Discrete Harmonic Potential
//! Fields*: potentials on weighted graphs that obey Kirchhoff's current law, the planners built
//! from them, and a multi-agent sliding-block puzzle solver.
//!
//! Data flows one way: text → parsed model → fields → planner → moves → validation and output.
//!
//! - [`cells`]: the one open-cell index (cells ↔ vertex ids, neighbours, components,
//!   breadth-first distances) every engine shares.
//! - [`graph`]: weighted undirected graphs (CSR), grids, edge-list and DIMACS readers.
//! - [`field`]: DHPF potentials, flows and equivalent costs (sparse Cholesky, Gauss–Seidel).
//! - [`plan`]: graph planners; Dijkstra as the reference.
//! - [`puzzle`]: sliding-block boards, the file format, solvability, exact search, generators.
//! - [`mapf`]: multi-agent path finding: parallel plans, their validation and plan files.
//! - [`optimal`]: shortest and bounded-suboptimal solutions (pattern databases, IDA*,
//!   weighted A*, exhaustive bidirectional search).
//! - [`pebble`]: pebble motion on any board: exact verdicts, [`pebble::solvability()`], and the
//!   complete planner.
//! - [`agents`]: the rectangle engine (field stepper, complete serialization).
//! - [`cell_field`]: harmonic fields on board cells (purpose fields, the conflict-resolving
//!   cost), shared by the engines.
//! - [`solution`]: what a solve produces — planners, phases, statistics, typed failures, the
//!   one replay check.
//! - [`solve`](mod@solve): the one dispatcher over the engines; [`solve()`] is the entry point,
//!   [`solve::auto`] the default planner of the command line (the shortest solution a time
//!   budget allows).
//! - [`generate`]: seeded puzzle generators.
//! - [`beam`]: beam search for short solutions on any board (rectangles, walls, maps).
//! - [`improve`]: shortening any sequential solution (inverse pairs, cycles, windowed
//!   re-planning).
//! - [`text`]: located parse errors shared by the readers.
//! - [`tui`]: terminal animation of solutions (pure renderer, playback, crossterm loop) and
//!   its asciicast recording.
//! - [`draw`]: pictures as SVG: experiment charts, field images, animated solutions.
//! - [`view`]: the browser player: one self-contained HTML page per solution or plan.
//!
//! # Example
//!
//! Solve an 8-puzzle (the default planner of the library is the fast complete `hybrid`; the
//! command line's default, `auto`, searches for the shortest solution a budget allows), and
//! check the answer independently:
//!
//! ```
//! use sbp::{Planner, Puzzle, SolveOptions, Status, solve};
//!
//! let puzzle = Puzzle::parse("1 2 3\n4 . 6\n7 5 8\n", "eight").unwrap();
//! let quick = solve(&puzzle, &SolveOptions::default());
//! assert_eq!(quick.status, Status::Solved);
//! puzzle.verify(&quick.moves).unwrap();
//!
//! let best = solve(&puzzle, &SolveOptions::default().planner(Planner::Optimal));
//! assert!(best.stats.optimal);
//! assert_eq!(best.moves.len(), 2);
//! ```

#![warn(missing_docs)]

pub mod agents;
pub mod beam;
pub mod cell_field;
pub mod cells;
pub mod counting;
#[cfg(feature = "draw")]
pub mod draw;
pub mod experiment;
pub mod field;
pub mod generate;
pub mod graph;
pub mod improve;
pub mod mapf;
pub mod optimal;
pub mod pebble;
pub mod plan;
pub mod puzzle;
pub mod solution;
pub mod solve;
pub mod text;
#[cfg(feature = "tui")]
pub mod tui;
pub mod view;

pub use puzzle::{Board, Move, Puzzle};
pub use solution::{Failure, Phase, Planner, Solution, Stats, Status};
pub use solve::{SolveOptions, solve, solve_into, solve_into_with, solve_with};
