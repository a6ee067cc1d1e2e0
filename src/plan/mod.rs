//! Planners on weighted graphs. [`dijkstra`] is the reference every other planner is checked
//! against.

pub mod dijkstra;

pub use dijkstra::{Route, distances, shortest_path};
