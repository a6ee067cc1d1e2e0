//! # sbp — planning with discrete harmonic potential fields
//!
//! A library (and the `sbp` command) after Masoud, *Planning with Discrete Harmonic Potential
//! Fields*: potentials on weighted graphs that obey Kirchhoff's current law, the planners built
//! from them, and a multi-agent sliding-block puzzle solver.
//!
//! Data flows one way: text → parsed model → fields → planner → moves → validation and output.
//!
//! - [`graph`]: weighted undirected graphs (CSR), grids, edge-list and DIMACS readers.
//! - [`field`]: DHPF potentials, flows and equivalent costs (sparse Cholesky, Gauss–Seidel).
//! - [`plan`]: graph planners; Dijkstra as the reference.
//! - [`puzzle`]: sliding-block boards, the file format, solvability, exact search, generators.
//! - [`mapf`]: multi-agent path finding: parallel plans, their validation and plan files.
//! - [`optimal`]: shortest and bounded-suboptimal solutions (pattern databases, IDA*,
//!   weighted A*, exhaustive bidirectional search).
//! - [`pebble`]: pebble motion on any board: exact verdicts and the complete planner.
//! - [`agents`]: the multi-agent planners (field stepper, complete serialization) and [`agents::solve`].
//! - [`text`]: located parse errors shared by the readers.
//! - [`tui`]: terminal animation of solutions (pure renderer, playback, crossterm loop) and
//!   its asciicast recording.
//! - [`draw`]: pictures as SVG: experiment charts, field images, animated solutions.
//! - [`view`]: the browser player: one self-contained HTML page per solution or plan.

#![warn(missing_docs)]

pub mod agents;
pub mod draw;
pub mod experiment;
pub mod field;
pub mod graph;
pub mod mapf;
pub mod optimal;
pub mod pebble;
pub mod plan;
pub mod puzzle;
pub mod text;
pub mod tui;
pub mod view;
