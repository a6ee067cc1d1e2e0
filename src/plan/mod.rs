//! Planners on weighted graphs. [`dijkstra`] is the reference every other planner is checked
//! against; [`mstar`](mod@mstar) and [`astar`](mod@astar) are the paper's §4 and §5, [`routing`] its §6, and
//! [`study`] measures them on random graph families.

pub mod astar;
pub mod dijkstra;
pub mod mstar;
pub mod routing;
pub mod study;

pub use astar::{AStarBound, AStarError, AStarRoute, astar};
pub use dijkstra::{Route, distances, shortest_path};
pub use mstar::{FlowDag, MStarError, Realization, mstar};
